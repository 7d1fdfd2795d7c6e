//! Non-linear hydrostatics from a pre-computed table (dissertation Section 2.4):
//! the still-water wrench over (heave of the hull reference point, heel, trim),
//! interpolated by a C2 tricubic Hermite spline (heel periodic over the full circle).
//!
//! The grid and the node data are those of `lossofload.hydrostatic_table` (its module
//! docstring is the specification): `hermite[p, q, r, i, j, k, c]` holds
//! `d^(p+q+r) W_c / (dz^p dheel^q dtrim^r)` at node (i, j, k) for c in (fz, mx, my),
//! about the reference point in the yaw-aligned frame; attitude `Ry(trim) Rx(heel)`.
//! Yaw and horizontal position only rotate and move the wrench (docs/model.md, "Still-water
//! hydrostatics").
//! Out-of-range heave or trim stops the run with an error naming time and value.

use crate::error::{Error, Result};
use crate::forces::{ShipForce, ShipKinematics, Wrench};
use crate::rotations::heel_trim_attitude;
use crate::simd::Simd;
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::sync::Arc;

/// A hydrostatic table placed on a ship: the shared grid and node data, and the
/// vector from the ship COG to the table's reference point. Cloning or placing it
/// anew ([`HydrostaticTable::placed`]) shares the data.
#[derive(Debug, Clone)]
pub struct HydrostaticTable {
    grid: TableGrid,
    /// Node-major, then component: `((i * nheel + j) * ntrim + k) * 24 + c * 8 + p * 4 + q * 2 + r`
    /// (a node's eight derivatives of one component side by side, as the lookup sums them).
    nodes: Arc<[f64]>,
    /// The potential `U = -rho g int_V z dV` in the same layout with one component, if tabulated.
    potential: Option<Arc<[f64]>>,
    /// From the ship COG to the table's reference point, ship axes [m].
    cog_to_reference: Vector3<f64>,
    /// The instructions of the lookup (same numbers whichever).
    simd: Simd,
}

/// The grid of a table (copied into each placement; the node data are shared).
#[derive(Debug, Clone, Copy)]
pub struct TableGrid {
    z0: f64,
    dz: f64,
    nz: usize,
    nheel: usize,
    dheel: f64,
    trim0: f64,
    dtrim: f64,
    ntrim: usize,
}

impl std::ops::Deref for HydrostaticTable {
    type Target = TableGrid;
    fn deref(&self) -> &TableGrid {
        &self.grid
    }
}

/// Values and their derivatives `d/d(z, heel, trim)` (`grad[c][v]`).
pub type Valued<const NC: usize> = ([f64; NC], [[f64; 3]; NC]);

/// d/dx of [`hermite_basis`] (x = t h).
fn hermite_slope(t: f64, h: f64) -> [[f64; 2]; 2] {
    let t2 = t * t;
    [[(6.0 * t2 - 6.0 * t) / h, 3.0 * t2 - 4.0 * t + 1.0], [(-6.0 * t2 + 6.0 * t) / h, 3.0 * t2 - 2.0 * t]]
}

fn hermite_basis(t: f64, h: f64) -> [[f64; 2]; 2] {
    let (t2, t3) = (t * t, t * t * t);
    [[2.0 * t3 - 3.0 * t2 + 1.0, h * (t3 - 2.0 * t2 + t)], [-2.0 * t3 + 3.0 * t2, h * (t3 - t2)]]
}

/// Checks a table grid's node counts: at least 2 heave, 4 heel and 2 trim nodes (the
/// fewest a table takes; the rule of [`HydrostaticTable::new`]
/// and of Python's `HydrostaticTable`).
pub fn check_node_counts(nz: usize, nheel: usize, ntrim: usize) -> Result<()> {
    if nz < 2 || ntrim < 2 || nheel < 4 {
        return Err(Error::invalid(
            "hydrostatic table",
            format!("needs at least 2 heave, 4 heel and 2 trim nodes, got {nz}, {nheel}, {ntrim}"),
        ));
    }
    Ok(())
}

impl HydrostaticTable {
    /// `hermite` in C order with shape `(2, 2, 2, nz, nheel, ntrim, 3)`; heel nodes are
    /// `-pi + j 2 pi / nheel`. `cog_to_reference`: reference point minus ship COG.
    /// `potential_hermite`, optional, C order `(2, 2, 2, nz, nheel, ntrim)`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        z0: f64,
        dz: f64,
        nz: usize,
        nheel: usize,
        trim0: f64,
        dtrim: f64,
        ntrim: usize,
        hermite: &[f64],
        potential_hermite: Option<&[f64]>,
        cog_to_reference: Vector3<f64>,
    ) -> Result<Self> {
        check_node_counts(nz, nheel, ntrim)?;
        for (name, v) in [("heave step", dz), ("trim step", dtrim)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid("hydrostatic table", format!("{name} must be positive, got {v}")));
            }
        }
        if !z0.is_finite() || !trim0.is_finite() || cog_to_reference.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid("hydrostatic table", "has a non-finite origin or reference point"));
        }
        let n = nz.checked_mul(nheel).and_then(|v| v.checked_mul(ntrim)).filter(|v| v.checked_mul(24).is_some());
        let Some(n) = n else {
            return Err(Error::invalid("hydrostatic table", format!("grid {nz} x {nheel} x {ntrim} is too large")));
        };
        if hermite.len() != 8 * n * 3 {
            return Err(Error::invalid(
                "hydrostatic table",
                format!("data has {} values, the grid needs 8 x {n} x 3", hermite.len()),
            ));
        }
        if let Some(bad) = hermite.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid("hydrostatic table", format!("data value {bad} is not finite")));
        }
        // the output in order, read from eight streams and written once, straight into the
        // shared allocation (a mapped range is `TrustedLen`: one allocation, no copy from a
        // Vec): the demo table's 2.1 M values in about half the time of a pass per pqr and a
        // copy
        let node_major = |data: &[f64], nc: usize| -> Arc<[f64]> {
            let stride = n * nc;
            (0..8 * stride).map(|k| data[(k % 8) * stride + k / 8]).collect()
        };
        let nodes = node_major(hermite, 3);
        let potential = match potential_hermite {
            None => None,
            Some(u) if u.len() == 8 * n && u.iter().all(|v| v.is_finite()) => Some(node_major(u, 1)),
            Some(_) => {
                return Err(Error::invalid("hydrostatic table potential", format!("must have 8 x {n} finite values")))
            }
        };
        let data = TableGrid { z0, dz, nz, nheel, dheel: 2.0 * PI / nheel as f64, trim0, dtrim, ntrim };
        Ok(HydrostaticTable { grid: data, nodes, potential, cog_to_reference, simd: Simd::detect() })
    }

    /// The same table (shared data) on a ship whose COG is `cog_to_reference` from the
    /// reference point's opposite: reference point minus ship COG, ship axes [m].
    pub fn placed(&self, cog_to_reference: Vector3<f64>) -> Result<Self> {
        if cog_to_reference.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid("hydrostatic table", "has a non-finite reference point"));
        }
        Ok(HydrostaticTable {
            grid: self.grid,
            nodes: self.nodes.clone(),
            potential: self.potential.clone(),
            cog_to_reference,
            simd: self.simd,
        })
    }

    /// Runs the lookup with at most these instructions (default: the widest the CPU
    /// has). The numbers are the same to the bit whichever; tests check it.
    pub fn with_simd(mut self, at_most: Simd) -> Self {
        self.simd = if at_most == Simd::Portable { Simd::Portable } else { Simd::detect() };
        self
    }

    /// The heave nodes' range `(first, last)` of the reference point [m].
    pub fn heave_range(&self) -> (f64, f64) {
        (self.z0, self.z0 + (self.nz - 1) as f64 * self.dz)
    }

    /// The heave of the reference point [m] at which the table's buoyancy carries
    /// `weight` [N] at this heel and trim: bracketed over the table's heave range and
    /// searched by Newton-bisection with the spline's slope
    /// ([`crate::roots::level_search`]). An error names the weight the range cannot carry.
    pub fn level_heave(&self, weight: f64, heel: f64, trim: f64) -> Result<f64> {
        if !(weight.is_finite() && weight > 0.0) {
            return Err(Error::invalid("weight", format!("must be positive and finite, got {weight} N")));
        }
        let (lo, hi) = self.heave_range();
        let range = |reason: String| Error::TableRange { time: None, reason };
        let buoyancy = |z: f64| self.evaluate(z, heel, trim).map(|w| w[0]).map_err(range);
        let (b_lo, b_hi) = (buoyancy(lo)?, buoyancy(hi)?);
        if b_lo < weight || b_hi > weight {
            return Err(range(format!(
                "a weight of {weight:.6e} N does not float within the table's heave range [{lo}, {hi}] m at heel \
                 {heel:.6} rad, trim {trim:.6} rad (buoyancy {b_lo:.6e} N deepest, {b_hi:.6e} N highest)"
            )));
        }
        // Newton-bisection with the spline's own slope
        let mut f = |_: &[usize], z: &[f64]| -> Result<(Vec<f64>, Vec<f64>)> {
            let (w, g) = self.evaluate_with_gradient(z[0], heel, trim).map_err(range)?;
            Ok((vec![(w[0] - weight) / weight], vec![g[0][0] / weight]))
        };
        Ok(crate::roots::level_search(&mut f, vec![lo], vec![hi], None, 1e-15, "the table's level heave")?[0])
    }

    /// The trim nodes' range `(first, last)` [rad].
    pub fn trim_range(&self) -> (f64, f64) {
        (self.trim0, self.trim0 + (self.ntrim - 1) as f64 * self.dtrim)
    }

    /// `(fz, mx, my)` about the reference point, yaw-aligned frame; `Err(reason)` out of range.
    pub fn evaluate(&self, z: f64, heel: f64, trim: f64) -> std::result::Result<[f64; 3], String> {
        let mut out = [0.0; 3];
        self.interpolate::<3, false>(&self.nodes, z, heel, trim, &mut out, &mut [[0.0; 3]; 3])?;
        Ok(out)
    }

    /// `(fz, mx, my)` and their derivatives `d/d(z, heel, trim)` (`grad[c][v]`).
    pub fn evaluate_with_gradient(&self, z: f64, heel: f64, trim: f64) -> std::result::Result<Valued<3>, String> {
        let (mut out, mut grad) = ([0.0; 3], [[0.0; 3]; 3]);
        self.interpolate::<3, true>(&self.nodes, z, heel, trim, &mut out, &mut grad)?;
        Ok((out, grad))
    }

    /// The hydrostatic potential U [J], if the table has it.
    pub fn potential(&self, z: f64, heel: f64, trim: f64) -> Option<std::result::Result<f64, String>> {
        self.potential.as_ref().map(|u| {
            let mut out = [0.0; 1];
            self.interpolate::<1, false>(u, z, heel, trim, &mut out, &mut [[0.0; 3]; 1]).map(|_| out[0])
        })
    }

    /// The potential and its derivatives `d/d(z, heel, trim)`, if the table has it.
    pub fn potential_with_gradient(
        &self,
        z: f64,
        heel: f64,
        trim: f64,
    ) -> Option<std::result::Result<Valued<1>, String>> {
        self.potential.as_ref().map(|u| {
            let (mut out, mut grad) = ([0.0; 1], [[0.0; 3]; 1]);
            self.interpolate::<1, true>(u, z, heel, trim, &mut out, &mut grad).map(|_| (out, grad))
        })
    }

    /// Tricubic Hermite interpolation of `NC` components; with `GRAD`, also their
    /// derivatives into `grad` (a compile-time switch: the time loop's lookup has no
    /// gradient branch). Heave and trim may lie up to 1e-9 of a step beyond the end nodes
    /// (the rounding of a grid's last node); further out is an error.
    #[allow(clippy::too_many_arguments)]
    fn interpolate<const NC: usize, const GRAD: bool>(
        &self,
        nodes: &[f64],
        z: f64,
        heel: f64,
        trim: f64,
        out: &mut [f64; NC],
        grad: &mut [[f64; 3]; NC],
    ) -> std::result::Result<(), String> {
        let z_top = self.heave_range().1;
        let slack_z = 1e-9 * self.dz;
        if !(z >= self.z0 - slack_z && z <= z_top + slack_z) {
            return Err(format!(
                "heave z = {z:.6} m of the reference point is outside the table range [{:.6}, {z_top:.6}] m",
                self.z0
            ));
        }
        let trim_top = self.trim_range().1;
        let slack_t = 1e-9 * self.dtrim;
        if !(trim >= self.trim0 - slack_t && trim <= trim_top + slack_t) {
            return Err(format!(
                "trim = {trim:.6} rad ({:.3} deg) is outside the table range [{:.6}, {trim_top:.6}] rad",
                trim.to_degrees(),
                self.trim0
            ));
        }
        if !heel.is_finite() {
            return Err("heel is not finite".into());
        }
        #[cfg(target_arch = "x86_64")]
        if self.simd == Simd::Avx2Fma {
            // SAFETY: `Simd::detect` found these features on this CPU.
            unsafe {
                if GRAD {
                    hermite_sum_wide::<NC, GRAD>(&self.grid, nodes, [z, heel, trim], out, grad)
                } else {
                    hermite_sum_avx2::<NC>(&self.grid, nodes, [z, heel, trim], out)
                }
            };
            return Ok(());
        }
        hermite_sum::<NC, GRAD>(&self.grid, nodes, [z, heel, trim], out, grad);
        Ok(())
    }

    fn pose(&self, kin: &ShipKinematics) -> (f64, f64, f64, nalgebra::Matrix3<f64>, Vector3<f64>) {
        // Attitude without yaw: yaw-aligned frame H to ship axes.
        let (heel, trim, r_hs) = heel_trim_attitude(&kin.rotation);
        let arm = r_hs * self.cog_to_reference; // COG -> reference point, H axes
        (kin.position.z + arm.z, heel, trim, r_hs, arm)
    }
}

/// The cell of a pose: the lowest corner node (i, j, k) and the position in it.
#[derive(Debug, Clone, Copy)]
struct Cell {
    i: usize,
    j: usize,
    k: usize,
}

impl Cell {
    /// Truncation is the floor of these non-negative finite values; a heel in [-pi, pi)
    /// (atan2's range, but pi) needs no reduction.
    #[inline(always)]
    fn of(g: &TableGrid, [z, heel, trim]: [f64; 3]) -> (Cell, [f64; 3]) {
        let fz = ((z - g.z0) / g.dz).max(0.0);
        let i = (fz as usize).min(g.nz - 2);
        let u = heel + PI;
        let u = if (0.0..2.0 * PI).contains(&u) { u } else { u.rem_euclid(2.0 * PI) };
        let fh = u / g.dheel;
        let j = (fh as usize).min(g.nheel - 1);
        let ft = ((trim - g.trim0) / g.dtrim).max(0.0);
        let k = (ft as usize).min(g.ntrim - 2);
        (Cell { i, j, k }, [fz - i as f64, fh - j as f64, ft - k as f64])
    }

    /// The index of corner node (i + a, j + b (periodic), k + e).
    #[inline(always)]
    fn node(&self, g: &TableGrid, a: usize, b: usize, e: usize) -> usize {
        let jj = if self.j + b == g.nheel { 0 } else { self.j + b };
        ((self.i + a) * g.nheel + jj) * g.ntrim + self.k + e
    }
}

/// The sum of a component's eight lanes, in a fixed order.
#[inline(always)]
fn lanes(v: &[f64; 8]) -> f64 {
    ((v[0] + v[4]) + (v[2] + v[6])) + ((v[1] + v[5]) + (v[3] + v[7]))
}

/// The tricubic Hermite sum of [`HydrostaticTable::interpolate`] at `(z, heel, trim)`
/// (checked to lie in the table). Plain products and sums in a fixed order, so the
/// numbers are the same whichever instructions run it.
#[inline(always)]
fn hermite_sum<const NC: usize, const GRAD: bool>(
    g: &TableGrid,
    nodes: &[f64],
    [z, heel, trim]: [f64; 3],
    out: &mut [f64; NC],
    grad: &mut [[f64; 3]; NC],
) {
    let (cell, [tz, th, tt]) = Cell::of(g, [z, heel, trim]);
    let bz = hermite_basis(tz, g.dz);
    let bh = hermite_basis(th, g.dheel);
    let bt = hermite_basis(tt, g.dtrim);
    let (dbz, dbh, dbt) = if GRAD {
        (hermite_slope(tz, g.dz), hermite_slope(th, g.dheel), hermite_slope(tt, g.dtrim))
    } else {
        ([[0.0; 2]; 2], [[0.0; 2]; 2], [[0.0; 2]; 2])
    };
    // per component eight lanes (a node's derivatives pqr), summed over the eight
    // corner nodes, then across the lanes in a fixed order
    let mut acc = [[0.0f64; 8]; NC];
    let mut gacc = [[[0.0f64; 8]; NC]; 3];
    let outer = |x: &[f64; 2], y: &[f64; 2], s: &[f64; 2]| -> [f64; 8] {
        std::array::from_fn(|l| x[l >> 2] * y[(l >> 1) & 1] * s[l & 1])
    };
    for a in 0..2 {
        for b in 0..2 {
            for e in 0..2 {
                let base = cell.node(g, a, b, e) * 8 * NC;
                let node = &nodes[base..base + 8 * NC];
                let w = outer(&bz[a], &bh[b], &bt[e]);
                for (acc_c, v) in acc.iter_mut().zip(node.chunks_exact(8)) {
                    for l in 0..8 {
                        acc_c[l] += w[l] * v[l];
                    }
                }
                if GRAD {
                    let wd = [
                        outer(&dbz[a], &bh[b], &bt[e]),
                        outer(&bz[a], &dbh[b], &bt[e]),
                        outer(&bz[a], &bh[b], &dbt[e]),
                    ];
                    for (gacc_d, wd) in gacc.iter_mut().zip(&wd) {
                        for (acc_c, v) in gacc_d.iter_mut().zip(node.chunks_exact(8)) {
                            for l in 0..8 {
                                acc_c[l] += wd[l] * v[l];
                            }
                        }
                    }
                }
            }
        }
    }
    for c in 0..NC {
        out[c] = lanes(&acc[c]);
        if GRAD {
            for d in 0..3 {
                grad[c][d] = lanes(&gacc[d][c]);
            }
        }
    }
}

/// [`hermite_sum`] without the gradient, in AVX2 registers: the same products and sums
/// in the same order, so the same bits; a component's eight lanes are two vectors.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn hermite_sum_avx2<const NC: usize>(g: &TableGrid, nodes: &[f64], pose: [f64; 3], out: &mut [f64; NC]) {
    use std::arch::x86_64::*;
    let (cell, [tz, th, tt]) = Cell::of(g, pose);
    let (bz, bh, bt) = (hermite_basis(tz, g.dz), hermite_basis(th, g.dheel), hermite_basis(tt, g.dtrim));
    let (mut lo, mut hi) = ([_mm256_setzero_pd(); NC], [_mm256_setzero_pd(); NC]);
    for a in 0..2 {
        for b in 0..2 {
            // the lanes pqr = p * 4 + q * 2 + r: p = 0 in lo, 1 in hi, q = l >> 1, r = l & 1
            let (x, y) = (&bz[a], &bh[b]);
            let xy_lo = _mm256_setr_pd(x[0] * y[0], x[0] * y[0], x[0] * y[1], x[0] * y[1]);
            let xy_hi = _mm256_setr_pd(x[1] * y[0], x[1] * y[0], x[1] * y[1], x[1] * y[1]);
            for e in 0..2 {
                let s = _mm256_setr_pd(bt[e][0], bt[e][1], bt[e][0], bt[e][1]);
                let (w_lo, w_hi) = (_mm256_mul_pd(xy_lo, s), _mm256_mul_pd(xy_hi, s));
                let base = cell.node(g, a, b, e) * 8 * NC;
                let node = &nodes[base..base + 8 * NC];
                for c in 0..NC {
                    let v = &node[8 * c..8 * c + 8];
                    lo[c] = _mm256_add_pd(lo[c], _mm256_mul_pd(w_lo, _mm256_loadu_pd(v.as_ptr())));
                    hi[c] = _mm256_add_pd(hi[c], _mm256_mul_pd(w_hi, _mm256_loadu_pd(v[4..].as_ptr())));
                }
            }
        }
    }
    for c in 0..NC {
        let mut v = [0.0f64; 8];
        _mm256_storeu_pd(v.as_mut_ptr(), lo[c]);
        _mm256_storeu_pd(v[4..].as_mut_ptr(), hi[c]);
        out[c] = lanes(&v);
    }
}

/// [`hermite_sum`] compiled for AVX2 (four lanes instead of two; same numbers).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn hermite_sum_wide<const NC: usize, const GRAD: bool>(
    g: &TableGrid,
    nodes: &[f64],
    pose: [f64; 3],
    out: &mut [f64; NC],
    grad: &mut [[f64; 3]; NC],
) {
    hermite_sum::<NC, GRAD>(g, nodes, pose, out, grad)
}

impl ShipForce for HydrostaticTable {
    fn name(&self) -> &str {
        "hydrostatic table"
    }

    fn wrench(&self, kin: &ShipKinematics, _s: &[f64], _r: &mut [f64]) -> Result<Wrench> {
        let (z_ref, heel, trim, r_hs, arm) = self.pose(kin);
        let w =
            self.evaluate(z_ref, heel, trim).map_err(|reason| Error::TableRange { time: Some(kin.time), reason })?;
        let force = Vector3::new(0.0, 0.0, w[0]);
        let moment_h = Vector3::new(w[1], w[2], 0.0) + arm.cross(&force);
        // Vertical force is the same in H and E; the moment goes to ship axes.
        Ok(Wrench { force, moment: r_hs.transpose() * moment_h })
    }

    fn level_heave_range(&self) -> Option<(f64, f64)> {
        let (a, b) = self.heave_range();
        Some((a - self.cog_to_reference.z, b - self.cog_to_reference.z))
    }

    /// The tabulated potential (consistent with the wrench to the interpolation error);
    /// None out of range or without a tabulated potential.
    fn potential_energy(&self, kin: &ShipKinematics) -> Option<f64> {
        let (z_ref, heel, trim, _, _) = self.pose(kin);
        self.potential(z_ref, heel, trim).and_then(|r| r.ok())
    }

    fn energy_role(&self) -> crate::forces::EnergyRole {
        match self.potential {
            Some(_) => crate::forces::EnergyRole::Potential,
            None => crate::forces::EnergyRole::Unknown(
                "the hydrostatic table has no tabulated potential (HydrostaticTable.from_hull tabulates it)".into(),
            ),
        }
    }
}
