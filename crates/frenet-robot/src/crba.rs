//! The composite-rigid-body algorithm: the joint-space inertia matrix M(q) of eq. (8).

use nalgebra::DMatrix;

use crate::data::Data;
use crate::kinematics::update_local;
use crate::math::Vec3;
use crate::model::Model;
use crate::rnea::joint_force;
use crate::spatial::{Force, Inertia};

/// `I S` for the joint motion subspace S = (e_z, 0) (revolute) or (0, e_z) (prismatic).
#[inline(always)]
pub(crate) fn inertia_times_joint(i: &Inertia, prismatic: bool) -> Force {
    if prismatic {
        Force {
            n: Vec3::new(i.h.y, -i.h.x, 0.0),
            f: Vec3::new(0.0, 0.0, i.m),
        }
    } else {
        Force {
            n: i.i.column(2).into_owned(),
            f: Vec3::new(-i.h.y, i.h.x, 0.0),
        }
    }
}

/// The joint-space inertia matrix M(q) of eq. (8) [kg·m², kg·m, kg] at `q`, armature added to the
/// diagonal. Composite inertias are accumulated from the tip to the base in body coordinates;
/// M_ij = S_jᵀ X… I^c_i S_i. Both triangles of `data.m` are filled; also returned.
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
    update_local(model, data, q);
    let n = model.nq();
    for i in 0..n {
        data.ic[i] = model.bodies[i].inertia;
    }
    // The model is a serial chain (every body is an ancestor or descendant of every other),
    // so the loops below write every entry of M.
    for i in (0..n).rev() {
        let body = &model.bodies[i];
        let ici = data.ic[i];
        let mut f = inertia_times_joint(&ici, body.prismatic);
        data.m[(i, i)] = joint_force(&f, body.prismatic) + model.armature[i];
        let mut j = i;
        while let Some(pj) = model.bodies[j].parent {
            f = f.in_parent(&data.local_rot[j], &data.local_pos[j]);
            j = pj;
            let mji = joint_force(&f, model.bodies[j].prismatic);
            data.m[(j, i)] = mji;
            data.m[(i, j)] = mji;
        }
        if let Some(p) = body.parent {
            let up = ici.in_parent(&data.local_rot[i], &data.local_pos[i]);
            data.ic[p] = data.ic[p].add(&up);
        }
    }
    &data.m
}
