//! The planner registry: every planner of the workspace by name, with its parameters, and
//! one function that runs any of them on any scenario it applies to.
//!
//! The registry is the only place a new planner is announced: `cargo xtask compare`,
//! `scen` and `plan` iterate it, so a planner added here shows up everywhere without
//! touching the harness.

use std::collections::BTreeMap;
use std::time::Instant;

use pp_graph_search::{Algorithm, GridSearchParams, HeuristicKind, SearchState, Trace, search_grid2};

use crate::{Exploration, FacadeError, Report, Scenario, Space};

/// The kinds of scenario a planner applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SpaceKind {
    /// 2D grids.
    Grid,
    /// Continuous 2D worlds.
    Continuous,
}

/// A parameter a planner accepts in `[params.NAME]` or on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParamDoc {
    /// Key.
    pub key: &'static str,
    /// Default value, as written in TOML.
    pub default: &'static str,
    /// What it does, with its unit.
    pub doc: &'static str,
}

/// A registered planner.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlannerInfo {
    /// Command-line name (kebab-case).
    pub name: &'static str,
    /// The crate family: `graph-search`, `sampling`, `reactive`.
    pub family: &'static str,
    /// Whether it always returns a cheapest path.
    pub optimal: bool,
    /// The scenario kinds it runs on.
    pub applies_to: &'static [SpaceKind],
    /// Its parameters.
    pub params: &'static [ParamDoc],
}

impl PlannerInfo {
    /// Whether the planner runs on this space.
    #[must_use]
    pub fn applies(&self, space: &Space) -> bool {
        let kind = match space {
            Space::Grid(_) => SpaceKind::Grid,
            Space::Continuous(_) => SpaceKind::Continuous,
        };
        self.applies_to.contains(&kind)
    }
}

const GRID: &[SpaceKind] = &[SpaceKind::Grid];

const HEURISTIC_PARAMS: &[ParamDoc] = &[ParamDoc {
    key: "heuristic",
    default: "\"auto\"",
    doc: "auto (tightest admissible: manhattan on 4-connected, octile on 8-connected), manhattan, euclidean, octile, chebyshev, zero",
}];

const WEIGHTED_PARAMS: &[ParamDoc] = &[
    HEURISTIC_PARAMS[0],
    ParamDoc { key: "weight", default: "1.5", doc: "heuristic weight w >= 1 in f = g + w·h; cost <= w · optimal" },
];

fn grid_params(a: Algorithm) -> &'static [ParamDoc] {
    if a == Algorithm::WeightedAstar {
        WEIGHTED_PARAMS
    } else if a.uses_heuristic() {
        HEURISTIC_PARAMS
    } else {
        &[]
    }
}

/// Every registered planner, grid planners first.
///
/// ```
/// let names: Vec<_> = pp_facade::planners().iter().map(|p| p.name).collect();
/// assert!(names.contains(&"astar") && names.contains(&"dijkstra"));
/// ```
#[must_use]
pub fn planners() -> Vec<PlannerInfo> {
    Algorithm::ALL
        .iter()
        .map(|&a| PlannerInfo {
            name: a.name(),
            family: "graph-search",
            optimal: a.is_optimal(),
            applies_to: GRID,
            params: grid_params(a),
        })
        .collect()
}

/// Looks a planner up by name.
///
/// # Errors
/// [`FacadeError::UnknownAlgorithm`] listing the known names.
///
/// ```
/// assert!(pp_facade::planner("astar").unwrap().optimal);
/// assert!(pp_facade::planner("a-star").is_err());
/// ```
pub fn planner(name: &str) -> Result<PlannerInfo, FacadeError> {
    let all = planners();
    all.iter().find(|p| p.name == name).cloned().ok_or_else(|| FacadeError::UnknownAlgorithm {
        name: name.to_owned(),
        known: all.iter().map(|p| p.name).collect::<Vec<_>>().join(", "),
    })
}

/// How to run a planner.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Seed of randomised planners. Default 0.
    pub seed: u64,
    /// Record the exploration order for pictures (costs memory, not search time: the
    /// timed run never records).
    pub record: bool,
    /// Parameters that override the scenario file's `[params.NAME]`, per planner name.
    pub params: BTreeMap<String, toml::Table>,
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

/// The parameters for a planner: the scenario's table overridden by the options' table.
fn merged_params(name: &str, scenario: &Scenario, options: &RunOptions) -> toml::Table {
    let mut table = scenario.params.get(name).cloned().unwrap_or_default();
    if let Some(over) = options.params.get(name) {
        for (k, v) in over {
            table.insert(k.clone(), v.clone());
        }
    }
    table
}

fn param_error(planner: &str, key: &str, message: impl Into<String>) -> FacadeError {
    FacadeError::Parameter { planner: planner.to_owned(), key: key.to_owned(), message: message.into() }
}

fn check_keys(info: &PlannerInfo, table: &toml::Table) -> Result<(), FacadeError> {
    for key in table.keys() {
        if !info.params.iter().any(|p| p.key == key) {
            let known: Vec<_> = info.params.iter().map(|p| p.key).collect();
            return Err(param_error(
                info.name,
                key,
                format!(
                    "unknown parameter; `{}` accepts: {}",
                    info.name,
                    if known.is_empty() { "none".to_owned() } else { known.join(", ") }
                ),
            ));
        }
    }
    Ok(())
}

fn float_param(planner: &str, table: &toml::Table, key: &str, default: f64) -> Result<f64, FacadeError> {
    match table.get(key) {
        None => Ok(default),
        Some(toml::Value::Float(f)) => Ok(*f),
        Some(toml::Value::Integer(i)) => Ok(*i as f64),
        Some(other) => Err(param_error(planner, key, format!("expected a number, found {other}"))),
    }
}

fn grid_search_params(info: &PlannerInfo, table: &toml::Table) -> Result<GridSearchParams, FacadeError> {
    let mut p = GridSearchParams::default();
    if let Some(v) = table.get("heuristic") {
        let name =
            v.as_str().ok_or_else(|| param_error(info.name, "heuristic", format!("expected a string, found {v}")))?;
        p.heuristic = name.parse::<HeuristicKind>()?;
    }
    p.weight = float_param(info.name, table, "weight", p.weight)?;
    Ok(p)
}

/// Runs planner `name` on query `query` of a scenario.
///
/// # Errors
/// [`FacadeError::UnknownAlgorithm`], [`FacadeError::NotApplicable`], bad parameters
/// ([`FacadeError::Parameter`], [`FacadeError::Search`]), a query index out of range
/// ([`FacadeError::Scenario`]).
///
/// ```
/// use std::path::Path;
/// let text = "[map]\nascii_inline = \"....\\n.##.\\n....\\n\"\n[[query]]\nstart = [0, 0]\ngoal = [3, 2]\n";
/// let s = pp_facade::Scenario::parse(text, Path::new("tiny.toml")).unwrap();
/// let r = pp_facade::run(&s, 0, "astar", &Default::default()).unwrap();
/// assert!(r.solved);
/// assert!((r.path_length - (3.0 + 2f64.sqrt())).abs() < 1e-9);
/// assert_eq!(r.path.first(), Some(&vec![0.0, 0.0]));
/// assert_eq!(r.nodes_in_path, r.path.len());
/// ```
pub fn run(scenario: &Scenario, query: usize, name: &str, options: &RunOptions) -> Result<Report, FacadeError> {
    let info = planner(name)?;
    if !info.applies(&scenario.space) {
        return Err(FacadeError::NotApplicable { algorithm: name.to_owned(), kind: scenario.space.kind() });
    }
    let table = merged_params(name, scenario, options);
    check_keys(&info, &table)?;
    match &scenario.space {
        Space::Grid(g) => {
            let Some(&(start, goal)) = g.queries.get(query) else {
                return Err(FacadeError::Scenario {
                    file: scenario.file.clone(),
                    line: 0,
                    message: format!("query {query} does not exist ({} queries)", g.queries.len()),
                });
            };
            let algorithm: Algorithm = name.parse()?;
            let params = grid_search_params(&info, &table)?;
            // Sized up front so the timed run does not pay the first allocation.
            let mut state = SearchState::with_capacity(g.grid.n_cells());
            let t = Instant::now();
            let (path, stats) = search_grid2(
                &g.grid,
                g.movement,
                start,
                &[goal],
                algorithm,
                &params,
                &mut state,
                &mut pp_graph_search::NoTrace,
            )?;
            let time_us = t.elapsed().as_secs_f64() * 1e6;
            let mut exploration = Exploration::default();
            if options.record {
                let mut trace = OrderTrace::default();
                search_grid2(&g.grid, g.movement, start, &[goal], algorithm, &params, &mut state, &mut trace)?;
                exploration.expanded = trace.0;
            }
            let path_cells: Vec<Vec<f64>> = path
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
                algorithm: name.to_owned(),
                query,
                solved: path.is_some(),
                nodes_in_path: path_cells.len(),
                path: path_cells,
                path_length: path.as_ref().map_or(0.0, |p| p.cost),
                nodes_explored: stats.expanded,
                time_us,
                stats: s,
                exploration,
            })
        }
        Space::Continuous(_) => Err(FacadeError::NotApplicable { algorithm: name.to_owned(), kind: "continuous" }),
    }
}
