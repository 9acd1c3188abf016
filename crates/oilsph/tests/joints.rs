//! Joints: a plate hinged under a fixed disc deep in still water, pushed sideways,
//! settles where the moments about the hinge balance (push, weight, the water's load as
//! the run measures it, the spring), with the hinge's force closing the plate's force
//! balance, the hinge shut, and the angle near the spring's law; the run gives the same
//! bits with one thread and two and after a resume; bad joints are clear errors.

use oilsph_core::Simulation;
use oilsph_io::case_file;
use std::path::Path;

fn parse(text: &str) -> Simulation {
    case_file::parse(text, Path::new("joints.toml"), &[])
        .expect("the case parses")
        .simulation()
        .expect("the case validates")
}

/// Still water 0.8 m deep in a tank 2 m wide; a fixed disc (radius 0.1 m) centred at
/// (1.0, 0.5) and, hinged at its lowest point (y = 0.4 m), a plate 0.3 m long, 0.04 m thick,
/// of the water's density, pushed along +x at its centre by `force` N/m; spring k N m/rad,
/// damper 20 N m s/rad.
fn hinged(dx: f64, force: f64, k: f64, extra: &str) -> String {
    format!(
        r#"
name = "hinged_plate"
[domain]
min = [-0.1, -0.1]
max = [2.1, 1.3]
[resolution]
dx = {dx}
[[phases]]
name = "water"
rho0 = 1000.0
c0 = 25.0
[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [2.0, 0.8]
[[walls]]
points = [[0.0, 1.2], [0.0, 0.0], [2.0, 0.0], [2.0, 1.2]]
layers = 2
[[bodies]]
name = "float"
shape = "circle"
center = [1.0, 0.5]
radius = 0.1
[[bodies]]
name = "skirt"
shape = "plate"
from = [1.0, 0.4]
to = [1.0, 0.1]
thickness = 0.04
motion = {{ kind = "free", density = 1000.0, force = [{force}, 0.0] }}
[[joints]]
name = "hinge"
bodies = ["float", "skirt"]
at = [1.0, 0.4]
stiffness = {k}
damping = 20.0
[physics]
artificial_viscosity = 0.02
density_diffusion = "fourtakas"
{extra}
"#
    )
}

#[test]
fn a_pushed_hinged_plate_settles_where_the_moments_balance() {
    let (force, k, lever) = (60.0, 90.0, 0.15);
    let mut sim = parse(&hinged(0.02, force, k, "[time]\nend = 2.0"));
    let skirt = sim.bodies().index("skirt").unwrap();
    let hinge = oilsph_core::math::Vector::new(1.0, 0.4);
    let weight = 1000.0 * 0.3 * 0.04 * 9.81;
    let (mut angle, mut n, mut gap) = (0.0, 0.0, 0.0_f64);
    let (mut moments, mut fx, mut fy) = (0.0, 0.0, 0.0);
    while sim.time() < 2.0 {
        sim.step().expect("stable");
        let b = sim.bodies();
        let j = &b.joints[0];
        gap = gap.max(j.gap);
        if sim.time() >= 1.5 {
            let body = &b.list[skirt];
            let c = body.state.position;
            let arm = c - hinge;
            // About the hinge: the push and the weight at the centre of mass, the water's
            // force there with its moment about the centre of mass, the spring.
            let water = arm.perp_dot(body.load.force) + body.load.moment;
            let push = arm.perp_dot(oilsph_core::math::Vector::new(force, 0.0));
            let gravity = arm.perp_dot(oilsph_core::math::Vector::new(0.0, -weight));
            moments += push + gravity + water + j.moment;
            fx += j.force.x + force + body.load.force.x;
            fy += j.force.y - weight + body.load.force.y;
            angle += body.state.angle;
            n += 1.0;
        }
    }
    let (angle, moments, fx, fy) = (angle / n, moments / n, fx / n, fy / n);
    let push = force * lever;
    assert!(
        moments.abs() < 0.05 * push,
        "the moments about the hinge leave {moments} N m/m (the push gives {push})"
    );
    assert!(
        fx.abs() < 0.05 * force && fy.abs() < 0.05 * force,
        "the hinge does not close the force balance: ({fx}, {fy}) N/m left"
    );
    // The spring's law k θ = F l cos θ, the water's moment aside: measured 14% short at this
    // resolution (the water's pressure on the plate near the disc it hangs from, which
    // physically acts on the disc; docs/case-format.md, "Joints").
    let mut expected: f64 = 0.0;
    for _ in 0..50 {
        expected = force * lever * expected.cos() / k;
    }
    assert!(
        (angle / expected - 1.0).abs() < 0.25,
        "settled at {:.3} degrees, the spring holds the push at {:.3}",
        angle.to_degrees(),
        expected.to_degrees()
    );
    assert!(gap < 1e-4 * 0.02, "the hinge opened by {gap} m");
}

#[test]
fn a_hinged_run_resumes_bit_for_bit_with_any_thread_count() {
    for scheme in ["predictor_corrector", "verlet"] {
        let text = hinged(
            0.04,
            60.0,
            90.0,
            &format!("[time]\nend = 1.0\nintegrator = \"{scheme}\""),
        );
        let steps = 100;
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut sim = parse(&text);
                for _ in 0..steps {
                    sim.step().expect("stable");
                }
                sim
            })
        };
        let one = run(1);
        let two = run(2);
        assert!(one.particles.pos == two.particles.pos, "{scheme}: threads");
        assert_eq!(one.bodies().states(), two.bodies().states(), "{scheme}");
        let s = one.bodies().states()[one.bodies().index("skirt").unwrap()];
        assert!(s.angle != 0.0, "{scheme}: the skirt did not move");
        let mut first = parse(&text);
        for _ in 0..steps / 2 {
            first.step().unwrap();
        }
        let mut resumed = parse(&text);
        resumed.restore(first.checkpoint()).unwrap();
        for _ in steps / 2..steps {
            resumed.step().unwrap();
        }
        assert!(
            resumed.particles.pos == two.particles.pos,
            "{scheme}: resume"
        );
        assert_eq!(resumed.bodies().states(), two.bodies().states(), "{scheme}");
    }
}

fn error_of(text: &str) -> String {
    match case_file::parse(text, Path::new("bad.toml"), &[]) {
        Ok(c) => match c.simulation() {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => e.to_string(),
        },
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_joints_are_clear_errors() {
    let good = hinged(0.04, 60.0, 90.0, "[time]\nend = 1.0");
    parse(&good);
    let cases = [
        (
            good.replace(
                "bodies = [\"float\", \"skirt\"]",
                "bodies = [\"float\", \"flap\"]",
            ),
            "joints[0].bodies",
            "no wall or body \"flap\"",
        ),
        (
            good.replace(
                "bodies = [\"float\", \"skirt\"]",
                "bodies = [\"skirt\", \"skirt\"]",
            ),
            "joints[0].bodies",
            "to itself",
        ),
        (
            good.replace(
                "kind = \"free\", density = 1000.0, force = [60, 0.0]",
                "kind = \"fixed\"",
            ),
            "joints[0].bodies",
            "moves nothing",
        ),
        (
            good.replace(
                "density = 1000.0,",
                "density = 1000.0, lock = [\"x\", \"y\", \"theta\"],",
            ),
            "joints[0].bodies",
            "moves nothing",
        ),
        (
            good.replace("at = [1.0, 0.4]", "at = [1.0, 0.3]"),
            "joints[0].at",
            "outside \"float\"",
        ),
        (
            good.replace("stiffness = 90", "stiffness = -90"),
            "joints[0].stiffness",
            "zero or positive",
        ),
        (
            good.replace("name = \"hinge\"", "name = \"skirt\""),
            "joints[0].name",
            "already used",
        ),
        (
            good.replace("damping = 20.0", "damping = 20.0\nlimit = 5.0"),
            "limit",
            "unknown field",
        ),
    ];
    for (text, field, what) in cases {
        assert_ne!(text, good, "the replacement for {field} changed nothing");
        let msg = error_of(&text);
        assert!(
            msg.contains(field) && msg.contains(what),
            "expected an error at {field} ({what}), got: {msg}"
        );
    }
    // Two free bodies hinged together are released together.
    let two_free = good
        .replace(
            "center = [1.0, 0.5]\nradius = 0.1\n",
            "center = [1.0, 0.5]\nradius = 0.1\nmotion = { kind = \"free\", density = 500.0, start = 0.5 }\n",
        );
    assert!(error_of(&two_free).contains("released together"));
}
