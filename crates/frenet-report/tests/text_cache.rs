//! The PNG drawn through the text cache (text_cache.rs: each text rasterized once per thread,
//! its pixels replayed) has exactly the pixels of plotters' own text drawing: a two-panel
//! figure, whose tick labels and axis names repeat, written twice (the second time every text
//! comes from the cache) and decoded, against `Figure::render_rgb` on the plain bitmap backend.

use frenet_report::{Band, Figure, LineStyle, Marker, Panel, Series};

fn figure() -> Figure {
    let x: Vec<f64> = (0..2001).map(|i| i as f64 * 1e-3).collect();
    let panel = |k: f64| Panel {
        title: format!("panel {k}"),
        y_label: "[rad/s]".into(),
        series: vec![Series {
            label: format!("e_q_dot{k}"),
            x: x.clone().into(),
            y: x.iter().map(|t| (k * t).sin() * 1e-3).collect(),
            style: LineStyle::Solid,
            color: k as usize,
        }],
        band: Some(Band {
            label: "±2λ/K_d = ±0.001".into(),
            lower: -1e-3,
            upper: 1e-3,
        }),
        y_range: None,
    };
    Figure {
        title: "Text drawn once, replayed".into(),
        x_label: "t [s]".into(),
        panels: vec![panel(1.0), panel(2.0)],
        x_range: None,
        // A marker's label is drawn in every panel: the same text again.
        markers: vec![Marker {
            x: 1.5,
            label: "diverged".into(),
            color: 1,
        }],
    }
}

fn decode(path: &std::path::Path) -> Vec<u8> {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    buf
}

#[test]
fn cached_text_draws_the_pixels_of_plotters_own() {
    let f = figure();
    let (plain, _) = f.render_rgb().unwrap();
    let dir = std::env::temp_dir().join(format!("frenet-text-cache-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for pass in 0..2 {
        let png = frenet_report::FigureFormats {
            svg: false,
            png: true,
        };
        f.write(&dir, "fig", png).unwrap();
        let cached = decode(&dir.join("fig.png"));
        assert_eq!(cached.len(), plain.len());
        let differing = cached.iter().zip(&plain).filter(|(a, b)| a != b).count();
        assert_eq!(differing, 0, "pass {pass}: {differing} bytes differ");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_figure_is_written_as_the_files_asked_for_and_no_others() {
    use frenet_report::FigureFormats;
    let f = figure();
    let dir = std::env::temp_dir().join(format!("frenet-formats-{}", std::process::id()));
    for (formats, files) in [
        (FigureFormats::SVG, vec!["fig.svg"]),
        (
            FigureFormats {
                svg: false,
                png: true,
            },
            vec!["fig.png"],
        ),
        (FigureFormats::BOTH, vec!["fig.png", "fig.svg"]),
    ] {
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        f.write(&dir, "fig", formats).unwrap();
        let mut found: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        found.sort();
        assert_eq!(found, files, "{formats:?}");
        for name in &found {
            assert!(
                std::fs::metadata(dir.join(name)).unwrap().len() > 1000,
                "{name}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(
        FigureFormats::from_names(["png", "svg"]),
        Some(FigureFormats::BOTH)
    );
    assert_eq!(FigureFormats::from_names(["svg"]), Some(FigureFormats::SVG));
    assert_eq!(FigureFormats::from_names([]), None);
    assert_eq!(FigureFormats::from_names(["jpg"]), None);
}
