//! Vertical point loads on a floating body: their net with the hydrostatics and its
//! Jacobian, the residual of the point-load equilibria that
//! `lossofload.hydrostatics.equilibrium` solves with [`crate::newton`].

use crate::error::{Error, Result};
use crate::forces::table::HydrostaticTable;
use crate::newton::{Evaluated, Triple};
use nalgebra::Vector3;
use std::sync::Arc;

/// The net vertical force and moments `(Fz, Mx, My)` on a floating body with vertical
/// point weights, about the reference point in the yaw-aligned axes (the equilibria of
/// `lossofload.hydrostatics.equilibrium`, whose Newton is [`crate::newton::solve`]):
/// hydrostatics `h = (fz, mx, my)` minus the weights `w_k` [N, downwards] at `p_k` (from
/// the reference point, hull axes), placed by the attitude `R = Ry(trim) Rx(heel)`:
/// with `d_k = R p_k` and `W = sum w_k`,
///
/// ```text
/// Fz = fz - W,   Mx = mx - sum w_k d_k,y,   My = my + sum w_k d_k,x
/// ```
///
/// (`d x (0, 0, -w)`). With `dh`, the derivatives `d/d(z, heel, trim)` of `h` (rows the
/// components), also those of the net: a weight moves with `omega x d`, the heel axis
/// being `(cos trim, 0, -sin trim)` and the trim axis `e_y`, and not with heave.
///
/// ```
/// use lol_core::point_loads::point_load_net;
/// use nalgebra::Vector3;
/// // 1e6 N at 10 m forward on a level hull whose buoyancy carries it: the trim moment remains
/// let (net, _) = point_load_net(&[1e6, 0.0, 0.0], None, &[Vector3::new(10.0, 0.0, 0.0)], &[1e6], 0.0, 0.0);
/// assert_eq!(net, [0.0, 0.0, 1e7]);
/// ```
pub fn point_load_net(
    h: &[f64; 3],
    dh: Option<&[[f64; 3]; 3]>,
    points: &[Vector3<f64>],
    weights: &[f64],
    heel: f64,
    trim: f64,
) -> ([f64; 3], [[f64; 3]; 3]) {
    let r = crate::rotations::hull_attitude(heel, trim);
    let (mut total, mut sx, mut sy, mut sz) = (0.0, 0.0, 0.0, 0.0);
    for (p, &w) in points.iter().zip(weights) {
        let d = r * p;
        total += w;
        sx += w * d.x;
        sy += w * d.y;
        sz += w * d.z;
    }
    let net = [h[0] - total, h[1] - sy, h[2] + sx];
    let Some(dh) = dh else { return (net, [[0.0; 3]; 3]) };
    let (s, c) = trim.sin_cos();
    let mut jac = *dh;
    jac[1][1] -= -s * sx - c * sz;
    jac[2][1] += s * sy;
    jac[2][2] += sz;
    (net, jac)
}

/// The scaled residual of a hydrostatic table's floating equilibrium with vertical point
/// loads, for [`crate::newton::solve`]: at each pose (heave, heel, trim) the table's
/// `(fz, mx, my)` and its derivatives, the loads' net of them ([`point_load_net`]), each
/// equation divided by its `scale`. It is what `lossofload.hydrostatics.equilibrium`
/// solves on a table (through the binding's `FloatingTable`), so its Newton runs without
/// calls into Python.
#[derive(Debug, Clone)]
pub struct FloatingTable {
    table: Arc<HydrostaticTable>,
    points: Vec<Vector3<f64>>,
    weights: Vec<f64>,
    scale: [f64; 3],
}

impl FloatingTable {
    /// The table with weights `weights` [N] at `points` (from its reference point, hull
    /// axes), the equations divided by `scale` (positive, finite).
    pub fn new(
        table: Arc<HydrostaticTable>,
        points: Vec<Vector3<f64>>,
        weights: Vec<f64>,
        scale: [f64; 3],
    ) -> Result<Self> {
        if points.len() != weights.len() {
            return Err(Error::invalid(
                "point loads",
                format!("need one weight a point, got {} points and {} weights", points.len(), weights.len()),
            ));
        }
        if !scale.iter().all(|v| v.is_finite() && *v > 0.0) {
            return Err(Error::invalid("scale", format!("must be positive and finite, got {scale:?}")));
        }
        Ok(FloatingTable { table, points, weights, scale })
    }

    /// The scaled residuals and their Jacobians at `poses`; a pose outside the table is a
    /// [`Error::TableRange`] naming its index.
    pub fn evaluate(&self, poses: &[Triple]) -> Result<Evaluated> {
        let (mut rs, mut js) = (Vec::with_capacity(poses.len()), Vec::with_capacity(poses.len()));
        for (i, &[z, heel, trim]) in poses.iter().enumerate() {
            let (h, dh) = self
                .table
                .evaluate_with_gradient(z, heel, trim)
                .map_err(|reason| Error::TableRange { time: None, reason: format!("point {i}: {reason}") })?;
            let (net, jac) = point_load_net(&h, Some(&dh), &self.points, &self.weights, heel, trim);
            rs.push(std::array::from_fn(|a| net[a] / self.scale[a]));
            js.push(std::array::from_fn(|a| jac[a].map(|v| v / self.scale[a])));
        }
        Ok((rs, js))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The point loads' net against its definition (each weight's moment `d x (0, 0, -w)`
    /// about the reference point, `d` placed by `Ry(trim) Rx(heel)`), and its Jacobian
    /// against central differences, with hydrostatics linear in the pose.
    #[test]
    fn the_point_load_net_is_its_definition_and_its_jacobian_the_differences_of_it() {
        let points = [Vector3::new(12.0, -4.0, 9.0), Vector3::new(-30.0, 6.5, 2.0), Vector3::new(0.5, 0.0, -3.0)];
        let weights = [2.1e8, 1.2e7, 3.0e6];
        let hydro = |x: [f64; 3]| -> ([f64; 3], [[f64; 3]; 3]) {
            let dh = [[-3.3e7, 1.0e6, -2.0e6], [4.0e5, -1.03e9, 3.0e7], [-7.0e5, 2.0e7, -4.6e10]];
            let h0 = [2.3e8, -1.0e6, 5.0e6];
            (std::array::from_fn(|c| h0[c] + (0..3).map(|v| dh[c][v] * x[v]).sum::<f64>()), dh)
        };
        let at = |x: [f64; 3]| {
            let (h, dh) = hydro(x);
            point_load_net(&h, Some(&dh), &points, &weights, x[1], x[2])
        };
        let x = [0.4, 0.31, -0.07];
        let (net, jac) = at(x);
        let (h, _) = hydro(x);
        let r = crate::rotations::rot_y(x[2]) * crate::rotations::rot_x(x[1]);
        let mut expected = Vector3::new(h[0], h[1], h[2]);
        for (p, w) in points.iter().zip(weights) {
            let d = r * p;
            let m = d.cross(&Vector3::new(0.0, 0.0, -w));
            expected += Vector3::new(-w, m.x, m.y);
        }
        for c in 0..3 {
            assert!((net[c] - expected[c]).abs() <= 1e-12 * expected.abs().max(), "{c}: {net:?} {expected:?}");
        }
        for v in 0..3 {
            let e = 1e-6;
            let (mut hi, mut lo) = (x, x);
            hi[v] += e;
            lo[v] -= e;
            let (a, b) = (at(hi).0, at(lo).0);
            for c in 0..3 {
                let fd = (a[c] - b[c]) / (2.0 * e);
                assert!((jac[c][v] - fd).abs() <= 1e-6 * jac[c][v].abs().max(1e6), "d{c}/d{v}: {} vs {fd}", jac[c][v]);
            }
        }
        // without the hydrostatics' Jacobian the net is the same and no Jacobian is made
        let (h, _) = hydro(x);
        assert_eq!(point_load_net(&h, None, &points, &weights, x[1], x[2]).0, net);
    }

    /// A table of a wall-sided hull, analytic node data.
    fn analytic_table() -> HydrostaticTable {
        let nodes = crate::test_case::TableNodes { n: (17, 72, 11), z0: -4.0, dz: 0.5, trim0: -0.1, dtrim: 0.02 };
        crate::test_case::analytic_table(nodes, W, K, Vector3::zeros())
    }
    const W: f64 = 1.0e8;
    const K: [f64; 3] = [3.3e7, 1.0e9, 4.0e10];

    /// A weight `w` at `(x_p, 0, 0)` sinks the hull by `w / k_z` below its unloaded
    /// draught and trims it by `atan(w x_p / k_55)` (the trim moment `-k_55 sin(t) + w
    /// x_p cos(t)` vanishes), without heel: the table's equilibrium found by the
    /// package's Newton to the closed form.
    #[test]
    fn a_weight_on_a_table_sinks_and_trims_the_hull_as_the_closed_form_says() {
        let (w, x_p) = (3.0e7, 20.0);
        let f = FloatingTable::new(
            Arc::new(analytic_table()),
            vec![Vector3::new(x_p, 0.0, 0.0)],
            vec![w],
            [W, W * 50.0, W * 50.0],
        )
        .unwrap();
        let settings = crate::newton::Settings {
            tol: 1e-13,
            max_iter: 50,
            max_step: [0.5, 0.1, 0.05],
            halvings: 7,
            accept_worse: true,
            stall_tol: 1e-13,
        };
        let sol =
            crate::newton::solve(&mut |p: &[Triple]| f.evaluate(p), &[[0.0, 0.0, 0.0]], &[0, 1, 2], &settings).unwrap();
        assert!(sol.converged[0], "{sol:?}");
        let [z, heel, trim] = sol.x[0];
        assert!((z - (W - w) / K[0]).abs() < 1e-9, "heave {z} vs {}", (W - w) / K[0]);
        assert!(heel.abs() < 1e-12, "heel {heel}");
        let expected = (w * x_p / K[2]).atan();
        assert!((trim - expected).abs() < 1e-9 * expected.abs(), "trim {trim} vs {expected}");
        // outside the table's heave range: the error names the pose
        let err = f.evaluate(&[[0.0, 0.0, 0.0], [50.0, 0.0, 0.0]]).unwrap_err();
        assert!(matches!(&err, Error::TableRange { time: None, reason } if reason.starts_with("point 1:")), "{err}");
        let bad = FloatingTable::new(Arc::new(analytic_table()), vec![Vector3::zeros()], vec![1.0], [1.0, 0.0, 1.0]);
        assert!(matches!(bad, Err(Error::InvalidInput { ref name, .. }) if name == "scale"));
    }
}
