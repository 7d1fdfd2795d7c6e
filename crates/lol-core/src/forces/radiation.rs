//! Radiation forces on the ship (Cummins, eq. 2.76): infinite-frequency added mass and
//! the memory force by the complex-diagonal state-space of eq. (2.85).
//!
//! Longer than 600 lines for a reason: the model, its step kernels in portable and in
//! AVX2 form and their bit-for-bit tests stay side by side, since the AVX2 kernels must
//! do the portable code's operations lane by lane.
//!
//! Frame (`docs/conventions.md`, "Hydrodynamic data"): the velocity input and the
//! force output are in ship axes about the point to which the data refer, DOF order
//! `[surge, sway, heave, roll, pitch, yaw]`; the force acts as `-mu`. For each carried
//! state k of element (i, j):
//!
//! ```text
//! dx_k/dt = a_k x_k + v_j,     mu_i += w_k Re(c_k x_k)
//! ```
//!
//! with `w_k = 2` for a conjugate pair carried as one complex state, 1 for a real pole.
//! States are stored as all real parts, then all imaginary parts (sorted by influenced
//! DOF, then radiating DOF; each influenced DOF's states padded with inert ones to whole
//! vectors), then one more state: the work done on the ship by the memory force,
//! `dW/dt = -v . mu` (for the energy audit).
//!
//! Time stepping. The states are linear and diagonal with the ship velocity as input,
//! so they are stepped relative to their free response: RK4 on `y = e^(-a (t - t_n)) x`,
//! whose rate `e^(-a (t - t_n)) v_j` has no state in it (Lawson's integrating-factor
//! RK4, a fourth-order scheme that is exact without input, whatever `a h`). With
//! `z = a h` and the reference-point velocities `v_0..v_3` of the body's four RK4
//! stages, the stage values are
//! `X_0 = x_n`, `X_1 = e^(z/2) (x_n + h v_0 / 2)`, `X_2 = e^(z/2) x_n + h v_1 / 2`,
//! `X_3 = e^z x_n + h e^(z/2) v_2`, and the step is
//! `x_{n+1} = e^z (x_n + h v_0 / 6) + e^(z/2) h (v_1 + v_2) / 3 + h v_3 / 6`.
//! So the four stage outputs need the history values `H_q,i = Re sum_{k of DOF i} g_q x_n`
//! for `g = (w c, w c e^(z/2), w c e^z)` (stages 1 and 2 share the middle one) and the
//! per-element sums `E = Re sum w c` and `G = Re sum w c e^(z/2)` (kept per step size).
//! The update is one pass over the states, and it sums the history values of the new
//! states on its way: a next step of the same size that continues this one
//! (`Stage::continued`, which `integrator::ForceStates` vouch for) takes them from the
//! scratch, so a step reads the states once; any other step sums them at its first
//! stage (a pass of its own). The states are the force's own
//! (`ShipForce::n_own_states`): each step reads them once instead of forming four stage
//! vectors and combining four rate vectors, as the classical RK4 of the same states would.
//! `tests/radiation_stepping.rs` checks one step against the exact solution of
//! `x' = a x + v` (exact without input, Simpson's rule of the response with it) and
//! the whole system against the generic RK4 of the same equations (both converge to
//! one solution, ours at fourth order). The work accumulator is integrated by RK4 like
//! any other state, from the stage outputs.
//!
//! The two kernels in AVX2 intrinsics (`history_avx2`, `advance_avx2`, the advance
//! gathering each vector's inputs by a precomputed permutation and summing the new
//! states' history values as `history` does), with the portable code as their
//! reference: the same operations lane by lane, so the same bits.

use crate::error::{Error, Result};
use crate::forces::{ShipForce, ShipKinematics, Stage, Wrench};
use crate::mass::transfer_to_cog;
use crate::simd::Simd;
use nalgebra::{Complex, Matrix6, Vector3, Vector6};

/// The states of one influenced DOF (a row of the 6 x 6 elements), contiguous.
#[derive(Debug, Clone, Copy)]
struct Row {
    influenced: usize,
    start: usize,
    end: usize,
}

/// The state-space of the memory force. Storage is structure-of-arrays, sorted by
/// influenced DOF (rows), then radiating DOF, so that the step kernels run on whole
/// vectors of `LANES` states: poles `a = a_re + i a_im`, residues times weights
/// `cw = w c`, the radiating DOF of each state (its input). Only the end of each row
/// is padded with inert states (at most `LANES - 1` a row); a vector may hold states of
/// several elements, so the advance gathers each lane's input. The states are stored
/// as all real parts, then all imaginary parts, then the work accumulator.
#[derive(Debug, Clone)]
pub struct StateSpaceRadiation {
    rows: Vec<Row>,
    /// The radiating DOF (the input) of each stored state.
    input: Vec<u8>,
    /// The AVX2 advance's gather of each vector's inputs ([`gather_indices`] of `input`).
    gather: Vec<[i32; 2 * LANES]>,
    a_re: Vec<f64>,
    a_im: Vec<f64>,
    cw_re: Vec<f64>,
    cw_im: Vec<f64>,
    /// `E[i, j] = Re sum_{k of element (i, j)} w c`: the memory force's response to a
    /// velocity step, at its start.
    e0: Matrix6<f64>,
    /// The instructions of the step kernels (same numbers whichever).
    simd: Simd,
    /// From the ship COG to the data's reference point, ship axes.
    cog_to_reference: Vector3<f64>,
    /// `A_inf` moved to the COG (ship axes).
    pub(super) added_mass_cog: Matrix6<f64>,
    fastest: f64,
    /// Where model state k (the order of [`StateSpaceRadiation::new`]'s inputs) is
    /// stored: its real part at `slots[k]`, its imaginary part at `n_poles + slots[k]`.
    slots: Vec<usize>,
    /// The storage function of the passive model, if given ([`StateSpaceRadiation::with_storage`]).
    storage: Option<Storage>,
}

/// A quadratic storage function `V = xi^T P xi / 2` over some real coordinates `xi` of
/// the states (`lossofload.radiation.storage`): `dV/dt <= v . mu + sum_i eps_i v_i^2`.
#[derive(Debug, Clone)]
struct Storage {
    /// Where coordinate a is stored in the state vector.
    index: Vec<usize>,
    /// The upper triangle of P, row by row: row a holds `P[a][a] / 2`, then
    /// `(P[a][b] + P[b][a]) / 2` for b = a + 1 .. m, so that `V = sum_a xi_a (row_a . xi[a..])`: half the products and
    /// half the memory of the dense form.
    upper: Vec<f64>,
    epsilon: Vector6<f64>,
}

impl StateSpaceRadiation {
    /// `poles`/`residues` as (re, im); `weights` 2 (pair) or 1 (real pole);
    /// `added_mass_inf` about the reference point, ship axes.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        influenced: &[usize],
        radiating: &[usize],
        poles: &[(f64, f64)],
        residues: &[(f64, f64)],
        weights: &[f64],
        added_mass_inf: Matrix6<f64>,
        cog_to_reference: Vector3<f64>,
    ) -> Result<Self> {
        let n = poles.len();
        if [influenced.len(), radiating.len(), residues.len(), weights.len()].iter().any(|&m| m != n) {
            return Err(Error::invalid("radiation model", "state arrays of different lengths"));
        }
        let mut fastest: f64 = 0.0;
        for k in 0..n {
            let (i, j) = (influenced[k], radiating[k]);
            if i > 5 || j > 5 {
                return Err(Error::invalid(
                    "radiation model",
                    format!("state {k}: element ({i}, {j}) outside the 6 DOF"),
                ));
            }
            let (a, c, w) = (poles[k], residues[k], weights[k]);
            if ![a.0, a.1, c.0, c.1, w].iter().all(|v| v.is_finite()) {
                return Err(Error::invalid(
                    "radiation model",
                    format!("state {k} of element ({i}, {j}) is not finite"),
                ));
            }
            if a.0 >= 0.0 {
                return Err(Error::invalid(
                    "radiation model",
                    format!("pole {k} of element ({i}, {j}) = {} + {}i is not stable (Re a >= 0)", a.0, a.1),
                ));
            }
            if w != 1.0 && w != 2.0 {
                return Err(Error::invalid("radiation model", format!("state {k}: weight must be 1 or 2, got {w}")));
            }
            if w == 1.0 && (a.1 != 0.0 || c.1 != 0.0) {
                return Err(Error::invalid("radiation model", format!("state {k}: a real pole needs real a and c")));
            }
            fastest = fastest.max((a.0 * a.0 + a.1 * a.1).sqrt());
        }
        // the states sorted by element (influenced, then radiating DOF); each row (the
        // elements of one influenced DOF) ends with inert states (no input, no output;
        // they stay zero) up to whole vectors of LANES
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&k| (influenced[k], radiating[k], k));
        let mut rows: Vec<Row> = Vec::new();
        let (mut a_re, mut a_im, mut cw_re, mut cw_im, mut input) = (vec![], vec![], vec![], vec![], vec![]);
        let mut slots = vec![0; n];
        for (pos, &k) in order.iter().enumerate() {
            if !matches!(rows.last(), Some(r) if r.influenced == influenced[k]) {
                rows.push(Row { influenced: influenced[k], start: a_re.len(), end: a_re.len() });
            }
            slots[k] = a_re.len();
            a_re.push(poles[k].0);
            a_im.push(poles[k].1);
            cw_re.push(weights[k] * residues[k].0);
            cw_im.push(weights[k] * residues[k].1);
            input.push(radiating[k] as u8);
            if order.get(pos + 1).is_none_or(|&next| influenced[next] != influenced[k]) {
                while !a_re.len().is_multiple_of(LANES) {
                    a_re.push(-1.0);
                    a_im.push(0.0);
                    cw_re.push(0.0);
                    cw_im.push(0.0);
                    input.push(NO_INPUT);
                }
                rows.last_mut().expect("a row").end = a_re.len();
            }
        }
        if added_mass_inf.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid("added_mass_inf", "contains NaN or infinite values"));
        }
        let scale = added_mass_inf.abs().max().max(f64::MIN_POSITIVE);
        if (added_mass_inf - added_mass_inf.transpose()).abs().max() > 1e-6 * scale {
            return Err(Error::invalid("added_mass_inf", "must be symmetric"));
        }
        let sym = (added_mass_inf + added_mass_inf.transpose()) * 0.5;
        let e0 = element_sums(&rows, &input, &cw_re);
        Ok(StateSpaceRadiation {
            e0,
            simd: Simd::detect(),
            rows,
            gather: gather_indices(&input),
            input,
            a_re,
            a_im,
            cw_re,
            cw_im,
            cog_to_reference,
            added_mass_cog: transfer_to_cog(&sym, &cog_to_reference),
            fastest,
            slots,
            storage: None,
        })
    }

    fn n_poles(&self) -> usize {
        self.a_re.len()
    }

    /// Where each model state is stored (see the field `slots`).
    pub fn model_state_slots(&self) -> &[usize] {
        &self.slots
    }

    /// Runs the step kernels with at most these instructions (default: the widest the
    /// CPU has). The numbers are the same to the bit whichever; tests check it.
    pub fn with_simd(mut self, at_most: Simd) -> Self {
        self.simd = if at_most == Simd::Portable { Simd::Portable } else { Simd::detect() };
        self
    }
}

impl ShipForce for StateSpaceRadiation {
    fn name(&self) -> &str {
        "radiation (state-space)"
    }

    fn n_states(&self) -> usize {
        2 * self.n_poles() + 1
    }

    fn fastest_rate(&self) -> f64 {
        self.fastest
    }

    fn work_state(&self) -> Option<usize> {
        Some(2 * self.n_poles())
    }

    fn added_mass(&self) -> Option<Matrix6<f64>> {
        Some(self.added_mass_cog)
    }

    fn n_own_states(&self) -> usize {
        2 * self.n_poles()
    }

    /// `x <- R(z) x + h q(z, v)` ("Time stepping"): finite from finite states and inputs.
    fn own_states_stay_finite(&self) -> bool {
        true
    }

    fn energy_role(&self) -> crate::forces::EnergyRole {
        match &self.storage {
            Some(s) => {
                crate::forces::EnergyRole::Storage { epsilon: s.epsilon, cog_to_reference: self.cog_to_reference }
            }
            None => crate::forces::EnergyRole::Unknown(
                "the radiation model has no storage function (RadiationModel.storage_function() computes it)".into(),
            ),
        }
    }

    fn stored_energy(&self, states: &[f64]) -> f64 {
        let Some(s) = &self.storage else { return 0.0 };
        let xi: Vec<f64> = s.index.iter().map(|&i| states[i]).collect();
        upper_form(&s.upper, &xi)
    }

    fn scratch_len(&self) -> usize {
        // the stage velocities v_r (4 x 6), the history values H_q (3 x 6), G (6 x 6),
        // the step size the history values are for (0: none), the step size the rest is
        // for, then per state e^z, e^(z/2), cw e^(z/2) and cw e^z (re, im: 8 x n)
        HEAD + 8 * self.n_poles()
    }

    fn stage_wrench(&self, kin: &ShipKinematics, _states: &[f64], rates: &mut [f64], stage: Stage) -> Result<Wrench> {
        let v = self.reference_velocity(kin);
        let n = self.n_poles();
        let Stage { index, h, start, scratch, continued } = stage;
        let (head, per) = scratch.split_at_mut(HEAD);
        head[6 * index..6 * index + 6].copy_from_slice(v.as_slice());
        // the history values of the start states: summed by the last step's advance if
        // this step continues it at the same step size, else here
        if index == 0 && !(continued && head[KEPT_FOR] == h) {
            self.prepare(h, head, per);
            let part = |q: usize| (&per[2 * q * n..(2 * q + 1) * n], &per[(2 * q + 1) * n..(2 * q + 2) * n]);
            let f = history(
                self.simd,
                &self.rows,
                [(&self.cw_re, &self.cw_im), part(2), part(3)],
                (&start[..n], &start[n..2 * n]),
            );
            for (q, fq) in f.iter().enumerate() {
                head[24 + 6 * q..30 + 6 * q].copy_from_slice(fq);
            }
        }
        let f = |q: usize| Vector6::from_column_slice(&head[24 + 6 * q..30 + 6 * q]);
        let vr = |r: usize| Vector6::from_column_slice(&head[6 * r..6 * r + 6]);
        let g = || Matrix6::from_column_slice(&head[42..78]);
        // the stage values of the states (module doc, "Time stepping") through the output
        let mu = match index {
            0 => f(0),
            1 => f(1) + g() * vr(0) * (0.5 * h),
            2 => f(1) + self.e0 * vr(1) * (0.5 * h),
            _ => f(2) + g() * vr(2) * h,
        };
        rates[2 * n] = -v.dot(&mu);
        Ok(self.wrench_of(kin, &mu))
    }

    /// The advance, and in the same pass the history values of the new states for a
    /// next step of the same size (kept in the scratch for its first stage).
    fn finish_step(&self, h: f64, states: &mut [f64], sc: &mut [f64]) {
        let n = self.n_poles();
        let (head, per) = sc.split_at_mut(HEAD);
        self.prepare(h, head, per);
        let (re, rest) = states.split_at_mut(n);
        let x = (re, &mut rest[..n]);
        let part = |q: usize| (&per[2 * q * n..(2 * q + 1) * n], &per[(2 * q + 1) * n..(2 * q + 2) * n]);
        let steps = Steps { input: &self.input, gather: &self.gather, rows: &self.rows, ez: part(0), ezh: part(1) };
        let g = [(&self.cw_re[..], &self.cw_im[..]), part(2), part(3)];
        let f = advance(self.simd, &steps, g, h, &head[..24], x);
        for (q, fq) in f.iter().enumerate() {
            head[24 + 6 * q..30 + 6 * q].copy_from_slice(fq);
        }
        head[KEPT_FOR] = h;
    }

    fn wrench(&self, kin: &ShipKinematics, states: &[f64], rates: &mut [f64]) -> Result<Wrench> {
        let v = self.reference_velocity(kin);
        let n = self.n_poles();
        let (re, im) = (&states[..n], &states[n..2 * n]);
        let (d_re, rest) = rates.split_at_mut(n);
        let (d_im, d_work) = rest.split_at_mut(n);
        // (a_re + i a_im)(x_re + i x_im) over all states at once (vectorises) ...
        for ((((dr, di), (xr, xi)), ar), ai) in
            d_re.iter_mut().zip(d_im.iter_mut()).zip(re.iter().zip(im)).zip(&self.a_re).zip(&self.a_im)
        {
            *dr = ar * xr - ai * xi;
            *di = ar * xi + ai * xr;
        }
        // ... then the input v_j per state and per row the output mu_i += Re(w c x)
        d_re.iter_mut().zip(&self.input).filter(|(_, &j)| j != NO_INPUT).for_each(|(d, &j)| *d += v[j as usize]);
        let mut mu = Vector6::zeros();
        for row in &self.rows {
            let r = row.start..row.end;
            mu[row.influenced] += dot_re(&self.cw_re[r.clone()], &self.cw_im[r.clone()], &re[r.clone()], &im[r]);
        }
        d_work[0] = -v.dot(&mu);
        Ok(self.wrench_of(kin, &mu))
    }
}

impl StateSpaceRadiation {
    /// Velocity `[v, omega]` of the reference point, ship axes.
    fn reference_velocity(&self, kin: &ShipKinematics) -> Vector6<f64> {
        let w = kin.angular_velocity;
        let v = kin.rotation.transpose() * kin.velocity + w.cross(&self.cog_to_reference);
        Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
    }

    /// The constants of a step of size `h` in `head` (G) and `per` (per state `e^z`,
    /// `e^(z/2)`, `cw e^(z/2)`, `cw e^z`, z = a h), kept while h stays (a split step
    /// changes it; a fresh workspace holds h = 0, which is never taken as kept).
    fn prepare(&self, h: f64, head: &mut [f64], per: &mut [f64]) {
        if head[HEAD - 1] == h && h != 0.0 {
            return;
        }
        let n = self.n_poles();
        for k in 0..n {
            let z = Complex::new(self.a_re[k], self.a_im[k]) * h;
            let cw = Complex::new(self.cw_re[k], self.cw_im[k]);
            let (e, e_half) = (z.exp(), (z * 0.5).exp());
            let (g_half, g) = (cw * e_half, cw * e);
            for (q, v) in [e, e_half, g_half, g].into_iter().enumerate() {
                per[2 * q * n + k] = v.re;
                per[(2 * q + 1) * n + k] = v.im;
            }
        }
        let g = element_sums(&self.rows, &self.input, &per[4 * n..5 * n]);
        head[42..78].copy_from_slice(g.as_slice());
        head[HEAD - 1] = h;
    }

    /// The wrench of the memory force `-mu` (reference point, ship axes) on the ship.
    fn wrench_of(&self, kin: &ShipKinematics, mu: &Vector6<f64>) -> Wrench {
        let f_s = -Vector3::new(mu[0], mu[1], mu[2]);
        let m_ref = -Vector3::new(mu[3], mu[4], mu[5]);
        let moment = m_ref + self.cog_to_reference.cross(&f_s);
        Wrench { force: kin.rotation * f_s, moment }
    }
}

impl StateSpaceRadiation {
    /// With the storage function `V = xi^T P xi / 2` of the model: `coordinates[a]` is
    /// 2 k for the real part of model state k (the order of [`StateSpaceRadiation::new`]'s
    /// inputs), 2 k + 1 for its imaginary part; `matrix` is P (row-major, symmetric,
    /// positive semi-definite); `epsilon` the feed-through of its dissipation inequality
    /// per DOF `[surge .. yaw]` (`dV/dt <= v . mu + sum_i epsilon_i v_i^2`).
    pub fn with_storage(mut self, coordinates: &[usize], matrix: &[f64], epsilon: [f64; 6]) -> Result<Self> {
        let m = coordinates.len();
        let name = "radiation storage function";
        if matrix.len() != m * m {
            return Err(Error::invalid(name, format!("needs a {m} x {m} matrix, got {} values", matrix.len())));
        }
        let mut seen = vec![false; 2 * self.slots.len()];
        let mut index = Vec::with_capacity(m);
        for &c in coordinates {
            let k = c / 2;
            if k >= self.slots.len() || std::mem::replace(&mut seen[c], true) {
                return Err(Error::invalid(
                    name,
                    format!("coordinate {c} is repeated or not one of the model's {} states", self.slots.len()),
                ));
            }
            index.push(if c % 2 == 0 { self.slots[k] } else { self.n_poles() + self.slots[k] });
        }
        if let Some(bad) = matrix.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid(name, format!("matrix value {bad} is not finite")));
        }
        let scale = matrix.iter().fold(0.0_f64, |s, v| s.max(v.abs())).max(f64::MIN_POSITIVE);
        for a in 0..m {
            for b in 0..a {
                if (matrix[a * m + b] - matrix[b * m + a]).abs() > 1e-9 * scale {
                    return Err(Error::invalid(name, format!("the matrix is not symmetric at ({a}, {b})")));
                }
            }
        }
        if epsilon.iter().any(|e| !(e.is_finite() && *e >= 0.0)) {
            return Err(Error::invalid(name, format!("epsilon must be finite and >= 0, got {epsilon:?}")));
        }
        let mut upper = Vec::with_capacity(m * (m + 1) / 2);
        for a in 0..m {
            upper.push(0.5 * matrix[a * m + a]);
            // the form's coefficient of xi_a xi_b, whichever of the two (equal to 1e-9) P holds
            upper.extend((a + 1..m).map(|b| 0.5 * (matrix[a * m + b] + matrix[b * m + a])));
        }
        self.storage = Some(Storage { index, upper, epsilon: Vector6::from(epsilon) });
        Ok(self)
    }
}

/// Vector width of the step kernels: each row (influenced DOF) is padded to a multiple
/// of it, and the history values are summed in these lanes (a fixed order, so the numbers do
/// not depend on the CPU).
const LANES: usize = 4;
/// The radiation's scratch before its per-state part: the stage velocities (24), the
/// history values (18), G (36, column-major), the step size of the history values
/// ([`KEPT_FOR`]), the step size of G and the per-state part.
const HEAD: usize = 80;
/// Where the scratch keeps the step size that the history values were summed for by
/// [`ShipForce::finish_step`] (0: they were not).
const KEPT_FOR: usize = 78;

/// `S[i, j] = sum_{k of element (i, j)} values[k]`, in state order.
fn element_sums(rows: &[Row], input: &[u8], values: &[f64]) -> Matrix6<f64> {
    let mut s = Matrix6::zeros();
    for row in rows {
        for k in (row.start..row.end).filter(|&k| input[k] != NO_INPUT) {
            s[(row.influenced, input[k] as usize)] += values[k];
        }
    }
    s
}

/// The `input` of an inert padding state: no radiating DOF, no input.
const NO_INPUT: u8 = 6;

/// Lanes of [`upper_form`]'s dot products: 16 independent sums, so that many additions
/// are in flight (one running sum waits on each addition's latency). The compiler keeps
/// them in eight SSE registers; built for AVX2 it makes the same code (measured), so
/// there is one build.
const FORM_LANES: usize = 16;

/// `sum_a xi_a (row_a . xi[a..])` over the rows of [`Storage::upper`]: each dot product
/// in [`FORM_LANES`] fixed lanes (element b of a row in lane b mod 16), the lanes summed
/// in a fixed tree, then the row's tail.
fn upper_form(upper: &[f64], xi: &[f64]) -> f64 {
    let mut rest = upper;
    let mut v = 0.0;
    for a in 0..xi.len() {
        let (row, tail) = rest.split_at(xi.len() - a);
        v += xi[a] * lane_dot(row, &xi[a..]);
        rest = tail;
    }
    v
}

/// `row . x` in [`FORM_LANES`] fixed lanes, the lanes summed in a fixed tree, then the tail.
#[inline(always)]
fn lane_dot(row: &[f64], x: &[f64]) -> f64 {
    let mut acc = [0.0; FORM_LANES];
    let n = row.len() - row.len() % FORM_LANES;
    for (r, x) in row[..n].chunks_exact(FORM_LANES).zip(x[..n].chunks_exact(FORM_LANES)) {
        for l in 0..FORM_LANES {
            acc[l] += r[l] * x[l];
        }
    }
    let mut w = FORM_LANES;
    while w > 1 {
        w /= 2;
        for l in 0..w {
            acc[l] += acc[l + w];
        }
    }
    let tail: f64 = row[n..].iter().zip(&x[n..]).map(|(r, x)| r * x).sum();
    acc[0] + tail
}

type Parts<'a> = (&'a [f64], &'a [f64]);

/// The history values `H[q][i] = Re sum_{k of DOF i} g_q,k x_k` of the states x at a
/// step's start, for the three weights `g = (cw, cw e^(z/2), cw e^z)`: the memory force
/// at the step's start, and that of the states carried without input to its middle and
/// its end.
fn history(simd: Simd, rows: &[Row], g: [Parts; 3], x: Parts) -> [[f64; 6]; 3] {
    let n = x.0.len();
    assert!(g.iter().all(|p| p.0.len() == n && p.1.len() == n) && x.1.len() == n);
    assert!(rows.iter().all(|r| r.end <= n && r.start.is_multiple_of(LANES) && r.end.is_multiple_of(LANES)));
    #[cfg(target_arch = "x86_64")]
    if simd == Simd::Avx2Fma {
        // SAFETY: `Simd::detect` found these features on this CPU; the rows are whole
        // vectors within the arrays (asserted above).
        return unsafe { history_avx2(rows, g, x) };
    }
    let _ = simd;
    history_portable(rows, g, x)
}

/// The lanes' sums of [`history`], per influenced DOF: `(v0 + v2) + (v1 + v3)`.
fn history_of_lanes(acc: &[[[f64; LANES]; 3]; 6]) -> [[f64; 6]; 3] {
    std::array::from_fn(|q| {
        std::array::from_fn(|i| {
            let v = &acc[i][q];
            (v[0] + v[2]) + (v[1] + v[3])
        })
    })
}

/// [`history`] lane by lane: the reference arithmetic of the AVX2 kernel.
fn history_portable(rows: &[Row], g: [Parts; 3], x: Parts) -> [[f64; 6]; 3] {
    let mut acc = [[[0.0f64; LANES]; 3]; 6];
    for row in rows {
        let mut sum = [[0.0f64; LANES]; 3];
        for c in (row.start..row.end).step_by(LANES) {
            for l in 0..LANES {
                let k = c + l;
                for q in 0..3 {
                    sum[q][l] += g[q].0[k].mul_add(x.0[k], -(g[q].1[k] * x.1[k]));
                }
            }
        }
        acc[row.influenced] = sum;
    }
    history_of_lanes(&acc)
}

/// [`history_portable`] in AVX2 registers, one vector of `LANES` states at a time: the
/// same operations lane by lane (`fmsub(a, b, c)` is `a.mul_add(b, -c)`), so the same bits.
///
/// # Safety
/// The CPU has AVX2 and FMA; every row is whole vectors within the arrays.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn history_avx2(rows: &[Row], g: [Parts; 3], x: Parts) -> [[f64; 6]; 3] {
    use std::arch::x86_64::*;
    let mut acc = [[[0.0f64; LANES]; 3]; 6];
    for row in rows {
        let mut sum = [_mm256_setzero_pd(); 3];
        for c in (row.start..row.end).step_by(LANES) {
            let ld = |v: &[f64]| _mm256_loadu_pd(v.as_ptr().add(c));
            let (xr, xi) = (ld(x.0), ld(x.1));
            for (s, gq) in sum.iter_mut().zip(&g) {
                *s = _mm256_add_pd(*s, _mm256_fmsub_pd(ld(gq.0), xr, _mm256_mul_pd(ld(gq.1), xi)));
            }
        }
        for (q, s) in sum.iter().enumerate() {
            _mm256_storeu_pd(acc[row.influenced][q].as_mut_ptr(), *s);
        }
    }
    history_of_lanes(&acc)
}

/// The three input sums of each radiating DOF j (row j; row `NO_INPUT` zero) from the
/// stage velocities `v` (`v[6 r + j]`, stage r), for [`advance`]:
/// `(h v_0 / 6, h (v_1 + v_2) / 3, h v_3 / 6)`.
fn input_sums(h: f64, v: &[f64]) -> [[f64; 3]; 7] {
    const SIXTH: f64 = 1.0 / 6.0;
    const THIRD: f64 = 1.0 / 3.0;
    std::array::from_fn(|j| {
        if j == NO_INPUT as usize {
            return [0.0; 3];
        }
        let vr: [f64; 4] = std::array::from_fn(|r| v[6 * r + j]);
        [h * vr[0] * SIXTH, h * (vr[1] + vr[2]) * THIRD, h * vr[3] * SIXTH]
    })
}

/// What the step of the states needs besides their values: each state's radiating DOF
/// (`input`; `NO_INPUT` for the inert states, which stay zero), its AVX2 gather
/// ([`gather_indices`] of `input`), the rows, `e^z` and `e^(z/2)`.
struct Steps<'a> {
    input: &'a [u8],
    gather: &'a [[i32; 2 * LANES]],
    rows: &'a [Row],
    ez: Parts<'a>,
    ezh: Parts<'a>,
}

/// The step of the states (module doc, "Time stepping"):
/// `x <- e^z (x + h v_0 / 6) + e^(z/2) h (v_1 + v_2) / 3 + h v_3 / 6` from the stage
/// velocities `v` of each state's radiating DOF; returns the [`history`] values of the
/// new states for the weights `g`, summed in the same pass (the same numbers as
/// [`history`] of them, one pass over the states a step instead of two).
fn advance(simd: Simd, s: &Steps, g: [Parts; 3], h: f64, v: &[f64], x: (&mut [f64], &mut [f64])) -> [[f64; 6]; 3] {
    let n = s.input.len();
    let parts = [s.ez, s.ezh, g[0], g[1], g[2]];
    assert!(parts.iter().all(|p| p.0.len() == n && p.1.len() == n) && x.0.len() == n && x.1.len() == n);
    assert!(n.is_multiple_of(LANES) && s.gather.len() == n / LANES);
    assert!(s.rows.iter().all(|r| r.end <= n && r.start.is_multiple_of(LANES) && r.end.is_multiple_of(LANES)));
    // the rows tile the states, so that the pass over them advances every state
    assert!(s.rows.iter().try_fold(0, |at, r| (r.start == at).then_some(r.end)) == Some(n));
    let hu = input_sums(h, v);
    #[cfg(target_arch = "x86_64")]
    if simd == Simd::Avx2Fma {
        // SAFETY: `Simd::detect` found these features on this CPU; all arrays hold
        // `n` values, a whole number of vectors, and so do the rows (asserted above).
        return unsafe { advance_avx2(s, &hu, g, x) };
    }
    let _ = simd;
    advance_portable(s, &hu, g, x)
}

/// One state's step of [`advance`]; returns the new (re, im).
#[inline(always)]
fn advance_state(er: f64, ei: f64, hr: f64, hi: f64, hu: &[f64; 3], x: f64, y: f64) -> (f64, f64) {
    let t = x + hu[0];
    (er.mul_add(t, (-ei).mul_add(y, hr.mul_add(hu[1], hu[2]))), er.mul_add(y, ei.mul_add(t, hi * hu[1])))
}

/// [`advance`] state by state, row by row: the reference arithmetic of the AVX2 kernel
/// (the history sums as [`history_portable`] forms them).
fn advance_portable(s: &Steps, hu: &[[f64; 3]; 7], g: [Parts; 3], x: (&mut [f64], &mut [f64])) -> [[f64; 6]; 3] {
    let (re, im) = x;
    let (ez, ezh) = (s.ez, s.ezh);
    let mut acc = [[[0.0f64; LANES]; 3]; 6];
    for row in s.rows {
        let mut sum = [[0.0f64; LANES]; 3];
        for c in (row.start..row.end).step_by(LANES) {
            for l in 0..LANES {
                let k = c + l;
                let u = &hu[s.input[k] as usize];
                (re[k], im[k]) = advance_state(ez.0[k], ez.1[k], ezh.0[k], ezh.1[k], u, re[k], im[k]);
                for q in 0..3 {
                    sum[q][l] += g[q].0[k].mul_add(re[k], -(g[q].1[k] * im[k]));
                }
            }
        }
        acc[row.influenced] = sum;
    }
    history_of_lanes(&acc)
}

/// Per vector of `LANES` states, the indices that gather each lane's input sums from a
/// table of the eight DOF slots `[0..6, NO_INPUT, unused]` held in two registers
/// (slots 0-3, 4-7): lane l takes the 32-bit words `2 (j & 3)`, `2 (j & 3) + 1` of
/// either register (`_mm256_permutevar8x32_ps` reads the low 3 bits of a word), and the
/// sign bit of its upper word says which one (`_mm256_blendv_pd`: set for j >= 4).
fn gather_indices(input: &[u8]) -> Vec<[i32; 2 * LANES]> {
    input
        .chunks_exact(LANES)
        .map(|lanes| {
            let mut w = [0i32; 2 * LANES];
            for (l, &j) in lanes.iter().enumerate() {
                let low = 2 * (j as i32 & 3);
                w[2 * l] = low;
                w[2 * l + 1] = (low + 1) | if j >= 4 { i32::MIN } else { 0 };
            }
            w
        })
        .collect()
}

/// [`advance_portable`] in AVX2 registers, the inputs gathered by a permutation (no
/// arithmetic): the same operations lane by lane (`fnmadd(a, b, c)` is
/// `(-a).mul_add(b, c)`, `fmsub(a, b, c)` is `a.mul_add(b, -c)`), so the same bits.
///
/// # Safety
/// The CPU has AVX2 and FMA; the arrays hold `LANES * gather.len()` values and the rows
/// are whole vectors within them.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn advance_avx2(s: &Steps, hu: &[[f64; 3]; 7], g: [Parts; 3], x: (&mut [f64], &mut [f64])) -> [[f64; 6]; 3] {
    use std::arch::x86_64::*;
    // the input sums by m, over the eight DOF slots (slot 7 unused)
    let table: [[__m256d; 2]; 3] = std::array::from_fn(|m| {
        let col: [f64; 8] = std::array::from_fn(|j| if j < 7 { hu[j][m] } else { 0.0 });
        [_mm256_loadu_pd(col.as_ptr()), _mm256_loadu_pd(col.as_ptr().add(4))]
    });
    let (re, im) = (x.0.as_mut_ptr(), x.1.as_mut_ptr());
    let mut acc = [[[0.0f64; LANES]; 3]; 6];
    for row in s.rows {
        let mut sum = [_mm256_setzero_pd(); 3];
        for c in (row.start..row.end).step_by(LANES) {
            let idx = _mm256_loadu_si256(s.gather[c / LANES].as_ptr() as *const __m256i);
            let pick = |t: &[__m256d; 2]| {
                let perm = |reg: __m256d| _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(reg), idx));
                _mm256_blendv_pd(perm(t[0]), perm(t[1]), _mm256_castsi256_pd(idx))
            };
            let (u0, u1, u2) = (pick(&table[0]), pick(&table[1]), pick(&table[2]));
            let ld = |p: &[f64]| _mm256_loadu_pd(p.as_ptr().add(c));
            let (er, ei, hr, hi) = (ld(s.ez.0), ld(s.ez.1), ld(s.ezh.0), ld(s.ezh.1));
            let (xr, xi) = (_mm256_loadu_pd(re.add(c)), _mm256_loadu_pd(im.add(c)));
            let t = _mm256_add_pd(xr, u0);
            let yr = _mm256_fmadd_pd(er, t, _mm256_fnmadd_pd(ei, xi, _mm256_fmadd_pd(hr, u1, u2)));
            let yi = _mm256_fmadd_pd(er, xi, _mm256_fmadd_pd(ei, t, _mm256_mul_pd(hi, u1)));
            _mm256_storeu_pd(re.add(c), yr);
            _mm256_storeu_pd(im.add(c), yi);
            for (s, gq) in sum.iter_mut().zip(&g) {
                *s = _mm256_add_pd(*s, _mm256_fmsub_pd(ld(gq.0), yr, _mm256_mul_pd(ld(gq.1), yi)));
            }
        }
        for (q, s) in sum.iter().enumerate() {
            _mm256_storeu_pd(acc[row.influenced][q].as_mut_ptr(), *s);
        }
    }
    history_of_lanes(&acc)
}

/// `Re(sum_k a_k x_k)` for complex a, x given as parts, in four lanes (so that it
/// vectorises; the order is fixed, so results are reproducible).
#[inline]
fn dot_re(a_re: &[f64], a_im: &[f64], x_re: &[f64], x_im: &[f64]) -> f64 {
    let n = a_re.len().min(a_im.len()).min(x_re.len()).min(x_im.len());
    let m = n - n % 4;
    let mut acc = [0.0f64; 4];
    for c in (0..m).step_by(4) {
        for l in 0..4 {
            acc[l] += a_re[c + l] * x_re[c + l] - a_im[c + l] * x_im[c + l];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for k in m..n {
        s += a_re[k] * x_re[k] - a_im[k] * x_im[k];
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values of every size and sign, from a fixed sequence (no generator needed).
    fn values(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi((s % 7) as i32 - 3)
            })
            .collect()
    }

    #[test]
    fn the_storage_form_in_lanes_is_the_quadratic_form() {
        // 37 coordinates: rows of every length mod 16, and whole lane blocks
        let m = 37;
        let (upper, xi) = (values(m * (m + 1) / 2, 7), values(m, 8));
        let lanes = upper_form(&upper, &xi);
        // the form as written: sum_a xi_a sum_{b >= a} upper[a][b - a] xi_b, in plain order
        let (mut plain, mut at) = (0.0, 0);
        for a in 0..m {
            plain += xi[a] * (a..m).map(|b| upper[at + b - a] * xi[b]).sum::<f64>();
            at += m - a;
        }
        let scale: f64 = (0..m).map(|a| xi[a].abs()).sum::<f64>().powi(2) * 1e3;
        assert!((lanes - plain).abs() <= 1e-14 * scale, "{lanes} against {plain}");
    }

    #[test]
    fn the_avx2_kernels_give_the_portable_bits_for_every_input_in_every_lane() {
        if Simd::detect() != Simd::Avx2Fma {
            return; // nothing to compare on this CPU
        }
        // every radiating DOF and the inert input in every lane: the gather's two
        // registers (DOF 0-3, 4-7) and its blend
        let input: Vec<u8> = (0..7 * LANES * 3).map(|k| ((k * 5 + k / 7) % 7) as u8).collect();
        let n = input.len();
        let gather = gather_indices(&input);
        let (ez, ezh, v) = (values(2 * n, 1), values(2 * n, 2), values(24, 3));
        let x0 = values(2 * n, 4);
        // rows of several lengths
        let rows = [Row { influenced: 4, start: 0, end: 8 }, Row { influenced: 1, start: 8, end: n }];
        let g: Vec<Vec<f64>> = (5..8).map(|seed| values(2 * n, seed)).collect();
        let g: [Parts; 3] = std::array::from_fn(|q| (&g[q][..n], &g[q][n..]));
        let run = |simd: Simd| {
            let (mut re, mut im) = (x0[..n].to_vec(), x0[n..].to_vec());
            let steps = Steps {
                input: &input,
                gather: &gather,
                rows: &rows,
                ez: (&ez[..n], &ez[n..]),
                ezh: (&ezh[..n], &ezh[n..]),
            };
            let f = advance(simd, &steps, g, 0.37, &v, (&mut re, &mut im));
            (re, im, f)
        };
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        let (wide, portable) = (run(Simd::Avx2Fma), run(Simd::Portable));
        assert_eq!(bits(&wide.0), bits(&portable.0), "real parts");
        assert_eq!(bits(&wide.1), bits(&portable.1), "imaginary parts");
        assert!(wide.0.iter().zip(&x0).any(|(a, b)| a != b), "the states moved");
        // the history values: of the start states, and those of the new states that
        // the advance summed on its way, which are the history of the new states
        let y = |simd: Simd, x: Parts| history(simd, &rows, g, x);
        let (start_wide, start_portable) =
            (y(Simd::Avx2Fma, (&x0[..n], &x0[n..])), y(Simd::Portable, (&x0[..n], &x0[n..])));
        let after = y(Simd::Portable, (&portable.0, &portable.1));
        for q in 0..3 {
            assert_eq!(bits(&start_wide[q]), bits(&start_portable[q]), "history value {q}");
            assert!(start_wide[q][4] != 0.0 && start_wide[q][1] != 0.0 && start_wide[q][0] == 0.0);
            assert_eq!(bits(&wide.2[q]), bits(&portable.2[q]), "history value {q} of the advance");
            assert_eq!(bits(&portable.2[q]), bits(&after[q]), "history value {q} of the new states");
            assert!(after[q][4] != start_portable[q][4], "the history moved with the states");
        }
    }
}
