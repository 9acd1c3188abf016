//! Damping zones: wave absorption by relaxing fluid velocities towards zero.
//!
//! After every time step, in each zone,
//!
//! v_i ← v_i · max(0, 1 − β Δt s(ξ_i)),  ξ_i = clamp((x_i − x_from)/(x_to − x_from), 0, 1),
//! s(ξ) = ξ² (3 − 2ξ),
//!
//! with β the strength (1/s), Δt the step just taken (s) and s a smooth (C¹) ramp from 0 at
//! `from` to 1 at `to`, staying 1 beyond `to`. At full strength a velocity decays as
//! e^(−βt); the gradual ramp keeps the zone itself from reflecting the waves it absorbs.
//! This is the damping zone of DualSPHysics (Altomare et al. 2017, Coastal Eng. 127,
//! 37–54; there with a quadratic ramp and `redumax` = β = 10 s⁻¹ by default). Only fluid
//! particles are damped; the integrator's saved velocity (Verlet's vⁿ⁻¹) is scaled by the
//! same factor so that the leapfrog sequence keeps the damped value. Each particle is
//! treated on its own, so the result does not depend on the thread count.
//!
//! A zone of one to two wavelengths with β ≈ 10 s⁻¹ absorbs most of a wave; a shorter
//! zone or a much larger β reflects more.

use crate::math::Real;
use crate::particles::{Kind, Particles};
use rayon::prelude::*;

/// One damping zone along x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampingZone {
    /// x (m) where the ramp starts (s = 0).
    pub from: Real,
    /// x (m) where it reaches 1 (and stays 1 beyond).
    pub to: Real,
    /// Strength β (1/s).
    pub strength: Real,
}

impl DampingZone {
    /// The ramp s(x) ∈ [0, 1].
    pub fn ramp(&self, x: Real) -> Real {
        let xi = ((x - self.from) / (self.to - self.from)).clamp(0.0, 1.0);
        xi * xi * (3.0 - 2.0 * xi)
    }

    /// The velocity factor for a step of `dt` (s) at `x` (m).
    pub fn factor(&self, x: Real, dt: Real) -> Real {
        (1.0 - self.strength * dt * self.ramp(x)).max(0.0)
    }
}

/// Applies every zone of `zones` to the fluid particles of `p` after a step of `dt` (s).
pub fn apply(zones: &[DampingZone], p: &mut Particles, dt: Real) {
    if zones.is_empty() {
        return;
    }
    let Particles {
        pos,
        vel,
        vel_n,
        kind,
        ..
    } = p;
    vel.par_iter_mut()
        .zip(vel_n.par_iter_mut())
        .zip(pos.par_iter())
        .zip(kind.par_iter())
        .with_min_len(1024)
        .for_each(|(((v, v_n), r), &k)| {
            if k != Kind::Fluid {
                return;
            }
            let f: Real = zones.iter().map(|z| z.factor(r.x, dt)).product();
            if f != 1.0 {
                *v *= f;
                *v_n *= f;
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vector;
    use crate::particles::NewParticle;

    #[test]
    fn ramp_is_smooth_zero_before_one_after() {
        let z = DampingZone {
            from: 10.0,
            to: 12.0,
            strength: 10.0,
        };
        assert_eq!(z.ramp(9.0), 0.0);
        assert_eq!(z.ramp(10.0), 0.0);
        assert!((z.ramp(11.0) - 0.5).abs() < 1e-15);
        assert_eq!(z.ramp(12.0), 1.0);
        assert_eq!(z.ramp(20.0), 1.0);
        // Zero slope at both ends (C¹ joins).
        let e = 1e-6;
        assert!(z.ramp(10.0 + e) < 1e-11);
        assert!(1.0 - z.ramp(12.0 - e) < 1e-11);
        // Monotone.
        let mut last = 0.0;
        for k in 0..=100 {
            let s = z.ramp(10.0 + 0.02 * k as Real);
            assert!(s >= last);
            last = s;
        }
        // A zone facing −x.
        let left = DampingZone {
            from: 1.0,
            to: 0.0,
            strength: 5.0,
        };
        assert_eq!(left.ramp(-1.0), 1.0);
        assert_eq!(left.ramp(2.0), 0.0);
        assert!((left.factor(-1.0, 0.01) - 0.95).abs() < 1e-15);
        // Never reverses a velocity.
        assert_eq!(z.factor(15.0, 1.0), 0.0);
    }

    #[test]
    fn only_fluid_in_the_zone_is_damped() {
        let mut p = Particles::default();
        for (x, kind) in [
            (5.0, Kind::Fluid),
            (13.0, Kind::Fluid),
            (13.0, Kind::Boundary),
        ] {
            p.push(NewParticle {
                pos: Vector::new(x, 0.1),
                vel: Vector::new(1.0, -2.0),
                rho: 1000.0,
                mass: 1.0,
                phase: 0,
                kind,
                body: 0,
            });
        }
        let z = DampingZone {
            from: 10.0,
            to: 12.0,
            strength: 10.0,
        };
        apply(&[z], &mut p, 0.01);
        assert_eq!(p.vel[0], Vector::new(1.0, -2.0));
        assert!((p.vel[1] - Vector::new(0.9, -1.8)).length() < 1e-15);
        assert!((p.vel_n[1] - Vector::new(0.9, -1.8)).length() < 1e-15);
        assert_eq!(p.vel[2], Vector::new(1.0, -2.0));
    }
}
