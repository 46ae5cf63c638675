//! ROS map_server fixtures: a P5 room with unknown cells, a negated P2 image with
//! comments, a 16-bit scale-mode image, broken files, and write/read round trips.

use pp_grid::ros::{RosMapInfo, RosReadOptions, read_ros_map, read_ros_map_with, write_ros_map};
use pp_grid::{Cell2, Grid2, GridError};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

const UNKNOWN_FREE: RosReadOptions =
    RosReadOptions { unknown_is_blocked: false, max_cost: 100, limits: pp_grid::GridLimits::DEFAULT };

#[test]
fn room_p5_trinary_with_unknown_cells() {
    let (grid, info) = read_ros_map(&data("ros_room.yaml")).unwrap();
    assert_eq!(info, RosMapInfo { resolution: 0.05, origin: [-0.2, -0.1, 0.0], width: 8, height: 5 });
    insta::assert_snapshot!("ros_room_unknown_blocked", grid.to_ascii());
    let (open, _) = read_ros_map_with(&data("ros_room.yaml"), &UNKNOWN_FREE).unwrap();
    // 254 is free (p = 0.004), 0 is occupied (p = 1), 205 is unknown (p = 0.196, not < 0.196).
    assert_eq!(open.to_ascii(), "########\n#......#\n#.#....#\n#......#\n########\n");
    assert_eq!(grid.n_blocked(), open.n_blocked() + 3);
}

#[test]
fn ascii_p2_negated_with_comments() {
    let (grid, info) = read_ros_map(&data("ros_ascii.yaml")).unwrap();
    assert_eq!((info.width, info.height), (4, 3));
    // negate: p = v / 15, so 15 is occupied, 0 free, 8 (p = 0.53) unknown.
    assert_eq!(grid.to_ascii(), "..#.\n.##.\n...#\n");
    let (open, _) = read_ros_map_with(&data("ros_ascii.yaml"), &UNKNOWN_FREE).unwrap();
    assert_eq!(open.to_ascii(), "..#.\n..#.\n...#\n");
}

#[test]
fn sixteen_bit_scale_mode_gives_costs() {
    let (grid, _) = read_ros_map(&data("ros_scale16.yaml")).unwrap();
    // Samples [1000, 500, 0; 700, 300, 1000] of maxval 1000: p = (1000 − v) / 1000.
    let cost = |v: f64| {
        let p = (1000.0 - v) / 1000.0;
        let o = 99.0 * (p - 0.196) / (0.65 - 0.196);
        1 + (99.0 * o / 100.0).round() as u8
    };
    assert_eq!(grid.cost(Cell2::new(0, 0)), 1);
    assert_eq!(grid.cost(Cell2::new(1, 0)), cost(500.0));
    assert_eq!(grid.cost(Cell2::new(0, 1)), cost(700.0));
    assert!(grid.is_blocked(Cell2::new(2, 0)) && grid.is_blocked(Cell2::new(1, 1)));
    assert_eq!(grid.cost(Cell2::new(2, 1)), 1);
    assert_eq!((cost(500.0), cost(700.0)), (67, 23));
}

#[test]
fn world_and_cell_round_trip_on_the_room() {
    let (grid, info) = read_ros_map(&data("ros_room.yaml")).unwrap();
    let (x, y) = info.cell_to_world(Cell2::new(0, 4));
    assert!((x - (-0.175)).abs() < 1e-12 && (y - (-0.075)).abs() < 1e-12, "bottom-left cell centre {x} {y}");
    for i in 0..grid.n_cells() {
        let c = grid.cell(i);
        let (x, y) = info.cell_to_world(c);
        assert_eq!(info.world_to_cell(x, y), Some(c));
        // Points just inside the cell's corners map to it as well.
        for (dx, dy) in [(-0.024, -0.024), (0.024, 0.024), (-0.024, 0.024)] {
            assert_eq!(info.world_to_cell(x + dx, y + dy), Some(c));
        }
    }
    assert_eq!(info.world_to_cell(-0.21, 0.0), None);
    assert_eq!(info.world_to_cell(0.0, 0.151), None);
}

#[test]
fn write_then_read_round_trips() {
    let grid = Grid2::from_ascii("#....\n..#..\n....#\n").unwrap();
    let info = RosMapInfo { resolution: 0.25, origin: [3.0, -4.5, 0.5], width: 5, height: 3 };
    let dir = std::env::temp_dir().join(format!("pp_grid_ros_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let yaml = dir.join("saved.yaml");
    write_ros_map(&grid, &info, &yaml).unwrap();
    assert!(dir.join("saved.pgm").is_file());
    assert_eq!(read_ros_map(&yaml).unwrap(), (grid.clone(), info));
    let wrong = RosMapInfo { width: 4, ..info };
    assert!(matches!(write_ros_map(&grid, &wrong, &yaml), Err(GridError::BadParameter { .. })));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn broken_files_name_file_and_line() {
    let e = read_ros_map(&data("ros_bad_origin.yaml")).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:3: `origin`: expected 3 numbers `[x, y, yaw]`, found 2 \"[-0.2, -0.1]\"",
            data("ros_bad_origin.yaml").display()
        )
    );
    let e = read_ros_map(&data("ros_missing_image.yaml")).unwrap_err();
    assert!(matches!(&e, GridError::Io { file, .. } if file == &data("no_such_image.pgm")), "{e:?}");
    let e = read_ros_map(&data("no_such.yaml")).unwrap_err();
    assert!(matches!(&e, GridError::Io { file, .. } if file == &data("no_such.yaml")), "{e:?}");
    let tiny = RosReadOptions {
        limits: pp_grid::GridLimits { max_cells: 39, ..pp_grid::GridLimits::DEFAULT },
        ..RosReadOptions::default()
    };
    let e = read_ros_map_with(&data("ros_room.yaml"), &tiny).unwrap_err();
    assert!(
        matches!(&e, GridError::LimitExceeded { file, limit: 39, field: "max_cells", .. } if file == &data("ros_room.pgm")),
        "{e:?}"
    );
}
