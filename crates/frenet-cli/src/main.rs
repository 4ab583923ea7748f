// Counts allocations so `frenet bench` can report allocations per controller tick.
#[global_allocator]
static ALLOC: frenet_alloc_count::CountingAlloc = frenet_alloc_count::CountingAlloc;

fn main() -> std::process::ExitCode {
    frenet_cli::main_with_args(std::env::args_os())
}
