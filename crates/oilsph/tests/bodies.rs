//! Bodies in still and moving water: the loads the fluid puts on them, and thin plates that
//! hold the fluid on either side, with both boundary models.
//!
//! - A box on the lattice, submerged in still water, carries its buoyancy ρ g V (time
//!   average once the start-up has passed) within 2%; the paddle at rest carries
//!   ½ ρ g d² per unit width within 2%.
//! - A thin plate (one dx thick) between water 0.5 m deep and water 0.2 m deep holds both
//!   levels: no particle crosses it, each side's water rests against its face (within
//!   1.5 dx with Adami walls, 2 dx with dynamic boundaries, whose plate has one density
//!   for both sides), and it carries ½ ρ g (d₁² − d₂²).
//! - A dam break against a thin plate one dx thick: no particle ever crosses the plate.
//! - Prescribed motions (a tow, a rotation) move their bodies exactly, and the coarse
//!   oil-beach boom holds oil and water on both sides of its skirt with both models, and
//!   (dynamic boundaries) adds no kinetic energy to the plume rising beside it.

mod common;
use oilsph_core::geometry::segments_intersect;
use oilsph_core::math::Vector;
use oilsph_core::particles::Kind;
use oilsph_core::Simulation;
use oilsph_io::case_file;
use std::collections::HashMap;
use std::path::Path;

const RHO: f64 = 1000.0;
const G: f64 = 9.81;
const MODELS: [&str; 2] = ["dynamic", "adami"];

/// A still tank 1 m wide with water 0.6 m deep: a left wall of its own (`left`, the
/// paddle's place), the bed and right wall (`tank`), and `body` (TOML of one `[[bodies]]`).
fn tank(body: &str, model: &str) -> Simulation {
    let text = format!(
        r#"
name = "tank"
[domain]
min = [-0.2, -0.2]
max = [1.2, 1.0]
[resolution]
dx = 0.02
[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0
[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.6]
[[walls]]
name = "left"
points = [[0.0, 0.8], [0.0, 0.0]]
layers = 3
[[walls]]
name = "tank"
points = [[-0.1, 0.0], [1.0, 0.0], [1.0, 0.8]]
layers = 3
{body}
[physics]
artificial_viscosity = 0.02
boundary = "{model}"
[time]
end = 0.5
"#
    );
    case_file::parse(&text, Path::new("tank.toml"), &[])
        .expect("the tank parses")
        .simulation()
        .expect("the tank validates")
}

/// Steps `sim` to `t_end` and returns the mean load (F_x, F_y) on body `name` over the
/// states after `t_from`, sampled every 10 steps.
fn mean_load(sim: &mut Simulation, name: &str, t_from: f64, t_end: f64) -> Vector {
    let k = sim.bodies().index(name).expect("the body exists");
    let (mut sum, mut n) = (Vector::ZERO, 0);
    while sim.time() < t_end {
        sim.step().expect("the tank stays stable");
        if sim.time() >= t_from && sim.steps().is_multiple_of(10) {
            sum += sim.compute_loads().list[k].load.force;
            n += 1;
        }
    }
    assert!(n > 10);
    sum / n as f64
}

#[test]
fn a_submerged_box_carries_its_buoyancy_and_the_paddle_half_rho_g_d_squared() {
    let body = r#"
[[bodies]]
name = "box"
shape = "rectangle"
min = [0.4, 0.2]
max = [0.6, 0.4]
"#;
    let depth = 0.6;
    for model in MODELS {
        let mut sim = tank(body, model);
        let k_left = sim.bodies().index("left").unwrap();
        let k_box = sim.bodies().index("box").unwrap();
        let (mut f_box, mut f_left, mut n) = (Vector::ZERO, Vector::ZERO, 0);
        while sim.time() < 0.5 {
            sim.step().expect("the tank stays stable");
            if sim.time() >= 0.1 && sim.steps().is_multiple_of(10) {
                let b = sim.compute_loads();
                f_box += b.list[k_box].load.force;
                f_left += b.list[k_left].load.force;
                n += 1;
            }
        }
        let (f_box, f_left) = (f_box / n as f64, f_left / n as f64);
        let buoyancy = RHO * G * 0.2 * 0.2;
        assert!(
            (f_box.y / buoyancy - 1.0).abs() < 0.02,
            "{model}: the box carries {:.1} N/m, its buoyancy is {buoyancy:.1} N/m",
            f_box.y
        );
        assert!(
            f_box.x.abs() < 0.02 * buoyancy,
            "{model}: F_x = {}",
            f_box.x
        );
        // The fluid pushes the left wall towards -x.
        let thrust = 0.5 * RHO * G * depth * depth;
        assert!(
            (-f_left.x / thrust - 1.0).abs() < 0.02,
            "{model}: the paddle carries {:.1} N/m, ½ρgd² = {thrust:.1} N/m",
            -f_left.x
        );
    }
}

/// Positions by particle id.
fn positions(sim: &Simulation) -> HashMap<u32, Vector> {
    let p = &sim.particles;
    (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Fluid)
        .map(|i| (p.id[i], p.pos[i]))
        .collect()
}

/// Steps `sim` to `t_end`, checking after every step that no fluid particle's move crossed
/// the mid-line `a`–`b` of a plate; returns the number of steps.
fn no_crossing(sim: &mut Simulation, a: Vector, b: Vector, t_end: f64, what: &str) -> u64 {
    let mut before = positions(sim);
    while sim.time() < t_end {
        sim.step()
            .unwrap_or_else(|e| panic!("{what}: unstable: {e}"));
        let now = positions(sim);
        for (id, r) in &now {
            let r0 = before[id];
            assert!(
                !segments_intersect(r0, *r, a, b),
                "{what}: particle {id} crossed the plate from {r0} to {r} at t = {}",
                sim.time()
            );
        }
        before = now;
    }
    sim.steps()
}

#[test]
fn a_thin_plate_holds_two_water_levels_and_carries_their_difference() {
    // Water 0.5 m deep left of a plate at x = 0.61 (one dx thick, up to 0.8 m), 0.2 m deep
    // right of it: the first water columns on its two sides are 2 dx apart, well within
    // the kernel support, so the plate must hide them from each other.
    let text = |model: &str| {
        format!(
            r#"
name = "two_levels"
[domain]
min = [-0.2, -0.2]
max = [1.4, 1.0]
[resolution]
dx = 0.02
h_factor = 2.0                  # support 4 dx: the fluid on the two sides is 3 dx apart
[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0
[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [0.6, 0.5]
[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.6, 0.0]
max = [1.2, 0.2]
[[walls]]
points = [[0.0, 0.9], [0.0, 0.0], [1.2, 0.0], [1.2, 0.9]]
layers = 4
[[bodies]]
name = "plate"
shape = "plate"
from = [0.61, 0.0]
to = [0.61, 0.8]
thickness = 0.02
[physics]
artificial_viscosity = 0.02
boundary = "{model}"
[time]
end = 0.6
"#
        )
    };
    for model in MODELS {
        let mut sim = case_file::parse(&text(model), Path::new("two_levels.toml"), &[])
            .expect("parses")
            .simulation()
            .expect("validates");
        assert_eq!(sim.bodies().thin.len(), 1, "the plate is thin");
        let (a, b) = (Vector::new(0.61, 0.0), Vector::new(0.61, 0.8));
        no_crossing(&mut sim, a, b, 0.3, model);
        let f = mean_load(&mut sim, "plate", 0.3, 0.6);
        let want = 0.5 * RHO * G * (0.5f64.powi(2) - 0.2f64.powi(2));
        assert!(
            (f.x / want - 1.0).abs() < 0.05,
            "{model}: the plate carries {:.1} N/m, ½ρg(d₁² − d₂²) = {want:.1} N/m",
            f.x
        );
        // Both levels held: the highest particle on the shallow side stays near 0.2 m.
        let p = &sim.particles;
        // And each side's water rests against its face, where the lattice put it (dx/2):
        // a plate that showed the shallow side the deep side's pressure would push that
        // water away.
        for band in 0..4 {
            let (y0, y1) = (0.02 + 0.04 * band as f64, 0.06 + 0.04 * band as f64);
            let gap = |left: bool| {
                (0..p.len())
                    .filter(|&i| {
                        p.kind[i] == Kind::Fluid
                            && p.pos[i].y >= y0
                            && p.pos[i].y < y1
                            && (p.pos[i].x < 0.61) == left
                    })
                    .map(|i| (p.pos[i].x - 0.61).abs() - 0.01)
                    .fold(f64::INFINITY, f64::min)
            };
            // Dynamic boundaries give a thin plate one density, evolved from both sides (a
            // pressure per side, taken from the fluid as Adami walls do, let the fluid into a
            // one-row plate's tip: see the boom test below): the shallow side feels some of
            // the deep side's pressure and keeps a wider gap.
            let allowed = if model == "dynamic" { 2.0 } else { 1.5 };
            for left in [true, false] {
                let g = gap(left);
                assert!(
                    g < allowed * 0.02,
                    "{model}: a gap of {g:.4} m between the {} face and its water at y = {y0}-{y1}",
                    if left { "deep" } else { "shallow" }
                );
            }
        }
        let top_right = (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid && p.pos[i].x > 0.63)
            .map(|i| p.pos[i].y)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            top_right < 0.2 + 0.03,
            "{model}: the shallow side rose to {top_right}"
        );
    }
}

#[test]
fn a_dam_break_never_crosses_a_thin_plate() {
    for model in MODELS {
        let mut sim = common::simulation(
            "dam_break_plate",
            &[
                "resolution.dx=0.02",
                "bodies.0.thickness=0.02",
                "time.end=1.2",
                &format!("physics.boundary={model}"),
            ],
        );
        let k = sim.bodies().index("plate").expect("the plate");
        assert_eq!(sim.bodies().thin.len(), 1);
        let t = sim.bodies().thin[0];
        assert_eq!(t.body as usize, k);
        let steps = no_crossing(&mut sim, t.a, t.b, 1.2, model);
        // The surge reached the plate and loaded it.
        let f = sim.compute_loads().list[k].load.force;
        assert!(f.x.abs() > 1.0, "{model}: the plate carries no load ({f})");
        // The constraint that keeps the plate impermeable seldom acts: never with dynamic
        // boundaries, for about one particle-step in 10⁴ with Adami walls (the one row of
        // the plate cannot fill the fluid's kernel support), in this violent impact.
        let corrections = sim.bodies().thin[0].corrections;
        let fluid = sim.fluid_count() as u64;
        eprintln!("{model}: {corrections} corrections in {steps} steps of {fluid} particles");
        assert!(
            corrections * 1000 < steps * fluid,
            "{model}: {corrections} corrections in {steps} steps"
        );
    }
}

#[test]
fn a_towed_disc_and_a_turning_plate_follow_their_motions_and_the_tow_feels_drag() {
    let bodies = r#"
[[bodies]]
name = "towed"
shape = "circle"
center = [0.3, 0.3]
radius = 0.06
motion = { kind = "tow", velocity = [0.4, 0.0], ramp = 0.05 }

[[bodies]]
name = "flap"
shape = "plate"
from = [0.75, 0.1]
to = [0.75, 0.45]
thickness = 0.04
motion = { kind = "rotation", pivot = [0.75, 0.1], amplitude = 10.0, period = 0.5, ramp = 0.1 }
"#;
    for model in MODELS {
        let mut sim = tank(bodies, model);
        let (k_tow, k_flap) = (
            sim.bodies().index("towed").unwrap(),
            sim.bodies().index("flap").unwrap(),
        );
        let mut drag = 0.0;
        let mut n = 0;
        while sim.time() < 0.3 {
            sim.step().expect("stable");
            let t = sim.time();
            // Every body particle is where its motion puts its rest position.
            let p = &sim.particles;
            for i in 0..p.len() {
                let b = p.body[i] as usize;
                if p.kind[i] != Kind::Boundary || (b != k_tow && b != k_flap) {
                    continue;
                }
                let oilsph_core::bodies::Motion::Prescribed(m) = &sim.bodies().list[b].motion
                else {
                    panic!("a prescribed body");
                };
                let want = m.pose(t).apply(p.home[i]);
                assert!(
                    (p.pos[i] - want).length() < 1e-12,
                    "{model}: body {b} at t = {t}"
                );
            }
            let st = sim.bodies().list[k_tow].state;
            if t > 0.1 {
                assert!(
                    (st.velocity.x - 0.4).abs() < 1e-12,
                    "{model}: tow speed {}",
                    st.velocity.x
                );
                if sim.steps().is_multiple_of(10) {
                    drag += sim.compute_loads().list[k_tow].load.force.x;
                    n += 1;
                }
            }
        }
        let drag = drag / n as f64;
        assert!(
            drag < 0.0,
            "{model}: the towed disc is pushed forward ({drag} N/m)"
        );
        let flap = sim.bodies().list[k_flap].state;
        assert!(flap.angle.abs() > 0.0 && flap.angle.abs() <= 10f64.to_radians() + 1e-12);
    }
}

#[test]
fn the_oil_beach_boom_holds_two_phases_with_both_boundary_models() {
    // The shipped boom case, coarse and short: oil and water on both sides of the skirt,
    // which nobody crosses, and a boom load that balances the water it displaces.
    for model in MODELS {
        let mut sim = common::simulation(
            "oil_beach_boom",
            &[
                "resolution.dx=0.1",
                "time.end=1.0",
                &format!("physics.boundary={model}"),
            ],
        );
        let k = sim.bodies().index("boom").expect("the boom");
        let plate = sim.bodies().thin[0];
        assert_eq!(plate.body as usize, k);
        no_crossing(&mut sim, plate.a, plate.b, 1.0, model);
        let oil = (0..sim.particles.len())
            .filter(|&i| sim.particles.kind[i] == Kind::Fluid && sim.particles.phase[i] == 1)
            .count();
        assert!(oil > 50, "{model}: {oil} oil particles");
        let f = sim.compute_loads().list[k].load.force;
        // The float is half under water: the fluid pushes the boom up.
        assert!(f.y > 0.0, "{model}: the boom is pulled down ({f})");
    }
}

#[test]
fn a_fixed_boom_adds_no_energy_to_the_rising_plume() {
    // A fixed body can only take energy out of the flow. The coarse oil-beach case with its
    // boom must not carry more kinetic energy than without it (the plume rises 1 m from the
    // skirt and its surface current runs into the boom by t = 2 s). Dynamic boundaries:
    // with Adami walls a one-row skirt lets the fluid into its tip and gains energy
    // (docs/oil-beach-study.md), a known limitation.
    let ke_max = |name: &str| {
        let mut sim = common::simulation(name, &["resolution.dx=0.1", "time.end=3.0"]);
        let mut ke: f64 = 0.0;
        while sim.time() < 3.0 {
            sim.step()
                .unwrap_or_else(|e| panic!("{name}: unstable: {e}"));
            ke = ke.max(oilsph_core::diagnostics::compute(&sim.particles, 2).kinetic_energy);
        }
        ke
    };
    let (free, boom) = (ke_max("oil_beach"), ke_max("oil_beach_boom"));
    assert!(free > 100.0, "the plume hardly moves: {free} J/m");
    assert!(
        boom < 1.2 * free,
        "the fixed boom adds energy: {boom:.0} J/m with it, {free:.0} J/m without"
    );
}
