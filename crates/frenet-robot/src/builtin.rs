//! The built-in robots: the Kinova Gen3 7-DOF without a gripper, with and without the bracelet
//! vision module. The URDF files in `models/` were written by the project from Kinova's
//! published figures (provenance in the files and in `docs/model.md`).

use crate::error::RobotError;
use crate::model::{ActuatorGroup, Model};
use crate::urdf::from_urdf_text;

/// The names accepted by [`Model::builtin`].
pub const BUILTIN_ROBOTS: &[&str] = &["kinova-gen3", "kinova-gen3-vision"];

const GEN3_URDF: &str = include_str!("../../../models/kinova_gen3.urdf");
const GEN3_VISION_URDF: &str = include_str!("../../../models/kinova_gen3_vision.urdf");

/// The tip frame of the built-in Gen3: the flange, the paper's guidance point.
pub const GEN3_TIP: &str = "end_effector_link";

/// Hard (peak) torque limits of the Gen3 actuators from the user guide [N·m].
const GEN3_HARD_LIMIT_LARGE: f64 = 105.0;
const GEN3_HARD_LIMIT_SMALL: f64 = 52.0;

impl Model {
    /// A built-in robot by name (see [`BUILTIN_ROBOTS`]), tip frame `end_effector_link`, with
    /// actuator groups (joints 1–4 large, 5–7 small) and hard torque limits (105 / 52 N·m).
    pub fn builtin(name: &str) -> Result<Model, RobotError> {
        let text = match name {
            "kinova-gen3" => GEN3_URDF,
            "kinova-gen3-vision" => GEN3_VISION_URDF,
            _ => {
                return Err(RobotError::UnknownRobot {
                    name: name.to_string(),
                    known: BUILTIN_ROBOTS.join(", "),
                });
            }
        };
        let mut model = from_urdf_text(text, Some(GEN3_TIP), &format!("built-in robot '{name}'"))?;
        model.name = name.to_string();
        for (i, j) in model.joints.iter_mut().enumerate() {
            let (group, hard) = if i < 4 {
                (ActuatorGroup::Large, GEN3_HARD_LIMIT_LARGE)
            } else {
                (ActuatorGroup::Small, GEN3_HARD_LIMIT_SMALL)
            };
            j.actuator = Some(group);
            j.effort_limit_hard = Some(hard);
        }
        Ok(model)
    }

    /// The URDF text of a built-in robot.
    pub fn builtin_urdf(name: &str) -> Option<&'static str> {
        match name {
            "kinova-gen3" => Some(GEN3_URDF),
            "kinova-gen3-vision" => Some(GEN3_VISION_URDF),
            _ => None,
        }
    }
}
