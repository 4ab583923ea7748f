//! The page's data: the runs decimated to display frames, the model's joint placements, the
//! path, as one JSON value (its fields in docs/view.md).

use frenet_robot::{Mat3, Model, Vec3};
use serde_json::{Value, json};

use crate::{ViewError, ViewRun};

/// How the runs are decimated for display.
#[derive(Clone, Copy, Debug)]
pub struct ViewOptions {
    /// Time between display frames [s] (the first recorded row at or after each multiple).
    pub frame_step: f64,
    /// At most this many frames per run: a longer run gets a proportionally larger step.
    pub max_frames: usize,
}

impl Default for ViewOptions {
    /// 50 frames per simulated second, at most 3000 (the paper's 30 s run: 1501 frames).
    fn default() -> Self {
        ViewOptions {
            frame_step: 0.02,
            max_frames: 3000,
        }
    }
}

/// The recorded rows shown as frames, and the step that chose them.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameRows {
    pub rows: Vec<usize>,
    pub step: f64,
}

/// The rows of `t` (increasing) shown as frames: the first row at or after t₀ + k·step for
/// k = 0, 1, …, and always the last row, with step = max(`frame_step`, span/(max_frames − 2)).
pub fn frame_rows(t: &[f64], opts: &ViewOptions) -> FrameRows {
    if t.is_empty() {
        return FrameRows {
            rows: Vec::new(),
            step: opts.frame_step,
        };
    }
    let span = t[t.len() - 1] - t[0];
    let step = opts
        .frame_step
        .max(span / (opts.max_frames.max(3) - 2) as f64);
    let mut rows = Vec::new();
    let mut k = 0u64;
    for (i, &ti) in t.iter().enumerate() {
        // A relative tolerance: rows written every 1 ms land on k·step up to rounding.
        if ti >= t[0] + k as f64 * step - 1e-9 * step {
            rows.push(i);
            while t[0] + k as f64 * step - 1e-9 * step <= ti {
                k += 1;
            }
        }
    }
    if rows.last() != Some(&(t.len() - 1)) {
        rows.push(t.len() - 1);
    }
    FrameRows { rows, step }
}

/// Rounded to a multiple of `unit` (the JSON then prints few digits).
fn round_to(x: f64, unit: f64) -> f64 {
    let r = (x / unit).round() * unit;
    // Shortest decimal of the rounded value, so that 0.1 + rounding noise prints as 0.1.
    format!("{r:.prec$}", prec = decimals(unit))
        .parse()
        .unwrap_or(r)
}

fn decimals(unit: f64) -> usize {
    (-unit.log10()).ceil().max(0.0) as usize
}

/// Rounded to `digits` significant digits.
fn round_sig(x: f64, digits: usize) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return if x.is_finite() { 0.0 } else { f64::NAN };
    }
    format!("{x:.prec$e}", prec = digits - 1)
        .parse()
        .unwrap_or(x)
}

/// Joint angles to 1e-9 rad: a tip error below 1e-8 m on a 1 m arm (the page's FK is checked
/// against the CSV's p to 1e-6 m).
pub(crate) const Q_UNIT: f64 = 1e-9;
/// Positions to 1e-8 m.
pub(crate) const P_UNIT: f64 = 1e-8;
/// Signals to 6 significant digits (the plots).
const SIGNAL_DIGITS: usize = 6;
/// Points of the whole desired curve r(s).
const PATH_SAMPLES: usize = 600;

/// The colours of `frenet compare` (frenet-report's palette, Okabe–Ito).
const COLORS: [&str; 8] = [
    "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#000000", "#f0e442",
];

fn mat(r: &Mat3) -> Value {
    // Row-major, as the page reads it.
    json!([
        r[(0, 0)],
        r[(0, 1)],
        r[(0, 2)],
        r[(1, 0)],
        r[(1, 1)],
        r[(1, 2)],
        r[(2, 0)],
        r[(2, 1)],
        r[(2, 2)]
    ])
}

fn vec3(v: &Vec3) -> Value {
    json!([v.x, v.y, v.z])
}

/// The model as the page composes it: the bodies' fixed placements and every named frame.
fn model_json(model: &Model, urdf: Option<&str>, run: &str) -> Result<Value, ViewError> {
    let n = model.nq();
    let bodies: Vec<Value> = (0..n)
        .map(|i| {
            let (rot, trans, prismatic) = model.body_placement(i);
            json!({ "rot": mat(&rot), "trans": vec3(&trans), "prismatic": prismatic })
        })
        .collect();
    let frames: Vec<Value> = model
        .frames()
        .iter()
        .map(|f| {
            json!({
                "name": f.name,
                "body": f.body.map_or(-1, |b| b as i64),
                "rot": mat(&f.rot),
                "trans": vec3(&f.trans),
            })
        })
        .collect();
    // The skeleton drawn as capsules: the base link, the child link of every joint, the tip.
    let mut chain = Vec::with_capacity(n + 2);
    if let Some(b) = model.frame_id(model.base_link()) {
        chain.push(b.0);
    }
    for j in model.joints() {
        if let Some(f) = model.frame_id(&j.child_link) {
            chain.push(f.0);
        }
    }
    chain.push(model.tip().0);
    chain.dedup();
    // Capsule radius from the arm's length at q = 0 (Gen3: 1.3 m of chain, 3.9 cm).
    let mut data = model.new_data();
    frenet_robot::forward_kinematics(model, &mut data, &vec![0.0; n]);
    let points: Vec<Vec3> = chain
        .iter()
        .map(|&f| frenet_robot::frame_position(model, &data, frenet_robot::FrameId(f)))
        .collect();
    let length: f64 = points.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let radius = (0.03 * length).clamp(0.004, 0.08);
    let visuals = match urdf {
        Some(text) => crate::visuals::visuals(model, text).map_err(|message| ViewError::Input {
            run: run.to_string(),
            message,
        })?,
        None => Vec::new(),
    };
    Ok(json!({
        "name": model.name(),
        "bodies": bodies,
        "frames": frames,
        "chain": chain,
        "tip": model.tip().0,
        "radius": round_to(radius, 1e-4),
        "visuals": visuals,
    }))
}

/// The page's data for `runs`: per run its label and colour, the model, the frames' t, q, p, r,
/// (T, N, B) at s, every other column as a signal, the bands; the whole desired curve.
pub fn view_data(runs: &[ViewRun], opts: &ViewOptions) -> Result<Value, ViewError> {
    let mut out = Vec::with_capacity(runs.len());
    for (k, run) in runs.iter().enumerate() {
        let bad = |message: String| ViewError::Input {
            run: run.label.clone(),
            message,
        };
        let col = |name: &str| -> Option<&[f64]> {
            run.names
                .iter()
                .position(|c| c == name)
                .map(|j| &*run.cols[j])
        };
        let need = |name: &str, what: &str| {
            col(name).ok_or_else(|| bad(format!("no column '{name}' ({what})")))
        };
        let t = need("t", "time [s]")?;
        if t.len() < 2 {
            return Err(bad(format!("expected at least 2 rows, found {}", t.len())));
        }
        if let Some(i) = t
            .windows(2)
            .position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return Err(bad(format!(
                "column 't': time must increase strictly, row {} has t = {} after {}",
                i + 1,
                t[i + 1],
                t[i]
            )));
        }
        let n = run.model.nq();
        let q: Vec<&[f64]> = (1..=n)
            .map(|i| need(&format!("q{i}"), "joint position [rad]"))
            .collect::<Result<_, _>>()?;
        if col(&format!("q{}", n + 1)).is_some() {
            return Err(bad(format!(
                "the columns have more joints than the model {} ({n})",
                run.model.name()
            )));
        }
        let p: Vec<&[f64]> = ["p_x", "p_y", "p_z"]
            .iter()
            .map(|c| need(c, "guidance point [m]"))
            .collect::<Result<_, _>>()?;
        let r: Option<Vec<&[f64]>> = ["r_x", "r_y", "r_z"].iter().map(|c| col(c)).collect();
        let fr = frame_rows(t, opts);
        let rows = &fr.rows;
        let pick = |c: &[f64], unit: f64| -> Vec<f64> {
            rows.iter().map(|&i| round_to(c[i], unit)).collect()
        };
        let interleave = |cs: &[&[f64]], unit: f64| -> Vec<f64> {
            rows.iter()
                .flat_map(|&i| cs.iter().map(move |c| round_to(c[i], unit)))
                .collect()
        };
        let kinematic = |name: &str| {
            name == "t"
                || ["p_x", "p_y", "p_z", "r_x", "r_y", "r_z"].contains(&name)
                || name
                    .strip_prefix('q')
                    .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
        };
        let signals: Vec<Value> = run
            .names
            .iter()
            .zip(run.cols)
            .filter(|(name, _)| !kinematic(name))
            .map(|(name, c)| {
                let v: Vec<f64> = rows
                    .iter()
                    .map(|&i| round_sig(c[i], SIGNAL_DIGITS))
                    .collect();
                json!({ "name": name, "values": v })
            })
            .collect();
        // (T, N, B) at the recorded s, and the whole curve.
        let (sf, curve) = match (run.path, col("s")) {
            (Some(path), Some(s)) => {
                let sf: Vec<f64> = rows
                    .iter()
                    .flat_map(|&i| {
                        let f = path.frame(s[i]);
                        [f.t, f.n, f.b]
                            .into_iter()
                            .flat_map(|v| [v.x, v.y, v.z])
                            .map(|x| round_to(x, 1e-6))
                            .collect::<Vec<_>>()
                    })
                    .collect();
                let d = path.domain();
                let s_max = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let s_min = s.iter().copied().fold(f64::INFINITY, f64::min);
                let a = d.s_start.min(s_min);
                let b = if d.s_end.is_finite() { d.s_end } else { s_max };
                let curve: Vec<f64> = (0..PATH_SAMPLES)
                    .flat_map(|j| {
                        let sj = a + (b - a) * j as f64 / (PATH_SAMPLES - 1) as f64;
                        let f = path.frame(sj.clamp(d.s_start, d.s_end));
                        [f.r.x, f.r.y, f.r.z].map(|x| round_to(x, 1e-6))
                    })
                    .collect();
                (Some(sf), Some(curve))
            }
            _ => (None, None),
        };
        let bands: Vec<Value> = run
            .bands
            .iter()
            .map(|(c, b)| json!({ "column": c, "bound": b }))
            .collect();
        out.push(json!({
            "label": run.label,
            "color": COLORS[k % COLORS.len()],
            "n": n,
            "model": model_json(run.model, run.urdf.as_deref(), &run.label)?,
            "rows": rows,
            "t": pick(t, 1e-9),
            "q": interleave(&q, Q_UNIT),
            "p": interleave(&p, P_UNIT),
            "r": r.map(|r| interleave(&r, P_UNIT)),
            "sf": sf,
            "curve": curve,
            "signals": signals,
            "bands": bands,
            "frame_step": fr.step,
        }));
    }
    Ok(json!({ "format": "frenet-view 1", "runs": out }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_every_step_and_the_last_row() {
        let t: Vec<f64> = (0..=1000).map(|i| i as f64 * 1e-3).collect();
        let fr = frame_rows(&t, &ViewOptions::default());
        assert_eq!(fr.rows.len(), 51);
        assert!(fr.rows.iter().enumerate().all(|(k, &i)| i == 20 * k));
        // A cap on the number of frames widens the step; the last row is always kept.
        let fr = frame_rows(
            &t[..=999],
            &ViewOptions {
                frame_step: 0.001,
                max_frames: 12,
            },
        );
        assert!(fr.rows.len() <= 12, "{}", fr.rows.len());
        assert_eq!(*fr.rows.last().unwrap(), 999);
    }

    #[test]
    fn rounding() {
        assert_eq!(round_to(0.123456789012, 1e-9), 0.123456789);
        assert_eq!(round_to(-2.5e-9, 1e-9), -3e-9);
        assert_eq!(round_sig(0.000123456789, 6), 0.000123457);
        assert_eq!(round_sig(0.0, 6), 0.0);
    }
}
