//! A buoyancy-driven interface instability (Rayleigh 1883; Taylor 1950; Chandrasekhar 1961,
//! ch. X): water over oil, periodic in x over one wavelength, released from rest
//! (`tests/data/rayleigh_taylor_periodic.toml`, dx 0.02 m, 50 particles per wavelength,
//! a₀ = one dx). In linear theory the interface's displacement grows as a₀ (cosh nt − 1),
//! n = √(A g k) = 1.80 s⁻¹. The particles are followed from their initial positions: the
//! cos kx part of the vertical displacement of the two rows at the interface against
//! theory at t = 0.8 s (nt = 1.44, the amplitude 2.2 a₀, still linear). On the staggered
//! lattice they keep 0.80 of theory's displacement; filled on the square lattice the same
//! case keeps 0.68 (the interface held back, docs/validation.md, "Interface instability
//! growth"), and a missing buoyancy (no growth) or a wrong sign of the pressure term fails
//! by far. (The staggered lattice is not at rest by itself, its rows rearrange; the test
//! holds the interface's growth on it, not a claim that it is the cure.)

mod common;
use oilsph_core::particles::Kind;
use oilsph_core::Simulation;
use oilsph_io::case_file;
use std::f64::consts::PI;

const END: f64 = 0.8;

fn simulation(overrides: &[&str]) -> Simulation {
    let path = common::root().join("crates/oilsph/tests/data/rayleigh_taylor_periodic.toml");
    let ov: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    case_file::load(&path, &ov)
        .expect("case loads")
        .simulation()
        .expect("case validates")
}

/// The interface rows' displacement at `END` over linear theory's.
fn growth_over_theory(mut sim: Simulation) -> f64 {
    let (dx, k, n) = (sim.case.dx, 2.0 * PI, (0.1 / 1.9 * 9.81 * 2.0 * PI).sqrt());
    // a₀: the case's `wave` monitor (the wave's part of the oil's thickness in
    // 0.3 < y < 0.7) on the lattice as filled, whose rows quantise the polygon's 2 cm.
    let a0 = sim.monitor_values()[0];
    assert!((a0 - 0.02).abs() < 0.004, "a₀ = {a0} m on the lattice");
    while sim.time() < END - 1e-9 {
        sim.step().expect("the interface stays stable");
    }
    let p = &sim.particles;
    let rows: Vec<usize> = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Fluid && (p.home[i].y - 0.5).abs() < dx)
        .collect();
    assert_eq!(rows.len(), 100, "two rows of 50 at the interface");
    let b = 2.0 / rows.len() as f64
        * rows
            .iter()
            .map(|&i| (p.pos[i].y - p.home[i].y) * (k * p.home[i].x).cos())
            .sum::<f64>();
    b / (a0 * ((n * sim.time()).cosh() - 1.0))
}

#[test]
fn a_rayleigh_taylor_interface_on_the_staggered_lattice_grows_near_linear_theory() {
    let r = growth_over_theory(simulation(&[]));
    assert!(
        (0.75..1.1).contains(&r),
        "the interface rows moved {r:.3} of linear theory's a₀ (cosh nt − 1) by t = {END} s"
    );
}

/// The staggered lattice fills the period with as many particles as the square one, every
/// other row shifted by dx/2, none on the periodic end.
#[test]
fn the_staggered_lattice_shifts_every_other_row_by_half_a_spacing() {
    let dx = 0.02;
    let fluid = |sim: &Simulation| {
        let p = &sim.particles;
        (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid)
            .map(|i| p.pos[i])
            .collect::<Vec<_>>()
    };
    let square = fluid(&simulation(&["resolution.lattice=\"square\""]));
    let staggered = fluid(&simulation(&[]));
    assert_eq!(square.len(), staggered.len());
    for r in &staggered {
        let row = (r.y / dx - 0.5).round() as i64;
        let offset = 0.5 + 0.5 * row.rem_euclid(2) as f64;
        let column = r.x / dx - offset;
        assert!(
            (column - column.round()).abs() < 1e-9,
            "{r} off its row's lattice"
        );
        assert!((0.0..1.0).contains(&r.x), "{r} outside the period");
    }
    for r in &square {
        let column = r.x / dx - 0.5;
        assert!(
            (column - column.round()).abs() < 1e-9,
            "{r} off the square lattice"
        );
    }
}
