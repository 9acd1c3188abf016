//! Monaghan artificial viscosity (Monaghan 1992; SPHysics2D's default):
//!
//! Π_ij = −α c̄_ij μ_ij / ρ̄_ij  if v_ij · r_ij < 0, else 0,
//! μ_ij = h (v_ij · r_ij)/(r_ij² + η²),  c̄ = (c_i + c_j)/2,  ρ̄ = (ρ_i + ρ_j)/2,  η² = 0.01 h²,
//!
//! added to the pressure factor of the momentum equation: (dv_i/dt) = −Σ m_j Π_ij ∇_i W_ij.
//! α dimensionless (0.01–0.1), c sound speed (m/s), h smoothing length (m).

use crate::math::Real;

/// Π_ij (m⁵/(kg s²)) for one pair; zero for separating particles.
#[inline(always)]
pub fn pair_scalar(
    alpha: Real,
    h: Real,
    vdotr: Real,
    r2: Real,
    eta2: Real,
    c_mean: Real,
    rho_mean: Real,
) -> Real {
    if vdotr < 0.0 {
        let mu = h * vdotr / (r2 + eta2);
        -alpha * c_mean * mu / rho_mean
    } else {
        0.0
    }
}
