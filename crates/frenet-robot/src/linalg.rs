//! Allocation-free dense Cholesky factorization and solves for joint-space matrices.

use nalgebra::{DMatrix, DVector};

use crate::error::NotPositiveDefinite;

/// Factors the symmetric positive definite `a = L Lᵀ` in place: on success the lower triangle
/// of `a` holds L and the strict upper triangle is zeroed. Only the lower triangle of the input
/// is read. Fails (leaving `a` partly overwritten) on a pivot ≤ 0 or not finite.
pub fn cholesky_in_place(a: &mut DMatrix<f64>) -> Result<(), NotPositiveDefinite> {
    let n = a.nrows();
    debug_assert_eq!(n, a.ncols());
    // Left-looking, on the column-major storage: column j (rows j..n) minus the contributions
    // L_jk · (column k) of the columns already factored, as contiguous slices.
    let s = a.as_mut_slice();
    for j in 0..n {
        let (left, right) = s.split_at_mut(j * n);
        let colj = &mut right[..n];
        for colk in left.chunks_exact(n) {
            let ljk = colk[j];
            for (x, l) in colj[j..].iter_mut().zip(&colk[j..]) {
                *x -= ljk * l;
            }
        }
        let d = colj[j];
        if !(d > 0.0 && d.is_finite()) {
            return Err(NotPositiveDefinite {
                column: j,
                pivot: d,
            });
        }
        let djj = d.sqrt();
        colj[j] = djj;
        let inv = 1.0 / djj;
        for x in &mut colj[j + 1..] {
            *x *= inv;
        }
        colj[..j].fill(0.0);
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
    let cols = l.as_slice().chunks_exact(n);
    // L y = b, column by column: y_i = b_i / L_ii, then b_k −= L_ki y_i below.
    for (i, col) in cols.clone().enumerate() {
        let (head, tail) = b.split_at_mut(i + 1);
        let yi = head[i] / col[i];
        head[i] = yi;
        for (x, lk) in tail.iter_mut().zip(&col[i + 1..]) {
            *x -= lk * yi;
        }
    }
    // Lᵀ x = y: x_i = (y_i − Σ_{k>i} L_ki x_k) / L_ii.
    for (i, col) in cols.enumerate().rev() {
        let (head, tail) = b.split_at_mut(i + 1);
        let mut s = head[i];
        for (x, lk) in tail.iter().zip(&col[i + 1..]) {
            s -= lk * x;
        }
        head[i] = s / col[i];
    }
}
