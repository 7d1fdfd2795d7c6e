//! lol-core: the time loop of lossofload, in pure Rust (no Python).
//!
//! Ship and load as a multibody system joined by the remaining crane rope (11 DOF),
//! the second rope failure, and the free phase; fixed-step RK4; applied ship forces
//! through one interface ([`forces::ShipForce`]). Conventions: `docs/conventions.md`.
//!
//! Rooms, each with one job: [`model`] (bodies, ropes and the system), [`dynamics`]
//! (equations of motion), [`rope`] (the elastic rope element), [`forces`] (the ship's
//! force models, one module each), [`state`] (the state of a run), [`integrator`] (one
//! RK4 step of each phase), [`validate`] (the checks before a run), [`stepper`] (the one
//! time loop), [`records`] (output channels), [`sweep`] (delay sweeps as branches of the
//! stepper), [`early_stop`] (the provable early stop of a sweep), [`statics`] (the static
//! start), [`hang`] (the load at rest on its ropes), [`stability`] (GM), [`newton`] and
//! [`roots`] (the package's one Newton and one level search), [`point_loads`] (point
//! loads on a floating body), [`hull`] (exact clipped integrals of a hull mesh),
//! [`rotations`], [`coordinates`], [`mass`], [`simd`], [`interrupt`], [`error`].
//!
//! A lift from its parts to a run and a delay sweep (the dissertation's test case with
//! linear hydrostatics):
//!
//! ```
//! use lol_core::forces::{LinearHydrostatics, ShipForce};
//! use lol_core::model::{RigidBody, System};
//! use lol_core::state::{initial_extra, SimState};
//! use lol_core::statics::start_mech;
//! use lol_core::stepper::{run, RunSpec};
//! use lol_core::sweep::{sweep_delays, SweepSpec};
//! use nalgebra::{Matrix3, Vector3};
//! use std::sync::Arc;
//!
//! let g = 9.81;
//! let diagonal = |x, y, z| Matrix3::from_diagonal(&Vector3::new(x, y, z));
//! let ship = RigidBody::new("ship", 2.21e7, diagonal(3.4e9, 3.3e10, 3.3e10))?;
//! let load = RigidBody::new("load", 1.2e6, diagonal(2.7e6, 1.97e7, 2.16e7))?;
//! // buoyancy carries ship and load; stiffness in heave, roll and pitch about the ship COG
//! let stiffness = diagonal(3.3e7, 1.03e9, 4.6e10);
//! let hydrostatics = LinearHydrostatics::new(stiffness, (2.21e7 + 1.2e6) * g, 0.0, 0.0, 0.0)?;
//! let forces: Vec<Arc<dyn ShipForce>> = vec![Arc::new(hydrostatics)];
//! // crane tips in ship axes from the ship COG, eyes in load axes from the load COG:
//! // [the rope that fails first, the remaining one]; the suspended length [m]
//! let tips = [Vector3::new(-3.34, 32.92, 41.58), Vector3::new(-15.98, 32.92, 41.58)];
//! let eyes = [Vector3::new(6.32, 0.0, 2.92), Vector3::new(-6.32, 0.0, 2.92)];
//! let sys = System::new(ship, load, tips, eyes, 14.89, g, forces)?;
//!
//! // at rest on both ropes; the first rope fails at t = 0, the second at the delay
//! let mech = start_mech(&sys)?;
//! let start = SimState { time: 0.0, mech, extra: initial_extra(&sys, 0.0, &mech) };
//! let spec = RunSpec { first_failure: None, delay: Some(2.5), duration: 10.0, dt: 0.01, output_every: 10, record_states: false };
//! let out = run(&sys, &start, &spec)?;
//! assert_eq!(out.final_state.time, 10.0);
//! assert!(out.at_failure.is_some() && !out.final_state.mech.holding());
//!
//! // a delay sweep: the coupled phase once, one branch a delay
//! let sweep = SweepSpec { first_failure: None, duration: 10.0, dt: 0.01, side: 1.0, capsize_angle: 1.5, early_stop: false };
//! let outcomes = sweep_delays(&sys, &start, &[1.0, 2.5, 4.0], &sweep)?;
//! assert!(outcomes.iter().all(|o| o.failed && o.roll_max.is_finite()));
//! # Ok::<(), lol_core::Error>(())
//! ```

// Numeric kernels index several arrays by one loop variable: clearer than zips.
#![allow(clippy::needless_range_loop)]

pub mod coordinates;
pub mod dynamics;
pub mod early_stop;
pub mod error;
pub mod forces;
pub mod hang;
pub mod hull;
pub mod integrator;
pub mod interrupt;
pub mod mass;
pub mod model;
pub mod newton;
pub mod point_loads;
pub mod records;
pub mod roots;
pub mod rope;
pub mod rotations;
pub mod samples;
pub mod simd;
pub mod stability;
pub mod state;
pub mod statics;
pub mod stepper;
pub mod sweep;
pub mod tandem;
pub mod validate;

pub use error::{Error, Result};
/// The dissertation's test case, for tests, benchmarks and examples only.
#[cfg(feature = "test-fixtures")]
pub mod test_case;
