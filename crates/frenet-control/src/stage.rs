//! The kinematic stage that every cascade law shares (Fig. 3): the path coordinates
//! (eqs. 9–13), the reference velocity of eq. (14) and the velocity error ė_q = q̇ − q̇_ref of
//! eq. (16). A law's `tick` calls [`KinematicStage::update`] and then computes its torque.

use frenet_math::frame::Frame;

use crate::controller::{ControlInput, ControlOutput, Needs, PathRates, Status};
use crate::kinematic::{KinematicController, KinematicReport};
use crate::math::{Mat3, Mat3xN, Vec3, VecN};
use crate::orientation::{OrientationCoords, OrientationTask, stacked_q_dot_ref_into};
use crate::path_coords::PathCoords;
use crate::projection::Projection;

/// How the path parameter advances: ṡ = φ·ṡ_d(t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PathSpeedLaw {
    /// φ = 1: s follows the speed profile (the paper).
    Profile,
    /// φ = 1 / (1 + (‖e_d‖/e_ref)²): the virtual point waits for the arm when the path error
    /// grows (φ = ½ at ‖e_d‖ = e_ref, φ → 1 as the error vanishes) [e_ref in m].
    ErrorSlowdown { e_ref: f64 },
}

impl PathSpeedLaw {
    /// φ at the path error norm ‖e_d‖ [m].
    #[inline]
    pub fn factor(&self, e_d_norm: f64) -> f64 {
        match *self {
            PathSpeedLaw::Profile => 1.0,
            PathSpeedLaw::ErrorSlowdown { e_ref } => {
                let r = e_d_norm / e_ref;
                1.0 / (1.0 + r * r)
            }
        }
    }
}

/// Eq. (14) with its set point, and every buffer of its evaluation.
#[derive(Clone, Debug)]
pub struct KinematicStage {
    /// The law of eq. (14) and its options.
    pub law: KinematicController,
    /// d_d, the desired position in the Serret–Frenet frame [m] (0 in the paper).
    pub d_d: Vec3,
    /// ḋ_d [m/s] (0 in the paper).
    pub d_dot_d: Vec3,
    /// How s advances (the profile by default).
    pub path_speed: PathSpeedLaw,
    /// Where the caller projects P onto the path (the non-orthogonal one by default); the
    /// caller computes the frame at that s, the stage uses it for the frame's rate in q̈_ref.
    pub projection: Projection,
    /// The orientation task stacked under the position (docs/orientation.md), off by default.
    pub orientation: Option<OrientationTask>,
    /// e, L_o, F_o of the last update when `orientation` is on (eqs. 20–26).
    pub orient: OrientationCoords,
    /// Joint-velocity limits v_max,i > 0 on q̇_ref [rad/s] (docs/constraints.md), off by default:
    /// q̇_ref is scaled by c = min(1, min_i v_max,i/|q̇_ref,i|), the direction of the task kept.
    pub velocity_limit: Option<VecN>,
    /// c of the last update (1 when no limit binds).
    pub velocity_scale: f64,
    /// φ of the last update: ṡ = φ·ṡ_d.
    pub s_dot_factor: f64,
    /// d, L, F of the last update (eqs. 9–13).
    pub coords: PathCoords,
    /// e_d, σ_min(L) and regularity of the last update.
    pub report: KinematicReport,
    /// q̇_ref [rad/s], eq. (14).
    pub q_dot_ref: VecN,
    /// ė_q = q̇ − q̇_ref [rad/s], eq. (16).
    pub e_q_dot: VecN,
    scratch: VecN,
}

impl KinematicStage {
    /// The stage for an n-joint arm.
    pub fn new(law: KinematicController, d_d: Vec3, d_dot_d: Vec3, n: usize) -> Self {
        KinematicStage {
            law,
            d_d,
            d_dot_d,
            path_speed: PathSpeedLaw::Profile,
            projection: Projection::NonOrthogonal,
            orientation: None,
            orient: OrientationCoords::new(n),
            velocity_limit: None,
            velocity_scale: 1.0,
            s_dot_factor: 1.0,
            coords: PathCoords::new(n),
            report: KinematicReport {
                e_d: Vec3::zeros(),
                sigma_min: 0.0,
                mu2: 0.0,
                regular: true,
            },
            q_dot_ref: VecN::zeros(n),
            e_q_dot: VecN::zeros(n),
            scratch: VecN::zeros(n),
        }
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.q_dot_ref.len()
    }

    /// With a path-speed law other than the profile.
    pub fn with_path_speed(mut self, law: PathSpeedLaw) -> Self {
        self.path_speed = law;
        self
    }

    /// With joint-velocity limits on q̇_ref [rad/s], one per joint, positive.
    pub fn with_velocity_limit(mut self, limit: VecN) -> Self {
        self.velocity_limit = Some(limit);
        self
    }

    /// What the stage needs from the caller beyond p and J_v: R(q) and J_ω(q) with an
    /// orientation task. Every law on the stage adds this to its own [`Needs`].
    pub fn needs(&self) -> Needs {
        Needs {
            orientation: self.orientation.is_some(),
            ..Needs::default()
        }
    }

    /// With an orientation task stacked under the position task (eq. 27).
    pub fn with_orientation(mut self, task: OrientationTask) -> Self {
        self.orientation = Some(task);
        self
    }

    /// With the orthogonal projection (the caller then passes the frame at the closest point).
    pub fn with_projection(mut self, projection: Projection) -> Self {
        self.projection = projection;
        self
    }

    /// Eqs. (9)–(14) at the input, then ė_q (eq. 16), with F (eq. 13) at the actual ṡ = φ·ṡ_d.
    /// Allocation-free. Always inlined: it is most of a cascade law's tick, the position-only
    /// path is short once the orientation task is out of line, and inlined into the simulator's
    /// tick the [`ControlInput`] struct is never built in memory.
    #[inline(always)]
    pub fn update(&mut self, input: &ControlInput<'_>) {
        self.update_q_dot_ref(input);
        let e_q_dot = self.e_q_dot.as_mut_slice().iter_mut();
        for ((e, &qd), &qr) in e_q_dot.zip(input.q_dot).zip(self.q_dot_ref.as_slice()) {
            *e = qd - qr;
        }
    }

    /// [`KinematicStage::update`] without ė_q: for a law that computes ė_q = q̇ − q̇_ref itself
    /// in the loop that writes it to its outputs (`e_q_dot` is then the law's to fill).
    #[inline(always)]
    pub fn update_q_dot_ref(&mut self, input: &ControlInput<'_>) {
        let s_dot = match self.path_speed {
            PathSpeedLaw::Profile => {
                self.s_dot_factor = 1.0;
                input.s_dot_d
            }
            law => {
                // φ needs e_d = Sᵀ(p − r) − d_d before F, which needs ṡ.
                let f = input.frame;
                let delta = input.p - f.r;
                let d = Vec3::new(f.t.dot(&delta), f.n.dot(&delta), f.b.dot(&delta));
                self.s_dot_factor = law.factor((d - self.d_d).norm());
                self.s_dot_factor * input.s_dot_d
            }
        };
        self.coords.update(input.frame, s_dot, input.p, input.j_v);
        self.report = match &self.orientation {
            None => self.law.q_dot_ref_into(
                &self.coords,
                &self.d_d,
                &self.d_dot_d,
                input.q,
                &mut self.q_dot_ref,
                &mut self.scratch,
            ),
            Some(_) => self.stacked_q_dot_ref(input.frame, input.q, input.r, input.j_w, s_dot),
        };
        if let Some(limit) = &self.velocity_limit {
            self.velocity_scale = scale_into_limits(&mut self.q_dot_ref, limit);
        }
    }

    /// q̇_ref of the position and orientation tasks stacked (eq. 27), out of line so that the
    /// position-only update stays small enough to inline; it takes the input's fields, not the
    /// input, so that inlined the input is never built in memory.
    #[inline(never)]
    fn stacked_q_dot_ref(
        &mut self,
        frame: &Frame,
        q: &[f64],
        r: Option<&Mat3>,
        j_w: Option<&Mat3xN>,
        s_dot: f64,
    ) -> KinematicReport {
        let task = self
            .orientation
            .as_ref()
            .expect("called with an orientation task");
        let r = r.expect("a stage with an orientation task declares Needs::orientation");
        let j_w = j_w.expect("a stage with an orientation task declares Needs::orientation");
        self.orient.update(&task.goal, frame, s_dot, r, j_w);
        stacked_q_dot_ref_into(
            &self.law,
            task.k_o,
            &self.coords,
            &mut self.orient,
            &self.d_d,
            &self.d_dot_d,
            q,
            &mut self.q_dot_ref,
            &mut self.scratch,
        )
    }

    /// q̈_ref = d/dt q̇_ref along the motion, the time derivative of eq. (14), into `q_ddot_ref`,
    /// after [`KinematicStage::update`] at the same input. Analytic, for the undamped law
    /// without a null-space term (the caller refuses the others), with ḋ_d constant:
    /// ḋ = L q̇ + F (eq. 13), ė_d = ḋ − ḋ_d, F = −ṡ(e₁ + W d) so
    /// Ḟ = −s̈(e₁ + W d) − ṡ(ṡ W′ d + W ḋ) with W′ = W(κ′, τ′); v = ḋ_d − K_k e_d − F,
    /// v̇ = −K_k ė_d − Ḟ; L̇ = −ṡ W L + Sᵀ J̇_v (from Ṡ = ṡ S W); A = L Lᵀ, Ȧ = L̇Lᵀ + LL̇ᵀ;
    /// w = A⁻¹v, ẇ = A⁻¹(v̇ − Ȧ w); q̈_ref = L̇ᵀ w + Lᵀ ẇ. Returns false where A is singular.
    /// Under the orthogonal projection the frame moves at σ = ⟨T, J_v q̇⟩/(1 − κ d₂) instead of
    /// ṡ_d: ḋ = L q̇ − σ(e₁ + W d), Ḟ = −s̈_d(e₁ + W d) − ṡ_d(σ W′ d + W ḋ), L̇ = −σ W L + Sᵀ J̇_v.
    /// Position task only: with an orientation task it returns false (refused by the scenario).
    /// Allocation-free.
    pub fn q_ddot_ref_into(
        &self,
        input: &ControlInput<'_>,
        j_v_dot: &Mat3xN,
        rates: &PathRates,
        l_dot: &mut Mat3xN,
        q_ddot_ref: &mut VecN,
    ) -> bool {
        if self.orientation.is_some() {
            q_ddot_ref.fill(0.0);
            return false;
        }
        let f = input.frame;
        let (l, d, big_f) = (&self.coords.l, &self.coords.d, &self.coords.f);
        let s_dot = input.s_dot_d;
        let w_of = |k: f64, t: f64| Mat3::new(0.0, -k, 0.0, k, 0.0, -t, 0.0, t, 0.0);
        let w_mat = w_of(f.kappa, f.tau);
        let w_s = w_of(rates.kappa_s, rates.tau_s);
        let q_dot = nalgebra::DVectorView::from_slice(input.q_dot, input.q_dot.len());
        let e1 = Vec3::new(1.0, 0.0, 0.0);
        // σ: the rate of the frame's s; ṡ_d when s is the profile's free state.
        let (sigma, d_dot) = match self.projection {
            Projection::NonOrthogonal => (s_dot, l * q_dot + big_f),
            Projection::Orthogonal => {
                let l_q_dot = l * q_dot;
                let sigma = crate::projection::orthogonal_s_dot(l_q_dot[0], f.kappa, d[1]);
                (sigma, l_q_dot - sigma * (e1 + w_mat * d))
            }
        };
        let e_d_dot = d_dot - self.d_dot_d;
        let f_dot =
            -rates.s_ddot_d * (e1 + w_mat * d) - s_dot * (sigma * (w_s * d) + w_mat * d_dot);
        let v = self.d_dot_d - self.law.k_k.component_mul(&self.report.e_d) - big_f;
        let v_dot = -self.law.k_k.component_mul(&e_d_dot) - f_dot;
        // L̇ = −ṡ W L + Sᵀ J̇_v, column by column.
        let st = f.s_mat().transpose();
        for (j, (ld, jd)) in l_dot
            .as_mut_slice()
            .chunks_exact_mut(3)
            .zip(j_v_dot.as_slice().chunks_exact(3))
            .enumerate()
        {
            let col = -sigma * (w_mat * l.column(j)) + st * Vec3::new(jd[0], jd[1], jd[2]);
            ld.copy_from_slice(col.as_slice());
        }
        // A = Σ_j l_j l_jᵀ and L̇Lᵀ = Σ_j l̇_j l_jᵀ, column by column (no n-sized temporaries).
        let (mut a, mut a_dot_half) = (Mat3::zeros(), Mat3::zeros());
        for j in 0..l.ncols() {
            let (lj, ldj) = (l.column(j), l_dot.column(j));
            a += lj * lj.transpose();
            a_dot_half += ldj * lj.transpose();
        }
        let Some(a_inv) = crate::sym3::inverse(&a) else {
            q_ddot_ref.fill(0.0);
            return false;
        };
        let a_dot = a_dot_half + a_dot_half.transpose();
        let w = a_inv * v;
        let w_dot = a_inv * (v_dot - a_dot * w);
        q_ddot_ref.gemv_tr(1.0, l_dot, &w, 0.0);
        q_ddot_ref.gemv_tr(1.0, l, &w_dot, 1.0);
        true
    }

    /// Sets R_0 of a full orientation goal given as "the initial relative orientation".
    pub fn set_initial_relative_orientation(&mut self, r_rel: &Mat3) {
        self.orient.r_0_initial = Some(*r_rel);
    }

    /// Advances e_q = ∫ė_q dt over `dt` (states[..n]): with the end-of-step velocity when it is
    /// known (see [`crate::Controller::advance`]), else with the tick's ė_q.
    pub fn advance_e_q(&self, e_q: &mut [f64], dt: f64, q_dot_end: Option<&[f64]>) {
        match q_dot_end {
            Some(v) => {
                for ((e, &v), &r) in e_q.iter_mut().zip(v).zip(self.q_dot_ref.as_slice()) {
                    *e += dt * (v - r);
                }
            }
            None => {
                for (e, &de) in e_q.iter_mut().zip(self.e_q_dot.as_slice()) {
                    *e += dt * de;
                }
            }
        }
    }

    /// The fields every cascade law reports the same way: e_d, σ_min, φ = 1, the status.
    pub fn report_into(&self, out: &mut ControlOutput) {
        out.e_d = self.report.e_d;
        out.sigma_min = self.report.sigma_min;
        out.s_dot_factor = self.s_dot_factor;
        out.status = if self.report.regular {
            Status::Ok
        } else {
            Status::Singular
        };
    }
}

/// Scales `q_dot_ref` by c = min(1, min_i limit_i/|q̇_ref,i|) so that |q̇_ref,i| ≤ limit_i for
/// every i, keeping its direction (the task is slowed, not bent); returns c. The clamp after
/// the scaling only removes the last ulp of rounding. Allocation-free.
pub fn scale_into_limits(q_dot_ref: &mut VecN, limit: &VecN) -> f64 {
    let mut ratio: f64 = 1.0;
    for (q, l) in q_dot_ref.iter().zip(limit.iter()) {
        let r = q.abs() / l;
        if r > ratio {
            ratio = r;
        }
    }
    if !ratio.is_finite() {
        q_dot_ref.fill(0.0);
        return 0.0;
    }
    if ratio > 1.0 {
        let c = 1.0 / ratio;
        for (q, l) in q_dot_ref.iter_mut().zip(limit.iter()) {
            *q = (*q * c).clamp(-l, *l);
        }
        c
    } else {
        1.0
    }
}
