//! The fused rate stage: one parallel pass over the pairs of particles that evaluates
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
//! Each pair is evaluated once, for both its particles (see [`compute`]), in blocks whose
//! order of summation the particles and the grid alone decide, so the result does not
//! depend on the number of threads. The stage also returns the maxima the time-step
//! conditions need.

use super::surface_tension::{self as st, capillary_stress};
use super::{
    artificial_viscosity, continuity, density_diffusion, interface_pressure, laminar_viscosity,
    pressure_gradient, BoundaryModel, ContinuityForm, DiffusionModel, LaminarModel, SphParams,
    SurfaceTensionModel,
};
use crate::bodies::ThinPlate;
use crate::kernel::Kernel;
use crate::math::{Real, Tensor, Vector};
use crate::neighbours::{CellGrid, Neighbourhood};
use crate::particles::{Kind, Particles, NO_THIN};
use rayon::prelude::*;

/// Time derivatives of the evolved quantities.
#[derive(Clone, Debug, Default)]
pub struct Rates {
    /// dv/dt (m/s²), zero for boundary particles.
    pub acc: Vec<Vector>,
    /// dρ/dt (kg/m³/s).
    pub drho: Vec<Real>,
    /// With Morris' surface tension, the curvature κ summed over the pairs (1/m); empty
    /// otherwise. Scratch of [`compute`].
    curvature: Vec<Real>,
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
///
/// **Each pair once.** Particle i visits only its candidates j > i and adds both sides of
/// every pair term, its own to sums it keeps and j's to j's (Newton's third law: the pair
/// terms are antisymmetric, or symmetric for dρ/dt, up to the factors m_j ↔ m_i). The
/// sorted particles are cut into blocks of B indices, B at least the farthest such j from
/// its i ([`CellGrid::pair_block`]), so that block b writes only into blocks b and b + 1:
/// the even blocks run in parallel, then the odd ones (as [`CellGrid::pairs_once`], here
/// over three arrays of sums). Every particle's sum is thus added
/// up in one order that the particles and the grid alone decide, whatever the number of
/// threads. Gravity, Morris' surface-tension force (which needs the summed curvature) and
/// the maxima of the time-step conditions come in a last pass per particle.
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
    let morris = params.surface_tension.as_ref().map(|s| s.model)
        == Some(SurfaceTensionModel::Morris)
        && !pre.normals.is_empty();
    out.curvature.clear();
    if morris {
        out.curvature.resize(n, 0.0);
    }
    out.acc
        .par_iter_mut()
        .zip(out.drho.par_iter_mut())
        .with_min_len(4096)
        .for_each(|(a, d)| {
            *a = Vector::ZERO;
            *d = 0.0;
        });
    let block = grid.pair_block();
    let terms = Terms::of(kernel, params, &pre);
    let plain = terms.plain(&pre);
    let mut max_visc: Real = 0.0;
    for colour in 0..2 {
        let first = (colour * block).min(n);
        let span = 2 * block;
        let chunks = (n - first).div_ceil(span);
        let mut curvature: Vec<&mut [Real]> = if morris {
            out.curvature[first..].chunks_mut(span).collect()
        } else {
            (0..chunks).map(|_| <&mut [Real]>::default()).collect()
        };
        let visc = out.acc[first..]
            .par_chunks_mut(span)
            .zip(out.drho[first..].par_chunks_mut(span))
            .zip(curvature.par_iter_mut())
            .enumerate()
            .map(|(k, ((acc, drho), kappa))| {
                let base = first + k * span;
                let mut sums = BlockSums {
                    base,
                    acc,
                    drho,
                    kappa,
                };
                let mut max_visc: Real = 0.0;
                // The particles of a cell share their neighbour ranges (those with j > i).
                let mut cell = u32::MAX;
                let mut nb = Neighbourhood::default();
                for i in base..(base + block).min(n) {
                    let c = grid.cell(i);
                    if c != cell {
                        nb = grid.forward_ranges(i);
                        cell = c;
                    }
                    let (t, pr, mv, nb) = (&terms, &pre, &mut max_visc, &nb);
                    if p.kind[i] != Kind::Fluid {
                        boundary_pairs(t, nb, p, pr, i, &mut sums, mv);
                    } else if plain {
                        fluid_pairs::<K, false>(t, nb, p, pr, i, &mut sums, mv);
                    } else {
                        fluid_pairs::<K, true>(t, nb, p, pr, i, &mut sums, mv);
                    }
                }
                max_visc
            })
            .reduce(|| 0.0, Real::max);
        max_visc = max_visc.max(visc);
    }
    let curvature = &out.curvature;
    let sigma = params.surface_tension.as_ref().map_or(0.0, |s| s.sigma);
    let info = out
        .acc
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .map(|(i, acc)| {
            if p.kind[i] != Kind::Fluid {
                return RateInfo::default();
            }
            let rho_i = p.rho[i];
            if morris {
                *acc += st::morris_acceleration(sigma, 1.0 / rho_i, curvature[i], pre.normals[i]);
            }
            *acc += params.gravity;
            RateInfo {
                max_acc: acc.length(),
                max_visc: 0.0,
                max_sound: params.phases[p.phase[i] as usize].eos.sound_speed(rho_i),
            }
        })
        .reduce(RateInfo::default, RateInfo::merge);
    RateInfo { max_visc, ..info }
}

/// The sums of one block's writes: particles `base..base + acc.len()`; `kappa` is empty
/// without Morris' surface tension.
struct BlockSums<'a> {
    base: usize,
    acc: &'a mut [Vector],
    drho: &'a mut [Real],
    kappa: &'a mut [Real],
}

/// What the pair terms need of the case, read once per stage.
struct Terms<'k, 'p, K> {
    kernel: &'k K,
    params: &'p SphParams,
    h: Real,
    eta2: Real,
    supp2: Real,
    volume_form: bool,
    interfaces: bool,
    antuono: bool,
    /// The surface-tension model, when its normals were computed.
    tension: Option<SurfaceTensionModel>,
    sigma: Real,
    eps: Real,
}

impl<'k, 'p, K: Kernel> Terms<'k, 'p, K> {
    /// True when the fluid pairs need none of the terms beyond pressure, artificial
    /// viscosity and density diffusion without Antuono's gradients (one phase or no
    /// interface term, no surface tension, no laminar viscosity, no thin plate): the pair
    /// loop is then compiled without them ([`fluid_pairs`]'s `FULL`), which keeps its
    /// working values in registers.
    fn plain(&self, pre: &PrePass<'_>) -> bool {
        !self.interfaces
            && self.tension.is_none()
            && !self.antuono
            && self.params.laminar == LaminarModel::None
            && pre.near_thin.is_empty()
    }

    fn of(kernel: &'k K, params: &'p SphParams, pre: &PrePass<'_>) -> Self {
        let (sigma, tension) = match &params.surface_tension {
            Some(s) if !pre.normals.is_empty() => (s.sigma, Some(s.model)),
            _ => (0.0, None),
        };
        Self {
            kernel,
            params,
            h: params.h,
            eta2: params.eta2(),
            supp2: kernel.support() * kernel.support(),
            volume_form: params.continuity == ContinuityForm::Volume,
            interfaces: !params.pairs.is_empty(),
            antuono: params.diffusion == DiffusionModel::Antuono && !pre.grad_rho.is_empty(),
            tension,
            sigma,
            eps: st::epsilon(params.h),
        }
    }
}

/// Fluid particle i's pairs with its candidates j > i (in `nb`, its neighbour ranges):
/// both sides of every term, i's into its own sums (added to the block's at the end), j's
/// into the block's. With `FULL` false, only for [`Terms::plain`] cases: the terms it
/// excludes are then compiled out (the same sums, bit for bit).
#[inline(always)]
fn fluid_pairs<K: Kernel, const FULL: bool>(
    t: &Terms<'_, '_, K>,
    nb: &Neighbourhood,
    p: &Particles,
    pre: &PrePass<'_>,
    i: usize,
    sums: &mut BlockSums<'_>,
    max_visc: &mut Real,
) {
    let PrePass {
        normals,
        unit,
        grad_rho,
        near_thin,
        thin,
        ..
    } = *pre;
    let params = t.params;
    let (h, eta2, supp2) = (t.h, t.eta2, t.supp2);
    // Off by construction without FULL ([`Terms::plain`]).
    let (interfaces, tension, antuono, laminar) = if FULL {
        (t.interfaces, t.tension, t.antuono, params.laminar)
    } else {
        (false, None, false, LaminarModel::None)
    };
    let near_thin = if FULL { near_thin } else { &[] };
    let me = FluidSide::of(params, p, i);
    let m_i = me.mass;
    let vol_i = m_i * me.inv_rho;
    let phase_i = p.phase[i];
    let ph = &params.phases[phase_i as usize];
    let alpha = params.alpha;
    let diffusion = params.diffusion;
    let delta_h_c0 = params.delta * h * me.c0;
    let rho0_i = ph.eos.rho0;
    let grad_i = if antuono { grad_rho[i] } else { Vector::ZERO };
    let hide_i = if near_thin.is_empty() {
        NO_THIN
    } else {
        near_thin[i]
    };
    let (nhat_i, stress_i) = match tension {
        Some(SurfaceTensionModel::Morris) => (unit[i], Tensor::ZERO),
        Some(SurfaceTensionModel::HuAdams) => (
            Vector::ZERO,
            capillary_stress(t.sigma, normals[i], t.eps) * (me.inv_rho * me.inv_rho),
        ),
        None => (Vector::ZERO, Tensor::ZERO),
    };

    let mut acc = Vector::ZERO;
    let mut drho = 0.0;
    let mut kappa = 0.0;
    for nr in nb {
        let ri = me.r + nr.offset;
        let (lo, hi) = (nr.range.start.max(i + 1), nr.range.end);
        if lo >= hi {
            continue;
        }
        // The range's slices, all of one length: indexed by jj = j − lo without checks.
        let (pos, vel, kind) = (&p.pos[lo..hi], &p.vel[lo..hi], &p.kind[lo..hi]);
        let (mass, rho, press) = (&p.mass[lo..hi], &p.rho[lo..hi], &p.press[lo..hi]);
        let phase = &p.phase[lo..hi];
        let (s_acc, s_drho) = (
            &mut sums.acc[lo - sums.base..hi - sums.base],
            &mut sums.drho[lo - sums.base..hi - sums.base],
        );
        for jj in 0..pos.len() {
            let j = lo + jj;
            let dr = ri - pos[jj];
            let r2 = dr.length_squared();
            if r2 >= supp2 {
                continue;
            }
            if kind[jj] != Kind::Fluid {
                fluid_wall(
                    t,
                    p,
                    pre,
                    &me,
                    j,
                    dr,
                    r2,
                    (&mut acc, &mut drho),
                    (&mut s_acc[jj], &mut s_drho[jj]),
                    max_visc,
                );
                continue;
            }
            let hide_j = if near_thin.is_empty() {
                NO_THIN
            } else {
                near_thin[j]
            };
            if (hide_i != NO_THIN || hide_j != NO_THIN) && hidden(thin, hide_i, hide_j, ri, pos[jj])
            {
                continue;
            }
            let f = t.kernel.f(r2.sqrt());
            let dv = me.v - vel[jj];
            let vdotr = dv.dot(dr);
            let m_j = mass[jj];
            let rho_j = rho[jj];
            let inv_rho_j = 1.0 / rho_j;
            let vol_j = m_j * inv_rho_j;
            let phase_j = phase[jj];
            let pj = &params.phases[phase_j as usize];

            // Continuity: symmetric, with m_j for i and m_i for j.
            let (w_i, w_j) = if t.volume_form {
                (m_j * me.rho * inv_rho_j, m_i * rho_j * me.inv_rho)
            } else {
                (m_j, m_i)
            };
            drho += continuity::pair(w_i, vdotr, f);
            let mut drho_j = continuity::pair(w_j, vdotr, f);

            // Momentum: one scalar, symmetric in i and j, along r_ij.
            let mut scalar =
                pressure_gradient::pair_scalar(me.press, press[jj], me.inv_rho, inv_rho_j);
            if interfaces && phase_j != phase_i {
                let coef = params.pair(phase_i, phase_j).interface_coef;
                scalar += interface_pressure::pair_scalar(
                    coef, me.press, press[jj], me.inv_rho, inv_rho_j,
                );
            }
            let mu = artificial_viscosity::mu(h, vdotr, r2, eta2);
            if alpha > 0.0 {
                scalar += artificial_viscosity::pair_scalar(
                    alpha,
                    mu,
                    0.5 * (me.c0 + pj.c0),
                    0.5 * (me.rho + rho_j),
                );
            }
            let mut acc_j = Vector::ZERO;
            match laminar {
                LaminarModel::None => {}
                LaminarModel::Morris => {
                    let s = laminar_viscosity::morris_scalar(
                        1.0, me.mu, pj.mu, me.inv_rho, inv_rho_j, r2, f, eta2,
                    );
                    acc += dv * (m_j * s);
                    acc_j -= dv * (m_i * s);
                }
                LaminarModel::Cleary => {
                    scalar += laminar_viscosity::cleary_scalar(
                        me.mu, pj.mu, me.inv_rho, inv_rho_j, vdotr, r2, eta2,
                    );
                }
            }
            let along = dr * (scalar * f);
            acc -= along * m_j;
            acc_j += along * m_i;
            *max_visc = max_visc.max(mu.abs());

            match tension {
                Some(SurfaceTensionModel::Morris) if nhat_i != Vector::ZERO => {
                    let c = st::curvature_pair(nhat_i, unit[j], 1.0, dr, f);
                    kappa += c * vol_j;
                    sums.kappa[j - sums.base] += c * vol_i;
                }
                Some(SurfaceTensionModel::HuAdams) => {
                    let n_j = normals[j];
                    if stress_i != Tensor::ZERO || n_j.length_squared() > t.eps * t.eps {
                        let stress_j =
                            capillary_stress(t.sigma, n_j, t.eps) * (inv_rho_j * inv_rho_j);
                        let s = st::stress_pair(1.0, stress_i, stress_j, dr, f);
                        acc += s * m_j;
                        acc_j -= s * m_i;
                    }
                }
                _ => {}
            }

            // Density diffusion within a phase: ρ_i − ρ_j and r_ji are r_ij's negatives.
            if diffusion != DiffusionModel::None && phase_j == phase_i {
                let mut drho_ji = rho_j - me.rho;
                if diffusion == DiffusionModel::Fourtakas {
                    drho_ji -= density_diffusion::hydrostatic_difference(
                        rho0_i,
                        params.gravity,
                        dr,
                        me.c0,
                    );
                }
                let mut d = density_diffusion::pair(delta_h_c0, drho_ji, r2, f, eta2, 1.0);
                if antuono {
                    d += density_diffusion::antuono_pair(
                        delta_h_c0,
                        grad_i,
                        grad_rho[j],
                        dr,
                        f,
                        1.0,
                    );
                }
                drho += d * vol_j;
                drho_j -= d * vol_i;
            }
            s_acc[jj] += acc_j;
            s_drho[jj] += drho_j;
        }
    }
    let k = i - sums.base;
    sums.acc[k] += acc;
    sums.drho[k] += drho;
    if !sums.kappa.is_empty() {
        sums.kappa[k] += kappa;
    }
}

/// Boundary particle i's pairs with its fluid candidates j > i (boundary pairs have no
/// terms): see [`fluid_wall`].
#[inline(always)]
fn boundary_pairs<K: Kernel>(
    t: &Terms<'_, '_, K>,
    nb: &Neighbourhood,
    p: &Particles,
    pre: &PrePass<'_>,
    i: usize,
    sums: &mut BlockSums<'_>,
    max_visc: &mut Real,
) {
    let mut acc = Vector::ZERO;
    let mut drho = 0.0;
    for nr in nb {
        let ri = p.pos[i] + nr.offset;
        let (lo, hi) = (nr.range.start.max(i + 1), nr.range.end);
        if lo >= hi {
            continue;
        }
        let (pos, kind) = (&p.pos[lo..hi], &p.kind[lo..hi]);
        let (s_acc, s_drho) = (
            &mut sums.acc[lo - sums.base..hi - sums.base],
            &mut sums.drho[lo - sums.base..hi - sums.base],
        );
        for jj in 0..pos.len() {
            if kind[jj] != Kind::Fluid {
                continue;
            }
            let dr = ri - pos[jj];
            let r2 = dr.length_squared();
            if r2 >= t.supp2 {
                continue;
            }
            let j = lo + jj;
            let me = FluidSide::of(t.params, p, j);
            fluid_wall(
                t,
                p,
                pre,
                &me,
                i,
                -dr,
                r2,
                (&mut s_acc[jj], &mut s_drho[jj]),
                (&mut acc, &mut drho),
                max_visc,
            );
        }
    }
    let k = i - sums.base;
    sums.acc[k] += acc;
    sums.drho[k] += drho;
}

/// A fluid particle `me` and boundary particle `b` at offset `dr` = r_me − r_b (m),
/// |dr|² = `r2` < the support squared. The fluid gets [`wall_pair`]'s terms. The boundary
/// particle gets, unless its body is [`BoundaryModel::Adami`] (its density then comes from
/// the fluid before this stage, [`super::wall_extrapolation`]), the continuity term over
/// this fluid neighbour in the case's form (in the volume form its relative compression is
/// that of the fluid next to it, whatever that fluid's density, so with pressure-matched
/// phases a wall pushes back on oil and water alike); and, when `pre.boundary_loads` asks
/// for its body's load, minus m_me/m_b times what the fluid got from it (Newton's third
/// law, gravity left out), which [`crate::bodies::Bodies::gather_loads`] sums.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn fluid_wall<K: Kernel>(
    t: &Terms<'_, '_, K>,
    p: &Particles,
    pre: &PrePass<'_>,
    me: &FluidSide,
    b: usize,
    dr: Vector,
    r2: Real,
    fluid: (&mut Vector, &mut Real),
    boundary: (&mut Vector, &mut Real),
    max_visc: &mut Real,
) {
    let params = t.params;
    let f = t.kernel.f(r2.sqrt());
    let (mut a, mut d) = (Vector::ZERO, 0.0);
    wall_pair(
        t.kernel, params, p, pre, me, b, dr, r2, f, &mut a, &mut d, max_visc,
    );
    *fluid.0 += a;
    *fluid.1 += d;
    let body = p.body[b];
    if params.boundary_at(body) != BoundaryModel::Adami {
        let m = if t.volume_form {
            me.mass * p.rho[b] * me.inv_rho
        } else {
            me.mass
        };
        *boundary.1 += continuity::pair(m, (me.v - p.vel[b]).dot(dr), f);
    }
    if pre
        .boundary_loads
        .get(body as usize)
        .copied()
        .unwrap_or(false)
    {
        *boundary.0 -= a * (me.mass / p.mass[b]);
    }
}

/// What a fluid particle brings to its pairs with boundary particles.
#[derive(Clone, Copy, Debug)]
struct FluidSide {
    r: Vector,
    v: Vector,
    press: Real,
    rho: Real,
    inv_rho: Real,
    mass: Real,
    c0: Real,
    mu: Real,
    volume_form: bool,
}

impl FluidSide {
    #[inline(always)]
    fn of(params: &SphParams, p: &Particles, i: usize) -> Self {
        let ph = &params.phases[p.phase[i] as usize];
        Self {
            r: p.pos[i],
            v: p.vel[i],
            press: p.press[i],
            rho: p.rho[i],
            inv_rho: 1.0 / p.rho[i],
            mass: p.mass[i],
            c0: ph.c0,
            mu: ph.mu,
            volume_form: params.continuity == ContinuityForm::Volume,
        }
    }
}

/// The pair terms of a fluid particle `me` with boundary particle `j` at offset `dr` =
/// r_me − r_j (m), |dr|² = `r2` < the support squared, `f0` the kernel's F at that
/// distance: continuity, pressure and (unless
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
    f0: Real,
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
        let f = if k == 0 { f0 } else { kernel.f(r2.sqrt()) };
        let vdotr = dv.dot(dr);
        *drho += if me.volume_form {
            continuity::pair(m_j * me.rho * inv_rho_j, vdotr, f)
        } else {
            continuity::pair(m_j, vdotr, f)
        };
        let mut scalar =
            pressure_gradient::pair_scalar(me.press.max(0.0), press_j, me.inv_rho, inv_rho_j);
        let mu = artificial_viscosity::mu(h, vdotr, r2, eta2);
        if viscous {
            if params.alpha > 0.0 {
                scalar += artificial_viscosity::pair_scalar(
                    params.alpha,
                    mu,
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
            *max_visc = max_visc.max(mu.abs());
        }
    }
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

    /// The rates summed directly: every particle over all others (O(N²), the minimum image
    /// along x with a period), each pair from both sides, with the same pair terms as
    /// [`compute`]. A reference for the half-stencil blocks' bookkeeping.
    fn direct_rates(
        kernel: &WendlandC2,
        prm: &SphParams,
        p: &Particles,
        pre: PrePass<'_>,
        period: Option<Real>,
    ) -> (Vec<Vector>, Vec<Real>) {
        let n = p.len();
        let (mut acc, mut drho) = (vec![Vector::ZERO; n], vec![0.0; n]);
        let supp2 = kernel.support() * kernel.support();
        let (h, eta2) = (prm.h, prm.eta2());
        let st = prm.surface_tension.as_ref();
        let eps = st::epsilon(h);
        for i in 0..n {
            let mut kappa = 0.0;
            for j in (0..n).filter(|&j| j != i) {
                let mut dr = p.pos[i] - p.pos[j];
                if let Some(l) = period {
                    dr.x -= l * (dr.x / l).round();
                }
                let r2 = dr.length_squared();
                if r2 >= supp2 {
                    continue;
                }
                let f = kernel.f(r2.sqrt());
                let (fi, fj) = (p.kind[i] == Kind::Fluid, p.kind[j] == Kind::Fluid);
                if fi && !fj {
                    let me = FluidSide::of(prm, p, i);
                    let mut v = 0.0;
                    wall_pair(
                        kernel,
                        prm,
                        p,
                        &pre,
                        &me,
                        j,
                        dr,
                        r2,
                        f,
                        &mut acc[i],
                        &mut drho[i],
                        &mut v,
                    );
                } else if !fi && fj {
                    let me = FluidSide::of(prm, p, j);
                    let (mut a, mut d, mut v) = (Vector::ZERO, 0.0, 0.0);
                    wall_pair(
                        kernel, prm, p, &pre, &me, i, -dr, r2, f, &mut a, &mut d, &mut v,
                    );
                    acc[i] -= a * (p.mass[j] / p.mass[i]);
                    let m = if prm.continuity == ContinuityForm::Volume {
                        p.mass[j] * p.rho[i] / p.rho[j]
                    } else {
                        p.mass[j]
                    };
                    drho[i] += continuity::pair(m, (p.vel[i] - p.vel[j]).dot(dr), f);
                } else if fi && fj {
                    let (pi, pj) = (p.phase[i], p.phase[j]);
                    let (phi, phj) = (&prm.phases[pi as usize], &prm.phases[pj as usize]);
                    let (ri, rj) = (1.0 / p.rho[i], 1.0 / p.rho[j]);
                    let dv = p.vel[i] - p.vel[j];
                    let vdotr = dv.dot(dr);
                    let m_j = p.mass[j];
                    let w = if prm.continuity == ContinuityForm::Volume {
                        m_j * p.rho[i] * rj
                    } else {
                        m_j
                    };
                    drho[i] += continuity::pair(w, vdotr, f);
                    let mut s = pressure_gradient::pair_scalar(p.press[i], p.press[j], ri, rj)
                        + interface_pressure::pair_scalar(
                            prm.pair(pi, pj).interface_coef,
                            p.press[i],
                            p.press[j],
                            ri,
                            rj,
                        )
                        + artificial_viscosity::pair_scalar(
                            prm.alpha,
                            artificial_viscosity::mu(h, vdotr, r2, eta2),
                            0.5 * (phi.c0 + phj.c0),
                            0.5 * (p.rho[i] + p.rho[j]),
                        );
                    match prm.laminar {
                        LaminarModel::None => {}
                        LaminarModel::Morris => {
                            acc[i] += dv
                                * laminar_viscosity::morris_scalar(
                                    m_j, phi.mu, phj.mu, ri, rj, r2, f, eta2,
                                )
                        }
                        LaminarModel::Cleary => {
                            s += laminar_viscosity::cleary_scalar(
                                phi.mu, phj.mu, ri, rj, vdotr, r2, eta2,
                            )
                        }
                    }
                    acc[i] -= dr * (m_j * s * f);
                    match st.map(|s| s.model) {
                        Some(SurfaceTensionModel::Morris) => {
                            kappa += st::curvature_pair(pre.unit[i], pre.unit[j], m_j * rj, dr, f)
                        }
                        Some(SurfaceTensionModel::HuAdams) => {
                            let sigma = st.unwrap().sigma;
                            let si = capillary_stress(sigma, pre.normals[i], eps) * (ri * ri);
                            let sj = capillary_stress(sigma, pre.normals[j], eps) * (rj * rj);
                            acc[i] += st::stress_pair(m_j, si, sj, dr, f);
                        }
                        None => {}
                    }
                    if prm.diffusion != DiffusionModel::None && pi == pj {
                        let dhc = prm.delta * h * phi.c0;
                        let mut d = p.rho[j] - p.rho[i];
                        if prm.diffusion == DiffusionModel::Fourtakas {
                            d -= density_diffusion::hydrostatic_difference(
                                phi.eos.rho0,
                                prm.gravity,
                                dr,
                                phi.c0,
                            );
                        }
                        drho[i] += density_diffusion::pair(dhc, d, r2, f, eta2, m_j * rj);
                        if !pre.grad_rho.is_empty() {
                            drho[i] += density_diffusion::antuono_pair(
                                dhc,
                                pre.grad_rho[i],
                                pre.grad_rho[j],
                                dr,
                                f,
                                m_j * rj,
                            );
                        }
                    }
                }
            }
            if p.kind[i] == Kind::Fluid {
                if let Some(s) = st.filter(|s| s.model == SurfaceTensionModel::Morris) {
                    acc[i] +=
                        st::morris_acceleration(s.sigma, 1.0 / p.rho[i], kappa, pre.normals[i]);
                }
                acc[i] += prm.gravity;
            }
        }
        (acc, drho)
    }

    /// The half-stencil blocks give every particle the sum over all its pairs: two phases
    /// over a wall that gathers its load, in several blocks (2,000 particles), with and
    /// without a period, for each model of the viscosity, the diffusion, the continuity
    /// and the surface tension.
    #[test]
    fn each_pair_once_gives_the_direct_sums() {
        use crate::physics::{surface_tension, PairParams, SurfaceTension};
        // The last element: one phase without an interface term, the loop compiled
        // without the terms beyond pressure, viscosity and diffusion (`Terms::plain`).
        let cases = [
            (
                LaminarModel::None,
                DiffusionModel::Fourtakas,
                ContinuityForm::Mass,
                None,
                false,
            ),
            (
                LaminarModel::None,
                DiffusionModel::Fourtakas,
                ContinuityForm::Mass,
                None,
                true,
            ),
            (
                LaminarModel::None,
                DiffusionModel::Molteni,
                ContinuityForm::Volume,
                None,
                true,
            ),
            (
                LaminarModel::Morris,
                DiffusionModel::Molteni,
                ContinuityForm::Volume,
                Some(SurfaceTensionModel::HuAdams),
                false,
            ),
            (
                LaminarModel::Cleary,
                DiffusionModel::Antuono,
                ContinuityForm::Volume,
                Some(SurfaceTensionModel::Morris),
                false,
            ),
        ];
        for periodic in [false, true] {
            for &(laminar, diffusion, continuity, tension, one_phase) in &cases {
                let mut p = blob(40, 0.01, !one_phase);
                for k in 0..44 {
                    p.push(NewParticle {
                        pos: Vector::new((k as Real - 2.0) * 0.01, -0.006),
                        vel: Vector::new(0.3, 0.0),
                        rho: 1000.0,
                        mass: 0.1,
                        phase: 0,
                        kind: Kind::Boundary,
                        body: 0,
                    });
                }
                let mut prm = params(laminar, 0.05);
                prm.gravity = Vector::new(0.0, -9.81);
                prm.diffusion = diffusion;
                prm.delta = 0.1;
                prm.continuity = continuity;
                let c = super::interface_pressure::coefficient(0.05, 1000.0, 800.0);
                let q = PairParams { interface_coef: c };
                prm.pairs = if one_phase {
                    Vec::new()
                } else {
                    vec![PairParams::default(), q, q, PairParams::default()]
                };
                prm.surface_tension = tension.map(|model| SurfaceTension {
                    model,
                    sigma: 5.0,
                    colour: vec![Some(1.0), Some(0.0)],
                });
                let kernel = WendlandC2::new(prm.h);
                let (min, max) = (Vector::new(0.0, -0.05), Vector::new(0.4, 0.45));
                let mut grid = if periodic {
                    CellGrid::new_periodic_x(min, max, kernel.support()).unwrap()
                } else {
                    CellGrid::new(Vector::splat(-0.05), Vector::splat(0.45), kernel.support())
                };
                if periodic {
                    for r in p.pos.iter_mut() {
                        *r = grid.wrap(*r);
                    }
                }
                let perm = grid.sort(&p.pos).to_vec();
                p.reorder(&perm, &mut ParticleScratch::default());
                update_pressure(&mut p, &prm);
                let (mut normals, mut unit, mut grad) = (Vec::new(), Vec::new(), Vec::new());
                if tension.is_some() {
                    surface_tension::colour_normals(&kernel, &prm, &grid, &p, &mut normals);
                    surface_tension::unit_normals(&normals, st::epsilon(prm.h), &mut unit);
                }
                if diffusion == DiffusionModel::Antuono {
                    density_diffusion::renormalised_gradients(&kernel, &grid, &p, &mut grad);
                }
                let pre = PrePass {
                    normals: &normals,
                    unit: &unit,
                    grad_rho: &grad,
                    boundary_loads: &[true],
                    ..Default::default()
                };
                assert!(grid.forward_span() < p.len() / 4, "several blocks");
                assert_eq!(Terms::of(&kernel, &prm, &pre).plain(&pre), one_phase);
                let mut out = Rates::default();
                compute(&kernel, &prm, &grid, &p, pre, &mut out);
                let (acc, drho) = direct_rates(&kernel, &prm, &p, pre, periodic.then_some(0.4));
                let scale_a = acc.iter().map(|a| a.length()).fold(0.0, Real::max);
                let scale_d = drho.iter().map(|d| d.abs()).fold(0.0, Real::max);
                assert!(scale_a > 1.0 && scale_d > 1.0, "forces and rates");
                for i in 0..p.len() {
                    let what =
                        format!("{laminar:?} {diffusion:?} {tension:?} periodic {periodic}: {i}");
                    assert!(
                        (out.acc[i] - acc[i]).length() < 1e-11 * scale_a,
                        "{what}: {} vs {}",
                        out.acc[i],
                        acc[i]
                    );
                    assert!(
                        (out.drho[i] - drho[i]).abs() < 1e-11 * scale_d,
                        "{what}: {} vs {}",
                        out.drho[i],
                        drho[i]
                    );
                }
            }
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
