//! Sampling planners (pp-sampling) for a disc robot in the plane: on continuous worlds,
//! and on grid maps through a world of boxes.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use pp_geometry::ShortcutConfig;
use pp_sampling::{
    BitStarConfig, DiscSpace, RrtConfig, RrtConnectConfig, RrtStarConfig, SamplingResult, bit_star, informed_rrt_star,
    rrt, rrt_connect, rrt_star, shortcut,
};

use super::{ParamDoc, Params, PlannerInfo, SpaceKind, plane_problem};
use crate::{Exploration, FacadeError, PathFrame, Report, Scenario};

const BOTH: &[SpaceKind] = &[SpaceKind::Continuous, SpaceKind::Grid];

const STEP: ParamDoc = ParamDoc {
    key: "step",
    default: "1.0 (4.0 cells on grids)",
    doc: "largest extension of the tree per iteration, world units (cells on grids)",
};
const GOAL_BIAS: ParamDoc =
    ParamDoc { key: "goal_bias", default: "0.1", doc: "probability of sampling the goal, in [0, 1]" };
const GOAL_TOLERANCE: ParamDoc = ParamDoc {
    key: "goal_tolerance",
    default: "the query's goal_tolerance, else 1.0 (0.5 cells on grids)",
    doc: "distance within which the goal is connected, world units",
};
const MAX_ITERATIONS: ParamDoc = ParamDoc {
    key: "max_iterations",
    default: "100000 (rrt, rrt-connect), 10000 (rrt-star, informed-rrt-star), 1000000 (bit-star)",
    doc: "iteration budget",
};
const MAX_TIME_MS: ParamDoc = ParamDoc {
    key: "max_time_ms",
    default: "none",
    doc: "wall-time budget, milliseconds (non-deterministic when it binds)",
};
const STOP_AT_FIRST: ParamDoc = ParamDoc {
    key: "stop_at_first_solution",
    default: "false",
    doc: "optimising planners stop at their first solution",
};
const REWIRE: ParamDoc = ParamDoc {
    key: "rewire_factor",
    default: "1.1",
    doc: "multiplier of the asymptotically optimal connection radius",
};
const BATCH: ParamDoc = ParamDoc { key: "batch_size", default: "100", doc: "samples per BIT* batch" };
const BATCHES: ParamDoc = ParamDoc { key: "max_batches", default: "100", doc: "BIT* batch budget" };
const SHORTCUT: ParamDoc = ParamDoc {
    key: "shortcut",
    default: "false",
    doc: "shortcut the returned path (every new edge re-validated with the same collision checker)",
};

const RRT_PARAMS: &[ParamDoc] = &[STEP, GOAL_BIAS, GOAL_TOLERANCE, MAX_ITERATIONS, MAX_TIME_MS, SHORTCUT];
const CONNECT_PARAMS: &[ParamDoc] = &[STEP, MAX_ITERATIONS, MAX_TIME_MS, SHORTCUT];
const STAR_PARAMS: &[ParamDoc] =
    &[STEP, GOAL_BIAS, GOAL_TOLERANCE, MAX_ITERATIONS, MAX_TIME_MS, STOP_AT_FIRST, REWIRE, SHORTCUT];
const BIT_PARAMS: &[ParamDoc] = &[BATCH, BATCHES, MAX_ITERATIONS, MAX_TIME_MS, STOP_AT_FIRST, REWIRE, SHORTCUT];

pub(super) fn planners() -> Vec<PlannerInfo> {
    let p = |name, params| PlannerInfo {
        name,
        family: "sampling",
        optimal: false,
        applies_to: BOTH,
        params,
        unit_grid_only: false,
    };
    vec![
        p("rrt", RRT_PARAMS),
        p("rrt-star", STAR_PARAMS),
        p("rrt-connect", CONNECT_PARAMS),
        p("informed-rrt-star", STAR_PARAMS),
        p("bit-star", BIT_PARAMS),
    ]
}

fn max_time(params: &Params<'_>) -> Result<Option<Duration>, FacadeError> {
    let Some(v) = params.table.get("max_time_ms") else { return Ok(None) };
    let t = params.float("max_time_ms", 0.0)?;
    if !(t.is_finite() && 0.0 <= t) {
        return Err(params.error("max_time_ms", format!("expected a finite number of milliseconds >= 0, found {v}")));
    }
    Ok(Some(Duration::from_secs_f64(t / 1e3)))
}

pub(super) fn run(
    info: &PlannerInfo,
    scenario: &Scenario,
    query: usize,
    params: &Params<'_>,
    options: &crate::RunOptions,
) -> Result<Report, FacadeError> {
    let problem = plane_problem(scenario, query)?;
    let space = DiscSpace::new(&problem.world, problem.radius)?;
    let (default_step, default_tolerance) = if problem.from_grid { (4.0, 0.5) } else { (1.0, 1.0) };
    let step = params.float("step", default_step)?;
    let goal_tolerance = params.float("goal_tolerance", problem.goal_tolerance.unwrap_or(default_tolerance))?;
    let record = options.record;
    let (s, g, seed) = (problem.start, problem.goal, options.seed);
    let t = Instant::now();
    let result: SamplingResult<2> = match info.name {
        "rrt" => {
            let d = RrtConfig::default();
            let c = RrtConfig {
                step,
                goal_bias: params.float("goal_bias", d.goal_bias)?,
                goal_tolerance,
                max_iterations: params.uint("max_iterations", d.max_iterations)?,
                max_time: max_time(params)?,
                record_tree: record,
            };
            rrt(&space, s, g, &c, seed)?
        }
        "rrt-connect" => {
            let d = RrtConnectConfig::default();
            let c = RrtConnectConfig {
                step,
                max_iterations: params.uint("max_iterations", d.max_iterations)?,
                max_time: max_time(params)?,
                record_tree: record,
            };
            rrt_connect(&space, s, g, &c, seed)?
        }
        "rrt-star" | "informed-rrt-star" => {
            let d = RrtStarConfig::default();
            let c = RrtStarConfig {
                step,
                goal_bias: params.float("goal_bias", d.goal_bias)?,
                goal_tolerance,
                max_iterations: params.uint("max_iterations", d.max_iterations)?,
                max_time: max_time(params)?,
                rewire_factor: params.float("rewire_factor", d.rewire_factor)?,
                stop_at_first_solution: params.boolean("stop_at_first_solution", d.stop_at_first_solution)?,
                record_tree: record,
                ..d
            };
            if info.name == "rrt-star" {
                rrt_star(&space, s, g, &c, seed)?
            } else {
                informed_rrt_star(&space, s, g, &c, seed)?
            }
        }
        _ => {
            let d = BitStarConfig::default();
            let c = BitStarConfig {
                batch_size: params.uint("batch_size", d.batch_size as u64)? as usize,
                max_batches: params.uint("max_batches", d.max_batches)?,
                max_iterations: params.uint("max_iterations", d.max_iterations)?,
                max_time: max_time(params)?,
                rewire_factor: params.float("rewire_factor", d.rewire_factor)?,
                stop_at_first_solution: params.boolean("stop_at_first_solution", d.stop_at_first_solution)?,
                record_tree: record,
            };
            bit_star(&space, s, g, &c, seed)?
        }
    };
    let mut path = result.path;
    let mut stats = BTreeMap::new();
    if params.boolean("shortcut", false)?
        && let Some(p) = &path
    {
        let (short, sc) = shortcut(&space, p, &ShortcutConfig::default(), seed);
        stats.insert("cost_before_shortcut".to_owned(), p.cost);
        stats.insert("shortcut_edges_checked".to_owned(), sc.validity_checks as f64);
        path = Some(short);
    }
    let time_us = t.elapsed().as_secs_f64() * 1e6;
    let st = &result.stats;
    stats.insert("iterations".to_owned(), st.iterations as f64);
    stats.insert("tree_size".to_owned(), st.tree_size as f64);
    stats.insert("collision_checks".to_owned(), st.collision_checks as f64);
    if let Some(f) = st.first_solution_us {
        stats.insert("first_solution_us".to_owned(), f as f64);
    }
    Ok(Report {
        solved: path.is_some(),
        path: path.as_ref().map(|p| p.states.iter().map(|s| s.to_vec()).collect()).unwrap_or_default(),
        frame: PathFrame::Points,
        path_length: path.as_ref().map_or(0.0, |p| p.cost),
        nodes_explored: st.tree_size,
        time_us,
        stats,
        exploration: Exploration {
            tree: result.tree_edges,
            cost_history: result.stats.cost_history.clone(),
            ..Exploration::default()
        },
        ..Report::default()
    })
}
