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
    let mut totals = [0usize; 4];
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
    let [dstar, lite, lpa, astar] = totals;
    eprintln!(
        "{problems} problems: expanded dstar {dstar}, dstar-lite {lite}, lpa-star {lpa}, astar-replan {astar}; astar/dstar-lite = {:.2}",
        astar as f64 / lite as f64
    );
    assert!(5 * lite <= astar);
}
