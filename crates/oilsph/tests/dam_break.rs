//! Dam break at low resolution: mass is conserved exactly, the surge front advances as in the
//! experiments of Martin & Moyce (1952), no particle leaves the tank.

mod common;
use oilsph_core::diagnostics;
use oilsph_core::particles::Kind;

fn front(sim: &oilsph_core::Simulation) -> f64 {
    let p = &sim.particles;
    (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Fluid && p.pos[i].y < 0.1)
        .map(|i| p.pos[i].x)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn dam_break_surge_front_and_mass() {
    let mut sim = common::simulation("dam_break_2d", &["resolution.dx=0.04", "time.end=0.5"]);
    let m0 = diagnostics::compute(&sim.particles, 1).phases[0].mass;
    let n0 = sim.fluid_count();
    let a = 1.0; // column width (m)
    let g: f64 = 9.81;
    let mut checks = vec![];
    let mut last_front = front(&sim);
    let mut next = 0.1;
    while sim.time() < 0.4 {
        sim.step().expect("the dam break stays stable");
        if sim.time() >= next {
            let x = front(&sim);
            assert!(
                x >= last_front - 1e-9,
                "front moved back: {x} < {last_front}"
            );
            last_front = x;
            checks.push((sim.time(), x));
            next += 0.1;
        }
    }
    let d = diagnostics::compute(&sim.particles, 1);
    assert_eq!(sim.fluid_count(), n0);
    assert_eq!(d.phases[0].mass, m0, "mass must be conserved exactly");
    // Martin & Moyce (1952), n² = 2: Z = x/a reaches ≈ 1.4 at T = t √(2g/a) ≈ 1, ≈ 2.2 at
    // T ≈ 2 and ≈ 3.1 at T ≈ 3 (read from their figure; SPH codes agree within ≈ 10%).
    let mm = |t_star: f64| -> f64 {
        let pts = [
            (0.0, 1.0),
            (1.0, 1.4),
            (1.5, 1.75),
            (2.0, 2.2),
            (2.5, 2.65),
            (3.0, 3.1),
        ];
        for w in pts.windows(2) {
            if t_star <= w[1].0 {
                let f = (t_star - w[0].0) / (w[1].0 - w[0].0);
                return w[0].1 + f * (w[1].1 - w[0].1);
            }
        }
        pts[pts.len() - 1].1
    };
    for (t, x) in checks {
        let t_star = t * (2.0 * g / a).sqrt();
        let z = x / a;
        let want = mm(t_star);
        assert!(
            (z - want).abs() < 0.2 * want,
            "front at t = {t:.3} s (T = {t_star:.2}): Z = {z:.3}, Martin & Moyce {want:.3}"
        );
    }
    for i in 0..sim.particles.len() {
        let r = sim.particles.pos[i];
        if sim.particles.kind[i] == Kind::Fluid {
            assert!(
                r.x > 0.0 && r.x < 4.0 && r.y > 0.0,
                "particle at {r} left the tank"
            );
        }
    }
}
