//! The one time loop: fixed-step RK4 through the two-rope phase (when the run starts
//! on both ropes), the first failure at `first_failure`, the coupled (or hanging) phase,
//! the second failure at the delay time, and the free phase. [`run`], [`run_many`] and the delay sweep
//! ([`crate::sweep`]) all drive a [`Stepper`]; what they keep of a run is an
//! [`Observer`] (records, or a running outcome).
//!
//! The time grid is `t0 + k dt`, k = 0..=n ([`Grid`]). A delay between grid points
//! splits that one step at the delay, so the failure happens exactly at `t_d` and the
//! grid is kept; a delay within 1e-9 dt of a grid point is that grid point. A delay at
//! or beyond the end of the run means the second rope does not fail within it. The
//! first failure follows the same rules ([`Grid::failure_time`]). The
//! hot loop allocates nothing: the extra-state buffers live in a [`Workspace`].

use crate::dynamics::{coupled, free, release_load, FreeState};
use crate::error::{Error, Result};
use crate::integrator::{
    holding_tension, step_coupled, step_free, step_hanging, step_tandem, tandem_tensions, ForceStates, Workspace,
};
use crate::model::System;
use crate::records::Recorder;
use crate::rotations::quat_normalize;
use crate::state::{check_capsize_angle, Mech, SimState};
use crate::validate::validate_run;
use rayon::prelude::*;

#[derive(Debug, Clone, Copy)]
pub struct RunSpec {
    /// Time of the first failure, measured like `time`, for a start on both ropes
    /// (`Mech::Tandem`; `None` there: the first rope does not fail); a start on the
    /// remaining rope (or free) has had it, at or before its time (`None`: before).
    pub first_failure: Option<f64>,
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
    /// `n_records * record_width`, row-major (see [`crate::records::record_width`]).
    pub records: Vec<f64>,
    /// The coupled-side record at the second failure, if it happened.
    pub at_failure: Option<Vec<f64>>,
    /// (time, the first rope's tension just before) of the first failure, if it happened
    /// within the run (a start on both ropes).
    pub first_failure: Option<(f64, f64)>,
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
    /// Both tensions `[first, remaining]` at the two-rope row just reported.
    fn tensions(&mut self, tensions: [f64; 2]) {
        self.tension(tensions[1]);
    }
    /// The first failure at `t`, the first rope's tension just before it.
    fn first_failure(&mut self, _t: f64, _tension: f64) {}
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
    /// (time, the first rope's tension) of the first failure.
    pub first: Option<(f64, f64)>,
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
    fn first_failure(&mut self, t: f64, tension: f64) {
        self.first = Some((t, tension));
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
    /// When the first rope fails (a run on both ropes; `None` once it has).
    first: Option<f64>,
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
        Self::with_failures(sys, start, grid, None, delay)
    }

    /// [`Stepper::new`] with the first rope failing at `first` too (a start on both
    /// ropes; see [`Grid::failure_time`]).
    pub fn with_failures(
        sys: &'s System,
        start: &SimState,
        grid: Grid,
        first: Option<f64>,
        delay: Option<f64>,
    ) -> Self {
        let mut mech = start.mech;
        match &mut mech {
            Mech::Coupled(x) => {
                quat_normalize(&mut x.as_mut_slice()[coupled::SHIP_QUAT..coupled::SHIP_QUAT + 4]);
                quat_normalize(&mut x.as_mut_slice()[coupled::LOAD_QUAT..coupled::LOAD_QUAT + 4]);
            }
            Mech::Free(x) | Mech::Hanging(x) | Mech::Tandem(x) => {
                quat_normalize(&mut x.as_mut_slice()[free::SHIP_QUAT..free::SHIP_QUAT + 4]);
                quat_normalize(&mut x.as_mut_slice()[free::LOAD_QUAT..free::LOAD_QUAT + 4]);
            }
        }
        let failure = if mech.holding() { grid.failure_time(delay) } else { None };
        let first = if mech.on_both() { grid.failure_time(first) } else { None };
        Stepper {
            sys,
            run: Suspended {
                grid,
                k: 0,
                mech,
                extra: ForceStates::new(start.extra.clone()),
                first,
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
        let rope = &self.sys.ropes()[crate::model::REMAINING_ROPE];
        let Some(limit) = rope.breaking_load else { return Ok(None) };
        // the breaking load applies from the first failure on
        if !self.run.mech.holding() || self.run.mech.on_both() {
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
            Mech::Hanging(x) | Mech::Free(x) | Mech::Tandem(x) => *x,
        })
    }

    /// The first failure at `t` of the two-rope state `x`: the first rope's force (rigid:
    /// its constraint) is removed, to the hanging state (elastic) or the coupled state on
    /// the remaining rope (rigid, [`crate::tandem::hold_on_remaining`]); where the second
    /// failure is due too (a delay of 0), it follows at once.
    fn fail_first(&mut self, t: f64, x: &FreeState, ws: &mut Workspace, obs: &mut impl Observer) -> Result<Mech> {
        let tensions = tandem_tensions(self.sys, t, x, self.run.extra.values(), ws)?;
        obs.first_failure(t, tensions[0]);
        self.run.first = None;
        let mech = if self.sys.elastic() {
            Mech::Hanging(*x)
        } else {
            Mech::Coupled(crate::tandem::hold_on_remaining(self.sys, x))
        };
        match self.run.failure {
            Some(td) if td <= t => Ok(Mech::Free(self.release(t, &mech, None, ws, obs)?)),
            _ => Ok(mech),
        }
    }

    /// Steps `mech` from `t` to `t_next` (a step `h`), split at a failure inside.
    fn advance(
        &mut self,
        t: f64,
        t_next: f64,
        h: f64,
        mech: Mech,
        ws: &mut Workspace,
        obs: &mut impl Observer,
    ) -> Result<Mech> {
        let sys = self.sys;
        Ok(match mech {
            Mech::Tandem(x) => match self.run.first {
                Some(t1) if t1 < t_next => {
                    let (xa, tensions) = step_tandem(sys, t, &x, &mut self.run.extra, t1 - t, ws)?;
                    obs.tensions(tensions);
                    let m = self.fail_first(t1, &xa, ws, obs)?;
                    return self.advance(t1, t_next, t_next - t1, m, ws, obs);
                }
                _ => {
                    let (xn, tensions) = step_tandem(sys, t, &x, &mut self.run.extra, h, ws)?;
                    obs.tensions(tensions);
                    Mech::Tandem(xn)
                }
            },
            Mech::Coupled(x) => match self.run.failure {
                Some(td) if td < t_next => {
                    let (xa, tension) = step_coupled(sys, t, &x, &mut self.run.extra, td - t, ws)?;
                    obs.tension(tension);
                    let xf = self.release(td, &Mech::Coupled(xa), None, ws, obs)?;
                    Mech::Free(step_free(sys, td, &xf, &mut self.run.extra, t_next - td, ws)?)
                }
                _ => {
                    let (xn, tension) = step_coupled(sys, t, &x, &mut self.run.extra, h, ws)?;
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
                    let (xn, tension) = step_hanging(sys, t, &x, &mut self.run.extra, h, ws)?;
                    obs.tension(tension);
                    Mech::Hanging(xn)
                }
            },
            Mech::Free(x) => Mech::Free(step_free(sys, t, &x, &mut self.run.extra, h, ws)?),
        })
    }

    /// Reports the row at `t_k` and steps to `t_{k+1}` (split at a failure if it
    /// falls inside). At the last row it only reports; then the run has ended.
    pub fn step(&mut self, ws: &mut Workspace, obs: &mut impl Observer) -> Result<Flow> {
        if self.run.end.is_some() {
            return Ok(Flow::Stop);
        }
        let sys = self.sys;
        let k = self.run.k;
        let t = self.run.grid.time(k);
        if let (Mech::Tandem(x), Some(t1)) = (self.run.mech, self.run.first) {
            if t1 <= t {
                self.run.mech = self.fail_first(t, &x, ws, obs)?;
            }
        }
        let mech = self.run.mech;
        if let (true, Some(td)) = (mech.holding() && !mech.on_both(), self.run.failure) {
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
            match self.run.mech {
                Mech::Tandem(x) => obs.tensions(tandem_tensions(sys, t, &x, self.run.extra.values(), ws)?),
                m => obs.tension(holding_tension(sys, t, &m, self.run.extra.values(), ws)?),
            }
        }
        if flow == Flow::Stop || last {
            self.run.end = Some(t);
            return Ok(Flow::Stop);
        }
        let t_next = self.run.grid.time(k + 1);
        self.run.mech = self.advance(t, t_next, self.run.grid.dt, self.run.mech, ws, obs)?;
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

/// A run stepped by its caller, `n` steps of dt at a time, kept between calls (the
/// binding's `Simulator`): the checks of a run (start state, delay, the time step against
/// the fastest mode) once, at construction; each [`SteppedRun::step`] takes the same
/// steps as [`run`]. An error ends the run: later calls refuse, and its state stays the
/// one at the start of the failing call.
pub struct SteppedRun {
    sys: std::sync::Arc<System>,
    /// Where the run is; after an error, where the failing call started.
    run: Suspended,
    ended: bool,
    ws: Workspace,
    watch: Watch,
}

impl SteppedRun {
    /// A run of `sys` from `start` at time step `dt`, the first rope failing at `first`
    /// (a start on both ropes, [`RunSpec::first_failure`]), the remaining one at `delay`.
    pub fn new(
        sys: std::sync::Arc<System>,
        start: &SimState,
        dt: f64,
        first: Option<f64>,
        delay: Option<f64>,
    ) -> Result<Self> {
        let spec = RunSpec { first_failure: first, delay, duration: dt, dt, output_every: 1, record_states: false };
        validate_run(&sys, start, &spec, true)?;
        let grid = Grid { t0: start.time, dt, n_steps: crate::validate::MAX_STEPS };
        let run = Stepper::with_failures(&sys, start, grid, first, delay).suspend();
        let ws = Workspace::new(&sys);
        Ok(SteppedRun { sys, run, ended: false, ws, watch: Watch::default() })
    }

    /// Advances `n` steps; an error (a pose outside a table, a non-finite state, the
    /// grid's [`crate::validate::MAX_STEPS`] taken) ends the run.
    pub fn step(&mut self, n: usize) -> Result<()> {
        if self.ended {
            return Err(Error::Numerical("the simulator's run ended with an error".into()));
        }
        // the run stays where this call started until the call succeeds
        let start = self.run.clone();
        let mut st = Stepper::resume(&self.sys, std::mem::replace(&mut self.run, start));
        let mut result = Ok(());
        for _ in 0..n {
            match st.step(&mut self.ws, &mut self.watch) {
                Ok(Flow::Continue) => {}
                Ok(Flow::Stop) => {
                    let steps = crate::validate::MAX_STEPS as f64;
                    result = Err(Error::Numerical(format!("the simulator ran its {steps:.0e} steps")));
                    break;
                }
                Err(e) => {
                    result = Err(e);
                    break;
                }
            }
        }
        match result {
            Ok(()) => self.run = st.suspend(),
            Err(_) => self.ended = true,
        }
        result
    }

    /// The state now (after an error: at the start of the failing call).
    pub fn state(&self) -> SimState {
        Stepper::resume(&self.sys, self.run.clone()).state()
    }

    /// (time, rope tension) of the second failure, or None before it.
    pub fn failure(&self) -> Option<(f64, f64)> {
        self.watch.failure
    }

    /// (time, the first rope's tension) of the first failure, or None before it (or
    /// for a start on the remaining rope).
    pub fn first_failure(&self) -> Option<(f64, f64)> {
        self.watch.first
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
    let mut stepper = Stepper::with_failures(sys, start, grid, spec.first_failure, spec.delay);
    let ended_early = match stepper.finish(&mut Workspace::new(sys), &mut recorder) {
        Ok(()) => None,
        Err(e @ (Error::Interrupted { .. } | Error::InvalidInput { .. })) => return Err(e),
        Err(e) if end.keep_on_error => Some(e.to_string()),
        Err(e) => return Err(e),
    };
    Ok(RunOutput {
        records: recorder.records,
        at_failure: recorder.at_failure,
        first_failure: recorder.first_failure,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::statics::{static_state, Support};
    use std::sync::Arc;

    fn start(sys: &System) -> SimState {
        let mech = Mech::Coupled(static_state(sys, Support::BothRopes).unwrap().0);
        SimState { time: 0.0, mech, extra: crate::state::initial_extra(sys, 0.0, &mech) }
    }

    /// A run stepped in pieces (through the failure, split off the grid) ends in the bits
    /// of one `run` of the same length; after an error it refuses to go on and keeps the
    /// state where the failing call started.
    #[test]
    fn a_run_stepped_in_pieces_is_the_run_and_an_error_rolls_back_to_the_call() {
        let sys = Arc::new(crate::test_case::dissertation_system(9.81, true));
        let start = start(&sys);
        let (dt, delay) = (0.01, Some(0.537));
        let whole = run(
            &sys,
            &start,
            &RunSpec { first_failure: None, delay, duration: 1.5, dt, output_every: 1, record_states: false },
        )
        .unwrap()
        .final_state;
        let mut stepped = SteppedRun::new(sys.clone(), &start, dt, None, delay).unwrap();
        for n in [1, 52, 0, 97] {
            stepped.step(n).unwrap();
        }
        assert_eq!(stepped.state(), whole);
        let failure = stepped.failure().expect("the rope failed at the delay");
        assert_eq!(failure.0, 0.537);
        // a state that the time step cannot carry: a far too large dt is refused at once
        assert!(matches!(SteppedRun::new(sys.clone(), &start, 5.0, None, delay), Err(Error::InvalidInput { .. })));
        // non-finite force-model states halfway: the step fails, the run keeps its state
        let mut broken = SteppedRun::new(sys.clone(), &start, dt, None, delay).unwrap();
        broken.step(10).unwrap();
        let before = broken.state();
        let mut bad = broken.run.clone();
        if let Mech::Coupled(x) = &mut bad.mech {
            x[coupled::SHIP_VEL] = f64::INFINITY;
        }
        broken.run = bad.clone();
        assert!(matches!(broken.step(5), Err(Error::NonFinite { .. })));
        let expected = Stepper::resume(&sys, bad).state();
        assert_eq!(broken.state(), expected, "the state where the failing call started");
        assert_ne!(broken.state(), before);
        assert!(broken.step(1).is_err(), "an ended run refuses");
    }

    /// A delay within 1e-9 dt of a grid point is that point; one at or beyond the end
    /// does not fail within the run.
    #[test]
    fn the_failure_time_snaps_to_the_grid_and_ends_with_it() {
        let g = Grid { t0: 0.5, dt: 0.01, n_steps: 100 };
        assert_eq!(g.failure_time(Some(0.5 + 37.0 * 0.01 + 1e-12)), Some(g.time(37)));
        assert_eq!(g.failure_time(Some(0.5123)), Some(0.5123));
        assert_eq!(g.failure_time(Some(g.end())), None);
        assert_eq!(g.failure_time(None), None);
    }
}
