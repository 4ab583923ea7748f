//! Running a scenario: the time loop, the terminations, the recorder and the metrics.

use std::time::Instant;

use serde::Serialize;

use crate::closed_loop::ClosedLoop;
use crate::effects::{DelayLine, Sensors};
use crate::integrators::radau5::{Radau5, Radau5Failure, Radau5Stats};
use crate::integrators::rk4::Rk4;
use crate::metrics::Metrics;
use crate::recorder::Recorder;
use crate::scenario::{ControlMode, IntegratorKind, Scenario};
use crate::termination::{Termination, TerminationKind};

/// Counters of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RunStats {
    /// Fixed steps or control periods taken (0 for radau5, see `radau5`).
    pub steps: u64,
    /// Output samples recorded.
    pub samples: u64,
    /// Wall time of the integration loop, without writing files [s].
    pub wall_time: f64,
    /// Simulated seconds per wall second.
    pub real_time_factor: f64,
    pub radau5: Option<Radau5Stats>,
}

/// Everything a run produced.
#[derive(Clone, Debug)]
pub struct RunResult {
    pub recorder: Recorder,
    pub metrics: Metrics,
    pub termination: Termination,
    pub stats: RunStats,
}

/// Runs a validated scenario. `record` keeps the time series; `progress` is called with the
/// simulated time now and then. Never fails: how the run ended is in `termination`.
pub fn simulate(scenario: &Scenario, record: bool, progress: &mut dyn FnMut(f64)) -> RunResult {
    let mut cl = ClosedLoop::new(scenario);
    let n = cl.layout.n;
    let joints = cl.model.joints().to_vec();
    let bounds: Vec<f64> = (0..n)
        .map(|i| cl.cascade.dynamic.velocity_error_bound(i))
        .collect();
    let torque_limits: Vec<Option<f64>> = joints.iter().map(|j| j.effort_limit).collect();
    let torque_hard: Vec<Option<f64>> = joints.iter().map(|j| j.effort_limit_hard).collect();
    let joint_limits: Vec<(Option<f64>, Option<f64>)> =
        joints.iter().map(|j| (j.lower, j.upper)).collect();
    // The torque beyond which the model is no longer believed: a multiple of the hard limit.
    let torque_stop: Vec<f64> = (0..n)
        .map(|i| {
            torque_hard[i]
                .or(torque_limits[i])
                .map_or(f64::INFINITY, |l| l * scenario.limits.torque_factor)
        })
        .collect();
    let n_samples = (scenario.duration / scenario.every).round() as usize;
    let mut run = Runner {
        scenario,
        recorder: Recorder::new(n, n_samples + 1, record),
        metrics: Metrics::new(&bounds, &torque_limits, &torque_hard, &joint_limits),
        joint_bounds: joint_limits
            .iter()
            .map(|&(lo, hi)| (lo.unwrap_or(f64::NEG_INFINITY), hi.unwrap_or(f64::INFINITY)))
            .collect(),
        torque_stop,
        s_end: cl.path.domain().s_end,
        samples: 0,
        progress_every: (n_samples / 100).max(1),
    };
    run.metrics.saturation_limit = cl.saturation.as_ref().map(|s| s.limit.clone());
    let mut x = cl.initial_state(scenario);
    let start = Instant::now();
    let mut steps = 0_u64;
    let mut radau_stats = None;
    let progress_every = run.progress_every;

    let termination = match (scenario.control, scenario.integrator) {
        (
            ControlMode::Continuous,
            IntegratorKind::SemiImplicit { step } | IntegratorKind::Rk4 { step },
        ) => {
            let per_sample = (scenario.every / step).round() as u64;
            let total = per_sample * n_samples as u64;
            let mut rk4 = Rk4::new(cl.layout.dim());
            let semi = matches!(scenario.integrator, IntegratorKind::SemiImplicit { .. });
            let mut k = 0_u64;
            loop {
                let t = k as f64 * step;
                cl.control(t, &x);
                cl.apply_actuators();
                if let Some(term) = run.tick(k, total, per_sample, step, t, &x, &cl, progress) {
                    break term;
                }
                if semi {
                    if !cl.semi_implicit_step(t, &mut x, step) {
                        break Termination {
                            kind: TerminationKind::InvalidMassMatrix,
                            time: t,
                            detail: "M + h·K·K_d is not positive definite".into(),
                        };
                    }
                } else {
                    rk4.step(&mut cl, t, &mut x, step);
                }
                k += 1;
                steps += 1;
            }
        }
        (ControlMode::Continuous, IntegratorKind::Radau5 { rtol, atol }) => {
            let mut radau = Radau5::new(cl.layout.dim(), rtol, atol);
            let mut t = 0.0;
            let mut xs = x.clone();
            let mut next = 0_usize;
            let term = 'outer: loop {
                // Samples inside the last step come from the dense output.
                while next <= n_samples && next as f64 * scenario.every <= t + 1e-12 {
                    let ts = if next == n_samples {
                        scenario.duration.min(t)
                    } else {
                        next as f64 * scenario.every
                    };
                    if next == 0 {
                        xs.copy_from_slice(&x);
                    } else {
                        radau.dense(ts, &mut xs);
                    }
                    cl.control(ts, &xs);
                    cl.apply_actuators();
                    if next < n_samples {
                        run.saturated_time(&cl, scenario.every);
                    }
                    run.sample(ts, &xs, &cl);
                    if next.is_multiple_of(progress_every) {
                        progress(ts);
                    }
                    if let Some(term) = run
                        .check_state(ts, &xs, &cl)
                        .or_else(|| run.check_control(ts, &cl))
                    {
                        break 'outer term;
                    }
                    next += 1;
                }
                if next > n_samples {
                    break Termination::completed(t);
                }
                if let Some(term) = run.check_state(t, &x, &cl) {
                    break term;
                }
                match radau.step_adaptive(&mut cl, &mut t, &mut x, scenario.duration) {
                    Ok(()) => {}
                    Err(Radau5Failure::StepSizeUnderflow { t, h }) => {
                        break Termination {
                            kind: TerminationKind::StepSizeUnderflow,
                            time: t,
                            detail: format!("radau5 step size fell to {h:e} s"),
                        };
                    }
                    Err(Radau5Failure::NonFinite { t }) => {
                        break Termination {
                            kind: TerminationKind::NonFinite,
                            time: t,
                            detail: "the state derivative became non-finite".into(),
                        };
                    }
                }
            };
            radau_stats = Some(radau.stats);
            term
        }
        (ControlMode::Sampled { rate, substeps }, _) => {
            let period = 1.0 / rate;
            let per_sample = (scenario.every / period).round().max(1.0) as u64;
            let total = (scenario.duration * rate).round() as u64;
            let l = cl.layout;
            let mut plant_x = vec![0.0; 2 * n];
            let mut rk4 = Rk4::new(2 * n);
            let h = period / substeps as f64;
            let mut sensors = scenario.sensors.as_ref().map(|s| {
                Sensors::new(
                    n,
                    s.encoder_resolution.clone(),
                    s.noise_q,
                    s.noise_q_dot,
                    s.velocity,
                    s.seed,
                )
            });
            let mut delay = DelayLine::new(scenario.delay_periods, n);
            // What the controller sees: the state with q (and q̇) as measured.
            let mut x_meas = x.clone();
            let mut q_dot_meas = vec![0.0; n];
            let mut delayed = vec![0.0; n];
            let mut k = 0_u64;
            loop {
                let t = k as f64 * period;
                // Sample the plant, evaluate the law, hold u over the period (zero-order hold).
                x_meas.copy_from_slice(&x);
                match sensors.as_mut() {
                    Some(sn) => {
                        let (q, rest) = x_meas.split_at_mut(n);
                        sn.measure(&x[l.q()], &x[l.q_dot()], period, q, &mut q_dot_meas);
                        rest[..n].copy_from_slice(&q_dot_meas);
                    }
                    None => q_dot_meas.copy_from_slice(&x[l.q_dot()]),
                }
                cl.control_with(t, &x_meas, &q_dot_meas);
                delay.push(cl.out.u.as_slice(), &mut delayed);
                cl.u_applied.as_mut_slice().copy_from_slice(&delayed);
                cl.saturate_applied();
                if let Some(term) = run.tick(k, total, per_sample, period, t, &x, &cl, progress) {
                    break term;
                }
                plant_x[..n].copy_from_slice(&x[l.q()]);
                plant_x[n..].copy_from_slice(&x[l.q_dot()]);
                for j in 0..substeps {
                    rk4.step(&mut cl.plant(), t + j as f64 * h, &mut plant_x, h);
                }
                x[l.q()].copy_from_slice(&plant_x[..n]);
                x[l.q_dot()].copy_from_slice(&plant_x[n..]);
                // The controller's own states, integrated by the controller at its rate.
                for i in 0..n {
                    x[l.e_q().start + i] += period * cl.out.e_q_dot[i];
                }
                x[l.k()] += period * cl.out.k_dot;
                x[l.s()] += period * cl.s_dot;
                k += 1;
                steps += 1;
            }
        }
    };
    let wall_time = start.elapsed().as_secs_f64();
    progress(termination.time);
    let stats = RunStats {
        steps,
        samples: run.samples,
        wall_time,
        real_time_factor: termination.time / wall_time.max(1e-12),
        radau5: radau_stats,
    };
    run.metrics.finish();
    RunResult {
        recorder: run.recorder,
        metrics: run.metrics,
        termination,
        stats,
    }
}

struct Runner<'a> {
    scenario: &'a Scenario,
    recorder: Recorder,
    metrics: Metrics,
    /// Joint position limits, ±∞ where there is none.
    joint_bounds: Vec<(f64, f64)>,
    /// |u_i| beyond which the model is no longer believed [N·m] (∞ without a limit).
    torque_stop: Vec<f64>,
    s_end: f64,
    samples: u64,
    progress_every: usize,
}

impl Runner<'_> {
    /// The bookkeeping of fixed step k of `total` (period dt): saturated time, the sample
    /// every `per_sample` steps, the termination checks. Some(termination) ends the run.
    fn tick(
        &mut self,
        k: u64,
        total: u64,
        per_sample: u64,
        dt: f64,
        t: f64,
        x: &[f64],
        cl: &ClosedLoop,
        progress: &mut dyn FnMut(f64),
    ) -> Option<Termination> {
        if k < total {
            self.saturated_time(cl, dt);
        }
        if k.is_multiple_of(per_sample) {
            self.sample(t, x, cl);
            if (self.samples as usize).is_multiple_of(self.progress_every) {
                progress(t);
            }
        }
        if let Some(term) = self
            .check_state(t, x, cl)
            .or_else(|| self.check_control(t, cl))
        {
            return Some(term);
        }
        (k == total).then(|| Termination::completed(t))
    }

    /// Adds `dt` to the saturated time of every joint saturated at the last evaluation.
    fn saturated_time(&mut self, cl: &ClosedLoop, dt: f64) {
        if cl.saturated != 0 {
            for (i, t) in self.metrics.saturated_time.iter_mut().enumerate() {
                if cl.saturated & (1 << i.min(63)) != 0 {
                    *t += dt;
                }
            }
        }
    }

    /// Records the controller evaluation `cl.out` at (t, x).
    fn sample(&mut self, t: f64, x: &[f64], cl: &ClosedLoop) {
        let l = cl.layout;
        let o = &cl.out;
        let e_d = o.kinematic.e_d;
        self.samples += 1;
        self.metrics.add(
            t,
            e_d.norm(),
            o.e_q_dot.as_slice(),
            o.e_norm,
            x[l.k()],
            o.u.as_slice(),
            &x[l.q()],
            o.kinematic.sigma_min,
        );
        if !self.recorder.enabled() {
            return;
        }
        let head = [t, x[l.s()], cl.s_dot, e_d[0], e_d[1], e_d[2], e_d.norm()];
        let tail = [
            cl.p[0],
            cl.p[1],
            cl.p[2],
            cl.frame.r[0],
            cl.frame.r[1],
            cl.frame.r[2],
            o.kinematic.sigma_min,
        ];
        self.recorder.push(
            head.into_iter()
                .chain(x[l.q()].iter().copied())
                .chain(x[l.q_dot()].iter().copied())
                .chain(o.q_dot_ref.iter().copied())
                .chain(o.e_q_dot.iter().copied())
                .chain(x[l.e_q()].iter().copied())
                .chain([o.e_norm, x[l.k()]])
                .chain(o.u.iter().copied())
                .chain(tail)
                .chain(cl.u_applied.iter().copied()),
        );
    }

    fn check_state(&self, t: f64, x: &[f64], cl: &ClosedLoop) -> Option<Termination> {
        let l = cl.layout;
        let stop = |kind, detail: String| {
            Some(Termination {
                kind,
                time: t,
                detail,
            })
        };
        // Branch-free reductions on the fast path (they vectorize); the entry is looked up only
        // when one fails.
        if x.iter().fold(false, |bad, v| bad | !v.is_finite()) {
            let i = x.iter().position(|v| !v.is_finite()).unwrap_or(0);
            return stop(
                TerminationKind::NonFinite,
                format!("state entry {i} is {}", x[i]),
            );
        }
        let max_q_dot = self.scenario.limits.max_q_dot;
        let q_dot = &x[l.q_dot()];
        if q_dot
            .iter()
            .fold(false, |bad, v| bad | (v.abs() > max_q_dot))
            && let Some(i) = q_dot.iter().position(|v| v.abs() > max_q_dot)
        {
            return stop(
                TerminationKind::Diverged,
                format!(
                    "|q_dot{}| = {:.4e} rad/s exceeds simulation.limits.max_q_dot = {max_q_dot}",
                    i + 1,
                    x[l.q_dot()][i].abs()
                ),
            );
        }
        if self.scenario.limits.stop_at_joint_limits {
            let q = &x[l.q()];
            let out = |(&q, &(lo, hi)): (&f64, &(f64, f64))| q < lo || q > hi;
            let mut bounds = q.iter().zip(&self.joint_bounds);
            if bounds.clone().fold(false, |bad, qb| bad | out(qb))
                && let Some(i) = bounds.position(out)
            {
                let (q, (lo, hi)) = (q[i], self.joint_bounds[i]);
                return stop(
                    TerminationKind::JointLimit,
                    format!("q{} = {q:.5} rad is outside [{lo}, {hi}]", i + 1),
                );
            }
        }
        if x[l.s()] > self.s_end + 1e-9 {
            return stop(
                TerminationKind::PathEnd,
                format!(
                    "s = {:.6} m passed the path's end {:.6} m",
                    x[l.s()],
                    self.s_end
                ),
            );
        }
        None
    }

    fn check_control(&self, t: f64, cl: &ClosedLoop) -> Option<Termination> {
        let o = &cl.out;
        let stop = |kind, detail: String| {
            Some(Termination {
                kind,
                time: t,
                detail,
            })
        };
        if !o.kinematic.regular || o.kinematic.sigma_min < self.scenario.limits.min_sigma {
            return stop(
                TerminationKind::Singular,
                format!(
                    "σ_min(L) = {:.3e} m/rad below simulation.limits.min_sigma = {}",
                    o.kinematic.sigma_min, self.scenario.limits.min_sigma
                ),
            );
        }
        // One test per joint on the fast path (NaN included); the cause is sorted out only
        // when it fails.
        if let Some(i) =
            o.u.iter()
                .zip(&self.torque_stop)
                .position(|(u, l)| u.is_nan() || u.abs() > *l)
        {
            let (u, limit) = (o.u[i], self.torque_stop[i]);
            if !u.is_finite() {
                return stop(TerminationKind::NonFinite, format!("u{} is {u}", i + 1));
            }
            return stop(
                TerminationKind::TorqueLimit,
                format!(
                    "|u{}| = {:.4e} N·m exceeds {limit} N·m (torque_factor × hard limit)",
                    i + 1,
                    u.abs()
                ),
            );
        }
        None
    }
}
