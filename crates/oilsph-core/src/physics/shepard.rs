//! Shepard density filter, applied to each phase separately (the paper; SPHysics2D applies
//! it every 30 steps):
//!
//! ρ_i ← Σ_{j ∈ phase(i)} m_j W_ij / Σ_{j ∈ phase(i)} (m_j/ρ_j) W_ij
//!
//! sums over fluid particles of the same phase as i, i itself included. It leaves a uniform
//! field unchanged and never mixes the densities of two phases.
//!
//! Under gravity the plain filter is not neutral for still water: where the kernel is cut
//! (at the free surface, next to walls, at an interface) it averages over neighbours on
//! one side only, and so raises the density of the top row and lowers that of the bottom
//! row by a fraction of the hydrostatic difference over h. Applied every 30 steps this
//! flattens the hydrostatic profile: still water 0.5 m deep lost 24% of its pressure
//! gradient in 100 s (the top row carrying 2–3 times its load) and recovers it without the
//! filter. The hydrostatic form (the default, `physics.shepard_hydrostatic`) filters the
//! non-hydrostatic part of the density instead, as Fourtakas et al. (2019) do for density
//! diffusion:
//!
//! ρ_i ← Σ_j (m_j/ρ_j) (ρ_j − ρ^H_ji) W_ij / Σ_j (m_j/ρ_j) W_ij,  ρ^H_ji = ρ0 g·(r_j − r_i)/c0²
//!
//! which leaves every hydrostatic field ρ = ρ_i + ρ^H_ji unchanged, wherever the kernel is
//! cut, and is the plain filter without gravity (ρ0, c0 of the phase; g in m/s²).

use crate::kernel::Kernel;
use crate::math::{Real, Vector};
use crate::neighbours::CellGrid;
use crate::particles::{Kind, Particles};
use crate::physics::density_diffusion::hydrostatic_difference;
use crate::physics::PhaseParams;
use rayon::prelude::*;

/// The hydrostatic correction of the filter: gravity and the phase table.
#[derive(Clone, Copy, Debug)]
pub struct Hydrostatic<'a> {
    /// Gravity g (m/s²).
    pub gravity: Vector,
    /// The phases (ρ0 and c0 of each).
    pub phases: &'a [PhaseParams],
}

/// Computes the filtered density of every fluid particle into `out` (boundary particles keep
/// theirs): the plain filter with `hydrostatic = None`, else the hydrostatic form. Particles
/// must be sorted by `grid`.
pub fn filtered_density<K: Kernel>(
    kernel: &K,
    grid: &CellGrid,
    p: &Particles,
    hydrostatic: Option<Hydrostatic>,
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
        let hydro = hydrostatic.and_then(|hs| {
            let ph = hs.phases.get(phase as usize)?;
            (hs.gravity != Vector::ZERO).then_some((hs.gravity, ph.eos.rho0, ph.c0))
        });
        let mut num = 0.0;
        let mut den = 0.0;
        for nr in grid.neighbour_ranges(i) {
            let ri = ri + nr.offset;
            for j in nr.range {
                if p.kind[j] != Kind::Fluid || p.phase[j] != phase {
                    continue;
                }
                let r2 = ri.distance_squared(p.pos[j]);
                if r2 >= supp2 {
                    continue;
                }
                let w = kernel.w(r2.sqrt());
                let vol_w = p.mass[j] / p.rho[j] * w;
                num += match hydro {
                    None => p.mass[j] * w,
                    Some((g, rho0, c0)) => {
                        let rho_h = hydrostatic_difference(rho0, g, ri - p.pos[j], c0);
                        vol_w * (p.rho[j] - rho_h)
                    }
                };
                den += vol_w;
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
        filtered_density(&k, &grid, p, None, &mut out);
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

    /// Water 0.2 m deep (20 × 20 particles, free surface on top, nothing below) at the
    /// hydrostatic density of its row plus `spike` at (0.105, 0.105), filtered plainly or in
    /// the hydrostatic form.
    fn hydrostatic_column(hydrostatic: bool, spike: Real) -> (Particles, Vec<Real>) {
        let (rho0, c0, g) = (1000.0, 20.0, Vector::new(0.0, -9.81));
        let depth = 0.2;
        let rho_h = |y: Real| rho0 + rho0 * 9.81 * (depth - y) / (c0 * c0);
        let mut p = lattice(|_| rho0);
        for i in 0..p.len() {
            p.phase[i] = 0;
            p.rho[i] = rho_h(p.pos[i].y);
            if p.pos[i].distance(Vector::new(0.105, 0.105)) < 1e-6 {
                p.rho[i] += spike;
            }
        }
        let phases = [PhaseParams {
            name: "water".into(),
            eos: crate::eos::Tait::from_sound_speed(rho0, c0, 7.0),
            c0,
            mu: 0.0,
        }];
        let k = WendlandC2::new(0.013);
        let mut grid = CellGrid::new(Vector::splat(-0.05), Vector::splat(0.3), k.support());
        let perm = grid.sort(&p.pos).to_vec();
        p.reorder(&perm, &mut ParticleScratch::default());
        let hs = hydrostatic.then_some(Hydrostatic {
            gravity: g,
            phases: &phases,
        });
        let mut out = Vec::new();
        filtered_density(&k, &grid, &p, hs, &mut out);
        (p, out)
    }

    #[test]
    fn hydrostatic_form_leaves_still_water_alone_where_the_kernel_is_cut() {
        // The hydrostatic difference over one row is ρ0 g dx / c0² = 0.245 kg/m³.
        let (p, out) = hydrostatic_column(true, 0.0);
        for i in 0..p.len() {
            assert!(
                (out[i] - p.rho[i]).abs() < 1e-9,
                "at {}: {} vs {}",
                p.pos[i],
                out[i],
                p.rho[i]
            );
        }
    }

    #[test]
    fn plain_filter_flattens_the_hydrostatic_profile_at_its_ends() {
        // What the hydrostatic form exists for: the plain filter raises the top row (its
        // neighbours all lie below, denser) and lowers the bottom row.
        let (p, out) = hydrostatic_column(false, 0.0);
        let row = |y: Real| {
            let v: Vec<Real> = (0..p.len())
                .filter(|&i| (p.pos[i].y - y).abs() < 1e-6)
                .map(|i| out[i] - p.rho[i])
                .collect();
            v.iter().sum::<Real>() / v.len() as Real
        };
        let (top, bottom) = (row(0.195), row(0.005));
        assert!(top > 0.05 && bottom < -0.05, "top {top}, bottom {bottom}");
    }

    #[test]
    fn hydrostatic_form_still_smooths_a_spike() {
        let (p, out) = hydrostatic_column(true, 100.0);
        let centre = (0..p.len())
            .find(|&i| p.pos[i].distance(Vector::new(0.105, 0.105)) < 1e-6)
            .unwrap();
        let excess = out[centre] - (p.rho[centre] - 100.0);
        assert!(excess > 1.0 && excess < 50.0, "{excess}");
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
