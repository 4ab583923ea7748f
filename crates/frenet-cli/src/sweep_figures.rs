//! The figures of a sweep (docs/sweep.md), from its table and plan: each metric against a
//! 1-D grid axis, a heatmap of its mean over a 2-D grid, a scatter against each random axis, a
//! histogram when runs repeat (seeds, draws), and a scatter of two metrics with the
//! non-dominated runs marked.

use std::path::{Path, PathBuf};

use frenet_report::{FigureFormats, Heatmap, Histogram, Scatter, ScatterGroup};
use frenet_sweep::Plan;
use frenet_sweep::plan::AxisKind;
use frenet_sweep::row::Cell;
use frenet_sweep::table::Table;

/// The metrics drawn when none are asked for: accuracy after the transient and effort.
pub const DEFAULT_METRICS: [&str; 2] = ["e_d_max_after_1s_m", "u_squared_integral"];

/// A metric's axis label: its column and unit.
fn metric_label(m: &str) -> String {
    match m {
        "u_squared_integral" => "∫‖u‖² dt [N²·m²·s]".into(),
        _ if m.ends_with("_m") => format!("{m} [m]"),
        _ if m.ends_with("_s") => format!("{m} [s]"),
        _ => m.to_string(),
    }
}

fn num(c: &Cell) -> Option<f64> {
    match c {
        Cell::Num(x) if x.is_finite() => Some(*x),
        _ => None,
    }
}

/// A column's values by row, if the table has it.
fn column<'t>(t: &'t Table, name: &str) -> Option<&'t [Cell]> {
    t.columns
        .iter()
        .position(|c| c == name)
        .map(|k| t.cells[k].as_slice())
}

/// Whether to draw values on a log axis: all positive and spanning more than 1.5 decades.
fn wants_log(values: impl Iterator<Item = f64>) -> bool {
    let (mut lo, mut hi) = (f64::INFINITY, 0f64);
    for v in values {
        if v <= 0.0 {
            return false;
        }
        lo = lo.min(v);
        hi = hi.max(v);
    }
    lo.is_finite() && hi / lo > 30.0
}

/// The text of a parameter cell, for category labels.
fn label_of(c: &Cell) -> String {
    match c {
        Cell::Num(x) => frenet_report::sweep_plots::significant(*x),
        Cell::Text(t) => t.clone(),
        Cell::Null => "–".into(),
    }
}

/// The indices of the points not dominated when both coordinates are minimized.
pub fn non_dominated(points: &[(f64, f64)]) -> Vec<usize> {
    (0..points.len())
        .filter(|&i| {
            let (a, b) = points[i];
            !points
                .iter()
                .enumerate()
                .any(|(j, &(c, d))| j != i && c <= a && d <= b && (c < a || d < b))
        })
        .collect()
}

/// Writes the figures of `table` (the sweep of `plan`) into `dir`; returns the files written
/// (PNG; an SVG beside each).
pub fn write(
    plan: &Plan,
    table: &Table,
    metrics: &[String],
    dir: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut written = Vec::new();
    let completed: Vec<bool> = match column(table, "termination") {
        Some(c) => c
            .iter()
            .map(|x| matches!(x, Cell::Text(t) if t == "completed"))
            .collect(),
        None => vec![true; table.runs.len()],
    };
    let grid: Vec<&frenet_sweep::plan::Axis> = plan
        .axes
        .iter()
        .filter(|a| matches!(a.kind, AxisKind::Grid(_)) && !a.seeds)
        .collect();
    let random: Vec<&frenet_sweep::plan::Axis> = plan
        .axes
        .iter()
        .filter(|a| matches!(a.kind, AxisKind::Random(_)))
        .collect();
    let repeats = plan.runs() / grid_points(plan, &grid).max(1);
    let mut save = |stem: String,
                    w: &dyn Fn(&Path, &str) -> Result<(), frenet_report::PlotError>|
     -> anyhow::Result<()> {
        w(dir, &stem)?;
        written.push(dir.join(format!("{stem}.png")));
        Ok(())
    };
    for m in metrics {
        let Some(values) = column(table, m) else {
            continue;
        };
        let y: Vec<Option<f64>> = values.iter().map(num).collect();
        let log_y = wants_log(y.iter().flatten().copied());
        // Against each grid axis alone when it is the only one.
        if grid.len() == 1 {
            let a = grid[0];
            if let Some(xs) = column(table, &a.field) {
                let fig = scatter_by_termination(
                    format!("{m} against {}", a.field),
                    &a.field,
                    m,
                    xs,
                    &y,
                    &completed,
                    repeats == 1,
                    a.log,
                    log_y,
                );
                save(format!("{m}-vs-{}", a.field), &|d, s| {
                    fig.write(d, s, FigureFormats::BOTH)
                })?;
            }
        }
        if grid.len() == 2 {
            let (ay, ax) = (grid[0], grid[1]);
            if let (Some(cx), Some(cy)) = (column(table, &ax.field), column(table, &ay.field)) {
                let fig = heatmap(m, ax, ay, cx, cy, &y, log_y);
                save(format!("{m}-heatmap"), &|d, s| {
                    fig.write(d, s, FigureFormats::BOTH)
                })?;
            }
        }
        for a in &random {
            if let Some(xs) = column(table, &a.field) {
                let fig = scatter_by_termination(
                    format!("{m} against {}", a.field),
                    &a.field,
                    m,
                    xs,
                    &y,
                    &completed,
                    false,
                    a.log,
                    log_y,
                );
                save(format!("{m}-vs-{}", a.field), &|d, s| {
                    fig.write(d, s, FigureFormats::BOTH)
                })?;
            }
        }
        if repeats > 1 {
            let fig = Histogram {
                title: format!("{m} over {} runs", y.iter().flatten().count()),
                x_label: metric_label(m),
                values: y.iter().flatten().copied().collect(),
                bins: 20,
            };
            save(format!("{m}-histogram"), &|d, s| {
                fig.write(d, s, FigureFormats::BOTH)
            })?;
        }
    }
    // Two metrics against each other, the non-dominated runs marked.
    if metrics.len() >= 2
        && let (Some(a), Some(b)) = (column(table, &metrics[0]), column(table, &metrics[1]))
    {
        let points: Vec<(usize, (f64, f64))> = a
            .iter()
            .zip(b)
            .enumerate()
            .filter_map(|(k, (x, y))| Some((k, (num(x)?, num(y)?))))
            .collect();
        let only: Vec<(f64, f64)> = points.iter().map(|p| p.1).collect();
        let front: Vec<(f64, f64)> = non_dominated(&only).into_iter().map(|i| only[i]).collect();
        let group = |done: bool| ScatterGroup {
            label: if done { "completed" } else { "ended early" }.into(),
            points: points
                .iter()
                .filter(|(k, _)| completed[*k] == done)
                .map(|p| p.1)
                .collect(),
            joined: false,
        };
        let groups: Vec<ScatterGroup> = [group(true), group(false)]
            .into_iter()
            .filter(|g| !g.points.is_empty())
            .collect();
        let fig = Scatter {
            title: format!(
                "{} against {} ({} runs)",
                metrics[1],
                metrics[0],
                only.len()
            ),
            x_label: metric_label(&metrics[0]),
            y_label: metric_label(&metrics[1]),
            log_x: wants_log(only.iter().map(|p| p.0)),
            log_y: wants_log(only.iter().map(|p| p.1)),
            groups,
            marked_label: format!("non-dominated ({})", front.len()),
            marked: front,
        };
        save("pareto".into(), &|d, s| {
            fig.write(d, s, FigureFormats::BOTH)
        })?;
    }
    Ok(written)
}

fn grid_points(plan: &Plan, grid: &[&frenet_sweep::plan::Axis]) -> u64 {
    let lens = grid.iter().map(|a| match &a.kind {
        AxisKind::Grid(v) => v.len() as u64,
        AxisKind::Random(_) => 1,
    });
    match plan.combine {
        frenet_sweep::plan::Combine::Product => lens.product(),
        frenet_sweep::plan::Combine::Zip => lens.max().unwrap_or(1),
    }
}

#[allow(clippy::too_many_arguments)]
fn scatter_by_termination(
    title: String,
    field: &str,
    metric: &str,
    xs: &[Cell],
    y: &[Option<f64>],
    completed: &[bool],
    joined: bool,
    log_x: bool,
    log_y: bool,
) -> Scatter {
    let group = |done: bool| ScatterGroup {
        label: if done { "completed" } else { "ended early" }.into(),
        points: xs
            .iter()
            .zip(y)
            .zip(completed)
            .filter(|(_, c)| **c == done)
            .filter_map(|((x, y), _)| Some((num(x)?, (*y)?)))
            .collect(),
        joined: joined && done,
    };
    Scatter {
        title,
        x_label: field.to_string(),
        y_label: metric_label(metric),
        log_x,
        log_y,
        groups: [group(true), group(false)]
            .into_iter()
            .filter(|g| !g.points.is_empty())
            .collect(),
        marked: Vec::new(),
        marked_label: String::new(),
    }
}

/// The mean of the metric in each cell of the (ay × ax) grid.
fn heatmap(
    metric: &str,
    ax: &frenet_sweep::plan::Axis,
    ay: &frenet_sweep::plan::Axis,
    cx: &[Cell],
    cy: &[Cell],
    y: &[Option<f64>],
    log: bool,
) -> Heatmap {
    // The grid values themselves (cells are matched exactly; labels are only for reading).
    let values = |a: &frenet_sweep::plan::Axis| -> Vec<Cell> {
        match &a.kind {
            AxisKind::Grid(v) => v.iter().map(frenet_sweep::row::param_cell).collect(),
            AxisKind::Random(_) => Vec::new(),
        }
    };
    let (vx, vy) = (values(ax), values(ay));
    let mut sum = vec![vec![(0.0, 0u32); vx.len()]; vy.len()];
    for ((x, yy), v) in cx.iter().zip(cy).zip(y) {
        let (Some(ix), Some(iy), Some(v)) = (
            vx.iter().position(|c| c == x),
            vy.iter().position(|c| c == yy),
            v,
        ) else {
            continue;
        };
        sum[iy][ix].0 += v;
        sum[iy][ix].1 += 1;
    }
    let (xt, yt): (Vec<String>, Vec<String>) = (
        vx.iter().map(label_of).collect(),
        vy.iter().map(label_of).collect(),
    );
    let z = sum
        .iter()
        .map(|row| {
            row.iter()
                .map(|&(s, n)| (n > 0).then(|| s / n as f64))
                .collect()
        })
        .collect();
    Heatmap {
        title: format!("{} (mean per cell)", metric_label(metric)),
        x_label: ax.field.clone(),
        y_label: ay.field.clone(),
        z_label: metric_label(metric),
        x_ticks: xt,
        y_ticks: yt,
        z,
        log_z: log,
    }
}

#[cfg(test)]
mod tests {
    use super::non_dominated;

    #[test]
    fn the_non_dominated_points_are_those_no_other_beats_in_both() {
        let p = [
            (1.0, 5.0),
            (2.0, 2.0),
            (3.0, 3.0),
            (5.0, 1.0),
            (2.0, 2.0),
            (4.0, 0.5),
        ];
        // (3, 3) is beaten by (2, 2), (5, 1) by (4, 0.5); the two (2, 2) tie and both stay.
        assert_eq!(non_dominated(&p), vec![0, 1, 4, 5]);
    }
}
