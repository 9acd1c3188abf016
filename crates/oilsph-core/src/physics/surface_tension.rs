//! Surface tension between two phases, from a colour function.
//!
//! Colour normal (the paper's equations 9–12; Morris 2000), with c = 1 in the first phase of
//! the pair and 0 in the second:
//!
//!   n_i = Σ_j V_j (c_j − c_i) ∇_i W_ij,                V_j = m_j/ρ_j
//!   N_i = 1 if |n_i| > ε else 0,   n̂_i = n_i/|n_i| if |n_i| > ε else 0,   ε = 0.01/h
//!
//! The sums run over fluid particles of the two phases only: walls, free surfaces and other
//! phases contribute nothing (the difference c_j − c_i makes a missing neighbour harmless),
//! so a free surface gets no spurious normal. n points into the first phase (towards c = 1)
//! and |n| ≈ δ_s, the surface delta function (1/m).
//!
//! **Morris continuum surface force** (the paper's equations 13–18, as printed):
//!
//!   κ_i = Σ_j min(N_i, N_j) V_j (n̂_j − n̂_i) · ∇_i W_ij         (= ∇·n̂, 1/m)
//!   a_s,i = −(σ/ρ_i) κ_i n_i                                    (m/s²)
//!
//! For a disc of the second phase (an oil drop, c = 0, in water, c = 1) n̂ points outwards
//! and κ = +1/R; the force then points into the drop on both sides of the interface and
//! raises the pressure inside by the Laplace jump σ/R. The force is not antisymmetric pair by
//! pair, so momentum is conserved only as far as ∫ σ κ n dA vanishes.
//!
//! **Hu & Adams (2006) capillary stress**, which conserves momentum exactly:
//!
//!   Π_i = σ/|n_i| (|n_i|²/D · I − n_i ⊗ n_i)       (|n_i| > ε, else 0; Pa)
//!   a_s,i = Σ_j m_j (Π_i/ρ_i² + Π_j/ρ_j²) · ∇_i W_ij
//!
//! D the number of dimensions; the pair term is antisymmetric in i, j.
//!
//! σ surface tension coefficient (N/m), ρ density (kg/m³), m mass (kg), h smoothing length
//! (m), ∇_i W_ij = r_ij F(r_ij) kernel gradient (1/m^(D+1)).
//!
//! References: J. P. Morris (2000), Simulating surface tension with smoothed particle
//! hydrodynamics, Int. J. Numer. Meth. Fluids 33:333–353; X. Y. Hu & N. A. Adams (2006), A
//! multi-phase SPH method for macroscopic and mesoscopic flows, J. Comput. Phys.
//! 213:844–861; J. U. Brackbill, D. B. Kothe & C. Zemach (1992), A continuum method for
//! modeling surface tension, J. Comput. Phys. 100:335–354.

use super::SphParams;
use crate::kernel::Kernel;
use crate::math::{Real, Tensor, Vector, DIM};
use crate::neighbours::CellGrid;
use crate::particles::{Kind, Particles};
use rayon::prelude::*;

/// The threshold ε = 0.01/h (1/m) below which a colour normal counts as zero.
#[inline]
pub fn epsilon(h: Real) -> Real {
    0.01 / h
}

/// n̂ = n/|n| if |n| > ε, else zero.
#[inline(always)]
pub fn unit_normal(n: Vector, eps: Real) -> Vector {
    let len = n.length();
    if len > eps {
        n / len
    } else {
        Vector::ZERO
    }
}

/// Pair contribution V_j (c_j − c_i) ∇_i W_ij to n_i (1/m), with ∇_i W_ij = r_ij F.
#[inline(always)]
pub fn normal_pair(v_j: Real, c_i: Real, c_j: Real, dr: Vector, f: Real) -> Vector {
    dr * (v_j * (c_j - c_i) * f)
}

/// Pair contribution min(N_i, N_j) V_j (n̂_j − n̂_i)·∇_i W_ij to κ_i (1/m); N is 1 exactly
/// when n̂ is non-zero.
#[inline(always)]
pub fn curvature_pair(nhat_i: Vector, nhat_j: Vector, v_j: Real, dr: Vector, f: Real) -> Real {
    if nhat_i == Vector::ZERO || nhat_j == Vector::ZERO {
        return 0.0;
    }
    v_j * (nhat_j - nhat_i).dot(dr) * f
}

/// The Morris acceleration −(σ/ρ_i) κ_i n_i (m/s²).
#[inline(always)]
pub fn morris_acceleration(sigma: Real, inv_rho_i: Real, kappa: Real, n_i: Vector) -> Vector {
    n_i * (-sigma * inv_rho_i * kappa)
}

/// The Hu & Adams capillary stress Π = σ/|n| (|n|²/D I − n ⊗ n) (Pa), zero for |n| ≤ ε.
#[inline(always)]
pub fn capillary_stress(sigma: Real, n: Vector, eps: Real) -> Tensor {
    let len2 = n.length_squared();
    if len2 <= eps * eps {
        return Tensor::ZERO;
    }
    let len = len2.sqrt();
    let outer = Tensor::from_cols(n * n.x, n * n.y);
    (Tensor::IDENTITY * (len2 / DIM as Real) - outer) * (sigma / len)
}

/// Pair contribution m_j (Π_i/ρ_i² + Π_j/ρ_j²) · ∇_i W_ij (m/s²), given Π/ρ² of both.
#[inline(always)]
pub fn stress_pair(m_j: Real, s_i: Tensor, s_j: Tensor, dr: Vector, f: Real) -> Vector {
    (s_i + s_j) * (dr * (m_j * f))
}

/// Computes the colour normal n_i of every particle into `out` (zero for boundary
/// particles and phases without a colour). Particles must be sorted by `grid`. Each pair
/// is visited once ([`CellGrid::pairs_once`]): its term is the same for both particles but
/// for the other's volume (∇W and c_j − c_i both change sign), and the order of every sum
/// does not depend on the number of threads.
pub fn colour_normals<K: Kernel>(
    kernel: &K,
    params: &SphParams,
    grid: &CellGrid,
    p: &Particles,
    out: &mut Vec<Vector>,
) {
    out.clear();
    out.resize(p.len(), Vector::ZERO);
    let Some(st) = &params.surface_tension else {
        return;
    };
    let supp2 = kernel.support() * kernel.support();
    let colour = &st.colour;
    grid.pairs_once(
        out,
        || (),
        |_, _| (),
        |base, own, sums| {
            for i in own {
                if p.kind[i] != Kind::Fluid {
                    continue;
                }
                let Some(c_i) = colour[p.phase[i] as usize] else {
                    continue;
                };
                let vol_i = p.mass[i] / p.rho[i];
                let mut n = Vector::ZERO;
                for nr in grid.forward_ranges(i) {
                    let ri = p.pos[i] + nr.offset;
                    for j in nr.range.start.max(i + 1)..nr.range.end {
                        if p.kind[j] != Kind::Fluid {
                            continue;
                        }
                        let Some(c_j) = colour[p.phase[j] as usize] else {
                            continue;
                        };
                        if c_j == c_i {
                            continue;
                        }
                        let dr = ri - p.pos[j];
                        let r2 = dr.length_squared();
                        if r2 >= supp2 {
                            continue;
                        }
                        let f = kernel.f(r2.sqrt());
                        n += normal_pair(p.mass[j] / p.rho[j], c_i, c_j, dr, f);
                        sums[j - base] += normal_pair(vol_i, c_i, c_j, dr, f);
                    }
                }
                sums[i - base] += n;
            }
        },
    );
}

/// The unit normals n̂_i of `n` (zero where |n_i| ≤ ε) into `out`, once per evaluation so
/// that the pair loop does not normalise n_j for every neighbour.
pub fn unit_normals(n: &[Vector], eps: Real, out: &mut Vec<Vector>) {
    out.clear();
    out.par_extend(
        n.par_iter()
            .with_min_len(1024)
            .map(|&v| unit_normal(v, eps)),
    );
}

/// Computes the Morris curvature κ_i of every particle into `out` from the normals `n`
/// (the same sum the rate stage evaluates, for diagnostics and tests).
pub fn curvature<K: Kernel>(
    kernel: &K,
    params: &SphParams,
    grid: &CellGrid,
    p: &Particles,
    n: &[Vector],
    out: &mut Vec<Real>,
) {
    let supp2 = kernel.support() * kernel.support();
    let eps = epsilon(params.h);
    out.clear();
    out.par_extend((0..p.len()).into_par_iter().with_min_len(256).map(|i| {
        let nhat_i = unit_normal(n[i], eps);
        if nhat_i == Vector::ZERO {
            return 0.0;
        }
        let ri = p.pos[i];
        let mut kappa = 0.0;
        for nr in grid.neighbour_ranges(i) {
            let ri = ri + nr.offset;
            for j in nr.range {
                let dr = ri - p.pos[j];
                let r2 = dr.length_squared();
                if r2 >= supp2 || j == i {
                    continue;
                }
                let nhat_j = unit_normal(n[j], eps);
                kappa += curvature_pair(
                    nhat_i,
                    nhat_j,
                    p.mass[j] / p.rho[j],
                    dr,
                    kernel.f(r2.sqrt()),
                );
            }
        }
        kappa
    }));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::Tait;
    use crate::kernel::WendlandC2;
    use crate::particles::{NewParticle, ParticleScratch};
    use crate::physics::{PhaseParams, SurfaceTensionModel};

    /// Water (phase 0) on a square lattice with an oil disc (phase 1) of radius `r` at the
    /// centre; returns the sorted particles, params, kernel and grid.
    fn disc(r: Real, dx: Real, h_factor: Real) -> (Particles, SphParams, WendlandC2, CellGrid) {
        let n = (4.0 * r / dx).round() as i64;
        let c = Vector::splat(2.0 * r);
        let mut p = Particles::default();
        for i in 0..n {
            for j in 0..n {
                let pos = Vector::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
                let phase = if (pos - c).length() < r { 1 } else { 0 };
                let rho = if phase == 1 { 800.0 } else { 1000.0 };
                p.push(NewParticle {
                    pos,
                    vel: Vector::ZERO,
                    rho,
                    mass: rho * dx * dx,
                    phase,
                    kind: Kind::Fluid,
                    body: 0,
                });
            }
        }
        let phase = |rho0: Real| PhaseParams {
            name: "p".into(),
            eos: Tait::from_sound_speed(rho0, 10.0, 7.0),
            c0: 10.0,
            mu: 0.0,
        };
        let params = SphParams {
            h: h_factor * dx,
            dx,
            phases: vec![phase(1000.0), phase(800.0)],
            surface_tension: Some(SurfaceTension {
                model: SurfaceTensionModel::Morris,
                sigma: 1.0,
                colour: vec![Some(1.0), Some(0.0)],
            }),
            ..Default::default()
        };
        let kernel = WendlandC2::new(params.h);
        let mut grid = CellGrid::new(
            Vector::splat(-0.1 * r),
            Vector::splat(4.1 * r),
            kernel.support(),
        );
        let perm = grid.sort(&p.pos).to_vec();
        p.reorder(&perm, &mut ParticleScratch::default());
        (p, params, kernel, grid)
    }

    use crate::physics::SurfaceTension;

    #[test]
    fn normals_point_into_the_water_and_vanish_away_from_the_interface() {
        let (p, params, kernel, grid) = disc(0.25, 0.01, 1.3);
        let mut n = Vec::new();
        colour_normals(&kernel, &params, &grid, &p, &mut n);
        let c = Vector::splat(0.5);
        let eps = epsilon(params.h);
        for i in 0..p.len() {
            let d = (p.pos[i] - c).length();
            if (d - 0.25).abs() > 2.0 * params.h + 1e-9 {
                assert!(n[i].length() <= eps, "normal {} at distance {d}", n[i]);
            } else if (d - 0.25).abs() < 0.5 * params.h {
                let radial = (p.pos[i] - c) / d;
                assert!(
                    n[i].normalize().dot(radial) > 0.9,
                    "n {} at {}",
                    n[i],
                    p.pos[i]
                );
            }
        }
    }

    #[test]
    fn curvature_of_a_disc_is_one_over_r() {
        for (r, dx) in [(0.25, 0.01), (0.1, 0.005)] {
            let (p, params, kernel, grid) = disc(r, dx, 1.3);
            let mut n = Vec::new();
            colour_normals(&kernel, &params, &grid, &p, &mut n);
            let mut kappa = Vec::new();
            curvature(&kernel, &params, &grid, &p, &n, &mut kappa);
            // Average over the particles right at the interface, weighted by |n| (the
            // weight the force carries).
            let c = Vector::splat(2.0 * r);
            let (mut sum, mut w) = (0.0, 0.0);
            for i in 0..p.len() {
                let d = (p.pos[i] - c).length();
                if (d - r).abs() < dx {
                    sum += kappa[i] * n[i].length();
                    w += n[i].length();
                }
            }
            let k = sum / w;
            assert!(
                (k * r - 1.0).abs() < 0.1,
                "κ = {k} at the interface, 1/R = {}",
                1.0 / r
            );
        }
    }

    /// A flat interface has zero curvature everywhere, the edges of the normal band included:
    /// there the min(N_i, N_j) factor leaves out the neighbours without a normal.
    #[test]
    fn flat_interface_has_no_curvature() {
        let (mut p, params, _, _) = disc(0.25, 0.01, 1.3);
        for i in 0..p.len() {
            p.phase[i] = if p.pos[i].y > 0.5 { 1 } else { 0 };
        }
        let kernel = WendlandC2::new(params.h);
        let mut grid = CellGrid::new(Vector::splat(-0.1), Vector::splat(1.1), kernel.support());
        let perm = grid.sort(&p.pos).to_vec();
        p.reorder(&perm, &mut ParticleScratch::default());
        let mut n = Vec::new();
        colour_normals(&kernel, &params, &grid, &p, &mut n);
        let mut kappa = Vec::new();
        curvature(&kernel, &params, &grid, &p, &n, &mut kappa);
        let mut band = 0;
        for i in 0..p.len() {
            let x = p.pos[i].x;
            if x < 3.0 * params.h || x > 1.0 - 3.0 * params.h {
                continue; // the edges of the block
            }
            if n[i].length() > epsilon(params.h) {
                band += 1;
            }
            assert!(kappa[i].abs() < 1e-6, "κ = {} at {}", kappa[i], p.pos[i]);
        }
        assert!(band > 100, "no interface band found");
    }

    #[test]
    fn stress_is_traceless_and_tangential() {
        let n = Vector::new(3.0, 4.0);
        let s = capillary_stress(2.0, n, 0.1);
        assert!((s.x_axis.x + s.y_axis.y).abs() < 1e-12);
        // Along the normal the stress is −σ|n|/2, along the tangent +σ|n|/2 (in 2D).
        let nh = n.normalize();
        let t = Vector::new(-nh.y, nh.x);
        assert!(((s * nh).dot(nh) + 2.0 * 5.0 / 2.0).abs() < 1e-12);
        assert!(((s * t).dot(t) - 2.0 * 5.0 / 2.0).abs() < 1e-12);
        assert_eq!(
            capillary_stress(2.0, Vector::new(0.01, 0.0), 0.1),
            Tensor::ZERO
        );
    }
}
