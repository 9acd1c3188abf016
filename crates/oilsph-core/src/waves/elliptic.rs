//! Complete elliptic integrals and Jacobi elliptic functions.
//!
//! # Equations
//!
//! Symbols (all dimensionless): m parameter (m = k², k the modulus),
//! m₁ = 1 − m complementary parameter, φ amplitude (rad), u argument.
//!
//! * Complete integrals of the first and second kind
//!   K(m) = ∫₀^{π/2} dθ / √(1 − m sin²θ),
//!   E(m) = ∫₀^{π/2} √(1 − m sin²θ) dθ.
//! * Arithmetic–geometric mean (A&S 17.6): a₀ = 1, b₀ = √m₁, c₀ = √m;
//!   a_{n+1} = (a_n + b_n)/2, b_{n+1} = √(a_n b_n),
//!   c_{n+1} = (a_n − b_n)/2 = c_n² / (4 a_{n+1}) (the second form avoids
//!   cancellation). Stop when c_N ≤ ε a_N. Then
//!   K = π / (2 a_N),  E = K (1 − Σ),  Σ = Σ_{n=0}^{N} 2^{n−1} c_n².
//!   For m > ½ the form E = K (1 − Σ) cancels (Σ → 1 as m → 1); there E is
//!   obtained from Legendre's relation (A&S 17.3.13)
//!   E K′ + E′ K − K K′ = π/2 with K′ = K(m₁), E′ = E(m₁) from the AGM of
//!   the complementary parameter (c₀′² = m₁):  E = π/(2K′) + K Σ′.
//! * Jacobi elliptic functions (A&S 16.1): u = ∫₀^φ dθ / √(1 − m sin²θ),
//!   sn(u|m) = sin φ, cn(u|m) = cos φ, dn(u|m) = √(1 − m sn²).
//!   Computed by the descending Landen / AGM method (A&S 16.4): with the same
//!   AGM sequence, φ_N = 2^N a_N u and
//!   φ_{n−1} = ½ [φ_n + arcsin((c_n / a_n) sin φ_n)],  n = N … 1;
//!   sn = sin φ₀, cn = cos φ₀, and dn = √(m₁ + m cn²) (equal to
//!   √(1 − m sn²), but accurate also where dn ≈ cn ≈ 0 for m → 1).
//!   The argument is first reduced modulo the real period 4K.
//! * Limits: m = 0 gives sn = sin u, cn = cos u, dn = 1; m = 1 gives
//!   sn = tanh u, cn = dn = sech u (both handled exactly).
//!
//! Everything is available in terms of the complementary parameter m₁
//! ([`ellipke_complement`], [`jacobi_complement`]) so that parameters
//! extremely close to 1 (m = 1 − 10⁻¹², as in cnoidal waves near the solitary
//! limit) keep full relative precision in m₁.
//!
//! Accuracy: K, E to ~1e-15 relative; sn, cn, dn to a few 1e-15 absolute for
//! |u| up to several periods.
//!
//! # References
//!
//! * M. Abramowitz, I. A. Stegun (1964), *Handbook of Mathematical
//!   Functions*, NBS AMS 55: §16.4 (AGM method for sn, cn, dn), §17.6 (AGM
//!   for K and E), Table 17.1 (values of K and E), 16.15 and 17.3.26 (m → 1).
//! * Reference values of sn, cn, dn used in the tests were generated with
//!   Mathematica's `JacobiSN/CN/DN`, as tabulated in J. Burkardt's
//!   `test_values` library.

use std::f64::consts::PI;

/// Maximum number of AGM steps (convergence is quadratic; even
/// m₁ = 1e-300 needs fewer than 15).
const MAX_AGM: usize = 40;

/// The AGM sequence a_n, c_n, n = 0..=len.
struct Agm {
    a: [f64; MAX_AGM + 1],
    c: [f64; MAX_AGM + 1],
    len: usize,
}

/// AGM of (1, √m₁) with c₀ = √m; requires 0 ≤ m ≤ 1, m₁ = 1 − m > 0.
fn agm(m: f64, m1: f64) -> Agm {
    let mut a = [0.0; MAX_AGM + 1];
    let mut c = [0.0; MAX_AGM + 1];
    a[0] = 1.0;
    c[0] = m.sqrt();
    let mut b = m1.sqrt();
    let mut n = 0;
    while c[n] > f64::EPSILON * a[n] && n < MAX_AGM {
        let a_next = 0.5 * (a[n] + b);
        b = (a[n] * b).sqrt();
        c[n + 1] = c[n] * c[n] / (4.0 * a_next);
        a[n + 1] = a_next;
        n += 1;
    }
    Agm { a, c, len: n }
}

/// `true` when m and m₁ are a valid (parameter, complement) pair.
fn valid(m: f64, m1: f64) -> bool {
    (0.0..=1.0).contains(&m) && (0.0..=1.0).contains(&m1)
}

/// Σ_{n=0}^{N} 2^{n−1} c_n² of an AGM sequence.
fn agm_sum(s: &Agm) -> f64 {
    let mut sum = 0.0;
    let mut pow = 0.5; // 2^{n-1}
    for n in 0..=s.len {
        sum += pow * s.c[n] * s.c[n];
        pow *= 2.0;
    }
    sum
}

/// K and E from (m, m₁), m₁ = 1 − m supplied separately for precision.
///
/// For m ≤ ½, E = K (1 − Σ). For m > ½ this would cancel (Σ → 1 as m → 1),
/// so E is taken from Legendre's relation E K′ + E′ K − K K′ = π/2 with the
/// complementary AGM (K′ = K(m₁), K′ − E′ = K′ Σ′):  E = π/(2K′) + K Σ′,
/// a sum of positive terms.
fn ke(m: f64, m1: f64) -> (f64, f64) {
    if !valid(m, m1) {
        return (f64::NAN, f64::NAN);
    }
    if m1 == 0.0 {
        return (f64::INFINITY, 1.0);
    }
    let s = agm(m, m1);
    let k = PI / (2.0 * s.a[s.len]);
    if m <= 0.5 {
        return (k, k * (1.0 - agm_sum(&s)));
    }
    let sc = agm(m1, m);
    let kc = PI / (2.0 * sc.a[sc.len]);
    (k, PI / (2.0 * kc) + k * agm_sum(&sc))
}

/// Complete elliptic integrals (K(m), E(m)) for parameter 0 ≤ m ≤ 1
/// (m = k²). K(1) = ∞, E(1) = 1; NaN outside [0, 1].
///
/// For m very close to 1 use [`ellipke_complement`] with m₁ = 1 − m.
pub fn ellipke(m: f64) -> (f64, f64) {
    ke(m, 1.0 - m)
}

/// Complete elliptic integrals (K, E) at parameter m = 1 − `m1`, given the
/// complementary parameter 0 ≤ m₁ ≤ 1 directly (full relative precision for
/// tiny m₁). NaN outside [0, 1].
pub fn ellipke_complement(m1: f64) -> (f64, f64) {
    ke(1.0 - m1, m1)
}

/// Complete elliptic integral of the first kind K(m), 0 ≤ m ≤ 1.
pub fn ellipk(m: f64) -> f64 {
    ellipke(m).0
}

/// Complete elliptic integral of the second kind E(m), 0 ≤ m ≤ 1.
pub fn ellipe(m: f64) -> f64 {
    ellipke(m).1
}

/// Values of the three Jacobi elliptic functions at one (u | m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobi {
    /// sn(u | m) = sin φ.
    pub sn: f64,
    /// cn(u | m) = cos φ.
    pub cn: f64,
    /// dn(u | m) = √(1 − m sn²).
    pub dn: f64,
}

impl Jacobi {
    const NAN: Jacobi = Jacobi {
        sn: f64::NAN,
        cn: f64::NAN,
        dn: f64::NAN,
    };
}

fn jacobi_impl(u: f64, m: f64, m1: f64) -> Jacobi {
    if !valid(m, m1) || !u.is_finite() {
        return Jacobi::NAN;
    }
    if m == 0.0 {
        let (sn, cn) = u.sin_cos();
        return Jacobi { sn, cn, dn: 1.0 };
    }
    if m1 == 0.0 {
        let sech = 1.0 / u.cosh();
        return Jacobi {
            sn: u.tanh(),
            cn: sech,
            dn: sech,
        };
    }
    let s = agm(m, m1);
    let n = s.len;
    let quarter = PI / (2.0 * s.a[n]);
    // Reduce modulo the real period 4K.
    let period = 4.0 * quarter;
    let ur = u - period * (u / period).round();
    let mut phi = (1u64 << n) as f64 * s.a[n] * ur;
    for j in (1..=n).rev() {
        let arg = (s.c[j] / s.a[j] * phi.sin()).clamp(-1.0, 1.0);
        phi = 0.5 * (phi + arg.asin());
    }
    let (sn, cn) = phi.sin_cos();
    Jacobi {
        sn,
        cn,
        dn: (m1 + m * cn * cn).sqrt(),
    }
}

/// Jacobi elliptic functions sn, cn, dn (u | m) for real u and 0 ≤ m ≤ 1
/// (all NaN otherwise).
///
/// For m very close to 1 use [`jacobi_complement`].
pub fn jacobi(u: f64, m: f64) -> Jacobi {
    jacobi_impl(u, m, 1.0 - m)
}

/// Jacobi elliptic functions at parameter m = 1 − `m1`, given the
/// complementary parameter 0 ≤ m₁ ≤ 1 directly.
pub fn jacobi_complement(u: f64, m1: f64) -> Jacobi {
    jacobi_impl(u, 1.0 - m1, m1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1.0)
    }

    #[test]
    fn k_and_e_match_abramowitz_stegun_table_17_1() {
        // (m, K(m) [15 digits], E(m) [10 digits]) from A&S Table 17.1.
        let table = [
            (0.0, PI / 2.0, PI / 2.0),
            (0.01, 1.574_745_561_517_356, 1.566_861_942),
            (0.1, 1.612_441_348_720_219, 1.530_757_637),
            (0.2, 1.659_623_598_610_528, 1.489_035_058),
            (0.5, 1.854_074_677_301_372, 1.350_643_881),
            (0.9, 2.578_092_113_348_173, 1.104_774_733),
            (0.99, 3.695_637_362_989_875, 1.015_993_546),
        ];
        for (m, k, e) in table {
            let (kk, ee) = ellipke(m);
            assert!(close(kk, k, 2e-15), "K({m}) = {kk:.16}, table {k}");
            assert!(close(ee, e, 1.5e-9), "E({m}) = {ee:.16}, table {e}");
            assert_eq!(ellipk(m), kk);
            assert_eq!(ellipe(m), ee);
        }
        // High-precision E values.
        assert!(close(ellipe(0.5), 1.350_643_881_047_675, 2e-15));
        assert!(close(ellipe(0.9), 1.104_774_732_704_073, 2e-15));
    }

    #[test]
    fn legendre_relation() {
        // E K' + E' K − K K' = π/2, with K' = K(1 − m).
        for &m in &[1e-12, 1e-6, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.999] {
            let (k, e) = ellipke(m);
            let (kp, ep) = ellipke_complement(m);
            let lhs = e * kp + ep * k - k * kp;
            assert!((lhs - PI / 2.0).abs() < 2e-14, "m={m}: {lhs}");
        }
    }

    #[test]
    fn near_one_asymptotics() {
        // A&S 17.3.26/17.3.36: K ≈ Λ + (m1/4)(Λ − 1), E ≈ 1 + (m1/2)(Λ − 1/2),
        // Λ = ln(4/√m1), error O(m1² Λ).
        for &m1 in &[1e-12, 1e-20, 1e-100, 1e-300] {
            let lam = (4.0 / f64::sqrt(m1)).ln();
            let (k, e) = ellipke_complement(m1);
            let k_as = lam + 0.25 * m1 * (lam - 1.0);
            let e_as = 1.0 + 0.5 * m1 * (lam - 0.5);
            assert!(close(k, k_as, 4e-15), "m1={m1}: K={k} vs {k_as}");
            assert!(close(e, e_as, 4e-15), "m1={m1}: E={e} vs {e_as}");
        }
        assert_eq!(ellipke(1.0), (f64::INFINITY, 1.0));
        assert!(ellipk(-0.1).is_nan() && ellipe(1.1).is_nan());
    }

    #[test]
    fn jacobi_matches_reference_values() {
        // (u, m, sn, cn, dn): Mathematica values (Burkardt's test_values).
        let table = [
            (
                0.1,
                0.5,
                0.099_750_685_474_624_84,
                0.995_012_462_609_058_2,
                0.997_509_348_514_424_3,
            ),
            (
                0.2,
                0.5,
                0.198_021_742_981_970_4,
                0.980_197_627_678_409_8,
                0.990_148_319_522_48,
            ),
            (
                0.5,
                0.5,
                0.470_750_473_655_657_3,
                0.882_266_394_890_440_3,
                0.942_972_425_777_385_7,
            ),
            (
                1.0,
                0.5,
                0.803_001_824_895_643_9,
                0.595_976_567_672_140_7,
                0.823_161_001_631_596_3,
            ),
            (
                2.0,
                0.5,
                0.994_662_325_358_017_7,
                -0.103_183_615_527_761_8,
                0.710_861_047_784_087_3,
            ),
        ];
        for (u, m, sn, cn, dn) in table {
            let j = jacobi(u, m);
            assert!((j.sn - sn).abs() < 2e-15, "sn({u}|{m}) = {}", j.sn);
            assert!((j.cn - cn).abs() < 2e-15, "cn({u}|{m}) = {}", j.cn);
            assert!((j.dn - dn).abs() < 2e-15, "dn({u}|{m}) = {}", j.dn);
            // Odd / even symmetry.
            let jm = jacobi(-u, m);
            assert!((jm.sn + sn).abs() < 2e-15 && (jm.cn - cn).abs() < 2e-15);
        }
    }

    #[test]
    fn limits_m0_and_m1() {
        for &u in &[-3.0, -0.5, 0.0, 0.1, 1.0, 2.0, 4.0, 10.0] {
            let j = jacobi(u, 0.0);
            assert!((j.sn - f64::sin(u)).abs() < 1e-15 && (j.cn - f64::cos(u)).abs() < 1e-15);
            assert_eq!(j.dn, 1.0);
            let j = jacobi(u, 1.0);
            let sech = 1.0 / f64::cosh(u);
            assert!((j.sn - f64::tanh(u)).abs() < 1e-15);
            assert!((j.cn - sech).abs() < 1e-15 && (j.dn - sech).abs() < 1e-15);
            // Continuity into the limits.
            let j = jacobi(u, 1e-12);
            assert!((j.sn - f64::sin(u)).abs() < 1e-11 && (j.cn - f64::cos(u)).abs() < 1e-11);
            // (the O(m1) correction grows like m1 e^{2u}/16, so only moderate u).
            if u.abs() <= 2.0 {
                let j = jacobi_complement(u, 1e-14);
                assert!((j.sn - f64::tanh(u)).abs() < 1e-13 && (j.cn - sech).abs() < 1e-13);
            }
        }
        // A&S 16.15 (m → 1): cn ≈ sech u − (m1/4)(sinh u cosh u − u) tanh u sech u.
        let (u, m1) = (1.5_f64, 1e-6);
        let corr = 0.25 * m1 * (u.sinh() * u.cosh() - u) * u.tanh() / u.cosh();
        let cn = jacobi_complement(u, m1).cn;
        assert!((cn - (1.0 / u.cosh() - corr)).abs() < 1e-11, "{cn}");
        assert!(jacobi(0.3, 1.5).sn.is_nan() && jacobi(f64::NAN, 0.5).cn.is_nan());
    }

    #[test]
    fn identities_hold_everywhere() {
        let m1s = [1.0, 0.9, 0.5, 0.1, 1e-3, 1e-6, 1e-12, 1e-16, 1e-30];
        for &m1 in &m1s {
            let m = 1.0 - m1;
            let (k, _) = ellipke_complement(m1);
            for i in -40..=40 {
                let u = i as f64 * 0.137 * k;
                let j = jacobi_complement(u, m1);
                let r1 = j.sn * j.sn + j.cn * j.cn - 1.0;
                let r2 = j.dn * j.dn + m * j.sn * j.sn - 1.0;
                assert!(
                    r1.abs() < 4e-15 && r2.abs() < 4e-15,
                    "m1={m1} u={u}: {r1:e} {r2:e}"
                );
                // Period 4K (sn, cn) and 2K (dn).
                let jp = jacobi_complement(u + 4.0 * k, m1);
                assert!((jp.sn - j.sn).abs() < 1e-13 && (jp.cn - j.cn).abs() < 1e-13);
                let jh = jacobi_complement(u + 2.0 * k, m1);
                assert!((jh.sn + j.sn).abs() < 1e-13 && (jh.cn + j.cn).abs() < 1e-13);
                assert!((jh.dn - j.dn).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn quarter_and_half_quarter_period() {
        for &m1 in &[0.9, 0.5, 0.2, 1e-3, 1e-8, 1e-12] {
            let (k, _) = ellipke_complement(m1);
            let kp = m1.sqrt(); // complementary modulus k'
            let j = jacobi_complement(k, m1);
            assert!((j.sn - 1.0).abs() < 1e-15, "sn(K) = {}", j.sn);
            assert!(j.cn.abs() < 1e-14, "cn(K) = {}", j.cn);
            assert!((j.dn - kp).abs() < 1e-14 * kp.max(1e-2), "dn(K) = {}", j.dn);
            let j = jacobi_complement(2.0 * k, m1);
            assert!(j.sn.abs() < 1e-14 && (j.cn + 1.0).abs() < 1e-15 && (j.dn - 1.0).abs() < 1e-15);
            // A&S 16.5: sn(K/2) = 1/√(1+k'), cn(K/2) = √(k'/(1+k')), dn(K/2) = √k'.
            let j = jacobi_complement(0.5 * k, m1);
            assert!((j.sn - 1.0 / (1.0 + kp).sqrt()).abs() < 1e-14);
            assert!((j.cn - (kp / (1.0 + kp)).sqrt()).abs() < 1e-14);
            assert!((j.dn - kp.sqrt()).abs() < 1e-14);
        }
    }

    #[test]
    fn derivatives_match_definitions() {
        // d sn/du = cn dn, d cn/du = −sn dn, d dn/du = −m sn cn.
        let h = 1e-5;
        for &m in &[0.3, 0.8, 0.999_999] {
            for i in 0..20 {
                let u = -2.0 + 0.31 * i as f64;
                let (p, q, j) = (jacobi(u + h, m), jacobi(u - h, m), jacobi(u, m));
                let ds = (p.sn - q.sn) / (2.0 * h);
                let dc = (p.cn - q.cn) / (2.0 * h);
                let dd = (p.dn - q.dn) / (2.0 * h);
                assert!((ds - j.cn * j.dn).abs() < 1e-9);
                assert!((dc + j.sn * j.dn).abs() < 1e-9);
                assert!((dd + m * j.sn * j.cn).abs() < 1e-9);
            }
        }
    }
}
