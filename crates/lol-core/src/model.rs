//! The multibody system: ship, load, the two ropes, gravity and the ship's applied
//! forces. Geometry conventions: `docs/conventions.md` ("Frames", "The tandem lift").

use crate::error::{Error, Result};
use crate::forces::ShipForce;
use nalgebra::{Matrix3, Matrix6, Vector3};
use std::sync::Arc;

/// Mass and inertia tensor about the body's COG in body axes.
#[derive(Debug, Clone, Copy)]
pub struct RigidBody {
    mass: f64,
    inertia: Matrix3<f64>,
    inertia_inv: Matrix3<f64>,
}

impl RigidBody {
    /// `name` is the user-facing name used in error messages ("ship", "load").
    /// (`""`: "mass", "inertia").
    pub fn new(name: &str, mass: f64, inertia: Matrix3<f64>) -> Result<Self> {
        let label = |what: &str| if name.is_empty() { what.to_string() } else { format!("{name} {what}") };
        check_mass(&label("mass"), mass)?;
        let iname = label("inertia");
        let eig = symmetric_positive_definite(&iname, &inertia, "")?;
        // A physical inertia tensor obeys the triangle inequality of its principal moments.
        let (a, b, c) = (eig[0], eig[1], eig[2]);
        if a + b < c * (1.0 - 1e-9) || a + c < b * (1.0 - 1e-9) || b + c < a * (1.0 - 1e-9) {
            return Err(Error::invalid(
                &iname,
                format!(
                    "has principal moments {:?} that violate the triangle inequality (no mass distribution has them)",
                    eig.as_slice()
                ),
            ));
        }
        let inertia_inv = inertia.try_inverse().ok_or_else(|| Error::invalid(&iname, "is singular"))?;
        Ok(RigidBody { mass, inertia, inertia_inv })
    }

    /// Its mass [kg].
    #[inline]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Its inertia tensor about the COG in body axes [kg m^2].
    #[inline]
    pub fn inertia(&self) -> &Matrix3<f64> {
        &self.inertia
    }

    /// The inverse of [`RigidBody::inertia`].
    #[inline]
    pub fn inertia_inv(&self) -> &Matrix3<f64> {
        &self.inertia_inv
    }
}

/// Checks a body's mass [kg]: positive and finite (`name` names it in the error): the
/// rule of [`RigidBody::new`] and of Python's floating bodies.
pub fn check_mass(name: &str, mass: f64) -> Result<()> {
    if !mass.is_finite() || mass <= 0.0 {
        return Err(Error::invalid(name, format!("must be positive and finite, got {mass}")));
    }
    Ok(())
}

/// Checks a 3x3 tensor: finite, symmetric (to 1e-9 of its largest entry), positive
/// definite; returns its eigenvalues. `units` joins the message (e.g. " (N/m)").
fn symmetric_positive_definite(name: &str, m: &Matrix3<f64>, units: &str) -> Result<Vector3<f64>> {
    if m.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(name, "contains NaN or infinite values"));
    }
    let scale = m.abs().max();
    if (m - m.transpose()).abs().max() > 1e-9 * scale {
        return Err(Error::invalid(name, "must be symmetric"));
    }
    let eig = m.symmetric_eigenvalues();
    if eig.min() <= 1e-12 * scale.max(f64::MIN_POSITIVE) || scale == 0.0 {
        return Err(Error::invalid(
            name,
            format!("must be positive definite{units}, eigenvalues {:?}", eig.as_slice()),
        ));
    }
    Ok(eig)
}

/// Index of the rope that fails first (at t = 0) and of the one that remains.
pub const FIRST_ROPE: usize = 0;
pub const REMAINING_ROPE: usize = 1;

pub struct System {
    ship: RigidBody,
    load: RigidBody,
    /// Crane tips in ship axes, from the ship COG: [first to fail, remaining].
    crane_tips: [Vector3<f64>; 2],
    /// Lifting eyes in load axes, from the load COG: [first to fail, remaining].
    eyes: [Vector3<f64>; 2],
    /// Suspended length l from crane tip to hook (eq. 2.7).
    hook_length: f64,
    gravity: f64,
    /// Shared: systems built from one another ([`System::with_geometry`]) hold the same models.
    forces: Vec<Arc<dyn ShipForce>>,
    /// The ship's 6x6 mass matrix in ship axes about its COG, `[surge .. yaw]`: rigid
    /// mass and inertia plus the added mass of its force models (radiation A_inf).
    ship_mass_body: Matrix6<f64>,
    ship_mass_body_inv: Matrix6<f64>,
    /// Extra-state indices of the forces' work accumulators, in force order.
    work_indices: Vec<usize>,
    n_extra: usize,
    /// Ranges of the extra states that RK4 integrates (the forces' own states excluded).
    rk_ranges: Vec<std::ops::Range<usize>>,
    /// The total length of the forces' per-step workspaces.
    scratch_len: usize,
    /// Where each force's states and workspace lie, in force order: the one record of
    /// the layout (so the time loop asks no model for its sizes).
    slots: Vec<ForceSlots>,
    /// The extra states scanned for non-finite values after each step: all but the own
    /// states of the forces whose update keeps them finite
    /// ([`ShipForce::own_states_stay_finite`]).
    finite_ranges: Vec<std::ops::Range<usize>>,
    /// Whether some force has an [`ShipForce::after_step`].
    any_after_step: bool,
    /// The two ropes, `[first to fail, remaining]`: rigid (the dissertation's constrained
    /// rods) unless [`System::with_ropes`] makes them elastic ([`crate::rope`]).
    ropes: [Rope; 2],
}

/// Where one force model's data lie in a [`System`]'s buffers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ForceSlots {
    /// Its states ([`ShipForce::n_states`]) in the extra-state vector.
    pub states: std::ops::Range<usize>,
    /// Its per-step workspace ([`ShipForce::scratch_len`]).
    pub scratch: std::ops::Range<usize>,
    /// Whether it advances own states ([`ShipForce::n_own_states`] > 0).
    pub owns_states: bool,
    /// Whether its stages may be told that a step continues the last one
    /// ([`crate::forces::Stage::continued`]): it owns states and has no
    /// [`ShipForce::after_step`] that changes them between steps.
    pub continues: bool,
}

/// One crane rope: rigid, or an elastic force element with an optional compliant crane
/// tip, and when it fails by tension. Formulas: [`crate::rope`], `docs/conventions.md`
/// ("Elastic ropes").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rope {
    /// Axial stiffness EA of one part of the wire [N]; `None`: a rigid rod.
    pub ea: Option<f64>,
    /// Number of parts (falls) between the crane tip's sheaves and the hook block.
    pub falls: u32,
    /// Axial damping of the hook [N s/m] (acts on the rate of the tip-to-eye distance).
    pub damping: f64,
    /// Stiffness of the crane tip in ship axes [N/m] (3x3, symmetric positive definite);
    /// `None`: a rigid tip.
    pub tip_stiffness: Option<Matrix3<f64>>,
    /// Its inverse (the tip's compliance), set by [`System::with_ropes`].
    pub tip_compliance: Option<Matrix3<f64>>,
    /// The tension [N] above which the rope fails (after `breaking_duration`); `None`: never.
    pub breaking_load: Option<f64>,
    /// How long [s] the tension must stay above `breaking_load` before the rope fails.
    pub breaking_duration: f64,
}

impl Rope {
    /// The dissertation's rigid rod that never fails by tension.
    pub const RIGID: Rope = Rope {
        ea: None,
        falls: 1,
        damping: 0.0,
        tip_stiffness: None,
        tip_compliance: None,
        breaking_load: None,
        breaking_duration: 0.0,
    };

    /// The hook's axial stiffness `k = falls EA / L` [N/m] for a suspended length `L`
    /// (`falls` parallel parts of length L, each carrying T / falls; the lead to the
    /// winch ignored); `None` for a rigid rope.
    ///
    /// ```
    /// use lol_core::model::Rope;
    /// let rope = Rope { ea: Some(2.0e9), falls: 4, ..Rope::RIGID };
    /// assert_eq!(rope.hook_stiffness(20.0), Some(4.0e8));
    /// ```
    pub fn hook_stiffness(&self, hook_length: f64) -> Option<f64> {
        self.ea.map(|ea| self.falls as f64 * ea / hook_length)
    }

    /// The rope checked: EA positive (or none), at least one fall, damping `>= 0` and
    /// only on an elastic rope, the breaking load positive (or none), the breaking
    /// duration `>= 0`, a tip stiffness only on an elastic rope and symmetric positive
    /// definite; with the tip's compliance set. `prefix` starts each input's name in
    /// an error (`"ropes[1]."` gives `ropes[1].ea`; the tip stiffness is named
    /// `tip_stiffness[i]` after the rope's index `i`).
    pub fn checked(&self, prefix: &str, i: usize) -> Result<Self> {
        let name = |what: &str| format!("{prefix}{what}");
        if let Some(ea) = self.ea {
            if !ea.is_finite() || ea <= 0.0 {
                return Err(Error::invalid(
                    &name("ea"),
                    format!("must be positive and finite [N] (or None), got {ea:e}"),
                ));
            }
        }
        if self.falls == 0 {
            return Err(Error::invalid(&name("falls"), "must be a whole number >= 1 (parts of wire to the hook)"));
        }
        if !self.damping.is_finite() || self.damping < 0.0 {
            return Err(Error::invalid(
                &name("damping"),
                format!("must be finite and >= 0 [N s/m], got {:e}", self.damping),
            ));
        }
        if self.ea.is_none() && self.damping != 0.0 {
            return Err(Error::invalid(
                &name("damping"),
                "needs an elastic rope: give ea [N] (a rigid rod has no stretch)",
            ));
        }
        if let Some(b) = self.breaking_load {
            if !b.is_finite() || b <= 0.0 {
                return Err(Error::invalid(
                    &name("breaking_load"),
                    format!("must be positive and finite [N] (or None), got {b:e}"),
                ));
            }
        }
        if !self.breaking_duration.is_finite() || self.breaking_duration < 0.0 {
            return Err(Error::invalid(
                &name("breaking_duration"),
                format!("must be finite and >= 0 [s], got {:e}", self.breaking_duration),
            ));
        }
        let mut out = *self;
        out.tip_compliance = None;
        if let Some(k) = self.tip_stiffness {
            let kname = format!("tip_stiffness[{i}]");
            if self.ea.is_none() {
                return Err(Error::invalid(
                    &kname,
                    "needs an elastic rope (ea): a compliant tip in series with a rigid rod is not modelled",
                ));
            }
            symmetric_positive_definite(&kname, &k, " (N/m)")?;
            out.tip_compliance = Some(k.try_inverse().ok_or_else(|| Error::invalid(&kname, "is singular"))?);
        }
        Ok(out)
    }
}

impl System {
    pub fn new(
        ship: RigidBody,
        load: RigidBody,
        crane_tips: [Vector3<f64>; 2],
        eyes: [Vector3<f64>; 2],
        hook_length: f64,
        gravity: f64,
        forces: Vec<Arc<dyn ShipForce>>,
    ) -> Result<Self> {
        for (i, p) in crane_tips.iter().enumerate() {
            if p.iter().any(|v| !v.is_finite()) {
                return Err(Error::invalid(&format!("crane_tips[{i}]"), "contains NaN or infinite values"));
            }
        }
        for (i, p) in eyes.iter().enumerate() {
            if p.iter().any(|v| !v.is_finite()) {
                return Err(Error::invalid(&format!("eyes[{i}]"), "contains NaN or infinite values"));
            }
        }
        if !hook_length.is_finite() || hook_length <= 0.0 {
            return Err(Error::invalid("hook_length", format!("must be positive and finite, got {hook_length}")));
        }
        if !gravity.is_finite() || gravity < 0.0 {
            return Err(Error::invalid("gravity", format!("must be finite and >= 0, got {gravity}")));
        }
        let mut n_extra = 0;
        let mut work_indices = Vec::new();
        let mut ship_mass_body = Matrix6::zeros();
        for i in 0..3 {
            ship_mass_body[(i, i)] = ship.mass;
        }
        ship_mass_body.fixed_view_mut::<3, 3>(3, 3).copy_from(&ship.inertia);
        let mut rk_ranges: Vec<std::ops::Range<usize>> = Vec::new();
        let mut scratch_len = 0;
        let mut slots = Vec::with_capacity(forces.len());
        let mut finite_ranges: Vec<std::ops::Range<usize>> = Vec::new();
        for f in &forces {
            if f.n_own_states() > f.n_states() {
                return Err(Error::invalid(f.name(), "claims more own states than states"));
            }
            let rk = n_extra + f.n_own_states()..n_extra + f.n_states();
            match rk_ranges.last_mut() {
                Some(last) if last.end == rk.start => last.end = rk.end,
                _ if rk.is_empty() => {}
                _ => rk_ranges.push(rk),
            }
            let checked = if f.own_states_stay_finite() { n_extra + f.n_own_states() } else { n_extra };
            match finite_ranges.last_mut() {
                Some(last) if last.end == checked => last.end = n_extra + f.n_states(),
                _ if checked == n_extra + f.n_states() => {}
                _ => finite_ranges.push(checked..n_extra + f.n_states()),
            }
            slots.push(ForceSlots {
                states: n_extra..n_extra + f.n_states(),
                scratch: scratch_len..scratch_len + f.scratch_len(),
                owns_states: f.n_own_states() > 0,
                continues: f.n_own_states() > 0 && !f.has_after_step(),
            });
            scratch_len += f.scratch_len();
            if let Some(w) = f.work_state() {
                work_indices.push(n_extra + w);
            }
            n_extra += f.n_states();
            if let Some(a) = f.added_mass() {
                ship_mass_body += a;
            }
        }
        let ship_mass_body_inv = crate::mass::invert_body_mass(&ship_mass_body)?;
        let any_after_step = forces.iter().any(|f| f.has_after_step());
        Ok(System {
            ship,
            load,
            crane_tips,
            eyes,
            hook_length,
            gravity,
            forces,
            ship_mass_body,
            ship_mass_body_inv,
            work_indices,
            n_extra,
            rk_ranges,
            scratch_len,
            slots,
            finite_ranges,
            any_after_step,
            ropes: [Rope::RIGID; 2],
        })
    }

    /// The same system with these ropes (checked): both rigid, or both elastic.
    pub fn with_ropes(mut self, ropes: [Rope; 2]) -> Result<Self> {
        let checked = [ropes[0].checked("ropes[0].", 0)?, ropes[1].checked("ropes[1].", 1)?];
        if checked[0].ea.is_some() != checked[1].ea.is_some() {
            return Err(Error::invalid(
                "ropes",
                "must be both rigid (ea None) or both elastic: the rigid model is a constrained multibody \
                 system, the elastic one two free bodies with rope forces",
            ));
        }
        self.ropes = checked;
        Ok(self)
    }

    /// The ship's rigid body.
    #[inline]
    pub fn ship(&self) -> &RigidBody {
        &self.ship
    }

    /// The load's rigid body.
    #[inline]
    pub fn load(&self) -> &RigidBody {
        &self.load
    }

    /// Crane tips in ship axes, from the ship COG: [first to fail, remaining].
    #[inline]
    pub fn crane_tips(&self) -> &[Vector3<f64>; 2] {
        &self.crane_tips
    }

    /// Lifting eyes in load axes, from the load COG: [first to fail, remaining].
    #[inline]
    pub fn eyes(&self) -> &[Vector3<f64>; 2] {
        &self.eyes
    }

    /// Suspended length l from crane tip to hook (eq. 2.7) [m].
    #[inline]
    pub fn hook_length(&self) -> f64 {
        self.hook_length
    }

    /// The acceleration of gravity [m/s^2].
    #[inline]
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// The ship's force models, in the order of their states.
    #[inline]
    pub fn forces(&self) -> &[Arc<dyn ShipForce>] {
        &self.forces
    }

    /// The two ropes, `[first to fail, remaining]` (checked by [`System::with_ropes`]).
    #[inline]
    pub fn ropes(&self) -> &[Rope; 2] {
        &self.ropes
    }

    /// The ship's 6x6 mass matrix in ship axes about its COG, `[surge .. yaw]`: rigid
    /// mass and inertia plus the added mass of its force models (radiation A_inf).
    #[inline]
    pub fn ship_mass_body(&self) -> &Matrix6<f64> {
        &self.ship_mass_body
    }

    /// The inverse of [`System::ship_mass_body`].
    #[inline]
    pub fn ship_mass_body_inv(&self) -> &Matrix6<f64> {
        &self.ship_mass_body_inv
    }

    /// Extra-state indices of the forces' work accumulators, in force order.
    #[inline]
    pub fn work_indices(&self) -> &[usize] {
        &self.work_indices
    }

    /// The number of force-model states (the extra states of a [`crate::state::SimState`]).
    #[inline]
    pub fn n_extra(&self) -> usize {
        self.n_extra
    }

    /// Ranges of the extra states that RK4 integrates (the forces' own states excluded).
    #[inline]
    pub fn rk_ranges(&self) -> &[std::ops::Range<usize>] {
        &self.rk_ranges
    }

    /// The total length of the forces' per-step workspaces.
    #[inline]
    pub fn scratch_len(&self) -> usize {
        self.scratch_len
    }

    /// Where each force's states and workspace lie, in force order.
    #[inline]
    pub fn slots(&self) -> &[ForceSlots] {
        &self.slots
    }

    /// The extra states scanned for non-finite values after each step.
    #[inline]
    pub fn finite_ranges(&self) -> &[std::ops::Range<usize>] {
        &self.finite_ranges
    }

    /// Whether some force has an [`ShipForce::after_step`].
    #[inline]
    pub fn any_after_step(&self) -> bool {
        self.any_after_step
    }

    /// Whether the ropes are elastic force elements (else rigid constraints).
    #[inline]
    pub fn elastic(&self) -> bool {
        self.ropes[REMAINING_ROPE].ea.is_some()
    }

    /// The same ship, load and force models (shared, not copied) with other crane tips
    /// and suspended length.
    pub fn with_geometry(&self, crane_tips: [Vector3<f64>; 2], hook_length: f64) -> Result<Self> {
        System::new(self.ship, self.load, crane_tips, self.eyes, hook_length, self.gravity, self.forces.clone())?
            .with_ropes(self.ropes)
    }

    /// The same system with one more force model after the others (shared models, not
    /// copied): a run's sea ([`crate::forces::WaveExcitation`]) on a lift's system.
    pub fn with_force(&self, force: Arc<dyn ShipForce>) -> Result<Self> {
        let mut forces = self.forces.clone();
        forces.push(force);
        System::new(self.ship, self.load, self.crane_tips, self.eyes, self.hook_length, self.gravity, forces)?
            .with_ropes(self.ropes)
    }

    /// Vector from the remaining eye (hook H) to the load COG, load axes (`L_r_HL`).
    #[inline]
    pub fn r_hook_load(&self) -> Vector3<f64> {
        -self.eyes[REMAINING_ROPE]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body(mass: f64, inertia: [f64; 3]) -> Result<RigidBody> {
        RigidBody::new("load", mass, Matrix3::from_diagonal(&Vector3::from(inertia)))
    }

    fn system(tips: [Vector3<f64>; 2], hook_length: f64) -> Result<System> {
        let ship = RigidBody::new("ship", 2.0e7, Matrix3::from_diagonal(&Vector3::new(3e9, 3e10, 3e10)))?;
        let eyes = [Vector3::new(5.0, 0.0, 2.0), Vector3::new(-5.0, 0.0, 2.0)];
        System::new(ship, body(1e6, [2e6, 2e6, 3e6])?, tips, eyes, hook_length, 9.81, vec![])
    }

    const TIPS: [Vector3<f64>; 2] = [Vector3::new(5.0, 30.0, 40.0), Vector3::new(-5.0, 30.0, 40.0)];

    /// Principal moments that no mass distribution has (one above the sum of the
    /// others), a non-positive mass and a non-symmetric tensor are refused by name.
    #[test]
    fn a_body_no_mass_distribution_has_is_refused() {
        assert!(body(1.0, [1.0, 1.0, 1.9]).is_ok());
        let err = body(1.0, [1.0, 1.0, 2.1]).unwrap_err();
        assert!(
            matches!(&err, Error::InvalidInput { name, reason } if name == "load inertia" && reason.contains("triangle"))
        );
        assert!(matches!(body(0.0, [1.0; 3]), Err(Error::InvalidInput { name, .. }) if name == "load mass"));
        let skew = Matrix3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert!(RigidBody::new("", 1.0, skew).is_err());
    }

    /// The hook's stiffness is `falls EA / L`; ropes are both rigid or both elastic, a
    /// compliant tip needs an elastic rope, and the tip's compliance is its inverse.
    #[test]
    fn ropes_are_checked_and_their_hook_stiffness_is_falls_ea_over_l() {
        let elastic = Rope { ea: Some(2.0e9), falls: 4, ..Rope::RIGID };
        assert_eq!(elastic.hook_stiffness(20.0), Some(4.0 * 2.0e9 / 20.0));
        assert_eq!(Rope::RIGID.hook_stiffness(20.0), None);
        let sys = system(TIPS, 20.0).unwrap();
        assert!(!sys.elastic());
        assert!(
            matches!(system(TIPS, 20.0).unwrap().with_ropes([elastic, Rope::RIGID]), Err(Error::InvalidInput { name, .. }) if name == "ropes")
        );
        let tip = Matrix3::from_diagonal(&Vector3::new(1e7, 2e7, 4e7));
        let stiff_tip = Rope { tip_stiffness: Some(tip), ..Rope::RIGID };
        assert!(system(TIPS, 20.0).unwrap().with_ropes([stiff_tip; 2]).is_err());
        let soft = Rope { tip_stiffness: Some(tip), ..elastic };
        let sys = system(TIPS, 20.0).unwrap().with_ropes([soft; 2]).unwrap();
        assert!(sys.elastic());
        let c = sys.ropes[REMAINING_ROPE].tip_compliance.unwrap();
        assert!((c * tip - Matrix3::identity()).abs().max() < 1e-15);
    }

    /// Non-finite geometry and a non-positive suspended length are refused by name.
    #[test]
    fn bad_geometry_is_refused_by_name() {
        let mut tips = TIPS;
        tips[1].z = f64::NAN;
        assert!(matches!(system(tips, 20.0), Err(Error::InvalidInput { name, .. }) if name == "crane_tips[1]"));
        assert!(matches!(system(TIPS, 0.0), Err(Error::InvalidInput { name, .. }) if name == "hook_length"));
        // another geometry keeps the ship, load and force models
        let sys = system(TIPS, 20.0).unwrap();
        let other = sys.with_geometry([TIPS[0] * 0.5, TIPS[1] * 0.5], 12.0).unwrap();
        assert_eq!((other.hook_length, other.ship.mass, other.load.mass), (12.0, sys.ship.mass, sys.load.mass));
    }
}
