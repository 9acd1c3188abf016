//! A domain periodic in x: `cases/poiseuille.toml`, plane Poiseuille flow between two
//! no-slip walls driven by a body force along x (Morris, Fox & Zhu 1997, section 4.1),
//! against the series solution of the start-up flow. The fluid runs through the periodic
//! ends about twice over the test, so a missing image neighbour or a position left outside
//! the period shows as a wrong profile or a particle outside the domain; walls that slip
//! (their own zero velocity in the laminar viscosity, as dynamic boundary particles have)
//! run 15–17% too fast.

mod common;
use oilsph_core::particles::Kind;
use oilsph_io::case_file;
use oilsph_io::state::ParticleState;
use oilsph_validate::validations::poiseuille::{channel, TOLERANCE};

#[test]
fn poiseuille_flow_through_the_periodic_ends_follows_the_series_solution() {
    let case = case_file::load(&common::case_path("poiseuille"), &[]).expect("case loads");
    let c = channel(&case).expect("a bed and a lid");
    let dx = case.spec.resolution.dx;
    let mut sim = case.simulation().expect("the channel validates");
    let (lo, hi) = (case.spec.domain.min[0], case.spec.domain.max[0]);
    let n_fluid = (0..sim.particles.len())
        .filter(|&i| sim.particles.kind[i] == Kind::Fluid)
        .count();
    let (columns, rows) = (((hi - lo) / dx).round(), (c.gap / dx).round());
    assert_eq!(
        n_fluid as f64,
        columns * rows,
        "{columns} columns of {rows} rows: no duplicate at the ends"
    );
    // The centre line's travel, summed over the steps: more than one period.
    let mut travel = 0.0;
    let mut errors = Vec::new();
    let end = case.spec.time.end;
    for t_check in [0.1 * end, end] {
        while sim.time() < t_check - 1e-12 {
            let report = sim.step().expect("the channel stays stable");
            let p = &sim.particles;
            let centre = (0..p.len())
                .filter(|&i| {
                    p.kind[i] == Kind::Fluid && (p.pos[i].y - c.bed - 0.5 * c.gap).abs() < dx
                })
                .map(|i| p.vel[i].x)
                .fold(0.0, f64::max);
            travel += centre * report.dt;
            assert!(
                (0..p.len()).all(|i| p.pos[i].x >= lo && p.pos[i].x < hi),
                "a particle outside the period at t = {}",
                sim.time()
            );
        }
        let s = ParticleState::from_particles(&sim.particles, sim.time());
        errors.push(c.worst(&c.profile(&s, dx), sim.time()));
    }
    assert!(travel > 1.5 * (hi - lo), "the flow ran {travel} m");
    assert!(
        errors.iter().all(|&e| e < TOLERANCE),
        "u(y) against the series, largest error over u_max: {:.4} early, {:.4} steady",
        errors[0],
        errors[1]
    );
}

/// The same channel with dynamic walls (the no-slip line half a dx behind each wall):
/// the steady flow runs well over the tolerance too fast, so the test above can fail.
#[test]
fn dynamic_walls_let_the_poiseuille_flow_slip() {
    let over: Vec<String> = [
        "walls.0.boundary=\"dynamic\"",
        "walls.1.boundary=\"dynamic\"",
    ]
    .map(String::from)
    .to_vec();
    let case = case_file::load(&common::case_path("poiseuille"), &over).expect("case loads");
    let c = channel(&case).unwrap();
    let dx = case.spec.resolution.dx;
    let mut sim = case.simulation().unwrap();
    while sim.time() < case.spec.time.end - 1e-12 {
        sim.step().expect("the channel stays stable");
    }
    let s = ParticleState::from_particles(&sim.particles, sim.time());
    let profile = c.profile(&s, dx);
    let worst = c.worst(&profile, sim.time());
    let centre = profile
        .iter()
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        worst > 0.1 && centre > 1.1 * c.u_max(),
        "dynamic walls: error {worst:.4}, centre {centre:.4} m/s"
    );
}
