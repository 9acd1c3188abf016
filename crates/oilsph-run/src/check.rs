//! What `oilsph check` reports about a case: counts, memory, phases, bodies, the time step
//! and a run time measured over a few real steps. The command-line program prints it; the
//! Python package returns it as a dict.

use oilsph_core::case::footprint::human_bytes;
use oilsph_core::particles::Kind;
use oilsph_core::physics::BoundaryModel;
use oilsph_io::case_file::LoadedCase;
use serde::Serialize;
use std::time::Instant;

/// A body of the case.
#[derive(Clone, Debug, Serialize)]
pub struct BodyReport {
    /// Name.
    pub name: String,
    /// Boundary particles.
    pub particles: usize,
    /// Its motion (`fixed`, `paddle`, ...).
    pub motion: String,
    /// Walls that let the fluid slip.
    pub free_slip: bool,
    /// How its particles get their pressure (`dynamic` or `adami`).
    pub boundary: BoundaryModel,
}

/// A phase of the case.
#[derive(Clone, Debug, Serialize)]
pub struct PhaseReport {
    /// Name.
    pub name: String,
    /// Fluid particles.
    pub particles: usize,
    /// Reference density (kg/m³).
    pub rho0: f64,
    /// Speed of sound (m/s).
    pub c0: f64,
    /// Tait's B (Pa).
    pub b: f64,
    /// Tait's exponent.
    pub gamma: f64,
    /// Dynamic viscosity (Pa s).
    pub mu: f64,
}

/// The report of [`check`].
#[derive(Clone, Debug, Serialize)]
pub struct CheckReport {
    /// Case name.
    pub case: String,
    /// Case file.
    pub file: String,
    /// Warnings of the set-up.
    pub warnings: Vec<String>,
    /// Particles in all.
    pub particles: usize,
    /// Fluid particles.
    pub fluid: usize,
    /// Boundary particles.
    pub boundary: usize,
    /// Estimated memory of the run (bytes).
    pub memory_estimate_bytes: u64,
    /// The estimate in words.
    pub memory_summary: String,
    /// Memory available to the run (bytes) and where that figure comes from, if known.
    pub memory_available: Option<(u64, String)>,
    /// Bodies.
    pub bodies: Vec<BodyReport>,
    /// Phases.
    pub phases: Vec<PhaseReport>,
    /// Particle spacing (m).
    pub dx: f64,
    /// Smoothing length (m).
    pub h: f64,
    /// Time integrator.
    pub integrator: String,
    /// Lines of the set-up's summary (waves, bodies, monitors).
    pub summary: Vec<String>,
    /// Estimated time step (s).
    pub dt: f64,
    /// End time (s).
    pub end: f64,
    /// Estimated steps to the end.
    pub steps: f64,
    /// Trial steps taken.
    pub probe_steps: usize,
    /// Whether the trial steps stayed stable.
    pub stable: bool,
    /// Particle-steps per second over the trial steps.
    pub particle_steps_per_second: f64,
    /// Estimated run time (s) with the threads of this run.
    pub estimated_run_seconds: f64,
    /// Threads.
    pub threads: usize,
}

/// A case that loads but cannot run.
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    /// The case file is wrong (the file, key and fix).
    #[error(transparent)]
    Case(#[from] oilsph_io::case_file::CaseFileError),
    /// The time step is unusable.
    #[error("{file}: the time step would be {dt:e} s ({steps} steps to t = {end} s), which no run can take; fix: check c0, rho0, time.cfl and time.dt_fixed")]
    TimeStep {
        /// Case file.
        file: String,
        /// Time step (s).
        dt: f64,
        /// Steps.
        steps: f64,
        /// End time (s).
        end: f64,
    },
}

/// Validates `case`, sets it up and takes `probe` real steps to estimate the run time.
pub fn check(case: &LoadedCase, probe: usize) -> Result<CheckReport, CheckError> {
    let mut sim = case.simulation()?;
    let params = sim.params().clone();
    let kinds = sim.particles.count_kinds();
    let footprint = sim.case.footprint();
    let phases = params
        .phases
        .iter()
        .enumerate()
        .map(|(k, ph)| PhaseReport {
            name: ph.name.clone(),
            particles: sim
                .particles
                .phase
                .iter()
                .zip(sim.particles.kind.iter())
                .filter(|(&q, &kd)| q as usize == k && kd == Kind::Fluid)
                .count(),
            rho0: ph.eos.rho0,
            c0: ph.c0,
            b: ph.eos.b,
            gamma: ph.eos.gamma,
            mu: ph.mu,
        })
        .collect();
    let bodies = sim
        .bodies()
        .list
        .iter()
        .enumerate()
        .map(|(k, b)| BodyReport {
            name: b.name.clone(),
            particles: b.particles,
            motion: b.motion.name().to_string(),
            free_slip: b.free_slip,
            boundary: sim.params().boundary_at(k as u16),
        })
        .collect();
    let dt = sim.estimate_dt();
    let end = sim.case.time.end;
    let steps = (end / dt).ceil();
    if !(dt.is_finite() && dt > 0.0 && steps.is_finite() && steps <= 1e11) {
        return Err(CheckError::TimeStep {
            file: case.path.display().to_string(),
            dt,
            steps,
            end,
        });
    }
    let n = sim.particles.len();
    let t0 = Instant::now();
    let mut stable = true;
    for _ in 0..probe {
        if sim.step().is_err() {
            stable = false;
            break;
        }
    }
    let per_step = t0.elapsed().as_secs_f64() / probe.max(1) as f64;
    Ok(CheckReport {
        case: case.name.clone(),
        file: case.path.display().to_string(),
        warnings: sim.warnings.clone(),
        particles: n,
        fluid: kinds[Kind::Fluid as usize],
        boundary: kinds[Kind::Boundary as usize],
        memory_estimate_bytes: footprint.bytes(),
        memory_summary: footprint.summary(),
        memory_available: oilsph_io::memory::available()
            .ok()
            .flatten()
            .map(|(b, source)| (b, source.words().to_string())),
        bodies,
        phases,
        dx: params.dx,
        h: params.h,
        integrator: format!("{:?}", case.spec.time.integrator),
        summary: sim.summary.clone(),
        dt,
        end,
        steps,
        probe_steps: probe,
        stable,
        particle_steps_per_second: n as f64 / per_step.max(1e-12),
        estimated_run_seconds: per_step * steps,
        threads: rayon::current_num_threads(),
    })
}

impl CheckReport {
    /// The report as `oilsph check` prints it.
    pub fn lines(&self) -> Vec<String> {
        let mut l: Vec<String> = self
            .warnings
            .iter()
            .map(|w| format!("warning: {w}"))
            .collect();
        l.push(format!("case {} ({}): valid", self.case, self.file));
        l.push(format!(
            "particles: {} total; fluid {}, boundary {}",
            self.particles, self.fluid, self.boundary
        ));
        let free = self
            .memory_available
            .as_ref()
            .map(|(b, s)| format!("; {} {s}", human_bytes(*b)))
            .unwrap_or_default();
        l.push(format!("{}{free}", self.memory_summary));
        for b in &self.bodies {
            l.push(format!(
                "body {}: {} particles, {}{}, {} boundary",
                b.name,
                b.particles,
                b.motion,
                if b.free_slip { ", free-slip" } else { "" },
                b.boundary.name()
            ));
        }
        for ph in &self.phases {
            l.push(format!(
                "phase {}: {} fluid particles, rho0 = {} kg/m3, c0 = {:.3} m/s, B = {:.1} Pa, gamma = {}, mu = {} Pa s",
                ph.name, ph.particles, ph.rho0, ph.c0, ph.b, ph.gamma, ph.mu
            ));
        }
        l.push(format!(
            "dx = {} m, h = {:.6} m (h/dx = {:.4}), integrator {}",
            self.dx,
            self.h,
            self.h / self.dx,
            self.integrator
        ));
        l.extend(self.summary.iter().cloned());
        l.push(format!(
            "estimated dt = {:.4e} s, steps to t = {} s: {:.0}",
            self.dt, self.end, self.steps
        ));
        if self.stable {
            l.push(format!(
                "estimated run time: {:.0} s with {} threads ({:.2} M particle-steps/s measured over {} steps)",
                self.estimated_run_seconds,
                self.threads,
                self.particle_steps_per_second / 1e6,
                self.probe_steps
            ));
        }
        l
    }
}
