//! `frenet path`.

#[derive(Debug, clap::Subcommand)]
pub enum PathCmd {}

pub fn run(cmd: PathCmd, _out: &mut dyn std::io::Write) -> anyhow::Result<u8> {
    match cmd {}
}
