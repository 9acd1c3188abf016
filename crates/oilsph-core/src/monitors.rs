//! Monitors: how much of each phase is where, for `monitors.csv`.
//!
//! For a phase P of total mass M_P (kg/m in 2D) and its fluid particles i (mass m_i,
//! position (x_i, y_i), velocity (u_i, v_i)):
//! - **line** x = X: the share past the line, S = Σ_{x_i > X} m_i / M_P (column
//!   `P_past_x=X`), and the flux across it as a share of the phase per second,
//!   Φ = Σ_i m_i u_i δ(x_i − X) / M_P (1/s, column `P_flux_x=X`), δ the hat of half-width dx
//!   and unit integral, so that dS/dt ≈ Φ; for a line that moves with a body at velocity
//!   U_b, u_i − U_b (the flux across the moving line), so that dS/dt ≈ Φ still holds;
//! - **zone** Z (a polygon): the share inside, Σ_{r_i ∈ Z} m_i / M_P (column `name_P_share`).
//!   A point on an edge shared by two zones belongs to exactly one of them (the half-open
//!   crossing rule of [`crate::geometry::point_in_polygon`]), so zones that tile the domain
//!   sum to 1;
//! - **slick**: the share of P *at the free surface* (column `name_P_surface_share`): the
//!   particles that no particle of another phase covers, i.e. no particle of another
//!   phase in the same column (x binned by dx) lies more than dx/2 above them; and the
//!   slick's leading and trailing edges (`name_P_front_x`, `name_P_rear_x`, m): the x
//!   beyond which, and before which, a fraction q (default 0.01) of the surface
//!   particles' mass lies. NaN when P has no particle at the surface.
//! - **mode** (a box [x_a, x_b] × [y_a, y_b] and a wavelength λ, x_b − x_a = N λ): the
//!   wavelength-λ Fourier component of P's layer thickness inside the box,
//!   S = Σ_i f_i V_i e^{i k (x_i − x_a)} over x_a ≤ x_i < x_b, k = 2π/λ, V_i = m_i/ρ_i,
//!   f_i the share of the particle's slab inside [y_a, y_b] (below), written as the
//!   amplitude a = 2|S|/(x_b − x_a) (m, column `name_P_amplitude`) and the phase
//!   φ = arg S (rad, `name_P_phase`): a layer of thickness d0 + a cos(k(x − x_a) − φ)
//!   gives exactly a and φ. An interface η(x) = y0 + a cos kx crossing the box is such a
//!   layer (P below it: thickness η − y_a; above it: y_b − η, phase shifted by π), so a
//!   is the interface wave's amplitude whatever the wave does elsewhere (the free surface
//!   left out of the box). The lattice's own rows contribute nothing when the box holds a
//!   whole number of wavelengths. Each particle counts as a slab dx high (its volume
//!   spread over [y_i − dx/2, y_i + dx/2]), so a layer that moves across the box's lower
//!   or upper edge is counted as it moves: counted by its centre, a particle would enter
//!   only when its centre crosses, and a displacement of less than dx/2 at the edge
//!   (that of the fluid below a growing interface wave, e^{−k d} of the interface's at a
//!   distance d) would be missed, the amplitude's growth short by that share (28% for
//!   d = 0.2 m, k = 2π m⁻¹) until a whole row crosses.
//!
//! Sums run sequentially in storage order, so the values do not depend on the thread count.

use crate::case::resolve::{check, coords_finite, phase_index, simple_polygon, valid_name};
use crate::case::{monitors::defaults, CaseError, CaseSpec, MonitorKind};
use crate::geometry::point_in_polygon;
use crate::math::{vector, Real, Vector};
use crate::particles::{Kind, Particles};
use crate::physics::SphParams;

/// A resolved monitor.
#[derive(Clone, Debug, PartialEq)]
pub enum Monitor {
    /// A vertical line.
    Line {
        /// Name.
        name: String,
        /// x of the line (m), as built.
        x: Real,
        /// Phases reported.
        phases: Vec<u8>,
        /// The body it moves with, if any.
        follow: Option<String>,
    },
    /// A zone.
    Zone {
        /// Name.
        name: String,
        /// The polygon (m), as built.
        polygon: Vec<Vector>,
        /// Phases reported.
        phases: Vec<u8>,
        /// The body it moves with, if any.
        follow: Option<String>,
    },
    /// The slick of each phase.
    Slick {
        /// Name.
        name: String,
        /// The mass fraction left beyond the front and before the rear.
        quantile: Real,
        /// Phases reported.
        phases: Vec<u8>,
    },
    /// The wavelength-λ part of each phase's layer thickness in a box.
    Mode {
        /// Name.
        name: String,
        /// Lower corner of the box (m).
        min: Vector,
        /// Upper corner of the box (m).
        max: Vector,
        /// Wavelength λ (m).
        wavelength: Real,
        /// Phases reported.
        phases: Vec<u8>,
    },
}

impl Monitor {
    /// The monitor's name.
    pub fn name(&self) -> &str {
        match self {
            Monitor::Line { name, .. }
            | Monitor::Zone { name, .. }
            | Monitor::Slick { name, .. }
            | Monitor::Mode { name, .. } => name,
        }
    }

    /// The body it moves with, if any.
    pub fn follow(&self) -> Option<&str> {
        match self {
            Monitor::Line { follow, .. } | Monitor::Zone { follow, .. } => follow.as_deref(),
            Monitor::Slick { .. } | Monitor::Mode { .. } => None,
        }
    }

    fn phases(&self) -> &[u8] {
        match self {
            Monitor::Line { phases, .. }
            | Monitor::Zone { phases, .. }
            | Monitor::Slick { phases, .. }
            | Monitor::Mode { phases, .. } => phases,
        }
    }

    /// Its columns in `monitors.csv`, given the phase names.
    pub fn columns(&self, phase_names: &[String]) -> Vec<String> {
        let mut out = Vec::new();
        for &ph in self.phases() {
            let p = &phase_names[ph as usize];
            match self {
                Monitor::Line { x, .. } => {
                    out.push(format!("{p}_past_x={x:.3}"));
                    out.push(format!("{p}_flux_x={x:.3}"));
                }
                Monitor::Zone { name, .. } => out.push(format!("{name}_{p}_share")),
                Monitor::Slick { name, .. } => {
                    out.push(format!("{name}_{p}_surface_share"));
                    out.push(format!("{name}_{p}_front_x"));
                    out.push(format!("{name}_{p}_rear_x"));
                }
                Monitor::Mode { name, .. } => {
                    out.push(format!("{name}_{p}_amplitude"));
                    out.push(format!("{name}_{p}_phase"));
                }
            }
        }
        out
    }

    /// One line for `oilsph check`.
    pub fn summary(&self) -> String {
        let line = match self {
            Monitor::Line { name, x, .. } => format!("monitor {name}: line x = {x} m"),
            Monitor::Zone { name, polygon, .. } => {
                format!("monitor {name}: zone of {} vertices", polygon.len())
            }
            Monitor::Slick { name, quantile, .. } => {
                format!("monitor {name}: slick at the free surface, edges at the {quantile} mass fractions")
            }
            Monitor::Mode {
                name,
                min,
                max,
                wavelength,
                ..
            } => format!(
                "monitor {name}: the {wavelength} m wavelength of each layer's thickness in the box {min} to {max}"
            ),
        };
        match self.follow() {
            Some(b) => format!("{line}, moving with body {b}"),
            None => line,
        }
    }
}

/// Validates the `[[monitors]]` of `case`.
pub fn resolve(
    case: &CaseSpec,
    params: &SphParams,
    lo: Vector,
    hi: Vector,
    bodies: &[&str],
) -> Result<Vec<Monitor>, CaseError> {
    let mut out: Vec<Monitor> = Vec::new();
    let names: Vec<String> = params.phases.iter().map(|p| p.name.clone()).collect();
    let mut columns: Vec<String> = Vec::new();
    for (k, m) in case.monitors.iter().enumerate() {
        let f = |key: &str| format!("monitors[{k}].{key}");
        check(
            valid_name(&m.name),
            f("name"),
            format!("\"{}\" is not a usable name", m.name),
            "use letters, digits, _ and - only, e.g. name = \"trapped\"",
        )?;
        if let Some(j) = out.iter().position(|o| o.name() == m.name) {
            return Err(CaseError::new(
                f("name"),
                format!("the name \"{}\" is already used by monitors[{j}]", m.name),
                "give every monitor its own name",
            ));
        }
        let used: &[&str] = match m.kind {
            MonitorKind::Line => &["x", "follow"],
            MonitorKind::Zone => &["points", "min", "max", "follow"],
            MonitorKind::Slick => &["quantile"],
            MonitorKind::Mode => &["min", "max", "wavelength"],
        };
        for (key, is) in [
            ("x", m.x.is_some()),
            ("points", m.points.is_some()),
            ("min", m.min.is_some()),
            ("max", m.max.is_some()),
            ("quantile", m.quantile.is_some()),
            ("follow", m.follow.is_some()),
            ("wavelength", m.wavelength.is_some()),
        ] {
            if is && !used.contains(&key) {
                return Err(CaseError::new(
                    f(key),
                    format!("is not used by a {} monitor", m.kind.name()),
                    format!(
                        "a {} monitor takes {}; remove {key}",
                        m.kind.name(),
                        used.join(", ")
                    ),
                ));
            }
        }
        let phases: Vec<u8> = match &m.phases {
            None => (0..params.phases.len() as u8).collect(),
            Some(list) => {
                check(
                    !list.is_empty(),
                    f("phases"),
                    "is empty".into(),
                    "name at least one phase, or remove the key for all of them",
                )?;
                list.iter()
                    .map(|n| phase_index(&params.phases, n, f("phases")))
                    .collect::<Result<_, _>>()?
            }
        };
        let name = m.name.clone();
        let follow = m.follow.clone();
        if let Some(b) = &follow {
            check(
                bodies.contains(&b.as_str()),
                f("follow"),
                format!("no body is named \"{b}\""),
                format!("name one of the case's bodies: {}", bodies.join(", ")),
            )?;
        }
        let monitor = match m.kind {
            MonitorKind::Line => {
                let x = m.x.ok_or_else(|| {
                    CaseError::new(
                        f("x"),
                        "is missing: a line monitor needs x".to_string(),
                        "give the x of the line in m",
                    )
                })?;
                check(
                    x.is_finite() && x > lo.x && x < hi.x,
                    f("x"),
                    format!(
                        "the line x = {x} m lies outside the domain ({} to {} m)",
                        lo.x, hi.x
                    ),
                    "put the line inside the domain",
                )?;
                Monitor::Line {
                    name,
                    x,
                    phases,
                    follow,
                }
            }
            MonitorKind::Zone => {
                let polygon = match (&m.points, m.min, m.max) {
                    (Some(pts), None, None) => {
                        crate::case::resolve::vertices(
                            &f("points"),
                            pts,
                            3,
                            "a zone",
                            "list the vertices in order, e.g. points = [[0,0],[1,0],[1,1],[0,1]]",
                        )?;
                        let v: Vec<Vector> = pts.iter().map(|c| vector(*c)).collect();
                        simple_polygon(&f("points"), &v)?;
                        v
                    }
                    (None, Some(a), Some(b)) => {
                        for (key, c) in [("min", a), ("max", b)] {
                            check(
                                coords_finite(&c),
                                f(key),
                                format!("must be finite coordinates in m, got {c:?}"),
                                "give the lower and upper corners of the zone in m",
                            )?;
                        }
                        check(
                            a[0] < b[0] && a[1] < b[1],
                            f("min"),
                            format!("min {a:?} must be below max {b:?} in every direction"),
                            "give the lower and upper corners of the zone in m",
                        )?;
                        vec![
                            Vector::new(a[0], a[1]),
                            Vector::new(b[0], a[1]),
                            Vector::new(b[0], b[1]),
                            Vector::new(a[0], b[1]),
                        ]
                    }
                    _ => {
                        return Err(CaseError::new(
                            f("points"),
                            "a zone needs points, or min and max".to_string(),
                            "give points = [[x, y], ...] or min = [x, y] and max = [x, y]",
                        ))
                    }
                };
                Monitor::Zone {
                    name,
                    polygon,
                    phases,
                    follow,
                }
            }
            MonitorKind::Slick => {
                let q = m.quantile.unwrap_or(defaults::FRONT_QUANTILE);
                check(
                    q.is_finite() && (0.0..0.5).contains(&q),
                    f("quantile"),
                    format!("must lie in [0, 0.5), got {q}"),
                    "use 0.01 (the front leaves 1% of the slick beyond it)",
                )?;
                Monitor::Slick {
                    name,
                    quantile: q,
                    phases,
                }
            }
            MonitorKind::Mode => {
                let (Some(a), Some(b), Some(lambda)) = (m.min, m.max, m.wavelength) else {
                    return Err(CaseError::new(
                        f("wavelength"),
                        "a mode monitor needs min, max and wavelength".to_string(),
                        "give the box as min = [x, y], max = [x, y] and the wavelength in m",
                    ));
                };
                for (key, c) in [("min", a), ("max", b)] {
                    check(
                        coords_finite(&c),
                        f(key),
                        format!("must be finite coordinates in m, got {c:?}"),
                        "give the lower and upper corners of the box in m",
                    )?;
                }
                check(
                    a[0] < b[0] && a[1] < b[1],
                    f("min"),
                    format!("min {a:?} must be below max {b:?} in every direction"),
                    "give the lower and upper corners of the box in m",
                )?;
                let waves = (b[0] - a[0]) / lambda;
                check(
                    lambda.is_finite()
                        && lambda > 0.0
                        && waves.round() >= 1.0
                        && (waves - waves.round()).abs() <= 1e-6 * waves,
                    f("wavelength"),
                    format!(
                        "the box is {} m wide, {waves} wavelengths of {lambda} m: not a whole number",
                        b[0] - a[0]
                    ),
                    "make max.x − min.x a whole number of wavelengths (the lattice's rows then give no signal)",
                )?;
                Monitor::Mode {
                    name,
                    min: vector(a),
                    max: vector(b),
                    wavelength: lambda,
                    phases,
                }
            }
        };
        for c in monitor.columns(&names) {
            if columns.contains(&c) {
                return Err(CaseError::new(
                    format!("monitors[{k}]"),
                    format!("its column {c} repeats another monitor's"),
                    "remove the duplicate monitor",
                ));
            }
            columns.push(c);
        }
        out.push(monitor);
    }
    Ok(out)
}

/// The column names of all `monitors`, in order.
pub fn columns(monitors: &[Monitor], phase_names: &[String]) -> Vec<String> {
    monitors
        .iter()
        .flat_map(|m| m.columns(phase_names))
        .collect()
}

/// Where a monitor is now against where it was built: the displacement and the velocity
/// of the body it follows (both zero for a fixed monitor).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Frame {
    /// Translation from where the monitor was built (m).
    pub shift: Vector,
    /// Its velocity now (m/s): a line's flux is counted relative to it.
    pub velocity: Vector,
}

impl Frame {
    /// A monitor that does not move.
    pub const STILL: Frame = Frame {
        shift: Vector::ZERO,
        velocity: Vector::ZERO,
    };
}

/// Every monitor's values for the fluid particles of `p` (spacing `dx`, m), in the order
/// of [`columns`]. `frames[k]` moves monitor k from where it was built (the displacement
/// and velocity of the body it follows; [`Frame::STILL`] for a fixed one).
pub fn evaluate(
    monitors: &[Monitor],
    frames: &[Frame],
    p: &Particles,
    dx: Real,
    n_phases: usize,
) -> Vec<Real> {
    assert_eq!(monitors.len(), frames.len(), "one frame per monitor");
    let mut mass = vec![0.0; n_phases];
    for i in 0..p.len() {
        if p.kind[i] == Kind::Fluid {
            mass[p.phase[i] as usize] += p.mass[i];
        }
    }
    let share = |sum: Real, ph: u8| {
        let m = mass[ph as usize];
        if m > 0.0 {
            sum / m
        } else {
            Real::NAN
        }
    };
    let surface = if monitors.iter().any(|m| matches!(m, Monitor::Slick { .. })) {
        uncovered(p, dx, n_phases)
    } else {
        Vec::new()
    };
    let mut out = Vec::new();
    for (m, frame) in monitors.iter().zip(frames) {
        let d = frame.shift;
        for &ph in m.phases() {
            let of_phase = (0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid && p.phase[i] == ph);
            match m {
                Monitor::Line { x, .. } => {
                    let (mut past, mut flux) = (0.0, 0.0);
                    for i in of_phase {
                        let s = p.pos[i].x - (x + d.x);
                        if s > 0.0 {
                            past += p.mass[i];
                        }
                        let w = (1.0 - s.abs() / dx).max(0.0) / dx;
                        flux += p.mass[i] * (p.vel[i].x - frame.velocity.x) * w;
                    }
                    out.push(share(past, ph));
                    out.push(share(flux, ph));
                }
                Monitor::Zone { polygon, .. } => {
                    let inside: Real = of_phase
                        .filter(|&i| point_in_polygon(p.pos[i] - d, polygon))
                        .map(|i| p.mass[i])
                        .sum();
                    out.push(share(inside, ph));
                }
                Monitor::Slick { quantile, .. } => {
                    let mut at: Vec<(Real, Real)> = of_phase
                        .filter(|&i| surface[i])
                        .map(|i| (p.pos[i].x, p.mass[i]))
                        .collect();
                    let top: Real = at.iter().map(|a| a.1).sum();
                    out.push(share(top, ph));
                    at.sort_by(|a, b| a.0.total_cmp(&b.0));
                    out.push(mass_quantile(&at, 1.0 - quantile));
                    out.push(mass_quantile(&at, *quantile));
                }
                Monitor::Mode {
                    min,
                    max,
                    wavelength,
                    ..
                } => {
                    let (a, phi) = mode(p, of_phase, *min, *max, *wavelength, dx);
                    out.push(a);
                    out.push(phi);
                }
            }
        }
    }
    out
}

/// The amplitude (m) and phase (rad) of the wavelength-`lambda` part of the thickness of
/// the particles `of` inside the box [`min`, `max`] (see the module's documentation),
/// each particle spread over `dx` in y.
fn mode(
    p: &Particles,
    of: impl Iterator<Item = usize>,
    min: Vector,
    max: Vector,
    lambda: Real,
    dx: Real,
) -> (Real, Real) {
    let k = 2.0 * std::f64::consts::PI / lambda;
    let (mut re, mut im) = (0.0, 0.0);
    for i in of {
        let r = p.pos[i];
        // The share of the particle's height [y − dx/2, y + dx/2] inside [y_a, y_b].
        let inside = ((r.y + 0.5 * dx).min(max.y) - (r.y - 0.5 * dx).max(min.y)) / dx;
        if r.x >= min.x && r.x < max.x && inside > 0.0 {
            let v = p.mass[i] / p.rho[i] * inside.min(1.0);
            let (s, c) = (k * (r.x - min.x)).sin_cos();
            re += v * c;
            im += v * s;
        }
    }
    (2.0 * re.hypot(im) / (max.x - min.x), im.atan2(re))
}

/// The x (m) below which a fraction `q` of the mass of the (x, m) points `sorted` (by x)
/// lies; NaN without points.
fn mass_quantile(sorted: &[(Real, Real)], q: Real) -> Real {
    let total: Real = sorted.iter().map(|a| a.1).sum();
    if sorted.is_empty() || total <= 0.0 {
        return Real::NAN;
    }
    let target = q * total;
    let mut acc = 0.0;
    for &(x, m) in sorted {
        acc += m;
        if acc >= target {
            return x;
        }
    }
    sorted[sorted.len() - 1].0
}

/// For every particle, whether it is a fluid particle that no particle of another phase
/// covers: none in its column (x binned by `dx`) lies more than dx/2 above it.
fn uncovered(p: &Particles, dx: Real, n_phases: usize) -> Vec<bool> {
    use std::collections::HashMap;
    let bin = |r: Vector| (r.x / dx).floor() as i64;
    // The highest particle of each phase in each column.
    let mut top: HashMap<i64, Vec<Real>> = HashMap::new();
    for i in 0..p.len() {
        if p.kind[i] != Kind::Fluid {
            continue;
        }
        let t = top
            .entry(bin(p.pos[i]))
            .or_insert_with(|| vec![Real::NEG_INFINITY; n_phases]);
        let k = p.phase[i] as usize;
        t[k] = t[k].max(p.pos[i].y);
    }
    (0..p.len())
        .map(|i| {
            if p.kind[i] != Kind::Fluid {
                return false;
            }
            let t = &top[&bin(p.pos[i])];
            let ph = p.phase[i] as usize;
            !t.iter()
                .enumerate()
                .any(|(k, &y)| k != ph && y > p.pos[i].y + 0.5 * dx)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::{NewParticle, NO_BODY};

    const DX: Real = 0.1;

    /// Water 0 ≤ x < 4, 0 ≤ y < 1 with an oil slick 1 ≤ x < 2 on top (1 ≤ y < 1.2), and a
    /// drop of oil under the water at (3.05, 0.45).
    fn flume() -> Particles {
        let mut p = Particles::default();
        let mut add = |x: Real, y: Real, phase: u8, u: Real| {
            p.push(NewParticle {
                pos: Vector::new(x, y),
                vel: Vector::new(u, 0.0),
                rho: 1000.0,
                mass: if phase == 1 { 8.0 } else { 10.0 },
                phase,
                kind: Kind::Fluid,
                body: NO_BODY,
            })
        };
        for i in 0..40 {
            for j in 0..10 {
                let (x, y) = ((i as Real + 0.5) * DX, (j as Real + 0.5) * DX);
                if (x - 3.05).abs() < 1e-9 && (y - 0.45).abs() < 1e-9 {
                    add(x, y, 1, 0.0);
                } else {
                    add(x, y, 0, 0.0);
                }
            }
        }
        for i in 10..20 {
            for j in 10..12 {
                add((i as Real + 0.5) * DX, (j as Real + 0.5) * DX, 1, 0.5);
            }
        }
        p
    }

    fn zone(name: &str, lo: [Real; 2], hi: [Real; 2]) -> Monitor {
        Monitor::Zone {
            name: name.into(),
            polygon: vec![
                Vector::new(lo[0], lo[1]),
                Vector::new(hi[0], lo[1]),
                Vector::new(hi[0], hi[1]),
                Vector::new(lo[0], hi[1]),
            ],
            phases: vec![0, 1],
            follow: None,
        }
    }

    /// No motion for each of `n` monitors.
    fn still(n: usize) -> Vec<Frame> {
        vec![Frame::STILL; n]
    }

    #[test]
    fn zones_that_tile_the_domain_sum_to_one() {
        let p = flume();
        // A 3 x 2 tiling with edges through particle rows and columns on purpose.
        let xs = [-1.0, 1.05, 2.0, 5.0];
        let ys = [-1.0, 0.45, 3.0];
        let mut zones = Vec::new();
        for i in 0..3 {
            for j in 0..2 {
                zones.push(zone(
                    &format!("z{i}{j}"),
                    [xs[i], ys[j]],
                    [xs[i + 1], ys[j + 1]],
                ));
            }
        }
        let v = evaluate(&zones, &still(zones.len()), &p, DX, 2);
        for ph in 0..2 {
            let sum: Real = (0..zones.len()).map(|z| v[2 * z + ph]).sum();
            assert!((sum - 1.0).abs() < 1e-12, "phase {ph}: {sum}");
        }
        // A slanted cut through the domain, as two triangles.
        let tri = |name: &str, pts: [[Real; 2]; 3]| Monitor::Zone {
            name: name.into(),
            polygon: pts.iter().map(|c| Vector::new(c[0], c[1])).collect(),
            phases: vec![0],
            follow: None,
        };
        let halves = [
            tri("a", [[-1.0, -1.0], [5.0, -1.0], [5.0, 3.0]]),
            tri("b", [[-1.0, -1.0], [5.0, 3.0], [-1.0, 3.0]]),
        ];
        let v = evaluate(&halves, &still(2), &p, DX, 2);
        assert!((v[0] + v[1] - 1.0).abs() < 1e-12);
        assert!(v[0] > 0.1 && v[1] > 0.1);
    }

    #[test]
    fn a_line_gives_the_share_past_it_and_the_flux() {
        let p = flume();
        let m = [Monitor::Line {
            name: "boom".into(),
            x: 1.5,
            phases: vec![1],
            follow: None,
        }];
        let v = evaluate(&m, &still(1), &p, DX, 2);
        // Oil: 20 slick particles of 8 kg/m, half past x = 1.5, and the drop past it.
        assert!((v[0] - (10.0 * 8.0 + 8.0) / (21.0 * 8.0)).abs() < 1e-12);
        // Flux: the slick's columns at 1.45 and 1.55 each weigh ½/dx; u = 0.5 m/s.
        let flux = (4.0 * 8.0 * 0.5 * 0.5 / DX) / (21.0 * 8.0);
        assert!((v[1] - flux).abs() < 1e-12, "{} {flux}", v[1]);
        assert_eq!(
            m[0].columns(&["water".into(), "oil".into()]),
            ["oil_past_x=1.500", "oil_flux_x=1.500"]
        );
    }

    #[test]
    fn a_monitor_that_follows_a_body_moves_with_its_shift() {
        let p = flume();
        let line = Monitor::Line {
            name: "boom".into(),
            x: 1.5,
            phases: vec![1],
            follow: Some("boom".into()),
        };
        let held = zone("held", [0.5, 0.9], [1.5, 1.3]);
        let m = [line, held];
        // Moved 0.3 m shoreward (and 0.2 m up, which a line ignores): the line stands at
        // x = 1.8, past it 2 slick columns of 2 particles and the drop; the zone covers
        // 0.8 ≤ x < 1.8, 1.1 ≤ y < 1.5: the slick's top row from x = 1.05 to 1.75 (8
        // particles; as built it holds both rows from x = 1.05 to 1.45, 10).
        // Moving at 0.2 m/s: the slick (0.5 m/s) crosses the line at 0.3 m/s relative to it.
        let moving = Frame {
            shift: Vector::new(0.3, 0.2),
            velocity: Vector::new(0.2, 0.0),
        };
        let v = evaluate(&m, &[moving, moving], &p, DX, 2);
        assert!(
            (v[0] - (2.0 * 2.0 * 8.0 + 8.0) / (21.0 * 8.0)).abs() < 1e-12,
            "{}",
            v[0]
        );
        assert!((v[3] - 8.0 * 8.0 / (21.0 * 8.0)).abs() < 1e-12, "{}", v[3]);
        let flux = (4.0 * 8.0 * 0.3 * 0.5 / DX) / (21.0 * 8.0);
        assert!((v[1] - flux).abs() < 1e-12, "{} {flux}", v[1]);
        // Unshifted, the same monitors read as built.
        let at_rest = evaluate(&m, &still(2), &p, DX, 2);
        assert!((at_rest[0] - (10.0 * 8.0 + 8.0) / (21.0 * 8.0)).abs() < 1e-12);
        assert!((at_rest[3] - 10.0 * 8.0 / (21.0 * 8.0)).abs() < 1e-12);
        assert_eq!(m[0].follow(), Some("boom"));
        assert!(m[0].summary().ends_with("moving with body boom"));
    }

    #[test]
    fn the_slick_is_the_oil_not_under_water() {
        let p = flume();
        let m = [Monitor::Slick {
            name: "slick".into(),
            quantile: 0.01,
            phases: vec![1, 0],
        }];
        let v = evaluate(&m, &still(1), &p, DX, 2);
        // The drop under the water is covered; the slick is not.
        assert!((v[0] - 20.0 / 21.0).abs() < 1e-12, "{}", v[0]);
        assert!((v[1] - 1.95).abs() < 1e-12 && (v[2] - 1.05).abs() < 1e-12);
        // Water under the slick (10 columns of 10) and under the drop (4) is covered.
        assert!((v[3] - (399.0 - 104.0) / 399.0).abs() < 1e-12, "{}", v[3]);
    }

    /// A still fluid particle at `pos` of density 1000 kg/m³.
    fn still_particle(pos: Vector, mass: Real, phase: u8) -> NewParticle {
        NewParticle {
            pos,
            vel: Vector::ZERO,
            rho: 1000.0,
            mass,
            phase,
            kind: Kind::Fluid,
            body: NO_BODY,
        }
    }

    /// The mode monitor of phase 1 over the box [0, 0.3] to [1, 0.7].
    fn wave_box(wavelength: Real) -> Monitor {
        Monitor::Mode {
            name: "wave".into(),
            min: Vector::new(0.0, 0.3),
            max: Vector::new(1.0, 0.7),
            wavelength,
            phases: vec![1],
        }
    }

    /// A layer of oil whose lower interface is y = 0.5 + a cos(k x − φ) (water below it), in
    /// thin columns: the mode monitor returns a and the phase of the thickness wave (the
    /// thickness is d0 − a cos(kx − φ), so φ + π), and zero for a flat interface.
    #[test]
    fn a_mode_monitor_measures_the_amplitude_and_phase_of_an_interface_wave() {
        let (a, phi, lambda) = (0.03, 0.7, 0.5);
        let k = 2.0 * std::f64::consts::PI / lambda;
        let layer = |amp: Real| {
            let mut p = Particles::default();
            let (nx, h) = (400, 0.001);
            for i in 0..nx {
                let x = (i as Real + 0.5) * 1.0 / nx as Real;
                let eta = 0.5 + amp * (k * x - phi).cos();
                for j in 0..1000 {
                    let y = (j as Real + 0.5) * h;
                    let mass = 1000.0 * h / nx as Real;
                    p.push(still_particle(Vector::new(x, y), mass, u8::from(y > eta)));
                }
            }
            p
        };
        let m = wave_box(lambda);
        let v = evaluate(std::slice::from_ref(&m), &[Frame::STILL], &layer(a), DX, 2);
        assert!((v[0] - a).abs() < 2e-3 * a, "amplitude {}", v[0]);
        let want = phi + std::f64::consts::PI;
        let d = (v[1] - want).rem_euclid(2.0 * std::f64::consts::PI);
        assert!(
            d.min(2.0 * std::f64::consts::PI - d) < 0.01,
            "phase {}",
            v[1]
        );
        let flat = evaluate(&[m], &[Frame::STILL], &layer(0.0), DX, 2);
        assert!(flat[0] < 1e-12, "flat: {}", flat[0]);
    }

    /// Oil below water on a lattice of spacing dx, the interface 0.5 + a cos kx, every
    /// particle then moved up by ε cos kx with ε = dx/5 (the whole layer rises where the
    /// wave does): the oil in the box [0.3, 0.7] gains ε cos kx of thickness through the
    /// box's lower edge although no particle's centre crosses it, and the amplitude grows
    /// by ε. Counted by centre, it would not move.
    #[test]
    fn a_mode_monitor_counts_a_layer_moving_across_the_box_edge() {
        let (dx, a, lambda) = (0.01, 0.02, 1.0);
        let k = 2.0 * std::f64::consts::PI / lambda;
        let lattice = |eps: Real| {
            let mut p = Particles::default();
            for i in 0..100 {
                let x = (i as Real + 0.5) * dx;
                for j in 0..100 {
                    let y = (j as Real + 0.5) * dx;
                    let oil = y < 0.5 + a * (k * x).cos();
                    let pos = Vector::new(x, y + eps * (k * x).cos());
                    p.push(still_particle(pos, 1000.0 * dx * dx, u8::from(oil)));
                }
            }
            p
        };
        let m = wave_box(lambda);
        let still = evaluate(
            std::slice::from_ref(&m),
            &[Frame::STILL],
            &lattice(0.0),
            dx,
            2,
        );
        let eps = 0.2 * dx;
        let moved = evaluate(&[m], &[Frame::STILL], &lattice(eps), dx, 2);
        let grown = moved[0] - still[0];
        assert!(
            (grown - eps).abs() < 0.02 * eps,
            "grown by {grown} for ε = {eps}"
        );
    }
}
