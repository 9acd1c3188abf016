//! One run: the time loop with its outputs, interruption and resume.
//!
//! Outputs are observers on a schedule of simulated time: snapshots (with a checkpoint),
//! `diagnostics.csv` rows (with the bodies' loads), `monitors.csv` and `gauges.csv` rows,
//! each at its interval from the resolved [`oilsph_core::Case`], and all of them at the
//! end. A run that goes unstable keeps its outputs and writes the failing state as
//! `unstable_last.vtu`; an interrupted run writes a checkpoint (and no extra output) from
//! which `resume` continues bit for bit, leaving the same files as a run never interrupted.
//! Checkpoints are also written on a wall-clock interval, so that a killed run loses at
//! most that much.

use anyhow::Context as _;
use oilsph_core::particles::Kind;
use oilsph_core::Simulation;
use oilsph_io::atomic::write_atomic;
use oilsph_io::case_file::LoadedCase;
use oilsph_io::output::{read_checkpoint, RunOutput};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Reached the end time.
    Completed,
    /// Stopped as unstable, with the message.
    Unstable(String),
    /// Interrupted; a checkpoint was written.
    Interrupted,
}

impl Status {
    /// The word written into `run.json`: `completed`, `unstable` or `interrupted`.
    pub fn word(&self) -> &'static str {
        match self {
            Status::Completed => "completed",
            Status::Unstable(_) => "unstable",
            Status::Interrupted => "interrupted",
        }
    }
}

/// Summary of a run.
#[derive(Clone, Debug)]
pub struct RunSummary {
    /// How it ended.
    pub status: Status,
    /// Steps taken in this invocation.
    pub steps: u64,
    /// Simulated time reached (s).
    pub time: f64,
    /// Wall time (s).
    pub wall: f64,
    /// Particles.
    pub particles: usize,
    /// Snapshots in the series.
    pub snapshots: usize,
    /// The failing state of an unstable run.
    pub unstable_state: Option<PathBuf>,
}

/// Where a run reports its progress.
pub trait Progress {
    /// The run starts (or resumes) at `t0` towards `end` (s).
    fn start(&mut self, _t0: f64, _end: f64) {}
    /// The run is at simulated time `t` (s) after `steps` steps, at `rate` steps/s.
    fn update(&mut self, t: f64, steps: u64, rate: f64);
    /// The run has ended.
    fn finish(&mut self, _status: &Status) {}
}

/// Options of [`execute`].
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Resume from the checkpoint in the output folder.
    pub resume: bool,
    /// Set (by a signal handler, another thread) to stop the run with a checkpoint.
    pub interrupt: Option<&'a AtomicBool>,
    /// Progress reports, every 20 steps.
    pub progress: Option<&'a mut dyn Progress>,
    /// Print warnings and the closing line to stderr.
    pub echo: bool,
    /// Also write a checkpoint when this many seconds of wall time have passed since the
    /// last one (None: only at snapshots and on interruption).
    pub checkpoint_every: Option<f64>,
    /// A new run into a folder that holds another run's outputs clears them first (without
    /// it, such a folder is refused; see [`claim_folder`]).
    pub overwrite: bool,
}

/// The lock file of a run's output folder, held while a run writes into it.
pub const LOCK_FILE: &str = ".oilsph.lock";

/// The output folder is locked for one run: removes its lock file when dropped.
#[derive(Debug)]
pub struct FolderLock {
    path: PathBuf,
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .or_else(|_| std::env::var("HOSTNAME"))
        .unwrap_or_else(|_| "unknown".into())
}

/// Whether process `pid` is alive on this machine (None where that cannot be told).
fn alive(pid: u32) -> Option<bool> {
    let proc_dir = Path::new("/proc");
    proc_dir
        .is_dir()
        .then(|| proc_dir.join(pid.to_string()).exists())
}

/// Takes the lock of the output folder `out` (created if need be): refused while another
/// live run holds it. A lock left by a process that is gone (killed) is taken over; one
/// from another machine (a shared cluster folder) is refused, with the fix.
pub fn lock_folder(out: &Path) -> anyhow::Result<FolderLock> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let path = out.join(LOCK_FILE);
    let me = format!("{} {}\n", std::process::id(), host_name());
    for _ in 0..2 {
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
        {
            Ok(mut f) => {
                use std::io::Write as _;
                f.write_all(me.as_bytes())
                    .with_context(|| format!("writing {}", path.display()))?;
                return Ok(FolderLock { path });
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                let text = std::fs::read_to_string(&path).unwrap_or_default();
                let mut it = text.split_whitespace();
                let pid: Option<u32> = it.next().and_then(|p| p.parse().ok());
                let host = it.next().unwrap_or("").to_string();
                let here = host == host_name();
                match (pid, here) {
                    (Some(pid), true) if alive(pid) != Some(false) => anyhow::bail!(
                        "{}: another oilsph run (process {pid}) is writing into this folder\n  \
                         fix: wait for it to end, or give this run another --out",
                        out.display()
                    ),
                    (Some(pid), false) => anyhow::bail!(
                        "{}: a run on {host} (process {pid}) holds this folder's lock {LOCK_FILE}\n  \
                         fix: wait for it to end, or delete {} if that run is gone",
                        out.display(),
                        path.display()
                    ),
                    // Its process is gone (or the file is unreadable): a stale lock.
                    _ => {
                        let _ = std::fs::remove_file(&path);
                    }
                }
            }
            Err(e) => {
                return Err(e).with_context(|| format!("creating {}", path.display()));
            }
        }
    }
    anyhow::bail!(
        "{}: could not take the folder's lock {LOCK_FILE}\n  fix: delete it if no run is writing there",
        out.display()
    )
}

/// Whether `name` is a file that a run writes into its folder.
fn is_run_file(name: &str) -> bool {
    use oilsph_io::output::{
        BODIES_SERIES_FILE, CHECKPOINT_FILE, DIAGNOSTICS_FILE, MONITORS_FILE, SERIES_FILE,
    };
    [
        SERIES_FILE,
        BODIES_SERIES_FILE,
        DIAGNOSTICS_FILE,
        MONITORS_FILE,
        CHECKPOINT_FILE,
        oilsph_io::gauges::GAUGES_FILE,
        RUN_FILE,
        UNSTABLE_FILE,
    ]
    .contains(&name)
        || ((name.starts_with("snap_") || name.starts_with("bodies_")) && name.ends_with(".vtu"))
}

/// Makes `out` ready for a new run: refuses a folder that holds another run's outputs
/// unless `overwrite`, which removes them (and only them: the run's files, its snapshots
/// and the pictures of `oilsph render` in `frames/`; nothing else in the folder).
pub fn claim_folder(out: &Path, overwrite: bool) -> anyhow::Result<()> {
    let Ok(entries) = std::fs::read_dir(out) else {
        return Ok(());
    };
    let used: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .filter(|e| is_run_file(&e.file_name().to_string_lossy()))
        .map(|e| e.path())
        .collect();
    if used.is_empty() {
        return Ok(());
    }
    if !overwrite {
        anyhow::bail!(
            "{}: the folder holds another run's outputs ({} files, e.g. {})\n  \
             fix: --resume to continue that run, --overwrite to replace it, or another --out",
            out.display(),
            used.len(),
            used[0]
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default()
        );
    }
    for f in used {
        std::fs::remove_file(&f).with_context(|| format!("removing {}", f.display()))?;
    }
    let frames = out.join("frames");
    if frames.is_dir() {
        std::fs::remove_dir_all(&frames)
            .with_context(|| format!("removing {}", frames.display()))?;
    }
    Ok(())
}

/// `run.json`: the run's metadata.
pub const RUN_FILE: &str = "run.json";
/// The failing state of an unstable run.
pub const UNSTABLE_FILE: &str = "unstable_last.vtu";

/// The next output time after `t` (s) on the grid of interval `iv` (s).
fn next_after(t: f64, iv: f64) -> f64 {
    ((t / iv + 1e-9).floor() + 1.0) * iv
}

/// An output at an interval of simulated time.
struct Schedule {
    interval: f64,
    next: f64,
}

impl Schedule {
    fn new(interval: f64, t: f64) -> Self {
        Self {
            interval,
            next: next_after(t, interval),
        }
    }

    /// True (and the next time set) when the output is due at `t` (s), or at the end.
    fn due(&mut self, t: f64, end: f64) -> bool {
        if t >= self.next || t >= end {
            self.next = next_after(t, self.interval);
            true
        } else {
            false
        }
    }
}

/// The text a checkpoint is written for (see `oilsph_io::output::read_checkpoint`): the
/// resolved case without its end time, so that a checkpoint belongs to the same case while
/// the end time may change (to extend a run).
pub fn checkpoint_key(spec: &oilsph_core::CaseSpec) -> anyhow::Result<String> {
    let mut s = spec.clone();
    s.time.end = 0.0;
    Ok(serde_json::to_string(&s)?)
}

/// Peak resident memory of this process in bytes (Linux: VmHWM), if known.
pub fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Options of [`Run::start`].
#[derive(Clone, Debug, Default)]
pub struct StartOptions {
    /// Resume from the checkpoint in the output folder.
    pub resume: bool,
    /// Print warnings and the resume line to stderr.
    pub echo: bool,
    /// Also write a checkpoint when this many seconds of wall time have passed since the
    /// last one (None: only at snapshots, on interruption and on a pause).
    pub checkpoint_every: Option<f64>,
    /// A new run into a folder that holds another run's outputs clears them first (without
    /// it, such a folder is refused; see [`claim_folder`]).
    pub overwrite: bool,
}

/// A run in progress: the simulation with its outputs, stepped by [`Run::step`] or
/// [`Run::advance`], ended by [`Run::finish`]. Holds its output folder's lock.
///
/// Outputs are written at their scheduled times only, never because a run was paused or
/// interrupted, so that a run advanced in pieces (from Python, or resumed after Ctrl-C)
/// leaves the same files as one run straight through.
pub struct Run {
    case: LoadedCase,
    out: PathBuf,
    sim: Simulation,
    output: RunOutput,
    case_json: String,
    snaps: Schedule,
    diags: Schedule,
    mons: Schedule,
    gauges: Schedule,
    checkpoint_every: Option<f64>,
    last_checkpoint: Instant,
    started: Instant,
    start_steps: u64,
    ended: Option<Status>,
    unstable_state: Option<PathBuf>,
    lock: Option<FolderLock>,
    /// Print a warning for the fluid particles that leave the domain.
    echo: bool,
    /// The removed fluid particles already warned about.
    removed_told: u64,
}

/// How many removed fluid particles [`Run::step`] warns about, one line each, before it
/// leaves the rest to `run.json`.
const REMOVED_WARNINGS: u64 = 10;

impl Run {
    /// Sets `case` up to run into the folder `out` (locked while the run lives): a new run
    /// writes its first outputs; a resumed one restores the folder's checkpoint.
    pub fn start(case: &LoadedCase, out: &Path, opts: &StartOptions) -> anyhow::Result<Run> {
        let mut sim = case.simulation()?;
        let lock = lock_folder(out)?;
        if !opts.resume {
            claim_folder(out, opts.overwrite)?;
        }
        if opts.echo {
            for w in &sim.warnings {
                eprintln!("warning: {w}");
            }
        }
        let case_json = checkpoint_key(&case.spec)?;
        let output = if opts.resume {
            let cp = read_checkpoint(out, &case_json)?;
            sim.restore(cp)
                .map_err(|m| anyhow::anyhow!("{}: {m}", out.display()))?;
            if opts.echo {
                eprintln!(
                    "resuming {} at t = {:.6} s (step {})",
                    case.name,
                    sim.time(),
                    sim.steps()
                );
            }
            RunOutput::resume(out, &sim)?
        } else {
            let mut o = RunOutput::create(out, &sim)?;
            o.diagnostics(&mut sim);
            o.monitors(&sim);
            o.gauges(&sim);
            o.snapshot(&sim)?;
            o
        };
        // run.json at the start too, so that tools can read a running case's metadata.
        write_run_json(case, &sim, out, "running", "", 0, 0.0)?;
        let iv = sim.case.output.clone();
        let t0 = sim.time();
        Ok(Run {
            case: case.clone(),
            out: out.to_path_buf(),
            output,
            case_json,
            snaps: Schedule::new(iv.snapshot_interval, t0),
            diags: Schedule::new(iv.diagnostics_interval, t0),
            mons: Schedule::new(iv.monitors_interval, t0),
            gauges: Schedule::new(iv.gauges_interval, t0),
            checkpoint_every: opts.checkpoint_every,
            last_checkpoint: Instant::now(),
            started: Instant::now(),
            start_steps: sim.steps(),
            ended: None,
            unstable_state: None,
            removed_told: sim.removed().count,
            sim,
            lock: Some(lock),
            echo: opts.echo,
        })
    }

    /// The simulation (its particles, time, bodies).
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// The case being run.
    pub fn case(&self) -> &LoadedCase {
        &self.case
    }

    /// The output folder.
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// The end time of the case (s).
    pub fn end(&self) -> f64 {
        self.sim.case.time.end
    }

    /// How the run ended, once it has (reached the end time or gone unstable).
    pub fn ended(&self) -> Option<&Status> {
        self.ended.as_ref()
    }

    /// Steps taken since [`Run::start`].
    pub fn steps_taken(&self) -> u64 {
        self.sim.steps() - self.start_steps
    }

    /// One time step and the outputs due after it. Returns the run's end when this step
    /// ended it (the end time reached, or unstable: the failing state is then written as
    /// `unstable_last.vtu`); a run that has ended takes no more steps.
    pub fn step(&mut self) -> anyhow::Result<Option<Status>> {
        if let Some(s) = &self.ended {
            return Ok(Some(s.clone()));
        }
        if self.lock.is_none() {
            anyhow::bail!(
                "{}: this run has been closed\n  fix: start it again with resume",
                self.out.display()
            );
        }
        let end = self.end();
        if self.sim.time() >= end {
            self.ended = Some(Status::Completed);
            return Ok(self.ended.clone());
        }
        let (sim, output) = (&mut self.sim, &mut self.output);
        if let Err(e) = sim.step() {
            output.diagnostics(sim);
            output.monitors(sim);
            output.gauges(sim);
            output.flush()?;
            self.unstable_state = Some(output.extra_snapshot(sim, UNSTABLE_FILE)?);
            self.ended = Some(Status::Unstable(e.to_string()));
            return Ok(self.ended.clone());
        }
        if sim.removed().count > self.removed_told {
            if self.echo {
                warn_removed(sim, self.removed_told);
            }
            self.removed_told = sim.removed().count;
        }
        let t = sim.time();
        if self.diags.due(t, end) {
            output.diagnostics(sim);
        }
        if self.mons.due(t, end) {
            output.monitors(sim);
        }
        if sim.gauges().is_some() && self.gauges.due(t, end) {
            output.gauges(sim);
        }
        if self.snaps.due(t, end) {
            output.snapshot(sim)?;
            output.checkpoint(sim, &self.case_json)?;
            self.last_checkpoint = Instant::now();
        } else if self
            .checkpoint_every
            .is_some_and(|s| self.last_checkpoint.elapsed().as_secs_f64() >= s)
        {
            output.flush()?;
            output.checkpoint(sim, &self.case_json)?;
            self.last_checkpoint = Instant::now();
        }
        if t >= end {
            self.ended = Some(Status::Completed);
        }
        Ok(self.ended.clone())
    }

    /// Steps until the simulated time reaches `until` (s, at most the end time), the run
    /// ends, or `interrupt` is set, reporting to `progress` every 20 steps. Returns the end
    /// ([`Status::Completed`], [`Status::Unstable`]), [`Status::Interrupted`] (a checkpoint
    /// written), or None when `until` was reached before the end (the tables flushed and a
    /// checkpoint written, so that the run can also be resumed from its folder).
    pub fn advance<'p>(
        &mut self,
        until: f64,
        interrupt: Option<&AtomicBool>,
        mut progress: Option<&mut (dyn Progress + 'p)>,
    ) -> anyhow::Result<Option<Status>> {
        let clock = Instant::now();
        let first = self.sim.steps();
        while self.ended.is_none() && self.sim.time() < until {
            if let Some(s) = self.step()? {
                return Ok(Some(s));
            }
            let done = self.sim.steps() - self.start_steps;
            if done.is_multiple_of(20) {
                if let Some(p) = progress.as_deref_mut() {
                    let secs = clock.elapsed().as_secs_f64().max(1e-9);
                    p.update(
                        self.sim.time(),
                        self.sim.steps(),
                        (self.sim.steps() - first) as f64 / secs,
                    );
                }
            }
            if interrupt.is_some_and(|f| f.load(Ordering::SeqCst)) {
                self.pause()?;
                return Ok(Some(Status::Interrupted));
            }
        }
        if let Some(s) = &self.ended {
            return Ok(Some(s.clone()));
        }
        self.pause()?;
        Ok(None)
    }

    /// Flushes the tables and writes a checkpoint (no extra snapshot or table row, so that
    /// the resumed run leaves the same files as one never stopped).
    pub fn pause(&mut self) -> anyhow::Result<()> {
        self.output.flush()?;
        self.output.checkpoint(&self.sim, &self.case_json)?;
        self.last_checkpoint = Instant::now();
        Ok(())
    }

    /// Gives up the output folder's lock (the run has been finished, and takes no more
    /// steps: [`Run::step`] refuses them).
    pub fn unlock(&mut self) {
        self.lock = None;
    }

    /// Whether [`Run::unlock`] has closed the run.
    pub fn closed(&self) -> bool {
        self.lock.is_none()
    }

    /// Rewrites the tables (`diagnostics.csv`, `monitors.csv`, `gauges.csv`) with every row
    /// so far, e.g. to read them while the run goes on.
    pub fn flush(&self) -> anyhow::Result<()> {
        Ok(self.output.flush()?)
    }

    /// Ends the run as `status` (the run's own end if it has one): flushes the tables and
    /// writes `run.json`; `echo` prints the closing line of a completed run to stderr.
    pub fn finish(&mut self, status: Status, echo: bool) -> anyhow::Result<RunSummary> {
        let status = self.ended.clone().unwrap_or(status);
        let wall = self.started.elapsed().as_secs_f64();
        let steps = self.steps_taken();
        let n = self.sim.particles.len();
        self.output.flush()?;
        let message = match &status {
            Status::Unstable(m) => m.as_str(),
            _ => "",
        };
        write_run_json(
            &self.case,
            &self.sim,
            &self.out,
            status.word(),
            message,
            steps,
            wall,
        )?;
        if echo && status == Status::Completed {
            let pss = n as f64 * steps as f64 / wall.max(1e-9);
            eprintln!(
                "{}: t = {:.4} s in {} steps, {:.1} s wall, {:.2} M particle-steps/s, {} snapshots in {}",
                self.case.name,
                self.sim.time(),
                steps,
                wall,
                pss / 1e6,
                self.output.snapshot_count(),
                self.out.display()
            );
        }
        Ok(RunSummary {
            status,
            steps,
            time: self.sim.time(),
            wall,
            particles: n,
            snapshots: self.output.snapshot_count(),
            unstable_state: self.unstable_state.clone(),
        })
    }
}

/// Runs `case` into the folder `out`, resuming from its checkpoint if asked.
pub fn execute(case: &LoadedCase, out: &Path, opts: RunOptions<'_>) -> anyhow::Result<RunSummary> {
    let RunOptions {
        resume,
        interrupt,
        mut progress,
        echo,
        checkpoint_every,
        overwrite,
    } = opts;
    let start = StartOptions {
        resume,
        echo,
        checkpoint_every,
        overwrite,
    };
    let mut run = Run::start(case, out, &start)?;
    let end = run.end();
    if let Some(p) = progress.as_deref_mut() {
        p.start(run.sim().time(), end);
    }
    let status = run
        .advance(end, interrupt, progress.as_deref_mut())?
        .unwrap_or(Status::Completed);
    if let Some(p) = progress {
        p.finish(&status);
    }
    run.finish(status, echo)
}

/// Warns about the fluid particles removed after the first `told`, up to
/// [`REMOVED_WARNINGS`] in all.
fn warn_removed(sim: &Simulation, told: u64) {
    let r = sim.removed();
    let names = &sim.params().phases;
    let upto = r.count.min(REMOVED_WARNINGS) as usize;
    for (k, e) in r.first.iter().enumerate().take(upto).skip(told as usize) {
        let phase = names.get(e.phase as usize).map_or("?", |p| p.name.as_str());
        eprintln!(
            "warning: t = {:.4} s (step {}): {phase} particle {} left the domain through the {} at ({:.4}, {:.4}) m, {:.2} m/s, and was taken out of the run",
            e.t,
            e.step,
            e.id,
            e.side,
            e.pos[0],
            e.pos[1],
            oilsph_core::math::Vector::from_array(e.vel).length(),
        );
        if k as u64 + 1 == REMOVED_WARNINGS {
            eprintln!(
                "warning: further fluid particles that leave the domain are counted in run.json (\"removed\"), without a line each"
            );
        }
    }
}

/// The fluid particles taken out of the run for leaving the domain, as in `run.json`'s
/// `removed`.
pub fn removed_json(sim: &Simulation) -> serde_json::Value {
    let r = sim.removed();
    let phases = &sim.params().phases;
    let mut mass = serde_json::Map::new();
    for (k, ph) in phases.iter().enumerate() {
        mass.insert(
            ph.name.clone(),
            json!(r.mass.get(k).copied().unwrap_or(0.0)),
        );
    }
    let fluid = sim.fluid_at_start();
    json!({
        "count": r.count,
        "share_of_fluid": if fluid > 0 { r.count as f64 / fluid as f64 } else { 0.0 },
        "max_share": sim.case.max_removed_share,
        "mass_per_phase": mass,
        "first": r.first.iter().map(|e| json!({
            "id": e.id,
            "phase": phases.get(e.phase as usize).map_or("?", |p| p.name.as_str()),
            "t": e.t,
            "step": e.step,
            "pos": e.pos,
            "vel": e.vel,
            "side": e.side.name(),
        })).collect::<Vec<_>>(),
    })
}

fn write_run_json(
    case: &LoadedCase,
    sim: &Simulation,
    out: &Path,
    status: &str,
    message: &str,
    steps: u64,
    wall: f64,
) -> anyhow::Result<()> {
    let kinds = sim.particles.count_kinds();
    let params = sim.params();
    let mut per_phase = serde_json::Map::new();
    for (k, ph) in params.phases.iter().enumerate() {
        let c = sim
            .particles
            .phase
            .iter()
            .zip(&sim.particles.kind)
            .filter(|(&p, &kd)| p as usize == k && kd == Kind::Fluid)
            .count();
        per_phase.insert(ph.name.clone(), json!(c));
    }
    let bodies: Vec<serde_json::Value> = sim
        .bodies()
        .list
        .iter()
        .enumerate()
        .map(|(k, b)| {
            json!({
                "name": b.name,
                "kind": b.kind,
                "motion": b.motion.name(),
                "particles": b.particles,
                "reference": [b.reference.x, b.reference.y],
                "free_slip": b.free_slip,
                "boundary": sim.params().boundary_at(k as u16),
                "corrections": b.corrections,
                "outlines": b.outlines.iter().map(|o| o.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>()).collect::<Vec<_>>(),
            })
        })
        .collect();
    let n = sim.particles.len();
    let doc = json!({
        "oilsph_version": env!("CARGO_PKG_VERSION"),
        "case_name": case.name,
        "case_file": case.path.display().to_string(),
        "status": status,
        "message": message,
        "case": case.spec,
        "still_level": sim.case.still_level,
        "particles": {
            "total": n,
            "fluid": kinds[Kind::Fluid as usize],
            "boundary": kinds[Kind::Boundary as usize],
            "fluid_per_phase": per_phase,
        },
        "bodies": bodies,
        "thin_plates": sim.bodies().thin.iter().map(|t| json!({
            "body": sim.bodies().list[t.body as usize].name,
            "thickness": t.thickness,
            "corrections": t.corrections,
        })).collect::<Vec<_>>(),
        "domain": {"min": [sim.case.domain_min.x, sim.case.domain_min.y], "max": [sim.case.domain_max.x, sim.case.domain_max.y]},
        "removed": removed_json(sim),
        "h": params.h,
        "dx": params.dx,
        "simulated_time": sim.time(),
        "steps_total": sim.steps(),
        "timings": {
            "steps": steps,
            "wall_seconds": wall,
            "threads": rayon::current_num_threads(),
            "particle_steps_per_second": if wall > 0.0 { n as f64 * steps as f64 / wall } else { 0.0 },
            "peak_memory_bytes": peak_memory_bytes(),
        },
    });
    let path = out.join(RUN_FILE);
    write_atomic(&path, serde_json::to_string_pretty(&doc)?.as_bytes())
        .with_context(|| path.display().to_string())?;
    Ok(())
}
