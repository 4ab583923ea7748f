//! Forward kinematics: the placement of every body and frame, p = k(q), eq. (5).

use nalgebra::{Rotation3, Translation3, UnitQuaternion};

use crate::data::Data;
use crate::fixed::with_known_len;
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

/// `base_from_body` of the `n` = [`Model::nq`] bodies at `q` into `data.body_rot`,
/// `data.body_pos`: R_i = R_{i−1} Rx(α_i) Rz(φ_i), φ_i = q_i + γ_i (γ_i for a prismatic joint),
/// every placement but the first being Rx(α) Rz(γ) (see `model::align_body_frames`); the
/// running placement stays in registers (body i − 1 is the parent of body i). Leaves
/// (sin φ_i, cos φ_i) in `data.sn`, `data.cs`. The one forward kinematics of the crate, so that
/// every algorithm leaves bitwise the same placements.
#[inline(always)]
pub(crate) fn placements_n(model: &Model, data: &mut Data, q: &[f64], n: usize) {
    let bodies = &model.bodies[..n];
    let q = &q[..n];
    let phi = &mut data.phi[..n];
    for i in 0..n {
        let b = &bodies[i];
        phi[i] = if b.prismatic { b.gamma } else { q[i] + b.gamma };
    }
    let (sn, cs) = (&mut data.sn[..n], &mut data.cs[..n]);
    crate::math::sin_cos_into(phi, sn, cs);
    let (body_rot, body_pos) = (&mut data.body_rot[..n], &mut data.body_pos[..n]);
    let mut w = Mat3::identity();
    let mut o = Vec3::zeros();
    for i in 0..n {
        let b = &bodies[i];
        debug_assert_eq!(b.parent, i.checked_sub(1));
        if i == 0 {
            w = rot_times_rz(&b.rot, sn[0], cs[0]);
            o = b.trans;
            if b.prismatic {
                o += b.rot.column(2) * q[0];
            }
        } else {
            // R Rx(α): columns 1 and 2 mix; then Rz(φ): columns 0 and 1. The translation has no
            // z component but along the joint axis (the new z) for a prismatic joint.
            let [ca, sa, ..] = b.rx;
            let (c0, c1, c2) = (w.column(0), w.column(1), w.column(2));
            o += c0 * b.trans.x + c1 * b.trans.y;
            let y = c1 * ca + c2 * sa;
            let z = c2 * ca - c1 * sa;
            if b.prismatic {
                o += z * q[i];
            }
            let (s, c) = (sn[i], cs[i]);
            let x = c0 * c + y * s;
            let y = y * c - c0 * s;
            w = Mat3::from_columns(&[x, y, z]);
        }
        body_rot[i] = w;
        body_pos[i] = o;
    }
}

/// The translation of `parent_from_body` of a body but the first (whose `rot` is Rx(α) Rz(γ)
/// and `trans.z` = 0) at joint coordinate `qi`.
#[inline(always)]
pub(crate) fn joint_translation(b: &Body, qi: f64) -> Vec3 {
    if b.prismatic {
        let [ca, sa, ..] = b.rx;
        b.trans + Vec3::new(0.0, -sa, ca) * qi
    } else {
        b.trans
    }
}

/// Forward kinematics: fills `data.body_rot`, `data.body_pos` (`base_from_body` of every body)
/// at the joint coordinates `q` [rad or m]. Frames are then read with [`frame_placement`],
/// [`frame_position`] and [`frame_rotation`]; p = k(q), eq. (5).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    debug_assert_eq!(q.len(), model.nq());
    with_known_len(
        model.nq(),
        #[inline(always)]
        |n| placements_n(model, data, q, n),
    );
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
