fn main() -> std::process::ExitCode {
    frenet_cli::main_with_args(std::env::args_os())
}
