//! The kinematic controller of eq. (14): q̇_ref = L#(ḋ_d − K_k e_d − F).

use crate::math::{Mat3, Vec3, VecN};
use crate::path_coords::PathCoords;
use crate::sym3;

/// Damped least squares near a singular L, off by default (the paper's L# is undamped).
///
/// With σ_min the smallest singular value of L, L# = Lᵀ(LLᵀ + μ²I)⁻¹ where
/// μ² = (1 − (σ_min/ε)²)·μ_max² when σ_min < ε and μ² = 0 otherwise, so the law is the paper's
/// exactly away from singularities and varies continuously.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping {
    /// ε: damping starts below this σ_min [m/rad].
    pub sigma_threshold: f64,
    /// μ_max: the damping at σ_min = 0 [m/rad].
    pub mu_max: f64,
}

/// A null-space term (I − L#L)·z with z = −k_0·(q − q_posture): a posture objective for the
/// redundant joints, off by default. With damping active the projector is approximate.
#[derive(Clone, Debug, PartialEq)]
pub struct NullSpace {
    /// k_0 [1/s].
    pub gain: f64,
    /// q_posture [rad or m].
    pub q_posture: VecN,
}

/// Eq. (14) with its options.
#[derive(Clone, Debug, PartialEq)]
pub struct KinematicController {
    /// K_k = diag(k_k) [1/s], positive.
    pub k_k: Vec3,
    /// Optional damped least squares.
    pub damping: Option<Damping>,
    /// Optional null-space posture term.
    pub null_space: Option<NullSpace>,
}

/// What one evaluation of eq. (14) reports besides q̇_ref.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KinematicReport {
    /// e_d = d − d_d [m].
    pub e_d: Vec3,
    /// σ_min(L) [m/rad].
    pub sigma_min: f64,
    /// μ² actually used (0 without damping) [m²/rad²].
    pub mu2: f64,
    /// False when L·Lᵀ + μ²I could not be inverted (q̇_ref is then left at zero).
    pub regular: bool,
}

impl KinematicController {
    /// The paper's law with K_k = diag(k_k), no damping, no null-space term.
    pub fn paper(k_k: Vec3) -> Self {
        KinematicController {
            k_k,
            damping: None,
            null_space: None,
        }
    }

    /// Computes q̇_ref into `q_dot_ref` (length n). `scratch` is an n-vector workspace.
    /// Allocation-free.
    pub fn q_dot_ref_into(
        &self,
        pc: &PathCoords,
        d_d: &Vec3,
        d_dot_d: &Vec3,
        q: &[f64],
        q_dot_ref: &mut VecN,
        scratch: &mut VecN,
    ) -> KinematicReport {
        let l = &pc.l;
        let e_d = pc.d - d_d;
        // A = L Lᵀ = Σ_j l_j l_jᵀ: its six distinct entries, column by column.
        let [mut xx, mut xy, mut xz, mut yy, mut yz, mut zz] = [0.0; 6];
        for c in l.as_slice().chunks_exact(3) {
            xx += c[0] * c[0];
            xy += c[0] * c[1];
            xz += c[0] * c[2];
            yy += c[1] * c[1];
            yz += c[1] * c[2];
            zz += c[2] * c[2];
        }
        let mut a = Mat3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
        let sigma_min = sym3::min_eigenvalue(&a).max(0.0).sqrt();
        let mut mu2 = 0.0;
        if let Some(dls) = &self.damping
            && sigma_min < dls.sigma_threshold
        {
            mu2 = (1.0 - (sigma_min / dls.sigma_threshold).powi(2)) * dls.mu_max.powi(2);
            a += Mat3::identity() * mu2;
        }
        let Some(a_inv) = sym3::inverse(&a) else {
            q_dot_ref.fill(0.0);
            return KinematicReport {
                e_d,
                sigma_min,
                mu2,
                regular: false,
            };
        };
        // v = ḋ_d − K_k e_d − F; q̇_ref = Lᵀ (LLᵀ)⁻¹ v, eq. (14).
        let v = d_dot_d - self.k_k.component_mul(&e_d) - pc.f;
        let w = a_inv * v;
        // q̇_ref = Lᵀ w, column by column.
        debug_assert_eq!(q_dot_ref.len(), l.ncols());
        let cols = l.as_slice().chunks_exact(3);
        for (qr, c) in q_dot_ref.as_mut_slice().iter_mut().zip(cols) {
            *qr = c[0] * w.x + c[1] * w.y + c[2] * w.z;
        }
        if let Some(ns) = &self.null_space {
            // z − L#(L z): the projection (I − L#L) z.
            for i in 0..scratch.len() {
                scratch[i] = -ns.gain * (q[i] - ns.q_posture[i]);
            }
            let lz = l * &*scratch;
            let w = a_inv * lz;
            *q_dot_ref += &*scratch;
            q_dot_ref.gemv_tr(-1.0, l, &w, 1.0);
        }
        KinematicReport {
            e_d,
            sigma_min,
            mu2,
            regular: true,
        }
    }
}
