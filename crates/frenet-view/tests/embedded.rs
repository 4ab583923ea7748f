//! The page's embedded data: every frame is a recorded row (t, q, p as in the run's columns, to
//! the rounding of the format), and the tip composed from the embedded joint placements with
//! the page's formula (docs/view.md) is the recorded p = k(q) to 1e-6 m — on the paper case
//! and on random chains with prismatic joints and fixed joints merged.

use frenet_robot::{Model, forward_kinematics, frame_position};
use frenet_view::{ViewOptions, ViewRun, frame_rows, render_html, view_data};
use nalgebra::{Matrix3, Vector3};
use serde_json::Value;

fn m3(v: &Value) -> Matrix3<f64> {
    let a: Vec<f64> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    Matrix3::from_row_slice(&a)
}
fn v3(v: &Value) -> Vector3<f64> {
    let a: Vec<f64> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    Vector3::new(a[0], a[1], a[2])
}
fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// The page's forward kinematics written again here (view.js `fk`, `framePose`): the tip frame
/// of the embedded model at q.
fn tip_from_embedded(model: &Value, q: &[f64]) -> Vector3<f64> {
    let mut w = Matrix3::identity();
    let mut o = Vector3::zeros();
    let mut rot = Vec::new();
    let mut pos = Vec::new();
    for (i, b) in model["bodies"].as_array().unwrap().iter().enumerate() {
        let r = m3(&b["rot"]);
        let mut t = v3(&b["trans"]);
        let r_joint = if b["prismatic"].as_bool().unwrap() {
            t += r.column(2) * q[i];
            r
        } else {
            let (s, c) = q[i].sin_cos();
            r * Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
        };
        o += w * t;
        w *= r_joint;
        rot.push(w);
        pos.push(o);
    }
    let f = &model["frames"][model["tip"].as_u64().unwrap() as usize];
    match f["body"].as_i64().unwrap() {
        -1 => v3(&f["trans"]),
        b => pos[b as usize] + rot[b as usize] * v3(&f["trans"]),
    }
}

fn columns(model: &Model, qs: &[Vec<f64>], dt: f64) -> (Vec<String>, Vec<Vec<f64>>) {
    let n = model.nq();
    let mut names = vec!["t".to_string()];
    names.extend((1..=n).map(|i| format!("q{i}")));
    names.extend(["p_x", "p_y", "p_z", "e_d_norm"].map(String::from));
    let mut cols = vec![Vec::new(); names.len()];
    let mut data = model.new_data();
    for (k, q) in qs.iter().enumerate() {
        forward_kinematics(model, &mut data, q);
        let p = frame_position(model, &data, model.tip());
        cols[0].push(k as f64 * dt);
        for i in 0..n {
            cols[1 + i].push(q[i]);
        }
        for j in 0..3 {
            cols[1 + n + j].push(p[j]);
        }
        cols[4 + n].push(1e-3 * (k as f64).sin().abs());
    }
    (names, cols)
}

/// Every frame's t, q and p are the recorded row's; the embedded placements give p again.
/// The columns as the CLI's table holds them.
fn shared(cols: &[Vec<f64>]) -> Vec<std::sync::Arc<[f64]>> {
    cols.iter().map(|c| c.as_slice().into()).collect()
}

fn check(run: &Value, names: &[String], cols: &[Vec<f64>], n: usize) -> usize {
    let col = |name: &str| &cols[names.iter().position(|c| c == name).unwrap()];
    let rows: Vec<usize> = run["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_u64().unwrap() as usize)
        .collect();
    let (t, q, p) = (nums(&run["t"]), nums(&run["q"]), nums(&run["p"]));
    assert_eq!(t.len(), rows.len());
    assert_eq!(q.len(), rows.len() * n);
    let mut worst = 0.0f64;
    for (k, &row) in rows.iter().enumerate() {
        assert!((t[k] - col("t")[row]).abs() <= 1e-9, "frame {k}: t");
        let qk = &q[k * n..(k + 1) * n];
        for i in 0..n {
            assert!(
                (qk[i] - col(&format!("q{}", i + 1))[row]).abs() <= 0.5e-9 + 1e-15,
                "frame {k}: q{}",
                i + 1
            );
        }
        let recorded = Vector3::new(col("p_x")[row], col("p_y")[row], col("p_z")[row]);
        for j in 0..3 {
            assert!((p[3 * k + j] - recorded[j]).abs() <= 0.5e-8 + 1e-15);
        }
        let tip = tip_from_embedded(&run["model"], qk);
        worst = worst.max((tip - recorded).norm());
    }
    assert!(
        worst <= 1e-6,
        "tip from the embedded model vs p: {worst:e} m"
    );
    rows.len()
}

#[test]
fn paper_case_frames_are_recorded_rows_and_the_embedded_model_gives_p() {
    let o = frenet_sim::Override::parse("simulation.duration=0.6").unwrap();
    let scenario = frenet_sim::Scenario::paper_with(&[o]).unwrap();
    let result = frenet_sim::simulate(&scenario, true, &mut |_| {});
    let rec = &result.recorder;
    let names = rec.names().to_vec();
    let cols: Vec<Vec<f64>> = (0..names.len()).map(|j| rec.column(j).collect()).collect();
    let run = ViewRun {
        label: "paper".into(),
        model: scenario.model(),
        urdf: Model::builtin_urdf("kinova-gen3").map(str::to_string),
        names: &names,
        cols: &shared(&cols),
        path: Some(scenario.built_path()),
        bands: vec![("E_norm".into(), 0.4)],
    };
    let data = view_data(&[run], &ViewOptions::default()).unwrap();
    let r = &data["runs"][0];
    // 0.6 s at 1 ms, a frame every 20 ms: 31 frames.
    assert_eq!(check(r, &names, &cols, 7), 31);
    // The Serret–Frenet frame at s(t) is orthonormal and right-handed (B = T × N).
    let sf = nums(&r["sf"]);
    for k in 0..31 {
        let v = |j: usize| {
            Vector3::new(
                sf[9 * k + 3 * j],
                sf[9 * k + 3 * j + 1],
                sf[9 * k + 3 * j + 2],
            )
        };
        assert!((v(0).cross(&v(1)) - v(2)).norm() < 1e-5);
        assert!((v(0).norm() - 1.0).abs() < 1e-5);
    }
    // Every non-kinematic column is a signal; the band is kept.
    let signals: Vec<&str> = r["signals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    for c in ["e_d_norm", "e_q_dot7", "K", "s", "u1", "sigma_min"] {
        assert!(signals.contains(&c), "{c} missing from {signals:?}");
    }
    assert!(!signals.contains(&"q1") && !signals.contains(&"p_x") && !signals.contains(&"t"));
    assert_eq!(r["bands"][0]["column"], "E_norm");
}

#[test]
fn random_chains_with_prismatic_joints() {
    for (n, seed) in [(1, 3), (4, 11), (7, 29), (10, 5)] {
        let model = frenet_robot::testing::random_chain(n, seed);
        let qs: Vec<Vec<f64>> = (0..40)
            .map(|k| {
                (0..n)
                    .map(|i| ((k * 7 + i * 13) as f64 * 0.37).sin() * 1.3)
                    .collect()
            })
            .collect();
        let (names, cols) = columns(&model, &qs, 0.01);
        let run = ViewRun {
            label: format!("chain {n}"),
            model: &model,
            urdf: None,
            names: &names,
            cols: &shared(&cols),
            path: None,
            bands: Vec::new(),
        };
        let data = view_data(&[run], &ViewOptions::default()).unwrap();
        // 0.39 s at 10 ms, a frame every 20 ms: 20 frames and the last row.
        assert_eq!(check(&data["runs"][0], &names, &cols, n), 21);
    }
}

#[test]
fn urdf_visuals_are_embedded_on_their_links() {
    let urdf = r#"<robot name="two">
      <material name="blue"><color rgba="0 0 1 1"/></material>
      <link name="base"><visual><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry></visual></link>
      <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
        <visual><origin xyz="0 0 0.2" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="0.4"/></geometry><material name="blue"/></visual>
        <visual><geometry><mesh filename="package://x/y.stl"/></geometry></visual></link>
      <link name="tip"><visual><geometry><sphere radius="0.04"/></geometry></visual></link>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
      <joint name="j2" type="fixed"><parent link="l1"/><child link="tip"/><origin xyz="0.4 0 0"/></joint>
    </robot>"#;
    let model = Model::from_urdf_str(urdf, Some("tip")).unwrap();
    let (names, cols) = columns(&model, &[vec![0.0], vec![0.5]], 0.1);
    let run = ViewRun {
        label: "two".into(),
        model: &model,
        urdf: Some(urdf.into()),
        names: &names,
        cols: &shared(&cols),
        path: None,
        bands: Vec::new(),
    };
    let data = view_data(&[run], &ViewOptions::default()).unwrap();
    let m = &data["runs"][0]["model"];
    let vis = m["visuals"].as_array().unwrap();
    // The mesh is skipped (the page loads no file).
    let shapes: Vec<&str> = vis.iter().map(|v| v["shape"].as_str().unwrap()).collect();
    assert_eq!(shapes, ["box", "cylinder", "sphere"]);
    let frame_name = |v: &Value| m["frames"][v["frame"].as_u64().unwrap() as usize]["name"].clone();
    assert_eq!(frame_name(&vis[0]), "base");
    assert_eq!(frame_name(&vis[1]), "l1");
    assert_eq!(frame_name(&vis[2]), "tip");
    assert_eq!(nums(&vis[1]["size"]), [0.03, 0.4]);
    assert_eq!(nums(&vis[1]["rgba"]), [0.0, 0.0, 1.0, 1.0]);
    // rpy = (0, π/2, 0): the cylinder's axis (local z) along the link's x.
    let r = m3(&vis[1]["rot"]);
    assert!((r.column(2) - Vector3::x()).norm() < 1e-12);
}

#[test]
fn the_page_holds_the_data_and_no_label_ends_its_script() {
    let model = frenet_robot::testing::random_chain(3, 1);
    let qs: Vec<Vec<f64>> = (0..5).map(|k| vec![k as f64 * 0.1; 3]).collect();
    let (names, cols) = columns(&model, &qs, 0.01);
    let label = "</script><script>alert(1)</script> {{script}}";
    let cols = shared(&cols);
    let run = || ViewRun {
        label: label.into(),
        model: &model,
        urdf: None,
        names: &names,
        cols: &cols,
        path: None,
        bands: Vec::new(),
    };
    let html = render_html(&[run()], &ViewOptions::default()).unwrap();
    let start = html
        .find(r#"<script type="application/json" id="frenet-data">"#)
        .unwrap();
    let body = &html[start..];
    let body = &body[body.find('>').unwrap() + 1..];
    let json = &body[..body.find("</script>").unwrap()];
    let parsed: Value = serde_json::from_str(json).unwrap();
    assert_eq!(
        parsed,
        view_data(&[run()], &ViewOptions::default()).unwrap()
    );
    assert_eq!(parsed["runs"][0]["label"], label);
    // One script element of code: the page's own, and no placeholder left.
    assert_eq!(html.matches("<script>").count(), 1);
    assert!(!json.contains('<'));
    assert!(!html.contains("{{data}}") && !html.contains("{{style}}"));
    assert!(html.contains("&lt;/script&gt;"));
    // Nothing is fetched: no URL to another place in the page.
    for bad in ["http://", "https://", "src=", "import ", "fetch("] {
        assert!(!html.contains(bad), "the page contains {bad:?}");
    }
}

#[test]
fn bad_columns_are_refused_with_the_run_and_the_column() {
    let model = frenet_robot::testing::random_chain(2, 1);
    let names: Vec<String> = ["t", "q1"].map(String::from).to_vec();
    let cols = vec![vec![0.0, 0.1], vec![0.0, 0.1]];
    let run = ViewRun {
        label: "short".into(),
        model: &model,
        urdf: None,
        names: &names,
        cols: &shared(&cols),
        path: None,
        bands: Vec::new(),
    };
    let e = view_data(&[run], &ViewOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("short") && e.contains("'q2'"), "{e}");
    let _ = frame_rows(&[], &ViewOptions::default());
}
