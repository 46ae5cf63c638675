//! Many goals: the nearest of many goals in one search, and the delivery round (visit every
//! goal from one start, optionally return) in the cheapest order.
//!
//! ```text
//! nearest:  one A* (or Dijkstra) whose goal test accepts any goal and whose heuristic is the
//!           minimum over the goals (the core Goal / GridHeuristic support), with validation
//! round:    pairwise costs from one full Dijkstra per source (start and every goal), then
//!           Held-Karp (exact, ≤ TourConfig::exact_max_goals goals) or nearest neighbour
//!           improved by 2-opt and Or-opt, then one Dijkstra per leg to stitch the path
//! ```

pub mod nearest;
pub mod tour;

pub use nearest::{nearest_goal, nearest_goal_grid2};
pub use tour::{
    CostMatrix, HELD_KARP_LIMIT, Tour, TourConfig, delivery_round, delivery_round_grid2, held_karp, heuristic_tour,
    pairwise_costs,
};

use crate::SearchError;
use pp_grid::GridError;

/// Everything that can be wrong with the input of a many-goal query.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum MultiGoalError {
    /// A node index is out of range, or the goal list is empty.
    #[error(transparent)]
    Search(#[from] SearchError),
    /// A start or goal cell is outside the grid or blocked.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// The same goal is listed twice.
    #[error("goals {first} and {second} are the same node {node}")]
    DuplicateGoal {
        /// Index of the first occurrence in the goal list.
        first: usize,
        /// Index of the repeat.
        second: usize,
        /// The node (for grids, the row-major cell index).
        node: usize,
    },
    /// Held-Karp was asked for more goals than it supports (its table grows as 2ⁿ·n).
    #[error("Held-Karp over {goals} goals exceeds its limit of {limit}")]
    TooManyGoals {
        /// Goals asked for.
        goals: usize,
        /// The limit.
        limit: usize,
    },
}

/// Checks a goal list: non-empty, every node `< n_nodes`, no repeats.
pub(crate) fn check_goals(n_nodes: usize, start: usize, goals: &[usize]) -> Result<(), MultiGoalError> {
    if goals.is_empty() {
        return Err(SearchError::NoGoal.into());
    }
    if n_nodes <= start {
        return Err(SearchError::NodeOutOfRange { what: "start", node: start, n_nodes }.into());
    }
    let mut seen: Vec<(usize, usize)> = Vec::with_capacity(goals.len());
    for (i, &g) in goals.iter().enumerate() {
        if n_nodes <= g {
            return Err(SearchError::NodeOutOfRange { what: "goal", node: g, n_nodes }.into());
        }
        seen.push((g, i));
    }
    seen.sort_unstable();
    for w in seen.windows(2) {
        if w[0].0 == w[1].0 {
            return Err(MultiGoalError::DuplicateGoal { first: w[0].1, second: w[1].1, node: w[0].0 });
        }
    }
    Ok(())
}
