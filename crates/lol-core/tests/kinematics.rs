//! Jacobian, velocity-product term and equations of motion of the coupled phase,
//! checked against central finite differences and the Newton-Euler equations of each
//! body with the recovered rope force.

mod common;
use common::{random_state, test_case};
use lol_core::dynamics::{coupled, coupled_kinematics, coupled_rates, jacobian, velocity_product, CoupledState};
use lol_core::rotations::{quat_normalize, quat_to_matrix};
use nalgebra::{Matrix3, SVector, Vector3};

/// Coordinates moved along the kinematic rates by `h` (speeds unchanged).
fn advance(sys: &lol_core::model::System, x: &CoupledState, h: f64) -> CoupledState {
    let r = coupled_rates(sys, 0.0, x, &[], &mut []).unwrap().rates;
    let mut y = *x;
    for i in 0..coupled::SPEEDS {
        y[i] += h * r[i];
    }
    quat_normalize(&mut y.as_mut_slice()[coupled::SHIP_QUAT..]);
    quat_normalize(&mut y.as_mut_slice()[coupled::LOAD_QUAT..]);
    y
}

fn axial(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]) * 0.5
}

/// Body velocities `[E v_S, S w_S, E v_L, L w_L]` by central differences of poses.
fn fd_body_velocities(sys: &lol_core::model::System, x: &CoupledState, h: f64) -> SVector<f64, 12> {
    let (xp, xm) = (advance(sys, x, h), advance(sys, x, -h));
    let (kp, km, k0) = (coupled_kinematics(sys, &xp), coupled_kinematics(sys, &xm), coupled_kinematics(sys, x));
    let vs = (Vector3::new(xp[0], xp[1], xp[2]) - Vector3::new(xm[0], xm[1], xm[2])) / (2.0 * h);
    let ws = axial(&(k0.r_es.transpose() * (kp.r_es - km.r_es))) / (2.0 * h);
    let vl = (kp.load_position - km.load_position) / (2.0 * h);
    let wl = axial(&(k0.r_el.transpose() * (kp.r_el - km.r_el))) / (2.0 * h);
    let mut v = SVector::<f64, 12>::zeros();
    v.fixed_rows_mut::<3>(0).copy_from(&vs);
    v.fixed_rows_mut::<3>(3).copy_from(&ws);
    v.fixed_rows_mut::<3>(6).copy_from(&vl);
    v.fixed_rows_mut::<3>(9).copy_from(&wl);
    v
}

#[test]
fn jacobian_matches_finite_differences() {
    let sys = test_case(0.0, false);
    for seed in 0..40 {
        let x = random_state(seed, 1.0);
        let k = coupled_kinematics(&sys, &x);
        let v = jacobian(&k) * k.u;
        let v_fd = fd_body_velocities(&sys, &x, 1e-6);
        let err = (v - v_fd).norm() / v.norm();
        assert!(err < 1e-6, "seed {seed}: relative error {err:e}");
    }
}

#[test]
fn velocity_product_matches_finite_differences() {
    let sys = test_case(0.0, false);
    for seed in 0..40 {
        let x = random_state(seed, 1.0);
        let k = coupled_kinematics(&sys, &x);
        let h = 1e-5;
        let (kp, km) =
            (coupled_kinematics(&sys, &advance(&sys, &x, h)), coupled_kinematics(&sys, &advance(&sys, &x, -h)));
        let jdot_u = (jacobian(&kp) - jacobian(&km)) * k.u / (2.0 * h);
        let b = velocity_product(&k);
        let err = (b - jdot_u).norm() / b.norm();
        assert!(err < 1e-6, "seed {seed}: relative error {err:e}, |b| = {}", b.norm());
    }
}

#[test]
fn accelerations_satisfy_newton_euler_of_each_body_with_the_rope_force() {
    // The rope force recovered from the load must (a) point along the rope, and (b)
    // with the opposite force at the crane tip satisfy the ship's Newton-Euler
    // equations, and (c) its moment about the load COG must turn the load.
    let sys = test_case(9.81, true);
    for seed in 0..20 {
        let x = random_state(seed, 0.5);
        let r = coupled_rates(&sys, 0.0, &x, &[], &mut []).unwrap();
        let k = coupled_kinematics(&sys, &x);
        let ud = r.rates.fixed_rows::<11>(coupled::SPEEDS).into_owned();
        let acc_l = k.g * ud + k.bias;
        let m_l = sys.load().mass();
        let f_c = acc_l * m_l - Vector3::new(0.0, 0.0, -m_l * sys.gravity());
        let rope_up = -(k.r_es * k.hook_from_tip).normalize();
        let perp = (f_c - rope_up * f_c.dot(&rope_up)).norm();
        assert!(perp < 1e-9 * f_c.norm(), "seed {seed}: rope force not along the rope ({perp:e})");
        assert!((r.tension - f_c.dot(&rope_up)).abs() < 1e-9 * f_c.norm());
        // Ship: m a = f_hydro + f_gravity - f_c ; I wdot + w x I w = n_hydro + r_tip x (-f_c)
        let kin = lol_core::dynamics::ship_kinematics_coupled(0.0, &x, &k);
        let w = lol_core::dynamics::ship_wrench(&sys, &kin, &[], &mut []).unwrap();
        let a_s = Vector3::new(ud[0], ud[1], ud[2]);
        let res_f = a_s * sys.ship().mass() - (w.force - f_c);
        assert!(res_f.norm() < 1e-8 * (w.force.norm() + f_c.norm()), "seed {seed}: ship force residual {res_f:?}");
        let ws = k.ship_omega;
        let wsd = Vector3::new(ud[3], ud[4], ud[5]);
        let tip = sys.crane_tips()[1];
        let n_c = tip.cross(&(k.r_es.transpose() * -f_c));
        let res_m = sys.ship().inertia() * wsd + ws.cross(&(sys.ship().inertia() * ws)) - (w.moment + n_c);
        assert!(res_m.norm() < 1e-8 * (w.moment.norm() + n_c.norm()), "seed {seed}: ship moment residual {res_m:?}");
        // Load: I wdot + w x I w = r_{COG->eye} x f_c (load axes)
        let wl = k.load_omega;
        let wld = Vector3::new(ud[8], ud[9], ud[10]);
        let n_l = sys.eyes()[1].cross(&(k.r_el.transpose() * f_c));
        let res_l = sys.load().inertia() * wld + wl.cross(&(sys.load().inertia() * wl)) - n_l;
        assert!(res_l.norm() < 1e-8 * n_l.norm().max(1.0), "seed {seed}: load moment residual {res_l:?}");
    }
}

#[test]
fn quaternion_state_gives_orthonormal_rotations() {
    let x = random_state(3, 1.0);
    let r = quat_to_matrix(&[x[3], x[4], x[5], x[6]]);
    assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
}

#[test]
fn tension_elimination_solves_eq_2_44_exactly() {
    // The time loop's 3 x 3 elimination against the literal J^T M_t J solve.
    use lol_core::dynamics::{ship_kinematics_coupled, ship_wrench, solve_coupled, solve_coupled_reference};
    let sys = test_case(9.81, true);
    for seed in 0..40 {
        let x = random_state(seed, 0.8);
        let k = coupled_kinematics(&sys, &x);
        let w = ship_wrench(&sys, &ship_kinematics_coupled(0.0, &x, &k), &[], &mut []).unwrap();
        let (fast, _) = solve_coupled(&sys, &k, &w, 0.0).unwrap();
        let reference = solve_coupled_reference(&sys, &k, &w).unwrap();
        let err = (fast - reference).norm() / reference.norm();
        assert!(err < 1e-10, "seed {seed}: relative difference {err:e}");
    }
}
