//! The numerical wave flume: a piston wavemaker, damping zones ([`damping`]) and
//! free-surface gauges ([`gauges`]), resolved from the `[wavemaker]`, `[[damping]]` and
//! `[gauges]` sections of a case ([`crate::case::flume`]) into the [`crate::case::Case`].
//!
//! A flume is otherwise an ordinary case: the bed, a beach and an end wall are wall
//! polylines; the paddle is one more wall (usually a vertical segment), a body whose
//! prescribed motion is a translation by the wavemaker signal X(t) ([`crate::bodies`]).
//! The integrator moves it through [`crate::integrate::RateSystem::constrain`] after each
//! update of the state, with the time of that state.

pub mod damping;
pub mod gauges;

pub use damping::DampingZone;
pub use gauges::{gauge_name, surface_height, GaugeTable, Gauges};

use crate::bodies::{Path, Prescribed};
use crate::case::flume::{defaults, TableInterpolationSpec, WaveKind, WavemakerSpec};
use crate::case::resolve::Wavemaker;
use crate::case::{Case, CaseError, CaseSpec, WallSpec};
use crate::math::{vector, Real, Vector};
use crate::physics::SphParams;
use crate::waves::{
    CnoidalPaddle, CnoidalWave, LinearWave, Paddle, RegularPaddle, SolitaryPaddle,
    StreamFunctionPaddle, StreamFunctionWave, TableInterpolation, TablePaddle, WaveError,
};

fn finite_positive(x: Real) -> bool {
    x.is_finite() && x > 0.0
}

/// The damping zones of `case`, validated; one summary line each.
pub fn damping_zones(
    case: &CaseSpec,
    summary: &mut Vec<String>,
) -> Result<Vec<DampingZone>, CaseError> {
    let mut out = Vec::new();
    for (k, d) in case.damping.iter().enumerate() {
        let f = |n: &str| format!("damping[{k}].{n}");
        for (name, v) in [("from", d.from), ("to", d.to)] {
            if !v.is_finite() {
                return Err(CaseError::new(
                    f(name),
                    format!("must be a finite x in m, got {v}"),
                    "give the x where the damping starts (from) and where it is full (to)",
                ));
            }
        }
        if d.from == d.to {
            return Err(CaseError::new(
                f("to"),
                format!("equals from ({} m): the ramp has no length", d.from),
                "make the zone one to two wavelengths long, e.g. from = 10.0, to = 13.0",
            ));
        }
        if !(d.strength.is_finite() && d.strength >= 0.0) {
            return Err(CaseError::new(
                f("strength"),
                format!("must be a non-negative rate in 1/s, got {}", d.strength),
                format!("use {} (the default)", defaults::DAMPING_STRENGTH),
            ));
        }
        out.push(DampingZone {
            from: d.from,
            to: d.to,
            strength: d.strength,
        });
        summary.push(format!(
            "damping[{k}]: x from {} to {} m (full beyond), strength {} 1/s",
            d.from, d.to, d.strength
        ));
    }
    Ok(out)
}

fn wave_error(e: WaveError, kind: WaveKind) -> CaseError {
    match e {
        WaveError::InvalidParameter {
            name,
            value,
            reason,
        } => {
            let field = match name {
                "h_wave" | "height" => "height",
                "ramp duration" => "ramp",
                n => n,
            };
            CaseError::new(
                format!("wavemaker.{field}"),
                format!("{value}: {reason}"),
                "give a physical value (SI units)",
            )
        }
        WaveError::NoCnoidalSolution {
            min_period,
            height,
            depth,
            ..
        } => CaseError::new(
            "wavemaker.period",
            format!(
                "first-order cnoidal theory has no wave this short for H = {height} m, d = {depth} m \
                 (its shortest period is {min_period:.3} s)"
            ),
            "use a longer period, or wave = \"regular\" (linear theory) for short waves",
        ),
        WaveError::TooHigh { height, highest } => CaseError::new(
            "wavemaker.height",
            format!(
                "{height}: no steady stream-function wave this high exists for this period and \
                 depth (the highest is about {highest:.3} m; beyond it the wave breaks)"
            ),
            "lower the height, or lengthen the period",
        ),
        WaveError::InvalidTable { reason } => CaseError::new(
            "wavemaker.samples",
            format!("the motion table is not usable: {reason}"),
            "give at least two (t, x) rows with strictly increasing t",
        ),
        other => CaseError::new(
            "wavemaker",
            format!("the {} motion cannot be set up: {other}", kind.name()),
            "check height, period and depth",
        ),
    }
}

/// The wavemaker of `case`, validated: the paddle's motion, with its ramp and start.
pub fn wavemaker(
    resolved: &Case,
    w: &WavemakerSpec,
    params: &SphParams,
    warnings: &mut Vec<String>,
) -> Result<Wavemaker, CaseError> {
    let case = &resolved.spec;
    let kind = w.wave;
    let name = kind.name();
    if w.wall >= case.walls.len() {
        return Err(CaseError::new(
            "wavemaker.wall",
            format!(
                "wall index {} does not exist: the case has {} wall(s)",
                w.wall,
                case.walls.len()
            ),
            "give the index (from 0) of the paddle in [[walls]]",
        ));
    }
    // Keys each motion uses; the others must be absent.
    let used: &[&str] = match kind {
        WaveKind::Regular => &["height", "period", "depth", "stroke", "phase", "order"],
        WaveKind::Cnoidal | WaveKind::StreamFunction => &["height", "period", "depth"],
        WaveKind::Solitary => &["height", "depth"],
        WaveKind::Table => &["table", "samples"],
    };
    let present = [
        ("height", w.height.is_some()),
        ("period", w.period.is_some()),
        ("depth", w.depth.is_some()),
        ("stroke", w.stroke.is_some()),
        ("phase", w.phase.is_some()),
        ("order", w.order.is_some()),
        ("table", w.table.is_some()),
        ("samples", w.samples.is_some()),
    ];
    for (key, is) in present {
        if is && !used.contains(&key) {
            return Err(CaseError::new(
                format!("wavemaker.{key}"),
                format!("is not used by wave = \"{name}\""),
                format!("a {name} wavemaker takes {}; remove {key}", used.join(", ")),
            ));
        }
    }
    let need = |key: &str, v: Option<Real>, fix: &str| -> Result<Real, CaseError> {
        match v {
            None => Err(CaseError::new(
                format!("wavemaker.{key}"),
                format!("is missing: wave = \"{name}\" needs it"),
                fix.to_string(),
            )),
            Some(x) if !finite_positive(x) => Err(CaseError::new(
                format!("wavemaker.{key}"),
                format!("must be positive and finite, got {x}"),
                fix.to_string(),
            )),
            Some(x) => Ok(x),
        }
    };
    let height = || need("height", w.height, "give the wave height H in m");
    let depth = || {
        need(
            "depth",
            w.depth,
            "give the still-water depth at the paddle in m",
        )
    };
    let gy = -params.gravity.y;
    let g = || -> Result<Real, CaseError> {
        if gy > 0.0 && gy.is_finite() && params.gravity.x == 0.0 {
            Ok(gy)
        } else {
            Err(CaseError::new(
                "physics.gravity",
                format!(
                    "a {name} wavemaker needs gravity along -y, got {:?}",
                    case.physics.gravity
                ),
                "use gravity = [0.0, -9.81]",
            ))
        }
    };
    let (paddle, period, what) = match kind {
        WaveKind::Regular => {
            let period = need("period", w.period, "give the wave period T in s, e.g. 1.5")?;
            let (paddle, what) = match (w.height, w.stroke) {
                (Some(_), Some(_)) => {
                    return Err(CaseError::new(
                        "wavemaker.stroke",
                        "both height and stroke are given".to_string(),
                        "give the wave height (the stroke then follows from Biesel's transfer function) or the stroke, not both",
                    ))
                }
                (None, None) => {
                    return Err(CaseError::new(
                        "wavemaker.height",
                        "is missing: wave = \"regular\" needs height (with depth) or stroke"
                            .to_string(),
                        "give height = H and depth = d in m, or stroke = S in m",
                    ))
                }
                (Some(_), None) => {
                    let h = height()?;
                    let d = depth()?;
                    let lin = LinearWave::new(period, d, g()?).map_err(|e| wave_error(e, kind))?;
                    let order = w.order.unwrap_or(1);
                    let m = match order {
                        1 => RegularPaddle::from_height(h, period, d, g()?),
                        2 => RegularPaddle::second_order(h, period, d, g()?),
                        other => {
                            return Err(CaseError::new(
                                "wavemaker.order",
                                format!("must be 1 or 2, got {other}"),
                                "use order = 1 (linear generation) or order = 2 (Madsen's second-order piston)",
                            ))
                        }
                    }
                    .map_err(|e| wave_error(e, kind))?;
                    let mut what = format!(
                        "regular wave H = {h} m, T = {period} s, d = {d} m: L = {:.4} m, kd = {:.3} \
                         (linear theory), stroke S = {:.4} m (Biesel H/S = {:.4})",
                        lin.length,
                        lin.kd(),
                        m.stroke,
                        lin.biesel_ratio()
                    );
                    if order == 2 {
                        what.push_str(&format!(
                            ", second harmonic {:.3e} m (Madsen's second order)",
                            m.second
                        ));
                    }
                    (m, what)
                }
                (None, Some(s)) => {
                    if w.order.is_some() {
                        return Err(CaseError::new(
                            "wavemaker.order",
                            "is used with height, not with stroke".to_string(),
                            "give height and depth with order = 2, or remove order",
                        ));
                    }
                    if !(s.is_finite() && s >= 0.0) {
                        return Err(CaseError::new(
                            "wavemaker.stroke",
                            format!("must be a non-negative length in m, got {s}"),
                            "give the full stroke S in m (the paddle moves between -S/2 and S/2)",
                        ));
                    }
                    let m =
                        RegularPaddle::from_stroke(s, period).map_err(|e| wave_error(e, kind))?;
                    let what = match w.depth {
                        Some(d) if finite_positive(d) => {
                            let lin = LinearWave::new(period, d, g()?)
                                .map_err(|e| wave_error(e, kind))?;
                            format!(
                                "regular motion S = {s} m, T = {period} s: in d = {d} m, H = {:.4} m, L = {:.4} m (linear theory)",
                                lin.height_from_stroke(s),
                                lin.length
                            )
                        }
                        _ => format!("regular motion S = {s} m, T = {period} s"),
                    };
                    (m, what)
                }
            };
            let phase = w.phase.unwrap_or(0.0);
            if !phase.is_finite() {
                return Err(CaseError::new(
                    "wavemaker.phase",
                    format!("must be a finite angle in degrees, got {phase}"),
                    "give the phase of the paddle's sine in degrees, e.g. 90",
                ));
            }
            let paddle = paddle.with_phase(phase.to_radians());
            let what = if phase != 0.0 {
                format!("{what}, phase {phase} deg")
            } else {
                what
            };
            (Paddle::from(paddle), Some(period), what)
        }
        WaveKind::Cnoidal => {
            let h = height()?;
            let period = need("period", w.period, "give the wave period T in s, e.g. 2.0")?;
            let d = depth()?;
            let wave = CnoidalWave::new(h, period, d, g()?).map_err(|e| wave_error(e, kind))?;
            let m = CnoidalPaddle::new(wave, CnoidalPaddle::DEFAULT_STEPS)
                .map_err(|e| wave_error(e, kind))?;
            let what = format!(
                "cnoidal wave H = {h} m, T = {period} s, d = {d} m: m = 1 - {:.3e}, L = {:.4} m, \
                 c = {:.4} m/s, crest {:.4} m, trough {:.4} m (first-order theory), stroke {:.4} m (Goring)",
                wave.m1,
                wave.length,
                wave.celerity,
                wave.crest(),
                wave.trough,
                m.stroke()
            );
            (Paddle::from(m), Some(period), what)
        }
        WaveKind::StreamFunction => {
            let h = height()?;
            let period = need("period", w.period, "give the wave period T in s, e.g. 2.0")?;
            let d = depth()?;
            let wave =
                StreamFunctionWave::new(h, period, d, g()?).map_err(|e| wave_error(e, kind))?;
            let m = StreamFunctionPaddle::new(wave, StreamFunctionPaddle::DEFAULT_STEPS)
                .map_err(|e| wave_error(e, kind))?;
            let wave = m.wave();
            let what = format!(
                "stream-function wave H = {h} m, T = {period} s, d = {d} m: {} modes, L = {:.4} m, \
                 c = {:.4} m/s, crest {:.4} m, trough {:.4} m, stroke {:.4} m (Goring)",
                wave.order,
                wave.length,
                wave.celerity,
                wave.crest,
                wave.trough,
                m.stroke()
            );
            (Paddle::from(m), Some(period), what)
        }
        WaveKind::Solitary => {
            let h = height()?;
            let d = depth()?;
            let m = SolitaryPaddle::new(h, d, g()?, SolitaryPaddle::DEFAULT_STEPS)
                .map_err(|e| wave_error(e, kind))?;
            let what = format!(
                "solitary wave H = {h} m, d = {d} m: c = {:.4} m/s, stroke {:.4} m over {:.3} s (Goring)",
                m.celerity(),
                m.stroke(),
                m.duration()
            );
            (Paddle::from(m), None, what)
        }
        WaveKind::Table => {
            let Some(samples) = &w.samples else {
                return Err(match &w.table {
                    Some(t) => CaseError::new(
                        "wavemaker.table",
                        format!("the table file \"{t}\" has not been read"),
                        "load the case with oilsph-io (oilsph run/check do), which reads the file",
                    ),
                    None => CaseError::new(
                        "wavemaker.table",
                        "is missing: wave = \"table\" needs a table file or inline samples"
                            .to_string(),
                        "give table = \"paddle.csv\" (rows t, x; relative to the case file) or samples = [[t, x], ...]",
                    ),
                });
            };
            let t: Vec<Real> = samples.iter().map(|s| s[0]).collect();
            let x: Vec<Real> = samples.iter().map(|s| s[1]).collect();
            let method = match w.interpolation {
                TableInterpolationSpec::Parabolic => TableInterpolation::Parabolic,
                TableInterpolationSpec::Monotone => TableInterpolation::Monotone,
            };
            let m = TablePaddle::from_samples(&t, &x, method).map_err(|e| {
                let mut err = wave_error(e, kind);
                if w.table.is_some() {
                    err.field = "wavemaker.table".into();
                }
                err
            })?;
            if x[0] != 0.0 {
                warnings.push(format!(
                    "wavemaker: the table starts at x = {} m, so the paddle starts that far from where [[walls]] puts it",
                    x[0]
                ));
            }
            let what = format!(
                "table motion, {} samples from t = {} to {} s, x from {} to {} m",
                t.len(),
                t[0],
                t[t.len() - 1],
                x.iter().copied().fold(Real::INFINITY, Real::min),
                x.iter().copied().fold(Real::NEG_INFINITY, Real::max)
            );
            (Paddle::from(m), None, what)
        }
    };
    let ramp = match (w.ramp, period) {
        (Some(r), _) => {
            if !(r.is_finite() && r >= 0.0) {
                return Err(CaseError::new(
                    "wavemaker.ramp",
                    format!("must be a non-negative duration in s, got {r}"),
                    "use one or two wave periods, or 0 for no ramp",
                ));
            }
            r
        }
        (None, Some(t)) => defaults::RAMP_PERIODS * t,
        (None, None) => 0.0,
    };
    let paddle = if ramp > 0.0 {
        paddle.ramped(ramp).map_err(|e| wave_error(e, kind))?
    } else {
        paddle
    };
    if !(w.start.is_finite() && w.start >= 0.0) {
        return Err(CaseError::new(
            "wavemaker.start",
            format!("must be a non-negative time in s, got {}", w.start),
            "give the time at which the paddle starts, e.g. start = 0.0",
        ));
    }
    let dir = vector(w.direction);
    if !(dir.is_finite() && dir.length() > 0.0) {
        return Err(CaseError::new(
            "wavemaker.direction",
            format!(
                "must be a finite, non-zero direction, got {:?}",
                w.direction
            ),
            "use direction = [1.0, 0.0] for a paddle at the left end",
        ));
    }
    // A vertical paddle off the lattice lines x = i dx leaves a gap of more than dx between
    // the water and the paddle particles, and a spurious jet rises along the paddle.
    for c in &case.walls[w.wall].points {
        let off = c[0] / case.resolution.dx;
        if w.direction[1] == 0.0 && (off - off.round()).abs() > 1e-6 {
            warnings.push(format!(
                "wavemaker: the paddle (walls[{}]) at x = {} m is not on a multiple of dx = {} m, so the first water column is not dx/2 from it; put it at x = {} m",
                w.wall,
                c[0],
                case.resolution.dx,
                off.round() * case.resolution.dx
            ));
            break;
        }
    }
    let motion = Prescribed {
        path: Path::Translation {
            signal: paddle,
            direction: dir.normalize(),
        },
        start: w.start,
    };
    let wall = &case.walls[w.wall];
    let pts: Vec<Vector> = wall.points.iter().map(|c| vector(*c)).collect();
    let e = dir.normalize();
    let (xmin, xmax) = sweep_range(&motion, e, case.time.end.max(0.0));
    let paddle_x = pts.iter().map(|p| p.x).fold(Real::INFINITY, Real::min);
    let summary = format!(
        "wavemaker on walls[{}], direction {}: {what}; ramp {ramp} s from t = {} s; X between {xmin:.4} and {xmax:.4} m",
        w.wall, e, w.start
    );
    Ok(Wavemaker {
        wall: w.wall,
        motion,
        wave: kind,
        height: w.height,
        period,
        depth: w.depth,
        ramp,
        t_full: w.start + ramp,
        paddle_x,
        summary,
    })
}

/// Smallest and largest displacement (m) of `motion` along `e` over [0, `t_end`] s.
pub fn sweep_range(motion: &Prescribed, e: Vector, t_end: Real) -> (Real, Real) {
    let n = 20_000;
    (0..=n)
        .map(|k| motion.pose(t_end * k as Real / n as Real).offset.dot(e))
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
}

/// At most this many gauges on a line (each is a column of `diagnostics.csv`).
pub const MAX_GAUGES: u64 = 10_000;

/// The gauges of `case`, validated; one summary line.
pub fn gauges(
    g: &crate::case::GaugesSpec,
    case: &Case,
    summary: &mut Vec<String>,
) -> Result<Gauges, CaseError> {
    let (dx, lo, hi) = (case.dx, case.domain_min, case.domain_max);
    if let Some(l) = &g.line {
        for (name, v) in [("from", l.from), ("to", l.to)] {
            if !v.is_finite() {
                return Err(CaseError::new(
                    format!("gauges.line.{name}"),
                    format!("must be a finite x in m, got {v}"),
                    "give the x of the first (from) and last (to) gauge of the line",
                ));
            }
        }
        if l.count == 0 || l.count as u64 > MAX_GAUGES {
            return Err(CaseError::new(
                "gauges.line.count",
                format!("must be between 1 and {MAX_GAUGES}, got {}", l.count),
                "give the number of gauges on the line, e.g. count = 9 (each is a column of diagnostics.csv)",
            ));
        }
    }
    let all = g.positions();
    if all.is_empty() {
        return Err(CaseError::new(
            "gauges",
            "no gauge is defined".to_string(),
            "give x = [...] or line = { from, to, count }, or remove [gauges]",
        ));
    }
    let mut x = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for (k, &xk) in all.iter().enumerate() {
        let field = if k < g.x.len() {
            format!("gauges.x[{k}]")
        } else {
            "gauges.line".to_string()
        };
        if !(xk.is_finite() && xk >= lo.x && xk <= hi.x) {
            return Err(CaseError::new(
                field,
                format!(
                    "gauge at x = {xk} m is outside the domain ({} to {} m)",
                    lo.x, hi.x
                ),
                "put the gauges inside the domain",
            ));
        }
        let support = case.support();
        if case.period_x.is_some() && (xk - lo.x < support || hi.x - xk < support) {
            // Its kernel sum does not look across the periodic ends.
            return Err(CaseError::new(
                field,
                format!(
                    "gauge at x = {xk} m is closer than one kernel support ({support} m) to a periodic end ({} or {} m)",
                    lo.x, hi.x
                ),
                "move the gauge at least one kernel support away from the ends",
            ));
        }
        let name = gauge_name(xk);
        // A position repeated to the mm (e.g. in x and on the line) is kept once.
        if !names.contains(&name) {
            names.push(name);
            x.push(xk);
        }
    }
    let still_level = case.still_level;
    if let Some(iv) = g.interval {
        if !finite_positive(iv) {
            return Err(CaseError::new(
                "gauges.interval",
                format!("must be a positive time in s, got {iv}"),
                "e.g. interval = 0.02 (at least 20 samples per wave period)",
            ));
        }
    }
    let gauges = Gauges {
        x,
        names,
        still_level,
        interval: g.interval,
        dy: defaults::GAUGE_STEP * dx,
    };
    summary.push(format!(
        "gauges: {} from x = {} to {} m, still level y = {} m, every {}",
        gauges.x.len(),
        gauges.x.iter().copied().fold(Real::INFINITY, Real::min),
        gauges.x.iter().copied().fold(Real::NEG_INFINITY, Real::max),
        gauges.still_level,
        match gauges.interval {
            Some(iv) => format!("{iv} s"),
            None => "diagnostics interval".into(),
        }
    ));
    Ok(gauges)
}

/// Elevation y (m) of the bed under `x` (m): the highest point at `x` of the walls of
/// `walls` (all but `skip`, the paddle) that lies at or below `below` (m, e.g. the still-water
/// level); if every wall at `x` is higher, the lowest of them. `None` if no wall spans `x`.
/// Vertical segments are ignored. For the local still-water depth h(x) = level − bed.
pub fn bed_elevation(
    walls: &[WallSpec],
    skip: Option<usize>,
    x: Real,
    below: Real,
) -> Option<Real> {
    let mut under: Option<Real> = None;
    let mut over: Option<Real> = None;
    for (k, w) in walls.iter().enumerate() {
        if Some(k) == skip {
            continue;
        }
        let pts: Vec<Vector> = w.points.iter().map(|c| vector(*c)).collect();
        for (a, b) in crate::geometry::segments(&pts, w.closed) {
            let (x0, x1) = (a.x.min(b.x), a.x.max(b.x));
            if a.x == b.x || x < x0 || x > x1 {
                continue;
            }
            let y = a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x);
            if y <= below {
                under = Some(under.map_or(y, |u: Real| u.max(y)));
            } else {
                over = Some(over.map_or(y, |o: Real| o.min(y)));
            }
        }
    }
    under.or(over)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wall(points: &[[Real; 2]]) -> WallSpec {
        WallSpec {
            name: None,
            points: points.to_vec(),
            closed: false,
            layers: 1,
            side: Default::default(),
            phase: None,
            slip: Default::default(),
            boundary: None,
        }
    }

    #[test]
    fn a_1_in_35_beach_discretises_evenly() {
        use crate::geometry::{discretise_polyline, distance_to_segment, offset_polyline};
        // The Ting & Kirby bed: flat, a 2 m ramp of 0.02 m, then 1:35.
        let bed: Vec<Vector> = [[-5.3, 0.0], [-2.0, 0.0], [0.0, 0.02], [15.4, 0.46]]
            .iter()
            .map(|c| vector(*c))
            .collect();
        let segs = crate::geometry::segments(&bed, false);
        for dx in [0.05, 0.016, 0.0125] {
            for layer in 0..3 {
                let depth = (layer as Real + 0.5) * dx;
                // Fluid above the bed (on the left of travel): particles on the right.
                let off = offset_polyline(&bed, false, depth, -1.0);
                let pts = discretise_polyline(&off, false, dx);
                for w in pts.windows(2) {
                    let d = w[0].distance(w[1]);
                    assert!(
                        (d - dx).abs() < 0.01 * dx,
                        "dx {dx}: spacing {d} at {}",
                        w[0]
                    );
                }
                for q in &pts {
                    assert!(q.y < 0.02 + q.x.max(0.0) / 35.0, "{q} above the bed");
                    let dist = segs
                        .iter()
                        .map(|(a, b)| distance_to_segment(*q, *a, *b))
                        .fold(Real::INFINITY, Real::min);
                    assert!(
                        (dist - depth).abs() < 1e-3 * dx,
                        "dx {dx}: {q} is {dist} from the bed"
                    );
                }
            }
        }
    }

    #[test]
    fn bed_of_a_beach() {
        let walls = [
            wall(&[[-6.0, 0.0], [-6.0, 0.8]]),
            wall(&[[-6.5, 0.0], [-2.0, 0.0], [0.0, 0.02], [14.0, 0.42]]),
        ];
        let bed = |x| bed_elevation(&walls, Some(0), x, 0.4).unwrap();
        assert_eq!(bed(-4.0), 0.0);
        assert!((bed(-1.0) - 0.01).abs() < 1e-12);
        assert!((bed(6.4) - (0.02 + 6.4 / 35.0)).abs() < 1e-12);
        // Above the still-water line: the bed itself.
        assert!((bed(14.0) - 0.42).abs() < 1e-12);
        assert_eq!(bed_elevation(&walls, Some(0), 20.0, 0.4), None);
        // The paddle is skipped; a vertical wall never counts.
        assert_eq!(bed_elevation(&walls[..1], None, -6.0, 0.4), None);
    }
}
