//! `moored_float`: a float on two catenary lines, pushed sideways by a constant force.
//!
//! Runs `cases/moored_float.toml`: the free body `float` (surge only) with a constant
//! force F along x and its mooring lines. The static offset δ* is where the lines'
//! quasi-static horizontal pull balances F, −Σ_lines F_x(fairlead + δ* x̂) = F, from the
//! elastic catenary of each line (`oilsph_core::bodies::mooring`, checked in its unit
//! tests against the inextensible closed form and a discrete chain). Judged:
//! - `static_offset_rel_error`: the mean offset of the float over the second half of the
//!   run (whole periods of its surge, which the damping zones let settle) against δ*,
//!   **within 5%**.
//!
//! Reported: the overshoot of the surge, the lines' mean fairlead tensions against the
//! catenary's at δ*, and their peaks. The tension histories are plotted.

use crate::report::fmt_num;
use crate::{run_shipped, Context, Entry, Metric, Outcome, PlotSpec, Series};
use anyhow::{anyhow, Context as _};
use oilsph_core::bodies::Mooring;
use oilsph_core::math::Vector;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "moored_float",
    summary: "Float on two catenary lines pushed by a constant force: mean offset within 5% of the lines' quasi-static balance, tension histories",
    run,
};

const CASE: &str = "moored_float";
const BODY: &str = "float";
/// Tolerance of the offset (relative).
pub const OFFSET_TOL: f64 = 0.05;

/// The surge offset (m) at which `lines` pull back with `force` (N/m) along x.
pub fn static_offset(lines: &[Mooring], force: f64) -> f64 {
    let net = |d: f64| {
        let pull: f64 = lines
            .iter()
            .map(|m| m.force(m.fairlead + Vector::new(d, 0.0)).force.x)
            .sum();
        pull + force
    };
    let (mut lo, mut hi) = if force >= 0.0 {
        (0.0, 1.0)
    } else {
        (-1.0, 0.0)
    };
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (net(mid) > 0.0) == (force >= 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Mean of the values of `curve` with t in [from, to].
fn mean(curve: &[(f64, f64)], from: f64, to: f64) -> f64 {
    let v: Vec<f64> = curve
        .iter()
        .filter(|p| p.0 >= from && p.0 <= to)
        .map(|p| p.1)
        .collect();
    v.iter().sum::<f64>() / v.len() as f64
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let overrides: Vec<String> = if ctx.quick {
        vec!["time.end=3.0".into()]
    } else {
        Vec::new()
    };
    let ctx = Context {
        dx: Some(ctx.dx_or(if ctx.quick { 0.02 } else { 0.01 })),
        ..ctx.clone()
    };
    let run = run_shipped(&ctx, CASE, &overrides, "run")?;
    // The resolved case is enough: its free body and lines, without setting particles up.
    let case = run.case.resolve().map_err(|e| anyhow!(e.to_string()))?;
    let body = case
        .solids
        .iter()
        .find(|s| s.name == BODY)
        .ok_or_else(|| anyhow!("case {CASE}: no body \"{BODY}\""))?;
    let oilsph_core::bodies::Motion::Free(free) = &body.motion else {
        return Err(anyhow!("case {CASE}: \"{BODY}\" is not free"));
    };
    let force = free.force.x;
    let lines: &[Mooring] = &case.moorings;
    let expected = static_offset(lines, force);
    let x0 = body.reference.x;
    let diag = &run.diagnostics;
    let x = diag
        .curve("t", &format!("{BODY}_x"))
        .with_context(|| crate::diagnostics_of(&run))?;
    let offset: Vec<(f64, f64)> = x.iter().map(|&(t, x)| (t, x - x0)).collect();
    let t_end = offset.last().map_or(0.0, |p| p.0);
    let from = 0.5 * t_end;
    let measured = mean(&offset, from, t_end);
    let peak = offset.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let mut metrics = vec![
        Metric::at_most(
            "static_offset_rel_error",
            &format!(
                "|δ − δ*|/δ*: mean offset {} m over t = {}–{} s against the lines' quasi-static balance δ* = {} m for F = {force} N/m",
                fmt_num(measured),
                fmt_num(from),
                fmt_num(t_end),
                fmt_num(expected)
            ),
            ((measured - expected) / expected).abs(),
            OFFSET_TOL,
            "",
        ),
        Metric::info(
            "overshoot",
            "the largest offset over the mean offset, less one: the surge is damped by the waves it makes within about one swing",
            peak / measured - 1.0,
            "",
        ),
    ];
    let mut series = Vec::new();
    for m in lines {
        let tension = diag.curve("t", &format!("{}_tension_fairlead", m.name))?;
        let at = m.force(m.fairlead + Vector::new(expected, 0.0)).fairlead;
        metrics.push(Metric::info(
            &format!("{}_mean_tension", m.name),
            &format!(
                "mean fairlead tension over the second half (the catenary's at δ*: {} N/m)",
                fmt_num(at)
            ),
            mean(&tension, from, t_end),
            "N/m",
        ));
        metrics.push(Metric::info(
            &format!("{}_peak_tension", m.name),
            "largest fairlead tension of the run",
            tension
                .iter()
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max),
            "N/m",
        ));
        series.push(Series::line(format!("{} (fairlead)", m.name), tension));
    }
    let dx = run.info.dx;
    let notes = vec![format!(
        "Float {} kg/m pushed by F = {force} N/m from t = 0 (surge only), {} lines, dx = {dx} m, to t = {} s. The offset is measured from the float's centre as built ({} m).",
        fmt_num(free.mass),
        lines.len(),
        fmt_num(t_end),
        fmt_num(x0)
    )];
    let offset_plot = PlotSpec {
        title: format!("Moored float: offset (dx = {dx} m)"),
        x_label: "t (s)".into(),
        y_label: "offset (m)".into(),
        series: vec![
            Series::line("float", offset),
            Series::line(
                "quasi-static lines",
                vec![(0.0, expected), (t_end, expected)],
            ),
        ],
    };
    let tension_plot = PlotSpec {
        title: format!("Moored float: line tensions (dx = {dx} m)"),
        x_label: "t (s)".into(),
        y_label: "tension (N/m)".into(),
        series,
    };
    Ok(Outcome {
        metrics,
        plots: vec![
            ("offset".into(), offset_plot),
            ("tension".into(), tension_plot),
        ],
        notes,
        runs: vec![run.info],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use oilsph_core::bodies::LineModel;

    fn line(anchor: f64, fairlead: f64) -> Mooring {
        Mooring {
            name: "l".into(),
            body: 0,
            anchor: Vector::new(anchor, 0.0),
            fairlead: Vector::new(fairlead, 0.45),
            length: 1.1,
            model: LineModel::Catenary {
                weight: 9.81,
                ea: 1e4,
            },
            break_tension: None,
            broken: false,
            tension: (0.0, 0.0),
        }
    }

    #[test]
    fn the_offset_balances_the_force_and_the_mean_is_read() {
        let lines = [line(0.5, 1.4), line(2.5, 1.6)];
        let d = static_offset(&lines, 8.0);
        let pull: f64 = lines
            .iter()
            .map(|m| m.force(m.fairlead + Vector::new(d, 0.0)).force.x)
            .sum();
        assert!(d > 0.0 && (pull + 8.0).abs() < 1e-9, "{d} {pull}");
        assert!(static_offset(&lines, -8.0) < 0.0);
        assert!(static_offset(&lines, 0.0).abs() < 1e-12);
        let curve: Vec<(f64, f64)> = (0..5000)
            .map(|k| {
                let t = k as f64 * 1e-3;
                (t, 0.02 + 0.01 * (std::f64::consts::TAU * t / 0.8).sin())
            })
            .collect();
        assert!((mean(&curve, 0.8, 4.0) - 0.02).abs() < 1e-4);
    }
}
