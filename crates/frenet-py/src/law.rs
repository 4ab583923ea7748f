//! A joint-torque law written in Python, plugged into the simulator in place of the scenario's
//! `[controller.dynamic]`: `frenet.run(scenario, law=f)`. The scenario's kinematic stage (eq. 14
//! with its options) runs in Rust and hands the law q̇_ref and ė_q (eq. 16); the Python callable
//! returns u, or (u, d) with d = −∂u/∂q̇ (diagonal) for the semi-implicit step to take the
//! velocity feedback implicitly. One `frenet.Tick` object is reused for every call; its arrays
//! are made when read. The law keeps its own states (it is called once per control period or
//! step, with `tick.dt` the time since its last call).

use std::sync::{Arc, Mutex};

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use frenet_control::{
    ControlInput, ControlOutput, Controller, FeedbackKind, KinematicStage, Needs, Signal,
    VelocityFeedback,
};

/// What one call of a Python law sees (read-only for the law; frenet refills it every tick).
#[pyclass(module = "frenet")]
pub struct Tick {
    t: f64,
    dt: f64,
    s: f64,
    s_dot_d: f64,
    q: Vec<f64>,
    q_dot: Vec<f64>,
    q_dot_ref: Vec<f64>,
    e_q_dot: Vec<f64>,
    e_d: [f64; 3],
    p: [f64; 3],
    /// J_v, row-major 3×n.
    j_v: Vec<f64>,
    sigma_min: f64,
    /// M(q), row-major n×n, when asked for.
    m: Option<Vec<f64>>,
    nle: Option<Vec<f64>>,
    g: Option<Vec<f64>>,
}

fn vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

fn matrix<'py>(py: Python<'py>, v: &[f64], rows: usize) -> Bound<'py, PyArray2<f64>> {
    let cols = v.len() / rows;
    Array2::from_shape_vec((rows, cols), v.to_vec())
        .expect("the buffer holds rows × cols numbers")
        .into_pyarray(py)
}

#[pymethods]
impl Tick {
    /// Time [s].
    #[getter]
    fn t(&self) -> f64 {
        self.t
    }
    /// Time since the law's previous call [s] (0 at the first).
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }
    /// The path parameter s [m].
    #[getter]
    fn s(&self) -> f64 {
        self.s
    }
    /// ṡ_d(t) of the speed profile [m/s].
    #[getter]
    fn s_dot_d(&self) -> f64 {
        self.s_dot_d
    }
    /// q [rad] as the controller sees it.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.q)
    }
    /// q̇ [rad/s] as the controller sees it.
    #[getter]
    fn q_dot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.q_dot)
    }
    /// q̇_ref of the kinematic law, eq. (14) [rad/s].
    #[getter]
    fn q_dot_ref<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.q_dot_ref)
    }
    /// ė_q = q̇ − q̇_ref, eq. (16) [rad/s].
    #[getter]
    fn e_q_dot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.e_q_dot)
    }
    /// e_d in the Serret–Frenet frame [m].
    #[getter]
    fn e_d<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.e_d)
    }
    /// The guidance point p = k(q) [m], eq. (5).
    #[getter]
    fn p<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.p)
    }
    /// J_v(q), 3×n, eq. (7).
    #[getter]
    #[allow(non_snake_case)]
    fn J_v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.j_v, 3)
    }
    /// σ_min of L, the matrix eq. (14) inverts [m/rad].
    #[getter]
    fn sigma_min(&self) -> f64 {
        self.sigma_min
    }
    /// M(q) (n×n) of the nominal model, when `needs` asked for "mass_matrix"; else None.
    #[getter]
    fn mass_matrix<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        let n = self.q.len();
        self.m.as_ref().map(|m| matrix(py, m, n))
    }
    /// n(q, q̇) = C q̇ + g [N·m], when `needs` asked for "bias"; else None.
    #[getter]
    fn bias<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.nle.as_ref().map(|v| vector(py, v))
    }
    /// g(q) [N·m], when `needs` asked for "gravity"; else None.
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.g.as_ref().map(|v| vector(py, v))
    }
}

/// The first exception a law raised (or a wrong return value), re-raised after the run.
pub type LawError = Arc<Mutex<Option<PyErr>>>;

/// The Python law as a [`Controller`].
pub struct PythonLaw {
    stage: KinematicStage,
    callback: Py<PyAny>,
    tick: Py<Tick>,
    needs: Needs,
    error: LawError,
    /// −∂u/∂q̇ returned by the last call, if it returned one.
    d: Option<Vec<f64>>,
    q_dot: Vec<f64>,
    last_t: Option<f64>,
    /// Calls so far.
    pub calls: Arc<std::sync::atomic::AtomicU64>,
}

impl std::fmt::Debug for PythonLaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PythonLaw").finish_non_exhaustive()
    }
}

/// `needs=("gravity", …)` as [`Needs`].
pub fn parse_needs(names: &[String]) -> PyResult<Needs> {
    let mut needs = Needs::default();
    for name in names {
        match name.as_str() {
            "mass_matrix" => needs.mass_matrix = true,
            "bias" => needs.bias = true,
            "gravity" => needs.gravity = true,
            other => {
                return Err(PyValueError::new_err(format!(
                    "needs: expected \"mass_matrix\", \"bias\" or \"gravity\", found {other:?}"
                )));
            }
        }
    }
    Ok(needs)
}

impl PythonLaw {
    pub fn new(
        py: Python<'_>,
        stage: KinematicStage,
        callback: Py<PyAny>,
        needs: Needs,
        error: LawError,
    ) -> PyResult<PythonLaw> {
        let n = stage.joints();
        let tick = Py::new(
            py,
            Tick {
                t: 0.0,
                dt: 0.0,
                s: 0.0,
                s_dot_d: 0.0,
                q: vec![0.0; n],
                q_dot: vec![0.0; n],
                q_dot_ref: vec![0.0; n],
                e_q_dot: vec![0.0; n],
                e_d: [0.0; 3],
                p: [0.0; 3],
                j_v: vec![0.0; 3 * n],
                sigma_min: 0.0,
                m: needs.mass_matrix.then(|| vec![0.0; n * n]),
                nle: needs.bias.then(|| vec![0.0; n]),
                g: needs.gravity.then(|| vec![0.0; n]),
            },
        )?;
        Ok(PythonLaw {
            stage,
            callback,
            tick,
            needs,
            error,
            d: None,
            q_dot: vec![0.0; n],
            last_t: None,
            calls: Arc::default(),
        })
    }

    /// Fills the Tick, calls the law and reads u (and d) into `out`.
    fn call(&mut self, py: Python<'_>, input: &ControlInput<'_>, out: &mut ControlOutput) -> PyResult<()> {
        let n = self.stage.joints();
        {
            let mut tk = self.tick.borrow_mut(py);
            tk.dt = self.last_t.map_or(0.0, |t0| input.t - t0);
            tk.t = input.t;
            tk.s = input.s;
            tk.s_dot_d = input.s_dot_d;
            tk.q.copy_from_slice(input.q);
            tk.q_dot.copy_from_slice(input.q_dot);
            tk.q_dot_ref.copy_from_slice(self.stage.q_dot_ref.as_slice());
            tk.e_q_dot.copy_from_slice(self.stage.e_q_dot.as_slice());
            tk.e_d = self.stage.report.e_d.into();
            tk.p = (*input.p).into();
            for r in 0..3 {
                for c in 0..n {
                    tk.j_v[r * n + c] = input.j_v[(r, c)];
                }
            }
            tk.sigma_min = self.stage.report.sigma_min;
            if let (Some(dst), Some(m)) = (tk.m.as_mut(), input.model.m) {
                for r in 0..n {
                    for c in 0..n {
                        dst[r * n + c] = m[(r, c)];
                    }
                }
            }
            if let (Some(dst), Some(v)) = (tk.nle.as_mut(), input.model.nle) {
                dst.copy_from_slice(v.as_slice());
            }
            if let (Some(dst), Some(v)) = (tk.g.as_mut(), input.model.g) {
                dst.copy_from_slice(v.as_slice());
            }
        }
        self.last_t = Some(input.t);
        self.calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let ret = self.callback.bind(py).call1((self.tick.clone_ref(py),))?;
        let (u, d) = match ret.cast::<PyTuple>() {
            Ok(t) if t.len() == 2 => (t.get_item(0)?, Some(t.get_item(1)?)),
            _ => (ret, None),
        };
        read_vector(&u, "u", input.t, n, out.u.as_mut_slice())?;
        match d {
            Some(d) => {
                let buf = self.d.get_or_insert_with(|| vec![0.0; n]);
                read_vector(&d, "d", input.t, n, buf)?;
            }
            None => self.d = None,
        }
        self.q_dot.copy_from_slice(input.q_dot);
        Ok(())
    }
}

/// A law's return value as n finite numbers.
fn read_vector(
    v: &Bound<'_, PyAny>,
    name: &str,
    t: f64,
    n: usize,
    dst: &mut [f64],
) -> PyResult<()> {
    let a: numpy::PyArrayLike1<'_, f64, numpy::AllowTypeChange> = v.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "law: expected {name} as a sequence of {n} numbers (or the tuple (u, d)), found {}",
            v.get_type().name().map(|s| s.to_string()).unwrap_or_default()
        ))
    })?;
    if a.len() != n {
        return Err(PyValueError::new_err(format!(
            "law: expected {name} of length {n} (one per joint) at t = {t} s, found {}",
            a.len()
        )));
    }
    for (i, (x, y)) in dst.iter_mut().zip(a.as_array().iter()).enumerate() {
        if !y.is_finite() {
            return Err(PyValueError::new_err(format!(
                "law: {name}[{i}] at t = {t} s: expected a finite number, found {y}"
            )));
        }
        *x = *y;
    }
    Ok(())
}

impl Controller for PythonLaw {
    fn name(&self) -> &str {
        "python"
    }
    fn joints(&self) -> usize {
        self.stage.joints()
    }
    fn needs(&self) -> Needs {
        self.needs.union(self.stage.needs())
    }
    fn projection(&self) -> frenet_control::Projection {
        self.stage.projection
    }
    fn state_names(&self) -> Vec<String> {
        Vec::new()
    }
    fn initial_states(&self, _: &mut [f64]) {}
    fn signals(&self) -> Vec<Signal> {
        vec![Signal::new("e_q_dot", true, "rad/s", "ė_q = q̇ − q̇_ref, eq. (16)")]
    }
    fn tick(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput) {
        self.stage.update(input);
        self.stage.report_into(out);
        out.signals.copy_from_slice(self.stage.e_q_dot.as_slice());
        let failed = self.error.lock().map(|e| e.is_some()).unwrap_or(true);
        let result = if failed {
            Ok(())
        } else {
            Python::attach(|py| self.call(py, input, out))
        };
        if let Err(e) = result
            && let Ok(mut slot) = self.error.lock() {
                slot.get_or_insert(e);
            }
        if self.error.lock().map(|e| e.is_some()).unwrap_or(true) {
            // The run cannot go on: a non-finite torque ends it (`diverged`), and frenet.run
            // raises the law's exception instead of returning the result.
            out.u.fill(f64::NAN);
            self.d = None;
        }
    }
    fn velocity_feedback(&self, _: &[f64], out: &ControlOutput, fb: &mut VelocityFeedback) {
        match &self.d {
            Some(d) => {
                fb.kind = FeedbackKind::Diagonal;
                for (i, &d_i) in d.iter().enumerate() {
                    fb.d[i] = d_i;
                    fb.u_rest[i] = out.u[i] + d_i * self.q_dot[i];
                }
            }
            None => {
                fb.kind = FeedbackKind::None;
                fb.u_rest.copy_from(&out.u);
            }
        }
    }
}
