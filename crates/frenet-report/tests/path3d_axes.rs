//! Each axis name of the 3D path sits beside that axis' tick labels. Before, the names were at
//! corners of the box shared by two axes, and on a box not symmetric in x and y "x [m]" stood
//! beside the y ticks.

use frenet_report::{LineStyle, Path3d, Path3dSeries};

/// The SVG's text elements: (x, y, text).
fn texts(svg: &str) -> Vec<(f64, f64, String)> {
    let attr = |tag: &str, name: &str| -> Option<f64> {
        let i = tag.find(&format!(" {name}=\""))? + name.len() + 3;
        tag[i..].split('"').next()?.parse().ok()
    };
    svg.split("<text")
        .skip(1)
        .filter_map(|chunk| {
            let (tag, rest) = chunk.split_once('>')?;
            let body = rest.split("</text>").next()?.trim().to_string();
            Some((attr(tag, "x")?, attr(tag, "y")?, body))
        })
        .collect()
}

#[test]
fn every_axis_name_is_beside_its_own_ticks() {
    // A box whose three axes have ticks in disjoint ranges: x ≈ 10, y ≈ −5, z ≈ 100.
    let points: Vec<[f64; 3]> = (0..=100)
        .map(|k| {
            let s = k as f64 / 100.0;
            [10.0 + s, -5.0 + 0.6 * s * s, 100.0 + 0.3 * s]
        })
        .collect();
    let fig = Path3d {
        title: "axes".into(),
        series: vec![Path3dSeries {
            label: "p".into(),
            points,
            style: LineStyle::Solid,
            color: 0,
        }],
        inset: None,
    };
    let dir = std::env::temp_dir().join(format!("frenet-path3d-axes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    fig.write(&dir, "p", frenet_report::FigureFormats::SVG)
        .unwrap();
    let svg = std::fs::read_to_string(dir.join("p.svg")).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let all = texts(&svg);
    let ticks: Vec<(f64, f64, f64)> = all
        .iter()
        .filter_map(|(x, y, t)| t.parse::<f64>().ok().map(|v| (*x, *y, v)))
        .collect();
    for (name, range) in [
        ("x [m]", 9.0..12.0),
        ("y [m]", -6.0..-3.0),
        ("z [m]", 99.0..102.0),
    ] {
        let &(nx, ny, _) = all
            .iter()
            .find(|(_, _, t)| t == name)
            .unwrap_or_else(|| panic!("{name} not drawn"));
        let nearest = ticks
            .iter()
            .min_by(|a, b| {
                let d = |p: &(f64, f64, f64)| (p.0 - nx).hypot(p.1 - ny);
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        assert!(
            range.contains(&nearest.2),
            "{name} is nearest to the tick {}",
            nearest.2
        );
    }
}
