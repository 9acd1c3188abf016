//! Dynamic boundary particles (Crespo, Gómez-Gesteira & Dalrymple 2007).
//!
//! Wall particles obey the same continuity equation and equation of state as the fluid,
//! dρ_b/dt = Σ_j m_j (v_b − v_j) · ∇_b W_bj over fluid neighbours j, but their positions and
//! velocities are prescribed (fixed walls, pistons, booms). A fluid particle approaching a
//! wall compresses the wall particles, whose pressure then pushes it back through the
//! ordinary pressure term. As in DualSPHysics, the density of a boundary particle is not
//! allowed below its reference density ρ0: a wall never pulls fluid towards itself.

use crate::math::Real;

/// The density floor of a boundary particle (kg/m³): max(ρ, ρ0).
#[inline(always)]
pub fn clamp_density(rho: Real, rho0: Real) -> Real {
    rho.max(rho0)
}
