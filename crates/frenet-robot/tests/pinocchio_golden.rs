//! Golden data from Pinocchio 4.1 (tools/pinocchio): the Gen3 and a random chain with lumped
//! fixed links and arbitrary axes (generate_golden.py), the built-in Gen3 against Kinova's own
//! URDF (generate_kinova_reference.py), and an arm with a gripper whose joints off the chain are
//! locked, against Pinocchio's reduced models (generate_reduced.py); matched to 1e-9. The tests
//! read only the committed JSON.

use std::collections::BTreeMap;

use frenet_robot::testing::{gripper_arm_urdf, random_chain, random_chain_urdf};
use frenet_robot::{
    Model, UrdfOptions, aba, coriolis_matrix, crba, forward_dynamics, gravity, pose_and_jacobian,
    position_and_jacobian, rnea,
};
use serde_json::Value;

fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn rows_of(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vec_of).collect()
}

/// The largest |frenet − Pinocchio| of each quantity over all cases.
#[derive(Default, Debug)]
struct MaxDiff(BTreeMap<&'static str, f64>);

impl MaxDiff {
    fn see(&mut self, what: &'static str, d: f64) {
        let e = self.0.entry(what).or_insert(0.0);
        *e = e.max(d);
    }
}

/// Checks `model` against `cases` (each |x − y| ≤ 1e-9 · max(|y|, 1)) at the frame `frame`.
fn check(model: &Model, frame: &str, nq: usize, cases: &Value) -> MaxDiff {
    assert_eq!(nq, model.nq());
    let frame = model.frame_id(frame).unwrap();
    let cases = cases.as_array().unwrap();
    assert!(cases.len() >= 10);
    let n = model.nq();
    let mut d = model.new_data();
    let tol = 1e-9;
    let mut max = MaxDiff::default();
    let mut close = |x: f64, y: f64, what: &'static str, detail: &dyn Fn() -> String, k: usize| {
        max.see(what, (x - y).abs());
        assert!(
            (x - y).abs() <= tol * y.abs().max(1.0),
            "case {k}: {what}{}: {x} vs Pinocchio {y}",
            detail()
        );
    };
    for (k, c) in cases.iter().enumerate() {
        let (q, v, a, tau) = (
            vec_of(&c["q"]),
            vec_of(&c["v"]),
            vec_of(&c["a"]),
            vec_of(&c["tau"]),
        );
        let (p, rot) = pose_and_jacobian(model, &mut d, &q, frame);
        let p_only = position_and_jacobian(model, &mut d, &q, frame);
        assert_eq!(p, p_only, "case {k}: the two fast paths disagree on p");
        let pp = vec_of(&c["p"]);
        let rp = rows_of(&c["rot"]);
        for r in 0..3 {
            for j in 0..3 {
                close(rot[(r, j)], rp[r][j], "R", &|| format!("[{r}][{j}]"), k);
            }
        }
        let jac = rows_of(&c["jac"]);
        for r in 0..3 {
            close(p[r], pp[r], "p", &|| format!("[{r}]"), k);
        }
        for r in 0..6 {
            for j in 0..n {
                close(d.jac[(r, j)], jac[r][j], "J", &|| format!("[{r}][{j}]"), k);
            }
        }
        let m = crba(model, &mut d, &q).clone();
        let cm = coriolis_matrix(model, &mut d, &q, &v).clone();
        let (mp, cp) = (rows_of(&c["m"]), rows_of(&c["c"]));
        for i in 0..n {
            for j in 0..n {
                close(m[(i, j)], mp[i][j], "M", &|| format!("[{i}][{j}]"), k);
                close(cm[(i, j)], cp[i][j], "C", &|| format!("[{i}][{j}]"), k);
            }
        }
        let g = gravity(model, &mut d, &q).clone();
        let t = rnea(model, &mut d, &q, &v, &a).clone();
        let qdd = forward_dynamics(model, &mut d, &q, &v, &tau).clone();
        let qdd_art = aba(model, &mut d, &q, &v, &tau).clone();
        let (gp, tp, ap) = (vec_of(&c["g"]), vec_of(&c["rnea"]), vec_of(&c["aba"]));
        for i in 0..n {
            close(g[i], gp[i], "g", &|| format!("[{i}]"), k);
            close(t[i], tp[i], "rnea", &|| format!("[{i}]"), k);
            close(qdd[i], ap[i], "forward_dynamics", &|| format!("[{i}]"), k);
            close(qdd_art[i], ap[i], "aba", &|| format!("[{i}]"), k);
        }
    }
    max
}

fn check_doc(model: &Model, json: &str) -> MaxDiff {
    let doc: Value = serde_json::from_str(json).unwrap();
    let nq = doc["nq"].as_u64().unwrap() as usize;
    check(model, doc["frame"].as_str().unwrap(), nq, &doc["cases"])
}

#[test]
fn gen3_matches_pinocchio() {
    let model = Model::builtin("kinova-gen3").unwrap();
    let max = check_doc(&model, include_str!("data/pinocchio_gen3.json"));
    eprintln!("Gen3, max |frenet − Pinocchio|: {max:?}");
}

#[test]
fn random_chain_matches_pinocchio() {
    // The committed URDF that Pinocchio loaded is the one the generator writes.
    assert_eq!(
        include_str!("data/random_chain_7_42.urdf"),
        random_chain_urdf(7, 42)
    );
    let model = random_chain(7, 42);
    let max = check_doc(&model, include_str!("data/pinocchio_random_chain.json"));
    eprintln!("random chain, max |frenet − Pinocchio|: {max:?}");
}

/// The built-in Gen3 (written by the project from Kinova's figures) against Pinocchio on
/// Kinova's own URDF: the transcription and its loading are right to 1e-9.
#[test]
fn builtin_gen3_matches_pinocchio_on_kinovas_urdf() {
    let json = include_str!("data/pinocchio_kinova_urdf.json");
    let doc: Value = serde_json::from_str(json).unwrap();
    assert!(
        doc["model"]
            .as_str()
            .unwrap()
            .starts_with("Kinova's gen3.urdf")
    );
    let model = Model::builtin("kinova-gen3").unwrap();
    let max = check_doc(&model, json);
    eprintln!("built-in Gen3 vs Pinocchio on Kinova's URDF, max |difference|: {max:?}");
}

/// An arm with a gripper, massless links and a massless rotor: the joints off the chain are
/// locked at the positions Pinocchio's script worked out independently (defaults, mimic,
/// limits, given), and the model equals Pinocchio's `buildReducedModel`.
#[test]
fn gripper_arm_matches_pinocchio_reduced_model() {
    let xml = include_str!("data/gripper_arm_3.urdf");
    assert_eq!(xml, gripper_arm_urdf(3));
    let doc: Value = serde_json::from_str(include_str!("data/pinocchio_gripper_arm.json")).unwrap();
    let frame = doc["frame"].as_str().unwrap();
    let variants = doc["variants"].as_array().unwrap();
    assert_eq!(variants.len(), 3);
    for variant in variants {
        let name = variant["name"].as_str().unwrap();
        let mut options = UrdfOptions::new();
        for (joint, x) in variant["given"].as_object().unwrap() {
            options = options.lock(joint.clone(), x.as_f64().unwrap());
        }
        let model = Model::from_urdf_str_with(xml, Some(frame), &options).unwrap();
        // The same joints locked at the same positions, and the same joints left.
        let expected: BTreeMap<String, f64> = variant["locked"]
            .as_object()
            .unwrap()
            .iter()
            .map(|(k, v)| (k.clone(), v.as_f64().unwrap()))
            .collect();
        let ours: BTreeMap<String, f64> = model
            .locked_joints()
            .iter()
            .map(|l| (l.name.clone(), l.position))
            .collect();
        assert_eq!(
            ours.len(),
            expected.len(),
            "{name}: {ours:?} vs {expected:?}"
        );
        for (joint, x) in &expected {
            assert!(
                (ours[joint] - x).abs() < 1e-15,
                "{name}: {joint}: {} vs {x}",
                ours[joint]
            );
        }
        let joints: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
        let theirs: Vec<&str> = variant["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j.as_str().unwrap())
            .collect();
        assert_eq!(joints, theirs, "{name}");
        let nq = variant["nq"].as_u64().unwrap() as usize;
        let max = check(&model, frame, nq, &variant["cases"]);
        eprintln!("gripper arm ({name}), max |frenet − Pinocchio reduced|: {max:?}");
    }
}
