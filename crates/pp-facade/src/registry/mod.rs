//! The planner registry: every planner of the workspace by name, with its parameters, and
//! one function that runs any of them on any scenario it applies to.
//!
//! The registry is the only place a new planner is announced: `cargo xtask compare` and
//! `sweep` iterate it, so a planner added here shows up everywhere without touching the
//! harness. One file per planner family glues the family's crate to the uniform
//! [`Report`]; none holds an algorithm.

mod car;
mod chase;
mod graph_search;
mod reactive;
mod sampling;
mod visibility;

pub use sampling::ARM_RESOLUTION;

use std::collections::{BTreeMap, BTreeSet};

use pp_geometry::World2;
use pp_grid::Cell2;

use crate::locate::{Locator, Step};
use crate::{FacadeError, GridScenario, Report, Scenario, Space};

/// The kinds of scenario a planner applies to, one per [`Space`] (a 2D grid with a
/// `[target]` is a [`SpaceKind::Chase`]).
///
/// ```
/// use pp_facade::SpaceKind;
/// let rrt = pp_facade::planner("rrt-connect").unwrap();
/// for kind in [SpaceKind::Grid, SpaceKind::Continuous, SpaceKind::Sphere, SpaceKind::Arm] {
///     assert!(rrt.applies_to.contains(&kind), "{}", kind.name());
/// }
/// assert!(pp_facade::planner("astar").unwrap().applies_to.contains(&SpaceKind::Voxel));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SpaceKind {
    /// 2D grids.
    Grid,
    /// 3D voxel grids.
    Voxel,
    /// Continuous 2D worlds (a disc robot).
    Continuous,
    /// Continuous 3D worlds (a sphere robot).
    Sphere,
    /// Planar arms (joint space).
    Arm,
    /// Grid maps with a moving target to catch (a `[target]` table).
    Chase,
    /// Car-like robots in SE(2) (a `[robot] footprint`).
    Car,
}

impl SpaceKind {
    /// Every kind, in the order of the docs.
    pub const ALL: [SpaceKind; 7] = [
        SpaceKind::Grid,
        SpaceKind::Voxel,
        SpaceKind::Continuous,
        SpaceKind::Sphere,
        SpaceKind::Arm,
        SpaceKind::Chase,
        SpaceKind::Car,
    ];

    /// The name [`Space::kind`] gives a space of this kind.
    ///
    /// ```
    /// assert_eq!(pp_facade::SpaceKind::Sphere.name(), "continuous-3d");
    /// ```
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            SpaceKind::Grid => "grid",
            SpaceKind::Voxel => "voxel",
            SpaceKind::Continuous => "continuous",
            SpaceKind::Sphere => "continuous-3d",
            SpaceKind::Arm => "planar-arm",
            SpaceKind::Chase => "chase",
            SpaceKind::Car => "car",
        }
    }

    /// The kind of a space.
    ///
    /// ```
    /// let s = pp_facade::Scenario::parse("[map]\nascii_inline = \"..\"\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n", std::path::Path::new("a.toml")).unwrap();
    /// assert_eq!(pp_facade::SpaceKind::of(&s.space), pp_facade::SpaceKind::Grid);
    /// ```
    #[must_use]
    pub fn of(space: &Space) -> SpaceKind {
        match space {
            Space::Grid(g) if g.target.is_some() => SpaceKind::Chase,
            Space::Grid(_) => SpaceKind::Grid,
            Space::Voxel(_) => SpaceKind::Voxel,
            Space::Continuous(_) => SpaceKind::Continuous,
            Space::Sphere(_) => SpaceKind::Sphere,
            Space::Arm(_) => SpaceKind::Arm,
            Space::Car(_) => SpaceKind::Car,
        }
    }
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
            _ => false,
        };
        self.applies_to.contains(&SpaceKind::of(space)) && (unit_grid || !self.unit_grid_only)
    }

    /// [`PlannerInfo::applies`] as a result: the error lists the planners that do apply and,
    /// for JPS and Theta* on a grid they cannot take, says what about the grid stops them.
    ///
    /// # Errors
    /// [`FacadeError::NotApplicable`] when the planner does not run on `space`.
    ///
    /// ```
    /// let text = "[map]\nascii_inline = \"...\"\nmovement = \"four\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 0]\n";
    /// let s = pp_facade::Scenario::parse(text, std::path::Path::new("a.toml")).unwrap();
    /// assert!(pp_facade::planner("astar").unwrap().check(&s.space).is_ok());
    /// let err = pp_facade::planner("jps").unwrap().check(&s.space).unwrap_err().to_string();
    /// assert!(err.contains("this one has four-connected moves"), "{err}");
    /// ```
    pub fn check(&self, space: &Space) -> Result<(), FacadeError> {
        if self.applies(space) { Ok(()) } else { Err(not_applicable(self.name, space)) }
    }
}

/// The error for a planner that does not apply to a space, listing those that do, and naming
/// the cause when the planner runs on the space's kind but not on this map (JPS and Theta* on
/// a four-connected, corner-cutting or cost grid).
pub(crate) fn not_applicable(name: &str, space: &Space) -> FacadeError {
    let applicable: Vec<&str> = planners().iter().filter(|p| p.applies(space)).map(|p| p.name).collect();
    let unit_only =
        planners().iter().any(|p| p.name == name && p.unit_grid_only && p.applies_to.contains(&SpaceKind::of(space)));
    let reason = match space {
        Space::Grid(g) if unit_only => {
            let mut has = Vec::new();
            if g.movement != pp_grid::Movement2::EIGHT {
                has.push(if g.movement == pp_grid::Movement2::FOUR {
                    "four-connected moves"
                } else {
                    "corner-cutting moves"
                });
            }
            if g.grid.has_costs() {
                has.push("cell costs");
            }
            format!(
                ": it needs an eight-connected grid without corner cutting and without cell costs, and this one has {}",
                has.join(" and ")
            )
        }
        _ => String::new(),
    };
    FacadeError::NotApplicable {
        algorithm: name.to_owned(),
        kind: space.kind(),
        reason,
        applicable: applicable.join(", "),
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
    all.extend(car::planners());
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

/// A planner's parameters after merging, with typed accessors whose errors name the key's
/// line in the scenario file (or the run options it came from).
pub(crate) struct Params<'a> {
    pub(crate) planner: &'a str,
    pub(crate) table: toml::Table,
    /// Keys set by [`RunOptions::params`] rather than the file.
    from_options: BTreeSet<String>,
    scenario: &'a Scenario,
}

impl Params<'_> {
    fn locator(&self) -> Locator<'_> {
        Locator::new(&self.scenario.text)
    }

    /// Line of the planner's `[params.NAME]` table, 0 when there is none.
    fn table_line(&self) -> usize {
        self.locator().line(&[Step::Key("params"), Step::Key(self.planner)])
    }

    pub(crate) fn error(&self, key: &str, message: String) -> FacadeError {
        let line = if self.from_options.contains(key) {
            0
        } else {
            self.locator().line(&[Step::Key("params"), Step::Key(self.planner), Step::Key(key)])
        };
        FacadeError::Parameter {
            file: self.scenario.file.clone(),
            line,
            planner: self.planner.to_owned(),
            key: key.to_owned(),
            message,
        }
    }

    /// A planner crate's error about this planner's input, naming its `[params.NAME]` line
    /// and the parameters the run options (`--param`) set.
    fn planner_error(&self, e: &FacadeError) -> FacadeError {
        // A step below the space's floor: the key's line or flag, its value as written (the
        // sampling crate prints the number in full, 300 digits for 1e-300).
        if let (FacadeError::Sampling(pp_sampling::SamplingError::InvalidStep(_)), Some(v)) =
            (e, self.table.get("step"))
        {
            let v = match v {
                toml::Value::Float(f) if 12 < f.to_string().len() => format!("{f:e}"),
                other => other.to_string(),
            };
            return self.error(
                "step",
                format!("step {v} is below 1e-9 x the longest extent of the bounds (the floor of a finite search)"),
            );
        }
        let mut message = e.to_string();
        if !self.from_options.is_empty() {
            let given: Vec<String> = self
                .from_options
                .iter()
                .map(|k| {
                    format!(
                        "--param {}.{k}={}",
                        self.planner,
                        self.table.get(k).map_or_else(String::new, ToString::to_string)
                    )
                })
                .collect();
            message = format!("{message} (given as {})", given.join(", "));
        }
        FacadeError::Planner {
            file: self.scenario.file.clone(),
            line: self.table_line(),
            algorithm: self.planner.to_owned(),
            message,
        }
    }

    /// A finite number (integers are converted).
    pub(crate) fn float(&self, key: &str, default: f64) -> Result<f64, FacadeError> {
        match self.table.get(key) {
            None => Ok(default),
            Some(toml::Value::Float(f)) if f.is_finite() => Ok(*f),
            Some(toml::Value::Integer(i)) => Ok(*i as f64),
            Some(other) => Err(self.error(key, format!("expected a finite number, found {other}"))),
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

    /// Refuses `key` when it is set: it does not apply to this space.
    pub(crate) fn refuse(&self, key: &str, why: &str) -> Result<(), FacadeError> {
        if self.table.contains_key(key) {
            Err(self.error(key, format!("unknown parameter here: {why}")))
        } else {
            Ok(())
        }
    }
}

/// The parameters for a planner: the scenario's table overridden by the options' table,
/// refusing keys the planner does not know.
fn merged_params<'a>(
    info: &'a PlannerInfo,
    scenario: &'a Scenario,
    options: &RunOptions,
) -> Result<Params<'a>, FacadeError> {
    let mut table = scenario.params.get(info.name).cloned().unwrap_or_default();
    let mut from_options = BTreeSet::new();
    if let Some(over) = options.params.get(info.name) {
        for (k, v) in over {
            table.insert(k.clone(), v.clone());
            from_options.insert(k.clone());
        }
    }
    let params = Params { planner: info.name, table, from_options, scenario };
    if let Some(key) = params.table.keys().find(|k| !info.params.iter().any(|p| p.key == k.as_str())) {
        let known: Vec<_> = info.params.iter().map(|p| p.key).collect();
        return Err(params.error(
            key,
            format!(
                "unknown parameter; `{}` accepts: {}",
                info.name,
                if known.is_empty() { "none".to_owned() } else { known.join(", ") }
            ),
        ));
    }
    Ok(params)
}

/// Checks every planner parameter a run could use, before any planner runs: the scenario
/// file's `[params.NAME]` tables and [`RunOptions::params`] (the command line's `--param`),
/// for every planner named there, whether or not it is among those to be run. Each named
/// planner must exist and apply to the scenario, each key must be one it accepts, and each
/// value must pass the planner's own checks: the planner is run with the parameters on a
/// probe of the scenario's kind whose query is trivial (a three-cell grid, a unit world, or
/// the scenario's own robot asked to stay at its first start), so the values are validated
/// by exactly the code that will use them, at a cost independent of the scenario's size.
///
/// Values whose validity depends on the scenario itself (a step relative to its bounds) are
/// still checked again when the planner runs on it.
///
/// # Errors
/// [`FacadeError::UnknownAlgorithm`], [`FacadeError::NotApplicable`],
/// [`FacadeError::Parameter`] or [`FacadeError::Planner`], naming the file and line of the
/// key (line 0 and the `--param` when it came from the run options).
///
/// ```
/// let text = "[map]\nascii_inline = \"...\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 0]\n[params.rrt]\nstep = -1\n";
/// let s = pp_facade::Scenario::parse(text, "p.toml".as_ref()).unwrap();
/// let e = pp_facade::check_params(&s, &Default::default()).unwrap_err().to_string();
/// assert!(e.starts_with("p.toml:7:") && e.contains("step"), "{e}");
/// let ok = pp_facade::Scenario::parse(&text.replace("-1", "0.5"), "p.toml".as_ref()).unwrap();
/// assert!(pp_facade::check_params(&ok, &Default::default()).is_ok());
/// let mut flags = pp_facade::RunOptions::default();
/// flags.params.entry("weighted-astar".into()).or_default().insert("weight".into(), toml::Value::Float(0.5));
/// let e = pp_facade::check_params(&ok, &flags).unwrap_err().to_string();
/// assert!(e.contains("--param weighted-astar.weight=0.5"), "{e}");
/// ```
pub fn check_params(scenario: &Scenario, options: &RunOptions) -> Result<(), FacadeError> {
    let names: BTreeSet<&str> = scenario.params.keys().chain(options.params.keys()).map(String::as_str).collect();
    let probe = probe_of(scenario)?;
    for name in names {
        let info = planner(name).map_err(|e| match options.params.contains_key(name) {
            true => FacadeError::Parameter {
                file: scenario.file.clone(),
                line: 0,
                planner: name.to_owned(),
                key: options.params[name].keys().next().cloned().unwrap_or_default(),
                message: e.to_string(),
            },
            false => e,
        })?;
        let params = merged_params(&info, scenario, options)?;
        if !info.applies(&scenario.space) {
            let key = params.table.keys().next().cloned().unwrap_or_default();
            return Err(params.error(&key, not_applicable(name, &scenario.space).to_string()));
        }
        if params.table.is_empty() {
            continue;
        }
        let quiet = RunOptions { record: false, ..options.clone() };
        run(&probe, 0, name, &quiet)?;
    }
    Ok(())
}

/// The probe of [`check_params`]: the scenario's file, text and parameters over a space of
/// its kind with one trivial query.
fn probe_of(scenario: &Scenario) -> Result<Scenario, FacadeError> {
    let space = match &scenario.space {
        Space::Grid(g) => {
            let mut grid = pp_grid::Grid2::new(3, 1)?;
            if g.grid.has_costs() {
                grid.set_cost(Cell2::new(1, 0), 2)?;
            }
            let target = g.target.as_ref().map(|t| crate::TargetSpec {
                trajectory: Some(vec![[2, 0]]),
                random_steps: None,
                period: t.period,
            });
            Space::Grid(GridScenario {
                raw_grid: grid.clone(),
                grid,
                movement: g.movement,
                queries: vec![(Cell2::new(0, 0), Cell2::new(2, 0))],
                target,
                frame: None,
                unknown: None,
            })
        }
        Space::Voxel(v) => Space::Voxel(crate::VoxelScenario {
            grid: pp_grid::Grid3::new(3, 1, 1)?,
            movement: v.movement,
            queries: vec![(pp_grid::Cell3::new(0, 0, 0), pp_grid::Cell3::new(2, 0, 0))],
            radius: v.radius,
        }),
        Space::Continuous(c) => Space::Continuous(crate::ContinuousScenario {
            world: World2::builder([0.0, 0.0, 4.0, 1.0]).build()?,
            radius: 0.0,
            moving: Vec::new(),
            queries: vec![crate::ContinuousQuery {
                start: [0.5, 0.5],
                goal: [3.5, 0.5],
                goal_tolerance: c.queries.first().and_then(|q| q.goal_tolerance),
            }],
        }),
        Space::Sphere(_) => Space::Sphere(crate::SphereScenario {
            world: pp_geometry::World3::builder([0.0, 0.0, 0.0, 4.0, 1.0, 1.0]).build()?,
            radius: 0.0,
            queries: vec![crate::ContinuousQuery { start: [0.5; 3], goal: [3.5, 0.5, 0.5], goal_tolerance: None }],
        }),
        Space::Arm(a) => {
            let mut a = a.clone();
            a.queries.truncate(1);
            for q in &mut a.queries {
                q.goal = q.start.clone();
            }
            Space::Arm(a)
        }
        Space::Car(c) => {
            let mut c = c.clone();
            c.queries.truncate(1);
            for q in &mut c.queries {
                q.goal = q.start;
            }
            Space::Car(c)
        }
    };
    Ok(Scenario { space, ..scenario.clone() })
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

pub(crate) fn query_error(scenario: &Scenario, query: usize) -> FacadeError {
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
        other => Err(not_applicable("", other)),
    }
}

pub(crate) fn grid_query(scenario: &Scenario, query: usize) -> Result<(&GridScenario, Cell2, Cell2), FacadeError> {
    match &scenario.space {
        Space::Grid(g) => {
            let &(s, t) = g.queries.get(query).ok_or_else(|| query_error(scenario, query))?;
            Ok((g, s, t))
        }
        other => Err(not_applicable("", other)),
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
        return Err(not_applicable(name, &scenario.space));
    }
    if scenario.space.n_queries() <= query {
        return Err(query_error(scenario, query));
    }
    let params = merged_params(&info, scenario, options)?;
    let result = match info.family {
        _ if SpaceKind::of(&scenario.space) == SpaceKind::Car => car::run(&info, scenario, query, &params, options),
        "graph-search" => graph_search::run(&info, scenario, query, &params, options),
        "sampling" => sampling::run(&info, scenario, query, &params, options),
        "reactive" => reactive::run(&info, scenario, query, &params, options),
        "chase" => chase::run(&info, scenario, query, &params, options),
        _ => visibility::run(&info, scenario, query, &params, options),
    };
    // The planner crates' own errors are about this planner's input: name its table.
    let mut report = result.map_err(|e| match e {
        FacadeError::Search(_)
        | FacadeError::Geometry(_)
        | FacadeError::Sampling(_)
        | FacadeError::Dynamic(_)
        | FacadeError::Reactive(_) => params.planner_error(&e),
        other => other,
    })?;
    report.algorithm = name.to_owned();
    report.query = query;
    report.nodes_in_path = report.path.len();
    fill_metres(scenario, &mut report);
    Ok(report)
}

/// [`Report::path_m`] and [`Report::length_m`] of a run on a grid scenario whose map has a
/// world frame: cells' centres (or the points of planners that move in the grid's plane)
/// in metres, and the path's geometric length in cell units times the resolution. On a
/// map with uniform costs that is `path_length × resolution`; on a map with costs
/// (`scale` or `raw` ROS maps, a cost gradient) `path_length` stays the cost and `length_m`
/// the distance travelled.
fn fill_metres(scenario: &Scenario, report: &mut Report) {
    let Space::Grid(GridScenario { frame: Some(info), .. }) = &scenario.space else { return };
    let shift = if report.frame == crate::PathFrame::Cells { 0.5 } else { 0.0 };
    let plane: Vec<[f64; 2]> =
        report.path.iter().filter(|p| p.len() == 2).map(|p| [p[0] + shift, p[1] + shift]).collect();
    let length_cells: f64 = plane.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
    report.length_m = report.solved.then_some(length_cells * info.resolution);
    report.path_m = Some(
        plane
            .iter()
            .map(|&[x, y]| {
                let (wx, wy) = info.point_to_world(x, y);
                [wx, wy]
            })
            .collect(),
    );
}
