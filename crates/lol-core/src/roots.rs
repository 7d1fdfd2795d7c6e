//! The one level-floating search of the package: a batched, safeguarded
//! Newton-bisection for the root of a decreasing function in each of many brackets
//! ([`level_search`]), and its pure bisection ([`bisect_decreasing`]).

use crate::error::{Error, Result};

/// The root of `f`, positive at `lo` and negative at `hi` (checked by the caller), by
/// bisection to 1e-9 (1 + |z|) m, bounded by [`LEVEL_ITERATIONS`]: [`level_search`]
/// without slopes (the lift's static start).
pub fn bisect_decreasing(mut f: impl FnMut(f64) -> Result<f64>, lo: f64, hi: f64, solve: &str) -> Result<f64> {
    let mut batch = |_: &[usize], z: &[f64]| -> Result<(Vec<f64>, Vec<f64>)> {
        let values = z.iter().map(|&z| f(z)).collect::<Result<Vec<f64>>>()?;
        Ok((values, vec![f64::NAN; z.len()]))
    };
    Ok(level_search(&mut batch, vec![lo], vec![hi], None, 0.0, solve)?[0])
}

/// A function of many brackets: `f(brackets, zs) -> (values, slopes)` (a NaN slope: none).
pub type BatchFunction<'a> = dyn FnMut(&[usize], &[f64]) -> Result<(Vec<f64>, Vec<f64>)> + 'a;

/// The one level-floating search of the package: for each bracket, the root of a
/// function decreasing in z (buoyancy minus weight), positive at `lo` and negative at
/// `hi` (checked by the caller), by safeguarded Newton-bisection: a Newton step where the
/// slope is known, negative and the step stays inside the bracket, else the midpoint.
/// A bracket is done when `|f| <= tol_f` or it is narrower than 1e-9 (1 + |z|) m;
/// bounded by [`LEVEL_ITERATIONS`]. `f(brackets, zs)` evaluates the open brackets (their
/// indices). Serves the lift's static start, a table's level heave and, through the
/// binding, the exact hull's sinkage in Python.
///
/// ```
/// use lol_core::roots::level_search;
/// // buoyancy minus weight of a wall-sided hull: 2e8 N at z = 0, 3.3e7 N/m less a metre
/// let mut f = |_: &[usize], z: &[f64]| {
///     Ok((z.iter().map(|z| 2e8 - 3.3e7 * z).collect(), vec![-3.3e7; z.len()]))
/// };
/// let z = level_search(&mut f, vec![0.0, 5.0], vec![10.0, 7.0], None, 1e-6, "an example")?;
/// assert!((z[0] - 2e8 / 3.3e7).abs() < 1e-12 && (z[1] - 2e8 / 3.3e7).abs() < 1e-12);
/// # Ok::<(), lol_core::Error>(())
/// ```
pub fn level_search(
    f: &mut BatchFunction,
    mut lo: Vec<f64>,
    mut hi: Vec<f64>,
    guess: Option<Vec<f64>>,
    tol_f: f64,
    solve: &str,
) -> Result<Vec<f64>> {
    let n = lo.len();
    if hi.len() != n || guess.as_ref().is_some_and(|g| g.len() != n) {
        return Err(Error::invalid("brackets", format!("{n} lower ends, {} upper ends", hi.len())));
    }
    if let Some(k) = (0..n).find(|&k| !(lo[k].is_finite() && hi[k].is_finite() && lo[k] <= hi[k])) {
        return Err(Error::invalid("brackets", format!("bracket {k} [{}, {}] is not a finite interval", lo[k], hi[k])));
    }
    let mut z: Vec<f64> = match guess {
        Some(g) => g.iter().enumerate().map(|(k, &v)| v.clamp(lo[k], hi[k])).collect(),
        None => lo.iter().zip(&hi).map(|(a, b)| 0.5 * (a + b)).collect(),
    };
    let mut done = vec![false; n];
    for _ in 0..LEVEL_ITERATIONS {
        let todo: Vec<usize> = (0..n).filter(|&k| !done[k]).collect();
        if todo.is_empty() {
            return Ok(z);
        }
        let at: Vec<f64> = todo.iter().map(|&k| z[k]).collect();
        let (values, slopes) = f(&todo, &at)?;
        if values.len() != todo.len() || slopes.len() != todo.len() {
            return Err(Error::invalid(
                "level search",
                format!("gave {} values for {} points", values.len(), todo.len()),
            ));
        }
        for (m, &k) in todo.iter().enumerate() {
            let (v, slope) = (values[m], slopes[m]);
            if v > 0.0 {
                lo[k] = z[k];
            } else {
                hi[k] = z[k];
            }
            if v.abs() <= tol_f || hi[k] - lo[k] <= 1e-9 * (1.0 + lo[k].abs()) {
                done[k] = true;
                if v.abs() > tol_f {
                    z[k] = 0.5 * (lo[k] + hi[k]);
                }
                continue;
            }
            let newton = z[k] - v / slope;
            z[k] = if slope < 0.0 && newton > lo[k] && newton < hi[k] { newton } else { 0.5 * (lo[k] + hi[k]) };
        }
    }
    let open = done.iter().filter(|d| !**d).count();
    Err(Error::NotConverged {
        solve: solve.into(),
        iterations: LEVEL_ITERATIONS,
        detail: format!("{open} bracket(s) still open"),
    })
}

/// The bound of the level-heave bisection (it halves a bracket of a table's range).
pub const LEVEL_ITERATIONS: usize = 200;

#[cfg(test)]
mod tests {
    use super::*;

    /// f(z) = 8 - (z + 3)^3 / 2 falls through zero at z = -3 + 16^(1/3).
    fn f(_: &[usize], z: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
        Ok((
            z.iter().map(|z| 8.0 - (z + 3.0).powi(3) / 2.0).collect(),
            z.iter().map(|z| -1.5 * (z + 3.0).powi(2)).collect(),
        ))
    }

    #[test]
    fn level_search_finds_the_root_with_and_without_slopes() {
        let root = -3.0 + 16f64.cbrt();
        let with = level_search(&mut f, vec![-10.0, -2.0], vec![10.0, 4.0], None, 1e-15, "test").unwrap();
        for z in with {
            assert!((z - root).abs() < 1e-14, "{z}");
        }
        let without = bisect_decreasing(|z| f(&[0], &[z]).map(|(v, _)| v[0]), -10.0, 10.0, "test").unwrap();
        assert!((without - root).abs() < 1e-8, "{without}");
    }
}
