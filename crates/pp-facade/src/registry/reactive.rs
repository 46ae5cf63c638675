//! Reactive planners (pp-reactive): potential fields, with a random-walk escape, and the
//! navigation function; on continuous worlds (moving obstacles included) and on grids.

use std::collections::BTreeMap;
use std::time::Instant;

use pp_reactive::{
    EscapeConfig, MovingConfig, NavigationConfig, PotentialFieldConfig, force_field, navigation_function,
    navigation_function_grid, potential_field, potential_field_escape, potential_field_escape_grid,
    potential_field_grid, potential_field_moving,
};

use super::{ParamDoc, Params, PlannerInfo, SpaceKind, grid_query, plane_problem};
use crate::{Exploration, FacadeError, PathFrame, Report, Scenario, Space};

const BOTH: &[SpaceKind] = &[SpaceKind::Continuous, SpaceKind::Grid];

const FIELD_PARAMS: &[ParamDoc] = &[
    ParamDoc { key: "attraction_gain", default: "5.0", doc: "k_att of F_att = −k_att (p − goal)" },
    ParamDoc { key: "repulsion_gain", default: "100.0", doc: "k_rep of F_rep = k_rep (1/d − 1/d0) / d²" },
    ParamDoc {
        key: "repulsion_radius",
        default: "5.0",
        doc: "d0: obstacles farther than this do not repel, world units",
    },
    ParamDoc { key: "step_size", default: "0.5", doc: "length of one move, world units" },
    ParamDoc { key: "goal_tolerance", default: "0.5", doc: "distance at which the goal counts as reached" },
    ParamDoc { key: "max_steps", default: "10000", doc: "step limit" },
];
const ESCAPE_PARAMS: &[ParamDoc] = &[
    FIELD_PARAMS[0],
    FIELD_PARAMS[1],
    FIELD_PARAMS[2],
    FIELD_PARAMS[3],
    FIELD_PARAMS[4],
    FIELD_PARAMS[5],
    ParamDoc { key: "max_escapes", default: "20", doc: "random walks tried when stuck" },
];
const NAV_PARAMS: &[ParamDoc] = &[
    ParamDoc { key: "resolution", default: "0.5", doc: "cell side of the wavefront raster of a continuous world" },
    ParamDoc {
        key: "max_cells",
        default: "4194304 (MAX_FIELD_CELLS)",
        doc: "largest raster (continuous worlds) or grid the field is computed over, cells",
    },
];

pub(super) fn planners() -> Vec<PlannerInfo> {
    let p = |name, params| PlannerInfo {
        name,
        family: "reactive",
        optimal: false,
        applies_to: BOTH,
        params,
        unit_grid_only: false,
    };
    vec![
        p("potential-field", FIELD_PARAMS),
        p("potential-field-escape", ESCAPE_PARAMS),
        p("navigation-function", NAV_PARAMS),
    ]
}

fn field_config(params: &Params<'_>) -> Result<PotentialFieldConfig, FacadeError> {
    let d = PotentialFieldConfig::default();
    Ok(PotentialFieldConfig {
        attraction_gain: params.float("attraction_gain", d.attraction_gain)?,
        repulsion_gain: params.float("repulsion_gain", d.repulsion_gain)?,
        repulsion_radius: params.float("repulsion_radius", d.repulsion_radius)?,
        step_size: params.float("step_size", d.step_size)?,
        goal_tolerance: params.float("goal_tolerance", d.goal_tolerance)?,
        max_steps: params.uint("max_steps", d.max_steps as u64)? as usize,
        ..d
    })
}

/// The navigation function's `max_cells` (the resolution is read where it applies).
fn nav_config(params: &Params<'_>) -> Result<NavigationConfig, FacadeError> {
    let d = NavigationConfig::default();
    Ok(NavigationConfig { max_cells: params.uint("max_cells", d.max_cells)?, ..d })
}

pub(super) fn run(
    info: &PlannerInfo,
    scenario: &Scenario,
    query: usize,
    params: &Params<'_>,
    options: &crate::RunOptions,
) -> Result<Report, FacadeError> {
    let t = Instant::now();
    let (run, frame, arrows) = match &scenario.space {
        Space::Grid(_) => {
            let (g, s, goal) = grid_query(scenario, query)?;
            let run = match info.name {
                "potential-field" => potential_field_grid(&g.grid, s, goal, 0.0, &field_config(params)?)?,
                "potential-field-escape" => {
                    let d = EscapeConfig::default();
                    let c = EscapeConfig {
                        field: field_config(params)?,
                        max_escapes: params.uint("max_escapes", d.max_escapes as u64)? as usize,
                        ..d
                    };
                    potential_field_escape_grid(&g.grid, s, goal, 0.0, &c, options.seed)?
                }
                _ => {
                    params.refuse("resolution", "a grid's field is computed on its own cells")?;
                    navigation_function_grid(&g.grid, s, goal, 0.0, &nav_config(params)?)?
                }
            };
            (run, PathFrame::Cells, Vec::<([f64; 2], [f64; 2])>::new())
        }
        Space::Continuous(c) => {
            let p = plane_problem(scenario, query)?;
            let field = field_config(params)?;
            let run = match info.name {
                "potential-field" if !c.moving.is_empty() => {
                    let m = MovingConfig { field, ..MovingConfig::default() };
                    potential_field_moving(&p.world, &c.moving, p.start, p.goal, p.radius, &m)?
                }
                "potential-field" => potential_field(&p.world, p.start, p.goal, p.radius, &field)?,
                "potential-field-escape" => {
                    let d = EscapeConfig::default();
                    let e = EscapeConfig {
                        field,
                        max_escapes: params.uint("max_escapes", d.max_escapes as u64)? as usize,
                        ..d
                    };
                    potential_field_escape(&p.world, p.start, p.goal, p.radius, &e, options.seed)?
                }
                _ => {
                    let d = NavigationConfig::default();
                    let n = NavigationConfig {
                        resolution: params.float("resolution", d.resolution)?,
                        ..nav_config(params)?
                    };
                    navigation_function(&p.world, p.start, p.goal, p.radius, &n)?
                }
            };
            let mut arrows = Vec::new();
            if options.record && info.name != "navigation-function" {
                let ff = force_field(&p.world, p.goal, p.radius, &field, 24, 24)?;
                arrows = ff.samples.iter().filter(|s| s.free).map(|s| (s.position, s.force)).collect();
            }
            (run, PathFrame::Points, arrows)
        }
        other => return Err(super::not_applicable(info.name, other)),
    };
    let time_us = t.elapsed().as_secs_f64() * 1e6;
    let mut stats = BTreeMap::new();
    stats.insert("steps".to_owned(), run.steps as f64);
    stats.insert("min_clearance".to_owned(), run.min_clearance);
    if let Some([x, y]) = run.outcome.stuck_at() {
        stats.insert("stuck_x".to_owned(), x);
        stats.insert("stuck_y".to_owned(), y);
    }
    let solved = run.outcome.is_reached();
    let mut report = Report {
        solved,
        path: run.trajectory.iter().map(|p| p.to_vec()).collect(),
        frame,
        path_length: if solved { run.path_length } else { 0.0 },
        nodes_explored: run.steps,
        time_us,
        stats,
        exploration: Exploration { arrows, ..Exploration::default() },
        ..Report::default()
    };
    report.stats.insert(format!("outcome_{}", run.outcome.name()), 1.0);
    Ok(report)
}
