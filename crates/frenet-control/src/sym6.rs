//! Symmetric positive definite 6×6 matrices (the stacked task's J·Jᵀ, docs/orientation.md):
//! an LDLᵀ factorization whose solves multiply by stored reciprocal pivots (no square root, no
//! division after the six of the factorization), and λ_min by inverse iteration warm-started
//! from the last tick. Allocation-free.

use nalgebra::{Matrix6, Vector6};

/// A − diag(shift) = L D Lᵀ, L unit lower triangular, D > 0.
#[derive(Clone, Copy, Debug)]
pub struct Ldl6 {
    /// L below the diagonal, packed by rows: L_ik (k < i) at i(i−1)/2 + k.
    l: [f64; 15],
    /// 1/D.
    d_inv: [f64; 6],
}

/// The packed index of L_ik, k < i.
const fn at(i: usize, k: usize) -> usize {
    i * (i - 1) / 2 + k
}

/// Pivot j of the factorization (left-looking): w_k = L_jk D_k, D_j = A_jj − σ_j − Σ L_jk w_k,
/// L_ij = (A_ij − Σ L_ik w_k)/D_j; `ok` stays true while every pivot is > 0 (NaN fails). A
/// macro so that every loop bound is a constant and the whole factorization unrolls (a loop
/// over j does not); no early return, so that two factorizations can run in lockstep.
macro_rules! pivot {
    ($a:ident, $shift:expr, $l:ident, $d:ident, $d_inv:ident, $ok:ident, $j:literal) => {{
        let mut w = [0.0; $j];
        let mut dj = $a[($j, $j)] - $shift;
        for k in 0..$j {
            w[k] = $l[at($j, k)] * $d[k];
            dj -= $l[at($j, k)] * w[k];
        }
        $ok &= dj > 0.0;
        $d[$j] = dj;
        let r = 1.0 / dj;
        $d_inv[$j] = r;
        for i in $j + 1..6 {
            let mut s = $a[(i, $j)];
            for k in 0..$j {
                s -= $l[at(i, k)] * w[k];
            }
            $l[at(i, $j)] = s * r;
        }
    }};
}

/// Row i of the forward substitution L y = b (unit diagonal).
macro_rules! forward {
    ($y:ident, $l:expr, $i:literal) => {
        for k in 0..$i {
            $y[$i] -= $l[at($i, k)] * $y[k];
        }
    };
}

/// Row i of the back substitution Lᵀ x = y (unit diagonal).
macro_rules! back {
    ($y:ident, $l:expr, $i:literal) => {
        for k in $i + 1..6 {
            $y[$i] -= $l[at(k, $i)] * $y[k];
        }
    };
}

impl Ldl6 {
    /// The factor of A − diag(shift) (only A's lower triangle is read), or `None` when that
    /// matrix is not positive definite: a symmetric matrix is so exactly when every pivot of
    /// its LDLᵀ is > 0 (NaN refused too).
    #[inline]
    // The last pivot's D is not read again; pivots 0 and 5 have empty loops.
    #[allow(unused_assignments, clippy::reversed_empty_ranges)]
    pub fn new(a: &Matrix6<f64>, shift: &Vector6<f64>) -> Option<Self> {
        let (mut l, mut d, mut d_inv, mut ok) = ([0.0; 15], [0.0; 6], [0.0; 6], true);
        pivot!(a, shift[0], l, d, d_inv, ok, 0);
        pivot!(a, shift[1], l, d, d_inv, ok, 1);
        pivot!(a, shift[2], l, d, d_inv, ok, 2);
        pivot!(a, shift[3], l, d, d_inv, ok, 3);
        pivot!(a, shift[4], l, d, d_inv, ok, 4);
        pivot!(a, shift[5], l, d, d_inv, ok, 5);
        ok.then_some(Ldl6 { l, d_inv })
    }

    /// The factors of A and of A − diag(shift), pivot by pivot in lockstep: the two chains of
    /// six divisions are independent, so the CPU overlaps them. Each as [`Ldl6::new`] would
    /// give it (the same operations).
    #[inline]
    // The last pivot's D is not read again; pivots 0 and 5 have empty loops.
    #[allow(unused_assignments, clippy::reversed_empty_ranges)]
    pub fn pair(a: &Matrix6<f64>, shift: &Vector6<f64>) -> (Option<Self>, Option<Self>) {
        let (mut l, mut d, mut d_inv, mut ok) = ([0.0; 15], [0.0; 6], [0.0; 6], true);
        let (mut ls, mut ds, mut d_invs, mut oks) = ([0.0; 15], [0.0; 6], [0.0; 6], true);
        pivot!(a, 0.0, l, d, d_inv, ok, 0);
        pivot!(a, shift[0], ls, ds, d_invs, oks, 0);
        pivot!(a, 0.0, l, d, d_inv, ok, 1);
        pivot!(a, shift[1], ls, ds, d_invs, oks, 1);
        pivot!(a, 0.0, l, d, d_inv, ok, 2);
        pivot!(a, shift[2], ls, ds, d_invs, oks, 2);
        pivot!(a, 0.0, l, d, d_inv, ok, 3);
        pivot!(a, shift[3], ls, ds, d_invs, oks, 3);
        pivot!(a, 0.0, l, d, d_inv, ok, 4);
        pivot!(a, shift[4], ls, ds, d_invs, oks, 4);
        pivot!(a, 0.0, l, d, d_inv, ok, 5);
        pivot!(a, shift[5], ls, ds, d_invs, oks, 5);
        (
            ok.then_some(Ldl6 { l, d_inv }),
            oks.then_some(Ldl6 {
                l: ls,
                d_inv: d_invs,
            }),
        )
    }

    /// x = (L D Lᵀ)⁻¹ b: two unit-triangular substitutions and a scaling.
    #[inline]
    pub fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let mut y = [b[0], b[1], b[2], b[3], b[4], b[5]];
        forward!(y, self.l, 1);
        forward!(y, self.l, 2);
        forward!(y, self.l, 3);
        forward!(y, self.l, 4);
        forward!(y, self.l, 5);
        for (yi, r) in y.iter_mut().zip(self.d_inv) {
            *yi *= r;
        }
        back!(y, self.l, 4);
        back!(y, self.l, 3);
        back!(y, self.l, 2);
        back!(y, self.l, 1);
        back!(y, self.l, 0);
        Vector6::from(y)
    }
}

/// The relative margin of the shift below the warm Rayleigh quotient (see [`min_eigenvalue`]).
pub const SHIFT_MARGIN: f64 = 1e-4;

/// Settled when successive Rayleigh quotients agree to this, relative.
const SETTLED: f64 = 1e-12;

/// At most this many inverse-iteration steps.
const MAX_STEPS: usize = 32;

/// λ_min of a symmetric positive definite 6×6 matrix A and how it was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MinEigen {
    /// The Rayleigh quotient of the last iterate: an upper bound of λ_min (up to rounding,
    /// ≈ ε‖A‖), ≥ 0.
    pub lambda: f64,
    /// Whether the first shift σ₀ was below λ_min (else a fallback shift, or A itself).
    pub shifted: bool,
    /// The shift the iteration ran with (0: on A's own factor).
    pub sigma: f64,
    /// Inverse-iteration steps taken.
    pub steps: usize,
}

/// A's factor and the shifted one [`min_eigenvalue`] iterates with, from the warm start x.
#[derive(Clone, Copy, Debug)]
pub struct Factors {
    /// The factor of A (the solves of the law use it too).
    pub a: Ldl6,
    /// The factor of A − σI the iteration runs on, if one of the shifts gave a positive
    /// definite matrix with σ > 0.
    shifted: Option<Ldl6>,
    /// That σ.
    sigma: f64,
    /// Whether it is the first shift, σ₀ = (1 − 1e-4)·ρ₀.
    first: bool,
    rho_0: f64,
}

/// The shifts below ρ₀ tried, as (1 − m)·ρ₀, when σ₀ is not below λ_min.
const FALLBACK_MARGINS: [f64; 3] = [1e-2, 1e-1, 0.5];

impl Factors {
    /// ρ₀ = xᵀAx (x unit, zero where `mask` is), σ₀ = (1 − 1e-4)·ρ₀, and the factors of A and
    /// of A − σ₀I in lockstep ([`Ldl6::pair`]). When A − σ₀I has no factor (λ_min < σ₀: a jump,
    /// or λ_min and λ₂ crossing, where the warm start follows the wrong branch), the shifts
    /// (1 − m)·ρ₀ for m = 1e-2, 1e-1, 0.5 in turn, the first that is below λ_min kept: a shift
    /// close below λ_min separates it from a near λ₂ (rate (λ_min − σ)/(λ₂ − σ)), where the
    /// unshifted iteration (rate λ_min/λ₂) would not move. `None` when A is not positive
    /// definite.
    #[inline]
    pub fn new(a: &Matrix6<f64>, mask: &Vector6<f64>, x: &Vector6<f64>) -> Option<Self> {
        let rho_0 = x.dot(&(a * x));
        let sigma_0 = (1.0 - SHIFT_MARGIN) * rho_0;
        let (a_factor, shifted) = Ldl6::pair(a, &(mask * sigma_0));
        let first = shifted.is_some();
        let (shifted, sigma) = if first {
            (shifted, sigma_0)
        } else {
            fallback_shift(a, mask, rho_0)
        };
        Some(Factors {
            a: a_factor?,
            shifted: shifted.filter(|_| sigma > 0.0),
            sigma,
            first,
            rho_0,
        })
    }
}

/// The first of the shifts (1 − m)·ρ₀, m in [`FALLBACK_MARGINS`], below λ_min, and its factor
/// (`None` and the last shift if none is). Out of line: rare, and kept off the hot path.
#[cold]
#[inline(never)]
fn fallback_shift(a: &Matrix6<f64>, mask: &Vector6<f64>, rho_0: f64) -> (Option<Ldl6>, f64) {
    let mut sigma = rho_0;
    for m in FALLBACK_MARGINS {
        sigma = (1.0 - m) * rho_0;
        if let Some(f) = Ldl6::new(a, &(mask * sigma)) {
            return (Some(f), sigma);
        }
    }
    (None, sigma)
}

/// λ_min(A) by inverse iteration from `x` (unit, the last tick's eigenvector: A changes little
/// from tick to tick, so its Rayleigh quotient ρ₀ = xᵀAx is already within ~1e-6 relative of
/// λ_min on the paper helix). The iteration runs on A − σ₀I with σ₀ = (1 − 1e-4)·ρ₀ when
/// that matrix is positive definite — its factor exists exactly when σ₀ < λ_min — so each step
/// shrinks the eigenvector error by (λ_min − σ₀)/(λ₂ − σ₀) ≤ 1e-4·ρ₀/(λ₂ − λ_min) (≤ 2e-3 on
/// the paper helix, where λ₂/λ_min ≥ 1.057) and two steps settle; otherwise (the first tick, a
/// sudden change of A, a crossing of λ_min and λ₂) on a shift further below
/// ([`Factors::new`]), or on A's own factor, at the rate λ_min/λ₂. Stops when successive
/// Rayleigh quotients agree to 1e-12 relative, or after 32 steps. The iterates are not
/// normalized inside the loop (no square root on the chain): for y = (A − σI)⁻¹x, the
/// Rayleigh quotient of y is σ + xᵀy/yᵀy (no product with A). `mask` zeroes the padded
/// component of the axis goal (its unit diagonal is not an eigenvalue of the task, and is not
/// shifted). Leaves the unit eigenvector estimate in `x`.
pub fn min_eigenvalue(f: &Factors, mask: &Vector6<f64>, x: &mut Vector6<f64>) -> MinEigen {
    let (factor, sigma) = match &f.shifted {
        Some(s) => (s, f.sigma),
        None => (&f.a, 0.0),
    };
    let shifted = f.shifted.is_some() && f.first;
    let mut y = *x;
    let mut lambda = f.rho_0;
    let mut steps = 0;
    while steps < MAX_STEPS {
        steps += 1;
        let z = factor.solve(&y);
        let n2 = z.norm_squared();
        if !(n2.is_finite() && n2 > 0.0) {
            *x = start_vector().component_mul(mask).normalize();
            return MinEigen {
                lambda: 0.0,
                shifted,
                sigma,
                steps,
            };
        }
        let l = sigma + y.dot(&z) / n2;
        y = z.component_mul(mask);
        if !(1e-100..=1e100).contains(&n2) {
            // Rarely: keep the unnormalized iterates far from overflow and underflow.
            y /= n2.sqrt();
        }
        let settled = (lambda - l).abs() <= SETTLED * l.abs();
        lambda = l;
        if settled {
            break;
        }
    }
    *x = y.normalize();
    MinEigen {
        lambda: lambda.max(0.0),
        shifted,
        sigma,
        steps,
    }
}

/// The eigenvector estimate before the first tick (any vector not ⊥ the eigenvector does).
pub fn start_vector() -> Vector6<f64> {
    Vector6::new(1.0, 0.9, 0.8, 0.7, 0.6, 0.5).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform numbers in [−0.5, 0.5) from a xorshift generator.
    fn rng(state: &mut u64) -> f64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    /// J Jᵀ of a random 6×7 J.
    fn spd(state: &mut u64) -> Matrix6<f64> {
        let j = nalgebra::SMatrix::<f64, 6, 7>::from_fn(|_, _| rng(state));
        j * j.transpose()
    }

    #[test]
    fn ldl_solves_as_nalgebra_cholesky_and_refuses_indefinite_matrices() {
        let mut st = 0x9e37_79b9_7f4a_7c15;
        for _ in 0..200 {
            let a = spd(&mut st);
            let b = Vector6::from_fn(|_, _| rng(&mut st));
            let ours = Ldl6::new(&a, &Vector6::zeros()).unwrap().solve(&b);
            let want = a.cholesky().unwrap().solve(&b);
            assert!(
                (ours - want).norm() <= 1e-9 * want.norm(),
                "{ours} vs {want}"
            );
            // Shifted just above / below λ_min: the factor exists exactly below.
            let l_min = a.symmetric_eigenvalues().min();
            let ones = Vector6::repeat(1.0);
            assert!(Ldl6::new(&a, &(ones * (l_min * 1.001))).is_none());
            assert!(Ldl6::new(&a, &(ones * (l_min * 0.999))).is_some());
        }
        let mut nan = Matrix6::identity();
        nan[(3, 3)] = f64::NAN;
        assert!(Ldl6::new(&nan, &Vector6::zeros()).is_none());
    }

    /// Q Λ Qᵀ with Q a random rotation (QR of a random matrix) and the given spectrum.
    fn with_spectrum(state: &mut u64, spectrum: [f64; 6]) -> Matrix6<f64> {
        let q = Matrix6::from_fn(|_, _| rng(state)).qr().q();
        q * Matrix6::from_diagonal(&Vector6::from(spectrum)) * q.transpose()
    }

    /// Over a slowly changing sequence of matrices (as along a path) λ_min equals the symmetric
    /// eigensolver's, on the shifted path in at most 3 steps; after a jump to an unrelated
    /// matrix (the warm start useless: ρ₀ > λ_min, no shifted factor) the fallback on A's own
    /// factor still converges, and the next ticks are shifted again. Always an upper bound, up to rounding (ε‖A‖).
    #[test]
    fn min_eigenvalue_follows_a_sequence_and_falls_back_after_a_jump() {
        let mut st = 0x2545_f491_4f6c_dd1d;
        let (a0, a1) = (spd(&mut st), spd(&mut st));
        let b = with_spectrum(&mut st, [0.01, 0.03, 0.2, 0.5, 1.0, 3.0]);
        let ones = Vector6::repeat(1.0);
        let mut x = start_vector();
        let mut fallbacks = Vec::new();
        for k in 0..160 {
            let a = if k < 100 {
                let t = k as f64 * 1e-3;
                a0 * (1.0 - t) + a1 * t
            } else {
                // The jump at tick 100, then a slow drift.
                b + a0 * ((k - 100) as f64 * 1e-4)
            };
            let f = Factors::new(&a, &ones, &x).unwrap();
            let got = min_eigenvalue(&f, &ones, &mut x);
            let want = a.symmetric_eigenvalues().min();
            assert!(
                (got.lambda - want).abs() <= 1e-10 * want
                    && got.lambda >= want - 16.0 * f64::EPSILON * a.norm(),
                "tick {k}: {got:?} vs {want}"
            );
            if got.shifted {
                assert!(got.steps <= 3, "tick {k}: {got:?}");
            } else {
                fallbacks.push(k);
            }
        }
        assert_eq!(fallbacks, [0, 100]);
    }

    /// The axis goal's padded component: masked out of the iteration, its unit diagonal not
    /// taken for an eigenvalue even when it is the smallest.
    #[test]
    fn masked_component_is_not_an_eigenvalue() {
        let mut st = 0x1234_5678_9abc_def1;
        let j = nalgebra::SMatrix::<f64, 5, 7>::from_fn(|_, _| 3.0 * rng(&mut st));
        let a5 = j * j.transpose();
        let mut a = Matrix6::identity() * 1e-3;
        a.fixed_view_mut::<5, 5>(0, 0).copy_from(&a5);
        let mask = Vector6::new(1.0, 1.0, 1.0, 1.0, 1.0, 0.0);
        let mut x = start_vector().component_mul(&mask).normalize();
        for _ in 0..3 {
            let f = Factors::new(&a, &mask, &x).unwrap();
            let got = min_eigenvalue(&f, &mask, &mut x);
            let want = a5.symmetric_eigenvalues().min();
            assert!(
                want > 1e-2,
                "the test needs the padding below λ_min: {want}"
            );
            assert!(
                (got.lambda - want).abs() <= 1e-10 * want,
                "{got:?} vs {want}"
            );
        }
    }
}
