//! Wall pressure extrapolated from the fluid (Adami, Hu & Adams 2012, equation 27):
//!
//! P_w = [Σ_f P_f W_wf + (g − a_w) · Σ_f ρ_f r_wf W_wf + Σ_f ρ_f β_f u_f W_wf] / Σ_f W_wf,
//! r_wf = r_w − r_f,  ρ_w = EOS⁻¹(P_w) of the wall particle's phase,
//!
//! sums over the fluid neighbours f of wall particle w; P pressure (Pa), ρ density (kg/m³),
//! W the kernel (1/m²), g gravity and a_w the wall's acceleration (m/s²). The last sum is an
//! impact pressure that oilsph adds to Adami's equation: u_f = max(0, (v_f − v_w) · (−n̂_w))
//! is the speed (m/s) at which fluid particle f approaches the wall along the wall's unit
//! normal n̂_w (into the fluid, the direction of Σ_f (r_f − r_w) W_wf), and
//! β_f = min(3 u_f, c_f) (m/s) the limiter of the dissipative term of the low-dissipation
//! Riemann solver of Zhang, Hu & Adams (2017, J. Comput. Phys. 335, 605–620), c_f the sound
//! speed. It is quadratic in u_f, so small where the water moves with the wall (0.3 Pa at
//! u_f = 0.01 m/s), but a thin sheet running up a beach at 1 m/s meets 3 kPa:
//! without it, the extrapolated pressure of a wall under a sheet of water at P ≈ 0 is about
//! zero and a fast particle can pass through the wall (it did in the Ting & Kirby swash). The wall takes the
//! pressure the fluid would have at its position, hydrostatic (and inertial) gradient
//! included, so a wall at rest under still water holds the fluid exactly where the lattice
//! puts it: no repulsive gap as with dynamic boundary particles (Crespo et al. 2007), whose
//! density must first be compressed by the fluid before they push back. This is the wall
//! treatment of PySPH, SPHinXsys and TrixiParticles (`AdamiPressureExtrapolation`).
//!
//! Choices of oilsph, each documented in `docs/case-format.md`:
//! - P_w is not allowed below the background pressure P_b (ρ_w ≥ ρ0), as the density floor
//!   of dynamic boundary particles: a wall above the water line, whose extrapolated
//!   pressure is negative, never sucks the fluid onto itself.
//! - A wall particle with no fluid neighbour keeps P_b (ρ0).
//! - The laminar viscosity of a no-slip Adami wall sees Adami's no-slip velocity
//!   (equations 22–23),
//!
//!   v̂_w = 2 v_w − ṽ_f,   ṽ_f = Σ_f v_f W_wf / Σ_f W_wf,
//!
//!   the fluid velocity mirrored through the wall's own, so that the viscous stress makes
//!   the velocity the wall's at the wall line, not at the wall particles: with the
//!   prescribed velocity alone (as dynamic boundaries do) the no-slip line sits near the
//!   first layer of wall particles, and a Poiseuille flow between walls 20 dx apart runs 15%
//!   too fast (`crates/oilsph/tests/periodic.rs`). Continuity, the artificial viscosity and
//!   the time step keep the prescribed velocity; so do thin plates (a mirrored velocity per
//!   side is not built).
//!
//! - A thin plate (a boom's skirt, wet on both sides) has one pressure per side: each of
//!   its particles sums the fluid on the side of the plate's normal and, apart, the fluid
//!   on the other side, and the fluid on each side sees its own side's value (see
//!   [`crate::bodies`]). One sum over both sides would give a skirt holding oil back the
//!   mean of the two pressures, and no normal. With dynamic boundaries a thin plate's
//!   particles evolve their own density instead, like any wall's: taking their pressures
//!   from the fluid as here, a one-row skirt did not stiffen when the fluid came close, the
//!   fluid entered its tip, and the particles put back out of it drove a jet from the tip
//!   that tripled the kinetic energy of the oil-beach case by t = 6 s
//!   (`docs/oil-beach-study.md`).
//!
//! The wall particles' density is then not evolved by the continuity equation. Only the
//! bodies whose boundary model is Adami's ([`SphParams::boundary_at`]) take part: the
//! particles of a body with dynamic boundary particles keep the density they evolve.

use crate::bodies::ThinPlate;
use crate::kernel::Kernel;
use crate::math::{Real, Vector};
use crate::neighbours::CellGrid;
use crate::particles::{Kind, Particles, NO_THIN};
use crate::physics::SphParams;
use rayon::prelude::*;

/// Sets P and ρ of every boundary particle of an Adami body from its fluid neighbours by
/// Adami's equation (the others, and the fluid, are left as they are).
/// `accel(i)` is the acceleration (m/s²) of boundary particle i. A particle of a thin plate
/// (`Particles::thin`, an index into `thin`) takes one value from the fluid on each side:
/// P and ρ from the side of the plate's normal, and `back[i]` = (P, ρ) from the other side
/// (`back` is left empty when there is no thin plate). With
/// [`SphParams::any_mirrored_wall_velocity`], `wall_vel[i]` is the velocity the laminar
/// viscosity sees of particle i: Adami's no-slip velocity 2 v_w − ṽ_f for the particles of
/// the bodies [`SphParams::mirrors_wall_velocity`] names (not of thin plates), v_i for
/// every other particle; otherwise `wall_vel` is left empty. Particles must be sorted by
/// `grid`, and the fluid pressures current. `buf` is scratch storage.
#[allow(clippy::too_many_arguments)]
pub fn apply<K: Kernel>(
    kernel: &K,
    params: &SphParams,
    grid: &CellGrid,
    p: &mut Particles,
    accel: impl Fn(usize, &Particles) -> Vector + Sync,
    thin: &[ThinPlate],
    buf: &mut Vec<[Real; 2]>,
    back: &mut Vec<(Real, Real)>,
    wall_vel: &mut Vec<Vector>,
) {
    let p_b = params.background_pressure;
    let extrapolated = |p: &Particles, i: usize| params.is_extrapolated(p.kind[i], p.body[i]);
    let supp2 = kernel.support() * kernel.support();
    let pr: &Particles = p;
    // Adami's sum over the fluid neighbours j of wall particle i that `keep(j)` admits,
    // with the wall normal n_w (into the fluid); P_b where there is none.
    let extrapolate = |i: usize, keep: &dyn Fn(usize) -> bool, n_w: Option<Vector>| -> Real {
        let rw = pr.pos[i];
        let vw = pr.vel[i];
        let body = params.gravity - accel(i, pr);
        let n_w = n_w.unwrap_or_else(|| {
            // The wall normal into the fluid, from the fluid neighbours' positions.
            let mut towards = Vector::ZERO;
            for nr in grid.neighbour_ranges(i) {
                let rw = rw + nr.offset;
                for j in nr.range {
                    let r_fw = pr.pos[j] - rw;
                    let r2 = r_fw.length_squared();
                    if pr.kind[j] == Kind::Fluid && r2 < supp2 && keep(j) {
                        towards += r_fw * kernel.w(r2.sqrt());
                    }
                }
            }
            towards.normalize_or_zero()
        });
        let mut num = 0.0;
        let mut den = 0.0;
        for nr in grid.neighbour_ranges(i) {
            let rw = rw + nr.offset;
            for j in nr.range {
                if pr.kind[j] != Kind::Fluid || !keep(j) {
                    continue;
                }
                let r_wf = rw - pr.pos[j];
                let r2 = r_wf.length_squared();
                if r2 >= supp2 {
                    continue;
                }
                let w = kernel.w(r2.sqrt());
                let u = (-(pr.vel[j] - vw).dot(n_w)).max(0.0);
                let c = params.phases[pr.phase[j] as usize].c0;
                let impact = pr.rho[j] * (3.0 * u).min(c) * u;
                num += (pr.press[j] + pr.rho[j] * body.dot(r_wf) + impact) * w;
                den += w;
            }
        }
        if den > 0.0 {
            (num / den).max(p_b)
        } else {
            p_b
        }
    };
    buf.clear();
    buf.par_extend((0..pr.len()).into_par_iter().with_min_len(256).map(|i| {
        if !extrapolated(pr, i) {
            return [pr.press[i], pr.press[i]];
        }
        match pr.thin[i] {
            NO_THIN => {
                let v = extrapolate(i, &|_| true, None);
                [v, v]
            }
            k => {
                let plate = &thin[k as usize];
                let front = extrapolate(i, &|j| plate.front(pr.pos[j]), Some(plate.normal));
                let rear = extrapolate(i, &|j| !plate.front(pr.pos[j]), Some(-plate.normal));
                [front, rear]
            }
        }
    }));
    wall_vel.clear();
    if params.any_mirrored_wall_velocity() {
        wall_vel.par_extend((0..pr.len()).into_par_iter().with_min_len(256).map(|i| {
            let vw = pr.vel[i];
            if !pr.kind[i].is_boundary()
                || pr.thin[i] != NO_THIN
                || !params.mirrors_wall_velocity(pr.body[i])
            {
                return vw;
            }
            let (mut num, mut den) = (Vector::ZERO, 0.0);
            for nr in grid.neighbour_ranges(i) {
                let rw = pr.pos[i] + nr.offset;
                for j in nr.range {
                    if pr.kind[j] != Kind::Fluid {
                        continue;
                    }
                    let r2 = rw.distance_squared(pr.pos[j]);
                    if r2 < supp2 {
                        let w = kernel.w(r2.sqrt());
                        num += pr.vel[j] * w;
                        den += w;
                    }
                }
            }
            if den > 0.0 {
                vw * 2.0 - num / den
            } else {
                vw
            }
        }));
    }
    let phases = &params.phases;
    back.clear();
    if !thin.is_empty() {
        back.par_extend((0..pr.len()).into_par_iter().with_min_len(1024).map(|i| {
            if extrapolated(pr, i) {
                let v = buf[i][1];
                (v, phases[pr.phase[i] as usize].eos.density(v - p_b))
            } else {
                (pr.press[i], pr.rho[i])
            }
        }));
    }
    let Particles {
        press,
        rho,
        kind,
        phase,
        body,
        ..
    } = p;
    press
        .par_iter_mut()
        .zip(rho.par_iter_mut())
        .zip(kind.par_iter())
        .zip(phase.par_iter())
        .zip(body.par_iter())
        .zip(buf.par_iter())
        .with_min_len(1024)
        .for_each(|(((((pw, rw), k), &ph), &b), new)| {
            if params.is_extrapolated(*k, b) {
                *pw = new[0];
                *rw = phases[ph as usize].eos.density(new[0] - p_b);
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::Tait;
    use crate::kernel::WendlandC2;
    use crate::particles::{NewParticle, ParticleScratch};
    use crate::physics::{BoundaryModel, PhaseParams};

    const DX: Real = 0.01;
    const RHO0: Real = 1000.0;

    fn params() -> SphParams {
        SphParams {
            h: 2.0 * DX,
            dx: DX,
            gravity: Vector::new(0.0, -9.81),
            phases: vec![PhaseParams {
                name: "water".into(),
                eos: Tait::from_sound_speed(RHO0, 20.0, 7.0),
                c0: 20.0,
                mu: 1e-3,
            }],
            boundary: BoundaryModel::Adami,
            ..SphParams::default()
        }
    }

    /// A water column of `nx` × `ny` lattice particles with hydrostatic pressure from its
    /// surface at y = ny dx, on four wall layers below y = 0 and left of x = 0 (the side
    /// wall rising 15 dx above the water).
    fn column(nx: usize, ny: usize, prm: &SphParams) -> Particles {
        column_moving(nx, ny, prm, Vector::ZERO)
    }

    /// [`column`] with every fluid particle moving at `v` (m/s).
    fn column_moving(nx: usize, ny: usize, prm: &SphParams, v: Vector) -> Particles {
        let mut p = Particles::default();
        let top = ny as Real * DX;
        let g = 9.81;
        let eos = &prm.phases[0].eos;
        let mut push = |x: Real, y: Real, kind: Kind| {
            let pr = if kind == Kind::Fluid {
                RHO0 * g * (top - y)
            } else {
                0.0
            };
            let rho = eos.density(pr);
            p.push(NewParticle {
                pos: Vector::new(x, y),
                vel: if kind == Kind::Fluid { v } else { Vector::ZERO },
                rho,
                mass: RHO0 * DX * DX,
                phase: 0,
                kind,
                body: 0,
            });
        };
        for i in -4..nx as i32 {
            for j in -4..ny as i32 + 15 {
                let (x, y) = ((i as Real + 0.5) * DX, (j as Real + 0.5) * DX);
                if i < 0 || j < 0 {
                    push(x, y, Kind::Boundary);
                } else if j < ny as i32 {
                    push(x, y, Kind::Fluid);
                }
            }
        }
        for i in 0..p.len() {
            let rho = p.rho[i];
            p.press[i] = prm.phases[0].eos.pressure(rho);
        }
        p
    }

    fn run(p: &mut Particles, prm: &SphParams, a: Vector) -> Vec<Vector> {
        let k = WendlandC2::new(prm.h);
        let mut grid = CellGrid::new(Vector::new(-0.1, -0.1), Vector::new(0.5, 0.5), k.support());
        let perm = grid.sort(&p.pos);
        p.reorder(perm, &mut ParticleScratch::default());
        let (mut buf, mut back, mut wall_vel) = (Vec::new(), Vec::new(), Vec::new());
        apply(
            &k,
            prm,
            &grid,
            p,
            |_, _| a,
            &[],
            &mut buf,
            &mut back,
            &mut wall_vel,
        );
        wall_vel
    }

    /// Under fluid moving at a uniform u the laminar viscosity sees a no-slip Adami bed
    /// moving at v_w as 2 v_w − u (so that the velocity at the wall line is v_w), a free-slip
    /// wall and the fluid at their own velocities; without a laminar viscosity nothing is
    /// mirrored.
    #[test]
    fn a_no_slip_adami_wall_mirrors_the_fluid_velocity_for_the_laminar_viscosity() {
        let mut prm = params();
        prm.laminar = crate::physics::LaminarModel::Morris;
        prm.boundary_of = vec![BoundaryModel::Adami, BoundaryModel::Adami];
        prm.free_slip = vec![false, true];
        let u = Vector::new(0.3, -0.1);
        let mut p = column_moving(20, 30, &prm, u);
        let v_w = Vector::new(0.1, 0.0);
        for i in 0..p.len() {
            if p.kind[i] == Kind::Boundary && p.pos[i].x < 0.0 && p.pos[i].y > 0.0 {
                p.body[i] = 1;
            } else if p.kind[i] == Kind::Boundary {
                p.vel[i] = v_w;
            }
        }
        let wall_vel = run(&mut p, &prm, Vector::ZERO);
        assert_eq!(wall_vel.len(), p.len());
        let (mut bed, mut side) = (0, 0);
        for i in 0..p.len() {
            let near = p.pos[i].y > -3.0 * DX && (0.05..0.15).contains(&p.pos[i].x);
            match (p.kind[i], p.body[i]) {
                (Kind::Fluid, _) => assert_eq!(wall_vel[i], p.vel[i]),
                (_, 1) => {
                    assert_eq!(wall_vel[i], Vector::ZERO);
                    side += 1;
                }
                _ if near => {
                    let want = v_w * 2.0 - u;
                    assert!((wall_vel[i] - want).length() < 1e-12, "{}", wall_vel[i]);
                    bed += 1;
                }
                _ => {}
            }
        }
        assert!(bed >= 20 && side > 100, "{bed} {side}");
        prm.laminar = crate::physics::LaminarModel::None;
        let mut p = column_moving(20, 30, &prm, u);
        assert!(run(&mut p, &prm, Vector::ZERO).is_empty());
    }

    /// Under a still column the bed takes the hydrostatic pressure of its own depth (the
    /// fluid pressure continued below y = 0), and the density that goes with it.
    #[test]
    fn bed_under_still_water_takes_the_hydrostatic_pressure_of_its_depth() {
        let prm = params();
        let mut p = column(20, 30, &prm);
        run(&mut p, &prm, Vector::ZERO);
        let top = 30.0 * DX;
        let mut checked = 0;
        for i in 0..p.len() {
            let (x, y) = (p.pos[i].x, p.pos[i].y);
            if p.kind[i] == Kind::Boundary && y < 0.0 && (0.05..0.15).contains(&x) && y > -0.02 {
                let exact = RHO0 * 9.81 * (top - y);
                let rel = (p.press[i] - exact).abs() / exact;
                assert!(
                    rel < 0.01,
                    "wall at y = {y}: P = {} against {exact}",
                    p.press[i]
                );
                let rho = prm.phases[0].eos.density(p.press[i]);
                assert!((p.rho[i] - rho).abs() < 1e-9);
                checked += 1;
            }
        }
        assert!(checked >= 10, "only {checked} wall particles checked");
    }

    /// A wall accelerating into the fluid at a (m/s²) adds ρ a d to its pressure; far from
    /// the fluid a wall keeps the background pressure, and walls above the water line are
    /// floored at it.
    #[test]
    fn wall_acceleration_enters_and_pressure_never_falls_below_background() {
        let prm = params();
        let mut p0 = column(20, 30, &prm);
        run(&mut p0, &prm, Vector::ZERO);
        let mut p1 = column(20, 30, &prm);
        let a = 2.0;
        run(&mut p1, &prm, Vector::new(a, 0.0));
        let mut checked = 0;
        for i in 0..p0.len() {
            let (x, y) = (p0.pos[i].x, p0.pos[i].y);
            if p0.kind[i] == Kind::Boundary && x < 0.0 && x > -0.02 && (0.1..0.2).contains(&y) {
                // same sorted order: same positions
                assert_eq!(p0.pos[i], p1.pos[i]);
                // r_wf · (−a e_x) > 0 for the side wall: about ρ a (|x| + a bit more)
                let extra = p1.press[i] - p0.press[i];
                let lo = RHO0 * a * x.abs();
                assert!(
                    extra > lo && extra < RHO0 * a * (x.abs() + 3.0 * DX),
                    "extra {extra} Pa at x = {x}"
                );
                checked += 1;
            }
            if p0.kind[i] == Kind::Boundary {
                assert!(p0.press[i] >= 0.0 && p0.rho[i] >= RHO0 - 1e-12);
            }
            if p0.kind[i] == Kind::Boundary && x < -0.03 && y > 0.35 {
                assert_eq!(p0.press[i], 0.0, "a wall far from the fluid keeps P_b");
            }
        }
        assert!(checked >= 5);
    }

    /// Fluid running into the bed at u adds ρ min(3u, c) u to the bed's pressure; fluid
    /// sliding along the bed adds nothing.
    #[test]
    fn impact_pressure_for_approaching_fluid_only() {
        let prm = params();
        let bed = |v: Vector| {
            let mut p = column_moving(20, 30, &prm, v);
            run(&mut p, &prm, Vector::ZERO);
            let (mut s, mut n) = (0.0, 0);
            for i in 0..p.len() {
                let (x, y) = (p.pos[i].x, p.pos[i].y);
                if p.kind[i] == Kind::Boundary
                    && (y + 0.5 * DX).abs() < 1e-9
                    && (0.05..0.15).contains(&x)
                {
                    s += p.press[i];
                    n += 1;
                }
            }
            assert!(n > 5);
            s / n as Real
        };
        let still = bed(Vector::ZERO);
        let u = 1.0;
        let down = bed(Vector::new(0.0, -u)) - still;
        let want = RHO0 * 3.0 * u * u;
        assert!(
            (down - want).abs() < 0.01 * want,
            "impact {down} Pa, want {want}"
        );
        let up = bed(Vector::new(0.0, u)) - still;
        let along = bed(Vector::new(u, 0.0)) - still;
        assert!(up.abs() < 1e-9 && along.abs() < 1e-6 * want, "{up} {along}");
        // Fast impacts are limited by the sound speed: ρ c u.
        let fast = bed(Vector::new(0.0, -10.0)) - still;
        assert!(
            (fast - RHO0 * 20.0 * 10.0).abs() < 0.01 * RHO0 * 200.0,
            "{fast}"
        );
    }

    /// A body with dynamic boundary particles keeps the density it evolved when the others
    /// take theirs from the fluid: the bed (group 0, Adami) takes the hydrostatic pressure,
    /// the side wall (group 1, dynamic) is left exactly as it was.
    #[test]
    fn only_adami_bodies_take_their_pressure_from_the_fluid() {
        let mut prm = params();
        prm.boundary = BoundaryModel::Dynamic;
        prm.boundary_of = vec![BoundaryModel::Adami, BoundaryModel::Dynamic];
        let mut p = column(20, 30, &prm);
        let marked = 1002.5;
        for i in 0..p.len() {
            if p.kind[i] == Kind::Boundary && p.pos[i].x < 0.0 && p.pos[i].y > 0.0 {
                p.body[i] = 1;
                p.rho[i] = marked;
                p.press[i] = prm.phases[0].eos.pressure(marked);
            }
        }
        run(&mut p, &prm, Vector::ZERO);
        let top = 30.0 * DX;
        let (mut side, mut bed) = (0, 0);
        for i in 0..p.len() {
            if p.kind[i] != Kind::Boundary {
                continue;
            }
            if p.body[i] == 1 {
                assert_eq!(p.rho[i], marked);
                assert_eq!(p.press[i], prm.phases[0].eos.pressure(marked));
                side += 1;
            } else if (0.05..0.15).contains(&p.pos[i].x) && p.pos[i].y > -0.02 {
                let exact = RHO0 * 9.81 * (top - p.pos[i].y);
                assert!((p.press[i] - exact).abs() < 0.01 * exact, "{}", p.press[i]);
                bed += 1;
            }
        }
        assert!(side > 100 && bed >= 10, "{side} {bed}");
    }
}
