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
