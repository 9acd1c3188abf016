//! Hydrostatic tank at low resolution, released at uniform density so that it has to settle:
//! the kinetic energy of the start-up oscillation decays, then P ≈ ρ g (H − y) at mid-depth
//! and near the bed and nobody has left the tank.

mod common;
use oilsph_core::diagnostics;
use oilsph_core::particles::Kind;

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
