//! Sampling planners (pp-sampling) on every continuous space: a disc robot in the plane
//! (continuous worlds, and grid maps through a world of boxes), a sphere robot in 3D, and
//! planar arms in joint space.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use pp_geometry::ShortcutConfig;
use pp_sampling::{
    AbitStarConfig, ArmSpace, BitStarConfig, DiscSpace, RrtConfig, RrtConnectConfig, RrtStarConfig, SamplingResult,
    SphereSpace, StateSpace, Termination, VoxelSpace, abit_star, bit_star, informed_rrt_star, rrt, rrt_connect,
    rrt_star, shortcut,
};

use super::{ParamDoc, Params, PlannerInfo, SpaceKind, plane_problem, query_error};
use crate::{ArmScenario, Exploration, FacadeError, PathFrame, Report, Scenario, Space};

const SPACES: &[SpaceKind] =
    &[SpaceKind::Continuous, SpaceKind::Grid, SpaceKind::Sphere, SpaceKind::Arm, SpaceKind::Voxel];
/// RRT, RRT* and RRT-Connect also drive cars (`registry/car.rs`).
const CAR_SPACES: &[SpaceKind] =
    &[SpaceKind::Continuous, SpaceKind::Grid, SpaceKind::Sphere, SpaceKind::Arm, SpaceKind::Car, SpaceKind::Voxel];

/// The joint-space resolution of the seeds' arm checks, radians (π/100). Arm motions are
/// certified by default (clearance bounds, no sampling); the parameter `resolution` switches a
/// planner to checks at a resolution such as this one, for comparison.
///
/// ```
/// assert!((pp_facade::ARM_RESOLUTION * 100.0 - std::f64::consts::PI).abs() < 1e-12);
/// ```
pub const ARM_RESOLUTION: f64 = std::f64::consts::PI / 100.0;

const STEP: ParamDoc = ParamDoc {
    key: "step",
    default: "0.2 × the diagonal of the space's bounds (OMPL's range)",
    doc: "largest extension of the tree per iteration, world units (cells on grids, radians on arms)",
};
const RESOLUTION: ParamDoc = ParamDoc {
    key: "resolution",
    default: "none: arm motions are certified (clearance bounds, Schwarzer-Saha-Latombe)",
    doc: "arms only: check motions at this joint resolution instead, radians (discretised: may miss thin obstacles)",
};
const GOAL_BIAS: ParamDoc =
    ParamDoc { key: "goal_bias", default: "0.05", doc: "probability of sampling the goal, in [0, 1]" };
const GOAL_TOLERANCE: ParamDoc = ParamDoc {
    key: "goal_tolerance",
    default: "the query's goal_tolerance, else the step",
    doc: "distance within which the goal is connected, world units",
};
const MAX_ITERATIONS: ParamDoc = ParamDoc {
    key: "max_iterations",
    default: "1000000, with the time budget; given alone, the run has no time budget (reproducible)",
    doc: "iteration budget",
};
const MAX_TIME_MS: ParamDoc = ParamDoc {
    key: "max_time_ms",
    default: "1000 (rrt-star, informed-rrt-star, bit-star, abit-star), 10000 (rrt, rrt-connect); none when only max_iterations is given",
    doc: "wall-time budget, milliseconds (non-deterministic when it binds)",
};
const COST_THRESHOLD: ParamDoc = ParamDoc {
    key: "cost_threshold",
    default: "none",
    doc: "stop once the best path costs at most this much (OMPL's cost threshold)",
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
const BATCHES: ParamDoc = ParamDoc { key: "max_batches", default: "10000", doc: "BIT* / ABIT* batch budget" };
const SHORTCUT: ParamDoc = ParamDoc {
    key: "shortcut",
    default: "false",
    doc: "shortcut the returned path (every new edge re-validated with the same collision checker)",
};

const RRT_PARAMS: &[ParamDoc] = &[STEP, GOAL_BIAS, GOAL_TOLERANCE, MAX_ITERATIONS, MAX_TIME_MS, SHORTCUT, RESOLUTION];
const CONNECT_PARAMS: &[ParamDoc] = &[STEP, MAX_ITERATIONS, MAX_TIME_MS, SHORTCUT, RESOLUTION];
const STAR_PARAMS: &[ParamDoc] = &[
    STEP,
    GOAL_BIAS,
    GOAL_TOLERANCE,
    MAX_ITERATIONS,
    MAX_TIME_MS,
    COST_THRESHOLD,
    STOP_AT_FIRST,
    REWIRE,
    SHORTCUT,
    RESOLUTION,
];
const GOAL_REGION: ParamDoc = ParamDoc {
    key: "goal_tolerance",
    default: "0: the goal state (the query's goal_tolerance is not used)",
    doc: "radius of the goal region (OMPL's GoalRegion): the path ends at the first state within it, world units",
};
const BIT_PARAMS: &[ParamDoc] = &[
    BATCH,
    BATCHES,
    GOAL_REGION,
    MAX_ITERATIONS,
    MAX_TIME_MS,
    COST_THRESHOLD,
    STOP_AT_FIRST,
    REWIRE,
    SHORTCUT,
    RESOLUTION,
];

pub(super) fn planners() -> Vec<PlannerInfo> {
    let p = |name, params| PlannerInfo {
        name,
        family: "sampling",
        optimal: false,
        applies_to: if matches!(name, "rrt" | "rrt-star" | "rrt-connect" | "bit-star") { CAR_SPACES } else { SPACES },
        params,
        unit_grid_only: false,
    };
    vec![
        p("rrt", RRT_PARAMS),
        p("rrt-star", STAR_PARAMS),
        p("rrt-connect", CONNECT_PARAMS),
        p("informed-rrt-star", STAR_PARAMS),
        p("bit-star", BIT_PARAMS),
        p("abit-star", BIT_PARAMS),
    ]
}

/// The termination condition from `max_iterations`, `max_time_ms` and `cost_threshold` over the
/// planner's default (`default`): an iteration cap given alone drops the default time budget,
/// so that a run with `max_iterations` is reproducible.
pub(super) fn termination(params: &Params<'_>, default: Termination) -> Result<Termination, FacadeError> {
    let time = max_time(params)?;
    let mut t = if params.table.contains_key("max_iterations") {
        let n = params.uint("max_iterations", default.max_iterations)?;
        if n == 0 {
            return Err(params.error("max_iterations", "expected at least 1 iteration, found 0".into()));
        }
        Termination::iterations(n)
    } else {
        default
    };
    if let Some(time) = time {
        t = t.with_time(time);
    }
    if params.table.contains_key("cost_threshold") {
        let c = params.float("cost_threshold", 0.0)?;
        if !(c.is_finite() && c >= 0.0) {
            return Err(params.error("cost_threshold", format!("expected a finite cost >= 0, found {c}")));
        }
        t = t.with_cost_threshold(c);
    }
    Ok(t)
}

fn max_time(params: &Params<'_>) -> Result<Option<Duration>, FacadeError> {
    let Some(v) = params.table.get("max_time_ms") else { return Ok(None) };
    let t = params.float("max_time_ms", 0.0)?;
    if t < 0.0 {
        return Err(params.error("max_time_ms", format!("expected a finite number of milliseconds >= 0, found {v}")));
    }
    Duration::try_from_secs_f64(t / 1e3).map(Some).map_err(|e| params.error("max_time_ms", e.to_string()))
}

/// A parameter that must be a finite number > 0 when given; `None` when absent.
pub(super) fn optional_positive(params: &Params<'_>, key: &str) -> Result<Option<f64>, FacadeError> {
    if !params.table.contains_key(key) {
        return Ok(None);
    }
    let v = params.float(key, 0.0)?;
    if !(v.is_finite() && v > 0.0) {
        return Err(params.error(key, format!("expected a finite number > 0, found {v}")));
    }
    Ok(Some(v))
}

/// The BIT* / ABIT* batch size: at least one sample.
pub(super) fn batch_size(params: &Params<'_>, default: usize) -> Result<usize, FacadeError> {
    let batch = params.uint("batch_size", default as u64)?;
    if batch == 0 {
        return Err(params.error("batch_size", "expected at least 1 sample per batch, found 0".into()));
    }
    usize::try_from(batch).map_err(|e| params.error("batch_size", e.to_string()))
}

/// One query in a state space of dimension `D`, with the defaults of that space.
struct Query<const D: usize> {
    start: [f64; D],
    goal: [f64; D],
    /// The query's goal tolerance; `None` leaves the planner's default (the step).
    goal_tolerance: Option<f64>,
    /// Whether the tree is drawn (planar states only).
    record_tree: bool,
}

pub(super) fn run(
    info: &PlannerInfo,
    scenario: &Scenario,
    query: usize,
    params: &Params<'_>,
    options: &crate::RunOptions,
) -> Result<Report, FacadeError> {
    let seed = options.seed;
    match &scenario.space {
        Space::Sphere(s) => {
            params.refuse("resolution", "it sets the joint-space resolution of arms")?;
            let q = s.queries.get(query).ok_or_else(|| query_error(scenario, query))?;
            let space = SphereSpace::new(&s.world, s.radius)?;
            let query = Query { start: q.start, goal: q.goal, goal_tolerance: q.goal_tolerance, record_tree: false };
            run_in(info.name, &space, &query, params, seed)
        }
        Space::Arm(a) => {
            let q = a.queries.get(query).ok_or_else(|| query_error(scenario, query))?;
            arm_dispatch(info.name, a, q, params, seed)
        }
        Space::Voxel(v) => {
            params.refuse("resolution", "it sets the joint-space resolution of arms")?;
            let &(s, g) = v.queries.get(query).ok_or_else(|| query_error(scenario, query))?;
            let world = v.world()?;
            let space = VoxelSpace::new(&world, v.radius)?;
            // Voxel centres, in voxel units: path lengths compare with the grid planners' costs.
            let centre = |c: pp_grid::Cell3| [c.x, c.y, c.z].map(|k| f64::from(k) + 0.5);
            let query = Query { start: centre(s), goal: centre(g), goal_tolerance: None, record_tree: false };
            run_in(info.name, &space, &query, params, seed)
        }
        _ => {
            params.refuse("resolution", "it sets the joint-space resolution of arms")?;
            let problem = plane_problem(scenario, query)?;
            let space = DiscSpace::new(&problem.world, problem.radius)?;
            let query = Query {
                start: problem.start,
                goal: problem.goal,
                goal_tolerance: problem.goal_tolerance,
                record_tree: options.record,
            };
            run_in(info.name, &space, &query, params, seed)
        }
    }
}

/// Runs an arm scenario in the `ArmSpace` of its joint count.
fn arm_dispatch(
    name: &str,
    a: &ArmScenario,
    q: &crate::ArmQuery,
    params: &Params<'_>,
    seed: u64,
) -> Result<Report, FacadeError> {
    fn go<const N: usize>(
        name: &str,
        a: &ArmScenario,
        q: &crate::ArmQuery,
        params: &Params<'_>,
        seed: u64,
    ) -> Result<Report, FacadeError> {
        // Certified motion checks unless a resolution is asked for explicitly.
        let space = if params.table.contains_key("resolution") {
            let resolution = params.float("resolution", ARM_RESOLUTION)?;
            ArmSpace::<N>::with_resolution(&a.arm, &a.world, resolution)
        } else {
            ArmSpace::<N>::new(&a.arm, &a.world)
        }
        .map_err(|e| params.error("resolution", e.to_string()))?;
        // The loader checked the joint count: a query has N angles.
        let joints = |v: &[f64]| {
            <[f64; N]>::try_from(v).map_err(|_| params.error("resolution", format!("{N} joint angles expected")))
        };
        let query = Query {
            start: joints(&q.start)?,
            goal: joints(&q.goal)?,
            goal_tolerance: q.goal_tolerance,
            record_tree: false,
        };
        run_in(name, &space, &query, params, seed)
    }
    match a.arm.n_joints() {
        2 => go::<2>(name, a, q, params, seed),
        3 => go::<3>(name, a, q, params, seed),
        4 => go::<4>(name, a, q, params, seed),
        5 => go::<5>(name, a, q, params, seed),
        6 => go::<6>(name, a, q, params, seed),
        7 => go::<7>(name, a, q, params, seed),
        n => Err(params.error("resolution", format!("{n} joints: arms of 2 to 7 links are planned"))),
    }
}

/// Runs sampling planner `name` in `space` and turns the result into a report.
// `..d` on configs whose every field is set today keeps the defaults of fields added later.
#[allow(clippy::needless_update)]
fn run_in<const D: usize, S: StateSpace<D>>(
    name: &str,
    space: &S,
    query: &Query<D>,
    params: &Params<'_>,
    seed: u64,
) -> Result<Report, FacadeError> {
    let step = optional_positive(params, "step")?;
    let explicit_tolerance = optional_positive(params, "goal_tolerance")?;
    let goal_tolerance = explicit_tolerance.or(query.goal_tolerance);
    let record_tree = query.record_tree;
    let (s, g) = (query.start, query.goal);
    let t = Instant::now();
    let result: SamplingResult<D> = match name {
        "rrt" => {
            let d = RrtConfig::default();
            let c = RrtConfig {
                step,
                goal_bias: params.float("goal_bias", d.goal_bias)?,
                goal_tolerance,
                termination: termination(params, d.termination.clone())?,
                record_tree,
                ..d
            };
            rrt(space, s, g, &c, seed)?
        }
        "rrt-connect" => {
            let d = RrtConnectConfig::default();
            let c =
                RrtConnectConfig { step, termination: termination(params, d.termination.clone())?, record_tree, ..d };
            rrt_connect(space, s, g, &c, seed)?
        }
        "rrt-star" | "informed-rrt-star" => {
            let d = RrtStarConfig::default();
            let c = RrtStarConfig {
                step,
                goal_bias: params.float("goal_bias", d.goal_bias)?,
                goal_tolerance,
                termination: termination(params, d.termination.clone())?,
                rewire_factor: params.float("rewire_factor", d.rewire_factor)?,
                stop_at_first_solution: params.boolean("stop_at_first_solution", d.stop_at_first_solution)?,
                record_tree,
                ..d
            };
            if name == "rrt-star" {
                rrt_star(space, s, g, &c, seed)?
            } else {
                informed_rrt_star(space, s, g, &c, seed)?
            }
        }
        "abit-star" => {
            let d = AbitStarConfig::default();
            let c = AbitStarConfig {
                batch_size: batch_size(params, d.batch_size)?,
                goal_tolerance: explicit_tolerance.unwrap_or(d.goal_tolerance),
                max_batches: params.uint("max_batches", d.max_batches)?,
                termination: termination(params, d.termination.clone())?,
                rewire_factor: params.float("rewire_factor", d.rewire_factor)?,
                stop_at_first_solution: params.boolean("stop_at_first_solution", d.stop_at_first_solution)?,
                record_tree,
                ..d
            };
            abit_star(space, s, g, &c, seed)?
        }
        _ => {
            let d = BitStarConfig::default();
            let c = BitStarConfig {
                batch_size: batch_size(params, d.batch_size)?,
                goal_tolerance: explicit_tolerance.unwrap_or(d.goal_tolerance),
                max_batches: params.uint("max_batches", d.max_batches)?,
                termination: termination(params, d.termination.clone())?,
                rewire_factor: params.float("rewire_factor", d.rewire_factor)?,
                stop_at_first_solution: params.boolean("stop_at_first_solution", d.stop_at_first_solution)?,
                record_tree,
                ..d
            };
            bit_star(space, s, g, &c, seed)?
        }
    };
    let mut path = result.path;
    let mut stats = BTreeMap::new();
    if params.boolean("shortcut", false)?
        && let Some(p) = &path
    {
        let (short, sc) = shortcut(space, p, &ShortcutConfig::default(), seed)?;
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
    // Tree edges are drawn in the plane: only planar states are kept.
    let tree =
        if D == 2 { result.tree_edges.iter().map(|(a, b)| ([a[0], a[1]], [b[0], b[1]])).collect() } else { Vec::new() };
    Ok(Report {
        solved: path.is_some(),
        path: path.as_ref().map(|p| p.states.iter().map(|s| s.to_vec()).collect()).unwrap_or_default(),
        frame: PathFrame::Points,
        path_length: path.as_ref().map_or(0.0, |p| p.cost),
        nodes_explored: st.tree_size,
        time_us,
        stats,
        exploration: Exploration { tree, cost_history: result.stats.cost_history.clone(), ..Exploration::default() },
        ..Report::default()
    })
}
