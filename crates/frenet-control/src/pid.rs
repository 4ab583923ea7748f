//! PID control in joint space on the kinematic stage's errors, with no model: P on the joint
//! error e_q = ∫ė_q dt, D on its rate ė_q = q̇ − q̇_ref (eq. 16), I on ∫e_q dt:
//! u = −K_p e_q − K_d ė_q − K_i ∫e_q dt. The integral holds the gravity load that PD alone
//! leaves as a static error.

use crate::controller::{
    ControlInput, ControlOutput, Controller, FeedbackKind, Signal, VelocityFeedback,
};
use crate::math::VecN;
use crate::pd_gravity::{stage_signals, write_stage_signals};
use crate::stage::KinematicStage;

/// PID. States: e_q (n), then ∫e_q dt (n).
#[derive(Clone, Debug)]
pub struct Pid {
    pub kinematic: KinematicStage,
    /// K_p [N·m/rad].
    pub k_p: VecN,
    /// K_i [N·m/(rad·s)].
    pub k_i: VecN,
    /// K_d [N·m·s/rad].
    pub k_d: VecN,
}

impl Pid {
    pub fn new(kinematic: KinematicStage, k_p: VecN, k_i: VecN, k_d: VecN) -> Self {
        Pid {
            kinematic,
            k_p,
            k_i,
            k_d,
        }
    }
}

impl Controller for Pid {
    fn projection(&self) -> crate::Projection {
        self.kinematic.projection
    }

    fn needs(&self) -> crate::Needs {
        self.kinematic.needs()
    }

    fn orientation_goal(&self) -> Option<&crate::OrientationGoal> {
        self.kinematic.orientation.as_ref().map(|t| &t.goal)
    }

    fn set_initial_relative_orientation(&mut self, r_rel: &crate::math::Mat3) {
        self.kinematic.set_initial_relative_orientation(r_rel);
    }

    fn name(&self) -> &str {
        "pid"
    }

    fn joints(&self) -> usize {
        self.kinematic.joints()
    }

    fn state_names(&self) -> Vec<String> {
        let n = self.joints();
        let mut v: Vec<String> = (1..=n).map(|i| format!("e_q{i}")).collect();
        v.extend((1..=n).map(|i| format!("e_q_int{i}")));
        v
    }

    fn initial_states(&self, states: &mut [f64]) {
        states.fill(0.0);
    }

    fn signals(&self) -> Vec<Signal> {
        let mut s = stage_signals();
        s.push(Signal::new("e_q_int", true, "rad·s", "∫e_q dt").stateful());
        s
    }

    fn tick(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput) {
        let st = &mut self.kinematic;
        st.update(input);
        st.report_into(out);
        let n = st.joints();
        let (e_q, e_int) = input.states.split_at(n);
        for i in 0..n {
            out.u[i] = -self.k_p[i] * e_q[i] - self.k_d[i] * st.e_q_dot[i] - self.k_i[i] * e_int[i];
        }
        out.state_dot[..n].copy_from_slice(st.e_q_dot.as_slice());
        out.state_dot[n..].copy_from_slice(e_q);
        write_stage_signals(st, e_q, &mut out.signals);
        out.signals[3 * n..4 * n].copy_from_slice(e_int);
    }

    /// ∫e_q advances with e_q at the start of the step, then e_q (see the trait).
    fn advance(
        &mut self,
        _out: &ControlOutput,
        states: &mut [f64],
        dt: f64,
        q_dot_end: Option<&[f64]>,
    ) {
        let n = self.joints();
        let (e_q, e_int) = states.split_at_mut(n);
        for (ei, &e) in e_int.iter_mut().zip(e_q.iter()) {
            *ei += dt * e;
        }
        self.kinematic.advance_e_q(e_q, dt, q_dot_end);
    }

    /// D = K_d, u_rest = K_d q̇_ref − K_p e_q − K_i ∫e_q.
    fn velocity_feedback(&self, states: &[f64], _out: &ControlOutput, fb: &mut VelocityFeedback) {
        let n = self.joints();
        fb.kind = FeedbackKind::Diagonal;
        let q_dot_ref = &self.kinematic.q_dot_ref;
        for i in 0..n {
            fb.d[i] = self.k_d[i];
            fb.u_rest[i] =
                self.k_d[i] * q_dot_ref[i] - self.k_p[i] * states[i] - self.k_i[i] * states[n + i];
        }
    }
}
