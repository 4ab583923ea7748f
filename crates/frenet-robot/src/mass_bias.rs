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

use crate::data::Data;
use crate::fixed::with_known_len;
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
    with_known_len(
        model.nq(),
        #[inline(always)]
        |n| mass_and_bias_after_fk::<true>(model, data, &v[..n], n),
    );
}

/// M, and n if `BIAS` (from the velocities `v`, ignored otherwise), from the placements in
/// `data` (which must be those at the q wanted), for the `n` = [`Model::nq`] bodies. Without
/// the bias this is the composite-rigid-body algorithm of [`crate::crba`].
#[inline(always)]
pub(crate) fn mass_and_bias_after_fk<const BIAS: bool>(
    model: &Model,
    data: &mut Data,
    v: &[f64],
    n: usize,
) {
    // Slices of length n: with n a constant (see `crate::fixed`) the indexing is check-free.
    let bodies = &model.bodies[..n];
    let armature = &model.armature[..n];
    let (body_rot, body_pos) = (&data.body_rot[..n], &data.body_pos[..n]);
    let (ic, s, f) = (&mut data.ic[..n], &mut data.s[..n], &mut data.f[..n]);
    let nle = &mut data.nle.as_mut_slice()[..n];
    let m = &mut data.m.as_mut_slice()[..n * n];
    // Base-frame inertias and joint subspaces: independent per body (no chain of transforms
    // through the composite inertia), and a small working set per pass.
    for i in 0..n {
        let body = &bodies[i];
        debug_assert_eq!(body.parent, i.checked_sub(1));
        let (r, o) = (&body_rot[i], &body_pos[i]);
        let z = r.column(2).into_owned();
        s[i] = if body.prismatic {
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
        ic[i] = body.inertia.in_parent(r, o);
    }
    if BIAS {
        // Velocities and bias accelerations (the only chain), then the body forces.
        let (vw, aw) = (&mut data.v[..n], &mut data.a[..n]);
        let mut vp = Motion::default();
        let mut ap = Motion {
            w: Vec3::zeros(),
            v: -model.gravity,
        };
        for i in 0..n {
            let (si, qd) = (&s[i], v[i]);
            let sq = Motion {
                w: si.w * qd,
                v: si.v * qd,
            };
            ap = Motion {
                w: ap.w + vp.w.cross(&sq.w),
                v: ap.v + vp.v.cross(&sq.w) + vp.w.cross(&sq.v),
            };
            vp = Motion {
                w: vp.w + sq.w,
                v: vp.v + sq.v,
            };
            vw[i] = vp;
            aw[i] = ap;
        }
        for i in 0..n {
            let (iw, vi) = (&ic[i], &vw[i]);
            let h = iw.mul_motion(vi);
            f[i] = iw.mul_motion(&aw[i]) + vi.cross_force(&h);
        }
    }
    // Backward: subtree forces and composite inertias; n_i and column i of M.
    let mut fc = Force::default();
    let mut icc = Inertia::default();
    for i in (0..n).rev() {
        icc = icc.add(&ic[i]);
        let si = s[i];
        if BIAS {
            fc += f[i];
            nle[i] = si.dot(&fc);
        }
        let fi = icc.mul_motion(&si);
        // Column and row i of M (column-major: entry (j, i) at i·n + j): M_ji = S_jᵀ F_i.
        for j in 0..i {
            let mji = s[j].dot(&fi);
            m[i * n + j] = mji;
            m[j * n + i] = mji;
        }
        m[i * n + i] = si.dot(&fi) + armature[i];
    }
}
