//! Studies: a family of cases, planned, run N at a time and compared in one report.
//!
//! A study file (TOML, see `docs/studies.md`) names a base case and its variants: a named
//! list of `--set` overrides (each variant may name its own case file), and/or a grid (the
//! product of value lists, applied on top of every named variant), the metrics to tabulate
//! (a monitor at a time, the extreme of a load), optional reference values with their
//! source, the curves to plot for all variants and the times of the pictures.
//!
//! - [`plan`] resolves and validates every variant (exit 2 before anything runs) and writes
//!   into the study folder `plan.json`, `commands.txt` (one `oilsph run` command line per
//!   variant, what a scheduler runs) and each variant's fully resolved case
//!   `variants/<name>/case.toml`.
//! - [`run`] runs the planned variants N at a time (the threads shared), each into
//!   `runs/<name>/`: a finished variant is skipped, an interrupted one resumed from its
//!   checkpoint, and one that fails is recorded (`runs/<name>/error.txt`) without stopping
//!   the others. Results do not depend on N: every run is thread-count independent.
//! - [`report`] writes `summary.csv`, `metrics.json` and `report.md` with the plots and the
//!   pictures of every variant.
//!
//! Keeping the plan apart from the run is what lets a scheduler (Slurm arrays, Ray) run the
//! same plan on many machines: each line of `commands.txt` is independent.

use crate::pictures::{render_run, RenderOptions};
use crate::runner::{execute, Progress, RunOptions, Status};
use anyhow::{anyhow, Context as _};
use oilsph_core::monitors::Monitor;
use oilsph_core::Simulation;
use oilsph_io::atomic::write_atomic;
use oilsph_io::case_file::{self, LoadedCase};
use oilsph_io::plot::{write_png, PlotSpec, Series};
use oilsph_io::render::Field;
use oilsph_io::table::read_table;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// A study file.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Name (default: the file name without extension).
    #[serde(default)]
    pub name: Option<String>,
    /// Free text, the first paragraph of the report.
    #[serde(default)]
    pub description: Option<String>,
    /// The base case file, relative to the study file.
    pub base: String,
    /// Overrides applied to every variant first (`KEY=VALUE`, as `--set`).
    #[serde(default)]
    pub set: Vec<String>,
    /// Named variants; with none, the grid alone (or the base case itself).
    #[serde(default)]
    pub variants: Vec<VariantSpec>,
    /// Axes of the grid: a case key and the values it takes, or an axis name and a list of
    /// `{ name, set }` tables (one override set per value); every combination is a variant
    /// (applied on top of every named variant).
    #[serde(default)]
    pub grid: BTreeMap<String, Vec<toml::Value>>,
    /// What to tabulate.
    #[serde(default)]
    pub metrics: Vec<MetricSpec>,
    /// Where the reference values come from.
    #[serde(default)]
    pub reference_source: Option<String>,
    /// Curves plotted against time for all variants.
    #[serde(default)]
    pub plots: Vec<CurveSpec>,
    /// Pictures of every variant.
    #[serde(default)]
    pub pictures: Option<PictureSpec>,
    /// Metrics plotted against a numeric grid axis, one line per value of the other axes.
    #[serde(default)]
    pub sweeps: Vec<SweepSpec>,
}

/// One named variant.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VariantSpec {
    /// Name: letters, digits, `_`, `-`, `.`, `=`.
    pub name: String,
    /// Its own case file instead of the base (relative to the study file).
    #[serde(default)]
    pub case: Option<String>,
    /// Overrides (`KEY=VALUE`), after the study's.
    #[serde(default)]
    pub set: Vec<String>,
    /// Reference values of metrics, by metric name.
    #[serde(default)]
    pub reference: BTreeMap<String, f64>,
    /// A line for the report.
    #[serde(default)]
    pub note: Option<String>,
}

/// How a metric reduces a column to one number.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Reduce {
    /// The value at time `at` (linear interpolation between rows).
    At,
    /// The last row's value.
    Final,
    /// The largest value over [`from`, `to`].
    Max,
    /// The smallest value over [`from`, `to`].
    Min,
    /// The largest magnitude over [`from`, `to`], with its sign.
    MaxAbs,
    /// The time average over [`from`, `to`] (trapezoidal rule).
    Mean,
}

/// A metric: one number per variant from a column of one of its tables.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MetricSpec {
    /// Short name (the key of references and of `summary.csv`).
    pub name: String,
    /// What it is, in words (the report's column heading).
    #[serde(default)]
    pub label: Option<String>,
    /// The table: `monitors.csv` (default) or `diagnostics.csv`, `gauges.csv`.
    #[serde(default)]
    pub file: Option<String>,
    /// A column of the table; or give `monitor` (and `quantity`, `phase`).
    #[serde(default)]
    pub column: Option<String>,
    /// A monitor of the case by name: its column for `quantity` and `phase` is looked up
    /// in each variant's own case (so that a line moved by a variant follows).
    #[serde(default)]
    pub monitor: Option<String>,
    /// Of a monitor: `past` or `flux` (line), `share` (zone), `surface_share`, `front_x`,
    /// `rear_x` (slick).
    #[serde(default)]
    pub quantity: Option<String>,
    /// Of a monitor: the phase.
    #[serde(default)]
    pub phase: Option<String>,
    /// The reduction (default `at` when `at` is given, else `final`).
    #[serde(default)]
    pub reduce: Option<Reduce>,
    /// Time for `at` (s).
    #[serde(default)]
    pub at: Option<f64>,
    /// Start of the window for max, min, max_abs and mean (s).
    #[serde(default)]
    pub from: Option<f64>,
    /// End of the window (s).
    #[serde(default)]
    pub to: Option<f64>,
    /// Factor on the value (100 for percent).
    #[serde(default = "one")]
    pub scale: f64,
    /// Unit after scaling.
    #[serde(default)]
    pub unit: String,
}

fn one() -> f64 {
    1.0
}

/// A curve against time for every variant, in one plot.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CurveSpec {
    /// File stem of the PNG.
    pub name: String,
    /// Plot title.
    #[serde(default)]
    pub title: Option<String>,
    /// The table (default `monitors.csv`).
    #[serde(default)]
    pub file: Option<String>,
    /// The column; or `monitor`, `quantity`, `phase` as for metrics.
    #[serde(default)]
    pub column: Option<String>,
    /// A monitor by name.
    #[serde(default)]
    pub monitor: Option<String>,
    /// Of a monitor: the quantity.
    #[serde(default)]
    pub quantity: Option<String>,
    /// Of a monitor: the phase.
    #[serde(default)]
    pub phase: Option<String>,
    /// Factor on the values.
    #[serde(default = "one")]
    pub scale: f64,
    /// Label of the vertical axis (with its unit).
    #[serde(default)]
    pub y_label: Option<String>,
}

/// A metric against a numeric axis of the grid: one line for every combination of the
/// named variant and the other axes, and optionally where each line first crosses a
/// threshold (a first-loss speed).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// File stem of the PNG.
    pub name: String,
    /// The metric (by name) on the vertical axis.
    pub metric: String,
    /// The grid axis on the horizontal one; its values must be numbers (a case key's
    /// values, or `value` in each `{ name, set, value }`).
    pub axis: String,
    /// Plot title.
    #[serde(default)]
    pub title: Option<String>,
    /// Label of the horizontal axis (with its unit).
    #[serde(default)]
    pub x_label: Option<String>,
    /// Where each line first crosses a value: `{ below = 99.0 }` or `{ above = 1.0 }`.
    #[serde(default)]
    pub threshold: Option<Threshold>,
}

/// A threshold of a sweep: exactly one of `below` and `above`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Threshold {
    /// The metric falls below this.
    #[serde(default)]
    pub below: Option<f64>,
    /// The metric rises above this.
    #[serde(default)]
    pub above: Option<f64>,
}

impl Threshold {
    /// Whether `y` has crossed it (NaN never has).
    pub fn crossed(&self, y: f64) -> bool {
        match (self.below, self.above) {
            (Some(b), None) => y < b,
            (None, Some(a)) => y > a,
            _ => false,
        }
    }

    fn words(&self) -> String {
        match (self.below, self.above) {
            (Some(b), None) => format!("below {}", fmt(b)),
            (None, Some(a)) => format!("above {}", fmt(a)),
            _ => "?".into(),
        }
    }
}

/// Where a line of a sweep first crosses its threshold, going up the axis: the last axis
/// value before the first crossing (None if the first point already crosses) and the
/// first crossing (None if none). Points with a NaN value are skipped.
pub fn first_crossing(points: &[(f64, f64)], threshold: &Threshold) -> (Option<f64>, Option<f64>) {
    let mut last_ok = None;
    for &(x, y) in points.iter().filter(|p| p.1.is_finite()) {
        if threshold.crossed(y) {
            return (last_ok, Some(x));
        }
        last_ok = Some(x);
    }
    (last_ok, None)
}

/// One value of a grid axis for a variant: the axis, the part of the variant's name it
/// gave and its number (where the axis has numbers).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct AxisValue {
    /// The axis (its key in `[grid]`).
    pub axis: String,
    /// The part of the variant's name.
    pub part: String,
    /// The value as a number: a number given to a case key, or `value` of a named set.
    pub value: Option<f64>,
}

/// The lines of a sweep: for every combination of the named variant and the variant's
/// other axes (the label), the (axis value, metric) points in plan order, sorted by the
/// axis value. Variants without a number on the axis are left out.
pub fn sweep_lines(
    variants: &[PlannedVariant],
    results: &[VariantResult],
    sweep: &SweepSpec,
) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (v, r) in variants.iter().zip(results) {
        let Some(x) = v
            .axes
            .iter()
            .find(|a| a.axis == sweep.axis)
            .and_then(|a| a.value)
        else {
            continue;
        };
        let mut parts: Vec<&str> = Vec::new();
        if !v.named.is_empty() {
            parts.push(&v.named);
        }
        parts.extend(
            v.axes
                .iter()
                .filter(|a| a.axis != sweep.axis && !a.part.is_empty())
                .map(|a| a.part.as_str()),
        );
        let label = if parts.is_empty() {
            "all".to_string()
        } else {
            parts.join("_")
        };
        let y = r.metrics.get(&sweep.metric).copied().unwrap_or(f64::NAN);
        match lines.iter_mut().find(|l| l.0 == label) {
            Some(l) => l.1.push((x, y)),
            None => lines.push((label, vec![(x, y)])),
        }
    }
    for l in &mut lines {
        l.1.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    lines
}

/// Pictures of every variant.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PictureSpec {
    /// Times of the frames (s).
    pub times: Vec<f64>,
    /// `phase`, `pressure` or `speed`.
    #[serde(default = "phase_field")]
    pub field: String,
    /// The region shown, `[xmin, ymin, xmax, ymax]` (m); default the domain.
    #[serde(default)]
    pub region: Option<[f64; 4]>,
    /// Width of a frame (pixels).
    #[serde(default = "frame_width")]
    pub width: u32,
}

fn phase_field() -> String {
    "phase".into()
}

fn frame_width() -> u32 {
    900
}

/// A study input that cannot be used: the file, the variant, the key and the fix.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {place}: {message}\n  fix: {fix}")]
pub struct StudyError {
    /// The file at fault (the study, or a variant's case).
    pub file: PathBuf,
    /// Where: `variants[k] (name)`, a key, ...
    pub place: String,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub fix: String,
}

/// One planned variant.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct PlannedVariant {
    /// Name.
    pub name: String,
    /// The case file it comes from.
    pub source: PathBuf,
    /// The overrides applied to it, in order.
    pub overrides: Vec<String>,
    /// The fully resolved case file written by the plan.
    pub case_file: PathBuf,
    /// Its output folder.
    pub out: PathBuf,
    /// The command line that runs it alone.
    pub command: String,
    /// Reference values, by metric name.
    pub reference: BTreeMap<String, f64>,
    /// A line for the report.
    pub note: Option<String>,
    /// Particles (from the set-up).
    pub particles: usize,
    /// The named variant it comes from (empty for the grid alone).
    #[serde(default)]
    pub named: String,
    /// Its value of every grid axis, in key order.
    #[serde(default)]
    pub axes: Vec<AxisValue>,
}

/// A planned study.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct Plan {
    /// Name.
    pub name: String,
    /// The study file.
    pub study_file: PathBuf,
    /// The study folder.
    pub dir: PathBuf,
    /// The study as read.
    pub spec: StudySpec,
    /// Overrides given with the plan (`--set`, `--dx`), applied to every variant last.
    #[serde(default)]
    pub overrides: Vec<String>,
    /// The variants, in order.
    pub variants: Vec<PlannedVariant>,
}

/// The study folder of a study file when none is given: `out/studies/<name>` (the `name`
/// of the file, else its stem), relative to the working directory.
pub fn default_folder(study: &Path) -> Result<PathBuf, StudyError> {
    let spec = load(study)?;
    let name = spec.name.unwrap_or_else(|| {
        study
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "study".into())
    });
    Ok(PathBuf::from("out").join("studies").join(name))
}

/// File name of the plan in the study folder.
pub const PLAN_FILE: &str = "plan.json";

/// Reads a study file.
pub fn load(path: &Path) -> Result<StudySpec, StudyError> {
    let err = |place: &str, message: String, fix: &str| StudyError {
        file: path.to_path_buf(),
        place: place.to_string(),
        message,
        fix: fix.to_string(),
    };
    let text = std::fs::read_to_string(path).map_err(|e| {
        err(
            "(file)",
            format!("cannot read the study file: {e}"),
            "check the path",
        )
    })?;
    let value: toml::Value = text.parse().map_err(|e: toml::de::Error| {
        err(
            "(syntax)",
            e.to_string().trim_end().to_string(),
            "correct the TOML syntax at the place shown",
        )
    })?;
    serde_path_to_error::deserialize(value).map_err(|e| {
        err(
            &e.path().to_string(),
            e.inner().message().to_string(),
            "see docs/studies.md for the keys of a study file",
        )
    })
}

fn valid_variant_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-+.=".contains(c))
}

/// A value of a grid axis given as `{ name, set }` or `{ name, set, value }`: its name,
/// overrides and number.
fn override_set(v: &toml::Value) -> Option<(String, Vec<String>, Option<f64>)> {
    let t = v.as_table()?;
    let name = t.get("name")?.as_str()?.to_string();
    let set = t
        .get("set")?
        .as_array()?
        .iter()
        .map(|s| s.as_str().map(String::from))
        .collect::<Option<Vec<_>>>()?;
    let value = match t.get("value") {
        None => None,
        Some(x) => Some(number(x)?),
    };
    (t.len() == 2 + usize::from(value.is_some())).then_some((name, set, value))
}

/// A TOML integer or float as a number.
fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// A grid value as an override value (TOML) and as part of a variant name.
fn grid_value(v: &toml::Value) -> (String, String) {
    let text = match v {
        toml::Value::String(s) => format!("{s:?}"),
        other => other.to_string(),
    };
    let name: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    (text, name.trim_matches('_').to_string())
}

/// The last part of a dotted key, for variant names (`bodies.0.skirt_angle` → `skirt_angle`).
fn short_key(k: &str) -> &str {
    k.rsplit('.')
        .find(|p| p.parse::<usize>().is_err())
        .unwrap_or(k)
}

/// A variant before it is resolved: name, case file, overrides, references, note, the
/// named variant's name and the grid axes' values.
type Expanded = (
    String,
    PathBuf,
    Vec<String>,
    BTreeMap<String, f64>,
    Option<String>,
    String,
    Vec<AxisValue>,
);

/// The variants of `spec`, grid expanded.
fn expand(spec: &StudySpec, study_dir: &Path) -> Vec<Expanded> {
    let base = study_dir.join(&spec.base);
    let named: Vec<_> = if spec.variants.is_empty() {
        vec![(
            String::new(),
            base.clone(),
            Vec::new(),
            BTreeMap::new(),
            None,
        )]
    } else {
        spec.variants
            .iter()
            .map(|v| {
                let file = v
                    .case
                    .as_ref()
                    .map(|c| study_dir.join(c))
                    .unwrap_or_else(|| base.clone());
                (
                    v.name.clone(),
                    file,
                    v.set.clone(),
                    v.reference.clone(),
                    v.note.clone(),
                )
            })
            .collect()
    };
    // The grid's combinations, in key order, the last key fastest.
    let mut combos: Vec<(String, Vec<String>, Vec<AxisValue>)> =
        vec![(String::new(), Vec::new(), Vec::new())];
    for (key, values) in &spec.grid {
        let mut next = Vec::new();
        for (name, sets, axes) in &combos {
            for v in values {
                let (part, extra, value) = match override_set(v) {
                    Some((n, set, value)) => (n, set, value),
                    None => {
                        let (text, vname) = grid_value(v);
                        (
                            format!("{}={vname}", short_key(key)),
                            vec![format!("{key}={text}")],
                            number(v),
                        )
                    }
                };
                let n = match (name.is_empty(), part.is_empty()) {
                    (_, true) => name.clone(),
                    (true, false) => part.clone(),
                    (false, false) => format!("{name}_{part}"),
                };
                let mut s = sets.clone();
                s.extend(extra);
                let mut a = axes.clone();
                a.push(AxisValue {
                    axis: key.clone(),
                    part,
                    value,
                });
                next.push((n, s, a));
            }
        }
        combos = next;
    }
    let mut out = Vec::new();
    for (vname, file, sets, reference, note) in &named {
        for (gname, gsets, gaxes) in &combos {
            let name = match (vname.is_empty(), gname.is_empty()) {
                (true, true) => "base".to_string(),
                (true, false) => gname.clone(),
                (false, true) => vname.clone(),
                (false, false) => format!("{vname}_{gname}"),
            };
            let mut all = spec.set.clone();
            all.extend(sets.iter().cloned());
            all.extend(gsets.iter().cloned());
            out.push((
                name,
                file.clone(),
                all,
                reference.clone(),
                note.clone(),
                vname.clone(),
                gaxes.clone(),
            ));
        }
    }
    out
}

/// The overrides the study folder `dir` was planned with (its `plan.json`); none for a
/// folder without a plan.
pub fn planned_overrides(dir: &Path) -> Vec<String> {
    // Read as JSON rather than with `read_plan`, so that a plan written by another version
    // (whose study spec no longer parses) still gives its overrides.
    std::fs::read_to_string(dir.join(PLAN_FILE))
        .ok()
        .and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok())
        .and_then(|doc| serde_json::from_value(doc["overrides"].clone()).ok())
        .unwrap_or_default()
}

/// Resolves and validates every variant of the study file `study` and writes the plan into
/// the study folder `dir` (`plan.json`, `commands.txt`, `variants/<name>/case.toml`).
/// `overrides` (`KEY=VALUE`, as `oilsph run --set`) apply to every variant after the
/// study's own, so that they win over them: `resolution.dx=0.02` makes a coarse survey of
/// a study without editing it. `None` takes those the folder was planned with
/// ([`planned_overrides`]), so that a folder of a coarse survey stays one when it is run
/// again or reported; `Some(&[])` plans the study as written.
pub fn plan(study: &Path, dir: &Path, overrides: Option<&[String]>) -> anyhow::Result<Plan> {
    let overrides: Vec<String> = match overrides {
        Some(o) => o.to_vec(),
        None => planned_overrides(dir),
    };
    let overrides = overrides.as_slice();
    let spec = load(study)?;
    let study_dir = study.parent().unwrap_or(Path::new("")).to_path_buf();
    let name = spec.name.clone().unwrap_or_else(|| {
        study
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "study".into())
    });
    let bad = |place: String, message: String, fix: &str| StudyError {
        file: study.to_path_buf(),
        place,
        message,
        fix: fix.to_string(),
    };
    for (k, v) in spec.variants.iter().enumerate() {
        if !valid_variant_name(&v.name) {
            return Err(bad(
                format!("variants[{k}].name"),
                format!("\"{}\" is not a usable name", v.name),
                "use letters, digits, _, -, +, . and = only",
            )
            .into());
        }
        for r in v.reference.keys() {
            if !spec.metrics.iter().any(|m| &m.name == r) {
                return Err(bad(
                    format!("variants[{k}].reference.{r}"),
                    format!("no metric is called \"{r}\""),
                    "give references for the metrics of [[metrics]] by their name",
                )
                .into());
            }
        }
    }
    for (key, values) in &spec.grid {
        if values.is_empty() {
            return Err(bad(
                format!("grid.{key}"),
                "has no values".into(),
                "give at least one value, e.g. [0.0, 30.0]",
            )
            .into());
        }
        for (k, v) in values.iter().enumerate() {
            if v.is_table() && override_set(v).is_none() {
                return Err(bad(
                    format!("grid.{key}[{k}]"),
                    "a table value must be { name = \"...\", set = [\"KEY=VALUE\", ...] }, with an optional number value = 0.3".into(),
                    "give the value's name and its overrides",
                )
                .into());
            }
        }
    }
    for (k, o) in overrides.iter().enumerate() {
        if let Err((message, fix)) = case_file::split_override(o) {
            return Err(StudyError {
                file: study.to_path_buf(),
                place: format!("override {k} (--set {o})"),
                message,
                fix,
            }
            .into());
        }
    }
    check_metrics(&spec, study)?;
    check_sweeps(&spec, study)?;
    let mut expanded = expand(&spec, &study_dir);
    for e in &mut expanded {
        e.2.extend(overrides.iter().cloned());
    }
    let mut seen: Vec<&str> = Vec::new();
    for (n, ..) in &expanded {
        if seen.contains(&n.as_str()) {
            return Err(bad(
                "variants".into(),
                format!("two variants are called \"{n}\""),
                "give every variant its own name",
            )
            .into());
        }
        seen.push(n);
    }
    std::fs::create_dir_all(dir).with_context(|| dir.display().to_string())?;
    let mut variants = Vec::new();
    for (k, (vname, file, overrides, reference, note, named, axes)) in expanded.iter().enumerate() {
        let place = format!("variant {k} ({vname})");
        let mut loaded = case_file::load(file, overrides).map_err(|e| StudyError {
            file: study.to_path_buf(),
            place: place.clone(),
            message: e.to_string(),
            fix: "correct the variant's overrides or its case file".into(),
        })?;
        // The variant runs under its own name: validated with it, as its case file will be.
        loaded.spec.name = Some(vname.clone());
        let sim = loaded.simulation().map_err(|e| StudyError {
            file: study.to_path_buf(),
            place: place.clone(),
            message: e.to_string(),
            fix: "correct the variant's overrides or its case file".into(),
        })?;
        metric_columns(&spec, &sim).map_err(|m| StudyError {
            file: study.to_path_buf(),
            place: place.clone(),
            message: m,
            fix: "name a monitor and quantity the variant's case has (see [[monitors]])".into(),
        })?;
        let mut resolved = loaded.spec.clone();
        resolved.name = Some(vname.clone());
        let case_dir = dir.join("variants").join(vname);
        std::fs::create_dir_all(&case_dir).with_context(|| case_dir.display().to_string())?;
        let case_file = case_dir.join("case.toml");
        let text = format!(
            "# Variant {vname} of the study {name}: {} with {}\n{}",
            file.display(),
            if overrides.is_empty() {
                "no overrides".to_string()
            } else {
                overrides.join(" ")
            },
            toml::to_string(&resolved).context("writing the resolved case")?
        );
        write_atomic(&case_file, text.as_bytes())
            .with_context(|| case_file.display().to_string())?;
        let out = dir.join("runs").join(vname);
        let command = format!(
            "oilsph run {} --out {} --quiet",
            case_file.display(),
            out.display()
        );
        variants.push(PlannedVariant {
            name: vname.clone(),
            source: file.clone(),
            overrides: overrides.clone(),
            case_file,
            out,
            command,
            reference: reference.clone(),
            note: note.clone(),
            particles: sim.particles.len(),
            named: named.clone(),
            axes: axes.clone(),
        });
    }
    let plan = Plan {
        name,
        study_file: study.to_path_buf(),
        dir: dir.to_path_buf(),
        spec,
        overrides: overrides.to_vec(),
        variants,
    };
    let json = serde_json::to_string_pretty(&plan)?;
    write_atomic(&dir.join(PLAN_FILE), json.as_bytes())?;
    let commands: String = plan
        .variants
        .iter()
        .map(|v| format!("{}\n", v.command))
        .collect();
    write_atomic(&dir.join("commands.txt"), commands.as_bytes())?;
    Ok(plan)
}

fn check_sweeps(spec: &StudySpec, study: &Path) -> Result<(), StudyError> {
    let bad = |place: String, message: String, fix: &str| StudyError {
        file: study.to_path_buf(),
        place,
        message,
        fix: fix.to_string(),
    };
    for (k, w) in spec.sweeps.iter().enumerate() {
        let f = |key: &str| format!("sweeps[{k}].{key}");
        if !spec.metrics.iter().any(|m| m.name == w.metric) {
            return Err(bad(
                f("metric"),
                format!("no metric is called \"{}\"", w.metric),
                "name a metric of [[metrics]]",
            ));
        }
        let Some(values) = spec.grid.get(&w.axis) else {
            return Err(bad(
                f("axis"),
                format!("the grid has no axis \"{}\"", w.axis),
                "name a key of [grid]",
            ));
        };
        for (j, v) in values.iter().enumerate() {
            let has_number = match override_set(v) {
                Some((_, _, value)) => value.is_some(),
                None => number(v).is_some(),
            };
            if !has_number {
                return Err(bad(
                    format!("grid.{}[{j}]", w.axis),
                    format!("has no number for sweeps[{k}] to plot it against",),
                    "give the axis numbers, or each { name, set } a value = 0.3",
                ));
            }
        }
        if let Some(t) = &w.threshold {
            let ok = match (t.below, t.above) {
                (Some(b), None) => b.is_finite(),
                (None, Some(a)) => a.is_finite(),
                _ => false,
            };
            if !ok {
                return Err(bad(
                    f("threshold"),
                    "needs exactly one finite value, below or above".into(),
                    "give threshold = { below = 99.0 } or { above = 1.0 }",
                ));
            }
        }
    }
    Ok(())
}

fn check_metrics(spec: &StudySpec, study: &Path) -> Result<(), StudyError> {
    let bad = |place: String, message: String, fix: &str| StudyError {
        file: study.to_path_buf(),
        place,
        message,
        fix: fix.to_string(),
    };
    let mut names: Vec<&str> = Vec::new();
    for (k, m) in spec.metrics.iter().enumerate() {
        let f = |key: &str| format!("metrics[{k}].{key}");
        if names.contains(&m.name.as_str()) {
            return Err(bad(
                f("name"),
                format!("the name \"{}\" is used twice", m.name),
                "give every metric its own name",
            ));
        }
        names.push(&m.name);
        if m.column.is_some() == m.monitor.is_some() {
            return Err(bad(
                f("column"),
                "give either column or monitor".into(),
                "name a column of the table, or a monitor with quantity and phase",
            ));
        }
        let reduce = m.reduce.unwrap_or(if m.at.is_some() {
            Reduce::At
        } else {
            Reduce::Final
        });
        if reduce == Reduce::At && !m.at.is_some_and(f64::is_finite) {
            return Err(bad(
                f("at"),
                "is missing: reduce = \"at\" needs a time".into(),
                "give at = 10.0 (s)",
            ));
        }
        if !m.scale.is_finite() {
            return Err(bad(f("scale"), "must be finite".into(), "use 1 or 100"));
        }
    }
    Ok(())
}

/// The column of `sim`'s case that a metric or curve names.
fn column_of(
    column: &Option<String>,
    monitor: &Option<String>,
    quantity: &Option<String>,
    phase: &Option<String>,
    sim: &Simulation,
) -> Result<String, String> {
    if let Some(c) = column {
        return Ok(c.clone());
    }
    let Some(name) = monitor else {
        return Err("neither column nor monitor is given".into());
    };
    let m = sim
        .case
        .monitors
        .iter()
        .find(|m| m.name() == name)
        .ok_or_else(|| format!("the case has no monitor \"{name}\""))?;
    let phases: Vec<String> = sim.params().phases.iter().map(|p| p.name.clone()).collect();
    let phase = phase
        .clone()
        .or_else(|| phases.get(1).cloned())
        .unwrap_or_default();
    let q = quantity.clone().unwrap_or_else(|| match m {
        Monitor::Line { .. } => "past".into(),
        Monitor::Zone { .. } => "share".into(),
        Monitor::Slick { .. } => "surface_share".into(),
        Monitor::Mode { .. } => "amplitude".into(),
    });
    let cols = m.columns(&phases);
    let want = match m {
        Monitor::Line { x, .. } => format!("{phase}_{q}_x={x:.3}"),
        Monitor::Zone { name, .. } | Monitor::Slick { name, .. } | Monitor::Mode { name, .. } => {
            format!("{name}_{phase}_{q}")
        }
    };
    if cols.contains(&want) {
        Ok(want)
    } else {
        Err(format!(
            "monitor \"{name}\" has no column {want}; its columns are {}",
            cols.join(", ")
        ))
    }
}

fn metric_columns(spec: &StudySpec, sim: &Simulation) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    for m in &spec.metrics {
        out.push(column_of(
            &m.column,
            &m.monitor,
            &m.quantity,
            &m.phase,
            sim,
        )?);
    }
    for c in &spec.plots {
        out.push(column_of(
            &c.column,
            &c.monitor,
            &c.quantity,
            &c.phase,
            sim,
        )?);
    }
    Ok(out)
}

/// Reads the plan of the study folder `dir`.
pub fn read_plan(dir: &Path) -> anyhow::Result<Plan> {
    let path = dir.join(PLAN_FILE);
    let text = std::fs::read_to_string(&path).with_context(|| {
        format!(
            "{}: no plan (run `oilsph study plan` first)",
            path.display()
        )
    })?;
    serde_json::from_str(&text).with_context(|| path.display().to_string())
}

/// Where a variant stands.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum VariantState {
    /// Not run yet.
    Pending,
    /// Stopped (interrupted, or killed) with a checkpoint: resumed by the next run.
    Interrupted,
    /// Ran to the end.
    Completed,
    /// Went unstable (the message).
    Unstable(String),
    /// Could not run (the message).
    Failed(String),
    /// Its folder holds a run of another case (the study, its case files or the overrides
    /// changed since): what differs. The next run starts it again.
    OtherCase(String),
}

impl VariantState {
    /// A word for tables.
    pub fn word(&self) -> &'static str {
        match self {
            VariantState::Pending => "not run",
            VariantState::Interrupted => "interrupted",
            VariantState::Completed => "completed",
            VariantState::Unstable(_) => "unstable",
            VariantState::Failed(_) => "failed",
            VariantState::OtherCase(_) => "run of another case",
        }
    }

    /// What went wrong, or what differs (empty for the other states).
    pub fn message(&self) -> &str {
        match self {
            VariantState::Unstable(m) | VariantState::Failed(m) | VariantState::OtherCase(m) => m,
            _ => "",
        }
    }
}

fn read_run_json(out: &Path) -> Option<serde_json::Value> {
    let text = std::fs::read_to_string(out.join("run.json")).ok()?;
    serde_json::from_str(&text).ok()
}

/// The state of variant `v` from its output folder, for the case it was planned with.
pub fn state_of(v: &PlannedVariant) -> VariantState {
    if let Ok(msg) = std::fs::read_to_string(v.out.join("error.txt")) {
        return VariantState::Failed(msg.trim().to_string());
    }
    let Some(doc) = read_run_json(&v.out) else {
        return VariantState::Pending;
    };
    // A run of another case (the plan changed) does not count.
    let Some(spec) = case_file::load(&v.case_file, &[])
        .ok()
        .and_then(|c| serde_json::to_value(&c.spec).ok())
    else {
        return VariantState::Pending;
    };
    if doc["case"] != spec {
        return VariantState::OtherCase(case_differences(&doc["case"], &spec));
    }
    match doc["status"].as_str() {
        Some("completed") => VariantState::Completed,
        Some("unstable") => VariantState::Unstable(doc["message"].as_str().unwrap_or("").into()),
        Some(_) if v.out.join(oilsph_io::output::CHECKPOINT_FILE).exists() => {
            VariantState::Interrupted
        }
        _ => VariantState::Pending,
    }
}

/// The keys in which the case of a run (`ran`, as `run.json` records it) differs from the
/// planned one, the first few with both values: `resolution.dx = 0.02 in the run, 0.01 in
/// the plan`.
fn case_differences(ran: &serde_json::Value, planned: &serde_json::Value) -> String {
    fn walk(
        path: &str,
        a: &serde_json::Value,
        b: &serde_json::Value,
        out: &mut Vec<(String, String, String)>,
    ) {
        use serde_json::Value;
        let key = |k: &str| {
            if path.is_empty() {
                k.to_string()
            } else {
                format!("{path}.{k}")
            }
        };
        match (a, b) {
            (Value::Object(x), Value::Object(y)) => {
                let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
                keys.sort();
                keys.dedup();
                for k in keys {
                    let null = Value::Null;
                    walk(
                        &key(k),
                        x.get(k).unwrap_or(&null),
                        y.get(k).unwrap_or(&null),
                        out,
                    );
                }
            }
            (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
                for (k, (p, q)) in x.iter().zip(y).enumerate() {
                    walk(&key(&k.to_string()), p, q, out);
                }
            }
            _ if a != b => {
                let show = |v: &Value| match v {
                    Value::Null => "absent".to_string(),
                    v => v.to_string(),
                };
                out.push((path.to_string(), show(a), show(b)));
            }
            _ => {}
        }
    }
    const SHOWN: usize = 3;
    let mut diffs = Vec::new();
    walk("", ran, planned, &mut diffs);
    let mut text: Vec<String> = diffs
        .iter()
        .take(SHOWN)
        .map(|(k, a, b)| format!("{k} = {a} in the run, {b} in the plan"))
        .collect();
    if diffs.len() > SHOWN {
        text.push(format!("{} more", diffs.len() - SHOWN));
    }
    if text.is_empty() {
        text.push("the case".into());
    }
    text.join("; ")
}

/// Progress of a whole study.
pub trait StudyProgress: Sync {
    /// Variant `name` starts (or resumes), with `particles` particles, towards `end` (s).
    fn started(&self, name: &str, end: f64);
    /// Variant `name` is at `t` (s).
    fn update(&self, name: &str, t: f64, rate: f64);
    /// Variant `name` ended in `state`.
    fn finished(&self, name: &str, state: &VariantState);
}

/// Options of [`run`].
pub struct StudyRunOptions<'a> {
    /// Variants run at once.
    pub jobs: usize,
    /// Threads in all (shared by the jobs).
    pub threads: usize,
    /// Set to stop every running variant with a checkpoint.
    pub interrupt: Option<&'a AtomicBool>,
    /// Progress of the study.
    pub progress: Option<&'a dyn StudyProgress>,
    /// Name patterns (`*` for any run of characters) of the variants to run; empty for all.
    pub only: &'a [String],
}

/// Whether `name` matches `pattern`, where `*` stands for any run of characters.
pub fn matches(pattern: &str, name: &str) -> bool {
    let parts: Vec<&str> = pattern.split('*').collect();
    if parts.len() == 1 {
        return pattern == name;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !name.starts_with(first) || name.len() < first.len() + last.len() {
        return false;
    }
    let mut rest = &name[first.len()..];
    for p in &parts[1..parts.len() - 1] {
        match rest.find(p) {
            Some(i) => rest = &rest[i + p.len()..],
            None => return false,
        }
    }
    rest.ends_with(last)
}

/// The indices of the variants of `plan` selected by `only` (all for none); an error names
/// a pattern that matches no variant.
pub fn select(plan: &Plan, only: &[String]) -> Result<Vec<usize>, StudyError> {
    if only.is_empty() {
        return Ok((0..plan.variants.len()).collect());
    }
    for p in only {
        if !plan.variants.iter().any(|v| matches(p, &v.name)) {
            return Err(StudyError {
                file: plan.study_file.clone(),
                place: "--only".into(),
                message: format!("no variant of study {} is named like `{p}`", plan.name),
                fix: "give names from `oilsph study plan`, with * for any characters".into(),
            });
        }
    }
    Ok((0..plan.variants.len())
        .filter(|&k| only.iter().any(|p| matches(p, &plan.variants[k].name)))
        .collect())
}

struct JobProgress<'a> {
    name: &'a str,
    sink: Option<&'a dyn StudyProgress>,
}

impl Progress for JobProgress<'_> {
    fn start(&mut self, _t0: f64, end: f64) {
        if let Some(s) = self.sink {
            s.started(self.name, end);
        }
    }
    fn update(&mut self, t: f64, _steps: u64, rate: f64) {
        if let Some(s) = self.sink {
            s.update(self.name, t, rate);
        }
    }
}

/// Runs one variant into its folder (resuming it if it was interrupted).
fn run_variant(
    v: &PlannedVariant,
    interrupt: Option<&AtomicBool>,
    sink: Option<&dyn StudyProgress>,
) -> VariantState {
    let state = state_of(v);
    if state == VariantState::Completed {
        return state;
    }
    let resume = state == VariantState::Interrupted;
    let _ = std::fs::remove_file(v.out.join("error.txt"));
    let result = (|| -> anyhow::Result<VariantState> {
        let case: LoadedCase = case_file::load(&v.case_file, &[])?;
        let mut progress = JobProgress {
            name: &v.name,
            sink,
        };
        let opts = RunOptions {
            resume,
            interrupt,
            progress: Some(&mut progress),
            echo: false,
            checkpoint_every: Some(600.0),
            // The variant's folder is the study's: a changed or failed variant starts again.
            overwrite: true,
        };
        let summary = execute(&case, &v.out, opts)?;
        Ok(match summary.status {
            Status::Completed => VariantState::Completed,
            Status::Unstable(m) => VariantState::Unstable(m),
            Status::Interrupted => VariantState::Interrupted,
        })
    })();
    let result = match result {
        Ok(s) => s,
        Err(e) => {
            let msg = format!("{e:#}");
            let _ = std::fs::create_dir_all(&v.out);
            let _ = write_atomic(&v.out.join("error.txt"), msg.as_bytes());
            VariantState::Failed(msg)
        }
    };
    if let Some(s) = sink {
        s.finished(&v.name, &result);
    }
    result
}

/// Runs the one variant of `plan` named `name` with `threads` threads (resuming it if it
/// was interrupted; nothing if it has completed) and returns its state: what an executor
/// other than [`run`] (a Ray task, a batch job) calls for each variant. A variant's files
/// are the same whichever executor ran it.
pub fn run_one(
    plan: &Plan,
    name: &str,
    threads: usize,
    interrupt: Option<&AtomicBool>,
) -> anyhow::Result<VariantState> {
    let v = plan
        .variants
        .iter()
        .find(|v| v.name == name)
        .ok_or_else(|| StudyError {
            file: plan.study_file.clone(),
            place: "variant".into(),
            message: format!("no variant of study {} is named `{name}`", plan.name),
            fix: "give a name from `oilsph study plan`".into(),
        })?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .context("setting up the threads of a study job")?;
    Ok(pool.install(|| run_variant(v, interrupt, None)))
}

/// Runs every selected variant of `plan` (see [`StudyRunOptions::only`]) that has not
/// finished, `opts.jobs` at a time, and returns each variant's state, in plan order.
pub fn run(plan: &Plan, opts: &StudyRunOptions<'_>) -> anyhow::Result<Vec<VariantState>> {
    let chosen = select(plan, opts.only)?;
    let jobs = opts.jobs.max(1).min(chosen.len().max(1));
    let per_job = (opts.threads / jobs).max(1);
    let next = Mutex::new(0usize);
    let states: Mutex<Vec<Option<VariantState>>> = Mutex::new(vec![None; plan.variants.len()]);
    std::thread::scope(|scope| -> anyhow::Result<()> {
        let mut handles = Vec::new();
        for _ in 0..jobs {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(per_job)
                .build()
                .context("setting up the threads of a study job")?;
            let (next, states, chosen) = (&next, &states, &chosen);
            handles.push(scope.spawn(move || loop {
                if opts.interrupt.is_some_and(|f| f.load(Ordering::SeqCst)) {
                    break;
                }
                let k = {
                    let mut n = next.lock().expect("the queue is intact");
                    let k = *n;
                    *n += 1;
                    k
                };
                let Some(&k) = chosen.get(k) else {
                    break;
                };
                let v = &plan.variants[k];
                let state = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    pool.install(|| run_variant(v, opts.interrupt, opts.progress))
                }))
                .unwrap_or_else(|_| {
                    let msg = "the run panicked (a bug: please report it)".to_string();
                    let _ = write_atomic(&v.out.join("error.txt"), msg.as_bytes());
                    VariantState::Failed(msg)
                });
                states.lock().expect("the states are intact")[k] = Some(state);
            }));
        }
        for h in handles {
            let _ = h.join();
        }
        Ok(())
    })?;
    let states = states.into_inner().expect("the states are intact");
    Ok(plan
        .variants
        .iter()
        .zip(states)
        .map(|(v, s)| s.unwrap_or_else(|| state_of(v)))
        .collect())
}

/// One variant's row of the report.
#[derive(Clone, Debug, Serialize)]
pub struct VariantResult {
    /// Name.
    pub name: String,
    /// State.
    pub state: VariantState,
    /// Metric values by metric name (NaN where not available).
    pub metrics: BTreeMap<String, f64>,
    /// Reference values by metric name.
    pub reference: BTreeMap<String, f64>,
    /// Wall time of the run (s), from `run.json`.
    pub wall_seconds: Option<f64>,
    /// Particles.
    pub particles: usize,
    /// Time steps.
    pub steps: Option<u64>,
    /// Thin-plate corrections (see `oilsph_core::bodies`).
    pub thin_corrections: u64,
    /// Fluid particles that left the domain and were taken out of the run (`run.json`'s
    /// `removed`).
    pub removed: u64,
}

fn table_path(v: &PlannedVariant, file: &Option<String>) -> PathBuf {
    v.out
        .join(file.as_deref().unwrap_or(oilsph_io::output::MONITORS_FILE))
}

/// The (t, value) curve of `column` in `file` of variant `v`, scaled.
fn curve_of(
    v: &PlannedVariant,
    file: &Option<String>,
    column: &str,
    scale: f64,
) -> anyhow::Result<Vec<(f64, f64)>> {
    let table = read_table(&table_path(v, file))?;
    Ok(table
        .curve("t", column)?
        .into_iter()
        .map(|(t, y)| (t, y * scale))
        .collect())
}

/// Reduces a curve as a metric asks.
pub fn reduce(curve: &[(f64, f64)], m: &MetricSpec) -> f64 {
    let how = m.reduce.unwrap_or(if m.at.is_some() {
        Reduce::At
    } else {
        Reduce::Final
    });
    let (from, to) = (
        m.from.unwrap_or(f64::NEG_INFINITY),
        m.to.unwrap_or(f64::INFINITY),
    );
    let window = || {
        curve
            .iter()
            .filter(move |(t, y)| *t >= from && *t <= to && y.is_finite())
    };
    match how {
        Reduce::Final => curve.last().map_or(f64::NAN, |p| p.1),
        Reduce::At => {
            let t = m.at.unwrap_or(f64::NAN);
            match curve.windows(2).find(|w| w[0].0 <= t && t <= w[1].0) {
                Some(w) if w[1].0 > w[0].0 => {
                    w[0].1 + (w[1].1 - w[0].1) * (t - w[0].0) / (w[1].0 - w[0].0)
                }
                Some(w) => w[1].1,
                None => f64::NAN,
            }
        }
        Reduce::Max => window().map(|p| p.1).fold(f64::NAN, f64::max),
        Reduce::Min => window().map(|p| p.1).fold(f64::NAN, f64::min),
        Reduce::MaxAbs => window().map(|p| p.1).fold(f64::NAN, |a, b| {
            if a.is_nan() || b.abs() > a.abs() {
                b
            } else {
                a
            }
        }),
        Reduce::Mean => {
            let pts: Vec<(f64, f64)> = window().copied().collect();
            let span = pts.last().map_or(0.0, |l| l.0) - pts.first().map_or(0.0, |f| f.0);
            if pts.len() < 2 || span <= 0.0 {
                return pts.first().map_or(f64::NAN, |p| p.1);
            }
            pts.windows(2)
                .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
                .sum::<f64>()
                / span
        }
    }
}

/// The results of every variant of `plan` from their output folders.
pub fn results(plan: &Plan) -> Vec<VariantResult> {
    plan.variants
        .iter()
        .map(|v| {
            let state = state_of(v);
            let sim = case_file::load(&v.case_file, &[])
                .ok()
                .and_then(|c| c.simulation().ok());
            let mut metrics = BTreeMap::new();
            for m in &plan.spec.metrics {
                let value = sim
                    .as_ref()
                    .and_then(|s| column_of(&m.column, &m.monitor, &m.quantity, &m.phase, s).ok())
                    .and_then(|c| curve_of(v, &m.file, &c, m.scale).ok())
                    .map(|curve| reduce(&curve, m))
                    .unwrap_or(f64::NAN);
                let value = if state == VariantState::Completed {
                    value
                } else {
                    f64::NAN
                };
                metrics.insert(m.name.clone(), value);
            }
            let doc = read_run_json(&v.out);
            let thin_corrections = doc
                .as_ref()
                .and_then(|d| d["thin_plates"].as_array().cloned())
                .map(|a| a.iter().filter_map(|t| t["corrections"].as_u64()).sum())
                .unwrap_or(0);
            VariantResult {
                name: v.name.clone(),
                state,
                metrics,
                reference: v.reference.clone(),
                wall_seconds: doc
                    .as_ref()
                    .and_then(|d| d["timings"]["wall_seconds"].as_f64()),
                particles: v.particles,
                steps: doc.as_ref().and_then(|d| d["steps_total"].as_u64()),
                thin_corrections,
                removed: doc
                    .as_ref()
                    .and_then(|d| d["removed"]["count"].as_u64())
                    .unwrap_or(0),
            }
        })
        .collect()
}

fn fmt(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else if v.abs() >= 100.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.3}")
    }
}

/// Writes `summary.csv`, `metrics.json` and `report.md` (with its plots and pictures) into
/// the study folder; returns the report's path.
pub fn report(plan: &Plan, pictures: bool) -> anyhow::Result<PathBuf> {
    let dir = &plan.dir;
    let res = results(plan);
    let spec = &plan.spec;
    // summary.csv: results only (no timings), so that it is the same for any --jobs.
    let mut csv = String::from("variant,status");
    for m in &spec.metrics {
        csv.push_str(&format!(",{},{}_reference", m.name, m.name));
    }
    csv.push('\n');
    for r in &res {
        csv.push_str(&format!("{},{}", r.name, r.state.word()));
        for m in &spec.metrics {
            let v = r.metrics.get(&m.name).copied().unwrap_or(f64::NAN);
            let refv = r.reference.get(&m.name).copied().unwrap_or(f64::NAN);
            csv.push_str(&format!(",{v},{refv}"));
        }
        csv.push('\n');
    }
    write_atomic(&dir.join("summary.csv"), csv.as_bytes())?;
    let json = serde_json::json!({
        "study": plan.name,
        "description": spec.description,
        "reference_source": spec.reference_source,
        "overrides": plan.overrides,
        "metrics": spec.metrics,
        "variants": res,
    });
    write_atomic(
        &dir.join("metrics.json"),
        serde_json::to_string_pretty(&json)?.as_bytes(),
    )?;

    let mut md = format!("# Study `{}`\n\n", plan.name);
    if let Some(d) = &spec.description {
        md.push_str(&format!("{}\n\n", d.trim()));
    }
    md.push_str(&format!(
        "Study file `{}`, {} variants; each runs alone with the command in `commands.txt`.\n\n",
        plan.study_file.display(),
        plan.variants.len()
    ));
    if !plan.overrides.is_empty() {
        let list: Vec<String> = plan.overrides.iter().map(|o| format!("`{o}`")).collect();
        md.push_str(&format!(
            "Planned with {} on every variant, after the study's own overrides: these results \
             are of that variant of the study, not of the study file as it stands.\n\n",
            list.join(", ")
        ));
    }
    md.push_str("| variant | status |");
    for m in &spec.metrics {
        let label = m.label.clone().unwrap_or_else(|| m.name.clone());
        let unit = if m.unit.is_empty() {
            String::new()
        } else {
            format!(" ({})", m.unit)
        };
        md.push_str(&format!(" {label}{unit} | reference |"));
    }
    md.push_str("\n|---|---|");
    for _ in &spec.metrics {
        md.push_str("---|---|");
    }
    md.push('\n');
    for r in &res {
        md.push_str(&format!("| {} | {} |", r.name, r.state.word()));
        for m in &spec.metrics {
            let v = r.metrics.get(&m.name).copied().unwrap_or(f64::NAN);
            let refv = r.reference.get(&m.name).copied().unwrap_or(f64::NAN);
            md.push_str(&format!(" {} | {} |", fmt(v), fmt(refv)));
        }
        md.push('\n');
    }
    if let Some(src) = &spec.reference_source {
        md.push_str(&format!("\nReference values: {src}.\n"));
    }
    let trouble: Vec<&VariantResult> = res
        .iter()
        .filter(|r| r.state != VariantState::Completed)
        .collect();
    if !trouble.is_empty() {
        md.push_str("\n**Not completed:**\n\n");
        for r in &trouble {
            let why = match r.state.message() {
                "" => String::new(),
                m => format!(": {m}"),
            };
            md.push_str(&format!("- `{}`: {}{why}\n", r.name, r.state.word()));
        }
        if trouble
            .iter()
            .any(|r| matches!(r.state, VariantState::OtherCase(_)))
        {
            md.push_str(
                "\nA run of another case does not count: its folder holds a run of the variant \
                 as it was planned before (another study file, case file or `--set`/`--dx`). \
                 Plan the folder as those runs were made to report them, or run the study \
                 again to replace them.\n",
            );
        }
    }
    let notes: Vec<(&str, &str)> = plan
        .variants
        .iter()
        .filter_map(|v| v.note.as_deref().map(|n| (v.name.as_str(), n)))
        .collect();
    if !notes.is_empty() {
        md.push_str("\n**Variants:**\n\n");
        for (n, note) in notes {
            md.push_str(&format!("- `{n}`: {note}\n"));
        }
    }
    // Plots.
    for c in &spec.plots {
        let mut series = Vec::new();
        for v in &plan.variants {
            let Some(sim) = case_file::load(&v.case_file, &[])
                .ok()
                .and_then(|c| c.simulation().ok())
            else {
                continue;
            };
            let Ok(col) = column_of(&c.column, &c.monitor, &c.quantity, &c.phase, &sim) else {
                continue;
            };
            if let Ok(pts) = curve_of(v, &c.file, &col, c.scale) {
                series.push(Series::line(v.name.clone(), pts));
            }
        }
        if series.is_empty() {
            continue;
        }
        let plot = PlotSpec {
            title: c.title.clone().unwrap_or_else(|| c.name.clone()),
            x_label: "t (s)".into(),
            y_label: c.y_label.clone().unwrap_or_else(|| c.name.clone()),
            series,
        };
        let file = format!("{}.png", c.name);
        if write_png(&dir.join(&file), &plot).is_ok() {
            md.push_str(&format!(
                "\n## {}\n\n![{}]({file})\n",
                plot.title, plot.title
            ));
        }
    }
    // Sweeps: a metric against an axis, with the first crossing of a threshold.
    for w in &spec.sweeps {
        let lines = sweep_lines(&plan.variants, &res, w);
        if lines.is_empty() {
            continue;
        }
        let metric = spec.metrics.iter().find(|m| m.name == w.metric);
        let y_label = metric.map_or(w.metric.clone(), |m| {
            let label = m.label.clone().unwrap_or_else(|| m.name.clone());
            if m.unit.is_empty() {
                label
            } else {
                format!("{label} ({})", m.unit)
            }
        });
        let title = w
            .title
            .clone()
            .unwrap_or_else(|| format!("{} against {}", w.metric, w.axis));
        let plot = PlotSpec {
            title: title.clone(),
            x_label: w.x_label.clone().unwrap_or_else(|| w.axis.clone()),
            y_label,
            series: lines
                .iter()
                .map(|(label, pts)| {
                    Series::line_markers(
                        label.clone(),
                        pts.iter().copied().filter(|p| p.1.is_finite()).collect(),
                    )
                })
                .collect(),
        };
        md.push_str(&format!("\n## {title}\n\n"));
        let file = format!("{}.png", w.name);
        if write_png(&dir.join(&file), &plot).is_ok() {
            md.push_str(&format!("![{title}]({file})\n"));
        }
        if let Some(t) = &w.threshold {
            md.push_str(&format!(
                "\nWhere `{}` first goes {} along `{}`:\n\n| line | last value not crossed | first value crossed |\n|---|---|---|\n",
                w.metric,
                t.words(),
                w.axis
            ));
            for (label, pts) in &lines {
                let (ok, cross) = first_crossing(pts, t);
                md.push_str(&format!(
                    "| {label} | {} | {} |\n",
                    ok.map_or("–".into(), fmt),
                    cross.map_or("none".into(), fmt)
                ));
            }
        }
    }
    // Pictures.
    if let (true, Some(p)) = (pictures, &spec.pictures) {
        let field = Field::parse(&p.field)
            .ok_or_else(|| anyhow!("pictures.field: unknown field {}", p.field))?;
        md.push_str("\n## Pictures\n\n");
        for v in &plan.variants {
            if state_of(v) != VariantState::Completed {
                continue;
            }
            let frames_dir = dir.join("frames").join(&v.name);
            let opts = RenderOptions {
                times: p.times.clone(),
                field,
                width: p.width,
                gif_every: None,
                region: p.region.map(|r| ([r[0], r[1]], [r[2], r[3]])),
                frames_dir: Some(frames_dir),
            };
            match render_run(&v.out, &opts) {
                Ok(files) => {
                    md.push_str(&format!("**{}**\n\n", v.name));
                    for f in files {
                        let rel = f.strip_prefix(dir).unwrap_or(&f);
                        md.push_str(&format!(
                            "![{} {}]({})\n",
                            v.name,
                            rel.display(),
                            rel.display()
                        ));
                    }
                    md.push('\n');
                }
                Err(e) => md.push_str(&format!("`{}`: no pictures ({e})\n\n", v.name)),
            }
        }
    }
    // Timings.
    md.push_str("\n## Runs\n\n| variant | particles | steps | wall time (s) | thin-plate corrections | fluid particles removed |\n|---|---|---|---|---|---|\n");
    for r in &res {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            r.name,
            r.particles,
            r.steps.map_or("–".into(), |s| s.to_string()),
            r.wall_seconds.map_or("–".into(), |w| format!("{w:.0}")),
            r.thin_corrections,
            r.removed
        ));
    }
    let total: f64 = res.iter().filter_map(|r| r.wall_seconds).sum();
    md.push_str(&format!(
        "\nSum of the variants' wall times: {total:.0} s.\n"
    ));
    let path = dir.join("report.md");
    write_atomic(&path, md.as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod sweep_tests {
    use super::*;

    fn variant(named: &str, axes: &[(&str, &str, Option<f64>)]) -> PlannedVariant {
        PlannedVariant {
            name: String::new(),
            source: PathBuf::new(),
            overrides: Vec::new(),
            case_file: PathBuf::new(),
            out: PathBuf::new(),
            command: String::new(),
            reference: BTreeMap::new(),
            note: None,
            particles: 0,
            named: named.into(),
            axes: axes
                .iter()
                .map(|&(axis, part, value)| AxisValue {
                    axis: axis.into(),
                    part: part.into(),
                    value,
                })
                .collect(),
        }
    }

    fn result(held: f64) -> VariantResult {
        VariantResult {
            name: String::new(),
            state: VariantState::Completed,
            metrics: BTreeMap::from([("held".to_string(), held)]),
            reference: BTreeMap::new(),
            wall_seconds: None,
            particles: 0,
            steps: None,
            thin_corrections: 0,
            removed: 0,
        }
    }

    #[test]
    fn lines_group_by_the_other_axes_and_sort_by_the_swept_one() {
        // Two drafts x three speeds, the speeds out of order in the plan.
        let mut vs = Vec::new();
        let mut rs = Vec::new();
        for (d, held) in [
            ("D0.3", [100.0, 97.0, 100.0]),
            ("D0.6", [100.0, 100.0, 100.0]),
        ] {
            for (k, (u, part)) in [(0.2, "U0.2"), (0.4, "U0.4"), (0.3, "U0.3")]
                .iter()
                .enumerate()
            {
                vs.push(variant(
                    "",
                    &[("draft", d, None), ("speed", part, Some(*u))],
                ));
                rs.push(result(held[k]));
            }
        }
        let sweep = SweepSpec {
            name: "first_loss".into(),
            metric: "held".into(),
            axis: "speed".into(),
            title: None,
            x_label: None,
            threshold: Some(Threshold {
                below: Some(99.0),
                above: None,
            }),
        };
        let lines = sweep_lines(&vs, &rs, &sweep);
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].0, "D0.3");
        assert_eq!(lines[0].1, vec![(0.2, 100.0), (0.3, 100.0), (0.4, 97.0)]);
        let t = sweep.threshold.unwrap();
        assert_eq!(first_crossing(&lines[0].1, &t), (Some(0.3), Some(0.4)));
        assert_eq!(first_crossing(&lines[1].1, &t), (Some(0.4), None));
        // Crossed at the first point; a NaN (a variant that did not complete) is skipped.
        assert_eq!(first_crossing(&[(0.2, 50.0)], &t), (None, Some(0.2)));
        assert_eq!(
            first_crossing(&[(0.2, 100.0), (0.3, f64::NAN), (0.4, 98.0)], &t),
            (Some(0.2), Some(0.4))
        );
        let above = Threshold {
            below: None,
            above: Some(1.0),
        };
        assert_eq!(
            first_crossing(&[(0.2, 0.5), (0.3, 1.5)], &above),
            (Some(0.2), Some(0.3))
        );
    }

    #[test]
    fn a_sweep_needs_a_metric_an_axis_and_numbers_on_it() {
        let spec = |sweep: &str| -> StudySpec {
            toml::from_str(&format!(
                "base = \"c.toml\"\n[grid]\nspeed = [{{ name = \"a\", value = 0.2, set = [] }}, {{ name = \"b\", set = [] }}]\nangle = [0.0, 30.0]\n[[metrics]]\nname = \"held\"\ncolumn = \"x\"\n[[sweeps]]\n{sweep}"
            ))
            .unwrap()
        };
        let file = Path::new("s.toml");
        let err = |sweep: &str| check_sweeps(&spec(sweep), file).unwrap_err().to_string();
        assert!(check_sweeps(
            &spec("name = \"p\"\nmetric = \"held\"\naxis = \"angle\""),
            file
        )
        .is_ok());
        let e = err("name = \"p\"\nmetric = \"held\"\naxis = \"speed\"");
        assert!(e.contains("grid.speed[1]") && e.contains("value"), "{e}");
        assert!(err("name = \"p\"\nmetric = \"lost\"\naxis = \"angle\"").contains("no metric"));
        assert!(err("name = \"p\"\nmetric = \"held\"\naxis = \"draft\"").contains("no axis"));
        let e = err("name = \"p\"\nmetric = \"held\"\naxis = \"angle\"\nthreshold = { below = 1.0, above = 2.0 }");
        assert!(e.contains("exactly one"), "{e}");
    }

    #[test]
    fn named_sets_carry_their_number() {
        let v: toml::Value = toml::from_str::<toml::Table>(
            "a = { name = \"U0.30\", set = [\"time.end=8.0\"], value = 0.3 }\nb = { name = \"x\", set = [] }\nc = { name = \"x\", set = [], value = \"fast\" }",
        )
        .unwrap()
        .into();
        let (n, set, value) = override_set(&v["a"]).unwrap();
        assert_eq!((n.as_str(), set.len(), value), ("U0.30", 1, Some(0.3)));
        assert_eq!(override_set(&v["b"]).unwrap().2, None);
        assert!(
            override_set(&v["c"]).is_none(),
            "a value that is not a number"
        );
    }
}

#[cfg(test)]
mod tests {
    use super::{case_differences, matches};

    #[test]
    fn a_run_of_another_case_names_what_differs() {
        let ran = serde_json::json!({
            "resolution": {"dx": 0.02},
            "fluid": [{"max": [12.0, 0.8]}],
            "physics": {"artificial_viscosity": 0.02},
        });
        let planned = serde_json::json!({
            "resolution": {"dx": 0.01},
            "fluid": [{"max": [6.0, 0.8]}],
            "physics": {"artificial_viscosity": 0.02, "shepard_every": 30},
        });
        assert_eq!(
            case_differences(&ran, &planned),
            "fluid.0.max.0 = 12.0 in the run, 6.0 in the plan; \
             physics.shepard_every = absent in the run, 30 in the plan; \
             resolution.dx = 0.02 in the run, 0.01 in the plan"
        );
        let more = serde_json::json!({"a": 1, "b": 2, "c": 3, "d": 4, "e": 5});
        let text = case_differences(&more, &serde_json::json!({}));
        assert!(text.ends_with("; 2 more"), "{text}");
    }

    #[test]
    fn name_patterns() {
        assert!(matches("boom_0", "boom_0"));
        assert!(!matches("boom_0", "boom_0_fine"));
        assert!(matches("boom_0*", "boom_0_fine"));
        assert!(matches("*fine", "boom_0_fine"));
        assert!(!matches("*fine", "boom_0_fine2"));
        assert!(matches("no*_x0*1", "no_boom_x0-1"));
        assert!(!matches("ab*ba", "aba"));
        assert!(matches("*", "anything"));
        assert!(!matches("boom_m*", "boom_p30"));
    }
}
