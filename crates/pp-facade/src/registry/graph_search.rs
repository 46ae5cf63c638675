//! Graph search on grids (pp-graph-search): every [`Algorithm`] of the crate.

use std::collections::BTreeMap;
use std::time::Instant;

use pp_graph_search::{
    Algorithm, GridSearchParams, HeuristicKind, NoTrace, SearchState, SearchStats, Trace, search_grid2, search_grid3,
};

use super::{ParamDoc, Params, PlannerInfo, SpaceKind, grid_query, query_error};
use crate::{Exploration, FacadeError, PathFrame, Report, Scenario, Space};

const GRID: &[SpaceKind] = &[SpaceKind::Grid];
const GRIDS: &[SpaceKind] = &[SpaceKind::Grid, SpaceKind::Voxel];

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
            applies_to: if Algorithm::UNIT_GRID2.contains(&a) { GRID } else { GRIDS },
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
    let algorithm: Algorithm = info.name.parse()?;
    let mut p = GridSearchParams::default();
    if let Some(h) = params.string("heuristic")? {
        p.heuristic = h.parse::<HeuristicKind>().map_err(|e| params.error("heuristic", e.to_string()))?;
    }
    p.weight = params.float("weight", p.weight)?;
    if let Space::Voxel(v) = &scenario.space {
        let &(start, goal) = v.queries.get(query).ok_or_else(|| query_error(scenario, query))?;
        let mut state = SearchState::with_capacity(v.grid.n_cells());
        let t = Instant::now();
        let (path, stats) = search_grid3(&v.grid, v.movement, start, &[goal], algorithm, &p, &mut state, &mut NoTrace)?;
        let time_us = t.elapsed().as_secs_f64() * 1e6;
        let cells = path.as_ref().map(|p| {
            p.nodes
                .iter()
                .map(|&n| {
                    let c = v.grid.cell(n);
                    vec![f64::from(c.x), f64::from(c.y), f64::from(c.z)]
                })
                .collect()
        });
        return Ok(report(cells, path.map(|p| p.cost), &stats, time_us, Exploration::default()));
    }
    let (g, start, goal) = grid_query(scenario, query)?;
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
    let cells = path.as_ref().map(|p| {
        p.nodes
            .iter()
            .map(|&n| {
                let c = g.grid.cell(n);
                vec![f64::from(c.x), f64::from(c.y)]
            })
            .collect()
    });
    Ok(report(cells, path.map(|p| p.cost), &stats, time_us, exploration))
}

fn report(
    cells: Option<Vec<Vec<f64>>>,
    cost: Option<f64>,
    stats: &SearchStats,
    time_us: f64,
    exploration: Exploration,
) -> Report {
    let mut s = BTreeMap::new();
    s.insert("expanded".to_owned(), stats.expanded as f64);
    s.insert("generated".to_owned(), stats.generated as f64);
    s.insert("max_open".to_owned(), stats.max_open as f64);
    Report {
        solved: cells.is_some(),
        path: cells.unwrap_or_default(),
        frame: PathFrame::Cells,
        path_length: cost.unwrap_or(0.0),
        nodes_explored: stats.expanded,
        time_us,
        stats: s,
        exploration,
        ..Report::default()
    }
}
