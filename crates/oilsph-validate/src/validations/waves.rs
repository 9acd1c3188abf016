//! The wave-flume validations: each runs a shipped wave case, reads its `gauges.csv` and
//! judges it with the case's metrics in [`crate::wave_metrics`] (regular waves against linear
//! theory, cnoidal waves against first-order cnoidal theory, a solitary wave against its
//! speed √(g(d + H)) and height, the Ting & Kirby (1994) spilling breaker against its break
//! point and depth). `--quick` halves the resolution (dx × 2).

use crate::wave_metrics;
use crate::{input_error, run_shipped, Context, Entry, Outcome};
use anyhow::Context as _;

/// Regular waves on a flat bed.
pub const REGULAR: Entry = Entry {
    name: "regular_waves_flat",
    summary: "Regular waves (H 0.05 m, T 1.5 s, d 0.4 m): height (10%), period (2%), wavelength (5%) vs linear theory",
    run: |ctx| run(ctx, "regular_waves_flat"),
};

/// Cnoidal waves on a flat bed.
pub const CNOIDAL: Entry = Entry {
    name: "cnoidal_flat",
    summary: "Cnoidal-regime waves (H 0.125 m, T 2 s, d 0.4 m) from a stream-function paddle: profile, height (10%), crest and trough (15%) vs first-order cnoidal theory",
    run: |ctx| run(ctx, "cnoidal_flat"),
};

/// A solitary wave on a flat bed.
pub const SOLITARY: Entry = Entry {
    name: "solitary_flat",
    summary:
        "Solitary wave on a flat bed: speed vs sqrt(g(d+H)) (3%), height kept over 10 depths (10%)",
    run: |ctx| run(ctx, "solitary_flat"),
};

/// The Ting & Kirby spilling breaker.
pub const TING_KIRBY: Entry = Entry {
    name: "ting_kirby_spilling",
    summary: "Ting & Kirby (1994) spilling breaker on a 1:35 beach: shoaling, break point x_b (10%), h_b (10%), surf-zone decay",
    run: |ctx| run(ctx, "ting_kirby_spilling"),
};

fn run(ctx: &Context, stem: &str) -> anyhow::Result<Outcome> {
    let check = wave_metrics::for_case(stem)
        .ok_or_else(|| input_error(format!("{stem} has no wave metrics")))?;
    let mut overrides = Vec::new();
    if ctx.quick && ctx.dx.is_none() {
        let dx = crate::case_dx(stem)?;
        overrides.push(format!("resolution.dx={:?}", 2.0 * dx));
    }
    let run = run_shipped(ctx, stem, &overrides, "run")?;
    let path = run.out_dir.join("gauges.csv");
    let table = oilsph_io::gauges::read(&path).with_context(|| format!("{}", path.display()))?;
    let report = check(&run.case.spec, &table);
    let plots = report
        .plots
        .into_iter()
        .enumerate()
        .map(|(k, spec)| (format!("waves_{k}"), spec))
        .collect();
    Ok(Outcome {
        metrics: report.checks,
        plots,
        notes: vec![format!(
            "Gauges from `{}`; the metrics and their analysis windows are documented in `crates/oilsph-validate/src/wave_metrics.rs` and `docs/validation.md`.",
            path.display()
        )],
        runs: vec![run.info],
    })
}
