//! The one stepper: the delay sweep is branches of `run`, so each of its outcomes is
//! what `run` records for that delay, for random delays on and off the grid, at and
//! beyond the end of the run. And bad input is an error, never a panic, an abort or
//! a hang.

use lol_core::dynamics::{coupled, CoupledState};
use lol_core::forces::damping::RollDamping;
use lol_core::forces::{ShipForce, ShipKinematics, Wrench};
use lol_core::records::channel_offset;
use lol_core::records::record_width;
use lol_core::state::{initial_extra, Mech, SimState};
use lol_core::statics::{static_state, Support};
use lol_core::stepper::{run, RunSpec};
use lol_core::sweep::{sweep_delays, SweepSpec};
use lol_core::test_case::{dissertation_system, dissertation_system_with};
use lol_core::validate::QUATERNION_TOLERANCE;
use lol_core::Error;
use rand::{Rng, SeedableRng};
use std::sync::Arc;

const DT: f64 = 0.02;
const DURATION: f64 = 6.0;

fn start(sys: &lol_core::model::System) -> SimState {
    let (x, _) = static_state(sys, Support::BothRopes).expect("static start");
    let mech = Mech::Coupled(x);
    SimState { time: 0.0, mech, extra: initial_extra(sys, 0.0, &mech) }
}

/// The outcome of one run as `run` records it: (roll_max, time_of_roll_max,
/// roll_at_delay, capsized, peak tension, failed).
fn from_records(
    sys: &lol_core::model::System,
    s: &SimState,
    delay: f64,
    side: f64,
) -> (f64, f64, f64, bool, f64, bool) {
    let spec = RunSpec {
        first_failure: None,
        delay: Some(delay),
        duration: DURATION,
        dt: DT,
        output_every: 1,
        record_states: false,
    };
    let out = run(sys, s, &spec).expect("run");
    let w = record_width(sys, false);
    let (roll_at, tension_at, phase_at) =
        (channel_offset("ship_attitude"), channel_offset("rope_tension"), channel_offset("phase"));
    let (mut roll_max, mut t_max, mut peak, mut capsized) = (f64::NEG_INFINITY, f64::NAN, 0.0_f64, false);
    for row in out.records.chunks(w) {
        let r = side * row[roll_at];
        if r > roll_max {
            roll_max = r;
            t_max = row[0];
        }
        capsized |= row[roll_at].abs() >= std::f64::consts::FRAC_PI_2;
        if row[phase_at] == 0.0 {
            peak = peak.max(row[tension_at]);
        }
    }
    let roll_at_delay = out.at_failure.as_ref().map_or(f64::NAN, |r| r[roll_at]);
    // the peak includes the tension just before the failure
    if let Some(r) = &out.at_failure {
        peak = peak.max(r[tension_at]);
    }
    (roll_max.min(std::f64::consts::FRAC_PI_2), t_max, roll_at_delay, capsized, peak, out.at_failure.is_some())
}

#[test]
fn sweep_equals_run_for_random_delays_on_and_off_the_grid_and_beyond_the_run() {
    let sys = dissertation_system(9.81, true);
    let s = start(&sys);
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let mut delays: Vec<f64> = (0..12).map(|_| rng.random_range(0.0..DURATION)).collect();
    // exactly on a step, at t = 0, at the end, beyond it, and within rounding of a step
    delays.extend([0.0, 37.0 * DT, DURATION, DURATION + 3.7, 1.5 + 1e-12, 2.0 * DURATION]);
    let side = 1.0;
    let spec = SweepSpec {
        first_failure: None,
        duration: DURATION,
        dt: DT,
        side,
        capsize_angle: std::f64::consts::FRAC_PI_2,
        early_stop: false,
    };
    let outcomes = sweep_delays(&sys, &s, &delays, &spec).expect("sweep");
    assert_eq!(outcomes.len(), delays.len());
    for (o, &d) in outcomes.iter().zip(&delays) {
        let (roll_max, t_max, roll_at_delay, capsized, peak, failed) = from_records(&sys, &s, d, side);
        assert_eq!(o.delay, d);
        assert_eq!(o.failed, failed, "delay {d}");
        assert_eq!(o.failed, d < DURATION - 1e-9 * DT, "delay {d}: fails within the run iff before its end");
        // the sweep's roll is the recorded roll, bit for bit
        assert_eq!(o.roll_max.to_bits(), roll_max.to_bits(), "delay {d}: {} vs {roll_max}", o.roll_max);
        assert_eq!(o.time_of_roll_max, t_max, "delay {d}");
        assert_eq!(o.capsized, capsized, "delay {d}");
        assert_eq!(o.peak_tension, peak, "delay {d}: tensions are the same numbers");
        assert_eq!(o.end_time, DURATION);
        if failed {
            assert_eq!(o.roll_at_delay.to_bits(), roll_at_delay.to_bits(), "delay {d}");
        } else {
            assert!(o.roll_at_delay.is_nan() && o.tension_at_delay.is_nan());
        }
    }
    // the roll really differs between delays: the comparison is not between constants
    let spread = outcomes.iter().map(|o| o.roll_max).fold(f64::NEG_INFINITY, f64::max)
        - outcomes.iter().map(|o| o.roll_max).fold(f64::INFINITY, f64::min);
    assert!(spread > 1e-3, "roll_max spread {spread}");
}

#[test]
fn early_stop_by_energy_ends_damped_runs_with_every_outcome_unchanged() {
    // linear hydrostatics (conservative) and viscous roll damping: the free ship's energy
    // only decreases, so the energy rule may stop runs; their outcomes must be the full runs'
    let damping: Arc<dyn ShipForce> = Arc::new(RollDamping::new(6e8, 2e9).unwrap());
    let sys = dissertation_system_with(9.81, true, vec![damping]);
    let s = start(&sys);
    let duration = 40.0;
    let delays = [0.3, 1.0, 2.5, 4.1, duration + 1.0];
    let base = SweepSpec { first_failure: None, duration, dt: DT, side: 1.0, capsize_angle: 1.5, early_stop: false };
    let stop = SweepSpec { early_stop: true, ..base };
    let a = sweep_delays(&sys, &s, &delays, &base).unwrap();
    let b = sweep_delays(&sys, &s, &delays, &stop).unwrap();
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.roll_max.to_bits(), y.roll_max.to_bits(), "delay {}", x.delay);
        assert_eq!(x.time_of_roll_max.to_bits(), y.time_of_roll_max.to_bits());
        assert_eq!(x.roll_at_delay.to_bits(), y.roll_at_delay.to_bits());
        assert_eq!(x.capsized, y.capsized);
        assert!(y.end_time <= x.end_time);
    }
    // the damped runs do stop well before the end; one whose rope never fails never does
    assert!(
        b[..4].iter().all(|o| o.end_time < 0.75 * duration),
        "{:?}",
        b.iter().map(|o| o.end_time).collect::<Vec<_>>()
    );
    assert_eq!(b[4].end_time, duration);
    // without damping the energy never falls: no run stops before the end
    let undamped = dissertation_system(9.81, true);
    let s = start(&undamped);
    let c =
        sweep_delays(&undamped, &s, &delays[..2], &SweepSpec { first_failure: None, duration: 20.0, ..stop }).unwrap();
    assert!(c.iter().all(|o| o.end_time == 20.0), "{:?}", c.iter().map(|o| o.end_time).collect::<Vec<_>>());
}

#[test]
fn the_probe_of_an_exact_potential_sees_only_rk4_and_keeps_the_least_margin() {
    // linear hydrostatics: the potential is the wrench's own, so the probe's energy budget
    // drifts by RK4's error alone; a model whose potential disagrees with its wrench by a
    // few percent (a stiffer roll moment than its potential) gets a margin 40 times that
    use lol_core::early_stop::{Barrier, PROBE_FACTOR, STOP_MARGIN};
    let damping: Arc<dyn ShipForce> = Arc::new(RollDamping::new(6e8, 2e9).unwrap());
    let sys = dissertation_system_with(9.81, true, vec![damping.clone()]);
    let b = Barrier::new(&sys, 1.0, 1.5, DT).unwrap();
    assert!(b.probe_error() >= 0.0 && b.probe_error() < 1e-6, "{}", b.probe_error());
    assert_eq!(b.margin(), STOP_MARGIN);

    /// 3 % more roll moment than the linear hydrostatics' potential accounts for.
    struct Stiffer;
    impl ShipForce for Stiffer {
        fn name(&self) -> &str {
            "stiffer"
        }
        fn wrench(&self, kin: &ShipKinematics, _: &[f64], _: &mut [f64]) -> lol_core::Result<Wrench> {
            let roll = lol_core::rotations::tait_bryan_angles(&kin.rotation).x;
            Ok(Wrench {
                force: nalgebra::Vector3::zeros(),
                moment: nalgebra::Vector3::new(-0.03 * 1.03e9 * roll, 0.0, 0.0),
            })
        }
        fn potential_energy(&self, _: &ShipKinematics) -> Option<f64> {
            Some(0.0)
        }
        fn energy_role(&self) -> lol_core::forces::EnergyRole {
            lol_core::forces::EnergyRole::Potential
        }
    }
    let inconsistent = dissertation_system_with(9.81, true, vec![damping, Arc::new(Stiffer)]);
    let b = Barrier::new(&inconsistent, 1.0, 1.5, DT).unwrap();
    assert!(b.probe_error() > 1e-2, "{}", b.probe_error());
    assert_eq!(b.margin(), (PROBE_FACTOR * b.probe_error()).min(1.0));
}

#[test]
fn early_stop_refuses_a_model_without_an_energy_bound() {
    struct Pushy;
    impl ShipForce for Pushy {
        fn name(&self) -> &str {
            "a force of unknown energy"
        }
        fn wrench(&self, _: &ShipKinematics, _: &[f64], _: &mut [f64]) -> lol_core::Result<Wrench> {
            Ok(Wrench::zero())
        }
    }
    let sys = dissertation_system_with(9.81, true, vec![Arc::new(Pushy)]);
    let s = start(&sys);
    let spec =
        SweepSpec { first_failure: None, duration: 2.0, dt: DT, side: 1.0, capsize_angle: 1.5, early_stop: true };
    match sweep_delays(&sys, &s, &[0.5], &spec) {
        Err(Error::InvalidInput { name, reason }) => {
            assert_eq!(name, "early_stop");
            assert!(
                reason.contains("a force of unknown energy") && reason.contains("without the early stop"),
                "{reason}"
            );
        }
        other => panic!("accepted or wrong error: {other:?}"),
    }
}

#[test]
fn a_huge_duration_is_an_input_error_naming_duration() {
    let sys = dissertation_system(9.81, true);
    let s = start(&sys);
    for duration in [1e9, 5e5] {
        let spec =
            RunSpec { first_failure: None, delay: None, duration, dt: 0.01, output_every: 1, record_states: false };
        match run(&sys, &s, &spec) {
            Err(Error::InvalidInput { name, reason }) => {
                assert_eq!(name, "duration");
                assert!(reason.contains("shorten"), "{reason}");
            }
            Err(e) => panic!("duration {duration}: wrong error {e}"),
            Ok(_) => panic!("duration {duration}: accepted"),
        }
    }
    let spec =
        RunSpec { first_failure: None, delay: None, duration: 5e5, dt: 0.01, output_every: 1, record_states: false };
    let Err(Error::InvalidInput { reason, .. }) = run(&sys, &s, &spec) else { panic!() };
    assert!(reason.contains("output_every"), "the way out is named: {reason}");
}

#[test]
fn a_state_without_unit_quaternions_is_refused_at_once() {
    let sys = dissertation_system(9.81, true);
    let spec =
        RunSpec { first_failure: None, delay: Some(1.0), duration: 2.0, dt: DT, output_every: 1, record_states: false };
    let good = start(&sys);
    let Mech::Coupled(x0) = good.mech else { unreachable!() };
    let mut zero = CoupledState::zeros();
    zero[coupled::SHIP_POS + 2] = x0[coupled::SHIP_POS + 2];
    let mut off = x0;
    off[coupled::LOAD_QUAT] *= 1.0 + 10.0 * QUATERNION_TOLERANCE;
    for (what, x) in [("zero", zero), ("off unit", off)] {
        let s = SimState { mech: Mech::Coupled(x), ..good.clone() };
        match run(&sys, &s, &spec) {
            Err(Error::InvalidInput { name, reason }) => {
                assert_eq!(name, "initial");
                assert!(reason.contains("quaternion"), "{what}: {reason}");
            }
            other => panic!("{what}: {:?}", other.map(|_| ())),
        }
    }
    // within the tolerance: accepted and normalised
    let mut near = x0;
    near[coupled::SHIP_QUAT] *= 1.0 + 0.1 * QUATERNION_TOLERANCE;
    let out = run(&sys, &SimState { mech: Mech::Coupled(near), ..good.clone() }, &spec).expect("near-unit accepted");
    let q = &out.records[channel_offset("ship_quaternion")..channel_offset("ship_quaternion") + 4];
    assert!((q.iter().map(|v| v * v).sum::<f64>().sqrt() - 1.0).abs() < 1e-15);
    // non-finite
    let mut nan = x0;
    nan[coupled::ROPE] = f64::NAN;
    assert!(matches!(
        run(&sys, &SimState { mech: Mech::Coupled(nan), ..good }, &spec),
        Err(Error::InvalidInput { .. })
    ));
}

#[test]
fn many_delays_in_batches_with_duplicates_from_a_resumed_start_equal_run() {
    let sys = dissertation_system(9.81, true);
    // resume: the coupled state 0.37 s after the static start
    let s0 = start(&sys);
    let resumed = run(
        &sys,
        &s0,
        &RunSpec { first_failure: None, delay: None, duration: 0.37, dt: 0.01, output_every: 1, record_states: true },
    )
    .expect("run")
    .final_state;
    assert!((resumed.time - 0.37).abs() < 1e-12);
    let (dt, duration) = (0.02, 1.0);
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    // more delays than a batch, many the same (they share a branch)
    let mut delays: Vec<f64> = (0..700).map(|_| 0.37 + rng.random_range(0.0..1.2)).collect();
    delays.extend([0.5, 0.5, 0.5, 0.37, 0.37 + 1e-12]);
    let spec = SweepSpec { first_failure: None, duration, dt, side: 1.0, capsize_angle: 1.5, early_stop: false };
    let outcomes = sweep_delays(&sys, &resumed, &delays, &spec).expect("sweep");
    for (k, (o, &d)) in outcomes.iter().zip(&delays).enumerate() {
        if k % 37 != 0 && k < 700 {
            continue;
        }
        let spec = RunSpec { first_failure: None, delay: Some(d), duration, dt, output_every: 1, record_states: false };
        let out = run(&sys, &resumed, &spec).expect("run");
        let w = record_width(&sys, false);
        let roll = channel_offset("ship_attitude");
        let max = out.records.chunks(w).map(|r| r[roll]).fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(o.roll_max.to_bits(), max.min(1.5).to_bits(), "delay {d}");
        assert_eq!(o.failed, out.at_failure.is_some(), "delay {d}");
        assert_eq!(o.end_time, resumed.time + duration);
    }
    assert_eq!(outcomes[700], outcomes[701]);
    assert_eq!(outcomes[703].roll_at_delay.to_bits(), outcomes[704].roll_at_delay.to_bits());
}
