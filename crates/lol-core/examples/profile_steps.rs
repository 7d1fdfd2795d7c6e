//! Runs many coupled RK4 steps of the test case, for profilers (callgrind, perf).
use lol_core::integrator::{step_coupled, ForceStates, Workspace};
use lol_core::statics::{static_state, Support};
use lol_core::test_case::dissertation_system;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let sys = dissertation_system(9.81, true);
    let (mut x, _) = static_state(&sys, Support::BothRopes).unwrap();
    let (mut ws, mut e) = (Workspace::new(&sys), ForceStates::new(vec![]));
    let t0 = std::time::Instant::now();
    for k in 0..n {
        x = step_coupled(&sys, k as f64 * 0.001, &x, &mut e, 0.001, &mut ws).unwrap().0;
    }
    let el = t0.elapsed().as_secs_f64();
    println!("{:.3} us per coupled step ({n} steps), final z {:.6}", el / n as f64 * 1e6, x[2]);
}
