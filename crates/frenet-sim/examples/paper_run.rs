//! Runs the paper case once without output and prints the wall time (for profilers:
//! `valgrind --tool=callgrind target/release/examples/paper_run`).

fn main() {
    let scenario = frenet_sim::Scenario::paper();
    let r = frenet_sim::simulate(&scenario, false, &mut |_| {});
    println!("{} in {:.1} ms", r.termination, r.stats.wall_time * 1e3);
}
