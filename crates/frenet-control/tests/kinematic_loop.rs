//! The kinematic stage alone on a synthetic arm p(q) = A·q + c (constant Jacobian A): with
//! q̇ = q̇_ref imposed, eq. (15) says e_d(t) = e^{−K_k t}·e_d(0) exactly.

use frenet_control::math::{Mat3xN, Vec3, VecN};
use frenet_control::{
    Cascade, ControlInput, ControlOutput, Controller, Damping, Frame, KinematicController,
    KinematicStage, LambdaTracking, ModelTerms, NullSpace, Status,
};

fn helix_frame(s: f64) -> Frame {
    let (a, b) = (0.5_f64, 0.05_f64);
    let c = (a * a + b * b).sqrt();
    let u = s / c;
    Frame::from_derivatives(
        Vec3::new(a * u.cos(), a * u.sin(), b * u),
        Vec3::new(-a * u.sin() / c, a * u.cos() / c, b / c),
        Vec3::new(-a * u.cos() / (c * c), -a * u.sin() / (c * c), 0.0),
        Vec3::new(a * u.sin() / c.powi(3), -a * u.cos() / c.powi(3), 0.0),
    )
}

fn arm() -> (Mat3xN, Vec3) {
    let a = Mat3xN::from_row_slice(&[
        0.3, -0.1, 0.2, 0.05, 0.1, 0.1, 0.4, -0.2, 0.1, 0.0, -0.3, 0.2, 0.1, 0.25, 0.2,
    ]);
    (a, Vec3::new(0.51, -0.02, 0.015))
}

fn stage(k_k: Vec3, kin: KinematicController) -> KinematicStage {
    KinematicStage::new(
        KinematicController { k_k, ..kin },
        Vec3::zeros(),
        Vec3::zeros(),
        5,
    )
}

fn input<'a>(
    frame: &'a Frame,
    p: &'a Vec3,
    j_v: &'a Mat3xN,
    q: &'a [f64],
    q_dot: &'a [f64],
    states: &'a [f64],
) -> ControlInput<'a> {
    ControlInput {
        t: 0.0,
        s: 0.0,
        s_dot_d: 0.25,
        frame,
        q,
        q_dot,
        p,
        j_v,
        // No orientation task here: the stage does not ask for R and J_ω.
        r: None,
        j_w: None,
        model: ModelTerms::default(),
        path_rates: None,
        states,
    }
}

/// Integrates (q, s) with q̇ = q̇_ref, ṡ = 0.25 by RK4 and returns e_d(t_end) and e_d(0).
fn run(c: &mut KinematicStage, t_end: f64, steps: usize) -> (Vec3, Vec3) {
    let (a, c0) = arm();
    let n = 5;
    let zero = VecN::zeros(n);
    let f = |x: &VecN, out: &mut KinematicStage| -> VecN {
        let q = x.rows(0, n).clone_owned();
        let s = x[n];
        let p = &a * &q + c0;
        let frame = helix_frame(s);
        out.update(&input(&frame, &p, &a, q.as_slice(), zero.as_slice(), &[]));
        let mut dx = VecN::zeros(n + 1);
        dx.rows_mut(0, n).copy_from(&out.q_dot_ref);
        dx[n] = 0.25;
        dx
    };
    let mut x = VecN::zeros(n + 1);
    let out = c;
    f(&x, out);
    let e0 = out.report.e_d;
    let h = t_end / steps as f64;
    for _ in 0..steps {
        let k1 = f(&x, out);
        let k2 = f(&(&x + &k1 * (h / 2.0)), out);
        let k3 = f(&(&x + &k2 * (h / 2.0)), out);
        let k4 = f(&(&x + &k3 * h), out);
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    f(&x, out);
    (out.report.e_d, e0)
}

#[test]
fn e_d_decays_exponentially_eq_15() {
    let k_k = Vec3::new(3.0, 5.0, 8.0);
    let (e, e0) = run(&mut stage(k_k, KinematicController::paper(k_k)), 0.5, 2000);
    assert!(
        e0.norm() > 1e-2,
        "the synthetic arm must start off the path"
    );
    for i in 0..3 {
        let expected = (-k_k[i] * 0.5).exp() * e0[i];
        assert!(
            (e[i] - expected).abs() < 1e-9,
            "component {i}: {} vs {}",
            e[i],
            expected
        );
    }
}

#[test]
fn null_space_term_leaves_eq_15_intact() {
    let k_k = Vec3::new(4.0, 4.0, 4.0);
    let kin = KinematicController {
        k_k,
        damping: None,
        null_space: Some(NullSpace {
            gain: 2.0,
            q_posture: VecN::from_vec(vec![0.3, -0.2, 0.1, 0.5, -0.4]),
        }),
    };
    let (e, e0) = run(&mut stage(k_k, kin), 0.5, 2000);
    for i in 0..3 {
        assert!((e[i] - (-4.0_f64 * 0.5).exp() * e0[i]).abs() < 1e-9);
    }
}

#[test]
fn pseudoinverse_is_a_right_inverse_and_damping_is_off_when_regular() {
    let (a, c0) = arm();
    let frame = helix_frame(0.2);
    let q = VecN::from_vec(vec![0.1, 0.2, -0.3, 0.4, 0.0]);
    let zero = VecN::zeros(5);
    let p = &a * &q + c0;
    let k_k = Vec3::new(50.0, 50.0, 50.0);
    let input = input(&frame, &p, &a, q.as_slice(), zero.as_slice(), &[]);
    let mut out = stage(k_k, KinematicController::paper(k_k));
    out.update(&input);
    // L q̇_ref = ḋ_d − K_k e_d − F, i.e. L L# = I on the range.
    let lhs = &out.coords.l * &out.q_dot_ref;
    let rhs = -k_k.component_mul(&out.report.e_d) - out.coords.f;
    assert!((lhs - rhs).norm() < 1e-12);
    let q_dot_paper = out.q_dot_ref.clone();
    // A damping threshold below σ_min changes nothing; one above it does.
    let dls = |eps| {
        stage(
            k_k,
            KinematicController {
                k_k,
                damping: Some(Damping {
                    sigma_threshold: eps,
                    mu_max: 0.05,
                }),
                null_space: None,
            },
        )
    };
    let sigma_min = out.report.sigma_min;
    let mut out = dls(sigma_min * 0.5);
    out.update(&input);
    assert_eq!(out.report.mu2, 0.0);
    assert_eq!(out.q_dot_ref, q_dot_paper);
    let mut out = dls(sigma_min * 2.0);
    out.update(&input);
    assert!(out.report.mu2 > 0.0);
    assert!((&out.q_dot_ref - &q_dot_paper).norm() > 1e-6);
    // σ_min is the smallest singular value of L (nalgebra's SVD as the oracle).
    let svd = out.coords.l.clone().svd(false, false);
    assert!((svd.singular_values.min() - sigma_min).abs() < 1e-12);
}

#[test]
fn singular_l_is_reported_not_a_panic() {
    let frame = helix_frame(0.0);
    let j_v = Mat3xN::zeros(5);
    let q = VecN::zeros(5);
    let p = Vec3::new(0.5, 0.0, 0.0);
    let k_k = Vec3::new(50.0, 50.0, 50.0);
    let law = LambdaTracking {
        k_p: VecN::from_element(5, 5.0),
        k_d: VecN::from_element(5, 5.0),
        lambda: 0.1,
        k_max: None,
    };
    let mut c = Cascade::new(stage(k_k, KinematicController::paper(k_k)), law, 1.0);
    let mut out = ControlOutput::for_controller(&c);
    let mut states = vec![0.0; c.state_names().len()];
    c.initial_states(&mut states);
    c.tick(
        &input(&frame, &p, &j_v, q.as_slice(), q.as_slice(), &states),
        &mut out,
    );
    assert_eq!(out.status, Status::Singular);
    assert_eq!(out.sigma_min, 0.0);
    assert!(out.u.iter().all(|x| x.is_finite()));
}
