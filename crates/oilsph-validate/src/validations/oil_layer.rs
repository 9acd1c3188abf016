//! `oil_layer`: a layer of oil at rest on water must stay a layer at rest.
//!
//! Runs `cases/oil_layer.toml` (phases `water` and `oil`): the water rectangle `fluid[0]`
//! below, its top the interface y_i = `fluid[0].max[1]`, the oil rectangle above. Checks that
//! no particle ends on the wrong side (oil below y_i − dx/2, water above y_i + dx/2), that the
//! interface never moves by more than dx (y_i − `oil_ymin` and `water_ymax` − y_i from the
//! diagnostics) and that the flow settles: the final kinetic energy per unit mass, as an rms
//! speed √(2 E_k / M), below 1% of √(g · depth), depth the height of both layers.
//!
//! Needs the diagnostics columns `t`, `kinetic_energy`, `water_mass`, `oil_mass`,
//! `water_ymax`, `oil_ymin`.

use crate::diagnostics_of;
use crate::report::fmt_num;
use crate::{
    final_state, gravity, phase_index, region, run_shipped, Context, Entry, Metric, Outcome,
    PlotSpec, Series, Table,
};
use anyhow::Context as _;
use oilsph_core::case::ShapeKind;
use oilsph_io::state::ParticleState;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "oil_layer",
    summary: "Oil layer at rest on water: nobody crosses the interface, it moves < dx, the flow settles (rms speed < 1% sqrt(g depth))",
    run,
};

const CASE: &str = "oil_layer";
/// The interface may move by this many dx.
pub const EXCURSION: f64 = 1.0;
/// Limit of the final rms speed as a fraction of √(g · depth).
pub const RMS: f64 = 0.01;

/// The layers, from the case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layers {
    /// Interface height y_i (m).
    pub y_i: f64,
    /// Height of both layers, bottom of the water to top of the oil (m).
    pub depth: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Phase index of the water.
    pub water: u8,
    /// Phase index of the oil.
    pub oil: u8,
}

/// Particles on the wrong side at the end: (oil below y_i − dx/2, water above y_i + dx/2).
pub fn wrong_side(s: &ParticleState, l: &Layers, dx: f64) -> (usize, usize) {
    let (mut oil, mut water) = (0, 0);
    for i in 0..s.len() {
        if !s.is_fluid(i) {
            continue;
        }
        let y = s.pos[i][1];
        if s.phase[i] == l.oil && y < l.y_i - 0.5 * dx {
            oil += 1;
        } else if s.phase[i] == l.water && y > l.y_i + 0.5 * dx {
            water += 1;
        }
    }
    (oil, water)
}

/// The interface over time, from the diagnostics.
#[derive(Clone, Debug, PartialEq)]
pub struct Excursion {
    /// Worst max(y_i − oil_ymin, water_ymax − y_i) over time (m).
    pub worst: f64,
    /// Its time (s).
    pub t_worst: f64,
    /// (t, oil_ymin).
    pub oil_min: Vec<(f64, f64)>,
    /// (t, water_ymax).
    pub water_max: Vec<(f64, f64)>,
}

/// The worst interface excursion over time, max(y_i − oil_ymin, water_ymax − y_i).
pub fn excursion(diag: &Table, l: &Layers) -> anyhow::Result<Excursion> {
    let oil_min = diag.curve("t", "oil_ymin")?;
    let water_max = diag.curve("t", "water_ymax")?;
    let (t_worst, worst) = oil_min
        .iter()
        .zip(&water_max)
        .map(|(&(t, o), &(_, w))| (t, (l.y_i - o).max(w - l.y_i)))
        .fold((f64::NAN, f64::NAN), |best, p| {
            if best.1.is_nan() || p.1 > best.1 {
                p
            } else {
                best
            }
        });
    Ok(Excursion {
        worst,
        t_worst,
        oil_min,
        water_max,
    })
}

/// The final rms speed √(2 E_k / M) of the fluid (m/s).
pub fn final_rms_speed(diag: &Table) -> anyhow::Result<f64> {
    let ke = diag.col("kinetic_energy")?;
    let mw = diag.col("water_mass")?;
    let mo = diag.col("oil_mass")?;
    let Some(k) = ke.len().checked_sub(1) else {
        return Ok(f64::NAN);
    };
    Ok((2.0 * ke[k] / (mw[k] + mo[k])).sqrt())
}

/// The metrics (pure functions of the final state and the diagnostics).
pub fn metrics(
    s: &ParticleState,
    diag: &Table,
    l: &Layers,
    dx: f64,
) -> anyhow::Result<Vec<Metric>> {
    let (oil, water) = wrong_side(s, l, dx);
    let ex = excursion(diag, l)?;
    let (t_worst, worst) = (ex.t_worst, ex.worst);
    let rms = final_rms_speed(diag)?;
    let scale = (l.g * l.depth).sqrt();
    Ok(vec![
        Metric::at_most(
            "wrong_side_particles",
            &format!(
                "particles on the wrong side at the end: {oil} oil below y_i − dx/2, {water} water above y_i + dx/2"
            ),
            (oil + water) as f64,
            0.0,
            "",
        ),
        Metric::at_most(
            "interface_excursion",
            &format!(
                "worst over time of max(y_i − oil_ymin, water_ymax − y_i) (at t = {}), limit 1 dx",
                fmt_num(t_worst)
            ),
            worst,
            EXCURSION * dx,
            "m",
        ),
        Metric::at_most(
            "final_rms_speed",
            &format!(
                "√(2 E_k / M) of the fluid at the end, limit 1% of √(g · depth) = {} m/s",
                fmt_num(scale)
            ),
            rms,
            RMS * scale,
            "m/s",
        ),
    ])
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let run = run_shipped(ctx, CASE, &[], "run")?;
    let case = &run.case;
    let water = case
        .spec
        .fluid
        .first()
        .filter(|r| r.phase == "water" && r.shape == ShapeKind::Rectangle)
        .ok_or_else(|| anyhow::anyhow!("case {CASE}: fluid[0] must be the water rectangle"))?;
    let oil = region(case, "oil", ShapeKind::Rectangle)?;
    let (wmin, wmax) = (water.min.unwrap_or_default(), water.max.unwrap_or_default());
    let omax = oil.max.unwrap_or_default();
    let l = Layers {
        y_i: wmax[1],
        depth: omax[1] - wmin[1],
        g: gravity(case),
        water: phase_index(case, "water")? as u8,
        oil: phase_index(case, "oil")? as u8,
    };
    let dx = case.spec.resolution.dx;
    let state = final_state(&run)?;
    let metrics =
        metrics(&state, &run.diagnostics, &l, dx).with_context(|| diagnostics_of(&run))?;
    let Excursion {
        oil_min, water_max, ..
    } = excursion(&run.diagnostics, &l)?;
    let t_end = oil_min.last().map_or(case.spec.time.end, |p| p.0);
    let notes = vec![format!(
        "Interface y_i = {} m (top of `fluid[0]`), layers {} m deep in all, g = {} m/s², dx = {dx} m, to t = {} s. At rest the lowest oil particle sits dx/2 above y_i and the highest water particle dx/2 below it, so the excursion starts at −dx/2.",
        l.y_i, l.depth, l.g, fmt_num(t_end)
    )];
    let plot = PlotSpec {
        title: format!("Oil layer: interface particles (dx = {dx} m)"),
        x_label: "t (s)".into(),
        y_label: "height (m)".into(),
        series: vec![
            Series::line("lowest oil particle", oil_min),
            Series::line("highest water particle", water_max),
            Series::line("interface y_i", vec![(0.0, l.y_i), (t_end, l.y_i)]),
        ],
    };
    Ok(Outcome {
        metrics,
        plots: vec![("interface".into(), plot)],
        notes,
        runs: vec![run.info],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: Layers = Layers {
        y_i: 0.5,
        depth: 0.7,
        g: 9.81,
        water: 0,
        oil: 1,
    };

    fn state(dx: f64) -> ParticleState {
        let mut s = ParticleState::default();
        for j in 0..(0.7 / dx).round() as usize {
            let y = (j as f64 + 0.5) * dx;
            s.pos.push([0.5, y]);
            s.vel.push([0.0; 2]);
            s.rho.push(1000.0);
            s.press.push(0.0);
            s.phase.push(if y < L.y_i { L.water } else { L.oil });
            s.kind.push(0);
        }
        s
    }

    fn diag(dx: f64, drift: f64, ke: f64) -> Table {
        let rows = (0..=10)
            .map(|k| {
                let t = k as f64 * 0.1;
                let d = drift * t;
                vec![
                    t,
                    ke,
                    500.0,
                    140.0,
                    L.y_i + 0.5 * dx - d,
                    L.y_i - 0.5 * dx + d,
                ]
            })
            .collect();
        Table {
            columns: [
                "t",
                "kinetic_energy",
                "water_mass",
                "oil_mass",
                "oil_ymin",
                "water_ymax",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        }
    }

    #[test]
    fn a_layer_at_rest_passes() {
        let dx = 0.02;
        let m = metrics(&state(dx), &diag(dx, 0.0, 1e-6), &L, dx).unwrap();
        assert!(m.iter().all(|m| m.pass), "{m:#?}");
        assert!((m[1].value + 0.5 * dx).abs() < 1e-12);
    }

    #[test]
    fn crossing_moving_or_sloshing_fails() {
        let dx = 0.02;
        let mut s = state(dx);
        let k = s.phase.iter().position(|&p| p == L.oil).unwrap();
        s.pos[k][1] = L.y_i - 0.6 * dx;
        assert_eq!(wrong_side(&s, &L, dx), (1, 0));
        let m = metrics(&s, &diag(dx, 0.0, 1e-6), &L, dx).unwrap();
        assert!(!m[0].pass && m[1].pass && m[2].pass);
        // Interface drifting by 2 dx over the run.
        let m = metrics(&state(dx), &diag(dx, 0.04, 1e-6), &L, dx).unwrap();
        assert!(m[0].pass && !m[1].pass);
        assert!((m[1].value - (0.04 - 0.5 * dx)).abs() < 1e-12);
        // rms speed √(2·1/640) ≈ 0.056 m/s > 1% of √(9.81·0.7) ≈ 0.026 m/s.
        let m = metrics(&state(dx), &diag(dx, 0.0, 1.0), &L, dx).unwrap();
        assert!(m[1].pass && !m[2].pass);
    }

    #[test]
    fn missing_columns_are_named() {
        let t = Table {
            columns: vec!["t".into(), "oil_ymin".into()],
            rows: vec![],
        };
        assert!(excursion(&t, &L)
            .unwrap_err()
            .to_string()
            .contains("water_ymax"));
    }
}
