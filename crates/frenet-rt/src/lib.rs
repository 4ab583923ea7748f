//! The real arm's loop (docs/realtime.md): a [`Robot`] interface (read the measured state, send
//! a torque), the runtime ([`run_live`]: absolute deadlines at the control rate, the
//! controller's discrete update with the measured step, per-tick timing), the [`guards`] on
//! every state and command with a bounded stop, logs through a bounded queue to a writer thread
//! ([`log`]), and the backends: [`sim`] (frenet's plant in real time in its own thread, with
//! injected latency, jitter, dropped and late packets and stalls: [`faults`], also served by
//! `frenet arm-sim`), [`lockstep`] (the plant advanced one
//! period per command, for tests with a [`FakeClock`]) and [`udp`] (the datagram protocol of
//! `frenet arm-sim`).

pub mod clock;
pub mod faults;
pub mod guards;
pub mod lockstep;
pub mod log;
pub mod measured;
pub mod plant;
pub mod realtime;
pub mod robot;
pub mod runtime;
pub mod sim;
pub mod timing;
pub mod udp;

pub use clock::{Clock, FakeClock, MonotonicClock};
pub use guards::{GuardConfig, StopReason, TorqueLimitMode, Trip};
pub use measured::MeasuredStep;
pub use robot::{Robot, RobotState};
pub use runtime::{LiveOutcome, LiveSettings, log_columns, run_live};
