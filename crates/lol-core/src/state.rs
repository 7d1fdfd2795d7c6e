//! The state of a run: the mechanical state of each phase ([`Mech`]), the full state
//! with the force models' states ([`SimState`]), what is read off a state (the ship's
//! kinematics and roll) and the capsize rule that runs and sweeps share.

use crate::dynamics::{coupled, free, q4, ship_kinematics_free, v3, CoupledState, FreeState};
use crate::error::{Error, Result};
use crate::forces::ShipKinematics;
use crate::model::System;
use crate::rotations::{quat_to_matrix, roll_of_quat};

/// Mechanical state of a phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mech {
    /// Rigid ropes: the load on the remaining rope, a constrained multibody system.
    Coupled(CoupledState),
    /// After the second failure (either rope model): ship and load apart.
    Free(FreeState),
    /// Elastic ropes: the load on the remaining rope, two free bodies and a rope force
    /// element ([`crate::rope`]); the second failure removes the element (to `Free`, the
    /// same state vector).
    Hanging(FreeState),
    /// Before the first failure (a run with `first_failure > 0`, either rope model): the
    /// load on both ropes, two free bodies held by both ropes ([`crate::tandem`]); the
    /// first failure leads to `Coupled` (rigid) or `Hanging` (elastic).
    Tandem(FreeState),
}

impl Mech {
    /// Whether the remaining rope still holds the load.
    pub fn holding(&self) -> bool {
        !matches!(self, Mech::Free(_))
    }

    /// Whether the first rope still holds the load too (the two-rope phase).
    pub fn on_both(&self) -> bool {
        matches!(self, Mech::Tandem(_))
    }
}

/// A full simulation state: resumable, and the branching point of delay sweeps.
#[derive(Debug, Clone, PartialEq)]
pub struct SimState {
    pub time: f64,
    pub mech: Mech,
    /// Internal states of the ship's force models (e.g. radiation), `System::n_extra`.
    pub extra: Vec<f64>,
}

/// The capsize rule of runs and sweeps alike: |roll| at or beyond the capsize angle.
pub fn capsized(roll: f64, capsize_angle: f64) -> bool {
    roll.abs() >= capsize_angle
}

/// A capsize angle must lie in (0, pi].
pub fn check_capsize_angle(capsize_angle: f64) -> Result<()> {
    if capsize_angle > 0.0 && capsize_angle <= std::f64::consts::PI {
        Ok(())
    } else {
        Err(Error::invalid("capsize_angle", format!("must lie in (0, pi], got {capsize_angle}")))
    }
}

/// The ship's roll [rad] in a state (DIN ISO 8855, from its quaternion).
pub fn roll_of(mech: &Mech) -> f64 {
    match mech {
        Mech::Coupled(x) => roll_of_quat(&x.as_slice()[coupled::SHIP_QUAT..coupled::SHIP_QUAT + 4]),
        Mech::Free(x) | Mech::Hanging(x) | Mech::Tandem(x) => {
            roll_of_quat(&x.as_slice()[free::SHIP_QUAT..free::SHIP_QUAT + 4])
        }
    }
}

/// The ship's kinematics in a state of either phase.
pub fn ship_kinematics(t: f64, mech: &Mech) -> ShipKinematics {
    match mech {
        Mech::Coupled(x) => ShipKinematics {
            time: t,
            position: v3(x, coupled::SHIP_POS),
            rotation: quat_to_matrix(&q4(x, coupled::SHIP_QUAT)),
            velocity: v3(x, coupled::SHIP_VEL),
            angular_velocity: v3(x, coupled::SHIP_OMEGA),
        },
        Mech::Free(x) | Mech::Hanging(x) | Mech::Tandem(x) => ship_kinematics_free(t, x),
    }
}

/// The force models' internal states at the start of a run from `mech` at `time`.
pub fn initial_extra(sys: &System, time: f64, mech: &Mech) -> Vec<f64> {
    let kin = ship_kinematics(time, mech);
    let mut e = vec![0.0; sys.n_extra()];
    for (f, slots) in sys.forces().iter().zip(sys.slots()) {
        f.init_states(&kin, &mut e[slots.states.clone()]);
    }
    e
}
