//! Forward dynamics through the joint-space inertia matrix: q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q)),
//! eq. (8), by M(q) and C q̇ + g in one pass ([`crate::mass_matrix_and_bias`]) and a Cholesky
//! solve.

use nalgebra::DVector;

use crate::data::Data;
use crate::error::NotPositiveDefinite;
use crate::linalg::{cholesky_in_place, cholesky_solve_in_place};
use crate::mass_bias::mass_matrix_and_bias;
use crate::model::Model;

/// Forward dynamics via M(q) and its Cholesky factor. Result in `data.q_ddot`; also fills
/// `data.m` (M(q), armature included) and `data.nle` (C q̇ + g). Fails only if M is not
/// numerically positive definite.
pub fn forward_dynamics_crba<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'d DVector<f64>, NotPositiveDefinite> {
    debug_assert_eq!(tau.len(), model.nq());
    mass_matrix_and_bias(model, data, q, v);
    data.chol.copy_from(&data.m);
    cholesky_in_place(&mut data.chol)?;
    for i in 0..model.nq() {
        data.q_ddot[i] = tau[i] - data.nle[i];
    }
    cholesky_solve_in_place(&data.chol, &mut data.q_ddot);
    Ok(&data.q_ddot)
}
