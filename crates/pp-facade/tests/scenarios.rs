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
        "bad.toml:3: query 0: goal [1, 1] is blocked"
    );
    assert_eq!(
        parse_err(&format!("{map}[[query]]\nstart = [0, 0]\ngoal = [7, 1]\n")),
        "bad.toml:3: query 0: goal [7, 1] is outside the grid of size [3, 3]"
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
    assert!(e.starts_with("chase.toml:3:") && e.contains("must start at the query's goal"), "{e}");
}
