//! The built `pp` binary run as a process: paths checked against the map as this test
//! reads it (each step one 8-connected move onto a free cell, no corner cut) and against
//! the library's Dijkstra; exit codes 0, 1 and 2; `pp planners`; one schema in three formats.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use pp_cli::record::FIELDS;
use pp_facade::{QuerySpec, RunOptions, Scenario};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path)
}

fn pp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pp")).args(args).output().expect("run pp")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("utf-8")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pp-cli-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A Moving AI map read by this test alone: `free[y][x]` (`.` and `G` are passable ground,
/// `S` swamp too; `@`, `O`, `T`, `W` are not).
fn read_movingai(path: &Path) -> Vec<Vec<bool>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let mut width = 0;
    for line in lines.by_ref() {
        if let Some(w) = line.strip_prefix("width ") {
            width = w.trim().parse().unwrap();
        }
        if line.trim() == "map" {
            break;
        }
    }
    let rows: Vec<Vec<bool>> = lines.map(|l| l.chars().map(|c| matches!(c, '.' | 'G' | 'S')).collect()).collect();
    assert!(rows.iter().all(|r| r.len() == width));
    rows
}

/// Checks a cell path step by step on the map and returns its length.
fn check_path(free: &[Vec<bool>], path: &[Vec<f64>], from: [i64; 2], to: [i64; 2]) -> f64 {
    let cell = |p: &Vec<f64>| -> [i64; 2] {
        assert!(p.len() == 2 && p.iter().all(|c| c.fract() == 0.0), "{p:?} is not a cell");
        [p[0] as i64, p[1] as i64]
    };
    let is_free = |[x, y]: [i64; 2]| {
        0 <= x && 0 <= y && (y as usize) < free.len() && (x as usize) < free[0].len() && free[y as usize][x as usize]
    };
    let cells: Vec<[i64; 2]> = path.iter().map(cell).collect();
    assert_eq!((cells.first(), cells.last()), (Some(&from), Some(&to)));
    assert!(cells.iter().all(|&c| is_free(c)), "a cell of the path is blocked");
    let mut length = 0.0;
    for w in cells.windows(2) {
        let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
        assert!(dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0), "{:?} -> {:?} is not one move", w[0], w[1]);
        if dx != 0 && dy != 0 {
            assert!(is_free([w[0][0] + dx, w[0][1]]) && is_free([w[0][0], w[0][1] + dy]), "{:?} cuts a corner", w[0]);
            length += std::f64::consts::SQRT_2;
        } else {
            length += 1.0;
        }
    }
    length
}

/// Dijkstra's optimal length from the library, on the map as the facade reads it.
fn dijkstra(map: &Path, from: [i64; 2], to: [i64; 2]) -> f64 {
    let q =
        QuerySpec { start: from.map(|c| c as f64).to_vec(), goal: to.map(|c| c as f64).to_vec(), goal_tolerance: None };
    let s = Scenario::from_map_file(map, vec![q]).unwrap();
    let r = pp_facade::run(&s, 0, "dijkstra", &RunOptions::default()).unwrap();
    assert!(r.solved);
    r.path_length
}

fn jsonl(text: &str) -> Vec<serde_json::Map<String, serde_json::Value>> {
    text.lines().map(|l| serde_json::from_str(l).expect("a JSON object per line")).collect()
}

fn path_of(o: &serde_json::Map<String, serde_json::Value>) -> Vec<Vec<f64>> {
    serde_json::from_value(o["path_cells"].clone()).expect("a cell path")
}

/// A map, a start, a goal and the planners to run.
type Case<'a> = (&'a Path, [i64; 2], [i64; 2], &'a [&'a str]);

#[test]
fn paths_on_moving_ai_maps_are_valid_moves_of_dijkstras_length() {
    let small = data("small.map");
    let city = repo("fixtures/city250.map");
    let cases: [Case<'_>; 4] = [
        (&small, [0, 0], [15, 9], &["astar", "jps", "dijkstra", "bidirectional-astar"]),
        (&small, [6, 2], [10, 5], &["astar", "jps"]),
        (&small, [15, 0], [0, 9], &["astar"]),
        (&city, [5, 3], [249, 246], &["astar", "jps"]),
    ];
    for (map, from, to, algorithms) in cases {
        let free = read_movingai(map);
        let optimum = dijkstra(map, from, to);
        let mut args = vec!["plan".to_owned(), map.display().to_string()];
        args.extend([
            "--from".into(),
            format!("{},{}", from[0], from[1]),
            "--to".into(),
            format!("{},{}", to[0], to[1]),
        ]);
        for a in algorithms {
            args.extend(["--algorithm".to_owned(), (*a).to_owned()]);
        }
        args.extend(["--format".into(), "jsonl".into()]);
        let out = pp(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
        let records = jsonl(&stdout(&out));
        assert_eq!(records.len(), algorithms.len(), "one run each, no summaries");
        for (o, a) in records.iter().zip(algorithms) {
            assert_eq!((o["algorithm"].as_str(), o["solved"].as_bool()), (Some(*a), Some(true)));
            let length = check_path(&free, &path_of(o), from, to);
            assert!((length - optimum).abs() < 1e-6, "{a} {from:?}->{to:?}: {length} against Dijkstra's {optimum}");
            let reported = o["length_cells"].as_f64().unwrap();
            assert!((reported - length).abs() < 1e-6 && (o["cost"].as_f64().unwrap() - optimum).abs() < 1e-6);
            assert!((o["ratio_to_optimal"].as_f64().unwrap() - 1.0).abs() < 1e-9);
            assert_eq!(o["nodes_in_path"].as_u64(), Some(path_of(o).len() as u64));
            assert!(o["length_m"].is_null() && o["path_m"].is_null(), "a Moving AI map has no metres");
        }
    }
    // The checker fails a path that cuts a corner: (1,1)->(2,0) past the wall at (2,1).
    let cut = std::panic::catch_unwind(|| {
        check_path(&read_movingai(&small), &[vec![1.0, 1.0], vec![2.0, 0.0]], [1, 1], [2, 0])
    });
    assert!(cut.is_err());
}

#[test]
fn exit_codes_no_path_bad_map_and_off_map_start() {
    let small = data("small.map");
    let map = small.display().to_string();
    // The goal is free but walled in.
    let out = pp(&["plan", &map, "--from", "0,0", "--to", "13,4", "--format", "jsonl"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let records = jsonl(&stdout(&out));
    assert_eq!(records[0]["solved"], false);
    assert!(records[0]["length_cells"].is_null() && records[0]["path_cells"].is_null());
    // One of two queries unsolved is still exit 1; `pp compare` exits 1 only when no
    // planner solves a query.
    let out = pp(&["compare", &map, "--from", "0,0", "--to", "13,4", "--algorithm", "astar", "--algorithm", "bfs"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let out = pp(&["compare", &map, "--from", "0,0", "--to", "15,9", "--algorithm", "astar", "--algorithm", "dfs"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // A malformed map: the message names the file and the line.
    let dir = scratch("bad");
    let bad = dir.join("bad.map");
    std::fs::write(&bad, "type octile\nheight 3\nwidth 4\nmap\n....\n..\n....\n").unwrap();
    let out = pp(&["plan", bad.to_str().unwrap(), "--from", "0,0", "--to", "1,1"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains(&format!("{}:6:", bad.display())) && err.contains("row has 2 cells"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // A start off the map, a blocked goal, a bad coordinate, a missing goal, an unknown
    // planner, an unreadable file: status 2 with the reason.
    for (args, needle) in [
        (vec!["--from", "20,0", "--to", "1,1"], "start [20, 0] is outside the grid"),
        (vec!["--from", "0,0", "--to", "2,1"], "goal [2, 1] is blocked"),
        (vec!["--from", "0;0", "--to", "1,1"], "--from \"0;0\""),
        (vec!["--from", "0,0"], "--from needs --to"),
        (vec!["--from", "0,0", "--to", "1,1", "--algorithm", "a-star"], "unknown algorithm `a-star`"),
        (vec!["--from", "0,0", "--to", "1,1", "--algorithm", "rrt-connect", "--repeat", "0"], "--repeat"),
    ] {
        let mut all = vec!["plan", map.as_str()];
        all.extend(&args);
        let out = pp(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
        assert!(stdout(&out).is_empty());
    }
    let out = pp(&["plan", dir.join("missing.map").to_str().unwrap(), "--from", "0,0", "--to", "1,1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("missing.map"), "{}", stderr(&out));
    // A usage error is clap's status 2 too.
    assert_eq!(pp(&["plan", &map, "--format", "ompl"]).status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn planners_lists_every_registered_planner_with_its_parameters() {
    let out = pp(&["planners", "--format", "jsonl"]);
    assert_eq!(out.status.code(), Some(0));
    let listed = jsonl(&stdout(&out));
    let registry = pp_facade::planners();
    assert_eq!(listed.len(), registry.len());
    for (o, p) in listed.iter().zip(&registry) {
        assert_eq!(o["name"], p.name);
        assert_eq!(o["optimal"], p.optimal);
        let spaces: Vec<&str> = o["spaces"].as_array().unwrap().iter().map(|s| s.as_str().unwrap()).collect();
        assert_eq!(spaces, p.applies_to.iter().map(|k| k.name()).collect::<Vec<_>>());
        let params = o["params"].as_array().unwrap();
        assert_eq!(params.len(), p.params.len());
        for (j, d) in params.iter().zip(p.params) {
            assert_eq!((j["key"].as_str(), j["default"].as_str()), (Some(d.key), Some(d.default)));
        }
    }
    let table = stdout(&pp(&["planners"]));
    for p in &registry {
        assert!(table.lines().any(|l| l.split_whitespace().next() == Some(p.name)), "{} missing", p.name);
    }
    assert!(table.contains("weight = 1.5"), "{table}");
}

#[test]
fn the_three_formats_carry_the_same_field_names_and_records() {
    let map = data("small.map").display().to_string();
    let base = ["plan", &map, "--from", "0,0", "--to", "15,9", "--algorithm", "astar", "--algorithm", "rrt-connect"];
    let run = |format: &str| {
        let mut args = base.to_vec();
        args.extend(["--repeat", "2", "--seed", "5", "--format", format]);
        let out = pp(&args);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        stdout(&out)
    };
    let (j, c, t) = (run("jsonl"), run("csv"), run("table"));
    let records = jsonl(&j);
    // Two planners × two runs, then a median and a mean per planner for the query and for
    // the scenario.
    assert_eq!(records.len(), 4 + 4 + 4);
    for o in &records {
        let mut keys: Vec<&str> = o.keys().map(String::as_str).collect();
        let mut want = FIELDS.to_vec();
        keys.sort_unstable();
        want.sort_unstable();
        assert_eq!(keys, want);
    }
    let runs: Vec<_> = records.iter().filter(|o| o["kind"] == "run").collect();
    assert_eq!(runs.iter().map(|o| o["seed"].as_u64().unwrap()).collect::<Vec<_>>(), [5, 6, 5, 6]);
    assert_eq!(runs.iter().map(|o| o["run"].as_u64().unwrap()).collect::<Vec<_>>(), [0, 1, 0, 1]);
    let summaries: Vec<_> = records.iter().filter(|o| o["kind"] == "summary").collect();
    assert!(summaries.iter().all(|o| o["seed"].is_null() && o["solved"].is_null() && o["n_runs"].as_u64() == Some(2)));
    // CSV: the same header, a line per record, null as an empty cell.
    let header: Vec<&str> = c.lines().next().unwrap().split(',').collect();
    assert_eq!(header, FIELDS);
    assert_eq!(c.lines().count(), 1 + records.len());
    let statistic = FIELDS.iter().position(|f| *f == "statistic").unwrap();
    assert_eq!(c.lines().nth(1).unwrap().split(',').nth(statistic), Some(""), "a run has no statistic");
    // The table: every column is a field name, a line per record.
    let header_lines: Vec<&str> = t.lines().filter(|l| l.starts_with("algorithm ")).collect();
    assert_eq!(header_lines.len(), 3, "{t}");
    for h in &header_lines {
        for name in h.split_whitespace() {
            assert!(FIELDS.contains(&name), "table column {name} is not a field");
        }
    }
    for name in ["time_us", "nodes_explored", "nodes_in_path", "length_cells", "ratio_to_optimal", "solved"] {
        assert!(header_lines[0].split_whitespace().any(|h| h == name), "{name} missing: {}", header_lines[0]);
    }
    let body = t.lines().filter(|l| l.starts_with("astar") || l.starts_with("rrt-connect")).count();
    assert_eq!(body, records.len(), "{t}");
}

#[test]
fn scenario_files_voxel_maps_and_pictures() {
    let voxel = repo("fixtures/scenarios/voxel.toml").display().to_string();
    let out = pp(&["plan", &voxel, "--format", "jsonl"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let records = jsonl(&stdout(&out));
    assert_eq!(records.iter().filter(|o| o["kind"] == "run").count(), 2, "two queries, A* by default");
    assert!(records.iter().all(|o| o["algorithm"] == "astar" && o["space"] == "voxel"));
    assert_eq!(path_of(&records[0])[0], [1.0, 1.0, 1.0]);
    // --from/--to replace a scenario's queries; X,Y,Z on voxel maps, bare or in a scenario.
    let map = repo("fixtures/scenarios/wall_hole.3dmap").display().to_string();
    for file in [&voxel, &map] {
        let out = pp(&["plan", file, "--from", "0,0,0", "--to", "11,7,5", "--format", "jsonl"]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let records = jsonl(&stdout(&out));
        assert_eq!(records.len(), 1);
        assert_eq!(path_of(&records[0]).last().unwrap(), &[11.0, 7.0, 5.0]);
    }
    // A continuous world: rrt-connect by default, lengths in metres.
    let wall = repo("fixtures/scenarios/wall_gap.toml").display().to_string();
    let out = pp(&["plan", &wall, "--format", "jsonl", "--seed", "3"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let o = &jsonl(&stdout(&out))[0];
    assert_eq!((o["algorithm"].as_str(), o["seed"].as_u64()), (Some("rrt-connect"), Some(3)));
    assert!(o["length_m"].is_number() && o["length_cells"].is_null() && o["path_m"].is_array());
    // Pictures, the index and the reports with --out.
    let dir = scratch("out");
    let out = pp(&["compare", &voxel, "--algorithm", "astar", "--algorithm", "bfs", "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    for file in ["index.html", "report.md", "report.csv", "report.json", "query0_astar_top.svg", "query1_bfs_side.svg"]
    {
        assert!(dir.join(file).exists(), "{file} not written");
    }
    let json: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(json.len(), 4 + 4, "4 runs, a median and a mean per planner over the scenario");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn pictures_of_a_ros_map_shade_unknown_space_and_carry_a_metre_scale_bar() {
    // fixtures/ros/block_pgm: 60 × 40 cells of 0.05 m with an unknown door at x = 40.
    let scenario = repo("fixtures/ros/room_world.toml").display().to_string();
    let dir = scratch("ros-pictures");
    let out = pp(&["compare", &scenario, "--algorithm", "astar", "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let svg = std::fs::read_to_string(dir.join("query0_astar.svg")).unwrap();
    assert!(svg.contains("<g id=\"unknown\""), "unknown space has its own layer");
    // 3 m wide: the largest 1-2-5 length within a quarter of it (0.75 m) is 50 cm.
    let label = svg.split("id=\"scale-label\"").nth(1).and_then(|t| t.split('>').nth(1)).unwrap_or_default();
    assert!(label.starts_with("50 cm<"), "scale label {label:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
