//! The guards on every state and command, each with a named stop reason, and the bounded
//! stop: joint damping plus the nominal model's gravity compensation, itself clamped to the
//! torque limit and the torque rate, held until the arm is still, then the arm's own hold.

use frenet_robot::Model;

/// Why a live run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// The scenario's duration ran out.
    Completed,
    /// SIGINT (Ctrl-C) or the caller's stop flag.
    Interrupted,
    NonFiniteState,
    NonFiniteCommand,
    /// |u_i| above the torque limit with `torque_mode = stop`.
    TorqueLimit,
    /// |u_i(k) − u_i(k−1)| above the torque-rate limit.
    TorqueRate,
    /// q_i within the margin of its position limit.
    JointPosition,
    /// |q̇_i| above its velocity limit.
    JointVelocity,
    /// ‖e_d‖ above its bound.
    PathError,
    /// The adaptive gain K above k_max.
    GainK,
    /// N missed deadlines in a row, or M in the window.
    MissedDeadlines,
    /// No new state packet for `stale_periods` ticks (or none at all at the start).
    StaleState,
    /// A jump in the state's sequence numbers larger than `max_seq_gap`.
    SequenceGap,
    /// The law found its task Jacobian singular.
    Singular,
    /// The log queue was full: the writer thread fell behind (the row of that tick is lost;
    /// every earlier one is written).
    LogOverflow,
}

impl StopReason {
    pub fn as_str(self) -> &'static str {
        match self {
            StopReason::Completed => "completed",
            StopReason::Interrupted => "interrupted",
            StopReason::NonFiniteState => "non-finite-state",
            StopReason::NonFiniteCommand => "non-finite-command",
            StopReason::TorqueLimit => "torque-limit",
            StopReason::TorqueRate => "torque-rate",
            StopReason::JointPosition => "joint-position",
            StopReason::JointVelocity => "joint-velocity",
            StopReason::PathError => "path-error",
            StopReason::GainK => "gain-k",
            StopReason::MissedDeadlines => "missed-deadlines",
            StopReason::StaleState => "stale-state",
            StopReason::SequenceGap => "sequence-gap",
            StopReason::Singular => "singular",
            StopReason::LogOverflow => "log-overflow",
        }
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A guard's trip: what, when, where, by how much (no allocation: built inside the loop).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trip {
    pub reason: StopReason,
    /// The tick it tripped at.
    pub tick: u64,
    /// The loop's time [s].
    pub t: f64,
    /// The joint (0-based), when one joint tripped it.
    pub joint: Option<usize>,
    /// The offending value and the limit it broke (NaN where there is none).
    pub value: f64,
    pub limit: f64,
}

impl std::fmt::Display for Trip {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} at t = {:.6} s (tick {})",
            self.reason, self.t, self.tick
        )?;
        if let Some(j) = self.joint {
            write!(f, ", joint {}", j + 1)?;
        }
        if !self.value.is_nan() || !self.limit.is_nan() {
            write!(f, ": {} against the limit {}", self.value, self.limit)?;
        }
        Ok(())
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TorqueLimitMode {
    /// Clamp each joint's command to ±limit and go on.
    Clamp,
    /// Trip `torque-limit`.
    Stop,
}

/// The limits the guards enforce. [`GuardConfig::for_model`] fills them from the model.
#[derive(Clone, Debug, PartialEq)]
pub struct GuardConfig {
    /// |u_i| ≤ torque_limit_i [N·m].
    pub torque_limit: Vec<f64>,
    pub torque_mode: TorqueLimitMode,
    /// |Δu_i| per second [N·m/s] between consecutive commands, over the measured time between
    /// them (checked from the second command; the bounded stop keeps to it per period).
    pub torque_rate: Vec<f64>,
    /// Position limits [rad] (±∞ for a continuous joint).
    pub q_lower: Vec<f64>,
    pub q_upper: Vec<f64>,
    /// Trip when q_i comes within this of a limit [rad].
    pub q_margin: f64,
    /// |q̇_i| ≤ q_dot_limit_i [rad/s].
    pub q_dot_limit: Vec<f64>,
    /// ‖e_d‖ ≤ e_d_max [m].
    pub e_d_max: f64,
    /// K ≤ k_max (a law with a state named K).
    pub k_max: f64,
    /// Trip after this many missed deadlines in a row …
    pub missed_in_row: u32,
    /// … or this many in the last `missed_window` ticks.
    pub missed_in_window: u32,
    pub missed_window: u32,
    /// Trip after this many ticks without a new state packet.
    pub stale_periods: u32,
    /// Trip when more than this many packets were lost between two fresh states (the seq jump
    /// less the packets received in between, [`crate::Robot::received`]).
    pub max_seq_gap: u64,
    /// The stop's joint damping D [N·m·s/rad]: u = ĝ(q) − D q̇.
    pub stop_damping: Vec<f64>,
    /// Still when max |q̇_i| < this [rad/s] …
    pub still_q_dot: f64,
    /// … for this long [s]; then the arm's hold.
    pub still_time: f64,
    /// The stop hands over to the hold after this long at most [s].
    pub stop_timeout: f64,
}

impl GuardConfig {
    /// The model's limits: torque = the continuous rating (URDF effort; unlimited where not
    /// given), velocity = URDF velocity, positions = URDF limits; torque rate 10⁴ N·m/s (10 N·m
    /// per 1 ms tick; the paper's law reaches 5.7·10³ on the Gen3 in a live sim run, libfranka's
    /// 10³ trips in its first 0.1 s); margin 0.05 rad; ‖e_d‖ ≤ 0.05 m; K ≤ `k_max` (the law's, else 100);
    /// 2 missed deadlines in a row (so that the law never ticks with a measured step of 3
    /// periods or more: held that long, its velocity feedback K·k_d on the wrist's inertia is
    /// past its one-step stability limit 2(M_ii + armature)/(K·k_d), 3.3 ms at the K = 24.4 that
    /// paper-experiment-like.toml reaches; docs/realtime.md) or 50 in 1000 ticks; stale after
    /// 20 ticks; more than 10 packets lost between two states; stop damping 5 N·m·s/rad
    /// (large joints) / 2 (small, effort < 20 N·m), still below
    /// 0.01 rad/s for 0.1 s, at most 2 s.
    pub fn for_model(model: &Model, k_max: Option<f64>) -> GuardConfig {
        let j = model.joints();
        let opt = |v: Option<f64>| {
            v.filter(|x| x.is_finite() && *x > 0.0)
                .unwrap_or(f64::INFINITY)
        };
        GuardConfig {
            torque_limit: j.iter().map(|j| opt(j.effort_limit)).collect(),
            torque_mode: TorqueLimitMode::Clamp,
            torque_rate: vec![10_000.0; j.len()],
            q_lower: j
                .iter()
                .map(|j| j.lower.unwrap_or(f64::NEG_INFINITY))
                .collect(),
            q_upper: j.iter().map(|j| j.upper.unwrap_or(f64::INFINITY)).collect(),
            q_margin: 0.05,
            q_dot_limit: j.iter().map(|j| opt(j.velocity_limit)).collect(),
            e_d_max: 0.05,
            k_max: k_max.unwrap_or(100.0),
            missed_in_row: 2,
            missed_in_window: 50,
            missed_window: 1000,
            stale_periods: 20,
            max_seq_gap: 10,
            stop_damping: j
                .iter()
                .map(|j| {
                    if j.effort_limit.unwrap_or(40.0) < 20.0 {
                        2.0
                    } else {
                        5.0
                    }
                })
                .collect(),
            still_q_dot: 0.01,
            still_time: 0.1,
            stop_timeout: 2.0,
        }
    }

    /// The scenario's guards: [`GuardConfig::for_model`] of its nominal model, with k_max from
    /// its law (λ-tracking's `k_max`, else the default), then every limit its `[guards]`
    /// section gives (validated there). `frenet live` and the C ABI.
    pub fn for_scenario(sc: &frenet_sim::Scenario) -> GuardConfig {
        let k_max = match sc.dynamic() {
            frenet_sim::scenario::DynamicLaw::LambdaTracking { k_max, .. } => *k_max,
            _ => None,
        };
        let mut g = GuardConfig::for_model(sc.model(), k_max);
        let s = sc.guards();
        let set = |dst: &mut Vec<f64>, v: &Option<Vec<f64>>| {
            if let Some(v) = v {
                dst.clone_from(v);
            }
        };
        set(&mut g.torque_limit, &s.torque_limit);
        set(&mut g.torque_rate, &s.torque_rate);
        set(&mut g.q_dot_limit, &s.q_dot_limit);
        set(&mut g.stop_damping, &s.stop_damping);
        if let Some(stop) = s.torque_stop {
            g.torque_mode = if stop {
                TorqueLimitMode::Stop
            } else {
                TorqueLimitMode::Clamp
            };
        }
        g.q_margin = s.q_margin.unwrap_or(g.q_margin);
        g.e_d_max = s.e_d_max.unwrap_or(g.e_d_max);
        g.k_max = s.k_max.unwrap_or(g.k_max);
        g.missed_in_row = s.missed_in_row.unwrap_or(g.missed_in_row);
        g.missed_in_window = s.missed_in_window.unwrap_or(g.missed_in_window);
        g.missed_window = s.missed_window.unwrap_or(g.missed_window);
        g.stale_periods = s.stale_periods.unwrap_or(g.stale_periods);
        g.max_seq_gap = s.max_seq_gap.unwrap_or(g.max_seq_gap);
        g.still_q_dot = s.still_q_dot.unwrap_or(g.still_q_dot);
        g.still_time = s.still_time.unwrap_or(g.still_time);
        g.stop_timeout = s.stop_timeout.unwrap_or(g.stop_timeout);
        g
    }

    /// The state guards: non-finite, position margin, velocity. Allocation-free.
    pub fn check_state(
        &self,
        q: &[f64],
        q_dot: &[f64],
        tau: &[f64],
    ) -> Option<(StopReason, Option<usize>, f64, f64)> {
        for (i, v) in q.iter().chain(q_dot).chain(tau).enumerate() {
            if !v.is_finite() {
                return Some((StopReason::NonFiniteState, Some(i % q.len()), *v, f64::NAN));
            }
        }
        for i in 0..q.len() {
            if q[i] < self.q_lower[i] + self.q_margin {
                return Some((
                    StopReason::JointPosition,
                    Some(i),
                    q[i],
                    self.q_lower[i] + self.q_margin,
                ));
            }
            if q[i] > self.q_upper[i] - self.q_margin {
                return Some((
                    StopReason::JointPosition,
                    Some(i),
                    q[i],
                    self.q_upper[i] - self.q_margin,
                ));
            }
            if q_dot[i].abs() > self.q_dot_limit[i] {
                return Some((
                    StopReason::JointVelocity,
                    Some(i),
                    q_dot[i],
                    self.q_dot_limit[i],
                ));
            }
        }
        None
    }

    /// The command guards on the law's u (clamped in place under `Clamp`), given the last
    /// command sent (`None` at the first tick), the measured time `dt` since it was sent, ‖e_d‖
    /// and K. Allocation-free.
    pub fn check_command(
        &self,
        u: &mut [f64],
        u_last: Option<&[f64]>,
        dt: f64,
        e_d_norm: f64,
        k: Option<f64>,
    ) -> Option<(StopReason, Option<usize>, f64, f64)> {
        if let Some(i) = u.iter().position(|v| !v.is_finite()) {
            return Some((StopReason::NonFiniteCommand, Some(i), u[i], f64::NAN));
        }
        if !e_d_norm.is_finite() {
            return Some((StopReason::NonFiniteCommand, None, e_d_norm, f64::NAN));
        }
        if e_d_norm > self.e_d_max {
            return Some((StopReason::PathError, None, e_d_norm, self.e_d_max));
        }
        if let Some(k) = k
            && (k.is_nan() || k > self.k_max)
        {
            return Some((StopReason::GainK, None, k, self.k_max));
        }
        for i in 0..u.len() {
            let l = self.torque_limit[i];
            if u[i].abs() > l {
                match self.torque_mode {
                    TorqueLimitMode::Clamp => u[i] = u[i].clamp(-l, l),
                    TorqueLimitMode::Stop => {
                        return Some((StopReason::TorqueLimit, Some(i), u[i], l));
                    }
                }
            }
        }
        if let Some(last) = u_last {
            for i in 0..u.len() {
                let max = self.torque_rate[i] * dt;
                let du = u[i] - last[i];
                if du.abs() > max * (1.0 + 1e-12) {
                    return Some((
                        StopReason::TorqueRate,
                        Some(i),
                        du / dt,
                        self.torque_rate[i],
                    ));
                }
            }
        }
        None
    }

    /// The stop's command into `u`: ĝ(q) − D q̇ (`g` = the nominal gravity torques at q), then
    /// clamped to the torque limit and to the rate limit from `u_last`. Allocation-free.
    pub fn stop_command(
        &self,
        g: &[f64],
        q_dot: &[f64],
        u_last: &[f64],
        period: f64,
        u: &mut [f64],
    ) {
        for i in 0..u.len() {
            let l = self.torque_limit[i];
            let want = (g[i] - self.stop_damping[i] * q_dot[i]).clamp(-l, l);
            let r = self.torque_rate[i] * period;
            u[i] = want.clamp(u_last[i] - r, u_last[i] + r).clamp(-l, l);
        }
    }
}
