//! Piston wave-paddle motions X(t) with exact velocities U(t) = dX/dt.
//!
//! # Equations
//!
//! Symbols: t time (s); X(t) paddle displacement from its start position
//! (m, positive into the flume); U(t) = dX/dt paddle velocity (m s⁻¹);
//! S full stroke (m); σ = 2π/T (rad s⁻¹); H wave height (m); d depth (m);
//! g gravity (m s⁻²); c wave celerity (m s⁻¹); η(x, t) target surface
//! elevation (m).
//!
//! * [`RegularPaddle`] (linear theory): X = (S/2) sin σt,
//!   U = (S/2) σ cos σt, with S = H / (H/S)_Biesel and
//!   H/S = 2 (cosh 2kd − 1)/(sinh 2kd + 2kd) (Biesel & Suquet 1951), k from
//!   σ² = g k tanh kd (see [`super::dispersion`]).
//! * Goring's method (Goring 1978): a depth-uniform paddle velocity equal to
//!   the depth-averaged fluid velocity of a long wave of permanent form,
//!   dX/dt = c η(X, t) / (d + η(X, t)).
//!   - [`CnoidalPaddle`]: η from first-order cnoidal theory
//!     ([`super::cnoidal`]). A common concern is that the paddle drifts over a
//!     period; it is customary to remove the mean velocity ū,
//!     dX/dt = c η/(d + η) − ū, and this is done here by a secant (shooting)
//!     iteration on ū so that X(T) = X(0) = 0, which makes the motion
//!     exactly T-periodic and C¹ across period boundaries. For a
//!     permanent-form wave the drift is in fact zero: with ξ = X − c t,
//!     dξ/dt = −c d/(d + η), hence dX = −η dξ / d; ξ traverses one
//!     wavelength in exactly L/c = T because ⟨η⟩ = 0, and ∮ η dξ = 0. So ū
//!     comes out at round-off level (~1e-15 m s⁻¹), and the stroke is
//!     S = (1/d) ∫_{η>0} η dξ over one wavelength (checked in the tests).
//!     The phase is chosen such that the paddle starts (t = 0) under a
//!     trough: η(x, t) = η_cn(x, t − T/2).
//!   - [`StreamFunctionPaddle`]: the same periodic motion with η and c of the
//!     fully nonlinear steady wave ([`super::stream_function`]). For a steady wave
//!     with no net flux the section flux is exactly q = c η, so c η/(d + η) is the
//!     exact depth-averaged velocity (the "ad-hoc unified" generation of Zhang &
//!     Schäffer 2007); fed a first-order cnoidal η, a steep wave (H/d ≈ 0.3) comes
//!     out with free second and third harmonics instead.
//!   - [`SolitaryPaddle`]: η = H sech²(κ (c t − X − x₀)),
//!     κ = √(3H / (4d³)), c = √(g (d + H)); nominal stroke
//!     S = 2H/(κd) = √(16 H d / 3); duration
//!     τ = (2 / (κ c)) (3.8 + H/d) and x₀ = 3.8/κ, so the motion runs from
//!     κ(ct − X − x₀) = −3.8 to +3.8 (η/H = 4 sech² 3.8 ≈ 2·10⁻³ at both
//!     ends). X = 0 for t ≤ 0 and X = X(τ) for t ≥ τ; the velocity jumps by
//!     ≈ 2·10⁻³ c H/d at t = 0 and t = τ (inherent to Goring's truncation).
//!     By the same identity dX = −η dξ/d, the actual displacement is
//!     X(τ) = (H/(κd)) [tanh 3.8 + tanh θ_e], θ_e = 3.8 + κ (S − X(τ)),
//!     i.e. X(τ) ≈ 0.999 S.
//!
//!   The ODE is integrated once at construction with classical fourth-order
//!   Runge–Kutta on a uniform grid; at each knot tᵢ the exact right-hand side
//!   gives Uᵢ, and (tᵢ, Xᵢ, Uᵢ) define a cubic Hermite spline, so the
//!   returned U is the exact derivative of the returned X.
//! * [`TablePaddle`]: (tᵢ, Xᵢ) samples (e.g. from a laboratory paddle log),
//!   cubic Hermite with slopes either from local parabolas (C¹, exact for
//!   quadratics) or by the monotone Fritsch–Carlson/Fritsch–Butland rule
//!   (no overshoot; as in PCHIP), or with user-given velocities.
//! * [`Ramp`]: smooth start-up r(t) = ½ (1 − cos(π t / T_r)) for
//!   0 ≤ t < T_r (0 before, 1 after), applied to the displacement:
//!   X_r = r X, U_r = r U + r′ X, r′ = (π / (2T_r)) sin(π t / T_r).
//!
//! Cubic Hermite segment [tᵢ, tᵢ₊₁], h = tᵢ₊₁ − tᵢ, s = (t − tᵢ)/h:
//! X = (2s³ − 3s² + 1) Xᵢ + (s³ − 2s² + s) h Uᵢ + (−2s³ + 3s²) Xᵢ₊₁
//! + (s³ − s²) h Uᵢ₊₁, and U = dX/dt analytically.
//!
//! # References
//!
//! * F. Biesel, F. Suquet (1951), La Houille Blanche 6, 147–165.
//! * D. G. Goring (1978), *Tsunamis — the propagation of long waves onto a
//!   shelf*, PhD thesis, California Institute of Technology, Report KH-R-38.
//! * F. N. Fritsch, R. E. Carlson (1980), *Monotone piecewise cubic
//!   interpolation*, SIAM J. Numer. Anal. 17, 238–246; F. N. Fritsch,
//!   J. Butland (1984), SIAM J. Sci. Stat. Comput. 5, 300–304.
//! * H. Zhang, H. A. Schäffer (2007), *Approximate stream function wavemaker
//!   theory for highly non-linear waves in wave flumes*, Ocean Eng. 34, 1290–1302.
//! * Rostami Hosseinkhani et al. (2018) — piston paddle for regular, cnoidal
//!   and solitary waves in the oil-under-waves flume.

use super::cnoidal::CnoidalWave;
use super::dispersion::LinearWave;
use super::error::{positive, WaveError};
use super::stream_function::StreamFunctionWave;
use std::f64::consts::PI;

/// A prescribed horizontal motion of a piston paddle.
pub trait PaddleMotion {
    /// Paddle displacement X(t) (m) at time `t` (s).
    fn position(&self, t: f64) -> f64;
    /// Paddle velocity U(t) = dX/dt (m s⁻¹) at time `t` (s).
    fn velocity(&self, t: f64) -> f64;
}

impl<M: PaddleMotion + ?Sized> PaddleMotion for Box<M> {
    fn position(&self, t: f64) -> f64 {
        (**self).position(t)
    }
    fn velocity(&self, t: f64) -> f64 {
        (**self).velocity(t)
    }
}

impl<M: PaddleMotion + ?Sized> PaddleMotion for &M {
    fn position(&self, t: f64) -> f64 {
        (**self).position(t)
    }
    fn velocity(&self, t: f64) -> f64 {
        (**self).velocity(t)
    }
}

/// Cubic Hermite spline through (tᵢ, Xᵢ) with slopes Uᵢ.
#[derive(Debug, Clone, PartialEq)]
struct Hermite {
    t: Vec<f64>,
    x: Vec<f64>,
    v: Vec<f64>,
    /// Knot spacing when the knots are uniform.
    uniform_dt: Option<f64>,
}

impl Hermite {
    fn segment(&self, t: f64) -> usize {
        let last = self.t.len() - 2;
        match self.uniform_dt {
            Some(dt) => {
                let i = ((t - self.t[0]) / dt).floor();
                if i <= 0.0 {
                    0
                } else {
                    (i as usize).min(last)
                }
            }
            None => self
                .t
                .partition_point(|&k| k <= t)
                .saturating_sub(1)
                .min(last),
        }
    }

    /// (X, U) at t (cubic extrapolation outside the knots; callers clamp).
    fn eval(&self, t: f64) -> (f64, f64) {
        let i = self.segment(t);
        let h = self.t[i + 1] - self.t[i];
        let s = (t - self.t[i]) / h;
        let (x0, x1, v0, v1) = (self.x[i], self.x[i + 1], self.v[i] * h, self.v[i + 1] * h);
        let s2 = s * s;
        let s3 = s2 * s;
        let x = (2.0 * s3 - 3.0 * s2 + 1.0) * x0
            + (s3 - 2.0 * s2 + s) * v0
            + (-2.0 * s3 + 3.0 * s2) * x1
            + (s3 - s2) * v1;
        let dx = (6.0 * s2 - 6.0 * s) * x0
            + (3.0 * s2 - 4.0 * s + 1.0) * v0
            + (-6.0 * s2 + 6.0 * s) * x1
            + (3.0 * s2 - 2.0 * s) * v1;
        (x, dx / h)
    }

    fn first(&self) -> (f64, f64) {
        (self.t[0], self.x[0])
    }

    fn last(&self) -> (f64, f64) {
        let n = self.t.len() - 1;
        (self.t[n], self.x[n])
    }
}

/// Integrates dX/dt = f(t, X) with RK4 on `steps` uniform steps of [0, t_end]
/// from X(0) = 0; returns the Hermite table (knots, X, exact f at knots).
fn rk4_table(f: &dyn Fn(f64, f64) -> f64, t_end: f64, steps: usize) -> Hermite {
    let dt = t_end / steps as f64;
    let mut t = Vec::with_capacity(steps + 1);
    let mut x = Vec::with_capacity(steps + 1);
    let mut v = Vec::with_capacity(steps + 1);
    let mut xi = 0.0;
    for i in 0..=steps {
        let ti = i as f64 * dt;
        let k1 = f(ti, xi);
        t.push(ti);
        x.push(xi);
        v.push(k1);
        if i == steps {
            break;
        }
        let k2 = f(ti + 0.5 * dt, xi + 0.5 * dt * k1);
        let k3 = f(ti + 0.5 * dt, xi + 0.5 * dt * k2);
        let k4 = f(ti + dt, xi + dt * k3);
        xi += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    Hermite {
        t,
        x,
        v,
        uniform_dt: Some(dt),
    }
}

fn check_steps(steps: usize) -> Result<(), WaveError> {
    if steps < 16 {
        return Err(WaveError::InvalidParameter {
            name: "steps",
            value: steps as f64,
            reason: "need at least 16 integration steps",
        });
    }
    Ok(())
}

/// Regular piston motion X = (S/2) sin(σt + φ) + a₂ sin 2(σt + φ): linear (a₂ = 0) or with
/// Madsen's second-order correction ([`RegularPaddle::second_order`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularPaddle {
    /// Full stroke S (m) of the first harmonic; the paddle moves between −S/2 and +S/2 when
    /// a₂ = 0.
    pub stroke: f64,
    /// Angular frequency σ = 2π/T (rad s⁻¹).
    pub omega: f64,
    /// Phase φ (rad).
    pub phase: f64,
    /// Amplitude a₂ (m) of the second harmonic sin 2(σt + φ); 0 for linear generation.
    pub second: f64,
}

impl RegularPaddle {
    /// Motion with a given full stroke S (m) and period T (s).
    ///
    /// # Errors
    ///
    /// [`WaveError::InvalidParameter`] unless S ≥ 0 and T > 0 are finite.
    pub fn from_stroke(stroke: f64, period: f64) -> Result<Self, WaveError> {
        if !(stroke.is_finite() && stroke >= 0.0) {
            return Err(WaveError::InvalidParameter {
                name: "stroke",
                value: stroke,
                reason: "must be finite and >= 0",
            });
        }
        positive("period", period)?;
        Ok(Self {
            stroke,
            omega: 2.0 * PI / period,
            phase: 0.0,
            second: 0.0,
        })
    }

    /// The same motion with phase φ (rad).
    pub fn with_phase(self, phase: f64) -> Self {
        Self { phase, ..self }
    }

    /// Motion generating a linear wave of height H (m) and period T (s) in
    /// depth d (m), gravity g (m s⁻²): S = H / (H/S)_Biesel.
    ///
    /// # Errors
    ///
    /// [`WaveError::InvalidParameter`] for non-finite or non-positive inputs.
    pub fn from_height(height: f64, period: f64, depth: f64, g: f64) -> Result<Self, WaveError> {
        positive("height", height)?;
        let wave = LinearWave::new(period, depth, g)?;
        Self::from_stroke(wave.piston_stroke(height), period)
    }

    /// Motion generating a wave of height H (m) and period T (s) in depth d (m) to second
    /// order (Madsen 1971): the first harmonic of [`RegularPaddle::from_height`] and
    ///
    /// a₂ = (H² / 32 d) (3 cosh kd / sinh³ kd − 2 / m₁),  m₁ = (H/S)_Biesel,
    ///
    /// which cancels the free second harmonic that a sinusoidal piston sheds beside the bound
    /// one of the Stokes wave (O. S. Madsen 1971, *On the generation of long waves*, J.
    /// Geophys. Res. 76, 8672–8683; the form of DualSPHysics' piston generation, Altomare
    /// et al. 2017, Coast. Eng. 127, 37–54).
    ///
    /// # Errors
    ///
    /// [`WaveError::InvalidParameter`] for non-finite or non-positive inputs.
    pub fn second_order(height: f64, period: f64, depth: f64, g: f64) -> Result<Self, WaveError> {
        positive("height", height)?;
        let wave = LinearWave::new(period, depth, g)?;
        let kd = wave.kd();
        let m1 = wave.biesel_ratio();
        let second =
            height * height / (32.0 * depth) * (3.0 * kd.cosh() / kd.sinh().powi(3) - 2.0 / m1);
        Ok(Self {
            second,
            ..Self::from_stroke(wave.piston_stroke(height), period)?
        })
    }

    /// Period T = 2π/σ (s).
    pub fn period(&self) -> f64 {
        2.0 * PI / self.omega
    }
}

impl PaddleMotion for RegularPaddle {
    fn position(&self, t: f64) -> f64 {
        let a = self.omega * t + self.phase;
        0.5 * self.stroke * a.sin() + self.second * (2.0 * a).sin()
    }
    fn velocity(&self, t: f64) -> f64 {
        // The first harmonic as the linear paddle has always computed it, so that a₂ = 0
        // leaves its velocities bit for bit as they were.
        let a = self.omega * t + self.phase;
        0.5 * self.stroke * self.omega * a.cos() + 2.0 * self.second * self.omega * (2.0 * a).cos()
    }
}

/// A steady periodic wave of permanent form that a piston paddle can make by Goring's
/// method: its surface η(x, t), phase speed c for no net flux, depth, period and height.
pub trait SteadyWave {
    /// Free-surface elevation η(x, t) above the still-water level (m); crest at x = c t.
    fn elevation(&self, x: f64, t: f64) -> f64;
    /// Phase speed c (m s⁻¹).
    fn celerity(&self) -> f64;
    /// Still-water depth d (m).
    fn depth(&self) -> f64;
    /// Period T (s).
    fn period(&self) -> f64;
    /// Height H (m).
    fn height(&self) -> f64;

    /// Mean of η over one period at x = 0 by the rectangle rule on `samples` points
    /// (spectrally accurate for a smooth periodic η); zero for a wave about the still-water
    /// level (m).
    fn mean_level(&self, samples: usize) -> f64 {
        let t = self.period();
        (0..samples)
            .map(|i| self.elevation(0.0, t * i as f64 / samples as f64))
            .sum::<f64>()
            / samples as f64
    }
}

/// Both periodic theories name their fields alike.
macro_rules! steady_wave {
    ($($t:ty),*) => {$(
        impl SteadyWave for $t {
            fn elevation(&self, x: f64, t: f64) -> f64 {
                <$t>::elevation(self, x, t)
            }
            fn celerity(&self) -> f64 {
                self.celerity
            }
            fn depth(&self) -> f64 {
                self.depth
            }
            fn period(&self) -> f64 {
                self.period
            }
            fn height(&self) -> f64 {
                self.h_wave
            }
        }
    )*};
}

steady_wave!(CnoidalWave, StreamFunctionWave);

/// Periodic paddle motion by Goring's method (mean drift removed) for a steady wave,
/// X(0) = 0 under a wave trough.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicGoringPaddle<W> {
    wave: W,
    mean_velocity: f64,
    spline: Hermite,
    stroke: f64,
}

/// First-order cnoidal waves by Goring's method.
pub type CnoidalPaddle = PeriodicGoringPaddle<CnoidalWave>;
/// Fully nonlinear (stream-function) waves by Goring's method.
pub type StreamFunctionPaddle = PeriodicGoringPaddle<StreamFunctionWave>;

impl<W: SteadyWave> PeriodicGoringPaddle<W> {
    /// Default number of RK4 steps per wave period.
    pub const DEFAULT_STEPS: usize = 2048;

    /// Integrates Goring's ODE over one period of `wave` with
    /// `steps_per_period` RK4 steps (≥ 16; [`Self::DEFAULT_STEPS`] is ample).
    ///
    /// # Errors
    ///
    /// [`WaveError::InvalidParameter`] for too few steps;
    /// [`WaveError::NoConvergence`] if the drift-removal shooting fails.
    pub fn new(wave: W, steps_per_period: usize) -> Result<Self, WaveError> {
        check_steps(steps_per_period)?;
        let period = wave.period();
        let (c, d) = (wave.celerity(), wave.depth());
        let table = |ubar: f64| {
            let f = |t: f64, x: f64| {
                let eta = wave.elevation(x, t - 0.5 * period);
                c * eta / (d + eta) - ubar
            };
            rk4_table(&f, period, steps_per_period)
        };
        let end = |h: &Hermite| h.last().1;
        // Shooting on ū: X_T(ū) = 0, secant iteration (X_T is nearly linear
        // in ū, slope ≈ −T). Tolerance well above RK4 round-off.
        let tol = 1e-11 * c * period * wave.height() / d;
        let mut u_a = 0.0;
        let mut g_a = end(&table(u_a));
        let mut u_b = g_a / period;
        let mut tab_b = table(u_b);
        let mut g_b = end(&tab_b);
        let mut iterations = 0;
        while g_b.abs() > tol {
            iterations += 1;
            if iterations > 50 || g_b == g_a {
                return Err(WaveError::NoConvergence {
                    what: "cnoidal paddle drift removal",
                    iterations,
                });
            }
            let u_new = u_b - g_b * (u_b - u_a) / (g_b - g_a);
            (u_a, g_a) = (u_b, g_b);
            u_b = u_new;
            tab_b = table(u_b);
            g_b = end(&tab_b);
        }
        let (lo, hi) = tab_b
            .x
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        Ok(Self {
            wave,
            mean_velocity: u_b,
            spline: tab_b,
            stroke: hi - lo,
        })
    }

    /// The wave this paddle generates.
    pub fn wave(&self) -> &W {
        &self.wave
    }

    /// Mean velocity ū (m s⁻¹) removed from Goring's ODE to make the motion
    /// periodic.
    pub fn mean_velocity(&self) -> f64 {
        self.mean_velocity
    }

    /// Full stroke max X − min X over a period (m), from the knots.
    pub fn stroke(&self) -> f64 {
        self.stroke
    }

    /// The target surface elevation η(x, t) = η_cn(x, t − T/2) (m) with the
    /// phase convention of this paddle (trough at the paddle at t = 0).
    pub fn target_elevation(&self, x: f64, t: f64) -> f64 {
        self.wave.elevation(x, t - 0.5 * self.wave.period())
    }
}

impl<W: SteadyWave> PaddleMotion for PeriodicGoringPaddle<W> {
    fn position(&self, t: f64) -> f64 {
        self.spline.eval(t.rem_euclid(self.wave.period())).0
    }
    fn velocity(&self, t: f64) -> f64 {
        self.spline.eval(t.rem_euclid(self.wave.period())).1
    }
}

/// Solitary-wave paddle motion by Goring (1978).
#[derive(Debug, Clone, PartialEq)]
pub struct SolitaryPaddle {
    height: f64,
    depth: f64,
    celerity: f64,
    kappa: f64,
    x0: f64,
    duration: f64,
    spline: Hermite,
}

impl SolitaryPaddle {
    /// Half-width of the generated phase window, κ(ct − X − x₀) ∈ [−3.8, 3.8].
    pub const PHASE_HALF_WIDTH: f64 = 3.8;
    /// Default number of RK4 steps over the motion.
    pub const DEFAULT_STEPS: usize = 2048;

    /// Motion generating a solitary wave of height H (m) in depth d (m),
    /// gravity g (m s⁻²), integrated with `steps` RK4 steps (≥ 16).
    ///
    /// # Errors
    ///
    /// [`WaveError::InvalidParameter`] for invalid inputs or H ≥ d.
    pub fn new(height: f64, depth: f64, g: f64, steps: usize) -> Result<Self, WaveError> {
        positive("height", height)?;
        positive("depth", depth)?;
        positive("g", g)?;
        check_steps(steps)?;
        if height >= depth {
            return Err(WaveError::InvalidParameter {
                name: "height",
                value: height,
                reason: "must be smaller than the depth",
            });
        }
        let (h, d) = (height, depth);
        let kappa = (3.0 * h / (4.0 * d * d * d)).sqrt();
        let c = (g * (d + h)).sqrt();
        let x0 = Self::PHASE_HALF_WIDTH / kappa;
        let duration = 2.0 / (kappa * c) * (Self::PHASE_HALF_WIDTH + h / d);
        let f = |t: f64, x: f64| {
            let eta = h / (kappa * (c * t - x - x0)).cosh().powi(2);
            c * eta / (d + eta)
        };
        let spline = rk4_table(&f, duration, steps);
        Ok(Self {
            height,
            depth,
            celerity: c,
            kappa,
            x0,
            duration,
            spline,
        })
    }

    /// Goring's nominal stroke S = √(16 H d / 3) (m).
    pub fn goring_stroke(&self) -> f64 {
        (16.0 * self.height * self.depth / 3.0).sqrt()
    }

    /// Actual total displacement X(τ) of the integrated motion (m).
    pub fn stroke(&self) -> f64 {
        self.spline.last().1
    }

    /// Duration τ = 2 (3.8 + H/d) / (κ c) of the motion (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Solitary-wave celerity c = √(g (d + H)) (m s⁻¹).
    pub fn celerity(&self) -> f64 {
        self.celerity
    }

    /// Decay coefficient κ = √(3H / (4 d³)) (m⁻¹).
    pub fn kappa(&self) -> f64 {
        self.kappa
    }

    /// Target elevation η(x, t) = H sech²(κ (c t − x − x₀)) (m).
    pub fn target_elevation(&self, x: f64, t: f64) -> f64 {
        self.height
            / (self.kappa * (self.celerity * t - x - self.x0))
                .cosh()
                .powi(2)
    }
}

impl PaddleMotion for SolitaryPaddle {
    fn position(&self, t: f64) -> f64 {
        if t <= 0.0 {
            0.0
        } else if t >= self.duration {
            self.stroke()
        } else {
            self.spline.eval(t).0
        }
    }
    fn velocity(&self, t: f64) -> f64 {
        if t <= 0.0 || t >= self.duration {
            0.0
        } else {
            self.spline.eval(t).1
        }
    }
}

/// Slope rule for [`TablePaddle::from_samples`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableInterpolation {
    /// Slope at each sample from the parabola through it and its neighbours
    /// (one-sided parabola at the ends): C¹, exact for quadratics, may
    /// overshoot near sharp features.
    Parabolic,
    /// Monotone (shape-preserving) slopes of Fritsch–Carlson / Fritsch–Butland
    /// (as in PCHIP): no overshoot, zero slope at local extrema of the data.
    Monotone,
}

/// Paddle motion interpolated from (t, X) samples.
///
/// Before the first sample the paddle rests at the first position, after
/// the last at the last position (velocity 0 outside the table).
#[derive(Debug, Clone, PartialEq)]
pub struct TablePaddle {
    spline: Hermite,
}

fn validate_table(times: &[f64], positions: &[f64]) -> Result<(), WaveError> {
    if times.len() != positions.len() {
        return Err(WaveError::InvalidTable {
            reason: format!("{} times but {} positions", times.len(), positions.len()),
        });
    }
    if times.len() < 2 {
        return Err(WaveError::InvalidTable {
            reason: "need at least two samples".into(),
        });
    }
    if let Some(i) = times.iter().chain(positions).position(|v| !v.is_finite()) {
        return Err(WaveError::InvalidTable {
            reason: format!("non-finite value at index {}", i % times.len()),
        });
    }
    if let Some(i) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(WaveError::InvalidTable {
            reason: format!("times not strictly increasing at index {}", i + 1),
        });
    }
    Ok(())
}

/// One-sided three-point end slope; `h0`, `d0` at the end interval.
fn end_slope(h0: f64, h1: f64, d0: f64, d1: f64) -> f64 {
    ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
}

fn slopes(t: &[f64], x: &[f64], method: TableInterpolation) -> Vec<f64> {
    let n = t.len();
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let del: Vec<f64> = (0..n - 1).map(|i| (x[i + 1] - x[i]) / h[i]).collect();
    if n == 2 {
        return vec![del[0]; 2];
    }
    let mut v = vec![0.0; n];
    for i in 1..n - 1 {
        let (h0, h1, d0, d1) = (h[i - 1], h[i], del[i - 1], del[i]);
        v[i] = match method {
            TableInterpolation::Parabolic => (h1 * d0 + h0 * d1) / (h0 + h1),
            TableInterpolation::Monotone => {
                if d0 * d1 <= 0.0 {
                    0.0
                } else {
                    let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
                    (w1 + w2) / (w1 / d0 + w2 / d1)
                }
            }
        };
    }
    let mut ends = [
        end_slope(h[0], h[1], del[0], del[1]),
        end_slope(h[n - 2], h[n - 3], del[n - 2], del[n - 3]),
    ];
    if method == TableInterpolation::Monotone {
        for (e, (d0, d1)) in ends
            .iter_mut()
            .zip([(del[0], del[1]), (del[n - 2], del[n - 3])])
        {
            if e.signum() != d0.signum() || d0 == 0.0 {
                *e = 0.0;
            } else if d0.signum() != d1.signum() && e.abs() > 3.0 * d0.abs() {
                *e = 3.0 * d0;
            }
        }
    }
    v[0] = ends[0];
    v[n - 1] = ends[1];
    v
}

impl TablePaddle {
    /// Motion through samples (`times`ᵢ (s), `positions`ᵢ (m)), slopes by
    /// `method`.
    ///
    /// # Errors
    ///
    /// [`WaveError::InvalidTable`] unless there are ≥ 2 finite samples with
    /// strictly increasing times and equal lengths.
    pub fn from_samples(
        times: &[f64],
        positions: &[f64],
        method: TableInterpolation,
    ) -> Result<Self, WaveError> {
        validate_table(times, positions)?;
        let v = slopes(times, positions, method);
        Ok(Self {
            spline: Hermite {
                t: times.to_vec(),
                x: positions.to_vec(),
                v,
                uniform_dt: None,
            },
        })
    }

    /// Motion through samples with known velocities (`velocities`ᵢ, m s⁻¹),
    /// interpolated as a cubic Hermite spline.
    ///
    /// # Errors
    ///
    /// [`WaveError::InvalidTable`] as for [`Self::from_samples`], or if the
    /// velocities are not finite or of a different length.
    pub fn from_samples_with_velocity(
        times: &[f64],
        positions: &[f64],
        velocities: &[f64],
    ) -> Result<Self, WaveError> {
        validate_table(times, positions)?;
        if velocities.len() != times.len() || velocities.iter().any(|v| !v.is_finite()) {
            return Err(WaveError::InvalidTable {
                reason: "velocities must be finite, one per sample".into(),
            });
        }
        Ok(Self {
            spline: Hermite {
                t: times.to_vec(),
                x: positions.to_vec(),
                v: velocities.to_vec(),
                uniform_dt: None,
            },
        })
    }

    /// Time of the first sample (s).
    pub fn start_time(&self) -> f64 {
        self.spline.first().0
    }

    /// Time of the last sample (s).
    pub fn end_time(&self) -> f64 {
        self.spline.last().0
    }
}

impl PaddleMotion for TablePaddle {
    fn position(&self, t: f64) -> f64 {
        let (t0, x0) = self.spline.first();
        let (t1, x1) = self.spline.last();
        if t <= t0 {
            x0
        } else if t >= t1 {
            x1
        } else {
            self.spline.eval(t).0
        }
    }
    fn velocity(&self, t: f64) -> f64 {
        if t < self.spline.first().0 || t > self.spline.last().0 {
            0.0
        } else {
            self.spline.eval(t).1
        }
    }
}

/// Smooth start-up ramp applied to the displacement of another motion:
/// X_r = r X, U_r = r U + r′ X, r = ½ (1 − cos(π t / T_r)) on [0, T_r).
#[derive(Debug, Clone, PartialEq)]
pub struct Ramp<M> {
    /// The motion being ramped.
    pub inner: M,
    /// Ramp duration T_r (s).
    pub duration: f64,
}

impl<M: PaddleMotion> Ramp<M> {
    /// Ramps `inner` over `duration` = T_r (s).
    ///
    /// # Errors
    ///
    /// [`WaveError::InvalidParameter`] unless T_r is finite and > 0.
    pub fn new(inner: M, duration: f64) -> Result<Self, WaveError> {
        positive("ramp duration", duration)?;
        Ok(Self { inner, duration })
    }

    /// Ramp factor r(t) and its derivative r′(t) (s⁻¹).
    pub fn factor(&self, t: f64) -> (f64, f64) {
        if t <= 0.0 {
            (0.0, 0.0)
        } else if t >= self.duration {
            (1.0, 0.0)
        } else {
            let a = PI * t / self.duration;
            (0.5 * (1.0 - a.cos()), 0.5 * PI / self.duration * a.sin())
        }
    }
}

impl<M: PaddleMotion> PaddleMotion for Ramp<M> {
    fn position(&self, t: f64) -> f64 {
        self.factor(t).0 * self.inner.position(t)
    }
    fn velocity(&self, t: f64) -> f64 {
        let (r, dr) = self.factor(t);
        if dr == 0.0 {
            r * self.inner.velocity(t)
        } else {
            r * self.inner.velocity(t) + dr * self.inner.position(t)
        }
    }
}

/// Any of the paddle motions of this module.
#[derive(Debug, Clone, PartialEq)]
pub enum Paddle {
    /// Sinusoidal motion (Biesel stroke).
    Regular(RegularPaddle),
    /// Cnoidal wave by Goring's method.
    Cnoidal(CnoidalPaddle),
    /// Stream-function (fully nonlinear) wave by Goring's method.
    StreamFunction(StreamFunctionPaddle),
    /// Solitary wave by Goring's method.
    Solitary(SolitaryPaddle),
    /// Interpolated (t, X) samples.
    FromTable(TablePaddle),
    /// Another motion with a start-up ramp.
    Ramped(Box<Ramp<Paddle>>),
}

impl Paddle {
    /// Wraps this motion in a start-up [`Ramp`] of `duration` T_r (s).
    ///
    /// # Errors
    ///
    /// [`WaveError::InvalidParameter`] unless T_r is finite and > 0.
    pub fn ramped(self, duration: f64) -> Result<Paddle, WaveError> {
        Ok(Paddle::Ramped(Box::new(Ramp::new(self, duration)?)))
    }
}

impl PaddleMotion for Paddle {
    fn position(&self, t: f64) -> f64 {
        match self {
            Paddle::Regular(p) => p.position(t),
            Paddle::Cnoidal(p) => p.position(t),
            Paddle::StreamFunction(p) => p.position(t),
            Paddle::Solitary(p) => p.position(t),
            Paddle::FromTable(p) => p.position(t),
            Paddle::Ramped(p) => p.position(t),
        }
    }
    fn velocity(&self, t: f64) -> f64 {
        match self {
            Paddle::Regular(p) => p.velocity(t),
            Paddle::Cnoidal(p) => p.velocity(t),
            Paddle::StreamFunction(p) => p.velocity(t),
            Paddle::Solitary(p) => p.velocity(t),
            Paddle::FromTable(p) => p.velocity(t),
            Paddle::Ramped(p) => p.velocity(t),
        }
    }
}

impl From<RegularPaddle> for Paddle {
    fn from(p: RegularPaddle) -> Self {
        Paddle::Regular(p)
    }
}

impl From<CnoidalPaddle> for Paddle {
    fn from(p: CnoidalPaddle) -> Self {
        Paddle::Cnoidal(p)
    }
}

impl From<StreamFunctionPaddle> for Paddle {
    fn from(p: StreamFunctionPaddle) -> Self {
        Paddle::StreamFunction(p)
    }
}

impl From<SolitaryPaddle> for Paddle {
    fn from(p: SolitaryPaddle) -> Self {
        Paddle::Solitary(p)
    }
}

impl From<TablePaddle> for Paddle {
    fn from(p: TablePaddle) -> Self {
        Paddle::FromTable(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    /// Max |U − central difference of X| over n points of (t0, t1), relative
    /// to max |U|. The sample points are offset (i + 0.37)/n so that they do
    /// not fall on spline knots, where X'' of a C¹ spline jumps and the
    /// central difference itself is only O(h) accurate.
    fn derivative_error(p: &dyn PaddleMotion, t0: f64, t1: f64, n: usize) -> f64 {
        let h = 1e-6 * (t1 - t0);
        let mut umax = 0.0f64;
        let mut err = 0.0f64;
        for i in 0..n {
            let t = t0 + (t1 - t0) * (i as f64 + 0.37) / n as f64;
            let cd = (p.position(t + h) - p.position(t - h)) / (2.0 * h);
            let u = p.velocity(t);
            umax = umax.max(u.abs());
            err = err.max((u - cd).abs());
        }
        assert!(umax > 0.0);
        err / umax
    }

    #[test]
    fn regular_biesel_reproduces_height() {
        let (h, t, d) = (0.05, 1.5, 0.4);
        let p = RegularPaddle::from_height(h, t, d, G).unwrap();
        let w = LinearWave::new(t, d, G).unwrap();
        println!(
            "regular H={h} T={t} d={d}: k = {:.12} 1/m, kd = {:.12}, L = {:.12} m, \
             H/S = {:.12}, S = {:.12} m",
            w.k,
            w.kd(),
            w.length,
            w.biesel_ratio(),
            p.stroke
        );
        assert!((p.stroke * w.biesel_ratio() - h).abs() < 1e-15);
        assert!((w.height_from_stroke(p.stroke) - h).abs() < 1e-15);
        assert!((p.period() - t).abs() < 1e-14);
        assert!((p.position(0.25 * t) - 0.5 * p.stroke).abs() < 1e-15);
        assert!((p.velocity(0.0) - 0.5 * p.stroke * 2.0 * PI / t).abs() < 1e-15);
        // Linear generation is X = (S/2) sin(σt + φ), U = (S/2) σ cos(σt + φ), to the bit.
        let q = p.with_phase(0.4);
        for k in 0..50 {
            let s = k as f64 * 0.037;
            let a = q.omega * s + 0.4;
            assert_eq!(q.position(s), 0.5 * q.stroke * a.sin());
            assert_eq!(q.velocity(s), 0.5 * q.stroke * q.omega * a.cos());
        }
        assert!(derivative_error(&p, 0.0, 3.0 * t, 997) < 1e-6);
        assert!(RegularPaddle::from_stroke(-1.0, 1.0).is_err());
        assert!(RegularPaddle::from_height(0.05, 0.0, 0.4, G).is_err());
    }

    #[test]
    fn second_order_piston_of_ren_et_al() {
        // H = 0.1 m, T = 1.2 s, d = 0.4 m (Ren et al. 2015's flume): first-harmonic amplitude
        // 4.03 cm and second harmonic −0.31 mm, the motion DualSPHysics' second-order piston
        // writes for this case (as reported by SPHExample's floating-waves example).
        let (h, t, d) = (0.1, 1.2, 0.4);
        let lin = RegularPaddle::from_height(h, t, d, G).unwrap();
        let p = RegularPaddle::second_order(h, t, d, G).unwrap();
        assert_eq!(p.stroke, lin.stroke);
        assert_eq!(lin.second, 0.0);
        assert!(
            (0.5 * p.stroke - 0.0403).abs() < 5e-5,
            "a1 = {}",
            0.5 * p.stroke
        );
        assert!((p.second + 0.00031).abs() < 5e-6, "a2 = {}", p.second);
        // By hand: kd from σ² = g k tanh kd, then the bracket.
        let w = LinearWave::new(t, d, G).unwrap();
        let kd = w.kd();
        let m1 = 2.0 * ((2.0 * kd).cosh() - 1.0) / ((2.0 * kd).sinh() + 2.0 * kd);
        let a2 = h * h / (32.0 * d) * (3.0 * kd.cosh() / kd.sinh().powi(3) - 2.0 / m1);
        assert!((p.second - a2).abs() < 1e-15);
        // X = a1 sin σt + a2 sin 2σt and U its derivative, phase included.
        let q = p.with_phase(0.3);
        let s = 2.0 * PI / t;
        let x = 0.5 * p.stroke * (s * 0.7 + 0.3).sin() + a2 * (2.0 * (s * 0.7 + 0.3)).sin();
        assert!((q.position(0.7) - x).abs() < 1e-15);
        assert!(derivative_error(&q, 0.0, 3.0 * t, 997) < 1e-6);
        assert!(RegularPaddle::second_order(0.0, t, d, G).is_err());
    }

    #[test]
    fn cnoidal_paddle_velocity_is_derivative_and_periodic() {
        let wave = CnoidalWave::new(0.125, 2.0, 0.4, G).unwrap();
        let p = CnoidalPaddle::new(wave, CnoidalPaddle::DEFAULT_STEPS).unwrap();
        println!(
            "Ting&Kirby cnoidal paddle: stroke = {:.6} m, removed mean velocity = {:.6e} m/s",
            p.stroke(),
            p.mean_velocity()
        );
        let t = wave.period;
        assert!(derivative_error(&p, 0.0, 2.0 * t, 1999) < 1e-6);
        // Exactly periodic and C¹ across the period boundary.
        assert!(p.position(t).abs() < 1e-12 && p.position(0.0) == 0.0);
        let (u0, u1) = (p.velocity(1e-9), p.velocity(t - 1e-9));
        assert!((u0 - u1).abs() < 1e-6 * p.velocity(0.5 * t).abs());
        for i in 0..20 {
            let s = 0.173 * i as f64;
            assert!((p.position(s) - p.position(s + 3.0 * t)).abs() < 1e-12);
            assert!((p.position(s) - p.position(s - t)).abs() < 1e-12);
        }
        // Goring's ODE holds off the knots (interpolation accuracy).
        let umax = p.velocity(0.5 * t).abs();
        for i in 0..100 {
            let s = t * (i as f64 + 0.37) / 100.0;
            let x = p.position(s);
            let eta = p.target_elevation(x, s);
            let rhs = wave.celerity * eta / (wave.depth + eta) - p.mean_velocity();
            assert!((p.velocity(s) - rhs).abs() < 1e-7 * umax);
        }
        // No drift for a permanent-form wave: ū is round-off.
        assert!(p.mean_velocity().abs() < 1e-10 * wave.celerity * wave.h_wave / wave.depth);
        // Stroke = (1/d) ∫_{η>0} η dξ over one wavelength (dX = −η dξ/d).
        let n = 200_000;
        let pos: f64 = (0..n)
            .map(|i| {
                wave.elevation(wave.length * (i as f64 + 0.5) / n as f64, 0.0)
                    .max(0.0)
            })
            .sum::<f64>()
            * wave.length
            / n as f64;
        let s_exact = pos / wave.depth;
        assert!(
            (p.stroke() - s_exact).abs() < 1e-5 * s_exact,
            "{} vs {s_exact}",
            p.stroke()
        );
        // Crest at the paddle at t = T/2, where the paddle moves fastest.
        assert!((p.target_elevation(0.0, 0.5 * t) - wave.crest()).abs() < 1e-12);
        assert!(CnoidalPaddle::new(wave, 4).is_err());
    }

    #[test]
    fn stream_function_paddle_moves_with_the_depth_averaged_velocity_of_the_wave() {
        let wave = StreamFunctionWave::new(0.125, 2.0, 0.4, G).unwrap();
        let p =
            StreamFunctionPaddle::new(wave.clone(), StreamFunctionPaddle::DEFAULT_STEPS).unwrap();
        let t = wave.period;
        assert!(derivative_error(&p, 0.0, 2.0 * t, 1999) < 1e-6);
        assert!(p.position(t).abs() < 1e-12 && p.position(0.0) == 0.0);
        assert!(p.mean_velocity().abs() < 1e-9 * wave.celerity * wave.h_wave / wave.depth);
        // The paddle velocity is the wave's own depth-averaged velocity where the paddle is,
        // integrated from the stream function: (1/(d + η)) ∫ u dz at x = X(t).
        let umax = p.velocity(0.5 * t).abs();
        for i in 0..23 {
            let s = t * (i as f64 + 0.37) / 23.0;
            let x = p.position(s);
            let eta = p.target_elevation(x, s);
            let nz = 400;
            let dz = (wave.depth + eta) / nz as f64;
            let mean_u = (0..nz)
                .map(|j| {
                    wave.velocity(x, -wave.depth + (j as f64 + 0.5) * dz, s - 0.5 * t)
                        .0
                })
                .sum::<f64>()
                / nz as f64;
            assert!(
                (p.velocity(s) - mean_u).abs() < 1e-5 * umax,
                "t {s}: paddle {} fluid {mean_u}",
                p.velocity(s)
            );
        }
        // A shorter stroke than the first-order cnoidal paddle's for the same H (the crest is
        // narrower), by a few per cent.
        let cn = CnoidalPaddle::new(CnoidalWave::new(0.125, 2.0, 0.4, G).unwrap(), 2048).unwrap();
        let ratio = p.stroke() / cn.stroke();
        assert!(ratio > 0.9 && ratio < 1.0, "{ratio}");
    }

    #[test]
    fn cnoidal_paddle_small_amplitude_matches_biesel() {
        let (h, t, d) = (1e-4, 10.0, 0.4);
        let wave = CnoidalWave::new(h, t, d, G).unwrap();
        let p = CnoidalPaddle::new(wave, 1024).unwrap();
        let biesel = LinearWave::new(t, d, G).unwrap().piston_stroke(h);
        assert!(
            (p.stroke() / biesel - 1.0).abs() < 0.02,
            "{} vs {biesel}",
            p.stroke()
        );
        // Converged in the step count.
        let p2 = CnoidalPaddle::new(wave, 4096).unwrap();
        assert!((p.stroke() - p2.stroke()).abs() < 1e-6 * p2.stroke());
    }

    #[test]
    fn solitary_paddle_goring() {
        let (h, d) = (0.04, 0.4);
        let p = SolitaryPaddle::new(h, d, G, SolitaryPaddle::DEFAULT_STEPS).unwrap();
        let tau = p.duration();
        assert!(derivative_error(&p, 0.0, tau, 1999) < 1e-6);
        assert_eq!((p.position(-1.0), p.velocity(-1.0)), (0.0, 0.0));
        assert_eq!(p.position(tau + 1.0), p.stroke());
        assert_eq!(p.velocity(tau + 1.0), 0.0);
        let kappa = (3.0 * h / (4.0 * d * d * d)).sqrt();
        let c = (G * (d + h)).sqrt();
        assert!((p.kappa() - kappa).abs() < 1e-15 && (p.celerity() - c).abs() < 1e-15);
        assert!((tau - 2.0 / (kappa * c) * (3.8 + h / d)).abs() < 1e-14);
        assert!((p.goring_stroke() - (16.0 * h * d / 3.0).sqrt()).abs() < 1e-15);
        // Exact displacement X(τ) = (H/(κd)) [tanh 3.8 + tanh(3.8 + κ(S − X(τ)))].
        let s_nom = p.goring_stroke();
        let mut x_end = s_nom;
        for _ in 0..50 {
            x_end = h / (kappa * d) * (3.8f64.tanh() + (3.8 + kappa * (s_nom - x_end)).tanh());
        }
        assert!(
            (p.stroke() - x_end).abs() < 1e-9 * s_nom,
            "{} vs {x_end}",
            p.stroke()
        );
        assert!(p.stroke() < s_nom && p.stroke() > 0.998 * s_nom);
        // Peak velocity c H / (d + H) when the crest passes the paddle.
        let umax = (0..20001)
            .map(|i| p.velocity(tau * i as f64 / 20000.0))
            .fold(0.0f64, f64::max);
        assert!((umax / (c * h / (d + h)) - 1.0).abs() < 1e-6, "{umax}");
        // Start and end velocities are the small truncation values.
        let u_start = p.velocity(1e-12);
        assert!(u_start > 0.0 && u_start < 3e-3 * c * h / d);
        // Goring's ODE holds off the knots.
        for i in 0..100 {
            let s = tau * (i as f64 + 0.41) / 100.0;
            let eta = p.target_elevation(p.position(s), s);
            assert!((p.velocity(s) - c * eta / (d + eta)).abs() < 1e-7 * umax);
        }
        assert!(SolitaryPaddle::new(0.5, 0.4, G, 100).is_err());
    }

    #[test]
    fn table_paddle_interpolation() {
        // Non-uniform samples of a quadratic: the parabolic rule is exact.
        let times = [0.0, 0.3, 0.45, 1.0, 1.7, 2.0, 2.9];
        let q = |t: f64| 0.2 * t * t - 0.5 * t + 0.1;
        let xs: Vec<f64> = times.iter().map(|&t| q(t)).collect();
        let p = TablePaddle::from_samples(&times, &xs, TableInterpolation::Parabolic).unwrap();
        for i in 0..100 {
            let t = 2.9 * i as f64 / 99.0;
            assert!((p.position(t) - q(t)).abs() < 1e-14);
            assert!((p.velocity(t) - (0.4 * t - 0.5)).abs() < 1e-13);
        }
        assert!(derivative_error(&p, 0.0, 2.9, 777) < 1e-6);
        // Clamped outside the table.
        assert_eq!((p.position(-1.0), p.velocity(-1.0)), (xs[0], 0.0));
        assert_eq!((p.position(5.0), p.velocity(5.0)), (xs[6], 0.0));
        assert_eq!((p.start_time(), p.end_time()), (0.0, 2.9));

        // Cubic with exact velocities is reproduced exactly.
        let cub = |t: f64| t * t * t - 2.0 * t;
        let vs: Vec<f64> = times.iter().map(|&t| 3.0 * t * t - 2.0).collect();
        let xc: Vec<f64> = times.iter().map(|&t| cub(t)).collect();
        let p = TablePaddle::from_samples_with_velocity(&times, &xc, &vs).unwrap();
        for i in 0..100 {
            let t = 2.9 * i as f64 / 99.0;
            assert!((p.position(t) - cub(t)).abs() < 1e-13);
            assert!((p.velocity(t) - (3.0 * t * t - 2.0)).abs() < 1e-12);
        }

        // A sampled sine converges at 4th order; velocity is the derivative.
        let n = 201;
        let ts: Vec<f64> = (0..n).map(|i| 4.0 * i as f64 / (n - 1) as f64).collect();
        let xsin: Vec<f64> = ts.iter().map(|&t| (2.0 * t).sin()).collect();
        for (method, tol) in [
            (TableInterpolation::Parabolic, 1e-5),
            (TableInterpolation::Monotone, 5e-4),
        ] {
            let p = TablePaddle::from_samples(&ts, &xsin, method).unwrap();
            assert!(derivative_error(&p, 0.0, 4.0, 1001) < 1e-6);
            let err = (0..500)
                .map(|i| 4.0 * (i as f64 + 0.5) / 500.0)
                .map(|t| (p.position(t) - (2.0 * t).sin()).abs())
                .fold(0.0, f64::max);
            assert!(err < tol, "{method:?}: {err}");
        }
    }

    #[test]
    fn monotone_table_does_not_overshoot() {
        let times = [0.0, 1.0, 2.0, 2.1, 3.0, 4.0];
        let xs = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        let mono = TablePaddle::from_samples(&times, &xs, TableInterpolation::Monotone).unwrap();
        let para = TablePaddle::from_samples(&times, &xs, TableInterpolation::Parabolic).unwrap();
        let mut para_overshoot = 0.0f64;
        for i in 0..=4000 {
            let t = 4.0 * i as f64 / 4000.0;
            let x = mono.position(t);
            assert!((-1e-15..=1.0 + 1e-15).contains(&x), "t={t}: {x}");
            assert!(mono.velocity(t) >= -1e-15);
            para_overshoot = para_overshoot
                .max(para.position(t) - 1.0)
                .max(-para.position(t));
        }
        // The non-monotone rule does overshoot here (so the test is meaningful).
        assert!(para_overshoot > 1e-3);
        assert!(derivative_error(&mono, 0.0, 4.0, 999) < 1e-6);
    }

    #[test]
    fn table_validation() {
        let m = TableInterpolation::Monotone;
        assert!(TablePaddle::from_samples(&[0.0], &[0.0], m).is_err());
        assert!(TablePaddle::from_samples(&[0.0, 1.0], &[0.0], m).is_err());
        assert!(TablePaddle::from_samples(&[0.0, 0.0], &[0.0, 1.0], m).is_err());
        assert!(TablePaddle::from_samples(&[0.0, 1.0], &[0.0, f64::NAN], m).is_err());
        assert!(TablePaddle::from_samples_with_velocity(&[0.0, 1.0], &[0.0, 1.0], &[0.0]).is_err());
        let two = TablePaddle::from_samples(&[0.0, 2.0], &[1.0, 3.0], m).unwrap();
        assert!((two.position(1.0) - 2.0).abs() < 1e-15 && (two.velocity(0.5) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn ramp_is_smooth_and_exact() {
        let base = RegularPaddle::from_height(0.05, 1.5, 0.4, G).unwrap();
        let r = Ramp::new(base, 3.0).unwrap();
        assert_eq!((r.position(-0.5), r.velocity(-0.5)), (0.0, 0.0));
        assert_eq!((r.position(0.0), r.velocity(0.0)), (0.0, 0.0));
        assert!(r.velocity(1e-9).abs() < 1e-9);
        for &t in &[3.0, 3.2, 7.7] {
            assert_eq!(r.position(t), base.position(t));
            assert_eq!(r.velocity(t), base.velocity(t));
        }
        assert!((r.factor(1.5).0 - 0.5).abs() < 1e-15);
        assert!(derivative_error(&r, 0.0, 6.0, 1999) < 1e-6);
        // Velocity continuous at the end of the ramp.
        assert!((r.velocity(3.0 - 1e-9) - r.velocity(3.0 + 1e-9)).abs() < 1e-6);
        assert!(Ramp::new(base, 0.0).is_err());
    }

    #[test]
    fn enum_dispatch_and_ramped_variants() {
        let reg = RegularPaddle::from_stroke(0.1, 2.0).unwrap();
        let sol = SolitaryPaddle::new(0.05, 0.4, G, 512).unwrap();
        let cn = CnoidalPaddle::new(CnoidalWave::new(0.05, 3.0, 0.4, G).unwrap(), 512).unwrap();
        let tab = TablePaddle::from_samples(
            &[0.0, 1.0, 2.0, 3.0],
            &[0.0, 0.1, 0.0, -0.1],
            TableInterpolation::Parabolic,
        )
        .unwrap();
        let motions: Vec<(Paddle, Box<dyn PaddleMotion>)> = vec![
            (reg.into(), Box::new(reg)),
            (sol.clone().into(), Box::new(sol)),
            (cn.clone().into(), Box::new(cn)),
            (tab.clone().into(), Box::new(tab)),
        ];
        for (p, direct) in motions {
            for i in 0..50 {
                let t = 0.07 * i as f64 + 0.01;
                assert_eq!(p.position(t), direct.position(t));
                assert_eq!(p.velocity(t), direct.velocity(t));
            }
            let ramped = p.clone().ramped(1.0).unwrap();
            assert!(matches!(ramped, Paddle::Ramped(_)));
            assert_eq!(ramped.position(0.0), 0.0);
            assert_eq!(ramped.position(2.5), p.position(2.5));
            assert!(derivative_error(&ramped, 0.0, 1.0, 499) < 1e-6);
        }
    }
}
