//! The convolution baseline of the radiation memory force.

use super::radiation::StateSpaceRadiation;
use super::{ShipForce, ShipKinematics, Stage, Wrench};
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
///
/// The plain direct sum, done once per sample: within a step the history does not
/// change, so `sum_m w_m K_m ((1 - c) v_m + c v_(m-1))` is `(1 - c) S0 + c S1` with the
/// two history sums `S0 = sum_m w_m K_m v_m`, `S1 = sum_m w_m K_m v_(m-1)` (m = 1..N,
/// trapezoid weights w_m) computed when a sample enters the history, as contiguous dot
/// products over the DOF-major ring (two slices each, split at the ring's head). A stage
/// then costs 36 multiply-adds, and a new sample one dot product per element (the new S0
/// is the old S1). The history is held over the step (`n_own_states`), not integrated.
/// The benchmark of the state-space model runs against this.
#[derive(Debug, Clone)]
pub struct ConvolutionRadiation {
    /// Non-zero elements (i, j): `K_ij(0)` and the weighted samples `w_m K_ij(m dt)`, m = 1..=N.
    elements: Vec<(usize, usize, f64, Vec<f64>)>,
    dt: f64,
    n_memory: usize,
    cog_to_reference: Vector3<f64>,
    added_mass_cog: Matrix6<f64>,
}

// State layout: [t_last, head, S0 (36), S1 (36), ring (6 x (n_memory + 1)), work]. The
// ring is DOF-major: the velocity of DOF j at t_last - m dt is at
// RING + j (n_memory + 1) + (head + m) mod (n_memory + 1). S0, S1 per element i * 6 + j.
const CONV_T_LAST: usize = 0;
const CONV_HEAD: usize = 1;
const CONV_S0: usize = 2;
const CONV_S1: usize = CONV_S0 + 36;
const CONV_RING: usize = CONV_S1 + 36;

/// `sum_q coef[q] L[start + q]` over the lag sequence `L = a ++ b` (the ring from its
/// head on, then its start): two contiguous dot products.
fn lag_dot(coef: &[f64], a: &[f64], b: &[f64], start: usize) -> f64 {
    let split = a.len().saturating_sub(start).min(coef.len());
    let (c_a, c_b) = coef.split_at(split);
    let b_start = (start + split).saturating_sub(a.len());
    dot(c_a, &a[start.min(a.len())..]) + dot(c_b, &b[b_start..])
}

/// A dot product over the shorter length, in eight independent partial sums (so that it
/// vectorises: one running sum would fix the order of the additions).
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    let mut acc = [0.0; 8];
    let (xc, yc) = (x.chunks_exact(8), y.chunks_exact(8));
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (p, q) in xc.zip(yc) {
        for k in 0..8 {
            acc[k] += p[k] * q[k];
        }
    }
    let tail: f64 = xr.iter().zip(yr).map(|(p, q)| p * q).sum();
    acc.iter().sum::<f64>() + tail
}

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
                    // trapezoid: K_0 v(t) / 2 + sum_{m=1}^{N-1} K_m v(t - m dt) + K_N v(t - N dt) / 2
                    let weighted: Vec<f64> = (1..n).map(|m| if m == n - 1 { 0.5 * s[m] } else { s[m] }).collect();
                    elements.push((i, j, s[0], weighted));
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

    fn velocity(&self, kin: &ShipKinematics) -> [f64; 6] {
        let w = kin.angular_velocity;
        let vr = kin.rotation.transpose() * kin.velocity + w.cross(&self.cog_to_reference);
        [vr.x, vr.y, vr.z, w.x, w.y, w.z]
    }

    /// The history sums S0, S1 of every element, from the ring as it is now. With
    /// `shifted`, a sample has just entered the history: the new S0 is the old S1 (the
    /// same products in the same order, lags shifted by one), and only S1 is summed.
    fn update_sums(&self, states: &mut [f64], shifted: bool) {
        let len = self.ring_len();
        let head = states[CONV_HEAD] as usize;
        let (sums, ring) = states[CONV_S0..].split_at_mut(CONV_RING - CONV_S0);
        let (s0, s1) = sums.split_at_mut(36);
        if shifted {
            s0.copy_from_slice(s1);
        }
        for (i, j, _, kw) in &self.elements {
            let dof = &ring[j * len..(j + 1) * len];
            let (b, a) = dof.split_at(head); // lags 0.. are at head.., then the start
            if !shifted {
                s0[i * 6 + j] = lag_dot(kw, a, b, 1);
            }
            s1[i * 6 + j] = lag_dot(kw, a, b, 0);
        }
    }

    /// The memory force's generalized components at `c` of the step from the history
    /// sums in `states` (the step's start) and the velocity now.
    fn memory(&self, v: &Vector6<f64>, states: &[f64], time: f64) -> Vector6<f64> {
        let c = ((time - states[CONV_T_LAST]) / self.dt).clamp(0.0, 1.0);
        let mut mu = Vector6::zeros();
        for (i, j, k0, _) in &self.elements {
            let e = i * 6 + j;
            mu[*i] += (0.5 * k0 * v[*j] + (1.0 - c) * states[CONV_S0 + e] + c * states[CONV_S1 + e]) * self.dt;
        }
        mu
    }

    fn wrench_of(&self, kin: &ShipKinematics, v: &Vector6<f64>, mu: &Vector6<f64>, rates: &mut [f64]) -> Wrench {
        let last = self.n_states() - 1;
        rates[last] = -v.dot(mu);
        let f_s = -Vector3::new(mu[0], mu[1], mu[2]);
        let moment = -Vector3::new(mu[3], mu[4], mu[5]) + self.cog_to_reference.cross(&f_s);
        Wrench { force: kin.rotation * f_s, moment }
    }
}

impl ShipForce for ConvolutionRadiation {
    fn name(&self) -> &str {
        "radiation (convolution)"
    }

    fn energy_role(&self) -> crate::forces::EnergyRole {
        crate::forces::EnergyRole::Unknown(
            "the convolution radiation keeps a velocity history that no storage function bounds: use the \
             state-space radiation model"
                .into(),
        )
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
        let len = self.ring_len();
        for (j, v) in self.velocity(kin).into_iter().enumerate() {
            states[CONV_RING + j * len] = v;
        }
        self.update_sums(states, false);
    }

    fn wrench(&self, kin: &ShipKinematics, states: &[f64], rates: &mut [f64]) -> Result<Wrench> {
        rates.fill(0.0);
        let v = Vector6::from(self.velocity(kin));
        let mu = self.memory(&v, states, kin.time);
        Ok(self.wrench_of(kin, &v, &mu, rates))
    }

    /// Every state but the work is held over a step (the history and its sums change
    /// only in `after_step`): RK4 neither forms stage values nor combines rates for them.
    fn n_own_states(&self) -> usize {
        self.n_states() - 1
    }

    fn stage_wrench(&self, kin: &ShipKinematics, _states: &[f64], rates: &mut [f64], stage: Stage) -> Result<Wrench> {
        let last = self.n_states() - 1;
        rates[last] = 0.0;
        let v = Vector6::from(self.velocity(kin));
        let mu = self.memory(&v, stage.start, kin.time);
        Ok(self.wrench_of(kin, &v, &mu, rates))
    }

    fn has_after_step(&self) -> bool {
        true
    }

    fn after_step(&self, kin: &ShipKinematics, states: &mut [f64]) {
        // Only sampling times enter the history (a step split at the failure ends between
        // them): the grid time one dt after the last sample. The sample keeps the grid's own
        // time (t0 + k dt), never a sum of dt's, which drifts off the grid.
        if (kin.time - states[CONV_T_LAST] - self.dt).abs() > 1e-6 * self.dt {
            return;
        }
        let len = self.ring_len();
        let head = (states[CONV_HEAD] as usize + len - 1) % len;
        states[CONV_HEAD] = head as f64;
        for (j, v) in self.velocity(kin).into_iter().enumerate() {
            states[CONV_RING + j * len + head] = v;
        }
        states[CONV_T_LAST] = kin.time;
        self.update_sums(states, true);
    }
}
