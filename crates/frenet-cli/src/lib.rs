//! The `frenet` command line. `main.rs` is a thin wrapper so tests can call [`run`] in-process.
//!
//! Exit codes: 0 success; 1 the command failed (bad input, I/O); 2 usage error (clap);
//! 3 a simulation ended with a termination other than `completed` (its results are still written).

use std::ffi::OsString;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub mod cmd;
pub mod columns;
pub mod figures;
pub mod joint_groups;
pub mod numfmt;
pub mod outdir;
pub mod path_progress;
pub mod sweep_figures;
pub mod table;

/// Path following of robot manipulators with the non-orthogonal Serret–Frenet parametrization.
#[derive(Debug, Parser)]
#[command(name = "frenet", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scenario (default: the paper's case study) and write its results.
    Run(cmd::run::RunArgs),
    /// Time the controller tick, the closed-loop step and whole runs on this machine.
    Bench(cmd::bench::BenchArgs),
    /// Compare runs and recorded robot logs (two or more), as the paper's figures do.
    Compare(cmd::compare::CompareArgs),
    /// Run a sweep plan: many runs over scenario fields, one results table (docs/sweep.md).
    Sweep(cmd::sweep::SweepArgs),
    /// Run a scenario's law on an arm in real time with the guards (docs/realtime.md).
    Live(cmd::live::LiveArgs),
    /// Serve a scenario's plant over the UDP protocol of `frenet live` (docs/realtime.md).
    ArmSim(cmd::live::ArmSimArgs),
    /// Inspect and sample paths (`[path]` tables of scenario or path files).
    #[command(subcommand)]
    Path(cmd::path::PathCmd),
    /// Inspect robot models and evaluate kinematics and dynamics.
    #[command(subcommand)]
    Model(cmd::model::ModelCmd),
    /// Replay runs in 3D in the browser: one self-contained view.html (docs/view.md).
    View(cmd::view::ViewArgs),
}

/// Runs the CLI on `args` and returns the process exit code.
pub fn main_with_args<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let mut stdout = std::io::stdout().lock();
    match run(cli, &mut stdout) {
        Ok(code) => ExitCode::from(code),
        // A closed pipe (`frenet … | head`) is the reader's choice, not an error.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Runs a parsed command, writing its normal output to `out`. Returns the exit code.
pub fn run(cli: Cli, out: &mut dyn std::io::Write) -> anyhow::Result<u8> {
    match cli.command {
        Command::Run(a) => cmd::run::run(a, out),
        Command::Compare(a) => cmd::compare::run(a, out),
        Command::Bench(a) => cmd::bench::run(a, out),
        Command::Sweep(a) => cmd::sweep::run(a, out),
        Command::Live(a) => cmd::live::live(a, out),
        Command::ArmSim(a) => cmd::live::arm_sim(a, out),
        Command::Path(c) => cmd::path::run(c, out),
        Command::Model(c) => cmd::model::run(c, out),
        Command::View(a) => cmd::view::run(a, out),
    }
}
