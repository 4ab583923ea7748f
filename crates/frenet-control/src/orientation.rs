//! Orientation control with respect to the Serret–Frenet frame (docs/orientation.md,
//! eqs. 20–29): the tool's rotation R(q) seen from the path, R̃ = SᵀR, its error, the error's
//! kinematics along the path (the orientation analogue of F in eq. 13) and the stacked task
//! [position in SF coordinates; orientation] solved as eq. (14) is.

use frenet_math::frame::Frame;
use nalgebra::{Matrix6, Vector6};

use crate::kinematic::{KinematicController, KinematicReport};
use crate::math::{Mat3, Mat3xN, Vec3, VecN};
use crate::path_coords::PathCoords;
use crate::sym6::{self, Ldl6};

/// An axis of the Serret–Frenet frame with a sign: index 0 = T, 1 = N, 2 = B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfAxis {
    pub index: usize,
    /// +1 or −1.
    pub sign: f64,
}

impl SfAxis {
    /// The unit vector in SF coordinates.
    pub fn vector(&self) -> Vec3 {
        let mut v = Vec3::zeros();
        v[self.index] = self.sign;
        v
    }

    /// The two other indices, in increasing order (the constrained components).
    pub fn others(&self) -> [usize; 2] {
        match self.index {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        }
    }
}

/// What the orientation task asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum OrientationGoal {
    /// R̃ = SᵀR → R_0, i.e. R → R_d(s) = S(s)·R_0 (3 constraints), eq. (20). `None`: R_0 is
    /// the relative orientation at the start (set by the caller with
    /// [`crate::Controller::set_initial_relative_orientation`], else taken at the first tick).
    Full { r_0: Option<Mat3> },
    /// Only the tool axis a = R·t (t in tool coordinates, unit) → S·b (2 constraints), eq. (25).
    Axis { tool_axis: Vec3, along: SfAxis },
}

/// The orientation task: its goal and the gain k_o > 0 [1/s] (scalar, see docs/orientation.md).
#[derive(Clone, Debug, PartialEq)]
pub struct OrientationTask {
    pub goal: OrientationGoal,
    pub k_o: f64,
}

/// sin θ below which θ/sin θ = asin(s)/s is summed as its series (θ < 2.87°, cos θ > 0): through
/// s¹⁰ the remainder is < 231/13312·s¹² < 5e-18 relative, below rounding, and no atan2 is needed.
const SERIES_SIN: f64 = 0.05;

/// e = log(E)^∨ for a rotation E: the rotation vector (axis × angle, angle in [0, π]).
pub fn log_vee(e: &Mat3) -> Vec3 {
    let v = 0.5
        * Vec3::new(
            e[(2, 1)] - e[(1, 2)],
            e[(0, 2)] - e[(2, 0)],
            e[(1, 0)] - e[(0, 1)],
        );
    let c = 0.5 * (e.trace() - 1.0);
    let s2 = v.norm_squared();
    if c > 0.0 && s2 < SERIES_SIN * SERIES_SIN {
        // θ/sin θ = Σ (2k)!/(4ᵏ(k!)²(2k+1)) s²ᵏ (θ = asin s for θ < π/2).
        let f = 1.0
            + s2 * (1.0 / 6.0
                + s2 * (3.0 / 40.0
                    + s2 * (5.0 / 112.0 + s2 * (35.0 / 1152.0 + s2 * (63.0 / 2816.0)))));
        return v * f;
    }
    let s = s2.sqrt();
    let theta = s.atan2(c);
    if c > -0.99 {
        return v * (theta / s);
    }
    // Near π: the axis from the symmetric part, (E + Eᵀ)/2 = cos θ I + (1 − cos θ) u uᵀ.
    let b = (0.5 * (e + e.transpose()) - Mat3::identity() * c) / (1.0 - c);
    let k = if b[(0, 0)] >= b[(1, 1)] && b[(0, 0)] >= b[(2, 2)] {
        0
    } else if b[(1, 1)] >= b[(2, 2)] {
        1
    } else {
        2
    };
    let mut u = b.column(k) / b[(k, k)].max(f64::MIN_POSITIVE).sqrt();
    u /= u.norm();
    // The sign of u from the skew part (sin θ ≥ 0).
    if u.dot(&v) < 0.0 {
        u = -u;
    }
    u * theta
}

/// The Darboux vector of the path in SF coordinates, w = (τ, 0, κ): W = [w]× (eq. 3).
#[inline]
pub fn darboux(frame: &Frame) -> Vec3 {
    Vec3::new(frame.tau, 0.0, frame.kappa)
}

/// The orientation part of the task at one instant: e, L_o, F_o with ė = L_o q̇ + F_o exactly
/// for the axis goal and ė = J_l⁻¹(e)(L_o q̇ + F_o) for the full goal (eqs. 22, 26).
#[derive(Clone, Debug)]
pub struct OrientationCoords {
    /// Number of rows: 3 (full) or 2 (axis).
    pub rows: usize,
    /// The error, first `rows` entries (SF coordinates) [rad or 1].
    pub e: Vec3,
    /// L_o, first `rows` rows used [1].
    pub l_o: Mat3xN,
    /// F_o [rad/s or 1/s].
    pub f_o: Vec3,
    /// R̃ = SᵀR of the last update.
    pub r_rel: Mat3,
    /// The tool axis ã = R̃ t and its goal b in SF coordinates (axis goal; zero for the full
    /// goal), for [`OrientationCoords::angle`].
    pub axis: (Vec3, Vec3),
    /// R_0 of a full goal given as "the initial relative orientation", once known.
    pub r_0_initial: Option<Mat3>,
    /// The unit eigenvector estimate of λ_min(J Jᵀ), carried from tick to tick: the warm start
    /// and the shift of the next inverse iteration ([`sym6::min_eigenvalue`]).
    pub min_eigenvector: Vector6<f64>,
}

impl OrientationCoords {
    pub fn new(n: usize) -> Self {
        OrientationCoords {
            rows: 3,
            e: Vec3::zeros(),
            l_o: Mat3xN::zeros(n),
            f_o: Vec3::zeros(),
            r_rel: Mat3::identity(),
            axis: (Vec3::zeros(), Vec3::zeros()),
            r_0_initial: None,
            min_eigenvector: sym6::start_vector(),
        }
    }

    /// Fills e, L_o, F_o from the frame, the path speed ṡ, the tool rotation R and its angular
    /// Jacobian J_ω (3×n, base axes). A full goal without R_0 takes R_0 = R̃ at the first
    /// update unless [`OrientationCoords::r_0_initial`] was set. Allocation-free.
    pub fn update(
        &mut self,
        goal: &OrientationGoal,
        frame: &Frame,
        s_dot: f64,
        r: &Mat3,
        j_w: &Mat3xN,
    ) {
        let st = frame.s_mat().transpose();
        self.r_rel = st * r;
        // ω̃ = Sᵀω − ṡ w = Sᵀ J_ω q̇ − ṡ w: the tool's angular velocity relative to the frame,
        // in SF coordinates, eq. (21).
        let f_rel = -s_dot * darboux(frame);
        match goal {
            OrientationGoal::Full { r_0 } => {
                let r_0 = match r_0 {
                    Some(r) => *r,
                    None => *self.r_0_initial.get_or_insert(self.r_rel),
                };
                self.rows = 3;
                self.e = log_vee(&(self.r_rel * r_0.transpose()));
                self.f_o = f_rel;
                for (lc, jc) in self
                    .l_o
                    .as_mut_slice()
                    .chunks_exact_mut(3)
                    .zip(j_w.as_slice().chunks_exact(3))
                {
                    let c = st * Vec3::new(jc[0], jc[1], jc[2]);
                    lc.copy_from_slice(c.as_slice());
                }
            }
            OrientationGoal::Axis { tool_axis, along } => {
                // ã = Sᵀ R t; d/dt ã = ω̃ × ã, so the two components ⊥ b move with
                // rows of (L̃ q̇ + F̃) × ã, eq. (26).
                let a = self.r_rel * *tool_axis;
                let [i, k] = along.others();
                self.rows = 2;
                self.e = Vec3::new(a[i], a[k], 0.0);
                let b = along.vector();
                self.axis = (a, b);
                let fa = f_rel.cross(&a);
                self.f_o = Vec3::new(fa[i], fa[k], 0.0);
                for (lc, jc) in self
                    .l_o
                    .as_mut_slice()
                    .chunks_exact_mut(3)
                    .zip(j_w.as_slice().chunks_exact(3))
                {
                    let c = (st * Vec3::new(jc[0], jc[1], jc[2])).cross(&a);
                    lc.copy_from_slice(&[c[i], c[k], 0.0]);
                }
            }
        }
    }
}

impl OrientationCoords {
    /// The error angle of the last update [rad]: ‖e‖ (full) or ∠(ã, b) (axis). Not used by
    /// the law, so computed only when asked (an atan2 for the axis goal).
    pub fn angle(&self) -> f64 {
        if self.rows == 3 {
            self.e.norm()
        } else {
            let (a, b) = self.axis;
            a.cross(&b).norm().atan2(a.dot(&b))
        }
    }
}

/// Column k of the lower triangle of Σ c cᵀ, packed from `off`: g[off + i − k] += c_i c_k, i ≥ k.
macro_rules! gram_column {
    ($g:ident, $c:ident, $k:literal, $off:literal) => {
        for i in $k..6 {
            $g[$off + i - $k] += $c[i] * $c[$k];
        }
    };
}

/// Column j of the stacked task Jacobian J = [L; L_o] (6 entries; the last is 0 for the axis goal).
#[inline(always)]
fn column(pc: &PathCoords, oc: &OrientationCoords, j: usize) -> Vector6<f64> {
    let (l, o) = (pc.l.column(j), oc.l_o.column(j));
    Vector6::new(l[0], l[1], l[2], o[0], o[1], o[2])
}

/// The stacked law, eq. (27): q̇_ref = J#(v) with J = [L; L_o], v = [ḋ_d − K_k e_d − F;
/// −k_o e − F_o], J# = Jᵀ(JJᵀ + μ²I)⁻¹ (μ = 0 without damping), and the null-space term
/// (I − J#J) z of [`KinematicController`]. σ_min is that of J, by [`sym6::min_eigenvalue`]
/// (to ~1e-12 relative, see there). One LDLᵀ of A serves the solves and the iteration's
/// fallback; a second of A − σ₀I the iteration; a third of A + μ²I only while damping acts.
/// Allocation-free.
#[allow(clippy::too_many_arguments)]
pub fn stacked_q_dot_ref_into(
    law: &KinematicController,
    k_o: f64,
    pc: &PathCoords,
    oc: &mut OrientationCoords,
    d_d: &Vec3,
    d_dot_d: &Vec3,
    q: &[f64],
    q_dot_ref: &mut VecN,
    scratch: &mut VecN,
) -> KinematicReport {
    let n = pc.l.ncols();
    let e_d = pc.d - d_d;
    // A = J Jᵀ = Σ c_j c_jᵀ: the 21 entries of the lower triangle accumulated in registers,
    // mirrored once (the product A x needs both triangles).
    let mut g = [0.0; 21];
    for j in 0..n {
        let c = column(pc, oc, j);
        gram_column!(g, c, 0, 0);
        gram_column!(g, c, 1, 6);
        gram_column!(g, c, 2, 11);
        gram_column!(g, c, 3, 15);
        gram_column!(g, c, 4, 18);
        gram_column!(g, c, 5, 20);
    }
    let mut a = Matrix6::zeros();
    let mut t = 0;
    for k in 0..6 {
        for i in k..6 {
            a[(i, k)] = g[t];
            a[(k, i)] = g[t];
            t += 1;
        }
    }
    let mut mask = Vector6::repeat(1.0);
    if oc.rows == 2 {
        // The padded row: an identity entry keeps A invertible and leaves the rest untouched.
        a[(5, 5)] = 1.0;
        mask[5] = 0.0;
        if oc.min_eigenvector[5] != 0.0 {
            oc.min_eigenvector = oc.min_eigenvector.component_mul(&mask).normalize();
        }
    }
    let fail = |sigma_min, mu2| KinematicReport {
        e_d,
        sigma_min,
        mu2,
        regular: false,
    };
    let Some(factors) = sym6::Factors::new(&a, &mask, &oc.min_eigenvector) else {
        q_dot_ref.fill(0.0);
        return fail(0.0, 0.0);
    };
    let v_p = d_dot_d - law.k_k.component_mul(&e_d) - pc.f;
    let v_o = -k_o * oc.e - oc.f_o;
    let v = Vector6::new(v_p[0], v_p[1], v_p[2], v_o[0], v_o[1], v_o[2]).component_mul(&mask);
    // The undamped solve does not wait for σ_min: issued first, it overlaps the iteration.
    let mut w = factors.a.solve(&v);
    let eig = sym6::min_eigenvalue(&factors, &mask, &mut oc.min_eigenvector);
    let sigma_min = eig.lambda.sqrt();
    let oc = &*oc;
    let mut mu2 = 0.0;
    let mut factor = factors.a;
    if let Some(dls) = &law.damping
        && sigma_min < dls.sigma_threshold
    {
        mu2 = (1.0 - (sigma_min / dls.sigma_threshold).powi(2)) * dls.mu_max.powi(2);
        // A + μ²I = A − diag(−μ²) on the task's components.
        match Ldl6::new(&a, &(mask * -mu2)) {
            Some(f) => {
                factor = f;
                w = factor.solve(&v);
            }
            None => {
                q_dot_ref.fill(0.0);
                return fail(sigma_min, mu2);
            }
        }
    }
    for j in 0..n {
        q_dot_ref[j] = column(pc, oc, j).dot(&w);
    }
    if let Some(ns) = &law.null_space {
        // (I − J#J) z = z − Jᵀ A⁻¹ (J z).
        let mut jz = Vector6::zeros();
        for j in 0..n {
            scratch[j] = -ns.gain * (q[j] - ns.q_posture[j]);
            jz += column(pc, oc, j) * scratch[j];
        }
        let w = factor.solve(&jz.component_mul(&mask));
        for j in 0..n {
            q_dot_ref[j] += scratch[j] - column(pc, oc, j).dot(&w);
        }
    }
    KinematicReport {
        e_d,
        sigma_min,
        mu2,
        regular: true,
    }
}
