//! The paper's controller (Fig. 3): the kinematic stage of eq. (14) feeding adaptive
//! λ-tracking (eqs. 16–18), as a [`Controller`].

use crate::controller::{
    ControlInput, ControlOutput, Controller, FeedbackKind, Signal, VelocityFeedback,
};
use crate::lambda_tracking::LambdaTracking;
use crate::math::VecN;
use crate::stage::KinematicStage;

/// The cascaded controller of the paper. States: e_q = ∫ė_q dt (n), then K.
#[derive(Clone, Debug)]
pub struct Cascade {
    /// The kinematic stage, eq. (14).
    pub kinematic: KinematicStage,
    /// The dynamic stage, eqs. (17)–(18).
    pub dynamic: LambdaTracking,
    /// K(0) > 0.
    pub k0: f64,
    /// E = K_d ė_q + K_p e_q of the last tick, eq. (17).
    pub e: VecN,
    /// ‖E‖ of the last tick.
    pub e_norm: f64,
    /// K̇ of the last tick, eq. (18).
    pub k_dot: f64,
    /// Torque limits |u_i| ≤ u_max,i for the anti-windup (docs/constraints.md), off by default.
    pub anti_windup: Option<VecN>,
    /// Joints whose e_q integration the anti-windup held at the last tick.
    held: Vec<bool>,
    e_q_prev: Vec<f64>,
}

impl Cascade {
    pub fn new(kinematic: KinematicStage, dynamic: LambdaTracking, k0: f64) -> Self {
        let n = kinematic.joints();
        Cascade {
            kinematic,
            dynamic,
            k0,
            e: VecN::zeros(n),
            e_norm: 0.0,
            k_dot: 0.0,
            anti_windup: None,
            held: vec![false; n],
            e_q_prev: vec![0.0; n],
        }
    }

    /// With the anti-windup of e_q and K against the torque limits u_max [N·m] (eq. 31): while
    /// |u_i| ≥ u_max,i, e_q,i is not integrated in the direction that grows |u_i|, and K does
    /// not grow while any joint is saturated.
    pub fn with_anti_windup(mut self, u_max: VecN) -> Self {
        self.anti_windup = Some(u_max);
        self
    }

    /// [`Controller::tick`] for `n` = [`Cascade::joints`] joints (inlined with n a constant
    /// where the caller knows it).
    #[inline(always)]
    fn tick_with(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput, n: usize) {
        let st = &mut self.kinematic;
        st.update_q_dot_ref(input);
        st.report_into(out);
        let states = &input.states[..n + 1];
        let (e_q, k) = (&states[..n], states[n]);
        // The signals q̇_ref | ė_q | e_q | ‖E‖ | K, and ė_q (eq. 16) written in the one loop that
        // computes it, to the stage, ė_q's derivative slot and the signals (no copies after).
        let (sig_q_dot_ref, rest) = out.signals[..3 * n + 2].split_at_mut(n);
        let (sig_e_q_dot, rest) = rest.split_at_mut(n);
        let (sig_e_q, sig_rest) = rest.split_at_mut(n);
        let state_dot = &mut out.state_dot[..n + 1];
        let e_q_dot = st.e_q_dot.as_mut_slice();
        let q_dot_ref = st.q_dot_ref.as_slice();
        e_q_dot_into(
            input.q_dot,
            q_dot_ref,
            e_q_dot,
            &mut state_dot[..n],
            sig_e_q_dot,
            sig_q_dot_ref,
        );
        sig_e_q.copy_from_slice(e_q);
        let (e_norm, k_dot) =
            self.dynamic
                .eval_into(st.e_q_dot.as_slice(), e_q, k, &mut self.e, &mut out.u);
        self.e_norm = e_norm;
        self.k_dot = k_dot;
        state_dot[n] = k_dot;
        (sig_rest[0], sig_rest[1]) = (e_norm, k);
        if let Some(u_max) = &self.anti_windup {
            // u = −K(K_d ė_q + K_p e_q): integrating ė_q,i grows |u_i| when ė_q,i·u_i < 0.
            let mut any = false;
            for i in 0..n {
                let (u, de) = (out.u[i], st.e_q_dot[i]);
                let saturated = u.abs() >= u_max[i];
                any |= saturated;
                self.held[i] = saturated && de * u < 0.0;
                if self.held[i] {
                    out.state_dot[i] = 0.0;
                }
            }
            if any && k_dot > 0.0 {
                self.k_dot = 0.0;
                out.state_dot[n] = 0.0;
            }
        }
    }
}

impl Controller for Cascade {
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
        "lambda-tracking"
    }

    fn joints(&self) -> usize {
        self.kinematic.joints()
    }

    fn state_names(&self) -> Vec<String> {
        let n = self.joints();
        let mut v: Vec<String> = (1..=n).map(|i| format!("e_q{i}")).collect();
        v.push("K".into());
        v
    }

    fn initial_states(&self, states: &mut [f64]) {
        let n = self.joints();
        states[..n].fill(0.0);
        states[n] = self.k0;
    }

    fn signals(&self) -> Vec<Signal> {
        let n = self.joints();
        let band = (0..n)
            .map(|i| self.dynamic.velocity_error_bound(i))
            .collect();
        vec![
            Signal::new("q_dot_ref", true, "rad/s", "q̇_ref, eq. (14)"),
            Signal::new("e_q_dot", true, "rad/s", "ė_q = q̇ − q̇_ref, eq. (16)").with_bound(band),
            Signal::new("e_q", true, "rad", "e_q = ∫ė_q dt").stateful(),
            Signal::new("E_norm", false, "1", "‖E‖, E = K_d ė_q + K_p e_q, eq. (17)")
                .with_bound(vec![self.dynamic.lambda])
                .stateful(),
            Signal::new("K", false, "1", "the adaptive gain K, eq. (18)").stateful(),
        ]
    }

    /// Inlined into the caller: the simulator calls it statically ([`Controller`] is `Any`),
    /// and inlined the input struct and the call's frame and argument set-up vanish.
    #[inline(always)]
    fn tick(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput) {
        // The paper's arm with n known at compile time: the short loops unroll and the copies
        // need no call; the same code, so the same results, for any n.
        match self.joints() {
            7 => self.tick_with(input, out, 7),
            n => self.tick_with(input, out, n),
        }
    }

    /// e_q advances with the end-of-step velocity when it is known (see the trait), K by
    /// explicit Euler. Inlined: the simulator's step calls it statically for the paper's law.
    #[inline(always)]
    fn advance(
        &mut self,
        out: &ControlOutput,
        states: &mut [f64],
        dt: f64,
        q_dot_end: Option<&[f64]>,
    ) {
        let n = self.joints();
        if self.anti_windup.is_none() {
            self.kinematic.advance_e_q(&mut states[..n], dt, q_dot_end);
        } else {
            self.e_q_prev.copy_from_slice(&states[..n]);
            self.kinematic.advance_e_q(&mut states[..n], dt, q_dot_end);
            // The held joints keep their e_q (the tick's rule, see `with_anti_windup`).
            let held = self.e_q_prev.iter().zip(&self.held);
            for (e, (&prev, &held)) in states[..n].iter_mut().zip(held) {
                if held {
                    *e = prev;
                }
            }
        }
        states[n] += dt * out.state_dot[n];
    }

    /// u = −K(K_d(q̇ − q̇_ref) + K_p e_q): D = K·K_d, u_rest = K·K_d·q̇_ref − K·K_p·e_q.
    /// Inlined, as `advance`.
    #[inline(always)]
    fn velocity_feedback(&self, states: &[f64], _out: &ControlOutput, fb: &mut VelocityFeedback) {
        let n = self.joints();
        let (e_q, k) = (&states[..n], states[n]);
        let (kd, kp) = (
            &self.dynamic.k_d.as_slice()[..n],
            &self.dynamic.k_p.as_slice()[..n],
        );
        let q_dot_ref = &self.kinematic.q_dot_ref.as_slice()[..n];
        fb.kind = FeedbackKind::Diagonal;
        let (u_rest, d) = (
            &mut fb.u_rest.as_mut_slice()[..n],
            &mut fb.d.as_mut_slice()[..n],
        );
        let terms = kd.iter().zip(kp).zip(q_dot_ref).zip(e_q);
        for ((u_rest, d), (((&kd, &kp), &q_dot_ref), &e_q)) in u_rest.iter_mut().zip(d).zip(terms) {
            *d = k * kd;
            *u_rest = *d * q_dot_ref - k * kp * e_q;
        }
    }
}

/// ė_q = q̇ − q̇_ref (eq. 16) into each of `a`, `b`, `c`, and q̇_ref into `q_dot_ref_out`, n values
/// each. Distinct `&mut` slices, so that inlined the compiler knows they do not overlap and
/// vectorizes the loop without run-time overlap checks.
#[inline(always)]
fn e_q_dot_into(
    q_dot: &[f64],
    q_dot_ref: &[f64],
    a: &mut [f64],
    b: &mut [f64],
    c: &mut [f64],
    q_dot_ref_out: &mut [f64],
) {
    let n = q_dot_ref_out.len();
    let (q_dot, q_dot_ref) = (&q_dot[..n], &q_dot_ref[..n]);
    let (a, b, c) = (&mut a[..n], &mut b[..n], &mut c[..n]);
    for i in 0..n {
        let e = q_dot[i] - q_dot_ref[i];
        (a[i], b[i], c[i]) = (e, e, e);
        q_dot_ref_out[i] = q_dot_ref[i];
    }
}
