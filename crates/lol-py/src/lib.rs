//! The `lossofload._core` extension: a thin pyo3 binding of lol-core.
//! No physics here: array conversion, error mapping, GIL release, panic fencing.

use lol_core::dynamics::{CoupledState, N_COUPLED, N_FREE};
use lol_core::early_stop::{self, BarrierCache};
use lol_core::forces::damping::RollDamping as CoreRollDamping;
use lol_core::forces::table::HydrostaticTable as CoreTable;
use lol_core::forces::waves::{Ramp, WaveExcitation as CoreWaveExcitation};
use lol_core::forces::{ConvolutionRadiation as CoreConvolution, StateSpaceRadiation as CoreRadiation};
use lol_core::forces::{CrossFlowDrag as CoreDrag, Wind as CoreWind};
use lol_core::forces::{LinearHydrostatics as CoreLinear, ShipForce};
use lol_core::model::{RigidBody, Rope, System as CoreSystem};
use lol_core::records::{self, CHANNELS};
use lol_core::samples::{self, Configuration};
use lol_core::state::{Mech, SimState};
use lol_core::statics::{self, Support};
use lol_core::stepper::{self, RunOutput, RunSpec};
use lol_core::sweep::{self, Column, Outcome, SweepSpec};
use lol_core::{hang, point_loads, roots, stability};
use nalgebra::{Matrix3, SVector, Vector3};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Arc;

/// An exception of the package's one hierarchy (`lossofload.errors`), raised from here.
fn package_error(kind: &str, message: String) -> PyErr {
    Python::attach(|py| match py.import("lossofload.errors").and_then(|m| m.getattr(kind)) {
        Ok(cls) => {
            PyErr::from_value(cls.call1((message,)).unwrap_or_else(|e| e.into_value(py).into_bound(py).into_any()))
        }
        Err(e) => e,
    })
}

fn input_error(message: String) -> PyErr {
    package_error("InputError", message)
}

/// lol-core's error as a Python exception (orphan rule: a newtype).
struct CoreError(lol_core::Error);

impl From<lol_core::Error> for CoreError {
    fn from(e: lol_core::Error) -> Self {
        CoreError(e)
    }
}

impl From<CoreError> for PyErr {
    fn from(e: CoreError) -> PyErr {
        use lol_core::Error as E;
        let kind = match &e.0 {
            E::InvalidInput { .. } => "InputError",
            E::TableRange { time: None, .. } => "TableRangeError",
            _ => "SimulationError",
        };
        package_error(kind, e.0.to_string())
    }
}

/// Runs a binding body, turning a Rust panic into a SimulationError (every entry point
/// of the binding goes through this or [`fenced`]).
fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => Err(panic_error(p)),
    }
}

fn panic_error(p: Box<dyn std::any::Any + Send>) -> PyErr {
    let msg = p
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "unknown".into());
    package_error("SimulationError", format!("internal error in lol-core (please report): {msg}"))
}

/// Runs `f`, turning a Rust panic into a SimulationError instead of an abort.
fn fenced<T>(f: impl FnOnce() -> Result<T, CoreError>) -> PyResult<T> {
    guard(|| f().map_err(PyErr::from))
}

/// Runs at least this many steps through [`interruptible`].
const INTERRUPTIBLE_STEPS: f64 = 10_000.0;

/// Runs a long core computation `f` on a thread of its own while this (Python's) thread,
/// with the GIL released, looks for signals every 50 ms: on Ctrl-C (KeyboardInterrupt)
/// it asks the core to stop (`lol_core::interrupt`, looked at every 1024 steps of
/// every run) and returns the KeyboardInterrupt once `f` has ended.
fn interruptible<T: Send>(py: Python<'_>, f: impl FnOnce() -> PyResult<T> + Send) -> PyResult<T> {
    use std::sync::{Condvar, Mutex};
    use std::time::Duration;

    lol_core::interrupt::clear_stop();
    let done = (Mutex::new(false), Condvar::new());
    let (out, interrupt) = std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let r = catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| Err(panic_error(p)));
            *done.0.lock().unwrap_or_else(|e| e.into_inner()) = true;
            done.1.notify_all();
            r
        });
        let mut interrupt: Option<PyErr> = None;
        loop {
            let finished = py.detach(|| {
                let guard = done.0.lock().unwrap_or_else(|e| e.into_inner());
                let (guard, _) = done
                    .1
                    .wait_timeout_while(guard, Duration::from_millis(50), |d| !*d)
                    .unwrap_or_else(|e| e.into_inner());
                *guard
            });
            if finished {
                break;
            }
            if interrupt.is_none() {
                if let Err(e) = py.check_signals() {
                    lol_core::interrupt::request_stop();
                    interrupt = Some(e);
                }
            }
        }
        let out = py.detach(|| worker.join()).unwrap_or_else(|p| Err(panic_error(p)));
        (out, interrupt)
    });
    lol_core::interrupt::clear_stop();
    match interrupt {
        Some(e) => Err(e),
        None => out,
    }
}

fn mat3(name: &str, a: PyReadonlyArray2<f64>) -> PyResult<Matrix3<f64>> {
    let a = a.as_array();
    if a.shape() != [3, 3] {
        return Err(input_error(format!("{name} must be a 3x3 array, got shape {:?}", a.shape())));
    }
    Ok(Matrix3::from_fn(|i, j| a[[i, j]]))
}

fn vec3_pair(name: &str, a: PyReadonlyArray2<f64>) -> PyResult<[Vector3<f64>; 2]> {
    let a = a.as_array();
    if a.shape() != [2, 3] {
        return Err(input_error(format!("{name} must have shape (2, 3), got {:?}", a.shape())));
    }
    Ok([Vector3::new(a[[0, 0]], a[[0, 1]], a[[0, 2]]), Vector3::new(a[[1, 0]], a[[1, 1]], a[[1, 2]])])
}

fn svec<const N: usize>(name: &str, a: &[f64]) -> PyResult<SVector<f64, N>> {
    if a.len() != N {
        return Err(input_error(format!("{name} must have {N} elements, got {}", a.len())));
    }
    Ok(SVector::<f64, N>::from_column_slice(a))
}

/// Linear hydrostatics `Q = [B, 0, 0] - K [z - z_ref, roll - roll_ref, pitch - pitch_ref]`.
#[pyclass(frozen, module = "lossofload._core")]
struct LinearHydrostatics {
    inner: Arc<CoreLinear>,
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
        guard(|| {
            let k = mat3("stiffness", stiffness)?;
            Ok(LinearHydrostatics {
                inner: Arc::new(CoreLinear::new(k, buoyancy, z_ref, roll_ref, pitch_ref).map_err(CoreError)?),
            })
        })
    }
}

/// Non-linear hydrostatics from a table (lol_core::forces::table).
#[pyclass(frozen, module = "lossofload._core")]
struct HydrostaticTable {
    inner: Arc<CoreTable>,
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
        guard(|| {
            let r = svec::<3>("cog_to_reference", cog_to_reference.as_slice()?)?;
            let u = potential_hermite.as_ref().map(|u| u.as_slice()).transpose()?;
            let inner =
                CoreTable::new(z0, dz, nz, nheel, trim0, dtrim, ntrim, hermite.as_slice()?, u, r).map_err(CoreError)?;
            Ok(HydrostaticTable { inner: Arc::new(inner) })
        })
    }

    /// The same table data (shared, not copied) on a ship with `cog_to_reference`.
    fn placed(&self, cog_to_reference: PyReadonlyArray1<f64>) -> PyResult<Self> {
        guard(|| {
            let r = svec::<3>("cog_to_reference", cog_to_reference.as_slice()?)?;
            Ok(HydrostaticTable { inner: Arc::new(self.inner.placed(r).map_err(CoreError)?) })
        })
    }

    /// (fz, mx, my) about the reference point, yaw-aligned frame, at each (z, heel, trim):
    /// arrays of one length in, an (n, 3) array out; with `gradient` also the (n, 3, 3)
    /// derivatives d/d(z, heel, trim) (last axis the variable).
    #[pyo3(signature = (z, heel, trim, gradient=false))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        z: PyReadonlyArray1<f64>,
        heel: PyReadonlyArray1<f64>,
        trim: PyReadonlyArray1<f64>,
        gradient: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let (z, heel, trim) = (z.as_slice()?, heel.as_slice()?, trim.as_slice()?);
            same_lengths(&[("z", z.len()), ("heel", heel.len()), ("trim", trim.len())])?;
            let n = z.len();
            let (mut vals, mut grads): (Vec<f64>, Vec<f64>) =
                (Vec::with_capacity(3 * n), Vec::with_capacity(if gradient { 9 * n } else { 0 }));
            for i in 0..n {
                let t = &self.inner;
                if gradient {
                    let (v, g) = t.evaluate_with_gradient(z[i], heel[i], trim[i]).map_err(|r| table_range(i, r))?;
                    vals.extend(v);
                    grads.extend(g.iter().flatten());
                } else {
                    vals.extend(t.evaluate(z[i], heel[i], trim[i]).map_err(|r| table_range(i, r))?);
                }
            }
            let values = numpy::ndarray::Array2::from_shape_vec((n, 3), vals).map_err(internal)?.into_pyarray(py);
            if !gradient {
                return Ok(values.into_any());
            }
            let grads = numpy::ndarray::Array3::from_shape_vec((n, 3, 3), grads).map_err(internal)?.into_pyarray(py);
            Ok((values, grads).into_pyobject(py)?.into_any())
        })
    }

    /// The heave of the reference point [m] at which the table carries `weight` [N], at
    /// each (heel, trim) (lol_core's one level-floating bisection).
    fn level_heave<'py>(
        &self,
        py: Python<'py>,
        weight: f64,
        heel: PyReadonlyArray1<f64>,
        trim: PyReadonlyArray1<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let (heel, trim) = (heel.as_slice()?, trim.as_slice()?);
            same_lengths(&[("heel", heel.len()), ("trim", trim.len())])?;
            let out: Vec<f64> = (0..heel.len())
                .map(|i| self.inner.level_heave(weight, heel[i], trim[i]).map_err(CoreError))
                .collect::<Result<_, _>>()?;
            Ok(out.into_pyarray(py))
        })
    }

    /// The tabulated potential U [J] at each (z, heel, trim), (n,), or None without one;
    /// with `gradient` also its (n, 3) derivatives d/d(z, heel, trim).
    #[pyo3(signature = (z, heel, trim, gradient=false))]
    fn potential<'py>(
        &self,
        py: Python<'py>,
        z: PyReadonlyArray1<f64>,
        heel: PyReadonlyArray1<f64>,
        trim: PyReadonlyArray1<f64>,
        gradient: bool,
    ) -> PyResult<Option<Bound<'py, PyAny>>> {
        guard(|| {
            let (z, heel, trim) = (z.as_slice()?, heel.as_slice()?, trim.as_slice()?);
            same_lengths(&[("z", z.len()), ("heel", heel.len()), ("trim", trim.len())])?;
            let n = z.len();
            let (mut vals, mut grads) = (Vec::with_capacity(n), Vec::with_capacity(if gradient { 3 * n } else { 0 }));
            for i in 0..n {
                match self.inner.potential_with_gradient(z[i], heel[i], trim[i]) {
                    None => return Ok(None),
                    Some(r) => {
                        let (v, g) = r.map_err(|r| table_range(i, r))?;
                        vals.push(v[0]);
                        if gradient {
                            grads.extend(g[0]);
                        }
                    }
                }
            }
            let values = vals.into_pyarray(py);
            if !gradient {
                return Ok(Some(values.into_any()));
            }
            let grads = numpy::ndarray::Array2::from_shape_vec((n, 3), grads).map_err(internal)?.into_pyarray(py);
            Ok(Some((values, grads).into_pyobject(py)?.into_any()))
        })
    }
}

fn internal(e: impl std::fmt::Display) -> PyErr {
    package_error("SimulationError", format!("internal error in lol-core's binding (please report): {e}"))
}

fn same_lengths(arrays: &[(&str, usize)]) -> PyResult<()> {
    if arrays.iter().any(|a| a.1 != arrays[0].1) {
        let desc: Vec<String> = arrays.iter().map(|(n, l)| format!("{n}: {l}")).collect();
        return Err(input_error(format!("arrays must have one length, got {}", desc.join(", "))));
    }
    Ok(())
}

fn table_range(i: usize, reason: String) -> PyErr {
    let reason = format!("point {i}: {reason}");
    PyErr::from(CoreError(lol_core::Error::TableRange { time: None, reason }))
}

/// A radiation model's A_inf (6x6) and its reference point seen from the ship COG.
fn radiation_frame(
    added_mass_inf: PyReadonlyArray2<f64>,
    cog_to_reference: PyReadonlyArray1<f64>,
) -> PyResult<(nalgebra::Matrix6<f64>, Vector3<f64>)> {
    let a = added_mass_inf.as_array();
    if a.shape() != [6, 6] {
        return Err(input_error(format!("added_mass_inf must be 6x6, got {:?}", a.shape())));
    }
    let r = svec::<3>("cog_to_reference", cog_to_reference.as_slice()?)?;
    Ok((nalgebra::Matrix6::from_fn(|i, j| a[[i, j]]), r))
}

/// Radiation: A_inf and the complex-diagonal state-space (lol_core::forces::radiation).
#[pyclass(frozen, module = "lossofload._core")]
struct StateSpaceRadiation {
    inner: Arc<CoreRadiation>,
}

#[pymethods]
impl StateSpaceRadiation {
    #[new]
    #[pyo3(signature = (influenced, radiating, poles, residues, weights, added_mass_inf, cog_to_reference, storage=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        influenced: Vec<usize>,
        radiating: Vec<usize>,
        poles: Vec<(f64, f64)>,
        residues: Vec<(f64, f64)>,
        weights: Vec<f64>,
        added_mass_inf: PyReadonlyArray2<f64>,
        cog_to_reference: PyReadonlyArray1<f64>,
        storage: Option<(Vec<usize>, PyReadonlyArray2<f64>, [f64; 6])>,
    ) -> PyResult<Self> {
        guard(|| {
            let (a, r) = radiation_frame(added_mass_inf, cog_to_reference)?;
            let mut inner =
                CoreRadiation::new(&influenced, &radiating, &poles, &residues, &weights, a, r).map_err(CoreError)?;
            if let Some((coordinates, matrix, epsilon)) = storage {
                let m = matrix.as_array();
                let flat: Vec<f64> = m.iter().copied().collect();
                if m.nrows() != m.ncols() {
                    return Err(input_error("radiation storage function: the matrix must be square".into()));
                }
                inner = inner.with_storage(&coordinates, &flat, epsilon).map_err(CoreError)?;
            }
            Ok(StateSpaceRadiation { inner: Arc::new(inner) })
        })
    }

    /// Number of real states: two per complex state (each element padded to a multiple
    /// of 4 with inert states, docs/conventions.md), plus the work accumulator.
    #[getter]
    fn n_states(&self) -> PyResult<usize> {
        guard(|| Ok(self.inner.n_states()))
    }
}

/// Radiation by the convolution of the retardation function (the baseline).
#[pyclass(frozen, module = "lossofload._core")]
struct ConvolutionRadiation {
    inner: Arc<CoreConvolution>,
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
        guard(|| {
            let (a, r) = radiation_frame(added_mass_inf, cog_to_reference)?;
            Ok(ConvolutionRadiation {
                inner: Arc::new(CoreConvolution::new(kernel.as_slice()?, dt, a, r).map_err(CoreError)?),
            })
        })
    }
}

/// Viscous roll damping (lol_core::forces::damping).
#[pyclass(frozen, module = "lossofload._core")]
struct RollDamping {
    inner: Arc<CoreRollDamping>,
}

#[pymethods]
impl RollDamping {
    #[new]
    fn new(linear: f64, quadratic: f64) -> PyResult<Self> {
        guard(|| Ok(RollDamping { inner: Arc::new(CoreRollDamping::new(linear, quadratic).map_err(CoreError)?) }))
    }
}

/// Wave excitation of one sea on one ship (lol_core::forces::waves).
#[pyclass(frozen, module = "lossofload._core")]
struct WaveExcitation {
    inner: Arc<CoreWaveExcitation>,
}

#[pymethods]
impl WaveExcitation {
    /// `omega`, `wave_number`, `heading` (n,); `coefficients_re`, `coefficients_im` (n, 6):
    /// `a e^{ip} X` at the ship COG in ship axes; the ramp (start, duration); `origin`:
    /// W's origin (x, y) in E; `displaced`: each component's phase at the ship's plan position.
    #[new]
    #[allow(clippy::too_many_arguments)]
    fn new(
        omega: PyReadonlyArray1<f64>,
        wave_number: PyReadonlyArray1<f64>,
        heading: PyReadonlyArray1<f64>,
        coefficients_re: PyReadonlyArray2<f64>,
        coefficients_im: PyReadonlyArray2<f64>,
        ramp_start: f64,
        ramp: f64,
        origin: (f64, f64),
        displaced: bool,
    ) -> PyResult<Self> {
        guard(|| {
            let (re, im) = (coefficients_re.as_array(), coefficients_im.as_array());
            let n = omega.len()?;
            if re.shape() != [n, 6] || im.shape() != [n, 6] {
                return Err(input_error(format!(
                    "wave excitation coefficients must have shape ({n}, 6), got {:?} and {:?}",
                    re.shape(),
                    im.shape()
                )));
            }
            let coefficients: Vec<[(f64, f64); 6]> =
                (0..n).map(|k| std::array::from_fn(|j| (re[[k, j]], im[[k, j]]))).collect();
            let inner = CoreWaveExcitation::new(
                omega.as_slice()?,
                wave_number.as_slice()?,
                heading.as_slice()?,
                &coefficients,
                Ramp { start: ramp_start, duration: ramp },
                [origin.0, origin.1],
                displaced,
            )
            .map_err(CoreError)?;
            Ok(WaveExcitation { inner: Arc::new(inner) })
        })
    }

    /// The wrench `[f, n]` (ship axes, about the COG) at times `t` (m,), with the ship COG
    /// at plan positions `x`, `y` (m,) of E (used in the displaced mode): (m, 6).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        t: PyReadonlyArray1<f64>,
        x: PyReadonlyArray1<f64>,
        y: PyReadonlyArray1<f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let (t, x, y) = (t.as_slice()?, x.as_slice()?, y.as_slice()?);
            if x.len() != t.len() || y.len() != t.len() {
                return Err(input_error("t, x and y must have the same length".into()));
            }
            let out = Array2::from_shape_fn((t.len(), 6), |(i, j)| self.inner.evaluate(t[i], x[i], y[i])[j]);
            Ok(out.into_pyarray(py))
        })
    }

    #[getter]
    fn n_components(&self) -> PyResult<usize> {
        guard(|| Ok(self.inner.n_components()))
    }

    #[getter]
    fn displaced(&self) -> PyResult<bool> {
        guard(|| Ok(self.inner.displaced()))
    }
}

/// Wind on the ship's windage (lol_core::forces::wind).
#[pyclass(frozen, module = "lossofload._core")]
struct Wind {
    inner: Arc<CoreWind>,
}

#[pymethods]
impl Wind {
    /// `mean_speed` at the centre's height, `direction` (rad, blowing to), `area`,
    /// `coefficient`, `rho_air`; `centre` (3,) ship axes from the ship COG; `gust` (n,)
    /// samples at the spacing `gust_dt`, periodic (empty: steady).
    #[new]
    #[allow(clippy::too_many_arguments)]
    fn new(
        mean_speed: f64,
        direction: f64,
        area: f64,
        coefficient: f64,
        rho_air: f64,
        centre: PyReadonlyArray1<f64>,
        gust: PyReadonlyArray1<f64>,
        gust_dt: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let c = vec3(centre.as_slice()?, "wind centre")?;
            let inner =
                CoreWind::new(mean_speed, direction, area, coefficient, rho_air, c, gust.as_slice()?.to_vec(), gust_dt)
                    .map_err(CoreError)?;
            Ok(Wind { inner: Arc::new(inner) })
        })
    }

    /// The wind speed at the centre's height, mean plus gust, at times `t` (m,).
    fn speed<'py>(&self, py: Python<'py>, t: PyReadonlyArray1<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| Ok(t.as_slice()?.iter().map(|&t| self.inner.speed(t)).collect::<Vec<_>>().into_pyarray(py)))
    }
}

/// Cross-flow drag of the underwater hull (lol_core::forces::drag).
#[pyclass(frozen, module = "lossofload._core")]
struct CrossFlowDrag {
    inner: Arc<CoreDrag>,
}

#[pymethods]
impl CrossFlowDrag {
    /// `rho`, `coefficient`, `draught`, `length`, `strips`; `centre` (3,) ship axes from the ship COG.
    #[new]
    fn new(
        rho: f64,
        coefficient: f64,
        draught: f64,
        length: f64,
        strips: usize,
        centre: PyReadonlyArray1<f64>,
    ) -> PyResult<Self> {
        guard(|| {
            let c = vec3(centre.as_slice()?, "drag centre")?;
            let inner = CoreDrag::new(rho, coefficient, draught, length, strips, c).map_err(CoreError)?;
            Ok(CrossFlowDrag { inner: Arc::new(inner) })
        })
    }
}

fn vec3(v: &[f64], name: &str) -> PyResult<Vector3<f64>> {
    if v.len() != 3 {
        return Err(input_error(format!("{name} must have 3 values, got {}", v.len())));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// The wave's ramp (lol_core::forces::waves::Ramp::factor) at times `t` (m,).
#[pyfunction]
fn ramp_factor<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<f64>,
    duration: f64,
    start: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    guard(|| {
        let ramp = Ramp { start, duration };
        Ok(t.as_array().iter().map(|&t| ramp.factor(t)).collect::<Vec<_>>().into_pyarray(py))
    })
}

/// The shared core model of a binding force object (an Arc clone, no copy).
fn force_model(obj: &Bound<'_, PyAny>) -> PyResult<Arc<dyn ShipForce>> {
    if let Ok(h) = obj.cast::<RollDamping>() {
        return Ok(h.get().inner.clone());
    }
    if let Ok(h) = obj.cast::<WaveExcitation>() {
        return Ok(h.get().inner.clone());
    }
    if let Ok(h) = obj.cast::<Wind>() {
        return Ok(h.get().inner.clone());
    }
    if let Ok(h) = obj.cast::<CrossFlowDrag>() {
        return Ok(h.get().inner.clone());
    }
    if let Ok(h) = obj.cast::<ConvolutionRadiation>() {
        return Ok(h.get().inner.clone());
    }
    if let Ok(h) = obj.cast::<StateSpaceRadiation>() {
        return Ok(h.get().inner.clone());
    }
    if let Ok(h) = obj.cast::<LinearHydrostatics>() {
        return Ok(h.get().inner.clone());
    }
    if let Ok(h) = obj.cast::<HydrostaticTable>() {
        return Ok(h.get().inner.clone());
    }
    Err(input_error(format!("unsupported ship force model: {}", obj.get_type().name()?)))
}

fn state_from(kind: &str, state: &[f64], extra: Vec<f64>, time: f64) -> PyResult<SimState> {
    let mech = match kind {
        "coupled" => Mech::Coupled(svec::<N_COUPLED>("coupled state", state)?),
        "free" => Mech::Free(svec::<N_FREE>("free state", state)?),
        "hanging" => Mech::Hanging(svec::<N_FREE>("hanging state", state)?),
        "tandem" => Mech::Tandem(svec::<N_FREE>("tandem state", state)?),
        _ => {
            return Err(input_error(format!(
                "state kind must be 'coupled', 'free', 'hanging' or 'tandem', got {kind:?}"
            )))
        }
    };
    Ok(SimState { time, mech, extra })
}

type PyState<'py> = (&'static str, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, f64);

fn state_to<'py>(py: Python<'py>, s: SimState) -> PyState<'py> {
    let kind = match s.mech {
        Mech::Coupled(_) => "coupled",
        Mech::Free(_) => "free",
        Mech::Hanging(_) => "hanging",
        Mech::Tandem(_) => "tandem",
    };
    (kind, mech_vector(&s.mech).into_pyarray(py), s.extra.into_pyarray(py), s.time)
}

fn mech_vector(mech: &Mech) -> Vec<f64> {
    match mech {
        Mech::Coupled(x) => x.as_slice().to_vec(),
        Mech::Free(x) | Mech::Hanging(x) | Mech::Tandem(x) => x.as_slice().to_vec(),
    }
}

/// GM, stiffness, asymmetry, pose.
type PyStability<'py> = (f64, Bound<'py, PyArray2<f64>>, f64, Bound<'py, PyArray1<f64>>);

/// A static state and the two rope tensions.
type PyStatic<'py> = (Bound<'py, PyArray1<f64>>, (f64, f64));

type PyRun<'py> = (Bound<'py, PyArray2<f64>>, Option<Bound<'py, PyArray1<f64>>>, PyState<'py>);
/// A run's output with its end: the capsize time, why it ended early, and the first
/// failure's (time, tension).
type PyRunEnd<'py> = (PyRun<'py>, Option<f64>, Option<String>, Option<(f64, f64)>);

fn output_to<'py>(py: Python<'py>, sys: &CoreSystem, record_states: bool, out: RunOutput) -> PyResult<PyRun<'py>> {
    let width = records::record_width(sys, record_states);
    let n = out.records.len() / width;
    let rec = Array2::from_shape_vec((n, width), out.records)
        .map_err(|e| package_error("SimulationError", format!("internal error in lol-core (please report): {e}")))?;
    Ok((PyArray2::from_owned_array(py, rec), out.at_failure.map(|v| v.into_pyarray(py)), state_to(py, out.final_state)))
}

/// One rope as the binding takes it: (ea or None, falls, damping, breaking_load or None,
/// breaking_duration).
type PyRope = (Option<f64>, u32, f64, Option<f64>, f64);

fn ropes_from(ropes: Option<Vec<PyRope>>, tips: Option<Vec<Option<PyReadonlyArray2<f64>>>>) -> PyResult<[Rope; 2]> {
    let mut out = [Rope::RIGID; 2];
    if let Some(r) = ropes {
        if r.len() != 2 {
            return Err(input_error(format!("ropes must be two ropes [first, remaining], got {}", r.len())));
        }
        for (o, &(ea, falls, damping, breaking_load, breaking_duration)) in out.iter_mut().zip(&r) {
            *o = Rope { ea, falls, damping, breaking_load, breaking_duration, ..Rope::RIGID };
        }
    }
    if let Some(t) = tips {
        if t.len() != 2 {
            return Err(input_error(format!("tip_stiffness must be two 3x3 arrays or None, got {}", t.len())));
        }
        for (i, (o, k)) in out.iter_mut().zip(t).enumerate() {
            if let Some(k) = k {
                o.tip_stiffness = Some(mat3(&format!("tip_stiffness[{i}]"), k)?);
            }
        }
    }
    Ok(out)
}

/// Ship, load, ropes and applied forces: the system lol-core integrates.
#[pyclass(frozen, module = "lossofload._core")]
struct System {
    inner: Arc<CoreSystem>,
    /// The early stop's barriers built so far: a sweep in chunks solves for the floor once.
    barriers: BarrierCache,
}

#[pymethods]
impl System {
    #[new]
    #[pyo3(signature = (ship_mass, ship_inertia, load_mass, load_inertia, crane_tips, eyes, hook_length, gravity, forces, ropes=None, tip_stiffness=None))]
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
        ropes: Option<Vec<PyRope>>,
        tip_stiffness: Option<Vec<Option<PyReadonlyArray2<f64>>>>,
    ) -> PyResult<Self> {
        guard(|| {
            let ship = RigidBody::new("ship", ship_mass, mat3("ship inertia", ship_inertia)?).map_err(CoreError)?;
            let load = RigidBody::new("load", load_mass, mat3("load inertia", load_inertia)?).map_err(CoreError)?;
            let forces = forces.iter().map(force_model).collect::<PyResult<Vec<_>>>()?;
            let ropes = ropes_from(ropes, tip_stiffness)?;
            let sys = CoreSystem::new(
                ship,
                load,
                vec3_pair("crane_tips", crane_tips)?,
                vec3_pair("eyes", eyes)?,
                hook_length,
                gravity,
                forces,
            )
            .and_then(|s| s.with_ropes(ropes))
            .map_err(CoreError)?;
            Ok(System { inner: Arc::new(sys), barriers: BarrierCache::default() })
        })
    }

    #[getter]
    fn n_extra(&self) -> PyResult<usize> {
        guard(|| Ok(self.inner.n_extra()))
    }

    /// The same system with one more force model after the others (a run's sea).
    fn with_force(&self, force: Bound<'_, PyAny>) -> PyResult<Self> {
        guard(|| {
            let sys = self.inner.with_force(force_model(&force)?).map_err(CoreError)?;
            Ok(System { inner: Arc::new(sys), barriers: BarrierCache::default() })
        })
    }

    /// The force models' internal states for a run that starts from this state.
    fn initial_extra<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        state: PyReadonlyArray1<f64>,
        time: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let s = state_from(kind, state.as_slice()?, vec![], time)?;
            Ok(lol_core::state::initial_extra(&self.inner, time, &s.mech).into_pyarray(py))
        })
    }

    /// Offsets of each force model's states in the extra-state vector.
    #[getter]
    fn state_offsets(&self) -> PyResult<Vec<usize>> {
        guard(|| Ok(self.inner.slots().iter().map(|s| s.states.start).collect()))
    }

    /// Checks that both ropes can hang vertically (tip and eye distances agree).
    fn check_tandem_geometry(&self) -> PyResult<()> {
        fenced(|| Ok(hang::check_tandem_geometry(&self.inner)?))
    }

    /// Whether the ropes are elastic (their states are "hanging" states of two free bodies).
    #[getter]
    fn elastic(&self) -> PyResult<bool> {
        guard(|| Ok(self.inner.elastic()))
    }

    /// The hooks' axial stiffness `falls EA / L` [N/m] of [first, remaining] (None: rigid).
    #[getter]
    fn hook_stiffness(&self) -> PyResult<Vec<Option<f64>>> {
        guard(|| Ok(self.inner.ropes().iter().map(|r| r.hook_stiffness(self.inner.hook_length())).collect()))
    }

    /// The remaining rope's axial angular frequency [rad/s] in this state
    /// (lol_core::rope::axial_frequency) and RK4's step limit from it [s]; (0, inf)
    /// for rigid ropes.
    fn axial_mode(&self, kind: &str, state: PyReadonlyArray1<f64>) -> PyResult<(f64, f64)> {
        guard(|| {
            let s = state_from(kind, state.as_slice()?, vec![], 0.0)?;
            Ok(lol_core::validate::axial_mode(&self.inner, &s.mech))
        })
    }

    /// The two-rope ("tandem") state vector of a state on both ropes (the static start
    /// "both": a coupled state for rigid ropes, a hanging one for elastic ropes;
    /// lol_core::tandem::tandem_of), for a run whose first failure comes later.
    fn tandem_state<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        state: PyReadonlyArray1<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let s = state_from(kind, state.as_slice()?, vec![], 0.0)?;
            let x = lol_core::tandem::tandem_of(&self.inner, &s.mech).map_err(CoreError)?;
            Ok(x.as_slice().to_vec().into_pyarray(py))
        })
    }

    /// Static equilibrium, `support` = "both" or "remaining": (state, tensions); a
    /// coupled state for rigid ropes, a hanging one for elastic ropes; "none" (or
    /// "ship_alone"): the ship alone at rest, a free state (statics::ship_alone_state).
    /// `start`: Newton's start (heave of the ship COG, roll, pitch); None: from the
    /// level floating heave.
    #[pyo3(signature = (support, start=None))]
    fn static_state<'py>(
        &self,
        py: Python<'py>,
        support: &str,
        start: Option<(f64, f64, f64)>,
    ) -> PyResult<PyStatic<'py>> {
        guard(|| {
            let support = support_from(support)?;
            let sys = self.inner.clone();
            let p0 = start.map(|s| Vector3::new(s.0, s.1, s.2));
            let (mech, t) = py.detach(|| fenced(|| Ok(statics::static_mech(&sys, support, p0)?)))?;
            Ok((mech_vector(&mech).into_pyarray(py), (t[0], t[1])))
        })
    }

    /// Why a sweep's early stop cannot bound this system's energy (the first force model
    /// without an energy bound, lol_core::forces::EnergyRole), or None.
    fn early_stop_blocker(&self) -> PyResult<Option<String>> {
        guard(|| Ok(early_stop::energy_blocker(&self.inner)))
    }

    /// The early stop's margin for this ship in a sweep of `side`, `capsize_angle` and
    /// `dt`, and the relative energy error of its probe run that sets it (NaN: none)
    /// (early_stop::Barrier::margin); the barrier is kept for later sweeps.
    fn early_stop_margin(&self, py: Python<'_>, side: f64, capsize_angle: f64, dt: f64) -> PyResult<(f64, f64)> {
        guard(|| {
            let spec = sweep_spec(1.0, dt, side, capsize_angle, true);
            let (sys, kept) = (self.inner.clone(), &self.barriers);
            let barrier = py.detach(|| fenced(|| Ok(kept.get_or_build(&sys, &spec)?)))?;
            Ok((barrier.margin(), barrier.probe_error()))
        })
    }

    /// The floor of the ship's potential energy at fixed roll (lol_core::statics::
    /// roll_energy_floor): (potential at the free-floating equilibrium [J], the least
    /// potential over heave and pitch at each of `rolls` [rad], ascending; NaN where not found).
    fn roll_energy_floor<'py>(&self, py: Python<'py>, rolls: Vec<f64>) -> PyResult<(f64, Bound<'py, PyArray1<f64>>)> {
        guard(|| {
            let sys = self.inner.clone();
            let (u, floor) = py.detach(|| fenced(|| Ok(early_stop::roll_energy_floor(&sys, &rolls)?)))?;
            Ok((u, floor.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect::<Vec<_>>().into_pyarray(py)))
        })
    }

    /// The energy held in the force models' states (the radiation storage function), for
    /// each row of `extra` (n_rows, n_extra): the force-model states of records.
    fn stored_energy<'py>(&self, py: Python<'py>, extra: PyReadonlyArray2<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let e = extra.as_array();
            let sys = &self.inner;
            if e.ncols() != sys.n_extra() {
                return Err(input_error(format!(
                    "extra needs {} columns (the force-model states), got {}",
                    sys.n_extra(),
                    e.ncols()
                )));
            }
            let out: Vec<f64> = e
                .rows()
                .into_iter()
                .map(|row| lol_core::dynamics::stored_energy(sys, &row.iter().copied().collect::<Vec<f64>>()))
                .collect();
            Ok(out.into_pyarray(py))
        })
    }

    /// The total energy and the energy budget of each record row (records (n_rows,
    /// width) of this system, lol_core::records::energy_totals): (total (n,), budget (n,)).
    fn energy_totals<'py>(&self, py: Python<'py>, records: PyReadonlyArray2<f64>) -> PyResult<PyPair<'py>> {
        guard(|| {
            let r = records.as_array();
            let sys = &self.inner;
            let least = records::record_width(sys, false);
            if r.ncols() < least {
                return Err(input_error(format!("records need at least {least} columns, got {}", r.ncols())));
            }
            let (total, budget): (Vec<f64>, Vec<f64>) = r
                .rows()
                .into_iter()
                .map(|row| records::energy_totals(sys, &row.iter().copied().collect::<Vec<f64>>()))
                .unzip();
            Ok((total.into_pyarray(py), budget.into_pyarray(py)))
        })
    }

    /// GM at the static state (lol_core::stability::metacentric_height): returns
    /// (gm [m], stiffness (3, 3) about the ship COG, asymmetry before symmetrising,
    /// pose (heave, roll, pitch)).
    fn metacentric_height<'py>(&self, py: Python<'py>, support: &str) -> PyResult<PyStability<'py>> {
        guard(|| {
            let support = support_from(support)?;
            let sys = self.inner.clone();
            let st = py.detach(|| fenced(|| Ok(stability::metacentric_height(&sys, support)?)))?;
            let k = Array2::from_shape_fn((3, 3), |(i, j)| st.stiffness[(i, j)]);
            Ok((st.gm, k.into_pyarray(py), st.asymmetry, st.pose.as_slice().to_vec().into_pyarray(py)))
        })
    }

    /// Coupled state from the dissertation's 11 coordinates and their rates.
    fn seed_state<'py>(
        &self,
        py: Python<'py>,
        y: PyReadonlyArray1<f64>,
        ydot: PyReadonlyArray1<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let y = svec::<11>("SeedState y", y.as_slice()?)?;
            let yd = svec::<11>("SeedState ydot", ydot.as_slice()?)?;
            let x: CoupledState = fenced(|| Ok(lol_core::coordinates::coupled_from_seed(&y, &yd)?))?;
            Ok(x.as_slice().to_vec().into_pyarray(py))
        })
    }

    /// One run: returns (records, record at the failure or None, final state, the time
    /// it stopped at `capsize_angle` or None, why it ended early or None). With
    /// `keep_on_error` a step that cannot be taken ends the run, keeping what was computed.
    #[pyo3(signature = (kind, state, extra, time, delay, duration, dt, output_every=1, record_states=false,
                        capsize_angle=None, keep_on_error=false, first_failure=None))]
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
        capsize_angle: Option<f64>,
        keep_on_error: bool,
        first_failure: Option<f64>,
    ) -> PyResult<PyRunEnd<'py>> {
        guard(|| {
            let start = state_from(kind, state.as_slice()?, extra.as_slice()?.to_vec(), time)?;
            let spec = RunSpec { first_failure, delay, duration, dt, output_every, record_states };
            let end = stepper::RunEnd { capsize_angle, keep_on_error };
            let sys = self.inner.clone();
            let run = || fenced(|| Ok(stepper::run_with(&sys, &start, &spec, &end)?));
            // a long run is interruptible (Ctrl-C); a short one is not worth the thread
            let mut out = if duration / dt >= INTERRUPTIBLE_STEPS { interruptible(py, run)? } else { py.detach(run)? };
            let (capsize, ended, first) = (out.capsize_time, out.ended_early.take(), out.first_failure);
            Ok((output_to(py, &sys, record_states, out)?, capsize, ended, first))
        })
    }

    /// Delay sweep: the coupled phase once, a branch per delay in parallel (GIL
    /// released). Returns the outcomes as named arrays (a dict of numpy arrays).
    #[pyo3(signature = (state, extra, time, delays, duration, dt, side, capsize_angle, early_stop=false, kind="coupled",
                        first_failure=None))]
    #[allow(clippy::too_many_arguments)]
    fn sweep_delays<'py>(
        &self,
        py: Python<'py>,
        state: PyReadonlyArray1<f64>,
        extra: PyReadonlyArray1<f64>,
        time: f64,
        delays: Vec<f64>,
        duration: f64,
        dt: f64,
        side: f64,
        capsize_angle: f64,
        early_stop: bool,
        kind: &str,
        first_failure: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let start = state_from(kind, state.as_slice()?, extra.as_slice()?.to_vec(), time)?;
            let spec = SweepSpec { first_failure, ..sweep_spec(duration, dt, side, capsize_angle, early_stop) };
            let (sys, kept) = (self.inner.clone(), &self.barriers);
            let out =
                interruptible(py, || fenced(|| Ok(sweep::sweep_delays_kept(&sys, &start, &delays, &spec, kept)?)))?;
            outcomes_to(py, &out)
        })
    }

    /// One run per breaking load of the remaining rope (None: never by tension), run i
    /// failing at `delays[i]` if not before (None: no prescribed failure), in parallel
    /// (GIL released). Outcomes as in `sweep_delays`, with the failure time.
    #[pyo3(signature = (kind, state, extra, time, breaking_loads, delays, duration, dt, side, capsize_angle, early_stop=false,
                        first_failure=None))]
    #[allow(clippy::too_many_arguments)]
    fn sweep_breaking_loads<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        state: PyReadonlyArray1<f64>,
        extra: PyReadonlyArray1<f64>,
        time: f64,
        breaking_loads: Vec<Option<f64>>,
        delays: Vec<Option<f64>>,
        duration: f64,
        dt: f64,
        side: f64,
        capsize_angle: f64,
        early_stop: bool,
        first_failure: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let start = state_from(kind, state.as_slice()?, extra.as_slice()?.to_vec(), time)?;
            let spec = SweepSpec { first_failure, ..sweep_spec(duration, dt, side, capsize_angle, early_stop) };
            let sys = self.inner.clone();
            let kept = self.barriers.get(&spec);
            let out = interruptible(py, || {
                fenced(|| {
                    Ok(samples::sweep_breaking_loads(&sys, &start, &breaking_loads, &delays, &spec, kept.as_ref())?)
                })
            })?;
            outcomes_to(py, &out)
        })
    }

    /// One run per sampled configuration (crane tips (n, 2, 3), suspended lengths (n,),
    /// delays (n,), the time from the first failure to the second), each from its own
    /// static start, in parallel over threads (GIL released); the force models are
    /// shared. `first_failures` (n,): each sample's first failure (None: all at t = 0).
    /// Outcomes as in `sweep_delays`.
    #[pyo3(signature = (crane_tips, hook_lengths, delays, duration, dt, side, capsize_angle, early_stop=false,
                        first_failures=None))]
    #[allow(clippy::too_many_arguments)]
    fn sample_configurations<'py>(
        &self,
        py: Python<'py>,
        crane_tips: PyReadonlyArray3<f64>,
        hook_lengths: PyReadonlyArray1<f64>,
        delays: PyReadonlyArray1<f64>,
        duration: f64,
        dt: f64,
        side: f64,
        capsize_angle: f64,
        early_stop: bool,
        first_failures: Option<PyReadonlyArray1<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let tips = crane_tips.as_array();
            let firsts = match &first_failures {
                Some(a) => a.as_slice()?.to_vec(),
                None => vec![0.0; hook_lengths.as_slice()?.len()],
            };
            let (lengths, delays) = (hook_lengths.as_slice()?, delays.as_slice()?);
            let n = lengths.len();
            if tips.shape() != [n, 2, 3] || delays.len() != n || firsts.len() != n {
                return Err(input_error(format!(
                    "crane_tips must have shape (n, 2, 3) and hook_lengths, delays, first_failures n values; got \
                     {:?}, {n}, {}, {}",
                    tips.shape(),
                    delays.len(),
                    firsts.len()
                )));
            }
            let samples: Vec<Configuration> = (0..n)
                .map(|i| Configuration {
                    crane_tips: [0, 1].map(|r| Vector3::new(tips[[i, r, 0]], tips[[i, r, 1]], tips[[i, r, 2]])),
                    hook_length: lengths[i],
                    first_failure: firsts[i],
                    delay: delays[i],
                })
                .collect();
            let spec = sweep_spec(duration, dt, side, capsize_angle, early_stop);
            let sys = self.inner.clone();
            let kept = self.barriers.get(&spec);
            let out = interruptible(py, || {
                fenced(|| Ok(samples::sample_configurations(&sys, &samples, &spec, kept.as_ref())?))
            })?;
            outcomes_to(py, &out)
        })
    }

    /// One run per sample, sample i with the forces `forces[i]` after this system's force
    /// models (its own sea, its own gusts), its first rope failing at `first_failures[i]`
    /// (default 0) and the second `delays[i]` after it, running to `durations[i]` from the
    /// start (default `duration`): from the start state when its
    /// first failure is 0, else from the two-rope start (`tandem_state`, `tandem_extra`;
    /// both with the extra forces' states appended), in parallel over threads (GIL
    /// released). Outcomes as in `sweep_delays`.
    #[pyo3(signature = (forces, state, extra, time, delays, duration, dt, side, capsize_angle, early_stop=false,
                        kind="coupled", first_failures=None, tandem_state=None, tandem_extra=None, durations=None))]
    #[allow(clippy::too_many_arguments)]
    fn sample_forces<'py>(
        &self,
        py: Python<'py>,
        forces: Vec<Vec<Bound<'py, PyAny>>>,
        state: PyReadonlyArray1<f64>,
        extra: PyReadonlyArray1<f64>,
        time: f64,
        delays: Vec<f64>,
        duration: f64,
        dt: f64,
        side: f64,
        capsize_angle: f64,
        early_stop: bool,
        kind: &str,
        first_failures: Option<Vec<f64>>,
        tandem_state: Option<PyReadonlyArray1<f64>>,
        tandem_extra: Option<PyReadonlyArray1<f64>>,
        durations: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let n = forces.len();
            let firsts = first_failures.unwrap_or_else(|| vec![0.0; n]);
            let lengths: Vec<Option<f64>> = match durations {
                Some(d) => d.into_iter().map(Some).collect(),
                None => vec![None; n],
            };
            if delays.len() != n || firsts.len() != n || lengths.len() != n {
                return Err(input_error(format!(
                    "forces, delays, first_failures and durations must have one entry a sample; got {n}, {}, {}, {}",
                    delays.len(),
                    firsts.len(),
                    lengths.len()
                )));
            }
            let samples = forces
                .iter()
                .zip(delays.iter().zip(&firsts).zip(&lengths))
                .map(|(f, ((&delay, &first_failure), &duration))| {
                    Ok(samples::ForcedSample {
                        forces: f.iter().map(force_model).collect::<PyResult<Vec<_>>>()?,
                        first_failure,
                        delay,
                        duration,
                    })
                })
                .collect::<PyResult<Vec<_>>>()?;
            let start = state_from(kind, state.as_slice()?, extra.as_slice()?.to_vec(), time)?;
            let tandem = match (&tandem_state, &tandem_extra) {
                (Some(x), Some(e)) => Some(state_from("tandem", x.as_slice()?, e.as_slice()?.to_vec(), 0.0)?),
                (None, None) => None,
                _ => {
                    return Err(input_error(
                        "tandem_state and tandem_extra go together: give both or neither".to_string(),
                    ))
                }
            };
            let spec = sweep_spec(duration, dt, side, capsize_angle, early_stop);
            let sys = self.inner.clone();
            let out = interruptible(py, || {
                fenced(|| Ok(samples::sample_forces(&sys, &samples, &start, tandem.as_ref(), &spec)?))
            })?;
            outcomes_to(py, &out)
        })
    }

    /// Many runs from one start state, one per delay, in parallel (GIL released).
    #[pyo3(signature = (kind, state, extra, time, delays, duration, dt, output_every=1, record_states=false,
                        first_failure=None))]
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
        first_failure: Option<f64>,
    ) -> PyResult<Vec<PyRun<'py>>> {
        guard(|| {
            let start = state_from(kind, state.as_slice()?, extra.as_slice()?.to_vec(), time)?;
            let starts = vec![start; delays.len()];
            let specs: Vec<RunSpec> = delays
                .iter()
                .map(|&delay| RunSpec { first_failure, delay, duration, dt, output_every, record_states })
                .collect();
            let sys = self.inner.clone();
            let outs = interruptible(py, || {
                fenced(|| {
                    stepper::run_many(&sys, &starts, &specs)?
                        .into_iter()
                        .collect::<Result<Vec<_>, _>>()
                        .map_err(CoreError)
                })
            })?;
            outs.into_iter().map(|o| output_to(py, &sys, record_states, o)).collect()
        })
    }
}

/// A run stepped from Python (`lossofload.Simulator`): the time-step check once, at
/// construction; then `step(n)` advances n steps of dt on lol-core's stepper (the same
/// steps as `System.run`), keeping the run between calls.
#[pyclass(module = "lossofload._core")]
struct Simulator {
    inner: stepper::SteppedRun,
}

#[pymethods]
impl Simulator {
    #[new]
    #[pyo3(signature = (system, kind, state, extra, time, dt, delay=None, first_failure=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        system: &System,
        kind: &str,
        state: PyReadonlyArray1<f64>,
        extra: PyReadonlyArray1<f64>,
        time: f64,
        dt: f64,
        delay: Option<f64>,
        first_failure: Option<f64>,
    ) -> PyResult<Self> {
        guard(|| {
            let start = state_from(kind, state.as_slice()?, extra.as_slice()?.to_vec(), time)?;
            let inner =
                stepper::SteppedRun::new(system.inner.clone(), &start, dt, first_failure, delay).map_err(CoreError)?;
            Ok(Simulator { inner })
        })
    }

    /// Advances `n` steps; an error (a pose outside a table, a non-finite state) ends the
    /// run: later calls refuse, and the state is the one at the start of the failing call.
    #[pyo3(signature = (n=1))]
    fn step(&mut self, n: usize) -> PyResult<()> {
        fenced(|| Ok(self.inner.step(n)?))
    }

    /// The state now (kind, state vector, force-model states, time).
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<PyState<'py>> {
        guard(|| Ok(state_to(py, self.inner.state())))
    }

    /// (time, rope tension) of the second failure, or None before it.
    #[getter]
    fn failure(&self) -> PyResult<Option<(f64, f64)>> {
        guard(|| Ok(self.inner.failure()))
    }

    /// (time, the first rope's tension) of the first failure, or None before it.
    #[getter]
    fn first_failure(&self) -> PyResult<Option<(f64, f64)>> {
        guard(|| Ok(self.inner.first_failure()))
    }
}

fn support_from(support: &str) -> PyResult<Support> {
    match support {
        "both" => Ok(Support::BothRopes),
        "remaining" => Ok(Support::RemainingRope),
        "ship_alone" | "none" => Ok(Support::ShipAlone),
        _ => Err(input_error(format!("support must be 'both', 'remaining' or 'none', got {support:?}"))),
    }
}

fn sweep_spec(duration: f64, dt: f64, side: f64, capsize_angle: f64, early_stop: bool) -> SweepSpec {
    SweepSpec { first_failure: None, duration, dt, side, capsize_angle, early_stop }
}

/// Sweep outcomes as named arrays (lol_core::sweep::Outcome::columns).
fn outcomes_to<'py>(py: Python<'py>, out: &[Outcome]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, column) in Outcome::columns(out) {
        match column {
            Column::Number(v) => d.set_item(name, v.into_pyarray(py))?,
            Column::Flag(v) => d.set_item(name, v.into_pyarray(py))?,
        }
    }
    Ok(d)
}

/// Checks a rigid body by lol-core's rule (lol_core::model::RigidBody::new): positive
/// finite mass, symmetric positive definite inertia obeying the triangle inequality.
/// `name` prefixes the inputs in the message ("ship" gives "ship mass ..."; "" none).
#[pyfunction]
fn check_rigid_body(name: &str, mass: f64, inertia: PyReadonlyArray2<f64>) -> PyResult<()> {
    guard(|| {
        let inertia = mat3(if name.is_empty() { "inertia" } else { name }, inertia)?;
        RigidBody::new(name, mass, inertia).map_err(CoreError)?;
        Ok(())
    })
}

/// The load hanging at rest on both vertical ropes below an upright ship at the origin
/// (hang::hang_load): (load COG (3,) in ship axes from the ship COG,
/// R_EL (3, 3), the two ropes' shares of the weight (2,)).
#[pyfunction]
fn hanging_load<'py>(
    py: Python<'py>,
    crane_tips: PyReadonlyArray2<f64>,
    eyes: PyReadonlyArray2<f64>,
    hook_length: f64,
) -> PyResult<PyHanging<'py>> {
    guard(|| {
        let (tips, eyes) = (vec3_pair("crane_tips", crane_tips)?, vec3_pair("eyes", eyes)?);
        let h = hang::hang_load(&tips, &eyes, hook_length, 1.0, &Vector3::zeros(), &Matrix3::identity())
            .map_err(CoreError)?;
        let r = Array2::from_shape_fn((3, 3), |(i, j)| h.r_el[(i, j)]);
        Ok((h.position.as_slice().to_vec().into_pyarray(py), r.into_pyarray(py), h.tensions.to_vec().into_pyarray(py)))
    })
}

/// Load COG, R_EL, shares.
type PyHanging<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>);

/// Tait-Bryan angles (roll, pitch, yaw) [rad] of unit quaternions [w, x, y, z]:
/// (n, 4) in, (n, 3) out (lol_core::rotations, DIN ISO 8855).
#[pyfunction]
fn tait_bryan_angles<'py>(py: Python<'py>, quaternions: PyReadonlyArray2<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    guard(|| {
        let q = quaternions.as_array();
        if q.ncols() != 4 {
            return Err(input_error(format!("quaternions must have shape (n, 4), got {:?}", q.shape())));
        }
        let quats: Vec<[f64; 4]> = q.rows().into_iter().map(|r| [r[0], r[1], r[2], r[3]]).collect();
        let angles = lol_core::rotations::tait_bryan_angles_of_quats(&quats).map_err(CoreError)?;
        Ok(Array2::from_shape_fn((angles.len(), 3), |(i, c)| angles[i][c]).into_pyarray(py))
    })
}

/// The hull attitude `R = Ry(trim) Rx(heel)` (DIN ISO 8855, yaw zero) at each (heel,
/// trim) [rad]: (n,) and (n,) in, (n, 3, 3) out (lol_core::rotations, as the table's
/// placement uses it).
#[pyfunction]
fn rotation_heel_trim<'py>(
    py: Python<'py>,
    heel: PyReadonlyArray1<f64>,
    trim: PyReadonlyArray1<f64>,
) -> PyResult<Bound<'py, numpy::PyArray3<f64>>> {
    guard(|| {
        let (heel, trim) = (heel.as_slice()?, trim.as_slice()?);
        same_lengths(&[("heel", heel.len()), ("trim", trim.len())])?;
        let out = numpy::ndarray::Array3::from_shape_fn((heel.len(), 3, 3), |(k, i, j)| {
            lol_core::rotations::hull_attitude(heel[k], trim[k])[(i, j)]
        });
        Ok(out.into_pyarray(py))
    })
}

/// Exact clipped integrals of a closed hull mesh in many poses (lol_core::hull): `points`
/// (n, 3) relative to the rotation centre, `faces` (m, 3) vertex indices, `rotations`
/// (P, 3, 3), `translations` (P, 3); returns (P, 11) in the order of lol_core::hull::FIELDS.
#[pyfunction]
fn clipped_integrals<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<f64>,
    faces: PyReadonlyArray2<i64>,
    rotations: PyReadonlyArray3<f64>,
    translations: PyReadonlyArray2<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    guard(|| {
        let rows3 = |name: &str, a: &numpy::ndarray::ArrayView2<f64>| -> PyResult<Vec<[f64; 3]>> {
            if a.ncols() != 3 {
                return Err(package_error("InputError", format!("{name} must have shape (n, 3), got {:?}", a.shape())));
            }
            Ok(a.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect())
        };
        let pts = rows3("points", &points.as_array())?;
        let tr = rows3("translations", &translations.as_array())?;
        let f = faces.as_array();
        if f.ncols() != 3 {
            return Err(package_error("InputError", format!("faces must have shape (m, 3), got {:?}", f.shape())));
        }
        let mut fs = Vec::with_capacity(f.nrows());
        for (k, r) in f.rows().into_iter().enumerate() {
            if r.iter().any(|&v| v < 0) {
                return Err(package_error("InputError", format!("faces[{k}] has a negative vertex index")));
            }
            fs.push([r[0] as usize, r[1] as usize, r[2] as usize]);
        }
        let r = rotations.as_array();
        if r.shape()[1..] != [3, 3] {
            return Err(package_error(
                "InputError",
                format!("rotations must have shape (P, 3, 3), got {:?}", r.shape()),
            ));
        }
        let rot: Vec<[[f64; 3]; 3]> =
            (0..r.shape()[0]).map(|p| std::array::from_fn(|i| std::array::from_fn(|j| r[[p, i, j]]))).collect();
        let out = py.detach(|| fenced(|| Ok(lol_core::hull::clipped_integrals(&pts, &fs, &rot, &tr)?)))?;
        let flat: Vec<f64> = out.iter().flatten().copied().collect();
        let arr = numpy::ndarray::Array2::from_shape_vec((out.len(), lol_core::hull::N_FIELDS), flat)
            .expect("rows of N_FIELDS");
        Ok(arr.into_pyarray(py))
    })
}

/// The package's one level-floating search (lol_core::roots::level_search):
/// `f(brackets (m,) int, z (m,)) -> (values (m,), slopes (m,))`, decreasing in z,
/// positive at `lo`, negative at `hi` (n brackets), from `guess` (or the midpoints), done
/// at `|f| <= tol`; the roots (n,).
#[pyfunction]
#[pyo3(signature = (f, lo, hi, guess=None, tol=0.0))]
fn level_search<'py>(
    py: Python<'py>,
    f: Bound<'py, PyAny>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    guess: Option<Vec<f64>>,
    tol: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    guard(|| {
        let failed: std::cell::RefCell<Option<PyErr>> = std::cell::RefCell::new(None);
        let mut eval = |k: &[usize], z: &[f64]| -> lol_core::Result<(Vec<f64>, Vec<f64>)> {
            let run = || -> PyResult<(Vec<f64>, Vec<f64>)> {
                let args = (k.to_vec().into_pyarray(py), z.to_vec().into_pyarray(py));
                let (v, s): (PyReadonlyArray1<f64>, PyReadonlyArray1<f64>) = f.call1(args)?.extract()?;
                Ok((v.as_slice()?.to_vec(), s.as_slice()?.to_vec()))
            };
            run().map_err(|e| {
                *failed.borrow_mut() = Some(e);
                lol_core::Error::Numerical("the level-search callback raised".into())
            })
        };
        let out = roots::level_search(&mut eval, lo, hi, guess, tol, "the level-floating search (from Python)");
        if let Some(e) = failed.borrow_mut().take() {
            return Err(e);
        }
        Ok(out.map_err(CoreError)?.into_pyarray(py))
    })
}

/// The vertical point loads' net (lol_core::point_loads::point_load_net) at n poses:
/// hydrostatics `h` (n, 3) and, if given, its derivatives `dh` (n, 3, 3), weights
/// `weights` (m,) [N] at `points` (m, 3) from the reference point; returns the net
/// (n, 3), and with `dh` also its derivatives (n, 3, 3).
#[pyfunction]
#[pyo3(signature = (h, dh, points, weights, heel, trim))]
fn point_load_net<'py>(
    py: Python<'py>,
    h: PyReadonlyArray2<f64>,
    dh: Option<numpy::PyReadonlyArray3<f64>>,
    points: PyReadonlyArray2<f64>,
    weights: PyReadonlyArray1<f64>,
    heel: PyReadonlyArray1<f64>,
    trim: PyReadonlyArray1<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let (h, heel, trim) = (h.as_array(), heel.as_slice()?, trim.as_slice()?);
        let n = heel.len();
        same_lengths(&[("h", h.nrows()), ("heel", n), ("trim", trim.len())])?;
        let (pts, w) = point_loads(&points, &weights)?;
        let dh = dh.as_ref().map(|d| d.as_array());
        if h.ncols() != 3 || dh.as_ref().is_some_and(|d| d.shape() != [n, 3, 3]) {
            return Err(input_error(format!("h must be (n, 3) and dh (n, 3, 3) for n = {n} poses")));
        }
        let (mut r, mut j) = (Array2::<f64>::zeros((n, 3)), numpy::ndarray::Array3::<f64>::zeros((n, 3, 3)));
        for k in 0..n {
            let hk = [h[[k, 0]], h[[k, 1]], h[[k, 2]]];
            let dk = dh.as_ref().map(|d| [0, 1, 2].map(|a| [d[[k, a, 0]], d[[k, a, 1]], d[[k, a, 2]]]));
            let (net, jac) = point_loads::point_load_net(&hk, dk.as_ref(), &pts, &w, heel[k], trim[k]);
            for a in 0..3 {
                r[[k, a]] = net[a];
                for b in 0..3 {
                    j[[k, a, b]] = jac[a][b];
                }
            }
        }
        if dh.is_none() {
            return Ok(r.into_pyarray(py).into_any());
        }
        Ok((r.into_pyarray(py), j.into_pyarray(py)).into_pyobject(py)?.into_any())
    })
}

/// Point loads from (m, 3) points and (m,) weights, checked.
fn point_loads(
    points: &PyReadonlyArray2<f64>,
    weights: &PyReadonlyArray1<f64>,
) -> PyResult<(Vec<Vector3<f64>>, Vec<f64>)> {
    let (p, w) = (points.as_array(), weights.as_slice()?);
    if p.ncols() != 3 || p.nrows() != w.len() {
        return Err(input_error(format!(
            "point loads: points must be (m, 3) and weights (m,), got {:?} and {}",
            p.shape(),
            w.len()
        )));
    }
    Ok((p.rows().into_iter().map(|r| Vector3::new(r[0], r[1], r[2])).collect(), w.to_vec()))
}

/// The scaled residual of a table's floating equilibrium with point loads, evaluated in
/// lol-core (`lossofload.hydrostatics.equilibrium`): called with poses (m, 3) it gives
/// (net / scale (m, 3), its derivatives / scale (m, 3, 3)), and `newton` evaluates it
/// without calling back into Python.
#[pyclass(frozen, skip_from_py_object, module = "lossofload._core")]
struct FloatingTable {
    inner: point_loads::FloatingTable,
}

#[pymethods]
impl FloatingTable {
    #[new]
    fn new(
        table: &HydrostaticTable,
        points: PyReadonlyArray2<f64>,
        weights: PyReadonlyArray1<f64>,
        scale: PyReadonlyArray1<f64>,
    ) -> PyResult<Self> {
        guard(|| {
            let (points, weights) = point_loads(&points, &weights)?;
            let scale = svec::<3>("scale", scale.as_slice()?)?;
            let inner = point_loads::FloatingTable::new(table.inner.clone(), points, weights, scale.into())
                .map_err(CoreError)?;
            Ok(FloatingTable { inner })
        })
    }

    /// (residuals (m, 3), jacobians (m, 3, 3)) at poses (m, 3), scaled.
    fn __call__<'py>(&self, py: Python<'py>, poses: PyReadonlyArray2<f64>) -> PyResult<PyResidual<'py>> {
        guard(|| {
            let poses = poses.as_array();
            if poses.ncols() != 3 {
                return Err(input_error(format!("poses must have shape (m, 3), got {:?}", poses.shape())));
            }
            let xs: Vec<[f64; 3]> = poses.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
            let (rs, js) = self.inner.evaluate(&xs).map_err(CoreError)?;
            let n = xs.len();
            let r = Array2::from_shape_fn((n, 3), |(k, a)| rs[k][a]).into_pyarray(py);
            let j = numpy::ndarray::Array3::from_shape_fn((n, 3, 3), |(k, a, b)| js[k][a][b]).into_pyarray(py);
            Ok((r, j))
        })
    }
}

type PyResidual<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, numpy::PyArray3<f64>>);

/// The package's one damped Newton (lol_core::newton) on poses (heave, heel, trim):
/// `residual(poses (m, 3)) -> (residuals (m, 3), jacobians (m, 3, 3))` (scaled by the
/// caller), starts `x0` (n, 3), the `free` unknowns. Returns (x (n, 3), residual (n, 3),
/// iterations (n,)). An exception in `residual` propagates. A `FloatingTable` residual is
/// evaluated in lol-core, without calls into Python.
#[pyfunction]
#[pyo3(signature = (residual, x0, free, tol, max_iter, max_step, halvings=7, accept_worse=true))]
#[allow(clippy::too_many_arguments)]
fn newton<'py>(
    py: Python<'py>,
    residual: Bound<'py, PyAny>,
    x0: PyReadonlyArray2<f64>,
    free: Vec<usize>,
    tol: f64,
    max_iter: usize,
    max_step: (f64, f64, f64),
    halvings: usize,
    accept_worse: bool,
) -> PyResult<PyNewton<'py>> {
    guard(|| {
        let x0 = x0.as_array();
        if x0.ncols() != 3 {
            return Err(input_error(format!("x0 must have shape (n, 3), got {:?}", x0.shape())));
        }
        let starts: Vec<[f64; 3]> = x0.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
        let failed: std::cell::RefCell<Option<PyErr>> = std::cell::RefCell::new(None);
        let in_rust = residual.cast::<FloatingTable>().ok().map(|f| f.get().inner.clone());
        let mut eval = |poses: &[[f64; 3]]| -> lol_core::Result<lol_core::newton::Evaluated> {
            if let Some(f) = &in_rust {
                return f.evaluate(poses);
            }
            let run = || -> PyResult<lol_core::newton::Evaluated> {
                let arr = Array2::from_shape_fn((poses.len(), 3), |(k, c)| poses[k][c]).into_pyarray(py);
                let out = residual.call1((arr,))?;
                let (r, j): (PyReadonlyArray2<f64>, numpy::PyReadonlyArray3<f64>) = out.extract()?;
                let (r, j) = (r.as_array(), j.as_array());
                if r.shape() != [poses.len(), 3] || j.shape() != [poses.len(), 3, 3] {
                    return Err(input_error(format!(
                        "residual must return (m, 3) and (m, 3, 3) arrays for m = {} poses, got {:?} and {:?}",
                        poses.len(),
                        r.shape(),
                        j.shape()
                    )));
                }
                let rs = (0..poses.len()).map(|k| [r[[k, 0]], r[[k, 1]], r[[k, 2]]]).collect();
                let js =
                    (0..poses.len()).map(|k| [0, 1, 2].map(|a| [j[[k, a, 0]], j[[k, a, 1]], j[[k, a, 2]]])).collect();
                Ok((rs, js))
            };
            run().map_err(|e| {
                *failed.borrow_mut() = Some(e);
                lol_core::Error::Numerical("the residual callback raised".into())
            })
        };
        let settings = lol_core::newton::Settings {
            tol,
            max_iter,
            max_step: [max_step.0, max_step.1, max_step.2],
            halvings,
            accept_worse,
            stall_tol: tol,
        };
        let sol = lol_core::newton::solve(&mut eval, &starts, &free, &settings);
        if let Some(e) = failed.borrow_mut().take() {
            return Err(e);
        }
        let sol = sol.map_err(CoreError)?;
        let n = sol.x.len();
        let x = Array2::from_shape_fn((n, 3), |(k, c)| sol.x[k][c]).into_pyarray(py);
        let r = Array2::from_shape_fn((n, 3), |(k, c)| sol.residual[k][c]).into_pyarray(py);
        Ok((x, r, sol.iterations.into_pyarray(py)))
    })
}

/// Poses, residuals, iterations.
type PyNewton<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<usize>>);

/// The record channels that make up a state of `phase` ("coupled", "free"), in order.
#[pyfunction]
fn state_channels(phase: &str) -> PyResult<Vec<&'static str>> {
    guard(|| match phase {
        "coupled" => Ok(records::COUPLED_STATE_CHANNELS.to_vec()),
        "free" | "hanging" | "tandem" => Ok(records::FREE_STATE_CHANNELS.to_vec()),
        _ => Err(input_error(format!("phase must be 'coupled', 'free', 'hanging' or 'tandem', got {phase:?}"))),
    })
}

/// Two arrays of one length.
type PyPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// The names of a sweep's outcome columns, in order (lol_core::sweep::Outcome::COLUMNS).
#[pyfunction]
fn outcome_columns() -> PyResult<Vec<&'static str>> {
    guard(|| Ok(Outcome::COLUMNS.to_vec()))
}

/// Checks one rope by lol-core's rule (lol_core::model::Rope::checked), its inputs
/// named "Rope ea", "Rope falls", ...
#[pyfunction]
#[pyo3(signature = (ea, falls, damping, breaking_load, breaking_duration))]
fn check_rope(
    ea: Option<f64>,
    falls: i64,
    damping: f64,
    breaking_load: Option<f64>,
    breaking_duration: f64,
) -> PyResult<()> {
    guard(|| {
        // a negative count is no count: lol-core refuses it as fewer than one fall
        let falls = u32::try_from(falls.max(0))
            .map_err(|_| input_error(format!("Rope falls must be a whole number of parts of wire, got {falls}")))?;
        let rope = Rope { ea, falls, damping, breaking_load, breaking_duration, ..Rope::RIGID };
        rope.checked("Rope ", 0).map_err(CoreError)?;
        Ok(())
    })
}

/// Checks a hydrostatic table's node counts (lol_core::forces::table::check_node_counts).
#[pyfunction]
fn check_table_grid(nz: usize, nheel: usize, ntrim: usize) -> PyResult<()> {
    fenced(|| Ok(lol_core::forces::table::check_node_counts(nz, nheel, ntrim)?))
}

/// Checks a body's mass (lol_core::model::check_mass), named `name` in the error.
#[pyfunction]
fn check_mass(name: &str, mass: f64) -> PyResult<()> {
    fenced(|| Ok(lol_core::model::check_mass(name, mass)?))
}

/// The steps of the central differences of a hydrostatic stiffness for a problem of
/// size `length` [m] (lol_core::stability::difference_steps): (heave, roll, pitch).
#[pyfunction]
fn difference_steps(length: f64) -> PyResult<[f64; 3]> {
    guard(|| Ok(stability::difference_steps(length).into()))
}

/// The six poses (6, 3) of the central differences about `pose` with `steps`
/// (lol_core::stability::difference_poses).
#[pyfunction]
fn difference_poses<'py>(py: Python<'py>, pose: Vec<f64>, steps: Vec<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    guard(|| {
        let (x, h) = (svec::<3>("pose", &pose)?, svec::<3>("steps", &steps)?);
        let poses = stability::difference_poses(&x, &h);
        Ok(Array2::from_shape_fn((6, 3), |(i, j)| poses[i][j]).into_pyarray(py))
    })
}

/// The stiffness (3, 3), symmetrised, and its asymmetry from the generalized forces `q`
/// (6, 3) at the difference poses with `steps` (lol_core::stability::stiffness_from_differences).
#[pyfunction]
fn stiffness_from_differences<'py>(
    py: Python<'py>,
    q: PyReadonlyArray2<f64>,
    steps: Vec<f64>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, f64)> {
    guard(|| {
        let q = q.as_array();
        if q.shape() != [6, 3] {
            return Err(input_error(format!("q must have shape (6, 3), got {:?}", q.shape())));
        }
        let values: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::new(q[[i, 0]], q[[i, 1]], q[[i, 2]]));
        let (k, asymmetry) = stability::stiffness_from_differences(&values, &svec::<3>("steps", &steps)?);
        Ok((Array2::from_shape_fn((3, 3), |(i, j)| k[(i, j)]).into_pyarray(py), asymmetry))
    })
}

/// The output channels of a record: [(name, width)], in record order.
#[pyfunction]
fn channels() -> PyResult<Vec<(&'static str, usize)>> {
    guard(|| Ok(CHANNELS.to_vec()))
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("STOP_MARGIN", early_stop::STOP_MARGIN)?;
    m.add("INTERRUPTIBLE_STEPS", INTERRUPTIBLE_STEPS)?;
    m.add("PROBE_FACTOR", early_stop::PROBE_FACTOR)?;
    m.add_class::<LinearHydrostatics>()?;
    m.add_class::<HydrostaticTable>()?;
    m.add_class::<StateSpaceRadiation>()?;
    m.add_class::<ConvolutionRadiation>()?;
    m.add_class::<RollDamping>()?;
    m.add_class::<WaveExcitation>()?;
    m.add_class::<Wind>()?;
    m.add_class::<CrossFlowDrag>()?;
    m.add_class::<System>()?;
    m.add_function(wrap_pyfunction!(channels, m)?)?;
    m.add_function(wrap_pyfunction!(ramp_factor, m)?)?;
    m.add_function(wrap_pyfunction!(tait_bryan_angles, m)?)?;
    m.add_function(wrap_pyfunction!(check_rigid_body, m)?)?;
    m.add_function(wrap_pyfunction!(hanging_load, m)?)?;
    m.add_function(wrap_pyfunction!(state_channels, m)?)?;
    m.add_function(wrap_pyfunction!(rotation_heel_trim, m)?)?;
    m.add_function(wrap_pyfunction!(clipped_integrals, m)?)?;
    m.add_class::<Simulator>()?;
    m.add_function(wrap_pyfunction!(newton, m)?)?;
    m.add_function(wrap_pyfunction!(point_load_net, m)?)?;
    m.add_class::<FloatingTable>()?;
    m.add_function(wrap_pyfunction!(level_search, m)?)?;
    m.add_function(wrap_pyfunction!(outcome_columns, m)?)?;
    m.add_function(wrap_pyfunction!(check_rope, m)?)?;
    m.add_function(wrap_pyfunction!(check_table_grid, m)?)?;
    m.add_function(wrap_pyfunction!(check_mass, m)?)?;
    m.add_function(wrap_pyfunction!(difference_steps, m)?)?;
    m.add_function(wrap_pyfunction!(difference_poses, m)?)?;
    m.add_function(wrap_pyfunction!(stiffness_from_differences, m)?)?;
    Ok(())
}
