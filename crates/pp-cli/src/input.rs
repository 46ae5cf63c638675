//! What `pp plan` and `pp compare` plan on: a scenario file, or a bare map file with a start
//! and goal from the command line, and the flags that refine either.
//!
//! A bare map's kind comes from its extension: `.map` Moving AI, `.3dmap` Moving AI voxels
//! (`X,Y,Z` queries), `.yaml`/`.yml` ROS map_server, `.pgm`/`.png` an occupancy image,
//! anything else pp's ASCII format; `.toml` is a scenario file (see `docs/scenarios.md`),
//! whose queries `--from`/`--to` replace and whose keys the other flags override.
//!
//! ```
//! use pp_cli::input::{Input, load};
//! let map = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/maze.txt");
//! let input = Input { from: Some("0,0".into()), to: Some("19,10".into()), ..Input::new(map) };
//! let scenario = load(&input).unwrap();
//! assert_eq!((scenario.space.kind(), scenario.space.n_queries()), ("grid", 1));
//! let no_goal = Input { from: Some("0,0".into()), ..Input::new(map) };
//! assert!(load(&no_goal).unwrap_err().to_string().contains("--to"));
//! ```

use std::path::{Path, PathBuf};

use anyhow::{Context as _, bail};
use pp_facade::{Frame, MapSpec, QuerySpec, RobotSpec, Scenario, ScenarioFile};

/// The map or scenario and the flags that shape the problem.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct Input {
    /// A map (`.map`, `.3dmap`, ROS `.yaml`, `.pgm`/`.png` image, ASCII) or a scenario (`.toml`).
    #[arg(value_name = "MAP|SCENARIO")]
    pub file: PathBuf,
    /// Start, `X,Y` (voxel maps `X,Y,Z`): cells, or metres in the world frame. Needed for a
    /// map; replaces a scenario's queries.
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub from: Option<String>,
    /// Goal, as the start.
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub to: Option<String>,
    /// Robot radius, in the frame's unit (cells or metres); the map is inflated by it.
    /// Default: 0, or the scenario's.
    #[arg(long, value_name = "R", allow_negative_numbers = true)]
    pub radius: Option<f64>,
    /// What `--from`, `--to` and `--radius` are in. Default: `world` for ROS maps, `cells`
    /// otherwise (a scenario: its own `frame`).
    #[arg(long, value_enum)]
    pub frame: Option<FrameArg>,
    /// Treat unknown cells (between a ROS map's thresholds) as obstacles.
    #[arg(long)]
    pub unknown_is_blocked: bool,
    /// How the robot moves. Default: `eight` on 2D maps, `twenty-six` on voxel maps.
    #[arg(long, value_enum)]
    pub movement: Option<MovementArg>,
    /// Metres per cell, for maps without one (Moving AI, ASCII, images).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub resolution: Option<f64>,
    /// World position of the map's lower-left corner, `X,Y` or `X,Y,YAW` (metres, radians),
    /// with `--resolution`.
    #[arg(long, value_name = "X,Y[,YAW]", allow_hyphen_values = true)]
    pub origin: Option<String>,
    /// Distance beyond the robot's radius over which cell costs rise near obstacles (Nav2's
    /// inflation layer), in the frame's unit.
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub inflation_radius: Option<f64>,
    /// Exponential decay of that cost per unit of distance (Nav2's `cost_scaling_factor`).
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub cost_scaling_factor: Option<f64>,
}

impl Input {
    /// An input of a file with no flags.
    ///
    /// ```
    /// let i = pp_cli::input::Input::new("a.map");
    /// assert!(i.from.is_none() && !i.unknown_is_blocked);
    /// ```
    #[must_use]
    pub fn new(file: impl Into<PathBuf>) -> Input {
        Input { file: file.into(), ..Input::default() }
    }
}

/// `--frame`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FrameArg {
    /// Integer cells `X,Y` (column, row from the top of the file).
    Cells,
    /// Metres in the map's world frame (needs a resolution: ROS maps, or `--resolution`).
    World,
}

impl From<FrameArg> for Frame {
    fn from(f: FrameArg) -> Frame {
        match f {
            FrameArg::Cells => Frame::Cells,
            FrameArg::World => Frame::World,
        }
    }
}

/// `--movement`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MovementArg {
    /// 2D: the four side neighbours.
    Four,
    /// 2D: eight neighbours, no diagonal past a blocked corner.
    Eight,
    /// 2D: eight neighbours, diagonals may cut blocked corners.
    EightCutting,
    /// Voxels: the six face neighbours.
    Six,
    /// Voxels: faces and edges.
    Eighteen,
    /// Voxels: faces, edges and corners.
    TwentySix,
}

impl MovementArg {
    /// The scenario file's name of the movement.
    ///
    /// ```
    /// assert_eq!(pp_cli::input::MovementArg::EightCutting.name(), "eight-cutting");
    /// ```
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            MovementArg::Four => "four",
            MovementArg::Eight => "eight",
            MovementArg::EightCutting => "eight-cutting",
            MovementArg::Six => "six",
            MovementArg::Eighteen => "eighteen",
            MovementArg::TwentySix => "twenty-six",
        }
    }
}

/// Parses `X,Y` (or more coordinates) into numbers.
///
/// # Errors
/// When a coordinate is not a finite number.
///
/// ```
/// assert_eq!(pp_cli::input::coordinates("--from", "-1.5, 2").unwrap(), vec![-1.5, 2.0]);
/// assert!(pp_cli::input::coordinates("--from", "1;2").unwrap_err().to_string().contains("--from"));
/// ```
pub fn coordinates(flag: &str, text: &str) -> anyhow::Result<Vec<f64>> {
    text.split(',')
        .map(|c| c.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<Vec<f64>>>()
        .with_context(|| format!("{flag} {text:?}: expected finite numbers separated by commas, X,Y or X,Y,Z"))
}

/// The map spec of a bare map file, by extension.
fn map_spec(path: &Path) -> MapSpec {
    let file = Some(path.to_owned());
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("map") => MapSpec { movingai: file, ..MapSpec::default() },
        Some("3dmap") => MapSpec { voxel: file, ..MapSpec::default() },
        Some("yaml" | "yml") => MapSpec { ros: file, frame: Some(Frame::World), ..MapSpec::default() },
        Some("pgm" | "png") => MapSpec { image: file, ..MapSpec::default() },
        _ => MapSpec { ascii: file, ..MapSpec::default() },
    }
}

/// The scenario `[map] KIND = "NAME"` of a bare map file (NAME its file name: the facade reads
/// it from the file's folder), `None` when the name is not UTF-8 text.
fn map_table(path: &Path) -> Option<toml::Table> {
    let spec = map_spec(path);
    let name = path.file_name()?.to_str()?.to_owned();
    let kind = [
        ("movingai", spec.movingai.is_some()),
        ("voxel", spec.voxel.is_some()),
        ("ros", spec.ros.is_some()),
        ("image", spec.image.is_some()),
        ("ascii", spec.ascii.is_some()),
    ]
    .into_iter()
    .find_map(|(k, present)| present.then_some(k))?;
    let mut map = toml::Table::new();
    map.insert(kind.into(), toml::Value::String(name));
    if spec.frame == Some(Frame::World) {
        map.insert("frame".into(), toml::Value::String("world".into()));
    }
    let mut table = toml::Table::new();
    table.insert("map".into(), toml::Value::Table(map));
    Some(table)
}

fn is_scenario(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"))
}

/// The query of `--from`/`--to`: none, or both.
fn query(input: &Input) -> anyhow::Result<Option<QuerySpec>> {
    match (&input.from, &input.to) {
        (None, None) => Ok(None),
        (Some(f), Some(t)) => Ok(Some(QuerySpec {
            start: coordinates("--from", f)?,
            goal: coordinates("--to", t)?,
            goal_tolerance: None,
        })),
        (Some(_), None) => bail!("--from needs --to"),
        (None, Some(_)) => bail!("--to needs --from"),
    }
}

/// Applies the map flags to a map spec.
fn refine(map: &mut MapSpec, input: &Input) -> anyhow::Result<()> {
    if let Some(f) = input.frame {
        map.frame = Some(f.into());
    }
    if input.unknown_is_blocked {
        map.unknown_is_blocked = Some(true);
    }
    if let Some(m) = input.movement {
        map.movement = Some(m.name().to_owned());
    }
    if input.resolution.is_some() {
        map.resolution = input.resolution;
    }
    if let Some(o) = &input.origin {
        map.origin = Some(coordinates("--origin", o)?);
    }
    if input.inflation_radius.is_some() {
        map.inflation_radius = input.inflation_radius;
    }
    if input.cost_scaling_factor.is_some() {
        map.cost_scaling_factor = input.cost_scaling_factor;
    }
    Ok(())
}

/// Whether any flag beyond the file is given.
fn has_overrides(input: &Input) -> bool {
    let Input {
        file: _,
        from,
        to,
        radius,
        frame,
        unknown_is_blocked,
        movement,
        resolution,
        origin,
        inflation_radius,
        cost_scaling_factor,
    } = input;
    from.is_some()
        || to.is_some()
        || radius.is_some()
        || frame.is_some()
        || *unknown_is_blocked
        || movement.is_some()
        || resolution.is_some()
        || origin.is_some()
        || inflation_radius.is_some()
        || cost_scaling_factor.is_some()
}

/// A number as a user would write it: `1e-300`, not three hundred zeros.
fn number(v: f64) -> String {
    let plain = v.to_string();
    if plain.len() <= 12 { plain } else { format!("{v:e}") }
}

/// The keys of a scenario that command-line flags wrote, each with the flag and its value
/// (`--radius 0.5`), so that an error at such a key names the flag, not a line of the
/// rewritten TOML the user never saw.
#[derive(Debug, Default)]
struct Written {
    keys: Vec<(Vec<String>, String)>,
}

impl Written {
    fn add(&mut self, path: &[&str], flag: String) {
        self.keys.push((path.iter().map(|k| (*k).to_owned()).collect(), flag));
    }

    /// The flag that wrote `path` or the table or array holding it (the deepest such key).
    fn flag_of(&self, path: &[String]) -> Option<&str> {
        self.keys
            .iter()
            .filter(|(k, _)| path.starts_with(k))
            .max_by_key(|(k, _)| k.len())
            .map(|(_, flag)| flag.as_str())
    }
}

/// Every key and array element of a TOML text with its 1-based line: a key at the line of
/// its name, an element at that of its first token (as the facade's locator reports them).
fn key_lines(text: &str) -> Vec<(usize, Vec<String>)> {
    use toml::de::{DeTable, DeValue};
    fn walk(v: &DeValue<'_>, text: &str, path: &mut Vec<String>, out: &mut Vec<(usize, Vec<String>)>) {
        match v {
            DeValue::Table(t) => table(t, text, path, out),
            DeValue::Array(a) => {
                for (i, e) in a.iter().enumerate() {
                    path.push(i.to_string());
                    out.push((line_of(text, e.span().start), path.clone()));
                    walk(e.get_ref(), text, path, out);
                    path.pop();
                }
            }
            _ => {}
        }
    }
    fn table(t: &DeTable<'_>, text: &str, path: &mut Vec<String>, out: &mut Vec<(usize, Vec<String>)>) {
        for (k, v) in t.iter() {
            path.push(k.get_ref().to_string());
            out.push((line_of(text, k.span().start), path.clone()));
            walk(v.get_ref(), text, path, out);
            path.pop();
        }
    }
    let mut out = Vec::new();
    if let Ok(root) = DeTable::parse(text) {
        table(root.get_ref(), text, &mut Vec::new(), &mut out);
    }
    out
}

/// 1-based line of byte `offset` of `text`.
fn line_of(text: &str, offset: usize) -> usize {
    1 + text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count()
}

/// The line of `path` in `text`: of its deepest step that exists there, 0 when none does.
fn line_in(text: &str, path: &[String]) -> usize {
    let lines = key_lines(text);
    (1..=path.len())
        .rev()
        .find_map(|n| lines.iter().find(|(_, p)| p.as_slice() == &path[..n]).map(|(l, _)| *l))
        .unwrap_or(0)
}

/// A scenario file with the command line's flags written into its TOML: `--from`/`--to`
/// replace the queries, `--radius` the robot's radius, the map flags the `[map]` keys. An
/// error at a key a flag wrote names the flag and its value; any other error the line of the
/// original file.
///
/// A bare map goes the same way, as the scenario `[map] KIND = "FILE"` (`text` `None`): then
/// an error at a key no flag wrote names the map file without a line.
fn scenario_with_flags(mut table: toml::Table, text: Option<String>, input: &Input) -> anyhow::Result<Scenario> {
    let path = &input.file;
    let mut written = Written::default();
    if let Some(q) = query(input)? {
        let mut one = toml::Table::new();
        one.insert("start".into(), toml::Value::try_from(q.start)?);
        one.insert("goal".into(), toml::Value::try_from(q.goal)?);
        table.insert("query".into(), toml::Value::Array(vec![toml::Value::Table(one)]));
        let (from, to) = (input.from.as_deref().unwrap_or_default(), input.to.as_deref().unwrap_or_default());
        written.add(&["query"], format!("--from {from} --to {to}"));
        written.add(&["query", "0", "start"], format!("--from {from}"));
        written.add(&["query", "0", "goal"], format!("--to {to}"));
    }
    if let Some(r) = input.radius {
        let flag = format!("--radius {}", number(r));
        if !table.contains_key("robot") {
            written.add(&["robot"], flag.clone());
        }
        let robot = table.entry("robot").or_insert_with(|| toml::Value::Table(toml::Table::new()));
        robot.as_table_mut().context("`robot` must be a table")?.insert("radius".into(), toml::Value::Float(r));
        written.add(&["robot", "radius"], flag);
    }
    let mut flags = MapSpec::default();
    refine(&mut flags, input)?;
    let map_flags: [(&str, &str, Option<toml::Value>, String); 7] = [
        (
            "frame",
            "--frame",
            flags.frame.map(|f| toml::Value::String(if f == Frame::World { "world" } else { "cells" }.into())),
            flags.frame.map_or_else(String::new, |f| if f == Frame::World { "world" } else { "cells" }.into()),
        ),
        (
            "unknown_is_blocked",
            "--unknown-is-blocked",
            flags.unknown_is_blocked.map(toml::Value::Boolean),
            String::new(),
        ),
        ("movement", "--movement", flags.movement.clone().map(toml::Value::String), flags.movement.unwrap_or_default()),
        (
            "resolution",
            "--resolution",
            flags.resolution.map(toml::Value::Float),
            flags.resolution.map(number).unwrap_or_default(),
        ),
        (
            "origin",
            "--origin",
            flags.origin.map(|o| toml::Value::Array(o.into_iter().map(toml::Value::Float).collect())),
            input.origin.clone().unwrap_or_default(),
        ),
        (
            "inflation_radius",
            "--inflation-radius",
            flags.inflation_radius.map(toml::Value::Float),
            flags.inflation_radius.map(number).unwrap_or_default(),
        ),
        (
            "cost_scaling_factor",
            "--cost-scaling-factor",
            flags.cost_scaling_factor.map(toml::Value::Float),
            flags.cost_scaling_factor.map(number).unwrap_or_default(),
        ),
    ];
    for (key, flag, value, shown) in map_flags {
        let Some(value) = value else { continue };
        let flag = if shown.is_empty() { flag.to_owned() } else { format!("{flag} {shown}") };
        // A [world] scenario has no map for the flag to refine: say so, rather than
        // writing a [map] beside its [world].
        let Some(map) = table.get_mut("map") else {
            bail!("{}: {flag}: the scenario has no [map] (map flags refine grid maps)", path.display());
        };
        map.as_table_mut().context("`map` must be a table")?.insert(key.into(), value);
        written.add(&["map", key], flag);
    }
    let rewritten = toml::to_string(&table)?;
    match Scenario::parse(&rewritten, path) {
        Ok(mut scenario) => {
            // Errors found later (planner parameters) locate their keys in the file as written.
            scenario.text = text.unwrap_or_default();
            Ok(scenario)
        }
        Err(pp_facade::FacadeError::Scenario { file, line, message }) if 0 < line => {
            let at = key_lines(&rewritten)
                .into_iter()
                .filter(|(l, _)| *l == line)
                .min_by_key(|(_, p)| p.len())
                .map(|(_, p)| p);
            match (at.as_deref().and_then(|p| written.flag_of(p)), text) {
                (Some(flag), _) => bail!("{}: {flag}: {message}", file.display()),
                (None, Some(text)) => {
                    let line = at.map_or(0, |p| line_in(&text, &p));
                    Err(pp_facade::FacadeError::Scenario { file, line, message }.into())
                }
                (None, None) => bail!("{}: {message}", file.display()),
            }
        }
        Err(e) => Err(e.into()),
    }
}

/// Loads the scenario the input describes.
///
/// # Errors
/// A bare map without `--from` and `--to`, coordinates that are not numbers, and every
/// error of the facade's loaders (a malformed map or scenario naming its file and line, a
/// start or goal off the map or blocked). When flags rewrite a scenario file, an error at a
/// key a flag wrote names the flag and its value, any other the line of the file as written.
///
/// ```
/// use pp_cli::input::{Input, load};
/// let map = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/maze.txt");
/// let off = Input { from: Some("0,0".into()), to: Some("99,0".into()), ..Input::new(map) };
/// assert!(load(&off).unwrap_err().to_string().contains("outside the grid"));
/// ```
pub fn load(input: &Input) -> anyhow::Result<Scenario> {
    let path = &input.file;
    if is_scenario(path) {
        if !has_overrides(input) {
            return Ok(Scenario::load(path)?);
        }
        let text = Scenario::read_text(path)?;
        // Parse errors are the facade's, with their line.
        return match toml::from_str(&text) {
            Ok(table) => scenario_with_flags(table, Some(text), input),
            Err(_) => Ok(Scenario::parse(&text, path)?),
        };
    }
    let Some(q) = query(input)? else {
        bail!("{}: a map needs a start and a goal: --from X,Y --to X,Y", path.display());
    };
    if let Some(table) = map_table(path) {
        return scenario_with_flags(table, None, input);
    }
    let mut map = map_spec(path);
    refine(&mut map, input)?;
    let robot = RobotSpec { radius: input.radius.unwrap_or(0.0), ..RobotSpec::default() };
    let spec = ScenarioFile { map: Some(map), robot, queries: vec![q], ..ScenarioFile::default() };
    Ok(Scenario::from_spec(spec, path)?)
}

/// The planner `pp plan` runs when none is named: A* where it applies (2D and voxel
/// grids), else RRT-Connect (continuous worlds, arms), else the first that applies.
///
/// ```
/// let s = pp_facade::Scenario::parse("[map]\nascii_inline = \"..\"\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n", "a.toml".as_ref()).unwrap();
/// assert_eq!(pp_cli::input::default_algorithm(&s), "astar");
/// ```
#[must_use]
pub fn default_algorithm(scenario: &Scenario) -> String {
    let all = pp_facade::planners();
    ["astar", "rrt-connect"]
        .into_iter()
        .find(|n| all.iter().any(|p| p.name == *n && p.applies(&scenario.space)))
        .map(str::to_owned)
        .or_else(|| all.iter().find(|p| p.applies(&scenario.space)).map(|p| p.name.to_owned()))
        .unwrap_or_else(|| "astar".to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixture(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenarios").join(name)
    }

    #[test]
    fn map_kinds_by_extension_and_ros_maps_default_to_the_world_frame() {
        assert!(map_spec(Path::new("a.map")).movingai.is_some());
        assert!(map_spec(Path::new("a.3dmap")).voxel.is_some());
        assert!(map_spec(Path::new("a.PNG")).image.is_some());
        assert!(map_spec(Path::new("a.pgm")).image.is_some());
        assert!(map_spec(Path::new("a.txt")).ascii.is_some());
        let ros = map_spec(Path::new("a.yaml"));
        assert_eq!((ros.ros.is_some(), ros.frame), (true, Some(Frame::World)));
        assert_eq!(map_spec(Path::new("a.map")).frame, None);
        let mut m = ros;
        refine(
            &mut m,
            &Input { frame: Some(FrameArg::Cells), origin: Some("1,-2,0.5".into()), ..Input::new("a.yaml") },
        )
        .unwrap();
        assert_eq!((m.frame, m.origin), (Some(Frame::Cells), Some(vec![1.0, -2.0, 0.5])));
    }

    #[test]
    fn flags_replace_a_scenario_files_queries_and_keys() {
        let file = fixture("voxel.toml");
        let plain = load(&Input::new(&file)).unwrap();
        assert_eq!(plain.space.n_queries(), 2);
        let one = load(&Input { from: Some("0,0,0".into()), to: Some("1,1,1".into()), ..Input::new(&file) }).unwrap();
        let pp_facade::Space::Voxel(v) = &one.space else { panic!("a voxel scenario") };
        assert_eq!(v.queries.len(), 1);
        assert_eq!((v.queries[0].0.x, v.queries[0].1.z), (0, 1));
        let four = load(&Input { movement: Some(MovementArg::Four), ..Input::new(&file) }).unwrap_err().to_string();
        assert!(four.contains("\"four\"") && four.contains("voxel"), "{four}");
        // A world scenario takes --from/--to too.
        let wall =
            load(&Input { from: Some("1,1".into()), to: Some("9,1".into()), ..Input::new(fixture("wall_gap.toml")) });
        assert_eq!(wall.unwrap().space.n_queries(), 1);
    }
}
