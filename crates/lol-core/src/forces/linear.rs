//! Linear hydrostatics: the comparison model that cannot capsize (Fig. 4.8).

use super::{ShipForce, ShipKinematics, Wrench};
use crate::error::{Error, Result};
use crate::rotations::{tait_bryan_angles, tait_bryan_rate_matrix_body};
use nalgebra::{Matrix3, Vector3};

/// Linear hydrostatics as generalized forces on the ship COG heave z and the
/// Tait-Bryan roll and pitch: `Q = [B, 0, 0] - K [z - z_ref, roll - roll_ref,
/// pitch - pitch_ref]`. It has the potential `V = -B z + x^T K x / 2`, so energy is
/// conserved. The generalized moments are mapped to a body moment `n` by
/// `P_b^T n = [Q_roll, Q_pitch, 0]` (virtual work, yaw unrestrained).
#[derive(Debug, Clone)]
pub struct LinearHydrostatics {
    pub stiffness: Matrix3<f64>,
    pub buoyancy: f64,
    pub z_ref: f64,
    pub roll_ref: f64,
    pub pitch_ref: f64,
}

impl LinearHydrostatics {
    pub fn new(stiffness: Matrix3<f64>, buoyancy: f64, z_ref: f64, roll_ref: f64, pitch_ref: f64) -> Result<Self> {
        if stiffness.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid("stiffness", "contains NaN or infinite values"));
        }
        let scale = stiffness.abs().max().max(f64::MIN_POSITIVE);
        if (stiffness - stiffness.transpose()).abs().max() > 1e-12 * scale {
            return Err(Error::invalid("stiffness", "must be symmetric (a linear model with a potential)"));
        }
        for (name, v) in [("buoyancy", buoyancy), ("z_ref", z_ref), ("roll_ref", roll_ref), ("pitch_ref", pitch_ref)] {
            if !v.is_finite() {
                return Err(Error::invalid(name, "must be finite"));
            }
        }
        Ok(LinearHydrostatics { stiffness, buoyancy, z_ref, roll_ref, pitch_ref })
    }

    fn deviation(&self, kin: &ShipKinematics) -> (Vector3<f64>, Vector3<f64>) {
        let a = tait_bryan_angles(&kin.rotation);
        (Vector3::new(kin.position.z - self.z_ref, a.x - self.roll_ref, a.y - self.pitch_ref), a)
    }
}

impl ShipForce for LinearHydrostatics {
    fn name(&self) -> &str {
        "linear hydrostatics"
    }

    fn wrench(&self, kin: &ShipKinematics, _s: &[f64], _r: &mut [f64]) -> Result<Wrench> {
        let (x, angles) = self.deviation(kin);
        let q = Vector3::new(self.buoyancy, 0.0, 0.0) - self.stiffness * x;
        // Solve P_b^T n = [q_roll, q_pitch, 0] in closed form (det P_b = cos(pitch)).
        let (sr, cr) = angles.x.sin_cos();
        let tp = angles.y.tan();
        let moment = Vector3::new(q.y, cr * q.z + sr * tp * q.y, -sr * q.z + cr * tp * q.y);
        debug_assert!({
            let p = tait_bryan_rate_matrix_body(angles.x, angles.y);
            // the rounding of the closed form grows with tan(pitch), i.e. with |n|
            (p.transpose() * moment - Vector3::new(q.y, q.z, 0.0)).norm() <= 1e-6 * (1.0 + q.norm() + moment.norm())
                || !moment.iter().all(|v| v.is_finite())
        });
        Ok(Wrench { force: Vector3::new(0.0, 0.0, q.x), moment })
    }

    fn potential_energy(&self, kin: &ShipKinematics) -> Option<f64> {
        let (x, _) = self.deviation(kin);
        Some(-self.buoyancy * kin.position.z + 0.5 * x.dot(&(self.stiffness * x)))
    }

    fn energy_role(&self) -> crate::forces::EnergyRole {
        crate::forces::EnergyRole::Potential
    }
}
