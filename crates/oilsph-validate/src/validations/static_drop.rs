//! `static_drop`: a circular oil drop at rest in water without gravity: the pressure jump
//! across its interface against Laplace's law Δp = σ / R (2D), and the spurious currents.
//!
//! Runs `cases/static_drop.toml` (phases `water` and `oil`, the oil region a circle with
//! `center` and `radius`, σ the case's `interfaces[0].surface_tension`) to its end time and
//! reads the final state. Δp = mean pressure of the oil particles with |r − c| < 0.5 R minus
//! that of the water particles with 1.5 R < |r − c| < 2.5 R farther than 3 dx from any wall
//! particle; it must lie within 10% of σ/R. The largest fluid speed at the end must stay
//! below 10% of the capillary velocity scale √(σ / (ρ_w R)).
//! (The issue asks only to report the spurious currents; the 10% bound is a sanity limit.)

use crate::report::fmt_num;
use crate::{
    final_state, input_error, phase_index, phase_rho0, region, run_shipped, Context, Entry, Metric,
    Outcome, PlotSpec, Series,
};
use oilsph_core::case::ShapeKind;
use oilsph_io::state::ParticleState;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "static_drop",
    summary: "Oil drop at rest in water, no gravity: pressure jump vs Laplace sigma/R (10%), spurious velocities",
    run,
};

const CASE: &str = "static_drop";
/// Relative tolerance of the pressure jump.
pub const TOLERANCE: f64 = 0.10;
/// Spurious velocity limit as a fraction of √(σ / (ρ_w R)).
pub const SPURIOUS: f64 = 0.10;
/// Water particles closer than this many dx to a wall particle are left out.
pub const WALL_CLEARANCE: f64 = 3.0;

/// The drop, from the case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drop {
    /// Centre (m).
    pub c: [f64; 2],
    /// Radius R (m).
    pub r: f64,
    /// Surface tension σ (N/m).
    pub sigma: f64,
    /// Water density (kg/m³).
    pub rho_w: f64,
    /// Phase index of the oil.
    pub oil: u8,
    /// Phase index of the water.
    pub water: u8,
}

impl Drop {
    /// Laplace's pressure jump σ / R in 2D (Pa).
    pub fn laplace(&self) -> f64 {
        self.sigma / self.r
    }

    /// Capillary velocity scale √(σ / (ρ_w R)) (m/s).
    pub fn velocity_scale(&self) -> f64 {
        (self.sigma / (self.rho_w * self.r)).sqrt()
    }
}

/// What [`pressure_jump`] finds.
#[derive(Clone, Debug, PartialEq)]
pub struct Jump {
    /// Mean pressure inside (Pa).
    pub p_in: f64,
    /// Mean pressure outside (Pa).
    pub p_out: f64,
    /// Oil particles averaged.
    pub n_in: usize,
    /// Water particles averaged.
    pub n_out: usize,
}

impl Jump {
    /// Δp = p_in − p_out (Pa).
    pub fn dp(&self) -> f64 {
        self.p_in - self.p_out
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The pressure jump of the state `s` (a pure function of the particles).
pub fn pressure_jump(s: &ParticleState, d: &Drop, dx: f64) -> Jump {
    let walls: Vec<[f64; 2]> = (0..s.len())
        .filter(|&i| !s.is_fluid(i))
        .map(|i| s.pos[i])
        .collect();
    let clear = WALL_CLEARANCE * dx;
    let (mut sin, mut nin, mut sout, mut nout) = (0.0, 0usize, 0.0, 0usize);
    for i in 0..s.len() {
        if !s.is_fluid(i) {
            continue;
        }
        let r = dist(s.pos[i], d.c);
        if s.phase[i] == d.oil && r < 0.5 * d.r {
            sin += s.press[i];
            nin += 1;
        } else if s.phase[i] == d.water
            && r > 1.5 * d.r
            && r < 2.5 * d.r
            && walls.iter().all(|&w| dist(w, s.pos[i]) >= clear)
        {
            sout += s.press[i];
            nout += 1;
        }
    }
    let mean = |s: f64, n: usize| if n > 0 { s / n as f64 } else { f64::NAN };
    Jump {
        p_in: mean(sin, nin),
        p_out: mean(sout, nout),
        n_in: nin,
        n_out: nout,
    }
}

/// The largest speed of the fluid particles (m/s).
pub fn max_fluid_speed(s: &ParticleState) -> f64 {
    (0..s.len())
        .filter(|&i| s.is_fluid(i))
        .map(|i| s.vel[i][0].hypot(s.vel[i][1]))
        .fold(0.0, f64::max)
}

/// The metrics of a final state.
pub fn metrics(s: &ParticleState, d: &Drop, dx: f64) -> (Vec<Metric>, Jump) {
    let j = pressure_jump(s, d, dx);
    let vmax = max_fluid_speed(s);
    let m = vec![
        Metric::within_rel(
            "pressure_jump",
            &format!(
                "mean P of {} oil particles with |r−c| < 0.5R minus that of {} water particles with 1.5R < |r−c| < 2.5R (≥ 3 dx from walls), vs Laplace σ/R (±10%)",
                j.n_in, j.n_out
            ),
            j.dp(),
            d.laplace(),
            TOLERANCE,
            "Pa",
        ),
        Metric::at_most(
            "spurious_velocity",
            &format!(
                "largest fluid speed at the end, limit 10% of √(σ/(ρw R)) = {} m/s",
                fmt_num(d.velocity_scale())
            ),
            vmax,
            SPURIOUS * d.velocity_scale(),
            "m/s",
        ),
    ];
    (m, j)
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let run = run_shipped(ctx, CASE, &[], "run")?;
    let case = &run.case;
    let sigma = case
        .spec
        .interfaces
        .first()
        .map(|i| i.surface_tension)
        .filter(|s| *s > 0.0)
        .ok_or_else(|| {
            input_error(format!(
                "cases/{CASE}.toml: interfaces[0].surface_tension must be positive (the drop's σ, N/m)"
            ))
        })?;
    let oil = region(case, "oil", ShapeKind::Circle)?;
    let d = Drop {
        c: oil.center.unwrap_or_default(),
        r: oil.radius.unwrap_or_default(),
        sigma,
        rho_w: phase_rho0(case, "water")?,
        oil: phase_index(case, "oil")? as u8,
        water: phase_index(case, "water")? as u8,
    };
    let dx = case.spec.resolution.dx;
    let state = final_state(&run)?;
    let (metrics, j) = metrics(&state, &d, dx);
    let notes = vec![
        format!(
            "Oil drop R = {} m at ({}, {}), σ = {} N/m (from `interfaces[0].surface_tension`), ρw = {} kg/m³, dx = {dx} m, final state at t = {} s. Laplace (2D): Δp = σ/R = {} Pa; measured p_in = {} Pa, p_out = {} Pa.",
            d.r, d.c[0], d.c[1], d.sigma, d.rho_w, fmt_num(state.time),
            fmt_num(d.laplace()), fmt_num(j.p_in), fmt_num(j.p_out)
        ),
        "The inner average stays inside half the radius and the outer one starts at 1.5 R, away from the interface where the smoothed colour and the pressure change over about 2h.".into(),
    ];
    // Scatter of P against the distance from the centre, per phase, with the Laplace step
    // from the measured outer pressure.
    let mut oil_pts = Vec::new();
    let mut water_pts = Vec::new();
    let mut r_max: f64 = 0.0;
    for i in 0..state.len() {
        if !state.is_fluid(i) {
            continue;
        }
        let r = dist(state.pos[i], d.c);
        r_max = r_max.max(r);
        if state.phase[i] == d.oil {
            oil_pts.push((r, state.press[i]));
        } else if state.phase[i] == d.water {
            water_pts.push((r, state.press[i]));
        }
    }
    let base = if j.p_out.is_finite() { j.p_out } else { 0.0 };
    let step = vec![
        (0.0, base + d.laplace()),
        (d.r, base + d.laplace()),
        (d.r, base),
        (r_max.max(2.5 * d.r), base),
    ];
    let plot = PlotSpec {
        title: format!("Static drop: pressure against radius (dx = {dx} m)"),
        x_label: "distance from the drop centre |r − c| (m)".into(),
        y_label: "pressure (Pa)".into(),
        series: vec![
            Series::markers("oil particles", oil_pts),
            Series::markers("water particles", water_pts),
            Series::line("Laplace: p_out + σ/R inside", step),
        ],
    };
    Ok(Outcome {
        metrics,
        plots: vec![("pressure_vs_radius".into(), plot)],
        notes,
        runs: vec![run.info],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: Drop = Drop {
        c: [0.5, 0.5],
        r: 0.1,
        sigma: 0.5,
        rho_w: 1000.0,
        oil: 1,
        water: 0,
    };

    /// A lattice over [0, 1]², oil inside R; a wall row at y < 0.02.
    fn state(dx: f64, p_in: f64, p_out: f64, v: f64) -> ParticleState {
        let mut s = ParticleState::default();
        let n = (1.0 / dx).round() as usize;
        for i in 0..n {
            for j in 0..n {
                let p = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
                let wall = p[1] < 0.02;
                let inside = dist(p, D.c) < D.r;
                s.pos.push(p);
                s.vel.push([v, 0.0]);
                s.rho.push(1000.0);
                s.press.push(if inside { p_in } else { p_out });
                s.phase.push(if inside { D.oil } else { D.water });
                s.kind.push(if wall { 1 } else { 0 });
            }
        }
        s
    }

    #[test]
    fn the_laplace_jump_passes() {
        let dx = 0.01;
        let s = state(dx, 100.0 + D.laplace(), 100.0, 0.001);
        let (m, j) = metrics(&s, &D, dx);
        assert!((j.dp() - D.laplace()).abs() < 1e-9, "{j:?}");
        assert!(j.n_in > 50 && j.n_out > 300, "{j:?}");
        assert!(m.iter().all(|m| m.pass), "{m:#?}");
    }

    #[test]
    fn a_wrong_jump_or_fast_currents_fail() {
        let dx = 0.01;
        let s = state(dx, 100.0 + 0.8 * D.laplace(), 100.0, 0.0);
        assert!(!metrics(&s, &D, dx).0[0].pass);
        // The limit is 0.10 · √(0.5 / 100) ≈ 0.0071 m/s.
        let s = state(dx, 100.0 + D.laplace(), 100.0, 0.01);
        let (m, _) = metrics(&s, &D, dx);
        assert!(m[0].pass && !m[1].pass);
    }

    #[test]
    fn water_near_walls_is_left_out() {
        let dx = 0.01;
        // A drop near the bottom wall: part of the outer annulus is within 3 dx of it.
        let d = Drop { c: [0.5, 0.2], ..D };
        let mut s = state(dx, 0.0, 100.0, 0.0);
        for i in 0..s.len() {
            if s.kind[i] == 0 && s.pos[i][1] < 0.04 {
                s.press[i] = 1e6; // would spoil the outer mean
            }
        }
        let j = pressure_jump(&s, &d, dx);
        assert_eq!(j.p_out, 100.0, "{j:?}");
    }
}
