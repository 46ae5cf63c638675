//! NBS's tie rules against A* and bidirectional A* on the first three maps of each Moving AI
//! family (every `EVERY`th row, default 50): summed expansions, and how many rows each rule
//! expands more than A* on. A measurement for docs/benchmarks.md, not a check:
//! `cargo run --release -p pp-graph-search --example nbs_tie_rules` from the repository root
//! (maps at `../shared/movingai`, or `MOVINGAI=DIR`).

use pp_graph_search::nbs::NbsTies;
use pp_graph_search::{
    Algorithm, GridGraph2, GridHeuristic, GridSearchParams, NbsState, NoTrace, Octile, SearchState, nbs, search_grid2,
};
use pp_grid::Movement2;

fn main() {
    let root = std::path::PathBuf::from(std::env::var("MOVINGAI").unwrap_or_else(|_| "../shared/movingai".into()));
    if !root.is_dir() {
        eprintln!("no Moving AI maps at {}", root.display());
        return;
    }
    let every: usize = std::env::var("EVERY").ok().and_then(|s| s.parse().ok()).unwrap_or(50);
    for fam in ["street", "dao", "bg512", "sc1", "wc3maps512", "da2", "mazes", "rooms", "random"] {
        let mut sums = [0usize; 5];
        let mut n = 0;
        let mut worse = [0usize; 3];
        let mut files: Vec<_> = std::fs::read_dir(root.join(fam))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "map"))
            .collect();
        files.sort();
        for map in files.iter().take(3) {
            let grid = pp_grid::movingai::read_map(map).unwrap();
            let rows = pp_grid::movingai::read_scen(&pp_graph_search::dynamic::with_suffix(map, "scen")).unwrap();
            let mut state = SearchState::new();
            let params = GridSearchParams::default();
            for r in rows.iter().step_by(every) {
                let run = |a, state: &mut SearchState| {
                    search_grid2(&grid, Movement2::EIGHT, r.start, &[r.goal], a, &params, state, &mut NoTrace)
                        .unwrap()
                        .1
                        .expanded
                };
                let a = run(Algorithm::Astar, &mut state);
                sums[0] += a;
                sums[1] += run(Algorithm::BidirectionalAstar, &mut state);
                let (s, t) = (grid.index(r.start), grid.index(r.goal));
                let g = GridGraph2::new(&grid, Movement2::EIGHT);
                let to_goal = GridHeuristic::new(&g, Octile, std::slice::from_ref(&r.goal));
                let to_start = GridHeuristic::new(&g, Octile, std::slice::from_ref(&r.start));
                for (p, ties) in [NbsTies::LeastG, NbsTies::Dive, NbsTies::ForwardDive].into_iter().enumerate() {
                    let mut st = NbsState::with_ties(ties);
                    let e = nbs(&g, s, &[t], &to_goal, &to_start, &mut st, &mut NoTrace).1.expanded;
                    sums[2 + p] += e;
                    worse[p] += usize::from(e > a);
                }
                n += 1;
            }
        }
        eprintln!(
            "{fam}: {n} rows  astar {} bidirectional-astar {} nbs least-g {} dive {} forward-dive {}  (rows above astar: {:?})",
            sums[0], sums[1], sums[2], sums[3], sums[4], worse
        );
    }
}
