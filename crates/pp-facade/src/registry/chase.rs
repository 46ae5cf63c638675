//! Catching a moving target on a grid (pp-graph-search's `dynamic::chase`): moving-target
//! D* Lite against repeated A*.

use std::collections::BTreeMap;
use std::time::Instant;

use pp_graph_search::dynamic::{ChaseConfig, ChasePlanner, chase, random_trajectory};

use super::{ParamDoc, Params, PlannerInfo, SpaceKind, grid_query};
use crate::{Exploration, FacadeError, PathFrame, Report, Scenario};

const CHASE: &[SpaceKind] = &[SpaceKind::Chase];

const PARAMS: &[ParamDoc] = &[ParamDoc {
    key: "max_steps",
    default: "0 (no limit beyond the trajectory's end)",
    doc: "robot steps before giving up",
}];

pub(super) fn planners() -> Vec<PlannerInfo> {
    ChasePlanner::ALL
        .iter()
        .map(|p| PlannerInfo {
            name: p.name(),
            family: "chase",
            optimal: false,
            applies_to: CHASE,
            params: PARAMS,
            unit_grid_only: false,
        })
        .collect()
}

/// SplitMix64, the random walk's generator.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

pub(super) fn run(
    info: &PlannerInfo,
    scenario: &Scenario,
    query: usize,
    params: &Params<'_>,
    options: &crate::RunOptions,
) -> Result<Report, FacadeError> {
    let (g, hunter, target_start) = grid_query(scenario, query)?;
    let Some(target) = &g.target else {
        return Err(super::not_applicable(info.name, &scenario.space));
    };
    let trajectory = match (&target.trajectory, target.random_steps) {
        (Some(t), _) => t.clone(),
        (None, steps) => {
            let mut state = options.seed ^ (query as u64).wrapping_mul(0xA24B_AED4_963E_E407);
            random_trajectory(&g.grid, g.movement, target_start, steps.unwrap_or(0), &mut || splitmix(&mut state))?
        }
    };
    let config = ChaseConfig {
        movement: g.movement,
        target_period: target.period.unwrap_or(ChaseConfig::default().target_period),
        max_steps: params.uint("max_steps", 0)? as usize,
    };
    let planner = ChasePlanner::from_name(info.name)?;
    let t = Instant::now();
    let outcome = chase(&g.grid, hunter, &trajectory, planner, &config)?;
    let wall_us = t.elapsed().as_secs_f64() * 1e6;
    let cells: Vec<Vec<f64>> = outcome.hunter_path.iter().map(|c| vec![f64::from(c.x), f64::from(c.y)]).collect();
    let length: f64 = outcome
        .hunter_path
        .windows(2)
        .map(|w| (f64::from(w[1].x) - f64::from(w[0].x)).hypot(f64::from(w[1].y) - f64::from(w[0].y)))
        .sum();
    let mut stats = BTreeMap::new();
    stats.insert("steps".to_owned(), outcome.steps as f64);
    stats.insert("searches".to_owned(), outcome.searches as f64);
    stats.insert("wall_us".to_owned(), wall_us);
    Ok(Report {
        solved: outcome.caught,
        path: cells,
        frame: PathFrame::Cells,
        path_length: if outcome.caught { length } else { 0.0 },
        nodes_explored: outcome.expanded_total,
        time_us: outcome.planning_us as f64,
        stats,
        exploration: Exploration {
            trajectory: trajectory.iter().map(|&[x, y]| [x as f64 + 0.5, y as f64 + 0.5]).collect(),
            ..Exploration::default()
        },
        ..Report::default()
    })
}
