//! pp A* against the `pathfinding` crate's A* on Moving AI maps, same rules (8-connected,
//! √2 diagonals, no corner cutting, octile heuristic), same scenarios, same run.
//!
//! `cargo bench -p pp-graph-search --bench astar_vs_pathfinding [-- MAP...]`
//! (default: a few maps under `../shared/movingai`; skipped with a message when absent).
//!
//! The peer runs in its fastest configuration: integer costs (orthogonal 1000, diagonal
//! 1414; its optimal lengths then differ from the float ones only by rounding) and a
//! one-cell blocked border added around the map so its successor function needs no bounds
//! checks. Every pp cost is checked against the scenario's optimal length.

use pp_graph_search::{GridGraph2, GridHeuristic, NoTrace, Octile, SearchState, astar};
use pp_grid::movingai::{read_map, read_scen};
use pp_grid::{Cell2, Grid2, Movement2};
use std::path::{Path, PathBuf};
use std::time::Instant;

const DEFAULT_MAPS: [&str; 4] = ["dao/den520d.map", "dao/brc202d.map", "street/Berlin_0_256.map", "bg512/AR0011SR.map"];

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/movingai");
    let maps: Vec<PathBuf> = if args.is_empty() {
        DEFAULT_MAPS.iter().map(|m| root.join(m)).collect()
    } else {
        args.iter().map(PathBuf::from).collect()
    };
    println!(
        "{:<22} {:>7} {:>11} {:>11} {:>10} {:>10} {:>10} {:>9} {:>7}",
        "map", "queries", "pp us/q", "peer us/q", "pp exp/q", "pp gen/q", "peer exp/q", "ns/exp", "ratio"
    );
    for map in maps {
        let scen = PathBuf::from(format!("{}.scen", map.display()));
        if !map.exists() || !scen.exists() {
            println!("skipped: {} not present", map.display());
            continue;
        }
        bench_map(&map, &scen);
    }
}

fn bench_map(map: &Path, scen: &Path) {
    let grid = read_map(map).unwrap();
    let rows = read_scen(scen).unwrap();
    let graph = GridGraph2::new(&grid, Movement2::EIGHT);
    let mut state = SearchState::new();
    let peer = PeerGrid::new(&grid);
    // Queries alternate between the two planners so machine load hits both alike.
    let (mut pp_time, mut peer_time) = (0.0, 0.0);
    let (mut pp_expanded, mut peer_expanded, mut pp_generated) = (0usize, 0usize, 0usize);
    for row in &rows {
        let t0 = Instant::now();
        let goal = grid.index(row.goal);
        let h = GridHeuristic::new(&graph, Octile, std::slice::from_ref(&row.goal));
        let (path, stats) = astar(&graph, grid.index(row.start), &goal, &h, &mut state, &mut NoTrace);
        pp_time += t0.elapsed().as_secs_f64();
        let cost = path.map_or(f64::NAN, |p| p.cost);
        assert!(row.matches_optimal(cost), "{}: line {}: {cost} vs {}", map.display(), row.line, row.optimal);
        pp_expanded += stats.expanded;
        pp_generated += stats.generated;

        let t1 = Instant::now();
        let (cost, expanded) = peer.astar(row.start, row.goal);
        peer_time += t1.elapsed().as_secs_f64();
        assert!(
            (f64::from(cost) / 1000.0 - row.optimal).abs() < 0.01 * row.optimal.max(1.0),
            "peer: line {}",
            row.line
        );
        peer_expanded += expanded;
    }

    let q = rows.len() as f64;
    println!(
        "{:<22} {:>7} {:>11.1} {:>11.1} {:>10.0} {:>10.0} {:>10.0} {:>9.1} {:>7.2}",
        map.file_name().unwrap().to_string_lossy(),
        rows.len(),
        pp_time / q * 1e6,
        peer_time / q * 1e6,
        pp_expanded as f64 / q,
        pp_generated as f64 / q,
        peer_expanded as f64 / q,
        pp_time / pp_expanded as f64 * 1e9,
        peer_time / pp_time,
    );
}

/// The peer's view of the map: a blocked border of one cell, so neighbours never leave it.
struct PeerGrid {
    width: usize,
    free: Vec<bool>,
}

impl PeerGrid {
    fn new(grid: &Grid2) -> Self {
        let width = grid.width() as usize + 2;
        let height = grid.height() as usize + 2;
        let mut free = vec![false; width * height];
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                free[(y as usize + 1) * width + x as usize + 1] = !grid.is_blocked(Cell2::new(x, y));
            }
        }
        PeerGrid { width, free }
    }

    /// pathfinding's A*; returns the cost and the number of successor calls (its expansions).
    fn astar(&self, start: Cell2, goal: Cell2) -> (u32, usize) {
        let w = self.width;
        let idx = |c: Cell2| (c.y as usize + 1) * w + c.x as usize + 1;
        let (s, g) = (idx(start), idx(goal));
        let (gx, gy) = ((g % w) as i64, (g / w) as i64);
        let expanded = std::cell::Cell::new(0usize);
        let free = &self.free;
        let result = pathfinding::prelude::astar(
            &s,
            |&n| {
                expanded.set(expanded.get() + 1);
                let mut out = Vec::with_capacity(8);
                let (r, l, d, u) = (free[n + 1], free[n - 1], free[n + w], free[n - w]);
                if r {
                    out.push((n + 1, 1000));
                }
                if l {
                    out.push((n - 1, 1000));
                }
                if d {
                    out.push((n + w, 1000));
                }
                if u {
                    out.push((n - w, 1000));
                }
                if r && d && free[n + w + 1] {
                    out.push((n + w + 1, 1414));
                }
                if l && d && free[n + w - 1] {
                    out.push((n + w - 1, 1414));
                }
                if r && u && free[n - w + 1] {
                    out.push((n - w + 1, 1414));
                }
                if l && u && free[n - w - 1] {
                    out.push((n - w - 1, 1414));
                }
                out
            },
            |&n| {
                let dx = ((n % w) as i64 - gx).unsigned_abs() as u32;
                let dy = ((n / w) as i64 - gy).unsigned_abs() as u32;
                1000 * dx.max(dy) + 414 * dx.min(dy)
            },
            |&n| n == g,
        );
        (result.map_or(u32::MAX, |(_, c)| c), expanded.get())
    }
}
