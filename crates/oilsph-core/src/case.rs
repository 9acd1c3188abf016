//! The description of a simulation case, as read from a case file (see
//! `docs/case-format.md`). All defaults live in [`defaults`].
//!
//! These types only describe; [`crate::setup`] validates them and builds the particles.
//! Unknown keys are rejected (`deny_unknown_fields`) so that a misspelt key never goes
//! unnoticed.

use crate::integrate::Scheme;
use crate::kernel::KernelKind;
use crate::math::{Coords, Real};
use crate::physics::{
    BoundaryModel, ContinuityForm, DiffusionModel, LaminarModel, ShiftingModel, SurfaceTensionModel,
};
use serde::{Deserialize, Serialize};

pub mod bodies;
pub mod flume;
pub mod footprint;
pub mod free;
pub mod joints;
pub mod monitors;
pub mod resolve;
pub use bodies::{
    BodyShapeKind, BodySpec, JointSpec, LineKind, MooringSpec, MotionKind, MotionSpec,
};
pub use flume::{
    DampingSpec, GaugeLineSpec, GaugesSpec, TableInterpolationSpec, WaveKind, WavemakerSpec,
};
pub use footprint::Footprint;
pub use monitors::{MonitorKind, MonitorSpec};
pub use resolve::{Case, CaseError};

/// Every default value of a case, in one place.
pub mod defaults {
    use super::*;

    /// Smoothing length factor h/dx when neither `h_factor` nor `smoothing` is given: the
    /// paper's rule h = 0.92 √(Δx² + Δz²) = 0.92 √2 Δx.
    pub const H_FACTOR_PAPER: Real = 0.92 * std::f64::consts::SQRT_2;
    /// Polytropic index γ of the Tait equation (water and oil).
    pub const GAMMA: Real = 7.0;
    /// Gravity (m/s²).
    pub const GRAVITY: Coords = [0.0, -9.81];
    /// Monaghan artificial viscosity α.
    pub const ARTIFICIAL_VISCOSITY: Real = 0.02;
    /// Density diffusion coefficient δ.
    pub const DIFFUSION_DELTA: Real = 0.1;
    /// Shepard filter interval (steps), as in SPHysics.
    pub const SHEPARD_EVERY: u32 = 30;
    /// CFL number.
    pub const CFL: Real = 0.2;
    /// Euler step interval of the Verlet scheme (steps), as in DualSPHysics.
    pub const VERLET_EULER_EVERY: u32 = 40;
    /// The run stops as unstable when Δt falls below this fraction of the first step's Δt.
    pub const DT_COLLAPSE_RATIO: Real = 1e-3;
    /// Number of snapshots over the run when no output interval is given.
    pub const SNAPSHOTS: Real = 50.0;
    /// Diagnostics rows per snapshot when no diagnostics interval is given.
    pub const DIAGNOSTICS_PER_SNAPSHOT: Real = 10.0;
    /// Layers of boundary particles of a wall.
    pub const WALL_LAYERS: u32 = 1;

    /// A of the particle shift's D = A h U_max Δt (δ⁺-SPH: CFL · Ma · (2h)²).
    pub const SHIFTING_COEFFICIENT: Real = 4.0;

    /// Interface pressure coefficient χ of a pair of phases (the paper: 0.01–0.1).
    pub const CHI: Real = crate::physics::interface_pressure::DEFAULT_CHI;

    pub(super) fn chi() -> Real {
        CHI
    }
    pub(super) fn gamma() -> Real {
        GAMMA
    }
    pub(super) fn gravity() -> Coords {
        GRAVITY
    }
    pub(super) fn artificial_viscosity() -> Real {
        ARTIFICIAL_VISCOSITY
    }
    pub(super) fn delta() -> Real {
        DIFFUSION_DELTA
    }
    pub(super) fn shifting_coefficient() -> Real {
        SHIFTING_COEFFICIENT
    }
    pub(super) fn shepard_every() -> u32 {
        SHEPARD_EVERY
    }
    pub(super) fn cfl() -> Real {
        CFL
    }
    pub(super) fn verlet_euler_every() -> u32 {
        VERLET_EULER_EVERY
    }
    pub(super) fn dt_collapse_ratio() -> Real {
        DT_COLLAPSE_RATIO
    }
    pub(super) fn wall_layers() -> u32 {
        WALL_LAYERS
    }
    pub(super) fn yes() -> bool {
        true
    }
}

/// A whole case.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Case name (default: the file name without extension).
    #[serde(default)]
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// The box particles must stay in.
    pub domain: DomainSpec,
    /// Particle spacing and smoothing length.
    pub resolution: ResolutionSpec,
    /// Smoothing kernel.
    #[serde(default)]
    pub kernel: KernelKind,
    /// The fluids.
    pub phases: Vec<PhaseSpec>,
    /// Constants of pairs of phases (interface pressure χ, surface tension σ); a pair not
    /// listed gets the defaults (χ = 0.05, σ = 0).
    #[serde(default)]
    pub interfaces: Vec<InterfaceSpec>,
    /// Regions filled with fluid; a later region overrides an earlier one.
    pub fluid: Vec<RegionSpec>,
    /// Walls as polylines.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Solid bodies: discs, rectangles, plates, polygons, booms.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<BodySpec>,
    /// Mooring lines of free bodies.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub moorings: Vec<MooringSpec>,
    /// Hinges between bodies.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joints: Vec<JointSpec>,
    /// Monitors of where each phase is (`monitors.csv`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub monitors: Vec<MonitorSpec>,
    /// Numerical wave flume: a piston wavemaker driving one wall (see [`flume`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wavemaker: Option<WavemakerSpec>,
    /// Numerical wave flume: damping zones.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub damping: Vec<DampingSpec>,
    /// Numerical wave flume: free-surface gauges.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gauges: Option<GaugesSpec>,
    /// Physical models.
    #[serde(default)]
    pub physics: PhysicsSpec,
    /// Time stepping.
    pub time: TimeSpec,
    /// Output.
    #[serde(default)]
    pub output: OutputSpec,
}

/// The simulation box (m). A fluid particle leaving it is removed from the run (or stops
/// it: [`DomainExit`]); a body's particle leaving it stops the run.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Lower corner (m).
    pub min: Coords,
    /// Upper corner (m).
    pub max: Coords,
    /// The axes along which the domain is periodic (a particle leaving at one end enters
    /// at the other); only x is supported.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub periodic: Vec<PeriodicAxis>,
    /// What happens to a fluid particle that leaves the box.
    #[serde(default, skip_serializing_if = "DomainExit::is_default")]
    pub exit: DomainExit,
    /// With `exit = "remove"`: the largest share of the fluid particles (of those at the
    /// start) that may leave before the run stops as unstable.
    #[serde(
        default = "default_max_removed",
        skip_serializing_if = "is_default_max_removed"
    )]
    pub max_removed: Real,
}

/// What happens to a fluid particle that leaves the domain.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum DomainExit {
    /// It is taken out of the run and counted (`run.json`, a warning), as a splash thrown
    /// out of an open flume is; the run stops once more than `max_removed` of the fluid
    /// has left.
    #[default]
    Remove,
    /// The run stops as unstable.
    Stop,
}

impl DomainExit {
    fn is_default(&self) -> bool {
        *self == DomainExit::default()
    }
}

/// The default `domain.max_removed`: 1% of the fluid particles.
pub const DEFAULT_MAX_REMOVED: Real = 0.01;

fn default_max_removed() -> Real {
    DEFAULT_MAX_REMOVED
}

fn is_default_max_removed(v: &Real) -> bool {
    *v == DEFAULT_MAX_REMOVED
}

/// An axis along which the domain can be periodic.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum PeriodicAxis {
    /// The horizontal axis.
    X,
}

/// Rule for the smoothing length.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SmoothingRule {
    /// The paper's h = 0.92 √(Δx² + Δz²).
    Paper,
}

/// How the fluid regions are filled with particles.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Lattice {
    /// The square lattice (i + ½, j + ½) Δx.
    #[default]
    Square,
    /// Every other row shifted by Δx/2 along x, (i + ½ + (j mod 2)/2, j + ½) Δx: each
    /// particle sits over the gap between two of the row below (a brick pattern, the same
    /// Δx² per particle, whole rows still fit a periodic length of whole Δx).
    Staggered,
}

/// Particle spacing and smoothing length.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ResolutionSpec {
    /// Initial particle spacing Δx (m).
    pub dx: Real,
    /// Smoothing length as a multiple of dx (h = h_factor · dx).
    #[serde(default)]
    pub h_factor: Option<Real>,
    /// Smoothing length rule; the default when `h_factor` is absent.
    #[serde(default)]
    pub smoothing: Option<SmoothingRule>,
    /// How the fluid regions are filled.
    #[serde(default)]
    pub lattice: Lattice,
}

/// One fluid.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PhaseSpec {
    /// Name, referred to by fluid regions.
    pub name: String,
    /// Reference density ρ0 (kg/m³).
    pub rho0: Real,
    /// Reference sound speed c0 (m/s); give this or `b`.
    #[serde(default)]
    pub c0: Option<Real>,
    /// Tait stiffness B (Pa); give this or `c0`.
    #[serde(default)]
    pub b: Option<Real>,
    /// Polytropic index γ.
    #[serde(default = "defaults::gamma")]
    pub gamma: Real,
    /// Dynamic viscosity μ (Pa·s), used by the laminar viscosity models.
    #[serde(default)]
    pub mu: Real,
}

/// Constants of the interface between two phases.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InterfaceSpec {
    /// The two phase names. For surface tension the colour function is 1 in the first and 0
    /// in the second.
    pub phases: [String; 2],
    /// Coefficient χ of the interface pressure term R_ij (0 disables it; the paper
    /// recommends 0.01–0.1).
    #[serde(default = "defaults::chi")]
    pub chi: Real,
    /// Surface tension coefficient σ (N/m); 0 for none.
    #[serde(default)]
    pub surface_tension: Real,
}

/// The shape of a fluid region.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    /// Axis-aligned rectangle: `min`, `max`.
    Rectangle,
    /// Disc: `center`, `radius`.
    Circle,
    /// Simple polygon: `points` (vertices in order).
    Polygon,
}

/// A region filled with fluid of one phase on the particle lattice. Which of the geometric
/// keys are needed depends on `shape`; the others must be absent.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    /// Shape.
    pub shape: ShapeKind,
    /// Phase name.
    pub phase: String,
    /// Rectangle: lower corner (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<Coords>,
    /// Rectangle: upper corner (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<Coords>,
    /// Circle: centre (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<Coords>,
    /// Circle: radius (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<Real>,
    /// Polygon: vertices (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<Coords>>,
    /// Time (s) at which the region's fluid is released: until then its lattice points
    /// hold the fluid of the region around it, then the fluid inside the shape becomes
    /// this phase (an oil plume released into established waves).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub release: Option<Real>,
    /// Initial velocity of the region's particles (m/s); at rest if absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Coords>,
}

impl RegionSpec {
    /// The phase name of the region.
    pub fn phase(&self) -> &str {
        &self.phase
    }
}

/// On which side of a wall polyline its boundary particles are laid.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WallSide {
    /// Away from the fluid, found from the fluid particles next to the wall.
    #[default]
    Auto,
    /// On the left of the direction of travel along the polyline (fluid on the right).
    Left,
    /// On the right of the direction of travel (fluid on the left).
    Right,
}

/// A wall: a polyline of boundary particles, a fixed body (or the paddle).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Name of the wall's body (default `wall<k>`, or `paddle` for the wavemaker's wall):
    /// letters, digits, `_` and `-`, unique among walls and bodies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Vertices of the polyline (m).
    pub points: Vec<Coords>,
    /// Join the last vertex to the first.
    #[serde(default)]
    pub closed: bool,
    /// Layers of boundary particles.
    #[serde(default = "defaults::wall_layers")]
    pub layers: u32,
    /// Side the particles are laid on; the wall surface is the polyline itself.
    #[serde(default)]
    pub side: WallSide,
    /// Phase whose equation of state the wall particles use (default: the first phase).
    #[serde(default)]
    pub phase: Option<String>,
    /// Whether the wall holds the fluid back tangentially (`no_slip`) or only normally
    /// (`free_slip`: left out of the viscous terms).
    #[serde(default)]
    pub slip: WallSlip,
    /// How this wall's particles get their pressure (default: `physics.boundary`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boundary: Option<BoundaryModel>,
}

/// Tangential condition of a wall.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WallSlip {
    /// The wall particles take part in the viscous terms with their (prescribed) velocity.
    #[default]
    NoSlip,
    /// The wall particles are left out of the artificial and laminar viscosity.
    FreeSlip,
}

/// Physical models and constants.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PhysicsSpec {
    /// Gravity (m/s²).
    #[serde(default = "defaults::gravity")]
    pub gravity: Coords,
    /// Monaghan artificial viscosity α (0 disables it).
    #[serde(default = "defaults::artificial_viscosity")]
    pub artificial_viscosity: Real,
    /// Laminar viscosity model, using each phase's μ.
    #[serde(default)]
    pub laminar_viscosity: LaminarModel,
    /// Density diffusion model.
    #[serde(default)]
    pub density_diffusion: DiffusionModel,
    /// Density diffusion coefficient δ.
    #[serde(default = "defaults::delta")]
    pub density_diffusion_delta: Real,
    /// Shepard filter interval in steps (0 disables it).
    #[serde(default = "defaults::shepard_every")]
    pub shepard_every: u32,
    /// Shepard-filter only the non-hydrostatic part of the density.
    #[serde(default = "defaults::yes")]
    pub shepard_hydrostatic: bool,
    /// Start from hydrostatic densities.
    #[serde(default = "defaults::yes")]
    pub hydrostatic_start: bool,
    /// Form of the continuity equation (default: `mass` with one phase, `volume` with
    /// several).
    #[serde(default)]
    pub continuity: Option<ContinuityForm>,
    /// Surface tension model, for the interfaces with σ > 0.
    #[serde(default)]
    pub surface_tension_model: SurfaceTensionModel,
    /// Background pressure P_b (Pa) added to every equation of state (for closed tanks).
    #[serde(default)]
    pub background_pressure: Real,
    /// Particle shifting after each step: `none` or `delta_plus` (Sun et al. 2017).
    #[serde(default)]
    pub shifting: ShiftingModel,
    /// A of the shift's diffusion coefficient D = A h U_max Δt (4 in δ⁺-SPH).
    #[serde(default = "defaults::shifting_coefficient")]
    pub shifting_coefficient: Real,
    /// U_max of the shift's D (m/s), the flow's reference speed (δ⁺-SPH's); omitted: the
    /// largest fluid speed of each step.
    #[serde(default)]
    pub shifting_speed: Option<Real>,
    /// How the wall particles get their pressure: `dynamic` (Crespo et al. 2007) or `adami`
    /// (extrapolated from the fluid, Adami, Hu & Adams 2012).
    #[serde(default)]
    pub boundary: BoundaryModel,
}

impl Default for PhysicsSpec {
    fn default() -> Self {
        Self {
            gravity: defaults::GRAVITY,
            artificial_viscosity: defaults::ARTIFICIAL_VISCOSITY,
            laminar_viscosity: LaminarModel::None,
            density_diffusion: DiffusionModel::None,
            density_diffusion_delta: defaults::DIFFUSION_DELTA,
            shepard_every: defaults::SHEPARD_EVERY,
            shepard_hydrostatic: true,
            hydrostatic_start: true,
            continuity: None,
            surface_tension_model: SurfaceTensionModel::Morris,
            background_pressure: 0.0,
            shifting: ShiftingModel::None,
            shifting_coefficient: defaults::SHIFTING_COEFFICIENT,
            shifting_speed: None,
            boundary: BoundaryModel::Dynamic,
        }
    }
}

/// Time stepping.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// End time (s).
    pub end: Real,
    /// Scheme.
    #[serde(default)]
    pub integrator: Scheme,
    /// CFL number of the variable time step.
    #[serde(default = "defaults::cfl")]
    pub cfl: Real,
    /// A fixed Δt (s) instead of the variable one.
    #[serde(default)]
    pub dt_fixed: Option<Real>,
    /// Upper bound of the variable Δt (s).
    #[serde(default)]
    pub dt_max: Option<Real>,
    /// Verlet: an Euler step every this many steps.
    #[serde(default = "defaults::verlet_euler_every")]
    pub verlet_euler_every: u32,
    /// Stop as unstable when Δt falls below this fraction of the first Δt.
    #[serde(default = "defaults::dt_collapse_ratio")]
    pub dt_collapse_ratio: Real,
}

/// Output.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Snapshot interval (s); default end/50.
    #[serde(default)]
    pub interval: Option<Real>,
    /// Diagnostics interval (s); default a tenth of the snapshot interval.
    #[serde(default)]
    pub diagnostics_interval: Option<Real>,
    /// Monitors interval (s); default the diagnostics interval.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub monitors_interval: Option<Real>,
    /// Write VTK snapshots.
    #[serde(default = "defaults::yes")]
    pub vtk: bool,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            interval: None,
            diagnostics_interval: None,
            monitors_interval: None,
            vtk: true,
        }
    }
}
