//! Scenario files: a map or world, a robot, start/goal queries and planner parameters, for
//! every space pp plans in. The full format is in `docs/scenarios.md`.
//!
//! What the file describes decides the space:
//!
//! | file | space | queries |
//! |---|---|---|
//! | `[map]` with `movingai`, `ascii`, `ascii_inline`, `ros` or `image` | [`Space::Grid`] | cells `[x, y]`, or metres with `frame = "world"` |
//! | `[map]` with `voxel = "FILE.3dmap"` | [`Space::Voxel`] | cells `[x, y, z]` |
//! | `[world]` with four bounds, `[robot] radius` | [`Space::Continuous`] (a disc) | points `[x, y]` |
//! | `[world]` with six bounds, `boxes`, `spheres` | [`Space::Sphere`] (a sphere) | points `[x, y, z]` |
//! | `[world]` with four bounds, `[robot] links` | [`Space::Arm`] (a planar arm) | joint angles, radians |
//!
//! ```toml
//! name = "city250"
//! [map]
//! movingai = "city250.map"     # or: ascii = "map.txt", ascii_inline = "...", ros = "map.yaml", image = "m.png", voxel = "x.3dmap"
//! movement = "eight"           # "four", "eight" (default), "eight-cutting"; voxels: "six", "eighteen", "twenty-six" (default)
//! # resolution = 0.05          # metres per cell (ROS maps: from the YAML); origin = [x, y, yaw]
//! # frame = "world"            # queries and radius in metres (default "cells")
//! [robot]
//! radius = 0.0                 # cells; > 0 inflates a 2D map by an exact distance transform
//! [[query]]
//! start = [5, 5]
//! goal = [249, 246]
//! [params.weighted-astar]
//! weight = 2.0
//! ```
//!
//! Unknown keys are errors, so a typo never silently falls back to a default, and every
//! error names the file, the line of the value that is wrong (from the TOML parser's spans)
//! and the value.
//!
//! A new space (a car in SE(2), say) is a new [`Space`] variant with its loader in a file of
//! `scenario/`, a [`crate::SpaceKind`], and the planners of the registry that take it.

mod arm;
mod car;
mod grid;
mod world;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use pp_geometry::{PlanarArm, World2, World3};
use pp_grid::ros::RosMapInfo;
use pp_grid::{Cell2, Cell3, Grid2, Grid3, GridLimits, Movement2, Movement3};
use pp_reactive::MovingCircle;
use serde::Deserialize;

pub use car::{CarQuery, CarScenario, CarWorld};

use crate::FacadeError;
use crate::locate::{Locator, line_of};

/// The scenario file as written (before maps are read).
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// A short name, used in report titles. Default: the file stem.
    pub name: Option<String>,
    /// A grid map (2D or voxel scenarios).
    pub map: Option<MapSpec>,
    /// A continuous world (disc, sphere and arm scenarios).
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
    /// A Moving AI voxel map (`.3dmap`): a 3D grid scenario.
    pub voxel: Option<PathBuf>,
    /// 2D: `"four"`, `"eight"` (default) or `"eight-cutting"`; voxels: `"six"`,
    /// `"eighteen"` or `"twenty-six"` (default).
    pub movement: Option<String>,
    /// A bare occupancy image (`.pgm` or `.png`, map_server's thresholds), read as a ROS
    /// map without a YAML: give `resolution` and `origin` to plan in metres.
    pub image: Option<PathBuf>,
    /// Metres per cell, for maps whose file carries none (Moving AI, ASCII, images); ROS
    /// maps take theirs from the YAML.
    pub resolution: Option<f64>,
    /// World position `[x, y]` or `[x, y, yaw]` of the lower-left corner of the map, metres
    /// (as map_server's `origin`); with `resolution`. Default `[0, 0, 0]`.
    pub origin: Option<Vec<f64>>,
    /// What query positions and the robot radius are given in: `"cells"` (the default in a
    /// scenario file) or `"world"` (metres; needs a map with a resolution).
    pub frame: Option<Frame>,
    /// Whether unknown cells (map_server's band between the thresholds) are obstacles.
    /// Default false: unknown space is free, as map_server's `trinary` map leaves it to the
    /// planner.
    pub unknown_is_blocked: Option<bool>,
    /// Distance beyond the robot's radius over which cell costs rise near obstacles (Nav2's
    /// inflation layer), in the scenario's frame. Default: none (uniform costs).
    pub inflation_radius: Option<f64>,
    /// Exponential decay of that cost per unit of distance (Nav2's `cost_scaling_factor`),
    /// in the scenario's frame. Default 1.0 per cell, or 1.0 per metre in the world frame.
    pub cost_scaling_factor: Option<f64>,
}

/// The units of a grid scenario's query positions and robot radius.
///
/// ```
/// let f: pp_facade::Frame = serde_json::from_str("\"world\"").unwrap();
/// assert_eq!(f, pp_facade::Frame::World);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Frame {
    /// Integer cells `[x, y]` (column, row from the top of the file), radius in cells.
    #[default]
    Cells,
    /// Metres in the map's world frame (map_server's: x right, y up from `origin`).
    World,
}

impl MapSpec {
    /// The map spec of a bare map file, chosen by its extension: `.map` Moving AI, `.3dmap`
    /// voxels, `.yaml`/`.yml` ROS, `.pgm`/`.png` a bare occupancy image, anything else pp's
    /// ASCII format. For a command line that takes a map without a scenario file.
    ///
    /// ```
    /// use pp_facade::MapSpec;
    /// let m = MapSpec::from_map_file("maps/arena.map".as_ref());
    /// assert_eq!(m.movingai.as_deref(), Some(std::path::Path::new("maps/arena.map")));
    /// assert!(MapSpec::from_map_file("a.3dmap".as_ref()).voxel.is_some());
    /// assert!(MapSpec::from_map_file("room.yaml".as_ref()).ros.is_some());
    /// assert!(MapSpec::from_map_file("maze.txt".as_ref()).ascii.is_some());
    /// assert!(MapSpec::from_map_file("scan.PNG".as_ref()).image.is_some());
    /// assert!(MapSpec::from_map_file("room.pgm".as_ref()).image.is_some());
    /// ```
    #[must_use]
    pub fn from_map_file(path: &Path) -> MapSpec {
        let file = Some(path.to_owned());
        let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("map") => MapSpec { movingai: file, ..MapSpec::default() },
            Some("3dmap") => MapSpec { voxel: file, ..MapSpec::default() },
            Some("yaml" | "yml") => MapSpec { ros: file, ..MapSpec::default() },
            Some("pgm" | "png") => MapSpec { image: file, ..MapSpec::default() },
            _ => MapSpec { ascii: file, ..MapSpec::default() },
        }
    }
}

/// A continuous world: bounds and obstacles.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct WorldSpec {
    /// `[xmin, ymin, xmax, ymax]`, or `[xmin, ymin, zmin, xmax, ymax, zmax]` in 3D.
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
    /// Circles moving at constant velocity (2D disc scenarios, for the reactive planners).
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
    /// Link lengths of a planar arm (2 to 7 links); makes the scenario an arm scenario.
    pub links: Option<Vec<f64>>,
    /// The arm's fixed base. Default `[0, 0]`.
    pub base: Option<[f64; 2]>,
    /// Joint limits `[lo, hi]` in radians, for every joint. Default `[-π, π]`.
    pub joint_limits: Option<[f64; 2]>,
    /// Radius of the arm's link capsules. Default 0.
    pub link_radius: Option<f64>,
    /// Whether non-adjacent links must stay apart. Default false.
    pub self_collision: Option<bool>,
    /// A car's rectangle `[length, width]` or `[length, width, rear_offset]`; makes the
    /// scenario a car scenario (see [`CarScenario`]).
    pub footprint: Option<Vec<f64>>,
    /// A car's minimum turning radius (> 0; required with `footprint`).
    pub min_turning_radius: Option<f64>,
    /// Whether a car may reverse (Reeds–Shepp). Default false (Dubins).
    pub reverse: Option<bool>,
    /// Clearance of a car's swept-footprint check, > 0. Default 0.05.
    pub sweep_margin: Option<f64>,
}

/// One start/goal query.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuerySpec {
    /// Start: a cell on grids, a point or a configuration otherwise.
    pub start: Vec<f64>,
    /// Goal, as the start.
    pub goal: Vec<f64>,
    /// Distance within which a continuous goal counts as reached.
    pub goal_tolerance: Option<f64>,
}

/// A 2D grid scenario ready to plan on.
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
    /// The map's world frame when it has one (ROS maps: resolution and origin), for
    /// converting metres to cells and back ([`RosMapInfo::cell_to_world`],
    /// [`RosMapInfo::world_to_cell`]).
    pub frame: Option<RosMapInfo>,
    /// Which cells of the map are unknown (map_server's band between the thresholds), for
    /// ROS maps and images: row-major like the grid's indices. `None` for other maps.
    pub unknown: Option<Vec<bool>>,
}

/// A 3D voxel-grid scenario ready to plan on.
///
/// ```
/// let s = pp_facade::Scenario::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/voxel.toml"))).unwrap();
/// let pp_facade::Space::Voxel(v) = &s.space else { panic!("a voxel scenario") };
/// assert_eq!((v.grid.dims(), v.queries.len()), ([12, 8, 6], 2));
/// ```
#[derive(Debug, Clone)]
pub struct VoxelScenario {
    /// The voxel map.
    pub grid: Grid3,
    /// How the robot moves.
    pub movement: Movement3,
    /// The queries, validated against the map.
    pub queries: Vec<(Cell3, Cell3)>,
    /// The radius of the sphere the sampling planners move, voxels (`[robot] radius`, in
    /// `[0, 0.5)` so that the robot fits one voxel as on the grid; default 0, a point).
    pub radius: f64,
}

impl VoxelScenario {
    /// The occupied voxels as unit cubes, for the sampling planners' exact motion checks.
    ///
    /// # Errors
    /// [`FacadeError::Geometry`] when the map is beyond [`pp_geometry::voxel_world::MAX_VOXELS`].
    ///
    /// ```
    /// let s = pp_facade::Scenario::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/voxel.toml"))).unwrap();
    /// let pp_facade::Space::Voxel(v) = &s.space else { panic!("a voxel scenario") };
    /// let world = v.world().unwrap();
    /// assert_eq!((world.dims(), world.n_occupied()), (v.grid.dims(), v.grid.n_blocked()));
    /// ```
    pub fn world(&self) -> Result<pp_geometry::VoxelWorld, FacadeError> {
        let grid = &self.grid;
        Ok(pp_geometry::VoxelWorld::new(grid.dims(), |x, y, z| grid.is_blocked(Cell3::new(x, y, z)))?)
    }
}

/// One query of a continuous scenario of dimension `D` (points in the plane by default).
///
/// ```
/// let q: pp_facade::ContinuousQuery<3> = pp_facade::ContinuousQuery { start: [0.0; 3], goal: [1.0; 3], goal_tolerance: Some(0.1) };
/// assert_eq!(q.goal[2], 1.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousQuery<const D: usize = 2> {
    /// Start point.
    pub start: [f64; D],
    /// Goal point.
    pub goal: [f64; D],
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

/// A continuous 3D scenario ready to plan on: a sphere robot in a [`World3`].
///
/// ```
/// let s = pp_facade::Scenario::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/wall3d.toml"))).unwrap();
/// let pp_facade::Space::Sphere(w) = &s.space else { panic!("a 3D world") };
/// assert_eq!((w.radius, w.queries[0].start), (0.2, [1.0, 3.0, 3.0]));
/// ```
#[derive(Debug, Clone)]
pub struct SphereScenario {
    /// The world.
    pub world: World3,
    /// The robot's radius.
    pub radius: f64,
    /// The queries, validated against the world.
    pub queries: Vec<ContinuousQuery<3>>,
}

/// One joint-space query of an arm: one angle per joint, radians.
///
/// ```
/// let q = pp_facade::ArmQuery { start: vec![0.0, 0.5], goal: vec![1.0, -0.5], goal_tolerance: None };
/// assert_eq!(q.start.len(), q.goal.len());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ArmQuery {
    /// Start configuration.
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
    /// Joint-space distance (radians) within which the goal counts as reached.
    pub goal_tolerance: Option<f64>,
}

/// A planar-arm scenario ready to plan on: an arm among the obstacles of a [`World2`].
///
/// ```
/// let s = pp_facade::Scenario::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/arm5.toml"))).unwrap();
/// let pp_facade::Space::Arm(a) = &s.space else { panic!("an arm") };
/// assert_eq!((a.arm.n_joints(), a.queries[0].start.len()), (5, 5));
/// assert!(a.arm.config_valid(&a.world, &a.queries[0].goal));
/// ```
#[derive(Debug, Clone)]
pub struct ArmScenario {
    /// The arm (2 to 7 joints).
    pub arm: PlanarArm,
    /// The obstacles.
    pub world: World2,
    /// The queries, validated (within the limits, collision-free).
    pub queries: Vec<ArmQuery>,
}

/// What a scenario plans in.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum Space {
    /// A 2D grid.
    Grid(GridScenario),
    /// A 3D voxel grid.
    Voxel(VoxelScenario),
    /// A continuous 2D world with a disc robot.
    Continuous(ContinuousScenario),
    /// A continuous 3D world with a sphere robot.
    Sphere(SphereScenario),
    /// A planar arm among 2D obstacles, planned in joint space.
    Arm(ArmScenario),
    /// A car-like robot in SE(2) on a grid map or in a 2D world.
    Car(CarScenario),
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
            Space::Voxel(v) => v.queries.len(),
            Space::Continuous(c) => c.queries.len(),
            Space::Sphere(s) => s.queries.len(),
            Space::Arm(a) => a.queries.len(),
            Space::Car(c) => c.queries.len(),
        }
    }

    /// `"grid"`, `"chase"` (a grid with a moving target), `"voxel"`, `"continuous"`,
    /// `"continuous-3d"`, `"planar-arm"` or `"car"`, for messages.
    ///
    /// ```
    /// let s = pp_facade::Scenario::parse("[world]\nbounds = [0, 0, 0, 1, 1, 1]\n[[query]]\nstart = [0.1, 0.1, 0.1]\ngoal = [0.9, 0.9, 0.9]\n", std::path::Path::new("a.toml")).unwrap();
    /// assert_eq!(s.space.kind(), "continuous-3d");
    /// ```
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Space::Grid(g) if g.target.is_some() => "chase",
            Space::Grid(_) => "grid",
            Space::Voxel(_) => "voxel",
            Space::Continuous(_) => "continuous",
            Space::Sphere(_) => "continuous-3d",
            Space::Arm(_) => "planar-arm",
            Space::Car(_) => "car",
        }
    }
}

/// A loaded scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Its name.
    pub name: String,
    /// The file it came from (or `<name>` for scenarios built in memory).
    pub file: PathBuf,
    /// The space planned in.
    pub space: Space,
    /// Planner parameters from the file.
    pub params: BTreeMap<String, toml::Table>,
    /// The file as written.
    pub spec: ScenarioFile,
    /// The file's text (empty for scenarios built in memory), so that errors found later,
    /// such as a bad planner parameter, can name their line.
    pub text: String,
}

/// What the loaders share: the file, its text located, the error constructor.
pub(crate) struct Ctx<'a> {
    pub(crate) path: &'a Path,
    pub(crate) dir: &'a Path,
    pub(crate) at: Locator<'a>,
    pub(crate) spec: &'a ScenarioFile,
}

impl Ctx<'_> {
    pub(crate) fn error(&self, line: usize, message: String) -> FacadeError {
        FacadeError::Scenario { file: self.path.to_owned(), line, message }
    }

    /// The robot radius, checked finite and non-negative.
    pub(crate) fn radius(&self) -> Result<f64, FacadeError> {
        let radius = self.spec.robot.radius;
        if !(radius.is_finite() && 0.0 <= radius) {
            return Err(
                self.error(self.at.key("robot", "radius"), format!("robot radius {radius} must be finite and >= 0"))
            );
        }
        Ok(radius)
    }

    /// A query's goal tolerance, checked finite and non-negative.
    pub(crate) fn tolerance(&self, qi: usize) -> Result<Option<f64>, FacadeError> {
        match self.spec.queries[qi].goal_tolerance {
            Some(t) if !(t.is_finite() && 0.0 <= t) => Err(self.error(
                self.at.query(qi, "goal_tolerance"),
                format!("query {qi}: goal_tolerance {t} must be finite and >= 0"),
            )),
            t => Ok(t),
        }
    }

    pub(crate) fn no_queries(&self) -> FacadeError {
        self.error(0, "expected at least one [[query]] with start and goal".into())
    }

    /// Refuses the planar arm's `[robot]` keys (`links` among them when `with_links`): they
    /// describe a robot this scenario does not plan for.
    pub(crate) fn refuse_arm(&self, with_links: bool, why: &str) -> Result<(), FacadeError> {
        let r = &self.spec.robot;
        self.refuse(
            "robot",
            &[
                ("links", with_links && r.links.is_some()),
                ("base", r.base.is_some()),
                ("joint_limits", r.joint_limits.is_some()),
                ("link_radius", r.link_radius.is_some()),
                ("self_collision", r.self_collision.is_some()),
            ],
            why,
        )
    }

    /// Refuses a `[target]` table: only 2D grid scenarios (chases) have a moving target.
    pub(crate) fn refuse_target(&self, kind: &str) -> Result<(), FacadeError> {
        match &self.spec.target {
            Some(_) => Err(self.error(
                self.at.line(&[crate::locate::Step::Key("target")]),
                format!("[target]: a moving target is chased on 2D grid maps, not in {kind}"),
            )),
            None => Ok(()),
        }
    }

    /// Refuses the keys of another kind of scenario that are present, naming the first.
    pub(crate) fn refuse(&self, table: &str, keys: &[(&str, bool)], why: &str) -> Result<(), FacadeError> {
        match keys.iter().find(|(_, present)| *present) {
            Some((key, _)) => Err(self.error(self.at.key(table, key), format!("`{key}`: {why}"))),
            None => Ok(()),
        }
    }
}

impl Scenario {
    /// Reads a scenario file and the map it names.
    ///
    /// # Errors
    /// [`FacadeError::Scenario`] naming the file and line for malformed TOML, unknown keys,
    /// keys that do not fit the scenario's space, a missing or doubled map, a bad movement
    /// name, a query out of bounds, of the wrong dimension or in collision;
    /// [`FacadeError::Grid`] when the map file is malformed.
    ///
    /// ```
    /// let s = pp_facade::Scenario::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/city250.toml"))).unwrap();
    /// assert_eq!(s.name, "city250");
    /// let pp_facade::Space::Grid(g) = &s.space else { panic!("a grid scenario") };
    /// assert_eq!(g.queries.len(), 10);
    /// ```
    pub fn load(path: &Path) -> Result<Scenario, FacadeError> {
        let text = Self::read_text(path)?;
        Self::parse(&text, path)
    }

    /// Reads a scenario file's text: a regular file or a pipe (a device such as `/dev/zero`
    /// never ends), of at most [`GridLimits::DEFAULT`]'s `max_file_bytes`, in UTF-8.
    ///
    /// # Errors
    /// [`FacadeError::Scenario`] naming the file (line 0) when it cannot be read, is a folder
    /// or a device, is longer than the limit, or is not UTF-8 (then the line of the first bad
    /// byte).
    ///
    /// ```
    /// let e = pp_facade::Scenario::read_text(std::path::Path::new("/dev/zero")).unwrap_err();
    /// assert!(e.to_string().starts_with("/dev/zero:0: cannot read the scenario"), "{e}");
    /// ```
    pub fn read_text(path: &Path) -> Result<String, FacadeError> {
        read_capped(path, GridLimits::DEFAULT.max_file_bytes).map_err(|(line, why)| FacadeError::Scenario {
            file: path.to_owned(),
            line,
            message: format!("cannot read the scenario: {why}"),
        })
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
            space: Space::Grid(GridScenario {
                raw_grid: grid.clone(),
                grid,
                movement,
                queries,
                target: None,
                frame: None,
                unknown: None,
            }),
            params: BTreeMap::new(),
            spec: ScenarioFile::default(),
            text: String::new(),
        })
    }

    /// A scenario from a bare map file (kind chosen by [`MapSpec::from_map_file`]) and
    /// queries, as a command line without a scenario file builds it: default movement, no
    /// inflation, no parameters. Queries are cells.
    ///
    /// # Errors
    /// As [`Scenario::load`]; errors name the map file.
    ///
    /// ```
    /// use pp_facade::{QuerySpec, Scenario};
    /// let map = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/maze.txt"));
    /// let q = QuerySpec { start: vec![0.0, 0.0], goal: vec![19.0, 10.0], goal_tolerance: None };
    /// let s = Scenario::from_map_file(map, vec![q]).unwrap();
    /// assert_eq!(s.space.kind(), "grid");
    /// assert!(pp_facade::run(&s, 0, "astar", &Default::default()).unwrap().solved);
    /// ```
    pub fn from_map_file(map: &Path, queries: Vec<QuerySpec>) -> Result<Scenario, FacadeError> {
        let spec = ScenarioFile { map: Some(MapSpec::from_map_file(map)), queries, ..ScenarioFile::default() };
        Self::from_spec(spec, map)
    }

    /// A scenario from a spec built in code (a command line's flags): as [`Scenario::parse`]
    /// on the equivalent file, with map paths taken as given (not relative to `path`) and
    /// `path` naming the scenario in errors and reports.
    ///
    /// # Errors
    /// As [`Scenario::load`]; line numbers are 0.
    ///
    /// ```
    /// use pp_facade::{MapSpec, QuerySpec, Scenario, ScenarioFile};
    /// let map = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/maze.txt"));
    /// let q = QuerySpec { start: vec![0.0, 0.0], goal: vec![19.0, 10.0], goal_tolerance: None };
    /// let spec = ScenarioFile { map: Some(MapSpec { movement: Some("four".into()), ..MapSpec::from_map_file(map) }), queries: vec![q], ..Default::default() };
    /// let s = Scenario::from_spec(spec, map).unwrap();
    /// assert!(pp_facade::run(&s, 0, "bfs", &Default::default()).unwrap().solved);
    /// ```
    pub fn from_spec(spec: ScenarioFile, path: &Path) -> Result<Scenario, FacadeError> {
        let ctx = Ctx { path, dir: Path::new(""), at: Locator::new(""), spec: &spec };
        let space = match (&spec.map, &spec.world) {
            (Some(map), None) => grid::load(map, &ctx)?,
            _ => return Err(ctx.error(0, "a scenario built in code needs exactly a [map]".into())),
        };
        let name = spec
            .name
            .clone()
            .unwrap_or_else(|| path.file_stem().map_or_else(|| "map".to_owned(), |s| s.to_string_lossy().into_owned()));
        Ok(Scenario { name, file: path.to_owned(), space, params: spec.params.clone(), spec, text: String::new() })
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
            scenario_error(line, e.message().trim_end().to_owned())
        })?;
        let at = Locator::new(text);
        let known: Vec<&str> = crate::planners().iter().map(|p| p.name).collect();
        if let Some(name) = spec.params.keys().find(|n| !known.contains(&n.as_str())) {
            return Err(scenario_error(
                at.key("params", name),
                format!("[params.{name}]: no planner is called `{name}`; known: {}", known.join(", ")),
            ));
        }
        let name = spec.name.clone().unwrap_or_else(|| {
            path.file_stem().map_or_else(|| "scenario".to_owned(), |s| s.to_string_lossy().into_owned())
        });
        let dir = path.parent().unwrap_or(Path::new("."));
        let ctx = Ctx { path, dir, at, spec: &spec };
        let space = match (&spec.map, &spec.world) {
            (map, world) if car::is_car(&spec.robot) => Space::Car(car::load(map.as_ref(), world.as_ref(), &ctx)?),
            (Some(_), Some(_)) => {
                return Err(ctx.error(
                    ctx.at.line(&[crate::locate::Step::Key("world")]),
                    "give either [map] or [world], not both".into(),
                ));
            }
            (None, None) => {
                return Err(ctx.error(0, "expected a [map] (grid) or [world] (continuous) table".into()));
            }
            (Some(map), None) => grid::load(map, &ctx)?,
            (None, Some(world)) => {
                if spec.robot.links.is_some() {
                    Space::Arm(arm::load(world, &ctx)?)
                } else if world.bounds.len() == 6 || !world.boxes.is_empty() || !world.spheres.is_empty() {
                    Space::Sphere(world::load_sphere(world, &ctx)?)
                } else {
                    Space::Continuous(world::load_disc(world, &ctx)?)
                }
            }
        };
        Ok(Scenario { name, file: path.to_owned(), space, params: spec.params.clone(), spec, text: text.to_owned() })
    }
}

/// Reads at most `cap` bytes of UTF-8 text from a regular file or a pipe; the error is the
/// line (0, or that of the first byte that is not UTF-8) and why.
fn read_capped(path: &Path, cap: u64) -> Result<String, (usize, String)> {
    use std::io::Read as _;
    let file = std::fs::File::open(path).map_err(|e| (0, e.to_string()))?;
    let kind = file.metadata().map_err(|e| (0, e.to_string()))?.file_type();
    if kind.is_dir() {
        return Err((0, "it is a folder, expected a file".into()));
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if kind.is_char_device() || kind.is_block_device() || kind.is_socket() {
            return Err((0, "it is a device or socket, expected a regular file".into()));
        }
    }
    let mut bytes = Vec::new();
    // One byte past the cap tells a file that is too long from one that fits.
    file.take(cap.saturating_add(1)).read_to_end(&mut bytes).map_err(|e| (0, e.to_string()))?;
    if cap < bytes.len() as u64 {
        return Err((0, format!("it is longer than {cap} bytes (GridLimits::max_file_bytes)")));
    }
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        (line_of(&String::from_utf8_lossy(valid), valid.len()), "expected UTF-8 text, found an invalid byte".into())
    })
}
