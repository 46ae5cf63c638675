//! Every example scenario of `fixtures/` loads and plans; malformed scenarios are typed
//! errors naming the file and line.

use std::path::{Path, PathBuf};

use pp_facade::{FacadeError, RunOptions, Scenario, Space};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name)
}

/// Runs every grid planner on every query; the optimal ones must agree with Dijkstra.
fn check_grid(file: &str) -> Scenario {
    let s = Scenario::load(&fixture(file)).unwrap();
    let Space::Grid(g) = &s.space else { panic!("{file}: expected a grid scenario") };
    for q in 0..g.queries.len() {
        let reference = pp_facade::run(&s, q, "dijkstra", &RunOptions::default()).unwrap();
        assert!(reference.solved, "{file} query {q}");
        for p in pp_facade::planners().iter().filter(|p| p.applies(&s.space)) {
            let r = pp_facade::run(&s, q, p.name, &RunOptions::default()).unwrap();
            if p.optimal && p.family == "graph-search" {
                assert!((r.path_length - reference.path_length).abs() < 1e-9, "{file} {} query {q}", p.name);
            } else if p.name.contains("theta-star") {
                // Any-angle: never longer than the grid-optimal path.
                assert!(r.solved && r.path_length <= reference.path_length + 1e-9, "{file} {} query {q}", p.name);
            } else if p.family == "graph-search" {
                // Complete on a finite grid, at least the optimal cost.
                assert!(r.solved && reference.path_length <= r.path_length + 1e-9, "{file} {} query {q}", p.name);
            }
        }
    }
    s
}

#[test]
fn ascii_file_scenario_with_four_connected_moves() {
    let s = check_grid("scenarios/maze.toml");
    let r = pp_facade::run(&s, 0, "bfs", &RunOptions::default()).unwrap();
    // 4-connected: every step is orthogonal, so the path has length + 1 cells.
    assert_eq!(r.nodes_in_path as f64, r.path_length + 1.0);
}

#[test]
fn inline_map_with_costs_and_parameters() {
    let s = check_grid("scenarios/costs_inline.toml");
    let r = pp_facade::run(&s, 0, "astar", &RunOptions::default()).unwrap();
    // Around the swamp of 9s (2 diagonals + 7 straight steps + 2 diagonals... at cost 1)
    // rather than through it (9 steps at cost 9).
    assert!(r.path_length < 9.0 * 9.0);
    assert!(r.path.iter().all(|c| c[1] == 0.0 || c[1] == 4.0 || c[0] == 0.0 || c[0] == 9.0), "{:?}", r.path);
    // The file's weight reaches weighted A*.
    assert_eq!(s.params["weighted-astar"]["weight"].as_float(), Some(2.0));
}

#[test]
fn ros_map_is_inflated_for_the_robot() {
    let s = check_grid("scenarios/ros_room.toml");
    let Space::Grid(g) = &s.space else { unreachable!() };
    assert_eq!((g.grid.width(), g.grid.height()), (40, 30));
    // Inflation by 1.5 cells blocks more cells than the raw map.
    assert!(g.raw_grid.n_blocked() < g.grid.n_blocked());
    let r = pp_facade::run(&s, 0, "astar", &RunOptions::default()).unwrap();
    // Through the doorway at x = 20, rows 12..=16, which the inflated wall narrows.
    assert!(r.path.iter().any(|c| c[0] == 20.0 && (12.0..=16.0).contains(&c[1])));
}

#[test]
fn city_map_has_the_ten_seed_pairs() {
    let s = Scenario::load(&fixture("city250.toml")).unwrap();
    let Space::Grid(g) = &s.space else { panic!() };
    assert_eq!(g.queries.len(), 10);
    assert_eq!((g.grid.width(), g.grid.height()), (250, 250));
}

#[test]
fn continuous_scenario_loads() {
    let s = Scenario::load(&fixture("scenarios/wall_gap.toml")).unwrap();
    assert_eq!(s.space.kind(), "continuous");
    assert_eq!(s.spec.queries.len(), 1);
}

fn parse_err(text: &str) -> String {
    match Scenario::parse(text, Path::new("bad.toml")) {
        Err(e @ (FacadeError::Scenario { .. } | FacadeError::Grid(_))) => e.to_string(),
        other => panic!("expected a scenario error, got {other:?}"),
    }
}

#[test]
fn malformed_scenarios_name_file_and_line() {
    let map = "[map]\nascii_inline = \"...\\n.#.\\n...\\n\"\n";
    assert_eq!(
        parse_err(&format!("{map}[[query]]\nstart = [0, 0]\ngoal = [1, 1]\n")),
        "bad.toml:5: query 0: goal [1, 1] is blocked"
    );
    assert_eq!(
        parse_err(&format!("{map}[[query]]\nstart = [0, 0]\ngoal = [7, 1]\n")),
        "bad.toml:5: query 0: goal [7, 1] is outside the grid of size [3, 3]"
    );
    assert!(parse_err(&format!("{map}[[query]]\nstart = [0.5, 0]\ngoal = [2, 2]\n")).contains("two integers"));
    assert!(
        parse_err(&format!("{map}movement = \"six\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 2]\n"))
            .starts_with("bad.toml:3:")
    );
    assert!(
        parse_err(&format!("{map}[robot]\nradius = -1.0\n[[query]]\nstart = [0, 0]\ngoal = [2, 2]\n"))
            .contains("radius")
    );
    assert!(parse_err(map).contains("at least one [[query]]"));
    assert!(parse_err("[map]\n[[query]]\nstart = [0, 0]\ngoal = [2, 2]\n").contains("exactly one of"));
    assert!(parse_err("name = 3\n").starts_with("bad.toml:1:"));
    assert!(
        parse_err("[map]\nmovingai = \"missing.map\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 2]\n")
            .contains("missing.map")
    );
    assert!(parse_err("[[query]]\nstart = [0, 0]\ngoal = [2, 2]\n").contains("[map]"));
}

#[test]
fn unknown_planner_and_parameters_are_refused() {
    let s = Scenario::load(&fixture("scenarios/maze.toml")).unwrap();
    let e = pp_facade::run(&s, 0, "a-star", &RunOptions::default()).unwrap_err().to_string();
    assert!(e.contains("unknown algorithm `a-star`") && e.contains("astar"), "{e}");
    let e = pp_facade::run(&s, 5, "astar", &RunOptions::default()).unwrap_err().to_string();
    assert!(e.contains("query 5 does not exist"), "{e}");
    let mut params = std::collections::BTreeMap::new();
    params.insert("astar".to_owned(), toml::from_str::<toml::Table>("heuristic = \"manhatan\"").unwrap());
    let e = pp_facade::run(&s, 0, "astar", &RunOptions { params, ..RunOptions::default() }).unwrap_err().to_string();
    assert!(e.contains("manhatan"), "{e}");
    // A budget that is not a finite duration is refused, not a panic.
    for bad in ["nan", "inf", "-1.0"] {
        let mut params = std::collections::BTreeMap::new();
        params.insert("rrt".to_owned(), toml::from_str::<toml::Table>(&format!("max_time_ms = {bad}")).unwrap());
        let e = pp_facade::run(&s, 0, "rrt", &RunOptions { params, ..RunOptions::default() }).unwrap_err().to_string();
        assert!(e.contains("max_time_ms"), "{e}");
    }
}

#[test]
fn chase_scenarios_run_the_moving_target_planners() {
    let s = Scenario::load(&fixture("scenarios/chase.toml")).unwrap();
    assert_eq!(s.space.kind(), "chase");
    let names: Vec<_> = pp_facade::planners().into_iter().filter(|p| p.applies(&s.space)).map(|p| p.name).collect();
    assert_eq!(names, ["mt-dstar-lite", "astar-replan"]);
    for q in 0..2 {
        let a = pp_facade::run(&s, q, "mt-dstar-lite", &RunOptions::default()).unwrap();
        let b = pp_facade::run(&s, q, "astar-replan", &RunOptions::default()).unwrap();
        // Both catch the slower target, and the robot's path is a walk of legal moves.
        assert!(a.solved && b.solved, "query {q}");
        for r in [&a, &b] {
            for w in r.path.windows(2) {
                assert!((w[1][0] - w[0][0]).abs() <= 1.0 && (w[1][1] - w[0][1]).abs() <= 1.0);
            }
            let Space::Grid(g) = &s.space else { unreachable!() };
            let start = g.queries[q].0;
            assert_eq!(r.path[0], vec![f64::from(start.x), f64::from(start.y)]);
        }
    }
    // A trajectory must start at the query's goal.
    let bad = "[map]\nascii_inline = \"....\\n....\\n\"\n[target]\ntrajectory = [[1, 1], [2, 1]]\n[[query]]\nstart = [0, 0]\ngoal = [3, 1]\n";
    let e = Scenario::parse(bad, Path::new("chase.toml")).unwrap_err().to_string();
    assert!(e.starts_with("chase.toml:4:") && e.contains("must start at the query's goal"), "{e}");
}

/// Whether a 26-connected step between voxels is legal: one voxel apart on each axis and
/// every voxel of the step's bounding box free (the Moving AI voxel rule), checked on the
/// `.3dmap` text itself, not through pp-grid.
fn voxel_step_ok(blocked: &std::collections::HashSet<[i64; 3]>, a: &[f64], b: &[f64]) -> bool {
    let (a, b) = ([a[0] as i64, a[1] as i64, a[2] as i64], [b[0] as i64, b[1] as i64, b[2] as i64]);
    if (0..3).any(|k| (a[k] - b[k]).abs() > 1) || a == b {
        return false;
    }
    let range = |k: usize| a[k].min(b[k])..=a[k].max(b[k]);
    range(0).all(|x| range(1).all(|y| range(2).all(|z| !blocked.contains(&[x, y, z]))))
}

#[test]
fn voxel_scenario_plans_through_the_hole() {
    let s = Scenario::load(&fixture("scenarios/voxel.toml")).unwrap();
    assert_eq!(s.space.kind(), "voxel");
    let text = std::fs::read_to_string(fixture("scenarios/wall_hole.3dmap")).unwrap();
    let blocked: std::collections::HashSet<[i64; 3]> = text
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<i64> = l.split_whitespace().map(|f| f.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let names: Vec<_> = pp_facade::planners().into_iter().filter(|p| p.applies(&s.space)).map(|p| p.name).collect();
    assert!(names.contains(&"astar") && !names.contains(&"jps") && names.contains(&"rrt"), "{names:?}");
    // The grid planners; the sampling planners move a point among the voxels (voxel_sampling.rs).
    let names: Vec<_> = names.into_iter().filter(|n| pp_facade::planner(n).unwrap().family != "sampling").collect();
    for q in 0..2 {
        let reference = pp_facade::run(&s, q, "dijkstra", &RunOptions::default()).unwrap();
        for name in &names {
            let r = pp_facade::run(&s, q, name, &RunOptions::default()).unwrap();
            assert!(r.solved, "{name} query {q}");
            let info = pp_facade::planner(name).unwrap();
            if info.optimal {
                assert!((r.path_length - reference.path_length).abs() < 1e-9, "{name} query {q}");
            }
            let mut length = 0.0;
            for w in r.path.windows(2) {
                assert!(voxel_step_ok(&blocked, &w[0], &w[1]), "{name}: step {:?} -> {:?}", w[0], w[1]);
                length += w[0].iter().zip(&w[1]).map(|(a, b)| (b - a).powi(2)).sum::<f64>().sqrt();
            }
            assert!((length - r.path_length).abs() < 1e-9, "{name}: cost is the path's length");
            // Every path crosses the wall at x = 6 through the hole (y 5..=6, z 3..=4).
            let at_wall: Vec<&Vec<f64>> = r.path.iter().filter(|c| c[0] == 6.0).collect();
            assert!(
                !at_wall.is_empty()
                    && at_wall.iter().all(|c| (5.0..=6.0).contains(&c[1]) && (3.0..=4.0).contains(&c[2]))
            );
        }
    }
    // Errors name the line of the value.
    let bad = format!(
        "[map]\nvoxel = \"{}\"\n[[query]]\nstart = [1, 1]\ngoal = [10, 1, 1]\n",
        fixture("scenarios/wall_hole.3dmap").display()
    );
    assert!(
        parse_err(&bad).starts_with("bad.toml:4: query 0: start [1.0, 1.0] must be three integers"),
        "{}",
        parse_err(&bad)
    );
    let bad = bad.replace("[1, 1]", "[6, 0, 0]");
    assert!(parse_err(&bad).starts_with("bad.toml:4: query 0: start [6, 0, 0] is blocked"), "{}", parse_err(&bad));
}

#[test]
fn continuous_3d_and_arm_scenarios_load_and_plan() {
    let s = Scenario::load(&fixture("scenarios/wall3d.toml")).unwrap();
    let Space::Sphere(w) = &s.space else { panic!("wall3d is a 3D world") };
    assert_eq!((w.queries.len(), w.radius, w.world.obstacles().len()), (1, 0.2, 5));
    let r = pp_facade::run(&s, 0, "rrt-connect", &RunOptions::default()).unwrap();
    assert!(r.solved && r.path[0] == [1.0, 3.0, 3.0] && r.path.last().unwrap() == &[9.0, 3.0, 3.0]);
    let e = pp_facade::run(&s, 0, "astar", &RunOptions::default()).unwrap_err();
    assert!(matches!(e, FacadeError::NotApplicable { .. }), "{e}");
    let a = Scenario::load(&fixture("scenarios/arm5.toml")).unwrap();
    let Space::Arm(arm) = &a.space else { panic!("arm5 is an arm") };
    assert_eq!(arm.arm.n_joints(), 5);
    let r = pp_facade::run(&a, 0, "rrt-connect", &RunOptions::default()).unwrap();
    assert!(r.solved && r.path.iter().all(|q| q.len() == 5 && arm.arm.config_valid(&arm.world, q)));
    // `resolution` is an arm parameter: refused on other spaces, with the line it is on.
    let text =
        "[world]\nbounds = [0, 0, 10, 10]\n[[query]]\nstart = [1, 1]\ngoal = [9, 9]\n[params.rrt]\nresolution = 0.1\n";
    let s = Scenario::parse(text, Path::new("disc.toml")).unwrap();
    let e = pp_facade::run(&s, 0, "rrt", &RunOptions::default()).unwrap_err().to_string();
    assert!(e.starts_with("disc.toml:7: parameter `rrt.resolution`"), "{e}");
}

/// The Moving AI voxel benchmark by path (not copied into the repository): the first rows
/// of `Simple.3dmap.3dscen` through a scenario built from the bare map file.
#[test]
fn movingai_voxel_map_by_path() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/movingai-voxel");
    if !dir.join("Simple.3dmap").is_file() {
        eprintln!("skipped: no Moving AI voxel maps at {}", dir.display());
        return;
    }
    let scen = pp_facade::grid::voxel::read_3dscen(&dir.join("Simple.3dmap.3dscen")).unwrap();
    let rows: Vec<_> = scen.rows.iter().step_by(50).take(10).collect();
    let queries = rows
        .iter()
        .map(|r| pp_facade::QuerySpec {
            start: vec![f64::from(r.start.x), f64::from(r.start.y), f64::from(r.start.z)],
            goal: vec![f64::from(r.goal.x), f64::from(r.goal.y), f64::from(r.goal.z)],
            goal_tolerance: None,
        })
        .collect();
    let s = Scenario::from_map_file(&dir.join("Simple.3dmap"), queries).unwrap();
    assert_eq!(s.space.kind(), "voxel");
    for (q, row) in rows.iter().enumerate() {
        let r = pp_facade::run(&s, q, "astar", &RunOptions::default()).unwrap();
        assert!(row.matches_optimal(r.path_length), "row {q}: {} vs {}", r.path_length, row.optimal);
    }
}

#[test]
fn moving_obstacles_with_non_finite_motion_are_refused_at_their_line() {
    let world = "[world]\nbounds = [0.0, 0.0, 10.0, 10.0]\n";
    let query = "[[query]]\nstart = [1.0, 1.0]\ngoal = [9.0, 9.0]\n";
    for (circle, velocity) in
        [("[5.0, 5.0, 1.0]", "[nan, 0.0]"), ("[5.0, inf, 1.0]", "[0.0, 0.0]"), ("[5.0, 5.0, -1.0]", "[0.0, 0.0]")]
    {
        let text = format!("{world}[[world.moving]]\ncircle = {circle}\nvelocity = {velocity}\n{query}");
        let err = parse_err(&text);
        assert!(err.starts_with("bad.toml:3:") && err.contains("must be finite"), "{err}");
    }
    let fine = format!("{world}[[world.moving]]\ncircle = [5.0, 5.0, 1.0]\nvelocity = [0.5, 0.0]\n{query}");
    assert!(Scenario::parse(&fine, Path::new("ok.toml")).is_ok());
}

#[test]
fn bad_obstacles_are_refused_at_their_own_line() {
    let query = "[[query]]\nstart = [1.0, 1.0]\ngoal = [9.0, 9.0]\n";
    let head = "[world]\nbounds = [0.0, 0.0, 10.0, 10.0]\n";
    // A polygon of more vertices than the limit, after two good rectangles: line 6 holds it.
    let ring: Vec<String> = (0..5000)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 5000.0;
            format!("[{}, {}]", 5.0 + 2.0 * a.cos(), 5.0 + 2.0 * a.sin())
        })
        .collect();
    let text = format!(
        "{head}rects = [\n  [0.5, 0.5, 1.0, 1.0],\n  [8.5, 0.5, 9.0, 1.0],\n]\npolygons = [\n  [{}],\n]\n{query}",
        ring.join(", ")
    );
    let err = parse_err(&text);
    assert!(err.starts_with("bad.toml:8: world: obstacle 2 (polygon) vertex count is 5000"), "{err}");
    // An inverted rectangle: its element's line, not `[world]`'s.
    let err = parse_err(&format!("{head}rects = [\n  [0.5, 0.5, 1.0, 1.0],\n  [3.0, 3.0, 2.0, 4.0],\n]\n{query}"));
    assert!(err.starts_with("bad.toml:5: world: obstacle 1"), "{err}");
    // A negative circle radius.
    let err = parse_err(&format!("{head}circles = [[5.0, 5.0, -1.0]]\n{query}"));
    assert!(err.starts_with("bad.toml:3: world:") && err.contains("-1"), "{err}");
    // Bounds that are empty: the bounds' line.
    let err = parse_err(&format!("[world]\nrects = [[0.5, 0.5, 1.0, 1.0]]\nbounds = [0.0, 0.0, -1.0, 10.0]\n{query}"));
    assert!(err.starts_with("bad.toml:3: "), "{err}");
}

#[test]
fn jps_and_theta_star_name_what_about_the_grid_stops_them() {
    let costs = Scenario::load(&fixture("scenarios/costs_inline.toml")).unwrap();
    for name in ["jps", "theta-star"] {
        let e = pp_facade::run(&costs, 0, name, &RunOptions::default()).unwrap_err().to_string();
        assert!(e.contains("this one has cell costs") && e.contains("(these do: bfs,"), "{e}");
    }
    let four =
        "[map]\nascii_inline = \"....\\n....\\n\"\nmovement = \"four\"\n[[query]]\nstart = [0, 0]\ngoal = [3, 1]\n";
    let s = Scenario::parse(four, Path::new("four.toml")).unwrap();
    let e = pp_facade::run(&s, 0, "jps", &RunOptions::default()).unwrap_err().to_string();
    assert!(e.contains("this one has four-connected moves"), "{e}");
    // A planner of another space says no more than that.
    let e = pp_facade::run(&s, 0, "mt-dstar-lite", &RunOptions::default()).unwrap_err().to_string();
    assert!(e.starts_with("algorithm `mt-dstar-lite` does not apply to grid scenarios (these do:"), "{e}");
}
