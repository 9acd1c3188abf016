//! A domain periodic in x: plane Poiseuille flow between two walls, driven by a body force
//! along x (Morris, Fox & Zhu 1997, J. Comput. Phys. 136:214, section 4.1, the SPH test of
//! laminar viscosity), against the series solution of the start-up flow. The fluid runs
//! through the periodic ends several times over the test, so a missing image neighbour or a
//! position left outside the period shows as a wrong profile or a particle leaving the domain.

use oilsph_core::particles::Kind;
use std::path::Path;

/// Gap H = 0.1 m, ν = 0.01 m²/s, F = 0.8 m/s²: u_max = F H²/(8ν) = 0.1 m/s, Re = 1; the
/// period is 10 dx.
const POISEUILLE: &str = r#"
name = "poiseuille"

[domain]
min = [0.0, -0.03]
max = [0.06, 0.13]
periodic = ["x"]

[resolution]
dx = 0.005
h_factor = 2.0

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 1.0
mu = 10.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [0.06, 0.1]

[[walls]]
points = [[0.0, 0.0], [0.06, 0.0]]
layers = 4
boundary = "adami"

[[walls]]
points = [[0.0, 0.1], [0.06, 0.1]]
layers = 4
boundary = "adami"

[physics]
gravity = [0.8, 0.0]
artificial_viscosity = 0.0
laminar_viscosity = "morris"
density_diffusion = "none"

[time]
end = 1.0
"#;

const H: f64 = 0.1;
const NU: f64 = 0.01;
const F: f64 = 0.8;

/// The start-up Poiseuille flow from rest (Morris et al. 1997, equation 21).
fn series(y: f64, t: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let mut u = F / (2.0 * NU) * y * (H - y);
    for n in 0..200 {
        let m = (2 * n + 1) as f64;
        u -= 4.0 * F * H * H / (NU * pi.powi(3) * m.powi(3))
            * (m * pi * y / H).sin()
            * (-m * m * pi * pi * NU * t / (H * H)).exp();
    }
    u
}

/// The largest error of the row-averaged velocity u(y) against the series, over u_max.
fn profile_error(sim: &oilsph_core::Simulation, dx: f64) -> f64 {
    let p = &sim.particles;
    let rows = (H / dx).round() as usize;
    let mut sum = vec![0.0; rows];
    let mut n = vec![0usize; rows];
    for i in 0..p.len() {
        if p.kind[i] != Kind::Fluid {
            continue;
        }
        let k = ((p.pos[i].y / dx).floor() as usize).min(rows - 1);
        sum[k] += p.vel[i].x;
        n[k] += 1;
    }
    let u_max = F * H * H / (8.0 * NU);
    (0..rows)
        .filter(|&k| n[k] > 0)
        .map(|k| {
            let y = (k as f64 + 0.5) * dx;
            (sum[k] / n[k] as f64 - series(y, sim.time())).abs() / u_max
        })
        .fold(0.0, f64::max)
}

#[test]
fn poiseuille_flow_through_the_periodic_ends_follows_the_series_solution() {
    let dx = 0.005;
    let mut sim = oilsph_io::case_file::parse(POISEUILLE, Path::new("poiseuille.toml"), &[])
        .expect("the channel parses")
        .simulation()
        .expect("the channel validates");
    let (lo, hi) = (0.0, 0.06);
    let n_fluid = (0..sim.particles.len())
        .filter(|&i| sim.particles.kind[i] == Kind::Fluid)
        .count();
    assert_eq!(
        n_fluid, 240,
        "12 columns of 20 rows: no duplicate at the ends"
    );
    // The centre line's travel, summed over the steps: more than one period.
    let mut travel = 0.0;
    let mut errors = Vec::new();
    for t_check in [0.1, 1.0] {
        while sim.time() < t_check - 1e-12 {
            let report = sim.step().expect("the channel stays stable");
            let p = &sim.particles;
            let centre = (0..p.len())
                .filter(|&i| p.kind[i] == Kind::Fluid && (p.pos[i].y - 0.5 * H).abs() < dx)
                .map(|i| p.vel[i].x)
                .fold(0.0, f64::max);
            travel += centre * report.dt;
            assert!(
                (0..p.len()).all(|i| p.pos[i].x >= lo && p.pos[i].x < hi),
                "a particle outside the period at t = {}",
                sim.time()
            );
        }
        errors.push(profile_error(&sim, dx));
    }
    assert!(travel > 1.5 * (hi - lo), "the flow ran {travel} m");
    assert!(
        errors[0] < 0.03 && errors[1] < 0.03,
        "u(y) against the series, largest error over u_max: {:.4} at t = 0.1 s, {:.4} at t = 1 s",
        errors[0],
        errors[1]
    );
}
