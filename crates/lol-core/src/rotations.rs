//! Rotations: unit quaternions for integration, DIN ISO 8855 Tait-Bryan angles for
//! reporting. Conventions: `docs/conventions.md`, sections "Frames" and "Attitudes".
//!
//! A rotation matrix `R_XY` maps Y-coordinates to X-coordinates (eq. 2.1). A unit
//! quaternion `q = [w, x, y, z]` stands for the same `R_XY`; its kinematics with the
//! angular velocity in body (Y) axes is `qdot = q (x) [0, omega] / 2`.

use crate::error::{Error, Result};
use nalgebra::{Matrix3, Vector3};

pub type Quat = [f64; 4];

/// Skew-symmetric matrix: `skew(a) * b == a x b` (the tilde operator of the text).
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

#[inline]
pub fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

#[inline]
pub fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

#[inline]
pub fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `Rz(yaw) Ry(pitch) Rx(roll)`, eq. (2.4).
pub fn tait_bryan_matrix(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    rot_z(yaw) * rot_y(pitch) * rot_x(roll)
}

/// Tait-Bryan angles `[roll, pitch, yaw]` of a rotation matrix, eq. (2.68) with the
/// atan2 arguments that invert eq. (2.5): roll = atan2(R32, R33),
/// pitch = -asin(R31), yaw = atan2(R21, R11). Roll and yaw in (-pi, pi].
pub fn tait_bryan_angles(r: &Matrix3<f64>) -> Vector3<f64> {
    let roll = r[(2, 1)].atan2(r[(2, 2)]);
    let pitch = -r[(2, 0)].clamp(-1.0, 1.0).asin();
    let yaw = r[(1, 0)].atan2(r[(0, 0)]);
    Vector3::new(roll, pitch, yaw)
}

/// The hull attitude without yaw at a heel and trim [rad], `Ry(trim) Rx(heel)` (DIN ISO
/// 8855): how a hydrostatic table and the point loads place the hull.
///
/// ```
/// use lol_core::rotations::{hull_attitude, tait_bryan_angles};
/// let r = hull_attitude(0.3, -0.1);
/// let angles = tait_bryan_angles(&r);
/// assert!((angles.x - 0.3).abs() < 1e-15 && (angles.y + 0.1).abs() < 1e-15 && angles.z.abs() < 1e-15);
/// ```
#[inline]
pub fn hull_attitude(heel: f64, trim: f64) -> Matrix3<f64> {
    rot_y(trim) * rot_x(heel)
}

/// [`tait_bryan_angles`] `[roll, pitch, yaw]` of quaternions `[w, x, y, z]` of any
/// finite, nonzero length: each is divided by its largest component first, so that a
/// tiny or huge one neither under- nor overflows. A quaternion without a finite,
/// nonzero component is no attitude: an error naming its index.
///
/// ```
/// use lol_core::rotations::tait_bryan_angles_of_quats;
/// let half = 0.25_f64; // a roll of 0.5 rad about x, at two lengths
/// let q = [half.cos(), half.sin(), 0.0, 0.0];
/// let angles = tait_bryan_angles_of_quats(&[q, q.map(|c| 1e-200 * c)]).unwrap();
/// assert!((angles[0].x - 0.5).abs() < 1e-15 && angles[1] == angles[0]);
/// assert!(tait_bryan_angles_of_quats(&[[0.0; 4]]).is_err());
/// assert!(tait_bryan_angles_of_quats(&[[1.0, f64::NAN, 0.0, 0.0]]).is_err());
/// ```
pub fn tait_bryan_angles_of_quats(quats: &[Quat]) -> Result<Vec<Vector3<f64>>> {
    quats
        .iter()
        .enumerate()
        .map(|(i, q)| {
            // f64::max passes over a NaN, so finiteness is checked on every component
            if let Some(bad) = q.iter().find(|v| !v.is_finite()) {
                return Err(Error::invalid(
                    &format!("quaternion {i}"),
                    format!("has a component {bad}: it is no attitude"),
                ));
            }
            let big = q.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            if big == 0.0 {
                return Err(Error::invalid(&format!("quaternion {i}"), "is zero: it is no attitude"));
            }
            Ok(tait_bryan_angles(&quat_to_matrix(&q.map(|c| c / big))))
        })
        .collect()
}

/// Roll and pitch of [`tait_bryan_angles`] alone (no yaw: one atan2 less).
#[inline]
pub fn roll_pitch(r: &Matrix3<f64>) -> (f64, f64) {
    (r[(2, 1)].atan2(r[(2, 2)]), -r[(2, 0)].clamp(-1.0, 1.0).asin())
}

/// Heel and trim ([`roll_pitch`]) of a rotation `R = Rz(yaw) Ry(trim) Rx(heel)` and the
/// hull attitude without yaw, `Ry(trim) Rx(heel)`, built from R's bottom row without
/// sines or cosines: `R31 = -sin(trim)`, `R32 = cos(trim) sin(heel)`,
/// `R33 = cos(trim) cos(heel)`, so `cos(trim) = sqrt(R32^2 + R33^2)` (trim in
/// [-90, 90] deg) and `sin(heel), cos(heel) = R32, R33 / cos(trim)`. The two angles
/// themselves take one inverse trigonometric call each. At trim +-90 deg (heel
/// undefined) the heel is taken as 0.
#[inline]
pub fn heel_trim_attitude(r: &Matrix3<f64>) -> (f64, f64, Matrix3<f64>) {
    let (heel, trim) = roll_pitch(r);
    let st = (-r[(2, 0)]).clamp(-1.0, 1.0);
    let ct = (r[(2, 1)] * r[(2, 1)] + r[(2, 2)] * r[(2, 2)]).sqrt();
    let (sh, ch) = if ct > 0.0 { (r[(2, 1)] / ct, r[(2, 2)] / ct) } else { (0.0, 1.0) };
    let hull = Matrix3::new(ct, st * sh, st * ch, 0.0, ch, -sh, -st, ct * sh, ct * ch);
    (heel, trim, hull)
}

/// Roll of [`tait_bryan_angles`] straight from a unit quaternion `[w, x, y, z]`:
/// `atan2(R_32, R_33)` with `R_32 = 2 (y z + w x)`, `R_33 = 1 - 2 (x^2 + y^2)`.
#[inline]
pub fn roll_of_quat(q: &[f64]) -> f64 {
    // the very arithmetic of tait_bryan_angles(quat_to_matrix(q)).x: the same bits
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let s = 2.0 / n2;
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    (s * (y * z + w * x)).atan2(1.0 - s * (x * x + y * y))
}

/// Body-axes angular velocity from Tait-Bryan rates: `omega_Y = P(roll, pitch) * rates`,
/// for `R = Rz(yaw) Ry(pitch) Rx(roll)`. It is `R^T` times eq. (2.23); singular at
/// pitch = +-90 deg.
pub fn tait_bryan_rate_matrix_body(roll: f64, pitch: f64) -> Matrix3<f64> {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    Matrix3::new(1.0, 0.0, -sp, 0.0, cr, sr * cp, 0.0, -sr, cr * cp)
}

/// Parent-axes angular velocity from Tait-Bryan rates, eqs. (2.23), (2.25):
/// `omega_X = P(pitch, yaw) * rates` for `R_XY = Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn tait_bryan_rate_matrix_parent(pitch: f64, yaw: f64) -> Matrix3<f64> {
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    Matrix3::new(cp * cy, -sy, 0.0, cp * sy, cy, 0.0, -sp, 0.0, 1.0)
}

/// Rotation matrix of a quaternion; the quaternion is normalised first, so a slightly
/// drifted state still gives an orthonormal matrix.
#[inline]
pub fn quat_to_matrix(q: &Quat) -> Matrix3<f64> {
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let s = 2.0 / n2;
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    Matrix3::new(
        1.0 - s * (y * y + z * z),
        s * (x * y - w * z),
        s * (x * z + w * y),
        s * (x * y + w * z),
        1.0 - s * (x * x + z * z),
        s * (y * z - w * x),
        s * (x * z - w * y),
        s * (y * z + w * x),
        1.0 - s * (x * x + y * y),
    )
}

/// Unit quaternion of a rotation matrix (Shepperd's method, stable for every rotation).
/// Sign: `w >= 0`.
pub fn matrix_to_quat(r: &Matrix3<f64>) -> Quat {
    let tr = r[(0, 0)] + r[(1, 1)] + r[(2, 2)];
    let q = if tr >= r[(0, 0)] && tr >= r[(1, 1)] && tr >= r[(2, 2)] {
        let s = (1.0 + tr).sqrt() * 2.0;
        [0.25 * s, (r[(2, 1)] - r[(1, 2)]) / s, (r[(0, 2)] - r[(2, 0)]) / s, (r[(1, 0)] - r[(0, 1)]) / s]
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        let s = (1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]).sqrt() * 2.0;
        [(r[(2, 1)] - r[(1, 2)]) / s, 0.25 * s, (r[(0, 1)] + r[(1, 0)]) / s, (r[(0, 2)] + r[(2, 0)]) / s]
    } else if r[(1, 1)] >= r[(2, 2)] {
        let s = (1.0 - r[(0, 0)] + r[(1, 1)] - r[(2, 2)]).sqrt() * 2.0;
        [(r[(0, 2)] - r[(2, 0)]) / s, (r[(0, 1)] + r[(1, 0)]) / s, 0.25 * s, (r[(1, 2)] + r[(2, 1)]) / s]
    } else {
        let s = (1.0 - r[(0, 0)] - r[(1, 1)] + r[(2, 2)]).sqrt() * 2.0;
        [(r[(1, 0)] - r[(0, 1)]) / s, (r[(0, 2)] + r[(2, 0)]) / s, (r[(1, 2)] + r[(2, 1)]) / s, 0.25 * s]
    };
    let sign = if q[0] < 0.0 { -1.0 } else { 1.0 };
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    [sign * q[0] / n, sign * q[1] / n, sign * q[2] / n, sign * q[3] / n]
}

/// `qdot = q (x) [0, omega] / 2` with omega in body axes.
#[inline]
pub fn quat_rate(q: &Quat, omega_body: &Vector3<f64>) -> Quat {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    let (a, b, c) = (omega_body.x, omega_body.y, omega_body.z);
    [
        0.5 * (-x * a - y * b - z * c),
        0.5 * (w * a + y * c - z * b),
        0.5 * (w * b + z * a - x * c),
        0.5 * (w * c + x * b - y * a),
    ]
}

#[inline]
pub fn quat_normalize(q: &mut [f64]) {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    for v in q.iter_mut().take(4) {
        *v /= n;
    }
}

/// The rotation matrix of a rotation vector (Rodrigues).
pub fn rotation_vector(v: &Vector3<f64>) -> Matrix3<f64> {
    let angle = v.norm();
    if angle < 1e-300 {
        return Matrix3::identity();
    }
    let kx = skew(&(v / angle));
    Matrix3::identity() + kx * angle.sin() + kx * kx * (1.0 - angle.cos())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_angles(k: u64) -> (f64, f64, f64) {
        // deterministic pseudo-random angles, pitch away from +-90 deg
        let f = |i: u64| ((k * 7919 + i * 104729) % 1000) as f64 / 1000.0;
        ((f(1) - 0.5) * 6.0, (f(2) - 0.5) * 3.0, (f(3) - 0.5) * 6.0)
    }

    #[test]
    fn tait_bryan_round_trip_and_eq_2_5() {
        for k in 0..50 {
            let (r, p, y) = random_angles(k);
            let m = tait_bryan_matrix(r, p, y);
            // eq. (2.5), element (3,2) = sin(phi) cos(theta), (1,3) = cos phi sin theta cos psi + sin phi sin psi
            assert!((m[(2, 1)] - r.sin() * p.cos()).abs() < 1e-15);
            assert!((m[(0, 2)] - (r.cos() * p.sin() * y.cos() + r.sin() * y.sin())).abs() < 1e-15);
            let a = tait_bryan_angles(&m);
            assert!((a - Vector3::new(r, p, y)).norm() < 1e-12, "{a:?} vs {r} {p} {y}");
            let q = matrix_to_quat(&m);
            assert!((quat_to_matrix(&q) - m).norm() < 1e-14);
            // the shortcuts give the same angles
            assert!((roll_of_quat(&q) - r).abs() < 1e-12, "roll from the quaternion {} vs {r}", roll_of_quat(&q));
            assert_eq!(roll_pitch(&m), (a.x, a.y));
            let (heel, trim, hull) = heel_trim_attitude(&m);
            assert_eq!((heel, trim), (a.x, a.y));
            assert!((hull - rot_y(p) * rot_x(r)).abs().max() < 4.0 * f64::EPSILON, "{hull} vs Ry Rx");
            assert!((rot_z(y) * hull - m).abs().max() < 4.0 * f64::EPSILON);
        }
    }

    #[test]
    fn rate_matrices_match_finite_differences() {
        // omega from Rdot R^T (eq. 2.19) against P * rates
        for k in 0..20 {
            let (r, p, y) = random_angles(k);
            let rates = Vector3::new(0.3, -0.7, 1.1);
            let h = 1e-6;
            let m = |t: f64| tait_bryan_matrix(r + t * rates.x, p + t * rates.y, y + t * rates.z);
            let rdot = (m(h) - m(-h)) / (2.0 * h);
            let w_parent = rdot * m(0.0).transpose();
            let w_parent = Vector3::new(w_parent[(2, 1)], w_parent[(0, 2)], w_parent[(1, 0)]);
            let w_body = m(0.0).transpose() * w_parent;
            assert!((tait_bryan_rate_matrix_parent(p, y) * rates - w_parent).norm() < 1e-8);
            assert!((tait_bryan_rate_matrix_body(r, p) * rates - w_body).norm() < 1e-8);
        }
    }

    #[test]
    fn quaternion_rate_is_body_angular_velocity() {
        let q = matrix_to_quat(&tait_bryan_matrix(0.4, -1.2, 2.5));
        let w = Vector3::new(0.2, -0.5, 0.9);
        let h = 1e-6;
        let qd = quat_rate(&q, &w);
        let step = |s: f64| {
            let mut qq = [q[0] + s * qd[0], q[1] + s * qd[1], q[2] + s * qd[2], q[3] + s * qd[3]];
            quat_normalize(&mut qq);
            quat_to_matrix(&qq)
        };
        let rdot = (step(h) - step(-h)) / (2.0 * h);
        let r = quat_to_matrix(&q);
        let wb = r.transpose() * rdot; // skew(omega_body)
        let wb = Vector3::new(wb[(2, 1)], wb[(0, 2)], wb[(1, 0)]);
        assert!((wb - w).norm() < 1e-8);
    }
}
