//! One RK4 step of the coupled phase (11 DOF) and of the free phase, on the
//! dissertation's test case with linear hydrostatics. `cargo bench -p lol-core`.

use criterion::{criterion_group, criterion_main, Criterion};
use lol_core::dynamics::release_load;
use lol_core::integrator::{step_coupled, step_free, ForceStates, Workspace};
use lol_core::statics::{static_state, Support};
use lol_core::test_case::dissertation_system;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let sys = dissertation_system(9.81, true);
    let (x0, _) = static_state(&sys, Support::BothRopes).unwrap();
    let (mut ws, mut e) = (Workspace::new(&sys), ForceStates::new(vec![]));
    // a moving state: 1 s into the coupled phase
    let mut x = x0;
    for k in 0..100 {
        x = step_coupled(&sys, k as f64 * 0.01, &x, &mut e, 0.01, &mut ws).unwrap().0;
    }
    c.bench_function("rk4 step, coupled phase (11 DOF)", |b| {
        b.iter(|| step_coupled(&sys, 1.0, black_box(&x), &mut e, 0.01, &mut ws).unwrap())
    });
    let f = release_load(&sys, &x);
    c.bench_function("rk4 step, free phase", |b| {
        b.iter(|| step_free(&sys, 1.0, black_box(&f), &mut e, 0.01, &mut ws).unwrap())
    });
}

/// One lookup of a hydrostatic table at the demo resolution (41 x 72 x 21 nodes),
/// alone and as the ship force of an RK4 stage (pose, wrench moved to the COG).
fn bench_table(c: &mut Criterion) {
    use lol_core::forces::table::HydrostaticTable;
    use lol_core::forces::{ShipForce, ShipKinematics};
    use nalgebra::Vector3;
    let (nz, nh, nt) = (41, 72, 21);
    let n = nz * nh * nt;
    // smooth synthetic data: the cost does not depend on the values
    let data: Vec<f64> = (0..8 * n * 3).map(|i| ((i % 97) as f64 * 0.37).sin() * 1e8).collect();
    let pot: Vec<f64> = (0..8 * n).map(|i| ((i % 89) as f64 * 0.11).cos() * 1e9).collect();
    let table =
        HydrostaticTable::new(-5.0, 0.25, nz, nh, -0.2, 0.02, nt, &data, Some(&pot), Vector3::new(1.0, 0.0, -2.0))
            .unwrap();
    let mut k = 0u64;
    c.bench_function("hydrostatic table lookup (fz, mx, my)", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let f = (k % 1000) as f64 * 1e-3;
            table.evaluate(black_box(-1.0 + 3.0 * f), black_box(-3.0 + 6.0 * f), black_box(-0.1 + 0.2 * f)).unwrap()
        })
    });
    let kin = ShipKinematics {
        time: 0.0,
        position: Vector3::new(0.0, 0.0, 0.5),
        rotation: lol_core::rotations::tait_bryan_matrix(0.3, 0.02, 1.0),
        velocity: Vector3::zeros(),
        angular_velocity: Vector3::zeros(),
    };
    c.bench_function("hydrostatic table as ship force (one RK4 stage)", |b| {
        b.iter(|| table.wrench(black_box(&kin), &[], &mut []).unwrap())
    });
}

criterion_group!(benches, bench, bench_table);
criterion_main!(benches);
