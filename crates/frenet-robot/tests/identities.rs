//! The algorithms against each other and against identities of rigid-body dynamics, on the
//! Kinova Gen3 and on seeded random chains (revolute, continuous and prismatic joints, random
//! axes, lumped fixed links): 50 Gen3 configurations + 30 chains × 4 configurations.

use frenet_robot::linalg::cholesky_in_place;
use frenet_robot::testing::{SplitMix64, random_chain};
use frenet_robot::{
    Data, Model, Vec3, aba, coriolis_matrix, crba, forward_dynamics, forward_dynamics_crba,
    forward_kinematics, frame_jacobian, frame_position, frame_rotation, gravity, kinetic_energy,
    mass_matrix_and_bias, nonlinear_effects, pose_and_jacobian, position_and_jacobian,
    potential_energy, rnea,
};
use nalgebra::{DMatrix, DVector};

struct Case {
    model: Model,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
}

fn gen3_with_armature(armature: bool) -> Model {
    let mut m = Model::builtin("kinova-gen3").unwrap();
    if armature {
        m.set_armature(&[0.1, 0.1, 0.1, 0.1, 0.05, 0.05, 0.05])
            .unwrap();
    }
    m
}

/// ≥ 100 (model, q, q̇, q̈) cases.
fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    let mut rng = SplitMix64::new(2024);
    for k in 0..50 {
        let model = gen3_with_armature(k % 2 == 1);
        let n = model.nq();
        out.push(Case {
            q: rng.vector(n, -3.0, 3.0),
            v: rng.vector(n, -2.0, 2.0),
            a: rng.vector(n, -5.0, 5.0),
            model,
        });
    }
    for seed in 0..30u64 {
        let base = random_chain(1 + (seed as usize % 10), seed);
        for k in 0..4 {
            let mut model = base.clone();
            let n = model.nq();
            if k == 3 {
                let arm = rng.vector(n, 0.0, 0.2);
                model.set_armature(&arm).unwrap();
            }
            out.push(Case {
                q: rng.vector(n, -1.5, 1.5),
                v: rng.vector(n, -2.0, 2.0),
                a: rng.vector(n, -5.0, 5.0),
                model,
            });
        }
    }
    out
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0, |s: f64, x| s.max(x.abs()))
}

fn assert_close_vec(x: &DVector<f64>, y: &DVector<f64>, rel: f64, what: &str) {
    let scale = y.iter().fold(1.0f64, |s, v| s.max(v.abs()));
    let err = (x - y).amax();
    assert!(
        err <= rel * scale,
        "{what}: error {err:e} > {rel:e}·{scale:e}\n{x}\n{y}"
    );
}

fn assert_close_mat(x: &DMatrix<f64>, y: &DMatrix<f64>, rel: f64, what: &str) {
    let scale = max_abs(y).max(1.0);
    let err = max_abs(&(x - y));
    assert!(
        err <= rel * scale,
        "{what}: error {err:e} > {rel:e}·{scale:e}\n{x}\n{y}"
    );
}

fn dv(x: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(x)
}

#[test]
fn enough_cases() {
    assert!(cases().len() >= 100);
}

#[test]
fn crba_columns_equal_rnea_with_unit_accelerations_minus_bias() {
    for c in cases() {
        let n = c.model.nq();
        let mut d = c.model.new_data();
        let m = crba(&c.model, &mut d, &c.q).clone();
        let zero = vec![0.0; n];
        let bias = rnea(&c.model, &mut d, &c.q, &c.v, &zero).clone();
        let mut cols = DMatrix::zeros(n, n);
        for j in 0..n {
            let mut e = zero.clone();
            e[j] = 1.0;
            let t = rnea(&c.model, &mut d, &c.q, &c.v, &e);
            cols.set_column(j, &(t - &bias));
        }
        assert_close_mat(
            &m,
            &cols,
            1e-12,
            &format!("{}: CRBA vs RNEA", c.model.name()),
        );
    }
}

#[test]
fn fused_mass_matrix_and_bias_equals_crba_and_nonlinear_effects() {
    let mut rng = SplitMix64::new(77);
    for c in cases() {
        let n = c.model.nq();
        let mut d = c.model.new_data();
        let m = crba(&c.model, &mut d, &c.q).clone();
        let nle = nonlinear_effects(&c.model, &mut d, &c.q, &c.v).clone();
        let name = c.model.name();
        let check = |d: &Data, what: &str| {
            assert_close_mat(&d.m, &m, 1e-12, &format!("{name}: fused M ({what})"));
            assert_close_vec(&d.nle, &nle, 1e-12, &format!("{name}: fused n ({what})"));
        };
        // Fresh workspace: computes its own kinematics.
        let mut d1 = c.model.new_data();
        mass_matrix_and_bias(&c.model, &mut d1, &c.q, &c.v);
        check(&d1, "fresh data");
        // Reusing the kinematics of position_and_jacobian at the same q.
        let mut d2 = c.model.new_data();
        position_and_jacobian(&c.model, &mut d2, &c.q, c.model.tip());
        assert!(d2.kinematics_at(&c.q));
        mass_matrix_and_bias(&c.model, &mut d2, &c.q, &c.v);
        check(&d2, "after position_and_jacobian");
        // Stale kinematics at another q must not be reused.
        let q_other = rng.vector(n, -1.0, 1.0);
        let mut d3 = c.model.new_data();
        position_and_jacobian(&c.model, &mut d3, &q_other, c.model.tip());
        assert!(!d3.kinematics_at(&c.q));
        mass_matrix_and_bias(&c.model, &mut d3, &c.q, &c.v);
        check(&d3, "after position_and_jacobian at another q");
        assert!(d3.kinematics_at(&c.q));
        // Placements written by hand are not trusted after invalidate_kinematics.
        forward_kinematics(&c.model, &mut d3, &c.q);
        d3.body_pos[0].x += 1.0;
        d3.invalidate_kinematics();
        mass_matrix_and_bias(&c.model, &mut d3, &c.q, &c.v);
        check(&d3, "after invalidate_kinematics");
        // The placements afterwards are those of forward_kinematics.
        let mut d4 = c.model.new_data();
        forward_kinematics(&c.model, &mut d4, &c.q);
        assert_eq!(d3.body_rot, d4.body_rot);
        assert_eq!(d3.body_pos, d4.body_pos);
        // Other algorithms in between (which overwrite the scratch) do not matter.
        rnea(&c.model, &mut d3, &q_other, &c.v, &c.a);
        forward_dynamics(&c.model, &mut d3, &q_other, &c.v, &c.a);
        coriolis_matrix(&c.model, &mut d3, &q_other, &c.v);
        mass_matrix_and_bias(&c.model, &mut d3, &c.q, &c.v);
        check(&d3, "after other algorithms at another q");
    }
}

#[test]
fn aba_inverts_rnea_and_agrees_with_crba_cholesky() {
    for c in cases() {
        let mut d = c.model.new_data();
        let tau: Vec<f64> = rnea(&c.model, &mut d, &c.q, &c.v, &c.a)
            .iter()
            .copied()
            .collect();
        let qdd = forward_dynamics(&c.model, &mut d, &c.q, &c.v, &tau).clone();
        assert_close_vec(
            &qdd,
            &dv(&c.a),
            1e-10,
            &format!("{}: ABA∘RNEA", c.model.name()),
        );
        let qdd2 = forward_dynamics_crba(&c.model, &mut d, &c.q, &c.v, &tau)
            .unwrap()
            .clone();
        assert_close_vec(
            &qdd2,
            &qdd,
            1e-10,
            &format!("{}: CRBA+Cholesky vs ABA", c.model.name()),
        );
        let qdd3 = aba(&c.model, &mut d, &c.q, &c.v, &tau).clone();
        assert_close_vec(
            &qdd3,
            &dv(&c.a),
            1e-10,
            &format!("{}: articulated-body algorithm∘RNEA", c.model.name()),
        );
        assert_close_vec(
            &qdd3,
            &qdd2,
            1e-10,
            &format!(
                "{}: articulated-body algorithm vs CRBA+Cholesky",
                c.model.name()
            ),
        );
    }
}

#[test]
fn rnea_equals_m_a_plus_c_v_plus_g() {
    for c in cases() {
        let n = c.model.nq();
        let mut d = c.model.new_data();
        let tau = rnea(&c.model, &mut d, &c.q, &c.v, &c.a).clone();
        let m = crba(&c.model, &mut d, &c.q).clone();
        let cm = coriolis_matrix(&c.model, &mut d, &c.q, &c.v).clone();
        let g = gravity(&c.model, &mut d, &c.q).clone();
        let nle = nonlinear_effects(&c.model, &mut d, &c.q, &c.v).clone();
        let (a, v) = (dv(&c.a), dv(&c.v));
        assert_close_vec(
            &(&m * &a + &cm * &v + &g),
            &tau,
            1e-11,
            "M a + C v + g = RNEA",
        );
        assert_close_vec(&(&cm * &v + &g), &nle, 1e-11, "C v + g = nle");
        // g = RNEA(q, 0, 0) through the full-RNEA code path.
        let zero = vec![0.0; n];
        let g2 = rnea(&c.model, &mut d, &c.q, &zero, &zero).clone();
        assert_close_vec(&g, &g2, 1e-14, "g = RNEA(q, 0, 0)");
    }
}

#[test]
fn kinetic_energy_is_half_v_m_v_and_m_is_spd() {
    for c in cases() {
        let mut d = c.model.new_data();
        let m = crba(&c.model, &mut d, &c.q).clone();
        assert_eq!(m, m.transpose(), "M symmetric");
        let eig = m.clone().symmetric_eigen();
        assert!(
            eig.eigenvalues.min() > 0.0,
            "M positive definite: {}",
            eig.eigenvalues
        );
        let mut l = m.clone();
        assert!(cholesky_in_place(&mut l).is_ok());
        let v = dv(&c.v);
        let t = kinetic_energy(&c.model, &mut d, &c.q, &c.v);
        let t2 = 0.5 * v.dot(&(&m * &v));
        assert!(
            (t - t2).abs() <= 1e-12 * t2.abs().max(1.0),
            "T {t} vs ½vᵀMv {t2}"
        );
    }
}

#[test]
fn m_dot_equals_c_plus_c_transpose_by_finite_differences() {
    let h = 1e-5;
    for c in cases() {
        let n = c.model.nq();
        let mut d = c.model.new_data();
        let qp: Vec<f64> = (0..n).map(|i| c.q[i] + h * c.v[i]).collect();
        let qm: Vec<f64> = (0..n).map(|i| c.q[i] - h * c.v[i]).collect();
        let mp = crba(&c.model, &mut d, &qp).clone();
        let mm = crba(&c.model, &mut d, &qm).clone();
        let m_dot = (mp - mm) / (2.0 * h);
        let cm = coriolis_matrix(&c.model, &mut d, &c.q, &c.v).clone();
        // Central differences are O(h²) = 1e-10 accurate; the acceptance tolerance is √h.
        assert_close_mat(
            &(&cm + cm.transpose()),
            &m_dot,
            h.sqrt() * 1e-2,
            "Ṁ = C + Cᵀ",
        );
        let skew = &m_dot - &cm * 2.0;
        assert_close_mat(
            &(&skew + skew.transpose()),
            &DMatrix::zeros(n, n),
            1e-6,
            "Ṁ − 2C skew",
        );
    }
}

#[test]
fn gravity_is_the_gradient_of_potential_energy() {
    let h = 1e-6;
    for c in cases() {
        let n = c.model.nq();
        let mut d = c.model.new_data();
        let g = gravity(&c.model, &mut d, &c.q).clone();
        let mut fd = DVector::zeros(n);
        for j in 0..n {
            let mut q = c.q.clone();
            q[j] += h;
            let up = potential_energy(&c.model, &mut d, &q);
            q[j] -= 2.0 * h;
            let um = potential_energy(&c.model, &mut d, &q);
            fd[j] = (up - um) / (2.0 * h);
        }
        assert_close_vec(&fd, &g, 1e-7, "g = ∂U/∂q");
    }
}

fn vee_of_rotation_difference(
    rp: &nalgebra::Matrix3<f64>,
    rm: &nalgebra::Matrix3<f64>,
    r: &nalgebra::Matrix3<f64>,
    h: f64,
) -> Vec3 {
    // Ṙ Rᵀ = [ω]× ≈ (R⁺ − R⁻) Rᵀ / 2h
    let w = (rp - rm) * r.transpose() / (2.0 * h);
    Vec3::new(
        w[(2, 1)] - w[(1, 2)],
        w[(0, 2)] - w[(2, 0)],
        w[(1, 0)] - w[(0, 1)],
    ) * 0.5
}

#[test]
fn jacobian_and_rotation_equal_central_differences_of_fk() {
    let h = 1e-6;
    for c in cases() {
        let n = c.model.nq();
        let mut d = c.model.new_data();
        let frames = [
            c.model.tip(),
            c.model
                .frame_id(c.model.joints()[n / 2].child_link.as_str())
                .unwrap(),
        ];
        for &frame in &frames {
            // The per-tick path: p, R(q) and J = [J_v; J_ω] in one pass.
            let (p, r) = pose_and_jacobian(&c.model, &mut d, &c.q, frame);
            let jac = d.jac.clone();
            assert_eq!(position_and_jacobian(&c.model, &mut d, &c.q, frame), p);
            assert!((&d.jac - &jac).amax() == 0.0);
            assert!((r.transpose() * r - nalgebra::Matrix3::identity()).amax() < 1e-14);
            assert!((r.determinant() - 1.0).abs() < 1e-14);
            forward_kinematics(&c.model, &mut d, &c.q);
            assert!((frame_position(&c.model, &d, frame) - p).norm() < 1e-15);
            assert_eq!(frame_rotation(&c.model, &d, frame), r);
            frame_jacobian(&c.model, &mut d, frame);
            assert!(
                (&d.jac - &jac).amax() < 1e-14,
                "frame_jacobian = position_and_jacobian"
            );
            for j in 0..n {
                let mut q = c.q.clone();
                q[j] += h;
                forward_kinematics(&c.model, &mut d, &q);
                let (pp, rp) = (
                    frame_position(&c.model, &d, frame),
                    frame_rotation(&c.model, &d, frame),
                );
                q[j] -= 2.0 * h;
                forward_kinematics(&c.model, &mut d, &q);
                let (pm, rm) = (
                    frame_position(&c.model, &d, frame),
                    frame_rotation(&c.model, &d, frame),
                );
                let dp = (pp - pm) / (2.0 * h);
                let w = vee_of_rotation_difference(&rp, &rm, &r, h);
                for k in 0..3 {
                    assert!(
                        (jac[(k, j)] - dp[k]).abs() < 1e-8,
                        "J_v[{k}][{j}] {} vs {}",
                        jac[(k, j)],
                        dp[k]
                    );
                    assert!((jac[(k + 3, j)] - w[k]).abs() < 1e-8, "J_ω[{k}][{j}]");
                }
            }
        }
    }
}

/// The state derivative of the unactuated arm (τ = 0) by ABA.
fn rk4_step(model: &Model, d: &mut Data, q: &mut [f64], v: &mut [f64], h: f64) {
    let n = q.len();
    let zero = vec![0.0; n];
    let f = |q: &[f64], v: &[f64], d: &mut Data| -> (Vec<f64>, Vec<f64>) {
        (
            v.to_vec(),
            forward_dynamics(model, d, q, v, &zero)
                .iter()
                .copied()
                .collect(),
        )
    };
    let add = |x: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        x.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    let (k1q, k1v) = f(q, v, d);
    let (k2q, k2v) = f(&add(q, &k1q, h / 2.0), &add(v, &k1v, h / 2.0), d);
    let (k3q, k3v) = f(&add(q, &k2q, h / 2.0), &add(v, &k2v, h / 2.0), d);
    let (k4q, k4v) = f(&add(q, &k3q, h), &add(v, &k3v, h), d);
    for i in 0..n {
        q[i] += h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
        v[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
}

fn energy_drift(model: &Model, q0: &[f64], v0: &[f64], h: f64, t_end: f64) -> (f64, f64) {
    let mut d = model.new_data();
    let (mut q, mut v) = (q0.to_vec(), v0.to_vec());
    let e = |d: &mut Data, q: &[f64], v: &[f64]| {
        kinetic_energy(model, d, q, v) + potential_energy(model, d, q)
    };
    let e0 = e(&mut d, &q, &v);
    let steps = (t_end / h).round() as usize;
    let mut drift: f64 = 0.0;
    for _ in 0..steps {
        rk4_step(model, &mut d, &mut q, &mut v, h);
        drift = drift.max((e(&mut d, &q, &v) - e0).abs());
    }
    (drift, e0)
}

#[test]
fn energy_of_the_unactuated_arm_is_conserved_to_integrator_accuracy() {
    let mut rng = SplitMix64::new(99);
    for (mut model, g_on) in [
        (gen3_with_armature(false), false),
        (gen3_with_armature(true), true),
        (random_chain(6, 5), false),
    ] {
        if !g_on {
            model.set_gravity(Vec3::zeros());
        }
        let n = model.nq();
        let q0 = rng.vector(n, -1.0, 1.0);
        let v0 = rng.vector(n, -1.0, 1.0);
        let (drift_h, e0) = energy_drift(&model, &q0, &v0, 2e-3, 0.5);
        let (drift_h2, _) = energy_drift(&model, &q0, &v0, 1e-3, 0.5);
        assert!(
            drift_h < 1e-6 * e0.abs().max(1.0),
            "{}: drift {drift_h:e} of E = {e0}",
            model.name()
        );
        // RK4 is fourth order: halving h divides the drift by about 16.
        assert!(
            drift_h2 < drift_h / 8.0,
            "{}: drift {drift_h:e} → {drift_h2:e} when h halves",
            model.name()
        );
    }
}

#[test]
fn scale_inertias_scales_m_and_g() {
    let model = gen3_with_armature(false);
    let mut scaled = model.clone();
    scaled.scale_inertias(1.5).unwrap();
    assert!((scaled.total_mass() - 1.5 * model.total_mass()).abs() < 1e-12);
    let q = [0.1, 0.7, -0.3, 1.2, 0.4, -0.8, 0.2];
    let (mut d1, mut d2) = (model.new_data(), scaled.new_data());
    let m1 = crba(&model, &mut d1, &q).clone();
    let m2 = crba(&scaled, &mut d2, &q).clone();
    assert_close_mat(&m2, &(m1 * 1.5), 1e-14, "M scales");
    assert!(scaled.clone().scale_inertias(0.0).is_err());
    assert!(scaled.clone().scale_inertias(f64::NAN).is_err());
}
