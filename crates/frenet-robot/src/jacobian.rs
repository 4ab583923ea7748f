//! The frame Jacobian J(q) of eq. (6), expressed in base-frame axes at the frame origin
//! (Pinocchio's LOCAL_WORLD_ALIGNED); its linear rows are J_v = ∂k/∂q of eq. (7).

use crate::data::Data;
use crate::fixed::with_known_len;
use crate::kinematics::{frame_position, frame_rotation, placements_n};
use crate::math::{Mat3, Vec3};
use crate::model::{FrameId, Model};

/// Fills `data.jac` (6×n) with the Jacobian of `frame`, after
/// [`crate::forward_kinematics`]: column j of a revolute joint is `(z_j × (p − o_j), z_j)`, of a
/// prismatic joint `(z_j, 0)`, with z_j the joint axis and o_j its origin in base coordinates and
/// p the frame origin; columns of joints that do not move the frame are zero.
/// (ṗ, ω) = J q̇, eq. (6); J_v = rows 0..3, eq. (7).
pub fn frame_jacobian(model: &Model, data: &mut Data, frame: FrameId) {
    let p = frame_position(model, data, frame);
    fill_columns(model, data, frame, &p);
}

#[inline(always)]
fn fill_columns(model: &Model, data: &mut Data, frame: FrameId, p: &Vec3) {
    // On a chain (body i − 1 is the parent of body i) the joints moving the frame are 0..=b;
    // the other columns are zero. Column-major storage: column j is jac[6j..6j + 6].
    let n = model.nq();
    let moving = model.frames[frame.0].body.map_or(0, |b| b + 1);
    let jac = &mut data.jac.as_mut_slice()[..6 * n];
    let (cols, zero) = jac.split_at_mut(6 * moving);
    zero.fill(0.0);
    let placements = data.body_rot.iter().zip(&data.body_pos);
    for ((col, body), (r, o)) in cols.chunks_exact_mut(6).zip(&model.bodies).zip(placements) {
        let z = r.column(2);
        let (v, w) = if body.prismatic {
            (z.into_owned(), Vec3::zeros())
        } else {
            (z.cross(&(p - o)), z.into_owned())
        };
        col.copy_from_slice(&[v.x, v.y, v.z, w.x, w.y, w.z]);
    }
}

/// The controller's per-tick call: forward kinematics at `q` and the Jacobian of `frame` in one
/// pass. Returns the frame origin p = k(q), eq. (5) [m], fills `data.jac` (J_v = rows 0..3,
/// eq. (7)) and `data.body_rot` / `data.body_pos` as [`crate::forward_kinematics`] does.
pub fn position_and_jacobian(model: &Model, data: &mut Data, q: &[f64], frame: FrameId) -> Vec3 {
    debug_assert_eq!(q.len(), model.nq());
    with_known_len(
        model.nq(),
        #[inline(always)]
        |n| placements_n(model, data, &q[..n], n),
    );
    data.stamp_kinematics(q);
    let p = frame_position(model, data, frame);
    fill_columns(model, data, frame, &p);
    p
}

/// [`position_and_jacobian`] with the frame's rotation: returns (p, R) with p = k(q), eq. (5)
/// [m], and R(q) the rotation of `base_from_frame` (tool axes in base coordinates), from the
/// same placements (one 3×3 product more). J_ω = rows 3..6 of `data.jac`, ω = J_ω q̇ in base axes.
pub fn pose_and_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
) -> (Vec3, Mat3) {
    let p = position_and_jacobian(model, data, q, frame);
    (p, frame_rotation(model, data, frame))
}
