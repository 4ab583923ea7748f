//! Smooth 3D paths for the Serret–Frenet path-following controller.
//!
//! A path is a curve r(s) in the robot's base frame, parametrized by arc length s [m].
//! [`Curve`] returns r and its first three derivatives with respect to s; [`Frame`] turns
//! them into the Serret–Frenet frame S = [T N B], curvature κ and torsion τ (eqs. 1–4).

pub mod curve;
pub mod frame;

pub use curve::{Curve, CurvePoint, Domain};
pub use frame::Frame;

/// Fixed-size math types used throughout the crate.
pub mod math {
    pub type Vec3 = nalgebra::Vector3<f64>;
    pub type Mat3 = nalgebra::Matrix3<f64>;
}
