//! No trace pixel outside its plot area: a dense noisy series (more samples than pixel columns,
//! as a 30 s run at 1 kHz is) rendered as the PNG is, and every pixel of its colour checked.
//! Before the per-column envelope, plotters' thick polylines through such data drew miter
//! spikes over the titles and tick labels.

use frenet_report::figure::PALETTE;
use frenet_report::{Figure, LineStyle, Panel, Series};

fn noisy(n: usize, amplitude: f64) -> (Vec<f64>, Vec<f64>) {
    // A deterministic zig-zag: every sample jumps to the other side.
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
    let y = (0..n)
        .map(|i| {
            let r =
                ((i as u64).wrapping_mul(6364136223846793005) >> 40) as f64 / (1u64 << 24) as f64;
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            amplitude * sign * (0.2 + 0.8 * r) + 1e-4 * (i as f64 * 1e-3).sin()
        })
        .collect();
    (t, y)
}

fn figure(style: LineStyle, y_range: Option<(f64, f64)>) -> Figure {
    let (x, y) = noisy(30_001, 1.9e-4);
    Figure {
        title: "clipping".into(),
        x_label: "t [s]".into(),
        panels: vec![Panel {
            title: "e_d1".into(),
            y_label: "[m]".into(),
            series: vec![Series {
                label: "e_d1".into(),
                x: x.into(),
                y: y.into(),
                style,
                color: 0,
            }],
            band: None,
            y_range,
        }],
        x_range: Some((1.0, 30.0)),
        markers: Vec::new(),
    }
}

fn pixels_outside(fig: &Figure) -> (usize, usize) {
    let (rgb, areas) = fig.render_rgb().unwrap();
    let (w, _) = fig.size();
    let c = PALETTE[0];
    let (mut inside, mut outside) = (0, 0);
    for (k, px) in rgb.chunks_exact(3).enumerate() {
        if (px[0], px[1], px[2]) != (c.0, c.1, c.2) {
            continue;
        }
        let (x, y) = ((k as u32 % w) as i32, (k as u32 / w) as i32);
        if areas
            .iter()
            .any(|(xr, yr)| xr.contains(&x) && yr.contains(&y))
        {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    (inside, outside)
}

#[test]
fn dense_noisy_traces_stay_inside_their_plot() {
    for style in [LineStyle::Solid, LineStyle::Dashed] {
        let (inside, outside) = pixels_outside(&figure(style, None));
        assert!(
            inside > 10_000,
            "{style:?}: the trace must be drawn ({inside} px)"
        );
        assert_eq!(
            outside, 0,
            "{style:?}: {outside} trace pixels outside the plot area"
        );
    }
}

#[test]
fn a_fixed_range_smaller_than_the_data_clips_it() {
    let (inside, outside) = pixels_outside(&figure(LineStyle::Solid, Some((-1e-4, 1e-4))));
    assert!(inside > 10_000);
    assert_eq!(outside, 0, "{outside} trace pixels outside the plot area");
}
