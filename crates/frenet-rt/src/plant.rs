//! The simulated arm every backend serves: the scenario's plant (its model with armature,
//! friction, torque saturation) driven by a held torque over each period, integrated by RK4
//! substeps exactly as the simulator's sampled mode does, and the arm's own hold (brakes: the
//! joints stop where they are).

use frenet_sim::integrators::rk4::Rk4;
use frenet_sim::{Scenario, Simulation};

use crate::robot::RobotState;

#[derive(Debug)]
pub struct PlantSim {
    sim: Simulation,
    rk4: Rk4,
    /// (q, q̇).
    x: Vec<f64>,
    substeps: u32,
    t: f64,
    seq: u64,
    held: bool,
}

impl PlantSim {
    /// The scenario's plant at its q0, q̇0; `substeps` RK4 steps per period (the scenario's
    /// `substeps` when sampled, else 4).
    pub fn from_scenario(sc: &Scenario) -> PlantSim {
        let n = sc.n();
        let substeps = match sc.control() {
            frenet_sim::scenario::ControlMode::Sampled { substeps, .. } => substeps.max(1),
            frenet_sim::scenario::ControlMode::Continuous => 4,
        };
        let mut x = vec![0.0; 2 * n];
        x[..n].copy_from_slice(sc.q0());
        x[n..].copy_from_slice(sc.q_dot0());
        PlantSim {
            sim: sc.simulation(),
            rk4: Rk4::new(2 * n),
            x,
            substeps,
            t: 0.0,
            seq: 0,
            held: false,
        }
    }

    pub fn n(&self) -> usize {
        self.x.len() / 2
    }

    /// Holds u (saturated by the plant's actuators) for `dt` seconds. Allocation-free.
    pub fn step(&mut self, u: &[f64], dt: f64) {
        if self.held {
            self.t += dt;
            return;
        }
        let cl = self.sim.closed_loop_mut();
        cl.u_applied.as_mut_slice().copy_from_slice(u);
        cl.saturate_applied();
        let h = dt / f64::from(self.substeps);
        for j in 0..self.substeps {
            self.rk4
                .step(&mut cl.plant(), self.t + f64::from(j) * h, &mut self.x, h);
        }
        self.t += dt;
    }

    /// Time passes with the arm in its own hold before the first command (nothing moves).
    pub fn idle(&mut self, dt: f64) {
        self.t += dt;
    }

    /// The arm's own hold from now on: the joints stop where they are.
    pub fn hold(&mut self) {
        self.held = true;
        let n = self.n();
        self.x[n..].fill(0.0);
    }

    pub fn is_held(&self) -> bool {
        self.held
    }

    /// The next state packet (its seq one more than the last's).
    pub fn packet(&mut self, st: &mut RobotState) {
        let n = self.n();
        self.seq += 1;
        st.seq = self.seq;
        st.t = self.t;
        st.q.copy_from_slice(&self.x[..n]);
        st.q_dot.copy_from_slice(&self.x[n..]);
        let u = &self.sim.closed_loop().u_applied;
        if self.held {
            st.tau.fill(0.0);
        } else {
            st.tau.copy_from_slice(u.as_slice());
        }
    }

    /// The plant's time [s].
    pub fn t(&self) -> f64 {
        self.t
    }
}
