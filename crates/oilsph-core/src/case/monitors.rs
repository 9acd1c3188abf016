//! The `[[monitors]]` section of a case: where each phase is, written to `monitors.csv`
//! (see `docs/case-format.md` and [`crate::monitors`]).

use crate::math::{Coords, Real};
use serde::{Deserialize, Serialize};

/// Every default of the monitors, in one place.
pub mod defaults {
    use super::*;

    /// The mass fraction of a phase left beyond its front (and before its rear) when the
    /// slick's extent is measured.
    pub const FRONT_QUANTILE: Real = 0.01;
}

/// What a monitor measures.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum MonitorKind {
    /// A vertical line x = `x`: the fraction of each phase's mass beyond it (x > X) and the
    /// mass flux across it.
    Line,
    /// A zone (`points`, or `min` and `max`): the fraction of each phase's mass inside.
    Zone,
    /// Each phase's slick: the share of its mass at the free surface (not covered by
    /// another phase) and the leading and trailing edges.
    Slick,
    /// The wavelength-λ part of each phase's layer thickness inside a box (`min`, `max`,
    /// `wavelength`): the amplitude and phase of a growing interface wave.
    Mode,
}

impl MonitorKind {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            MonitorKind::Line => "line",
            MonitorKind::Zone => "zone",
            MonitorKind::Slick => "slick",
            MonitorKind::Mode => "mode",
        }
    }
}

/// One monitor. Which keys are needed depends on `kind`; the others must be absent.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MonitorSpec {
    /// Name (letters, digits, `_`, `-`): the prefix of a zone's columns.
    pub name: String,
    /// What it measures.
    pub kind: MonitorKind,
    /// The phases it reports (default: every phase).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phases: Option<Vec<String>>,
    /// Line: x of the line (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x: Option<Real>,
    /// Zone: polygon vertices (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<Coords>>,
    /// Mode: the wavelength (m); the box's width must hold a whole number of them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wavelength: Option<Real>,
    /// Zone or mode: lower corner of a rectangle (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<Coords>,
    /// Zone or mode: upper corner of a rectangle (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<Coords>,
    /// Slick: the mass fraction left beyond the front (default 0.01).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quantile: Option<Real>,
    /// Line or zone: the name of a body it moves with (translated by the displacement of
    /// the body's reference point since it was built), e.g. a drifting boom.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub follow: Option<String>,
}
