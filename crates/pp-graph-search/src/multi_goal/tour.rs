//! The delivery round: visit every goal from one start (optionally return) in the order of
//! least total cost. Held-Karp (exact) for few goals, nearest neighbour + 2-opt + Or-opt
//! beyond.

use super::nearest::grid_nodes;
use super::{MultiGoalError, check_goals};
use crate::{GoalFn, Graph, GridGraph2, NoTrace, NodePath, SearchState, dijkstra};
use pp_grid::{Cell2, Grid2, Movement2};
use std::cell::Cell;

/// The largest goal count [`held_karp`] accepts (its table holds 2ⁿ·n costs: 8 MiB at 16).
pub const HELD_KARP_LIMIT: usize = 16;

/// Settings of [`delivery_round`].
///
/// ```
/// let c = pp_graph_search::multi_goal::TourConfig::default();
/// assert_eq!(c.exact_max_goals, 12);
/// assert!(!c.return_to_start);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TourConfig {
    /// Whether the round ends back at the start. Default `false`.
    pub return_to_start: bool,
    /// Held-Karp is used up to this many goals, the heuristic above. Default 12; at most
    /// [`HELD_KARP_LIMIT`].
    pub exact_max_goals: usize,
    /// Improvement passes of 2-opt + Or-opt over the whole route (each pass applies every
    /// improving move it finds). Default 1000 (in practice it converges far earlier).
    pub max_passes: usize,
}

impl Default for TourConfig {
    fn default() -> Self {
        TourConfig { return_to_start: false, exact_max_goals: 12, max_passes: 1000 }
    }
}

/// Costs between the start (index 0) and the goals (indices 1..=k), row-major,
/// `f64::INFINITY` where there is no path.
///
/// ```
/// use pp_graph_search::multi_goal::CostMatrix;
/// let m = CostMatrix::from_rows(vec![vec![0.0, 1.0], vec![2.0, 0.0]]).unwrap();
/// assert_eq!(m.cost(1, 0), 2.0);
/// assert_eq!(m.n_goals(), 1);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct CostMatrix {
    n: usize,
    costs: Vec<f64>,
}

impl CostMatrix {
    /// A matrix from square rows (row 0 / column 0: the start).
    ///
    /// # Errors
    /// [`crate::SearchError::BadParameter`] when rows are not square, are empty, or hold a
    /// negative or NaN cost.
    pub fn from_rows(rows: Vec<Vec<f64>>) -> Result<Self, MultiGoalError> {
        let n = rows.len();
        let bad = |value: f64, expected| crate::SearchError::BadParameter { name: "cost matrix", value, expected };
        if n == 0 {
            return Err(bad(0.0, "at least one row (the start)").into());
        }
        let mut costs = Vec::with_capacity(n * n);
        for r in rows {
            if r.len() != n {
                return Err(bad(r.len() as f64, "square rows").into());
            }
            for c in r {
                if c.is_nan() || c < 0.0 {
                    return Err(bad(c, "costs >= 0 (∞ for no path)").into());
                }
                costs.push(c);
            }
        }
        Ok(CostMatrix { n, costs })
    }

    /// The cost from entry `i` to entry `j` (0 = start, goal `g` = `g + 1`).
    #[inline]
    #[must_use]
    pub fn cost(&self, i: usize, j: usize) -> f64 {
        self.costs[i * self.n + j]
    }

    /// Number of goals (size − 1).
    #[must_use]
    pub fn n_goals(&self) -> usize {
        self.n - 1
    }

    /// The cost of visiting goals in `order` (goal indices) from the start, plus the way
    /// back when `return_to_start`.
    ///
    /// ```
    /// use pp_graph_search::multi_goal::CostMatrix;
    /// let m = CostMatrix::from_rows(vec![vec![0.0, 1.0, 5.0], vec![1.0, 0.0, 2.0], vec![5.0, 2.0, 0.0]]).unwrap();
    /// assert_eq!(m.route_cost(&[0, 1], false), 3.0);
    /// assert_eq!(m.route_cost(&[0, 1], true), 8.0);
    /// ```
    #[must_use]
    pub fn route_cost(&self, order: &[usize], return_to_start: bool) -> f64 {
        let mut at = 0;
        let mut sum = 0.0;
        for &g in order {
            sum += self.cost(at, g + 1);
            at = g + 1;
        }
        if return_to_start {
            sum += self.cost(at, 0);
        }
        sum
    }
}

/// A delivery round.
#[derive(Debug, Clone, PartialEq)]
pub struct Tour {
    /// Goal indices (into the caller's goal list) in visiting order.
    pub order: Vec<usize>,
    /// The stitched path: start, every goal in order, and the start again when returning.
    pub path: NodePath,
    /// Total cost (the sum of the legs' costs).
    pub cost: f64,
    /// Whether the order is proven optimal (Held-Karp) rather than heuristic.
    pub exact: bool,
}

/// The cost matrix of `start` and `goals`: one full Dijkstra from the start and one from
/// every goal, each stopping when the last of the other entries is settled.
///
/// # Complexity
/// (k + 1) searches of O((V + E) log V) for k goals.
///
/// # Errors
/// As the goal checks of [`delivery_round`].
///
/// # Examples
/// ```
/// use pp_graph_search::multi_goal::pairwise_costs;
/// use pp_graph_search::{AdjacencyGraph, SearchState};
/// let g = AdjacencyGraph::from_edges(3, &[(0, 1, 1.0), (1, 2, 2.0), (2, 0, 4.0)]).unwrap();
/// let m = pairwise_costs(&g, 0, &[1, 2], &mut SearchState::new()).unwrap();
/// assert_eq!((m.cost(0, 2), m.cost(2, 1), m.cost(1, 0)), (3.0, 5.0, 6.0));
/// ```
pub fn pairwise_costs<G: Graph + ?Sized>(
    graph: &G,
    start: usize,
    goals: &[usize],
    state: &mut SearchState,
) -> Result<CostMatrix, MultiGoalError> {
    check_goals(graph.n_nodes(), start, goals)?;
    let entries: Vec<usize> = std::iter::once(start).chain(goals.iter().copied()).collect();
    let n = entries.len();
    let mut is_entry = vec![false; graph.n_nodes()];
    for &e in &entries {
        is_entry[e] = true;
    }
    let mut costs = vec![f64::INFINITY; n * n];
    for (i, &src) in entries.iter().enumerate() {
        // The distinct entries left to settle (the start may equal no goal: checked).
        let distinct = if goals.contains(&start) { n - 1 } else { n };
        let left = Cell::new(distinct);
        let goal = GoalFn(|node: usize| {
            if is_entry[node] {
                left.set(left.get() - 1);
            }
            left.get() == 0
        });
        let _ = dijkstra(graph, src, &goal, state, &mut NoTrace);
        for (j, &dst) in entries.iter().enumerate() {
            costs[i * n + j] = if state.is_closed(dst) { state.g(dst) } else { f64::INFINITY };
        }
    }
    Ok(CostMatrix { n, costs })
}

/// Held-Karp dynamic programming (Bellman 1962; Held and Karp 1962): an order of least
/// total cost visiting every goal of `matrix` from the start, optionally returning.
/// Returns the order (goal indices) and its cost, `None` when no order has a finite cost.
///
/// ```text
/// D[S][j] = least cost from the start through every goal of S, ending at j ∈ S
/// D[{j}][j] = c(start, j);  D[S][j] = min over i ∈ S∖{j} of D[S∖{j}][i] + c(i, j)
/// answer = min over j of D[all][j] (+ c(j, start) when returning)
/// ```
///
/// # Complexity
/// O(2ᵏ·k²) time, O(2ᵏ·k) memory for k goals.
///
/// # Errors
/// [`MultiGoalError::TooManyGoals`] above [`HELD_KARP_LIMIT`] goals.
///
/// # Examples
/// ```
/// use pp_graph_search::multi_goal::{held_karp, CostMatrix};
/// // start 0 at x = 0, goals at x = 5, 1, 3 on a line
/// let xs = [0.0f64, 5.0, 1.0, 3.0];
/// let m = CostMatrix::from_rows(xs.iter().map(|a| xs.iter().map(|b| (a - b).abs()).collect()).collect()).unwrap();
/// let (order, cost) = held_karp(&m, false).unwrap().unwrap();
/// assert_eq!(order, vec![1, 2, 0]);
/// assert_eq!(cost, 5.0);
/// ```
pub fn held_karp(matrix: &CostMatrix, return_to_start: bool) -> Result<Option<(Vec<usize>, f64)>, MultiGoalError> {
    let k = matrix.n_goals();
    if HELD_KARP_LIMIT < k {
        return Err(MultiGoalError::TooManyGoals { goals: k, limit: HELD_KARP_LIMIT });
    }
    if k == 0 {
        return Ok(Some((Vec::new(), 0.0)));
    }
    let full = (1usize << k) - 1;
    let mut d = vec![f64::INFINITY; (full + 1) * k];
    let mut parent = vec![u8::MAX; (full + 1) * k];
    for j in 0..k {
        d[(1 << j) * k + j] = matrix.cost(0, j + 1);
    }
    for s in 1..=full {
        for j in 0..k {
            if s & (1 << j) == 0 {
                continue;
            }
            let here = d[s * k + j];
            if !here.is_finite() {
                continue;
            }
            for t in 0..k {
                if s & (1 << t) != 0 {
                    continue;
                }
                let next = s | (1 << t);
                let v = here + matrix.cost(j + 1, t + 1);
                if v < d[next * k + t] {
                    d[next * k + t] = v;
                    parent[next * k + t] = j as u8;
                }
            }
        }
    }
    let mut best = (f64::INFINITY, usize::MAX);
    for j in 0..k {
        let v = d[full * k + j] + if return_to_start { matrix.cost(j + 1, 0) } else { 0.0 };
        if v < best.0 {
            best = (v, j);
        }
    }
    if !best.0.is_finite() {
        return Ok(None);
    }
    let mut order = Vec::with_capacity(k);
    let (mut s, mut j) = (full, best.1);
    loop {
        order.push(j);
        let p = parent[s * k + j];
        s &= !(1 << j);
        if p == u8::MAX {
            break;
        }
        j = p as usize;
    }
    order.reverse();
    Ok(Some((order, best.0)))
}

/// A good order by nearest neighbour from the start, improved by 2-opt (reverse a stretch)
/// and Or-opt (move a stretch of 1–3 goals elsewhere, either way round) until no move
/// improves or `max_passes` passes ran; restarted with each of the 8 goals nearest the start
/// as the first stop, the cheapest result kept. Directed (asymmetric) costs are handled exactly.
/// Returns `None` when the route found has no finite cost.
///
/// # Complexity
/// Up to 8 restarts, each: nearest neighbour O(k²); each pass O(k²) move evaluations in O(1) each (prefix sums of
/// the route's costs in both directions), plus O(k) per applied move.
///
/// # Examples
/// ```
/// use pp_graph_search::multi_goal::{heuristic_tour, held_karp, CostMatrix};
/// let pts = [(0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (0.0, 3.0), (1.0, 1.0), (2.0, 2.0)];
/// let d = |a: (f64, f64), b: (f64, f64)| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
/// let m = CostMatrix::from_rows(pts.iter().map(|&a| pts.iter().map(|&b| d(a, b)).collect()).collect()).unwrap();
/// let (_, cost) = heuristic_tour(&m, true, 100).unwrap();
/// let (_, best) = held_karp(&m, true).unwrap().unwrap();
/// assert!(cost <= best * 1.1);
/// ```
#[must_use]
pub fn heuristic_tour(matrix: &CostMatrix, return_to_start: bool, max_passes: usize) -> Option<(Vec<usize>, f64)> {
    let k = matrix.n_goals();
    // Unreachable pairs get a large finite penalty so the arithmetic stays finite.
    let finite_max = matrix.costs.iter().copied().filter(|c| c.is_finite()).fold(0.0, f64::max);
    let big = (finite_max + 1.0) * (k as f64 + 2.0) * 4.0;
    let end = matrix.n; // virtual end node
    let d = |a: usize, b: usize| -> f64 {
        if a == end {
            return 0.0; // only in the unused last entry of the reverse prefix sums
        }
        if b == end {
            return if return_to_start { pen(matrix.cost(a, 0), big) } else { 0.0 };
        }
        pen(matrix.cost(a, b), big)
    };
    // Nearest neighbour, restarted with each of the (up to) 8 goals nearest the start as the
    // first stop; each route improved, the cheapest kept.
    let mut firsts: Vec<usize> = (1..=k).collect();
    firsts.sort_by(|&a, &b| d(0, a).total_cmp(&d(0, b)));
    firsts.truncate(8);
    let mut best_route: Option<(f64, Vec<usize>)> = None;
    for &first in &firsts {
        let mut route = Vec::with_capacity(k + 2);
        route.push(0);
        route.push(first);
        let mut left: Vec<usize> = (1..=k).filter(|&g| g != first).collect();
        let mut at = first;
        while !left.is_empty() {
            let (i, _) = left
                .iter()
                .enumerate()
                .map(|(i, &g)| (i, d(at, g)))
                .fold((0, f64::INFINITY), |best, x| if x.1 < best.1 { x } else { best });
            at = left.swap_remove(i);
            route.push(at);
        }
        route.push(end);
        improve(&mut route, &d, max_passes);
        let cost: f64 = route.windows(2).map(|w| d(w[0], w[1])).sum();
        if best_route.as_ref().is_none_or(|b| cost < b.0) {
            best_route = Some((cost, route));
        }
    }
    let route = best_route.map(|b| b.1).unwrap_or_else(|| vec![0, end]);
    let order: Vec<usize> = route[1..=k].iter().map(|&g| g - 1).collect();
    let cost = matrix.route_cost(&order, return_to_start);
    cost.is_finite().then_some((order, cost))
}

fn pen(c: f64, big: f64) -> f64 {
    if c.is_finite() { c } else { big }
}

/// 2-opt and Or-opt on `route` (`route[0]` and the last entry fixed).
fn improve(route: &mut Vec<usize>, d: &impl Fn(usize, usize) -> f64, max_passes: usize) {
    let m = route.len(); // positions 0..m, movable 1..m-1
    if m < 4 {
        return;
    }
    const EPS: f64 = 1e-10;
    let mut fwd = vec![0.0; m];
    let mut rev = vec![0.0; m];
    let prefix = |route: &[usize], fwd: &mut [f64], rev: &mut [f64]| {
        for i in 1..m {
            fwd[i] = fwd[i - 1] + d(route[i - 1], route[i]);
            rev[i] = rev[i - 1] + d(route[i], route[i - 1]);
        }
    };
    for _ in 0..max_passes {
        let mut improved = false;
        prefix(route, &mut fwd, &mut rev);
        // 2-opt: reverse route[i..=j].
        for i in 1..m - 1 {
            for j in i + 1..m - 1 {
                let (a, b, c, e) = (route[i - 1], route[i], route[j], route[j + 1]);
                let old = d(a, b) + (fwd[j] - fwd[i]) + d(c, e);
                let new = d(a, c) + (rev[j] - rev[i]) + d(b, e);
                if new < old - EPS * old.abs().max(1.0) {
                    route[i..=j].reverse();
                    prefix(route, &mut fwd, &mut rev);
                    improved = true;
                }
            }
        }
        // Or-opt: move route[i..=j] (1 to 3 goals) between route[p] and route[p + 1].
        for len in 1..=3 {
            let mut i = 1;
            while i + len < m {
                let j = i + len - 1;
                let (a, s0, s1, e) = (route[i - 1], route[i], route[j], route[j + 1]);
                let seg_f = fwd[j] - fwd[i];
                let seg_r = rev[j] - rev[i];
                let removed = d(a, s0) + seg_f + d(s1, e) - d(a, e);
                let mut best: Option<(f64, usize, bool)> = None;
                for p in 0..m - 1 {
                    if i <= p + 1 && p <= j {
                        continue; // p must be outside [i-1, j]
                    }
                    let (x, y) = (route[p], route[p + 1]);
                    let base = d(x, y);
                    let keep = d(x, s0) + seg_f + d(s1, y) - base;
                    let flip = d(x, s1) + seg_r + d(s0, y) - base;
                    for (added, reversed) in [(keep, false), (flip, true)] {
                        let gain = removed - added;
                        if EPS * removed.abs().max(1.0) < gain && best.is_none_or(|b| b.0 < gain) {
                            best = Some((gain, p, reversed));
                        }
                    }
                }
                if let Some((_, p, reversed)) = best {
                    let mut seg: Vec<usize> = route.drain(i..=j).collect();
                    if reversed {
                        seg.reverse();
                    }
                    let at = if p < i { p + 1 } else { p + 1 - len };
                    route.splice(at..at, seg);
                    prefix(route, &mut fwd, &mut rev);
                    improved = true;
                }
                i += 1;
            }
        }
        if !improved {
            break;
        }
    }
}

/// The cheapest-order delivery round on any graph: pairwise costs by [`pairwise_costs`],
/// the order by [`held_karp`] up to `config.exact_max_goals` goals and by
/// [`heuristic_tour`] beyond, then one Dijkstra per leg to stitch the path. `None` when some
/// goal cannot be reached (or, returning, the start cannot be reached again).
///
/// # Complexity
/// 2(k + 1) Dijkstra searches plus the order's cost (see the two solvers).
///
/// # Errors
/// [`crate::SearchError::NoGoal`], [`crate::SearchError::NodeOutOfRange`],
/// [`MultiGoalError::DuplicateGoal`], [`MultiGoalError::TooManyGoals`] when
/// `exact_max_goals` exceeds [`HELD_KARP_LIMIT`].
///
/// # Examples
/// ```
/// use pp_graph_search::multi_goal::{delivery_round, TourConfig};
/// use pp_graph_search::{AdjacencyGraph, SearchState};
/// // a path graph 0 - 1 - 2 - 3 - 4, start in the middle
/// let mut edges = vec![];
/// for i in 0..4 { edges.push((i, i + 1, 1.0)); edges.push((i + 1, i, 1.0)); }
/// let g = AdjacencyGraph::from_edges(5, &edges).unwrap();
/// let t = delivery_round(&g, 2, &[0, 4, 3], &TourConfig::default(), &mut SearchState::new()).unwrap().unwrap();
/// assert_eq!(t.order, vec![2, 1, 0]); // 3, 4, then all the way to 0
/// assert_eq!(t.cost, 6.0);
/// assert_eq!(t.path.nodes, vec![2, 3, 4, 3, 2, 1, 0]);
/// assert!(t.exact);
/// ```
pub fn delivery_round<G: Graph + ?Sized>(
    graph: &G,
    start: usize,
    goals: &[usize],
    config: &TourConfig,
    state: &mut SearchState,
) -> Result<Option<Tour>, MultiGoalError> {
    if HELD_KARP_LIMIT < config.exact_max_goals {
        return Err(MultiGoalError::TooManyGoals { goals: config.exact_max_goals, limit: HELD_KARP_LIMIT });
    }
    let matrix = pairwise_costs(graph, start, goals, state)?;
    let exact = goals.len() <= config.exact_max_goals;
    let solved = if exact {
        held_karp(&matrix, config.return_to_start)?
    } else {
        heuristic_tour(&matrix, config.return_to_start, config.max_passes)
    };
    let Some((order, _)) = solved else { return Ok(None) };
    let mut stops: Vec<usize> = order.iter().map(|&g| goals[g]).collect();
    if config.return_to_start {
        stops.push(start);
    }
    let mut nodes = vec![start];
    let mut cost = 0.0;
    let mut at = start;
    for &next in &stops {
        let (leg, _) = dijkstra(graph, at, &next, state, &mut NoTrace);
        // Cannot be None: the matrix entry was finite.
        let Some(leg) = leg else { return Ok(None) };
        nodes.extend_from_slice(&leg.nodes[1..]);
        cost += leg.cost;
        at = next;
    }
    Ok(Some(Tour { order, path: NodePath { nodes, cost }, cost, exact }))
}

/// [`delivery_round`] on a grid, with the start and goals checked (in bounds, free).
///
/// # Errors
/// [`pp_grid::GridError::OutOfBounds`] / [`pp_grid::GridError::Blocked`] for the start or a
/// goal, plus those of [`delivery_round`].
///
/// # Examples
/// ```
/// use pp_graph_search::multi_goal::{delivery_round_grid2, MultiGoalError, TourConfig};
/// use pp_grid::{Cell2, Grid2, GridError, Movement2};
/// let grid = Grid2::from_ascii("\
/// .....
/// .#.#.
/// .....
/// ").unwrap();
/// let goals = [Cell2::new(4, 2), Cell2::new(4, 0), Cell2::new(0, 2)];
/// let cfg = TourConfig { return_to_start: true, ..TourConfig::default() };
/// let t = delivery_round_grid2(&grid, Movement2::FOUR, Cell2::new(0, 0), &goals, &cfg).unwrap().unwrap();
/// assert_eq!(t.cost, 12.0); // once around the block
/// assert_eq!(t.path.nodes.first(), t.path.nodes.last());
/// let blocked = delivery_round_grid2(&grid, Movement2::FOUR, Cell2::new(0, 0), &[Cell2::new(1, 1)], &cfg);
/// assert!(matches!(blocked, Err(MultiGoalError::Grid(GridError::Blocked { what: "goal", .. }))));
/// ```
pub fn delivery_round_grid2(
    grid: &Grid2,
    movement: Movement2,
    start: Cell2,
    goals: &[Cell2],
    config: &TourConfig,
) -> Result<Option<Tour>, MultiGoalError> {
    let (s, nodes) = grid_nodes(grid, start, goals)?;
    delivery_round(&GridGraph2::new(grid, movement), s, &nodes, config, &mut SearchState::new())
}
