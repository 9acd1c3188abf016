//! From a validated [`Case`] to particles and bodies: lattice filling of fluid regions,
//! removal of the fluid next to walls and inside bodies, the boundary particles of walls
//! and solid bodies, the body table, and the hydrostatic start.
//!
//! Fluid particles sit on the lattice (i + ½, j + ½) Δx anchored at the origin (with
//! `resolution.lattice = "staggered"`, every odd row j shifted by Δx/2 along x), so regions
//! of different phases tile without gaps or overlaps; a point belongs to the last region
//! that contains it. Wall particles lie on lines offset from the wall polyline by
//! (k + ½) Δx, k = 0 … layers − 1, on the side away from the fluid, so that the wall
//! surface is the polyline itself and the first fluid particles are Δx from the first
//! boundary layer. Fluid particles closer than Δx/2 to a wall polyline are removed, and so
//! are those inside a solid body or closer than Δx/2 to its surface; the body is filled
//! with boundary particles to the kernel support ([`crate::geometry::solid`]).
//!
//! One function per step; [`build`] calls them in order.

pub mod hydrostatic;

use crate::bodies::{Bodies, Body, BodyKind, BodyState, Load, Motion, ThinPlate};
use crate::case::resolve::{Case, SolidBody, Wall};
use crate::case::{Lattice, WallSide};
use crate::geometry::{distance_to_segment, left_normal, segments, Solid};
use crate::math::{cell_volume, Real, Vector, DIM};
use crate::particles::{Kind, NewParticle, Particles, NO_BODY};

pub use crate::case::CaseError;

/// Result of setting a case up.
#[derive(Clone, Debug)]
pub struct Setup {
    /// All particles: fluid first, then the walls, then the solid bodies.
    pub particles: Particles,
    /// The bodies: walls first, in the case's order, then the solids.
    pub bodies: Bodies,
    /// Things worth telling the user that do not stop the run.
    pub warnings: Vec<String>,
}

/// Builds the particles and bodies of `case` at t = 0.
pub fn build(case: &Case) -> Result<Setup, CaseError> {
    let mut warnings = Vec::new();
    let footprint = case.footprint();
    let lattice = fill_lattice(case, footprint.fluid.ceil() as usize)?;
    let fluid = remove_next_to_bodies(case, lattice)?;
    // Room for all the particles at once (the footprint's counts are upper bounds), so
    // that growing the arrays by doubling does not set the run's peak memory.
    let mut particles = Particles::default();
    particles.reserve(fluid.len() + footprint.boundary.ceil() as usize);
    add_fluid(case, &fluid, &mut particles);
    let n_fluid = particles.len();
    let mut bodies = Bodies::default();
    for (k, wall) in case.walls.iter().enumerate() {
        add_wall(case, k, wall, &fluid, &mut particles, &mut bodies)?;
    }
    for (k, solid) in case.solids.iter().enumerate() {
        add_solid(case, k, solid, &mut particles, &mut bodies)?;
    }
    particles.shrink_to_fit();
    bodies.moorings = case.moorings.clone();
    bodies.joints = case.joints.clone();
    if case.spec.physics.hydrostatic_start {
        if let Some(w) = hydrostatic::initialise(&mut particles, case, n_fluid) {
            warnings.push(w);
        }
    }
    crate::physics::rates::update_pressure(&mut particles, &case.params);
    for i in 0..particles.len() {
        particles.rho_n[i] = particles.rho[i];
    }
    bodies.apply(0.0, &mut particles);
    for i in 0..particles.len() {
        particles.pos_n[i] = particles.pos[i];
        particles.vel_n[i] = particles.vel[i];
    }
    Ok(Setup {
        particles,
        bodies,
        warnings,
    })
}

/// The lattice points of the fluid regions, each with the index of its region; `capacity`
/// is an upper bound of their number (the footprint's fluid particles).
fn fill_lattice(case: &Case, capacity: usize) -> Result<Vec<(Vector, usize)>, CaseError> {
    let dx = case.dx;
    let mut bb_min = Vector::splat(Real::INFINITY);
    let mut bb_max = Vector::splat(Real::NEG_INFINITY);
    for r in &case.regions {
        let (lo, hi) = r.shape.bounds();
        bb_min = bb_min.min(lo);
        bb_max = bb_max.max(hi);
    }
    let imin: Vec<i64> = (0..DIM)
        .map(|d| (bb_min[d] / dx).floor() as i64 - 1)
        .collect();
    let imax: Vec<i64> = (0..DIM)
        .map(|d| (bb_max[d] / dx).ceil() as i64 + 1)
        .collect();
    // `Case::resolve` has bounded the lattice (`case::footprint`).
    let mut pts = Vec::with_capacity(capacity);
    let mut count = vec![0usize; case.regions.len()];
    for iy in imin[1]..imax[1] {
        // The staggered lattice shifts every other row by dx/2 along x.
        let shift = match case.lattice {
            Lattice::Square => 0.0,
            Lattice::Staggered => 0.5 * iy.rem_euclid(2) as Real,
        };
        for ix in imin[0]..imax[0] {
            let p = Vector::new((ix as Real + 0.5 + shift) * dx, (iy as Real + 0.5) * dx);
            // The last region containing the point wins; a region released later counts
            // for the release, and its points hold the last region around them that is
            // there from the start.
            let inside = |k: &usize| case.regions[*k].shape.contains(p);
            let Some(k) = (0..case.regions.len()).rev().find(inside) else {
                continue;
            };
            count[k] += 1;
            if case.on_periodic_upper_end(p) {
                continue;
            }
            if case.regions[k].release.is_none() {
                pts.push((p, k));
            } else if let Some(a) = (0..k)
                .rev()
                .filter(|&j| case.regions[j].release.is_none())
                .find(inside)
            {
                pts.push((p, a));
            } else {
                return Err(CaseError::new(
                    format!("fluid[{k}].release"),
                    format!("the released region holds the point {p}, which no region present from the start holds"),
                    "put the released region inside the fluid it is released into (an earlier [[fluid]] region)",
                ));
            }
        }
    }
    if let Some(k) = count.iter().position(|&c| c == 0) {
        return Err(CaseError::new(
            format!("fluid[{k}]"),
            format!("the region holds no particle at dx = {dx} m (too small, or hidden by later regions)"),
            "use a smaller resolution.dx or a larger region",
        ));
    }
    Ok(pts)
}

/// `pts` less the points closer than dx/2 to a wall polyline, and those inside a solid
/// body or closer than dx/2 to its surface.
fn remove_next_to_bodies(
    case: &Case,
    mut pts: Vec<(Vector, usize)>,
) -> Result<Vec<(Vector, usize)>, CaseError> {
    let min_gap = 0.5 * case.dx * (1.0 - 1e-6);
    let all_segments: Vec<(Vector, Vector)> = case
        .walls
        .iter()
        .flat_map(|w| segments(&w.points, w.closed))
        .collect();
    let solids: Vec<(&Solid, Vector, Vector)> = case
        .solids
        .iter()
        .map(|s| {
            let (lo, hi) = s.solid.bounds();
            (
                &s.solid,
                lo - Vector::splat(case.dx),
                hi + Vector::splat(case.dx),
            )
        })
        .collect();
    pts.retain(|(p, _)| {
        !all_segments
            .iter()
            .any(|(a, b)| distance_to_segment(*p, *a, *b) < min_gap)
            && !solids.iter().any(|(s, lo, hi)| {
                p.cmpge(*lo).all() && p.cmple(*hi).all() && s.distance(*p) < min_gap
            })
    });
    if pts.is_empty() {
        return Err(CaseError::new(
            "fluid",
            "no fluid particle is left after removing those inside walls and bodies".to_string(),
            "check that the fluid regions lie inside the walls",
        ));
    }
    Ok(pts)
}

fn add_fluid(case: &Case, pts: &[(Vector, usize)], particles: &mut Particles) {
    let vol = cell_volume(case.dx);
    particles.reserve(pts.len());
    for (p, k) in pts {
        let ph = case.regions[*k].phase;
        let rho0 = case.params.phases[ph as usize].eos.rho0;
        particles.push(NewParticle {
            pos: *p,
            vel: case.regions[*k].velocity,
            rho: rho0,
            mass: rho0 * vol,
            phase: ph,
            kind: Kind::Fluid,
            body: NO_BODY,
        });
    }
}

/// The side (±1 along the segments' left normals) on which a wall's particles are laid:
/// as given, or away from the fluid next to it.
fn wall_side(
    k: usize,
    wall: &Wall,
    fluid: &[(Vector, usize)],
    dx: Real,
) -> Result<Real, CaseError> {
    match wall.side {
        WallSide::Left => Ok(1.0),
        WallSide::Right => Ok(-1.0),
        WallSide::Auto => {
            // Fluid on the left of travel → lay the particles on the right (sign −1).
            let mut left = 0i64;
            let mut right = 0i64;
            for (a, b) in segments(&wall.points, wall.closed) {
                let n = left_normal((b - a).normalize());
                for (p, _) in fluid {
                    if distance_to_segment(*p, a, b) < 1.5 * dx {
                        if (*p - a).dot(n) > 0.0 {
                            left += 1;
                        } else {
                            right += 1;
                        }
                    }
                }
            }
            if left == 0 && right == 0 {
                return Err(CaseError::new(
                    format!("walls[{k}].side"),
                    "no fluid touches this wall, so its side cannot be found".to_string(),
                    "set side = \"left\" or \"right\" (the side of travel the particles go on)",
                ));
            }
            Ok(if left >= right { -1.0 } else { 1.0 })
        }
    }
}

fn add_wall(
    case: &Case,
    k: usize,
    wall: &Wall,
    fluid: &[(Vector, usize)],
    particles: &mut Particles,
    bodies: &mut Bodies,
) -> Result<(), CaseError> {
    let dx = case.dx;
    let sign = wall_side(k, wall, fluid, dx)?;
    let rho0 = case.params.phases[wall.phase as usize].eos.rho0;
    let vol = cell_volume(dx);
    let index = bodies.list.len() as u16;
    let mut n = 0;
    for layer in 0..wall.layers {
        let off = crate::geometry::offset_polyline(
            &wall.points,
            wall.closed,
            (layer as Real + 0.5) * dx,
            sign,
        );
        for q in crate::geometry::discretise_polyline(&off, wall.closed, dx) {
            if case.on_periodic_upper_end(q) {
                continue;
            }
            if !case.inside_domain(q) {
                return Err(CaseError::new(
                    format!("walls[{k}].points"),
                    format!(
                        "wall particle at {q} falls outside the domain {} to {}",
                        case.domain_min, case.domain_max
                    ),
                    "enlarge the domain by a few dx around the walls",
                ));
            }
            particles.push(NewParticle {
                pos: q,
                vel: Vector::ZERO,
                rho: rho0,
                mass: rho0 * vol,
                phase: wall.phase,
                kind: Kind::Boundary,
                body: index,
            });
            n += 1;
        }
    }
    let motion = match &case.wavemaker {
        Some(w) if w.wall == k => {
            paddle_in_domain(case, k, w, &particles.home[particles.len() - n..])?;
            Motion::Prescribed(Box::new(w.motion.clone()))
        }
        _ => Motion::Fixed,
    };
    let mut outline = wall.points.clone();
    if wall.closed {
        outline.push(wall.points[0]);
    }
    bodies.list.push(body(
        &wall.name,
        BodyKind::Wall,
        motion,
        wall.points[0],
        wall.free_slip,
        n,
        vec![outline],
    ));
    Ok(())
}

/// Checks that the paddle's particles (at rest at `home`) stay in the domain over the run.
fn paddle_in_domain(
    case: &Case,
    k: usize,
    w: &crate::case::resolve::Wavemaker,
    home: &[Vector],
) -> Result<(), CaseError> {
    let e = match &w.motion.path {
        crate::bodies::Path::Translation { direction, .. } => *direction,
        _ => return Ok(()),
    };
    let (xmin, xmax) = crate::flume::sweep_range(&w.motion, e, case.time.end.max(0.0));
    for r in home {
        for x in [xmin, xmax] {
            let q = *r + e * x;
            if !case.inside_domain(q) {
                return Err(CaseError::new(
                    "wavemaker",
                    format!(
                        "the paddle (walls[{k}]) moves between X = {xmin:.4} and {xmax:.4} m, which takes its particle at {r} to {q}, outside the domain {} to {}",
                        case.domain_min, case.domain_max
                    ),
                    "enlarge domain.min/domain.max, or move the paddle away from the domain edge",
                ));
            }
        }
    }
    Ok(())
}

fn body(
    name: &str,
    kind: BodyKind,
    motion: Motion,
    reference: Vector,
    free_slip: bool,
    particles: usize,
    outlines: Vec<Vec<Vector>>,
) -> Body {
    // A free body starts with its initial rates.
    let state = match &motion {
        Motion::Free(f) => f.saved,
        _ => BodyState {
            position: reference,
            ..Default::default()
        },
    };
    Body {
        name: name.to_string(),
        kind,
        motion,
        reference,
        state,
        load: Load::default(),
        free_slip,
        particles,
        outlines,
        corrections: 0,
    }
}

fn add_solid(
    case: &Case,
    k: usize,
    s: &SolidBody,
    particles: &mut Particles,
    bodies: &mut Bodies,
) -> Result<(), CaseError> {
    let dx = case.dx;
    let support = case.support();
    let rho0 = case.params.phases[s.phase as usize].eos.rho0;
    let vol = cell_volume(dx);
    let index = bodies.list.len() as u16;
    let first = particles.len();
    let points = s.solid.boundary_points(dx, support);
    if points.is_empty() {
        return Err(CaseError::new(
            format!("bodies[{k}]"),
            format!(
                "body \"{}\" holds no boundary particle at dx = {dx} m",
                s.name
            ),
            "use a smaller resolution.dx or a larger body",
        ));
    }
    for q in &points {
        particles.push(NewParticle {
            pos: *q,
            vel: Vector::ZERO,
            rho: rho0,
            mass: rho0 * vol,
            phase: s.phase,
            kind: Kind::Boundary,
            body: index,
        });
    }
    // Thin plates: their mid-lines, and the particles that lie in them.
    for part in s.solid.thin_parts(2.0 * support) {
        let t = bodies.thin.len() as u16;
        let normal = (part.b - part.a).normalize_or_zero().perp();
        bodies.thin.push(ThinPlate {
            body: index,
            thickness: part.thickness,
            rest: (part.a, part.b),
            a: part.a,
            b: part.b,
            normal,
            gap: 0.5 * dx,
            rows: ((part.thickness / dx).round() as u32).max(1),
            layers: (support / dx - 1e-9).ceil() as u32,
            corrections: 0,
        });
        let plate = Solid::Plate {
            from: part.a,
            to: part.b,
            thickness: part.thickness,
        };
        for i in first..particles.len() {
            if plate.distance(particles.pos[i]) < 0.0 {
                particles.thin[i] = t;
            }
        }
    }
    bodies.list.push(body(
        &s.name,
        BodyKind::Solid,
        s.motion.clone(),
        s.reference,
        s.free_slip,
        points.len(),
        s.solid.outlines(),
    ));
    Ok(())
}
