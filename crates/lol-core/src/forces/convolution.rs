//! The convolution baseline of the radiation memory force.

use super::radiation::StateSpaceRadiation;
use super::{ShipForce, ShipKinematics, Wrench};
use crate::error::{Error, Result};
use nalgebra::{Matrix6, Vector3, Vector6};

/// The convolution baseline of the memory force: `mu(t) = int_0^T K(s) v(t - s) ds` by
/// the trapezoidal rule on the kernel's samples `K(m dt)`, m = 0..N (memory T = N dt),
/// with the same reference point and frame as [`StateSpaceRadiation`].
///
/// The past velocities of the reference point are kept at the sampling times in a
/// ring buffer among the force's states (their RK4 rates are zero; `after_step` writes
/// each new sample). At a stage time `t_last + c dt` the lagged velocities are
/// interpolated linearly between samples, so the scheme is second order in dt, like
/// the trapezoidal rule itself. The simulation's time step must equal the kernel's.
#[derive(Debug, Clone)]
pub struct ConvolutionRadiation {
    /// Non-zero elements (i, j) and their samples `K_ij(m dt)`, m = 0..=n_memory.
    elements: Vec<(usize, usize, Vec<f64>)>,
    dt: f64,
    n_memory: usize,
    cog_to_reference: Vector3<f64>,
    added_mass_cog: Matrix6<f64>,
}

// State layout: [t_last, head, ring (6 x (n_memory + 1)), work]; ring slot of lag m
// (velocity at t_last - m dt) is (head + m) mod (n_memory + 1).
const CONV_T_LAST: usize = 0;
const CONV_HEAD: usize = 1;
const CONV_RING: usize = 2;

impl ConvolutionRadiation {
    /// `kernel`: samples in C order `(n_memory + 1, 6, 6)` at spacing `dt`.
    pub fn new(kernel: &[f64], dt: f64, added_mass_inf: Matrix6<f64>, cog_to_reference: Vector3<f64>) -> Result<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::invalid("convolution dt", format!("must be positive, got {dt}")));
        }
        if kernel.len() < 72 || !kernel.len().is_multiple_of(36) {
            return Err(Error::invalid("convolution kernel", "must have shape (n >= 2, 6, 6)"));
        }
        if let Some(k) = kernel.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid("convolution kernel", format!("sample {} is not finite", k / 36)));
        }
        let n = kernel.len() / 36;
        let mut elements = Vec::new();
        for i in 0..6 {
            for j in 0..6 {
                let s: Vec<f64> = (0..n).map(|m| kernel[m * 36 + i * 6 + j]).collect();
                if s.iter().any(|&v| v != 0.0) {
                    elements.push((i, j, s));
                }
            }
        }
        let base = StateSpaceRadiation::new(&[], &[], &[], &[], &[], added_mass_inf, cog_to_reference)?;
        Ok(ConvolutionRadiation {
            elements,
            dt,
            n_memory: n - 1,
            cog_to_reference,
            added_mass_cog: base.added_mass_cog,
        })
    }

    fn ring_len(&self) -> usize {
        self.n_memory + 1
    }

    fn lagged(&self, states: &[f64], m: usize, j: usize) -> f64 {
        let len = self.ring_len();
        let slot = (states[CONV_HEAD] as usize + m) % len;
        states[CONV_RING + 6 * slot + j]
    }
}

impl ShipForce for ConvolutionRadiation {
    fn name(&self) -> &str {
        "radiation (convolution)"
    }

    fn n_states(&self) -> usize {
        CONV_RING + 6 * self.ring_len() + 1
    }

    fn added_mass(&self) -> Option<Matrix6<f64>> {
        Some(self.added_mass_cog)
    }

    fn work_state(&self) -> Option<usize> {
        Some(self.n_states() - 1)
    }

    fn check_time_step(&self, dt: f64) -> Result<()> {
        if (dt - self.dt).abs() > 1e-12 * self.dt {
            return Err(Error::invalid(
                "dt",
                format!("= {dt} s differs from the convolution kernel's sampling step {} s", self.dt),
            ));
        }
        Ok(())
    }

    fn check_states(&self, states: &[f64]) -> std::result::Result<(), String> {
        let head = states[CONV_HEAD];
        let len = self.ring_len();
        if !(head >= 0.0 && head < len as f64 && head.fract() == 0.0) {
            return Err(format!("the ring-buffer head {head} is not a whole index below {len}"));
        }
        Ok(())
    }

    fn init_states(&self, kin: &ShipKinematics, states: &mut [f64]) {
        // At rest before the start; the sample at the start is the start velocity.
        states.fill(0.0);
        states[CONV_T_LAST] = kin.time;
        let w = kin.angular_velocity;
        let vr = kin.rotation.transpose() * kin.velocity + w.cross(&self.cog_to_reference);
        states[CONV_RING..CONV_RING + 6].copy_from_slice(&[vr.x, vr.y, vr.z, w.x, w.y, w.z]);
    }

    fn wrench(&self, kin: &ShipKinematics, states: &[f64], rates: &mut [f64]) -> Result<Wrench> {
        rates.fill(0.0);
        let w = kin.angular_velocity;
        let vr = kin.rotation.transpose() * kin.velocity + w.cross(&self.cog_to_reference);
        let v = Vector6::new(vr.x, vr.y, vr.z, w.x, w.y, w.z);
        let c = ((kin.time - states[CONV_T_LAST]) / self.dt).clamp(0.0, 1.0);
        let n = self.n_memory;
        let mut mu = Vector6::zeros();
        for (i, j, k) in &self.elements {
            // trapezoid: K_0 v(t) / 2 + sum_{m=1}^{N-1} K_m v(t - m dt) + K_N v(t - N dt) / 2
            let mut s = 0.5 * k[0] * v[*j];
            for m in 1..=n {
                let lag = (1.0 - c) * self.lagged(states, m, *j) + c * self.lagged(states, m - 1, *j);
                s += if m == n { 0.5 } else { 1.0 } * k[m] * lag;
            }
            mu[*i] += s * self.dt;
        }
        let last = self.n_states() - 1;
        rates[last] = -v.dot(&mu);
        let f_s = -Vector3::new(mu[0], mu[1], mu[2]);
        let moment = -Vector3::new(mu[3], mu[4], mu[5]) + self.cog_to_reference.cross(&f_s);
        Ok(Wrench { force: kin.rotation * f_s, moment })
    }

    fn after_step(&self, kin: &ShipKinematics, states: &mut [f64]) {
        // Only sampling times enter the history (a step split at the failure ends between
        // them): the grid time one dt after the last sample. The sample keeps the grid's own
        // time (t0 + k dt), never a sum of dt's, which drifts off the grid.
        if (kin.time - states[CONV_T_LAST] - self.dt).abs() > 1e-6 * self.dt {
            return;
        }
        let w = kin.angular_velocity;
        let vr = kin.rotation.transpose() * kin.velocity + w.cross(&self.cog_to_reference);
        let len = self.ring_len();
        let head = (states[CONV_HEAD] as usize + len - 1) % len;
        states[CONV_HEAD] = head as f64;
        let slot = CONV_RING + 6 * head;
        states[slot..slot + 6].copy_from_slice(&[vr.x, vr.y, vr.z, w.x, w.y, w.z]);
        states[CONV_T_LAST] = kin.time;
    }
}
