//! URDF loading for serial chains from the root link to a chosen tip frame.
//!
//! Read: links (`inertial`), joints of type revolute, continuous, prismatic and fixed (`origin`,
//! `parent`, `child`, `axis`, `limit`). Fixed joints are merged: their child links' inertias are
//! lumped into the body they hang from and their frames kept as named frames. Ignored: `visual`,
//! `collision` (meshes and other geometry), `material`, `transmission`, `gazebo` and other
//! extension elements, `mimic` (mimicking joints are loaded as independent joints), `dynamics`
//! (damping, friction), `calibration`, `safety_controller`, and the URDF 1.2 acceleration,
//! deceleration and jerk limits.

use std::collections::HashMap;
use std::path::Path;

use urdf_rs::{JointType, Robot};

use crate::error::RobotError;
use crate::math::{Mat3, Vec3, rotation_from_rpy, rotation_z_to};
use crate::model::{Body, Frame, FrameId, JointInfo, JointKind, Model, STANDARD_GRAVITY};
use crate::spatial::Inertia;

impl Model {
    /// Loads the serial chain from the root link of a URDF file to the link or joint `tip`
    /// (default: the last link of the chain).
    pub fn from_urdf_file(path: &Path, tip: Option<&str>) -> Result<Model, RobotError> {
        let text = std::fs::read_to_string(path).map_err(|error| RobotError::Io {
            path: path.display().to_string(),
            error,
        })?;
        from_urdf_text(&text, tip, &format!("file '{}'", path.display()))
    }

    /// Loads the serial chain from the root link of URDF text to the link or joint `tip`
    /// (default: the last link of the chain).
    pub fn from_urdf_str(xml: &str, tip: Option<&str>) -> Result<Model, RobotError> {
        from_urdf_text(xml, tip, "URDF string")
    }
}

/// Parses URDF text; `origin` names the source in error messages.
pub(crate) fn from_urdf_text(
    xml: &str,
    tip: Option<&str>,
    origin: &str,
) -> Result<Model, RobotError> {
    // urdf-rs should not panic, but a panic inside a third-party parser must not take the
    // caller down: it becomes a parse error.
    let parsed = std::panic::catch_unwind(|| urdf_rs::read_from_string(xml));
    let robot = match parsed {
        Ok(Ok(robot)) => robot,
        Ok(Err(e)) => {
            return Err(RobotError::Parse {
                origin: origin.to_string(),
                message: e.to_string(),
            });
        }
        Err(_) => {
            return Err(RobotError::Parse {
                origin: origin.to_string(),
                message: "the URDF parser failed on this input".into(),
            });
        }
    };
    from_robot(&robot, tip, origin)
}

struct Ctx<'a> {
    origin: &'a str,
}

impl Ctx<'_> {
    fn err(&self, element: impl Into<String>, message: impl Into<String>) -> RobotError {
        RobotError::Invalid {
            origin: self.origin.to_string(),
            element: element.into(),
            message: message.into(),
        }
    }
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn list(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A placement `a_from_b` as (rotation, translation).
#[derive(Clone, Copy)]
struct Placement {
    rot: Mat3,
    trans: Vec3,
}

impl Placement {
    fn identity() -> Self {
        Placement {
            rot: Mat3::identity(),
            trans: Vec3::zeros(),
        }
    }
    fn compose(&self, o: &Placement) -> Placement {
        Placement {
            rot: self.rot * o.rot,
            trans: self.trans + self.rot * o.trans,
        }
    }
}

fn pose(ctx: &Ctx, element: &str, p: &urdf_rs::Pose) -> Result<Placement, RobotError> {
    if !finite3(&p.xyz.0) || !finite3(&p.rpy.0) {
        return Err(ctx.err(element, "origin xyz/rpy is not finite"));
    }
    Ok(Placement {
        rot: rotation_from_rpy(p.rpy[0], p.rpy[1], p.rpy[2]),
        trans: Vec3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
    })
}

fn check_limit(ctx: &Ctx, element: &str, what: &str, x: f64) -> Result<Option<f64>, RobotError> {
    if x.is_nan() || x < 0.0 {
        return Err(ctx.err(element, format!("limit {what} must be >= 0 (got {x})")));
    }
    Ok((x > 0.0 && x.is_finite()).then_some(x))
}

/// Positive definiteness of a symmetric 3×3 matrix by its leading principal minors.
fn positive_definite(m: &Mat3) -> bool {
    let d1 = m[(0, 0)];
    let d2 = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    let d3 = m.determinant();
    d1 > 0.0 && d2 > 0.0 && d3 > 0.0
}

fn from_robot(robot: &Robot, tip: Option<&str>, origin: &str) -> Result<Model, RobotError> {
    let ctx = Ctx { origin };
    let robot_el = || format!("robot '{}'", robot.name);

    // Links and joints by name.
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.as_str(), i).is_some() {
            return Err(ctx.err(format!("link '{}'", l.name), "defined more than once"));
        }
    }
    if robot.links.is_empty() {
        return Err(ctx.err(robot_el(), "has no links"));
    }
    let mut joint_names: HashMap<&str, usize> = HashMap::new();
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (ji, j) in robot.joints.iter().enumerate() {
        let el = format!("joint '{}'", j.name);
        if joint_names.insert(j.name.as_str(), ji).is_some() {
            return Err(ctx.err(el, "defined more than once"));
        }
        match j.joint_type {
            JointType::Revolute
            | JointType::Continuous
            | JointType::Prismatic
            | JointType::Fixed => {}
            ref other => {
                let t = format!("{other:?}").to_lowercase();
                return Err(ctx.err(
                    el,
                    format!("unsupported joint type '{t}' (expected revolute, continuous, prismatic or fixed)"),
                ));
            }
        }
        let Some(&p) = link_index.get(j.parent.link.as_str()) else {
            return Err(ctx.err(
                el,
                format!("parent link '{}' does not exist", j.parent.link),
            ));
        };
        let Some(&c) = link_index.get(j.child.link.as_str()) else {
            return Err(ctx.err(el, format!("child link '{}' does not exist", j.child.link)));
        };
        if p == c {
            return Err(ctx.err(
                el,
                format!("link '{}' is both parent and child", j.parent.link),
            ));
        }
        if let Some(other) = parent_joint[c] {
            return Err(ctx.err(
                format!("link '{}'", j.child.link),
                format!(
                    "is the child of two joints ('{}' and '{}'): the links must form a tree",
                    robot.joints[other].name, j.name
                ),
            ));
        }
        parent_joint[c] = Some(ji);
        child_joints[p].push(ji);
    }

    // The root: the one link that is no joint's child.
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => return Err(ctx.err(robot_el(), "the joints form a cycle (no root link)")),
        many => {
            let names: Vec<&str> = many.iter().map(|&l| robot.links[l].name.as_str()).collect();
            return Err(ctx.err(
                robot_el(),
                format!(
                    "several root links ({}): the links must form one tree",
                    list(&names)
                ),
            ));
        }
    };
    // Every link must hang from the root (else there is a cycle detached from it).
    let mut order = Vec::with_capacity(robot.links.len());
    let mut stack = vec![root];
    while let Some(l) = stack.pop() {
        order.push(l);
        for &ji in child_joints[l].iter().rev() {
            stack.push(link_index[robot.joints[ji].child.link.as_str()]);
        }
    }
    if order.len() != robot.links.len() {
        let lost = (0..robot.links.len())
            .find(|l| !order.contains(l))
            .unwrap_or(0);
        return Err(ctx.err(
            format!("link '{}'", robot.links[lost].name),
            "is not connected to the root link (the joints form a cycle)",
        ));
    }
    let child_of = |ji: usize| link_index[robot.joints[ji].child.link.as_str()];

    // The tip link.
    let tip_link = match tip {
        Some(name) => {
            if let Some(&l) = link_index.get(name) {
                l
            } else if let Some(&ji) = joint_names.get(name) {
                child_of(ji)
            } else {
                return Err(ctx.err(
                    format!("tip frame '{name}'"),
                    "no link or joint has this name",
                ));
            }
        }
        None => {
            let mut l = root;
            loop {
                match child_joints[l].as_slice() {
                    [] => break l,
                    [ji] => l = child_of(*ji),
                    many => {
                        let names: Vec<&str> = many
                            .iter()
                            .map(|&j| robot.joints[j].name.as_str())
                            .collect();
                        return Err(ctx.err(
                            format!("link '{}'", robot.links[l].name),
                            format!(
                                "has several child joints ({}): the tree is not a chain, choose a tip frame",
                                list(&names)
                            ),
                        ));
                    }
                }
            }
        }
    };

    // The path of joints from the root to the tip.
    let mut path = Vec::new();
    let mut l = tip_link;
    while let Some(ji) = parent_joint[l] {
        path.push(ji);
        l = link_index[robot.joints[ji].parent.link.as_str()];
    }
    path.reverse();
    let mut on_path = vec![false; robot.joints.len()];
    for &ji in &path {
        on_path[ji] = true;
    }
    let tip_name = robot.links[tip_link].name.as_str();
    let root_name = robot.links[root].name.as_str();
    for (ji, j) in robot.joints.iter().enumerate() {
        if j.joint_type != JointType::Fixed && !on_path[ji] {
            return Err(ctx.err(
                format!("joint '{}'", j.name),
                format!(
                    "is not on the chain from '{root_name}' to the tip '{tip_name}' (only serial chains are supported: every movable joint must lie on the chain to the tip; choose a tip beyond it, or make it fixed if it does not move)"
                ),
            ));
        }
    }

    // Bodies in path order; every link gets (body, body_from_link).
    let mut body_of_joint: Vec<Option<usize>> = vec![None; robot.joints.len()];
    let mut nb = 0;
    for &ji in &path {
        if robot.joints[ji].joint_type != JointType::Fixed {
            body_of_joint[ji] = Some(nb);
            nb += 1;
        }
    }
    let mut link_body: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut link_place: Vec<Placement> = vec![Placement::identity(); robot.links.len()];
    let mut bodies: Vec<Option<Body>> = vec![None; nb];
    let mut joints: Vec<Option<JointInfo>> = vec![None; nb];
    // `order` is a depth-first order from the root: parents before children.
    for &l in &order {
        for &ji in &child_joints[l] {
            let j = &robot.joints[ji];
            let el = format!("joint '{}'", j.name);
            let c = child_of(ji);
            let t_j = pose(&ctx, &el, &j.origin)?;
            let parent_place = link_place[l];
            match body_of_joint[ji] {
                None => {
                    // Fixed joint: the child link belongs to the parent's body.
                    link_body[c] = link_body[l];
                    link_place[c] = parent_place.compose(&t_j);
                }
                Some(k) => {
                    let a = &j.axis.xyz.0;
                    if !finite3(a) {
                        return Err(ctx.err(el, "axis is not finite"));
                    }
                    let a = Vec3::new(a[0], a[1], a[2]);
                    let norm = a.norm();
                    if norm < 1e-12 {
                        return Err(ctx.err(el, "axis is zero"));
                    }
                    let a = a / norm;
                    let r_a = rotation_z_to(&a);
                    let body_frame = parent_place.compose(&t_j).compose(&Placement {
                        rot: r_a,
                        trans: Vec3::zeros(),
                    });
                    let kind = match j.joint_type {
                        JointType::Revolute => JointKind::Revolute,
                        JointType::Continuous => JointKind::Continuous,
                        _ => JointKind::Prismatic,
                    };
                    let lim = &j.limit;
                    let (lower, upper) = if kind == JointKind::Continuous {
                        (None, None)
                    } else {
                        if lim.lower.is_nan() || lim.upper.is_nan() {
                            return Err(ctx.err(el, "limit lower/upper is not a number"));
                        }
                        if lim.lower > lim.upper {
                            return Err(ctx.err(
                                el,
                                format!("limit lower {} is above upper {}", lim.lower, lim.upper),
                            ));
                        }
                        if lim.lower == 0.0 && lim.upper == 0.0 {
                            (None, None)
                        } else {
                            (
                                lim.lower.is_finite().then_some(lim.lower),
                                lim.upper.is_finite().then_some(lim.upper),
                            )
                        }
                    };
                    let velocity_limit = check_limit(&ctx, &el, "velocity", lim.velocity)?;
                    let effort_limit = check_limit(&ctx, &el, "effort", lim.effort)?;
                    bodies[k] = Some(Body {
                        parent: k.checked_sub(1),
                        rot: body_frame.rot,
                        trans: body_frame.trans,
                        prismatic: kind == JointKind::Prismatic,
                        inertia: Inertia::default(),
                        rx: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0],
                        gamma: 0.0,
                    });
                    joints[k] = Some(JointInfo {
                        name: j.name.clone(),
                        kind,
                        axis: a,
                        lower,
                        upper,
                        velocity_limit,
                        effort_limit,
                        effort_limit_hard: None,
                        actuator: None,
                        child_link: j.child.link.clone(),
                    });
                    link_body[c] = Some(k);
                    link_place[c] = Placement {
                        rot: r_a.transpose(),
                        trans: Vec3::zeros(),
                    };
                }
            }
        }
    }
    // Body k's placement is relative to body k − 1 (or the base): link_place is relative to the
    // body of the link, and the parent link of the k-th movable joint belongs to body k − 1.
    let mut bodies: Vec<Body> = bodies.into_iter().flatten().collect();
    let joints: Vec<JointInfo> = joints.into_iter().flatten().collect();
    if nb == 0 {
        return Err(ctx.err(
            format!("tip frame '{tip_name}'"),
            format!("no movable joint between the root link '{root_name}' and the tip"),
        ));
    }

    // Inertias, lumped per body.
    let mut base_inertia = Inertia::default();
    for (li, link) in robot.links.iter().enumerate() {
        let el = format!("link '{}'", link.name);
        let inl = &link.inertial;
        let ii = &inl.inertia;
        let m = inl.mass.value;
        let vals = [ii.ixx, ii.ixy, ii.ixz, ii.iyy, ii.iyz, ii.izz];
        if !m.is_finite() || vals.iter().any(|x| !x.is_finite()) {
            return Err(ctx.err(el, "mass or inertia is not finite"));
        }
        if m == 0.0 && vals.iter().all(|x| *x == 0.0) {
            continue; // a massless link (no <inertial>)
        }
        if m <= 0.0 {
            return Err(ctx.err(el, format!("mass must be positive (got {m})")));
        }
        let i_inertial = Mat3::new(
            ii.ixx, ii.ixy, ii.ixz, ii.ixy, ii.iyy, ii.iyz, ii.ixz, ii.iyz, ii.izz,
        );
        if !positive_definite(&i_inertial) {
            return Err(ctx.err(el, "inertia is not positive definite"));
        }
        let t_i = pose(&ctx, &format!("{el} inertial"), &inl.origin)?;
        let place = link_place[li].compose(&t_i);
        let i_c = place.rot * i_inertial * place.rot.transpose();
        let inertia = Inertia::from_com(m, &place.trans, &i_c);
        match link_body[li] {
            None => base_inertia = base_inertia.add(&inertia),
            Some(k) => bodies[k].inertia = bodies[k].inertia.add(&inertia),
        }
    }
    // Every joint must move some mass, or M(q) is singular.
    let mut moved = 0.0;
    for k in (0..nb).rev() {
        moved += bodies[k].inertia.m;
        if moved <= 0.0 {
            return Err(ctx.err(
                format!("joint '{}'", joints[k].name),
                "moves no mass (all links beyond it are massless)",
            ));
        }
    }

    // Named frames: every link, then every joint whose name is not a link name.
    let mut frames: Vec<Frame> = order
        .iter()
        .map(|&l| Frame {
            name: robot.links[l].name.clone(),
            body: link_body[l],
            rot: link_place[l].rot,
            trans: link_place[l].trans,
        })
        .collect();
    for &l in &order {
        for &ji in &child_joints[l] {
            let name = &robot.joints[ji].name;
            if !link_index.contains_key(name.as_str()) {
                let c = child_of(ji);
                frames.push(Frame {
                    name: name.clone(),
                    body: link_body[c],
                    rot: link_place[c].rot,
                    trans: link_place[c].trans,
                });
            }
        }
    }
    let tip = FrameId(frames.iter().position(|f| f.name == tip_name).unwrap_or(0));
    crate::model::align_body_frames(&mut bodies, &mut frames);

    Ok(Model {
        name: robot.name.clone(),
        armature: vec![0.0; joints.len()],
        joints,
        bodies,
        base_inertia,
        frames,
        gravity: Vec3::new(0.0, 0.0, -STANDARD_GRAVITY),
        tip,
        base_link: root_name.to_string(),
    })
}
