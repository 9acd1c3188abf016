//! Density diffusion added to the continuity equation.
//!
//! δ-SPH (Molteni & Colagrossi 2009):
//!   D_i = δ h c0 Σ_j ψ_ij · ∇_i W_ij V_j,  ψ_ij = 2 (ρ_j − ρ_i) (r_j − r_i)/(r_ij² + η²)
//!
//! Fourtakas et al. (2019) remove the hydrostatic part, which the plain term would diffuse
//! and so drive a spurious flow near walls: ρ_j − ρ_i → (ρ_j − ρ_i) − ρ^H_ji with, linearised,
//!   ρ^H_ji = ρ0 g · (r_j − r_i) / c0².
//!
//! δ dimensionless (≈ 0.1), h smoothing length (m), c0 sound speed (m/s), V_j = m_j/ρ_j (m^D),
//! g gravity (m/s²). Applied only between fluid particles of the same phase (diffusing
//! density across an interface between phases of different ρ0 would be wrong).
//! Since (r_j − r_i) · ∇_i W_ij = −r² F, the pair term is −2 δ h c0 Δρ r² F/(r² + η²) V_j.
//!
//! Antuono et al. (2010) instead subtract the renormalised density gradients from ψ_ij:
//!   ψ_ij = 2 (ρ_j − ρ_i) (r_j − r_i)/(r_ij² + η²) − (⟨∇ρ⟩_i + ⟨∇ρ⟩_j),
//!   ⟨∇ρ⟩_i = L_i Σ_j (ρ_j − ρ_i) ∇_i W_ij V_j,  L_i = [Σ_j ∇_i W_ij ⊗ (r_j − r_i) V_j]⁻¹
//! (the renormalisation of Randles & Libersky 1996, over fluid neighbours of the same
//! phase). For any linear density field the two parts cancel pair by pair, also where the
//! kernel is cut by the free surface, so neither the hydrostatic gradient nor the dynamic
//! pressure of a wave near the surface is diffused; only the curvature of ρ is (the term
//! is a consistent O(h²) Laplacian). ⟨∇ρ⟩ comes from a pass before the rate stage
//! ([`renormalised_gradients`]). ∇_i W_ij = (r_i − r_j) F with F = W'(r)/r (1/m^(D+2)).
//!
//! Antuono, Colagrossi, Marrone & Molteni (2010), Free-surface flows solved by means of
//! SPH schemes with numerical diffusive terms, Comput. Phys. Commun. 181, 532–549.

use crate::kernel::Kernel;
use crate::math::{Real, Tensor, Vector};
use crate::neighbours::CellGrid;
use crate::particles::{Kind, Particles};
use rayon::prelude::*;

/// Hydrostatic density difference ρ^H_ji = ρ0 g · (r_j − r_i)/c0² (kg/m³), from r_ij = r_i − r_j.
#[inline(always)]
pub fn hydrostatic_difference(rho0: Real, gravity: Vector, r_ij: Vector, c0: Real) -> Real {
    -rho0 * gravity.dot(r_ij) / (c0 * c0)
}

/// Pair contribution to dρ_i/dt (kg/m³/s) for a density difference Δρ = ρ_j − ρ_i (corrected).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair(delta_h_c0: Real, drho_ji: Real, r2: Real, f: Real, eta2: Real, vol_j: Real) -> Real {
    // r²/(r² + η²) first: it needs only r², so its division runs beside the kernel's
    // square root instead of after the kernel (docs/performance.md).
    let q = r2 / (r2 + eta2);
    -2.0 * delta_h_c0 * drho_ji * q * f * vol_j
}

/// Antuono's correction of the pair term, −δ h c0 (⟨∇ρ⟩_i + ⟨∇ρ⟩_j)·∇_i W_ij V_j
/// (kg/m³/s), with r_ij = r_i − r_j, so ∇_i W_ij = r_ij F.
#[inline(always)]
pub fn antuono_pair(
    delta_h_c0: Real,
    grad_i: Vector,
    grad_j: Vector,
    r_ij: Vector,
    f: Real,
    vol_j: Real,
) -> Real {
    -delta_h_c0 * (grad_i + grad_j).dot(r_ij) * f * vol_j
}

/// The smallest |det L_i⁻¹| for which the renormalisation is used; below it (a particle
/// with a handful of neighbours, a splash) the plain kernel gradient is kept. In the bulk
/// det L⁻¹ ≈ 1, at a flat free surface about 0.5.
pub const MIN_RENORMALISATION_DET: Real = 0.05;

/// ⟨∇ρ⟩ from the sums Σ (ρ_j − ρ_i) ∇W V_j (`raw`, kg/m⁴) and Σ ∇W ⊗ (r_j − r_i) V_j
/// (`m`, dimensionless, the identity for a full kernel).
#[inline]
pub fn renormalised(m: Tensor, raw: Vector) -> Vector {
    if m.determinant().abs() > MIN_RENORMALISATION_DET {
        m.inverse() * raw
    } else {
        raw
    }
}

/// Fills `out` with ⟨∇ρ⟩_i (kg/m⁴) of every fluid particle, over its fluid neighbours of
/// the same phase; zero for boundary particles. Each pair is visited once
/// ([`CellGrid::pairs_once`]): with ∇W = r_ij F, the pair adds ∇W ⊗ r_ji to both
/// particles' `m` and ∇W (ρ_j − ρ_i) to both raw sums, each times the other's volume. The
/// order of every sum does not depend on the number of threads.
pub fn renormalised_gradients<K: Kernel>(
    kernel: &K,
    grid: &CellGrid,
    p: &Particles,
    out: &mut Vec<Vector>,
) {
    let n = p.len();
    let supp2 = kernel.support() * kernel.support();
    let mut sums = vec![(Tensor::ZERO, Vector::ZERO); n];
    grid.pairs_once(
        &mut sums,
        || (),
        |_, _| (),
        |base, own, sums| {
            for i in own {
                if p.kind[i] != Kind::Fluid {
                    continue;
                }
                let (rho_i, phase_i) = (p.rho[i], p.phase[i]);
                let vol_i = p.mass[i] / rho_i;
                let (mut m, mut raw) = (Tensor::ZERO, Vector::ZERO);
                for nr in grid.forward_ranges(i) {
                    let ri = p.pos[i] + nr.offset;
                    for j in nr.range.start.max(i + 1)..nr.range.end {
                        if p.kind[j] != Kind::Fluid || p.phase[j] != phase_i {
                            continue;
                        }
                        let dr = ri - p.pos[j];
                        let r2 = dr.length_squared();
                        if r2 >= supp2 {
                            continue;
                        }
                        let vol_j = p.mass[j] / p.rho[j];
                        let grad_w = dr * kernel.f(r2.sqrt());
                        // Column-major: ∇W ⊗ (r_j − r_i), so (t · a) = ∇W ((r_j − r_i)·a); the
                        // same for j, whose ∇W and r_i − r_j both change sign.
                        let t = Tensor::from_cols(grad_w * (-dr.x), grad_w * (-dr.y));
                        let g = grad_w * (p.rho[j] - rho_i);
                        m += t * vol_j;
                        raw += g * vol_j;
                        let s = &mut sums[j - base];
                        s.0 += t * vol_i;
                        s.1 += g * vol_i;
                    }
                }
                let s = &mut sums[i - base];
                s.0 += m;
                s.1 += raw;
            }
        },
    );
    out.clear();
    out.par_extend(
        sums.par_iter()
            .zip(p.kind.par_iter())
            .with_min_len(1024)
            .map(|(&(m, raw), &kind)| {
                if kind == Kind::Fluid {
                    renormalised(m, raw)
                } else {
                    Vector::ZERO
                }
            }),
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::WendlandC2;
    use crate::particles::{NewParticle, ParticleScratch};

    /// A lattice of water filling y < `top` with the density field `rho(r)`.
    fn lattice(dx: Real, top: Real, rho: impl Fn(Vector) -> Real) -> Particles {
        let mut p = Particles::default();
        let n = (top / dx).round() as usize;
        for i in 0..40 {
            for j in 0..n {
                let pos = Vector::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
                p.push(NewParticle {
                    pos,
                    vel: Vector::ZERO,
                    rho: rho(pos),
                    mass: 1000.0 * dx * dx,
                    phase: 0,
                    kind: Kind::Fluid,
                    body: 0,
                });
            }
        }
        p
    }

    fn sorted(p: &mut Particles, kernel: &WendlandC2, size: Real) -> CellGrid {
        let mut grid = CellGrid::new(Vector::splat(-0.1), Vector::splat(size), kernel.support());
        let perm = grid.sort(&p.pos).to_vec();
        p.reorder(&perm, &mut ParticleScratch::default());
        grid
    }

    /// The diffusion of particle i with and without Antuono's correction.
    fn diffusion(
        kernel: &WendlandC2,
        grid: &CellGrid,
        p: &Particles,
        g: &[Vector],
        i: usize,
    ) -> (Real, Real) {
        let (dhc, eta2) = (0.1 * kernel.h() * 20.0, 0.01 * kernel.h() * kernel.h());
        let (mut plain, mut corrected) = (0.0, 0.0);
        for nr in grid.neighbour_ranges(i) {
            for j in nr.range {
                let dr = p.pos[i] + nr.offset - p.pos[j];
                let r2 = dr.length_squared();
                if j == i || r2 >= kernel.support().powi(2) {
                    continue;
                }
                let f = kernel.f(r2.sqrt());
                let vol = p.mass[j] / p.rho[j];
                let d = pair(dhc, p.rho[j] - p.rho[i], r2, f, eta2, vol);
                plain += d;
                corrected += d + antuono_pair(dhc, g[i], g[j], dr, f, vol);
            }
        }
        (plain, corrected)
    }

    /// One pair worked by hand: δ h c0 = 0.1 × 0.02 × 30 = 0.06 m²/s, ρ_j − ρ_i = 2 kg/m³,
    /// r² = 4e-4 m², η² = 4e-6 m², F = −3e5 1/m⁴, V_j = 4e-4 m²:
    /// −2 × 0.06 × 2 × (4e-4/4.04e-4) × (−3e5) × 4e-4 = 28.5149 kg/m³/s, and
    /// ρ^H_ji = 1000 × (0, −9.81) · (0, −0.02)/30² = 0.218 kg/m³ for r_ij = (0, 0.02) m.
    #[test]
    fn a_pair_is_the_formula_worked_by_hand() {
        let d = pair(0.06, 2.0, 4e-4, -3e5, 4e-6, 4e-4);
        let expected = -2.0 * 0.06 * 2.0 * (4e-4 / 4.04e-4) * -3e5 * 4e-4;
        assert!(
            (d - expected).abs() < 1e-12 * expected.abs(),
            "{d} vs {expected}"
        );
        assert!((d - 28.5149).abs() < 1e-4, "{d}");
        let g = Vector::new(0.0, -9.81);
        let rho_h = hydrostatic_difference(1000.0, g, Vector::new(0.0, 0.02), 30.0);
        assert!((rho_h - 0.218).abs() < 1e-12, "{rho_h}");
    }

    /// A hydrostatic-like linear density field: the renormalised gradient is exact at
    /// every particle, the free surface included, and Antuono's diffusion of it is zero
    /// where the plain term is not (at the surface). Without the renormalisation, or with
    /// the correction's sign reversed, the surface particles diffuse.
    #[test]
    fn antuono_term_leaves_a_linear_density_alone_up_to_the_free_surface() {
        let dx = 0.01;
        let kernel = WendlandC2::new(2.0 * dx);
        let grad = Vector::new(3.0, -40.0);
        let mut p = lattice(dx, 0.2, |r| 1000.0 + grad.dot(r));
        let grid = sorted(&mut p, &kernel, 0.5);
        let mut g = Vec::new();
        renormalised_gradients(&kernel, &grid, &p, &mut g);
        let (mut worst_plain, mut worst) = (0.0_f64, 0.0_f64);
        for i in 0..p.len() {
            assert!(
                (g[i] - grad).length() < 1e-9 * grad.length(),
                "{} at {}",
                g[i],
                p.pos[i]
            );
            let (plain, corrected) = diffusion(&kernel, &grid, &p, &g, i);
            worst_plain = worst_plain.max(plain.abs());
            worst = worst.max(corrected.abs());
        }
        // η² = 0.01 h² keeps the cancellation from being exact (η²/r² is 4 % for the nearest
        // neighbours at r = dx = h/2): measured 1.8 % of the plain term's size.
        assert!(
            worst_plain > 10.0,
            "the plain term does diffuse at the surface: {worst_plain}"
        );
        assert!(worst < 0.03 * worst_plain, "{worst} against {worst_plain}");
    }

    /// In the bulk the plain term is δ h c0 ∇²ρ (Brookshaw's Laplacian), which diffuses a
    /// smooth quadratic field ρ = ρ0 + a y² at 2 a δ h c0; Antuono's term removes that
    /// (it is O(h²) smaller for smooth fields) but still damps noise at the particle scale:
    /// on a checkerboard of ±ε it gives the plain term's rate, of the opposite sign to ε.
    #[test]
    fn antuono_term_spares_smooth_fields_and_damps_particle_noise() {
        let dx = 0.01;
        let kernel = WendlandC2::new(2.0 * dx);
        let a = 500.0;
        let centre = |r: Vector| (r.y - 0.2).abs() < 0.1 && (r.x - 0.2).abs() < 0.1;
        let mut p = lattice(dx, 0.4, |r| 1000.0 + a * (r.y - 0.2).powi(2));
        let grid = sorted(&mut p, &kernel, 0.6);
        let mut g = Vec::new();
        renormalised_gradients(&kernel, &grid, &p, &mut g);
        let plain_rate = 2.0 * a * 0.1 * kernel.h() * 20.0; // 40 kg/m³/s
        let mut checked = 0;
        for i in (0..p.len()).filter(|&i| centre(p.pos[i])) {
            let exact = Vector::new(0.0, 2.0 * a * (p.pos[i].y - 0.2));
            // V_j = m/ρ_j varies with ρ, so the lattice is not exactly symmetric: 2e-4.
            assert!(
                (g[i] - exact).length() < 1e-3 * (exact.length() + a * dx),
                "{} vs {exact}",
                g[i]
            );
            let (plain, corrected) = diffusion(&kernel, &grid, &p, &g, i);
            assert!((plain - plain_rate).abs() < 0.1 * plain_rate, "{plain}");
            assert!(corrected.abs() < 0.1 * plain_rate, "{corrected}");
            checked += 1;
        }
        assert!(checked > 100);

        let eps = 0.5;
        let sign = |r: Vector| {
            let k = (r.x / dx).floor() as i64 + (r.y / dx).floor() as i64;
            if k % 2 == 0 {
                1.0
            } else {
                -1.0
            }
        };
        let mut p = lattice(dx, 0.4, |r| 1000.0 + eps * sign(r));
        let grid = sorted(&mut p, &kernel, 0.6);
        renormalised_gradients(&kernel, &grid, &p, &mut g);
        for i in (0..p.len()).filter(|&i| centre(p.pos[i])) {
            let (plain, corrected) = diffusion(&kernel, &grid, &p, &g, i);
            let s = sign(p.pos[i]);
            assert!(
                plain * s < 0.0 && corrected * s < 0.0,
                "{plain} {corrected}"
            );
            assert!(
                (corrected - plain).abs() < 0.5 * plain.abs(),
                "{plain} {corrected}"
            );
        }
    }
}
