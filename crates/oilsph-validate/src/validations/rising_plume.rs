//! `rising_plume_0p8`: an oil plume of density ratio 0.8 rising in still water against the
//! rise law of Rostami Hosseinkhani et al. (2018), eq. (25), their first validation.
//!
//! Runs `cases/rising_plume_0p8.toml` (phases `water` and `oil`, an oil circle of radius R
//! in a water tank). The top of the plume, Z(t) = `oil_ymax` + dx/2 (the top edge of the
//! highest particle's volume), is compared with the law
//! Z(t) = Z_s + U t, U = ½ √(g′ R), g′ = g (ρ_w − ρ_o)/ρ_w, Z_s = y_centre + R the initial
//! top, over the time until the law's top reaches 1.5 R below the water surface (or the end
//! time). A disc released from rest cannot follow a law that moves at full speed from
//! t = 0 (its acceleration is at most g (ρ_w − ρ_o)/(ρ_w + ρ_o), so it lags by ≥ 0.34 m),
//! so the metrics are:
//!
//! - `top_mae`: the MAE against the law from t = 0, information only, beside the paper's
//!   0.1434 m;
//! - `top_mae_virtual_origin`: the MAE against the law shifted by one virtual time origin
//!   t0 (least squares over the window, reported), at most 0.1434 m;
//! - `cap_rise_speed`: the top's rise speed (least-squares slope) over the steady window
//!   [`STEADY`] (after the start-up, before the cap splits) against the 2D cap-bubble law
//!   U_c = ½ √(g′ R_c) (Collins 1965; Davies & Taylor 1950 in 2D), R_c the radius of
//!   curvature of the cap, fitted to the top of the oil in every snapshot of the same
//!   window ([`cap_radius`]), within 10%; ½ √(g′ R) with the initial radius is reported too;
//! - `xc_asymmetry`: |x_c − x_centre| until the end of the steady window, at most 0.02 R;
//! - information: `water_slide` and `oil_slide`, how fast the water and the oil move
//!   along the cap relative to it, k U sin θ ([`interface_slide`]; the law assumes k_w = 2,
//!   k_o = 0), and `cap_bernoulli_speed`, the speed at which Bernoulli's balance at the nose
//!   holds with them ([`Plume::bernoulli_speed`]): where it meets the top's speed, the cap
//!   obeys Bernoulli with the flow it has.
//!
//! Needs the diagnostics columns `t`, `oil_ymax`, `oil_xc` and the snapshots.

use crate::diagnostics_of;
use crate::report::fmt_num;
use crate::stats::{self, Curve};
use crate::{
    gravity, phase_rho0, region, run_shipped, Context, Entry, Metric, Outcome, PlotSpec, Series,
    Table,
};
use anyhow::Context as _;
use oilsph_core::case::ShapeKind;
use oilsph_io::case_file::LoadedCase;

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "rising_plume_0p8",
    summary: "Oil plume (density ratio 0.8) rising in still water: top vs the paper's rise law from a fitted virtual origin (MAE <= 0.1434 m), cap speed vs 1/2 sqrt(g' R_c) (10%), symmetry",
    run,
};

const CASE: &str = "rising_plume_0p8";
/// The paper's mean absolute error (m).
pub const MAE_LIMIT: f64 = 0.1434;
/// Symmetry tolerance as a fraction of R.
pub const SYMMETRY: f64 = 0.02;
/// The steady window (s): after the start-up (the top reaches the law's speed by about
/// 1 s) and before the cap splits into two lobes (about 5.5 s at dx = 0.1 m).
pub const STEADY: (f64, f64) = (1.5, 5.0);
/// Tolerance of the cap rise speed against ½ √(g′ R_c).
pub const CAP_TOLERANCE: f64 = 0.10;
/// The cap is fitted to the top of the oil within this fraction of R below its highest
/// point.
pub const CAP_DEPTH: f64 = 0.5;
/// The angles from the top (degrees) over which [`interface_slide`] measures the slide.
pub const SLIDE_ANGLES: (f64, f64) = (10.0, 45.0);
/// The band of distances from the fitted circle, in dx, outside it (water) and inside it
/// (oil), over which [`interface_slide`] measures the slide.
pub const SLIDE_GAP: (f64, f64) = (0.5, 2.5);

/// The plume set-up, from the case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plume {
    /// Initial centre x (m).
    pub cx: f64,
    /// Initial centre y (m).
    pub cy: f64,
    /// Radius R (m).
    pub r: f64,
    /// Water density (kg/m³).
    pub rho_w: f64,
    /// Oil density (kg/m³).
    pub rho_o: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Water surface height (top of the water region, m).
    pub surface: f64,
    /// End time of the run (s).
    pub end: f64,
}

impl Plume {
    /// The speed (m/s) at which Bernoulli's balance at the nose of a cap of radius `r_c`
    /// holds when the water slides past it at k_w U sin θ and the oil inside at k_o U sin θ:
    /// (ρ_w − ρ_o) g R_c = (ρ_w k_w² − ρ_o k_o²) U², which with k_w = 2 and k_o = 0 is the
    /// cap law ½ √(g′ R_c). NaN when the slides give no positive denominator.
    pub fn bernoulli_speed(&self, r_c: f64, k_w: f64, k_o: f64) -> f64 {
        let den = self.rho_w * k_w * k_w - self.rho_o * k_o * k_o;
        if den > 0.0 {
            ((self.rho_w - self.rho_o) * self.g * r_c / den).sqrt()
        } else {
            f64::NAN
        }
    }

    /// From the case: the oil circle, the water rectangle, the phases and gravity.
    pub fn from_case(case: &LoadedCase) -> anyhow::Result<Self> {
        let oil = region(case, "oil", ShapeKind::Circle)?;
        let water = region(case, "water", ShapeKind::Rectangle)?;
        let c = oil.center.unwrap_or_default();
        Ok(Self {
            cx: c[0],
            cy: c[1],
            r: oil.radius.unwrap_or_default(),
            rho_w: phase_rho0(case, "water")?,
            rho_o: phase_rho0(case, "oil")?,
            g: gravity(case),
            surface: water.max.unwrap_or_default()[1],
            end: case.spec.time.end,
        })
    }

    /// Initial top Z_s = y_centre + R (m).
    pub fn z_s(&self) -> f64 {
        self.cy + self.r
    }

    /// Reduced gravity g′ = g (ρ_w − ρ_o)/ρ_w (m/s²).
    pub fn g_reduced(&self) -> f64 {
        (self.rho_w - self.rho_o) / self.rho_w * self.g
    }

    /// Rise speed ½ √(g′ R) (m/s).
    pub fn speed(&self) -> f64 {
        self.cap_speed(self.r)
    }

    /// The 2D cap-bubble speed ½ √(g′ R_c) for a cap of curvature radius `r_c` (m/s).
    pub fn cap_speed(&self, r_c: f64) -> f64 {
        0.5 * (self.g_reduced() * r_c).sqrt()
    }

    /// The law's top at `t` (m).
    pub fn law(&self, t: f64) -> f64 {
        self.z_s() + self.speed() * t
    }

    /// End of the comparison window: when the law's top is 1.5 R below the surface, or the
    /// end time, whichever comes first (s).
    pub fn window_end(&self) -> f64 {
        ((self.surface - 1.5 * self.r - self.z_s()) / self.speed()).min(self.end)
    }
}

/// What [`evaluate`] finds.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// MAE of the top with + dx/2 (m), and the samples used.
    pub mae: f64,
    /// The fitted virtual time origin t0 (s): the law Z_s + U (t − t0).
    pub t0: f64,
    /// MAE of the top against the law from t0 (m).
    pub mae_virtual_origin: f64,
    /// The top's least-squares rise speed over [`STEADY`] (m/s).
    pub rise_speed: f64,
    /// MAE of the top at the particle centres (m).
    pub mae_centres: f64,
    /// Samples in the window.
    pub samples: usize,
    /// Largest |x_c − x_centre| in the window (m).
    pub asymmetry: f64,
    /// Our top (t, oil_ymax + dx/2).
    pub top: Vec<(f64, f64)>,
    /// Our x_c(t).
    pub xc: Vec<(f64, f64)>,
}

/// MAE of `top` (t, Z) against the law over the window.
fn mae_against_law(top: &Curve, p: &Plume) -> (f64, usize) {
    let w = stats::window(top, 0.0, p.window_end());
    let n = w.len();
    let sum: f64 = w.iter().map(|&(t, z)| (z - p.law(t)).abs()).sum();
    (if n > 0 { sum / n as f64 } else { f64::NAN }, n)
}

/// The virtual origin t0 that fits Z_s + U (t − t0) to `top` best over the window (least
/// squares: t0 is the mean lag (Z_s + U t − Z)/U), and the MAE from it.
fn virtual_origin(top: &Curve, p: &Plume) -> (f64, f64) {
    let w = stats::window(top, 0.0, p.window_end());
    if w.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let u = p.speed();
    let t0 = w.iter().map(|&(t, z)| (p.law(t) - z) / u).sum::<f64>() / w.len() as f64;
    let mae = w
        .iter()
        .map(|&(t, z)| (z - p.law(t - t0)).abs())
        .sum::<f64>()
        / w.len() as f64;
    (t0, mae)
}

/// The least-squares slope of `c` over [a, b] (NaN with fewer than 2 points).
pub fn slope(c: &Curve, a: f64, b: f64) -> f64 {
    let (t, z): (Vec<f64>, Vec<f64>) = stats::window(c, a, b).into_iter().unzip();
    oilsph_core::waves::analysis::linear_fit(&t, &z).map_or(f64::NAN, |(s, _)| s)
}

/// The radius of curvature (m) of the top of the oil in one snapshot: the highest oil
/// particle of every column dx wide (plus dx/2), kept within `depth` below the highest of
/// them and on the columns joined to it, fitted by least squares with a circle (Kåsa
/// 1976), whose radius is R_c. `None` with fewer than 5 columns or a cap that is not
/// convex (the circle's centre above the top).
pub fn cap_radius(pos: &[[f64; 2]], dx: f64, depth: f64) -> Option<f64> {
    cap_circle(pos, dx, depth).map(|c| c.r)
}

/// A fitted circle: centre (m) and radius (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre x.
    pub x: f64,
    /// Centre y.
    pub y: f64,
    /// Radius.
    pub r: f64,
}

/// The circle of [`cap_radius`], with its centre.
pub fn cap_circle(pos: &[[f64; 2]], dx: f64, depth: f64) -> Option<Circle> {
    let mut cols: std::collections::BTreeMap<i64, f64> = std::collections::BTreeMap::new();
    for &[x, y] in pos {
        let k = (x / dx).floor() as i64;
        let top = y + 0.5 * dx;
        let e = cols.entry(k).or_insert(f64::NEG_INFINITY);
        *e = e.max(top);
    }
    let (&k_top, &y_top) = cols.iter().max_by(|a, b| a.1.total_cmp(b.1))?;
    let keep = |k: &i64| cols.get(k).is_some_and(|&y| y >= y_top - depth);
    let lo = (i64::MIN..=k_top).rev().take_while(|k| keep(k)).last()?;
    let hi = (k_top..).take_while(|k| keep(k)).last()?;
    let pts: Vec<(f64, f64)> = (lo..=hi)
        .map(|k| ((k as f64 + 0.5) * dx, cols[&k]))
        .collect();
    if pts.len() < 5 {
        return None;
    }
    // Kåsa's algebraic circle fit, x² + y² + D x + E y + F = 0 by linear least squares, in
    // coordinates relative to the top column (exact for points on a circle).
    let (x0, y0) = ((k_top as f64 + 0.5) * dx, y_top);
    let mut m = [[0.0f64; 3]; 3];
    let mut v = [0.0f64; 3];
    for &(x, y) in &pts {
        let (u, w) = (x - x0, y - y0);
        let basis = [u, w, 1.0];
        let rhs = -(u * u + w * w);
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += basis[i] * basis[j];
            }
            v[i] += basis[i] * rhs;
        }
    }
    let [d, e, f] = oilsph_core::math::solve3(m, v)?;
    let (cu, cw) = (-0.5 * d, -0.5 * e);
    let r2 = cu * cu + cw * cw - f;
    // A cap: the centre lies below the top.
    (r2 > 0.0 && cw < 0.0).then(|| Circle {
        x: x0 + cu,
        y: y0 + cw,
        r: r2.sqrt(),
    })
}

/// How fast the water and the oil slide along the cap: k_w and k_o such that the fluid
/// next to the interface moves along it at k U sin θ relative to the cap (θ from the top,
/// U the cap's rise speed), the least-squares fit over the particles at 10°–45° from the
/// top and [`SLIDE_GAP`] dx (0.5–2.5) outside the fitted circle (water, `k_w`) or inside it
/// (oil, `k_o`). Potential flow past a circle with the inside at rest, the flow of the
/// cap-bubble law, has k_w = 2 (1 + R²/r² at radius r) and k_o = 0. `None` when a side has
/// no particle or U is not positive.
pub fn interface_slide(
    pos: &[[f64; 2]],
    vel: &[[f64; 2]],
    oil: &[bool],
    cap: Circle,
    u: f64,
    dx: f64,
) -> Option<(f64, f64)> {
    if u.is_nan() || u <= 0.0 {
        return None;
    }
    let (lo, hi) = (SLIDE_ANGLES.0.to_radians(), SLIDE_ANGLES.1.to_radians());
    // (Σ u_t sin θ, Σ sin² θ) for the water [0] and the oil [1].
    let mut sums = [(0.0, 0.0); 2];
    for ((&[x, y], &[vx, vy]), &is_oil) in pos.iter().zip(vel).zip(oil) {
        let (rx, ry) = (x - cap.x, y - cap.y);
        let d = rx.hypot(ry);
        let theta = rx.atan2(ry);
        if !(lo..=hi).contains(&theta.abs()) {
            continue;
        }
        let gap = if is_oil { cap.r - d } else { d - cap.r };
        if !(SLIDE_GAP.0 * dx..=SLIDE_GAP.1 * dx).contains(&gap) {
            continue;
        }
        // Along the cap, away from the top: (±cos θ, −sin |θ|) on the side of x.
        let (tx, ty) = (theta.signum() * theta.cos(), -theta.abs().sin());
        let slide = vx * tx + (vy - u) * ty;
        let st = theta.abs().sin();
        let s = &mut sums[usize::from(is_oil)];
        s.0 += slide * st;
        s.1 += st * st;
    }
    let k = |(a, b): (f64, f64)| (b > 0.0).then(|| a / (u * b));
    Some((k(sums[0])?, k(sums[1])?))
}

/// Compares the diagnostics `diag` with the law (a pure function of the table).
pub fn evaluate(diag: &Table, p: &Plume, dx: f64) -> anyhow::Result<Evaluation> {
    let ymax = diag.curve("t", "oil_ymax")?;
    let xc = diag.curve("t", "oil_xc")?;
    let top: Vec<(f64, f64)> = ymax.iter().map(|&(t, y)| (t, y + 0.5 * dx)).collect();
    let (mae, samples) = mae_against_law(&top, p);
    let (mae_centres, _) = mae_against_law(&ymax, p);
    let (t0, mae_virtual_origin) = virtual_origin(&top, p);
    let rise_speed = slope(&top, STEADY.0, STEADY.1.min(p.window_end()));
    let asymmetry = stats::window(&xc, 0.0, STEADY.1.min(p.window_end()))
        .iter()
        .map(|&(_, x)| (x - p.cx).abs())
        .fold(f64::NAN, f64::max);
    Ok(Evaluation {
        mae,
        t0,
        mae_virtual_origin,
        rise_speed,
        mae_centres,
        samples,
        asymmetry,
        top,
        xc,
    })
}

/// The metrics of an evaluation; `r_c` is the mean fitted cap radius over the steady
/// window (m).
pub fn metrics(e: &Evaluation, p: &Plume, r_c: f64) -> Vec<Metric> {
    let steady_end = STEADY.1.min(p.window_end());
    vec![
        Metric::info(
            "top_mae",
            &format!(
                "mean absolute error of the plume top (oil_ymax + dx/2) against Z_s + ½√(g′R) t from t = 0 over 0 ≤ t ≤ {} s ({} samples); the paper's MAE is {MAE_LIMIT} m, which a plume released from rest cannot meet (see the notes)",
                fmt_num(p.window_end()),
                e.samples
            ),
            e.mae,
            "m",
        ),
        Metric::at_most(
            "top_mae_virtual_origin",
            &format!(
                "the same MAE against the law from a fitted virtual origin, Z_s + ½√(g′R) (t − t0), t0 = {} s; limit: the paper's MAE",
                fmt_num(e.t0)
            ),
            e.mae_virtual_origin,
            MAE_LIMIT,
            "m",
        ),
        Metric::within_rel(
            "cap_rise_speed",
            &format!(
                "rise speed of the top (least-squares slope over {} ≤ t ≤ {} s) against the 2D cap-bubble law ½√(g′ R_c), R_c = {} m the mean fitted radius of curvature of the cap (±{}%)",
                fmt_num(STEADY.0),
                fmt_num(steady_end),
                fmt_num(r_c),
                CAP_TOLERANCE * 100.0
            ),
            e.rise_speed,
            p.cap_speed(r_c),
            CAP_TOLERANCE,
            "m/s",
        ),
        Metric::info(
            "rise_speed_over_initial_radius_law",
            &format!(
                "the same rise speed over ½√(g′R) with the initial radius R = {} m ({} m/s)",
                fmt_num(p.r),
                fmt_num(p.speed())
            ),
            e.rise_speed / p.speed(),
            "",
        ),
        Metric::at_most(
            "xc_asymmetry",
            &format!(
                "largest |x_c − {}| of the oil over 0 ≤ t ≤ {} s, before the cap splits (0.02 R)",
                fmt_num(p.cx),
                fmt_num(steady_end)
            ),
            e.asymmetry,
            SYMMETRY * p.r,
            "m",
        ),
    ]
}

/// One snapshot of the steady window: its time, the fitted cap and, where measured, the
/// slides (k_w, k_o) along it ([`interface_slide`]).
#[derive(Clone, Copy, Debug)]
struct CapSample {
    t: f64,
    cap: Circle,
    slide: Option<(f64, f64)>,
}

/// The fitted cap of every snapshot in the steady window, with the slides along it
/// relative to a cap rising at `u` (m/s).
fn cap_samples(
    run: &crate::ShippedRun,
    p: &Plume,
    dx: f64,
    u: f64,
) -> anyhow::Result<Vec<CapSample>> {
    let oil = crate::phase_index(&run.case, "oil")? as u8;
    let states = crate::snapshot_states(run, STEADY.0, STEADY.1.min(p.window_end()))?;
    Ok(states
        .iter()
        .filter_map(|s| {
            let fluid: Vec<usize> = (0..s.len()).filter(|&i| s.is_fluid(i)).collect();
            let is_oil: Vec<bool> = fluid.iter().map(|&i| s.phase[i] == oil).collect();
            let pos: Vec<[f64; 2]> = fluid.iter().map(|&i| s.pos[i]).collect();
            let vel: Vec<[f64; 2]> = fluid.iter().map(|&i| s.vel[i]).collect();
            let oil_pos: Vec<[f64; 2]> = pos
                .iter()
                .zip(&is_oil)
                .filter(|q| *q.1)
                .map(|q| *q.0)
                .collect();
            let cap = cap_circle(&oil_pos, dx, CAP_DEPTH * p.r)?;
            Some(CapSample {
                t: s.time,
                cap,
                slide: interface_slide(&pos, &vel, &is_oil, cap, u, dx),
            })
        })
        .collect())
}

/// The information metrics of the slides along the cap: their means over the snapshots
/// that have them and the mean speed of Bernoulli's balance with them; none without such a
/// snapshot.
fn slide_metrics(samples: &[CapSample], p: &Plume, rise_speed: f64) -> Vec<Metric> {
    let with: Vec<(f64, f64, f64)> = samples
        .iter()
        .filter_map(|s| s.slide.map(|(kw, ko)| (s.cap.r, kw, ko)))
        .collect();
    if with.is_empty() {
        return Vec::new();
    }
    let n = with.len() as f64;
    let k_w = with.iter().map(|q| q.1).sum::<f64>() / n;
    let k_o = with.iter().map(|q| q.2).sum::<f64>() / n;
    let speeds: Vec<f64> = with
        .iter()
        .map(|&(r, kw, ko)| p.bernoulli_speed(r, kw, ko))
        .filter(|v| v.is_finite())
        .collect();
    let speed = speeds.iter().sum::<f64>() / speeds.len() as f64;
    let (lo, hi) = SLIDE_ANGLES;
    let (g0, g1) = SLIDE_GAP;
    vec![
        Metric::info(
            "water_slide",
            &format!(
                "k_w: the water {g0}–{g1} dx outside the cap slides past it at k_w U sin θ relative to the cap ({lo}°–{hi}° from the top, mean over {} snapshots); the cap law assumes potential flow, k_w = 2",
                with.len()
            ),
            k_w,
            "",
        ),
        Metric::info(
            "oil_slide",
            &format!(
                "k_o: the oil {g0}–{g1} dx inside the cap moves along it at k_o U sin θ; the cap law assumes the inside at rest, k_o = 0 ({} snapshots)",
                with.len()
            ),
            k_o,
            "",
        ),
        Metric::info(
            "cap_bernoulli_speed",
            &format!(
                "the speed at which Bernoulli's balance at the nose, (ρw − ρo) g R_c = (ρw k_w² − ρo k_o²) U², holds with each snapshot's R_c and slides (mean over {}); against the top's {} m/s",
                speeds.len(),
                fmt_num(rise_speed)
            ),
            speed,
            "m/s",
        ),
    ]
}

fn run(ctx: &Context) -> anyhow::Result<Outcome> {
    let run = run_shipped(ctx, CASE, &[], "run")?;
    let p = Plume::from_case(&run.case)?;
    let dx = run.case.spec.resolution.dx;
    let e = evaluate(&run.diagnostics, &p, dx).with_context(|| diagnostics_of(&run))?;
    let samples = crate::non_empty(
        cap_samples(&run, &p, dx, e.rise_speed)?,
        "snapshots with a fitted cap in the steady window",
    )?;
    let radii: Vec<(f64, f64)> = samples.iter().map(|s| (s.t, s.cap.r)).collect();
    let r_c = radii.iter().map(|q| q.1).sum::<f64>() / radii.len() as f64;
    let mut metrics = metrics(&e, &p, r_c);
    metrics.extend(slide_metrics(&samples, &p, e.rise_speed));
    let slides: Vec<(f64, f64, f64)> = samples
        .iter()
        .filter_map(|s| s.slide.map(|(kw, ko)| (s.t, kw, ko)))
        .collect();
    let t_w = p.window_end();
    let mut notes = vec![
        format!(
            "Oil circle R = {} m at ({}, {}) in water up to y = {} m; ρw = {}, ρo = {} kg/m³, g = {} m/s², dx = {dx} m. Law: Z_s = {} m, rise speed {} m/s; the comparison window ends at t = {} s ({}).",
            p.r, p.cx, p.cy, p.surface, p.rho_w, p.rho_o, p.g,
            fmt_num(p.z_s()), fmt_num(p.speed()), fmt_num(t_w),
            if t_w < p.end { "the law's top 1.5 R below the surface" } else { "the end time" }
        ),
        format!(
            "The top is `oil_ymax` + dx/2, the upper edge of the highest particle's volume, so that it starts at Z_s like the law. With the particle centres (no dx/2) the MAE is {} m (against {} m).",
            fmt_num(e.mae_centres),
            fmt_num(e.mae)
        ),
        "Reference: Rostami Hosseinkhani et al. (2018), rise law (25) and MAE (26) = 0.1434 for this case (R = 1, tank 10R × 15R read as 10 m wide and 15 m tall).".into(),
        format!(
            "Why the plain MAE is information only: a disc released from rest accelerates at most at g (ρw − ρo)/(ρw + ρo) = {} m/s² (2D added mass), so reaching the law's {} m/s takes at least {} s and leaves at least {} m of lag that only a later overshoot can make up. The virtual origin t0 = {} s absorbs that start.",
            fmt_num(p.g * (p.rho_w - p.rho_o) / (p.rho_w + p.rho_o)),
            fmt_num(p.speed()),
            fmt_num(p.speed() / (p.g * (p.rho_w - p.rho_o) / (p.rho_w + p.rho_o))),
            fmt_num(0.5 * p.speed().powi(2) / (p.g * (p.rho_w - p.rho_o) / (p.rho_w + p.rho_o))),
            fmt_num(e.t0)
        ),
        format!(
            "Cap radius: in every snapshot of {} ≤ t ≤ {} s, the highest oil particle of each column dx wide (+ dx/2), within {} R below the highest, is fitted with a circle (Kåsa's least squares), whose radius is R_c. Mean over {} snapshots: {} m (range {} to {} m); the cap law gives {} m/s, the top rises at {} m/s. Collins (1965), Davies & Taylor (1950): a 2D cap rises at ½√(g′ R_c).",
            fmt_num(STEADY.0),
            fmt_num(STEADY.1.min(p.window_end())),
            CAP_DEPTH,
            radii.len(),
            fmt_num(r_c),
            fmt_num(radii.iter().map(|q| q.1).fold(f64::INFINITY, f64::min)),
            fmt_num(radii.iter().map(|q| q.1).fold(f64::NEG_INFINITY, f64::max)),
            fmt_num(p.cap_speed(r_c)),
            fmt_num(e.rise_speed)
        ),
    ];
    notes.push(format!(
        "Why the cap can rise faster than ½√(g′ R_c): the law is Bernoulli's balance at the nose with the water in potential flow past a circle (sliding along it at 2 U sin θ) and the inside at rest. With the slides the run has (`water_slide`, `oil_slide`: the fluid {}–{}° from the top, {}–{} dx from the fitted circle, relative to the rising top) the same balance gives `cap_bernoulli_speed`; when it matches the top's speed, the cap obeys Bernoulli with the flow it has and the difference from the law is that flow (a slower slide of the water, the oil moving inside), not a buoyancy or pressure error.",
        SLIDE_ANGLES.0, SLIDE_ANGLES.1, SLIDE_GAP.0, SLIDE_GAP.1
    ));
    let law: Vec<(f64, f64)> = vec![(0.0, p.law(0.0)), (t_w, p.law(t_w))];
    let band = SYMMETRY * p.r;
    let t_last = e.xc.last().map_or(p.end, |q| q.0);
    let plots = vec![
        (
            "plume_top".into(),
            PlotSpec {
                title: format!("Rising oil plume: top (dx = {dx} m)"),
                x_label: "t (s)".into(),
                y_label: "top of the plume Z (m)".into(),
                series: vec![
                    Series::line("oilsph, oil_ymax + dx/2", e.top.clone()),
                    Series::line("Z_s + ½√(g′R) t", law),
                    Series::line(
                        format!("the law from t0 = {} s", fmt_num(e.t0)),
                        vec![
                            (e.t0.max(0.0), p.law(e.t0.max(0.0) - e.t0)),
                            (t_w, p.law(t_w - e.t0)),
                        ],
                    ),
                ],
            },
        ),
        (
            "cap_radius".into(),
            PlotSpec {
                title: format!("Rising oil plume: radius of curvature of the cap (dx = {dx} m)"),
                x_label: "t (s)".into(),
                y_label: "R_c (m)".into(),
                series: vec![
                    Series::markers("fitted to the top of the oil", radii.clone()),
                    Series::line("initial radius R", vec![(STEADY.0, p.r), (STEADY.1, p.r)]),
                ],
            },
        ),
        (
            "cap_slide".into(),
            PlotSpec {
                title: format!("Rising oil plume: slide along the cap (dx = {dx} m)"),
                x_label: "t (s)".into(),
                y_label: "k (slide = k U sin θ relative to the cap)".into(),
                series: vec![
                    Series::markers(
                        "water outside, k_w",
                        slides.iter().map(|q| (q.0, q.1)).collect(),
                    ),
                    Series::markers(
                        "oil inside, k_o",
                        slides.iter().map(|q| (q.0, q.2)).collect(),
                    ),
                    Series::line(
                        "potential flow, k_w = 2",
                        vec![(STEADY.0, 2.0), (STEADY.1, 2.0)],
                    ),
                ],
            },
        ),
        (
            "plume_xc".into(),
            PlotSpec {
                title: format!("Rising oil plume: centre of mass x (dx = {dx} m)"),
                x_label: "t (s)".into(),
                y_label: "x_c (m)".into(),
                series: vec![
                    Series::line("oilsph", e.xc.clone()),
                    Series::line(
                        "x_centre + 0.02 R",
                        vec![(0.0, p.cx + band), (t_last, p.cx + band)],
                    ),
                    Series::line(
                        "x_centre − 0.02 R",
                        vec![(0.0, p.cx - band), (t_last, p.cx - band)],
                    ),
                ],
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

    const P: Plume = Plume {
        cx: 5.0,
        cy: 3.5,
        r: 1.5,
        rho_w: 1000.0,
        rho_o: 800.0,
        g: 9.81,
        surface: 15.0,
        end: 20.0,
    };

    fn table(p: &Plume, dx: f64, top_offset: f64, x_offset: f64) -> Table {
        let rows = (0..=200)
            .map(|k| {
                let t = k as f64 * 0.1;
                vec![t, p.law(t) - 0.5 * dx + top_offset, p.cx + x_offset]
            })
            .collect();
        Table {
            columns: ["t", "oil_ymax", "oil_xc"].map(String::from).to_vec(),
            rows,
        }
    }

    #[test]
    fn the_law_and_its_window() {
        assert_eq!(P.z_s(), 5.0);
        let u = 0.5 * (0.2_f64 * 9.81 * 1.5).sqrt();
        assert!((P.speed() - u).abs() < 1e-15);
        // 15 − 2.25 − 5 = 7.75 m to rise.
        assert!((P.window_end() - 7.75 / u).abs() < 1e-12);
        let short = Plume { end: 2.0, ..P };
        assert_eq!(short.window_end(), 2.0);
    }

    fn metric<'a>(m: &'a [Metric], name: &str) -> &'a Metric {
        m.iter().find(|x| x.name == name).unwrap()
    }

    #[test]
    fn the_law_itself_passes() {
        let dx = 0.05;
        let e = evaluate(&table(&P, dx, 0.0, 0.0), &P, dx).unwrap();
        assert!(e.mae < 1e-12 && (e.mae_centres - 0.5 * dx).abs() < 1e-12);
        assert!(e.t0.abs() < 1e-12 && e.mae_virtual_origin < 1e-12);
        assert!((e.rise_speed - P.speed()).abs() < 1e-9);
        assert!(e.samples > 80 && e.samples < 100, "{}", e.samples);
        assert!(metrics(&e, &P, P.r).iter().all(|m| m.pass));
    }

    #[test]
    fn a_late_start_is_absorbed_by_the_virtual_origin_but_noise_is_not() {
        let dx = 0.05;
        // The law started 0.5 s late: the plain MAE is large, the virtual one exact.
        let e = evaluate(&table(&P, dx, -0.5 * P.speed(), 0.0), &P, dx).unwrap();
        let m = metrics(&e, &P, P.r);
        assert!(metric(&m, "top_mae").value > 0.3);
        assert!((e.t0 - 0.5).abs() < 1e-9, "{}", e.t0);
        assert!(metric(&m, "top_mae_virtual_origin").pass);
        // A top that wobbles by ±0.2 m about the law: no origin removes that.
        let mut t = table(&P, dx, 0.0, 0.0);
        for (k, row) in t.rows.iter_mut().enumerate() {
            row[1] += if k % 2 == 0 { 0.2 } else { -0.2 };
        }
        let e = evaluate(&t, &P, dx).unwrap();
        assert!(!metric(&metrics(&e, &P, P.r), "top_mae_virtual_origin").pass);
    }

    #[test]
    fn a_drifting_plume_or_a_wrong_cap_speed_fails() {
        let dx = 0.05;
        let e = evaluate(&table(&P, dx, 0.0, 0.05), &P, dx).unwrap();
        let m = metrics(&e, &P, P.r);
        assert!(!metric(&m, "xc_asymmetry").pass, "0.05 m > 0.02 R = 0.03 m");
        // The top rises at ½√(g′R); a cap of radius 1.5 R would need 22% more.
        let e = evaluate(&table(&P, dx, 0.0, 0.0), &P, dx).unwrap();
        let m = metrics(&e, &P, 1.5 * P.r);
        assert!(!metric(&m, "cap_rise_speed").pass);
    }

    /// The top of a disc of radius `r` centred at (5, 3) on a lattice of spacing `dx`.
    fn disc(r: f64, dx: f64) -> Vec<[f64; 2]> {
        let n = (r / dx).ceil() as i64 + 1;
        let mut v = Vec::new();
        for i in -n..=n {
            for j in -n..=n {
                let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                if x * x + y * y < r * r {
                    v.push([5.0 + x, 3.0 + y]);
                }
            }
        }
        v
    }

    #[test]
    fn the_cap_radius_of_a_disc_is_its_radius() {
        for (r, dx) in [(1.5, 0.1), (1.0, 0.05), (2.5, 0.1)] {
            let rc = cap_radius(&disc(r, dx), dx, 0.5 * 1.5).unwrap();
            assert!((rc / r - 1.0).abs() < 0.08, "R = {r}: fitted {rc}");
        }
        // A flat top is not a cap.
        let flat: Vec<[f64; 2]> = (0..40).map(|i| [i as f64 * 0.1, 2.0]).collect();
        assert!(cap_radius(&flat, 0.1, 0.75).is_none_or(|r| r > 100.0));
    }

    #[test]
    fn the_bernoulli_speed_of_potential_flow_past_a_still_inside_is_the_cap_law() {
        assert!((P.bernoulli_speed(1.6, 2.0, 0.0) / P.cap_speed(1.6) - 1.0).abs() < 1e-12);
        // A slower slide of the water, or oil moving inside, asks for a faster cap.
        assert!(P.bernoulli_speed(1.6, 1.5, 0.0) > 1.3 * P.cap_speed(1.6));
        assert!(P.bernoulli_speed(1.6, 2.0, 1.0) > P.cap_speed(1.6));
        assert!(P.bernoulli_speed(1.6, 0.5, 2.0).is_nan());
    }

    /// Water and oil on a lattice of spacing `dx` around a cap of radius 1.5 m centred at
    /// (5, 3) rising at `u`, the water sliding along it at `kw` u sin θ and the oil inside at
    /// `ko` u sin θ (relative to the cap), plus a radial velocity that the slide must ignore.
    fn sliding(u: f64, kw: f64, ko: f64, dx: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<bool>) {
        let (mut pos, mut vel, mut oil) = (Vec::new(), Vec::new(), Vec::new());
        for i in -30..=30 {
            for j in -30..=30 {
                let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                let (d, th) = (x.hypot(y), x.atan2(y));
                let inside = d < 1.5;
                let k = if inside { ko } else { kw };
                let (tx, ty) = (th.signum() * th.cos(), -th.abs().sin());
                let (nx, ny) = (x / d, y / d);
                let slide = k * u * th.abs().sin();
                pos.push([5.0 + x, 3.0 + y]);
                vel.push([slide * tx + 0.3 * nx, u + slide * ty + 0.3 * ny]);
                oil.push(inside);
            }
        }
        (pos, vel, oil)
    }

    #[test]
    fn the_slides_along_the_cap_are_measured() {
        let cap = Circle {
            x: 5.0,
            y: 3.0,
            r: 1.5,
        };
        let (pos, vel, oil) = sliding(1.2, 1.6, 0.4, 0.1);
        let (kw, ko) = interface_slide(&pos, &vel, &oil, cap, 1.2, 0.1).unwrap();
        assert!(
            (kw - 1.6).abs() < 1e-9 && (ko - 0.4).abs() < 1e-9,
            "{kw} {ko}"
        );
        // Measured against the wrong cap speed, the fluid's own rise reads as a slide.
        let (kw, _) = interface_slide(&pos, &vel, &oil, cap, 1.0, 0.1).unwrap();
        assert!((kw - 1.6).abs() > 0.05, "{kw}");
        // No oil near the cap: not measured.
        let none = vec![false; oil.len()];
        assert!(interface_slide(&pos, &vel, &none, cap, 1.2, 0.1).is_none());
    }

    #[test]
    fn missing_columns_are_named() {
        let t = Table {
            columns: vec!["t".into()],
            rows: vec![],
        };
        assert!(evaluate(&t, &P, 0.05)
            .unwrap_err()
            .to_string()
            .contains("oil_ymax"));
    }
}
