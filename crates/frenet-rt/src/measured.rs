//! The law ticked at measured times, as a real arm's loop sees them: before each tick the law's
//! states and s advance by the measured step since the previous tick (none before the first),
//! then the law at (t, q, q̇). [`crate::run_live`] and the C ABI (frenet-capi) tick through it.

use frenet_control::ControlOutput;
use frenet_sim::DrivenController;

/// The time of the previous tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeasuredStep {
    t_prev: Option<f64>,
}

impl MeasuredStep {
    pub fn new() -> MeasuredStep {
        MeasuredStep::default()
    }

    /// The previous tick's time [s], `None` before the first.
    pub fn t_prev(&self) -> Option<f64> {
        self.t_prev
    }

    /// `ctrl.advance(t − t_prev)` (from the second tick on), then `ctrl.tick(t, q, q̇)`.
    /// Allocation-free.
    pub fn tick<'a>(
        &mut self,
        ctrl: &'a mut DrivenController,
        t: f64,
        q: &[f64],
        q_dot: &[f64],
    ) -> &'a ControlOutput {
        if let Some(tp) = self.t_prev {
            ctrl.advance(t - tp);
        }
        self.t_prev = Some(t);
        ctrl.tick(t, q, q_dot)
    }
}
