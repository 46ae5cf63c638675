//! GIF output: decodes with the `gif` crate, right frame count and size, and the pixels show
//! what the input says (checked cell by cell against the input, not against a stored image).

mod common;

use common::{composite_frames, rgb};
use pp_viz::*;
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(24)
}

/// Random grid (density up to 0.4) and a random expansion order over its free cells.
fn scene_and_order() -> impl Strategy<Value = (GridScene, Vec<u32>)> {
    (1u32..=40, 1u32..=30, 0.0f64..0.4).prop_flat_map(|(w, h, d)| {
        let n = (w * h) as usize;
        (Just(w), Just(h), prop::collection::vec(prop::bool::weighted(d), n), prop::collection::vec(any::<u32>(), n))
            .prop_map(|(w, h, blocked, keys)| {
                let mut free: Vec<u32> = (0..w * h).filter(|&i| !blocked[i as usize]).collect();
                // A random permutation prefix of the free cells (keys give the order).
                free.sort_by_key(|&i| keys[i as usize]);
                let keep = keys.first().map_or(0, |k| *k as usize % (free.len() + 1));
                free.truncate(keep);
                (GridScene::new(w, h, blocked).unwrap(), free)
            })
    })
}

fn pixel(frame: &[[u8; 4]], width: u16, x: usize, y: usize) -> [u8; 4] {
    frame[y * usize::from(width) + x]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// Frame i shows exactly the first (i + 1) * chunk expansions (the newest chunk as frontier),
    /// every blocked cell as wall, every other cell free; the last frame shows all explored.
    #[test]
    fn exploration_frames_match_the_order((scene, order) in scene_and_order(), frames in 1u32..12) {
        let overlay = Overlay { explored: order.clone(), ..Overlay::default() };
        let opts = GifOptions { frames, max_side_px: 120, ..GifOptions::default() };
        let bytes = exploration_gif(&scene, &overlay, &opts).unwrap();
        let (w, h, decoded, delays) = composite_frames(&bytes);
        let s = (120 / scene.width.max(scene.height)).max(1) as usize;
        prop_assert_eq!((usize::from(w), usize::from(h)), (scene.width as usize * s, scene.height as usize * s));
        let chunk = chunk_size(order.len(), frames);
        let n_explore = order.len().div_ceil(chunk).max(1);
        prop_assert!(n_explore <= frames as usize);
        prop_assert_eq!(decoded.len(), n_explore + 1);
        prop_assert_eq!(*delays.last().unwrap(), opts.final_delay_cs);
        for (k, frame) in decoded.iter().enumerate() {
            let done = if k == n_explore { order.len() } else { ((k + 1) * chunk).min(order.len()) };
            let recent_from = if k == n_explore { done } else { k * chunk };
            let mut expect = vec![rgb(Ink::Free.rgb()); scene.n_cells()];
            for (i, b) in scene.blocked.iter().enumerate() {
                if *b { expect[i] = rgb(Ink::Wall.rgb()); }
            }
            for (j, &c) in order[..done].iter().enumerate() {
                expect[c as usize] = rgb(if j >= recent_from { Ink::Frontier } else { Ink::Explored }.rgb());
            }
            for (cell, want) in expect.iter().enumerate() {
                let (x, y) = (cell % scene.width as usize, cell / scene.width as usize);
                for (dx, dy) in [(0, 0), (s - 1, s - 1)] {
                    prop_assert_eq!(pixel(frame, w, x * s + dx, y * s + dy), *want, "frame {} cell {}", k, cell);
                }
            }
        }
    }
}

#[test]
fn side_by_side_shares_the_schedule() {
    let scene = GridScene::from_ascii(&format!("{}\n", ".".repeat(10)).repeat(10)).unwrap();
    let short = Overlay { explored: (0..10).collect(), ..Overlay::default() };
    let long = Overlay { explored: (0..100).collect(), ..Overlay::default() };
    let opts = GifOptions { frames: 20, max_side_px: 204, gap_px: 4, ..GifOptions::default() };
    let bytes = exploration_gif_side_by_side(&[(&scene, &short), (&scene, &long)], &opts).unwrap();
    let (w, h, frames, delays) = composite_frames(&bytes);
    // Two 10-cell panels in 200 px (after one 4 px gap) -> 10 px per cell.
    assert_eq!((w, h), (204, 100));
    // 100 expansions at 5 per frame = 20 frames, plus the final frame.
    assert_eq!(frames.len(), 21);
    assert_eq!(*delays.last().unwrap(), opts.final_delay_cs);
    // After frame 1 both panels have expanded 10 cells: the first row.
    let explored_row = |frame: &Vec<[u8; 4]>, left: usize| {
        (0..10).filter(|x| frame[5 * 204 + left + x * 10 + 5] != rgb(Ink::Free.rgb())).count()
    };
    assert_eq!(explored_row(&frames[1], 0), 10);
    assert_eq!(explored_row(&frames[1], 104), 10);
    // The gap is separator grey.
    assert_eq!(frames[0][101], rgb(Ink::Separator.rgb()));
    // The short run finished at frame 2 and holds; the long one has covered 55 cells by frame 10.
    let count = |frame: &Vec<[u8; 4]>, left: usize| {
        (0..100).filter(|c| frame[(c / 10 * 10 + 5) * 204 + left + c % 10 * 10 + 5] != rgb(Ink::Free.rgb())).count()
    };
    assert_eq!(count(&frames[10], 0), 10);
    assert_eq!(count(&frames[10], 104), 55);
    assert_eq!(count(&frames[20], 104), 100);
}

#[test]
fn final_frame_draws_path_and_markers() {
    let scene = GridScene::from_ascii("........\n........\n........").unwrap();
    let overlay = Overlay {
        explored: vec![0, 1, 2],
        path: vec![(0.5, 1.5), (7.5, 1.5)],
        start: Some((0.5, 1.5)),
        goal: Some((7.5, 1.5)),
        ..Overlay::default()
    };
    let opts = GifOptions { max_side_px: 80, ..GifOptions::default() };
    let bytes = exploration_gif(&scene, &overlay, &opts).unwrap();
    let (w, _, frames, _) = composite_frames(&bytes);
    let last = frames.last().unwrap();
    // 10 px per cell; the path runs along row 1 (pixel row 15).
    assert_eq!(last[15 * usize::from(w) + 40], rgb(Ink::Path.rgb()));
    assert_eq!(last[15 * usize::from(w) + 5], rgb(Ink::Start.rgb()));
    assert_eq!(last[15 * usize::from(w) + 75], rgb(Ink::Goal.rgb()));
    // Markers are visible from the first frame on.
    assert_eq!(frames[0][15 * usize::from(w) + 5], rgb(Ink::Start.rgb()));
}

#[test]
fn large_map_is_bounded_and_loops() {
    let side = 250u32;
    let blocked: Vec<bool> = (0..side * side).map(|i| (i / side) % 7 == 3 && i % side != 0).collect();
    let scene = GridScene::new(side, side, blocked).unwrap();
    let order: Vec<u32> = (0..side * side).filter(|&i| !scene.blocked[i as usize]).collect();
    let overlay = Overlay { explored: order, ..Overlay::default() };
    let bytes = exploration_gif(&scene, &overlay, &GifOptions::default()).unwrap();
    assert!(bytes == exploration_gif(&scene, &overlay, &GifOptions::default()).unwrap(), "deterministic bytes");
    let dec = ::gif::DecodeOptions::new().read_info(&bytes[..]).unwrap();
    assert_eq!((dec.width(), dec.height()), (750, 750));
    assert_eq!(dec.repeat(), ::gif::Repeat::Infinite);
    let (_, _, frames, _) = composite_frames(&bytes);
    assert_eq!(frames.len(), 61);
    assert!(bytes.len() < 2_000_000, "{} bytes", bytes.len());
}

#[test]
fn tree_growth_on_continuous_scene() {
    let scene = ContinuousScene {
        min: (0.0, 0.0),
        max: (10.0, 10.0),
        obstacles: vec![
            Obstacle::Circle { centre: (5.0, 5.0), radius: 1.0 },
            Obstacle::Rect { min: (0.0, 8.0), max: (2.0, 10.0) },
            Obstacle::Polygon(vec![(7.0, 1.0), (9.0, 1.0), (8.0, 3.0)]),
        ],
        y_up: true,
    };
    let edges: Vec<(Point, Point)> =
        (0..30).map(|i| ((1.0, 1.0), (1.0 + 0.25 * f64::from(i), 1.0 + 0.1 * f64::from(i)))).collect();
    let overlay = Overlay { tree_edges: edges, start: Some((1.0, 1.0)), goal: Some((9.0, 9.0)), ..Overlay::default() };
    let opts = GifOptions { frames: 10, max_side_px: 100, ..GifOptions::default() };
    let frames = tree_frames(&scene.clone().into(), &overlay, &opts).unwrap();
    assert_eq!(frames.len(), 11);
    let bytes = encode_gif(&scene.into(), &frames, &opts).unwrap();
    let (w, h, decoded, _) = composite_frames(&bytes);
    assert_eq!((w, h), (100, 100));
    assert_eq!(decoded.len(), 11);
    let at = |f: &Vec<[u8; 4]>, x: f64, y: f64| f[((10.0 - y) * 10.0) as usize * 100 + (x * 10.0) as usize];
    let last = decoded.last().unwrap();
    assert_eq!(at(last, 5.0, 5.0), rgb(Ink::Wall.rgb()), "circle centre");
    assert_eq!(at(last, 1.0, 9.0), rgb(Ink::Wall.rgb()), "rect, y up puts it top-left");
    assert_eq!(at(last, 8.0, 1.8), rgb(Ink::Wall.rgb()), "triangle");
    assert_eq!(at(last, 8.0, 5.0), rgb(Ink::Free.rgb()));
    assert_eq!(at(last, 9.0, 9.0), rgb(Ink::Goal.rgb()));
    // The tree reaches further in later frames: the far end of the last edge is drawn only at the end.
    assert_ne!(at(&decoded[9], 8.25, 3.9), rgb(Ink::Free.rgb()));
    assert_eq!(at(&decoded[0], 8.25, 3.9), rgb(Ink::Free.rgb()));
}

#[test]
fn trajectory_shows_known_walls_only() {
    let scene = GridScene::from_ascii("......\n.##...\n......").unwrap();
    let steps: Vec<TrajectoryStep> = (0..6)
        .map(|x| TrajectoryStep {
            robot: (f64::from(x) + 0.5, 0.5),
            known_cells: if x >= 3 { vec![7, 8] } else { vec![7] },
            plan: vec![(f64::from(x) + 0.5, 0.5), (5.5, 0.5), (5.5, 2.5)],
            ..TrajectoryStep::default()
        })
        .collect();
    let opts = GifOptions { hide_walls: true, max_side_px: 60, frames: 60, ..GifOptions::default() };
    let frames = trajectory_frames(&scene.clone().into(), &steps, Some((5.5, 2.5)), &opts).unwrap();
    let bytes = encode_gif(&scene.into(), &frames, &opts).unwrap();
    let (w, _, decoded, delays) = composite_frames(&bytes);
    assert_eq!(decoded.len(), 6);
    assert_eq!(delays[5], opts.final_delay_cs);
    let cell = |f: &Vec<[u8; 4]>, x: usize, y: usize| f[(y * 10 + 1) * usize::from(w) + x * 10 + 1];
    assert_eq!(cell(&decoded[0], 1, 1), rgb(Ink::Wall.rgb()));
    assert_eq!(cell(&decoded[0], 2, 1), rgb(Ink::HiddenWall.rgb()));
    assert_eq!(cell(&decoded[4], 2, 1), rgb(Ink::Wall.rgb()));
    // The robot moves: at step 0 it is in cell 0, at the end in cell 5.
    let centre = |f: &Vec<[u8; 4]>, x: usize| f[5 * usize::from(w) + x * 10 + 5];
    assert_eq!(centre(&decoded[0], 0), rgb(Ink::Robot.rgb()));
    assert_eq!(centre(&decoded[5], 5), rgb(Ink::Robot.rgb()));
    assert_ne!(centre(&decoded[5], 0), rgb(Ink::Robot.rgb()));
}

#[test]
fn long_trajectories_are_subsampled() {
    let scene = Scene::from(ContinuousScene { min: (0.0, 0.0), max: (100.0, 10.0), obstacles: vec![], y_up: false });
    let steps: Vec<TrajectoryStep> =
        (0..500).map(|i| TrajectoryStep { robot: (f64::from(i) * 0.2, 5.0), ..TrajectoryStep::default() }).collect();
    let frames = trajectory_frames(&scene, &steps, None, &GifOptions { frames: 25, ..GifOptions::default() }).unwrap();
    assert_eq!(frames.len(), 25);
    // The last frame shows the last position.
    let last = steps[499].robot;
    assert!(frames[24].ops.iter().any(|op| matches!(op, DrawOp::Disc { centre, .. } if *centre == last)));
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let scene = GridScene::from_ascii("..\n..").unwrap();
    let out_of_range = Overlay { explored: vec![4], ..Overlay::default() };
    assert!(matches!(
        exploration_gif(&scene, &out_of_range, &GifOptions::default()),
        Err(VizError::IndexOutOfRange { index: 4, len: 4, .. })
    ));
    let nan = Overlay { path: vec![(f64::NAN, 0.0)], ..Overlay::default() };
    assert!(matches!(exploration_gif(&scene, &nan, &GifOptions::default()), Err(VizError::NonFinite { .. })));
    assert!(exploration_gif(&scene, &Overlay::default(), &GifOptions { frames: 0, ..GifOptions::default() }).is_err());
    let continuous = Scene::from(ContinuousScene { min: (0.0, 0.0), max: (1.0, 1.0), obstacles: vec![], y_up: true });
    let cells =
        vec![Frame { reset: false, ops: vec![DrawOp::Cells { cells: vec![0], ink: Ink::Explored }], delay_cs: 1 }];
    assert!(matches!(encode_gif(&continuous, &cells, &GifOptions::default()), Err(VizError::InvalidInput { .. })));
    assert!(encode_gif(&continuous, &[], &GifOptions::default()).is_err());
    let mut broken = scene.clone();
    broken.blocked.pop();
    assert!(matches!(
        exploration_gif(&broken, &Overlay::default(), &GifOptions::default()),
        Err(VizError::LengthMismatch { expected: 4, actual: 3, .. })
    ));
    let wide = GridScene::new(70_000, 1, vec![false; 70_000]).unwrap();
    assert!(matches!(
        exploration_gif(&wide, &Overlay::default(), &GifOptions::default()),
        Err(VizError::ImageTooLarge { .. })
    ));
    assert!(trajectory_frames(&scene.into(), &[], None, &GifOptions::default()).is_err());
    // Points far outside the picture are clipped, not a panic or a hang.
    let far = vec![Frame {
        reset: false,
        ops: vec![DrawOp::Polyline { points: vec![(-1e12, -1e12), (1e12, 3e11)], width_px: 3, ink: Ink::Path }],
        delay_cs: 1,
    }];
    assert!(encode_gif(&continuous, &far, &GifOptions::default()).is_ok());
}

#[test]
fn titles_get_a_band_above_each_panel() {
    let scene = GridScene::from_ascii(&format!("{}\n", ".".repeat(20)).repeat(10)).unwrap();
    let astar = Overlay { title: "A*".into(), explored: vec![0, 1, 2], ..Overlay::default() };
    let dijkstra = Overlay { title: "Dijkstra".into(), explored: (0..50).collect(), ..Overlay::default() };
    let opts = GifOptions { max_side_px: 204, gap_px: 4, ..GifOptions::default() };
    let bytes = exploration_gif_side_by_side(&[(&scene, &astar), (&scene, &dijkstra)], &opts).unwrap();
    let (w, h, frames, _) = composite_frames(&bytes);
    // Two 20-cell panels at 5 px per cell, a 4 px gap, an 18 px title band.
    assert_eq!((w, h), (204, 18 + 50));
    let band_dark = |left: usize, width: usize| {
        (0..18)
            .flat_map(|y| (left..left + width).map(move |x| (x, y)))
            .filter(|&(x, y)| frames[0][y * 204 + x] == rgb(Ink::Wall.rgb()))
            .count()
    };
    let (left_text, right_text) = (band_dark(0, 100), band_dark(104, 100));
    assert!(left_text > 5 && right_text > left_text, "{left_text} {right_text}");
    // The map starts below the band: cell 0 of the right panel is explored at frame 0.
    assert_ne!(frames[0][(18 + 2) * 204 + 104 + 2], rgb(Ink::Free.rgb()));
    // Explicit titles win over the overlays' titles; no titles at all means no band.
    let untitled = Overlay { title: String::new(), ..astar.clone() };
    let one = exploration_gif(&scene, &untitled, &opts).unwrap();
    assert_eq!(::gif::DecodeOptions::new().read_info(&one[..]).unwrap().height(), 100);
    let titled = GifOptions { titles: vec!["x".into()], ..opts.clone() };
    let one = exploration_gif(&scene, &untitled, &titled).unwrap();
    assert_eq!(::gif::DecodeOptions::new().read_info(&one[..]).unwrap().height(), 100 + 18);
}
