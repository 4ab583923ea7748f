//! The run's figures, the analogues of the paper's Figs. 6–11, built from the recorded series.

use std::path::Path;
use std::sync::Arc;

use crate::columns::Columns;
use crate::joint_groups::JointAxes;
use frenet_report::{
    Band, Figure, FigureFormats, LineStyle, Marker, Panel, Path3d, Path3dSeries, PlotError, Series,
};

/// One named run for overlay figures (a single run for `frenet run`).
pub struct RunSeries<'a> {
    pub label: &'a str,
    pub rec: &'a dyn Columns,
    pub style: LineStyle,
    /// Index into frenet_report's palette.
    pub color: usize,
    /// When the run ended before its duration: the time [s] and the termination's name
    /// (`diverged`, `joint-limit`, …), marked on every time axis.
    pub ended_early: Option<(f64, &'a str)>,
}

fn col(rec: &dyn Columns, name: &str) -> Vec<f64> {
    rec.col(name)
}

/// A column for a series: shared with the table, not copied (empty if missing, as `col`).
fn shared(rec: &dyn Columns, name: &str) -> Arc<[f64]> {
    rec.shared(name).unwrap_or_else(|| Arc::from([]))
}

/// " (not in: B, C)" naming the runs that lack every one of `names` (a log without torques),
/// or "" when all have one: the figure says what it cannot show rather than drawing it empty.
pub fn missing_note(runs: &[RunSeries<'_>], names: &[String]) -> String {
    let missing: Vec<&str> = runs
        .iter()
        .filter(|r| names.iter().all(|n| r.rec.get(n).is_none()))
        .map(|r| r.label)
        .collect();
    if missing.is_empty() {
        String::new()
    } else {
        format!(" (not in: {})", missing.join(", "))
    }
}

fn joint_panels(
    runs: &[RunSeries<'_>],
    prefix: &str,
    unit: &dyn Fn(usize) -> String,
    joints: std::ops::Range<usize>,
    band: Option<(&str, &dyn Fn(usize) -> f64)>,
) -> Vec<Panel> {
    joints
        .map(|i| Panel {
            title: format!(
                "joint {}{}",
                i + 1,
                missing_note(runs, &[format!("{prefix}{}", i + 1)])
            ),
            y_label: unit(i),
            // An input without the column (a log without torques) is left out, not drawn empty.
            series: runs
                .iter()
                .filter(|r| r.rec.get(&format!("{prefix}{}", i + 1)).is_some())
                .map(|r| Series {
                    label: if runs.len() == 1 {
                        format!("{prefix}{}", i + 1)
                    } else {
                        r.label.to_string()
                    },
                    x: shared(r.rec, "t"),
                    y: shared(r.rec, &format!("{prefix}{}", i + 1)),
                    style: r.style,
                    color: r.color,
                })
                .collect(),
            band: band.map(|(name, b)| Band {
                label: format!("{name} = ±{:.3}", b(i)),
                lower: -b(i),
                upper: b(i),
            }),
            y_range: None,
        })
        .collect()
}

/// The signals the fixed figures cover: ė_q (figs. 8–9), K and ‖E‖ (`gain`); q̇_ref and e_q, the
/// kinematic stage's, are in the time series. Every other signal of a law gets a figure of its
/// own.
const COVERED_SIGNALS: [&str; 5] = ["e_q_dot", "K", "E_norm", "q_dot_ref", "e_q"];

/// What the law contributes to the figures: the bands it claims and its named signals.
pub struct LawFigures<'a> {
    /// 2λ/K_d,i, the half-width of the ė_q band of joint i (NaN: the law claims none).
    pub bound: &'a dyn Fn(usize) -> f64,
    /// The dead zone λ drawn on ‖E‖ (NaN: none).
    pub lambda: f64,
    /// The controller's named signals: each one that the fixed figures do not cover
    /// ([`COVERED_SIGNALS`]) is drawn in a figure of its own, titled from its description, in its
    /// unit and with its claimed bound.
    pub signals: &'a [frenet_control::Signal],
}

/// Writes every figure of a run (or of overlaid runs) into `dir`, with the bands and signals of
/// `law`. `zoom_from` [s] starts the zoomed e_d figure; the ė_q, q and u figures are drawn per
/// joint group of `joints` ([`crate::joint_groups`]), q against its limits, each panel in its
/// joint's units. Returns the stems written.
pub fn write_all(
    dir: &Path,
    runs: &[RunSeries<'_>],
    joints: &JointAxes,
    law: &LawFigures<'_>,
    zoom_from: f64,
    formats: FigureFormats,
) -> Result<Vec<String>, PlotError> {
    let (bound, lambda, law_signals) = (law.bound, law.lambda, law.signals);
    // Every figure is built first, then all are drawn in parallel (rayon).
    let mut jobs: Vec<(String, Job)> = Vec::new();
    let first = runs[0].rec;
    let t = col(first, "t");
    let t_end = t.last().copied().unwrap_or(0.0);
    // Where a run ended early: a marker on every time axis, named by the termination.
    let markers: Vec<Marker> = runs
        .iter()
        .filter_map(|r| {
            r.ended_early.map(|(time, name)| Marker {
                x: time,
                label: if runs.len() == 1 {
                    format!("ended early: {name} at t = {time:.3} s")
                } else {
                    format!("{} ended early: {name} at t = {time:.3} s", r.label)
                },
                // A single run's marker in vermilion, apart from its blue traces.
                color: if runs.len() == 1 { 1 } else { r.color },
            })
        })
        .collect();

    // Fig. 6: the path in 3D.
    let points = |rec: &dyn Columns, a: &str, b: &str, c: &str| -> Vec<[f64; 3]> {
        let (x, y, z) = (col(rec, a), col(rec, b), col(rec, c));
        x.iter()
            .zip(&y)
            .zip(&z)
            .map(|((x, y), z)| [*x, *y, *z])
            .collect()
    };
    let mut series: Vec<Path3dSeries> = runs
        .iter()
        .map(|r| Path3dSeries {
            label: format!("performed ({})", r.label),
            points: points(r.rec, "p_x", "p_y", "p_z"),
            style: r.style,
            color: r.color,
        })
        .collect();
    series.push(Path3dSeries {
        label: "desired".into(),
        points: points(first, "r_x", "r_y", "r_z"),
        style: LineStyle::Dotted,
        color: 6,
    });
    // The second view: the start, zoomed, where the paths separate.
    let inset = initial_deviation(first).map(|(t_w, peak)| {
        let until = |rec: &dyn Columns, p: &[[f64; 3]]| -> Vec<[f64; 3]> {
            let n = col(rec, "t").iter().take_while(|&&t| t <= t_w).count();
            p[..n.min(p.len())].to_vec()
        };
        let zoomed = runs
            .iter()
            .zip(&series)
            .map(|(r, s)| (r.rec, s))
            .chain(std::iter::once((first, &series[runs.len()])))
            .map(|(rec, s)| Path3dSeries {
                points: until(rec, &s.points),
                ..s.clone()
            })
            .collect();
        Box::new(Path3d {
            title: format!(
                "The start zoomed: t ≤ {t_w:.3} s (○), peak ‖e_d‖ {:.2} mm",
                peak * 1e3
            ),
            series: zoomed,
            inset: None,
        })
    });
    let ended = markers
        .iter()
        .map(|m| format!("; {}", m.label))
        .collect::<String>();
    jobs.push((
        "path_3d".into(),
        Job::Path(Path3d {
            title: format!("Path in the base frame, equal scales, z up (● start, ○ end){ended}"),
            series,
            inset,
        }),
    ));

    // Fig. 7: e_d, full scale and zoomed after the transient, in mm (the errors are mm-sized).
    let e_d = |title: &str, x_range| Figure {
        title: title.to_string(),
        x_label: "t [s]".into(),
        panels: (1..=3)
            .map(|c| Panel {
                title: format!("e_d{c}"),
                y_label: "[mm]".into(),
                series: runs
                    .iter()
                    .filter(|r| r.rec.get(&format!("e_d{c}")).is_some())
                    .map(|r| Series {
                        label: format!("e_d{c} ({})", r.label),
                        x: shared(r.rec, "t"),
                        y: col(r.rec, &format!("e_d{c}"))
                            .into_iter()
                            .map(|v| v * 1e3)
                            .collect(),
                        style: r.style,
                        color: r.color,
                    })
                    .collect(),
                band: None,
                y_range: None,
            })
            .collect(),
        x_range,
        markers: markers.clone(),
    };
    jobs.push((
        "e_d".into(),
        Job::Figure(e_d("Path following errors e_d [mm]", None)),
    ));
    if t_end > zoom_from {
        jobs.push((
            "e_d_zoom".into(),
            Job::Figure(e_d(
                &format!("Path following errors e_d [mm] after t = {zoom_from} s"),
                Some((zoom_from, t_end)),
            )),
        ));
    }

    // Figs. 8–9: ė_q per joint group (the Gen3: large 1–4, small 5–7) with ±2λ/K_d.
    for g in &joints.groups {
        let (name, axes, joints) = (g.name.as_str(), joints, g.range.clone());
        if joints.is_empty() {
            continue;
        }
        let e_q_dot = |title: String, x_range| Figure {
            title,
            x_label: "t [s]".into(),
            // The ±2λ/K_d band only where a law claims it.
            panels: joint_panels(
                runs,
                "e_q_dot",
                &|i| axes.unit(i, "rad/s", "m/s"),
                joints.clone(),
                bound(0).is_finite().then_some(("±2λ/K_d", bound)),
            ),
            x_range,
            markers: markers.clone(),
        };
        jobs.push((
            format!("e_q_dot_{name}"),
            Job::Figure(e_q_dot(
                format!("Velocity profile following errors ė_q, {name} joints"),
                None,
            )),
        ));
        // After the initial spike, at the scale of the band (the paper's claim).
        if t_end > zoom_from {
            jobs.push((
                format!("e_q_dot_{name}_zoom"),
                Job::Figure(e_q_dot(
                    format!(
                        "Velocity profile following errors ė_q, {name} joints, after t = {zoom_from} s"
                    ),
                    Some((zoom_from, t_end)),
                )),
            ));
        }
        // q against the joint limits (drawn as the band where the model gives them).
        let mut q_panels = joint_panels(
            runs,
            "q",
            &|i| axes.unit(i, "rad", "m"),
            joints.clone(),
            None,
        );
        for (p, i) in q_panels.iter_mut().zip(joints.clone()) {
            if let Some(Some((lo, hi))) = axes.q_limits.get(i) {
                p.band = Some(Band {
                    label: format!("limits [{lo:.3}, {hi:.3}]"),
                    lower: *lo,
                    upper: *hi,
                });
            }
        }
        jobs.push((
            format!("q_{name}"),
            Job::Figure(Figure {
                title: format!("Joint positions q and their limits, {name} joints"),
                x_label: "t [s]".into(),
                panels: q_panels,
                x_range: None,
                markers: markers.clone(),
            }),
        ));
        // Figs. 10–11: torques, of the runs that have them; none at all: no figure.
        let u_names: Vec<String> = joints.clone().map(|i| format!("u{}", i + 1)).collect();
        if runs
            .iter()
            .all(|r| u_names.iter().all(|c| r.rec.get(c).is_none()))
        {
            continue;
        }
        // Where the applied torque differs from the commanded (saturation, an actuator model): both.
        let mut u_panels = joint_panels(
            runs,
            "u",
            &|i| axes.unit(i, "N·m", "N"),
            joints.clone(),
            None,
        );
        let saturated = |r: &RunSeries<'_>, i: usize| match (
            r.rec.get(&format!("u{}", i + 1)),
            r.rec.get(&format!("u_applied{}", i + 1)),
        ) {
            (Some(u), Some(a)) => u.iter().zip(a).any(|(u, a)| u != a),
            _ => false,
        };
        let any_saturated = runs.iter().any(|r| joints.clone().any(|i| saturated(r, i)));
        let mut any_drawn = false;
        if any_saturated {
            for (p, i) in u_panels.iter_mut().zip(joints.clone()) {
                for s in p.series.iter_mut() {
                    s.label = format!("commanded {}", s.label);
                }
                for r in runs.iter().filter(|r| saturated(r, i)) {
                    let note = applied_note(
                        &col(r.rec, "t"),
                        &col(r.rec, &format!("u{}", i + 1)),
                        &col(r.rec, &format!("u_applied{}", i + 1)),
                    );
                    let who = if runs.len() == 1 {
                        String::new()
                    } else {
                        format!(" {}", r.label)
                    };
                    // Only late by whole periods: at the figure's scale the same curve, said
                    // in the title rather than drawn over the commanded one.
                    if let Applied::Delayed(_) = note {
                        p.title = format!("{}; applied{who} = {note} (not drawn)", p.title);
                        continue;
                    }
                    any_drawn = true;
                    p.series.push(Series {
                        label: format!("applied{who} ({note})"),
                        x: shared(r.rec, "t"),
                        y: shared(r.rec, &format!("u_applied{}", i + 1)),
                        style: LineStyle::Dotted,
                        color: if r.color == 4 { 5 } else { 4 },
                    });
                }
            }
        }
        jobs.push((
            format!("u_{name}"),
            Job::Figure(Figure {
                title: if any_drawn {
                    format!("Control torques u, {name} joints: commanded and applied")
                } else if any_saturated {
                    format!(
                        "Control torques u, {name} joints: commanded (the applied: panel titles)"
                    )
                } else {
                    format!("Control torques u, {name} joints")
                },
                x_label: "t [s]".into(),
                panels: u_panels,
                x_range: None,
                markers: markers.clone(),
            }),
        ));
    }

    // K(t) and ‖E‖ with λ, for the runs whose law has them (λ-tracking); left out otherwise.
    let one = |name: &str, title: &str, unit: &str| Panel {
        title: format!("{title}{}", missing_note(runs, &[name.to_string()])),
        y_label: unit.into(),
        series: runs
            .iter()
            .filter(|r| r.rec.get(name).is_some())
            .map(|r| Series {
                label: format!("{name} ({})", r.label),
                x: shared(r.rec, "t"),
                y: shared(r.rec, name),
                style: r.style,
                color: r.color,
            })
            .collect(),
        band: None,
        y_range: None,
    };
    let mut e_panel = one("E_norm", "‖E‖ and the dead zone λ", "[1]");
    if lambda.is_finite() {
        e_panel.band = Some(Band {
            label: format!("λ = {lambda}"),
            lower: lambda,
            upper: lambda,
        });
    }
    let panels: Vec<Panel> = [one("K", "K(t)", "[1]"), e_panel]
        .into_iter()
        .filter(|p| !p.series.is_empty())
        .collect();
    if !panels.is_empty() {
        jobs.push((
            "gain".into(),
            Job::Figure(Figure {
                title: "Adaptive gain K(t) and ‖E‖".into(),
                x_label: "t [s]".into(),
                panels,
                x_range: None,
                markers: markers.clone(),
            }),
        ));
    }
    // Each law's own signals (PID's ∫e_q, computed torque's q̈_ref, a user law's): per-joint
    // ones per joint group, like ė_q.
    for sig in law_signals
        .iter()
        .filter(|s| !COVERED_SIGNALS.contains(&s.name.as_str()))
    {
        let unit = format!("[{}]", sig.unit);
        let about = if sig.about.is_empty() {
            sig.name.clone()
        } else {
            format!("{} ({})", sig.about, sig.name)
        };
        let bound_of = |i: usize| sig.bound.as_ref().and_then(|b| b.get(i).copied());
        if sig.per_joint {
            let b = |i: usize| bound_of(i).unwrap_or(f64::NAN);
            for g in joints.groups.iter().filter(|g| !g.range.is_empty()) {
                let panels = joint_panels(
                    runs,
                    &sig.name,
                    &|_| unit.clone(),
                    g.range.clone(),
                    sig.bound
                        .is_some()
                        .then_some(("bound", &b as &dyn Fn(usize) -> f64)),
                );
                if panels.iter().all(|p| p.series.is_empty()) {
                    continue;
                }
                jobs.push((
                    format!("{}_{}", sig.name, g.name),
                    Job::Figure(Figure {
                        title: format!("{about}, {} joints", g.name),
                        x_label: "t [s]".into(),
                        panels,
                        x_range: None,
                        markers: markers.clone(),
                    }),
                ));
            }
        } else {
            let mut panel = one(&sig.name, &about, &unit);
            if panel.series.is_empty() {
                continue;
            }
            if let Some(b) = bound_of(0) {
                panel.band = Some(Band {
                    label: format!("bound = {b}"),
                    lower: -b,
                    upper: b,
                });
            }
            jobs.push((
                sig.name.clone(),
                Job::Figure(Figure {
                    title: about,
                    x_label: "t [s]".into(),
                    panels: vec![panel],
                    x_range: None,
                    markers: markers.clone(),
                }),
            ));
        }
    }
    // Progress along the path and the distance from singularity.
    let panels: Vec<Panel> = [
        one("s", "path parameter s", "[m]"),
        one("s_dot", "path speed ṡ", "[m/s]"),
        // L maps joint rates to path-frame velocity: m/rad for a revolute arm.
        one(
            "sigma_min",
            "σ_min(L), smallest singular value",
            match (
                joints.rotational.iter().all(|&r| r),
                joints.rotational.iter().any(|&r| r),
            ) {
                _ if joints.rotational.is_empty() => "[m/rad or 1]",
                (true, _) => "[m/rad]",
                (false, true) => "[m/rad and 1]",
                (false, false) => "[1]",
            },
        ),
    ]
    .into_iter()
    .filter(|p| !p.series.is_empty())
    .collect();
    if !panels.is_empty() {
        jobs.push((
            "progress".into(),
            Job::Figure(Figure {
                title: "Path parameter s, speed ṡ and σ_min(L)".into(),
                x_label: "t [s]".into(),
                panels,
                x_range: None,
                markers: markers.clone(),
            }),
        ));
    }
    // The tool's orientation relative to the path frame (docs/orientation.md), in degrees.
    let deg_panel = |name: &str, title: &str| {
        let mut p = one(name, title, "[°]");
        for s in &mut p.series {
            s.y = s.y.iter().map(|v| v.to_degrees()).collect();
        }
        p
    };
    let panels: Vec<Panel> = [
        deg_panel(
            "orient_drift",
            "∠(R_rel(0)ᵀR_rel), R_rel = SᵀR: the tool's turn relative to the SF frame",
        ),
        deg_panel("e_o1", "e_o1 (about T), e_o = log(R_rel R_0ᵀ)"),
        deg_panel("e_o2", "e_o2 (about N)"),
        deg_panel("e_o3", "e_o3 (about B)"),
        deg_panel(
            "axis_angle",
            "∠(R_rel t, b): the tool axis against its goal",
        ),
    ]
    .into_iter()
    .filter(|p| !p.series.is_empty())
    .collect();
    if !panels.is_empty() {
        jobs.push((
            "orientation".into(),
            Job::Figure(Figure {
                title: "Tool orientation relative to the Serret–Frenet frame [°]".into(),
                x_label: "t [s]".into(),
                panels,
                x_range: None,
                markers: markers.clone(),
            }),
        ));
    }
    use rayon::prelude::*;
    jobs.par_iter()
        .map(|(stem, job)| match job {
            Job::Figure(f) => f.write(dir, stem, formats),
            Job::Path(p) => p.write(dir, stem, formats),
        })
        .collect::<Result<Vec<()>, PlotError>>()?;
    Ok(jobs.into_iter().map(|(stem, _)| stem).collect())
}

/// The initial deviation of a run: the time its ‖e_d‖ has first fallen to a quarter of its
/// peak after it, and the peak [m]; None when that is not within the first half of the run
/// (no initial transient to zoom on) or the run has no e_d.
fn initial_deviation(rec: &dyn Columns) -> Option<(f64, f64)> {
    let t = rec.get("t")?;
    let e = rec.get("e_d_norm")?;
    let (k_peak, peak) = e
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    let k_w = (k_peak..e.len()).find(|&k| e[k] <= 0.25 * peak)?;
    let (t0, t1) = (*t.first()?, *t.last()?);
    (*peak > 0.0 && k_w > 0 && t[k_w] - t0 <= 0.5 * (t1 - t0)).then_some((t[k_w], *peak))
}

/// How the applied torque `a` came from the commanded `u`, read from the samples (the figure
/// writer does not know the actuator model): delayed by a whole number of samples (sampled
/// control with `delay_periods`, recorded every period: a[k] = u[k − d] exactly), limited
/// where it is smaller in magnitude with the same sign, or, when neither explains every
/// sample, "after the actuator model".
pub fn applied_note(t: &[f64], u: &[f64], a: &[f64]) -> Applied {
    let n = u.len().min(a.len()).min(t.len());
    // Equal, or limited: same sign, smaller magnitude.
    let explains = |k: usize, d: usize| {
        let (u, a) = (u[k - d], a[k]);
        a == u || (a.abs() < u.abs() && a * u >= 0.0)
    };
    let exact = |d: usize| (d..n).filter(|&k| a[k] == u[k - d]).count();
    let Some(d) = (0..=10.min(n.saturating_sub(2))).max_by_key(|&d| (exact(d), usize::MAX - d))
    else {
        return Applied::Other;
    };
    let all_exact = exact(d) == n - d;
    let all_explained = (d..n).all(|k| explains(k, d));
    let delay_ms = (t[d] - t[0]) * 1e3;
    match (d, all_exact, all_explained) {
        (0, _, true) => Applied::Limited,
        (_, true, _) => Applied::Delayed(delay_ms),
        (_, false, true) => Applied::DelayedLimited(delay_ms),
        _ => Applied::Other,
    }
}

/// What the applied torque is, as [`applied_note`] reads it (delays in ms).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Applied {
    Limited,
    Delayed(f64),
    DelayedLimited(f64),
    Other,
}

impl std::fmt::Display for Applied {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Applied::Limited => write!(f, "limited"),
            Applied::Delayed(d) => write!(f, "commanded delayed {}", ms(*d)),
            Applied::DelayedLimited(d) => write!(f, "commanded delayed {}, limited", ms(*d)),
            Applied::Other => write!(f, "after the actuator model"),
        }
    }
}

/// A duration in ms, 3 significant digits without trailing zeros.
fn ms(v: f64) -> String {
    let s = crate::numfmt::significant(v, 3);
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    format!("{s} ms")
}

/// One figure to draw.
enum Job {
    Figure(Figure),
    Path(Path3d),
}

/// The formats named by a `--figures` flag (`svg`, `png`, comma-separated), refused by name.
pub fn formats_of_flag(names: &[String]) -> anyhow::Result<FigureFormats> {
    for n in names {
        if n != "svg" && n != "png" {
            anyhow::bail!(
                "--figures: expected svg and/or png (comma-separated), found \"{}\"",
                n.escape_debug()
            );
        }
    }
    FigureFormats::from_names(names.iter().map(String::as_str))
        .ok_or_else(|| anyhow::anyhow!("--figures: expected svg and/or png (comma-separated)"))
}

#[cfg(test)]
mod tests {
    use super::{Applied, applied_note, initial_deviation};

    fn table(t: &[f64], e: &[f64]) -> crate::table::Table {
        let rows: String = t.iter().zip(e).map(|(t, e)| format!("{t},{e}\n")).collect();
        crate::table::Table::parse_csv(format!("t,e_d_norm\n{rows}").as_bytes(), "test").unwrap()
    }

    #[test]
    fn the_initial_deviation_lasts_until_a_quarter_of_its_peak() {
        // ‖e_d‖ rising to 16 mm at 0.07 s, then decaying as exp(-(t - 0.07)/0.05).
        let t: Vec<f64> = (0..=3000).map(|k| k as f64 * 1e-3).collect();
        let e: Vec<f64> = t
            .iter()
            .map(|&t| {
                0.016
                    * if t < 0.07 {
                        t / 0.07
                    } else {
                        (-(t - 0.07) / 0.05).exp()
                    }
            })
            .collect();
        let (t_w, peak) = initial_deviation(&table(&t, &e)).unwrap();
        // exp(-x/0.05) = 1/4 at x = 0.05 ln 4 = 0.0693 s.
        assert!((t_w - (0.07 + 0.05 * 4f64.ln())).abs() <= 1e-3, "{t_w}");
        assert_eq!(peak, 0.016);
        // A deviation that never decays within the first half of the run: no zoom.
        let late: Vec<f64> = t.iter().map(|&t| 1e-3 * (1.0 + t)).collect();
        assert_eq!(initial_deviation(&table(&t, &late)), None);
    }

    #[test]
    fn the_applied_torque_is_named_by_what_the_samples_show() {
        let t: Vec<f64> = (0..50).map(|k| k as f64 * 1e-3).collect();
        let u: Vec<f64> = t.iter().map(|t| 20.0 * (40.0 * t).sin() + 3.0).collect();
        // One period late, zero before the first command arrives (frenet-sim's DelayLine).
        let delayed: Vec<f64> = (0..50)
            .map(|k| if k == 0 { 0.0 } else { u[k - 1] })
            .collect();
        assert_eq!(
            applied_note(&t, &u, &delayed).to_string(),
            "commanded delayed 1 ms"
        );
        let limited: Vec<f64> = u.iter().map(|u| u.clamp(-9.0, 9.0)).collect();
        assert_eq!(applied_note(&t, &u, &limited).to_string(), "limited");
        let both: Vec<f64> = delayed.iter().map(|u| u.clamp(-9.0, 9.0)).collect();
        assert_eq!(
            applied_note(&t, &u, &both).to_string(),
            "commanded delayed 1 ms, limited"
        );
        // Neither delayed nor limited (an amplified torque): said so, not guessed.
        let other: Vec<f64> = u.iter().map(|u| 1.1 * u).collect();
        assert_eq!(applied_note(&t, &u, &other), Applied::Other);
    }
}
