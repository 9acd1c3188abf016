//! The numerical-wave-flume parts of a case: a piston wavemaker driving one wall, damping
//! zones and free-surface gauges (see `docs/case-format.md`, sections `[wavemaker]`,
//! `[[damping]]` and `[gauges]`). Their defaults are in [`defaults`]; validation and the
//! models themselves are in [`crate::flume`].

use crate::math::{Coords, Real};
use serde::{Deserialize, Serialize};

/// Every default of the flume sections, in one place.
pub mod defaults {
    use super::*;

    /// Ramp duration of periodic waves (regular, cnoidal, stream_function), in wave periods.
    pub const RAMP_PERIODS: Real = 2.0;
    /// Direction of the piston motion: +x, into a flume that lies to the right of the paddle.
    pub const DIRECTION: Coords = [1.0, 0.0];
    /// Strength β (1/s) of a damping zone: at full strength a velocity decays as e^(−βt).
    /// As DualSPHysics' `redumax`.
    pub const DAMPING_STRENGTH: Real = 10.0;
    /// Vertical sampling step of a gauge, as a fraction of dx.
    pub const GAUGE_STEP: Real = 0.25;
    /// The kernel-summed fluid fraction that defines the free surface.
    pub const SURFACE_FRACTION: Real = 0.5;

    pub(super) fn direction() -> Coords {
        DIRECTION
    }
    pub(super) fn damping_strength() -> Real {
        DAMPING_STRENGTH
    }
}

/// Which motion the piston follows.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WaveKind {
    /// Linear (Airy) wave: X = (S/2) sin σt, S from Biesel's transfer function or given.
    Regular,
    /// First-order cnoidal wave by Goring's method (periodic, mean drift removed).
    Cnoidal,
    /// Fully nonlinear steady wave (Fourier stream-function method) by Goring's method.
    StreamFunction,
    /// Solitary wave by Goring's method (one stroke).
    Solitary,
    /// A table of (t, x) samples, interpolated by a cubic Hermite spline.
    Table,
}

impl WaveKind {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            WaveKind::Regular => "regular",
            WaveKind::Cnoidal => "cnoidal",
            WaveKind::StreamFunction => "stream_function",
            WaveKind::Solitary => "solitary",
            WaveKind::Table => "table",
        }
    }
}

/// How a motion table is interpolated.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TableInterpolationSpec {
    /// Slopes from local parabolas: C¹, exact for quadratics.
    #[default]
    Parabolic,
    /// Monotone (Fritsch–Carlson, as PCHIP): no overshoot between samples.
    Monotone,
}

/// A piston wavemaker: one wall of the case moves as a rigid body along `direction`,
/// position = initial position + X(t − start) · direction.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WavemakerSpec {
    /// Index (from 0) of the wall in `[[walls]]` that is the paddle.
    pub wall: usize,
    /// The motion.
    pub wave: WaveKind,
    /// Wave height H (m): regular (unless `stroke`), cnoidal, stream_function, solitary.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<Real>,
    /// Wave period T (s): regular, cnoidal, stream_function.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<Real>,
    /// Still-water depth d at the paddle (m): regular with `height`, cnoidal, stream_function,
    /// solitary.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<Real>,
    /// Regular: phase φ (degrees) of the motion X = (S/2) sin(σt + φ), which the ramp
    /// brings in smoothly (a phase without a ramp makes the paddle jump at the start).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phase: Option<Real>,
    /// Regular with `height`: the order of the generation, 1 (linear, Biesel's stroke; the
    /// default) or 2 (Madsen's second-order correction, which keeps a steep wave free of a
    /// spurious free second harmonic).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub order: Option<u32>,
    /// Full stroke S (m) of a regular motion, instead of `height`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stroke: Option<Real>,
    /// Table: file of (t, x) rows, relative to the case file (read by `oilsph-io`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<String>,
    /// Table: the (t, x) samples (s, m), inline or as read from `table`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<Vec<[Real; 2]>>,
    /// Table: interpolation between the samples.
    #[serde(default)]
    pub interpolation: TableInterpolationSpec,
    /// Start-up ramp duration (s); default 2 periods for the periodic waves, none otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp: Option<Real>,
    /// Time (s) at which the motion (and its ramp) starts; the paddle rests before.
    #[serde(default)]
    pub start: Real,
    /// Direction of the motion (normalised); default +x.
    #[serde(default = "defaults::direction")]
    pub direction: Coords,
}

/// A damping zone: fluid velocities relaxed towards zero after every step,
/// v ← v · max(0, 1 − β Δt s(x)), s rising smoothly from 0 at `from` to 1 at `to` and
/// staying 1 beyond `to`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DampingSpec {
    /// x (m) where the damping begins (s = 0).
    pub from: Real,
    /// x (m) where the damping reaches full strength (s = 1); it stays full beyond. May be
    /// below `from` for a zone at the left end.
    pub to: Real,
    /// Strength β (1/s) at full damping.
    #[serde(default = "defaults::damping_strength")]
    pub strength: Real,
}

/// Evenly spaced gauges from `from` to `to` (both included).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GaugeLineSpec {
    /// x of the first gauge (m).
    pub from: Real,
    /// x of the last gauge (m).
    pub to: Real,
    /// Number of gauges (≥ 1; 1 puts a single gauge at `from`).
    pub count: u32,
}

/// Free-surface gauges: η(t) at fixed x, written to `gauges.csv`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GaugesSpec {
    /// Gauge positions x (m).
    #[serde(default)]
    pub x: Vec<Real>,
    /// A line of evenly spaced gauges, after those of `x`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line: Option<GaugeLineSpec>,
    /// Height y (m) of the still-water level; η = surface − still_level. Default: the top
    /// of the fluid at t = 0 (highest fluid particle + dx/2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub still_level: Option<Real>,
    /// Sampling interval (s); default `output.diagnostics_interval`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interval: Option<Real>,
}

impl GaugesSpec {
    /// All gauge positions in order: `x`, then the line.
    pub fn positions(&self) -> Vec<Real> {
        let mut v = self.x.clone();
        if let Some(l) = &self.line {
            let n = l.count as usize;
            for k in 0..n {
                let f = if n > 1 {
                    k as Real / (n - 1) as Real
                } else {
                    0.0
                };
                v.push(l.from + (l.to - l.from) * f);
            }
        }
        v
    }
}
