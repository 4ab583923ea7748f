//! Known loop lengths for the common arm sizes.
//!
//! The kernels are written once over slices of length n = [`crate::Model::nq`]. Called through
//! [`with_known_len`], n is a compile-time constant in the branches for 6 and 7 joints, so the
//! inlined kernel's loops have known trip counts: bounds checks fold away and short loops are
//! unrolled. Other sizes run the same code with a run-time n.

/// `f(n)`, with `n` a constant inside `f` when it is 6 or 7 (`f` must be `#[inline(always)]`).
#[inline(always)]
pub(crate) fn with_known_len<R>(n: usize, f: impl FnOnce(usize) -> R) -> R {
    #[cfg(test)]
    if tests::FORCE_GENERIC.with(|g| g.get()) {
        return f(core::hint::black_box(n));
    }
    match n {
        7 => f(7),
        6 => f(6),
        _ => f(n),
    }
}

#[cfg(test)]
mod tests {
    use std::cell::Cell;

    use crate::testing::{SplitMix64, random_chain};
    use crate::{
        Model, crba, forward_kinematics, mass_matrix_and_bias, nonlinear_effects,
        position_and_jacobian, rnea,
    };

    thread_local! {
        /// In tests only: makes [`super::with_known_len`] take the run-time-length branch.
        pub(super) static FORCE_GENERIC: Cell<bool> = const { Cell::new(false) };
    }

    /// Every kernel behind `with_known_len`, at one (q, v, a), as one vector of results.
    fn kernels(model: &Model, q: &[f64], v: &[f64], a: &[f64]) -> Vec<f64> {
        let mut d = model.new_data();
        let tip = model.tip();
        let mut out = Vec::new();
        forward_kinematics(model, &mut d, q);
        for i in 0..model.nq() {
            out.extend(d.body_rot[i].iter());
            out.extend(d.body_pos[i].iter());
        }
        d.invalidate_kinematics();
        out.extend(position_and_jacobian(model, &mut d, q, tip).iter());
        out.extend(d.jac.iter());
        d.invalidate_kinematics();
        out.extend(crba(model, &mut d, q).iter());
        d.invalidate_kinematics();
        out.extend(rnea(model, &mut d, q, v, a).iter());
        d.invalidate_kinematics();
        out.extend(nonlinear_effects(model, &mut d, q, v).iter());
        d.invalidate_kinematics();
        mass_matrix_and_bias(model, &mut d, q, v);
        out.extend(d.m.iter());
        out.extend(d.nle.iter());
        out
    }

    /// The branches for 6 and 7 joints compute exactly (bitwise) what the run-time-length code
    /// computes: the known length only removes bounds checks and unrolls loops.
    #[test]
    fn known_lengths_give_the_generic_results_bitwise() {
        let mut models = vec![
            Model::builtin("kinova-gen3").expect("built-in model"),
            Model::builtin("kinova-gen3-vision").expect("built-in model"),
        ];
        models.extend((0..8u64).map(|seed| random_chain(6 + (seed as usize % 2), seed)));
        let mut rng = SplitMix64::new(11);
        for model in &models {
            let n = model.nq();
            assert!(n == 6 || n == 7);
            for _ in 0..10 {
                let q = rng.vector(n, -2.0, 2.0);
                let v = rng.vector(n, -1.0, 1.0);
                let a = rng.vector(n, -1.0, 1.0);
                let (q, v, a) = (q.as_slice(), v.as_slice(), a.as_slice());
                let known = kernels(model, q, v, a);
                FORCE_GENERIC.with(|g| g.set(true));
                let generic = kernels(model, q, v, a);
                FORCE_GENERIC.with(|g| g.set(false));
                assert_eq!(known.len(), generic.len());
                for (k, (x, y)) in known.iter().zip(&generic).enumerate() {
                    assert_eq!(x.to_bits(), y.to_bits(), "result {k}: {x} vs {y}");
                }
            }
        }
    }
}
