//! The two-rope phase: the load on both ropes before the first failure (a run with
//! `first_failure > 0`), in the free-body state layout (`dynamics::free`, 26 states).
//! Equations: `docs/model.md` ("The two-rope phase").
//!
//! - Elastic ropes: ship and load two free bodies with both rope force elements
//!   ([`crate::rope`]); at the first failure the first element is removed (to
//!   `Mech::Hanging`, the same state vector).
//! - Rigid ropes: ship and load two free bodies held by two distance constraints
//!   `|eye_i - tip_i| = L`, the tensions their Lagrange multipliers: the bodies'
//!   accelerations are affine in the two tensions, and the constraints' second
//!   derivatives close a 2 x 2 linear system in them ([`rigid_rates`]). After each step
//!   the load's pose and velocity are projected back onto both constraints in its mass
//!   metric ([`project`]). At the first failure the state maps to `Mech::Coupled` on the
//!   remaining rope, velocity for velocity ([`hold_on_remaining`]).

use crate::dynamics::{
    body_motions, coupled, free, q4, ship_accelerations, ship_kinematics_free, ship_wrench_at, v3, At, CoupledState,
    FreeState,
};
use crate::error::{Error, Result};
use crate::forces::Wrench;
use crate::model::{System, FIRST_ROPE, REMAINING_ROPE};
use crate::rope::{rope_force, BodyMotion, RopeForce};
use crate::rotations::{quat_rate, quat_to_matrix};
use nalgebra::{Matrix2, Vector2, Vector3, Vector6};

#[inline]
fn put3(x: &mut FreeState, i: usize, v: &Vector3<f64>) {
    x[i] = v.x;
    x[i + 1] = v.y;
    x[i + 2] = v.z;
}

#[inline]
fn put4(x: &mut FreeState, i: usize, q: &[f64; 4]) {
    x.as_mut_slice()[i..i + 4].copy_from_slice(q);
}

/// Rates of the two-rope phase and the two rope tensions `[first, remaining]`.
pub fn tandem_rates_at(
    sys: &System,
    t: f64,
    x: &FreeState,
    extra: &[f64],
    extra_rates: &mut [f64],
    at: &mut At,
) -> Result<(FreeState, [f64; 2])> {
    use free::*;
    let kin = ship_kinematics_free(t, x);
    let mut w = ship_wrench_at(sys, &kin, extra, extra_rates, at)?;
    let wl = v3(x, LOAD_OMEGA);
    let mut r = FreeState::zeros();
    put3(&mut r, SHIP_POS, &kin.velocity);
    put4(&mut r, SHIP_QUAT, &quat_rate(&q4(x, SHIP_QUAT), &kin.angular_velocity));
    put3(&mut r, LOAD_POS, &v3(x, LOAD_VEL));
    put4(&mut r, LOAD_QUAT, &quat_rate(&q4(x, LOAD_QUAT), &wl));
    let (ship, load) = body_motions(&kin, x);
    let load_body = sys.load();
    let gyro = -wl.cross(&(load_body.inertia() * wl));
    let (a_ship, wd_ship, a_load, wd_load, tensions) = if sys.elastic() {
        let f = elastic_ropes(sys, &ship, &load)?;
        let mut force_load = Vector3::new(0.0, 0.0, -sys.gravity());
        let mut moment_load = gyro;
        for (i, fi) in f.iter().enumerate() {
            let pull = fi.direction * fi.tension; // on the ship at the tip; its opposite on the load at the eye
            w.force += pull;
            w.moment += fi.ship_point.cross(&(kin.rotation.transpose() * pull));
            force_load -= pull / load_body.mass();
            moment_load += sys.eyes()[i].cross(&(load.rotation.transpose() * (-pull)));
        }
        let (a, wd) = ship_accelerations(sys, &kin.rotation, &kin.velocity, &kin.angular_velocity, &w);
        (a, wd, force_load, load_body.inertia_inv() * moment_load, [f[0].tension, f[1].tension])
    } else {
        let s = rigid_rates(sys, &ship, &load, &w, t)?;
        (s.ship_acc, s.ship_ang_acc, s.load_acc, s.load_ang_acc, s.tensions)
    };
    put3(&mut r, SHIP_VEL, &a_ship);
    put3(&mut r, SHIP_OMEGA, &wd_ship);
    put3(&mut r, LOAD_VEL, &a_load);
    put3(&mut r, LOAD_OMEGA, &wd_load);
    Ok((r, tensions))
}

/// Both elastic rope elements `[first, remaining]` in these motions.
pub fn elastic_ropes(sys: &System, ship: &BodyMotion, load: &BodyMotion) -> Result<[RopeForce; 2]> {
    Ok([rope_force(sys, FIRST_ROPE, ship, load)?, rope_force(sys, REMAINING_ROPE, ship, load)?])
}

/// The body accelerations of the rigid two-rope phase and the two tensions.
#[derive(Debug, Clone, Copy)]
pub struct RigidSolve {
    /// Ship COG acceleration (E) and angular acceleration (ship axes).
    pub ship_acc: Vector3<f64>,
    pub ship_ang_acc: Vector3<f64>,
    /// Load COG acceleration (E) and angular acceleration (load axes).
    pub load_acc: Vector3<f64>,
    pub load_ang_acc: Vector3<f64>,
    /// `[first, remaining]` [N], the Lagrange multipliers (negative: the rod would push).
    pub tensions: [f64; 2],
}

/// The geometry of rope `i` between the two bodies: the vector from tip to eye `d`
/// (E) and its rate.
struct RopeLine {
    d: Vector3<f64>,
    d_rate: Vector3<f64>,
}

fn rope_line(sys: &System, i: usize, ship: &BodyMotion, load: &BodyMotion) -> RopeLine {
    let tip = ship.rotation * sys.crane_tips()[i];
    let eye = load.rotation * sys.eyes()[i];
    let d = (load.position + eye) - (ship.position + tip);
    let d_rate = (load.velocity + load.rotation * load.omega.cross(&sys.eyes()[i]))
        - (ship.velocity + ship.rotation * ship.omega.cross(&sys.crane_tips()[i]));
    RopeLine { d, d_rate }
}

/// The rigid two-rope phase: with the rope directions `n_i` (tip to eye, E) the rope
/// pulls the ship at tip i by `T_i n_i` and the load at eye i by `-T_i n_i`, so every
/// body acceleration is its free value (gravity, the ship's applied wrench `w` with its
/// added mass, the gyroscopic terms) plus `T_1` and `T_2` times its value for a unit
/// pull. The constraints `C_i = (d_i . d_i - L^2) / 2 = 0` (`d_i` from tip to eye) held
/// to second order, `d_i . d_i'' + d_i' . d_i' = 0`, are then the linear system
/// `A T = b` with `A_ij = d_i . d_i''[unit T_j]`, `b_i = -(d_i' . d_i' + d_i . d_i''[T = 0])`.
///
/// In body axes: with `d_i` in ship axes `dS_i = R_ES^T d_i` and load axes `dL_i`, the
/// arms `s_i = c_i x dS_i` (tip `c_i`) and `p_i = r_i x dL_i` (eye `r_i`) and the ship's
/// generalised direction `g_i = [dS_i, s_i]`, a unit pull of rope j is the ship wrench
/// `g_j / |d_j|` (force and moment in ship axes) and the load's `-(dL_j, p_j) / |d_j|`,
/// so `A_ij = -G_ij / |d_j|` with the symmetric
/// `G_ij = d_i . d_j / m + p_i . I_L^-1 p_j + g_i . M_b^-1 g_j` (`M_b` the ship's mass
/// matrix with its added mass): the system is `G tau = -b` in `tau_j = T_j / |d_j|`,
/// solved in closed form.
pub fn rigid_rates(sys: &System, ship: &BodyMotion, load: &BodyMotion, w: &Wrench, t: f64) -> Result<RigidSolve> {
    let lb = sys.load();
    let (ws, wl) = (ship.omega, load.omega);
    let (as0, wsd0) = ship_accelerations(sys, &ship.rotation, &ship.velocity, &ws, w);
    let al0 = Vector3::new(0.0, 0.0, -sys.gravity());
    let wld0 = lb.inertia_inv() * (-wl.cross(&(lb.inertia() * wl)));
    let (r_se, r_le) = (ship.rotation.transpose(), load.rotation.transpose());
    let mut d = [Vector3::zeros(); 2];
    let mut p = [Vector3::zeros(); 2];
    let mut q = [Vector3::zeros(); 2]; // I_L^-1 p_i
    let mut g = [Vector6::zeros(); 2];
    let mut u = [Vector6::zeros(); 2]; // M_b^-1 g_i
    let mut b = [0.0; 2];
    for i in 0..2 {
        let l = rope_line(sys, i, ship, load);
        let (c, r) = (&sys.crane_tips()[i], &sys.eyes()[i]);
        let (ds, dl) = (r_se * l.d, r_le * l.d);
        let s = c.cross(&ds);
        p[i] = r.cross(&dl);
        q[i] = lb.inertia_inv() * p[i];
        g[i] = Vector6::new(ds.x, ds.y, ds.z, s.x, s.y, s.z);
        u[i] = sys.ship_mass_body_inv() * g[i];
        // d_i . d_i'' of the free accelerations, with the centripetal terms
        let free = l.d.dot(&(al0 - as0)) + p[i].dot(&wld0) - s.dot(&wsd0) + dl.dot(&wl.cross(&wl.cross(r)))
            - ds.dot(&ws.cross(&ws.cross(c)));
        b[i] = -(l.d_rate.dot(&l.d_rate) + free);
        d[i] = l.d;
    }
    let gm = |i: usize, j: usize| d[i].dot(&d[j]) / lb.mass() + p[i].dot(&q[j]) + g[i].dot(&u[j]);
    let (g00, g01, g11) = (gm(0, 0), gm(0, 1), gm(1, 1));
    let det = g00 * g11 - g01 * g01;
    // G is a Gram matrix: singular (to rounding) exactly when the two pulls are dependent
    if det.is_nan() || det <= 4.0 * f64::EPSILON * g00 * g11 {
        return Err(Error::Numerical(format!(
            "at t = {t:.6} s the two rope constraints are dependent (the ropes and the eye line are aligned)"
        )));
    }
    let tau = [(g01 * b[1] - g11 * b[0]) / det, (g01 * b[0] - g00 * b[1]) / det];
    let ub = u[0] * tau[0] + u[1] * tau[1];
    Ok(RigidSolve {
        ship_acc: as0 + ship.rotation * Vector3::new(ub[0], ub[1], ub[2]),
        ship_ang_acc: wsd0 + Vector3::new(ub[3], ub[4], ub[5]),
        load_acc: al0 - (d[0] * tau[0] + d[1] * tau[1]) / lb.mass(),
        load_ang_acc: wld0 - (q[0] * tau[0] + q[1] * tau[1]),
        tensions: [tau[0] * d[0].norm(), tau[1] * d[1].norm()],
    })
}

/// The rigid constraints in a free state: `|d_i| - L` [m] and their rates
/// `n_i . d_i'` [m/s], `[first, remaining]`.
pub fn constraint_errors(sys: &System, x: &FreeState) -> ([f64; 2], [f64; 2]) {
    let kin = ship_kinematics_free(0.0, x);
    let (ship, load) = body_motions(&kin, x);
    let mut pos = [0.0; 2];
    let mut vel = [0.0; 2];
    for i in 0..2 {
        let l = rope_line(sys, i, &ship, &load);
        let len = l.d.norm();
        pos[i] = len - sys.hook_length();
        vel[i] = l.d.dot(&l.d_rate) / len;
    }
    (pos, vel)
}

/// The bound of the position projection's Newton iterations (one is enough for the
/// drift of a step).
const PROJECTION_ITERATIONS: usize = 4;

/// The two crane tips in a free state: positions and velocities (E), fixed while the
/// load is projected.
struct Tips {
    position: [Vector3<f64>; 2],
    velocity: [Vector3<f64>; 2],
}

fn tips(sys: &System, x: &FreeState) -> Tips {
    use free::*;
    let r_es = quat_to_matrix(&q4(x, SHIP_QUAT));
    let (pos, vel, omega) = (v3(x, SHIP_POS), v3(x, SHIP_VEL), v3(x, SHIP_OMEGA));
    let c = sys.crane_tips();
    Tips {
        position: [pos + r_es * c[0], pos + r_es * c[1]],
        velocity: [vel + r_es * omega.cross(&c[0]), vel + r_es * omega.cross(&c[1])],
    }
}

/// The constraints at a state, for [`project`].
struct Rows {
    /// The gradients `J_i = [n_i, rho_i]`: load translation (E) and rotation (load axes,
    /// `rho_i = r_i x R_EL^T n_i` with the eye `r_i`).
    rows: [(Vector3<f64>, Vector3<f64>); 2],
    /// The length errors `|d_i| - L` and the rates `n_i . d_i'`.
    g_pos: Vector2<f64>,
    g_vel: Vector2<f64>,
    /// The load's `J M^-1 J^T` (the inertia in load axes).
    k: Matrix2<f64>,
}

fn constraint_rows(sys: &System, tips: &Tips, x: &FreeState) -> Rows {
    use free::*;
    let lb = sys.load();
    let r_el = quat_to_matrix(&q4(x, LOAD_QUAT));
    let (pos, vel, omega) = (v3(x, LOAD_POS), v3(x, LOAD_VEL), v3(x, LOAD_OMEGA));
    let mut rows = [(Vector3::zeros(), Vector3::zeros()); 2];
    let (mut g_pos, mut g_vel) = (Vector2::zeros(), Vector2::zeros());
    for i in 0..2 {
        let r = &sys.eyes()[i];
        let d = pos + r_el * r - tips.position[i];
        let d_rate = vel + r_el * omega.cross(r) - tips.velocity[i];
        let len = d.norm();
        let n = d / len;
        rows[i] = (n, r.cross(&(r_el.transpose() * n)));
        g_pos[i] = len - sys.hook_length();
        g_vel[i] = n.dot(&d_rate);
    }
    let k =
        Matrix2::from_fn(|i, j| rows[i].0.dot(&rows[j].0) / lb.mass() + rows[i].1.dot(&(lb.inertia_inv() * rows[j].1)));
    Rows { rows, g_pos, g_vel, k }
}

/// Projects the load's pose, then its velocity, onto both rigid constraints, in the
/// load's mass metric `M = diag(m I, I_L)` (the ship is not moved): the correction
/// `delta = M^-1 J^T lambda` with `J M^-1 J^T lambda = -g` ([`Rows`]), by Newton on the
/// pose (until the lengths are within 1e-14 L; one step takes a step's drift there) and
/// in one solve for the velocity (linear in it), at the corrected pose.
pub fn project(sys: &System, x: &mut FreeState) {
    use free::*;
    let lb = sys.load();
    let correction = |c: &Rows, g: &Vector2<f64>| {
        // J M^-1 J^T is a Gram matrix (positive definite unless the rows are dependent)
        let (k00, k01, k11) = (c.k[(0, 0)], c.k[(0, 1)], c.k[(1, 1)]);
        let det = k00 * k11 - k01 * k01;
        if det.is_nan() || det <= 4.0 * f64::EPSILON * k00 * k11 {
            return None;
        }
        let lambda = [(k01 * g[1] - k11 * g[0]) / det, (k01 * g[0] - k00 * g[1]) / det];
        let dx: Vector3<f64> = (c.rows[0].0 * lambda[0] + c.rows[1].0 * lambda[1]) / lb.mass();
        let dtheta: Vector3<f64> = lb.inertia_inv() * (c.rows[0].1 * lambda[0] + c.rows[1].1 * lambda[1]);
        Some((dx, dtheta))
    };
    let tips = tips(sys, x);
    let mut c = constraint_rows(sys, &tips, x);
    for _ in 0..PROJECTION_ITERATIONS {
        if c.g_pos.amax() <= 1e-14 * sys.hook_length() {
            break;
        }
        let Some((dx, dtheta)) = correction(&c, &c.g_pos) else { return };
        put3(x, LOAD_POS, &(v3(x, LOAD_POS) + dx));
        let q = q4(x, LOAD_QUAT);
        // the small rotation dtheta (load axes) after R_EL: q (x) [1, dtheta / 2]
        let h = dtheta * 0.5;
        let mut qn = [
            q[0] - q[1] * h.x - q[2] * h.y - q[3] * h.z,
            q[1] + q[0] * h.x + q[2] * h.z - q[3] * h.y,
            q[2] + q[0] * h.y + q[3] * h.x - q[1] * h.z,
            q[3] + q[0] * h.z + q[1] * h.y - q[2] * h.x,
        ];
        crate::rotations::quat_normalize(&mut qn);
        put4(x, LOAD_QUAT, &qn);
        c = constraint_rows(sys, &tips, x);
    }
    let Some((dv, dw)) = correction(&c, &c.g_vel) else { return };
    put3(x, LOAD_VEL, &(v3(x, LOAD_VEL) + dv));
    put3(x, LOAD_OMEGA, &(v3(x, LOAD_OMEGA) + dw));
}

/// The rigid two-rope state at the first failure as a coupled state on the remaining
/// rope: the ship and the load's attitude and rates kept, the rope angles alpha, beta
/// (eq. 2.9) from the direction of the remaining rope in ship axes and their rates from
/// the eye's velocity relative to the tip. Velocity-continuous: the coupled state's load
/// velocity is the free state's (to the constraint's rounding).
pub fn hold_on_remaining(sys: &System, x: &FreeState) -> CoupledState {
    let kin = ship_kinematics_free(0.0, x);
    let (ship, load) = body_motions(&kin, x);
    let line = rope_line(sys, REMAINING_ROPE, &ship, &load);
    let r_se = ship.rotation.transpose();
    // hook (the eye) from the tip in ship axes, and its rate relative to the ship
    let h = r_se * line.d;
    let h_rate = r_se * line.d_rate - ship.omega.cross(&h);
    // R_SR e_z = (cos a sin b, -sin a, cos a cos b) points from the hook up to the tip
    let len = h.norm();
    let up = -h / len;
    let up_rate = -h_rate / sys.hook_length();
    let alpha = (-up.y).clamp(-1.0, 1.0).asin();
    let beta = up.x.atan2(up.z);
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    let d_alpha = Vector3::new(-sa * sb, -ca, -sa * cb);
    let d_beta = Vector3::new(ca * cb, 0.0, -ca * sb);
    let mut c = CoupledState::zeros();
    c.fixed_rows_mut::<7>(coupled::SHIP_POS).copy_from(&x.fixed_rows::<7>(free::SHIP_POS));
    c[coupled::ROPE] = alpha;
    c[coupled::ROPE + 1] = beta;
    c.fixed_rows_mut::<4>(coupled::LOAD_QUAT).copy_from(&x.fixed_rows::<4>(free::LOAD_QUAT));
    c.fixed_rows_mut::<6>(coupled::SHIP_VEL).copy_from(&x.fixed_rows::<6>(free::SHIP_VEL));
    c[coupled::ROPE_RATES] = d_alpha.dot(&up_rate);
    c[coupled::ROPE_RATES + 1] = d_beta.dot(&up_rate) / (ca * ca);
    c.fixed_rows_mut::<3>(coupled::LOAD_OMEGA).copy_from(&x.fixed_rows::<3>(free::LOAD_OMEGA));
    c
}

/// The two-rope state of a start on both ropes (the static start, `statics::start_mech`):
/// a rigid coupled state as the two free bodies it describes (`dynamics::release_load`),
/// an elastic hanging state as it is.
pub fn tandem_of(sys: &System, mech: &crate::state::Mech) -> Result<FreeState> {
    use crate::state::Mech;
    match mech {
        Mech::Coupled(x) => Ok(crate::dynamics::release_load(sys, x)),
        Mech::Hanging(x) | Mech::Tandem(x) => Ok(*x),
        Mech::Free(_) => Err(Error::invalid("initial", "is a free state: the load is on no rope")),
    }
}

/// The first rope's tension in a two-rope state (elastic: from its element; rigid: the
/// multiplier of the solve at that instant) and the remaining rope's.
pub fn tandem_tensions(sys: &System, t: f64, x: &FreeState, extra: &[f64], rates: &mut [f64]) -> Result<[f64; 2]> {
    if sys.elastic() {
        let kin = ship_kinematics_free(t, x);
        let (ship, load) = body_motions(&kin, x);
        let f = elastic_ropes(sys, &ship, &load)?;
        return Ok([f[0].tension, f[1].tension]);
    }
    Ok(tandem_rates_at(sys, t, x, extra, rates, &mut At::Instant)?.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::statics::start_mech;

    /// A rigid two-rope state in motion: the static start with the ship heaving, rolling
    /// and yawing and the load swinging, projected onto both constraints.
    fn moving(sys: &System) -> FreeState {
        let mut x = tandem_of(sys, &start_mech(sys).unwrap()).unwrap();
        let v = [
            (free::SHIP_VEL, [0.1, -0.05, 0.2]),
            (free::SHIP_OMEGA, [0.02, -0.01, 0.015]),
            (free::LOAD_VEL, [0.4, 0.3, -0.1]),
            (free::LOAD_OMEGA, [0.03, 0.05, -0.02]),
        ];
        for (at, w) in v {
            put3(&mut x, at, &Vector3::from(w));
        }
        project(sys, &mut x);
        x
    }

    fn d_rate(sys: &System, x: &FreeState, i: usize) -> (Vector3<f64>, Vector3<f64>) {
        let kin = ship_kinematics_free(0.0, x);
        let (ship, load) = body_motions(&kin, x);
        let l = rope_line(sys, i, &ship, &load);
        (l.d, l.d_rate)
    }

    /// The solved accelerations keep both constraints to second order: with the relative
    /// acceleration of eye and tip from central differences of their relative velocity
    /// along the rates, `d . d'' + d' . d'` vanishes (to the differences' error), and the
    /// projection has put the state on the constraints and their rates.
    #[test]
    fn the_rigid_accelerations_hold_both_constraints_to_second_order() {
        let sys = crate::test_case::dissertation_system(9.81, true);
        let x = moving(&sys);
        let (pos, vel) = constraint_errors(&sys, &x);
        for i in 0..2 {
            assert!(pos[i].abs() < 1e-12 && vel[i].abs() < 1e-13, "rope {i}: {} m, {} m/s", pos[i], vel[i]);
        }
        let (r, tensions) = tandem_rates_at(&sys, 0.0, &x, &[], &mut [], &mut At::Instant).unwrap();
        assert!(tensions.iter().all(|t| t.is_finite() && *t > 0.0), "tensions {tensions:?}");
        let h = 1e-5;
        for i in 0..2 {
            let (d, dr) = d_rate(&sys, &x, i);
            let dd = (d_rate(&sys, &(x + r * h), i).1 - d_rate(&sys, &(x - r * h), i).1) / (2.0 * h);
            let second = d.dot(&dd) + dr.dot(&dr);
            let scale = d.norm() * dd.norm() + dr.norm_squared();
            assert!(second.abs() < 1e-7 * scale, "rope {i}: d.d'' + d'.d' = {second:e} of {scale:e}");
        }
    }

    /// The load at rest on both vertical ropes below the ship at rest: no body
    /// accelerates and the tensions are the static ones (the static start is an
    /// equilibrium of the two-rope phase).
    #[test]
    fn the_static_start_is_at_rest_on_both_ropes() {
        let sys = crate::test_case::dissertation_system(9.81, true);
        let (_, static_tensions) = crate::statics::static_mech(&sys, crate::statics::Support::BothRopes, None).unwrap();
        let x = tandem_of(&sys, &start_mech(&sys).unwrap()).unwrap();
        let (r, tensions) = tandem_rates_at(&sys, 0.0, &x, &[], &mut [], &mut At::Instant).unwrap();
        let w = sys.load().mass() * sys.gravity();
        for i in 0..2 {
            assert!((tensions[i] - static_tensions[i]).abs() < 1e-9 * w, "{tensions:?} vs {static_tensions:?}");
        }
        for at in [free::SHIP_VEL, free::SHIP_OMEGA, free::LOAD_VEL, free::LOAD_OMEGA] {
            assert!(v3(&r, at).norm() < 1e-9, "acceleration {} at {at}", v3(&r, at));
        }
    }

    /// The map at the first failure keeps the load's COG velocity (and the ship's state).
    #[test]
    fn the_map_to_the_remaining_rope_keeps_the_load_velocity() {
        let sys = crate::test_case::dissertation_system(9.81, true);
        let x = moving(&sys);
        let c = hold_on_remaining(&sys, &x);
        let back = crate::dynamics::release_load(&sys, &c);
        for (at, what) in [(free::LOAD_POS, "position"), (free::LOAD_VEL, "velocity")] {
            let e = (v3(&back, at) - v3(&x, at)).norm();
            assert!(e < 1e-12 * v3(&x, at).norm().max(1.0), "load {what} changes by {e}");
        }
        assert_eq!(back.fixed_rows::<7>(0), x.fixed_rows::<7>(0));
    }
}
