//! oilsph's validations: named cases, each run and compared with its reference, as a library
//! that the command line (`oilsph validate`), Python and tests all call.
//!
//! A validation is an [`Entry`] of the [`registry`]: a name, a one-line summary and a
//! function that, given a [`Context`] (output folder, `--dx`, `--quick`, progress and
//! interruption), runs one or more shipped cases and returns an [`Outcome`]: [`Metric`]s
//! (value, reference, tolerance, pass), plots ([`PlotSpec`], the one plot model of oilsph)
//! and notes. [`run_entry`] runs one, writes `report.md`, `metrics.json` and the PNG plots
//! into the output folder, and says how it ended ([`Finished`] or a [`ValidateError`]).
//!
//! A quick run (`--quick` at the validation's own resolution) is also compared with the
//! metric values kept in `expected/quick/NAME.toml` ([`expected`]): a metric that moved shows as
//! drift in the report, so that a change of the physics that moves a validation is seen
//! even when it still passes.
//!
//! The layers, bottom up, with no cycle: [`metric`] (what is measured); [`stats`] and
//! [`wave_metrics`] (pure functions of curves and gauge tables giving metrics); [`shipped`]
//! (the embedded cases and reference data, running them, reading the results back);
//! [`validations`] (one module per validation, and the registry); [`report`] and this
//! module (running an entry and writing what it found). See `docs/validation.md`.

#![warn(missing_docs)]

pub mod expected;
pub mod metric;
pub mod report;
pub mod shipped;
pub mod stats;
pub mod validations;
pub mod wave_metrics;

pub use expected::Drift;
pub use metric::{Metric, Outcome, RunInfo};
pub use oilsph_io::plot::{PlotSpec, Series, Style};
pub use oilsph_io::table::{parse_records, parse_table, read_table, Records, Table};
pub use shipped::*;
pub use validations::registry;

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Instant;

/// Makes the progress display of one run, given the name of the case it runs.
pub type ProgressFactory = Arc<dyn Fn(&str) -> Box<dyn oilsph_run::Progress> + Send + Sync>;

/// What a validation is asked to do.
#[derive(Clone)]
pub struct Context<'a> {
    /// Output folder of the validation (runs go into sub-folders).
    pub out_dir: PathBuf,
    /// `--dx`: particle spacing overriding the validation's default (m).
    pub dx: Option<f64>,
    /// `--quick`: shorter runs, where the validation defines how (for tests).
    pub quick: bool,
    /// Print each run's warnings and closing line to stderr.
    pub echo: bool,
    /// The progress display of each run (`None`: none).
    pub progress: Option<ProgressFactory>,
    /// Set (by a signal handler, another thread) to stop the running case with a
    /// checkpoint; the validation then ends as [`ValidateError::Interrupted`].
    pub interrupt: Option<&'a AtomicBool>,
}

impl Context<'_> {
    /// A context that shows nothing and cannot be interrupted.
    pub fn quiet(out_dir: impl Into<PathBuf>, dx: Option<f64>, quick: bool) -> Self {
        Self {
            out_dir: out_dir.into(),
            dx,
            quick,
            echo: false,
            progress: None,
            interrupt: None,
        }
    }

    /// `--dx` if given, else `default`.
    pub fn dx_or(&self, default: f64) -> f64 {
        self.dx.unwrap_or(default)
    }

    /// A quick run at the validation's own resolution: the runs whose metrics
    /// `expected/quick/NAME.toml` keeps.
    pub fn is_default_quick(&self) -> bool {
        self.quick && self.dx.is_none()
    }
}

impl std::fmt::Debug for Context<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Context")
            .field("out_dir", &self.out_dir)
            .field("dx", &self.dx)
            .field("quick", &self.quick)
            .field("echo", &self.echo)
            .field("progress", &self.progress.is_some())
            .field("interrupt", &self.interrupt.is_some())
            .finish()
    }
}

/// A named validation.
#[derive(Clone, Copy, Debug)]
pub struct Entry {
    /// Name on the command line.
    pub name: &'static str,
    /// One line for `--list`.
    pub summary: &'static str,
    /// Runs it.
    pub run: fn(&Context<'_>) -> anyhow::Result<Outcome>,
}

/// The validation called `name`.
pub fn find(name: &str) -> Option<Entry> {
    registry().into_iter().find(|e| e.name == name)
}

/// The names of every validation, comma separated (for messages).
pub fn known_names() -> String {
    registry()
        .iter()
        .map(|e| e.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A validation that ran to its verdict (its report is written).
#[derive(Clone, Debug)]
pub struct Finished {
    /// What it found (for a run that went unstable: the run and the message, no metric).
    pub outcome: Outcome,
    /// Every metric passed (and there was at least one).
    pub pass: bool,
    /// Where the quick metrics moved from `expected/quick/NAME.toml` (empty when none moved, or
    /// when the run was not a default quick run: see [`Finished::compared`]).
    pub drift: Vec<Drift>,
    /// Whether the metrics were compared with `expected/quick/NAME.toml`.
    pub compared: bool,
    /// The files written (plots, `report.md`, `metrics.json`).
    pub files: Vec<PathBuf>,
    /// Wall time of the whole validation (s).
    pub wall: f64,
}

/// A validation that did not reach a verdict.
#[derive(Debug, thiserror::Error)]
pub enum ValidateError {
    /// Bad input (a case that does not load, a missing column, a bad option): no report.
    #[error("{0:#}")]
    Input(anyhow::Error),
    /// Stopped through [`Context::interrupt`].
    #[error("{0}")]
    Interrupted(Interrupted),
    /// The report could not be written.
    #[error("writing the report: {0:#}")]
    Report(anyhow::Error),
}

/// Runs `entry` in `ctx` and writes its report. A run that went unstable is a verdict (a
/// failed validation, reported); bad input and interruption are not.
pub fn run_entry(entry: &Entry, ctx: &Context) -> Result<Finished, ValidateError> {
    let start = Instant::now();
    let result = (entry.run)(ctx);
    let wall = start.elapsed().as_secs_f64();
    let outcome = match result {
        Ok(o) => o,
        Err(e) => match e.downcast::<Interrupted>() {
            Ok(i) => return Err(ValidateError::Interrupted(i)),
            Err(e) => match e.downcast::<Unstable>() {
                Ok(u) => Outcome {
                    notes: vec![format!("**The validation failed: {u}.**")],
                    runs: vec![u.info.clone()],
                    ..Outcome::default()
                },
                Err(e) => return Err(ValidateError::Input(e)),
            },
        },
    };
    let compared = ctx.is_default_quick();
    let drift = if compared {
        expected::drift(entry.name, &outcome.metrics)
    } else {
        Vec::new()
    };
    let files = report::write(entry, ctx, &outcome, &drift, compared, wall)
        .map_err(ValidateError::Report)?;
    Ok(Finished {
        pass: outcome.pass(),
        outcome,
        drift,
        compared,
        files,
        wall,
    })
}

/// The closing summary of a finished validation, as `oilsph validate` prints it: the
/// verdict, one line per metric, the drift and the files written.
pub fn summary(entry: &Entry, f: &Finished) -> String {
    use std::fmt::Write as _;
    let mut s = format!(
        "validation {}: {}\n",
        entry.name,
        if f.pass { "PASS" } else { "FAIL" }
    );
    for m in &f.outcome.metrics {
        let _ = writeln!(
            s,
            "  {:4} {:28} {} (reference {})",
            if m.pass { "ok" } else { "FAIL" },
            m.name,
            report::fmt_value(m.value, &m.unit),
            report::fmt_criterion(m),
        );
    }
    for d in &f.drift {
        let _ = writeln!(s, "  drift {d}");
    }
    if !f.drift.is_empty() {
        let written = f
            .files
            .iter()
            .find(|p| p.ends_with(expected::SECTION_FILE))
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| expected::SECTION_FILE.to_string());
        let _ = if f.drift.iter().all(|d| matches!(d, Drift::NoEntry(_))) {
            writeln!(
                s,
                "  (no expected quick metrics yet: copy {written} to {})",
                expected::quick_path(entry.name)
            )
        } else {
            writeln!(
                s,
                "  (the quick metrics moved from {}; if the change is meant, copy {written} over it)",
                expected::quick_path(entry.name)
            )
        };
    }
    for file in &f.files {
        let _ = writeln!(s, "  wrote {}", file.display());
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch_ctx(tag: &str) -> Context<'static> {
        let dir =
            std::env::temp_dir().join(format!("oilsph-validate-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        // `dx` given: not a default quick run, so the made-up entries are not compared
        // with the expected metrics.
        Context::quiet(dir, Some(0.1), true)
    }

    fn info() -> RunInfo {
        RunInfo {
            case: "c".into(),
            dx: 0.1,
            particles: 1,
            steps: 1,
            time: 0.5,
            wall: 0.0,
            out_dir: PathBuf::from("x"),
        }
    }

    #[test]
    fn how_entries_end() {
        fn passing(_: &Context) -> anyhow::Result<Outcome> {
            Ok(Outcome {
                metrics: vec![Metric::at_most("a", "", 0.0, 1.0, "")],
                ..Outcome::default()
            })
        }
        fn failing(_: &Context) -> anyhow::Result<Outcome> {
            Ok(Outcome {
                metrics: vec![Metric::at_most("a", "", 2.0, 1.0, "")],
                ..Outcome::default()
            })
        }
        fn unstable(_: &Context) -> anyhow::Result<Outcome> {
            Err(Unstable {
                info: info(),
                message: "dt collapsed".into(),
            }
            .into())
        }
        fn bad_input(_: &Context) -> anyhow::Result<Outcome> {
            Err(input_error("no such column"))
        }
        fn interrupted(_: &Context) -> anyhow::Result<Outcome> {
            Err(Interrupted("x".into()).into())
        }
        let e = |run| Entry {
            name: "t",
            summary: "s",
            run,
        };
        let ctx = scratch_ctx("codes");
        let f = run_entry(&e(passing), &ctx).unwrap();
        assert!(f.pass && !f.compared && f.drift.is_empty());
        assert!(summary(&e(passing), &f).starts_with("validation t: PASS"));
        let f = run_entry(&e(failing), &ctx).unwrap();
        assert!(!f.pass);
        let md = std::fs::read_to_string(ctx.out_dir.join("report.md")).unwrap();
        assert!(md.contains("FAIL"), "{md}");
        let f = run_entry(&e(unstable), &ctx).unwrap();
        assert!(!f.pass && f.outcome.metrics.is_empty());
        let md = std::fs::read_to_string(ctx.out_dir.join("report.md")).unwrap();
        assert!(
            md.contains("went unstable") && md.contains("dt collapsed"),
            "{md}"
        );
        let j: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(ctx.out_dir.join("metrics.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(j["pass"], false);
        assert!(matches!(
            run_entry(&e(bad_input), &ctx),
            Err(ValidateError::Input(_))
        ));
        assert!(matches!(
            run_entry(&e(interrupted), &ctx),
            Err(ValidateError::Interrupted(_))
        ));
        let _ = std::fs::remove_dir_all(&ctx.out_dir);
    }

    #[test]
    fn registry_names_are_unique_and_have_summaries() {
        let r = registry();
        for (k, e) in r.iter().enumerate() {
            assert!(!e.summary.is_empty());
            assert!(r[..k].iter().all(|f| f.name != e.name), "{} twice", e.name);
            assert_eq!(find(e.name).map(|f| f.name), Some(e.name));
        }
        assert!(find("no_such_validation").is_none());
        assert!(known_names().contains("dam_break"));
    }
}
