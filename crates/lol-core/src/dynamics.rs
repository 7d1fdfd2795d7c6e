//! Equations of motion of the coupled phase (11 DOF, eqs. 2.17-2.48 in Kane's form)
//! and of the free phase (eqs. 2.49-2.63), with gravity and the ship's applied forces.
//!
//! Generalized speeds (see `docs/conventions.md`, "State and generalized speeds"):
//! `u = [E_v_S (3), S_omega_ES (3), alpha_dot, beta_dot, L_omega_EL (3)]`.
//! Unit quaternions carry both attitudes, so the load may take any orientation;
//! the rope keeps its two angles (eq. 2.9), singular only for a rope along ship y.
//! The body velocities `v = [E_v_S, S_omega_ES, E_v_L, L_omega_EL] = J u` (eq. 2.17).
//! With these speeds J is the identity except for the load's translation rows `G`,
//! and the velocity-product term `Jdot u` (eq. 2.29) has only a translational load
//! part, built recursively ship -> tip -> rope -> hook -> load.

use crate::error::{Error, Result};
use crate::forces::{ShipKinematics, Stage, Wrench};
use crate::model::{System, REMAINING_ROPE};
use crate::rotations::{quat_rate, quat_to_matrix, skew, Quat};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

pub const N_COUPLED: usize = 24;
pub const N_FREE: usize = 26;
pub type CoupledState = SVector<f64, N_COUPLED>;
pub type FreeState = SVector<f64, N_FREE>;
pub type Speeds = SVector<f64, 11>;
pub type Jacobian = SMatrix<f64, 12, 11>;

/// Coupled state layout: `[xi_S(3), q_ES(4), alpha, beta, q_EL(4), u(11)]`.
pub mod coupled {
    pub const SHIP_POS: usize = 0;
    pub const SHIP_QUAT: usize = 3;
    pub const ROPE: usize = 7;
    pub const LOAD_QUAT: usize = 9;
    pub const SPEEDS: usize = 13;
    pub const SHIP_VEL: usize = 13;
    pub const SHIP_OMEGA: usize = 16;
    pub const ROPE_RATES: usize = 19;
    pub const LOAD_OMEGA: usize = 21;
}

/// Free state layout: `[xi_S(3), q_ES(4), xi_L(3), q_EL(4), v_S(3), S_omega(3), v_L(3), L_omega(3)]`.
pub mod free {
    pub const SHIP_POS: usize = 0;
    pub const SHIP_QUAT: usize = 3;
    pub const LOAD_POS: usize = 7;
    pub const LOAD_QUAT: usize = 10;
    pub const SHIP_VEL: usize = 14;
    pub const SHIP_OMEGA: usize = 17;
    pub const LOAD_VEL: usize = 20;
    pub const LOAD_OMEGA: usize = 23;
}

#[inline]
pub(crate) fn v3<const N: usize>(x: &SVector<f64, N>, i: usize) -> Vector3<f64> {
    Vector3::new(x[i], x[i + 1], x[i + 2])
}

#[inline]
pub(crate) fn q4<const N: usize>(x: &SVector<f64, N>, i: usize) -> Quat {
    [x[i], x[i + 1], x[i + 2], x[i + 3]]
}

#[inline]
fn put3<const N: usize>(x: &mut SVector<f64, N>, i: usize, v: &Vector3<f64>) {
    x[i] = v.x;
    x[i + 1] = v.y;
    x[i + 2] = v.z;
}

#[inline]
fn put4<const N: usize>(x: &mut SVector<f64, N>, i: usize, q: &Quat) {
    x.as_mut_slice()[i..i + 4].copy_from_slice(q);
}

/// `R_SR = Ry(beta) Rx(alpha)` (eq. 2.10).
pub fn rope_rotation(alpha: f64, beta: f64) -> Matrix3<f64> {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    Matrix3::new(cb, sa * sb, ca * sb, 0.0, ca, -sa, -sb, sa * cb, ca * cb)
}

/// Everything the coupled phase derives from its state, once per evaluation.
#[derive(Debug, Clone, Copy)]
pub struct CoupledKinematics {
    pub r_es: Matrix3<f64>,
    pub r_el: Matrix3<f64>,
    pub r_sr: Matrix3<f64>,
    /// Hook relative to the crane tip, ship axes: `R_SR [0, 0, -l]`.
    pub hook_from_tip: Vector3<f64>,
    /// Hook relative to the ship COG, ship axes.
    pub hook_from_ship: Vector3<f64>,
    pub ship_omega: Vector3<f64>,
    pub load_omega: Vector3<f64>,
    /// Load translation rows of J (E coordinates).
    pub g: SMatrix<f64, 3, 11>,
    /// `Jdot u` of the load translation (E coordinates).
    pub bias: Vector3<f64>,
    pub load_position: Vector3<f64>,
    pub load_velocity: Vector3<f64>,
    pub u: Speeds,
}

pub fn coupled_kinematics(sys: &System, x: &CoupledState) -> CoupledKinematics {
    use coupled::*;
    let r_es = quat_to_matrix(&q4(x, SHIP_QUAT));
    let r_el = quat_to_matrix(&q4(x, LOAD_QUAT));
    let (alpha, beta) = (x[ROPE], x[ROPE + 1]);
    let (ad, bd) = (x[ROPE_RATES], x[ROPE_RATES + 1]);
    let r_sr = rope_rotation(alpha, beta);
    let l = sys.hook_length();
    let hook_from_tip = Vector3::new(-l * r_sr[(0, 2)], -l * r_sr[(1, 2)], -l * r_sr[(2, 2)]);
    let hook_from_ship = sys.crane_tips()[REMAINING_ROPE] + hook_from_tip;
    let r_hl = sys.r_hook_load();
    let ws = v3(x, SHIP_OMEGA);
    let wl = v3(x, LOAD_OMEGA);
    let (sb, cb) = beta.sin_cos();
    // Rope angular velocity relative to the ship, ship axes (eq. 2.24).
    let p_alpha = Vector3::new(cb, 0.0, -sb);
    let p_beta = Vector3::new(0.0, 1.0, 0.0);
    let w_sr = p_alpha * ad + p_beta * bd;
    let mut g = SMatrix::<f64, 3, 11>::zeros();
    g.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
    g.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-r_es * skew(&hook_from_ship)));
    g.fixed_view_mut::<3, 1>(0, 6).copy_from(&(r_es * p_alpha.cross(&hook_from_tip)));
    g.fixed_view_mut::<3, 1>(0, 7).copy_from(&(r_es * p_beta.cross(&hook_from_tip)));
    g.fixed_view_mut::<3, 3>(0, 8).copy_from(&(-r_el * skew(&r_hl)));
    // Centripetal and Coriolis terms, recursively ship -> tip -> rope -> hook -> load.
    let p_alpha_dot_rate = Vector3::new(-sb, 0.0, -cb) * (ad * bd);
    let w_sr_x_h = w_sr.cross(&hook_from_tip);
    let bias_ship_axes = ws.cross(&ws.cross(&hook_from_ship))
        + 2.0 * ws.cross(&w_sr_x_h)
        + p_alpha_dot_rate.cross(&hook_from_tip)
        + w_sr.cross(&w_sr_x_h);
    let bias = r_es * bias_ship_axes + r_el * wl.cross(&wl.cross(&r_hl));
    let u = x.fixed_rows::<11>(SPEEDS).into_owned();
    let load_position = v3(x, SHIP_POS) + r_es * hook_from_ship + r_el * r_hl;
    let load_velocity = g * u;
    CoupledKinematics {
        r_es,
        r_el,
        r_sr,
        hook_from_tip,
        hook_from_ship,
        ship_omega: ws,
        load_omega: wl,
        g,
        bias,
        load_position,
        load_velocity,
        u,
    }
}

/// The full Jacobian J (12 x 11) of eq. (2.17) for these speeds.
pub fn jacobian(k: &CoupledKinematics) -> Jacobian {
    let mut j = Jacobian::zeros();
    for i in 0..6 {
        j[(i, i)] = 1.0;
    }
    j.fixed_view_mut::<3, 11>(6, 0).copy_from(&k.g);
    for i in 0..3 {
        j[(9 + i, 8 + i)] = 1.0;
    }
    j
}

/// The velocity-product term `Jdot u` (12) of eq. (2.28).
pub fn velocity_product(k: &CoupledKinematics) -> SVector<f64, 12> {
    let mut b = SVector::<f64, 12>::zeros();
    b[6] = k.bias.x;
    b[7] = k.bias.y;
    b[8] = k.bias.z;
    b
}

/// Where rates are evaluated: at an instant (records, Jacobians, statics), or at a
/// stage of an RK4 step, where force models with own states (`ShipForce::n_own_states`)
/// read them from the step's start and keep stage data in the step workspace.
pub enum At<'a> {
    Instant,
    /// `continued`: the step continues the last one on this scratch ([`Stage::continued`]).
    Stage {
        index: usize,
        h: f64,
        start: &'a [f64],
        scratch: &'a mut [f64],
        continued: bool,
    },
}

/// Ship wrench of all applied ship forces plus gravity; writes extra-state rates.
pub fn ship_wrench(sys: &System, kin: &ShipKinematics, extra: &[f64], extra_rates: &mut [f64]) -> Result<Wrench> {
    ship_wrench_at(sys, kin, extra, extra_rates, &mut At::Instant)
}

/// [`ship_wrench`] at an instant or at an RK4 stage.
pub fn ship_wrench_at(
    sys: &System,
    kin: &ShipKinematics,
    extra: &[f64],
    extra_rates: &mut [f64],
    at: &mut At,
) -> Result<Wrench> {
    let mut w = Wrench { force: Vector3::new(0.0, 0.0, -sys.ship().mass() * sys.gravity()), moment: Vector3::zeros() };
    for (f, slots) in sys.forces().iter().zip(sys.slots()) {
        let (states, rates) = (&extra[slots.states.clone()], &mut extra_rates[slots.states.clone()]);
        w += match at {
            At::Instant => f.wrench(kin, states, rates)?,
            At::Stage { index, h, start, scratch, continued } => {
                let stage = Stage {
                    index: *index,
                    h: *h,
                    start: &start[slots.states.clone()],
                    scratch: &mut scratch[slots.scratch.clone()],
                    continued: *continued && slots.continues,
                };
                f.stage_wrench(kin, states, rates, stage)?
            }
        };
    }
    Ok(w)
}

pub fn ship_kinematics_coupled(t: f64, x: &CoupledState, k: &CoupledKinematics) -> ShipKinematics {
    ShipKinematics {
        time: t,
        position: v3(x, coupled::SHIP_POS),
        rotation: k.r_es,
        velocity: v3(x, coupled::SHIP_VEL),
        angular_velocity: k.ship_omega,
    }
}

/// Generalized mass matrix `M_y = J^T M_t J` (eq. 2.46).
pub fn generalized_mass(sys: &System, k: &CoupledKinematics) -> SMatrix<f64, 11, 11> {
    let mut m = (k.g.transpose() * k.g) * sys.load().mass();
    for i in 0..3 {
        m[(i, i)] += sys.ship().mass();
    }
    let mut b = m.fixed_view_mut::<3, 3>(3, 3);
    b += sys.ship().inertia();
    let mut b = m.fixed_view_mut::<3, 3>(8, 8);
    b += sys.load().inertia();
    m
}

/// Generalized accelerations of the coupled phase (eq. 2.44) and the rope tension.
pub struct CoupledRates {
    pub rates: CoupledState,
    pub tension: f64,
}

pub fn coupled_rates(
    sys: &System,
    t: f64,
    x: &CoupledState,
    extra: &[f64],
    extra_rates: &mut [f64],
) -> Result<CoupledRates> {
    coupled_rates_at(sys, t, x, extra, extra_rates, &mut At::Instant)
}

/// [`coupled_rates`] at an instant or at an RK4 stage.
pub fn coupled_rates_at(
    sys: &System,
    t: f64,
    x: &CoupledState,
    extra: &[f64],
    extra_rates: &mut [f64],
    at: &mut At,
) -> Result<CoupledRates> {
    use coupled::*;
    let k = coupled_kinematics(sys, x);
    let kin = ship_kinematics_coupled(t, x, &k);
    let w = ship_wrench_at(sys, &kin, extra, extra_rates, at)?;
    let (ud, tension) = solve_coupled(sys, &k, &w, t)?;
    let mut r = CoupledState::zeros();
    put3(&mut r, SHIP_POS, &v3(x, SHIP_VEL));
    put4(&mut r, SHIP_QUAT, &quat_rate(&q4(x, SHIP_QUAT), &k.ship_omega));
    r[ROPE] = x[ROPE_RATES];
    r[ROPE + 1] = x[ROPE_RATES + 1];
    put4(&mut r, LOAD_QUAT, &quat_rate(&q4(x, LOAD_QUAT), &k.load_omega));
    r.fixed_rows_mut::<11>(SPEEDS).copy_from(&ud);
    Ok(CoupledRates { rates: r, tension })
}

/// Solves eq. (2.44), `J^T M_t J udot = J^T (q_a - M_t Jdot u - k_t)`, exactly but
/// without forming the 11 x 11 matrix. With the constraint force on the load
/// `f_c = m_L (G udot + Jdot u) - f_L,a`, eq. (2.44) reads `D udot + G^T f_c = r0`
/// (D the block-diagonal body masses, zero in the rope rows). The rope rows say
/// `f_c` is along the rope, `f_c = T e`; the body rows then give every acceleration
/// linearly in the tension T, and the load's Newton equation closes a 3 x 3 system in
/// `[T, alpha_ddot, beta_ddot]`. About 200 flops instead of an 11 x 11 factorisation;
/// `tests/kinematics.rs` checks it against the literal solve of eq. (2.44).
pub fn solve_coupled(sys: &System, k: &CoupledKinematics, w: &Wrench, t: f64) -> Result<(Speeds, f64)> {
    let load = &sys.load();
    let e = -(k.r_es * k.hook_from_tip) / sys.hook_length(); // rope direction, hook -> tip, E
    let wl = k.load_omega;
    let n_load = -wl.cross(&(load.inertia() * wl)); // L axes
                                                    // Moments of a unit rope force e about each COG (body axes): A^T e and C^T e.
    let arm_ship = k.hook_from_ship.cross(&(k.r_es.transpose() * e));
    let arm_load = sys.r_hook_load().cross(&(k.r_el.transpose() * e));
    // Body accelerations = free part + T * per-unit-tension part.
    let v_ship = Vector3::new(k.u[0], k.u[1], k.u[2]);
    let (vsd0, wsd0) = ship_accelerations(sys, &k.r_es, &v_ship, &k.ship_omega, w);
    let rope_on_ship = Wrench { force: -e, moment: -arm_ship };
    let (vsd1, wsd1) = ship_accelerations_linear(sys, &k.r_es, &rope_on_ship);
    let wld0 = load.inertia_inv() * n_load;
    let wld1 = -(load.inertia_inv() * arm_load);
    // Load COG acceleration G udot + Jdot u, without the rope-angle terms.
    let g_ship_rot = k.g.fixed_view::<3, 3>(0, 3);
    let g_load_rot = k.g.fixed_view::<3, 3>(0, 8);
    let acc0 = vsd0 + g_ship_rot * wsd0 + g_load_rot * wld0 + k.bias;
    let acc1 = vsd1 + g_ship_rot * wsd1 + g_load_rot * wld1;
    // Load Newton: m_L (acc0 + T acc1 + B rope_ddot) = T e + f_gravity.
    let gravity = Vector3::new(0.0, 0.0, -sys.gravity());
    let b_alpha = k.g.column(6).into_owned();
    let b_beta = k.g.column(7).into_owned();
    let m = Matrix3::from_columns(&[e / load.mass() - acc1, b_alpha, b_beta]);
    let sol = m.lu().solve(&(acc0 - gravity)).ok_or_else(|| {
        Error::Numerical(format!(
            "at t = {t:.6} s the rope equations are singular: the rope lies along the ship's y axis (alpha = +-90 deg)"
        ))
    })?;
    let tension = sol.x;
    let mut ud = Speeds::zeros();
    ud.fixed_rows_mut::<3>(0).copy_from(&(vsd0 + vsd1 * tension));
    ud.fixed_rows_mut::<3>(3).copy_from(&(wsd0 + wsd1 * tension));
    ud[6] = -sol.y;
    ud[7] = -sol.z;
    ud.fixed_rows_mut::<3>(8).copy_from(&(wld0 + wld1 * tension));
    Ok((ud, tension))
}

/// The ship's Newton-Euler equations in ship axes with the 6x6 body mass `M_b` (rigid
/// plus added mass): `M_b d/dt[v_b, omega] = [R^T f - m omega x v_b, n - omega x I omega]`
/// with `v_b = R^T v`. Added mass acts on the body-axes derivative of the body-axes
/// velocity (linear theory; the Munk moment terms are neglected, as in the seed), so
/// `u_b^T M_b u_b / 2` is the ship's kinetic energy exactly. Returns the COG
/// acceleration in E and the angular acceleration in ship axes.
pub fn ship_accelerations(
    sys: &System,
    r_es: &Matrix3<f64>,
    v: &Vector3<f64>,
    omega: &Vector3<f64>,
    w: &Wrench,
) -> (Vector3<f64>, Vector3<f64>) {
    let vb = r_es.transpose() * v;
    let f_b = r_es.transpose() * w.force - omega.cross(&vb) * sys.ship().mass();
    let n_b = w.moment - omega.cross(&(sys.ship().inertia() * omega));
    let ub = sys.ship_mass_body_inv() * nalgebra::Vector6::new(f_b.x, f_b.y, f_b.z, n_b.x, n_b.y, n_b.z);
    let vbd = Vector3::new(ub[0], ub[1], ub[2]) + omega.cross(&vb);
    (r_es * vbd, Vector3::new(ub[3], ub[4], ub[5]))
}

/// The part of [`ship_accelerations`] linear in an applied wrench (no velocity terms).
pub(crate) fn ship_accelerations_linear(sys: &System, r_es: &Matrix3<f64>, w: &Wrench) -> (Vector3<f64>, Vector3<f64>) {
    let f_b = r_es.transpose() * w.force;
    let ub = sys.ship_mass_body_inv() * nalgebra::Vector6::new(f_b.x, f_b.y, f_b.z, w.moment.x, w.moment.y, w.moment.z);
    (r_es * Vector3::new(ub[0], ub[1], ub[2]), Vector3::new(ub[3], ub[4], ub[5]))
}

/// The literal solve of eq. (2.44) with the generalized mass matrix (eq. 2.46) and the
/// generalized forces (eqs. 2.47, 2.48), by Cholesky. The reference for
/// [`solve_coupled`] for a ship without added mass; not used in the time loop.
pub fn solve_coupled_reference(sys: &System, k: &CoupledKinematics, w: &Wrench) -> Option<Speeds> {
    let ml = sys.load().mass();
    let load_gravity = Vector3::new(0.0, 0.0, -ml * sys.gravity());
    let mut rhs: Speeds = k.g.transpose() * (load_gravity - k.bias * ml);
    let ship_moment = w.moment - k.ship_omega.cross(&(sys.ship().inertia() * k.ship_omega));
    let load_moment = -k.load_omega.cross(&(sys.load().inertia() * k.load_omega));
    for i in 0..3 {
        rhs[i] += w.force[i];
        rhs[3 + i] += ship_moment[i];
        rhs[8 + i] += load_moment[i];
    }
    nalgebra::Cholesky::new(generalized_mass(sys, k)).map(|c| c.solve(&rhs))
}

pub fn ship_kinematics_free(t: f64, x: &FreeState) -> ShipKinematics {
    ShipKinematics {
        time: t,
        position: v3(x, free::SHIP_POS),
        rotation: quat_to_matrix(&q4(x, free::SHIP_QUAT)),
        velocity: v3(x, free::SHIP_VEL),
        angular_velocity: v3(x, free::SHIP_OMEGA),
    }
}

/// Free phase: ship and load apart (eq. 2.63); the load feels gravity only.
pub fn free_rates(sys: &System, t: f64, x: &FreeState, extra: &[f64], extra_rates: &mut [f64]) -> Result<FreeState> {
    free_rates_at(sys, t, x, extra, extra_rates, &mut At::Instant)
}

/// [`free_rates`] at an instant or at an RK4 stage.
pub fn free_rates_at(
    sys: &System,
    t: f64,
    x: &FreeState,
    extra: &[f64],
    extra_rates: &mut [f64],
    at: &mut At,
) -> Result<FreeState> {
    bodies_rates_at(sys, t, x, extra, extra_rates, at, false).map(|(r, _)| r)
}

/// The elastic model with the load on the remaining rope: ship and load two free
/// bodies, the rope a force element between them ([`crate::rope`]). Returns the rates
/// and the rope tension.
pub fn hanging_rates_at(
    sys: &System,
    t: f64,
    x: &FreeState,
    extra: &[f64],
    extra_rates: &mut [f64],
    at: &mut At,
) -> Result<(FreeState, f64)> {
    bodies_rates_at(sys, t, x, extra, extra_rates, at, true)
}

/// Ship and load in a free state: the ship and the load as two free rigid bodies
/// (the ship's free phase, eq. 2.63, and the load in gravity), with the remaining
/// elastic rope between them when `holding`.
fn bodies_rates_at(
    sys: &System,
    t: f64,
    x: &FreeState,
    extra: &[f64],
    extra_rates: &mut [f64],
    at: &mut At,
    holding: bool,
) -> Result<(FreeState, f64)> {
    use free::*;
    let kin = ship_kinematics_free(t, x);
    let mut w = ship_wrench_at(sys, &kin, extra, extra_rates, at)?;
    let ws = kin.angular_velocity;
    let wl = v3(x, LOAD_OMEGA);
    let mut r = FreeState::zeros();
    put3(&mut r, SHIP_POS, &kin.velocity);
    put4(&mut r, SHIP_QUAT, &quat_rate(&q4(x, SHIP_QUAT), &ws));
    put3(&mut r, LOAD_POS, &v3(x, LOAD_VEL));
    put4(&mut r, LOAD_QUAT, &quat_rate(&q4(x, LOAD_QUAT), &wl));
    let mut tension = 0.0;
    if holding {
        let (ship, load) = body_motions(&kin, x);
        let f = crate::rope::rope_force(sys, REMAINING_ROPE, &ship, &load)?;
        tension = f.tension;
        let pull = f.direction * f.tension; // on the ship at the tip; its opposite on the load at the eye
        w.force += pull;
        w.moment += f.ship_point.cross(&(kin.rotation.transpose() * pull));
        let moment_load = sys.eyes()[REMAINING_ROPE].cross(&(load.rotation.transpose() * (-pull)));
        put3(&mut r, LOAD_VEL, &(Vector3::new(0.0, 0.0, -sys.gravity()) - pull / sys.load().mass()));
        put3(&mut r, LOAD_OMEGA, &(sys.load().inertia_inv() * (moment_load - wl.cross(&(sys.load().inertia() * wl)))));
    } else {
        put3(&mut r, LOAD_VEL, &Vector3::new(0.0, 0.0, -sys.gravity()));
        put3(&mut r, LOAD_OMEGA, &(sys.load().inertia_inv() * (-wl.cross(&(sys.load().inertia() * wl)))));
    }
    let (a, wd) = ship_accelerations(sys, &kin.rotation, &kin.velocity, &ws, &w);
    put3(&mut r, SHIP_VEL, &a);
    put3(&mut r, SHIP_OMEGA, &wd);
    Ok((r, tension))
}

/// Ship and load motions of a free state (for the rope force elements).
pub fn body_motions(kin: &ShipKinematics, x: &FreeState) -> (crate::rope::BodyMotion, crate::rope::BodyMotion) {
    use free::*;
    let ship = crate::rope::BodyMotion {
        position: kin.position,
        rotation: kin.rotation,
        velocity: kin.velocity,
        omega: kin.angular_velocity,
    };
    let load = crate::rope::BodyMotion {
        position: v3(x, LOAD_POS),
        rotation: quat_to_matrix(&q4(x, LOAD_QUAT)),
        velocity: v3(x, LOAD_VEL),
        omega: v3(x, LOAD_OMEGA),
    };
    (ship, load)
}

/// The remaining rope's force element in a free state of an elastic system.
pub fn hanging_rope(sys: &System, t: f64, x: &FreeState) -> Result<crate::rope::RopeForce> {
    let kin = ship_kinematics_free(t, x);
    let (ship, load) = body_motions(&kin, x);
    crate::rope::rope_force(sys, REMAINING_ROPE, &ship, &load)
}

/// State transformation at the second failure (eqs. 2.64-2.69): the load keeps its
/// position, velocity, attitude and angular velocity; nothing jumps.
pub fn release_load(sys: &System, x: &CoupledState) -> FreeState {
    let k = coupled_kinematics(sys, x);
    let mut f = FreeState::zeros();
    f.fixed_rows_mut::<7>(free::SHIP_POS).copy_from(&x.fixed_rows::<7>(coupled::SHIP_POS));
    put3(&mut f, free::LOAD_POS, &k.load_position);
    f.fixed_rows_mut::<4>(free::LOAD_QUAT).copy_from(&x.fixed_rows::<4>(coupled::LOAD_QUAT));
    f.fixed_rows_mut::<6>(free::SHIP_VEL).copy_from(&x.fixed_rows::<6>(coupled::SHIP_VEL));
    put3(&mut f, free::LOAD_VEL, &k.load_velocity);
    f.fixed_rows_mut::<3>(free::LOAD_OMEGA).copy_from(&x.fixed_rows::<3>(coupled::LOAD_OMEGA));
    f
}

/// The ship's kinetic energy `u_b^T M_b u_b / 2`, with the added mass of its force models.
pub fn ship_kinetic_energy(sys: &System, ship: &ShipKinematics) -> f64 {
    let vb = ship.rotation.transpose() * ship.velocity;
    let w = ship.angular_velocity;
    let ub = nalgebra::Vector6::new(vb.x, vb.y, vb.z, w.x, w.y, w.z);
    0.5 * ub.dot(&(sys.ship_mass_body() * ub))
}

/// The energy held in the force models' states (`extra`, the system's extra-state
/// vector): the radiation's storage function, 0 for models that hold none.
pub fn stored_energy(sys: &System, extra: &[f64]) -> f64 {
    sys.forces().iter().zip(sys.slots()).map(|(f, s)| f.stored_energy(&extra[s.states.clone()])).sum()
}

/// The ship's potential energy: gravity plus the potentials of its force models, and
/// whether it is whole (every conservative model, [`crate::forces::EnergyRole::Potential`],
/// has its potential here; a table has none out of its range).
pub fn ship_potential(sys: &System, ship: &ShipKinematics) -> (f64, bool) {
    let mut pe = sys.ship().mass() * sys.gravity() * ship.position.z;
    let mut whole = true;
    for f in sys.forces() {
        match f.potential_energy(ship) {
            Some(v) => pe += v,
            None => whole &= f.energy_role() != crate::forces::EnergyRole::Potential,
        }
    }
    (pe, whole)
}

/// The energy budget `E - W`: an energy `E` less the work `W` the non-conservative
/// forces did on it (`works`, the force models' work accumulators,
/// [`System::work_indices`]); constant but for the integration error (the energy audit,
/// Fig. 4.6: [`crate::records::energy_totals`]; the early stop's probe,
/// [`crate::early_stop::probe_error`]).
pub fn energy_budget(energy: f64, works: impl IntoIterator<Item = f64>) -> f64 {
    energy - works.into_iter().sum::<f64>()
}

/// Energies `[ship kinetic, ship potential, load kinetic, load potential]`. The ship's
/// kinetic energy includes its added mass.
/// Ship potential: gravity plus the potentials of its conservative forces.
pub fn energies(
    sys: &System,
    ship: &ShipKinematics,
    load_pos: &Vector3<f64>,
    load_vel: &Vector3<f64>,
    load_omega: &Vector3<f64>,
) -> [f64; 4] {
    let l = &sys.load();
    let ke_s = ship_kinetic_energy(sys, ship);
    let (pe_s, _) = ship_potential(sys, ship);
    let ke_l = 0.5 * l.mass() * load_vel.norm_squared() + 0.5 * load_omega.dot(&(l.inertia() * load_omega));
    let pe_l = l.mass() * sys.gravity() * load_pos.z;
    [ke_s, pe_s, ke_l, pe_l]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::statics::{static_state, Support};

    /// The load at rest on the remaining rope below a ship in equilibrium: no body
    /// accelerates, and the rope carries the load's weight.
    #[test]
    fn a_load_at_rest_on_its_rope_has_no_acceleration_and_its_weight_as_tension() {
        let sys = crate::test_case::dissertation_system(9.81, true);
        let (x, _) = static_state(&sys, Support::RemainingRope).unwrap();
        let mut extra_rates = vec![0.0; sys.n_extra()];
        let r = coupled_rates(&sys, 0.0, &x, &[], &mut extra_rates).unwrap();
        let weight = sys.load().mass() * sys.gravity();
        assert!((r.tension - weight).abs() < 1e-9 * weight, "tension {} vs weight {weight}", r.tension);
        for (i, a) in r.rates.as_slice()[coupled::SPEEDS..].iter().enumerate() {
            assert!(a.abs() < 1e-8, "speed {i} accelerates at {a}");
        }
    }

    /// In free space both bodies fall at g without turning, at rest or spinning slowly
    /// about a principal axis (no gyroscopic moment there).
    #[test]
    fn free_bodies_in_free_space_fall_at_g_without_turning() {
        let g = 9.81;
        let sys = crate::test_case::dissertation_system(g, false);
        let mut x = FreeState::zeros();
        x[free::SHIP_QUAT] = 1.0;
        x[free::LOAD_QUAT] = 1.0;
        x[free::LOAD_POS + 2] = -20.0;
        x[free::SHIP_OMEGA] = 0.01;
        let r = free_rates(&sys, 0.0, &x, &[], &mut []).unwrap();
        for vel in [free::SHIP_VEL, free::LOAD_VEL] {
            assert_eq!([r[vel], r[vel + 1]], [0.0, 0.0]);
            assert!((r[vel + 2] + g).abs() < 1e-12, "vertical acceleration {}", r[vel + 2]);
        }
        for omega in [free::SHIP_OMEGA, free::LOAD_OMEGA] {
            assert!(r.fixed_rows::<3>(omega).norm() < 1e-15, "angular acceleration {}", r.fixed_rows::<3>(omega));
        }
        // the ship's quaternion turns at omega / 2 about x
        assert!((r[free::SHIP_QUAT + 1] - 0.005).abs() < 1e-15);
    }
}
