//! Writes the outcome of a validation: the PNG plots, `report.md` and `metrics.json` (and,
//! for a default quick run, `expected_quick.toml`: its own `expected/quick/NAME.toml`).

use crate::expected::{self, Drift};
use crate::metric::Check;
use crate::{write_plot, Context, Entry, Metric, Outcome};
use oilsph_io::atomic::write_atomic;
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;

/// A number with about four significant digits (scientific notation when very large or
/// small); NaN as "–".
pub(crate) fn fmt_num(v: f64) -> String {
    if v.is_nan() {
        return "–".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A value with its unit.
pub(crate) fn fmt_value(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        fmt_num(v)
    } else {
        format!("{} {unit}", fmt_num(v))
    }
}

/// The criterion of a metric: `r ± tol`, `≤ limit` or `–`.
pub(crate) fn fmt_criterion(m: &Metric) -> String {
    match m.check {
        Check::Within => format!("{} ± {}", fmt_num(m.reference), fmt_num(m.tolerance)),
        Check::AtMost => format!("≤ {}", fmt_num(m.reference)),
        Check::AtLeast => format!("≥ {}", fmt_num(m.reference)),
        Check::Info => "–".into(),
    }
}

/// The command line that reproduces `ctx`.
fn command_line(entry: &Entry, ctx: &Context) -> String {
    let mut s = format!("oilsph validate {}", entry.name);
    if let Some(dx) = ctx.dx {
        let _ = write!(s, " --dx {dx}");
    }
    if ctx.quick {
        s.push_str(" --quick");
    }
    let _ = write!(s, " --out {}", ctx.out_dir.display());
    s
}

/// Writes the plots, `report.md` and `metrics.json` into `ctx.out_dir`; returns the files.
pub(crate) fn write(
    entry: &Entry,
    ctx: &Context,
    o: &Outcome,
    drift: &[Drift],
    compared: bool,
    wall: f64,
) -> anyhow::Result<Vec<PathBuf>> {
    let dir = &ctx.out_dir;
    let mut files = Vec::new();
    let mut plot_files = Vec::new();
    let mut plot_errors = Vec::new();
    for (stem, spec) in &o.plots {
        match write_plot(dir, stem, spec) {
            Ok(p) => {
                plot_files.push((format!("{stem}.png"), spec.title.clone()));
                files.push(p);
            }
            Err(e) => plot_errors.push(format!("The plot `{stem}` could not be drawn: {e:#}.")),
        }
    }
    let pass = o.pass();
    let dx = ctx.dx.or(o.runs.last().map(|r| r.dx));

    // report.md
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Validation `{}`: {}\n",
        entry.name,
        if pass { "PASS" } else { "FAIL" }
    );
    let _ = writeln!(md, "{}\n", entry.summary);
    let _ = writeln!(
        md,
        "- Command: `{}`{}",
        command_line(entry, ctx),
        if ctx.quick { " (quick mode)" } else { "" }
    );
    let _ = writeln!(md, "- oilsph {}", env!("CARGO_PKG_VERSION"));
    if let Some(dx) = dx {
        let _ = writeln!(md, "- Judged at dx = {} m", fmt_num(dx));
    }
    let _ = writeln!(md, "- Total wall time: {wall:.1} s");
    let n_pass = o.metrics.iter().filter(|m| m.pass).count();
    let _ = writeln!(md, "- Metrics passed: {n_pass} of {}\n", o.metrics.len());

    let _ = writeln!(md, "## Runs\n");
    if o.runs.is_empty() {
        let _ = writeln!(md, "No simulation was run.\n");
    } else {
        let _ = writeln!(
            md,
            "| case | dx (m) | particles | steps | simulated time (s) | wall time (s) | output |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|");
        for r in &o.runs {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {:.4} | {:.1} | `{}` |",
                r.case,
                fmt_num(r.dx),
                r.particles,
                r.steps,
                r.time,
                r.wall,
                r.out_dir.display()
            );
        }
        md.push('\n');
    }

    let _ = writeln!(md, "## Metrics\n");
    if o.metrics.is_empty() {
        let _ = writeln!(md, "No metric was computed: the validation fails.\n");
    } else {
        let _ = writeln!(
            md,
            "| metric | value | reference | tolerance | unit | pass | description |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|");
        for m in &o.metrics {
            let (reference, tolerance) = match m.check {
                Check::Within => (fmt_num(m.reference), format!("± {}", fmt_num(m.tolerance))),
                Check::AtMost => (fmt_num(m.reference), "at most the reference".into()),
                Check::AtLeast => (fmt_num(m.reference), "at least the reference".into()),
                Check::Info => ("–".into(), "reported only".into()),
            };
            let _ = writeln!(
                md,
                "| `{}` | {} | {} | {} | {} | {} | {} |",
                m.name,
                fmt_num(m.value),
                reference,
                tolerance,
                m.unit,
                if m.pass { "yes" } else { "**NO**" },
                m.description.replace('|', "\\|")
            );
        }
        md.push('\n');
    }

    if compared {
        let _ = writeln!(md, "## Against the expected quick metrics\n");
        if drift.is_empty() {
            let _ = writeln!(
                md,
                "Every metric is where `{}` expects it (within {}).\n",
                expected::quick_path(entry.name),
                expected::ALLOWED_IN_WORDS
            );
        } else {
            let _ = writeln!(
                md,
                "**The quick metrics moved** from `{}` (allowed: {}):\n",
                expected::quick_path(entry.name),
                expected::ALLOWED_IN_WORDS
            );
            for d in drift {
                let _ = writeln!(md, "- {d}");
            }
            let _ = writeln!(
                md,
                "\nIf the change is meant, copy `{}` (in this folder) over `{}` and say why in the commit.\n",
                expected::SECTION_FILE,
                expected::quick_path(entry.name)
            );
        }
    }

    if !plot_files.is_empty() {
        let _ = writeln!(md, "## Plots\n");
        for (file, title) in &plot_files {
            let _ = writeln!(md, "### {title}\n\n![{title}]({file})\n");
        }
    }

    let notes: Vec<&String> = o.notes.iter().chain(plot_errors.iter()).collect();
    if !notes.is_empty() {
        let _ = writeln!(md, "## Notes\n");
        for n in notes {
            let _ = writeln!(md, "{}\n", n.trim_end());
        }
    }
    let report = dir.join("report.md");
    write_atomic(&report, md.as_bytes())
        .map_err(|e| anyhow::anyhow!("{}: {e}", report.display()))?;
    files.push(report);

    // metrics.json
    let metrics: Vec<_> = o
        .metrics
        .iter()
        .map(|m| {
            json!({
                "name": m.name,
                "description": m.description,
                "value": m.value,
                "reference": m.reference,
                "tolerance": m.tolerance,
                "unit": m.unit,
                "pass": m.pass,
                "check": m.check(),
            })
        })
        .collect();
    let runs: Vec<_> = o
        .runs
        .iter()
        .map(|r| {
            json!({
                "case": r.case,
                "dx": r.dx,
                "particles": r.particles,
                "steps": r.steps,
                "simulated_time": r.time,
                "wall_seconds": r.wall,
                "out_dir": r.out_dir.display().to_string(),
            })
        })
        .collect();
    let doc = json!({
        "name": entry.name,
        "summary": entry.summary,
        "dx": dx,
        "quick": ctx.quick,
        "pass": pass,
        "oilsph_version": env!("CARGO_PKG_VERSION"),
        "wall_seconds": wall,
        "metrics": metrics,
        "runs": runs,
        "plots": plot_files.iter().map(|(f, _)| f).collect::<Vec<_>>(),
        "notes": o.notes,
        "compared_with_expected": compared,
        "drift": drift.iter().map(Drift::to_json).collect::<Vec<_>>(),
    });
    let path = dir.join("metrics.json");
    write_atomic(&path, serde_json::to_string_pretty(&doc)?.as_bytes())
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    files.push(path);

    // The expected/quick/NAME.toml that these metrics would make.
    if compared {
        let path = dir.join(expected::SECTION_FILE);
        write_atomic(
            &path,
            expected::file_text(entry.name, &o.metrics).as_bytes(),
        )
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        files.push(path);
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{PlotSpec, RunInfo, Series};

    #[test]
    fn numbers_are_short() {
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(1.0813), "1.081");
        assert_eq!(fmt_num(0.2417), "0.2417");
        assert_eq!(fmt_num(2452.5), "2452");
        assert_eq!(fmt_num(1.5e-6), "1.500e-6");
        assert_eq!(fmt_num(f64::NAN), "–");
        assert_eq!(fmt_value(3.0, "m"), "3 m");
    }

    fn entry_fn(_: &Context) -> anyhow::Result<Outcome> {
        unreachable!()
    }

    #[test]
    fn writes_report_and_metrics() {
        let dir = std::env::temp_dir().join(format!("oilsph-report-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let ctx = Context::quiet(dir.clone(), None, true);
        let entry = Entry {
            name: "demo",
            summary: "a demo",
            run: entry_fn,
        };
        let o = Outcome {
            metrics: vec![
                Metric::within("a", "first | with a bar", 1.0, 1.1, 0.2, "m"),
                Metric::at_most("b", "second", 3.0, 2.0, ""),
                Metric::info("c", "third", 0.5, "m/s"),
            ],
            plots: vec![
                (
                    "curve".into(),
                    PlotSpec {
                        title: "A curve".into(),
                        x_label: "t (s)".into(),
                        y_label: "y (m)".into(),
                        series: vec![Series::line("y", vec![(0.0, 0.0), (1.0, 1.0)])],
                    },
                ),
                (
                    "empty".into(),
                    PlotSpec {
                        title: "Nothing".into(),
                        x_label: "x".into(),
                        y_label: "y".into(),
                        series: vec![],
                    },
                ),
            ],
            notes: vec!["A note.".into()],
            runs: vec![RunInfo {
                case: "c".into(),
                dx: 0.02,
                particles: 10,
                steps: 5,
                time: 1.0,
                wall: 0.5,
                out_dir: dir.join("run"),
            }],
        };
        let drift = vec![Drift::Moved {
            metric: "a".into(),
            expected: 1.2,
            value: 1.0,
            allowed: 0.001,
        }];
        let files = write(&entry, &ctx, &o, &drift, true, 1.0).unwrap();
        assert_eq!(files.len(), 4, "{files:?}");
        let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
        assert!(md.starts_with("# Validation `demo`: FAIL"), "{md}");
        assert!(md.contains("![A curve](curve.png)"), "{md}");
        assert!(md.contains("first \\| with a bar"), "{md}");
        assert!(md.contains("could not be drawn"), "{md}");
        assert!(md.contains("| c | 0.02 | 10 | 5 |"), "{md}");
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap())
                .unwrap();
        assert_eq!(j["name"], "demo");
        assert_eq!(j["pass"], false);
        assert_eq!(j["dx"], 0.02);
        assert_eq!(j["metrics"][0]["pass"], true);
        assert_eq!(j["metrics"][1]["check"], "at_most");
        assert!(j["metrics"][2]["reference"].is_null());
        assert_eq!(j["compared_with_expected"], true);
        assert_eq!(j["drift"][0]["metric"], "a");
        assert_eq!(j["drift"][0]["kind"], "moved");
        assert!(md.contains("The quick metrics moved"), "{md}");
        let section = std::fs::read_to_string(dir.join(crate::expected::SECTION_FILE)).unwrap();
        assert!(
            section.starts_with("# ") && section.contains("\na = 1.0\n"),
            "{section}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
