//! Speed profiles ṡ(t) along the path (`[path.profile]`).

use serde::{Deserialize, Serialize};

use crate::curve::Domain;
use crate::error::PathError;

/// The paper's path speed ṡ_d [m/s], used when `[path.profile]` is absent.
pub const DEFAULT_S_DOT: f64 = 0.25;

/// The contents of `[path.profile]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ProfileSpec {
    /// ṡ = s_dot from t = 0.
    Constant {
        /// Path speed [m/s].
        s_dot: f64,
    },
    /// ṡ rises smoothly from 0 to s_dot over t_ramp, then stays.
    Ramp {
        /// Cruise path speed [m/s].
        s_dot: f64,
        /// Ramp duration [s].
        t_ramp: f64,
    },
    /// Smooth ramp up over t_ramp, cruise, smooth ramp down over t_ramp, landing on s_end.
    StopAtEnd {
        /// Cruise path speed [m/s].
        s_dot: f64,
        /// Duration of each ramp [s].
        t_ramp: f64,
    },
}

impl Default for ProfileSpec {
    fn default() -> Self {
        ProfileSpec::Constant {
            s_dot: DEFAULT_S_DOT,
        }
    }
}

/// ṡ(t), s̈(t), s(t) − s_start, in closed form. Evaluation is allocation-free.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedProfile {
    v: f64,
    t_ramp: f64,
    /// Start of the down ramp [s] (∞ when there is none).
    t_down: f64,
    /// Distance to travel (stop-at-end) [m].
    dist: f64,
}

/// The quintic smoothstep σ(x) = 10x³ − 15x⁴ + 6x⁵ (σ′, σ″ vanish at 0 and 1), its
/// derivative and its integral ∫₀ˣ σ = 2.5x⁴ − 3x⁵ + x⁶, for x clamped to [0, 1].
fn smoothstep(x: f64) -> (f64, f64, f64) {
    let x = x.clamp(0.0, 1.0);
    let x2 = x * x;
    let x3 = x2 * x;
    (
        x3 * (10.0 + x * (-15.0 + 6.0 * x)),
        x2 * (30.0 + x * (-60.0 + 30.0 * x)),
        x2 * x2 * (2.5 + x * (-3.0 + x)),
    )
}

fn check_positive(field: &str, v: f64, unit: &str) -> Result<(), PathError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(PathError::invalid(
            field,
            format!("expected a positive number [{unit}], got {v}"),
        ))
    }
}

impl ProfileSpec {
    /// Builds the profile for a path with domain `domain`.
    pub fn build(&self, domain: Domain) -> Result<SpeedProfile, PathError> {
        match *self {
            ProfileSpec::Constant { s_dot } => {
                check_positive("path.profile.s_dot", s_dot, "m/s")?;
                Ok(SpeedProfile {
                    v: s_dot,
                    t_ramp: 0.0,
                    t_down: f64::INFINITY,
                    dist: f64::INFINITY,
                })
            }
            ProfileSpec::Ramp { s_dot, t_ramp } => {
                check_positive("path.profile.s_dot", s_dot, "m/s")?;
                check_positive("path.profile.t_ramp", t_ramp, "s")?;
                Ok(SpeedProfile {
                    v: s_dot,
                    t_ramp,
                    t_down: f64::INFINITY,
                    dist: f64::INFINITY,
                })
            }
            ProfileSpec::StopAtEnd { s_dot, t_ramp } => {
                check_positive("path.profile.s_dot", s_dot, "m/s")?;
                check_positive("path.profile.t_ramp", t_ramp, "s")?;
                if !domain.is_finite() {
                    return Err(PathError::invalid(
                        "path.profile.type",
                        "\"stop-at-end\" needs a path with a finite end; this path is endless",
                    ));
                }
                let dist = domain.length();
                let ramps = s_dot * t_ramp;
                if ramps > dist {
                    return Err(PathError::invalid(
                        "path.profile.t_ramp",
                        format!(
                            "the path is too short for the ramps: they cover s_dot·t_ramp = {ramps} m \
                             but the path is {dist} m long"
                        ),
                    ));
                }
                Ok(SpeedProfile {
                    v: s_dot,
                    t_ramp,
                    t_down: t_ramp + (dist - ramps) / s_dot,
                    dist,
                })
            }
        }
    }
}

impl SpeedProfile {
    /// ṡ(t) [m/s]; 0 for t < 0.
    pub fn s_dot(&self, t: f64) -> f64 {
        if t < 0.0 {
            return 0.0;
        }
        let up = if self.t_ramp > 0.0 {
            smoothstep(t / self.t_ramp).0
        } else {
            1.0
        };
        let down = if t > self.t_down {
            smoothstep((t - self.t_down) / self.t_ramp).0
        } else {
            0.0
        };
        self.v * (up - down)
    }

    /// s̈(t) [m/s²].
    pub fn s_ddot(&self, t: f64) -> f64 {
        if t < 0.0 || self.t_ramp == 0.0 {
            return 0.0;
        }
        let up = smoothstep(t / self.t_ramp).1;
        let down = if t > self.t_down {
            smoothstep((t - self.t_down) / self.t_ramp).1
        } else {
            0.0
        };
        self.v * (up - down) / self.t_ramp
    }

    /// s(t) − s_start [m] in closed form; stays at the path length after a stop-at-end profile
    /// has stopped.
    pub fn s_at(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        if let Some(end) = self.t_end()
            && t >= end
        {
            return self.dist;
        }
        let up = if self.t_ramp > 0.0 {
            let tr = self.t_ramp;
            if t < tr {
                self.v * tr * smoothstep(t / tr).2
            } else {
                self.v * (0.5 * tr + (t - tr))
            }
        } else {
            self.v * t
        };
        let down = if t > self.t_down {
            let tau = t - self.t_down;
            // ∫ v σ over the down ramp.
            self.v * self.t_ramp * smoothstep(tau / self.t_ramp).2
        } else {
            0.0
        };
        up - down
    }

    /// Time at which a stop-at-end profile reaches the end [s]; `None` for other profiles.
    pub fn t_end(&self) -> Option<f64> {
        self.t_down.is_finite().then_some(self.t_down + self.t_ramp)
    }

    /// Cruise speed [m/s].
    pub fn cruise_speed(&self) -> f64 {
        self.v
    }
}
