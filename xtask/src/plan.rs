//! `cargo xtask plan SCENARIO --algorithm NAME`: run sampling, reactive or visibility-graph
//! planners on a continuous scenario and print one record per query and run.
//!
//! 2D disc-robot scenarios (`[world]` with four bounds, `[robot] radius`) go through the
//! facade ([`pp_facade::run`]). 3D worlds (six bounds, `boxes`, `spheres`; a sphere robot) and
//! planar arms (`[robot] links = [...]`, joint-space queries) are refused by the facade's
//! `Scenario::load` (the comparison harness is 2D), so this module reads them itself and
//! runs pp-sampling directly on a `SphereSpace` or an `ArmSpace::<N>` (N = 2..=7 joints).
//!
//! Every record has the fields `algorithm`, `query`, `seed`, `solved`, `cost` (null when
//! unsolved), `iterations`, `tree_size`, `collision_checks` (null when the planner does not
//! count them), `time_us`, `first_solution_us` (null if none) and `path`; reactive planners
//! add `outcome` (`reached` | `stuck` | `step-limit`), `stuck_at` (null or `[x, y]`) and
//! `min_clearance` (null when there is no obstacle). Bad input is a [`PlanError`] naming the
//! file and line; the command then exits with status 2.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use pp_facade::geometry::{JointLimits, PlanarArm, ShortcutConfig, World2, World3};
use pp_facade::sampling::{
    ArmSpace, BitStarConfig, RrtConfig, RrtConnectConfig, RrtStarConfig, SamplingResult, SphereSpace, StateSpace,
    bit_star, informed_rrt_star, rrt, rrt_connect, rrt_star, shortcut,
};
use pp_facade::{FacadeError, Report, RunOptions, Scenario, ScenarioFile, WorldSpec};

/// Options of `plan`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (TOML), see docs/scenarios.md.
    pub scenario: PathBuf,
    /// Planner to run (repeatable): rrt, rrt-star, rrt-connect, informed-rrt-star, bit-star,
    /// visibility-graph, potential-field, potential-field-escape, navigation-function.
    #[arg(long = "algorithm", value_name = "NAME", required = true)]
    pub algorithms: Vec<String>,
    /// Seed of the first run; run r uses seed + r.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Runs per query and planner (>= 1).
    #[arg(long, default_value_t = 1)]
    pub runs: u64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// A planner parameter, `NAME.KEY=VALUE` with VALUE in TOML (repeatable); overrides the
    /// file's `[params.NAME]`, for example `--param rrt-connect.step=0.5`.
    #[arg(long = "param", value_name = "NAME.KEY=VALUE")]
    pub params: Vec<String>,
}

/// Output formats of `plan`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// An aligned table per query.
    Table,
    /// One JSON object per query, planner and run.
    Jsonl,
}

/// The planners `plan` runs, in the order of the docs.
pub const ALGORITHMS: [&str; 9] = [
    "rrt",
    "rrt-star",
    "rrt-connect",
    "informed-rrt-star",
    "bit-star",
    "visibility-graph",
    "potential-field",
    "potential-field-escape",
    "navigation-function",
];

/// The sampling planners: the only ones that run on 3D worlds and arms.
const SAMPLING: [&str; 5] = ["rrt", "rrt-star", "rrt-connect", "informed-rrt-star", "bit-star"];

/// Default joint-space motion resolution of arm scenarios, radians (the seed's π/100).
pub const ARM_RESOLUTION: f64 = std::f64::consts::PI / 100.0;
/// Default step of sampling planners on arm scenarios, radians (the seed's π/25).
pub const ARM_STEP: f64 = std::f64::consts::PI / 25.0;
/// Default step of sampling planners in 3D worlds, world units (the planners' default).
pub const SPHERE_STEP: f64 = 1.0;

/// What can go wrong in `plan`. Every variant about the scenario names the file and a
/// 1-based line (0 when the problem is not tied to one line).
#[derive(Debug, Clone, PartialEq)]
pub enum PlanError {
    /// The scenario file is unreadable, malformed, or describes an impossible problem.
    Scenario {
        /// The scenario file.
        file: PathBuf,
        /// 1-based line (0: the whole file).
        line: usize,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A planner parameter (from `[params.NAME]` or `--param`) has a bad name, type or value.
    Parameter {
        /// The scenario file.
        file: PathBuf,
        /// 1-based line of the key in the file (0: it came from `--param`).
        line: usize,
        /// The planner.
        planner: String,
        /// The key.
        key: String,
        /// What was wrong.
        message: String,
    },
    /// A planner rejected its input (for example a step of zero).
    Planner {
        /// The scenario file.
        file: PathBuf,
        /// 1-based line of the planner's `[params.NAME]` table (0 when there is none).
        line: usize,
        /// The planner.
        algorithm: String,
        /// The planner's error.
        message: String,
    },
    /// The algorithm name is not one `plan` runs.
    UnknownAlgorithm {
        /// The name given.
        name: String,
    },
    /// The algorithm does not run on this kind of scenario.
    NotApplicable {
        /// The scenario file.
        file: PathBuf,
        /// The algorithm.
        algorithm: String,
        /// The kind of scenario (`3D`, `planar-arm`, `grid`, `continuous`).
        kind: String,
        /// The planners of [`ALGORITHMS`] that do run on it.
        applicable: Vec<String>,
    },
    /// A command-line value is out of range.
    Argument {
        /// What was wrong.
        message: String,
    },
}

impl std::fmt::Display for PlanError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PlanError::Scenario { file, line, message } => write!(f, "{}:{line}: {message}", file.display()),
            PlanError::Parameter { file, line: 0, planner, key, message } => {
                write!(f, "--param {planner}.{key}: {message} (scenario {})", file.display())
            }
            PlanError::Parameter { file, line, planner, key, message } => {
                write!(f, "{}:{line}: parameter `{planner}.{key}`: {message}", file.display())
            }
            PlanError::Planner { file, line, algorithm, message } => {
                write!(f, "{}:{line}: {algorithm}: {message}", file.display())
            }
            PlanError::UnknownAlgorithm { name } => {
                write!(f, "unknown algorithm `{name}`; `plan` runs: {}", ALGORITHMS.join(", "))
            }
            PlanError::NotApplicable { file, algorithm, kind, applicable } => write!(
                f,
                "{}:0: algorithm `{algorithm}` does not run on {kind} scenarios (these run: {})",
                file.display(),
                applicable.join(", ")
            ),
            PlanError::Argument { message } => write!(f, "{message}"),
        }
    }
}

impl std::error::Error for PlanError {}

/// The reactive planners' extra fields.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ReactiveFields {
    /// `reached`, `stuck` or `step-limit`.
    pub outcome: String,
    /// Where the robot got stuck (`None` unless the outcome is `stuck`).
    pub stuck_at: Option<[f64; 2]>,
    /// Smallest distance from the robot's boundary to an obstacle along the run, world units
    /// (`None` when there is no obstacle).
    pub min_clearance: Option<f64>,
}

/// One run of one planner on one query.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Record {
    /// The planner's name.
    pub algorithm: String,
    /// Index of the query in the scenario.
    pub query: usize,
    /// The seed of this run.
    pub seed: u64,
    /// Whether a path was found (reactive planners: whether the goal was reached).
    pub solved: bool,
    /// Path cost: Euclidean length (radians in joint space); `None` when unsolved.
    pub cost: Option<f64>,
    /// Sampling planners: iterations; reactive planners: steps; visibility graph: nodes
    /// expanded by the graph search.
    pub iterations: Option<u64>,
    /// Vertices in the tree(s) of a sampling planner (`None` for the others).
    pub tree_size: Option<u64>,
    /// Collision checks of a sampling planner (`None` for the others).
    pub collision_checks: Option<u64>,
    /// Wall time of the planning call, microseconds.
    pub time_us: f64,
    /// Time to the first solution, microseconds (`None`: none, or not a sampling planner).
    pub first_solution_us: Option<f64>,
    /// The path (reactive planners: the trajectory, also when the goal was not reached).
    pub path: Vec<Vec<f64>>,
    /// Reactive planners only.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub reactive: Option<ReactiveFields>,
}

/// A sphere-robot query in 3D.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SphereQuery {
    start: [f64; 3],
    goal: [f64; 3],
    goal_tolerance: Option<f64>,
}

/// A joint-space query of an arm.
#[derive(Debug, Clone, PartialEq)]
struct ArmQuery {
    start: Vec<f64>,
    goal: Vec<f64>,
    goal_tolerance: Option<f64>,
}

/// What a scenario plans in.
#[derive(Debug, Clone)]
enum Problem {
    /// A 2D scenario the facade reads (disc robot; grid scenarios also load).
    Facade(Box<Scenario>),
    /// A sphere robot in a 3D world.
    Sphere { world: World3, radius: f64, queries: Vec<SphereQuery> },
    /// A planar arm among 2D obstacles.
    Arm { arm: PlanarArm, world: World2, queries: Vec<ArmQuery> },
}

impl Problem {
    /// The planners of [`ALGORITHMS`] that run on this problem.
    fn applicable(&self) -> Vec<String> {
        ALGORITHMS
            .iter()
            .filter(|a| match self {
                Problem::Facade(s) => pp_facade::planner(a).is_ok_and(|p| p.applies(&s.space)),
                _ => SAMPLING.contains(a),
            })
            .map(|a| (*a).to_owned())
            .collect()
    }

    fn kind(&self) -> String {
        match self {
            Problem::Facade(s) => s.space.kind().to_owned(),
            Problem::Sphere { .. } => "3D".to_owned(),
            Problem::Arm { .. } => "planar-arm".to_owned(),
        }
    }

    fn n_queries(&self) -> usize {
        match self {
            Problem::Facade(s) => s.space.n_queries(),
            Problem::Sphere { queries, .. } => queries.len(),
            Problem::Arm { queries, .. } => queries.len(),
        }
    }
}

/// A loaded scenario: its file, text (for line numbers), parsed spec and problem.
#[derive(Debug, Clone)]
pub struct Loaded {
    file: PathBuf,
    text: String,
    spec: ScenarioFile,
    problem: Problem,
}

impl Loaded {
    /// The scenario's name (its `name`, else the file stem).
    pub fn name(&self) -> String {
        self.spec.name.clone().unwrap_or_else(|| {
            self.file.file_stem().map_or_else(|| "scenario".to_owned(), |s| s.to_string_lossy().into_owned())
        })
    }
}

/// Converts a byte offset of a text into a 1-based line number.
fn line_of(text: &str, offset: usize) -> usize {
    1 + text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count()
}

/// A section header without quotes and spaces: `[params."rrt-connect"]` → `[params.rrt-connect]`.
fn normal_header(line: &str) -> String {
    line.split('#').next().unwrap_or("").chars().filter(|c| !c.is_whitespace() && *c != '"' && *c != '\'').collect()
}

/// Whether `line` assigns `key` (`key = ...`, `key=...`).
fn assigns(line: &str, key: &str) -> bool {
    line.trim_start().strip_prefix(key).is_some_and(|rest| rest.trim_start().starts_with('='))
}

/// 1-based lines of every header equal to `header` (normalised), in order.
fn header_lines(text: &str, header: &str) -> Vec<usize> {
    text.lines().enumerate().filter(|(_, l)| normal_header(l) == header).map(|(i, _)| i + 1).collect()
}

/// The line of `key` inside the block that starts at 1-based line `start` (up to the next
/// header), else `start`; 0 if `start` is 0.
fn key_in_block(text: &str, start: usize, key: &str) -> usize {
    if start == 0 {
        return 0;
    }
    for (i, l) in text.lines().enumerate().skip(start) {
        if l.trim_start().starts_with('[') {
            break;
        }
        if assigns(l, key) {
            return i + 1;
        }
    }
    start
}

/// The line of `key` in section `header` (`[robot]`, `[world]`), else of the header, else 0.
/// Top-level dotted keys are not searched.
fn key_in_section(text: &str, header: &str, key: &str) -> usize {
    key_in_block(text, header_lines(text, header).first().copied().unwrap_or(0), key)
}

/// Reads a scenario of any kind `plan` handles.
///
/// # Errors
/// [`PlanError::Scenario`] naming the file and line for an unreadable file, malformed TOML,
/// unknown keys, keys that do not fit the scenario kind, bad numbers, and queries that are
/// out of bounds, of the wrong dimension or in collision.
pub fn load(path: &Path) -> Result<Loaded, PlanError> {
    let text = std::fs::read_to_string(path).map_err(|e| PlanError::Scenario {
        file: path.to_owned(),
        line: 0,
        message: format!("cannot read the scenario: {e}"),
    })?;
    parse(&text, path)
}

/// Parses scenario text; `path` names it in errors and resolves relative map paths.
///
/// # Errors
/// As [`load`].
pub fn parse(text: &str, path: &Path) -> Result<Loaded, PlanError> {
    let err = |line: usize, message: String| PlanError::Scenario { file: path.to_owned(), line, message };
    let spec: ScenarioFile = toml::from_str(text).map_err(|e| {
        let line = e.span().map_or(0, |s| line_of(text, s.start));
        err(line, e.message().trim_end().to_owned())
    })?;
    let known: Vec<&str> = pp_facade::planners().iter().map(|p| p.name).collect();
    for name in spec.params.keys() {
        if !known.contains(&name.as_str()) {
            return Err(err(
                header_lines(text, &format!("[params.{name}]")).first().copied().unwrap_or(0),
                format!("[params.{name}]: no planner is called `{name}`; known: {}", known.join(", ")),
            ));
        }
    }
    let is_arm = spec.robot.links.is_some();
    let is_3d =
        spec.world.as_ref().is_some_and(|w| w.bounds.len() == 6 || !w.boxes.is_empty() || !w.spheres.is_empty());
    let problem = if is_arm || is_3d {
        let Some(world) = &spec.world else {
            return Err(err(key_in_section(text, "[robot]", "links"), "a planar arm needs a [world] table".into()));
        };
        if spec.map.is_some() {
            return Err(err(
                header_lines(text, "[map]").first().copied().unwrap_or(0),
                "give either [map] or [world], not both".into(),
            ));
        }
        if !world.moving.is_empty() {
            return Err(err(
                header_lines(text, "[[world.moving]]").first().copied().unwrap_or(0),
                "moving obstacles are only used by the reactive planners in 2D disc-robot scenarios".into(),
            ));
        }
        if is_arm { load_arm(world, &spec, text, path)? } else { load_sphere(world, &spec, text, path)? }
    } else {
        let scenario = Scenario::parse(text, path).map_err(|e| match e {
            FacadeError::Scenario { file, line, message } => PlanError::Scenario { file, line, message },
            other => {
                err(header_lines(text, "[map]").first().copied().unwrap_or(0), format!("cannot read the map: {other}"))
            }
        })?;
        Problem::Facade(Box::new(scenario))
    };
    Ok(Loaded { file: path.to_owned(), text: text.to_owned(), spec, problem })
}

/// Line of the `qi`-th `[[query]]` table (0 if not found).
fn query_line(text: &str, qi: usize) -> usize {
    header_lines(text, "[[query]]").get(qi).copied().unwrap_or(0)
}

fn check_tolerance(t: Option<f64>, qi: usize, line: usize, path: &Path) -> Result<(), PlanError> {
    match t {
        Some(t) if !(t.is_finite() && 0.0 <= t) => Err(PlanError::Scenario {
            file: path.to_owned(),
            line,
            message: format!("query {qi}: goal_tolerance {t} must be finite and >= 0"),
        }),
        _ => Ok(()),
    }
}

fn load_sphere(world: &WorldSpec, spec: &ScenarioFile, text: &str, path: &Path) -> Result<Problem, PlanError> {
    let err = |line: usize, message: String| PlanError::Scenario { file: path.to_owned(), line, message };
    let wkey = |k: &str| key_in_section(text, "[world]", k);
    let Ok(bounds) = <[f64; 6]>::try_from(&world.bounds[..]) else {
        return Err(err(
            wkey("bounds"),
            format!(
                "bounds {:?}: a 3D world (boxes, spheres) needs [xmin, ymin, zmin, xmax, ymax, zmax]",
                world.bounds
            ),
        ));
    };
    for (key, n) in [("rects", world.rects.len()), ("circles", world.circles.len()), ("polygons", world.polygons.len())]
    {
        if n > 0 {
            return Err(err(wkey(key), format!("`{key}` are 2D obstacles; a 3D world takes `boxes` and `spheres`")));
        }
    }
    let r = &spec.robot;
    if r.base.is_some() || r.joint_limits.is_some() || r.link_radius.is_some() || r.self_collision.is_some() {
        return Err(err(
            header_lines(text, "[robot]").first().copied().unwrap_or(0),
            "base, joint_limits, link_radius and self_collision describe a planar arm; give `links` too".into(),
        ));
    }
    let radius = r.radius;
    if !(radius.is_finite() && 0.0 <= radius) {
        return Err(err(
            key_in_section(text, "[robot]", "radius"),
            format!("robot radius {radius} must be finite and >= 0"),
        ));
    }
    let mut b = World3::builder(bounds);
    for x in &world.boxes {
        b = b.cuboid([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
    }
    for s in &world.spheres {
        b = b.sphere([s[0], s[1], s[2]], s[3]);
    }
    let built = b.build().map_err(|e| {
        let key = if e.to_string().contains("sphere") {
            "spheres"
        } else if e.to_string().contains("bounds") {
            "bounds"
        } else {
            "boxes"
        };
        err(wkey(key), format!("world: {e} (obstacles are counted boxes first, then spheres)"))
    })?;
    let mut queries = Vec::with_capacity(spec.queries.len());
    for (qi, q) in spec.queries.iter().enumerate() {
        let head = query_line(text, qi);
        let point = |what: &str, v: &[f64]| -> Result<[f64; 3], PlanError> {
            let line = key_in_block(text, head, what);
            let Ok(p) = <[f64; 3]>::try_from(v) else {
                return Err(err(line, format!("query {qi}: {what} {v:?} must be a point [x, y, z]")));
            };
            if !p.iter().all(|c| c.is_finite()) {
                return Err(err(line, format!("query {qi}: {what} {v:?} is not finite")));
            }
            if !built.in_bounds(p) {
                return Err(err(line, format!("query {qi}: {what} {v:?} is outside the bounds {bounds:?}")));
            }
            if !built.point_valid(p, radius) {
                return Err(err(
                    line,
                    format!("query {qi}: {what} {v:?} is within the robot radius {radius} of an obstacle"),
                ));
            }
            Ok(p)
        };
        let (start, goal) = (point("start", &q.start)?, point("goal", &q.goal)?);
        check_tolerance(q.goal_tolerance, qi, key_in_block(text, head, "goal_tolerance"), path)?;
        queries.push(SphereQuery { start, goal, goal_tolerance: q.goal_tolerance });
    }
    if queries.is_empty() {
        return Err(err(0, "expected at least one [[query]] with start and goal".into()));
    }
    Ok(Problem::Sphere { world: built, radius, queries })
}

fn load_arm(world: &WorldSpec, spec: &ScenarioFile, text: &str, path: &Path) -> Result<Problem, PlanError> {
    let err = |line: usize, message: String| PlanError::Scenario { file: path.to_owned(), line, message };
    let wkey = |k: &str| key_in_section(text, "[world]", k);
    let rkey = |k: &str| key_in_section(text, "[robot]", k);
    let Ok(bounds) = <[f64; 4]>::try_from(&world.bounds[..]) else {
        return Err(err(
            wkey("bounds"),
            format!("bounds {:?}: an arm's world needs [xmin, ymin, xmax, ymax]", world.bounds),
        ));
    };
    for (key, n) in [("boxes", world.boxes.len()), ("spheres", world.spheres.len())] {
        if n > 0 {
            return Err(err(wkey(key), format!("`{key}` are 3D obstacles; a planar arm moves among 2D ones")));
        }
    }
    let r = &spec.robot;
    if r.radius != 0.0 {
        return Err(err(
            rkey("radius"),
            format!("`radius` ({}) is a disc robot's; an arm's links have `link_radius`", r.radius),
        ));
    }
    let links = r.links.clone().unwrap_or_default();
    if !(2..=7).contains(&links.len()) {
        return Err(err(rkey("links"), format!("{} links: `plan` runs arms of 2 to 7 links", links.len())));
    }
    let limits = r.joint_limits.unwrap_or([-std::f64::consts::PI, std::f64::consts::PI]);
    if limits.iter().any(|l| l.is_nan()) || limits[0] >= limits[1] {
        return Err(err(rkey("joint_limits"), format!("joint_limits {limits:?}: expected [lo, hi] with lo < hi")));
    }
    let link_radius = r.link_radius.unwrap_or(0.0);
    let arm = PlanarArm::new(
        r.base.unwrap_or([0.0, 0.0]),
        &links,
        JointLimits::All(limits),
        link_radius,
        r.self_collision.unwrap_or(false),
    )
    .map_err(|e| {
        let s = e.to_string();
        let key = if s.contains("base") {
            "base"
        } else if s.contains("radius") {
            "link_radius"
        } else if s.contains("limit") {
            "joint_limits"
        } else {
            "links"
        };
        err(rkey(key), format!("robot: {e}"))
    })?;
    let mut b = World2::builder(bounds);
    for x in &world.rects {
        b = b.rect([x[0], x[1]], [x[2], x[3]]);
    }
    for c in &world.circles {
        b = b.circle([c[0], c[1]], c[2]);
    }
    for p in &world.polygons {
        b = b.polygon(p);
    }
    let built = b.build().map_err(|e| {
        err(
            header_lines(text, "[world]").first().copied().unwrap_or(0),
            format!("world: {e} (obstacles are counted rects, then circles, then polygons)"),
        )
    })?;
    let n = links.len();
    let mut queries = Vec::with_capacity(spec.queries.len());
    for (qi, q) in spec.queries.iter().enumerate() {
        let head = query_line(text, qi);
        let config = |what: &str, v: &[f64]| -> Result<Vec<f64>, PlanError> {
            let line = key_in_block(text, head, what);
            if v.len() != n {
                return Err(err(line, format!("query {qi}: {what} {v:?} must give {n} joint angles (radians)")));
            }
            if !v.iter().all(|c| c.is_finite()) {
                return Err(err(line, format!("query {qi}: {what} {v:?} is not finite")));
            }
            if !arm.within_limits(v) {
                return Err(err(line, format!("query {qi}: {what} {v:?} is outside the joint limits {limits:?}")));
            }
            if !arm.config_valid(&built, v) {
                return Err(err(
                    line,
                    format!(
                        "query {qi}: {what} {v:?} collides (a link within link_radius {link_radius} of an obstacle{})",
                        if arm.self_collision() { ", or of another link" } else { "" }
                    ),
                ));
            }
            Ok(v.to_vec())
        };
        let (start, goal) = (config("start", &q.start)?, config("goal", &q.goal)?);
        check_tolerance(q.goal_tolerance, qi, key_in_block(text, head, "goal_tolerance"), path)?;
        queries.push(ArmQuery { start, goal, goal_tolerance: q.goal_tolerance });
    }
    if queries.is_empty() {
        return Err(err(0, "expected at least one [[query]] with start and goal".into()));
    }
    Ok(Problem::Arm { arm, world: built, queries })
}

/// A planner's parameters: the file's `[params.NAME]` overridden by `--param`, with typed
/// accessors whose errors name the key's line.
struct Params<'a> {
    planner: &'a str,
    table: toml::Table,
    from_cli: BTreeSet<String>,
    loaded: &'a Loaded,
}

impl<'a> Params<'a> {
    fn new(planner: &'a str, loaded: &'a Loaded, overrides: &BTreeMap<String, toml::Table>) -> Self {
        let mut table = loaded.spec.params.get(planner).cloned().unwrap_or_default();
        let mut from_cli = BTreeSet::new();
        if let Some(over) = overrides.get(planner) {
            for (k, v) in over {
                table.insert(k.clone(), v.clone());
                from_cli.insert(k.clone());
            }
        }
        Self { planner, table, from_cli, loaded }
    }

    fn table_line(&self) -> usize {
        header_lines(&self.loaded.text, &format!("[params.{}]", self.planner)).first().copied().unwrap_or(0)
    }

    fn line(&self, key: &str) -> usize {
        if self.from_cli.contains(key) { 0 } else { key_in_block(&self.loaded.text, self.table_line(), key) }
    }

    fn error(&self, key: &str, message: String) -> PlanError {
        PlanError::Parameter {
            file: self.loaded.file.clone(),
            line: self.line(key),
            planner: self.planner.to_owned(),
            key: key.to_owned(),
            message,
        }
    }

    fn planner_error(&self, e: impl std::fmt::Display) -> PlanError {
        PlanError::Planner {
            file: self.loaded.file.clone(),
            line: self.table_line(),
            algorithm: self.planner.to_owned(),
            message: if self.from_cli.is_empty() {
                e.to_string()
            } else {
                let keys: Vec<&str> = self.from_cli.iter().map(String::as_str).collect();
                format!("{e} (--param set: {})", keys.join(", "))
            },
        }
    }

    fn check_keys(&self, allowed: &[&str]) -> Result<(), PlanError> {
        match self.table.keys().find(|k| !allowed.contains(&k.as_str())) {
            Some(k) => Err(self.error(
                k,
                format!(
                    "unknown parameter; `{}` accepts here: {}",
                    self.planner,
                    if allowed.is_empty() { "none".to_owned() } else { allowed.join(", ") }
                ),
            )),
            None => Ok(()),
        }
    }

    fn float(&self, key: &str, default: f64) -> Result<f64, PlanError> {
        match self.table.get(key) {
            None => Ok(default),
            Some(toml::Value::Float(f)) if f.is_finite() => Ok(*f),
            Some(toml::Value::Integer(i)) => Ok(*i as f64),
            Some(other) => Err(self.error(key, format!("expected a finite number, found {other}"))),
        }
    }

    fn uint(&self, key: &str, default: u64) -> Result<u64, PlanError> {
        match self.table.get(key) {
            None => Ok(default),
            Some(toml::Value::Integer(i)) if 0 <= *i => Ok(*i as u64),
            Some(other) => Err(self.error(key, format!("expected a non-negative integer, found {other}"))),
        }
    }

    fn boolean(&self, key: &str, default: bool) -> Result<bool, PlanError> {
        match self.table.get(key) {
            None => Ok(default),
            Some(toml::Value::Boolean(b)) => Ok(*b),
            Some(other) => Err(self.error(key, format!("expected true or false, found {other}"))),
        }
    }

    /// `max_time_ms`: absent → no budget; otherwise finite and >= 0.
    fn max_time(&self) -> Result<Option<Duration>, PlanError> {
        if !self.table.contains_key("max_time_ms") {
            return Ok(None);
        }
        let t = self.float("max_time_ms", 0.0)?;
        if t < 0.0 {
            return Err(self.error("max_time_ms", format!("{t} must be >= 0 milliseconds")));
        }
        Duration::try_from_secs_f64(t / 1e3).map(Some).map_err(|e| self.error("max_time_ms", e.to_string()))
    }
}

/// The keys a sampling planner accepts outside the facade (the facade's list, plus
/// `resolution` on arms).
fn sampling_keys(name: &str, arm: bool) -> Vec<&'static str> {
    let mut keys: Vec<&'static str> =
        pp_facade::planner(name).map(|p| p.params.iter().map(|d| d.key).collect()).unwrap_or_default();
    if arm {
        keys.push("resolution");
    }
    keys
}

/// Runs sampling planner `name` on a state space and turns the result into a record.
#[allow(clippy::too_many_arguments)]
fn run_sampling<const D: usize, S: StateSpace<D>>(
    name: &str,
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    query_tolerance: Option<f64>,
    default_step: f64,
    params: &Params<'_>,
    seed: u64,
) -> Result<(SamplingResult<D>, f64), PlanError> {
    let step = params.float("step", default_step)?;
    let max_time = params.max_time()?;
    let t = Instant::now();
    let mut result = match name {
        "rrt" => {
            let d = RrtConfig::default();
            let c = RrtConfig {
                step,
                goal_bias: params.float("goal_bias", d.goal_bias)?,
                goal_tolerance: params.float("goal_tolerance", query_tolerance.unwrap_or(d.goal_tolerance))?,
                max_iterations: params.uint("max_iterations", d.max_iterations)?,
                max_time,
                record_tree: false,
            };
            rrt(space, start, goal, &c, seed)
        }
        "rrt-connect" => {
            let d = RrtConnectConfig::default();
            let c = RrtConnectConfig {
                step,
                max_iterations: params.uint("max_iterations", d.max_iterations)?,
                max_time,
                record_tree: false,
            };
            rrt_connect(space, start, goal, &c, seed)
        }
        "rrt-star" | "informed-rrt-star" => {
            let d = RrtStarConfig::default();
            let c = RrtStarConfig {
                step,
                goal_bias: params.float("goal_bias", d.goal_bias)?,
                goal_tolerance: params.float("goal_tolerance", query_tolerance.unwrap_or(d.goal_tolerance))?,
                max_iterations: params.uint("max_iterations", d.max_iterations)?,
                max_time,
                rewire_factor: params.float("rewire_factor", d.rewire_factor)?,
                stop_at_first_solution: params.boolean("stop_at_first_solution", d.stop_at_first_solution)?,
                ..d
            };
            if name == "rrt-star" {
                rrt_star(space, start, goal, &c, seed)
            } else {
                informed_rrt_star(space, start, goal, &c, seed)
            }
        }
        _ => {
            let d = BitStarConfig::default();
            let batch = params.uint("batch_size", d.batch_size as u64)?;
            let c = BitStarConfig {
                batch_size: usize::try_from(batch).map_err(|e| params.error("batch_size", e.to_string()))?,
                max_batches: params.uint("max_batches", d.max_batches)?,
                max_iterations: params.uint("max_iterations", d.max_iterations)?,
                max_time,
                rewire_factor: params.float("rewire_factor", d.rewire_factor)?,
                stop_at_first_solution: params.boolean("stop_at_first_solution", d.stop_at_first_solution)?,
                record_tree: false,
            };
            bit_star(space, start, goal, &c, seed)
        }
    }
    .map_err(|e| params.planner_error(e))?;
    if params.boolean("shortcut", false)?
        && let Some(p) = &result.path
    {
        let (short, _) = shortcut(space, p, &ShortcutConfig::default(), seed);
        result.path = Some(short);
    }
    Ok((result, t.elapsed().as_secs_f64() * 1e6))
}

fn sampling_record<const D: usize>(
    name: &str,
    query: usize,
    seed: u64,
    result: &SamplingResult<D>,
    time_us: f64,
) -> Record {
    let st = &result.stats;
    Record {
        algorithm: name.to_owned(),
        query,
        seed,
        solved: result.path.is_some(),
        cost: result.path.as_ref().map(|p| p.cost),
        iterations: Some(st.iterations),
        tree_size: Some(st.tree_size as u64),
        collision_checks: Some(st.collision_checks),
        time_us,
        first_solution_us: st.first_solution_us.map(|t| t as f64),
        path: result.path.as_ref().map(|p| p.states.iter().map(|s| s.to_vec()).collect()).unwrap_or_default(),
        reactive: None,
    }
}

/// One arm run with the joint count as a const generic.
#[allow(clippy::too_many_arguments)]
fn run_arm<const N: usize>(
    name: &str,
    arm: &PlanarArm,
    world: &World2,
    q: &ArmQuery,
    query: usize,
    params: &Params<'_>,
    seed: u64,
) -> Result<Record, PlanError> {
    let resolution = params.float("resolution", ARM_RESOLUTION)?;
    let space = ArmSpace::<N>::new(arm, world, resolution).map_err(|e| params.error("resolution", e.to_string()))?;
    let joints = |v: &[f64]| -> Result<[f64; N], PlanError> {
        <[f64; N]>::try_from(v).map_err(|_| params.planner_error(format!("query {query}: expected {N} joint angles")))
    };
    let (result, time_us) =
        run_sampling(name, &space, joints(&q.start)?, joints(&q.goal)?, q.goal_tolerance, ARM_STEP, params, seed)?;
    Ok(sampling_record(name, query, seed, &result, time_us))
}

/// Calls `run_arm::<N>` for the arm's joint count, N in 2..=7.
macro_rules! arm_dispatch {
    ($n:expr, $args:tt) => {
        match $n {
            2 => arm_dispatch!(@call 2, $args),
            3 => arm_dispatch!(@call 3, $args),
            4 => arm_dispatch!(@call 4, $args),
            5 => arm_dispatch!(@call 5, $args),
            6 => arm_dispatch!(@call 6, $args),
            7 => arm_dispatch!(@call 7, $args),
            n => Err(PlanError::Argument { message: format!("{n} joints: `plan` runs arms of 2 to 7 links") }),
        }
    };
    (@call $k:literal, ($($arg:expr),*)) => {
        run_arm::<$k>($($arg),*)
    };
}

/// A value of the facade's stats as an integer counter.
fn stat(report: &Report, key: &str) -> Option<u64> {
    report.stats.get(key).map(|&v| v as u64)
}

fn facade_record(name: &str, seed: u64, report: &Report) -> Record {
    let family = pp_facade::planner(name).map(|p| p.family).unwrap_or("");
    let reactive = (family == "reactive").then(|| ReactiveFields {
        outcome: report
            .stats
            .keys()
            .find_map(|k| k.strip_prefix("outcome_"))
            .map_or_else(|| if report.solved { "reached" } else { "stuck" }.to_owned(), str::to_owned),
        stuck_at: match (report.stats.get("stuck_x"), report.stats.get("stuck_y")) {
            (Some(&x), Some(&y)) => Some([x, y]),
            _ => None,
        },
        min_clearance: report.stats.get("min_clearance").copied().filter(|c| c.is_finite()),
    });
    let iterations = match family {
        "sampling" => stat(report, "iterations"),
        "reactive" => stat(report, "steps"),
        _ => stat(report, "expanded"),
    };
    Record {
        algorithm: name.to_owned(),
        query: report.query,
        seed,
        solved: report.solved,
        cost: report.solved.then_some(report.path_length),
        iterations,
        tree_size: stat(report, "tree_size"),
        collision_checks: stat(report, "collision_checks"),
        time_us: report.time_us,
        first_solution_us: report.stats.get("first_solution_us").copied(),
        path: report.path.clone(),
        reactive,
    }
}

/// Maps a facade error of a run to a [`PlanError`] naming the scenario file.
fn facade_error(e: FacadeError, params: &Params<'_>) -> PlanError {
    match e {
        FacadeError::Scenario { file, line, message } => PlanError::Scenario { file, line, message },
        FacadeError::Parameter { key, message, .. } => params.error(&key, message),
        FacadeError::UnknownAlgorithm { name, .. } => PlanError::UnknownAlgorithm { name },
        FacadeError::NotApplicable { algorithm, kind } => PlanError::NotApplicable {
            file: params.loaded.file.clone(),
            algorithm,
            kind: kind.to_owned(),
            applicable: params.loaded.problem.applicable(),
        },
        other => params.planner_error(other),
    }
}

/// Runs every algorithm on every query, `runs` times each (seed = `seed` + r), query-major.
///
/// # Errors
/// [`PlanError`]: an unknown or inapplicable algorithm, bad parameters (naming their line),
/// a planner rejecting its input, `runs` = 0 or a seed overflow.
pub fn plan(
    loaded: &Loaded,
    algorithms: &[String],
    seed: u64,
    runs: u64,
    overrides: &BTreeMap<String, toml::Table>,
) -> Result<Vec<Record>, PlanError> {
    if runs == 0 {
        return Err(PlanError::Argument { message: "--runs must be at least 1".into() });
    }
    if seed.checked_add(runs - 1).is_none() {
        return Err(PlanError::Argument { message: format!("--seed {seed} + --runs {runs} overflows u64") });
    }
    let known: Vec<&str> = pp_facade::planners().iter().map(|p| p.name).collect();
    for name in overrides.keys() {
        if !known.contains(&name.as_str()) {
            return Err(PlanError::Argument {
                message: format!("--param {name}.*: no planner is called `{name}`; known: {}", known.join(", ")),
            });
        }
    }
    for a in algorithms {
        if !ALGORITHMS.contains(&a.as_str()) {
            return Err(PlanError::UnknownAlgorithm { name: a.clone() });
        }
        let params = Params::new(a, loaded, overrides);
        match &loaded.problem {
            Problem::Facade(s) => {
                let info = pp_facade::planner(a).map_err(|e| facade_error(e, &params))?;
                if !info.applies(&s.space) {
                    return Err(PlanError::NotApplicable {
                        file: loaded.file.clone(),
                        algorithm: a.clone(),
                        kind: loaded.problem.kind(),
                        applicable: loaded.problem.applicable(),
                    });
                }
                // The facade turns max_time_ms into a Duration without checking it is finite.
                params.float("max_time_ms", 0.0)?;
            }
            Problem::Sphere { .. } | Problem::Arm { .. } => {
                if !SAMPLING.contains(&a.as_str()) {
                    return Err(PlanError::NotApplicable {
                        file: loaded.file.clone(),
                        algorithm: a.clone(),
                        kind: loaded.problem.kind(),
                        applicable: loaded.problem.applicable(),
                    });
                }
                params.check_keys(&sampling_keys(a, matches!(loaded.problem, Problem::Arm { .. })))?;
            }
        }
    }
    let mut records = Vec::new();
    for query in 0..loaded.problem.n_queries() {
        for a in algorithms {
            let params = Params::new(a, loaded, overrides);
            for r in 0..runs {
                let seed = seed + r;
                let record = match &loaded.problem {
                    Problem::Facade(s) => {
                        let options = RunOptions { seed, params: overrides.clone(), ..RunOptions::default() };
                        let report = pp_facade::run(s, query, a, &options).map_err(|e| facade_error(e, &params))?;
                        facade_record(a, seed, &report)
                    }
                    Problem::Sphere { world, radius, queries } => {
                        let q = queries[query];
                        let space = SphereSpace::new(world, *radius).map_err(|e| params.planner_error(e))?;
                        let (result, time_us) =
                            run_sampling(a, &space, q.start, q.goal, q.goal_tolerance, SPHERE_STEP, &params, seed)?;
                        sampling_record(a, query, seed, &result, time_us)
                    }
                    Problem::Arm { arm, world, queries } => {
                        arm_dispatch!(arm.n_joints(), (a, arm, world, &queries[query], query, &params, seed))?
                    }
                };
                records.push(record);
            }
        }
    }
    Ok(records)
}

fn fmt_opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map_or_else(|| "-".to_owned(), |x| x.to_string())
}

fn fmt_point(p: &[f64]) -> String {
    format!("[{}]", p.iter().map(|c| format!("{c}")).collect::<Vec<_>>().join(", "))
}

/// The aligned tables, one per query.
pub fn render_table(loaded: &Loaded, records: &[Record]) -> String {
    let mut out = String::new();
    let reactive = records.iter().any(|r| r.reactive.is_some());
    let mut header = vec![
        "algorithm",
        "seed",
        "solved",
        "cost",
        "iterations",
        "tree_size",
        "collision_checks",
        "time_us",
        "first_solution_us",
        "points",
    ];
    if reactive {
        header.extend(["outcome", "stuck_at", "min_clearance"]);
    }
    for query in 0..loaded.problem.n_queries() {
        let title = match loaded.spec.queries.get(query) {
            Some(q) => format!("{} — query {query}: {} -> {}", loaded.name(), fmt_point(&q.start), fmt_point(&q.goal)),
            None => format!("{} — query {query}", loaded.name()),
        };
        let _ = writeln!(out, "{title}");
        let mut rows: Vec<Vec<String>> = vec![header.iter().map(|&h| h.to_owned()).collect()];
        for r in records.iter().filter(|r| r.query == query) {
            let mut row = vec![
                r.algorithm.clone(),
                r.seed.to_string(),
                r.solved.to_string(),
                fmt_opt(r.cost.map(|c| format!("{c:.4}"))),
                fmt_opt(r.iterations),
                fmt_opt(r.tree_size),
                fmt_opt(r.collision_checks),
                format!("{:.0}", r.time_us),
                fmt_opt(r.first_solution_us.map(|t| format!("{t:.0}"))),
                r.path.len().to_string(),
            ];
            if reactive {
                match &r.reactive {
                    Some(x) => row.extend([
                        x.outcome.clone(),
                        fmt_opt(x.stuck_at.map(|p| format!("[{:.3}, {:.3}]", p[0], p[1]))),
                        fmt_opt(x.min_clearance.map(|c| format!("{c:.4}"))),
                    ]),
                    None => row.extend(["-".to_owned(), "-".to_owned(), "-".to_owned()]),
                }
            }
            rows.push(row);
        }
        let widths: Vec<usize> =
            (0..header.len()).map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0)).collect();
        for row in &rows {
            let mut line = String::new();
            for (c, cell) in row.iter().enumerate() {
                let w = widths[c];
                if c == 0 {
                    let _ = write!(line, "{cell:<w$}");
                } else {
                    let _ = write!(line, "  {cell:>w$}");
                }
            }
            let _ = writeln!(out, "{}", line.trim_end());
        }
        out.push('\n');
    }
    out
}

/// JSON lines, one record per line.
///
/// # Errors
/// Never in practice (serialisation of plain data).
pub fn render_jsonl(records: &[Record]) -> anyhow::Result<String> {
    let mut s = String::new();
    for r in records {
        s.push_str(&serde_json::to_string(r)?);
        s.push('\n');
    }
    Ok(s)
}

/// Runs `plan`.
///
/// # Errors
/// A [`PlanError`] for bad input (exit status 2 from `main`), or a write failure.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    let overrides = crate::compare::parse_params(&args.params)?;
    let loaded = load(&args.scenario)?;
    let records = plan(&loaded, &args.algorithms, args.seed, args.runs, &overrides)?;
    let text = match args.format {
        Format::Table => render_table(&loaded, &records),
        Format::Jsonl => render_jsonl(&records)?,
    };
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(std::process::ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixture(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/scenarios").join(name)
    }

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| (*s).to_owned()).collect()
    }

    /// An independent model of a 2D scenario's obstacles, read from the TOML text with its
    /// own math (not World2's).
    struct Oracle2 {
        bounds: [f64; 4],
        rects: Vec<[f64; 4]>,
        circles: Vec<[f64; 3]>,
        polygons: Vec<Vec<[f64; 2]>>,
        radius: f64,
    }

    fn numbers(v: &toml::Value) -> Vec<f64> {
        v.as_array()
            .expect("array")
            .iter()
            .map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)).expect("number"))
            .collect()
    }

    fn list<const K: usize>(world: &toml::Table, key: &str) -> Vec<[f64; K]> {
        world.get(key).map_or_else(Vec::new, |v| {
            v.as_array().expect("array").iter().map(|x| numbers(x).try_into().expect("K numbers")).collect()
        })
    }

    impl Oracle2 {
        fn read(path: &Path) -> Oracle2 {
            let t: toml::Table = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
            let world = t["world"].as_table().unwrap();
            let polygons = world.get("polygons").map_or_else(Vec::new, |v| {
                v.as_array()
                    .unwrap()
                    .iter()
                    .map(|poly| {
                        poly.as_array().unwrap().iter().map(|p| numbers(p).try_into().unwrap()).collect::<Vec<_>>()
                    })
                    .collect()
            });
            Oracle2 {
                bounds: numbers(&world["bounds"]).try_into().unwrap(),
                rects: list(world, "rects"),
                circles: list(world, "circles"),
                polygons,
                radius: t["robot"]["radius"].as_float().unwrap(),
            }
        }

        fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len2 = dx * dx + dy * dy;
            let t = if len2 == 0.0 { 0.0 } else { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0) };
            (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
        }

        /// Distance from `p` to the nearest obstacle (0 inside one; circles may go negative).
        fn distance(&self, p: [f64; 2]) -> f64 {
            let mut d = f64::INFINITY;
            for r in &self.rects {
                let dx = (r[0] - p[0]).max(0.0).max(p[0] - r[2]);
                let dy = (r[1] - p[1]).max(0.0).max(p[1] - r[3]);
                d = d.min(dx.hypot(dy));
            }
            for c in &self.circles {
                d = d.min((p[0] - c[0]).hypot(p[1] - c[1]) - c[2]);
            }
            for poly in &self.polygons {
                let n = poly.len();
                let mut inside = false;
                let mut edge = f64::INFINITY;
                for i in 0..n {
                    let (a, b) = (poly[i], poly[(i + 1) % n]);
                    if (a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
                        inside = !inside;
                    }
                    edge = edge.min(Self::point_segment(p, a, b));
                }
                d = d.min(if inside { 0.0 } else { edge });
            }
            d
        }

        /// The first sampled point (every 0.002 along each edge) that is out of bounds or
        /// within the robot radius of an obstacle.
        fn first_collision(&self, path: &[Vec<f64>]) -> Option<[f64; 2]> {
            let b = self.bounds;
            for w in path.windows(2) {
                let (a, c) = ([w[0][0], w[0][1]], [w[1][0], w[1][1]]);
                let n = ((c[0] - a[0]).hypot(c[1] - a[1]) / 0.002).ceil().max(1.0) as usize;
                for k in 0..=n {
                    let t = k as f64 / n as f64;
                    let p = [a[0] + (c[0] - a[0]) * t, a[1] + (c[1] - a[1]) * t];
                    let inside =
                        p[0] >= b[0] - 1e-9 && p[0] <= b[2] + 1e-9 && p[1] >= b[1] - 1e-9 && p[1] <= b[3] + 1e-9;
                    if !inside || self.distance(p) <= self.radius - 1e-9 {
                        return Some(p);
                    }
                }
            }
            None
        }
    }

    #[test]
    fn wall_gap_solved_paths_pass_an_independent_dense_checker() {
        let path = fixture("wall_gap.toml");
        let oracle = Oracle2::read(&path);
        // The oracle can fail: the straight line runs through the wall and a point inside it collides.
        assert!(oracle.first_collision(&[vec![1.0, 1.0], vec![9.0, 9.0]]).is_some());
        assert!(oracle.distance([2.3, 7.0]) == 0.0, "inside the triangle");
        let loaded = load(&path).unwrap();
        let mut overrides = BTreeMap::new();
        overrides.insert("bit-star".to_owned(), toml::toml! { max_batches = 20 });
        let records = plan(&loaded, &names(&ALGORITHMS), 0, 4, &overrides).unwrap();
        assert_eq!(records.len(), ALGORITHMS.len() * 4);
        for r in &records {
            let what = format!("{} seed {}", r.algorithm, r.seed);
            if SAMPLING.contains(&r.algorithm.as_str()) || r.algorithm == "visibility-graph" {
                assert!(r.solved, "{what}: the gap is wide enough");
            }
            if !r.solved {
                assert_eq!(r.cost, None, "{what}");
                continue;
            }
            assert_eq!(r.path.first(), Some(&vec![1.0, 1.0]), "{what}");
            let last = r.path.last().unwrap();
            let to_goal = (last[0] - 9.0).hypot(last[1] - 9.0);
            if let Some(x) = &r.reactive {
                assert_eq!(x.outcome, "reached", "{what}");
                assert!(to_goal <= 0.5 + 1e-9, "{what}: ends {to_goal} from the goal");
            } else {
                assert_eq!(last, &vec![9.0, 9.0], "{what}");
            }
            let length: f64 = r.path.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
            assert!((r.cost.unwrap() - length).abs() < 1e-6, "{what}: cost {:?} vs length {length}", r.cost);
            assert!(length >= 8.0 * 2f64.sqrt() - 1e-9, "{what}: shorter than the straight line");
            assert_eq!(oracle.first_collision(&r.path), None, "{what}: collides");
        }
        // The optimum (visibility graph) is no longer than any sampled path.
        let best = records.iter().find(|r| r.algorithm == "visibility-graph").and_then(|r| r.cost).unwrap();
        assert!(records.iter().filter_map(|r| r.cost).all(|c| c >= best - 1e-6));
    }

    #[test]
    fn random_worlds_paths_pass_the_independent_checker() {
        use rand::{RngExt as _, SeedableRng as _};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2026);
        let dir = std::env::temp_dir().join(format!("pp-plan-random-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut checked = 0;
        for world in 0..40 {
            let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
            let mut text = String::from("[world]\nbounds = [0.0, 0.0, 10.0, 10.0]\nrects = [");
            for _ in 0..4 {
                let (x, y) = (u(0.0, 9.0), u(0.0, 9.0));
                let _ = write!(text, "[{x}, {y}, {}, {}], ", x + u(0.2, 2.5), y + u(0.2, 2.5));
            }
            text.push_str("]\ncircles = [");
            for _ in 0..4 {
                let _ = write!(text, "[{}, {}, {}], ", u(0.0, 10.0), u(0.0, 10.0), u(0.2, 1.2));
            }
            let (px, py) = (u(1.0, 8.0), u(1.0, 8.0));
            let _ = write!(
                text,
                "]\npolygons = [[[{px}, {py}], [{}, {py}], [{}, {}]]]\n[robot]\nradius = {}\n",
                px + 1.5,
                px + 0.5,
                py + 1.2,
                u(0.05, 0.3)
            );
            let _ = write!(
                text,
                "[[query]]\nstart = [{}, {}]\ngoal = [{}, {}]\n",
                u(0.2, 2.0),
                u(0.2, 9.8),
                u(8.0, 9.8),
                u(0.2, 9.8)
            );
            let path = dir.join(format!("world{world}.toml"));
            std::fs::write(&path, &text).unwrap();
            let Ok(loaded) = load(&path) else {
                continue; // start or goal in collision: rejected, as it must be
            };
            let oracle = Oracle2::read(&path);
            let mut overrides = BTreeMap::new();
            overrides.insert("rrt-star".to_owned(), toml::toml! { max_iterations = 1500 });
            let algorithms = names(&["rrt", "rrt-connect", "rrt-star", "visibility-graph"]);
            for r in plan(&loaded, &algorithms, world, 2, &overrides).unwrap() {
                if r.solved {
                    checked += 1;
                    assert_eq!(oracle.first_collision(&r.path), None, "{} on {text}", r.algorithm);
                }
            }
        }
        assert!(checked >= 60, "only {checked} solved paths were checked");
    }

    #[test]
    fn same_seed_same_path_and_other_seeds_differ() {
        let loaded = load(&fixture("wall_gap.toml")).unwrap();
        let algorithms = names(&["rrt", "rrt-connect", "rrt-star", "potential-field-escape"]);
        let a = plan(&loaded, &algorithms, 11, 2, &BTreeMap::new()).unwrap();
        let b = plan(&loaded, &algorithms, 11, 2, &BTreeMap::new()).unwrap();
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert_eq!((&x.algorithm, x.seed, &x.path, x.iterations), (&y.algorithm, y.seed, &y.path, y.iterations));
        }
        let rrt: Vec<&Record> = a.iter().filter(|r| r.algorithm == "rrt").collect();
        assert_eq!((rrt[0].seed, rrt[1].seed), (11, 12));
        assert_ne!(rrt[0].path, rrt[1].path, "seeds 11 and 12 give the same RRT path");
        // Runs of the 3D and arm paths are seeded the same way.
        let arm = load(&fixture("arm5.toml")).unwrap();
        let one = names(&["rrt-connect"]);
        assert_eq!(
            plan(&arm, &one, 3, 1, &BTreeMap::new()).unwrap()[0].path,
            plan(&arm, &one, 3, 1, &BTreeMap::new()).unwrap()[0].path
        );
    }

    #[test]
    fn jsonl_records_parse_and_carry_every_field() {
        let loaded = load(&fixture("wall_gap.toml")).unwrap();
        let mut overrides = BTreeMap::new();
        overrides.insert("bit-star".to_owned(), toml::toml! { max_batches = 5 });
        overrides.insert("rrt-star".to_owned(), toml::toml! { max_iterations = 500 });
        overrides.insert("informed-rrt-star".to_owned(), toml::toml! { max_iterations = 500 });
        let records = plan(&loaded, &names(&ALGORITHMS), 0, 2, &overrides).unwrap();
        let text = render_jsonl(&records).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), records.len());
        let base = [
            "algorithm",
            "query",
            "seed",
            "solved",
            "cost",
            "iterations",
            "tree_size",
            "collision_checks",
            "time_us",
            "first_solution_us",
            "path",
        ];
        let reactive = ["outcome", "stuck_at", "min_clearance"];
        for (line, r) in lines.iter().zip(&records) {
            let v: serde_json::Value = serde_json::from_str(line).unwrap();
            let o = v.as_object().unwrap();
            let is_reactive = r.algorithm.starts_with("potential-field") || r.algorithm == "navigation-function";
            let mut expected: Vec<&str> = base.to_vec();
            if is_reactive {
                expected.extend(reactive);
            }
            let mut keys: Vec<&str> = o.keys().map(String::as_str).collect();
            keys.sort_unstable();
            expected.sort_unstable();
            assert_eq!(keys, expected, "{line}");
            assert_eq!(o["algorithm"], r.algorithm.as_str());
            assert_eq!(o["query"], 0);
            assert_eq!(o["seed"].as_u64(), Some(r.seed));
            let solved = o["solved"].as_bool().unwrap();
            assert_eq!(o["cost"].is_number(), solved, "{line}");
            assert!(o["time_us"].as_f64().unwrap() >= 0.0);
            assert!(o["iterations"].is_u64());
            let path = o["path"].as_array().unwrap();
            assert!(path.iter().all(|p| p.as_array().is_some_and(|q| q.len() == 2 && q.iter().all(|c| c.is_f64()))));
            if solved {
                assert!(!path.is_empty());
            }
            if SAMPLING.contains(&r.algorithm.as_str()) {
                assert!(o["tree_size"].is_u64() && o["collision_checks"].is_u64(), "{line}");
                assert_eq!(o["first_solution_us"].is_number(), solved, "{line}");
            }
            if is_reactive {
                let outcome = o["outcome"].as_str().unwrap();
                assert!(["reached", "stuck", "step-limit"].contains(&outcome), "{outcome}");
                assert_eq!(outcome == "reached", solved);
                let stuck = &o["stuck_at"];
                assert_eq!(stuck.is_array(), outcome == "stuck", "{line}");
                if let Some(p) = stuck.as_array() {
                    assert!(p.len() == 2 && p.iter().all(serde_json::Value::is_f64));
                }
                assert!(o["min_clearance"].as_f64().is_some_and(|c| c >= 0.0), "{line}");
            }
        }
        // The table prints one section per query with a line per record.
        let table = render_table(&loaded, &records);
        assert_eq!(table.lines().filter(|l| l.starts_with("rrt-connect ")).count(), 2, "{table}");
        assert!(table.contains("outcome") && table.contains("min_clearance"));
    }

    fn box_distance(p: [f64; 3], b: &[f64]) -> f64 {
        let d: Vec<f64> = (0..3).map(|k| (b[k] - p[k]).max(0.0).max(p[k] - b[k + 3])).collect();
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
    }

    #[test]
    fn wall3d_is_solved_by_rrt_connect_and_paths_clear_the_wall() {
        let path = fixture("wall3d.toml");
        let t: toml::Table = toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let world = t["world"].as_table().unwrap();
        let boxes: Vec<[f64; 6]> = list(world, "boxes");
        let spheres: Vec<[f64; 4]> = list(world, "spheres");
        let radius = t["robot"]["radius"].as_float().unwrap();
        let clear = |p: [f64; 3]| {
            p.iter().all(|c| (-1e-9..=10.0 + 1e-9).contains(c))
                && boxes.iter().all(|b| box_distance(p, b) > radius - 1e-9)
                && spheres.iter().all(|s| {
                    ((p[0] - s[0]).powi(2) + (p[1] - s[1]).powi(2) + (p[2] - s[2]).powi(2)).sqrt() - s[3]
                        > radius - 1e-9
                })
        };
        assert!(!clear([5.0, 3.0, 3.0]), "the oracle sees the wall");
        let loaded = load(&path).unwrap();
        let records = plan(&loaded, &names(&["rrt-connect"]), 0, 10, &BTreeMap::new()).unwrap();
        assert_eq!(records.len(), 10);
        for r in &records {
            assert!(r.solved, "seed {}", r.seed);
            assert_eq!(r.path.first(), Some(&vec![1.0, 3.0, 3.0]));
            assert_eq!(r.path.last(), Some(&vec![9.0, 3.0, 3.0]));
            let mut through_hole = false;
            for w in r.path.windows(2) {
                let (a, b) = (&w[0], &w[1]);
                let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
                assert!(len <= 0.5 + 1e-9, "step 0.5 from the file's [params.rrt-connect]");
                let n = (len / 0.002).ceil().max(1.0) as usize;
                for k in 0..=n {
                    let s = k as f64 / n as f64;
                    let p = [a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s, a[2] + (b[2] - a[2]) * s];
                    assert!(clear(p), "seed {}: {p:?} collides", r.seed);
                    if (4.5..=5.5).contains(&p[0]) {
                        through_hole |= (6.0..=8.0).contains(&p[1]) && (6.0..=8.0).contains(&p[2]);
                    }
                }
            }
            assert!(through_hole, "seed {}: the path must pass the hole", r.seed);
        }
    }

    /// Distance between segments p1-p2 and q1-q2 in the plane (0 when they cross).
    fn segment_distance(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> f64 {
        let cross =
            |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
        let (d1, d2, d3, d4) = (cross(q1, q2, p1), cross(q1, q2, p2), cross(p1, p2, q1), cross(p1, p2, q2));
        if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
            return 0.0;
        }
        let ps = Oracle2::point_segment;
        ps(p1, q1, q2).min(ps(p2, q1, q2)).min(ps(q1, p1, p2)).min(ps(q2, p1, p2))
    }

    /// Distance between a segment and an axis-aligned rectangle (0 when they touch).
    fn segment_rect_distance(a: [f64; 2], b: [f64; 2], r: [f64; 4]) -> f64 {
        let inside = |p: [f64; 2]| p[0] >= r[0] && p[0] <= r[2] && p[1] >= r[1] && p[1] <= r[3];
        if inside(a) || inside(b) {
            return 0.0;
        }
        let c = [[r[0], r[1]], [r[2], r[1]], [r[2], r[3]], [r[0], r[3]]];
        (0..4).map(|i| segment_distance(a, b, c[i], c[(i + 1) % 4])).fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn arm5_is_solved_by_rrt_connect_and_poses_are_free() {
        let path = fixture("arm5.toml");
        let t: toml::Table = toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let rects: Vec<[f64; 4]> = list(t["world"].as_table().unwrap(), "rects");
        let links = numbers(&t["robot"]["links"]);
        let link_radius = t["robot"]["link_radius"].as_float().unwrap();
        // Own forward kinematics: joint i is relative to link i - 1.
        let pose_free = |q: &[f64]| {
            let (mut p, mut theta) = ([0.0f64, 0.0f64], 0.0f64);
            for (l, a) in links.iter().zip(q) {
                theta += a;
                let next = [p[0] + l * theta.cos(), p[1] + l * theta.sin()];
                if rects.iter().any(|r| segment_rect_distance(p, next, *r) <= link_radius) {
                    return false;
                }
                p = next;
            }
            q.iter().all(|a| a.abs() <= std::f64::consts::PI)
        };
        let (start, goal) = ([0.0, 0.3, 0.3, 0.3, 0.3], [3.0, -0.3, -0.3, -0.3, -0.3]);
        assert!(pose_free(&start) && pose_free(&goal));
        assert!(!pose_free(&[std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0]), "straight up hits the post");
        let loaded = load(&path).unwrap();
        let records = plan(&loaded, &names(&["rrt-connect"]), 0, 5, &BTreeMap::new()).unwrap();
        for r in &records {
            assert!(r.solved, "seed {}", r.seed);
            assert_eq!((r.path[0].as_slice(), r.path.last().unwrap().as_slice()), (&start[..], &goal[..]));
            for w in r.path.windows(2) {
                let delta = w[0].iter().zip(&w[1]).map(|(a, b)| (b - a).abs()).fold(0.0, f64::max);
                let len = w[0].iter().zip(&w[1]).map(|(a, b)| (b - a).powi(2)).sum::<f64>().sqrt();
                assert!(len <= ARM_STEP + 1e-9, "seed {}: an edge longer than the step", r.seed);
                // The poses the stated resolution checks: no joint moves more than π/100 between them.
                let n = (delta / ARM_RESOLUTION).ceil().max(1.0) as usize;
                for k in 0..=n {
                    let s = k as f64 / n as f64;
                    let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + (b - a) * s).collect();
                    assert!(pose_free(&q), "seed {}: pose {q:?} collides", r.seed);
                }
            }
        }
    }

    /// Writes `text` to a fresh file and returns the error `load` + `plan` give for it.
    fn error_for(name: &str, text: &str, algorithm: &str) -> (PathBuf, String) {
        let dir = std::env::temp_dir().join(format!("pp-plan-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let result = load(&path).and_then(|l| plan(&l, &[algorithm.to_owned()], 0, 1, &BTreeMap::new()));
        let e = result.expect_err(name).to_string();
        (path, e)
    }

    #[test]
    fn malformed_scenarios_name_file_and_line() {
        let world3 = "[world]\nbounds = [0, 0, 0, 10, 10, 10]\nspheres = [[5, 5, 5, 1]]\n[robot]\nradius = 0.2\n";
        let arm = "[world]\nbounds = [-3, -3, 3, 3]\n[robot]\nlinks = [1.0, 1.0]\nlink_radius = 0.05\n";
        let cases: Vec<(&str, String, &str, usize, &str)> = vec![
            ("syntax.toml", "[world]\nbounds = [0, 0, 10, 10]\nrects = [[1, 2, 3]\n".into(), "rrt", 3, ""),
            (
                "unknown_key.toml",
                format!("{world3}[[query]]\nstart = [1, 1, 1]\ngoal = [9, 9, 9]\nspeed = 3\n"),
                "rrt",
                9,
                "speed",
            ),
            (
                "goal_out.toml",
                format!("{world3}[[query]]\nstart = [1, 1, 1]\n\ngoal = [9, 9, 19]\n"),
                "rrt",
                9,
                "outside the bounds",
            ),
            (
                "start_in_sphere.toml",
                format!("{world3}[[query]]\nstart = [5, 5, 5.5]\ngoal = [9, 9, 9]\n"),
                "rrt",
                7,
                "within the robot radius",
            ),
            (
                "nan_radius.toml",
                format!("{}[[query]]\nstart = [1, 1, 1]\ngoal = [9, 9, 9]\n", world3.replace("0.2", "nan")),
                "rrt",
                5,
                "radius",
            ),
            ("rects_3d.toml", world3.replace("[robot]", "rects = [[1, 1, 2, 2]]\n[robot]"), "rrt", 4, "2D obstacles"),
            (
                "joints.toml",
                format!("{arm}[[query]]\nstart = [0.0, 0.1, 0.2]\ngoal = [1.0, 0.0]\n"),
                "rrt-connect",
                7,
                "2 joint angles",
            ),
            (
                "param_key.toml",
                format!(
                    "{arm}[[query]]\nstart = [0.0, 0.1]\ngoal = [1.0, 0.0]\n[params.rrt-connect]\nstep = 0.1\ngoal_bias = 0.2\n"
                ),
                "rrt-connect",
                11,
                "unknown parameter",
            ),
            (
                "param_value.toml",
                format!(
                    "{arm}[[query]]\nstart = [0.0, 0.1]\ngoal = [1.0, 0.0]\n[params.rrt-connect]\nstep = \"big\"\n"
                ),
                "rrt-connect",
                10,
                "expected a finite number",
            ),
            (
                "zero_step.toml",
                format!("{arm}[[query]]\nstart = [0.0, 0.1]\ngoal = [1.0, 0.0]\n[params.rrt-connect]\nstep = 0\n"),
                "rrt-connect",
                9,
                "step",
            ),
            (
                "table_name.toml",
                format!("{arm}[[query]]\nstart = [0.0, 0.1]\ngoal = [1.0, 0.0]\n[params.rrt-conect]\nstep = 0.1\n"),
                "rrt-connect",
                9,
                "no planner is called",
            ),
            (
                "param_2d.toml",
                "[world]\nbounds = [0, 0, 10, 10]\n[[query]]\nstart = [1, 1]\ngoal = [9, 9]\n[params.rrt]\nstep = 0.5\nfoo = 1\n"
                    .into(),
                "rrt",
                8,
                "unknown parameter",
            ),
            (
                "goal_in_wall.toml",
                "[world]\nbounds = [0, 0, 10, 10]\nrects = [[4, 0, 6, 10]]\n[[query]]\nstart = [1, 1]\ngoal = [5, 5]\n"
                    .into(),
                "rrt",
                4,
                "goal",
            ),
        ];
        for (name, text, algorithm, line, needle) in cases {
            let (path, e) = error_for(name, &text, algorithm);
            let prefix = format!("{}:{line}:", path.display());
            assert!(e.starts_with(&prefix), "{name}: `{e}` does not start with `{prefix}`");
            assert!(e.contains(needle), "{name}: `{e}` does not mention `{needle}`");
        }
        // Planners that do not apply, unknown names and bad run counts are errors too.
        let wall3d = load(&fixture("wall3d.toml")).unwrap();
        assert!(matches!(
            plan(&wall3d, &names(&["visibility-graph"]), 0, 1, &BTreeMap::new()),
            Err(PlanError::NotApplicable { .. })
        ));
        assert!(matches!(
            plan(&wall3d, &names(&["a-star"]), 0, 1, &BTreeMap::new()),
            Err(PlanError::UnknownAlgorithm { .. })
        ));
        assert!(matches!(plan(&wall3d, &names(&["rrt"]), 0, 0, &BTreeMap::new()), Err(PlanError::Argument { .. })));
        assert!(matches!(
            plan(&wall3d, &names(&["rrt"]), u64::MAX, 2, &BTreeMap::new()),
            Err(PlanError::Argument { .. })
        ));
        let mut bad = BTreeMap::new();
        bad.insert("rrt-star".to_owned(), toml::toml! { max_time_ms = nan });
        let wall_gap = load(&fixture("wall_gap.toml")).unwrap();
        let e = plan(&wall_gap, &names(&["rrt-star"]), 0, 1, &bad).unwrap_err().to_string();
        assert!(e.starts_with("--param rrt-star.max_time_ms"), "{e}");
    }

    #[test]
    fn command_line_parses() {
        #[derive(clap::Parser)]
        struct Cli {
            #[command(flatten)]
            args: Args,
        }
        let cli = <Cli as clap::Parser>::try_parse_from([
            "plan",
            "s.toml",
            "--algorithm",
            "rrt",
            "--algorithm",
            "bit-star",
            "--seed",
            "4",
            "--runs",
            "3",
            "--format",
            "jsonl",
            "--param",
            "rrt.step=0.5",
        ])
        .unwrap();
        assert_eq!(cli.args.algorithms, ["rrt", "bit-star"]);
        assert_eq!((cli.args.seed, cli.args.runs, cli.args.format), (4, 3, Format::Jsonl));
        assert!(<Cli as clap::Parser>::try_parse_from(["plan", "s.toml"]).is_err(), "--algorithm is required");
    }
}
