//! Free-phase RK4 steps of the test case with a demo-sized radiation model (36
//! elements, 323 states), side by side: the closed-form stepping with and without
//! AVX2 (same bits, so only speed), and the generic RK4 of the same states. For profilers and for ratios. The
//! element sizes are the demo ship's (30 elements of 7 states, 6 of 18-19: 323).
//!
//!     cargo bench -p lol-core --bench radiation_step [-- steps [variant]]
use lol_core::dynamics::FreeState;
use lol_core::forces::radiation::StateSpaceRadiation;
use lol_core::forces::ShipForce;
use lol_core::integrator::{step_free, ForceStates, Workspace};
use lol_core::model::System;
use lol_core::simd::Simd;
use lol_core::state::{initial_extra, Mech};
use lol_core::test_case::{dissertation_system_with, synthetic_radiation, GenericRk4};

fn radiation() -> StateSpaceRadiation {
    synthetic_radiation(|i, j| if i == j { 19 } else { 7 }, 1e6)
}

fn system(rad: std::sync::Arc<dyn ShipForce>) -> System {
    dissertation_system_with(9.81, true, vec![rad])
}

fn time(sys: &System, n: usize) -> (f64, f64) {
    let mut x = FreeState::zeros();
    x[3] = 1.0;
    x[10] = 1.0;
    x[17] = 0.05; // roll rate
    x[16] = 0.3; // heave velocity
    let mech = Mech::Free(x);
    let mut e = ForceStates::new(initial_extra(sys, 0.0, &mech));
    let mut ws = Workspace::new(sys);
    let t0 = std::time::Instant::now();
    for k in 0..n {
        x = step_free(sys, k as f64 * 0.01, &x, &mut e, 0.01, &mut ws).unwrap();
    }
    (t0.elapsed().as_secs_f64() / n as f64 * 1e6, x[3] + e.values()[0])
}

fn main() {
    // cargo bench passes `--bench`; the numbers are ours
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with('-')).collect();
    let n: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let variants: [(&str, System); 3] = [
        ("closed form, AVX2+FMA", system(std::sync::Arc::new(radiation().with_simd(Simd::Avx2Fma)))),
        ("closed form, portable", system(std::sync::Arc::new(radiation().with_simd(Simd::Portable)))),
        ("generic RK4", system(std::sync::Arc::new(GenericRk4(radiation())))),
    ];
    // a second argument picks one variant (for a profiler)
    let only: Option<usize> = args.get(1).and_then(|s| s.parse().ok());
    let mut best = [f64::INFINITY; 3];
    let mut check = [0.0; 3];
    for _round in 0..5 {
        for (v, (_, sys)) in variants.iter().enumerate() {
            if only.is_some_and(|o| o != v) {
                continue;
            }
            let (us, c) = time(sys, n);
            best[v] = best[v].min(us);
            check[v] = c;
        }
    }
    for (v, (name, _)) in variants.iter().enumerate() {
        println!("{name:>22}: {:.3} us per free step [check {:.15e}]", best[v], check[v]);
    }
}
