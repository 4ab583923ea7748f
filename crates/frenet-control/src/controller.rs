//! The interface every control law implements, so that the simulator, the benchmarks, a log
//! replay and (later) a real arm's 1 kHz loop drive any law the same way.
//!
//! One control period, as a caller runs it:
//! 1. fill a [`ControlInput`] from borrowed data (time, path frame, measured q and q̇, p, J_v,
//!    the model terms the law asked for in [`Controller::needs`], and the law's own states);
//! 2. [`Controller::tick`] fills the caller-owned [`ControlOutput`] (u, e_d, σ_min, the state
//!    derivatives, the named signals, a [`Status`]) without allocating;
//! 3. either integrate the states' derivatives with the plant (continuous-time simulation), or
//!    call [`Controller::advance`] with the measured time step (sampled control, a real loop);
//! 4. a stiff integrator may ask for the velocity feedback ∂u/∂q̇ with
//!    [`Controller::velocity_feedback`] to take that term implicitly.
//!
//! The law's states (e_q, K for λ-tracking) live with the caller (in the simulator's state
//! vector), so that any integrator can advance them; the law only declares how many there are,
//! their names and their initial values.

use frenet_math::frame::Frame;
use nalgebra::DMatrix;

use crate::math::{Mat3, Mat3xN, Vec3, VecN};
use crate::projection::Projection;

/// The model quantities a law needs at each tick, computed by the caller on the controller's
/// nominal model at the measured (q, q̇).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Needs {
    /// M(q), eq. (8).
    pub mass_matrix: bool,
    /// n(q, q̇) = C(q, q̇)q̇ + g(q), eq. (8).
    pub bias: bool,
    /// g(q) alone.
    pub gravity: bool,
    /// J̇_v(q, q̇) (3×n) and J̇_v q̇, the time derivative of eq. (7) along the motion.
    pub j_v_dot: bool,
    /// s̈_d(t) and the path's κ′(s), τ′(s) ([`PathRates`]).
    pub path_rates: bool,
    /// The tool rotation R(q) and the angular Jacobian J_ω(q) ([`ControlInput::r`],
    /// [`ControlInput::j_w`]): laws with an orientation task. Without it the caller skips them
    /// (the position-only tick does not pay for the rotation) and passes `None`.
    pub orientation: bool,
}

impl Needs {
    /// What either `self` or `other` needs.
    pub fn union(self, other: Needs) -> Needs {
        Needs {
            mass_matrix: self.mass_matrix | other.mass_matrix,
            bias: self.bias | other.bias,
            gravity: self.gravity | other.gravity,
            j_v_dot: self.j_v_dot | other.j_v_dot,
            path_rates: self.path_rates | other.path_rates,
            orientation: self.orientation | other.orientation,
        }
    }
}

/// The model quantities of [`Needs`], each present when it was asked for.
#[derive(Clone, Copy, Debug, Default)]
pub struct ModelTerms<'a> {
    /// M(q) (n×n, both triangles).
    pub m: Option<&'a DMatrix<f64>>,
    /// n(q, q̇) = C q̇ + g [N·m].
    pub nle: Option<&'a VecN>,
    /// g(q) [N·m].
    pub g: Option<&'a VecN>,
    /// J̇_v [m/(rad·s)] (3×n).
    pub j_v_dot: Option<&'a Mat3xN>,
}

/// Rates of the path and of its speed profile, for laws that differentiate eq. (14) in time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PathRates {
    /// s̈_d(t) [m/s²].
    pub s_ddot_d: f64,
    /// dκ/ds [1/m²].
    pub kappa_s: f64,
    /// dτ/ds [1/m²].
    pub tau_s: f64,
}

/// Borrowed inputs of one tick.
#[derive(Clone, Copy, Debug)]
pub struct ControlInput<'a> {
    /// Time [s].
    pub t: f64,
    /// The path parameter s [m] (arc length).
    pub s: f64,
    /// ṡ_d(t), the speed profile's path speed [m/s].
    pub s_dot_d: f64,
    /// The Serret–Frenet frame at s.
    pub frame: &'a Frame,
    /// q [rad] (measured).
    pub q: &'a [f64],
    /// q̇ [rad/s] (measured or estimated).
    pub q_dot: &'a [f64],
    /// The guidance point p = k(q) [m], eq. (5).
    pub p: &'a Vec3,
    /// J_v(q), 3×n, eq. (7).
    pub j_v: &'a Mat3xN,
    /// R(q): the tool frame's axes in base coordinates (docs/orientation.md), when
    /// [`Needs::orientation`].
    pub r: Option<&'a Mat3>,
    /// J_ω(q), 3×n: ω = J_ω q̇ in base axes (rows 3..6 of the frame Jacobian, eq. 6), when
    /// [`Needs::orientation`].
    pub j_w: Option<&'a Mat3xN>,
    /// The model terms of [`Controller::needs`].
    pub model: ModelTerms<'a>,
    /// The path's rates, when [`Needs::path_rates`].
    pub path_rates: Option<&'a PathRates>,
    /// The law's own states, in the order of [`Controller::state_names`].
    pub states: &'a [f64],
}

/// Whether the law could be evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    /// The task Jacobian could not be inverted: u is the law's safe fallback (zero reference
    /// velocity), and the caller should stop.
    Singular,
}

/// Caller-owned outputs of one tick, allocated once with [`ControlOutput::for_controller`].
#[derive(Clone, Debug)]
pub struct ControlOutput {
    /// The joint torques u [N·m].
    pub u: VecN,
    /// The path error e_d = d − d_d in the Serret–Frenet frame [m].
    pub e_d: Vec3,
    /// σ_min of the task Jacobian the law inverts (L for eq. 14) [m/rad]; ∞ when it inverts
    /// none.
    pub sigma_min: f64,
    /// φ ≥ 0: the path parameter advances at ṡ = φ·ṡ_d(t) (1 for the open-loop profile).
    pub s_dot_factor: f64,
    /// The time derivatives of the law's states.
    pub state_dot: Vec<f64>,
    /// The values of [`Controller::signals`], group after group.
    pub signals: Vec<f64>,
    pub status: Status,
}

impl ControlOutput {
    /// Buffers sized for `c`.
    pub fn for_controller(c: &dyn Controller) -> Self {
        let n = c.joints();
        ControlOutput {
            u: VecN::zeros(n),
            e_d: Vec3::zeros(),
            sigma_min: f64::INFINITY,
            s_dot_factor: 1.0,
            state_dot: vec![0.0; c.state_names().len()],
            signals: vec![0.0; signal_width(&c.signals(), n)],
            status: Status::Ok,
        }
    }
}

/// A named output of a law: one value, or one per joint (columns `name1..namen`).
#[derive(Clone, Debug, PartialEq)]
pub struct Signal {
    pub name: String,
    pub per_joint: bool,
    /// Unit, e.g. "rad/s" ("1" for a pure number).
    pub unit: String,
    /// What it is, for tables and figure titles.
    pub about: String,
    /// The bound |value_i| ≤ bound_i the law claims in the limit (the paper's ±2λ/K_d band on
    /// ė_q, the dead zone λ of ‖E‖), one per value; drawn on figures and measured in metrics.
    pub bound: Option<Vec<f64>>,
    /// It depends on the law's integrated states (e_q, K, ‖E‖ of λ-tracking), so a replay of a
    /// recorded robot log, which has no such states, cannot recompute it.
    pub stateful: bool,
}

impl Signal {
    /// A signal without a bound.
    pub fn new(name: &str, per_joint: bool, unit: &str, about: &str) -> Signal {
        Signal {
            name: name.into(),
            per_joint,
            unit: unit.into(),
            about: about.into(),
            bound: None,
            stateful: false,
        }
    }

    /// Marks it as depending on the law's integrated states.
    pub fn stateful(mut self) -> Signal {
        self.stateful = true;
        self
    }

    /// With the law's bound.
    pub fn with_bound(mut self, bound: Vec<f64>) -> Signal {
        self.bound = Some(bound);
        self
    }

    /// Number of values for an n-joint arm.
    pub fn width(&self, n: usize) -> usize {
        if self.per_joint { n } else { 1 }
    }

    /// Its column names: `name1..namen` or `name`.
    pub fn columns(&self, n: usize) -> Vec<String> {
        if self.per_joint {
            (1..=n).map(|i| format!("{}{i}", self.name)).collect()
        } else {
            vec![self.name.clone()]
        }
    }
}

/// Total number of values of `signals` for an n-joint arm.
pub fn signal_width(signals: &[Signal], n: usize) -> usize {
    signals.iter().map(|s| s.width(n)).sum()
}

/// How u depends on the measured q̇ at the last tick, for a step that takes the stiff velocity
/// feedback implicitly: u = u_rest − D·q̇ with D = −∂u/∂q̇ (D = K·K_d for λ-tracking).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FeedbackKind {
    /// u does not depend on q̇ (or the law does not say): everything explicit, u_rest = u.
    None,
    /// D is diagonal, in `d`.
    Diagonal,
    /// D is a full n×n matrix, in `d_full` (e.g. M·K_d for computed torque: not symmetric).
    Full,
}

/// Buffers the law fills in [`Controller::velocity_feedback`], allocated once.
#[derive(Clone, Debug)]
pub struct VelocityFeedback {
    pub kind: FeedbackKind,
    /// The diagonal of D [N·m·s/rad].
    pub d: VecN,
    /// D as a full matrix [N·m·s/rad].
    pub d_full: DMatrix<f64>,
    /// u_rest = u + D·q̇: the torque with the velocity feedback taken out [N·m].
    pub u_rest: VecN,
}

impl VelocityFeedback {
    pub fn new(n: usize) -> Self {
        VelocityFeedback {
            kind: FeedbackKind::None,
            d: VecN::zeros(n),
            d_full: DMatrix::zeros(n, n),
            u_rest: VecN::zeros(n),
        }
    }
}

/// A control law. Implementations allocate nothing in `tick`, `advance` and
/// `velocity_feedback` (checked for every built-in law by the simulator's allocation tests).
///
/// `Any` lets the simulator recognize the built-in [`crate::Cascade`] and call it statically.
pub trait Controller: std::any::Any + Send + std::fmt::Debug {
    /// The law's name as in scenario files (e.g. "lambda-tracking").
    fn name(&self) -> &str;

    /// The number of joints n it controls.
    fn joints(&self) -> usize;

    /// The model terms it needs at each tick (none by default).
    fn needs(&self) -> Needs {
        Needs::default()
    }

    /// Where the caller must project the guidance point onto the path: the frame in
    /// [`ControlInput::frame`] is at the state's s (non-orthogonal, the default) or at the
    /// closest point (orthogonal, see [`crate::projection`]).
    fn projection(&self) -> Projection {
        Projection::NonOrthogonal
    }

    /// The names of its own states (their number is the length).
    fn state_names(&self) -> Vec<String>;

    /// The orientation goal of its kinematic stage, if it has one (docs/orientation.md).
    fn orientation_goal(&self) -> Option<&crate::orientation::OrientationGoal> {
        None
    }

    /// Tells the law the tool's orientation relative to the path frame at the start,
    /// R̃(0) = S(s₀)ᵀR(q₀), for a goal whose R_0 is "the initial one". Default: nothing.
    fn set_initial_relative_orientation(&mut self, r_rel: &Mat3) {
        let _ = r_rel;
    }

    /// The states at t = 0 into `states`.
    fn initial_states(&self, states: &mut [f64]);

    /// Its named outputs, in the order `tick` writes them into `ControlOutput::signals`.
    fn signals(&self) -> Vec<Signal>;

    /// One evaluation: fills every field of `out`. Allocation-free.
    fn tick(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput);

    /// The discrete update of the states over the measured step `dt` after a tick (sampled
    /// control, a real-time loop, the semi-implicit step). `q_dot_end` is the joint velocity at
    /// the end of the step when the caller knows it (the semi-implicit step: laws that integrate
    /// a velocity error use it so that the integral stays consistent with q, which advances
    /// with the same velocity); otherwise the tick's values are held over `dt`.
    /// By default: explicit Euler on `out.state_dot`.
    fn advance(
        &mut self,
        out: &ControlOutput,
        states: &mut [f64],
        dt: f64,
        q_dot_end: Option<&[f64]>,
    ) {
        let _ = q_dot_end;
        for (x, dx) in states.iter_mut().zip(&out.state_dot) {
            *x += dt * dx;
        }
    }

    /// ∂u/∂q̇ at the last tick (see [`VelocityFeedback`]). By default the law declares none:
    /// everything is explicit.
    fn velocity_feedback(&self, states: &[f64], out: &ControlOutput, fb: &mut VelocityFeedback) {
        let _ = states;
        fb.kind = FeedbackKind::None;
        fb.u_rest.copy_from(&out.u);
    }
}
