//! Particle states for post-processing: the per-particle fields that a run writes, read back
//! from a `.vtu` snapshot ([`read_vtu`]) or taken from the core's [`Particles`]
//! ([`ParticleState::from_particles`], e.g. of a checkpoint).

use oilsph_core::particles::{Kind, Particles};
use std::path::{Path, PathBuf};
use vtkio::model::{Attribute, DataSet, IOBuffer, Piece, Vtk};

/// The particles of one instant, one array per quantity (SI units), 2D.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParticleState {
    /// Simulated time (s), where known (0 when read from a file without it).
    pub time: f64,
    /// Positions (m).
    pub pos: Vec<[f64; 2]>,
    /// Velocities (m/s).
    pub vel: Vec<[f64; 2]>,
    /// Densities (kg/m³).
    pub rho: Vec<f64>,
    /// Pressures (Pa).
    pub press: Vec<f64>,
    /// Phase indices (into the case's phase list).
    pub phase: Vec<u8>,
    /// Kinds (`Kind as u8`: 0 fluid, 1 boundary).
    pub kind: Vec<u8>,
    /// Body index of every particle, -1 for fluid (0 for every boundary particle of a
    /// snapshot written without bodies).
    pub body: Vec<i32>,
}

impl ParticleState {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there is no particle.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// True when particle `i` is a fluid particle.
    pub fn is_fluid(&self, i: usize) -> bool {
        self.kind[i] == Kind::Fluid as u8
    }

    /// The state of `p` at time `time`.
    pub fn from_particles(p: &Particles, time: f64) -> Self {
        Self {
            time,
            pos: p.pos.iter().map(|r| [r.x, r.y]).collect(),
            vel: p.vel.iter().map(|v| [v.x, v.y]).collect(),
            rho: p.rho.clone(),
            press: p.press.clone(),
            phase: p.phase.clone(),
            kind: p.kind.iter().map(|&k| k as u8).collect(),
            body: p.body.iter().map(|&b| body_index(b)).collect(),
        }
    }
}

/// A particle's body index as written to snapshots: the index, or -1 for fluid.
pub fn body_index(b: u16) -> i32 {
    if b == oilsph_core::particles::NO_BODY {
        -1
    } else {
        b as i32
    }
}

/// A snapshot that cannot be read.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct StateError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong.
    pub message: String,
}

/// Reads a snapshot written by [`crate::output::write_state`] (points, `velocity`, `density`, `pressure`,
/// `phase`, `kind`); `time` is stored in the result.
pub fn read_vtu(path: &Path, time: f64) -> Result<ParticleState, StateError> {
    let err = |message: String| StateError {
        path: path.to_path_buf(),
        message,
    };
    let vtk = Vtk::import(path).map_err(|e| err(format!("not a readable VTU file: {e}")))?;
    let piece = match vtk.data {
        DataSet::UnstructuredGrid { pieces, .. } if pieces.len() == 1 => {
            match pieces.into_iter().next() {
                Some(Piece::Inline(p)) => *p,
                _ => return Err(err("expected one inline piece".into())),
            }
        }
        _ => return Err(err("expected an unstructured grid of one piece".into())),
    };
    let n = piece.num_points();
    let xyz = to_f64(piece.points).ok_or_else(|| err("points are not floating point".into()))?;
    if xyz.len() != 3 * n {
        return Err(err(format!("{} coordinates for {n} points", xyz.len())));
    }
    let array = |name: &str| -> Result<IOBuffer, StateError> {
        piece
            .data
            .point
            .iter()
            .find_map(|a| match a {
                Attribute::DataArray(d) if d.name == name => Some(d.data.clone()),
                _ => None,
            })
            .ok_or_else(|| err(format!("no point field `{name}`")))
    };
    let floats = |name: &str, comps: usize| -> Result<Vec<f64>, StateError> {
        let v = to_f64(array(name)?).ok_or_else(|| err(format!("`{name}` is not numeric")))?;
        if v.len() != comps * n {
            return Err(err(format!(
                "`{name}` has {} values, expected {}",
                v.len(),
                comps * n
            )));
        }
        Ok(v)
    };
    let bytes = |name: &str| -> Result<Vec<u8>, StateError> {
        match array(name)? {
            IOBuffer::U8(v) if v.len() == n => Ok(v),
            _ => Err(err(format!("`{name}` is not one byte per point"))),
        }
    };
    let vel = floats("velocity", 3)?;
    let kind = bytes("kind")?;
    let body = match array("body") {
        Ok(IOBuffer::I32(v)) if v.len() == n => v,
        _ => kind.iter().map(|&k| if k == 0 { -1 } else { 0 }).collect(),
    };
    Ok(ParticleState {
        time,
        pos: xyz.chunks_exact(3).map(|c| [c[0], c[1]]).collect(),
        vel: vel.chunks_exact(3).map(|c| [c[0], c[1]]).collect(),
        rho: floats("density", 1)?,
        press: floats("pressure", 1)?,
        phase: bytes("phase")?,
        kind,
        body,
    })
}

fn to_f64(b: IOBuffer) -> Option<Vec<f64>> {
    match b {
        IOBuffer::F64(v) => Some(v),
        IOBuffer::F32(v) => Some(v.into_iter().map(f64::from).collect()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::write_state;
    use oilsph_core::math::Vector;
    use oilsph_core::particles::NewParticle;

    #[test]
    fn vtu_round_trip_through_the_run_writer() {
        let toml = r#"
            [domain]
            min = [-0.1, -0.1]
            max = [0.5, 0.5]
            [resolution]
            dx = 0.05
            [[phases]]
            name = "water"
            rho0 = 1000.0
            c0 = 10.0
            [[fluid]]
            shape = "rectangle"
            phase = "water"
            min = [0.0, 0.0]
            max = [0.2, 0.1]
            [time]
            end = 0.01
        "#;
        let case = crate::case_file::parse(toml, Path::new("t.toml"), &[]).unwrap();
        let mut sim = case.simulation().unwrap();
        sim.particles.vel[1] = Vector::new(0.5, -0.25);
        sim.particles.push(NewParticle {
            pos: Vector::new(0.3, 0.3),
            vel: Vector::ZERO,
            rho: 1000.0,
            mass: 1.0,
            phase: 0,
            kind: Kind::Boundary,
            body: 1,
        });
        let dir = std::env::temp_dir().join(format!("oilsph-state-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s.vtu");
        write_state(&path, &sim).unwrap();
        let read = read_vtu(&path, 0.0).unwrap();
        assert_eq!(read, ParticleState::from_particles(&sim.particles, 0.0));
        assert_eq!(read.len(), 9);
        assert!(read.is_fluid(0));
        assert!(!read.is_fluid(8));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn unreadable_file_names_the_path() {
        let e = read_vtu(Path::new("/nonexistent/x.vtu"), 0.0).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/x.vtu"), "{e}");
    }
}
