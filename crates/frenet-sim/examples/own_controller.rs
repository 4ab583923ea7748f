//! A controller written outside the library, plugged into the simulator: a joint-space PD law
//! on the kinematic stage of eq. (14) with a constant gravity feed-forward taken at q0 — a law
//! the library does not ship. It implements `frenet_control::Controller` (states, signals,
//! tick, the velocity feedback for the stiff step) and runs the paper's helix for 3 s.
//! `cargo run --release -p frenet-sim --example own_controller`

use frenet_control::{
    ControlInput, ControlOutput, Controller, FeedbackKind, KinematicController, KinematicStage,
    Signal, VelocityFeedback,
};
use frenet_sim::{Scenario, SimulationBuilder};
use nalgebra::{DVector, Vector3};

/// u = −k_d ė_q − k_p e_q + g(q0): PD on the stage's errors, gravity held at its initial value.
#[derive(Debug)]
struct PdWithHeldGravity {
    stage: KinematicStage,
    k_p: f64,
    k_d: f64,
    g0: DVector<f64>,
}

impl Controller for PdWithHeldGravity {
    fn name(&self) -> &str {
        "pd-held-gravity"
    }
    fn joints(&self) -> usize {
        self.stage.joints()
    }
    fn state_names(&self) -> Vec<String> {
        (1..=self.joints()).map(|i| format!("e_q{i}")).collect()
    }
    fn initial_states(&self, states: &mut [f64]) {
        states.fill(0.0);
    }
    fn signals(&self) -> Vec<Signal> {
        vec![Signal::new("e_q_dot", true, "rad/s", "ė_q = q̇ − q̇_ref")]
    }
    fn tick(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput) {
        self.stage.update(input);
        self.stage.report_into(out);
        for i in 0..self.joints() {
            out.u[i] = -self.k_d * self.stage.e_q_dot[i] - self.k_p * input.states[i] + self.g0[i];
        }
        out.state_dot.copy_from_slice(self.stage.e_q_dot.as_slice());
        out.signals.copy_from_slice(self.stage.e_q_dot.as_slice());
    }
    fn advance(
        &mut self,
        _: &ControlOutput,
        states: &mut [f64],
        dt: f64,
        q_dot_end: Option<&[f64]>,
    ) {
        self.stage.advance_e_q(states, dt, q_dot_end);
    }
    fn velocity_feedback(&self, states: &[f64], _: &ControlOutput, fb: &mut VelocityFeedback) {
        // u = u_rest − k_d q̇: the stiff term the semi-implicit step takes implicitly.
        fb.kind = FeedbackKind::Diagonal;
        for i in 0..self.joints() {
            fb.d[i] = self.k_d;
            fb.u_rest[i] = self.k_d * self.stage.q_dot_ref[i] - self.k_p * states[i] + self.g0[i];
        }
    }
}

fn main() -> anyhow::Result<()> {
    // The paper case's model, path and q0, from the built-in scenario.
    let paper = Scenario::paper();
    let model = paper.model().clone();
    let mut data = model.new_data();
    let g0 = frenet_robot::gravity(&model, &mut data, paper.q0()).clone();
    let stage = KinematicStage::new(
        KinematicController::paper(Vector3::repeat(50.0)),
        Vector3::zeros(),
        Vector3::zeros(),
        7,
    );
    let law = PdWithHeldGravity {
        stage,
        k_p: 100.0,
        k_d: 20.0,
        g0,
    };
    let mut sim = SimulationBuilder::new(model, paper.built_path().clone(), Box::new(law))
        .q0(paper.q0())
        .settings(frenet_sim::RunSettings {
            duration: 3.0,
            ..Default::default()
        })
        .build()?;
    let r = sim.run(true, &mut |_| {});
    println!("termination          {}", r.termination);
    println!(
        "peak ‖e_d‖           {:.4} mm",
        r.metrics.e_d_norm.peak * 1e3
    );
    println!(
        "max ‖e_d‖ after 1 s  {:.4} mm",
        r.metrics
            .e_d_norm
            .after(1.0)
            .unwrap()
            .max
            .unwrap_or(f64::NAN)
            * 1e3
    );
    println!("columns              {}", r.recorder.names().join(","));
    anyhow::ensure!(r.termination.is_completed(), "the run must complete");
    Ok(())
}
