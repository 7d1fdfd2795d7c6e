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
//! - `capsized`: `|roll|` reached the capsize angle. The outcome is final at the first
//!   row that reaches it: later rows change neither `roll_max` nor its time, so a run
//!   that goes on after a capsize (no early stop) reports what an early-stopped one does.
//!
//! Early stopping (optional, after the second failure): [`crate::early_stop`].

use crate::early_stop::{certificate, certificate_with, Barrier, BarrierCache, Certificate};
use crate::error::{Error, Result};
use crate::integrator::Workspace;
use crate::model::System;
use crate::state::{roll_of, Mech, SimState};
use crate::stepper::{Flow, Grid, Observer, RunSpec, Stepper};
use crate::validate::{validate_delay, validate_delay_after_first, validate_run};
use rayon::prelude::*;

#[derive(Debug, Clone, Copy)]
pub struct SweepSpec {
    /// Time of the first failure for a start on both ropes ([`RunSpec::first_failure`]).
    pub first_failure: Option<f64>,
    pub duration: f64,
    pub dt: f64,
    /// +1 or -1: the roll direction away from the load.
    pub side: f64,
    pub capsize_angle: f64,
    /// Stop a run early when its energy proves the outcome final (module docs).
    pub early_stop: bool,
}

impl SweepSpec {
    pub(crate) fn validate(&self) -> Result<()> {
        if !(self.side == 1.0 || self.side == -1.0) {
            return Err(Error::invalid("side", "must be +1 or -1"));
        }
        crate::state::check_capsize_angle(self.capsize_angle)
    }
}

/// The outcome of one run of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// The delay asked for [s].
    pub delay: f64,
    /// Whether the remaining rope failed within the run (false: the delay is at or
    /// beyond its end).
    pub failed: bool,
    pub roll_max: f64,
    pub time_of_roll_max: f64,
    /// Roll at the second failure (NaN when it did not fail).
    pub roll_at_delay: f64,
    /// The remaining rope's tension just before the second failure (NaN when it did not fail).
    pub tension_at_delay: f64,
    /// When the remaining rope failed (at the delay, or by tension), NaN when it did not.
    pub failure_time: f64,
    pub capsized: bool,
    pub peak_tension: f64,
    /// Time the run ended (the duration's end, or an early stop).
    pub end_time: f64,
}

/// A column of outcomes ([`Outcome::columns`]): numbers or flags, one a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    Number(Vec<f64>),
    Flag(Vec<bool>),
}

impl Outcome {
    /// The names of [`Outcome::columns`], in their order: the one list of the outcome's
    /// fields (the binding gives it to Python, whose results files keep this order).
    pub const COLUMNS: [&'static str; 10] = [
        "delay",
        "failed",
        "roll_max",
        "time_of_roll_max",
        "roll_at_delay",
        "tension_at_delay",
        "capsized",
        "peak_tension",
        "end_time",
        "failure_time",
    ];

    /// The outcomes of runs as named columns, one a field, named and ordered as
    /// [`Outcome::COLUMNS`] (the binding's named arrays).
    pub fn columns(outcomes: &[Outcome]) -> Vec<(&'static str, Column)> {
        let number = |f: fn(&Outcome) -> f64| Column::Number(outcomes.iter().map(f).collect());
        let flag = |f: fn(&Outcome) -> bool| Column::Flag(outcomes.iter().map(f).collect());
        let values = [
            number(|o| o.delay),
            flag(|o| o.failed),
            number(|o| o.roll_max),
            number(|o| o.time_of_roll_max),
            number(|o| o.roll_at_delay),
            number(|o| o.tension_at_delay),
            flag(|o| o.capsized),
            number(|o| o.peak_tension),
            number(|o| o.end_time),
            number(|o| o.failure_time),
        ];
        Self::COLUMNS.into_iter().zip(values).collect()
    }
}

/// The running outcome of a run: an [`Observer`] of the stepper.
#[derive(Debug, Clone, Copy)]
struct Tracker<'c> {
    spec: SweepSpec,
    /// The early stop's bound, and the end of the run.
    stop: Option<(&'c Certificate<'c>, f64)>,
    roll_max: f64,
    time_of_roll_max: f64,
    capsized: bool,
    peak_tension: f64,
    failed: bool,
    roll_at_delay: f64,
    tension_at_delay: f64,
    failure_time: f64,
    /// Free-phase rows so far.
    n_rows: usize,
}

impl<'c> Tracker<'c> {
    fn new(spec: SweepSpec, stop: Option<(&'c Certificate<'c>, f64)>) -> Self {
        Tracker {
            spec,
            stop,
            roll_max: f64::NEG_INFINITY,
            time_of_roll_max: f64::NAN,
            capsized: false,
            peak_tension: f64::NEG_INFINITY,
            failed: false,
            roll_at_delay: f64::NAN,
            tension_at_delay: f64::NAN,
            failure_time: f64::NAN,
            n_rows: 0,
        }
    }

    fn any_row(&mut self, t: f64, roll: f64) {
        // the outcome is final at the capsize: beyond it the angle means nothing (upside
        // down, the roll even wraps), and an early-stopped run ends there
        if self.capsized {
            return;
        }
        let r = self.spec.side * roll;
        if crate::state::capsized(roll, self.spec.capsize_angle) {
            self.capsized = true;
        }
        if r > self.roll_max {
            self.roll_max = r;
            self.time_of_roll_max = t;
        }
    }

    /// Free-phase row: also decides whether the run may stop.
    fn free_row(&mut self, t: f64, roll: f64, x: &crate::dynamics::FreeState, extra: &[f64]) -> bool {
        self.any_row(t, roll);
        self.n_rows += 1;
        let Some((cert, t_end)) = self.stop else { return false };
        if self.capsized {
            return true;
        }
        self.n_rows.is_multiple_of(cert.every) && cert.proves(t, x, extra, self.spec.side * roll, self.roll_max, t_end)
    }

    fn outcome(&self, delay: f64, end_time: f64) -> Outcome {
        Outcome {
            delay,
            failed: self.failed,
            roll_max: self.roll_max.min(self.spec.capsize_angle),
            time_of_roll_max: self.time_of_roll_max,
            roll_at_delay: self.roll_at_delay,
            tension_at_delay: self.tension_at_delay,
            failure_time: self.failure_time,
            capsized: self.capsized,
            peak_tension: self.peak_tension.max(0.0),
            end_time,
        }
    }
}

impl Observer for Tracker<'_> {
    fn row(&mut self, _k: usize, t: f64, mech: &Mech, extra: &[f64]) -> Result<Flow> {
        Ok(match mech {
            Mech::Coupled(_) | Mech::Hanging(_) | Mech::Tandem(_) => {
                self.any_row(t, roll_of(mech));
                Flow::Continue
            }
            Mech::Free(x) if self.free_row(t, roll_of(mech), x, extra) => Flow::Stop,
            Mech::Free(_) => Flow::Continue,
        })
    }

    fn tension(&mut self, tension: f64) {
        self.peak_tension = self.peak_tension.max(tension);
    }

    fn failure(&mut self, t: f64, mech: &Mech, _extra: &[f64], tension: f64) {
        self.failed = true;
        self.peak_tension = self.peak_tension.max(tension);
        self.roll_at_delay = roll_of(mech);
        self.tension_at_delay = tension;
        self.failure_time = t;
    }
}

/// A branch of the sweep: the delays it answers, its stepper and its outcome so far.
struct Branch<'s> {
    indices: Vec<usize>,
    stepper: Stepper<'s>,
    tracker: Tracker<'s>,
}

/// Sweeps the delay time from one coupled start state (`start`, at rest or not).
pub fn sweep_delays(sys: &System, start: &SimState, delays: &[f64], spec: &SweepSpec) -> Result<Vec<Outcome>> {
    let cert = certificate(sys, spec)?;
    sweep_delays_with(sys, start, delays, spec, cert.as_ref())
}

/// [`sweep_delays`] with the early stop's barrier of `sys`'s ship built before (by
/// [`Barrier::new`] for this side, capsize angle and dt): the same outcomes, bit for bit,
/// without solving for the floor again (a sweep in chunks). `barrier` is used only when
/// `spec` asks for the early stop.
pub fn sweep_delays_with_barrier(
    sys: &System,
    start: &SimState,
    delays: &[f64],
    spec: &SweepSpec,
    barrier: &std::sync::Arc<Barrier>,
) -> Result<Vec<Outcome>> {
    if spec.early_stop && !barrier.fits(spec) {
        spec.validate()?;
        return Err(Error::invalid("barrier", "was built for another side, capsize angle or dt"));
    }
    let cert = certificate_with(sys, spec, Some(barrier))?;
    sweep_delays_with(sys, start, delays, spec, cert.as_ref())
}

/// [`sweep_delays`] with the early stop's barrier kept in `kept` for `spec`'s side,
/// capsize angle and dt, built and kept there when there is none yet (after the sweep
/// succeeded): a sweep in chunks solves for the floor once. The same outcomes, bit for bit.
pub fn sweep_delays_kept(
    sys: &System,
    start: &SimState,
    delays: &[f64],
    spec: &SweepSpec,
    kept: &BarrierCache,
) -> Result<Vec<Outcome>> {
    if !spec.early_stop {
        return sweep_delays(sys, start, delays, spec);
    }
    let barrier = match kept.get(spec) {
        Some(b) => b,
        None => std::sync::Arc::new(Barrier::new(sys, spec.side, spec.capsize_angle, spec.dt)?),
    };
    let out = sweep_delays_with_barrier(sys, start, delays, spec, &barrier)?;
    kept.keep(&barrier);
    Ok(out)
}

/// [`sweep_delays`] with the certificate of a system whose ship is `sys`'s.
pub(crate) fn sweep_delays_with<'s>(
    sys: &'s System,
    start: &SimState,
    delays: &[f64],
    spec: &SweepSpec,
    cert: Option<&'s Certificate<'s>>,
) -> Result<Vec<Outcome>> {
    if !start.mech.holding() {
        return Err(Error::invalid("initial", "must be a coupled (or hanging) state for a delay sweep"));
    }
    spec.validate()?;
    if delays.is_empty() {
        return Ok(Vec::new());
    }
    // The run is checked once (with the first delay); every delay by the same rule.
    let run = RunSpec {
        first_failure: spec.first_failure,
        delay: Some(delays[0]),
        duration: spec.duration,
        dt: spec.dt,
        output_every: 1,
        record_states: false,
    };
    let n_steps = validate_run(sys, start, &run, true).map_err(|e| name_delay(e, 0))?;
    for (i, &d) in delays.iter().enumerate() {
        validate_delay(start, d, spec.dt).map_err(|e| name_delay(e, i))?;
        validate_delay_after_first(start, spec.first_failure, d, spec.dt).map_err(|e| name_delay(e, i))?;
    }
    let grid = Grid { t0: start.time, dt: spec.dt, n_steps };
    // In time order of their failures; delays beyond the run last.
    let failure = |i: usize| grid.failure_time(Some(delays[i]));
    let mut order: Vec<usize> = (0..delays.len()).collect();
    order.sort_by(|&a, &b| failure(a).unwrap_or(f64::INFINITY).total_cmp(&failure(b).unwrap_or(f64::INFINITY)));
    let n_within = order.iter().take_while(|&&i| failure(i).is_some()).count();
    // the trunk: the two-rope phase to the first failure (if the start is on both ropes),
    // then the coupled phase; every branch fails the remaining rope off it
    let mut trunk = Stepper::with_failures(sys, start, grid, spec.first_failure, None);
    let mut tracker = Tracker::new(*spec, cert.map(|c| (c, grid.end())));
    let mut ws = Workspace::new(sys);
    let mut out = vec![None; delays.len()];
    // Branches wait in a batch of at most BRANCH_BATCH and run in parallel when it is full:
    // memory stays bounded however many delays (each branch holds its force-model states).
    let mut batch: Vec<Branch> = Vec::with_capacity(BRANCH_BATCH.min(n_within + 1));
    let mut next = 0;
    while next < n_within {
        // Branch every delay that fails before the next grid row, then step the trunk.
        let t_next = grid.time(trunk.index() + 1);
        while next < n_within && failure(order[next]).is_some_and(|td| td < t_next) {
            let i = order[next];
            match batch.last_mut() {
                // the same failure time: the same run
                Some(b) if b.stepper.failure_time() == failure(i) && b.stepper.index() == trunk.index() => {
                    b.indices.push(i)
                }
                _ => batch.push(Branch { indices: vec![i], stepper: trunk.branch(Some(delays[i])), tracker }),
            }
            next += 1;
            if batch.len() == BRANCH_BATCH {
                finish_branches(sys, std::mem::take(&mut batch), delays, grid, &mut out)?;
            }
        }
        if next < n_within {
            trunk.step(&mut ws, &mut tracker)?;
            if trunk.index().is_multiple_of(crate::interrupt::CHECK_EVERY) && crate::interrupt::stop_requested() {
                return Err(Error::Interrupted { time: grid.time(trunk.index()) });
            }
        }
    }
    if n_within < order.len() {
        batch.push(Branch { indices: order[n_within..].to_vec(), stepper: trunk, tracker });
    }
    finish_branches(sys, batch, delays, grid, &mut out)?;
    out.into_iter()
        .enumerate()
        .map(|(i, o)| o.ok_or_else(|| Error::Numerical(format!("internal: delay {i} was not branched"))))
        .collect()
}

/// How many branches of a sweep wait before they run (in parallel).
const BRANCH_BATCH: usize = 512;

/// A delay's error names it by its index in the sweep.
fn name_delay(e: Error, i: usize) -> Error {
    match e {
        Error::InvalidInput { name, reason } if name == "delay" => {
            Error::InvalidInput { name: format!("delays[{i}]"), reason }
        }
        other => other,
    }
}

/// Runs a batch of branches to their ends in parallel and writes their outcomes.
fn finish_branches(
    sys: &System,
    batch: Vec<Branch>,
    delays: &[f64],
    grid: Grid,
    out: &mut [Option<Outcome>],
) -> Result<()> {
    let finished: Vec<Result<Branch>> = batch
        .into_par_iter()
        .map_init(
            || Workspace::new(sys),
            |ws, mut b| {
                b.stepper.finish(ws, &mut b.tracker)?;
                Ok(b)
            },
        )
        .collect();
    for b in finished {
        let b = b?;
        let end = b.stepper.end_time().unwrap_or(grid.end());
        for &i in &b.indices {
            out[i] = Some(b.tracker.outcome(delays[i], end));
        }
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::forces::{RollDamping, ShipForce};
    use crate::state::initial_extra;
    use crate::statics::{static_state, Support};
    use std::sync::Arc;

    pub(crate) fn damped() -> System {
        let damping: Arc<dyn ShipForce> = Arc::new(RollDamping::new(6e8, 2e9).unwrap());
        crate::test_case::dissertation_system_with(9.81, true, vec![damping])
    }

    pub(crate) fn start(sys: &System) -> SimState {
        let mech = Mech::Coupled(static_state(sys, Support::BothRopes).unwrap().0);
        SimState { time: 0.0, mech, extra: initial_extra(sys, 0.0, &mech) }
    }

    /// A sweep with its barrier kept gives the bits of one that builds its own, keeps the
    /// barrier for a later sweep of the same side, capsize angle and dt, and none for another.
    #[test]
    fn a_kept_barrier_gives_the_same_outcomes_and_is_kept_for_its_spec_only() {
        let sys = damped();
        let s = start(&sys);
        let spec = SweepSpec {
            first_failure: None,
            duration: 12.0,
            dt: 0.02,
            side: 1.0,
            capsize_angle: 1.5,
            early_stop: true,
        };
        let kept = BarrierCache::default();
        let delays = [0.4, 2.0];
        let fresh = sweep_delays(&sys, &s, &delays, &spec).unwrap();
        assert!(kept.get(&spec).is_none());
        let first = sweep_delays_kept(&sys, &s, &delays, &spec, &kept).unwrap();
        let barrier = kept.get(&spec).expect("kept after the sweep");
        let again = sweep_delays_kept(&sys, &s, &delays, &spec, &kept).unwrap();
        assert!(Arc::ptr_eq(&barrier, &kept.get(&spec).unwrap()), "the same barrier, not a second one");
        assert_eq!(fresh, first);
        assert_eq!(fresh, again);
        assert!(fresh.iter().all(|o| o.end_time < spec.duration), "the early stop ends the damped runs");
        assert!(kept.get(&SweepSpec { side: -1.0, ..spec }).is_none());
        assert!(kept.get(&SweepSpec { dt: 0.01, ..spec }).is_none());
    }

    /// The named columns hold every field of every outcome, named and ordered as `COLUMNS`.
    #[test]
    fn the_outcome_columns_are_the_fields_in_order() {
        let sys = damped();
        let s = start(&sys);
        let spec = SweepSpec {
            first_failure: None,
            duration: 3.0,
            dt: 0.02,
            side: -1.0,
            capsize_angle: 1.5,
            early_stop: false,
        };
        let out = sweep_delays(&sys, &s, &[1.0, 5.0], &spec).unwrap();
        let cols = Outcome::columns(&out);
        let names: Vec<&str> = cols.iter().map(|c| c.0).collect();
        assert_eq!(names, Outcome::COLUMNS);
        let number = |name: &str| match &cols.iter().find(|c| c.0 == name).unwrap().1 {
            Column::Number(v) => v.clone(),
            Column::Flag(_) => panic!("{name} is a flag"),
        };
        assert_eq!(number("delay"), [1.0, 5.0]);
        assert_eq!(number("roll_max"), out.iter().map(|o| o.roll_max).collect::<Vec<_>>());
        assert_eq!(cols[1].1, Column::Flag(vec![true, false]), "the second delay lies beyond the run");
        assert_eq!(number("end_time"), [3.0, 3.0]);
        assert_eq!(number("failure_time")[0], out[0].failure_time);
        assert!(number("failure_time")[1].is_nan(), "the second delay's rope did not fail");
    }
}
