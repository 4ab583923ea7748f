//! Small closed-form helpers for symmetric 3×3 matrices (L·Lᵀ), allocation-free and branch-light.

use crate::math::Mat3;

/// The smallest eigenvalue of a symmetric 3×3 matrix.
///
/// For a positive definite A (the controller's L·Lᵀ) the characteristic polynomial
/// p(λ) = det(A − λI) = −λ³ + c₂λ² − c₁λ + c₀ is positive, decreasing and convex on [0, λ_min],
/// so Newton's method started at 0 rises monotonically to λ_min without transcendental
/// functions (the per-tick path). When it does not settle within a few steps (nearly equal
/// eigenvalues, or A not positive definite) the trigonometric closed form decides.
pub fn min_eigenvalue(a: &Mat3) -> f64 {
    let (c2, c1, c0) = invariants(a);
    if c0 > 0.0 && c1 > 0.0 && c2 > 0.0 && c0.is_finite() {
        // The first Newton step from 0 lands exactly on c₀/c₁ (p(0) = c₀, p'(0) = −c₁, both
        // exact in floating point), so start there: the same iterates, one division fewer.
        let mut l = c0 / c1;
        for _ in 0..11 {
            let p = ((c2 - l) * l - c1) * l + c0;
            let dp = (2.0 * c2 - 3.0 * l) * l - c1;
            // Newton from below needs p' < 0; stop on anything else, NaN included.
            if dp.is_nan() || dp >= 0.0 {
                break;
            }
            let step = -p / dp;
            l += step;
            if step.abs() <= 4.0 * f64::EPSILON * l {
                return l;
            }
        }
    }
    min_eigenvalue_closed_form(a)
}

/// (c₂, c₁, c₀) of p(λ) = det(A − λI) = −λ³ + c₂λ² − c₁λ + c₀: the trace, the sum of the
/// principal 2×2 minors and the determinant.
#[inline(always)]
fn invariants(a: &Mat3) -> (f64, f64, f64) {
    let c2 = a[(0, 0)] + a[(1, 1)] + a[(2, 2)];
    let c1 = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)] + a[(0, 0)] * a[(2, 2)]
        - a[(0, 2)] * a[(2, 0)]
        + a[(1, 1)] * a[(2, 2)]
        - a[(1, 2)] * a[(2, 1)];
    (c2, c1, a.determinant())
}

/// The smallest eigenvalue of a symmetric 3×3 matrix by the trigonometric closed form of
/// Smith (1961), "Eigenvalues of a symmetric 3×3 matrix", Comm. ACM 4(4).
pub fn min_eigenvalue_closed_form(a: &Mat3) -> f64 {
    let p1 = a[(0, 1)].powi(2) + a[(0, 2)].powi(2) + a[(1, 2)].powi(2);
    let q = (a[(0, 0)] + a[(1, 1)] + a[(2, 2)]) / 3.0;
    if p1 == 0.0 {
        return a[(0, 0)].min(a[(1, 1)]).min(a[(2, 2)]);
    }
    let p2 = (a[(0, 0)] - q).powi(2) + (a[(1, 1)] - q).powi(2) + (a[(2, 2)] - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let b = (a - Mat3::identity() * q) / p;
    let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    // Eigenvalues are q + 2p cos(phi + 2πk/3); the smallest is k = 1.
    q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos()
}

/// The inverse of a symmetric 3×3 matrix by its adjugate (six cofactors, one division), or
/// `None` when it is singular or the result is not finite.
pub fn inverse(a: &Mat3) -> Option<Mat3> {
    let (a00, a01, a02) = (a[(0, 0)], a[(0, 1)], a[(0, 2)]);
    let (a11, a12, a22) = (a[(1, 1)], a[(1, 2)], a[(2, 2)]);
    let c00 = a11 * a22 - a12 * a12;
    let c01 = a02 * a12 - a01 * a22;
    let c02 = a01 * a12 - a02 * a11;
    let det = a00 * c00 + a01 * c01 + a02 * c02;
    if det == 0.0 {
        return None;
    }
    let r = 1.0 / det;
    let c11 = (a00 * a22 - a02 * a02) * r;
    let c12 = (a01 * a02 - a00 * a12) * r;
    let c22 = (a00 * a11 - a01 * a01) * r;
    let (c00, c01, c02) = (c00 * r, c01 * r, c02 * r);
    let inv = Mat3::new(c00, c01, c02, c01, c11, c12, c02, c12, c22);
    inv.iter().all(|x| x.is_finite()).then_some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform numbers in [−0.5, 0.5) from a xorshift generator.
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    #[test]
    fn inverse_agrees_with_nalgebra_and_refuses_singular_matrices() {
        let mut next = uniform(0x2545f4914f6cdd1d);
        for _ in 0..200 {
            let m = Mat3::from_fn(|_, _| next());
            let a = m * m.transpose() + Mat3::identity() * 1e-3;
            let reference = a.try_inverse().unwrap();
            let got = inverse(&a).unwrap();
            let scale = reference.amax();
            assert!(
                (got - reference).amax() < 1e-12 * scale,
                "{got} vs {reference}"
            );
            assert!((got * a - Mat3::identity()).amax() < 1e-10 * scale * a.amax());
        }
        assert_eq!(
            inverse(&Mat3::new(1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 2.0)),
            None
        );
        assert_eq!(inverse(&Mat3::zeros()), None);
        assert_eq!(inverse(&(Mat3::identity() * 1e-200)), None);
        assert_eq!(inverse(&(Mat3::identity() * f64::NAN)), None);
    }

    /// Newton from λ = 0 with no shortcut (the first step computed, not assumed).
    fn newton_from_zero(a: &Mat3) -> Option<f64> {
        let (c2, c1, c0) = invariants(a);
        let mut l = 0.0_f64;
        for _ in 0..12 {
            let p = ((c2 - l) * l - c1) * l + c0;
            let dp = (2.0 * c2 - 3.0 * l) * l - c1;
            if dp.is_nan() || dp >= 0.0 {
                return None;
            }
            let step = -p / dp;
            l += step;
            if step.abs() <= 4.0 * f64::EPSILON * l {
                return Some(l);
            }
        }
        None
    }

    #[test]
    fn starting_newton_at_c0_over_c1_takes_the_same_iterates_as_starting_at_zero() {
        // Well and badly conditioned positive definite matrices (scales 1e-8 … 1e4).
        let mut next = uniform(0x51af_d7ed_558c_cd11);
        let mut checked = 0;
        for i in 0..2000 {
            let m = Mat3::from_fn(|_, _| next());
            let a = m * m.transpose() * 10f64.powi(i % 13 - 8);
            if let Some(reference) = newton_from_zero(&a) {
                assert_eq!(min_eigenvalue(&a).to_bits(), reference.to_bits(), "{a}");
                checked += 1;
            }
        }
        assert!(checked > 1900, "only {checked} matrices converged");
    }

    #[test]
    fn agrees_with_nalgebra_symmetric_eigen() {
        let mut next = uniform(0x9e3779b97f4a7c15);
        for _ in 0..200 {
            let m = Mat3::from_fn(|_, _| next());
            let a = m * m.transpose();
            let reference = a.symmetric_eigen().eigenvalues.min();
            let got = min_eigenvalue(&a);
            assert!(
                (got - reference).abs() < 1e-12 * (1.0 + a.norm()),
                "{got} vs {reference}"
            );
        }
        let diag = Mat3::from_diagonal(&nalgebra::Vector3::new(3.0, 0.5, 2.0));
        assert!((min_eigenvalue(&diag) - 0.5).abs() < 1e-15);
        assert_eq!(min_eigenvalue_closed_form(&diag), 0.5);
        // Nearly equal and equal smallest eigenvalues, and a singular matrix.
        for m in [
            Mat3::from_diagonal(&nalgebra::Vector3::new(0.2, 0.2 + 1e-9, 4.0)),
            Mat3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, 1.0)),
            Mat3::new(1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 2.0),
        ] {
            let reference = m.symmetric_eigen().eigenvalues.min();
            assert!((min_eigenvalue(&m) - reference).abs() < 1e-12, "{m}");
        }
    }
}
