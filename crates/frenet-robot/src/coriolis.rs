//! A Coriolis matrix C(q, q̇) of eq. (8) with Ṁ − 2C skew-symmetric, computed in base (world)
//! coordinates from the body Jacobians.
//!
//! With the spatial Jacobian J_k of body k (its columns are the joint motion subspaces S_j of
//! the joints that move it, in base coordinates), its spatial inertia I_k and velocity
//! v_k = J_k q̇, the bias forces of the body are I_k J̇_k q̇ + v_k ×* I_k v_k. The body Coriolis
//! factor B_k = ½ (v_k×* I_k − I_k v_k× + (I_k v_k)⊼), with (h⊼) v = v ×* h, satisfies
//! B_k v_k = v_k ×* I_k v_k and İ_k − 2B_k = −(I_k v_k)⊼ skew. Then
//! C = Σ_k J_kᵀ (I_k J̇_k + B_k J_k) gives C q̇ = the Coriolis and centrifugal forces and
//! Ṁ − 2C = Σ_k (J̇_kᵀ I_k J_k − J_kᵀ I_k J̇_k) + J_kᵀ (İ_k − 2B_k) J_k, skew-symmetric.
//! On a chain, with composite sums I^c_k = Σ_{l≥k} I_l and B^c_k = Σ_{l≥k} B_l:
//! C_ij = S_iᵀ (I^c_m Ṡ_j + B^c_m S_j), m = max(i, j), and Ṡ_j = v_j ×ₘ S_j.

use nalgebra::{DMatrix, Matrix3, Matrix6, Vector6};

use crate::data::Data;
use crate::kinematics::forward_kinematics;
use crate::math::{Vec3, skew};
use crate::model::Model;
use crate::spatial::Inertia;

fn set_block(m: &mut Matrix6<f64>, r: usize, c: usize, b: &Matrix3<f64>) {
    m.fixed_view_mut::<3, 3>(r, c).copy_from(b);
}

/// The 6×6 spatial inertia `[[Ī, [h]×], [[h]×ᵀ, m 1]]`.
fn inertia6(i: &Inertia) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    let hx = skew(&i.h);
    set_block(&mut m, 0, 0, &i.i);
    set_block(&mut m, 0, 3, &hx);
    set_block(&mut m, 3, 0, &hx.transpose());
    set_block(&mut m, 3, 3, &Matrix3::from_diagonal_element(i.m));
    m
}

/// Motion cross-product matrix `v×ₘ = [[ω×, 0], [v×, ω×]]`.
fn crm(v: &Vector6<f64>) -> Matrix6<f64> {
    let w = Vec3::new(v[0], v[1], v[2]);
    let l = Vec3::new(v[3], v[4], v[5]);
    let mut m = Matrix6::zeros();
    let wx = skew(&w);
    set_block(&mut m, 0, 0, &wx);
    set_block(&mut m, 3, 0, &skew(&l));
    set_block(&mut m, 3, 3, &wx);
    m
}

/// `(h⊼)` with `(h⊼) v = v ×* h`: `[[−n×, −f×], [−f×, 0]]` (skew-symmetric).
fn crf_bar(h: &Vector6<f64>) -> Matrix6<f64> {
    let n = Vec3::new(h[0], h[1], h[2]);
    let f = Vec3::new(h[3], h[4], h[5]);
    let mut m = Matrix6::zeros();
    let fx = -skew(&f);
    set_block(&mut m, 0, 0, &(-skew(&n)));
    set_block(&mut m, 0, 3, &fx);
    set_block(&mut m, 3, 0, &fx);
    m
}

/// The Coriolis matrix C(q, q̇) of eq. (8) [N·m·s/rad …] at joint positions `q` and velocities
/// `v`: C(q, q̇) q̇ is the vector of Coriolis and centrifugal forces (`nonlinear_effects − g`) and
/// Ṁ − 2C is skew-symmetric. Result in `data.c`, also returned; also fills the placements of
/// `data` as [`crate::forward_kinematics`] does.
pub fn coriolis_matrix<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
) -> &'d DMatrix<f64> {
    debug_assert_eq!(v.len(), model.nq());
    forward_kinematics(model, data, q);
    let n = model.nq();
    let mut vel = Vector6::zeros();
    for k in 0..n {
        let body = &model.bodies[k];
        let r = data.body_rot[k];
        let o = data.body_pos[k];
        let z = r.column(2).into_owned();
        let s = if body.prismatic {
            Vector6::new(0.0, 0.0, 0.0, z.x, z.y, z.z)
        } else {
            let l = o.cross(&z);
            Vector6::new(z.x, z.y, z.z, l.x, l.y, l.z)
        };
        // The chain: v_k = v_{k−1} + S_k q̇_k.
        vel += s * v[k];
        let vx = crm(&vel);
        let i6 = inertia6(&body.inertia.in_parent(&r, &o));
        let h = i6 * vel;
        // B = ½ (v×* I − I v× + (I v)⊼), with v×* = −(v×ₘ)ᵀ.
        let b = (-(vx.transpose() * i6) - i6 * vx + crf_bar(&h)) * 0.5;
        data.s_w[k] = s;
        data.sd_w[k] = vx * s;
        data.ic6[k] = i6;
        data.bc6[k] = b;
    }
    for k in (0..n.saturating_sub(1)).rev() {
        let (ic_next, bc_next) = (data.ic6[k + 1], data.bc6[k + 1]);
        data.ic6[k] += ic_next;
        data.bc6[k] += bc_next;
    }
    for i in 0..n {
        let si = data.s_w[i];
        let f1 = data.ic6[i] * si;
        let f2 = data.bc6[i].tr_mul(&si);
        for j in 0..=i {
            data.c[(i, j)] = f1.dot(&data.sd_w[j]) + f2.dot(&data.s_w[j]);
        }
        let g = data.ic6[i] * data.sd_w[i] + data.bc6[i] * si;
        for r in 0..i {
            data.c[(r, i)] = data.s_w[r].dot(&g);
        }
    }
    &data.c
}
