//! The recursive Newton–Euler algorithm (inverse dynamics) in body coordinates, with gravity
//! entering as the base acceleration: τ = M(q) q̈ + C(q, q̇) q̇ + D(q), eq. (8).

use nalgebra::DVector;

use crate::data::Data;
use crate::kinematics::joint_placement_sc;
use crate::math::Vec3;
use crate::model::Model;
use crate::spatial::{Force, Motion};

/// `v ×ₘ (S q̇)` for S = (e_z, 0) (revolute) or (0, e_z) (prismatic).
#[inline(always)]
pub(crate) fn cross_joint_motion(v: &Motion, prismatic: bool, qd: f64) -> Motion {
    // w × e_z = (w_y, −w_x, 0)
    let zx = |w: &Vec3| Vec3::new(w.y * qd, -w.x * qd, 0.0);
    if prismatic {
        Motion {
            w: Vec3::zeros(),
            v: zx(&v.w),
        }
    } else {
        Motion {
            w: zx(&v.w),
            v: zx(&v.v),
        }
    }
}

/// The component of a force along the joint motion subspace: Sᵀ f.
#[inline(always)]
pub(crate) fn joint_force(f: &Force, prismatic: bool) -> f64 {
    if prismatic { f.f.z } else { f.n.z }
}

/// Which terms enter one RNEA pass.
#[derive(Clone, Copy)]
enum Terms<'a> {
    /// velocities, accelerations, gravity
    Full(&'a [f64], &'a [f64]),
    /// velocities and gravity (a = 0)
    Nle(&'a [f64]),
    /// gravity only (v = a = 0)
    Gravity,
}

/// `w × (x e_z)` = (w_y x, −w_x x, 0).
#[inline(always)]
fn cross_z(w: &Vec3, x: f64) -> Vec3 {
    Vec3::new(w.y * x, -w.x * x, 0.0)
}

/// The forward pass of the classic (non-spatial) Newton–Euler recursion in body coordinates:
/// angular velocity ω, angular acceleration ω̇ and the linear acceleration `lin` of the body
/// origin (gravity entering as the base acceleration −g), then the force and the moment about
/// the body origin, f = m a + ω̇ × h + ω × (ω × h) and n = Ī ω̇ + ω × Ī ω + h × a (h = m c, Ī
/// about the origin). Body i's parent is body i − 1 (a serial chain). Fills `data.local_*` and
/// `data.f`.
#[inline(always)]
fn pass(model: &Model, data: &mut Data, q: &[f64], terms: Terms<'_>) {
    debug_assert_eq!(q.len(), model.nq());
    let mut w = Vec3::zeros();
    let mut wd = Vec3::zeros();
    let mut lin = -model.gravity;
    crate::math::sin_cos_into(q, &mut data.sn, &mut data.cs);
    let bodies = model
        .bodies
        .iter()
        .zip(q)
        .zip(data.local_rot.iter_mut().zip(&mut data.local_pos))
        .zip(data.f.iter_mut().zip(data.sn.iter().zip(&data.cs)));
    for (i, (((body, &qi), (lr, lp)), (fo, (&sn, &cs)))) in bodies.enumerate() {
        debug_assert_eq!(body.parent, i.checked_sub(1));
        let (r, p) = joint_placement_sc(body, qi, sn, cs);
        *lr = r;
        *lp = p;
        // Parent quantities at the child origin, then in child coordinates.
        let lin_p = match terms {
            Terms::Gravity => lin,
            _ => lin + wd.cross(&p) + w.cross(&w.cross(&p)),
        };
        lin = r.tr_mul(&lin_p);
        let inertia = &body.inertia;
        let (fi, ni) = match terms {
            Terms::Gravity => (lin * inertia.m, inertia.h.cross(&lin)),
            Terms::Nle(v) | Terms::Full(v, _) => {
                let (qd, qdd) = match terms {
                    Terms::Full(_, a) => (v[i], a[i]),
                    _ => (v[i], 0.0),
                };
                let wp = r.tr_mul(&w);
                wd = r.tr_mul(&wd);
                if body.prismatic {
                    w = wp;
                    lin += cross_z(&w, 2.0 * qd);
                    lin.z += qdd;
                } else {
                    w = wp;
                    w.z += qd;
                    wd += cross_z(&wp, qd);
                    wd.z += qdd;
                }
                let h = &inertia.h;
                let wh = w.cross(h);
                let fi = lin * inertia.m + wd.cross(h) + w.cross(&wh);
                let ni = inertia.i * wd + w.cross(&(inertia.i * w)) + h.cross(&lin);
                (fi, ni)
            }
        };
        *fo = Force { n: ni, f: fi };
    }
}

#[inline(always)]
fn backward(model: &Model, data: &mut Data, qdd: Option<&[f64]>, out: Out) {
    for i in (0..model.bodies.len()).rev() {
        let body = &model.bodies[i];
        let fi = data.f[i];
        let mut t = joint_force(&fi, body.prismatic);
        if let Some(a) = qdd {
            t += model.armature[i] * a[i];
        }
        match out {
            Out::Tau => data.tau[i] = t,
            Out::Nle => data.nle[i] = t,
            Out::G => data.g[i] = t,
        }
        if let Some(j) = body.parent {
            let fp = fi.in_parent(&data.local_rot[i], &data.local_pos[i]);
            data.f[j] += fp;
        }
    }
}

#[derive(Clone, Copy)]
enum Out {
    Tau,
    Nle,
    G,
}

/// Inverse dynamics: τ = M(q) q̈ + C(q, q̇) q̇ + g(q), eq. (8) (armature included), for joint
/// positions `q` [rad or m], velocities `v` and accelerations `a`. Result in `data.tau`
/// [N·m or N], also returned.
pub fn rnea<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> &'d DVector<f64> {
    debug_assert_eq!(v.len(), model.nq());
    debug_assert_eq!(a.len(), model.nq());
    pass(model, data, q, Terms::Full(v, a));
    backward(model, data, Some(a), Out::Tau);
    &data.tau
}

/// Nonlinear effects C(q, q̇) q̇ + g(q) (RNEA with q̈ = 0). Result in `data.nle` [N·m or N]
/// (`data.tau` is left untouched), also returned.
pub fn nonlinear_effects<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
) -> &'d DVector<f64> {
    debug_assert_eq!(v.len(), model.nq());
    pass(model, data, q, Terms::Nle(v));
    backward(model, data, None, Out::Nle);
    &data.nle
}

/// Generalized gravity g(q) = D(q) of eq. (8) (RNEA with q̇ = q̈ = 0). Result in `data.g`
/// [N·m or N], also returned.
pub fn gravity<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DVector<f64> {
    pass(model, data, q, Terms::Gravity);
    backward(model, data, None, Out::G);
    &data.g
}
