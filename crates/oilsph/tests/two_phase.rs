//! Two-phase physics at low resolution, each case against its analytic law or reference:
//! a static drop (Laplace jump), an oil layer at rest (no smearing), the rising oil plume
//! (the paper's rise law) and the Hysing bubble (the benchmark curves). The tolerances are
//! loose enough for the coarse resolution and tight enough that a wrong sign, a missing term
//! or a wrong coefficient fails (each was checked by breaking the term once; see
//! docs/validation.md).

mod common;
use oilsph_core::diagnostics;
use oilsph_core::math::{Real, Vector};
use oilsph_core::particles::Kind;
use oilsph_core::Simulation;

/// Runs `sim` to `end`, calling `each` after every step.
fn run_to(sim: &mut Simulation, end: Real, mut each: impl FnMut(&Simulation)) {
    while sim.time() < end - 1e-12 {
        sim.step().expect("the run stays stable");
        each(sim);
    }
}

/// Mean pressure of fluid particles of `phase` with distance from `c` in [r0, r1).
fn ring_pressure(sim: &Simulation, c: Vector, r0: Real, r1: Real, phase: u8) -> Real {
    let p = &sim.particles;
    let (mut sum, mut n) = (0.0, 0);
    for i in 0..p.len() {
        let d = (p.pos[i] - c).length();
        if p.kind[i] == Kind::Fluid && p.phase[i] == phase && d >= r0 && d < r1 {
            sum += p.press[i];
            n += 1;
        }
    }
    assert!(n > 0, "no particle in the ring {r0}..{r1}");
    sum / n as Real
}

#[test]
fn static_drop_pressure_jump_is_sigma_over_r() {
    // dx 0.02 (10 particles per radius) with h = 2 dx and 4 wall layers. The jump is
    // averaged over the last half second (the start rings acoustically).
    let (r, sigma, c) = (0.2, 1.0, Vector::splat(0.5));
    for model in ["morris", "hu_adams"] {
        let set = format!("physics.surface_tension_model=\"{model}\"");
        let mut sim = common::simulation(
            "static_drop",
            &[
                "resolution.dx=0.02",
                "resolution.h_factor=2.0",
                "walls.0.layers=4",
                "time.end=1.5",
                set.as_str(),
            ],
        );
        let (mut jump, mut n, mut vmax): (Real, u32, Real) = (0.0, 0, 0.0);
        run_to(&mut sim, 1.5, |s| {
            if s.time() > 1.0 && s.steps().is_multiple_of(10) {
                jump +=
                    ring_pressure(s, c, 0.0, 0.5 * r, 1) - ring_pressure(s, c, 1.5 * r, 2.4 * r, 0);
                n += 1;
                let p = &s.particles;
                for i in 0..p.len() {
                    if p.kind[i] == Kind::Fluid {
                        vmax = vmax.max(p.vel[i].length());
                    }
                }
            }
        });
        let jump = jump / n as Real;
        eprintln!(
            "static drop {model}: Δp {jump:.3} Pa (σ/R {}), max |v| {vmax:.4} m/s",
            sigma / r
        );
        let laplace = sigma / r;
        assert!(
            (jump / laplace - 1.0).abs() < 0.1,
            "{model}: Δp = {jump:.3} Pa, σ/R = {laplace} Pa"
        );
        // Spurious currents stay far below the capillary velocity scale √(σ/(ρ R)).
        let scale = (sigma / (800.0 * r)).sqrt();
        assert!(
            vmax < 0.5 * scale,
            "{model}: max |v| = {vmax:.4} m/s, scale {scale:.4}"
        );
        // No oil particle leaves the drop.
        let p = &sim.particles;
        let escaped = (0..p.len())
            .filter(|&i| p.phase[i] == 1 && (p.pos[i] - c).length() > r + 0.04)
            .count();
        assert_eq!(escaped, 0, "{model}: oil particles left the drop");
    }
}

#[test]
fn oil_layer_stays_flat_and_at_rest() {
    let dx = 0.04;
    let mut sim = common::simulation("oil_layer", &["resolution.dx=0.04", "time.end=1.5"]);
    let y_i = 0.6;
    let (mut worst_oil, mut worst_water): (Real, Real) = (Real::INFINITY, Real::NEG_INFINITY);
    run_to(&mut sim, 1.5, |s| {
        if s.steps().is_multiple_of(20) {
            let d = diagnostics::compute(&s.particles, 2);
            worst_water = worst_water.max(d.phases[0].ymax);
            worst_oil = worst_oil.min(d.phases[1].ymin);
        }
    });
    // Nobody crosses the interface (the initial rows sit dx/2 from it).
    assert!(worst_water < y_i, "water rose to {worst_water}");
    assert!(worst_oil > y_i, "oil sank to {worst_oil}");
    let p = &sim.particles;
    let wrong = (0..p.len())
        .filter(|&i| {
            p.kind[i] == Kind::Fluid
                && ((p.phase[i] == 1 && p.pos[i].y < y_i) || (p.phase[i] == 0 && p.pos[i].y > y_i))
        })
        .count();
    assert_eq!(wrong, 0);
    // At rest: rms speed below 1% of √(g depth).
    let d = diagnostics::compute(p, 2);
    let m: Real = d.phases.iter().map(|s| s.mass).sum();
    let v_rms = (2.0 * d.kinetic_energy / m).sqrt();
    assert!(
        v_rms < 0.01 * (9.81f64 * 0.8).sqrt(),
        "rms speed {v_rms} m/s (dx {dx})"
    );
}

/// Reads a reference time series (columns t, area, circularity, yc, vc) of Hysing et al.
/// (2009), skipping `#` comments.
fn hysing_reference() -> Vec<[Real; 5]> {
    let text = std::fs::read_to_string(
        common::root().join("data/reference/hysing2009_case1_tp2d_timeseries.csv"),
    )
    .expect("reference file");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
        .map(|l| {
            let v: Vec<Real> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect()
}

/// Linear interpolation of column `k` of `rows` at time `t`.
fn interp(rows: &[[Real; 5]], k: usize, t: Real) -> Real {
    let i = rows.partition_point(|r| r[0] < t).clamp(1, rows.len() - 1);
    let (a, b) = (rows[i - 1], rows[i]);
    a[k] + (b[k] - a[k]) * (t - a[0]) / (b[0] - a[0])
}

#[test]
fn hysing_bubble_follows_the_benchmark_at_low_resolution() {
    // dx 0.04 (6 particles per radius) with h = 2 dx, to t = 1.2 s: the acceleration phase
    // and the velocity maximum.
    let mut sim = common::simulation(
        "hysing_tc1",
        &[
            "resolution.dx=0.04",
            "resolution.h_factor=2.0",
            "time.end=1.2",
        ],
    );
    let reference = hysing_reference();
    let (mut err_y, mut err_v, mut n) = (0.0, 0.0, 0);
    let mut v_max: Real = 0.0;
    run_to(&mut sim, 1.2, |s| {
        if s.steps().is_multiple_of(10) {
            let d = diagnostics::compute(&s.particles, 2);
            let b = d.phases[1];
            err_y += (b.centre.y - interp(&reference, 3, s.time())).abs();
            err_v += (b.velocity.y - interp(&reference, 4, s.time())).abs();
            v_max = v_max.max(b.velocity.y);
            n += 1;
        }
    });
    let (mae_y, mae_v) = (err_y / n as Real, err_v / n as Real);
    let d = diagnostics::compute(&sim.particles, 2);
    let y_end = d.phases[1].centre.y;
    let y_ref = interp(&reference, 3, sim.time());
    eprintln!("hysing dx 0.04: MAE y_c {mae_y:.4}, MAE v {mae_v:.4}, y_c(1.2) {y_end:.4} ({y_ref:.4}), v_max {v_max:.4}");
    assert!(mae_y < 0.01, "MAE of y_c = {mae_y:.4}");
    assert!(mae_v < 0.02, "MAE of v = {mae_v:.4}");
    assert!(
        (y_end / y_ref - 1.0).abs() < 0.02,
        "y_c(1.2) = {y_end:.4}, reference {y_ref:.4}"
    );
    assert!(
        (v_max / 0.2417 - 1.0).abs() < 0.08,
        "v_max = {v_max:.4}, reference 0.2417"
    );
}

#[test]
fn oil_plume_rises_by_the_paper_law_at_low_resolution() {
    // dx 0.25 (6 particles per radius), to t = 4 s. The top of the plume (highest oil
    // particle + dx/2) against Z(t) = Z_s + ½ √(((ρ_w − ρ_o)/ρ_w) g R) t.
    let dx = 0.25;
    let mut sim = common::simulation("rising_plume_0p8", &["resolution.dx=0.25", "time.end=4.0"]);
    let (r, z_s) = (1.5, 3.5 + 1.5);
    let speed = 0.5 * ((1000.0 - 800.0) / 1000.0 * 9.81 * r as Real).sqrt();
    let (mut err, mut n, mut asym): (Real, u32, Real) = (0.0, 0, 0.0);
    let mut top = 0.0;
    run_to(&mut sim, 4.0, |s| {
        if s.steps().is_multiple_of(10) {
            let d = diagnostics::compute(&s.particles, 2);
            let oil = d.phases[1];
            top = oil.ymax + 0.5 * dx;
            err += (top - (z_s + speed * s.time())).abs();
            asym = asym.max((oil.centre.x - 5.0).abs());
            n += 1;
        }
    });
    let mae = err / n as Real;
    let law_end = z_s + speed * sim.time();
    eprintln!("plume dx 0.25: MAE {mae:.3} m, top(4) {top:.3} (law {law_end:.3}), max |x_c - 5| {asym:.2e}");
    assert!(mae < 0.45, "MAE of the top {mae:.3} m");
    assert!(
        (top - law_end).abs() < 0.3,
        "top at t = 4: {top:.3} m, law {law_end:.3} m"
    );
    assert!(asym < 0.02 * r, "the plume drifted sideways by {asym:.3} m");
}

/// A disc of oil released at t = 0.05 s into a still tank: water until then, then oil with
/// the same volume and pressure, and a run resumed across the release continues bit for
/// bit.
#[test]
fn a_region_released_later_turns_into_its_phase_at_its_time() {
    let text = r#"
[domain]
min = [-0.2, -0.2]
max = [1.2, 1.2]
[resolution]
dx = 0.025
h_factor = 2.0
[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0
[[phases]]
name = "oil"
rho0 = 800.0
[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.6]
[[fluid]]
shape = "circle"
phase = "oil"
center = [0.5, 0.3]
radius = 0.1
release = 0.05
[[walls]]
points = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
layers = 4
[[monitors]]
name = "line"
kind = "line"
x = 0.5
[time]
end = 0.2
integrator = "verlet"
"#;
    let case = oilsph_io::case_file::parse(text, std::path::Path::new("release.toml"), &[])
        .expect("parses");
    let mut sim = case.simulation().expect("validates");
    let oil = |s: &oilsph_core::Simulation| {
        (0..s.particles.len())
            .filter(|&i| s.particles.kind[i] == Kind::Fluid && s.particles.phase[i] == 1)
            .count()
    };
    let fluid = sim.fluid_count();
    assert_eq!(oil(&sim), 0, "no oil before the release");
    // Columns: water past, water flux, oil past, oil flux.
    assert!(sim.monitor_values()[2].is_nan(), "no oil mass: no share");
    let mut checkpoint = None;
    while sim.time() < 0.05 {
        sim.step().expect("stable");
        if sim.time() > 0.03 && checkpoint.is_none() {
            checkpoint = Some(sim.checkpoint());
        }
    }
    // Released: about the disc's area in particles, with 0.8 of the water's mass and the
    // same pressure.
    let n = oil(&sim);
    let lattice = std::f64::consts::PI * 0.01 / (0.025 * 0.025);
    assert!(
        (n as f64 - lattice).abs() < 0.1 * lattice,
        "{n} of {lattice:.0}"
    );
    assert_eq!(sim.fluid_count(), fluid);
    let p = &sim.particles;
    for i in 0..p.len() {
        if p.kind[i] == Kind::Fluid && p.phase[i] == 1 {
            let vol = p.mass[i] / p.rho[i];
            assert!((vol / (0.025 * 0.025) - 1.0).abs() < 0.02, "volume {vol}");
            assert!((p.rho[i] / 800.0 - 1.0).abs() < 0.01);
        }
    }
    let share = sim.monitor_values()[2];
    assert!(
        (share - 0.5).abs() < 0.1,
        "the disc straddles the line: {share}"
    );
    while sim.time() < 0.1 {
        sim.step().expect("stable");
    }
    let mut resumed = case.simulation().unwrap();
    resumed.restore(checkpoint.unwrap()).unwrap();
    while resumed.time() < 0.1 {
        resumed.step().expect("stable");
    }
    assert_eq!(resumed.time(), sim.time());
    assert_eq!(
        resumed.particles.pos, sim.particles.pos,
        "resume across the release"
    );
    assert_eq!(resumed.particles.phase, sim.particles.phase);
}
