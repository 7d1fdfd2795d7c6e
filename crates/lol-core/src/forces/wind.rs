//! Wind on the ship's windage: a point force at the windage centre from the wind
//! relative to the ship (`docs/conventions.md`, "Wind and cross-flow drag").
//!
//! The wind blows horizontally towards `beta` (the waves' heading convention: 0 towards
//! +x of E, pi/2 towards +y) with the speed `U + u(t)`: U the mean speed at the windage
//! centre's height, u the longitudinal gust. The windage is a flat plate in the ship's
//! x-z plane of area A about the centre C (ship axes from the ship COG, turning with the
//! ship). With `e_y` the ship's y axis in E, `h = |horizontal part of e_y|` (cos of the
//! heel for a level trim) and `n` the horizontal unit vector along it, the force is
//!
//! `F = 1/2 rho_air C_w A h |w_n| w_n n`, `w_n = (V_wind - v_C) . n`,
//!
//! with `v_C` the velocity of C in E: the lateral relative wind on the projected area
//! `A h`, acting along `n` at C, so that it gives sway, roll and yaw (and no surge: the
//! longitudinal windage is left out). Its lever about any horizontal axis turns with the
//! ship (C rotates with the hull). The relative velocity makes it damp the sway and
//! roll the wind drives (aerodynamic damping). One state accumulates the work it does on
//! the ship, `dW/dt = F . v_C`.
//!
//! The gust u(t) is given as samples at a spacing `dt_g`, periodic over their number
//! (Python's `lossofload.wind` prepares them as a sum of cosines on a grid of frequencies
//! that repeats after the period), evaluated between samples by the cubic Lagrange
//! polynomial through the four nearest: a function of time alone, the same bits for a
//! time whichever run, branch or thread evaluates it.

use crate::error::{Error, Result};
use crate::forces::{EnergyRole, ShipForce, ShipKinematics, Wrench};
use nalgebra::{Matrix3, Vector3};

/// The wind of one run on one ship.
#[derive(Debug, Clone)]
pub struct Wind {
    mean_speed: f64,
    direction: [f64; 2],
    /// `1/2 rho_air C_w A` [kg/m].
    half_rho_ca: f64,
    centre: Vector3<f64>,
    gust: Vec<f64>,
    /// `1 / gust_dt` [1/s] (0 for a steady wind).
    gust_rate: f64,
}

impl Wind {
    /// `mean_speed` U [m/s] at the centre's height; `direction` beta [rad] the wind blows
    /// to; `area` A [m^2] upright, `coefficient` C_w, `rho_air` [kg/m^3]; `centre` C in
    /// ship axes from the ship COG [m]; `gust` samples u [m/s] at the spacing `gust_dt`
    /// [s], periodic (empty: a steady wind).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        mean_speed: f64,
        direction: f64,
        area: f64,
        coefficient: f64,
        rho_air: f64,
        centre: Vector3<f64>,
        gust: Vec<f64>,
        gust_dt: f64,
    ) -> Result<Self> {
        let name = "wind";
        for (what, v) in
            [("mean speed", mean_speed), ("area", area), ("coefficient", coefficient), ("air density", rho_air)]
        {
            if !v.is_finite() || v < 0.0 {
                return Err(Error::invalid(name, format!("its {what} must be finite and >= 0, got {v}")));
            }
        }
        if !direction.is_finite() || !centre.iter().all(|c| c.is_finite()) {
            return Err(Error::invalid(name, "its direction and centre must be finite"));
        }
        if !gust.is_empty() && (gust.len() < 4 || !(gust_dt.is_finite() && gust_dt > 0.0)) {
            return Err(Error::invalid(
                name,
                format!("gust samples need at least 4 values and a spacing > 0, got {} at {gust_dt} s", gust.len()),
            ));
        }
        if !gust.iter().all(|g| g.is_finite()) {
            return Err(Error::invalid(name, "its gust samples must be finite"));
        }
        Ok(Wind {
            mean_speed,
            direction: [direction.cos(), direction.sin()],
            half_rho_ca: 0.5 * rho_air * coefficient * area,
            centre,
            gust_rate: if gust.is_empty() { 0.0 } else { 1.0 / gust_dt },
            gust,
        })
    }

    /// The wind speed at the centre's height at time `t`: `U + u(t)` [m/s].
    pub fn speed(&self, t: f64) -> f64 {
        self.mean_speed + self.gust_at(t)
    }

    #[inline]
    fn gust_at(&self, t: f64) -> f64 {
        let n = self.gust.len();
        if n == 0 {
            return 0.0;
        }
        let s = t * self.gust_rate;
        let floor = s.floor();
        let x = s - floor;
        let i = (floor as i64).rem_euclid(n as i64) as usize;
        // the samples at i - 1 .. i + 2, periodic (one division above, none here)
        let [a, b, c, d] = if i >= 1 && i + 2 < n {
            [self.gust[i - 1], self.gust[i], self.gust[i + 1], self.gust[i + 2]]
        } else {
            let at = |k: usize| self.gust[(i + n + k - 1) % n];
            [at(0), at(1), at(2), at(3)]
        };
        // the cubic through the samples at -1, 0, 1, 2 (x in [0, 1))
        let (xm, x1, x2) = (x + 1.0, x - 1.0, x - 2.0);
        -x * x1 * x2 / 6.0 * a + xm * x1 * x2 / 2.0 * b - xm * x * x2 / 2.0 * c + xm * x * x1 / 6.0 * d
    }
}

/// The heel rule of the windage and of the hull's lateral plane: `(h, n)` with `n` the
/// horizontal unit vector of the ship's y axis (`R_ES` column 1) and `h` the length of
/// that axis's horizontal part (the plane's projected fraction, cos of the heel at level
/// trim); None for a ship on its beam ends (h = 0).
#[inline]
pub fn beam_direction(r: &Matrix3<f64>) -> Option<(f64, Vector3<f64>)> {
    let (ax, ay) = (r[(0, 1)], r[(1, 1)]);
    let h = (ax * ax + ay * ay).sqrt();
    (h > 0.0).then(|| (h, Vector3::new(ax / h, ay / h, 0.0)))
}

impl ShipForce for Wind {
    fn name(&self) -> &str {
        "wind"
    }

    fn n_states(&self) -> usize {
        1
    }

    fn work_state(&self) -> Option<usize> {
        Some(0)
    }

    fn energy_role(&self) -> EnergyRole {
        EnergyRole::Unknown("wind does work the bound does not cover".into())
    }

    fn wrench(&self, kin: &ShipKinematics, _states: &[f64], rates: &mut [f64]) -> Result<Wrench> {
        let r = &kin.rotation;
        let Some((h, n)) = beam_direction(r) else {
            rates[0] = 0.0;
            return Ok(Wrench::zero());
        };
        let v_c = kin.velocity + r * kin.angular_velocity.cross(&self.centre);
        let u = self.speed(kin.time);
        let w_n = (u * self.direction[0] - v_c.x) * n.x + (u * self.direction[1] - v_c.y) * n.y;
        let force = n * (self.half_rho_ca * h * w_n.abs() * w_n);
        rates[0] = force.dot(&v_c);
        Ok(Wrench { force, moment: self.centre.cross(&(r.transpose() * force)) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotations::rot_x;

    fn kin(t: f64, rotation: Matrix3<f64>, velocity: Vector3<f64>, omega: Vector3<f64>) -> ShipKinematics {
        ShipKinematics { time: t, position: Vector3::zeros(), rotation, velocity, angular_velocity: omega }
    }

    /// A beam wind on the upright ship at rest: `1/2 rho C A U^2` along +y at the centre,
    /// its roll moment `-z F` and yaw moment `x F`; heeled by phi the area is `A cos phi`.
    #[test]
    fn beam_wind_is_its_closed_form_and_the_area_turns_with_the_heel() {
        let c = Vector3::new(3.0, 0.0, 10.0);
        let w = Wind::new(20.0, std::f64::consts::FRAC_PI_2, 1000.0, 1.2, 1.225, c, vec![], 0.0).unwrap();
        let mut rate = [0.0];
        let f0 = 0.5 * 1.225 * 1.2 * 1000.0 * 400.0;
        let upright =
            w.wrench(&kin(0.0, Matrix3::identity(), Vector3::zeros(), Vector3::zeros()), &[], &mut rate).unwrap();
        assert!((upright.force - Vector3::new(0.0, f0, 0.0)).norm() < 1e-9 * f0);
        assert!((upright.moment - Vector3::new(-10.0 * f0, 0.0, 3.0 * f0)).norm() < 1e-9 * f0);
        assert_eq!(rate[0], 0.0);
        let phi: f64 = 0.2;
        let r = rot_x(phi);
        let heeled = w.wrench(&kin(0.0, r, Vector3::zeros(), Vector3::zeros()), &[], &mut rate).unwrap();
        assert!((heeled.force.y - f0 * phi.cos()).abs() < 1e-9 * f0);
        // the centre's height above the COG is 10 cos phi: the moment about E's x axis
        let moment_e = r * heeled.moment;
        assert!((moment_e.x + f0 * phi.cos() * 10.0 * phi.cos()).abs() < 1e-9 * f0 * 10.0);
    }

    /// The relative wind: a ship drifting downwind at v feels `(U - v)^2`, and the work
    /// rate is the force times the centre's velocity (including the roll rate's part).
    #[test]
    fn the_relative_wind_and_the_work_rate() {
        let c = Vector3::new(0.0, 0.0, 8.0);
        let w = Wind::new(15.0, std::f64::consts::FRAC_PI_2, 500.0, 1.0, 1.225, c, vec![], 0.0).unwrap();
        let mut rate = [0.0];
        let omega = Vector3::new(0.1, 0.0, 0.0);
        let k = kin(0.0, Matrix3::identity(), Vector3::new(0.3, 1.0, 0.0), omega);
        let f = w.wrench(&k, &[], &mut rate).unwrap();
        let v_c = 1.0 - 0.1 * 8.0; // y velocity of the centre: v - p z
        let expected = 0.5 * 1.225 * 500.0 * (15.0 - v_c) * (15.0 - v_c);
        assert!((f.force.y - expected).abs() < 1e-9 * expected);
        assert!((rate[0] - expected * v_c).abs() < 1e-9 * expected);
        assert!((rate[0] - (f.force.dot(&k.velocity) + f.moment.dot(&omega))).abs() < 1e-9 * expected);
    }

    /// The gust passes through its samples, is periodic, and a cubic is reproduced exactly.
    #[test]
    fn the_gust_interpolates_its_samples_periodically() {
        let samples: Vec<f64> = (0..16).map(|k| (k as f64 * 0.4).sin()).collect();
        let w = Wind::new(10.0, 0.0, 1.0, 1.0, 1.225, Vector3::zeros(), samples.clone(), 0.5).unwrap();
        for (k, s) in samples.iter().enumerate() {
            assert!((w.speed(k as f64 * 0.5) - 10.0 - s).abs() < 1e-15);
            assert!((w.speed(k as f64 * 0.5 + 8.0) - 10.0 - s).abs() < 1e-14);
        }
        let cubic: Vec<f64> = (0..8).map(|k| (k as f64).powi(3) - 2.0 * k as f64).collect();
        let w = Wind::new(0.0, 0.0, 1.0, 1.0, 1.225, Vector3::zeros(), cubic, 1.0).unwrap();
        let t: f64 = 3.3;
        assert!((w.speed(t) - (t.powi(3) - 2.0 * t)).abs() < 1e-12);
        assert!(Wind::new(-1.0, 0.0, 1.0, 1.0, 1.225, Vector3::zeros(), vec![], 0.0).is_err());
        assert!(Wind::new(1.0, 0.0, 1.0, 1.0, 1.225, Vector3::zeros(), vec![0.0; 3], 0.1).is_err());
    }
}
