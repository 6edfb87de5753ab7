//! `kiln._kiln`: the Rust half of the `kiln` Python module. Scenarios (a file and the keys set
//! on it, validated by kiln's own loader), whole runs (`kiln run` in-process: its folder, its
//! progress, Ctrl-C stopping it with its state written), and a GPU simulation stepped from
//! Python that hands out its arrays as numpy copies. The Python half (`kiln/__init__.py`)
//! turns values into TOML and JSON into dicts.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

use kiln::gpu::{GpuContext, GpuSimulation};
use kiln::scene::{Override, Scene};
use kiln::state::SimState;

/// The process's GPU device, opened at the first simulation or run and kept (opening one
/// takes a second; every simulation of the process shares it, as wgpu allows).
fn device() -> PyResult<&'static GpuContext> {
    static DEVICE: OnceLock<GpuContext> = OnceLock::new();
    if let Some(ctx) = DEVICE.get() {
        return Ok(ctx);
    }
    let ctx = GpuContext::new().map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    for note in &ctx.notes {
        eprintln!("kiln: {note}");
    }
    Ok(DEVICE.get_or_init(|| ctx))
}

fn error(e: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(e.to_string())
}

/// A scenario file and the keys set on it (as `kiln run --set`), validated on every use.
#[pyclass(module = "kiln._kiln")]
#[derive(Clone)]
struct Scenario {
    path: PathBuf,
    overrides: Vec<Override>,
}

#[pymethods]
impl Scenario {
    /// Reads and validates the scenario at `path`.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let s = Scenario {
            path,
            overrides: Vec::new(),
        };
        s.scene()?;
        Ok(s)
    }

    /// Sets `key` (a `--set` path: `container.rpm`, `material.glass.friction`,
    /// `output.image[0].every`) to `value`, a TOML literal (`"10"`, `"\"left_right\""`); the
    /// scenario with it must validate (else it is left as it was).
    fn set_literal(&mut self, key: &str, value: &str) -> PyResult<()> {
        self.set_literals(vec![(key.to_string(), value.to_string())])
    }

    /// Sets every (key, TOML literal) pair, then validates once: keys that only make sense
    /// together (a shorter run and its image times) go in one call. Nothing changes if the
    /// result is refused.
    fn set_literals(&mut self, pairs: Vec<(String, String)>) -> PyResult<()> {
        let mut next = self.clone();
        for (key, value) in pairs {
            let o: Override = format!("{key}={value}")
                .parse()
                .map_err(|e: String| PyValueError::new_err(e))?;
            next.overrides.retain(|x| x.path != o.path);
            next.overrides.push(o);
        }
        next.scene()?;
        *self = next;
        Ok(())
    }

    /// The scenario as TOML, with every key set.
    fn to_toml(&self) -> PyResult<String> {
        Ok(self.scene()?.source)
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> PyResult<String> {
        Ok(self.scene()?.name)
    }

    /// Its output folder (the key `output.folder`, or `out/<name>`).
    #[getter]
    fn output(&self) -> PyResult<PathBuf> {
        Ok(self.scene()?.output)
    }

    /// The keys set, as `--set` arguments.
    #[getter]
    fn sets(&self) -> Vec<String> {
        self.overrides.iter().map(|o| o.to_string()).collect()
    }

    fn __repr__(&self) -> String {
        format!("Scenario({:?}, sets={:?})", self.path, self.sets())
    }
}

impl Scenario {
    fn scene(&self) -> PyResult<Scene> {
        kiln::scene::load_scene_with(&self.path, &self.overrides)
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }
}

/// Runs `scenario` as `kiln run` does, into `out` (default: its output folder), resuming from
/// the folder's newest state if `resume`; returns the text of its `summary.json`. Ctrl-C
/// stops it at its next batch with the state written, then raises KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (scenario, out=None, resume=false, progress=true))]
fn run(
    py: Python<'_>,
    scenario: &Scenario,
    out: Option<PathBuf>,
    resume: bool,
    progress: bool,
) -> PyResult<String> {
    let mut scene = scenario.scene()?;
    if let Some(out) = out {
        scene.output = out;
    }
    let ctx = device()?;
    let interrupt = Arc::new(AtomicBool::new(false));
    let opts = kiln::run::RunOptions {
        resume: resume.then_some(kiln::run::Resume::Latest),
        interrupt: Some(interrupt.clone()),
        progress,
        ..Default::default()
    };
    // The run goes on in a thread of its own, so that this one sees Python's signals.
    let worker = {
        let scene = scene.clone();
        std::thread::spawn(move || {
            kiln::run::run_scene(ctx, &scene, &opts).map_err(|e| e.to_string())
        })
    };
    let mut interrupted = false;
    while !worker.is_finished() {
        std::thread::sleep(std::time::Duration::from_millis(50));
        if !interrupted && py.check_signals().is_err() {
            interrupt.store(true, Ordering::Relaxed);
            interrupted = true;
        }
    }
    let summary = worker
        .join()
        .map_err(|_| PyRuntimeError::new_err("the run panicked"))?
        .map_err(PyRuntimeError::new_err)?;
    if interrupted {
        return Err(PyKeyboardInterrupt::new_err(format!(
            "run stopped at step {}; its state is in {} (resume=True goes on)",
            summary.steps,
            summary.state_path.display()
        )));
    }
    let path = scene.output.join(kiln::run::SUMMARY_FILE);
    std::fs::read_to_string(&path).map_err(|e| error(format!("{}: {e}", path.display())))
}

/// A scene's particles on the GPU, stepped from Python. Arrays are copies of the free
/// particles' values, in SI units, read back at the current step.
#[pyclass(module = "kiln._kiln", unsendable, subclass)]
struct Simulation {
    scene: Scene,
    gpu: GpuSimulation<'static>,
}

#[pymethods]
impl Simulation {
    /// The scenario's initial fill on the GPU (step 0), or the state in `state` (a state or
    /// checkpoint file of this scenario, checked as `kiln run --resume` checks it).
    #[new]
    #[pyo3(signature = (scenario, state=None))]
    fn new(scenario: &Scenario, state: Option<PathBuf>) -> PyResult<Self> {
        let scene = scenario.scene()?;
        let initial = match state {
            Some(path) => {
                kiln::run::read_state_file(&path, Some(&scene))
                    .map_err(error)?
                    .state
            }
            None => SimState {
                step: 0,
                particles: kiln::setup::initial_particles(&scene).map_err(error)?,
                contacts: Vec::new(),
                plane_contacts: Vec::new(),
                grid: None,
            },
        };
        let gpu = GpuSimulation::new(device()?, &scene, &initial).map_err(error)?;
        Ok(Simulation { scene, gpu })
    }

    /// Takes `steps` more steps (Ctrl-C between batches of 1 000 raises KeyboardInterrupt,
    /// the simulation whole at the step reached).
    fn advance(&mut self, py: Python<'_>, steps: u64) -> PyResult<()> {
        let target = self.gpu.step() + steps;
        while self.gpu.step() < target {
            let next = (self.gpu.step() + 1000).min(target);
            self.gpu.advance_to(next).map_err(error)?;
            py.check_signals()?;
        }
        Ok(())
    }

    /// The step reached.
    #[getter]
    fn step(&self) -> u64 {
        self.gpu.step()
    }

    /// Simulated time [s].
    #[getter]
    fn time(&self) -> f64 {
        self.gpu.step() as f64 * self.scene.time.dt
    }

    /// Time step [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.scene.time.dt
    }

    /// The number of free particles (rows of the arrays).
    #[getter]
    fn particles(&self) -> PyResult<usize> {
        Ok(self.state()?.particles.n_free)
    }

    /// Positions [m], shape (n, 3).
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let s = self.state()?;
        rows(py, &s.particles.position[..s.particles.n_free])
    }

    /// Velocities [m/s] (half step, leapfrog), shape (n, 3).
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let s = self.state()?;
        rows(py, &s.particles.velocity[..s.particles.n_free])
    }

    /// Angular velocities [rad/s], shape (n, 3).
    fn spins<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let s = self.state()?;
        rows(py, &s.particles.omega[..s.particles.n_free])
    }

    /// Orientations as unit quaternions (w, x, y, z), body to world, shape (n, 4).
    fn orientations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let s = self.state()?;
        let q: Vec<Vec<f64>> = s.particles.orientation[..s.particles.n_free]
            .iter()
            .map(|q| vec![q.w, q.x, q.y, q.z])
            .collect();
        PyArray2::from_vec2(py, &q).map_err(error)
    }

    /// Radii [m], shape (n,).
    fn radii<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let s = self.state()?;
        Ok(PyArray1::from_slice(
            py,
            &s.particles.radius[..s.particles.n_free],
        ))
    }

    /// Species indices (the scenario's `[[species]]` order), shape (n,).
    fn species<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u32>>> {
        let s = self.state()?;
        Ok(PyArray1::from_slice(
            py,
            &s.particles.body[..s.particles.n_free],
        ))
    }

    /// The species' names, in index order.
    #[getter]
    fn species_names(&self) -> Vec<String> {
        self.scene.species.iter().map(|s| s.name.clone()).collect()
    }

    /// Temperatures [K], shape (n,); an error for a scene without `[heat]`.
    fn temperatures<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if self.scene.heat.is_none() {
            return Err(PyValueError::new_err(format!(
                "{}: the scene has no [heat] table, so no temperatures",
                self.scene.name
            )));
        }
        let s = self.state()?;
        Ok(PyArray1::from_slice(
            py,
            &s.particles.temperature[..s.particles.n_free],
        ))
    }

    /// The reduced statistics at the current step (the columns of `stats.csv`), as a dict.
    fn stats(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let s = self.gpu.stats();
        let d = pyo3::types::PyDict::new(py);
        d.set_item("step", s.step)?;
        d.set_item("time_s", s.time)?;
        d.set_item("kinetic_translational_J", s.kinetic_translational)?;
        d.set_item("kinetic_rotational_J", s.kinetic_rotational)?;
        d.set_item("contacts", s.contacts)?;
        d.set_item("max_overlap_m", s.max_overlap)?;
        d.set_item("com_x_m", s.com_x)?;
        d.set_item("com_y_m", s.com_y)?;
        d.set_item("max_speed_m_per_s", s.max_speed)?;
        if let Some(t) = s.mean_temperature {
            d.set_item("mean_temperature_K", t)?;
        }
        Ok(d.into_any().unbind())
    }

    /// Writes the current state as a state file (JSON, or MessagePack where `path` ends in
    /// `.msgpack`) that `kiln run --resume PATH`, `kiln render` and `Simulation(..., state=)`
    /// read. Its run record starts here: a run resumed from it analyses the steps after it.
    fn write_state(&self, path: PathBuf) -> PyResult<()> {
        let state = self.state()?;
        let file = kiln::run::StateFile {
            format: kiln::run::STATE_FORMAT.into(),
            scene: self.scene.name.clone(),
            dt: self.scene.time.dt,
            time: state.step as f64 * self.scene.time.dt,
            complete: false,
            scenario: self.scene.source.clone(),
            state,
            record: Default::default(),
        };
        kiln::run::write_state_file(&path, &file).map_err(error)
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulation({:?}, step={}, t={:.6} s)",
            self.scene.name,
            self.gpu.step(),
            self.time()
        )
    }
}

impl Simulation {
    fn state(&self) -> PyResult<SimState> {
        self.gpu.read_state().map_err(error)
    }
}

/// Vectors as an (n, 3) array.
fn rows<'py>(py: Python<'py>, v: &[glam::DVec3]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = v.iter().flat_map(|x| [x.x, x.y, x.z]).collect();
    numpy::PyArray1::from_vec(py, flat)
        .reshape([v.len(), 3])
        .map_err(error)
}

/// The GPU adapter kiln opens, in words.
#[pyfunction]
fn adapter() -> PyResult<String> {
    Ok(device()?.describe())
}

/// Every scenario key as Markdown (`kiln keys`).
#[pyfunction]
fn keys() -> PyResult<String> {
    kiln::scene::keys::markdown().map_err(error)
}

#[pymodule]
fn _kiln(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Scenario>()?;
    m.add_class::<Simulation>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(adapter, m)?)?;
    m.add_function(wrap_pyfunction!(keys, m)?)?;
    Ok(())
}
