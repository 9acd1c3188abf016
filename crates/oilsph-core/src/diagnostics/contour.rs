//! Shape diagnostics of one phase (area, perimeter, circularity, number of
//! contours) computed from SPH particles, e.g. for a rising oil plume or the
//! rising-bubble benchmark of Hysing, Turek et al. (2009).
//!
//! # Method
//!
//! **Inputs.** Particle positions `x_j = (x, y)` in m, a per-particle colour
//! `c_j` (1.0 for particles of the phase of interest, 0.0 for every other
//! fluid particle; *all* fluid particles must be passed, otherwise the
//! missing phase reads as "no neighbours" and the interface moves), the
//! particle volume `V_j = m_j / ρ_j` in m² and the smoothing length `h` in m.
//!
//! **Smoothed colour.** With the Wendland C2 kernel (support radius `2h`)
//!
//! ```text
//! W(r, h) = 7 / (4 π h²) · (1 − q/2)⁴ · (2q + 1),   q = r / h,  0 ≤ q ≤ 2   [1/m²]
//! ```
//!
//! the Shepard-normalised colour field is
//!
//! ```text
//! C(x) = Σ_j V_j c_j W(|x − x_j|, h) / Σ_j V_j W(|x − x_j|, h)   [-]
//! ```
//!
//! (the constant `7/(4πh²)` cancels in the ratio). Nodes with no particle
//! within `2h` get `C = 0`. `C` is sampled on a regular grid of spacing
//! `Δ = grid_spacing` (m) covering the bounding box of the colour-1 particles
//! (`c_j ≥ 0.5`) padded by `3h` on every side, so every grid-boundary node is
//! more than `2h` from all phase particles and has `C = 0`: all contours are
//! closed. Neighbours are found with a cell binning of the particles (bins of
//! size `2h`, 3 × 3 bins per node), so the cost is
//! `O(N + n_nodes · n_neighbours)`.
//!
//! **Iso-contour.** The interface is the iso-line `C = 1/2`, extracted with
//! marching squares: a node is *inside* when `C > 1/2`; on each cell edge
//! whose two nodes differ, the crossing point is linearly interpolated,
//! `x = x_a + (1/2 − C_a)/(C_b − C_a) · (x_b − x_a)`. The two ambiguous
//! (saddle) cases are resolved by the cell-centre average
//! `C_c = (C_00 + C_10 + C_11 + C_01)/4`: if `C_c > 1/2` the two inside
//! corners are connected, otherwise they are separated. Every segment is
//! oriented with the inside (`C > 1/2`) on its left, and segments are linked
//! through their shared cell edges into closed loops.
//!
//! **Outputs** ([`ShapeStats`]):
//!
//! * `perimeter` `P = Σ_s |x_s,end − x_s,start|` (m), the total length of all
//!   contour segments (all loops, holes included);
//! * `area` `A = ½ Σ_s (x_s,start · y_s,end − x_s,end · y_s,start)` (m²), the
//!   sum of the signed (shoelace) polygon areas of the oriented loops: outer
//!   boundaries are counter-clockwise and count positively, holes are
//!   clockwise and count negatively, so `A` is the area where `C > 1/2` as
//!   enclosed by the same polygons whose length is `P` (area and perimeter
//!   are therefore consistent: for a circle both converge to `πR²` and
//!   `2πR`);
//! * `circularity` `c = P_a / P = 2 √(π A) / P` (-), the perimeter `P_a` of
//!   the circle with the same area divided by the actual perimeter, as
//!   defined by Hysing et al. (2009) (`c = 1` for a circle, `c < 1`
//!   otherwise). It is `NaN` when there is no contour (`P = 0`, e.g. no
//!   colour-1 particle at all);
//! * `contours`, the number of closed loops (separate blobs and holes each
//!   count as one).
//!
//! **Resolution.** The kernel smooths the colour step over about `2h`, so
//! sharp corners are rounded with a radius of order `h` (a square of side
//! `L` reads slightly too circular) and features thinner than about `2h`
//! vanish. `grid_spacing` of `dx/2` (half the particle spacing) is
//! sufficient; the grid error is second order in `Δ`.
//!
//! # Reference
//!
//! S. Hysing, S. Turek, D. Kuzmin, N. Parolini, E. Burman, S. Ganesan,
//! L. Tobiska (2009), *Quantitative benchmark computations of
//! two-dimensional bubble dynamics*, Int. J. Numer. Meth. Fluids 60:1259–1288,
//! doi:10.1002/fld.1934.

use std::collections::{HashMap, HashSet};

/// Shape statistics of the region where the smoothed colour exceeds 1/2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeStats {
    /// Area `A` where `C > 1/2`: sum of the signed polygon areas of the
    /// contour loops (holes negative), in m².
    pub area: f64,
    /// Perimeter `P`: total length of all contour segments, in m.
    pub perimeter: f64,
    /// Circularity `2 √(π A) / P` (Hysing et al. 2009), dimensionless;
    /// `NaN` when there is no contour (`P = 0`).
    pub circularity: f64,
    /// Number of closed contour loops (blobs and holes each count once).
    pub contours: usize,
}

/// Computes the [`ShapeStats`] of the phase marked by `colour` (see the
/// module documentation for the method and equations).
///
/// * `points`: particle positions (m), all fluid particles;
/// * `colour`: 1.0 for particles of the phase of interest, 0.0 otherwise;
///   particles with `colour ≥ 0.5` define the grid's bounding box;
/// * `volume`: particle volumes `V_j = m_j / ρ_j` (m²);
/// * `h`: SPH smoothing length (m), kernel support `2h`;
/// * `grid_spacing`: sampling grid spacing (m), e.g. half the particle
///   spacing.
///
/// Without colour-1 particles (or if `C` nowhere exceeds 1/2) the result is
/// `area = 0`, `perimeter = 0`, `contours = 0` and `circularity = NaN`.
/// Particles with non-finite positions are ignored.
///
/// # Panics
///
/// If `colour` or `volume` differ in length from `points`, or if `h` or
/// `grid_spacing` is not finite and positive.
pub fn phase_shape(
    points: &[[f64; 2]],
    colour: &[f64],
    volume: &[f64],
    h: f64,
    grid_spacing: f64,
) -> ShapeStats {
    assert_eq!(colour.len(), points.len(), "colour.len() != points.len()");
    assert_eq!(volume.len(), points.len(), "volume.len() != points.len()");
    assert!(h.is_finite() && h > 0.0, "h must be finite and > 0");
    assert!(
        grid_spacing.is_finite() && grid_spacing > 0.0,
        "grid_spacing must be finite and > 0"
    );

    // Bounding box of the phase particles.
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for (p, &c) in points.iter().zip(colour) {
        if c >= 0.5 && p[0].is_finite() && p[1].is_finite() {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
    }
    if lo[0] > hi[0] {
        return stats_from(0.0, 0.0, 0);
    }

    let pad = 3.0 * h;
    let origin = [lo[0] - pad, lo[1] - pad];
    let nx = ((hi[0] + pad - origin[0]) / grid_spacing).ceil() as usize + 1;
    let ny = ((hi[1] + pad - origin[1]) / grid_spacing).ceil() as usize + 1;

    let values = sample_colour(points, colour, volume, h, origin, grid_spacing, nx, ny);
    let c = march(&values, nx, ny, grid_spacing);
    stats_from(c.area, c.perimeter, c.loops)
}

/// Assembles the statistics, with `circularity = NaN` for `perimeter = 0`.
fn stats_from(area: f64, perimeter: f64, contours: usize) -> ShapeStats {
    let circularity = if perimeter > 0.0 {
        2.0 * (std::f64::consts::PI * area.max(0.0)).sqrt() / perimeter
    } else {
        f64::NAN
    };
    ShapeStats {
        area,
        perimeter,
        circularity,
        contours,
    }
}

/// Samples the Shepard-normalised colour on the `nx × ny` grid with node
/// `(i, k)` at `origin + (i, k) · gs`; values are stored row-major
/// (`k · nx + i`).
#[allow(clippy::too_many_arguments)]
fn sample_colour(
    points: &[[f64; 2]],
    colour: &[f64],
    volume: &[f64],
    h: f64,
    origin: [f64; 2],
    gs: f64,
    nx: usize,
    ny: usize,
) -> Vec<f64> {
    let support = 2.0 * h;
    let support2 = support * support;
    let inv_h = 1.0 / h;

    // Bins of size 2h over the grid box extended by 2h.
    let bin0 = [origin[0] - support, origin[1] - support];
    let extent = [
        (nx - 1) as f64 * gs + 2.0 * support,
        (ny - 1) as f64 * gs + 2.0 * support,
    ];
    let nbx = (extent[0] / support).ceil() as usize + 1;
    let nby = (extent[1] / support).ceil() as usize + 1;
    let bin_of = |p: &[f64; 2]| -> Option<usize> {
        let u = p[0] - bin0[0];
        let v = p[1] - bin0[1];
        // Negated comparisons so that NaN positions are rejected too.
        if !(u >= 0.0 && v >= 0.0 && u <= extent[0] && v <= extent[1]) {
            return None;
        }
        let bx = ((u / support) as usize).min(nbx - 1);
        let by = ((v / support) as usize).min(nby - 1);
        Some(by * nbx + bx)
    };

    // Counting sort of the particles into bins (compressed storage).
    let mut start = vec![0usize; nbx * nby + 1];
    let bins: Vec<Option<usize>> = points.iter().map(bin_of).collect();
    for b in bins.iter().flatten() {
        start[b + 1] += 1;
    }
    for b in 0..nbx * nby {
        start[b + 1] += start[b];
    }
    let mut fill = start.clone();
    let mut sorted = vec![0usize; start[nbx * nby]];
    for (j, b) in bins.iter().enumerate() {
        if let Some(b) = *b {
            sorted[fill[b]] = j;
            fill[b] += 1;
        }
    }

    let mut values = vec![0.0; nx * ny];
    for k in 0..ny {
        let y = origin[1] + k as f64 * gs;
        let by = ((y - bin0[1]) / support) as usize;
        for i in 0..nx {
            let x = origin[0] + i as f64 * gs;
            let bx = ((x - bin0[0]) / support) as usize;
            let mut num = 0.0;
            let mut den = 0.0;
            for cy in by.saturating_sub(1)..(by + 2).min(nby) {
                for cx in bx.saturating_sub(1)..(bx + 2).min(nbx) {
                    let b = cy * nbx + cx;
                    for &j in &sorted[start[b]..start[b + 1]] {
                        let dx = x - points[j][0];
                        let dy = y - points[j][1];
                        let r2 = dx * dx + dy * dy;
                        if r2 < support2 {
                            let q = r2.sqrt() * inv_h;
                            let t = 1.0 - 0.5 * q;
                            let w = volume[j] * (t * t) * (t * t) * (2.0 * q + 1.0);
                            num += w * colour[j];
                            den += w;
                        }
                    }
                }
            }
            values[k * nx + i] = if den > 0.0 { num / den } else { 0.0 };
        }
    }
    values
}

/// Result of the marching-squares extraction, in grid-local coordinates.
#[derive(Debug)]
struct Contours {
    /// Signed area enclosed by the oriented loops.
    area: f64,
    /// Total segment length.
    perimeter: f64,
    /// Number of closed loops.
    loops: usize,
}

/// Iso-level of the interface.
const ISO: f64 = 0.5;

/// Extracts the `C = 1/2` contour of the row-major `nx × ny` node values with
/// spacing `gs` and returns its signed area, length and number of loops.
///
/// Crossings are identified by the cell edge they lie on: horizontal edge
/// `(i, k)`–`(i+1, k)` has id `k (nx−1) + i`, vertical edge
/// `(i, k)`–`(i, k+1)` has id `H + k nx + i` with `H = (nx−1) ny`.
fn march(values: &[f64], nx: usize, ny: usize, gs: f64) -> Contours {
    let n_h = (nx - 1) * ny;
    let inside = |i: usize, k: usize| values[k * nx + i] > ISO;
    // Crossing point on an edge, always interpolated from the edge's lower
    // node so that both adjacent cells get bit-identical points.
    let point = |e: usize| -> [f64; 2] {
        let (a, b, i, k, horizontal) = if e < n_h {
            let (i, k) = (e % (nx - 1), e / (nx - 1));
            (k * nx + i, k * nx + i + 1, i, k, true)
        } else {
            let (i, k) = ((e - n_h) % nx, (e - n_h) / nx);
            (k * nx + i, (k + 1) * nx + i, i, k, false)
        };
        let t = (ISO - values[a]) / (values[b] - values[a]);
        let (x, y) = (i as f64 * gs, k as f64 * gs);
        if horizontal {
            [x + t * gs, y]
        } else {
            [x, y + t * gs]
        }
    };

    // Oriented segments: start edge -> end edge (inside on the left).
    let mut next: HashMap<usize, usize> = HashMap::new();
    let mut area2 = 0.0;
    let mut perimeter = 0.0;
    for k in 0..ny.saturating_sub(1) {
        for i in 0..nx - 1 {
            // Corners counter-clockwise: (i,k), (i+1,k), (i+1,k+1), (i,k+1);
            // edge m joins corner m to corner m+1.
            let ins = [
                inside(i, k),
                inside(i + 1, k),
                inside(i + 1, k + 1),
                inside(i, k + 1),
            ];
            if ins.iter().all(|&b| b) || ins.iter().all(|&b| !b) {
                continue;
            }
            let edges = [
                k * (nx - 1) + i,
                n_h + k * nx + i + 1,
                (k + 1) * (nx - 1) + i,
                n_h + k * nx + i,
            ];
            let crossing: Vec<usize> = (0..4).filter(|&m| ins[m] != ins[(m + 1) % 4]).collect();
            let centre_inside = if crossing.len() == 4 {
                let avg = 0.25
                    * (values[k * nx + i]
                        + values[k * nx + i + 1]
                        + values[(k + 1) * nx + i + 1]
                        + values[(k + 1) * nx + i]);
                avg > ISO
            } else {
                false
            };
            for (pos, &m) in crossing.iter().enumerate() {
                // Walking the cell boundary counter-clockwise, an "exit"
                // crossing goes inside -> outside. Each segment runs from an
                // exit to an entry crossing, which puts the inside on its left.
                if !ins[m] {
                    continue;
                }
                let partner = if crossing.len() == 2 {
                    crossing[1 - pos]
                } else if centre_inside {
                    // Inside corners connected: cut off the outside corner
                    // that follows this exit.
                    (m + 1) % 4
                } else {
                    // Inside corners separated: cut off this inside corner.
                    (m + 3) % 4
                };
                let (from, to) = (edges[m], edges[partner]);
                let (p, q) = (point(from), point(to));
                area2 += p[0] * q[1] - q[0] * p[1];
                perimeter += (q[0] - p[0]).hypot(q[1] - p[1]);
                let previous = next.insert(from, to);
                debug_assert!(previous.is_none(), "edge {from} starts two segments");
            }
        }
    }

    // Count the closed loops by following the links.
    let mut loops = 0;
    let mut visited: HashSet<usize> = HashSet::with_capacity(next.len());
    for &s in next.keys() {
        if visited.contains(&s) {
            continue;
        }
        loops += 1;
        let mut e = s;
        while visited.insert(e) {
            match next.get(&e) {
                Some(&n) => e = n,
                None => break, // open chain: cannot occur on a padded grid
            }
        }
    }

    Contours {
        area: 0.5 * area2,
        perimeter,
        loops,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Particle spacing of the test lattices (m).
    const DX: f64 = 0.01;
    /// Smoothing length of the tests, h = 2 dx (support 4 dx).
    ///
    /// On a square lattice the colour step is a staircase that the kernel
    /// only partly smooths; the residual waviness of the C = 1/2 line adds
    /// length, so the circularity of a lattice circle depends on h/dx
    /// (measured 0.986 at 1.3, 0.991 at 1.5, 0.997 at 2.0, grid dx/2).
    const H: f64 = 2.0 * DX;
    /// Sampling grid spacing dx/2.
    const GS: f64 = 0.5 * DX;

    /// Square lattice of spacing `DX` filling the unit box, colour from `f`.
    fn lattice(f: impl Fn(f64, f64) -> bool) -> (Vec<[f64; 2]>, Vec<f64>, Vec<f64>) {
        let n = (1.0 / DX).round() as usize;
        let mut p = Vec::with_capacity(n * n);
        let mut c = Vec::with_capacity(n * n);
        for k in 0..n {
            for i in 0..n {
                let (x, y) = ((i as f64 + 0.5) * DX, (k as f64 + 0.5) * DX);
                p.push([x, y]);
                c.push(if f(x, y) { 1.0 } else { 0.0 });
            }
        }
        let v = vec![DX * DX; p.len()];
        (p, c, v)
    }

    /// Shape statistics of a lattice and the area `Σ_j V_j c_j` that the
    /// colour-1 particles actually represent.
    fn shape_h(f: impl Fn(f64, f64) -> bool, h: f64) -> (ShapeStats, f64) {
        let (p, c, v) = lattice(f);
        let represented = c.iter().zip(&v).map(|(c, v)| c * v).sum();
        (phase_shape(&p, &c, &v, h, GS), represented)
    }

    fn shape(f: impl Fn(f64, f64) -> bool) -> (ShapeStats, f64) {
        shape_h(f, H)
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    fn in_circle(x: f64, y: f64, cx: f64, cy: f64, r: f64) -> bool {
        (x - cx).powi(2) + (y - cy).powi(2) < r * r
    }

    fn in_ellipse(x: f64, y: f64, a: f64, b: f64) -> bool {
        ((x - 0.5) / a).powi(2) + ((y - 0.5) / b).powi(2) < 1.0
    }

    #[test]
    fn circle_area_and_circularity() {
        let r = 0.25;
        let (s, lat) = shape(|x, y| in_circle(x, y, 0.5, 0.5, r));
        eprintln!(
            "circle: {s:?}, area err {:+.3e} (vs particles {:+.3e}), perimeter err {:+.3e}",
            s.area / (PI * r * r) - 1.0,
            s.area / lat - 1.0,
            s.perimeter / (2.0 * PI * r) - 1.0
        );
        assert_eq!(s.contours, 1);
        assert!(rel(s.area, PI * r * r) < 0.01, "{s:?}");
        assert!(rel(s.area, lat) < 0.005, "{s:?} vs {lat}");
        assert!(rel(s.perimeter, 2.0 * PI * r) < 0.01, "{s:?}");
        assert!((s.circularity - 1.0).abs() < 0.01, "{s:?}");
    }

    /// With the smaller, also common, h = 1.3 dx the lattice waviness costs
    /// about 1.4 % of circularity (see [`H`]); 2 % tolerance.
    #[test]
    fn circle_with_small_smoothing_length() {
        let r = 0.25;
        let (s, _) = shape_h(|x, y| in_circle(x, y, 0.5, 0.5, r), 1.3 * DX);
        eprintln!("circle h=1.3dx: {s:?}");
        assert_eq!(s.contours, 1);
        assert!(rel(s.area, PI * r * r) < 0.01, "{s:?}");
        assert!((s.circularity - 1.0).abs() < 0.02, "{s:?}");
    }

    #[test]
    fn ellipse_circularity_matches_ramanujan() {
        let (a, b) = (0.3, 0.15);
        let (s, _) = shape(|x, y| in_ellipse(x, y, a, b));
        let perim = PI * (3.0 * (a + b) - ((3.0 * a + b) * (a + 3.0 * b)).sqrt());
        let exact = 2.0 * PI * (a * b).sqrt() / perim;
        eprintln!(
            "ellipse: {s:?}, exact circularity {exact:.5}, err {:+.3e}",
            s.circularity / exact - 1.0
        );
        assert_eq!(s.contours, 1);
        assert!(rel(s.area, PI * a * b) < 0.01, "{s:?}");
        assert!(rel(s.circularity, exact) < 0.02, "{s:?} vs {exact}");
    }

    /// The kernel rounds the corners (radius of order h), which shortens the
    /// perimeter and raises the circularity above the exact 2√π/4 ≈ 0.886
    /// (measured +2.1 % at h = 2 dx, +1.4 % at h = 1.3 dx, side 40 dx); hence
    /// the 3 % tolerance. It must stay below the circle's value.
    #[test]
    fn square_circularity_close_to_exact() {
        let l = 0.4;
        let (s, _) = shape(|x, y| (x - 0.5).abs() < 0.5 * l && (y - 0.5).abs() < 0.5 * l);
        let exact = 2.0 * PI.sqrt() / 4.0;
        eprintln!(
            "square: {s:?}, exact circularity {exact:.5}, err {:+.3e}",
            s.circularity / exact - 1.0
        );
        assert_eq!(s.contours, 1);
        assert!(rel(s.area, l * l) < 0.01, "{s:?}");
        assert!(rel(s.circularity, exact) < 0.03, "{s:?} vs {exact}");
    }

    #[test]
    fn two_separate_circles_give_two_contours() {
        let r = 0.15;
        let (s, lat) = shape(|x, y| in_circle(x, y, 0.25, 0.5, r) || in_circle(x, y, 0.75, 0.5, r));
        assert_eq!(s.contours, 2, "{s:?}");
        // The lattice itself over-represents these small circles by 1.2 %;
        // the smoothed iso-line of a curved blob sits slightly inside it.
        assert!(rel(s.area, 2.0 * PI * r * r) < 0.015, "{s:?}");
        assert!(rel(s.area, lat) < 0.01, "{s:?} vs {lat}");
        assert!(rel(s.perimeter, 4.0 * PI * r) < 0.01, "{s:?}");
    }

    #[test]
    fn annulus_hole_counts_negatively() {
        let (r_out, r_in) = (0.35, 0.15);
        let (s, _) =
            shape(|x, y| in_circle(x, y, 0.5, 0.5, r_out) && !in_circle(x, y, 0.5, 0.5, r_in));
        assert_eq!(s.contours, 2, "{s:?}");
        assert!(
            rel(s.area, PI * (r_out * r_out - r_in * r_in)) < 0.01,
            "{s:?}"
        );
        assert!(rel(s.perimeter, 2.0 * PI * (r_out + r_in)) < 0.01, "{s:?}");
    }

    /// Phase particles with no other fluid around (all fluid particles not
    /// passed): `C = 1` wherever a particle is within 2h, so the blob reads
    /// inflated by almost 2h, but its contour must still be one closed loop
    /// inside the 3h-padded grid (a grid padded by less than 2h would cut it
    /// open along the grid boundary).
    #[test]
    fn isolated_blob_is_inflated_but_closed() {
        let r = 0.25;
        let (p, c, v) = lattice(|x, y| in_circle(x, y, 0.5, 0.5, r));
        let keep: Vec<usize> = (0..p.len()).filter(|&j| c[j] > 0.5).collect();
        let p: Vec<[f64; 2]> = keep.iter().map(|&j| p[j]).collect();
        let s = phase_shape(&p, &vec![1.0; p.len()], &v[..p.len()], H, GS);
        assert_eq!(s.contours, 1, "{s:?}");
        assert!(s.area > PI * r * r, "{s:?}");
        assert!(s.area < PI * (r + 2.0 * H).powi(2), "{s:?}");
        // C jumps from 1 to 0 between nodes, so the line is a grid staircase:
        // its circularity (measured 0.906) is not meaningful here.
    }

    #[test]
    fn no_phase_particles_gives_zero_and_nan() {
        let (s, _) = shape(|_, _| false);
        assert_eq!(s.area, 0.0);
        assert_eq!(s.perimeter, 0.0);
        assert_eq!(s.contours, 0);
        assert!(s.circularity.is_nan());
        let e = phase_shape(&[], &[], &[], H, GS);
        assert_eq!((e.area, e.perimeter, e.contours), (0.0, 0.0, 0));
        assert!(e.circularity.is_nan());
    }

    #[test]
    fn translation_invariance() {
        let (p, c, v) = lattice(|x, y| in_ellipse(x, y, 0.3, 0.15));
        let s0 = phase_shape(&p, &c, &v, H, GS);
        let shifted: Vec<[f64; 2]> = p.iter().map(|q| [q[0] + 12.345, q[1] - 6.789]).collect();
        let s1 = phase_shape(&shifted, &c, &v, H, GS);
        assert_eq!(s0.contours, s1.contours);
        assert!(rel(s1.area, s0.area) < 1e-9, "{s0:?} {s1:?}");
        assert!(rel(s1.perimeter, s0.perimeter) < 1e-9, "{s0:?} {s1:?}");
        assert!(rel(s1.circularity, s0.circularity) < 1e-9, "{s0:?} {s1:?}");
    }

    #[test]
    fn grid_refinement_changes_little() {
        let (p, c, v) = lattice(|x, y| in_circle(x, y, 0.5, 0.5, 0.25));
        let coarse = phase_shape(&p, &c, &v, H, DX);
        let fine = phase_shape(&p, &c, &v, H, 0.25 * DX);
        assert_eq!((coarse.contours, fine.contours), (1, 1));
        assert!(rel(coarse.area, fine.area) < 2e-3, "{coarse:?} {fine:?}");
        assert!(
            rel(coarse.perimeter, fine.perimeter) < 2e-3,
            "{coarse:?} {fine:?}"
        );
    }

    /// 4 × 4 nodes, value 1 at (1,1) and (2,2), `d` at (2,1) and (1,2), 0
    /// elsewhere: the central cell is a saddle.
    fn saddle_grid(d: f64) -> Vec<f64> {
        let mut v = vec![0.0; 16];
        v[4 + 1] = 1.0;
        v[2 * 4 + 2] = 1.0;
        v[4 + 2] = d;
        v[2 * 4 + 1] = d;
        v
    }

    #[test]
    fn saddle_resolved_by_cell_centre_average() {
        // Centre average (1 + 1 + 0.2 + 0.2)/4 = 0.6 > 0.5: corners joined.
        let joined = march(&saddle_grid(0.2), 4, 4, 1.0);
        assert_eq!(joined.loops, 1, "{joined:?}");
        // Centre average (1 + 1 + 0 + 0)/4 = 0.5, not > 0.5: separated.
        let split = march(&saddle_grid(0.0), 4, 4, 1.0);
        assert_eq!(split.loops, 2, "{split:?}");
        // Two separate diamonds with half-diagonal 1/2: area 2 · 0.5.
        assert!((split.area - 1.0).abs() < 1e-12, "{split:?}");
        assert!(
            (split.perimeter - 4.0 * 2f64.sqrt()).abs() < 1e-12,
            "{split:?}"
        );
        assert!(joined.area > split.area, "{joined:?} {split:?}");
    }

    #[test]
    fn single_node_diamond_is_counter_clockwise() {
        // One inside node of value 1 among zeros, spacing 2: diamond with
        // half-diagonal 1, area +2 (positive: inside on the segments' left).
        let mut v = vec![0.0; 9];
        v[4] = 1.0;
        let c = march(&v, 3, 3, 2.0);
        assert_eq!(c.loops, 1);
        assert!((c.area - 2.0).abs() < 1e-12, "{c:?}");
        assert!((c.perimeter - 4.0 * 2f64.sqrt()).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn smoothed_colour_is_shepard_normalised() {
        // Uniform colour 1 gives exactly 1 wherever there are neighbours and
        // 0 beyond the support; a half-plane step gives 1/2 on the step.
        let pts = [[0.0, 0.0], [DX, 0.0]];
        let v = sample_colour(&pts, &[1.0, 1.0], &[1.0, 3.0], H, [0.0, 0.0], DX, 9, 1);
        assert!(
            (v[0] - 1.0).abs() < 1e-14 && (v[1] - 1.0).abs() < 1e-14,
            "{v:?}"
        );
        assert_eq!(v[8], 0.0, "{v:?}");
        let w = sample_colour(
            &pts,
            &[1.0, 0.0],
            &[1.0, 1.0],
            H,
            [0.0, 0.0],
            0.5 * DX,
            3,
            1,
        );
        assert!(
            (w[1] - 0.5).abs() < 1e-14 && w[0] > 0.5 && w[2] < 0.5,
            "{w:?}"
        );
    }

    #[test]
    #[should_panic(expected = "colour.len()")]
    fn mismatched_lengths_panic() {
        let _ = phase_shape(&[[0.0, 0.0]], &[], &[1.0], H, GS);
    }
}
