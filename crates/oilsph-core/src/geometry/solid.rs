//! Solid shapes of bodies: a disc, a plate (a rectangle around a mid-line, of a given
//! thickness), a simple polygon, and unions of them (a boom is a disc and a plate).
//!
//! Every solid has a signed distance φ(p) (m): negative inside, positive outside, |φ| the
//! distance to the surface for the simple shapes (for a union, the minimum over its parts:
//! exact outside, a lower bound of the depth inside). Case set-up uses it twice:
//! - fluid lattice points with φ < dx/2 (inside, or closer than dx/2 to the surface) are
//!   removed, so that the first fluid particles sit dx/2 from the surface all round, as
//!   they do from a wall polyline;
//! - the solid is filled with boundary particles in layers at depths (k + ½) dx below its
//!   surface, down to the kernel support (or through the whole solid where it is thinner),
//!   so that fluid on every side sees a full kernel of boundary particles: rings for a disc,
//!   rows and columns for a plate, inward offsets for a polygon.
//!
//! A plate thinner than twice the kernel support is *thin*: fluid on its two sides would
//! see each other, and the plate's own particles would see both sides. Its mid-line is
//! returned by [`Solid::thin_parts`]; the rate stage hides fluid pairs whose line crosses
//! it and gives the plate's particles one pressure per side (see `bodies`).

use super::{
    discretise_polyline, distance_to_segment, offset_polyline, point_in_polygon, signed_area2,
};
use crate::math::{Real, Vector};

/// A solid body shape in the plane (m).
#[derive(Clone, Debug, PartialEq)]
pub enum Solid {
    /// A disc.
    Circle {
        /// Centre (m).
        center: Vector,
        /// Radius (m).
        radius: Real,
    },
    /// A rectangle around the mid-line from `from` to `to`, `thickness` across it.
    Plate {
        /// One end of the mid-line (m).
        from: Vector,
        /// The other end (m).
        to: Vector,
        /// Thickness across the mid-line (m).
        thickness: Real,
    },
    /// A simple polygon, vertices counter-clockwise.
    Polygon {
        /// Vertices (m).
        points: Vec<Vector>,
    },
    /// The union of several solids.
    Union(Vec<Solid>),
}

/// A thin part of a solid: the mid-line of a plate thinner than the limit asked for, and
/// its thickness (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinPart {
    /// One end of the mid-line (m).
    pub a: Vector,
    /// The other end (m).
    pub b: Vector,
    /// Thickness (m).
    pub thickness: Real,
}

impl Solid {
    /// An axis-aligned rectangle from `min` to `max`, as a plate along its longer side.
    pub fn rectangle(min: Vector, max: Vector) -> Self {
        let size = max - min;
        let c = 0.5 * (min + max);
        if size.x >= size.y {
            Solid::Plate {
                from: Vector::new(min.x, c.y),
                to: Vector::new(max.x, c.y),
                thickness: size.y,
            }
        } else {
            Solid::Plate {
                from: Vector::new(c.x, min.y),
                to: Vector::new(c.x, max.y),
                thickness: size.x,
            }
        }
    }

    /// A polygon with its vertices reordered counter-clockwise if needed.
    pub fn polygon(points: Vec<Vector>) -> Self {
        let mut points = points;
        if signed_area2(&points) < 0.0 {
            points.reverse();
        }
        Solid::Polygon { points }
    }

    /// Signed distance (m) from `p` to the surface: negative inside.
    pub fn distance(&self, p: Vector) -> Real {
        match self {
            Solid::Circle { center, radius } => p.distance(*center) - radius,
            Solid::Plate {
                from,
                to,
                thickness,
            } => {
                let (s, q, len) = plate_frame(*from, *to, p);
                let d = Vector::new((s - 0.5 * len).abs() - 0.5 * len, q.abs() - 0.5 * thickness);
                d.max(Vector::ZERO).length() + d.x.max(d.y).min(0.0)
            }
            Solid::Polygon { points } => {
                let n = points.len();
                let d = (0..n)
                    .map(|i| distance_to_segment(p, points[i], points[(i + 1) % n]))
                    .fold(Real::INFINITY, Real::min);
                if point_in_polygon(p, points) {
                    -d
                } else {
                    d
                }
            }
            Solid::Union(parts) => parts
                .iter()
                .map(|s| s.distance(p))
                .fold(Real::INFINITY, Real::min),
        }
    }

    /// Lower and upper corners of the bounding box (m).
    pub fn bounds(&self) -> (Vector, Vector) {
        match self {
            Solid::Circle { center, radius } => (
                *center - Vector::splat(*radius),
                *center + Vector::splat(*radius),
            ),
            Solid::Plate { .. } | Solid::Polygon { .. } => {
                let pts = self.corners();
                pts.iter().fold(
                    (
                        Vector::splat(Real::INFINITY),
                        Vector::splat(Real::NEG_INFINITY),
                    ),
                    |(lo, hi), q| (lo.min(*q), hi.max(*q)),
                )
            }
            Solid::Union(parts) => parts.iter().map(Solid::bounds).fold(
                (
                    Vector::splat(Real::INFINITY),
                    Vector::splat(Real::NEG_INFINITY),
                ),
                |(lo, hi), (a, b)| (lo.min(a), hi.max(b)),
            ),
        }
    }

    /// The vertices of a plate (counter-clockwise) or polygon; empty for the other shapes.
    fn corners(&self) -> Vec<Vector> {
        match self {
            Solid::Plate {
                from,
                to,
                thickness,
            } => {
                let e = (*to - *from).normalize_or_zero();
                let n = e.perp() * (0.5 * thickness);
                vec![*from - n, *to - n, *to + n, *from + n]
            }
            Solid::Polygon { points } => points.clone(),
            _ => Vec::new(),
        }
    }

    /// The area (m², the volume per unit width in 2D): exact for the simple shapes, from a
    /// fine sampling of the signed distance for a union (relative error about 10⁻³).
    pub fn area(&self) -> Real {
        match self {
            Solid::Circle { radius, .. } => std::f64::consts::PI * radius * radius,
            Solid::Plate {
                from,
                to,
                thickness,
            } => from.distance(*to) * thickness,
            Solid::Polygon { points } => 0.5 * signed_area2(points).abs(),
            Solid::Union(_) => {
                let (lo, hi) = self.bounds();
                let n = 1000usize;
                let step = (hi - lo) / n as Real;
                let mut inside = 0usize;
                for j in 0..n {
                    for i in 0..n {
                        let p = lo + Vector::new(i as Real + 0.5, j as Real + 0.5) * step;
                        if self.distance(p) < 0.0 {
                            inside += 1;
                        }
                    }
                }
                inside as Real * step.x * step.y
            }
        }
    }

    /// Closed outlines for drawing (m): one polygon per simple part (a disc as a 72-gon).
    pub fn outlines(&self) -> Vec<Vec<Vector>> {
        match self {
            Solid::Circle { center, radius } => vec![(0..72)
                .map(|k| {
                    let a = k as Real * std::f64::consts::TAU / 72.0;
                    *center + Vector::new(a.cos(), a.sin()) * *radius
                })
                .collect()],
            Solid::Plate { .. } | Solid::Polygon { .. } => vec![self.corners()],
            Solid::Union(parts) => parts.iter().flat_map(Solid::outlines).collect(),
        }
    }

    /// The plates thinner than `limit` (m), as mid-lines (a rectangle counts along its
    /// longer side). Discs and polygons are never thin.
    pub fn thin_parts(&self, limit: Real) -> Vec<ThinPart> {
        match self {
            Solid::Plate {
                from,
                to,
                thickness,
            } if *thickness < limit && from.distance(*to) >= *thickness => vec![ThinPart {
                a: *from,
                b: *to,
                thickness: *thickness,
            }],
            Solid::Union(parts) => parts.iter().flat_map(|s| s.thin_parts(limit)).collect(),
            _ => Vec::new(),
        }
    }

    /// Boundary particle positions (m) for particle spacing `dx`: layers at depths
    /// (k + ½) dx from the surface down to `depth` (m, the kernel support), or through the
    /// whole solid where it is thinner. For a union, the particles of each part that lie
    /// more than dx/2 inside another part are left out, and of two particles closer than
    /// dx/2 the one of the later part.
    pub fn boundary_points(&self, dx: Real, depth: Real) -> Vec<Vector> {
        match self {
            Solid::Circle { center, radius } => circle_points(*center, *radius, dx, depth),
            Solid::Plate {
                from,
                to,
                thickness,
            } => plate_points(*from, *to, *thickness, dx, depth),
            Solid::Polygon { points } => {
                let mut out = Vec::new();
                for d in layer_depths(dx, depth) {
                    let off = offset_polyline(points, true, d, 1.0);
                    let layer: Vec<Vector> = discretise_polyline(&off, true, dx)
                        .into_iter()
                        .filter(|q| (self.distance(*q) + d).abs() < 0.3 * dx)
                        .collect();
                    if layer.is_empty() {
                        break;
                    }
                    out.extend(layer);
                }
                dedupe(out, 0.5 * dx)
            }
            Solid::Union(parts) => {
                let mut all = Vec::new();
                for (k, part) in parts.iter().enumerate() {
                    for q in part.boundary_points(dx, depth) {
                        let buried = parts
                            .iter()
                            .enumerate()
                            .any(|(m, other)| m != k && other.distance(q) < -0.5 * dx);
                        if !buried {
                            all.push(q);
                        }
                    }
                }
                dedupe(all, 0.5 * dx)
            }
        }
    }

    /// Moves the solid by `d` (m).
    pub fn translated(&self, d: Vector) -> Solid {
        match self {
            Solid::Circle { center, radius } => Solid::Circle {
                center: *center + d,
                radius: *radius,
            },
            Solid::Plate {
                from,
                to,
                thickness,
            } => Solid::Plate {
                from: *from + d,
                to: *to + d,
                thickness: *thickness,
            },
            Solid::Polygon { points } => Solid::Polygon {
                points: points.iter().map(|p| *p + d).collect(),
            },
            Solid::Union(parts) => Solid::Union(parts.iter().map(|s| s.translated(d)).collect()),
        }
    }
}

/// Coordinates of `p` in the frame of the mid-line `from` → `to`: the distance along it
/// from `from`, the signed distance across it (positive on the left) and its length (m).
fn plate_frame(from: Vector, to: Vector, p: Vector) -> (Real, Real, Real) {
    let len = from.distance(to);
    let e = if len > 0.0 {
        (to - from) / len
    } else {
        Vector::X
    };
    let u = p - from;
    (u.dot(e), e.perp_dot(u), len)
}

/// Rings of radius R − (k + ½) dx, each with the whole number of particles closest to
/// spacing dx, every other ring turned by half a spacing; a centre particle closes a disc
/// whose rings run out within the depth.
fn circle_points(c: Vector, radius: Real, dx: Real, depth: Real) -> Vec<Vector> {
    let mut out = Vec::new();
    for (k, d) in layer_depths(dx, depth).enumerate() {
        let r = radius - d;
        if r < 0.6 * dx {
            if r > -0.5 * dx {
                out.push(c);
            }
            break;
        }
        let n = ((std::f64::consts::TAU * r / dx).round() as usize).max(3);
        let shift = if k % 2 == 1 { 0.5 } else { 0.0 };
        for j in 0..n {
            let a = (j as Real + shift) * std::f64::consts::TAU / n as Real;
            out.push(c + Vector::new(a.cos(), a.sin()) * r);
        }
    }
    out
}

/// The depths (k + ½) dx (m) of the layers of boundary particles, down to `depth` (m).
fn layer_depths(dx: Real, depth: Real) -> impl Iterator<Item = Real> {
    (0..)
        .map(move |k| (k as Real + 0.5) * dx)
        .take_while(move |&d| d <= depth + 1e-9 * dx)
}

/// A plate filled with rows across and columns along, each of the whole number of
/// particles closest to spacing dx, centred in their cells, and kept down to `depth`
/// below the nearest face.
fn plate_points(from: Vector, to: Vector, thickness: Real, dx: Real, depth: Real) -> Vec<Vector> {
    let len = from.distance(to);
    let e = (to - from) / len;
    let n = e.perp();
    let rows = ((thickness / dx).round() as usize).max(1);
    let cols = ((len / dx).round() as usize).max(1);
    let (st, sl) = (thickness / rows as Real, len / cols as Real);
    let mut out = Vec::with_capacity(rows * cols);
    for j in 0..cols {
        let s = (j as Real + 0.5) * sl;
        for i in 0..rows {
            let q = -0.5 * thickness + (i as Real + 0.5) * st;
            let below = (0.5 * thickness - q.abs()).min(s).min(len - s);
            if below <= depth + 1e-9 * dx {
                out.push(from + e * s + n * q);
            }
        }
    }
    out
}

/// `points` less every point closer than `min_dist` to one kept before it (greedy, in
/// order), with a hash grid of cells `min_dist` wide.
fn dedupe(points: Vec<Vector>, min_dist: Real) -> Vec<Vector> {
    use std::collections::HashMap;
    let cell = |p: Vector| {
        (
            (p.x / min_dist).floor() as i64,
            (p.y / min_dist).floor() as i64,
        )
    };
    let mut grid: HashMap<(i64, i64), Vec<Vector>> = HashMap::new();
    let mut out = Vec::with_capacity(points.len());
    let d2 = min_dist * min_dist;
    for p in points {
        let (cx, cy) = cell(p);
        let near = (-1..=1).any(|ox| {
            (-1..=1).any(|oy| {
                grid.get(&(cx + ox, cy + oy))
                    .is_some_and(|v| v.iter().any(|q| q.distance_squared(p) < d2))
            })
        });
        if !near {
            grid.entry((cx, cy)).or_default().push(p);
            out.push(p);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const DX: Real = 0.01;

    fn min_spacing(pts: &[Vector]) -> Real {
        let mut m = Real::INFINITY;
        for (i, a) in pts.iter().enumerate() {
            for b in &pts[i + 1..] {
                m = m.min(a.distance(*b));
            }
        }
        m
    }

    #[test]
    fn signed_distances() {
        let c = Solid::Circle {
            center: Vector::new(1.0, 1.0),
            radius: 0.5,
        };
        assert!((c.distance(Vector::new(1.0, 1.0)) + 0.5).abs() < 1e-15);
        assert!((c.distance(Vector::new(2.0, 1.0)) - 0.5).abs() < 1e-15);
        let p = Solid::Plate {
            from: Vector::new(0.0, 0.0),
            to: Vector::new(0.0, -1.0),
            thickness: 0.1,
        };
        assert!((p.distance(Vector::new(0.0, -0.5)) + 0.05).abs() < 1e-15);
        assert!((p.distance(Vector::new(0.2, -0.5)) - 0.15).abs() < 1e-15);
        assert!((p.distance(Vector::new(0.0, -1.3)) - 0.3).abs() < 1e-12);
        // Beyond a corner: the distance to the corner.
        let d = p.distance(Vector::new(0.05 + 0.3, -1.4));
        assert!((d - 0.5).abs() < 1e-12, "{d}");
        let sq = Solid::polygon(vec![
            Vector::new(0.0, 0.0),
            Vector::new(0.0, 1.0),
            Vector::new(1.0, 1.0),
            Vector::new(1.0, 0.0),
        ]);
        assert!((sq.distance(Vector::new(0.5, 0.4)) + 0.4).abs() < 1e-15);
        assert!((sq.distance(Vector::new(0.5, 1.25)) - 0.25).abs() < 1e-15);
        let u = Solid::Union(vec![c.clone(), p.clone()]);
        let q = Vector::new(0.6, 0.2);
        assert_eq!(u.distance(q), c.distance(q).min(p.distance(q)));
        let rect = Solid::rectangle(Vector::new(0.0, 0.0), Vector::new(0.2, 1.0));
        assert!((rect.area() - 0.2).abs() < 1e-12);
        assert!((rect.distance(Vector::new(0.1, 0.5)) + 0.1).abs() < 1e-12);
    }

    /// Every boundary particle is inside, at the depth of a layer, no deeper than the
    /// support (unless the solid is thinner), and no two are closer than dx/2.
    #[test]
    fn boundary_particles_fill_to_the_support() {
        let support = 2.6 * DX;
        let shapes = [
            Solid::Circle {
                center: Vector::new(0.3, 0.4),
                radius: 0.1,
            },
            Solid::Plate {
                from: Vector::new(0.0, 0.0),
                to: Vector::new(0.3, -0.4),
                thickness: 0.08,
            },
            Solid::polygon(vec![
                Vector::new(0.0, 0.0),
                Vector::new(0.4, 0.0),
                Vector::new(0.4, 0.3),
                Vector::new(0.2, 0.1),
                Vector::new(0.0, 0.3),
            ]),
        ];
        for s in &shapes {
            let pts = s.boundary_points(DX, support);
            assert!(pts.len() > 20, "{s:?}");
            assert!(min_spacing(&pts) > 0.5 * DX, "{s:?}");
            for q in &pts {
                let d = -s.distance(*q);
                assert!(
                    d > 0.2 * DX && d < support + 0.5 * DX,
                    "{s:?}: {q} at depth {d}"
                );
            }
            // The surface is covered: every point of it, 2 dx or more from a vertex (an
            // acute corner's tip is left uncovered by the mitred layers), has a particle
            // within 1.2 dx.
            for outline in s.outlines() {
                let n = outline.len();
                for i in 0..n {
                    let (a, b) = (outline[i], outline[(i + 1) % n]);
                    let len = a.distance(b);
                    for k in 0..=10 {
                        let m = a + (b - a) * (k as Real / 10.0);
                        if m.distance(a).min(m.distance(b)) < 2.0 * DX && len > 4.0 * DX {
                            continue;
                        }
                        let nearest = pts
                            .iter()
                            .map(|q| q.distance(m))
                            .fold(Real::INFINITY, Real::min);
                        assert!(nearest < 1.2 * DX, "{s:?}: gap at {m}");
                    }
                }
            }
        }
        // Rings: the layer count follows the support; the area per particle is about dx².
        let c = &shapes[0];
        let pts = c.boundary_points(DX, support);
        let ring_area = std::f64::consts::PI * (0.1f64.powi(2) - (0.1 - 3.0 * DX).powi(2));
        let per = ring_area / pts.len() as Real;
        assert!((per / (DX * DX) - 1.0).abs() < 0.05, "{per}");
    }

    #[test]
    fn a_thin_plate_is_one_row_and_thin() {
        let p = Solid::Plate {
            from: Vector::new(0.0, 0.0),
            to: Vector::new(0.0, -0.5),
            thickness: DX,
        };
        let pts = p.boundary_points(DX, 2.6 * DX);
        assert_eq!(pts.len(), 50);
        assert!(pts.iter().all(|q| q.x.abs() < 1e-12));
        let thin = p.thin_parts(5.2 * DX);
        assert_eq!(thin.len(), 1);
        assert_eq!(thin[0].b, Vector::new(0.0, -0.5));
        assert!(p.thin_parts(0.5 * DX).is_empty());
    }

    #[test]
    fn a_boom_is_a_float_and_a_skirt() {
        let float = Solid::Circle {
            center: Vector::new(0.0, 0.0),
            radius: 0.3,
        };
        let skirt = Solid::Plate {
            from: Vector::new(0.0, 0.0),
            to: Vector::new(0.0, -0.9),
            thickness: 0.05,
        };
        let boom = Solid::Union(vec![float.clone(), skirt.clone()]);
        let dx = 0.043;
        let pts = boom.boundary_points(dx, 2.6 * dx);
        assert!(min_spacing(&pts) > 0.5 * dx);
        // Nothing deep inside the float: rings to the support, the skirt from dx/2
        // inside the float down to its tip, evenly.
        assert!(pts.iter().all(|q| boom.distance(*q) < 0.0));
        assert!(pts.iter().all(|q| q.length() > 0.3 - 3.0 * dx));
        let mut skirt_y: Vec<Real> = pts
            .iter()
            .filter(|q| q.x.abs() < 1e-12 && q.y < -0.3)
            .map(|q| q.y)
            .collect();
        skirt_y.sort_by(Real::total_cmp);
        let spacing = 0.9 / 21.0;
        assert!((skirt_y[0] - (-0.9 + 0.5 * spacing)).abs() < 1e-12);
        for w in skirt_y.windows(2) {
            assert!((w[1] - w[0] - spacing).abs() < 1e-9);
        }
        assert!(skirt_y[skirt_y.len() - 1] > -0.3 - spacing);
        // The skirt outside the float: 0.05 m wide from y = -0.29896 (where its faces meet
        // the circle) to -0.9.
        let exact = float.area() + 0.05 * (0.9 - (0.09f64 - 0.025 * 0.025).sqrt());
        assert!((boom.area() / exact - 1.0).abs() < 2e-3, "{}", boom.area());
        assert_eq!(boom.thin_parts(0.2).len(), 1);
        assert_eq!(boom.outlines().len(), 2);
    }
}
