//! The dissertation's test case (Chapter 3; `docs/conventions.md`) with linear
//! hydrostatics, for the crate's tests, benchmarks and profiling examples. The Python
//! package's `lossofload.cases` is the user-facing copy of the same numbers.

use crate::error::Result;
use crate::forces::table::HydrostaticTable;
use crate::forces::{LinearHydrostatics, ShipForce, ShipKinematics, StateSpaceRadiation, Wrench};
use crate::model::{RigidBody, System};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// The test case; `with_hydrostatics = false` leaves the ship in free space.
/// Without counter-ballast (`roll_ref = pitch_ref = 0`).
pub fn dissertation_system(gravity: f64, with_hydrostatics: bool) -> System {
    dissertation_system_with(gravity, with_hydrostatics, Vec::new())
}

/// The test case with more ship forces after the hydrostatics (e.g. radiation).
pub fn dissertation_system_with(
    gravity: f64,
    with_hydrostatics: bool,
    more: Vec<std::sync::Arc<dyn ShipForce>>,
) -> System {
    let ship = RigidBody::new("ship", 2.21e7, Matrix3::from_diagonal(&Vector3::new(3.4e9, 3.3e10, 3.3e10)))
        .expect("valid ship");
    let k = Vector3::new(1.50_f64, 4.05, 4.24);
    let load = RigidBody::new("load", 1.2e6, Matrix3::from_diagonal(&k.component_mul(&k)) * 1.2e6).expect("valid load");
    let mut forces: Vec<std::sync::Arc<dyn ShipForce>> = Vec::new();
    if with_hydrostatics {
        let stiffness = Matrix3::from_diagonal(&Vector3::new(3.3e7, 1.03e9, 4.6e10));
        let buoyancy = (2.21e7 + 1.2e6) * gravity;
        forces.push(std::sync::Arc::new(
            LinearHydrostatics::new(stiffness, buoyancy, 0.0, 0.0, 0.0).expect("valid model"),
        ));
    }
    forces.extend(more);
    System::new(
        ship,
        load,
        [Vector3::new(-3.34, 32.92, 41.58), Vector3::new(-15.98, 32.92, 41.58)],
        [Vector3::new(6.32, 0.0, 2.92), Vector3::new(-6.32, 0.0, 2.92)],
        14.89,
        gravity,
        forces,
    )
    .expect("valid system")
}

/// A force model seen only through the trait's required methods: its states, if it
/// has any, go through the generic RK4 (stage vectors and rate combination) even when
/// the model could advance them itself. The reference for the closed-form stepping.
pub struct GenericRk4<F: ShipForce>(pub F);

impl<F: ShipForce> ShipForce for GenericRk4<F> {
    fn name(&self) -> &str {
        self.0.name()
    }
    fn n_states(&self) -> usize {
        self.0.n_states()
    }
    fn wrench(&self, kin: &ShipKinematics, states: &[f64], rates: &mut [f64]) -> Result<Wrench> {
        self.0.wrench(kin, states, rates)
    }
    fn fastest_rate(&self) -> f64 {
        self.0.fastest_rate()
    }
    fn work_state(&self) -> Option<usize> {
        self.0.work_state()
    }
    fn added_mass(&self) -> Option<Matrix6<f64>> {
        self.0.added_mass()
    }
}

/// A synthetic stable radiation model on all 36 elements for benches: `states(i, j)`
/// conjugate pairs on element (i, j), poles spread along a ray in the left half-plane,
/// residues of `magnitude` on translations, 30 times it on couplings, 1000 times it on
/// rotations; the demo's A_inf in size, about a point off the COG.
pub fn synthetic_radiation(states: impl Fn(usize, usize) -> usize, magnitude: f64) -> StateSpaceRadiation {
    let (mut inf, mut rad, mut poles, mut res, mut w) = (vec![], vec![], vec![], vec![], vec![]);
    for i in 0..6 {
        for j in 0..6 {
            for k in 0..states(i, j) {
                inf.push(i);
                rad.push(j);
                let f = 1.0 + k as f64 + 0.1 * (i + j) as f64;
                poles.push((-0.3 * f, 0.8 * f));
                let scale = magnitude
                    * if i < 3 && j < 3 {
                        1.0
                    } else if i >= 3 && j >= 3 {
                        1e3
                    } else {
                        30.0
                    };
                res.push((scale * (0.3 + 0.01 * k as f64), -0.2 * scale));
                w.push(2.0);
            }
        }
    }
    let a = Matrix6::from_diagonal(&nalgebra::Vector6::new(2e6, 4e6, 1e7, 3e9, 5e10, 5e10));
    StateSpaceRadiation::new(&inf, &rad, &poles, &res, &w, a, Vector3::new(-2.0, 1.5, -3.0)).expect("a valid model")
}

/// The nodes of a hydrostatic table: `(nz, nheel, ntrim)` nodes from heave `z0` and trim
/// `trim0` in steps `dz`, `dtrim` (heel all round).
#[derive(Debug, Clone, Copy)]
pub struct TableNodes {
    pub n: (usize, usize, usize),
    pub z0: f64,
    pub dz: f64,
    pub trim0: f64,
    pub dtrim: f64,
}

/// An analytic hydrostatic table of a wall-sided hull, as Hermite node data:
/// `fz = weight - k_z z`, `mx = -k_44 sin(heel)`, `my = -k_55 sin(trim)` with
/// `stiffness = [k_z, k_44, k_55]`, about a reference point at `cog_to_reference`.
pub fn analytic_table(
    nodes: TableNodes,
    weight: f64,
    stiffness: [f64; 3],
    cog_to_reference: Vector3<f64>,
) -> HydrostaticTable {
    let TableNodes { n: (nz, nh, nt), z0, dz, trim0: t0, dtrim: dt } = nodes;
    let n = nz * nh * nt;
    let mut data = vec![0.0; 8 * n * 3];
    for i in 0..nz {
        for j in 0..nh {
            for k in 0..nt {
                let (z, heel) =
                    (z0 + i as f64 * dz, -std::f64::consts::PI + j as f64 * 2.0 * std::f64::consts::PI / nh as f64);
                let trim = t0 + k as f64 * dt;
                let node = (i * nh + j) * nt + k;
                let mut put =
                    |p: usize, q: usize, r: usize, c: usize, v: f64| data[((p * 4 + q * 2 + r) * n + node) * 3 + c] = v;
                put(0, 0, 0, 0, weight - stiffness[0] * z);
                put(1, 0, 0, 0, -stiffness[0]);
                put(0, 0, 0, 1, -stiffness[1] * heel.sin());
                put(0, 1, 0, 1, -stiffness[1] * heel.cos());
                put(0, 0, 0, 2, -stiffness[2] * trim.sin());
                put(0, 0, 1, 2, -stiffness[2] * trim.cos());
            }
        }
    }
    HydrostaticTable::new(z0, dz, nz, nh, t0, dt, nt, &data, None, cog_to_reference).expect("a valid table")
}
