//! Joints: a hinge (a pin) between two bodies, with an optional rotational spring and
//! damper. A boom's skirt hinged to its float, a flap hinged to the bed.
//!
//! A hinge keeps a point of one body on the same point of the other: with P_a and P_b the
//! hinge's positions on body a and body b (the same point at rest) the constraint is
//! g = P_b − P_a = 0, and the bodies stay free to turn about it. It is enforced on the
//! accelerations, as in multibody dynamics' index-1 form (Shabana 2013, *Dynamics of
//! Multibody Systems*, §6; the approach of Chrono, which DualSPHysics couples to for its
//! joints): the hinge's force λ (on body b, −λ on body a, N/m) is the one that makes the
//! hinge points' accelerations agree,
//!
//! a_b(P_b; λ) − a_a(P_a; λ) = −β² g,
//!
//! a_k(P; λ) = a_k⁰(P) + W_k (λ on k), the point acceleration of body k before the hinge
//! (from its loads, moorings and gravity: ā + α ẑ × r − ω² r, r = P − c_k) plus what λ adds:
//! (λ_x/m, λ_y/m) + (r × λ / I) ẑ × r, each term zero for a locked degree of freedom, a
//! held body or one that is not free (a fixed or prescribed body takes any force). The
//! right side is the position term of Baumgarte's stabilisation (Baumgarte 1972) at the
//! rate β = [`STABILISATION`]: the integrator's round-off and truncation leave the hinge
//! points apart by a little each step, and this keeps the gap from growing (it oscillates
//! at β about zero instead). Baumgarte's velocity term (2β ġ) is left out on purpose: the
//! Verlet scheme advances velocities by the leapfrog Vⁿ⁺¹ = Vⁿ⁻¹ + 2Δt Aⁿ, under which any
//! damping of the velocity is unstable between its Euler steps (measured: with an Euler
//! step every 1,000 steps the hinge of a pendulum came apart). Several joints that share a
//! body are solved together: one dense linear
//! system of 2 unknowns per joint, by Gaussian elimination with partial pivoting (a
//! direction that no free degree of freedom can move is left without force).
//!
//! **Rotational spring and damper**: on body b the moment
//! M = −k (θ_b − θ_a) − c (ω_b − ω_a) about the hinge, on body a −M (N·m/m), with θ the
//! angles from the pose each body was built in: the spring is relaxed as built. k in
//! N·m/rad and c in N·m·s/rad, per metre of width. k = c = 0 is a free hinge.

use crate::math::{Real, Vector};

/// Baumgarte's rate β (1/s): the hinge points' drift is pulled back within 1/β = 20 ms,
/// short beside a wave period and long beside a time step (β Δt ~ 10⁻² at the steps of
/// the shipped cases), so that the correction is stable in the explicit schemes.
pub const STABILISATION: Real = 50.0;

/// A hinge between two bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Name, unique in the case; the prefix of its columns in `diagnostics.csv`.
    pub name: String,
    /// The two bodies, by index (a, b).
    pub bodies: (usize, usize),
    /// The hinge at rest (m).
    pub at: Vector,
    /// Rotational spring k (N·m/rad per metre of width).
    pub stiffness: Real,
    /// Rotational damper c (N·m·s/rad per metre of width).
    pub damping: Real,
    /// The hinge's force on body b, as last computed (N/m; on body a its opposite).
    pub force: Vector,
    /// The spring and damper's moment on body b, as last computed (N·m/m).
    pub moment: Real,
    /// θ_b − θ_a, as last computed (rad).
    pub angle: Real,
    /// |P_b − P_a|, as last computed (m): how far the hinge has drifted open.
    pub gap: Real,
}

impl Joint {
    /// The spring and damper's moment on body b (N·m/m) at the relative angle `angle` (rad)
    /// and rate `rate` (rad/s).
    #[inline]
    pub fn spring_moment(&self, angle: Real, rate: Real) -> Real {
        -self.stiffness * angle - self.damping * rate
    }
}

/// One body at one side of a joint, as the solver sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Side {
    /// The body's index.
    pub body: usize,
    /// The hinge's position on it now (m).
    pub point: Vector,
    /// The acceleration of that point before the hinge acts (m/s²).
    pub accel: Vector,
    /// The body's centre of mass now (m): the point its moments are taken about.
    pub centre: Vector,
    /// Inverse mass along x and y and inverse moment of inertia (0 where it cannot move).
    pub w: [Real; 3],
}

impl Side {
    /// The acceleration (m/s²) that a force `f` (N/m) applied at `at` (m) gives the point
    /// `p` (m) of this body.
    #[inline]
    fn response(&self, p: Vector, at: Vector, f: Vector) -> Vector {
        let alpha = self.w[2] * (at - self.centre).perp_dot(f);
        Vector::new(self.w[0] * f.x, self.w[1] * f.y) + (p - self.centre).perp() * alpha
    }

    /// The change (dV/dt, dω/dt) of the body's rates from a force `f` (N/m) at its hinge.
    #[inline]
    pub fn kick(&self, f: Vector) -> (Vector, Real) {
        (
            Vector::new(self.w[0] * f.x, self.w[1] * f.y),
            self.w[2] * (self.point - self.centre).perp_dot(f),
        )
    }
}

/// The hinge forces λ_j (on each joint's body b, N/m) for joints with sides (a_j, b_j).
pub fn solve(rows: &[(Side, Side)]) -> Vec<Vector> {
    let n = 2 * rows.len();
    if n == 0 {
        return Vec::new();
    }
    let beta = STABILISATION;
    // A λ = r, with A's block (i, j) the response of joint i's relative acceleration to
    // a unit λ_j.
    let mut a = vec![0.0; n * n];
    let mut r = vec![0.0; n];
    for (i, (ai, bi)) in rows.iter().enumerate() {
        let g = bi.point - ai.point;
        let rhs = -g * (beta * beta) - (bi.accel - ai.accel);
        r[2 * i] = rhs.x;
        r[2 * i + 1] = rhs.y;
        for (j, (aj, bj)) in rows.iter().enumerate() {
            for col in 0..2 {
                let unit = if col == 0 { Vector::X } else { Vector::Y };
                let mut e = Vector::ZERO;
                // Joint i's side s sees joint j's side t when they are the same body:
                // λ_j acts with + on b_j and − on a_j; joint i's error is b_i − a_i.
                for (s, sign_s) in [(bi, 1.0), (ai, -1.0)] {
                    for (t, sign_t) in [(bj, 1.0), (aj, -1.0)] {
                        if s.body == t.body {
                            e += s.response(s.point, t.point, unit) * (sign_s * sign_t);
                        }
                    }
                }
                a[(2 * i) * n + 2 * j + col] = e.x;
                a[(2 * i + 1) * n + 2 * j + col] = e.y;
            }
        }
    }
    let x = eliminate(&mut a, &mut r, n);
    (0..rows.len())
        .map(|j| Vector::new(x[2 * j], x[2 * j + 1]))
        .collect()
}

/// Solves the n × n system `a` x = `r` (row-major, overwritten) by Gaussian elimination
/// with partial pivoting; an unknown whose column has no pivot above 10⁻¹² of the largest
/// entry is set to zero.
fn eliminate(a: &mut [Real], r: &mut [Real], n: usize) -> Vec<Real> {
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let tol = 1e-12 * scale;
    let mut pivot_row = vec![usize::MAX; n];
    let mut used = vec![false; n];
    for col in 0..n {
        let best = (0..n)
            .filter(|&i| !used[i])
            .max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()));
        let Some(p) = best else { break };
        if a[p * n + col].abs() <= tol || a[p * n + col].is_nan() {
            continue;
        }
        used[p] = true;
        pivot_row[col] = p;
        for i in 0..n {
            if used[i] {
                continue;
            }
            let f = a[i * n + col] / a[p * n + col];
            if f != 0.0 {
                for c in col..n {
                    a[i * n + c] -= f * a[p * n + c];
                }
                r[i] -= f * r[p];
            }
        }
    }
    let mut x = vec![0.0; n];
    for col in (0..n).rev() {
        let p = pivot_row[col];
        if p == usize::MAX {
            continue;
        }
        let mut s = r[p];
        for c in col + 1..n {
            s -= a[p * n + c] * x[c];
        }
        x[col] = s / a[p * n + col];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn side(body: usize, point: Vector, centre: Vector, w: [Real; 3]) -> Side {
        Side {
            body,
            point,
            accel: Vector::ZERO,
            centre,
            w,
        }
    }

    /// A plate hanging from a fixed hinge and pulled sideways at its centre: the hinge
    /// force makes the hinge point's acceleration zero, and it is what statics and the
    /// angular momentum about the hinge give.
    #[test]
    fn a_hinge_to_a_fixed_body_holds_its_point_still() {
        let (m, i_c, l) = (3.0, 0.25, 0.5);
        let hinge = Vector::new(0.0, 0.0);
        let c = Vector::new(0.0, -l);
        let f = Vector::new(2.0, 0.0);
        let mut b = side(1, hinge, c, [1.0 / m, 1.0 / m, 1.0 / i_c]);
        // Before the hinge: the pushed plate translates with f/m.
        b.accel = f / m;
        let a = side(0, hinge, Vector::ZERO, [0.0; 3]);
        let lambda = solve(&[(a, b)])[0];
        let (dv, dw) = b.kick(lambda);
        let acc_c = f / m + dv;
        let alpha = dw;
        // The hinge point's acceleration: that of the centre + α ẑ × (P − c).
        let acc_p = acc_c + (hinge - c).perp() * alpha;
        assert!(acc_p.length() < 1e-12, "{acc_p}");
        // About the hinge: (I_c + m l²) α = l f_x (counter-clockwise for +x at the foot).
        let expected = l * f.x / (i_c + m * l * l);
        assert!((alpha - expected).abs() < 1e-12, "{alpha} vs {expected}");
        // Linear momentum: m a_c = f + λ.
        assert!((acc_c * m - (f + lambda)).length() < 1e-12);
    }

    /// Two free bodies hinged together and pushed on one: they share one acceleration
    /// along the push when the push is through both centres' line, as one body of mass
    /// m_a + m_b.
    #[test]
    fn two_hinged_free_bodies_accelerate_as_one() {
        let (ma, mb) = (2.0, 6.0);
        let ca = Vector::new(0.0, 1.0);
        let cb = Vector::new(0.0, -1.0);
        let hinge = Vector::ZERO;
        let f = Vector::new(0.0, 4.0); // along the line of the centres
        let mut a = side(0, hinge, ca, [1.0 / ma, 1.0 / ma, 1.0]);
        let b = side(1, hinge, cb, [1.0 / mb, 1.0 / mb, 1.0]);
        a.accel = f / ma;
        let lambda = solve(&[(a, b)])[0];
        let (da, _) = a.kick(-lambda);
        let (db, wb) = b.kick(lambda);
        let acc_a = f / ma + da;
        let acc_b = db;
        let together = f / (ma + mb);
        assert!((acc_a - together).length() < 1e-12, "{acc_a}");
        assert!((acc_b - together).length() < 1e-12, "{acc_b}");
        assert!(wb.abs() < 1e-12);
    }

    /// A direction that nothing free can move gets no force: two immovable sides, and a
    /// body free only to turn hinged at its own centre.
    #[test]
    fn degenerate_directions_get_no_force() {
        let a = side(0, Vector::ZERO, Vector::ZERO, [0.0; 3]);
        let b = side(1, Vector::ZERO, Vector::new(0.0, -1.0), [0.0; 3]);
        assert_eq!(solve(&[(a, b)]), vec![Vector::ZERO]);
        let b = side(1, Vector::ZERO, Vector::ZERO, [0.0, 0.0, 1.0]);
        assert_eq!(solve(&[(a, b)]), vec![Vector::ZERO]);
    }

    /// Two joints sharing a body (a chain of three) are solved together: the middle
    /// body's hinges both hold.
    #[test]
    fn a_chain_of_hinges_is_solved_together() {
        let w = |m: Real, i: Real| [1.0 / m, 1.0 / m, 1.0 / i];
        let g = Vector::new(0.0, -9.81);
        let mut s1 = side(1, Vector::ZERO, Vector::new(0.3, -0.4), w(2.0, 0.1));
        let s1b = Vector::new(0.6, -0.8);
        let mut s2 = side(2, s1b, Vector::new(0.9, -0.8), w(1.0, 0.05));
        s1.accel = g;
        s2.accel = g;
        let fixed = side(0, Vector::ZERO, Vector::ZERO, [0.0; 3]);
        let mut s1_at_b = s1;
        s1_at_b.point = s1b;
        let l = solve(&[(fixed, s1), (s1_at_b, s2)]);
        // Body 1: hinge 0 gives +l0 at the origin, hinge 1 gives −l1 at s1b.
        let (d0, w0) = s1.kick(l[0]);
        let (d1, w1) = s1_at_b.kick(-l[1]);
        let a1 = g + d0 + d1;
        let alpha1 = w0 + w1;
        let (d2, alpha2) = s2.kick(l[1]);
        let a2 = g + d2;
        let at = |a: Vector, alpha: Real, c: Vector, p: Vector| a + (p - c).perp() * alpha;
        assert!(at(a1, alpha1, s1.centre, Vector::ZERO).length() < 1e-10);
        let p1 = at(a1, alpha1, s1.centre, s1b);
        let p2 = at(a2, alpha2, s2.centre, s1b);
        assert!((p1 - p2).length() < 1e-10, "{p1} vs {p2}");
    }

    /// A drifted hinge is pulled back: the relative acceleration asked is −β² g.
    #[test]
    fn a_drifted_hinge_is_pulled_back() {
        let a = side(0, Vector::ZERO, Vector::ZERO, [0.0; 3]);
        let b = side(
            1,
            Vector::new(0.001, 0.0),
            Vector::new(0.0, -1.0),
            [1.0, 1.0, 0.0],
        );
        let l = solve(&[(a, b)])[0];
        let (dv, _) = b.kick(l);
        let beta = STABILISATION;
        let want = -Vector::new(0.001, 0.0) * (beta * beta);
        assert!((dv - want).length() < 1e-12, "{dv} vs {want}");
    }
}
