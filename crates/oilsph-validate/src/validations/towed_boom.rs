//! `towed_boom`: a skirt towed through still water with a slick of oil ahead of it, the
//! towing-tank test of a containment boom (ASTM F2084; Ohmsett), against the headwave of
//! Benjamin (1968).
//!
//! Runs `cases/towed_boom.toml` at two speeds U ([`SPEEDS`]). In the skirt's frame the oil is
//! a gravity current held still by a stream U under it (Benjamin 1968, the
//! energy-conserving current in a channel of depth H): where nothing rubs on its underside
//! it is uniformly h thick behind its head, with
//!
//!   U² = g′ h (2 − a)(1 − a)/(1 + a),   a = h/H,   g′ = g (ρ_w − ρ_o)/ρ_w,
//!
//! which in deep water (a → 0) is U/√(g′h) = √2, h = U²/(2g′). The right-hand side, over
//! g′H, is largest, 0.2776 = 0.527², at a = 0.347: above F_H = U/√(g′H) = 0.527 no steady
//! head exists and the oil cannot be held (Benjamin 1968; Wilkinson 1972; Lau & Moir 1979
//! measured about 0.5). The slick ahead of the skirt is measured on the snapshots of the
//! steady window ([`STEADY_FROM`] to the end): the oil's thickness in columns one dx wide
//! ahead of the skirt's face (Σ m/ρ of the oil in the column over dx), its length (out to
//! its last column of oil) and its thickness, the oil ahead of the skirt over that length.
//! Metrics per speed (`_slow`, `_fast`):
//!
//! - `headwave_*`: the slick's thickness h against Benjamin's, **within 20%**;
//! - information: `froude_*` = U/√(g′h) of our slick (Benjamin's value beside it in the
//!   report), `pile_*` (the thickest column after a running mean over three: where
//!   friction under the slick piles the oil against the skirt), `headwave_deep_*` =
//!   U²/(2g′), `leaked_*` the share of the oil behind the skirt at the end (%),
//!   `slick_length_*`.
//!
//! `--quick`: dx = [`QUICK_DX`], the same times.

use crate::report::fmt_num;
use crate::{
    gravity, non_empty, phase_index, phase_rho0, region, run_shipped, snapshot_states, Context,
    Entry, Metric, Outcome, PlotSpec, Series, ShippedRun,
};
use anyhow::{anyhow, Context as _};
use oilsph_core::case::{MonitorKind, ShapeKind};
use oilsph_io::output::MONITORS_FILE;
use oilsph_io::state::ParticleState;
use oilsph_io::table::read_table;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "towed_boom",
    summary: "Skirt towed through still water with oil ahead: the slick's thickness h against Benjamin (1968), U² = g′h(2 − a)(1 − a)/(1 + a), within 20% at two speeds",
    run,
};

const CASE: &str = "towed_boom";
/// The towing speeds (m/s), F_H = 0.34 and 0.41, below Benjamin's 0.527 (0.47 m/s in the
/// case); Benjamin's h is 5.4 and 8.7 cm, 5 and 9 dx at the case's resolution.
pub const SPEEDS: [(&str, f64); 2] = [("slow", 0.3), ("fast", 0.36)];
/// Relative tolerance of the slick's thickness against Benjamin's h.
pub const HEADWAVE_TOLERANCE: f64 = 0.20;
/// The steady window starts here (s); it ends at the end of the run.
pub const STEADY_FROM: f64 = 8.0;
/// `--quick`: particle spacing (m).
pub const QUICK_DX: f64 = 0.02;
/// The largest value of U²/(g′H) = a (2 − a)(1 − a)/(1 + a) over 0 < a < 1: 0.2776, F_H = 0.527.
pub const FROUDE_H_MAX: f64 = 0.526_9;

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let mut metrics = Vec::new();
    let mut notes = Vec::new();
    let mut runs = Vec::new();
    let mut profiles = Vec::new();
    let mut leaks = Vec::new();
    let steady_from = STEADY_FROM;
    for (label, u) in SPEEDS {
        let mut overrides = vec![format!("bodies.0.motion.velocity=[{u:?}, 0.0]")];
        if ctx.quick {
            overrides.push(format!("resolution.dx={:?}", ctx.dx_or(QUICK_DX)));
        }
        let run = run_shipped(ctx, CASE, &overrides, &format!("U{u}"))?;
        let tank = Tank::of(&run)?;
        let states = non_empty(
            snapshot_states(&run, steady_from, f64::INFINITY)?,
            "the snapshots of the steady window",
        )?;
        let mut piles = Vec::new();
        let mut lengths = Vec::new();
        let mut means = Vec::new();
        let mut mean_profile: Vec<f64> = Vec::new();
        for s in &states {
            let profile = tank.profile(s);
            piles.push(pile(&profile));
            let length = slick_length(&profile, tank.dx);
            lengths.push(length);
            means.push(profile.iter().sum::<f64>() * tank.dx / length);
            if mean_profile.len() < profile.len() {
                mean_profile.resize(profile.len(), 0.0);
            }
            for (m, h) in mean_profile.iter_mut().zip(&profile) {
                *m += h / states.len() as f64;
            }
        }
        let h = mean(&means);
        let pile = mean(&piles);
        let length = mean(&lengths);
        let theory = benjamin_thickness(u, tank.g_prime, tank.depth);
        let deep = u * u / (2.0 * tank.g_prime);
        let leak = tank.leaked(&run)?;
        let leaked_end = leak.last().map_or(f64::NAN, |p| p.1);
        metrics.push(Metric::within_rel(
            &format!("headwave_{label}"),
            &format!(
                "the slick's thickness h (the oil ahead of the skirt over the slick's length, mean over {} s ≤ t ≤ {} s) at U = {u} m/s, against Benjamin's (1968) h of U² = g′h(2 − a)(1 − a)/(1 + a), a = h/H, H = {} m, within {:.0}%",
                fmt_num(steady_from),
                fmt_num(run.info.time),
                fmt_num(tank.depth),
                HEADWAVE_TOLERANCE * 100.0
            ),
            h,
            theory.unwrap_or(f64::NAN),
            HEADWAVE_TOLERANCE,
            "m",
        ));
        metrics.push(Metric::info(
            &format!("froude_{label}"),
            &format!(
                "U/√(g′h) of our slick at U = {u} m/s (Benjamin's: {}; √2 in deep water)",
                theory.map_or("none".into(), |t| fmt_num(u / (tank.g_prime * t).sqrt()))
            ),
            u / (tank.g_prime * h).sqrt(),
            "",
        ));
        metrics.push(Metric::info(
            &format!("pile_{label}"),
            &format!("the thickest oil ahead of the skirt (a running mean over three columns) at U = {u} m/s, mean over the window: where friction under the slick piles it up"),
            pile,
            "m",
        ));
        metrics.push(Metric::info(
            &format!("headwave_deep_{label}"),
            &format!("U²/(2g′), the deep-water headwave at U = {u} m/s"),
            deep,
            "m",
        ));
        metrics.push(Metric::info(
            &format!("leaked_{label}"),
            &format!("the share of the oil behind the skirt at the end, U = {u} m/s"),
            100.0 * leaked_end,
            "%",
        ));
        metrics.push(Metric::info(
            &format!("slick_length_{label}"),
            &format!("the slick's length from the skirt's face, mean over the window, U = {u} m/s"),
            length,
            "m",
        ));
        notes.push(format!(
            "U = {u} m/s: F_H = U/√(g′H) = {} (no steady head above {FROUDE_H_MAX}); slick {} m thick over {} snapshots (Benjamin {} m, deep water {} m), {} dx; {} m thick at most; {} m long; {}% of the oil behind the skirt at the end.",
            fmt_num(u / (tank.g_prime * tank.depth).sqrt()),
            fmt_num(h),
            states.len(),
            theory.map_or("none".into(), fmt_num),
            fmt_num(deep),
            fmt_num(h / tank.dx),
            fmt_num(pile),
            fmt_num(length),
            fmt_num(100.0 * leaked_end),
        ));
        profiles.push((u, mean_profile, theory, tank.dx));
        leaks.push((u, leak));
        runs.push(run.info);
    }
    let mut profile_series = Vec::new();
    for (u, profile, theory, dx) in &profiles {
        profile_series.push(Series::line(
            format!("SPH, U = {u} m/s"),
            profile
                .iter()
                .enumerate()
                .map(|(k, &h)| ((k as f64 + 0.5) * dx, h))
                .collect(),
        ));
        if let Some(t) = theory {
            let end = profile.len() as f64 * dx;
            profile_series.push(Series::line(
                format!("Benjamin, U = {u} m/s"),
                vec![(0.0, *t), (end, *t)],
            ));
        }
    }
    let plots = vec![
        (
            "headwave".to_string(),
            PlotSpec {
                title: "Towed boom: oil thickness ahead of the skirt (mean over the steady window)"
                    .into(),
                x_label: "distance ahead of the skirt's face (m)".into(),
                y_label: "oil thickness (m)".into(),
                series: profile_series,
            },
        ),
        (
            "leaked".to_string(),
            PlotSpec {
                title: "Towed boom: oil behind the skirt".into(),
                x_label: "t (s)".into(),
                y_label: "share of the oil (%)".into(),
                series: leaks
                    .into_iter()
                    .map(|(u, l)| {
                        Series::line(
                            format!("U = {u} m/s"),
                            l.into_iter().map(|(t, s)| (t, 100.0 * s)).collect(),
                        )
                    })
                    .collect(),
            },
        ),
    ];
    notes.insert(
        0,
        "In the skirt's frame the slick is a gravity current held still by the stream under it: Benjamin's (1968) current in a channel of depth H, uniformly h thick behind its head where nothing rubs on its underside. The slick's thickness is the oil ahead of the skirt (Σ m/ρ) over the slick's length (its last column of oil, columns one dx wide), averaged over the snapshots of the steady window; the pile is its thickest part (a running mean over three columns), where friction under the slick would show.".to_string(),
    );
    Ok(Outcome {
        metrics,
        plots,
        notes,
        runs,
    })
}

/// What the measurement needs from the case.
#[derive(Clone, Debug, PartialEq)]
pub struct Tank {
    /// g (ρ_w − ρ_o)/ρ_w (m/s²).
    pub g_prime: f64,
    /// Still-water depth H (m).
    pub depth: f64,
    /// Particle spacing (m).
    pub dx: f64,
    /// The oil's phase index and reference density (kg/m³).
    pub oil: usize,
    /// The oil's reference density (kg/m³).
    pub rho_oil: f64,
    /// The skirt's body index in the particles.
    pub skirt: i32,
}

impl Tank {
    fn of(run: &ShippedRun) -> anyhow::Result<Self> {
        let case = &run.case;
        let oil = phase_index(case, "oil")?;
        let rho_oil = phase_rho0(case, "oil")?;
        let rho_water = phase_rho0(case, "water")?;
        let water = region(case, "water", ShapeKind::Rectangle)?;
        let (min, max) = (
            water
                .min
                .ok_or_else(|| anyhow!("case {CASE}: the water has no min"))?,
            water
                .max
                .ok_or_else(|| anyhow!("case {CASE}: the water has no max"))?,
        );
        let skirt = case
            .spec
            .bodies
            .iter()
            .position(|b| b.name == "skirt")
            .ok_or_else(|| anyhow!("case {CASE} has no body named `skirt`"))?;
        Ok(Self {
            g_prime: gravity(case) * (rho_water - rho_oil) / rho_water,
            depth: max[1] - min[1],
            dx: case.spec.resolution.dx,
            oil,
            rho_oil,
            skirt: (case.spec.walls.len() + skirt) as i32,
        })
    }

    /// The oil's thickness (m) in columns one dx wide ahead of the skirt's face (the skirt's
    /// foremost particle + dx/2), out to the last oil particle ahead of it.
    pub fn profile(&self, s: &ParticleState) -> Vec<f64> {
        let face = (0..s.len())
            .filter(|&i| s.body[i] == self.skirt)
            .map(|i| s.pos[i][0])
            .fold(f64::NEG_INFINITY, f64::max)
            + 0.5 * self.dx;
        let mut columns: Vec<f64> = Vec::new();
        for i in 0..s.len() {
            if s.kind[i] != 0 || s.phase[i] as usize != self.oil {
                continue;
            }
            let d = s.pos[i][0] - face;
            if d < 0.0 {
                continue;
            }
            let k = (d / self.dx) as usize;
            if columns.len() <= k {
                columns.resize(k + 1, 0.0);
            }
            // The particle's area m/ρ = (ρ_o/ρ) dx² (its mass ρ_o dx², from the lattice)
            // over the column's width dx.
            columns[k] += self.rho_oil / s.rho[i] * self.dx;
        }
        columns
    }

    /// The share of the oil behind the skirt against time, 1 − the skirt line's `past`.
    fn leaked(&self, run: &ShippedRun) -> anyhow::Result<Vec<(f64, f64)>> {
        let line = run
            .case
            .spec
            .monitors
            .iter()
            .find(|m| m.kind == MonitorKind::Line && m.follow.as_deref() == Some("skirt"))
            .ok_or_else(|| anyhow!("case {CASE} has no line monitor following the skirt"))?;
        let x = line
            .x
            .ok_or_else(|| anyhow!("case {CASE}: the skirt's line has no x"))?;
        let path = run.out_dir.join(MONITORS_FILE);
        Ok(read_table(&path)?
            .curve("t", &format!("oil_past_x={x:.3}"))
            .with_context(|| format!("{} of the run of {CASE}", path.display()))?
            .into_iter()
            .map(|(t, past)| (t, 1.0 - past))
            .collect())
    }
}

/// The length (m) of a thickness profile in columns `dx` wide: out to its last column
/// that holds oil (NaN for an empty one).
pub fn slick_length(profile: &[f64], dx: f64) -> f64 {
    profile
        .iter()
        .rposition(|&h| h > 0.0)
        .map_or(f64::NAN, |k| (k + 1) as f64 * dx)
}

/// The pile of a thickness profile: its largest value after a running mean over three
/// columns (one column alone where the profile is shorter).
pub fn pile(profile: &[f64]) -> f64 {
    if profile.len() < 3 {
        return profile.iter().copied().fold(0.0, f64::max);
    }
    profile
        .windows(3)
        .map(|w| (w[0] + w[1] + w[2]) / 3.0)
        .fold(0.0, f64::max)
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// a (2 − a)(1 − a)/(1 + a): U²/(g′H) of Benjamin's current of relative thickness a = h/H.
pub fn benjamin_rhs(a: f64) -> f64 {
    a * (2.0 - a) * (1.0 - a) / (1.0 + a)
}

/// The head thickness h (m) of Benjamin's (1968) current held by a stream U (m/s) in a
/// channel of depth H (m): the root a = h/H below the maximum (a = 0.347) of
/// U² = g′ h (2 − a)(1 − a)/(1 + a); `None` above F_H = [`FROUDE_H_MAX`], where no steady
/// head exists.
pub fn benjamin_thickness(u: f64, g_prime: f64, depth: f64) -> Option<f64> {
    let target = u * u / (g_prime * depth);
    let a_max = 0.347_296;
    if !(target.is_finite() && target >= 0.0) || target > benjamin_rhs(a_max) {
        return None;
    }
    let (mut lo, mut hi) = (0.0, a_max);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if benjamin_rhs(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi) * depth)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deep_water_gives_u2_over_2g_prime() {
        // A stream of 0.3 m/s, oil of 900 kg/m³ (g′ = 0.981): 4.6 cm in deep water.
        let h = benjamin_thickness(0.3, 0.981, 1000.0).unwrap();
        assert!((h - 0.3 * 0.3 / (2.0 * 0.981)).abs() < 1e-4, "{h}");
        assert!((h - 0.0459).abs() < 1e-3);
    }

    #[test]
    fn finite_depth_thickens_the_head_and_ends_at_f_h_0_527() {
        // The validation's speeds in 0.8 m of water: 5.4 and 8.7 cm (4.6 and 6.6 deep).
        let slow = benjamin_thickness(0.3, 0.981, 0.8).unwrap();
        let fast = benjamin_thickness(0.36, 0.981, 0.8).unwrap();
        assert!((slow - 0.0544).abs() < 0.0005, "{slow}");
        assert!((fast - 0.0869).abs() < 0.0005, "{fast}");
        // The relation holds at the root.
        let a = fast / 0.8;
        assert!((0.981 * fast * (2.0 - a) * (1.0 - a) / (1.0 + a) - 0.36 * 0.36).abs() < 1e-12);
        // Benjamin's largest value is F_H² = 0.2776 at a = 0.347.
        let peak = benjamin_rhs(0.347_296);
        assert!((peak.sqrt() - FROUDE_H_MAX).abs() < 1e-3, "{}", peak.sqrt());
        for a in [0.2, 0.3, 0.34, 0.355, 0.4, 0.5] {
            assert!(benjamin_rhs(a) <= peak + 1e-12);
        }
        let u_max = FROUDE_H_MAX * (0.981f64 * 0.8).sqrt();
        assert!(benjamin_thickness(0.99 * u_max, 0.981, 0.8).is_some());
        assert!(benjamin_thickness(1.01 * u_max, 0.981, 0.8).is_none());
    }

    fn state(oil: &[[f64; 2]], skirt_x: f64) -> ParticleState {
        let mut pos: Vec<[f64; 2]> = oil.to_vec();
        let n = pos.len();
        pos.push([skirt_x, 0.8]);
        ParticleState {
            time: 0.0,
            vel: vec![[0.0; 2]; n + 1],
            rho: vec![900.0; n + 1],
            press: vec![0.0; n + 1],
            phase: vec![1; n + 1],
            kind: (0..=n).map(|i| u8::from(i == n)).collect(),
            body: (0..=n).map(|i| if i == n { 1 } else { -1 }).collect(),
            pos,
        }
    }

    #[test]
    fn the_profile_counts_the_oil_ahead_of_the_skirt_by_column() {
        let tank = Tank {
            g_prime: 0.981,
            depth: 0.8,
            dx: 0.01,
            oil: 1,
            rho_oil: 900.0,
            skirt: 1,
        };
        // The skirt's face at 1.005; a head of 5 rows in the first three columns, then
        // 2 rows in two more; one particle behind the skirt is not counted.
        let mut oil = Vec::new();
        for c in 0..5 {
            let rows = if c < 3 { 5 } else { 2 };
            for r in 0..rows {
                oil.push([1.01 + 0.01 * c as f64, 0.8 - 0.01 * r as f64]);
            }
        }
        oil.push([0.95, 0.8]);
        let p = tank.profile(&state(&oil, 1.0));
        assert_eq!(p.len(), 5, "{p:?}");
        for (c, h) in p.iter().enumerate() {
            let want = if c < 3 { 0.05 } else { 0.02 };
            assert!((h - want).abs() < 1e-12, "column {c}: {h}");
        }
        assert!((pile(&p) - 0.05).abs() < 1e-12);
        assert!((slick_length(&p, 0.01) - 0.05).abs() < 1e-12);
        assert!(slick_length(&[], 0.01).is_nan());
        // A one-column spike is smoothed by the running mean.
        assert!((pile(&[0.0, 0.09, 0.0, 0.0]) - 0.03).abs() < 1e-12);
    }
}
