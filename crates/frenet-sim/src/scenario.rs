//! Scenario files (TOML): raw serde types that refuse unknown keys, then a validated
//! [`Scenario`] with every default filled in. The format is documented in docs/scenario.md.

use std::path::{Path as FsPath, PathBuf};

use serde::{Deserialize, Serialize};

use crate::checks::{
    Field, MAX_DELAY_PERIODS, check_run_size, every_on_the_grid, non_negative, positive,
    radau5_tolerances,
};
pub use crate::checks::{MAX_SAMPLES, MAX_STEPS};
use crate::dynamic_law::dynamic_law;
pub use crate::dynamic_law::{DynamicLaw, DynamicSection, FrictionModel};
use crate::values::ScalarOrList;

/// The scenario of the paper's case study (`scenarios/paper-helix.toml`), built in so that
/// `frenet run` with no argument reproduces it.
pub const PAPER_HELIX_TOML: &str = include_str!("../../../scenarios/paper-helix.toml");

/// A scenario file as written (before validation).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name used for the default output directory; defaults to the file stem.
    pub name: Option<String>,
    /// Free text.
    pub description: Option<String>,
    /// `"paper-section-5"` when the scenario reproduces the paper's case study (its table then
    /// shows the paper's figures beside the run's); absent otherwise.
    pub reproduces: Option<String>,
    pub robot: RobotSection,
    pub path: frenet_path::PathSpec,
    pub controller: ControllerSection,
    /// The true arm, when it differs from the controller's nominal model (effects of the real loop).
    #[serde(default)]
    pub plant: PlantSection,
    /// Sensor models (sampled control only).
    #[serde(default)]
    pub sensors: SensorsSection,
    #[serde(default)]
    pub simulation: SimulationSection,
    #[serde(default)]
    pub output: OutputSection,
    /// The guards of `frenet live` and the C ABI (docs/realtime.md); unused by the simulator.
    #[serde(default)]
    pub guards: GuardsSection,
}

/// `[robot]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    /// A built-in model name (`kinova-gen3`, `kinova-gen3-vision`).
    pub model: Option<String>,
    /// A URDF file, relative to the scenario file.
    pub urdf: Option<PathBuf>,
    /// The guidance-point frame of a URDF (default: the last link).
    pub tip: Option<String>,
    /// Positions [rad or m] at which to lock URDF joints by name (`lock = { finger_joint1 =
    /// 0.02 }`); joints off the chain to the tip are locked anyway (at 0, their mimic or the
    /// nearer limit), see docs/model.md.
    pub lock: Option<std::collections::BTreeMap<String, f64>>,
    /// Rotor inertia per joint [kg·m²] (scalar or list), 0 by default.
    pub armature: Option<ScalarOrList>,
    /// Initial configuration [deg].
    pub q0_deg: Option<Vec<f64>>,
    /// Initial configuration [rad].
    pub q0: Option<Vec<f64>>,
    /// Initial joint velocities [rad/s], 0 by default.
    pub q_dot0: Option<Vec<f64>>,
}

/// `[plant]`: the arm as it really is. Off by default: the plant is the nominal model.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlantSection {
    /// A built-in model for the plant only (e.g. `kinova-gen3-vision`).
    pub model: Option<String>,
    /// A URDF for the plant only, relative to the scenario file.
    pub urdf: Option<PathBuf>,
    pub tip: Option<String>,
    /// As `robot.lock`, for the plant's URDF.
    pub lock: Option<std::collections::BTreeMap<String, f64>>,
    /// Scale every link mass and inertia of the plant.
    pub mass_scale: Option<f64>,
    /// Viscous friction b [N·m·s/rad], number or list.
    pub friction_viscous: Option<ScalarOrList>,
    /// Coulomb friction F_c [N·m], number or list.
    pub friction_coulomb: Option<ScalarOrList>,
    /// Smoothing speed v_s of the Coulomb term [rad/s], default 0.01.
    pub friction_v_s: Option<f64>,
    /// `"none"` (default), `"continuous"` (39/9 N·m on the Gen3) or `"hard"` (105/52 N·m).
    pub torque_limit: Option<String>,
}

/// `[sensors]`: what a sampled controller measures.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SensorsSection {
    /// Encoder resolution [rad], number or list; 0 = ideal.
    pub encoder_resolution: Option<ScalarOrList>,
    /// Standard deviation of the noise on q [rad].
    pub noise_q: Option<f64>,
    /// Standard deviation of the noise on q̇ [rad/s] (measured velocity only).
    pub noise_q_dot: Option<f64>,
    /// Seed of the noise, default 1.
    pub seed: Option<u64>,
    /// `"measured"` (default) or `"filtered-difference"`.
    pub velocity: Option<String>,
    /// Cutoff of the velocity filter [Hz], default 100.
    pub velocity_cutoff_hz: Option<f64>,
}

/// `[controller]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControllerSection {
    pub kinematic: KinematicSection,
    pub dynamic: DynamicSection,
    /// Constraints in the law (docs/constraints.md), off by default.
    pub constraints: Option<ConstraintsSection>,
}

/// `[controller.constraints]` (docs/constraints.md).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ConstraintsSection {
    /// Joint-velocity limits on q̇_ref by name: `"gen3"` (0.8727 rad/s per joint, Kinova's
    /// ros2_kortex joint_limits.yaml) or `"urdf"` (the model's `limit velocity`).
    pub joint_velocity: Option<String>,
    /// Joint-velocity limits on q̇_ref [rad/s]: a number or one per joint, positive.
    pub joint_velocity_limit: Option<ScalarOrList>,
    /// λ-tracking aware of `[plant] torque_limit`: no windup of e_q and K while u saturates.
    pub torque_anti_windup: Option<bool>,
}

/// The Gen3's joint speed limit in Kinova's ros2_kortex `joint_limits.yaml` [rad/s] (50°/s).
pub const GEN3_JOINT_VELOCITY_LIMIT: f64 = 0.8727;

/// `[controller.kinematic]`: eq. (14).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct KinematicSection {
    /// K_k [1/s]: scalar or 3 values.
    pub k_k: ScalarOrList,
    /// d_d [m], default 0.
    pub d_d: Option<[f64; 3]>,
    /// ḋ_d [m/s], default 0.
    pub d_dot_d: Option<[f64; 3]>,
    /// Damped least squares near singular L (off by default).
    pub damping: Option<DampingSection>,
    /// Null-space posture term (off by default).
    pub null_space: Option<NullSpaceSection>,
    /// How s advances: `{ type = "profile" }` (default) or
    /// `{ type = "error-slowdown", e_ref = 0.005 }`.
    pub path_speed: Option<PathSpeedSection>,
    /// Where P is projected onto the path: `"non-orthogonal"` (default, the paper) or
    /// `"orthogonal"` (the closest point).
    pub projection: Option<String>,
    /// The orientation task stacked under the position (docs/orientation.md), off by default:
    /// `{ goal = "full", k_o = 20.0 }` or `{ goal = "axis", along = "B", k_o = 20.0 }`.
    pub orientation: Option<OrientationSection>,
}

/// `[controller.kinematic] orientation = { … }` (docs/orientation.md).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OrientationSection {
    /// `"full"`: R → S(s)·R_0 (3 constraints); `"axis"`: the tool axis → S(s)·b (2).
    pub goal: String,
    /// k_o [1/s], a positive scalar (eq. 23).
    pub k_o: f64,
    /// full only: R_0 = Rz(yaw)·Ry(pitch)·Rx(roll) from [roll, pitch, yaw] [deg]; default: the
    /// initial relative orientation R̃(0) = S(s₀)ᵀR(q₀).
    pub rpy_deg: Option<[f64; 3]>,
    /// axis only: b, a signed SF axis: "T", "N", "B", "-T", "-N", "-B" (default "B").
    pub along: Option<String>,
    /// axis only: the tool axis t in tool coordinates (default [0, 0, 1], tool z; normalized).
    pub tool_axis: Option<[f64; 3]>,
}

/// The orientation task, as validated.
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(tag = "goal", rename_all = "kebab-case")]
pub enum OrientationSpec {
    /// R_0 as [roll, pitch, yaw] [rad], or null for R̃(0).
    Full { k_o: f64, rpy: Option<[f64; 3]> },
    /// `along` as given ("B", "-N", …), `tool_axis` unit.
    Axis {
        k_o: f64,
        along: String,
        tool_axis: [f64; 3],
    },
}

impl OrientationSpec {
    /// The controller's task.
    pub fn task(&self) -> frenet_control::OrientationTask {
        match self {
            OrientationSpec::Full { k_o, rpy } => frenet_control::OrientationTask {
                goal: frenet_control::OrientationGoal::Full {
                    r_0: rpy
                        .map(|[r, p, y]| *nalgebra::Rotation3::from_euler_angles(r, p, y).matrix()),
                },
                k_o: *k_o,
            },
            OrientationSpec::Axis {
                k_o,
                along,
                tool_axis,
            } => frenet_control::OrientationTask {
                goal: frenet_control::OrientationGoal::Axis {
                    tool_axis: (*tool_axis).into(),
                    along: sf_axis(along).expect("validated"),
                },
                k_o: *k_o,
            },
        }
    }
}

/// "T", "N", "B" with an optional sign.
fn sf_axis(text: &str) -> Option<frenet_control::SfAxis> {
    let (sign, name) = match text.strip_prefix('-') {
        Some(rest) => (-1.0, rest),
        None => (1.0, text.strip_prefix('+').unwrap_or(text)),
    };
    let index = match name {
        "T" => 0,
        "N" => 1,
        "B" => 2,
        _ => return None,
    };
    Some(frenet_control::SfAxis { index, sign })
}

/// The projection of P onto the path, as validated.
#[derive(Clone, Copy, Debug, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum ProjectionKind {
    /// s is a free state advanced by the profile (the paper).
    NonOrthogonal,
    /// The closest point: d₁ = 0, s follows from p.
    Orthogonal,
}

/// `[controller.kinematic.path_speed]`: ṡ = φ·ṡ_d(t).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum PathSpeedSection {
    /// φ = 1.
    Profile,
    /// φ = 1 / (1 + (‖e_d‖/e_ref)²), e_ref [m].
    ErrorSlowdown { e_ref: f64 },
}

/// `[controller.kinematic.damping]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DampingSection {
    /// ε [m/rad]: damping acts when σ_min(L) < ε.
    pub sigma_threshold: f64,
    /// μ_max [m/rad].
    pub mu_max: f64,
}

/// `[controller.kinematic.null_space]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NullSpaceSection {
    /// k_0 [1/s].
    pub gain: f64,
    /// Posture [deg]; or `q_posture` [rad]; default q0.
    pub q_posture_deg: Option<Vec<f64>>,
    pub q_posture: Option<Vec<f64>>,
}

/// `[simulation]`.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// [s], default 30.
    pub duration: Option<f64>,
    /// `"continuous"` (default) or `"sampled"`.
    pub control: Option<String>,
    /// `"semi-implicit"` (default), `"radau5"`, `"rk4"`.
    pub integrator: Option<String>,
    /// Fixed step [s] (semi-implicit, rk4), default 1e-3.
    pub step: Option<f64>,
    /// Relative / absolute tolerance (radau5), default 1e-6 / 1e-8.
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    /// Control rate [Hz] for `control = "sampled"`, default 1000.
    pub control_rate: Option<f64>,
    /// Plant RK4 substeps per control period for `control = "sampled"`, default 10.
    pub substeps: Option<u32>,
    /// Command delay in control periods (sampled control only), default 0.
    pub delay_periods: Option<u32>,
    /// When the run leaves the model's validity.
    #[serde(default)]
    pub limits: LimitsSection,
}

/// `[simulation.limits]`: terminations.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    /// Stop when a joint leaves its position limits (default true).
    pub stop_at_joint_limits: Option<bool>,
    /// Stop when |u_i| exceeds this multiple of the hard torque limit (default 10).
    pub torque_factor: Option<f64>,
    /// Stop when any |q̇_i| exceeds this [rad/s] (default 100).
    pub max_q_dot: Option<f64>,
    /// Stop when σ_min(L) falls below this [m/rad] (default 1e-4).
    pub min_sigma: Option<f64>,
}

/// `[guards]`: the limits of `frenet live`'s guards (frenet_rt::GuardConfig); every field
/// optional, its default then from the model (docs/realtime.md).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GuardsSection {
    /// |u_i| limit [N·m], a number or one per joint (default: the URDF effort).
    pub torque_limit: Option<ScalarOrList>,
    /// "clamp" (default) or "stop".
    pub torque_mode: Option<String>,
    /// |Δu_i| per second [N·m/s], a number or one per joint (default 1e4).
    pub torque_rate: Option<ScalarOrList>,
    /// Trip within this of a position limit [rad] (default 0.05).
    pub q_margin: Option<f64>,
    /// |q̇_i| limit [rad/s], a number or one per joint (default: the URDF velocity).
    pub q_dot_limit: Option<ScalarOrList>,
    /// ‖e_d‖ bound [m] (default 0.05).
    pub e_d_max: Option<f64>,
    /// K bound (default: the law's k_max, else 100).
    pub k_max: Option<f64>,
    /// Missed deadlines in a row (default 2) …
    pub missed_in_row: Option<u32>,
    /// … or this many (default 50) in the last `missed_window` ticks (default 1000).
    pub missed_in_window: Option<u32>,
    pub missed_window: Option<u32>,
    /// Ticks without a new state (default 20).
    pub stale_periods: Option<u32>,
    /// Largest seq jump allowed, packets lost in between (default 10).
    pub max_seq_gap: Option<u64>,
    /// The bounded stop's damping D [N·m·s/rad], a number or one per joint (default 5 / 2).
    pub stop_damping: Option<ScalarOrList>,
    /// Still below this [rad/s] (default 0.01) …
    pub still_q_dot: Option<f64>,
    /// … for this long [s] (default 0.1);
    pub still_time: Option<f64>,
    /// the hold after this long at most [s] (default 2).
    pub stop_timeout: Option<f64>,
}

/// `[guards]` validated: the lists expanded to one value per joint; `None` = the default.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct GuardsResolved {
    pub torque_limit: Option<Vec<f64>>,
    /// `Some(true)` for "stop".
    pub torque_stop: Option<bool>,
    pub torque_rate: Option<Vec<f64>>,
    pub q_margin: Option<f64>,
    pub q_dot_limit: Option<Vec<f64>>,
    pub e_d_max: Option<f64>,
    pub k_max: Option<f64>,
    pub missed_in_row: Option<u32>,
    pub missed_in_window: Option<u32>,
    pub missed_window: Option<u32>,
    pub stale_periods: Option<u32>,
    pub max_seq_gap: Option<u64>,
    pub stop_damping: Option<Vec<f64>>,
    pub still_q_dot: Option<f64>,
    pub still_time: Option<f64>,
    pub stop_timeout: Option<f64>,
}

fn guards_section(g: &GuardsSection, n: usize) -> Result<GuardsResolved, (String, String)> {
    let lst = |name: &str, v: &Option<ScalarOrList>| {
        v.as_ref()
            .map(|v| list(&format!("guards.{name}"), v, n, true))
            .transpose()
    };
    let pos = |name: &str, v: Option<f64>| {
        v.map(|x| positive(&format!("guards.{name}"), x))
            .transpose()
    };
    let count = |name: &str, v: Option<u32>| match v {
        Some(0) => Err((
            format!("guards.{name}"),
            "expected a positive whole number, found 0".to_string(),
        )),
        v => Ok(v),
    };
    let q_margin = match g.q_margin {
        Some(x) if !(x.is_finite() && x >= 0.0) => {
            return Err((
                "guards.q_margin".into(),
                format!("expected a non-negative finite number of radians, found {x}"),
            ));
        }
        v => v,
    };
    let torque_stop = match g.torque_mode.as_deref() {
        None => None,
        Some("clamp") => Some(false),
        Some("stop") => Some(true),
        Some(other) => {
            return Err((
                "guards.torque_mode".into(),
                format!("expected \"clamp\" or \"stop\", found \"{other}\""),
            ));
        }
    };
    let r = GuardsResolved {
        torque_limit: lst("torque_limit", &g.torque_limit)?,
        torque_stop,
        torque_rate: lst("torque_rate", &g.torque_rate)?,
        q_margin,
        q_dot_limit: lst("q_dot_limit", &g.q_dot_limit)?,
        e_d_max: pos("e_d_max", g.e_d_max)?,
        k_max: pos("k_max", g.k_max)?,
        missed_in_row: count("missed_in_row", g.missed_in_row)?,
        missed_in_window: count("missed_in_window", g.missed_in_window)?,
        missed_window: count("missed_window", g.missed_window)?,
        stale_periods: count("stale_periods", g.stale_periods)?,
        max_seq_gap: g.max_seq_gap,
        stop_damping: lst("stop_damping", &g.stop_damping)?,
        still_q_dot: pos("still_q_dot", g.still_q_dot)?,
        still_time: pos("still_time", g.still_time)?,
        stop_timeout: pos("stop_timeout", g.stop_timeout)?,
    };
    let (m, w) = (
        r.missed_in_window.unwrap_or(50),
        r.missed_window.unwrap_or(1000),
    );
    if m > w {
        return Err((
            "guards.missed_in_window".into(),
            format!("expected at most missed_window = {w} missed deadlines, found {m}"),
        ));
    }
    Ok(r)
}

/// `[output]`.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Sample period of the written time series [s], default 1e-3.
    pub every: Option<f64>,
    /// Write plots (default true).
    pub plots: Option<bool>,
    /// File format of the time series: "csv" (default) or "parquet".
    pub format: Option<String>,
    /// The files each figure is written as: a non-empty list of "svg" and "png" (default
    /// ["svg"]).
    pub figures: Option<Vec<String>>,
}

/// An error in a scenario: the file, the field and what was expected.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {field}: {message}")]
pub struct ScenarioError {
    /// The scenario file (or `<built-in paper case>`).
    pub file: String,
    /// The dotted field path, e.g. `controller.dynamic.k_p[3]`.
    pub field: String,
    pub message: String,
}

/// How the controller is timed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "type")]
pub enum ControlMode {
    /// Continuous-time law evaluated inside the integrator (the paper's simulation).
    Continuous,
    /// Law evaluated at `rate` [Hz] and held (zero-order hold); plant integrated by RK4 substeps.
    Sampled { rate: f64, substeps: u32 },
}

/// The integrator of a continuous-time run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "type")]
pub enum IntegratorKind {
    /// Velocity feedback taken at the end of the step (first order, stable at 1 ms on the stiff loop).
    SemiImplicit { step: f64 },
    /// Radau IIA (order 5), adaptive with step-doubling error control.
    Radau5 { rtol: f64, atol: f64 },
    /// Classical explicit RK4 with a fixed step (non-stiff models only).
    Rk4 { step: f64 },
}

/// Termination thresholds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Limits {
    pub stop_at_joint_limits: bool,
    pub torque_factor: f64,
    pub max_q_dot: f64,
    pub min_sigma: f64,
}

/// A validated scenario with every default resolved. Serialized into summary.json.
#[derive(Clone, Debug, Serialize)]
pub struct Scenario {
    pub(crate) name: String,
    pub(crate) description: String,
    /// What it reproduces (`"paper-section-5"`), if it says so.
    pub(crate) reproduces: Option<String>,
    /// The file it came from, if any.
    pub(crate) source: Option<PathBuf>,
    /// The robot: a built-in name or a URDF path (resolved).
    pub(crate) robot: String,
    pub(crate) tip: Option<String>,
    pub(crate) armature: Vec<f64>,
    /// q0 [rad].
    pub(crate) q0: Vec<f64>,
    /// q̇(0) [rad/s].
    pub(crate) q_dot0: Vec<f64>,
    pub(crate) path: frenet_path::PathSpec,
    pub(crate) k_k: [f64; 3],
    pub(crate) d_d: [f64; 3],
    pub(crate) d_dot_d: [f64; 3],
    pub(crate) damping: Option<DampingSection>,
    /// How s advances (`profile` unless set).
    pub(crate) path_speed: PathSpeedSection,
    /// Where P is projected onto the path.
    pub(crate) projection: ProjectionKind,
    /// k_0 and q_posture [rad].
    pub(crate) null_space: Option<(f64, Vec<f64>)>,
    /// The orientation task, if on.
    pub(crate) orientation: Option<OrientationSpec>,
    /// Joint-velocity limits on q̇_ref [rad/s], if on.
    pub(crate) joint_velocity_limit: Option<Vec<f64>>,
    /// The λ-tracking anti-windup against the plant's torque limits, if on.
    pub(crate) torque_anti_windup: bool,
    /// `[guards]`, validated.
    pub(crate) guards: GuardsResolved,
    /// The joint-space law of `[controller.dynamic]`.
    pub(crate) dynamic: DynamicLaw,
    pub(crate) duration: f64,
    pub(crate) control: ControlMode,
    pub(crate) integrator: IntegratorKind,
    pub(crate) limits: Limits,
    pub(crate) every: f64,
    pub(crate) plots: bool,
    /// `[output] figures`: "svg" and/or "png", each once, in the file's order.
    pub(crate) figures: Vec<String>,
    /// `[output] format`: timeseries.csv or timeseries.parquet.
    pub(crate) output_format: crate::output::TimeseriesFormat,
    /// The plant, as resolved.
    pub(crate) plant: PlantResolved,
    /// Sensor models (sampled control only).
    pub(crate) sensors: Option<SensorsResolved>,
    /// Command delay [control periods].
    pub(crate) delay_periods: usize,
    /// The controller's nominal model (kinematics), built at validation (not serialized).
    #[serde(skip)]
    pub(crate) model: frenet_robot::Model,
    /// The plant's model (dynamics): the nominal one unless `[plant]` says otherwise.
    #[serde(skip)]
    pub(crate) plant_model: frenet_robot::Model,
    #[serde(skip)]
    pub(crate) path_built: std::sync::Arc<frenet_path::Path>,
    /// What the checks before simulating warn of, each naming the file and the field
    /// (preflight.rs); printed by `frenet run`.
    #[serde(skip)]
    pub(crate) warnings: Vec<String>,
}

/// The plant as resolved.
#[derive(Clone, Debug, Serialize)]
pub struct PlantResolved {
    /// `"nominal"` or the plant's model name / URDF path.
    pub robot: String,
    pub mass_scale: f64,
    pub friction: Option<crate::effects::Friction>,
    pub saturation: Option<crate::effects::Saturation>,
}

/// Sensors as resolved.
#[derive(Clone, Debug, Serialize)]
pub struct SensorsResolved {
    pub encoder_resolution: Vec<f64>,
    pub noise_q: f64,
    pub noise_q_dot: f64,
    pub seed: u64,
    pub velocity: crate::effects::VelocitySource,
}

/// The termination thresholds of the paper's defaults.
impl Default for Limits {
    fn default() -> Self {
        Limits {
            stop_at_joint_limits: true,
            torque_factor: 10.0,
            max_q_dot: 100.0,
            min_sigma: 1e-4,
        }
    }
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn from_file(file: &FsPath) -> Result<Scenario, ScenarioError> {
        Scenario::from_file_with(file, &[])
    }

    /// Reads a scenario file, applies `overrides` (see [`crate::overrides`]) and validates it.
    pub fn from_file_with(
        file: &FsPath,
        overrides: &[crate::overrides::Override],
    ) -> Result<Scenario, ScenarioError> {
        let shown = file.display().to_string();
        let text = std::fs::read_to_string(file).map_err(|e| ScenarioError {
            file: shown.clone(),
            field: "(file)".into(),
            message: format!("cannot read: {e}"),
        })?;
        let stem = file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".into());
        Scenario::from_toml_with(&text, &shown, &stem, file.parent(), overrides)
    }

    /// The built-in paper case with `overrides` applied.
    pub fn paper_with(overrides: &[crate::overrides::Override]) -> Result<Scenario, ScenarioError> {
        Scenario::from_toml_with(
            PAPER_HELIX_TOML,
            "<built-in paper case>",
            "paper-helix",
            None,
            overrides,
        )
    }

    /// The built-in paper case.
    pub fn paper() -> Scenario {
        Scenario::from_toml(
            PAPER_HELIX_TOML,
            "<built-in paper case>",
            "paper-helix",
            None,
        )
        .expect("the built-in paper scenario is valid")
    }

    /// Parses and validates TOML text. `file` is used in messages, `stem` as the default name,
    /// `base_dir` to resolve a relative `robot.urdf`.
    pub fn from_toml(
        text: &str,
        file: &str,
        stem: &str,
        base_dir: Option<&FsPath>,
    ) -> Result<Scenario, ScenarioError> {
        Scenario::from_toml_with(text, file, stem, base_dir, &[])
    }

    /// [`Scenario::from_toml`] with `overrides` applied to the document before validation. An
    /// error in an overridden field says so.
    pub fn from_toml_with(
        text: &str,
        file: &str,
        stem: &str,
        base_dir: Option<&FsPath>,
        overrides: &[crate::overrides::Override],
    ) -> Result<Scenario, ScenarioError> {
        let err = |field: &str, message: String| ScenarioError {
            file: file.to_string(),
            field: field.to_string(),
            message,
        };
        let mut doc: toml::Table =
            toml::from_str(text).map_err(|e| err("(syntax)", e.to_string().trim().to_string()))?;
        for o in overrides {
            o.apply(&mut doc)
                .map_err(|m| err(&o.field(), format!("{m} ({})", o.source)))?;
        }
        // Which override, if any, set the field an error names.
        let blame = |field: &str, message: String| -> String {
            match overrides.iter().rev().find(|o| {
                let f = o.field();
                field == f
                    || field.starts_with(&format!("{f}."))
                    || field.starts_with(&format!("{f}["))
            }) {
                Some(o) => format!("{message} (set by {})", o.source),
                None => message,
            }
        };
        let raw: ScenarioFile =
            serde_path_to_error::deserialize(toml::Value::Table(doc)).map_err(|e| {
                // serde_path_to_error names the document itself ".".
                let field = match e.path().to_string() {
                    root if root == "." => "(top level)".to_string(),
                    path => path,
                };
                let message = frenet_path::error::plain_serde_message(e.into_inner().message());
                err(&field, blame(&field, message))
            })?;
        resolve(raw, file, stem, base_dir).map_err(|mut e| {
            e.message = blame(&e.field, std::mem::take(&mut e.message));
            e
        })
    }

    // Read access to the validated values. There are no setters: a changed value goes through
    // the override grammar and validation again (`from_file_with`, `--set`, `Scenario::set`).

    /// The scenario's name (its file stem unless `name` says otherwise).
    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn description(&self) -> &str {
        &self.description
    }
    /// What it reproduces (`"paper-section-5"`), if it says so.
    pub fn reproduces(&self) -> Option<&str> {
        self.reproduces.as_deref()
    }
    /// The file it came from, if any.
    pub fn source(&self) -> Option<&FsPath> {
        self.source.as_deref()
    }
    /// The robot: a built-in name or a URDF path (resolved).
    pub fn robot(&self) -> &str {
        &self.robot
    }
    pub fn tip(&self) -> Option<&str> {
        self.tip.as_deref()
    }
    /// Rotor inertia added to each joint [kg·m²].
    pub fn armature(&self) -> &[f64] {
        &self.armature
    }
    /// q(0) [rad].
    pub fn q0(&self) -> &[f64] {
        &self.q0
    }
    /// q̇(0) [rad/s].
    pub fn q_dot0(&self) -> &[f64] {
        &self.q_dot0
    }
    /// The `[path]` section as validated.
    pub fn path(&self) -> &frenet_path::PathSpec {
        &self.path
    }
    /// K_k of eq. (14), per Serret–Frenet axis.
    pub fn k_k(&self) -> [f64; 3] {
        self.k_k
    }
    /// d_d [m].
    pub fn d_d(&self) -> [f64; 3] {
        self.d_d
    }
    /// ḋ_d [m/s].
    pub fn d_dot_d(&self) -> [f64; 3] {
        self.d_dot_d
    }
    pub fn damping(&self) -> Option<&DampingSection> {
        self.damping.as_ref()
    }
    /// How s advances (`profile` unless set).
    pub fn path_speed(&self) -> &PathSpeedSection {
        &self.path_speed
    }
    /// Where P is projected onto the path.
    pub fn projection(&self) -> ProjectionKind {
        self.projection
    }
    /// k_0 and q_posture [rad] of the null-space term, if on.
    pub fn null_space(&self) -> Option<(f64, &[f64])> {
        self.null_space.as_ref().map(|(k0, q)| (*k0, q.as_slice()))
    }
    /// The orientation task of `[controller.kinematic] orientation`, if on.
    pub fn orientation(&self) -> Option<&OrientationSpec> {
        self.orientation.as_ref()
    }
    /// The joint-velocity limits on q̇_ref of `[controller.constraints]` [rad/s], if on.
    pub fn joint_velocity_limit(&self) -> Option<&[f64]> {
        self.joint_velocity_limit.as_deref()
    }
    /// The joint-space law of `[controller.dynamic]`.
    pub fn dynamic(&self) -> &DynamicLaw {
        &self.dynamic
    }
    /// Simulated time [s].
    pub fn duration(&self) -> f64 {
        self.duration
    }
    pub fn control(&self) -> ControlMode {
        self.control
    }
    pub fn integrator(&self) -> IntegratorKind {
        self.integrator
    }
    /// Termination thresholds.
    /// `[guards]` (for `frenet live` and the C ABI), validated; `None` fields take the defaults.
    pub fn guards(&self) -> &GuardsResolved {
        &self.guards
    }

    pub fn limits(&self) -> Limits {
        self.limits
    }
    /// Output sample interval [s].
    pub fn every(&self) -> f64 {
        self.every
    }
    /// Whether `frenet run` draws figures.
    pub fn plots(&self) -> bool {
        self.plots
    }
    /// `[output] format`: timeseries.csv or timeseries.parquet.
    /// `[output] figures`: the files each figure is written as ("svg", "png").
    pub fn figures(&self) -> &[String] {
        &self.figures
    }

    pub fn output_format(&self) -> crate::output::TimeseriesFormat {
        self.output_format
    }
    /// The plant, as resolved.
    pub fn plant(&self) -> &PlantResolved {
        &self.plant
    }
    /// Sensor models (sampled control only).
    pub fn sensors(&self) -> Option<&SensorsResolved> {
        self.sensors.as_ref()
    }
    /// Command delay [control periods].
    pub fn delay_periods(&self) -> usize {
        self.delay_periods
    }
    /// What the checks before simulating warn of (preflight.rs), each naming the file and the field.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.q0.len()
    }

    /// The controller's nominal model.
    pub fn model(&self) -> &frenet_robot::Model {
        &self.model
    }

    /// The plant's model.
    pub fn plant_model(&self) -> &frenet_robot::Model {
        &self.plant_model
    }

    /// The path as built (curve, speed profile, validation report).
    pub fn built_path(&self) -> &std::sync::Arc<frenet_path::Path> {
        &self.path_built
    }

    /// The kinematic stage of `[controller.kinematic]` (eq. 14 with its options), which every
    /// cascade law holds; also for a law written elsewhere (a Python callback, an example).
    pub fn kinematic_stage(&self) -> frenet_control::KinematicStage {
        let n = self.n();
        let kinematic = frenet_control::KinematicStage::new(
            frenet_control::KinematicController {
                k_k: self.k_k.into(),
                damping: self.damping.as_ref().map(|d| frenet_control::Damping {
                    sigma_threshold: d.sigma_threshold,
                    mu_max: d.mu_max,
                }),
                null_space: self.null_space.as_ref().map(|(gain, posture)| {
                    frenet_control::NullSpace {
                        gain: *gain,
                        q_posture: nalgebra::DVector::from_column_slice(posture),
                    }
                }),
            },
            self.d_d.into(),
            self.d_dot_d.into(),
            n,
        )
        .with_path_speed(match self.path_speed {
            PathSpeedSection::Profile => frenet_control::PathSpeedLaw::Profile,
            PathSpeedSection::ErrorSlowdown { e_ref } => {
                frenet_control::PathSpeedLaw::ErrorSlowdown { e_ref }
            }
        })
        .with_projection(match self.projection {
            ProjectionKind::NonOrthogonal => frenet_control::Projection::NonOrthogonal,
            ProjectionKind::Orthogonal => frenet_control::Projection::Orthogonal,
        });
        let kinematic = match &self.orientation {
            Some(o) => kinematic.with_orientation(o.task()),
            None => kinematic,
        };
        match &self.joint_velocity_limit {
            Some(l) => kinematic.with_velocity_limit(nalgebra::DVector::from_column_slice(l)),
            None => kinematic,
        }
    }

    /// The controller the scenario describes.
    pub fn controller(&self) -> Box<dyn frenet_control::Controller> {
        let anti_windup = match (&self.plant.saturation, self.torque_anti_windup) {
            (Some(sat), true) => Some(sat.limit.as_slice()),
            _ => None,
        };
        self.dynamic.controller(self.kinematic_stage(), anti_windup)
    }

    /// The simulation the scenario describes, ready to [`crate::Simulation::run`].
    pub fn simulation(&self) -> crate::Simulation {
        self.simulation_with(self.controller())
            .expect("a validated scenario builds (its parts were checked at load)")
    }

    /// The scenario's simulation with another controller in place of its own law (the same
    /// model, path, plant, effects and integrator). Refused when `controller` does not fit the
    /// model (its joint count).
    pub fn simulation_with(
        &self,
        controller: Box<dyn frenet_control::Controller>,
    ) -> Result<crate::Simulation, crate::simulation::BuildError> {
        let n = self.n();
        let mut b =
            crate::SimulationBuilder::new(self.model.clone(), self.path_built.clone(), controller)
                .q0(&self.q0)
                .q_dot0(&self.q_dot0)
                .settings(crate::simulation::RunSettings {
                    duration: self.duration,
                    every: self.every,
                    limits: self.limits,
                });
        if self.plant.robot != "nominal" || self.plant.mass_scale != 1.0 {
            b = b.plant_model(self.plant_model.clone());
        }
        if let Some(f) = &self.plant.friction {
            b = b.friction(f.clone());
        }
        if let Some(sat) = &self.plant.saturation {
            b = b.saturation(sat.clone());
        }
        b = match self.control {
            ControlMode::Sampled { rate, substeps } => {
                let mut b = b.sampled(rate, substeps).delay_periods(self.delay_periods);
                if let Some(s) = &self.sensors {
                    b = b.sensors(crate::effects::Sensors::new(
                        n,
                        s.encoder_resolution.clone(),
                        s.noise_q,
                        s.noise_q_dot,
                        s.velocity,
                        s.seed,
                    ));
                }
                b
            }
            ControlMode::Continuous => b.continuous(self.integrator),
        };
        b.build()
    }
}

fn check_finite(x: f64) -> Result<f64, String> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("expected a finite number, found {x}"))
    }
}

pub(crate) fn list(
    field: &str,
    v: &ScalarOrList,
    n: usize,
    must_be_positive: bool,
) -> Result<Vec<f64>, (String, String)> {
    let values = v.expand(n).map_err(|m| (field.to_string(), m))?;
    let listed = matches!(v, ScalarOrList::List(_));
    for (i, x) in values.iter().enumerate() {
        let f = if listed {
            format!("{field}[{i}]")
        } else {
            field.to_string()
        };
        let checked = if must_be_positive {
            positive(&f, *x).map(|_| ())
        } else if !x.is_finite() || *x < 0.0 {
            Err((
                f,
                format!("expected a non-negative finite number, found {x}"),
            ))
        } else {
            Ok(())
        };
        // List positions count from 0, joints from 1: say which joint (or path axis) it is.
        checked.map_err(|(f, m)| {
            if listed {
                (f, format!("{}: {m}", position_name(field, i)))
            } else {
                (f, m)
            }
        })?;
    }
    Ok(values)
}

fn joint_vector(
    field: &str,
    v: &[f64],
    n: usize,
    scale: f64,
) -> Result<Vec<f64>, (String, String)> {
    if v.len() != n {
        return Err((
            field.to_string(),
            format!("expected {n} values (one per joint), found {}", v.len()),
        ));
    }
    v.iter()
        .enumerate()
        .map(|(i, x)| {
            check_finite(*x)
                .map(|x| x * scale)
                .map_err(|m| (format!("{field}[{i}]"), format!("joint {}: {m}", i + 1)))
        })
        .collect()
}

/// What list position i of `field` is: "joint i+1", or the path axis of a per-axis gain.
fn position_name(field: &str, i: usize) -> String {
    if field.ends_with("k_k") {
        format!("axis {} (T, N, B)", ["T", "N", "B"].get(i).unwrap_or(&"?"))
    } else {
        format!("joint {}", i + 1)
    }
}

fn resolve(
    raw: ScenarioFile,
    file: &str,
    stem: &str,
    base_dir: Option<&FsPath>,
) -> Result<Scenario, ScenarioError> {
    let name = raw.name.clone().unwrap_or_else(|| stem.to_string());
    // The name makes the default result directory: refused first if it cannot (result_name.rs).
    crate::result_name::result_dir_name(&name).map_err(|message| ScenarioError {
        file: file.to_string(),
        field: if raw.name.is_some() {
            "name"
        } else {
            "name (the file stem)"
        }
        .to_string(),
        message,
    })?;
    let r = resolve_inner(&raw, base_dir);
    let mut scenario = r.map_err(|(field, message)| ScenarioError {
        file: file.to_string(),
        field,
        message,
    })?;
    scenario.name = name;
    scenario.reproduces =
        crate::reproduces::check(raw.reproduces.as_deref()).map_err(|message| ScenarioError {
            file: file.to_string(),
            field: "reproduces".into(),
            message,
        })?;
    scenario.source = base_dir.map(|d| d.join(format!("{stem}.toml")));
    scenario.warnings = crate::preflight::check(&raw, &scenario, file)?;
    Ok(scenario)
}

/// `[controller.constraints]` joint_velocity / joint_velocity_limit, validated.
fn joint_velocity_limits(
    c: &ConstraintsSection,
    model: &frenet_robot::Model,
    dynamic: &DynamicLaw,
    n: usize,
) -> Result<Option<Vec<f64>>, Field> {
    let field = |name: &str| format!("controller.constraints.{name}");
    let limits = match (&c.joint_velocity, &c.joint_velocity_limit) {
        (None, None) => return Ok(None),
        (Some(_), Some(_)) => {
            return Err((
                field("joint_velocity"),
                "give either `joint_velocity` or `joint_velocity_limit`, not both".into(),
            ));
        }
        (None, Some(v)) => list(&field("joint_velocity_limit"), v, n, true)?,
        (Some(name), None) => match name.as_str() {
            "gen3" => vec![GEN3_JOINT_VELOCITY_LIMIT; n],
            "urdf" => {
                let mut v = Vec::with_capacity(n);
                for j in model.joints() {
                    match j.velocity_limit {
                        Some(l) if l.is_finite() && l > 0.0 => v.push(l),
                        _ => {
                            return Err((
                                field("joint_velocity"),
                                format!(
                                    "\"urdf\": joint {} has no positive velocity limit in the model",
                                    j.name
                                ),
                            ));
                        }
                    }
                }
                v
            }
            other => {
                return Err((
                    field("joint_velocity"),
                    format!("expected \"gen3\" or \"urdf\", found {other:?}"),
                ));
            }
        },
    };
    if matches!(dynamic, DynamicLaw::ComputedTorque { .. }) {
        return Err((
            field("joint_velocity"),
            "not implemented with `type = \"computed-torque\"`: its q̈_ref is the derivative of \
             the unscaled q̇_ref (docs/constraints.md)"
                .into(),
        ));
    }
    Ok(Some(limits))
}

/// `[controller.kinematic] orientation`, validated.
fn orientation_spec(o: &OrientationSection) -> Result<OrientationSpec, Field> {
    let at = |name: &str| format!("controller.kinematic.orientation.{name}");
    let k_o = positive(&at("k_o"), o.k_o)?;
    let only = |name: &str, given: bool, goal: &str| -> Result<(), Field> {
        if given {
            Err((at(name), format!("only with `goal = \"{goal}\"`")))
        } else {
            Ok(())
        }
    };
    match o.goal.as_str() {
        "full" => {
            only("along", o.along.is_some(), "axis")?;
            only("tool_axis", o.tool_axis.is_some(), "axis")?;
            let rpy = match o.rpy_deg {
                None => None,
                Some(v) => {
                    for (i, x) in v.iter().enumerate() {
                        check_finite(*x).map_err(|m| (format!("{}[{i}]", at("rpy_deg")), m))?;
                    }
                    Some(v.map(f64::to_radians))
                }
            };
            Ok(OrientationSpec::Full { k_o, rpy })
        }
        "axis" => {
            only("rpy_deg", o.rpy_deg.is_some(), "full")?;
            let along = o.along.clone().unwrap_or_else(|| "B".into());
            if sf_axis(&along).is_none() {
                return Err((
                    at("along"),
                    format!(
                        "expected one of \"T\", \"N\", \"B\", \"-T\", \"-N\", \"-B\", found {along:?}"
                    ),
                ));
            }
            let t = o.tool_axis.unwrap_or([0.0, 0.0, 1.0]);
            let norm = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
            if !(norm.is_finite() && norm > 1e-9) {
                return Err((
                    at("tool_axis"),
                    format!("expected a finite nonzero vector, found {t:?}"),
                ));
            }
            Ok(OrientationSpec::Axis {
                k_o,
                along,
                tool_axis: t.map(|x| x / norm),
            })
        }
        other => Err((
            at("goal"),
            format!("expected \"full\" or \"axis\", found {other:?}"),
        )),
    }
}

/// The `[controller.dynamic]` section of one `type`: its fields present and valid, the fields
/// of other types refused.
/// The loader's options for `lock = { name = position }`.
fn urdf_options(
    lock: &Option<std::collections::BTreeMap<String, f64>>,
) -> frenet_robot::UrdfOptions {
    let mut o = frenet_robot::UrdfOptions::new();
    for (name, &q) in lock.iter().flatten() {
        o = o.lock(name, q);
    }
    o
}

fn resolve_inner(raw: &ScenarioFile, base_dir: Option<&FsPath>) -> Result<Scenario, Field> {
    let f = |field: &str, m: String| (field.to_string(), m);
    // [robot]
    let rb = &raw.robot;
    let (mut model, robot_name) = match (&rb.model, &rb.urdf) {
        (Some(_), Some(_)) => {
            return Err(f("robot", "give either `model` or `urdf`, not both".into()));
        }
        (None, None) => {
            return Err(f(
                "robot",
                "expected `model = \"kinova-gen3\"` or `urdf = \"file.urdf\"`".into(),
            ));
        }
        (Some(name), None) => {
            if rb.tip.is_some() {
                return Err(f(
                    "robot.tip",
                    "only used with `urdf`; the built-in models fix their tip frame".into(),
                ));
            }
            if rb.lock.is_some() {
                return Err(f(
                    "robot.lock",
                    "only used with `urdf`; the built-in models have no joints to lock".into(),
                ));
            }
            let m =
                frenet_robot::Model::builtin(name).map_err(|e| f("robot.model", e.to_string()))?;
            (m, name.clone())
        }
        (None, Some(urdf)) => {
            let full = match base_dir {
                Some(d) if urdf.is_relative() => d.join(urdf),
                _ => urdf.clone(),
            };
            let m = frenet_robot::Model::from_urdf_file_with(
                &full,
                rb.tip.as_deref(),
                &urdf_options(&rb.lock),
            )
            .map_err(|e| {
                f(
                    if rb.lock.is_some() {
                        "robot.lock"
                    } else {
                        "robot.urdf"
                    },
                    e.to_string(),
                )
            })?;
            (m, full.display().to_string())
        }
    };
    let n = model.nq();
    let armature = match &rb.armature {
        Some(a) => list("robot.armature", a, n, false)?,
        None => vec![0.0; n],
    };
    model
        .set_armature(&armature)
        .map_err(|e| f("robot.armature", e.to_string()))?;
    let q0 = match (&rb.q0_deg, &rb.q0) {
        (Some(_), Some(_)) => {
            return Err(f("robot", "give either `q0_deg` or `q0`, not both".into()));
        }
        (None, None) => {
            return Err(f(
                "robot.q0_deg",
                format!(
                    "missing: the initial configuration ({n} values, degrees), or `q0` in radians"
                ),
            ));
        }
        (Some(v), None) => joint_vector("robot.q0_deg", v, n, std::f64::consts::PI / 180.0)?,
        (None, Some(v)) => joint_vector("robot.q0", v, n, 1.0)?,
    };
    let q_dot0 = match &rb.q_dot0 {
        Some(v) => joint_vector("robot.q_dot0", v, n, 1.0)?,
        None => vec![0.0; n],
    };
    // [path]
    // The path error's own field (`path.waypoints[3]`), so that it is named once.
    let path = raw.path.build().map_err(|e| {
        let field = if e.field().is_empty() {
            "path"
        } else {
            e.field()
        };
        (field.to_string(), e.detail())
    })?;
    // [controller]
    let kin = &raw.controller.kinematic;
    let k_k_v = list("controller.kinematic.k_k", &kin.k_k, 3, true)?;
    let k_k = [k_k_v[0], k_k_v[1], k_k_v[2]];
    let vec3 = |field: &str, v: Option<[f64; 3]>| -> Result<[f64; 3], Field> {
        let v = v.unwrap_or([0.0; 3]);
        for (i, x) in v.iter().enumerate() {
            check_finite(*x).map_err(|m| (format!("{field}[{i}]"), m))?;
        }
        Ok(v)
    };
    let d_d = vec3("controller.kinematic.d_d", kin.d_d)?;
    let d_dot_d = vec3("controller.kinematic.d_dot_d", kin.d_dot_d)?;
    if let Some(d) = &kin.damping {
        positive(
            "controller.kinematic.damping.sigma_threshold",
            d.sigma_threshold,
        )?;
        positive("controller.kinematic.damping.mu_max", d.mu_max)?;
    }
    let null_space = match &kin.null_space {
        None => None,
        Some(ns) => {
            positive("controller.kinematic.null_space.gain", ns.gain)?;
            let posture = match (&ns.q_posture_deg, &ns.q_posture) {
                (Some(_), Some(_)) => {
                    return Err(f(
                        "controller.kinematic.null_space",
                        "give either `q_posture_deg` or `q_posture`".into(),
                    ));
                }
                (Some(v), None) => joint_vector(
                    "controller.kinematic.null_space.q_posture_deg",
                    v,
                    n,
                    std::f64::consts::PI / 180.0,
                )?,
                (None, Some(v)) => {
                    joint_vector("controller.kinematic.null_space.q_posture", v, n, 1.0)?
                }
                (None, None) => q0.clone(),
            };
            Some((ns.gain, posture))
        }
    };
    let orientation = match &kin.orientation {
        None => None,
        Some(o) => Some(orientation_spec(o)?),
    };
    let path_speed = match &kin.path_speed {
        None => PathSpeedSection::Profile,
        Some(PathSpeedSection::ErrorSlowdown { e_ref }) => PathSpeedSection::ErrorSlowdown {
            e_ref: positive("controller.kinematic.path_speed.e_ref", *e_ref)?,
        },
        Some(p) => p.clone(),
    };
    let projection = match kin.projection.as_deref().unwrap_or("non-orthogonal") {
        "non-orthogonal" => ProjectionKind::NonOrthogonal,
        "orthogonal" => ProjectionKind::Orthogonal,
        other => {
            return Err(f(
                "controller.kinematic.projection",
                format!("expected \"non-orthogonal\" or \"orthogonal\", found \"{other}\""),
            ));
        }
    };
    let dynamic = dynamic_law(&raw.controller.dynamic, kin, n)?;
    let joint_velocity_limit = match &raw.controller.constraints {
        None => None,
        Some(c) => joint_velocity_limits(c, &model, &dynamic, n)?,
    };
    let torque_anti_windup = raw
        .controller
        .constraints
        .as_ref()
        .and_then(|c| c.torque_anti_windup)
        .unwrap_or(false);
    if torque_anti_windup {
        let field = "controller.constraints.torque_anti_windup";
        if !matches!(dynamic, DynamicLaw::LambdaTracking { .. }) {
            return Err((
                field.into(),
                "not implemented for this law: only `type = \"lambda-tracking\"` has it \
                 (docs/constraints.md)"
                    .into(),
            ));
        }
        if raw.plant.torque_limit.as_deref().unwrap_or("none") == "none" {
            return Err((
                field.into(),
                "needs `[plant] torque_limit = \"continuous\"` or `\"hard\"`: the limits it \
                 respects"
                    .into(),
            ));
        }
    }
    // [simulation]
    let sim = &raw.simulation;
    let duration = positive("simulation.duration", sim.duration.unwrap_or(30.0))?;
    let step = positive("simulation.step", sim.step.unwrap_or(1e-3))?;
    let control = match sim.control.as_deref().unwrap_or("continuous") {
        "continuous" => {
            if sim.control_rate.is_some() || sim.substeps.is_some() {
                return Err(f(
                    "simulation.control_rate",
                    "only used with `control = \"sampled\"`".into(),
                ));
            }
            ControlMode::Continuous
        }
        "sampled" => {
            let rate = positive(
                "simulation.control_rate",
                sim.control_rate.unwrap_or(1000.0),
            )?;
            let substeps = sim.substeps.unwrap_or(10);
            if substeps == 0 {
                return Err(f("simulation.substeps", "expected at least 1".into()));
            }
            ControlMode::Sampled { rate, substeps }
        }
        other => {
            return Err(f(
                "simulation.control",
                format!("expected \"continuous\" or \"sampled\", found \"{other}\""),
            ));
        }
    };
    // `step` is the fixed step of the continuous-control methods only: refused where it would be
    // ignored, so that summary.json never records a step that was not used.
    if sim.step.is_some() {
        if matches!(control, ControlMode::Sampled { .. }) {
            return Err(f(
                "simulation.step",
                "not used with `control = \"sampled\"`: the plant step is 1 / (control_rate · \
                 substeps); remove it (with --set, replace the whole table: --set \
                 'simulation={ control = \"sampled\", duration = 30.0 }')"
                    .into(),
            ));
        }
        if sim.integrator.as_deref() == Some("radau5") {
            return Err(f(
                "simulation.step",
                "not used with `integrator = \"radau5\"`, which chooses its steps from rtol and \
                 atol; remove it (with --set, replace the whole table: --set \
                 'simulation={ integrator = \"radau5\", duration = 30.0 }')"
                    .into(),
            ));
        }
    }
    let integrator = match (sim.integrator.as_deref(), control) {
        (_, ControlMode::Sampled { rate, substeps })
            if matches!(sim.integrator.as_deref(), None | Some("rk4")) =>
        {
            IntegratorKind::Rk4 {
                step: 1.0 / (rate * f64::from(substeps)),
            }
        }
        (Some("rk4"), _) => IntegratorKind::Rk4 { step },
        (Some(other), ControlMode::Sampled { .. }) => {
            return Err(f(
                "simulation.integrator",
                format!(
                    "a sampled controller integrates the plant with \"rk4\" substeps, found \"{other}\""
                ),
            ));
        }
        (None | Some("semi-implicit"), _) => IntegratorKind::SemiImplicit { step },
        (Some("radau5"), _) => {
            let (rtol, atol) = (sim.rtol.unwrap_or(1e-6), sim.atol.unwrap_or(1e-8));
            radau5_tolerances(("simulation.rtol", rtol), ("simulation.atol", atol))?;
            IntegratorKind::Radau5 { rtol, atol }
        }
        (Some(other), _) => {
            return Err(f(
                "simulation.integrator",
                format!("expected \"semi-implicit\", \"radau5\" or \"rk4\", found \"{other}\""),
            ));
        }
    };
    if !matches!(integrator, IntegratorKind::Radau5 { .. })
        && (sim.rtol.is_some() || sim.atol.is_some())
    {
        return Err(f(
            "simulation.rtol",
            "tolerances are only used with `integrator = \"radau5\"`".into(),
        ));
    }
    if step > duration {
        return Err(f(
            "simulation.step",
            format!("the step {step} s is longer than the duration {duration} s"),
        ));
    }
    let lim = &sim.limits;
    let limits = Limits {
        stop_at_joint_limits: lim.stop_at_joint_limits.unwrap_or(true),
        torque_factor: positive(
            "simulation.limits.torque_factor",
            lim.torque_factor.unwrap_or(10.0),
        )?,
        max_q_dot: positive(
            "simulation.limits.max_q_dot",
            lim.max_q_dot.unwrap_or(100.0),
        )?,
        min_sigma: positive("simulation.limits.min_sigma", lim.min_sigma.unwrap_or(1e-4))?,
    };
    let guards = guards_section(&raw.guards, n)?;
    // [output]
    let every = positive("output.every", raw.output.every.unwrap_or(1e-3))?;
    if every > duration {
        return Err(f(
            "output.every",
            format!("the sample period {every} s is longer than the duration {duration} s"),
        ));
    }
    check_run_size(duration, control, integrator, every)?;
    let output_format = match raw.output.format.as_deref() {
        None => crate::output::TimeseriesFormat::Csv,
        Some(name) => crate::output::TimeseriesFormat::parse(name).ok_or_else(|| {
            f(
                "output.format",
                format!("expected \"csv\" or \"parquet\", found \"{name}\""),
            )
        })?,
    };
    let figures = match &raw.output.figures {
        None => vec!["svg".to_string()],
        Some(list) => {
            if list.is_empty() {
                return Err(f(
                    "output.figures",
                    "expected a non-empty list of \"svg\" and \"png\" (no figures: `plots = false`)"
                        .into(),
                ));
            }
            for (k, name) in list.iter().enumerate() {
                if name != "svg" && name != "png" {
                    return Err(f(
                        &format!("output.figures[{k}]"),
                        format!(
                            "expected \"svg\" or \"png\", found \"{}\"",
                            name.escape_debug()
                        ),
                    ));
                }
                if list[..k].contains(name) {
                    return Err(f(
                        &format!("output.figures[{k}]"),
                        format!("\"{name}\" is listed twice"),
                    ));
                }
            }
            list.clone()
        }
    };
    // [plant]
    let pl = &raw.plant;
    if pl.lock.is_some() && pl.urdf.is_none() {
        return Err(f("plant.lock", "only used with `plant.urdf`".into()));
    }
    let (mut plant_model, plant_robot) = match (&pl.model, &pl.urdf) {
        (Some(_), Some(_)) => {
            return Err(f("plant", "give either `model` or `urdf`, not both".into()));
        }
        (None, None) => {
            if pl.tip.is_some() {
                return Err(f("plant.tip", "only used with `plant.urdf`".into()));
            }

            (model.clone(), "nominal".to_string())
        }
        (Some(name), None) => (
            frenet_robot::Model::builtin(name).map_err(|e| f("plant.model", e.to_string()))?,
            name.clone(),
        ),
        (None, Some(urdf)) => {
            let full = match base_dir {
                Some(d) if urdf.is_relative() => d.join(urdf),
                _ => urdf.clone(),
            };
            let m = frenet_robot::Model::from_urdf_file_with(
                &full,
                pl.tip.as_deref(),
                &urdf_options(&pl.lock),
            )
            .map_err(|e| {
                f(
                    if pl.lock.is_some() {
                        "plant.lock"
                    } else {
                        "plant.urdf"
                    },
                    e.to_string(),
                )
            })?;
            (m, full.display().to_string())
        }
    };
    if plant_model.nq() != n {
        return Err(f(
            if pl.model.is_some() {
                "plant.model"
            } else {
                "plant.urdf"
            },
            format!(
                "the plant has {} joints, the robot has {n}",
                plant_model.nq()
            ),
        ));
    }
    plant_model
        .set_armature(&armature)
        .map_err(|e| f("robot.armature", e.to_string()))?;
    let mass_scale = positive("plant.mass_scale", pl.mass_scale.unwrap_or(1.0))?;
    if mass_scale != 1.0 {
        plant_model
            .scale_inertias(mass_scale)
            .map_err(|e| f("plant.mass_scale", e.to_string()))?;
    }
    let friction = if pl.friction_viscous.is_some() || pl.friction_coulomb.is_some() {
        let zero = ScalarOrList::Scalar(0.0);
        Some(crate::effects::Friction {
            viscous: list(
                "plant.friction_viscous",
                pl.friction_viscous.as_ref().unwrap_or(&zero),
                n,
                false,
            )?,
            coulomb: list(
                "plant.friction_coulomb",
                pl.friction_coulomb.as_ref().unwrap_or(&zero),
                n,
                false,
            )?,
            v_s: positive("plant.friction_v_s", pl.friction_v_s.unwrap_or(0.01))?,
        })
    } else {
        if pl.friction_v_s.is_some() {
            return Err(f(
                "plant.friction_v_s",
                "only used with `friction_coulomb` or `friction_viscous`".into(),
            ));
        }
        None
    };
    let saturation = match pl.torque_limit.as_deref().unwrap_or("none") {
        "none" => None,
        kind @ ("continuous" | "hard") => {
            let mut limit = Vec::with_capacity(n);
            for (i, j) in plant_model.joints().iter().enumerate() {
                let l = if kind == "hard" {
                    j.effort_limit_hard
                } else {
                    j.effort_limit
                };
                match l {
                    Some(l) if l > 0.0 => limit.push(l),
                    _ => {
                        return Err(f(
                            "plant.torque_limit",
                            format!(
                                "joint {} ('{}') has no {kind} torque limit in its model",
                                i + 1,
                                j.name
                            ),
                        ));
                    }
                }
            }
            Some(crate::effects::Saturation {
                limit,
                kind: kind.to_string(),
            })
        }
        other => {
            return Err(f(
                "plant.torque_limit",
                format!("expected \"none\", \"continuous\" or \"hard\", found \"{other}\""),
            ));
        }
    };
    // [sensors] and the delay: a sampled controller only.
    let se = &raw.sensors;
    let sampled = matches!(control, ControlMode::Sampled { .. });
    let sensors = if *se == SensorsSection::default() {
        None
    } else {
        if !sampled {
            return Err(f(
                "sensors",
                "sensor models need `simulation.control = \"sampled\"`".into(),
            ));
        }
        let nonneg = |field: &str, x: Option<f64>| non_negative(field, x.unwrap_or(0.0));
        let velocity = match se.velocity.as_deref().unwrap_or("measured") {
            "measured" => {
                if se.velocity_cutoff_hz.is_some() {
                    return Err(f(
                        "sensors.velocity_cutoff_hz",
                        "only used with `velocity = \"filtered-difference\"`".into(),
                    ));
                }
                crate::effects::VelocitySource::Measured
            }
            "filtered-difference" => {
                if se.noise_q_dot.is_some() {
                    return Err(f("sensors.noise_q_dot", "q̇ is estimated from q with `filtered-difference`: put the noise on `noise_q`".into()));
                }
                crate::effects::VelocitySource::FilteredDifference {
                    cutoff_hz: positive(
                        "sensors.velocity_cutoff_hz",
                        se.velocity_cutoff_hz.unwrap_or(100.0),
                    )?,
                }
            }
            other => {
                return Err(f(
                    "sensors.velocity",
                    format!("expected \"measured\" or \"filtered-difference\", found \"{other}\""),
                ));
            }
        };
        Some(SensorsResolved {
            encoder_resolution: match &se.encoder_resolution {
                Some(r) => list("sensors.encoder_resolution", r, n, false)?,
                None => vec![0.0; n],
            },
            noise_q: nonneg("sensors.noise_q", se.noise_q)?,
            noise_q_dot: nonneg("sensors.noise_q_dot", se.noise_q_dot)?,
            seed: se.seed.unwrap_or(1),
            velocity,
        })
    };
    let delay_periods = sim.delay_periods.unwrap_or(0) as usize;
    if delay_periods > 0 && !sampled {
        return Err(f(
            "simulation.delay_periods",
            "a command delay needs `simulation.control = \"sampled\"`".into(),
        ));
    }
    if delay_periods > MAX_DELAY_PERIODS {
        return Err(f(
            "simulation.delay_periods",
            format!("expected at most {MAX_DELAY_PERIODS} periods, found {delay_periods}"),
        ));
    }
    // Samples fall on steps (or control periods) so that recorded values are computed, not interpolated.
    let base = match (control, integrator) {
        (ControlMode::Sampled { rate, .. }, _) => Some(("simulation.control_rate", 1.0 / rate)),
        (_, IntegratorKind::SemiImplicit { step } | IntegratorKind::Rk4 { step }) => {
            Some(("simulation.step", step))
        }
        _ => None,
    };
    every_on_the_grid("output.every", every, base)?;
    let scenario = Scenario {
        name: String::new(),
        description: raw.description.clone().unwrap_or_default(),
        reproduces: None,
        source: None,
        robot: robot_name,
        tip: rb.tip.clone(),
        armature,
        q0,
        q_dot0,
        path: raw.path.clone(),
        k_k,
        d_d,
        d_dot_d,
        damping: kin.damping.clone(),
        path_speed,
        projection,
        null_space,
        orientation,
        joint_velocity_limit,
        torque_anti_windup,
        guards,
        dynamic,
        duration,
        control,
        integrator,
        limits,
        every,
        plots: raw.output.plots.unwrap_or(true),
        figures,
        output_format,
        plant: PlantResolved {
            robot: plant_robot,
            mass_scale,
            friction,
            saturation,
        },
        sensors,
        delay_periods,
        model,
        plant_model,
        path_built: std::sync::Arc::new(path),
        warnings: Vec::new(),
    };
    Ok(scenario)
}
