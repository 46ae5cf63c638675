//! The nearest of many goals in one search.

use super::{MultiGoalError, check_goals};
use crate::{
    GoalFn, Graph, GridGraph2, GridHeuristic, NoTrace, NodeHeuristic, NodePath, Octile, SearchState, SearchStats, astar,
};
use pp_grid::{Cell2, Grid2, Movement2};

/// A cheapest path from `start` to the nearest of `goals`, in one A* search whose goal test
/// accepts any goal (a bit set, O(1) per test) and whose `heuristic` must be admissible for
/// every goal (the minimum over the goals, as [`GridHeuristic`] with several targets, or
/// `|_| 0.0` for Dijkstra). Returns the index in `goals` of the goal reached.
///
/// Input contract: as [`astar()`].
///
/// # Complexity
/// One search, O((V + E) log V), whatever the number of goals.
///
/// # Errors
/// [`crate::SearchError::NoGoal`] for an empty list, [`crate::SearchError::NodeOutOfRange`],
/// [`MultiGoalError::DuplicateGoal`].
///
/// # Examples
/// ```
/// use pp_graph_search::multi_goal::nearest_goal;
/// use pp_graph_search::{AdjacencyGraph, SearchState};
/// let g = AdjacencyGraph::from_edges(4, &[(0, 1, 5.0), (0, 2, 1.0), (2, 3, 1.0)]).unwrap();
/// let (which, path, _) = nearest_goal(&g, 0, &[1, 3], &|_: usize| 0.0, &mut SearchState::new()).unwrap().unwrap();
/// assert_eq!(which, 1);
/// assert_eq!(path.nodes, vec![0, 2, 3]);
/// ```
pub fn nearest_goal<G, H>(
    graph: &G,
    start: usize,
    goals: &[usize],
    heuristic: &H,
    state: &mut SearchState,
) -> Result<Option<(usize, NodePath, SearchStats)>, MultiGoalError>
where
    G: Graph + ?Sized,
    H: NodeHeuristic + ?Sized,
{
    check_goals(graph.n_nodes(), start, goals)?;
    let mut is_goal = vec![false; graph.n_nodes()];
    for &g in goals {
        is_goal[g] = true;
    }
    let (path, stats) = astar(graph, start, &GoalFn(|n: usize| is_goal[n]), heuristic, state, &mut NoTrace);
    Ok(path.map(|p| {
        // Cannot fail: the search stops only at a goal.
        let reached = p.goal().unwrap_or(start);
        let which = goals.iter().position(|&g| g == reached).unwrap_or(0);
        (which, p, stats)
    }))
}

/// [`nearest_goal`] on a grid: cells checked (in bounds, free), octile heuristic to the
/// nearest goal (scaled by the grid's smallest cost).
///
/// # Errors
/// [`pp_grid::GridError::OutOfBounds`] / [`pp_grid::GridError::Blocked`] for the start or a
/// goal, plus those of [`nearest_goal`].
///
/// # Examples
/// ```
/// use pp_graph_search::multi_goal::{nearest_goal_grid2, MultiGoalError};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// ......
/// .####.
/// ......
/// ").unwrap();
/// let goals = [Cell2::new(5, 2), Cell2::new(0, 2)];
/// let (which, path, _) = nearest_goal_grid2(&grid, Movement2::EIGHT, Cell2::new(2, 0), &goals).unwrap().unwrap();
/// assert_eq!(which, 1); // (0, 2) is 2 + 2 steps away, (5, 2) is 3 + 2
/// assert_eq!(path.cost, 4.0);
/// let dup = nearest_goal_grid2(&grid, Movement2::EIGHT, Cell2::new(2, 0), &[goals[0], goals[0]]);
/// assert!(matches!(dup, Err(MultiGoalError::DuplicateGoal { first: 0, second: 1, .. })));
/// ```
pub fn nearest_goal_grid2(
    grid: &Grid2,
    movement: Movement2,
    start: Cell2,
    goals: &[Cell2],
) -> Result<Option<(usize, NodePath, SearchStats)>, MultiGoalError> {
    let (s, nodes) = grid_nodes(grid, start, goals)?;
    let g = GridGraph2::new(grid, movement);
    let h = GridHeuristic::new(&g, Octile, goals);
    nearest_goal(&g, s, &nodes, &h, &mut SearchState::new())
}

/// Checks a start and goal cells on a grid and returns their node indices.
pub(crate) fn grid_nodes(grid: &Grid2, start: Cell2, goals: &[Cell2]) -> Result<(usize, Vec<usize>), MultiGoalError> {
    let s = grid.check_free("start", i64::from(start.x), i64::from(start.y))?;
    let nodes = goals
        .iter()
        .map(|c| grid.check_free("goal", i64::from(c.x), i64::from(c.y)).map(|c| grid.index(c)))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((grid.index(s), nodes))
}
