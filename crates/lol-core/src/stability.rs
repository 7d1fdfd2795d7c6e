//! The initial stability at a static state: the stiffness of the ship's applied forces
//! about its COG and the metacentric height GM, with the load on its ropes or the ship
//! alone.

use crate::error::{Error, Result};
use crate::model::System;
use crate::rotations::tait_bryan_matrix;
use crate::statics::{residual, static_pose, wrench_at_rest, Support};
use nalgebra::{Matrix3, Vector3};

/// The hydrostatic stiffness and GM at a static state ([`metacentric_height`]).
#[derive(Debug, Clone, Copy)]
pub struct Stability {
    /// Metacentric height [m] (docs/conventions.md, "GM of a loading condition").
    pub gm: f64,
    /// Stiffness `K = -dQ/d(z, roll, pitch)` of the ship's applied forces about its COG
    /// (symmetrised), rows/columns heave, roll, pitch [N/m, N, N m].
    pub stiffness: Matrix3<f64>,
    /// `max |K - K^T| / max |K|` before symmetrising: large where the hydrostatics are not smooth.
    pub asymmetry: f64,
    /// The static pose (heave of the COG, roll, pitch) it was taken at.
    pub pose: Vector3<f64>,
}

/// GM at the static state with the load as `support` says (or the ship alone): the roll
/// stiffness about the ship COG with heave and pitch free (Schur complement of the 3x3
/// stiffness of the ship's applied forces, by central differences), minus the upsetting
/// moment of the suspended load (rope tensions times the tip heights above the COG, ship
/// axes), over the total weight. For an upright ship: KM - KG with the load's weight at
/// the tip height.
pub fn metacentric_height(sys: &System, support: Support) -> Result<Stability> {
    let p = static_pose(sys, support, None)?;
    let (_, hang) = residual(sys, &p, support)?;
    // generalized forces of the ship's applied forces (gravity on the ship has no moment)
    let q = |x: &Vector3<f64>| -> Result<Vector3<f64>> {
        let r_es = tait_bryan_matrix(x.y, x.z, 0.0);
        let w = wrench_at_rest(sys, &Vector3::new(0.0, 0.0, x.x), &r_es)?;
        let m = r_es * w.moment;
        // roll turns about Ry(pitch) e_x, pitch about e_y (E axes, yaw zero)
        let (sp, cp) = x.z.sin_cos();
        Ok(Vector3::new(w.force.z, cp * m.x - sp * m.z, m.y))
    };
    let reach = sys.crane_tips().iter().map(|t| t.norm()).fold(1.0, f64::max);
    let steps = difference_steps(reach);
    let poses = difference_poses(&p, &steps);
    let mut values = [Vector3::zeros(); 6];
    for (v, x) in values.iter_mut().zip(&poses) {
        *v = q(x)?;
    }
    let (k, asymmetry) = stiffness_from_differences(&values, &steps);
    let free = nalgebra::Matrix2::new(k[(0, 0)], k[(0, 2)], k[(2, 0)], k[(2, 2)]);
    let coupling = nalgebra::Vector2::new(k[(0, 1)], k[(2, 1)]);
    let solved = free.lu().solve(&coupling).ok_or_else(|| {
        Error::Numerical("the heave-pitch hydrostatic stiffness is singular: no GM with heave and pitch free".into())
    })?;
    let k44 = k[(1, 1)] - coupling.dot(&solved);
    let upsetting: f64 = hang.tensions.iter().zip(sys.crane_tips()).map(|(t, tip)| t * tip.z).sum();
    let load = if support == Support::ShipAlone { 0.0 } else { sys.load().mass() };
    let weight = (sys.ship().mass() + load) * sys.gravity();
    if weight.is_nan() || weight <= 0.0 {
        return Err(Error::invalid("gravity", "must be positive for a GM"));
    }
    Ok(Stability { gm: (k44 - upsetting) / weight, stiffness: k, asymmetry, pose: p })
}

/// The steps of the central differences of a hydrostatic stiffness in (heave, roll,
/// pitch): `1e-4 length` [m] (`length` the size of the problem: the crane's reach, a
/// hull's extent) and `1e-5` rad. The one scheme of [`metacentric_height`] and of
/// Python's `linearize` ([`difference_poses`], [`stiffness_from_differences`]).
pub fn difference_steps(length: f64) -> Vector3<f64> {
    Vector3::new(1e-4 * length, 1e-5, 1e-5)
}

/// The six poses of the central differences about `x`: `x + h_c e_c`, then
/// `x - h_c e_c`, for c = heave, roll, pitch.
pub fn difference_poses(x: &Vector3<f64>, steps: &Vector3<f64>) -> [Vector3<f64>; 6] {
    let mut out = [*x; 6];
    for c in 0..3 {
        let mut dx = Vector3::zeros();
        dx[c] = steps[c];
        out[2 * c] = x + dx;
        out[2 * c + 1] = x - dx;
    }
    out
}

/// The stiffness `K = -dQ/dx` by central differences from the generalized forces `q`
/// at the [`difference_poses`] with `steps`, symmetrised, and its asymmetry before
/// symmetrising, `max |K - K^T| / max |K|` (large where the hydrostatics are not smooth).
///
/// ```
/// use lol_core::stability::{difference_poses, difference_steps, stiffness_from_differences};
/// use nalgebra::{Matrix3, Vector3};
/// let k = Matrix3::new(2.0, 0.0, 0.5, 0.0, 3.0, 0.0, 0.5, 0.0, 4.0);
/// let x = Vector3::new(1.0, 0.1, 0.0);
/// let steps = difference_steps(10.0);
/// let q = difference_poses(&x, &steps).map(|p| -(k * p));
/// let (got, asymmetry) = stiffness_from_differences(&q, &steps);
/// assert!((got - k).abs().max() < 1e-9 && asymmetry < 1e-9);
/// ```
pub fn stiffness_from_differences(q: &[Vector3<f64>; 6], steps: &Vector3<f64>) -> (Matrix3<f64>, f64) {
    let mut k = Matrix3::zeros();
    for (c, &h) in steps.iter().enumerate() {
        let col = -(q[2 * c] - q[2 * c + 1]) / (2.0 * h);
        k.set_column(c, &col);
    }
    let asymmetry = (k - k.transpose()).abs().max() / k.abs().max().max(f64::MIN_POSITIVE);
    (0.5 * (k + k.transpose()), asymmetry)
}
