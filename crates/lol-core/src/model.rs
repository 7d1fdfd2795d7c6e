//! The multibody system: ship, load, the two ropes, gravity and the ship's applied
//! forces. Geometry conventions: `docs/conventions.md` ("Frames", "The tandem lift").

use crate::error::{Error, Result};
use crate::forces::ShipForce;
use nalgebra::{Matrix3, Matrix6, Vector3};
use std::sync::Arc;

/// Mass and inertia tensor about the body's COG in body axes.
#[derive(Debug, Clone, Copy)]
pub struct RigidBody {
    pub mass: f64,
    pub inertia: Matrix3<f64>,
    pub inertia_inv: Matrix3<f64>,
}

impl RigidBody {
    /// `name` is the user-facing name used in error messages ("ship", "load").
    /// (`""`: "mass", "inertia").
    pub fn new(name: &str, mass: f64, inertia: Matrix3<f64>) -> Result<Self> {
        let label = |what: &str| if name.is_empty() { what.to_string() } else { format!("{name} {what}") };
        if !mass.is_finite() || mass <= 0.0 {
            return Err(Error::invalid(&label("mass"), format!("must be positive and finite, got {mass}")));
        }
        let iname = label("inertia");
        if inertia.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid(&iname, "contains NaN or infinite values"));
        }
        let scale = inertia.abs().max();
        if (inertia - inertia.transpose()).abs().max() > 1e-9 * scale {
            return Err(Error::invalid(&iname, "must be symmetric"));
        }
        let eig = inertia.symmetric_eigenvalues();
        if eig.min() <= 1e-12 * scale.max(f64::MIN_POSITIVE) || scale == 0.0 {
            return Err(Error::invalid(&iname, format!("must be positive definite, eigenvalues {:?}", eig.as_slice())));
        }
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
}

/// Index of the rope that fails first (at t = 0) and of the one that remains.
pub const FIRST_ROPE: usize = 0;
pub const REMAINING_ROPE: usize = 1;

pub struct System {
    pub ship: RigidBody,
    pub load: RigidBody,
    /// Crane tips in ship axes, from the ship COG: [first to fail, remaining].
    pub crane_tips: [Vector3<f64>; 2],
    /// Lifting eyes in load axes, from the load COG: [first to fail, remaining].
    pub eyes: [Vector3<f64>; 2],
    /// Suspended length l from crane tip to hook (eq. 2.7).
    pub hook_length: f64,
    pub gravity: f64,
    /// Shared: systems built from one another ([`System::with_geometry`]) hold the same models.
    pub forces: Vec<Arc<dyn ShipForce>>,
    /// The ship's 6x6 mass matrix in ship axes about its COG, `[surge .. yaw]`: rigid
    /// mass and inertia plus the added mass of its force models (radiation A_inf).
    pub ship_mass_body: Matrix6<f64>,
    pub ship_mass_body_inv: Matrix6<f64>,
    /// Offset of each force's internal states in the extra-state vector.
    pub state_offsets: Vec<usize>,
    /// Extra-state indices of the forces' work accumulators, in force order.
    pub work_indices: Vec<usize>,
    pub n_extra: usize,
    /// Ranges of the extra states that RK4 integrates (the forces' own states excluded).
    pub rk_ranges: Vec<std::ops::Range<usize>>,
    /// Offset of each force's per-step workspace, and their total length.
    pub scratch_offsets: Vec<usize>,
    pub scratch_len: usize,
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
        let mut state_offsets = Vec::with_capacity(forces.len());
        let mut n_extra = 0;
        let mut work_indices = Vec::new();
        let mut ship_mass_body = Matrix6::zeros();
        for i in 0..3 {
            ship_mass_body[(i, i)] = ship.mass;
        }
        ship_mass_body.fixed_view_mut::<3, 3>(3, 3).copy_from(&ship.inertia);
        let mut rk_ranges: Vec<std::ops::Range<usize>> = Vec::new();
        let mut scratch_offsets = Vec::with_capacity(forces.len());
        let mut scratch_len = 0;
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
            scratch_offsets.push(scratch_len);
            scratch_len += f.scratch_len();
            state_offsets.push(n_extra);
            if let Some(w) = f.work_state() {
                work_indices.push(n_extra + w);
            }
            n_extra += f.n_states();
            if let Some(a) = f.added_mass() {
                ship_mass_body += a;
            }
        }
        let ship_mass_body_inv = crate::forces::radiation::invert_body_mass(&ship_mass_body)?;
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
            state_offsets,
            work_indices,
            n_extra,
            rk_ranges,
            scratch_offsets,
            scratch_len,
        })
    }

    /// The same ship, load and force models (shared, not copied) with other crane tips
    /// and suspended length.
    pub fn with_geometry(&self, crane_tips: [Vector3<f64>; 2], hook_length: f64) -> Result<Self> {
        System::new(self.ship, self.load, crane_tips, self.eyes, hook_length, self.gravity, self.forces.clone())
    }

    /// Vector from the remaining eye (hook H) to the load COG, load axes (`L_r_HL`).
    #[inline]
    pub fn r_hook_load(&self) -> Vector3<f64> {
        -self.eyes[REMAINING_ROPE]
    }
}
