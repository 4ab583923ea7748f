//! The composite-rigid-body algorithm: the joint-space inertia matrix M(q) of eq. (8).

use nalgebra::DMatrix;

use crate::data::Data;
use crate::fixed::with_known_len;
use crate::kinematics::{update_local, update_world};
use crate::math::Vec3;
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion};

/// The joint-space inertia matrix M(q) of eq. (8) [kg·m², kg·m, kg] at `q`, armature added to the
/// diagonal. Composite inertias I^c_i are accumulated from the tip to the base in body
/// coordinates; M_ii = S_iᵀ I^c_i S_i, and M_ji = S_jᵀ (I^c_i S_i) for j < i with both factors
/// taken to base coordinates (independent products instead of a chain of transforms per column).
/// Both triangles of `data.m` are filled; also returned. Fills the placements of `data` as
/// [`crate::forward_kinematics`] does.
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
    debug_assert_eq!(q.len(), model.nq());
    with_known_len(
        model.nq(),
        #[inline(always)]
        |n| crba_n(model, data, &q[..n], n),
    );
    &data.m
}

/// [`crba`] for the `n` = [`Model::nq`] bodies.
#[inline(always)]
fn crba_n(model: &Model, data: &mut Data, q: &[f64], n: usize) {
    update_local(model, data, q);
    update_world(model, data, n);
    data.stamp_kinematics(q);
    // Slices of length n: with n a constant (see `crate::fixed`) the indexing is check-free.
    let bodies = &model.bodies[..n];
    let armature = &model.armature[..n];
    let (body_rot, body_pos) = (&data.body_rot[..n], &data.body_pos[..n]);
    let (local_rot, local_pos) = (&data.local_rot[..n], &data.local_pos[..n]);
    let (f, a) = (&mut data.f[..n], &mut data.a[..n]);
    let m = &mut data.m.as_mut_slice()[..n * n];
    // The model is a serial chain (body i − 1 is the parent of body i), so the composite
    // inertia is a running value (kept in registers, not re-read from memory) and the loops
    // below write every entry of M.
    let mut ici = Inertia::default();
    for i in (0..n).rev() {
        let body = &bodies[i];
        debug_assert_eq!(body.parent, i.checked_sub(1));
        ici = ici.add(&body.inertia);
        // I^c_i S_i and S_i in base coordinates; the zero entries of the local I^c_i S_i are
        // skipped explicitly (the compiler may not drop a product by 0.0).
        let r = &body_rot[i];
        let o = &body_pos[i];
        let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
        let h = &ici.h;
        let (n_w, f_w, mii) = if body.prismatic {
            // n = (h_y, −h_x, 0), f = (0, 0, m).
            (c0 * h.y - c1 * h.x, c2 * ici.m, ici.m)
        } else {
            // n = Ī e_z, f = (−h_y, h_x, 0).
            let iz = ici.i.column(2);
            (
                c0 * iz[0] + c1 * iz[1] + c2 * iz[2],
                c1 * h.x - c0 * h.y,
                iz[2],
            )
        };
        // Column-major storage: entry (j, i) at i·n + j.
        m[i * n + i] = mii + armature[i];
        f[i] = Force {
            n: n_w + o.cross(&f_w),
            f: f_w,
        };
        let z = r.column(2).into_owned();
        a[i] = if body.prismatic {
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
        if i > 0 {
            ici = ici.in_parent(&local_rot[i], &local_pos[i]);
        }
    }
    for i in 0..n {
        let fw = f[i];
        for j in 0..i {
            let mji = a[j].dot(&fw);
            m[i * n + j] = mji;
            m[j * n + i] = mji;
        }
    }
}
