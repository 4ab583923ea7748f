//! The linear system of the semi-implicit step (see [`crate::ClosedLoop::semi_implicit_step`]):
//! (M + h·D)·q̇ₖ₊₁ = M·q̇ₖ + h·(r − n) with D diagonal, solved by Cholesky. For 6 and 7 joints
//! the matrix lives on the stack with compile-time sizes (the loops unroll, no index checks);
//! other sizes use the workspace's dynamic factorization.

use nalgebra::{DMatrix, DVector};

use crate::integrators::linalg::Lu;

/// Solves (M + h·diag(d))·v = M·q̇ + h·(r − nle) for v into `out`. `m` is M (n×n, both
/// triangles, as [`frenet_robot::mass_matrix_and_bias`] leaves it); `scratch` is an n×n
/// workspace for the dynamic path. Returns false when the matrix is not positive definite or
/// v is not finite. Allocation-free.
pub fn solve_step(
    m: &DMatrix<f64>,
    q_dot: &[f64],
    h: f64,
    r: &[f64],
    nle: &[f64],
    d: &[f64],
    scratch: &mut DMatrix<f64>,
    out: &mut DVector<f64>,
) -> bool {
    let n = q_dot.len();
    debug_assert!(m.nrows() == n && m.ncols() == n && out.len() == n);
    debug_assert!(r.len() == n && nle.len() == n && d.len() == n);
    match n {
        7 => fixed::<7>(m.as_slice(), q_dot, h, r, nle, d, out.as_mut_slice()),
        6 => fixed::<6>(m.as_slice(), q_dot, h, r, nle, d, out.as_mut_slice()),
        _ => dynamic(m, q_dot, h, r, nle, d, scratch, out),
    }
}

#[inline(always)]
fn fixed<const N: usize>(
    m: &[f64],
    q_dot: &[f64],
    h: f64,
    r: &[f64],
    nle: &[f64],
    d: &[f64],
    out: &mut [f64],
) -> bool {
    let (m, q_dot, r, nle, d) = (&m[..N * N], &q_dot[..N], &r[..N], &nle[..N], &d[..N]);
    // a[j][i] = A_ij (column j), b = M q̇ + h (r − n). Built column by column rather than
    // zeroed first: the zeroing was a call of memset per step.
    let mut a: [[f64; N]; N] = core::array::from_fn(|j| {
        let mut col: [f64; N] = core::array::from_fn(|i| m[j * N + i]);
        col[j] += h * d[j];
        col
    });
    let mut b = [0.0; N];
    for i in 0..N {
        b[i] = h * (r[i] - nle[i]);
    }
    for j in 0..N {
        let col = &m[j * N..j * N + N];
        for i in 0..N {
            b[i] += col[i] * q_dot[j];
        }
    }
    if !cholesky_solve(&mut a, &mut b) {
        return false;
    }
    out[..N].copy_from_slice(&b);
    true
}

/// A = L·Lᵀ in place (L in the lower triangle: L_ik at `a[k][i]`), then b ← A⁻¹ b. Only the
/// lower triangle of A is read. False when a pivot is not positive or the result not finite.
#[inline(always)]
fn cholesky_solve<const N: usize>(a: &mut [[f64; N]; N], b: &mut [f64; N]) -> bool {
    let mut inv_diag = [0.0; N];
    for j in 0..N {
        let mut p = a[j][j];
        for k in 0..j {
            p -= a[k][j] * a[k][j];
        }
        // Also refuses NaN.
        if p.is_nan() || p <= 0.0 {
            return false;
        }
        let inv = 1.0 / p.sqrt();
        inv_diag[j] = inv;
        for i in j + 1..N {
            let mut s = a[j][i];
            for k in 0..j {
                s -= a[k][i] * a[k][j];
            }
            a[j][i] = s * inv;
        }
    }
    // L y = b, then Lᵀ x = y.
    for i in 0..N {
        let mut s = b[i];
        for k in 0..i {
            s -= a[k][i] * b[k];
        }
        b[i] = s * inv_diag[i];
    }
    for i in (0..N).rev() {
        let mut s = b[i];
        for k in i + 1..N {
            s -= a[i][k] * b[k];
        }
        b[i] = s * inv_diag[i];
    }
    b.iter().all(|v| v.is_finite())
}

/// Solves (M + h·(diag(d) + D'))·v = M·q̇ + h·(r − nle) for v into `out`, where D' is the law's
/// full velocity-feedback matrix `d_full` with the rows of `saturated` joints zeroed (their
/// torque is clamped, so it does not depend on q̇). D' need not be symmetric (computed torque:
/// M̂·K_d), so the matrix is factored by LU with partial pivoting. Returns false when it is
/// singular or v is not finite. Allocation-free.
pub fn solve_step_full(
    m: &DMatrix<f64>,
    q_dot: &[f64],
    h: f64,
    r: &[f64],
    nle: &[f64],
    d: &[f64],
    d_full: &DMatrix<f64>,
    saturated: &[bool],
    lu: &mut Lu,
    out: &mut DVector<f64>,
) -> bool {
    let n = q_dot.len();
    let a = lu.matrix_mut();
    for i in 0..n {
        let mut b = h * (r[i] - nle[i]);
        for j in 0..n {
            b += m[(i, j)] * q_dot[j];
            let fb = if saturated[i] { 0.0 } else { d_full[(i, j)] };
            // Row-major storage of the LU workspace.
            a[i * n + j] = m[(i, j)] + h * fb;
        }
        a[i * n + i] += h * d[i];
        out[i] = b;
    }
    if !lu.factor() {
        return false;
    }
    lu.solve(out.as_mut_slice());
    out.iter().all(|v| v.is_finite())
}

fn dynamic(
    m: &DMatrix<f64>,
    q_dot: &[f64],
    h: f64,
    r: &[f64],
    nle: &[f64],
    d: &[f64],
    a: &mut DMatrix<f64>,
    b: &mut DVector<f64>,
) -> bool {
    let n = q_dot.len();
    a.copy_from(m);
    b.gemv(1.0, m, &nalgebra::DVectorView::from_slice(q_dot, n), 0.0);
    for i in 0..n {
        b[i] += h * (r[i] - nle[i]);
        a[(i, i)] += h * d[i];
    }
    if frenet_robot::linalg::cholesky_in_place(a).is_err() {
        return false;
    }
    frenet_robot::linalg::cholesky_solve_in_place(a, b);
    b.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// M, q̇, r, n, d of a random n-joint system.
    type Case = (DMatrix<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

    fn case(n: usize, seed: u64) -> Case {
        let mut s = seed;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let g = DMatrix::from_fn(n, n, |_, _| next());
        let m = &g * g.transpose() + DMatrix::identity(n, n) * 0.01;
        let v = |next: &mut dyn FnMut() -> f64| (0..n).map(|_| next()).collect::<Vec<f64>>();
        let (q_dot, r, nle) = (v(&mut next), v(&mut next), v(&mut next));
        let d = (0..n).map(|_| next().abs() * 50.0).collect();
        (m, q_dot, r, nle, d)
    }

    #[test]
    fn every_size_agrees_with_a_direct_solve() {
        let h = 1e-3;
        for n in 1..=9 {
            for seed in 1..=20u64 {
                let (m, q_dot, r, nle, d) = case(n, seed * 7919 + n as u64);
                let mut scratch = DMatrix::zeros(n, n);
                let mut out = DVector::zeros(n);
                assert!(solve_step(
                    &m,
                    &q_dot,
                    h,
                    &r,
                    &nle,
                    &d,
                    &mut scratch,
                    &mut out
                ));
                let a = &m + DMatrix::from_diagonal(&DVector::from_vec(d.clone())) * h;
                let rhs = &m * DVector::from_vec(q_dot.clone())
                    + (DVector::from_vec(r.clone()) - DVector::from_vec(nle.clone())) * h;
                let residual = (&a * &out - &rhs).amax();
                assert!(residual < 1e-12 * (1.0 + rhs.amax()), "n {n}: {residual:e}");
                let reference = a.lu().solve(&rhs).unwrap();
                assert!((&out - reference).amax() < 1e-9, "n {n}");
            }
        }
    }

    #[test]
    fn the_full_feedback_solve_agrees_with_a_direct_solve() {
        let h = 1e-3;
        for n in 1..=8 {
            let (m, q_dot, r, nle, d) = case(n, 77 + n as u64);
            // An unsymmetric feedback matrix M'·K_d, joint 1 saturated when n > 2.
            let kd = DMatrix::from_fn(n, n, |i, j| if i == j { 5.0 + i as f64 } else { 0.0 });
            let d_full = &m * 1.3 * &kd;
            let saturated: Vec<bool> = (0..n).map(|i| n > 2 && i == 1).collect();
            let mut lu = Lu::new(n);
            let mut out = DVector::zeros(n);
            assert!(solve_step_full(
                &m, &q_dot, h, &r, &nle, &d, &d_full, &saturated, &mut lu, &mut out
            ));
            let mut fb = d_full.clone();
            for (i, &s) in saturated.iter().enumerate() {
                if s {
                    fb.row_mut(i).fill(0.0);
                }
            }
            let a = &m + (fb + DMatrix::from_diagonal(&DVector::from_vec(d.clone()))) * h;
            let rhs = &m * DVector::from_vec(q_dot.clone())
                + (DVector::from_vec(r.clone()) - DVector::from_vec(nle.clone())) * h;
            let reference = a.lu().solve(&rhs).unwrap();
            assert!((&out - reference).amax() < 1e-9, "n {n}");
        }
    }

    #[test]
    fn refuses_a_matrix_that_is_not_positive_definite() {
        for n in [2, 6, 7, 8] {
            let (mut m, q_dot, r, nle, d) = case(n, 3);
            m[(n - 1, n - 1)] = -5.0;
            let mut scratch = DMatrix::zeros(n, n);
            let mut out = DVector::zeros(n);
            assert!(!solve_step(
                &m,
                &q_dot,
                1e-3,
                &r,
                &nle,
                &d,
                &mut scratch,
                &mut out
            ));
            m[(0, 0)] = f64::NAN;
            assert!(!solve_step(
                &m,
                &q_dot,
                1e-3,
                &r,
                &nle,
                &d,
                &mut scratch,
                &mut out
            ));
        }
    }
}
