//! Monaghan artificial viscosity (Monaghan 1992; SPHysics2D's default):
//!
//! Π_ij = −α c̄_ij μ_ij / ρ̄_ij  if v_ij · r_ij < 0, else 0,
//! μ_ij = h (v_ij · r_ij)/(r_ij² + η²),  c̄ = (c_i + c_j)/2,  ρ̄ = (ρ_i + ρ_j)/2,  η² = 0.01 h²,
//!
//! added to the pressure factor of the momentum equation: (dv_i/dt) = −Σ m_j Π_ij ∇_i W_ij.
//! α dimensionless (0.01–0.1), c sound speed (m/s), h smoothing length (m).

use crate::math::Real;

/// Π_ij (m⁵/(kg s²)) for one pair; zero for separating particles. (A form without the
/// branch, μ_ij from min(v_ij · r_ij, 0), gives the same bits and was 2–14% slower on the
/// dam break: the two divisions then run for every pair.)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// An approaching pair against the formula worked by hand: α = 0.1, h = 0.02 m,
    /// v_ij · r_ij = −0.004 m²/s, r² = 4e-4 m², η² = 4e-6 m², c̄ = 30 m/s, ρ̄ = 1000 kg/m³:
    /// μ = 0.02 × (−0.004)/(4.04e-4) = −0.19802 m/s, Π = −0.1 × 30 × μ/1000 = 5.9406e-4.
    #[test]
    fn an_approaching_pair_is_monaghans_viscosity() {
        let pi = pair_scalar(0.1, 0.02, -0.004, 4e-4, 4e-6, 30.0, 1000.0);
        let expected = 0.1 * 30.0 * (0.02 * 0.004 / 4.04e-4) / 1000.0;
        assert!((pi - expected).abs() < 1e-15, "{pi} vs {expected}");
        assert!((pi - 5.9406e-4).abs() < 1e-8);
        // Linear in α and c̄, inversely in ρ̄.
        let doubled = pair_scalar(0.2, 0.02, -0.004, 4e-4, 4e-6, 30.0, 1000.0);
        assert!((doubled - 2.0 * pi).abs() < 1e-15);
        let denser = pair_scalar(0.1, 0.02, -0.004, 4e-4, 4e-6, 30.0, 2000.0);
        assert!((denser - 0.5 * pi).abs() < 1e-15);
    }

    /// Separating pairs (and pairs moving side by side) feel nothing, and adding their Π
    /// to a sum leaves the sum exactly as it was.
    #[test]
    fn a_separating_pair_adds_nothing() {
        for vdotr in [0.0, 1e-12, 0.004, 5.0] {
            let pi = pair_scalar(0.1, 0.02, vdotr, 4e-4, 4e-6, 30.0, 1000.0);
            assert_eq!(pi, 0.0, "v.r = {vdotr}");
            for sum in [0.0, 1.5, -2.25e-7] {
                assert_eq!((sum + pi).to_bits(), (sum as Real).to_bits());
            }
        }
    }
}
