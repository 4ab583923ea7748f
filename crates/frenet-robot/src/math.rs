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
