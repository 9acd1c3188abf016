//! From a [`CaseSpec`] to a validated [`Case`]: every value the simulation needs, resolved
//! once (units, defaults, the still-water level, gravity, the wavemaker's motion and ramp,
//! output intervals, bodies and monitors), with errors that name the field and the fix.
//! Everything downstream (particle set-up, the run loop, the checks of a wave flume) reads
//! the `Case`, never the raw spec. Resolving allocates nothing in proportion to the number
//! of particles; [`crate::setup::build`] then makes the particles.
//!
//! One function per section of the case file; [`Case::resolve`] calls them in order.

use super::bodies::{BodyShapeKind, BodySpec, MotionKind, MotionSpec};
use super::{
    defaults, CaseSpec, Lattice, RegionSpec, ShapeKind, SmoothingRule, WallSide, WallSlip,
};
use crate::bodies::{Motion, Path, Prescribed};
use crate::eos::Tait;
use crate::flume::{DampingZone, Gauges};
use crate::geometry::{self, Solid};
use crate::integrate::{DtContext, DtPolicy, Scheme};
use crate::kernel::KernelKind;
use crate::math::{vector, Coords, Real, Vector, DIM};
use crate::monitors::Monitor;
use crate::physics::{
    interface_pressure, BoundaryModel, ContinuityForm, LaminarModel, PairParams, PhaseParams,
    ShiftingModel, SphParams, SurfaceTension,
};
use crate::waves::{Paddle, RegularPaddle, TableInterpolation, TablePaddle};

/// A case that cannot be run, with the field at fault and how to fix it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field}: {message}; fix: {fix}")]
#[non_exhaustive]
pub struct CaseError {
    /// Dotted path of the offending field, e.g. `phases[0].rho0`.
    pub field: String,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub fix: String,
}

impl CaseError {
    /// A new error.
    pub fn new(
        field: impl Into<String>,
        message: impl Into<String>,
        fix: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
            fix: fix.into(),
        }
    }
}

pub(crate) fn finite_positive(x: Real) -> bool {
    x.is_finite() && x > 0.0
}

pub(crate) fn check(
    cond: bool,
    field: impl Into<String>,
    message: String,
    fix: impl Into<String>,
) -> Result<(), CaseError> {
    if cond {
        Ok(())
    } else {
        Err(CaseError::new(field, message, fix))
    }
}

pub(crate) fn coords_finite(c: &Coords) -> bool {
    c.iter().all(|x| x.is_finite())
}

/// Checks a vertex list: at least `min` vertices (`what` says of what), each finite; the
/// error names the count or the vertex at fault.
pub(crate) fn vertices(
    field: &str,
    pts: &[Coords],
    min: usize,
    what: &str,
    example: &str,
) -> Result<(), CaseError> {
    check(
        pts.len() >= min,
        field.to_string(),
        format!("{what} needs at least {min} vertices, got {}", pts.len()),
        example,
    )?;
    if let Some(i) = pts.iter().position(|c| !coords_finite(c)) {
        return Err(CaseError::new(
            format!("{field}[{i}]"),
            format!("must be finite coordinates in m, got {:?}", pts[i]),
            "give every vertex as [x, y] in m",
        ));
    }
    Ok(())
}

/// A fluid region: its shape and phase.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// Shape.
    pub shape: RegionShape,
    /// Phase index.
    pub phase: u8,
    /// Release time (s): until then the region holds the fluid of the regions around it.
    pub release: Option<Real>,
    /// Initial velocity (m/s).
    pub velocity: Vector,
}

/// A wall polyline, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    /// Body name.
    pub name: String,
    /// Vertices (m).
    pub points: Vec<Vector>,
    /// Closed polyline.
    pub closed: bool,
    /// Layers of particles.
    pub layers: u32,
    /// Side the particles are laid on.
    pub side: WallSide,
    /// Phase of its equation of state.
    pub phase: u8,
    /// Left out of the viscous terms.
    pub free_slip: bool,
    /// How its particles get their pressure.
    pub boundary: BoundaryModel,
}

/// A solid body, resolved: where it is at rest and how it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct SolidBody {
    /// Name.
    pub name: String,
    /// The shape at rest (m).
    pub solid: Solid,
    /// Reference point at rest (m): a free body's centre of mass, else a disc's or a boom
    /// float's centre, a plate's or rectangle's centre, a polygon's first vertex.
    pub reference: Vector,
    /// Motion.
    pub motion: Motion,
    /// Phase of its equation of state.
    pub phase: u8,
    /// Left out of the viscous terms.
    pub free_slip: bool,
    /// How its particles get their pressure.
    pub boundary: BoundaryModel,
}

/// The wavemaker, resolved: the paddle wall and its motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Wavemaker {
    /// Index of the paddle in `[[walls]]` (and in the body table).
    pub wall: usize,
    /// The paddle's motion (ramp and start included).
    pub motion: Prescribed,
    /// Which wave.
    pub wave: super::WaveKind,
    /// Wave height H (m), if given.
    pub height: Option<Real>,
    /// Period T (s), if the wave is periodic.
    pub period: Option<Real>,
    /// Still-water depth at the paddle d (m), if given.
    pub depth: Option<Real>,
    /// The ramp (s).
    pub ramp: Real,
    /// Time at which the full wave leaves the paddle: start + ramp (s).
    pub t_full: Real,
    /// x of the paddle at rest: the smallest x of its wall (m).
    pub paddle_x: Real,
    /// One line for `oilsph check`.
    pub summary: String,
}

/// Time stepping, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeSettings {
    /// End time (s).
    pub end: Real,
    /// Scheme.
    pub scheme: Scheme,
    /// Verlet: an Euler step every this many steps.
    pub verlet_euler_every: u32,
    /// How Δt is chosen.
    pub policy: DtPolicy,
    /// The run stops as unstable when Δt falls below this fraction of the first Δt.
    pub dt_collapse_ratio: Real,
}

/// Output intervals, resolved (s).
#[derive(Clone, Debug, PartialEq)]
pub struct OutputSettings {
    /// Snapshots (and checkpoints).
    pub snapshot_interval: Real,
    /// `diagnostics.csv` rows.
    pub diagnostics_interval: Real,
    /// `monitors.csv` rows.
    pub monitors_interval: Real,
    /// `gauges.csv` rows.
    pub gauges_interval: Real,
    /// Write VTK snapshots.
    pub vtk: bool,
}

/// A validated case: every value the simulation needs.
#[derive(Clone, Debug)]
pub struct Case {
    /// The description it was resolved from (overrides applied).
    pub spec: CaseSpec,
    /// Particle spacing (m).
    pub dx: Real,
    /// Smoothing length (m).
    pub h: Real,
    /// Kernel.
    pub kernel: KernelKind,
    /// How the fluid regions are filled.
    pub lattice: Lattice,
    /// Lower corner of the domain (m).
    pub domain_min: Vector,
    /// Upper corner of the domain (m).
    pub domain_max: Vector,
    /// The period L = max.x − min.x (m) when the domain is periodic in x.
    pub period_x: Option<Real>,
    /// What happens to a fluid particle that leaves the domain.
    pub domain_exit: crate::case::DomainExit,
    /// The most fluid particles that may leave (removed) before the run stops.
    pub max_removed_share: Real,
    /// Physical parameters of the rate stage.
    pub params: SphParams,
    /// Fluid regions, in order (a later one wins where they overlap).
    pub regions: Vec<Region>,
    /// The still-water level y (m): `gauges.still_level` if given, else the top of the
    /// highest fluid region on the lattice.
    pub still_level: Real,
    /// Walls; body k is wall k.
    pub walls: Vec<Wall>,
    /// Solid bodies; body `walls.len() + k` is solid k.
    pub solids: Vec<SolidBody>,
    /// Mooring lines of the free bodies.
    pub moorings: Vec<crate::bodies::Mooring>,
    /// Hinges between bodies.
    pub joints: Vec<crate::bodies::Joint>,
    /// The wavemaker.
    pub wavemaker: Option<Wavemaker>,
    /// Damping zones.
    pub damping: Vec<DampingZone>,
    /// Free-surface gauges.
    pub gauges: Option<Gauges>,
    /// Monitors.
    pub monitors: Vec<Monitor>,
    /// Time stepping.
    pub time: TimeSettings,
    /// Output intervals.
    pub output: OutputSettings,
    /// Things worth telling the user that do not stop the run.
    pub warnings: Vec<String>,
    /// One line per wavemaker, damping zone, gauge set, body and monitor, for `oilsph check`.
    pub summary: Vec<String>,
}

impl Case {
    /// Validates `spec` and resolves every value.
    pub fn resolve(spec: &CaseSpec) -> Result<Case, CaseError> {
        let mut warnings = Vec::new();
        if let Some(name) = &spec.name {
            check(
                valid_file_name(name),
                "name",
                format!("\"{}\" cannot name the output folder", name.escape_debug()),
                "use letters, digits, _, -, +, . and = only (not starting with .), e.g. name = \"dam_break\"",
            )?;
        }
        let (dx, h) = resolution(spec)?;
        let (domain_min, domain_max) = domain(spec)?;
        let period_x = periodic(spec, dx, h, domain_min, domain_max)?;
        let phases = phases(spec)?;
        let mut params = physics(spec, phases, dx, h, &mut warnings)?;
        let time = time(spec, &params)?;
        let output = output(spec)?;
        let regions = regions(spec, &params, domain_min, domain_max)?;
        let top = lattice_top(&regions, dx);
        let still_level = still_level(spec, top, dx, domain_min, domain_max, &mut warnings)?;
        let mut summary = Vec::new();
        let mut case = Case {
            spec: spec.clone(),
            dx,
            h,
            kernel: spec.kernel,
            lattice: spec.resolution.lattice,
            domain_min,
            domain_max,
            period_x,
            domain_exit: spec.domain.exit,
            max_removed_share: spec.domain.max_removed,
            params: SphParams::default(),
            regions,
            still_level,
            walls: Vec::new(),
            solids: Vec::new(),
            moorings: Vec::new(),
            joints: Vec::new(),
            wavemaker: None,
            damping: Vec::new(),
            gauges: None,
            monitors: Vec::new(),
            time,
            output,
            warnings: Vec::new(),
            summary: Vec::new(),
        };
        case.walls = walls(spec, &params, domain_min, domain_max)?;
        if let Some(w) = &spec.wavemaker {
            let wm = crate::flume::wavemaker(&case, w, &params, &mut warnings)?;
            summary.push(wm.summary.clone());
            case.wavemaker = Some(wm);
        }
        name_walls(&mut case.walls, spec, case.wavemaker.as_ref());
        case.solids = solids(&case, &params)?;
        unique_body_names(&case)?;
        (params.free_slip, params.boundary_of) = case
            .walls
            .iter()
            .map(|w| (w.free_slip, w.boundary))
            .chain(case.solids.iter().map(|s| (s.free_slip, s.boundary)))
            .unzip();
        let support = crate::simulation::AnyKernel::new(spec.kernel, h).support();
        for s in &case.solids {
            summary.push(solid_summary(s, support, dx));
        }
        if let Some(sh) = &params.shifting {
            summary.push(format!(
                "particle shifting: delta-plus SPH (Sun et al. 2017) after every step, D = {} h U_max dt with U_max {}, none where div r < {}, along the surface below {}, at most {} dx a step",
                sh.coefficient,
                match sh.speed {
                    Some(u) => format!("= {u} m/s (the flow's reference speed)"),
                    None => "the step's largest fluid speed".to_string(),
                },
                sh.surface,
                sh.near,
                sh.max_fraction
            ));
        }
        if case.lattice == Lattice::Staggered {
            summary.push(
                "lattice: staggered (every other row of fluid particles shifted by dx/2 along x)"
                    .to_string(),
            );
            warnings.push(
                "resolution.lattice = \"staggered\" is not at rest by itself: the rows rearrange \
                 (an oil layer at rest stirs at 0.012 m/s and mixes, docs/validation.md); \
                 use it to study interface growth, not for a case that must start still"
                    .to_string(),
            );
        }
        if let Some(l) = period_x {
            summary.push(format!(
                "periodic in x: period {l} m ({} particle spacings)",
                (l / dx).round()
            ));
            for (k, b) in case.solids.iter().enumerate() {
                clear_of_the_periodic_ends(k, b, &case, support)?;
            }
        }
        case.joints = super::joints::joints(&case, &mut summary)?;
        case.moorings = super::free::moorings(&case, &params, &mut warnings, &mut summary)?;
        case.damping = crate::flume::damping_zones(spec, &mut summary)?;
        if let Some(g) = &spec.gauges {
            let gauges = crate::flume::gauges(g, &case, &mut summary)?;
            case.gauges = Some(gauges);
        }
        let body_names: Vec<&str> = case
            .walls
            .iter()
            .map(|w| w.name.as_str())
            .chain(case.solids.iter().map(|s| s.name.as_str()))
            .collect();
        case.monitors =
            crate::monitors::resolve(spec, &params, domain_min, domain_max, &body_names)?;
        for m in &case.monitors {
            summary.push(m.summary());
        }
        case.params = params;
        case.warnings = warnings;
        case.summary = summary;
        case.footprint().check_limits()?;
        Ok(case)
    }

    /// |g| along −y (m/s²), or `None` if gravity is not along −y.
    pub fn g_down(&self) -> Option<Real> {
        let g = self.params.gravity;
        (g.x == 0.0 && g.y < 0.0).then_some(-g.y)
    }

    /// The names of every body, in index order.
    pub fn body_names(&self) -> Vec<String> {
        self.walls
            .iter()
            .map(|w| w.name.clone())
            .chain(self.solids.iter().map(|s| s.name.clone()))
            .collect()
    }

    /// The kernel support 2h (m).
    pub fn support(&self) -> Real {
        crate::simulation::AnyKernel::new(self.kernel, self.h).support()
    }

    /// True when `p` (m) lies on the upper x end of a periodic domain, where it is the
    /// image of a point on the lower end: set-up leaves such points out.
    pub fn on_periodic_upper_end(&self, p: Vector) -> bool {
        self.period_x.is_some() && p.x >= self.domain_max.x - 1e-6 * self.dx
    }

    /// True when `p` (m) lies in the domain box.
    pub fn inside_domain(&self, p: Vector) -> bool {
        (0..DIM).all(|d| p[d] >= self.domain_min[d] && p[d] <= self.domain_max[d])
    }
}

fn resolution(case: &CaseSpec) -> Result<(Real, Real), CaseError> {
    let dx = case.resolution.dx;
    check(
        finite_positive(dx),
        "resolution.dx",
        format!("must be a positive length in m, got {dx}"),
        "give the initial particle spacing, e.g. dx = 0.01",
    )?;
    let h_factor = match (case.resolution.h_factor, case.resolution.smoothing) {
        (Some(_), Some(_)) => {
            return Err(CaseError::new(
                "resolution.h_factor",
                "both h_factor and smoothing are given".to_string(),
                "keep one of them",
            ))
        }
        (Some(f), None) => {
            check(
                f.is_finite() && (1.0..=4.0).contains(&f),
                "resolution.h_factor",
                format!("h/dx must lie between 1 and 4, got {f}"),
                "use a value such as 1.3011 (the paper's rule, also the default) or 1.4142",
            )?;
            f
        }
        (None, Some(SmoothingRule::Paper)) | (None, None) => defaults::H_FACTOR_PAPER,
    };
    Ok((dx, h_factor * dx))
}

fn domain(case: &CaseSpec) -> Result<(Vector, Vector), CaseError> {
    let dmin = case.domain.min;
    let dmax = case.domain.max;
    for (key, c) in [("min", dmin), ("max", dmax)] {
        check(
            coords_finite(&c),
            format!("domain.{key}"),
            format!("must be finite coordinates in m, got {c:?}"),
            "give domain.min and domain.max as the lower and upper corners in m",
        )?;
    }
    check(
        (0..DIM).all(|d| dmin[d] < dmax[d]),
        "domain",
        format!("min {dmin:?} must be below max {dmax:?} in every direction"),
        "give domain.min and domain.max as the lower and upper corners in m",
    )?;
    let share = case.domain.max_removed;
    check(
        (0.0..=1.0).contains(&share),
        "domain.max_removed",
        format!("must be a share of the fluid particles from 0 to 1, got {share}"),
        "e.g. max_removed = 0.01 (the default) stops the run once 1% of the fluid has left the domain",
    )?;
    Ok((vector(dmin), vector(dmax)))
}

/// The period along x (m) of a domain with `periodic = ["x"]`: a whole number of particle
/// spacings (so that the lattice continues across the ends) and at least three cells of one
/// kernel support (so that no particle sees a neighbour twice).
fn periodic(
    spec: &CaseSpec,
    dx: Real,
    h: Real,
    dmin: Vector,
    dmax: Vector,
) -> Result<Option<Real>, CaseError> {
    if !spec.domain.periodic.contains(&crate::case::PeriodicAxis::X) {
        return Ok(None);
    }
    let l = dmax.x - dmin.x;
    let n = l / dx;
    check(
        (n - n.round()).abs() <= 1e-6 * n.max(1.0),
        "domain.periodic",
        format!(
            "the period max.x − min.x = {l} m is {n} particle spacings (dx = {dx} m), not a whole number"
        ),
        format!(
            "make domain.max.x − domain.min.x a multiple of dx, e.g. {} m",
            n.round().max(1.0) * dx
        ),
    )?;
    let support = crate::simulation::AnyKernel::new(spec.kernel, h).support();
    check(
        crate::neighbours::periodic_cells(l, support).is_some(),
        "domain.periodic",
        format!("the period {l} m holds fewer than three kernel supports ({support} m each)"),
        format!(
            "make the domain at least {:.6} m long in x, or use a smaller dx",
            3.0 * support
        ),
    )?;
    Ok(Some(l))
}

/// A body in a periodic domain keeps one kernel support from both ends in x (its thin
/// plates and its wall test do not see across the ends).
fn clear_of_the_periodic_ends(
    k: usize,
    b: &SolidBody,
    case: &Case,
    support: Real,
) -> Result<(), CaseError> {
    let (lo, hi) = swept_bounds(b, case);
    check(
        lo.x - support >= case.domain_min.x && hi.x + support <= case.domain_max.x,
        format!("bodies[{k}]"),
        format!(
            "body \"{}\" spans x = {} to {} m, closer than one kernel support ({support} m) to the periodic ends at {} and {} m",
            b.name, lo.x, hi.x, case.domain_min.x, case.domain_max.x
        ),
        "move the body away from the ends of the periodic domain, or lengthen the domain",
    )
}

/// The index of the phase called `name`, or an error for `field` that lists the phases.
pub(crate) fn phase_index(
    phases: &[PhaseParams],
    name: &str,
    field: String,
) -> Result<u8, CaseError> {
    phases
        .iter()
        .position(|p| p.name == name)
        .map(|i| i as u8)
        .ok_or_else(|| {
            let known: Vec<&str> = phases.iter().map(|p| p.name.as_str()).collect();
            CaseError::new(
                field,
                format!("unknown phase \"{name}\""),
                format!("use one of the phases defined: {}", known.join(", ")),
            )
        })
}

fn phases(case: &CaseSpec) -> Result<Vec<PhaseParams>, CaseError> {
    check(
        !case.phases.is_empty(),
        "phases",
        "no phase is defined".to_string(),
        "add a [[phases]] table with name, rho0 and c0",
    )?;
    check(
        case.phases.len() <= 255,
        "phases",
        format!("{} phases, at most 255 are supported", case.phases.len()),
        "merge phases",
    )?;
    let mut phases = Vec::new();
    let mut eos_given = Vec::new();
    for (k, ph) in case.phases.iter().enumerate() {
        let f = |name: &str| format!("phases[{k}].{name}");
        check(
            !ph.name.is_empty(),
            f("name"),
            "is empty".into(),
            "give the phase a name such as \"water\"",
        )?;
        if case.phases[..k].iter().any(|o| o.name == ph.name) {
            return Err(CaseError::new(
                f("name"),
                format!("phase name \"{}\" is used twice", ph.name),
                "give every phase its own name",
            ));
        }
        check(
            finite_positive(ph.rho0),
            f("rho0"),
            format!("must be a positive density in kg/m³, got {}", ph.rho0),
            "e.g. rho0 = 1000.0 for water",
        )?;
        check(
            ph.gamma.is_finite() && ph.gamma >= 1.0,
            f("gamma"),
            format!("must be at least 1, got {}", ph.gamma),
            "use gamma = 7 for water and oil",
        )?;
        check(
            ph.mu.is_finite() && ph.mu >= 0.0,
            f("mu"),
            format!(
                "must be a non-negative dynamic viscosity in Pa·s, got {}",
                ph.mu
            ),
            "e.g. mu = 1.0e-3 for water",
        )?;
        let eos = match (ph.c0, ph.b) {
            (Some(c0), None) => {
                check(
                    finite_positive(c0),
                    f("c0"),
                    format!("must be a positive sound speed in m/s, got {c0}"),
                    "about 10 times the largest expected flow speed, e.g. c0 = 20 * sqrt(g * depth)",
                )?;
                Some(Tait::from_sound_speed(ph.rho0, c0, ph.gamma))
            }
            (None, Some(b)) => {
                check(
                    finite_positive(b),
                    f("b"),
                    format!("must be a positive stiffness in Pa, got {b}"),
                    "B = rho0 c0² / gamma",
                )?;
                Some(Tait::from_stiffness(ph.rho0, b, ph.gamma))
            }
            (Some(_), Some(_)) => {
                return Err(CaseError::new(
                    f("c0"),
                    "both c0 and b are given".to_string(),
                    "give the sound speed c0 or the stiffness b, not both",
                ))
            }
            // Pressure matching: filled in below with the stiffness of the other phases.
            (None, None) => None,
        };
        eos_given.push(eos);
    }
    // A phase without c0 or b takes the largest B of the phases that give one, so that all
    // phases answer the same relative compression with the same pressure (Colagrossi &
    // Landrini 2003; the paper uses one B = 280285.7 Pa for water and oil).
    let b_match = eos_given
        .iter()
        .flatten()
        .map(|e| e.b)
        .fold(None, |m: Option<Real>, b| Some(m.map_or(b, |m| m.max(b))));
    let Some(b_match) = b_match else {
        return Err(CaseError::new(
            "phases[0].c0",
            "no phase gives c0 or b".to_string(),
            "add c0 (m/s) to at least one phase, about 10 times the largest expected flow speed; the other phases then share its stiffness B",
        ));
    };
    for (k, (ph, eos)) in case.phases.iter().zip(eos_given).enumerate() {
        let eos = eos.unwrap_or_else(|| Tait::from_stiffness(ph.rho0, b_match, ph.gamma));
        // Each input may be finite while what they make is not (c0 = 1e200 squares to ∞).
        let (b, c0) = (eos.b, eos.c0());
        check(
            finite_positive(b) && finite_positive(c0) && c0 < 1e6,
            format!("phases[{k}].{}", if ph.b.is_some() { "b" } else { "c0" }),
            format!(
                "gives the stiffness B = {b:e} Pa and sound speed c0 = {c0:e} m/s, which are not usable (B must be finite, c0 below 1e6 m/s)"
            ),
            "give c0 about 10 times the largest expected flow speed, e.g. c0 = 20 * sqrt(g * depth)",
        )?;
        phases.push(PhaseParams {
            name: ph.name.clone(),
            c0: eos.c0(),
            eos,
            mu: ph.mu,
        });
    }
    Ok(phases)
}

fn physics(
    case: &CaseSpec,
    phases: Vec<PhaseParams>,
    dx: Real,
    h: Real,
    warnings: &mut Vec<String>,
) -> Result<SphParams, CaseError> {
    let phys = &case.physics;
    check(
        coords_finite(&phys.gravity),
        "physics.gravity",
        format!("must be finite, got {:?}", phys.gravity),
        "e.g. gravity = [0.0, -9.81]",
    )?;
    check(
        phys.artificial_viscosity.is_finite() && phys.artificial_viscosity >= 0.0,
        "physics.artificial_viscosity",
        format!("must be non-negative, got {}", phys.artificial_viscosity),
        "use a value between 0.01 and 0.1, or 0 to disable",
    )?;
    check(
        phys.shifting_coefficient.is_finite() && phys.shifting_coefficient > 0.0,
        "physics.shifting_coefficient",
        format!("must be positive, got {}", phys.shifting_coefficient),
        "use 4 (δ⁺-SPH), or physics.shifting = \"none\" for no shifting",
    )?;
    if let Some(u) = phys.shifting_speed {
        check(
            u.is_finite() && u > 0.0,
            "physics.shifting_speed",
            format!("must be a positive speed in m/s, got {u}"),
            "use the flow's largest expected speed (about c0/10), or leave it out for the step's largest fluid speed",
        )?;
    }
    check(
        phys.density_diffusion_delta.is_finite() && phys.density_diffusion_delta >= 0.0,
        "physics.density_diffusion_delta",
        format!("must be non-negative, got {}", phys.density_diffusion_delta),
        "use 0.1",
    )?;
    if phys.artificial_viscosity > 0.5 {
        warnings.push(format!(
            "physics.artificial_viscosity = {} is very dissipative (usual range 0.01-0.1)",
            phys.artificial_viscosity
        ));
    }

    check(
        phys.background_pressure.is_finite() && phys.background_pressure >= 0.0,
        "physics.background_pressure",
        format!(
            "must be a non-negative pressure in Pa, got {}",
            phys.background_pressure
        ),
        "use 0 for a free surface; for a closed tank a few percent of B",
    )?;

    let n_ph = phases.len();
    let mut chi = vec![defaults::CHI; n_ph * n_ph];
    let mut sigma_pair: Option<(usize, usize, Real, usize)> = None;
    let mut seen = std::collections::BTreeSet::new();
    for (k, itf) in case.interfaces.iter().enumerate() {
        let f = |name: &str| format!("interfaces[{k}].{name}");
        let a = phase_index(&phases, &itf.phases[0], f("phases"))? as usize;
        let b = phase_index(&phases, &itf.phases[1], f("phases"))? as usize;
        check(
            a != b,
            f("phases"),
            format!("names the phase \"{}\" twice", itf.phases[0]),
            "give two different phases, e.g. phases = [\"water\", \"oil\"]",
        )?;
        check(
            seen.insert((a.min(b), a.max(b))),
            f("phases"),
            format!(
                "the pair {} / {} is listed twice",
                itf.phases[0], itf.phases[1]
            ),
            "list each pair of phases once",
        )?;
        check(
            itf.chi.is_finite() && itf.chi >= 0.0,
            f("chi"),
            format!("must be non-negative, got {}", itf.chi),
            "use 0.05 (the paper recommends 0.01-0.1), or 0 to disable the interface term",
        )?;
        let (lo, hi) = crate::physics::interface_pressure::RECOMMENDED_CHI;
        if itf.chi > 0.0 && !(lo..=hi).contains(&itf.chi) {
            warnings.push(format!(
                "{} = {} lies outside the range {lo}-{hi} the paper found stable",
                f("chi"),
                itf.chi
            ));
        }
        chi[a * n_ph + b] = itf.chi;
        chi[b * n_ph + a] = itf.chi;
        check(
            itf.surface_tension.is_finite() && itf.surface_tension >= 0.0,
            f("surface_tension"),
            format!(
                "must be a non-negative coefficient in N/m, got {}",
                itf.surface_tension
            ),
            "e.g. surface_tension = 0.03 for oil and water, or 0 for none",
        )?;
        if itf.surface_tension > 0.0 {
            if let Some((.., first)) = sigma_pair {
                return Err(CaseError::new(
                    f("surface_tension"),
                    format!("interfaces[{first}] already has surface tension; only one pair of phases may have it"),
                    "keep surface_tension on one pair and set it to 0 on the others",
                ));
            }
            sigma_pair = Some((a, b, itf.surface_tension, k));
        }
    }
    let pairs: Vec<PairParams> = if n_ph > 1 {
        (0..n_ph * n_ph)
            .map(|ab| {
                let (a, b) = (ab / n_ph, ab % n_ph);
                PairParams {
                    interface_coef: interface_pressure::coefficient(
                        chi[ab],
                        phases[a].eos.rho0,
                        phases[b].eos.rho0,
                    ),
                }
            })
            .collect()
    } else {
        Vec::new()
    };
    let surface_tension = sigma_pair.map(|(a, b, sigma, _)| {
        let mut colour = vec![None; n_ph];
        colour[a] = Some(1.0);
        colour[b] = Some(0.0);
        SurfaceTension {
            model: phys.surface_tension_model,
            sigma,
            colour,
        }
    });
    let continuity = phys.continuity.unwrap_or(if n_ph > 1 {
        ContinuityForm::Volume
    } else {
        ContinuityForm::Mass
    });

    Ok(SphParams {
        h,
        dx,
        gravity: vector(phys.gravity),
        alpha: phys.artificial_viscosity,
        laminar: phys.laminar_viscosity,
        diffusion: phys.density_diffusion,
        delta: phys.density_diffusion_delta,
        shepard_every: phys.shepard_every,
        shepard_hydrostatic: phys.shepard_hydrostatic,
        shifting: (phys.shifting == ShiftingModel::DeltaPlus).then(|| {
            crate::physics::shifting::Shifting {
                coefficient: phys.shifting_coefficient,
                speed: phys.shifting_speed,
                ..Default::default()
            }
        }),
        phases,
        pairs,
        surface_tension,
        continuity,
        background_pressure: phys.background_pressure,
        free_slip: Vec::new(),
        boundary: phys.boundary,
        boundary_of: Vec::new(),
    })
}

fn time(case: &CaseSpec, params: &SphParams) -> Result<TimeSettings, CaseError> {
    let t = &case.time;
    check(
        finite_positive(t.end),
        "time.end",
        format!("must be a positive time in s, got {}", t.end),
        "give the simulated end time, e.g. end = 1.0",
    )?;
    check(
        t.cfl.is_finite() && t.cfl > 0.0 && t.cfl <= 1.0,
        "time.cfl",
        format!("must lie in (0, 1], got {}", t.cfl),
        "use 0.2",
    )?;
    if let Some(dt) = t.dt_fixed {
        check(
            finite_positive(dt),
            "time.dt_fixed",
            format!("must be a positive time step in s, got {dt}"),
            "remove it for the variable time step",
        )?;
        check(
            t.end / dt <= 1e11,
            "time.dt_fixed",
            format!("{dt} s makes {:e} steps to t = {} s", t.end / dt, t.end),
            "remove it for the variable time step, or give a step a run can take",
        )?;
    }
    if let Some(dt) = t.dt_max {
        check(
            finite_positive(dt),
            "time.dt_max",
            format!("must be positive, got {dt}"),
            "remove it or give a bound in s",
        )?;
    }
    check(
        t.verlet_euler_every >= 1,
        "time.verlet_euler_every",
        "must be at least 1".into(),
        "use 40",
    )?;
    check(
        t.dt_collapse_ratio.is_finite() && t.dt_collapse_ratio >= 0.0 && t.dt_collapse_ratio < 1.0,
        "time.dt_collapse_ratio",
        format!("must lie in [0, 1), got {}", t.dt_collapse_ratio),
        "use 0.001",
    )?;

    let nu_max = if params.laminar == LaminarModel::None {
        0.0
    } else {
        params
            .phases
            .iter()
            .map(|p| p.mu / p.eos.rho0)
            .fold(0.0, Real::max)
    };
    let policy = match t.dt_fixed {
        Some(dt) => DtPolicy::Fixed(dt),
        None => DtPolicy::Variable(DtContext {
            h: params.h,
            cfl: t.cfl,
            nu_max,
            dt_max: t
                .dt_max
                .unwrap_or(Real::INFINITY)
                .min(crate::simulation::capillary_dt(params)),
        }),
    };
    Ok(TimeSettings {
        end: t.end,
        scheme: t.integrator,
        verlet_euler_every: t.verlet_euler_every,
        policy,
        dt_collapse_ratio: t.dt_collapse_ratio,
    })
}

fn output(case: &CaseSpec) -> Result<OutputSettings, CaseError> {
    if let Some(iv) = case.output.interval {
        check(
            finite_positive(iv),
            "output.interval",
            format!("must be a positive time in s, got {iv}"),
            "e.g. interval = 0.05",
        )?;
    }
    if let Some(iv) = case.output.diagnostics_interval {
        check(
            finite_positive(iv),
            "output.diagnostics_interval",
            format!("must be a positive time in s, got {iv}"),
            "e.g. diagnostics_interval = 0.01",
        )?;
    }

    if let Some(iv) = case.output.monitors_interval {
        check(
            finite_positive(iv),
            "output.monitors_interval",
            format!("must be a positive time in s, got {iv}"),
            "e.g. monitors_interval = 0.05",
        )?;
    }
    let snapshot = case
        .output
        .interval
        .unwrap_or(case.time.end / defaults::SNAPSHOTS);
    let diagnostics = case
        .output
        .diagnostics_interval
        .unwrap_or(snapshot / defaults::DIAGNOSTICS_PER_SNAPSHOT);
    let gauges = case
        .gauges
        .as_ref()
        .and_then(|g| g.interval)
        .unwrap_or(diagnostics);
    Ok(OutputSettings {
        snapshot_interval: snapshot,
        diagnostics_interval: diagnostics,
        monitors_interval: case.output.monitors_interval.unwrap_or(diagnostics),
        gauges_interval: gauges,
        vtk: case.output.vtk,
    })
}

fn regions(
    case: &CaseSpec,
    params: &SphParams,
    domain_min: Vector,
    domain_max: Vector,
) -> Result<Vec<Region>, CaseError> {
    check(
        !case.fluid.is_empty(),
        "fluid",
        "no fluid region is defined".into(),
        "add a [[fluid]] table, e.g. shape = \"rectangle\", phase = \"water\", min, max",
    )?;
    let inside = |p: Vector| (0..DIM).all(|d| p[d] >= domain_min[d] && p[d] <= domain_max[d]);
    let mut out = Vec::new();
    for (k, reg) in case.fluid.iter().enumerate() {
        let phase = phase_index(&params.phases, reg.phase(), format!("fluid[{k}].phase"))?;
        let shape = region_shape(k, reg)?;
        if let Some(t) = reg.release {
            check(
                t.is_finite() && t >= 0.0,
                format!("fluid[{k}].release"),
                format!("must be a non-negative time in s, got {t}"),
                "give the time at which the region's fluid is released, e.g. release = 8.0",
            )?;
        }
        if let Some(v) = reg.velocity {
            check(
                coords_finite(&v),
                format!("fluid[{k}].velocity"),
                format!("must be finite, in m/s, got {v:?}"),
                "give the initial velocity as [u, v] in m/s, e.g. velocity = [0.5, 0.0]",
            )?;
            check(
                reg.release.is_none_or(|t| t <= 0.0),
                format!("fluid[{k}].velocity"),
                "a region released during the run keeps the velocity of the fluid it is released into".to_string(),
                "remove velocity from the released region (give it to the region it is released into)",
            )?;
        }
        let (lo, hi) = shape.bounds();
        if !(inside(lo) && inside(hi)) {
            return Err(CaseError::new(
                format!("fluid[{k}]"),
                format!("the region spans {lo} to {hi}, outside the domain {domain_min} to {domain_max}"),
                "move the region inside the domain or enlarge domain.min/domain.max",
            ));
        }
        out.push(Region {
            shape,
            phase,
            // Released at t = 0 is there from the start.
            release: reg.release.filter(|&t| t > 0.0),
            velocity: reg.velocity.map(vector).unwrap_or(Vector::ZERO),
        });
    }
    Ok(out)
}

/// The top (m) of the highest lattice row (j + ½) dx that lies in one of the regions:
/// the still-water level of a case whose water is at rest at t = 0.
fn lattice_top(regions: &[Region], dx: Real) -> Real {
    regions
        .iter()
        .filter(|r| r.release.is_none())
        .map(|r| {
            let (_, hi) = r.shape.bounds();
            (hi.y / dx - 0.5).ceil() * dx
        })
        .fold(Real::NEG_INFINITY, Real::max)
}

fn still_level(
    case: &CaseSpec,
    top: Real,
    dx: Real,
    lo: Vector,
    hi: Vector,
    warnings: &mut Vec<String>,
) -> Result<Real, CaseError> {
    let Some(y) = case.gauges.as_ref().and_then(|g| g.still_level) else {
        return Ok(top);
    };
    if !(y.is_finite() && y >= lo.y && y <= hi.y) {
        return Err(CaseError::new(
            "gauges.still_level",
            format!(
                "must be a height inside the domain ({} to {} m), got {y}",
                lo.y, hi.y
            ),
            "give the y of the still-water surface in m",
        ));
    }
    if (y - top).abs() > 0.25 * dx {
        warnings.push(format!(
            "gauges.still_level = {y} m, but the water at t = 0 reaches y = {top:.4} m (the lattice rows (j + 1/2) dx end there); use a dx that divides the depth, or still_level = {top:.4}"
        ));
    }
    Ok(y)
}

fn walls(
    case: &CaseSpec,
    params: &SphParams,
    lo: Vector,
    hi: Vector,
) -> Result<Vec<Wall>, CaseError> {
    let inside =
        |p: Vector, lo: Vector, hi: Vector| (0..DIM).all(|d| p[d] >= lo[d] && p[d] <= hi[d]);
    let mut out = Vec::new();
    for (k, w) in case.walls.iter().enumerate() {
        let f = |name: &str| format!("walls[{k}].{name}");
        vertices(
            &f("points"),
            &w.points,
            2,
            "a wall",
            "list the polyline vertices, e.g. points = [[0,1],[0,0],[4,0],[4,1]]",
        )?;
        check(
            !w.closed || w.points.len() >= 3,
            f("closed"),
            format!(
                "a closed wall needs at least 3 vertices, got {}",
                w.points.len()
            ),
            "add vertices, or set closed = false for an open polyline",
        )?;
        check(
            (1..=8).contains(&w.layers),
            f("layers"),
            format!("must be between 1 and 8, got {}", w.layers),
            "use 1 (as DualSPHysics) to 3 layers",
        )?;
        let pts: Vec<Vector> = w.points.iter().map(|c| vector(*c)).collect();
        if let Some((a, b)) = geometry::segments(&pts, w.closed)
            .iter()
            .find(|(a, b)| a.distance(*b) == 0.0)
        {
            return Err(CaseError::new(
                f("points"),
                format!("two consecutive vertices coincide at {a} / {b}"),
                "remove the repeated vertex",
            ));
        }
        if let Some((i, p)) = pts.iter().enumerate().find(|(_, p)| !inside(**p, lo, hi)) {
            return Err(CaseError::new(
                format!("walls[{k}].points[{i}]"),
                format!("the vertex {p} lies outside the domain {lo} to {hi}"),
                "enlarge [domain] to hold the walls and a few dx around them, or correct the vertex",
            ));
        }
        let phase = match &w.phase {
            Some(name) => phase_index(&params.phases, name, f("phase"))?,
            None => 0,
        };
        out.push(Wall {
            name: String::new(),
            points: pts,
            closed: w.closed,
            layers: w.layers,
            side: w.side,
            phase,
            free_slip: w.slip == WallSlip::FreeSlip,
            boundary: w.boundary.unwrap_or(params.boundary),
        });
    }
    Ok(out)
}

/// Names the walls: the `name` key, else `paddle` for the wavemaker's wall and `wall<k>`.
fn name_walls(walls: &mut [Wall], case: &CaseSpec, wavemaker: Option<&Wavemaker>) {
    for (k, w) in walls.iter_mut().enumerate() {
        w.name = match &case.walls[k].name {
            Some(n) => n.clone(),
            None if wavemaker.is_some_and(|m| m.wall == k) => "paddle".into(),
            None => format!("wall{k}"),
        };
    }
}

/// True for a case name that is a plain file name: letters, digits, `_`, `-` and `.`, not
/// starting with `.`, at most 100 characters.
fn valid_file_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 100
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-+.=".contains(c))
}

/// True for a name that can head a CSV column: letters, digits, `_` and `-`.
pub(crate) fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

fn unique_body_names(case: &Case) -> Result<(), CaseError> {
    let fields: Vec<String> = (0..case.walls.len())
        .map(|k| format!("walls[{k}].name"))
        .chain((0..case.solids.len()).map(|k| format!("bodies[{k}].name")))
        .collect();
    let names = case.body_names();
    for (k, name) in names.iter().enumerate() {
        if !valid_name(name) {
            return Err(CaseError::new(
                fields[k].clone(),
                format!("\"{name}\" is not a usable name"),
                "use letters, digits, _ and - only, e.g. name = \"boom\"",
            ));
        }
        if let Some(j) = names[..k].iter().position(|n| n == name) {
            return Err(CaseError::new(
                fields[k].clone(),
                format!("the name \"{name}\" is already used by {}", fields[j]),
                "give every wall and body its own name",
            ));
        }
    }
    Ok(())
}

fn solids(case: &Case, params: &SphParams) -> Result<Vec<SolidBody>, CaseError> {
    let spec = &case.spec;
    let mut out: Vec<SolidBody> = Vec::new();
    for (k, b) in spec.bodies.iter().enumerate() {
        let field = |name: &str| format!("bodies[{k}].{name}");
        let (solid, reference) = body_shape(k, b, case)?;
        let phase = match &b.phase {
            Some(name) => phase_index(&params.phases, name, field("phase"))?,
            None => 0,
        };
        let motion = body_motion(k, &b.motion, reference)?;
        let (motion, reference) = if b.motion.kind == MotionKind::Free {
            super::free::motion(k, &b.motion, &solid, case, params)?
        } else {
            (motion, reference)
        };
        let body = SolidBody {
            name: b.name.clone(),
            solid,
            reference,
            motion,
            phase,
            free_slip: b.slip == WallSlip::FreeSlip,
            boundary: b.boundary.unwrap_or(params.boundary),
        };
        body_in_domain(k, &body, case)?;
        body_clear_of_walls(k, &body, case)?;
        for (j, other) in out.iter().enumerate() {
            // Bodies joined by a joint may overlap where they meet (a skirt's top in its float).
            let joined = spec
                .joints
                .iter()
                .any(|jt| jt.bodies.contains(&body.name) && jt.bodies.contains(&other.name));
            if joined {
                continue;
            }
            if let Some(q) = overlap(&body.solid, &other.solid, case.dx) {
                return Err(CaseError::new(
                    format!("bodies[{k}]"),
                    format!(
                        "body \"{}\" overlaps body \"{}\" (bodies[{j}]) at {q}",
                        body.name, other.name
                    ),
                    "move the bodies apart: bodies may not overlap",
                ));
            }
        }
        out.push(body);
    }
    Ok(out)
}

/// The first point (m) of `a`'s surface, sampled every dx/2, that lies inside `b`, or of
/// `b`'s inside `a`; bodies that touch (a skirt hinged under its float) do not overlap.
fn overlap(a: &Solid, b: &Solid, dx: Real) -> Option<Vector> {
    let touch = 1e-9 + 1e-6 * dx;
    let inside = |s: &Solid, t: &Solid| {
        s.outlines().into_iter().find_map(|poly| {
            geometry::discretise_polyline(&poly, true, 0.5 * dx)
                .into_iter()
                .find(|q| t.distance(*q) < -touch)
        })
    };
    inside(a, b).or_else(|| inside(b, a))
}

/// The box a body spans (fixed or free: as built) or sweeps over the run (prescribed).
fn swept_bounds(b: &SolidBody, case: &Case) -> (Vector, Vector) {
    let (lo, hi) = b.solid.bounds();
    match &b.motion {
        Motion::Fixed | Motion::Free(_) => (lo, hi),
        Motion::Prescribed(m) => {
            let corners: Vec<Vector> = b.solid.outlines().into_iter().flatten().collect();
            m.swept_bounds(&corners, case.time.end, 2000)
        }
    }
}

fn body_in_domain(k: usize, b: &SolidBody, case: &Case) -> Result<(), CaseError> {
    let (lo, hi) = swept_bounds(b, case);
    if !(case.inside_domain(lo) && case.inside_domain(hi)) {
        let how = if b.motion.is_fixed() {
            "spans"
        } else {
            "sweeps, over the run,"
        };
        return Err(CaseError::new(
            format!("bodies[{k}]"),
            format!(
                "body \"{}\" {how} {lo} to {hi}, outside the domain {} to {}",
                b.name, case.domain_min, case.domain_max
            ),
            "move the body inside the domain or enlarge domain.min/domain.max",
        ));
    }
    Ok(())
}

fn body_clear_of_walls(k: usize, b: &SolidBody, case: &Case) -> Result<(), CaseError> {
    for (w, wall) in case.walls.iter().enumerate() {
        let pts = geometry::discretise_polyline(&wall.points, wall.closed, 0.5 * case.dx);
        if let Some(q) = pts.into_iter().find(|q| b.solid.distance(*q) < 0.0) {
            return Err(CaseError::new(
                format!("bodies[{k}]"),
                format!(
                    "body \"{}\" cuts through the wall \"{}\" (walls[{w}]) at {q}",
                    b.name, wall.name
                ),
                "move the body clear of the walls (a boom's skirt must end above the bed)",
            ));
        }
    }
    Ok(())
}

fn need<T: Copy>(k: usize, b: &BodySpec, key: &str, v: Option<T>) -> Result<T, CaseError> {
    v.ok_or_else(|| {
        CaseError::new(
            format!("bodies[{k}].{key}"),
            format!(
                "is missing: shape \"{}\" needs {}",
                b.shape.name(),
                b.shape.keys().join(", ")
            ),
            format!("add {key}"),
        )
    })
}

fn positive_length(k: usize, key: &str, v: Real) -> Result<Real, CaseError> {
    check(
        finite_positive(v),
        format!("bodies[{k}].{key}"),
        format!("must be a positive length in m, got {v}"),
        "give the length in m",
    )?;
    Ok(v)
}

fn finite_point(k: usize, key: &str, c: Coords) -> Result<Vector, CaseError> {
    check(
        coords_finite(&c),
        format!("bodies[{k}].{key}"),
        format!("must be finite, got {c:?}"),
        "give the point in m, e.g. [1.0, 0.5]",
    )?;
    Ok(vector(c))
}

/// The shape of body `k` and its reference point, from exactly the keys its shape uses.
fn body_shape(k: usize, b: &BodySpec, case: &Case) -> Result<(Solid, Vector), CaseError> {
    let present = [
        ("center", b.center.is_some()),
        ("radius", b.radius.is_some()),
        ("min", b.min.is_some()),
        ("max", b.max.is_some()),
        ("from", b.from.is_some()),
        ("to", b.to.is_some()),
        ("thickness", b.thickness.is_some()),
        ("points", b.points.is_some()),
        ("position", b.position.is_some()),
        ("float_radius", b.float_radius.is_some()),
        ("skirt_length", b.skirt_length.is_some()),
        ("skirt_thickness", b.skirt_thickness.is_some()),
    ];
    let keys = b.shape.keys();
    for (key, is) in present {
        if is && !keys.contains(&key) {
            return Err(CaseError::new(
                format!("bodies[{k}].{key}"),
                format!("is not used by shape \"{}\"", b.shape.name()),
                format!(
                    "a {} takes {}; remove {key}",
                    b.shape.name(),
                    keys.join(", ")
                ),
            ));
        }
    }
    if b.shape != BodyShapeKind::Boom && b.skirt_angle != 0.0 {
        return Err(CaseError::new(
            format!("bodies[{k}].skirt_angle"),
            format!("is not used by shape \"{}\"", b.shape.name()),
            "remove skirt_angle (it belongs to a boom)",
        ));
    }
    match b.shape {
        BodyShapeKind::Circle => {
            let c = finite_point(k, "center", need(k, b, "center", b.center)?)?;
            let r = positive_length(k, "radius", need(k, b, "radius", b.radius)?)?;
            Ok((
                Solid::Circle {
                    center: c,
                    radius: r,
                },
                c,
            ))
        }
        BodyShapeKind::Rectangle => {
            let lo = finite_point(k, "min", need(k, b, "min", b.min)?)?;
            let hi = finite_point(k, "max", need(k, b, "max", b.max)?)?;
            check(
                (0..DIM).all(|d| lo[d] < hi[d]),
                format!("bodies[{k}].min"),
                format!("min {lo} must be below max {hi} in every direction"),
                "give the lower and upper corners of the rectangle in m",
            )?;
            Ok((Solid::rectangle(lo, hi), 0.5 * (lo + hi)))
        }
        BodyShapeKind::Plate => {
            let a = finite_point(k, "from", need(k, b, "from", b.from)?)?;
            let c = finite_point(k, "to", need(k, b, "to", b.to)?)?;
            let t = positive_length(k, "thickness", need(k, b, "thickness", b.thickness)?)?;
            check(
                a.distance(c) > 0.0,
                format!("bodies[{k}].to"),
                format!("the plate's ends coincide at {a}"),
                "give the two ends of the plate's mid-line",
            )?;
            Ok((
                Solid::Plate {
                    from: a,
                    to: c,
                    thickness: t,
                },
                0.5 * (a + c),
            ))
        }
        BodyShapeKind::Polygon => {
            let pts = b.points.clone().unwrap_or_default();
            let field = format!("bodies[{k}].points");
            check(
                b.points.is_some(),
                field.clone(),
                "is missing: shape \"polygon\" needs points".into(),
                "add points",
            )?;
            vertices(
                &field,
                &pts,
                3,
                "a polygon",
                "list the vertices in order, e.g. points = [[0,0],[1,0],[0,1]]",
            )?;
            let v: Vec<Vector> = pts.iter().map(|c| vector(*c)).collect();
            simple_polygon(&field, &v)?;
            let first = v[0];
            Ok((Solid::polygon(v), first))
        }
        BodyShapeKind::Boom => boom(k, b, case),
    }
}

/// Checks that the closed polygon `v` has an area and does not cross itself.
pub(crate) fn simple_polygon(field: &str, v: &[Vector]) -> Result<(), CaseError> {
    if let Some((i, j)) = geometry::self_intersection(v) {
        return Err(CaseError::new(
            field,
            format!(
                "the polygon crosses itself: edge {i} ({} to {}) meets edge {j} ({} to {})",
                v[i],
                v[(i + 1) % v.len()],
                v[j],
                v[(j + 1) % v.len()]
            ),
            "list the vertices in order around the shape, without crossings",
        ));
    }
    check(
        geometry::signed_area2(v).abs() > 0.0,
        field,
        "the polygon has no area (its vertices are on one line)".into(),
        "list the vertices of a shape with an area",
    )
}

fn boom(k: usize, b: &BodySpec, case: &Case) -> Result<(Solid, Vector), CaseError> {
    let pos = need(k, b, "position", b.position.as_ref().map(|_| ()))
        .map(|_| b.position.clone().unwrap_or_default())?;
    let field = format!("bodies[{k}].position");
    let centre = match pos.as_slice() {
        [x] => Vector::new(*x, case.still_level),
        [x, y] => Vector::new(*x, *y),
        _ => {
            return Err(CaseError::new(
                field,
                format!("must be [x, y] or [x], got {} values", pos.len()),
                "give the float's centre, e.g. position = [12.5, 2.5], or position = [12.5] to float it on the still-water level",
            ))
        }
    };
    check(
        centre.is_finite(),
        field,
        format!("must be finite, got {centre}"),
        "give the float's centre in m",
    )?;
    let r = positive_length(
        k,
        "float_radius",
        need(k, b, "float_radius", b.float_radius)?,
    )?;
    let len = positive_length(
        k,
        "skirt_length",
        need(k, b, "skirt_length", b.skirt_length)?,
    )?;
    let t = positive_length(
        k,
        "skirt_thickness",
        need(k, b, "skirt_thickness", b.skirt_thickness)?,
    )?;
    check(
        t < 2.0 * r,
        format!("bodies[{k}].skirt_thickness"),
        format!("{t} m is not thinner than the float ({} m across)", 2.0 * r),
        "give a skirt thinner than the float's diameter",
    )?;
    let angle = b.skirt_angle;
    check(
        angle.is_finite() && angle.abs() < 90.0,
        format!("bodies[{k}].skirt_angle"),
        format!("must lie between -90 and 90 degrees, got {angle}"),
        "give the skirt's angle from the downward vertical, e.g. 0, -30 or 30",
    )?;
    let a = angle.to_radians();
    let down = Vector::new(a.sin(), -a.cos());
    Ok((
        Solid::Union(vec![
            Solid::Circle {
                center: centre,
                radius: r,
            },
            Solid::Plate {
                from: centre,
                to: centre + down * (r + len),
                thickness: t,
            },
        ]),
        centre,
    ))
}

fn motion_keys(kind: MotionKind) -> &'static [&'static str] {
    match kind {
        MotionKind::Fixed => &[],
        MotionKind::Tow => &["velocity", "ramp", "start"],
        MotionKind::Rotation => &[
            "pivot",
            "amplitude",
            "period",
            "table",
            "samples",
            "ramp",
            "start",
        ],
        MotionKind::Free => super::free::KEYS,
    }
}

fn body_motion(k: usize, m: &MotionSpec, reference: Vector) -> Result<Motion, CaseError> {
    let f = |key: &str| format!("bodies[{k}].motion.{key}");
    let kind = m.kind;
    let present = [
        ("velocity", m.velocity.is_some()),
        ("pivot", m.pivot.is_some()),
        ("amplitude", m.amplitude.is_some()),
        ("period", m.period.is_some()),
        ("table", m.table.is_some()),
        ("samples", m.samples.is_some()),
        ("ramp", m.ramp.is_some()),
        ("start", m.start != 0.0),
        ("density", m.density.is_some()),
        ("mass", m.mass.is_some()),
        ("buoyant", m.buoyant.is_some()),
        ("inertia", m.inertia.is_some()),
        ("center_of_mass", m.center_of_mass.is_some()),
        ("angular_velocity", m.angular_velocity.is_some()),
        ("lock", m.lock.is_some()),
        ("force", m.force.is_some()),
        ("trim", m.trim.is_some()),
    ];
    let keys = motion_keys(kind);
    for (key, is) in present {
        if is && !keys.contains(&key) {
            return Err(CaseError::new(
                f(key),
                format!("is not used by a {} motion", kind.name()),
                if keys.is_empty() {
                    format!("remove {key}")
                } else {
                    format!(
                        "a {} motion takes {}; remove {key}",
                        kind.name(),
                        keys.join(", ")
                    )
                },
            ));
        }
    }
    check(
        m.start.is_finite() && m.start >= 0.0,
        f("start"),
        format!("must be a non-negative time in s, got {}", m.start),
        "give the time at which the motion starts, e.g. start = 0.0",
    )?;
    let ramp = m.ramp.unwrap_or(super::bodies::defaults::TOW_RAMP);
    check(
        ramp.is_finite() && ramp >= 0.0,
        f("ramp"),
        format!("must be a non-negative duration in s, got {ramp}"),
        "give the start-up ramp in s, or 0 for none",
    )?;
    let path = match kind {
        MotionKind::Fixed => return Ok(Motion::Fixed),
        // Its mass properties need the shape: see `solids` and `super::free::motion`.
        MotionKind::Free => return Ok(Motion::Fixed),
        MotionKind::Tow => {
            let v = m.velocity.ok_or_else(|| {
                CaseError::new(
                    f("velocity"),
                    "is missing: a tow needs a velocity".to_string(),
                    "give velocity = [u, v] in m/s",
                )
            })?;
            check(
                coords_finite(&v),
                f("velocity"),
                format!("must be finite, got {v:?}"),
                "give velocity = [u, v] in m/s",
            )?;
            Path::Tow {
                velocity: vector(v),
                ramp,
            }
        }
        MotionKind::Rotation => {
            let pivot = match m.pivot {
                Some(c) => {
                    check(
                        coords_finite(&c),
                        f("pivot"),
                        format!("must be finite, got {c:?}"),
                        "give the pivot in m",
                    )?;
                    vector(c)
                }
                None => reference,
            };
            let signal = rotation_signal(k, m)?;
            let signal = if ramp > 0.0 {
                signal.ramped(ramp).map_err(|e| {
                    CaseError::new(f("ramp"), e.to_string(), "give a positive ramp in s")
                })?
            } else {
                signal
            };
            Path::Rotation { signal, pivot }
        }
    };
    Ok(Motion::Prescribed(Box::new(Prescribed {
        path,
        start: m.start,
    })))
}

/// The angle signal (rad) of a rotation: a sine or a table of degrees (relative to the
/// first sample, so that the body starts as built).
fn rotation_signal(k: usize, m: &MotionSpec) -> Result<Paddle, CaseError> {
    let f = |key: &str| format!("bodies[{k}].motion.{key}");
    match (m.amplitude, m.period, &m.samples, &m.table) {
        (Some(a), Some(t), None, None) => {
            check(
                a.is_finite() && a.abs() < 180.0,
                f("amplitude"),
                format!("must be an angle below 180 degrees, got {a}"),
                "give the amplitude in degrees",
            )?;
            check(
                finite_positive(t),
                f("period"),
                format!("must be a positive time in s, got {t}"),
                "give the period in s",
            )?;
            let p = RegularPaddle::from_stroke(2.0 * a.abs().to_radians(), t)
                .map_err(|e| CaseError::new(f("period"), e.to_string(), "give the period in s"))?;
            let p = if a < 0.0 {
                p.with_phase(std::f64::consts::PI)
            } else {
                p
            };
            Ok(Paddle::from(p))
        }
        (None, None, Some(samples), _) => {
            let t: Vec<Real> = samples.iter().map(|s| s[0]).collect();
            let first = samples.first().map(|s| s[1]).unwrap_or(0.0);
            let x: Vec<Real> = samples
                .iter()
                .map(|s| (s[1] - first).to_radians())
                .collect();
            let field = if m.table.is_some() { f("table") } else { f("samples") };
            TablePaddle::from_samples(&t, &x, TableInterpolation::Parabolic)
                .map(Paddle::from)
                .map_err(|e| {
                    CaseError::new(
                        field,
                        format!("the angle table is not usable: {e}"),
                        "give at least two (t, angle) rows with strictly increasing t",
                    )
                })
        }
        (None, None, None, Some(t)) => Err(CaseError::new(
            f("table"),
            format!("the table file \"{t}\" has not been read"),
            "load the case with oilsph-io (oilsph run/check do), which reads the file",
        )),
        _ => Err(CaseError::new(
            f("amplitude"),
            "a rotation needs an angle signal: amplitude and period (a sine), or a table or samples"
                .to_string(),
            "give amplitude (degrees) and period (s), or table = \"angles.csv\" of (t, degrees) rows",
        )),
    }
}

fn solid_summary(s: &SolidBody, support: Real, dx: Real) -> String {
    let (lo, hi) = s.solid.bounds();
    let thin = s.solid.thin_parts(2.0 * support);
    format!(
        "body {}: {} from {lo} to {hi}, area {:.4} m2, {}{}",
        s.name,
        match &s.solid {
            Solid::Circle { .. } => "disc",
            Solid::Plate { .. } => "plate",
            Solid::Polygon { .. } => "polygon",
            Solid::Union(_) => "boom",
        },
        s.solid.area(),
        match &s.motion {
            Motion::Fixed => "fixed motion".to_string(),
            Motion::Free(f) => format!(
                "free motion (mass {:.4} kg/m{}, inertia {:.4e} kg m2/m, centre of mass {}{})",
                f.mass,
                if f.trim.is_some() {
                    ", trimmed at the release"
                } else {
                    ""
                },
                f.inertia,
                f.centre,
                if f.locked.iter().any(|l| *l) {
                    format!(
                        ", locked {}",
                        crate::bodies::Dof::ALL
                            .iter()
                            .filter(|d| f.locked[**d as usize])
                            .map(|d| d.name())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                } else {
                    String::new()
                }
            ),
            m => format!("{} motion", m.name()),
        },
        if thin.is_empty() {
            String::new()
        } else {
            format!(
                "; thin plate(s) {} m thick ({:.1} dx): fluid pairs across are hidden",
                thin.iter()
                    .map(|t| format!("{}", t.thickness))
                    .collect::<Vec<_>>()
                    .join(", "),
                thin[0].thickness / dx
            )
        }
    )
}

/// The shape of a fluid region.
#[derive(Clone, Debug, PartialEq)]
pub enum RegionShape {
    /// Lower and upper corners (m); the upper edges are excluded.
    Rectangle(Vector, Vector),
    /// Centre and radius (m).
    Circle(Vector, Real),
    /// Vertices (m).
    Polygon(Vec<Vector>),
}

impl RegionShape {
    /// Lower and upper corners of the bounding box (m).
    pub fn bounds(&self) -> (Vector, Vector) {
        match self {
            RegionShape::Rectangle(a, b) => (*a, *b),
            RegionShape::Circle(c, r) => (*c - Vector::splat(*r), *c + Vector::splat(*r)),
            RegionShape::Polygon(pts) => pts.iter().fold(
                (
                    Vector::splat(Real::INFINITY),
                    Vector::splat(Real::NEG_INFINITY),
                ),
                |(lo, hi), p| (lo.min(*p), hi.max(*p)),
            ),
        }
    }

    /// True when the lattice point `p` belongs to the region.
    pub fn contains(&self, p: Vector) -> bool {
        match self {
            RegionShape::Rectangle(a, b) => (0..DIM).all(|d| p[d] >= a[d] && p[d] < b[d]),
            RegionShape::Circle(c, r) => p.distance(*c) < *r,
            RegionShape::Polygon(pts) => geometry::point_in_polygon(p, pts),
        }
    }
}

/// Checks that region `k` has exactly the keys its shape needs, with sane values.
fn region_shape(k: usize, reg: &RegionSpec) -> Result<RegionShape, CaseError> {
    let f = |name: &str| format!("fluid[{k}].{name}");
    let shape_name = match reg.shape {
        ShapeKind::Rectangle => "rectangle",
        ShapeKind::Circle => "circle",
        ShapeKind::Polygon => "polygon",
    };
    let needed: &[&str] = match reg.shape {
        ShapeKind::Rectangle => &["min", "max"],
        ShapeKind::Circle => &["center", "radius"],
        ShapeKind::Polygon => &["points"],
    };
    let present = [
        ("min", reg.min.is_some()),
        ("max", reg.max.is_some()),
        ("center", reg.center.is_some()),
        ("radius", reg.radius.is_some()),
        ("points", reg.points.is_some()),
    ];
    for (key, is) in present {
        if is && !needed.contains(&key) {
            return Err(CaseError::new(
                f(key),
                format!("is not used by shape \"{shape_name}\""),
                format!(
                    "a {shape_name} takes {}; remove {key}",
                    needed.join(" and ")
                ),
            ));
        }
        if !is && needed.contains(&key) {
            return Err(CaseError::new(
                f(key),
                format!(
                    "is missing: shape \"{shape_name}\" needs {}",
                    needed.join(" and ")
                ),
                format!("add {key}"),
            ));
        }
    }
    match reg.shape {
        ShapeKind::Rectangle => {
            let (min, max) = (reg.min.unwrap_or_default(), reg.max.unwrap_or_default());
            for (key, c) in [("min", min), ("max", max)] {
                check(
                    coords_finite(&c),
                    f(key),
                    format!("must be finite coordinates in m, got {c:?}"),
                    "give the lower and upper corners of the rectangle in m",
                )?;
            }
            check(
                (0..DIM).all(|d| min[d] < max[d]),
                f("min"),
                format!("min {min:?} must be below max {max:?} in every direction"),
                "give the lower and upper corners of the rectangle in m",
            )?;
            Ok(RegionShape::Rectangle(vector(min), vector(max)))
        }
        ShapeKind::Circle => {
            let (c, r) = (
                reg.center.unwrap_or_default(),
                reg.radius.unwrap_or_default(),
            );
            check(
                coords_finite(&c),
                f("center"),
                format!("must be finite, got {c:?}"),
                "give the centre in m, e.g. center = [0.5, 0.5]",
            )?;
            check(
                finite_positive(r),
                f("radius"),
                format!("must be a positive radius in m, got {r}"),
                "e.g. radius = 0.25",
            )?;
            Ok(RegionShape::Circle(vector(c), r))
        }
        ShapeKind::Polygon => {
            let pts = reg.points.clone().unwrap_or_default();
            vertices(
                &f("points"),
                &pts,
                3,
                "a polygon",
                "list the vertices in order, e.g. points = [[0,0],[1,0],[0,1]]",
            )?;
            let v: Vec<Vector> = pts.iter().map(|c| vector(*c)).collect();
            simple_polygon(&f("points"), &v)?;
            Ok(RegionShape::Polygon(v))
        }
    }
}
