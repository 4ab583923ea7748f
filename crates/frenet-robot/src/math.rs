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

pub use frenet_math::{sin_cos, sin_cos_into};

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
