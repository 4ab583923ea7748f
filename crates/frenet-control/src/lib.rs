//! The paper's cascaded controller, independent of any robot model: it receives the path frame,
//! the guidance point p and its Jacobian J_v (like a libfranka callback), so it can be tested on
//! synthetic Jacobians.
//!
//! * [`path_coords`]: d = Sᵀ(p − r), L = SᵀJ_v, F = −(ṡ,0,0)ᵀ − ṡ·W·d (eqs. 9–13).
//! * [`kinematic`]: q̇_ref = L#(ḋ_d − K_k e_d − F) (eq. 14), with optional damping and null-space term.
//! * [`lambda_tracking`]: u = −K·E, E = K_d ė_q + K_p e_q, K̇ = (‖E‖ − λ)‖E‖ outside the dead zone (eqs. 16–18).
//! * [`orientation`]: the tool's orientation relative to the SF frame, its error and the stacked task (docs/orientation.md).
//! * [`stage`]: the kinematic stage every cascade law shares (eqs. 9–14, 16).
//! * [`projection`]: the paper's non-orthogonal projection of P onto the path, or the orthogonal one (closest point, Newton).
//! * [`controller`]: the [`Controller`] interface every law implements.
//! * [`cascade`]: the paper's controller, eq. (14) feeding eqs. (16)–(18).
//! * the rival laws on the same kinematic stage: [`pd_gravity`], [`pid`], [`computed_torque`].

pub mod cascade;
pub mod computed_torque;
pub mod controller;
pub mod kinematic;
pub mod lambda_tracking;
pub mod orientation;
pub mod path_coords;
pub mod pd_gravity;
pub mod pid;
pub mod projection;
pub mod stage;
pub mod sym3;
pub mod sym6;

pub use cascade::Cascade;
pub use computed_torque::{ComputedTorque, NominalFriction};
pub use controller::{
    ControlInput, ControlOutput, Controller, FeedbackKind, ModelTerms, Needs, PathRates, Signal,
    Status, VelocityFeedback,
};
pub use frenet_math::frame::Frame;
pub use kinematic::{Damping, KinematicController, NullSpace};
pub use lambda_tracking::LambdaTracking;
pub use orientation::{OrientationGoal, OrientationTask, SfAxis};
pub use path_coords::PathCoords;
pub use pd_gravity::PdGravity;
pub use pid::Pid;
pub use projection::{Projection, ProjectionFailure};
pub use stage::{KinematicStage, PathSpeedLaw};

/// Math aliases used by the controller.
pub mod math {
    pub type Vec3 = nalgebra::Vector3<f64>;
    pub type Mat3 = nalgebra::Matrix3<f64>;
    /// A 3×n matrix (J_v, L), allocated once.
    pub type Mat3xN = nalgebra::Matrix3xX<f64>;
    /// An n-vector, allocated once.
    pub type VecN = nalgebra::DVector<f64>;
}
