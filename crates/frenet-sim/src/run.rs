//! Running a simulation to its end: the time loop around [`Simulation::step`], the
//! terminations, the recorder and the metrics.

use std::time::Instant;

use serde::Serialize;

use frenet_control::math::{Mat3, Vec3};

use crate::closed_loop::ClosedLoop;
use crate::csv_stream::CsvStream;
use crate::integrators::radau5::Radau5Stats;
use crate::metrics::Metrics;
use crate::recorder::Recorder;
use crate::scenario::{ControlMode, Scenario};
use crate::simulation::{Engine, Simulation};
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
    scenario.simulation().run(record, progress)
}

/// [`simulate`] with the time series recorded and written into `csv` as the run goes on
/// (complete it with [`CsvStream::finish`]).
pub fn simulate_streaming(
    scenario: &Scenario,
    csv: &mut CsvStream,
    progress: &mut dyn FnMut(f64),
) -> RunResult {
    scenario.simulation().run_streaming(csv, progress)
}

impl Simulation {
    /// Runs from t = 0 to the duration or the first termination. `record` keeps the time series;
    /// `progress` is called with the simulated time now and then. Metrics are taken at every
    /// step (radau5: at every output sample). Never fails: how the run ended is in
    /// `termination`.
    pub fn run(&mut self, record: bool, progress: &mut dyn FnMut(f64)) -> RunResult {
        self.run_into(record, None, progress)
    }

    /// [`Simulation::run`] with the time series recorded and handed to `csv` as the run goes
    /// on, for a writer thread to format and write while the run goes on (complete the file
    /// with [`CsvStream::finish`]). With a [`CsvStream::create_file_only`] stream the result's
    /// recorder is empty: the rows are only in the file.
    pub fn run_streaming(
        &mut self,
        csv: &mut CsvStream,
        progress: &mut dyn FnMut(f64),
    ) -> RunResult {
        self.run_into(true, Some(csv), progress)
    }

    fn run_into(
        &mut self,
        record: bool,
        mut csv: Option<&mut CsvStream>,
        progress: &mut dyn FnMut(f64),
    ) -> RunResult {
        self.restart();
        let s = self.settings;
        let n = self.cl.layout.n;
        let joints = self.cl.model.joints().to_vec();
        let torque_limits: Vec<Option<f64>> = joints.iter().map(|j| j.effort_limit).collect();
        let torque_hard: Vec<Option<f64>> = joints.iter().map(|j| j.effort_limit_hard).collect();
        let joint_limits: Vec<(Option<f64>, Option<f64>)> =
            joints.iter().map(|j| (j.lower, j.upper)).collect();
        // The torque beyond which the model is no longer believed: a multiple of the hard limit.
        let torque_stop: Vec<f64> = (0..n)
            .map(|i| {
                torque_hard[i]
                    .or(torque_limits[i])
                    .map_or(f64::INFINITY, |l| l * s.limits.torque_factor)
            })
            .collect();
        let signals = self.cl.controller.signals();
        let n_samples = (s.duration / s.every).round() as usize;
        let mut metrics = Metrics::new(n, &signals, &torque_limits, &torque_hard, &joint_limits);
        metrics.saturation_limit = self.cl.saturation.as_ref().map(|s| s.limit.clone());
        let axis_goal = self.cl.axis_goal();
        metrics.axis_goal = axis_goal.is_some();
        // A file-only stream takes the rows itself: the recorder then keeps none.
        let csv_takes_rows = csv.as_mut().is_some_and(|csv| {
            let names = crate::recorder::columns(n, &signals, axis_goal.is_some());
            csv.begin(&names, n_samples + 1)
        });
        let mut run = Runner {
            limits: s.limits,
            recorder: Recorder::new(
                n,
                &signals,
                axis_goal.is_some(),
                n_samples + 1,
                record && !csv_takes_rows,
            ),
            metrics,
            joint_bounds: joint_limits
                .iter()
                .map(|&(lo, hi)| (lo.unwrap_or(f64::NEG_INFINITY), hi.unwrap_or(f64::INFINITY)))
                .collect(),
            torque_stop,
            s_end: self.cl.path.domain().s_end,
            samples: 0,
            progress_every: (n_samples / 100).max(1),
            c_rel0: self.cl.rel_angle_reference(&self.cl.r_rel0),
            c_ref: {
                let r_ref = self.cl.orientation_reference();
                (r_ref != self.cl.r_rel0).then(|| self.cl.rel_angle_reference(&r_ref))
            },
            axis_goal,
            csv,
            csv_takes_rows,
        };
        let start = Instant::now();
        let termination = match self.period() {
            Some(period) => self.run_fixed(&mut run, period, n_samples, progress),
            None => self.run_radau5(&mut run, n_samples, progress),
        };
        let wall_time = start.elapsed().as_secs_f64();
        progress(termination.time);
        let radau5 = match &self.engine {
            Engine::Radau5 { radau } => Some(radau.stats),
            _ => None,
        };
        let stats = RunStats {
            steps: self.k,
            samples: run.samples,
            wall_time,
            real_time_factor: termination.time / wall_time.max(1e-12),
            radau5,
        };
        run.metrics.finish(&self.cl.out.signals);
        RunResult {
            recorder: run.recorder,
            metrics: run.metrics,
            termination,
            stats,
        }
    }

    /// Fixed steps (or control periods) of `period`: evaluate, book-keep, check, advance.
    fn run_fixed(
        &mut self,
        run: &mut Runner<'_>,
        period: f64,
        n_samples: usize,
        progress: &mut dyn FnMut(f64),
    ) -> Termination {
        let s = self.settings;
        let per_sample = (s.every / period).round().max(1.0) as u64;
        // Continuous control ends on the last sample; sampled control after duration · rate
        // periods (the same number when the duration is a whole multiple of `every`).
        let total = match self.control {
            ControlMode::Sampled { .. } => (s.duration / period).round() as u64,
            ControlMode::Continuous => per_sample * n_samples as u64,
        };
        loop {
            self.evaluate();
            let (k, t) = (self.k, self.t);
            let dt = if k < total { period } else { 0.0 };
            run.account(t, dt, &self.x, &self.cl);
            if k.is_multiple_of(per_sample) {
                run.sample(t, &self.x, &self.cl);
                if (run.samples as usize).is_multiple_of(run.progress_every) {
                    progress(t);
                }
            }
            if let Some(term) = run
                .check_state(t, &self.x, &self.cl)
                .or_else(|| run.check_control(t, &self.cl))
            {
                return term;
            }
            if k == total {
                return Termination::completed(t);
            }
            if let Err(term) = self.advance() {
                return term;
            }
        }
    }

    /// Adaptive radau5 steps; samples (and metrics) come from the dense output every
    /// `every` seconds.
    fn run_radau5(
        &mut self,
        run: &mut Runner<'_>,
        n_samples: usize,
        progress: &mut dyn FnMut(f64),
    ) -> Termination {
        let s = self.settings;
        let mut xs = self.x.clone();
        let mut next = 0_usize;
        loop {
            // Samples inside the last step come from the dense output.
            while next <= n_samples && next as f64 * s.every <= self.t + 1e-12 {
                let ts = if next == n_samples {
                    s.duration.min(self.t)
                } else {
                    next as f64 * s.every
                };
                if next == 0 {
                    xs.copy_from_slice(&self.x);
                } else if let Engine::Radau5 { radau } = &self.engine {
                    radau.dense(ts, &mut xs);
                }
                self.cl.control(ts, &xs);
                self.cl.apply_actuators();
                let dt = if next < n_samples { s.every } else { 0.0 };
                run.account(ts, dt, &xs, &self.cl);
                run.sample(ts, &xs, &self.cl);
                if next.is_multiple_of(run.progress_every) {
                    progress(ts);
                }
                if let Some(term) = run
                    .check_state(ts, &xs, &self.cl)
                    .or_else(|| run.check_control(ts, &self.cl))
                {
                    return term;
                }
                next += 1;
            }
            if next > n_samples {
                return Termination::completed(self.t);
            }
            if let Some(term) = run
                .check_state(self.t, &self.x, &self.cl)
                .or_else(|| run.check_projection(self.t, &self.cl))
            {
                return term;
            }
            if let Err(term) = self.advance() {
                return term;
            }
        }
    }
}

struct Runner<'a> {
    limits: crate::scenario::Limits,
    recorder: Recorder,
    metrics: Metrics,
    /// Joint position limits, ±∞ where there is none.
    joint_bounds: Vec<(f64, f64)>,
    /// |u_i| beyond which the model is no longer believed [N·m] (∞ without a limit).
    torque_stop: Vec<f64>,
    s_end: f64,
    samples: u64,
    progress_every: usize,
    /// R̃(0), the reference of the orientation error R_0, the axis goal (t, b): fixed per run.
    /// [`ClosedLoop::rel_angle_reference`] of R̃(0), and of the goal's R_0 when it differs.
    c_rel0: Mat3,
    c_ref: Option<Mat3>,
    axis_goal: Option<(Vec3, Vec3)>,
    /// Where the recorded rows go as the run goes on, if anywhere ...
    csv: Option<&'a mut CsvStream>,
    /// ... and whether they go there instead of into the recorder.
    csv_takes_rows: bool,
}

impl Runner<'_> {
    /// The metrics of the evaluation `cl.out` at (t, x), held for `dt`, and the saturated time.
    fn account(&mut self, t: f64, dt: f64, x: &[f64], cl: &ClosedLoop) {
        let l = cl.layout;
        let o = &cl.out;
        self.metrics.add(
            t,
            dt,
            o.e_d.norm(),
            &o.signals,
            o.u.as_slice(),
            &x[l.q()],
            o.sigma_min,
        );
        // cos ∠(A Bᵀ) = (tr(A Bᵀ) − 1)/2: a trace, no log map, per step.
        let cos_drift = cl.cos_rel_angle(&self.c_rel0);
        // Without a given R_0 the error is the drift (one trace, not two).
        let cos_error = match &self.c_ref {
            Some(c) => cl.cos_rel_angle(c),
            None => cos_drift,
        };
        let cos_axis = match &self.axis_goal {
            Some((t, b)) => (cl.r_rel() * t).dot(b),
            None => f64::NAN,
        };
        self.metrics
            .orientation
            .add(t, cos_drift, cos_error, cos_axis);
        if cl.any_saturated {
            for (t_sat, &sat) in self.metrics.saturated_time.iter_mut().zip(&cl.saturated) {
                if sat {
                    *t_sat += dt;
                }
            }
        }
    }

    /// Records the controller evaluation `cl.out` at (t, x).
    fn sample(&mut self, t: f64, x: &[f64], cl: &ClosedLoop) {
        self.samples += 1;
        self.recorder.record(t, x, cl);
        if let Some(csv) = &mut self.csv {
            if self.csv_takes_rows {
                csv.record(t, x, cl);
            } else {
                csv.offer(&self.recorder.data);
            }
        }
    }

    /// The fast path of [`Runner::check_state`]: one branch-free pass per part of the state
    /// (they vectorize); which test failed is sorted out only when one does. For the paper's
    /// arm and law (7 joints, e_q and K: x of length 23) the lengths are compile-time constants
    /// and the passes unroll; the same code, so the same verdict, as the general branch.
    #[inline]
    fn state_is_fine(&self, x: &[f64], cl: &ClosedLoop) -> bool {
        let l = cl.layout;
        if l.n == 7 && l.n_states == 8 && x.len() == 23 && self.joint_bounds.len() == 7 {
            self.state_is_fine_with(&x[..23], 7, 8)
        } else {
            self.state_is_fine_with(x, l.n, l.n_states)
        }
    }

    /// [`Runner::state_is_fine`] for x = (q, q̇, the law's `n_states` states, s) of n joints.
    #[inline(always)]
    fn state_is_fine_with(&self, x: &[f64], n: usize, n_states: usize) -> bool {
        let max_q_dot = self.limits.max_q_dot;
        // |v| ≤ limit is false for NaN, so these also catch non-finite q̇ and q.
        let mut fine = x[n..2 * n]
            .iter()
            .fold(true, |ok, v| ok & (v.abs() <= max_q_dot));
        let rest = &x[2 * n..2 * n + n_states + 1];
        fine &= rest.iter().fold(true, |ok, v| ok & v.is_finite());
        fine &= x[2 * n + n_states] <= self.s_end + 1e-9;
        let q = x[..n].iter().zip(&self.joint_bounds[..n]);
        if self.limits.stop_at_joint_limits {
            fine & q.fold(true, |ok, (&q, &(lo, hi))| ok & (q >= lo) & (q <= hi))
        } else {
            fine & q.fold(true, |ok, (&q, _)| ok & q.is_finite())
        }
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
        if self.state_is_fine(x, cl) {
            return None;
        }
        if x.iter().fold(false, |bad, v| bad | !v.is_finite()) {
            let i = x.iter().position(|v| !v.is_finite()).unwrap_or(0);
            return stop(
                TerminationKind::NonFinite,
                format!("state entry {i} is {}", x[i]),
            );
        }
        let max_q_dot = self.limits.max_q_dot;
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
        if self.limits.stop_at_joint_limits {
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

    /// The first failure of the orthogonal projection, if any.
    #[inline]
    fn check_projection(&self, t: f64, cl: &ClosedLoop) -> Option<Termination> {
        cl.projection_failure.map(|f| Termination {
            kind: TerminationKind::Projection,
            time: t,
            detail: f.to_string(),
        })
    }

    fn check_control(&self, t: f64, cl: &ClosedLoop) -> Option<Termination> {
        if let Some(term) = self.check_projection(t, cl) {
            return Some(term);
        }
        let o = &cl.out;
        let stop = |kind, detail: String| {
            Some(Termination {
                kind,
                time: t,
                detail,
            })
        };
        if o.status == frenet_control::Status::Singular || o.sigma_min < self.limits.min_sigma {
            return stop(
                TerminationKind::Singular,
                format!(
                    "σ_min(L) = {:.3e} m/rad below simulation.limits.min_sigma = {}",
                    o.sigma_min, self.limits.min_sigma
                ),
            );
        }
        // One branch-free test per joint on the fast path (|u| ≤ l is false for NaN), unrolled
        // for 7 joints; the cause is sorted out only when it fails.
        let within = |u: &[f64], stop: &[f64]| {
            u.iter()
                .zip(stop)
                .fold(true, |ok, (u, l)| ok & (u.abs() <= *l))
        };
        let (u, limit) = (o.u.as_slice(), self.torque_stop.as_slice());
        let fine = if u.len() == 7 && limit.len() == 7 {
            within(&u[..7], &limit[..7])
        } else {
            within(u, limit)
        };
        if fine {
            return None;
        }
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
