//! Computed-torque control on the nominal model, on the kinematic stage's errors:
//! u = M̂(q)(q̈_ref − K_d ė_q − K_p e_q) + n̂(q, q̇), n̂ = Ĉ q̇ + ĝ, with ė_q = q̇ − q̇_ref
//! (eq. 16), e_q = ∫ė_q dt and q̈_ref the analytic time derivative of eq. (14) along the motion
//! ([`KinematicStage::q_ddot_ref_into`]). Optionally the law adds the torque of a nominal
//! joint friction model, τ̂_f(q̇) = b̂ q̇ + F̂_c tanh(q̇/v̂_s), at the measured q̇. On a plant equal
//! to the model (friction included) the joint error obeys ë_q + K_d ė_q + K_p e_q = 0 exactly.

use crate::controller::{
    ControlInput, ControlOutput, Controller, FeedbackKind, Needs, Signal, Status, VelocityFeedback,
};
use crate::math::{Mat3xN, VecN};
use crate::pd_gravity::{stage_signals, write_stage_signals};
use crate::stage::KinematicStage;

/// The law's model of joint friction: τ̂_f,i(q̇_i) = b_i q̇_i + F_c,i tanh(q̇_i / v_s).
#[derive(Clone, Debug, PartialEq)]
pub struct NominalFriction {
    /// b [N·m·s/rad] per joint.
    pub viscous: VecN,
    /// F_c [N·m] per joint.
    pub coulomb: VecN,
    /// v_s [rad/s].
    pub v_s: f64,
}

/// Computed torque. States: e_q (n).
#[derive(Clone, Debug)]
pub struct ComputedTorque {
    pub kinematic: KinematicStage,
    /// K_p [1/s²].
    pub k_p: VecN,
    /// K_d [1/s].
    pub k_d: VecN,
    /// q̈_ref of the last tick [rad/s²].
    pub q_ddot_ref: VecN,
    /// Friction compensation, if any.
    pub friction: Option<NominalFriction>,
    /// M̂ of the last tick, for the feedback matrix M̂·K_d.
    m: nalgebra::DMatrix<f64>,
    a: VecN,
    l_dot: Mat3xN,
}

impl ComputedTorque {
    pub fn new(kinematic: KinematicStage, k_p: VecN, k_d: VecN) -> Self {
        let n = kinematic.joints();
        ComputedTorque {
            kinematic,
            k_p,
            k_d,
            q_ddot_ref: VecN::zeros(n),
            friction: None,
            m: nalgebra::DMatrix::zeros(n, n),
            a: VecN::zeros(n),
            l_dot: Mat3xN::zeros(n),
        }
    }

    /// Adds the torque of `friction` at the measured q̇ to u.
    pub fn with_friction_compensation(mut self, friction: NominalFriction) -> Self {
        self.friction = Some(friction);
        self
    }
}

impl Controller for ComputedTorque {
    fn projection(&self) -> crate::Projection {
        self.kinematic.projection
    }

    fn orientation_goal(&self) -> Option<&crate::OrientationGoal> {
        self.kinematic.orientation.as_ref().map(|t| &t.goal)
    }

    fn set_initial_relative_orientation(&mut self, r_rel: &crate::math::Mat3) {
        self.kinematic.set_initial_relative_orientation(r_rel);
    }

    fn name(&self) -> &str {
        "computed-torque"
    }

    fn joints(&self) -> usize {
        self.kinematic.joints()
    }

    fn needs(&self) -> Needs {
        Needs {
            mass_matrix: true,
            bias: true,
            j_v_dot: true,
            path_rates: true,
            ..Needs::default()
        }
        .union(self.kinematic.needs())
    }

    fn state_names(&self) -> Vec<String> {
        (1..=self.joints()).map(|i| format!("e_q{i}")).collect()
    }

    fn initial_states(&self, states: &mut [f64]) {
        states.fill(0.0);
    }

    fn signals(&self) -> Vec<Signal> {
        let mut s = stage_signals();
        s.push(Signal::new(
            "q_ddot_ref",
            true,
            "rad/s²",
            "q̈_ref, the time derivative of eq. (14)",
        ));
        s
    }

    fn tick(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput) {
        let st = &mut self.kinematic;
        st.update(input);
        st.report_into(out);
        let n = st.joints();
        let (m, nle, j_v_dot, rates) = (
            input
                .model
                .m
                .expect("computed-torque declares Needs::mass_matrix"),
            input
                .model
                .nle
                .expect("computed-torque declares Needs::bias"),
            input
                .model
                .j_v_dot
                .expect("computed-torque declares Needs::j_v_dot"),
            input
                .path_rates
                .expect("computed-torque declares Needs::path_rates"),
        );
        if !st.q_ddot_ref_into(input, j_v_dot, rates, &mut self.l_dot, &mut self.q_ddot_ref) {
            out.status = Status::Singular;
        }
        let e_q = input.states;
        // a = q̈_ref − K_d ė_q − K_p e_q; u = M̂ a + n̂.
        for i in 0..n {
            self.a[i] = self.q_ddot_ref[i] - self.k_d[i] * st.e_q_dot[i] - self.k_p[i] * e_q[i];
        }
        out.u.copy_from(nle);
        out.u.gemv(1.0, m, &self.a, 1.0);
        if let Some(f) = &self.friction {
            // Explicit in the semi-implicit step: its slope cancels the plant friction's, which
            // the step takes implicitly.
            for (i, &q_dot) in input.q_dot.iter().enumerate().take(n) {
                out.u[i] += f.viscous[i] * q_dot + f.coulomb[i] * (q_dot / f.v_s).tanh();
            }
        }
        self.m.copy_from(m);
        out.state_dot.copy_from_slice(st.e_q_dot.as_slice());
        write_stage_signals(st, e_q, &mut out.signals);
        out.signals[3 * n..4 * n].copy_from_slice(self.q_ddot_ref.as_slice());
    }

    fn advance(
        &mut self,
        _out: &ControlOutput,
        states: &mut [f64],
        dt: f64,
        q_dot_end: Option<&[f64]>,
    ) {
        self.kinematic.advance_e_q(states, dt, q_dot_end);
    }

    /// The stiff part of ∂u/∂q̇ is −M̂·K_d (the dependence of n̂ and q̈_ref on q̇ stays explicit):
    /// D = M̂·K_d, full and unsymmetric; u_rest = u + D q̇.
    fn velocity_feedback(&self, _states: &[f64], out: &ControlOutput, fb: &mut VelocityFeedback) {
        let n = self.joints();
        fb.kind = FeedbackKind::Full;
        let q_dot = self.kinematic.e_q_dot.as_slice();
        let q_dot_ref = self.kinematic.q_dot_ref.as_slice();
        for j in 0..n {
            for i in 0..n {
                fb.d_full[(i, j)] = self.m[(i, j)] * self.k_d[j];
            }
        }
        // u_rest = u + D q̇, with q̇ = ė_q + q̇_ref (the velocity the tick measured).
        fb.u_rest.copy_from(&out.u);
        for j in 0..n {
            let v = q_dot[j] + q_dot_ref[j];
            for i in 0..n {
                fb.u_rest[i] += fb.d_full[(i, j)] * v;
            }
        }
    }
}
