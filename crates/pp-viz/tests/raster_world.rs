//! Raster outputs (GIF frames and the still PNG) of world-frame maps: unknown cells in their
//! own shade exactly where the mask says, known walls and free cells elsewhere, explored
//! cells over unknown space, and a scale bar of 10-25% of the map width below the map.

mod common;

use common::{composite_frames, rgb};
use pp_viz::*;
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(16)
}

/// Decodes a PNG into RGBA pixels and its size.
fn decode_png(bytes: &[u8]) -> (usize, usize, Vec<[u8; 4]>) {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().expect("PNG header decodes");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG decodes");
    let channels = info.color_type.samples();
    let pixels = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| if channels == 4 { [p[0], p[1], p[2], p[3]] } else { [p[0], p[1], p[2], 255] })
        .collect();
    (info.width as usize, info.height as usize, pixels)
}

/// Random blocked and unknown masks (overlapping) on a grid up to 30 x 20.
fn world() -> impl Strategy<Value = GridScene> {
    (1u32..=30, 1u32..=20).prop_flat_map(|(w, h)| {
        let n = (w * h) as usize;
        (prop::collection::vec(prop::bool::weighted(0.3), n), prop::collection::vec(prop::bool::weighted(0.3), n))
            .prop_map(move |(blocked, unknown)| GridScene::new(w, h, blocked).unwrap().with_unknown(unknown).unwrap())
    })
}

/// The colour every pixel of cell `i` must have in the base picture.
fn expected(scene: &GridScene, i: usize) -> [u8; 4] {
    let unknown = scene.unknown.as_ref().is_some_and(|u| u[i]);
    rgb(if unknown {
        Ink::Unknown
    } else if scene.blocked[i] {
        Ink::Wall
    } else {
        Ink::Free
    }
    .rgb())
}

/// Checks every pixel of the map area (cells of `cell_px` pixels, map at `top`).
fn check_cells(pixels: &[[u8; 4]], width: usize, top: usize, scene: &GridScene, cell_px: usize, over: &[(usize, Ink)]) {
    for i in 0..scene.n_cells() {
        let (cx, cy) = (i % scene.width as usize, i / scene.width as usize);
        let want = over.iter().find(|(c, _)| *c == i).map_or(expected(scene, i), |(_, ink)| rgb(ink.rgb()));
        for y in cy * cell_px..(cy + 1) * cell_px {
            for x in cx * cell_px..(cx + 1) * cell_px {
                assert_eq!(pixels[(top + y) * width + x], want, "cell {i} pixel ({x}, {y})");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn unknown_shade_exactly_on_unknown_cells(scene in world()) {
        let opts = GifOptions { max_side_px: 90, ..GifOptions::default() };
        let cell_px = (90 / scene.width.max(scene.height)).max(1) as usize;
        // GIF: the first frame is the base picture.
        let gif = exploration_gif(&scene, &Overlay::default(), &opts).unwrap();
        let (w, _, frames, _) = composite_frames(&gif);
        check_cells(&frames[0], usize::from(w), 0, &scene, cell_px, &[]);
        // PNG: the same, and an explored cell (cell 0) painted over whatever it was.
        let overlay = Overlay { explored: vec![0], ..Overlay::default() };
        let (pw, ph, pixels) = decode_png(&render_png(&scene.clone().into(), &overlay, &opts).unwrap());
        prop_assert_eq!((pw, ph), (scene.width as usize * cell_px, scene.height as usize * cell_px));
        check_cells(&pixels, pw, 0, &scene, cell_px, &[(0, Ink::Explored)]);
    }
}

/// Length in pixels of the scale bar: the longest run of wall pixels starting at x = 6 in the
/// band below the map, minus the one-pixel end overlap.
fn bar_length(pixels: &[[u8; 4]], width: usize, band: std::ops::Range<usize>) -> usize {
    let wall = rgb(Ink::Wall.rgb());
    band.map(|y| (6..width).take_while(|&x| pixels[y * width + x] == wall).count()).max().unwrap_or(0).saturating_sub(1)
}

#[test]
fn scale_bar_in_gif_and_png() {
    // 120 cells of 5 cm = 6 m; the bar is 1 m = 20 cells = 100 px at 5 px per cell (16.7%).
    let scene = GridScene::new(120, 40, vec![false; 4800]).unwrap().with_metres_per_cell(0.05).unwrap();
    assert_eq!(scene.scale_bar().unwrap().label(), "1 m");
    let opts = GifOptions { max_side_px: 600, ..GifOptions::default() };
    let gif = exploration_gif(&scene, &Overlay::default(), &opts).unwrap();
    let (w, h, frames, _) = composite_frames(&gif);
    // The map is 600 x 200; a 20 px band below it holds the bar and its label.
    assert_eq!((w, h), (600, 220));
    assert_eq!(bar_length(&frames[0], 600, 200..220), 100);
    // The label is drawn to the right of the bar (dark pixels past x = 112).
    let dark = |p: &[u8; 4]| p[0] < 128;
    let label_pixels =
        (200..220).flat_map(|y| (112..200).map(move |x| y * 600 + x)).filter(|&i| dark(&frames[0][i])).count();
    assert!(label_pixels > 20, "{label_pixels} label pixels");
    let (pw, ph, pixels) = decode_png(&render_png(&scene.clone().into(), &Overlay::default(), &opts).unwrap());
    assert_eq!((pw, ph), (600, 220));
    assert_eq!(bar_length(&pixels, 600, 200..220), 100);
    assert_eq!(pixels[..600 * 220], frames[0][..]);
    // Without metres per cell there is no band.
    let plain = GridScene::new(120, 40, vec![false; 4800]).unwrap();
    let (_, ph, _) = decode_png(&render_png(&plain.into(), &Overlay::default(), &opts).unwrap());
    assert_eq!(ph, 200);
}

#[test]
fn png_of_a_continuous_scene_and_bad_input() {
    let scene: Scene = ContinuousScene {
        min: (0.0, 0.0),
        max: (4.0, 2.0),
        obstacles: vec![Obstacle::Rect { min: (1.0, 0.0), max: (2.0, 1.0) }],
        y_up: true,
    }
    .into();
    let overlay = Overlay { title: "RRT".into(), path: vec![(0.5, 0.5), (3.5, 1.5)], ..Overlay::default() };
    let (w, h, pixels) =
        decode_png(&render_png(&scene, &overlay, &GifOptions { max_side_px: 200, ..GifOptions::default() }).unwrap());
    assert_eq!((w, h), (200, 100 + 18));
    // World (1.5, 0.5) is inside the obstacle: pixel (75, 18 + 75).
    assert_eq!(pixels[(18 + 75) * 200 + 75], rgb(Ink::Wall.rgb()));
    let bad = Overlay { explored: vec![0], ..Overlay::default() };
    assert!(matches!(render_png(&scene, &bad, &GifOptions::default()), Err(VizError::InvalidInput { .. })));
    let missing = std::path::Path::new("/nonexistent-dir/x.png");
    assert!(matches!(write_png(missing, &scene, &overlay, &GifOptions::default()), Err(VizError::Io { .. })));
}
