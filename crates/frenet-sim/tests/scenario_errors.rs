//! Bad scenarios are refused before anything runs, with the field named.

use frenet_sim::Scenario;
use frenet_sim::scenario::PAPER_HELIX_TOML;

fn refuse(edit: &[(&str, &str)]) -> String {
    let mut text = PAPER_HELIX_TOML.to_string();
    for (from, to) in edit {
        assert!(
            text.contains(from),
            "test bug: {from:?} not in the scenario"
        );
        text = text.replacen(from, to, 1);
    }
    match Scenario::from_toml(&text, "bad.toml", "bad", None) {
        Ok(_) => panic!("accepted a bad scenario: {edit:?}"),
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.starts_with("bad.toml: "),
                "the message names the file: {msg}"
            );
            msg
        }
    }
}

fn assert_names(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "message {msg:?} should contain {p:?}");
    }
}

#[test]
fn the_paper_scenario_is_accepted() {
    let s = Scenario::from_toml(PAPER_HELIX_TOML, "paper.toml", "paper", None).unwrap();
    assert_eq!(s.n(), 7);
    match &s.dynamic() {
        frenet_sim::scenario::DynamicLaw::LambdaTracking { k_p, .. } => {
            assert_eq!(k_p, &vec![5.0; 7])
        }
        other => panic!("{other:?}"),
    }
    assert!((s.q0()[1] - 87.65_f64.to_radians()).abs() < 1e-15);
}

#[test]
fn unknown_keys_are_refused() {
    assert_names(&refuse(&[("name = ", "colour = 3\nname = ")]), &["colour"]);
    assert_names(
        &refuse(&[("k0 = 1.0", "k0 = 1.0\nkp = 5.0")]),
        &["controller.dynamic", "kp"],
    );
    assert_names(
        &refuse(&[("duration = 30.0", "duration = 30.0\ntime_step = 0.1")]),
        &["simulation", "time_step"],
    );
    assert_names(
        &refuse(&[("\na = 0.5", "\na = 0.5\nradius_m = 1")]),
        &["path", "radius_m"],
    );
}

#[test]
fn wrong_lengths_are_refused() {
    let msg = refuse(&[(
        "-1.34, 87.65, -3.02, 108.60, -1.54, -106.32, -87.16",
        "-1.34, 87.65, -3.02, 108.60, -1.54, -106.32",
    )]);
    assert_names(&msg, &["robot.q0_deg", "7", "6"]);
    assert_names(
        &refuse(&[("k_p = 5.0", "k_p = [5, 5, 5]")]),
        &["controller.dynamic.k_p", "7"],
    );
    assert_names(
        &refuse(&[("k_k = 50.0", "k_k = [50, 50]")]),
        &["controller.kinematic.k_k", "3"],
    );
    assert_names(
        &refuse(&[("q0_deg", "armature = [0.1, 0.1]\nq0_deg")]),
        &["robot.armature", "7"],
    );
}

#[test]
fn non_positive_gains_are_refused_with_their_index() {
    assert_names(
        &refuse(&[("k_p = 5.0", "k_p = [5, 5, 5, -1, 5, 5, 5]")]),
        &["controller.dynamic.k_p[3]", "positive"],
    );
    assert_names(
        &refuse(&[("k_d = 5.0", "k_d = 0")]),
        &["controller.dynamic.k_d", "positive"],
    );
    assert_names(
        &refuse(&[("lambda = 0.1", "lambda = 0.0")]),
        &["controller.dynamic.lambda"],
    );
    assert_names(
        &refuse(&[("k0 = 1.0", "k0 = -1.0")]),
        &["controller.dynamic.k0"],
    );
    assert_names(
        &refuse(&[("k_k = 50.0", "k_k = [50, 0, 50]")]),
        &["controller.kinematic.k_k[1]"],
    );
    assert_names(
        &refuse(&[("duration = 30.0", "duration = -3")]),
        &["simulation.duration"],
    );
    assert_names(
        &refuse(&[("step = 0.001", "step = 0")]),
        &["simulation.step"],
    );
    assert_names(
        &refuse(&[("every = 0.001", "every = 0")]),
        &["output.every"],
    );
    assert_names(
        &refuse(&[("every = 0.001", "every = 0.001\nformat = \"hdf5\"")]),
        &["output.format", "\"csv\" or \"parquet\"", "\"hdf5\""],
    );
    for (list, names) in [
        (
            "[]",
            &["output.figures", "non-empty list", "plots = false"][..],
        ),
        (
            "[\"svg\", \"pdf\"]",
            &["output.figures[1]", "\"svg\" or \"png\"", "\"pdf\""],
        ),
        ("[\"png\", \"png\"]", &["output.figures[1]", "listed twice"]),
        ("\"svg\"", &["output.figures"]),
    ] {
        let edit = format!("every = 0.001\nfigures = {list}");
        assert_names(&refuse(&[("every = 0.001", edit.as_str())]), names);
    }
}

#[test]
fn non_finite_numbers_are_refused() {
    assert_names(
        &refuse(&[("k0 = 1.0", "k0 = nan")]),
        &["controller.dynamic.k0"],
    );
    assert_names(
        &refuse(&[("lambda = 0.1", "lambda = inf")]),
        &["controller.dynamic.lambda"],
    );
    assert_names(
        &refuse(&[("q0_deg = [-1.34", "q0_deg = [nan")]),
        &["robot.q0_deg[0]", "finite"],
    );
    assert_names(
        &refuse(&[("k_d = 5.0", "k_d = [5, 5, 5, 5, 5, inf, 5]")]),
        &["controller.dynamic.k_d[5]"],
    );
}

#[test]
fn wrong_types_and_names_are_refused() {
    assert_names(
        &refuse(&[("k_d = 5.0", "k_d = \"five\"")]),
        &["controller.dynamic.k_d"],
    );
    assert_names(
        &refuse(&[("\"kinova-gen3\"", "\"kinova-gen4\"")]),
        &["robot.model", "kinova-gen3"],
    );
    assert_names(
        &refuse(&[("type = \"lambda-tracking\"", "type = \"pd\"")]),
        &["controller.dynamic.type", "lambda-tracking"],
    );
    assert_names(
        &refuse(&[("\"semi-implicit\"", "\"euler\"")]),
        &["simulation.integrator", "radau5"],
    );
    assert_names(
        &refuse(&[("[robot]", "[robot]\nurdf = \"x.urdf\"")]),
        &["robot", "not both"],
    );
    assert_names(
        &refuse(&[("every = 0.001", "every = 0.0015")]),
        &["output.every", "multiple"],
    );
    assert_names(
        &refuse(&[("duration = 30.0", "duration = 30.0\nrtol = 1e-6")]),
        &["simulation.rtol"],
    );
    assert_names(&refuse(&[("[simulation]", "[simulation\n")]), &["(syntax)"]);
}

/// A step that would be ignored is refused, and so is work beyond any reason (a typo such as
/// `duration = 1e30` would otherwise run for ever or fill the memory).
#[test]
fn ignored_steps_and_absurd_sizes_are_refused() {
    assert_names(
        &refuse(&[(
            "integrator = \"semi-implicit\"",
            "control = \"sampled\"\ncontrol_rate = 1000.0",
        )]),
        &["simulation.step", "sampled"],
    );
    assert_names(
        &refuse(&[("\"semi-implicit\"", "\"radau5\"")]),
        &["simulation.step", "radau5"],
    );
    assert_names(
        &refuse(&[("duration = 30.0", "duration = 1e30")]),
        &["simulation.step", "1e9"],
    );
    assert_names(
        &refuse(&[
            ("step = 0.001", "step = 1e-30"),
            ("every = 0.001", "every = 0.01"),
        ]),
        &["simulation.step", "integration steps"],
    );
    assert_names(
        &refuse(&[(
            "integrator = \"semi-implicit\"\nstep = 0.001",
            "control = \"sampled\"\ncontrol_rate = 1e30",
        )]),
        &["simulation.control_rate", "integration steps"],
    );
    assert_names(
        &refuse(&[(
            "integrator = \"semi-implicit\"\nstep = 0.001",
            "control = \"sampled\"\nsubsteps = 4000000000",
        )]),
        &["simulation.control_rate", "integration steps"],
    );
    // 10⁴ s at 1 ms: 10⁷ steps are fine, 10⁷ samples are not.
    assert_names(
        &refuse(&[("duration = 30.0", "duration = 1e4")]),
        &["output.every", "samples", "5e6"],
    );
    let ok = PAPER_HELIX_TOML
        .replace("duration = 30.0", "duration = 1e4")
        .replace("every = 0.001", "every = 0.01");
    Scenario::from_toml(&ok, "ok.toml", "ok", None).expect("10⁶ samples, 10⁷ steps");
    // The sampled controller records the plant step it uses.
    let sampled = PAPER_HELIX_TOML.replace(
        "integrator = \"semi-implicit\"\nstep = 0.001",
        "control = \"sampled\"\ncontrol_rate = 1000.0\nsubsteps = 4",
    );
    let s = Scenario::from_toml(&sampled, "s.toml", "s", None).expect("sampled");
    assert_eq!(
        s.integrator(),
        frenet_sim::scenario::IntegratorKind::Rk4 { step: 2.5e-4 }
    );
}

#[test]
fn bad_paths_are_refused_with_the_path_field() {
    assert_names(&refuse(&[("\na = 0.5", "\na = -0.5")]), &["path", "a"]);
    assert_names(
        &refuse(&[("s_dot = 0.25", "s_dot = -1")]),
        &["path", "s_dot"],
    );
}

#[test]
fn joint_locks_are_for_urdf_robots_and_name_real_joints() {
    assert_names(
        &refuse(&[(
            "model = \"kinova-gen3\"",
            "model = \"kinova-gen3\"\nlock = { joint_1 = 0.0 }",
        )]),
        &["robot.lock", "only used with `urdf`"],
    );
    let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../frenet-robot/tests/data/gripper_arm_3.urdf")
        .display()
        .to_string();
    let msg = refuse(&[(
        "model = \"kinova-gen3\"",
        &format!("urdf = \"{urdf}\"\ntip = \"tcp\"\nlock = {{ no_such_joint = 0.01 }}"),
    )]);
    assert_names(&msg, &["robot.lock", "no_such_joint"]);
}

#[test]
fn a_name_that_cannot_name_a_result_directory_is_refused() {
    for bad in ["", ".", "..", "../..", "/", " \n "] {
        let msg = refuse(&[("name = \"paper-helix\"", &format!("name = {bad:?}"))]);
        assert_names(
            &msg,
            &["bad.toml: name: ", "cannot name a result directory"],
        );
    }
    // The default, the file stem, is held to the same rule.
    let text = PAPER_HELIX_TOML.replacen("name = \"paper-helix\"\n", "", 1);
    let err = Scenario::from_toml(&text, "....toml", "...", None).unwrap_err();
    assert_names(&err.to_string(), &["name (the file stem)", "\"...\""]);
    // A name that only needs cleaning is kept as written (the directory is made from it).
    let text = PAPER_HELIX_TOML.replacen("\"paper-helix\"", "\"../a b\"", 1);
    let s = Scenario::from_toml(&text, "ok.toml", "ok", None).unwrap();
    assert_eq!(s.name(), "../a b");
}

#[test]
fn reproduces_names_the_paper_case_or_nothing() {
    let line = "reproduces = \"paper-section-5\"";
    let s = Scenario::from_toml(PAPER_HELIX_TOML, "paper.toml", "paper", None).unwrap();
    assert_eq!(s.reproduces(), Some("paper-section-5"));
    let msg = refuse(&[(line, "reproduces = \"the paper\"")]);
    assert_names(
        &msg,
        &[
            "bad.toml: reproduces: ",
            "\"paper-section-5\"",
            "\"the paper\"",
        ],
    );
    let text = PAPER_HELIX_TOML.replacen(line, "", 1);
    let s = Scenario::from_toml(&text, "own.toml", "own", None).unwrap();
    assert_eq!(s.reproduces(), None);
}

#[test]
fn list_positions_name_the_joint_and_tolerances_must_be_attainable() {
    assert_names(
        &refuse(&[("k_p = 5.0", "k_p = [5.0, 5.0, 5.0, -1.0, 5.0, 5.0, 5.0]")]),
        &["controller.dynamic.k_p[3]", "joint 4:", "found -1"],
    );
    assert_names(
        &refuse(&[("k_k = 50.0", "k_k = [50.0, 0.0, 50.0]")]),
        &["controller.kinematic.k_k[1]", "axis N"],
    );
    let radau = "integrator = \"radau5\"\nrtol = ";
    for (rtol, atol) in [("1e-15", "1e-18"), ("0.5", "1e-8")] {
        assert_names(
            &refuse(&[(
                "integrator = \"semi-implicit\"\nstep = 0.001",
                &format!("{radau}{rtol}\natol = {atol}"),
            )]),
            &["simulation.rtol", "1e-13 ≤ rtol < 0.1"],
        );
    }
}

#[test]
fn a_duration_too_long_for_the_step_is_blamed_on_the_duration() {
    assert_names(
        &refuse(&[("duration = 30.0", "duration = 1e12")]),
        &[
            "simulation.duration:",
            "integration steps",
            "simulation.step",
        ],
    );
}

#[test]
fn bad_orientation_tasks_are_refused_with_the_field() {
    let k = "k_k = 50.0";
    let with = |task: &str| format!("k_k = 50.0\norientation = {task}");
    let cases = [
        (
            "{ goal = \"full\", k_o = 0.0 }",
            "controller.kinematic.orientation.k_o",
        ),
        (
            "{ goal = \"twist\", k_o = 1.0 }",
            "controller.kinematic.orientation.goal",
        ),
        (
            "{ goal = \"axis\", k_o = 1.0, along = \"X\" }",
            "controller.kinematic.orientation.along",
        ),
        (
            "{ goal = \"axis\", k_o = 1.0, tool_axis = [0.0, 0.0, 0.0] }",
            "controller.kinematic.orientation.tool_axis",
        ),
        (
            "{ goal = \"axis\", k_o = 1.0, rpy_deg = [0.0, 0.0, 0.0] }",
            "controller.kinematic.orientation.rpy_deg",
        ),
        (
            "{ goal = \"full\", k_o = 1.0, along = \"B\" }",
            "controller.kinematic.orientation.along",
        ),
        (
            "{ goal = \"full\", k_o = 1.0, rpy_deg = [0.0, nan, 0.0] }",
            "controller.kinematic.orientation.rpy_deg[1]",
        ),
        ("{ goal = \"full\", k_o = 1.0, gain = 2.0 }", "gain"),
    ];
    for (task, field) in cases {
        let msg = refuse(&[(k, &with(task))]);
        assert_names(&msg, &[field]);
    }
    // Computed torque differentiates the position task alone.
    let lambda = "type = \"lambda-tracking\"\nk_p = 5.0\nk_d = 5.0\nlambda = 0.1\nk0 = 1.0";
    let msg = refuse(&[
        (k, &with("{ goal = \"full\", k_o = 1.0 }")),
        (
            lambda,
            "type = \"computed-torque\"\nk_p = 100.0\nk_d = 20.0",
        ),
    ]);
    assert_names(
        &msg,
        &["controller.kinematic.orientation", "computed-torque"],
    );
}

/// `[guards]` (frenet live's limits) set through the one override grammar (`--set`).
fn with_guards(sets: &[&str]) -> Result<Scenario, String> {
    let o: Vec<_> = sets
        .iter()
        .map(|s| frenet_sim::overrides::Override::parse(s).unwrap())
        .collect();
    Scenario::from_toml_with(PAPER_HELIX_TOML, "bad.toml", "bad", None, &o)
        .map_err(|e| e.to_string())
}

#[test]
fn guard_limits_are_validated_by_name() {
    for (set, parts) in [
        (
            "guards.e_d_max=-1",
            &["bad.toml: guards.e_d_max", "positive", "-1"][..],
        ),
        ("guards.torque_rate=0", &["guards.torque_rate", "positive"]),
        (
            "guards.torque_limit=[39, 39, 39, 39, 9, 9]",
            &["guards.torque_limit", "7"],
        ),
        (
            "guards.torque_limit=[39, 39, 39, 39, 9, 9, -9]",
            &["guards.torque_limit[6]", "joint 7"],
        ),
        (
            "guards.q_dot_limit=nan",
            &["guards.q_dot_limit", "positive"],
        ),
        (
            "guards.stop_damping=[5, 5, 5, 5, 2, 2, 0]",
            &["guards.stop_damping[6]"],
        ),
        ("guards.q_margin=-0.1", &["guards.q_margin", "non-negative"]),
        ("guards.k_max=0", &["guards.k_max", "positive"]),
        (
            "guards.torque_mode=halt",
            &["guards.torque_mode", "\"clamp\" or \"stop\"", "halt"],
        ),
        (
            "guards.missed_in_row=0",
            &["guards.missed_in_row", "positive whole number"],
        ),
        ("guards.missed_window=0", &["guards.missed_window"]),
        ("guards.stale_periods=0", &["guards.stale_periods"]),
        ("guards.stale_periods=-3", &["guards", "stale_periods"]),
        (
            "guards.missed_in_window=2000",
            &["guards.missed_in_window", "1000"],
        ),
        ("guards.still_time=0", &["guards.still_time", "positive"]),
        (
            "guards.still_q_dot=inf",
            &["guards.still_q_dot", "positive"],
        ),
        (
            "guards.stop_timeout=-2",
            &["guards.stop_timeout", "positive"],
        ),
        ("guards.max_seq_gap=1.5", &["guards", "max_seq_gap"]),
        ("guards.jitter=1", &["guards", "jitter"]),
    ] {
        let msg = with_guards(&[set])
            .err()
            .unwrap_or_else(|| panic!("{set} accepted"));
        assert_names(&msg, parts);
    }
    // Accepted and resolved one value per joint.
    let s = with_guards(&[
        "guards.torque_rate=2e3",
        "guards.stale_periods=7",
        "guards.torque_mode=stop",
    ])
    .unwrap();
    let g = s.guards();
    assert_eq!(g.torque_rate.as_deref(), Some(&[2e3; 7][..]));
    assert_eq!((g.stale_periods, g.torque_stop), (Some(7), Some(true)));
    assert_eq!(with_guards(&[]).unwrap().guards(), &Default::default());
}

#[test]
fn structural_errors_speak_of_tables_and_the_top_level() {
    let empty = Scenario::from_toml("", "empty.toml", "empty", None).unwrap_err();
    assert_eq!(
        empty.to_string(),
        "empty.toml: (top level): missing field `robot`"
    );
    let o = frenet_sim::Override::parse("simulation=3").unwrap();
    let e = Scenario::paper_with(&[o]).unwrap_err().to_string();
    assert_names(
        &e,
        &[
            "simulation: ",
            "expected a table",
            "(set by --set simulation=3)",
        ],
    );
    assert!(!e.contains("struct"), "{e}");
    // A key inside a number: named once, with what it is.
    let o = frenet_sim::Override::parse("controller.dynamic.k_p.x=3").unwrap();
    let e = Scenario::paper_with(&[o]).unwrap_err().to_string();
    assert_names(
        &e,
        &["controller.dynamic.k_p.x: 'controller.dynamic.k_p' is a float, not a table"],
    );
    // The paper case's explicit step, when switching to sampled control: how to switch.
    let o = frenet_sim::Override::parse("simulation.control=sampled").unwrap();
    let e = Scenario::paper_with(&[o]).unwrap_err().to_string();
    assert_names(
        &e,
        &["simulation.step: not used", "replace the whole table"],
    );
}
