//! Viscous roll damping of the ship (eq. 2.115): a moment about the ship's x axis,
//! in ship axes, `n = -[d44 p + d44q |p| p, 0, 0]` with p the roll rate
//! `S_omega_ES . e_x`. d44 from Ikeda's method without its wave part (eq. 2.114;
//! `lossofload.ikeda`). One state accumulates the work done on the ship.

use crate::error::{Error, Result};
use crate::forces::{ShipForce, ShipKinematics, Wrench};
use nalgebra::Vector3;

#[derive(Debug, Clone)]
pub struct RollDamping {
    /// Linear coefficient d44 [N m s/rad].
    pub linear: f64,
    /// Quadratic coefficient [N m s^2/rad^2].
    pub quadratic: f64,
}

impl RollDamping {
    pub fn new(linear: f64, quadratic: f64) -> Result<Self> {
        for (name, v) in [("linear roll damping", linear), ("quadratic roll damping", quadratic)] {
            if !v.is_finite() || v < 0.0 {
                return Err(Error::invalid(name, format!("must be finite and >= 0, got {v}")));
            }
        }
        Ok(RollDamping { linear, quadratic })
    }
}

impl ShipForce for RollDamping {
    fn name(&self) -> &str {
        "viscous roll damping"
    }

    fn n_states(&self) -> usize {
        1
    }

    fn work_state(&self) -> Option<usize> {
        Some(0)
    }

    /// The moment opposes the roll rate: its power `-(d44 p^2 + d44q |p| p^2)` is never positive.
    fn energy_role(&self) -> crate::forces::EnergyRole {
        crate::forces::EnergyRole::Dissipative
    }

    fn wrench(&self, kin: &ShipKinematics, _states: &[f64], rates: &mut [f64]) -> Result<Wrench> {
        let p = kin.angular_velocity.x;
        let m = -(self.linear * p + self.quadratic * p.abs() * p);
        rates[0] = m * p;
        Ok(Wrench { force: Vector3::zeros(), moment: Vector3::new(m, 0.0, 0.0) })
    }
}
