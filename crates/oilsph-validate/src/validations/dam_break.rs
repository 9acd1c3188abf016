//! `dam_break`: the surge front of the 2D dam break against Martin & Moyce (1952).
//!
//! Runs `cases/dam_break_2d.toml` (a water column a = 1 m wide, 2a high) to t = 0.4 s at
//! dx = 0.02 m (`--quick`: 0.04 m) and follows the front from the snapshots: the largest x of
//! the water particles within 0.1 a of the bed, plus dx/2 (the edge of the particle's
//! volume, so that Z(0) = 1 as in the experiment). In nondimensional form Z = x/a against
//! T = t √(2g/a), compared at every snapshot (T > 0, inside the reference's range) with the
//! experiment interpolated linearly: the largest relative error must stay below 20%.

use crate::diagnostics_of;
use crate::stats::{self, Curve};
use crate::{
    gravity, non_empty, parse_table, reference, reference_header, region, run_shipped,
    snapshot_states, Context, Entry, Metric, Outcome, PlotSpec, Series,
};
use anyhow::Context as _;
use oilsph_core::case::ShapeKind;
use oilsph_io::state::ParticleState;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "dam_break",
    summary: "2D dam break (single phase): surge front Z(T) against Martin & Moyce (1952), max relative error <= 20%",
    run,
};

const CASE: &str = "dam_break_2d";
/// End time (s).
pub const END: f64 = 0.4;
/// Default dx (m), and with `--quick`.
pub const DX: f64 = 0.02;
/// `--quick` dx (m).
pub const DX_QUICK: f64 = 0.04;
/// Particles count as the front within this fraction of the column width above the bed.
pub const BAND: f64 = 0.1;
/// Tolerance of the largest relative front error.
pub const TOLERANCE: f64 = 0.20;
const REFERENCE: &str = "martin_moyce_1952_n2_2.csv";

/// The front: the largest x of fluid particles with y < `y_max`; `None` when there is none.
pub fn front_position(s: &ParticleState, y_max: f64) -> Option<f64> {
    (0..s.len())
        .filter(|&i| s.is_fluid(i) && s.pos[i][1] < y_max)
        .map(|i| s.pos[i][0])
        .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))))
}

/// The largest relative error |Z − Z_ref(T)| / Z_ref(T) of `ours` (T, Z) against
/// `reference`, over our points with T > 0 inside the reference's range; with the T where
/// it occurs and the number of points compared. `None` when no point is comparable.
pub fn max_relative_error(ours: &Curve, reference: &Curve) -> Option<(f64, f64, usize)> {
    let mut worst: Option<(f64, f64)> = None;
    let mut n = 0;
    for &(t, z) in ours {
        if t <= 0.0 {
            continue;
        }
        let Some(r) = stats::interp(reference, t) else {
            continue;
        };
        n += 1;
        let e = ((z - r) / r).abs();
        if worst.is_none_or(|(w, _)| e > w || e.is_nan()) {
            worst = Some((e, t));
        }
    }
    worst.map(|(e, t)| (e, t, n))
}

/// The header line of a reference file that starts with `prefix`, without it.
pub(crate) fn header_line(text: &str, prefix: &str) -> String {
    reference_header(text)
        .into_iter()
        .find_map(|l| {
            l.strip_prefix(prefix)
                .map(|r| format!("{}.", r.trim_end_matches('.')))
        })
        .unwrap_or_default()
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let dx = ctx.dx_or(if ctx.quick { DX_QUICK } else { DX });
    let run = run_shipped(
        ctx,
        CASE,
        &[format!("resolution.dx={dx:?}"), format!("time.end={END:?}")],
        "run",
    )?;
    let water = region(&run.case, "water", ShapeKind::Rectangle)?;
    let (min, max) = (water.min.unwrap_or_default(), water.max.unwrap_or_default());
    let a = max[0] - min[0];
    let height = max[1] - min[1];
    let g = gravity(&run.case);
    let scale_t = (2.0 * g / a).sqrt();

    let states = non_empty(
        snapshot_states(&run, 0.0, f64::INFINITY)?,
        "dam_break snapshots",
    )?;
    let mut raw = Vec::new();
    for s in &states {
        if let Some(x) = front_position(s, min[1] + BAND * a) {
            raw.push((s.time, x));
        }
    }
    let nd = |shift: f64| -> Vec<(f64, f64)> {
        raw.iter()
            .map(|&(t, x)| (t * scale_t, (x + shift - min[0]) / a))
            .collect()
    };
    let ours = nd(0.5 * dx);
    let ours_centres = nd(0.0);
    let ref_text = reference(REFERENCE)?;
    let reference = parse_table(ref_text, REFERENCE)?.curve("T", "Z")?;

    let (err, t_err, n) = max_relative_error(&ours, &reference).unwrap_or((f64::NAN, 0.0, 0));
    let err_c = max_relative_error(&ours_centres, &reference).map_or(f64::NAN, |e| e.0);
    let mut metrics = vec![Metric::at_most(
        "front_max_rel_error",
        &format!(
            "largest |Z − Z_MM(T)| / Z_MM(T) over {n} snapshots with 0 < T ≤ {:.2} (worst at T = {t_err:.2})",
            (END * scale_t).min(reference.last().map_or(0.0, |p| p.0))
        ),
        err,
        TOLERANCE,
        "",
    )];
    let count = run
        .diagnostics
        .col("water_count")
        .with_context(|| diagnostics_of(&run))?;
    let lost =
        count.first().copied().unwrap_or(f64::NAN) - count.last().copied().unwrap_or(f64::NAN);
    metrics.push(Metric::at_most(
        "particles_lost",
        "water particles at the start minus at the end (a particle leaving the domain is taken out of the run, and counts here)",
        lost,
        0.0,
        "",
    ));
    let z_end = ours.last().map_or(f64::NAN, |p| p.1);
    metrics.push(Metric::info(
        "front_at_end",
        &format!("front Z = x/a at t = {END} s (T = {:.3})", END * scale_t),
        z_end,
        "",
    ));

    let mut notes = vec![
        format!(
            "Water column a = {a} m wide and {height} m high (n² = {:.2}; the experiment has n² = 2), g = {g} m/s², run to t = {END} s (T = {:.2}) at dx = {dx} m. The front is the largest x of the water particles less than {BAND} a = {:.3} m above the bed, plus dx/2 (the edge of the particle's volume, so that Z(0) = 1 as in the experiment), taken at every snapshot ({} snapshots).",
            height / a,
            END * scale_t,
            BAND * a,
            states.len()
        ),
        format!(
            "With the particle centres instead (no dx/2), the largest relative error is {:.3} (against {:.3} with dx/2).",
            err_c, err
        ),
        format!(
            "Reference (`data/reference/{REFERENCE}`): {} {} The experimental front lags numerical ones at early times (the gate is removed in a finite time), which is why the tolerance is 20%.",
            header_line(ref_text, "Paper: "),
            header_line(ref_text, "Data source: "),
        ),
    ];
    if (height / a - 2.0).abs() > 1e-9 {
        notes.push(format!(
            "**Warning:** the column has n² = {:.3}, not the experiment's 2.",
            height / a
        ));
    }
    let plot = PlotSpec {
        title: format!("Dam break surge front (dx = {dx} m)"),
        x_label: "T = t √(2g/a)".into(),
        y_label: "Z = x/a".into(),
        series: vec![
            Series::line("oilsph (front + dx/2)", ours),
            Series::markers("Martin & Moyce (1952), n² = 2", reference),
        ],
    };
    Ok(Outcome {
        metrics,
        plots: vec![("front".into(), plot)],
        notes,
        runs: vec![run.info],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(points: &[([f64; 2], u8)]) -> ParticleState {
        ParticleState {
            pos: points.iter().map(|p| p.0).collect(),
            vel: vec![[0.0; 2]; points.len()],
            rho: vec![1000.0; points.len()],
            press: vec![0.0; points.len()],
            phase: vec![0; points.len()],
            kind: points.iter().map(|p| p.1).collect(),
            body: points.iter().map(|p| p.1 as i32 - 1).collect(),
            time: 0.0,
        }
    }

    #[test]
    fn front_is_the_rightmost_fluid_particle_near_the_bed() {
        let s = state(&[
            ([0.5, 0.05], 0),
            ([1.2, 0.02], 0),
            ([3.0, 0.5], 0),  // too high
            ([3.5, 0.01], 1), // a wall particle
        ]);
        assert_eq!(front_position(&s, 0.1), Some(1.2));
        assert_eq!(front_position(&s, 0.0), None);
    }

    #[test]
    fn relative_error_against_the_experiment() {
        let reference = [(0.0, 1.0), (1.0, 1.4), (2.0, 2.2)];
        // On the reference: zero error.
        let exact = [(0.0, 1.0), (0.5, 1.2), (1.0, 1.4), (1.5, 1.8)];
        let (e, _, n) = max_relative_error(&exact, &reference).unwrap();
        assert!(e < 1e-12 && n == 3, "T = 0 is left out");
        // 25% ahead at T = 1: fails the 20% tolerance.
        let ahead = [(0.5, 1.2), (1.0, 1.75), (3.0, 9.0)];
        let (e, t, n) = max_relative_error(&ahead, &reference).unwrap();
        assert!(
            (e - 0.25).abs() < 1e-12 && t == 1.0 && n == 2,
            "{e} {t} {n}"
        );
        assert!(!Metric::at_most("f", "", e, TOLERANCE, "").pass);
        assert!(max_relative_error(&[(5.0, 1.0)], &reference).is_none());
    }
}
