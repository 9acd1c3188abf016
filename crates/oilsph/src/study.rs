//! `oilsph study plan | run | report`: the study commands of `oilsph-run`, with one
//! progress display for the whole study and the program's interrupt flag.

use crate::cli::{Executor, StudyArgs, StudyCommand, StudyRunArgs};
use crate::{EXIT_FAILED, EXIT_INPUT, EXIT_INTERRUPTED, EXIT_OK};
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use oilsph_run::study::{self, StudyProgress, StudyRunOptions, VariantState};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::sync::Mutex;

/// The study folder: `--out`, or `out/studies/<name>` (the name from the file).
fn folder(a: &StudyArgs) -> Result<PathBuf, i32> {
    if let Some(o) = &a.out {
        return Ok(o.clone());
    }
    study::default_folder(&a.study).map_err(|e| {
        eprintln!("error: {e}");
        EXIT_INPUT
    })
}

fn plan(a: &StudyArgs) -> Result<study::Plan, i32> {
    let dir = folder(a)?;
    let given = a.planned();
    let p = study::plan(&a.study, &dir, given.as_deref()).map_err(|e| {
        eprintln!("error: {e:#}");
        EXIT_INPUT
    })?;
    if given.is_none() && !p.overrides.is_empty() {
        let list: Vec<String> = p.overrides.iter().map(|o| format!("--set {o}")).collect();
        eprintln!(
            "note: {} keeps the overrides it was planned with: {} (--no-overrides plans the study as written)",
            dir.display(),
            list.join(" ")
        );
    }
    Ok(p)
}

/// One bar per running variant under a bar of the whole study.
struct Bars {
    multi: MultiProgress,
    total: ProgressBar,
    jobs: Mutex<HashMap<String, ProgressBar>>,
}

impl StudyProgress for Bars {
    fn started(&self, name: &str, end: f64) {
        let b = self.multi.add(ProgressBar::new(1_000_000));
        b.set_style(
            ProgressStyle::with_template("  {prefix:<24} [{bar:30}] {msg}")
                .expect("valid template")
                .progress_chars("=> "),
        );
        b.set_prefix(name.to_string());
        b.set_message(format!("t = 0 / {end} s"));
        b.set_length((end * 1e3) as u64);
        self.jobs.lock().expect("bars").insert(name.to_string(), b);
    }
    fn update(&self, name: &str, t: f64, rate: f64) {
        if let Some(b) = self.jobs.lock().expect("bars").get(name) {
            b.set_position((t * 1e3) as u64);
            b.set_message(format!("t = {t:.3} s, {rate:.0} steps/s"));
        }
    }
    fn finished(&self, name: &str, state: &VariantState) {
        if let Some(b) = self.jobs.lock().expect("bars").remove(name) {
            b.finish_and_clear();
        }
        self.total.inc(1);
        self.multi.println(format!("{name}: {}", state.word())).ok();
    }
}

pub(crate) fn run(c: &StudyCommand, threads: Option<usize>) -> i32 {
    match c {
        StudyCommand::Plan(a) => match plan(a) {
            Ok(p) => {
                println!(
                    "{}: {} variants planned in {}",
                    p.name,
                    p.variants.len(),
                    p.dir.display()
                );
                for v in &p.variants {
                    println!("  {:<28} {} particles  {}", v.name, v.particles, v.command);
                }
                EXIT_OK
            }
            Err(code) => code,
        },
        StudyCommand::Report(a) => {
            let p = match plan(a) {
                Ok(p) => p,
                Err(code) => return code,
            };
            match study::report(&p, !a.no_pictures) {
                Ok(path) => {
                    println!("{}", path.display());
                    EXIT_OK
                }
                Err(e) => {
                    eprintln!("error: {e:#}");
                    EXIT_FAILED
                }
            }
        }
        StudyCommand::Run(a) if a.executor == Executor::Ray => ray(a, threads.unwrap_or(1)),
        StudyCommand::Run(a) => {
            if a.jobs == 0 {
                eprintln!("error: --jobs must be at least 1");
                return EXIT_INPUT;
            }
            let p = match plan(&a.study) {
                Ok(p) => p,
                Err(code) => return code,
            };
            let chosen = match study::select(&p, &a.only) {
                Ok(c) => c,
                Err(e) => {
                    eprintln!("error: {e}");
                    return EXIT_INPUT;
                }
            };
            let flag = crate::run_case::interrupt_flag();
            flag.store(false, Ordering::SeqCst);
            let multi = if a.quiet {
                MultiProgress::with_draw_target(indicatif::ProgressDrawTarget::hidden())
            } else {
                MultiProgress::new()
            };
            let total = multi.add(ProgressBar::new(chosen.len() as u64));
            total.set_style(
                ProgressStyle::with_template("{prefix} {pos}/{len} variants | {elapsed_precise}")
                    .expect("valid template"),
            );
            total.set_prefix(format!("study {}:", p.name));
            let bars = Bars {
                multi,
                total,
                jobs: Mutex::new(HashMap::new()),
            };
            let opts = StudyRunOptions {
                jobs: a.jobs,
                threads: rayon::current_num_threads(),
                interrupt: Some(flag),
                progress: Some(&bars),
                only: &a.only,
            };
            let states = match study::run(&p, &opts) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e:#}");
                    return EXIT_FAILED;
                }
            };
            bars.total.finish_and_clear();
            let report = study::report(&p, !a.study.no_pictures);
            match &report {
                Ok(path) => println!("{}", path.display()),
                Err(e) => eprintln!("error: the report: {e:#}"),
            }
            if flag.load(Ordering::SeqCst) {
                eprintln!(
                    "interrupted; the unfinished variants resume with: oilsph study run {}{}{}",
                    a.study.study.display(),
                    a.study
                        .out
                        .as_ref()
                        .map(|o| format!(" --out {}", o.display()))
                        .unwrap_or_default(),
                    a.study
                        .overrides()
                        .iter()
                        .map(|o| format!(" --set '{o}'"))
                        .collect::<String>()
                );
                return EXIT_INTERRUPTED;
            }
            let failed = chosen
                .iter()
                .filter(|&&k| states[k] != VariantState::Completed)
                .count();
            if failed > 0 {
                eprintln!(
                    "{failed} of {} variants run did not complete (see the report)",
                    chosen.len()
                );
                EXIT_FAILED
            } else if report.is_err() {
                EXIT_FAILED
            } else {
                EXIT_OK
            }
        }
    }
}

/// The Python that runs the Ray executor: `OILSPH_PYTHON`, else `python3`.
fn python() -> String {
    std::env::var("OILSPH_PYTHON").unwrap_or_else(|_| "python3".into())
}

/// `oilsph study run --executor ray` with `threads` per variant: Ray's scheduler and tasks are Python, so the variants
/// run through oilsph's Python package (`python -m oilsph.study run`), which writes the
/// same folder, summary and report as the local executor.
fn ray(a: &StudyRunArgs, threads: usize) -> i32 {
    let py = python();
    let fix = "pip install . (from the oilsph repository) and pip install 'ray[default]', or set OILSPH_PYTHON to the Python that has both";
    match std::process::Command::new(&py)
        .args(["-c", "import oilsph.study"])
        .output()
    {
        Err(e) => {
            eprintln!("error: the Ray executor runs through Python, and `{py}` cannot be started: {e}\n  fix: {fix}");
            return EXIT_INPUT;
        }
        Ok(o) if !o.status.success() => {
            eprintln!(
                "error: the Ray executor runs through oilsph's Python package, which `{py}` cannot import: {}\n  fix: {fix}",
                String::from_utf8_lossy(&o.stderr).trim().lines().last().unwrap_or("")
            );
            return EXIT_INPUT;
        }
        Ok(_) => {}
    }
    let mut cmd = std::process::Command::new(&py);
    cmd.args(["-m", "oilsph.study", "run"])
        .arg(&a.study.study)
        .args(["--executor", "ray"]);
    if let Some(o) = &a.study.out {
        cmd.arg("--out").arg(o);
    }
    if let Some(addr) = &a.address {
        cmd.args(["--address", addr]);
    }
    if !a.only.is_empty() {
        cmd.arg("--only").arg(a.only.join(","));
    }
    if a.study.no_pictures {
        cmd.arg("--no-pictures");
    }
    for o in a.study.overrides() {
        cmd.arg(format!("--set={o}"));
    }
    if a.study.no_overrides {
        cmd.arg("--no-overrides");
    }
    cmd.args(["--threads", &threads.to_string()]);
    match cmd.status() {
        Ok(s) => s.code().unwrap_or(EXIT_INTERRUPTED),
        Err(e) => {
            eprintln!("error: cannot start `{py} -m oilsph.study`: {e}\n  fix: {fix}");
            EXIT_INPUT
        }
    }
}
