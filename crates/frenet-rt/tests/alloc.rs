//! The live loop allocates nothing per tick: two runs of different lengths (lockstep plant,
//! fake clock) make the same number of allocations on the loop's thread (those before the
//! loop and of the final summary).

use std::sync::atomic::AtomicBool;

use frenet_rt::lockstep::LockstepSim;
use frenet_rt::log::log_channel;
use frenet_rt::{FakeClock, GuardConfig, LiveSettings, StopReason, log_columns, run_live};
use frenet_sim::{DrivenController, Scenario};

#[global_allocator]
static ALLOC: frenet_alloc_count::CountingAlloc = frenet_alloc_count::CountingAlloc;

fn allocations_of_a_run(duration: f64) -> (u64, u64) {
    let f = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/paper-experiment-like.toml");
    let sc = Scenario::from_file(&f).unwrap();
    let mut ctrl = DrivenController::from_scenario(&sc);
    let mut robot = LockstepSim::new(&sc, 1e-3);
    let mut guards = GuardConfig::for_model(sc.model(), None);
    // A one-tick stop, so that both runs' stops are alike.
    guards.stop_timeout = 0.0;
    let set = LiveSettings {
        period: 1e-3,
        duration,
        guards,
    };
    let (mut q, w) = log_channel(std::io::sink(), &log_columns(&ctrl), 8192).unwrap();
    let mut clock = FakeClock::new();
    let stop = AtomicBool::new(false);
    let before = frenet_alloc_count::thread_allocations();
    let o = run_live(&mut robot, &mut clock, &mut ctrl, &set, &mut q, &stop);
    let n = frenet_alloc_count::thread_allocations() - before;
    drop(q);
    w.finish("").unwrap();
    assert_eq!(o.reason, StopReason::Completed, "{}", o.trip);
    (n, o.ticks)
}

#[test]
fn the_loop_allocates_nothing_per_tick() {
    assert!(frenet_alloc_count::is_installed());
    let (a, ta) = allocations_of_a_run(0.05);
    let (b, tb) = allocations_of_a_run(0.4);
    assert!(tb > ta + 300);
    assert_eq!(a, b, "{a} allocations in {ta} ticks, {b} in {tb}");
}
