//! Kinetic and potential energy of the arm.

use crate::data::Data;
use crate::kinematics::{forward_kinematics, joint_placement};
use crate::math::Vec3;
use crate::model::Model;
use crate::spatial::Motion;

/// Kinetic energy T = ½ Σ vᵢᵀ Iᵢ vᵢ + ½ Σ aᵢ q̇ᵢ² [J] (body velocities vᵢ, armature aᵢ), which
/// equals ½ q̇ᵀ M(q) q̇. Uses the velocity buffers of `data`.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> f64 {
    debug_assert_eq!(q.len(), model.nq());
    debug_assert_eq!(v.len(), model.nq());
    let mut t = 0.0;
    for (i, body) in model.bodies.iter().enumerate() {
        let (r, p) = joint_placement(body, q[i]);
        let mut vi = match body.parent {
            None => Motion::default(),
            Some(j) => data.v[j].in_child(&r, &p),
        };
        if body.prismatic {
            vi.v.z += v[i];
        } else {
            vi.w.z += v[i];
        }
        t += body.inertia.kinetic_energy(&vi) + 0.5 * model.armature[i] * v[i] * v[i];
        data.v[i] = vi;
    }
    t
}

/// Potential energy U = −Σ mᵢ g·cᵢ [J] of the moving bodies in the gravity field g of the model
/// (cᵢ the centres of mass in base coordinates; zero at the base origin; the fixed base links
/// are left out). g(q) = ∂U/∂q. Fills the placements of `data` as
/// [`crate::forward_kinematics`] does.
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    forward_kinematics(model, data, q);
    let mut mc = Vec3::zeros();
    for (i, body) in model.bodies.iter().enumerate() {
        mc += data.body_pos[i] * body.inertia.m + data.body_rot[i] * body.inertia.h;
    }
    -model.gravity.dot(&mc)
}
