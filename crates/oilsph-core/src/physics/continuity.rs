//! Continuity equation (the paper's equation 5; Monaghan 1992):
//!
//! dρ_i/dt = Σ_j m_j (v_i − v_j) · ∇_i W_ij
//!
//! ρ density (kg/m³), m mass (kg), v velocity (m/s), ∇_i W_ij kernel gradient (1/m^(D+1)).
//! With ∇_i W_ij = r_ij F(r_ij): the pair term is m_j (v_ij · r_ij) F.

use crate::math::Real;

/// Pair contribution m_j (v_ij · r_ij) F(r) to dρ_i/dt (kg/m³/s).
#[inline(always)]
pub fn pair(m_j: Real, vdotr: Real, f: Real) -> Real {
    m_j * vdotr * f
}
