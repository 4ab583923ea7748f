//! The composite-rigid-body algorithm: the joint-space inertia matrix M(q) of eq. (8).

use nalgebra::DMatrix;

use crate::data::Data;
use crate::fixed::with_known_len;
use crate::kinematics::{joint_translation, placements_n};
use crate::math::Vec3;
use crate::model::Model;
use crate::spatial::{Force, Inertia};

/// The joint-space inertia matrix M(q) of eq. (8) [kg·m², kg·m, kg] at `q`, armature added to the
/// diagonal. Composite inertias I^c_i are accumulated from the tip to the base in body
/// coordinates; M_ii = S_iᵀ I^c_i S_i, and M_ji = S_jᵀ (I^c_i S_i) for j < i with both factors
/// taken to base coordinates (independent products instead of a chain of transforms per column).
/// Both triangles of `data.m` are filled; also returned. Fills the placements of `data` as
/// [`crate::forward_kinematics`] does.
///
/// Every joint placement but the first is Rx(α_i) Rz(γ_i + q_i) (see
/// `model::align_body_frames`), so both the forward kinematics and the transforms of the
/// composite inertias are products by elementary rotations.
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
    debug_assert_eq!(q.len(), model.nq());
    with_known_len(
        model.nq(),
        #[inline(always)]
        |n| crba_n(model, data, &q[..n], n),
    );
    &data.m
}

/// A rigid-body inertia about a frame origin with the six entries of the symmetric rotational
/// inertia as scalars (the running composite inertia of [`crba`]).
#[derive(Clone, Copy)]
struct Composite {
    m: f64,
    h: Vec3,
    xx: f64,
    yy: f64,
    zz: f64,
    xy: f64,
    xz: f64,
    yz: f64,
}

impl Composite {
    #[inline(always)]
    fn add(&mut self, b: &Inertia) {
        let i = &b.i;
        self.m += b.m;
        self.h += b.h;
        self.xx += i[(0, 0)];
        self.yy += i[(1, 1)];
        self.zz += i[(2, 2)];
        self.xy += i[(1, 0)];
        self.xz += i[(2, 0)];
        self.yz += i[(2, 1)];
    }

    /// Coordinates turned by Rz(θ), (sin θ, cos θ) = (s, c): Rz I Rzᵀ, Rz h. With
    /// d = I_xx − I_yy: I_xx' = I_xx − u, I_yy' = I_yy + u for u = s² d + 2cs I_xy, and
    /// I_xy' = cs d + (1 − 2s²) I_xy.
    #[inline(always)]
    fn rotate_z(&mut self, s: f64, c: f64) {
        let (ss, cs) = (s * s, c * s);
        let (xx, yy, xy) = (self.xx, self.yy, self.xy);
        let d = xx - yy;
        let u = ss * d + (cs + cs) * xy;
        self.xx = xx - u;
        self.yy = yy + u;
        self.xy = cs * d + (1.0 - (ss + ss)) * xy;
        let (xz, yz) = (self.xz, self.yz);
        self.xz = c * xz - s * yz;
        self.yz = s * xz + c * yz;
        let h = self.h;
        self.h = Vec3::new(c * h.x - s * h.y, s * h.x + c * h.y, h.z);
    }

    /// Coordinates turned by Rx(α), `rx` = (cos α, sin α, sin²α, cos α sin α,
    /// 2 cos α sin α, 1 − 2 sin²α) (as [`Composite::rotate_z`] on y, z).
    #[inline(always)]
    fn rotate_x(&mut self, rx: &[f64; 6]) {
        let [c, s, ss, cs, cs2, c2] = *rx;
        let (yy, zz, yz) = (self.yy, self.zz, self.yz);
        let d = yy - zz;
        let u = ss * d + cs2 * yz;
        self.yy = yy - u;
        self.zz = zz + u;
        self.yz = cs * d + c2 * yz;
        let (xy, xz) = (self.xy, self.xz);
        self.xy = c * xy - s * xz;
        self.xz = s * xy + c * xz;
        let h = self.h;
        self.h = Vec3::new(h.x, c * h.y - s * h.z, s * h.y + c * h.z);
    }

    /// [`Composite::translate`] for p = (x, y, 0).
    #[inline(always)]
    fn translate_xy(&mut self, x: f64, y: f64) {
        let h = self.h;
        let m = self.m;
        let hn = Vec3::new(h.x + m * x, h.y + m * y, h.z);
        let (gx, gy) = ((h.x + hn.x) * x, (h.y + hn.y) * y);
        self.xy -= hn.y * x + y * h.x;
        self.xz -= hn.z * x;
        self.yz -= hn.z * y;
        self.xx += gy;
        self.yy += gx;
        self.zz += gx + gy;
        self.h = hn;
    }

    /// About the origin moved to −p (the parent origin, p the child origin in the current
    /// coordinates): Ī' = Ī − m [p]×² − [p]×[h']× − [h']×[p]×, h' = h + m p. The correction
    /// is h' pᵀ + p hᵀ off the diagonal and, with g = h + h', (g·p) − g_a p_a on it.
    #[inline(always)]
    fn translate(&mut self, p: &Vec3) {
        let h = self.h;
        let hn = h + p * self.m;
        let g = h + hn;
        let gp = g.component_mul(p);
        self.xy -= hn.y * p.x + p.y * h.x;
        self.xz -= hn.z * p.x + p.z * h.x;
        self.yz -= hn.z * p.y + p.z * h.y;
        self.xx += gp.y + gp.z;
        self.yy += gp.x + gp.z;
        self.zz += gp.x + gp.y;
        self.h = hn;
    }
}

/// [`crba`] for the `n` = [`Model::nq`] bodies.
#[inline(always)]
fn crba_n(model: &Model, data: &mut Data, q: &[f64], n: usize) {
    // Slices of length n: with n a constant (see `crate::fixed`) the indexing is check-free.
    let bodies = &model.bodies[..n];
    let armature = &model.armature[..n];
    placements_n(model, data, q, n);
    let (sn, cs) = (&data.sn[..n], &data.cs[..n]);
    let (body_rot, body_pos) = (&data.body_rot[..n], &data.body_pos[..n]);
    let (f, s_soa) = (&mut data.f[..n], &mut data.s_soa[..6 * n]);
    let m = &mut data.m.as_mut_slice()[..n * n];
    // Backward: the composite inertia in body coordinates as a running value.
    let mut ic = Composite {
        m: 0.0,
        h: Vec3::zeros(),
        xx: 0.0,
        yy: 0.0,
        zz: 0.0,
        xy: 0.0,
        xz: 0.0,
        yz: 0.0,
    };
    for i in (0..n).rev() {
        let body = &bodies[i];
        ic.add(&body.inertia);
        // I^c_i S_i and S_i in base coordinates; the zero entries of the local I^c_i S_i are
        // skipped explicitly (the compiler may not drop a product by 0.0).
        let r = &body_rot[i];
        let o = &body_pos[i];
        let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
        let h = &ic.h;
        let (n_w, f_w, mii) = if body.prismatic {
            // n = (h_y, −h_x, 0), f = (0, 0, m).
            (c0 * h.y - c1 * h.x, c2 * ic.m, ic.m)
        } else {
            // n = Ī e_z, f = (−h_y, h_x, 0).
            (
                c0 * ic.xz + c1 * ic.yz + c2 * ic.zz,
                c1 * h.x - c0 * h.y,
                ic.zz,
            )
        };
        // Column-major storage: entry (j, i) at i·n + j.
        m[i * n + i] = mii + armature[i];
        if i > 0 {
            // F_0 is not needed (M_00 is `mii`).
            f[i] = Force {
                n: n_w + o.cross(&f_w),
                f: f_w,
            };
        }
        // S_i = (0, z) for a prismatic joint, (z, o × z) for a revolute one, component k at
        // k·n + i (two rows j form one register in the products below).
        let z = c2.into_owned();
        let (w, v) = if body.prismatic {
            (Vec3::zeros(), z)
        } else {
            (z, o.cross(&z))
        };
        store_subspace(s_soa, n, i, &w, &v);
        if i > 0 {
            // To the parent: X = (Rx(α) Rz(φ), t).
            ic.rotate_z(sn[i], cs[i]);
            ic.rotate_x(&body.rx);
            // The translation has no z component for a revolute joint.
            if body.prismatic {
                ic.translate(&joint_translation(body, q[i]));
            } else {
                ic.translate_xy(body.trans.x, body.trans.y);
            }
        }
    }
    for i in 1..n {
        let fw = f[i];
        off_diagonal_column(
            m,
            s_soa,
            n,
            i,
            &[fw.n.x, fw.n.y, fw.n.z, fw.f.x, fw.f.y, fw.f.z],
        );
    }
    data.stamp_kinematics(q);
}

/// Component `k` of the joint subspace S_j, (w, v), stored at `k·n + j` of `s_soa` (rows of
/// components, for [`off_diagonal_column`]).
#[inline(always)]
fn store_subspace(s_soa: &mut [f64], n: usize, j: usize, w: &Vec3, v: &Vec3) {
    for (k, x) in [w.x, w.y, w.z, v.x, v.y, v.z].into_iter().enumerate() {
        s_soa[k * n + j] = x;
    }
}

/// M_ji = S_jᵀ F_i for j < i into column i of the column-major n×n `m` (contiguous) and its
/// mirror row i, F_i = `fi` = (n, f) and S_j in `s_soa` as rows of components: two rows j at a
/// time, one register per pair.
#[inline(always)]
fn off_diagonal_column(m: &mut [f64], s_soa: &[f64], n: usize, i: usize, fi: &[f64; 6]) {
    let rows: [&[f64]; 6] = core::array::from_fn(|k| &s_soa[k * n..k * n + i]);
    let dot = |j: usize| {
        let mut acc = rows[0][j] * fi[0];
        for k in 1..6 {
            acc += rows[k][j] * fi[k];
        }
        acc
    };
    let (lower, rest) = m.split_at_mut(i * n);
    let col = &mut rest[..i];
    for jp in 0..i / 2 {
        let j = 2 * jp;
        let (a, b) = (dot(j), dot(j + 1));
        col[j] = a;
        col[j + 1] = b;
        lower[j * n + i] = a;
        lower[(j + 1) * n + i] = b;
    }
    if i % 2 == 1 {
        let a = dot(i - 1);
        col[i - 1] = a;
        lower[(i - 1) * n + i] = a;
    }
}
