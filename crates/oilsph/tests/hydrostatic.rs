//! Hydrostatic tank at low resolution, released at uniform density so that it has to settle:
//! the kinetic energy of the start-up oscillation decays, then P ≈ ρ g (H − y) at mid-depth
//! and near the bed and nobody has left the tank.

mod common;
use oilsph_core::diagnostics;
use oilsph_core::particles::Kind;
use std::path::Path;

#[test]
fn hydrostatic_tank_settles_to_rho_g_h() {
    let dx = 0.02;
    let mut sim = common::simulation(
        "hydrostatic_tank",
        &[
            "resolution.dx=0.02",
            "time.end=2.0",
            "physics.hydrostatic_start=false",
        ],
    );
    let depth = 0.5;
    let g = 9.81;
    let rho0 = 1000.0;
    let mut ke_max: f64 = 0.0;
    let mut ke_late: f64 = 0.0;
    // Time-averaged band pressures over the last 0.5 s (the state still carries a small
    // acoustic oscillation).
    let bands = [0.25, 0.03];
    let mut p_sum = [0.0; 2];
    let mut samples = 0;
    while sim.time() < 2.0 {
        sim.step().expect("the tank stays stable");
        let d = diagnostics::compute(&sim.particles, 1);
        ke_max = ke_max.max(d.kinetic_energy);
        if sim.time() > 1.5 {
            ke_late = ke_late.max(d.kinetic_energy);
            if sim.steps().is_multiple_of(20) {
                for (k, y) in bands.iter().enumerate() {
                    p_sum[k] += band_pressure(&sim, *y, dx);
                }
                samples += 1;
            }
        }
    }
    assert!(ke_max > 0.0);
    // From the collapse peak to the residual noise of the particle lattice (≈ 5% of it).
    assert!(
        ke_late < 0.15 * ke_max,
        "kinetic energy does not decay: {ke_late} vs {ke_max}"
    );
    let p = &sim.particles;
    assert!(samples > 10);
    for (k, y) in bands.iter().enumerate() {
        let want = rho0 * g * (depth - y);
        let got = p_sum[k] / samples as f64;
        assert!(
            (got - want).abs() < 0.05 * want,
            "P at y = {y}: {got:.1} Pa, expected {want:.1} Pa"
        );
    }
    // Everyone stayed inside the tank walls (the domain is larger than the tank).
    for i in 0..p.len() {
        if p.kind[i] == Kind::Fluid {
            let r = p.pos[i];
            assert!(
                r.x > 0.0 && r.x < 1.0 && r.y > 0.0 && r.y < 0.6,
                "particle at {r}"
            );
        }
    }
}

/// Mean pressure of fluid particles in a horizontal band (interior, away from side walls).
fn band_pressure(sim: &oilsph_core::Simulation, y0: f64, dx: f64) -> f64 {
    let p = &sim.particles;
    let (mut s, mut n) = (0.0, 0);
    for i in 0..p.len() {
        if p.kind[i] == Kind::Fluid
            && (p.pos[i].y - y0).abs() < 0.6 * dx
            && p.pos[i].x > 0.2
            && p.pos[i].x < 0.8
        {
            s += p.press[i];
            n += 1;
        }
    }
    assert!(n > 5, "band at {y0} is empty");
    s / n as f64
}

/// Still water 0.3 m deep in a 0.6 m tank with Adami walls (h = 2 dx, four layers).
const ADAMI_TANK: &str = r#"
name = "adami_tank"
[domain]
min = [-0.2, -0.2]
max = [0.8, 0.6]
[resolution]
dx = 0.02
h_factor = 2.0
[[phases]]
name = "water"
rho0 = 1000.0
c0 = 17.0
[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [0.6, 0.3]
[[walls]]
points = [[0.0, 0.5], [0.0, 0.0], [0.6, 0.0], [0.6, 0.5]]
layers = 4
[physics]
artificial_viscosity = 0.02
density_diffusion = "fourtakas"
shepard_every = 0
boundary = "adami"
[time]
end = 1.0
integrator = "verlet"
"#;

/// With the wall pressure extrapolated from the fluid (Adami et al. 2012) still water rests
/// on the bed where the lattice put it: the lowest row stays dx/2 above the bed (no gap, no
/// sinking), the bed carries ρ g d, and the water stays at rest after the start-up ripple
/// of the surface corners (max |v| below 1% of √(g d) after 0.5 s; about 0.8% measured, 0.3%
/// with dynamic walls). A wall pressure without the
/// hydrostatic term, or with its sign flipped, lets the water sink into the bed.
#[test]
fn adami_walls_hold_still_water_without_a_gap() {
    still_adami_tank(ADAMI_TANK);
}

/// The same tank with the Antuono et al. (2010) δ-SPH: its renormalised gradients cancel
/// the hydrostatic density gradient up to the free surface, so the water stays at rest
/// just the same.
#[test]
fn antuono_diffusion_keeps_still_water_at_rest() {
    still_adami_tank(&ADAMI_TANK.replace(r#""fourtakas""#, r#""antuono""#));
}

fn still_adami_tank(text: &str) {
    assert!(text.contains("density_diffusion"));
    let dx = 0.02;
    let path = std::path::Path::new("adami_tank.toml");
    let mut sim = oilsph_io::case_file::parse(text, path, &[])
        .expect("the tank parses")
        .simulation()
        .expect("the tank validates");
    let bottom_row = |sim: &oilsph_core::Simulation| {
        let p = &sim.particles;
        let ys: Vec<f64> = (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid && p.pos[i].y < dx)
            .map(|i| p.pos[i].y)
            .collect();
        assert!(ys.len() > 20, "the bottom row has {} particles", ys.len());
        ys.iter().sum::<f64>() / ys.len() as f64
    };
    assert!((bottom_row(&sim) - 0.5 * dx).abs() < 1e-12);
    let mut worst: f64 = 0.0;
    let mut v_max: f64 = 0.0;
    while sim.time() < 1.0 {
        sim.step().expect("the tank stays stable");
        worst = worst.max((bottom_row(&sim) - 0.5 * dx).abs());
        let p = &sim.particles;
        for i in 0..p.len() {
            if p.kind[i] == Kind::Fluid && sim.time() > 0.5 {
                v_max = v_max.max(p.vel[i].length());
            }
        }
    }
    assert!(
        worst < 0.1 * dx,
        "the bottom row moved by {:.3} dx",
        worst / dx
    );
    let still = 0.01 * (9.81f64 * 0.3).sqrt();
    assert!(v_max < still, "max |v| {v_max} m/s, at rest below {still}");
    // The bed particles next to the water carry the hydrostatic pressure of their depth.
    let p = &sim.particles;
    let (mut s, mut n) = (0.0, 0);
    for i in 0..p.len() {
        let (x, y) = (p.pos[i].x, p.pos[i].y);
        if p.kind[i] == Kind::Boundary && (y + 0.5 * dx).abs() < 1e-9 && x > 0.1 && x < 0.5 {
            s += p.press[i];
            n += 1;
        }
    }
    let want = 1000.0 * 9.81 * (0.3 + 0.5 * dx);
    let got = s / n as f64;
    assert!(
        n > 10 && (got - want).abs() < 0.03 * want,
        "bed P {got} Pa, want {want} Pa"
    );
}

/// Still water 0.2 m deep on a flat bed that rises into a 1:10 beach (not aligned with the
/// lattice), with a fixed box standing in the water; Adami walls by default, the bed and
/// beach with dynamic boundary particles (`boundary = "dynamic"` on the wall).
const BEACH_TANK: &str = r#"
name = "beach_tank"
[domain]
min = [-0.2, -0.2]
max = [4.2, 0.8]
[resolution]
dx = 0.02
h_factor = 2.0
[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0
[[fluid]]
shape = "polygon"
phase = "water"
points = [[0.0, 0.0], [1.0, 0.0], [3.0, 0.2], [0.0, 0.2]]
[[walls]]
name = "beach"
points = [[0.0, 0.4], [0.0, 0.0], [1.0, 0.0], [4.0, 0.3]]
layers = 4
slip = "free_slip"
boundary = "dynamic"
[[bodies]]
name = "post"
shape = "rectangle"
min = [0.4, 0.1]
max = [0.5, 0.3]
slip = "free_slip"
[physics]
artificial_viscosity = 0.01
density_diffusion = "antuono"
shepard_every = 0
boundary = "adami"
[time]
end = 3.0
integrator = "verlet"
"#;

/// On the sloped beach, Adami walls let the still water creep towards the wall (the first
/// particles, which the lattice leaves 0.5–1.5 dx from the slope, come to 0.25 dx of it)
/// and the level over the flat bed (twice the particles' mean height), averaged over 1–3 s,
/// falls by 9.5 mm (0.47 dx at dx = 0.02 m); dynamic boundary particles keep the fluid
/// 0.5 dx from the slope. With the beach dynamic and the post Adami the level stays within
/// 0.075 dx (measured 0.58 mm), and the post's particles carry the hydrostatic pressure of
/// their depth (extrapolated, not evolved).
#[test]
fn a_dynamic_beach_keeps_the_still_water_level_beside_an_adami_body() {
    let dx = 0.02;
    let mut sim = oilsph_io::case_file::parse(BEACH_TANK, Path::new("beach_tank.toml"), &[])
        .expect("the tank parses")
        .simulation()
        .expect("the tank validates");
    let level = |sim: &oilsph_core::Simulation| {
        let p = &sim.particles;
        let ys: Vec<f64> = (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid && p.pos[i].x < 0.35)
            .map(|i| p.pos[i].y)
            .collect();
        2.0 * ys.iter().sum::<f64>() / ys.len() as f64
    };
    let start = level(&sim);
    let (mut sum, mut n) = (0.0, 0);
    while sim.time() < 3.0 {
        sim.step().expect("the tank stays stable");
        if sim.time() > 1.0 && sim.steps().is_multiple_of(50) {
            sum += level(&sim);
            n += 1;
        }
    }
    let drop = start - sum / n as f64;
    assert!(
        drop.abs() < 0.075 * dx,
        "the level over the flat bed moved by {:.2} mm ({:.3} dx)",
        drop * 1e3,
        drop / dx
    );
    // The post's particles next to the water, on its seaward face, carry ρ g (d − y).
    let p = &sim.particles;
    let post = sim.bodies().index("post").expect("the post is a body") as u16;
    let (mut checked, mut worst) = (0, 0.0f64);
    for i in 0..p.len() {
        let (x, y) = (p.pos[i].x, p.pos[i].y);
        if p.body[i] == post && (x - (0.4 + 0.5 * dx)).abs() < 1e-9 && y < 0.15 {
            let want = 1000.0 * 9.81 * (0.2 - y);
            worst = worst.max((p.press[i] - want).abs() / want);
            checked += 1;
        }
    }
    assert!(
        checked >= 2 && worst < 0.1,
        "{checked} particles, worst {worst:.3}"
    );
}

/// Still water drifted away from hydrostatic (dP/dy 0.95 ρ0 g after 10 s, 0.76
/// after 100 s at dx = 0.05 m) because the Shepard filter flattened the profile where the
/// kernel is cut. `oilsph validate still_water --quick` (dx = 0.05 m, 20 s, dynamic and
/// Adami walls) must pass: the plain filter gives 0.89 ρ0 g at 20 s and fails it.
#[test]
fn still_water_stays_hydrostatic_with_the_default_shepard_filter() {
    let dir = common::scratch("still_water_quick");
    let out = common::oilsph()
        .args(["validate", "still_water", "--quick", "--quiet", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("metrics.json")).expect("metrics.json written"),
    )
    .unwrap();
    common::assert_no_drift(&json, &stdout);
    let metrics = json["metrics"].as_array().unwrap();
    for name in [
        "dynamic_gradient",
        "dynamic_bed_pressure",
        "adami_gradient",
        "adami_bed_pressure",
    ] {
        let m = metrics
            .iter()
            .find(|m| m["name"] == name)
            .unwrap_or_else(|| panic!("{name} missing\n{stdout}"));
        assert_eq!(m["pass"], true, "{name}: {m}\n{stdout}");
    }
    assert_eq!(out.status.code(), Some(0), "{stdout}");
}
