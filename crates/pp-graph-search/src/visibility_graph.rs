//! Shortest any-angle paths on pp-geometry's [`VisibilityGraph`]: the [`Graph`] impl and a
//! planner function for a disc robot in a [`World2`].
//!
//! The visibility graph (Lozano-Pérez & Wesley 1979) holds every shortest path among polygonal
//! obstacles, so A* on it with the straight-line heuristic returns the exact Euclidean optimum
//! among the (grown) obstacles; see `pp_geometry::visibility` for how obstacles are grown for
//! the robot radius and what the segment test allows.

use pp_geometry::{GeometryError, VisibilityConfig, VisibilityGraph, World2};

use crate::{Graph, NoTrace, ReverseGraph, SearchState, SearchStats, astar};

impl Graph for VisibilityGraph {
    #[inline]
    fn n_nodes(&self) -> usize {
        VisibilityGraph::n_nodes(self)
    }

    #[inline]
    fn for_each_successor(&self, node: usize, mut f: impl FnMut(usize, f64)) {
        for &(v, c) in self.neighbors(node) {
            f(v, c);
        }
    }
}

/// Edges are undirected, so predecessors are the neighbours.
impl ReverseGraph for VisibilityGraph {
    #[inline]
    fn for_each_predecessor(&self, node: usize, f: impl FnMut(usize, f64)) {
        self.for_each_successor(node, f);
    }
}

/// A path through the plane.
#[derive(Debug, Clone, PartialEq)]
pub struct VisibilityPath {
    /// Waypoints, start first, goal last.
    pub points: Vec<[f64; 2]>,
    /// Euclidean length.
    pub cost: f64,
}

/// Counters of one [`visibility_graph_path`] call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VisibilityStats {
    /// Nodes of the graph including start and goal.
    pub graph_nodes: usize,
    /// Undirected edges of the graph including those of start and goal.
    pub graph_edges: usize,
    /// The A* counters.
    pub search: SearchStats,
}

/// Shortest path from `start` to `goal` on a prepared graph: clears earlier inserted points,
/// inserts `start` and `goal`, runs A* with the straight-line heuristic (consistent, so the
/// result is optimal on the graph). `None` when no path exists (or an end lies outside the
/// graph's free space).
///
/// # Complexity
/// `O(N · k)` to connect the two points (see `VisibilityGraph::insert_point`) plus
/// `O((N + E) log N)` for A*.
///
/// # Examples
/// ```
/// use pp_geometry::{VisibilityConfig, VisibilityGraph, World2};
/// use pp_graph_search::SearchState;
/// use pp_graph_search::visibility_graph::visibility_graph_query;
/// // A wall sticking out below the bounds, so no gap is left under it.
/// let world = World2::builder([0.0, 0.0, 10.0, 10.0]).rect([4.0, -1.0], [6.0, 8.0]).build().unwrap();
/// let mut g = VisibilityGraph::from_world(&world, 0.0, &VisibilityConfig::default()).unwrap();
/// let (path, _) = visibility_graph_query(&mut g, [1.0, 1.0], [9.0, 1.0], &mut SearchState::new());
/// let path = path.unwrap();
/// assert_eq!(path.points, vec![[1.0, 1.0], [4.0, 8.0], [6.0, 8.0], [9.0, 1.0]]);
/// assert!((path.cost - (2.0 * 58f64.sqrt() + 2.0)).abs() < 1e-12);
/// ```
pub fn visibility_graph_query(
    graph: &mut VisibilityGraph,
    start: [f64; 2],
    goal: [f64; 2],
    state: &mut SearchState,
) -> (Option<VisibilityPath>, SearchStats) {
    graph.clear_inserted();
    let s = graph.insert_point(start);
    let t = graph.insert_point(goal);
    let g: &VisibilityGraph = graph;
    let h = |n: usize| {
        let p = g.node(n);
        ((p[0] - goal[0]).powi(2) + (p[1] - goal[1]).powi(2)).sqrt()
    };
    let (path, stats) = astar(g, s, &t, &h, state, &mut NoTrace);
    let path = path.map(|p| VisibilityPath { points: p.nodes.iter().map(|&i| g.node(i)).collect(), cost: p.cost });
    (path, stats)
}

/// Visibility-graph planner for a disc robot of radius `radius` in `world`: grows the
/// obstacles (see `VisibilityGraph::from_world` and `config`), connects start and goal and
/// returns the shortest path on the graph.
///
/// Every returned path is checked independently before it is returned: every waypoint
/// passes `world.point_valid(p, radius)` and every segment `world.segment_valid(a, b,
/// radius)` (so it lies inside the bounds and keeps more than `radius` from every
/// obstacle). A path that fails (with `r + margin = 0` a shortest path touches the
/// obstacles, which the world's rule rejects) is searched again on obstacles grown by a
/// larger margin (first `1e-6 · (1 + max |coordinate|)`, then ten times more, at most
/// [`MARGIN_RETRIES`] times); if none passes, the answer is `None`, never an invalid path.
///
/// # Errors
/// [`GeometryError::InvalidEndpoint`] when `start` or `goal` is not a valid robot position
/// (`world.point_valid(p, radius)` is false), and the errors of `VisibilityGraph::from_world`
/// (negative or NaN radius, bad config). "No path" is `Ok((None, stats))`.
///
/// # Examples
/// ```
/// use pp_geometry::{VisibilityConfig, World2};
/// use pp_graph_search::visibility_graph::visibility_graph_path;
/// let world = World2::builder([0.0, 0.0, 10.0, 10.0]).circle([5.0, 5.0], 1.0).build().unwrap();
/// let cfg = VisibilityConfig { margin: 1e-9, ..VisibilityConfig::default() };
/// let (path, stats) = visibility_graph_path(&world, 0.5, [1.0, 5.0], [9.0, 5.0], &cfg).unwrap();
/// let path = path.unwrap();
/// // Exact optimum around the grown disc of radius 1.5: 2·√(4² − 1.5²) + 1.5·(π − 2·acos(1.5/4)) ≈ 8.5694;
/// // the circumscribed 32-gon adds at most 0.49%.
/// assert!(path.cost > 8.5693 && path.cost < 8.5694 / (std::f64::consts::PI / 32.0).cos());
/// assert!(path.points.windows(2).all(|e| world.segment_valid(e[0], e[1], 0.5)));
/// assert_eq!(stats.graph_nodes, 34); // 32 polygon vertices + start + goal
/// ```
pub fn visibility_graph_path(
    world: &World2,
    radius: f64,
    start: [f64; 2],
    goal: [f64; 2],
    config: &VisibilityConfig,
) -> Result<(Option<VisibilityPath>, VisibilityStats), GeometryError> {
    let mut graph = VisibilityGraph::from_world(world, radius, config)?;
    for (what, p) in [("start", start), ("goal", goal)] {
        if !world.point_valid(p, radius) {
            let reason = if !p.iter().all(|v| v.is_finite()) {
                "not finite".to_string()
            } else if !world.in_bounds(p) {
                "outside the bounds".to_string()
            } else {
                let c = world.clearance(p);
                format!("collides with obstacle {} (distance {})", c.obstacle.unwrap_or(usize::MAX), c.distance)
            };
            return Err(GeometryError::InvalidEndpoint { what, point: p.to_vec(), radius, reason });
        }
    }
    let mut state = SearchState::new();
    let mut margin = config.margin;
    let mut stats = VisibilityStats::default();
    for attempt in 0..=MARGIN_RETRIES {
        if 0 < attempt {
            // The path failed the exact check (it touches an obstacle: r + margin = 0, or
            // the margin is below the segment test's tolerance): grow the obstacles more.
            margin = (10.0 * margin).max(retry_margin_floor(world));
            graph = VisibilityGraph::from_world(world, radius, &VisibilityConfig { margin, ..config.clone() })?;
        }
        let (path, search) = visibility_graph_query(&mut graph, start, goal, &mut state);
        stats.graph_nodes = graph.n_nodes();
        stats.graph_edges = graph.n_edges();
        stats.search.expanded += search.expanded;
        stats.search.generated += search.generated;
        stats.search.path_nodes = search.path_nodes;
        stats.search.max_open = stats.search.max_open.max(search.max_open);
        let Some(path) = path else { return Ok((None, stats)) };
        if path_valid_in(world, &path.points, radius) {
            return Ok((Some(path), stats));
        }
    }
    // Never returned: a path the world's own check rejects.
    Ok((None, stats))
}

/// How many times [`visibility_graph_path`] regrows the obstacles with a larger margin
/// when the graph's path fails `World2::segment_valid`.
pub const MARGIN_RETRIES: usize = 3;

/// The first retry margin: 1e-6 × (1 + largest coordinate of the world), the margin the
/// property tests found safe (see `pp_geometry::visibility`, Known limits).
fn retry_margin_floor(world: &World2) -> f64 {
    let b = world.bounds();
    let scale = world.obstacles().iter().flat_map(|o| o.aabb()).chain(b).fold(0.0f64, |m, v| m.max(v.abs()));
    1e-6 * (1.0 + scale)
}

/// The independent check of a returned path: every waypoint and every segment valid for a
/// disc of radius `radius` by the world's own exact test (bounds included).
fn path_valid_in(world: &World2, points: &[[f64; 2]], radius: f64) -> bool {
    points.iter().all(|&p| world.point_valid(p, radius))
        && points.windows(2).all(|w| world.segment_valid(w[0], w[1], radius))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world() -> World2 {
        // A closed box of four walls around (15, 15), a circle near the start.
        World2::builder([0.0, 0.0, 20.0, 20.0])
            .rect([12.0, 12.0], [18.0, 13.0])
            .rect([12.0, 17.0], [18.0, 18.0])
            .rect([12.0, 12.0], [13.0, 18.0])
            .rect([17.0, 12.0], [18.0, 18.0])
            .circle([3.0, 3.0], 1.0)
            .build()
            .unwrap()
    }

    #[test]
    fn bad_endpoints_are_typed_errors() {
        let w = world();
        let cfg = VisibilityConfig { margin: 1e-6, ..VisibilityConfig::default() };
        let e = visibility_graph_path(&w, 0.5, [3.0, 3.5], [8.0, 8.0], &cfg).unwrap_err();
        assert!(matches!(e, GeometryError::InvalidEndpoint { what: "start", .. }), "{e}");
        let e = visibility_graph_path(&w, 0.5, [8.0, 8.0], [25.0, 8.0], &cfg).unwrap_err();
        assert!(
            matches!(e, GeometryError::InvalidEndpoint { what: "goal", ref reason, .. } if reason == "outside the bounds")
        );
        let e = visibility_graph_path(&w, 0.5, [f64::NAN, 8.0], [9.0, 8.0], &cfg).unwrap_err();
        assert!(matches!(e, GeometryError::InvalidEndpoint { ref reason, .. } if reason == "not finite"));
        assert!(matches!(
            visibility_graph_path(&w, -1.0, [8.0, 8.0], [9.0, 8.0], &cfg),
            Err(GeometryError::NegativeRadius { .. })
        ));
    }

    /// Issue 17: a rectangle spanning the world's whole height leaves no way around it,
    /// but the search returned a path along the wall's edge just outside the bounds
    /// (`(4.0, 10.0000000003)` with margin 1e-9), or touching it (margin 0).
    #[test]
    fn wall_across_the_whole_world_has_no_path() {
        for margin in [0.0, 1e-9, 1e-6] {
            for (lo, hi) in [([4.0, 0.0], [6.0, 10.0]), ([4.0, 0.0], [6.0, 11.0]), ([4.0, -1.0], [6.0, 10.0])] {
                let w = World2::builder([0.0, 0.0, 10.0, 10.0]).rect(lo, hi).build().unwrap();
                let cfg = VisibilityConfig { margin, ..VisibilityConfig::default() };
                for r in [0.0, 0.25] {
                    let (p, _) = visibility_graph_path(&w, r, [1.0, 5.0], [9.0, 5.0], &cfg).unwrap();
                    assert_eq!(p, None, "margin {margin} wall {lo:?}..{hi:?} radius {r}");
                }
            }
        }
    }

    #[test]
    fn returned_paths_pass_the_exact_check_even_with_zero_margin() {
        // Margin 0: the shortest path on the graph touches the wall's corners, which the
        // world's rule "touching collides" rejects; the retry returns a valid path just
        // longer than the supremum 2·√(3² + 3²) + 2 = 10.485.
        let w = World2::builder([0.0, 0.0, 10.0, 10.0]).rect([4.0, 0.0], [6.0, 8.0]).build().unwrap();
        let cfg = VisibilityConfig { margin: 0.0, ..VisibilityConfig::default() };
        let (p, _) = visibility_graph_path(&w, 0.0, [1.0, 5.0], [9.0, 5.0], &cfg).unwrap();
        let p = p.unwrap();
        assert!(p.points.windows(2).all(|s| w.segment_valid(s[0], s[1], 0.0)));
        let supremum = 2.0 * 18f64.sqrt() + 2.0;
        assert!(supremum < p.cost && p.cost < supremum + 1e-4, "{}", p.cost);
    }

    #[test]
    fn enclosed_goal_has_no_path_and_free_line_is_straight() {
        let w = world();
        let cfg = VisibilityConfig { margin: 1e-6, ..VisibilityConfig::default() };
        let (none, _) = visibility_graph_path(&w, 0.3, [8.0, 8.0], [15.0, 15.0], &cfg).unwrap();
        assert_eq!(none, None);
        let (p, _) = visibility_graph_path(&w, 0.3, [1.0, 10.0], [10.0, 10.0], &cfg).unwrap();
        let p = p.unwrap();
        assert_eq!(p.points, vec![[1.0, 10.0], [10.0, 10.0]]);
        assert!((p.cost - 9.0).abs() < 1e-12);
        // Around the box: longer than the straight line, every segment valid for the robot.
        let (p, _) = visibility_graph_path(&w, 0.3, [10.0, 15.0], [19.5, 15.0], &cfg).unwrap();
        let p = p.unwrap();
        assert!(p.cost > 9.5);
        assert!(p.points.windows(2).all(|e| w.segment_valid(e[0], e[1], 0.3)));
    }
}
