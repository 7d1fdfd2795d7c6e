//! The load hanging at rest below the ship: on both vertical rigid ropes or the
//! remaining one ([`hang_load`], [`hang_on_both`], [`hang_on_remaining`]), and on
//! stretched elastic ropes with deflected tips (by the package's damped Newton on the
//! load's six balance equations). The static start ([`crate::statics`]) places the ship,
//! these functions the load below it.

use crate::error::{Error, Result};
use crate::model::{System, FIRST_ROPE, REMAINING_ROPE};
use crate::newton;
use crate::rotations::rotation_vector;
use crate::statics::Support;
use nalgebra::{Matrix3, Vector3};

/// A load hanging at rest: its attitude, COG, and the tension in each rope.
#[derive(Debug, Clone, Copy)]
pub struct HangingLoad {
    pub r_el: Matrix3<f64>,
    pub position: Vector3<f64>,
    pub tensions: [f64; 2],
}

/// What the hanging load does to the ship at rest: each rope's pull on the ship (E
/// axes) and where it acts (ship axes from the ship COG): vertical at the tips for rigid
/// ropes, along the stretched rope at the deflected tip for elastic ones.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RopePulls {
    pub(crate) pulls: [Vector3<f64>; 2],
    pub(crate) points: [Vector3<f64>; 2],
}

/// Checks that the eyes can hang vertically below the tips: equal distances.
pub fn check_tandem_geometry(sys: &System) -> Result<()> {
    let d_tips = (sys.crane_tips()[1] - sys.crane_tips()[0]).norm();
    let d_eyes = (sys.eyes()[1] - sys.eyes()[0]).norm();
    if (d_tips - d_eyes).abs() > 1e-6 * d_tips.max(1.0) {
        return Err(Error::invalid(
            "crane_tips and eyes",
            format!(
                "do not let both ropes hang vertically: the crane tips are {d_tips:.6} m apart but the eyes {d_eyes:.6} m"
            ),
        ));
    }
    if d_tips < 1e-9 {
        return Err(Error::invalid("crane_tips", "must not coincide (the two crane tips coincide)"));
    }
    // Both ropes pull (the load COG lies between them in plan) with the ship upright.
    hang_on_both(sys, &Vector3::zeros(), &Matrix3::identity()).map(|_| ())
}

fn orthonormal_frame(a: &Vector3<f64>, c: &Vector3<f64>) -> Matrix3<f64> {
    let b = a.cross(c);
    Matrix3::from_columns(&[*a, *c, b])
}

fn any_perpendicular(a: &Vector3<f64>) -> Vector3<f64> {
    let t = if a.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    (t - a * a.dot(&t)).normalize()
}

/// The load on both vertical ropes below the tips of a ship in pose (position, R_ES).
pub fn hang_on_both(sys: &System, ship_pos: &Vector3<f64>, r_es: &Matrix3<f64>) -> Result<HangingLoad> {
    let w = sys.load().mass() * sys.gravity();
    hang_load(sys.crane_tips(), sys.eyes(), sys.hook_length(), w, ship_pos, r_es)
}

/// The load of weight `weight` [N] hanging at rest on both vertical ropes of length
/// `hook_length` from `crane_tips` (ship axes from the ship COG) by its `eyes` (load
/// axes from the load COG), the ship at `ship_pos` with attitude `r_es`: the geometry of
/// [`hang_on_both`] without a system (the loading condition and configuration maps use it).
pub fn hang_load(
    crane_tips: &[Vector3<f64>; 2],
    eyes: &[Vector3<f64>; 2],
    hook_length: f64,
    weight: f64,
    ship_pos: &Vector3<f64>,
    r_es: &Matrix3<f64>,
) -> Result<HangingLoad> {
    let l = hook_length;
    let tip = |i: usize| ship_pos + r_es * crane_tips[i];
    let hook = |i: usize| tip(i) - Vector3::new(0.0, 0.0, l);
    let a_e = (hook(1) - hook(0)).normalize();
    let e = eyes;
    let a_l = (e[1] - e[0]).normalize();
    let down = Vector3::new(0.0, 0.0, -1.0);
    let c_e = down - a_e * a_e.dot(&down);
    if c_e.norm() < 1e-9 {
        return Err(Error::invalid(
            "crane_tips",
            "are vertically above each other at the static start: the load's attitude is undetermined",
        ));
    }
    let c_e = c_e.normalize();
    // Perpendicular from the eye line to the COG, load axes; the COG hangs below the line.
    let g_from_e0 = -e[0];
    let c_l = g_from_e0 - a_l * a_l.dot(&g_from_e0);
    let c_l = if c_l.norm() > 1e-12 * a_l.norm().max(1.0) { c_l.normalize() } else { any_perpendicular(&a_l) };
    let r_el = orthonormal_frame(&a_e, &c_e) * orthonormal_frame(&a_l, &c_l).transpose();
    let position = hook(0) + r_el * g_from_e0;
    // Share of the weight on each rope from the moment balance along the eye line.
    let span = (hook(1) - hook(0)).xy().norm();
    let s = (position - hook(0)).xy().dot(&(hook(1) - hook(0)).xy()) / (span * span);
    if !(-1e-12..=1.0 + 1e-12).contains(&s) {
        return Err(Error::invalid(
            "eyes",
            format!("place the load COG outside the two ropes in plan (share {s:.4}): one rope would push"),
        ));
    }
    Ok(HangingLoad { r_el, position, tensions: [(1.0 - s) * weight, s * weight] })
}

/// The load on the remaining rope only, COG plumb below the remaining eye. Its
/// attitude is the both-ropes attitude turned by the shortest arc about the eye.
pub fn hang_on_remaining(sys: &System, ship_pos: &Vector3<f64>, r_es: &Matrix3<f64>) -> Result<HangingLoad> {
    let both = hang_on_both(sys, ship_pos, r_es).map(|h| h.r_el).unwrap_or_else(|_| *r_es);
    let hook = ship_pos + r_es * sys.crane_tips()[REMAINING_ROPE] - Vector3::new(0.0, 0.0, sys.hook_length());
    let r_hl = sys.r_hook_load();
    let d = r_hl.norm();
    let r_el = if d < 1e-12 {
        both
    } else {
        let from = (both * r_hl) / d;
        let to = Vector3::new(0.0, 0.0, -1.0);
        shortest_arc(&from, &to) * both
    };
    let mut tensions = [0.0; 2];
    tensions[REMAINING_ROPE] = sys.load().mass() * sys.gravity();
    Ok(HangingLoad { r_el, position: hook + r_el * r_hl, tensions })
}

fn shortest_arc(from: &Vector3<f64>, to: &Vector3<f64>) -> Matrix3<f64> {
    let axis = from.cross(to);
    let s = axis.norm();
    let c = from.dot(to);
    if s < 1e-14 {
        if c > 0.0 {
            return Matrix3::identity();
        }
        let p = any_perpendicular(from);
        return 2.0 * p * p.transpose() - Matrix3::identity();
    }
    let k = axis / s;
    let kx = crate::rotations::skew(&k);
    Matrix3::identity() + kx * s + kx * kx * (1.0 - c)
}

/// The bound of the Newton iteration for the load hanging on two elastic ropes.
pub const ELASTIC_HANG_ITERATIONS: usize = 60;

fn motion_at_rest(position: Vector3<f64>, rotation: Matrix3<f64>) -> crate::rope::BodyMotion {
    crate::rope::BodyMotion { position, rotation, velocity: Vector3::zeros(), omega: Vector3::zeros() }
}

/// The load at rest on elastic ropes below a ship at rest in pose (position, R_ES):
/// stretched ropes and deflected tips ([`crate::rope`]). On the remaining rope alone in
/// closed form (eye plumb below the deflected tip, COG plumb below the eye); on both by
/// the package's damped Newton ([`crate::newton`]) on the load's six equilibrium
/// equations (force and moment, central-difference Jacobian, bounded by
/// [`ELASTIC_HANG_ITERATIONS`]) from the rigid hang lowered by the mean static stretch.
pub(crate) fn hang_elastic(
    sys: &System,
    ship_pos: &Vector3<f64>,
    r_es: &Matrix3<f64>,
    support: Support,
) -> Result<(HangingLoad, RopePulls)> {
    let ship = motion_at_rest(*ship_pos, *r_es);
    let w = sys.load().mass() * sys.gravity();
    let forces = |pos: &Vector3<f64>, r_el: &Matrix3<f64>, ropes: &[usize]| -> Result<[crate::rope::RopeForce; 2]> {
        let load = motion_at_rest(*pos, *r_el);
        let mut out = [crate::rope::RopeForce {
            tension: 0.0,
            stretch: f64::NAN,
            direction: Vector3::zeros(),
            tip_deflection: Vector3::zeros(),
            ship_point: Vector3::zeros(),
            strain_energy: 0.0,
        }; 2];
        for &i in ropes {
            out[i] = crate::rope::rope_force(sys, i, &ship, &load)?;
        }
        for (i, o) in out.iter_mut().enumerate() {
            if !ropes.contains(&i) {
                o.ship_point = sys.crane_tips()[i];
            }
        }
        Ok(out)
    };
    let pulls_of = |f: &[crate::rope::RopeForce; 2]| RopePulls {
        pulls: [0, 1].map(|i| f[i].direction * f[i].tension),
        points: [0, 1].map(|i| f[i].ship_point),
    };
    if support == Support::RemainingRope {
        let rope = &sys.ropes()[REMAINING_ROPE];
        let k = rope.hook_stiffness(sys.hook_length()).unwrap_or(f64::INFINITY);
        let pull = Vector3::new(0.0, 0.0, -w);
        let d = rope.tip_compliance.map_or(Vector3::zeros(), |c| c * (r_es.transpose() * pull));
        let eye = ship_pos + r_es * (sys.crane_tips()[REMAINING_ROPE] + d)
            - Vector3::new(0.0, 0.0, sys.hook_length() + w / k);
        let r_el = hang_on_remaining(sys, ship_pos, r_es)?.r_el;
        let position = eye - r_el * sys.eyes()[REMAINING_ROPE];
        let f = forces(&position, &r_el, &[REMAINING_ROPE])?;
        let hang = HangingLoad { r_el, position, tensions: [0.0, f[REMAINING_ROPE].tension] };
        return Ok((hang, pulls_of(&f)));
    }
    let rigid = hang_on_both(sys, ship_pos, r_es)?;
    let sag: f64 = (0..2)
        .map(|i| {
            let rope = &sys.ropes()[i];
            let k = rope.hook_stiffness(sys.hook_length()).unwrap_or(f64::INFINITY);
            let u = r_es.transpose() * Vector3::z();
            let tip = rope.tip_compliance.map_or(0.0, |c| u.dot(&(c * u)));
            rigid.tensions[i] * (1.0 / k + tip)
        })
        .sum::<f64>()
        / 2.0;
    let span = (sys.eyes()[1] - sys.eyes()[0]).norm().max(1.0);
    let scale = nalgebra::Vector6::new(w, w, w, w * span, w * span, w * span);
    let resid = |x: &nalgebra::Vector6<f64>| -> Result<nalgebra::Vector6<f64>> {
        let pos = rigid.position + Vector3::new(x[0], x[1], x[2]);
        let r_el = rotation_vector(&Vector3::new(x[3], x[4], x[5])) * rigid.r_el;
        let f = forces(&pos, &r_el, &[FIRST_ROPE, REMAINING_ROPE])?;
        let mut force = Vector3::new(0.0, 0.0, -w);
        let mut moment = Vector3::zeros();
        for i in 0..2 {
            let on_load = -(f[i].direction * f[i].tension);
            force += on_load;
            moment += (r_el * sys.eyes()[i]).cross(&on_load);
        }
        Ok(nalgebra::Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z).component_div(&scale))
    };
    let steps = nalgebra::Vector6::new(1e-7, 1e-7, 1e-7, 1e-8, 1e-8, 1e-8) * sys.hook_length().max(1.0);
    // central differences for the Jacobian: an evaluation error (a rope model refusing a
    // pose) ends the solve with that error
    let mut eval = |poses: &[[f64; 6]]| -> Result<newton::Evaluated<6>> {
        let mut rs = Vec::with_capacity(poses.len());
        let mut js = Vec::with_capacity(poses.len());
        let mut probe = |p: &[f64; 6]| resid(&nalgebra::Vector6::from(*p)).map(|r| Some(r.into()));
        for q in poses {
            let jac = newton::central_jacobian(&mut probe, q, &steps.into(), &[0, 1, 2, 3, 4, 5])?;
            rs.push(resid(&nalgebra::Vector6::from(*q))?.into());
            js.push(jac);
        }
        Ok((rs, js))
    };
    let settings = newton::Settings {
        tol: 1e-12,
        max_iter: ELASTIC_HANG_ITERATIONS,
        max_step: [f64::INFINITY; 6],
        halvings: 29,
        accept_worse: false,
        stall_tol: 1e-9,
    };
    let sol = newton::solve(&mut eval, &[[0.0, 0.0, -sag, 0.0, 0.0, 0.0]], &[0, 1, 2, 3, 4, 5], &settings)?;
    let (x, r) = (sol.x[0], sol.residual[0]);
    if !sol.converged[0] {
        return Err(Error::NotConverged {
            solve: "the load hanging on two elastic ropes (static start)".into(),
            iterations: ELASTIC_HANG_ITERATIONS,
            detail: format!(
                "scaled residual {:.2e}; check ea, falls and tip_stiffness",
                r.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
            ),
        });
    }
    let position = rigid.position + Vector3::new(x[0], x[1], x[2]);
    let r_el = rotation_vector(&Vector3::new(x[3], x[4], x[5])) * rigid.r_el;
    let f = forces(&position, &r_el, &[FIRST_ROPE, REMAINING_ROPE])?;
    let hang = HangingLoad { r_el, position, tensions: [f[0].tension, f[1].tension] };
    Ok((hang, pulls_of(&f)))
}
