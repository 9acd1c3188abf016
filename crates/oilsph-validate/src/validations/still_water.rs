//! `still_water`: still water stays hydrostatic for 100 s, with both boundary models.
//!
//! Runs `cases/hydrostatic_tank.toml` (H = 0.5 m deep, 1 m wide, started hydrostatic, the
//! defaults of the physics, the Shepard filter included) to t = 100 s at dx = 0.025 m, once
//! with dynamic boundary particles (the case's 2 layers) and once with Adami walls (4
//! layers, as their docs ask). The 2 s `hydrostatic` check cannot see a slow drift: a
//! Shepard filter that is not neutral for a hydrostatic field once took 24% off the
//! pressure gradient in 100 s. Every snapshot (each second) gets a least-squares fit
//! P = P_bed − G (y − bed) over the interior fluid (away from the side walls by a fifth of
//! the width, every depth); the metrics are the fit's G over ρ0 g (within 2%) and its bed
//! pressure P_bed over ρ0 g H (within 3%), both averaged over the last 10 s, and the largest
//! departure of G in any snapshot from 10 s to the end (within 2%). `--quick`:
//! dx = 0.05 m to 20 s, the same tolerances.

use super::hydrostatic::{outside, Tank};
use crate::{
    non_empty, run_shipped, snapshot_states, Context, Entry, Metric, Outcome, PlotSpec, Series,
};
use oilsph_core::waves::analysis::linear_fit;
use oilsph_io::state::ParticleState;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "still_water",
    summary: "Still water for 100 s at dx = 0.025 m, dynamic and Adami walls: dP/dy within 2% of rho0 g, bed pressure within 3% of rho0 g H",
    run,
};

const CASE: &str = "hydrostatic_tank";
/// Full run: dx (m) and end time (s).
pub const FULL: (f64, f64) = (0.025, 100.0);
/// `--quick`: dx (m) and end time (s).
pub const QUICK: (f64, f64) = (0.05, 20.0);
/// Snapshot interval (s).
pub const INTERVAL: f64 = 1.0;
/// The averages are over the snapshots of this last stretch of the run (s).
pub const LAST: f64 = 10.0;
/// The start-up (s) left out of the largest departure: released from the hydrostatic
/// lattice, the gradient overshoots by about 3% in the first seconds and relaxes over tens
/// of seconds (1.7% at 10 s at dx = 0.025 m, 1.8% at dx = 0.05 m).
pub const SETTLE: f64 = 10.0;
/// Relative tolerance of the pressure gradient.
pub const GRADIENT_TOLERANCE: f64 = 0.02;
/// Relative tolerance of the bed pressure.
pub const BED_TOLERANCE: f64 = 0.03;
/// Largest departure of the gradient allowed at any time after [`SETTLE`].
pub const WORST_TOLERANCE: f64 = 0.02;

/// A least-squares line P = bed_pressure − gradient (y − bed) through the interior fluid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// −dP/dy (Pa/m).
    pub gradient: f64,
    /// The line's pressure at the bed (Pa).
    pub bed_pressure: f64,
}

/// The fit over the interior fluid particles of `s`, or `None` with fewer than 3 or no
/// spread in height.
pub fn fit(s: &ParticleState, tank: &Tank) -> Option<Fit> {
    let (ys, ps): (Vec<f64>, Vec<f64>) = (0..s.len())
        .filter(|&i| s.is_fluid(i) && s.pos[i][0] > tank.x_lo && s.pos[i][0] < tank.x_hi)
        .map(|i| (s.pos[i][1] - tank.bed, s.press[i]))
        .unzip();
    if ys.len() < 3 {
        return None;
    }
    let (slope, intercept) = linear_fit(&ys, &ps)?;
    Some(Fit {
        gradient: -slope,
        bed_pressure: intercept,
    })
}

/// One boundary model's run: the fits over time and the metrics.
struct ModelResult {
    gradient: Vec<(f64, f64)>,
    bed: Vec<(f64, f64)>,
    metrics: Vec<Metric>,
    info: crate::RunInfo,
}

fn mean(v: &[(f64, f64)], from: f64) -> f64 {
    let w: Vec<f64> = v.iter().filter(|p| p.0 >= from).map(|p| p.1).collect();
    if w.is_empty() {
        f64::NAN
    } else {
        w.iter().sum::<f64>() / w.len() as f64
    }
}

fn run_model(
    ctx: &Context,
    model: &str,
    layers: u32,
    dx: f64,
    end: f64,
) -> anyhow::Result<ModelResult> {
    let run = run_shipped(
        ctx,
        CASE,
        &[
            format!("resolution.dx={dx:?}"),
            format!("time.end={end:?}"),
            format!("output.interval={INTERVAL:?}"),
            format!("physics.boundary=\"{model}\""),
            format!("walls.0.layers={layers}"),
            // Room for 4 layers at any dx up to 0.05 m.
            "domain.min=[-0.3, -0.3]".into(),
            "domain.max=[1.3, 0.9]".into(),
        ],
        model,
    )?;
    let tank = Tank::from_case(&run.case)?;
    let rho_g = tank.rho_g;
    let states = non_empty(
        snapshot_states(&run, 0.0, f64::INFINITY)?,
        "still-water snapshots",
    )?;
    let mut gradient = Vec::new();
    let mut bed = Vec::new();
    for s in &states {
        if let Some(f) = fit(s, &tank) {
            gradient.push((s.time, f.gradient / rho_g));
            bed.push((s.time, f.bed_pressure / (rho_g * tank.depth)));
        }
    }
    let t_end = states.last().map_or(end, |s| s.time);
    let from = t_end - LAST + 1e-9;
    let worst = gradient
        .iter()
        .filter(|p| p.0 >= SETTLE)
        .map(|p| (p.1 - 1.0).abs())
        .fold(f64::NAN, f64::max);
    let out = outside(states.last().expect("non-empty"), &tank);
    let label = |what: &str| format!("{model}_{what}");
    let metrics = vec![
        Metric::within_rel(
            &label("gradient"),
            &format!(
                "{model} walls: −dP/dy over ρ0 g, least squares over the interior fluid, mean over t ≥ {:.0} s (±{}%)",
                t_end - LAST,
                GRADIENT_TOLERANCE * 100.0
            ),
            mean(&gradient, from),
            1.0,
            GRADIENT_TOLERANCE,
            "",
        ),
        Metric::within_rel(
            &label("bed_pressure"),
            &format!(
                "{model} walls: the fit's pressure at the bed over ρ0 g H, mean over t ≥ {:.0} s (±{}%)",
                t_end - LAST,
                BED_TOLERANCE * 100.0
            ),
            mean(&bed, from),
            1.0,
            BED_TOLERANCE,
            "",
        ),
        Metric::at_most(
            &label("gradient_worst"),
            &format!("{model} walls: largest |−dP/dy / (ρ0 g) − 1| of any snapshot at t ≥ {SETTLE} s"),
            worst,
            WORST_TOLERANCE,
            "",
        ),
        Metric::at_most(
            &label("fluid_outside_tank"),
            &format!("{model} walls: fluid particles outside the tank at the end"),
            out as f64,
            0.0,
            "",
        ),
    ];
    Ok(ModelResult {
        gradient,
        bed,
        metrics,
        info: run.info,
    })
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let (dx, end) = if ctx.quick { QUICK } else { FULL };
    let dx = ctx.dx_or(dx);
    let models = [("dynamic", 2), ("adami", 4)];
    let mut results = Vec::new();
    for (model, layers) in models {
        results.push(run_model(ctx, model, layers, dx, end)?);
    }
    let mut metrics = Vec::new();
    let mut runs = Vec::new();
    let mut grad_series = Vec::new();
    let mut bed_series = Vec::new();
    for ((model, _), r) in models.iter().zip(results) {
        metrics.extend(r.metrics);
        runs.push(r.info);
        grad_series.push(Series::line(format!("{model} walls"), r.gradient));
        bed_series.push(Series::line(format!("{model} walls"), r.bed));
    }
    let band = |v: f64| vec![(0.0, v), (end, v)];
    grad_series.push(Series::line(
        format!("±{}%", GRADIENT_TOLERANCE * 100.0),
        band(1.0 + GRADIENT_TOLERANCE),
    ));
    grad_series.push(Series::line("", band(1.0 - GRADIENT_TOLERANCE)));
    bed_series.push(Series::line(
        format!("±{}%", BED_TOLERANCE * 100.0),
        band(1.0 + BED_TOLERANCE),
    ));
    bed_series.push(Series::line("", band(1.0 - BED_TOLERANCE)));
    let notes = vec![
        format!(
            "Still water H = 0.5 m deep in a tank 1 m wide, started hydrostatic, dx = {dx} m, run to t = {end} s with the default physics of the case (Shepard filter every 30 steps in its hydrostatic form, Fourtakas density diffusion, α = 0.1), once with dynamic boundary particles (2 layers) and once with Adami walls (4 layers)."
        ),
        "Each snapshot (every second) gets a least-squares line P = P_bed − G (y − bed) over the fluid particles at 0.2 m < x < 0.8 m and every depth. Reference: hydrostatics, G = ρ0 g and P_bed = ρ0 g H with the nominal depth H (the column's compression, ρ0 g H/(ρ0 c0²) of H, and the dynamic walls' gap of a fraction of dx raise P_bed by well under 3%).".into(),
        "With the plain Shepard filter (physics.shepard_hydrostatic = false) the dynamic-wall run at dx = 0.05 m fell to G = 0.95 ρ0 g at 10 s, 0.86 at 30 s and 0.76 at 100 s.".into(),
    ];
    let plots = vec![
        (
            "pressure_gradient".into(),
            PlotSpec {
                title: format!("Still water: −dP/dy over ρ0 g (dx = {dx} m)"),
                x_label: "t (s)".into(),
                y_label: "−dP/dy / (ρ0 g)".into(),
                series: grad_series,
            },
        ),
        (
            "bed_pressure".into(),
            PlotSpec {
                title: format!("Still water: pressure at the bed over ρ0 g H (dx = {dx} m)"),
                x_label: "t (s)".into(),
                y_label: "P_bed / (ρ0 g H)".into(),
                series: bed_series,
            },
        ),
    ];
    Ok(Outcome {
        metrics,
        plots,
        notes,
        runs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TANK: Tank = Tank {
        bed: 0.0,
        depth: 0.5,
        x_lo: 0.2,
        x_hi: 0.8,
        left: 0.0,
        right: 1.0,
        rho_g: 9810.0,
    };

    fn lattice(dx: f64, p: impl Fn(f64, f64) -> f64) -> ParticleState {
        let mut s = ParticleState::default();
        for i in 0..(1.0 / dx).round() as usize {
            for j in 0..(0.5 / dx).round() as usize {
                let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                s.pos.push([x, y]);
                s.vel.push([0.0; 2]);
                s.rho.push(1000.0);
                s.press.push(p(x, y));
                s.phase.push(0);
                s.kind.push(0);
                s.body.push(-1);
            }
        }
        s
    }

    #[test]
    fn the_fit_recovers_hydrostatics_and_ignores_the_side_walls() {
        // Hydrostatic in the interior; near the side walls a pressure that a fit over the
        // whole width would see.
        let s = lattice(0.025, |x, y| {
            let side = if !(0.15..=0.85).contains(&x) {
                3000.0 * y
            } else {
                0.0
            };
            9810.0 * (0.5 - y) + side
        });
        let f = fit(&s, &TANK).unwrap();
        assert!((f.gradient / 9810.0 - 1.0).abs() < 1e-9, "{f:?}");
        assert!(
            (f.bed_pressure / (9810.0 * 0.5) - 1.0).abs() < 1e-9,
            "{f:?}"
        );
    }

    #[test]
    fn a_flattened_profile_is_seen() {
        // The faulty filter's state: 0.76 ρ0 g with the top rows over-pressured.
        let s = lattice(0.025, |_, y| 0.76 * 9810.0 * (0.5 - y) + 600.0);
        let f = fit(&s, &TANK).unwrap();
        assert!((f.gradient / 9810.0 - 0.76).abs() < 1e-9, "{f:?}");
        assert!(f.bed_pressure / (9810.0 * 0.5) < 0.97, "{f:?}");
    }

    #[test]
    fn too_few_particles_give_no_fit() {
        let mut s = lattice(0.25, |_, _| 0.0);
        s.pos.iter_mut().for_each(|p| p[1] = 0.1);
        assert_eq!(fit(&s, &TANK), None);
    }
}
