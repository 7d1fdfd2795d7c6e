//! The checks of a run before it starts: the start state (finite, unit quaternions,
//! the force models' own states), the delay, the duration and the number of steps, and
//! the time step against the fastest mode at the start (the eigenvalues of the
//! linearised rates by a bounded Schur iteration, and with elastic ropes the remaining
//! rope's axial mode).

use crate::dynamics::{coupled, coupled_rates, free, free_rates, hanging_rates_at, q4, At};
use crate::error::{Error, Result};
use crate::model::System;
use crate::rotations::quat_to_matrix;
use crate::state::{Mech, SimState};
use crate::stepper::RunSpec;
use nalgebra::SVector;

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
        Mech::Free(x) | Mech::Hanging(x) | Mech::Tandem(x) => {
            (x.as_slice(), [(free::SHIP_QUAT, "ship"), (free::LOAD_QUAT, "load")])
        }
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
    if start.extra.len() != sys.n_extra() {
        return Err(Error::invalid(
            "initial",
            format!("has {} force-model states but the system needs {}", start.extra.len(), sys.n_extra()),
        ));
    }
    if let Some(i) = start.extra.iter().position(|x| !x.is_finite()) {
        return Err(Error::invalid("initial", format!("has a non-finite force-model state at index {i}")));
    }
    for (f, slots) in sys.forces().iter().zip(sys.slots()) {
        f.check_states(&start.extra[slots.states.clone()]).map_err(|reason| {
            Error::invalid("initial", format!("has force-model states that {} cannot take: {reason}", f.name()))
        })?;
    }
    Ok(())
}

/// Checks the time of the first failure for a run from `start`: finite, >= 0, given for
/// a start on both ropes and not before it, and not after a start on the remaining rope
/// (or free), whose first rope has already failed.
pub fn validate_first_failure(start: &SimState, first: Option<f64>, dt: f64) -> Result<()> {
    let Some(t1) = first else {
        if start.mech.on_both() {
            return Err(Error::invalid(
                "first_failure",
                "is needed for a start on both ropes (a tandem state): give the time the first rope fails",
            ));
        }
        return Ok(());
    };
    if !t1.is_finite() || t1 < 0.0 {
        return Err(Error::invalid("first_failure", format!("must be finite and >= 0 [s], got {t1:e}")));
    }
    if start.mech.on_both() && t1 < start.time - 1e-9 * dt {
        return Err(Error::invalid(
            "first_failure",
            format!("= {t1} s lies before the start on both ropes at t = {} s: give a time at or after it", start.time),
        ));
    }
    if !start.mech.on_both() && t1 > start.time + 1e-9 * dt {
        return Err(Error::invalid(
            "first_failure",
            format!(
                "= {t1} s lies after the start state at t = {} s, whose first rope has already failed: start from                  a state on both ropes (the static start, or a result's state before its first failure), or give                  first_failure at or before the start",
                start.time
            ),
        ));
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
        Mech::Coupled(_) | Mech::Hanging(_) | Mech::Tandem(_) if d < start.time - 1e-9 * dt => {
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

/// A start on both ropes: the second failure (at `d`) not before the first.
pub fn validate_delay_after_first(start: &SimState, first: Option<f64>, d: f64, dt: f64) -> Result<()> {
    match first {
        Some(t1) if start.mech.on_both() && d < t1 - 1e-9 * dt => Err(Error::invalid(
            "delay",
            format!("puts the second failure at t = {d} s, before the first at first_failure = {t1} s: delay >= 0"),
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
    validate_first_failure(start, spec.first_failure, spec.dt)?;
    if let Some(d) = spec.delay {
        validate_delay(start, d, spec.dt)?;
        validate_delay_after_first(start, spec.first_failure, d, spec.dt)?;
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
    for f in sys.forces() {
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
    let mut scratch = vec![0.0; sys.n_extra()];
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
        Mech::Tandem(x) => rates_jacobian(&x, |y| {
            let mut s = scratch.clone();
            crate::tandem::tandem_rates_at(sys, t, y, e, &mut s, &mut At::Instant).map(|r| r.0)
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
    Ok(sys.forces().iter().map(|f| f.fastest_rate()).fold(body, f64::max))
}

/// The remaining rope's axial mode in a state of two free bodies (hanging or free):
/// its angular frequency `omega = sqrt(k_eff / m_eff)` [rad/s]
/// ([`crate::rope::axial_frequency`]) and RK4's step limit from it,
/// `MAX_DT_TIMES_RATE / omega` [s]; `(0, inf)` for rigid ropes and coupled states.
pub fn axial_mode(sys: &System, mech: &Mech) -> (f64, f64) {
    let (Mech::Hanging(x) | Mech::Free(x) | Mech::Tandem(x)) = mech else { return (0.0, f64::INFINITY) };
    let r_es = quat_to_matrix(&q4(x, free::SHIP_QUAT));
    let r_el = quat_to_matrix(&q4(x, free::LOAD_QUAT));
    let mut omega = crate::rope::axial_frequency(sys, crate::model::REMAINING_ROPE, &r_es, &r_el);
    if mech.on_both() {
        // both ropes in parallel: their stiffnesses add against (about) the same masses
        let first = crate::rope::axial_frequency(sys, crate::model::FIRST_ROPE, &r_es, &r_el);
        omega = (omega * omega + first * first).sqrt();
    }
    (omega, if omega > 0.0 { MAX_DT_TIMES_RATE / omega } else { f64::INFINITY })
}

fn check_time_step(sys: &System, start: &SimState, dt: f64) -> Result<()> {
    if sys.elastic() && start.mech.holding() {
        // the rope's axial mode, also when the rope starts slack (the linearisation misses it)
        let (omega, limit) = axial_mode(sys, &start.mech);
        if dt * omega > MAX_DT_TIMES_RATE {
            return Err(Error::invalid(
                "dt",
                format!(
                    "= {dt} s is too large for the remaining rope's axial mode: omega = sqrt(k_eff / m_eff) = \
                     {omega:.4} rad/s (period {:.4e} s); RK4 needs dt <= {:.4e} s (dt omega <= \
                     {MAX_DT_TIMES_RATE}); reduce dt, or soften the rope (ea, falls) or the tip",
                    2.0 * std::f64::consts::PI / omega,
                    limit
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
