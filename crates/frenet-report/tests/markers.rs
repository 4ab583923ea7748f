//! A marker (where a run ended early) is a vertical line in every panel, inside the frame even
//! when it is at the last sample, and nothing is drawn in its colour without it.

use frenet_report::figure::PALETTE;
use frenet_report::{Figure, LineStyle, Marker, Panel, Series};

fn figure(markers: Vec<Marker>) -> Figure {
    let x: Vec<f64> = (0..=200).map(|i| i as f64 * 1e-3).collect();
    let panel = |k: usize| Panel {
        title: format!("panel {k}"),
        y_label: "[1]".into(),
        series: vec![Series {
            label: "y".into(),
            y: x.iter().map(|t| (k as f64 + 1.0) * t.sin()).collect(),
            x: x.clone().into(),
            style: LineStyle::Solid,
            color: 0,
        }],
        band: None,
        y_range: None,
    };
    Figure {
        title: "markers".into(),
        x_label: "t [s]".into(),
        panels: vec![panel(0), panel(1), panel(2)],
        x_range: None,
        markers,
    }
}

/// Per panel, the pixel columns holding at least `min_rows` pixels of the marker's colour
/// (a dashed line over the panel's height, not its label's glyphs).
fn marker_columns(fig: &Figure) -> Vec<Vec<i32>> {
    let (rgb, areas) = fig.render_rgb().unwrap();
    let (w, _) = fig.size();
    let c = PALETTE[1];
    areas
        .iter()
        .map(|(xr, yr)| {
            xr.clone()
                .filter(|&x| {
                    let rows = yr
                        .clone()
                        .filter(|&y| {
                            let k = 3 * (y as usize * w as usize + x as usize);
                            (rgb[k], rgb[k + 1], rgb[k + 2]) == (c.0, c.1, c.2)
                        })
                        .count();
                    rows as f64 > 0.4 * yr.len() as f64
                })
                .collect()
        })
        .collect()
}

#[test]
fn a_marker_at_the_last_sample_is_a_line_inside_every_panel() {
    let marked = figure(vec![Marker {
        x: 0.2,
        label: "ended early: diverged at t = 0.200 s".into(),
        color: 1,
    }]);
    let (_, areas) = marked.render_rgb().unwrap();
    for (cols, (xr, _)) in marker_columns(&marked).iter().zip(&areas) {
        assert!(!cols.is_empty(), "no marker line in a panel");
        // 2 % of the width inside the right edge of the frame (about 17 px), not on it.
        let right = xr.end - 1;
        assert!(
            cols.iter().all(|&x| x < right - 8 && x > right - 30),
            "{cols:?} vs {right}"
        );
    }
    let plain = figure(Vec::new());
    assert!(marker_columns(&plain).iter().all(|c| c.is_empty()));
}
