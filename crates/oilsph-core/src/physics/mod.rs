//! The physics of weakly compressible SPH, one module per term.
//!
//! Each module opens with its equation and citation and provides the pair contribution as
//! a small inline function; [`rates`] fuses all of them into one read-only neighbour loop.

pub mod artificial_viscosity;
pub mod continuity;
pub mod density_diffusion;
pub mod dynamic_boundary;
pub mod laminar_viscosity;
pub mod pressure_gradient;
pub mod rates;
pub mod shepard;

use crate::eos::Tait;
use crate::math::{Real, Vector};
use serde::{Deserialize, Serialize};

/// Laminar (physical) viscosity model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LaminarModel {
    /// No laminar viscosity.
    #[default]
    None,
    /// Morris et al. (1997) laminar viscosity with the arithmetic mean μ_i + μ_j.
    Morris,
    /// Cleary (1998) / Monaghan & Rafiee (2013) multi-viscosity with the harmonic mean.
    Cleary,
}

/// Density diffusion model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DiffusionModel {
    /// No density diffusion.
    #[default]
    None,
    /// δ-SPH of Molteni & Colagrossi (2009).
    Molteni,
    /// Molteni–Colagrossi with the hydrostatic correction of Fourtakas et al. (2019).
    Fourtakas,
}

/// Physical constants of one phase.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseParams {
    /// Name as given in the case file.
    pub name: String,
    /// Equation of state.
    pub eos: Tait,
    /// Reference sound speed c0 (m/s).
    pub c0: Real,
    /// Dynamic viscosity μ (Pa·s).
    pub mu: Real,
}

/// Everything the rate computation needs besides the particles.
#[derive(Clone, Debug)]
pub struct SphParams {
    /// Smoothing length h (m).
    pub h: Real,
    /// Initial particle spacing (m).
    pub dx: Real,
    /// Gravity g (m/s²).
    pub gravity: Vector,
    /// Monaghan artificial viscosity coefficient α (0 disables it).
    pub alpha: Real,
    /// Laminar viscosity model.
    pub laminar: LaminarModel,
    /// Density diffusion model.
    pub diffusion: DiffusionModel,
    /// Density diffusion coefficient δ.
    pub delta: Real,
    /// Apply the Shepard filter every this many steps (0: never).
    pub shepard_every: u32,
    /// Phase table.
    pub phases: Vec<PhaseParams>,
}

impl SphParams {
    /// The regularisation η² = 0.01 h² (m²) used in viscous and diffusive terms.
    #[inline]
    pub fn eta2(&self) -> Real {
        0.01 * self.h * self.h
    }
}
