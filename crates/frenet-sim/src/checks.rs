//! The numeric checks a simulation's parts must pass, shared by the TOML scenario (which names
//! its fields, e.g. `simulation.step`) and [`crate::SimulationBuilder::build`] (which names the
//! builder's parts, e.g. `integrator.step`): an error is (field, what was expected and found).

use crate::effects::{Friction, Saturation, Sensors, VelocitySource};
use crate::scenario::{ControlMode, IntegratorKind, Limits};

pub(crate) type Field = (String, String);

/// `x` if finite and > 0.
pub(crate) fn positive(field: &str, x: f64) -> Result<f64, Field> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err((
            field.to_string(),
            format!("expected a positive finite number, found {x}"),
        ))
    }
}

/// `x` if finite and ≥ 0.
pub(crate) fn non_negative(field: &str, x: f64) -> Result<f64, Field> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err((
            field.to_string(),
            format!("expected a non-negative finite number, found {x}"),
        ))
    }
}

/// radau5's tolerances: below rtol ≈ 1e-13 the error estimate is rounding noise (the step size
/// collapses); at 0.1 and above it no longer controls anything; atol is an absolute error on
/// radians and seconds.
pub(crate) fn radau5_tolerances(
    (rtol_field, rtol): (&str, f64),
    (atol_field, atol): (&str, f64),
) -> Result<(), Field> {
    positive(rtol_field, rtol)?;
    positive(atol_field, atol)?;
    if !(1e-13..0.1).contains(&rtol) {
        return Err((
            rtol_field.to_string(),
            format!("expected 1e-13 ≤ rtol < 0.1, found {rtol:e}"),
        ));
    }
    if atol >= 1.0 {
        return Err((
            atol_field.to_string(),
            format!("expected atol < 1 (an absolute error on radians and seconds), found {atol:e}"),
        ));
    }
    Ok(())
}

/// Samples fall on steps (or control periods), so that recorded values are computed, not
/// interpolated: `every` must be a whole multiple of the step or period (`what` names the field
/// that sets it).
pub(crate) fn every_on_the_grid(
    every_field: &str,
    every: f64,
    period: Option<(&str, f64)>,
) -> Result<(), Field> {
    if let Some((what, period)) = period {
        let ratio = every / period;
        if (ratio - ratio.round()).abs() > 1e-9 * ratio.max(1.0) || ratio.round() < 1.0 {
            return Err((
                every_field.to_string(),
                format!(
                    "must be a whole multiple of the period set by {what} ({period} s), found {every} s"
                ),
            ));
        }
    }
    Ok(())
}

/// The most fixed steps (or plant substeps) a scenario may ask for: at ≈ 1 µs a step, about
/// a quarter of an hour of computing.
pub const MAX_STEPS: f64 = 1e9;
/// The most recorded samples a scenario may ask for: each holds ≈ 65 numbers in memory until
/// the run ends (≈ 2.6 GB at this bound).
pub const MAX_SAMPLES: f64 = 5e6;

/// Refuses a duration, step, control rate or output period that asks for more than
/// [`MAX_STEPS`] steps or [`MAX_SAMPLES`] samples (a typo such as `duration = 1e30` would
/// otherwise run for ever or fill the memory).
pub(crate) fn check_run_size(
    duration: f64,
    control: ControlMode,
    integrator: IntegratorKind,
    every: f64,
) -> Result<(), Field> {
    let steps = match (control, integrator) {
        (ControlMode::Sampled { rate, substeps }, _) => Some((
            "simulation.control_rate and simulation.substeps",
            duration * rate * f64::from(substeps),
        )),
        (_, IntegratorKind::SemiImplicit { step } | IntegratorKind::Rk4 { step }) => {
            Some(("simulation.step", duration / step))
        }
        _ => None,
    };
    if let Some((step_fields, n)) = steps
        && n > MAX_STEPS
    {
        // The duration is what a user most often sets too large (a typo, an override).
        return Err((
            "simulation.duration".to_string(),
            format!(
                "{duration} s would take {n:.3e} integration steps, expected at most {MAX_STEPS:.0e} \
                 (a shorter simulation.duration, or a coarser {step_fields})"
            ),
        ));
    }
    let samples = duration / every;
    if samples > MAX_SAMPLES {
        return Err((
            "output.every".to_string(),
            format!(
                "{duration} s every {every} s would record {samples:.3e} samples, expected at most \
                 {MAX_SAMPLES:.0e} (a longer output.every or a shorter simulation.duration)"
            ),
        ));
    }
    Ok(())
}

/// The most periods a command delay may hold.
pub(crate) const MAX_DELAY_PERIODS: usize = 1000;

/// One value per joint, each finite and ≥ 0 (> 0 when `positive_only`).
fn per_joint(field: &str, v: &[f64], n: usize, positive_only: bool) -> Result<(), Field> {
    if v.len() != n {
        return Err((
            field.to_string(),
            format!("expected {n} values (one per joint), found {}", v.len()),
        ));
    }
    for (i, &x) in v.iter().enumerate() {
        let at = format!("{field}[{i}]");
        let checked = if positive_only {
            positive(&at, x).map(|_| ())
        } else {
            non_negative(&at, x).map(|_| ())
        };
        checked.map_err(|(f, m)| (f, format!("joint {}: {m}", i + 1)))?;
    }
    Ok(())
}

/// The parts of [`crate::SimulationBuilder`] beyond the model, path, controller and initial
/// state, checked for a model of `n` joints: everything the TOML scenario checks on its fields,
/// so that a simulation built in code is held to the same rules.
#[allow(clippy::too_many_arguments)]
pub(crate) fn builder_parts(
    n: usize,
    duration: f64,
    every: f64,
    limits: &Limits,
    control: ControlMode,
    integrator: IntegratorKind,
    delay_periods: usize,
    friction: Option<&Friction>,
    saturation: Option<&Saturation>,
    sensors: Option<&Sensors>,
) -> Result<(), Field> {
    positive("settings.duration", duration)?;
    positive("settings.every", every)?;
    if every > duration {
        return Err((
            "settings.every".into(),
            format!("the sample period {every} s is longer than the duration {duration} s"),
        ));
    }
    positive("settings.limits.torque_factor", limits.torque_factor)?;
    positive("settings.limits.max_q_dot", limits.max_q_dot)?;
    positive("settings.limits.min_sigma", limits.min_sigma)?;
    let period = match (control, integrator) {
        (ControlMode::Sampled { rate, substeps }, _) => {
            positive("sampled.rate", rate)?;
            if substeps == 0 {
                return Err(("sampled.substeps".into(), "expected at least 1".into()));
            }
            Some(("sampled.rate", 1.0 / rate))
        }
        (_, IntegratorKind::SemiImplicit { step } | IntegratorKind::Rk4 { step }) => {
            positive("integrator.step", step)?;
            if step > duration {
                return Err((
                    "integrator.step".into(),
                    format!("the step {step} s is longer than the duration {duration} s"),
                ));
            }
            Some(("integrator.step", step))
        }
        (_, IntegratorKind::Radau5 { rtol, atol }) => {
            radau5_tolerances(("integrator.rtol", rtol), ("integrator.atol", atol))?;
            None
        }
    };
    every_on_the_grid("settings.every", every, period)?;
    check_run_size(duration, control, integrator, every)?;
    if delay_periods > MAX_DELAY_PERIODS {
        return Err((
            "delay_periods".into(),
            format!("expected at most {MAX_DELAY_PERIODS} periods, found {delay_periods}"),
        ));
    }
    if let Some(f) = friction {
        per_joint("friction.viscous", &f.viscous, n, false)?;
        per_joint("friction.coulomb", &f.coulomb, n, false)?;
        positive("friction.v_s", f.v_s)?;
    }
    if let Some(s) = saturation {
        per_joint("saturation.limit", &s.limit, n, true)?;
    }
    if let Some(s) = sensors {
        per_joint("sensors.resolution", &s.resolution, n, false)?;
        non_negative("sensors.noise_q", s.noise_q)?;
        non_negative("sensors.noise_q_dot", s.noise_q_dot)?;
        if let VelocitySource::FilteredDifference { cutoff_hz } = s.velocity {
            positive("sensors.velocity.cutoff_hz", cutoff_hz)?;
        }
    }
    Ok(())
}
