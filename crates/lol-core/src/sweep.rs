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
//! Early stopping (optional), after the second failure: a run stops when it has
//! capsized, or when its energy proves that no later roll can reach its running
//! maximum (nor the capsize angle on the other side). The bound: the free ship's
//! kinetic energy (added mass included), its potential energy above its free-floating
//! equilibrium `U_min`, and the energy `V` held in the radiation states (a storage
//! function of the passive state-space model), `E = T + U - U_min + V`, can only
//! decrease, up to the storage function's small feed-through: gravity and the
//! hydrostatics are conservative, roll damping dissipates, and
//! `dV/dt <= v . mu + sum eps_i v_i^2` (`lossofload.radiation.storage`). With
//! `sum eps_i v_i^2 <= 2 kappa T <= 2 kappa E` (kappa: the largest eigenvalue of the
//! eps-weighted velocity over the ship's mass matrix), Gronwall bounds every later
//! energy by `E(t) exp(2 kappa (t_end - t))`. At any state with roll phi the potential
//! is at least its floor `U*(phi)`, the least potential over heave and pitch at that
//! roll ([`crate::statics::roll_energy_floor`], on nodes every [`FLOOR_STEP`]). So once
//! that bound, increased by the ship's margin ([`Barrier::margin`]), is below `U*(phi_u) - U_min`
//! at a node `phi_u` between the present roll and the running maximum, and below it at
//! a node between the present roll and the capsize angle on the other side, the roll
//! stays between the two nodes for the rest of the run: `roll_max`, its time and
//! `capsized` are final. The margin covers what the proof does not: RK4's error and the
//! table's potential being interpolated apart from its wrench. Checked every
//! [`CHECK_INTERVAL`] of simulated time; a model without an energy bound
//! ([`crate::forces::EnergyRole::Unknown`]) refuses the early stop with its reason.
//!
//! The margin, measured (demo ship and its KG 11.85 m variant; delays 0.5, 6.6, 15 s and
//! 1.03, 5.82, 18.90 s near capsize, 5.23, 18.21 s capsizing; dt 0.005, 0.01, 0.02, 0.05 s):
//! - `E + V` itself never rose from one record to a later one: the dissipation hides the
//!   errors, so they are measured apart;
//! - the ship's energy budget (`T + U` less the work of radiation and damping, which the
//!   run integrates) grew from any time t1 on by at most 5.05e-4 of `E + V` at t1, the
//!   same to three digits at every dt: the table's potential interpolated apart from its
//!   wrench, RK4's part unmeasurably below it up to dt = 0.05 s (so nothing to scale with
//!   dt^4);
//! - the potential fell below its floor at the present roll (the floor linear between
//!   nodes) by at most 1.26e-4 of `E + V`, within the nodes;
//! - the floor at the roll reached after t1 stayed below `E + V` at t1 by 1.5 % or more in
//!   every run (the physics' own slack, not counted).
//!
//! [`STOP_MARGIN`] = 0.013 is 20 times their sum (6.31e-4); the test
//! `test_the_stop_margin_covers_20_times_the_measured_energy_errors` fails if it drops
//! below that (it was 0.05, a guess).
//!
//! That error is the demo table's: a coarser table interpolates its potential further
//! apart from its wrench. The demo hull's table at the library's default heel spacing
//! (13 x 72 x 7 nodes: every 5 deg against the demo's 1.5 deg) gives runs whose budget
//! grows by 1.35e-2 of `E + V`, more than `STOP_MARGIN`. So each ship measures its own:
//! a probe run ([`probe_error`]), the ship alone released from rest on its floor, on the
//! side away from the load, where the floor is [`PROBE_LEVEL`] of the lower barrier, for
//! [`PROBE_DURATION`] at the sweep's dt, measures the same budget growth, and the margin
//! is `max(STOP_MARGIN, PROBE_FACTOR * probe error)` (at most 1: no early stop). Measured
//! (runs: delays 0.5, 1.03, 5.82, 6.6, 10, 15, 18.9 s, 40 s each, dt 0.01; probe and runs
//! the same to three digits at dt 0.05), probe error / worst run / their ratio:
//!
//! | ship, table (heel x heave x trim nodes) | probe | runs | runs / probe |
//! |---|---|---|---|
//! | demo (240 x 25 x 11) | 3.23e-4 | 5.05e-4 | 1.56 |
//! | KG 11.85 m | 4.35e-4 | 3.9e-4 | 0.89 |
//! | 72 x 13 x 7, demo KG | 1.39e-2 | 1.35e-2 | 0.97 |
//! | 72 x 13 x 7, KG 11.85 m | 1.53e-2 | 1.21e-2 | 0.79 |
//! | 36 heel nodes | 9.6e-2 | 8.6e-2 | 0.89 |
//! | 240 x 5 x 11 (coarse heave) | 1.33e-3 | 2.72e-3 | 2.05 |
//! | 48 heel nodes | 3.16e-2 | 5.56e-2 | 1.76 |
//! | 240 x 25 x 3 (coarse trim) | 4.0e-2 | 4.6e-2 | 1.15 |
//! | 72 x 5 x 7 | 1.16e-2 | 1.45e-2 | 1.26 |
//!
//! The probe starts at rest, so it moves little in heave, where the load's release kicks
//! the ship: it reads up to 2x low on a table coarse in heave. Hence [`PROBE_FACTOR`] = 40,
//! at least 19.6 times every run's error above. The demo keeps 0.013 (40 x 3.23e-4 is
//! 0.0129); a barrier costs 25-37 ms. A probe that ends before half its duration leaves
//! no early stop (margin 1), and a margin of 1 clears no floor.
//!
//! The floor and margin ([`Barrier`]) depend only on the ship and the sweep's side,
//! capsize angle and dt: built once per sweep and shared by its runs, by the systems of
//! `sample_configurations` and `sweep_breaking_loads`, and by the chunks of a sweep whose
//! caller keeps it ([`sweep_delays_with_barrier`]; the binding keeps one per `System` and
//! side, capsize angle and dt).

use crate::error::{Error, Result};
use crate::model::System;
use crate::statics::start_mech;
use crate::stepper::{
    initial_extra, roll_of, validate_delay, validate_run, Flow, ForceStates, Grid, Mech, Observer, RunSpec, SimState,
    Stepper, Workspace,
};
use nalgebra::Vector3;
use rayon::prelude::*;

#[derive(Debug, Clone, Copy)]
pub struct SweepSpec {
    pub duration: f64,
    pub dt: f64,
    /// +1 or -1: the roll direction away from the load.
    pub side: f64,
    pub capsize_angle: f64,
    /// Stop a run early when its energy proves the outcome final (module docs).
    pub early_stop: bool,
}

impl SweepSpec {
    fn validate(&self) -> Result<()> {
        if !(self.side == 1.0 || self.side == -1.0) {
            return Err(Error::invalid("side", "must be +1 or -1"));
        }
        crate::stepper::check_capsize_angle(self.capsize_angle)
    }
}

/// The spacing of the roll nodes of the energy floor [rad] (0.25 deg).
pub const FLOOR_STEP: f64 = 0.25 * std::f64::consts::PI / 180.0;
/// The early stop needs the energy bound below `(1 - margin)` times the floor, with the
/// margin at least `STOP_MARGIN` (20 times the largest energy error measured on the demo,
/// module docs) and at least [`PROBE_FACTOR`] times the error of the ship's own probe run
/// ([`Barrier::margin`]).
pub const STOP_MARGIN: f64 = 0.013;
/// The margin over the energy error the probe run measures: 40, since the runs of a
/// sweep drifted by up to 2.05 times the probe's error (module docs), so that the margin
/// holds 20 times theirs.
pub const PROBE_FACTOR: f64 = 40.0;
/// The probe's start: its energy over the lower of the two barriers.
pub const PROBE_LEVEL: f64 = 0.5;
/// How long the probe run goes [s of simulated time].
pub const PROBE_DURATION: f64 = 20.0;
/// How often a run looks at its energy bound [s of simulated time]: the stored energy
/// costs a quadratic form over all radiation states (about 0.09 ms for the demo over the
/// upper triangle of P, bound by memory traffic), so not every step. Measured on the
/// 1000-delay demo sweep: checking every 0.25, 0.1, 0.05 s ends the runs 0.14, 0.21,
/// 0.24 s of simulated time earlier (of 12.0 s after the failure, 1-2 %), about what
/// the extra evaluations of V cost; 0.5 s kept.
pub const CHECK_INTERVAL: f64 = 0.5;

/// Why the early stop cannot bound `sys`'s energy: the first force model without an
/// energy bound ([`crate::forces::EnergyRole::Unknown`]), or None.
pub fn energy_blocker(sys: &System) -> Option<String> {
    sys.forces.iter().find_map(|f| match f.energy_role() {
        crate::forces::EnergyRole::Unknown(why) => Some(why),
        _ => None,
    })
}

/// The early stop's barrier of a ship: its energy floor at each roll node, `kappa` and
/// its margin. It depends only on the ship alone (its mass, its force models) and the
/// sweep's side, capsize angle and dt, so it is built once and shared: by every run of a sweep, by
/// systems with the same ship ([`System::with_geometry`], [`System::with_ropes`]), and
/// by the chunks of a sweep that the caller keeps it for ([`sweep_delays_with_barrier`]).
#[derive(Clone)]
pub struct Barrier {
    u_min: f64,
    kappa: f64,
    /// Nodes in `side * roll`, ascending, strictly inside the capsize angles, and the
    /// floor `U*(node) - U_min` at each (only where it was found).
    nodes: Vec<f64>,
    floor: Vec<f64>,
    side: f64,
    capsize_angle: f64,
    dt: f64,
    /// The margin of this ship: `max(STOP_MARGIN, PROBE_FACTOR * probe error)`.
    margin: f64,
    /// The largest energy error of the probe run, relative (NaN when there was none).
    probe_error: f64,
}

impl std::fmt::Debug for Barrier {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Barrier")
            .field("u_min", &self.u_min)
            .field("kappa", &self.kappa)
            .field("nodes", &self.nodes.len())
            .field("side", &self.side)
            .field("capsize_angle", &self.capsize_angle)
            .field("dt", &self.dt)
            .field("margin", &self.margin)
            .field("probe_error", &self.probe_error)
            .finish()
    }
}

impl Barrier {
    /// The energy floor of `sys`'s ship for a sweep of `side`, `capsize_angle` and time
    /// step `dt`, `kappa` and the ship's margin (its probe run, [`Barrier::margin`]); an
    /// error naming the force model without an energy bound.
    pub fn new(sys: &System, side: f64, capsize_angle: f64, dt: f64) -> Result<Self> {
        use crate::forces::EnergyRole;
        SweepSpec { duration: 0.0, dt, side, capsize_angle, early_stop: true }.validate()?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::invalid("dt", format!("must be positive and finite, got {dt}")));
        }
        let mut kappa = 0.0;
        let chol = sys.ship_mass_body.cholesky().ok_or_else(|| {
            Error::invalid("early stop", "the ship's mass matrix (with added mass) is not positive definite")
        })?;
        let l_inv = chol.l().try_inverse().ok_or_else(|| Error::Numerical("singular ship mass matrix".into()))?;
        if let Some(why) = energy_blocker(sys) {
            return Err(Error::invalid("early_stop", format!("{why}; run without the early stop")));
        }
        for f in &sys.forces {
            if let EnergyRole::Storage { epsilon, cog_to_reference } = f.energy_role() {
                // sum eps_i v_i^2 = u^T T^T E T u with v = T u the reference point's velocity:
                // E moved to the COG like a mass matrix
                let g = crate::forces::radiation::transfer_to_cog(
                    &nalgebra::Matrix6::from_diagonal(&epsilon),
                    &cog_to_reference,
                );
                let s = l_inv * g * l_inv.transpose();
                kappa += 0.5 * (s + s.transpose()).symmetric_eigenvalues().max();
            }
        }
        let cap = capsize_angle;
        let n = (cap / FLOOR_STEP).floor() as i64;
        // side * roll = k FLOOR_STEP, strictly inside (-cap, cap); the ship's roll is side times it
        let side_rolls: Vec<f64> = (-n..=n).map(|k| k as f64 * FLOOR_STEP).filter(|r| r.abs() < cap).collect();
        let mut ship_rolls: Vec<f64> = side_rolls.iter().map(|r| side * r).collect();
        ship_rolls.sort_by(f64::total_cmp);
        // a ship alone without a free-floating equilibrium has no floor: its runs stop only
        // when they capsize (as they will)
        let (u_min, eq_pose, found) = match crate::statics::roll_energy_floor_poses(sys, &ship_rolls) {
            Ok(floor) => floor,
            Err(Error::NotConverged { .. } | Error::TableRange { .. } | Error::Numerical(_)) => {
                (0.0, Vector3::zeros(), vec![None; ship_rolls.len()])
            }
            Err(e) => return Err(e),
        };
        // (side * roll, (floor, pose)) where found, ascending
        let mut nodes: Vec<(f64, (f64, Vector3<f64>))> =
            ship_rolls.iter().zip(&found).filter_map(|(r, f)| f.map(|f| (side * r, f))).collect();
        nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
        // the probe starts at rest on the floor, on the side of the equilibrium away from
        // the load, at the first node outwards where the floor reaches PROBE_LEVEL of the
        // lower of the two barriers (the highest floor found on either side), so that it
        // rolls to and fro within them
        let eq = side * eq_pose.y;
        let top = |away: bool| {
            nodes.iter().filter(|n| (n.0 > eq) == away && n.0 != eq).map(|n| n.1 .0 - u_min).fold(0.0, f64::max)
        };
        let level = PROBE_LEVEL * top(true).min(top(false));
        let start = nodes.iter().filter(|n| n.0 > eq).map(|n| n.1).find(|f| f.0 - u_min >= level);
        let probe_error = match start {
            Some((_, pose)) if level > 0.0 => probe_error(sys, &pose, u_min, dt),
            _ => f64::NAN,
        };
        // without a floor on both sides nothing stops early anyway; a probe that could not
        // run leaves no early stop (margin 1: no floor is ever cleared)
        let margin = match (probe_error.is_finite(), level > 0.0) {
            (true, _) => STOP_MARGIN.max(PROBE_FACTOR * probe_error).min(1.0),
            (false, false) => STOP_MARGIN,
            (false, true) => 1.0,
        };
        Ok(Barrier {
            u_min,
            kappa,
            floor: nodes.iter().map(|n| n.1 .0 - u_min).collect(),
            nodes: nodes.iter().map(|n| n.0).collect(),
            side,
            capsize_angle,
            dt,
            margin,
            probe_error,
        })
    }

    /// Whether it was built for `spec`'s side, capsize angle and time step.
    pub fn fits(&self, spec: &SweepSpec) -> bool {
        self.side == spec.side && self.capsize_angle == spec.capsize_angle && self.dt == spec.dt
    }

    /// The margin the early stop keeps below the floor for this ship:
    /// `max(STOP_MARGIN, PROBE_FACTOR * probe_error)` (at most 1, which stops nothing).
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// The largest relative energy error of the probe run ([`probe_error`]; NaN without one).
    pub fn probe_error(&self) -> f64 {
        self.probe_error
    }
}

/// The free ship's `T + U - U_min` (kinetic energy with its added mass, potential above
/// `u_min`), None where the potential is not whole (outside a table's range).
fn mechanical_energy(sys: &System, t: f64, x: &crate::dynamics::FreeState, u_min: f64) -> Option<f64> {
    let kin = crate::dynamics::ship_kinematics_free(t, x);
    let (u, whole) = crate::dynamics::ship_potential(sys, &kin);
    whole.then(|| crate::dynamics::ship_kinetic_energy(sys, &kin) + u - u_min)
}

/// The energy error of `sys`'s ship on its own path: released from rest at `pose`
/// (heave of the COG, roll, pitch) for [`PROBE_DURATION`] at `dt`, the ship alone, its
/// energy budget `T + U - W` (W the work of the non-conservative forces, which the run
/// integrates) would stay constant but for the table's potential being interpolated
/// apart from its wrench and RK4's error. Returns the largest growth of the budget from
/// any time t1 on, over the ship's energy `T + U - U_min` at t1 (a larger ratio than over
/// `E + V`; not below a twentieth of the start's); NaN when the probe ends (a force
/// model's range left, or an error) before half its duration.
pub fn probe_error(sys: &System, pose: &Vector3<f64>, u_min: f64, dt: f64) -> f64 {
    // the load, released, falls clear below (it does not act on the ship)
    let load = Vector3::new(0.0, 0.0, pose.x - 100.0);
    let mut x = crate::statics::free_state_at_rest(pose, &load, &nalgebra::Matrix3::identity());
    let mut e = ForceStates::new(initial_extra(sys, 0.0, &Mech::Free(x)));
    let mut ws = Workspace::new(sys);
    let energy = |t: f64, x: &crate::dynamics::FreeState, e: &[f64]| -> Option<(f64, f64)> {
        let mechanical = mechanical_energy(sys, t, x, u_min)?;
        let work: f64 = sys.work_indices.iter().map(|&i| e[i]).sum();
        Some((mechanical - work, mechanical))
    };
    let Some(first) = energy(0.0, &x, e.values()) else { return f64::NAN };
    let mut rows = vec![first];
    let n = (PROBE_DURATION / dt).round() as usize;
    for k in 0..n {
        let t = k as f64 * dt;
        let Ok(xn) = crate::stepper::step_free(sys, t, &x, &mut e, dt, &mut ws) else { break };
        x = xn;
        let Some(row) = energy(t + dt, &x, e.values()) else { break };
        rows.push(row);
    }
    // a probe that left a force model's range (or failed) before half its duration
    // measured too little
    if rows.len() < n / 2 + 1 {
        return f64::NAN;
    }
    // over the energy at t1, but not below a twentieth of the start's: a drained ship's
    // rounding is no measure of the table
    let least = rows[0].1 / 20.0;
    let mut later = f64::NEG_INFINITY;
    let mut worst: f64 = 0.0;
    for &(budget, mechanical) in rows.iter().rev() {
        later = later.max(budget);
        worst = worst.max((later - budget) / mechanical.max(least));
    }
    worst
}

/// What the early stop needs of a system: its ship's [`Barrier`] and the rows between checks.
#[derive(Clone)]
pub struct Certificate<'s> {
    sys: &'s System,
    barrier: std::sync::Arc<Barrier>,
    /// Rows between checks.
    every: usize,
}

impl std::fmt::Debug for Certificate<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Certificate").field("barrier", &self.barrier).field("every", &self.every).finish()
    }
}

impl<'s> Certificate<'s> {
    /// The energy floor of `sys`'s ship, and `kappa`; an error naming the force model
    /// without an energy bound.
    pub fn new(sys: &'s System, spec: &SweepSpec) -> Result<Self> {
        let barrier = std::sync::Arc::new(Barrier::new(sys, spec.side, spec.capsize_angle, spec.dt)?);
        Ok(Self::with_barrier(sys, spec, barrier))
    }

    fn with_barrier(sys: &'s System, spec: &SweepSpec, barrier: std::sync::Arc<Barrier>) -> Self {
        let every = ((CHECK_INTERVAL / spec.dt).round() as usize).max(1);
        Certificate { sys, barrier, every }
    }

    /// The same certificate for a system with the same ship (another crane geometry or
    /// ropes: [`System::with_geometry`], [`System::with_ropes`]); the barrier is shared.
    fn on<'t>(&self, sys: &'t System) -> Certificate<'t> {
        Certificate { sys, barrier: self.barrier.clone(), every: self.every }
    }

    /// Whether the nodes `range` hold one whose floor is above `bound` (with the margin).
    fn walled(&self, range: std::ops::Range<usize>, bound: f64) -> bool {
        self.barrier.floor[range].iter().any(|&u| u * (1.0 - self.barrier.margin) > bound)
    }

    /// Whether the run may stop at this free-phase row: `roll` is `side * roll`, `top`
    /// the running maximum of it, `t_end` the end of the run.
    fn proves(&self, t: f64, x: &crate::dynamics::FreeState, extra: &[f64], roll: f64, top: f64, t_end: f64) -> bool {
        let (sys, b) = (self.sys, &*self.barrier);
        // a margin of 1 clears no floor, whatever the energy (even a negative one)
        if b.margin >= 1.0 {
            return false;
        }
        let Some(energy) = mechanical_energy(sys, t, x, b.u_min) else { return false };
        let growth = (2.0 * b.kappa * (t_end - t).max(0.0)).exp();
        // nodes above the roll up to the maximum, and below it down to the other capsize angle
        let above = b.nodes.partition_point(|&r| r <= roll)..b.nodes.partition_point(|&r| r <= top);
        let below = 0..b.nodes.partition_point(|&r| r < roll);
        let walls = |e: f64| self.walled(above.clone(), e) && self.walled(below.clone(), e);
        let mechanical = energy * growth;
        if !walls(mechanical) {
            return false; // the stored energy only adds
        }
        walls(mechanical + crate::dynamics::stored_energy(sys, extra) * growth)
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
        if crate::stepper::capsized(roll, self.spec.capsize_angle) {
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
            Mech::Coupled(_) | Mech::Hanging(_) => {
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

/// The early stop's certificate of `sys`, if the spec asks for it.
fn certificate<'s>(sys: &'s System, spec: &SweepSpec) -> Result<Option<Certificate<'s>>> {
    certificate_with(sys, spec, None)
}

/// [`certificate`] on a barrier built before, if it fits `spec` (else a new one).
fn certificate_with<'s>(
    sys: &'s System,
    spec: &SweepSpec,
    kept: Option<&std::sync::Arc<Barrier>>,
) -> Result<Option<Certificate<'s>>> {
    spec.validate()?;
    if !spec.early_stop {
        return Ok(None);
    }
    Ok(Some(match kept.filter(|b| b.fits(spec)) {
        Some(b) => Certificate::with_barrier(sys, spec, b.clone()),
        None => Certificate::new(sys, spec)?,
    }))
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
    let run =
        RunSpec { delay: Some(delays[0]), duration: spec.duration, dt: spec.dt, output_every: 1, record_states: false };
    let n_steps = validate_run(sys, start, &run, true).map_err(|e| name_delay(e, 0))?;
    for (i, &d) in delays.iter().enumerate() {
        validate_delay(start, d, spec.dt).map_err(|e| name_delay(e, i))?;
    }
    let grid = Grid { t0: start.time, dt: spec.dt, n_steps };
    // In time order of their failures; delays beyond the run last.
    let failure = |i: usize| grid.failure_time(Some(delays[i]));
    let mut order: Vec<usize> = (0..delays.len()).collect();
    order.sort_by(|&a, &b| failure(a).unwrap_or(f64::INFINITY).total_cmp(&failure(b).unwrap_or(f64::INFINITY)));
    let n_within = order.iter().take_while(|&&i| failure(i).is_some()).count();
    let mut trunk = Stepper::new(sys, start, grid, None);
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
/// ([first to fail, remaining]), suspended length, and the delay of the second failure.
#[derive(Debug, Clone, Copy)]
pub struct Configuration {
    pub crane_tips: [Vector3<f64>; 2],
    pub hook_length: f64,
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
            let mech = start_mech(&sys).map_err(with_sample)?;
            let start = SimState { time: 0.0, mech, extra: initial_extra(&sys, 0.0, &mech) };
            let cert = cert.as_ref().map(|c| c.on(&sys));
            let out = sweep_delays_with(&sys, &start, &[c.delay], spec, cert.as_ref()).map_err(with_sample)?;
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
            let mut ropes = sys.ropes;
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
            let s = sys.with_geometry(sys.crane_tips, sys.hook_length)?.with_ropes(ropes).map_err(named)?;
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
