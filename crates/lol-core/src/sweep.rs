//! Delay sweeps: the coupled phase before the second failure is the same for every
//! delay, so it is integrated once and each run branches off it at its delay
//! (`docs/conventions.md`, "Time"). The branches run in parallel. Every branch does
//! exactly the arithmetic of [`crate::stepper::run`] for that delay, so its outcome is
//! the same, bit for bit, whatever the number of threads.
//!
//! Outcome of a run (roll sign: `side`, +1 when heeling to starboard is away from
//! the load, i.e. cranes to port):
//! - `roll_max`: the largest `side * roll` over the output times, clipped at the
//!   capsize angle (beyond it the ship has capsized and the angle means nothing);
//! - `capsized`: `|roll|` reached the capsize angle.
//!
//! Early stopping (optional), after the second failure: a run stops when it has
//! capsized, or when `decayed_peaks` successive local maxima of `side * roll` after
//! the running maximum each stay below it by more than `fraction` of the range
//! (running maximum minus the lowest `side * roll` since the failure). Damped roll
//! decays; this rule is a heuristic, tested to leave `roll_max` unchanged.

use crate::dynamics::{coupled, release_load, CoupledState};
use crate::error::{Error, Result};
use crate::model::System;
use crate::rotations::roll_of_quat;
use crate::stepper::{step_coupled, step_free, validate_run, Mech, RunSpec, SimState, Workspace};
use rayon::prelude::*;

#[derive(Debug, Clone, Copy)]
pub struct EarlyStop {
    pub fraction: f64,
    pub decayed_peaks: usize,
}

#[derive(Debug, Clone, Copy)]
pub struct SweepSpec {
    pub duration: f64,
    pub dt: f64,
    /// +1 or -1: the roll direction away from the load.
    pub side: f64,
    pub capsize_angle: f64,
    pub early_stop: Option<EarlyStop>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    pub delay: f64,
    pub roll_max: f64,
    pub time_of_roll_max: f64,
    pub roll_at_delay: f64,
    pub capsized: bool,
    pub peak_tension: f64,
    /// Time the run ended (the duration's end, or an early stop).
    pub end_time: f64,
}

/// Running outcome over output times.
#[derive(Debug, Clone, Copy)]
struct Tracker {
    roll_max: f64,
    time_of_roll_max: f64,
    capsized: bool,
    peak_tension: f64,
    // for early stopping, after the failure
    low_since_failure: f64,
    prev: [f64; 2],
    n_rows: usize,
    decayed: usize,
}

impl Tracker {
    fn new() -> Self {
        Tracker {
            roll_max: f64::NEG_INFINITY,
            time_of_roll_max: f64::NAN,
            capsized: false,
            peak_tension: f64::NEG_INFINITY,
            low_since_failure: f64::INFINITY,
            prev: [f64::NAN; 2],
            n_rows: 0,
            decayed: 0,
        }
    }

    fn row(&mut self, t: f64, roll: f64, tension: f64, spec: &SweepSpec) {
        let r = spec.side * roll;
        if roll.abs() >= spec.capsize_angle {
            self.capsized = true;
        }
        if r > self.roll_max {
            self.roll_max = r;
            self.time_of_roll_max = t;
        }
        self.peak_tension = self.peak_tension.max(tension);
        self.prev = [self.prev[1], r];
    }

    /// Free-phase row: also decides whether the run may stop.
    fn free_row(&mut self, t: f64, roll: f64, spec: &SweepSpec) -> bool {
        let before = self.prev[1];
        let earlier = self.prev[0];
        self.row(t, roll, 0.0, spec);
        self.n_rows += 1;
        let r = spec.side * roll;
        self.low_since_failure = self.low_since_failure.min(r);
        let Some(stop) = spec.early_stop else { return false };
        if self.capsized {
            return true;
        }
        // `before` was a local maximum of side * roll
        if self.n_rows >= 3 && before >= earlier && before > r {
            let range = self.roll_max - self.low_since_failure;
            if before < self.roll_max - stop.fraction * range {
                self.decayed += 1;
            } else {
                self.decayed = 0;
            }
        }
        self.decayed >= stop.decayed_peaks
    }
}

fn roll_of(mech: &Mech) -> f64 {
    match mech {
        Mech::Coupled(x) => roll_of_quat(&x.as_slice()[coupled::SHIP_QUAT..coupled::SHIP_QUAT + 4]),
        Mech::Free(x) => {
            roll_of_quat(&x.as_slice()[crate::dynamics::free::SHIP_QUAT..crate::dynamics::free::SHIP_QUAT + 4])
        }
    }
}

/// A branch: the free state at a grid time, its force-model states, and the
/// coupled phase's outcome so far.
struct Branch {
    index: usize,
    delay: f64,
    k: usize,
    x: crate::dynamics::FreeState,
    e: Vec<f64>,
    tracker: Tracker,
    roll_at_delay: f64,
}

/// Sweeps the delay time from one coupled start state (`start`, at rest or not).
pub fn sweep_delays(sys: &System, start: &SimState, delays: &[f64], spec: &SweepSpec) -> Result<Vec<Outcome>> {
    let Mech::Coupled(x0) = start.mech else {
        return Err(Error::invalid("initial", "must be a coupled state for a delay sweep"));
    };
    if !(spec.side == 1.0 || spec.side == -1.0) {
        return Err(Error::invalid("side", "must be +1 or -1"));
    }
    if !(spec.capsize_angle > 0.0 && spec.capsize_angle <= std::f64::consts::PI) {
        return Err(Error::invalid("capsize_angle", "must lie in (0, pi]"));
    }
    if let Some(s) = spec.early_stop {
        if !(s.fraction > 0.0 && s.fraction < 1.0) || s.decayed_peaks == 0 {
            return Err(Error::invalid("early_stop", "needs a fraction in (0, 1) and at least one peak"));
        }
    }
    let t0 = start.time;
    let dt = spec.dt;
    if delays.is_empty() {
        return Ok(Vec::new());
    }
    let mut n_steps = 0;
    for (i, &d) in delays.iter().enumerate() {
        let run = RunSpec { delay: Some(d), duration: spec.duration, dt, output_every: 1, record_states: false };
        n_steps = validate_run(sys, start, &run, i == 0)?;
    }
    // The delays snapped to the grid as `run` snaps them, in time order.
    let snap = |d: f64| {
        let k = ((d - t0) / dt).round();
        let tk = t0 + k * dt;
        if (d - tk).abs() <= 1e-9 * dt {
            tk
        } else {
            d
        }
    };
    let mut order: Vec<usize> = (0..delays.len()).collect();
    order.sort_by(|&a, &b| snap(delays[a]).total_cmp(&snap(delays[b])));
    let mut branches = Vec::with_capacity(delays.len());
    let mut ws = Workspace::new(sys);
    let mut x: CoupledState = x0;
    let mut e = start.extra.clone();
    let mut e_next = e.clone();
    let mut tracker = Tracker::new();
    let mut next = 0;
    for k in 0..=n_steps {
        if next == order.len() {
            break;
        }
        let t = t0 + k as f64 * dt;
        let t_next = t0 + (k + 1) as f64 * dt;
        // Failures at this grid time: the row at t is already free (as in `run`).
        while next < order.len() && snap(delays[order[next]]) <= t {
            let i = order[next];
            let roll = roll_of(&Mech::Coupled(x));
            branches.push(Branch {
                index: i,
                delay: delays[i],
                k,
                x: release_load(sys, &x),
                e: e.clone(),
                tracker,
                roll_at_delay: roll,
            });
            next += 1;
        }
        if next == order.len() || k == n_steps {
            break;
        }
        // The row at t belongs to the coupled phase for every later delay.
        e_next.copy_from_slice(&e);
        let (xn, tension) = step_coupled(sys, t, &x, &mut e_next, dt, &mut ws)?;
        tracker.row(t, roll_of(&Mech::Coupled(x)), tension, spec);
        // Failures inside (t, t_next): split the step as `run` does.
        while next < order.len() && snap(delays[order[next]]) < t_next {
            let i = order[next];
            let td = snap(delays[i]);
            let mut eb = e.clone();
            let (xa, _) = step_coupled(sys, t, &x, &mut eb, td - t, &mut ws)?;
            let roll = roll_of(&Mech::Coupled(xa));
            let xf = release_load(sys, &xa);
            let xf = step_free(sys, td, &xf, &mut eb, t_next - td, &mut ws)?;
            branches.push(Branch { index: i, delay: delays[i], k: k + 1, x: xf, e: eb, tracker, roll_at_delay: roll });
            next += 1;
        }
        x = xn;
        std::mem::swap(&mut e, &mut e_next);
    }
    let results: Vec<Result<(usize, Outcome)>> =
        branches.into_par_iter().map(|b| free_branch(sys, b, t0, n_steps, spec).map(|o| (o.0, o.1))).collect();
    let mut out = vec![None; delays.len()];
    for r in results {
        let (i, o) = r?;
        out[i] = Some(o);
    }
    Ok(out.into_iter().map(|o| o.expect("every delay branched")).collect())
}

fn free_branch(sys: &System, b: Branch, t0: f64, n_steps: usize, spec: &SweepSpec) -> Result<(usize, Outcome)> {
    let mut ws = Workspace::new(sys);
    let (mut x, mut e, mut tracker) = (b.x, b.e, b.tracker);
    let dt = spec.dt;
    let mut end = t0 + n_steps as f64 * dt;
    for k in b.k..=n_steps {
        let t = t0 + k as f64 * dt;
        if tracker.free_row(t, roll_of(&Mech::Free(x)), spec) {
            end = t;
            break;
        }
        if k == n_steps {
            break;
        }
        x = step_free(sys, t, &x, &mut e, dt, &mut ws)?;
    }
    let roll_max = tracker.roll_max.min(spec.capsize_angle);
    Ok((
        b.index,
        Outcome {
            delay: b.delay,
            roll_max,
            time_of_roll_max: tracker.time_of_roll_max,
            roll_at_delay: b.roll_at_delay,
            capsized: tracker.capsized,
            peak_tension: tracker.peak_tension.max(0.0),
            end_time: end,
        },
    ))
}
