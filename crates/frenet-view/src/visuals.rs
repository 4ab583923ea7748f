//! The URDF's `<visual>` boxes, cylinders and spheres (meshes are not drawn: the page loads no
//! file), placed in the frame of their link.

use frenet_robot::Model;
use nalgebra::Rotation3;
use serde_json::{Value, json};

/// The drawable visuals of `urdf` on the links of `model`: shape, size [m], placement in the
/// link's frame, colour. Links the model does not keep as frames are skipped.
pub(crate) fn visuals(model: &Model, urdf: &str) -> Result<Vec<Value>, String> {
    // urdf-rs may panic on some malformed input; the model was loaded from the same text.
    let robot = std::panic::catch_unwind(|| urdf_rs::read_from_string(urdf))
        .map_err(|_| "the URDF could not be read for its visuals".to_string())?
        .map_err(|e| format!("the URDF could not be read for its visuals: {e}"))?;
    let named_color = |name: &str| {
        robot
            .materials
            .iter()
            .find(|m| m.name == name)
            .and_then(|m| m.color.as_ref())
            .map(|c| c.rgba.0)
    };
    let mut out = Vec::new();
    for link in &robot.links {
        let Some(frame) = model.frame_id(&link.name) else {
            continue;
        };
        for v in &link.visual {
            let (shape, size) = match &v.geometry {
                urdf_rs::Geometry::Box { size } => ("box", size.0.to_vec()),
                urdf_rs::Geometry::Cylinder { radius, length } => {
                    ("cylinder", vec![*radius, *length])
                }
                urdf_rs::Geometry::Capsule { radius, length } => {
                    ("capsule", vec![*radius, *length])
                }
                urdf_rs::Geometry::Sphere { radius } => ("sphere", vec![*radius]),
                urdf_rs::Geometry::Mesh { .. } => continue,
            };
            if size.iter().any(|x| !x.is_finite() || *x < 0.0) {
                return Err(format!(
                    "link '{}': visual {shape}: expected finite non-negative sizes, found {size:?}",
                    link.name
                ));
            }
            let [r, p, y] = v.origin.rpy.0;
            // URDF: R = Rz(yaw) Ry(pitch) Rx(roll), nalgebra's from_euler_angles(roll, pitch, yaw).
            let rot = Rotation3::from_euler_angles(r, p, y).into_inner();
            let color = v.material.as_ref().and_then(|m| {
                m.color
                    .as_ref()
                    .map(|c| c.rgba.0)
                    .or_else(|| named_color(&m.name))
            });
            out.push(json!({
                "frame": frame.0,
                "shape": shape,
                "size": size,
                "rot": [rot[(0,0)], rot[(0,1)], rot[(0,2)], rot[(1,0)], rot[(1,1)], rot[(1,2)],
                        rot[(2,0)], rot[(2,1)], rot[(2,2)]],
                "trans": v.origin.xyz.0,
                "rgba": color,
            }));
        }
    }
    Ok(out)
}
