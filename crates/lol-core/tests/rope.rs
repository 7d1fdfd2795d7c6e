//! Elastic ropes and compliant crane tips (`lol_core::rope`): analytic checks (the
//! spring-mass frequency, the drop of a slack load onto its rope, the series stiffness
//! of rope and tip), conservation of energy (with strain energy) and momentum, the
//! convergence to the rigid model, and failure by tension at the analytic time.

use lol_core::dynamics::{free, FreeState};
use lol_core::forces::{ShipForce, ShipKinematics, Wrench};
use lol_core::model::{RigidBody, Rope, System, REMAINING_ROPE};
use lol_core::records::{channel_offset, record_width};
use lol_core::rope::{rope_force, BodyMotion};
use lol_core::rotations::matrix_to_quat;
use lol_core::samples::sweep_breaking_loads;
use lol_core::state::{initial_extra, Mech, SimState};
use lol_core::statics::{static_state, static_state_elastic, Support};
use lol_core::stepper::{run, RunSpec};
use lol_core::sweep::{sweep_delays, SweepSpec};
use lol_core::test_case::dissertation_system;
use lol_core::Error;
use nalgebra::{Matrix3, Vector3};
use std::sync::Arc;

const G: f64 = 9.81;
const M_LOAD: f64 = 1.2e6;
const L: f64 = 14.89;
const EA: f64 = 4.0e8;
const FALLS: u32 = 4;

/// Holds the ship up against its weight (a crane on firm ground).
struct Foundation(f64);

impl ShipForce for Foundation {
    fn name(&self) -> &str {
        "foundation"
    }
    fn wrench(&self, _kin: &ShipKinematics, _s: &[f64], _r: &mut [f64]) -> lol_core::Result<Wrench> {
        Ok(Wrench { force: Vector3::new(0.0, 0.0, self.0), moment: Vector3::zeros() })
    }
}

fn elastic(ea: f64, falls: u32, tip: Option<Matrix3<f64>>) -> Rope {
    Rope { ea: Some(ea), falls, tip_stiffness: tip, ..Rope::RIGID }
}

/// A load (eye at its COG) on a crane of a ship so heavy that it does not move.
fn fixed_crane(gravity: f64, rope: Rope) -> System {
    let ship_mass = 1e16;
    let ship = RigidBody::new("ship", ship_mass, Matrix3::from_diagonal(&Vector3::new(1e19, 1e19, 1e19))).unwrap();
    let load = RigidBody::new("load", M_LOAD, Matrix3::from_diagonal(&Vector3::new(2.7e6, 2.0e7, 2.2e7))).unwrap();
    let forces: Vec<Arc<dyn ShipForce>> = vec![Arc::new(Foundation(ship_mass * gravity))];
    System::new(
        ship,
        load,
        [Vector3::new(-10.0, 0.0, 40.0), Vector3::new(0.0, 0.0, 40.0)],
        [Vector3::new(-10.0, 0.0, 0.0), Vector3::zeros()],
        L,
        gravity,
        forces,
    )
    .unwrap()
    .with_ropes([rope, rope])
    .unwrap()
}

/// The load plumb below the remaining tip, its eye `below` under the tip, moving at `vz`.
fn hanging_at(sys: &System, below: f64, vz: f64) -> SimState {
    let mut x = FreeState::zeros();
    x.fixed_rows_mut::<4>(free::SHIP_QUAT).copy_from_slice(&matrix_to_quat(&Matrix3::identity()));
    x.fixed_rows_mut::<4>(free::LOAD_QUAT).copy_from_slice(&matrix_to_quat(&Matrix3::identity()));
    let cog = sys.crane_tips()[REMAINING_ROPE] - Vector3::new(0.0, 0.0, below) - sys.eyes()[REMAINING_ROPE];
    x.fixed_rows_mut::<3>(free::LOAD_POS).copy_from(&cog);
    x[free::LOAD_VEL + 2] = vz;
    let mech = Mech::Hanging(x);
    SimState { time: 0.0, mech, extra: initial_extra(sys, 0.0, &mech) }
}

fn column(records: &[f64], sys: &System, name: &str, k: usize) -> Vec<f64> {
    let w = record_width(sys, false);
    let at = channel_offset(name) + k;
    records.chunks(w).map(|r| r[at]).collect()
}

fn spec(duration: f64, dt: f64) -> RunSpec {
    RunSpec { first_failure: None, delay: None, duration, dt, output_every: 1, record_states: false }
}

/// Times where `y` crosses zero upwards, by linear interpolation.
fn up_crossings(t: &[f64], y: &[f64]) -> Vec<f64> {
    (1..y.len())
        .filter(|&i| y[i - 1] < 0.0 && y[i] >= 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]))
        .collect()
}

fn measured_omega(sys: &System, start: &SimState, duration: f64, dt: f64, z_eq: f64) -> f64 {
    let out = run(sys, start, &spec(duration, dt)).unwrap();
    let t = column(&out.records, sys, "time", 0);
    let z: Vec<f64> = column(&out.records, sys, "load_position", 2).iter().map(|z| z - z_eq).collect();
    let c = up_crossings(&t, &z);
    assert!(c.len() >= 5, "{} crossings", c.len());
    let period = (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64;
    2.0 * std::f64::consts::PI / period
}

#[test]
fn a_hanging_load_oscillates_at_sqrt_k_over_m() {
    let sys = fixed_crane(G, elastic(EA, FALLS, None));
    let k = FALLS as f64 * EA / L;
    let w = M_LOAD * G;
    let static_below = L + w / k;
    let start = hanging_at(&sys, static_below + 0.3 * w / k, 0.0); // taut all the time
    let omega = measured_omega(&sys, &start, 6.0, 1e-3, sys.crane_tips()[1].z - static_below);
    let exact = (k / M_LOAD).sqrt();
    assert!((omega / exact - 1.0).abs() < 1e-5, "omega {omega} vs sqrt(k/m) {exact}");
}

#[test]
fn a_compliant_tip_acts_in_series_with_the_rope() {
    // a tip of vertical stiffness equal to the rope's halves the stiffness
    let k = FALLS as f64 * EA / L;
    let tip = Matrix3::from_diagonal(&Vector3::new(3.0 * k, 2.0 * k, k));
    let sys = fixed_crane(G, elastic(EA, FALLS, Some(tip)));
    let w = M_LOAD * G;
    let k_eff = 1.0 / (1.0 / k + 1.0 / k);
    // static: the tip deflects w / k_tip down, the rope stretches w / k
    let static_below = L + w / k + w / k;
    let start = hanging_at(&sys, static_below + 0.3 * w / k_eff, 0.0);
    let omega = measured_omega(&sys, &start, 8.0, 1e-3, sys.crane_tips()[1].z - static_below);
    let exact = (k_eff / M_LOAD).sqrt();
    assert!((omega / exact - 1.0).abs() < 1e-5, "omega {omega} vs sqrt(k_eff/m) {exact}");
}

#[test]
fn the_tip_deflection_solves_the_tip_equilibrium_for_a_full_stiffness() {
    // off-diagonal tip stiffness: the tip also deflects sideways; the eye hangs plumb
    // below the deflected tip and the rope carries the weight exactly
    let k = FALLS as f64 * EA / L;
    let tip = Matrix3::new(2.0, 0.4, -0.3, 0.4, 1.5, 0.5, -0.3, 0.5, 1.2) * k;
    let sys = fixed_crane(G, elastic(EA, FALLS, Some(tip)));
    let w = M_LOAD * G;
    let d = tip.try_inverse().unwrap() * Vector3::new(0.0, 0.0, -w);
    let eye = sys.crane_tips()[1] + d - Vector3::new(0.0, 0.0, L + w / k);
    let ship = BodyMotion {
        position: Vector3::zeros(),
        rotation: Matrix3::identity(),
        velocity: Vector3::zeros(),
        omega: Vector3::zeros(),
    };
    let load = BodyMotion { position: eye, ..ship };
    let f = rope_force(&sys, REMAINING_ROPE, &ship, &load).unwrap();
    assert!((f.tension / w - 1.0).abs() < 1e-12, "tension {} vs weight {w}", f.tension);
    assert!((f.tip_deflection - d).norm() < 1e-12 * d.norm(), "{:?} vs {d:?}", f.tip_deflection);
    assert!((f.direction - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
    let strain = 0.5 * k * (w / k).powi(2) + 0.5 * d.dot(&(tip * d));
    assert!((f.strain_energy / strain - 1.0).abs() < 1e-12);
    // and the series formula to first order: 1/k_eff = 1/k + u^T K^-1 u
    let u = Vector3::z();
    let series = 1.0 / (1.0 / k + u.dot(&(tip.try_inverse().unwrap() * u)));
    let drop = (sys.crane_tips()[1].z - L) - eye.z;
    assert!((w / drop / series - 1.0).abs() < 1e-12, "{} vs {series}", w / drop);
}

#[test]
fn a_slack_load_dropped_onto_its_rope_peaks_at_w_plus_sqrt_w2_plus_2kwh() {
    let sys = fixed_crane(G, elastic(EA, FALLS, None));
    let k = FALLS as f64 * EA / L;
    let w = M_LOAD * G;
    for h in [0.05, 0.5] {
        let start = hanging_at(&sys, L - h, 0.0);
        let out = run(&sys, &start, &spec(1.0, 1e-4)).unwrap();
        let tension = column(&out.records, &sys, "rope_tension", 0);
        let slack = column(&out.records, &sys, "rope_slack", 1);
        assert_eq!(slack[0], 1.0, "slack at the start");
        assert_eq!(tension[0], 0.0);
        let peak = tension.iter().cloned().fold(0.0, f64::max);
        let exact = w + (w * w + 2.0 * k * w * h).sqrt();
        assert!((peak / exact - 1.0).abs() < 1e-5, "h = {h}: peak {peak:.6e} vs {exact:.6e}");
    }
}

/// Momentum of ship and load (E).
fn momentum(sys: &System, rec: &[f64]) -> Vector3<f64> {
    let v = |name: &str| {
        let a = channel_offset(name);
        Vector3::new(rec[a], rec[a + 1], rec[a + 2])
    };
    v("ship_velocity") * sys.ship().mass() + v("load_velocity") * sys.load().mass()
}

#[test]
fn momentum_is_conserved_without_gravity_through_slack_and_snap() {
    let ship = RigidBody::new("ship", 2.21e7, Matrix3::from_diagonal(&Vector3::new(3.4e9, 3.3e10, 3.3e10))).unwrap();
    let load = RigidBody::new("load", M_LOAD, Matrix3::from_diagonal(&Vector3::new(2.7e6, 2.0e7, 2.2e7))).unwrap();
    let tip = Matrix3::new(2.0, 0.4, -0.3, 0.4, 1.5, 0.5, -0.3, 0.5, 1.2) * 1e8;
    let rope = Rope { damping: 2e6, ..elastic(EA, FALLS, Some(tip)) };
    let sys = System::new(
        ship,
        load,
        [Vector3::new(-3.34, 32.92, 41.58), Vector3::new(-15.98, 32.92, 41.58)],
        [Vector3::new(6.32, 0.0, 2.92), Vector3::new(-6.32, 0.0, 2.92)],
        L,
        0.0,
        vec![],
    )
    .unwrap()
    .with_ropes([rope, rope])
    .unwrap();
    let mut start = hanging_at(&sys, L + 0.2, -1.5);
    if let Mech::Hanging(x) = &mut start.mech {
        x[free::LOAD_POS] += 1.0;
        x[free::LOAD_OMEGA] = 0.05;
        x[free::SHIP_OMEGA + 1] = 0.01;
        x[free::SHIP_VEL] = 0.3;
    }
    let out = run(&sys, &start, &spec(30.0, 2e-3)).unwrap();
    let w = record_width(&sys, false);
    let p0 = momentum(&sys, &out.records[..w]);
    let slack = column(&out.records, &sys, "rope_slack", 1);
    let went_slack = slack.iter().position(|&s| s == 1.0).expect("the rope goes slack");
    assert_eq!(slack[0], 0.0);
    assert!(slack[went_slack..].contains(&0.0), "and snaps taut again");
    for rec in out.records.chunks(w) {
        let p = momentum(&sys, rec);
        assert!((p - p0).norm() <= 1e-12 * p0.norm().max(M_LOAD), "momentum {p:?} vs {p0:?}");
    }
}

/// The dissertation's test case with elastic ropes (linear hydrostatics).
fn test_case_elastic(ea: f64, tip: Option<Matrix3<f64>>, damping: f64) -> System {
    let rope = Rope { damping, ..elastic(ea, FALLS, tip) };
    dissertation_system(G, true).with_ropes([rope, rope]).unwrap()
}

fn elastic_start(sys: &System) -> SimState {
    let (x, _) = static_state_elastic(sys, Support::BothRopes, None).unwrap();
    let mech = Mech::Hanging(x);
    SimState { time: 0.0, mech, extra: initial_extra(sys, 0.0, &mech) }
}

/// The largest deviation of the total energy (with strain energy) from its start.
fn energy_drift(sys: &System, start: &SimState, duration: f64, dt: f64) -> f64 {
    let out = run(sys, start, &spec(duration, dt)).unwrap();
    let w = record_width(sys, false);
    let (e, s) = (channel_offset("energy"), channel_offset("strain_energy"));
    let total = |r: &[f64]| r[e..e + 4].iter().sum::<f64>() + r[s];
    let e0 = total(&out.records[..w]);
    let slack = column(&out.records, sys, "rope_slack", 1);
    assert!(slack.iter().all(|&s| s == 0.0), "the rope stays taut");
    out.records.chunks(w).map(|r| (total(r) - e0).abs()).fold(0.0, f64::max)
}

#[test]
fn energy_with_strain_energy_is_conserved_to_dt4() {
    // the test case's load swinging on its remaining rope, which stays taut (a slack
    // rope's kink in the force lowers RK4's order)
    let tip = Matrix3::new(2.0, 0.4, -0.3, 0.4, 1.5, 0.5, -0.3, 0.5, 1.2) * 5e8;
    let sys = test_case_elastic(2.5e9, Some(tip), 0.0);
    let (mut x, _) = static_state_elastic(&sys, Support::RemainingRope, None).unwrap();
    x[free::LOAD_VEL] = 0.8;
    x[free::LOAD_VEL + 2] = 0.05;
    x[free::LOAD_OMEGA + 2] = 0.02;
    x[free::SHIP_OMEGA] = 0.01;
    let mech = Mech::Hanging(x);
    let start = SimState { time: 0.0, mech, extra: initial_extra(&sys, 0.0, &mech) };
    let drifts: Vec<f64> = [0.01, 0.005, 0.0025].iter().map(|&dt| energy_drift(&sys, &start, 8.0, dt)).collect();
    let ratios = [drifts[0] / drifts[1], drifts[1] / drifts[2]];
    eprintln!("energy drift {drifts:?}, ratios {ratios:?}");
    // RK4 is fourth order (ratio 16); on an oscillation its energy error per step is
    // O(dt^6), so over a fixed time the drift falls as dt^5 (ratio 32)
    for r in ratios {
        assert!(r > 14.0 && r < 40.0, "ratio {r} (16 to 32 for RK4), drifts {drifts:?}");
    }
    assert!(drifts[2] < 1e-9 * 1.2e6 * G * 40.0, "{drifts:?}");
}

#[test]
fn the_elastic_static_start_balances_both_bodies_and_tends_to_the_rigid_one() {
    let rigid = dissertation_system(G, true);
    let (xr, tr) = static_state(&rigid, Support::BothRopes).unwrap();
    let w = M_LOAD * G;
    let mut previous = f64::INFINITY;
    for ea in [1e9, 1e10, 1e11] {
        let tip = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0)) * (ea / 4.0);
        let sys = test_case_elastic(ea, Some(tip), 0.0);
        let (x, t) = static_state_elastic(&sys, Support::BothRopes, None).unwrap();
        assert!(((t[0] + t[1]) / w - 1.0).abs() < 1e-9, "tensions {t:?} carry the weight {w}");
        // the load is in equilibrium under both ropes and gravity
        let kin = lol_core::dynamics::ship_kinematics_free(0.0, &x);
        let (ship, load) = lol_core::dynamics::body_motions(&kin, &x);
        let mut force = Vector3::new(0.0, 0.0, -w);
        let mut moment = Vector3::zeros();
        for i in 0..2 {
            let f = rope_force(&sys, i, &ship, &load).unwrap();
            assert!(f.stretch > 0.0 && f.tip_deflection.norm() > 0.0);
            force -= f.direction * f.tension;
            moment += (load.rotation * sys.eyes()[i]).cross(&(-f.direction * f.tension));
        }
        assert!(force.norm() < 1e-9 * w && moment.norm() < 1e-9 * w * 12.64, "{force:?} {moment:?}");
        // the ship's pose and the shares tend to the rigid ones as 1/ea
        let heel = (x[free::SHIP_QUAT + 1] - xr[4]).abs() + (x[free::SHIP_POS + 2] - xr[2]).abs();
        let share = (t[1] - tr[1]).abs() / w;
        let gap = heel + share;
        assert!(gap < previous / 5.0, "ea {ea}: {gap:e} after {previous:e}");
        previous = gap;
    }
    assert!(previous < 1e-3, "{previous}");
}

/// Roll history of a run.
fn roll(sys: &System, start: &SimState, delay: Option<f64>, duration: f64, dt: f64) -> Vec<f64> {
    let out = run(sys, start, &RunSpec { first_failure: None, delay, ..spec(duration, dt) }).unwrap();
    column(&out.records, sys, "ship_attitude", 0)
}

#[test]
fn the_elastic_model_tends_to_the_rigid_one_as_ea_grows() {
    let rigid = dissertation_system(G, true);
    let (xr, _) = static_state(&rigid, Support::BothRopes).unwrap();
    let mech = Mech::Coupled(xr);
    let start_r = SimState { time: 0.0, mech, extra: initial_extra(&rigid, 0.0, &mech) };
    let (duration, dt, delay) = (20.0, 0.004, Some(3.0));
    let phi_r = roll(&rigid, &start_r, delay, duration, dt);
    let mut previous = f64::INFINITY;
    for ea in [1e9, 1e10, 1e11] {
        let sys = test_case_elastic(ea, None, 0.0);
        let phi = roll(&sys, &elastic_start(&sys), delay, duration, dt);
        let dev = phi.iter().zip(&phi_r).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max).to_degrees();
        eprintln!("ea {ea:e}: max roll deviation from rigid {dev:.5} deg");
        assert!(dev < previous, "ea {ea}: {dev} deg after {previous} deg");
        previous = dev;
    }
    assert!(previous < 0.02, "{previous} deg at the stiffest");
}

/// The spring-mass case moving down through its static position at `v0`: the tension
/// is `W + k (v0 / omega) sin(omega t)`.
fn oscillating(breaking_load: Option<f64>, breaking_duration: f64) -> (System, SimState, f64, f64) {
    let rope = Rope { breaking_load, breaking_duration, ..elastic(EA, FALLS, None) };
    let sys = fixed_crane(G, rope);
    let k = FALLS as f64 * EA / L;
    let w = M_LOAD * G;
    let omega = (k / M_LOAD).sqrt();
    let v0 = 0.2;
    let start = hanging_at(&sys, L + w / k, -v0);
    (sys, start, omega, k * v0 / omega)
}

#[test]
fn a_rope_fails_by_tension_at_the_first_step_end_above_its_breaking_load() {
    let dt = 1e-3;
    let (_, _, omega, amplitude) = oscillating(None, 0.0);
    let w = M_LOAD * G;
    for (fraction, duration) in [(0.5, 0.0), (0.8, 0.0), (0.5, 0.05)] {
        let b = w + fraction * amplitude;
        let (sys, start, _, _) = oscillating(Some(b), duration);
        let out = run(&sys, &start, &spec(1.0, dt)).unwrap();
        let at = out.at_failure.expect("the rope fails");
        let t_fail = at[0];
        let t_cross = fraction.asin() / omega;
        let expected = ((t_cross / dt).ceil() + (duration / dt).round()) * dt;
        assert!((t_fail - expected).abs() < 1e-9, "fails at {t_fail}, expected {expected} (crossing {t_cross})");
        assert!(at[channel_offset("rope_tension")] > b);
        let phase = column(&out.records, &sys, "phase", 0);
        let time = column(&out.records, &sys, "time", 0);
        for (p, t) in phase.iter().zip(&time) {
            assert_eq!(*p, if *t < t_fail - 1e-12 { 0.0 } else { 1.0 }, "phase at {t}");
        }
    }
}

#[test]
fn a_rigid_rope_fails_by_tension_too() {
    let sys = dissertation_system(G, true);
    let (x, _) = static_state(&sys, Support::BothRopes).unwrap();
    let mech = Mech::Coupled(x);
    let start = SimState { time: 0.0, mech, extra: initial_extra(&sys, 0.0, &mech) };
    let out = run(&sys, &start, &spec(6.0, 0.01)).unwrap();
    let tension = column(&out.records, &sys, "rope_tension", 0);
    let peak = tension.iter().cloned().fold(0.0, f64::max);
    let b = 0.9 * peak;
    let first = tension.iter().position(|&t| t > b).unwrap();
    let rope = Rope { breaking_load: Some(b), ..Rope::RIGID };
    let breaking = dissertation_system(G, true).with_ropes([Rope::RIGID, rope]).unwrap();
    let out_b = run(&breaking, &start, &spec(6.0, 0.01)).unwrap();
    let at = out_b.at_failure.expect("fails");
    assert_eq!(at[0].to_bits(), (first as f64 * 0.01).to_bits());
    // identical up to the failure
    let w = record_width(&sys, false);
    assert_eq!(
        out.records[..first * w].iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        out_b.records[..first * w].iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
}

#[test]
fn a_breaking_load_sweep_equals_separate_runs_bit_for_bit() {
    let tip = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0)) * 2e9;
    let sys = test_case_elastic(2.5e9, Some(tip), 1e6);
    let start = elastic_start(&sys);
    let spec =
        SweepSpec { first_failure: None, duration: 10.0, dt: 0.01, side: -1.0, capsize_angle: 1.5, early_stop: false };
    let w = M_LOAD * G;
    let loads = [None, Some(1.2 * w), Some(1.5 * w), Some(2.0 * w), Some(50.0 * w)];
    let swept = sweep_breaking_loads(&sys, &start, &loads, &[Some(8.0); 5], &spec, None).unwrap();
    let mut failure_times = Vec::new();
    for (b, o) in loads.iter().zip(&swept) {
        let mut ropes = *sys.ropes();
        ropes[REMAINING_ROPE].breaking_load = *b;
        let alone = test_case_elastic(2.5e9, Some(tip), 1e6).with_ropes(ropes).unwrap();
        let single = sweep_delays(&alone, &start, &[8.0], &spec).unwrap()[0];
        let bits = |o: &lol_core::sweep::Outcome| {
            [o.roll_max, o.time_of_roll_max, o.roll_at_delay, o.tension_at_delay, o.failure_time, o.peak_tension]
                .map(f64::to_bits)
        };
        assert_eq!(bits(o), bits(&single), "breaking load {b:?}");
        // and the run's records say the same
        let out =
            run(&alone, &start, &RunSpec { first_failure: None, delay: Some(8.0), ..self::spec(10.0, 0.01) }).unwrap();
        let t_fail = out.at_failure.as_ref().map(|r| r[0]).unwrap();
        assert_eq!(t_fail.to_bits(), o.failure_time.to_bits());
        let roll = column(&out.records, &alone, "ship_attitude", 0);
        let roll_max = roll.iter().map(|r| -r).fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(roll_max.to_bits(), o.roll_max.to_bits());
        failure_times.push(o.failure_time);
    }
    eprintln!("failure times {failure_times:?}");
    assert_eq!(failure_times[0], 8.0, "no breaking load: the prescribed delay");
    assert_eq!(failure_times[4], 8.0, "a load never reached: the prescribed delay");
    assert!(failure_times[1] < 8.0, "1.2 W breaks it before the delay");
    assert!(failure_times[1] <= failure_times[2] && failure_times[2] <= failure_times[3]);
}

#[test]
fn bad_ropes_are_input_errors_naming_the_argument() {
    let base = || dissertation_system(G, true);
    let cases: [(Rope, &str); 6] = [
        (elastic(-1.0, 1, None), "ropes[1].ea"),
        (elastic(f64::NAN, 1, None), "ropes[1].ea"),
        (elastic(EA, 0, None), "ropes[1].falls"),
        (Rope { damping: -1.0, ..elastic(EA, 1, None) }, "ropes[1].damping"),
        (elastic(EA, 1, Some(Matrix3::new(1.0, 2.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0))), "tip_stiffness[1]"),
        (elastic(EA, 1, Some(Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0)))), "tip_stiffness[1]"),
    ];
    for (rope, name) in cases {
        match base().with_ropes([elastic(EA, 1, None), rope]) {
            Err(Error::InvalidInput { name: n, .. }) => assert_eq!(n, name),
            Err(other) => panic!("{name}: wrong error {other}"),
            Ok(_) => panic!("{name}: accepted"),
        }
    }
    match base().with_ropes([Rope::RIGID, elastic(EA, 1, None)]) {
        Err(Error::InvalidInput { name, .. }) => assert_eq!(name, "ropes"),
        _ => panic!("mixed ropes accepted"),
    }
}

#[test]
fn a_step_beyond_the_axial_mode_limit_is_refused_naming_dt_and_the_limit() {
    let sys = fixed_crane(G, elastic(EA, FALLS, None));
    let k = FALLS as f64 * EA / L;
    let omega = (k / M_LOAD).sqrt();
    let start = hanging_at(&sys, L - 1.0, 0.0); // slack at the start: the linearisation has no rope mode
    let dt = 2.1 / omega;
    match run(&sys, &start, &spec(100.0 * dt, dt)) {
        Err(Error::InvalidInput { name, reason }) => {
            assert_eq!(name, "dt");
            assert!(reason.contains("axial mode") && reason.contains(&format!("{:.4e}", 2.0 / omega)), "{reason}");
        }
        other => panic!("accepted: {:?}", other.map(|o| o.records.len())),
    }
    assert!(run(&sys, &start, &spec(100.0 * 1.9 / omega, 1.9 / omega)).is_ok());
}

#[test]
fn rope_damping_decays_the_axial_oscillation_at_its_damping_ratio() {
    let k = FALLS as f64 * EA / L;
    let zeta = 0.05;
    let c = 2.0 * zeta * (k * M_LOAD).sqrt();
    let sys = fixed_crane(G, Rope { damping: c, ..elastic(EA, FALLS, None) });
    let w = M_LOAD * G;
    let static_below = L + w / k;
    let start = hanging_at(&sys, static_below + 0.5 * w / k, 0.0);
    let out = run(&sys, &start, &spec(4.0, 1e-4)).unwrap();
    let z_eq = sys.crane_tips()[1].z - static_below;
    let z: Vec<f64> = column(&out.records, &sys, "load_position", 2).iter().map(|z| z_eq - z).collect();
    let t = column(&out.records, &sys, "time", 0);
    // successive maxima of the displacement below equilibrium, by a parabola through three rows
    let peaks: Vec<(f64, f64)> = (1..z.len() - 1)
        .filter(|&i| z[i] > z[i - 1] && z[i] >= z[i + 1] && z[i] > 0.0)
        .map(|i| {
            let (a, b, cc) = (z[i - 1], z[i], z[i + 1]);
            let s = 0.5 * (a - cc) / (a - 2.0 * b + cc);
            (t[i] + s * 1e-4, b - 0.25 * (a - cc) * s)
        })
        .collect();
    assert!(peaks.len() >= 4, "{} peaks", peaks.len());
    let omega_d = (k / M_LOAD).sqrt() * (1.0 - zeta * zeta).sqrt();
    for p in peaks.windows(2) {
        let decrement = (p[0].1 / p[1].1).ln();
        let expected = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
        assert!((decrement / expected - 1.0).abs() < 1e-4, "decrement {decrement} vs {expected}");
        let period = p[1].0 - p[0].0;
        assert!((period * omega_d / (2.0 * std::f64::consts::PI) - 1.0).abs() < 1e-5, "period {period}");
    }
    // the damper never pulls: the tension stays >= 0 (and the rope stays taut here)
    assert!(column(&out.records, &sys, "rope_tension", 0).iter().all(|&t| t > 0.0));
}

#[test]
fn the_elastic_static_state_on_the_remaining_rope_is_at_rest() {
    let tip = Matrix3::new(2.0, 0.4, -0.3, 0.4, 1.5, 0.5, -0.3, 0.5, 1.2) * 5e8;
    let sys = test_case_elastic(2.5e9, Some(tip), 0.0);
    let (x, t) = static_state_elastic(&sys, Support::RemainingRope, None).unwrap();
    assert_eq!(t[0], 0.0);
    assert!((t[1] / (M_LOAD * G) - 1.0).abs() < 1e-12);
    let mut rates = vec![0.0; sys.n_extra()];
    let (r, tension) =
        lol_core::dynamics::hanging_rates_at(&sys, 0.0, &x, &[], &mut rates, &mut lol_core::dynamics::At::Instant)
            .unwrap();
    assert!((tension / t[1] - 1.0).abs() < 1e-12);
    for (at, scale, what) in [
        (free::SHIP_VEL, G, "ship acceleration"),
        (free::LOAD_VEL, G, "load acceleration"),
        (free::SHIP_OMEGA, G / 40.0, "ship angular acceleration"),
        (free::LOAD_OMEGA, G / 7.0, "load angular acceleration"),
    ] {
        let a = Vector3::new(r[at], r[at + 1], r[at + 2]);
        assert!(a.norm() < 1e-9 * scale, "{what} {a:?}");
    }
}
