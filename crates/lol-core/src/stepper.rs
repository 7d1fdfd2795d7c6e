//! The one time loop: fixed-step RK4 through the coupled phase, the second failure
//! at the delay time, and the free phase. [`run`], [`run_many`] and the delay sweep
//! ([`crate::sweep`]) all drive a [`Stepper`]; what they keep of a run is an
//! [`Observer`] (records, or a running outcome).
//!
//! The time grid is `t0 + k dt`, k = 0..=n ([`Grid`]). A delay between grid points
//! splits that one step at the delay, so the failure happens exactly at `t_d` and the
//! grid is kept; a delay within 1e-9 dt of a grid point is that grid point. A delay at
//! or beyond the end of the run means the second rope does not fail within it. The
//! hot loop allocates nothing: the extra-state buffers live in a [`Workspace`].

use crate::dynamics::{
    coupled, coupled_rates, coupled_rates_at, free, free_rates, free_rates_at, hanging_rates_at, hanging_rope, q4,
    release_load, ship_kinematics_free, v3, At, CoupledState, FreeState,
};
use crate::error::{Error, Result};
use crate::forces::ShipKinematics;
use crate::model::System;
use crate::records::Recorder;
use crate::rotations::{quat_normalize, quat_to_matrix, roll_of_quat};
use nalgebra::SVector;
use rayon::prelude::*;

/// Mechanical state of a phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mech {
    /// Rigid ropes: the load on the remaining rope, a constrained multibody system.
    Coupled(CoupledState),
    /// After the second failure (either rope model): ship and load apart.
    Free(FreeState),
    /// Elastic ropes: the load on the remaining rope, two free bodies and a rope force
    /// element ([`crate::rope`]); the second failure removes the element (to `Free`, the
    /// same state vector).
    Hanging(FreeState),
}

impl Mech {
    /// Whether the remaining rope still holds the load.
    pub fn holding(&self) -> bool {
        !matches!(self, Mech::Free(_))
    }
}

/// A full simulation state: resumable, and the branching point of delay sweeps.
#[derive(Debug, Clone, PartialEq)]
pub struct SimState {
    pub time: f64,
    pub mech: Mech,
    /// Internal states of the ship's force models (e.g. radiation), `System::n_extra`.
    pub extra: Vec<f64>,
}

#[derive(Debug, Clone, Copy)]
pub struct RunSpec {
    /// Time of the second failure, measured like `time` (first failure at t = 0);
    /// `None`: the remaining rope never fails.
    pub delay: Option<f64>,
    pub duration: f64,
    pub dt: f64,
    /// Write every n-th step (and the last).
    pub output_every: usize,
    /// Also write all force-model states to every record (for exact resumption);
    /// the work accumulators are always written.
    pub record_states: bool,
}

pub struct RunOutput {
    /// `n_records * record_width`, row-major (see [`record_width`]).
    pub records: Vec<f64>,
    /// The coupled-side record at the second failure, if it happened.
    pub at_failure: Option<Vec<f64>>,
    pub final_state: SimState,
    /// Where the run stopped at the capsize angle ([`RunEnd::capsize_angle`]), if it did.
    pub capsize_time: Option<f64>,
    /// Why the run ended before its end (with [`RunEnd::keep_on_error`]): the error of
    /// the step that could not be taken; the records hold every row before it.
    pub ended_early: Option<String>,
}

/// How a run may end before its duration: at the capsize angle, and (with
/// `keep_on_error`) at a step that cannot be taken (a pose outside a table, a
/// non-finite state), keeping what was computed. By default neither.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunEnd {
    /// Stop at the first row with |roll| >= this angle [rad], in (0, pi].
    pub capsize_angle: Option<f64>,
    pub keep_on_error: bool,
}

/// The capsize rule of runs and sweeps alike: |roll| at or beyond the capsize angle.
pub fn capsized(roll: f64, capsize_angle: f64) -> bool {
    roll.abs() >= capsize_angle
}

/// A capsize angle must lie in (0, pi].
pub fn check_capsize_angle(capsize_angle: f64) -> Result<()> {
    if capsize_angle > 0.0 && capsize_angle <= std::f64::consts::PI {
        Ok(())
    } else {
        Err(Error::invalid("capsize_angle", format!("must lie in (0, pi], got {capsize_angle}")))
    }
}

/// The ship's roll [rad] in a state (DIN ISO 8855, from its quaternion).
pub fn roll_of(mech: &Mech) -> f64 {
    match mech {
        Mech::Coupled(x) => roll_of_quat(&x.as_slice()[coupled::SHIP_QUAT..coupled::SHIP_QUAT + 4]),
        Mech::Free(x) | Mech::Hanging(x) => roll_of_quat(&x.as_slice()[free::SHIP_QUAT..free::SHIP_QUAT + 4]),
    }
}

/// Preallocated buffers for the force models' internal states and their per-step
/// workspaces, and which step's end the workspaces' caches belong to ([`Carry`]).
pub struct Workspace {
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
    scratch: Vec<f64>,
    /// This workspace's identity and the number of steps finished on it: the tokens it hands out.
    id: u64,
    finished: u64,
    /// The token of the states its scratch was last left for, if that step finished.
    cached: Option<(u64, u64)>,
}

impl Workspace {
    pub fn new(sys: &System) -> Self {
        static NEXT_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let n = sys.n_extra;
        Workspace {
            k: [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            tmp: vec![0.0; n],
            scratch: vec![0.0; sys.scratch_len],
            id: NEXT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            finished: 0,
            cached: None,
        }
    }
}

/// Which step's end a set of force-model states is: the token of the step that made
/// them, on the workspace that took it (none for states from elsewhere). A step that
/// starts from states whose carry matches its workspace's last finished step continues
/// it ([`crate::forces::Stage::continued`]), and the force models may use what they kept
/// for it (the radiation's history values of its new states, summed in the same pass
/// that advanced them). Each finished step gets a token no other step has (the
/// workspace's identity and its count of steps), so a clone of the states (a branch)
/// may continue on the workspace that made them and nowhere else; a carry that matches
/// nothing only costs the recomputation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
struct Carry(Option<(u64, u64)>);

/// Force-model states (`System::n_extra` of them) together with which finished step
/// they are ([`Carry`]): what the step functions advance. Reading them is free; writing
/// them through [`ForceStates::values_mut`] forgets the carry, so that no step can take
/// what the force models kept for other values.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceStates {
    values: Vec<f64>,
    carry: Carry,
}

impl ForceStates {
    /// States from elsewhere (a start state, a user's): no step's end.
    pub fn new(values: Vec<f64>) -> Self {
        ForceStates { values, carry: Carry::default() }
    }

    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The states to write: they are then no step's end.
    pub fn values_mut(&mut self) -> &mut [f64] {
        self.carry = Carry::default();
        &mut self.values
    }
}

/// One classical RK4 step of `x' = f(t, x)` together with the extra states `e`.
/// Returns the new state and what the first stage reported about the start state.
/// The extra states in `sys.rk_ranges` are integrated here; the force models advance
/// their own states themselves (`ShipForce::finish_step`) from the four stages.
fn rk4<const N: usize, I>(
    sys: &System,
    f: impl Fn(f64, &SVector<f64, N>, &[f64], &mut [f64], &mut At) -> Result<(SVector<f64, N>, I)>,
    t: f64,
    x: &SVector<f64, N>,
    states: &mut ForceStates,
    h: f64,
    ws: &mut Workspace,
) -> Result<(SVector<f64, N>, I)> {
    // the scratch is this step's from here on: it is left for the new states only once
    // the step has finished (an error in a stage leaves no cache behind)
    let continued = states.carry.0.is_some() && states.carry.0 == ws.cached;
    ws.cached = None;
    states.carry = Carry::default();
    let Workspace { k, tmp, scratch, .. } = ws;
    let [k1e, k2e, k3e, k4e] = k;
    let e = &mut states.values;
    let start: &[f64] = e;
    fn stage<'a>(index: usize, h: f64, start: &'a [f64], scratch: &'a mut [f64], continued: bool) -> At<'a> {
        At::Stage { index, h, start, scratch, continued }
    }
    let (k1, info) = f(t, x, start, k1e, &mut stage(0, h, start, scratch, continued))?;
    for r in &sys.rk_ranges {
        for i in r.clone() {
            tmp[i] = start[i] + 0.5 * h * k1e[i];
        }
    }
    let (k2, _) = f(t + 0.5 * h, &(x + k1 * (0.5 * h)), tmp, k2e, &mut stage(1, h, start, scratch, continued))?;
    for r in &sys.rk_ranges {
        for i in r.clone() {
            tmp[i] = start[i] + 0.5 * h * k2e[i];
        }
    }
    let (k3, _) = f(t + 0.5 * h, &(x + k2 * (0.5 * h)), tmp, k3e, &mut stage(2, h, start, scratch, continued))?;
    for r in &sys.rk_ranges {
        for i in r.clone() {
            tmp[i] = start[i] + h * k3e[i];
        }
    }
    let (k4, _) = f(t + h, &(x + k3 * h), tmp, k4e, &mut stage(3, h, start, scratch, continued))?;
    for r in &sys.rk_ranges {
        for i in r.clone() {
            e[i] += h / 6.0 * (k1e[i] + 2.0 * k2e[i] + 2.0 * k3e[i] + k4e[i]);
        }
    }
    for (f, slots) in sys.forces.iter().zip(&sys.slots).filter(|(_, s)| s.owns_states) {
        f.finish_step(h, &mut e[slots.states.clone()], &mut scratch[slots.scratch.clone()]);
    }
    ws.finished += 1;
    ws.cached = Some((ws.id, ws.finished));
    states.carry = Carry(ws.cached);
    Ok((x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0), info))
}

/// Checks the new state of a step: the body state and the force-model states, but not
/// the own states of the forces whose update keeps them finite
/// (`ShipForce::own_states_stay_finite`; the radiation state-space, nearly all states).
fn check_finite<const N: usize>(sys: &System, x: &SVector<f64, N>, e: &[f64], t: f64) -> Result<()> {
    // no early exits, so that the scans vectorise
    if !x.as_slice().iter().fold(true, |ok, v| ok & v.is_finite()) {
        return Err(Error::NonFinite { time: t, what: "body state".into() });
    }
    let mut finite = true;
    for r in &sys.finite_ranges {
        finite &= e[r.clone()].iter().fold(true, |ok, v| ok & v.is_finite());
    }
    if !finite {
        return Err(Error::NonFinite { time: t, what: "force-model states".into() });
    }
    Ok(())
}

/// The ship's kinematics in a state of either phase.
pub fn ship_kinematics(t: f64, mech: &Mech) -> ShipKinematics {
    match mech {
        Mech::Coupled(x) => ShipKinematics {
            time: t,
            position: v3(x, coupled::SHIP_POS),
            rotation: quat_to_matrix(&q4(x, coupled::SHIP_QUAT)),
            velocity: v3(x, coupled::SHIP_VEL),
            angular_velocity: v3(x, coupled::SHIP_OMEGA),
        },
        Mech::Free(x) | Mech::Hanging(x) => ship_kinematics_free(t, x),
    }
}

/// The force models' internal states at the start of a run from `mech` at `time`.
pub fn initial_extra(sys: &System, time: f64, mech: &Mech) -> Vec<f64> {
    let kin = ship_kinematics(time, mech);
    let mut e = vec![0.0; sys.n_extra];
    for (f, slots) in sys.forces.iter().zip(&sys.slots) {
        f.init_states(&kin, &mut e[slots.states.clone()]);
    }
    e
}

fn after_step(sys: &System, t: f64, mech: &Mech, e: &mut [f64]) {
    if !sys.any_after_step {
        return;
    }
    let kin = ship_kinematics(t, mech);
    for (f, slots) in sys.forces.iter().zip(&sys.slots).filter(|(f, _)| f.has_after_step()) {
        f.after_step(&kin, &mut e[slots.states.clone()]);
    }
}

/// One coupled RK4 step; returns the new state and the rope tension at the start.
/// The force-model states `e` are advanced in place (in all step functions).
pub fn step_coupled(
    sys: &System,
    t: f64,
    x: &CoupledState,
    e: &mut ForceStates,
    h: f64,
    ws: &mut Workspace,
) -> Result<(CoupledState, f64)> {
    let (mut xn, tension) = rk4(
        sys,
        |t, x, e, de, at| coupled_rates_at(sys, t, x, e, de, at).map(|r| (r.rates, r.tension)),
        t,
        x,
        e,
        h,
        ws,
    )?;
    quat_normalize(&mut xn.as_mut_slice()[coupled::SHIP_QUAT..]);
    quat_normalize(&mut xn.as_mut_slice()[coupled::LOAD_QUAT..]);
    check_finite(sys, &xn, &e.values, t + h)?;
    after_step(sys, t + h, &Mech::Coupled(xn), &mut e.values);
    Ok((xn, tension))
}

/// One RK4 step of the elastic model with the load on the remaining rope; returns the
/// new state and the rope tension at the start.
pub fn step_hanging(
    sys: &System,
    t: f64,
    x: &FreeState,
    e: &mut ForceStates,
    h: f64,
    ws: &mut Workspace,
) -> Result<(FreeState, f64)> {
    let (xn, tension) = rk4(sys, |t, x, e, de, at| hanging_rates_at(sys, t, x, e, de, at), t, x, e, h, ws)?;
    Ok((end_of_free_step(sys, t + h, xn, e, Mech::Hanging)?, tension))
}

/// The end of a step of a free state (hanging or free) at `t`: unit quaternions, the
/// finiteness check, the force models' after-step.
#[inline(always)]
fn end_of_free_step(
    sys: &System,
    t: f64,
    mut xn: FreeState,
    e: &mut ForceStates,
    phase: impl Fn(FreeState) -> Mech,
) -> Result<FreeState> {
    quat_normalize(&mut xn.as_mut_slice()[free::SHIP_QUAT..]);
    quat_normalize(&mut xn.as_mut_slice()[free::LOAD_QUAT..]);
    check_finite(sys, &xn, &e.values, t)?;
    after_step(sys, t, &phase(xn), &mut e.values);
    Ok(xn)
}

/// One free-phase RK4 step.
pub fn step_free(
    sys: &System,
    t: f64,
    x: &FreeState,
    e: &mut ForceStates,
    h: f64,
    ws: &mut Workspace,
) -> Result<FreeState> {
    let (xn, ()) = rk4(sys, |t, x, e, de, at| free_rates_at(sys, t, x, e, de, at).map(|r| (r, ())), t, x, e, h, ws)?;
    end_of_free_step(sys, t + h, xn, e, Mech::Free)
}

fn coupled_tension(sys: &System, t: f64, x: &CoupledState, e: &[f64], ws: &mut Workspace) -> Result<f64> {
    Ok(coupled_rates(sys, t, x, e, &mut ws.k[0])?.tension)
}

/// The remaining rope's tension in a holding state (rigid: from the rates there).
fn holding_tension(sys: &System, t: f64, mech: &Mech, e: &[f64], ws: &mut Workspace) -> Result<f64> {
    match mech {
        Mech::Coupled(x) => coupled_tension(sys, t, x, e, ws),
        Mech::Hanging(x) => Ok(hanging_rope(sys, t, x)?.tension),
        Mech::Free(_) => Ok(0.0),
    }
}

/// How far from unit length a quaternion of a start state may be: `| |q| - 1 | <=
/// QUATERNION_TOLERANCE`; within it the stepper normalises it, beyond it the state is refused.
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

/// Checks a start state: finite, unit quaternions (within [`QUATERNION_TOLERANCE`]),
/// force-model states of the system's length.
pub fn validate_state(sys: &System, start: &SimState) -> Result<()> {
    if !start.time.is_finite() {
        return Err(Error::invalid("initial", format!("has a time that is not finite: {}", start.time)));
    }
    match (&start.mech, sys.elastic()) {
        (Mech::Coupled(_), true) => {
            return Err(Error::invalid(
                "initial",
                "is a coupled state of the rigid-rope model but the ropes are elastic: start from a hanging state",
            ))
        }
        (Mech::Hanging(_), false) => {
            return Err(Error::invalid(
                "initial",
                "is a hanging state of the elastic-rope model but the ropes are rigid: start from a coupled state",
            ))
        }
        _ => {}
    }
    let (v, quats): (&[f64], [(usize, &str); 2]) = match &start.mech {
        Mech::Coupled(x) => (x.as_slice(), [(coupled::SHIP_QUAT, "ship"), (coupled::LOAD_QUAT, "load")]),
        Mech::Free(x) | Mech::Hanging(x) => (x.as_slice(), [(free::SHIP_QUAT, "ship"), (free::LOAD_QUAT, "load")]),
    };
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(Error::invalid("initial", format!("has a non-finite value {} at index {i} of its state", v[i])));
    }
    for (at, body) in quats {
        let norm = v[at..at + 4].iter().map(|q| q * q).sum::<f64>().sqrt();
        if (norm - 1.0).abs() > QUATERNION_TOLERANCE {
            return Err(Error::invalid(
                "initial",
                format!(
                    "has a {body} quaternion of length {norm:.9} (state indices {at}..{}): attitudes must be unit \
                     quaternions to within {QUATERNION_TOLERANCE:e}; take states from a result (State.from_result) \
                     or normalise it",
                    at + 4
                ),
            ));
        }
    }
    if start.extra.len() != sys.n_extra {
        return Err(Error::invalid(
            "initial",
            format!("has {} force-model states but the system needs {}", start.extra.len(), sys.n_extra),
        ));
    }
    if let Some(i) = start.extra.iter().position(|x| !x.is_finite()) {
        return Err(Error::invalid("initial", format!("has a non-finite force-model state at index {i}")));
    }
    for (f, slots) in sys.forces.iter().zip(&sys.slots) {
        f.check_states(&start.extra[slots.states.clone()]).map_err(|reason| {
            Error::invalid("initial", format!("has force-model states that {} cannot take: {reason}", f.name()))
        })?;
    }
    Ok(())
}

/// Checks the time of the second failure for a run from `start`: finite, >= 0, not
/// before a coupled start, and not after a free start (whose rope has already failed).
pub fn validate_delay(start: &SimState, d: f64, dt: f64) -> Result<()> {
    if !d.is_finite() || d < 0.0 {
        return Err(Error::invalid("delay", format!("must be finite and >= 0 (or None), got {d:e}")));
    }
    match start.mech {
        Mech::Coupled(_) | Mech::Hanging(_) if d < start.time - 1e-9 * dt => {
            Err(Error::invalid("delay", format!("= {d} s lies before the coupled start state at t = {} s", start.time)))
        }
        Mech::Free(_) if d > start.time + 1e-9 * dt => Err(Error::invalid(
            "delay",
            format!(
                "= {d} s lies after the free start state at t = {} s, whose remaining rope has already failed: \
                 pass the delay of the run it comes from, or None",
                start.time
            ),
        )),
        _ => Ok(()),
    }
}

/// Checks a run and returns its number of steps; `check_dt` also linearises the rates
/// at the start state for the time-step limit.
pub fn validate_run(sys: &System, start: &SimState, spec: &RunSpec, check_dt: bool) -> Result<usize> {
    if !spec.dt.is_finite() || spec.dt <= 0.0 {
        return Err(Error::invalid("dt", format!("must be positive and finite, got {:e}", spec.dt)));
    }
    if !spec.duration.is_finite() || spec.duration < 0.0 {
        return Err(Error::invalid("duration", format!("must be finite and >= 0, got {:e}", spec.duration)));
    }
    if let Some(d) = spec.delay {
        validate_delay(start, d, spec.dt)?;
    }
    if spec.output_every == 0 {
        return Err(Error::invalid("output_every", "must be >= 1"));
    }
    validate_state(sys, start)?;
    if start.time.abs() * f64::EPSILON > 1e-6 * spec.dt {
        return Err(Error::invalid(
            "initial",
            format!(
                "has a time t = {:e} s at which dt = {:e} s is below the resolution of the clock (1e6 steps of \
                 dt must exceed t's rounding): shift the time origin",
                start.time, spec.dt
            ),
        ));
    }
    let n = (spec.duration / spec.dt).round();
    if (n * spec.dt - spec.duration).abs() > 1e-9 * spec.duration.max(spec.dt) {
        return Err(Error::invalid(
            "duration",
            format!("must be a whole number of time steps dt = {} s, got {} s", spec.dt, spec.duration),
        ));
    }
    if n >= MAX_STEPS as f64 {
        return Err(Error::invalid(
            "duration",
            format!(
                "= {} s at dt = {} s is {n:.3e} steps, more than a run may take ({MAX_STEPS:.0e}): shorten the run",
                spec.duration, spec.dt
            ),
        ));
    }
    for f in &sys.forces {
        f.check_time_step(spec.dt)?;
    }
    if check_dt {
        check_time_step(sys, start, spec.dt)?;
    }
    Ok(n as usize)
}

/// The most steps a run may take (about 11.6 days of simulated time at dt = 0.01 s).
pub const MAX_STEPS: usize = 100_000_000;

/// RK4 is stable for `dt |lambda| < 2.78` on the imaginary axis; we ask for 2.0
/// (a margin for the non-linearity), checked at the start state.
pub const MAX_DT_TIMES_RATE: f64 = 2.0;

/// The bound of the Schur iteration for the eigenvalues of the time-step check.
const SCHUR_ITERATIONS: usize = 10_000;

/// Central-difference Jacobian of the rates, dense, column by column.
fn rates_jacobian<const N: usize>(
    x: &SVector<f64, N>,
    f: impl Fn(&SVector<f64, N>) -> Result<SVector<f64, N>>,
) -> Result<nalgebra::DMatrix<f64>> {
    let mut j = nalgebra::DMatrix::zeros(N, N);
    for c in 0..N {
        let h = 1e-6 * x[c].abs().max(1e-3);
        let mut xp = *x;
        let mut xm = *x;
        xp[c] += h;
        xm[c] -= h;
        let d = (f(&xp)? - f(&xm)?) / (2.0 * h);
        j.set_column(c, &d);
    }
    Ok(j)
}

/// The largest |eigenvalue| [1/s] of the linearised body dynamics at `start`, or of
/// any force model's internal dynamics.
pub fn fastest_rate(sys: &System, start: &SimState) -> Result<f64> {
    let mut scratch = vec![0.0; sys.n_extra];
    let e = &start.extra;
    let t = start.time;
    let j = match start.mech {
        Mech::Coupled(x) => rates_jacobian(&x, |y| {
            let mut s = scratch.clone();
            coupled_rates(sys, t, y, e, &mut s).map(|r| r.rates)
        })?,
        Mech::Free(x) => rates_jacobian(&x, |y| {
            let mut s = scratch.clone();
            free_rates(sys, t, y, e, &mut s)
        })?,
        Mech::Hanging(x) => rates_jacobian(&x, |y| {
            let mut s = scratch.clone();
            hanging_rates_at(sys, t, y, e, &mut s, &mut At::Instant).map(|r| r.0)
        })?,
    };
    scratch.clear();
    if j.iter().any(|v| !v.is_finite()) {
        return Err(Error::NonFinite {
            time: t,
            what: "rates at the start state (linearised for the time-step check)".into(),
        });
    }
    // Bounded Schur iteration: never an endless loop, whatever the matrix.
    let schur =
        nalgebra::linalg::Schur::try_new(j, f64::EPSILON, SCHUR_ITERATIONS).ok_or_else(|| Error::NotConverged {
            solve: "eigenvalues of the linearised rates (time-step check)".into(),
            iterations: SCHUR_ITERATIONS,
            detail: "the Schur iteration did not converge".into(),
        })?;
    let body = schur.complex_eigenvalues().iter().map(|l| l.norm()).fold(0.0, f64::max);
    Ok(sys.forces.iter().map(|f| f.fastest_rate()).fold(body, f64::max))
}

fn check_time_step(sys: &System, start: &SimState, dt: f64) -> Result<()> {
    if sys.elastic() && start.mech.holding() {
        // the rope's axial mode, also when the rope starts slack (the linearisation misses it)
        let kin = ship_kinematics(start.time, &start.mech);
        let (Mech::Hanging(x) | Mech::Free(x)) = start.mech else { unreachable!("elastic starts are free states") };
        let r_el = quat_to_matrix(&q4(&x, free::LOAD_QUAT));
        let omega = crate::rope::axial_frequency(sys, crate::model::REMAINING_ROPE, &kin.rotation, &r_el);
        if dt * omega > MAX_DT_TIMES_RATE {
            return Err(Error::invalid(
                "dt",
                format!(
                    "= {dt} s is too large for the remaining rope's axial mode: omega = sqrt(k_eff / m_eff) = \
                     {omega:.4} rad/s (period {:.4e} s); RK4 needs dt <= {:.4e} s (dt omega <= \
                     {MAX_DT_TIMES_RATE}); reduce dt, or soften the rope (ea, falls) or the tip",
                    2.0 * std::f64::consts::PI / omega,
                    MAX_DT_TIMES_RATE / omega
                ),
            ));
        }
    }
    let rate = fastest_rate(sys, start)?;
    if dt * rate > MAX_DT_TIMES_RATE {
        return Err(Error::invalid(
            "dt",
            format!(
                "= {dt} s is too large: the fastest mode at the start state has |lambda| = {rate:.4} 1/s \
             (period {:.4e} s); RK4 needs dt <= {:.4e} s",
                2.0 * std::f64::consts::PI / rate,
                MAX_DT_TIMES_RATE / rate
            ),
        ));
    }
    Ok(())
}

/// The time grid of a run: `t_k = t0 + k dt`, k = 0..=n_steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub t0: f64,
    pub dt: f64,
    pub n_steps: usize,
}

impl Grid {
    /// Grid time `t_k`.
    #[inline]
    pub fn time(&self, k: usize) -> f64 {
        self.t0 + k as f64 * self.dt
    }

    /// The end of the run, `t_n`.
    pub fn end(&self) -> f64 {
        self.time(self.n_steps)
    }

    /// The time the second rope fails on this grid for a requested `delay`: snapped to
    /// a grid point within 1e-9 dt of it; `None` when it is at or beyond the end (the
    /// rope does not fail within the run) or when there is no delay.
    pub fn failure_time(&self, delay: Option<f64>) -> Option<f64> {
        let d = delay?;
        let k = ((d - self.t0) / self.dt).round();
        let tk = self.t0 + k * self.dt;
        let d = if (d - tk).abs() <= 1e-9 * self.dt { tk } else { d };
        (d < self.end()).then_some(d)
    }
}

/// Whether a run goes on after a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    Continue,
    Stop,
}

/// What a run keeps: the stepper reports each grid row, the tension that belongs to
/// it, and the second failure.
pub trait Observer {
    /// The state at grid time `t_k`, before the step from it (and at the end, k = n).
    /// [`Flow::Stop`] ends the run there.
    fn row(&mut self, k: usize, t: f64, mech: &Mech, extra: &[f64]) -> Result<Flow>;
    /// The remaining rope's tension at the coupled row just reported (from the rates there).
    fn tension(&mut self, tension: f64);
    /// The second failure at `t`: the holding state just before it (coupled or
    /// hanging), and its rope tension.
    fn failure(&mut self, t: f64, mech: &Mech, extra: &[f64], tension: f64);
}

/// A run in progress: where it is on its grid, its state, and when the remaining rope
/// fails. Cloning it branches the run (the delay sweep).
#[derive(Clone)]
pub struct Stepper<'s> {
    sys: &'s System,
    /// Where the run is (everything but the system it runs on).
    run: Suspended,
}

/// An observer that only notes the second failure (time and tension) and the last
/// rope tension reported: for stepping a run without records.
#[derive(Debug, Clone, Copy, Default)]
pub struct Watch {
    pub failure: Option<(f64, f64)>,
    pub tension: Option<f64>,
}

impl Observer for Watch {
    fn row(&mut self, _k: usize, _t: f64, _mech: &Mech, _extra: &[f64]) -> Result<Flow> {
        Ok(Flow::Continue)
    }
    fn tension(&mut self, tension: f64) {
        self.tension = Some(tension);
    }
    fn failure(&mut self, t: f64, _mech: &Mech, _extra: &[f64], tension: f64) {
        self.failure = Some((t, tension));
    }
}

/// A [`Stepper`] set aside between calls ([`Stepper::suspend`], [`Stepper::resume`]):
/// everything but the system it runs on.
#[derive(Clone)]
pub struct Suspended {
    grid: Grid,
    k: usize,
    mech: Mech,
    extra: ForceStates,
    failure: Option<f64>,
    /// Where the run ended: the end of the grid, or the row an observer stopped at.
    end: Option<f64>,
    /// Since when (grid time) the remaining rope's tension has exceeded its breaking load.
    above_since: Option<f64>,
}

impl<'s> Stepper<'s> {
    /// A run from `start` (validated by [`validate_run`]) on `grid`; the remaining rope
    /// fails at `delay` (see [`Grid::failure_time`]). Quaternions are normalised.
    pub fn new(sys: &'s System, start: &SimState, grid: Grid, delay: Option<f64>) -> Self {
        let mut mech = start.mech;
        match &mut mech {
            Mech::Coupled(x) => {
                quat_normalize(&mut x.as_mut_slice()[coupled::SHIP_QUAT..coupled::SHIP_QUAT + 4]);
                quat_normalize(&mut x.as_mut_slice()[coupled::LOAD_QUAT..coupled::LOAD_QUAT + 4]);
            }
            Mech::Free(x) | Mech::Hanging(x) => {
                quat_normalize(&mut x.as_mut_slice()[free::SHIP_QUAT..free::SHIP_QUAT + 4]);
                quat_normalize(&mut x.as_mut_slice()[free::LOAD_QUAT..free::LOAD_QUAT + 4]);
            }
        }
        let failure = if mech.holding() { grid.failure_time(delay) } else { None };
        Stepper {
            sys,
            run: Suspended {
                grid,
                k: 0,
                mech,
                extra: ForceStates::new(start.extra.clone()),
                failure,
                end: None,
                above_since: None,
            },
        }
    }

    /// The same run with the remaining rope failing at `delay` instead (a branch).
    pub fn branch(&self, delay: Option<f64>) -> Self {
        let mut b = self.clone();
        b.run.failure = if b.run.mech.holding() { self.run.grid.failure_time(delay) } else { None };
        b
    }

    /// Failure by tension at grid time `t`: whether the remaining rope's tension has
    /// exceeded its breaking load for its breaking duration (checked at grid rows only,
    /// so the failure time is known to one step).
    fn breaks(&mut self, t: f64, ws: &mut Workspace) -> Result<Option<f64>> {
        let rope = &self.sys.ropes[crate::model::REMAINING_ROPE];
        let Some(limit) = rope.breaking_load else { return Ok(None) };
        if !self.run.mech.holding() {
            return Ok(None);
        }
        let tension = holding_tension(self.sys, t, &self.run.mech, self.run.extra.values(), ws)?;
        if tension > limit {
            let since = *self.run.above_since.get_or_insert(t);
            if t - since >= rope.breaking_duration - 1e-9 * self.run.grid.dt {
                return Ok(Some(tension));
            }
        } else {
            self.run.above_since = None;
        }
        Ok(None)
    }

    /// Index of the next grid row.
    pub fn index(&self) -> usize {
        self.run.k
    }

    /// The run without its borrow of the system, to be resumed with [`Stepper::resume`]
    /// (a stepping API that keeps a run between calls).
    pub fn suspend(self) -> Suspended {
        self.run
    }

    /// A suspended run, on the system it ran on.
    pub fn resume(sys: &'s System, run: Suspended) -> Self {
        Stepper { sys, run }
    }

    /// The time the remaining rope fails within the run, if it does.
    pub fn failure_time(&self) -> Option<f64> {
        self.run.failure
    }

    /// Where the run ended (`None` while it runs).
    pub fn end_time(&self) -> Option<f64> {
        self.run.end
    }

    /// The state now: at the next row's time while running, at the end time after.
    pub fn state(&self) -> SimState {
        let time = self.run.end.unwrap_or(self.run.grid.time(self.run.k));
        SimState { time, mech: self.run.mech, extra: self.run.extra.values().to_vec() }
    }

    /// The second failure at `t` of the holding state `mech`: the rope's force (rigid:
    /// its constraint) is removed; `tension` if known, else from the state.
    fn release(
        &mut self,
        t: f64,
        mech: &Mech,
        tension: Option<f64>,
        ws: &mut Workspace,
        obs: &mut impl Observer,
    ) -> Result<FreeState> {
        let tension = match tension {
            Some(v) => v,
            None => holding_tension(self.sys, t, mech, self.run.extra.values(), ws)?,
        };
        obs.failure(t, mech, self.run.extra.values(), tension);
        self.run.failure = None;
        self.run.above_since = None;
        Ok(match mech {
            Mech::Coupled(x) => release_load(self.sys, x),
            Mech::Hanging(x) | Mech::Free(x) => *x,
        })
    }

    /// Reports the row at `t_k` and steps to `t_{k+1}` (split at the failure if it
    /// falls inside). At the last row it only reports; then the run has ended.
    pub fn step(&mut self, ws: &mut Workspace, obs: &mut impl Observer) -> Result<Flow> {
        if self.run.end.is_some() {
            return Ok(Flow::Stop);
        }
        let sys = self.sys;
        let k = self.run.k;
        let t = self.run.grid.time(k);
        let mech = self.run.mech;
        if let (true, Some(td)) = (mech.holding(), self.run.failure) {
            if td <= t {
                self.run.mech = Mech::Free(self.release(t, &mech, None, ws, obs)?);
            }
        }
        if let Some(tension) = self.breaks(t, ws)? {
            let mech = self.run.mech;
            self.run.mech = Mech::Free(self.release(t, &mech, Some(tension), ws, obs)?);
        }
        let flow = obs.row(k, t, &self.run.mech, self.run.extra.values())?;
        let last = k == self.run.grid.n_steps;
        if last && self.run.mech.holding() {
            obs.tension(holding_tension(sys, t, &self.run.mech, self.run.extra.values(), ws)?);
        }
        if flow == Flow::Stop || last {
            self.run.end = Some(t);
            return Ok(Flow::Stop);
        }
        let t_next = self.run.grid.time(k + 1);
        self.run.mech = match self.run.mech {
            Mech::Coupled(x) => match self.run.failure {
                Some(td) if td < t_next => {
                    let (xa, tension) = step_coupled(sys, t, &x, &mut self.run.extra, td - t, ws)?;
                    obs.tension(tension);
                    let xf = self.release(td, &Mech::Coupled(xa), None, ws, obs)?;
                    Mech::Free(step_free(sys, td, &xf, &mut self.run.extra, t_next - td, ws)?)
                }
                _ => {
                    let (xn, tension) = step_coupled(sys, t, &x, &mut self.run.extra, self.run.grid.dt, ws)?;
                    obs.tension(tension);
                    Mech::Coupled(xn)
                }
            },
            Mech::Hanging(x) => match self.run.failure {
                Some(td) if td < t_next => {
                    let (xa, tension) = step_hanging(sys, t, &x, &mut self.run.extra, td - t, ws)?;
                    obs.tension(tension);
                    let xf = self.release(td, &Mech::Hanging(xa), None, ws, obs)?;
                    Mech::Free(step_free(sys, td, &xf, &mut self.run.extra, t_next - td, ws)?)
                }
                _ => {
                    let (xn, tension) = step_hanging(sys, t, &x, &mut self.run.extra, self.run.grid.dt, ws)?;
                    obs.tension(tension);
                    Mech::Hanging(xn)
                }
            },
            Mech::Free(x) => Mech::Free(step_free(sys, t, &x, &mut self.run.extra, self.run.grid.dt, ws)?),
        };
        self.run.k += 1;
        Ok(Flow::Continue)
    }

    /// Steps until the run ends (the last row, or an observer's stop).
    /// Every [`crate::interrupt::CHECK_EVERY`] steps it looks for a stop request and ends
    /// with [`Error::Interrupted`] if there is one.
    pub fn finish(&mut self, ws: &mut Workspace, obs: &mut impl Observer) -> Result<()> {
        loop {
            if crate::interrupt::stop_requested() {
                return Err(Error::Interrupted { time: self.run.grid.time(self.run.k) });
            }
            for _ in 0..crate::interrupt::CHECK_EVERY {
                if self.step(ws, obs)? != Flow::Continue {
                    return Ok(());
                }
            }
        }
    }
}

/// Runs one simulation from `start` over `spec.duration`.
pub fn run(sys: &System, start: &SimState, spec: &RunSpec) -> Result<RunOutput> {
    run_with(sys, start, spec, &RunEnd::default())
}

/// [`run`], ending at the capsize angle and (optionally) keeping what was computed when
/// a step cannot be taken ([`RunEnd`]). A stop request and a bad input stay errors.
pub fn run_with(sys: &System, start: &SimState, spec: &RunSpec, end: &RunEnd) -> Result<RunOutput> {
    let n_steps = validate_run(sys, start, spec, true)?;
    if let Some(a) = end.capsize_angle {
        check_capsize_angle(a)?;
    }
    let grid = Grid { t0: start.time, dt: spec.dt, n_steps };
    let mut recorder = Recorder::new(sys, grid, spec.output_every, spec.record_states)?;
    recorder.capsize_angle = end.capsize_angle;
    let mut stepper = Stepper::new(sys, start, grid, spec.delay);
    let ended_early = match stepper.finish(&mut Workspace::new(sys), &mut recorder) {
        Ok(()) => None,
        Err(e @ (Error::Interrupted { .. } | Error::InvalidInput { .. })) => return Err(e),
        Err(e) if end.keep_on_error => Some(e.to_string()),
        Err(e) => return Err(e),
    };
    Ok(RunOutput {
        records: recorder.records,
        at_failure: recorder.at_failure,
        final_state: stepper.state(),
        capsize_time: recorder.capsize_time,
        ended_early,
    })
}

/// Many runs in one call, in parallel over rayon's threads. Each result is what
/// [`run`] gives for that spec alone, whatever the number of threads.
pub fn run_many(sys: &System, starts: &[SimState], specs: &[RunSpec]) -> Result<Vec<Result<RunOutput>>> {
    if starts.len() != specs.len() {
        return Err(Error::invalid("run_many", format!("got {} starts for {} specs", starts.len(), specs.len())));
    }
    Ok(starts.par_iter().zip(specs.par_iter()).map(|(s, p)| run(sys, s, p)).collect())
}
