//! Free bodies and mooring lines: moved by the fluid inside the integrator's stages.
//!
//! - A disc pushed by a constant force in still fluid, inside a concentric circular tank,
//!   accelerates at F/(m + m_a) with the added mass of potential flow
//!   m_a = ρπR² (R_c² + R²)/(R_c² − R²) (Brennen 1982, concentric cylinders), not F/m.
//! - A box of density 500 released below its equilibrium settles at Archimedes' draft.
//! - A float on two catenary lines, pushed sideways by a constant force, settles about the
//!   offset at which its lines' quasi-static restoring force balances that force.
//! - A moored free body resumes bit for bit from a checkpoint (with the predictor–corrector
//!   and the Verlet schemes, whose previous rates are in the checkpoint) and gives the same
//!   bits with one thread and two.
//! - Bad free-body and mooring input is a clear error naming the key; a heavy body without
//!   a line is a warning.

mod common;
use oilsph_core::bodies::Motion;
use oilsph_core::Simulation;
use oilsph_io::case_file;
use oilsph_validate::validations::moored_float::static_offset;
use std::path::Path;

const RHO: f64 = 1000.0;

fn parse(text: &str) -> Simulation {
    case_file::parse(text, Path::new("free.toml"), &[])
        .expect("the case parses")
        .simulation()
        .expect("the case validates")
}

fn run_to(sim: &mut Simulation, t_end: f64, mut each: impl FnMut(&mut Simulation)) {
    while sim.time() < t_end {
        sim.step().expect("stable");
        each(sim);
    }
}

fn body<'a>(sim: &'a Simulation, name: &str) -> &'a oilsph_core::bodies::Body {
    let k = sim.bodies().index(name).expect("the body exists");
    &sim.bodies().list[k]
}

/// The least-squares slope of (t, y) pairs.
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (tm, ym) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, y)| (a + t / n, b + y / n));
    let num: f64 = points.iter().map(|(t, y)| (t - tm) * (y - ym)).sum();
    let den: f64 = points.iter().map(|(t, _)| (t - tm).powi(2)).sum();
    num / den
}

#[test]
fn a_pushed_disc_accelerates_with_the_added_mass_of_potential_flow() {
    let (r, rc, force) = (0.1, 0.5, 6.545);
    let n = 120;
    let wall: Vec<String> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            format!("[{:.9}, {:.9}]", rc * a.cos(), rc * a.sin())
        })
        .collect();
    let text = format!(
        r#"
name = "pushed_disc"
[domain]
min = [-0.6, -0.6]
max = [0.6, 0.6]
[resolution]
dx = 0.01
[[phases]]
name = "water"
rho0 = 1000.0
c0 = 10.0
[[fluid]]
shape = "circle"
phase = "water"
center = [0.0, 0.0]
radius = {rc}
[[walls]]
points = [{}]
closed = true
layers = 3
side = "left"
[[bodies]]
name = "disc"
shape = "circle"
center = [0.0, 0.0]
radius = {r}
motion = {{ kind = "free", density = 1000.0, lock = ["theta"], force = [{force}, 0.0] }}
[physics]
gravity = [0.0, 0.0]
artificial_viscosity = 0.02
[time]
end = 0.3
"#,
        wall.join(", ")
    );
    let mut sim = parse(&text);
    let mut u = Vec::new();
    run_to(&mut sim, 0.3, |s| {
        let b = body(s, "disc");
        // After the first acoustic passes (R_c / c0 = 0.05 s).
        if s.time() >= 0.1 {
            u.push((s.time(), b.state.velocity.x));
        }
        assert!(
            b.state.velocity.y.abs() < 1e-12,
            "nothing pushes the disc sideways"
        );
    });
    let a = slope(&u);
    let m = RHO * std::f64::consts::PI * r * r;
    let m_a = m * (rc * rc + r * r) / (rc * rc - r * r);
    let expected = force / (m + m_a);
    // dx = R/10: the fluid sees a disc slightly smaller than the body (6% here, halving
    // from dx = R/5; see docs/validation.md); without added mass a would be twice as large.
    assert!(
        (a - expected).abs() < 0.10 * expected,
        "a = {a} m/s2, potential flow {expected} (without added mass {})",
        force / m
    );
}

/// A tank `width` m wide of still water 0.5 m deep with damping zones 0.6 m long at both
/// ends, and `bodies` (TOML of the bodies and lines).
fn still_tank(width: f64, dx: f64, bodies: &str, extra: &str) -> String {
    format!(
        r#"
name = "still_tank"
[domain]
min = [-0.1, -0.1]
max = [{}, 1.0]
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
max = [{width}, 0.5]
[[walls]]
points = [[0.0, 0.9], [0.0, 0.0], [{width}, 0.0], [{width}, 0.9]]
layers = 2
{bodies}
[[damping]]
from = 0.0
to = 0.6
strength = 5.0
[[damping]]
from = {}
to = {width}
strength = 5.0
[gauges]
x = [{}, {}]
still_level = 0.5
interval = 0.01
[physics]
artificial_viscosity = 0.02
density_diffusion = "fourtakas"
{extra}
"#,
        width + 0.1,
        width - 0.6,
        0.25 * width,
        0.75 * width
    )
}

#[test]
fn a_free_box_settles_at_its_archimedes_draft() {
    // 0.3 m x 0.2 m, density 500: draft 0.1 m. Built 2 cm deeper, released at 0.2 s.
    let (b, h, rho_b) = (0.3, 0.2, 500.0);
    let bodies = r#"
[[bodies]]
name = "box"
shape = "rectangle"
min = [1.05, 0.38]
max = [1.35, 0.58]
motion = { kind = "free", density = 500.0, lock = ["x", "theta"], start = 0.2 }
"#;
    let mut sim = parse(&still_tank(2.4, 0.02, bodies, "[time]\nend = 2.5"));
    let (mut y, mut n) = (0.0, 0.0);
    let mut rose = 0.0_f64;
    run_to(&mut sim, 2.5, |s| {
        let st = body(s, "box").state;
        rose = rose.max(st.position.y - 0.48);
        if s.time() > 1.8 {
            y += st.position.y;
            n += 1.0;
        }
    });
    // The level from the water's volume Σ m/ρ: W ℓ = V + B d with ℓ = y_bottom + d.
    let p = &sim.particles;
    let volume: f64 = (0..p.len())
        .filter(|&i| p.kind[i] == oilsph_core::particles::Kind::Fluid)
        .map(|i| p.mass[i] / p.rho[i])
        .sum();
    let width = 2.4;
    let bottom = y / n - 0.5 * h;
    let draft = (volume / width - bottom) / (1.0 - b / width);
    let archimedes = rho_b * b * h / (RHO * b);
    assert!(rose > 0.01, "the box rose only {rose} m after its release");
    // The fluid sees the box about one dx wider than it is (its corners are pushed up by
    // the fluid beside them), so the draft is 9% short at dx = 0.02 m (B/15) and 3% at
    // B/30: see docs/validation.md (heave_decay). A body without its weight, its mass or
    // its loads misses by far more.
    assert!(
        (draft - archimedes).abs() < 0.12 * archimedes,
        "draft {draft} m, Archimedes {archimedes} m"
    );
}

#[test]
fn a_trimmed_box_floats_where_it_was_built() {
    // Built at its geometric equilibrium (draft 0.1 m); without the trim it rises 5.8 mm
    // (the fluid holds it as if wider), trimmed over a hold of 0.8 s it stays within
    // 0.2 mm (its mass becomes 32.2 kg/m).
    let bodies = |trim: bool| {
        format!(
            r#"
[[bodies]]
name = "box"
shape = "rectangle"
min = [1.05, 0.4]
max = [1.35, 0.6]
motion = {{ kind = "free", density = 500.0, lock = ["x", "theta"], start = 0.8{} }}
"#,
            if trim { ", trim = true" } else { "" }
        )
    };
    let rise = |trim: bool| {
        let mut sim = parse(&still_tank(2.4, 0.02, &bodies(trim), "[time]\nend = 1.8"));
        let (mut sum, mut n) = (0.0, 0.0);
        run_to(&mut sim, 1.8, |s| {
            if s.time() > 1.3 {
                sum += body(s, "box").state.position.y - 0.5;
                n += 1.0;
            }
        });
        let mass = body(&sim, "box").free().unwrap().mass;
        (sum / n, mass)
    };
    let (plain, m0) = rise(false);
    let (trimmed, m1) = rise(true);
    assert_eq!(m0, 30.0);
    assert!(m1 > m0, "the trim found {m1} kg/m");
    assert!(
        plain > 0.004,
        "without the trim the box rose only {plain} m"
    );
    assert!(
        trimmed.abs() < 0.25 * plain,
        "trimmed, the box moved {trimmed} m (untrimmed {plain} m)"
    );
}

/// The moored float: a 0.2 m x 0.1 m box of density 500 at x = 1.5 m on two catenary lines
/// anchored on the bed 1 m either side, pushed along +x by `force` N/m; surge only.
fn moored(dx: f64, force: f64, extra: &str) -> String {
    let bodies = format!(
        r#"
[[bodies]]
name = "float"
shape = "rectangle"
min = [1.4, 0.45]
max = [1.6, 0.55]
motion = {{ kind = "free", density = 500.0, lock = ["y", "theta"], force = [{force}, 0.0] }}
[[moorings]]
name = "left"
body = "float"
anchor = [0.5, 0.0]
fairlead = [1.4, 0.45]
length = 1.1
mass_per_length = 1.0
ea = 1.0e4
[[moorings]]
name = "right"
body = "float"
anchor = [2.5, 0.0]
fairlead = [1.6, 0.45]
length = 1.1
mass_per_length = 1.0
ea = 1.0e4
"#
    );
    still_tank(3.0, dx, &bodies, extra)
}

#[test]
fn a_moored_float_settles_about_the_offset_of_its_lines() {
    let force = 8.0;
    // Two lines through the float as built: one moves with it, one stays (a line's
    // columns are named by its x as built, so the fixed one is 5 cm off).
    let monitors =
        "[[monitors]]\nname = \"on_float\"\nkind = \"line\"\nx = 1.5\nfollow = \"float\"\n\
                    [[monitors]]\nname = \"fixed\"\nkind = \"line\"\nx = 1.45\n";
    let mut sim = parse(&moored(
        0.02,
        force,
        &format!("[time]\nend = 3.0\n{monitors}"),
    ));
    let expected = static_offset(&sim.bodies().moorings, force);
    assert!(expected > 0.01, "offset {expected}");
    let (mut sum, mut n) = (0.0, 0.0);
    run_to(&mut sim, 3.0, |s| {
        if s.time() > 1.0 {
            sum += body(s, "float").state.position.x - 1.5;
            n += 1.0;
        }
    });
    let mean = sum / n;
    assert!(
        (mean - expected).abs() < 0.05 * expected,
        "mean offset {mean} m, quasi-static lines {expected} m"
    );
    // The line that follows the float stands at 1.5 m plus its drift; the other at 1.45 m.
    let b = body(&sim, "float").clone();
    let drift = (b.state.position - b.reference).x;
    let p = sim.checkpoint().particles;
    let share_past = |x: f64| {
        let (mut past, mut all) = (0.0, 0.0);
        for i in 0..p.len() {
            if p.kind[i] == oilsph_core::particles::Kind::Fluid {
                all += p.mass[i];
                if p.pos[i].x > x {
                    past += p.mass[i];
                }
            }
        }
        past / all
    };
    let v = sim.monitor_values();
    assert_eq!(v[0], share_past(1.5 + drift), "drift {drift}");
    assert_eq!(v[2], share_past(1.45));
    assert!(v[2] - v[0] > 0.01, "{v:?}");
    // The tensions kept for the diagnostics are those of the lines at the body's pose.
    sim.compute_loads();
    for m in &sim.bodies().moorings {
        let at = m.fairlead + (b.state.position - b.reference);
        let f = m.force(at);
        assert!(
            (m.tension.0 - f.fairlead).abs() < 1e-9 * f.fairlead,
            "{}",
            m.name
        );
        assert!(
            m.tension.0 >= m.tension.1,
            "{}: the anchor carries less",
            m.name
        );
    }
}

#[test]
fn a_moored_free_body_resumes_bit_for_bit_with_any_thread_count() {
    for (scheme, boundary) in [
        ("predictor_corrector", "dynamic"),
        ("verlet", "dynamic"),
        ("predictor_corrector", "adami"),
    ] {
        // Heave and roll free too, and pushed off-centre so that everything moves.
        let text = moored(
            0.04,
            8.0,
            &format!("[time]\nend = 1.0\nintegrator = \"{scheme}\""),
        )
        .replace("lock = [\"y\", \"theta\"], ", "angular_velocity = 20.0, ")
        // And a trimmed disc, held past the halfway checkpoint's time.
        .replace(
            "[[bodies]]\nname = \"float\"",
            "[[bodies]]\nname = \"twin\"\nshape = \"circle\"\ncenter = [2.0, 0.5]\nradius = 0.06\nmotion = { kind = \"free\", density = 400.0, trim = true, start = 0.04 }\n[[bodies]]\nname = \"float\"",
        );
        assert!(text.contains("twin"));
        let text = text.replace(
            "[physics]\n",
            &format!("[physics]\nboundary = \"{boundary}\"\n"),
        );
        let scheme = format!("{scheme} ({boundary})");
        let steps = 120;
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
        let twin = body(&one, "twin").free().unwrap();
        assert!(
            twin.trim.is_some_and(|t| t.done) && twin.mass != 400.0 * std::f64::consts::PI * 0.0036,
            "{scheme}: the twin was not trimmed"
        );
        let s = one.bodies().states()[one.bodies().index("float").unwrap()];
        assert!(
            s.angle != 0.0 && s.velocity.x != 0.0 && s.velocity.y != 0.0,
            "{scheme}: {s:?}"
        );
        // Computing the loads for diagnostics at every step changes nothing.
        let mut watched = parse(&text);
        for _ in 0..steps {
            watched.step().unwrap();
            watched.compute_loads();
        }
        assert!(
            watched.particles.pos == two.particles.pos,
            "{scheme}: diagnostics"
        );
        // Straight vs stopped halfway, checkpointed (through its serialised form) and resumed.
        let mut first = parse(&text);
        for _ in 0..steps / 2 {
            first.step().unwrap();
        }
        let mut resumed = parse(&text);
        resumed.restore(first.checkpoint()).unwrap();
        for _ in steps / 2..steps {
            resumed.step().unwrap();
        }
        let differ = (0..two.particles.len())
            .filter(|&i| {
                resumed.particles.pos[i] != two.particles.pos[i]
                    || resumed.particles.vel[i] != two.particles.vel[i]
            })
            .count();
        assert_eq!(differ, 0, "{scheme}: particles differ after the resume");
        assert_eq!(
            resumed.bodies().states(),
            two.bodies().states(),
            "{scheme}: resume"
        );
        assert_eq!(
            resumed.bodies().memories(),
            two.bodies().memories(),
            "{scheme}"
        );
    }
}

fn error_of(text: &str) -> (String, String) {
    match case_file::parse(text, Path::new("bad.toml"), &[]) {
        Ok(c) => match c.simulation() {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => {
                let s = e.to_string();
                (s.clone(), s)
            }
        },
        Err(e) => {
            let s = e.to_string();
            (s.clone(), s)
        }
    }
}

#[test]
fn bad_free_bodies_and_lines_are_clear_errors() {
    let good = moored(0.04, 8.0, "[time]\nend = 1.0");
    parse(&good);
    let cases = [
        (
            good.replace("lock = [\"y\", \"theta\"]", "lock = [\"z\"]"),
            "bodies[0].motion.lock",
        ),
        (
            good.replace("density = 500.0,", "density = 500.0, mass = 3.0,"),
            "bodies[0].motion.mass",
        ),
        (
            good.replace(
                "length = 1.1\nmass_per_length = 1.0\nea = 1.0e4\n[[moorings]]",
                "length = 0.5\nmass_per_length = 1.0\nea = 1.0e4\n[[moorings]]",
            ),
            "moorings[0].length",
        ),
        (
            good.replace("fairlead = [1.4, 0.45]", "fairlead = [1.3, 0.45]"),
            "moorings[0].fairlead",
        ),
        (
            good.replace(
                "body = \"float\"\nanchor = [0.5",
                "body = \"nothing\"\nanchor = [0.5",
            ),
            "moorings[0].body",
        ),
        (
            good.replace("ea = 1.0e4\n[[moorings]]", "[[moorings]]"),
            "moorings[0].ea",
        ),
        (
            good.replace(
                "mass_per_length = 1.0\nea = 1.0e4\n[[moorings]]",
                "mass_per_length = 1.0\nea = 1.0e4\nstiffness = 5.0\n[[moorings]]",
            ),
            "moorings[0].stiffness",
        ),
        (
            good.replace("force = [8, 0.0]", "force = [8, 0.0], pivot = [0.0, 0.0]"),
            "bodies[0].motion.pivot",
        ),
        (
            good.replace(
                "lock = [\"y\", \"theta\"], ",
                "lock = [\"y\"], velocity = [0.0, 1.0], ",
            ),
            "bodies[0].motion.velocity",
        ),
        (
            good.replace(
                "kind = \"free\", density = 500.0,",
                "kind = \"free\", buoyant = false,",
            ),
            "bodies[0].motion.buoyant",
        ),
    ];
    for (text, field) in cases {
        assert_ne!(text, good, "the replacement for {field} changed nothing");
        let (msg, _) = error_of(&text);
        assert!(
            msg.contains(field),
            "expected an error at {field}, got: {msg}"
        );
        assert!(
            msg.contains("fix")
                || msg.contains("give")
                || msg.contains("remove")
                || msg.contains("put"),
            "{msg}"
        );
    }
    // A tow keeps refusing the free keys.
    let tow = good.replace(
        "kind = \"free\", density = 500.0, lock = [\"y\", \"theta\"], force = [8, 0.0]",
        "kind = \"tow\", velocity = [0.1, 0.0], density = 500.0",
    );
    assert!(error_of(&tow).0.contains("bodies[0].motion.density"));
    // A heavy body without a line: a warning, not an error.
    let heavy = still_tank(
        3.0,
        0.04,
        r#"
[[bodies]]
name = "float"
shape = "rectangle"
min = [1.4, 0.45]
max = [1.6, 0.55]
motion = { kind = "free", density = 2000.0 }
"#,
        "[time]\nend = 1.0",
    );
    let sim = parse(&heavy);
    assert!(
        sim.warnings
            .iter()
            .any(|w| w.contains("float") && w.contains("sink")),
        "{:?}",
        sim.warnings
    );
    assert!(matches!(body(&sim, "float").motion, Motion::Free(_)));
}
