//! Validation metrics of the wave-flume cases, as pure functions of a case and its
//! `gauges.csv` table (no files read, nothing printed): a list of [`Metric`]s and the curves
//! to plot. One function per case, all of the type [`CheckFn`]; [`REGISTRY`] maps the
//! shipped case names to them.
//!
//! Analysis windows: the waves at a gauge at distance Δx from the paddle are taken from one
//! wave period after the fully grown wave train can have arrived,
//! t ≥ start + ramp + Δx/c_g + T (c_g the linear group velocity for regular waves, the
//! celerity for cnoidal waves), to the end of the record, or the last four periods for the
//! beach. Wave heights, crests, troughs and periods come from the zero-up-crossing analysis
//! of [`oilsph_core::waves::analysis`].
//!
//! Targets: regular waves at 2–4 wavelengths from the paddle, height within 10 %
//! of H, period within 2 %, wavelength within 5 % of linear theory; cnoidal waves, profile
//! over a period, height within 10 %, crest and trough elevations within 15 % of first-order
//! cnoidal theory; Ting & Kirby (1994) spilling breaker, shoaling growth, break point within
//! 10 % of x_b = 6.40 m and depth at breaking within 10 % of h_b = 0.196 m, decay in the
//! surf zone; solitary wave, speed within 3 % of √(g(d + H)), height kept within 10 % over
//! ten depths.

use crate::metric::Metric;
use oilsph_core::case::{CaseSpec, WaveKind};
use oilsph_core::flume::{bed_elevation, GaugeTable};
use oilsph_core::waves::analysis::{
    align_periodic, break_point, celerity, incident_reflected, linear_fit, phase_average,
    pulse_arrival, two_wave_split, window, zero_up_crossing, WaveStats,
};
use oilsph_core::waves::{
    stokes_second_harmonic, CnoidalWave, LinearWave, SolitaryPaddle, StreamFunctionWave,
};
use oilsph_io::plot::{PlotSpec, Series};

/// The metric name for a check called `name` in words: spaces become underscores.
fn metric_name(name: &str) -> String {
    name.replace(' ', "_")
}

/// |value − reference| ≤ rel · |reference|.
fn relative(name: String, what: &str, value: f64, reference: f64, rel: f64, unit: &str) -> Metric {
    Metric::within_rel(
        &metric_name(&name),
        &format!("{what}: within {:.0} % of the reference", rel * 100.0),
        value,
        reference,
        rel,
        unit,
    )
}

/// value ≤ bound (or ≥ bound when `above`).
fn one_sided(name: &str, what: &str, value: f64, bound: f64, above: bool) -> Metric {
    let description = format!(
        "{what}: must be {} {bound}",
        if above { ">=" } else { "<=" }
    );
    if above {
        Metric::at_least(&metric_name(name), &description, value, bound, "-")
    } else {
        Metric::at_most(&metric_name(name), &description, value, bound, "-")
    }
}

/// A plot: title, axis labels and series, in the plot model of every validation.
fn spec(title: String, x_label: String, y_label: String, series: Vec<Series>) -> PlotSpec {
    PlotSpec {
        title,
        x_label,
        y_label,
        series,
    }
}

/// The checks and plots of one case.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WaveReport {
    /// The checks.
    pub checks: Vec<Metric>,
    /// The plots, in the order the report shows them.
    pub plots: Vec<PlotSpec>,
}

/// The signature of every case's metrics.
pub type CheckFn = fn(&CaseSpec, &GaugeTable) -> WaveReport;

/// The shipped wave cases (by case name) and their metrics.
pub const REGISTRY: &[(&str, CheckFn)] = &[
    ("regular_waves_flat", regular_waves),
    ("cnoidal_flat", cnoidal_waves),
    ("ting_kirby_spilling", ting_kirby),
    ("solitary_flat", solitary_wave),
];

/// The metrics of the case named `name`, if it is a wave case.
pub fn for_case(name: &str) -> Option<CheckFn> {
    REGISTRY.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
}

/// What the metrics need from a case.
struct Flume {
    wave: WaveKind,
    height: f64,
    period: f64,
    depth: f64,
    g: f64,
    /// x of the paddle (m): the smallest x of its wall.
    x_paddle: f64,
    /// Time at which the full wave leaves the paddle: start + ramp (s).
    t_full: f64,
    still_level: f64,
    paddle_wall: usize,
}

/// The flume of `case`, from the resolved case: the still-water level, the ramp, gravity
/// and the paddle as the simulation has them.
fn flume_of(case: &CaseSpec) -> Result<Flume, String> {
    let resolved = oilsph_core::Case::resolve(case).map_err(|e| e.to_string())?;
    let w = resolved
        .wavemaker
        .as_ref()
        .ok_or("the case has no [wavemaker]")?;
    Ok(Flume {
        wave: w.wave,
        height: w.height.unwrap_or(f64::NAN),
        period: w.period.unwrap_or(f64::NAN),
        depth: w.depth.unwrap_or(f64::NAN),
        g: resolved.g_down().unwrap_or(f64::NAN),
        x_paddle: w.paddle_x,
        t_full: w.t_full,
        still_level: resolved.still_level,
        paddle_wall: w.wall,
    })
}

fn failed(name: &str, why: String) -> WaveReport {
    WaveReport {
        checks: vec![Metric::at_most(
            &metric_name(name),
            &why,
            f64::NAN,
            f64::NAN,
            "-",
        )],
        plots: Vec::new(),
    }
}

/// The indices of the gauges whose x satisfies `keep`, by increasing x.
fn gauges_where(table: &GaugeTable, keep: impl Fn(f64) -> bool) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..table.x.len()).filter(|&k| keep(table.x[k])).collect();
    idx.sort_by(|&a, &b| table.x[a].total_cmp(&table.x[b]));
    idx
}

fn t_end(table: &GaugeTable) -> f64 {
    table.t.last().copied().unwrap_or(0.0)
}

fn series(table: &GaugeTable, k: usize, t0: f64, t1: f64) -> Vec<(f64, f64)> {
    let (t, y) = window(&table.t, &table.eta[k], t0, t1);
    t.into_iter().zip(y).collect()
}

fn stats(table: &GaugeTable, k: usize, t0: f64, t1: f64) -> Option<WaveStats> {
    zero_up_crossing(&table.t, &table.eta[k], t0, t1)
}

fn nan_stats() -> WaveStats {
    WaveStats {
        waves: 0,
        height: f64::NAN,
        height_max: f64::NAN,
        crest: f64::NAN,
        trough: f64::NAN,
        period: f64::NAN,
        mean_level: f64::NAN,
    }
}

/// Regular waves (`regular_waves_flat`): height at the gauges 2–4 L from the paddle, the
/// period and the wavelength against linear theory.
pub fn regular_waves(case: &CaseSpec, table: &GaugeTable) -> WaveReport {
    let f = match flume_of(case) {
        Ok(f) if f.wave == WaveKind::Regular => f,
        Ok(_) => return failed("wave", "not a regular wavemaker".into()),
        Err(e) => return failed("wavemaker", e),
    };
    let Ok(lin) = LinearWave::new(f.period, f.depth, f.g) else {
        return failed(
            "wavemaker",
            "no linear wave for its period and depth".into(),
        );
    };
    let (l, t, h) = (lin.length, f.period, f.height);
    let end = t_end(table);
    let t_from = |x: f64| f.t_full + (x - f.x_paddle) / lin.group_velocity + t;
    let idx = gauges_where(table, |x| {
        (2.0 - 1e-3..=4.0 + 1e-3).contains(&((x - f.x_paddle) / l))
    });
    if idx.is_empty() {
        return failed(
            "gauges",
            "no gauge between 2 and 4 wavelengths from the paddle".into(),
        );
    }
    let mut report = WaveReport::default();
    let mut periods = Vec::new();
    for &k in &idx {
        let x = table.x[k];
        let s = stats(table, k, t_from(x), end).unwrap_or_else(nan_stats);
        report.checks.push(relative(
            format!("height at x={x:.3} ({:.2} L)", (x - f.x_paddle) / l),
            &format!(
                "mean zero-up-crossing height of {} waves from t = {:.2} s",
                s.waves,
                t_from(x)
            ),
            s.height,
            h,
            0.10,
            "m",
        ));
        periods.push(s.period);
    }
    let period = periods.iter().sum::<f64>() / periods.len() as f64;
    report.checks.push(relative(
        "period".into(),
        "mean zero-up-crossing period at the gauges 2-4 L from the paddle",
        period,
        t,
        0.02,
        "s",
    ));
    let x: Vec<f64> = idx.iter().map(|&k| table.x[k]).collect();
    let recs: Vec<&[f64]> = idx.iter().map(|&k| table.eta[k].as_slice()).collect();
    let t0 = t_from(x[x.len() - 1]);
    let c = celerity(&x, &table.t, &recs, t, t0, end).unwrap_or(f64::NAN);
    report.checks.push(relative(
        "wavelength".into(),
        &format!(
            "L = c T, c from the phase lags between successive gauges 2-4 L from the paddle (t from {t0:.2} s)"
        ),
        c * t,
        l,
        0.05,
        "m",
    ));
    // The incident and reflected waves along the same gauges (information: the issue sets
    // no target; a reflection shows as heights alternating between gauges L/4 apart).
    let what = format!(
        "first-harmonic height of the wave travelling from the paddle, split from the reflected one over the gauges 2-4 L (Mansard & Funke 1980), t from {t0:.2} s"
    );
    let k = 2.0 * std::f64::consts::PI / l;
    push_reflection(
        &mut report,
        (&x, table, &recs),
        (t, k, t0, end),
        "incident_height",
        &what,
    );
    let stokes = stokes_second_harmonic(lin.k, 0.5 * h, f.depth);
    push_second_harmonics(
        &mut report,
        (&x, table, &recs),
        (t, k, &f),
        (t0, end),
        &format!("Stokes second order: {stokes:.4} m"),
    );
    // Plots: records at 2, 3 and 4 L; the height envelope.
    let mut curves = Vec::new();
    for r in [2.0, 3.0, 4.0] {
        if let Some(k) = table.find(f.x_paddle + r * l, 0.05 * l) {
            curves.push(Series::line(
                format!("x = {:.3} m ({r} L)", table.x[k]),
                series(table, k, 0.0, end),
            ));
        }
    }
    push_flat_flume_plots(
        &mut report,
        "Regular waves",
        curves,
        table,
        &t_from,
        end,
        ("linear theory H", h),
    );
    report
}

fn envelope(table: &GaugeTable, t_from: &dyn Fn(f64) -> f64, end: f64) -> Vec<(f64, WaveStats)> {
    let mut v: Vec<(f64, WaveStats)> = (0..table.x.len())
        .filter_map(|k| stats(table, k, t_from(table.x[k]), end).map(|s| (table.x[k], s)))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// The two plots of a flat-flume case `what`: η(t) at the gauges (`curves`) and the
/// wave-height envelope along the flume against `reference` (label, height).
fn push_flat_flume_plots(
    report: &mut WaveReport,
    what: &str,
    curves: Vec<Series>,
    table: &GaugeTable,
    t_from: &dyn Fn(f64) -> f64,
    end: f64,
    reference: (&str, f64),
) {
    report.plots.push(spec(
        format!("{what}: surface elevation"),
        "t (s)".into(),
        "eta (m)".into(),
        curves,
    ));
    report.plots.push(envelope_plot(
        table,
        t_from,
        end,
        &format!("{what}: wave height along the flume"),
        Some(reference),
    ));
}

fn envelope_plot(
    table: &GaugeTable,
    t_from: &dyn Fn(f64) -> f64,
    end: f64,
    title: &str,
    reference: Option<(&str, f64)>,
) -> PlotSpec {
    let env = envelope(table, t_from, end);
    let mut curves = vec![Series::line(
        "SPH, mean height",
        env.iter().map(|(x, s)| (*x, s.height)).collect::<Vec<_>>(),
    )];
    if let (Some((label, h)), Some(first), Some(last)) = (reference, env.first(), env.last()) {
        curves.push(Series::markers(label, vec![(first.0, h), (last.0, h)]));
    }
    spec(title.into(), "x (m)".into(), "H (m)".into(), curves)
}

/// Pushes the incident first-harmonic height (named `incident`) and the reflection
/// coefficient, as information, from the Mansard & Funke split of the gauges at x (m) with
/// records `recs` at period T (s) and wavenumber k (rad/m) over [t0, t1] (s); nothing when
/// the split is impossible.
fn push_reflection(
    report: &mut WaveReport,
    (x, table, recs): (&[f64], &GaugeTable, &[&[f64]]),
    (period, k, t0, t1): (f64, f64, f64, f64),
    incident: &str,
    what: &str,
) {
    if let Some((hi, hr)) = incident_reflected(x, &table.t, recs, period, k, t0, t1) {
        report.checks.push(Metric::info(incident, what, hi, "m"));
        report.checks.push(Metric::info(
            "reflection_coefficient",
            "reflected over incident first-harmonic height along the same gauges",
            hr / hi,
            "-",
        ));
    }
}

/// The second harmonic along the gauges split into its bound part (wavenumber 2k, locked
/// to the wave) and the free wave at 2ω (linear wavenumber) that a paddle leaves when its
/// signal is not the steady wave (information: amplitudes in m). `theory` names the bound
/// amplitude expected, for the description.
fn push_second_harmonics(
    report: &mut WaveReport,
    (x, table, recs): (&[f64], &GaugeTable, &[&[f64]]),
    (period, k, f): (f64, f64, &Flume),
    (t0, t1): (f64, f64),
    theory: &str,
) {
    let Ok(free) = LinearWave::new(0.5 * period, f.depth, f.g) else {
        return;
    };
    let omega2 = 4.0 * std::f64::consts::PI / period;
    let Some((zb, zf)) = two_wave_split(x, &table.t, recs, omega2, (2.0 * k, free.k), t0, t1)
    else {
        return;
    };
    report.checks.push(Metric::info(
        "bound_second_harmonic",
        &format!(
            "amplitude of the second harmonic travelling with the wave (wavenumber 2k = {:.3} /m), split from the free one over the same gauges, t from {t0:.2} s; {theory}",
            2.0 * k
        ),
        zb.0.hypot(zb.1),
        "m",
    ));
    report.checks.push(Metric::info(
        "free_second_harmonic",
        &format!(
            "amplitude of the free wave at twice the wave frequency (linear wavenumber {:.3} /m) that the paddle leaves; zero for a perfect wavemaker",
            free.k
        ),
        zf.0.hypot(zf.1),
        "m",
    ));
}

/// Cnoidal waves (`cnoidal_flat`): at the gauges one to three wavelengths from the paddle
/// and before any damping zone (`cnoidal_flat` has them at 1, 1.25, 1.5, 1.75 and 2 L),
/// height, crest and trough against first-order cnoidal theory, and the profile over a
/// period. The paddle may make the first-order cnoidal wave or the stream-function wave of
/// the same H, T and d; the profile's RMS difference from the stream-function wave (the
/// steady wave of the full equations) is reported as information either way.
pub fn cnoidal_waves(case: &CaseSpec, table: &GaugeTable) -> WaveReport {
    let f = match flume_of(case) {
        Ok(f) if matches!(f.wave, WaveKind::Cnoidal | WaveKind::StreamFunction) => f,
        Ok(_) => return failed("wave", "not a cnoidal or stream-function wavemaker".into()),
        Err(e) => return failed("wavemaker", e),
    };
    let Ok(wave) = CnoidalWave::new(f.height, f.period, f.depth, f.g) else {
        return failed(
            "wavemaker",
            "no cnoidal wave for its height, period and depth".into(),
        );
    };
    let steady = StreamFunctionWave::new(f.height, f.period, f.depth, f.g).ok();
    let (l, t, h) = (wave.length, f.period, f.height);
    let end = t_end(table);
    let damp = case
        .damping
        .iter()
        .map(|d| d.from.min(d.to))
        .fold(f64::INFINITY, f64::min);
    let t_from = |x: f64| f.t_full + (x - f.x_paddle) / wave.celerity + t;
    let idx = gauges_where(table, |x| {
        (1.0 - 1e-3..=3.0 + 1e-3).contains(&((x - f.x_paddle) / l)) && x < damp
    });
    if idx.is_empty() {
        return failed("gauges", "no gauge 1-3 wavelengths from the paddle".into());
    }
    let bins = 50;
    // A theory's profile over one period at x = 0, bin by bin, and as a plotted curve; the
    // cnoidal and stream-function profiles share the phase (crest in the same bin).
    let binned = |eta: &dyn Fn(f64, f64) -> f64| -> Vec<f64> {
        (0..bins)
            .map(|k| eta(0.0, -(k as f64 + 0.5) / bins as f64 * t))
            .collect()
    };
    let curve = |label: &str, p: &[f64]| {
        let points = p
            .iter()
            .enumerate()
            .map(|(k, &e)| ((k as f64 + 0.5) / bins as f64, e))
            .collect::<Vec<_>>();
        Series::markers(label, points)
    };
    let theory = binned(&|x, s| wave.elevation(x, s));
    let mut report = WaveReport::default();
    let mut profiles = vec![curve("first-order cnoidal theory", &theory)];
    if let Some(w) = &steady {
        profiles.push(curve(
            "stream-function theory",
            &binned(&|x, s| w.elevation(x, s)),
        ));
    }
    for &k in &idx {
        let x = table.x[k];
        let at = format!("x={x:.3} ({:.2} L)", (x - f.x_paddle) / l);
        let t0 = t_from(x);
        let s = stats(table, k, t0, end).unwrap_or_else(nan_stats);
        let what = format!("{} waves from t = {t0:.2} s", s.waves);
        report.checks.push(relative(
            format!("height at {at}"),
            &format!("mean zero-up-crossing height, {what}"),
            s.height,
            h,
            0.10,
            "m",
        ));
        report.checks.push(relative(
            format!("crest at {at}"),
            &format!("mean crest elevation above still water, {what}"),
            s.crest,
            wave.crest(),
            0.15,
            "m",
        ));
        report.checks.push(relative(
            format!("trough at {at}"),
            &format!("mean trough elevation, {what}"),
            s.trough,
            wave.trough,
            0.15,
            "m",
        ));
        // Profile over a period: the phase average over whole periods, aligned with theory.
        // Whole periods in the window; a record that ends a few samples short of one more
        // (the last step's time jitters by a fraction of a step) still counts it.
        let n_per = ((end - t0) / t + 1e-3).floor();
        let prof = phase_average(&table.t, &table.eta[k], t, t0, t0 + n_per * t, bins);
        let (rms, shifted) = match (n_per >= 1.0, align_periodic(&prof, &theory)) {
            (true, Some((shift, rms))) => (
                rms,
                (0..bins)
                    .map(|j| ((j as f64 + 0.5) / bins as f64, prof[(j + shift) % bins]))
                    .collect(),
            ),
            _ => (f64::NAN, Vec::new()),
        };
        report.checks.push(Metric::at_most(
            &metric_name(&format!("profile at {at}")),
            &format!(
                "RMS difference over a period between the phase-averaged record ({n_per} periods) and first-order cnoidal theory, after aligning the phase: at most 10 % of H"
            ),
            rms,
            0.1 * h,
            "m",
        ));
        if let Some(w) = &steady {
            // The theory at the gauge, sampled at the record's times and phase-averaged the
            // same way, so that a record of this wave lines up exactly.
            let at_gauge: Vec<f64> = table
                .t
                .iter()
                .map(|&ti| w.elevation(x - f.x_paddle, ti))
                .collect();
            let here = phase_average(&table.t, &at_gauge, t, t0, t0 + n_per * t, bins);
            let rms_steady = align_periodic(&prof, &here).map_or(f64::NAN, |(_, r)| r);
            report.checks.push(Metric::info(
                &metric_name(&format!("profile vs stream function at {at}")),
                &format!(
                    "RMS difference over a period between the phase-averaged record and the stream-function wave of the same H, T, d (crest {:.4} m, trough {:.4} m), after aligning the phase",
                    w.crest, w.trough
                ),
                if n_per >= 1.0 { rms_steady } else { f64::NAN },
                "m",
            ));
        }
        profiles.push(Series::line(format!("SPH at x = {x:.3} m"), shifted));
    }
    // The first harmonic split into the wave from the paddle and one travelling back
    // (information, as for regular waves: a reflecting damping zone shows as heights
    // alternating between gauges L/4 apart). The cnoidal wave's harmonics are bound, so the
    // first one travels with the cnoidal wavenumber 2π/L.
    let x: Vec<f64> = idx.iter().map(|&k| table.x[k]).collect();
    let recs: Vec<&[f64]> = idx.iter().map(|&k| table.eta[k].as_slice()).collect();
    let t0 = t_from(x[x.len() - 1]);
    let what = format!(
        "first-harmonic height of the wave travelling from the paddle over the gauges 1-3 L (Mansard & Funke 1980), t from {t0:.2} s; first-order cnoidal theory: {:.4} m",
        2.0 * wave.first_harmonic_amplitude()
    );
    let k = 2.0 * std::f64::consts::PI / l;
    let name = "incident_first_harmonic";
    push_reflection(
        &mut report,
        (&x, table, &recs),
        (t, k, t0, end),
        name,
        &what,
    );
    let theory = steady.as_ref().map_or(String::new(), |w| {
        format!("stream-function theory: {:.4} m", w.harmonic(2))
    });
    let k = steady.as_ref().map_or(k, |w| w.wavenumber);
    push_second_harmonics(
        &mut report,
        (&x, table, &recs),
        (t, k, &f),
        (t0, end),
        &theory,
    );
    report.plots.push(spec(
        "Cnoidal waves: profile over one period".into(),
        "t/T".into(),
        "eta (m)".into(),
        profiles,
    ));
    let curves = idx
        .iter()
        .map(|&k| {
            Series::line(
                format!("x = {:.3} m", table.x[k]),
                series(table, k, 0.0, end),
            )
        })
        .collect();
    push_flat_flume_plots(
        &mut report,
        "Cnoidal waves",
        curves,
        table,
        &t_from,
        end,
        ("target H", h),
    );
    report
}

/// Ting & Kirby (1994) spilling breaker (`ting_kirby_spilling`): shoaling growth, the
/// break point and the depth there, and the decay of the height in the surf zone, from the
/// height envelope over the last four periods. The break point is the maximum of the
/// envelope on the slope (x ≥ 0, Ting & Kirby's coordinates from the toe); the shoaling
/// reference is their first station, x = -1.265 m (h = 0.40 m), if there is a gauge, else
/// the first gauge.
pub fn ting_kirby(case: &CaseSpec, table: &GaugeTable) -> WaveReport {
    const X_B: f64 = 6.40;
    const H_B: f64 = 0.196;
    const X_REF: f64 = -1.265;
    const X_TOE: f64 = 0.0;
    let f = match flume_of(case) {
        Ok(f) => f,
        Err(e) => return failed("wavemaker", e),
    };
    let end = t_end(table);
    let c = (f.g * f.depth).sqrt();
    let t_from = |x: f64| (f.t_full + (x - f.x_paddle) / c + f.period).max(end - 4.0 * f.period);
    let env = envelope(table, &t_from, end);
    let depth = |x: f64| {
        bed_elevation(&case.walls, Some(f.paddle_wall), x, f.still_level)
            .map(|b| f.still_level - b)
            .unwrap_or(f64::NAN)
    };
    // Gauges in the water (still depth > 1 cm) with waves; the break point is sought on the
    // slope (x >= 0, the toe in Ting & Kirby's coordinates), where the waves shoal.
    let wet: Vec<&(f64, WaveStats)> = env.iter().filter(|(x, _)| depth(*x) > 0.01).collect();
    let slope: Vec<&&(f64, WaveStats)> = wet.iter().filter(|(x, _)| *x >= X_TOE).collect();
    let xs: Vec<f64> = slope.iter().map(|(x, _)| *x).collect();
    let hs: Vec<f64> = slope.iter().map(|(_, s)| s.height).collect();
    let mut report = WaveReport::default();
    let Some((xb, hb)) = break_point(&xs, &hs) else {
        return failed(
            "break point",
            "no wave heights on the gauges of the slope".into(),
        );
    };
    let first = wet
        .iter()
        .find(|(x, _)| (x - X_REF).abs() < 0.01)
        .or(wet.first())
        .map(|(x, s)| (*x, s.height));
    if let Some((x0, h0)) = first {
        report.checks.push(one_sided(
            "shoaling",
            &format!(
                "largest height on the slope, at the break point ({hb:.4} m), over the height at x = {x0:.3} m before the slope ({h0:.4} m, h = {:.3} m)",
                depth(x0)
            ),
            hb / h0,
            1.0,
            true,
        ));
    }
    report.checks.push(relative(
        "break point x_b".into(),
        &format!("x of the largest wave height ({hb:.4} m) over the gauges on the slope (x >= 0), refined by a parabola; Ting & Kirby (1994) x_b = {X_B} m"),
        xb,
        X_B,
        0.10,
        "m",
    ));
    report.checks.push(relative(
        "depth at breaking h_b".into(),
        &format!("still-water depth from the bed at x_b; Ting & Kirby (1994) h_b = {H_B} m"),
        depth(xb),
        H_B,
        0.10,
        "m",
    ));
    // Surf zone: the gauges from 1 m past the break point on.
    let surf: Vec<(f64, f64)> = wet
        .iter()
        .filter(|(x, _)| *x >= xb + 1.0)
        .map(|(x, s)| (*x, s.height))
        .collect();
    let (sx, sh): (Vec<f64>, Vec<f64>) = surf.iter().copied().unzip();
    let slope = linear_fit(&sx, &sh).map(|(a, _)| a).unwrap_or(f64::NAN);
    report.checks.push(one_sided(
        "surf-zone decay",
        &format!(
            "slope dH/dx (1/1) of a line fitted to the heights at the {} gauges from x_b + 1 m to {:.2} m",
            surf.len(),
            sx.last().copied().unwrap_or(f64::NAN)
        ),
        slope,
        0.0,
        false,
    ));
    if let Some(&(xl, hl)) = surf.last() {
        report.checks.push(one_sided(
            "surf-zone height ratio",
            &format!(
                "height at x = {xl:.3} m (h = {:.3} m) over the height at breaking",
                depth(xl)
            ),
            hl / hb,
            1.0,
            false,
        ));
    }
    report.plots.push(spec(
        "Ting & Kirby spilling breaker: wave height and mean level".into(),
        "x (m)".into(),
        "H, mean eta (m)".into(),
        vec![
            Series::line(
                "SPH, mean height",
                env.iter().map(|(x, s)| (*x, s.height)).collect(),
            ),
            Series::line(
                "SPH, mean level",
                env.iter().map(|(x, s)| (*x, s.mean_level)).collect(),
            ),
            Series::markers("Ting & Kirby break point", vec![(X_B, 0.0), (X_B, hb)]),
        ],
    ));
    report.plots.push(spec(
        "Ting & Kirby: still-water depth".into(),
        "x (m)".into(),
        "h (m)".into(),
        vec![Series::line(
            "bed",
            env.iter().map(|(x, _)| (*x, depth(*x))).collect(),
        )],
    ));
    let curves = [2.5, 4.5, 8.5, 9.5]
        .iter()
        .filter_map(|&x| table.find(x, 0.01))
        .map(|k| {
            Series::line(
                format!("x = {:.3} m", table.x[k]),
                series(table, k, end - 4.0 * f.period, end),
            )
        })
        .collect();
    report.plots.push(spec(
        "Ting & Kirby: surface elevation at the paper's gauges".into(),
        "t (s)".into(),
        "eta (m)".into(),
        curves,
    ));
    report
}

/// Solitary wave (`solitary_flat`): crest speed against √(g(d + H)), and the crest height
/// kept over ten depths from the first gauge.
pub fn solitary_wave(case: &CaseSpec, table: &GaugeTable) -> WaveReport {
    let f = match flume_of(case) {
        Ok(f) if f.wave == WaveKind::Solitary => f,
        Ok(_) => return failed("wave", "not a solitary wavemaker".into()),
        Err(e) => return failed("wavemaker", e),
    };
    let Ok(sol) = SolitaryPaddle::new(f.height, f.depth, f.g, 64) else {
        return failed(
            "wavemaker",
            "no solitary wave for its height and depth".into(),
        );
    };
    let c = sol.celerity();
    let x0 = SolitaryPaddle::PHASE_HALF_WIDTH / sol.kappa();
    let half = 4.0 / (sol.kappa() * c);
    let start = f.t_full; // solitary: no ramp by default
    let idx = gauges_where(table, |x| x > f.x_paddle);
    let Some(&k1) = idx.first() else {
        return failed("gauges", "no gauge in front of the paddle".into());
    };
    let x1 = table.x[k1];
    let reach = x1 + 10.0 * f.depth;
    // The gauges from the first to the first one at least 10 d further.
    let last = idx.iter().position(|&k| table.x[k] >= reach - 1e-9);
    let Some(last) = last else {
        return failed(
            "gauges",
            format!("no gauge 10 depths ({reach:.3} m) past the first"),
        );
    };
    let used = &idx[..=last];
    let mut arrivals = Vec::new();
    for &k in used {
        let x = table.x[k];
        let t_exp = start + (x0 + (x - f.x_paddle)) / c;
        arrivals.push(
            pulse_arrival(&table.t, &table.eta[k], t_exp - half, t_exp + half, 0.5)
                .unwrap_or((f64::NAN, f64::NAN)),
        );
    }
    let xs: Vec<f64> = used.iter().map(|&k| table.x[k]).collect();
    let ts: Vec<f64> = arrivals.iter().map(|a| a.0).collect();
    let speed = linear_fit(&ts, &xs).map(|(a, _)| a).unwrap_or(f64::NAN);
    let mut report = WaveReport::default();
    report.checks.push(relative(
        "crest speed".into(),
        &format!(
            "least-squares speed of the crest arrivals (centroid of the pulse above half its height) at the {} gauges from x = {x1:.3} to {:.3} m, against sqrt(g (d + H))",
            xs.len(),
            xs[xs.len() - 1]
        ),
        speed,
        c,
        0.03,
        "m/s",
    ));
    let h1 = arrivals[0].1;
    let hl = arrivals[arrivals.len() - 1].1;
    report.checks.push(relative(
        "height kept over 10 d".into(),
        &format!(
            "crest height at x = {:.3} m ({:.1} d past the first gauge) against that at x = {x1:.3} m ({h1:.4} m)",
            xs[xs.len() - 1],
            (xs[xs.len() - 1] - x1) / f.depth
        ),
        hl,
        h1,
        0.10,
        "m",
    ));
    let worst = arrivals
        .iter()
        .map(|a| a.1)
        .max_by(|a, b| (a - h1).abs().total_cmp(&(b - h1).abs()))
        .unwrap_or(f64::NAN);
    report.checks.push(relative(
        "height, largest change".into(),
        &format!(
            "crest height farthest from the first gauge's over x = {x1:.3} to {:.3} m",
            xs[xs.len() - 1]
        ),
        worst,
        h1,
        0.10,
        "m",
    ));
    report.checks.push(relative(
        "generated height".into(),
        &format!("crest height at the first gauge x = {x1:.3} m against the target H"),
        h1,
        f.height,
        0.10,
        "m",
    ));
    let end = t_end(table);
    report.plots.push(spec(
        "Solitary wave: surface elevation".into(),
        "t (s)".into(),
        "eta (m)".into(),
        used.iter()
            .map(|&k| {
                Series::line(
                    format!("x = {:.3} m", table.x[k]),
                    series(table, k, 0.0, end),
                )
            })
            .collect(),
    ));
    let t_theory: Vec<(f64, f64)> = xs.iter().map(|&x| (x, ts[0] + (x - x1) / c)).collect();
    report.plots.push(spec(
        "Solitary wave: crest arrival".into(),
        "x (m)".into(),
        "t (s)".into(),
        vec![
            Series::line("SPH", xs.iter().copied().zip(ts.iter().copied()).collect()),
            Series::line("sqrt(g (d + H))", t_theory),
        ],
    ));
    report.plots.push(spec(
        "Solitary wave: crest height".into(),
        "x (m)".into(),
        "eta_max (m)".into(),
        vec![
            Series::line(
                "SPH",
                xs.iter()
                    .copied()
                    .zip(arrivals.iter().map(|a| a.1))
                    .collect(),
            ),
            Series::line(
                "target H",
                vec![(xs[0], f.height), (xs[xs.len() - 1], f.height)],
            ),
        ],
    ));
    report
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn case(name: &str) -> CaseSpec {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../cases")
            .join(format!("{name}.toml"));
        oilsph_io::case_file::load(&path, &[])
            .expect("the shipped case loads")
            .spec
    }

    /// A gauge table of η(x, t) = f(x, t) at the case's gauges, sampled every 0.02 s.
    fn synthetic(case: &CaseSpec, end: f64, f: &dyn Fn(f64, f64) -> f64) -> GaugeTable {
        let x = case.gauges.as_ref().unwrap().positions();
        let t: Vec<f64> = (0..=(end / 0.02).round() as usize)
            .map(|i| i as f64 * 0.02)
            .collect();
        let eta = x
            .iter()
            .map(|&x| t.iter().map(|&t| f(x, t)).collect())
            .collect();
        GaugeTable { t, x, eta }
    }

    /// The value of the metric `name`, NaN when it is missing.
    fn value(r: &WaveReport, name: &str) -> f64 {
        r.checks
            .iter()
            .find(|c| c.name == name)
            .map_or(f64::NAN, |c| c.value)
    }

    fn failures(r: &WaveReport) -> Vec<String> {
        r.checks
            .iter()
            .filter(|c| !c.pass)
            .map(|c| format!("{}: {} vs {}", c.name, c.value, c.reference))
            .collect()
    }

    #[test]
    fn regular_waves_of_linear_theory_pass_and_low_ones_fail() {
        let spec = case("regular_waves_flat");
        let lin = LinearWave::new(1.5, 0.4, 9.81).unwrap();
        let wave = |amp: f64| {
            move |x: f64, t: f64| {
                // The train front travels at the group velocity after the 3 s ramp.
                if t < 3.0 + x / lin.group_velocity {
                    0.0
                } else {
                    amp * (lin.k * x - lin.omega * t).sin()
                }
            }
        };
        let good = regular_waves(&spec, &synthetic(&spec, 18.0, &wave(0.025)));
        assert!(good.checks.len() >= 11, "{:?}", good.checks);
        assert!(failures(&good).is_empty(), "{:?}", failures(&good));
        assert!(!good.plots.is_empty());
        assert!((value(&good, "incident_height") - 0.05).abs() < 0.001);
        assert!(value(&good, "reflection_coefficient") < 0.01);
        // A wave of a fifth of the height travelling back shows as reflection.
        let back = move |x: f64, t: f64| {
            wave(0.025)(x, t) + 0.005 * (-lin.k * x - lin.omega * t + 0.4).sin()
        };
        let refl = regular_waves(&spec, &synthetic(&spec, 18.0, &back));
        let kr = value(&refl, "reflection_coefficient");
        assert!((kr - 0.2).abs() < 0.01, "K_R {kr}");
        let low = regular_waves(&spec, &synthetic(&spec, 18.0, &wave(0.02)));
        let f = failures(&low);
        assert!(f.iter().any(|m| m.starts_with("height")), "{f:?}");
        assert!(!f
            .iter()
            .any(|m| m.starts_with("period") || m.starts_with("wavelength")));
        // Too short a record: nothing to measure, so the checks fail rather than pass.
        let short = regular_waves(&spec, &synthetic(&spec, 6.0, &wave(0.025)));
        assert!(short.checks.iter().all(|c| !c.pass), "{:?}", short.checks);
    }

    #[test]
    fn cnoidal_waves_of_the_theory_pass() {
        let spec = case("cnoidal_flat");
        let w = CnoidalWave::new(0.125, 2.0, 0.4, 9.81).unwrap();
        let f = |x: f64, t: f64| {
            if t < 4.0 + x / w.celerity {
                0.0
            } else {
                w.elevation(x, t)
            }
        };
        let r = cnoidal_waves(&spec, &synthetic(&spec, 18.0, &f));
        assert!(r.checks.len() >= 8, "{:?}", r.checks);
        assert!(failures(&r).is_empty(), "{:?}", failures(&r));
        let a1 = w.first_harmonic_amplitude();
        assert!((a1 - 0.0597).abs() < 0.0005, "{a1}");
        assert!((value(&r, "incident_first_harmonic") - 2.0 * a1).abs() < 0.002 * a1);
        assert!(value(&r, "reflection_coefficient") < 0.01);
        // A tenth of the first harmonic travelling back shows as reflection.
        let back = move |x: f64, t: f64| {
            f(x, t) + 0.1 * a1 * (2.0 * PI * (-x / w.length - t / 2.0) + 0.7).cos()
        };
        let kr = value(
            &cnoidal_waves(&spec, &synthetic(&spec, 18.0, &back)),
            "reflection_coefficient",
        );
        assert!((kr - 0.1).abs() < 0.01, "K_R {kr}");
        // A sinusoid of the same height has the wrong crest and trough (its profile is
        // within 10 % of H of this cnoidal wave, m = 0.87).
        let sine = |x: f64, t: f64| {
            if t < 4.0 + x / w.celerity {
                0.0
            } else {
                0.0625 * (2.0 * PI * (x / w.length - t / 2.0)).sin()
            }
        };
        let r = cnoidal_waves(&spec, &synthetic(&spec, 18.0, &sine));
        let f = failures(&r);
        assert!(f.iter().any(|m| m.starts_with("crest")), "{f:?}");
        assert!(f.iter().any(|m| m.starts_with("trough")), "{f:?}");
        assert!(!f.iter().any(|m| m.starts_with("height")), "{f:?}");
    }

    #[test]
    fn stream_function_records_pass_and_match_their_own_profile() {
        let spec = case("cnoidal_flat");
        let sf = StreamFunctionWave::new(0.125, 2.0, 0.4, 9.81).unwrap();
        let cn = CnoidalWave::new(0.125, 2.0, 0.4, 9.81).unwrap();
        let record = |w: &dyn Fn(f64, f64) -> f64, c: f64| {
            let r = |x: f64, t: f64| if t < 4.0 + x / c { 0.0 } else { w(x, t) };
            cnoidal_waves(&spec, &synthetic(&spec, 18.0, &r))
        };
        let r_sf = record(&|x, t| sf.elevation(x, t), sf.celerity);
        assert!(failures(&r_sf).is_empty(), "{:?}", failures(&r_sf));
        let r_cn = record(&|x, t| cn.elevation(x, t), cn.celerity);
        let name = "profile_vs_stream_function_at_x=3.780_(1.00_L)";
        let (own, other) = (value(&r_sf, name), value(&r_cn, name));
        // The theory is binned as the record is, so its own record matches to round-off; the
        // first-order cnoidal wave differs from the steady wave of the full equations by
        // millimetres.
        assert!(own < 1e-9 && other > 1.5e-3, "{own} {other}");
        // The second-harmonic split: the steady wave's own is bound, and a free wave at 2ω
        // added to it is found with its amplitude.
        assert!((value(&r_sf, "bound_second_harmonic") - sf.harmonic(2)).abs() < 2e-4);
        assert!(value(&r_sf, "free_second_harmonic") < 2e-4);
        let k_free = LinearWave::new(1.0, 0.4, 9.81).unwrap().k;
        let with_free =
            |x: f64, t: f64| sf.elevation(x, t) + 0.003 * (2.0 * PI * t - k_free * x + 1.0).cos();
        let r = record(&with_free, sf.celerity);
        let free = value(&r, "free_second_harmonic");
        assert!((free - 0.003).abs() < 3e-4, "{free}");
    }

    #[test]
    fn ting_kirby_envelope_peaking_at_the_break_point_passes() {
        let spec = case("ting_kirby_spilling");
        let height = |x: f64| {
            if x < 6.4 {
                0.125 + 0.035 * ((x + 4.8) / 11.2).powi(2)
            } else {
                0.16 * (1.0 - 0.12 * (x - 6.4)).max(0.05)
            }
        };
        let f = |x: f64, t: f64| 0.5 * height(x) * (2.0 * PI * (x / 3.8 - t / 2.0)).sin();
        let r = ting_kirby(&spec, &synthetic(&spec, 20.0, &f));
        assert!(failures(&r).is_empty(), "{:?}", failures(&r));
        let xb = r
            .checks
            .iter()
            .find(|c| c.name == "break_point_x_b")
            .unwrap();
        assert!((xb.value - 6.4).abs() < 0.2, "{xb:?}");
        // Breaking a metre and a half late fails the break point and the depth.
        let late = |x: f64, t: f64| {
            0.5 * height(x - 1.5).max(0.1) * (2.0 * PI * (x / 3.8 - t / 2.0)).sin()
        };
        let r = ting_kirby(&spec, &synthetic(&spec, 20.0, &late));
        let f = failures(&r);
        assert!(f.iter().any(|m| m.starts_with("break_point")), "{f:?}");
        assert!(
            f.iter().any(|m| m.starts_with("depth_at_breaking")),
            "{f:?}"
        );
    }

    #[test]
    fn solitary_wave_at_the_right_speed_passes() {
        let spec = case("solitary_flat");
        let sol = SolitaryPaddle::new(0.12, 0.4, 9.81, 64).unwrap();
        let kappa = sol.kappa();
        let wave = |c: f64, decay: f64| {
            move |x: f64, t: f64| {
                let h = 0.12 * (1.0 - decay * x);
                h / (kappa * (c * t - x - 3.8 / kappa)).cosh().powi(2)
            }
        };
        let c = sol.celerity();
        let r = solitary_wave(&spec, &synthetic(&spec, 5.5, &wave(c, 0.0)));
        assert!(failures(&r).is_empty(), "{:?}", failures(&r));
        let slow = solitary_wave(&spec, &synthetic(&spec, 5.5, &wave(0.9 * c, 0.0)));
        assert!(failures(&slow).iter().any(|m| m.starts_with("crest_speed")));
        let decaying = solitary_wave(&spec, &synthetic(&spec, 5.5, &wave(c, 0.04)));
        assert!(failures(&decaying)
            .iter()
            .any(|m| m.starts_with("height_kept")));
    }

    #[test]
    fn registry_and_bad_input() {
        assert!(for_case("ting_kirby_spilling").is_some());
        assert!(for_case("dam_break_2d").is_none());
        let spec = case("regular_waves_flat");
        let r = cnoidal_waves(&spec, &GaugeTable::default());
        assert!(r.checks.iter().all(|c| !c.pass));
        let r = solitary_wave(&spec, &GaugeTable::default());
        assert!(r.checks.iter().all(|c| !c.pass));
    }
}
