//! The free step of a demo-sized run against its flop floor, side by side.
//!
//!     cargo bench -p lol-core --bench free_step [-- steps]
//!
//! The system is the dissertation's test case with the demo's force models in size: a
//! hydrostatic table at the demo resolution (41 x 72 x 21 nodes; analytic node data, so
//! the ship floats and rights itself), a state-space radiation model with the demo's
//! element sizes at order 14 (30 coupling elements of 7 states, diagonals of 8 and 9:
//! 260 states) and linear roll damping. Printed: the time of one free RK4 step, of its
//! glue (the same step of the same bodies without force models: kinematics, the
//! bodies' rates, the RK4 combination, the checks) and of its two big parts (the table
//! lookup of one stage, the radiation's share of a step), each beside its flop count
//! and the time those flops take at this machine's measured FMA peak (the floor), and
//! the padding of the radiation layout. The parts are also timed in situ: the step with
//! only the table and damping, or only the radiation, less the glue (a part in the step
//! runs slower than alone, in a loop over one pose).
//!
//! How the flops are counted: the arithmetic each kernel must do (a fused multiply-add
//! counts 2), from the formulas as implemented, for the model's states only (inert
//! padding is waste, not floor). The counts are in [`Flops`]; the peak is measured in
//! the same run by 8 independent chains of 4-lane FMAs (`peak_flops_per_ns`), so the
//! floor follows the clock of the shared machine.
//!
//! Then the same step in waves, side by side with the calm step in one run (the three
//! alternating, the best of each): with the wave excitation of [`WAVE_COMPONENTS`]
//! components at the mean position (the block-cached sum) and in the displaced mode
//! (a direct sum at every stage), each as a ratio to the calm step.
//!
//! Then the calm step beside the same step with the hull's cross-flow drag (20 strips),
//! a steady wind, a gusty wind (an hour of gust samples at 1/16 s, interpolated) and the
//! drag with the gusty wind (alternating rounds, the best of each).
//!
//!     cargo bench -p lol-core --bench free_step -- steps calm|waves|displaced
//!
//! times only that one step, once (for profilers: callgrind, perf).
use lol_core::dynamics::FreeState;
use lol_core::forces::radiation::StateSpaceRadiation;
use lol_core::forces::table::HydrostaticTable;
use lol_core::forces::waves::{Ramp, WaveExcitation, BLOCK};
use lol_core::forces::{CrossFlowDrag, RollDamping, ShipForce, ShipKinematics, Stage, Wind};
use lol_core::integrator::{step_free, ForceStates, Workspace};
use lol_core::model::System;
use lol_core::state::{initial_extra, Mech};
use lol_core::test_case::{analytic_table, dissertation_system_with, synthetic_radiation, TableNodes};
use nalgebra::Vector3;
use std::hint::black_box;
use std::sync::Arc;

const SHIP_WEIGHT: f64 = 2.21e7 * 9.81;
/// heave, roll and pitch stiffness of the analytic table [N/m, N m/rad]
const STIFFNESS: [f64; 3] = [3.3e7, 1.03e9, 4.6e10];

/// `fz = W - k_z z`, `mx = -k_44 sin(heel)`, `my = -k_55 sin(trim)`, as Hermite node data.
fn table() -> HydrostaticTable {
    let nodes = TableNodes { n: (41, 72, 21), z0: -5.0, dz: 0.25, trim0: -0.2, dtrim: 0.02 };
    analytic_table(nodes, SHIP_WEIGHT, STIFFNESS, Vector3::new(1.0, 0.0, -2.0))
}

/// The demo's element sizes (diagonals, couplings) at order 14 (260 states) and at
/// order 10 (188 states).
const ORDER_14: ([usize; 6], usize) = ([8, 8, 8, 9, 8, 9], 7);
const ORDER_10: ([usize; 6], usize) = ([6, 6, 6, 7, 6, 7], 5);

fn radiation((diagonal, coupling): ([usize; 6], usize)) -> StateSpaceRadiation {
    synthetic_radiation(|i, j| if i == j { diagonal[i] } else { coupling }, 1e5)
}

fn n_model_states((diagonal, coupling): ([usize; 6], usize)) -> usize {
    diagonal.iter().sum::<usize>() + 30 * coupling
}

/// Flops of one free RK4 step, by part (see the module doc for how they are counted;
/// counted by hand from the code, the rest to about 10 %).
struct Flops;

impl Flops {
    /// One table lookup as the ship force of a stage: the attitude from R (26: the hull
    /// matrix from R's bottom row, its arm; besides one atan2 and one asin, not counted),
    /// range checks and cell (15), the three Hermite bases (45), the 64 weights of the
    /// 8 corner nodes (128), the sum of 64 weights times 3 components (384), the lanes'
    /// sums (21), the wrench moved to the COG and into ship axes (27).
    const TABLE_STAGE: usize = 26 + 15 + 45 + 128 + 384 + 21 + 27;
    /// The radiation of one step, per model state: the three history values at the
    /// first stage (Re g x for three weights g, and their sums: 12) and the advance
    /// (`e^z (x + s0) + e^(z/2) s12 + s3`: 12); the weights, e^z and e^(z/2) are kept
    /// while h stays.
    const RADIATION_PER_STATE: usize = 12 + 12;
    /// The radiation of one step, independent of the states: reference velocities
    /// (4 x 27), the history values' lane sums (54), the stage outputs from them and the
    /// element sums (3 x 84), the power (4 x 11), the wrench (4 x 27), the advance's
    /// input sums (42).
    const RADIATION_FIXED: usize = 108 + 54 + 252 + 44 + 108 + 42;
    /// Everything else of a step (the glue): the bodies' rates of four stages (4 x 317: rotation
    /// matrix 40, wrench sum 19, quaternion rates 48, load 39, ship accelerations 165,
    /// roll damping 6), the RK4 combination of 26 + 2 states (370), the quaternion
    /// normalisation (24), the kinematics after the step (40).
    const REST: usize = 4 * 317 + 370 + 24 + 40;

    /// The wave excitation at the mean position summed at every sample of the half-step
    /// grid (two new samples a step), per component and sample: the six sums
    /// `Re(c_kj z_k)` (6 x 2 fused multiply-adds: 24), the rotation
    /// `z_k *= e^{i omega_k h/2}` (6). The floor of that direct sum, not of the block's
    /// Chebyshev interpolation (which sums at a few nodes a block only).
    const WAVES_PER_COMPONENT_SAMPLE: usize = 24 + 6;

    fn waves(n: usize) -> usize {
        2 * Self::WAVES_PER_COMPONENT_SAMPLE * n
    }

    fn radiation(n: usize) -> usize {
        Self::RADIATION_PER_STATE * n + Self::RADIATION_FIXED
    }

    fn step(n: usize) -> usize {
        4 * Self::TABLE_STAGE + Self::radiation(n) + Self::REST
    }
}

/// This machine's FMA peak now [flop/ns]: 8 independent chains of 4-lane FMAs.
#[cfg(target_arch = "x86_64")]
fn peak_flops_per_ns() -> f64 {
    use std::arch::x86_64::*;
    #[target_feature(enable = "avx2,fma")]
    unsafe fn chains(n: usize, x: f64) -> f64 {
        let (a, b) = (_mm256_set1_pd(0.999_999_9), _mm256_set1_pd(1e-9));
        let mut acc = [_mm256_set1_pd(x); 8];
        for _ in 0..n {
            for v in acc.iter_mut() {
                *v = _mm256_fmadd_pd(*v, a, b);
            }
        }
        let mut out = [0.0; 4];
        _mm256_storeu_pd(out.as_mut_ptr(), acc.iter().fold(_mm256_setzero_pd(), |s, v| _mm256_add_pd(s, *v)));
        out.iter().sum()
    }
    let n = 2_000_000;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t0 = std::time::Instant::now();
        // SAFETY: main checked that this CPU has AVX2 and FMA
        black_box(unsafe { chains(n, black_box(1.0)) });
        best = best.min(t0.elapsed().as_secs_f64());
    }
    (n * 8 * 4 * 2) as f64 / (best * 1e9)
}

/// The components of the bench's sea (an irregular sea's default count).
const WAVE_COMPONENTS: usize = 200;

/// A beam sea of [`WAVE_COMPONENTS`] components over 0.3 to 2 rad/s (deep water) with
/// every DOF excited and a ramp over the first 27 s (the cost does not depend on the
/// values).
fn wave_excitation(displaced: bool) -> WaveExcitation {
    let n = WAVE_COMPONENTS;
    let omega: Vec<f64> = (0..n).map(|k| 0.3 + 1.7 * (k as f64 + 0.5) / n as f64).collect();
    let k: Vec<f64> = omega.iter().map(|w| w * w / 9.81).collect();
    let heading = vec![std::f64::consts::FRAC_PI_2; n];
    let coef: Vec<[(f64, f64); 6]> = (0..n)
        .map(|k| {
            std::array::from_fn(|j| (1e5 * (1.0 + j as f64) * (k as f64).cos(), 1e5 * (k as f64 + j as f64).sin()))
        })
        .collect();
    let ramp = Ramp { start: 0.0, duration: 27.0 };
    WaveExcitation::new(&omega, &k, &heading, &coef, ramp, [0.0, 0.0], displaced).expect("a valid sea")
}

fn best_of<F: FnMut() -> f64>(rounds: usize, mut f: F) -> f64 {
    (0..rounds).map(|_| f()).fold(f64::INFINITY, f64::min)
}

fn start_state() -> FreeState {
    let mut x = FreeState::zeros();
    x[2] = 2.0; // ship COG at the table's floating heave (the reference point 2 m below it)
    x[3] = 1.0;
    x[10] = 1.0;
    x[17] = 0.05; // roll rate
    x[16] = 0.3; // heave velocity
    x
}

/// ns per free step over `n` steps, and a check value of the final state.
#[inline(never)]
fn time_steps(sys: &System, n: usize) -> (f64, f64) {
    let x0 = start_state();
    let mut e = ForceStates::new(initial_extra(sys, 0.0, &Mech::Free(x0)));
    let mut ws = Workspace::new(sys);
    let mut x = x0;
    let t0 = std::time::Instant::now();
    for k in 0..n {
        x = step_free(sys, k as f64 * 0.01, &x, &mut e, 0.01, &mut ws).unwrap();
    }
    (t0.elapsed().as_secs_f64() / n as f64 * 1e9, x[17])
}

fn kinematics() -> ShipKinematics {
    ShipKinematics {
        time: 0.0,
        position: Vector3::new(0.3, -0.2, -1.9),
        rotation: lol_core::rotations::tait_bryan_matrix(0.3, 0.02, 1.0),
        velocity: Vector3::new(0.1, 0.2, 0.3),
        angular_velocity: Vector3::new(0.05, 0.01, 0.02),
    }
}

/// ns per table lookup as a stage's ship force.
#[inline(never)]
fn time_table(table: &HydrostaticTable, n: usize) -> f64 {
    let kin = kinematics();
    let t0 = std::time::Instant::now();
    for _ in 0..n {
        black_box(table.wrench(black_box(&kin), &[], &mut []).unwrap());
    }
    t0.elapsed().as_secs_f64() / n as f64 * 1e9
}

/// ns per radiation step: four stage outputs and the advance of the states.
#[inline(never)]
fn time_radiation(rad: &StateSpaceRadiation, n: usize) -> f64 {
    let kin = kinematics();
    let mut states = vec![0.0; rad.n_states()];
    for (k, s) in states.iter_mut().enumerate() {
        *s = 1e-3 * (k % 7) as f64;
    }
    let mut rates = vec![0.0; rad.n_states()];
    let mut scratch = vec![0.0; rad.scratch_len()];
    // the stages read the start states (held fixed: the cost is the same), and each step
    // but the first continues the last (the history values come from its advance)
    let start = states.clone();
    let t0 = std::time::Instant::now();
    for step in 0..n {
        for index in 0..4 {
            let stage = Stage { index, h: 0.01, start: &start, scratch: &mut scratch, continued: step > 0 };
            black_box(rad.stage_wrench(black_box(&kin), &states, &mut rates, stage).unwrap());
        }
        rad.finish_step(0.01, &mut states, &mut scratch);
    }
    black_box(&states);
    t0.elapsed().as_secs_f64() / n as f64 * 1e9
}

fn main() {
    // cargo bench passes `--bench`; the numbers are ours
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with('-')).collect();
    let n: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(20_000);
    #[cfg(target_arch = "x86_64")]
    let wide = std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma");
    #[cfg(not(target_arch = "x86_64"))]
    let wide = false;
    assert!(wide, "the floor is measured with AVX2 and FMA");
    let (table, rad) = (table(), radiation(ORDER_14));
    let damping = RollDamping::new(2e8, 0.0).unwrap();
    let forces: Vec<Arc<dyn ShipForce>> =
        vec![Arc::new(table.clone()), Arc::new(rad.clone()), Arc::new(damping.clone())];
    let sys = dissertation_system_with(9.81, false, forces);
    let in_waves = |displaced: bool| sys.with_force(Arc::new(wave_excitation(displaced))).expect("a valid system");
    let (mean, displaced) = (in_waves(false), in_waves(true));
    if let Some(mode) = args.get(1) {
        let which = match mode.as_str() {
            "calm" => &sys,
            "waves" => &mean,
            "displaced" => &displaced,
            other => panic!("the mode is calm, waves or displaced, got {other}"),
        };
        let (ns, check) = time_steps(which, n);
        println!("{mode}: {ns:.1} ns a free step ({n} steps) [check: roll rate {check:.15e}]");
        return;
    }
    let peak = peak_flops_per_ns();
    let bare = dissertation_system_with(9.81, false, vec![]);
    let glue = best_of(5, || time_steps(&bare, n).0);
    let with_table = dissertation_system_with(9.81, false, vec![Arc::new(table.clone()), Arc::new(damping.clone())]);
    let table_in_step = best_of(5, || time_steps(&with_table, n).0) - glue;
    let with_radiation = dissertation_system_with(9.81, false, vec![Arc::new(rad.clone())]);
    let radiation_in_step = best_of(5, || time_steps(&with_radiation, n).0) - glue;
    let mut check = 0.0;
    let step = best_of(5, || {
        let (ns, c) = time_steps(&sys, n);
        check = c;
        ns
    });
    let lookup = best_of(5, || time_table(&table, 10 * n));
    let radiation_14 = best_of(5, || time_radiation(&rad, n));
    let ns = n_model_states(ORDER_14);
    let rad_10 = radiation(ORDER_10);
    let radiation_10 = best_of(5, || time_radiation(&rad_10, n));
    let layout = (rad.n_states() - 1) / 2;
    println!(
        "FMA peak measured now: {peak:.1} flop/ns; radiation: {ns} model states in {layout} slots ({:.1} % inert)",
        100.0 * (1.0 - ns as f64 / layout as f64)
    );
    let row = |name: &str, t: f64, flops: usize| {
        let floor = flops as f64 / peak;
        println!("{name:>34}: {t:8.1} ns, {flops:6} flops, floor {floor:7.1} ns, {:5.1}x the floor", t / floor);
    };
    row("free RK4 step", step, Flops::step(ns));
    row("  its glue (no force models)", glue, Flops::REST);
    println!(
        "{:>34}: {:8.1} ns a stage (table and damping), {:.1} ns a step (radiation)",
        "  the parts in the step",
        table_in_step / 4.0,
        radiation_in_step
    );
    row("table lookup (one stage)", lookup, Flops::TABLE_STAGE);
    row("radiation (one step)", radiation_14, Flops::radiation(ns));
    let layout_10 = (rad_10.n_states() - 1) / 2;
    row(
        &format!("radiation at order 10 ({layout_10} slots)"),
        radiation_10,
        Flops::radiation(n_model_states(ORDER_10)),
    );
    println!(
        "{:>34}: {:8.3} ms for 6000 such steps [check: roll rate {check:.15e}]",
        "a 60 s run at dt 0.01 s",
        step * 6000.0 * 1e-6
    );
    // calm and waves side by side: alternating rounds, the best of each
    let cases = [("calm", &sys), ("waves, mean position", &mean), ("waves, displaced", &displaced)];
    let mut best = [f64::INFINITY; 3];
    let mut checks = [0.0; 3];
    for _ in 0..7 {
        for (i, (_, s)) in cases.iter().enumerate() {
            let (ns, c) = time_steps(s, n);
            best[i] = best[i].min(ns);
            checks[i] = c;
        }
    }
    println!("free step in waves ({WAVE_COMPONENTS} components, {BLOCK}-sample blocks), best of 7 alternating rounds:");
    for (i, (name, _)) in cases.iter().enumerate() {
        println!(
            "{name:>34}: {:8.1} ns, {:5.2}x calm [check: roll rate {:.15e}]",
            best[i],
            best[i] / best[0],
            checks[i]
        );
    }
    let wave_flops = Flops::waves(WAVE_COMPONENTS);
    println!(
        "{:>34}: {:8.1} ns a step, {wave_flops:6} flops, floor {:7.1} ns, {:5.1}x the floor",
        "  mean waves (direct sum floor)",
        best[1] - best[0],
        wave_flops as f64 / peak,
        (best[1] - best[0]) * peak / wave_flops as f64
    );
    // calm, drag and wind side by side: alternating rounds, the best of each
    let centre = Vector3::new(0.0, 0.0, 14.0);
    let steady = Wind::new(20.0, -std::f64::consts::FRAC_PI_2, 5000.0, 1.0, 1.225, centre, vec![], 0.0).unwrap();
    let samples: Vec<f64> = (0..57_600).map(|k| 2.0 * (k as f64 * 0.013).sin() + (k as f64 * 0.41).cos()).collect();
    let gusty = Wind::new(20.0, -std::f64::consts::FRAC_PI_2, 5000.0, 1.0, 1.225, centre, samples, 0.0625).unwrap();
    let drag = CrossFlowDrag::new(1025.0, 1.0, 9.0, 149.0, 20, Vector3::new(0.0, 0.0, -7.0)).unwrap();
    // each force alone: ns a wrench (four a step), over times that step through the gust
    let per_call = |f: &dyn ShipForce| {
        best_of(5, || {
            let mut k = kinematics();
            let mut rate = [0.0];
            let t0 = std::time::Instant::now();
            for i in 0..n {
                k.time = i as f64 * 0.005;
                black_box(f.wrench(black_box(&k), &[], &mut rate).unwrap());
            }
            t0.elapsed().as_secs_f64() / n as f64 * 1e9
        })
    };
    println!(
        "one wrench: drag {:.1} ns, steady wind {:.1} ns, gusty wind {:.1} ns (four a step)",
        per_call(&drag),
        per_call(&steady),
        per_call(&gusty)
    );
    let with = |f: Arc<dyn ShipForce>| sys.with_force(f).expect("a valid system");
    let with_drag = with(Arc::new(drag.clone()));
    let (with_steady, with_gusty) = (with(Arc::new(steady.clone())), with(Arc::new(gusty.clone())));
    let with_both = with_drag.with_force(Arc::new(gusty)).expect("a valid system");
    let cases = [
        ("calm", &sys),
        ("drag", &with_drag),
        ("steady wind", &with_steady),
        ("gusty wind", &with_gusty),
        ("drag and gusty wind", &with_both),
    ];
    let mut best = [f64::INFINITY; 5];
    for _ in 0..7 {
        for (i, (_, s)) in cases.iter().enumerate() {
            best[i] = best[i].min(time_steps(s, n).0);
        }
    }
    println!("free step with drag and wind, best of 7 alternating rounds:");
    for (i, (name, _)) in cases.iter().enumerate() {
        println!("{name:>34}: {:8.1} ns, {:+7.1} ns, {:5.3}x calm", best[i], best[i] - best[0], best[i] / best[0]);
    }
}
