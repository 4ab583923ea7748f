//! `frenet model`.

#[derive(Debug, clap::Subcommand)]
pub enum ModelCmd {}

pub fn run(cmd: ModelCmd, _out: &mut dyn std::io::Write) -> anyhow::Result<u8> {
    match cmd {}
}
