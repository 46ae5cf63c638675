//! Charts: SVG parses and names the series, PNG has the signature and the requested size.

use pp_viz::*;

fn sweep() -> Vec<Series> {
    let sizes = [25.0, 50.0, 100.0, 200.0, 400.0];
    let series = |name: &str, k: f64| Series {
        name: name.into(),
        points: sizes
            .iter()
            .map(|&s| SeriesPoint { x: s, y: k * s * s / 1e4, spread: Some(0.1 * k * s * s / 1e4) })
            .collect(),
    };
    vec![series("A*", 1.0), series("Dijkstra", 3.0), series("BFS", 2.0)]
}

fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

fn out_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("pp_viz_test_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn svg_chart_parses_and_has_legend() {
    for spread in [Spread::ErrorBars, Spread::Band, Spread::Hidden] {
        for (x_log, y_log) in [(false, false), (true, false), (false, true), (true, true)] {
            let opts = PlotOptions {
                title: "time vs map size".into(),
                x_label: "side (cells)".into(),
                y_label: "time (ms)".into(),
                x_log,
                y_log,
                spread,
                ..PlotOptions::default()
            };
            let text = line_chart_svg(&sweep(), &opts).unwrap();
            let doc = roxmltree::Document::parse(&text).unwrap();
            let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).map(str::trim).collect();
            for want in ["time vs map size", "side (cells)", "time (ms)", "A*", "Dijkstra", "BFS"] {
                assert!(texts.contains(&want), "{want:?} missing ({spread:?}, {x_log}, {y_log})");
            }
            assert_eq!(doc.root_element().attribute("width"), Some("800"));
            // One polyline per series at least (plus legend samples and error bars).
            let lines = doc.descendants().filter(|n| n.has_tag_name("polyline")).count();
            assert!(lines >= 3, "{lines} polylines");
        }
    }
}

#[test]
fn png_chart_has_signature_and_size() {
    let dir = out_dir("png");
    let file = dir.join("chart.png");
    let opts = PlotOptions {
        width: 640,
        height: 400,
        x_log: true,
        y_log: true,
        title: "nodes".into(),
        ..PlotOptions::default()
    };
    write_line_chart_png(&file, &sweep(), &opts).unwrap();
    assert_eq!(png_size(&std::fs::read(&file).unwrap()), (640, 400));
    let svg = dir.join("chart.svg");
    write_line_chart_svg(&svg, &sweep(), &opts).unwrap();
    assert!(roxmltree::Document::parse(&std::fs::read_to_string(&svg).unwrap()).is_ok());
}

#[test]
fn convergence_chart_log_linear() {
    let cost: Vec<(f64, f64)> = (1..=50).map(|i| (f64::from(i) * 100.0, 10.0 + 5.0 / f64::from(i))).collect();
    let opts = PlotOptions { title: "RRT* cost".into(), x_log: true, ..PlotOptions::default() };
    let text = line_chart_svg(&[Series::from_xy("RRT*", &cost)], &opts).unwrap();
    assert!(text.contains("RRT*"));
    assert_eq!(text, line_chart_svg(&[Series::from_xy("RRT*", &cost)], &opts).unwrap(), "deterministic");
}

#[test]
fn empty_and_bad_input() {
    assert!(line_chart_svg(&[], &PlotOptions::default()).is_ok());
    assert!(line_chart_svg(&[Series::from_xy("empty", &[])], &PlotOptions::default()).is_ok());
    let zero = [Series::from_xy("A*", &[(0.0, 1.0)])];
    let log = PlotOptions { x_log: true, ..PlotOptions::default() };
    assert!(matches!(line_chart_svg(&zero, &log), Err(VizError::InvalidInput { detail, .. }) if detail.contains("A*")));
    let nan = [Series::from_xy("A*", &[(1.0, f64::NAN)])];
    assert!(matches!(line_chart_svg(&nan, &PlotOptions::default()), Err(VizError::NonFinite { .. })));
    let negative = [Series { name: "x".into(), points: vec![SeriesPoint { x: 1.0, y: 1.0, spread: Some(-1.0) }] }];
    assert!(line_chart_svg(&negative, &PlotOptions::default()).is_err());
    assert!(line_chart_svg(&zero, &PlotOptions { width: 10, ..PlotOptions::default() }).is_err());
    let missing = std::path::Path::new("/nonexistent-dir/chart.png");
    assert!(matches!(write_line_chart_png(missing, &zero, &PlotOptions::default()), Err(VizError::Io { .. })));
    // Spread reaching below zero on a log axis is clipped, not an error.
    let wide = [Series {
        name: "w".into(),
        points: vec![SeriesPoint { x: 1.0, y: 1.0, spread: Some(5.0) }, SeriesPoint { x: 2.0, y: 2.0, spread: None }],
    }];
    assert!(line_chart_svg(&wide, &PlotOptions { y_log: true, ..PlotOptions::default() }).is_ok());
}
