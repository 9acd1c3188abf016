//! `oilsph study` end to end: a coarse Table 1 (dx 0.1 m, 2 s, without and with the boom)
//! in which the boom lowers the share of oil past x = 12.5 m, with the same results for
//! `--jobs 1` and `--jobs 2`; a rerun that skips the finished variants; a variant with an
//! impossible value refused before anything runs; a variant that goes unstable without
//! stopping the others.

mod common;
use common::{case_path, oilsph, scratch};
use std::path::Path;

fn study(dir: &Path, text: &str) -> std::path::PathBuf {
    let path = dir.join("study.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// A study of the shipped dam break with `body` (its `set`, variants, grid) and the final
/// kinetic energy as its metric `ke`.
fn dam_break_study(dir: &Path, body: &str) -> std::path::PathBuf {
    let text = format!(
        "base = \"{}\"\n{body}\n[[metrics]]\nname = \"ke\"\nfile = \"diagnostics.csv\"\ncolumn = \"kinetic_energy\"\n",
        case_path("dam_break_2d").display()
    );
    study(dir, &text)
}

fn run(args: &[&str]) -> std::process::Output {
    oilsph().args(args).output().expect("oilsph runs")
}

/// `oilsph study COMMAND FILE --out OUT` with more arguments.
fn study_cmd(command: &str, file: &Path, out: &Path, more: &[&str]) -> std::process::Output {
    let mut args = vec![
        "study",
        command,
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(more);
    run(&args)
}

/// `oilsph study run FILE --out OUT` with more arguments.
fn study_run(file: &Path, out: &Path, more: &[&str]) -> std::process::Output {
    study_cmd("run", file, out, more)
}

/// The `passed` column of a `summary.csv`, by variant.
fn passed(summary: &str) -> Vec<(String, f64)> {
    summary
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            assert_eq!(c[1], "completed", "{l}");
            (c[0].to_string(), c[2].parse().unwrap())
        })
        .collect()
}

#[test]
fn a_coarse_table1_boom_lowers_the_share_and_jobs_do_not_change_it() {
    let dir = scratch("study_coarse");
    let text = format!(
        r#"
name = "coarse_table1"
base = "{}"
# Coarse and short; the plume starts 0.4 m upstream of the boom so that oil reaches the
# line within 2 s.
set = ["resolution.dx=0.1", "time.end=2.0", "output.interval=0.5", "output.diagnostics_interval=0.1", "fluid.1.center=[12.1, 1.25]"]

[[variants]]
name = "no_boom"
case = "{}"

[[variants]]
name = "boom_0"

[[metrics]]
name = "passed"
monitor = "boom_line"
at = 2.0
scale = 100.0
unit = "%"

[[metrics]]
name = "boom_fx_max"
file = "diagnostics.csv"
column = "boom_fx"
reduce = "max_abs"

[[plots]]
name = "passed"
monitor = "boom_line"
scale = 100.0
"#,
        case_path("oil_beach_boom").display(),
        case_path("oil_beach").display()
    );
    let file = study(&dir, &text);
    let (one, two) = (dir.join("jobs1"), dir.join("jobs2"));
    for (out, jobs) in [(&one, "1"), (&two, "2")] {
        let o = study_run(&file, out, &["--jobs", jobs, "--quiet", "--no-pictures"]);
        assert!(
            o.status.success(),
            "jobs {jobs}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let s1 = std::fs::read_to_string(one.join("summary.csv")).unwrap();
    let s2 = std::fs::read_to_string(two.join("summary.csv")).unwrap();
    assert_eq!(s1, s2, "summary.csv differs between --jobs 1 and 2");
    for v in ["no_boom", "boom_0"] {
        for f in ["monitors.csv", "diagnostics.csv"] {
            let a = std::fs::read(one.join("runs").join(v).join(f)).unwrap();
            let b = std::fs::read(two.join("runs").join(v).join(f)).unwrap();
            assert!(a == b, "{v}/{f} differs between --jobs 1 and 2");
        }
    }
    let p = passed(&s1);
    assert_eq!(p[0].0, "no_boom");
    assert!(
        p[0].1 > 10.0,
        "hardly any oil passed without the boom: {p:?}"
    );
    assert!(
        p[1].1 < 0.75 * p[0].1,
        "the boom does not lower the passing share: {p:?}"
    );
    // The no-boom variant has no boom: its load metric is empty, the boom's is not.
    let line = s1.lines().nth(2).unwrap();
    assert!(
        line.split(',')
            .nth(4)
            .unwrap()
            .parse::<f64>()
            .unwrap()
            .abs()
            > 0.0
    );
    assert!(std::fs::read_to_string(one.join("report.md"))
        .unwrap()
        .contains("| boom_0 | completed |"));
    assert!(one.join("passed.png").exists());
    // The plan's commands run a variant alone.
    let commands = std::fs::read_to_string(one.join("commands.txt")).unwrap();
    assert_eq!(commands.lines().count(), 2);
    assert!(commands.contains("oilsph run") && commands.contains("variants/boom_0/case.toml"));

    // A rerun skips the finished variants: their outputs are untouched.
    let stamp = |d: &Path| {
        std::fs::metadata(d.join("runs/boom_0/run.json"))
            .unwrap()
            .modified()
            .unwrap()
    };
    let before = stamp(&two);
    let o = study_run(&file, &two, &["--jobs", "2", "--quiet", "--no-pictures"]);
    assert!(o.status.success());
    assert_eq!(stamp(&two), before, "a finished variant ran again");
}

#[test]
fn a_bad_variant_is_refused_before_anything_runs() {
    let dir = scratch("study_bad");
    let text = format!(
        r#"
base = "{}"
set = ["resolution.dx=0.05", "time.end=0.05"]
[[variants]]
name = "fine"
[[variants]]
name = "negative_viscosity"
set = ["physics.artificial_viscosity=-1.0"]
"#,
        case_path("dam_break_2d").display()
    );
    let file = study(&dir, &text);
    let out = dir.join("out");
    let o = study_run(&file, &out, &["--quiet"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    for frag in [
        "study.toml",
        "negative_viscosity",
        "physics.artificial_viscosity",
        "fix",
    ] {
        assert!(err.contains(frag), "{frag} missing in: {err}");
    }
    assert!(!out.join("runs").exists(), "a variant ran");
    // An unknown key, and a metric reference that names no metric.
    for (variant, frag) in [
        ("set = [\"physics.viscosity_typo=1.0\"]", "viscosity_typo"),
        ("reference = { nothing = 1.0 }", "nothing"),
    ] {
        let text = format!(
            "base = \"{}\"\n[[variants]]\nname = \"v\"\n{variant}\n",
            case_path("dam_break_2d").display()
        );
        let file = study(&dir, &text);
        let o = run(&[
            "study",
            "plan",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(frag) && err.contains("fix"), "{err}");
    }
}

#[test]
fn a_variant_that_goes_unstable_does_not_stop_the_others() {
    let dir = scratch("study_unstable");
    let file = dam_break_study(
        &dir,
        r#"set = ["resolution.dx=0.05", "time.end=0.05", "output.interval=0.01"]
[[variants]]
name = "blows_up"
set = ["time.dt_fixed=0.01"]
[[variants]]
name = "fine"
"#,
    );
    let out = dir.join("out");
    // --only runs the variants named like its patterns and leaves the others alone.
    let o = study_run(&file, &out, &["--quiet", "--no-pictures", "--only", "fi*"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(summary.contains("blows_up,not run"), "{summary}");
    assert!(summary.contains("fine,completed"), "{summary}");
    let o = study_run(&file, &out, &["--only", "nothing*"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--only"));
    let o = study_run(&file, &out, &["--quiet", "--no-pictures"]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(summary.contains("blows_up,unstable"), "{summary}");
    assert!(summary.contains("fine,completed"), "{summary}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("Not completed") && report.contains("`blows_up`: unstable"));
    assert!(out.join("runs/blows_up/unstable_last.vtu").exists());
}

#[test]
fn a_grid_study_runs_its_variants_whose_names_hold_equals_signs() {
    // Grid variants are named `key=value`; each runs under that name as its case name.
    let dir = scratch("study_grid");
    let file = dam_break_study(
        &dir,
        r#"set = ["resolution.dx=0.04", "time.end=0.005", "output.interval=0.005"]

[grid]
"physics.artificial_viscosity" = [0.02, 0.05]
"#,
    );
    let out = dir.join("out");
    let r = study_run(&file, &out, &["--quiet", "--no-pictures"]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    for name in ["artificial_viscosity=0.02", "artificial_viscosity=0.05"] {
        let row = summary.lines().find(|l| l.starts_with(name)).expect(name);
        assert!(row.contains(",completed,"), "{row}");
    }
}

#[test]
fn overrides_on_the_command_line_apply_to_every_variant_last() {
    // `--dx` and `--set` change every variant after the study's own overrides (a coarse
    // survey of a study without editing it), win over the grid's, and are named in the
    // plan and the report; a folder planned with them is another plan without them.
    let dir = scratch("study_overrides");
    let file = dam_break_study(
        &dir,
        r#"set = ["resolution.dx=0.05", "time.end=0.01", "output.interval=0.005"]

[grid]
"physics.artificial_viscosity" = [0.02, 0.05]
"#,
    );
    let out = dir.join("out");
    let r = study_run(
        &file,
        &out,
        &[
            "--quiet",
            "--no-pictures",
            "--dx",
            "0.04",
            "--set",
            "time.end=0.005",
        ],
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("plan.json")).unwrap()).unwrap();
    assert_eq!(
        plan["overrides"],
        serde_json::json!(["resolution.dx=0.04", "time.end=0.005"])
    );
    for (name, alpha) in [
        ("artificial_viscosity=0.02", 0.02),
        ("artificial_viscosity=0.05", 0.05),
    ] {
        let doc: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("runs").join(name).join("run.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(doc["status"], "completed", "{name}");
        assert_eq!(doc["case"]["resolution"]["dx"], 0.04, "{name}");
        assert_eq!(doc["case"]["time"]["end"], 0.005, "{name}");
        assert_eq!(
            doc["case"]["physics"]["artificial_viscosity"], alpha,
            "{name}"
        );
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("`resolution.dx=0.04`, `time.end=0.005`"),
        "{report}"
    );
    let metrics = std::fs::read_to_string(out.join("metrics.json")).unwrap();
    assert!(metrics.contains("time.end=0.005"), "{metrics}");
    // Reported again without them, the folder keeps the overrides it was planned with,
    // and says so.
    let report_again = |extra: &[&str]| {
        let mut more = vec!["--no-pictures"];
        more.extend_from_slice(extra);
        let r = study_cmd("report", &file, &out, &more);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        r
    };
    let r = report_again(&[]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.contains("keeps the overrides") && err.contains("--set resolution.dx=0.04"),
        "{err}"
    );
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(summary.matches(",completed,").count(), 2, "{summary}");
    // Planned as written instead, the folder holds runs of another case: none counts, and
    // the report says what differs.
    report_again(&["--no-overrides"]);
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(
        summary.matches(",run of another case,").count(),
        2,
        "{summary}"
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("resolution.dx = 0.04 in the run, 0.05 in the plan")
            && report.contains("time.end = 0.005 in the run, 0.01 in the plan"),
        "{report}"
    );
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("plan.json")).unwrap()).unwrap();
    assert_eq!(plan["overrides"], serde_json::json!([]));
    // A command-line override wins over the grid's value of the same key.
    let r = run(&[
        "study",
        "plan",
        file.to_str().unwrap(),
        "--out",
        dir.join("out2").to_str().unwrap(),
        "--set",
        "physics.artificial_viscosity=0.1",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    for name in ["artificial_viscosity=0.02", "artificial_viscosity=0.05"] {
        let case = std::fs::read_to_string(dir.join("out2/variants").join(name).join("case.toml"))
            .unwrap();
        let doc: toml::Value = toml::from_str(&case).unwrap();
        assert_eq!(
            doc["physics"]["artificial_viscosity"].as_float(),
            Some(0.1),
            "{name}"
        );
    }
    // Not KEY=VALUE: refused before anything is planned, naming the override.
    let r = run(&[
        "study",
        "plan",
        file.to_str().unwrap(),
        "--out",
        dir.join("out3").to_str().unwrap(),
        "--set",
        "resolution",
    ]);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.contains("--set resolution") && err.contains("KEY=VALUE") && err.contains("fix"),
        "{err}"
    );
    assert!(!dir.join("out3/plan.json").exists());
}
