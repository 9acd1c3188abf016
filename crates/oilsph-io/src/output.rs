//! The output folder of a run: VTK snapshots with their `.pvd` series, `diagnostics.csv`,
//! `monitors.csv`, `gauges.csv` and checkpoints, all written atomically.
//!
//! `diagnostics.csv` columns: `t` (s), `dt` (s), `kinetic_energy` (J/m in 2D), then for
//! every phase P: `P_mass` (kg/m), `P_xc`, `P_yc` (centre of mass, m), `P_u`, `P_v`
//! (mass-weighted mean velocity, m/s), `P_ymin`, `P_ymax` (lowest and highest particle, m),
//! `P_count`, `P_area` (m²) and `P_circularity` (-) from the colour contour (NaN for the
//! first phase and in single-phase runs; see `oilsph_core::diagnostics`); then for every
//! body B (walls, the paddle, solids): `B_fx`, `B_fy` (the fluid's force on it, N/m) and
//! `B_mz` (its moment about the body's reference point, N·m/m; see `oilsph_core::bodies`),
//! and for a free body `B_x`, `B_y` (its centre of mass, m), `B_theta` (its angle from the
//! pose it was built in, degrees, counter-clockwise), `B_u`, `B_v` (m/s) and `B_omega`
//! (degrees/s); then for every mooring line L: `L_tension_fairlead`, `L_tension_anchor`
//! (N/m); then for every joint J: `J_angle` (the second body's angle less the first's,
//! degrees), `J_fx`, `J_fy` (the hinge's force on the second body, N/m), `J_moment` (its
//! spring and damper's moment on the second body, N·m/m) and `J_gap` (how far apart the
//! hinge's points on the two bodies have drifted, m).
//! `monitors.csv` (cases with `[[monitors]]`): `t`, then the columns of
//! `oilsph_core::monitors`. `gauges.csv` (wave flumes): see [`crate::gauges`].

use crate::atomic::write_atomic;
use crate::pvd::{PvdError, PvdSeries};
use crate::vtk::{write_vtu, FieldData, PointField, VtkError};
use oilsph_core::diagnostics;
use oilsph_core::math::to_xyz;
use oilsph_core::simulation::Checkpoint;
use oilsph_core::Simulation;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// An output that failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// File system error.
    #[error("{path}: {error}")]
    Io {
        /// File.
        path: PathBuf,
        /// Cause.
        error: std::io::Error,
    },
    /// VTK writer error.
    #[error(transparent)]
    Vtk(#[from] VtkError),
    /// PVD error.
    #[error(transparent)]
    Pvd(#[from] PvdError),
    /// A checkpoint that cannot be used.
    #[error("{path}: {message}")]
    Checkpoint {
        /// File.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |error| OutputError::Io {
        path: path.to_path_buf(),
        error,
    }
}

/// File name of the snapshot series.
pub const SERIES_FILE: &str = "snapshots.pvd";
/// File name of the series of the bodies' outlines and mooring lines.
pub const BODIES_SERIES_FILE: &str = "bodies.pvd";

/// True for a run whose snapshots get a bodies file: one with solid bodies or moorings.
fn draws_bodies(sim: &Simulation) -> bool {
    !sim.bodies().moorings.is_empty()
        || sim
            .bodies()
            .list
            .iter()
            .any(|b| b.kind == oilsph_core::bodies::BodyKind::Solid)
}
/// File name of the diagnostics table.
pub const DIAGNOSTICS_FILE: &str = "diagnostics.csv";
/// File name of the monitors table.
pub const MONITORS_FILE: &str = "monitors.csv";
/// File name of the checkpoint.
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";

/// A CSV table kept in memory, one row per time, rewritten whole on every flush.
#[derive(Debug)]
struct Table {
    file: &'static str,
    header: String,
    rows: Vec<String>,
}

impl Table {
    fn new(file: &'static str, header: String) -> Self {
        Self {
            file,
            header,
            rows: Vec::new(),
        }
    }

    /// The table with the rows of the file in `dir` up to time `t` (s), if it has the same
    /// columns.
    fn resumed(file: &'static str, header: String, dir: &Path, t: f64) -> Self {
        let mut table = Self::new(file, header);
        if let Ok(text) = std::fs::read_to_string(dir.join(file)) {
            let mut lines = text.lines();
            if lines.next() == Some(table.header.as_str()) {
                for line in lines {
                    if let Some(tt) = line.split(',').next().and_then(|s| s.parse::<f64>().ok()) {
                        if tt <= t {
                            table.rows.push(line.to_string());
                        }
                    }
                }
            }
        }
        table
    }

    fn push(&mut self, t: f64, values: impl IntoIterator<Item = f64>) {
        let mut row = format!("{t}");
        for v in values {
            row.push_str(&format!(",{v}"));
        }
        self.rows.push(row);
    }

    fn write(&self, dir: &Path) -> Result<(), OutputError> {
        let mut text = self.header.clone();
        text.push('\n');
        for r in &self.rows {
            text.push_str(r);
            text.push('\n');
        }
        let path = dir.join(self.file);
        write_atomic(&path, text.as_bytes()).map_err(io_err(&path))
    }
}

fn header(columns: impl IntoIterator<Item = String>) -> String {
    let mut h = String::from("t");
    for c in columns {
        h.push(',');
        h.push_str(&c);
    }
    h
}

/// The columns of `diagnostics.csv` after `t` for the phases and bodies of `sim`.
pub fn diagnostics_columns(sim: &Simulation) -> Vec<String> {
    let mut cols = vec!["dt".to_string(), "kinetic_energy".to_string()];
    for p in &sim.params().phases {
        for c in [
            "mass",
            "xc",
            "yc",
            "u",
            "v",
            "ymin",
            "ymax",
            "count",
            "area",
            "circularity",
        ] {
            cols.push(format!("{}_{c}", p.name));
        }
    }
    for b in &sim.bodies().list {
        for c in ["fx", "fy", "mz"] {
            cols.push(format!("{}_{c}", b.name));
        }
        if b.motion.is_free() {
            for c in ["x", "y", "theta", "u", "v", "omega"] {
                cols.push(format!("{}_{c}", b.name));
            }
        }
    }
    for m in &sim.bodies().moorings {
        for c in ["tension_fairlead", "tension_anchor"] {
            cols.push(format!("{}_{c}", m.name));
        }
    }
    for j in &sim.bodies().joints {
        for c in ["angle", "fx", "fy", "moment", "gap"] {
            cols.push(format!("{}_{c}", j.name));
        }
    }
    cols
}

/// The writer of one run's output folder.
#[derive(Debug)]
pub struct RunOutput {
    dir: PathBuf,
    vtk: bool,
    series: PvdSeries,
    /// The bodies' outlines and lines beside each snapshot, in runs with solid bodies or
    /// moorings.
    bodies: Option<PvdSeries>,
    snapshots: usize,
    diagnostics: Table,
    monitors: Option<Table>,
    gauges: Option<Table>,
}

impl RunOutput {
    /// Creates (or empties the series of) the output folder `dir` for `sim`'s case.
    pub fn create(dir: &Path, sim: &Simulation) -> Result<Self, OutputError> {
        std::fs::create_dir_all(dir).map_err(io_err(dir))?;
        let (d, m, g) = Self::headers(sim);
        Ok(Self {
            dir: dir.to_path_buf(),
            vtk: sim.case.output.vtk,
            series: PvdSeries::new(),
            bodies: draws_bodies(sim).then(PvdSeries::new),
            snapshots: 0,
            diagnostics: Table::new(DIAGNOSTICS_FILE, d),
            monitors: m.map(|h| Table::new(MONITORS_FILE, h)),
            gauges: g.map(|h| Table::new(crate::gauges::GAUGES_FILE, h)),
        })
    }

    fn headers(sim: &Simulation) -> (String, Option<String>, Option<String>) {
        let phases: Vec<String> = sim.params().phases.iter().map(|p| p.name.clone()).collect();
        let monitors = (!sim.case.monitors.is_empty())
            .then(|| header(oilsph_core::monitors::columns(&sim.case.monitors, &phases)));
        let gauges = sim.gauges().map(|g| crate::gauges::header(&g.names));
        (header(diagnostics_columns(sim)), monitors, gauges)
    }

    /// Re-opens an output folder to resume `sim` at its time: keeps the snapshots and the
    /// table rows up to that time (of tables with the same columns), drops later ones.
    pub fn resume(dir: &Path, sim: &Simulation) -> Result<Self, OutputError> {
        let t = sim.time();
        let mut out = Self::create(dir, sim)?;
        let pvd = dir.join(SERIES_FILE);
        if pvd.exists() {
            out.series = PvdSeries::read(&pvd)?;
            out.series.truncate_after(t);
            out.snapshots = out.series.len();
        }
        let bodies = dir.join(BODIES_SERIES_FILE);
        if let (Some(series), true) = (&mut out.bodies, bodies.exists()) {
            *series = PvdSeries::read(&bodies)?;
            series.truncate_after(t);
        }
        let (d, m, g) = Self::headers(sim);
        out.diagnostics = Table::resumed(DIAGNOSTICS_FILE, d, dir, t);
        out.monitors = m.map(|h| Table::resumed(MONITORS_FILE, h, dir, t));
        out.gauges = g.map(|h| Table::resumed(crate::gauges::GAUGES_FILE, h, dir, t));
        Ok(out)
    }

    /// The output folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Snapshots written so far.
    pub fn snapshot_count(&self) -> usize {
        self.snapshots
    }

    /// Appends one row of diagnostics for the current state, the bodies' loads included
    /// (kept in memory; written by [`RunOutput::flush`] and every snapshot).
    pub fn diagnostics(&mut self, sim: &mut Simulation) {
        let n_phases = sim.params().phases.len();
        let mut d = diagnostics::compute(&sim.particles, n_phases);
        let prm = sim.params();
        diagnostics::add_shapes(&mut d, &sim.particles, prm.h, prm.dx);
        let dt = sim.last_step().map(|s| s.dt).unwrap_or(0.0);
        let mut values = vec![dt, d.kinetic_energy];
        for s in &d.phases {
            values.extend([
                s.mass,
                s.centre.x,
                s.centre.y,
                s.velocity.x,
                s.velocity.y,
                s.ymin,
                s.ymax,
                s.count as f64,
                s.area,
                s.circularity,
            ]);
        }
        if !sim.bodies().is_empty() {
            let bodies = sim.compute_loads();
            for b in &bodies.list {
                values.extend([b.load.force.x, b.load.force.y, b.load.moment]);
                if b.motion.is_free() {
                    let s = &b.state;
                    values.extend([
                        s.position.x,
                        s.position.y,
                        s.angle.to_degrees(),
                        s.velocity.x,
                        s.velocity.y,
                        s.omega.to_degrees(),
                    ]);
                }
            }
            for m in &bodies.moorings {
                values.extend([m.tension.0, m.tension.1]);
            }
            for j in &bodies.joints {
                values.extend([j.angle.to_degrees(), j.force.x, j.force.y, j.moment, j.gap]);
            }
        }
        self.diagnostics.push(sim.time(), values);
    }

    /// Appends one row of monitors for the current state, if the case has monitors.
    pub fn monitors(&mut self, sim: &Simulation) {
        if let Some(t) = &mut self.monitors {
            t.push(sim.time(), sim.monitor_values());
        }
    }

    /// Appends one row of gauge elevations for the current state, if the case has gauges.
    pub fn gauges(&mut self, sim: &Simulation) {
        if let Some(t) = &mut self.gauges {
            t.push(sim.time(), sim.gauge_elevations());
        }
    }

    /// Writes a snapshot of the current state into the series, then flushes the tables.
    pub fn snapshot(&mut self, sim: &Simulation) -> Result<(), OutputError> {
        if self.vtk {
            let name = format!("snap_{:05}.vtu", self.snapshots);
            write_state(&self.dir.join(&name), sim)?;
            self.series.push(sim.time(), name);
            self.series.write(&self.dir.join(SERIES_FILE))?;
            if let Some(series) = &mut self.bodies {
                let name = format!("bodies_{:05}.vtu", self.snapshots);
                let lines = crate::outlines::polylines(sim.bodies(), sim.time());
                crate::outlines::write(&self.dir.join(&name), &lines)?;
                series.push(sim.time(), name);
                series.write(&self.dir.join(BODIES_SERIES_FILE))?;
            }
        }
        self.snapshots += 1;
        self.flush()
    }

    /// Writes the state outside the series as `name` (e.g. the last state of a failed run).
    pub fn extra_snapshot(&self, sim: &Simulation, name: &str) -> Result<PathBuf, OutputError> {
        let path = self.dir.join(name);
        write_state(&path, sim)?;
        Ok(path)
    }

    /// Rewrites `diagnostics.csv`, `monitors.csv` and `gauges.csv` atomically.
    pub fn flush(&self) -> Result<(), OutputError> {
        self.diagnostics.write(&self.dir)?;
        for t in self.monitors.iter().chain(&self.gauges) {
            t.write(&self.dir)?;
        }
        Ok(())
    }

    /// Writes a checkpoint for `case_json` (the resolved case, to check on resume).
    pub fn checkpoint(&self, sim: &Simulation, case_json: &str) -> Result<(), OutputError> {
        let file = CheckpointFile {
            format: CHECKPOINT_FORMAT,
            case_json: case_json.to_string(),
            checkpoint: sim.checkpoint(),
        };
        let path = self.dir.join(CHECKPOINT_FILE);
        let bytes = bincode::serialize(&file).map_err(|e| OutputError::Checkpoint {
            path: path.clone(),
            message: e.to_string(),
        })?;
        write_atomic(&path, &bytes).map_err(io_err(&path))
    }
}

/// Raised whenever [`Checkpoint`] changes (4: the removed fluid particles).
const CHECKPOINT_FORMAT: u32 = 4;

#[derive(Serialize, Deserialize)]
struct CheckpointFile {
    format: u32,
    case_json: String,
    checkpoint: Checkpoint,
}

/// Reads the checkpoint in `dir`, checking that it was written for `case_json`.
pub fn read_checkpoint(dir: &Path, case_json: &str) -> Result<Checkpoint, OutputError> {
    let path = dir.join(CHECKPOINT_FILE);
    if !path.exists() {
        return Err(OutputError::Checkpoint {
            message: format!(
                "there is no checkpoint to resume from in {} (a run writes one at every snapshot and when interrupted); fix: run without --resume, or give the --out folder of the interrupted run",
                dir.display()
            ),
            path,
        });
    }
    let bytes = std::fs::read(&path).map_err(io_err(&path))?;
    // The format comes first, so that a checkpoint of another version is named as such
    // rather than as unreadable.
    let unreadable = |e: bincode::Error| OutputError::Checkpoint {
        path: path.clone(),
        message: format!("not a readable oilsph checkpoint ({e}); start without --resume"),
    };
    let format: u32 = bincode::deserialize(&bytes).map_err(unreadable)?;
    if format != CHECKPOINT_FORMAT {
        return Err(OutputError::Checkpoint {
            path,
            message: format!(
                "checkpoint format {format} is not {CHECKPOINT_FORMAT}: it was written by another version of oilsph; start without --resume"
            ),
        });
    }
    let file: CheckpointFile = bincode::deserialize(&bytes).map_err(unreadable)?;
    if file.case_json != case_json {
        return Err(OutputError::Checkpoint {
            path,
            message: "the checkpoint was written for a different case or different overrides; \
                      run with the same case and options, or start without --resume"
                .into(),
        });
    }
    Ok(file.checkpoint)
}

/// Writes the particles of `sim` as a `.vtu` file: velocity, density, pressure, phase,
/// kind (0 fluid, 1 boundary), body (its index, -1 for fluid) and id per particle.
pub fn write_state(path: &Path, sim: &Simulation) -> Result<(), OutputError> {
    let p = &sim.particles;
    let points: Vec<[f64; 3]> = p.pos.iter().map(|&r| to_xyz(r)).collect();
    let vel: Vec<[f64; 3]> = p.vel.iter().map(|&v| to_xyz(v)).collect();
    let kind: Vec<u8> = p.kind.iter().map(|&k| k as u8).collect();
    let body: Vec<i32> = p
        .body
        .iter()
        .map(|&b| crate::state::body_index(b))
        .collect();
    let fields = [
        PointField::new("velocity", FieldData::vec3_f64(&vel)),
        PointField::new("density", FieldData::scalar_f64(&p.rho)),
        PointField::new("pressure", FieldData::scalar_f64(&p.press)),
        PointField::new("phase", FieldData::U8(&p.phase)),
        PointField::new("kind", FieldData::U8(&kind)),
        PointField::new("body", FieldData::I32(&body)),
        PointField::new("id", FieldData::U32(&p.id)),
    ];
    write_vtu(path, &points, &fields)?;
    Ok(())
}
