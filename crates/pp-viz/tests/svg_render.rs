//! SVG output: parses as XML, and the elements encode exactly the input (walls, explored
//! cells with their order bins, path, markers), recovered by parsing the SVG back.

use std::collections::BTreeMap;

use pp_viz::*;
use proptest::prelude::*;

mod common;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(32)
}

fn by_id<'a>(doc: &'a roxmltree::Document, id: &str) -> Option<roxmltree::Node<'a, 'a>> {
    doc.descendants().find(|n| n.attribute("id") == Some(id))
}

/// Cells covered by a path of closed rectilinear loops (even-odd).
fn cells_of_path(d: &str, scene: &GridScene) -> Vec<u32> {
    let inside = common::cells_inside(&common::loops_of_path(d), scene.width, scene.height);
    (0..scene.n_cells() as u32).filter(|&i| inside[i as usize]).collect()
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

        // Walls: no rect; one path per 4-connected region, whose loops cover exactly that
        // region's cells; together exactly the blocked cells.
        let walls = by_id(&doc, "walls").unwrap();
        prop_assert_eq!(walls.attribute("fill-rule"), Some("evenodd"));
        prop_assert_eq!(walls.children().filter(|n| n.has_tag_name("rect")).count(), 0);
        let paths: Vec<_> = walls.children().filter(|n| n.has_tag_name("path")).collect();
        prop_assert_eq!(paths.len(), common::count_regions(&scene.blocked, scene.width));
        let mut union = vec![false; scene.n_cells()];
        for path in &paths {
            let inside = common::cells_inside(&common::loops_of_path(path.attribute("d").unwrap()), scene.width, scene.height);
            prop_assert_eq!(common::count_regions(&inside, scene.width), 1);
            for (i, c) in inside.iter().enumerate() {
                prop_assert!(!(*c && union[i]), "cell {} in two paths", i);
                union[i] |= *c;
            }
        }
        prop_assert_eq!(&union, &scene.blocked);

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
                for c in cells_of_path(path.attribute("d").unwrap(), &scene) {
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

/// Regression for the seams between rows (issue 19): each obstacle is one path tracing its
/// outline (corners only), not one rectangle per row; the union is exactly the blocked cells.
#[test]
fn blocked_regions_are_one_outline_each() {
    let scene = GridScene::from_ascii(
        "
.........
.###.....
.###..##.
.#.#..##.
.###.....
.........",
    )
    .unwrap();
    let text = render_svg(&scene.clone().into(), &Overlay::default(), &SvgOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let walls = by_id(&doc, "walls").unwrap();
    assert!(walls.descendants().all(|n| !n.has_tag_name("rect")));
    let paths: Vec<&str> =
        walls.children().filter(|n| n.has_tag_name("path")).map(|n| n.attribute("d").unwrap()).collect();
    assert_eq!(paths.len(), 2, "{paths:?}");
    // The ring: outer boundary and its one-cell hole; the square: four corners.
    assert_eq!(
        common::loops_of_path(paths[0]),
        [vec![(1, 1), (4, 1), (4, 5), (1, 5)], vec![(2, 3), (2, 4), (3, 4), (3, 3)]]
    );
    assert_eq!(common::loops_of_path(paths[1]), [vec![(6, 2), (8, 2), (8, 4), (6, 4)]]);
    let mut union = vec![false; scene.n_cells()];
    for d in &paths {
        for (i, c) in common::cells_inside(&common::loops_of_path(d), scene.width, scene.height).into_iter().enumerate()
        {
            union[i] |= c;
        }
    }
    assert_eq!(union, scene.blocked);
}

#[test]
fn unknown_cells_have_their_own_layer() {
    // Unknown border (some of it also blocked, as with unknown_is_blocked), known wall inside.
    let scene = GridScene::from_ascii("######\n#....#\n#.#..#\n######").unwrap();
    let unknown: Vec<bool> = (0..24).map(|i| i < 6 || i % 6 == 0 || (18..21).contains(&i)).collect();
    let scene = scene.with_unknown(unknown.clone()).unwrap();
    let text = render_svg(&scene.clone().into(), &Overlay::default(), &SvgOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let cells_of = |id: &str| {
        let group = by_id(&doc, id).unwrap();
        let mut union = vec![false; scene.n_cells()];
        for path in group.children().filter(|n| n.has_tag_name("path")) {
            let loops = common::loops_of_path(path.attribute("d").unwrap());
            for (i, c) in common::cells_inside(&loops, scene.width, scene.height).into_iter().enumerate() {
                union[i] |= c;
            }
        }
        (group.attribute("fill").unwrap().to_string(), union)
    };
    let (unknown_fill, unknown_cells) = cells_of("unknown");
    assert_eq!(unknown_fill, "#beb496");
    assert_eq!(unknown_cells, unknown);
    // Walls: blocked and known only (the right column, the rest of the bottom row, the pillar).
    let (wall_fill, wall_cells) = cells_of("walls");
    assert_eq!(wall_fill, "#222222");
    let known_blocked: Vec<bool> = scene.blocked.iter().zip(&unknown).map(|(b, u)| *b && !*u).collect();
    assert_eq!(wall_cells, known_blocked);
    assert!(!text.contains("shape-rendering"));
    let crisp = SvgOptions { crisp_cells: true, ..SvgOptions::default() };
    let explored = Overlay { explored: vec![7, 8], ..Overlay::default() };
    let text = render_svg(&scene.clone().with_cost(vec![1.0; 24]).unwrap().into(), &explored, &crisp).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    for id in ["unknown", "explored", "walls"] {
        assert_eq!(by_id(&doc, id).unwrap().attribute("shape-rendering"), Some("crispEdges"), "{id}");
    }
    assert_eq!(by_id(&doc, "path"), None);
    // Without a mask there is no unknown layer.
    let plain = render_svg(&GridScene::from_ascii("#.").unwrap().into(), &Overlay::default(), &SvgOptions::default());
    assert!(!plain.unwrap().contains("id=\"unknown\""));
}

#[test]
fn scale_bar_below_world_frame_maps() {
    // 300 cells of 5 cm = 15 m: the bar is 2 m (13.3%), 40 cells = 100 px at 2.5 px per cell.
    let scene = GridScene::new(300, 100, vec![false; 30_000]).unwrap().with_metres_per_cell(0.05).unwrap();
    let text = render_svg(&scene.into(), &Overlay::default(), &SvgOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(by_id(&doc, "scale-label").unwrap().text(), Some("2 m"));
    assert_eq!(by_id(&doc, "scale-bar").unwrap().attribute("d"), Some("M8 5v14M8 12h100M108 5v14"));
    // The band adds 24 px below the 250 px map.
    let root = doc.root_element();
    assert_eq!((root.attribute("width"), root.attribute("height")), (Some("750"), Some("274")));
    assert_eq!(by_id(&doc, "scale").unwrap().attribute("transform"), Some("translate(0 250)"));
    // Cell-frame maps have none.
    let cells = render_svg(&GridScene::from_ascii("..").unwrap().into(), &Overlay::default(), &SvgOptions::default());
    assert!(!cells.unwrap().contains("scale-bar"));
}

#[test]
fn small_world_svg_snapshot() {
    // 4 cells of 50 cm: 2 m wide, a 50 cm bar; the left column unknown, (0, 0) also blocked.
    let scene = GridScene::from_ascii("#..#\n.#..\n....")
        .unwrap()
        .with_unknown(vec![true, false, false, false, true, false, false, false, true, false, false, false])
        .unwrap()
        .with_metres_per_cell(0.5)
        .unwrap();
    let overlay = Overlay { path: vec![(1.5, 0.5), (3.5, 2.5)], ..Overlay::default() };
    let opts = SvgOptions { max_side_px: 200, ..SvgOptions::default() };
    insta::assert_snapshot!(render_svg(&scene.into(), &overlay, &opts).unwrap());
}
