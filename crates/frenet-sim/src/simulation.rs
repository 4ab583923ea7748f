//! A [`Simulation`] assembled from parts: a path, the controller's model, the plant, a
//! controller, the real loop's effects and an integrator. The TOML scenario is one builder of
//! it ([`crate::Scenario::simulation`]); [`SimulationBuilder`] is the other, in code.
//!
//! One step ([`Simulation::step`]) is the same code for `frenet run` (through
//! [`Simulation::run`]), `frenet bench` and anything else that drives the loop: evaluate the
//! controller as the step uses it (for sampled control: measure, tick, delay, saturate), then
//! advance.

use std::sync::Arc;

use frenet_control::Controller;
use frenet_path::Path;
use frenet_robot::Model;

use crate::closed_loop::{ClosedLoop, Plant};
use crate::effects::{DelayLine, Friction, Saturation, Sensors};
use crate::integrators::radau5::{Radau5, Radau5Failure};
use crate::integrators::rk4::Rk4;
use crate::scenario::{ControlMode, IntegratorKind, Limits};
use crate::termination::{Termination, TerminationKind};

/// How long, how often and when to stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSettings {
    /// Simulated duration [s].
    pub duration: f64,
    /// Sample period of the recorded time series [s] (a whole multiple of the step or control
    /// period).
    pub every: f64,
    pub limits: Limits,
}

impl Default for RunSettings {
    fn default() -> Self {
        RunSettings {
            duration: 30.0,
            every: 1e-3,
            limits: Limits::default(),
        }
    }
}

/// An error in the parts given to [`SimulationBuilder::build`]: which part and why.
#[derive(Debug, thiserror::Error)]
#[error("{part}: {message}")]
pub struct BuildError {
    pub part: String,
    pub message: String,
}

fn err(part: &str, message: String) -> BuildError {
    BuildError {
        part: part.into(),
        message,
    }
}

/// Builds a [`Simulation`] in code. Required: the nominal model (its tip is the guidance point),
/// the path and the controller; everything else has the paper's defaults (the plant is the
/// nominal model without effects, q̇(0) = 0, continuous control with the semi-implicit step at
/// 1 ms, 30 s, samples every 1 ms).
pub struct SimulationBuilder {
    model: Model,
    path: Arc<Path>,
    controller: Box<dyn Controller>,
    plant: Option<Model>,
    friction: Option<Friction>,
    saturation: Option<Saturation>,
    q0: Option<Vec<f64>>,
    q_dot0: Option<Vec<f64>>,
    control: ControlMode,
    integrator: IntegratorKind,
    sensors: Option<Sensors>,
    delay_periods: usize,
    settings: RunSettings,
}

impl SimulationBuilder {
    pub fn new(model: Model, path: Arc<Path>, controller: Box<dyn Controller>) -> Self {
        SimulationBuilder {
            model,
            path,
            controller,
            plant: None,
            friction: None,
            saturation: None,
            q0: None,
            q_dot0: None,
            control: ControlMode::Continuous,
            integrator: IntegratorKind::SemiImplicit { step: 1e-3 },
            sensors: None,
            delay_periods: 0,
            settings: RunSettings::default(),
        }
    }

    /// The initial configuration q(0) [rad] (required).
    pub fn q0(mut self, q0: &[f64]) -> Self {
        self.q0 = Some(q0.to_vec());
        self
    }

    /// q̇(0) [rad/s] (default 0).
    pub fn q_dot0(mut self, q_dot0: &[f64]) -> Self {
        self.q_dot0 = Some(q_dot0.to_vec());
        self
    }

    /// A plant model other than the nominal one (same joints).
    pub fn plant_model(mut self, plant: Model) -> Self {
        self.plant = Some(plant);
        self
    }

    pub fn friction(mut self, friction: Friction) -> Self {
        self.friction = Some(friction);
        self
    }

    pub fn saturation(mut self, saturation: Saturation) -> Self {
        self.saturation = Some(saturation);
        self
    }

    /// Continuous-time control integrated by `integrator`.
    pub fn continuous(mut self, integrator: IntegratorKind) -> Self {
        self.control = ControlMode::Continuous;
        self.integrator = integrator;
        self
    }

    /// Sampled control at `rate` [Hz] with zero-order hold; the plant integrated by `substeps`
    /// RK4 steps per period.
    pub fn sampled(mut self, rate: f64, substeps: u32) -> Self {
        self.control = ControlMode::Sampled { rate, substeps };
        self.integrator = IntegratorKind::Rk4 {
            step: 1.0 / (rate * f64::from(substeps.max(1))),
        };
        self
    }

    /// Sensor models (sampled control only).
    pub fn sensors(mut self, sensors: Sensors) -> Self {
        self.sensors = Some(sensors);
        self
    }

    /// A command delay of k control periods (sampled control only).
    pub fn delay_periods(mut self, k: usize) -> Self {
        self.delay_periods = k;
        self
    }

    pub fn settings(mut self, settings: RunSettings) -> Self {
        self.settings = settings;
        self
    }

    /// Checks the parts against each other and assembles the simulation.
    pub fn build(self) -> Result<Simulation, BuildError> {
        let n = self.model.nq();
        if self.controller.joints() != n {
            return Err(err(
                "controller",
                format!(
                    "controls {} joints, the model has {n}",
                    self.controller.joints()
                ),
            ));
        }
        let q0 = self
            .q0
            .ok_or_else(|| err("q0", "missing: the initial configuration".into()))?;
        let q_dot0 = self.q_dot0.unwrap_or_else(|| vec![0.0; n]);
        for (name, v) in [("q0", &q0), ("q_dot0", &q_dot0)] {
            if v.len() != n {
                return Err(err(
                    name,
                    format!("expected {n} values (one per joint), found {}", v.len()),
                ));
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(err(
                    name,
                    format!("joint {}: expected a finite number, found {}", i + 1, v[i]),
                ));
            }
        }
        let sampled = matches!(self.control, ControlMode::Sampled { .. });
        if !sampled && (self.sensors.is_some() || self.delay_periods > 0) {
            return Err(err(
                "sensors",
                "sensor models and a command delay need sampled control".into(),
            ));
        }
        let s = self.settings;
        crate::checks::builder_parts(
            n,
            s.duration,
            s.every,
            &s.limits,
            self.control,
            self.integrator,
            self.delay_periods,
            self.friction.as_ref(),
            self.saturation.as_ref(),
            self.sensors.as_ref(),
        )
        .map_err(|(part, m)| err(&part, m))?;
        let nominal = self.plant.is_none();
        let plant_model = match self.plant {
            Some(p) if p.nq() != n => {
                return Err(err(
                    "plant",
                    format!("the plant has {} joints, the model has {n}", p.nq()),
                ));
            }
            Some(p) => p,
            None => self.model.clone(),
        };
        let mut cl = ClosedLoop::new(
            self.model,
            Plant {
                model: plant_model,
                friction: self.friction,
                saturation: self.saturation,
                nominal,
            },
            self.path,
            self.controller,
        );
        let x0 = cl.initial_state(&q0, &q_dot0, s.duration);
        let dim = cl.layout.dim();
        let engine = match (self.control, self.integrator) {
            (ControlMode::Sampled { rate, substeps }, _) => Engine::Sampled {
                rk4: Rk4::new(2 * n),
                plant_x: vec![0.0; 2 * n],
                period: 1.0 / rate,
                substeps: substeps.max(1),
                sensors0: self.sensors.clone(),
                sensors: self.sensors,
                delay: DelayLine::new(self.delay_periods, n),
                x_meas: vec![0.0; dim],
                q_dot_meas: vec![0.0; n],
                delayed: vec![0.0; n],
            },
            (ControlMode::Continuous, IntegratorKind::SemiImplicit { step }) => {
                Engine::SemiImplicit { h: step }
            }
            (ControlMode::Continuous, IntegratorKind::Rk4 { step }) => Engine::Rk4 {
                rk4: Rk4::new(dim),
                h: step,
            },
            (ControlMode::Continuous, IntegratorKind::Radau5 { rtol, atol }) => Engine::Radau5 {
                radau: Box::new(Radau5::new(dim, rtol, atol)),
            },
        };
        Ok(Simulation {
            cl,
            control: self.control,
            integrator: self.integrator,
            settings: s,
            x: x0.clone(),
            x0,
            t: 0.0,
            k: 0,
            engine,
        })
    }
}

/// The per-integrator state of a simulation (built once; the size difference of the variants
/// does not matter).
#[derive(Debug)]
#[allow(clippy::large_enum_variant)]
pub(crate) enum Engine {
    SemiImplicit {
        h: f64,
    },
    Rk4 {
        rk4: Rk4,
        h: f64,
    },
    Radau5 {
        radau: Box<Radau5>,
    },
    Sampled {
        rk4: Rk4,
        plant_x: Vec<f64>,
        period: f64,
        substeps: u32,
        /// The sensors as built, for a restart.
        sensors0: Option<Sensors>,
        sensors: Option<Sensors>,
        delay: DelayLine,
        /// What the controller sees: the state with q (and q̇) as measured.
        x_meas: Vec<f64>,
        q_dot_meas: Vec<f64>,
        delayed: Vec<f64>,
    },
}

/// A closed loop with its integrator, at a time t and state x.
#[derive(Debug)]
pub struct Simulation {
    pub(crate) cl: ClosedLoop,
    pub(crate) control: ControlMode,
    pub(crate) integrator: IntegratorKind,
    pub(crate) settings: RunSettings,
    pub(crate) x0: Vec<f64>,
    pub(crate) x: Vec<f64>,
    pub(crate) t: f64,
    /// Fixed steps or control periods taken since the start.
    pub(crate) k: u64,
    pub(crate) engine: Engine,
}

impl Simulation {
    /// The closed loop (model, plant, controller and the last evaluation's outputs).
    pub fn closed_loop(&self) -> &ClosedLoop {
        &self.cl
    }

    /// The closed loop, to evaluate the controller at states of one's own (a log replay).
    pub fn closed_loop_mut(&mut self) -> &mut ClosedLoop {
        &mut self.cl
    }

    /// The current time [s].
    pub fn t(&self) -> f64 {
        self.t
    }

    /// The current state x = (q, q̇, c, s) (layout in [`ClosedLoop::layout`]).
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    pub fn settings(&self) -> &RunSettings {
        &self.settings
    }

    pub fn control_mode(&self) -> ControlMode {
        self.control
    }

    pub fn integrator(&self) -> IntegratorKind {
        self.integrator
    }

    /// The fixed step or control period [s]; None for radau5 (adaptive).
    pub fn period(&self) -> Option<f64> {
        match &self.engine {
            Engine::SemiImplicit { h } | Engine::Rk4 { h, .. } => Some(*h),
            Engine::Sampled { period, .. } => Some(*period),
            Engine::Radau5 { .. } => None,
        }
    }

    /// Back to t = 0, x(0), with fresh sensors and delay line.
    pub fn restart(&mut self) {
        self.x.copy_from_slice(&self.x0);
        self.t = 0.0;
        self.k = 0;
        self.cl.projection_failure = None;
        match &mut self.engine {
            Engine::Radau5 { radau } => {
                radau.h = Radau5::H_INITIAL;
                radau.stats = Default::default();
            }
            Engine::Sampled {
                sensors0,
                sensors,
                delay,
                ..
            } => {
                sensors.clone_from(sensors0);
                *delay = DelayLine::new(delay.k, self.cl.layout.n);
            }
            _ => {}
        }
    }

    /// Evaluates the controller at (t, x) exactly as the next step uses it: continuous control
    /// ticks on the state; sampled control measures (sensors), ticks, passes u through the delay
    /// line; then the actuators saturate. Fills `closed_loop().out` and `u_applied`.
    /// Allocation-free.
    pub fn evaluate(&mut self) {
        let t = self.t;
        let cl = &mut self.cl;
        match &mut self.engine {
            Engine::Sampled {
                period,
                sensors,
                delay,
                x_meas,
                q_dot_meas,
                delayed,
                ..
            } => {
                let l = cl.layout;
                let n = l.n;
                x_meas.copy_from_slice(&self.x);
                match sensors.as_mut() {
                    Some(sn) => {
                        let (q, rest) = x_meas.split_at_mut(n);
                        sn.measure(&self.x[l.q()], &self.x[l.q_dot()], *period, q, q_dot_meas);
                        rest[..n].copy_from_slice(q_dot_meas);
                    }
                    None => q_dot_meas.copy_from_slice(&self.x[l.q_dot()]),
                }
                cl.control_with(t, x_meas, q_dot_meas);
                delay.push(cl.out.u.as_slice(), delayed);
                cl.u_applied.as_mut_slice().copy_from_slice(delayed);
                cl.saturate_applied();
            }
            _ => {
                cl.control(t, &self.x);
                cl.apply_actuators();
            }
        }
    }

    /// Advances (t, x) by one step from the last [`Simulation::evaluate`]: a fixed step, one
    /// control period, or one adaptive radau5 step (not past the duration). A step that fails
    /// ends the run with the returned termination. Allocation-free.
    pub fn advance(&mut self) -> Result<(), Termination> {
        let t = self.t;
        let cl = &mut self.cl;
        match &mut self.engine {
            Engine::SemiImplicit { h } => {
                if !cl.semi_implicit_step(t, &mut self.x, *h) {
                    return Err(Termination {
                        kind: TerminationKind::InvalidMassMatrix,
                        time: t,
                        detail: "the semi-implicit step's matrix M + h·D could not be factored"
                            .into(),
                    });
                }
                self.k += 1;
                self.t = self.k as f64 * *h;
            }
            Engine::Rk4 { rk4, h } => {
                rk4.step(cl, t, &mut self.x, *h);
                self.k += 1;
                self.t = self.k as f64 * *h;
            }
            Engine::Radau5 { radau } => {
                let mut tt = t;
                match radau.step_adaptive(cl, &mut tt, &mut self.x, self.settings.duration) {
                    Ok(()) => self.t = tt,
                    Err(Radau5Failure::StepSizeUnderflow { t, h }) => {
                        return Err(Termination {
                            kind: TerminationKind::StepSizeUnderflow,
                            time: t,
                            detail: format!("radau5 step size fell to {h:e} s"),
                        });
                    }
                    Err(Radau5Failure::NonFinite { t }) => {
                        return Err(Termination {
                            kind: TerminationKind::NonFinite,
                            time: t,
                            detail: "the state derivative became non-finite".into(),
                        });
                    }
                }
            }
            Engine::Sampled {
                rk4,
                plant_x,
                period,
                substeps,
                ..
            } => {
                let l = cl.layout;
                let n = l.n;
                plant_x[..n].copy_from_slice(&self.x[l.q()]);
                plant_x[n..].copy_from_slice(&self.x[l.q_dot()]);
                let h = *period / f64::from(*substeps);
                for j in 0..*substeps {
                    rk4.step(&mut cl.plant(), t + f64::from(j) * h, plant_x, h);
                }
                self.x[l.q()].copy_from_slice(&plant_x[..n]);
                self.x[l.q_dot()].copy_from_slice(&plant_x[n..]);
                // The controller's own states, updated by the controller at its rate.
                cl.advance_controller(&mut self.x, *period);
                self.k += 1;
                self.t = self.k as f64 * *period;
            }
        }
        Ok(())
    }

    /// [`Simulation::evaluate`] then [`Simulation::advance`].
    pub fn step(&mut self) -> Result<(), Termination> {
        self.evaluate();
        self.advance()
    }
}
