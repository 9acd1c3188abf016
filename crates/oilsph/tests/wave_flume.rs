//! The numerical wave flume end to end: the paddle's velocity is the derivative of its
//! position through every integrator's steps, a short coarse flume makes regular waves of
//! the target height, and a flume run with gauges resumes bit for bit.

mod common;
use common::{oilsph, scratch};
use oilsph_core::bodies::Motion;
use oilsph_core::integrate::Scheme;
use oilsph_core::particles::Kind;
use oilsph_core::waves::analysis::zero_up_crossing;
use oilsph_core::Simulation;
use oilsph_io::case_file;
use std::path::Path;

/// A small flume: still water 0.2 m deep, a piston at x = 0, a damping zone one wavelength
/// long in front of the end wall at x = 2.8 m, and three gauges from half to three quarters
/// of a wavelength (3 to 4.5 depths) from the paddle. The numerics of the shipped wave
/// cases: h = 2 dx, four layers of free-slip wall particles (support 4 dx) with the wall
/// pressure extrapolated from the fluid (Adami et al. 2012), and no density diffusion.
const FLUME: &str = r#"
name = "test_flume"

[domain]
min = [-0.5, -0.2]
max = [3.1, 0.6]

[resolution]
dx = 0.0125
h_factor = 2.0

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 14.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [2.8, 0.2]

[[walls]]
points = [[0.0, 0.0], [0.0, 0.4]]
layers = 4
slip = "free_slip"

[[walls]]
points = [[-0.3, 0.0], [2.8, 0.0], [2.8, 0.4]]
layers = 4
slip = "free_slip"

[wavemaker]
wall = 0
wave = "regular"
height = 0.04
period = 1.0
depth = 0.2
ramp = 1.0

[[damping]]
from = 1.6
to = 2.8

[gauges]
x = [0.6, 0.75, 0.9]
still_level = 0.2
interval = 0.02

[physics]
artificial_viscosity = 0.01
density_diffusion = "none"
shepard_every = 0
boundary = "adami"

[time]
end = 5.5
integrator = "verlet"
"#;

fn flume(overrides: &[&str]) -> Simulation {
    let ov: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    case_file::parse(FLUME, Path::new("test_flume.toml"), &ov)
        .expect("the flume parses")
        .simulation()
        .expect("the flume validates")
}

#[test]
fn paddle_velocity_is_the_derivative_of_its_position_for_every_integrator() {
    for scheme in [
        Scheme::PredictorCorrector,
        Scheme::Symplectic,
        Scheme::Verlet,
    ] {
        let name = format!(
            "time.integrator={}",
            serde_json::to_value(scheme).unwrap().as_str().unwrap()
        );
        // No ramp, so that the paddle moves from the first step.
        let mut sim = flume(&["resolution.dx=0.05", "wavemaker.ramp=0.0", name.as_str()]);
        let paddle = sim.bodies().index("paddle").expect("a paddle body");
        let Motion::Prescribed(motion) = sim.bodies().list[paddle].motion.clone() else {
            panic!("the paddle does not move");
        };
        let displacement = |t: f64| motion.pose(t).offset.x;
        let velocity = |t: f64| motion.twist(t).velocity.x;
        let (lo, hi) = (0..=10_000)
            .map(|k| displacement(k as f64 * 1e-4))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
        let half_stroke = 0.5 * (hi - lo);
        let sigma = 2.0 * std::f64::consts::PI; // T = 1 s
                                                // One paddle particle, followed by id through the reordering.
        let id = (0..sim.particles.len())
            .find(|&i| {
                sim.particles.kind[i] == Kind::Boundary && sim.particles.body[i] == paddle as u16
            })
            .map(|i| sim.particles.id[i])
            .expect("paddle particles");
        let state = |sim: &Simulation| {
            let p = &sim.particles;
            let i = p.id.iter().position(|&k| k == id).unwrap();
            (sim.time(), p.pos[i].x, p.vel[i].x, p.home[i].x)
        };
        let mut last = state(&sim);
        // At t = 0 the velocity is already U(0) = (S/2) σ, not zero.
        assert!(
            last.2 > 0.01 && last.2 == velocity(0.0),
            "{scheme:?}: {last:?}"
        );
        for _ in 0..40 {
            sim.step().expect("stable");
            let now = state(&sim);
            let (t0, x0, u0, _) = last;
            let (t1, x1, u1, home) = now;
            // Position and velocity are those of the motion at the state's time...
            assert_eq!(x1, home + displacement(t1), "{scheme:?} at t = {t1}");
            assert_eq!(u1, velocity(t1), "{scheme:?} at t = {t1}");
            // ... and the velocity is the derivative of the position through the step:
            // (X1 − X0)/Δt − (U0 + U1)/2 = −Δt² U''(ξ)/12 (trapezoidal rule), with
            // |U''| ≤ (S/2) σ³ for X = (S/2) sin σt.
            let fd = (x1 - x0) / (t1 - t0);
            let bound = 1.05 * (t1 - t0).powi(2) * half_stroke * sigma.powi(3) / 12.0 + 1e-12;
            assert!(
                (fd - 0.5 * (u0 + u1)).abs() <= bound,
                "{scheme:?}: dx/dt = {fd}, mean U = {}",
                0.5 * (u0 + u1)
            );
            last = now;
        }
        assert!(
            last.1 > last.3,
            "{scheme:?}: the paddle has not moved forward"
        );
    }
}

#[test]
fn short_coarse_flume_makes_waves_of_the_target_height() {
    // H = 0.04 m, T = 1 s in d = 0.2 m: L = 1.21 m, c_g = 0.93 m/s; H/dx = 3.2. The full
    // wave train has passed the gauges by t = 1 + 0.9/0.93 < 2.0 s (ramp, travel); analyse
    // from t = 2 s to the end at 5.5 s. The mean over the three gauges evens out what the
    // damping zone still reflects.
    let mut sim = flume(&[]);
    let g = sim.gauges().expect("gauges").clone();
    let mut t = vec![sim.time()];
    let mut eta: Vec<Vec<f64>> = sim
        .gauge_elevations()
        .into_iter()
        .map(|e| vec![e])
        .collect();
    let mut next = 0.02;
    while sim.time() < 5.5 {
        sim.step().expect("the flume stays stable");
        if sim.time() >= next {
            t.push(sim.time());
            for (k, e) in sim.gauge_elevations().into_iter().enumerate() {
                eta[k].push(e);
            }
            next += 0.02;
        }
    }
    let mut heights = Vec::new();
    for (k, x) in g.x.iter().enumerate() {
        let s = zero_up_crossing(&t, &eta[k], 2.0, 5.5).expect("waves at the gauge");
        eprintln!("x = {x} m: {s:?}");
        assert!(s.waves >= 2, "x = {x}: {s:?}");
        assert!((s.period - 1.0).abs() < 0.05, "x = {x}: {s:?}");
        heights.push(s.height);
    }
    let mean = heights.iter().sum::<f64>() / heights.len() as f64;
    assert!(
        (mean - 0.04).abs() < 0.2 * 0.04,
        "mean height {mean} m over the gauges {heights:?}, target 0.04 m"
    );
}

#[test]
fn flume_run_with_gauges_resumes_bit_exact() {
    let dir = scratch("flume_resume");
    let case = dir.join("flume.toml");
    std::fs::write(&case, FLUME).unwrap();
    let case = case.to_str().unwrap();
    let full = dir.join("full");
    let part = dir.join("part");
    let run = |end: &str, out: &Path, resume: bool| {
        let mut args = vec![
            "run",
            case,
            "--quiet",
            "--dx",
            "0.05",
            "--end-time",
            end,
            "--set",
            "output.interval=0.1",
            "--set",
            "wavemaker.ramp=0.2",
            "--out",
            out.to_str().unwrap(),
        ];
        if resume {
            args.push("--resume");
        }
        let o = oilsph().args(&args).output().expect("oilsph runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    run("0.6", &full, false);
    run("0.3", &part, false);
    // A row written after the checkpoint (as by a run killed between a flush and the next
    // checkpoint) must be dropped on resume.
    let g = part.join("gauges.csv");
    let mut text = std::fs::read_to_string(&g).unwrap();
    text.push_str("0.45,9.0,9.0,9.0\n");
    std::fs::write(&g, text).unwrap();
    run("0.6", &part, true);
    let a = std::fs::read_to_string(full.join("gauges.csv")).unwrap();
    let b = std::fs::read_to_string(part.join("gauges.csv")).unwrap();
    assert!(a.starts_with("t,x=0.600,x=0.750,x=0.900\n"), "{a}");
    assert!(a.lines().count() > 25, "{a}");
    assert_eq!(a, b, "gauges.csv differs after resume");
    let last = |d: &Path| std::fs::read(d.join("snap_00006.vtu")).unwrap();
    assert!(
        last(&full) == last(&part),
        "final snapshot differs after resume"
    );
    // Waves were made: the gauges moved.
    let table = oilsph_io::gauges::read(&full.join("gauges.csv")).unwrap();
    let moved = table.eta[0].iter().map(|e| e.abs()).fold(0.0, f64::max);
    assert!(
        moved > 0.002,
        "the surface at x = 0.6 m did not move: {moved}"
    );
}
