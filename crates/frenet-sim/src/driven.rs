//! A controller driven from outside, one tick per control period: the simulator's own sampled
//! loop (`ClosedLoop::control_with` at the period's start, then the law's discrete update and
//! s += T·φ·ṡ_d) without the plant. The one code path behind `frenet.Controller` (Python),
//! `frenet live` (frenet-rt) and the C ABI (frenet-capi).

use std::sync::Arc;

use frenet_control::{ControlOutput, Controller};
use frenet_path::Path;
use frenet_robot::Model;

use crate::closed_loop::{ClosedLoop, Plant};
use crate::scenario::{ControlMode, IntegratorKind, Scenario};

/// The loop without its plant, and x = (q, q̇, states, s) for the next tick.
#[derive(Debug)]
pub struct DrivenController {
    cl: ClosedLoop,
    x: Vec<f64>,
    x0: Vec<f64>,
}

/// The control period of a scenario: 1/control_rate when sampled, the fixed step of a
/// continuous one; an error naming the field for radau5 (adaptive, no period).
pub fn scenario_period(sc: &Scenario) -> Result<f64, String> {
    match (sc.control(), sc.integrator()) {
        (ControlMode::Sampled { rate, .. }, _) => Ok(1.0 / rate),
        (
            ControlMode::Continuous,
            IntegratorKind::SemiImplicit { step } | IntegratorKind::Rk4 { step },
        ) => Ok(step),
        (ControlMode::Continuous, IntegratorKind::Radau5 { .. }) => Err(
            "period: the scenario's integrator is radau5 (adaptive, no fixed period); give the \
             period [s]"
                .into(),
        ),
    }
}

impl DrivenController {
    /// The law of `scenario` (kinematic stage + `[controller.dynamic]`), starting from its q0.
    pub fn from_scenario(sc: &Scenario) -> DrivenController {
        DrivenController::new(
            sc.model().clone(),
            sc.built_path().clone(),
            sc.controller(),
            sc.q0(),
            sc.q_dot0(),
            sc.duration(),
        )
    }

    /// Any law on the nominal `model` along `path`, from (q0, q̇0); `horizon` [s] bounds the
    /// search for s(0) under the orthogonal projection (as the simulator does).
    pub fn new(
        model: Model,
        path: Arc<Path>,
        controller: Box<dyn Controller>,
        q0: &[f64],
        q_dot0: &[f64],
        horizon: f64,
    ) -> DrivenController {
        let plant = Plant {
            model: model.clone(),
            friction: None,
            saturation: None,
            nominal: true,
        };
        let mut cl = ClosedLoop::new(model, plant, path, controller);
        // s(0) as the simulator finds it (under the orthogonal projection: the closest point to
        // p(q0), searched over what the profile covers in `horizon`).
        let x0 = cl.initial_state(q0, q_dot0, horizon);
        DrivenController {
            cl,
            x: x0.clone(),
            x0,
        }
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.cl.layout.n
    }

    /// The law at (t, q, q̇) with its current states: fills and returns the output (u, e_d,
    /// signals, status). q and q̇ must have n values. Allocation-free.
    pub fn tick(&mut self, t: f64, q: &[f64], q_dot: &[f64]) -> &ControlOutput {
        let l = self.cl.layout;
        self.x[l.q()].copy_from_slice(q);
        self.x[l.q_dot()].copy_from_slice(q_dot);
        self.cl.control_with(t, &self.x, q_dot);
        &self.cl.out
    }

    /// The discrete update after the last tick over the measured step `dt` [s]: the law's
    /// states and s. Allocation-free.
    pub fn advance(&mut self, dt: f64) {
        self.cl.advance_controller(&mut self.x, dt);
    }

    /// Back to the initial states and s.
    pub fn reset(&mut self) {
        self.x.copy_from_slice(&self.x0);
        self.cl.projection_failure = None;
    }

    /// The last tick's output.
    pub fn out(&self) -> &ControlOutput {
        &self.cl.out
    }

    /// The path parameter s for the next tick [m].
    pub fn s(&self) -> f64 {
        self.x[self.cl.layout.s()]
    }

    /// The law's states for the next tick.
    pub fn states(&self) -> &[f64] {
        &self.x[self.cl.layout.states()]
    }

    pub fn closed_loop(&self) -> &ClosedLoop {
        &self.cl
    }

    /// The loop (its nominal model and data, e.g. for gravity compensation in a stop).
    pub fn closed_loop_mut(&mut self) -> &mut ClosedLoop {
        &mut self.cl
    }
}
