//! Forward kinematics: the placement of every body and frame, p = k(q), eq. (5).

use nalgebra::{Rotation3, Translation3, UnitQuaternion};

use crate::data::Data;
use crate::math::{Iso3, Mat3, Vec3, mul3};
use crate::model::{Body, FrameId, Model};

/// `parent_from_body` of one body at joint coordinate `qi`: the fixed placement composed with
/// the joint motion (rotation about or translation along the body z axis).
#[inline(always)]
pub(crate) fn joint_placement(body: &Body, qi: f64) -> (Mat3, Vec3) {
    if body.prismatic {
        let z = body.rot.column(2);
        (body.rot, body.trans + z * qi)
    } else {
        let (s, c) = crate::math::sin_cos(qi);
        (rot_times_rz(&body.rot, s, c), body.trans)
    }
}

/// [`joint_placement`] with (sin q_i, cos q_i) = (s, c) given (ignored for a prismatic joint).
#[inline(always)]
pub(crate) fn joint_placement_sc(body: &Body, qi: f64, s: f64, c: f64) -> (Mat3, Vec3) {
    if body.prismatic {
        let z = body.rot.column(2);
        (body.rot, body.trans + z * qi)
    } else {
        (rot_times_rz(&body.rot, s, c), body.trans)
    }
}

/// `r · Rz(θ)` with (sin θ, cos θ) = (s, c): only the first two columns mix.
#[inline(always)]
pub(crate) fn rot_times_rz(r: &Mat3, s: f64, c: f64) -> Mat3 {
    let c0 = r.column(0);
    let c1 = r.column(1);
    let x = c0 * c + c1 * s;
    let y = c1 * c - c0 * s;
    Mat3::from_columns(&[x, y, r.column(2).into_owned()])
}

/// Fills the joint placements `parent_from_body` at `q` (scratch for the dynamics).
#[inline(always)]
pub(crate) fn update_local(model: &Model, data: &mut Data, q: &[f64]) {
    debug_assert_eq!(q.len(), model.nq());
    let n = q.len();
    let (sn, cs) = (&mut data.sn[..n], &mut data.cs[..n]);
    crate::math::sin_cos_into(q, sn, cs);
    let it = model.bodies[..n]
        .iter()
        .zip(q)
        .zip(sn.iter().zip(cs.iter()))
        .zip(data.local_rot[..n].iter_mut().zip(&mut data.local_pos[..n]));
    for (((body, &qi), (&s, &c)), (lr, lp)) in it {
        (*lr, *lp) = joint_placement_sc(body, qi, s, c);
    }
}

/// Composes the joint placements of the first `n` bodies (all of them) into `base_from_body`
/// (after [`update_local`]). The chain is
/// serial (body i − 1 is the parent of body i): the running placement stays in registers
/// instead of being read back from the store of the previous iteration.
#[inline(always)]
pub(crate) fn update_world(model: &Model, data: &mut Data, n: usize) {
    let mut rw = Mat3::identity();
    let mut pw = Vec3::zeros();
    let it = model.bodies[..n]
        .iter()
        .zip(data.local_rot[..n].iter().zip(&data.local_pos[..n]))
        .zip(data.body_rot[..n].iter_mut().zip(&mut data.body_pos[..n]));
    for (i, ((body, (r, p)), (bo, po))) in it.enumerate() {
        debug_assert_eq!(body.parent, i.checked_sub(1));
        if i == 0 {
            rw = *r;
            pw = *p;
        } else {
            pw += rw * p;
            rw = mul3(&rw, r);
        }
        *bo = rw;
        *po = pw;
    }
}

/// Forward kinematics: fills `data.body_rot`, `data.body_pos` (`base_from_body` of every body)
/// at the joint coordinates `q` [rad or m]. Frames are then read with [`frame_placement`],
/// [`frame_position`] and [`frame_rotation`]; p = k(q), eq. (5).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    update_local(model, data, q);
    update_world(model, data, q.len());
    data.stamp_kinematics(q);
}

/// Origin of a frame in base coordinates [m], after [`forward_kinematics`]: p = k(q), eq. (5).
#[inline]
pub fn frame_position(model: &Model, data: &Data, frame: FrameId) -> Vec3 {
    let f = &model.frames[frame.0];
    match f.body {
        None => f.trans,
        Some(b) => data.body_pos[b] + data.body_rot[b] * f.trans,
    }
}

/// Rotation of `base_from_frame`, after [`forward_kinematics`].
#[inline]
pub fn frame_rotation(model: &Model, data: &Data, frame: FrameId) -> Mat3 {
    let f = &model.frames[frame.0];
    match f.body {
        None => f.rot,
        Some(b) => mul3(&data.body_rot[b], &f.rot),
    }
}

/// `base_from_frame` as an isometry, after [`forward_kinematics`].
pub fn frame_placement(model: &Model, data: &Data, frame: FrameId) -> Iso3 {
    let r = Rotation3::from_matrix_unchecked(frame_rotation(model, data, frame));
    let p = frame_position(model, data, frame);
    Iso3::from_parts(
        Translation3::from(p),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}
