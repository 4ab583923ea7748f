//! The frame Jacobian J(q) of eq. (6), expressed in base-frame axes at the frame origin
//! (Pinocchio's LOCAL_WORLD_ALIGNED); its linear rows are J_v = ∂k/∂q of eq. (7).

use crate::data::Data;
use crate::fixed::with_known_len;
use crate::kinematics::{frame_position, joint_placement_sc, rot_times_rz};
use crate::math::{Mat3, Vec3, mul3};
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

/// `base_from_body` of the `n` bodies of the chain (body i − 1 is the parent of body i), the
/// running placement kept in registers.
#[inline(always)]
fn placements_n(model: &Model, data: &mut Data, q: &[f64], n: usize) {
    let bodies = &model.bodies[..n];
    let (sn, cs) = (&mut data.sn[..n], &mut data.cs[..n]);
    crate::math::sin_cos_into(q, sn, cs);
    let (body_rot, body_pos) = (&mut data.body_rot[..n], &mut data.body_pos[..n]);
    let mut rw = Mat3::identity();
    let mut pw = Vec3::zeros();
    for i in 0..n {
        let body = &bodies[i];
        debug_assert_eq!(body.parent, i.checked_sub(1));
        if i == 0 {
            (rw, pw) = joint_placement_sc(body, q[i], sn[i], cs[i]);
        } else if body.prismatic {
            let r = mul3(&rw, &body.rot);
            pw = pw + rw * body.trans + r.column(2) * q[i];
            rw = r;
        } else {
            pw += rw * body.trans;
            rw = rot_times_rz(&mul3(&rw, &body.rot), sn[i], cs[i]);
        }
        body_rot[i] = rw;
        body_pos[i] = pw;
    }
}
