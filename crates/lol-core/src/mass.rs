//! The ship's 6x6 rigid-body mass matrices: moving one given about a point to the COG
//! (the added mass of a radiation model, the early stop's feed-through weights) and
//! checking and inverting the body mass with its added mass.

use crate::error::{Error, Result};
use crate::rotations::skew;
use nalgebra::{Matrix6, Vector3};

/// The rigid-body transfer of a 6x6 mass matrix given about point P to the COG G:
/// `v_P = T v_G` with `T = [[E, -skew(r_GP)], [0, E]]`, so `A_G = T^T A_P T`.
pub fn transfer_to_cog(a_p: &Matrix6<f64>, cog_to_reference: &Vector3<f64>) -> Matrix6<f64> {
    let mut t = Matrix6::identity();
    t.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(cog_to_reference)));
    t.transpose() * a_p * t
}

/// Checks a 6x6 body mass matrix and returns its inverse (Cholesky).
pub fn invert_body_mass(m: &Matrix6<f64>) -> Result<Matrix6<f64>> {
    nalgebra::Cholesky::new(*m)
        .map(|c| c.inverse())
        .ok_or_else(|| Error::invalid("ship mass with added mass", "is not positive definite"))
}
