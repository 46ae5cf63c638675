//! Hybrid A* on the city map's delivery pairs: time, path length and cusps per query, beside
//! the 8-connected grid A* of a point robot on the same query (its length is a lower bound
//! for the car's; its time is the reference the ratio is taken against, same run).
//!
//! `cargo bench -p pp-graph-search --bench hybrid_astar` prints a Markdown table. Not a
//! timed test: nothing is asserted about time. Every returned path is checked here with a
//! dense footprint check (every 0.02 of arc length, no margin) and its end pose against the
//! goal, so a wrong result fails loudly.
//!
//! The car: footprint 2.0 × 1.2 with the rear axle 0.5 from the rear, minimum turning radius
//! 2.5, cells of side 1 (the city's streets are 4 to 6 cells wide). Query poses are the
//! centres of the nearest cells (up to 12 away) at which the footprint fits with 1.0 to spare (on a street, not in an alley it cannot leave; else 0.3), with the first
//! such heading of 0°, 90°, 180°, 270°, 45°, ...; delivery cells sit beside buildings and on
//! the map's edge. Grid A* runs between the same cells.

use std::f64::consts::FRAC_PI_4;
use std::path::PathBuf;
use std::time::Instant;

use pp_geometry::footprint::Footprint;
use pp_geometry::se2::Pose2;
use pp_graph_search::hybrid_astar::{GridOccupancy, HybridAstar, HybridAstarConfig};
use pp_graph_search::{GridAstarMap, GridSearchState, NoTrace, grid_astar};
use pp_grid::{Cell2, Movement2};

fn queries(toml: &str) -> Vec<([u32; 2], [u32; 2])> {
    let parse = |line: &str| -> Option<[u32; 2]> {
        let inner = line.split('[').nth(1)?.split(']').next()?;
        let v: Vec<u32> = inner.split(',').filter_map(|s| s.trim().parse().ok()).collect();
        (v.len() == 2).then(|| [v[0], v[1]])
    };
    let mut out = Vec::new();
    let mut start = None;
    for line in toml.lines().map(str::trim) {
        if line.starts_with("start") {
            start = parse(line);
        } else if line.starts_with("goal")
            && let (Some(s), Some(g)) = (start.take(), parse(line))
        {
            out.push((s, g));
        }
    }
    out
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
    let grid = pp_grid::movingai::read_map(&root.join("city250.map")).expect("fixtures/city250.map");
    let toml = std::fs::read_to_string(root.join("city250.toml")).expect("fixtures/city250.toml");
    let footprint = Footprint::new(2.0, 1.2, 0.5).expect("valid footprint");
    // Variants for measuring: PP_HYBRID_THETA_BINS, PP_HYBRID_MAX_EXPANSIONS, PP_HYBRID_ANALYTIC_RATIO
    // override the defaults.
    let d = HybridAstarConfig::default();
    let env = |name: &str| std::env::var(name).ok();
    let config = HybridAstarConfig {
        footprint,
        min_turning_radius: 2.5,
        theta_bins: env("PP_HYBRID_THETA_BINS").map_or(d.theta_bins, |v| v.parse().expect("PP_HYBRID_THETA_BINS")),
        max_expansions: env("PP_HYBRID_MAX_EXPANSIONS")
            .map_or(d.max_expansions, |v| v.parse().expect("PP_HYBRID_MAX_EXPANSIONS")),
        analytic_ratio: env("PP_HYBRID_ANALYTIC_RATIO")
            .map_or(d.analytic_ratio, |v| v.parse().expect("PP_HYBRID_ANALYTIC_RATIO")),
        ..d
    };
    println!(
        "theta_bins {}, max_expansions {}, analytic_ratio {}\n",
        config.theta_bins, config.max_expansions, config.analytic_ratio
    );
    let occ = GridOccupancy::new(&grid, 1.0);
    // The nearest cell centre (Chebyshev rings up to 12 cells) and the first heading at which
    // the footprint fits: delivery cells sit next to buildings and on the map's edge.
    let fit_with = |c: [u32; 2], spare: f64| {
        (0i64..=12).find_map(|d| {
            let ring = (-d..=d).flat_map(move |dy| (-d..=d).map(move |dx| (dx, dy)));
            ring.filter(|&(dx, dy)| dx.abs().max(dy.abs()) == d).find_map(|(dx, dy)| {
                let (x, y) = (i64::from(c[0]) + dx, i64::from(c[1]) + dy);
                [0, 2, 4, 6, 1, 3, 5, 7].iter().find_map(|&k| {
                    let p = Pose2::new(x as f64 + 0.5, y as f64 + 0.5, f64::from(k) * FRAC_PI_4);
                    footprint.grid_free(&occ, p, spare).then_some(p)
                })
            })
        })
    };
    let fit = |c: [u32; 2]| fit_with(c, 1.0).or_else(|| fit_with(c, 0.3));
    let map = GridAstarMap::new(&grid, Movement2::EIGHT).expect("grid A* map");
    let mut state = GridSearchState::new();
    println!(
        "| query | start → goal (x, y, θ) | hybrid A* length | grid A* length | length ratio | cusps | expansions | time ratio (hybrid / grid A*) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let (mut sum_h, mut sum_g) = (0.0, 0.0);
    for (k, (s, g)) in queries(&toml).into_iter().enumerate() {
        let (Some(start), Some(goal)) = (fit(s), fit(g)) else {
            println!("| {k} | {s:?} → {g:?} | footprint does not fit | | | | | |");
            continue;
        };
        let t0 = Instant::now();
        let cell = |p: Pose2| Cell2::new(p.x as u32, p.y as u32);
        let (grid_path, _) = grid_astar(&map, cell(start), cell(goal), &mut state, &mut NoTrace).expect("grid A*");
        let t_grid = t0.elapsed().as_secs_f64();
        let grid_len = grid_path.map_or(f64::NAN, |p| p.cost);
        // A fresh planner per query: the Dijkstra heuristic is part of the time.
        let t0 = Instant::now();
        let mut planner = HybridAstar::new(&grid, config.clone()).expect("config");
        let (found, stats) = planner.plan(start, goal).expect("valid query");
        let t_hybrid = t0.elapsed().as_secs_f64();
        sum_h += t_hybrid;
        sum_g += t_grid;
        match found {
            Some(f) => {
                assert!(f.path.end().error(goal) < 1e-9, "query {k}: end {:?} goal {goal:?}", f.path.end());
                for pose in f.path.sample(0.02) {
                    assert!(footprint.grid_free(&occ, pose, 0.0), "query {k}: collision at {pose:?}");
                }
                println!(
                    "| {k} | ({:.1}, {:.1}, {:.2}) → ({:.1}, {:.1}, {:.2}) | {:.1} | {grid_len:.1} | {:.3} | {} | {} | {:.0} |",
                    start.x,
                    start.y,
                    start.theta,
                    goal.x,
                    goal.y,
                    goal.theta,
                    f.path.length(),
                    f.path.length() / grid_len,
                    f.cusps,
                    stats.expansions,
                    t_hybrid / t_grid
                );
            }
            None => println!(
                "| {k} | {s:?} → {g:?} | none (limit reached: {}) | {grid_len:.1} | | | {} | {:.0} |",
                stats.limit_reached,
                stats.expansions,
                t_hybrid / t_grid
            ),
        }
    }
    println!("\ntotal time ratio (hybrid A* / grid A*): {:.0}", sum_h / sum_g);
}
