//! A circle in the xy-plane.

use crate::curve::{Curve, CurvePoint, Domain};
use crate::math::Vec3;

/// r(s) = (R cos(s/R), R sin(s/R), 0): κ = 1/R, τ = 0. Endless: the domain is [s_start, ∞).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    radius: f64,
    s_start: f64,
}

impl Circle {
    /// A circle of radius `radius` > 0 [m] centred at the origin, counter-clockwise about +z.
    pub fn new(radius: f64, s_start: f64) -> Circle {
        Circle { radius, s_start }
    }

    /// Arc length of one turn, 2πR [m].
    pub fn turn_length(&self) -> f64 {
        std::f64::consts::TAU * self.radius
    }
}

impl Curve for Circle {
    fn eval(&self, s: f64) -> CurvePoint {
        let rr = self.radius;
        let (sn, cs) = (s / rr).sin_cos();
        CurvePoint {
            r: Vec3::new(rr * cs, rr * sn, 0.0),
            r1: Vec3::new(-sn, cs, 0.0),
            r2: Vec3::new(-cs / rr, -sn / rr, 0.0),
            r3: Vec3::new(sn / (rr * rr), -cs / (rr * rr), 0.0),
        }
    }

    fn domain(&self) -> Domain {
        Domain {
            s_start: self.s_start,
            s_end: f64::INFINITY,
        }
    }
}
