//! One RK4 step of each phase (coupled, hanging, free) with the force models' states:
//! the classical RK4 of the body state and of the states the force models do not
//! advance themselves, the force models' own update from the four stages, the
//! finiteness check and the after-step. The buffers a loop reuses live in a
//! [`Workspace`]; [`ForceStates`] carries the token of the step that made them, so that
//! a step knows when it continues the last one on its workspace.

use crate::dynamics::{
    coupled, coupled_rates, coupled_rates_at, free, free_rates_at, hanging_rates_at, hanging_rope, At, CoupledState,
    FreeState,
};
use crate::error::{Error, Result};
use crate::model::System;
use crate::rotations::quat_normalize;
use crate::state::{ship_kinematics, Mech};
use nalgebra::SVector;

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
        let n = sys.n_extra();
        Workspace {
            k: [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            tmp: vec![0.0; n],
            scratch: vec![0.0; sys.scratch_len()],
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
    for r in sys.rk_ranges() {
        for i in r.clone() {
            tmp[i] = start[i] + 0.5 * h * k1e[i];
        }
    }
    let (k2, _) = f(t + 0.5 * h, &(x + k1 * (0.5 * h)), tmp, k2e, &mut stage(1, h, start, scratch, continued))?;
    for r in sys.rk_ranges() {
        for i in r.clone() {
            tmp[i] = start[i] + 0.5 * h * k2e[i];
        }
    }
    let (k3, _) = f(t + 0.5 * h, &(x + k2 * (0.5 * h)), tmp, k3e, &mut stage(2, h, start, scratch, continued))?;
    for r in sys.rk_ranges() {
        for i in r.clone() {
            tmp[i] = start[i] + h * k3e[i];
        }
    }
    let (k4, _) = f(t + h, &(x + k3 * h), tmp, k4e, &mut stage(3, h, start, scratch, continued))?;
    for r in sys.rk_ranges() {
        for i in r.clone() {
            e[i] += h / 6.0 * (k1e[i] + 2.0 * k2e[i] + 2.0 * k3e[i] + k4e[i]);
        }
    }
    for (f, slots) in sys.forces().iter().zip(sys.slots()).filter(|(_, s)| s.owns_states) {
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
    for r in sys.finite_ranges() {
        finite &= e[r.clone()].iter().fold(true, |ok, v| ok & v.is_finite());
    }
    if !finite {
        return Err(Error::NonFinite { time: t, what: "force-model states".into() });
    }
    Ok(())
}

fn after_step(sys: &System, t: f64, mech: &Mech, e: &mut [f64]) {
    if !sys.any_after_step() {
        return;
    }
    let kin = ship_kinematics(t, mech);
    for (f, slots) in sys.forces().iter().zip(sys.slots()).filter(|(f, _)| f.has_after_step()) {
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

/// One RK4 step of the two-rope phase ([`crate::tandem`]); returns the new state and the
/// two rope tensions `[first, remaining]` at the start. With rigid ropes the load's pose
/// and velocity are then projected onto both constraints ([`crate::tandem::project`]).
pub fn step_tandem(
    sys: &System,
    t: f64,
    x: &FreeState,
    e: &mut ForceStates,
    h: f64,
    ws: &mut Workspace,
) -> Result<(FreeState, [f64; 2])> {
    let (mut xn, tensions) =
        rk4(sys, |t, x, e, de, at| crate::tandem::tandem_rates_at(sys, t, x, e, de, at), t, x, e, h, ws)?;
    if !sys.elastic() && xn.iter().all(|v| v.is_finite()) {
        crate::tandem::project(sys, &mut xn);
    }
    Ok((end_of_free_step(sys, t + h, xn, e, Mech::Tandem)?, tensions))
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

/// Both tensions `[first, remaining]` in a two-rope state (rigid: from the rates there).
pub(crate) fn tandem_tensions(sys: &System, t: f64, x: &FreeState, e: &[f64], ws: &mut Workspace) -> Result<[f64; 2]> {
    crate::tandem::tandem_tensions(sys, t, x, e, &mut ws.k[0])
}

/// The remaining rope's tension in a holding state (rigid: from the rates there).
pub(crate) fn holding_tension(sys: &System, t: f64, mech: &Mech, e: &[f64], ws: &mut Workspace) -> Result<f64> {
    match mech {
        Mech::Coupled(x) => coupled_tension(sys, t, x, e, ws),
        Mech::Hanging(x) => Ok(hanging_rope(sys, t, x)?.tension),
        Mech::Tandem(x) => Ok(crate::tandem::tandem_tensions(sys, t, x, e, &mut ws.k[0])?[1]),
        Mech::Free(_) => Ok(0.0),
    }
}
