//! The elastic rope as a force element between the crane tip (ship) and the lifting
//! eye (load), in series with a compliant crane tip. Conventions: `docs/conventions.md`
//! ("Elastic ropes and crane tips").
//!
//! - Hook stiffness `k = falls EA / L` ([`crate::model::Rope::hook_stiffness`]), L the
//!   suspended length (`System::hook_length`), the unstretched length of every part.
//! - One-sided: with the stretch `e = l - L` (l the distance from the deflected tip to
//!   the eye) the tension is `T = max(0, k e + c de0/dt)` for `e > 0`, else 0: a slack
//!   rope carries nothing and damping never pulls. The damper spans the undeflected tip
//!   to the eye (`e0` its stretch rate), in parallel with the rope-and-tip series; with
//!   a rigid tip that is the rope's own stretch rate.
//! - Massless tip: its deflection `d` (ship axes) solves `K_tip d = T(d) u(d)`, u the
//!   unit vector from the deflected tip to the eye (without damping: the minimiser of
//!   the convex `d^T K d / 2 + k max(0, |q - d| - L)^2 / 2`, q the eye from the
//!   undeflected tip), solved exactly as one equation in T ([`tip_equilibrium`]) from
//!   the series estimate `1/k_eff = 1/k + u^T K^-1 u`, bounded by [`TIP_ITERATIONS`].
//! - Strain energy `k e_+^2 / 2 + d^T K d / 2` (the potential of the undamped element).

use crate::error::{Error, Result};
use crate::model::System;
use nalgebra::{Matrix3, Vector3};

/// The bound of the tip-deflection Newton iteration.
pub const TIP_ITERATIONS: usize = 50;

/// Pose and velocity of a rigid body: COG in E, `R` (body to E), COG velocity in E,
/// angular velocity in body axes.
#[derive(Debug, Clone, Copy)]
pub struct BodyMotion {
    pub position: Vector3<f64>,
    pub rotation: Matrix3<f64>,
    pub velocity: Vector3<f64>,
    pub omega: Vector3<f64>,
}

/// What an elastic rope does in one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RopeForce {
    /// Tension [N], >= 0.
    pub tension: f64,
    /// Stretch `l - L` [m] (negative: slack by that much).
    pub stretch: f64,
    /// Unit vector from the (deflected) crane tip to the eye, E axes.
    pub direction: Vector3<f64>,
    /// Tip deflection [m], ship axes.
    pub tip_deflection: Vector3<f64>,
    /// Where the rope pulls on the ship: the deflected tip, ship axes from the ship COG.
    pub ship_point: Vector3<f64>,
    /// Rope plus tip strain energy [J].
    pub strain_energy: f64,
}

impl RopeForce {
    /// The rope carries nothing.
    pub fn slack(&self) -> bool {
        self.tension == 0.0
    }
}

/// Rope `i` of an elastic system between ship and load in these motions.
pub fn rope_force(sys: &System, i: usize, ship: &BodyMotion, load: &BodyMotion) -> Result<RopeForce> {
    let rope = &sys.ropes()[i];
    let k = rope
        .hook_stiffness(sys.hook_length())
        .ok_or_else(|| Error::Numerical(format!("internal: rope {i} is rigid, not a force element")))?;
    let l0 = sys.hook_length();
    let tip = sys.crane_tips()[i];
    let eye_body = sys.eyes()[i];
    let eye = load.position + load.rotation * eye_body;
    // eye from the undeflected tip, ship axes
    let q = ship.rotation.transpose() * (eye - ship.position) - tip;
    let q_len = q.norm();
    let damping_force = if rope.damping > 0.0 && q_len > 0.0 {
        let v_tip = ship.velocity + ship.rotation * ship.omega.cross(&tip);
        let v_eye = load.velocity + load.rotation * load.omega.cross(&eye_body);
        rope.damping * (ship.rotation * (q / q_len)).dot(&(v_eye - v_tip))
    } else {
        0.0
    };
    let tension_of = |len: f64| if len > l0 { (k * (len - l0) + damping_force).max(0.0) } else { 0.0 };
    let (tension, d) = match rope.tip_compliance {
        Some(c) => tip_equilibrium(i, &q, &c, k, l0, &tension_of)?,
        None => (tension_of(q_len), Vector3::zeros()),
    };
    let r = q - d;
    let len = r.norm();
    let stretch = len - l0;
    let tip_energy = rope.tip_stiffness.map_or(0.0, |kt| 0.5 * d.dot(&(kt * d)));
    let direction = if len > 0.0 { ship.rotation * (r / len) } else { Vector3::zeros() };
    Ok(RopeForce {
        tension,
        stretch,
        direction,
        tip_deflection: d,
        ship_point: tip + d,
        strain_energy: 0.5 * k * stretch.max(0.0).powi(2) + tip_energy,
    })
}

/// The massless tip's equilibrium `K d = T u(d)`, T the rope's tension law at the
/// length `|q - d|`, solved as one equation in T: for a given T the deflection `d(T)`
/// follows by fixed-point iteration (a contraction while the deflection is small
/// against the rope), and `h(T) = T - T_law(|q - d(T)|)` increases with T from
/// `h(0) <= 0`, so a bracketed Newton iteration (slope `1 + k u^T C u`, bisection where
/// it leaves the bracket) finds its root; where the law jumps (damping at the onset of
/// stretch) the root is where the rope is just taut. Returns (T, d).
fn tip_equilibrium(
    i: usize,
    q: &Vector3<f64>,
    c: &Matrix3<f64>,
    k: f64,
    l0: f64,
    tension_of: &dyn Fn(f64) -> f64,
) -> Result<(f64, Vector3<f64>)> {
    let q_len = q.norm();
    let t_hi0 = tension_of(q_len);
    if t_hi0 == 0.0 {
        return Ok((0.0, Vector3::zeros()));
    }
    let deflection = |t: f64| -> Result<Vector3<f64>> {
        let mut d = c * (q / q_len) * t;
        for _ in 0..TIP_ITERATIONS {
            let r = q - d;
            let next = c * (r / r.norm()) * t;
            let change = (next - d).norm();
            d = next;
            if change <= 1e-15 * (d.norm() + 1e-3 * l0) {
                return Ok(d);
            }
        }
        Err(Error::NotConverged {
            solve: format!("the deflection of crane tip {i}"),
            iterations: TIP_ITERATIONS,
            detail: format!("tension {t:.6e} N: the tip deflects too far against the rope; check tip_stiffness[{i}]"),
        })
    };
    let u0 = q / q_len;
    let slope = 1.0 + k * u0.dot(&(c * u0));
    let (mut lo, mut hi) = (0.0, t_hi0);
    let mut t = t_hi0 / slope; // the series estimate
    for _ in 0..TIP_ITERATIONS * 4 {
        let d = deflection(t)?;
        let h = t - tension_of((q - d).norm());
        if h > 0.0 {
            hi = t;
        } else {
            lo = t;
        }
        if h.abs() <= 1e-14 * t_hi0 || hi - lo <= 1e-15 * t_hi0 {
            return Ok((t, d));
        }
        let newton = t - h / slope;
        t = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
    }
    Err(Error::NotConverged {
        solve: format!("the tension of rope {i} against its compliant tip"),
        iterations: TIP_ITERATIONS * 4,
        detail: format!("bracket [{lo:.6e}, {hi:.6e}] N"),
    })
}

/// The axial angular frequency [rad/s] of rope `i` at a state where it hangs along the
/// E z axis: `sqrt(k_eff / m_eff)`, `1/k_eff = 1/k + u^T K_tip^-1 u` (series), and
/// `1/m_eff` the inverse masses of load and ship at the eye and tip along the rope
/// (translation and rotation, the ship with its added mass). RK4's step limit is
/// `dt < MAX_DT_TIMES_RATE / omega`.
pub fn axial_frequency(sys: &System, i: usize, ship_rotation: &Matrix3<f64>, load_rotation: &Matrix3<f64>) -> f64 {
    let rope = &sys.ropes()[i];
    let Some(k) = rope.hook_stiffness(sys.hook_length()) else { return 0.0 };
    let u_e = Vector3::z();
    let u_s = ship_rotation.transpose() * u_e;
    let k_eff = rope.tip_compliance.map_or(k, |c| 1.0 / (1.0 / k + u_s.dot(&(c * u_s))));
    let u_l = load_rotation.transpose() * u_e;
    let arm_l = sys.eyes()[i].cross(&u_l);
    let inv_load = 1.0 / sys.load().mass() + arm_l.dot(&(sys.load().inertia_inv() * arm_l));
    let arm_s = sys.crane_tips()[i].cross(&u_s);
    let g = nalgebra::Vector6::new(u_s.x, u_s.y, u_s.z, arm_s.x, arm_s.y, arm_s.z);
    let inv_ship = g.dot(&(sys.ship_mass_body_inv() * g));
    (k_eff * (inv_load + inv_ship)).sqrt()
}
