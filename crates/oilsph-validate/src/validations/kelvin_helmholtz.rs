//! `kelvin_helmholtz`: an oil layer sliding over water, periodic in x, against the linear
//! growth rate of the Kelvin–Helmholtz instability, and a slower shear that gravity holds.
//!
//! Runs `cases/kelvin_helmholtz.toml` (phases `water` below and `oil` above, each region
//! with its `velocity`, a `mode` monitor giving the amplitude of the interface's wave of
//! wavelength λ = 2π/k, periodic in x): the amplitude a(t) from `monitors.csv` is fitted as
//! a₀ cosh(n t) (a₀ = a(0), least squares on ln a) while a ≤ [`LINEAR`] a₀, and n must lie
//! within [`TOLERANCE`] of linear theory (Chandrasekhar 1961, §101, two uniform streams;
//! the layers' finite depths d through ρ coth(kd), Drazin & Reid 2004, §4.4):
//!
//!   n² = k² r₁ r₂ ΔU²/(r₁ + r₂)² − (g k (ρ₂ − ρ₁) + σ k³)/(r₁ + r₂),   r = ρ coth(k d),
//!
//! 1 the upper (oil), 2 the lower (water) layer, ΔU = U₁ − U₂. The start from uniform
//! streams with a displaced interface is, in linear theory, the state in which the
//! interface moves with the mass-weighted mean velocity (the pressure impulse of the start
//! sets the perturbation potentials ρ₁φ₁ = ρ₂φ₂ at the interface), so the growing and the
//! decaying modes start equal and a = a₀ cosh(nt) exactly. The upper layer is bounded by a
//! free surface, not a lid: coth(k d₁) stands for it (the difference is of order e^{−2kd₁}).
//!
//! The second run scales both velocities to [`STABLE_SHARE`] of the threshold ΔU_c at which
//! n² changes sign: there the wave oscillates, a = a₀ |cos ωt| with ω² = −n², and must not
//! grow (a ≤ [`STABLE_GROWTH`] a₀ throughout); its fitted ω must lie within [`TOLERANCE`]
//! of theory.

use crate::report::fmt_num;
use crate::{
    gravity, phase_index, run_shipped, Context, Entry, Metric, Outcome, PlotSpec, Series,
    ShippedRun,
};
use anyhow::{anyhow, Context as _};
use oilsph_core::case::MonitorKind;
use oilsph_core::particles::Kind;
use oilsph_io::output::MONITORS_FILE;
use oilsph_io::table::read_table;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "kelvin_helmholtz",
    summary: "Oil sliding over water, periodic in x: growth rate of the interface wave vs Chandrasekhar's (10%), and a slower shear that does not grow",
    run,
};

const CASE: &str = "kelvin_helmholtz";
/// Relative tolerance of the growth rate and of the stable side's frequency.
pub const TOLERANCE: f64 = 0.10;
/// The fit of the growth uses the amplitudes up to this many a₀ (the linear stage).
pub const LINEAR: f64 = 1.5;
/// The stable run's velocity difference, as a share of the threshold ΔU_c.
pub const STABLE_SHARE: f64 = 0.7;
/// The stable run's amplitude may not exceed this many a₀.
pub const STABLE_GROWTH: f64 = 1.1;
/// `--quick`: the particle spacing (m), 50 per metre of wavelength.
pub const QUICK_DX: f64 = 0.02;
/// `--quick`: the interface's initial displacement is scaled by this (the case's 1 cm is
/// half a quick dx, which the lattice does not resolve).
pub const QUICK_SCALE: f64 = 3.0;
/// `--quick`: relative tolerance of the growth rate (measured −20% at 50 particles per
/// wavelength; the stable side keeps the full limits).
pub const QUICK_TOLERANCE: f64 = 0.30;

/// Two streams, from the case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Streams {
    /// Upper (oil) density (kg/m³).
    pub rho1: f64,
    /// Lower (water) density (kg/m³).
    pub rho2: f64,
    /// Upper velocity (m/s).
    pub u1: f64,
    /// Lower velocity (m/s).
    pub u2: f64,
    /// Upper depth (m).
    pub d1: f64,
    /// Lower depth (m).
    pub d2: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Interfacial tension (N/m).
    pub sigma: f64,
    /// Wavenumber of the wave (1/m).
    pub k: f64,
}

impl Streams {
    fn r(&self) -> (f64, f64) {
        (
            self.rho1 / (self.k * self.d1).tanh(),
            self.rho2 / (self.k * self.d2).tanh(),
        )
    }

    /// n² (1/s²) of linear theory: positive where the wave grows as e^{nt}, negative where it
    /// oscillates at ω = √(−n²).
    pub fn n_squared(&self) -> f64 {
        let (r1, r2) = self.r();
        let du = self.u1 - self.u2;
        let k = self.k;
        k * k * r1 * r2 * du * du / ((r1 + r2) * (r1 + r2))
            - (self.g * k * (self.rho2 - self.rho1) + self.sigma * k.powi(3)) / (r1 + r2)
    }

    /// The velocity difference |ΔU| (m/s) below which the wave does not grow.
    pub fn threshold(&self) -> f64 {
        let (r1, r2) = self.r();
        let k = self.k;
        ((self.g * k * (self.rho2 - self.rho1) + self.sigma * k.powi(3)) * (r1 + r2)
            / (k * k * r1 * r2))
            .max(0.0)
            .sqrt()
    }

    /// The same streams with both velocities scaled by `s`.
    pub fn scaled(&self, s: f64) -> Self {
        Self {
            u1: self.u1 * s,
            u2: self.u2 * s,
            ..*self
        }
    }
}

/// The rate r (1/s) minimising Σ (ln a − ln(a₀ shape(r t)))² over `curve` (t, a), a₀ its
/// first value, by a fine scan then a golden-section search; NaN with fewer than three
/// points or a non-positive amplitude.
pub fn fit_rate(curve: &[(f64, f64)], shape: fn(f64) -> f64, max: f64) -> f64 {
    let Some(&(_, a0)) = curve.first() else {
        return f64::NAN;
    };
    if curve.len() < 3 || curve.iter().any(|p| p.1.is_nan() || p.1 <= 0.0) {
        return f64::NAN;
    }
    let cost = |r: f64| -> f64 {
        curve
            .iter()
            .map(|&(t, a)| {
                let m = a0 * shape(r * t);
                if m > 0.0 {
                    (a.ln() - m.ln()).powi(2)
                } else {
                    1e6
                }
            })
            .sum()
    };
    let steps = 2000;
    let best = (0..=steps)
        .map(|i| max * i as f64 / steps as f64)
        .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
        .unwrap_or(f64::NAN);
    let h = max / steps as f64;
    let (mut lo, mut hi) = ((best - h).max(0.0), best + h);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let a = hi - phi * (hi - lo);
        let b = lo + phi * (hi - lo);
        if cost(a) < cost(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    0.5 * (lo + hi)
}

/// The growth rate fitted to the linear stage of `curve` (amplitudes up to `LINEAR` a₀),
/// with the end of the window (s).
pub fn growth_rate(curve: &[(f64, f64)]) -> (f64, f64) {
    let Some(&(_, a0)) = curve.first() else {
        return (f64::NAN, f64::NAN);
    };
    let end = curve
        .iter()
        .position(|p| p.1 > LINEAR * a0)
        .unwrap_or(curve.len());
    let window = &curve[..end];
    (
        fit_rate(window, f64::cosh, 20.0),
        window.last().map_or(f64::NAN, |p| p.0),
    )
}

/// The oscillation frequency fitted to a stable run's `curve` as a₀ |cos ωt|, over the
/// whole curve (the stable run ends at t = 1/ω, before the first zero of cos ωt).
pub fn frequency(curve: &[(f64, f64)]) -> f64 {
    fit_rate(curve, |x| x.cos().abs().max(1e-6), 20.0)
}

/// The metrics of the unstable and the stable run; `tolerance` is that of the growth rate.
pub fn metrics(
    s: &Streams,
    unstable: &[(f64, f64)],
    stable: &[(f64, f64)],
    tolerance: f64,
) -> Vec<Metric> {
    let n_theory = s.n_squared().max(0.0).sqrt();
    let (n, t_fit) = growth_rate(unstable);
    let slow = s.scaled(STABLE_SHARE * s.threshold() / (s.u1 - s.u2).abs());
    let omega_theory = (-slow.n_squared()).max(0.0).sqrt();
    let omega = frequency(stable);
    let a0 = stable.first().map_or(f64::NAN, |p| p.1);
    let worst = stable.iter().map(|p| p.1).fold(f64::NAN, f64::max);
    vec![
        Metric::within_rel(
            "growth_rate",
            &format!(
                "n fitted as a₀ cosh(nt) to the wave's amplitude while a ≤ {LINEAR} a₀ (t ≤ {} s), against linear theory ({} 1/s) within {}%",
                fmt_num(t_fit),
                fmt_num(n_theory),
                fmt_num(100.0 * tolerance)
            ),
            n,
            n_theory,
            tolerance,
            "1/s",
        ),
        Metric::at_most(
            "stable_growth",
            &format!(
                "largest amplitude over a₀ with ΔU = {} m/s ({STABLE_SHARE} of the threshold {} m/s): the wave must not grow",
                fmt_num((slow.u1 - slow.u2).abs()),
                fmt_num(s.threshold())
            ),
            worst / a0,
            STABLE_GROWTH,
            "",
        ),
        Metric::within_rel(
            "stable_frequency",
            &format!(
                "ω fitted as a₀ |cos ωt| to the stable run, against ω = √(−n²) = {} 1/s within 10%",
                fmt_num(omega_theory)
            ),
            omega,
            omega_theory,
            TOLERANCE,
            "1/s",
        ),
    ]
}

/// The streams of the case as built: densities and velocities of the phases `oil` (above)
/// and `water` (below), depths from their particles, k from the mode monitor.
fn streams(run: &ShippedRun) -> anyhow::Result<(Streams, String)> {
    let case = &run.case;
    let spec = &case.spec;
    let monitor = spec
        .monitors
        .iter()
        .find(|m| m.kind == MonitorKind::Mode)
        .ok_or_else(|| anyhow!("case {CASE} has no mode monitor"))?;
    let lambda = monitor
        .wavelength
        .ok_or_else(|| anyhow!("case {CASE}: the mode monitor has no wavelength"))?;
    let velocity = |phase: &str| -> anyhow::Result<f64> {
        let r = spec
            .fluid
            .iter()
            .find(|r| r.phase == phase)
            .ok_or_else(|| anyhow!("case {CASE} has no {phase} region"))?;
        Ok(r.velocity.unwrap_or_default()[0])
    };
    let (water, oil) = (phase_index(case, "water")?, phase_index(case, "oil")?);
    let sim = case
        .simulation()
        .map_err(|e| anyhow!("case {CASE} does not validate: {e}"))?;
    let period = sim
        .case
        .period_x
        .ok_or_else(|| anyhow!("case {CASE} is not periodic in x"))?;
    let p = &sim.particles;
    let dx = spec.resolution.dx;
    let depth = |ph: usize| {
        (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid && p.phase[i] as usize == ph)
            .count() as f64
            * dx
            * dx
            / period
    };
    let sigma = spec.interfaces.first().map_or(0.0, |i| i.surface_tension);
    Ok((
        Streams {
            rho1: spec.phases[oil].rho0,
            rho2: spec.phases[water].rho0,
            u1: velocity("oil")?,
            u2: velocity("water")?,
            d1: depth(oil),
            d2: depth(water),
            g: gravity(case),
            sigma,
            k: 2.0 * std::f64::consts::PI / lambda,
        },
        format!("{}_oil_amplitude", monitor.name),
    ))
}

fn amplitude(run: &ShippedRun, column: &str) -> anyhow::Result<Vec<(f64, f64)>> {
    let path = run.out_dir.join(MONITORS_FILE);
    read_table(&path)?
        .curve("t", column)
        .with_context(|| format!("{} of the run of {CASE}", path.display()))
}

/// `--quick`: the oil polygon's interface vertices (those below its top) moved
/// [`QUICK_SCALE`] times as far from their mean height, as a `--set` override.
fn quick_interface(case: &oilsph_io::case_file::LoadedCase) -> anyhow::Result<String> {
    let (k, region) = case
        .spec
        .fluid
        .iter()
        .enumerate()
        .find(|(_, r)| r.phase == "oil" && r.points.is_some())
        .ok_or_else(|| anyhow!("case {CASE} has no oil polygon"))?;
    let pts = region.points.as_deref().unwrap_or_default();
    let top = pts.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    let below: Vec<f64> = pts.iter().map(|p| p[1]).filter(|&y| y < top).collect();
    let mean = below.iter().sum::<f64>() / below.len().max(1) as f64;
    let moved: Vec<String> = pts
        .iter()
        .map(|p| {
            let y = if p[1] < top {
                mean + QUICK_SCALE * (p[1] - mean)
            } else {
                p[1]
            };
            format!("[{:?}, {:?}]", p[0], y)
        })
        .collect();
    Ok(format!("fluid.{k}.points=[{}]", moved.join(", ")))
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let quick: Vec<String> = if ctx.quick {
        let case = crate::load_shipped(ctx, CASE, &[])?;
        vec![
            format!("resolution.dx={:?}", ctx.dx_or(QUICK_DX)),
            "time.end=0.6".into(),
            quick_interface(&case)?,
        ]
    } else {
        Vec::new()
    };
    let unstable = run_shipped(ctx, CASE, &quick, "unstable")?;
    let (s, column) = streams(&unstable)?;
    let scale = STABLE_SHARE * s.threshold() / (s.u1 - s.u2).abs();
    let slow = s.scaled(scale);
    let mut overrides = quick.clone();
    // The stable run ends before the fitted |cos ωt| first reaches zero.
    let omega = (-slow.n_squared()).max(0.0).sqrt();
    overrides.push(format!("time.end={:?}", (1.0 / omega).min(1.2)));
    for (k, r) in unstable.case.spec.fluid.iter().enumerate() {
        if let Some(v) = r.velocity {
            overrides.push(format!(
                "fluid.{k}.velocity=[{:?}, {:?}]",
                v[0] * scale,
                v[1] * scale
            ));
        }
    }
    let stable = run_shipped(ctx, CASE, &overrides, "stable")?;
    let a_unstable = amplitude(&unstable, &column)?;
    let a_stable = amplitude(&stable, &column)?;
    let tolerance = if ctx.quick {
        QUICK_TOLERANCE
    } else {
        TOLERANCE
    };
    let metrics = metrics(&s, &a_unstable, &a_stable, tolerance);
    let n = s.n_squared().max(0.0).sqrt();
    let a0 = a_unstable.first().map_or(f64::NAN, |p| p.1);
    let b0 = a_stable.first().map_or(f64::NAN, |p| p.1);
    let t_end = a_unstable.last().map_or(0.0, |p| p.0);
    let t_stable = a_stable.last().map_or(0.0, |p| p.0);
    let theory = |f: &dyn Fn(f64) -> f64, t1: f64| -> Vec<(f64, f64)> {
        (0..=100)
            .map(|i| {
                let t = t1 * i as f64 / 100.0;
                (t, f(t))
            })
            .collect()
    };
    let plot = PlotSpec {
        title: format!(
            "Kelvin–Helmholtz: amplitude of the {} m wave (dx = {} m)",
            fmt_num(2.0 * std::f64::consts::PI / s.k),
            unstable.case.spec.resolution.dx
        ),
        x_label: "t (s)".into(),
        y_label: "a / a₀".into(),
        series: vec![
            Series::line(
                format!("ΔU = {} m/s", fmt_num(s.u1 - s.u2)),
                a_unstable.iter().map(|p| (p.0, p.1 / a0)).collect(),
            ),
            Series::line(
                format!("theory cosh(nt), n = {} 1/s", fmt_num(n)),
                theory(&|t| (n * t).cosh(), t_end),
            ),
            Series::line(
                format!("ΔU = {} m/s", fmt_num(slow.u1 - slow.u2)),
                a_stable.iter().map(|p| (p.0, p.1 / b0)).collect(),
            ),
            Series::line(
                format!("theory |cos ωt|, ω = {} 1/s", fmt_num(omega)),
                theory(&|t| (omega * t).cos().abs(), t_stable),
            ),
        ],
    };
    let notes = vec![format!(
        "Oil {} kg/m³ at {} m/s over water {} kg/m³ at {} m/s, depths {} and {} m (from the particles), σ = {} N/m, g = {} m/s², k = {} 1/m: threshold ΔU_c = {} m/s. The amplitude is the wave's part of the oil layer's thickness inside the monitor's box (`{column}` in `monitors.csv`). Past about {LINEAR} a₀ the interface's short waves (which grow faster, n ∝ k, without surface tension) roll up and mix the interface at the particle scale; only the linear stage is compared. The fitted rate is not converged: with σ = 0 the problem is ill-posed, and at α = 0.02 the same fit gives −5%, +17% and +29% at dx 0.02, 0.01 and 0.005 m, the particle-scale waves growing inside the window; with surface tension that keeps the short waves stable the start follows theory and the wave then falls behind, as the Rayleigh–Taylor interface does (`docs/validation.md`, `kelvin_helmholtz`).",
        fmt_num(s.rho1),
        fmt_num(s.u1),
        fmt_num(s.rho2),
        fmt_num(s.u2),
        fmt_num(s.d1),
        fmt_num(s.d2),
        fmt_num(s.sigma),
        fmt_num(s.g),
        fmt_num(s.k),
        fmt_num(s.threshold())
    )];
    Ok(Outcome {
        metrics,
        plots: vec![("amplitude".into(), plot)],
        notes,
        runs: vec![stable.info, unstable.info],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: Streams = Streams {
        rho1: 900.0,
        rho2: 1000.0,
        u1: 0.5,
        u2: -0.5,
        d1: 0.5,
        d2: 0.5,
        g: 9.81,
        sigma: 0.0,
        k: 2.0 * std::f64::consts::PI,
    };

    #[test]
    fn deep_streams_give_chandrasekhars_rate() {
        // Deep layers (coth → 1): n² = k² ρ₁ρ₂ΔU²/(ρ₁+ρ₂)² − g k (ρ₂−ρ₁)/(ρ₁+ρ₂) − σk³/(ρ₁+ρ₂).
        let deep = Streams {
            d1: 50.0,
            d2: 50.0,
            sigma: 0.03,
            ..S
        };
        let k = deep.k;
        let want = k * k * 900.0 * 1000.0 / (1900.0 * 1900.0)
            - 9.81 * k * 100.0 / 1900.0
            - 0.03 * k.powi(3) / 1900.0;
        assert!((deep.n_squared() - want).abs() < 1e-9 * want);
        // The case: n = 2.571 1/s, threshold 0.574 m/s.
        assert!(
            (S.n_squared().sqrt() - 2.571).abs() < 1e-3,
            "{}",
            S.n_squared()
        );
        assert!((S.threshold() - 0.5737).abs() < 1e-3, "{}", S.threshold());
        assert!(S.scaled(S.threshold() / 1.0).n_squared().abs() < 1e-9);
        assert!(S.scaled(0.5).n_squared() < 0.0);
    }

    fn curve(f: impl Fn(f64) -> f64, t1: f64) -> Vec<(f64, f64)> {
        (0..=50)
            .map(|i| {
                let t = t1 * i as f64 / 50.0;
                (t, 0.01 * f(t))
            })
            .collect()
    }

    #[test]
    fn the_fits_recover_the_rates_they_are_given() {
        let (n, t) = growth_rate(&curve(|t| (2.5 * t).cosh(), 1.0));
        assert!((n - 2.5).abs() < 1e-3, "{n}");
        // cosh(2.5 t) = 1.5 at t = 0.3847: the window ends there.
        assert!((t - 0.38).abs() < 0.021, "{t}");
        let w = frequency(&curve(|t| (1.3 * t).cos(), 0.7));
        assert!((w - 1.3).abs() < 1e-3, "{w}");
    }

    #[test]
    fn a_wave_that_grows_too_fast_or_a_stable_one_that_grows_fails() {
        let slow = S.scaled(STABLE_SHARE * S.threshold());
        let omega = (-slow.n_squared()).sqrt();
        let n = S.n_squared().sqrt();
        let stable = curve(|t| (omega * t).cos(), 0.7);
        let good = metrics(&S, &curve(|t| (n * t).cosh(), 0.6), &stable, TOLERANCE);
        assert!(good.iter().all(|m| m.pass), "{good:#?}");
        let fast = metrics(
            &S,
            &curve(|t| (1.3 * n * t).cosh(), 0.6),
            &stable,
            TOLERANCE,
        );
        assert!(!fast[0].pass && fast[1].pass && fast[2].pass);
        let growing = metrics(
            &S,
            &curve(|t| (n * t).cosh(), 0.6),
            &curve(|t| 1.0 + t, 0.7),
            TOLERANCE,
        );
        assert!(good[0].pass && !growing[1].pass && !growing[2].pass);
    }
}
