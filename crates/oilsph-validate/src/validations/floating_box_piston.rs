//! `floating_box_piston`: a floating box in regular waves from a piston (Ren et al. 2015).
//!
//! Runs `cases/floating_box_piston.toml` (DualSPHysics' example `CaseFloatingWavesVal2`: a
//! 0.3 m × 0.2 m box of relative density 0.5 free in x, y and θ, waves H = 0.1 m,
//! T = 1.2 s in 0.4 m of water from Madsen's second-order piston, a beach) and compares the
//! box's motion with the measurements of Ren et al. (2015),
//! `data/reference/ren2015_floating_box_piston_waves.csv` (107 samples from 1.81 to
//! 8.88 s). The series are displacements from the box as built: surge x − x₀ and heave
//! y − y₀ of the centre of mass, and roll −(θ − θ₀) in degrees (the data's roll is positive
//! clockwise with x from the piston to the beach and y up, the sign of DualSPHysics'
//! pitch; its first crest rolls the box by +15°). Our curves, sampled every diagnostics
//! interval, are interpolated linearly at the measured times. Judged over the whole record:
//! - `surge_rmse` **below 7.6 cm**, `heave_rmse` **below 18 mm**, `roll_rmse` **below
//!   3.6°**: the RMSEs of DualSPHysics 5.4 (its GPU run of the distributed case at
//!   dx = 0.005 m, 91,115 particles) against the same measurements over the same record, as
//!   reported by SPHExample's validation of the case (repository AhmedSalih3d/SPHExample,
//!   `gpu_version/README.md`, "Piston waves"). Ours must be lower.
//!
//! `--quick` (dx = 0.02 m, to t = 4 s: the first two waves and a half) judges coarser
//! limits that a locked degree of freedom, a box of relative density 0.7 (heave 55 mm) or
//! the roll's sign turned still fails: surge
//! below 7.6 cm, heave below 35 mm, roll below 7° (the measured series' own RMS over that
//! record: 9.5 cm, 31 mm, 9.5°), and correlations with the measurements of at least 0.9
//! (surge), 0.4 (heave) and 0.75 (roll).
//!
//! Reported: the correlations, the RMSEs after the first wave (t ≥ 2.5 s, which both
//! SPH codes miss in the first half second of the record), the drift at the end of the
//! record against the measured one, and the lag: the time by which our heave is late
//! (the shift in ±0.3 s that minimises its RMSE) with the three RMSEs at that shift.

use crate::report::fmt_num;
use crate::{
    reference, reference_header, run_shipped, stats, Context, Entry, Metric, Outcome, PlotSpec,
    Series,
};
use anyhow::{anyhow, Context as _};
use oilsph_io::table::parse_table;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "floating_box_piston",
    summary: "Floating box in piston waves (Ren et al. 2015): surge, heave and roll RMSE below DualSPHysics' 7.6 cm, 18 mm and 3.6 deg",
    run,
};

const CASE: &str = "floating_box_piston";
const BODY: &str = "box";
/// The measurements (embedded).
pub const DATA: &str = "ren2015_floating_box_piston_waves.csv";
/// Default dx (m), and with `--quick`.
pub const DX: f64 = 0.01;
/// `--quick` dx (m).
pub const DX_QUICK: f64 = 0.02;
/// `--quick` end time (s).
pub const END_QUICK: f64 = 4.0;
/// The record after the first wave starts here (s).
pub const AFTER_FIRST_WAVE: f64 = 2.5;

/// The limits of one series: RMSE (unit of the series) and, with `--quick`, correlation.
#[derive(Clone, Copy, Debug)]
pub struct Limit {
    /// Series name (a column of the data).
    pub name: &'static str,
    /// Column of the data.
    pub column: &'static str,
    /// Unit of the series.
    pub unit: &'static str,
    /// RMSE limit of the full validation (DualSPHysics' RMSE).
    pub rmse: f64,
    /// RMSE limit with `--quick`.
    pub rmse_quick: f64,
    /// Lowest correlation with `--quick`.
    pub correlation_quick: f64,
}

/// Surge, heave and roll.
pub const LIMITS: [Limit; 3] = [
    Limit {
        name: "surge",
        column: "surge_m",
        unit: "m",
        rmse: 0.076,
        rmse_quick: 0.076,
        correlation_quick: 0.9,
    },
    Limit {
        name: "heave",
        column: "heave_m",
        unit: "m",
        rmse: 0.018,
        rmse_quick: 0.035,
        correlation_quick: 0.4,
    },
    Limit {
        name: "roll",
        column: "roll_deg",
        unit: "deg",
        rmse: 3.6,
        rmse_quick: 7.0,
        correlation_quick: 0.75,
    },
];

/// Our surge, heave and roll (the conventions of the data) from the body's diagnostics
/// columns x, y (m) and θ (degrees, counterclockwise).
pub fn motions(
    x: &[(f64, f64)],
    y: &[(f64, f64)],
    theta: &[(f64, f64)],
) -> anyhow::Result<[Vec<(f64, f64)>; 3]> {
    let from_start = |c: &[(f64, f64)], sign: f64| -> anyhow::Result<Vec<(f64, f64)>> {
        let first = c
            .first()
            .ok_or_else(|| anyhow!("the body's record is empty"))?
            .1;
        Ok(c.iter().map(|&(t, v)| (t, sign * (v - first))).collect())
    };
    Ok([
        from_start(x, 1.0)?,
        from_start(y, 1.0)?,
        from_start(theta, -1.0)?,
    ])
}

/// The largest lag tried (s).
pub const MAX_LAG: f64 = 0.3;

/// `curve` read `lag` later: the point (t, v) moves to (t − lag, v).
pub fn shifted(curve: &[(f64, f64)], lag: f64) -> Vec<(f64, f64)> {
    curve.iter().map(|&(t, v)| (t - lag, v)).collect()
}

/// The lag τ in [−max, max] (steps of 0.01 s) for which `curve` read τ later has the
/// smallest RMSE against `measured` (the first of equal ones; 0 when nothing compares).
pub fn best_lag(curve: &[(f64, f64)], measured: &[(f64, f64)], max: f64) -> f64 {
    let steps = (max / 0.01).round() as i64;
    let mut best = (f64::INFINITY, 0.0);
    for k in -steps..=steps {
        let lag = k as f64 * 0.01;
        if let Some(a) = stats::agreement(
            &shifted(curve, lag),
            measured,
            f64::NEG_INFINITY,
            f64::INFINITY,
        ) {
            if a.rmse < best.0 {
                best = (a.rmse, lag);
            }
        }
    }
    best.1
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let overrides: Vec<String> = if ctx.quick {
        vec![format!("time.end={END_QUICK}")]
    } else {
        Vec::new()
    };
    let ctx = Context {
        dx: Some(ctx.dx_or(if ctx.quick { DX_QUICK } else { DX })),
        ..ctx.clone()
    };
    let text = reference(DATA)?;
    let data = parse_table(text, DATA)?;
    let run = run_shipped(&ctx, CASE, &overrides, "run")?;
    let diag = &run.diagnostics;
    let col = |c: &str| {
        diag.curve("t", &format!("{BODY}_{c}"))
            .with_context(|| crate::diagnostics_of(&run))
    };
    let ours = motions(&col("x")?, &col("y")?, &col("theta")?)?;
    let t_end = ours[0].last().map_or(0.0, |p| p.0);
    let mut metrics = Vec::new();
    let mut plots = Vec::new();
    let dx = run.info.dx;
    let measured_all: Vec<Vec<(f64, f64)>> = LIMITS
        .iter()
        .map(|l| data.curve("t_s", l.column))
        .collect::<anyhow::Result<_>>()?;
    for ((limit, curve), measured) in LIMITS.iter().zip(&ours).zip(&measured_all) {
        let all = stats::agreement(curve, measured, f64::NEG_INFINITY, f64::INFINITY).ok_or_else(
            || anyhow!("the run (to t = {t_end} s) ends before the measurements begin"),
        )?;
        let last = measured
            .iter()
            .filter(|p| p.0 <= t_end)
            .map(|p| p.0)
            .fold(f64::NEG_INFINITY, f64::max);
        let span = format!(
            "{} measured samples from {} to {} s",
            all.count,
            fmt_num(measured.first().map_or(f64::NAN, |p| p.0)),
            fmt_num(last)
        );
        let (rmse_limit, unit) = (
            if ctx.quick {
                limit.rmse_quick
            } else {
                limit.rmse
            },
            limit.unit,
        );
        metrics.push(Metric::at_most(
            &format!("{}_rmse", limit.name),
            &format!(
                "RMSE of the {} against Ren et al. (2015) over the {span}{}",
                limit.name,
                if ctx.quick {
                    " (quick limit)".to_string()
                } else {
                    format!(" (DualSPHysics: {} {unit})", fmt_num(limit.rmse))
                }
            ),
            all.rmse,
            rmse_limit,
            unit,
        ));
        let corr_name = format!("{}_correlation", limit.name);
        let corr_text = format!("correlation of the {} with the measurements", limit.name);
        metrics.push(if ctx.quick {
            Metric::at_least(
                &corr_name,
                &corr_text,
                all.correlation,
                limit.correlation_quick,
                "",
            )
        } else {
            Metric::info(&corr_name, &corr_text, all.correlation, "")
        });
        if let Some(after) = stats::agreement(curve, measured, AFTER_FIRST_WAVE, f64::INFINITY) {
            metrics.push(Metric::info(
                &format!("{}_rmse_after_first_wave", limit.name),
                &format!("RMSE of the {} for t ≥ {AFTER_FIRST_WAVE} s", limit.name),
                after.rmse,
                unit,
            ));
        }
        if limit.name == "surge" {
            let (ours_end, theirs) = (
                stats::interp(curve, last).unwrap_or(f64::NAN),
                stats::interp(measured, last).unwrap_or(f64::NAN),
            );
            metrics.push(Metric::info(
                "drift",
                &format!(
                    "surge at t = {} s, the last measured sample of the run (measured: {} m)",
                    fmt_num(last),
                    fmt_num(theirs)
                ),
                ours_end,
                "m",
            ));
        }
        plots.push((
            limit.name.to_string(),
            PlotSpec {
                title: format!("Floating box in piston waves: {} (dx = {dx} m)", limit.name),
                x_label: "t (s)".into(),
                y_label: format!("{} ({unit})", limit.name),
                series: vec![
                    Series::line("oilsph", curve.clone()),
                    Series::markers("Ren et al. (2015)", measured.clone()),
                ],
            },
        ));
    }
    // How late we are: the lag τ that minimises the heave's RMSE of our curves read τ later.
    let lag = best_lag(&ours[1], &measured_all[1], MAX_LAG);
    metrics.push(Metric::info(
        "lag",
        &format!(
            "the time by which our heave lags the measured one: the τ in ±{MAX_LAG} s (steps of 0.01 s) that minimises the heave's RMSE against ours read τ later"
        ),
        lag,
        "s",
    ));
    for ((limit, curve), measured) in LIMITS.iter().zip(&ours).zip(&measured_all) {
        if let Some(a) = stats::agreement(
            &shifted(curve, lag),
            measured,
            f64::NEG_INFINITY,
            f64::INFINITY,
        ) {
            metrics.push(Metric::info(
                &format!("{}_rmse_at_lag", limit.name),
                &format!("RMSE of the {} with ours read `lag` later", limit.name),
                a.rmse,
                limit.unit,
            ));
        }
    }
    let mut notes = vec![format!(
        "Box of relative density 0.5, free in surge, heave and roll; waves H = 0.1 m, T = 1.2 s from Madsen's second-order piston without a ramp; dx = {dx} m, to t = {} s. Surge and heave are displacements of the centre of mass from the box as built, roll is clockwise positive (the data's sign).",
        fmt_num(t_end)
    )];
    notes.extend(reference_header(text).into_iter().take(1));
    Ok(Outcome {
        metrics,
        plots,
        notes,
        runs: vec![run.info],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_measurements_are_embedded_and_read() {
        let data = parse_table(reference(DATA).unwrap(), DATA).unwrap();
        for l in LIMITS {
            let c = data.curve("t_s", l.column).unwrap();
            assert_eq!(c.len(), 107, "{}", l.name);
            assert!((c[0].0 - 1.809946672).abs() < 1e-9);
        }
    }

    #[test]
    fn the_lag_of_a_late_sine_is_found() {
        // Ours is the measured sine 0.12 s late.
        let ours: Vec<(f64, f64)> = (0..900)
            .map(|k| {
                let t = k as f64 * 0.01;
                (t, (std::f64::consts::TAU * (t - 0.12) / 1.2).sin())
            })
            .collect();
        let measured: Vec<(f64, f64)> = (0..60)
            .map(|k| {
                let t = 1.0 + k as f64 * 0.11;
                (t, (std::f64::consts::TAU * t / 1.2).sin())
            })
            .collect();
        assert!((best_lag(&ours, &measured, MAX_LAG) - 0.12).abs() < 1e-9);
        let early = shifted(&ours, 0.24);
        assert!((best_lag(&early, &measured, MAX_LAG) + 0.12).abs() < 1e-9);
    }

    #[test]
    fn motions_are_displacements_with_the_data_sign_of_roll() {
        let x = [(0.0, 2.0), (1.0, 2.5)];
        let y = [(0.0, 0.4), (1.0, 0.35)];
        let th = [(0.0, 1.0), (1.0, 11.0)];
        let [s, h, r] = motions(&x, &y, &th).unwrap();
        assert_eq!(s, [(0.0, 0.0), (1.0, 0.5)]);
        assert!((h[1].1 + 0.05).abs() < 1e-12);
        // Counterclockwise +10° is −10° in the data's clockwise-positive roll.
        assert_eq!(r, [(0.0, -0.0), (1.0, -10.0)]);
        assert!(motions(&[], &y, &th).is_err());
    }
}
