//! What a validation measures and finds: a [`Metric`] (value, reference, tolerance, the
//! criterion and whether it passed), the [`RunInfo`] of each simulation run, and the
//! [`Outcome`] that gathers them with the plots and notes. The bottom layer of the crate:
//! it knows nothing of runs, files or reports.

use oilsph_io::plot::PlotSpec;
use std::path::PathBuf;

/// How a metric is judged (shown in the report; also `check` in `metrics.json`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Check {
    /// |value − reference| ≤ tolerance.
    Within,
    /// value ≤ reference (the limit).
    AtMost,
    /// value ≥ reference (the bound).
    AtLeast,
    /// Reported only; passes when the value is finite.
    Info,
}

/// One compared quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    /// Short identifier (snake case), e.g. `front_max_rel_error`.
    pub name: String,
    /// What it is, in words (markdown allowed).
    pub description: String,
    /// Our value.
    pub value: f64,
    /// The reference value (the limit for [`Metric::at_most`]).
    pub reference: f64,
    /// Allowed absolute deviation from the reference (0 for [`Metric::at_most`]).
    pub tolerance: f64,
    /// Unit of value, reference and tolerance ("" when dimensionless).
    pub unit: String,
    /// Whether it passed. A NaN value never passes.
    pub pass: bool,
    pub(crate) check: Check,
}

impl Metric {
    /// Passes iff |value − reference| ≤ `tol_abs`.
    pub fn within(
        name: &str,
        description: &str,
        value: f64,
        reference: f64,
        tol_abs: f64,
        unit: &str,
    ) -> Self {
        Self {
            name: name.into(),
            description: description.into(),
            value,
            reference,
            tolerance: tol_abs,
            unit: unit.into(),
            pass: (value - reference).abs() <= tol_abs,
            check: Check::Within,
        }
    }

    /// Passes iff |value − reference| ≤ `rel_tol` · |reference|; the stored tolerance is the
    /// absolute one, `rel_tol · |reference|`.
    pub fn within_rel(
        name: &str,
        description: &str,
        value: f64,
        reference: f64,
        rel_tol: f64,
        unit: &str,
    ) -> Self {
        Self::within(
            name,
            description,
            value,
            reference,
            rel_tol * reference.abs(),
            unit,
        )
    }

    /// Passes iff value ≤ `limit`; the reference is the limit, the tolerance 0.
    pub fn at_most(name: &str, description: &str, value: f64, limit: f64, unit: &str) -> Self {
        Self {
            name: name.into(),
            description: description.into(),
            value,
            reference: limit,
            tolerance: 0.0,
            unit: unit.into(),
            pass: value <= limit,
            check: Check::AtMost,
        }
    }

    /// Passes iff value ≥ `bound`; the reference is the bound, the tolerance 0.
    pub fn at_least(name: &str, description: &str, value: f64, bound: f64, unit: &str) -> Self {
        Self {
            name: name.into(),
            description: description.into(),
            value,
            reference: bound,
            tolerance: 0.0,
            unit: unit.into(),
            pass: value >= bound,
            check: Check::AtLeast,
        }
    }

    /// A reported quantity without a criterion (reference and tolerance NaN); passes iff the
    /// value is finite.
    pub fn info(name: &str, description: &str, value: f64, unit: &str) -> Self {
        Self {
            name: name.into(),
            description: description.into(),
            value,
            reference: f64::NAN,
            tolerance: f64::NAN,
            unit: unit.into(),
            pass: value.is_finite(),
            check: Check::Info,
        }
    }

    /// The criterion in words: `within`, `at_most`, `at_least` or `info`.
    pub fn check(&self) -> &'static str {
        match self.check {
            Check::Within => "within",
            Check::AtMost => "at_most",
            Check::AtLeast => "at_least",
            Check::Info => "info",
        }
    }
}

/// One simulation run of a validation.
#[derive(Clone, Debug, PartialEq)]
pub struct RunInfo {
    /// Case name (the shipped file's stem).
    pub case: String,
    /// Particle spacing (m).
    pub dx: f64,
    /// Particles (all kinds).
    pub particles: usize,
    /// Time steps.
    pub steps: u64,
    /// Simulated time reached (s).
    pub time: f64,
    /// Wall time (s).
    pub wall: f64,
    /// Output folder of the run.
    pub out_dir: PathBuf,
}

/// What a validation found.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// The compared quantities; the validation passes iff there is at least one and all pass.
    pub metrics: Vec<Metric>,
    /// Plots: file stem (`<stem>.png` in the output folder) and what to draw.
    pub plots: Vec<(String, PlotSpec)>,
    /// Markdown paragraphs for the report.
    pub notes: Vec<String>,
    /// The runs, the judged one last.
    pub runs: Vec<RunInfo>,
}

impl Outcome {
    /// True when there is at least one metric and every metric passes.
    pub fn pass(&self) -> bool {
        !self.metrics.is_empty() && self.metrics.iter().all(|m| m.pass)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metric_constructors() {
        let m = Metric::within("a", "d", 1.05, 1.0, 0.1, "m");
        assert!(m.pass && m.check() == "within" && m.tolerance == 0.1);
        assert!(!Metric::within("a", "d", 1.2, 1.0, 0.1, "m").pass);
        assert!(
            Metric::within("a", "d", 0.9, 1.0, 0.1, "m").pass,
            "boundary passes"
        );
        assert!(!Metric::within("a", "d", f64::NAN, 1.0, 0.1, "m").pass);

        let r = Metric::within_rel("b", "d", 0.97, -1.0, 0.05, "");
        assert!(!r.pass, "sign matters: 0.97 is far from -1");
        let r = Metric::within_rel("b", "d", -0.97, -1.0, 0.05, "");
        assert!(r.pass && (r.tolerance - 0.05).abs() < 1e-15);
        assert!(!Metric::within_rel("b", "d", -0.94, -1.0, 0.05, "").pass);

        let a = Metric::at_most("c", "d", 0.09, 0.09, "m");
        assert!(a.pass && a.reference == 0.09 && a.tolerance == 0.0 && a.check() == "at_most");
        assert!(!Metric::at_most("c", "d", 0.0901, 0.09, "m").pass);
        assert!(!Metric::at_most("c", "d", f64::NAN, 0.09, "m").pass);
        assert!(
            Metric::at_most("c", "d", 0.0, 0.0, "").pass,
            "exactly 0 allowed"
        );

        let i = Metric::info("e", "d", 3.0, "");
        assert!(i.pass && i.reference.is_nan() && i.check() == "info");
        assert!(!Metric::info("e", "d", f64::INFINITY, "").pass);
    }

    #[test]
    fn outcome_passes_only_with_metrics_all_passing() {
        let mut o = Outcome::default();
        assert!(!o.pass(), "no metric is no pass");
        o.metrics.push(Metric::at_most("a", "", 1.0, 2.0, ""));
        assert!(o.pass());
        o.metrics.push(Metric::at_most("b", "", 3.0, 2.0, ""));
        assert!(!o.pass());
    }
}
