//! Graph search on grids (pp-graph-search): every [`Algorithm`] of the crate.

use std::collections::BTreeMap;
use std::time::Instant;

use pp_graph_search::{Algorithm, GridSearchParams, HeuristicKind, NoTrace, SearchState, Trace, search_grid2};

use super::{ParamDoc, Params, PlannerInfo, SpaceKind, grid_query};
use crate::{Exploration, FacadeError, PathFrame, Report, Scenario};

const GRID: &[SpaceKind] = &[SpaceKind::Grid];

const HEURISTIC: ParamDoc = ParamDoc {
    key: "heuristic",
    default: "\"auto\"",
    doc: "auto (tightest admissible: manhattan on 4-connected, octile on 8-connected), manhattan, euclidean, octile, chebyshev, zero",
};
const WEIGHT: ParamDoc =
    ParamDoc { key: "weight", default: "1.5", doc: "heuristic weight w >= 1 in f = g + w·h; cost <= w · optimal" };

const HEURISTIC_PARAMS: &[ParamDoc] = &[HEURISTIC];
const WEIGHTED_PARAMS: &[ParamDoc] = &[HEURISTIC, WEIGHT];

fn params_of(a: Algorithm) -> &'static [ParamDoc] {
    if a == Algorithm::WeightedAstar {
        WEIGHTED_PARAMS
    } else if a.uses_heuristic() {
        HEURISTIC_PARAMS
    } else {
        &[]
    }
}

pub(super) fn planners() -> Vec<PlannerInfo> {
    Algorithm::ALL
        .iter()
        .chain(Algorithm::UNIT_GRID2.iter())
        .map(|&a| PlannerInfo {
            name: a.name(),
            family: "graph-search",
            optimal: a.is_optimal(),
            applies_to: GRID,
            params: params_of(a),
            unit_grid_only: Algorithm::UNIT_GRID2.contains(&a),
        })
        .collect()
}

/// Records grid expansions of both directions in the order they happen.
#[derive(Default)]
struct OrderTrace(Vec<u32>);

impl Trace for OrderTrace {
    fn expanded(&mut self, node: usize) {
        self.0.push(node as u32);
    }
    fn expanded_backward(&mut self, node: usize) {
        self.0.push(node as u32);
    }
}

pub(super) fn run(
    info: &PlannerInfo,
    scenario: &Scenario,
    query: usize,
    params: &Params<'_>,
    options: &crate::RunOptions,
) -> Result<Report, FacadeError> {
    let (g, start, goal) = grid_query(scenario, query)?;
    let algorithm: Algorithm = info.name.parse()?;
    let mut p = GridSearchParams::default();
    if let Some(h) = params.string("heuristic")? {
        p.heuristic = h.parse::<HeuristicKind>()?;
    }
    p.weight = params.float("weight", p.weight)?;
    // Sized up front so the timed run does not pay the first allocation.
    let mut state = SearchState::with_capacity(g.grid.n_cells());
    let t = Instant::now();
    let (path, stats) = search_grid2(&g.grid, g.movement, start, &[goal], algorithm, &p, &mut state, &mut NoTrace)?;
    let time_us = t.elapsed().as_secs_f64() * 1e6;
    let mut exploration = Exploration::default();
    if options.record {
        let mut trace = OrderTrace::default();
        search_grid2(&g.grid, g.movement, start, &[goal], algorithm, &p, &mut state, &mut trace)?;
        exploration.expanded = trace.0;
    }
    let cells: Vec<Vec<f64>> = path
        .as_ref()
        .map(|p| {
            p.nodes
                .iter()
                .map(|&n| {
                    let c = g.grid.cell(n);
                    vec![f64::from(c.x), f64::from(c.y)]
                })
                .collect()
        })
        .unwrap_or_default();
    let mut s = BTreeMap::new();
    s.insert("expanded".to_owned(), stats.expanded as f64);
    s.insert("generated".to_owned(), stats.generated as f64);
    s.insert("max_open".to_owned(), stats.max_open as f64);
    Ok(Report {
        solved: path.is_some(),
        path: cells,
        frame: PathFrame::Cells,
        path_length: path.as_ref().map_or(0.0, |p| p.cost),
        nodes_explored: stats.expanded,
        time_us,
        stats: s,
        exploration,
        ..Report::default()
    })
}
