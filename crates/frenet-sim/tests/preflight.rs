//! Checks before simulating (preflight.rs): what would end a run at t = 0 is refused with the
//! field and the reason; the reach bound is sound on random chains.

use frenet_robot::testing::{SplitMix64, random_chain, random_chain_urdf};
use frenet_robot::{Model, forward_kinematics, frame_position};
use frenet_sim::Scenario;
use frenet_sim::preflight::Reach;
use frenet_sim::scenario::PAPER_HELIX_TOML;

fn load(edit: &[(&str, &str)]) -> Result<Scenario, String> {
    let mut text = PAPER_HELIX_TOML.to_string();
    for (from, to) in edit {
        assert!(
            text.contains(from),
            "test bug: {from:?} not in the scenario"
        );
        text = text.replacen(from, to, 1);
    }
    Scenario::from_toml(&text, "s.toml", "s", None).map_err(|e| e.to_string())
}

const Q0_DEG: &str = "q0_deg = [-1.34, 87.65, -3.02, 108.60, -1.54, -106.32, -87.16]";

#[test]
fn q0_outside_the_joint_limits_is_refused_with_the_digits_that_show_it() {
    // Joint 6 of the Gen3 has limits ±2.09 rad: 2.0900012 is outside by 1.2e-6 rad.
    let q0 =
        "q0 = [-0.0233874, 1.5297811, -0.0527089, 1.8954276, -0.0268781, -2.0900012, -1.5212290]";
    let e = load(&[(Q0_DEG, q0)]).unwrap_err();
    assert!(
        e.starts_with("s.toml: robot.q0[5]: q6 = -2.0900012 rad is outside [-2.09, 2.09] rad"),
        "{e}"
    );
    // In degrees: the value as given is shown too.
    let e = load(&[(Q0_DEG, &Q0_DEG.replace("-106.32", "-119.75"))]).unwrap_err();
    assert!(
        e.starts_with(
            "s.toml: robot.q0_deg[5]: q6 = -2.090032 rad (-119.75°) is outside [-2.09, 2.09] rad"
        ),
        "{e}"
    );
    // Accepted when the run is told not to stop at the limits (it would not end at t = 0).
    let off = "[simulation.limits]\nstop_at_joint_limits = false\n";
    let s = load(&[(Q0_DEG, q0), ("[output]", &format!("{off}[output]"))]);
    assert!(s.is_ok(), "{s:?}");
}

#[test]
fn outside_digits_shows_the_first_digit_that_differs() {
    use frenet_sim::preflight::outside_digits;
    assert_eq!(outside_digits(-2.0900012, -2.09, 2.09), "-2.0900012");
    assert_eq!(outside_digits(2.5, -2.09, 2.09), "2.5");
    assert_eq!(
        outside_digits(-119.75_f64.to_radians(), -2.09, 2.09),
        "-2.090032"
    );
    assert_eq!(
        outside_digits(2.0900000000000003, -2.09, 2.09),
        "2.0900000000000003"
    );
}

/// A 1- or 2-joint arm cannot follow a 3-D path: refused by name, not simulated to t = 0.
#[test]
fn fewer_than_three_joints_are_refused() {
    let dir = std::env::temp_dir().join(format!("frenet-preflight-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for n in [1, 2] {
        let urdf = dir.join(format!("chain{n}.urdf"));
        std::fs::write(&urdf, random_chain_urdf(n, 7)).unwrap();
        let q0 = format!("q0 = {:?}", vec![0.1; n]);
        let robot = format!("urdf = \"{}\"\ntip = \"tip\"", urdf.display());
        let e = load(&[("model = \"kinova-gen3\"", &robot), (Q0_DEG, &q0)]).unwrap_err();
        assert!(
            e.starts_with(&format!(
                "s.toml: robot.urdf: the robot has {n} movable joint"
            )),
            "{e}"
        );
        assert!(e.contains("at least 3"), "{e}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_singular_start_is_refused() {
    // All joints at 0: the Gen3 stands straight up, J_v loses rank.
    let e = load(&[(Q0_DEG, "q0 = [0, 0, 0, 0, 0, 0, 0]")]).unwrap_err();
    assert!(
        e.starts_with("s.toml: robot.q0: the arm starts singular"),
        "{e}"
    );
}

#[test]
fn a_path_out_of_reach_is_refused_and_a_far_start_warned_of() {
    // The paper's helix moved 3 m away: the run would end at t = 0.
    let e = load(&[("\nb = 0.05", "\nb = 0.05\norigin = [3.0, 0.0, 0.0]")]).unwrap_err();
    assert!(
        e.starts_with("s.toml: path: out of the arm's reach at its start, s = 0.0000 m: "),
        "{e}"
    );
    assert!(
        e.contains("3.5116 m from the arm's shoulder") && e.contains("0.9274 m"),
        "{e}"
    );
    // The paper's helix rises 0.05·2π m a turn (0.47 m over 30 s); raised 0.75 m, it leaves the
    // reach during the run: accepted (the run is real up to there) with a warning that says when.
    let up = load(&[("\nb = 0.05", "\nb = 0.05\norigin = [0.0, 0.0, 0.75]")]).unwrap();
    let w = up
        .warnings()
        .iter()
        .find(|w| w.contains("leaves the arm's reach"));
    let w = w.unwrap_or_else(|| panic!("{:?}", up.warnings()));
    assert!(
        w.starts_with("s.toml: path: leaves the arm's reach at s = "),
        "{w}"
    );
    let t: f64 = w
        .split("t = ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(t > 1.0 && t < 30.0, "{w}");
    // Long runs of the paper's case are accepted the same way.
    let long = load(&[("duration = 30.0", "duration = 100.0")]).unwrap();
    assert!(
        long.warnings()
            .iter()
            .any(|w| w.contains("leaves the arm's reach")),
        "{:?}",
        long.warnings()
    );
    // Within reach but 10 cm above the start: accepted with a warning naming the field.
    let s = load(&[("\nb = 0.05", "\nb = 0.05\norigin = [0.0, 0.0, 0.1]")]).unwrap();
    assert_eq!(s.warnings().len(), 1, "{:?}", s.warnings());
    assert!(
        s.warnings()[0].starts_with("s.toml: robot.q0_deg: the guidance point starts 0.1"),
        "{}",
        s.warnings()[0]
    );
    // The paper's case: no warning.
    assert!(load(&[]).unwrap().warnings().is_empty());
}

fn tip_position(model: &Model, q: &[f64]) -> nalgebra::Vector3<f64> {
    let mut data = model.new_data();
    forward_kinematics(model, &mut data, q);
    frame_position(model, &data, model.tip())
}

/// The reach bound is the same from every configuration and no configuration exceeds it
/// (random chains with revolute, continuous and prismatic joints, prismatic travel ±3 m).
#[test]
fn the_reach_bound_holds_for_every_configuration() {
    let mut rng = SplitMix64::new(11);
    for seed in 0..40 {
        let n = 3 + (seed as usize % 6);
        let model = random_chain(n, seed);
        let mut data = model.new_data();
        let bound = |data: &mut frenet_robot::Data, q: &[f64]| Reach::of(&model, data, q).unwrap();
        let first = bound(&mut data, &vec![0.0; n]);
        let mut max_ratio = 0.0_f64;
        for _ in 0..300 {
            let q = rng.vector(n, -3.0, 3.0);
            let again = bound(&mut data, &q);
            assert!(
                (again.radius - first.radius).abs() <= 1e-12 * first.radius
                    && again.distance(&first.centre) <= 1e-12 * first.radius.max(1.0),
                "seed {seed}: the bound moved with q"
            );
            let d = first.distance(&tip_position(&model, &q));
            assert!(
                d <= first.radius * (1.0 + 1e-12),
                "seed {seed}: {d} > {}",
                first.radius
            );
            max_ratio = max_ratio.max(d / first.radius);
        }
        assert!(
            max_ratio > 0.3,
            "seed {seed}: the bound is loose ({max_ratio})"
        );
    }
    // The Gen3: Kinova gives a reach of 902 mm; the bound is a little above what is reached.
    let gen3 = Model::builtin("kinova-gen3").unwrap();
    let mut data = gen3.new_data();
    let b = Reach::of(&gen3, &mut data, &[0.0; 7]).unwrap();
    let mut max_d = 0.0_f64;
    for _ in 0..20_000 {
        let q = rng.vector(7, -3.2, 3.2);
        max_d = max_d.max(b.distance(&tip_position(&gen3, &q)));
    }
    eprintln!(
        "Gen3: reach bound {} m, farthest of 20000 random q {max_d} m",
        b.radius
    );
    assert!(max_d <= b.radius, "{max_d} > {}", b.radius);
    assert!(
        b.radius < 1.2 && max_d > 0.9 * b.radius,
        "R = {}, max = {max_d}",
        b.radius
    );
}
