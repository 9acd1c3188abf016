//! Prints the validation metrics of a wave-flume case from the `gauges.csv` of its run and
//! writes them, with the curves to plot, to `wave_checks.json` in the output folder:
//!
//! ```sh
//! cargo run --release -p oilsph-validate --example wave_checks -- cases/regular_waves_flat.toml [OUT_DIR] [--set KEY=VALUE ...]
//! ```
//!
//! OUT_DIR defaults to `out/<case name>`; give the same `--set` overrides as the run.
//! Exit code 0 when every check passes, 1 when one fails, 2 on bad input.

use oilsph_io::case_file;
use oilsph_validate::wave_metrics;
use serde_json::json;
use std::path::PathBuf;

fn main() {
    std::process::exit(run());
}

fn run() -> i32 {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut positional = Vec::new();
    let mut overrides = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--set" {
            if let Some(v) = it.next() {
                overrides.push(v.clone());
            }
        } else {
            positional.push(a.clone());
        }
    }
    let Some(case_path) = positional.first() else {
        eprintln!("usage: wave_checks CASE [OUT_DIR] [--set KEY=VALUE ...]");
        return 2;
    };
    let case = match case_file::load(case_path.as_ref(), &overrides) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    let out = positional
        .get(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("out").join(&case.name));
    let Some(check) = wave_metrics::for_case(&case.name) else {
        eprintln!("error: {} is not one of the wave cases", case.name);
        return 2;
    };
    let table = match oilsph_io::gauges::read(&out.join(oilsph_io::gauges::GAUGES_FILE)) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    let report = check(&case.spec, &table);
    println!(
        "{} ({} gauges, t = {:.3} to {:.3} s)",
        case.name,
        table.x.len(),
        table.t.first().copied().unwrap_or(0.0),
        table.t.last().copied().unwrap_or(0.0)
    );
    let mut all = true;
    for c in &report.checks {
        all &= c.pass;
        println!(
            "{:4}  {:<32} {:>10.4} vs {:>8.4} ± {:<7.4} {:<4} {}",
            if c.pass { "PASS" } else { "FAIL" },
            c.name,
            c.value,
            c.reference,
            c.tolerance,
            c.unit,
            c.description
        );
    }
    let doc = json!({
        "case": case.name,
        "checks": report.checks.iter().map(|c| json!({
            "name": c.name, "description": c.description, "value": c.value,
            "reference": c.reference, "tolerance": c.tolerance, "unit": c.unit, "pass": c.pass,
        })).collect::<Vec<_>>(),
        "plots": report.plots.iter().map(|p| json!({
            "title": p.title, "x_label": p.x_label, "y_label": p.y_label,
            "curves": p.series.iter().map(|c| json!({"label": c.label, "points": c.points})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    });
    let path = out.join("wave_checks.json");
    if let Err(e) = std::fs::write(
        &path,
        serde_json::to_string_pretty(&doc).unwrap_or_default(),
    ) {
        eprintln!("warning: cannot write {}: {e}", path.display());
    }
    if all {
        0
    } else {
        1
    }
}
