//! lol-core: the time loop of lossofload, in pure Rust (no Python).
//!
//! Ship and load as a multibody system joined by the remaining crane rope (11 DOF),
//! the second rope failure, and the free phase; fixed-step RK4; applied ship forces
//! through one interface ([`forces::ShipForce`]). Conventions: `docs/conventions.md`.
//!
//! Rooms: [`model`] (bodies and the system), [`dynamics`] (equations of motion),
//! [`forces`] (the ship's force models, one module each), [`stepper`] (the one time
//! loop), [`sweep`] (delay sweeps as branches of the stepper), [`statics`] (the
//! static start), [`hull`] (exact clipped integrals of a hull mesh, for tables and
//! equilibria), [`rotations`] and [`coordinates`].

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
pub mod simd;
pub mod stability;
pub mod state;
pub mod statics;
pub mod stepper;
pub mod sweep;
pub mod validate;

pub use error::{Error, Result};
/// The dissertation's test case, for tests, benchmarks and examples only.
#[cfg(feature = "test-fixtures")]
pub mod test_case;
