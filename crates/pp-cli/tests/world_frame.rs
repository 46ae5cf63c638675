//! `pp plan` in metres on ROS map_server maps (YAML + PGM, block and flow YAML styles) and
//! bare images gives the path the cell form gives, converted.
//!
//! They exercise the world frame of the facade's grid loader (`MapSpec::frame`, `image`,
//! `resolution`, `origin`, `Report::path_m`, `Report::length_m`) through the binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use pp_facade::grid::Cell2;
use pp_facade::grid::ros::read_ros_map;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path)
}

fn pp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pp")).args(args).output().expect("run pp")
}

/// The one run record of a `pp plan … --format jsonl`.
fn record(args: &[&str]) -> serde_json::Map<String, serde_json::Value> {
    let mut all = args.to_vec();
    all.extend(["--format", "jsonl"]);
    let out = pp(&all);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let o = serde_json::from_str(lines.next().unwrap()).unwrap();
    assert!(lines.next().is_none());
    o
}

fn points(o: &serde_json::Map<String, serde_json::Value>, key: &str) -> Vec<Vec<f64>> {
    serde_json::from_value(o[key].clone()).unwrap_or_else(|e| panic!("{key}: {e}"))
}

#[test]
fn metres_on_ros_maps_and_images_give_the_cell_path_converted() {
    let yaml = repo("fixtures/scenarios/room.yaml");
    let (_, info) = read_ros_map(&yaml).unwrap();
    let (start, goal) = (Cell2::new(5, 15), Cell2::new(35, 20));
    let (sx, sy) = info.cell_to_world(start);
    let (gx, gy) = info.cell_to_world(goal);
    let radius_m = 1.5 * info.resolution;
    let (from, to, radius) = (format!("{sx},{sy}"), format!("{gx},{gy}"), radius_m.to_string());
    let yaml_s = yaml.display().to_string();
    let cells = record(&["plan", &yaml_s, "--frame", "cells", "--from", "5,15", "--to", "35,20", "--radius", "1.5"]);
    // The default frame of a ROS map is the world frame.
    let world = record(&["plan", &yaml_s, "--from", &from, "--to", &to, "--radius", &radius]);
    assert_eq!(cells["solved"], true);
    assert_eq!(points(&cells, "path_cells"), points(&world, "path_cells"));
    let path_m = points(&world, "path_m");
    for (c, m) in points(&world, "path_cells").iter().zip(&path_m) {
        let (x, y) = info.cell_to_world(Cell2::new(c[0] as u32, c[1] as u32));
        assert!((x - m[0]).abs() < 1e-9 && (y - m[1]).abs() < 1e-9, "{c:?} -> {m:?}, expected ({x}, {y})");
    }
    let (lc, lm) = (world["length_cells"].as_f64().unwrap(), world["length_m"].as_f64().unwrap());
    assert!((lc * info.resolution - lm).abs() < 1e-9, "{lc} cells, {lm} m");
    assert_eq!(points(&cells, "path_m"), path_m, "the cell form reports metres too");
    // The same map as block-style and flow-style YAML beside a copy of the image.
    let dir = std::env::temp_dir().join(format!("pp-cli-world-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(repo("fixtures/scenarios/room.pgm"), dir.join("room.pgm")).unwrap();
    let block = "# block style\nimage: room.pgm\nresolution: 0.05\norigin:\n  - -1.0\n  - -0.75\n  - 0.0\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let flow = "{image: room.pgm, resolution: 0.05, origin: [-1.0, -0.75, 0.0], negate: 0, occupied_thresh: 0.65, free_thresh: 0.196}\n";
    for (name, text) in [("block.yaml", block), ("flow.yaml", flow)] {
        std::fs::write(dir.join(name), text).unwrap();
        let file = dir.join(name).display().to_string();
        let other = record(&["plan", &file, "--from", &from, "--to", &to, "--radius", &radius]);
        assert_eq!(points(&other, "path_m"), path_m, "{name}");
    }
    // The bare image, given the YAML's resolution and origin: cells by default, metres on
    // request.
    let pgm = dir.join("room.pgm").display().to_string();
    let image = record(&[
        "plan",
        &pgm,
        "--resolution",
        "0.05",
        "--origin",
        "-1,-0.75",
        "--from",
        "5,15",
        "--to",
        "35,20",
        "--radius",
        "1.5",
    ]);
    assert_eq!(points(&image, "path_cells"), points(&cells, "path_cells"));
    let image_m = record(&[
        "plan",
        &pgm,
        "--resolution",
        "0.05",
        "--origin",
        "-1,-0.75",
        "--frame",
        "world",
        "--from",
        &from,
        "--to",
        &to,
        "--radius",
        &radius,
    ]);
    assert_eq!(points(&image_m, "path_m"), path_m);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_world_frame_on_a_map_without_resolution_is_bad_input() {
    // A world frame needs a resolution: a status-2 error naming the map file, never a panic.
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/small.map");
    let map = map.display().to_string();
    let out = pp(&["plan", &map, "--frame", "world", "--from", "0.5,0.5", "--to", "3.5,0.5"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("small.map") && !err.contains("panicked"), "{err}");
}
