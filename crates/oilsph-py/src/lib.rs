//! # oilsph-py
//!
//! oilsph from Python (the native module `oilsph._oilsph`; the package `oilsph` around it is
//! in `python/oilsph`): cases loaded and changed key by key, `oilsph check`'s report as a
//! dict, simulations stepped or run with the GIL released, numpy views of the particle
//! fields without copying, the tables as arrays, and the study commands with a variant at a
//! time for executors such as Ray, and the validations (`oilsph validate`).
//!
//! Everything runs through the same libraries as the command-line program
//! (`oilsph-io`'s case files, `oilsph-run`'s run loop and studies, `oilsph-validate`), so that a Python run
//! writes the same files, bit for bit, as `oilsph run`. This module installs no signal
//! handler: Ctrl-C reaches Python, which raises `KeyboardInterrupt` once the run has written
//! a checkpoint.

use numpy::ndarray::{ArrayView1, ArrayView2};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use oilsph_io::case_file::{self, CaseFileError, LoadedCase};
use oilsph_run::study;
use oilsph_run::{Progress, Run, StartOptions, Status};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyKeyboardInterrupt};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

create_exception!(
    _oilsph,
    OilsphError,
    PyException,
    "An oilsph error: the message says what is wrong and how to fix it."
);
create_exception!(
    _oilsph,
    CaseError,
    OilsphError,
    "A case that cannot be used: `file`, `key` (None where no key is at fault), `fix`."
);
create_exception!(
    _oilsph,
    UnstableError,
    OilsphError,
    "The run went unstable: its outputs are kept, the failing state is `unstable_state`."
);
create_exception!(
    _oilsph,
    StudyError,
    OilsphError,
    "A study that cannot be planned or run: `file`, `key` (the place), `fix`."
);

/// The text after `fix: ` in a message, if any.
fn fix_of(message: &str) -> Option<String> {
    message
        .find("fix: ")
        .map(|k| message[k + 5..].trim().to_string())
}

/// Sets the attributes of an exception instance.
fn with_attrs(py: Python<'_>, err: PyErr, attrs: &[(&str, Option<String>)]) -> PyErr {
    let value = err.value(py);
    for (k, v) in attrs {
        let _ = value.setattr(*k, v.clone());
    }
    err
}

fn case_error(py: Python<'_>, e: &CaseFileError) -> PyErr {
    let message = e.to_string();
    let file = match e {
        CaseFileError::NotText { path, .. }
        | CaseFileError::Read { path, .. }
        | CaseFileError::Syntax { path, .. }
        | CaseFileError::Field { path, .. }
        | CaseFileError::Override { path, .. } => path.display().to_string(),
        _ => String::new(),
    };
    let key = match e {
        CaseFileError::Field { field, .. } => Some(field.clone()),
        CaseFileError::Override { arg, .. } => arg.split('=').next().map(str::to_string),
        _ => None,
    };
    let fix = match e {
        CaseFileError::Field { fix, .. } | CaseFileError::Override { fix, .. } => Some(fix.clone()),
        _ => fix_of(&message),
    };
    with_attrs(
        py,
        CaseError::new_err(message),
        &[("file", Some(file)), ("key", key), ("fix", fix)],
    )
}

/// An error of the run libraries as the Python exception of its kind.
fn to_py(py: Python<'_>, e: anyhow::Error) -> PyErr {
    if let Some(c) = e.downcast_ref::<CaseFileError>() {
        return case_error(py, c);
    }
    if let Some(s) = e.downcast_ref::<study::StudyError>() {
        return with_attrs(
            py,
            StudyError::new_err(s.to_string()),
            &[
                ("file", Some(s.file.display().to_string())),
                ("key", Some(s.place.clone())),
                ("fix", Some(s.fix.clone())),
            ],
        );
    }
    let message = format!("{e:#}");
    let fix = fix_of(&message);
    with_attrs(py, OilsphError::new_err(message), &[("fix", fix)])
}

/// A Python value as the TOML text of a `--set KEY=VALUE` override.
fn toml_value(v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.try_iter()?.collect::<PyResult<_>>()?;
        return Ok(toml::Value::Array(
            items.iter().map(toml_value).collect::<PyResult<_>>()?,
        ));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            t.insert(k.extract::<String>()?, toml_value(&x)?);
        }
        return Ok(toml::Value::Table(t));
    }
    Err(CaseError::new_err(format!(
        "cannot write a {} as a case value\n  fix: give a number, a string, a bool, a list or a dict",
        v.get_type().name()?
    )))
}

/// JSON text as a Python object (dicts, lists, numbers, strings).
fn from_json(py: Python<'_>, text: &str) -> PyResult<Py<PyAny>> {
    let json = py.import("json")?;
    Ok(json.call_method1("loads", (text,))?.unbind())
}

/// Runs `work` on a thread of its own while this thread, with the GIL released between
/// looks, watches for Python signals (Ctrl-C) and calls `tick` every `every`. A signal sets
/// the flag handed to `work`, which stops with a checkpoint; the signal's exception
/// (`KeyboardInterrupt`) is then raised.
fn watched<T: Send>(
    py: Python<'_>,
    every: Duration,
    mut tick: impl FnMut(),
    work: impl FnOnce(&AtomicBool) -> T + Send,
) -> PyResult<T> {
    let flag = AtomicBool::new(false);
    let mut signal: Option<PyErr> = None;
    let result = std::thread::scope(|s| {
        let flag = &flag;
        let handle = s.spawn(move || work(flag));
        let mut last = Instant::now();
        while !handle.is_finished() {
            py.detach(|| std::thread::sleep(Duration::from_millis(20)));
            if signal.is_none() {
                if let Err(e) = py.check_signals() {
                    flag.store(true, Ordering::SeqCst);
                    signal = Some(e);
                }
            }
            if last.elapsed() >= every {
                tick();
                last = Instant::now();
            }
        }
        handle.join()
    });
    let value = match result {
        Ok(v) => v,
        Err(_) => {
            return Err(OilsphError::new_err(
                "the run panicked (a bug: please report it)",
            ))
        }
    };
    match signal {
        Some(e) => Err(e),
        None => Ok(value),
    }
}

/// A case file, loaded with its overrides.
#[pyclass(module = "oilsph._oilsph", from_py_object)]
#[derive(Clone)]
struct Case {
    loaded: LoadedCase,
    overrides: Vec<String>,
}

#[pymethods]
impl Case {
    /// Loads the case file `path` with `overrides` (`"KEY=VALUE"`, as `--set`).
    #[staticmethod]
    #[pyo3(signature = (path, overrides = None))]
    fn load(py: Python<'_>, path: PathBuf, overrides: Option<Vec<String>>) -> PyResult<Case> {
        let overrides = overrides.unwrap_or_default();
        let loaded = case_file::load(&path, &overrides).map_err(|e| case_error(py, &e))?;
        Ok(Case { loaded, overrides })
    }

    /// Sets the key at the dotted path `key` (e.g. `physics.artificial_viscosity`,
    /// `phases.0.c0`) to `value`; the case is read again, so that a bad value raises
    /// `CaseError` here, naming the key.
    fn set(&mut self, py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let text = toml_value(value)?.to_string();
        let mut overrides = self.overrides.clone();
        overrides.push(format!("{key}={text}"));
        let loaded =
            case_file::load(&self.loaded.path, &overrides).map_err(|e| case_error(py, &e))?;
        // Values are checked when the case is resolved: do it now, so that the error names
        // this key while it is being set.
        loaded.resolve().map_err(|e| case_error(py, &e))?;
        self.loaded = loaded;
        self.overrides = overrides;
        Ok(())
    }

    /// The report of `oilsph check` as a dict (counts, memory, phases, bodies, dt, steps,
    /// the run time estimated over `probe` real steps).
    #[pyo3(signature = (probe = 3))]
    fn check(&self, py: Python<'_>, probe: usize) -> PyResult<Py<PyAny>> {
        let case = self.loaded.clone();
        let report = py
            .detach(move || oilsph_run::check::check(&case, probe))
            .map_err(|e| match e {
                oilsph_run::check::CheckError::Case(c) => case_error(py, &c),
                other => OilsphError::new_err(other.to_string()),
            })?;
        let text =
            serde_json::to_string(&report).map_err(|e| OilsphError::new_err(e.to_string()))?;
        from_json(py, &text)
    }

    /// The case name.
    #[getter]
    fn name(&self) -> String {
        self.loaded.name.clone()
    }

    /// The case file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.loaded.path.clone()
    }

    /// The overrides applied so far, in order.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides.clone()
    }

    /// The case as a dict, overrides applied (the form `run.json` records).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let text = serde_json::to_string(&self.loaded.spec)
            .map_err(|e| OilsphError::new_err(e.to_string()))?;
        from_json(py, &text)
    }

    fn __repr__(&self) -> String {
        format!(
            "Case({:?}, file={:?}, overrides={:?})",
            self.loaded.name,
            self.loaded.path.display().to_string(),
            self.overrides
        )
    }
}

/// Progress of a run, shared between the thread that steps and the one that shows it.
#[derive(Default)]
struct Shared {
    t: AtomicU64,
    rate: AtomicU64,
}

impl Progress for &Shared {
    fn update(&mut self, t: f64, _steps: u64, rate: f64) {
        self.t.store(t.to_bits(), Ordering::Relaxed);
        self.rate.store(rate.to_bits(), Ordering::Relaxed);
    }
}

/// A simulation of a case with its output folder, as `oilsph run` writes it.
#[pyclass(module = "oilsph._oilsph", subclass)]
struct Simulation {
    run: Run,
    pool: Option<rayon::ThreadPool>,
}

impl Simulation {
    fn install<T: Send>(&mut self, f: impl FnOnce(&mut Run) -> T + Send) -> T {
        let run = &mut self.run;
        match &self.pool {
            Some(p) => p.install(|| f(run)),
            None => f(run),
        }
    }

    /// After the run has ended: `run.json` written once, and the end as Python sees it.
    fn ended(&mut self, py: Python<'_>, status: Status) -> PyResult<String> {
        if !self.run.closed() && status != Status::Interrupted {
            self.run
                .finish(status.clone(), false)
                .map_err(|e| to_py(py, e))?;
            self.run.unlock();
        }
        match status {
            Status::Unstable(m) => {
                let state = self
                    .run
                    .out()
                    .join(oilsph_run::runner::UNSTABLE_FILE)
                    .display()
                    .to_string();
                Err(with_attrs(
                    py,
                    UnstableError::new_err(format!(
                        "the run went unstable: {m}\n  outputs are kept in {}; the failing state is in {state}\n  fix: reduce time.cfl, refine dx, or check the case geometry",
                        self.run.out().display()
                    )),
                    &[("unstable_state", Some(state))],
                ))
            }
            other => Ok(other.word().to_string()),
        }
    }

    fn table(&self, py: Python<'_>, file: &str) -> PyResult<Py<PyAny>> {
        self.run.flush().map_err(|e| to_py(py, e))?;
        let d = PyDict::new(py);
        let path = self.run.out().join(file);
        if path.exists() {
            let t = oilsph_io::table::read_table(&path).map_err(|e| to_py(py, e))?;
            for (k, c) in t.columns.iter().enumerate() {
                let col: Vec<f64> = t.rows.iter().map(|r| r[k]).collect();
                d.set_item(c, PyArray1::from_vec(py, col))?;
            }
        }
        Ok(d.into_any().unbind())
    }
}

#[pymethods]
impl Simulation {
    /// Sets `case` up to run into `out` (default `out/<case name>`, as `oilsph run`):
    /// `resume` continues from the folder's checkpoint, `overwrite` replaces another run's
    /// outputs, `threads` sets the threads of this simulation (default: all cores),
    /// `checkpoint_every` writes a checkpoint every so many seconds of wall time.
    #[new]
    #[pyo3(signature = (case, out = None, resume = false, overwrite = false, threads = None, checkpoint_every = None))]
    fn new(
        py: Python<'_>,
        case: &Case,
        out: Option<PathBuf>,
        resume: bool,
        overwrite: bool,
        threads: Option<usize>,
        checkpoint_every: Option<f64>,
    ) -> PyResult<Self> {
        let out = out.unwrap_or_else(|| PathBuf::from("out").join(&case.loaded.name));
        let pool = match threads {
            Some(0) => {
                return Err(with_attrs(
                    py,
                    OilsphError::new_err("threads: must be at least 1\n  fix: give threads=1 or more, or None for all cores"),
                    &[("fix", Some("give threads=1 or more".into()))],
                ))
            }
            Some(n) => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| OilsphError::new_err(format!("cannot set up {n} threads: {e}")))?,
            ),
            None => None,
        };
        let opts = StartOptions {
            resume,
            echo: false,
            checkpoint_every,
            overwrite,
        };
        let loaded = case.loaded.clone();
        let start = |out: &Path| Run::start(&loaded, out, &opts);
        let run = py
            .detach(|| match &pool {
                Some(p) => p.install(|| start(&out)),
                None => start(&out),
            })
            .map_err(|e| to_py(py, e))?;
        Ok(Simulation { run, pool })
    }

    /// One time step, with the outputs due after it. Returns None, or "completed" when this
    /// step reached the end time; raises `UnstableError` if the run went unstable.
    fn step(&mut self, py: Python<'_>) -> PyResult<Option<String>> {
        let r = py.detach(|| self.install(|run| run.step()));
        match r.map_err(|e| to_py(py, e))? {
            None => Ok(None),
            Some(s) => self.ended(py, s).map(Some),
        }
    }

    /// Runs to the simulated time `until` (s; default the case's end time), the GIL
    /// released. Returns "completed" at the end time, or "paused" at `until` (a checkpoint
    /// written, so that the folder can also be resumed). Ctrl-C stops the run with a
    /// checkpoint and raises `KeyboardInterrupt`; `run()` again continues.
    #[pyo3(signature = (until = None, progress = false))]
    fn run(&mut self, py: Python<'_>, until: Option<f64>, progress: bool) -> PyResult<String> {
        let end = self.run.end();
        let until = until.unwrap_or(end).min(end);
        let shared = Shared::default();
        let name = self.run.case().name.clone();
        let t0 = self.run.sim().time();
        shared.t.store(t0.to_bits(), Ordering::Relaxed);
        let show = |done: bool| {
            if progress {
                let t = f64::from_bits(shared.t.load(Ordering::Relaxed));
                let rate = f64::from_bits(shared.rate.load(Ordering::Relaxed));
                eprint!(
                    "\r{name}: t = {t:.4} / {until} s, {rate:.0} steps/s{}",
                    if done { "\n" } else { "   " }
                );
            }
        };
        let result = watched(
            py,
            Duration::from_millis(500),
            || show(false),
            |flag| {
                let mut sink = &shared;
                self.install(|run| run.advance(until, Some(flag), Some(&mut sink)))
            },
        );
        shared
            .t
            .store(self.run.sim().time().to_bits(), Ordering::Relaxed);
        show(true);
        let status = result?.map_err(|e| to_py(py, e))?;
        match status {
            None => Ok("paused".into()),
            Some(Status::Interrupted) => Err(PyKeyboardInterrupt::new_err(format!(
                "interrupted at t = {:.6} s after a checkpoint in {}",
                self.run.sim().time(),
                self.run.out().display()
            ))),
            Some(s) => self.ended(py, s),
        }
    }

    /// Ends the run here: flushes the tables, writes a checkpoint and `run.json` (status
    /// `interrupted` before the end time, so that `oilsph run --resume` or
    /// `Simulation(case, resume=True)` continues it) and gives up the folder's lock. The
    /// particles stay readable; steps are refused.
    fn close(&mut self, py: Python<'_>) -> PyResult<()> {
        if self.run.closed() {
            return Ok(());
        }
        if self.run.ended().is_none() {
            self.run.pause().map_err(|e| to_py(py, e))?;
            self.run
                .finish(Status::Interrupted, false)
                .map_err(|e| to_py(py, e))?;
        }
        self.run.unlock();
        Ok(())
    }

    fn __enter__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    #[pyo3(signature = (*_args))]
    fn __exit__(&mut self, py: Python<'_>, _args: &Bound<'_, PyTuple>) -> PyResult<bool> {
        self.close(py)?;
        Ok(false)
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.run.sim().time()
    }

    /// Steps taken since the start of the run (a resumed run counts from its start).
    #[getter]
    fn steps(&self) -> u64 {
        self.run.sim().steps()
    }

    /// The case's end time (s).
    #[getter]
    fn end(&self) -> f64 {
        self.run.end()
    }

    /// The output folder.
    #[getter]
    fn out(&self) -> PathBuf {
        self.run.out().to_path_buf()
    }

    /// None while the run goes on; "completed" or "unstable" once it has ended.
    #[getter]
    fn status(&self) -> Option<String> {
        self.run.ended().map(|s| s.word().to_string())
    }

    /// The names of the phases, in the order of `particles.phase`.
    #[getter]
    fn phases(&self) -> Vec<String> {
        self.run
            .sim()
            .params()
            .phases
            .iter()
            .map(|p| p.name.clone())
            .collect()
    }

    /// The names of the bodies, in the order of `particles.body`.
    #[getter]
    fn bodies(&self) -> Vec<String> {
        self.run
            .sim()
            .bodies()
            .list
            .iter()
            .map(|b| b.name.clone())
            .collect()
    }

    /// The fluid particles that left the domain and were taken out of the run, as in
    /// `run.json`: a dict with `count`, `share_of_fluid`, `max_share`, `mass_per_phase`
    /// and `first` (the first hundred, each with `id`, `phase`, `t`, `step`, `pos`, `vel`
    /// and `side`).
    #[getter]
    fn removed(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let doc = oilsph_run::runner::removed_json(self.run.sim());
        from_json(py, &doc.to_string())
    }

    /// The particle fields as read-only numpy arrays that share the simulation's memory.
    #[getter]
    fn particles(slf: Bound<'_, Self>) -> Particles {
        Particles { sim: slf.unbind() }
    }

    /// `diagnostics.csv` so far, a dict of arrays by column.
    fn diagnostics_table(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.table(py, oilsph_io::output::DIAGNOSTICS_FILE)
    }

    /// `monitors.csv` so far, a dict of arrays by column (empty for a case without
    /// monitors).
    fn monitors_table(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.table(py, oilsph_io::output::MONITORS_FILE)
    }

    /// `gauges.csv` so far, a dict of arrays by column (empty for a case without gauges).
    fn gauges_table(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.table(py, oilsph_io::gauges::GAUGES_FILE)
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulation({:?}, t={:.6} of {} s, {} particles, out={:?})",
            self.run.case().name,
            self.run.sim().time(),
            self.run.end(),
            self.run.sim().particles.len(),
            self.run.out().display().to_string()
        )
    }
}

/// The particle fields of a simulation. Each attribute is a read-only numpy view of the
/// simulation's current arrays, valid until its next step (the particles are reordered by
/// cell as they move): take it again after `step()` or `run()`.
#[pyclass(module = "oilsph._oilsph", frozen)]
struct Particles {
    sim: Py<Simulation>,
}

/// A read-only 1D view of `data`, owned by `owner`.
///
/// # Safety
/// `data` must stay allocated while `owner` lives (the simulation keeps its particle
/// buffers for its whole life: reordering swaps them with buffers it also keeps).
unsafe fn view1<'py, T: numpy::Element>(
    data: &[T],
    owner: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<T>>> {
    let v = ArrayView1::from(data);
    let a = unsafe { PyArray1::borrow_from_array(&v, owner) };
    a.readwrite().make_nonwriteable();
    Ok(a)
}

/// A read-only (n, 2) view of 2D vectors, owned by `owner`. Same safety as [`view1`].
unsafe fn view2<'py>(
    data: &[glam::DVec2],
    owner: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    // DVec2 is #[repr(C)] { x: f64, y: f64 }: n vectors are 2n contiguous f64.
    let flat = unsafe { std::slice::from_raw_parts(data.as_ptr().cast::<f64>(), data.len() * 2) };
    let v = ArrayView2::from_shape((data.len(), 2), flat)
        .map_err(|e| OilsphError::new_err(e.to_string()))?;
    let a = unsafe { PyArray2::borrow_from_array(&v, owner) };
    a.readwrite().make_nonwriteable();
    Ok(a)
}

impl Particles {
    /// A read-only view of the field that `pick` chooses.
    fn field<'py, T: numpy::Element>(
        &self,
        py: Python<'py>,
        pick: impl Fn(&oilsph_core::particles::Particles) -> &[T],
    ) -> PyResult<Bound<'py, PyArray1<T>>> {
        let sim = self.sim.bind(py);
        let (ptr, len) = {
            let guard = sim.borrow();
            let data: &[T] = pick(&guard.run.sim().particles);
            (data.as_ptr(), data.len())
        };
        // SAFETY: see `view1`; the slice is rebuilt from the borrowed simulation's buffer,
        // which outlives the view because the view owns a reference to the simulation.
        unsafe { view1(std::slice::from_raw_parts(ptr, len), sim.clone().into_any()) }
    }

    /// A read-only (n, 2) view of the vector field that `pick` chooses.
    fn vectors<'py>(
        &self,
        py: Python<'py>,
        pick: impl Fn(&oilsph_core::particles::Particles) -> &[glam::DVec2],
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let sim = self.sim.bind(py);
        let (ptr, len) = {
            let guard = sim.borrow();
            let data = pick(&guard.run.sim().particles);
            (data.as_ptr(), data.len())
        };
        // SAFETY: see `view1`.
        unsafe { view2(std::slice::from_raw_parts(ptr, len), sim.clone().into_any()) }
    }
}

#[pymethods]
impl Particles {
    /// Positions (m), shape (n, 2).
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.vectors(py, |p| &p.pos)
    }

    /// Velocities (m/s), shape (n, 2).
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.vectors(py, |p| &p.vel)
    }

    /// Densities (kg/m³).
    #[getter]
    fn density<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.field(py, |p| &p.rho)
    }

    /// Pressures (Pa).
    #[getter]
    fn pressure<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.field(py, |p| &p.press)
    }

    /// Masses (kg per m of width in 2D).
    #[getter]
    fn mass<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.field(py, |p| &p.mass)
    }

    /// Phase index of each particle (into `Simulation.phases`).
    #[getter]
    fn phase<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u8>>> {
        self.field(py, |p| &p.phase)
    }

    /// Body index of each particle (into `Simulation.bodies`; 65535 for fluid).
    #[getter]
    fn body<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u16>>> {
        self.field(py, |p| &p.body)
    }

    /// Stable identifier of each particle (its index at creation).
    #[getter]
    fn id<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u32>>> {
        self.field(py, |p| &p.id)
    }

    /// Kind of each particle: 0 fluid, 1 boundary.
    #[getter]
    fn kind<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u8>>> {
        let sim = self.sim.bind(py);
        // Kind is #[repr(u8)]: the slice reads as bytes.
        let (ptr, len) = {
            let guard = sim.borrow();
            let data = &guard.run.sim().particles.kind;
            (data.as_ptr().cast::<u8>(), data.len())
        };
        // SAFETY: see `view1`.
        unsafe { view1(std::slice::from_raw_parts(ptr, len), sim.clone().into_any()) }
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.sim.bind(py).borrow().run.sim().particles.len()
    }
}

/// The study folder: `out`, else the default of the study file `path`.
fn folder(py: Python<'_>, path: &Path, out: Option<PathBuf>) -> PyResult<PathBuf> {
    match out {
        Some(o) => Ok(o),
        None => study::default_folder(path).map_err(|e| to_py(py, e.into())),
    }
}

/// The plan of the study file `path` in `out` (default `out/studies/<name>`), with
/// `overrides` (`KEY=VALUE`) applied to every variant last (`None`: those the folder was
/// planned with), as JSON text.
#[pyfunction]
#[pyo3(signature = (path, out = None, overrides = None))]
fn study_plan(
    py: Python<'_>,
    path: PathBuf,
    out: Option<PathBuf>,
    overrides: Option<Vec<String>>,
) -> PyResult<String> {
    let dir = folder(py, &path, out)?;
    let plan = py
        .detach(|| study::plan(&path, &dir, overrides.as_deref()))
        .map_err(|e| to_py(py, e))?;
    serde_json::to_string(&plan).map_err(|e| OilsphError::new_err(e.to_string()))
}

/// The study folder of the study file `path` when none is given (`out/studies/<name>`).
#[pyfunction]
fn study_folder(py: Python<'_>, path: PathBuf) -> PyResult<PathBuf> {
    folder(py, &path, None)
}

/// The names of the variants of the study planned in `dir` that the name patterns `only`
/// select (all for none), in plan order; `StudyError` for a pattern that matches none.
#[pyfunction]
fn study_select(py: Python<'_>, dir: PathBuf, only: Vec<String>) -> PyResult<Vec<String>> {
    let plan = study::read_plan(&dir).map_err(|e| to_py(py, e))?;
    let chosen = study::select(&plan, &only).map_err(|e| to_py(py, e.into()))?;
    Ok(chosen
        .into_iter()
        .map(|k| plan.variants[k].name.clone())
        .collect())
}

/// Runs the variants of the study planned in `dir` here, `jobs` at a time sharing
/// `threads` (default all cores); returns (name, state, message) for each variant, in plan
/// order.
#[pyfunction]
#[pyo3(signature = (dir, jobs = 1, threads = None, only = None))]
fn study_run(
    py: Python<'_>,
    dir: PathBuf,
    jobs: usize,
    threads: Option<usize>,
    only: Option<Vec<String>>,
) -> PyResult<Vec<(String, String, String)>> {
    let plan = study::read_plan(&dir).map_err(|e| to_py(py, e))?;
    let only = only.unwrap_or_default();
    let threads = threads.unwrap_or_else(rayon::current_num_threads);
    let states = watched(
        py,
        Duration::from_secs(3600),
        || {},
        |flag| {
            let opts = study::StudyRunOptions {
                jobs: jobs.max(1),
                threads,
                interrupt: Some(flag),
                progress: None,
                only: &only,
            };
            study::run(&plan, &opts)
        },
    )?
    .map_err(|e| to_py(py, e))?;
    Ok(plan
        .variants
        .iter()
        .zip(states)
        .map(|(v, s)| (v.name.clone(), s.word().to_string(), state_message(&s)))
        .collect())
}

fn state_message(s: &study::VariantState) -> String {
    s.message().to_string()
}

/// Runs the one variant `name` of the study planned in the folder `dir` with `threads`
/// threads: what each task of an executor (Ray) calls. Returns (state, message).
#[pyfunction]
#[pyo3(signature = (dir, name, threads = 1))]
fn study_run_variant(
    py: Python<'_>,
    dir: PathBuf,
    name: String,
    threads: usize,
) -> PyResult<(String, String)> {
    let plan = study::read_plan(&dir).map_err(|e| to_py(py, e))?;
    let state = watched(
        py,
        Duration::from_secs(3600),
        || {},
        |flag| study::run_one(&plan, &name, threads, Some(flag)),
    )?
    .map_err(|e| to_py(py, e))?;
    Ok((state.word().to_string(), state_message(&state)))
}

/// The state of each variant of the study planned in `dir`, from its folder: (name, state,
/// message), in plan order.
#[pyfunction]
fn study_states(py: Python<'_>, dir: PathBuf) -> PyResult<Vec<(String, String, String)>> {
    let plan = study::read_plan(&dir).map_err(|e| to_py(py, e))?;
    Ok(plan
        .variants
        .iter()
        .map(|v| {
            let s = study::state_of(v);
            (v.name.clone(), s.word().to_string(), state_message(&s))
        })
        .collect())
}

/// Writes the report of the study planned in `dir` (with pictures unless `pictures` is
/// false); returns the report's path.
#[pyfunction]
#[pyo3(signature = (dir, pictures = true))]
fn study_report(py: Python<'_>, dir: PathBuf, pictures: bool) -> PyResult<PathBuf> {
    let plan = study::read_plan(&dir).map_err(|e| to_py(py, e))?;
    py.detach(|| study::report(&plan, pictures))
        .map_err(|e| to_py(py, e))
}

/// The validations: (name, summary) of each, in the order `oilsph validate --list` shows.
#[pyfunction]
fn validations() -> Vec<(String, String)> {
    oilsph_validate::registry()
        .iter()
        .map(|e| (e.name.to_string(), e.summary.to_string()))
        .collect()
}

/// Runs the validation `name` as `oilsph validate` does, into `out` (default
/// `out/validate/<name>`), with the GIL released; returns the `metrics.json` it wrote as a
/// dict, with `report` (the path of `report.md`) added. Ctrl-C stops the running case
/// with a checkpoint and raises `KeyboardInterrupt`; bad input raises `OilsphError`.
#[pyfunction]
#[pyo3(signature = (name, out = None, dx = None, quick = false))]
fn validate(
    py: Python<'_>,
    name: String,
    out: Option<PathBuf>,
    dx: Option<f64>,
    quick: bool,
) -> PyResult<Py<PyAny>> {
    let Some(entry) = oilsph_validate::find(&name) else {
        return Err(with_attrs(
            py,
            OilsphError::new_err(format!(
                "unknown validation `{name}`; known validations: {}",
                oilsph_validate::known_names()
            )),
            &[("fix", Some("see oilsph.validations()".to_string()))],
        ));
    };
    if let Some(dx) = dx {
        if !(dx > 0.0 && dx.is_finite()) {
            return Err(OilsphError::new_err(format!(
                "dx must be a positive number of metres, got {dx}"
            )));
        }
    }
    let dir = out.unwrap_or_else(|| PathBuf::from("out/validate").join(entry.name));
    std::fs::create_dir_all(&dir)
        .map_err(|e| OilsphError::new_err(format!("{}: {e}", dir.display())))?;
    watched(
        py,
        Duration::from_secs(3600),
        || {},
        |flag| {
            let mut ctx = oilsph_validate::Context::quiet(&dir, dx, quick);
            ctx.interrupt = Some(flag);
            oilsph_validate::run_entry(&entry, &ctx)
        },
    )?
    .map_err(|e| OilsphError::new_err(format!("validation {name}: {e}")))?;
    let report = dir.join("report.md");
    let json_path = dir.join("metrics.json");
    let text = std::fs::read_to_string(&json_path)
        .map_err(|e| OilsphError::new_err(format!("{}: {e}", json_path.display())))?;
    let doc = from_json(py, &text)?;
    doc.bind(py)
        .set_item("report", report.display().to_string())?;
    Ok(doc)
}

/// The native part of the `oilsph` package.
#[pymodule]
fn _oilsph(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("OilsphError", py.get_type::<OilsphError>())?;
    m.add("CaseError", py.get_type::<CaseError>())?;
    m.add("UnstableError", py.get_type::<UnstableError>())?;
    m.add("StudyError", py.get_type::<StudyError>())?;
    m.add_class::<Case>()?;
    m.add_class::<Simulation>()?;
    m.add_class::<Particles>()?;
    m.add_function(wrap_pyfunction!(study_plan, m)?)?;
    m.add_function(wrap_pyfunction!(study_folder, m)?)?;
    m.add_function(wrap_pyfunction!(study_select, m)?)?;
    m.add_function(wrap_pyfunction!(study_run, m)?)?;
    m.add_function(wrap_pyfunction!(study_run_variant, m)?)?;
    m.add_function(wrap_pyfunction!(study_states, m)?)?;
    m.add_function(wrap_pyfunction!(study_report, m)?)?;
    m.add_function(wrap_pyfunction!(validations, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    Ok(())
}
