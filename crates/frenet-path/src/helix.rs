//! The circular helix of eq. (19).

use crate::curve::{Curve, CurvePoint, Domain};
use crate::frame::Frame;
use crate::math::Vec3;

/// Which way a helix winds around its axis (+z).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Handedness {
    /// Counter-clockwise seen from +z while rising: torsion τ = +b/c² (eq. 19 as printed).
    #[default]
    Right,
    /// Clockwise seen from +z while rising: torsion τ = −b/c².
    Left,
}

/// r(s) = (a cos(s/c), ±a sin(s/c), b s/c), c = √(a² + b²), eq. (19); the sign is + for a
/// right-handed helix. κ = a/c², τ = ±b/c². Endless: the domain is [s_start, ∞).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Helix {
    a: f64,
    b: f64,
    c: f64,
    sign: f64,
    s_start: f64,
    kappa: f64,
    tau: f64,
    /// a/c, b/c, sign·a/c: the frame's constant ratios, divided once.
    a_c: f64,
    b_c: f64,
    ka_c: f64,
}

impl Helix {
    /// A helix of radius `a` [m] and pitch parameter `b` [m] (rise per radian), both > 0.
    /// Callers validate the values ([`crate::PathSpec::build`] does).
    pub fn new(a: f64, b: f64, handedness: Handedness, s_start: f64) -> Helix {
        let sign = match handedness {
            Handedness::Right => 1.0,
            Handedness::Left => -1.0,
        };
        let c = a.hypot(b);
        Helix {
            a,
            b,
            c,
            sign,
            s_start,
            kappa: a / (c * c),
            tau: sign * b / (c * c),
            a_c: a / c,
            b_c: b / c,
            ka_c: sign * a / c,
        }
    }

    /// c = √(a² + b²) [m], eq. (19): arc length per radian.
    pub fn c(&self) -> f64 {
        self.c
    }

    /// Arc length of one turn, 2πc [m].
    pub fn turn_length(&self) -> f64 {
        std::f64::consts::TAU * self.c
    }
}

impl Curve for Helix {
    /// eq. (19) and its s-derivatives.
    fn eval(&self, s: f64) -> CurvePoint {
        let (a, b, c, k) = (self.a, self.b, self.c, self.sign);
        let phi = s / c;
        let (sn, cs) = frenet_math::sin_cos(phi);
        let c2 = c * c;
        let c3 = c2 * c;
        CurvePoint {
            r: Vec3::new(a * cs, k * a * sn, b * phi),
            r1: Vec3::new(-a * sn / c, k * a * cs / c, b / c),
            r2: Vec3::new(-a * cs / c2, -k * a * sn / c2, 0.0),
            r3: Vec3::new(a * sn / c3, -k * a * cs / c3, 0.0),
        }
    }

    /// Closed form: T = r′, N = (−cos, ∓sin, 0), B = T × N = (±b sin, −b cos, ±a)/c,
    /// κ = a/c², τ = ±b/c² (eqs. 1, 4 applied to eq. 19).
    fn frame(&self, s: f64) -> Frame {
        let (a, b, k) = (self.a, self.b, self.sign);
        let (a_c, b_c, ka_c) = (self.a_c, self.b_c, self.ka_c);
        let phi = s / self.c;
        let (sn, cs) = frenet_math::sin_cos(phi);
        Frame {
            r: Vec3::new(a * cs, k * a * sn, b * phi),
            t: Vec3::new(-a_c * sn, ka_c * cs, b_c),
            n: Vec3::new(-cs, -k * sn, 0.0),
            b: Vec3::new(k * b_c * sn, -b_c * cs, ka_c),
            kappa: self.kappa,
            tau: self.tau,
        }
    }

    fn domain(&self) -> Domain {
        Domain {
            s_start: self.s_start,
            s_end: f64::INFINITY,
        }
    }
}
