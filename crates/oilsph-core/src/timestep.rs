//! Variable time step (Monaghan & Kos 1999, as in SPHysics and DualSPHysics):
//!
//! Δt_f  = min_i √(h / |a_i|)                               (force condition)
//! Δt_cv = h / (max_i c_i + max_ij |h v_ij · r_ij/(r_ij² + η²)|)  (CFL and viscous)
//! Δt_ν  = 0.125 h² / ν_max                                  (laminar viscosity, Morris 1997)
//! Δt    = min(C (Δt_f, Δt_cv), Δt_ν), C the CFL number (≈ 0.1–0.3)
//!
//! h smoothing length (m), a acceleration (m/s²), c sound speed (m/s), ν kinematic
//! viscosity (m²/s).

use crate::math::Real;
use crate::physics::rates::RateInfo;

/// The individual conditions, before the CFL number is applied.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtConditions {
    /// Force condition Δt_f (s).
    pub force: Real,
    /// Sound-speed and viscous condition Δt_cv (s).
    pub sound: Real,
    /// Laminar viscous diffusion condition Δt_ν (s); infinite without laminar viscosity.
    pub viscous: Real,
}

impl DtConditions {
    /// Evaluates the conditions for smoothing length `h` (m) and the largest kinematic
    /// viscosity `nu_max` (m²/s; 0 if none).
    pub fn new(h: Real, info: &RateInfo, nu_max: Real) -> Self {
        let force = if info.max_acc > 0.0 {
            (h / info.max_acc).sqrt()
        } else {
            Real::INFINITY
        };
        let sound = h / (info.max_sound + info.max_visc);
        let viscous = if nu_max > 0.0 {
            0.125 * h * h / nu_max
        } else {
            Real::INFINITY
        };
        Self {
            force,
            sound,
            viscous,
        }
    }

    /// Δt = min(cfl · min(Δt_f, Δt_cv), Δt_ν) (s).
    pub fn dt(&self, cfl: Real) -> Real {
        (cfl * self.force.min(self.sound)).min(self.viscous)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conditions() {
        let info = RateInfo {
            max_acc: 9.81,
            max_visc: 1.0,
            max_sound: 39.0,
        };
        let c = DtConditions::new(0.01, &info, 0.0);
        assert!((c.force - (0.01f64 / 9.81).sqrt()).abs() < 1e-15);
        assert!((c.sound - 0.01 / 40.0).abs() < 1e-15);
        assert_eq!(c.viscous, Real::INFINITY);
        assert!((c.dt(0.2) - 0.2 * 0.01 / 40.0).abs() < 1e-15);
        let c = DtConditions::new(0.01, &info, 1.0);
        assert!((c.viscous - 0.125e-4).abs() < 1e-18);
        assert!((c.dt(0.2) - 0.125e-4).abs() < 1e-18);
        // The force condition governs when accelerations are huge.
        let info = RateInfo {
            max_acc: 1e8,
            ..info
        };
        let c = DtConditions::new(0.01, &info, 0.0);
        assert!((c.dt(0.2) - 0.2 * 1e-5).abs() < 1e-15);
    }
}
