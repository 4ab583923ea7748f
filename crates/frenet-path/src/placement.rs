//! A rigid placement (rotation + translation) of another curve in the base frame.

use crate::curve::{Curve, CurvePoint, Domain};
use crate::frame::Frame;
use crate::math::{Mat3, Vec3};

/// The curve `inner` moved rigidly: r(s) = R·r_inner(s) + p. Rigid motions keep the arc
/// length, κ and τ; S is rotated: S(s) = R·S_inner(s).
#[derive(Clone, Debug, PartialEq)]
pub struct Placed<C> {
    inner: C,
    rotation: Mat3,
    origin: Vec3,
}

impl<C: Curve> Placed<C> {
    /// `inner` rotated by `rotation` (a proper rotation matrix) and translated by `origin` [m].
    pub fn new(inner: C, rotation: Mat3, origin: Vec3) -> Placed<C> {
        Placed {
            inner,
            rotation,
            origin,
        }
    }

    /// The unplaced curve.
    pub fn inner(&self) -> &C {
        &self.inner
    }
}

impl<C: Curve> Curve for Placed<C> {
    fn eval(&self, s: f64) -> CurvePoint {
        let p = self.inner.eval(s);
        let rot = &self.rotation;
        CurvePoint {
            r: rot * p.r + self.origin,
            r1: rot * p.r1,
            r2: rot * p.r2,
            r3: rot * p.r3,
        }
    }

    fn domain(&self) -> Domain {
        self.inner.domain()
    }

    fn frame(&self, s: f64) -> Frame {
        let f = self.inner.frame(s);
        let rot = &self.rotation;
        Frame {
            r: rot * f.r + self.origin,
            t: rot * f.t,
            n: rot * f.n,
            b: rot * f.b,
            ..f
        }
    }

    fn param_at(&self, s: f64) -> Option<f64> {
        self.inner.param_at(s)
    }
}

/// R = Rz(yaw)·Ry(pitch)·Rx(roll) [rad]: roll about x, then pitch about y, then yaw about z,
/// all about the fixed base axes.
pub fn rotation_rpy(roll: f64, pitch: f64, yaw: f64) -> Mat3 {
    *nalgebra::Rotation3::from_euler_angles(roll, pitch, yaw).matrix()
}
