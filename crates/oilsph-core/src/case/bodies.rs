//! The `[[bodies]]` section of a case: solid bodies (a disc, a rectangle, a plate, a
//! polygon, a boom), each with a motion (see `docs/case-format.md`). Validation and the
//! models themselves are in [`crate::case::resolve`] and [`crate::bodies`].

use super::WallSlip;
use crate::math::{Coords, Real};
use serde::{Deserialize, Serialize};

/// Every default of the body sections, in one place.
pub mod defaults {
    use super::*;

    /// The skirt's angle from the downward vertical (degrees).
    pub const SKIRT_ANGLE: Real = 0.0;
    /// Start-up ramp of a tow (s).
    pub const TOW_RAMP: Real = 0.0;

    pub(super) fn skirt_angle() -> Real {
        SKIRT_ANGLE
    }
}

/// The shape of a body.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BodyShapeKind {
    /// A disc: `center`, `radius`.
    Circle,
    /// An axis-aligned rectangle: `min`, `max`.
    Rectangle,
    /// A plate around a mid-line: `from`, `to`, `thickness`.
    Plate,
    /// A simple polygon: `points`.
    Polygon,
    /// A boom: a float (a disc of `float_radius` centred at `position`) and a skirt (a plate
    /// of `skirt_length` below the float and `skirt_thickness`) hanging at `skirt_angle`
    /// degrees from the downward vertical.
    Boom,
}

impl BodyShapeKind {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            BodyShapeKind::Circle => "circle",
            BodyShapeKind::Rectangle => "rectangle",
            BodyShapeKind::Plate => "plate",
            BodyShapeKind::Polygon => "polygon",
            BodyShapeKind::Boom => "boom",
        }
    }

    /// The geometric keys this shape needs (all of them, except a boom's optional y of
    /// `position` and `skirt_angle`).
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            BodyShapeKind::Circle => &["center", "radius"],
            BodyShapeKind::Rectangle => &["min", "max"],
            BodyShapeKind::Plate => &["from", "to", "thickness"],
            BodyShapeKind::Polygon => &["points"],
            BodyShapeKind::Boom => &[
                "position",
                "float_radius",
                "skirt_length",
                "skirt_thickness",
            ],
        }
    }
}

/// Which motion a body follows.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum MotionKind {
    /// It stays where it is built.
    #[default]
    Fixed,
    /// A constant velocity after a start-up ramp: `velocity`, `ramp`, `start`.
    Tow,
    /// A rotation about `pivot` by an angle signal in degrees: a sine (`amplitude`,
    /// `period`) or a table (`table` or `samples` of (t, angle)), with `ramp` and `start`.
    Rotation,
    /// Moved by the fluid, gravity and its moorings: `density`, `mass` or `buoyant`, and
    /// optionally `inertia`, `center_of_mass`, `velocity`, `angular_velocity`, `lock`,
    /// `force`, `trim`, `start`.
    Free,
}

impl MotionKind {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            MotionKind::Fixed => "fixed",
            MotionKind::Tow => "tow",
            MotionKind::Rotation => "rotation",
            MotionKind::Free => "free",
        }
    }
}

/// The motion of a body; which keys are needed depends on `kind`, the others must be absent.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    /// The motion.
    #[serde(default)]
    pub kind: MotionKind,
    /// Tow: velocity (m/s). Free: initial velocity of the centre of mass (m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Coords>,
    /// Free: density of the body (kg/m³), uniform over its shape.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<Real>,
    /// Free: mass (kg per metre of width).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<Real>,
    /// Free: the mass of the water (the first phase) that the body displaces below the
    /// still-water level as built, so that it floats in equilibrium where it is built.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub buoyant: Option<bool>,
    /// Free: moment of inertia about the centre of mass (kg·m² per metre of width);
    /// default that of the uniform shape.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<Real>,
    /// Free: centre of mass at rest (m); default the centroid of the shape.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center_of_mass: Option<Coords>,
    /// Free: initial angular velocity (degrees/s, counter-clockwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angular_velocity: Option<Real>,
    /// Free: degrees of freedom held still: any of "x", "y", "theta".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lock: Option<Vec<String>>,
    /// Free: a constant external force on the centre of mass (N per metre of width).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<Coords>,
    /// Free, held until `start`: at the release the mass becomes the mean vertical force on
    /// the body over the second half of the hold over g, so that it floats where built.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trim: Option<bool>,
    /// Rotation: the fixed point it turns about (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pivot: Option<Coords>,
    /// Rotation: amplitude of a sine (degrees).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<Real>,
    /// Rotation: period of a sine (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<Real>,
    /// Rotation: file of (t, angle in degrees) rows, relative to the case file (read by
    /// `oilsph-io` into `samples`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<String>,
    /// Rotation: (t, angle) samples (s, degrees); the angle is taken relative to the first.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<Vec<[Real; 2]>>,
    /// Start-up ramp (s): of the speed for a tow, of the angle for a rotation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp: Option<Real>,
    /// Time (s) at which the motion starts; the body rests before.
    #[serde(default)]
    pub start: Real,
}

/// A solid body. Which geometric keys are needed depends on `shape`; the others must be
/// absent.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Name, unique among the bodies and walls: letters, digits, `_` and `-`.
    pub name: String,
    /// Shape.
    pub shape: BodyShapeKind,
    /// Circle: centre (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<Coords>,
    /// Circle: radius (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<Real>,
    /// Rectangle: lower corner (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<Coords>,
    /// Rectangle: upper corner (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<Coords>,
    /// Plate: one end of the mid-line (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<Coords>,
    /// Plate: the other end of the mid-line (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<Coords>,
    /// Plate: thickness (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness: Option<Real>,
    /// Polygon: vertices (m), in either order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<Coords>>,
    /// Boom: the float's centre, `[x, y]` or `[x]` for a float centred on the still-water
    /// level (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<Vec<Real>>,
    /// Boom: radius of the float (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub float_radius: Option<Real>,
    /// Boom: length of the skirt below the float (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skirt_length: Option<Real>,
    /// Boom: thickness of the skirt (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skirt_thickness: Option<Real>,
    /// Boom: angle of the skirt from the downward vertical (degrees), positive
    /// counter-clockwise: the tip towards +x.
    #[serde(default = "defaults::skirt_angle")]
    pub skirt_angle: Real,
    /// The motion (default fixed).
    #[serde(default)]
    pub motion: MotionSpec,
    /// Phase whose equation of state the body's particles use (default: the first).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phase: Option<String>,
    /// Tangential condition, as for walls.
    #[serde(default)]
    pub slip: WallSlip,
    /// How the body's particles get their pressure, as for walls (default:
    /// `physics.boundary`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boundary: Option<crate::physics::BoundaryModel>,
}

/// How a mooring line pulls.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum LineKind {
    /// The quasi-static elastic catenary: `mass_per_length`, `ea`.
    #[default]
    Catenary,
    /// A linear spring, slack below its length: `stiffness`.
    Spring,
}

impl LineKind {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            LineKind::Catenary => "catenary",
            LineKind::Spring => "spring",
        }
    }
}

/// A mooring line from a fixed anchor to a fairlead on a free body (see
/// `oilsph_core::bodies::mooring`). Per metre of width, as every load in 2D.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MooringSpec {
    /// Name, unique among the lines: letters, digits, `_` and `-`.
    pub name: String,
    /// The free body it holds.
    pub body: String,
    /// Anchor (m); a catenary's bed is horizontal at the anchor's height.
    pub anchor: Coords,
    /// Fairlead at rest (m): a point on or in the body.
    pub fairlead: Coords,
    /// Catenary or spring.
    #[serde(default)]
    pub kind: LineKind,
    /// Unstretched length (m).
    pub length: Real,
    /// Catenary: mass per metre of line in water, its mass less its buoyancy (kg/m per
    /// metre of width).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_per_length: Option<Real>,
    /// Catenary: axial stiffness EA (N per metre of width).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ea: Option<Real>,
    /// Spring: stiffness (N/m per metre of width).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<Real>,
    /// Tension at the fairlead (N/m) above which the line breaks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub break_tension: Option<Real>,
}

/// A hinge between two bodies, at least one of them free (see
/// `oilsph_core::bodies::joint`): they keep the point `at` in common and turn about it,
/// against a rotational spring and damper if given. Per metre of width, as every load in 2D.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Name, unique among the joints, lines, walls and bodies: letters, digits, `_` and `-`.
    pub name: String,
    /// The two bodies (or a wall and a body) it joins; the second's force, moment and
    /// angle relative to the first are reported.
    pub bodies: [String; 2],
    /// The hinge at rest (m): a point on or in both.
    pub at: Coords,
    /// Rotational spring (N·m/rad per metre of width); 0, the default, is a free hinge.
    #[serde(default)]
    pub stiffness: Real,
    /// Rotational damper (N·m·s/rad per metre of width).
    #[serde(default)]
    pub damping: Real,
}
