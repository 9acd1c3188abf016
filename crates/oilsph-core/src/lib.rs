//! # oilsph-core
//!
//! The physics of oilsph, a weakly compressible SPH solver for oil and water: kernels,
//! equations of state, the fused rate stage, time integrators, neighbour search, case
//! setup and diagnostics. It knows nothing of files, command lines or plots; see the
//! `oilsph-io` crate for those.
//!
//! Units are SI throughout. The method follows Rostami Hosseinkhani et al. (2018), restated
//! in `shared/reference/paper.md`, with the references cited in each module.

#![warn(missing_docs)]
// Struct-of-arrays code indexes several arrays by the same particle index.
#![allow(clippy::needless_range_loop)]

pub mod bodies;
pub mod case;
pub mod diagnostics;
pub mod eos;
pub mod flume;
pub mod geometry;
pub mod integrate;
pub mod kernel;
pub mod math;
pub mod monitors;
pub mod neighbours;
pub mod particles;
pub mod physics;
pub mod setup;
pub mod simulation;
pub mod timestep;
pub mod waves;

pub use case::{Case, CaseError, CaseSpec};
pub use simulation::{Instability, Simulation};
