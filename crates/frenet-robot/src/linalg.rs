//! Allocation-free dense Cholesky factorization and solves for joint-space matrices.

use nalgebra::{DMatrix, DVector};

use crate::error::NotPositiveDefinite;

/// Factors the symmetric positive definite `a = L Lᵀ` in place: on success the lower triangle
/// of `a` holds L and the strict upper triangle is zeroed. Only the lower triangle of the input
/// is read. Fails (leaving `a` partly overwritten) on a pivot ≤ 0 or not finite.
pub fn cholesky_in_place(a: &mut DMatrix<f64>) -> Result<(), NotPositiveDefinite> {
    let n = a.nrows();
    debug_assert_eq!(n, a.ncols());
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            let l = a[(j, k)];
            d -= l * l;
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err(NotPositiveDefinite {
                column: j,
                pivot: d,
            });
        }
        let djj = d.sqrt();
        a[(j, j)] = djj;
        let inv = 1.0 / djj;
        for i in (j + 1)..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s * inv;
        }
        for i in 0..j {
            a[(i, j)] = 0.0;
        }
    }
    Ok(())
}

/// Solves `L Lᵀ x = b` in place (`b` becomes x) with the factor from [`cholesky_in_place`].
pub fn cholesky_solve_in_place(l: &DMatrix<f64>, b: &mut DVector<f64>) {
    cholesky_solve_slice(l, b.as_mut_slice());
}

/// [`cholesky_solve_in_place`] on a slice.
pub fn cholesky_solve_slice(l: &DMatrix<f64>, b: &mut [f64]) {
    let n = l.nrows();
    debug_assert_eq!(b.len(), n);
    // L y = b
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    // Lᵀ x = y
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}
