//! Command-line arguments.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// oilsph: two-phase SPH for oil in water, waves, beaches and booms.
#[derive(Debug, Parser)]
#[command(name = "oilsph", version, about, long_about = None)]
pub struct Cli {
    /// Number of threads (default: all cores; for `study run --executor ray`, the threads of
    /// each variant, default 1). Results do not depend on it.
    #[arg(long, global = true)]
    pub threads: Option<usize>,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a case: snapshots (VTK + .pvd), diagnostics.csv and run.json in the output folder.
    Run(RunArgs),
    /// Validate a case and print particle counts, h, c0, Δt and an estimated run time.
    Check(CaseArgs),
    /// Measure the speed of a case: particle-steps per second and memory per particle.
    Bench(BenchArgs),
    /// Run a named validation case against its reference: report.md, metrics.json, plots.
    Validate(ValidateArgs),
    /// Draw PNG frames of a run's particles and an animated GIF of the run.
    Render(RenderArgs),
    /// Plan, run and report a study: a family of cases (see docs/studies.md).
    #[command(subcommand)]
    Study(StudyCommand),
}

/// The study commands.
#[derive(Debug, Subcommand)]
pub enum StudyCommand {
    /// Validate every variant and write the plan: plan.json, commands.txt, variants/*/case.toml.
    Plan(StudyArgs),
    /// Plan, then run the variants not finished yet, N at a time; then write the report.
    Run(StudyRunArgs),
    /// Write summary.csv, metrics.json and report.md (plots, pictures) from the runs so far.
    Report(StudyArgs),
}

/// A study file and its folder.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// The study file (TOML), e.g. studies/table1.toml.
    pub study: PathBuf,
    /// The study folder (default: out/studies/<study name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Leave the pictures out of the report.
    #[arg(long)]
    pub no_pictures: bool,
    /// Particle spacing dx (m) of every variant, as `--set resolution.dx=DX` (a coarse
    /// survey of the study; give it a folder of its own with --out).
    #[arg(long, allow_negative_numbers = true)]
    pub dx: Option<f64>,
    /// Override a case key (KEY=VALUE, as `oilsph run --set`) in every variant, after the
    /// study's own overrides. Repeatable. Without --set and --dx, a folder planned with
    /// overrides keeps them (see --no-overrides).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Plan the study as written, without the overrides the folder was planned with.
    #[arg(long, conflicts_with_all = ["set", "dx"])]
    pub no_overrides: bool,
}

impl StudyArgs {
    /// All overrides as KEY=VALUE strings, the shortcut first.
    pub fn overrides(&self) -> Vec<String> {
        overrides(self.dx, None, &self.set)
    }

    /// The overrides to plan with: those given, none with --no-overrides, or `None` for
    /// those the folder was planned with.
    pub fn planned(&self) -> Option<Vec<String>> {
        let given = self.overrides();
        (self.no_overrides || !given.is_empty()).then_some(given)
    }
}

/// The shortcuts `--dx` and `--end-time` as KEY=VALUE overrides, then the `--set` ones.
fn overrides(dx: Option<f64>, end_time: Option<f64>, set: &[String]) -> Vec<String> {
    let shortcuts = [("resolution.dx", dx), ("time.end", end_time)];
    let mut v: Vec<String> = shortcuts
        .into_iter()
        .filter_map(|(key, x)| x.map(|x| format!("{key}={}", toml_float(x))))
        .collect();
    v.extend(set.iter().cloned());
    v
}

/// Arguments of `oilsph study run`.
#[derive(Debug, Args)]
pub struct StudyRunArgs {
    /// Study file and folder.
    #[command(flatten)]
    pub study: StudyArgs,
    /// Variants run at once (the threads are shared among them).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// No progress display.
    #[arg(long)]
    pub quiet: bool,
    /// Run only the variants whose names match one of these comma-separated patterns
    /// (`*` matches any run of characters), e.g. `--only 'no_boom*,boom_0*'`; the others are
    /// left as they are. Splits a study among machines that share its folder.
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Where the variants run: `local` (here, --jobs at a time) or `ray` (one Ray task per
    /// variant with --threads threads each, default 1, through oilsph's Python package:
    /// docs/python.md).
    #[arg(long, value_enum, default_value_t = Executor::Local)]
    pub executor: Executor,
    /// The Ray cluster to use (`ray start --head` prints it; default: the one Ray finds,
    /// or a local instance).
    #[arg(long)]
    pub address: Option<String>,
}

/// Where the variants of a study run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Executor {
    /// On this machine.
    Local,
    /// On a Ray cluster.
    Ray,
}

/// Arguments of `oilsph render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// A run's output folder (with snapshots.pvd and run.json).
    pub out: PathBuf,
    /// Times (s) of the PNG frames, comma-separated (default: the first, middle and last
    /// snapshot); each frame is the snapshot nearest to its time.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub times: Vec<f64>,
    /// What colours the fluid: phase, pressure or speed.
    #[arg(long, default_value = "phase")]
    pub field: String,
    /// Picture width in pixels.
    #[arg(long, default_value_t = 1200)]
    pub width: u32,
    /// Skip the animated GIF.
    #[arg(long)]
    pub no_gif: bool,
    /// Every how many snapshots a GIF frame is taken.
    #[arg(long, default_value_t = 1)]
    pub gif_every: usize,
    /// The region shown, xmin,ymin,xmax,ymax in m (default: the domain).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub region: Vec<f64>,
}

/// `x` as a TOML float (`nan`, `inf` and `-inf` included, which Rust writes otherwise).
pub fn toml_float(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:?}")
    }
}

/// A case file and overrides, common to every command.
#[derive(Debug, Args, Clone)]
pub struct CaseArgs {
    /// The case file (TOML), e.g. cases/dam_break_2d.toml.
    pub case: PathBuf,
    /// Particle spacing dx (m), overriding resolution.dx.
    #[arg(long, allow_negative_numbers = true)]
    pub dx: Option<f64>,
    /// End time (s), overriding time.end.
    #[arg(long, allow_negative_numbers = true)]
    pub end_time: Option<f64>,
    /// Override any case key: KEY is a dotted path (e.g. physics.artificial_viscosity,
    /// phases.0.c0), VALUE a TOML value. Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl CaseArgs {
    /// All overrides as KEY=VALUE strings, the shortcuts first.
    pub fn overrides(&self) -> Vec<String> {
        overrides(self.dx, self.end_time, &self.set)
    }
}

/// Arguments of `oilsph run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Case and overrides.
    #[command(flatten)]
    pub case: CaseArgs,
    /// Output folder (default: out/<case name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Resume from the checkpoint in the output folder.
    #[arg(long)]
    pub resume: bool,
    /// Replace the outputs of an earlier run in the output folder (without it, a folder
    /// that holds a run is refused: resume it or choose another --out).
    #[arg(long, conflicts_with = "resume")]
    pub overwrite: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Also write a checkpoint every this many seconds of wall time (0: only at snapshots).
    #[arg(
        long,
        default_value_t = 600.0,
        value_name = "SECONDS",
        allow_negative_numbers = true
    )]
    pub checkpoint_every: f64,
}

/// Arguments of `oilsph bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Case and overrides.
    #[command(flatten)]
    pub case: CaseArgs,
    /// Number of steps (default: run to the case's end time).
    #[arg(long)]
    pub steps: Option<u64>,
}

/// Arguments of `oilsph validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// The validation to run (see --list).
    #[arg(required_unless_present = "list")]
    pub name: Option<String>,
    /// List the validations with a one-line summary.
    #[arg(long, conflicts_with = "name")]
    pub list: bool,
    /// Output folder (default: out/validate/<name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Particle spacing dx (m), overriding the validation's default.
    #[arg(long, allow_negative_numbers = true)]
    pub dx: Option<f64>,
    /// Shorter runs where the validation defines how (for tests).
    #[arg(long)]
    pub quick: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}
