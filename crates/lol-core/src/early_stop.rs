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
//! roll ([`crate::early_stop::roll_energy_floor`], on nodes every [`FLOOR_STEP`]). So once
//! that bound, increased by the ship's margin ([`Barrier::margin`]), is below `U*(phi_u) - U_min`
//! at a node `phi_u` between the present roll and the running maximum, and below it at
//! a node between the present roll and the capsize angle on the other side, the roll
//! stays between the two nodes for the rest of the run: `roll_max`, its time and
//! `capsized` are final. The margin covers what the proof does not: RK4's error and the
//! table's potential being interpolated apart from its wrench. Checked every
//! [`CHECK_INTERVAL`] of simulated time; a model without an energy bound
//! ([`crate::forces::EnergyRole::Unknown`]) refuses the early stop with its reason.
//!
//! The margin must exceed those errors on every ship, and they depend on the table: a
//! coarse table interpolates its potential further apart from its wrench. So it is the
//! larger of [`STOP_MARGIN`], 20 times the largest budget error of the demo's runs, and
//! [`PROBE_FACTOR`] times the ship's own error measured by a probe run
//! ([`probe_error`]: the ship alone released from rest on its floor, on the side away
//! from the load, where the floor is [`PROBE_LEVEL`] of the lower barrier, for
//! [`PROBE_DURATION`] at the sweep's dt); at most 1, which stops nothing. The probe starts
//! at rest and moves little in heave, where the load's release kicks the ship, so it can
//! read low on a table coarse in heave: the factor covers the largest ratio of a run's
//! error to its probe's found on such tables. A probe that ends before half its duration
//! leaves no early stop (margin 1). The measurements behind both constants are in
//! `benches/early_stop_margin.md`; two tests of `tests/test_early_stop.py` guard them
//! (the stop margin covers 20 times the demo's energy errors; a coarse table gets the
//! margin its own energy error needs).
//!
//! The floor and margin ([`Barrier`]) depend only on the ship and the sweep's side,
//! capsize angle and dt: built once per sweep and shared by its runs, by the systems of
//! `sample_configurations` and `sweep_breaking_loads`, and by the chunks of a sweep whose
//! caller keeps it ([`crate::sweep::sweep_delays_with_barrier`]; the binding keeps one per `System` and
//! side, capsize angle and dt).

use crate::error::{Error, Result};
use crate::forces::ShipKinematics;
use crate::integrator::{ForceStates, Workspace};
use crate::model::System;
use crate::rotations::tait_bryan_matrix;
use crate::state::{initial_extra, Mech};
use crate::statics::{static_pose, Newton, Support};
use crate::sweep::SweepSpec;
use nalgebra::Vector3;

/// The spacing of the roll nodes of the energy floor [rad] (0.25 deg).
pub const FLOOR_STEP: f64 = 0.25 * std::f64::consts::PI / 180.0;

/// The early stop needs the energy bound below `(1 - margin)` times the floor, with the
/// margin at least `STOP_MARGIN` (20 times the largest energy error of the demo's runs,
/// `benches/early_stop_margin.md`) and at least [`PROBE_FACTOR`] times the error of the ship's own probe run
/// ([`Barrier::margin`]).
pub const STOP_MARGIN: f64 = 0.013;

/// The margin over the energy error the probe run measures: the runs of a sweep drift by
/// up to about twice their probe's error (`benches/early_stop_margin.md`), so 40 holds 20
/// times theirs.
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

/// The floor of the ship's potential energy at fixed roll, for the early stop of a sweep
/// (`sweep.rs`): at each of `rolls` (ascending) the least potential energy of the ship
/// alone (gravity and its conservative force models, [`crate::dynamics::ship_potential`])
/// over heave and pitch, where the vertical force and the pitch moment vanish (Newton on
/// heave and pitch with the roll held, continued outwards from the free-floating
/// equilibrium, each roll from the last). None from the first roll outwards where that
/// does not converge or the potential is not whole (a table's range). Also the potential
/// at the equilibrium. A local minimum over the heave and pitch reached by continuation:
/// the global one within the table's range for a ship with one upright equilibrium.
pub fn roll_energy_floor(sys: &System, rolls: &[f64]) -> Result<(f64, Vec<Option<f64>>)> {
    let (u_min, _, found) = roll_energy_floor_poses(sys, rolls)?;
    Ok((u_min, found.into_iter().map(|f| f.map(|(u, _)| u)).collect()))
}

/// The floor's poses: [`roll_energy_floor`] with the free-floating equilibrium's pose and
/// the pose of each floor value (heave of the COG, roll, pitch).
pub type FloorPoses = (f64, Vector3<f64>, Vec<Option<(f64, Vector3<f64>)>>);

/// [`roll_energy_floor`] with the poses ([`FloorPoses`]). The rolls must be finite and
/// strictly ascending.
pub fn roll_energy_floor_poses(sys: &System, rolls: &[f64]) -> Result<FloorPoses> {
    if rolls.iter().any(|r| !r.is_finite()) || rolls.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::invalid("rolls", "must be finite and strictly ascending"));
    }
    let potential = |p: &Vector3<f64>| -> Option<f64> {
        let kin = ShipKinematics {
            time: 0.0,
            position: Vector3::new(0.0, 0.0, p.x),
            rotation: tait_bryan_matrix(p.y, p.z, 0.0),
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
        };
        let (u, whole) = crate::dynamics::ship_potential(sys, &kin);
        whole.then_some(u)
    };
    let eq = static_pose(sys, Support::ShipAlone, None)?;
    let u_min = potential(&eq).ok_or_else(|| {
        Error::invalid("early stop", "the ship's potential energy is not whole at its free-floating equilibrium")
    })?;
    let newton = Newton::new(sys, Support::ShipAlone);
    let mut out = vec![None; rolls.len()];
    let split = rolls.partition_point(|&r| r < eq.y);
    let up: Vec<usize> = (split..rolls.len()).collect();
    let down: Vec<usize> = (0..split).rev().collect();
    for side in [up, down] {
        let mut guess = eq;
        for i in side {
            guess.y = rolls[i];
            let Ok((p, _, true)) = newton.solve(guess, &[0, 2]) else { break };
            let Some(u) = potential(&p) else { break };
            out[i] = Some((u, p));
            guess = p;
        }
    }
    Ok((u_min, eq, out))
}

/// Why the early stop cannot bound `sys`'s energy: the first force model without an
/// energy bound ([`crate::forces::EnergyRole::Unknown`]), or None.
pub fn energy_blocker(sys: &System) -> Option<String> {
    sys.forces().iter().find_map(|f| match f.energy_role() {
        crate::forces::EnergyRole::Unknown(why) => Some(why),
        _ => None,
    })
}

/// The early stop's barrier of a ship: its energy floor at each roll node, `kappa` and
/// its margin. It depends only on the ship alone (its mass, its force models) and the
/// sweep's side, capsize angle and dt, so it is built once and shared: by every run of a sweep, by
/// systems with the same ship ([`System::with_geometry`], [`System::with_ropes`]), and
/// by the chunks of a sweep that the caller keeps it for ([`crate::sweep::sweep_delays_with_barrier`]).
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
        SweepSpec { first_failure: None, duration: 0.0, dt, side, capsize_angle, early_stop: true }.validate()?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::invalid("dt", format!("must be positive and finite, got {dt}")));
        }
        let mut kappa = 0.0;
        let chol = sys.ship_mass_body().cholesky().ok_or_else(|| {
            Error::invalid("early stop", "the ship's mass matrix (with added mass) is not positive definite")
        })?;
        let l_inv = chol.l().try_inverse().ok_or_else(|| Error::Numerical("singular ship mass matrix".into()))?;
        if let Some(why) = energy_blocker(sys) {
            return Err(Error::invalid("early_stop", format!("{why}; run without the early stop")));
        }
        for f in sys.forces() {
            if let EnergyRole::Storage { epsilon, cog_to_reference } = f.energy_role() {
                // sum eps_i v_i^2 = u^T T^T E T u with v = T u the reference point's velocity:
                // E moved to the COG like a mass matrix
                let g = crate::mass::transfer_to_cog(&nalgebra::Matrix6::from_diagonal(&epsilon), &cog_to_reference);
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
        let (u_min, eq_pose, found) = match crate::early_stop::roll_energy_floor_poses(sys, &ship_rolls) {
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

/// The early stop's barriers built so far for one ship, one per side, capsize angle and
/// dt ([`Barrier::fits`]), shared between threads: a caller that sweeps in chunks (the
/// binding keeps one per `System`) solves for each floor once.
#[derive(Debug, Default)]
pub struct BarrierCache {
    kept: std::sync::Mutex<Vec<std::sync::Arc<Barrier>>>,
}

impl BarrierCache {
    /// The barrier kept for `spec`'s side, capsize angle and dt, if any.
    pub fn get(&self, spec: &SweepSpec) -> Option<std::sync::Arc<Barrier>> {
        self.kept.lock().ok().and_then(|b| b.iter().find(|b| b.fits(spec)).cloned())
    }

    /// Keeps `barrier` for later sweeps (once).
    pub fn keep(&self, barrier: &std::sync::Arc<Barrier>) {
        if let Ok(mut kept) = self.kept.lock() {
            if !kept.iter().any(|k| std::sync::Arc::ptr_eq(k, barrier)) {
                kept.push(barrier.clone());
            }
        }
    }

    /// The barrier kept for `spec`, else one built for `sys`'s ship and kept.
    pub fn get_or_build(&self, sys: &System, spec: &SweepSpec) -> Result<std::sync::Arc<Barrier>> {
        if let Some(b) = self.get(spec) {
            return Ok(b);
        }
        let b = std::sync::Arc::new(Barrier::new(sys, spec.side, spec.capsize_angle, spec.dt)?);
        self.keep(&b);
        Ok(b)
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
        Some((crate::dynamics::energy_budget(mechanical, sys.work_indices().iter().map(|&i| e[i])), mechanical))
    };
    let Some(first) = energy(0.0, &x, e.values()) else { return f64::NAN };
    let mut rows = vec![first];
    let n = (PROBE_DURATION / dt).round() as usize;
    for k in 0..n {
        let t = k as f64 * dt;
        let Ok(xn) = crate::integrator::step_free(sys, t, &x, &mut e, dt, &mut ws) else { break };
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
    pub(crate) every: usize,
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

    pub(crate) fn with_barrier(sys: &'s System, spec: &SweepSpec, barrier: std::sync::Arc<Barrier>) -> Self {
        let every = ((CHECK_INTERVAL / spec.dt).round() as usize).max(1);
        Certificate { sys, barrier, every }
    }

    /// The same certificate for a system with the same ship (another crane geometry or
    /// ropes: [`System::with_geometry`], [`System::with_ropes`]); the barrier is shared.
    pub(crate) fn on<'t>(&self, sys: &'t System) -> Certificate<'t> {
        Certificate { sys, barrier: self.barrier.clone(), every: self.every }
    }

    /// Whether the nodes `range` hold one whose floor is above `bound` (with the margin).
    fn walled(&self, range: std::ops::Range<usize>, bound: f64) -> bool {
        self.barrier.floor[range].iter().any(|&u| u * (1.0 - self.barrier.margin) > bound)
    }

    /// Whether the run may stop at this free-phase row: `roll` is `side * roll`, `top`
    /// the running maximum of it, `t_end` the end of the run.
    pub(crate) fn proves(
        &self,
        t: f64,
        x: &crate::dynamics::FreeState,
        extra: &[f64],
        roll: f64,
        top: f64,
        t_end: f64,
    ) -> bool {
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

/// The early stop's certificate of `sys`, if the spec asks for it.
pub(crate) fn certificate<'s>(sys: &'s System, spec: &SweepSpec) -> Result<Option<Certificate<'s>>> {
    certificate_with(sys, spec, None)
}

/// [`certificate`] on a barrier built before, if it fits `spec` (else a new one).
pub(crate) fn certificate_with<'s>(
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
