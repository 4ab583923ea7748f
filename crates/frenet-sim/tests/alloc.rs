//! The per-tick path allocates nothing: controller + dynamics + one integrator step, for every
//! integrator and the sampled loop's sensors, delay and held plant.

use frenet_sim::effects::{DelayLine, Sensors, VelocitySource};
use frenet_sim::integrators::OdeSystem;
use frenet_sim::integrators::radau5::Radau5;
use frenet_sim::integrators::rk4::Rk4;
use frenet_sim::scenario::PAPER_HELIX_TOML;
use frenet_sim::{ClosedLoop, Scenario};

#[global_allocator]
static ALLOC: frenet_alloc_count::CountingAlloc = frenet_alloc_count::CountingAlloc;

fn allocations_in(f: impl FnOnce()) -> u64 {
    let before = frenet_alloc_count::thread_allocations();
    f();
    frenet_alloc_count::thread_allocations() - before
}

#[test]
fn the_counter_counts() {
    assert!(frenet_alloc_count::is_installed());
    assert!(allocations_in(|| drop(std::hint::black_box(vec![1.0_f64; 8]))) >= 1);
}

#[test]
fn one_tick_of_every_integrator_allocates_nothing() {
    // Friction and saturation on, so their branches run too.
    let text = PAPER_HELIX_TOML.replace(
        "[controller.kinematic]",
        "[plant]\nfriction_viscous = 0.1\nfriction_coulomb = 0.3\ntorque_limit = \"continuous\"\n\n[controller.kinematic]",
    );
    let s = Scenario::from_toml(&text, "t.toml", "t", None).unwrap();
    let mut cl = ClosedLoop::new(&s);
    let mut x = cl.initial_state(&s);
    let mut dx = vec![0.0; cl.dim()];
    let mut rk4 = Rk4::new(cl.dim());
    let mut radau = Radau5::new(cl.dim(), 1e-6, 1e-8);
    let mut plant_x = vec![0.0; 14];
    let mut rk4_plant = Rk4::new(14);
    let mut sensors = Sensors::new(
        7,
        vec![1e-4; 7],
        1e-5,
        0.0,
        VelocitySource::FilteredDifference { cutoff_hz: 100.0 },
        3,
    );
    let mut delay = DelayLine::new(2, 7);
    let (mut q_meas, mut q_dot_meas, mut delayed) = (vec![0.0; 7], vec![0.0; 7], vec![0.0; 7]);
    let mut xs = x.clone();
    cl.control(0.0, &x);
    let n = allocations_in(|| {
        for k in 0..50 {
            let t = k as f64 * 1e-3;
            cl.control(t, &x);
            assert!(cl.semi_implicit_step(t, &mut x, 1e-3));
        }
        cl.rhs(0.05, &x, &mut dx);
        rk4.step(&mut cl, 0.05, &mut x, 1e-6);
        let mut t = 0.05;
        radau.step_adaptive(&mut cl, &mut t, &mut x, 0.06).unwrap();
        radau.dense(t, &mut xs);
        sensors.measure(&x[..7], &x[7..14], 1e-3, &mut q_meas, &mut q_dot_meas);
        delay.push(cl.out.u.as_slice(), &mut delayed);
        plant_x[..7].copy_from_slice(&x[..7]);
        plant_x[7..].copy_from_slice(&x[7..14]);
        rk4_plant.step(&mut cl.plant(), t, &mut plant_x, 1e-4);
    });
    assert_eq!(n, 0, "{n} allocations on the per-tick path");
}
