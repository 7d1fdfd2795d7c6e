//! Static start: the ship and the load at rest in equilibrium, with the load on both
//! ropes (the state just before the first failure) or on the remaining rope only.
//!
//! The ship's horizontal position and yaw stay at zero (still water exerts no
//! horizontal force and no yaw moment); heave, roll and pitch are found by Newton's
//! method on the vertical force and the two horizontal moments about the ship COG.

use crate::dynamics::{coupled, ship_wrench, CoupledState};
use crate::error::{Error, Result};
use crate::forces::ShipKinematics;
use crate::hang::{check_tandem_geometry, hang_elastic, hang_on_both, hang_on_remaining, HangingLoad, RopePulls};
use crate::model::{System, FIRST_ROPE, REMAINING_ROPE};
use crate::newton;
use crate::roots::bisect_decreasing;
use crate::rotations::{matrix_to_quat, tait_bryan_matrix};
use nalgebra::{Matrix3, Vector3};

/// Which ropes hold the load in the static state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Support {
    /// Both ropes vertical: the tandem lift before the first failure.
    BothRopes,
    /// The remaining rope only, load COG plumb below its eye.
    RemainingRope,
    /// No load: the ship alone (after the loss), for its stability, and the start of a
    /// free run of the ship alone ([`ship_alone_state`]).
    ShipAlone,
}

/// The wrench of gravity and the ship's applied forces on the ship at rest at `position`
/// with attitude `r_es` (force models' states at zero).
pub(crate) fn wrench_at_rest(
    sys: &System,
    position: &Vector3<f64>,
    r_es: &Matrix3<f64>,
) -> Result<crate::forces::Wrench> {
    let kin = ShipKinematics {
        time: 0.0,
        position: *position,
        rotation: *r_es,
        velocity: Vector3::zeros(),
        angular_velocity: Vector3::zeros(),
    };
    let zeros = vec![0.0; sys.n_extra()];
    let mut rates = vec![0.0; sys.n_extra()];
    ship_wrench(sys, &kin, &zeros, &mut rates)
}

/// Vertical force and horizontal moments (E axes, about the ship COG) on the ship at
/// rest in pose (z, roll, pitch), with the load hanging as `support` says.
pub(crate) fn residual(sys: &System, p: &Vector3<f64>, support: Support) -> Result<(Vector3<f64>, HangingLoad)> {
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
        (hang, RopePulls { pulls, points: *sys.crane_tips() })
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

pub(crate) struct Newton<'a> {
    sys: &'a System,
    support: Support,
    scale: Vector3<f64>,
    steps: Vector3<f64>,
}

impl<'a> Newton<'a> {
    /// Scaled by the weight carried (and its lever, the cranes' reach).
    pub(crate) fn new(sys: &'a System, support: Support) -> Self {
        let load = if support == Support::ShipAlone { 0.0 } else { sys.load().mass() };
        let weight = ((sys.ship().mass() + load) * sys.gravity()).max(f64::MIN_POSITIVE);
        let reach = sys.crane_tips().iter().map(|t| t.norm()).fold(1.0, f64::max);
        Newton {
            sys,
            support,
            scale: Vector3::new(weight, weight * reach, weight * reach),
            steps: Vector3::new(1e-4 * reach, 1e-6, 1e-6),
        }
    }

    pub(crate) fn norm(&self, r: &Vector3<f64>, free: &[usize]) -> f64 {
        free.iter().map(|&i| (r[i] / self.scale[i]).abs()).fold(0.0, f64::max)
    }

    /// Damped Newton ([`crate::newton`], the package's one) on the `free` unknowns of
    /// (heave, roll, pitch), the others held, with a finite-difference Jacobian and
    /// backtracking on the scaled residual. Returns the pose, its (unscaled) residual
    /// and whether it converged. A pose outside a force model's range counts as a worse
    /// residual; a Jacobian probe outside it ends the run unconverged (the caller then
    /// continues in heel).
    pub(crate) fn solve(&self, p: Vector3<f64>, free: &[usize]) -> Result<(Vector3<f64>, Vector3<f64>, bool)> {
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
                let mut probe = |p: &newton::Triple| Ok(scaled(&Vector3::from(*p)).map(|r| [r.x, r.y, r.z]));
                let jac = newton::central_jacobian(&mut probe, q, &self.steps.into(), free)?;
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
/// [`crate::roots::LEVEL_ITERATIONS`]. `None` when no model bounds the heave (linear hydrostatics).
pub fn level_heave(sys: &System, support: Support) -> Result<Option<f64>> {
    let range = sys
        .forces()
        .iter()
        .filter_map(|f| f.level_heave_range())
        .fold(None, |acc: Option<(f64, f64)>, r| Some(acc.map_or(r, |a| (a.0.max(r.0), a.1.min(r.1)))));
    let Some((lo, hi)) = range else { return Ok(None) };
    let lift = |z: f64| residual(sys, &Vector3::new(z, 0.0, 0.0), support).map(|(r, _)| r.x);
    let (f_lo, f_hi) = (lift(lo)?, lift(hi)?);
    let weight = (sys.ship().mass() + sys.load().mass()) * sys.gravity();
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

/// The bound of each Newton run of the static start (every iteration ends in a
/// backtracking line search of at most 40 halvings).
pub const NEWTON_ITERATIONS: usize = 100;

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
pub fn start_mech(sys: &System) -> Result<crate::state::Mech> {
    Ok(static_mech(sys, Support::BothRopes, None)?.0)
}

/// The ship alone at rest in equilibrium, as a state of the free phase: the ship in its
/// pose without the load ([`Support::ShipAlone`]), the load at rest where it would hang
/// plumb below the remaining crane tip (upright, its eye at the hook), released there: it
/// falls freely and never acts on the ship, so that a run from this state is the ship's
/// own seakeeping.
pub fn ship_alone_state(sys: &System, start: Option<Vector3<f64>>) -> Result<crate::dynamics::FreeState> {
    let p = static_pose(sys, Support::ShipAlone, start)?;
    let r_es = tait_bryan_matrix(p.y, p.z, 0.0);
    let tip = Vector3::new(0.0, 0.0, p.x) + r_es * sys.crane_tips()[REMAINING_ROPE];
    let hook = tip - Vector3::z() * sys.hook_length();
    Ok(free_state_at_rest(&p, &(hook - sys.eyes()[REMAINING_ROPE]), &Matrix3::identity()))
}

/// The static state of the system's rope model with the load as `support` says, and the
/// two rope tensions: coupled for rigid ropes ([`static_state_from`]), hanging for
/// elastic ones ([`static_state_elastic`]); `start` as there. The ship alone
/// ([`Support::ShipAlone`]): the free state of [`ship_alone_state`], both tensions 0.
pub fn static_mech(
    sys: &System,
    support: Support,
    start: Option<Vector3<f64>>,
) -> Result<(crate::state::Mech, [f64; 2])> {
    if support == Support::ShipAlone {
        return Ok((crate::state::Mech::Free(ship_alone_state(sys, start)?), [0.0, 0.0]));
    }
    Ok(if sys.elastic() {
        let (x, t) = static_state_elastic(sys, support, start)?;
        (crate::state::Mech::Hanging(x), t)
    } else {
        let (x, t) = static_state_from(sys, support, start)?;
        (crate::state::Mech::Coupled(x), t)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{free, free_rates};

    /// The ship alone at rest: a free state in which the ship does not accelerate and the
    /// load, released below the remaining tip, falls at g.
    #[test]
    fn the_ship_alone_is_at_rest_and_the_load_falls_free() {
        let sys = crate::test_case::dissertation_system(9.81, true);
        let (mech, tensions) = static_mech(&sys, Support::ShipAlone, None).unwrap();
        let crate::state::Mech::Free(x) = mech else { panic!("not a free state") };
        assert_eq!(tensions, [0.0, 0.0]);
        let r = free_rates(&sys, 0.0, &x, &[], &mut []).unwrap();
        for i in 0..3 {
            assert!(r[free::SHIP_VEL + i].abs() < 1e-9, "ship acceleration {}", r[free::SHIP_VEL + i]);
            assert!(r[free::SHIP_OMEGA + i].abs() < 1e-9, "ship angular acceleration {}", r[free::SHIP_OMEGA + i]);
        }
        assert!((r[free::LOAD_VEL + 2] + 9.81).abs() < 1e-12);
    }
}
