//! Car scenarios: Hybrid A* (pp-graph-search) on grid maps, and RRT, RRT*, RRT-Connect, BIT*
//! (pp-sampling's car planners on Dubins or Reeds–Shepp curves) on grids and worlds.
//!
//! A car report's path is the curve sampled as poses `[x, y, θ]` at most [`POSE_SPACING`] apart
//! in arc length (every segment end included, so cusps are exact); `path_length` is the curve's
//! length; `stats` has `cusps` (changes between forward and reverse) beside the planner's
//! counters.

use std::collections::BTreeMap;
use std::time::Instant;

use pp_geometry::footprint::GridSpace;
use pp_geometry::se2::{CurvePath, CurveSegment, Pose2};
use pp_graph_search::hybrid_astar::{GridOccupancy, HybridAstar, HybridAstarConfig};
use pp_sampling::{
    CarRrtConfig, CarRrtConnectConfig, CarRrtStarConfig, CarSpace, CurveKind, CurveSpace, SamplingResult,
    car_path_curves, car_rrt, car_rrt_connect, car_rrt_star,
};

use super::{ParamDoc, Params, PlannerInfo, SpaceKind, query_error};
use crate::{CarScenario, CarWorld, Exploration, FacadeError, PathFrame, Report, Scenario, Space};

/// Largest arc length between two poses of a car report's path, in the scenario's units.
pub const POSE_SPACING: f64 = 0.25;

const HYBRID_PARAMS: &[ParamDoc] = &[
    ParamDoc { key: "theta_bins", default: "72", doc: "heading bins of the (x, y, θ) grid, 4..=1024" },
    ParamDoc {
        key: "primitive_length",
        default: "0: the shortest length ≥ the cell diagonal on which an arc turns whole bins",
        doc: "length of every motion primitive, cells",
    },
    ParamDoc { key: "reverse_penalty", default: "2.0", doc: "cost multiplier for reversing, >= 1" },
    ParamDoc { key: "turn_penalty", default: "1.05", doc: "cost multiplier for arcs, >= 1" },
    ParamDoc { key: "gear_change_penalty", default: "2.0", doc: "cost added per change of direction, cells" },
    ParamDoc { key: "analytic_expansion", default: "true", doc: "try Dubins / Reeds–Shepp shots to the goal" },
    ParamDoc { key: "analytic_ratio", default: "3.5", doc: "shots every ⌊h / (ratio · cell)⌋ expansions, > 0" },
    ParamDoc { key: "obstacle_heuristic", default: "true", doc: "use the 2D grid-distance heuristic" },
    ParamDoc { key: "max_expansions", default: "1000000", doc: "expansion budget" },
];

/// Hybrid A*, on car scenarios only.
pub(super) fn planners() -> Vec<PlannerInfo> {
    vec![PlannerInfo {
        name: "hybrid-astar",
        family: "car",
        optimal: false,
        applies_to: &[SpaceKind::Car],
        params: HYBRID_PARAMS,
        unit_grid_only: false,
    }]
}

fn planner_error(info: &PlannerInfo, scenario: &Scenario, params: &Params<'_>, message: String) -> FacadeError {
    FacadeError::Planner {
        file: scenario.file.clone(),
        line: params.table_line(),
        algorithm: info.name.to_owned(),
        message,
    }
}

/// Runs `info` on a car scenario's query.
pub(super) fn run(
    info: &PlannerInfo,
    scenario: &Scenario,
    query: usize,
    params: &Params<'_>,
    options: &crate::RunOptions,
) -> Result<Report, FacadeError> {
    let Space::Car(car) = &scenario.space else { return Err(super::not_applicable(info.name, &scenario.space)) };
    let q = car.queries.get(query).ok_or_else(|| query_error(scenario, query))?;
    let mut report = if info.name == "hybrid-astar" {
        hybrid(info, scenario, car, q, params)?
    } else {
        curves(info, car, q, params, options)?
    };
    // On a map with a world frame: the positions and the length in metres too.
    if let Some(frame) = &car.frame {
        report.length_m = report.solved.then_some(report.path_length * frame.resolution);
        report.path_m = Some(
            report
                .path
                .iter()
                .map(|p| {
                    let (x, y) = frame.point_to_world(p[0], p[1]);
                    [x, y]
                })
                .collect(),
        );
    }
    Ok(report)
}

/// The sampling planners on a car scenario's query.
fn curves(
    info: &PlannerInfo,
    car: &CarScenario,
    q: &crate::CarQuery,
    params: &Params<'_>,
    options: &crate::RunOptions,
) -> Result<Report, FacadeError> {
    for key in ["shortcut", "resolution"] {
        params.refuse(key, "car paths are curves between the planner's states; it applies to other spaces")?;
    }
    let kind = if car.reverse { CurveKind::ReedsShepp } else { CurveKind::Dubins };
    let bounds = car.bounds();
    match &car.world {
        CarWorld::Grid(g) => {
            let occ = GridOccupancy::new(g, 1.0);
            let world = GridSpace(&occ);
            let space =
                CarSpace::with_margin(&world, bounds, car.footprint, car.min_turning_radius, kind, car.sweep_margin)?;
            sample(info.name, &space, q, params, options)
        }
        CarWorld::World(w) => {
            let space =
                CarSpace::with_margin(w, bounds, car.footprint, car.min_turning_radius, kind, car.sweep_margin)?;
            sample(info.name, &space, q, params, options)
        }
    }
}

fn hybrid(
    info: &PlannerInfo,
    scenario: &Scenario,
    car: &CarScenario,
    q: &crate::CarQuery,
    params: &Params<'_>,
) -> Result<Report, FacadeError> {
    let CarWorld::Grid(grid) = &car.world else {
        return Err(planner_error(
            info,
            scenario,
            params,
            "hybrid-astar plans on a grid map; this car is in a [world]".into(),
        ));
    };
    let d = HybridAstarConfig::default();
    let theta_bins = params.uint("theta_bins", u64::from(d.theta_bins))?;
    let config = HybridAstarConfig {
        footprint: car.footprint,
        min_turning_radius: car.min_turning_radius,
        reverse: car.reverse,
        cell_size: 1.0,
        theta_bins: u32::try_from(theta_bins).map_err(|e| params.error("theta_bins", e.to_string()))?,
        primitive_length: params.float("primitive_length", d.primitive_length)?,
        reverse_penalty: params.float("reverse_penalty", d.reverse_penalty)?,
        turn_penalty: params.float("turn_penalty", d.turn_penalty)?,
        gear_change_penalty: params.float("gear_change_penalty", d.gear_change_penalty)?,
        sweep_margin: car.sweep_margin,
        analytic_expansion: params.boolean("analytic_expansion", d.analytic_expansion)?,
        analytic_ratio: params.float("analytic_ratio", d.analytic_ratio)?,
        obstacle_heuristic: params.boolean("obstacle_heuristic", d.obstacle_heuristic)?,
        max_expansions: usize::try_from(params.uint("max_expansions", d.max_expansions as u64)?)
            .map_err(|e| params.error("max_expansions", e.to_string()))?,
    };
    let pose = |s: [f64; 3]| Pose2::new(s[0], s[1], s[2]);
    let t = Instant::now();
    let mut planner =
        HybridAstar::new(grid, config).map_err(|e| planner_error(info, scenario, params, e.to_string()))?;
    let (found, st) =
        planner.plan(pose(q.start), pose(q.goal)).map_err(|e| planner_error(info, scenario, params, e.to_string()))?;
    let time_us = t.elapsed().as_secs_f64() * 1e6;
    let mut stats = BTreeMap::new();
    stats.insert("expansions".to_owned(), st.expansions as f64);
    stats.insert("generated".to_owned(), st.generated as f64);
    stats.insert("checked_poses".to_owned(), st.checked_poses as f64);
    stats.insert("shots".to_owned(), st.shots as f64);
    stats.insert("limit_reached".to_owned(), f64::from(u8::from(st.limit_reached)));
    let mut report = Report { frame: PathFrame::Points, nodes_explored: st.expansions, time_us, ..Report::default() };
    if let Some(found) = found {
        stats.insert("cost".to_owned(), found.cost);
        stats.insert("cusps".to_owned(), found.cusps as f64);
        report.solved = true;
        report.path_length = found.path.length();
        report.path = poses(&found.path);
    }
    report.stats = stats;
    Ok(report)
}

/// The curve's poses, at most [`POSE_SPACING`] apart, as `[x, y, θ]`.
fn poses(path: &CurvePath) -> Vec<Vec<f64>> {
    path.sample(POSE_SPACING).into_iter().map(|p| p.to_array().to_vec()).collect()
}

fn cusps_of(curves: &[CurvePath]) -> usize {
    let segs: Vec<&CurveSegment> = curves.iter().flat_map(|c| c.segments()).collect();
    segs.windows(2).filter(|w| w[0].gear != w[1].gear).count()
}

// `..d` on configs whose every field is set today keeps the defaults of fields added later.
#[allow(clippy::needless_update)]
fn sample<S: CurveSpace>(
    name: &str,
    space: &S,
    q: &crate::CarQuery,
    params: &Params<'_>,
    options: &crate::RunOptions,
) -> Result<Report, FacadeError> {
    let step = super::sampling::optional_positive(params, "step")?;
    let goal_tolerance = super::sampling::optional_positive(params, "goal_tolerance")?;
    let record_tree = options.record;
    let (s, g, seed) = (q.start, q.goal, options.seed);
    let t = Instant::now();
    let result: SamplingResult<3> = match name {
        "rrt" => {
            let d = CarRrtConfig::default();
            let c = CarRrtConfig {
                step,
                goal_bias: params.float("goal_bias", d.goal_bias)?,
                goal_tolerance,
                termination: super::sampling::termination(params, d.termination.clone())?,
                record_tree,
                ..d
            };
            car_rrt(space, s, g, &c, seed)?
        }
        "rrt-connect" => {
            let d = CarRrtConnectConfig::default();
            let termination = super::sampling::termination(params, d.termination.clone())?;
            car_rrt_connect(space, s, g, &CarRrtConnectConfig { step, termination, record_tree, ..d }, seed)?
        }
        "bit-star" => {
            let d = pp_sampling::BitStarConfig::default();
            let c = pp_sampling::BitStarConfig {
                batch_size: super::sampling::batch_size(params, d.batch_size)?,
                max_batches: params.uint("max_batches", d.max_batches)?,
                rewire_factor: params.float("rewire_factor", d.rewire_factor)?,
                termination: super::sampling::termination(params, d.termination.clone())?,
                stop_at_first_solution: params.boolean("stop_at_first_solution", d.stop_at_first_solution)?,
                record_tree,
                ..d
            };
            pp_sampling::car_bit_star(space, s, g, &c, seed)?
        }
        _ => {
            let d = CarRrtStarConfig::default();
            let c = CarRrtStarConfig {
                step,
                goal_bias: params.float("goal_bias", d.goal_bias)?,
                goal_tolerance,
                rewire_factor: params.float("rewire_factor", d.rewire_factor)?,
                termination: super::sampling::termination(params, d.termination.clone())?,
                stop_at_first_solution: params.boolean("stop_at_first_solution", d.stop_at_first_solution)?,
                record_tree,
                ..d
            };
            car_rrt_star(space, s, g, &c, seed)?
        }
    };
    let time_us = t.elapsed().as_secs_f64() * 1e6;
    let st = &result.stats;
    let mut stats = BTreeMap::new();
    stats.insert("iterations".to_owned(), st.iterations as f64);
    stats.insert("tree_size".to_owned(), st.tree_size as f64);
    stats.insert("collision_checks".to_owned(), st.collision_checks as f64);
    if let Some(f) = st.first_solution_us {
        stats.insert("first_solution_us".to_owned(), f as f64);
    }
    let mut report = Report {
        frame: PathFrame::Points,
        nodes_explored: st.tree_size,
        time_us,
        exploration: Exploration {
            tree: result.tree_edges.iter().map(|(a, b)| ([a[0], a[1]], [b[0], b[1]])).collect(),
            cost_history: st.cost_history.clone(),
            ..Exploration::default()
        },
        ..Report::default()
    };
    if let Some(path) = &result.path {
        // The planner certified every curve; a state that is not finite cannot be in a path.
        let curves = car_path_curves(space, path).unwrap_or_default();
        stats.insert("cusps".to_owned(), cusps_of(&curves) as f64);
        stats.insert("states".to_owned(), path.states.len() as f64);
        report.solved = true;
        report.path_length = path.cost;
        let mut out: Vec<Vec<f64>> = vec![path.states[0].to_vec()];
        for c in &curves {
            out.extend(poses(c).into_iter().skip(1));
        }
        report.path = out;
    }
    report.stats = stats;
    Ok(report)
}
