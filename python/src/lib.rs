//! `endonav._endonav`: the Rust simulator seen from Python.
//!
//! Two classes, both thin: [`Sim`] (one simulation, for `endonav.VesselNavEnv`) and [`VecSim`]
//! (N simulations over one shared compiled model, stepped in parallel with the GIL released,
//! for `endonav.VesselNavVectorEnv`). The observation is `endonav::task::Observation::vector` —
//! the very vector the `.npz` export writes — so environment and datasets agree.
//!
//! Arrays cross the boundary as little-endian f64 `bytearray`s (wrapped by `numpy.frombuffer` on
//! the Python side, writable because a `bytearray` is), which keeps the module free of the numpy
//! C API and abi3-compatible.

use std::sync::Arc;

use endonav::actuation::{Action, Currents};
use endonav::math::Vec3;
use endonav::spec::Layer;
use endonav::task::{OBS_DIM, OBSERVATION_NAMES, OBSERVATION_SCALE, Scenario};
use endonav::{Model, Simulation, Spec, StepOutcome};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyByteArray;
use rayon::prelude::*;

create_exception!(
    _endonav,
    SimulationError,
    PyRuntimeError,
    "A step failed (the state blew up or went through the wall)."
);

/// What `step` and `step_currents` return: (obs, reward, terminated, truncated, exited,
/// d_target \[m\], ‖F_c‖ \[N\]) — the reward the decision's sum, the rest as its last step
/// left them.
#[allow(clippy::type_complexity)]
fn step_tuple(
    sim: &Simulation,
    reward: f64,
    out: &StepOutcome,
) -> (Vec<f64>, f64, bool, bool, bool, f64, f64) {
    (
        obs_of(sim).to_vec(),
        reward,
        out.terminated,
        out.truncated,
        out.exited,
        out.d_target,
        out.forces.contact_magnitude(),
    )
}

/// The observation of the simulation's current state (`docs/python.md`).
fn obs_of(sim: &Simulation) -> [f64; OBS_DIM] {
    sim.observation().vector(sim.model().anatomy())
}

/// One spec layer handed over by the Python package: `(kind, origin, value)` with kind
/// `"toml"` (value: TOML text), `"file"` (value: a spec file's path; its relative paths are
/// relative to its folder, as for `endonav run --spec`) or `"dict"` (value: a dict of
/// sections, converted through serde — no TOML is written).
type PyLayer<'py> = (String, String, Bound<'py, PyAny>);

fn spec_error(e: endonav::error::SpecError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The [`Layer`] of one Python layer.
fn layer(kind: &str, origin: &str, value: &Bound<'_, PyAny>) -> PyResult<Layer> {
    match kind {
        "toml" => Layer::toml(origin, &value.extract::<String>()?).map_err(spec_error),
        "file" => {
            Layer::file(std::path::Path::new(&value.extract::<String>()?)).map_err(spec_error)
        }
        "dict" => {
            let v: toml::Value = pythonize::depythonize(value)
                .map_err(|e| PyValueError::new_err(format!("{origin}: {e}")))?;
            Layer::from_serde(origin, &v).map_err(spec_error)
        }
        other => Err(PyValueError::new_err(format!(
            "{origin}: unknown layer kind `{other}` (toml, file or dict)"
        ))),
    }
}

/// Compiles the spec made of the scenario preset `scenario` (if given) and `layers` over the
/// defaults, through `Spec::resolve` — the same order as `endonav run`.
fn compile(scenario: Option<&str>, layers: &[PyLayer<'_>]) -> PyResult<Arc<Model>> {
    let mut all = Vec::new();
    if let Some(name) = scenario {
        all.push(Scenario::layer_named(name).map_err(spec_error)?);
    }
    for (kind, origin, value) in layers {
        all.push(layer(kind, origin, value)?);
    }
    let spec = Spec::resolve(&all).map_err(spec_error)?;
    let model = Model::compile(&spec).map_err(spec_error)?;
    Ok(Arc::new(model))
}

/// Resets `sim` with `seed`, then moves the target to `target` \[m\] if given.
fn reset(sim: &mut Simulation, seed: u64, target: Option<[f64; 3]>) {
    sim.reset(seed);
    if let Some(t) = target {
        let t = Vec3::from(t);
        let d = sim.data_mut();
        d.target = t;
        d.d_target = (d.position - t).norm();
        sim.forward();
    }
}

/// Below this many simulations a vector step runs on the calling thread.
const PARALLEL_MIN: usize = 8;

fn step_error(e: endonav::error::StepError) -> PyErr {
    SimulationError::new_err(e.to_string())
}

fn f64_bytes<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyByteArray> {
    let mut b = Vec::with_capacity(v.len() * 8);
    for x in v {
        b.extend_from_slice(&x.to_le_bytes());
    }
    PyByteArray::new(py, &b)
}

fn read_f64(bytes: &[u8], n: usize, what: &str) -> PyResult<Vec<f64>> {
    if bytes.len() != n * 8 {
        return Err(PyValueError::new_err(format!(
            "{what}: expected {n} float64 values ({} bytes), got {} bytes",
            n * 8,
            bytes.len()
        )));
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect())
}

/// One simulation.
#[pyclass(module = "endonav._endonav")]
struct Sim {
    sim: Simulation,
}

#[pymethods]
impl Sim {
    /// `Sim(scenario, layers)`: layers are `(kind, origin, value)` triples laid over the
    /// defaults (kind `"toml"`, `"file"` or `"dict"`).
    #[new]
    #[pyo3(signature = (scenario=None, layers=Vec::new()))]
    fn new(scenario: Option<&str>, layers: Vec<PyLayer<'_>>) -> PyResult<Self> {
        Ok(Self {
            sim: Simulation::from_model(compile(scenario, &layers)?),
        })
    }

    /// Starts an episode; returns the observation as a list of floats.
    #[pyo3(signature = (seed, target=None))]
    fn reset(&mut self, seed: u64, target: Option<[f64; 3]>) -> Vec<f64> {
        reset(&mut self.sim, seed, target);
        obs_of(&self.sim).to_vec()
    }

    /// One decision with the commanded gradient \[T/m\] held for `task.control_dt / dt`
    /// physics steps (one when unset; fewer if the episode ends): `(obs, reward, terminated,
    /// truncated, exited, d_target, contact_force)`, the reward summed over the steps.
    #[allow(clippy::type_complexity)]
    fn step(
        &mut self,
        py: Python<'_>,
        action: [f64; 3],
    ) -> PyResult<(Vec<f64>, f64, bool, bool, bool, f64, f64)> {
        let sim = &mut self.sim;
        let r = py
            .detach(|| sim.step_decision(Vec3::from(action)))
            .map_err(step_error)?;
        Ok(step_tuple(sim, r.reward, sim.last_outcome()))
    }

    /// One decision with the commanded gradient \[T/m\] and the direction of the field the
    /// `field` mode makes at the robot (`Action::Directed`; zero: the spec's): as `step`.
    #[allow(clippy::type_complexity)]
    fn step_field(
        &mut self,
        py: Python<'_>,
        action: [f64; 3],
        direction: [f64; 3],
    ) -> PyResult<(Vec<f64>, f64, bool, bool, bool, f64, f64)> {
        let a = Action::Directed {
            gradient: Vec3::from(action),
            direction: Vec3::from(direction),
        };
        let sim = &mut self.sim;
        let r = py.detach(|| sim.step_decision(a)).map_err(step_error)?;
        Ok(step_tuple(sim, r.reward, sim.last_outcome()))
    }

    /// One decision with coil currents \[A\] (`[actuation] mode = "currents"`): as `step`.
    #[allow(clippy::type_complexity)]
    fn step_currents(
        &mut self,
        py: Python<'_>,
        currents: Vec<f64>,
    ) -> PyResult<(Vec<f64>, f64, bool, bool, bool, f64, f64)> {
        let c = Currents::new(&currents).ok_or_else(|| {
            PyValueError::new_err(format!("{} currents: too many", currents.len()))
        })?;
        let sim = &mut self.sim;
        let r = py
            .detach(|| sim.step_decision(Action::Currents(c)))
            .map_err(step_error)?;
        Ok(step_tuple(sim, r.reward, sim.last_outcome()))
    }

    /// `"gradient"`, `"currents"` or `"field"` (`[actuation] mode`).
    #[getter]
    fn actuation_mode(&self) -> &'static str {
        match self.sim.model().spec().actuation.mode {
            endonav::spec::ActuationMode::Gradient => "gradient",
            endonav::spec::ActuationMode::Currents => "currents",
            endonav::spec::ActuationMode::Field => "field",
        }
    }

    /// Each coil's current limit \[A\] in a coil mode (empty in the gradient mode).
    #[getter]
    fn max_currents(&self) -> Vec<f64> {
        self.sim
            .model()
            .drive()
            .map(|d| d.system.coils.iter().map(|c| c.max_current).collect())
            .unwrap_or_default()
    }

    /// The coil currents held through the last step \[A\] (coil modes; empty otherwise).
    fn currents(&self) -> Vec<f64> {
        self.sim.data().currents.as_slice().to_vec()
    }

    /// The current observation.
    fn observation(&self) -> Vec<f64> {
        obs_of(&self.sim).to_vec()
    }

    /// Position \[m\], velocity \[m/s\], applied gradient \[T/m\], target \[m\] and time \[s\].
    #[allow(clippy::type_complexity)]
    fn state(&self) -> ([f64; 3], [f64; 3], [f64; 3], [f64; 3], f64) {
        let d = self.sim.data();
        (
            d.position.into(),
            d.velocity.into(),
            d.gradient.into(),
            d.target.into(),
            d.t,
        )
    }

    /// The coil limit \[T/m\].
    #[getter]
    fn max_gradient(&self) -> f64 {
        self.sim.model().coils().max_gradient
    }

    /// The logged step \[s\].
    #[getter]
    fn dt(&self) -> f64 {
        self.sim.model().dt()
    }

    /// Steps until the time limit.
    #[getter]
    fn max_steps(&self) -> u64 {
        self.sim.model().task().max_steps
    }

    /// The control period \[s\]: `task.control_dt`, or `dt` when unset.
    #[getter]
    fn control_dt(&self) -> f64 {
        let m = self.sim.model();
        m.task().control_dt.unwrap_or(m.dt())
    }

    /// Physics steps per decision (`control_dt / dt`).
    #[getter]
    fn decision_steps(&self) -> u64 {
        self.sim.model().task().decision_steps
    }

    /// The complete resolved spec as TOML.
    #[getter]
    fn spec_toml(&self) -> String {
        self.sim.model().spec().to_toml()
    }
}

/// N simulations of one model, stepped in parallel inside Rust with the GIL released.
///
/// Autoreset follows Gymnasium's "next step" mode: a sub-simulation whose episode ended is
/// reset on the following `step` call (with the seed the caller passes for it), and that call
/// returns its first observation with reward 0 and no termination.
#[pyclass(module = "endonav._endonav")]
struct VecSim {
    sims: Vec<Simulation>,
    obs: Vec<f64>,
    rewards: Vec<f64>,
    terminated: Vec<u8>,
    truncated: Vec<u8>,
}

#[pymethods]
impl VecSim {
    #[new]
    #[pyo3(signature = (num_envs, scenario=None, layers=Vec::new()))]
    fn new(num_envs: usize, scenario: Option<&str>, layers: Vec<PyLayer<'_>>) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(PyValueError::new_err("num_envs must be at least 1"));
        }
        let model = compile(scenario, &layers)?;
        let sims = (0..num_envs)
            .map(|_| Simulation::from_model(model.clone()))
            .collect();
        Ok(Self {
            sims,
            obs: vec![0.0; num_envs * OBS_DIM],
            rewards: vec![0.0; num_envs],
            terminated: vec![0; num_envs],
            truncated: vec![0; num_envs],
        })
    }

    /// Number of simulations.
    #[getter]
    fn num_envs(&self) -> usize {
        self.sims.len()
    }

    /// Resets every simulation with its seed; returns the observations (bytearray, n × OBS_DIM
    /// f64).
    #[pyo3(signature = (seeds, target=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Vec<u64>,
        target: Option<[f64; 3]>,
    ) -> PyResult<Bound<'py, PyByteArray>> {
        if seeds.len() != self.sims.len() {
            return Err(PyValueError::new_err(format!(
                "{} seeds for {} environments",
                seeds.len(),
                self.sims.len()
            )));
        }
        let (sims, obs) = (&mut self.sims, &mut self.obs);
        py.detach(|| {
            sims.par_iter_mut()
                .zip(obs.par_chunks_mut(OBS_DIM))
                .zip(seeds.par_iter())
                .for_each(|((s, o), &seed)| {
                    reset(s, seed, target);
                    o.copy_from_slice(&obs_of(s));
                })
        });
        Ok(f64_bytes(py, &self.obs))
    }

    /// Steps every simulation by one decision (`task.control_dt / dt` physics steps with its
    /// action held, fewer if its episode ends; rewards summed): `actions` are n × 3 f64 bytes
    /// \[T/m\]; `reset_seeds`, if given,
    /// has one entry per simulation, `None` or the seed to reset it with instead of stepping.
    /// Returns `(obs, rewards, terminated, truncated)` as bytearrays (f64, f64, u8, u8).
    #[pyo3(signature = (actions, reset_seeds=None))]
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &[u8],
        reset_seeds: Option<Vec<Option<u64>>>,
    ) -> PyResult<(
        Bound<'py, PyByteArray>,
        Bound<'py, PyByteArray>,
        Bound<'py, PyByteArray>,
        Bound<'py, PyByteArray>,
    )> {
        let n = self.sims.len();
        let a = read_f64(actions, n * 3, "actions")?;
        let seeds = reset_seeds.unwrap_or_else(|| vec![None; n]);
        if seeds.len() != n {
            return Err(PyValueError::new_err(format!(
                "{} reset seeds for {n} environments",
                seeds.len()
            )));
        }
        let Self {
            sims,
            obs,
            rewards,
            terminated,
            truncated,
        } = self;
        let work = |i: usize,
                    s: &mut Simulation,
                    o: &mut [f64],
                    r: &mut f64,
                    te: &mut u8,
                    tr: &mut u8|
         -> Result<(), (usize, endonav::error::StepError)> {
            if let Some(seed) = seeds[i] {
                reset(s, seed, None);
                *r = 0.0;
                *te = 0;
                *tr = 0;
            } else {
                let d = s
                    .step_decision(Vec3::new(a[3 * i], a[3 * i + 1], a[3 * i + 2]))
                    .map_err(|e| (i, e))?;
                let out = s.last_outcome();
                *r = d.reward;
                *te = out.terminated as u8;
                *tr = out.truncated as u8;
            }
            o.copy_from_slice(&obs_of(s));
            Ok(())
        };
        let result = py.detach(|| {
            if n < PARALLEL_MIN {
                // A few simulations: waking the thread pool costs more than it saves.
                sims.iter_mut()
                    .zip(obs.chunks_mut(OBS_DIM))
                    .zip(rewards.iter_mut())
                    .zip(terminated.iter_mut())
                    .zip(truncated.iter_mut())
                    .enumerate()
                    .try_for_each(|(i, ((((s, o), r), te), tr))| work(i, s, o, r, te, tr))
            } else {
                let chunk = n.div_ceil(rayon::current_num_threads().max(1) * 4).max(1);
                sims.par_iter_mut()
                    .zip(obs.par_chunks_mut(OBS_DIM))
                    .zip(rewards.par_iter_mut())
                    .zip(terminated.par_iter_mut())
                    .zip(truncated.par_iter_mut())
                    .enumerate()
                    .with_min_len(chunk)
                    .try_for_each(|(i, ((((s, o), r), te), tr))| work(i, s, o, r, te, tr))
            }
        });
        if let Err((i, e)) = result {
            return Err(SimulationError::new_err(format!("environment {i}: {e}")));
        }
        Ok((
            f64_bytes(py, &self.obs),
            f64_bytes(py, &self.rewards),
            PyByteArray::new(py, &self.terminated),
            PyByteArray::new(py, &self.truncated),
        ))
    }

    /// The single environment's step info of every simulation, from its last physics step:
    /// `(exited, d_target, contact_force)` as bytearrays (u8, f64 \[m\], f64 \[N\]). The entries
    /// of a simulation that the last `step` call reset carry no step's info (the Python side
    /// masks them out).
    #[allow(clippy::type_complexity)]
    fn infos<'py>(
        &self,
        py: Python<'py>,
    ) -> (
        Bound<'py, PyByteArray>,
        Bound<'py, PyByteArray>,
        Bound<'py, PyByteArray>,
    ) {
        let n = self.sims.len();
        let (mut exited, mut d, mut f) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n * 8),
            Vec::with_capacity(n * 8),
        );
        for s in &self.sims {
            let out = s.last_outcome();
            exited.push(out.exited as u8);
            d.extend_from_slice(&out.d_target.to_le_bytes());
            f.extend_from_slice(&out.forces.contact_magnitude().to_le_bytes());
        }
        (
            PyByteArray::new(py, &exited),
            PyByteArray::new(py, &d),
            PyByteArray::new(py, &f),
        )
    }

    /// The coil limit \[T/m\].
    #[getter]
    fn max_gradient(&self) -> f64 {
        self.sims[0].model().coils().max_gradient
    }

    /// The logged step \[s\].
    #[getter]
    fn dt(&self) -> f64 {
        self.sims[0].model().dt()
    }

    /// The control period \[s\]: `task.control_dt`, or `dt` when unset.
    #[getter]
    fn control_dt(&self) -> f64 {
        let m = self.sims[0].model();
        m.task().control_dt.unwrap_or(m.dt())
    }

    /// The complete resolved spec as TOML.
    #[getter]
    fn spec_toml(&self) -> String {
        self.sims[0].model().spec().to_toml()
    }
}

/// The names (with units) of the observation components, in order.
#[pyfunction]
fn observation_names() -> Vec<&'static str> {
    OBSERVATION_NAMES.to_vec()
}

/// A characteristic scale of each observation component, in its unit
/// (`endonav::task::OBSERVATION_SCALE`, `docs/python.md`).
#[pyfunction]
fn observation_scale() -> Vec<f64> {
    OBSERVATION_SCALE.to_vec()
}

/// Writes the D4RL-style `.npz` of a run folder or a batch folder (`endonav export`), the
/// observations in `dtype` (`"float32"` or `"float64"`): returns `(episodes, transitions)`.
#[pyfunction]
#[pyo3(signature = (input, out, dtype="float32"))]
fn export_npz(
    py: Python<'_>,
    input: std::path::PathBuf,
    out: std::path::PathBuf,
    dtype: &str,
) -> PyResult<(usize, usize)> {
    let dtype: endonav::export::ObsDtype = dtype.parse().map_err(PyValueError::new_err)?;
    let s = py
        .detach(|| {
            let episodes = endonav::batch::episode_folders(&input).map_err(|e| e.to_string())?;
            endonav::export::export_npz_as(&episodes, &out, dtype).map_err(|e| e.to_string())
        })
        .map_err(PyValueError::new_err)?;
    Ok((s.episodes, s.transitions))
}

/// The scenario presets: `(name, summary)`.
#[pyfunction]
fn scenarios() -> Vec<(&'static str, &'static str)> {
    endonav::task::SCENARIOS
        .iter()
        .map(|s| (s.name, s.summary))
        .collect()
}

#[pymodule]
fn _endonav(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Sim>()?;
    m.add_class::<VecSim>()?;
    m.add_function(wrap_pyfunction!(observation_names, m)?)?;
    m.add_function(wrap_pyfunction!(observation_scale, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(export_npz, m)?)?;
    m.add("OBS_DIM", OBS_DIM)?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
