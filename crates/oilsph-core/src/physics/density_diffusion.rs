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

use crate::math::{Real, Vector};

/// Hydrostatic density difference ρ^H_ji = ρ0 g · (r_j − r_i)/c0² (kg/m³), from r_ij = r_i − r_j.
#[inline(always)]
pub fn hydrostatic_difference(rho0: Real, gravity: Vector, r_ij: Vector, c0: Real) -> Real {
    -rho0 * gravity.dot(r_ij) / (c0 * c0)
}

/// Pair contribution to dρ_i/dt (kg/m³/s) for a density difference Δρ = ρ_j − ρ_i (corrected).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair(delta_h_c0: Real, drho_ji: Real, r2: Real, f: Real, eta2: Real, vol_j: Real) -> Real {
    -2.0 * delta_h_c0 * drho_ji * r2 * f / (r2 + eta2) * vol_j
}
