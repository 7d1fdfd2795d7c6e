//! Vertical point loads on a floating body: their net with the hydrostatics and its
//! Jacobian, the residual of the point-load equilibria that
//! `lossofload.hydrostatics.equilibrium` solves with [`crate::newton`].

use nalgebra::Vector3;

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
pub fn point_load_net(
    h: &[f64; 3],
    dh: Option<&[[f64; 3]; 3]>,
    points: &[Vector3<f64>],
    weights: &[f64],
    heel: f64,
    trim: f64,
) -> ([f64; 3], [[f64; 3]; 3]) {
    let r = crate::rotations::rot_y(trim) * crate::rotations::rot_x(heel);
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
}
