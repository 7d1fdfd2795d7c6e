//! The radiation state-space advances its own states over an RK4 step in closed form
//! (`forces/radiation.rs`, "Time stepping"). These tests run the same system twice: once so,
//! once with the same model behind a wrapper that hides the closed form, so the
//! generic RK4 forms stage vectors and combines rates for every state. The two must
//! agree to rounding, through both failures and across a step split at the delay.
use lol_core::forces::radiation::StateSpaceRadiation;
use lol_core::forces::{ShipForce, ShipKinematics};
use lol_core::model::System;
use lol_core::statics::{static_state, Support};
use lol_core::stepper::{initial_extra, run, Mech, RunSpec, SimState};
use lol_core::test_case::{dissertation_system_with, GenericRk4};
use nalgebra::{Matrix3, Matrix6, Vector3};
use rand::{Rng, SeedableRng};

/// A random stable model on all 36 elements: 1-5 poles each, pairs and real poles,
/// with rates up to 40 1/s so that z = a dt reaches 0.4 (the polynomials matter).
fn radiation(seed: u64) -> StateSpaceRadiation {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let (mut inf, mut rad, mut poles, mut res, mut w) = (vec![], vec![], vec![], vec![], vec![]);
    for i in 0..6 {
        for j in 0..6 {
            let scale = if i < 3 && j < 3 {
                1e6
            } else if i >= 3 && j >= 3 {
                1e9
            } else {
                3e7
            };
            for _ in 0..rng.random_range(1..6) {
                inf.push(i);
                rad.push(j);
                let re = -rng.random_range(0.05..40.0);
                if rng.random_bool(0.3) {
                    poles.push((re, 0.0));
                    res.push((scale * rng.random_range(-1.0..1.0), 0.0));
                    w.push(1.0);
                } else {
                    poles.push((re, rng.random_range(0.1..3.0)));
                    res.push((scale * rng.random_range(-1.0..1.0), scale * rng.random_range(-1.0..1.0)));
                    w.push(2.0);
                }
            }
        }
    }
    let mut a = Matrix6::from_diagonal(&nalgebra::Vector6::new(2e6, 4e6, 1e7, 3e9, 5e10, 5e10));
    a[(1, 3)] = 1e7;
    a[(3, 1)] = 1e7;
    StateSpaceRadiation::new(&inf, &rad, &poles, &res, &w, a, Vector3::new(-2.0, 1.5, -3.0)).unwrap()
}

fn system(generic: bool, seed: u64) -> System {
    let r = radiation(seed);
    let rad: std::sync::Arc<dyn ShipForce> =
        if generic { std::sync::Arc::new(GenericRk4(r)) } else { std::sync::Arc::new(r) };
    dissertation_system_with(9.81, true, vec![rad])
}

fn outputs(sys: &System, delay: f64, dt: f64) -> (Vec<f64>, SimState) {
    let (x, _) = static_state(sys, Support::BothRopes).unwrap();
    let mech = Mech::Coupled(x);
    let start = SimState { time: 0.0, mech, extra: initial_extra(sys, 0.0, &mech) };
    let spec = RunSpec { delay: Some(delay), duration: 20.0, dt, output_every: 1, record_states: true };
    let out = run(sys, &start, &spec).unwrap();
    (out.records, out.final_state)
}

#[test]
fn closed_form_stepping_is_the_rk4_step() {
    for seed in [1, 2, 3] {
        let fast = system(false, seed);
        let generic = system(true, seed);
        // only the radiation's work accumulator is left to the generic RK4
        assert_eq!(fast.rk_ranges, vec![fast.n_extra - 1..fast.n_extra]);
        assert_eq!(generic.rk_ranges, vec![0..generic.n_extra]);
        // a delay off the grid: the split step uses two other step sizes
        let (a, sa) = outputs(&fast, 3.337, 0.01);
        let (b, sb) = outputs(&generic, 3.337, 0.01);
        assert_eq!(a.len(), b.len());
        let width = lol_core::records::record_width(&fast, true);
        let mut worst = 0.0_f64;
        for c in 0..width {
            let scale =
                (0..a.len() / width).map(|r| b[r * width + c].abs()).filter(|v| v.is_finite()).fold(1e-300, f64::max);
            for r in 0..a.len() / width {
                let (p, q) = (a[r * width + c], b[r * width + c]);
                if p.is_nan() && q.is_nan() {
                    continue;
                }
                worst = worst.max((p - q).abs() / scale);
            }
        }
        // every channel (poses, rope, energies, work, all radiation states) over 20 s;
        // measured 2e-15 to 5e-15
        assert!(worst < 1e-12, "seed {seed}: closed form and generic RK4 differ by {worst:e} of a channel's range");
        // the motion is not trivial: the states moved
        let moved = sa.extra.iter().map(|v| v.abs()).fold(0.0, f64::max);
        assert!(moved > 1e-3, "radiation states stayed at {moved}");
        assert!(sa.extra.iter().zip(&sb.extra).all(|(p, q)| (p - q).abs() <= 1e-12 * moved));
    }
}

#[test]
fn one_step_from_rest_is_rk4_not_euler() {
    // One step of the states alone against the generic RK4 of the same equations; an
    // Euler step (what a wrong polynomial could give) lies far outside the tolerance.
    let r = radiation(1);
    let n = r.n_states();
    let mut sc = vec![0.0; r.scratch_len()];
    let h = 0.01;
    // states driven from rest by a unit surge velocity in all stages: RK4 gives
    // x = h (1 + z/2 + z^2/6 + z^3/24), Euler h (surge-radiating states only)
    let mut states = vec![0.0; n];
    let kin = ShipKinematics {
        time: 0.0,
        position: Vector3::zeros(),
        rotation: Matrix3::identity(),
        velocity: Vector3::new(1.0, 0.0, 0.0),
        angular_velocity: Vector3::zeros(),
    };
    let start = states.clone();
    let mut rates = vec![0.0; n];
    for index in 0..4 {
        let stage = lol_core::forces::Stage { index, h, start: &start, scratch: &mut sc };
        r.stage_wrench(&kin, &states, &mut rates, stage).unwrap();
    }
    r.finish_step(h, &mut states, &mut sc);
    let np = (n - 1) / 2;
    let mut generic = vec![0.0; n];
    // the generic RK4 of the same equations on the states alone (velocity constant)
    let mut k = vec![vec![0.0; n]; 4];
    let mut tmp = vec![0.0; n];
    for s in 0..4 {
        let c = [0.0, 0.5, 0.5, 1.0][s];
        for i in 0..n {
            tmp[i] = if s == 0 { 0.0 } else { c * h * k[s - 1][i] };
        }
        let mut d = vec![0.0; n];
        r.wrench(&kin, &tmp, &mut d).unwrap();
        k[s] = d;
    }
    for i in 0..2 * np {
        generic[i] = h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
    }
    let worst = (0..2 * np).map(|i| (states[i] - generic[i]).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-15, "closed form differs from RK4 on the states by {worst:e}");
    // Euler from rest: x = h times the rates at rest (h for surge-driven states, else 0)
    assert!((0..2 * np).any(|i| k[0][i] == 1.0), "some states are driven by surge");
    let euler_gap = (0..2 * np).map(|i| (h * k[0][i] - generic[i]).abs()).fold(0.0, f64::max);
    assert!(euler_gap > 1e-5, "Euler would differ by {euler_gap:e} only");
}

#[test]
fn the_instruction_set_does_not_change_a_bit() {
    // The kernels use fused multiply-adds and fixed lanes: AVX2 and the portable code
    // must give the same records to the last bit (sweeps on mixed clusters rely on it).
    use lol_core::forces::radiation::Simd;
    let build = |simd: Simd| {
        let mut sys = system(false, 7);
        let r = radiation(7).with_simd(simd);
        sys.forces[1] = std::sync::Arc::new(r);
        sys
    };
    let (fast, portable) = (build(Simd::detect()), build(Simd::Portable));
    let run_of = |sys: &System| {
        let (x, _) = static_state(sys, Support::BothRopes).unwrap();
        let mech = Mech::Coupled(x);
        let start = SimState { time: 0.0, mech, extra: initial_extra(sys, 0.0, &mech) };
        let spec = RunSpec { delay: Some(0.733), duration: 2.0, dt: 0.01, output_every: 1, record_states: true };
        run(sys, &start, &spec).unwrap().records
    };
    let (a, b) = (run_of(&fast), run_of(&portable));
    assert_eq!(a.len(), b.len());
    let differ = a.iter().zip(&b).filter(|(p, q)| p.to_bits() != q.to_bits() && !(p.is_nan() && q.is_nan())).count();
    assert_eq!(
        differ,
        0,
        "{differ} of {} record values differ between {:?} and portable code",
        a.len(),
        Simd::detect()
    );
}

#[test]
fn model_state_slots_say_where_each_state_is_and_padding_is_small() {
    // a unit real (imaginary) part in model state k's slot alone: the memory force is
    // mu_i = Re(w c x) = w Re c (-w Im c) on its influenced DOF i, nothing elsewhere
    let inputs = |seed: u64| {
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let (mut inf, mut rad, mut poles, mut res, mut w) = (vec![], vec![], vec![], vec![], vec![]);
        for _ in 0..60 {
            inf.push(rng.random_range(0..6));
            rad.push(rng.random_range(0..6));
            poles.push((-rng.random_range(0.1..5.0), rng.random_range(0.1..3.0)));
            res.push((rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)));
            w.push(2.0);
        }
        (inf, rad, poles, res, w)
    };
    let (inf, rad, poles, res, w) = inputs(11);
    let model = StateSpaceRadiation::new(&inf, &rad, &poles, &res, &w, Matrix6::identity(), Vector3::zeros()).unwrap();
    let n_poles = (model.n_states() - 1) / 2;
    let slots = model.model_state_slots();
    assert_eq!(slots.len(), inf.len());
    // inert states: at most 3 at the end of each of the 6 rows
    assert!(n_poles >= inf.len() && n_poles <= inf.len() + 18, "{n_poles} slots for {} states", inf.len());
    let kin = ShipKinematics {
        time: 0.0,
        position: Vector3::zeros(),
        rotation: Matrix3::identity(),
        velocity: Vector3::zeros(),
        angular_velocity: Vector3::zeros(),
    };
    for k in 0..inf.len() {
        for (part, expected) in [(0, w[k] * res[k].0), (n_poles, -w[k] * res[k].1)] {
            let mut states = vec![0.0; model.n_states()];
            states[part + slots[k]] = 1.0;
            let mut rates = vec![0.0; model.n_states()];
            let wr = model.wrench(&kin, &states, &mut rates).unwrap();
            let mu: Vec<f64> = wr.force.iter().chain(wr.moment.iter()).map(|v| -v).collect();
            for (i, m) in mu.iter().enumerate() {
                let e = if i == inf[k] { expected } else { 0.0 };
                assert!((m - e).abs() <= 1e-15, "state {k} (part {part}): mu[{i}] = {m}, expected {e}");
            }
        }
    }
}

#[test]
fn overflowing_radiation_states_end_the_stepping_with_a_non_finite_error() {
    // The stepper does not scan the radiation's own states for non-finite values
    // (`ShipForce::own_states_stay_finite`): finite start states and inputs keep them
    // finite, and an overflow shows in the body state. Huge states (a finite memory
    // force of ~1e299 N at the start; a run would refuse the start for its time step,
    // so the steps are taken one by one) make the motion overflow within steps: every
    // step must either give finite states or stop with NonFinite.
    use lol_core::stepper::{step_coupled, Workspace};
    let sys = system(false, 1);
    let (mut x, _) = static_state(&sys, Support::BothRopes).unwrap();
    let mut e = initial_extra(&sys, 0.0, &Mech::Coupled(x));
    let off = sys.slots[1].states.start;
    e[off..off + sys.forces[1].n_own_states()].fill(1e290);
    let mut ws = Workspace::new(&sys);
    let h = 0.01;
    let mut stopped = None;
    for k in 0..1000 {
        match step_coupled(&sys, k as f64 * h, &x, &mut e, h, &mut ws) {
            Ok((next, _)) => {
                x = next;
                assert!(x.iter().chain(&e).all(|v| v.is_finite()), "step {k} returned a non-finite state");
            }
            Err(err) => {
                stopped = Some((k, err));
                break;
            }
        }
    }
    match stopped {
        Some((_, lol_core::error::Error::NonFinite { .. })) => {}
        Some((k, err)) => panic!("step {k} failed with another error: {err}"),
        None => panic!("1000 steps from states of 1e290 stayed finite: the test does not overflow"),
    }
}
