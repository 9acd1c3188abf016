//! `hydrostatic`: water at rest in a tank settles to P = ρ g (H − y).
//!
//! Runs `cases/hydrostatic_tank.toml` (still water H = 0.5 m deep, 1 m wide) released at
//! uniform density (`physics.hydrostatic_start = false`), so that it has to settle, to its
//! end time (2 s) at the case's dx (`--quick`: 0.02 m), as `tests/hydrostatic.rs` does. The
//! pressure, averaged over the snapshots of the last quarter of the run and over the
//! interior (away from the side walls by a fifth of the width), is compared with ρ g (H − y)
//! at mid-depth, near the bed and over the whole profile; the kinetic energy of the start-up
//! collapse must decay and no particle may leave the tank.

use crate::diagnostics_of;
use crate::stats;
use crate::{
    case_dx, gravity, non_empty, phase_rho0, region, run_shipped, snapshot_states, Context, Entry,
    Metric, Outcome, PlotSpec, Series,
};
use anyhow::Context as _;
use oilsph_core::case::ShapeKind;
use oilsph_io::state::ParticleState;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "hydrostatic",
    summary: "Still water tank released at uniform density: time-averaged pressure vs rho g h (5%), kinetic energy settles",
    run,
};

const CASE: &str = "hydrostatic_tank";
/// `--quick` dx (m).
pub const DX_QUICK: f64 = 0.02;
/// Snapshot interval (s): well below the acoustic period 4H/c0 ≈ 0.045 s, so that the
/// snapshot average does not alias the residual oscillation.
pub const INTERVAL: f64 = 0.02;
/// Averages start at this fraction of the end time.
pub const AVERAGE_FROM: f64 = 0.75;
/// Relative tolerance of the band pressures.
pub const TOLERANCE: f64 = 0.05;

/// The tank, from the case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tank {
    /// Bed (m).
    pub bed: f64,
    /// Water depth H (m).
    pub depth: f64,
    /// Interior x range used for pressures (m).
    pub x_lo: f64,
    /// Interior x range used for pressures (m).
    pub x_hi: f64,
    /// Tank walls in x (m).
    pub left: f64,
    /// Tank walls in x (m).
    pub right: f64,
    /// ρ0 g (Pa/m).
    pub rho_g: f64,
}

impl Tank {
    /// The tank of `case`: its `water` rectangle, the interior away from the side walls by a
    /// fifth of the width, ρ0 g of the water.
    pub fn from_case(case: &oilsph_io::case_file::LoadedCase) -> anyhow::Result<Self> {
        let water = region(case, "water", ShapeKind::Rectangle)?;
        let (min, max) = (water.min.unwrap_or_default(), water.max.unwrap_or_default());
        let width = max[0] - min[0];
        Ok(Tank {
            bed: min[1],
            depth: max[1] - min[1],
            x_lo: min[0] + 0.2 * width,
            x_hi: max[0] - 0.2 * width,
            left: min[0],
            right: max[0],
            rho_g: phase_rho0(case, "water")? * gravity(case),
        })
    }

    /// Its width (m).
    pub fn width(&self) -> f64 {
        self.right - self.left
    }
}

/// Mean pressure of the interior fluid particles with |y − y0| < `half`, or `None` if none.
pub fn band_pressure(s: &ParticleState, tank: &Tank, y0: f64, half: f64) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for i in 0..s.len() {
        let [x, y] = s.pos[i];
        if s.is_fluid(i) && (y - y0).abs() < half && x > tank.x_lo && x < tank.x_hi {
            sum += s.press[i];
            n += 1;
        }
    }
    (n > 0).then(|| sum / n as f64)
}

/// The band pressure averaged over `states` (the mean of the per-state band means; states
/// where the band is empty are left out).
pub fn averaged_band_pressure(
    states: &[ParticleState],
    tank: &Tank,
    y0: f64,
    half: f64,
) -> Option<f64> {
    let v: Vec<f64> = states
        .iter()
        .filter_map(|s| band_pressure(s, tank, y0, half))
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The time-averaged pressure profile: for every lattice row y_j = bed + (j + ½) dx below
/// the surface, (depth H − y_j, averaged band pressure).
pub fn profile(states: &[ParticleState], tank: &Tank, dx: f64) -> Vec<(f64, f64)> {
    let rows = (tank.depth / dx).round() as usize;
    (0..rows)
        .filter_map(|j| {
            let y = tank.bed + (j as f64 + 0.5) * dx;
            averaged_band_pressure(states, tank, y, 0.5 * dx)
                .map(|p| (tank.bed + tank.depth - y, p))
        })
        .collect()
}

/// The largest |P − ρ g d| of a profile (depth d, P), as a fraction of ρ g H.
pub fn profile_error(profile: &[(f64, f64)], tank: &Tank) -> f64 {
    profile
        .iter()
        .map(|&(d, p)| (p - tank.rho_g * d).abs() / (tank.rho_g * tank.depth))
        .fold(f64::NAN, f64::max)
}

/// Fluid particles outside the tank (x outside the walls or below the bed).
pub fn outside(s: &ParticleState, tank: &Tank) -> usize {
    (0..s.len())
        .filter(|&i| {
            let [x, y] = s.pos[i];
            s.is_fluid(i) && !(x > tank.left && x < tank.right && y > tank.bed)
        })
        .count()
}

/// The kinetic energy late in the run (the largest value at t > `t_late`) over its largest
/// value in the whole run.
pub fn ke_ratio(ke: &[(f64, f64)], t_late: f64) -> f64 {
    let all = stats::argmax(ke).map_or(f64::NAN, |p| p.1);
    let late = stats::argmax(&stats::window(ke, t_late, f64::INFINITY)).map_or(f64::NAN, |p| p.1);
    late / all
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let dx = ctx.dx_or(if ctx.quick { DX_QUICK } else { case_dx(CASE)? });
    let run = run_shipped(
        ctx,
        CASE,
        &[
            format!("resolution.dx={dx:?}"),
            "physics.hydrostatic_start=false".into(),
            format!("output.interval={INTERVAL:?}"),
        ],
        "run",
    )?;
    let tank = Tank::from_case(&run.case)?;
    let width = tank.width();
    let rho0 = phase_rho0(&run.case, "water")?;
    let g = gravity(&run.case);
    let end = run.case.spec.time.end;
    let t_avg = AVERAGE_FROM * end;
    let states = non_empty(
        snapshot_states(&run, t_avg, f64::INFINITY)?,
        "hydrostatic snapshots in the averaging window",
    )?;
    let y_mid = tank.bed + 0.5 * tank.depth;
    let y_bed = tank.bed + 1.5 * dx;
    let p_mid = averaged_band_pressure(&states, &tank, y_mid, 0.6 * dx).unwrap_or(f64::NAN);
    let p_bed = averaged_band_pressure(&states, &tank, y_bed, 0.6 * dx).unwrap_or(f64::NAN);
    let prof = profile(&states, &tank, dx);
    let prof_err = profile_error(&prof, &tank);
    let ke = run
        .diagnostics
        .curve("t", "kinetic_energy")
        .with_context(|| diagnostics_of(&run))?;
    let ratio = ke_ratio(&ke, t_avg);
    let last = states.last().expect("non-empty");
    let out = outside(last, &tank);
    let want = |y: f64| tank.rho_g * (tank.bed + tank.depth - y);
    let metrics = vec![
        Metric::within_rel(
            "p_mid_depth",
            &format!(
                "pressure at y = {y_mid} m (mid-depth), averaged over {} snapshots at t ≥ {t_avg} s, vs ρ g (H − y) (±{}%)",
                states.len(),
                TOLERANCE * 100.0
            ),
            p_mid,
            want(y_mid),
            TOLERANCE,
            "Pa",
        ),
        Metric::within_rel(
            "p_near_bed",
            &format!(
                "pressure at y = {y_bed:.4} m (second particle row), time-averaged, vs ρ g (H − y) (±{}%)",
                TOLERANCE * 100.0
            ),
            p_bed,
            want(y_bed),
            TOLERANCE,
            "Pa",
        ),
        Metric::at_most(
            "profile_max_error",
            "largest |P̄ − ρ g d| over the particle rows of the time-averaged profile, as a fraction of ρ g H",
            prof_err,
            TOLERANCE,
            "",
        ),
        Metric::info(
            "profile_mean_offset",
            "mean of P̄ − ρ g d over the particle rows of the time-averaged profile",
            prof.iter().map(|&(d, p)| p - tank.rho_g * d).sum::<f64>() / prof.len().max(1) as f64,
            "Pa",
        ),
        Metric::at_most(
            "ke_late_over_peak",
            &format!("largest kinetic energy at t > {t_avg} s over the largest of the run (the start-up collapse)"),
            ratio,
            0.15,
            "",
        ),
        Metric::at_most(
            "fluid_outside_tank",
            "fluid particles outside the tank walls at the end",
            out as f64,
            0.0,
            "",
        ),
    ];
    let notes = vec![
        format!(
            "Still water H = {} m deep in a tank {width} m wide, ρ0 = {rho0} kg/m³, g = {g} m/s², dx = {dx} m, released at uniform density (hydrostatic_start = false) and run to t = {end} s. Pressures are averaged over the {} snapshots (every {INTERVAL} s) at t ≥ {t_avg} s and over the interior {} m < x < {} m; a band is the particles within 0.6 dx of its height (the profile: within 0.5 dx of each particle row).",
            tank.depth,
            states.len(),
            tank.x_lo,
            tank.x_hi
        ),
        "Reference: hydrostatics, P = ρ0 g (H − y) with the nominal depth H of the case (the column shortens by about its compression, ρ g H / (ρ0 c0²) of H, negligible here). `profile_mean_offset` is the mean difference of the measured profile from it (positive: above).".into(),
    ];
    let hydro: Vec<(f64, f64)> = vec![(0.0, 0.0), (tank.depth, tank.rho_g * tank.depth)];
    let plots = vec![
        (
            "pressure_profile".into(),
            PlotSpec {
                title: format!("Hydrostatic tank: time-averaged pressure (dx = {dx} m)"),
                x_label: "depth below the surface H − y (m)".into(),
                y_label: "pressure (Pa)".into(),
                series: vec![
                    Series::markers(format!("oilsph, mean over t ≥ {t_avg} s"), prof.clone()),
                    Series::line("ρ g (H − y)", hydro),
                ],
            },
        ),
        (
            "kinetic_energy".into(),
            PlotSpec {
                title: format!("Hydrostatic tank: kinetic energy (dx = {dx} m)"),
                x_label: "t (s)".into(),
                y_label: "kinetic energy (J/m)".into(),
                series: vec![Series::line("oilsph", ke)],
            },
        ),
    ];
    Ok(Outcome {
        metrics,
        plots,
        notes,
        runs: vec![run.info],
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

    /// A lattice of fluid particles with pressure `p(y)`.
    fn lattice(dx: f64, p: impl Fn(f64) -> f64) -> ParticleState {
        let mut s = ParticleState::default();
        let n = (0.5 / dx).round() as usize;
        for i in 0..(1.0 / dx).round() as usize {
            for j in 0..n {
                let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                s.pos.push([x, y]);
                s.vel.push([0.0; 2]);
                s.rho.push(1000.0);
                s.press.push(p(y));
                s.phase.push(0);
                s.kind.push(0);
            }
        }
        s
    }

    #[test]
    fn exact_hydrostatics_passes() {
        let dx = 0.02;
        let s = lattice(dx, |y| 9810.0 * (0.5 - y));
        let p = averaged_band_pressure(&[s.clone(), s.clone()], &TANK, 0.25, 0.6 * dx).unwrap();
        assert!((p - 9810.0 * 0.25).abs() < 1e-6, "{p}");
        let prof = profile(std::slice::from_ref(&s), &TANK, dx);
        assert_eq!(prof.len(), 25);
        assert!(profile_error(&prof, &TANK) < 1e-12);
        assert_eq!(outside(&s, &TANK), 0);
    }

    #[test]
    fn a_pressure_deficit_fails() {
        let dx = 0.02;
        let s = lattice(dx, |y| 0.9 * 9810.0 * (0.5 - y));
        let p = averaged_band_pressure(std::slice::from_ref(&s), &TANK, 0.25, 0.6 * dx).unwrap();
        assert!(!Metric::within_rel("p", "", p, 9810.0 * 0.25, TOLERANCE, "Pa").pass);
        let err = profile_error(&profile(std::slice::from_ref(&s), &TANK, dx), &TANK);
        assert!(err > TOLERANCE, "{err}");
        let mut s = s;
        s.pos[0] = [1.2, 0.1];
        assert_eq!(outside(&s, &TANK), 1);
    }

    #[test]
    fn kinetic_energy_ratio() {
        let ke = [(0.0, 0.0), (0.1, 10.0), (1.0, 2.0), (1.6, 1.0), (2.0, 0.5)];
        assert_eq!(ke_ratio(&ke, 1.5), 0.1);
        let ke = [(0.0, 0.0), (0.1, 10.0), (1.6, 5.0)];
        assert!(!Metric::at_most("k", "", ke_ratio(&ke, 1.5), 0.15, "").pass);
    }
}
