//! The map_server fixtures in `fixtures/ros/`, generated here: a 60 × 40 room with walls and
//! an unknown door, as a block-style YAML + 8-bit PGM pair and as a flow-style YAML + RGBA
//! PNG pair (walls black or dark blue, unknown space transparent white, as Nav2 reads alpha).
//! The test fails when the committed files differ from what this generator writes; run it
//! with `PP_BLESS_FIXTURES=1` to rewrite them.

use std::path::{Path, PathBuf};

use pp_grid::ros::{ImageChannels, MapImage, Pgm, RosReadOptions, parse_png, read_ros_map_full, write_pgm, write_png};
use pp_grid::{Cell2, Grid2};

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Kind {
    Free,
    Wall,
    /// A wall drawn dark blue `(0, 0, 90)` in the PNG: with its opaque alpha averaged in,
    /// shade (90 + 255) / 1020 = 0.34, occupancy 0.66 > 0.65, occupied.
    BlueWall,
    Unknown,
}

const W: u32 = 60;
const H: u32 = 40;

/// The room: a border; a wall at x = 20 from the top down to y = 30 (gap below); a wall at
/// x = 40 from y = 10 down (gap above) with an unknown door at y = 20..=24; an unknown
/// patch in the bottom-right corner.
fn layout(x: u32, y: u32) -> Kind {
    if x == 0 || y == 0 || x == W - 1 || y == H - 1 {
        Kind::Wall
    } else if x == 20 && y <= 30 {
        Kind::BlueWall
    } else if x == 40 && (20..=24).contains(&y) {
        Kind::Unknown
    } else if x == 40 && 10 <= y {
        Kind::Wall
    } else if (46..=56).contains(&x) && (31..=37).contains(&y) {
        Kind::Unknown
    } else {
        Kind::Free
    }
}

fn kinds() -> impl Iterator<Item = Kind> {
    (0..H).flat_map(|y| (0..W).map(move |x| layout(x, y)))
}

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/ros")
}

const BLOCK_YAML: &str = "\
# pp test fixture (crates/pp-grid/tests/ros_fixtures.rs): a 60 x 40 map_server map,
# YAML in block style. 254 free, 0 occupied, 205 unknown, as map_saver writes them.
image: block_pgm.pgm
mode: trinary
resolution: 0.05
origin:
  - -1.5
  - 0.5
  - 0
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
";

const FLOW_YAML: &str = "\
# pp test fixture (crates/pp-grid/tests/ros_fixtures.rs): the same map as block_pgm,
# as one flow mapping, with an RGBA PNG: walls black or dark blue, unknown transparent white.
{image: \"flow_png.png\", resolution: 0.1, origin: [2.0, -1.0, 0.0],
 negate: false, occupied_thresh: 0.65, free_thresh: 0.196, mode: trinary}
";

fn pgm_bytes() -> Vec<u8> {
    let samples = kinds()
        .map(|k| match k {
            Kind::Free => 254,
            Kind::Wall | Kind::BlueWall => 0,
            Kind::Unknown => 205,
        })
        .collect();
    write_pgm(&Pgm { width: W, height: H, maxval: 255, samples })
}

fn png_bytes() -> Vec<u8> {
    let samples = kinds()
        .flat_map(|k| match k {
            Kind::Free => [255, 255, 255, 255],
            Kind::Wall => [0, 0, 0, 255],
            Kind::BlueWall => [0, 0, 90, 255],
            Kind::Unknown => [255, 255, 255, 0],
        })
        .collect();
    write_png(&MapImage { width: W, height: H, channels: ImageChannels::Rgba, maxval: 255, samples }).unwrap()
}

#[test]
fn fixtures_are_what_the_generator_writes() {
    let files: [(&str, Vec<u8>); 4] = [
        ("block_pgm.yaml", BLOCK_YAML.as_bytes().to_vec()),
        ("block_pgm.pgm", pgm_bytes()),
        ("flow_png.yaml", FLOW_YAML.as_bytes().to_vec()),
        ("flow_png.png", png_bytes()),
    ];
    let bless = std::env::var_os("PP_BLESS_FIXTURES").is_some();
    for (name, bytes) in files {
        let path = fixtures().join(name);
        if bless {
            std::fs::write(&path, &bytes).unwrap();
        }
        let committed = std::fs::read(&path).unwrap_or_default();
        // PNG: the pixels, not the bytes (another png version may compress differently).
        let same = if name.ends_with(".png") {
            let limits = pp_grid::GridLimits::DEFAULT;
            parse_png(&committed, &path, limits).ok() == Some(parse_png(&bytes, "generated.png", limits).unwrap())
        } else {
            committed == bytes
        };
        assert!(same, "{} differs from the generator; rerun with PP_BLESS_FIXTURES=1", path.display());
    }
}

#[test]
fn both_fixtures_read_as_the_layout() {
    let open = RosReadOptions { unknown_is_blocked: false, ..RosReadOptions::default() };
    let block = read_ros_map_full(&fixtures().join("block_pgm.yaml"), &open).unwrap();
    let flow = read_ros_map_full(&fixtures().join("flow_png.yaml"), &open).unwrap();
    assert_eq!((block.info.resolution, block.info.origin), (0.05, [-1.5, 0.5, 0.0]));
    assert_eq!((flow.info.resolution, flow.info.origin), (0.1, [2.0, -1.0, 0.0]));
    let expected_blocked: Vec<bool> = kinds().map(|k| matches!(k, Kind::Wall | Kind::BlueWall)).collect();
    let expected_unknown: Vec<bool> = kinds().map(|k| k == Kind::Unknown).collect();
    for m in [&block, &flow] {
        assert_eq!((m.grid.width(), m.grid.height()), (W, H));
        let blocked: Vec<bool> = (0..m.grid.n_cells()).map(|i| m.grid.is_blocked_index(i)).collect();
        assert_eq!(blocked, expected_blocked);
        assert_eq!(m.unknown, expected_unknown);
    }
    // With the default options unknown cells are blocked too; the mask is the same.
    let closed = read_ros_map_full(&fixtures().join("flow_png.yaml"), &RosReadOptions::default()).unwrap();
    assert_eq!(closed.unknown, expected_unknown);
    let mut both = Grid2::new(W, H).unwrap();
    for (i, (&b, &u)) in expected_blocked.iter().zip(&expected_unknown).enumerate() {
        both.set_blocked(both.cell(i), b || u);
    }
    assert_eq!(closed.grid, both);
    assert!(closed.grid.is_blocked(Cell2::new(40, 22)) && !block.grid.is_blocked(Cell2::new(40, 22)));
}
