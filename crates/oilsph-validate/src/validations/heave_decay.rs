//! `heave_decay`: a floating box released below its equilibrium in still water.
//!
//! Runs `cases/heave_decay.toml`: the free body `box` (a rectangle `min`–`max` of density
//! ρ_b, heave only) in water of density ρ (the first phase) in a tank of width W (the first
//! fluid region), held until its `start` time, then released. Judged:
//! - `draft_rel_error`: the draft at rest at the end against Archimedes, d = m/(ρ B),
//!   **within 1%**. The level is the water's own: W ℓ = V + B d with V = Σ m/ρ over the
//!   fluid particles of the final state (the surface is flat at rest), so
//!   d = (V/W − y_bottom)/(1 − B/W), y_bottom the box's bottom averaged over the last
//!   0.5 s.
//! - `natural_period_rel_error`: the undamped natural period T_n of the linear damped
//!   oscillator y − y_eq = e^{−ζω_n s}(a cos ω_d s + b sin ω_d s) fitted by least squares to
//!   the first 1.2 s after the release (a strongly damped heave crosses its equilibrium
//!   only once or twice, too few for a period from crossings) against
//!   T = 2π √((m + m_a)/(ρ g B)), **within 5%**, with m_a the heave added mass of the box
//!   at high frequency: half that of the box and its mirror image in the free surface (a
//!   rectangle B wide and 2d long in the direction of motion) in unbounded fluid,
//!   m_a = ½ C_A ρ π (B/2)², C_A of a rectangle from Patton (1965), as tabulated in
//!   DNV-RP-C205 (2010), Table A-1.
//!
//! Reported: the damped period, ζ, the fit's residual, the added mass the period implies
//! and the overshoot.

use crate::report::fmt_num;
use crate::{
    gravity, run_shipped, Context, Entry, Metric, Outcome, PlotSpec, Series, ShippedRun, Table,
};
use anyhow::{anyhow, Context as _};
use oilsph_core::particles::Kind;
use oilsph_io::output::read_checkpoint;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "heave_decay",
    summary: "Floating box released 2 cm below equilibrium: draft within 1% of Archimedes, natural heave period within 5% of 2 pi sqrt((m + m_a)/(rho g B))",
    run,
};

const CASE: &str = "heave_decay";
const BODY: &str = "box";
/// Tolerance of the draft (relative).
pub const DRAFT_TOL: f64 = 0.01;
/// Tolerance of the period (relative).
pub const PERIOD_TOL: f64 = 0.05;
/// The fit of the heave record covers this long after the release (s).
pub const FIT_WINDOW: f64 = 1.2;

/// Patton's (1965) added-mass coefficient C_A = m_a/(ρ π a²) of a rectangle 2a across the
/// motion and 2b along it, in unbounded fluid, against a/b (DNV-RP-C205, Table A-1);
/// linear between the tabulated ratios, the end values beyond them.
pub fn rectangle_added_mass_coefficient(a_over_b: f64) -> f64 {
    const TABLE: [(f64, f64); 7] = [
        (0.1, 2.23),
        (0.2, 1.98),
        (0.5, 1.70),
        (1.0, 1.51),
        (2.0, 1.36),
        (5.0, 1.21),
        (10.0, 1.14),
    ];
    if a_over_b <= TABLE[0].0 {
        return TABLE[0].1;
    }
    for w in TABLE.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if a_over_b <= x1 {
            return y0 + (y1 - y0) * (a_over_b - x0) / (x1 - x0);
        }
    }
    TABLE[TABLE.len() - 1].1
}

/// What the heave record says after the release: the linear damped oscillator that fits
/// it best.
#[derive(Clone, Debug, PartialEq)]
pub struct Heave {
    /// Equilibrium height of the centre of mass (m): the mean over the last `tail` s.
    pub y_eq: f64,
    /// Undamped natural period T_n (s) of the fit.
    pub natural_period: f64,
    /// Damping ratio ζ of the fit.
    pub zeta: f64,
    /// Damped period 2π/ω_d = T_n/√(1 − ζ²) (s).
    pub damped_period: f64,
    /// Root-mean-square residual of the fit (m).
    pub residual: f64,
    /// The first extreme of y − y_eq after the release (m).
    pub overshoot: f64,
}

/// The least-squares residual of y ≈ e^{−ζωs}(a cos ω_d s + b sin ω_d s) over `pts`
/// (s, y − y_eq), a and b fitted for the given T_n (s) and ζ.
fn residual(pts: &[(f64, f64)], tn: f64, zeta: f64) -> f64 {
    let wn = std::f64::consts::TAU / tn;
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let (mut s11, mut s12, mut s22, mut r1, mut r2, mut yy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for &(s, y) in pts {
        let e = (-zeta * wn * s).exp();
        let (a, b) = (e * (wd * s).cos(), e * (wd * s).sin());
        s11 += a * a;
        s12 += a * b;
        s22 += b * b;
        r1 += a * y;
        r2 += b * y;
        yy += y * y;
    }
    let det = s11 * s22 - s12 * s12;
    if det <= 0.0 {
        return f64::INFINITY;
    }
    let ca = (r1 * s22 - r2 * s12) / det;
    let cb = (s11 * r2 - s12 * r1) / det;
    // Σ (y − ca a − cb b)² expanded with the normal equations.
    (yy - ca * r1 - cb * r2).max(0.0)
}

/// Fits the heave record (t, y) released at `t_release` (s) with a linear damped oscillator
/// over `window` s after the release (a grid over T_n and ζ, refined twice); the equilibrium
/// is the mean over the last `tail` s.
pub fn heave(
    record: &[(f64, f64)],
    t_release: f64,
    window: f64,
    tail: f64,
) -> anyhow::Result<Heave> {
    let t_end = record
        .last()
        .map(|p| p.0)
        .ok_or_else(|| anyhow!("no rows"))?;
    let last: Vec<f64> = record
        .iter()
        .filter(|p| p.0 >= t_end - tail)
        .map(|p| p.1)
        .collect();
    let y_eq = last.iter().sum::<f64>() / last.len() as f64;
    let pts: Vec<(f64, f64)> = record
        .iter()
        .filter(|p| p.0 >= t_release && p.0 <= t_release + window)
        .map(|&(t, y)| (t - t_release, y - y_eq))
        .collect();
    if pts.len() < 20 {
        return Err(anyhow!(
            "{} rows in the {window} s after the release: too few to fit (write diagnostics more often)",
            pts.len()
        ));
    }
    let (mut tn, mut zeta) = (1.0, 0.1);
    let (mut t_step, mut z_step): (f64, f64) = (0.01, 0.01);
    let (mut t_lo, mut t_hi, mut z_lo, mut z_hi): (f64, f64, f64, f64) = (0.2, 4.0, 0.0, 0.95);
    for _ in 0..3 {
        let mut best = f64::INFINITY;
        let nt = ((t_hi - t_lo) / t_step).round() as usize;
        let nz = ((z_hi - z_lo) / z_step).round() as usize;
        for i in 0..=nt {
            for j in 0..=nz {
                let (t, z) = (t_lo + i as f64 * t_step, z_lo + j as f64 * z_step);
                let r = residual(&pts, t, z);
                if r < best {
                    best = r;
                    (tn, zeta) = (t, z);
                }
            }
        }
        (t_lo, t_hi) = ((tn - t_step).max(0.05), tn + t_step);
        (z_lo, z_hi) = ((zeta - z_step).max(0.0), (zeta + z_step).min(0.99));
        t_step /= 20.0;
        z_step /= 20.0;
    }
    let after: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.1 > 0.0).collect();
    let overshoot = after.iter().map(|p| p.1).fold(0.0, f64::max);
    Ok(Heave {
        y_eq,
        natural_period: tn,
        zeta,
        damped_period: tn / (1.0 - zeta * zeta).sqrt(),
        residual: (residual(&pts, tn, zeta) / pts.len() as f64).sqrt(),
        overshoot,
    })
}

/// The box and the tank, from the case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup {
    /// Width B (m).
    pub width: f64,
    /// Height (m).
    pub height: f64,
    /// Mass m (kg/m).
    pub mass: f64,
    /// Water density ρ (kg/m³).
    pub rho: f64,
    /// g (m/s²).
    pub g: f64,
    /// Tank width W (m).
    pub tank: f64,
    /// Release time (s).
    pub release: f64,
}

fn setup(run: &ShippedRun) -> anyhow::Result<Setup> {
    let spec = &run.case.spec;
    let b = spec
        .bodies
        .iter()
        .find(|b| b.name == BODY)
        .ok_or_else(|| anyhow!("case {CASE}: no body \"{BODY}\""))?;
    let (Some(lo), Some(hi), Some(density)) = (b.min, b.max, b.motion.density) else {
        return Err(anyhow!(
            "case {CASE}: body \"{BODY}\" must be a rectangle (min, max) with a density"
        ));
    };
    let fluid = spec
        .fluid
        .first()
        .and_then(|r| r.min.zip(r.max))
        .ok_or_else(|| anyhow!("case {CASE}: fluid[0] must be the water rectangle"))?;
    let (width, height) = (hi[0] - lo[0], hi[1] - lo[1]);
    Ok(Setup {
        width,
        height,
        mass: density * width * height,
        rho: spec.phases[0].rho0,
        g: gravity(&run.case),
        tank: fluid.1[0] - fluid.0[0],
        release: b.motion.start,
    })
}

/// The metrics from the heave record, the final fluid volume V (m²) and the setup.
pub fn metrics(
    record: &[(f64, f64)],
    volume: f64,
    s: &Setup,
) -> anyhow::Result<(Vec<Metric>, Heave, f64)> {
    let h = heave(record, s.release, FIT_WINDOW, 0.5)?;
    let bottom = h.y_eq - 0.5 * s.height;
    let draft = (volume / s.tank - bottom) / (1.0 - s.width / s.tank);
    let archimedes = s.mass / (s.rho * s.width);
    let c_a = rectangle_added_mass_coefficient(0.5 * s.width / archimedes);
    let m_a = 0.5 * c_a * s.rho * std::f64::consts::PI * (0.5 * s.width).powi(2);
    let stiffness = s.rho * s.g * s.width;
    let period = std::f64::consts::TAU * ((s.mass + m_a) / stiffness).sqrt();
    let implied = stiffness * (h.natural_period / std::f64::consts::TAU).powi(2) - s.mass;
    let overshoot = h.overshoot;
    let metrics = vec![
        Metric::at_most(
            "draft_rel_error",
            &format!(
                "|d − d_A|/d_A: draft at rest {} m (from the water's volume and the box's height at the end) against Archimedes d_A = m/(ρ B) = {} m",
                fmt_num(draft),
                fmt_num(archimedes)
            ),
            ((draft - archimedes) / archimedes).abs(),
            DRAFT_TOL,
            "",
        ),
        Metric::at_most(
            "natural_period_rel_error",
            &format!(
                "|T_n − T|/T: natural heave period T_n = {} s (of the damped oscillator fitted to the first {FIT_WINDOW} s after the release) against 2π √((m + m_a)/(ρ g B)) = {} s, m_a = ½ C_A ρ π (B/2)² = {} kg/m (C_A = {:.3}, Patton 1965, the high-frequency limit)",
                fmt_num(h.natural_period),
                fmt_num(period),
                fmt_num(m_a),
                c_a
            ),
            ((h.natural_period - period) / period).abs(),
            PERIOD_TOL,
            "",
        ),
        Metric::info(
            "damped_period",
            "T_d = T_n/√(1 − ζ²) of the fit",
            h.damped_period,
            "s",
        ),
        Metric::info("damping_ratio", "ζ of the fit", h.zeta, ""),
        Metric::info(
            "fit_rms_residual",
            "root-mean-square residual of the fitted oscillator",
            h.residual,
            "m",
        ),
        Metric::info(
            "implied_added_mass",
            "ρ g B (T_n/2π)² − m: the added mass that the natural period implies",
            implied,
            "kg/m",
        ),
        Metric::info(
            "first_overshoot",
            "the highest y − y_eq after the release (the release is 0.02 m below)",
            overshoot,
            "m",
        ),
    ];
    Ok((metrics, h, draft))
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let overrides: Vec<String> = if ctx.quick {
        vec!["time.end=2.5".into()]
    } else {
        Vec::new()
    };
    let dx_default = if ctx.quick { 0.02 } else { 0.01 };
    let ctx = Context {
        dx: Some(ctx.dx_or(dx_default)),
        ..ctx.clone()
    };
    let run = run_shipped(&ctx, CASE, &overrides, "run")?;
    let s = setup(&run)?;
    let diag: &Table = &run.diagnostics;
    let record = diag
        .curve("t", &format!("{BODY}_y"))
        .with_context(|| crate::diagnostics_of(&run))?;
    let key = oilsph_run::checkpoint_key(&run.case.spec)?;
    let cp = read_checkpoint(&run.out_dir, &key)?;
    let p = &cp.particles;
    let volume: f64 = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Fluid)
        .map(|i| p.mass[i] / p.rho[i])
        .sum();
    let (metrics, h, draft) = metrics(&record, volume, &s)?;
    let dx = run.info.dx;
    let t_end = record.last().map_or(0.0, |p| p.0);
    let notes = vec![
        format!(
            "Box {} m x {} m, m = {} kg/m, in water {} kg/m3 in a tank {} m wide, dx = {dx} m (B/dx = {:.0}), released at t = {} s, to t = {} s. Equilibrium of the centre of mass y_eq = {} m, draft {} m.",
            s.width, s.height, fmt_num(s.mass), s.rho, s.tank, s.width / dx, s.release,
            fmt_num(t_end), fmt_num(h.y_eq), fmt_num(draft)
        ),
        "**The draft** converges with dx: the fluid's pressure also pushes the box's bottom corners up from beside them, so the box floats as if about one dx wider (−9% at B/dx = 15, −3% at B/dx = 30; docs/validation.md). 1% needs B/dx of about 100.".into(),
        "**The period** is compared with the high-frequency limit of the added mass, the only tabulated 2D coefficient for a rectangle at the surface; the heave added mass of a 2D section depends on the frequency (Vugts 1968) and at ω²B/(2g) below 1 lies well below that limit for a section this wide, so the natural period falls short of the formula. The implied added mass is reported for comparison with a frequency-dependent coefficient.".into(),
    ];
    let plot = PlotSpec {
        title: format!("Heave decay (dx = {dx} m)"),
        x_label: "t (s)".into(),
        y_label: "y − y_eq (m)".into(),
        series: vec![
            Series::line(
                "centre of mass",
                record.iter().map(|&(t, y)| (t, y - h.y_eq)).collect(),
            ),
            Series::line("equilibrium", vec![(0.0, 0.0), (t_end, 0.0)]),
        ],
    };
    Ok(Outcome {
        metrics,
        plots: vec![("heave".into(), plot)],
        notes,
        runs: vec![run.info],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> Setup {
        Setup {
            width: 0.3,
            height: 0.2,
            mass: 30.0,
            rho: 1000.0,
            g: 9.81,
            tank: 4.0,
            release: 0.3,
        }
    }

    /// A damped oscillation y = y_eq − A e^{−ζωt} cos(ω_d t) is read back exactly.
    #[test]
    fn a_damped_oscillation_gives_its_period_and_damping() {
        let (zeta, tn, y_eq): (f64, f64, f64) = (0.2, 0.8, 0.5);
        let wn = std::f64::consts::TAU / tn;
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let record: Vec<(f64, f64)> = (0..=400)
            .map(|k| {
                let t = k as f64 * 1e-2;
                let s = (t - 0.3).max(0.0);
                (t, y_eq - 0.02 * (-zeta * wn * s).exp() * (wd * s).cos())
            })
            .collect();
        let h = heave(&record, 0.3, 1.2, 0.5).unwrap();
        assert!((h.damped_period - std::f64::consts::TAU / wd).abs() < 1e-3);
        assert!((h.zeta - zeta).abs() < 2e-3, "{}", h.zeta);
        assert!((h.natural_period - tn).abs() < 2e-3, "{}", h.natural_period);
    }

    #[test]
    fn the_formula_and_the_table() {
        assert_eq!(rectangle_added_mass_coefficient(1.0), 1.51);
        assert!((rectangle_added_mass_coefficient(1.5) - 1.435).abs() < 1e-12);
        assert_eq!(rectangle_added_mass_coefficient(100.0), 1.14);
        // A record with the formula's period and no damping passes on the period; a draft
        // equal to Archimedes' from a matching volume passes too.
        let s = setup();
        let m_a = 0.5 * 1.435 * 1000.0 * std::f64::consts::PI * 0.15f64.powi(2);
        let t = std::f64::consts::TAU * ((30.0 + m_a) / (1000.0 * 9.81 * 0.3)).sqrt();
        let (wn, zeta): (f64, f64) = (std::f64::consts::TAU / t, 0.25);
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let y_eq = 0.5;
        let record: Vec<(f64, f64)> = (0..=600)
            .map(|k| {
                let tt = k as f64 * 1e-2;
                let s = (tt - 0.3).max(0.0);
                (tt, y_eq - 0.02 * (-zeta * wn * s).exp() * (wd * s).cos())
            })
            .collect();
        let d = 0.1;
        let bottom = y_eq - 0.1;
        let volume = (bottom + d) * s.tank - s.width * d;
        let (m, _, draft) = metrics(&record, volume, &s).unwrap();
        assert!((draft - d).abs() < 2e-3, "{draft}");
        assert!(m[0].pass && m[1].pass, "{m:#?}");
        // A box floating 3% high fails the draft; a period 10% long fails the period.
        let (m, _, _) = metrics(&record, volume - 0.003 * s.tank, &s).unwrap();
        assert!(!m[0].pass && m[1].pass);
        let slow: Vec<(f64, f64)> = record
            .iter()
            .map(|&(tt, y)| (0.3 + (tt - 0.3) * 1.1, y))
            .collect();
        let (m, _, _) = metrics(&slow, volume, &s).unwrap();
        assert!(!m[1].pass);
    }
}
