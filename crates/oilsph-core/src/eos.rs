//! Tait equation of state (Batchelor 1967; Monaghan 1994; the paper's equation 19).
//!
//! P = B [(ρ/ρ0)^γ − 1],  B = ρ0 c0² / γ
//!
//! P pressure (Pa), ρ density (kg/m³), ρ0 reference density (kg/m³), c0 reference speed of
//! sound (m/s), γ polytropic index (7 for water and oil), B stiffness (Pa). The local sound
//! speed is c = c0 (ρ/ρ0)^((γ−1)/2).

use crate::math::Real;

/// Tait equation of state of one phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tait {
    /// Reference density ρ0 (kg/m³).
    pub rho0: Real,
    /// Stiffness B (Pa).
    pub b: Real,
    /// Polytropic index γ.
    pub gamma: Real,
}

impl Tait {
    /// From ρ0, the reference sound speed c0 (m/s) and γ.
    pub fn from_sound_speed(rho0: Real, c0: Real, gamma: Real) -> Self {
        Self {
            rho0,
            b: rho0 * c0 * c0 / gamma,
            gamma,
        }
    }

    /// From ρ0, B (Pa) and γ.
    pub fn from_stiffness(rho0: Real, b: Real, gamma: Real) -> Self {
        Self { rho0, b, gamma }
    }

    /// Reference sound speed c0 = √(γ B / ρ0) (m/s).
    pub fn c0(&self) -> Real {
        (self.gamma * self.b / self.rho0).sqrt()
    }

    /// Pressure P(ρ) (Pa).
    #[inline]
    pub fn pressure(&self, rho: Real) -> Real {
        let ratio = rho / self.rho0;
        // γ = 7 is the common case; powi is much cheaper than powf.
        let pow = if self.gamma == 7.0 {
            let r2 = ratio * ratio;
            r2 * r2 * r2 * ratio
        } else {
            ratio.powf(self.gamma)
        };
        self.b * (pow - 1.0)
    }

    /// Density ρ(P) (kg/m³), the inverse of [`Tait::pressure`].
    #[inline]
    pub fn density(&self, p: Real) -> Real {
        self.rho0 * (1.0 + p / self.b).powf(1.0 / self.gamma)
    }

    /// Local sound speed c(ρ) = c0 (ρ/ρ0)^((γ−1)/2) (m/s).
    #[inline]
    pub fn sound_speed(&self, rho: Real) -> Real {
        let ratio = rho / self.rho0;
        // γ = 7, the common case: (ρ/ρ0)³; powf here was 3% of a dam-break step.
        let pow = if self.gamma == 7.0 {
            ratio * ratio * ratio
        } else {
            ratio.powf(0.5 * (self.gamma - 1.0))
        };
        self.c0() * pow
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let eos = Tait::from_sound_speed(1000.0, 40.0, 7.0);
        for p in [-1e4, 0.0, 1.0, 1234.5, 2.0e5] {
            let rho = eos.density(p);
            assert!((eos.pressure(rho) - p).abs() < 1e-9 * (1.0 + p.abs()));
        }
        let eos = Tait::from_stiffness(800.0, 280285.7, 1.4);
        for rho in [790.0, 800.0, 815.0] {
            assert!((eos.density(eos.pressure(rho)) - rho).abs() < 1e-10);
        }
    }

    #[test]
    fn stiffness_and_sound_speed() {
        let eos = Tait::from_sound_speed(1000.0, 50.0, 7.0);
        assert!((eos.b - 1000.0 * 2500.0 / 7.0).abs() < 1e-9);
        assert!((eos.c0() - 50.0).abs() < 1e-12);
        assert_eq!(eos.pressure(1000.0), 0.0);
        // dP/dρ = c² at ρ0.
        let e = 1e-4;
        let dpdrho = (eos.pressure(1000.0 + e) - eos.pressure(1000.0 - e)) / (2.0 * e);
        assert!((dpdrho - 2500.0).abs() < 1e-4);
        assert!((eos.sound_speed(1000.0) - 50.0).abs() < 1e-12);
    }
}
