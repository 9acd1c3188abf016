//! Pressure gradient of the momentum equation (the paper's equation 6; Monaghan 1992):
//!
//! (dv_i/dt)_P = −Σ_j m_j (P_i + P_j)/(ρ_i ρ_j) ∇_i W_ij
//!
//! P pressure (Pa), ρ density (kg/m³), m mass (kg). The pair factor is symmetric in i and j
//! and ∇_i W_ij antisymmetric, so m_i a_i + m_j a_j = 0 pair by pair: linear momentum is
//! conserved to rounding. (The paper prints "P_i + P_i", a typo.)

use crate::math::Real;

/// The scalar (P_i + P_j)/(ρ_i ρ_j) (m⁵/(kg s²)), given 1/ρ_i and 1/ρ_j.
#[inline(always)]
pub fn pair_scalar(p_i: Real, p_j: Real, inv_rho_i: Real, inv_rho_j: Real) -> Real {
    (p_i + p_j) * inv_rho_i * inv_rho_j
}
