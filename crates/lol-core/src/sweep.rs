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
use crate::state::{initial_extra, roll_of, Mech, SimState};
use crate::statics::start_mech;
use crate::stepper::{Flow, Grid, Observer, RunSpec, Stepper};
use crate::validate::{validate_delay, validate_delay_after_first, validate_run};
use nalgebra::Vector3;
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
fn sweep_delays_with<'s>(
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

/// One sampled lifting configuration: crane tips in ship axes from the ship COG
/// ([first to fail, remaining]), suspended length, the time of the first failure and
/// the delay of the second after it.
#[derive(Debug, Clone, Copy)]
pub struct Configuration {
    pub crane_tips: [Vector3<f64>; 2],
    pub hook_length: f64,
    /// When the first rope fails [s]: 0 at the start (the start on the remaining rope,
    /// as in every run without a two-rope phase); later, the load rides on both ropes
    /// until then (the two-rope phase, [`crate::tandem`]).
    pub first_failure: f64,
    /// Time from the first failure to the second [s].
    pub delay: f64,
}

/// Outcomes of one run per configuration, each from its own static start (both ropes
/// vertical, ship in equilibrium), in parallel. Each equals [`sweep_delays`] of that
/// configuration's system with its one delay. The force models are shared, not copied.
///
/// `barrier`: the early stop's barrier of `base`'s ship built before, used if it fits
/// `spec` (the same outcomes, bit for bit; else one is built).
pub fn sample_configurations(
    base: &System,
    samples: &[Configuration],
    spec: &SweepSpec,
    barrier: Option<&std::sync::Arc<Barrier>>,
) -> Result<Vec<Outcome>> {
    // the ship alone is the same in every configuration: one certificate
    let cert = certificate_with(base, spec, barrier)?;
    samples
        .par_iter()
        .enumerate()
        .map(|(i, c)| {
            // the error keeps its kind; its text names the sample
            let with_sample = |e: Error| {
                let at = format!("sample {i} (hook_length {} m)", c.hook_length);
                match e {
                    Error::InvalidInput { name, reason } => {
                        Error::InvalidInput { name: format!("{at}: {name}"), reason }
                    }
                    Error::TableRange { time, reason } => Error::TableRange { time, reason: format!("{at}: {reason}") },
                    Error::NotConverged { solve, iterations, detail } => {
                        Error::NotConverged { solve: format!("{at}: {solve}"), iterations, detail }
                    }
                    other => Error::Numerical(format!("{at}: {other}")),
                }
            };
            let sys = base.with_geometry(c.crane_tips, c.hook_length).map_err(with_sample)?;
            let mut mech = start_mech(&sys).map_err(with_sample)?;
            let (mut spec, mut delay) = (*spec, c.delay);
            if c.first_failure != 0.0 {
                mech = Mech::Tandem(crate::tandem::tandem_of(&sys, &mech).map_err(with_sample)?);
                spec.first_failure = Some(c.first_failure);
                delay += c.first_failure;
            }
            let start = SimState { time: 0.0, mech, extra: initial_extra(&sys, 0.0, &mech) };
            let cert = cert.as_ref().map(|c| c.on(&sys));
            let out = sweep_delays_with(&sys, &start, &[delay], &spec, cert.as_ref()).map_err(with_sample)?;
            Ok(out[0])
        })
        .collect::<Vec<Result<Outcome>>>()
        .into_iter()
        .collect() // the first failing sample by index, whatever the threads
}

/// Outcomes of one run per breaking load of the remaining rope (`None`: it never fails
/// by tension), run `i` failing at `delays[i]` if the tension has not broken it before
/// (`None`: no prescribed failure). Each run is its own, in parallel, and equals
/// [`sweep_delays`] of the system with that breaking load and the one delay, bit for
/// bit (a run without a delay: with the delay at the end of the run). The failure time
/// is an outcome (`Outcome::failure_time`). `barrier`: as in [`sample_configurations`].
pub fn sweep_breaking_loads(
    sys: &System,
    start: &SimState,
    breaking_loads: &[Option<f64>],
    delays: &[Option<f64>],
    spec: &SweepSpec,
    barrier: Option<&std::sync::Arc<Barrier>>,
) -> Result<Vec<Outcome>> {
    let cert = certificate_with(sys, spec, barrier)?;
    if delays.len() != breaking_loads.len() {
        return Err(Error::invalid(
            "delays",
            format!("has {} values for {} breaking loads: give one a run", delays.len(), breaking_loads.len()),
        ));
    }
    breaking_loads
        .par_iter()
        .zip(delays.par_iter())
        .enumerate()
        .map(|(i, (&b, &delay))| {
            let mut ropes = *sys.ropes();
            ropes[crate::model::REMAINING_ROPE].breaking_load = b;
            let named = |e: Error| match e {
                Error::InvalidInput { name, reason } if name.contains("breaking_load") => {
                    Error::InvalidInput { name: format!("breaking_loads[{i}]"), reason }
                }
                Error::InvalidInput { name, reason } if name.starts_with("delay") => {
                    Error::InvalidInput { name: format!("delays[{i}]"), reason }
                }
                other => other,
            };
            let s = sys.with_geometry(*sys.crane_tips(), sys.hook_length())?.with_ropes(ropes).map_err(named)?;
            // "no prescribed failure" is a delay at the end of the run (it does not fail within it)
            let d = delay.unwrap_or(start.time + spec.duration);
            let cert = cert.as_ref().map(|c| c.on(&s));
            let mut out = sweep_delays_with(&s, start, &[d], spec, cert.as_ref()).map_err(named)?;
            out.pop().ok_or_else(|| Error::Numerical("internal: no outcome".into()))
        })
        .collect::<Vec<Result<Outcome>>>()
        .into_iter()
        .collect()
}

// ---------------------------------------------------------------- samples, each with forces of its own

/// One sample of [`sample_forces`]: its own forces after the base system's (e.g. its
/// realisation of the sea, a `WaveExcitation`, and of the gusts, a `Wind`), when its
/// first rope fails and the delay of the second after it.
#[derive(Clone)]
pub struct ForcedSample {
    pub forces: Vec<std::sync::Arc<dyn crate::forces::ShipForce>>,
    /// When the first rope fails [s]: 0 at the start (the run starts from `start`, on the
    /// remaining rope); later, from the two-rope start (`tandem_start`), the load riding
    /// on both ropes until then (the two-rope phase, [`crate::tandem`]).
    pub first_failure: f64,
    /// Time from the first failure to the second [s].
    pub delay: f64,
    /// The run's length from the start [s] (`None`: the spec's).
    pub duration: Option<f64>,
}

/// Outcomes of one run per sample, sample `i` on `base` with `samples[i].forces` after
/// its other force models, its first rope failing at `samples[i].first_failure` and
/// the second `samples[i].delay` after it: from `start` when the first failure is at
/// 0, else from `tandem_start` (both states of `base` with the extra forces' states
/// appended), in parallel. Each equals [`sweep_delays`] of `base` with the sample's
/// forces from that start with its one delay (and the first failure of the spec), bit
/// for bit, whatever the threads. The early stop is each run's own certificate (none
/// where a force's energy cannot be bounded).
pub fn sample_forces(
    base: &System,
    samples: &[ForcedSample],
    start: &SimState,
    tandem_start: Option<&SimState>,
    spec: &SweepSpec,
) -> Result<Vec<Outcome>> {
    samples
        .par_iter()
        .enumerate()
        .map(|(i, sample)| {
            let named = |e: Error| match e {
                Error::InvalidInput { name, reason } => {
                    Error::InvalidInput { name: format!("sample {i}: {name}"), reason }
                }
                other => other,
            };
            let mut own: Option<System> = None;
            for force in &sample.forces {
                own = Some(own.as_ref().unwrap_or(base).with_force(force.clone()).map_err(named)?);
            }
            let sys = own.as_ref().unwrap_or(base);
            let (mut spec, mut delay, mut from) = (*spec, sample.delay, start);
            spec.duration = sample.duration.unwrap_or(spec.duration);
            if sample.first_failure != 0.0 {
                from = tandem_start.ok_or_else(|| {
                    named(Error::invalid(
                        "first_failure",
                        "is after the start but no two-rope start was given: give tandem_start",
                    ))
                })?;
                spec.first_failure = Some(sample.first_failure);
                delay += sample.first_failure;
            }
            let mut out = sweep_delays(sys, from, &[delay], &spec).map_err(named)?;
            out.pop().ok_or_else(|| Error::Numerical("internal: no outcome".into()))
        })
        .collect::<Vec<Result<Outcome>>>()
        .into_iter()
        .collect() // the first failing sample by index, whatever the threads
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forces::{RollDamping, ShipForce};
    use crate::statics::{static_state, Support};
    use std::sync::Arc;

    fn damped() -> System {
        let damping: Arc<dyn ShipForce> = Arc::new(RollDamping::new(6e8, 2e9).unwrap());
        crate::test_case::dissertation_system_with(9.81, true, vec![damping])
    }

    fn start(sys: &System) -> SimState {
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

    /// Each sample with its own forces is the sweep of the lift with those forces, bit for
    /// bit; a sample whose first rope fails later runs from the two-rope start with that
    /// first failure, as the sweep of its system does.
    #[test]
    fn samples_with_their_own_forces_are_the_sweeps_of_their_systems() {
        let sys = damped();
        let forces: Vec<Arc<dyn ShipForce>> =
            [1e8, 4e8].iter().map(|&d| Arc::new(RollDamping::new(d, 0.0).unwrap()) as Arc<dyn ShipForce>).collect();
        // the starts hold the extra force's states too (the same for both dampings)
        let with = sys.with_force(forces[0].clone()).unwrap();
        let s = start(&with);
        let tandem = crate::tandem::tandem_of(&with, &s.mech).unwrap();
        let ts =
            SimState { time: 0.0, mech: Mech::Tandem(tandem), extra: initial_extra(&with, 0.0, &Mech::Tandem(tandem)) };
        let spec = SweepSpec {
            first_failure: None,
            duration: 4.0,
            dt: 0.02,
            side: -1.0,
            capsize_angle: 1.5,
            early_stop: false,
        };
        let samples: Vec<ForcedSample> = [(0, 0.0), (1, 0.0), (0, 0.8), (1, 0.5)]
            .iter()
            .map(|&(k, t1)| ForcedSample {
                forces: vec![forces[k].clone()],
                first_failure: t1,
                delay: 1.5,
                duration: None,
            })
            .collect();
        let out = sample_forces(&sys, &samples, &s, Some(&ts), &spec).unwrap();
        for (i, sample) in samples.iter().enumerate() {
            let own = sys.with_force(sample.forces[0].clone()).unwrap();
            let expected = if sample.first_failure == 0.0 {
                sweep_delays(&own, &s, &[sample.delay], &spec).unwrap()[0]
            } else {
                let spec = SweepSpec { first_failure: Some(sample.first_failure), ..spec };
                sweep_delays(&own, &ts, &[sample.first_failure + sample.delay], &spec).unwrap()[0]
            };
            assert_eq!(out[i], expected);
        }
        assert_ne!(out[0], out[1], "the two dampings give two outcomes");
        assert_ne!(out[0], out[2], "the first failure moves the outcome");
        assert_eq!(out[2].delay, 0.8 + 1.5, "the second failure is at the first plus the delay");
        assert!(
            sample_forces(&sys, &samples, &s, None, &spec).is_err(),
            "a later first failure needs the two-rope start"
        );
    }
}
