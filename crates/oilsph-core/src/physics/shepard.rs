//! Shepard density filter, applied to each phase separately (the paper; SPHysics2D applies
//! it every 30 steps):
//!
//! ρ_i ← Σ_{j ∈ phase(i)} m_j W_ij / Σ_{j ∈ phase(i)} (m_j/ρ_j) W_ij
//!
//! sums over fluid particles of the same phase as i, i itself included. It leaves a uniform
//! field unchanged and never mixes the densities of two phases.

use crate::kernel::Kernel;
use crate::math::Real;
use crate::neighbours::CellGrid;
use crate::particles::{Kind, Particles};
use rayon::prelude::*;

/// Computes the filtered density of every fluid particle into `out` (boundary particles keep
/// theirs). Particles must be sorted by `grid`.
pub fn filtered_density<K: Kernel>(
    kernel: &K,
    grid: &CellGrid,
    p: &Particles,
    out: &mut Vec<Real>,
) {
    let supp2 = kernel.support() * kernel.support();
    out.clear();
    out.par_extend((0..p.len()).into_par_iter().with_min_len(256).map(|i| {
        if p.kind[i] != Kind::Fluid {
            return p.rho[i];
        }
        let phase = p.phase[i];
        let ri = p.pos[i];
        let mut num = 0.0;
        let mut den = 0.0;
        for range in grid.neighbour_ranges(i) {
            for j in range {
                if p.kind[j] != Kind::Fluid || p.phase[j] != phase {
                    continue;
                }
                let r2 = ri.distance_squared(p.pos[j]);
                if r2 >= supp2 {
                    continue;
                }
                let w = kernel.w(r2.sqrt());
                num += p.mass[j] * w;
                den += p.mass[j] / p.rho[j] * w;
            }
        }
        if den > 0.0 {
            num / den
        } else {
            p.rho[i]
        }
    }));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::WendlandC2;
    use crate::math::Vector;
    use crate::particles::{NewParticle, ParticleScratch};

    fn lattice(rho: impl Fn(u8) -> Real) -> Particles {
        let dx = 0.01;
        let mut p = Particles::default();
        for i in 0..20 {
            for j in 0..20 {
                let phase = u8::from(i >= 10);
                p.push(NewParticle {
                    pos: Vector::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx),
                    vel: Vector::ZERO,
                    rho: rho(phase),
                    mass: rho(phase) * dx * dx,
                    phase,
                    kind: Kind::Fluid,
                    body: 0,
                });
            }
        }
        p
    }

    fn filter(p: &mut Particles) -> Vec<Real> {
        let k = WendlandC2::new(0.013);
        let mut grid = CellGrid::new(Vector::splat(-0.05), Vector::splat(0.3), k.support());
        let perm = grid.sort(&p.pos).to_vec();
        p.reorder(&perm, &mut ParticleScratch::default());
        let mut out = Vec::new();
        filtered_density(&k, &grid, p, &mut out);
        out
    }

    #[test]
    fn uniform_field_is_unchanged_and_phases_do_not_mix() {
        // Water at 1000 and oil at 800 side by side: each keeps its own density exactly,
        // even next to the interface (a mixing filter would give ≈ 900 there).
        let mut p = lattice(|ph| if ph == 0 { 1000.0 } else { 800.0 });
        let out = filter(&mut p);
        for i in 0..p.len() {
            let want = if p.phase[i] == 0 { 1000.0 } else { 800.0 };
            assert!((out[i] - want).abs() < 1e-9, "{} vs {want}", out[i]);
        }
    }

    #[test]
    fn filter_smooths_a_spike() {
        let mut p = lattice(|_| 1000.0);
        let centre = 10 * 20 + 10;
        p.rho[centre] = 1100.0;
        let id = p.id[centre];
        let out = filter(&mut p);
        let k = p.id.iter().position(|&x| x == id).unwrap();
        assert!(out[k] < 1050.0 && out[k] > 1000.0, "{}", out[k]);
    }
}
