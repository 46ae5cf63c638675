//! SVG output: parses as XML, and the elements encode exactly the input (walls, explored
//! cells with their order bins, path, markers), recovered by parsing the SVG back.

use std::collections::BTreeMap;

use pp_viz::*;
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(32)
}

fn by_id<'a>(doc: &'a roxmltree::Document, id: &str) -> Option<roxmltree::Node<'a, 'a>> {
    doc.descendants().find(|n| n.attribute("id") == Some(id))
}

/// Cells covered by a path of `M x y h len v1 h-len z` runs.
fn cells_of_path(d: &str, width: u32) -> Vec<u32> {
    let mut cells = Vec::new();
    for run in d.split('M').filter(|r| !r.is_empty()) {
        let (xy, rest) = run.split_once('h').expect("run has h");
        let (x, y) = xy.split_once(' ').expect("x y");
        let len = rest.split_once('v').expect("run has v").0;
        let (x, y, len): (u32, u32, u32) = (x.parse().unwrap(), y.parse().unwrap(), len.parse().unwrap());
        cells.extend((x..x + len).map(|cx| y * width + cx));
    }
    cells
}

fn grid_case() -> impl Strategy<Value = (GridScene, Vec<u32>)> {
    (1u32..=30, 1u32..=20, 0.0f64..0.5).prop_flat_map(|(w, h, d)| {
        let n = (w * h) as usize;
        (
            Just(w),
            Just(h),
            prop::collection::vec(prop::bool::weighted(d), n),
            prop::collection::vec(0..n as u32, 0..n * 2),
        )
            .prop_map(|(w, h, blocked, explored)| (GridScene::new(w, h, blocked).unwrap(), explored))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn svg_encodes_walls_and_explored_exactly((scene, explored) in grid_case(), bins in 1u32..20) {
        let overlay = Overlay { explored: explored.clone(), ..Overlay::default() };
        let opts = SvgOptions { explored_bins: bins, ..SvgOptions::default() };
        let text = render_svg(&scene.clone().into(), &overlay, &opts).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();

        // Walls: one rect per maximal horizontal run, covering exactly the blocked cells.
        let walls = by_id(&doc, "walls").unwrap();
        let mut covered = vec![false; scene.n_cells()];
        let mut n_rects = 0;
        for rect in walls.children().filter(|n| n.has_tag_name("rect")) {
            n_rects += 1;
            let get = |a: &str| rect.attribute(a).unwrap().parse::<u32>().unwrap();
            for x in get("x")..get("x") + get("width") {
                covered[(get("y") * scene.width + x) as usize] = true;
            }
        }
        prop_assert_eq!(&covered, &scene.blocked);
        let runs: usize = scene.blocked.chunks(scene.width as usize)
            .map(|row| row.iter().enumerate().filter(|&(i, b)| *b && (i == 0 || !row[i - 1])).count())
            .sum();
        prop_assert_eq!(n_rects, runs);

        // Explored: each first-expanded cell appears in exactly one bin path, and the bins
        // (paths in order, light to dark) follow the expansion order.
        let mut first = BTreeMap::new();
        for (i, &c) in explored.iter().enumerate() {
            first.entry(c).or_insert(i);
        }
        let mut seen: BTreeMap<u32, (usize, String)> = BTreeMap::new();
        if let Some(group) = by_id(&doc, "explored") {
            let colours: Vec<_> = group.children().filter(|n| n.has_tag_name("path")).collect();
            for (k, path) in colours.iter().enumerate() {
                for c in cells_of_path(path.attribute("d").unwrap(), scene.width) {
                    let fill = path.attribute("fill").unwrap().to_string();
                    prop_assert!(seen.insert(c, (k, fill)).is_none(), "cell {} twice", c);
                }
            }
        }
        prop_assert_eq!(seen.keys().copied().collect::<Vec<_>>(), first.keys().copied().collect::<Vec<_>>());
        // Earlier first expansion never has a later (darker) bin.
        let mut by_order: Vec<(usize, usize)> = first.iter().map(|(c, i)| (*i, seen[c].0)).collect();
        by_order.sort();
        prop_assert!(by_order.windows(2).all(|w| w[0].1 <= w[1].1));
        prop_assert!(seen.values().map(|v| v.0).max().map_or(0, |m| m + 1) <= bins as usize);
    }
}

#[test]
fn path_markers_title_and_overlays() {
    let scene = GridScene::from_ascii("....\n.##.\n....").unwrap();
    let overlay = Overlay {
        title: "A* & <friends>".into(),
        path: vec![(0.5, 0.5), (3.5, 0.5), (3.5, 2.5)],
        start: Some((0.5, 0.5)),
        goal: Some((3.5, 2.5)),
        tree_edges: vec![((0.5, 0.5), (1.5, 0.5)), ((1.5, 0.5), (2.5, 0.5))],
        arrows: vec![Arrow { at: (0.5, 2.5), vector: (1.0, 0.0) }, Arrow { at: (1.0, 1.0), vector: (0.0, 0.0) }],
        trajectory: vec![(0.5, 0.5), (1.0, 0.7)],
        ..Overlay::default()
    };
    let text = render_svg(&scene.into(), &overlay, &SvgOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let path = by_id(&doc, "path").unwrap();
    assert_eq!(path.tag_name().name(), "polyline");
    assert_eq!(path.attribute("points"), Some("0.5,0.5 3.5,0.5 3.5,2.5"));
    let start = by_id(&doc, "start").unwrap();
    assert_eq!((start.attribute("cx"), start.attribute("cy")), (Some("0.5"), Some("0.5")));
    assert_eq!(by_id(&doc, "goal").unwrap().attribute("cx"), Some("3.5"));
    assert_eq!(by_id(&doc, "title").unwrap().text(), Some("A* & <friends>"));
    assert_eq!(by_id(&doc, "tree").unwrap().attribute("d").unwrap().matches('M').count(), 2);
    // The zero arrow is skipped; one arrow = shaft + two head strokes, all ending at the tip.
    let d = by_id(&doc, "arrows").unwrap().attribute("d").unwrap();
    assert_eq!(d.matches('M').count(), 3);
    assert_eq!(d.matches("L1.5 2.5").count(), 3);
    assert_eq!(by_id(&doc, "trajectory").unwrap().attribute("points"), Some("0.5,0.5 1,0.7"));
    // 4 cells wide at 750 px, 3 high -> 562.5 rounded to 563, plus a 24 px title band.
    let root = doc.root_element();
    assert_eq!((root.attribute("width"), root.attribute("height")), (Some("750"), Some("587")));
}

#[test]
fn continuous_scene_draws_shapes() {
    let scene = ContinuousScene {
        min: (-1.0, 0.0),
        max: (9.0, 5.0),
        obstacles: vec![
            Obstacle::Rect { min: (0.0, 0.0), max: (1.0, 2.0) },
            Obstacle::Circle { centre: (4.0, 2.5), radius: 1.0 },
            Obstacle::Polygon(vec![(6.0, 1.0), (8.0, 1.0), (7.0, 3.0)]),
        ],
        y_up: true,
    };
    let overlay = Overlay { path: vec![(-0.5, 0.5), (8.5, 4.5)], ..Overlay::default() };
    let text = render_svg(&scene.into(), &overlay, &SvgOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let walls = by_id(&doc, "walls").unwrap();
    let tags: Vec<&str> = walls.children().filter(|n| n.is_element()).map(|n| n.tag_name().name()).collect();
    assert_eq!(tags, ["rect", "circle", "polygon"]);
    // y up: the map group flips y and shifts by the bounds.
    let map = by_id(&doc, "map").unwrap();
    assert_eq!(map.attribute("transform"), Some("translate(0 0) scale(75 -75) translate(1 -5)"));
    assert_eq!(doc.root_element().attribute("height"), Some("375"));
}

#[test]
fn cost_shading_has_bins() {
    let scene =
        GridScene::new(4, 1, vec![false, false, true, false]).unwrap().with_cost(vec![1.0, 2.0, 100.0, 3.0]).unwrap();
    let text =
        render_svg(&scene.into(), &Overlay::default(), &SvgOptions { cost_bins: 3, ..SvgOptions::default() }).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let paths: Vec<_> = by_id(&doc, "cost").unwrap().children().filter(|n| n.has_tag_name("path")).collect();
    // Costs 1, 2, 3 over free cells fall in bins 0, 1, 2; the blocked cell's cost is ignored.
    assert_eq!(paths.len(), 3);
    assert_eq!(paths[0].attribute("d"), Some("M0 0h1v1h-1z"));
    assert_eq!(paths[2].attribute("d"), Some("M3 0h1v1h-1z"));
}

#[test]
fn output_is_deterministic_and_compact() {
    let side = 250u32;
    let blocked: Vec<bool> = (0..side * side).map(|i| (i / side) % 10 < 6 && (i % side) % 10 < 6).collect();
    let scene = GridScene::new(side, side, blocked).unwrap();
    let explored: Vec<u32> = (0..side * side).filter(|&i| !scene.blocked[i as usize]).collect();
    let overlay = Overlay { explored, ..Overlay::default() };
    let a = render_svg(&scene.clone().into(), &overlay, &SvgOptions::default()).unwrap();
    let b = render_svg(&scene.into(), &overlay, &SvgOptions::default()).unwrap();
    assert_eq!(a, b);
    assert!(a.len() < 1_000_000, "{} bytes", a.len());
}

#[test]
fn bad_input_is_an_error() {
    let scene: Scene = GridScene::from_ascii("..").unwrap().into();
    let bad = Overlay { explored: vec![0, 9], ..Overlay::default() };
    assert!(matches!(
        render_svg(&scene, &bad, &SvgOptions::default()),
        Err(VizError::IndexOutOfRange { index: 9, .. })
    ));
    let inf = Overlay { goal: Some((f64::INFINITY, 0.0)), ..Overlay::default() };
    assert!(matches!(render_svg(&scene, &inf, &SvgOptions::default()), Err(VizError::NonFinite { .. })));
    assert!(
        render_svg(&scene, &Overlay::default(), &SvgOptions { explored_bins: 0, ..SvgOptions::default() }).is_err()
    );
    let continuous: Scene = ContinuousScene { min: (0.0, 0.0), max: (1.0, 1.0), obstacles: vec![], y_up: true }.into();
    let cells = Overlay { explored: vec![0], ..Overlay::default() };
    assert!(matches!(render_svg(&continuous, &cells, &SvgOptions::default()), Err(VizError::InvalidInput { .. })));
    let poly: Scene = ContinuousScene {
        min: (0.0, 0.0),
        max: (1.0, 1.0),
        obstacles: vec![Obstacle::Polygon(vec![(0.0, 0.0)])],
        y_up: true,
    }
    .into();
    assert!(render_svg(&poly, &Overlay::default(), &SvgOptions::default()).is_err());
    let missing = std::path::Path::new("/nonexistent-dir/x.svg");
    assert!(
        matches!(write_svg(missing, &scene, &Overlay::default(), &SvgOptions::default()), Err(VizError::Io { path, .. }) if path == missing)
    );
}

#[test]
fn small_svg_snapshot() {
    let scene = GridScene::from_ascii("S..#\n.#..\n...G").unwrap();
    let overlay = Overlay {
        title: "BFS demo".into(),
        explored: vec![0, 1, 4, 2, 8, 6, 9, 7, 10, 11],
        path: vec![(0.5, 0.5), (0.5, 2.5), (3.5, 2.5)],
        start: Some((0.5, 0.5)),
        goal: Some((3.5, 2.5)),
        ..Overlay::default()
    };
    let opts = SvgOptions { max_side_px: 200, explored_bins: 4, ..SvgOptions::default() };
    insta::assert_snapshot!(render_svg(&scene.into(), &overlay, &opts).unwrap());
}
