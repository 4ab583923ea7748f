//! The SVG writer (svg_writer.rs) writes the document plotters' own SVGBackend writes, byte for
//! byte: the figures' drawings (a time-series figure with dense and sparse, solid and dashed
//! series, a band, an early-end marker and rotated axis names; the 3D path with its inset; the
//! sweep plots) on both backends when it merges no strokes; with its opaque strokes merged into
//! paths, the document split back into one element per stroke is plotters' one; and each
//! primitive's coordinates read back from its element are the ones drawn.

use frenet_report::svg_writer::SvgWriter;
use frenet_report::{
    Band, Figure, Heatmap, Histogram, LineStyle, Marker, Panel, Path3d, Path3dSeries, Scatter,
    ScatterGroup, Series,
};
use plotters::prelude::*;

macro_rules! compare {
    ($size:expr, |$root:ident| $draw:expr) => {{
        frenet_report::font::ensure_registered();
        let size: (u32, u32) = $size;
        let mut theirs = String::new();
        {
            let $root = SVGBackend::with_string(&mut theirs, size).into_drawing_area();
            $draw.unwrap();
            $root.present().unwrap();
        }
        let mut ours = Vec::new();
        {
            let $root = SvgWriter::plotters_document(&mut ours, size, None).into_drawing_area();
            $draw.unwrap();
            $root.present().unwrap();
        }
        let ours = String::from_utf8(ours).unwrap();
        let mut merged = Vec::new();
        {
            let $root = SvgWriter::new(&mut merged, size, None).into_drawing_area();
            $draw.unwrap();
            $root.present().unwrap();
        }
        let merged = String::from_utf8(merged).unwrap();
        assert!(theirs.len() > 1000, "a drawing of {} bytes", theirs.len());
        assert_same_strokes(&theirs, &merged);
        if theirs != ours {
            let line = theirs
                .lines()
                .zip(ours.lines())
                .position(|(a, b)| a != b)
                .unwrap_or(0);
            panic!(
                "first difference at line {line}:\nplotters: {:?}\nours:     {:?}",
                theirs.lines().nth(line),
                ours.lines().nth(line)
            );
        }
    }};
}

/// One element of a document: an opaque stroke (colour, width, points) however it is
/// written, or any other line of the document as it is.
#[derive(Debug, PartialEq)]
enum Item<'a> {
    Stroke(&'a str, i64, Vec<(i64, i64)>),
    Other(&'a str),
}

/// The value of attribute `name` in `element`.
fn attr<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let i = element.find(&format!(" {name}=\""))? + name.len() + 3;
    element[i..].split('"').next()
}

/// A document's elements, each `<path>` of merged strokes split into its subpaths and each
/// opaque `<line>` and `<polyline>` read as the stroke it draws.
fn items(svg: &str) -> Vec<Item<'_>> {
    let int = |s: &str| s.parse::<i64>().unwrap();
    let mut out = Vec::new();
    for line in svg.lines() {
        let opaque = attr(line, "opacity") == Some("1");
        if line.starts_with("<path ") {
            assert_eq!(attr(line, "fill"), Some("none"), "{line}");
            assert_eq!(attr(line, "opacity"), None, "{line}");
            let (color, width) = (
                attr(line, "stroke").unwrap(),
                int(attr(line, "stroke-width").unwrap()),
            );
            // `M x y` starts a subpath, `V y` and `H x` continue it.
            let d = attr(line, "d").unwrap();
            let mut commands = d.match_indices(['M', 'V', 'H']).peekable();
            let mut points: Vec<(i64, i64)> = Vec::new();
            while let Some((i, c)) = commands.next() {
                let end = commands.peek().map_or(d.len(), |&(j, _)| j);
                let args = &d[i + 1..end];
                match c {
                    "M" => {
                        if !points.is_empty() {
                            out.push(Item::Stroke(color, width, std::mem::take(&mut points)));
                        }
                        let (x, y) = args.split_once(' ').unwrap();
                        points.push((int(x), int(y)));
                    }
                    "V" => points.push((points.last().unwrap().0, int(args))),
                    _ => points.push((int(args), points.last().unwrap().1)),
                }
            }
            out.push(Item::Stroke(color, width, points));
        } else if line.starts_with("<line ") && opaque {
            let v = |n| int(attr(line, n).unwrap());
            let points = vec![(v("x1"), v("y1")), (v("x2"), v("y2"))];
            out.push(Item::Stroke(
                attr(line, "stroke").unwrap(),
                v("stroke-width"),
                points,
            ));
        } else if line.starts_with("<polyline ") && opaque && attr(line, "points") != Some("") {
            let points = attr(line, "points")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (int(x), int(y))
                })
                .collect();
            let width = int(attr(line, "stroke-width").unwrap());
            out.push(Item::Stroke(attr(line, "stroke").unwrap(), width, points));
        } else {
            out.push(Item::Other(line));
        }
    }
    out
}

/// `merged` draws the strokes and other elements of plotters' `theirs`, in its order, and
/// merged some.
fn assert_same_strokes(theirs: &str, merged: &str) {
    let (a, b) = (items(theirs), items(merged));
    assert!(
        merged.lines().count() < theirs.lines().count(),
        "no stroke was merged"
    );
    if let Some(k) = a.iter().zip(&b).position(|(x, y)| x != y) {
        panic!(
            "item {k} differs:\nplotters: {:?}\nmerged:   {:?}",
            a[k], b[k]
        );
    }
    assert_eq!(a.len(), b.len());
}

fn figure() -> Figure {
    let x: Vec<f64> = (0..3001).map(|i| i as f64 * 1e-3).collect();
    let dense = |k: f64, style| Series {
        label: format!("e_q_dot{k} <&'\">"),
        x: x.clone().into(),
        y: x.iter()
            .map(|t| (k * 7.0 * t).sin() * 1e-3 + 1e-4 * (97.0 * t).sin())
            .collect(),
        style,
        color: k as usize,
    };
    let sparse: Vec<f64> = (0..40).map(|i| i as f64 * 0.075).collect();
    Figure {
        title: "SVG writer against plotters".into(),
        x_label: "t [s]".into(),
        panels: vec![
            Panel {
                title: "dense, solid and dashed".into(),
                y_label: "[rad/s]".into(),
                series: vec![dense(1.0, LineStyle::Solid), dense(2.0, LineStyle::Dashed)],
                band: Some(Band {
                    label: "±2λ/K_d".into(),
                    lower: -1e-3,
                    upper: 1e-3,
                }),
                y_range: None,
            },
            Panel {
                title: "sparse, dotted".into(),
                y_label: "[m]".into(),
                series: vec![Series {
                    label: "s".into(),
                    x: sparse.clone().into(),
                    y: sparse.iter().map(|t| t * t).collect(),
                    style: LineStyle::Dotted,
                    color: 2,
                }],
                band: None,
                y_range: None,
            },
        ],
        x_range: None,
        markers: vec![Marker {
            x: 2.5,
            label: "diverged".into(),
            color: 1,
        }],
    }
}

#[test]
fn time_series_figure_is_plotters_document() {
    let f = figure();
    compare!(f.size(), |root| f.draw_svg_on(&root));
}

#[test]
fn path_3d_with_inset_is_plotters_document() {
    let points: Vec<[f64; 3]> = (0..=2000)
        .map(|k| {
            let s = k as f64 / 2000.0 * 6.0;
            [0.3 * s.cos(), 0.3 * s.sin(), 0.05 * s]
        })
        .collect();
    let series = |label: &str, dz: f64, style, color| Path3dSeries {
        label: label.into(),
        points: points.iter().map(|p| [p[0], p[1], p[2] + dz]).collect(),
        style,
        color,
    };
    let view = Path3d {
        title: "path".into(),
        series: vec![
            series("desired", 0.0, LineStyle::Dotted, 6),
            series("performed", 1e-3, LineStyle::Solid, 0),
        ],
        inset: None,
    };
    let f = Path3d {
        inset: Some(Box::new(view.clone())),
        ..view
    };
    compare!(f.size(), |root| f.draw(&root));
}

#[test]
fn sweep_plots_are_plotters_documents() {
    let s = Scatter {
        title: "scatter".into(),
        x_label: "K_d".into(),
        y_label: "max ‖e_d‖ [m]".into(),
        log_x: false,
        log_y: true,
        groups: vec![
            ScatterGroup {
                label: "λ = 1".into(),
                points: (1..20).map(|i| (i as f64, 1e-3 / i as f64)).collect(),
                joined: true,
            },
            ScatterGroup {
                label: "λ = 2".into(),
                points: (1..20).map(|i| (i as f64 + 0.5, 2e-3 / i as f64)).collect(),
                joined: false,
            },
        ],
        marked: vec![(3.0, 1e-3 / 3.0)],
        marked_label: "non-dominated".into(),
    };
    compare!((1000, 700), |root| s.draw(&root));
    let h = Heatmap {
        title: "heatmap".into(),
        x_label: "K_d".into(),
        y_label: "λ".into(),
        z_label: "max ‖e_d‖".into(),
        x_ticks: vec!["10".into(), "20".into(), "40".into()],
        y_ticks: vec!["0.5".into(), "1".into()],
        z: vec![
            vec![Some(1e-3), None, Some(3e-4)],
            vec![Some(2e-3), Some(5e-4), Some(1e-4)],
        ],
        log_z: true,
    };
    compare!((1000, 720), |root| h.draw(&root));
    let g = Histogram {
        title: "histogram".into(),
        x_label: "wall time [s]".into(),
        values: (0..200).map(|i| ((i * 37) % 101) as f64 * 0.01).collect(),
        bins: 12,
    };
    compare!((1000, 600), |root| g.draw(&root));
}

/// The integers of the attributes `names` of the first `<tag` element.
fn ints(svg: &str, tag: &str, names: &[&str]) -> Vec<i64> {
    let start = svg.find(&format!("<{tag} ")).unwrap();
    let element = &svg[start..start + svg[start..].find("/>").unwrap()];
    names
        .iter()
        .map(|n| {
            let i = element.find(&format!(" {n}=\"")).unwrap() + n.len() + 3;
            element[i..].split('"').next().unwrap().parse().unwrap()
        })
        .collect()
}

#[test]
fn coordinates_read_back_are_those_drawn() {
    use plotters_backend::DrawingBackend;
    let mut text = Vec::new();
    {
        // The backend itself: a drawing area would clip to the canvas first.
        let mut svg = SvgWriter::plotters_document(&mut text, (640, 480), None);
        svg.draw_path([(-3, 7), (639, 479)], &BLACK.stroke_width(3))
            .unwrap();
        svg.draw_rect((10, 20), (110, 220), &RED, true).unwrap();
        svg.draw_circle((321, 123), 17, &BLUE.stroke_width(2), false)
            .unwrap();
        svg.fill_polygon([(1, 2), (300, -40), (-2000, 123456)], &GREEN)
            .unwrap();
        svg.present().unwrap();
    }
    let text = String::from_utf8(text).unwrap();
    assert!(text.starts_with(
        "<svg width=\"640\" height=\"480\" viewBox=\"0 0 640 480\" xmlns=\"http://www.w3.org/2000/svg\">\n"
    ));
    assert!(text.ends_with("</svg>\n"));
    assert_eq!(ints(&text, "polyline", &["stroke-width"]), vec![3]);
    assert!(text.contains("points=\"-3,7 639,479 \""), "{text}");
    assert_eq!(
        ints(&text, "rect", &["x", "y", "width", "height"]),
        vec![10, 20, 100, 200]
    );
    assert_eq!(
        ints(&text, "circle", &["cx", "cy", "r"]),
        vec![321, 123, 17]
    );
    assert!(
        text.contains("points=\"1,2 300,-40 -2000,123456 \""),
        "{text}"
    );
}
