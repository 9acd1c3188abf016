//! `floating_box_flap`: a small floating box in waves from a flap (Hadžić et al. 2005).
//!
//! Runs `cases/floating_box_flap.toml` (DualSPHysics' example `CaseFloatingWavesVal`: a
//! 0.10 m × 0.05 m box of relative density 0.68 free in x, y and θ, 0.4 m of water, a flap
//! hinged at the bed turned by the laboratory's angle signal, a 1:10 beach) and compares
//! with the measurements of Hadžić et al. (2005),
//! `data/reference/hadzic2005_floating_box_flap_waves.csv`: the free-surface elevation at
//! the wave probes x = 1.16 m (3.0–10.0 s) and x = 2.66 m (5.0–9.8 s), and the box's heave,
//! roll and sway (6.3–8.1 s). Heave and sway are displacements of the centre of mass from
//! the box as built (y − y₀, x − x₀), roll θ − θ₀ in degrees, counter-clockwise positive
//! with x from the flap to the beach (the data's sign). The time origin is the start of the
//! flap signal, as DualSPHysics compares. Our curves (gauges every 0.01 s, the body every
//! diagnostics interval) are interpolated linearly at the measured times.
//!
//! Judged over each whole record: the RMSEs **below DualSPHysics'** at dx = 0.002 m, as
//! reported for its run of this case: 2.4 mm and 5.5 mm at the two probes, 6.8 mm heave,
//! 4.4° roll, 7.5 mm sway.
//!
//! `--quick` (dx = 0.02 m, to t = 5.5 s: the first waves at the first probe) judges that
//! the flap makes the measured waves there: probe 1's correlation with them at least 0.8
//! and its centred RMS difference (the RMSE of the two series taken about their own means)
//! below 6 mm, where a flume without waves scores the measured series' own standard
//! deviation over that record, 8.3 mm, and a flap turned the wrong way a negative
//! correlation.
//!
//! Reported: each series' correlation, bias (our mean less the measured one) and centred
//! RMS difference, and the lag of the first probe's waves (the shift in ±0.3 s that
//! minimises its RMSE). Our still water settles: the free surface's particles sink by
//! about 0.3 dx in the first seconds, before the waves arrive (measured at dx 0.01 and
//! 0.02 m), which the probes' bias shows.

use super::floating_box_piston::{best_lag, MAX_LAG};
use crate::report::fmt_num;
use crate::{
    reference, reference_header, run_shipped, stats, Context, Entry, Metric, Outcome, PlotSpec,
    Series,
};
use anyhow::{anyhow, Context as _};
use oilsph_io::table::{parse_records, Records};

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "floating_box_flap",
    summary: "Floating box in flap waves (Hadzic et al. 2005): probes, heave, roll and sway RMSE below DualSPHysics' 2.4/5.5/6.8 mm, 4.4 deg, 7.5 mm",
    run,
};

const CASE: &str = "floating_box_flap";
const BODY: &str = "box";
/// The measurements (embedded).
pub const DATA: &str = "hadzic2005_floating_box_flap_waves.csv";
/// Default dx (m).
pub const DX: f64 = 0.005;
/// `--quick` dx (m).
pub const DX_QUICK: f64 = 0.02;
/// `--quick` end time (s).
pub const END_QUICK: f64 = 5.5;

/// Where a compared series comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// The gauge at this index of the case's `gauges.x`.
    Gauge(usize),
    /// The box's diagnostics column (`box_<name>`), from its value as built; the factor
    /// converts it to the data's unit.
    Body(&'static str),
}

/// The limits of one series.
#[derive(Clone, Copy, Debug)]
pub struct Limit {
    /// Series name (the data's `series`).
    pub name: &'static str,
    /// Ours.
    pub source: Source,
    /// Unit.
    pub unit: &'static str,
    /// RMSE limit (DualSPHysics' RMSE).
    pub rmse: f64,
    /// With `--quick`: the limit of the centred RMS difference and the lowest correlation,
    /// for the series judged then.
    pub quick: Option<(f64, f64)>,
}

/// The two probes, heave, roll and sway.
pub const LIMITS: [Limit; 5] = [
    Limit {
        name: "wave_probe_1_m",
        source: Source::Gauge(0),
        unit: "m",
        rmse: 0.0024,
        quick: Some((0.006, 0.8)),
    },
    Limit {
        name: "wave_probe_2_m",
        source: Source::Gauge(1),
        unit: "m",
        rmse: 0.0055,
        quick: None,
    },
    Limit {
        name: "heave_m",
        source: Source::Body("y"),
        unit: "m",
        rmse: 0.0068,
        quick: None,
    },
    Limit {
        name: "roll_deg",
        source: Source::Body("theta"),
        unit: "deg",
        rmse: 4.4,
        quick: None,
    },
    Limit {
        name: "sway_m",
        source: Source::Body("x"),
        unit: "m",
        rmse: 0.0075,
        quick: None,
    },
];

/// The measured series `name` of the long-format data (series, t_s, value), in file order.
pub fn measured(rec: &Records, name: &str) -> anyhow::Result<Vec<(f64, f64)>> {
    let (s, t, v) = (rec.index("series")?, rec.index("t_s")?, rec.index("value")?);
    let num = |cell: &str| -> anyhow::Result<f64> {
        cell.parse::<f64>()
            .with_context(|| format!("{DATA}: `{cell}` is not a number"))
    };
    rec.rows
        .iter()
        .filter(|r| r[s] == name)
        .map(|r| Ok((num(&r[t])?, num(&r[v])?)))
        .collect()
}

/// `curve` less its first value.
fn from_start(curve: &[(f64, f64)]) -> anyhow::Result<Vec<(f64, f64)>> {
    let first = curve
        .first()
        .ok_or_else(|| anyhow!("the body's record is empty"))?
        .1;
    Ok(curve.iter().map(|&(t, v)| (t, v - first)).collect())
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
    let records = parse_records(text, DATA)?;
    let run = run_shipped(&ctx, CASE, &overrides, "run")?;
    let path = run.out_dir.join(oilsph_io::gauges::GAUGES_FILE);
    let gauges = oilsph_io::gauges::read(&path).with_context(|| path.display().to_string())?;
    let dx = run.info.dx;
    let mut metrics = Vec::new();
    let mut plots = Vec::new();
    let mut probe_1 = None;
    for limit in LIMITS {
        if ctx.quick && limit.quick.is_none() {
            continue;
        }
        let ours = match limit.source {
            Source::Gauge(k) => {
                let eta = gauges
                    .eta
                    .get(k)
                    .ok_or_else(|| anyhow!("{}: no gauge {k}", path.display()))?;
                gauges.t.iter().copied().zip(eta.iter().copied()).collect()
            }
            Source::Body(c) => from_start(
                &run.diagnostics
                    .curve("t", &format!("{BODY}_{c}"))
                    .with_context(|| crate::diagnostics_of(&run))?,
            )?,
        };
        let data = measured(&records, limit.name)?;
        let t_end = ours.last().map_or(0.0, |p: &(f64, f64)| p.0);
        let all =
            stats::agreement(&ours, &data, f64::NEG_INFINITY, f64::INFINITY).ok_or_else(|| {
                anyhow!(
                    "the run (to t = {t_end} s) ends before the measurements of {} begin",
                    limit.name
                )
            })?;
        let (lo, hi) = data
            .iter()
            .filter(|p| p.0 <= t_end)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.0), b.max(p.0))
            });
        let span = format!(
            "{} measured samples from {} to {} s",
            all.count,
            fmt_num(lo),
            fmt_num(hi)
        );
        let unit = limit.unit;
        let quick = if ctx.quick { limit.quick } else { None };
        let rmse_name = format!("{}_rmse", limit.name);
        let rmse_text = format!(
            "RMSE of {} against Hadžić et al. (2005) over the {span} (DualSPHysics: {} {unit})",
            limit.name,
            fmt_num(limit.rmse)
        );
        metrics.push(match quick {
            Some(_) => Metric::info(&rmse_name, &rmse_text, all.rmse, unit),
            None => Metric::at_most(&rmse_name, &rmse_text, all.rmse, limit.rmse, unit),
        });
        let corr_name = format!("{}_correlation", limit.name);
        let corr_text = format!("correlation of {} with the measurements", limit.name);
        metrics.push(match quick {
            Some((_, c)) => Metric::at_least(&corr_name, &corr_text, all.correlation, c, ""),
            None => Metric::info(&corr_name, &corr_text, all.correlation, ""),
        });
        let centred_name = format!("{}_centred_rmse", limit.name);
        let centred_text = format!(
            "centred RMS difference of {}: the RMSE of ours and the measurements each taken about its own mean",
            limit.name
        );
        metrics.push(match quick {
            Some((r, _)) => {
                Metric::at_most(&centred_name, &centred_text, all.centred_rmse, r, unit)
            }
            None => Metric::info(&centred_name, &centred_text, all.centred_rmse, unit),
        });
        metrics.push(Metric::info(
            &format!("{}_bias", limit.name),
            &format!("bias of {}: our mean less the measured one", limit.name),
            all.bias,
            unit,
        ));
        if limit.source == Source::Gauge(0) {
            probe_1 = Some((ours.clone(), data.clone()));
        }
        plots.push((
            limit.name.to_string(),
            PlotSpec {
                title: format!("Floating box in flap waves: {} (dx = {dx} m)", limit.name),
                x_label: "t (s)".into(),
                y_label: format!("{} ({unit})", limit.name),
                series: vec![
                    Series::line("oilsph", ours),
                    Series::markers("Hadžić et al. (2005)", data),
                ],
            },
        ));
    }
    if let Some((ours, data)) = probe_1 {
        metrics.push(Metric::info(
            "probe_1_lag",
            &format!(
                "the time by which our waves at the first probe lag the measured ones: the τ in ±{MAX_LAG} s (steps of 0.01 s) that minimises their RMSE against ours read τ later"
            ),
            best_lag(&ours, &data, MAX_LAG),
            "s",
        ));
    }
    let mut notes = vec![format!(
        "Box of relative density 0.68, free in sway, heave and roll; waves from the flap's measured angle signal; dx = {dx} m, to t = {} s. Heave and sway are displacements of the centre of mass from the box as built, roll counter-clockwise positive (the data's sign).",
        fmt_num(run.info.time)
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
        let text = parse_records(reference(DATA).unwrap(), DATA).unwrap();
        let counts: Vec<usize> = LIMITS
            .iter()
            .map(|l| measured(&text, l.name).unwrap().len())
            .collect();
        // The header's counts: 287, 205, 104, 186 and 104 rows.
        assert_eq!(counts, [287, 205, 104, 186, 104]);
        let probe = measured(&text, "wave_probe_1_m").unwrap();
        assert!((probe[0].0 - 2.998635226).abs() < 1e-12);
        assert!((probe[0].1 - 0.000606321).abs() < 1e-12);
        assert!(measured(&text, "surge_m").unwrap().is_empty());
    }

    #[test]
    fn body_series_are_displacements_from_the_box_as_built() {
        let d = from_start(&[(0.0, 2.11), (1.0, 2.13)]).unwrap();
        assert!((d[1].1 - 0.02).abs() < 1e-12 && d[0].1 == 0.0);
        assert!(from_start(&[]).is_err());
    }
}
