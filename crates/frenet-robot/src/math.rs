//! The concrete math types of the crate: `f64` on fixed-size nalgebra types.

/// A 3-vector [m, m/s, rad/s, N, … as documented where used].
pub type Vec3 = nalgebra::Vector3<f64>;
/// A 3×3 matrix (rotations, rotational inertias).
pub type Mat3 = nalgebra::Matrix3<f64>;
/// A rigid transform `a_from_b`: maps coordinates in frame b to frame a.
pub type Iso3 = nalgebra::Isometry3<f64>;

/// The skew-symmetric matrix `[v]×` with `[v]× w = v × w`.
#[inline]
pub fn skew(v: &Vec3) -> Mat3 {
    Mat3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Rotation matrix of URDF roll-pitch-yaw angles: `R = Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn rotation_from_rpy(roll: f64, pitch: f64, yaw: f64) -> Mat3 {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    Mat3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// A rotation `R` with `R e_z = a` for a unit vector `a`. Exact for `a = ±e_z`.
pub(crate) fn rotation_z_to(a: &Vec3) -> Mat3 {
    if a.x == 0.0 && a.y == 0.0 {
        if a.z > 0.0 {
            return Mat3::identity();
        }
        // A half turn about x.
        return Mat3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
    }
    // Rodrigues: rotate e_z onto a about k = e_z × a.
    let z = Vec3::z();
    let k = z.cross(a);
    let s = k.norm();
    let c = z.dot(a);
    let k = k / s;
    let kx = skew(&k);
    Mat3::identity() + kx * s + kx * kx * (1.0 - c)
}

/// π/2 split into two 33-bit parts and a remainder: `k · PIO2_HI` and `k · PIO2_MID` are exact
/// for |k| < 2²⁰ (computed for this crate from 80 digits of π).
const PIO2_HI: f64 = 1.5707963267341256;
const PIO2_MID: f64 = 6.077100506303966e-11;
const PIO2_LO: f64 = 2.0222662487959506e-21;

/// (sin x, cos x) for joint angles: reduction by π/2 in three parts and the Taylor series on
/// [−π/4, π/4] to x¹⁷ / x¹⁶ (truncation < 1e-17), within a few ulp of the correctly rounded
/// values for |x| < 1e5; larger or non-finite arguments go to the standard library. About twice
/// as fast as `f64::sin_cos`, and seven independent calls pipeline well.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= 1e5 {
        return x.sin_cos();
    }
    let (s, c) = sin_cos_lanes([x]);
    (s[0], c[0])
}

/// [`sin_cos`] of every `q[i]` into `s[i]`, `c[i]` (bitwise the same values), two joints at a
/// time (one SSE2 register per quantity, see [`sin_cos_lanes`]).
#[inline(always)]
pub(crate) fn sin_cos_into(q: &[f64], s: &mut [f64], c: &mut [f64]) {
    debug_assert!(s.len() == q.len() && c.len() == q.len());
    if q.iter().any(|x| x.is_nan() || x.abs() >= 1e5) {
        for ((x, s), c) in q.iter().zip(s).zip(c) {
            (*s, *c) = sin_cos(*x);
        }
        return;
    }
    let pairs = q.len() / 2;
    for p in 0..pairs {
        let (sv, cv) = sin_cos_lanes([q[2 * p], q[2 * p + 1]]);
        s[2 * p..2 * p + 2].copy_from_slice(&sv);
        c[2 * p..2 * p + 2].copy_from_slice(&cv);
    }
    if q.len() % 2 == 1 {
        let last = q.len() - 1;
        let (sv, cv) = sin_cos_lanes([q[last]]);
        (s[last], c[last]) = (sv[0], cv[0]);
    }
}

/// The kernel of [`sin_cos`] on `L` arguments (|x| < 1e5, not NaN), lane by lane without
/// branches so that L = 2 becomes packed arithmetic: the quadrant k mod 4 is read from the low
/// mantissa bits of `x · 2/π + 1.5·2⁵²` and applied by bit selects and sign flips.
#[inline(always)]
fn sin_cos_lanes<const L: usize>(x: [f64; L]) -> ([f64; L], [f64; L]) {
    const SHIFT: f64 = 6755399441055744.0;
    const SIGN: u64 = 1 << 63;
    let (mut so, mut co) = ([0.0; L], [0.0; L]);
    for l in 0..L {
        let x = x[l];
        let t = x * core::f64::consts::FRAC_2_PI + SHIFT;
        let kf = t - SHIFT;
        // t = 1.5·2⁵² + k exactly, so its two lowest mantissa bits are k mod 4.
        let k = t.to_bits();
        let r = ((x - kf * PIO2_HI) - kf * PIO2_MID) - kf * PIO2_LO;
        let r2 = r * r;
        // sin r = r (1 − r²/3! + r⁴/5! − …), cos r = 1 − r²/2! + r⁴/4! − …
        let sr = r
            * (1.0
                + r2 * (-1.0 / 6.0
                    + r2 * (1.0 / 120.0
                        + r2 * (-1.0 / 5040.0
                            + r2 * (1.0 / 362880.0
                                + r2 * (-1.0 / 39916800.0
                                    + r2 * (1.0 / 6227020800.0
                                        + r2 * (-1.0 / 1307674368000.0
                                            + r2 * (1.0 / 355687428096000.0)))))))));
        let cr = 1.0
            + r2 * (-0.5
                + r2 * (1.0 / 24.0
                    + r2 * (-1.0 / 720.0
                        + r2 * (1.0 / 40320.0
                            + r2 * (-1.0 / 3628800.0
                                + r2 * (1.0 / 479001600.0
                                    + r2 * (-1.0 / 87178291200.0
                                        + r2 * (1.0 / 20922789888000.0))))))));
        // k odd: swap; sin negative for k ≡ 2, 3, cos negative for k ≡ 1, 2 (mod 4).
        let odd = 0u64.wrapping_sub(k & 1);
        let (sb, cb) = (sr.to_bits(), cr.to_bits());
        let sv = (cb & odd) | (sb & !odd);
        let cv = (sb & odd) | (cb & !odd);
        so[l] = f64::from_bits(sv ^ ((k << 62) & SIGN));
        co[l] = f64::from_bits(cv ^ ((k.wrapping_add(1) << 62) & SIGN));
    }
    (so, co)
}

/// `a · b` for 3×3 matrices, written out (nalgebra's generic product is not always inlined).
#[inline(always)]
pub(crate) fn mul3(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut c = Mat3::zeros();
    for j in 0..3 {
        let (b0, b1, b2) = (b[(0, j)], b[(1, j)], b[(2, j)]);
        c[(0, j)] = a[(0, 0)] * b0 + a[(0, 1)] * b1 + a[(0, 2)] * b2;
        c[(1, j)] = a[(1, 0)] * b0 + a[(1, 1)] * b1 + a[(1, 2)] * b2;
        c[(2, j)] = a[(2, 0)] * b0 + a[(2, 1)] * b1 + a[(2, 2)] * b2;
    }
    c
}

/// `a · bᵀ` for 3×3 matrices.
#[inline(always)]
pub(crate) fn mul3_tr(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut c = Mat3::zeros();
    for j in 0..3 {
        let (b0, b1, b2) = (b[(j, 0)], b[(j, 1)], b[(j, 2)]);
        c[(0, j)] = a[(0, 0)] * b0 + a[(0, 1)] * b1 + a[(0, 2)] * b2;
        c[(1, j)] = a[(1, 0)] * b0 + a[(1, 1)] * b1 + a[(1, 2)] * b2;
        c[(2, j)] = a[(2, 0)] * b0 + a[(2, 1)] * b1 + a[(2, 2)] * b2;
    }
    c
}

/// `R S Rᵀ` for a symmetric S (the result is symmetric; six entries computed).
#[inline(always)]
pub(crate) fn rotate_symmetric(r: &Mat3, s: &Mat3) -> Mat3 {
    let a = mul3(r, s);
    let mut c = Mat3::zeros();
    for i in 0..3 {
        for j in 0..=i {
            let x = a[(i, 0)] * r[(j, 0)] + a[(i, 1)] * r[(j, 1)] + a[(i, 2)] * r[(j, 2)];
            c[(i, j)] = x;
            c[(j, i)] = x;
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_matches_the_standard_library() {
        let mut x = -2000.0;
        let mut worst: f64 = 0.0;
        while x < 2000.0 {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
            x += 0.000_731_3;
        }
        // Absolute error of a few ulp of 1 (the reduction error grows with |x|).
        assert!(worst < 2e-15, "worst {worst:e}");
        for x in [
            0.0,
            -0.0,
            1e-300,
            core::f64::consts::FRAC_PI_4,
            core::f64::consts::PI,
            99_999.9,
        ] {
            let (s, c) = sin_cos(x);
            assert!(
                (s - x.sin()).abs() < 1e-14 && (c - x.cos()).abs() < 1e-14,
                "{x}"
            );
        }
        assert!(sin_cos(f64::NAN).0.is_nan());
        let q: Vec<f64> = (0..4000).map(|i| -150.0 + 0.0753 * i as f64).collect();
        let (mut s, mut c) = (vec![0.0; q.len()], vec![0.0; q.len()]);
        sin_cos_into(&q, &mut s, &mut c);
        for ((x, s), c) in q.iter().zip(&s).zip(&c) {
            let (s0, c0) = sin_cos(*x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (s0.to_bits(), c0.to_bits()),
                "{x}"
            );
        }
        let q = [0.3, f64::NAN, 2e5, -0.0];
        let (mut s, mut c) = ([0.0; 4], [0.0; 4]);
        sin_cos_into(&q, &mut s, &mut c);
        assert!(s[1].is_nan() && s[2] == 2e5f64.sin() && c[3] == 1.0 && s[0] == sin_cos(0.3).0);
        assert_eq!(sin_cos(1e6), 1e6f64.sin_cos());
    }
}
