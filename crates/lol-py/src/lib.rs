//! The `lossofload._core` extension: a thin pyo3 binding of lol-core.
//! No physics here: array conversion, error mapping, GIL release, panic fencing.

use lol_core::dynamics::{CoupledState, N_COUPLED, N_FREE};
use lol_core::forces::damping::RollDamping as CoreRollDamping;
use lol_core::forces::table::HydrostaticTable as CoreTable;
use lol_core::forces::{ConvolutionRadiation as CoreConvolution, StateSpaceRadiation as CoreRadiation};
use lol_core::forces::{LinearHydrostatics as CoreLinear, ShipForce};
use lol_core::model::{RigidBody, System as CoreSystem};
use lol_core::statics::{self, Support};
use lol_core::stepper::{self, Mech, RunOutput, RunSpec, SimState, CHANNELS};
use lol_core::sweep::{self, EarlyStop, SweepSpec};
use nalgebra::{Matrix3, SVector, Vector3};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Arc;

create_exception!(
    _core,
    SimulationError,
    PyRuntimeError,
    "A simulation that could not go on (a force model out of range, a non-finite state, a failed solve)."
);

/// lol-core's error as a Python exception (orphan rule: a newtype).
struct CoreError(lol_core::Error);

impl From<lol_core::Error> for CoreError {
    fn from(e: lol_core::Error) -> Self {
        CoreError(e)
    }
}

impl From<CoreError> for PyErr {
    fn from(e: CoreError) -> PyErr {
        match e.0 {
            lol_core::Error::InvalidInput { .. } => PyValueError::new_err(e.0.to_string()),
            other => SimulationError::new_err(other.to_string()),
        }
    }
}

/// Runs `f`, turning a Rust panic into a SimulationError instead of an abort.
fn fenced<T>(f: impl FnOnce() -> Result<T, CoreError>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r.map_err(PyErr::from),
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown".into());
            Err(SimulationError::new_err(format!("internal error in lol-core (please report): {msg}")))
        }
    }
}

fn mat3(name: &str, a: PyReadonlyArray2<f64>) -> PyResult<Matrix3<f64>> {
    let a = a.as_array();
    if a.shape() != [3, 3] {
        return Err(PyValueError::new_err(format!("{name} must be a 3x3 array, got shape {:?}", a.shape())));
    }
    Ok(Matrix3::from_fn(|i, j| a[[i, j]]))
}

fn vec3_pair(name: &str, a: PyReadonlyArray2<f64>) -> PyResult<[Vector3<f64>; 2]> {
    let a = a.as_array();
    if a.shape() != [2, 3] {
        return Err(PyValueError::new_err(format!("{name} must have shape (2, 3), got {:?}", a.shape())));
    }
    Ok([Vector3::new(a[[0, 0]], a[[0, 1]], a[[0, 2]]), Vector3::new(a[[1, 0]], a[[1, 1]], a[[1, 2]])])
}

fn svec<const N: usize>(name: &str, a: &[f64]) -> PyResult<SVector<f64, N>> {
    if a.len() != N {
        return Err(PyValueError::new_err(format!("{name} must have {N} elements, got {}", a.len())));
    }
    Ok(SVector::<f64, N>::from_column_slice(a))
}

/// Linear hydrostatics `Q = [B, 0, 0] - K [z - z_ref, roll - roll_ref, pitch - pitch_ref]`.
#[pyclass(frozen, module = "lossofload._core")]
struct LinearHydrostatics {
    inner: CoreLinear,
}

#[pymethods]
impl LinearHydrostatics {
    #[new]
    fn new(
        stiffness: PyReadonlyArray2<f64>,
        buoyancy: f64,
        z_ref: f64,
        roll_ref: f64,
        pitch_ref: f64,
    ) -> PyResult<Self> {
        let k = mat3("stiffness", stiffness)?;
        Ok(LinearHydrostatics { inner: CoreLinear::new(k, buoyancy, z_ref, roll_ref, pitch_ref).map_err(CoreError)? })
    }
}

/// Non-linear hydrostatics from a table (lol_core::forces::table).
#[pyclass(frozen, module = "lossofload._core")]
struct HydrostaticTable {
    inner: CoreTable,
}

#[pymethods]
impl HydrostaticTable {
    #[new]
    #[allow(clippy::too_many_arguments)]
    fn new(
        z0: f64,
        dz: f64,
        nz: usize,
        nheel: usize,
        trim0: f64,
        dtrim: f64,
        ntrim: usize,
        hermite: PyReadonlyArray1<f64>,
        potential_hermite: Option<PyReadonlyArray1<f64>>,
        cog_to_reference: PyReadonlyArray1<f64>,
    ) -> PyResult<Self> {
        let r = svec::<3>("cog_to_reference", cog_to_reference.as_slice()?)?;
        let u = potential_hermite.as_ref().map(|u| u.as_slice()).transpose()?;
        let inner =
            CoreTable::new(z0, dz, nz, nheel, trim0, dtrim, ntrim, hermite.as_slice()?, u, r).map_err(CoreError)?;
        Ok(HydrostaticTable { inner })
    }

    /// (fz, mx, my) about the reference point, yaw-aligned frame.
    fn evaluate(&self, z: f64, heel: f64, trim: f64) -> PyResult<(f64, f64, f64)> {
        let w = self.inner.evaluate(z, heel, trim).map_err(PyValueError::new_err)?;
        Ok((w[0], w[1], w[2]))
    }

    /// The tabulated potential U [J], or None.
    fn potential(&self, z: f64, heel: f64, trim: f64) -> PyResult<Option<f64>> {
        self.inner.potential(z, heel, trim).transpose().map_err(PyValueError::new_err)
    }
}

/// Radiation: A_inf and the complex-diagonal state-space (lol_core::forces::radiation).
#[pyclass(frozen, module = "lossofload._core")]
struct StateSpaceRadiation {
    inner: CoreRadiation,
}

#[pymethods]
impl StateSpaceRadiation {
    #[new]
    #[allow(clippy::too_many_arguments)]
    fn new(
        influenced: Vec<usize>,
        radiating: Vec<usize>,
        poles: Vec<(f64, f64)>,
        residues: Vec<(f64, f64)>,
        weights: Vec<f64>,
        added_mass_inf: PyReadonlyArray2<f64>,
        cog_to_reference: PyReadonlyArray1<f64>,
    ) -> PyResult<Self> {
        let a = added_mass_inf.as_array();
        if a.shape() != [6, 6] {
            return Err(PyValueError::new_err(format!("added_mass_inf must be 6x6, got {:?}", a.shape())));
        }
        let a = nalgebra::Matrix6::from_fn(|i, j| a[[i, j]]);
        let r = svec::<3>("cog_to_reference", cog_to_reference.as_slice()?)?;
        let inner =
            CoreRadiation::new(&influenced, &radiating, &poles, &residues, &weights, a, r).map_err(CoreError)?;
        Ok(StateSpaceRadiation { inner })
    }

    /// Number of real states: two per complex state (each element padded to a multiple
    /// of 4 with inert states, docs/conventions.md), plus the work accumulator.
    #[getter]
    fn n_states(&self) -> usize {
        self.inner.n_states()
    }
}

/// Radiation by the convolution of the retardation function (the baseline).
#[pyclass(frozen, module = "lossofload._core")]
struct ConvolutionRadiation {
    inner: CoreConvolution,
}

#[pymethods]
impl ConvolutionRadiation {
    #[new]
    fn new(
        kernel: PyReadonlyArray1<f64>,
        dt: f64,
        added_mass_inf: PyReadonlyArray2<f64>,
        cog_to_reference: PyReadonlyArray1<f64>,
    ) -> PyResult<Self> {
        let a = added_mass_inf.as_array();
        if a.shape() != [6, 6] {
            return Err(PyValueError::new_err(format!("added_mass_inf must be 6x6, got {:?}", a.shape())));
        }
        let a = nalgebra::Matrix6::from_fn(|i, j| a[[i, j]]);
        let r = svec::<3>("cog_to_reference", cog_to_reference.as_slice()?)?;
        Ok(ConvolutionRadiation { inner: CoreConvolution::new(kernel.as_slice()?, dt, a, r).map_err(CoreError)? })
    }
}

/// Viscous roll damping (lol_core::forces::damping).
#[pyclass(frozen, module = "lossofload._core")]
struct RollDamping {
    inner: CoreRollDamping,
}

#[pymethods]
impl RollDamping {
    #[new]
    fn new(linear: f64, quadratic: f64) -> PyResult<Self> {
        Ok(RollDamping { inner: CoreRollDamping::new(linear, quadratic).map_err(CoreError)? })
    }
}

fn force_model(obj: &Bound<'_, PyAny>) -> PyResult<Box<dyn ShipForce>> {
    if let Ok(h) = obj.cast::<RollDamping>() {
        return Ok(Box::new(h.get().inner.clone()));
    }
    if let Ok(h) = obj.cast::<ConvolutionRadiation>() {
        return Ok(Box::new(h.get().inner.clone()));
    }
    if let Ok(h) = obj.cast::<StateSpaceRadiation>() {
        return Ok(Box::new(h.get().inner.clone()));
    }
    if let Ok(h) = obj.cast::<LinearHydrostatics>() {
        return Ok(Box::new(h.get().inner.clone()));
    }
    if let Ok(h) = obj.cast::<HydrostaticTable>() {
        return Ok(Box::new(h.get().inner.clone()));
    }
    Err(PyValueError::new_err(format!("unsupported ship force model: {}", obj.get_type().name()?)))
}

fn state_from(kind: &str, state: &[f64], extra: Vec<f64>, time: f64) -> PyResult<SimState> {
    let mech = match kind {
        "coupled" => Mech::Coupled(svec::<N_COUPLED>("coupled state", state)?),
        "free" => Mech::Free(svec::<N_FREE>("free state", state)?),
        _ => return Err(PyValueError::new_err(format!("state kind must be 'coupled' or 'free', got {kind:?}"))),
    };
    if state.iter().chain(extra.iter()).any(|v| !v.is_finite()) || !time.is_finite() {
        return Err(PyValueError::new_err("initial state contains NaN or infinite values"));
    }
    Ok(SimState { time, mech, extra })
}

type PyState<'py> = (&'static str, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, f64);

fn state_to<'py>(py: Python<'py>, s: SimState) -> PyState<'py> {
    let (kind, v) = match s.mech {
        Mech::Coupled(x) => ("coupled", x.as_slice().to_vec()),
        Mech::Free(x) => ("free", x.as_slice().to_vec()),
    };
    (kind, v.into_pyarray(py), s.extra.into_pyarray(py), s.time)
}

type PyRun<'py> = (Bound<'py, PyArray2<f64>>, Option<Bound<'py, PyArray1<f64>>>, PyState<'py>);

fn output_to<'py>(py: Python<'py>, sys: &CoreSystem, record_states: bool, out: RunOutput) -> PyRun<'py> {
    let width = stepper::record_width(sys, record_states);
    let n = out.records.len() / width;
    let rec = Array2::from_shape_vec((n, width), out.records).expect("record width");
    (PyArray2::from_owned_array(py, rec), out.at_failure.map(|v| v.into_pyarray(py)), state_to(py, out.final_state))
}

/// Ship, load, ropes and applied forces: the system lol-core integrates.
#[pyclass(frozen, module = "lossofload._core")]
struct System {
    inner: Arc<CoreSystem>,
}

#[pymethods]
impl System {
    #[new]
    #[allow(clippy::too_many_arguments)]
    fn new(
        ship_mass: f64,
        ship_inertia: PyReadonlyArray2<f64>,
        load_mass: f64,
        load_inertia: PyReadonlyArray2<f64>,
        crane_tips: PyReadonlyArray2<f64>,
        eyes: PyReadonlyArray2<f64>,
        hook_length: f64,
        gravity: f64,
        forces: Vec<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let ship = RigidBody::new("ship", ship_mass, mat3("ship inertia", ship_inertia)?).map_err(CoreError)?;
        let load = RigidBody::new("load", load_mass, mat3("load inertia", load_inertia)?).map_err(CoreError)?;
        let forces = forces.iter().map(force_model).collect::<PyResult<Vec<_>>>()?;
        let sys = CoreSystem::new(
            ship,
            load,
            vec3_pair("crane_tips", crane_tips)?,
            vec3_pair("eyes", eyes)?,
            hook_length,
            gravity,
            forces,
        )
        .map_err(CoreError)?;
        Ok(System { inner: Arc::new(sys) })
    }

    #[getter]
    fn n_extra(&self) -> usize {
        self.inner.n_extra
    }

    /// The force models' internal states for a run that starts from this state.
    fn initial_extra<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        state: PyReadonlyArray1<f64>,
        time: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let s = state_from(kind, state.as_slice()?, vec![], time)?;
        Ok(stepper::initial_extra(&self.inner, time, &s.mech).into_pyarray(py))
    }

    /// Offsets of each force model's states in the extra-state vector.
    #[getter]
    fn state_offsets(&self) -> Vec<usize> {
        self.inner.state_offsets.clone()
    }

    /// Checks that both ropes can hang vertically (tip and eye distances agree).
    fn check_tandem_geometry(&self) -> PyResult<()> {
        fenced(|| Ok(statics::check_tandem_geometry(&self.inner)?))
    }

    /// Static equilibrium, `support` = "both" or "remaining": (coupled state, tensions).
    /// `start`: Newton's start (heave of the ship COG, roll, pitch).
    #[pyo3(signature = (support, start=(0.0, 0.0, 0.0)))]
    fn static_state<'py>(
        &self,
        py: Python<'py>,
        support: &str,
        start: (f64, f64, f64),
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, (f64, f64))> {
        let support = match support {
            "both" => Support::BothRopes,
            "remaining" => Support::RemainingRope,
            _ => return Err(PyValueError::new_err(format!("support must be 'both' or 'remaining', got {support:?}"))),
        };
        let sys = self.inner.clone();
        let p0 = Vector3::new(start.0, start.1, start.2);
        let (x, t) = py.detach(|| fenced(|| Ok(statics::static_state_from(&sys, support, p0)?)))?;
        Ok((x.as_slice().to_vec().into_pyarray(py), (t[0], t[1])))
    }

    /// Coupled state from the dissertation's 11 coordinates and their rates.
    fn seed_state<'py>(
        &self,
        py: Python<'py>,
        y: PyReadonlyArray1<f64>,
        ydot: PyReadonlyArray1<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let y = svec::<11>("SeedState y", y.as_slice()?)?;
        let yd = svec::<11>("SeedState ydot", ydot.as_slice()?)?;
        let x: CoupledState = fenced(|| Ok(lol_core::coordinates::coupled_from_seed(&y, &yd)?))?;
        Ok(x.as_slice().to_vec().into_pyarray(py))
    }

    /// One run: returns (records, record at the failure or None, final state).
    #[pyo3(signature = (kind, state, extra, time, delay, duration, dt, output_every=1, record_states=false))]
    #[allow(clippy::too_many_arguments)]
    fn run<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        state: PyReadonlyArray1<f64>,
        extra: PyReadonlyArray1<f64>,
        time: f64,
        delay: Option<f64>,
        duration: f64,
        dt: f64,
        output_every: usize,
        record_states: bool,
    ) -> PyResult<PyRun<'py>> {
        let start = state_from(kind, state.as_slice()?, extra.as_slice()?.to_vec(), time)?;
        let spec = RunSpec { delay, duration, dt, output_every, record_states };
        let sys = self.inner.clone();
        let out = py.detach(|| fenced(|| Ok(stepper::run(&sys, &start, &spec)?)))?;
        Ok(output_to(py, &sys, record_states, out))
    }

    /// Delay sweep: the coupled phase once, a branch per delay in parallel (GIL released).
    /// Returns per delay (roll_max, time_of_roll_max, roll_at_delay, capsized, peak_tension, end_time).
    #[pyo3(signature = (state, extra, time, delays, duration, dt, side, capsize_angle, early_stop=None))]
    #[allow(clippy::too_many_arguments)]
    fn sweep_delays(
        &self,
        py: Python<'_>,
        state: PyReadonlyArray1<f64>,
        extra: PyReadonlyArray1<f64>,
        time: f64,
        delays: Vec<f64>,
        duration: f64,
        dt: f64,
        side: f64,
        capsize_angle: f64,
        early_stop: Option<(f64, usize)>,
    ) -> PyResult<Vec<(f64, f64, f64, bool, f64, f64)>> {
        let start = state_from("coupled", state.as_slice()?, extra.as_slice()?.to_vec(), time)?;
        let spec = SweepSpec {
            duration,
            dt,
            side,
            capsize_angle,
            early_stop: early_stop.map(|(fraction, decayed_peaks)| EarlyStop { fraction, decayed_peaks }),
        };
        let sys = self.inner.clone();
        let out = py.detach(|| fenced(|| Ok(sweep::sweep_delays(&sys, &start, &delays, &spec)?)))?;
        Ok(out
            .iter()
            .map(|o| (o.roll_max, o.time_of_roll_max, o.roll_at_delay, o.capsized, o.peak_tension, o.end_time))
            .collect())
    }

    /// Many runs from one start state, one per delay, in parallel (GIL released).
    #[pyo3(signature = (kind, state, extra, time, delays, duration, dt, output_every=1, record_states=false))]
    #[allow(clippy::too_many_arguments)]
    fn run_many<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        state: PyReadonlyArray1<f64>,
        extra: PyReadonlyArray1<f64>,
        time: f64,
        delays: Vec<Option<f64>>,
        duration: f64,
        dt: f64,
        output_every: usize,
        record_states: bool,
    ) -> PyResult<Vec<PyRun<'py>>> {
        let start = state_from(kind, state.as_slice()?, extra.as_slice()?.to_vec(), time)?;
        let starts = vec![start; delays.len()];
        let specs: Vec<RunSpec> =
            delays.iter().map(|&delay| RunSpec { delay, duration, dt, output_every, record_states }).collect();
        let sys = self.inner.clone();
        let outs = py.detach(|| {
            fenced(|| {
                stepper::run_many(&sys, &starts, &specs).into_iter().collect::<Result<Vec<_>, _>>().map_err(CoreError)
            })
        })?;
        Ok(outs.into_iter().map(|o| output_to(py, &sys, record_states, o)).collect())
    }
}

/// The output channels of a record: [(name, width)], in record order.
#[pyfunction]
fn channels() -> Vec<(&'static str, usize)> {
    CHANNELS.to_vec()
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add_class::<LinearHydrostatics>()?;
    m.add_class::<HydrostaticTable>()?;
    m.add_class::<StateSpaceRadiation>()?;
    m.add_class::<ConvolutionRadiation>()?;
    m.add_class::<RollDamping>()?;
    m.add_class::<System>()?;
    m.add_function(wrap_pyfunction!(channels, m)?)?;
    Ok(())
}
