//! The closed loop of the paper as an ODE in x = (q, q̇, e_q, K, s), 3n + 2 numbers.
//!
//! q̇_ref depends on (q, s) only and ė_q uses the state q̇, so u is an explicit function of x:
//! there is no algebraic loop (paper-case.md).

use std::sync::Arc;

use frenet_control::math::{Mat3xN, Vec3, VecN};
use frenet_control::{
    Cascade, CascadeInput, CascadeOutput, Damping, KinematicController, LambdaTracking, NullSpace,
};
use frenet_path::{Frame, Path};
use frenet_robot::{Data, FrameId, Model};
use nalgebra::{DMatrix, DVector};

use crate::effects::{Friction, Saturation};
use crate::integrators::OdeSystem;
use crate::scenario::Scenario;

/// Offsets of the parts of x.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    pub n: usize,
}

impl Layout {
    pub fn dim(&self) -> usize {
        3 * self.n + 2
    }
    pub fn q(&self) -> std::ops::Range<usize> {
        0..self.n
    }
    pub fn q_dot(&self) -> std::ops::Range<usize> {
        self.n..2 * self.n
    }
    pub fn e_q(&self) -> std::ops::Range<usize> {
        2 * self.n..3 * self.n
    }
    pub fn k(&self) -> usize {
        3 * self.n
    }
    pub fn s(&self) -> usize {
        3 * self.n + 1
    }
}

/// The plant, the path and the controller, with every buffer of a tick allocated once.
#[derive(Clone, Debug)]
pub struct ClosedLoop {
    pub layout: Layout,
    /// The controller's nominal model: p = k(q) and J_v.
    pub model: Model,
    pub data: Data,
    /// The plant's model: the dynamics (the nominal model unless the scenario's `[plant]` differs).
    pub plant_model: Model,
    pub plant_data: Data,
    /// Plant friction, if any.
    pub friction: Option<Friction>,
    /// Actuator saturation, if any.
    pub saturation: Option<Saturation>,
    /// The torque actually applied to the plant at the last evaluation [N·m].
    pub u_applied: DVector<f64>,
    /// Joints saturated at the last evaluation (bit i = joint i + 1).
    pub saturated: u64,
    /// The plant is the nominal model: dynamics run on `model`/`data`, reusing the controller's
    /// kinematics at the same q.
    shared_plant: bool,
    /// q̈ of the last forward-dynamics evaluation [rad/s²].
    q_ddot: DVector<f64>,
    pub path: Arc<Path>,
    pub cascade: Cascade,
    pub tip: FrameId,
    /// The outputs of the last controller evaluation.
    pub out: CascadeOutput,
    /// The path frame of the last controller evaluation.
    pub frame: Frame,
    /// ṡ of the last controller evaluation [m/s].
    pub s_dot: f64,
    /// p of the last controller evaluation [m].
    pub p: Vec3,
    j_v: Mat3xN,
    e_q: VecN,
    a: DMatrix<f64>,
    b: DVector<f64>,
    /// The semi-implicit step's explicit torques r and implicit diagonal d (see
    /// [`crate::semi_implicit`]).
    r_explicit: DVector<f64>,
    d_implicit: DVector<f64>,
}

impl ClosedLoop {
    /// Builds the loop of a validated scenario.
    pub fn new(scenario: &Scenario) -> ClosedLoop {
        let built = scenario.built();
        let model = built.model.clone();
        let n = model.nq();
        let cascade = Cascade {
            kinematic: KinematicController {
                k_k: Vec3::from(scenario.k_k),
                damping: scenario.damping.as_ref().map(|d| Damping {
                    sigma_threshold: d.sigma_threshold,
                    mu_max: d.mu_max,
                }),
                null_space: scenario
                    .null_space
                    .as_ref()
                    .map(|(gain, posture)| NullSpace {
                        gain: *gain,
                        q_posture: VecN::from_column_slice(posture),
                    }),
            },
            dynamic: LambdaTracking {
                k_p: VecN::from_column_slice(&scenario.k_p),
                k_d: VecN::from_column_slice(&scenario.k_d),
                lambda: scenario.lambda,
                k_max: scenario.k_max,
            },
            d_d: Vec3::from(scenario.d_d),
            d_dot_d: Vec3::from(scenario.d_dot_d),
        };
        let path = built.path.clone();
        let frame = path.frame(path.domain().s_start);
        ClosedLoop {
            layout: Layout { n },
            data: model.new_data(),
            plant_data: built.plant_model.new_data(),
            plant_model: built.plant_model.clone(),
            friction: scenario.plant.friction.clone().filter(Friction::is_active),
            saturation: scenario.plant.saturation.clone(),
            u_applied: DVector::zeros(n),
            saturated: 0,
            shared_plant: scenario.plant.robot == "nominal" && scenario.plant.mass_scale == 1.0,
            q_ddot: DVector::zeros(n),
            tip: model.tip(),
            model,
            path,
            cascade,
            out: CascadeOutput::new(n),
            frame,
            s_dot: 0.0,
            p: Vec3::zeros(),
            j_v: Mat3xN::zeros(n),
            e_q: VecN::zeros(n),
            a: DMatrix::zeros(n, n),
            b: DVector::zeros(n),
            r_explicit: DVector::zeros(n),
            d_implicit: DVector::zeros(n),
        }
    }

    /// The initial state x(0) = (q0, q̇0, 0, K0, s_start).
    pub fn initial_state(&self, scenario: &Scenario) -> Vec<f64> {
        let l = self.layout;
        let mut x = vec![0.0; l.dim()];
        x[l.q()].copy_from_slice(&scenario.q0);
        x[l.q_dot()].copy_from_slice(&scenario.q_dot0);
        x[l.k()] = scenario.k0;
        x[l.s()] = self.path.domain().s_start;
        x
    }

    /// Evaluates the whole controller at (t, x) with the given measured q̇: fills `self.out`,
    /// `self.frame`, `self.p`, `self.s_dot`. Allocation-free.
    pub fn control_with(&mut self, t: f64, x: &[f64], q_dot: &[f64]) {
        let l = self.layout;
        let s = x[l.s()];
        self.frame = self.path.frame(s);
        self.s_dot = self.path.profile().s_dot(t);
        let q = &x[l.q()];
        self.p = frenet_robot::position_and_jacobian(&self.model, &mut self.data, q, self.tip);
        // J_v = the first three rows of the 6×n frame Jacobian (both column-major).
        let jac = self.data.jac.as_slice().chunks_exact(6);
        for (jv, jc) in self.j_v.as_mut_slice().chunks_exact_mut(3).zip(jac) {
            jv.copy_from_slice(&jc[..3]);
        }
        self.e_q.as_mut_slice().copy_from_slice(&x[l.e_q()]);
        let input = CascadeInput {
            frame: &self.frame,
            s_dot: self.s_dot,
            p: &self.p,
            j_v: &self.j_v,
            q,
            q_dot,
            e_q: &self.e_q,
            k: x[l.k()],
        };
        self.cascade.tick(&input, &mut self.out);
    }

    /// The controller at (t, x) with q̇ taken from the state.
    pub fn control(&mut self, t: f64, x: &[f64]) {
        let l = self.layout;
        // Split borrow: q̇ is read from x, which is not part of self.
        self.control_with(t, x, &x[l.q_dot()]);
    }

    /// One step of the semi-implicit method: the stiff velocity feedback −K·K_d·q̇ is taken at
    /// the end of the step,
    /// (M + h·K·K_d)·q̇ₖ₊₁ = M·q̇ₖ + h(−n(q,q̇) + K·K_d·q̇_ref − K·K_p·e_q),
    /// then qₖ₊₁ = qₖ + h·q̇ₖ₊₁, e_q,ₖ₊₁ = e_q,ₖ + h(q̇ₖ₊₁ − q̇_ref), Kₖ₊₁ = Kₖ + h·K̇ₖ,
    /// sₖ₊₁ = sₖ + h·ṡ(tₖ + h/2). First order; stable for any h on the velocity loop.
    /// Friction is linearized about q̇ₖ and taken implicitly too; a joint whose torque is
    /// saturated at tₖ gets the clamped torque explicitly. M and n come from the plant model.
    /// Expects [`ClosedLoop::control`] to have been called at (t, x). Returns false when the
    /// mass matrix is not positive definite (a broken state). Allocation-free.
    pub fn semi_implicit_step(&mut self, t: f64, x: &mut [f64], h: f64) -> bool {
        let l = self.layout;
        let n = l.n;
        let k = x[l.k()];
        self.apply_actuators();
        let (pm, pd) = if self.shared_plant {
            (&self.model, &mut self.data)
        } else {
            (&self.plant_model, &mut self.plant_data)
        };
        // M and n in one pass; with a shared plant the kinematics of `control` are reused.
        frenet_robot::mass_matrix_and_bias(pm, pd, &x[l.q()], &x[l.q_dot()]);
        let kd = &self.cascade.dynamic.k_d;
        let kp = &self.cascade.dynamic.k_p;
        // The explicit torques r and the implicit diagonal d of (M + h·D)·q̇ₖ₊₁ = M·q̇ₖ + h(r − n).
        for i in 0..n {
            let q_dot = x[n + i];
            let (mut rhs, mut diag) = if self.saturated & (1 << i.min(63)) != 0 {
                (self.u_applied[i], 0.0)
            } else {
                (
                    k * kd[i] * self.out.q_dot_ref[i] - k * kp[i] * x[2 * n + i],
                    k * kd[i],
                )
            };
            if let Some(fr) = &self.friction {
                // τ_f(q̇ₖ₊₁) ≈ τ_f(q̇ₖ) + τ_f′(q̇ₖ)(q̇ₖ₊₁ − q̇ₖ).
                let slope = fr.slope(i, q_dot);
                rhs += -fr.torque(i, q_dot) + slope * q_dot;
                diag += slope;
            }
            self.r_explicit[i] = rhs;
            self.d_implicit[i] = diag;
        }
        if !crate::semi_implicit::solve_step(
            &pd.m,
            &x[l.q_dot()],
            h,
            self.r_explicit.as_slice(),
            pd.nle.as_slice(),
            self.d_implicit.as_slice(),
            &mut self.a,
            &mut self.b,
        ) {
            return false;
        }
        for i in 0..n {
            let q_dot_new = self.b[i];
            x[i] += h * q_dot_new;
            x[2 * n + i] += h * (q_dot_new - self.out.q_dot_ref[i]);
            x[n + i] = q_dot_new;
        }
        x[l.k()] = k + h * self.out.k_dot;
        x[l.s()] += h * self.path.profile().s_dot(t + 0.5 * h);
        true
    }

    /// u_applied = saturate(u) from the last controller evaluation, and the saturation mask.
    pub fn apply_actuators(&mut self) {
        self.u_applied.copy_from(&self.out.u);
        self.saturate_applied();
    }

    /// Saturates `u_applied` in place and records which joints saturated.
    pub fn saturate_applied(&mut self) {
        self.saturated = match &self.saturation {
            Some(s) => s.apply(self.u_applied.as_mut_slice()),
            None => 0,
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
        let q_ddot = frenet_robot::aba(pm, pd, q, q_dot, self.b.as_slice());
        self.q_ddot.copy_from(q_ddot);
    }

    /// The plant alone driven by the held torque `u_applied`: (q, q̇)′ = (q̇, q̈). For sampled
    /// control.
    pub fn plant(&mut self) -> HeldPlant<'_> {
        HeldPlant { cl: self }
    }
}

impl OdeSystem for ClosedLoop {
    fn dim(&self) -> usize {
        self.layout.dim()
    }

    /// ẋ = (q̇, q̈, ė_q, K̇, ṡ) with the continuous-time controller.
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let l = self.layout;
        self.control(t, x);
        self.apply_actuators();
        self.forward_dynamics(&x[l.q()], &x[l.q_dot()]);
        dx[l.q()].copy_from_slice(&x[l.q_dot()]);
        dx[l.q_dot()].copy_from_slice(self.q_ddot.as_slice());
        dx[l.e_q()].copy_from_slice(self.out.e_q_dot.as_slice());
        dx[l.k()] = self.out.k_dot;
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
