//! Quadratic cross-flow drag of the underwater hull in sway and yaw
//! (`docs/conventions.md`, "Wind and cross-flow drag").
//!
//! The lateral plane is a rectangle of length L and draught T in the ship's x-z plane,
//! centred at C (ship axes from the ship COG, turning with the ship): strips at
//! `x_i = C_x + (i + 1/2 - n/2) L / n`, `i = 0..n`, their points `P_i = (x_i, C_y, C_z)`.
//! The force acts along `n`, the horizontal unit vector of the ship's y axis (the beam
//! direction in plan), on the plane's projection normal to it, `T h` per unit length
//! (`h = |horizontal part of e_y|`, cos of the heel at level trim): the rule of the
//! wind's windage (`forces::wind`), so that the two make a horizontal couple whose lever
//! turns with the ship. A strip moves sideways at `v_i = n . v_P_i` (relative to still
//! water), which is linear in x: `v_i = b_0 + x_i b_1`, `b_1 = omega . (e_x x n)` (the yaw
//! rate for the level ship), `b_0` the velocity of `(0, C_y, C_z)` along n (sway and the
//! roll rate's part); it carries `f_i = -1/2 rho C_D T h (L / n) |v_i| v_i`: the midpoint
//! rule of `dF = -1/2 rho C_D T h |v(x)| v(x) dx` over the length. The force is
//! `n sum f_i`, its moment `sum P_i x (f_i n)`: the yaw moment from the same integral,
//! the roll moment of the force at C's height. Each strip's power `f_i v_i` is never
//! positive: the force only dissipates. One state accumulates its work on the ship.

use crate::error::{Error, Result};
use crate::forces::wind::beam_direction;
use crate::forces::{EnergyRole, ShipForce, ShipKinematics, Wrench};
use nalgebra::Vector3;

/// The cross-flow drag of one hull.
#[derive(Debug, Clone)]
pub struct CrossFlowDrag {
    /// `1/2 rho C_D T L / n` [kg/m] per strip.
    per_strip: f64,
    stations: Vec<f64>,
    centre: Vector3<f64>,
}

impl CrossFlowDrag {
    /// `rho` [kg/m^3], `coefficient` C_D, `draught` T and `length` L [m], `strips` n,
    /// `centre` C in ship axes from the ship COG [m].
    pub fn new(
        rho: f64,
        coefficient: f64,
        draught: f64,
        length: f64,
        strips: usize,
        centre: Vector3<f64>,
    ) -> Result<Self> {
        let name = "cross-flow drag";
        for (what, v) in
            [("water density", rho), ("coefficient", coefficient), ("draught", draught), ("length", length)]
        {
            if !v.is_finite() || v < 0.0 {
                return Err(Error::invalid(name, format!("its {what} must be finite and >= 0, got {v}")));
            }
        }
        if strips == 0 || !centre.iter().all(|c| c.is_finite()) {
            return Err(Error::invalid(
                name,
                format!("needs at least one strip and a finite centre, got {strips} strips"),
            ));
        }
        let dx = length / strips as f64;
        let stations = (0..strips).map(|i| centre.x + (i as f64 + 0.5 - strips as f64 / 2.0) * dx).collect();
        Ok(CrossFlowDrag { per_strip: 0.5 * rho * coefficient * draught * dx, stations, centre })
    }
}

impl ShipForce for CrossFlowDrag {
    fn name(&self) -> &str {
        "cross-flow drag"
    }

    fn n_states(&self) -> usize {
        1
    }

    fn work_state(&self) -> Option<usize> {
        Some(0)
    }

    /// Every strip's force opposes its own velocity.
    fn energy_role(&self) -> EnergyRole {
        EnergyRole::Dissipative
    }

    fn wrench(&self, kin: &ShipKinematics, _states: &[f64], rates: &mut [f64]) -> Result<Wrench> {
        let r = &kin.rotation;
        let Some((h, n)) = beam_direction(r) else {
            rates[0] = 0.0;
            return Ok(Wrench::zero());
        };
        // n in ship axes; the velocities along n of the point (0, C_y, C_z) and per metre of x
        let m = r.transpose() * n;
        let w = &kin.angular_velocity;
        let arm = Vector3::new(0.0, self.centre.y, self.centre.z);
        let b0 = n.dot(&kin.velocity) + m.dot(&w.cross(&arm));
        let b1 = m.dot(&w.cross(&Vector3::x()));
        let k = self.per_strip * h;
        let (mut force, mut first_moment, mut power) = (0.0, 0.0, 0.0);
        for &x in &self.stations {
            let v = b0 + b1 * x;
            let f = -k * v.abs() * v;
            force += f;
            first_moment += x * f;
            power += f * v;
        }
        rates[0] = power;
        let lever = Vector3::new(first_moment, self.centre.y * force, self.centre.z * force);
        Ok(Wrench { force: n * force, moment: lever.cross(&m) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotations::rot_x;

    fn kin(rotation: nalgebra::Matrix3<f64>, velocity: Vector3<f64>, omega: Vector3<f64>) -> ShipKinematics {
        ShipKinematics { time: 0.0, position: Vector3::zeros(), rotation, velocity, angular_velocity: omega }
    }

    /// Pure sway: `-1/2 rho C_D T L |v| v` at the centre (roll moment `-C_z F`, no yaw
    /// about the lateral plane's middle); pure yaw: the closed form
    /// `-1/2 rho C_D T r^2 int |x| x dx` = 0 about the middle and the moment
    /// `-1/2 rho C_D T r^2 L^4 / 32` times the midpoint rule's factor for `|x| x^2`
    /// on n strips, `1 - 2 / n^2` (exact: the rule's error for a cubic).
    #[test]
    fn sway_and_yaw_are_the_integrals() {
        let (rho, cd, t, l) = (1025.0, 0.8, 6.0, 120.0);
        let c = Vector3::new(0.0, 0.0, -5.0);
        let d = CrossFlowDrag::new(rho, cd, t, l, 20, c).unwrap();
        let mut rate = [0.0];
        let f = d
            .wrench(&kin(nalgebra::Matrix3::identity(), Vector3::new(1.0, 0.5, 0.0), Vector3::zeros()), &[], &mut rate)
            .unwrap();
        let expected = -0.5 * rho * cd * t * l * 0.25;
        assert!((f.force - Vector3::new(0.0, expected, 0.0)).norm() < 1e-9 * expected.abs());
        assert!((f.moment - Vector3::new(5.0 * expected, 0.0, 0.0)).norm() < 1e-9 * expected.abs());
        assert!((rate[0] - expected * 0.5).abs() < 1e-9 * expected.abs());
        let r = 0.01;
        let f = d
            .wrench(&kin(nalgebra::Matrix3::identity(), Vector3::zeros(), Vector3::new(0.0, 0.0, r)), &[], &mut rate)
            .unwrap();
        assert!(f.force.norm() < 1e-9);
        let exact = -0.5 * rho * cd * t * r * r * l.powi(4) / 32.0 * (1.0 - 2.0 / 400.0);
        assert!((f.moment.z - exact).abs() < 1e-12 * exact.abs(), "{} vs {exact}", f.moment.z);
        assert!(rate[0] < 0.0);
    }

    /// Heeled by phi, the drag is horizontal along the beam direction, on the projected
    /// draught `T cos phi`, from the horizontal sway velocity; its roll moment about E's
    /// x axis is the force times the centre's depth `C_z cos phi`.
    #[test]
    fn the_drag_turns_with_the_hull_and_bad_inputs_are_refused() {
        let d = CrossFlowDrag::new(1000.0, 1.0, 2.0, 10.0, 4, Vector3::new(0.0, 0.0, -3.0)).unwrap();
        let phi: f64 = 0.3;
        let mut rate = [0.0];
        let r = rot_x(phi);
        let f = d.wrench(&kin(r, Vector3::new(0.0, 1.0, 0.0), Vector3::zeros()), &[], &mut rate).unwrap();
        let mag = 0.5 * 1000.0 * 2.0 * phi.cos() * 10.0;
        assert!((f.force - Vector3::new(0.0, -mag, 0.0)).norm() < 1e-9 * mag);
        assert!(((r * f.moment).x - (-3.0 * phi.cos()) * mag).abs() < 1e-9 * mag);
        assert!((rate[0] + mag).abs() < 1e-9 * mag);
        assert!(CrossFlowDrag::new(1000.0, -1.0, 2.0, 10.0, 4, Vector3::zeros()).is_err());
        assert!(CrossFlowDrag::new(1000.0, 1.0, 2.0, 10.0, 0, Vector3::zeros()).is_err());
    }
}
