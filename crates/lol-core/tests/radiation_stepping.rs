//! The radiation state-space advances its own states over a step in closed form
//! (`forces/radiation.rs`, "Time stepping": RK4 on the states relative to their free
//! response, exact without input). These tests check one step against the exact
//! solution of `x' = a x + v`, and the whole system against the generic RK4 of the same
//! equations (the model behind a wrapper that hides the closed form, so the stepper
//! forms stage vectors and combines rates for every state): both must converge to one
//! solution, ours at fourth order, through both failures and across a step split at
//! the delay.
use lol_core::forces::radiation::StateSpaceRadiation;
use lol_core::forces::{ShipForce, ShipKinematics};
use lol_core::model::System;
use lol_core::state::{initial_extra, Mech, SimState};
use lol_core::statics::{static_state, Support};
use lol_core::stepper::{run, RunSpec};
use lol_core::test_case::{dissertation_system_with, GenericRk4};
use nalgebra::{Complex, Matrix3, Matrix6, Vector3};
use rand::{Rng, SeedableRng};

/// A random stable model on all 36 elements: 1-5 poles each, pairs and real poles,
/// with rates up to 40 1/s so that z = a dt reaches 0.4 (the polynomials matter).
type Inputs = (Vec<usize>, Vec<usize>, Vec<(f64, f64)>, Vec<(f64, f64)>, Vec<f64>);

fn inputs(seed: u64) -> Inputs {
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
    (inf, rad, poles, res, w)
}

fn radiation(seed: u64) -> StateSpaceRadiation {
    let (inf, rad, poles, res, w) = inputs(seed);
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

fn outputs(sys: &System, delay: f64, dt: f64, duration: f64) -> (Vec<f64>, SimState) {
    let (x, _) = static_state(sys, Support::BothRopes).unwrap();
    let mech = Mech::Coupled(x);
    let start = SimState { time: 0.0, mech, extra: initial_extra(sys, 0.0, &mech) };
    let spec = RunSpec { first_failure: None, delay: Some(delay), duration, dt, output_every: 1, record_states: true };
    let out = run(sys, &start, &spec).unwrap();
    (out.records, out.final_state)
}

/// The largest difference between two runs' records at the coarser run's rows (`every`
/// rows of the finer run to one of the coarser), over every channel, relative to the
/// channel's range.
fn worst_difference(sys: &System, coarse: &[f64], fine: &[f64], every: usize) -> f64 {
    let width = lol_core::records::record_width(sys, true);
    let rows = coarse.len() / width;
    assert_eq!((fine.len() / width - 1), (rows - 1) * every);
    let mut worst = 0.0_f64;
    for c in 0..width {
        let at = |r: usize| fine[r * every * width + c];
        let scale = (0..rows).map(|r| at(r).abs()).filter(|v| v.is_finite()).fold(1e-300, f64::max);
        for r in 0..rows {
            let (p, q) = (coarse[r * width + c], at(r));
            if p.is_nan() && q.is_nan() {
                continue;
            }
            worst = worst.max((p - q).abs() / scale);
        }
    }
    worst
}

#[test]
fn closed_form_stepping_converges_at_fourth_order_to_the_generic_rk4_solution() {
    // The closed form (the states' own step, exact without input) and the generic RK4 of
    // the same equations are two fourth-order schemes of one ODE: both must converge to
    // one solution, ours at fourth order, through both failures and across a step split
    // at the delay (a delay off every grid: the split steps use other step sizes).
    for seed in [1, 2, 3] {
        let fast = system(false, seed);
        let generic = system(true, seed);
        // only the radiation's work accumulator is left to the generic RK4
        assert_eq!(fast.rk_ranges(), vec![fast.n_extra() - 1..fast.n_extra()]);
        assert_eq!(generic.rk_ranges(), vec![0..generic.n_extra()]);
        let (delay, duration) = (3.337, 10.0);
        let (a1, _) = outputs(&fast, delay, 0.02, duration);
        let (a2, _) = outputs(&fast, delay, 0.01, duration);
        let (a8, s8) = outputs(&fast, delay, 0.0025, duration);
        let (b8, g8) = outputs(&generic, delay, 0.0025, duration);
        // every channel (poses, rope, energies, work, all radiation states)
        let (e1, e2) = (worst_difference(&fast, &a1, &a8, 8), worst_difference(&fast, &a2, &a8, 4));
        // measured: ratios 15.67 to 15.73 (the 0.0025 reference's own error is about
        // 1/256 of e1), e2 1.9e-5 to 2.6e-5; a second-order slip would give a ratio of 4
        assert!(e1 / e2 > 11.0 && e1 / e2 < 22.0, "seed {seed}: error ratio {} ({e1:e}, {e2:e})", e1 / e2);
        assert!(e2 < 5e-5, "seed {seed}: dt 0.01 off by {e2:e} of a channel's range");
        // the generic RK4 at 0.0025 lands on our solution far within our dt = 0.01 error
        // (measured 7.6e-8 to 1.0e-7)
        let eg = worst_difference(&fast, &a8, &b8, 1);
        assert!(eg < e2 / 20.0, "seed {seed}: generic RK4 {eg:e} from the closed form at dt 0.0025, dt 0.01: {e2:e}");
        // the motion is not trivial: the states moved
        let moved = s8.extra.iter().map(|v| v.abs()).fold(0.0, f64::max);
        assert!(moved > 1e-3, "radiation states stayed at {moved}");
        assert!(s8.extra.iter().zip(&g8.extra).all(|(p, q)| (p - q).abs() <= 1e-6 * moved));
    }
}

/// One step of the states alone of [`StateSpaceRadiation`] at a constant reference-point
/// velocity (surge `u`), from `start`; returns the new states.
fn one_step(r: &StateSpaceRadiation, start: &[f64], u: f64, h: f64) -> Vec<f64> {
    let mut sc = vec![0.0; r.scratch_len()];
    let kin = ShipKinematics {
        time: 0.0,
        position: Vector3::zeros(),
        rotation: Matrix3::identity(),
        velocity: Vector3::new(u, 0.0, 0.0),
        angular_velocity: Vector3::zeros(),
    };
    let mut states = start.to_vec();
    let mut rates = vec![0.0; start.len()];
    for index in 0..4 {
        let stage = lol_core::forces::Stage { index, h, start, scratch: &mut sc, continued: false };
        r.stage_wrench(&kin, &states, &mut rates, stage).unwrap();
    }
    r.finish_step(h, &mut states, &mut sc);
    states
}

#[test]
fn one_step_is_exact_without_input_and_simpson_exact_with_it() {
    // x' = a x + v: without input the step is x e^(a h), exactly, whatever a h (the
    // test model's poles reach z = a h = 0.4 at h = 0.01 and 4 at h = 0.1); from rest
    // at a constant surge velocity it is Simpson's rule of the exact response
    // (e^(a h) - 1) / a, whose error falls as h^5.
    let r = radiation(1);
    let n = r.n_states();
    let np = (n - 1) / 2;
    let slots = r.model_state_slots().to_vec();
    let mut rng = rand::rngs::StdRng::seed_from_u64(9);
    let start: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    // the model's poles by slot, and which slots are driven by surge (radiating DOF 0)
    let (_, rad, poles, _, _) = inputs(1);
    let (mut pole, mut surge) = (vec![None; np], vec![false; np]);
    for (k, &slot) in slots.iter().enumerate() {
        pole[slot] = Some(Complex::new(poles[k].0, poles[k].1));
        surge[slot] = rad[k] == 0;
    }
    for h in [0.01, 0.1] {
        let got = one_step(&r, &start, 0.0, h);
        let mut worst = 0.0_f64;
        // the model's states (inert padding states have no pole and are skipped)
        for (s, a) in pole.iter().enumerate().filter_map(|(s, a)| a.map(|a| (s, a))) {
            let x = Complex::new(start[s], start[np + s]);
            let want = x * (a * h).exp();
            worst = worst.max((Complex::new(got[s], got[np + s]) - want).norm() / x.norm());
        }
        assert!(worst < 1e-14, "h = {h}: the free step differs from x e^(a h) by {worst:e} relative");
    }
    // from rest at a unit surge velocity: error against the exact response, and
    // Simpson's bound of it, h^5 |a|^4 / 2880 (Re a < 0), relative to the response
    let rest = vec![0.0; n];
    let error = |h: f64| {
        let got = one_step(&r, &rest, 1.0, h);
        let (mut worst, mut bound) = (0.0_f64, 0.0_f64);
        for s in (0..np).filter(|&s| surge[s]) {
            let a = pole[s].unwrap();
            let exact = ((a * h).exp() - 1.0) / a;
            worst = worst.max((Complex::new(got[s], got[np + s]) - exact).norm() / exact.norm());
            bound = bound.max(h.powi(5) * a.norm().powi(4) / 2880.0 / exact.norm());
        }
        (worst, bound)
    };
    assert!(surge.iter().any(|&d| d), "some states are driven by surge");
    let ((e1, b1), (e2, b2)) = (error(0.02), error(0.01));
    // an RK4 polynomial in place of e^(a h) would miss by |a h|^4 / 120 relative, 24 times
    // Simpson's bound (3.4e-3 at |a h| = 0.8)
    assert!(e1 <= b1 && e2 <= b2, "errors {e1:e}, {e2:e} beyond Simpson's bounds {b1:e}, {b2:e}");
    assert!(e1 > b1 / 10.0, "h = 0.02: {e1:e}, bound {b1:e}: the input moved nothing");
    assert!(e1 / e2 > 12.0 && e1 / e2 < 20.0, "relative error ratio {} ({e1:e}, {e2:e})", e1 / e2);
}

#[test]
fn the_instruction_set_does_not_change_a_bit() {
    // The kernels use fused multiply-adds and fixed lanes: AVX2 and the portable code
    // must give the same records to the last bit (sweeps on mixed clusters rely on it).
    use lol_core::simd::Simd;
    let build =
        |simd: Simd| dissertation_system_with(9.81, true, vec![std::sync::Arc::new(radiation(7).with_simd(simd))]);
    let (fast, portable) = (build(Simd::detect()), build(Simd::Portable));
    let run_of = |sys: &System| {
        let (x, _) = static_state(sys, Support::BothRopes).unwrap();
        let mech = Mech::Coupled(x);
        let start = SimState { time: 0.0, mech, extra: initial_extra(sys, 0.0, &mech) };
        let spec = RunSpec {
            first_failure: None,
            delay: Some(0.733),
            duration: 2.0,
            dt: 0.01,
            output_every: 1,
            record_states: true,
        };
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
    use lol_core::integrator::{step_coupled, ForceStates, Workspace};
    let sys = system(false, 1);
    let (mut x, _) = static_state(&sys, Support::BothRopes).unwrap();
    let mut e = ForceStates::new(initial_extra(&sys, 0.0, &Mech::Coupled(x)));
    let off = sys.slots()[1].states.start;
    e.values_mut()[off..off + sys.forces()[1].n_own_states()].fill(1e290);
    let mut ws = Workspace::new(&sys);
    let h = 0.01;
    let mut stopped = None;
    for k in 0..1000 {
        match step_coupled(&sys, k as f64 * h, &x, &mut e, h, &mut ws) {
            Ok((next, _)) => {
                x = next;
                assert!(x.iter().chain(e.values()).all(|v| v.is_finite()), "step {k} returned a non-finite state");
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

/// The bits of a state: time, body state, force-model states.
fn bits_of(s: &SimState) -> Vec<u64> {
    let body = match &s.mech {
        Mech::Coupled(x) => x.as_slice().to_vec(),
        Mech::Free(x) | Mech::Hanging(x) | Mech::Tandem(x) => x.as_slice().to_vec(),
    };
    std::iter::once(s.time).chain(body).chain(s.extra.iter().copied()).map(f64::to_bits).collect()
}

#[test]
fn history_values_kept_from_the_advance_are_those_of_the_new_states_and_only_for_them() {
    // A step that continues the last one on its workspace takes the history values of
    // its start states from that step's advance, which summed them on its way
    // (`Stage::continued`, `lol_core::integrator::ForceStates`). They must be the values the first stage
    // would sum itself: a run that continues gives the same bits as one whose every
    // step starts on a fresh workspace (and sums them). And a workspace must not hand
    // them to another run: a trunk and its branch stepped in turn on one workspace give
    // the bits of each stepped alone. Through the split step at an off-grid delay, the
    // change of step size there, and the free phase. Nor may it hand them to states
    // written over between steps (`ForceStates::values_mut`).
    use lol_core::integrator::Workspace;
    use lol_core::stepper::{Grid, Stepper, Watch};
    let sys = system(false, 3);
    let (x, _) = static_state(&sys, Support::BothRopes).unwrap();
    let mech = Mech::Coupled(x);
    let start = SimState { time: 0.0, mech, extra: initial_extra(&sys, 0.0, &mech) };
    let grid = Grid { t0: 0.0, dt: 0.01, n_steps: 150 };
    let states = |delay: f64, fresh: bool| -> Vec<Vec<u64>> {
        let mut s = Stepper::new(&sys, &start, grid, Some(delay));
        let mut ws = Workspace::new(&sys);
        (0..grid.n_steps)
            .map(|_| {
                if fresh {
                    ws = Workspace::new(&sys);
                }
                s.step(&mut ws, &mut Watch::default()).unwrap();
                bits_of(&s.state())
            })
            .collect()
    };
    let (kept, summed) = (states(0.733, false), states(0.733, true));
    let first = kept.iter().zip(&summed).position(|(a, b)| a != b);
    assert_eq!(first, None, "the run with kept history values departs at step {first:?}");
    // a trunk and its branch in turn on one workspace
    let alone = states(1.105, false);
    let mut ws = Workspace::new(&sys);
    let mut trunk = Stepper::new(&sys, &start, grid, Some(0.733));
    for _ in 0..40 {
        trunk.step(&mut ws, &mut Watch::default()).unwrap();
    }
    let mut branch = trunk.branch(Some(1.105));
    for k in 40..grid.n_steps {
        // the branch first: it starts from the trunk's states and may continue from them
        branch.step(&mut ws, &mut Watch::default()).unwrap();
        trunk.step(&mut ws, &mut Watch::default()).unwrap();
        assert!(bits_of(&branch.state()) == alone[k], "the branch departs at step {k}");
        assert!(bits_of(&trunk.state()) == kept[k], "the trunk departs at step {k}");
    }
    assert!(alone[100] != kept[100], "the two delays make two runs");
    // states written between steps are no step's end: the next step sums the history
    // values of the written states, on the same workspace as on a fresh one
    use lol_core::integrator::{step_free, ForceStates};
    let free = lol_core::dynamics::release_load(&sys, &x);
    let written = |fresh: bool| -> Vec<u64> {
        let mut ws = Workspace::new(&sys);
        let mut e = ForceStates::new(initial_extra(&sys, 0.0, &Mech::Free(free)));
        let mut y = free;
        for k in 0..20 {
            if k == 10 {
                e.values_mut().iter_mut().for_each(|v| *v *= 0.5);
                if fresh {
                    ws = Workspace::new(&sys);
                }
            }
            y = step_free(&sys, k as f64 * 0.01, &y, &mut e, 0.01, &mut ws).unwrap();
        }
        y.iter().chain(e.values()).map(|v| v.to_bits()).collect()
    };
    assert!(written(false) == written(true), "a step took history values of states written over");
}
