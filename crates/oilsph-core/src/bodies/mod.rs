//! Bodies: walls, the paddle and booms are one concept.
//!
//! A body owns boundary particles (those whose `body` is its index in the table), a
//! reference point, a [`Motion`] and a [`Load`]. Its particles' positions and velocities
//! follow the motion ([`Bodies::apply`], called by the integrator after every update of the
//! state, with the time of that state); their pressure comes from the boundary model
//! (dynamic boundary particles or Adami walls). A fixed wall is a body that never moves.
//!
//! **Loads.** The force and moment that the fluid exerts on body k are the sums over its
//! particles b of the pair forces of their fluid neighbours j, the same pair terms that
//! push the fluid (pressure and, unless the body is free-slip, viscosity):
//!
//! F_k = Σ_{b∈k} m_b a_b,  a_b = −Σ_j m_j [(P_b + P_j)/(ρ_b ρ_j) + Π_bj] ∇_b W_bj [+ laminar],
//! M_k = Σ_{b∈k} (r_b − c_k) × m_b a_b,
//!
//! so that F_k is exactly minus the force the body exerts on the fluid (Newton's third law
//! holds pair by pair). c_k is the body's current reference point; F in N/m and M in N·m/m
//! in 2D (per unit width), gravity on the body not included. The sums run sequentially in
//! storage order, so they do not depend on the thread count.
//!
//! **Thin parts.** A plate thinner than twice the kernel support (a boom's skirt) has fluid
//! on both sides within one support of each other and of its particles. Each thin part is
//! kept as its mid-line: fluid pairs whose line crosses it do not interact (the plate hides
//! them from each other), and with Adami walls each of its particles takes one pressure
//! from the fluid on each side, which the fluid on that side then sees.
//!
//! A plate one particle row thick cannot fill the kernel support of the fluid on either
//! side, and the Wendland kernel's gradient vanishes at r = 0, so a fast fluid particle
//! can squeeze through its row; at the foot of such a plate standing on a wall, fluid
//! pressed into the corner was drawn through the wall. Walls and thin plates are
//! therefore also kept impermeable by a constraint ([`Bodies::keep_fluid_out`], after every
//! update of the state): a fluid particle whose step crossed a wall polyline goes back to
//! where the step started, and one found inside a thin plate is put back dx/2 outside the
//! face it came through (the one its position at the start of the step lies beyond), where
//! the lattice puts the fluid next to a wall; either loses its velocity into the wall. The
//! corrections are counted per body and per plate (`run.json`), so that a run says how
//! often the SPH boundary alone would not have held.
//!
//! A thin plate's particles take their pressure from the fluid on each side with Adami
//! walls, and evolve their own density (one for both sides) with dynamic boundaries. The
//! pressure force needs boundary particles through the whole kernel support: so the fluid
//! on each side of a thin plate also sees the plate's rows continued behind the row
//! farthest from it by virtual rows dx apart, with that row's pressure, density and
//! velocity, up to as many rows as a wall has, wherever the plate hides them from it (not
//! beyond its ends). From either side the plate then pushes as a full wall. The loads
//! include the virtual rows.
//!
//! The body state (pose and rates of its reference point) is stored with the body, so that
//! bodies moved by the fluid ([`free`]: a free body's reference point is its centre of
//! mass) are advanced by the integrator and held in checkpoints, with their mooring lines
//! ([`mooring`]).

pub mod free;
pub mod joint;
pub mod mooring;
pub mod motion;

pub use free::{Dof, Free, MassProperties, Memory, Stage, Trim};
pub use joint::Joint;
pub use mooring::{LineModel, Mooring};
pub use motion::{AccelField, Motion, Path, Pose, Prescribed, Twist};

use crate::math::{Real, Vector};
use crate::particles::{Kind, Particles};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What kind of geometry a body was built from (for summaries and drawings).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyKind {
    /// A wall polyline with layers of particles on one side.
    Wall,
    /// A solid shape filled with particles to the kernel support, wet on every side.
    Solid,
}

/// The pose and rates of a body's reference point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BodyState {
    /// Position of the reference point (m).
    pub position: Vector,
    /// Angle from the rest pose (rad, counter-clockwise).
    pub angle: Real,
    /// Velocity of the reference point (m/s).
    pub velocity: Vector,
    /// Angular velocity (rad/s).
    pub omega: Real,
}

/// The force and moment of the fluid on a body.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Load {
    /// Force (N; N/m in 2D).
    pub force: Vector,
    /// Moment about the reference point, counter-clockwise positive (N·m; N·m/m in 2D).
    pub moment: Real,
}

/// One body.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Name, unique in the case; the prefix of its columns in `diagnostics.csv`.
    pub name: String,
    /// Wall polyline or solid.
    pub kind: BodyKind,
    /// How it moves.
    pub motion: Motion,
    /// The reference point at rest (m): the origin of the moment.
    pub reference: Vector,
    /// Pose and rates now.
    pub state: BodyState,
    /// The fluid's load, as last computed.
    pub load: Load,
    /// Left out of the viscous terms.
    pub free_slip: bool,
    /// Number of boundary particles.
    pub particles: usize,
    /// Outlines at rest for drawing (m): closed polygons of a solid, the polyline of a wall.
    pub outlines: Vec<Vec<Vector>>,
    /// Fluid particles kept from passing through the body so far (see
    /// [`Bodies::keep_fluid_out`]).
    pub corrections: u64,
}

impl Body {
    /// The pose at time `t` (s): a free body's from its state, the others' from their
    /// motion.
    pub fn pose(&self, t: Real) -> Pose {
        match &self.motion {
            Motion::Free(_) => Pose {
                angle: self.state.angle,
                pivot: self.reference,
                offset: self.state.position - self.reference,
            },
            m => m.pose(t),
        }
    }

    /// The velocity (m/s) at time `t` (s) of the body point that was at the reference point
    /// at rest: zero for a fixed body.
    pub fn reference_velocity(&self, t: Real) -> Vector {
        match self.rigid(t) {
            None => Vector::ZERO,
            Some((pose, twist)) => {
                let rel = pose.apply(self.reference) - (pose.pivot + pose.offset);
                twist.velocity + Vector::new(-twist.omega * rel.y, twist.omega * rel.x)
            }
        }
    }

    /// The pose and twist at time `t` (s) of a moving body; `None` for a fixed one.
    fn rigid(&self, t: Real) -> Option<(Pose, Twist)> {
        match &self.motion {
            Motion::Fixed => None,
            Motion::Prescribed(m) => Some((m.pose(t), m.twist(t))),
            Motion::Free(_) => Some((
                self.pose(t),
                Twist {
                    omega: self.state.omega,
                    velocity: self.state.velocity,
                },
            )),
        }
    }

    /// The free body's constants and memory, if it is free.
    pub fn free(&self) -> Option<&Free> {
        match &self.motion {
            Motion::Free(f) => Some(f),
            _ => None,
        }
    }
}

/// A thin plate of a body: its mid-line at rest and now, and the unit normal now (the
/// mid-line's left normal, the side whose pressure is the particle's `press`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinPlate {
    /// The body it belongs to.
    pub body: u16,
    /// Thickness (m).
    pub thickness: Real,
    /// Mid-line ends at rest (m).
    pub rest: (Vector, Vector),
    /// Mid-line ends now (m).
    pub a: Vector,
    /// See `a`.
    pub b: Vector,
    /// Unit normal now (left of a → b).
    pub normal: Vector,
    /// Where a fluid particle found inside the plate is put back: this far (m, dx/2)
    /// outside the face it came through, where the lattice puts the fluid next to a wall.
    pub gap: Real,
    /// Rows of particles across the plate.
    pub rows: u32,
    /// The rows of boundary particles a wall needs to fill the kernel support; the fluid on
    /// each side sees the plate's rows continued by virtual rows up to this many.
    pub layers: u32,
    /// Fluid particles put back out of the plate so far (see the module documentation).
    pub corrections: u64,
}

impl ThinPlate {
    /// Which side of the plate `r` (m) is on: true for the normal's side.
    #[inline]
    pub fn front(&self, r: Vector) -> bool {
        (r - self.a).dot(self.normal) >= 0.0
    }

    /// True when the segment from `p` to `q` crosses the mid-line.
    #[inline]
    pub fn hides(&self, p: Vector, q: Vector) -> bool {
        crate::geometry::segments_intersect(p, q, self.a, self.b)
    }

    /// The virtual rows behind particle `rb` (m) of this plate as seen from fluid on the
    /// `front` side: how many (none unless `rb` is in the row farthest from that side), and
    /// the step (m) from one to the next, away from the fluid.
    #[inline]
    pub fn virtual_rows(&self, rb: Vector, front: bool, dx: Real) -> (u32, Vector) {
        let extra = self.layers.saturating_sub(self.rows);
        if extra == 0 {
            return (0, Vector::ZERO);
        }
        let q = (rb - self.a).dot(self.normal);
        let half = 0.5 * self.thickness;
        let row = self.thickness / self.rows as Real;
        let farthest = if front {
            q < -half + row
        } else {
            q > half - row
        };
        if !farthest {
            return (0, Vector::ZERO);
        }
        let away = if front { -self.normal } else { self.normal };
        (extra, away * dx)
    }

    /// Distance (m) from `r` to the mid-line.
    #[inline]
    pub fn distance(&self, r: Vector) -> Real {
        crate::geometry::distance_to_segment(r, self.a, self.b)
    }

    /// For a point `r` (m) inside the plate that was at `r_before` (m) at the start of the
    /// step: where to put it back (just outside the face or end it came through: the one
    /// `r_before` lies beyond; the nearest edge if `r_before` was inside too) and the unit
    /// normal of that face; `None` when `r` is outside.
    pub fn exit(&self, r: Vector, r_before: Vector) -> Option<(Vector, Vector)> {
        let len = self.a.distance(self.b);
        if len == 0.0 {
            return None;
        }
        let e = (self.b - self.a) / len;
        let n = self.normal;
        let frame = |x: Vector| ((x - self.a).dot(e), (x - self.a).dot(n));
        let (s, q) = frame(r);
        let half = 0.5 * self.thickness;
        if !(s > 0.0 && s < len && q.abs() < half) {
            return None;
        }
        let margin = self.gap;
        let (s0, q0) = frame(r_before);
        // Which edge: the one the start of the step lies beyond, faces before ends.
        let edge = if q0 >= half {
            0
        } else if q0 <= -half {
            1
        } else if s0 <= 0.0 {
            2
        } else if s0 >= len {
            3
        } else {
            // Inside at both ends of the step: the nearest edge.
            let d = [half - q, half + q, s, len - s];
            (0..4).min_by(|&a, &b| d[a].total_cmp(&d[b])).unwrap_or(0)
        };
        Some(match edge {
            0 => (self.a + e * s + n * (half + margin), n),
            1 => (self.a + e * s - n * (half + margin), -n),
            2 => (self.a - e * margin + n * q, -e),
            _ => (self.a + e * (len + margin) + n * q, e),
        })
    }
}

/// All bodies of a simulation, and their thin plates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bodies {
    /// The bodies, in the order of their index (`Particles::body`): walls first, in the
    /// case's order, then the solids.
    pub list: Vec<Body>,
    /// The thin plates of every body (`Particles::thin` indexes this table).
    pub thin: Vec<ThinPlate>,
    /// The mooring lines, in the case's order.
    pub moorings: Vec<Mooring>,
    /// The joints between bodies, in the case's order.
    pub joints: Vec<Joint>,
}

impl Bodies {
    /// Number of bodies.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// True when there is no body.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The index of the body called `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|b| b.name == name)
    }

    /// Whether body `k` is free-slip.
    #[inline(always)]
    pub fn is_free_slip(&self, k: u16) -> bool {
        self.list.get(k as usize).is_some_and(|b| b.free_slip)
    }

    /// True when some body moves.
    pub fn any_moving(&self) -> bool {
        self.list.iter().any(|b| !b.motion.is_fixed())
    }

    /// True when some body is free.
    pub fn any_free(&self) -> bool {
        self.list.iter().any(|b| b.motion.is_free())
    }

    /// Puts every moving body and its particles where its motion has it at time `t` (s)
    /// (a free body where its state has it): positions from the rest positions (`home`),
    /// velocities from the twist, the state of prescribed bodies and the thin plates'
    /// current mid-lines.
    pub fn apply(&mut self, t: Real, p: &mut Particles) {
        if !self.any_moving() {
            return;
        }
        let rigid: Vec<Option<(Pose, Twist)>> = self.list.iter().map(|b| b.rigid(t)).collect();
        for (b, r) in self.list.iter_mut().zip(&rigid) {
            if b.motion.is_free() {
                continue;
            }
            if let Some((pose, tw)) = r {
                let c = pose.apply(b.reference);
                b.state = BodyState {
                    position: c,
                    angle: pose.angle,
                    velocity: tw.velocity + (c - (pose.pivot + pose.offset)).perp() * tw.omega,
                    omega: tw.omega,
                };
            }
        }
        for plate in &mut self.thin {
            let pose = self.list[plate.body as usize].pose(t);
            plate.a = pose.apply(plate.rest.0);
            plate.b = pose.apply(plate.rest.1);
            plate.normal = (plate.b - plate.a).normalize_or_zero().perp();
        }
        let Particles {
            pos,
            vel,
            kind,
            body,
            home,
            ..
        } = p;
        pos.par_iter_mut()
            .zip(vel.par_iter_mut())
            .zip(kind.par_iter())
            .zip(body.par_iter())
            .zip(home.par_iter())
            .with_min_len(1024)
            .for_each(|((((r, v), &k), &b), &r0)| {
                if k != Kind::Boundary {
                    return;
                }
                if let Some(Some((pose, tw))) = rigid.get(b as usize) {
                    *r = pose.apply(r0);
                    *v = tw.velocity + (*r - (pose.pivot + pose.offset)).perp() * tw.omega;
                }
            });
    }

    /// The acceleration field of every body at time `t` (s), by index (`None` for a fixed
    /// body), for the wall pressure of Adami walls.
    pub fn accelerations(&self, t: Real) -> Vec<Option<AccelField>> {
        self.list
            .iter()
            .map(|b| match &b.motion {
                Motion::Fixed => None,
                Motion::Prescribed(m) => Some(m.acceleration(t)),
                Motion::Free(f) => Some(AccelField {
                    centre: b.state.position,
                    linear: f.accel.0,
                    alpha: f.accel.1,
                    omega2: b.state.omega * b.state.omega,
                }),
            })
            .collect()
    }

    /// Sums the loads of the free bodies only (see [`Bodies::gather_loads`]).
    pub fn gather_free_loads(&mut self, p: &Particles, acc: &[Vector]) {
        self.gather(p, acc, |b| b.motion.is_free());
    }

    /// Sums the loads of the bodies that `which` picks from `acc` in storage order.
    fn gather(&mut self, p: &Particles, acc: &[Vector], which: impl Fn(&Body) -> bool) {
        for b in self.list.iter_mut().filter(|b| which(b)) {
            b.load = Load::default();
        }
        for i in 0..p.len() {
            if p.kind[i] != Kind::Boundary {
                continue;
            }
            let Some(b) = self.list.get_mut(p.body[i] as usize) else {
                continue;
            };
            if !which(b) {
                continue;
            }
            let f = acc[i] * p.mass[i];
            b.load.force += f;
            b.load.moment += (p.pos[i] - b.state.position).perp_dot(f);
        }
    }

    /// Where fairlead `k` is now (m).
    pub fn fairlead(&self, k: usize) -> Vector {
        let m = &self.moorings[k];
        self.list[m.body].pose(0.0).apply(m.fairlead)
    }

    /// The free bodies' accelerations from their loads (as last gathered), `gravity`
    /// (m/s²), their moorings at the current state, their external force and their joints;
    /// each line's tensions are kept, and a line whose fairlead tension exceeds its break
    /// tension breaks. Lines are summed in the case's order. Before its start time `t` (s)
    /// a body is held (no acceleration); with `trim` (the integrator's evaluations, not
    /// those for the diagnostics) a held body that trims sums its vertical force
    /// ([`Free::trim`]), with that of every held, untrimmed free body hinged to it (the
    /// float carries its skirt).
    pub fn free_accelerations(&mut self, t: Real, gravity: Vector, trim: bool) {
        let mut extra: Vec<(Vector, Real)> = vec![(Vector::ZERO, 0.0); self.list.len()];
        for k in 0..self.moorings.len() {
            let at = self.fairlead(k);
            let m = &mut self.moorings[k];
            let mut f = m.force(at);
            if m.break_tension.is_some_and(|b| f.fairlead > b) {
                m.broken = true;
                f = m.force(at);
            }
            m.tension = (f.fairlead, f.anchor);
            let c = self.list[m.body].state.position;
            let e = &mut extra[m.body];
            e.0 += f.force;
            e.1 += (at - c).perp_dot(f.force);
        }
        for j in &mut self.joints {
            let (a, b) = (&self.list[j.bodies.0].state, &self.list[j.bodies.1].state);
            j.angle = b.angle - a.angle;
            j.moment = j.spring_moment(j.angle, b.omega - a.omega);
            extra[j.bodies.1].1 += j.moment;
            extra[j.bodies.0].1 -= j.moment;
        }
        if trim && !self.joints.is_empty() {
            self.carry_hinged(t, gravity, &mut extra);
        }
        for (b, (force, moment)) in self.list.iter_mut().zip(extra) {
            if let Motion::Free(f) = &mut b.motion {
                let applied = b.load.force + force + f.force;
                if trim {
                    f.trim(t, applied.y, gravity.y);
                }
                let total = applied + gravity * f.mass;
                f.accel = if t < f.start {
                    (Vector::ZERO, 0.0)
                } else {
                    f.acceleration(total, b.load.moment + moment)
                };
            }
        }
        if !self.joints.is_empty() {
            self.hinge(t);
        }
    }

    /// For trimming: adds to the force of each held body that trims the vertical force
    /// (its load, lines, external force and weight) of every held, untrimmed free body
    /// hinged to it, as a vertical force of the same body, so that the trimmed mass holds
    /// that body up as well. Only the trim sees it (`extra` is rebuilt each evaluation and
    /// a held body does not accelerate).
    fn carry_hinged(&self, t: Real, gravity: Vector, extra: &mut [(Vector, Real)]) {
        let held = |k: usize| match &self.list[k].motion {
            Motion::Free(f) => t < f.start,
            _ => false,
        };
        let trims = |k: usize| {
            self.list[k]
                .free()
                .is_some_and(|f| f.trim.is_some_and(|tr| !tr.done))
        };
        let weight_less_support = |k: usize| -> Real {
            let b = &self.list[k];
            let f = b.free().map_or(0.0, |f| f.force.y + gravity.y * f.mass);
            b.load.force.y + extra[k].0.y + f
        };
        let mut add: Vec<Real> = vec![0.0; self.list.len()];
        for j in &self.joints {
            let (a, b) = j.bodies;
            for (carrier, carried) in [(a, b), (b, a)] {
                if trims(carrier) && held(carrier) && held(carried) && !trims(carried) {
                    add[carrier] += weight_less_support(carried);
                }
            }
        }
        for (e, y) in extra.iter_mut().zip(add) {
            e.0.y += y;
        }
    }

    /// Adds the joints' forces to the free bodies' accelerations ([`joint`]), and keeps
    /// each joint's force and gap.
    fn hinge(&mut self, t: Real) {
        let sides: Vec<(joint::Side, joint::Side)> = self
            .joints
            .iter()
            .map(|j| {
                (
                    self.side(j.bodies.0, j.at, t),
                    self.side(j.bodies.1, j.at, t),
                )
            })
            .collect();
        let forces = joint::solve(&sides);
        for ((j, (a, b)), f) in self.joints.iter_mut().zip(&sides).zip(forces) {
            j.force = f;
            j.gap = a.point.distance(b.point);
            for (side, push) in [(a, -f), (b, f)] {
                if let Motion::Free(free) = &mut self.list[side.body].motion {
                    let (dv, dw) = side.kick(push);
                    free.accel.0 += dv;
                    free.accel.1 += dw;
                }
            }
        }
    }

    /// Body `k` at the hinge whose rest position is `at`, at time `t` (s), with its
    /// acceleration as computed so far.
    fn side(&self, k: usize, at: Vector, t: Real) -> joint::Side {
        let b = &self.list[k];
        let point = b.pose(t).apply(at);
        let s = &b.state;
        let (accel, w) = match &b.motion {
            Motion::Fixed => (Vector::ZERO, [0.0; 3]),
            Motion::Prescribed(m) => (m.acceleration(t).at(point), [0.0; 3]),
            Motion::Free(f) => {
                let r = point - s.position;
                let accel = f.accel.0 + r.perp() * f.accel.1 - r * (s.omega * s.omega);
                let w = if t < f.start {
                    [0.0; 3]
                } else {
                    let inv = |locked: bool, m: Real| if locked { 0.0 } else { 1.0 / m };
                    [
                        inv(f.locked[0], f.mass),
                        inv(f.locked[1], f.mass),
                        inv(f.locked[2], f.inertia),
                    ]
                };
                (accel, w)
            }
        };
        joint::Side {
            body: k,
            point,
            accel,
            centre: s.position,
            w,
        }
    }

    /// Advances every free body through one stage of the integrator.
    pub fn stage(&mut self, stage: Stage) {
        for b in &mut self.list {
            if let Motion::Free(f) = &mut b.motion {
                f.stage(&mut b.state, stage);
            }
        }
    }

    /// The free bodies' memory (integrator memory, mass, trim), in index order (for
    /// checkpoints; the default for the others).
    pub fn memories(&self) -> Vec<Memory> {
        self.list
            .iter()
            .map(|b| b.free().map(|f| f.memory()).unwrap_or_default())
            .collect()
    }

    /// Restores what [`Bodies::memories`] gave and which lines had broken.
    pub fn restore_memory(&mut self, saved: &[Memory], broken: &[bool]) {
        for (b, s) in self.list.iter_mut().zip(saved) {
            if let Motion::Free(f) = &mut b.motion {
                f.restore(s);
            }
        }
        for (m, &x) in self.moorings.iter_mut().zip(broken) {
            m.broken = x;
        }
    }

    /// Sums the loads of every body from `acc`, the acceleration (m/s²) that the fluid
    /// gives each boundary particle of `p` (gravity excluded), in storage order.
    pub fn gather_loads(&mut self, p: &Particles, acc: &[Vector]) {
        self.gather(p, acc, |_| true);
    }

    /// The states of every body, in index order (for checkpoints).
    pub fn states(&self) -> Vec<BodyState> {
        self.list.iter().map(|b| b.state).collect()
    }

    /// Restores the states of a checkpoint; `Err` with a message if the count differs.
    pub fn restore_states(&mut self, states: &[BodyState]) -> Result<(), String> {
        if states.len() != self.list.len() {
            return Err(format!(
                "the checkpoint holds {} bodies, the case {}",
                states.len(),
                self.list.len()
            ));
        }
        for (b, s) in self.list.iter_mut().zip(states) {
            b.state = *s;
        }
        Ok(())
    }

    /// Keeps the fluid out of walls and thin plates: a fluid particle whose step crossed a
    /// wall polyline goes back to where the step started, and one found inside a thin
    /// plate back dx/2 outside the face it came through; either loses its velocity into
    /// the wall or plate (the integrator's saved velocity too). The corrections are counted
    /// per body and per thin plate. Each particle is treated on its own, so the result does
    /// not depend on the thread count. Returns the number of corrections.
    pub fn keep_fluid_out(&mut self, p: &mut Particles) -> u64 {
        // The wall segments where the walls are now, with their bodies and bounding boxes
        // (a step whose box misses a segment's box cannot cross it: the exact test is
        // skipped, which is most of this pass's cost).
        let mut segments: Vec<(usize, Vector, Vector, Vector, Vector)> = Vec::new();
        for (k, b) in self.list.iter().enumerate() {
            if b.kind != BodyKind::Wall {
                continue;
            }
            let angle = Vector::from_angle(b.state.angle);
            let now = |r0: Vector| b.state.position + angle.rotate(r0 - b.reference);
            for line in &b.outlines {
                for w in line.windows(2) {
                    let (a, c) = (now(w[0]), now(w[1]));
                    segments.push((k, a, c, a.min(c), a.max(c)));
                }
            }
        }
        if segments.is_empty() && self.thin.is_empty() {
            return 0;
        }
        let plates = &self.thin;
        let list = &self.list;
        let Particles {
            pos,
            vel,
            vel_n,
            pos_n,
            kind,
            ..
        } = p;
        // What stopped each particle: a wall's body, or a thin plate (offset by the bodies).
        const NONE: usize = usize::MAX;
        let n_bodies = list.len();
        let hit: Vec<usize> = pos
            .par_iter_mut()
            .zip(vel.par_iter_mut())
            .zip(vel_n.par_iter_mut())
            .zip(pos_n.par_iter())
            .zip(kind.par_iter())
            .with_min_len(1024)
            .map(|((((r, v), v_prev), &r_before), &k)| {
                if k != Kind::Fluid {
                    return NONE;
                }
                let body_velocity = |b: usize, at: Vector| {
                    let st = &list[b].state;
                    st.velocity + (at - st.position).perp() * st.omega
                };
                let stop = |w: &mut Vector, out: Vector, v_body: Vector| {
                    let into = (*w - v_body).dot(out);
                    if into < 0.0 {
                        *w -= out * into;
                    }
                };
                let (lo, hi) = (r_before.min(*r), r_before.max(*r));
                for &(b, a, c, s_lo, s_hi) in &segments {
                    let apart = hi.x < s_lo.x || lo.x > s_hi.x || hi.y < s_lo.y || lo.y > s_hi.y;
                    if !apart && crate::geometry::segments_intersect(r_before, *r, a, c) {
                        let n = (c - a).normalize_or_zero().perp();
                        let out = if (r_before - a).dot(n) >= 0.0 { n } else { -n };
                        *r = r_before;
                        let v_body = body_velocity(b, *r);
                        stop(v, out, v_body);
                        stop(v_prev, out, v_body);
                        return b;
                    }
                }
                for (t, plate) in plates.iter().enumerate() {
                    if let Some((r_new, out)) = plate.exit(*r, r_before) {
                        *r = r_new;
                        let v_body = body_velocity(plate.body as usize, *r);
                        stop(v, out, v_body);
                        stop(v_prev, out, v_body);
                        return n_bodies + t;
                    }
                }
                NONE
            })
            .collect();
        let mut n = 0;
        for h in hit.into_iter().filter(|&h| h != NONE) {
            if h >= n_bodies {
                let plate = &mut self.thin[h - n_bodies];
                plate.corrections += 1;
                self.list[plate.body as usize].corrections += 1;
            } else {
                self.list[h].corrections += 1;
            }
            n += 1;
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::NewParticle;
    use crate::waves::{Paddle, RegularPaddle};

    fn body(name: &str, motion: Motion) -> Body {
        Body {
            name: name.into(),
            kind: BodyKind::Solid,
            motion,
            reference: Vector::new(1.0, 0.0),
            state: BodyState {
                position: Vector::new(1.0, 0.0),
                ..Default::default()
            },
            load: Load::default(),
            free_slip: false,
            particles: 2,
            outlines: Vec::new(),
            corrections: 0,
        }
    }

    fn particles() -> Particles {
        let mut p = Particles::default();
        for (x, kind, b) in [
            (0.5, Kind::Boundary, 0u16),
            (1.5, Kind::Boundary, 0),
            (0.5, Kind::Boundary, 1),
            (1.5, Kind::Fluid, crate::particles::NO_BODY),
        ] {
            p.push(NewParticle {
                pos: Vector::new(x, 0.0),
                vel: Vector::ZERO,
                rho: 1000.0,
                mass: 2.0,
                phase: 0,
                kind,
                body: b,
            });
        }
        p
    }

    /// A free body's constants: mass m, moment of inertia i, centre c, held until `start`.
    fn free(m: Real, i: Real, c: Vector, start: Real) -> Free {
        Free {
            mass: m,
            inertia: i,
            centre: c,
            locked: [false; 3],
            force: Vector::ZERO,
            start,
            trim: None,
            saved: BodyState::default(),
            accel: (Vector::ZERO, 0.0),
        }
    }

    /// A hinge between bodies 0 and 1 at `at`, with a rotational spring k.
    fn pin(at: Vector, k: Real) -> Joint {
        Joint {
            name: "hinge".into(),
            bodies: (0, 1),
            at,
            stiffness: k,
            damping: 0.0,
            force: Vector::ZERO,
            moment: 0.0,
            angle: 0.0,
            gap: 0.0,
        }
    }

    #[test]
    fn the_reference_point_moves_with_the_body() {
        // Towed at 0.3 m/s after a 1 s ramp from t = 0.5 s; at rest, and half-way up it.
        let tow = Motion::Prescribed(Box::new(Prescribed {
            path: Path::Tow {
                velocity: Vector::new(0.3, 0.0),
                ramp: 1.0,
            },
            start: 0.5,
        }));
        let towed = body("skirt", tow);
        assert_eq!(towed.reference_velocity(0.2), Vector::ZERO);
        assert!((towed.reference_velocity(3.0) - Vector::new(0.3, 0.0)).length() < 1e-12);
        let v = towed.reference_velocity(1.0);
        assert!(v.x > 0.0 && v.x < 0.3 && v.y == 0.0, "{v:?}");
        // Turning about (0, 0): the reference point, 1 m out along x, moves along y at
        // ω · 1 m, ω = 2π/T times the stroke's amplitude in radians at the zero crossing.
        let paddle = Paddle::from(RegularPaddle::from_stroke(0.2, 2.0).unwrap());
        let turning = body(
            "flap",
            Motion::Prescribed(Box::new(Prescribed {
                path: Path::Rotation {
                    signal: paddle,
                    pivot: Vector::ZERO,
                },
                start: 0.0,
            })),
        );
        let t = 0.01;
        let (pose, twist) = turning.rigid(t).unwrap();
        let r = pose.apply(turning.reference);
        let v = turning.reference_velocity(t);
        let want = Vector::new(-twist.omega * r.y, twist.omega * r.x);
        assert!(twist.omega.abs() > 0.01, "{}", twist.omega);
        assert!((v - want).length() < 1e-12, "{v:?} {want:?}");
        assert_eq!(
            body("wall", Motion::Fixed).reference_velocity(1.0),
            Vector::ZERO
        );
    }

    #[test]
    fn only_moving_bodies_move_and_loads_sum_per_body() {
        let paddle = Paddle::from(RegularPaddle::from_stroke(0.2, 2.0).unwrap());
        let moving = Motion::Prescribed(Box::new(Prescribed {
            path: Path::Translation {
                signal: paddle,
                direction: Vector::X,
            },
            start: 0.0,
        }));
        let mut bodies = Bodies {
            list: vec![body("boom", moving), body("wall", Motion::Fixed)],
            thin: Vec::new(),
            moorings: Vec::new(),
            joints: Vec::new(),
        };
        let mut p = particles();
        bodies.apply(0.5, &mut p);
        let x = 0.1;
        assert!((p.pos[0].x - 0.6).abs() < 1e-15 && (p.pos[1].x - 1.6).abs() < 1e-15);
        assert_eq!(p.pos[2].x, 0.5);
        assert_eq!(p.pos[3].x, 1.5);
        assert!((bodies.list[0].state.position.x - (1.0 + x)).abs() < 1e-15);
        assert!(p.vel[0].x.abs() < 1e-12, "at the crest the paddle rests");
        // Loads: a unit x acceleration on body 0's particles, a y one on body 1's.
        let acc = [
            Vector::new(1.0, 0.0),
            Vector::new(0.0, 1.0),
            Vector::new(0.0, 3.0),
            Vector::new(9.0, 9.0),
        ];
        bodies.gather_loads(&p, &acc);
        assert_eq!(bodies.list[0].load.force, Vector::new(2.0, 2.0));
        // Moment about (1.1, 0): the particle at x = 1.6 pushed up by 2 N.
        assert!((bodies.list[0].load.moment - 0.5 * 2.0).abs() < 1e-12);
        assert_eq!(bodies.list[1].load.force, Vector::new(0.0, 6.0));
    }

    /// A plate hinged at its top to a fixed body, without fluid: a physical pendulum with a
    /// rotational spring, ω² = (m g l + k)/(I_c + m l²) for small swings (l from the hinge
    /// to the centre of mass), in both schemes' stages (Verlet with an Euler step only every
    /// 1,000 steps, where a damped drift correction would be unstable); the hinge stays
    /// shut.
    #[test]
    fn a_hinged_plate_swings_as_a_physical_pendulum() {
        let (m, i_c, l, k): (Real, Real, Real, Real) = (4.0, 0.12, 0.3, 5.0);
        let g = Vector::new(0.0, -9.81);
        let omega = ((m * 9.81 * l + k) / (i_c + m * l * l)).sqrt();
        let period = 2.0 * std::f64::consts::PI / omega;
        let hinge = Vector::new(1.0, 2.0);
        let c0 = hinge + Vector::new(0.0, -l);
        let theta0: Real = 0.02;
        for verlet in [false, true] {
            let mut skirt = body("skirt", Motion::Free(Box::new(free(m, i_c, c0, 0.0))));
            skirt.reference = c0;
            skirt.state = BodyState {
                position: hinge + Vector::from_angle(theta0).rotate(c0 - hinge),
                angle: theta0,
                ..Default::default()
            };
            if let Motion::Free(f) = &mut skirt.motion {
                f.saved = skirt.state;
            }
            let mut bodies = Bodies {
                list: vec![body("float", Motion::Fixed), skirt],
                joints: vec![pin(hinge, k)],
                ..Default::default()
            };
            let dt = 1e-3;
            let (mut t, mut last, mut crossings) = (0.0, theta0, Vec::new());
            let mut gap: Real = 0.0;
            for step in 0..4000 {
                bodies.free_accelerations(t, g, true);
                if verlet {
                    bodies.stage(Stage::Verlet(dt, step % 1000 == 0));
                } else {
                    bodies.stage(Stage::Predict(0.5 * dt));
                    bodies.free_accelerations(t + 0.5 * dt, g, true);
                    bodies.stage(Stage::Correct(dt));
                }
                t += dt;
                let s = &bodies.list[1].state;
                let at = s.position + Vector::from_angle(s.angle).rotate(hinge - c0);
                gap = gap.max(at.distance(hinge));
                if last > 0.0 && s.angle <= 0.0 {
                    // Linear interpolation of the downward zero crossing.
                    crossings.push(t - dt * s.angle / (s.angle - last));
                }
                last = s.angle;
            }
            let measured =
                (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as Real;
            assert!(
                (measured / period - 1.0).abs() < 2e-3,
                "verlet {verlet}: period {measured} vs {period}"
            );
            assert!(gap < 1e-6, "verlet {verlet}: the hinge opened by {gap} m");
        }
    }

    /// A float and a skirt, both free and hinged, tumbling in zero gravity: the hinge
    /// stays shut, and linear and angular momentum are kept (no external load).
    #[test]
    fn a_free_float_and_skirt_tumble_with_the_hinge_shut() {
        let (cf, cs, hinge) = (
            Vector::new(0.0, 0.0),
            Vector::new(0.0, -0.643),
            Vector::new(0.0, -0.3),
        );
        for verlet in [false, true] {
            let mut float = body("float", Motion::Free(Box::new(free(170.0, 6.4, cf, 0.0))));
            let mut skirt = body("skirt", Motion::Free(Box::new(free(35.0, 1.29, cs, 0.0))));
            float.reference = cf;
            skirt.reference = cs;
            // Spinning together at 2 rad/s about the float's centre, the skirt swinging too.
            float.state = BodyState {
                position: cf,
                omega: 2.0,
                ..Default::default()
            };
            skirt.state = BodyState {
                position: cs,
                omega: 5.0,
                velocity: (cs - cf).perp() * 2.0 + (cs - hinge).perp() * 3.0,
                ..Default::default()
            };
            for b in [&mut float, &mut skirt] {
                let st = b.state;
                if let Motion::Free(f) = &mut b.motion {
                    f.saved = st;
                }
            }
            let mut bodies = Bodies {
                list: vec![float, skirt],
                joints: vec![pin(hinge, 0.0)],
                ..Default::default()
            };
            let momentum = |b: &Bodies| {
                b.list.iter().fold((Vector::ZERO, 0.0), |(p, l), x| {
                    let f = x.free().unwrap();
                    let s = &x.state;
                    (
                        p + s.velocity * f.mass,
                        l + f.inertia * s.omega + s.position.perp_dot(s.velocity * f.mass),
                    )
                })
            };
            let (p0, l0) = momentum(&bodies);
            let dt = 5e-4;
            let mut gap: Real = 0.0;
            for step in 0..8000 {
                let t = step as Real * dt;
                bodies.free_accelerations(t, Vector::ZERO, true);
                if verlet {
                    bodies.stage(Stage::Verlet(dt, step % 40 == 0));
                } else {
                    bodies.stage(Stage::Predict(0.5 * dt));
                    bodies.free_accelerations(t + 0.5 * dt, Vector::ZERO, true);
                    bodies.stage(Stage::Correct(dt));
                }
                let pose = |k: usize| bodies.list[k].pose(0.0).apply(hinge);
                gap = gap.max(pose(0).distance(pose(1)));
            }
            let (p1, l1) = momentum(&bodies);
            assert!(gap < 1e-4, "verlet {verlet}: the hinge opened by {gap} m");
            assert!(
                (p1 - p0).length() < 1e-6 * (1.0 + p0.length()),
                "verlet {verlet}: {p0} -> {p1}"
            );
            assert!(
                (l1 - l0).abs() < 1e-3 * l0.abs(),
                "verlet {verlet}: {l0} -> {l1}"
            );
        }
    }

    /// A trimmed float carries the untrimmed skirt hinged under it: held, with the water's
    /// loads as given, the float's trimmed mass takes the skirt's weight less its buoyancy,
    /// so that released, float and skirt do not accelerate; without the skirt's share the
    /// pair sinks.
    #[test]
    fn a_trimmed_float_carries_its_hinged_skirt() {
        let g = Vector::new(0.0, -9.81);
        let trimmed = |m: Real, c: Vector, trim: bool| Free {
            trim: trim.then(Trim::default),
            ..free(m, 1.0, c, 1.0)
        };
        let (cf, cs, hinge) = (
            Vector::new(0.0, 0.0),
            Vector::new(0.0, -0.6),
            Vector::new(0.0, -0.3),
        );
        let mut float = body("float", Motion::Free(Box::new(trimmed(100.0, cf, true))));
        let mut skirt = body("skirt", Motion::Free(Box::new(trimmed(35.0, cs, false))));
        float.reference = cf;
        float.state.position = cf;
        skirt.reference = cs;
        skirt.state.position = cs;
        // The water holds the float up by 2,000 N/m and the skirt by 300 N/m (less than
        // its weight, 343 N/m), both through their centres.
        float.load.force = Vector::new(0.0, 2000.0);
        skirt.load.force = Vector::new(0.0, 300.0);
        let mut bodies = Bodies {
            list: vec![float, skirt],
            joints: vec![pin(hinge, 0.0)],
            ..Default::default()
        };
        for k in 0..10 {
            bodies.free_accelerations(0.5 + 0.05 * k as Real, g, true);
        }
        bodies.free_accelerations(1.0, g, true);
        let mass = bodies.list[0].free().unwrap().mass;
        let expected = (2000.0 + 300.0 - 35.0 * 9.81) / 9.81;
        assert!(
            (mass - expected).abs() < 1e-9,
            "trimmed {mass}, expected {expected}"
        );
        for b in &bodies.list {
            let (a, alpha) = b.free().unwrap().accel;
            assert!(
                a.length() < 1e-9 && alpha.abs() < 1e-9,
                "{}: {a} {alpha}",
                b.name
            );
        }
        // The hinge holds the skirt's shortfall: 43.35 N/m up on the skirt.
        let f = bodies.joints[0].force;
        assert!(
            (f.y - (35.0 * 9.81 - 300.0)).abs() < 1e-9 && f.x.abs() < 1e-9,
            "{f}"
        );
    }
}
