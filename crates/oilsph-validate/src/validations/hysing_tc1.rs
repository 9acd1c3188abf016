//! `hysing_tc1`: the rising bubble of Hysing et al. (2009), test case 1 (ρ1 = 1000, ρ2 = 100,
//! μ1 = 10, μ2 = 1, g = 0.98, σ = 24.5, R = 0.25 at (0.5, 0.5) in [0, 1] × [0, 2]), the
//! paper's second validation (density ratio 0.1).
//!
//! Runs `cases/hysing_tc1.toml` (phases `fluid` and `bubble`) at three resolutions, 2 dx,
//! √2 dx and dx (dx the case's, or `--dx`; `--quick`: 2 dx only), and compares the bubble's
//! centre of mass y_c(t), rise velocity v(t) and circularity with the TP2D reference of the
//! FeatFlow benchmark data: the mean absolute error of y_c (at most 0.09, the paper's), that
//! of v (reported), y_c(3) (2%), the largest rise velocity (5%) and its time (10%), the
//! smallest circularity (3%). The finest run is judged; the others show how the error falls.
//!
//! Needs the diagnostics columns `t`, `bubble_yc`, `bubble_v` and `bubble_circularity`.

use crate::diagnostics_of;
use crate::report::fmt_num;
use crate::stats::{self, Curve};
use crate::{
    case_dx, parse_records, parse_table, reference, run_shipped, Context, Entry, Metric, Outcome,
    PlotSpec, RunInfo, Series, Table, Unstable,
};
use anyhow::Context as _;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "hysing_tc1",
    summary: "Rising bubble, Hysing et al. (2009) test case 1 (density ratio 0.1): y_c, v, circularity vs TP2D at 3 dx",
    run,
};

const CASE: &str = "hysing_tc1";
/// The bubble's phase name.
pub const PHASE: &str = "bubble";
const TIMESERIES: &str = "hysing2009_case1_tp2d_timeseries.csv";
const SCALARS: &str = "hysing2009_scalar_benchmarks.csv";
/// The paper's MAE of the centre of mass (Rostami Hosseinkhani et al. 2018).
pub const YC_MAE_LIMIT: f64 = 0.09;
/// End of the benchmark window (benchmark time units).
pub const T_END: f64 = 3.0;

/// The reference: TP2D curves and scalar benchmark values.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// Centre of mass y_c(t).
    pub yc: Vec<(f64, f64)>,
    /// Rise velocity v(t).
    pub v: Vec<(f64, f64)>,
    /// Circularity(t).
    pub circularity: Vec<(f64, f64)>,
    /// Smallest circularity over 0 ≤ t ≤ 3.
    pub c_min: f64,
    /// Its time.
    pub t_c_min: f64,
    /// Largest rise velocity.
    pub v_max: f64,
    /// Its time.
    pub t_v_max: f64,
    /// y_c at t = 3.
    pub yc_t3: f64,
}

/// The embedded reference (case 1, group TP2D).
pub fn load_reference() -> anyhow::Result<Reference> {
    let ts = parse_table(reference(TIMESERIES)?, TIMESERIES)?;
    let sc = parse_records(reference(SCALARS)?, SCALARS)?;
    let row = sc.find(&[("case", "1"), ("group", "tp2d")])?;
    Ok(Reference {
        yc: ts.curve("t", "yc")?,
        v: ts.curve("t", "vc")?,
        circularity: ts.curve("t", "circularity")?,
        c_min: sc.number(row, "cmin")?,
        t_c_min: sc.number(row, "t_cmin")?,
        v_max: sc.number(row, "vmax1")?,
        t_v_max: sc.number(row, "t_vmax1")?,
        yc_t3: sc.number(row, "yc_t3")?,
    })
}

/// Our curves, from `diagnostics.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct Curves {
    /// Centre of mass y_c(t).
    pub yc: Vec<(f64, f64)>,
    /// Rise velocity v(t).
    pub v: Vec<(f64, f64)>,
    /// Circularity(t).
    pub circularity: Vec<(f64, f64)>,
}

/// The bubble's curves from a diagnostics table.
pub fn curves(diag: &Table) -> anyhow::Result<Curves> {
    Ok(Curves {
        yc: diag.curve("t", &format!("{PHASE}_yc"))?,
        v: diag.curve("t", &format!("{PHASE}_v"))?,
        circularity: diag.curve("t", &format!("{PHASE}_circularity"))?,
    })
}

/// The metrics of `ours` against `r` (a pure function of the curves).
pub fn metrics(ours: &Curves, r: &Reference) -> Vec<Metric> {
    let yc_mae = stats::mae_window(&ours.yc, &r.yc, 0.0, T_END);
    let v_mae = stats::mae_window(&ours.v, &r.v, 0.0, T_END);
    let yc3 = stats::interp(&ours.yc, T_END).unwrap_or(f64::NAN);
    let (t_vmax, vmax) =
        stats::argmax(&stats::window(&ours.v, 0.0, T_END)).unwrap_or((f64::NAN, f64::NAN));
    let (t_cmin, cmin) = stats::argmin(&stats::window(&ours.circularity, 0.0, T_END))
        .unwrap_or((f64::NAN, f64::NAN));
    let n = |m: Option<(f64, usize)>| m.map_or(0, |m| m.1);
    vec![
        Metric::at_most(
            "yc_mae",
            &format!(
                "mean absolute error of the centre of mass y_c(t) against TP2D over 0 ≤ t ≤ 3 ({} samples); limit: the paper's MAE",
                n(yc_mae)
            ),
            yc_mae.map_or(f64::NAN, |m| m.0),
            YC_MAE_LIMIT,
            "",
        ),
        Metric::info(
            "v_mae",
            &format!(
                "mean absolute error of the rise velocity v(t) against TP2D over 0 ≤ t ≤ 3 ({} samples)",
                n(v_mae)
            ),
            v_mae.map_or(f64::NAN, |m| m.0),
            "",
        ),
        Metric::within_rel("yc_t3", "centre of mass y_c at t = 3 (±2%)", yc3, r.yc_t3, 0.02, ""),
        Metric::within_rel("v_max", "largest rise velocity (±5%)", vmax, r.v_max, 0.05, ""),
        Metric::within_rel(
            "t_v_max",
            "time of the largest rise velocity (±10%)",
            t_vmax,
            r.t_v_max,
            0.10,
            "",
        ),
        Metric::within_rel(
            "c_min",
            &format!(
                "smallest circularity over 0 ≤ t ≤ 3 (±3%; ours at t = {}, TP2D at t = {})",
                fmt_num(t_cmin),
                fmt_num(r.t_c_min)
            ),
            cmin,
            r.c_min,
            0.03,
            "",
        ),
    ]
}

/// The spacings of the study: 2 dx, √2 dx, dx (coarse to fine); `--quick`: 2 dx.
pub fn resolutions(dx: f64, quick: bool) -> Vec<f64> {
    if quick {
        vec![2.0 * dx]
    } else {
        vec![2.0 * dx, std::f64::consts::SQRT_2 * dx, dx]
    }
}

/// Observed orders of convergence between successive (dx, error) pairs, coarse to fine:
/// ln(e_coarse / e_fine) / ln(dx_coarse / dx_fine).
pub fn observed_orders(errors: &[(f64, f64)]) -> Vec<f64> {
    errors
        .windows(2)
        .map(|w| (w[0].1 / w[1].1).ln() / (w[0].0 / w[1].0).ln())
        .collect()
}

/// A markdown table of the metrics per dx.
fn convergence_table(rows: &[(f64, Vec<Metric>)]) -> String {
    let Some((_, first)) = rows.first() else {
        return String::new();
    };
    let mut s = String::from("Metrics per resolution (the last row is judged):\n\n| dx |");
    for m in first {
        s.push_str(&format!(" `{}` |", m.name));
    }
    s.push_str(" all pass |\n|---|");
    for _ in first {
        s.push_str("---|");
    }
    s.push_str("---|\n");
    for (dx, ms) in rows {
        s.push_str(&format!("| {} |", fmt_num(*dx)));
        for m in ms {
            s.push_str(&format!(
                " {}{} |",
                fmt_num(m.value),
                if m.pass { "" } else { " ✗" }
            ));
        }
        let all = ms.iter().all(|m| m.pass);
        s.push_str(&format!(" {} |\n", if all { "yes" } else { "no" }));
    }
    s
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let dx = ctx.dx_or(case_dx(CASE)?);
    let r = load_reference()?;
    let dxs = resolutions(dx, ctx.quick);
    let mut runs: Vec<RunInfo> = Vec::new();
    let mut per_dx: Vec<(f64, Vec<Metric>, Curves)> = Vec::new();
    let mut notes = Vec::new();
    for (k, &d) in dxs.iter().enumerate() {
        let last = k + 1 == dxs.len();
        let res = run_shipped(
            ctx,
            CASE,
            &[format!("resolution.dx={d:?}")],
            &format!("dx_{}", fmt_num(d)),
        );
        let run = match res {
            Ok(run) => run,
            // A coarse run that fails is reported; the judged (finest) one must run.
            Err(e) if !last && e.is::<Unstable>() => {
                notes.push(format!("The coarse run at dx = {} failed: {e}", fmt_num(d)));
                continue;
            }
            Err(e) => return Err(e),
        };
        let c = curves(&run.diagnostics).with_context(|| diagnostics_of(&run))?;
        per_dx.push((d, metrics(&c, &r), c));
        runs.push(run.info);
    }
    let (_, judged, _) = per_dx.last().expect("the finest run succeeded");
    let judged = judged.clone();

    if per_dx.len() > 1 {
        let rows: Vec<(f64, Vec<Metric>)> =
            per_dx.iter().map(|(d, m, _)| (*d, m.clone())).collect();
        notes.insert(0, convergence_table(&rows));
        let errs: Vec<(f64, f64)> = per_dx.iter().map(|(d, m, _)| (*d, m[0].value)).collect();
        let orders = observed_orders(&errs);
        notes.insert(
            1,
            format!(
                "The MAE of y_c goes {} from the coarsest to the finest dx; observed orders of convergence ln(e₁/e₂)/ln(dx₁/dx₂) between successive resolutions: {}. (An order near 1 is typical of weakly compressible SPH with a smoothed interface; a negative one means the error grew.)",
                errs.iter().map(|e| fmt_num(e.1)).collect::<Vec<_>>().join(" → "),
                orders.iter().map(|o| format!("{o:.2}")).collect::<Vec<_>>().join(", ")
            ),
        );
    }
    notes.push(format!(
        "Reference: Hysing et al. (2009), test case 1, group TP2D (finest level), `data/reference/{TIMESERIES}` and `{SCALARS}`: c_min {} at t = {}, v_max {} at t = {}, y_c(3) = {}. The MAE is taken at our diagnostics times in 0 ≤ t ≤ 3, the reference interpolated linearly; the extremes are those of our sampled curves.",
        r.c_min, r.t_c_min, r.v_max, r.t_v_max, r.yc_t3
    ));
    if ctx.quick {
        notes.push("Quick mode: one coarse run (2 dx) only, no convergence study.".into());
    }

    let plot = |title: &str, y_label: &str, pick: fn(&Curves) -> &Vec<(f64, f64)>, refc: &Curve| {
        let mut series: Vec<Series> = per_dx
            .iter()
            .map(|(d, _, c)| Series::line(format!("oilsph dx = {}", fmt_num(*d)), pick(c).clone()))
            .collect();
        series.push(Series::line("Hysing et al. (2009), TP2D", refc.to_vec()));
        PlotSpec {
            title: title.into(),
            x_label: "t".into(),
            y_label: y_label.into(),
            series,
        }
    };
    let plots = vec![
        (
            "centre_of_mass".into(),
            plot("Rising bubble: centre of mass", "y_c", |c| &c.yc, &r.yc),
        ),
        (
            "rise_velocity".into(),
            plot("Rising bubble: rise velocity", "v", |c| &c.v, &r.v),
        ),
        (
            "circularity".into(),
            plot(
                "Rising bubble: circularity",
                "circularity",
                |c| &c.circularity,
                &r.circularity,
            ),
        ),
    ];
    Ok(Outcome {
        metrics: judged,
        plots,
        notes,
        runs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference_as_table(r: &Reference, shift_yc: f64) -> Table {
        // Our diagnostics sampled every 0.05 from the reference curves.
        let mut rows = Vec::new();
        for k in 0..=60 {
            let t = k as f64 / 20.0;
            let yc = stats::interp(&r.yc, t).unwrap() + shift_yc;
            let v = stats::interp(&r.v, t).unwrap();
            let c = stats::interp(&r.circularity, t).unwrap();
            rows.push(vec![t, yc, v, c]);
        }
        Table {
            columns: ["t", "bubble_yc", "bubble_v", "bubble_circularity"]
                .map(String::from)
                .to_vec(),
            rows,
        }
    }

    #[test]
    fn the_reference_loads() {
        let r = load_reference().unwrap();
        assert_eq!(r.v_max, 0.2417);
        assert_eq!(r.yc_t3, 1.08132);
        assert!(r.yc.len() > 900);
    }

    #[test]
    fn the_reference_itself_passes() {
        let r = load_reference().unwrap();
        let c = curves(&reference_as_table(&r, 0.0)).unwrap();
        let m = metrics(&c, &r);
        assert!(m.iter().all(|m| m.pass), "{m:#?}");
        assert!(m[0].value < 1e-3, "y_c MAE {}", m[0].value);
    }

    #[test]
    fn a_shifted_centre_of_mass_fails() {
        let r = load_reference().unwrap();
        let c = curves(&reference_as_table(&r, 0.1)).unwrap();
        let m = metrics(&c, &r);
        let by = |n: &str| m.iter().find(|m| m.name == n).unwrap().clone();
        assert!(!by("yc_mae").pass && (by("yc_mae").value - 0.1).abs() < 1e-9);
        assert!(!by("yc_t3").pass);
        assert!(by("v_max").pass && by("c_min").pass);
    }

    #[test]
    fn a_run_ending_early_fails_yc_t3() {
        let r = load_reference().unwrap();
        let mut t = reference_as_table(&r, 0.0);
        t.rows.retain(|row| row[0] < 2.0);
        let m = metrics(&curves(&t).unwrap(), &r);
        assert!(!m.iter().find(|m| m.name == "yc_t3").unwrap().pass);
    }

    #[test]
    fn missing_columns_are_named() {
        let t = Table {
            columns: vec!["t".into(), "bubble_yc".into()],
            rows: vec![],
        };
        let e = curves(&t).unwrap_err().to_string();
        assert!(e.contains("bubble_v"), "{e}");
    }

    #[test]
    fn resolutions_and_orders() {
        let r = resolutions(0.01, false);
        assert_eq!(r.len(), 3);
        assert!((r[0] - 0.02).abs() < 1e-15 && (r[2] - 0.01).abs() < 1e-15);
        assert_eq!(resolutions(0.01, true), [0.02]);
        let o = observed_orders(&[(0.02, 0.04), (0.01, 0.01)]);
        assert!((o[0] - 2.0).abs() < 1e-12);
    }
}
