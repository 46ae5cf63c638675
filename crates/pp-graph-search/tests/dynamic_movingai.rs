//! Replanning on Moving AI game maps (when `../shared/movingai/dao` is present): 30% of the
//! obstacles unknown, a 5-cell sensor; every planner reaches every goal the true map
//! connects, and D* Lite expands at least 5× fewer nodes in total than repeated A* over the
//! same problems (counts, not times; replanning after every correcting step).

use pp_graph_search::dynamic::{ReplanPolicy, Replanner, SimulationConfig, hide_obstacles, simulate};
use pp_grid::movingai::{read_map, read_scen};
use std::path::PathBuf;

fn dao() -> Option<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/movingai/dao");
    d.is_dir().then_some(d)
}

#[test]
fn dao_maps_reached_and_dstar_lite_expands_less() {
    let Some(dir) = dao() else {
        eprintln!("../shared/movingai/dao not present: nothing to check");
        return;
    };
    let every: usize = std::env::var("PP_REPLAN_EVERY").ok().and_then(|v| v.parse().ok()).unwrap_or(400);
    let mut totals = [0usize; Replanner::ALL.len()];
    let mut problems = 0;
    for name in ["arena2", "den201d", "den312d"] {
        let map = dir.join(format!("{name}.map"));
        let truth = read_map(&map).unwrap();
        let rows = read_scen(&dir.join(format!("{name}.map.scen"))).unwrap();
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let believed = hide_obstacles(&truth, 0.3, &mut || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        })
        .unwrap();
        let config = SimulationConfig { policy: ReplanPolicy::AnyChange, ..SimulationConfig::default() };
        for row in rows.iter().step_by(every) {
            problems += 1;
            for (k, planner) in Replanner::ALL.into_iter().enumerate() {
                let o = simulate(&truth, &believed, row.start, row.goal, planner, &config).unwrap();
                assert!(
                    o.reached,
                    "{name} line {}: {} did not reach {} from {}",
                    row.line,
                    planner.name(),
                    row.goal,
                    row.start
                );
                assert!(row.optimal - row.tolerance <= o.cost_walked, "{name} line {}: walked below optimal", row.line);
                totals[k] += o.expanded_total;
            }
        }
    }
    let [dstar, lite, lpa, astar, grid_astar, ..] = totals;
    eprintln!(
        "{problems} problems: expanded dstar {dstar}, dstar-lite {lite}, lpa-star {lpa}, astar-replan {astar}, grid-astar-replan {grid_astar}; astar/dstar-lite = {:.2}",
        astar as f64 / lite as f64
    );
    assert!(5 * lite <= astar);
}

/// On real maps, where octile k1 ties are everywhere: replaying recorded D* Lite walks, every
/// first search and every repair returns a path that is valid on the robot's belief and
/// exactly as cheap as a fresh A* from the robot's cell (validated against Dijkstra in
/// `properties.rs`).
#[test]
fn dstar_lite_repairs_on_dao_maps_cost_what_a_fresh_astar_costs() {
    use pp_graph_search::dynamic::{CellChange, DStarLite, DynamicGraph, DynamicGrid2};
    use pp_graph_search::{GridGraph2, GridHeuristic, NoTrace, Octile, SearchState, astar};
    use pp_grid::{Cell2, Grid2, Movement2};
    let Some(dir) = dao() else {
        eprintln!("../shared/movingai/dao not present: nothing to check");
        return;
    };
    let every: usize = std::env::var("PP_REPLAN_EVERY").ok().and_then(|v| v.parse().ok()).unwrap_or(150);
    let apply = |grid: &mut Grid2, changes: &[(Cell2, CellChange)]| {
        for &(c, ch) in changes {
            match ch {
                CellChange::Block => grid.set_blocked(c, true),
                CellChange::Free => grid.set_blocked(c, false),
                CellChange::Cost(v) => grid.set_cost(c, v).unwrap(),
            }
        }
    };
    let mut state = SearchState::new();
    let (mut searches, mut repairs) = (0, 0);
    for name in ["den520d", "ost003d", "lak303d"] {
        let truth = read_map(&dir.join(format!("{name}.map"))).unwrap();
        let rows = read_scen(&dir.join(format!("{name}.map.scen"))).unwrap();
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let believed = hide_obstacles(&truth, 0.3, &mut || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        })
        .unwrap();
        let config = SimulationConfig { record: true, ..SimulationConfig::default() };
        for row in rows.iter().step_by(every) {
            let o = simulate(&truth, &believed, row.start, row.goal, Replanner::DStarLite, &config).unwrap();
            let record = o.record.unwrap();
            let mut belief = believed.clone();
            belief.set_blocked(row.start, false);
            belief.set_blocked(row.goal, false);
            apply(&mut belief, &record.initial_discovered);
            let graph = DynamicGrid2::new(belief.clone(), Movement2::EIGHT, Octile).unwrap();
            let mut p = DStarLite::new(graph, row.start, row.goal).unwrap();
            let mut check = |p: &mut DStarLite<DynamicGrid2<Octile>>, belief: &Grid2, at: Cell2, what: &str| {
                let (got, _) = p.compute_path();
                let g = GridGraph2::new(belief, Movement2::EIGHT);
                let targets = [row.goal];
                let h = GridHeuristic::new(&g, Octile, &targets);
                let (want, _) = astar(&g, belief.index(at), &belief.index(row.goal), &h, &mut state, &mut NoTrace);
                match (&got, &want) {
                    (Some(a), Some(b)) => {
                        let sum: f64 = a.nodes.windows(2).map(|w| p.graph().edge_cost(w[0], w[1])).sum();
                        assert!(
                            (sum - a.cost).abs() < 1e-9,
                            "{name} line {} {what}: path does not cost its sum",
                            row.line
                        );
                        assert_eq!(a.nodes.first(), Some(&belief.index(at)));
                        assert!(
                            (a.cost - b.cost).abs() <= 1e-9 * b.cost.max(1.0),
                            "{name} line {} {what}: D* Lite {} but A* {}",
                            row.line,
                            a.cost,
                            b.cost
                        );
                    }
                    (None, None) => {}
                    _ => {
                        panic!("{name} line {} {what}: D* Lite {:?}, A* {:?}", row.line, got.is_some(), want.is_some())
                    }
                }
            };
            check(&mut p, &belief, row.start, "first search");
            searches += 1;
            for (i, s) in record.steps.iter().enumerate() {
                p.set_start(s.position).unwrap();
                apply(&mut belief, &s.discovered);
                if !s.discovered.is_empty() {
                    p.update_cells(&s.discovered).unwrap();
                }
                if s.plan.is_some() {
                    check(&mut p, &belief, s.position, &format!("repair at step {i}"));
                    repairs += 1;
                }
            }
        }
    }
    eprintln!("{searches} first searches and {repairs} repairs matched a fresh A*");
    assert!(0 < repairs, "the sample should replan at least once");
}
