//! The orientation task (docs/orientation.md) on a synthetic arm: p = A q + c, and a tool whose
//! angular velocity is ω = G q̇ (constant J_ω = G), R integrated with the exact exponential.
//! Properties: the error's kinematics against finite differences (eqs. 22, 26), the decay
//! ‖e(t)‖ = e^{−k_o t}‖e(0)‖ with q̇ = q̇_ref imposed (eqs. 23, 28), e_d(t) = e^{−K_k t}e_d(0)
//! kept (eq. 15), the null-space term invisible to both tasks, log_vee inverting exp.

use frenet_control::math::{Mat3, Mat3xN, Vec3, VecN};
use frenet_control::orientation::{OrientationCoords, darboux, log_vee};
use frenet_control::{
    ControlInput, Frame, KinematicController, KinematicStage, ModelTerms, NullSpace,
    OrientationGoal, OrientationTask, SfAxis,
};
use nalgebra::Rotation3;

const N: usize = 7;
const S_DOT: f64 = 0.25;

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

fn jacobians() -> (Mat3xN, Mat3xN, Vec3) {
    let a = Mat3xN::from_row_slice(&[
        0.3, -0.1, 0.2, 0.05, 0.1, 0.1, 0.02, 0.4, -0.2, 0.1, 0.0, -0.3, 0.2, 0.05, 0.1, 0.25, 0.2,
        -0.1, 0.05, 0.1, -0.03,
    ]);
    let g = Mat3xN::from_row_slice(&[
        0.1, 0.9, -0.2, 0.3, 0.0, 0.7, 0.2, -0.3, 0.1, 0.8, 0.2, 0.6, -0.1, 0.4, 0.9, 0.2, 0.1,
        -0.4, 0.3, 0.5, 0.6,
    ]);
    (a, g, Vec3::new(0.51, -0.02, 0.015))
}

fn exp(w: Vec3) -> Mat3 {
    *Rotation3::from_scaled_axis(w).matrix()
}

fn input<'a>(
    frame: &'a Frame,
    p: &'a Vec3,
    j_v: &'a Mat3xN,
    r: &'a Mat3,
    j_w: &'a Mat3xN,
    q: &'a [f64],
) -> ControlInput<'a> {
    ControlInput {
        t: 0.0,
        s: 0.0,
        s_dot_d: S_DOT,
        frame,
        q,
        q_dot: q,
        p,
        j_v,
        r: Some(r),
        j_w: Some(j_w),
        model: ModelTerms::default(),
        path_rates: None,
        states: &[],
    }
}

/// J_l⁻¹(φ) of SO(3): ė = J_l⁻¹(e) ω for Ė = [ω]× E.
fn left_jacobian_inv(phi: &Vec3) -> Mat3 {
    let t = phi.norm();
    let k = phi.cross_matrix();
    let c = 1.0 / (t * t) - (1.0 + t.cos()) / (2.0 * t * t.sin());
    Mat3::identity() - 0.5 * k + c * k * k
}

#[test]
fn log_vee_inverts_exp_from_zero_to_pi() {
    for (i, theta) in [
        0.0,
        1e-10,
        1e-4,
        0.3,
        1.5,
        2.9,
        3.1,
        std::f64::consts::PI - 1e-4,
        std::f64::consts::PI - 1e-9,
    ]
    .into_iter()
    .enumerate()
    {
        let u = Vec3::new(0.3, -0.5 + 0.1 * i as f64, 0.8).normalize();
        let e = log_vee(&exp(u * theta));
        assert!(
            (e - u * theta).norm() < 1e-8,
            "θ = {theta}: {e} vs {}",
            u * theta
        );
    }
}

/// Below 2.87° log_vee sums θ/sin θ as its series instead of atan2: equal to the atan2 form
/// θ/sin θ·v (computed here from the same E) to rounding, on both sides of the switch.
#[test]
fn log_vee_series_equals_the_atan2_form() {
    for k in 0..=400 {
        let theta = 0.06 * (k as f64 / 400.0).powi(3) + 1e-12;
        let u = Vec3::new(0.3, -0.5 + 0.002 * k as f64, 0.8).normalize();
        let e = exp(u * theta);
        let v = 0.5
            * Vec3::new(
                e[(2, 1)] - e[(1, 2)],
                e[(0, 2)] - e[(2, 0)],
                e[(1, 0)] - e[(0, 1)],
            );
        let (s, c) = (v.norm(), 0.5 * (e.trace() - 1.0));
        let want = v * (s.atan2(c) / s);
        let got = log_vee(&e);
        assert!(
            (got - want).norm() <= 4.0 * f64::EPSILON * want.norm(),
            "θ = {theta}: {got} vs {want}"
        );
    }
}

/// Along q(t) = q0 + v t, R(t) = exp(t [G v]×) R_c, s(t) = s0 + ṡ t: central differences of R̃,
/// e (full) and e (axis) against ω̃ = L_o v + F_o, J_l⁻¹(e) ω̃ and L_a v + F_a.
#[test]
fn error_kinematics_equal_central_differences() {
    let (_, g, _) = jacobians();
    let v = VecN::from_vec(vec![0.3, -0.2, 0.5, 0.1, -0.4, 0.2, 0.35]);
    let omega = &g * &v;
    let r_c = exp(Vec3::new(0.4, -1.1, 0.7));
    let r_0 = exp(Vec3::new(-0.2, 0.5, 0.9));
    let r_at = |t: f64| exp(omega * t) * r_c;
    let s_at = |t: f64| 0.2 + S_DOT * t;
    let full = OrientationGoal::Full { r_0: Some(r_0) };
    let axis = OrientationGoal::Axis {
        tool_axis: Vec3::new(0.0, 0.0, 1.0),
        along: SfAxis {
            index: 1,
            sign: -1.0,
        },
    };
    let at = |goal: &OrientationGoal, t: f64| {
        let mut oc = OrientationCoords::new(N);
        oc.update(goal, &helix_frame(s_at(t)), S_DOT, &r_at(t), &g);
        oc
    };
    let (t0, h) = (0.6, 1e-5);
    let oc = at(&full, t0);
    let w_rel = &oc.l_o * &v + oc.f_o;
    let r_rel_dot = (at(&full, t0 + h).r_rel - at(&full, t0 - h).r_rel) / (2.0 * h);
    let expected = w_rel.cross_matrix() * oc.r_rel;
    assert!(
        (r_rel_dot - expected).amax() < 1e-8,
        "{r_rel_dot} vs {expected}"
    );
    // F_o = −ṡ w: the frame's own turning, the Darboux vector.
    assert_eq!(oc.f_o, -S_DOT * darboux(&helix_frame(s_at(t0))));
    let e_dot = (at(&full, t0 + h).e - at(&full, t0 - h).e) / (2.0 * h);
    let expected = left_jacobian_inv(&oc.e) * w_rel;
    assert!((e_dot - expected).norm() < 1e-8, "{e_dot} vs {expected}");
    let oc = at(&axis, t0);
    assert_eq!(oc.rows, 2);
    let e_dot = (at(&axis, t0 + h).e - at(&axis, t0 - h).e) / (2.0 * h);
    let expected = &oc.l_o * &v + oc.f_o;
    assert!((e_dot - expected).norm() < 1e-8, "{e_dot} vs {expected}");
    assert_eq!(expected[2], 0.0);
}

/// Integrates (q, R, s) with q̇ = q̇_ref, ω = G q̇_ref, ṡ = S_DOT (explicit midpoint on the group:
/// R ← exp(h ω_mid) R), returning (e_d, e, σ_min) at every step.
fn closed_loop(
    stage: &mut KinematicStage,
    r_start: Mat3,
    t_end: f64,
    h: f64,
) -> Vec<(f64, Vec3, Vec3)> {
    let (a, g, c0) = jacobians();
    let mut q = VecN::zeros(N);
    let mut r = r_start;
    let mut s = 0.0;
    let mut rows = Vec::new();
    let eval = |stage: &mut KinematicStage, q: &VecN, r: &Mat3, s: f64| {
        let p = &a * q + c0;
        let frame = helix_frame(s);
        stage.update(&input(&frame, &p, &a, r, &g, q.as_slice()));
        assert!(stage.report.regular);
        stage.q_dot_ref.clone()
    };
    let steps = (t_end / h).round() as usize;
    for k in 0..=steps {
        let v1 = eval(stage, &q, &r, s);
        rows.push((k as f64 * h, stage.report.e_d, stage.orient.e));
        let qm = &q + &v1 * (0.5 * h);
        let rm = exp(&g * &v1 * (0.5 * h)) * r;
        let v2 = eval(stage, &qm, &rm, s + 0.5 * h * S_DOT);
        q += &v2 * h;
        r = exp(&g * &v2 * h) * r;
        s += h * S_DOT;
    }
    rows
}

fn stage_with(task: OrientationTask, null_space: bool) -> KinematicStage {
    let mut law = KinematicController::paper(Vec3::new(8.0, 5.0, 3.0));
    if null_space {
        law.null_space = Some(NullSpace {
            gain: 2.0,
            q_posture: VecN::from_vec(vec![0.5, -0.3, 0.2, 0.4, -0.1, 0.3, -0.2]),
        });
    }
    KinematicStage::new(law, Vec3::zeros(), Vec3::zeros(), N).with_orientation(task)
}

#[test]
fn full_orientation_error_decays_at_k_o_and_position_at_k_k() {
    let k_o = 4.0;
    let k_k = Vec3::new(8.0, 5.0, 3.0);
    for null_space in [false, true] {
        let r_0 = exp(Vec3::new(0.3, 0.2, -0.4));
        // Start 0.59 rad away from R_d(0) = S(0) R_0.
        let r_start = helix_frame(0.0).s_mat() * exp(Vec3::new(0.1, -0.5, 0.3)) * r_0;
        let goal = OrientationGoal::Full { r_0: Some(r_0) };
        let mut st = stage_with(OrientationTask { goal, k_o }, null_space);
        let rows = closed_loop(&mut st, r_start, 1.0, 1e-4);
        let (_, e_d0, e0) = rows[0];
        assert!((e0 - Vec3::new(0.1, -0.5, 0.3)).norm() < 1e-12, "{e0}");
        for &(t, e_d, e) in rows.iter().step_by(500) {
            let ratio = e.norm() / (e0.norm() * (-k_o * t).exp());
            assert!(
                (ratio - 1.0).abs() < 1e-5,
                "null space {null_space}, t = {t}: ratio {ratio}"
            );
            // The direction of e is kept too (ė = −k_o e exactly).
            assert!((e.normalize() - e0.normalize()).norm() < 1e-5);
            for i in 0..3 {
                let want = e_d0[i] * (-k_k[i] * t).exp();
                assert!(
                    (e_d[i] - want).abs() < 1e-7,
                    "e_d[{i}] at {t}: {} vs {want}",
                    e_d[i]
                );
            }
        }
    }
}

#[test]
fn axis_error_decays_at_k_o_for_b_and_minus_n() {
    let k_o = 3.0;
    for (index, sign) in [(2, 1.0), (1, -1.0)] {
        let along = SfAxis { index, sign };
        let tool_axis = Vec3::new(0.0, 0.0, 1.0);
        // A start whose tool z is 0.5 rad from S·b.
        let b = helix_frame(0.0).s_mat() * along.vector();
        let perp = b.cross(&Vec3::new(0.3, 0.4, 0.5)).normalize();
        let r_start = exp(perp * 0.5)
            * Rotation3::rotation_between(&tool_axis, &b)
                .unwrap()
                .matrix();
        let goal = OrientationGoal::Axis { tool_axis, along };
        let mut st = stage_with(OrientationTask { goal, k_o }, true);
        let rows = closed_loop(&mut st, r_start, 1.0, 1e-4);
        let e0 = rows[0].2;
        assert!(e0.norm() > 0.4);
        for &(t, _, e) in rows.iter().step_by(500) {
            let want = e0 * (-k_o * t).exp();
            assert!(
                (e - want).norm() < 1e-6 * e0.norm(),
                "b {index} {sign}, t = {t}: {e} vs {want}"
            );
        }
        assert!(st.orient.angle() < 0.5 * (-k_o * 0.9f64).exp());
    }
}

/// The two goals these tests run with and the rows of their task: the full orientation (3) and
/// the tool's z axis along B (2).
fn both_goals() -> [(OrientationGoal, usize); 2] {
    [
        (OrientationGoal::Full { r_0: None }, 3),
        (
            OrientationGoal::Axis {
                tool_axis: Vec3::new(0.0, 0.0, 1.0),
                along: SfAxis {
                    index: 2,
                    sign: 1.0,
                },
            },
            2,
        ),
    ]
}

/// σ_min of the stacked J = [L; L_o] (inverse iteration on the Cholesky factor) against an SVD.
#[test]
fn sigma_min_of_the_stacked_task_equals_the_svd() {
    let (a, g, c0) = jacobians();
    let q = VecN::zeros(N);
    let p = &a * &q + c0;
    for (goal, rows) in both_goals() {
        let mut st = stage_with(OrientationTask { goal, k_o: 1.0 }, false);
        // Successive ticks (the iteration starts from the last tick's λ_min and eigenvector),
        // with a sudden drop of the position Jacobian at tick 10 (λ_min falls below the
        // shift, so the shifted factor does not exist and the iteration falls back to A).
        for k in 0..20 {
            let frame = helix_frame(0.3 + 0.01 * k as f64);
            let r = exp(Vec3::new(0.2, 0.1, -0.3) * (1.0 + 0.05 * k as f64));
            let a_k = if k >= 10 { &a * 0.05 } else { a.clone() };
            st.update(&input(&frame, &p, &a_k, &r, &g, q.as_slice()));
            let mut j = nalgebra::DMatrix::zeros(3 + rows, N);
            j.rows_mut(0, 3).copy_from(&st.coords.l);
            j.rows_mut(3, rows).copy_from(&st.orient.l_o.rows(0, rows));
            let svd = j.singular_values().min();
            let ours = st.report.sigma_min;
            assert!(
                (ours - svd).abs() < 1e-9 * svd.max(1.0),
                "{rows} rows, tick {k}: {ours} vs SVD {svd}"
            );
        }
    }
}

/// The damped stacked law with the null-space term (eq. 27) against the dense formula
/// Jᵀ(JJᵀ + μ²I)⁻¹v + (I − Jᵀ(JJᵀ + μ²I)⁻¹J) z, μ² = (1 − (σ/ε)²) μ_max² with σ from an SVD,
/// for both goals, over ticks where σ_min moves.
#[test]
fn damped_stacked_law_equals_the_dense_formula() {
    let (a, g, c0) = jacobians();
    let q = VecN::from_vec(vec![0.1, -0.2, 0.3, 0.0, 0.2, -0.1, 0.05]);
    let p = &a * &q + c0;
    let k_o = 3.0;
    for (goal, rows) in both_goals() {
        let mut st = stage_with(OrientationTask { goal, k_o }, true);
        let (eps, mu_max) = (0.8, 0.3);
        st.law.damping = Some(frenet_control::Damping {
            sigma_threshold: eps,
            mu_max,
        });
        for k in 0..10 {
            let frame = helix_frame(0.3 + 0.01 * k as f64);
            let r = exp(Vec3::new(0.2, 0.1, -0.3) * (1.0 + 0.05 * k as f64));
            let a_k = &a * (1.0 - 0.08 * k as f64);
            st.update(&input(&frame, &p, &a_k, &r, &g, q.as_slice()));
            let m = 3 + rows;
            let mut j = nalgebra::DMatrix::zeros(m, N);
            j.rows_mut(0, 3).copy_from(&st.coords.l);
            j.rows_mut(3, rows).copy_from(&st.orient.l_o.rows(0, rows));
            let sigma = j.singular_values().min();
            assert!(sigma < eps, "the test needs damping on: σ = {sigma}");
            let mu2 = (1.0 - (sigma / eps).powi(2)) * mu_max * mu_max;
            let e_d = st.coords.d;
            let v_p = -st.law.k_k.component_mul(&e_d) - st.coords.f;
            let v_o = -k_o * st.orient.e - st.orient.f_o;
            let mut v = nalgebra::DVector::zeros(m);
            v.rows_mut(0, 3).copy_from(&v_p);
            v.rows_mut(3, rows).copy_from(&v_o.rows(0, rows));
            let ns = st.law.null_space.as_ref().unwrap();
            let z = -ns.gain * (&q - &ns.q_posture);
            let a_inv = (&j * j.transpose() + nalgebra::DMatrix::identity(m, m) * mu2)
                .try_inverse()
                .unwrap();
            let j_pinv = j.transpose() * a_inv;
            let want = &j_pinv * v + (nalgebra::DMatrix::identity(N, N) - &j_pinv * &j) * z;
            assert!(
                (&st.q_dot_ref - &want).norm() <= 1e-9 * want.norm(),
                "{rows} rows, tick {k}: {} vs {}",
                st.q_dot_ref,
                want
            );
            assert!(
                (st.report.mu2 - mu2).abs() <= 1e-9 * mu2,
                "{} vs {mu2}",
                st.report.mu2
            );
        }
    }
}

/// σ_min over a run of 3000 ticks (1 ms) in which J changes smoothly — the position Jacobian
/// breathes by ±40 %, the tool turns, the frame moves along the helix; for the axis goal λ_min
/// and λ₂ cross near tick 615, where the warm start follows the wrong branch and the fallback
/// shifts take over — against an SVD at every tick, for both goals: 1e-12 relative (measured:
/// 2.4e-14 full, 1.3e-13 axis; main's iteration: 1.5e-10, 2.2e-5).
#[test]
fn sigma_min_over_a_run_equals_the_svd_at_every_tick() {
    let (a, g, c0) = jacobians();
    let q = VecN::zeros(N);
    let p = &a * &q + c0;
    let a2 = Mat3xN::from_fn(N, |i, j| ((i * N + j) as f64 * 0.7).sin() * 0.2);
    for goal in [
        OrientationGoal::Full { r_0: None },
        OrientationGoal::Axis {
            tool_axis: Vec3::new(0.0, 0.0, 1.0),
            along: SfAxis {
                index: 1,
                sign: -1.0,
            },
        },
    ] {
        let rows = if matches!(goal, OrientationGoal::Full { .. }) {
            3
        } else {
            2
        };
        let mut st = stage_with(OrientationTask { goal, k_o: 1.0 }, false);
        let mut worst: f64 = 0.0;
        for k in 0..3000 {
            let t = k as f64 * 1e-3;
            let frame = helix_frame(0.3 + S_DOT * t);
            let r = exp(Vec3::new(0.2, 0.1, -0.3) + Vec3::new(0.3, -0.2, 0.1) * t);
            let a_k = &a * (1.0 + 0.4 * (2.0 * t).sin()) + &a2 * t;
            st.update(&input(&frame, &p, &a_k, &r, &g, q.as_slice()));
            let mut j = nalgebra::DMatrix::zeros(3 + rows, N);
            j.rows_mut(0, 3).copy_from(&st.coords.l);
            j.rows_mut(3, rows).copy_from(&st.orient.l_o.rows(0, rows));
            let svd = j.singular_values().min();
            worst = worst.max((st.report.sigma_min - svd).abs() / svd);
        }
        assert!(worst < 1e-12, "{rows} rows: worst relative error {worst:e}");
    }
}
