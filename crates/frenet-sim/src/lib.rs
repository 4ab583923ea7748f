//! Closed-loop simulation of the paper's controller on a robot model: scenario files, the
//! closed loop as an ODE, stiff-aware integrators, terminations, metrics.

mod checks;
pub mod closed_loop;
mod csv_rows;
pub mod csv_stream;
pub mod driven;
pub mod dynamic_law;
pub mod effects;
pub mod integrators;
pub mod metrics;
pub mod output;
pub mod overrides;
pub mod parquet_columns;
pub mod preflight;
pub mod recorder;
pub mod reproduces;
pub mod result_name;
pub mod run;
pub mod scenario;
pub mod semi_implicit;
pub mod simulation;
pub mod termination;
pub mod timing;
pub mod values;

pub use closed_loop::{ClosedLoop, Plant};
pub use driven::DrivenController;
pub use overrides::Override;
pub use run::{RunResult, RunStats, simulate, simulate_streaming};
pub use scenario::{Scenario, ScenarioError};
pub use simulation::{BuildError, RunSettings, Simulation, SimulationBuilder};
pub use termination::{Termination, TerminationKind};
