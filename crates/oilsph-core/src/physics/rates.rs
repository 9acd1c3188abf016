//! The fused rate stage: one read-only, parallel pass over all particles that evaluates
//! every pair term of the continuity and momentum equations at once:
//!
//! dρ_i/dt = Σ_j m_j v_ij · ∇_i W_ij  [+ density diffusion]                      (continuity)
//! dv_i/dt = −Σ_j m_j [(P_i + P_j)/(ρ_i ρ_j) + Π_ij + R_ij] ∇_i W_ij [+ laminar] + a_s + g
//!                                                                                  (momentum)
//!
//! with the continuity equation in the mass or the volume form ([`continuity`]), the
//! interface pressure term R_ij between phases ([`interface_pressure`]) and the surface
//! tension a_s ([`surface_tension`]), whose colour normals come from a pass before this one.
//! Walls marked free-slip are left out of the viscous terms. Fluid pairs hidden from each
//! other by a thin plate of a body are skipped, and the fluid sees a thin plate's particle
//! with the pressure of its own side (Adami walls; see [`crate::bodies`]).
//!
//! Boundary particles evolve their density by the continuity equation over their fluid
//! neighbours (dynamic boundaries) and, when loads are asked for, gather the acceleration
//! that the same pair terms give them, which [`crate::bodies::Bodies::gather_loads`] sums
//! into each body's force and moment.
//!
//! Each particle i gathers over its own neighbours and writes only its own outputs, so the
//! result does not depend on the number of threads: sums run in the same (sorted) order
//! whatever thread owns i. The stage also returns the maxima the time-step conditions need.

use super::surface_tension::{self as st, capillary_stress};
use super::{
    artificial_viscosity, continuity, density_diffusion, interface_pressure, laminar_viscosity,
    pressure_gradient, BoundaryModel, ContinuityForm, DiffusionModel, LaminarModel, SphParams,
    SurfaceTensionModel,
};
use crate::bodies::ThinPlate;
use crate::kernel::Kernel;
use crate::math::{Real, Tensor, Vector};
use crate::neighbours::CellGrid;
use crate::particles::{Kind, Particles, NO_THIN};
use rayon::prelude::*;

/// Time derivatives of the evolved quantities.
#[derive(Clone, Debug, Default)]
pub struct Rates {
    /// dv/dt (m/s²), zero for boundary particles.
    pub acc: Vec<Vector>,
    /// dρ/dt (kg/m³/s).
    pub drho: Vec<Real>,
}

impl Rates {
    /// Resizes both arrays to `n` particles.
    pub fn resize(&mut self, n: usize) {
        self.acc.resize(n, Vector::ZERO);
        self.drho.resize(n, 0.0);
    }
}

/// Maxima over the particles, for the time-step conditions.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RateInfo {
    /// max |dv/dt| over fluid particles (m/s²).
    pub max_acc: Real,
    /// max over pairs of |h v_ij · r_ij/(r² + η²)| (m/s).
    pub max_visc: Real,
    /// max sound speed over fluid particles (m/s).
    pub max_sound: Real,
}

impl RateInfo {
    fn merge(a: Self, b: Self) -> Self {
        Self {
            max_acc: a.max_acc.max(b.max_acc),
            max_visc: a.max_visc.max(b.max_visc),
            max_sound: a.max_sound.max(b.max_sound),
        }
    }
}

/// Sets P = EOS(ρ) + P_b for every particle, each with the equation of state of its phase.
pub fn update_pressure(p: &mut Particles, params: &SphParams) {
    let phases = &params.phases;
    let p_b = params.background_pressure;
    p.press
        .par_iter_mut()
        .zip(p.rho.par_iter())
        .zip(p.phase.par_iter())
        .with_min_len(1024)
        .for_each(|((pr, &rho), &ph)| *pr = phases[ph as usize].eos.pressure(rho) + p_b);
}

/// What the passes before the rate stage computed, each in the particles' current order
/// and empty when not needed.
#[derive(Clone, Copy, Debug, Default)]
pub struct PrePass<'a> {
    /// Colour normals of the current state ([`st::colour_normals`]), with surface tension.
    pub normals: &'a [Vector],
    /// Their unit normals ([`st::unit_normals`]).
    pub unit: &'a [Vector],
    /// Renormalised density gradients ([`density_diffusion::renormalised_gradients`]), with
    /// [`DiffusionModel::Antuono`].
    pub grad_rho: &'a [Vector],
    /// For every particle, the thin plate within one support of it ([`NO_THIN`] for none,
    /// and for boundary particles); empty when no body has a thin plate.
    pub near_thin: &'a [u16],
    /// The thin plates of the bodies.
    pub thin: &'a [ThinPlate],
    /// Adami walls with thin plates: (P, ρ) of every particle from the side opposite its
    /// plate's normal; empty otherwise.
    pub back: &'a [(Real, Real)],
    /// With Adami no-slip walls and a laminar viscosity: the velocity the laminar viscosity
    /// sees of every particle ([`super::wall_extrapolation::apply`]); empty otherwise.
    pub wall_vel: &'a [Vector],
    /// By body index: whether that body's particles gather the fluid's force on them (into
    /// `Rates::acc`); none beyond its end.
    pub boundary_loads: &'a [bool],
}

/// True when the thin plate `a` or `b` (indices into `thin`, [`NO_THIN`] for none) hides
/// the points `ri` and `rj` from each other.
#[inline(always)]
fn hidden(thin: &[ThinPlate], a: u16, b: u16, ri: Vector, rj: Vector) -> bool {
    (a != NO_THIN && thin[a as usize].hides(ri, rj))
        || (b != NO_THIN && b != a && thin[b as usize].hides(ri, rj))
}

/// Evaluates all rates for particles sorted by `grid`. `p.press` must be current, and
/// `pre` must hold what the case's terms need ([`PrePass`]).
pub fn compute<K: Kernel>(
    kernel: &K,
    params: &SphParams,
    grid: &CellGrid,
    p: &Particles,
    pre: PrePass<'_>,
    out: &mut Rates,
) -> RateInfo {
    let n = p.len();
    out.resize(n);
    out.acc
        .par_iter_mut()
        .zip(out.drho.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .map(|(i, (acc, drho))| {
            let (a, d, info) = if p.kind[i] == Kind::Fluid {
                fluid_particle(kernel, params, grid, p, pre, i)
            } else {
                boundary_particle(kernel, params, grid, p, pre, i)
            };
            *acc = a;
            *drho = d;
            info
        })
        .reduce(RateInfo::default, RateInfo::merge)
}

#[inline(always)]
fn fluid_particle<K: Kernel>(
    kernel: &K,
    params: &SphParams,
    grid: &CellGrid,
    p: &Particles,
    pre: PrePass<'_>,
    i: usize,
) -> (Vector, Real, RateInfo) {
    let PrePass {
        normals,
        unit,
        grad_rho,
        near_thin,
        thin,
        ..
    } = pre;
    let h = params.h;
    let eta2 = params.eta2();
    let supp2 = kernel.support() * kernel.support();
    let ri = p.pos[i];
    let vi = p.vel[i];
    let rho_i = p.rho[i];
    let inv_rho_i = 1.0 / rho_i;
    let p_i = p.press[i];
    let phase_i = p.phase[i];
    let ph = &params.phases[phase_i as usize];
    let mu_i = ph.mu;
    let c_i = ph.c0;
    let alpha = params.alpha;
    let laminar = params.laminar;
    let diffusion = params.diffusion;
    let delta_h_c0 = params.delta * h * c_i;
    let rho0_i = ph.eos.rho0;
    let antuono = diffusion == DiffusionModel::Antuono && !grad_rho.is_empty();
    let grad_i = if antuono { grad_rho[i] } else { Vector::ZERO };
    let volume_form = params.continuity == ContinuityForm::Volume;
    let interfaces = !params.pairs.is_empty();
    let hide_i = if near_thin.is_empty() {
        NO_THIN
    } else {
        near_thin[i]
    };

    // Surface tension: this particle's normal, unit normal and Π_i/ρ_i².
    let eps = st::epsilon(h);
    let (sigma, model) = match &params.surface_tension {
        Some(s) if !normals.is_empty() => (s.sigma, Some(s.model)),
        _ => (0.0, None),
    };
    let n_i = if model.is_some() {
        normals[i]
    } else {
        Vector::ZERO
    };
    let nhat_i = if model.is_some() {
        unit[i]
    } else {
        Vector::ZERO
    };
    let stress_i = if model == Some(SurfaceTensionModel::HuAdams) {
        capillary_stress(sigma, n_i, eps) * (inv_rho_i * inv_rho_i)
    } else {
        Tensor::ZERO
    };
    let mut kappa = 0.0;

    let me = FluidSide {
        r: ri,
        v: vi,
        press: p_i,
        rho: rho_i,
        inv_rho: inv_rho_i,
        c0: c_i,
        mu: mu_i,
        volume_form,
    };
    let mut acc = Vector::ZERO;
    let mut drho = 0.0;
    let mut max_visc: Real = 0.0;
    for nr in grid.neighbour_ranges(i) {
        let ri = ri + nr.offset;
        for j in nr.range {
            let dr = ri - p.pos[j];
            let r2 = dr.length_squared();
            if r2 >= supp2 || j == i {
                continue;
            }
            let fluid_j = p.kind[j] == Kind::Fluid;
            if !fluid_j {
                wall_pair(
                    kernel,
                    params,
                    p,
                    &pre,
                    &me,
                    j,
                    dr,
                    r2,
                    &mut acc,
                    &mut drho,
                    &mut max_visc,
                );
                continue;
            }
            if hide_i != NO_THIN && hidden(thin, hide_i, near_thin[j], ri, p.pos[j]) {
                continue;
            }
            let r = r2.sqrt();
            let f = kernel.f(r);
            let dv = vi - p.vel[j];
            let vdotr = dv.dot(dr);
            let m_j = p.mass[j];
            let rho_j = p.rho[j];
            let press_j = p.press[j];
            let inv_rho_j = 1.0 / rho_j;
            let phase_j = p.phase[j];
            let pj = &params.phases[phase_j as usize];

            drho += if volume_form {
                continuity::pair(m_j * rho_i * inv_rho_j, vdotr, f)
            } else {
                continuity::pair(m_j, vdotr, f)
            };

            let mut scalar = pressure_gradient::pair_scalar(p_i, press_j, inv_rho_i, inv_rho_j);
            if interfaces && phase_j != phase_i {
                let coef = params.pair(phase_i, phase_j).interface_coef;
                scalar += interface_pressure::pair_scalar(coef, p_i, press_j, inv_rho_i, inv_rho_j);
            }
            if alpha > 0.0 {
                scalar += artificial_viscosity::pair_scalar(
                    alpha,
                    h,
                    vdotr,
                    r2,
                    eta2,
                    0.5 * (c_i + pj.c0),
                    0.5 * (rho_i + rho_j),
                );
            }
            match laminar {
                LaminarModel::None => {}
                LaminarModel::Morris => {
                    let s = laminar_viscosity::morris_scalar(
                        m_j, mu_i, pj.mu, inv_rho_i, inv_rho_j, r2, f, eta2,
                    );
                    acc += dv * s;
                }
                LaminarModel::Cleary => {
                    scalar += laminar_viscosity::cleary_scalar(
                        mu_i, pj.mu, inv_rho_i, inv_rho_j, vdotr, r2, eta2,
                    );
                }
            }
            acc -= dr * (m_j * scalar * f);
            let visc = (h * vdotr / (r2 + eta2)).abs();
            max_visc = max_visc.max(visc);

            match model {
                Some(SurfaceTensionModel::Morris) if nhat_i != Vector::ZERO => {
                    kappa += st::curvature_pair(nhat_i, unit[j], m_j * inv_rho_j, dr, f);
                }
                Some(SurfaceTensionModel::HuAdams) => {
                    let n_j = normals[j];
                    if stress_i != Tensor::ZERO || n_j.length_squared() > eps * eps {
                        let stress_j = capillary_stress(sigma, n_j, eps) * (inv_rho_j * inv_rho_j);
                        acc += st::stress_pair(m_j, stress_i, stress_j, dr, f);
                    }
                }
                _ => {}
            }

            if diffusion != DiffusionModel::None && phase_j == phase_i {
                let mut drho_ji = rho_j - rho_i;
                if diffusion == DiffusionModel::Fourtakas {
                    drho_ji -=
                        density_diffusion::hydrostatic_difference(rho0_i, params.gravity, dr, c_i);
                }
                let vol_j = m_j * inv_rho_j;
                drho += density_diffusion::pair(delta_h_c0, drho_ji, r2, f, eta2, vol_j);
                if antuono {
                    drho += density_diffusion::antuono_pair(
                        delta_h_c0,
                        grad_i,
                        grad_rho[j],
                        dr,
                        f,
                        vol_j,
                    );
                }
            }
        }
    }
    if model == Some(SurfaceTensionModel::Morris) {
        acc += st::morris_acceleration(sigma, inv_rho_i, kappa, n_i);
    }
    acc += params.gravity;
    let info = RateInfo {
        max_acc: acc.length(),
        max_visc,
        max_sound: ph.eos.sound_speed(rho_i),
    };
    (acc, drho, info)
}

/// What a fluid particle brings to its pairs with boundary particles.
#[derive(Clone, Copy, Debug)]
struct FluidSide {
    r: Vector,
    v: Vector,
    press: Real,
    rho: Real,
    inv_rho: Real,
    c0: Real,
    mu: Real,
    volume_form: bool,
}

impl FluidSide {
    fn of(params: &SphParams, p: &Particles, i: usize) -> Self {
        let ph = &params.phases[p.phase[i] as usize];
        Self {
            r: p.pos[i],
            v: p.vel[i],
            press: p.press[i],
            rho: p.rho[i],
            inv_rho: 1.0 / p.rho[i],
            c0: ph.c0,
            mu: ph.mu,
            volume_form: params.continuity == ContinuityForm::Volume,
        }
    }
}

/// The pair terms of a fluid particle `me` with boundary particle `j` at offset `dr` =
/// r_me − r_j (m), |dr|² = `r2` < the support squared: continuity, pressure and (unless
/// `j`'s body is free-slip) viscosity, added to `acc` (m/s²), `drho` (kg/m³/s) and
/// `max_visc` (m/s). A particle of a thin plate is seen with the pressure of `me`'s side
/// and, if it is the plate's row farthest from `me`, with the virtual rows behind it (see
/// [`crate::bodies`]). A wall never pulls the fluid towards itself: a
/// fluid particle in tension meets the wall with P = 0 (as the wall's own pressure is
/// floored at P_b), so that it does not stick to the wall and get drawn into it.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn wall_pair<K: Kernel>(
    kernel: &K,
    params: &SphParams,
    p: &Particles,
    pre: &PrePass<'_>,
    me: &FluidSide,
    j: usize,
    dr: Vector,
    r2: Real,
    acc: &mut Vector,
    drho: &mut Real,
    max_visc: &mut Real,
) {
    let (press_j, rho_j, rows, step, plate) = if p.thin[j] != NO_THIN && !pre.thin.is_empty() {
        let plate = &pre.thin[p.thin[j] as usize];
        let front = plate.front(me.r);
        let (pr, rho) = if !front && !pre.back.is_empty() {
            pre.back[j]
        } else {
            (p.press[j], p.rho[j])
        };
        let (n, step) = plate.virtual_rows(p.pos[j], front, params.dx);
        (pr, rho, n, step, Some(plate))
    } else {
        (p.press[j], p.rho[j], 0, Vector::ZERO, None)
    };
    let supp2 = kernel.support() * kernel.support();
    let h = params.h;
    let eta2 = params.eta2();
    let m_j = p.mass[j];
    let inv_rho_j = 1.0 / rho_j;
    let pj = &params.phases[p.phase[j] as usize];
    let viscous = !params.is_free_slip(p.body[j]);
    let dv = me.v - p.vel[j];
    // The laminar viscosity's velocity difference: with Adami's no-slip velocity if any.
    let dv_laminar = match pre.wall_vel.get(j) {
        Some(&v) => me.v - v,
        None => dv,
    };
    // The particle itself, then the virtual rows behind it (of a thin plate).
    for k in 0..=rows {
        let (dr, r2) = if k == 0 {
            (dr, r2)
        } else {
            // dr = r_me − r_j; the virtual row is at r_j + k step. It stands for the plate's
            // body behind its face, so only where the plate hides it from me: not beyond the
            // plate's ends, where the fluid round the tip is real.
            let virtual_pos = p.pos[j] + step * k as Real;
            if plate.is_some_and(|t| !t.hides(me.r, virtual_pos)) {
                continue;
            }
            let d = dr - step * k as Real;
            (d, d.length_squared())
        };
        if r2 >= supp2 {
            break;
        }
        let f = kernel.f(r2.sqrt());
        let vdotr = dv.dot(dr);
        *drho += if me.volume_form {
            continuity::pair(m_j * me.rho * inv_rho_j, vdotr, f)
        } else {
            continuity::pair(m_j, vdotr, f)
        };
        let mut scalar =
            pressure_gradient::pair_scalar(me.press.max(0.0), press_j, me.inv_rho, inv_rho_j);
        if viscous {
            if params.alpha > 0.0 {
                scalar += artificial_viscosity::pair_scalar(
                    params.alpha,
                    h,
                    vdotr,
                    r2,
                    eta2,
                    0.5 * (me.c0 + pj.c0),
                    0.5 * (me.rho + rho_j),
                );
            }
            match params.laminar {
                LaminarModel::None => {}
                LaminarModel::Morris => {
                    let s = laminar_viscosity::morris_scalar(
                        m_j, me.mu, pj.mu, me.inv_rho, inv_rho_j, r2, f, eta2,
                    );
                    *acc += dv_laminar * s;
                }
                LaminarModel::Cleary => {
                    scalar += laminar_viscosity::cleary_scalar(
                        me.mu,
                        pj.mu,
                        me.inv_rho,
                        inv_rho_j,
                        dv_laminar.dot(dr),
                        r2,
                        eta2,
                    );
                }
            }
        }
        *acc -= dr * (m_j * scalar * f);
        if viscous {
            *max_visc = max_visc.max((h * vdotr / (r2 + eta2)).abs());
        }
    }
}

/// A boundary particle: continuity over its fluid neighbours only, in the case's form. In
/// the volume form its relative compression is that of the fluid next to it, whatever that
/// fluid's density, so with pressure-matched phases (the same B) a wall pushes back on oil
/// and water alike. A body with [`BoundaryModel::Adami`] has its density set from the fluid
/// before this stage ([`super::wall_extrapolation`]) and not evolved: the rate is zero.
///
/// With `pre.boundary_loads` for its body, also the acceleration that the fluid gives the particle: for
/// each fluid neighbour j, minus m_j/m_b times what [`wall_pair`] gives j from this
/// particle, Newton's third law pair by pair (gravity left out).
#[inline(always)]
fn boundary_particle<K: Kernel>(
    kernel: &K,
    params: &SphParams,
    grid: &CellGrid,
    p: &Particles,
    pre: PrePass<'_>,
    i: usize,
) -> (Vector, Real, RateInfo) {
    let adami = params.boundary_at(p.body[i]) == BoundaryModel::Adami;
    let loads = pre
        .boundary_loads
        .get(p.body[i] as usize)
        .copied()
        .unwrap_or(false);
    if adami && !loads {
        return (Vector::ZERO, 0.0, RateInfo::default());
    }
    let supp2 = kernel.support() * kernel.support();
    let ri = p.pos[i];
    let vi = p.vel[i];
    let volume_form = params.continuity == ContinuityForm::Volume;
    let rho_i = p.rho[i];
    let mut drho = 0.0;
    let mut acc = Vector::ZERO;
    for nr in grid.neighbour_ranges(i) {
        let ri = ri + nr.offset;
        for j in nr.range {
            if p.kind[j] != Kind::Fluid {
                continue;
            }
            let dr = ri - p.pos[j];
            let r2 = dr.length_squared();
            if r2 >= supp2 {
                continue;
            }
            if !adami {
                let f = kernel.f(r2.sqrt());
                let m = if volume_form {
                    p.mass[j] * rho_i / p.rho[j]
                } else {
                    p.mass[j]
                };
                drho += continuity::pair(m, (vi - p.vel[j]).dot(dr), f);
            }
            if loads {
                let me = FluidSide::of(params, p, j);
                let (mut a, mut d, mut v) = (Vector::ZERO, 0.0, 0.0);
                wall_pair(
                    kernel, params, p, &pre, &me, i, -dr, r2, &mut a, &mut d, &mut v,
                );
                acc -= a * (p.mass[j] / p.mass[i]);
            }
        }
    }
    (acc, drho, RateInfo::default())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::Tait;
    use crate::kernel::WendlandC2;
    use crate::particles::{NewParticle, ParticleScratch};
    use crate::physics::PhaseParams;

    /// A jittered lattice of fluid particles with pseudo-random velocities and densities.
    fn blob(n_side: usize, dx: Real, two_phases: bool) -> Particles {
        let mut p = Particles::default();
        let mut seed: u64 = 12345;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as Real / (1u64 << 53) as Real) - 0.5
        };
        for i in 0..n_side {
            for j in 0..n_side {
                let pos = Vector::new(
                    (i as Real + 0.5 + 0.3 * rnd()) * dx,
                    (j as Real + 0.5 + 0.3 * rnd()) * dx,
                );
                let phase = if two_phases && i > n_side / 2 { 1 } else { 0 };
                p.push(NewParticle {
                    pos,
                    vel: Vector::new(rnd(), rnd()),
                    rho: 1000.0 * (1.0 + 0.01 * rnd()),
                    mass: if phase == 1 { 0.08 } else { 0.1 },
                    phase,
                    kind: Kind::Fluid,
                    body: 0,
                });
            }
        }
        p
    }

    fn params(laminar: LaminarModel, alpha: Real) -> SphParams {
        let phase = |name: &str, rho0: Real, mu: Real| PhaseParams {
            name: name.into(),
            eos: Tait::from_sound_speed(rho0, 20.0, 7.0),
            c0: 20.0,
            mu,
        };
        SphParams {
            h: 0.013,
            dx: 0.01,
            alpha,
            laminar,
            phases: vec![phase("water", 1000.0, 1e-3), phase("oil", 800.0, 5e-2)],
            ..Default::default()
        }
    }

    fn total_momentum_rate(laminar: LaminarModel, alpha: Real, two_phases: bool) -> (Real, Real) {
        let mut p = blob(20, 0.01, two_phases);
        let prm = params(laminar, alpha);
        let kernel = WendlandC2::new(prm.h);
        let mut grid = CellGrid::new(Vector::splat(-0.05), Vector::splat(0.3), kernel.support());
        let perm = grid.sort(&p.pos).to_vec();
        p.reorder(&perm, &mut ParticleScratch::default());
        update_pressure(&mut p, &prm);
        let mut out = Rates::default();
        compute(&kernel, &prm, &grid, &p, PrePass::default(), &mut out);
        let mut sum = Vector::ZERO;
        let mut scale = 0.0;
        for i in 0..p.len() {
            sum += out.acc[i] * p.mass[i];
            scale += (out.acc[i] * p.mass[i]).length();
        }
        (sum.length(), scale)
    }

    #[test]
    fn pair_forces_conserve_momentum() {
        for (laminar, alpha) in [
            (LaminarModel::None, 0.0),
            (LaminarModel::None, 0.1),
            (LaminarModel::Morris, 0.0),
            (LaminarModel::Cleary, 0.05),
        ] {
            for two in [false, true] {
                let (sum, scale) = total_momentum_rate(laminar, alpha, two);
                assert!(scale > 1e-6, "no forces at all");
                assert!(
                    sum < 1e-12 * scale,
                    "{laminar:?} α={alpha}: |Σ m a| = {sum:e} of {scale:e}"
                );
            }
        }
    }

    /// Σ m a over a two-phase blob with the interface term and the Hu & Adams stress: both
    /// are pair-antisymmetric, so the total vanishes (the Morris force is not, by design).
    #[test]
    fn interface_terms_conserve_momentum() {
        use crate::physics::{surface_tension, PairParams, SurfaceTension, SurfaceTensionModel};
        for (chi, model) in [
            (0.05, None),
            (0.0, Some(SurfaceTensionModel::HuAdams)),
            (0.1, Some(SurfaceTensionModel::HuAdams)),
        ] {
            let mut p = blob(20, 0.01, true);
            let mut prm = params(LaminarModel::Cleary, 0.05);
            let c = super::interface_pressure::coefficient(chi, 1000.0, 800.0);
            prm.pairs = vec![
                PairParams::default(),
                PairParams { interface_coef: c },
                PairParams { interface_coef: c },
                PairParams::default(),
            ];
            prm.continuity = ContinuityForm::Volume;
            prm.surface_tension = model.map(|model| SurfaceTension {
                model,
                sigma: 5.0,
                colour: vec![Some(1.0), Some(0.0)],
            });
            let kernel = WendlandC2::new(prm.h);
            let mut grid =
                CellGrid::new(Vector::splat(-0.05), Vector::splat(0.3), kernel.support());
            let perm = grid.sort(&p.pos).to_vec();
            p.reorder(&perm, &mut ParticleScratch::default());
            update_pressure(&mut p, &prm);
            let mut normals = Vec::new();
            surface_tension::colour_normals(&kernel, &prm, &grid, &p, &mut normals);
            let mut unit = Vec::new();
            surface_tension::unit_normals(&normals, surface_tension::epsilon(prm.h), &mut unit);
            let mut out = Rates::default();
            compute(
                &kernel,
                &prm,
                &grid,
                &p,
                PrePass {
                    normals: &normals,
                    unit: &unit,
                    ..Default::default()
                },
                &mut out,
            );
            let mut without = Rates::default();
            let mut bare = prm.clone();
            bare.pairs.clear();
            bare.surface_tension = None;
            compute(&kernel, &bare, &grid, &p, PrePass::default(), &mut without);
            let (mut sum, mut scale, mut change) = (Vector::ZERO, 0.0, 0.0);
            for i in 0..p.len() {
                sum += out.acc[i] * p.mass[i];
                scale += (out.acc[i] * p.mass[i]).length();
                change += (out.acc[i] - without.acc[i]).length();
            }
            assert!(change > 1e-3, "the interface terms changed nothing");
            assert!(
                sum.length() < 1e-12 * scale,
                "χ={chi} {model:?}: Σ m a = {sum}"
            );
        }
    }

    /// A shear wave v = (U sin ky, 0) on a uniform lattice at rest pressure: the laminar
    /// term must give ν ∇²v = −ν k² v (Morris and Cleary alike) in the interior (the
    /// wavelength is 40 dx). A halved or doubled coefficient fails.
    #[test]
    fn laminar_viscosity_gives_nu_laplacian_of_a_shear_wave() {
        let dx = 0.01;
        let n = 60;
        let k = 2.0 * std::f64::consts::PI / (40.0 * dx);
        let (u, mu, rho0) = (0.1, 2.0, 1000.0);
        for h_factor in [1.3, 2.0] {
            for model in [LaminarModel::Morris, LaminarModel::Cleary] {
                let mut p = Particles::default();
                for i in 0..n {
                    for j in 0..n {
                        let pos = Vector::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
                        p.push(NewParticle {
                            pos,
                            vel: Vector::new(u * (k * pos.y).sin(), 0.0),
                            rho: rho0,
                            mass: rho0 * dx * dx,
                            phase: 0,
                            kind: Kind::Fluid,
                            body: 0,
                        });
                    }
                }
                let mut prm = params(model, 0.0);
                prm.h = h_factor * dx;
                prm.phases[0].mu = mu;
                let kernel = WendlandC2::new(prm.h);
                let mut grid =
                    CellGrid::new(Vector::splat(-0.05), Vector::splat(0.7), kernel.support());
                let perm = grid.sort(&p.pos).to_vec();
                p.reorder(&perm, &mut ParticleScratch::default());
                update_pressure(&mut p, &prm);
                let mut out = Rates::default();
                compute(&kernel, &prm, &grid, &p, PrePass::default(), &mut out);
                let (mut num, mut den) = (0.0, 0.0);
                for i in 0..p.len() {
                    let r = p.pos[i];
                    let margin = 3.0 * prm.h;
                    if r.min_element() < margin || r.max_element() > n as Real * dx - margin {
                        continue;
                    }
                    let exact = -(mu / rho0) * k * k * p.vel[i].x;
                    num += out.acc[i].x * exact;
                    den += exact * exact;
                    assert!(out.acc[i].y.abs() < 1e-3 * (mu / rho0) * k * k * u);
                }
                let ratio = num / den;
                // The kernel sums converge to ν∇²v only as h/dx grows: measured 0.960 and
                // 0.978 (Morris), 0.800 and 0.943 (Cleary) at h = 1.3 dx and 2 dx.
                let tol = match (model, h_factor > 1.5) {
                    (LaminarModel::Cleary, false) => 0.25,
                    (LaminarModel::Cleary, true) => 0.08,
                    _ => 0.05,
                };
                assert!(
                    (ratio - 1.0).abs() < tol,
                    "{model:?} h = {h_factor} dx: viscous term / ν∇²v = {ratio:.4}"
                );
            }
        }
    }

    #[test]
    fn uniform_state_has_no_density_rate_and_gravity_only() {
        // A uniform lattice at rest: continuity gives zero, momentum gives g in the interior.
        let dx = 0.01;
        let mut p = Particles::default();
        for i in 0..30 {
            for j in 0..30 {
                p.push(NewParticle {
                    pos: Vector::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx),
                    vel: Vector::new(0.3, -0.2),
                    rho: 1000.0,
                    mass: 0.1,
                    phase: 0,
                    kind: Kind::Fluid,
                    body: 0,
                });
            }
        }
        let mut prm = params(LaminarModel::Morris, 0.1);
        prm.gravity = Vector::new(0.0, -9.81);
        prm.phases[0].eos = Tait::from_sound_speed(1000.0, 20.0, 7.0);
        let kernel = WendlandC2::new(prm.h);
        let mut grid = CellGrid::new(Vector::splat(-0.05), Vector::splat(0.4), kernel.support());
        let perm = grid.sort(&p.pos).to_vec();
        p.reorder(&perm, &mut ParticleScratch::default());
        update_pressure(&mut p, &prm);
        let mut out = Rates::default();
        compute(&kernel, &prm, &grid, &p, PrePass::default(), &mut out);
        for i in 0..p.len() {
            assert!(out.drho[i].abs() < 1e-9, "dρ/dt = {}", out.drho[i]);
            assert!((out.acc[i] - prm.gravity).length() < 1e-9);
        }
    }

    /// Two fluid particles on either side of a thin plate do not see each other: with the
    /// plate's mid-line between them their rates are what each would have alone.
    #[test]
    fn a_thin_plate_hides_the_fluid_across_it() {
        let mut p = Particles::default();
        for (x, rho) in [(-0.01, 1010.0), (0.01, 1000.0)] {
            p.push(NewParticle {
                pos: Vector::new(x, 0.0),
                vel: Vector::new(-x * 10.0, 0.0),
                rho,
                mass: 0.1,
                phase: 0,
                kind: Kind::Fluid,
                body: crate::particles::NO_BODY,
            });
        }
        let prm = params(LaminarModel::Morris, 0.1);
        let kernel = WendlandC2::new(prm.h);
        let mut grid = CellGrid::new(Vector::splat(-0.1), Vector::splat(0.1), kernel.support());
        let perm = grid.sort(&p.pos).to_vec();
        p.reorder(&perm, &mut ParticleScratch::default());
        update_pressure(&mut p, &prm);
        let plate = crate::bodies::ThinPlate {
            body: 0,
            thickness: 0.005,
            rest: (Vector::new(0.0, -1.0), Vector::new(0.0, 1.0)),
            a: Vector::new(0.0, -1.0),
            b: Vector::new(0.0, 1.0),
            normal: Vector::new(-1.0, 0.0),
            gap: 0.005,
            rows: 1,
            layers: 3,
            corrections: 0,
        };
        let (mut open, mut hidden) = (Rates::default(), Rates::default());
        compute(&kernel, &prm, &grid, &p, PrePass::default(), &mut open);
        let near = [0u16, 0];
        let thin = [plate];
        let pre = PrePass {
            near_thin: &near,
            thin: &thin,
            ..Default::default()
        };
        compute(&kernel, &prm, &grid, &p, pre, &mut hidden);
        for i in 0..2 {
            assert!(
                open.acc[i].length() > 1.0 && open.drho[i].abs() > 1.0,
                "they interact"
            );
            assert_eq!(hidden.acc[i], Vector::ZERO, "the plate hides them");
            assert_eq!(hidden.drho[i], 0.0);
        }
    }

    #[test]
    fn pressure_pushes_from_high_to_low() {
        // Two particles, the left one compressed: the right one is pushed to +x.
        let mut p = Particles::default();
        for (x, rho) in [(0.0, 1010.0), (0.01, 1000.0)] {
            p.push(NewParticle {
                pos: Vector::new(x, 0.0),
                vel: Vector::ZERO,
                rho,
                mass: 0.1,
                phase: 0,
                kind: Kind::Fluid,
                body: 0,
            });
        }
        let prm = params(LaminarModel::None, 0.0);
        let kernel = WendlandC2::new(prm.h);
        let mut grid = CellGrid::new(Vector::splat(-0.1), Vector::splat(0.1), kernel.support());
        let perm = grid.sort(&p.pos).to_vec();
        p.reorder(&perm, &mut ParticleScratch::default());
        update_pressure(&mut p, &prm);
        let mut out = Rates::default();
        compute(&kernel, &prm, &grid, &p, PrePass::default(), &mut out);
        let right = (0..2).find(|&i| p.pos[i].x > 0.005).unwrap();
        assert!(out.acc[right].x > 0.0);
        assert!(out.acc[1 - right].x < 0.0);
    }
}
