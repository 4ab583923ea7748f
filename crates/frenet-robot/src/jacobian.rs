//! The frame Jacobian J(q) of eq. (6), expressed in base-frame axes at the frame origin
//! (Pinocchio's LOCAL_WORLD_ALIGNED); its linear rows are J_v = ∂k/∂q of eq. (7).

use crate::data::Data;
use crate::fixed::with_known_len;
use crate::kinematics::{frame_position, placements_n};
use crate::math::Vec3;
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
    // On a chain the joints moving the frame are 0..=b; the other columns are zero.
    let mut b = model.frames[frame.0].body;
    let first_zero = b.map_or(0, |b| b + 1);
    for j in first_zero..model.nq() {
        data.jac.column_mut(j).fill(0.0);
    }
    while let Some(j) = b {
        let z = data.body_rot[j].column(2).into_owned();
        let mut col = data.jac.column_mut(j);
        if model.bodies[j].prismatic {
            col[0] = z.x;
            col[1] = z.y;
            col[2] = z.z;
            col[3] = 0.0;
            col[4] = 0.0;
            col[5] = 0.0;
        } else {
            let v = z.cross(&(p - data.body_pos[j]));
            col[0] = v.x;
            col[1] = v.y;
            col[2] = v.z;
            col[3] = z.x;
            col[4] = z.y;
            col[5] = z.z;
        }
        b = model.bodies[j].parent;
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
