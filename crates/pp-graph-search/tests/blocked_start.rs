//! Issue 17: every generic search returns no path from a blocked start cell (and
//! bidirectional A* none to a blocked goal), on every movement model, instead of walking out
//! of the wall through the cell's free neighbours.

use pp_graph_search::{
    GridGraph2, GridHeuristic, NoTrace, NodePath, Octile, SearchState, SearchStats, Weight, astar, bfs,
    bidirectional_astar, dfs, dijkstra, greedy, weighted_astar,
};
use pp_grid::{Cell2, Grid2, Movement2};

type Search = fn(&GridGraph2<'_>, usize, usize) -> (Option<NodePath>, SearchStats);

fn searches() -> Vec<(&'static str, Search)> {
    /// Runs `f` with the octile heuristic toward node `to`.
    fn h<R>(g: &GridGraph2<'_>, to: usize, f: impl FnOnce(&GridHeuristic<'_, GridGraph2<'_>, Octile>) -> R) -> R {
        let cells = [g.grid().cell(to)];
        f(&GridHeuristic::new(g, Octile, &cells))
    }
    vec![
        ("bfs", |g, s, t| bfs(g, s, &t, &mut SearchState::new(), &mut NoTrace)),
        ("dfs", |g, s, t| dfs(g, s, &t, &mut SearchState::new(), &mut NoTrace)),
        ("dijkstra", |g, s, t| dijkstra(g, s, &t, &mut SearchState::new(), &mut NoTrace)),
        ("astar", |g, s, t| h(g, t, |h| astar(g, s, &t, h, &mut SearchState::new(), &mut NoTrace))),
        ("weighted-astar", |g, s, t| {
            let w = Weight::new(2.0).unwrap();
            h(g, t, |h| weighted_astar(g, s, &t, h, w, &mut SearchState::new(), &mut NoTrace))
        }),
        ("greedy", |g, s, t| h(g, t, |h| greedy(g, s, &t, h, &mut SearchState::new(), &mut NoTrace))),
        ("bidirectional-astar", |g, s, t| {
            h(g, t, |ht| h(g, s, |hs| bidirectional_astar(g, s, &[t], ht, hs, &mut SearchState::new(), &mut NoTrace)))
        }),
    ]
}

#[test]
fn no_search_leaves_a_blocked_start() {
    let grid = Grid2::from_ascii("....\n.#..\n....\n").unwrap();
    let wall = grid.index(Cell2::new(1, 1));
    let free = grid.index(Cell2::new(3, 2));
    for movement in [Movement2::FOUR, Movement2::EIGHT, Movement2::EIGHT_CUTTING] {
        let g = GridGraph2::new(&grid, movement);
        for (name, search) in searches() {
            assert!(search(&g, wall, free).0.is_none(), "{name}: a path out of the wall");
            assert!(search(&g, wall, wall).0.is_none(), "{name}: a path from the wall to itself");
            // The same search still solves the free query (the check is not vacuous).
            let path = search(&g, grid.index(Cell2::new(0, 0)), free).0;
            assert!(path.is_some_and(|p| p.nodes.iter().all(|&n| n != wall)), "{name}: free query");
        }
        let (name, bidir) = *searches().last().unwrap();
        assert!(bidir(&g, free, wall).0.is_none(), "{name}: a path into the wall");
    }
}
