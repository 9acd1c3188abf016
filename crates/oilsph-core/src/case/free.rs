//! Free bodies and their mooring lines in a case: a free motion's mass, inertia, centre of
//! mass, locks and initial rates, and the `[[moorings]]` section (see
//! `docs/case-format.md`). The models are in [`crate::bodies::free`] and
//! [`crate::bodies::mooring`].

use super::bodies::{LineKind, MotionSpec};
use super::resolve::{check, coords_finite, finite_positive};
use super::resolve::{Case, CaseError, SolidBody};
use crate::bodies::{BodyState, Dof, Free, LineModel, MassProperties, Mooring, Motion};
use crate::geometry::{self, Solid};
use crate::math::{Real, Vector};

/// The keys a free motion takes.
pub(crate) const KEYS: &[&str] = &[
    "density",
    "mass",
    "buoyant",
    "inertia",
    "center_of_mass",
    "velocity",
    "angular_velocity",
    "lock",
    "force",
    "trim",
    "start",
];

/// Area, centroid and polar moment of a solid: exact for a disc, a plate and a polygon,
/// sampled on a 1000 × 1000 grid for a union.
pub fn mass_properties(s: &Solid) -> MassProperties {
    match s {
        Solid::Circle { center, radius } => MassProperties::disc(*center, *radius),
        Solid::Plate { .. } | Solid::Polygon { .. } => {
            MassProperties::polygon(&s.outlines().concat())
        }
        Solid::Union(_) => {
            let (lo, hi) = s.bounds();
            MassProperties::sampled(lo, hi, 1000, |p| s.distance(p) < 0.0)
        }
    }
}

/// The area (m²) of `s` below the level `y` (m), sampled on a 1000 × 1000 grid.
pub fn area_below(s: &Solid, y: Real) -> Real {
    let (lo, hi) = s.bounds();
    if lo.y >= y {
        return 0.0;
    }
    let top = Vector::new(hi.x, hi.y.min(y));
    MassProperties::sampled(lo, top, 1000, |p| s.distance(p) < 0.0).area
}

/// The first phase's reference density (kg/m³): the water a body floats in.
fn water_density(params: &crate::physics::SphParams) -> Real {
    params.phases.first().map(|p| p.eos.rho0).unwrap_or(1000.0)
}

/// Resolves a free motion of body `k` with shape `solid`: the motion and the body's
/// reference point (its centre of mass at rest).
pub(crate) fn motion(
    k: usize,
    m: &MotionSpec,
    solid: &Solid,
    case: &Case,
    params: &crate::physics::SphParams,
) -> Result<(Motion, Vector), CaseError> {
    let f = |key: &str| format!("bodies[{k}].motion.{key}");
    let props = mass_properties(solid);
    let rho_w = water_density(params);
    let mass = match (m.density, m.mass, m.buoyant) {
        (Some(d), None, None) => {
            check(
                finite_positive(d),
                f("density"),
                format!("must be a positive density in kg/m3, got {d}"),
                "give the body's density, e.g. density = 680.0",
            )?;
            d * props.area
        }
        (None, Some(mass), None) => {
            check(
                finite_positive(mass),
                f("mass"),
                format!("must be a positive mass in kg per metre of width, got {mass}"),
                "give the mass in kg/m, e.g. mass = 3.4",
            )?;
            mass
        }
        (None, None, Some(true)) => {
            let below = area_below(solid, case.still_level);
            check(
                below > 0.0,
                f("buoyant"),
                format!(
                    "the body lies wholly above the still-water level y = {} m, so it displaces no water",
                    case.still_level
                ),
                "build the body in the water, or give density or mass",
            )?;
            rho_w * below
        }
        (None, None, Some(false)) => {
            return Err(CaseError::new(
                f("buoyant"),
                "is false, so the body has no mass".to_string(),
                "give density or mass instead, or buoyant = true",
            ))
        }
        (None, None, None) => {
            return Err(CaseError::new(
                f("density"),
                "is missing: a free body needs a mass".to_string(),
                "give density (kg/m3), mass (kg/m) or buoyant = true",
            ))
        }
        _ => {
            return Err(CaseError::new(
                f("mass"),
                "is given more than once: density, mass and buoyant each set the mass".to_string(),
                "give only one of density, mass and buoyant",
            ))
        }
    };
    let centre = match m.center_of_mass {
        Some(c) => {
            check(
                coords_finite(&c),
                f("center_of_mass"),
                format!("must be finite, got {c:?}"),
                "give the centre of mass in m",
            )?;
            Vector::new(c[0], c[1])
        }
        None => props.centroid,
    };
    let inertia = match m.inertia {
        Some(i) => {
            check(
                finite_positive(i),
                f("inertia"),
                format!("must be a positive moment of inertia in kg m2/m, got {i}"),
                "give the moment of inertia about the centre of mass, or leave it out",
            )?;
            i
        }
        // The uniform shape's, moved to the centre of mass (parallel axes).
        None => {
            let density = mass / props.area;
            density * (props.polar + props.area * (centre - props.centroid).length_squared())
        }
    };
    let mut locked = [false; 3];
    for name in m.lock.iter().flatten() {
        let Some(d) = Dof::from_name(name) else {
            return Err(CaseError::new(
                f("lock"),
                format!("\"{name}\" is not a degree of freedom of a 2D body"),
                "lock any of \"x\", \"y\" and \"theta\", e.g. lock = [\"x\", \"theta\"] for heave only",
            ));
        };
        check(
            !locked[d as usize],
            f("lock"),
            format!("\"{name}\" is listed twice"),
            "list each degree of freedom once",
        )?;
        locked[d as usize] = true;
    }
    let velocity = match m.velocity {
        Some(v) => {
            check(
                coords_finite(&v),
                f("velocity"),
                format!("must be finite, got {v:?}"),
                "give the initial velocity [u, v] in m/s",
            )?;
            Vector::new(v[0], v[1])
        }
        None => Vector::ZERO,
    };
    let omega = m.angular_velocity.unwrap_or(0.0);
    check(
        omega.is_finite(),
        f("angular_velocity"),
        format!("must be finite, got {omega}"),
        "give the initial angular velocity in degrees/s",
    )?;
    let omega = omega.to_radians();
    for (d, rate) in [
        (Dof::X, velocity.x),
        (Dof::Y, velocity.y),
        (Dof::Theta, omega),
    ] {
        let key = if d == Dof::Theta {
            "angular_velocity"
        } else {
            "velocity"
        };
        check(
            !(locked[d as usize] && rate != 0.0),
            f(key),
            format!("moves along {}, which is locked", d.name()),
            format!(
                "give no initial rate along a locked degree of freedom, or unlock {}",
                d.name()
            ),
        )?;
    }
    check(
        m.start == 0.0 || (velocity == Vector::ZERO && omega == 0.0),
        f("start"),
        format!(
            "holds the body until {} s, so it cannot have an initial velocity",
            m.start
        ),
        "leave out velocity and angular_velocity, or start = 0",
    )?;
    let force = match m.force {
        Some(c) => {
            check(
                coords_finite(&c),
                f("force"),
                format!("must be finite, got {c:?}"),
                "give the force [fx, fy] in N per metre of width",
            )?;
            Vector::new(c[0], c[1])
        }
        None => Vector::ZERO,
    };
    let trim = match m.trim {
        Some(true) => {
            check(
                m.start > 0.0,
                f("trim"),
                "needs a hold: the mass is set from the force on the body while it is held"
                    .to_string(),
                "give start > 0, e.g. start = 0.5, or leave out trim",
            )?;
            let g = params.gravity;
            check(
                g.x == 0.0 && g.y < 0.0,
                f("trim"),
                "trims against gravity along -y, and this case's gravity is not".to_string(),
                "leave out trim, or use gravity = [0, -9.81]",
            )?;
            Some(crate::bodies::Trim::default())
        }
        _ => None,
    };
    let state = BodyState {
        position: centre,
        angle: 0.0,
        velocity,
        omega,
    };
    Ok((
        Motion::Free(Box::new(Free {
            mass,
            inertia,
            centre,
            locked,
            force,
            start: m.start,
            trim,
            saved: state,
            accel: (Vector::ZERO, 0.0),
        })),
        centre,
    ))
}

/// Resolves the `[[moorings]]` section; warns (in `warnings`) of a free body that is
/// denser than the water and has no line.
pub(crate) fn moorings(
    case: &Case,
    params: &crate::physics::SphParams,
    warnings: &mut Vec<String>,
    summary: &mut Vec<String>,
) -> Result<Vec<Mooring>, CaseError> {
    let spec = &case.spec;
    let names = case.body_names();
    let mut out: Vec<Mooring> = Vec::new();
    for (k, l) in spec.moorings.iter().enumerate() {
        let f = |key: &str| format!("moorings[{k}].{key}");
        check(
            super::resolve::valid_name(&l.name),
            f("name"),
            format!("\"{}\" is not a usable name", l.name),
            "use letters, digits, _ and - only, e.g. name = \"left\"",
        )?;
        check(
            !out.iter().any(|o| o.name == l.name) && !names.contains(&l.name),
            f("name"),
            format!(
                "the name \"{}\" is already used by a line, wall or body",
                l.name
            ),
            "give every line its own name",
        )?;
        let Some(s) = case.solids.iter().position(|s| s.name == l.body) else {
            return Err(CaseError::new(
                f("body"),
                format!("there is no body \"{}\"", l.body),
                format!(
                    "name one of the free bodies: {}",
                    free_names(&case.solids).join(", ")
                ),
            ));
        };
        let solid = &case.solids[s];
        check(
            solid.motion.is_free(),
            f("body"),
            format!("body \"{}\" is not free, so a line cannot move it", l.body),
            format!(
                "set bodies.motion.kind = \"free\" for \"{}\", or moor a free body",
                l.body
            ),
        )?;
        let point = |key: &str, c: &crate::math::Coords| -> Result<Vector, CaseError> {
            check(
                coords_finite(c),
                f(key),
                format!("must be finite, got {c:?}"),
                format!("give {key} = [x, y] in m"),
            )?;
            Ok(Vector::new(c[0], c[1]))
        };
        let anchor = point("anchor", &l.anchor)?;
        let fairlead = point("fairlead", &l.fairlead)?;
        check(
            case.inside_domain(anchor),
            f("anchor"),
            format!(
                "{anchor} lies outside the domain {} to {}",
                case.domain_min, case.domain_max
            ),
            "put the anchor inside the domain, e.g. on the bed",
        )?;
        let d = solid.solid.distance(fairlead);
        check(
            d <= 1e-9 + 1e-6 * case.dx,
            f("fairlead"),
            format!("{fairlead} lies {d:.4} m outside body \"{}\"", l.body),
            "put the fairlead on the body's surface or inside it",
        )?;
        check(
            finite_positive(l.length),
            f("length"),
            format!("must be a positive length in m, got {}", l.length),
            "give the unstretched length in m",
        )?;
        let span = anchor.distance(fairlead);
        let absent = |key: &str, present: bool| {
            check(
                !present,
                f(key),
                format!("is not used by a {} line", l.kind.name()),
                format!("remove {key}"),
            )
        };
        let need = |key: &str, v: Option<Real>, what: &str| -> Result<Real, CaseError> {
            let v = v.ok_or_else(|| {
                CaseError::new(
                    f(key),
                    format!("is missing: a {} line needs it", l.kind.name()),
                    format!("give {key} ({what})"),
                )
            })?;
            check(
                finite_positive(v),
                f(key),
                format!("must be positive ({what}), got {v}"),
                format!("give {key} ({what})"),
            )?;
            Ok(v)
        };
        let model = match l.kind {
            LineKind::Catenary => {
                absent("stiffness", l.stiffness.is_some())?;
                let gv = params.gravity;
                let g = (gv.x == 0.0 && gv.y < 0.0).then_some(-gv.y).ok_or_else(|| {
                    CaseError::new(
                        f("kind"),
                        "a catenary hangs under gravity along -y, and this case's gravity is not".to_string(),
                        "use kind = \"spring\", or gravity = [0, -9.81]",
                    )
                })?;
                let m = need("mass_per_length", l.mass_per_length, "kg/m in water")?;
                let ea = need("ea", l.ea, "axial stiffness in N")?;
                check(
                    span <= l.length,
                    f("length"),
                    format!(
                        "{} m cannot reach from the anchor to the fairlead, {span:.4} m apart",
                        l.length
                    ),
                    format!("give a length of at least {span:.4} m, or move the anchor"),
                )?;
                check(
                    fairlead.y >= anchor.y,
                    f("fairlead"),
                    format!(
                        "lies below the anchor ({} < {} m): a catenary's bed is level with its anchor",
                        fairlead.y, anchor.y
                    ),
                    "put the anchor on the bed, below the fairlead",
                )?;
                LineModel::Catenary { weight: m * g, ea }
            }
            LineKind::Spring => {
                absent("mass_per_length", l.mass_per_length.is_some())?;
                absent("ea", l.ea.is_some())?;
                let stiffness = need("stiffness", l.stiffness, "N/m per metre of width")?;
                LineModel::Spring { stiffness }
            }
        };
        let break_tension = match l.break_tension {
            Some(b) => Some(need("break_tension", Some(b), "N/m")?),
            None => None,
        };
        // A line that starts through a wall would pass through the bed.
        for (w, wall) in case.walls.iter().enumerate() {
            for seg in wall.points.windows(2) {
                check(
                    !(matches!(model, LineModel::Spring { .. })
                        && geometry::segments_intersect(anchor, fairlead, seg[0], seg[1])),
                    f("anchor"),
                    format!(
                        "the line from {anchor} to {fairlead} passes through wall \"{}\" (walls[{w}])",
                        wall.name
                    ),
                    "put the anchor on the fluid side of the wall",
                )?;
            }
        }
        let line = Mooring {
            name: l.name.clone(),
            body: case.walls.len() + s,
            anchor,
            fairlead,
            length: l.length,
            model,
            break_tension,
            broken: false,
            tension: (0.0, 0.0),
        };
        let at_rest = line.force(fairlead);
        check(
            break_tension.is_none_or(|b| at_rest.fairlead <= b),
            f("break_tension"),
            format!(
                "{} N/m is below the line's tension as built, {:.4} N/m",
                break_tension.unwrap_or(0.0),
                at_rest.fairlead
            ),
            "give a larger break tension, or a longer line",
        )?;
        summary.push(format!(
            "mooring {}: {} from {anchor} to body {} at {fairlead}, length {} m, tension as built {:.4} N/m",
            l.name,
            l.kind.name(),
            l.body,
            l.length,
            at_rest.fairlead
        ));
        out.push(line);
    }
    let rho_w = water_density(params);
    for (s, b) in case.solids.iter().enumerate() {
        let Motion::Free(free) = &b.motion else {
            continue;
        };
        let displaced = rho_w * mass_properties(&b.solid).area;
        let k = case.walls.len() + s;
        let moored = out.iter().any(|m| m.body == k)
            || case
                .joints
                .iter()
                .any(|j| j.bodies.0 == k || j.bodies.1 == k);
        if free.mass > displaced && !moored && !free.locked[Dof::Y as usize] {
            warnings.push(format!(
                "body {} ({:.4} kg/m) is heavier than the water it can displace ({displaced:.4} kg/m) and has no mooring or joint: it will sink, and bodies do not land on walls, so the run will stop when it leaves the domain",
                b.name, free.mass
            ));
        }
    }
    Ok(out)
}

fn free_names(solids: &[SolidBody]) -> Vec<String> {
    let names: Vec<String> = solids
        .iter()
        .filter(|s| s.motion.is_free())
        .map(|s| format!("\"{}\"", s.name))
        .collect();
    if names.is_empty() {
        vec!["(there is none: set a body's motion.kind = \"free\")".into()]
    } else {
        names
    }
}
