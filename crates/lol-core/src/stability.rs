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
    let steps = [1e-4 * reach, 1e-5, 1e-5];
    let mut k = Matrix3::zeros();
    for (c, &h) in steps.iter().enumerate() {
        let mut dp = Vector3::zeros();
        dp[c] = h;
        let col = -(q(&(p + dp))? - q(&(p - dp))?) / (2.0 * h);
        k.set_column(c, &col);
    }
    let asymmetry = (k - k.transpose()).abs().max() / k.abs().max().max(f64::MIN_POSITIVE);
    let k = 0.5 * (k + k.transpose());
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
