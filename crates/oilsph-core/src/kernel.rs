//! Smoothing kernels W(r, h).
//!
//! Wendland C2 (Wendland 1995; the paper's equation 21), support 2h, q = r/h:
//!
//! W(q) = α_D (1 − q/2)⁴ (2q + 1),  α_2D = 7/(4π h²), α_3D = 21/(16π h³)  (1/m^D)
//!
//! Cubic spline (Monaghan & Lattanzio 1985), support 2h:
//!
//! W(q) = α_D { 1 − 3/2 q² + 3/4 q³ (q < 1); ¼ (2 − q)³ (1 ≤ q < 2) },
//! α_2D = 10/(7π h²), α_3D = 1/(π h³).
//!
//! The hot loop needs ∇_i W_ij = r_ij · F(r) with F(r) = (dW/dr)/r (1/m^(D+2)), so every
//! kernel exposes [`Kernel::f`] as well as [`Kernel::w`]. Constants are precomputed at
//! construction.

use crate::math::{Real, DIM};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Which kernel a case uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    /// Wendland C2 (default; the paper's kernel).
    #[default]
    Wendland,
    /// Monaghan's cubic B-spline.
    CubicSpline,
}

/// A radially symmetric smoothing kernel with compact support.
pub trait Kernel: Copy + Send + Sync {
    /// Support radius (m): W = 0 for r ≥ `support()`.
    fn support(&self) -> Real;
    /// Smoothing length h (m).
    fn h(&self) -> Real;
    /// W(r) (1/m^D).
    fn w(&self, r: Real) -> Real;
    /// F(r) = (dW/dr)/r (1/m^(D+2)); ∇_i W_ij = (r_i − r_j) F(|r_i − r_j|). Valid for r > 0.
    fn f(&self, r: Real) -> Real;
}

/// Wendland C2 kernel with support 2h.
#[derive(Clone, Copy, Debug)]
pub struct WendlandC2 {
    h: Real,
    inv_h: Real,
    alpha: Real,
    /// −5 α / h², the prefactor of F.
    f_pre: Real,
}

impl WendlandC2 {
    /// Kernel for smoothing length `h` (m).
    pub fn new(h: Real) -> Self {
        let alpha = if DIM == 2 {
            7.0 / (4.0 * PI * h * h)
        } else {
            21.0 / (16.0 * PI * h * h * h)
        };
        Self {
            h,
            inv_h: 1.0 / h,
            alpha,
            f_pre: -5.0 * alpha / (h * h),
        }
    }
}

impl Kernel for WendlandC2 {
    #[inline]
    fn support(&self) -> Real {
        2.0 * self.h
    }
    #[inline]
    fn h(&self) -> Real {
        self.h
    }
    #[inline]
    fn w(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        let a2 = a * a;
        self.alpha * a2 * a2 * (2.0 * q + 1.0)
    }
    #[inline]
    fn f(&self, r: Real) -> Real {
        // dW/dq = −5 q (1 − q/2)³ α, dW/dr = dW/dq / h, F = dW/dr / r = −5 α (1 − q/2)³ / h².
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        // Two products side by side rather than three in a row: the kernel ends the
        // longest chain of the pair loop (docs/performance.md).
        (self.f_pre * a) * (a * a)
    }
}

/// Cubic B-spline kernel with support 2h.
#[derive(Clone, Copy, Debug)]
pub struct CubicSpline {
    h: Real,
    inv_h: Real,
    alpha: Real,
}

impl CubicSpline {
    /// Kernel for smoothing length `h` (m).
    pub fn new(h: Real) -> Self {
        let alpha = if DIM == 2 {
            10.0 / (7.0 * PI * h * h)
        } else {
            1.0 / (PI * h * h * h)
        };
        Self {
            h,
            inv_h: 1.0 / h,
            alpha,
        }
    }
}

impl Kernel for CubicSpline {
    #[inline]
    fn support(&self) -> Real {
        2.0 * self.h
    }
    #[inline]
    fn h(&self) -> Real {
        self.h
    }
    #[inline]
    fn w(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q < 1.0 {
            self.alpha * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        } else if q < 2.0 {
            let b = 2.0 - q;
            self.alpha * 0.25 * b * b * b
        } else {
            0.0
        }
    }
    #[inline]
    fn f(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        // dW/dq: α(−3q + 9/4 q²) for q < 1, −¾ α (2 − q)² for 1 ≤ q < 2.
        let dwdq = if q < 1.0 {
            self.alpha * (-3.0 * q + 2.25 * q * q)
        } else if q < 2.0 {
            let b = 2.0 - q;
            -0.75 * self.alpha * b * b
        } else {
            return 0.0;
        };
        dwdq * self.inv_h / r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ W dA over the plane by polar quadrature (2D).
    fn integral<K: Kernel>(k: &K) -> Real {
        let n = 20_000;
        let dr = k.support() / n as Real;
        (0..n)
            .map(|i| {
                let r = (i as Real + 0.5) * dr;
                2.0 * PI * r * k.w(r) * dr
            })
            .sum()
    }

    #[test]
    fn kernels_are_normalised() {
        for h in [0.01, 0.3, 2.0] {
            assert!((integral(&WendlandC2::new(h)) - 1.0).abs() < 1e-6);
            assert!((integral(&CubicSpline::new(h)) - 1.0).abs() < 1e-6);
        }
    }

    fn check_gradient<K: Kernel>(k: &K) {
        let h = k.h();
        for i in 1..40 {
            let r = i as Real * 0.05 * h;
            let e = 1e-6 * h;
            let dwdr = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
            let f = k.f(r);
            assert!(
                (f * r - dwdr).abs() <= 1e-6 * k.w(0.0) / h,
                "r/h={}: F r = {}, dW/dr = {}",
                r / h,
                f * r,
                dwdr
            );
        }
        assert_eq!(k.w(2.0 * h), 0.0);
        assert_eq!(k.f(2.0 * h + 1e-9), 0.0);
    }

    #[test]
    fn kernel_gradients_match_finite_differences() {
        check_gradient(&WendlandC2::new(0.1));
        check_gradient(&CubicSpline::new(0.1));
    }

    #[test]
    fn wendland_matches_paper_form() {
        let h = 0.5;
        let k = WendlandC2::new(h);
        let q: Real = 0.7;
        let expect = 7.0 / (4.0 * PI * h * h) * (1.0 - q / 2.0).powi(4) * (2.0 * q + 1.0);
        assert!((k.w(q * h) - expect).abs() < 1e-14);
    }

    #[test]
    fn lattice_sum_is_close_to_one() {
        // Σ_j dx² W(r_ij) on a lattice with h = 1.3 dx approximates 1 (partition of unity).
        let dx = 0.1;
        let k = WendlandC2::new(1.3 * dx);
        let mut s = 0.0;
        for i in -5..=5 {
            for j in -5..=5 {
                let r = ((i * i + j * j) as Real).sqrt() * dx;
                s += dx * dx * k.w(r);
            }
        }
        // Wendland C2 is known to overshoot by about 1% at h = 1.3 dx.
        assert!((s - 1.0).abs() < 0.02, "sum {s}");
    }
}
