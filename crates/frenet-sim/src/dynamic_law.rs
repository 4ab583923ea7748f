//! `[controller.dynamic]`: the joint-space law on the kinematic stage, chosen by `type`. A law
//! of the library is one file in frenet-control plus its variant here: the keys it takes (in
//! [`DynamicSection`] and the table of used keys in `dynamic_law`), their validation, the
//! [`DynamicLaw`] variant that holds them, and the arm of [`DynamicLaw::controller`] that builds
//! it.

use frenet_control::{Controller, KinematicStage};
use serde::{Deserialize, Serialize};

use crate::checks::{Field, positive};
use crate::scenario::{KinematicSection, PathSpeedSection, list};
use crate::values::ScalarOrList;

/// `[controller.dynamic]`: the joint-space law on the kinematic stage, chosen by `type`; each
/// type uses some of the fields and refuses the others (see [`DynamicLaw`]).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DynamicSection {
    /// `"lambda-tracking"`, `"pd-gravity"`, `"pid"` or `"computed-torque"`.
    #[serde(rename = "type")]
    pub kind: String,
    pub k_p: Option<ScalarOrList>,
    pub k_d: Option<ScalarOrList>,
    /// PID only.
    pub k_i: Option<ScalarOrList>,
    /// λ-tracking only.
    pub lambda: Option<f64>,
    /// K(0), λ-tracking only.
    pub k0: Option<f64>,
    /// Optional upper bound on K, λ-tracking only.
    pub k_max: Option<f64>,
    /// The law's friction model (computed-torque only): b [N·m·s/rad], F_c [N·m], v_s [rad/s].
    pub friction_viscous: Option<ScalarOrList>,
    pub friction_coulomb: Option<ScalarOrList>,
    pub friction_v_s: Option<f64>,
}

/// The validated joint-space law (serialized into summary.json as `scenario.dynamic`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum DynamicLaw {
    LambdaTracking {
        k_p: Vec<f64>,
        k_d: Vec<f64>,
        lambda: f64,
        k0: f64,
        k_max: Option<f64>,
    },
    PdGravity {
        k_p: Vec<f64>,
        k_d: Vec<f64>,
    },
    Pid {
        k_p: Vec<f64>,
        k_i: Vec<f64>,
        k_d: Vec<f64>,
    },
    ComputedTorque {
        k_p: Vec<f64>,
        k_d: Vec<f64>,
        /// The nominal friction the law compensates (null: none).
        friction_compensation: Option<FrictionModel>,
    },
}

/// A joint friction model τ_f,i = b_i q̇_i + F_c,i tanh(q̇_i / v_s).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrictionModel {
    pub viscous: Vec<f64>,
    pub coulomb: Vec<f64>,
    pub v_s: f64,
}

impl DynamicLaw {
    /// The name used in scenario files.
    pub fn name(&self) -> &'static str {
        match self {
            DynamicLaw::LambdaTracking { .. } => "lambda-tracking",
            DynamicLaw::PdGravity { .. } => "pd-gravity",
            DynamicLaw::Pid { .. } => "pid",
            DynamicLaw::ComputedTorque { .. } => "computed-torque",
        }
    }

    /// The law as a controller on `kinematic` (λ-tracking with anti-windup when `anti_windup`
    /// gives the actuators' torque limits).
    pub fn controller(
        &self,
        kinematic: KinematicStage,
        anti_windup: Option<&[f64]>,
    ) -> Box<dyn Controller> {
        let v = |x: &[f64]| nalgebra::DVector::from_column_slice(x);
        match self {
            DynamicLaw::LambdaTracking {
                k_p,
                k_d,
                lambda,
                k0,
                k_max,
            } => {
                let law = frenet_control::LambdaTracking {
                    k_p: v(k_p),
                    k_d: v(k_d),
                    lambda: *lambda,
                    k_max: *k_max,
                };
                let cascade = frenet_control::Cascade::new(kinematic, law, *k0);
                match anti_windup {
                    Some(limit) => Box::new(cascade.with_anti_windup(v(limit))),
                    None => Box::new(cascade),
                }
            }
            DynamicLaw::PdGravity { k_p, k_d } => {
                Box::new(frenet_control::PdGravity::new(kinematic, v(k_p), v(k_d)))
            }
            DynamicLaw::Pid { k_p, k_i, k_d } => {
                Box::new(frenet_control::Pid::new(kinematic, v(k_p), v(k_i), v(k_d)))
            }
            DynamicLaw::ComputedTorque {
                k_p,
                k_d,
                friction_compensation,
            } => Box::new({
                let ct = frenet_control::ComputedTorque::new(kinematic, v(k_p), v(k_d));
                match friction_compensation {
                    Some(f) => ct.with_friction_compensation(frenet_control::NominalFriction {
                        viscous: v(&f.viscous),
                        coulomb: v(&f.coulomb),
                        v_s: f.v_s,
                    }),
                    None => ct,
                }
            }),
        }
    }
}

pub(crate) fn dynamic_law(
    dy: &DynamicSection,
    kin: &KinematicSection,
    n: usize,
) -> Result<DynamicLaw, Field> {
    let kind = dy.kind.as_str();
    const TYPES: &str = "\"lambda-tracking\", \"pd-gravity\", \"pid\" or \"computed-torque\"";
    let used: &[&str] = match kind {
        "lambda-tracking" => &["k_p", "k_d", "lambda", "k0", "k_max"],
        "pd-gravity" => &["k_p", "k_d"],
        "computed-torque" => &[
            "k_p",
            "k_d",
            "friction_viscous",
            "friction_coulomb",
            "friction_v_s",
        ],
        "pid" => &["k_p", "k_i", "k_d"],
        other => {
            return Err((
                "controller.dynamic.type".into(),
                format!("expected {TYPES}, found \"{other}\""),
            ));
        }
    };
    let present = [
        ("k_p", dy.k_p.is_some()),
        ("k_d", dy.k_d.is_some()),
        ("k_i", dy.k_i.is_some()),
        ("lambda", dy.lambda.is_some()),
        ("k0", dy.k0.is_some()),
        ("k_max", dy.k_max.is_some()),
        ("friction_viscous", dy.friction_viscous.is_some()),
        ("friction_coulomb", dy.friction_coulomb.is_some()),
        ("friction_v_s", dy.friction_v_s.is_some()),
    ];
    if let Some((name, _)) = present.iter().find(|(k, p)| *p && !used.contains(k)) {
        return Err((
            format!("controller.dynamic.{name}"),
            format!(
                "not used by `type = \"{kind}\"` (it uses {})",
                used.join(", ")
            ),
        ));
    }
    let field = |name: &str| format!("controller.dynamic.{name}");
    let missing = |name: &str| {
        (
            field(name),
            format!("missing: required by `type = \"{kind}\"`"),
        )
    };
    let gains = |name: &str, v: &Option<ScalarOrList>| match v {
        Some(v) => list(&field(name), v, n, true),
        None => Err(missing(name)),
    };
    let number = |name: &str, v: Option<f64>| match v {
        Some(v) => positive(&field(name), v),
        None => Err(missing(name)),
    };
    Ok(match kind {
        "lambda-tracking" => {
            let k0 = number("k0", dy.k0)?;
            if let Some(k_max) = dy.k_max {
                positive(&field("k_max"), k_max)?;
                if k_max < k0 {
                    return Err((
                        field("k_max"),
                        format!("must be at least k0 = {k0}, found {k_max}"),
                    ));
                }
            }
            DynamicLaw::LambdaTracking {
                k_p: gains("k_p", &dy.k_p)?,
                k_d: gains("k_d", &dy.k_d)?,
                lambda: number("lambda", dy.lambda)?,
                k0,
                k_max: dy.k_max,
            }
        }
        "pd-gravity" => DynamicLaw::PdGravity {
            k_p: gains("k_p", &dy.k_p)?,
            k_d: gains("k_d", &dy.k_d)?,
        },
        "pid" => DynamicLaw::Pid {
            k_p: gains("k_p", &dy.k_p)?,
            k_i: gains("k_i", &dy.k_i)?,
            k_d: gains("k_d", &dy.k_d)?,
        },
        _ => {
            // q̈_ref is derived analytically for eq. (14) as the paper writes it.
            if kin
                .path_speed
                .as_ref()
                .is_some_and(|p| *p != PathSpeedSection::Profile)
            {
                return Err((
                    "controller.kinematic.path_speed".into(),
                    "not implemented with `type = \"computed-torque\"`: its q̈_ref assumes ṡ = ṡ_d(t)"
                        .into(),
                ));
            }
            if kin.orientation.is_some() {
                return Err((
                    "controller.kinematic.orientation".into(),
                    "not implemented with `type = \"computed-torque\"`: its q̈_ref is the \
                     analytic derivative of the position task alone (docs/orientation.md)"
                        .into(),
                ));
            }
            if kin.damping.is_some() || kin.null_space.is_some() {
                return Err((
                    if kin.damping.is_some() {
                        "controller.kinematic.damping".into()
                    } else {
                        "controller.kinematic.null_space".into()
                    },
                    "not implemented with `type = \"computed-torque\"`: its q̈_ref is the \
                     analytic derivative of the undamped law without a null-space term"
                        .into(),
                ));
            }
            let friction_compensation =
                if dy.friction_viscous.is_some() || dy.friction_coulomb.is_some() {
                    let zero = ScalarOrList::Scalar(0.0);
                    let per_joint = |name: &str, v: &Option<ScalarOrList>| {
                        list(&field(name), v.as_ref().unwrap_or(&zero), n, false)
                    };
                    Some(FrictionModel {
                        viscous: per_joint("friction_viscous", &dy.friction_viscous)?,
                        coulomb: per_joint("friction_coulomb", &dy.friction_coulomb)?,
                        v_s: positive(&field("friction_v_s"), dy.friction_v_s.unwrap_or(0.01))?,
                    })
                } else if dy.friction_v_s.is_some() {
                    return Err((
                        field("friction_v_s"),
                        "only used with `friction_coulomb` or `friction_viscous`".into(),
                    ));
                } else {
                    None
                };
            DynamicLaw::ComputedTorque {
                k_p: gains("k_p", &dy.k_p)?,
                k_d: gains("k_d", &dy.k_d)?,
                friction_compensation,
            }
        }
    })
}
