//! A fluid particle that leaves the domain: taken out of the run and counted (the default),
//! or the run stops (`domain.exit = "stop"`), and the run stops once more than
//! `domain.max_removed` of the fluid has left. A run resumed from a checkpoint taken after
//! a removal goes on bit for bit.

mod common;
use oilsph_core::math::{Real, Vector};
use oilsph_core::particles::Kind;
use oilsph_core::simulation::{Instability, Side};
use oilsph_core::Simulation;

/// A coarse dam break, to the first step.
fn dam_break(extra: &[&str]) -> Simulation {
    let mut ov = vec!["resolution.dx=0.05", "time.end=0.2"];
    ov.extend_from_slice(extra);
    common::simulation("dam_break_2d", &ov)
}

/// The index of the fluid particle with the highest position, and its id.
fn top_fluid(sim: &Simulation) -> (usize, u32) {
    let p = &sim.particles;
    let i = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Fluid)
        .max_by(|&a, &b| p.pos[a].y.total_cmp(&p.pos[b].y))
        .unwrap();
    (i, p.id[i])
}

/// Throws fluid particle `i` out through the top: just below it, rising at 5 m/s, so that
/// it is outside after the next step.
fn throw_out(sim: &mut Simulation, i: usize) {
    let top = sim.case.domain_max.y;
    let p = &mut sim.particles;
    p.pos[i] = Vector::new(p.pos[i].x, top - 1e-9);
    p.pos_n[i] = p.pos[i];
    p.vel[i] = Vector::new(0.0, 5.0);
    p.vel_n[i] = p.vel[i];
}

#[test]
fn a_fluid_particle_that_leaves_is_removed_and_counted() {
    let mut sim = dam_break(&[]);
    let n = sim.particles.len();
    let fluid = sim.fluid_count();
    assert_eq!(sim.fluid_at_start(), fluid as u64);
    let (i, id) = top_fluid(&sim);
    let mass = sim.particles.mass[i];
    throw_out(&mut sim, i);
    sim.step()
        .expect("a removed particle does not stop the run");
    let r = sim.removed();
    assert_eq!(r.count, 1);
    assert_eq!(sim.particles.len(), n - 1);
    assert_eq!(sim.fluid_count(), fluid - 1);
    assert!(!sim.particles.id.contains(&id), "the particle is gone");
    assert_eq!(r.mass[0], mass);
    assert_eq!(r.first.len(), 1);
    let e = &r.first[0];
    assert_eq!((e.id, e.phase, e.side, e.step), (id, 0, Side::Top, 1));
    assert!(e.pos[1] > sim.case.domain_max.y && e.vel[1] > 4.0);
    // The run goes on, and the lengths of every field agree.
    for _ in 0..20 {
        sim.step().expect("the dam break goes on");
    }
    assert!(sim.particles.lengths_consistent());
    assert_eq!(sim.removed().count, 1);
}

#[test]
fn exit_stop_stops_the_run_at_the_first_particle_out() {
    let mut sim = dam_break(&["domain.exit=\"stop\""]);
    let (i, id) = top_fluid(&sim);
    throw_out(&mut sim, i);
    match sim.step() {
        Err(Instability::LeftDomain { id: got, step, .. }) => {
            assert_eq!((got, step), (id, 1));
        }
        other => panic!("expected LeftDomain, got {other:?}"),
    }
    assert_eq!(sim.removed().count, 0);
}

#[test]
fn more_than_max_removed_stops_the_run() {
    // 0.1% of the fluid particles of the coarse dam break: 0 particles may leave.
    let mut sim = dam_break(&["domain.max_removed=0.001"]);
    let fluid = sim.fluid_count() as Real;
    assert!(0.001 * fluid < 1.0, "{fluid} fluid particles");
    let (i, _) = top_fluid(&sim);
    throw_out(&mut sim, i);
    match sim.step() {
        Err(Instability::TooManyRemoved {
            count, side, step, ..
        }) => {
            assert_eq!((count, side, step), (1, Side::Top, 1));
        }
        other => panic!("expected TooManyRemoved, got {other:?}"),
    }
    // Three out in one step, two allowed.
    let allowed = 2.0 / fluid + 1e-9;
    let mut sim = dam_break(&[&format!("domain.max_removed={allowed}")]);
    let p = &sim.particles;
    let mut fluid_ix: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid).collect();
    fluid_ix.truncate(3);
    for &i in &fluid_ix[..2] {
        throw_out(&mut sim, i);
    }
    sim.step().expect("two may leave");
    assert_eq!(sim.removed().count, 2);
    let (i, _) = top_fluid(&sim);
    throw_out(&mut sim, i);
    assert!(matches!(
        sim.step(),
        Err(Instability::TooManyRemoved { count: 3, .. })
    ));
}

#[test]
fn a_resume_after_a_removal_goes_on_bit_for_bit() {
    let steps = 30;
    let mut straight = dam_break(&[]);
    let (i, _) = top_fluid(&straight);
    throw_out(&mut straight, i);
    let mut first = dam_break(&[]);
    throw_out(&mut first, i);
    for _ in 0..steps / 2 {
        straight.step().unwrap();
        first.step().unwrap();
    }
    assert_eq!(first.removed().count, 1);
    // Through the checkpoint's serialised form.
    let bytes = bincode::serialize(&first.checkpoint()).unwrap();
    let mut resumed = dam_break(&[]);
    resumed
        .restore(bincode::deserialize(&bytes).unwrap())
        .expect("a checkpoint with a removed particle restores");
    assert_eq!(resumed.removed(), first.removed());
    for _ in steps / 2..steps {
        straight.step().unwrap();
        resumed.step().unwrap();
    }
    assert_eq!(resumed.particles.len(), straight.particles.len());
    assert!(resumed.particles.pos == straight.particles.pos);
    assert!(resumed.particles.vel == straight.particles.vel);
    assert!(resumed.particles.rho == straight.particles.rho);
    assert_eq!(resumed.removed(), straight.removed());
    // A checkpoint that does not account for every particle is refused.
    let mut c = first.checkpoint();
    c.removed.count = 0;
    let err = dam_break(&[]).restore(c).unwrap_err();
    assert!(err.contains("removed"), "{err}");
}

/// A water tank with a small blob of 4 particles thrown upwards out of the top.
fn splash_case() -> std::path::PathBuf {
    common::root().join("crates/oilsph/tests/data/splash.toml")
}

#[test]
fn the_command_line_warns_and_run_json_counts_the_removed() {
    let dir = common::scratch("splash");
    let case = splash_case();
    let out_dir = dir.join("out");
    let out = common::oilsph()
        .args([
            "run",
            case.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert_eq!(
        err.matches("left the domain through the top").count(),
        4,
        "{err}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("run.json")).unwrap()).unwrap();
    let r = &json["removed"];
    assert_eq!(r["count"], 4, "{r}");
    assert_eq!(r["first"].as_array().unwrap().len(), 4);
    assert_eq!(r["first"][0]["side"], "top");
    assert_eq!(r["first"][0]["phase"], "water");
    let m = r["mass_per_phase"]["water"].as_f64().unwrap();
    assert!((m - 4.0 * 1000.0 * 0.05 * 0.05).abs() < 1e-9, "{m}");
    let fluid = json["particles"]["fluid"].as_f64().unwrap();
    let share = r["share_of_fluid"].as_f64().unwrap();
    assert!((share - 4.0 / (fluid + 4.0)).abs() < 1e-12, "{share}");
    // With exit = "stop" the same run stops as unstable, keeping its outputs.
    let out = common::oilsph()
        .args([
            "run",
            case.to_str().unwrap(),
            "--quiet",
            "--overwrite",
            "--set",
            "domain.exit=\"stop\"",
            "--out",
            out_dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("left the domain"), "{err}");
    assert!(out_dir.join("unstable_last.vtu").exists());
}

#[test]
fn a_study_reports_the_removed_particles_of_each_variant() {
    let dir = common::scratch("splash_study");
    let case = splash_case();
    let file = dir.join("study.toml");
    std::fs::write(
        &file,
        format!(
            "base = \"{}\"\n[[variants]]\nname = \"thrown\"\n[[variants]]\nname = \"kept\"\nset = [\"fluid.1.velocity=[0.0, 0.0]\"]\n[[metrics]]\nname = \"ke\"\nfile = \"diagnostics.csv\"\ncolumn = \"kinetic_energy\"\n",
            case.display()
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let o = common::oilsph()
        .args(["study", "run", file.to_str().unwrap(), "--out"])
        .arg(&out)
        .args(["--quiet", "--no-pictures"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let row = |name: &str| {
        report
            .lines()
            .find(|l| l.starts_with(&format!("| {name} |")) && l.matches('|').count() == 7)
            .unwrap_or_else(|| panic!("no runs row for {name}:\n{report}"))
            .to_string()
    };
    assert!(row("thrown").ends_with("| 4 |"), "{}", row("thrown"));
    assert!(row("kept").ends_with("| 0 |"), "{}", row("kept"));
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    let text = metrics.to_string();
    assert!(text.contains("\"removed\":4"), "{text}");
}
