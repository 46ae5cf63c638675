//! The planner registry: every planner of the workspace by name, with its parameters, and
//! one function that runs any of them on any scenario it applies to.
//!
//! The registry is the only place a new planner is announced: `cargo xtask compare` and
//! `sweep` iterate it, so a planner added here shows up everywhere without touching the
//! harness. One file per planner family glues the family's crate to the uniform
//! [`Report`]; none holds an algorithm.

mod chase;
mod graph_search;
mod reactive;
mod sampling;
mod visibility;

use std::collections::BTreeMap;

use pp_geometry::World2;
use pp_grid::Cell2;

use crate::{FacadeError, GridScenario, Report, Scenario, Space};

/// The kinds of scenario a planner applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SpaceKind {
    /// 2D grids.
    Grid,
    /// Continuous 2D worlds.
    Continuous,
    /// Grid maps with a moving target to catch (a `[target]` table).
    Chase,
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
    /// The crate family: `graph-search`, `sampling`, `reactive`, `visibility`, `chase`.
    pub family: &'static str,
    /// Whether it always returns a cheapest path (on its own model: grid moves, or the
    /// plane for the visibility graph).
    pub optimal: bool,
    /// The scenario kinds it runs on.
    pub applies_to: &'static [SpaceKind],
    /// Its parameters.
    pub params: &'static [ParamDoc],
    /// Whether it needs a unit-cost, 8-connected grid without corner cutting (JPS, Theta*).
    pub unit_grid_only: bool,
}

impl PlannerInfo {
    /// Whether the planner runs on this space.
    ///
    /// ```
    /// let s = pp_facade::Scenario::parse("[map]\nascii_inline = \"..\"\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n", std::path::Path::new("a.toml")).unwrap();
    /// assert!(pp_facade::planner("astar").unwrap().applies(&s.space));
    /// assert!(!pp_facade::planner("mt-dstar-lite").unwrap().applies(&s.space)); // chase scenarios only
    /// ```
    #[must_use]
    pub fn applies(&self, space: &Space) -> bool {
        let unit_grid = match space {
            Space::Grid(g) => g.movement == pp_grid::Movement2::EIGHT && !g.grid.has_costs(),
            Space::Continuous(_) => false,
        };
        self.applies_to.contains(&space_kind(space)) && (unit_grid || !self.unit_grid_only)
    }
}

fn space_kind(space: &Space) -> SpaceKind {
    match space {
        Space::Grid(g) if g.target.is_some() => SpaceKind::Chase,
        Space::Grid(_) => SpaceKind::Grid,
        Space::Continuous(_) => SpaceKind::Continuous,
    }
}

/// Every registered planner: graph search, then sampling, reactive and visibility graph.
///
/// ```
/// let names: Vec<_> = pp_facade::planners().iter().map(|p| p.name).collect();
/// for n in ["astar", "dijkstra", "rrt-connect", "bit-star", "potential-field", "visibility-graph"] {
///     assert!(names.contains(&n), "{n}");
/// }
/// ```
#[must_use]
pub fn planners() -> Vec<PlannerInfo> {
    let mut all = graph_search::planners();
    all.extend(sampling::planners());
    all.extend(reactive::planners());
    all.extend(visibility::planners());
    all.extend(chase::planners());
    all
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
    /// Record the exploration (expansion order, tree, trajectory) for pictures. The timed
    /// run of a graph search never records; sampling planners record their tree during
    /// the timed run (a push per new vertex).
    pub record: bool,
    /// Parameters that override the scenario file's `[params.NAME]`, per planner name.
    pub params: BTreeMap<String, toml::Table>,
}

/// A planner's parameters after merging, with typed accessors that report bad values.
pub(crate) struct Params<'a> {
    planner: &'a str,
    table: toml::Table,
}

impl Params<'_> {
    fn error(&self, key: &str, message: String) -> FacadeError {
        FacadeError::Parameter { planner: self.planner.to_owned(), key: key.to_owned(), message }
    }

    pub(crate) fn float(&self, key: &str, default: f64) -> Result<f64, FacadeError> {
        match self.table.get(key) {
            None => Ok(default),
            Some(toml::Value::Float(f)) => Ok(*f),
            Some(toml::Value::Integer(i)) => Ok(*i as f64),
            Some(other) => Err(self.error(key, format!("expected a number, found {other}"))),
        }
    }

    pub(crate) fn uint(&self, key: &str, default: u64) -> Result<u64, FacadeError> {
        match self.table.get(key) {
            None => Ok(default),
            Some(toml::Value::Integer(i)) if 0 <= *i => Ok(*i as u64),
            Some(other) => Err(self.error(key, format!("expected a non-negative integer, found {other}"))),
        }
    }

    pub(crate) fn boolean(&self, key: &str, default: bool) -> Result<bool, FacadeError> {
        match self.table.get(key) {
            None => Ok(default),
            Some(toml::Value::Boolean(b)) => Ok(*b),
            Some(other) => Err(self.error(key, format!("expected true or false, found {other}"))),
        }
    }

    pub(crate) fn string(&self, key: &str) -> Result<Option<&str>, FacadeError> {
        match self.table.get(key) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s)),
            Some(other) => Err(self.error(key, format!("expected a string, found {other}"))),
        }
    }
}

/// The parameters for a planner: the scenario's table overridden by the options' table,
/// refusing keys the planner does not know.
fn merged_params<'a>(
    info: &'a PlannerInfo,
    scenario: &Scenario,
    options: &RunOptions,
) -> Result<Params<'a>, FacadeError> {
    let mut table = scenario.params.get(info.name).cloned().unwrap_or_default();
    if let Some(over) = options.params.get(info.name) {
        for (k, v) in over {
            table.insert(k.clone(), v.clone());
        }
    }
    for key in table.keys() {
        if !info.params.iter().any(|p| p.key == key) {
            let known: Vec<_> = info.params.iter().map(|p| p.key).collect();
            return Err(FacadeError::Parameter {
                planner: info.name.to_owned(),
                key: key.clone(),
                message: format!(
                    "unknown parameter; `{}` accepts: {}",
                    info.name,
                    if known.is_empty() { "none".to_owned() } else { known.join(", ") }
                ),
            });
        }
    }
    Ok(Params { planner: info.name, table })
}

/// A 2D problem in continuous space: a world, a disc robot, one query. Grid scenarios
/// become one with a box per rectangle of blocked cells ([`pp_grid::blocked_rects`]), cell
/// `(x, y)` covering `[x, x+1] × [y, y+1]`, queries at cell centres.
pub(crate) struct PlaneProblem {
    pub(crate) world: World2,
    pub(crate) radius: f64,
    pub(crate) start: [f64; 2],
    pub(crate) goal: [f64; 2],
    pub(crate) goal_tolerance: Option<f64>,
    /// Whether the problem was made from a grid (paths are then in cell units).
    pub(crate) from_grid: bool,
}

pub(crate) fn cell_centre(c: Cell2) -> [f64; 2] {
    [f64::from(c.x) + 0.5, f64::from(c.y) + 0.5]
}

/// The world of a grid's (inflated) blocked cells.
pub(crate) fn grid_world(g: &GridScenario) -> Result<World2, FacadeError> {
    let mut b = World2::builder([0.0, 0.0, f64::from(g.grid.width()), f64::from(g.grid.height())]);
    for [x0, y0, x1, y1] in pp_grid::blocked_rects(&g.grid) {
        b = b.rect([f64::from(x0), f64::from(y0)], [f64::from(x1), f64::from(y1)]);
    }
    b.build().map_err(FacadeError::from)
}

fn query_error(scenario: &Scenario, query: usize) -> FacadeError {
    FacadeError::Scenario {
        file: scenario.file.clone(),
        line: 0,
        message: format!("query {query} does not exist ({} queries)", scenario.space.n_queries()),
    }
}

pub(crate) fn plane_problem(scenario: &Scenario, query: usize) -> Result<PlaneProblem, FacadeError> {
    match &scenario.space {
        Space::Grid(g) => {
            let &(s, t) = g.queries.get(query).ok_or_else(|| query_error(scenario, query))?;
            Ok(PlaneProblem {
                world: grid_world(g)?,
                radius: 0.0,
                start: cell_centre(s),
                goal: cell_centre(t),
                goal_tolerance: None,
                from_grid: true,
            })
        }
        Space::Continuous(c) => {
            let q = c.queries.get(query).ok_or_else(|| query_error(scenario, query))?;
            Ok(PlaneProblem {
                world: c.world.clone(),
                radius: c.radius,
                start: q.start,
                goal: q.goal,
                goal_tolerance: q.goal_tolerance,
                from_grid: false,
            })
        }
    }
}

pub(crate) fn grid_query(scenario: &Scenario, query: usize) -> Result<(&GridScenario, Cell2, Cell2), FacadeError> {
    match &scenario.space {
        Space::Grid(g) => {
            let &(s, t) = g.queries.get(query).ok_or_else(|| query_error(scenario, query))?;
            Ok((g, s, t))
        }
        Space::Continuous(_) => Err(FacadeError::NotApplicable { algorithm: String::new(), kind: "continuous" }),
    }
}

/// Runs planner `name` on query `query` of a scenario.
///
/// # Errors
/// [`FacadeError::UnknownAlgorithm`], [`FacadeError::NotApplicable`], bad parameters
/// ([`FacadeError::Parameter`] and the planner crates' own errors), a query index out of
/// range ([`FacadeError::Scenario`]).
///
/// ```
/// use std::path::Path;
/// let text = "[map]\nascii_inline = \"....\\n.##.\\n....\\n\"\n[[query]]\nstart = [0, 0]\ngoal = [3, 2]\n";
/// let s = pp_facade::Scenario::parse(text, Path::new("tiny.toml")).unwrap();
/// let r = pp_facade::run(&s, 0, "astar", &Default::default()).unwrap();
/// assert!(r.solved);
/// assert_eq!(r.path_length, 5.0); // around the wall: no diagonal may cut its corners
/// assert_eq!(r.path.first(), Some(&vec![0.0, 0.0]));
/// assert_eq!(r.nodes_in_path, r.path.len());
/// ```
pub fn run(scenario: &Scenario, query: usize, name: &str, options: &RunOptions) -> Result<Report, FacadeError> {
    let info = planner(name)?;
    if !info.applies(&scenario.space) {
        return Err(FacadeError::NotApplicable { algorithm: name.to_owned(), kind: scenario.space.kind() });
    }
    if scenario.space.n_queries() <= query {
        return Err(query_error(scenario, query));
    }
    let params = merged_params(&info, scenario, options)?;
    let mut report = match info.family {
        "graph-search" => graph_search::run(&info, scenario, query, &params, options)?,
        "sampling" => sampling::run(&info, scenario, query, &params, options)?,
        "reactive" => reactive::run(&info, scenario, query, &params, options)?,
        "chase" => chase::run(&info, scenario, query, &params, options)?,
        _ => visibility::run(&info, scenario, query, &params, options)?,
    };
    report.algorithm = name.to_owned();
    report.query = query;
    report.nodes_in_path = report.path.len();
    Ok(report)
}
