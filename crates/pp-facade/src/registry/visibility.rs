//! The visibility graph (pp-geometry builds it, pp-graph-search searches it): exact
//! shortest paths among polygonal obstacles grown for the robot's radius.

use std::collections::BTreeMap;
use std::time::Instant;

use pp_geometry::VisibilityConfig;
use pp_graph_search::visibility_graph::visibility_graph_path;

use super::{ParamDoc, Params, PlannerInfo, SpaceKind, plane_problem};
use crate::{FacadeError, PathFrame, Report, Scenario};

const CONTINUOUS: &[SpaceKind] = &[SpaceKind::Continuous];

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
        applies_to: CONTINUOUS,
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
    let (path, stats) = visibility_graph_path(&problem.world, problem.radius, problem.start, problem.goal, &config)?;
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
