//! `PathSpec`: the contents of a `[path]` TOML table, with exact field paths in errors.
//!
//! Deserialization goes through a flat table with every key of every curve type
//! (`deny_unknown_fields`), whose values are checked by small newtypes so that an error is
//! reported at its own field (`path.b`, `path.waypoints[3]`); the combination (which keys
//! belong to which `type`) is checked afterwards.

use std::collections::BTreeMap;

use serde::{Deserialize, Deserializer, Serialize};

use crate::helix::Handedness;
use crate::profile::ProfileSpec;
use crate::spline::{EndCondition, Knots};
use crate::validate::DEFAULT_KAPPA_MIN;

/// The whole `[path]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawPath", into = "RawPath")]
pub struct PathSpec {
    /// The curve before placement.
    pub curve: CurveSpec,
    /// Where the curve is put in the base frame.
    pub placement: Placement,
    /// Validation threshold on κ [1/m] (default 1e-6).
    pub kappa_min: f64,
    /// `[path.profile]` (default: constant ṡ = 0.25 m/s).
    pub profile: ProfileSpec,
}

/// The curve of each `type`.
#[derive(Clone, Debug, PartialEq)]
pub enum CurveSpec {
    /// `type = "helix"`, eq. (19).
    Helix {
        /// Radius a [m].
        a: f64,
        /// Pitch parameter b [m] (rise per radian of turn).
        b: f64,
        /// Winding direction (default right).
        handedness: Handedness,
        /// First arc length [m] (default 0).
        s_start: f64,
    },
    /// `type = "circle"` in the xy-plane.
    Circle {
        /// Radius [m].
        radius: f64,
        /// First arc length [m] (default 0).
        s_start: f64,
    },
    /// `type = "formula"`.
    Formula {
        /// x(t) [m].
        x: String,
        /// y(t) [m].
        y: String,
        /// z(t) [m].
        z: String,
        /// Parameter range start.
        t0: f64,
        /// Parameter range end (> t0).
        t1: f64,
        /// Named constants usable in the formulas.
        params: BTreeMap<String, f64>,
    },
    /// `type = "spline"`.
    Spline {
        /// Points to interpolate [m].
        waypoints: Vec<[f64; 3]>,
        /// End conditions (default natural).
        end_condition: EndCondition,
        /// Tangent direction at the first waypoint (clamped only).
        start_tangent: Option<[f64; 3]>,
        /// Tangent direction at the last waypoint (clamped only).
        end_tangent: Option<[f64; 3]>,
        /// Knot spacing (default chord).
        parametrization: Knots,
    },
}

/// Rigid placement r_base = R·r + origin.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Placement {
    /// Translation [m].
    pub origin: [f64; 3],
    /// Rotation R = Rz(yaw)·Ry(pitch)·Rx(roll).
    pub rotation: Rotation,
}

/// The rotation of a placement, kept in the unit it was written in.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Rotation {
    /// No rotation.
    #[default]
    Identity,
    /// `rpy_deg = [roll, pitch, yaw]` [deg].
    RpyDeg([f64; 3]),
    /// `rpy = [roll, pitch, yaw]` [rad].
    Rpy([f64; 3]),
}

impl Rotation {
    /// [roll, pitch, yaw] [rad].
    pub fn rpy_rad(&self) -> [f64; 3] {
        match *self {
            Rotation::Identity => [0.0; 3],
            Rotation::RpyDeg(d) => d.map(f64::to_radians),
            Rotation::Rpy(r) => r,
        }
    }
}

impl Placement {
    /// Whether this is the identity placement.
    pub fn is_identity(&self) -> bool {
        self.origin == [0.0; 3] && self.rotation.rpy_rad() == [0.0; 3]
    }
}

/// A finite number.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(transparent)]
struct Finite(f64);

impl<'de> Deserialize<'de> for Finite {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = f64::deserialize(d)?;
        if v.is_finite() {
            Ok(Finite(v))
        } else {
            Err(serde::de::Error::custom(format!(
                "expected a finite number, got {v}"
            )))
        }
    }
}

/// A finite positive number.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(transparent)]
struct Positive(f64);

impl<'de> Deserialize<'de> for Positive {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = f64::deserialize(d)?;
        if v.is_finite() && v > 0.0 {
            Ok(Positive(v))
        } else {
            Err(serde::de::Error::custom(format!(
                "expected a positive number, got {v}"
            )))
        }
    }
}

/// Three finite numbers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(transparent)]
struct Vec3F([f64; 3]);

impl<'de> Deserialize<'de> for Vec3F {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = <[f64; 3]>::deserialize(d)?;
        if v.iter().all(|x| x.is_finite()) {
            Ok(Vec3F(v))
        } else {
            Err(serde::de::Error::custom(format!(
                "expected three finite numbers [x, y, z], got {v:?}"
            )))
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum CurveType {
    Helix,
    Circle,
    Formula,
    Spline,
}

impl CurveType {
    fn name(self) -> &'static str {
        match self {
            CurveType::Helix => "helix",
            CurveType::Circle => "circle",
            CurveType::Formula => "formula",
            CurveType::Spline => "spline",
        }
    }
}

/// The flat `[path]` table as written.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPath {
    #[serde(rename = "type")]
    kind: CurveType,
    #[serde(skip_serializing_if = "Option::is_none")]
    a: Option<Positive>,
    #[serde(skip_serializing_if = "Option::is_none")]
    b: Option<Positive>,
    #[serde(skip_serializing_if = "Option::is_none")]
    handedness: Option<Handedness>,
    #[serde(skip_serializing_if = "Option::is_none")]
    radius: Option<Positive>,
    #[serde(skip_serializing_if = "Option::is_none")]
    s_start: Option<Finite>,
    #[serde(skip_serializing_if = "Option::is_none")]
    x: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    y: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    z: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    t0: Option<Finite>,
    #[serde(skip_serializing_if = "Option::is_none")]
    t1: Option<Finite>,
    #[serde(skip_serializing_if = "Option::is_none")]
    params: Option<BTreeMap<String, Finite>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    waypoints: Option<Vec<Vec3F>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    end_condition: Option<EndCondition>,
    #[serde(skip_serializing_if = "Option::is_none")]
    start_tangent: Option<Vec3F>,
    #[serde(skip_serializing_if = "Option::is_none")]
    end_tangent: Option<Vec3F>,
    #[serde(skip_serializing_if = "Option::is_none")]
    parametrization: Option<Knots>,
    #[serde(skip_serializing_if = "Option::is_none")]
    origin: Option<Vec3F>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rpy_deg: Option<Vec3F>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rpy: Option<Vec3F>,
    #[serde(skip_serializing_if = "Option::is_none")]
    kappa_min: Option<Positive>,
    #[serde(skip_serializing_if = "Option::is_none")]
    profile: Option<ProfileSpec>,
}

impl RawPath {
    /// The curve-specific keys that are present.
    fn present(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        let mut add = |on: bool, k: &'static str| {
            if on {
                v.push(k)
            }
        };
        add(self.a.is_some(), "a");
        add(self.b.is_some(), "b");
        add(self.handedness.is_some(), "handedness");
        add(self.radius.is_some(), "radius");
        add(self.s_start.is_some(), "s_start");
        add(self.x.is_some(), "x");
        add(self.y.is_some(), "y");
        add(self.z.is_some(), "z");
        add(self.t0.is_some(), "t0");
        add(self.t1.is_some(), "t1");
        add(self.params.is_some(), "params");
        add(self.waypoints.is_some(), "waypoints");
        add(self.end_condition.is_some(), "end_condition");
        add(self.start_tangent.is_some(), "start_tangent");
        add(self.end_tangent.is_some(), "end_tangent");
        add(self.parametrization.is_some(), "parametrization");
        v
    }
}

fn allowed(kind: CurveType) -> &'static [&'static str] {
    match kind {
        CurveType::Helix => &["a", "b", "handedness", "s_start"],
        CurveType::Circle => &["radius", "s_start"],
        CurveType::Formula => &["x", "y", "z", "t0", "t1", "params"],
        CurveType::Spline => &[
            "waypoints",
            "end_condition",
            "start_tangent",
            "end_tangent",
            "parametrization",
        ],
    }
}

fn need<T>(v: Option<T>, key: &str, kind: CurveType) -> Result<T, String> {
    v.ok_or_else(|| {
        format!(
            "missing field `{key}` (required by type = \"{}\")",
            kind.name()
        )
    })
}

impl TryFrom<RawPath> for PathSpec {
    type Error = String;

    fn try_from(r: RawPath) -> Result<PathSpec, String> {
        let kind = r.kind;
        let ok = allowed(kind);
        if let Some(k) = r.present().into_iter().find(|k| !ok.contains(k)) {
            return Err(format!(
                "field `{k}` is not used by type = \"{}\" (its fields: {}; and for every type: \
                 origin, rpy_deg or rpy, kappa_min, profile)",
                kind.name(),
                ok.join(", ")
            ));
        }
        let curve = match kind {
            CurveType::Helix => CurveSpec::Helix {
                a: need(r.a, "a", kind)?.0,
                b: need(r.b, "b", kind)?.0,
                handedness: r.handedness.unwrap_or_default(),
                s_start: r.s_start.map_or(0.0, |f| f.0),
            },
            CurveType::Circle => CurveSpec::Circle {
                radius: need(r.radius, "radius", kind)?.0,
                s_start: r.s_start.map_or(0.0, |f| f.0),
            },
            CurveType::Formula => CurveSpec::Formula {
                x: need(r.x, "x", kind)?,
                y: need(r.y, "y", kind)?,
                z: need(r.z, "z", kind)?,
                t0: need(r.t0, "t0", kind)?.0,
                t1: need(r.t1, "t1", kind)?.0,
                params: r
                    .params
                    .unwrap_or_default()
                    .into_iter()
                    .map(|(k, v)| (k, v.0))
                    .collect(),
            },
            CurveType::Spline => CurveSpec::Spline {
                waypoints: need(r.waypoints, "waypoints", kind)?
                    .into_iter()
                    .map(|v| v.0)
                    .collect(),
                end_condition: r.end_condition.unwrap_or_default(),
                start_tangent: r.start_tangent.map(|v| v.0),
                end_tangent: r.end_tangent.map(|v| v.0),
                parametrization: r.parametrization.unwrap_or_default(),
            },
        };
        let rotation = match (r.rpy_deg, r.rpy) {
            (Some(_), Some(_)) => {
                return Err("give either `rpy_deg` [deg] or `rpy` [rad], not both".into());
            }
            (Some(d), None) => Rotation::RpyDeg(d.0),
            (None, Some(x)) => Rotation::Rpy(x.0),
            (None, None) => Rotation::Identity,
        };
        Ok(PathSpec {
            curve,
            placement: Placement {
                origin: r.origin.map_or([0.0; 3], |v| v.0),
                rotation,
            },
            kappa_min: r.kappa_min.map_or(DEFAULT_KAPPA_MIN, |p| p.0),
            profile: r.profile.unwrap_or_default(),
        })
    }
}

impl From<PathSpec> for RawPath {
    fn from(p: PathSpec) -> RawPath {
        let mut r = RawPath {
            kind: CurveType::Helix,
            a: None,
            b: None,
            handedness: None,
            radius: None,
            s_start: None,
            x: None,
            y: None,
            z: None,
            t0: None,
            t1: None,
            params: None,
            waypoints: None,
            end_condition: None,
            start_tangent: None,
            end_tangent: None,
            parametrization: None,
            origin: (p.placement.origin != [0.0; 3]).then_some(Vec3F(p.placement.origin)),
            rpy_deg: None,
            rpy: None,
            kappa_min: Some(Positive(p.kappa_min)),
            profile: Some(p.profile),
        };
        match p.placement.rotation {
            Rotation::Identity => {}
            Rotation::RpyDeg(d) => r.rpy_deg = Some(Vec3F(d)),
            Rotation::Rpy(x) => r.rpy = Some(Vec3F(x)),
        }
        match p.curve {
            CurveSpec::Helix {
                a,
                b,
                handedness,
                s_start,
            } => {
                r.a = Some(Positive(a));
                r.b = Some(Positive(b));
                r.handedness = Some(handedness);
                r.s_start = Some(Finite(s_start));
            }
            CurveSpec::Circle { radius, s_start } => {
                r.kind = CurveType::Circle;
                r.radius = Some(Positive(radius));
                r.s_start = Some(Finite(s_start));
            }
            CurveSpec::Formula {
                x,
                y,
                z,
                t0,
                t1,
                params,
            } => {
                r.kind = CurveType::Formula;
                r.x = Some(x);
                r.y = Some(y);
                r.z = Some(z);
                r.t0 = Some(Finite(t0));
                r.t1 = Some(Finite(t1));
                r.params = Some(params.into_iter().map(|(k, v)| (k, Finite(v))).collect());
            }
            CurveSpec::Spline {
                waypoints,
                end_condition,
                start_tangent,
                end_tangent,
                parametrization,
            } => {
                r.kind = CurveType::Spline;
                r.waypoints = Some(waypoints.into_iter().map(Vec3F).collect());
                r.end_condition = Some(end_condition);
                r.start_tangent = start_tangent.map(Vec3F);
                r.end_tangent = end_tangent.map(Vec3F);
                r.parametrization = Some(parametrization);
            }
        }
        r
    }
}

impl PathSpec {
    /// The paper's helix, eq. (19): a = 0.5 m, b = 0.05 m, right-handed, s from 0, with the
    /// default profile ṡ = 0.25 m/s.
    pub fn paper_helix() -> PathSpec {
        PathSpec {
            curve: CurveSpec::Helix {
                a: 0.5,
                b: 0.05,
                handedness: Handedness::Right,
                s_start: 0.0,
            },
            placement: Placement::default(),
            kappa_min: DEFAULT_KAPPA_MIN,
            profile: ProfileSpec::default(),
        }
    }
}
