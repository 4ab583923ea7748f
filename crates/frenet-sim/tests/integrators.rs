//! Each integrator converges at its order on problems with known solutions.

use frenet_sim::integrators::OdeSystem;
use frenet_sim::integrators::radau5::Radau5;
use frenet_sim::integrators::rk4::Rk4;

/// x'' = −ω² x as a first-order system: exact solution (cos ωt, −ω sin ωt).
struct Oscillator {
    omega: f64,
}

impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.omega * self.omega * x[0];
    }
}

/// Prothero–Robinson: y' = −μ(y − cos t) − sin t, exact y = cos t, stiff for large μ.
struct ProtheroRobinson {
    mu: f64,
}

impl OdeSystem for ProtheroRobinson {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = -self.mu * (x[0] - t.cos()) - t.sin();
    }
}

fn oscillator_error(
    steps: usize,
    mut step: impl FnMut(&mut Oscillator, f64, &mut [f64], f64),
) -> f64 {
    let mut sys = Oscillator { omega: 2.0 };
    let t_end = 1.0;
    let h = t_end / steps as f64;
    let mut x = [1.0, 0.0];
    for k in 0..steps {
        step(&mut sys, k as f64 * h, &mut x, h);
    }
    ((x[0] - (2.0 * t_end).cos()).powi(2) + (x[1] + 2.0 * (2.0 * t_end).sin()).powi(2)).sqrt()
}

#[test]
fn rk4_is_fourth_order() {
    let mut rk4 = Rk4::new(2);
    let e1 = oscillator_error(20, |s, t, x, h| rk4.step(s, t, x, h));
    let e2 = oscillator_error(40, |s, t, x, h| rk4.step(s, t, x, h));
    let order = (e1 / e2).log2();
    assert!(
        (order - 4.0).abs() < 0.15,
        "observed order {order} ({e1:e}, {e2:e})"
    );
}

#[test]
fn radau5_fixed_step_is_fifth_order() {
    let mut radau = Radau5::new(2, 1e-13, 1e-13);
    let e1 = oscillator_error(8, |s, t, x, h| assert!(radau.fixed_step(s, t, x, h)));
    let e2 = oscillator_error(16, |s, t, x, h| assert!(radau.fixed_step(s, t, x, h)));
    let order = (e1 / e2).log2();
    assert!(
        (order - 5.0).abs() < 0.3,
        "observed order {order} ({e1:e}, {e2:e})"
    );
}

#[test]
fn radau5_adaptive_meets_its_tolerance_on_a_stiff_problem() {
    for &(rtol, bound) in &[(1e-5, 1e-4), (1e-8, 1e-7)] {
        let mut sys = ProtheroRobinson { mu: 1e6 };
        let mut radau = Radau5::new(1, rtol, rtol);
        let mut t = 0.0;
        let mut x = [1.0];
        radau.integrate_to(&mut sys, &mut t, &mut x, 10.0).unwrap();
        let err = (x[0] - 10.0_f64.cos()).abs();
        assert!(err < bound, "rtol {rtol}: error {err:e}");
        // Stiffness must not force tiny steps: an explicit method would need h < 2e-6.
        assert!(radau.stats.accepted < 2000, "{:?}", radau.stats);
    }
}

#[test]
fn radau5_dense_output_interpolates_within_a_step() {
    let mut sys = Oscillator { omega: 2.0 };
    let mut radau = Radau5::new(2, 1e-10, 1e-10);
    let (mut t, mut x) = (0.0, [1.0, 0.0]);
    let mut worst = 0.0_f64;
    let mut xs = [0.0; 2];
    while t < 3.0 {
        let t0 = t;
        radau.step_adaptive(&mut sys, &mut t, &mut x, 3.0).unwrap();
        for k in 1..10 {
            let tq = t0 + (t - t0) * k as f64 / 10.0;
            radau.dense(tq, &mut xs);
            worst = worst.max((xs[0] - (2.0 * tq).cos()).abs());
        }
    }
    assert!(worst < 1e-7, "dense output error {worst:e}");
}
