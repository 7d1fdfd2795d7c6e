//! Output records of a run: the channels, one row per output time, and the
//! [`Recorder`] that writes them as the stepper reports rows.
//!
//! The record buffer is sized once, with checked arithmetic and a fallible
//! reservation: a run that would record more than [`MAX_RECORD_BYTES`] is an input
//! error, never an abort.

use crate::coordinates::seed_from_coupled;
use crate::dynamics::{
    coupled, coupled_kinematics, energies, free, hanging_rope, q4, ship_kinematics_coupled, ship_kinematics_free, v3,
};
use crate::dynamics::{CoupledState, FreeState};
use crate::error::{Error, Result};
use crate::model::System;
use crate::rotations::{quat_to_matrix, tait_bryan_angles};
use crate::state::Mech;
use crate::stepper::{Flow, Grid, Observer};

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
    ("rope_tensions", 2),
    ("rope_stretch", 2),
    ("rope_slack", 2),
    ("tip_deflection", 6),
    ("strain_energy", 1),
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

/// The record channels that make up a state vector of each phase, in the state's order
/// (`dynamics::coupled`, `dynamics::free`): a record row gives back the exact state.
pub const COUPLED_STATE_CHANNELS: [&str; 8] = [
    "ship_position",
    "ship_quaternion",
    "rope_angles",
    "load_quaternion",
    "ship_velocity",
    "ship_angular_velocity",
    "rope_angle_rates",
    "load_angular_velocity",
];
pub const FREE_STATE_CHANNELS: [&str; 8] = [
    "ship_position",
    "ship_quaternion",
    "load_position",
    "load_quaternion",
    "ship_velocity",
    "ship_angular_velocity",
    "load_velocity",
    "load_angular_velocity",
];

const fn width_of(names: &[&str]) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < names.len() {
        let mut j = 0;
        while j < CHANNELS.len() {
            if same(CHANNELS[j].0, names[i]) {
                n += CHANNELS[j].1;
            }
            j += 1;
        }
        i += 1;
    }
    n
}

// the channel lists and the state layouts agree, checked at compile time
const _: () = assert!(width_of(&COUPLED_STATE_CHANNELS) == crate::dynamics::N_COUPLED);
const _: () = assert!(width_of(&FREE_STATE_CHANNELS) == crate::dynamics::N_FREE);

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
const TENSIONS_AT: usize = channel_offset("rope_tensions");
const SLACK_AT: usize = channel_offset("rope_slack");

const ENERGY_AT: usize = channel_offset("energy");
const STRAIN_AT: usize = channel_offset("strain_energy");

/// The total energy of a record row of `sys` (the four of `energy` and the strain
/// energy: constant for conservative applied forces and undamped ropes) and its energy
/// budget (less the work of the non-conservative ship forces recorded after the
/// channels, [`crate::dynamics::energy_budget`]).
pub fn energy_totals(sys: &System, row: &[f64]) -> (f64, f64) {
    let e = &row[ENERGY_AT..ENERGY_AT + 4];
    let total = e[0] + e[1] + e[2] + e[3] + row[STRAIN_AT];
    let works = &row[RECORD_WIDTH..RECORD_WIDTH + sys.work_indices().len()];
    (total, crate::dynamics::energy_budget(total, works.iter().copied()))
}

fn push(rec: &mut Vec<f64>, v: &[f64]) {
    rec.extend_from_slice(v);
}

/// Width of a record of this system.
pub fn record_width(sys: &System, record_states: bool) -> usize {
    RECORD_WIDTH + sys.work_indices().len() + if record_states { sys.n_extra() } else { 0 }
}

/// The record's tail: work accumulators, then (optionally) all force-model states.
fn push_tail(sys: &System, e: &[f64], record_states: bool, out: &mut Vec<f64>) {
    out.extend(sys.work_indices().iter().map(|&i| e[i]));
    if record_states {
        out.extend_from_slice(e);
    }
}

/// The output record of a coupled state; `tension` from the rates at that state.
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
    // per rope [first, remaining]: the first has failed; the rigid rod does not stretch
    // and is "slack" where it would push (negative tension)
    push(out, &[0.0, tension]);
    push(out, &[f64::NAN, 0.0]);
    push(out, &[f64::NAN, if tension < 0.0 { 1.0 } else { 0.0 }]);
    push(out, &[0.0; 6]);
    push(out, &[0.0]);
    push_tail(sys, e, states, out);
    debug_assert_eq!(out.len() - start, record_width(sys, states));
}

/// The output record of a free state. Rope quantities do not exist: NaN, and the
/// tension is zero.
pub fn record_free(sys: &System, t: f64, x: &FreeState, e: &[f64], states: bool, out: &mut Vec<f64>) {
    record_bodies(sys, t, x, e, states, &[None, None], out)
}

/// The output record of a hanging state (elastic ropes, load on the remaining rope):
/// the free-body record with the rope's tension, stretch, slack flag, tip deflection
/// and strain energy, and its angles alpha, beta relative to the ship (eq. 2.9, from
/// the rope's direction; their rates and the relative load angles NaN).
pub fn record_hanging(sys: &System, t: f64, x: &FreeState, e: &[f64], states: bool, out: &mut Vec<f64>) -> Result<()> {
    let rope = hanging_rope(sys, t, x)?;
    record_bodies(sys, t, x, e, states, &[None, Some(rope)], out);
    Ok(())
}

/// The phase flag of a two-rope row (`phase` channel: 0 on the remaining rope, 1 free).
pub const TANDEM_PHASE: f64 = 2.0;

/// The output record of a two-rope state ([`crate::tandem`]): the free-body record with
/// both ropes (`rope_tensions`, `rope_stretch`, `rope_slack`, `tip_deflection` of each;
/// `rope_tension`, `rope_angles` of the remaining one; `strain_energy` of both). Elastic
/// ropes from their elements; rigid ones with `tensions` (from the rates there; NaN when
/// not known yet, [`Recorder`] fills them in), no stretch, slack where the rod would push.
pub fn record_tandem(
    sys: &System,
    t: f64,
    x: &FreeState,
    e: &[f64],
    states: bool,
    tensions: [f64; 2],
    out: &mut Vec<f64>,
) -> Result<()> {
    let ropes = if sys.elastic() {
        let kin = ship_kinematics_free(t, x);
        let (ship, load) = crate::dynamics::body_motions(&kin, x);
        crate::tandem::elastic_ropes(sys, &ship, &load)?
    } else {
        let kin = ship_kinematics_free(t, x);
        let (ship, load) = crate::dynamics::body_motions(&kin, x);
        [0, 1].map(|i| {
            let tip = sys.crane_tips()[i];
            let d = (load.position + load.rotation * sys.eyes()[i]) - (ship.position + kin.rotation * tip);
            crate::rope::RopeForce {
                tension: tensions[i],
                stretch: 0.0,
                direction: d / d.norm(),
                tip_deflection: nalgebra::Vector3::zeros(),
                ship_point: tip,
                strain_energy: 0.0,
            }
        })
    };
    record_bodies(sys, t, x, e, states, &[Some(ropes[0]), Some(ropes[1])], out);
    Ok(())
}

fn record_bodies(
    sys: &System,
    t: f64,
    x: &FreeState,
    e: &[f64],
    states: bool,
    ropes: &[Option<crate::rope::RopeForce>; 2],
    out: &mut Vec<f64>,
) {
    use free::*;
    let ship = ship_kinematics_free(t, x);
    let r_el = quat_to_matrix(&q4(x, LOAD_QUAT));
    let a_s = tait_bryan_angles(&ship.rotation);
    let (lp, lv, lw) = (v3(x, LOAD_POS), v3(x, LOAD_VEL), v3(x, LOAD_OMEGA));
    let start = out.len();
    let rope = ropes[1].as_ref();
    let phase = match (&ropes[0], rope) {
        (Some(_), _) => TANDEM_PHASE,
        (None, Some(_)) => 0.0,
        (None, None) => 1.0,
    };
    push(out, &[t, phase]);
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
    match rope {
        Some(r) => {
            // R_SR e_z points from the hook up to the tip (eq. 2.10)
            let w = -(ship.rotation.transpose() * r.direction);
            push(out, &[(-w.y).clamp(-1.0, 1.0).asin(), w.x.atan2(w.z), f64::NAN, f64::NAN]);
            push(out, &[r.tension]);
        }
        None => {
            push(out, &[f64::NAN; 4]);
            push(out, &[0.0]);
        }
    }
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
    // a rigid rod is slack where it would push
    let slack = |r: &crate::rope::RopeForce| if r.slack() || r.tension < 0.0 { 1.0 } else { 0.0 };
    match (&ropes[0], rope) {
        (Some(f), Some(r)) => {
            push(out, &[f.tension, r.tension]);
            push(out, &[f.stretch, r.stretch]);
            push(out, &[slack(f), slack(r)]);
            push(out, f.tip_deflection.as_slice());
            push(out, r.tip_deflection.as_slice());
            push(out, &[f.strain_energy + r.strain_energy]);
        }
        (_, Some(r)) => {
            push(out, &[0.0, r.tension]);
            push(out, &[f64::NAN, r.stretch]);
            push(out, &[f64::NAN, if r.slack() { 1.0 } else { 0.0 }]);
            push(out, &[0.0, 0.0, 0.0]);
            push(out, r.tip_deflection.as_slice());
            push(out, &[r.strain_energy]);
        }
        (_, None) => {
            push(out, &[0.0, 0.0]);
            push(out, &[f64::NAN; 4]);
            push(out, &[0.0; 7]);
        }
    }
    push_tail(sys, e, states, out);
    debug_assert_eq!(out.len() - start, record_width(sys, states));
}

/// The output record of any state (rigid rows without their tension: NaN).
pub fn record(sys: &System, t: f64, mech: &Mech, e: &[f64], states: bool, out: &mut Vec<f64>) -> Result<()> {
    match mech {
        Mech::Coupled(x) => record_coupled(sys, t, x, e, states, f64::NAN, out),
        Mech::Free(x) => record_free(sys, t, x, e, states, out),
        Mech::Hanging(x) => record_hanging(sys, t, x, e, states, out)?,
        Mech::Tandem(x) => record_tandem(sys, t, x, e, states, [f64::NAN; 2], out)?,
    }
    Ok(())
}

/// The most a single run may record [bytes]: 8 GiB.
pub const MAX_RECORD_BYTES: usize = 8 << 30;

/// Writes every `output_every`-th row (and the last) and the record at the failure.
pub struct Recorder<'s> {
    sys: &'s System,
    grid: Grid,
    output_every: usize,
    record_states: bool,
    /// Row-major, [`record_width`] values a row.
    pub records: Vec<f64>,
    /// The coupled-side record at the second failure, if it happened.
    pub at_failure: Option<Vec<f64>>,
    /// Where the tension of the last written coupled row goes.
    pending_tension: Option<usize>,
    /// (time, the first rope's tension just before) of the first failure, if the run had it.
    pub first_failure: Option<(f64, f64)>,
    /// Stop the run at the first row with |roll| at or beyond this angle [rad] (capsize).
    pub capsize_angle: Option<f64>,
    /// The time of that row, if the run stopped there.
    pub capsize_time: Option<f64>,
}

impl<'s> Recorder<'s> {
    /// A recorder for a run on `grid`; reserves its whole buffer up front.
    pub fn new(sys: &'s System, grid: Grid, output_every: usize, record_states: bool) -> Result<Self> {
        let width = record_width(sys, record_states);
        let rows = (grid.n_steps / output_every).checked_add(2);
        let values = rows.and_then(|r| r.checked_mul(width));
        let bytes = values.and_then(|v| v.checked_mul(std::mem::size_of::<f64>()));
        let too_many = |what: String| {
            Error::invalid(
                "duration",
                format!(
                    "= {} s at dt = {} s gives {} output rows of {width} values ({what}), more than a run may \
                     record ({} GiB): record every k-th step (output_every), or shorten the run",
                    grid.n_steps as f64 * grid.dt,
                    grid.dt,
                    grid.n_steps / output_every + 1,
                    MAX_RECORD_BYTES >> 30
                ),
            )
        };
        let bytes = match bytes {
            Some(b) if b <= MAX_RECORD_BYTES => b,
            Some(b) => return Err(too_many(format!("{:.3e} bytes", b as f64))),
            None => return Err(too_many("more bytes than the address space".into())),
        };
        let mut records = Vec::new();
        records.try_reserve_exact(bytes / std::mem::size_of::<f64>()).map_err(|_| {
            Error::invalid(
                "duration",
                format!(
                    "= {} s at dt = {} s needs {:.3e} bytes of records, which this machine cannot allocate: \
                     record every k-th step (output_every), or shorten the run",
                    grid.n_steps as f64 * grid.dt,
                    grid.dt,
                    bytes as f64
                ),
            )
        })?;
        Ok(Recorder {
            sys,
            grid,
            output_every,
            record_states,
            records,
            at_failure: None,
            first_failure: None,
            pending_tension: None,
            capsize_angle: None,
            capsize_time: None,
        })
    }
}

impl Observer for Recorder<'_> {
    fn row(&mut self, k: usize, t: f64, mech: &Mech, extra: &[f64]) -> Result<Flow> {
        self.pending_tension = None;
        // the capsize row is always written: the run ends there
        let capsized = self.capsize_angle.is_some_and(|a| crate::state::capsized(crate::state::roll_of(mech), a));
        if capsized || k.is_multiple_of(self.output_every) || k == self.grid.n_steps {
            match mech {
                Mech::Coupled(x) => {
                    self.pending_tension = Some(self.records.len() + TENSION_AT);
                    record_coupled(self.sys, t, x, extra, self.record_states, f64::NAN, &mut self.records);
                }
                Mech::Free(x) => record_free(self.sys, t, x, extra, self.record_states, &mut self.records),
                Mech::Hanging(x) => record_hanging(self.sys, t, x, extra, self.record_states, &mut self.records)?,
                Mech::Tandem(x) => {
                    if !self.sys.elastic() {
                        self.pending_tension = Some(self.records.len() + TENSION_AT);
                    }
                    record_tandem(self.sys, t, x, extra, self.record_states, [f64::NAN; 2], &mut self.records)?
                }
            }
        }
        if capsized {
            self.capsize_time = Some(t);
            return Ok(Flow::Stop);
        }
        Ok(Flow::Continue)
    }

    fn tension(&mut self, tension: f64) {
        if let Some(i) = self.pending_tension.take() {
            self.records[i] = tension;
            let row = i - TENSION_AT;
            self.records[row + TENSIONS_AT + 1] = tension;
            self.records[row + SLACK_AT + 1] = if tension < 0.0 { 1.0 } else { 0.0 };
        }
    }

    fn tensions(&mut self, tensions: [f64; 2]) {
        if let Some(i) = self.pending_tension {
            let row = i - TENSION_AT;
            self.records[row + TENSIONS_AT] = tensions[0];
            self.records[row + SLACK_AT] = if tensions[0] < 0.0 { 1.0 } else { 0.0 };
        }
        self.tension(tensions[1]);
    }

    fn first_failure(&mut self, t: f64, tension: f64) {
        self.first_failure = Some((t, tension));
    }

    fn failure(&mut self, t: f64, mech: &Mech, extra: &[f64], tension: f64) {
        let mut r = Vec::with_capacity(record_width(self.sys, self.record_states));
        match mech {
            Mech::Coupled(x) => record_coupled(self.sys, t, x, extra, self.record_states, tension, &mut r),
            // the rope force of a state that has just been stepped to: it evaluated there
            Mech::Hanging(x) | Mech::Free(x) | Mech::Tandem(x) => {
                if record_hanging(self.sys, t, x, extra, self.record_states, &mut r).is_err() {
                    r.clear();
                    record_free(self.sys, t, x, extra, self.record_states, &mut r);
                }
            }
        }
        self.at_failure = Some(r);
    }
}
