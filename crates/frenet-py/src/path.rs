//! `frenet.Path`: a validated path (docs/path.md) from a path or scenario file or from keyword
//! arguments (the `[path]` table), and its Serret–Frenet frames at an array of s.

use std::sync::Arc;

use numpy::{PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::In;
use crate::guard::guard;

/// A path r(s) with its speed profile, validated as `frenet run` validates a scenario's `[path]`.
#[pyclass(module = "frenet", frozen)]
pub struct Path {
    inner: Arc<frenet_path::Path>,
    source: String,
}

impl Path {
    pub fn from_built(inner: Arc<frenet_path::Path>, source: String) -> Path {
        Path { inner, source }
    }
}

fn path_error(e: frenet_path::PathError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The arc lengths of `s` (a number, or a 1-D array), each finite and inside `domain`.
fn arc_lengths(s: &In<'_>, domain: frenet_path::Domain) -> PyResult<(Vec<f64>, bool)> {
    let shape = s.shape();
    let scalar = match shape {
        [] => true,
        [_] => false,
        _ => {
            return Err(PyValueError::new_err(format!(
                "s: expected a number or a 1-D array of arc lengths, found an array of {} dimensions",
                shape.len()
            )));
        }
    };
    let values: Vec<f64> = s.as_array().iter().copied().collect();
    for (k, &x) in values.iter().enumerate() {
        let at = if scalar { String::new() } else { format!("[{k}]") };
        if !x.is_finite() {
            return Err(PyValueError::new_err(format!(
                "s{at}: expected a finite arc length [m], found {x}"
            )));
        }
        if !domain.contains(x) {
            return Err(PyValueError::new_err(format!(
                "s{at}: expected an arc length in the path's domain [{}, {}] m, found {x}",
                domain.s_start, domain.s_end
            )));
        }
    }
    Ok((values, scalar))
}

#[pymethods]
impl Path {
    /// `frenet.Path(type="helix", a=0.5, b=0.05)`: the keyword arguments are the `[path]` table of
    /// a scenario (docs/path.md), e.g. `profile={"type": "constant", "s_dot": 0.25}`.
    #[new]
    #[pyo3(signature = (**spec))]
    fn new(spec: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        guard(|| {
            let spec = spec.ok_or_else(|| {
                PyValueError::new_err(
                    "Path: expected the [path] table as keyword arguments, e.g. \
                     Path(type=\"helix\", a=0.5, b=0.05), or Path.load(file)",
                )
            })?;
            let mut text = String::from("[path]\n");
            for (k, v) in spec.iter() {
                let k: String = k.extract()?;
                text.push_str(&format!("{k} = {}\n", crate::scenario::toml_value(&v)?));
            }
            let source = "<keyword arguments>";
            let parsed = frenet_path::load::parse_path_toml(&text, std::path::Path::new(source))
                .map_err(path_error)?;
            let built = parsed.build().map_err(path_error)?;
            Ok(Path::from_built(Arc::new(built), source.into()))
        })
    }

    /// The `[path]` table of a path file or a scenario file.
    #[staticmethod]
    fn load(file: std::path::PathBuf) -> PyResult<Self> {
        guard(|| {
            let built = frenet_path::load::load_path_file(&file).map_err(path_error)?;
            Ok(Path::from_built(
                Arc::new(built),
                file.display().to_string(),
            ))
        })
    }

    /// The paper's helix, eq. (19): a = 0.5 m, b = 0.05 m, ṡ_d = 0.25 m/s.
    #[staticmethod]
    fn paper() -> PyResult<Self> {
        guard(|| {
            let built = frenet_path::PathSpec::paper_helix()
                .build()
                .map_err(path_error)?;
            Ok(Path::from_built(Arc::new(built), "<paper helix>".into()))
        })
    }

    /// The frames at `s` (a number or a 1-D array of arc lengths [m]): a dict of arrays `r`,
    /// `T`, `N`, `B` (shape (3,) or (m, 3)) and `kappa`, `tau` (a number or shape (m,)),
    /// eqs. (1)–(4).
    fn frames<'py>(&self, py: Python<'py>, s: In<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let (values, scalar) = arc_lengths(&s, self.inner.domain())?;
            let m = values.len();
            let mut vectors = [
                vec![0.0; 3 * m],
                vec![0.0; 3 * m],
                vec![0.0; 3 * m],
                vec![0.0; 3 * m],
            ];
            let mut kappa = vec![0.0; m];
            let mut tau = vec![0.0; m];
            for (i, &x) in values.iter().enumerate() {
                let f = self.inner.frame(x);
                for (buf, v) in vectors.iter_mut().zip([f.r, f.t, f.n, f.b]) {
                    buf[3 * i..3 * i + 3].copy_from_slice(v.as_slice());
                }
                kappa[i] = f.kappa;
                tau[i] = f.tau;
            }
            let d = PyDict::new(py);
            let shape3: Vec<usize> = if scalar { vec![3] } else { vec![m, 3] };
            let shape1: Vec<usize> = if scalar { vec![] } else { vec![m] };
            for (name, buf) in ["r", "T", "N", "B"].into_iter().zip(vectors) {
                let a = numpy::PyArray1::<f64>::from_vec(py, buf).reshape(shape3.as_slice())?;
                d.set_item(name, a)?;
            }
            for (name, buf) in [("kappa", kappa), ("tau", tau)] {
                if scalar {
                    d.set_item(name, buf[0])?;
                } else {
                    let a = numpy::PyArray1::<f64>::from_vec(py, buf).reshape(shape1.as_slice())?;
                    d.set_item(name, a)?;
                }
            }
            Ok(d)
        })
    }

    /// The path speed of the profile at time t [m/s] (0 before t = 0).
    fn s_dot(&self, t: f64) -> PyResult<f64> {
        if !t.is_finite() {
            return Err(PyValueError::new_err(format!(
                "t: expected a finite time [s], found {t}"
            )));
        }
        Ok(self.inner.profile().s_dot(t))
    }

    /// The arc-length domain (s_start, s_end) [m]; s_end is inf for an endless curve.
    #[getter]
    fn domain(&self) -> (f64, f64) {
        let d = self.inner.domain();
        (d.s_start, d.s_end)
    }

    /// Where it came from: a file, `<keyword arguments>` or `<paper helix>`.
    #[getter]
    fn source(&self) -> String {
        self.source.clone()
    }

    fn __repr__(&self) -> String {
        let (a, b) = self.domain();
        format!("frenet.Path(source={:?}, domain=({a}, {b}))", self.source)
    }
}
