//! Both stages of the cascade (Fig. 3) in one allocation-free tick.

use frenet_path::Frame;

use crate::kinematic::{KinematicController, KinematicReport};
use crate::lambda_tracking::LambdaTracking;
use crate::math::{Mat3xN, Vec3, VecN};
use crate::path_coords::PathCoords;

/// The cascaded controller: eq. (14) feeding eqs. (16)–(18).
#[derive(Clone, Debug, PartialEq)]
pub struct Cascade {
    /// The kinematic stage, eq. (14).
    pub kinematic: KinematicController,
    /// The dynamic stage, eqs. (17)–(18).
    pub dynamic: LambdaTracking,
    /// d_d, the desired position in the Serret–Frenet frame [m] (0 in the paper).
    pub d_d: Vec3,
    /// ḋ_d [m/s] (0 in the paper).
    pub d_dot_d: Vec3,
}

/// Borrowed inputs of one tick.
#[derive(Clone, Copy, Debug)]
pub struct CascadeInput<'a> {
    /// The path frame at the current s.
    pub frame: &'a Frame,
    /// ṡ [m/s].
    pub s_dot: f64,
    /// Guidance point p = k(q) [m], eq. (5).
    pub p: &'a Vec3,
    /// J_v(q), 3×n, eq. (7).
    pub j_v: &'a Mat3xN,
    /// q [rad].
    pub q: &'a [f64],
    /// q̇ [rad/s] (measured or estimated).
    pub q_dot: &'a [f64],
    /// e_q = ∫ė_q dt [rad], a controller state.
    pub e_q: &'a VecN,
    /// The adaptive gain K, a controller state.
    pub k: f64,
}

/// Caller-owned outputs of one tick (allocated once with [`CascadeOutput::new`]).
#[derive(Clone, Debug)]
pub struct CascadeOutput {
    /// d, L, F (eqs. 9–13).
    pub coords: PathCoords,
    /// e_d, σ_min(L) and regularity of eq. (14).
    pub kinematic: KinematicReport,
    /// q̇_ref [rad/s], eq. (14).
    pub q_dot_ref: VecN,
    /// ė_q = q̇ − q̇_ref [rad/s], eq. (16).
    pub e_q_dot: VecN,
    /// E = K_d ė_q + K_p e_q, eq. (17).
    pub e: VecN,
    /// ‖E‖.
    pub e_norm: f64,
    /// u = −K·E [N·m], eq. (17).
    pub u: VecN,
    /// K̇, eq. (18).
    pub k_dot: f64,
    scratch: VecN,
}

impl CascadeOutput {
    /// Buffers for an n-joint arm.
    pub fn new(n: usize) -> Self {
        CascadeOutput {
            coords: PathCoords::new(n),
            kinematic: KinematicReport {
                e_d: Vec3::zeros(),
                sigma_min: 0.0,
                mu2: 0.0,
                regular: true,
            },
            q_dot_ref: VecN::zeros(n),
            e_q_dot: VecN::zeros(n),
            e: VecN::zeros(n),
            e_norm: 0.0,
            u: VecN::zeros(n),
            k_dot: 0.0,
            scratch: VecN::zeros(n),
        }
    }
}

impl Cascade {
    /// The kinematic stage only: fills `out.coords`, `out.kinematic`, `out.q_dot_ref`.
    pub fn kinematic_into(&self, input: &CascadeInput<'_>, out: &mut CascadeOutput) {
        out.coords
            .update(input.frame, input.s_dot, input.p, input.j_v);
        out.kinematic = self.kinematic.q_dot_ref_into(
            &out.coords,
            &self.d_d,
            &self.d_dot_d,
            input.q,
            &mut out.q_dot_ref,
            &mut out.scratch,
        );
    }

    /// One full tick: eqs. (9)–(18). Allocation-free.
    pub fn tick(&self, input: &CascadeInput<'_>, out: &mut CascadeOutput) {
        self.kinematic_into(input, out);
        let e_q_dot = out.e_q_dot.as_mut_slice().iter_mut();
        for ((e, &qd), &qr) in e_q_dot.zip(input.q_dot).zip(out.q_dot_ref.as_slice()) {
            *e = qd - qr;
        }
        let (e_norm, k_dot) =
            self.dynamic
                .eval_into(&out.e_q_dot, input.e_q, input.k, &mut out.e, &mut out.u);
        out.e_norm = e_norm;
        out.k_dot = k_dot;
    }
}
