//! First-order wave excitation on the ship: a sum of long-crested components, each
//! `Re(c_kj e^{i omega_k t})` per DOF j, times the wave's ramp (`docs/conventions.md`,
//! "Waves and excitation" and "Applied forces").
//!
//! The coefficients `c_kj = a_k e^{i p_k} X_j(omega_k, beta_k)` (the complex excitation
//! per unit amplitude at the ship COG, ship axes of the data, DOF order `[surge .. yaw]`)
//! are prepared by the caller (Python's `lossofload.model.sea`): this module only sums
//! them. The wrench is applied like the radiation's: its force part in ship axes (turned
//! into E by `R_ES`), its moment part about the ship COG in ship axes. This is linear
//! excitation on the mean wetted surface: it leaves out the wave-height dependence of
//! the Froude-Krylov force (the pressure on the actual wetted surface) and all
//! second-order forces (mean and slow drift).
//!
//! Two modes.
//! - At the mean position (the default): the phase of every component is that at W's
//!   origin, so the wrench is a function of time alone. It is evaluated on the half-step
//!   grid `tau_m = m h / 2` (RK4's stage times `t, t + h/2, t + h` of steps on the grid
//!   `t0 + n h` with `t0` a multiple of `h/2`) in blocks of [`BLOCK`] samples. Over a
//!   block the wrench is a smooth function of time (it turns by at most
//!   `omega_max (BLOCK - 1) h / 4` either side of the block's middle), so it is summed
//!   at the block's Chebyshev nodes only, as few as keep the interpolant within 1e-17
//!   of each component's size (22 for 0.01 s steps up to 2 rad/s, against 512 samples),
//!   and interpolated to the samples (Lagrange, barycentric weights; the nodes, the
//!   phasors' ratios between them and the weights kept while `h` stays). At a node each
//!   component's phasor comes from `sin_cos` at the first node, then by complex
//!   rotation; the six sums over the components in fixed lanes with fused
//!   multiply-adds. When a block turns too far for [`MAX_NODES`] nodes, every sample
//!   is summed, the phasors rotated by `e^{i omega h/2}`. A sample's value depends
//!   only on `(h, m)`, never on where a run or a branch started using the block, so runs,
//!   branches and threads agree to the bit; a stage time off that grid (a step split at the second
//!   failure, a start off the half-step grid) is summed directly at its time.
//! - Displaced (`displaced = true`): each component's phase is taken at the ship COG's
//!   plan position, `- k_k ((x - x_W) cos beta_k + (y - y_W) sin beta_k)`, at every stage:
//!   a direct sum with one `sin_cos` per component and stage.
//!
//! One state accumulates the work the excitation does on the ship (`dW/dt = f . v + n . omega`).
//!
//! Longer than 600 lines for the reason `radiation.rs` is: the force, its block kernels
//! in portable and in AVX2 form and their bit-for-bit tests stay side by side, since the
//! AVX2 kernels must do the portable code's operations lane by lane.

use crate::error::{Error, Result};
use crate::forces::{EnergyRole, ShipForce, ShipKinematics, Stage, Wrench};
use crate::simd::Simd;
use nalgebra::Vector3;

/// Samples of the half-step grid per block of the mean-position mode (64 steps).
pub const BLOCK: usize = 512;
const LANES: usize = 4;
/// Coefficients per chunk of [`LANES`] components: 6 DOFs, real and imaginary parts.
const CHUNK: usize = 12 * LANES;
/// Chebyshev nodes a block may take at most (more: every sample is summed).
const MAX_NODES: usize = 32;
/// The scratch's head: the step size its block is for (0: none), the block's index, the
/// step size of its plan (0: none), the plan's number of nodes; then the plan, the
/// phasors, the node sums, the block.
const HEAD: usize = 4;

/// The wave's ramp: 0 before `start`, `s^3 (10 - 15 s + 6 s^2)` with
/// `s = (t - start) / duration`, 1 after `start + duration`; `duration = 0` is none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ramp {
    pub start: f64,
    pub duration: f64,
}

impl Ramp {
    #[inline]
    pub fn factor(&self, t: f64) -> f64 {
        if self.duration == 0.0 {
            return 1.0;
        }
        let s = ((t - self.start) / self.duration).clamp(0.0, 1.0);
        s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
    }
}

/// The excitation of one sea on one ship.
#[derive(Debug, Clone)]
pub struct WaveExcitation {
    /// Per component (padded with inert ones to whole vectors of [`LANES`]).
    omega: Vec<f64>,
    wave_number: Vec<f64>,
    cos_heading: Vec<f64>,
    sin_heading: Vec<f64>,
    /// The coefficients `c_kj` per chunk of [`LANES`] components: for each DOF j the
    /// chunk's real parts, then their negated imaginary parts (48 values a chunk).
    coef: Vec<f64>,
    n_components: usize,
    ramp: Ramp,
    origin: [f64; 2],
    displaced: bool,
    simd: Simd,
}

impl WaveExcitation {
    /// `omega` [rad/s], `wave_number` [rad/m], `heading` beta [rad] per component;
    /// `coefficients[k][j] = (re, im)` of `a_k e^{i p_k} X_j` [N, N m] at the ship COG in
    /// ship axes; `origin`: W's origin, the plan position (x, y) in E of the ship COG at
    /// rest (used in the displaced mode).
    pub fn new(
        omega: &[f64],
        wave_number: &[f64],
        heading: &[f64],
        coefficients: &[[(f64, f64); 6]],
        ramp: Ramp,
        origin: [f64; 2],
        displaced: bool,
    ) -> Result<Self> {
        let n = omega.len();
        let name = "wave excitation";
        if wave_number.len() != n || heading.len() != n || coefficients.len() != n {
            return Err(Error::invalid(
                name,
                format!(
                    "needs one wave number, heading and coefficient row per component: {n} frequencies, {} wave \
                     numbers, {} headings, {} coefficient rows",
                    wave_number.len(),
                    heading.len(),
                    coefficients.len()
                ),
            ));
        }
        for (what, v) in [("frequencies", omega), ("wave numbers", wave_number)] {
            if let Some(x) = v.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
                return Err(Error::invalid(name, format!("{what} must be positive and finite, got {x}")));
            }
        }
        if heading.iter().any(|x| !x.is_finite())
            || coefficients.iter().flatten().any(|(a, b)| !(a.is_finite() && b.is_finite()))
        {
            return Err(Error::invalid(name, "headings and coefficients must be finite"));
        }
        if !(ramp.start.is_finite() && ramp.duration.is_finite() && ramp.duration >= 0.0) {
            return Err(Error::invalid("wave ramp", format!("needs a finite start and duration >= 0, got {ramp:?}")));
        }
        if !(origin[0].is_finite() && origin[1].is_finite()) {
            return Err(Error::invalid("wave frame origin", "must be finite"));
        }
        let padded = n.div_ceil(LANES) * LANES;
        let pad = |v: &[f64]| {
            let mut out = v.to_vec();
            out.resize(padded, 0.0);
            out
        };
        let mut coef = vec![0.0; 12 * padded];
        for (k, row) in coefficients.iter().enumerate() {
            let (c, l) = (k / LANES, k % LANES);
            for (j, &(a, b)) in row.iter().enumerate() {
                coef[CHUNK * c + 2 * LANES * j + l] = a;
                coef[CHUNK * c + 2 * LANES * j + LANES + l] = -b;
            }
        }
        Ok(WaveExcitation {
            omega: pad(omega),
            wave_number: pad(wave_number),
            cos_heading: pad(&heading.iter().map(|b| b.cos()).collect::<Vec<_>>()),
            sin_heading: pad(&heading.iter().map(|b| b.sin()).collect::<Vec<_>>()),
            coef,
            n_components: n,
            ramp,
            origin,
            displaced,
            simd: Simd::detect(),
        })
    }

    /// The number of components.
    pub fn n_components(&self) -> usize {
        self.n_components
    }

    /// Whether each component's phase follows the ship's plan position.
    pub fn displaced(&self) -> bool {
        self.displaced
    }

    fn padded(&self) -> usize {
        self.omega.len()
    }

    /// The wrench `[f, n]` (ship axes, about the COG) at time `t` with the ship COG at the
    /// plan position `(x, y)` of E (ignored at the mean position), summed directly.
    pub fn evaluate(&self, t: f64, x: f64, y: f64) -> [f64; 6] {
        let shift = if self.displaced { (x - self.origin[0], y - self.origin[1]) } else { (0.0, 0.0) };
        let out = match self.simd {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: Simd::Avx2Fma is only detected on CPUs with AVX2 and FMA.
            Simd::Avx2Fma => unsafe { direct_avx2(self, t, shift) },
            _ => direct(self, t, shift),
        };
        let r = self.ramp.factor(t);
        out.map(|v| v * r)
    }

    /// The block plan of step `h` into `plan` ([`Plan::len`] of this sea): the nodes'
    /// count and the ratios of their phasors, and the interpolation from them to the samples.
    fn make_plan(&self, h: f64, plan: &mut [f64]) -> usize {
        let half = 0.5 * h;
        let span = (BLOCK - 1) as f64 * half;
        let omega_max = self.omega.iter().fold(0.0f64, |a, &w| a.max(w));
        let nodes = chebyshev_nodes(0.5 * omega_max * span);
        let n = self.padded();
        let (ratios, lagrange) = plan.split_at_mut((MAX_NODES - 1) * 2 * n);
        // the nodes' offsets from the block's first sample (increasing), or the samples
        let offset = |q: usize| match nodes {
            Some(count) => 0.5 * span * (1.0 - (std::f64::consts::PI * (2 * q + 1) as f64 / (2 * count) as f64).cos()),
            None => q as f64 * half,
        };
        let count = nodes.unwrap_or(2);
        for q in 0..count - 1 {
            let step = offset(q + 1) - offset(q);
            for k in 0..n {
                set_phasor(&mut ratios[2 * n * q..2 * n * (q + 1)], k, self.omega[k] * step);
            }
        }
        if let Some(count) = nodes {
            lagrange_rows(count, &mut lagrange[..BLOCK * count]);
        }
        nodes.unwrap_or(0)
    }

    /// The block `b` of the half-step grid of step `h` into `values` (`BLOCK x 6`) by the
    /// plan `(nodes, plan)` of `nodes` nodes (0: every sample by rotation), with
    /// `phasors` (2 x padded) and `sums` (`6 MAX_NODES`) as workspace.
    fn fill_block(
        &self,
        h: f64,
        b: i64,
        (nodes, plan): (usize, &[f64]),
        phasors: &mut [f64],
        sums: &mut [f64],
        values: &mut [f64],
    ) {
        let half = 0.5 * h;
        let n = self.padded();
        let (ratios, lagrange) = plan.split_at((MAX_NODES - 1) * 2 * n);
        let first = b * BLOCK as i64;
        let tau0 = first as f64 * half;
        let span = (BLOCK - 1) as f64 * half;
        let start = if nodes > 0 {
            tau0 + 0.5 * span * (1.0 - (std::f64::consts::PI / (2 * nodes) as f64).cos())
        } else {
            tau0
        };
        for k in 0..n {
            set_phasor(phasors, k, self.omega[k] * start);
        }
        let values = &mut values[..6 * BLOCK];
        let run = |z: &mut [f64], r: &[f64], out: &mut [f64]| match self.simd {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: Simd::Avx2Fma is only detected on CPUs with AVX2 and FMA.
            Simd::Avx2Fma => unsafe { samples_avx2(&self.coef, z, r, out) },
            _ => samples(&self.coef, z, r, out),
        };
        if nodes == 0 {
            run(phasors, &ratios[..2 * n], values);
        } else {
            for q in 0..nodes {
                // the last node's rotation is not used: rotate by any ratio
                let r = &ratios[2 * n * q.min(nodes - 2)..2 * n * (q.min(nodes - 2) + 1)];
                run(phasors, r, &mut sums[6 * q..6 * q + 6]);
            }
            interpolate(&lagrange[..BLOCK * nodes], &sums[..6 * nodes], values);
        }
        for (i, out) in values.chunks_exact_mut(6).enumerate() {
            let r = self.ramp.factor((first + i as i64) as f64 * half);
            out.iter_mut().for_each(|v| *v *= r);
        }
    }

    /// The wrench `[f, n]` at a stage: from the block cache when the stage time lies on
    /// the half-step grid of its step, else summed directly.
    fn at_stage(&self, kin: &ShipKinematics, h: f64, scratch: &mut [f64]) -> [f64; 6] {
        let t = kin.time;
        if self.displaced {
            return self.evaluate(t, kin.position.x, kin.position.y);
        }
        let half = 0.5 * h;
        let m = (t / half).round();
        if !(h > 0.0 && (t - m * half).abs() <= 1e-9 * h && m.abs() < 4.5e15) {
            return self.evaluate(t, 0.0, 0.0);
        }
        let m = m as i64;
        let b = m.div_euclid(BLOCK as i64);
        let i = m.rem_euclid(BLOCK as i64) as usize;
        let n = self.padded();
        let (head, rest) = scratch.split_at_mut(HEAD);
        let (plan, rest) = rest.split_at_mut(plan_len(n));
        let (phasors, rest) = rest.split_at_mut(2 * n);
        let (sums, values) = rest.split_at_mut(6 * MAX_NODES);
        if !(head[0] == h && head[1] == b as f64) {
            head[0] = 0.0;
            if head[2] != h {
                head[3] = self.make_plan(h, plan) as f64;
                head[2] = h;
            }
            self.fill_block(h, b, (head[3] as usize, plan), phasors, sums, values);
            head[0] = h;
            head[1] = b as f64;
        }
        values[6 * i..6 * i + 6].try_into().unwrap()
    }

    fn wrench_of(&self, kin: &ShipKinematics, q: &[f64; 6], rates: &mut [f64]) -> Wrench {
        let f_s = Vector3::new(q[0], q[1], q[2]);
        let moment = Vector3::new(q[3], q[4], q[5]);
        let v_s = kin.rotation.transpose() * kin.velocity;
        rates[0] = f_s.dot(&v_s) + moment.dot(&kin.angular_velocity);
        Wrench { force: kin.rotation * f_s, moment }
    }
}

/// Writes `e^{i angle}` as component `k`'s phasor of `into` (per chunk of [`LANES`]
/// components: the real parts, then the imaginary parts).
fn set_phasor(into: &mut [f64], k: usize, angle: f64) {
    let (s, c) = angle.sin_cos();
    let (chunk, l) = (k / LANES, k % LANES);
    into[2 * LANES * chunk + l] = c;
    into[2 * LANES * chunk + LANES + l] = s;
}

/// The scratch a block plan takes for `n` (padded) components.
fn plan_len(n: usize) -> usize {
    (MAX_NODES - 1) * 2 * n + BLOCK * MAX_NODES
}

/// The number of Chebyshev nodes (first kind) over a block whose phasors `e^{i omega tau}`
/// turn by at most `rho` either side of the block's middle, such that the interpolant's
/// error is below `1e-17` of each component's size: the Chebyshev coefficients of
/// `e^{i rho x}` are `2 i^q J_q(rho)`, `|J_q(rho)| <= (rho/2)^q / q!`, and the error of the
/// interpolant at `N` nodes is at most twice the sum of the coefficients from `N` on.
/// None: more than [`MAX_NODES`] would be needed (every sample is then summed).
fn chebyshev_nodes(rho: f64) -> Option<usize> {
    let mut term = 1.0; // (rho/2)^q / q!
    for q in 1..=MAX_NODES {
        term *= 0.5 * rho / q as f64;
        let ratio = 0.5 * rho / (q + 1) as f64;
        if q >= 2 && ratio < 0.5 && 4.0 * term / (1.0 - ratio) <= 1e-17 {
            return Some(q);
        }
    }
    None
}

/// The rows `L[i][q]` (`BLOCK x nodes`) that take the values at the `nodes` Chebyshev
/// nodes (increasing) to the block's samples: Lagrange's basis in barycentric form.
fn lagrange_rows(nodes: usize, rows: &mut [f64]) {
    use std::f64::consts::PI;
    let angle = |q: usize| PI * (2 * (nodes - 1 - q) + 1) as f64 / (2 * nodes) as f64;
    let x: Vec<f64> = (0..nodes).map(|q| angle(q).cos()).collect();
    let w: Vec<f64> =
        (0..nodes).map(|q| if (nodes - 1 - q).is_multiple_of(2) { 1.0 } else { -1.0 } * angle(q).sin()).collect();
    for (i, row) in rows.chunks_exact_mut(nodes).enumerate() {
        let xi = 2.0 * i as f64 / (BLOCK - 1) as f64 - 1.0;
        if let Some(q) = x.iter().position(|&xq| xq == xi) {
            row.fill(0.0);
            row[q] = 1.0;
            continue;
        }
        let mut total = 0.0;
        for q in 0..nodes {
            row[q] = w[q] / (xi - x[q]);
            total += row[q];
        }
        row.iter_mut().for_each(|v| *v /= total);
    }
}

/// `values[i] = sum_q L[i][q] sums[q]` (6 a row), in plain arithmetic (one code for
/// every CPU: the same bits).
fn interpolate(rows: &[f64], sums: &[f64], values: &mut [f64]) {
    let nodes = sums.len() / 6;
    for (row, out) in rows.chunks_exact(nodes).zip(values.chunks_exact_mut(6)) {
        let mut acc = [0.0; 6];
        for (l, s) in row.iter().zip(sums.chunks_exact(6)) {
            for j in 0..6 {
                acc[j] += l * s[j];
            }
        }
        out.copy_from_slice(&acc);
    }
}

/// One chunk's part of the six sums `sum_k Re(c_kj z_k)`: `coef` the chunk's 48
/// coefficients, `z` its phasors (real, imaginary parts), `acc` the lanes of each DOF.
#[inline(always)]
fn chunk_sum(coef: &[f64], zr: &[f64; LANES], zi: &[f64; LANES], acc: &mut [[f64; LANES]; 6]) {
    for (j, a) in acc.iter_mut().enumerate() {
        let re: &[f64; LANES] = coef[2 * LANES * j..2 * LANES * j + LANES].try_into().unwrap();
        let nim: &[f64; LANES] = coef[2 * LANES * j + LANES..2 * LANES * (j + 1)].try_into().unwrap();
        for l in 0..LANES {
            a[l] = re[l].mul_add(zr[l], nim[l].mul_add(zi[l], a[l]));
        }
    }
}

#[inline(always)]
fn lane_sums(acc: &[[f64; LANES]; 6]) -> [f64; 6] {
    acc.map(|a| (a[0] + a[1]) + (a[2] + a[3]))
}

/// The six sums of the phasors `z` (per chunk: real parts, imaginary parts), then
/// `z *= r` (the next sample's phasors).
#[inline(always)]
fn sample_and_rotate_kernel(coef: &[f64], z: &mut [f64], r: &[f64]) -> [f64; 6] {
    let mut acc = [[0.0; LANES]; 6];
    for ((c, zc), rc) in coef.chunks_exact(CHUNK).zip(z.chunks_exact_mut(2 * LANES)).zip(r.chunks_exact(2 * LANES)) {
        let zr: [f64; LANES] = zc[..LANES].try_into().unwrap();
        let zi: [f64; LANES] = zc[LANES..].try_into().unwrap();
        chunk_sum(c, &zr, &zi, &mut acc);
        for l in 0..LANES {
            let (rr, ri) = (rc[l], rc[LANES + l]);
            zc[l] = zr[l].mul_add(rr, -(zi[l] * ri));
            zc[LANES + l] = zr[l].mul_add(ri, zi[l] * rr);
        }
    }
    lane_sums(&acc)
}

/// The samples `values` (6 a sample) from the phasors `z`, rotating them by `r` after
/// each ([`sample_and_rotate_kernel`] per sample).
fn samples(coef: &[f64], z: &mut [f64], r: &[f64], values: &mut [f64]) {
    for out in values.chunks_exact_mut(6) {
        out.copy_from_slice(&sample_and_rotate_kernel(coef, z, r));
    }
}

/// [`samples`] in AVX2 intrinsics with FMA: the very operations of
/// [`sample_and_rotate_kernel`] lane by lane (`fmsub(a, b, c)` is `mul_add(a, b, -c)`,
/// exactly rounded either way), so the same bits, with each chunk's six DOF sums in
/// registers (the auto-vectorised kernel spills them and shuffles the coefficients).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn samples_avx2(coef: &[f64], z: &mut [f64], r: &[f64], values: &mut [f64]) {
    use std::arch::x86_64::*;
    let chunks = z.len() / (2 * LANES);
    assert!(coef.len() == CHUNK * chunks && r.len() == z.len() && z.len() == 2 * LANES * chunks);
    let (cp, zp, rp) = (coef.as_ptr(), z.as_mut_ptr(), r.as_ptr());
    for out in values.chunks_exact_mut(6) {
        let mut acc = [_mm256_setzero_pd(); 6];
        for c in 0..chunks {
            // SAFETY (all pointer reads and writes): c < chunks, and the assert above
            // bounds coef, z and r by the chunks
            let (cc, zc, rc) = (cp.add(CHUNK * c), zp.add(2 * LANES * c), rp.add(2 * LANES * c));
            let (zr, zi) = (_mm256_loadu_pd(zc), _mm256_loadu_pd(zc.add(LANES)));
            for (j, s) in acc.iter_mut().enumerate() {
                let (re, nim) =
                    (_mm256_loadu_pd(cc.add(2 * LANES * j)), _mm256_loadu_pd(cc.add(2 * LANES * j + LANES)));
                *s = _mm256_fmadd_pd(re, zr, _mm256_fmadd_pd(nim, zi, *s));
            }
            let (rr, ri) = (_mm256_loadu_pd(rc), _mm256_loadu_pd(rc.add(LANES)));
            _mm256_storeu_pd(zc, _mm256_fmsub_pd(zr, rr, _mm256_mul_pd(zi, ri)));
            _mm256_storeu_pd(zc.add(LANES), _mm256_fmadd_pd(zr, ri, _mm256_mul_pd(zi, rr)));
        }
        for (o, a) in out.iter_mut().zip(&acc) {
            let mut l = [0.0; LANES];
            _mm256_storeu_pd(l.as_mut_ptr(), *a);
            *o = (l[0] + l[1]) + (l[2] + l[3]);
        }
    }
}

/// The six sums at time `t` with each component's phasor from `sin_cos`, the phase
/// shifted by `- k (dx cos beta + dy sin beta)` (zero shift: at W's origin).
#[inline(always)]
fn direct_kernel(w: &WaveExcitation, t: f64, (dx, dy): (f64, f64)) -> [f64; 6] {
    let mut acc = [[0.0; LANES]; 6];
    for (c, coef) in w.coef.chunks_exact(CHUNK).enumerate() {
        let (mut zr, mut zi) = ([0.0; LANES], [0.0; LANES]);
        for l in 0..LANES {
            let k = c * LANES + l;
            let phase = w.omega[k] * t - w.wave_number[k] * (dx * w.cos_heading[k] + dy * w.sin_heading[k]);
            (zi[l], zr[l]) = phase.sin_cos();
        }
        chunk_sum(coef, &zr, &zi, &mut acc);
    }
    lane_sums(&acc)
}

fn direct(w: &WaveExcitation, t: f64, shift: (f64, f64)) -> [f64; 6] {
    direct_kernel(w, t, shift)
}

/// [`direct`] compiled for AVX2 with FMA (the same bits).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn direct_avx2(w: &WaveExcitation, t: f64, shift: (f64, f64)) -> [f64; 6] {
    direct_kernel(w, t, shift)
}

impl ShipForce for WaveExcitation {
    fn name(&self) -> &str {
        "wave excitation"
    }

    fn n_states(&self) -> usize {
        1
    }

    fn work_state(&self) -> Option<usize> {
        Some(0)
    }

    fn energy_role(&self) -> EnergyRole {
        EnergyRole::Unknown("waves do work the bound does not cover".into())
    }

    fn scratch_len(&self) -> usize {
        if self.displaced {
            0
        } else {
            HEAD + plan_len(self.padded()) + 2 * self.padded() + 6 * MAX_NODES + 6 * BLOCK
        }
    }

    fn wrench(&self, kin: &ShipKinematics, _states: &[f64], rates: &mut [f64]) -> Result<Wrench> {
        let q = self.evaluate(kin.time, kin.position.x, kin.position.y);
        Ok(self.wrench_of(kin, &q, rates))
    }

    fn stage_wrench(&self, kin: &ShipKinematics, _states: &[f64], rates: &mut [f64], stage: Stage) -> Result<Wrench> {
        let q = self.at_stage(kin, stage.h, stage.scratch);
        Ok(self.wrench_of(kin, &q, rates))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    fn sea(n: usize, displaced: bool) -> WaveExcitation {
        let omega: Vec<f64> = (0..n).map(|k| 0.3 + 0.9 * k as f64 / n as f64).collect();
        let k: Vec<f64> = omega.iter().map(|w| w * w / 9.81).collect();
        let heading = vec![1.2; n];
        let coef: Vec<[(f64, f64); 6]> = (0..n)
            .map(|k| std::array::from_fn(|j| ((1.0 + j as f64) * (k as f64).cos(), (k as f64 + j as f64).sin())))
            .collect();
        WaveExcitation::new(&omega, &k, &heading, &coef, Ramp { start: 1.0, duration: 5.0 }, [2.0, -1.0], displaced)
            .unwrap()
    }

    fn kin(t: f64, x: f64, y: f64) -> ShipKinematics {
        ShipKinematics {
            time: t,
            position: Vector3::new(x, y, 0.0),
            rotation: Matrix3::identity(),
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
        }
    }

    /// One component, evaluated against its closed form `ramp(t) Re(c e^{i omega t})`,
    /// and in the displaced mode with the phase of the plan position along the heading.
    #[test]
    fn a_component_is_its_closed_form() {
        let (omega, k, beta) = (0.7, 0.05, 0.4);
        let c = (3.0e5, -2.0e5);
        let ramp = Ramp { start: 0.0, duration: 0.0 };
        for displaced in [false, true] {
            let w = WaveExcitation::new(&[omega], &[k], &[beta], &[[c; 6]], ramp, [1.0, 2.0], displaced).unwrap();
            let (t, x, y) = (12.3, 31.0, -7.0);
            let shift = if displaced { k * ((x - 1.0) * beta.cos() + (y - 2.0) * beta.sin()) } else { 0.0 };
            let expected = c.0 * (omega * t - shift).cos() - c.1 * (omega * t - shift).sin();
            for v in w.evaluate(t, x, y) {
                assert!((v - expected).abs() < 1e-9 * 3.6e5, "{v} vs {expected}");
            }
        }
    }

    /// The block cache gives the direct sum at every stage time of a run on the half-step
    /// grid (to the rounding of the rotation), and the same bits whatever block a stage
    /// first fills.
    #[test]
    fn the_blocks_agree_with_the_direct_sum_and_with_each_other() {
        let w = sea(37, false);
        let scale = 37.0 * 6.0;
        // 0.01: the Chebyshev nodes; 0.2: every sample (a block turns too far)
        for h in [0.01, 0.2] {
            let mut scratch = vec![0.0; w.scratch_len()];
            let mut other = vec![0.0; w.scratch_len()];
            let mut worst = 0.0f64;
            for m in (-1300..2700).step_by(7) {
                let t = m as f64 * 0.5 * h;
                let cached = w.at_stage(&kin(t, 0.0, 0.0), h, &mut scratch);
                let direct = w.evaluate(t, 0.0, 0.0);
                for j in 0..6 {
                    worst = worst.max((cached[j] - direct[j]).abs() / scale);
                }
                // a second workspace that visits the samples in another order
                let again = w.at_stage(&kin(t, 0.0, 0.0), h, &mut other);
                assert_eq!(cached, again);
            }
            assert!(worst < 1e-12, "h {h}: {worst:e}");
            // off the grid: the direct sum
            let t = 0.0123;
            assert_eq!(w.at_stage(&kin(t, 0.0, 0.0), h, &mut scratch), w.evaluate(t, 0.0, 0.0));
        }
    }

    /// The portable and the AVX2 kernel give the same bits.
    #[test]
    fn portable_and_avx2_agree_to_the_bit() {
        let mut w = sea(53, false);
        for h in [0.01, 0.2] {
            let mut a = vec![0.0; w.scratch_len()];
            let mut b = a.clone();
            w.simd = Simd::detect();
            let x = w.at_stage(&kin(7.0 * h, 0.0, 0.0), h, &mut a);
            w.simd = Simd::Portable;
            assert_eq!(x, w.at_stage(&kin(7.0 * h, 0.0, 0.0), h, &mut b));
            assert_eq!(a, b);
        }
        let portable = w.evaluate(7.3, 1.0, 2.0);
        w.simd = Simd::detect();
        assert_eq!(portable, w.evaluate(7.3, 1.0, 2.0));
    }

    /// The ramp: 0 before its start, 1 after its end, C2 at both ends, 1/2 half-way.
    #[test]
    fn the_ramp_is_smooth_and_reaches_one() {
        let r = Ramp { start: 2.0, duration: 4.0 };
        assert_eq!((r.factor(1.0), r.factor(2.0), r.factor(6.0), r.factor(9.0)), (0.0, 0.0, 1.0, 1.0));
        assert!((r.factor(4.0) - 0.5).abs() < 1e-15);
        let d = 1e-4;
        for end in [2.0, 6.0] {
            let slope = (r.factor(end + d) - r.factor(end - d)) / (2.0 * d);
            assert!(slope.abs() < 1e-6, "slope {slope} at {end}");
        }
    }

    /// The power of the wrench is `f . v + n . omega`, with the force turned into E.
    #[test]
    fn the_work_rate_is_the_power() {
        let w = sea(5, true);
        let mut k = kin(3.0, 1.0, 2.0);
        let (s, c) = 0.3f64.sin_cos();
        k.rotation = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        k.velocity = Vector3::new(0.5, -0.2, 0.1);
        k.angular_velocity = Vector3::new(0.01, 0.02, -0.03);
        let mut rate = [0.0];
        let wr = w.wrench(&k, &[0.0], &mut rate).unwrap();
        let power = wr.force.dot(&k.velocity) + wr.moment.dot(&k.angular_velocity);
        assert!((rate[0] - power).abs() < 1e-12 * power.abs().max(1.0));
    }

    /// Zero coefficients give a zero wrench, and bad inputs are refused.
    #[test]
    fn zero_amplitude_is_no_force_and_bad_inputs_are_refused() {
        let ramp = Ramp { start: 0.0, duration: 0.0 };
        let w = WaveExcitation::new(&[0.5], &[0.03], &[0.0], &[[(0.0, 0.0); 6]], ramp, [0.0, 0.0], false).unwrap();
        assert!(w.evaluate(4.0, 0.0, 0.0).iter().all(|v| *v == 0.0));
        assert!(WaveExcitation::new(&[0.5], &[0.03, 0.1], &[0.0], &[[(0.0, 0.0); 6]], ramp, [0.0; 2], false).is_err());
        assert!(WaveExcitation::new(&[-0.5], &[0.03], &[0.0], &[[(0.0, 0.0); 6]], ramp, [0.0; 2], false).is_err());
        let bad = Ramp { start: 0.0, duration: -1.0 };
        assert!(WaveExcitation::new(&[0.5], &[0.03], &[0.0], &[[(0.0, 0.0); 6]], bad, [0.0; 2], false).is_err());
    }
}
