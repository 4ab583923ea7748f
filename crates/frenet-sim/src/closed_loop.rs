//! The closed loop as an ODE in x = (q, q̇, c, s): the plant's joint state, the controller's own
//! states c (e_q and K for λ-tracking: x = (q, q̇, e_q, K, s), 3n + 2 numbers) and the path
//! parameter s.
//!
//! Under the orthogonal projection ([`frenet_control::projection`]) s is still in the state, as
//! the continuation of the closest point (which local minimum): it is integrated with
//! ṡ = ⟨T, J_v q̇⟩/(1 − κ d₂) and refined to the exact projection by Newton at every evaluation.
//!
//! A cascade law's q̇_ref depends on (q, s) only and ė_q uses the state q̇, so u is an explicit
//! function of x: there is no algebraic loop
//! (docs/reference.md#readings-of-what-the-paper-leaves-open).

use std::any::Any;
use std::sync::Arc;

use frenet_control::math::{Mat3, Mat3xN, Vec3, VecN};
use frenet_control::{
    Cascade, ControlInput, ControlOutput, Controller, FeedbackKind, ModelTerms, Needs, PathRates,
    Projection, ProjectionFailure, VelocityFeedback,
};
use frenet_path::{Frame, Path};
use frenet_robot::{Data, FrameId, Model};
use nalgebra::{DMatrix, DVector};

use crate::effects::{Friction, Saturation};
use crate::integrators::OdeSystem;
use crate::integrators::linalg::Lu;

/// Offsets of the parts of x = (q, q̇, c, s).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Joints.
    pub n: usize,
    /// The controller's states.
    pub n_states: usize,
}

impl Layout {
    pub fn dim(&self) -> usize {
        2 * self.n + self.n_states + 1
    }
    pub fn q(&self) -> std::ops::Range<usize> {
        0..self.n
    }
    pub fn q_dot(&self) -> std::ops::Range<usize> {
        self.n..2 * self.n
    }
    /// The controller's states.
    pub fn states(&self) -> std::ops::Range<usize> {
        2 * self.n..2 * self.n + self.n_states
    }
    pub fn s(&self) -> usize {
        2 * self.n + self.n_states
    }
}

/// The loop's controller: the paper's λ-tracking cascade called statically, so that its tick
/// inlines into the loop's as before the [`Controller`] interface (the `dyn` call, its frame and
/// the argument set-up cost 8 % of the paper tick's instructions), every other law through
/// `dyn Controller`. Dereferences to `dyn Controller` for everything off the per-tick path.
#[derive(Debug)]
pub enum LoopController {
    LambdaTracking(Box<Cascade>),
    Dyn(Box<dyn Controller>),
}

impl LoopController {
    /// `controller`, unboxed to [`LoopController::LambdaTracking`] when it is a [`Cascade`].
    pub fn new(controller: Box<dyn Controller>) -> Self {
        let any: &dyn Any = &*controller;
        if !any.is::<Cascade>() {
            return LoopController::Dyn(controller);
        }
        let any: Box<dyn Any> = controller;
        match any.downcast::<Cascade>() {
            Ok(c) => LoopController::LambdaTracking(c),
            Err(_) => unreachable!("the type was checked just before"),
        }
    }
}

impl std::ops::Deref for LoopController {
    type Target = dyn Controller;
    fn deref(&self) -> &Self::Target {
        match self {
            LoopController::LambdaTracking(c) => c.as_ref(),
            LoopController::Dyn(c) => c.as_ref(),
        }
    }
}

impl std::ops::DerefMut for LoopController {
    fn deref_mut(&mut self) -> &mut Self::Target {
        match self {
            LoopController::LambdaTracking(c) => c.as_mut(),
            LoopController::Dyn(c) => c.as_mut(),
        }
    }
}

/// `$body` with `$c` bound to the concrete law (a static call for λ-tracking).
macro_rules! with_law {
    ($controller:expr, $c:ident => $body:expr) => {
        match $controller {
            LoopController::LambdaTracking($c) => $body,
            LoopController::Dyn($c) => $body,
        }
    };
}

/// The plant as it really is: its model and the effects of real actuators.
#[derive(Clone, Debug)]
pub struct Plant {
    /// The plant's model (dynamics).
    pub model: Model,
    /// Joint friction, if any.
    pub friction: Option<Friction>,
    /// Actuator saturation, if any.
    pub saturation: Option<Saturation>,
    /// The plant's model is the controller's (the kinematics of the tick are then reused).
    pub nominal: bool,
}

/// The plant, the path and the controller, with every buffer of a tick allocated once.
#[derive(Debug)]
pub struct ClosedLoop {
    pub layout: Layout,
    /// The controller's nominal model: p = k(q), J_v and the terms the law needs.
    pub model: Model,
    pub data: Data,
    /// The plant's model: the dynamics (the nominal model unless the plant differs).
    pub plant_model: Model,
    pub plant_data: Data,
    /// Plant friction, if any.
    pub friction: Option<Friction>,
    /// Actuator saturation, if any.
    pub saturation: Option<Saturation>,
    /// The torque actually applied to the plant at the last evaluation [N·m].
    pub u_applied: DVector<f64>,
    /// Joints saturated at the last evaluation.
    pub saturated: Vec<bool>,
    /// Whether any joint is saturated at the last evaluation.
    pub any_saturated: bool,
    /// The plant is the nominal model: dynamics run on `model`/`data`, reusing the controller's
    /// kinematics at the same q.
    shared_plant: bool,
    /// Whether `m_nominal` and `nle_nominal` hold M and n at the (q, q̇) of the state last
    /// passed to [`ClosedLoop::control`] (a law that needs both, continuous control): the
    /// semi-implicit step on a shared plant then reuses them instead of computing them again.
    terms_at_state: bool,
    /// q̈ of the last forward-dynamics evaluation [rad/s²].
    q_ddot: DVector<f64>,
    pub path: Arc<Path>,
    pub controller: LoopController,
    needs: Needs,
    pub tip: FrameId,
    /// The outputs of the last controller evaluation.
    pub out: ControlOutput,
    /// The path frame of the last controller evaluation.
    pub frame: Frame,
    /// s of the last controller evaluation [m]: the state's s, or under the orthogonal
    /// projection the closest point found from it.
    pub s: f64,
    /// ṡ of the last controller evaluation [m/s]: φ·ṡ_d(t), or ⟨T, J_v q̇⟩/(1 − κ d₂) under the
    /// orthogonal projection.
    pub s_dot: f64,
    /// The projection the controller asked for ([`Controller::projection`]).
    pub projection: Projection,
    /// The first failure of the orthogonal projection since the start (the run ends on it).
    pub projection_failure: Option<ProjectionFailure>,
    /// p of the last controller evaluation [m].
    pub p: Vec3,
    /// R(q) of the tip at the last controller evaluation, filled when the law needs it
    /// ([`Needs::orientation`]); read through [`ClosedLoop::r_tip`].
    r_tip: Mat3,
    /// R̃(0) = S(s₀)ᵀR(q₀): the tool's orientation relative to the path frame at the start of
    /// the run (set by [`ClosedLoop::initial_state`]), the reference of the drift columns.
    pub r_rel0: Mat3,
    j_v: Mat3xN,
    j_w: Mat3xN,
    /// The nominal model's M, n, g for laws that need them.
    m_nominal: DMatrix<f64>,
    nle_nominal: VecN,
    g_nominal: VecN,
    j_v_dot: Mat3xN,
    path_rates: PathRates,
    feedback: VelocityFeedback,
    a: DMatrix<f64>,
    b: DVector<f64>,
    lu: Lu,
    /// The semi-implicit step's explicit torques r and implicit diagonal d (see
    /// [`crate::semi_implicit`]).
    r_explicit: DVector<f64>,
    d_implicit: DVector<f64>,
}

impl ClosedLoop {
    /// The loop of `controller` on the nominal `model` (its tip frame is the guidance point),
    /// driving `plant` along `path`. The joint counts must agree (checked by the builders).
    pub fn new(
        model: Model,
        plant: Plant,
        path: Arc<Path>,
        controller: Box<dyn Controller>,
    ) -> ClosedLoop {
        let n = model.nq();
        debug_assert_eq!(controller.joints(), n);
        debug_assert_eq!(plant.model.nq(), n);
        let layout = Layout {
            n,
            n_states: controller.state_names().len(),
        };
        let frame = path.frame(path.domain().s_start);
        let controller_projection = controller.projection();
        let controller = LoopController::new(controller);
        debug_assert!(
            !matches!(controller, LoopController::LambdaTracking(_))
                || Needs {
                    orientation: false,
                    ..controller.needs()
                } == Needs::default(),
            "control_with passes λ-tracking no model terms"
        );
        ClosedLoop {
            layout,
            data: model.new_data(),
            plant_data: plant.model.new_data(),
            plant_model: plant.model,
            friction: plant.friction.filter(Friction::is_active),
            saturation: plant.saturation,
            u_applied: DVector::zeros(n),
            saturated: vec![false; n],
            any_saturated: false,
            shared_plant: plant.nominal,
            terms_at_state: false,
            q_ddot: DVector::zeros(n),
            tip: model.tip(),
            model,
            path,
            needs: controller.needs(),
            out: ControlOutput::for_controller(&*controller),
            controller,
            frame,
            s: 0.0,
            s_dot: 0.0,
            projection: controller_projection,
            projection_failure: None,
            p: Vec3::zeros(),
            r_tip: Mat3::identity(),
            r_rel0: Mat3::identity(),
            j_v: Mat3xN::zeros(n),
            j_w: Mat3xN::zeros(n),
            m_nominal: DMatrix::zeros(n, n),
            nle_nominal: VecN::zeros(n),
            g_nominal: VecN::zeros(n),
            j_v_dot: Mat3xN::zeros(n),
            path_rates: PathRates::default(),
            feedback: VelocityFeedback::new(n),
            a: DMatrix::zeros(n, n),
            b: DVector::zeros(n),
            lu: Lu::new(n),
            r_explicit: DVector::zeros(n),
            d_implicit: DVector::zeros(n),
        }
    }

    /// The initial state x(0) = (q0, q̇0, c(0), s0): s0 = s_start, or under the orthogonal
    /// projection the closest point to p(q0) on the path (on [s_start, s_start + s_d(horizon)],
    /// the part the profile covers in `horizon` seconds, when the path is endless): the nearest
    /// of [`INITIAL_SAMPLES`] + 1 equally spaced samples refined by Newton. When that fails, s0
    /// is the nearest sample and the first evaluation reports the failure.
    pub fn initial_state(&mut self, q0: &[f64], q_dot0: &[f64], horizon: f64) -> Vec<f64> {
        let l = self.layout;
        let mut x = vec![0.0; l.dim()];
        x[l.q()].copy_from_slice(q0);
        x[l.q_dot()].copy_from_slice(q_dot0);
        self.controller.initial_states(&mut x[l.states()]);
        let dom = self.path.domain();
        x[l.s()] = dom.s_start;
        self.projection_failure = None;
        if self.projection == Projection::Orthogonal {
            let p = frenet_robot::position_and_jacobian(&self.model, &mut self.data, q0, self.tip);
            let end = if dom.s_end.is_finite() {
                dom.s_end
            } else {
                dom.s_start + self.path.profile().s_at(horizon).max(0.0)
            };
            let path = &self.path;
            x[l.s()] = match frenet_control::projection::closest_point(
                |s| path.frame(s),
                &p,
                (dom.s_start, end),
                INITIAL_SAMPLES,
                (dom.s_start, dom.s_end),
            ) {
                Ok(s) => s,
                Err((_, nearest)) => nearest,
            };
        }
        let (_, r0) = frenet_robot::pose_and_jacobian(&self.model, &mut self.data, q0, self.tip);
        let f0 = self.path.frame(x[l.s()].clamp(dom.s_start, dom.s_end));
        self.r_rel0 = f0.s_mat().transpose() * r0;
        self.controller
            .set_initial_relative_orientation(&self.r_rel0);
        x
    }

    /// The frame at the state's s, or at the orthogonal projection of p continued from it; sets
    /// `self.s` (and `projection_failure` on the first failure, keeping the state's s).
    #[inline]
    fn project(&mut self, s_state: f64) {
        if self.projection == Projection::NonOrthogonal {
            self.s = s_state;
            self.frame = self.path.frame(s_state);
            return;
        }
        let dom = self.path.domain();
        let path = &self.path;
        match frenet_control::projection::project_orthogonal(
            |s| path.frame(s),
            &self.p,
            s_state,
            dom.s_start,
            dom.s_end,
        ) {
            Ok((s, frame)) => (self.s, self.frame) = (s, frame),
            Err(e) => {
                self.projection_failure.get_or_insert(e);
                self.s = s_state;
                self.frame = self.path.frame(s_state.clamp(dom.s_start, dom.s_end));
            }
        }
    }

    /// ṡ = ⟨T, J_v q̇⟩/(1 − κ d₂) at the last evaluation's frame, p and J_v.
    fn orthogonal_s_dot(&self, q_dot: &[f64]) -> f64 {
        let f = &self.frame;
        let cols = self.j_v.as_slice().chunks_exact(3);
        let v: Vec3 = cols.zip(q_dot).fold(Vec3::zeros(), |v, (c, &qd)| {
            v + qd * Vec3::new(c[0], c[1], c[2])
        });
        let d2 = f.n.dot(&(self.p - f.r));
        frenet_control::projection::orthogonal_s_dot(f.t.dot(&v), f.kappa, d2)
    }

    /// Evaluates the controller at (t, x) with the given measured q̇: fills `self.out`,
    /// `self.frame`, `self.p`, `self.s_dot`. Allocation-free.
    pub fn control_with(&mut self, t: f64, x: &[f64], q_dot: &[f64]) {
        self.terms_at_state = false;
        let l = self.layout;
        let s_dot_d = self.path.profile().s_dot(t);
        let q = &x[l.q()];
        self.p = frenet_robot::position_and_jacobian(&self.model, &mut self.data, q, self.tip);
        // J_v, J_ω = rows 0..3 and 3..6 of the 6×n frame Jacobian (all column-major); R and J_ω
        // only for a law that asks (the drift columns take R from the placements, `r_tip`).
        let jac = self.data.jac.as_slice().chunks_exact(6);
        let cols = self.j_v.as_mut_slice().chunks_exact_mut(3);
        if self.needs.orientation {
            self.r_tip = frenet_robot::frame_rotation(&self.model, &self.data, self.tip);
            for ((jv, jw), jc) in cols
                .zip(self.j_w.as_mut_slice().chunks_exact_mut(3))
                .zip(jac)
            {
                jv.copy_from_slice(&jc[..3]);
                jw.copy_from_slice(&jc[3..]);
            }
        } else {
            for (jv, jc) in cols.zip(jac) {
                jv.copy_from_slice(&jc[..3]);
            }
        }
        self.project(x[l.s()]);
        let s = self.s;
        // The input is written out in both branches on purpose: one input built before the
        // dispatch, its model terms chosen at run time, costs the paper tick 53 instructions
        // (2855 -> 2908 per tick under callgrind).
        if let LoopController::LambdaTracking(c) = &mut self.controller {
            // Its needs are the stage's (R and J_ω at most, checked in `new`): no model terms,
            // and inlined, no input struct in memory.
            let input = ControlInput {
                t,
                s,
                s_dot_d,
                frame: &self.frame,
                q,
                q_dot,
                p: &self.p,
                j_v: &self.j_v,
                r: self.needs.orientation.then_some(&self.r_tip),
                j_w: self.needs.orientation.then_some(&self.j_w),
                model: ModelTerms::default(),
                path_rates: None,
                states: &x[l.states()],
            };
            c.tick(&input, &mut self.out);
        } else {
            self.update_model_terms(q, q_dot);
            let nd = self.needs;
            if nd.path_rates {
                self.path_rates = path_rates(&self.path, s, t);
            }
            let model = ModelTerms {
                m: nd.mass_matrix.then_some(&self.m_nominal),
                nle: nd.bias.then_some(&self.nle_nominal),
                g: nd.gravity.then_some(&self.g_nominal),
                j_v_dot: nd.j_v_dot.then_some(&self.j_v_dot),
            };
            let input = ControlInput {
                t,
                s,
                s_dot_d,
                frame: &self.frame,
                q,
                q_dot,
                p: &self.p,
                j_v: &self.j_v,
                r: self.needs.orientation.then_some(&self.r_tip),
                j_w: self.needs.orientation.then_some(&self.j_w),
                model,
                path_rates: nd.path_rates.then_some(&self.path_rates),
                states: &x[l.states()],
            };
            self.controller.tick(&input, &mut self.out);
        }
        self.s_dot = match self.projection {
            Projection::NonOrthogonal => self.out.s_dot_factor * s_dot_d,
            Projection::Orthogonal => self.orthogonal_s_dot(q_dot),
        };
    }

    /// The nominal model's terms the law asked for, at (q, q̇). Allocation-free.
    fn update_model_terms(&mut self, q: &[f64], q_dot: &[f64]) {
        let nd = self.needs;
        if nd.j_v_dot {
            // data.jac is the tip's Jacobian at q (filled just before by `control_with`).
            frenet_robot::jacobian_time_derivative(
                &self.model,
                &self.data,
                q_dot,
                self.j_v_dot.as_mut_slice(),
            );
        }
        if nd.mass_matrix || nd.bias {
            frenet_robot::mass_matrix_and_bias(&self.model, &mut self.data, q, q_dot);
            self.m_nominal.copy_from(&self.data.m);
            self.nle_nominal.copy_from(&self.data.nle);
        }
        if nd.gravity {
            let g = frenet_robot::gravity(&self.model, &mut self.data, q);
            self.g_nominal.copy_from(g);
        }
    }

    /// R(q) of the tip at the last evaluation (tool axes in base coordinates): the one the law
    /// was given, or, for a law without an orientation task, from the placements that
    /// evaluation left in the workspace (nothing moves them before the next evaluation: the
    /// step's M and n on a shared plant are at the same q).
    #[inline]
    pub fn r_tip(&self) -> Mat3 {
        if self.needs.orientation {
            self.r_tip
        } else {
            frenet_robot::frame_rotation(&self.model, &self.data, self.tip)
        }
    }

    /// R̃ = SᵀR: the tool's orientation relative to the path frame at the last evaluation.
    #[inline]
    pub fn r_rel(&self) -> Mat3 {
        self.frame.s_mat().transpose() * self.r_tip()
    }

    /// The constant half of [`ClosedLoop::cos_rel_angle`] for a fixed relative orientation R_0:
    /// C = R_0 R_fᵀ, R_f the tip frame's fixed rotation in its body.
    pub fn rel_angle_reference(&self, r_0: &Mat3) -> Mat3 {
        r_0 * self.model.frame(self.tip).rot.transpose()
    }

    /// cos ∠(R̃ R_0ᵀ) = (tr(R̃ R_0ᵀ) − 1)/2 at the last evaluation, with `c` from
    /// [`ClosedLoop::rel_angle_reference`], without forming R or R̃: with R = R_b R_f (the
    /// carrying body's rotation in the evaluation's placements, the frame's fixed offset),
    /// tr(Sᵀ R_b R_f R_0ᵀ) = Σ (Sᵀ R_b) ∘ C — one 3×3 product a step instead of two.
    #[inline]
    pub fn cos_rel_angle(&self, c: &Mat3) -> f64 {
        let f = &self.frame;
        // (SᵀR_b)_ij = s_i · r_j with s = (T, N, B) and r_j the columns of R_b.
        let trace_with = |r: &Mat3| {
            let mut trace = 0.0;
            for j in 0..3 {
                let r_j = r.column(j);
                trace += c[(0, j)] * f.t.dot(&r_j)
                    + c[(1, j)] * f.n.dot(&r_j)
                    + c[(2, j)] * f.b.dot(&r_j);
            }
            trace
        };
        let trace = match self.model.frame(self.tip).body {
            Some(b) => trace_with(&self.data.body_rot[b]),
            None => trace_with(&Mat3::identity()),
        };
        0.5 * (trace - 1.0)
    }

    /// The R_0 the orientation error columns are measured against: the controller's full goal
    /// when it gives one, else R̃(0) (docs/orientation.md).
    pub fn orientation_reference(&self) -> Mat3 {
        match self.controller.orientation_goal() {
            Some(frenet_control::OrientationGoal::Full { r_0: Some(r) }) => *r,
            _ => self.r_rel0,
        }
    }

    /// The controller's axis goal (tool axis t in tool coordinates, b in SF coordinates), if any.
    pub fn axis_goal(&self) -> Option<(Vec3, Vec3)> {
        match self.controller.orientation_goal() {
            Some(frenet_control::OrientationGoal::Axis { tool_axis, along }) => {
                Some((*tool_axis, along.vector()))
            }
            _ => None,
        }
    }

    /// The controller at (t, x) with q̇ taken from the state.
    pub fn control(&mut self, t: f64, x: &[f64]) {
        let l = self.layout;
        // Split borrow: q̇ is read from x, which is not part of self.
        self.control_with(t, x, &x[l.q_dot()]);
        self.terms_at_state = self.needs.mass_matrix && self.needs.bias;
    }

    /// One step of the semi-implicit method: the stiff velocity feedback u = u_rest − D·q̇ of
    /// the law ([`Controller::velocity_feedback`]; D = K·K_d for λ-tracking) is taken at the
    /// end of the step,
    /// (M + h·D)·q̇ₖ₊₁ = M·q̇ₖ + h(u_rest − n(q,q̇)),
    /// then qₖ₊₁ = qₖ + h·q̇ₖ₊₁, the law's states by [`Controller::advance`] with q̇ₖ₊₁
    /// (e_q,ₖ₊₁ = e_q,ₖ + h(q̇ₖ₊₁ − q̇_ref), Kₖ₊₁ = Kₖ + h·K̇ₖ), sₖ₊₁ = sₖ + h·φ·ṡ_d(tₖ + h/2).
    /// First order; stable for any h on the velocity loop. Friction is linearized about q̇ₖ and
    /// taken implicitly too; a joint whose torque is saturated at tₖ gets the clamped torque
    /// explicitly. M and n come from the plant model. A diagonal D keeps the matrix symmetric
    /// positive definite (Cholesky); a full D (computed torque: M̂·K_d) makes it unsymmetric,
    /// solved by LU with partial pivoting. Expects [`ClosedLoop::control`] and
    /// [`ClosedLoop::apply_actuators`] to have been called at (t, x), as
    /// [`crate::Simulation::evaluate`] does. Returns false when the matrix cannot be factored
    /// (a broken state). Allocation-free.
    pub fn semi_implicit_step(&mut self, t: f64, x: &mut [f64], h: f64) -> bool {
        let l = self.layout;
        let n = l.n;
        with_law!(&self.controller, c => c.velocity_feedback(
            &x[l.states()],
            &self.out,
            &mut self.feedback
        ));
        let (pm, pd) = if self.shared_plant {
            (&self.model, &mut self.data)
        } else {
            (&self.plant_model, &mut self.plant_data)
        };
        // M and n in one pass (with a shared plant the kinematics of `control` are reused), or
        // those the law's tick computed at this very state (computed torque).
        let (m, nle) = if self.shared_plant && self.terms_at_state {
            (&self.m_nominal, &self.nle_nominal)
        } else {
            frenet_robot::mass_matrix_and_bias(pm, pd, &x[l.q()], &x[l.q_dot()]);
            (&pd.m, &pd.nle)
        };
        let fb = &self.feedback;
        // The explicit torques r and the implicit diagonal d of (M + h·D)·q̇ₖ₊₁ = M·q̇ₖ + h(r − n).
        let (r, d) = (&mut self.r_explicit, &mut self.d_implicit);
        match fb.kind {
            FeedbackKind::Diagonal => {
                r.copy_from(&fb.u_rest);
                d.copy_from(&fb.d);
            }
            FeedbackKind::Full => {
                r.copy_from(&fb.u_rest);
                d.fill(0.0);
            }
            FeedbackKind::None => {
                r.copy_from(&self.out.u);
                d.fill(0.0);
            }
        }
        if self.any_saturated {
            for i in (0..n).filter(|&i| self.saturated[i]) {
                (r[i], d[i]) = (self.u_applied[i], 0.0);
            }
        }
        if let Some(fr) = &self.friction {
            for i in 0..n {
                // τ_f(q̇ₖ₊₁) ≈ τ_f(q̇ₖ) + τ_f′(q̇ₖ)(q̇ₖ₊₁ − q̇ₖ).
                let q_dot = x[n + i];
                let slope = fr.slope(i, q_dot);
                r[i] += -fr.torque(i, q_dot) + slope * q_dot;
                d[i] += slope;
            }
        }
        let solved = if fb.kind == FeedbackKind::Full {
            crate::semi_implicit::solve_step_full(
                m,
                &x[l.q_dot()],
                h,
                self.r_explicit.as_slice(),
                nle.as_slice(),
                self.d_implicit.as_slice(),
                &fb.d_full,
                &self.saturated,
                &mut self.lu,
                &mut self.b,
            )
        } else {
            crate::semi_implicit::solve_step(
                m,
                &x[l.q_dot()],
                h,
                self.r_explicit.as_slice(),
                nle.as_slice(),
                self.d_implicit.as_slice(),
                &mut self.a,
                &mut self.b,
            )
        };
        if !solved {
            return false;
        }
        for i in 0..n {
            let q_dot_new = self.b[i];
            x[i] += h * q_dot_new;
            x[n + i] = q_dot_new;
        }
        let (head, tail) = x.split_at_mut(l.states().start);
        with_law!(&mut self.controller, c => c.advance(
            &self.out,
            &mut tail[..l.n_states],
            h,
            Some(&head[l.q_dot()])
        ));
        match self.projection {
            Projection::NonOrthogonal => {
                x[l.s()] += h * self.out.s_dot_factor * self.path.profile().s_dot(t + 0.5 * h);
            }
            // The continuation: from the projection at tₖ with the end-of-step velocity.
            Projection::Orthogonal => {
                x[l.s()] = self.s + h * self.orthogonal_s_dot(&x[l.q_dot()]);
            }
        }
        true
    }

    /// The discrete update of a sampled controller over the period `dt` after its tick: the
    /// law's states by [`Controller::advance`], s by the tick's ṡ (from the tick's projected s
    /// under the orthogonal projection).
    pub fn advance_controller(&mut self, x: &mut [f64], dt: f64) {
        let l = self.layout;
        with_law!(&mut self.controller, c => c.advance(&self.out, &mut x[l.states()], dt, None));
        match self.projection {
            Projection::NonOrthogonal => x[l.s()] += dt * self.s_dot,
            Projection::Orthogonal => x[l.s()] = self.s + dt * self.s_dot,
        }
    }

    /// u_applied = saturate(u) from the last controller evaluation, and the saturation flags.
    pub fn apply_actuators(&mut self) {
        self.u_applied.copy_from(&self.out.u);
        self.saturate_applied();
    }

    /// Saturates `u_applied` in place and records which joints saturated.
    pub fn saturate_applied(&mut self) {
        self.any_saturated = match &self.saturation {
            Some(s) => s.apply(self.u_applied.as_mut_slice(), &mut self.saturated),
            None => false,
        };
    }

    /// q̈ = M⁻¹(u − τ_f(q̇) − C q̇ − g) for the applied torque `u_applied`, eq. (8) plus
    /// friction, on the plant model, into `self.q_ddot`.
    fn forward_dynamics(&mut self, q: &[f64], q_dot: &[f64]) {
        if let Some(fr) = &self.friction {
            for i in 0..q_dot.len() {
                self.b[i] = self.u_applied[i] - fr.torque(i, q_dot[i]);
            }
        } else {
            self.b.copy_from(&self.u_applied);
        }
        let (pm, pd) = if self.shared_plant {
            (&self.model, &mut self.data)
        } else {
            (&self.plant_model, &mut self.plant_data)
        };
        let q_ddot = frenet_robot::forward_dynamics(pm, pd, q, q_dot, self.b.as_slice());
        self.q_ddot.copy_from(q_ddot);
    }

    /// The plant alone driven by the held torque `u_applied`: (q, q̇)′ = (q̇, q̈). For sampled
    /// control.
    pub fn plant(&mut self) -> HeldPlant<'_> {
        HeldPlant { cl: self }
    }
}

/// Samples of the path searched for the closest point to p(q0) (orthogonal projection).
pub const INITIAL_SAMPLES: usize = 4096;

/// s̈_d(t) of the profile, and κ′(s), τ′(s) by central differences of the path's frame with
/// δ = 1e-5 m (one-sided at the ends of the domain); the error is O(δ²) relative, ~1e-10 on the
/// shipped paths (exact zeros on a helix).
fn path_rates(path: &Path, s: f64, t: f64) -> PathRates {
    const DELTA: f64 = 1e-5;
    let dom = path.domain();
    let (a, b) = ((s - DELTA).max(dom.s_start), (s + DELTA).min(dom.s_end));
    let (fa, fb) = (path.frame(a), path.frame(b));
    let ds = b - a;
    PathRates {
        s_ddot_d: path.profile().s_ddot(t),
        kappa_s: if ds > 0.0 {
            (fb.kappa - fa.kappa) / ds
        } else {
            0.0
        },
        tau_s: if ds > 0.0 {
            (fb.tau - fa.tau) / ds
        } else {
            0.0
        },
    }
}

impl OdeSystem for ClosedLoop {
    fn dim(&self) -> usize {
        self.layout.dim()
    }

    /// ẋ = (q̇, q̈, ċ, ṡ) with the continuous-time controller.
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let l = self.layout;
        self.control(t, x);
        self.apply_actuators();
        self.forward_dynamics(&x[l.q()], &x[l.q_dot()]);
        dx[l.q()].copy_from_slice(&x[l.q_dot()]);
        dx[l.q_dot()].copy_from_slice(self.q_ddot.as_slice());
        dx[l.states()].copy_from_slice(&self.out.state_dot);
        dx[l.s()] = self.s_dot;
    }
}

/// The plant (q, q̇) driven by a held torque, for the sampled controller's substeps.
pub struct HeldPlant<'a> {
    cl: &'a mut ClosedLoop,
}

impl OdeSystem for HeldPlant<'_> {
    fn dim(&self) -> usize {
        2 * self.cl.layout.n
    }

    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        let n = self.cl.layout.n;
        self.cl.forward_dynamics(&x[..n], &x[n..]);
        dx[..n].copy_from_slice(&x[n..]);
        dx[n..].copy_from_slice(self.cl.q_ddot.as_slice());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use frenet_control::{KinematicController, KinematicStage, LambdaTracking, Signal};
    use frenet_path::{Handedness, Helix, ProfileSpec};
    use nalgebra::Vector3;

    /// λ-tracking behind a wrapper the loop does not recognize: it takes the `dyn` path.
    #[derive(Debug)]
    struct Opaque(Cascade);

    impl Controller for Opaque {
        fn name(&self) -> &str {
            self.0.name()
        }
        fn joints(&self) -> usize {
            self.0.joints()
        }
        fn needs(&self) -> Needs {
            self.0.needs()
        }
        fn projection(&self) -> Projection {
            self.0.projection()
        }
        fn state_names(&self) -> Vec<String> {
            self.0.state_names()
        }
        fn set_initial_relative_orientation(&mut self, r_rel: &Mat3) {
            self.0.set_initial_relative_orientation(r_rel)
        }
        fn initial_states(&self, states: &mut [f64]) {
            self.0.initial_states(states)
        }
        fn signals(&self) -> Vec<Signal> {
            self.0.signals()
        }
        fn tick(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput) {
            self.0.tick(input, out)
        }
        fn advance(&mut self, out: &ControlOutput, x: &mut [f64], dt: f64, v: Option<&[f64]>) {
            self.0.advance(out, x, dt, v)
        }
        fn velocity_feedback(&self, x: &[f64], out: &ControlOutput, fb: &mut VelocityFeedback) {
            self.0.velocity_feedback(x, out, fb)
        }
    }

    /// The paper case (section 5) with `controller`.
    fn paper(controller: Box<dyn Controller>) -> crate::Simulation {
        let model = Model::builtin("kinova-gen3").unwrap();
        let helix = Helix::new(0.5, 0.05, Handedness::Right, 0.0);
        let turn = helix.turn_length();
        let spec = ProfileSpec::Constant { s_dot: 0.25 };
        let path = Path::from_curve(Box::new(helix), &spec, Some(turn)).unwrap();
        let q0_deg = [-1.34, 87.65, -3.02, 108.60, -1.54, -106.32, -87.16];
        let q0: Vec<f64> = q0_deg.iter().map(|d: &f64| d.to_radians()).collect();
        crate::SimulationBuilder::new(model, Arc::new(path), controller)
            .q0(&q0)
            .build()
            .unwrap()
    }

    #[test]
    fn lambda_tracking_called_statically_steps_bit_for_bit_as_through_dyn() {
        let kinematic = KinematicStage::new(
            KinematicController::paper(Vector3::repeat(50.0)),
            Vector3::zeros(),
            Vector3::zeros(),
            7,
        );
        let law = LambdaTracking {
            k_p: DVector::from_element(7, 5.0),
            k_d: DVector::from_element(7, 5.0),
            lambda: 0.1,
            k_max: None,
        };
        let cascade = Cascade::new(kinematic, law, 1.0);
        let start = paper(Box::new(cascade.clone())).x().to_vec();
        let mut fast = paper(Box::new(cascade.clone()));
        let mut slow = paper(Box::new(Opaque(cascade)));
        let (a, b) = (
            &fast.closed_loop().controller,
            &slow.closed_loop().controller,
        );
        assert!(matches!(a, LoopController::LambdaTracking(_)));
        assert!(matches!(b, LoopController::Dyn(_)));
        for _ in 0..300 {
            fast.step().unwrap();
            slow.step().unwrap();
        }
        assert_eq!(fast.x(), slow.x());
        let (a, b) = (&fast.closed_loop().out, &slow.closed_loop().out);
        assert_eq!(a.signals, b.signals);
        assert_eq!(a.state_dot, b.state_dot);
        assert_eq!(a.u, b.u);
        // Not two states that never moved: q, q̇, e_q, K and s all left x(0).
        assert!(fast.x().iter().zip(&start).all(|(x, x0)| x != x0));
    }
}
