//! `poiseuille`: plane Poiseuille flow in a channel periodic in x, against the series
//! solution of the start-up flow (Morris, Fox & Zhu 1997, J. Comput. Phys. 136:214,
//! section 4.1 and their equation 21).
//!
//! Runs `cases/poiseuille.toml` (one phase between a bed and a lid, the first two walls,
//! horizontal, driven by `physics.gravity[0]`, periodic in x) to its end. At the snapshot
//! nearest [`EARLY`] of the end time (still accelerating) and at the end (steady), the fluid
//! particles are binned in rows of dx; each row's mean u is compared with
//!
//!   u(y, t) = F/(2ν) y (H − y) − Σₙ 4FH²/(νπ³(2n+1)³) sin((2n+1)πy/H) e^{−(2n+1)²π²νt/H²},
//!
//! y from the bed, ν = μ/ρ0. Pass: the largest row error within [`TOLERANCE`] of
//! u_max = F H²/(8ν) at both times.

use crate::report::fmt_num;
use crate::{
    final_state, non_empty, run_shipped, snapshot_states, Context, Entry, Metric, Outcome,
    PlotSpec, Series,
};
use anyhow::anyhow;
use oilsph_io::state::ParticleState;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "poiseuille",
    summary: "Plane Poiseuille flow, periodic in x, no-slip walls: u(y) vs the start-up series solution (3% of u_max) while accelerating and steady",
    run,
};

const CASE: &str = "poiseuille";
/// Largest row error as a fraction of u_max.
pub const TOLERANCE: f64 = 0.03;
/// The early comparison, as a fraction of the end time.
pub const EARLY: f64 = 0.1;

/// The channel, from the case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Channel {
    /// Height of the bed (m).
    pub bed: f64,
    /// Gap H between bed and lid (m).
    pub gap: f64,
    /// Kinematic viscosity ν (m²/s).
    pub nu: f64,
    /// Body force F along x (m/s²).
    pub force: f64,
}

impl Channel {
    /// u_max = F H²/(8ν) of the steady flow (m/s).
    pub fn u_max(&self) -> f64 {
        self.force * self.gap * self.gap / (8.0 * self.nu)
    }

    /// u (m/s) at height `y` above the bed at time `t` (s) after the start from rest.
    pub fn series(&self, y: f64, t: f64) -> f64 {
        let (h, nu, f) = (self.gap, self.nu, self.force);
        let pi = std::f64::consts::PI;
        let mut u = f / (2.0 * nu) * y * (h - y);
        for n in 0..200 {
            let m = (2 * n + 1) as f64;
            u -= 4.0 * f * h * h / (nu * pi.powi(3) * m.powi(3))
                * (m * pi * y / h).sin()
                * (-m * m * pi * pi * nu * t / (h * h)).exp();
        }
        u
    }

    /// The fluid's mean u in rows of `dx` across the gap: (y above the bed, u) of every row
    /// that holds a particle.
    pub fn profile(&self, s: &ParticleState, dx: f64) -> Vec<(f64, f64)> {
        let rows = (self.gap / dx).round().max(1.0) as usize;
        let (mut sum, mut n) = (vec![0.0; rows], vec![0usize; rows]);
        for i in (0..s.len()).filter(|&i| s.is_fluid(i)) {
            let y = s.pos[i][1] - self.bed;
            let k = ((y / dx).floor().max(0.0) as usize).min(rows - 1);
            sum[k] += s.vel[i][0];
            n[k] += 1;
        }
        (0..rows)
            .filter(|&k| n[k] > 0)
            .map(|k| ((k as f64 + 0.5) * dx, sum[k] / n[k] as f64))
            .collect()
    }

    /// The largest |u − series| over u_max of a profile at time `t`.
    pub fn worst(&self, profile: &[(f64, f64)], t: f64) -> f64 {
        profile
            .iter()
            .map(|&(y, u)| (u - self.series(y, t)).abs() / self.u_max())
            .fold(f64::NAN, f64::max)
    }
}

/// The channel of the case: bed and lid the first two walls (horizontal), ν of the first
/// phase, F the x component of gravity.
pub fn channel(case: &oilsph_io::case_file::LoadedCase) -> anyhow::Result<Channel> {
    let spec = &case.spec;
    let level = |k: usize| -> anyhow::Result<f64> {
        let w = spec
            .walls
            .get(k)
            .ok_or_else(|| anyhow!("case {CASE} needs a bed and a lid (walls 0 and 1)"))?;
        let y = w.points.first().map_or(f64::NAN, |p| p[1]);
        if w.points.iter().all(|p| p[1] == y) {
            Ok(y)
        } else {
            Err(anyhow!("case {CASE}: walls[{k}] is not horizontal"))
        }
    };
    let (a, b) = (level(0)?, level(1)?);
    let phase = spec
        .phases
        .first()
        .ok_or_else(|| anyhow!("case {CASE} has no phase"))?;
    Ok(Channel {
        bed: a.min(b),
        gap: (b - a).abs(),
        nu: phase.mu / phase.rho0,
        force: spec.physics.gravity[0],
    })
}

/// The metric of the profile at time `t`.
pub fn metric(c: &Channel, name: &str, profile: &[(f64, f64)], t: f64) -> Metric {
    Metric::at_most(
        name,
        &format!(
            "largest |u − series| of the rows over u_max = {} m/s at t = {} s, limit 3%",
            fmt_num(c.u_max()),
            fmt_num(t)
        ),
        c.worst(profile, t),
        TOLERANCE,
        "",
    )
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let run = run_shipped(ctx, CASE, &[], "run")?;
    let c = channel(&run.case)?;
    let dx = run.case.spec.resolution.dx;
    let end = final_state(&run)?;
    let t_early = EARLY * end.time;
    let early = non_empty(
        snapshot_states(&run, 0.5 * t_early, 1.5 * t_early)?,
        "the snapshots near the early time",
    )?;
    let early = early
        .into_iter()
        .min_by(|a, b| {
            (a.time - t_early)
                .abs()
                .total_cmp(&(b.time - t_early).abs())
        })
        .ok_or_else(|| anyhow!("no early snapshot"))?;
    let mut metrics = Vec::new();
    let mut series = Vec::new();
    for (name, s) in [
        ("early_profile_error", &early),
        ("steady_profile_error", &end),
    ] {
        let p = c.profile(s, dx);
        metrics.push(metric(&c, name, &p, s.time));
        let theory: Vec<(f64, f64)> = (0..=100)
            .map(|i| {
                let y = c.gap * i as f64 / 100.0;
                (c.series(y, s.time), y)
            })
            .collect();
        series.push(Series::line(
            format!("SPH, t = {} s", fmt_num(s.time)),
            p.iter().map(|&(y, u)| (u, y)).collect(),
        ));
        series.push(Series::line(
            format!("series, t = {} s", fmt_num(s.time)),
            theory,
        ));
    }
    let notes = vec![format!(
        "Gap H = {} m, ν = {} m²/s, F = {} m/s²: u_max = {} m/s, Re = u_max H/ν = {}; dx = {dx} m ({} rows across). Rows are dx high from the bed; the walls' no-slip line is the wall line (Adami's no-slip velocity in the laminar viscosity).",
        fmt_num(c.gap),
        fmt_num(c.nu),
        fmt_num(c.force),
        fmt_num(c.u_max()),
        fmt_num(c.u_max() * c.gap / c.nu),
        (c.gap / dx).round()
    )];
    Ok(Outcome {
        metrics,
        plots: vec![(
            "profile".into(),
            PlotSpec {
                title: format!("Poiseuille flow: u(y) (dx = {dx} m)"),
                x_label: "u (m/s)".into(),
                y_label: "y above the bed (m)".into(),
                series,
            },
        )],
        notes,
        runs: vec![run.info],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const C: Channel = Channel {
        bed: 0.0,
        gap: 1.0,
        nu: 0.1,
        force: 0.08,
    };

    #[test]
    fn the_series_starts_at_rest_and_ends_parabolic() {
        assert!((C.u_max() - 0.1).abs() < 1e-12);
        for y in [0.1, 0.5, 0.9] {
            assert!(
                C.series(y, 0.0).abs() < 1e-5 * C.u_max(),
                "{}",
                C.series(y, 0.0)
            );
            let steady = C.force / (2.0 * C.nu) * y * (1.0 - y);
            assert!((C.series(y, 100.0) - steady).abs() < 1e-12);
        }
        // Early on the core moves as a block at F t, slowed only near the walls.
        assert!((C.series(0.5, 0.05) - C.force * 0.05).abs() < 1e-6);
    }

    #[test]
    fn a_slipping_profile_fails() {
        let exact: Vec<(f64, f64)> = (0..20)
            .map(|k| {
                let y = (k as f64 + 0.5) * 0.05;
                (y, C.series(y, 10.0))
            })
            .collect();
        assert!(metric(&C, "p", &exact, 10.0).pass);
        // The same flow with the no-slip line half a dx behind each wall: 15% too fast.
        let wide = Channel {
            gap: 1.05,
            bed: -0.025,
            ..C
        };
        let slipping: Vec<(f64, f64)> = exact
            .iter()
            .map(|&(y, _)| (y, wide.series(y + 0.025, 10.0)))
            .collect();
        let m = metric(&C, "p", &slipping, 10.0);
        assert!(!m.pass && m.value > 0.05, "{m:?}");
    }
}
