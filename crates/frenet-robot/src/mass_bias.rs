//! The simulator's per-step dynamics in one pass: the joint-space inertia matrix M(q) and the
//! nonlinear effects n(q, q̇) = C(q, q̇) q̇ + g(q) of eq. (8), sharing the forward kinematics
//! (and reusing the placements that [`crate::position_and_jacobian`] left at the same q).
//!
//! Everything is computed in base (world) coordinates, about the base origin: each body's
//! inertia is taken to the base once, and then both the Newton–Euler recursion (velocities,
//! bias accelerations, forces) and the composite-rigid-body recursion are transform-free sums:
//! with S_i the joint motion subspace in base coordinates,
//! v_i = v_{i−1} + S_i q̇_i, a_i = a_{i−1} + v_{i−1} ×ₘ S_i q̇_i (a_0 = −gravity),
//! f_i = I_i a_i + v_i ×* I_i v_i, n_i = S_iᵀ Σ_{k≥i} f_k,
//! I^c_i = Σ_{k≥i} I_k, M_ji = S_jᵀ I^c_i S_i (j ≤ i, the model is a serial chain).

use nalgebra::DMatrix;

use crate::data::Data;
use crate::kinematics::forward_kinematics;
use crate::math::Vec3;
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion};

/// M(q) and n(q, q̇) = C(q, q̇) q̇ + g(q) of eq. (8) in one pass: fills `data.m` (both triangles,
/// armature on the diagonal, as [`crate::crba`]) and `data.nle` (as
/// [`crate::nonlinear_effects`]) for joint positions `q` [rad or m] and velocities `v`.
///
/// The forward kinematics is shared by both and is skipped when `data` already holds it at
/// bitwise the same `q` (e.g. right after [`crate::position_and_jacobian`]`(model, data, q, …)`
/// or [`crate::forward_kinematics`]); this is checked ([`Data::kinematics_at`]), so the result
/// never depends on what was called before. Afterwards `data.body_rot` / `data.body_pos` hold
/// the placements at `q`. `data.tau`, `data.g` and `data.jac` are left untouched.
pub fn mass_matrix_and_bias(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    debug_assert_eq!(q.len(), model.nq());
    debug_assert_eq!(v.len(), model.nq());
    if !data.kinematics_at(q) {
        forward_kinematics(model, data, q);
    }
    mass_and_bias_after_fk(model, data, v);
}

/// M and n from the placements in `data` (which must be those at the q wanted).
#[inline(always)]
fn mass_and_bias_after_fk(model: &Model, data: &mut Data, v: &[f64]) {
    let n = model.nq();
    // Forward: base-frame inertias, joint subspaces, velocities, bias accelerations, forces.
    let mut vp = Motion::default();
    let mut ap = Motion {
        w: Vec3::zeros(),
        v: -model.gravity,
    };
    let fwd = model
        .bodies
        .iter()
        .zip(v)
        .zip(data.body_rot.iter().zip(&data.body_pos))
        .zip(data.ic.iter_mut().zip(data.s.iter_mut()).zip(&mut data.f));
    for (i, (((body, &qd), (r, o)), ((ic, s), f))) in fwd.enumerate() {
        debug_assert_eq!(body.parent, i.checked_sub(1));
        let z = r.column(2).into_owned();
        let si = if body.prismatic {
            Motion {
                w: Vec3::zeros(),
                v: z,
            }
        } else {
            Motion {
                w: z,
                v: o.cross(&z),
            }
        };
        let iw = body.inertia.in_parent(r, o);
        *ic = iw;
        *s = si;
        let sq = Motion {
            w: si.w * qd,
            v: si.v * qd,
        };
        let ai = Motion {
            w: ap.w + vp.w.cross(&sq.w),
            v: ap.v + vp.v.cross(&sq.w) + vp.w.cross(&sq.v),
        };
        let vi = Motion {
            w: vp.w + sq.w,
            v: vp.v + sq.v,
        };
        let h = iw.mul_motion(&vi);
        *f = iw.mul_motion(&ai) + vi.cross_force(&h);
        vp = vi;
        ap = ai;
    }
    // Backward: subtree forces and composite inertias; n_i and column i of M.
    let mut fc = Force::default();
    let mut icc = Inertia::default();
    for i in (0..n).rev() {
        icc = icc.add(&data.ic[i]);
        let si = data.s[i];
        fc += data.f[i];
        data.nle[i] = si.dot(&fc);
        let fi = icc.mul_motion(&si);
        fill_column(&mut data.m, &data.s[..=i], &fi, model.armature[i]);
    }
}

/// Column and row i = `s.len() − 1` of M: M_ji = M_ij = S_jᵀ F_i, plus the armature on the
/// diagonal.
#[inline(always)]
fn fill_column(m: &mut DMatrix<f64>, s: &[Motion], fi: &Force, armature: f64) {
    let i = s.len() - 1;
    for (j, sj) in s.iter().enumerate() {
        let mji = sj.dot(fi);
        m[(j, i)] = mji;
        m[(i, j)] = mji;
    }
    m[(i, i)] += armature;
}
