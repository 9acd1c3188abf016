//! `oilsph validate`: the command over the `oilsph-validate` library: lists the
//! validations, runs one with progress bars and the program's interrupt flag, prints its
//! summary and turns how it ended into the exit code (0 every metric passed, 1 a metric
//! failed or a run went unstable, 2 bad input, 130 interrupted).

use crate::cli::ValidateArgs;
use crate::run_case::{interrupt_flag, Bar};
use crate::{EXIT_FAILED, EXIT_INPUT, EXIT_INTERRUPTED, EXIT_OK};
use oilsph_validate::{known_names, registry, run_entry, summary, Context, ValidateError};
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::sync::Arc;

pub(crate) fn run(a: &ValidateArgs) -> i32 {
    let entries = registry();
    if a.list {
        let w = entries.iter().map(|e| e.name.len()).max().unwrap_or(0);
        for e in &entries {
            println!("{:w$}  {}", e.name, e.summary);
        }
        return EXIT_OK;
    }
    let Some(name) = &a.name else {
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
    if let Some(dx) = a.dx {
        if !(dx > 0.0 && dx.is_finite()) {
            eprintln!("error: --dx must be a positive number of metres, got {dx}");
            return EXIT_INPUT;
        }
    }
    let flag = interrupt_flag();
    flag.store(false, Ordering::SeqCst);
    let visible = !a.quiet;
    let ctx = Context {
        out_dir: a
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out/validate").join(entry.name)),
        dx: a.dx,
        quick: a.quick,
        echo: visible,
        progress: visible.then(|| {
            Arc::new(|_: &str| Box::new(Bar::new(true)) as Box<dyn oilsph_run::Progress>)
                as oilsph_validate::ProgressFactory
        }),
        interrupt: Some(flag),
    };
    if let Err(e) = std::fs::create_dir_all(&ctx.out_dir) {
        eprintln!("error: {}: {e}", ctx.out_dir.display());
        return EXIT_INPUT;
    }
    match run_entry(entry, &ctx) {
        Ok(f) => {
            print!("{}", summary(entry, &f));
            if f.pass {
                EXIT_OK
            } else {
                EXIT_FAILED
            }
        }
        Err(ValidateError::Interrupted(i)) => {
            eprintln!("error: {i}");
            EXIT_INTERRUPTED
        }
        Err(ValidateError::Input(e)) => {
            eprintln!("error: validation {}: {e:#}", entry.name);
            EXIT_INPUT
        }
        Err(e @ ValidateError::Report(_)) => {
            eprintln!("error: {e}");
            EXIT_INPUT
        }
    }
}
