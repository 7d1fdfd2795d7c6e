//! The one damped Newton method of the package, on `N` unknowns and `N` equations, a
//! subset `free` of them solved with the others held. Used for floating equilibria
//! (`N = 3`: unknowns heave, heel, trim; equations vertical force, heel moment, trim
//! moment) and for the load's rest on two elastic ropes (`N = 6`: its displacement and
//! rotation vector; its force and moment balance). Batched: many start poses at once,
//! with the residual and its Jacobian evaluated for all active poses in one call
//! (Python's point-load equilibria of a hull or a table pass a callback; the lift's
//! static start and the elastic hang pass closures with finite differences).
//!
//! Each iteration: the Newton step on the free unknowns, scaled as a whole so that no
//! component exceeds its `max_step`; then backtracking, halving the step of every pose
//! whose max-norm residual did not drop, at most `halvings` times. After that a pose
//! takes its last trial either way (`accept_worse`, the equilibria of a hull), or stops
//! there unconverged (the static start, which then continues in heel). Convergence: the
//! max-norm of the (scaled) residual of the free equations below `tol`.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// A pose (heave, heel, trim) and a residual (three equations) of a floating equilibrium.
pub type Triple = [f64; 3];
/// A Jacobian, `jac[equation][unknown]`.
pub type Jac<const N: usize = 3> = [[f64; N]; N];
/// A residual at one point for [`central_jacobian`]; `None` where it cannot be evaluated.
pub type Probe<'a, const N: usize> = dyn FnMut(&[f64; N]) -> Result<Option<[f64; N]>> + 'a;
/// Residuals and Jacobians of a batch of poses.
pub type Evaluated<const N: usize = 3> = (Vec<[f64; N]>, Vec<Jac<N>>);

#[derive(Debug, Clone, Copy)]
pub struct Settings<const N: usize = 3> {
    pub tol: f64,
    pub max_iter: usize,
    /// The largest step of each unknown (infinite: unbounded).
    pub max_step: [f64; N],
    pub halvings: usize,
    pub accept_worse: bool,
    /// A pose that stops for want of descent counts as converged if its residual is
    /// below this (it reached round-off).
    pub stall_tol: f64,
}

#[derive(Debug, Clone)]
pub struct Solution<const N: usize = 3> {
    pub x: Vec<[f64; N]>,
    pub residual: Vec<[f64; N]>,
    pub iterations: Vec<usize>,
    /// Whether each pose reached `tol`.
    pub converged: Vec<bool>,
}

/// Max-norm of the free equations; a NaN is infinitely bad (never converged).
fn norm<const N: usize>(r: &[f64; N], free: &[usize]) -> f64 {
    free.iter().map(|&i| if r[i].is_nan() { f64::INFINITY } else { r[i].abs() }).fold(0.0, f64::max)
}

/// The Newton step on the free unknowns: LU, or the least-squares step (SVD) where the
/// free Jacobian is singular.
fn step<const N: usize>(r: &[f64; N], jac: &Jac<N>, free: &[usize]) -> Option<[f64; N]> {
    let n = free.len();
    if free.iter().any(|&a| !r[a].is_finite() || free.iter().any(|&b| !jac[a][b].is_finite())) {
        return None;
    }
    let j = DMatrix::from_fn(n, n, |a, b| jac[free[a]][free[b]]);
    let rhs = DVector::from_iterator(n, free.iter().map(|&i| -r[i]));
    let d = j.clone().lu().solve(&rhs).or_else(|| j.svd(true, true).solve(&rhs, 1e-15).ok())?;
    let mut out = [0.0; N];
    for (a, &i) in free.iter().enumerate() {
        out[i] = d[a];
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// The Jacobian `jac[equation][unknown]` of `f` at `x` by central differences in the
/// unknowns `columns`, steps `h`: column c is `(f(x + h_c e_c) - f(x - h_c e_c)) / (2 h_c)`.
/// The other columns are NaN, and so is a column where `f` cannot evaluate a probe
/// (`Ok(None)`): no Newton step from there. An error of `f` ends it. The Jacobian of the
/// lift's static start and of the load's rest on elastic ropes.
pub fn central_jacobian<const N: usize>(
    f: &mut Probe<N>,
    x: &[f64; N],
    h: &[f64; N],
    columns: &[usize],
) -> Result<Jac<N>> {
    let mut jac = [[f64::NAN; N]; N];
    for &c in columns {
        // x -+ h_c e_c component by component, as a vector sum with a zero elsewhere
        let shifted = |sign: f64| -> [f64; N] {
            std::array::from_fn(|i| {
                if sign > 0.0 {
                    x[i] + if i == c { h[c] } else { 0.0 }
                } else {
                    x[i] - if i == c { h[c] } else { 0.0 }
                }
            })
        };
        if let (Some(rp), Some(rm)) = (f(&shifted(1.0))?, f(&shifted(-1.0))?) {
            for i in 0..N {
                jac[i][c] = (rp[i] - rm[i]) / (2.0 * h[c]);
            }
        }
    }
    Ok(jac)
}

/// Solves from each start of `x0`; `residual(poses)` returns the residuals and Jacobians
/// of the poses it is given (a subset, in order).
///
/// ```
/// use lol_core::newton::{solve, Evaluated, Settings, Triple};
/// // r = (x - 1, y^2 - 4, z + y): a root at (1, 2, -2) from (0, 1, 0)
/// let mut residual = |poses: &[Triple]| -> lol_core::Result<Evaluated> {
///     Ok(poses
///         .iter()
///         .map(|&[x, y, z]| ([x - 1.0, y * y - 4.0, z + y], [[1.0, 0.0, 0.0], [0.0, 2.0 * y, 0.0], [0.0, 1.0, 1.0]]))
///         .unzip())
/// };
/// let settings =
///     Settings { tol: 1e-14, max_iter: 50, max_step: [1.0; 3], halvings: 7, accept_worse: false, stall_tol: 1e-14 };
/// let sol = solve(&mut residual, &[[0.0, 1.0, 0.0]], &[0, 1, 2], &settings)?;
/// assert!(sol.converged[0]);
/// assert!((sol.x[0][1] - 2.0).abs() < 1e-14 && (sol.x[0][2] + 2.0).abs() < 1e-14);
/// # Ok::<(), lol_core::Error>(())
/// ```
pub fn solve<const N: usize>(
    residual: &mut dyn FnMut(&[[f64; N]]) -> Result<Evaluated<N>>,
    x0: &[[f64; N]],
    free: &[usize],
    s: &Settings<N>,
) -> Result<Solution<N>> {
    if free.is_empty() || free.iter().any(|&i| i >= N) || (1..free.len()).any(|k| free[..k].contains(&free[k])) {
        let names = if N == 3 { " (0 heave, 1 heel, 2 trim)".to_string() } else { format!(" 0..{}", N - 1) };
        return Err(Error::invalid("free", format!("must name some of the unknowns{names}, once each")));
    }
    if s.max_step.iter().any(|&m| m.is_nan() || m <= 0.0) || !(s.tol >= 0.0 && s.tol.is_finite()) {
        return Err(Error::invalid("newton settings", "need positive step bounds and a finite tolerance >= 0"));
    }
    let n = x0.len();
    let mut x = x0.to_vec();
    let (mut r, mut jac) = residual(&x)?;
    if r.len() != n || jac.len() != n {
        return Err(Error::invalid("residual", format!("gave {} residuals for {n} poses", r.len())));
    }
    let mut iterations = vec![0; n];
    let mut stopped = vec![false; n];
    for _ in 0..s.max_iter {
        let active: Vec<usize> = (0..n).filter(|&k| !stopped[k] && norm(&r[k], free) > s.tol).collect();
        if active.is_empty() {
            break;
        }
        let mut dx = Vec::with_capacity(active.len());
        for &k in &active {
            let d = step(&r[k], &jac[k], free).unwrap_or([0.0; N]);
            let scale = (0..N).filter(|&c| d[c] != 0.0).map(|c| s.max_step[c] / d[c].abs()).fold(1.0_f64, f64::min);
            dx.push(d.map(|v| v * scale));
        }
        let old: Vec<f64> = active.iter().map(|&k| norm(&r[k], free)).collect();
        let mut alpha = vec![1.0; active.len()];
        let trial_of = |alpha: &[f64]| -> Vec<[f64; N]> {
            active.iter().zip(&dx).zip(alpha).map(|((&k, d), &a)| std::array::from_fn(|c| x[k][c] + a * d[c])).collect()
        };
        let mut trial = trial_of(&alpha);
        let (mut rt, mut jt) = residual(&trial)?;
        let mut better: Vec<bool> = rt.iter().zip(&old).map(|(r, &o)| norm(r, free) < o).collect();
        for _ in 0..s.halvings {
            if better.iter().all(|&b| b) {
                break;
            }
            for (a, &b) in alpha.iter_mut().zip(&better) {
                if !b {
                    *a *= 0.5;
                }
            }
            trial = trial_of(&alpha);
            (rt, jt) = residual(&trial)?;
            better = rt.iter().zip(&old).map(|(r, &o)| norm(r, free) < o).collect();
        }
        for (m, &k) in active.iter().enumerate() {
            if better[m] || s.accept_worse {
                x[k] = trial[m];
                r[k] = rt[m];
                jac[k] = jt[m];
                iterations[k] += 1;
            } else {
                stopped[k] = true; // no descent left: converged to round-off, or stuck
            }
        }
    }
    let converged = r
        .iter()
        .zip(&stopped)
        .map(|(rk, &st)| norm(rk, free) <= if st { s.stall_tol.max(s.tol) } else { s.tol })
        .collect();
    Ok(Solution { x, residual: r, iterations, converged })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// r_i = sum_j A_ij (x_j - x*_j) + (x_i - x*_i)^3: the root x* is known.
    fn cubic(poses: &[Triple]) -> Result<Evaluated> {
        let a = [[3.0, 1.0, 0.0], [1.0, 2.0, 0.5], [0.0, 0.5, 4.0]];
        let root = [0.3, -0.2, 0.1];
        let mut rs = Vec::new();
        let mut js = Vec::new();
        for x in poses {
            let d = [x[0] - root[0], x[1] - root[1], x[2] - root[2]];
            let mut r = [0.0; 3];
            let mut j = a;
            for i in 0..3 {
                r[i] = (0..3).map(|k| a[i][k] * d[k]).sum::<f64>() + d[i].powi(3);
                j[i][i] += 3.0 * d[i] * d[i];
            }
            rs.push(r);
            js.push(j);
        }
        Ok((rs, js))
    }

    #[test]
    fn finds_the_known_root_from_many_starts_with_bounded_steps() {
        let s = Settings {
            tol: 1e-14,
            max_iter: 60,
            max_step: [0.1, 0.1, 0.1],
            halvings: 7,
            accept_worse: true,
            stall_tol: 0.0,
        };
        let starts = [[2.0, 2.0, -2.0], [0.0, 0.0, 0.0], [-1.0, 3.0, 1.0]];
        let sol = solve(&mut cubic, &starts, &[0, 1, 2], &s).unwrap();
        for (x, ok) in sol.x.iter().zip(&sol.converged) {
            assert!(ok);
            for (v, r) in x.iter().zip([0.3, -0.2, 0.1]) {
                assert!((v - r).abs() < 1e-13, "{x:?}");
            }
        }
        // steps of at most 0.1: from 2.0 to 0.3 takes at least 17 iterations
        assert!(sol.iterations[0] >= 17, "{:?}", sol.iterations);
    }

    #[test]
    fn holds_the_unknowns_that_are_not_free() {
        let s =
            Settings { tol: 1e-14, max_iter: 60, max_step: [1.0; 3], halvings: 7, accept_worse: true, stall_tol: 0.0 };
        let sol = solve(&mut cubic, &[[0.0, 0.5, 0.0]], &[0, 2], &s).unwrap();
        assert_eq!(sol.x[0][1], 0.5);
        assert!(sol.converged[0]);
        assert!(sol.residual[0][0].abs() < 1e-14 && sol.residual[0][2].abs() < 1e-14);
        assert!(sol.residual[0][1].abs() > 0.1, "the held equation is not solved");
    }

    #[test]
    fn stops_at_its_bound_and_says_so() {
        let s =
            Settings { tol: 1e-14, max_iter: 2, max_step: [0.01; 3], halvings: 7, accept_worse: true, stall_tol: 0.0 };
        let sol = solve(&mut cubic, &[[2.0, 2.0, 2.0]], &[0, 1, 2], &s).unwrap();
        assert_eq!(sol.iterations[0], 2);
        assert!(!sol.converged[0]);
    }

    /// Six unknowns (the elastic hang's size): r = A (x - x*) + (x - x*)^3 componentwise.
    #[test]
    fn solves_six_unknowns_to_the_known_root() {
        let root = [0.3, -0.2, 0.1, 1.0, -0.5, 0.05];
        let mut eval = |poses: &[[f64; 6]]| -> Result<Evaluated<6>> {
            Ok(poses
                .iter()
                .map(|x| {
                    let d: [f64; 6] = std::array::from_fn(|i| x[i] - root[i]);
                    let a = |i: usize, k: usize| if i == k { 4.0 } else { 0.5 / (1.0 + (i + k) as f64) };
                    let r = std::array::from_fn(|i| (0..6).map(|k| a(i, k) * d[k]).sum::<f64>() + d[i].powi(3));
                    let j = std::array::from_fn(|i| {
                        std::array::from_fn(|k| a(i, k) + if i == k { 3.0 * d[i] * d[i] } else { 0.0 })
                    });
                    (r, j)
                })
                .unzip())
        };
        let s = Settings {
            tol: 1e-14,
            max_iter: 60,
            max_step: [f64::INFINITY; 6],
            halvings: 29,
            accept_worse: false,
            stall_tol: 1e-12,
        };
        let sol = solve(&mut eval, &[[2.0, -2.0, 1.0, 0.0, 0.0, 0.0]], &[0, 1, 2, 3, 4, 5], &s).unwrap();
        assert!(sol.converged[0]);
        for (v, r) in sol.x[0].iter().zip(root) {
            assert!((v - r).abs() < 1e-12, "{:?}", sol.x[0]);
        }
        assert!(solve(&mut eval, &[[0.0; 6]], &[6], &s).is_err(), "an unknown outside 0..5 is refused");
    }

    /// Central differences of the cubic's residual against its analytic Jacobian (second
    /// order in the step); the columns not asked for, and one whose probe cannot be
    /// evaluated (beyond heave 0.9 here), are NaN.
    #[test]
    fn the_central_jacobian_is_the_analytic_one_to_second_order() {
        let x = [0.9, -0.4, 0.35];
        let (_, analytic) = cubic(&[x]).unwrap();
        let mut f = |p: &Triple| Ok(Some(cubic(&[*p])?.0[0]));
        let h = [1e-5; 3];
        let jac = central_jacobian(&mut f, &x, &h, &[0, 2]).unwrap();
        for i in 0..3 {
            for c in [0, 2] {
                let want = analytic[0][i][c];
                assert!((jac[i][c] - want).abs() < 1e-9, "[{i}][{c}] {} vs {want}", jac[i][c]);
            }
            assert!(jac[i][1].is_nan());
        }
        let mut outside = |p: &Triple| Ok((p[0] <= 0.9).then(|| cubic(&[*p]).unwrap().0[0]));
        let jac = central_jacobian(&mut outside, &x, &h, &[0, 1]).unwrap();
        assert!(jac.iter().all(|row| row[0].is_nan() && row[1].is_finite()));
    }
}
