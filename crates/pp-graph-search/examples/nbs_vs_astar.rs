//! NBS (default tie rule) against grid A*, query by query, on every map of each Moving AI
//! family (every `EVERY`th row, default 4, as CI's conformance): per family the rows, the
//! summed expansions, how many rows NBS expands more than A* on, how many more than twice,
//! the largest ratio, and the rows whose costs differ (must be 0). A measurement for
//! docs/benchmarks.md, not a check:
//! `cargo run --release -p pp-graph-search --example nbs_vs_astar` from the repository root
//! (maps at `../shared/movingai`, or `MOVINGAI=DIR`; `FAMILIES=street,dao` picks families).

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
    let every: usize = std::env::var("EVERY").ok().and_then(|s| s.parse().ok()).unwrap_or(4).max(1);
    let all = "street,dao,bg512,sc1,wc3maps512,da2,mazes,rooms,random";
    let families = std::env::var("FAMILIES").unwrap_or_else(|_| all.into());
    println!("family rows astar_expanded nbs_expanded ratio rows_above_astar rows_above_2x max_ratio cost_differs");
    for fam in families.split(',') {
        let Ok(dir) = std::fs::read_dir(root.join(fam)) else {
            eprintln!("{fam}: no folder");
            continue;
        };
        let mut files: Vec<_> = dir
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "map"))
            .collect();
        files.sort();
        let (mut rows, mut sum_a, mut sum_n, mut above, mut above2, mut differs) = (0usize, 0u64, 0u64, 0, 0, 0);
        let mut max_ratio = 0f64;
        let mut state = SearchState::new();
        let mut nbs_state = NbsState::new();
        let params = GridSearchParams::default();
        for map in &files {
            let grid = pp_grid::movingai::read_map(map).unwrap();
            let rows_of = pp_grid::movingai::read_scen(&pp_graph_search::dynamic::with_suffix(map, "scen")).unwrap();
            let g = GridGraph2::new(&grid, Movement2::EIGHT);
            for r in rows_of.iter().step_by(every) {
                if !grid.is_free_at(r.start.x.into(), r.start.y.into())
                    || !grid.is_free_at(r.goal.x.into(), r.goal.y.into())
                {
                    continue;
                }
                let (ap, astats) = search_grid2(
                    &grid,
                    Movement2::EIGHT,
                    r.start,
                    &[r.goal],
                    Algorithm::Astar,
                    &params,
                    &mut state,
                    &mut NoTrace,
                )
                .unwrap();
                let to_goal = GridHeuristic::new(&g, Octile, std::slice::from_ref(&r.goal));
                let to_start = GridHeuristic::new(&g, Octile, std::slice::from_ref(&r.start));
                let (np, nstats) = nbs(
                    &g,
                    grid.index(r.start),
                    &[grid.index(r.goal)],
                    &to_goal,
                    &to_start,
                    &mut nbs_state,
                    &mut NoTrace,
                );
                let (a, n) = (astats.expanded, nstats.expanded);
                let same = match (&ap, &np) {
                    (Some(x), Some(y)) => (x.cost - y.cost).abs() <= 1e-9 * x.cost.max(1.0),
                    (None, None) => true,
                    _ => false,
                };
                differs += usize::from(!same);
                rows += 1;
                sum_a += a as u64;
                sum_n += n as u64;
                above += usize::from(n > a);
                above2 += usize::from(n > 2 * a);
                max_ratio = max_ratio.max(n as f64 / a.max(1) as f64);
            }
        }
        println!(
            "{fam} {rows} {sum_a} {sum_n} {:.4} {above} {above2} {max_ratio:.3} {differs}",
            sum_n as f64 / sum_a.max(1) as f64
        );
    }
}
