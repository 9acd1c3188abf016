//! Plane geometry: point-in-shape tests, distances, offset polylines, segment
//! intersections ([`self`]) and solid shapes with their signed distance and boundary
//! particles ([`solid`]). All lengths in m.

pub mod solid;

pub use solid::Solid;

use crate::math::{Real, Vector};

/// Distance from `p` to the segment [`a`, `b`].
pub fn distance_to_segment(p: Vector, a: Vector, b: Vector) -> Real {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// Even–odd (ray casting) point-in-polygon test.
pub fn point_in_polygon(p: Vector, poly: &[Vector]) -> bool {
    let mut inside = false;
    let n = poly.len();
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Twice the signed area of the polygon `poly` (m²): positive when its vertices run
/// counter-clockwise (the shoelace formula).
pub fn signed_area2(poly: &[Vector]) -> Real {
    let n = poly.len();
    (0..n).map(|i| poly[i].perp_dot(poly[(i + 1) % n])).sum()
}

/// True when the open segments [`a`, `b`] and [`c`, `d`] cross or touch (collinear
/// overlaps included).
pub fn segments_intersect(a: Vector, b: Vector, c: Vector, d: Vector) -> bool {
    let o = |p: Vector, q: Vector, r: Vector| (q - p).perp_dot(r - p);
    let on = |p: Vector, q: Vector, r: Vector| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on(c, d, a))
        || (d2 == 0.0 && on(c, d, b))
        || (d3 == 0.0 && on(a, b, c))
        || (d4 == 0.0 && on(a, b, d))
}

/// The first pair of edges (indices of their first vertices) of the closed polygon `poly`
/// that cross, if any: `None` for a simple polygon. Adjacent edges share a vertex and are
/// not counted. O(n²), for case set-up.
pub fn self_intersection(poly: &[Vector]) -> Option<(usize, usize)> {
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let (c, d) = (poly[j], poly[(j + 1) % n]);
            if segments_intersect(a, b, c, d) {
                return Some((i, j));
            }
        }
    }
    None
}

/// Left normal of the direction `d` (unit).
#[inline]
pub fn left_normal(d: Vector) -> Vector {
    Vector::new(-d.y, d.x)
}

/// The segments of a polyline, closing it if asked.
pub fn segments(points: &[Vector], closed: bool) -> Vec<(Vector, Vector)> {
    let mut s: Vec<(Vector, Vector)> = points.windows(2).map(|w| (w[0], w[1])).collect();
    if closed && points.len() > 2 {
        s.push((points[points.len() - 1], points[0]));
    }
    s
}

/// The polyline offset by `dist` along `sign ×` each segment's left normal, with mitre
/// joins at interior vertices.
pub fn offset_polyline(points: &[Vector], closed: bool, dist: Real, sign: Real) -> Vec<Vector> {
    let n = points.len();
    let seg_normal = |a: Vector, b: Vector| left_normal((b - a).normalize_or_zero()) * sign;
    let nseg = if closed { n } else { n - 1 };
    let normals: Vec<Vector> = (0..nseg)
        .map(|k| seg_normal(points[k], points[(k + 1) % n]))
        .collect();
    (0..n)
        .map(|k| {
            let prev = if k > 0 {
                Some(normals[k - 1])
            } else if closed {
                Some(normals[nseg - 1])
            } else {
                None
            };
            let next = if k < nseg { Some(normals[k]) } else { None };
            let off = match (prev, next) {
                (Some(a), Some(b)) => {
                    let denom = 1.0 + a.dot(b);
                    if denom > 1e-6 {
                        (a + b) / denom
                    } else {
                        a
                    }
                }
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => Vector::ZERO,
            };
            points[k] + off * dist
        })
        .collect()
}

/// Points along a polyline at spacing `dx`, vertices included.
///
/// Segments between two corners (interior vertices) get the spacing closest to `dx` that
/// fits a whole number of intervals. A segment that ends at a free end of an open polyline
/// is stepped at exactly `dx` from its corner, so that wall particles line up with the
/// fluid lattice (a side wall rising from a bed corner has its particles at the heights of
/// the fluid rows) and the remainder, less than `dx`, is left at the free end.
pub fn discretise_polyline(points: &[Vector], closed: bool, dx: Real) -> Vec<Vector> {
    let mut out = Vec::new();
    let segs = segments(points, closed);
    let nseg = segs.len();
    for (k, (a, b)) in segs.iter().enumerate() {
        let a_free = !closed && k == 0;
        let b_free = !closed && k + 1 == nseg;
        let len = a.distance(*b);
        let dir = (*b - *a) / len;
        let steps = ((len / dx) * (1.0 + 1e-9)).floor() as usize;
        match (a_free, b_free) {
            (false, true) if nseg > 1 => {
                // From the corner a towards the free end b, at exactly dx.
                for m in 0..=steps {
                    out.push(*a + dir * (m as Real * dx));
                }
            }
            (true, false) => {
                // From the free end a to the corner b, measured back from b at exactly dx.
                for m in (1..=steps).rev() {
                    out.push(*b - dir * (m as Real * dx));
                }
            }
            _ => {
                let n = ((len / dx).round() as usize).max(1);
                for m in 0..n {
                    out.push(*a + (*b - *a) * (m as Real / n as Real));
                }
                if b_free {
                    out.push(*b);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_and_segment() {
        let sq = [
            Vector::new(0.0, 0.0),
            Vector::new(1.0, 0.0),
            Vector::new(1.0, 1.0),
            Vector::new(0.0, 1.0),
        ];
        assert!(point_in_polygon(Vector::new(0.5, 0.5), &sq));
        assert!(!point_in_polygon(Vector::new(1.5, 0.5), &sq));
        let d = distance_to_segment(Vector::new(0.5, 2.0), sq[0], sq[1]);
        assert!((d - 2.0).abs() < 1e-15);
        let d = distance_to_segment(Vector::new(2.0, 0.0), sq[0], sq[1]);
        assert!((d - 1.0).abs() < 1e-15);
    }

    #[test]
    fn area_and_self_intersection() {
        let sq = [
            Vector::new(0.0, 0.0),
            Vector::new(2.0, 0.0),
            Vector::new(2.0, 1.0),
            Vector::new(0.0, 1.0),
        ];
        assert_eq!(signed_area2(&sq), 4.0);
        let rev: Vec<Vector> = sq.iter().rev().copied().collect();
        assert_eq!(signed_area2(&rev), -4.0);
        assert_eq!(self_intersection(&sq), None);
        // A bow tie: edges 0 and 2 cross.
        let bow = [sq[0], sq[2], sq[1], sq[3]];
        assert_eq!(self_intersection(&bow), Some((0, 2)));
        assert!(segments_intersect(sq[0], sq[2], sq[1], sq[3]));
        assert!(!segments_intersect(sq[0], sq[1], sq[3], sq[2]));
    }

    #[test]
    fn offset_of_a_tank_is_a_mitred_box() {
        let tank = [
            Vector::new(0.0, 3.0),
            Vector::new(0.0, 0.0),
            Vector::new(4.0, 0.0),
            Vector::new(4.0, 3.0),
        ];
        // Travelling down, right, up: the inside is on the left, so lay particles right.
        let off = offset_polyline(&tank, false, 0.005, -1.0);
        let expect = [
            (-0.005, 3.0),
            (-0.005, -0.005),
            (4.005, -0.005),
            (4.005, 3.0),
        ];
        for (p, e) in off.iter().zip(expect) {
            assert!(
                (p.x - e.0).abs() < 1e-12 && (p.y - e.1).abs() < 1e-12,
                "{p}"
            );
        }
        let pts = discretise_polyline(&off, false, 0.01);
        // Side walls stepped at exactly dx from the bed corners (300 + 301 points), the
        // bed between the corners in 401 intervals of 0.01 m.
        assert_eq!(pts.len(), 300 + 401 + 301);
        // Side-wall particles sit at the heights of the fluid rows (j + ½) dx.
        for p in &pts[..300] {
            let row = p.y / 0.01 - 0.5;
            assert!((row - row.round()).abs() < 1e-6, "y = {}", p.y);
        }
        for w in pts.windows(2) {
            let d = w[0].distance(w[1]);
            assert!((d - 0.01).abs() < 1e-4, "spacing {d}");
        }
    }
}
