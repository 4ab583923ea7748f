//! `frenet bench`: timing of the per-tick path and of whole runs (issue 5, in progress).

use std::path::PathBuf;

/// Arguments of `frenet bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Scenario file (default: the paper's case).
    pub scenario: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Number of whole-run repetitions.
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
}

pub fn run(_args: BenchArgs, _out: &mut dyn std::io::Write) -> anyhow::Result<u8> {
    anyhow::bail!("frenet bench is not implemented yet")
}
