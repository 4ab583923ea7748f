//! PD control with gravity compensation on the nominal model, on the kinematic stage's joint
//! errors: u = −K_d ė_q − K_p e_q + g(q), with ė_q = q̇ − q̇_ref (eq. 16) and e_q = ∫ė_q dt.
//! The classic baseline: no adaptation, only the model's gravity.

use crate::controller::{
    ControlInput, ControlOutput, Controller, FeedbackKind, Needs, Signal, VelocityFeedback,
};
use crate::math::VecN;
use crate::stage::KinematicStage;

/// PD + g(q). States: e_q (n).
#[derive(Clone, Debug)]
pub struct PdGravity {
    pub kinematic: KinematicStage,
    /// K_p = diag(k_p) [N·m/rad].
    pub k_p: VecN,
    /// K_d = diag(k_d) [N·m·s/rad].
    pub k_d: VecN,
    /// g(q) of the last tick [N·m].
    g: VecN,
}

impl PdGravity {
    pub fn new(kinematic: KinematicStage, k_p: VecN, k_d: VecN) -> Self {
        let n = kinematic.joints();
        PdGravity {
            kinematic,
            k_p,
            k_d,
            g: VecN::zeros(n),
        }
    }
}

/// The signals every joint-space law on the kinematic stage reports.
pub(crate) fn stage_signals() -> Vec<Signal> {
    vec![
        Signal::new("q_dot_ref", true, "rad/s", "q̇_ref, eq. (14)"),
        Signal::new("e_q_dot", true, "rad/s", "ė_q = q̇ − q̇_ref, eq. (16)"),
        Signal::new("e_q", true, "rad", "e_q = ∫ė_q dt").stateful(),
    ]
}

/// Writes q_dot_ref, e_q_dot, e_q into the first 3n signal values.
pub(crate) fn write_stage_signals(st: &KinematicStage, e_q: &[f64], sig: &mut [f64]) {
    let n = st.joints();
    sig[..n].copy_from_slice(st.q_dot_ref.as_slice());
    sig[n..2 * n].copy_from_slice(st.e_q_dot.as_slice());
    sig[2 * n..3 * n].copy_from_slice(e_q);
}

impl Controller for PdGravity {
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
        "pd-gravity"
    }

    fn joints(&self) -> usize {
        self.kinematic.joints()
    }

    fn needs(&self) -> Needs {
        Needs {
            gravity: true,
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
        stage_signals()
    }

    fn tick(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput) {
        let st = &mut self.kinematic;
        st.update(input);
        st.report_into(out);
        let g = input.model.g.expect("pd-gravity declares Needs::gravity");
        self.g.copy_from(g);
        let e_q = input.states;
        for i in 0..st.joints() {
            out.u[i] = -self.k_d[i] * st.e_q_dot[i] - self.k_p[i] * e_q[i] + g[i];
        }
        out.state_dot.copy_from_slice(st.e_q_dot.as_slice());
        write_stage_signals(st, e_q, &mut out.signals);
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

    /// D = K_d, u_rest = K_d q̇_ref − K_p e_q + g.
    fn velocity_feedback(&self, states: &[f64], _out: &ControlOutput, fb: &mut VelocityFeedback) {
        fb.kind = FeedbackKind::Diagonal;
        let q_dot_ref = &self.kinematic.q_dot_ref;
        for i in 0..self.joints() {
            fb.d[i] = self.k_d[i];
            fb.u_rest[i] = self.k_d[i] * q_dot_ref[i] - self.k_p[i] * states[i] + self.g[i];
        }
    }
}
