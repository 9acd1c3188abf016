//! Particle storage as a struct of arrays.
//!
//! Every per-particle quantity is one `Vec`, all of the same length. The list of fields is
//! written once, in [`particle_fields!`]: it generates the struct, the scratch buffers, the
//! reordering routine used by the neighbour search (particles are sorted by cell every
//! stage) and the length check, so a new field cannot be forgotten in any of them.

use crate::math::{Real, Vector};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What a particle is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(u8)]
pub enum Kind {
    /// Fluid particle: moves with the flow.
    #[default]
    Fluid = 0,
    /// Boundary particle of a body (a wall, the paddle, a boom, …): it moves as its body
    /// does (see [`crate::bodies`]); its pressure comes from the boundary model.
    Boundary = 1,
}

impl Kind {
    /// True for boundary particles.
    #[inline]
    pub fn is_boundary(self) -> bool {
        self != Kind::Fluid
    }
}

/// The `body` of a fluid particle, which belongs to none.
pub const NO_BODY: u16 = u16::MAX;

/// The `thin` of a particle that is not in a thin part of a body.
pub const NO_THIN: u16 = u16::MAX;

macro_rules! particle_fields {
    ($($(#[doc = $doc:literal])* $name:ident : $ty:ty,)*) => {
        /// All particles of a simulation, one array per quantity (SI units).
        #[derive(Clone, Debug, Default, Serialize, Deserialize)]
        pub struct Particles {
            $($(#[doc = $doc])* pub $name: Vec<$ty>,)*
        }

        impl Particles {
            /// Reorders every field so that new index `k` holds old particle `perm[k]`. The
            /// fields are reordered one after the other through one spare array per element
            /// type ([`ParticleScratch`]): the reordered copy is written into the spare and
            /// swapped in, and the old array becomes the spare for the next field of its type.
            pub fn reorder(&mut self, perm: &[u32], scratch: &mut ParticleScratch) {
                $(
                    let spare: &mut Vec<$ty> = ScratchOf::<$ty>::spare(scratch);
                    spare.clear();
                    let src = &self.$name;
                    spare.par_extend(perm.par_iter().map(|&k| src[k as usize]));
                    std::mem::swap(&mut self.$name, spare);
                )*
            }

            /// Checks that every field has the length of `pos`.
            pub fn lengths_consistent(&self) -> bool {
                let n = self.pos.len();
                true $(&& self.$name.len() == n)*
            }

            /// Reserves room for `extra` more particles in every field.
            pub fn reserve(&mut self, extra: usize) {
                $(self.$name.reserve(extra);)*
            }

            /// Gives back the room reserved beyond the particles in every field.
            pub fn shrink_to_fit(&mut self) {
                $(self.$name.shrink_to_fit();)*
            }
        }
    };
}

/// Reusable arrays to reorder [`Particles`] without allocating: one spare array per element
/// type, not per field, so that reordering costs the largest element (16 bytes per particle
/// in 2D) rather than a second copy of every field (~120 bytes).
#[derive(Clone, Debug, Default)]
pub struct ParticleScratch {
    vector: Vec<Vector>,
    real: Vec<Real>,
    byte: Vec<u8>,
    kind: Vec<Kind>,
    short: Vec<u16>,
    word: Vec<u32>,
}

/// The spare array of [`ParticleScratch`] for elements of type `T`.
trait ScratchOf<T> {
    fn spare(&mut self) -> &mut Vec<T>;
}

macro_rules! scratch_of {
    ($($ty:ty => $field:ident),*) => {$(
        impl ScratchOf<$ty> for ParticleScratch {
            #[inline]
            fn spare(&mut self) -> &mut Vec<$ty> {
                &mut self.$field
            }
        }
    )*};
}

scratch_of!(Vector => vector, Real => real, u8 => byte, Kind => kind, u16 => short, u32 => word);

particle_fields! {
    /// Position r (m).
    pos: Vector,
    /// Velocity v (m/s).
    vel: Vector,
    /// Density ρ (kg/m³).
    rho: Real,
    /// Pressure P (Pa), always EOS(ρ).
    press: Real,
    /// Mass m (kg; kg/m in 2D).
    mass: Real,
    /// Phase index into the case's phase table.
    phase: u8,
    /// Particle kind.
    kind: Kind,
    /// Body: the index of the particle's body in the body table ([`NO_BODY`] for fluid).
    body: u16,
    /// Thin part: the index of the thin plate of a body the particle belongs to, in the
    /// table of thin parts ([`NO_THIN`] for every other particle).
    thin: u16,
    /// Stable identifier, the index at creation.
    id: u32,
    /// Initial position (m), the reference for prescribed motions.
    home: Vector,
    /// Integrator state: position at the start of the step rⁿ (m), for every scheme.
    pos_n: Vector,
    /// Integrator state: velocity vⁿ (predictor–corrector, symplectic) or vⁿ⁻¹ (Verlet) (m/s).
    vel_n: Vector,
    /// Integrator state: density ρⁿ or ρⁿ⁻¹ (kg/m³).
    rho_n: Real,
}

/// Everything needed to add one particle.
#[derive(Clone, Copy, Debug)]
pub struct NewParticle {
    /// Position (m).
    pub pos: Vector,
    /// Velocity (m/s).
    pub vel: Vector,
    /// Density (kg/m³).
    pub rho: Real,
    /// Mass (kg).
    pub mass: Real,
    /// Phase index.
    pub phase: u8,
    /// Kind.
    pub kind: Kind,
    /// Body index ([`NO_BODY`] for fluid).
    pub body: u16,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Appends one particle; pressure is set to 0 (call the EOS afterwards), the id is the
    /// current count.
    pub fn push(&mut self, p: NewParticle) {
        let id = self.len() as u32;
        self.pos.push(p.pos);
        self.vel.push(p.vel);
        self.rho.push(p.rho);
        self.press.push(0.0);
        self.mass.push(p.mass);
        self.phase.push(p.phase);
        self.kind.push(p.kind);
        self.body.push(p.body);
        self.thin.push(NO_THIN);
        self.id.push(id);
        self.home.push(p.pos);
        self.pos_n.push(p.pos);
        self.vel_n.push(p.vel);
        self.rho_n.push(p.rho);
    }

    /// Number of particles of each kind, indexed by `Kind as usize`.
    pub fn count_kinds(&self) -> [usize; 2] {
        let mut c = [0; 2];
        for k in &self.kind {
            c[*k as usize] += 1;
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reorder_moves_every_field() {
        let mut p = Particles::default();
        for i in 0..5 {
            p.push(NewParticle {
                pos: Vector::splat(i as Real),
                vel: Vector::splat(-(i as Real)),
                rho: 1000.0 + i as Real,
                mass: 1.0,
                phase: i as u8,
                kind: if i % 2 == 0 {
                    Kind::Fluid
                } else {
                    Kind::Boundary
                },
                body: i as u16,
            });
        }
        let perm = [4u32, 2, 0, 1, 3];
        let mut s = ParticleScratch::default();
        p.reorder(&perm, &mut s);
        assert!(p.lengths_consistent());
        for (k, &old) in perm.iter().enumerate() {
            assert_eq!(p.id[k], old);
            assert_eq!(p.pos[k].x, old as Real);
            assert_eq!(p.vel_n[k].x, -(old as Real));
            assert_eq!(p.rho_n[k], 1000.0 + old as Real);
            assert_eq!(p.phase[k], old as u8);
            assert_eq!(p.body[k], old as u16);
        }
        assert_eq!(p.count_kinds(), [3, 2]);
    }
}
