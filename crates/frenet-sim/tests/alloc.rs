//! The per-tick path allocates nothing: controller + dynamics + one integrator step, for every
//! integrator and the sampled loop's sensors, delay and held plant.

use frenet_sim::Scenario;
use frenet_sim::integrators::OdeSystem;
use frenet_sim::integrators::radau5::Radau5;
use frenet_sim::integrators::rk4::Rk4;
use frenet_sim::scenario::PAPER_HELIX_TOML;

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

/// 50 steps of `Simulation::step` (the step `frenet run` and `frenet bench` take) after one
/// warm-up step.
fn step_allocations(text: &str) -> u64 {
    let s = Scenario::from_toml(text, "t.toml", "t", None).unwrap();
    let mut sim = s.simulation();
    sim.step().unwrap();
    allocations_in(|| {
        for _ in 0..50 {
            sim.step().unwrap();
        }
    })
}

/// [`step_allocations`] is 0 for the paper scenario `text` as it is (semi-implicit) and with
/// radau5 in its place; `what` names the case in the message.
fn assert_steps_allocate_nothing_under_both_integrators(text: &str, what: &str) {
    let semi_implicit = "integrator = \"semi-implicit\"\nstep = 0.001";
    assert!(text.contains(semi_implicit), "{what}");
    for (sim, text) in [
        ("semi-implicit", text.to_string()),
        (
            "radau5",
            text.replace(semi_implicit, "integrator = \"radau5\""),
        ),
    ] {
        let n = step_allocations(&text);
        assert_eq!(n, 0, "{what} {sim}: {n} allocations in 50 steps");
    }
}

#[test]
fn one_step_of_every_integrator_allocates_nothing() {
    // Friction and saturation on, so their branches run too.
    let effects = PAPER_HELIX_TOML.replace(
        "[controller.kinematic]",
        "[plant]\nfriction_viscous = 0.1\nfriction_coulomb = 0.3\ntorque_limit = \"continuous\"\n\n[controller.kinematic]",
    );
    let with = |sim: &str| effects.replace("integrator = \"semi-implicit\"\nstep = 0.001", sim);
    for (what, text) in [
        ("semi-implicit", effects.clone()),
        ("rk4", with("integrator = \"rk4\"\nstep = 1e-6")),
        ("radau5", with("integrator = \"radau5\"")),
        (
            "sampled with sensors and delay",
            format!(
                "{}\n[sensors]\nencoder_resolution = 1e-4\nnoise_q = 1e-5\nvelocity = \"filtered-difference\"\n",
                with("control = \"sampled\"\ndelay_periods = 2")
                    .replace("[robot]", "[robot]\narmature = 0.2")
            ),
        ),
    ] {
        let n = step_allocations(&text);
        assert_eq!(n, 0, "{what}: {n} allocations in 50 steps");
    }
}

#[test]
fn the_tick_and_the_held_plant_allocate_nothing() {
    let s = Scenario::paper();
    let mut sim = s.simulation();
    let mut x = sim.x().to_vec();
    let cl = sim.closed_loop_mut();
    let mut dx = vec![0.0; cl.dim()];
    let mut plant_x = x[..14].to_vec();
    let mut rk4_plant = Rk4::new(14);
    let mut radau = Radau5::new(cl.dim(), 1e-6, 1e-8);
    let mut xs = x.clone();
    cl.control(0.0, &x);
    let n = allocations_in(|| {
        for k in 0..50 {
            cl.control(k as f64 * 1e-3, &x);
        }
        cl.rhs(0.05, &x, &mut dx);
        let mut t = 0.05;
        radau.step_adaptive(cl, &mut t, &mut x, 0.06).unwrap();
        radau.dense(t, &mut xs);
        rk4_plant.step(&mut cl.plant(), t, &mut plant_x, 1e-4);
    });
    assert_eq!(n, 0, "{n} allocations on the per-tick path");
}

#[test]
fn every_law_steps_without_allocating() {
    let lambda = "type = \"lambda-tracking\"\nk_p = 5.0\nk_d = 5.0\nlambda = 0.1\nk0 = 1.0";
    for law in [
        "type = \"pd-gravity\"\nk_p = 100.0\nk_d = 20.0",
        "type = \"pid\"\nk_p = 100.0\nk_i = 50.0\nk_d = 20.0",
        "type = \"computed-torque\"\nk_p = 100.0\nk_d = 20.0",
        "type = \"computed-torque\"\nk_p = 100.0\nk_d = 20.0\nfriction_viscous = 0.1\nfriction_coulomb = 0.3",
    ] {
        let text = PAPER_HELIX_TOML.replace(lambda, law);
        assert!(text.contains(law));
        assert_steps_allocate_nothing_under_both_integrators(&text, law);
    }
}

#[test]
fn the_error_slowdown_of_the_path_speed_steps_without_allocating() {
    let lambda = "type = \"lambda-tracking\"\nk_p = 5.0\nk_d = 5.0\nlambda = 0.1\nk0 = 1.0";
    for law in [
        lambda,
        "type = \"pd-gravity\"\nk_p = 100.0\nk_d = 20.0",
        "type = \"pid\"\nk_p = 100.0\nk_i = 50.0\nk_d = 20.0",
    ] {
        let text = PAPER_HELIX_TOML.replace(lambda, law).replace(
            "[controller.kinematic]",
            "[controller.kinematic]\npath_speed = { type = \"error-slowdown\", e_ref = 0.005 }",
        );
        assert!(text.contains("error-slowdown") && text.contains(law));
        assert_steps_allocate_nothing_under_both_integrators(&text, law);
    }
}

#[test]
fn the_orthogonal_projection_steps_without_allocating_for_every_law_and_integrator() {
    // The helix 3 cm lower, so the closest point to p(q0) is inside the path (s > 0).
    let lambda = "type = \"lambda-tracking\"\nk_p = 5.0\nk_d = 5.0\nlambda = 0.1\nk0 = 1.0";
    let base = PAPER_HELIX_TOML
        .replace(
            "[path.profile]",
            "origin = [0.0, 0.0, -0.03]\n\n[path.profile]",
        )
        .replace("k_k = 50.0", "k_k = 10.0\nprojection = \"orthogonal\"")
        // 50 radau5 steps cover ~40 s here.
        .replace("duration = 30.0", "duration = 300.0");
    for law in [
        lambda,
        "type = \"pd-gravity\"\nk_p = 100.0\nk_d = 20.0",
        "type = \"pid\"\nk_p = 100.0\nk_i = 50.0\nk_d = 20.0",
        "type = \"computed-torque\"\nk_p = 100.0\nk_d = 20.0",
    ] {
        let text = base.replace(lambda, law);
        assert!(text.contains(law) && text.contains("orthogonal"));
        for sim in [
            "integrator = \"semi-implicit\"\nstep = 0.001",
            "integrator = \"radau5\"",
            "control = \"sampled\"",
        ] {
            let mut text = text.replace("integrator = \"semi-implicit\"\nstep = 0.001", sim);
            if sim.starts_with("control") {
                // The wrist's inertia is too small for explicit substeps (as above).
                text = text.replace("[robot]", "[robot]\narmature = 0.2");
            }
            let s = Scenario::from_toml(&text, "t.toml", "t", None).unwrap();
            let mut sim_ = s.simulation();
            sim_.step().unwrap();
            let n = allocations_in(|| {
                for _ in 0..50 {
                    sim_.step().unwrap();
                }
            });
            let cl = sim_.closed_loop();
            assert!(
                cl.projection_failure.is_none(),
                "{law} {sim}: {:?}",
                cl.projection_failure
            );
            assert!(
                cl.s > 0.0 && cl.out.e_d[0].abs() < 1e-9,
                "{law} {sim}: s = {}",
                cl.s
            );
            assert_eq!(n, 0, "{law} {sim}: {n} allocations in 50 steps");
        }
    }
}

#[test]
fn the_orientation_task_steps_without_allocating_for_every_law_that_takes_it() {
    let lambda = "type = \"lambda-tracking\"\nk_p = 5.0\nk_d = 5.0\nlambda = 0.1\nk0 = 1.0";
    let tasks = [
        "orientation = { goal = \"full\", k_o = 20.0 }",
        "orientation = { goal = \"full\", k_o = 20.0, rpy_deg = [0.0, 90.0, 0.0] }\nnull_space = { gain = 1.0 }\ndamping = { sigma_threshold = 0.5, mu_max = 0.1 }",
        "orientation = { goal = \"axis\", along = \"-N\", k_o = 20.0 }",
    ];
    for law in [
        lambda,
        "type = \"pd-gravity\"\nk_p = 100.0\nk_d = 20.0",
        "type = \"pid\"\nk_p = 100.0\nk_i = 50.0\nk_d = 20.0",
    ] {
        for task in tasks {
            let text = PAPER_HELIX_TOML
                .replace(lambda, law)
                .replace("k_k = 50.0", &format!("k_k = 50.0\n{task}"));
            assert!(text.contains(task));
            assert_steps_allocate_nothing_under_both_integrators(&text, &format!("{law} {task}"));
        }
    }
}

/// The allocations of a paper run of `duration` s streaming its CSV into `dir` (file-only or
/// not), and the rows the file got.
fn streamed_run_allocations(dir: &std::path::Path, duration: f64, file_only: bool) -> (u64, usize) {
    use frenet_sim::csv_stream::CsvStream;
    let set = frenet_sim::Override::parse(&format!("simulation.duration={duration:?}")).unwrap();
    let s = Scenario::paper_with(&[set]).unwrap();
    let mut sim = s.simulation();
    let path = dir.join("t.csv");
    let mut csv = if file_only {
        CsvStream::create_file_only(&path)
    } else {
        CsvStream::create(&path)
    }
    .unwrap();
    let mut result = None;
    let n = allocations_in(|| result = Some(sim.run_streaming(&mut csv, &mut |_| {})));
    let result = result.unwrap();
    assert!(
        csv.rows_streamed() >= 256,
        "{} rows streamed",
        csv.rows_streamed()
    );
    assert_eq!(
        result.recorder.rows() == 0,
        file_only,
        "a file-only run records nothing"
    );
    csv.finish(&result.recorder).unwrap();
    let rows = std::fs::read_to_string(&path).unwrap().lines().count() - 1;
    (n, rows)
}

#[test]
fn a_run_writing_its_csv_as_it_goes_allocates_the_same_for_any_length() {
    // What a run allocates is set up before its first step: a run 4× longer, recording every
    // sample and handing blocks of rows to the CSV thread, allocates exactly as often.
    let dir = std::env::temp_dir().join(format!("frenet-alloc-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (short, short_rows) = streamed_run_allocations(&dir, 1.0, false);
    let (long, long_rows) = streamed_run_allocations(&dir, 4.0, false);
    assert_eq!((short_rows, long_rows), (1001, 4001));
    assert_eq!(short, long, "allocations: {short} in 1 s, {long} in 4 s");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_file_only_csv_run_allocates_only_its_reserved_blocks_more_when_longer() {
    // A file-only stream reserves a block of 512 rows per 512 recorded (and one more) before
    // the first step: 4001 rows reserve 9, 1001 rows 3. Nothing else depends on the length.
    let dir = std::env::temp_dir().join(format!("frenet-alloc-csv-only-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (short, short_rows) = streamed_run_allocations(&dir, 1.0, true);
    let (long, long_rows) = streamed_run_allocations(&dir, 4.0, true);
    assert_eq!((short_rows, long_rows), (1001, 4001));
    assert_eq!(
        long - short,
        6,
        "allocations: {short} in 1 s, {long} in 4 s"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
