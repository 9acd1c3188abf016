//! Free-surface gauges: the elevation η(t) of the water surface at fixed x.
//!
//! Along the vertical line at x the kernel-summed fluid fraction
//!
//! φ(y) = Σ_j V_j W(|(x, y) − r_j|),  V_j = m_j/ρ_j,
//!
//! over fluid particles j (walls excluded) is about 1 inside the water, 0 outside and about
//! ½ at the free surface. It is sampled upwards from the lowest fluid particle within the
//! kernel support of the line, in steps of Δy = dx/4, up to one support above the highest.
//! The surface is where φ drops through ½ above the *highest* sample with φ > ½, at the
//! height found by linear interpolation between that sample and the next one up. Searching
//! from the top makes the result insensitive to the dip of φ next to the bed (wall
//! particles are not summed), and a single spray particle (φ ≤ V W(0) ≈ 0.33 at its
//! centre for h = 1.3 dx) is never taken for water; a detached blob larger than about h is.
//! η = surface − still-water level. A dry line (no sample above ½) gives no surface
//! (NaN in `gauges.csv`).
//!
//! Units: lengths in m, V in m² (2D), W in 1/m².

use crate::kernel::Kernel;
use crate::math::Real;
use crate::particles::{Kind, Particles};
use rayon::prelude::*;

/// The height (m) of the free surface above the vertical line at `x` (m), sampled every
/// `dy` (m); `None` when no fluid is there.
pub fn surface_height<K: Kernel>(kernel: &K, p: &Particles, x: Real, dy: Real) -> Option<Real> {
    let s = kernel.support();
    // (y, |x_j − x|², V_j) of the fluid particles within the support of the line.
    let mut strip: Vec<(Real, Real, Real)> = (0..p.len())
        .filter(|&j| p.kind[j] == Kind::Fluid && (p.pos[j].x - x).abs() < s)
        .map(|j| {
            let ddx = p.pos[j].x - x;
            (p.pos[j].y, ddx * ddx, p.mass[j] / p.rho[j])
        })
        .collect();
    if strip.is_empty() || !(dy.is_finite() && dy > 0.0) {
        return None;
    }
    strip.sort_by(|a, b| a.0.total_cmp(&b.0));
    let y0 = strip[0].0;
    let y1 = strip[strip.len() - 1].0 + s;
    let n = ((y1 - y0) / dy).ceil() as usize + 1;
    let s2 = s * s;
    let mut lo = 0;
    let mut hi = 0;
    let mut fractions = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let y = y0 + k as Real * dy;
        while lo < strip.len() && strip[lo].0 <= y - s {
            lo += 1;
        }
        while hi < strip.len() && strip[hi].0 < y + s {
            hi += 1;
        }
        let phi: Real = strip[lo..hi]
            .iter()
            .map(|&(yj, dx2, v)| {
                let r2 = dx2 + (yj - y) * (yj - y);
                if r2 < s2 {
                    v * kernel.w(r2.sqrt())
                } else {
                    0.0
                }
            })
            .sum();
        fractions.push((y, phi));
    }
    let level = crate::case::flume::defaults::SURFACE_FRACTION;
    let k = fractions.iter().rposition(|&(_, phi)| phi > level)?;
    let (ya, fa) = fractions[k];
    let (yb, fb) = *fractions.get(k + 1)?;
    Some(ya + (yb - ya) * (fa - level) / (fa - fb))
}

/// The name of a gauge at `x` (m) in `gauges.csv`: `x=` and x to the mm, e.g. `x=2.500`.
pub fn gauge_name(x: Real) -> String {
    format!("x={x:.3}")
}

/// The gauges of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Gauges {
    /// Positions x (m), in the order of the columns.
    pub x: Vec<Real>,
    /// Column names ([`gauge_name`]).
    pub names: Vec<String>,
    /// Still-water level y (m).
    pub still_level: Real,
    /// Sampling interval (s), if given in the case.
    pub interval: Option<Real>,
    /// Vertical sampling step (m).
    pub dy: Real,
}

impl Gauges {
    /// η (m) at every gauge for the particles `p`; NaN where the line is dry.
    pub fn elevations<K: Kernel>(&self, kernel: &K, p: &Particles) -> Vec<Real> {
        self.x
            .par_iter()
            .map(|&x| {
                surface_height(kernel, p, x, self.dy)
                    .map(|y| y - self.still_level)
                    .unwrap_or(Real::NAN)
            })
            .collect()
    }
}

/// A recorded gauge table: η(t) at every gauge, as in `gauges.csv`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GaugeTable {
    /// Sample times (s).
    pub t: Vec<Real>,
    /// Gauge positions x (m).
    pub x: Vec<Real>,
    /// η (m): `eta[k][i]` at gauge k and time `t[i]`; NaN where dry.
    pub eta: Vec<Vec<Real>>,
}

impl GaugeTable {
    /// The index of the gauge nearest to `x` (m).
    pub fn nearest(&self, x: Real) -> Option<usize> {
        (0..self.x.len()).min_by(|&a, &b| (self.x[a] - x).abs().total_cmp(&(self.x[b] - x).abs()))
    }

    /// The index of a gauge within `tol` (m) of `x`.
    pub fn find(&self, x: Real, tol: Real) -> Option<usize> {
        self.nearest(x).filter(|&k| (self.x[k] - x).abs() <= tol)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{CubicSpline, WendlandC2};
    use crate::math::Vector;
    use crate::particles::NewParticle;

    /// A block of fluid on the lattice ((i + ½) dx, (j + ½) dx), 0 ≤ x < 1, 0 ≤ y < top,
    /// over a row of wall particles.
    fn column(dx: Real, top: Real) -> Particles {
        let mut p = Particles::default();
        let nx = (1.0 / dx).round() as i64;
        let ny = (top / dx).round() as i64;
        for j in 0..ny {
            for i in 0..nx {
                p.push(NewParticle {
                    pos: Vector::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx),
                    vel: Vector::ZERO,
                    rho: 1000.0,
                    mass: 1000.0 * dx * dx,
                    phase: 0,
                    kind: Kind::Fluid,
                    body: 0,
                });
            }
        }
        for i in 0..nx {
            p.push(NewParticle {
                pos: Vector::new((i as Real + 0.5) * dx, -0.5 * dx),
                vel: Vector::ZERO,
                rho: 1000.0,
                mass: 1000.0 * dx * dx,
                phase: 0,
                kind: Kind::Boundary,
                body: 0,
            });
        }
        p
    }

    #[test]
    fn flat_column_gives_its_top_within_a_quarter_dx() {
        for dx in [0.01, 0.02] {
            let top = 0.4;
            let p = column(dx, top);
            for h_factor in [1.3011, 1.5, 2.0] {
                let w = WendlandC2::new(h_factor * dx);
                let c = CubicSpline::new(h_factor * dx);
                for x in [0.5, 0.5 + 0.3 * dx, 0.25] {
                    let y = surface_height(&w, &p, x, 0.25 * dx).unwrap();
                    assert!(
                        (y - top).abs() < 0.25 * dx,
                        "wendland {dx} {h_factor} {x}: {y}"
                    );
                    let y = surface_height(&c, &p, x, 0.25 * dx).unwrap();
                    assert!(
                        (y - top).abs() < 0.25 * dx,
                        "cubic {dx} {h_factor} {x}: {y}"
                    );
                }
            }
        }
    }

    #[test]
    fn surface_follows_a_raised_column_and_ignores_spray() {
        let dx = 0.02;
        let mut p = column(dx, 0.3);
        // A single spray particle well above the surface at x = 0.5.
        p.push(NewParticle {
            pos: Vector::new(0.51, 0.6),
            vel: Vector::ZERO,
            rho: 1000.0,
            mass: 1000.0 * dx * dx,
            phase: 0,
            kind: Kind::Fluid,
            body: 0,
        });
        let k = WendlandC2::new(1.3011 * dx);
        let y = surface_height(&k, &p, 0.5, 0.25 * dx).unwrap();
        assert!((y - 0.3).abs() < 0.25 * dx, "{y}");
        // No fluid: no surface.
        assert_eq!(surface_height(&k, &p, 3.0, 0.25 * dx), None);
        let g = Gauges {
            x: vec![0.5, 3.0],
            names: vec![gauge_name(0.5), gauge_name(3.0)],
            still_level: 0.25,
            interval: None,
            dy: 0.25 * dx,
        };
        let eta = g.elevations(&k, &p);
        assert!((eta[0] - 0.05).abs() < 0.25 * dx, "{eta:?}");
        assert!(eta[1].is_nan());
    }

    #[test]
    fn names_and_lookup() {
        assert_eq!(gauge_name(2.5), "x=2.500");
        assert_eq!(gauge_name(-1.265), "x=-1.265");
        let t = GaugeTable {
            t: vec![0.0],
            x: vec![1.0, 2.0, 3.0],
            eta: vec![vec![0.0]; 3],
        };
        assert_eq!(t.nearest(2.2), Some(1));
        assert_eq!(t.find(2.2, 0.1), None);
        assert_eq!(t.find(2.95, 0.1), Some(2));
    }
}
