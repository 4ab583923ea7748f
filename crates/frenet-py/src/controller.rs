//! `frenet.Controller`: the scenario's law as a sampled controller, one `tick(t, q, q̇) → u`
//! per control period, for driving another simulator or a real arm's loop. It is the
//! simulator's own sampled loop (frenet_sim::ClosedLoop: `control_with` at the period's start,
//! then the law's discrete state update and s += T·φ·ṡ_d), without the plant.

use numpy::PyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use frenet_sim::scenario::{ControlMode, IntegratorKind};
use frenet_sim::{ClosedLoop, Plant};

use crate::arrays::{In, produce, states};
use crate::guard::guard;
use crate::scenario::Scenario;

/// The loop without its plant, and x = (q, q̇, states, s) for the next tick.
struct Inner {
    cl: ClosedLoop,
    x: Vec<f64>,
    x0: Vec<f64>,
}

/// The scenario's controller, stateful (the law's states and the path parameter s).
#[pyclass(module = "frenet")]
pub struct Controller {
    // A law is Send but not Sync, PyO3 wants both: the Mutex makes it Sync. Methods take
    // `&mut self` (PyO3's borrow flag) and reach it with `get_mut`, so it is never locked.
    inner: std::sync::Mutex<Inner>,
    period: f64,
}

impl Controller {
    fn inner(&mut self) -> &mut Inner {
        // Poisoned only by a panic inside a tick, which guard() already reported.
        self.inner.get_mut().unwrap_or_else(|p| p.into_inner())
    }
}

#[pymethods]
impl Controller {
    /// The law of `scenario` (kinematic stage + `[controller.dynamic]`), starting from its q0.
    /// `period` [s] is the control period each `tick` advances by: by default 1/control_rate
    /// of a sampled scenario, or the fixed step of a continuous one (radau5 needs it given).
    #[new]
    #[pyo3(signature = (scenario, period=None))]
    fn new(scenario: &Scenario, period: Option<f64>) -> PyResult<Controller> {
        guard(|| {
            let sc = &scenario.inner;
            let period = match (period, sc.control(), sc.integrator()) {
                (Some(p), _, _) => p,
                (None, ControlMode::Sampled { rate, .. }, _) => 1.0 / rate,
                (
                    None,
                    ControlMode::Continuous,
                    IntegratorKind::SemiImplicit { step } | IntegratorKind::Rk4 { step },
                ) => step,
                (None, ControlMode::Continuous, IntegratorKind::Radau5 { .. }) => {
                    return Err(PyValueError::new_err(
                        "period: the scenario's integrator is radau5 (adaptive, no fixed period); \
                         give period= [s]",
                    ));
                }
            };
            if !(period.is_finite() && period > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "period: expected a positive number of seconds, found {period}"
                )));
            }
            let model = sc.model().clone();
            let plant = Plant {
                model: model.clone(),
                friction: None,
                saturation: None,
                nominal: true,
            };
            let mut cl = ClosedLoop::new(model, plant, sc.built_path().clone(), sc.controller());
            // s(0) as the simulator finds it (under the orthogonal projection: the closest point
            // to p(q0), searched over what the profile covers in the scenario's duration).
            let x0 = cl.initial_state(sc.q0(), sc.q_dot0(), sc.duration());
            Ok(Controller {
                inner: std::sync::Mutex::new(Inner {
                    cl,
                    x: x0.clone(),
                    x0,
                }),
                period,
            })
        })
    }

    /// One control period: u = the law at (t, q, q̇) with its current states, then the states
    /// and s advance by `period`. q, q_dot: (n,) [rad, rad/s]; returns u (n,) [N·m], written
    /// into `out` if given.
    #[pyo3(signature = (t, q, q_dot, out=None))]
    fn tick<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        q: In<'py>,
        q_dot: In<'py>,
        out: Option<Bound<'py, PyArrayDyn<f64>>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            if !t.is_finite() {
                return Err(PyValueError::new_err(format!(
                    "t: expected a finite time, found {t}"
                )));
            }
            let period = self.period;
            let Inner { cl, x, .. } = self.inner();
            let l = cl.layout;
            let n = l.n;
            let q = states(&q, "q", n)?;
            let q_dot = states(&q_dot, "q_dot", n)?;
            for (s, name) in [(&q, "q"), (&q_dot, "q_dot")] {
                if s.rows.is_some() {
                    return Err(PyValueError::new_err(format!(
                        "{name}: expected shape ({n},): one state per tick"
                    )));
                }
            }
            x[l.q()].copy_from_slice(&q.data);
            x[l.q_dot()].copy_from_slice(&q_dot.data);
            cl.control_with(t, x, &q_dot.data);
            let u = produce(py, None, &[n], out, |_, o| {
                o.copy_from_slice(cl.out.u.as_slice())
            })?;
            cl.advance_controller(x, period);
            Ok(u)
        })
    }

    /// Back to the initial states and s (the scenario's start).
    fn reset(&mut self) {
        let Inner { cl, x, x0 } = self.inner();
        x.copy_from_slice(x0);
        cl.projection_failure = None;
    }

    /// The control period [s].
    #[getter]
    fn period(&self) -> f64 {
        self.period
    }

    /// Number of joints.
    #[getter]
    fn n(&mut self) -> usize {
        self.inner().cl.layout.n
    }

    /// The path parameter s for the next tick [m].
    #[getter]
    fn s(&mut self) -> f64 {
        let i = self.inner();
        i.x[i.cl.layout.s()]
    }

    /// The law's state names (e.g. e_q1…e_q7, K for lambda-tracking).
    #[getter]
    fn state_names(&mut self) -> Vec<String> {
        self.inner().cl.controller.state_names()
    }

    /// The law's states for the next tick.
    #[getter]
    fn states(&mut self) -> Vec<f64> {
        let i = self.inner();
        i.x[i.cl.layout.states()].to_vec()
    }

    /// e_d = (e_T, e_N, e_B) of the last tick [m], eq. (12).
    #[getter]
    fn e_d(&mut self) -> [f64; 3] {
        let e = &self.inner().cl.out.e_d;
        [e.x, e.y, e.z]
    }

    /// The tip position p of the last tick [m].
    #[getter]
    fn p(&mut self) -> [f64; 3] {
        let p = &self.inner().cl.p;
        [p.x, p.y, p.z]
    }

    /// Under the orthogonal projection, its first failure since the start (the simulator ends
    /// the run there; u is then the law's at the last good s), else None.
    #[getter]
    fn projection_failure(&mut self) -> Option<String> {
        self.inner().cl.projection_failure.map(|e| e.to_string())
    }

    /// Whether the last tick found the task Jacobian singular (u is then the law's fallback).
    #[getter]
    fn singular(&mut self) -> bool {
        self.inner().cl.out.status == frenet_control::Status::Singular
    }
}
