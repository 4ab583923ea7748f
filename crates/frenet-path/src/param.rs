//! Curves given in a parameter t that is not arc length.

use crate::math::Vec3;

/// A C³ curve r(t), t ∈ [t0, t1], with exact derivatives with respect to t. Turned into an
/// arc-length parametrized [`crate::Curve`] by [`crate::ArcLength`].
pub trait ParamCurve: Send + Sync + std::fmt::Debug {
    /// [r, dr/dt, d²r/dt², d³r/dt³] at t. Must not allocate.
    fn eval_t(&self, t: f64) -> [Vec3; 4];
    /// [t0, t1].
    fn t_range(&self) -> (f64, f64);
    /// Parameters the arc-length table must have as knots (at least t0 and t1), e.g. the
    /// spline's knots, where higher derivatives jump.
    fn breaks(&self) -> Vec<f64> {
        let (t0, t1) = self.t_range();
        vec![t0, t1]
    }
    /// How many equal pieces each interval between [`ParamCurve::breaks`] starts with before
    /// adaptive refinement.
    fn initial_pieces(&self) -> usize {
        64
    }
}
