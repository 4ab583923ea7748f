//! `frenet.Scenario` (a scenario file or the paper case, with overrides in the grammar of
//! `frenet run --set`) and the run behind `frenet.run`.

use std::path::PathBuf;

use numpy::PyArray2;
use numpy::ndarray::Array2;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};

use frenet_sim::Override;

use crate::guard::guard;

#[derive(Clone, Debug)]
enum Source {
    Paper,
    File(PathBuf),
}

/// A validated scenario: a file or the paper case, and the overrides applied to it in order.
#[pyclass(module = "frenet")]
#[derive(Clone)]
pub struct Scenario {
    source: Source,
    overrides: Vec<Override>,
    pub inner: frenet_sim::Scenario,
}

fn build(source: &Source, overrides: &[Override]) -> PyResult<frenet_sim::Scenario> {
    match source {
        Source::Paper => frenet_sim::Scenario::paper_with(overrides),
        Source::File(f) => frenet_sim::Scenario::from_file_with(f, overrides),
    }
    .map_err(|e| PyValueError::new_err(e.to_string()))
}

/// A Python value as the VALUE text of `--set FIELD=VALUE`: a str is taken as written (as on
/// the command line), numbers, bools, sequences and dicts are written as TOML.
fn toml_text(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(s.to_cow()?.to_string());
    }
    toml_value(v)
}

pub(crate) fn toml_value(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(if b.is_true() { "true" } else { "false" }.into());
    }
    if (v.is_instance_of::<PyInt>() || v.hasattr("__index__")? && !v.is_instance_of::<PyFloat>())
        && let Ok(i) = v.extract::<i64>()
    {
        return Ok(i.to_string());
    }
    if let Ok(s) = v.cast::<PyString>() {
        // Inside an array or table: a TOML string.
        let s = s.to_cow()?;
        return Ok(format!(
            "\"{}\"",
            s.replace('\\', "\\\\").replace('"', "\\\"")
        ));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut parts = Vec::new();
        for (k, x) in d.iter() {
            let k: String = k.extract().map_err(|_| {
                PyTypeError::new_err("set: dict keys must be strings (TOML inline table)")
            })?;
            parts.push(format!("{k} = {}", toml_value(&x)?));
        }
        return Ok(format!("{{ {} }}", parts.join(", ")));
    }
    if let Ok(x) = v.extract::<f64>() {
        return Ok(if x.is_nan() {
            "nan".into()
        } else if x.is_infinite() {
            if x > 0.0 { "inf" } else { "-inf" }.into()
        } else {
            format!("{x:?}")
        });
    }
    if let Ok(it) = v.try_iter() {
        let mut parts = Vec::new();
        for x in it {
            parts.push(toml_value(&x?)?);
        }
        return Ok(format!("[{}]", parts.join(", ")));
    }
    Err(PyTypeError::new_err(format!(
        "set: cannot write a {} as a TOML value (use a number, bool, str, list or dict)",
        v.get_type().name()?
    )))
}

#[pymethods]
impl Scenario {
    /// Reads and validates a scenario file (the checks and messages of `frenet run`).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Scenario> {
        guard(|| {
            let source = Source::File(path);
            let inner = build(&source, &[])?;
            Ok(Scenario {
                source,
                overrides: Vec::new(),
                inner,
            })
        })
    }

    /// The built-in paper case (scenarios/paper-helix.toml), as `frenet run` without a file.
    #[staticmethod]
    fn paper() -> PyResult<Scenario> {
        guard(|| {
            let inner = build(&Source::Paper, &[])?;
            Ok(Scenario {
                source: Source::Paper,
                overrides: Vec::new(),
                inner,
            })
        })
    }

    /// Overrides one field, as `frenet run --set FIELD=VALUE` does, and re-validates the whole
    /// scenario: `set("controller.kinematic.k_k", 30)`. A str value is the VALUE text as on
    /// the command line (`"pd-gravity"`, `"[5, 5, 5]"`); numbers, bools, lists and dicts are
    /// written as TOML. Raises ValueError with the CLI's message and leaves the scenario
    /// unchanged when the result is invalid.
    fn set(&mut self, field: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let text = toml_text(value)?;
        guard(|| {
            let o = Override::parse(&format!("{field}={text}"))
                .map_err(|m| PyValueError::new_err(format!("--set {m}")))?;
            let mut overrides = self.overrides.clone();
            overrides.push(o);
            self.inner = build(&self.source, &overrides)?;
            self.overrides = overrides;
            Ok(())
        })
    }

    /// A copy (overrides on it leave this one alone).
    fn copy(&self) -> Scenario {
        self.clone()
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }

    /// Simulated duration [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// Number of joints.
    #[getter]
    fn n(&self) -> usize {
        self.inner.n()
    }

    /// The scenario file, or None for the paper case.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        match &self.source {
            Source::Paper => None,
            Source::File(f) => Some(f.clone()),
        }
    }

    /// The overrides applied, in order, as `FIELD=VALUE`.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides
            .iter()
            .map(|o| o.source.trim_start_matches("--set ").to_string())
            .collect()
    }

    /// What the checks before simulating warn of (printed by `frenet run`).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings().to_vec()
    }

    /// The controller's nominal model.
    fn model(&self) -> crate::model::Model {
        crate::model::Model::wrap(self.inner.model().clone())
    }

    /// The scenario's path as built (its `[path]` table and speed profile).
    fn built_path(&self) -> crate::path::Path {
        let source = match &self.source {
            Source::Paper => "<built-in paper case>".to_string(),
            Source::File(f) => f.display().to_string(),
        };
        crate::path::Path::from_built(self.inner.built_path().clone(), source)
    }

    /// The resolved scenario as JSON (the `scenario` object of summary.json).
    fn to_json(&self) -> PyResult<String> {
        guard(|| {
            serde_json::to_string(&self.inner)
                .map_err(|e| PyValueError::new_err(format!("scenario to JSON: {e}")))
        })
    }

    fn __repr__(&self) -> String {
        let from = match &self.source {
            Source::Paper => "paper()".to_string(),
            Source::File(f) => format!("load('{}')", f.display()),
        };
        format!(
            "frenet.Scenario.{from} name='{}' overrides={:?}",
            self.inner.name(),
            self.overrides()
        )
    }
}

/// Termination of a run: (kind, time, detail, text as `frenet run` prints it).
type TerminationTuple = (String, f64, String, String);

/// What [`run_raw`] returns.
type RawRun<'py> = (
    Vec<String>,
    Bound<'py, PyArray2<f64>>,
    String,
    TerminationTuple,
);

/// Runs a scenario as `frenet run` does (without writing files): (column names, the time series
/// as a (rows, columns) array, summary.json's text, the termination). The GIL is released while
/// it runs.
///
/// With `law` (a Python callable, see [`crate::law`]), the scenario's kinematic stage feeds it
/// in place of `[controller.dynamic]`; its first exception is raised after the run.
#[pyfunction]
#[pyo3(signature = (scenario, law=None, needs=Vec::new()))]
pub fn run_raw<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    law: Option<Py<PyAny>>,
    needs: Vec<String>,
) -> PyResult<RawRun<'py>> {
    guard(|| {
        let sc = &scenario.inner;
        let law_error = crate::law::LawError::default();
        let mut sim = match law {
            None => sc.simulation(),
            Some(callback) => {
                use frenet_sim::scenario::{ControlMode, IntegratorKind};
                if let (ControlMode::Continuous, IntegratorKind::Radau5 { .. } | IntegratorKind::Rk4 { .. }) =
                    (sc.control(), sc.integrator())
                {
                    return Err(PyValueError::new_err(format!(
                        "law: a Python law is called once per step or control period and keeps \
                         its own states, so it runs with simulation.integrator = \"semi-implicit\" \
                         or control = \"sampled\", not {} (an integrator that evaluates the law \
                         at trial states)",
                        match sc.integrator() {
                            IntegratorKind::Rk4 { .. } => "rk4",
                            _ => "radau5",
                        }
                    )));
                }
                let needs = crate::law::parse_needs(&needs)?;
                let python_law = crate::law::PythonLaw::new(
                    py,
                    sc.kinematic_stage(),
                    callback,
                    needs,
                    law_error.clone(),
                )?;
                sc.simulation_with(Box::new(python_law))
                    .map_err(|e| PyValueError::new_err(e.to_string()))?
            }
        };
        let result = py.detach(|| {
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                sim.run(true, &mut |_| {})
            }))
        });
        let mut result = match result {
            Ok(r) => r,
            Err(p) => std::panic::resume_unwind(p),
        };
        if let Some(e) = law_error.lock().ok().and_then(|mut e| e.take()) {
            return Err(e);
        }
        let (rows, width) = (result.recorder.rows(), result.recorder.width);
        let summary = serde_json::to_string(&frenet_sim::output::Summary::new(sc, &result))
            .map_err(|e| PyValueError::new_err(format!("summary to JSON: {e}")))?;
        let t = &result.termination;
        let term = (
            t.kind.as_str().to_string(),
            t.time,
            t.detail.clone(),
            t.to_string(),
        );
        // The recorder's row-major buffer becomes the array as is (no copy); a column is a
        // strided view of it.
        let names = result.recorder.names().to_vec();
        let data = std::mem::take(&mut result.recorder.data);
        let table = Array2::from_shape_vec((rows, width), data)
            .map_err(|e| PyValueError::new_err(format!("time series shape: {e}")))?;
        Ok((
            names,
            numpy::IntoPyArray::into_pyarray(table, py),
            summary,
            term,
        ))
    })
}

/// Reads a time series written as Parquet by `frenet run` (`[output] format = "parquet"`):
/// (column names, a (rows, columns) array). Errors (ValueError) name the file and the column.
#[pyfunction]
pub fn read_parquet_raw<'py>(
    py: Python<'py>,
    path: PathBuf,
) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
    guard(|| {
        let (names, cols) = frenet_sim::parquet_columns::read_columns(&path)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let rows = cols.first().map_or(0, Vec::len);
        let width = names.len();
        // Column-major: each column is one contiguous run of the array (Fortran order).
        use numpy::ndarray::ShapeBuilder;
        let table = Array2::from_shape_vec((rows, width).f(), cols.concat())
            .map_err(|e| PyValueError::new_err(format!("{}: columns of unequal length: {e}", path.display())))?;
        Ok((names, numpy::IntoPyArray::into_pyarray(table, py)))
    })
}
