//! `frenet.Controller`: the scenario's law as a sampled controller, one `tick(t, q, q̇) → u`
//! per control period, for driving another simulator or a real arm's loop. It is the
//! simulator's own sampled loop (frenet_sim::ClosedLoop: `control_with` at the period's start,
//! then the law's discrete state update and s += T·φ·ṡ_d), without the plant:
//! [`frenet_sim::DrivenController`], shared with `frenet live` and the C ABI.

use numpy::PyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use frenet_sim::DrivenController;

use crate::arrays::{In, produce, states};
use crate::guard::guard;
use crate::scenario::Scenario;

type Inner = DrivenController;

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
            let period = match period {
                Some(p) => p,
                None => frenet_sim::driven::scenario_period(sc).map_err(|m| {
                    PyValueError::new_err(m.replace("give the period [s]", "give period= [s]"))
                })?,
            };
            if !(period.is_finite() && period > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "period: expected a positive number of seconds, found {period}"
                )));
            }
            Ok(Controller {
                inner: std::sync::Mutex::new(DrivenController::from_scenario(sc)),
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
            let d = self.inner();
            let n = d.n();
            let q = states(&q, "q", n)?;
            let q_dot = states(&q_dot, "q_dot", n)?;
            for (s, name) in [(&q, "q"), (&q_dot, "q_dot")] {
                if s.rows.is_some() {
                    return Err(PyValueError::new_err(format!(
                        "{name}: expected shape ({n},): one state per tick"
                    )));
                }
            }
            let u_now = d.tick(t, &q.data, &q_dot.data).u.as_slice();
            let u = produce(py, None, &[n], out, |_, o| o.copy_from_slice(u_now))?;
            d.advance(period);
            Ok(u)
        })
    }

    /// Back to the initial states and s (the scenario's start).
    fn reset(&mut self) {
        self.inner().reset();
    }

    /// The control period [s].
    #[getter]
    fn period(&self) -> f64 {
        self.period
    }

    /// Number of joints.
    #[getter]
    fn n(&mut self) -> usize {
        self.inner().n()
    }

    /// The path parameter s for the next tick [m].
    #[getter]
    fn s(&mut self) -> f64 {
        self.inner().s()
    }

    /// The law's state names (e.g. e_q1…e_q7, K for lambda-tracking).
    #[getter]
    fn state_names(&mut self) -> Vec<String> {
        self.inner().closed_loop().controller.state_names()
    }

    /// The law's states for the next tick.
    #[getter]
    fn states(&mut self) -> Vec<f64> {
        self.inner().states().to_vec()
    }

    /// e_d = (e_T, e_N, e_B) of the last tick [m], eq. (12).
    #[getter]
    fn e_d(&mut self) -> [f64; 3] {
        let e = &self.inner().out().e_d;
        [e.x, e.y, e.z]
    }

    /// The tip position p of the last tick [m].
    #[getter]
    fn p(&mut self) -> [f64; 3] {
        let p = &self.inner().closed_loop().p;
        [p.x, p.y, p.z]
    }

    /// Under the orthogonal projection, its first failure since the start (the simulator ends
    /// the run there; u is then the law's at the last good s), else None.
    #[getter]
    fn projection_failure(&mut self) -> Option<String> {
        self.inner().closed_loop().projection_failure.map(|e| e.to_string())
    }

    /// Whether the last tick found the task Jacobian singular (u is then the law's fallback).
    #[getter]
    fn singular(&mut self) -> bool {
        self.inner().out().status == frenet_control::Status::Singular
    }
}
