//! Monaghan artificial viscosity (Monaghan 1992; SPHysics2D's default):
//!
//! Π_ij = −α c̄_ij μ_ij / ρ̄_ij  if v_ij · r_ij < 0, else 0,
//! μ_ij = h (v_ij · r_ij)/(r_ij² + η²),  c̄ = (c_i + c_j)/2,  ρ̄ = (ρ_i + ρ_j)/2,  η² = 0.01 h²,
//!
//! added to the pressure factor of the momentum equation: (dv_i/dt) = −Σ m_j Π_ij ∇_i W_ij.
//! α dimensionless (0.01–0.1), c sound speed (m/s), h smoothing length (m).

use crate::math::Real;

/// μ_ij = h (v_ij · r_ij)/(r_ij² + η²) (m/s); |μ_ij| is also the pair's bound on the time
/// step, so the pair computes it once for both.
#[inline(always)]
pub fn mu(h: Real, vdotr: Real, r2: Real, eta2: Real) -> Real {
    h * vdotr / (r2 + eta2)
}

/// Π_ij (m⁵/(kg s²)) for one pair from its μ_ij ([`mu`]); zero for separating particles
/// (μ_ij ≥ 0). Without a branch: min(μ_ij, 0) gives the same bits as a branch on the sign
/// of v_ij · r_ij, which a disordered flow makes unpredictable (the branch cost 6% of the
/// dam break's time; docs/performance.md).
#[inline(always)]
pub fn pair_scalar(alpha: Real, mu: Real, c_mean: Real, rho_mean: Real) -> Real {
    -alpha * c_mean * mu.min(0.0) / rho_mean
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An approaching pair against the formula worked by hand: α = 0.1, h = 0.02 m,
    /// v_ij · r_ij = −0.004 m²/s, r² = 4e-4 m², η² = 4e-6 m², c̄ = 30 m/s, ρ̄ = 1000 kg/m³:
    /// μ = 0.02 × (−0.004)/(4.04e-4) = −0.19802 m/s, Π = −0.1 × 30 × μ/1000 = 5.9406e-4.
    #[test]
    fn an_approaching_pair_is_monaghans_viscosity() {
        let pi = pair_scalar(0.1, mu(0.02, -0.004, 4e-4, 4e-6), 30.0, 1000.0);
        let expected = 0.1 * 30.0 * (0.02 * 0.004 / 4.04e-4) / 1000.0;
        assert!((pi - expected).abs() < 1e-15, "{pi} vs {expected}");
        assert!((pi - 5.9406e-4).abs() < 1e-8);
        // Linear in α and c̄, inversely in ρ̄.
        let doubled = pair_scalar(0.2, mu(0.02, -0.004, 4e-4, 4e-6), 30.0, 1000.0);
        assert!((doubled - 2.0 * pi).abs() < 1e-15);
        let denser = pair_scalar(0.1, mu(0.02, -0.004, 4e-4, 4e-6), 30.0, 2000.0);
        assert!((denser - 0.5 * pi).abs() < 1e-15);
    }

    /// Separating pairs (and pairs moving side by side) feel nothing, and adding their Π
    /// to a sum leaves the sum exactly as it was.
    #[test]
    fn a_separating_pair_adds_nothing() {
        for vdotr in [0.0, 1e-12, 0.004, 5.0] {
            let pi = pair_scalar(0.1, mu(0.02, vdotr, 4e-4, 4e-6), 30.0, 1000.0);
            assert_eq!(pi, 0.0, "v.r = {vdotr}");
            for sum in [0.0, 1.5, -2.25e-7] {
                assert_eq!((sum + pi).to_bits(), (sum as Real).to_bits());
            }
        }
    }
}
