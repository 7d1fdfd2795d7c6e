//! Time loop: fixed-step RK4 through the coupled phase, the second failure at the
//! delay time, and the free phase; output records; many runs in one call.
//!
//! The time grid is `t0 + k dt`. A delay between grid points splits that one step at
//! the delay, so the failure happens exactly at `t_d` and the grid is kept. The
//! hot loop allocates nothing: the extra-state buffers live in a [`Workspace`].

use crate::coordinates::seed_from_coupled;
use crate::dynamics::{
    coupled, coupled_kinematics, coupled_rates, coupled_rates_at, energies, free, free_rates, free_rates_at, q4,
    release_load, ship_kinematics_coupled, ship_kinematics_free, v3, At, CoupledState, FreeState,
};
use crate::error::{Error, Result};
use crate::forces::ShipKinematics;
use crate::model::System;
use crate::rotations::{quat_normalize, quat_to_matrix, tait_bryan_angles};
use nalgebra::SVector;
use rayon::prelude::*;

/// Mechanical state of either phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mech {
    Coupled(CoupledState),
    Free(FreeState),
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

/// Output channels: (name, width). One record is their concatenation, in this order,
/// followed by the force models' work accumulators (`System::work_indices`) and, with
/// `RunSpec::record_states`, all their `System::n_extra` internal states.
pub const CHANNELS: &[(&str, usize)] = &[
    ("time", 1),
    ("phase", 1),
    ("ship_position", 3),
    ("ship_quaternion", 4),
    ("ship_attitude", 3),
    ("ship_velocity", 3),
    ("ship_angular_velocity", 3),
    ("load_position", 3),
    ("load_quaternion", 4),
    ("load_attitude", 3),
    ("load_velocity", 3),
    ("load_angular_velocity", 3),
    ("rope_angles", 2),
    ("rope_angle_rates", 2),
    ("rope_tension", 1),
    ("generalized_coordinates", 11),
    ("generalized_coordinate_rates", 11),
    ("energy", 4),
];

pub const RECORD_WIDTH: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < CHANNELS.len() {
        n += CHANNELS[i].1;
        i += 1;
    }
    n
};

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Offset of a channel in a record.
pub const fn channel_offset(name: &str) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < CHANNELS.len() {
        if same(CHANNELS[i].0, name) {
            return n;
        }
        n += CHANNELS[i].1;
        i += 1;
    }
    panic!("no such channel")
}

const TENSION_AT: usize = channel_offset("rope_tension");

pub struct RunOutput {
    /// `n_records * record_width`, row-major (see [`record_width`]).
    pub records: Vec<f64>,
    /// The coupled-side record at the second failure, if it happened.
    pub at_failure: Option<Vec<f64>>,
    pub final_state: SimState,
}

/// Preallocated buffers for the force models' internal states and their per-step
/// workspaces.
pub struct Workspace {
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
    scratch: Vec<f64>,
}

impl Workspace {
    pub fn new(sys: &System) -> Self {
        let n = sys.n_extra;
        Workspace {
            k: [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            tmp: vec![0.0; n],
            scratch: vec![0.0; sys.scratch_len],
        }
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
    e: &mut [f64],
    h: f64,
    ws: &mut Workspace,
) -> Result<(SVector<f64, N>, I)> {
    let Workspace { k, tmp, scratch } = ws;
    let [k1e, k2e, k3e, k4e] = k;
    let start: &[f64] = e;
    fn stage<'a>(index: usize, h: f64, start: &'a [f64], scratch: &'a mut [f64]) -> At<'a> {
        At::Stage { index, h, start, scratch }
    }
    let (k1, info) = f(t, x, start, k1e, &mut stage(0, h, start, scratch))?;
    for r in &sys.rk_ranges {
        for i in r.clone() {
            tmp[i] = start[i] + 0.5 * h * k1e[i];
        }
    }
    let (k2, _) = f(t + 0.5 * h, &(x + k1 * (0.5 * h)), tmp, k2e, &mut stage(1, h, start, scratch))?;
    for r in &sys.rk_ranges {
        for i in r.clone() {
            tmp[i] = start[i] + 0.5 * h * k2e[i];
        }
    }
    let (k3, _) = f(t + 0.5 * h, &(x + k2 * (0.5 * h)), tmp, k3e, &mut stage(2, h, start, scratch))?;
    for r in &sys.rk_ranges {
        for i in r.clone() {
            tmp[i] = start[i] + h * k3e[i];
        }
    }
    let (k4, _) = f(t + h, &(x + k3 * h), tmp, k4e, &mut stage(3, h, start, scratch))?;
    for r in &sys.rk_ranges {
        for i in r.clone() {
            e[i] += h / 6.0 * (k1e[i] + 2.0 * k2e[i] + 2.0 * k3e[i] + k4e[i]);
        }
    }
    for ((f, &off), &so) in sys.forces.iter().zip(&sys.state_offsets).zip(&sys.scratch_offsets) {
        if f.n_own_states() > 0 {
            f.finish_step(h, &mut e[off..off + f.n_states()], &mut scratch[so..so + f.scratch_len()]);
        }
    }
    Ok((x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0), info))
}

fn check_finite<const N: usize>(x: &SVector<f64, N>, e: &[f64], t: f64) -> Result<()> {
    if !x.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite { time: t, what: "body state".into() });
    }
    // no early exit, so that the scan vectorises (it runs over every state each step)
    if !e.iter().fold(true, |ok, v| ok & v.is_finite()) {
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
        Mech::Free(x) => ship_kinematics_free(t, x),
    }
}

/// The force models' internal states at the start of a run from `mech` at `time`.
pub fn initial_extra(sys: &System, time: f64, mech: &Mech) -> Vec<f64> {
    let kin = ship_kinematics(time, mech);
    let mut e = vec![0.0; sys.n_extra];
    for (f, &off) in sys.forces.iter().zip(&sys.state_offsets) {
        f.init_states(&kin, &mut e[off..off + f.n_states()]);
    }
    e
}

fn after_step(sys: &System, t: f64, mech: &Mech, e: &mut [f64]) {
    if sys.n_extra == 0 {
        return;
    }
    let kin = ship_kinematics(t, mech);
    for (f, &off) in sys.forces.iter().zip(&sys.state_offsets) {
        f.after_step(&kin, &mut e[off..off + f.n_states()]);
    }
}

/// One coupled RK4 step; returns the new state and the rope tension at the start.
pub fn step_coupled(
    sys: &System,
    t: f64,
    x: &CoupledState,
    e: &mut [f64],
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
    check_finite(&xn, e, t + h)?;
    after_step(sys, t + h, &Mech::Coupled(xn), e);
    Ok((xn, tension))
}

/// One free-phase RK4 step.
pub fn step_free(sys: &System, t: f64, x: &FreeState, e: &mut [f64], h: f64, ws: &mut Workspace) -> Result<FreeState> {
    let (mut xn, ()) =
        rk4(sys, |t, x, e, de, at| free_rates_at(sys, t, x, e, de, at).map(|r| (r, ())), t, x, e, h, ws)?;
    quat_normalize(&mut xn.as_mut_slice()[free::SHIP_QUAT..]);
    quat_normalize(&mut xn.as_mut_slice()[free::LOAD_QUAT..]);
    check_finite(&xn, e, t + h)?;
    after_step(sys, t + h, &Mech::Free(xn), e);
    Ok(xn)
}

fn push(rec: &mut Vec<f64>, v: &[f64]) {
    rec.extend_from_slice(v);
}

/// The output record of a coupled state; `tension` from the rates at that state.
/// Width of a record of this system.
pub fn record_width(sys: &System, record_states: bool) -> usize {
    RECORD_WIDTH + sys.work_indices.len() + if record_states { sys.n_extra } else { 0 }
}

/// The record's tail: work accumulators, then (optionally) all force-model states.
fn push_tail(sys: &System, e: &[f64], record_states: bool, out: &mut Vec<f64>) {
    out.extend(sys.work_indices.iter().map(|&i| e[i]));
    if record_states {
        out.extend_from_slice(e);
    }
}

pub fn record_coupled(
    sys: &System,
    t: f64,
    x: &CoupledState,
    e: &[f64],
    states: bool,
    tension: f64,
    out: &mut Vec<f64>,
) {
    use coupled::*;
    let k = coupled_kinematics(sys, x);
    let ship = ship_kinematics_coupled(t, x, &k);
    let (y, yd) = seed_from_coupled(x);
    let start = out.len();
    push(out, &[t, 0.0]);
    push(out, ship.position.as_slice());
    push(out, &x.as_slice()[SHIP_QUAT..SHIP_QUAT + 4]);
    push(out, tait_bryan_angles(&k.r_es).as_slice());
    push(out, ship.velocity.as_slice());
    push(out, ship.angular_velocity.as_slice());
    push(out, k.load_position.as_slice());
    push(out, &x.as_slice()[LOAD_QUAT..LOAD_QUAT + 4]);
    push(out, tait_bryan_angles(&k.r_el).as_slice());
    push(out, k.load_velocity.as_slice());
    push(out, k.load_omega.as_slice());
    push(out, &x.as_slice()[ROPE..ROPE + 2]);
    push(out, &x.as_slice()[ROPE_RATES..ROPE_RATES + 2]);
    push(out, &[tension]);
    push(out, y.as_slice());
    push(out, yd.as_slice());
    push(out, &energies(sys, &ship, &k.load_position, &k.load_velocity, &k.load_omega));
    push_tail(sys, e, states, out);
    debug_assert_eq!(out.len() - start, record_width(sys, states));
}

/// The output record of a free state. Rope quantities do not exist: NaN, and the
/// tension is zero.
pub fn record_free(sys: &System, t: f64, x: &FreeState, e: &[f64], states: bool, out: &mut Vec<f64>) {
    use free::*;
    let ship = ship_kinematics_free(t, x);
    let r_el = quat_to_matrix(&q4(x, LOAD_QUAT));
    let a_s = tait_bryan_angles(&ship.rotation);
    let (lp, lv, lw) = (v3(x, LOAD_POS), v3(x, LOAD_VEL), v3(x, LOAD_OMEGA));
    let start = out.len();
    push(out, &[t, 1.0]);
    push(out, ship.position.as_slice());
    push(out, &x.as_slice()[SHIP_QUAT..SHIP_QUAT + 4]);
    push(out, a_s.as_slice());
    push(out, ship.velocity.as_slice());
    push(out, ship.angular_velocity.as_slice());
    push(out, lp.as_slice());
    push(out, &x.as_slice()[LOAD_QUAT..LOAD_QUAT + 4]);
    push(out, tait_bryan_angles(&r_el).as_slice());
    push(out, lv.as_slice());
    push(out, lw.as_slice());
    push(out, &[f64::NAN; 4]);
    push(out, &[0.0]);
    // Ship coordinates stay defined; the rope and relative load angles do not.
    let p = crate::rotations::tait_bryan_rate_matrix_body(a_s.x, a_s.y)
        .try_inverse()
        .map_or(nalgebra::Vector3::repeat(f64::NAN), |p| p * ship.angular_velocity);
    push(out, ship.position.as_slice());
    push(out, a_s.as_slice());
    push(out, &[f64::NAN; 5]);
    push(out, ship.velocity.as_slice());
    push(out, p.as_slice());
    push(out, &[f64::NAN; 5]);
    push(out, &energies(sys, &ship, &lp, &lv, &lw));
    push_tail(sys, e, states, out);
    debug_assert_eq!(out.len() - start, record_width(sys, states));
}

fn coupled_tension(sys: &System, t: f64, x: &CoupledState, e: &[f64], ws: &mut Workspace) -> Result<f64> {
    Ok(coupled_rates(sys, t, x, e, &mut ws.k[0])?.tension)
}

/// Checks a run and returns its number of steps; `check_dt` also linearises the rates
/// at the start state for the time-step limit.
pub fn validate_run(sys: &System, start: &SimState, spec: &RunSpec, check_dt: bool) -> Result<usize> {
    if !spec.dt.is_finite() || spec.dt <= 0.0 {
        return Err(Error::invalid("dt", format!("must be positive and finite, got {}", spec.dt)));
    }
    if !spec.duration.is_finite() || spec.duration < 0.0 {
        return Err(Error::invalid("duration", format!("must be finite and >= 0, got {}", spec.duration)));
    }
    if let Some(d) = spec.delay {
        if !d.is_finite() || d < 0.0 {
            return Err(Error::invalid("delay", format!("must be finite and >= 0 (or None), got {d}")));
        }
        if matches!(start.mech, Mech::Coupled(_)) && d < start.time - 1e-9 * spec.dt {
            return Err(Error::invalid(
                "delay",
                format!("= {d} s lies before the coupled start state at t = {} s", start.time),
            ));
        }
    }
    if spec.output_every == 0 {
        return Err(Error::invalid("output_every", "must be >= 1"));
    }
    if start.extra.len() != sys.n_extra {
        return Err(Error::invalid(
            "initial",
            format!("has {} force-model states but the system needs {}", start.extra.len(), sys.n_extra),
        ));
    }
    if !start.time.is_finite() {
        return Err(Error::invalid("initial", "has a time that is not finite"));
    }
    for f in &sys.forces {
        f.check_time_step(spec.dt)?;
    }
    if check_dt {
        check_time_step(sys, start, spec.dt)?;
    }
    let n = (spec.duration / spec.dt).round();
    if (n * spec.dt - spec.duration).abs() > 1e-9 * spec.duration.max(spec.dt) {
        return Err(Error::invalid(
            "duration",
            format!("must be a whole number of time steps dt = {} s, got {} s", spec.dt, spec.duration),
        ));
    }
    Ok(n as usize)
}

/// RK4 is stable for `dt |lambda| < 2.78` on the imaginary axis; we ask for 2.0
/// (a margin for the non-linearity), checked at the start state.
pub const MAX_DT_TIMES_RATE: f64 = 2.0;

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
    };
    scratch.clear();
    let body = j.complex_eigenvalues().iter().map(|l| l.norm()).fold(0.0, f64::max);
    Ok(sys.forces.iter().map(|f| f.fastest_rate()).fold(body, f64::max))
}

fn check_time_step(sys: &System, start: &SimState, dt: f64) -> Result<()> {
    let rate = fastest_rate(sys, start)?;
    if dt * rate > MAX_DT_TIMES_RATE {
        return Err(Error::invalid(
            "dt",
            format!(
                "= {dt} s is too large: the fastest mode at the start state has |lambda| = {rate:.4} 1/s \
             (period {:.4} s); RK4 needs dt <= {:.4} s",
                2.0 * std::f64::consts::PI / rate,
                MAX_DT_TIMES_RATE / rate
            ),
        ));
    }
    Ok(())
}

/// Runs one simulation from `start` over `spec.duration`.
pub fn run(sys: &System, start: &SimState, spec: &RunSpec) -> Result<RunOutput> {
    let n_steps = validate_run(sys, start, spec, true)?;
    let t0 = start.time;
    let dt = spec.dt;
    let n_records = n_steps / spec.output_every + 2;
    let rs = spec.record_states;
    let mut records = Vec::with_capacity(n_records * record_width(sys, rs));
    let mut at_failure = None;
    let mut ws = Workspace::new(sys);
    let mut e = start.extra.clone();
    let mut mech = start.mech;
    // The delay snapped to the grid when it is within rounding of a grid point.
    let delay = spec.delay.map(|d| {
        let k = ((d - t0) / dt).round();
        let tk = t0 + k * dt;
        if (d - tk).abs() <= 1e-9 * dt {
            tk
        } else {
            d
        }
    });
    let mut release = |x: &CoupledState, t: f64, e: &[f64], ws: &mut Workspace| -> Result<FreeState> {
        let tension = coupled_tension(sys, t, x, e, ws)?;
        let mut r = Vec::with_capacity(record_width(sys, rs));
        record_coupled(sys, t, x, e, rs, tension, &mut r);
        at_failure = Some(r);
        Ok(release_load(sys, x))
    };
    for k in 0..=n_steps {
        let t = t0 + k as f64 * dt;
        let t_next = t0 + (k + 1) as f64 * dt;
        let write = k % spec.output_every == 0 || k == n_steps;
        if let (Mech::Coupled(x), Some(td)) = (mech, delay) {
            if td <= t {
                mech = Mech::Free(release(&x, t, &e, &mut ws)?);
            }
        }
        if k == n_steps {
            match mech {
                Mech::Coupled(x) => {
                    let tension = coupled_tension(sys, t, &x, &e, &mut ws)?;
                    record_coupled(sys, t, &x, &e, rs, tension, &mut records);
                }
                Mech::Free(x) => record_free(sys, t, &x, &e, rs, &mut records),
            }
            break;
        }
        mech = match mech {
            Mech::Coupled(x) => match delay {
                Some(td) if td < t_next => {
                    // Split the step at the failure.
                    let row = records.len();
                    if write {
                        record_coupled(sys, t, &x, &e, rs, f64::NAN, &mut records);
                    }
                    let (xa, tension) = step_coupled(sys, t, &x, &mut e, td - t, &mut ws)?;
                    if write {
                        records[row + TENSION_AT] = tension;
                    }
                    let xf = release(&xa, td, &e, &mut ws)?;
                    Mech::Free(step_free(sys, td, &xf, &mut e, t_next - td, &mut ws)?)
                }
                _ => {
                    let row = records.len();
                    if write {
                        record_coupled(sys, t, &x, &e, rs, f64::NAN, &mut records);
                    }
                    let (xn, tension) = step_coupled(sys, t, &x, &mut e, dt, &mut ws)?;
                    if write {
                        records[row + TENSION_AT] = tension;
                    }
                    Mech::Coupled(xn)
                }
            },
            Mech::Free(x) => {
                if write {
                    record_free(sys, t, &x, &e, rs, &mut records);
                }
                Mech::Free(step_free(sys, t, &x, &mut e, dt, &mut ws)?)
            }
        };
    }
    let final_state = SimState { time: t0 + n_steps as f64 * dt, mech, extra: e };
    Ok(RunOutput { records, at_failure, final_state })
}

/// Many runs in one call, in parallel over rayon's threads. Each result is what
/// [`run`] gives for that spec alone, whatever the number of threads.
pub fn run_many(sys: &System, starts: &[SimState], specs: &[RunSpec]) -> Vec<Result<RunOutput>> {
    assert_eq!(starts.len(), specs.len());
    starts.par_iter().zip(specs.par_iter()).map(|(s, p)| run(sys, s, p)).collect()
}
