//! The cost of one RK4 step of each phase of the test case (linear hydrostatics, no
//! other force model: the phases' own arithmetic), side by side, the best of 5 rounds:
//! coupled, free, and the two-rope phase with rigid and with elastic ropes (with the
//! hanging phase beside the latter).
//!
//!     cargo run --release -p lol-core --features test-fixtures --example phase_steps [-- steps]
use lol_core::integrator::{step_coupled, step_free, step_hanging, step_tandem, ForceStates, Workspace};
use lol_core::model::{Rope, System};
use lol_core::state::Mech;
use lol_core::statics::start_mech;
use lol_core::tandem::tandem_of;
use lol_core::test_case::dissertation_system;

fn best(n: usize, mut f: impl FnMut(usize)) -> f64 {
    (0..5)
        .map(|_| {
            let t0 = std::time::Instant::now();
            for k in 0..n {
                f(k);
            }
            t0.elapsed().as_secs_f64() / n as f64 * 1e6
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let rigid = dissertation_system(9.81, true);
    let rope = Rope { ea: Some(7.5e7), falls: 16, ..Rope::RIGID };
    let elastic: System =
        rigid.with_geometry(*rigid.crane_tips(), rigid.hook_length()).unwrap().with_ropes([rope, rope]).unwrap();
    let h = 0.001;
    let run = |sys: &System, what: &str| -> f64 {
        let mech = start_mech(sys).unwrap();
        let (mut ws, mut e) = (Workspace::new(sys), ForceStates::new(vec![]));
        let mut x = tandem_of(sys, &mech).unwrap();
        x[20] = 0.2; // the load swings a little
        let us = match (what, mech) {
            ("tandem", _) => best(n, |k| x = step_tandem(sys, k as f64 * h, &x, &mut e, h, &mut ws).unwrap().0),
            ("free", _) => best(n, |k| x = step_free(sys, k as f64 * h, &x, &mut e, h, &mut ws).unwrap()),
            ("hanging", _) => best(n, |k| x = step_hanging(sys, k as f64 * h, &x, &mut e, h, &mut ws).unwrap().0),
            (_, Mech::Coupled(mut c)) => {
                best(n, |k| c = step_coupled(sys, k as f64 * h, &c, &mut e, h, &mut ws).unwrap().0)
            }
            _ => f64::NAN,
        };
        println!("{what:>8} ({}): {us:.3} us per step", if sys.elastic() { "elastic" } else { "rigid" });
        us
    };
    let coupled = run(&rigid, "coupled");
    let free = run(&rigid, "free");
    let tandem = run(&rigid, "tandem");
    let hanging = run(&elastic, "hanging");
    let tandem_e = run(&elastic, "tandem");
    println!(
        "rigid two-rope / coupled {:.2}, / free {:.2}; elastic two-rope / hanging {:.2}",
        tandem / coupled,
        tandem / free,
        tandem_e / hanging
    );
}
