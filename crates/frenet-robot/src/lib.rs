//! Serial-chain robot models: Model/Data split, URDF loading, the built-in Kinova Gen3,
//! forward kinematics, Jacobians and rigid-body dynamics (RNEA, CRBA, ABA, Coriolis).
//!
//! The plant of the paper is `M(q) q̈ + C(q, q̇) q̇ + D(q) = u`, eq. (8), with the guidance point
//! `p = k(q)`, eq. (5), and its position Jacobian `J_v = ∂k/∂q`, eq. (7).
//!
//! A [`Model`] holds the constants of a robot and is never changed by an algorithm; a [`Data`]
//! (workspace) is allocated once from it with [`Model::new_data`] and holds every buffer and
//! result. The algorithms are free functions `algo(&model, &mut data, inputs…)` that leave their
//! results in `data` and allocate nothing:
//!
//! | function | file | result |
//! |---|---|---|
//! | [`forward_kinematics`], [`frame_placement`] | `kinematics.rs` | body placements |
//! | [`frame_jacobian`], [`position_and_jacobian`], [`pose_and_jacobian`] | `jacobian.rs` | `data.jac` (6×n), p, R |
//! | [`rnea`], [`nonlinear_effects`], [`gravity`] | `rnea.rs` | `data.tau`, `data.nle`, `data.g` |
//! | [`crba`] | `crba.rs` | `data.m` (both triangles) |
//! | [`mass_matrix_and_bias`] | `mass_bias.rs` | `data.m` and `data.nle` in one pass |
//! | [`coriolis_matrix`] | `coriolis.rs` | `data.c` |
//! | [`forward_dynamics`] (the fastest here), [`aba`] (articulated-body, O(n)) | `aba.rs` | `data.q_ddot` |
//! | [`jacobian_time_derivative`] | `jacobian_dot.rs` | J̇_v (3×n) and J̇_v q̇ |
//! | [`forward_dynamics_crba`] | `forward_dynamics.rs` | `data.q_ddot` (via CRBA + Cholesky) |
//! | [`kinetic_energy`], [`potential_energy`] | `energy.rs` | returned |
//!
//! Joint-space inputs are slices of length [`Model::nq`] (= nv: continuous joints are plain
//! angles). Lengths are checked with `debug_assert!`; callers taking user input validate first.
//! SI units and radians throughout.

pub mod aba;
pub mod builtin;
pub mod coriolis;
pub mod crba;
pub mod data;
pub mod energy;
pub mod error;
pub(crate) mod fixed;
pub mod forward_dynamics;
pub mod jacobian;
pub mod jacobian_dot;
pub mod kinematics;
pub mod linalg;
pub mod mass_bias;
pub mod math;
pub mod model;
pub mod rnea;
pub(crate) mod spatial;
pub mod testing;
pub mod urdf;
pub(crate) mod urdf_locate;

pub use aba::{aba, forward_dynamics};
pub use builtin::BUILTIN_ROBOTS;
pub use coriolis::coriolis_matrix;
pub use crba::crba;
pub use data::Data;
pub use energy::{kinetic_energy, potential_energy};
pub use error::{NotPositiveDefinite, RobotError};
pub use forward_dynamics::forward_dynamics_crba;
pub use jacobian::{frame_jacobian, pose_and_jacobian, position_and_jacobian};
pub use jacobian_dot::jacobian_time_derivative;
pub use kinematics::{forward_kinematics, frame_placement, frame_position, frame_rotation};
pub use mass_bias::mass_matrix_and_bias;
pub use math::{Iso3, Mat3, Vec3};
pub use model::{
    ActuatorGroup, Frame, FrameId, JointInfo, JointKind, LockSource, LockedJoint, Model,
};
pub use rnea::{gravity, nonlinear_effects, rnea};
pub use urdf::UrdfOptions;
