//! The oilsph command-line interface. The binary only calls [`run`], which parses the
//! arguments, runs the command and returns the exit code:
//! 0 success, 1 unstable run or failed validation, 2 bad input, 130 interrupted.

#![warn(missing_docs)]

mod bench;
mod check;
mod cli;
mod render;
pub mod run_case;
mod study;
mod validate;

use clap::Parser;
pub use cli::{CaseArgs, Cli, Command};
use std::ffi::OsString;

/// Exit code of a successful command.
pub const EXIT_OK: i32 = 0;
/// Exit code of an unstable run or a failed validation.
pub const EXIT_FAILED: i32 = 1;
/// Exit code of bad input (case file, options).
pub const EXIT_INPUT: i32 = 2;
/// Exit code of an interrupted run.
pub const EXIT_INTERRUPTED: i32 = 130;

/// Runs the command line `args` (program name first) and returns the exit code.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { EXIT_INPUT } else { EXIT_OK };
            let _ = e.print();
            return code;
        }
    };
    let mut pool = rayon::ThreadPoolBuilder::new().stack_size(16 << 20);
    if let Some(n) = cli.threads {
        if n == 0 {
            eprintln!("error: --threads must be at least 1");
            return EXIT_INPUT;
        }
        pool = pool.num_threads(n);
    }
    let pool = match pool.build() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot set up the threads: {e}");
            return EXIT_INPUT;
        }
    };
    // The command runs on a thread of the pool, so that each parallel loop starts where the
    // time loop already is: with one thread no work changes threads at all, and with more
    // the loop's own thread takes a share instead of waiting for the others to be woken.
    let threads = cli.threads;
    pool.install(move || match cli.command {
        Command::Run(a) => run_case::run(&a),
        Command::Check(a) => check::run(&a),
        Command::Bench(a) => bench::run(&a),
        Command::Render(a) => render::run(&a),
        Command::Study(c) => study::run(&c, threads),
        Command::Validate(a) => validate::run(&a),
    })
}

/// Loads and validates the case of `args`; on failure prints the error and returns the exit
/// code.
pub fn load_simulation(
    args: &CaseArgs,
) -> Result<(oilsph_io::case_file::LoadedCase, oilsph_core::Simulation), i32> {
    let case = oilsph_io::case_file::load(&args.case, &args.overrides()).map_err(|e| {
        eprintln!("error: {e}");
        EXIT_INPUT
    })?;
    let sim = case.simulation().map_err(|e| {
        eprintln!("error: {e}");
        EXIT_INPUT
    })?;
    Ok((case, sim))
}

pub use oilsph_run::peak_memory_bytes;
