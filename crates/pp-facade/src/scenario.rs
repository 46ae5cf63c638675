//! Scenario files: a map or world, a robot, start/goal queries and planner parameters.
//!
//! Scenarios are TOML. A grid scenario names a map file (relative to the scenario file):
//!
//! ```toml
//! name = "city250"
//! [map]
//! movingai = "city250.map"     # or: ascii = "map.txt", ascii_inline = "...", ros = "map.yaml"
//! movement = "eight"           # "four", "eight" (default, no corner cutting), "eight-cutting"
//! [robot]
//! radius = 0.0                 # cells; > 0 inflates the map by an exact distance transform
//! [[query]]
//! start = [5, 5]
//! goal = [249, 246]
//! [params.weighted-astar]
//! weight = 2.0
//! ```
//!
//! A continuous scenario describes a world instead of a map:
//!
//! ```toml
//! [world]
//! bounds = [0.0, 0.0, 10.0, 10.0]
//! rects = [[4.0, 0.0, 5.0, 8.0]]
//! circles = [[7.0, 7.0, 1.0]]
//! polygons = [[[1.0, 1.0], [2.0, 1.0], [1.5, 2.0]]]
//! [robot]
//! radius = 0.2
//! [[query]]
//! start = [1.0, 5.0]
//! goal = [9.0, 5.0]
//! goal_tolerance = 0.1
//! ```
//!
//! Unknown keys are errors, so a typo never silently falls back to a default.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use pp_geometry::World2;
use pp_grid::{Cell2, Grid2, Movement2};
use pp_reactive::MovingCircle;
use serde::Deserialize;

use crate::FacadeError;

/// The scenario file as written (before maps are read).
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// A short name, used in report titles. Default: the file stem.
    pub name: Option<String>,
    /// A grid map (grid scenarios).
    pub map: Option<MapSpec>,
    /// A continuous world (continuous scenarios).
    pub world: Option<WorldSpec>,
    /// The robot.
    #[serde(default)]
    pub robot: RobotSpec,
    /// The start/goal queries, in order.
    #[serde(default, rename = "query")]
    pub queries: Vec<QuerySpec>,
    /// Planner parameters, one table per planner name (`[params.astar]`).
    #[serde(default)]
    pub params: BTreeMap<String, toml::Table>,
    /// A moving target to catch (makes a grid scenario a chase).
    pub target: Option<TargetSpec>,
}

/// A target that moves one cell per move along a trajectory, for chase scenarios: each
/// query's start is the robot, its goal the target's first cell.
#[derive(Debug, Clone, Deserialize, PartialEq, Eq)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    /// The target's cells, one move apart, starting at the query's goal.
    pub trajectory: Option<Vec<[i64; 2]>>,
    /// Instead of a trajectory: a random walk of this many moves from the query's goal
    /// (seeded by the run's seed and the query index).
    pub random_steps: Option<usize>,
    /// The target moves once every `period` robot steps (default 2: half the robot's speed).
    pub period: Option<usize>,
}

/// Where a grid map comes from and how the robot moves on it.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    /// A Moving AI `.map` file.
    pub movingai: Option<PathBuf>,
    /// A file in pp's ASCII format (see `pp_grid::ascii`).
    pub ascii: Option<PathBuf>,
    /// The ASCII map inline.
    pub ascii_inline: Option<String>,
    /// A ROS map_server YAML file (with its PGM image beside it).
    pub ros: Option<PathBuf>,
    /// `"four"`, `"eight"` (default) or `"eight-cutting"`.
    pub movement: Option<String>,
}

/// A continuous world: bounds and obstacles.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct WorldSpec {
    /// `[xmin, ymin, xmax, ymax]`, or six numbers in 3D.
    pub bounds: Vec<f64>,
    /// Axis-aligned rectangles `[x0, y0, x1, y1]`.
    #[serde(default)]
    pub rects: Vec<[f64; 4]>,
    /// Circles `[cx, cy, r]`.
    #[serde(default)]
    pub circles: Vec<[f64; 3]>,
    /// Simple polygons, counter-clockwise or clockwise.
    #[serde(default)]
    pub polygons: Vec<Vec<[f64; 2]>>,
    /// 3D boxes `[x0, y0, z0, x1, y1, z1]`.
    #[serde(default)]
    pub boxes: Vec<[f64; 6]>,
    /// Spheres `[cx, cy, cz, r]`.
    #[serde(default)]
    pub spheres: Vec<[f64; 4]>,
    /// Circles moving at constant velocity.
    #[serde(default)]
    pub moving: Vec<MovingSpec>,
}

/// A circle moving linearly at constant speed.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingSpec {
    /// `[cx, cy, r]` at time 0.
    pub circle: [f64; 3],
    /// `[vx, vy]`, units per second.
    pub velocity: [f64; 2],
}

/// The robot: a disc (or sphere) of a radius, or a planar arm.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Radius: cells on grids, world units in continuous worlds. Default 0.
    #[serde(default)]
    pub radius: f64,
    /// Link lengths of a planar arm.
    pub links: Option<Vec<f64>>,
    /// The arm's fixed base.
    pub base: Option<[f64; 2]>,
    /// Joint limits `[lo, hi]` in radians, for every joint.
    pub joint_limits: Option<[f64; 2]>,
    /// Radius of the arm's link capsules.
    pub link_radius: Option<f64>,
    /// Whether non-adjacent links must stay apart.
    pub self_collision: Option<bool>,
}

/// One start/goal query.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuerySpec {
    /// Start: a cell `[x, y]` on grids, a point or configuration otherwise.
    pub start: Vec<f64>,
    /// Goal, as the start.
    pub goal: Vec<f64>,
    /// Distance within which a continuous goal counts as reached.
    pub goal_tolerance: Option<f64>,
}

/// A grid scenario ready to plan on.
#[derive(Debug, Clone)]
pub struct GridScenario {
    /// The map, inflated for the robot's radius.
    pub grid: Grid2,
    /// The map as read, before inflation (for drawing).
    pub raw_grid: Grid2,
    /// How the robot moves.
    pub movement: Movement2,
    /// The queries, validated against the inflated map.
    pub queries: Vec<(Cell2, Cell2)>,
    /// The moving target of a chase scenario.
    pub target: Option<TargetSpec>,
}

/// A loaded scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Its name.
    pub name: String,
    /// The file it came from (or `<inline>`).
    pub file: PathBuf,
    /// The space planned in.
    pub space: Space,
    /// Planner parameters from the file.
    pub params: BTreeMap<String, toml::Table>,
    /// The file as written.
    pub spec: ScenarioFile,
}

/// One query of a continuous scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousQuery {
    /// Start point.
    pub start: [f64; 2],
    /// Goal point.
    pub goal: [f64; 2],
    /// Distance within which the goal counts as reached (`None`: the planner's default).
    pub goal_tolerance: Option<f64>,
}

/// A continuous 2D scenario ready to plan on: a disc robot in a [`World2`].
#[derive(Debug, Clone)]
pub struct ContinuousScenario {
    /// The world.
    pub world: World2,
    /// The robot's radius.
    pub radius: f64,
    /// Circles moving at constant velocity (used by the reactive planners).
    pub moving: Vec<MovingCircle>,
    /// The queries, validated against the world.
    pub queries: Vec<ContinuousQuery>,
}

/// What a scenario plans in.
#[derive(Debug, Clone)]
pub enum Space {
    /// A 2D grid.
    Grid(GridScenario),
    /// A continuous 2D world with a disc robot.
    Continuous(ContinuousScenario),
}

impl Space {
    /// Number of queries.
    ///
    /// ```
    /// let s = pp_facade::Scenario::parse("[map]\nascii_inline = \"..\"\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n", std::path::Path::new("a.toml")).unwrap();
    /// assert_eq!(s.space.n_queries(), 1);
    /// ```
    #[must_use]
    pub fn n_queries(&self) -> usize {
        match self {
            Space::Grid(g) => g.queries.len(),
            Space::Continuous(c) => c.queries.len(),
        }
    }
}

impl Space {
    /// `"grid"`, `"chase"` (a grid with a moving target) or `"continuous"`, for messages.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Space::Grid(g) if g.target.is_some() => "chase",
            Space::Grid(_) => "grid",
            Space::Continuous(_) => "continuous",
        }
    }
}

/// Converts a byte offset of a text into a 1-based line number.
fn line_of(text: &str, offset: usize) -> usize {
    1 + text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count()
}

impl Scenario {
    /// Reads a scenario file and the map it names.
    ///
    /// # Errors
    /// [`FacadeError::Scenario`] naming the file and line for malformed TOML, unknown keys,
    /// a missing or doubled map, a bad movement name, a query out of bounds or on a blocked
    /// cell; [`FacadeError::Grid`] when the map file is malformed.
    ///
    /// ```
    /// let s = pp_facade::Scenario::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/city250.toml"))).unwrap();
    /// assert_eq!(s.name, "city250");
    /// let pp_facade::Space::Grid(g) = &s.space else { panic!("a grid scenario") };
    /// assert_eq!(g.queries.len(), 10);
    /// ```
    pub fn load(path: &Path) -> Result<Scenario, FacadeError> {
        let text = std::fs::read_to_string(path).map_err(|e| FacadeError::Scenario {
            file: path.to_owned(),
            line: 0,
            message: e.to_string(),
        })?;
        Self::parse(&text, path)
    }

    /// A grid scenario built in memory (for generated maps): no inflation, no parameters.
    ///
    /// # Errors
    /// [`FacadeError::Grid`] when a start or goal is out of bounds or blocked.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let grid = Grid2::from_ascii("...\n.#.\n...\n").unwrap();
    /// let s = pp_facade::Scenario::from_grid("gen", grid, Movement2::EIGHT, vec![(Cell2::new(0, 0), Cell2::new(2, 2))]).unwrap();
    /// assert_eq!(pp_facade::run(&s, 0, "dijkstra", &Default::default()).unwrap().path_length, 4.0);
    /// assert!(pp_facade::Scenario::from_grid("bad", Grid2::new(2, 2).unwrap(), Movement2::EIGHT, vec![(Cell2::new(0, 0), Cell2::new(5, 5))]).is_err());
    /// ```
    pub fn from_grid(
        name: &str,
        grid: Grid2,
        movement: Movement2,
        queries: Vec<(Cell2, Cell2)>,
    ) -> Result<Scenario, FacadeError> {
        for &(s, g) in &queries {
            grid.check_free("start", s.x.into(), s.y.into())?;
            grid.check_free("goal", g.x.into(), g.y.into())?;
        }
        Ok(Scenario {
            name: name.to_owned(),
            file: PathBuf::from(format!("<{name}>")),
            space: Space::Grid(GridScenario { raw_grid: grid.clone(), grid, movement, queries, target: None }),
            params: BTreeMap::new(),
            spec: ScenarioFile::default(),
        })
    }

    /// Parses scenario text; relative map paths are resolved against `path`'s folder.
    ///
    /// # Errors
    /// As [`Scenario::load`].
    ///
    /// ```
    /// use std::path::Path;
    /// let text = "[map]\nascii_inline = \"...\\n.#.\\n...\\n\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 2]\n";
    /// let s = pp_facade::Scenario::parse(text, Path::new("inline.toml")).unwrap();
    /// assert_eq!(s.name, "inline");
    /// let err = pp_facade::Scenario::parse("[[query]]\nstart = [0, 0]\ngoal = [1, 1]\nspeed = 3\n", Path::new("bad.toml")).unwrap_err();
    /// assert!(err.to_string().starts_with("bad.toml:4:"), "{err}");
    /// ```
    pub fn parse(text: &str, path: &Path) -> Result<Scenario, FacadeError> {
        let scenario_error =
            |line: usize, message: String| FacadeError::Scenario { file: path.to_owned(), line, message };
        let spec: ScenarioFile = toml::from_str(text).map_err(|e| {
            let line = e.span().map_or(0, |s| line_of(text, s.start));
            scenario_error(line, e.message().to_owned())
        })?;
        let line_of_key = |key: &str| text.lines().position(|l| l.trim_start().starts_with(key)).map_or(0, |i| i + 1);
        let name = spec.name.clone().unwrap_or_else(|| {
            path.file_stem().map_or_else(|| "scenario".to_owned(), |s| s.to_string_lossy().into_owned())
        });
        let dir = path.parent().unwrap_or(Path::new("."));
        let space = match (&spec.map, &spec.world) {
            (Some(_), Some(_)) => {
                return Err(scenario_error(line_of_key("[world]"), "give either [map] or [world], not both".into()));
            }
            (None, None) => {
                return Err(scenario_error(0, "expected a [map] (grid) or [world] (continuous) table".into()));
            }
            (Some(map), None) => Space::Grid(load_grid(map, &spec, dir, text, path)?),
            (None, Some(world)) => Space::Continuous(load_world(world, &spec, text, path)?),
        };
        Ok(Scenario { name, file: path.to_owned(), space, params: spec.params.clone(), spec })
    }
}

fn load_grid(
    map: &MapSpec,
    spec: &ScenarioFile,
    dir: &Path,
    text: &str,
    path: &Path,
) -> Result<GridScenario, FacadeError> {
    let scenario_error = |line: usize, message: String| FacadeError::Scenario { file: path.to_owned(), line, message };
    let line_of_key = |key: &str| text.lines().position(|l| l.trim_start().starts_with(key)).map_or(0, |i| i + 1);
    let sources = [map.movingai.is_some(), map.ascii.is_some(), map.ascii_inline.is_some(), map.ros.is_some()];
    if sources.iter().filter(|&&s| s).count() != 1 {
        return Err(scenario_error(
            line_of_key("[map]"),
            "expected exactly one of `movingai`, `ascii`, `ascii_inline`, `ros` in [map]".into(),
        ));
    }
    let raw_grid = if let Some(f) = &map.movingai {
        pp_grid::movingai::read_map(&dir.join(f))?
    } else if let Some(f) = &map.ascii {
        let file = dir.join(f);
        let text = std::fs::read_to_string(&file).map_err(|e| pp_grid::GridError::io(&file, &e))?;
        Grid2::from_ascii_named(&text, &file.to_string_lossy(), pp_grid::GridLimits::DEFAULT)?
    } else if let Some(inline) = &map.ascii_inline {
        Grid2::from_ascii_named(
            inline,
            &format!("{} [map] ascii_inline", path.display()),
            pp_grid::GridLimits::DEFAULT,
        )?
    } else {
        let f = map.ros.as_ref().map_or_else(PathBuf::new, |f| dir.join(f));
        pp_grid::ros::read_ros_map(&f)?.0
    };
    let movement = match map.movement.as_deref().unwrap_or("eight") {
        "four" => Movement2::FOUR,
        "eight" => Movement2::EIGHT,
        "eight-cutting" => Movement2::EIGHT_CUTTING,
        other => {
            return Err(scenario_error(
                line_of_key("movement"),
                format!("movement {other:?} is not one of \"four\", \"eight\", \"eight-cutting\""),
            ));
        }
    };
    let radius = spec.robot.radius;
    if !(radius.is_finite() && 0.0 <= radius) {
        return Err(scenario_error(line_of_key("radius"), format!("robot radius {radius} must be finite and >= 0")));
    }
    let grid = if 0.0 < radius { pp_grid::inflate::inflate(&raw_grid, radius)? } else { raw_grid.clone() };
    let mut queries = Vec::with_capacity(spec.queries.len());
    let query_lines: Vec<usize> =
        text.lines().enumerate().filter(|(_, l)| l.trim_start().starts_with("[[query]]")).map(|(i, _)| i + 1).collect();
    for (qi, q) in spec.queries.iter().enumerate() {
        let line = query_lines.get(qi).copied().unwrap_or(0);
        let cell = |what: &'static str, v: &[f64]| -> Result<Cell2, FacadeError> {
            if v.len() != 2 || v.iter().any(|c| c.fract() != 0.0 || !c.is_finite()) {
                return Err(scenario_error(line, format!("query {qi}: {what} {v:?} must be two integers [x, y]")));
            }
            grid.check_free(what, v[0] as i64, v[1] as i64).map_err(|e| {
                scenario_error(
                    line,
                    format!(
                        "query {qi}: {e}{}",
                        if 0.0 < radius { " (after inflation for the robot radius)" } else { "" }
                    ),
                )
            })
        };
        queries.push((cell("start", &q.start)?, cell("goal", &q.goal)?));
    }
    if queries.is_empty() {
        return Err(scenario_error(0, "expected at least one [[query]] with start and goal".into()));
    }
    if let Some(t) = &spec.target {
        let line = line_of_key("[target]");
        if t.trajectory.is_some() == t.random_steps.is_some() {
            return Err(scenario_error(line, "[target] needs exactly one of `trajectory` and `random_steps`".into()));
        }
        if t.period == Some(0) {
            return Err(scenario_error(line, "[target] period must be at least 1".into()));
        }
        if let Some(traj) = &t.trajectory {
            for (qi, &(_, goal)) in queries.iter().enumerate() {
                if traj.first() != Some(&[i64::from(goal.x), i64::from(goal.y)]) {
                    return Err(scenario_error(
                        line,
                        format!("query {qi}: the target trajectory must start at the query's goal {goal}"),
                    ));
                }
            }
        }
    }
    Ok(GridScenario { grid, raw_grid, movement, queries, target: spec.target.clone() })
}

fn load_world(
    world: &WorldSpec,
    spec: &ScenarioFile,
    text: &str,
    path: &Path,
) -> Result<ContinuousScenario, FacadeError> {
    let scenario_error = |line: usize, message: String| FacadeError::Scenario { file: path.to_owned(), line, message };
    let line_of_key = |key: &str| text.lines().position(|l| l.trim_start().starts_with(key)).map_or(0, |i| i + 1);
    if spec.robot.links.is_some() {
        return Err(scenario_error(
            line_of_key("links"),
            "planar arms are planned with the pp-sampling API (ArmSpace); the comparison harness runs disc robots"
                .into(),
        ));
    }
    if world.bounds.len() == 6 || !world.boxes.is_empty() || !world.spheres.is_empty() {
        return Err(scenario_error(
            line_of_key("bounds"),
            "3D worlds are planned with the pp-sampling API (SphereSpace); the comparison harness runs 2D worlds"
                .into(),
        ));
    }
    let [x0, y0, x1, y1] = world.bounds[..] else {
        return Err(scenario_error(
            line_of_key("bounds"),
            format!("bounds {:?}: expected [xmin, ymin, xmax, ymax]", world.bounds),
        ));
    };
    let mut b = World2::builder([x0, y0, x1, y1]);
    for r in &world.rects {
        b = b.rect([r[0], r[1]], [r[2], r[3]]);
    }
    for c in &world.circles {
        b = b.circle([c[0], c[1]], c[2]);
    }
    for p in &world.polygons {
        b = b.polygon(p);
    }
    let built = b.build().map_err(|e| scenario_error(line_of_key("[world]"), format!("world: {e}")))?;
    let radius = spec.robot.radius;
    if !(radius.is_finite() && 0.0 <= radius) {
        return Err(scenario_error(line_of_key("radius"), format!("robot radius {radius} must be finite and >= 0")));
    }
    let moving = world
        .moving
        .iter()
        .map(|m| MovingCircle { center: [m.circle[0], m.circle[1]], radius: m.circle[2], velocity: m.velocity })
        .collect();
    let query_lines: Vec<usize> =
        text.lines().enumerate().filter(|(_, l)| l.trim_start().starts_with("[[query]]")).map(|(i, _)| i + 1).collect();
    let mut queries = Vec::with_capacity(spec.queries.len());
    for (qi, q) in spec.queries.iter().enumerate() {
        let line = query_lines.get(qi).copied().unwrap_or(0);
        let point = |what: &str, v: &[f64]| -> Result<[f64; 2], FacadeError> {
            let [x, y] = v[..] else {
                return Err(scenario_error(line, format!("query {qi}: {what} {v:?} must be a point [x, y]")));
            };
            if !(x.is_finite() && y.is_finite()) {
                return Err(scenario_error(line, format!("query {qi}: {what} {v:?} is not finite")));
            }
            if !built.point_valid([x, y], radius) {
                return Err(scenario_error(
                    line,
                    format!(
                        "query {qi}: {what} {v:?} is outside the bounds or within the robot radius {radius} of an obstacle"
                    ),
                ));
            }
            Ok([x, y])
        };
        if let Some(t) = q.goal_tolerance
            && !(t.is_finite() && 0.0 <= t)
        {
            return Err(scenario_error(line, format!("query {qi}: goal_tolerance {t} must be finite and >= 0")));
        }
        queries.push(ContinuousQuery {
            start: point("start", &q.start)?,
            goal: point("goal", &q.goal)?,
            goal_tolerance: q.goal_tolerance,
        });
    }
    if queries.is_empty() {
        return Err(scenario_error(0, "expected at least one [[query]] with start and goal".into()));
    }
    Ok(ContinuousScenario { world: built, radius, moving, queries })
}
