//! Static start: the ship and the load at rest in equilibrium, with the load on both
//! ropes (the state just before the first failure) or on the remaining rope only.
//!
//! The ship's horizontal position and yaw stay at zero (still water exerts no
//! horizontal force and no yaw moment); heave, roll and pitch are found by Newton's
//! method on the vertical force and the two horizontal moments about the ship COG.

use crate::dynamics::{coupled, ship_wrench, CoupledState};
use crate::error::{Error, Result};
use crate::forces::ShipKinematics;
use crate::model::{System, FIRST_ROPE, REMAINING_ROPE};
use crate::newton;
use crate::rotations::{matrix_to_quat, tait_bryan_matrix};
use nalgebra::{Matrix3, Vector3};

/// Which ropes hold the load in the static state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Support {
    /// Both ropes vertical: the tandem lift before the first failure.
    BothRopes,
    /// The remaining rope only, load COG plumb below its eye.
    RemainingRope,
    /// No load: the ship alone (after the loss), for its stability; not a start state.
    ShipAlone,
}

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
struct RopePulls {
    pulls: [Vector3<f64>; 2],
    points: [Vector3<f64>; 2],
}

/// Checks that the eyes can hang vertically below the tips: equal distances.
pub fn check_tandem_geometry(sys: &System) -> Result<()> {
    let d_tips = (sys.crane_tips[1] - sys.crane_tips[0]).norm();
    let d_eyes = (sys.eyes[1] - sys.eyes[0]).norm();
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
    let w = sys.load.mass * sys.gravity;
    hang_load(&sys.crane_tips, &sys.eyes, sys.hook_length, w, ship_pos, r_es)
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
    let hook = ship_pos + r_es * sys.crane_tips[REMAINING_ROPE] - Vector3::new(0.0, 0.0, sys.hook_length);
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
    tensions[REMAINING_ROPE] = sys.load.mass * sys.gravity;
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

/// The wrench of gravity and the ship's applied forces on the ship at rest at `position`
/// with attitude `r_es` (force models' states at zero).
fn wrench_at_rest(sys: &System, position: &Vector3<f64>, r_es: &Matrix3<f64>) -> Result<crate::forces::Wrench> {
    let kin = ShipKinematics {
        time: 0.0,
        position: *position,
        rotation: *r_es,
        velocity: Vector3::zeros(),
        angular_velocity: Vector3::zeros(),
    };
    let zeros = vec![0.0; sys.n_extra];
    let mut rates = vec![0.0; sys.n_extra];
    ship_wrench(sys, &kin, &zeros, &mut rates)
}

/// Vertical force and horizontal moments (E axes, about the ship COG) on the ship at
/// rest in pose (z, roll, pitch), with the load hanging as `support` says.
fn residual(sys: &System, p: &Vector3<f64>, support: Support) -> Result<(Vector3<f64>, HangingLoad)> {
    let pos = Vector3::new(0.0, 0.0, p.x);
    let r_es = tait_bryan_matrix(p.y, p.z, 0.0);
    let (hang, pulls) = if sys.elastic() && support != Support::ShipAlone {
        hang_elastic(sys, &pos, &r_es, support)?
    } else {
        let hang = match support {
            Support::BothRopes => hang_on_both(sys, &pos, &r_es)?,
            Support::RemainingRope => hang_on_remaining(sys, &pos, &r_es)?,
            Support::ShipAlone => {
                HangingLoad { r_el: Matrix3::identity(), position: Vector3::zeros(), tensions: [0.0; 2] }
            }
        };
        let pulls = [0, 1].map(|i| Vector3::new(0.0, 0.0, -hang.tensions[i]));
        (hang, RopePulls { pulls, points: sys.crane_tips })
    };
    let w = wrench_at_rest(sys, &pos, &r_es)?;
    let mut f = w.force;
    let mut m = r_es * w.moment;
    for i in [FIRST_ROPE, REMAINING_ROPE] {
        let load = pulls.pulls[i];
        f += load;
        m += (r_es * pulls.points[i]).cross(&load);
    }
    Ok((Vector3::new(f.z, m.x, m.y), hang))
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
fn hang_elastic(
    sys: &System,
    ship_pos: &Vector3<f64>,
    r_es: &Matrix3<f64>,
    support: Support,
) -> Result<(HangingLoad, RopePulls)> {
    let ship = motion_at_rest(*ship_pos, *r_es);
    let w = sys.load.mass * sys.gravity;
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
                o.ship_point = sys.crane_tips[i];
            }
        }
        Ok(out)
    };
    let pulls_of = |f: &[crate::rope::RopeForce; 2]| RopePulls {
        pulls: [0, 1].map(|i| f[i].direction * f[i].tension),
        points: [0, 1].map(|i| f[i].ship_point),
    };
    if support == Support::RemainingRope {
        let rope = &sys.ropes[REMAINING_ROPE];
        let k = rope.hook_stiffness(sys.hook_length).unwrap_or(f64::INFINITY);
        let pull = Vector3::new(0.0, 0.0, -w);
        let d = rope.tip_compliance.map_or(Vector3::zeros(), |c| c * (r_es.transpose() * pull));
        let eye =
            ship_pos + r_es * (sys.crane_tips[REMAINING_ROPE] + d) - Vector3::new(0.0, 0.0, sys.hook_length + w / k);
        let r_el = hang_on_remaining(sys, ship_pos, r_es)?.r_el;
        let position = eye - r_el * sys.eyes[REMAINING_ROPE];
        let f = forces(&position, &r_el, &[REMAINING_ROPE])?;
        let hang = HangingLoad { r_el, position, tensions: [0.0, f[REMAINING_ROPE].tension] };
        return Ok((hang, pulls_of(&f)));
    }
    let rigid = hang_on_both(sys, ship_pos, r_es)?;
    let sag: f64 = (0..2)
        .map(|i| {
            let rope = &sys.ropes[i];
            let k = rope.hook_stiffness(sys.hook_length).unwrap_or(f64::INFINITY);
            let u = r_es.transpose() * Vector3::z();
            let tip = rope.tip_compliance.map_or(0.0, |c| u.dot(&(c * u)));
            rigid.tensions[i] * (1.0 / k + tip)
        })
        .sum::<f64>()
        / 2.0;
    let span = (sys.eyes[1] - sys.eyes[0]).norm().max(1.0);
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
            moment += (r_el * sys.eyes[i]).cross(&on_load);
        }
        Ok(nalgebra::Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z).component_div(&scale))
    };
    let steps = nalgebra::Vector6::new(1e-7, 1e-7, 1e-7, 1e-8, 1e-8, 1e-8) * sys.hook_length.max(1.0);
    // central differences for the Jacobian: an evaluation error (a rope model refusing a
    // pose) ends the solve with that error
    let mut eval = |poses: &[[f64; 6]]| -> Result<newton::Evaluated<6>> {
        let mut rs = Vec::with_capacity(poses.len());
        let mut js = Vec::with_capacity(poses.len());
        for q in poses {
            let x = nalgebra::Vector6::from(*q);
            let mut jac = [[0.0; 6]; 6];
            for c in 0..6 {
                let mut dx = nalgebra::Vector6::zeros();
                dx[c] = steps[c];
                let d = (resid(&(x + dx))? - resid(&(x - dx))?) / (2.0 * steps[c]);
                for (row, v) in jac.iter_mut().zip(d.iter()) {
                    row[c] = *v;
                }
            }
            rs.push(resid(&x)?.into());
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

/// The rotation matrix of a rotation vector (Rodrigues).
fn rotation_vector(v: &Vector3<f64>) -> Matrix3<f64> {
    let angle = v.norm();
    if angle < 1e-300 {
        return Matrix3::identity();
    }
    let kx = crate::rotations::skew(&(v / angle));
    Matrix3::identity() + kx * angle.sin() + kx * kx * (1.0 - angle.cos())
}

struct Newton<'a> {
    sys: &'a System,
    support: Support,
    scale: Vector3<f64>,
    steps: Vector3<f64>,
}

impl<'a> Newton<'a> {
    /// Scaled by the weight carried (and its lever, the cranes' reach).
    fn new(sys: &'a System, support: Support) -> Self {
        let load = if support == Support::ShipAlone { 0.0 } else { sys.load.mass };
        let weight = ((sys.ship.mass + load) * sys.gravity).max(f64::MIN_POSITIVE);
        let reach = sys.crane_tips.iter().map(|t| t.norm()).fold(1.0, f64::max);
        Newton {
            sys,
            support,
            scale: Vector3::new(weight, weight * reach, weight * reach),
            steps: Vector3::new(1e-4 * reach, 1e-6, 1e-6),
        }
    }

    fn norm(&self, r: &Vector3<f64>, free: &[usize]) -> f64 {
        free.iter().map(|&i| (r[i] / self.scale[i]).abs()).fold(0.0, f64::max)
    }

    /// Damped Newton ([`crate::newton`], the package's one) on the `free` unknowns of
    /// (heave, roll, pitch), the others held, with a finite-difference Jacobian and
    /// backtracking on the scaled residual. Returns the pose, its (unscaled) residual
    /// and whether it converged. A pose outside a force model's range counts as a worse
    /// residual; a Jacobian probe outside it ends the run unconverged (the caller then
    /// continues in heel).
    fn solve(&self, p: Vector3<f64>, free: &[usize]) -> Result<(Vector3<f64>, Vector3<f64>, bool)> {
        let scaled = |x: &Vector3<f64>| -> Option<Vector3<f64>> {
            residual(self.sys, x, self.support).ok().map(|(r, _)| r.component_div(&self.scale))
        };
        let mut eval = |poses: &[newton::Triple]| -> Result<newton::Evaluated> {
            let mut rs = Vec::with_capacity(poses.len());
            let mut js = Vec::with_capacity(poses.len());
            for q in poses {
                let x = Vector3::from(*q);
                let Some(r) = scaled(&x) else {
                    rs.push([f64::INFINITY; 3]);
                    js.push([[f64::NAN; 3]; 3]);
                    continue;
                };
                let mut jac = [[f64::NAN; 3]; 3];
                for &c in free {
                    let mut dp = Vector3::zeros();
                    dp[c] = self.steps[c];
                    if let (Some(rp), Some(rm)) = (scaled(&(x + dp)), scaled(&(x - dp))) {
                        for i in 0..3 {
                            jac[i][c] = (rp[i] - rm[i]) / (2.0 * self.steps[c]);
                        }
                    }
                }
                rs.push([r.x, r.y, r.z]);
                js.push(jac);
            }
            Ok((rs, js))
        };
        let settings = newton::Settings {
            tol: 1e-13,
            max_iter: NEWTON_ITERATIONS,
            max_step: [f64::INFINITY, 0.2, 0.2],
            halvings: 39,
            accept_worse: false,
            stall_tol: 1e-9,
        };
        // the start itself must be evaluable
        residual(self.sys, &p, self.support)?;
        let sol = newton::solve(&mut eval, &[[p.x, p.y, p.z]], free, &settings)?;
        let x = Vector3::from(sol.x[0]);
        let r = Vector3::from(sol.residual[0]).component_mul(&self.scale);
        Ok((x, r, sol.converged[0]))
    }
}

/// Static equilibrium of ship and load; returns the coupled state (remaining rope
/// vertical, everything at rest) and the rope tensions.
///
/// Newton's method from the upright pose first. Where that fails (an upright ship that
/// is unstable with its load and lolls far over), heel is continued from upright
/// towards the side the load heels it, solving heave and trim at each heel, until the
/// roll moment changes sign: the first stable equilibrium on that side, polished by
/// Newton.
pub fn static_state(sys: &System, support: Support) -> Result<(CoupledState, [f64; 2])> {
    static_state_from(sys, support, None)
}

/// The height of the ship COG [m] at which ship and load float level (roll and pitch
/// zero) with the load hanging as `support` says: a bracketed bisection over the
/// heave range of the force models that have one (a hydrostatic table), bounded by
/// [`LEVEL_ITERATIONS`]. `None` when no model bounds the heave (linear hydrostatics).
pub fn level_heave(sys: &System, support: Support) -> Result<Option<f64>> {
    let range = sys
        .forces
        .iter()
        .filter_map(|f| f.level_heave_range())
        .fold(None, |acc: Option<(f64, f64)>, r| Some(acc.map_or(r, |a| (a.0.max(r.0), a.1.min(r.1)))));
    let Some((lo, hi)) = range else { return Ok(None) };
    let lift = |z: f64| residual(sys, &Vector3::new(z, 0.0, 0.0), support).map(|(r, _)| r.x);
    let (f_lo, f_hi) = (lift(lo)?, lift(hi)?);
    let weight = (sys.ship.mass + sys.load.mass) * sys.gravity;
    if f_lo < 0.0 {
        return Err(Error::invalid(
            "hydrostatics",
            format!(
                "cannot float ship and load level: at the deepest heave of the table (ship COG at z = {lo:.3} m) \
                 the net upward force is {f_lo:.4e} N for a weight of {weight:.4e} N; extend the table's heave range \
                 or check the masses"
            ),
        ));
    }
    if f_hi > 0.0 {
        return Err(Error::invalid(
            "hydrostatics",
            format!(
                "cannot float ship and load level within the table: at its highest heave (ship COG at z = {hi:.3} m) \
                 the net upward force is still {f_hi:.4e} N for a weight of {weight:.4e} N; extend the table's heave \
                 range or check the masses"
            ),
        ));
    }
    bisect_decreasing(lift, lo, hi, "the level floating heave of ship and load (bisection)").map(Some)
}

/// The net vertical force and moments `(Fz, Mx, My)` on a floating body with vertical
/// point weights, about the reference point in the yaw-aligned axes (the equilibria of
/// `lossofload.hydrostatics.equilibrium`, whose Newton is [`newton::solve`]):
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

/// The bound of each Newton run of the static start (every iteration ends in a
/// backtracking line search of at most 40 halvings).
pub const NEWTON_ITERATIONS: usize = 100;

/// The bound of the level-heave bisection (it halves a bracket of a table's range).
pub const LEVEL_ITERATIONS: usize = 200;

/// [`static_state`] with Newton's start pose `(heave of the ship COG, roll, pitch)`;
/// `None`: from the level floating heave ([`level_heave`]).
pub fn static_state_from(
    sys: &System,
    support: Support,
    start: Option<Vector3<f64>>,
) -> Result<(CoupledState, [f64; 2])> {
    if support == Support::ShipAlone {
        return Err(Error::invalid("support", "ShipAlone has no coupled state (there is no load on a rope)"));
    }
    if sys.elastic() {
        return Err(Error::invalid(
            "ropes",
            "are elastic: their static state is a hanging state of two free bodies (static_state_elastic)",
        ));
    }
    let p = static_pose(sys, support, start)?;
    let (_, hang) = residual(sys, &p, support)?;
    let r_es = tait_bryan_matrix(p.y, p.z, 0.0);
    // Remaining rope vertical: R_SR e_z = R_ES^T e_z (eq. 2.10, third column).
    let d = r_es.transpose() * Vector3::z();
    let alpha = (-d.y).clamp(-1.0, 1.0).asin();
    let beta = d.x.atan2(d.z);
    let mut x = CoupledState::zeros();
    x[coupled::SHIP_POS + 2] = p.x;
    x.fixed_rows_mut::<4>(coupled::SHIP_QUAT).copy_from_slice(&matrix_to_quat(&r_es));
    x[coupled::ROPE] = alpha;
    x[coupled::ROPE + 1] = beta;
    x.fixed_rows_mut::<4>(coupled::LOAD_QUAT).copy_from_slice(&matrix_to_quat(&hang.r_el));
    Ok((x, hang.tensions))
}

/// Static equilibrium with elastic ropes: ship and load at rest, the ropes stretched and
/// the tips deflected ([`crate::rope`]); the hanging state (ship and load as free bodies,
/// layout `dynamics::free`) and the rope tensions.
pub fn static_state_elastic(
    sys: &System,
    support: Support,
    start: Option<Vector3<f64>>,
) -> Result<(crate::dynamics::FreeState, [f64; 2])> {
    if support == Support::ShipAlone {
        return Err(Error::invalid("support", "ShipAlone has no hanging state (there is no load on a rope)"));
    }
    if !sys.elastic() {
        return Err(Error::invalid("ropes", "are rigid: their static state is a coupled state (static_state)"));
    }
    let p = static_pose(sys, support, start)?;
    let (_, hang) = residual(sys, &p, support)?;
    Ok((free_state_at_rest(&p, &hang.position, &hang.r_el), hang.tensions))
}

/// A free state at rest: the ship in `pose` (heave of the COG, roll, pitch; at x = y = 0,
/// no yaw), the load at `load_position` with attitude `r_el`.
pub fn free_state_at_rest(
    pose: &Vector3<f64>,
    load_position: &Vector3<f64>,
    r_el: &Matrix3<f64>,
) -> crate::dynamics::FreeState {
    use crate::dynamics::free;
    let mut x = crate::dynamics::FreeState::zeros();
    x[free::SHIP_POS + 2] = pose.x;
    x.fixed_rows_mut::<4>(free::SHIP_QUAT).copy_from_slice(&matrix_to_quat(&tait_bryan_matrix(pose.y, pose.z, 0.0)));
    x.fixed_rows_mut::<3>(free::LOAD_POS).copy_from(load_position);
    x.fixed_rows_mut::<4>(free::LOAD_QUAT).copy_from_slice(&matrix_to_quat(r_el));
    x
}

/// The start of a run (both ropes holding, at rest): the coupled static state for rigid
/// ropes, the hanging one for elastic ropes.
pub fn start_mech(sys: &System) -> Result<crate::stepper::Mech> {
    Ok(if sys.elastic() {
        crate::stepper::Mech::Hanging(static_state_elastic(sys, Support::BothRopes, None)?.0)
    } else {
        crate::stepper::Mech::Coupled(static_state(sys, Support::BothRopes)?.0)
    })
}

/// The ship's pose (heave of the COG, roll, pitch) at rest in static equilibrium.
pub fn static_pose(sys: &System, support: Support, start: Option<Vector3<f64>>) -> Result<Vector3<f64>> {
    if support == Support::BothRopes {
        check_tandem_geometry(sys)?;
    }
    let start = match start {
        Some(s) => s,
        None => Vector3::new(level_heave(sys, support)?.unwrap_or(0.0), 0.0, 0.0),
    };
    let newton = Newton::new(sys, support);
    let all = [0, 1, 2];
    let (mut p, mut r, mut converged) = newton.solve(start, &all)?;
    if !converged {
        // Heel continuation in 1 deg steps towards the heeling side.
        let (hp, r0, _) = newton.solve(Vector3::new(start.x, 0.0, start.z), &[0, 2])?;
        let side = if r0.y < 0.0 { -1.0 } else { 1.0 };
        let mut prev = (hp, r0.y);
        for k in 1..=180 {
            let mut guess = prev.0;
            guess.y = side * (k as f64).to_radians();
            let Ok((q, rq, true)) = newton.solve(guess, &[0, 2]) else { break };
            if rq.y.signum() != prev.1.signum() {
                let (q2, r2, ok2) = newton.solve(if rq.y.abs() < prev.1.abs() { q } else { prev.0 }, &all)?;
                p = q2;
                r = r2;
                converged = ok2;
                break;
            }
            prev = (q, rq.y);
        }
    }
    if !converged {
        return Err(Error::NotConverged {
            solve: "the static equilibrium of ship and load (Newton from the level floating pose, then heel \
                    continuation in 1 deg steps to 180 deg)"
                .into(),
            iterations: NEWTON_ITERATIONS,
            detail: format!(
                "scaled residual {:.2e} at heave {:.4} m, roll {:.3} deg, pitch {:.3} deg; check that the hull can \
                 carry ship and load, and the COG and crane positions",
                newton.norm(&r, &all),
                p.x,
                p.y.to_degrees(),
                p.z.to_degrees()
            ),
        });
    }
    Ok(p)
}

/// The floor of the ship's potential energy at fixed roll, for the early stop of a sweep
/// (`sweep.rs`): at each of `rolls` (ascending) the least potential energy of the ship
/// alone (gravity and its conservative force models, [`crate::dynamics::ship_potential`])
/// over heave and pitch, where the vertical force and the pitch moment vanish (Newton on
/// heave and pitch with the roll held, continued outwards from the free-floating
/// equilibrium, each roll from the last). None from the first roll outwards where that
/// does not converge or the potential is not whole (a table's range). Also the potential
/// at the equilibrium. A local minimum over the heave and pitch reached by continuation:
/// the global one within the table's range for a ship with one upright equilibrium.
pub fn roll_energy_floor(sys: &System, rolls: &[f64]) -> Result<(f64, Vec<Option<f64>>)> {
    let (u_min, _, found) = roll_energy_floor_poses(sys, rolls)?;
    Ok((u_min, found.into_iter().map(|f| f.map(|(u, _)| u)).collect()))
}

/// The floor's poses: [`roll_energy_floor`] with the free-floating equilibrium's pose and
/// the pose of each floor value (heave of the COG, roll, pitch).
pub type FloorPoses = (f64, Vector3<f64>, Vec<Option<(f64, Vector3<f64>)>>);

/// [`roll_energy_floor`] with the poses ([`FloorPoses`]).
pub fn roll_energy_floor_poses(sys: &System, rolls: &[f64]) -> Result<FloorPoses> {
    let potential = |p: &Vector3<f64>| -> Option<f64> {
        let kin = ShipKinematics {
            time: 0.0,
            position: Vector3::new(0.0, 0.0, p.x),
            rotation: tait_bryan_matrix(p.y, p.z, 0.0),
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
        };
        let (u, whole) = crate::dynamics::ship_potential(sys, &kin);
        whole.then_some(u)
    };
    let eq = static_pose(sys, Support::ShipAlone, None)?;
    let u_min = potential(&eq).ok_or_else(|| {
        Error::invalid("early stop", "the ship's potential energy is not whole at its free-floating equilibrium")
    })?;
    let newton = Newton::new(sys, Support::ShipAlone);
    let mut out = vec![None; rolls.len()];
    let split = rolls.partition_point(|&r| r < eq.y);
    let up: Vec<usize> = (split..rolls.len()).collect();
    let down: Vec<usize> = (0..split).rev().collect();
    for side in [up, down] {
        let mut guess = eq;
        for i in side {
            guess.y = rolls[i];
            let Ok((p, _, true)) = newton.solve(guess, &[0, 2]) else { break };
            let Some(u) = potential(&p) else { break };
            out[i] = Some((u, p));
            guess = p;
        }
    }
    Ok((u_min, eq, out))
}

/// The hydrostatic stiffness and GM at a static state ([`metacentric_height`]).
#[derive(Debug, Clone, Copy)]
pub struct Stability {
    /// Metacentric height [m] (docs/conventions.md, "GM of a loading condition").
    pub gm: f64,
    /// Stiffness `K = -dQ/d(z, roll, pitch)` of the ship's applied forces about its COG
    /// (symmetrised), rows/columns heave, roll, pitch [N/m, N, N m].
    pub stiffness: Matrix3<f64>,
    /// `max |K - K^T| / max |K|` before symmetrising: large where the hydrostatics are not smooth.
    pub asymmetry: f64,
    /// The static pose (heave of the COG, roll, pitch) it was taken at.
    pub pose: Vector3<f64>,
}

/// GM at the static state with the load as `support` says (or the ship alone): the roll
/// stiffness about the ship COG with heave and pitch free (Schur complement of the 3x3
/// stiffness of the ship's applied forces, by central differences), minus the upsetting
/// moment of the suspended load (rope tensions times the tip heights above the COG, ship
/// axes), over the total weight. For an upright ship: KM - KG with the load's weight at
/// the tip height.
pub fn metacentric_height(sys: &System, support: Support) -> Result<Stability> {
    let p = static_pose(sys, support, None)?;
    let (_, hang) = residual(sys, &p, support)?;
    // generalized forces of the ship's applied forces (gravity on the ship has no moment)
    let q = |x: &Vector3<f64>| -> Result<Vector3<f64>> {
        let r_es = tait_bryan_matrix(x.y, x.z, 0.0);
        let w = wrench_at_rest(sys, &Vector3::new(0.0, 0.0, x.x), &r_es)?;
        let m = r_es * w.moment;
        // roll turns about Ry(pitch) e_x, pitch about e_y (E axes, yaw zero)
        let (sp, cp) = x.z.sin_cos();
        Ok(Vector3::new(w.force.z, cp * m.x - sp * m.z, m.y))
    };
    let reach = sys.crane_tips.iter().map(|t| t.norm()).fold(1.0, f64::max);
    let steps = [1e-4 * reach, 1e-5, 1e-5];
    let mut k = Matrix3::zeros();
    for (c, &h) in steps.iter().enumerate() {
        let mut dp = Vector3::zeros();
        dp[c] = h;
        let col = -(q(&(p + dp))? - q(&(p - dp))?) / (2.0 * h);
        k.set_column(c, &col);
    }
    let asymmetry = (k - k.transpose()).abs().max() / k.abs().max().max(f64::MIN_POSITIVE);
    let k = 0.5 * (k + k.transpose());
    let free = nalgebra::Matrix2::new(k[(0, 0)], k[(0, 2)], k[(2, 0)], k[(2, 2)]);
    let coupling = nalgebra::Vector2::new(k[(0, 1)], k[(2, 1)]);
    let solved = free.lu().solve(&coupling).ok_or_else(|| {
        Error::Numerical("the heave-pitch hydrostatic stiffness is singular: no GM with heave and pitch free".into())
    })?;
    let k44 = k[(1, 1)] - coupling.dot(&solved);
    let upsetting: f64 = hang.tensions.iter().zip(&sys.crane_tips).map(|(t, tip)| t * tip.z).sum();
    let load = if support == Support::ShipAlone { 0.0 } else { sys.load.mass };
    let weight = (sys.ship.mass + load) * sys.gravity;
    if weight.is_nan() || weight <= 0.0 {
        return Err(Error::invalid("gravity", "must be positive for a GM"));
    }
    Ok(Stability { gm: (k44 - upsetting) / weight, stiffness: k, asymmetry, pose: p })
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
