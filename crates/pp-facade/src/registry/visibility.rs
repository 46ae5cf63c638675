//! The visibility graph (pp-geometry builds it, pp-graph-search searches it): exact
//! shortest paths among polygonal obstacles grown for the robot's radius. On a grid map it
//! is the any-angle optimum among the blocked cells as boxes, the bound Theta* is measured
//! against; the graph of a map is built once and reused for its queries (the first query's
//! time includes the build).

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::time::Instant;

use pp_geometry::{GeometryError, VisibilityConfig, VisibilityGraph};
use pp_graph_search::SearchState;
use pp_graph_search::visibility_graph::{
    VisibilityPath, VisibilityStats, visibility_graph_path, visibility_graph_query,
};
use pp_grid::Grid2;

use super::{ParamDoc, Params, PlannerInfo, SpaceKind, grid_world, plane_problem};
use crate::{FacadeError, PathFrame, Report, Scenario, Space};

const BOTH: &[SpaceKind] = &[SpaceKind::Continuous, SpaceKind::Grid];

/// The visibility graph of the last grid map planned on (per thread), with its config.
type GridGraphCache = Option<(Grid2, usize, u64, VisibilityGraph)>;

thread_local! {
    static GRID_GRAPH: RefCell<GridGraphCache> = const { RefCell::new(None) };
}

/// Shortest path on a grid map's visibility graph, building (or reusing) the graph.
fn grid_path(
    scenario: &Scenario,
    start: [f64; 2],
    goal: [f64; 2],
    config: &VisibilityConfig,
) -> Result<(Option<VisibilityPath>, VisibilityStats), FacadeError> {
    let Space::Grid(g) = &scenario.space else { unreachable!("grid_path is called for grid scenarios") };
    GRID_GRAPH.with(|cache| {
        let mut cache = cache.borrow_mut();
        let fresh = !matches!(&*cache, Some((grid, k, m, _))
            if grid == &g.grid && *k == config.circle_segments && *m == config.margin.to_bits());
        if fresh {
            let world = grid_world(g)?;
            let graph = VisibilityGraph::from_world(&world, 0.0, config)?;
            *cache = Some((g.grid.clone(), config.circle_segments, config.margin.to_bits(), graph));
        }
        let Some((_, _, _, graph)) = cache.as_mut() else { unreachable!("filled above") };
        for (what, p) in [("start", start), ("goal", goal)] {
            if !graph.is_free(p) {
                return Err(FacadeError::Geometry(GeometryError::InvalidEndpoint {
                    what,
                    point: p.to_vec(),
                    radius: 0.0,
                    reason: "inside a grown obstacle".into(),
                }));
            }
        }
        let (path, search) = visibility_graph_query(graph, start, goal, &mut SearchState::new());
        Ok((path, VisibilityStats { graph_nodes: graph.n_nodes(), graph_edges: graph.n_edges(), search }))
    })
}

const PARAMS: &[ParamDoc] = &[
    ParamDoc {
        key: "circle_segments",
        default: "32",
        doc: "sides of the polygon that circumscribes each circle (and the robot disc) when growing obstacles",
    },
    ParamDoc {
        key: "margin",
        default: "1e-9",
        doc: "extra growth, world units, so returned segments pass the strict collision check",
    },
];

pub(super) fn planners() -> Vec<PlannerInfo> {
    vec![PlannerInfo {
        name: "visibility-graph",
        family: "visibility",
        optimal: true,
        applies_to: BOTH,
        params: PARAMS,
        unit_grid_only: false,
    }]
}

pub(super) fn run(
    _info: &PlannerInfo,
    scenario: &Scenario,
    query: usize,
    params: &Params<'_>,
    _options: &crate::RunOptions,
) -> Result<Report, FacadeError> {
    let problem = plane_problem(scenario, query)?;
    let d = VisibilityConfig::default();
    let config = VisibilityConfig {
        circle_segments: params.uint("circle_segments", d.circle_segments as u64)? as usize,
        margin: params.float("margin", 1e-9)?,
    };
    let t = Instant::now();
    let (path, stats) = if problem.from_grid {
        grid_path(scenario, problem.start, problem.goal, &config)?
    } else {
        visibility_graph_path(&problem.world, problem.radius, problem.start, problem.goal, &config)?
    };
    let time_us = t.elapsed().as_secs_f64() * 1e6;
    let mut s = BTreeMap::new();
    s.insert("graph_nodes".to_owned(), stats.graph_nodes as f64);
    s.insert("graph_edges".to_owned(), stats.graph_edges as f64);
    s.insert("expanded".to_owned(), stats.search.expanded as f64);
    Ok(Report {
        solved: path.is_some(),
        path: path.as_ref().map(|p| p.points.iter().map(|q| q.to_vec()).collect()).unwrap_or_default(),
        frame: PathFrame::Points,
        path_length: path.as_ref().map_or(0.0, |p| p.cost),
        nodes_explored: stats.search.expanded,
        time_us,
        stats: s,
        ..Report::default()
    })
}
