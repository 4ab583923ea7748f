//! User curves r(t) = (x(t), y(t), z(t)) from formulas.

use std::collections::BTreeMap;

use crate::error::PathError;
use crate::expr::Expr;
use crate::math::Vec3;
use crate::param::ParamCurve;

/// r(t) = (x(t), y(t), z(t)) over [t0, t1], each coordinate a compiled [`Expr`] [m];
/// derivatives in t are exact (jets).
#[derive(Clone, Debug)]
pub struct Formula {
    xyz: [Expr; 3],
    t0: f64,
    t1: f64,
}

impl Formula {
    /// Compiles the three coordinate formulas. Field names in errors are `path.x`, `path.y`,
    /// `path.z`, `path.t1`.
    pub fn new(
        x: &str,
        y: &str,
        z: &str,
        t0: f64,
        t1: f64,
        params: &BTreeMap<String, f64>,
    ) -> Result<Formula, PathError> {
        for (name, v) in params {
            if !v.is_finite() {
                return Err(PathError::invalid(
                    format!("path.params.{name}"),
                    format!("must be a finite number, got {v}"),
                ));
            }
            if matches!(name.as_str(), "t" | "pi" | "e")
                || ["sin", "cos", "tan", "exp", "ln", "sqrt"].contains(&name.as_str())
            {
                return Err(PathError::invalid(
                    format!("path.params.{name}"),
                    "this name is reserved (t, pi, e and the function names)",
                ));
            }
        }
        let compile = |field: &str, src: &str| {
            Expr::parse(src, params).map_err(|e| PathError::Expr {
                field: format!("path.{field}"),
                message: e.message,
                column: e.column,
            })
        };
        let xyz = [compile("x", x)?, compile("y", y)?, compile("z", z)?];
        if !(t0.is_finite() && t1.is_finite()) {
            return Err(PathError::invalid(
                "path.t1",
                format!("t0 and t1 must be finite, got t0 = {t0}, t1 = {t1}"),
            ));
        }
        if t1 <= t0 {
            return Err(PathError::invalid(
                "path.t1",
                format!("must be greater than path.t0 (t0 = {t0}, t1 = {t1})"),
            ));
        }
        Ok(Formula { xyz, t0, t1 })
    }

    /// The coordinate (0 = x, 1 = y, 2 = z) whose value or a derivative is not finite at t.
    pub fn non_finite_at(&self, t: f64) -> Option<usize> {
        (0..3).find(|&i| !self.xyz[i].eval(t).is_finite())
    }
}

impl ParamCurve for Formula {
    fn eval_t(&self, t: f64) -> [Vec3; 4] {
        let [x, y, z] = [
            self.xyz[0].eval(t),
            self.xyz[1].eval(t),
            self.xyz[2].eval(t),
        ];
        std::array::from_fn(|k| Vec3::new(x.d[k], y.d[k], z.d[k]))
    }

    fn t_range(&self) -> (f64, f64) {
        (self.t0, self.t1)
    }
}
