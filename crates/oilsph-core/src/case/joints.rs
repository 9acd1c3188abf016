//! The `[[joints]]` section of a case: hinges between two bodies (see
//! `docs/case-format.md`). The model is in [`crate::bodies::joint`].

use super::resolve::{check, coords_finite, Case, CaseError};
use crate::bodies::{Joint, Motion};
use crate::geometry::distance_to_segment;
use crate::math::{Real, Vector};

/// Resolves the `[[joints]]` section: both bodies exist and differ, one can move, the
/// hinge lies on or in both, the spring and damper are finite and not negative, two free
/// bodies are released together.
pub(crate) fn joints(case: &Case, summary: &mut Vec<String>) -> Result<Vec<Joint>, CaseError> {
    let spec = &case.spec;
    let names = case.body_names();
    let mut out: Vec<Joint> = Vec::new();
    for (k, j) in spec.joints.iter().enumerate() {
        let f = |key: &str| format!("joints[{k}].{key}");
        check(
            super::resolve::valid_name(&j.name),
            f("name"),
            format!("\"{}\" is not a usable name", j.name),
            "use letters, digits, _ and - only, e.g. name = \"hinge\"",
        )?;
        check(
            !out.iter().any(|o| o.name == j.name)
                && !names.contains(&j.name)
                && !spec.moorings.iter().any(|m| m.name == j.name),
            f("name"),
            format!(
                "the name \"{}\" is already used by a joint, line, wall or body",
                j.name
            ),
            "give every joint its own name",
        )?;
        let mut index = [0usize; 2];
        for (i, name) in j.bodies.iter().enumerate() {
            index[i] = names.iter().position(|n| n == name).ok_or_else(|| {
                CaseError::new(
                    f("bodies"),
                    format!("there is no wall or body \"{name}\""),
                    format!(
                        "name two of the walls and bodies: {}",
                        names
                            .iter()
                            .map(|n| format!("\"{n}\""))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })?;
        }
        check(
            index[0] != index[1],
            f("bodies"),
            format!("joins body \"{}\" to itself", j.bodies[0]),
            "name two different bodies",
        )?;
        let motion = |i: usize| -> Option<&Motion> {
            i.checked_sub(case.walls.len())
                .map(|s| &case.solids[s].motion)
        };
        let movable = |i: usize| match motion(i) {
            Some(Motion::Free(f)) => f.locked.iter().any(|l| !l),
            _ => false,
        };
        check(
            movable(index[0]) || movable(index[1]),
            f("bodies"),
            format!(
                "neither \"{}\" nor \"{}\" is a free body with a degree of freedom left, so the joint moves nothing",
                j.bodies[0], j.bodies[1]
            ),
            "set motion.kind = \"free\" for one of them (the skirt, the float)",
        )?;
        if let (Some(Motion::Free(a)), Some(Motion::Free(b))) = (motion(index[0]), motion(index[1]))
        {
            check(
                a.start == b.start,
                f("bodies"),
                format!(
                    "\"{}\" is held until {} s and \"{}\" until {} s: hinged free bodies are released together",
                    j.bodies[0], a.start, j.bodies[1], b.start
                ),
                "give both bodies the same motion.start",
            )?;
        }
        check(
            coords_finite(&j.at),
            f("at"),
            format!("must be finite, got {:?}", j.at),
            "give the hinge [x, y] in m",
        )?;
        let at = Vector::new(j.at[0], j.at[1]);
        for (i, name) in j.bodies.iter().enumerate() {
            let (d, tol) = distance(case, index[i], at);
            check(
                d <= tol,
                f("at"),
                format!("{at} lies {d:.4} m outside \"{name}\""),
                "put the hinge on both bodies' surfaces or inside them, where they meet",
            )?;
        }
        for (key, v, unit) in [
            ("stiffness", j.stiffness, "N m/rad"),
            ("damping", j.damping, "N m s/rad"),
        ] {
            check(
                v.is_finite() && v >= 0.0,
                f(key),
                format!("must be zero or positive ({unit} per metre of width), got {v}"),
                format!("give {key} >= 0, or leave it out (0)"),
            )?;
        }
        summary.push(format!(
            "joint {}: hinge between {} and {} at {at}, spring {} N m/rad, damper {} N m s/rad",
            j.name, j.bodies[0], j.bodies[1], j.stiffness, j.damping
        ));
        out.push(Joint {
            name: j.name.clone(),
            bodies: (index[0], index[1]),
            at,
            stiffness: j.stiffness,
            damping: j.damping,
            force: Vector::ZERO,
            moment: 0.0,
            angle: 0.0,
            gap: 0.0,
        });
    }
    Ok(out)
}

/// How far (m) `at` lies outside body `i` (a wall's polyline counts with its particle
/// layers), and the tolerance (m).
fn distance(case: &Case, i: usize, at: Vector) -> (Real, Real) {
    let eps = 1e-9 + 1e-6 * case.dx;
    match i.checked_sub(case.walls.len()) {
        Some(s) => (case.solids[s].solid.distance(at).max(0.0), eps),
        None => {
            let w = &case.walls[i];
            let mut pts = w.points.clone();
            if w.closed {
                pts.extend(w.points.first().copied());
            }
            let d = pts
                .windows(2)
                .map(|s| distance_to_segment(at, s[0], s[1]))
                .fold(Real::INFINITY, Real::min);
            let depth = w.layers as Real * case.dx;
            ((d - depth).max(0.0), eps)
        }
    }
}
