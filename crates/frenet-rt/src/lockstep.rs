//! A backend for tests: the plant advanced by exactly one period per command, a new state
//! packet per period, on a [`crate::FakeClock`] or any clock. Deterministic.

use frenet_sim::Scenario;

use crate::plant::PlantSim;
use crate::robot::{Robot, RobotState};

#[derive(Debug)]
pub struct LockstepSim {
    pub plant: PlantSim,
    period: f64,
    state: RobotState,
    /// Commands received (for tests).
    pub commands: u64,
}

impl LockstepSim {
    pub fn new(sc: &Scenario, period: f64) -> LockstepSim {
        let mut plant = PlantSim::from_scenario(sc);
        let mut state = RobotState::new(plant.n());
        plant.packet(&mut state);
        LockstepSim {
            plant,
            period,
            state,
            commands: 0,
        }
    }
}

impl Robot for LockstepSim {
    fn n(&self) -> usize {
        self.plant.n()
    }

    fn read(&mut self, state: &mut RobotState) -> bool {
        state.copy_from(&self.state);
        true
    }

    fn received(&self) -> u64 {
        // Every packet it made reaches the loop (its seq counts them).
        self.state.seq
    }

    fn send(&mut self, _seq: u64, u: &[f64]) {
        self.commands += 1;
        self.plant.step(u, self.period);
        self.plant.packet(&mut self.state);
    }

    fn hold(&mut self) {
        self.plant.hold();
        self.plant.packet(&mut self.state);
    }
}
