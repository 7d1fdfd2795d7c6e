//! The hydrostatic table's lookup: exact for data a tricubic Hermite spline
//! reproduces, the same bits with and without AVX2, and the pose taken from the ship's
//! rotation as the lookup at the ship's Tait-Bryan heel and trim.
use lol_core::forces::table::HydrostaticTable;
use lol_core::forces::{ShipForce, ShipKinematics};
use lol_core::rotations::{rot_x, rot_y, tait_bryan_matrix};
use lol_core::simd::Simd;
use nalgebra::Vector3;
use std::f64::consts::PI;

const GRID: (f64, f64, usize, usize, f64, f64, usize) = (-2.0, 0.5, 9, 24, -0.3, 0.1, 7);

/// Node data of `W_c = f_c(z) g_c(heel) h_c(trim)` (c = 3: the potential): cubics in heave and trim, in heel
/// `a + b cos(heel) + c sin(heel)`; with their exact derivatives.
fn table(reference: Vector3<f64>) -> HydrostaticTable {
    let (z0, dz, nz, nh, t0, dt, nt) = GRID;
    let n = nz * nh * nt;
    let (mut data, mut potential) = (vec![0.0; 8 * n * 3], vec![0.0; 8 * n]);
    for i in 0..nz {
        for j in 0..nh {
            for k in 0..nt {
                let (z, heel, trim) = (z0 + i as f64 * dz, -PI + j as f64 * 2.0 * PI / nh as f64, t0 + k as f64 * dt);
                let node = (i * nh + j) * nt + k;
                for c in 0..3 {
                    for (pqr, v) in exact(c, z, heel, trim).iter().enumerate() {
                        data[(pqr * n + node) * 3 + c] = *v;
                    }
                }
                // a potential of the same shape (only its lookup is tested here)
                for (pqr, v) in exact(3, z, heel, trim).iter().enumerate() {
                    potential[pqr * n + node] = *v;
                }
            }
        }
    }
    let (z0, dz, nz, nh, t0, dt, nt) = GRID;
    HydrostaticTable::new(z0, dz, nz, nh, t0, dt, nt, &data, Some(&potential), reference).unwrap()
}

/// `[W, dW/dtrim, dW/dheel, d2W/dheel dtrim, dW/dz, ...]` in the order `p * 4 + q * 2 + r`.
fn exact(c: usize, z: f64, heel: f64, trim: f64) -> [f64; 8] {
    let s = 1.0 + c as f64;
    let f = [2e7 * s - 3e6 * z + 4e5 * z * z - 2e4 * z * z * z, -3e6 + 8e5 * z - 6e4 * z * z];
    let g = [1.0 + 0.3 * s * heel.cos() - 0.7 * heel.sin(), -0.3 * s * heel.sin() - 0.7 * heel.cos()];
    let h = [1.0 - 0.5 * trim + 2.0 * s * trim * trim + 3.0 * trim.powi(3), -0.5 + 4.0 * s * trim + 9.0 * trim * trim];
    std::array::from_fn(|l| f[l >> 2] * g[(l >> 1) & 1] * h[l & 1])
}

#[test]
fn reproduces_cubics_in_heave_and_trim() {
    // heel at the nodes (the heel factor is not a cubic), heave and trim anywhere:
    // a tricubic Hermite spline is exact for cubics, so only rounding remains
    let t = table(Vector3::zeros());
    let (_, _, _, nh, _, _, _) = GRID;
    for j in 0..nh {
        let heel = -PI + j as f64 * 2.0 * PI / nh as f64;
        for (z, trim) in [(-1.73, 0.21), (0.37, -0.29), (1.99, 0.0), (-2.0, 0.3)] {
            let w = t.evaluate(z, heel, trim).unwrap();
            let u = t.potential(z, heel, trim).unwrap().unwrap();
            for (c, wc) in w.iter().chain([&u]).enumerate() {
                let e = exact(c, z, heel, trim)[0];
                assert!((wc - e).abs() <= 1e-12 * 1e8, "component {c} at {z} {heel} {trim}: {wc} vs {e}");
            }
        }
    }
}

#[test]
fn same_bits_with_and_without_avx2() {
    let wide = table(Vector3::new(1.0, -0.5, -2.0));
    let portable = wide.clone().with_simd(Simd::Portable);
    for k in 0..200 {
        let f = k as f64 / 200.0;
        let (z, heel, trim) = (-2.0 + 4.0 * f, -7.0 + 14.0 * f * f, -0.3 + 0.6 * (1.0 - f));
        assert_eq!(wide.evaluate(z, heel, trim), portable.evaluate(z, heel, trim));
        assert_eq!(wide.evaluate_with_gradient(z, heel, trim), portable.evaluate_with_gradient(z, heel, trim));
        assert_eq!(wide.potential(z, heel, trim), portable.potential(z, heel, trim));
        assert_eq!(wide.potential_with_gradient(z, heel, trim), portable.potential_with_gradient(z, heel, trim));
    }
}

#[test]
fn ship_force_is_the_lookup_at_the_tait_bryan_pose() {
    // the pose from R without trigonometry: the wrench of the table at the heel and trim
    // of R, moved from the reference point to the COG and into ship axes
    let reference = Vector3::new(1.0, -0.5, -2.0);
    let t = table(reference);
    for (k, (heel, trim, yaw)) in
        [(0.3, 0.02, 1.0), (-2.9, -0.25, -2.0), (3.1, 0.28, 0.1), (-0.7, 0.0, 3.0)].iter().enumerate()
    {
        let r = tait_bryan_matrix(*heel, *trim, *yaw);
        let r_hs = rot_y(*trim) * rot_x(*heel);
        let arm = r_hs * reference;
        let kin = ShipKinematics {
            time: 0.0,
            position: Vector3::new(3.0, -4.0, -0.3 + 0.4 * k as f64 - arm.z),
            rotation: r,
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
        };
        let w = t.wrench(&kin, &[], &mut []).unwrap();
        let v = t.evaluate(kin.position.z + arm.z, *heel, *trim).unwrap();
        let force = Vector3::new(0.0, 0.0, v[0]);
        let moment = r_hs.transpose() * (Vector3::new(v[1], v[2], 0.0) + arm.cross(&force));
        assert!((w.force - force).norm() <= 1e-12 * force.norm(), "{k}: {} vs {force}", w.force);
        assert!((w.moment - moment).norm() <= 1e-10 * moment.norm(), "{k}: {} vs {moment}", w.moment);
    }
}
