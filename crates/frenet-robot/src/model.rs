//! The immutable robot model: joints in topological order, their placements and axes, link
//! inertias, armature, gravity and named frames.

use crate::data::Data;
use crate::error::RobotError;
use crate::math::{Mat3, Vec3};
use crate::spatial::Inertia;

/// The kind of a movable joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, with position limits [rad].
    Revolute,
    /// Rotation about the axis without position limits, kept as a plain angle [rad]
    /// (one coordinate, never wrapped: nq = nv).
    Continuous,
    /// Translation along the axis [m].
    Prismatic,
}

impl JointKind {
    /// The URDF name of the kind.
    pub fn as_str(&self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        }
    }
    /// Whether the joint rotates (revolute or continuous).
    pub fn is_rotational(&self) -> bool {
        !matches!(self, JointKind::Prismatic)
    }
}

/// The actuator size class of a joint (the Kinova Gen3 has large actuators on joints 1–4 and
/// small ones on joints 5–7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActuatorGroup {
    Large,
    Small,
}

impl ActuatorGroup {
    pub fn as_str(&self) -> &'static str {
        match self {
            ActuatorGroup::Large => "large",
            ActuatorGroup::Small => "small",
        }
    }
}

/// What a user may want to know about a movable joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointInfo {
    /// The URDF joint name.
    pub name: String,
    pub kind: JointKind,
    /// The unit joint axis in the URDF child-link frame.
    pub axis: Vec3,
    /// Lower position limit [rad or m]; `None` if unlimited (continuous) or not given.
    pub lower: Option<f64>,
    /// Upper position limit [rad or m]; `None` if unlimited (continuous) or not given.
    pub upper: Option<f64>,
    /// Velocity limit [rad/s or m/s] (URDF `limit velocity`), if given.
    pub velocity_limit: Option<f64>,
    /// Continuous effort rating [N·m or N] (URDF `limit effort`), if given.
    pub effort_limit: Option<f64>,
    /// Hard (peak) effort limit [N·m or N]: 105 / 52 N·m for the built-in Gen3, `None` for a
    /// URDF (which has no such field).
    pub effort_limit_hard: Option<f64>,
    /// The actuator size class, known for the built-in robots only.
    pub actuator: Option<ActuatorGroup>,
    /// The URDF name of the link this joint moves.
    pub child_link: String,
}

/// Why a locked joint is held at its position.
#[derive(Clone, Debug, PartialEq)]
pub enum LockSource {
    /// Given by the caller ([`crate::UrdfOptions::locked`]).
    Given,
    /// The default for a joint off the chain: 0.
    Zero,
    /// The default where 0 lies outside the joint's limits: the nearer limit.
    Limit,
    /// The URDF `<mimic>` of another locked joint: `multiplier · position(joint) + offset`.
    Mimic {
        joint: String,
        multiplier: f64,
        offset: f64,
    },
}

impl LockSource {
    /// A short name: `given`, `zero`, `limit` or `mimic`.
    pub fn as_str(&self) -> &'static str {
        match self {
            LockSource::Given => "given",
            LockSource::Zero => "zero",
            LockSource::Limit => "limit",
            LockSource::Mimic { .. } => "mimic",
        }
    }
}

/// A movable URDF joint held at a fixed position: every movable joint off the chain to the tip
/// (a gripper's fingers, …), and the joints on the chain the caller asked to lock. Its child
/// links are merged, like those of a fixed joint, into the body they hang from (their mass and
/// inertia carried by it, as in Pinocchio's `buildReducedModel`); its frames stay named frames.
#[derive(Clone, Debug, PartialEq)]
pub struct LockedJoint {
    /// The URDF joint name.
    pub name: String,
    pub kind: JointKind,
    /// The position it is locked at [rad or m].
    pub position: f64,
    pub source: LockSource,
    /// Whether it lies on the chain from the root to the tip (then it was locked on request).
    pub on_chain: bool,
    /// The movable joint whose body carries the locked links (index into
    /// [`Model::joints`]); `None` if they hang from the base.
    pub carried_by: Option<usize>,
    /// The mass of all the links beyond the joint [kg].
    pub mass: f64,
    /// The joint's position limits [rad or m], if any.
    pub lower: Option<f64>,
    pub upper: Option<f64>,
}

/// A body of the kinematic tree: the rigid set of links moved by one joint (fixed joints
/// merged), in the body frame = the joint frame rotated so that the joint axis is its local z.
#[derive(Clone, Debug)]
pub(crate) struct Body {
    /// The parent body, `None` for the base. Topological order: `parent < index`.
    pub parent: Option<usize>,
    /// Rotation of `parent_from_joint` at q = 0 (joint axis = local z).
    pub rot: Mat3,
    /// Translation of `parent_from_joint` [m]; its z component is exactly 0 for every body but
    /// the first (the origins are slid along the joint axes at load time, see
    /// [`align_body_frames`]).
    pub trans: Vec3,
    /// Whether the joint translates along z (else it rotates about z).
    pub prismatic: bool,
    /// The lumped inertia of the body about its origin, in body coordinates.
    pub inertia: Inertia,
    /// For every body but the first, `rot` = Rx(α) Rz(γ) exactly (the body frames are turned
    /// about their z axes at load time, see [`align_body_frames`]): (cos α, sin α, sin²α,
    /// cos α sin α, 2 cos α sin α, 1 − 2 sin²α), for the CRBA's transforms by elementary
    /// rotations.
    pub rx: [f64; 6],
    /// γ [rad] of `rot` = Rx(α) Rz(γ); 0 for the first body.
    pub gamma: f64,
}

/// `Rz(θ)` from (sin θ, cos θ).
fn rz(s: f64, c: f64) -> Mat3 {
    Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Turns the frame of every body about its own z axis (the joint axis, so the joint stays a
/// rotation about or translation along local z; origins are kept) so that the next joint axis
/// has no x component: then `rot` of every body but the first is Rx(α) Rz(γ) (modified
/// Denavit–Hartenberg orientations), stored exactly in that form with (α, γ) in `rx`, `gamma`.
/// The inertias, the next body's placement and the frames on the body are re-expressed in the
/// turned frame. Then every body origin but the last is slid along its joint axis so that the
/// next body's origin has no z component (`trans.z` = 0 exactly for every body but the first,
/// as in Denavit–Hartenberg conventions), with the inertia, the placements and the frames
/// re-expressed again; the model is the same up to rounding.
pub(crate) fn align_body_frames(bodies: &mut [Body], frames: &mut [Frame]) {
    use core::f64::consts::{FRAC_PI_2, PI};
    let n = bodies.len();
    for i in 0..n {
        if i + 1 < n {
            let u = bodies[i + 1].rot.column(2).into_owned();
            if u.x != 0.0 || u.y != 0.0 {
                // Turn by β so that the xy part of u lies on ±y, the smaller of the two turns.
                let mut beta = u.y.atan2(u.x) - FRAC_PI_2;
                if beta < -FRAC_PI_2 {
                    beta += PI;
                }
                let (s, c) = beta.sin_cos();
                let q = rz(s, c);
                let qt = q.transpose();
                let b = &mut bodies[i];
                b.rot *= q;
                b.inertia.h = qt * b.inertia.h;
                b.inertia.i = crate::math::rotate_symmetric(&qt, &b.inertia.i);
                let nb = &mut bodies[i + 1];
                nb.rot = qt * nb.rot;
                nb.trans = qt * nb.trans;
                for f in frames.iter_mut().filter(|f| f.body == Some(i)) {
                    f.rot = qt * f.rot;
                    f.trans = qt * f.trans;
                }
            }
        }
        if i > 0 {
            // rot ≈ Rx(α) Rz(γ): third column (0, −sin α, cos α), Rx(α)ᵀ rot ≈ Rz(γ).
            let r = bodies[i].rot;
            let h = r[(1, 2)].hypot(r[(2, 2)]);
            let (ca, sa) = (r[(2, 2)] / h, -r[(1, 2)] / h);
            let rxt = Mat3::new(1.0, 0.0, 0.0, 0.0, ca, sa, 0.0, -sa, ca);
            let z = rxt * r;
            let gamma = z[(1, 0)].atan2(z[(0, 0)]);
            let (sg, cg) = gamma.sin_cos();
            let b = &mut bodies[i];
            b.rot = rxt.transpose() * rz(sg, cg);
            b.rx = [ca, sa, sa * sa, ca * sa, 2.0 * ca * sa, 1.0 - 2.0 * sa * sa];
            b.gamma = gamma;
        }
    }
    // From the tip back: sliding body i by d along its z axis moves its origin in the parent by
    // d · rot_i e_z and the next origin in its coordinates by −d e_z (body i + 1 already slid).
    for i in (0..n.saturating_sub(1)).rev() {
        let d = bodies[i + 1].trans.z;
        if d != 0.0 {
            let b = &mut bodies[i];
            b.trans += b.rot.column(2) * d;
            b.inertia = b
                .inertia
                .in_parent(&Mat3::identity(), &Vec3::new(0.0, 0.0, -d));
            for f in frames.iter_mut().filter(|f| f.body == Some(i)) {
                f.trans.z -= d;
            }
        }
        bodies[i + 1].trans.z = 0.0;
    }
}

/// Index of a named frame in [`Model::frames`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FrameId(pub usize);

/// A named frame rigidly attached to a body (or to the base): every URDF link, and every joint
/// (a joint frame coincides with its child link frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub name: String,
    /// The body carrying the frame; `None` for the fixed base.
    pub body: Option<usize>,
    /// Rotation of `body_from_frame`.
    pub rot: Mat3,
    /// Translation of `body_from_frame` [m].
    pub trans: Vec3,
}

/// An immutable robot model: a serial chain of movable joints from a fixed base to a tip frame.
#[derive(Clone, Debug)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) joints: Vec<JointInfo>,
    pub(crate) bodies: Vec<Body>,
    /// The lumped inertia of the links fixed to the base (does not enter the dynamics).
    pub(crate) base_inertia: Inertia,
    pub(crate) frames: Vec<Frame>,
    pub(crate) armature: Vec<f64>,
    pub(crate) gravity: Vec3,
    pub(crate) tip: FrameId,
    pub(crate) base_link: String,
    /// The URDF's movable joints held at fixed positions, in tree order.
    pub(crate) locked: Vec<LockedJoint>,
}

/// Standard gravity of the built-in models and the URDF default [m/s²], along −z of the base.
pub const STANDARD_GRAVITY: f64 = 9.81;

impl Model {
    /// The robot name (URDF `robot name`, or the built-in name).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of joint coordinates (= number of joint velocities nv: continuous joints are
    /// plain angles).
    pub fn nq(&self) -> usize {
        self.joints.len()
    }

    /// Number of joint velocities, equal to [`Model::nq`].
    pub fn nv(&self) -> usize {
        self.joints.len()
    }

    /// The movable joints, from the base to the tip.
    pub fn joints(&self) -> &[JointInfo] {
        &self.joints
    }

    /// The URDF's movable joints held at fixed positions (off the chain to the tip, or locked on
    /// request), in tree order; their links' inertia is carried by the chain's bodies.
    pub fn locked_joints(&self) -> &[LockedJoint] {
        &self.locked
    }

    /// The parent of each body (`None` = base); bodies are in topological order.
    pub fn parents(&self) -> impl Iterator<Item = Option<usize>> + '_ {
        self.bodies.iter().map(|b| b.parent)
    }

    /// Per-joint armature (rotor inertia reflected to the joint) [kg·m² or kg], 0 by default.
    /// It adds to the diagonal of M(q) and to the kinetic energy `½ aᵢ q̇ᵢ²`.
    pub fn armature(&self) -> &[f64] {
        &self.armature
    }

    /// Sets the armature; `a` must have length nq and finite entries ≥ 0.
    pub fn set_armature(&mut self, a: &[f64]) -> Result<(), RobotError> {
        if a.len() != self.nq() {
            return Err(RobotError::Parameter {
                what: "armature".into(),
                message: format!("expected {} values, got {}", self.nq(), a.len()),
            });
        }
        if let Some((i, x)) = a
            .iter()
            .enumerate()
            .find(|(_, x)| !(x.is_finite() && **x >= 0.0))
        {
            return Err(RobotError::Parameter {
                what: format!("armature[{i}] (joint '{}')", self.joints[i].name),
                message: format!("expected a finite value >= 0, got {x}"),
            });
        }
        self.armature.copy_from_slice(a);
        Ok(())
    }

    /// The gravity acceleration in base coordinates [m/s²]; (0, 0, −9.81) by default.
    pub fn gravity(&self) -> Vec3 {
        self.gravity
    }

    /// Sets the gravity acceleration in base coordinates [m/s²].
    pub fn set_gravity(&mut self, g: Vec3) {
        self.gravity = g;
    }

    /// The named frames (every link and joint of the URDF).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The names of the frames, in [`FrameId`] order.
    pub fn frame_names(&self) -> impl Iterator<Item = &str> + '_ {
        self.frames.iter().map(|f| f.name.as_str())
    }

    /// The frame with this name.
    pub fn frame_id(&self, name: &str) -> Option<FrameId> {
        self.frames.iter().position(|f| f.name == name).map(FrameId)
    }

    /// The frame of an id from this model.
    pub fn frame(&self, id: FrameId) -> &Frame {
        &self.frames[id.0]
    }

    /// The tip frame chosen at load time (the built-in Gen3: `end_effector_link`).
    pub fn tip(&self) -> FrameId {
        self.tip
    }

    /// The name of the base link (the root of the URDF tree).
    pub fn base_link(&self) -> &str {
        &self.base_link
    }

    /// The total mass [kg], base links included.
    pub fn total_mass(&self) -> f64 {
        self.base_inertia.m + self.bodies.iter().map(|b| b.inertia.m).sum::<f64>()
    }

    /// The mass [kg] of each moving body (the links a joint moves, fixed children lumped).
    pub fn body_masses(&self) -> impl Iterator<Item = f64> + '_ {
        self.bodies.iter().map(|b| b.inertia.m)
    }

    /// The mass [kg] of the links fixed to the base.
    pub fn base_mass(&self) -> f64 {
        self.base_inertia.m
    }

    /// Multiplies every link mass and rotational inertia by `factor` (> 0, finite), keeping the
    /// centres of mass: builds a plant that differs from the nominal model. Armature is kept.
    pub fn scale_inertias(&mut self, factor: f64) -> Result<(), RobotError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(RobotError::Parameter {
                what: "inertia scale factor".into(),
                message: format!("expected a finite value > 0, got {factor}"),
            });
        }
        for b in &mut self.bodies {
            b.inertia.m *= factor;
            b.inertia.h *= factor;
            b.inertia.i *= factor;
        }
        self.base_inertia.m *= factor;
        self.base_inertia.h *= factor;
        self.base_inertia.i *= factor;
        Ok(())
    }

    /// The fixed placement `parent_from_body` of body `i` at q = 0 (rotation, translation [m];
    /// the joint axis is local z) and whether its joint is prismatic: body i at q is placed by
    /// `rot · Rz(q_i)`, `trans` (revolute) or `rot`, `trans + rot e_z q_i` (prismatic). For
    /// consumers that compose the chain themselves (the browser replay of `frenet view`).
    pub fn body_placement(&self, i: usize) -> (Mat3, Vec3, bool) {
        let b = &self.bodies[i];
        (b.rot, b.trans, b.prismatic)
    }

    /// Allocates a workspace for this model.
    pub fn new_data(&self) -> Data {
        Data::new(self)
    }
}

#[cfg(test)]
mod tests {
    use super::{Mat3, Model, rz};
    use crate::testing::random_chain;

    /// The Gen3 (both variants) and random chains of 1 to 10 joints (revolute, continuous and
    /// prismatic, with fixed joints merged).
    fn models() -> Vec<Model> {
        let mut models = vec![
            Model::builtin("kinova-gen3").expect("built-in model"),
            Model::builtin("kinova-gen3-vision").expect("built-in model"),
        ];
        models.extend((0..40u64).map(|seed| random_chain(1 + (seed as usize % 10), seed)));
        assert!(models.iter().any(|m| m.bodies.iter().any(|b| b.prismatic)));
        models
    }

    /// What the kernels rely on after [`super::align_body_frames`]: a serial chain (parent of
    /// body i is i − 1), every placement but the first exactly Rx(α) Rz(γ) with (α, γ) as stored
    /// in `rx` / `gamma`, and no z component in its translation (forward kinematics and CRBA
    /// read only x, y of it and add the joint-axis term for a prismatic joint).
    #[test]
    fn aligned_body_frames_are_what_the_kernels_assume() {
        for model in &models() {
            let bodies = &model.bodies;
            assert_eq!(bodies[0].parent, None);
            assert_eq!(bodies[0].gamma, 0.0);
            for (i, b) in bodies.iter().enumerate().skip(1) {
                assert_eq!(b.parent, Some(i - 1));
                let [ca, sa, sa2, casa, casa2, c2a] = b.rx;
                assert!((ca * ca + sa * sa - 1.0).abs() < 1e-15);
                assert_eq!(sa2, sa * sa);
                assert_eq!(casa, ca * sa);
                assert_eq!(casa2, 2.0 * ca * sa);
                assert_eq!(c2a, 1.0 - 2.0 * sa * sa);
                let rx = Mat3::new(1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca);
                let (sg, cg) = b.gamma.sin_cos();
                assert_eq!(b.rot, rx * rz(sg, cg), "body {i}");
                assert_eq!(b.trans.z, 0.0, "body {i}");
            }
        }
    }
}
