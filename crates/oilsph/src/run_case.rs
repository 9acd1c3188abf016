//! `oilsph run`: loads the case and calls the runner of `oilsph-run`, with a progress bar
//! and the program's interrupt flag (Ctrl-C, SIGTERM, SIGHUP).

use crate::cli::RunArgs;
use crate::{EXIT_FAILED, EXIT_INPUT, EXIT_INTERRUPTED, EXIT_OK};
use indicatif::{ProgressBar, ProgressStyle};
use oilsph_io::case_file;
pub use oilsph_run::{execute, RunOptions, RunSummary, Status};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// A progress bar: simulated time, steps per second and ETA.
pub struct Bar(ProgressBar, f64);

impl Bar {
    /// A bar on stderr, or a hidden one.
    pub fn new(visible: bool) -> Self {
        let b = if visible {
            let b = ProgressBar::new(1_000_000);
            b.set_style(
                ProgressStyle::with_template(
                    "{spinner} [{bar:30}] t = {msg} | {elapsed_precise} elapsed, ETA {eta_precise}",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            b
        } else {
            ProgressBar::hidden()
        };
        Self(b, 1.0)
    }
}

impl oilsph_run::Progress for Bar {
    fn start(&mut self, _t0: f64, end: f64) {
        self.1 = end;
    }
    fn update(&mut self, t: f64, steps: u64, rate: f64) {
        let end = self.1;
        self.0.set_position(((t / end).min(1.0) * 1e6) as u64);
        self.0
            .set_message(format!("{t:.4}/{end} s | step {steps} | {rate:.0} steps/s"));
    }
    fn finish(&mut self, status: &Status) {
        if *status == Status::Completed {
            self.0.finish_and_clear();
        } else {
            self.0.abandon();
        }
    }
}

/// The program's interrupt flag, set by Ctrl-C, SIGTERM and SIGHUP (the handler is
/// installed on first use).
pub fn interrupt_flag() -> &'static AtomicBool {
    static FLAG: AtomicBool = AtomicBool::new(false);
    static INSTALL: std::sync::Once = std::sync::Once::new();
    INSTALL.call_once(|| {
        // If a handler cannot be installed (already set by an embedding program), the
        // signals simply end the process as usual.
        let _ = ctrlc::set_handler(|| FLAG.store(true, Ordering::SeqCst));
    });
    &FLAG
}

pub(crate) fn run(args: &RunArgs) -> i32 {
    let case = match case_file::load(&args.case.case, &args.case.overrides()) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_INPUT;
        }
    };
    let default_out = PathBuf::from("out").join(&case.name);
    let out = args.out.clone().unwrap_or_else(|| default_out.clone());
    let flag = interrupt_flag();
    flag.store(false, Ordering::SeqCst);
    let mut bar = Bar::new(!args.quiet);
    if !(args.checkpoint_every.is_finite() && args.checkpoint_every >= 0.0) {
        eprintln!("error: --checkpoint-every {}: must be a non-negative number of seconds; fix: e.g. --checkpoint-every 600", args.checkpoint_every);
        return EXIT_INPUT;
    }
    let opts = RunOptions {
        resume: args.resume,
        interrupt: Some(flag),
        progress: Some(&mut bar),
        echo: true,
        checkpoint_every: (args.checkpoint_every > 0.0).then_some(args.checkpoint_every),
        overwrite: args.overwrite,
    };
    match execute(&case, &out, opts) {
        Ok(summary) => match &summary.status {
            Status::Completed => EXIT_OK,
            Status::Unstable(msg) => {
                eprintln!("error: the run went unstable: {msg}");
                eprintln!(
                    "  outputs up to the last snapshot are kept in {}; the failing state is in {}",
                    out.display(),
                    summary
                        .unstable_state
                        .as_deref()
                        .unwrap_or(Path::new("unstable_last.vtu"))
                        .display()
                );
                eprintln!("  fix: reduce time.cfl, refine dx, or check the case geometry");
                EXIT_FAILED
            }
            Status::Interrupted => {
                eprintln!(
                    "interrupted at t = {:.6} s; resume with: {}",
                    summary.time,
                    resume_command(args, &out, &default_out)
                );
                EXIT_INTERRUPTED
            }
        },
        Err(e) => {
            eprintln!("error: {e:#}");
            EXIT_INPUT
        }
    }
}

/// The command line that resumes this run: the same case and overrides, `--resume`.
fn resume_command(args: &RunArgs, out: &Path, default_out: &Path) -> String {
    let mut cmd = format!("oilsph run {}", args.case.case.display());
    if let Some(dx) = args.case.dx {
        cmd.push_str(&format!(" --dx {dx}"));
    }
    if let Some(t) = args.case.end_time {
        cmd.push_str(&format!(" --end-time {t}"));
    }
    for s in &args.case.set {
        cmd.push_str(&format!(" --set '{s}'"));
    }
    if out != default_out {
        cmd.push_str(&format!(" --out {}", out.display()));
    }
    cmd.push_str(" --resume");
    cmd
}
