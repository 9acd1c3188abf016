//! `oilsph validate`: named validation cases, each run and compared with its reference.
//!
//! A validation is an [`Entry`] of the [`registry`]: a name, a one-line summary and a
//! function that, given a [`Context`] (output folder, `--dx`, `--quick`), runs one or more
//! shipped cases and returns an [`Outcome`]: [`Metric`]s (value, reference, tolerance,
//! pass), plots ([`PlotSpec`]) and notes. The framework writes `report.md`, `metrics.json`
//! and the PNG plots into the output folder and sets the exit code (0 every metric passes,
//! 1 a metric failed or a run went unstable, 2 bad input).
//!
//! Helpers for the entries: [`run_shipped`] runs a shipped case (embedded in the binary, so
//! `oilsph validate` works from any folder) and returns its diagnostics as a [`Table`];
//! [`final_state`] and [`snapshot_states`] read the particles back; [`reference`] gives the
//! embedded reference data (`data/reference/`); [`stats`] has interpolation, mean absolute
//! error and extremes of curves. See `docs/validation.md`.

pub mod dam_break;
pub mod floating_box_flap;
pub mod floating_box_piston;
pub mod heave_decay;
pub mod hydrostatic;
pub mod hysing_tc1;
pub mod kelvin_helmholtz;
pub mod moored_float;
pub mod oil_layer;
pub mod poiseuille;
mod report;
pub mod rising_plume;
pub mod static_drop;
pub mod stats;
pub mod still_water;

pub mod waves;

use crate::run_case::{self, Status};
use crate::{EXIT_FAILED, EXIT_INPUT, EXIT_INTERRUPTED, EXIT_OK};
use anyhow::{anyhow, bail, Context as _};
use oilsph_core::case::{RegionSpec, ShapeKind};
use oilsph_io::case_file::{self, LoadedCase};
use oilsph_io::output::{read_checkpoint, DIAGNOSTICS_FILE, SERIES_FILE};
use oilsph_io::pvd::PvdSeries;
use oilsph_io::state::{read_vtu, ParticleState};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use oilsph_io::plot::{PlotSpec, Series, Style};
pub use oilsph_io::table::{parse_records, parse_table, read_table, Records, Table};

/// How a metric is judged (shown in the report; also `check` in `metrics.json`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Check {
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
    check: Check,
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

/// What a validation is asked to do.
#[derive(Clone, Debug)]
pub struct Context {
    /// Output folder of the validation (runs go into sub-folders).
    pub out_dir: PathBuf,
    /// `--dx`: particle spacing overriding the validation's default (m).
    pub dx: Option<f64>,
    /// `--quick`: shorter runs, where the validation defines how (for tests).
    pub quick: bool,
    /// Show progress bars.
    pub progress: bool,
}

impl Context {
    /// `--dx` if given, else `default`.
    pub fn dx_or(&self, default: f64) -> f64 {
        self.dx.unwrap_or(default)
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
    pub run: fn(&Context) -> anyhow::Result<Outcome>,
}

/// Every validation, in the order `--list` shows them.
pub fn registry() -> Vec<Entry> {
    vec![
        dam_break::ENTRY,
        hydrostatic::ENTRY,
        hysing_tc1::ENTRY,
        rising_plume::ENTRY,
        static_drop::ENTRY,
        still_water::ENTRY,
        oil_layer::ENTRY,
        kelvin_helmholtz::ENTRY,
        poiseuille::ENTRY,
        waves::REGULAR,
        waves::CNOIDAL,
        waves::SOLITARY,
        waves::TING_KIRBY,
        heave_decay::ENTRY,
        moored_float::ENTRY,
        floating_box_piston::ENTRY,
        floating_box_flap::ENTRY,
    ]
}

// ---------------------------------------------------------------------------------------
// Shipped cases and reference data, embedded in the binary.

mod embedded {
    // (stem, TOML text) of every `cases/*.toml`, generated by build.rs.
    include!(concat!(env!("OUT_DIR"), "/shipped_cases.rs"));
}

/// The reference data files of `data/reference/` (file name, text).
const REFERENCE: &[(&str, &str)] = &[
    (
        "martin_moyce_1952_n2_2.csv",
        include_str!("../../../../data/reference/martin_moyce_1952_n2_2.csv"),
    ),
    (
        "hysing2009_case1_tp2d_timeseries.csv",
        include_str!("../../../../data/reference/hysing2009_case1_tp2d_timeseries.csv"),
    ),
    (
        "hysing2009_scalar_benchmarks.csv",
        include_str!("../../../../data/reference/hysing2009_scalar_benchmarks.csv"),
    ),
    (
        "ren2015_floating_box_piston_waves.csv",
        include_str!("../../../../data/reference/ren2015_floating_box_piston_waves.csv"),
    ),
    (
        "hadzic2005_floating_box_flap_waves.csv",
        include_str!("../../../../data/reference/hadzic2005_floating_box_flap_waves.csv"),
    ),
    (
        "hadzic2005_flap_signal.csv",
        include_str!("../../../../data/reference/hadzic2005_flap_signal.csv"),
    ),
];

/// The text of the embedded reference file `name` (a file of `data/reference/`).
pub fn reference(name: &str) -> anyhow::Result<&'static str> {
    REFERENCE
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .ok_or_else(|| anyhow!("no embedded reference file `{name}`"))
}

/// The `#` header lines of a reference file (its citation), without the `#`.
pub fn reference_header(text: &str) -> Vec<String> {
    text.lines()
        .map(str::trim)
        .take_while(|l| l.starts_with('#') || l.is_empty())
        .filter(|l| l.starts_with('#'))
        .map(|l| l.trim_start_matches('#').trim().to_string())
        .collect()
}

/// The stems of the shipped cases built into this binary.
pub fn shipped_cases() -> Vec<&'static str> {
    embedded::SHIPPED_CASES.iter().map(|(s, _)| *s).collect()
}

/// The TOML text of the shipped case `stem` (`cases/<stem>.toml` when oilsph was built).
pub fn shipped_case_text(stem: &str) -> anyhow::Result<&'static str> {
    embedded::SHIPPED_CASES
        .iter()
        .find(|(s, _)| *s == stem)
        .map(|(_, t)| *t)
        .ok_or_else(|| {
            anyhow!(
                "case `{stem}` is not built into this oilsph: cases/{stem}.toml did not exist \
                 when it was compiled (shipped cases: {}); add the case file and rebuild",
                shipped_cases().join(", ")
            )
        })
}

/// Loads the shipped case `stem` with `--dx` (if given) applied first, then `overrides`
/// (`KEY=VALUE`), so an entry that sets `resolution.dx` itself decides the spacing (use
/// [`Context::dx_or`]). The case's name is the stem.
pub fn load_shipped(ctx: &Context, stem: &str, overrides: &[String]) -> anyhow::Result<LoadedCase> {
    let text = shipped_case_text(stem)?;
    let mut all = Vec::new();
    if let Some(dx) = ctx.dx {
        all.push(format!("resolution.dx={dx:?}"));
    }
    all.extend(overrides.iter().cloned());
    let path = PathBuf::from(format!("cases/{stem}.toml"));
    let mut case = case_file::parse_with_files(text, &path, &all, &embedded_or_disk)
        .map_err(|e| InputError(e.to_string()))?;
    case.name = stem.to_string();
    Ok(case)
}

/// A file that a shipped case names: the embedded copy of a `data/reference/` file (the
/// flap signal of `floating_box_flap`), so that `oilsph validate` works from any folder;
/// else the file on disk.
fn embedded_or_disk(file: &Path) -> std::io::Result<String> {
    let in_reference = file.parent().and_then(|p| p.file_name()) == Some("reference".as_ref());
    if let (true, Some(name)) = (in_reference, file.file_name().and_then(|n| n.to_str())) {
        if let Ok(text) = reference(name) {
            return Ok(text.to_string());
        }
    }
    std::fs::read_to_string(file)
}

/// The particle spacing written in the shipped case `stem` (its `resolution.dx`, m).
pub fn case_dx(stem: &str) -> anyhow::Result<f64> {
    let path = PathBuf::from(format!("cases/{stem}.toml"));
    let case = case_file::parse(shipped_case_text(stem)?, &path, &[])
        .map_err(|e| InputError(e.to_string()))?;
    Ok(case.spec.resolution.dx)
}

/// A finished run of a shipped case.
#[derive(Clone, Debug)]
pub struct ShippedRun {
    /// The case as run (overrides applied).
    pub case: LoadedCase,
    /// Its output folder.
    pub out_dir: PathBuf,
    /// What was run.
    pub info: RunInfo,
    /// Its `diagnostics.csv`.
    pub diagnostics: Table,
}

/// Bad input (a case that does not load or validate, a bad option): exit code 2.
#[derive(Debug)]
pub struct InputError(pub String);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for InputError {}

/// A run that went unstable: exit code 1.
#[derive(Debug)]
pub struct Unstable {
    /// What was run (up to where it stopped).
    pub info: RunInfo,
    /// The solver's message.
    pub message: String,
}

impl std::fmt::Display for Unstable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the run of {} at dx = {} went unstable at t = {:.6} s: {} (outputs in {})",
            self.info.case,
            self.info.dx,
            self.info.time,
            self.message,
            self.info.out_dir.display()
        )
    }
}
impl std::error::Error for Unstable {}

/// A run interrupted with Ctrl-C: exit code 130.
#[derive(Debug)]
pub struct Interrupted(pub String);

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "interrupted: {}", self.0)
    }
}
impl std::error::Error for Interrupted {}

/// Runs the shipped case `stem` (see [`load_shipped`] for `--dx` and `overrides`) with
/// [`run_case::execute`] into `ctx.out_dir/sub_dir`, and reads its diagnostics. Fails with
/// [`Unstable`] if the run went unstable.
pub fn run_shipped(
    ctx: &Context,
    stem: &str,
    overrides: &[String],
    sub_dir: &str,
) -> anyhow::Result<ShippedRun> {
    let case = load_shipped(ctx, stem, overrides)?;
    // Validate before running so that a bad case is reported as bad input.
    case.simulation().map_err(|e| InputError(e.to_string()))?;
    let out_dir = ctx.out_dir.join(sub_dir);
    let mut bar = run_case::Bar::new(ctx.progress);
    let opts = run_case::RunOptions {
        resume: false,
        interrupt: Some(run_case::interrupt_flag()),
        progress: Some(&mut bar),
        echo: ctx.progress,
        checkpoint_every: None,
        // A validation's folder is its own: a rerun replaces the last one.
        overwrite: true,
    };
    let summary = run_case::execute(&case, &out_dir, opts)
        .with_context(|| format!("running {stem} into {}", out_dir.display()))?;
    let info = RunInfo {
        case: stem.to_string(),
        dx: case.spec.resolution.dx,
        particles: summary.particles,
        steps: summary.steps,
        time: summary.time,
        wall: summary.wall,
        out_dir: out_dir.clone(),
    };
    match summary.status {
        Status::Completed => {}
        Status::Unstable(message) => return Err(Unstable { info, message }.into()),
        Status::Interrupted => {
            return Err(Interrupted(format!("{stem} at t = {:.6} s", summary.time)).into())
        }
    }
    let diagnostics = read_table(&out_dir.join(DIAGNOSTICS_FILE))?;
    Ok(ShippedRun {
        case,
        out_dir,
        info,
        diagnostics,
    })
}

/// "`<out>/diagnostics.csv` of the run of <case>": context for errors about its columns.
pub fn diagnostics_of(run: &ShippedRun) -> String {
    format!(
        "{} of the run of {}",
        run.out_dir.join(DIAGNOSTICS_FILE).display(),
        run.case.name
    )
}

/// The particles at the end of `run` (from its checkpoint, written at the end time).
pub fn final_state(run: &ShippedRun) -> anyhow::Result<ParticleState> {
    let key = oilsph_run::checkpoint_key(&run.case.spec)?;
    let cp = read_checkpoint(&run.out_dir, &key)?;
    Ok(ParticleState::from_particles(&cp.particles, cp.time))
}

/// The snapshots of `run` (time, file), from its `.pvd` series; empty when the case writes
/// no VTK.
pub fn snapshots(run: &ShippedRun) -> anyhow::Result<Vec<(f64, PathBuf)>> {
    let pvd = run.out_dir.join(SERIES_FILE);
    if !pvd.exists() {
        return Ok(Vec::new());
    }
    let series = PvdSeries::read(&pvd)?;
    Ok(series
        .entries()
        .iter()
        .map(|(t, f)| (*t, run.out_dir.join(f)))
        .collect())
}

/// The particle states of the snapshots of `run` with `t0 ≤ t ≤ t1`.
pub fn snapshot_states(run: &ShippedRun, t0: f64, t1: f64) -> anyhow::Result<Vec<ParticleState>> {
    snapshots(run)?
        .into_iter()
        .filter(|(t, _)| *t >= t0 && *t <= t1)
        .map(|(t, p)| Ok(read_vtu(&p, t)?))
        .collect()
}

/// Index of the phase named `name` in the case.
pub fn phase_index(case: &LoadedCase, name: &str) -> anyhow::Result<usize> {
    let names: Vec<&str> = case.spec.phases.iter().map(|p| p.name.as_str()).collect();
    names.iter().position(|n| *n == name).ok_or_else(|| {
        anyhow!(
            "case {} has no phase `{name}` (phases: {})",
            case.name,
            names.join(", ")
        )
    })
}

/// The reference density of phase `name`.
pub fn phase_rho0(case: &LoadedCase, name: &str) -> anyhow::Result<f64> {
    Ok(case.spec.phases[phase_index(case, name)?].rho0)
}

/// The first fluid region of phase `phase` and shape `shape`.
pub fn region<'c>(
    case: &'c LoadedCase,
    phase: &str,
    shape: ShapeKind,
) -> anyhow::Result<&'c RegionSpec> {
    case.spec
        .fluid
        .iter()
        .find(|r| r.phase == phase && r.shape == shape)
        .ok_or_else(|| {
            anyhow!(
                "case {} has no {shape:?} fluid region of phase `{phase}`",
                case.name
            )
        })
}

/// Gravity magnitude along −y (m/s²).
pub fn gravity(case: &LoadedCase) -> f64 {
    -case.spec.physics.gravity[1]
}

// ---------------------------------------------------------------------------------------
// The command.

/// Options of `oilsph validate`.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Validation name (`None` with `list`).
    pub name: Option<String>,
    /// Print the names and summaries.
    pub list: bool,
    /// Output folder (default `out/validate/<name>`).
    pub out: Option<PathBuf>,
    /// `--dx`.
    pub dx: Option<f64>,
    /// `--quick`.
    pub quick: bool,
    /// No progress bars.
    pub quiet: bool,
}

fn known_names() -> String {
    registry()
        .iter()
        .map(|e| e.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Runs `oilsph validate` and returns the exit code.
pub fn command(opts: &Options) -> i32 {
    let entries = registry();
    if opts.list {
        let w = entries.iter().map(|e| e.name.len()).max().unwrap_or(0);
        for e in &entries {
            println!("{:w$}  {}", e.name, e.summary);
        }
        return EXIT_OK;
    }
    let Some(name) = &opts.name else {
        eprintln!(
            "error: give a validation name or --list; known validations: {}",
            known_names()
        );
        return EXIT_INPUT;
    };
    let Some(entry) = entries.iter().find(|e| e.name == name) else {
        eprintln!(
            "error: unknown validation `{name}`; known validations: {}\n  fix: see `oilsph validate --list`",
            known_names()
        );
        return EXIT_INPUT;
    };
    if let Some(dx) = opts.dx {
        if !(dx > 0.0 && dx.is_finite()) {
            eprintln!("error: --dx must be a positive number of metres, got {dx}");
            return EXIT_INPUT;
        }
    }
    let ctx = Context {
        out_dir: opts
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out/validate").join(entry.name)),
        dx: opts.dx,
        quick: opts.quick,
        progress: !opts.quiet,
    };
    if let Err(e) = std::fs::create_dir_all(&ctx.out_dir) {
        eprintln!("error: {}: {e}", ctx.out_dir.display());
        return EXIT_INPUT;
    }
    run_entry(entry, &ctx)
}

/// Runs `entry` in `ctx`, writes its report and returns the exit code: 0 every metric
/// passed, 1 a metric failed or a run went unstable (the report is written), 2 any other
/// error (no report), 130 interrupted.
pub fn run_entry(entry: &Entry, ctx: &Context) -> i32 {
    let start = Instant::now();
    let result = (entry.run)(ctx);
    let wall = start.elapsed().as_secs_f64();
    let (outcome, code) = match result {
        Ok(o) => {
            let code = if o.pass() { EXIT_OK } else { EXIT_FAILED };
            (o, code)
        }
        Err(e) => {
            if let Some(i) = e.downcast_ref::<Interrupted>() {
                eprintln!("error: {i}");
                return EXIT_INTERRUPTED;
            }
            if let Some(u) = e.downcast_ref::<Unstable>() {
                eprintln!("error: {u}");
                let o = Outcome {
                    notes: vec![format!("**The validation failed: {u}.**")],
                    runs: vec![u.info.clone()],
                    ..Outcome::default()
                };
                (o, EXIT_FAILED)
            } else {
                eprintln!("error: validation {}: {e:#}", entry.name);
                return EXIT_INPUT;
            }
        }
    };
    match report::write(entry, ctx, &outcome, wall) {
        Ok(files) => {
            print_summary(entry, &outcome, &files, code);
            code
        }
        Err(e) => {
            eprintln!("error: writing the report: {e:#}");
            EXIT_INPUT
        }
    }
}

fn print_summary(entry: &Entry, outcome: &Outcome, files: &[PathBuf], code: i32) {
    println!(
        "validation {}: {}",
        entry.name,
        if code == EXIT_OK { "PASS" } else { "FAIL" }
    );
    for m in &outcome.metrics {
        println!(
            "  {:4} {:28} {} (reference {})",
            if m.pass { "ok" } else { "FAIL" },
            m.name,
            report::fmt_value(m.value, &m.unit),
            report::fmt_criterion(m),
        );
    }
    for f in files {
        println!("  wrote {}", f.display());
    }
}

/// A missing case file, a missing column: bail with a message naming it (exit code 2).
pub fn input_error(msg: impl Into<String>) -> anyhow::Error {
    InputError(msg.into()).into()
}

/// Fails when `v` is empty, naming `what`.
pub fn non_empty<T>(v: Vec<T>, what: &str) -> anyhow::Result<Vec<T>> {
    if v.is_empty() {
        bail!("{what}: nothing to evaluate");
    }
    Ok(v)
}

/// Writes `spec` to `dir/<stem>.png`.
pub(crate) fn write_plot(dir: &Path, stem: &str, spec: &PlotSpec) -> anyhow::Result<PathBuf> {
    let path = dir.join(format!("{stem}.png"));
    oilsph_io::plot::write_png(&path, spec)?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A shipped case's motion table comes from the binary, wherever it is run: the flap
    /// signal that `floating_box_flap` names is read whole without the file on disk.
    #[test]
    fn shipped_cases_take_their_tables_from_the_binary() {
        let text = embedded_or_disk(Path::new(
            "/nowhere/data/reference/hadzic2005_flap_signal.csv",
        ))
        .unwrap();
        assert_eq!(text, reference("hadzic2005_flap_signal.csv").unwrap());
        assert!(embedded_or_disk(Path::new("/nowhere/data/other/x.csv")).is_err());
        let ctx = Context {
            out_dir: PathBuf::from("/nowhere"),
            dx: None,
            quick: false,
            progress: false,
        };
        let case = load_shipped(&ctx, "floating_box_flap", &[]).unwrap();
        let samples = case.spec.bodies[0].motion.samples.as_ref().unwrap();
        assert_eq!(samples.len(), 10_901);
        assert_eq!(samples[0], [0.0, 0.016619472]);
    }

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

    fn scratch_ctx(tag: &str) -> Context {
        let dir =
            std::env::temp_dir().join(format!("oilsph-validate-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Context {
            out_dir: dir,
            dx: None,
            quick: true,
            progress: false,
        }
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
    fn exit_codes_of_entries() {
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
        assert_eq!(run_entry(&e(passing), &ctx), EXIT_OK);
        assert_eq!(run_entry(&e(failing), &ctx), EXIT_FAILED);
        let md = std::fs::read_to_string(ctx.out_dir.join("report.md")).unwrap();
        assert!(md.contains("FAIL"), "{md}");
        assert_eq!(run_entry(&e(unstable), &ctx), EXIT_FAILED);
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
        assert_eq!(run_entry(&e(bad_input), &ctx), EXIT_INPUT);
        assert_eq!(run_entry(&e(interrupted), &ctx), EXIT_INTERRUPTED);
        let _ = std::fs::remove_dir_all(&ctx.out_dir);
    }

    #[test]
    fn registry_names_are_unique_and_have_summaries() {
        let r = registry();
        for (k, e) in r.iter().enumerate() {
            assert!(!e.summary.is_empty());
            assert!(r[..k].iter().all(|f| f.name != e.name), "{} twice", e.name);
        }
    }

    #[test]
    fn embedded_reference_files_parse() {
        for (name, text) in REFERENCE {
            let r = parse_records(text, name).unwrap();
            assert!(!r.rows.is_empty(), "{name}");
            assert!(!reference_header(text).is_empty(), "{name} cites no source");
        }
        assert!(reference("nope.csv").is_err());
    }

    #[test]
    fn shipped_cases_are_embedded() {
        let names = shipped_cases();
        assert!(names.contains(&"dam_break_2d") && names.contains(&"hydrostatic_tank"));
        let e = shipped_case_text("no_such_case").unwrap_err().to_string();
        assert!(e.contains("dam_break_2d"), "{e}");
        let ctx = Context {
            out_dir: PathBuf::from("unused"),
            dx: Some(0.05),
            quick: true,
            progress: false,
        };
        let c = load_shipped(&ctx, "dam_break_2d", &["time.end=0.1".into()]).unwrap();
        assert_eq!(c.name, "dam_break_2d");
        assert_eq!(c.spec.resolution.dx, 0.05);
        assert_eq!(c.spec.time.end, 0.1);
        // An entry's own dx override wins over --dx.
        let c = load_shipped(&ctx, "dam_break_2d", &["resolution.dx=0.1".into()]).unwrap();
        assert_eq!(c.spec.resolution.dx, 0.1);
        assert!(region(&c, "water", ShapeKind::Rectangle).is_ok());
        assert!(region(&c, "water", ShapeKind::Circle).is_err());
        assert_eq!(phase_index(&c, "water").unwrap(), 0);
        assert!(phase_index(&c, "oil").is_err());
    }
}
