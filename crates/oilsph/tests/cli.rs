//! The command line end to end: exit codes, determinism across thread counts, unstable runs
//! keeping their outputs, resume from a checkpoint, and every shipped case passing `check`.

mod common;
use common::{case_path, oilsph, scratch};
use std::path::Path;

fn snapshots(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "vtu"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

fn run(args: &[&str]) -> std::process::Output {
    oilsph().args(args).output().expect("oilsph runs")
}

const SMALL: [&str; 6] = [
    "--dx",
    "0.05",
    "--end-time",
    "0.05",
    "--set",
    "output.interval=0.01",
];

#[test]
fn snapshots_are_byte_identical_for_one_and_two_threads() {
    let case = case_path("dam_break_2d");
    let case = case.to_str().unwrap();
    let a = scratch("det_1");
    let b = scratch("det_2");
    for (threads, dir) in [("1", &a), ("2", &b)] {
        let mut args = vec![
            "--threads",
            threads,
            "run",
            case,
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ];
        args.extend(SMALL);
        let out = run(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let (sa, sb) = (snapshots(&a), snapshots(&b));
    assert!(sa.len() >= 5, "only {} snapshots", sa.len());
    assert_eq!(sa.len(), sb.len());
    for ((na, da), (nb, db)) in sa.iter().zip(&sb) {
        assert_eq!(na, nb);
        assert!(da == db, "{na} differs between 1 and 2 threads");
    }
    let csv_a = std::fs::read(a.join("diagnostics.csv")).unwrap();
    let csv_b = std::fs::read(b.join("diagnostics.csv")).unwrap();
    assert_eq!(csv_a, csv_b);
}

#[test]
fn bad_case_exits_2_naming_file_key_and_fix() {
    let dir = scratch("bad_case");
    let f = dir.join("broken.toml");
    let text = std::fs::read_to_string(case_path("hydrostatic_tank"))
        .unwrap()
        .replace("rho0 = 1000.0", "rho0 = -5.0");
    std::fs::write(&f, text).unwrap();
    for cmd in ["run", "check", "bench"] {
        let out = run(&[cmd, f.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{cmd}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("broken.toml"), "{err}");
        assert!(err.contains("phases[0].rho0"), "{err}");
        assert!(err.contains("fix"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let out = run(&["run", "does/not/exist.toml"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn unstable_run_exits_1_and_keeps_outputs() {
    let dir = scratch("unstable");
    // A fixed Δt fifty times the stable one blows the dam break up within a few steps.
    let out = run(&[
        "run",
        case_path("dam_break_2d").to_str().unwrap(),
        "--quiet",
        "--dx",
        "0.05",
        "--set",
        "time.dt_fixed=0.01",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unstable"), "{err}");
    assert!(err.contains("t = "), "{err}");
    for f in [
        "snapshots.pvd",
        "snap_00000.vtu",
        "diagnostics.csv",
        "unstable_last.vtu",
        "run.json",
    ] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    let run_json = std::fs::read_to_string(dir.join("run.json")).unwrap();
    assert!(run_json.contains("\"unstable\""));
}

#[test]
fn resumed_run_matches_an_uninterrupted_one() {
    let case = case_path("dam_break_2d");
    let case = case.to_str().unwrap();
    let full = scratch("resume_full");
    let part = scratch("resume_part");
    let common = ["--quiet", "--dx", "0.05", "--set", "output.interval=0.01"];
    let mut args = vec![
        "run",
        case,
        "--end-time",
        "0.04",
        "--out",
        full.to_str().unwrap(),
    ];
    args.extend(common);
    assert!(run(&args).status.success());
    let mut args = vec![
        "run",
        case,
        "--end-time",
        "0.02",
        "--out",
        part.to_str().unwrap(),
    ];
    args.extend(common);
    assert!(run(&args).status.success());
    let mut args = vec![
        "run",
        case,
        "--end-time",
        "0.04",
        "--resume",
        "--out",
        part.to_str().unwrap(),
    ];
    args.extend(common);
    let out = run(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (a, b) = (snapshots(&full), snapshots(&part));
    assert_eq!(a.len(), b.len());
    let (la, lb) = (a.last().unwrap(), b.last().unwrap());
    assert!(la.1 == lb.1, "final snapshot differs after resume");
    // A checkpoint of another case is refused.
    let mut args = vec![
        "run",
        case,
        "--resume",
        "--dx",
        "0.04",
        "--out",
        part.to_str().unwrap(),
    ];
    args.push("--quiet");
    let out = run(&args);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("different case"));
}

#[test]
fn every_shipped_case_passes_check() {
    let dir = common::root().join("cases");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            // Coarse, so that the probe steps of `check` are quick.
            let out = run(&["check", p.to_str().unwrap(), "--dx", "0.05"]);
            let text = String::from_utf8_lossy(&out.stdout);
            assert!(
                out.status.success(),
                "{}: {}",
                p.display(),
                String::from_utf8_lossy(&out.stderr)
            );
            assert!(
                text.contains("valid") && text.contains("estimated dt"),
                "{text}"
            );
            assert!(!text.contains("went unstable"), "{text}");
            n += 1;
        }
    }
    assert!(n >= 2);
}

/// `check` says when a case shifts its particles, and with what, and says nothing of it
/// otherwise.
#[test]
fn check_names_the_particle_shifting() {
    let line = "particle shifting: delta-plus SPH";
    let shifted = common::case_path("oil_spreading");
    let out = run(&["check", shifted.to_str().unwrap(), "--dx", "0.05"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && text.contains(line), "{text}");
    assert!(
        text.contains("D = 4 h U_max dt with U_max = 2 m/s (the flow's reference speed)"),
        "{text}"
    );
    let lock = common::case_path("lock_exchange");
    let out = run(&["check", lock.to_str().unwrap(), "--dx", "0.05"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && text.contains("with U_max the step's largest fluid speed"),
        "{text}"
    );
    let out = run(&[
        "check",
        shifted.to_str().unwrap(),
        "--dx",
        "0.05",
        "--set",
        "physics.shifting=\"none\"",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && !text.contains(line), "{text}");
}

#[test]
fn every_shipped_study_plans() {
    let dir = common::root().join("studies");
    let tmp = scratch("shipped_studies");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let stem = p.file_stem().unwrap().to_str().unwrap().to_string();
            let out_dir = tmp.join(&stem);
            let out = run(&[
                "study",
                "plan",
                p.to_str().unwrap(),
                "--out",
                out_dir.to_str().unwrap(),
            ]);
            assert!(
                out.status.success(),
                "{}: {}",
                p.display(),
                String::from_utf8_lossy(&out.stderr)
            );
            assert!(out_dir.join("plan.json").exists(), "{stem}: no plan.json");
            n += 1;
        }
    }
    assert!(n >= 4, "{n} studies");
}

#[test]
fn bench_prints_particle_steps_per_second() {
    let out = run(&[
        "bench",
        case_path("dam_break_2d").to_str().unwrap(),
        "--dx",
        "0.05",
        "--steps",
        "20",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for key in [
        "particles: ",
        "steps: 20",
        "wall seconds",
        "particle-steps per second",
        "bytes per particle",
    ] {
        assert!(text.contains(key), "{key} missing in {text}");
    }
}

/// SIGTERM (what a cluster scheduler sends) stops a run with a checkpoint and exit 130; the
/// resumed run then leaves the same snapshots and diagnostics as a run never interrupted.
#[test]
fn sigterm_checkpoints_and_the_resumed_run_leaves_the_same_files() {
    let case = case_path("dam_break_2d");
    let case = case.to_str().unwrap();
    let full = scratch("sigterm_full");
    let part = scratch("sigterm_part");
    let common = [
        "--quiet",
        "--dx",
        "0.02",
        "--end-time",
        "0.4",
        "--set",
        "output.interval=0.02",
    ];
    let mut args = vec!["run", case, "--out", full.to_str().unwrap()];
    args.extend(common);
    assert!(run(&args).status.success());
    let mut args = vec!["run", case, "--out", part.to_str().unwrap()];
    args.extend(common);
    let mut child = oilsph().args(&args).spawn().expect("oilsph starts");
    // Once it is well under way, terminate it.
    let t0 = std::time::Instant::now();
    while !part.join("snap_00003.vtu").exists() {
        assert!(t0.elapsed().as_secs() < 60, "the run did not start");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let kill = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(kill.success());
    let status = child.wait().unwrap();
    let run_json = std::fs::read_to_string(part.join("run.json")).unwrap();
    if status.code() == Some(0) {
        // The run finished before the signal arrived: nothing to resume.
        eprintln!("the run ended before SIGTERM; the test checked nothing");
        return;
    }
    assert_eq!(status.code(), Some(130), "{run_json}");
    assert!(
        run_json.contains("\"status\": \"interrupted\""),
        "{run_json}"
    );
    assert!(part.join("checkpoint.bin").exists());
    let mut args = vec!["run", case, "--out", part.to_str().unwrap(), "--resume"];
    args.extend(common);
    let out = run(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (a, b) = (snapshots(&full), snapshots(&part));
    assert_eq!(a.len(), b.len(), "the snapshot series differ in length");
    for (x, y) in a.iter().zip(&b) {
        assert!(x == y, "{} differs after the interruption", x.0);
    }
    for f in ["diagnostics.csv", "snapshots.pvd"] {
        assert_eq!(
            std::fs::read(full.join(f)).unwrap(),
            std::fs::read(part.join(f)).unwrap(),
            "{f} differs after the interruption"
        );
    }
}

/// A new run into a folder that holds another run is refused (exit 2) unless `--overwrite`,
/// which clears that run's files (no stale snapshot is left beside the new ones) and
/// nothing else.
#[test]
fn a_used_output_folder_is_refused_unless_overwrite() {
    let case = case_path("dam_break_2d");
    let case = case.to_str().unwrap();
    let dir = scratch("used_folder");
    let d = dir.to_str().unwrap();
    let mut args = vec!["run", case, "--quiet", "--out", d];
    args.extend(SMALL);
    assert!(run(&args).status.success());
    let before = snapshots(&dir).len();
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    let o = run(&args);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("another run") && err.contains("--overwrite"),
        "{err}"
    );
    // --overwrite with fewer snapshots: the old later ones are gone.
    let mut args = vec!["run", case, "--quiet", "--out", d, "--overwrite"];
    args.extend([
        "--dx",
        "0.05",
        "--end-time",
        "0.02",
        "--set",
        "output.interval=0.01",
    ]);
    let o = run(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let after = snapshots(&dir).len();
    assert!(after < before, "{after} snapshots after, {before} before");
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(!dir.join(".oilsph.lock").exists(), "the lock is released");
}

/// A folder locked by a live run is refused; a lock left by a process that is gone is
/// taken over.
#[test]
fn a_locked_output_folder_is_refused_and_a_stale_lock_taken_over() {
    let case = case_path("dam_break_2d");
    let case = case.to_str().unwrap();
    let dir = scratch("locked_folder");
    let d = dir.to_str().unwrap();
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|_| "unknown".into());
    // This test's own process is alive: its lock holds.
    std::fs::write(
        dir.join(".oilsph.lock"),
        format!("{} {host}\n", std::process::id()),
    )
    .unwrap();
    let mut args = vec!["run", case, "--quiet", "--out", d];
    args.extend(SMALL);
    let o = run(&args);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("another oilsph run"), "{err}");
    assert!(!dir.join("run.json").exists(), "nothing was written");
    if Path::new("/proc").is_dir() {
        // A process number above Linux's largest: nobody holds it.
        std::fs::write(dir.join(".oilsph.lock"), format!("4999999 {host}\n")).unwrap();
        let o = run(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(!dir.join(".oilsph.lock").exists());
    }
}

/// Cases too large for memory: each was once killed by the allocator (exit 134) or asked
/// for more than the machine has. Each is now refused with exit 2, a message naming the key, and
/// the fix, before any particle is built.
#[test]
fn a_case_too_large_for_memory_is_refused_before_allocating() {
    let case = case_path("dam_break_2d");
    let case = case.to_str().unwrap();
    // 8.9e7 particles, ~36 GB: more than any CI machine has free.
    let o = oilsph()
        .args(["check", case, "--dx", "1.5e-4"])
        .env("OILSPH_MEMORY_LIMIT", "4G")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("resolution.dx")
            && err.contains("needs about")
            && err.contains("4.0 GiB allowed by OILSPH_MEMORY_LIMIT")
            && err.contains("larger dx"),
        "{err}"
    );
    // Under a limit, `run` refuses the same way and leaves no output folder.
    let dir = scratch("too_big").join("out");
    let o = oilsph()
        .args(["run", case, "--quiet", "--out", dir.to_str().unwrap()])
        .env("OILSPH_MEMORY_LIMIT", "1M")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!dir.exists(), "nothing written for a refused case");
    for (set, field) in [
        ("domain.max=[1e9, 1e9]", "domain"),
        ("walls.0.points=[[0, 0], [1e20, 0]]", "walls[0].points[1]"),
    ] {
        let o = run(&["check", case, "--set", set]);
        assert_eq!(o.status.code(), Some(2), "{set}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(field) && err.contains("fix:"), "{set}: {err}");
    }
    let flume = case_path("cnoidal_flat");
    let o = run(&[
        "check",
        flume.to_str().unwrap(),
        "--set",
        "gauges.line.count=1000000000",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("gauges.line.count"), "{err}");
}

/// `check` prints the estimate, and a bad `OILSPH_MEMORY_LIMIT` is an input error.
#[test]
fn check_prints_the_memory_estimate() {
    let case = case_path("hydrostatic_tank");
    let case = case.to_str().unwrap();
    let o = oilsph()
        .args(["check", case, "--dx", "0.05"])
        .env("OILSPH_MEMORY_LIMIT", "8G")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("memory: about") && out.contains("allowed by OILSPH_MEMORY_LIMIT"),
        "{out}"
    );
    let o = oilsph()
        .args(["check", case])
        .env("OILSPH_MEMORY_LIMIT", "lots")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("OILSPH_MEMORY_LIMIT: \"lots\" is not a size")
    );
}

/// Messages that once spoke the deserialiser's words: each says what was expected, in the
/// case's words.
#[test]
fn messages_say_what_was_expected_in_the_case_words() {
    let case = case_path("dam_break_2d");
    let case = case.to_str().unwrap();
    let expect = |args: &[&str], want: &[&str]| {
        let o = run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        for w in want {
            assert!(err.contains(w), "{args:?}: want {w:?} in\n{err}");
        }
        assert!(
            !err.contains("unit variant") && !err.contains("tip:"),
            "{err}"
        );
    };
    expect(
        &["check", case, "--set", "fluid.0.shape=42"],
        &[
            "fluid[0].shape",
            "expected one of `rectangle`, `circle`, `polygon`",
            "got 42",
        ],
    );
    expect(
        &["check", case, "--dx", "-1"],
        &["resolution.dx", "positive length", "got -1"],
    );
    expect(
        &["check", case, "--dx", "nan"],
        &["resolution.dx", "positive length", "got NaN"],
    );
    expect(
        &["check", case, "--set", "walls.0.points.1=[nan, 0]"],
        &["walls[0].points[1]", "finite", "NaN"],
    );
    expect(
        &["check", case, "--set", "walls.0.layers=2.5"],
        &["walls[0].layers", "whole number", "got 2.5"],
    );
    let dir = scratch("not_utf8");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, b"name = \"\xff\xfe\"\n").unwrap();
    expect(
        &["check", bad.to_str().unwrap()],
        &["not a text file in UTF-8", "saved as UTF-8"],
    );
}
