//! OMPL's benchmark log (`--format ompl-log`): the text format `ompl::tools::Benchmark` writes
//! (`saveResultsToStream` in OMPL 1.5.2's `Benchmark.cpp`) and that `ompl_benchmark_statistics`
//! (Debian's `ompl-demos`) loads into its SQLite database for Planner Arena.
//!
//! [`write`] turns pp's runs ([`Experiment`], [`PlannerLog`], [`RunLog`]) into that text; [`parse`]
//! reads it back, from pp or from OMPL itself, into a [`ParsedLog`] with every value typed by its
//! property's declared type. The layout, line by line:
//!
//! ```text
//! LIBRARY version VERSION                 optional ("OMPL version 1.5.2", "pp version 0.1.0")
//! Experiment NAME
//! N experiment properties                 optional, then N lines "name TYPE = value"
//! Running on HOST
//! Starting at DATE
//! <<<|  … setup text …  |>>>              required block
//! <<<|  … CPU information …  |>>>         optional block
//! SEED is the random seed
//! T seconds per run
//! M MB per run
//! N runs per planner                      optional
//! T seconds spent to collect the data
//! N enum type                             optional, then N lines "name|value 0|value 1|…"
//! N planners
//! per planner:
//!   NAME                                  "geometric_RRT"
//!   N common properties                   then N lines "name = value"
//!   N properties for each run             then N lines "name words TYPE" (REAL, INTEGER, BOOLEAN, ENUM, …)
//!   N runs                                then N lines "v1; v2; …; vN; " (empty for a missing value)
//!   N progress properties for each run    optional, then N names, "M runs" and M lines "a,b,c,;a,b,c,;…"
//!   .
//! ```
//!
//! `ompl_benchmark_statistics` takes the experiment name and host as the last word of their
//! lines, joins a property's words with `_` into an SQL column name, and stores `nan`, `inf`
//! and empty values as NULL; [`write`] keeps to what survives that (see its docs).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

/// The names of OMPL 1.5.2's `PlannerStatus` values in the order of their numbers, as its
/// `Benchmark` writes them on the `status` enum line (the ninth, `ABORT`, prints as
/// "Unknown status" in 1.5.2). A run's `status ENUM` value indexes this list.
pub const STATUS_NAMES: [&str; 9] = [
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Unknown status",
];

/// `status ENUM` value pp writes for a run that found no path before its time limit.
pub const STATUS_UNKNOWN: u32 = 0;
/// `status ENUM` value pp writes for an unsolved run that used its whole time limit.
pub const STATUS_TIMEOUT: u32 = 4;
/// `status ENUM` value pp writes for a run with an approximate solution only.
pub const STATUS_APPROXIMATE: u32 = 5;
/// `status ENUM` value pp writes for a solved run.
pub const STATUS_EXACT: u32 = 6;

/// The prefix pp gives a planner name without one: OMPL names its geometric planners
/// `geometric_RRT`, and `ompl_benchmark_statistics` and Planner Arena drop `geometric_` (and
/// `control_`) when they show a name, so `rrt-connect` is written `geometric_rrt-connect` and
/// shown as `rrt-connect`.
pub const PLANNER_PREFIX: &str = "geometric_";

/// The size above which [`read_file`] refuses a log unless told otherwise: 256 MiB.
pub const DEFAULT_MAX_BYTES: u64 = 256 << 20;

/// One benchmark experiment: every planner run on one problem, as OMPL's `Benchmark` records it.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// The experiment's name; whitespace is written as `_` (the statistics script keeps only
    /// the last word of the line); empty is written `NO_NAME`, as OMPL does.
    pub name: String,
    /// The machine's host name; whitespace as `_`, empty written `UNKNOWN`, as OMPL does.
    pub host: String,
    /// The experiment's random seed (`SEED is the random seed`).
    pub seed: u64,
    /// The time limit of one run, in seconds; ∞ for none.
    pub time_limit_s: f64,
    /// The memory limit of one run, in MB; ∞ for none.
    pub memory_limit_mb: f64,
    /// The number of runs each planner was asked for.
    pub run_count: usize,
    /// The wall time of the whole experiment, in seconds.
    pub total_time_s: f64,
    /// When the experiment started, written after `Starting at` (OMPL writes local time as
    /// `YYYY-MM-DD HH:MM:SS`; [`utc_start_time`] gives that form in UTC).
    pub start_time: String,
    /// Free text describing the problem (map, scenario, start, goal, space), written in the
    /// setup block; Planner Arena shows it.
    pub setup: String,
    /// The planners, in the order they ran.
    pub planners: Vec<PlannerLog>,
}

/// One planner configuration and its runs.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerLog {
    /// pp's planner name (`rrt-connect`); written with [`PLANNER_PREFIX`] unless it already
    /// starts with `geometric_` or `control_`.
    pub name: String,
    /// The planner's parameters as (name, value), written as its common properties
    /// (`name = value`, sorted by name as OMPL does).
    pub params: Vec<(String, String)>,
    /// The runs, in order.
    pub runs: Vec<RunLog>,
}

/// One run of one planner.
#[derive(Debug, Clone, PartialEq)]
pub struct RunLog {
    /// The run's seed (`seed INTEGER`; SQLite holds it exactly up to 2⁶³ − 1).
    pub seed: u64,
    /// Planning time in seconds (`time REAL`).
    pub time_s: f64,
    /// Whether an exact solution was found (`solved BOOLEAN`).
    pub solved: bool,
    /// Whether only an approximate solution was found (`approximate solution BOOLEAN`).
    pub approximate: bool,
    /// Length of the returned path, in the planner's units (`solution length REAL`); `None`
    /// without a path.
    pub length: Option<f64>,
    /// Vertices in the planner's graph or tree (`graph states INTEGER`).
    pub graph_states: Option<u64>,
    /// Iterations of the planner's main loop (`iterations INTEGER`, OMPL's RRT* name).
    pub iterations: Option<u64>,
    /// Collision checks made (`collision checks INTEGER`).
    pub collision_checks: Option<u64>,
    /// Further measurements, each written as a `REAL` run property of that name.
    pub extra: BTreeMap<String, f64>,
}

/// A property's declared type, the last word of its name line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PropertyType {
    /// `REAL`: a floating-point number (`nan` and `inf` allowed, as OMPL writes them).
    Real,
    /// `INTEGER`: an integer (read as i128, which holds both i64 and u64).
    Integer,
    /// `BOOLEAN`: `0` or `1` (`true`/`false` also read).
    Boolean,
    /// `ENUM`: an index into an enum line (`status`).
    Enum,
    /// Any other SQL type name; its values are kept as text.
    Other(String),
}

impl PropertyType {
    fn from_word(word: &str) -> Self {
        match word {
            "REAL" => Self::Real,
            "INTEGER" => Self::Integer,
            "BOOLEAN" => Self::Boolean,
            "ENUM" => Self::Enum,
            other => Self::Other(other.to_owned()),
        }
    }

    /// The type's word as written in the log (`REAL`, `INTEGER`, …).
    ///
    /// ```
    /// use pp_cli::ompl_log::PropertyType;
    /// assert_eq!(PropertyType::Boolean.as_str(), "BOOLEAN");
    /// ```
    #[must_use]
    pub fn as_str(&self) -> &str {
        match self {
            Self::Real => "REAL",
            Self::Integer => "INTEGER",
            Self::Boolean => "BOOLEAN",
            Self::Enum => "ENUM",
            Self::Other(word) => word,
        }
    }
}

/// A run or progress property: its name (words joined by single spaces) and its type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Property {
    /// The name without the type (`solution length`).
    pub name: String,
    /// The declared type.
    pub kind: PropertyType,
}

/// One value of one run, typed by its property.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// The empty field: the run has no value for the property.
    Missing,
    /// A `REAL` value (may be NaN or ±∞ when OMPL wrote `nan` or `inf`).
    Real(f64),
    /// An `INTEGER` value: i128 holds OMPL's signed values and pp's `u64` counts and seeds
    /// alike (SQLite's INTEGER holds −2⁶³ … 2⁶³ − 1 exactly).
    Integer(i128),
    /// A `BOOLEAN` value.
    Boolean(bool),
    /// An `ENUM` value's index.
    Enum(u32),
    /// A value of any other type, as written.
    Text(String),
}

impl Value {
    /// The value as a number: REAL as is, INTEGER, ENUM and BOOLEAN (0/1) converted; `None`
    /// when missing or text.
    ///
    /// ```
    /// use pp_cli::ompl_log::Value;
    /// assert_eq!(Value::Integer(3).as_f64(), Some(3.0));
    /// assert_eq!(Value::Missing.as_f64(), None);
    /// ```
    #[must_use]
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Self::Real(x) => Some(*x),
            Self::Integer(n) => Some(*n as f64),
            Self::Enum(n) => Some(f64::from(*n)),
            Self::Boolean(b) => Some(f64::from(u8::from(*b))),
            Self::Missing | Self::Text(_) => None,
        }
    }
}

/// A named enum of the log (`status|Unknown status|Invalid start|…`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EnumType {
    /// The enum's name (`status`).
    pub name: String,
    /// The names of its values, indexed by value.
    pub values: Vec<String>,
}

/// An experiment property (`name TYPE = value`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExperimentProperty {
    /// The property's name.
    pub name: String,
    /// Its declared SQL type, as written.
    pub kind: String,
    /// Its value, as written.
    pub value: String,
}

/// Progress data of one planner: samples taken during each run.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// The progress properties (OMPL: `best cost REAL`, `iterations INTEGER`, `time REAL`).
    pub properties: Vec<Property>,
    /// Per run, its samples; each sample has one value per property.
    pub runs: Vec<Vec<Vec<Value>>>,
}

/// One planner of a parsed log.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedPlanner {
    /// The planner's name as written (`geometric_RRT`).
    pub name: String,
    /// Its common properties as (name, value).
    pub common: Vec<(String, String)>,
    /// The run properties, in the order of the values on each run line.
    pub properties: Vec<Property>,
    /// Per run, one value per property.
    pub runs: Vec<Vec<Value>>,
    /// The progress section, when the log has one for this planner.
    pub progress: Option<Progress>,
}

impl ParsedPlanner {
    /// The values of the run property `name` (without its type), one per run; `None` when the
    /// planner has no such property.
    ///
    /// ```
    /// use pp_cli::ompl_log::{parse, write, Experiment, PlannerLog, RunLog, Value};
    /// let run = RunLog { seed: 1, time_s: 0.5, solved: true, approximate: false, length: Some(2.0),
    ///     graph_states: None, iterations: None, collision_checks: None, extra: Default::default() };
    /// let exp = Experiment { name: "e".into(), host: "h".into(), seed: 0, time_limit_s: 1.0,
    ///     memory_limit_mb: f64::INFINITY, run_count: 1, total_time_s: 0.5, start_time: String::new(),
    ///     setup: String::new(), planners: vec![PlannerLog { name: "rrt".into(), params: vec![], runs: vec![run] }] };
    /// let log = parse(&write(&exp)).unwrap();
    /// assert_eq!(log.planners[0].column("solution length"), Some(vec![&Value::Real(2.0)]));
    /// assert_eq!(log.planners[0].column("no such property"), None);
    /// ```
    #[must_use]
    pub fn column(&self, name: &str) -> Option<Vec<&Value>> {
        let index = self.properties.iter().position(|p| p.name == name)?;
        Some(self.runs.iter().map(|run| &run[index]).collect())
    }
}

/// A benchmark log read by [`parse`]: the experiment header and every planner.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedLog {
    /// The library on the version line (`OMPL`, `pp`); `None` without a version line.
    pub library: Option<String>,
    /// The version on that line; `None` when absent or empty (Debian's OMPL 1.5.2 writes
    /// `OMPL version ` with no number).
    pub version: Option<String>,
    /// The experiment's name.
    pub experiment: String,
    /// The experiment properties.
    pub experiment_properties: Vec<ExperimentProperty>,
    /// The host it ran on.
    pub host: String,
    /// The text after `Starting at`.
    pub start_time: String,
    /// The setup block's text (its lines, each ending in a newline).
    pub setup: String,
    /// The CPU information block's text, when present.
    pub cpu_info: Option<String>,
    /// The experiment's random seed.
    pub seed: u64,
    /// The time limit per run, in seconds.
    pub time_limit_s: f64,
    /// The memory limit per run, in MB.
    pub memory_limit_mb: f64,
    /// The runs per planner, when the line is present.
    pub run_count: Option<usize>,
    /// The total time spent, in seconds.
    pub total_time_s: f64,
    /// The enum types.
    pub enums: Vec<EnumType>,
    /// The planners.
    pub planners: Vec<ParsedPlanner>,
}

impl ParsedLog {
    /// The planner named `name` exactly as written, if any.
    ///
    /// ```
    /// use pp_cli::ompl_log::parse;
    /// let text = std::fs::read_to_string("tests/data/ompl/reference.log").unwrap();
    /// let log = parse(&text).unwrap();
    /// assert_eq!(log.planner("geometric_RRTConnect").unwrap().runs.len(), 5);
    /// assert!(log.planner("geometric_PRM").is_none());
    /// ```
    #[must_use]
    pub fn planner(&self, name: &str) -> Option<&ParsedPlanner> {
        self.planners.iter().find(|p| p.name == name)
    }
}

/// What is wrong with a benchmark log, and where (1-based line numbers).
#[derive(Debug, thiserror::Error)]
pub enum OmplLogError {
    /// The text ended where a line was still expected.
    #[error("line {line}: the log ends where {expected} was expected")]
    UnexpectedEnd {
        /// The line number the missing line would have.
        line: usize,
        /// What was expected there.
        expected: &'static str,
    },
    /// A line is not the kind the format has at that place.
    #[error("line {line}: expected {expected}, found {found:?}")]
    Expected {
        /// The line's number.
        line: usize,
        /// What was expected there.
        expected: &'static str,
        /// The line (at most 80 characters of it).
        found: String,
    },
    /// A count, seed or limit is not a number.
    #[error("line {line}: {what} {value:?} is not a valid number")]
    BadNumber {
        /// The line's number.
        line: usize,
        /// Which number it should be.
        what: &'static str,
        /// The text found (at most 80 characters of it).
        value: String,
    },
    /// A run or progress line has another number of values than the planner has properties.
    #[error("line {line}: {found} values where the planner declares {expected} properties")]
    ValueCount {
        /// The line's number.
        line: usize,
        /// The number of properties declared.
        expected: usize,
        /// The number of values on the line.
        found: usize,
    },
    /// A value does not fit its property's type.
    #[error("line {line}: {value:?} is not a valid {kind} value of property {property:?}")]
    BadValue {
        /// The line's number.
        line: usize,
        /// The property's name.
        property: String,
        /// Its declared type.
        kind: String,
        /// The value found (at most 80 characters of it).
        value: String,
    },
    /// A planner has more progress runs than runs.
    #[error("line {line}: {progress_runs} progress runs for a planner of {runs} runs")]
    ProgressRuns {
        /// The line of the progress run count.
        line: usize,
        /// The planner's runs.
        runs: usize,
        /// Its progress runs.
        progress_runs: usize,
    },
    /// A `<<<|` block has no closing `|>>>` line.
    #[error("line {line}: the block opened here has no closing |>>> line")]
    UnterminatedBlock {
        /// The line of the opening `<<<|`.
        line: usize,
    },
    /// Text follows the last planner.
    #[error("line {line}: text after the last planner: {found:?}")]
    TrailingText {
        /// The line's number.
        line: usize,
        /// The line (at most 80 characters of it).
        found: String,
    },
    /// A file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The reason.
        source: std::io::Error,
    },
    /// A file is larger than the limit given to [`read_file`].
    #[error("{path}: {size} bytes, more than the limit of {max_bytes}")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size in bytes.
        size: u64,
        /// The limit.
        max_bytes: u64,
    },
    /// A file's text is not a valid log.
    #[error("{path}: {source}")]
    InFile {
        /// The file.
        path: PathBuf,
        /// What is wrong, with its line.
        source: Box<OmplLogError>,
    },
}

/// The fixed run properties pp writes for every planner, sorted as OMPL sorts them (by the
/// whole `name TYPE` line). `memory`, `valid segment fraction` and `graph motions` are always
/// written by OMPL's `Benchmark`; pp does not measure them and leaves them empty.
const PP_PROPERTIES: [(&str, &str); 12] = [
    ("approximate solution", "BOOLEAN"),
    ("collision checks", "INTEGER"),
    ("graph motions", "INTEGER"),
    ("graph states", "INTEGER"),
    ("iterations", "INTEGER"),
    ("memory", "REAL"),
    ("seed", "INTEGER"),
    ("solution length", "REAL"),
    ("solved", "BOOLEAN"),
    ("status", "ENUM"),
    ("time", "REAL"),
    ("valid segment fraction", "REAL"),
];

/// Writes `exp` as OMPL's benchmark log, line for line the layout OMPL 1.5.2's
/// `Benchmark::saveResultsToStream` writes (the module docs show it), so that
/// `ompl_benchmark_statistics` loads it into its database and Planner Arena shows it.
///
/// # Mapping
///
/// ```text
/// header line                            from
/// pp version X.Y.Z                       pp-cli's version (the statistics script stores "pp X.Y.Z")
/// Experiment NAME                        Experiment::name (whitespace → _, empty → NO_NAME)
/// 0 experiment properties                —
/// Running on HOST                        Experiment::host (whitespace → _, empty → UNKNOWN)
/// Starting at DATE                       Experiment::start_time
/// <<<| setup |>>>                        Experiment::setup
/// <<<| |>>>                              the CPU block, empty
/// SEED is the random seed                Experiment::seed
/// T seconds per run                      Experiment::time_limit_s
/// M MB per run                           Experiment::memory_limit_mb
/// N runs per planner                     Experiment::run_count
/// T seconds spent to collect the data    Experiment::total_time_s
/// 1 enum type / status|…                 OMPL 1.5.2's status names (STATUS_NAMES)
/// N planners, then per planner:
///   NAME                                 "geometric_" + PlannerLog::name (PLANNER_PREFIX)
///   N common properties                  PlannerLog::params, "name = value", sorted by name
///
/// run property                           from RunLog
/// approximate solution BOOLEAN           approximate
/// collision checks INTEGER               collision_checks
/// graph motions INTEGER                  — (empty; OMPL always writes it)
/// graph states INTEGER                   graph_states
/// iterations INTEGER                     iterations
/// memory REAL                            — (empty; OMPL always writes it)
/// seed INTEGER                           seed
/// solution length REAL                   length
/// solved BOOLEAN                         solved
/// status ENUM                            6 Exact solution if solved, else 5 Approximate solution
///                                        if approximate, else 4 Timeout if time_s ≥ time_limit_s,
///                                        else 0 Unknown status
/// time REAL                              time_s
/// valid segment fraction REAL            — (empty; OMPL always writes it)
/// KEY REAL                               extra[KEY] for every key
/// ```
///
/// Run properties are sorted by their whole line, as OMPL sorts them; `.` ends each planner,
/// which has no progress section (OMPL writes one only for planners reporting progress).
///
/// Values: reals in Rust's shortest form that reads back to the same `f64`; a missing value,
/// NaN and ±∞ as the empty field (the statistics script stores OMPL's `nan`, `inf` and the
/// empty field alike as NULL, but `-inf` as text); booleans as `0`/`1`. In the header, where
/// the script needs a number, non-finite limits are written `inf`, `-inf` or `nan` as OMPL's
/// streams write them. An `extra` key becomes an SQL column name: every character but ASCII
/// letters, digits and `_` becomes `_`, a leading digit gets a `_` before it, an SQLite keyword
/// (`order`) a `_` after it, and a name that then equals one already written, compared without
/// regard to case as SQLite compares columns, gets `_2`, `_3`, … after it. Newlines in names,
/// parameters and the start time become spaces; a setup line starting with `|>>>` gets a space
/// before it.
///
/// # Examples
///
/// ```
/// use pp_cli::ompl_log::{parse, write, Experiment, PlannerLog, RunLog, Value};
/// let run = |seed, time_s, length: Option<f64>| RunLog {
///     seed, time_s, solved: length.is_some(), approximate: false, length,
///     graph_states: Some(40), iterations: Some(100), collision_checks: Some(250),
///     extra: [("time_to_first_s".to_owned(), time_s)].into(),
/// };
/// let exp = Experiment {
///     name: "wall with gap".into(), host: "ci".into(), seed: 7, time_limit_s: 1.0,
///     memory_limit_mb: 4096.0, run_count: 2, total_time_s: 1.25,
///     start_time: "2026-12-20 18:00:00".into(), setup: "map: wall.map\n".into(),
///     planners: vec![PlannerLog {
///         name: "rrt-connect".into(),
///         params: vec![("range".into(), "2".into())],
///         runs: vec![run(0, 0.25, Some(17.5)), run(1, 1.0, None)],
///     }],
/// };
/// let text = write(&exp);
/// assert!(text.starts_with("pp version "));
/// assert!(text.contains("\nExperiment wall_with_gap\n"));
/// assert!(text.contains("\n1 planners\ngeometric_rrt-connect\n1 common properties\nrange = 2\n"));
/// assert!(text.contains("\n13 properties for each run\n"));
/// assert!(text.contains("\nsolution length REAL\n"));
/// // approximate; collision checks; graph motions; graph states; iterations; memory; seed;
/// // solution length; solved; status; time; time_to_first_s; valid segment fraction
/// assert!(text.contains("\n2 runs\n0; 250; ; 40; 100; ; 0; 17.5; 1; 6; 0.25; 0.25; ; \n"));
/// assert!(text.contains("\n0; 250; ; 40; 100; ; 1; ; 0; 4; 1.0; 1.0; ; \n.\n"));
///
/// let log = parse(&text).unwrap();
/// let planner = &log.planners[0];
/// assert_eq!(planner.name, "geometric_rrt-connect");
/// assert_eq!(planner.column("solved"), Some(vec![&Value::Boolean(true), &Value::Boolean(false)]));
/// assert_eq!(planner.column("solution length"), Some(vec![&Value::Real(17.5), &Value::Missing]));
/// assert_eq!(planner.column("seed"), Some(vec![&Value::Integer(0), &Value::Integer(1)]));
/// ```
#[must_use]
pub fn write(exp: &Experiment) -> String {
    let mut out = String::new();
    // Writing into a String cannot fail.
    let _ = write_into(&mut out, exp);
    out
}

fn write_into(out: &mut String, exp: &Experiment) -> std::fmt::Result {
    writeln!(out, "pp version {}", env!("CARGO_PKG_VERSION"))?;
    writeln!(out, "Experiment {}", word(&exp.name, "NO_NAME"))?;
    writeln!(out, "0 experiment properties")?;
    writeln!(out, "Running on {}", word(&exp.host, "UNKNOWN"))?;
    writeln!(out, "Starting at {}", one_line(&exp.start_time))?;
    write_block(out, &exp.setup)?;
    write_block(out, "")?;
    writeln!(out, "{} is the random seed", exp.seed)?;
    writeln!(out, "{} seconds per run", header_real(exp.time_limit_s))?;
    writeln!(out, "{} MB per run", header_real(exp.memory_limit_mb))?;
    writeln!(out, "{} runs per planner", exp.run_count)?;
    writeln!(out, "{} seconds spent to collect the data", header_real(exp.total_time_s))?;
    writeln!(out, "1 enum type")?;
    writeln!(out, "status|{}", STATUS_NAMES.join("|"))?;
    writeln!(out, "{} planners", exp.planners.len())?;
    for planner in &exp.planners {
        write_planner(out, exp, planner)?;
    }
    Ok(())
}

/// What one run property column of pp's log holds.
enum Column<'a> {
    Fixed(&'static str),
    Extra(&'a str),
}

fn write_planner(out: &mut String, exp: &Experiment, planner: &PlannerLog) -> std::fmt::Result {
    let name = one_line(&planner.name);
    if name.starts_with("geometric_") || name.starts_with("control_") {
        writeln!(out, "{name}")?;
    } else {
        writeln!(out, "{PLANNER_PREFIX}{name}")?;
    }
    let mut params: Vec<(String, String)> = planner.params.iter().map(|(k, v)| (one_line(k), one_line(v))).collect();
    params.sort_by(|a, b| a.0.cmp(&b.0));
    writeln!(out, "{} common properties", params.len())?;
    for (key, value) in &params {
        writeln!(out, "{key} = {value}")?;
    }

    // Every column as (its line "name TYPE", what fills it), sorted by line as OMPL does.
    // SQLite compares column names without regard to case.
    let mut used: Vec<String> = PP_PROPERTIES.iter().map(|(n, _)| column_name(n).to_ascii_lowercase()).collect();
    let mut columns: Vec<(String, Column<'_>)> =
        PP_PROPERTIES.iter().map(|(n, t)| (format!("{n} {t}"), Column::Fixed(n))).collect();
    let mut extra_keys: Vec<&str> = Vec::new();
    for run in &planner.runs {
        for key in run.extra.keys() {
            if !extra_keys.contains(&key.as_str()) {
                extra_keys.push(key);
            }
        }
    }
    extra_keys.sort_unstable();
    for key in extra_keys {
        let base = sql_name(key);
        let mut name = base.clone();
        let mut suffix = 2;
        while used.contains(&name.to_ascii_lowercase()) {
            name = format!("{base}_{suffix}");
            suffix += 1;
        }
        used.push(name.to_ascii_lowercase());
        columns.push((format!("{name} REAL"), Column::Extra(key)));
    }
    columns.sort_by(|a, b| a.0.cmp(&b.0));

    writeln!(out, "{} properties for each run", columns.len())?;
    for (line, _) in &columns {
        writeln!(out, "{line}")?;
    }
    writeln!(out, "{} runs", planner.runs.len())?;
    for run in &planner.runs {
        for (_, column) in &columns {
            match column {
                Column::Fixed(name) => write_fixed(out, exp, run, name)?,
                Column::Extra(key) => {
                    if let Some(x) = run.extra.get(*key) {
                        write_real(out, *x)?;
                    }
                }
            }
            out.push_str("; ");
        }
        out.push('\n');
    }
    out.push_str(".\n");
    Ok(())
}

fn write_fixed(out: &mut String, exp: &Experiment, run: &RunLog, name: &str) -> std::fmt::Result {
    let integer = |out: &mut String, n: Option<u64>| match n {
        Some(n) => write!(out, "{n}"),
        None => Ok(()),
    };
    match name {
        "approximate solution" => write!(out, "{}", u8::from(run.approximate)),
        "collision checks" => integer(out, run.collision_checks),
        "graph states" => integer(out, run.graph_states),
        "iterations" => integer(out, run.iterations),
        "seed" => integer(out, Some(run.seed)),
        "solution length" => match run.length {
            Some(length) => write_real(out, length),
            None => Ok(()),
        },
        "solved" => write!(out, "{}", u8::from(run.solved)),
        "status" => write!(out, "{}", status(exp, run)),
        "time" => write_real(out, run.time_s),
        // memory, valid segment fraction, graph motions: not measured by pp.
        _ => Ok(()),
    }
}

fn status(exp: &Experiment, run: &RunLog) -> u32 {
    if run.solved {
        STATUS_EXACT
    } else if run.approximate {
        STATUS_APPROXIMATE
    } else if run.time_s >= exp.time_limit_s {
        STATUS_TIMEOUT
    } else {
        STATUS_UNKNOWN
    }
}

fn write_real(out: &mut String, x: f64) -> std::fmt::Result {
    if x.is_finite() { write!(out, "{x:?}") } else { Ok(()) }
}

fn header_real(x: f64) -> String {
    if x.is_nan() {
        "nan".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".to_owned() } else { "-inf".to_owned() }
    } else {
        format!("{x:?}")
    }
}

fn write_block(out: &mut String, text: &str) -> std::fmt::Result {
    writeln!(out, "<<<|")?;
    for line in text.lines() {
        if line.starts_with("|>>>") {
            out.push(' ');
        }
        writeln!(out, "{line}")?;
    }
    writeln!(out, "|>>>")
}

/// `text` as one word: whitespace runs replaced by `_`, `empty` when there is none.
fn word(text: &str, empty: &str) -> String {
    let words: Vec<&str> = text.split_whitespace().collect();
    if words.is_empty() { empty.to_owned() } else { words.join("_") }
}

fn one_line(text: &str) -> String {
    text.replace(['\r', '\n'], " ")
}

/// The SQL column name `ompl_benchmark_statistics` makes of a property name.
fn column_name(name: &str) -> String {
    name.split_whitespace().collect::<Vec<_>>().join("_")
}

/// `key` as a name that is a valid SQL column name once written.
fn sql_name(key: &str) -> String {
    let mut name: String = key.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if name.is_empty() || name.starts_with(|c: char| c.is_ascii_digit()) {
        name.insert(0, '_');
    }
    if SQLITE_KEYWORDS.binary_search(&name.to_ascii_uppercase().as_str()).is_ok() {
        name.push('_');
    }
    name
}

/// SQLite's keywords (<https://sqlite.org/lang_keywords.html>), sorted: a column named by one
/// of them breaks the statistics script's unquoted `ALTER TABLE runs ADD name TYPE`.
const SQLITE_KEYWORDS: [&str; 147] = [
    "ABORT",
    "ACTION",
    "ADD",
    "AFTER",
    "ALL",
    "ALTER",
    "ALWAYS",
    "ANALYZE",
    "AND",
    "AS",
    "ASC",
    "ATTACH",
    "AUTOINCREMENT",
    "BEFORE",
    "BEGIN",
    "BETWEEN",
    "BY",
    "CASCADE",
    "CASE",
    "CAST",
    "CHECK",
    "COLLATE",
    "COLUMN",
    "COMMIT",
    "CONFLICT",
    "CONSTRAINT",
    "CREATE",
    "CROSS",
    "CURRENT",
    "CURRENT_DATE",
    "CURRENT_TIME",
    "CURRENT_TIMESTAMP",
    "DATABASE",
    "DEFAULT",
    "DEFERRABLE",
    "DEFERRED",
    "DELETE",
    "DESC",
    "DETACH",
    "DISTINCT",
    "DO",
    "DROP",
    "EACH",
    "ELSE",
    "END",
    "ESCAPE",
    "EXCEPT",
    "EXCLUDE",
    "EXCLUSIVE",
    "EXISTS",
    "EXPLAIN",
    "FAIL",
    "FILTER",
    "FIRST",
    "FOLLOWING",
    "FOR",
    "FOREIGN",
    "FROM",
    "FULL",
    "GENERATED",
    "GLOB",
    "GROUP",
    "GROUPS",
    "HAVING",
    "IF",
    "IGNORE",
    "IMMEDIATE",
    "IN",
    "INDEX",
    "INDEXED",
    "INITIALLY",
    "INNER",
    "INSERT",
    "INSTEAD",
    "INTERSECT",
    "INTO",
    "IS",
    "ISNULL",
    "JOIN",
    "KEY",
    "LAST",
    "LEFT",
    "LIKE",
    "LIMIT",
    "MATCH",
    "MATERIALIZED",
    "NATURAL",
    "NO",
    "NOT",
    "NOTHING",
    "NOTNULL",
    "NULL",
    "NULLS",
    "OF",
    "OFFSET",
    "ON",
    "OR",
    "ORDER",
    "OTHERS",
    "OUTER",
    "OVER",
    "PARTITION",
    "PLAN",
    "PRAGMA",
    "PRECEDING",
    "PRIMARY",
    "QUERY",
    "RAISE",
    "RANGE",
    "RECURSIVE",
    "REFERENCES",
    "REGEXP",
    "REINDEX",
    "RELEASE",
    "RENAME",
    "REPLACE",
    "RESTRICT",
    "RETURNING",
    "RIGHT",
    "ROLLBACK",
    "ROW",
    "ROWS",
    "SAVEPOINT",
    "SELECT",
    "SET",
    "TABLE",
    "TEMP",
    "TEMPORARY",
    "THEN",
    "TIES",
    "TO",
    "TRANSACTION",
    "TRIGGER",
    "UNBOUNDED",
    "UNION",
    "UNIQUE",
    "UPDATE",
    "USING",
    "VACUUM",
    "VALUES",
    "VIEW",
    "VIRTUAL",
    "WHEN",
    "WHERE",
    "WINDOW",
    "WITH",
    "WITHOUT",
];

/// `t` as OMPL writes its start time, `YYYY-MM-DD HH:MM:SS`, in UTC (OMPL writes local time).
///
/// ```
/// use std::time::{Duration, UNIX_EPOCH};
/// use pp_cli::ompl_log::utc_start_time;
/// assert_eq!(utc_start_time(UNIX_EPOCH), "1970-01-01 00:00:00");
/// let t = UNIX_EPOCH + Duration::from_secs(1_798_306_539);
/// assert_eq!(utc_start_time(t), "2026-12-26 17:35:39");
/// ```
#[must_use]
pub fn utc_start_time(t: SystemTime) -> String {
    let secs = t.duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let days = i64::try_from(secs / 86_400).unwrap_or(i64::MAX / 2);
    let rem = secs % 86_400;
    // Days since 1970-01-01 to a civil date (H. Hinnant, "chrono-compatible low-level date
    // algorithms", days_from_civil's inverse).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02}", rem / 3600, rem / 60 % 60, rem % 60)
}

/// Reads the log in `path` with [`parse`], refusing files larger than `max_bytes`
/// ([`DEFAULT_MAX_BYTES`] is a sensible limit); errors name the file.
///
/// # Errors
///
/// [`OmplLogError::Io`] when the file cannot be read, [`OmplLogError::TooLarge`] above the
/// limit, [`OmplLogError::InFile`] with the line when its text is not a valid log.
///
/// ```
/// use pp_cli::ompl_log::{read_file, OmplLogError, DEFAULT_MAX_BYTES};
/// use std::path::Path;
/// let log = read_file(Path::new("tests/data/ompl/reference.log"), DEFAULT_MAX_BYTES).unwrap();
/// assert_eq!(log.planners.len(), 4);
/// let err = read_file(Path::new("tests/data/ompl/reference.log"), 100).unwrap_err();
/// assert!(matches!(err, OmplLogError::TooLarge { max_bytes: 100, .. }));
/// ```
pub fn read_file(path: &Path, max_bytes: u64) -> Result<ParsedLog, OmplLogError> {
    use std::io::Read as _;
    let io = |source| OmplLogError::Io { path: path.to_owned(), source };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(max_bytes.saturating_add(1)).read_to_end(&mut bytes).map_err(io)?;
    let size = bytes.len() as u64;
    if size > max_bytes {
        return Err(OmplLogError::TooLarge { path: path.to_owned(), size, max_bytes });
    }
    let text = String::from_utf8(bytes)
        .map_err(|e| io(std::io::Error::new(std::io::ErrorKind::InvalidData, e.utf8_error())))?;
    parse(&text).map_err(|e| OmplLogError::InFile { path: path.to_owned(), source: Box::new(e) })
}

/// Reads a benchmark log as OMPL's `Benchmark` or pp's [`write`] writes it (the module docs
/// give the layout), with the optional lines `ompl_benchmark_statistics` accepts: the version
/// line, experiment properties, the CPU block, runs per planner, enum types and progress
/// sections. Every run value is typed by its property ([`Value`]); nothing is allocated ahead
/// for the counts the text declares.
///
/// # Errors
///
/// An [`OmplLogError`] naming the line: a line of the wrong kind, a bad number or value, a run
/// with the wrong number of values, an unclosed block, the text ending early or text after the
/// last planner.
///
/// ```
/// use pp_cli::ompl_log::{parse, OmplLogError};
/// let text = std::fs::read_to_string("tests/data/ompl/reference.log").unwrap();
/// let log = parse(&text).unwrap();
/// assert_eq!(log.library.as_deref(), Some("OMPL"));
/// assert_eq!(log.planners[0].name, "geometric_RRT");
/// let err = parse("Experiment x\nRunning on h\n").unwrap_err();
/// assert!(matches!(err, OmplLogError::UnexpectedEnd { line: 3, .. }));
/// ```
pub fn parse(text: &str) -> Result<ParsedLog, OmplLogError> {
    let mut lines = Lines::new(text);

    let (library, version) = match lines.peek() {
        Some((_, line)) if line.split_whitespace().nth(1) == Some("version") => {
            lines.advance();
            let mut words = line.split_whitespace();
            let library = words.next().map(str::to_owned);
            words.next();
            let version: Vec<&str> = words.collect();
            (library, (!version.is_empty()).then(|| version.join(" ")))
        }
        _ => (None, None),
    };
    let experiment = lines.prefixed("Experiment ", "the line \"Experiment NAME\"")?;

    let mut experiment_properties = Vec::new();
    if let Some(n) = lines.optional_count(&["experiment", "properties"])? {
        for _ in 0..n {
            let (number, line) = lines.next("an experiment property \"name TYPE = value\"")?;
            let Some((left, value)) = line.split_once(" = ") else {
                return Err(expected(number, "an experiment property \"name TYPE = value\"", line));
            };
            let Some((name, kind)) = left.trim().rsplit_once(' ') else {
                return Err(expected(number, "an experiment property \"name TYPE = value\"", line));
            };
            experiment_properties.push(ExperimentProperty {
                name: name.trim().to_owned(),
                kind: kind.to_owned(),
                value: value.to_owned(),
            });
        }
    }
    let host = lines.prefixed("Running on ", "the line \"Running on HOST\"")?;
    let start_time = lines.prefixed("Starting at", "the line \"Starting at DATE\"")?;
    let setup = lines.block()?.ok_or_else(|| lines.error_here("the setup block \"<<<|\""))?;
    let cpu_info = lines.block()?;
    let seed = lines.number_line(&["is", "the", "random", "seed"], "the random seed")?;
    let time_limit_s = lines.number_line(&["seconds", "per", "run"], "the time limit")?;
    let memory_limit_mb = lines.number_line(&["MB", "per", "run"], "the memory limit")?;
    let run_count = lines.optional_count(&["runs", "per", "planner"])?;
    let total_time_s = lines.number_line(&["seconds", "spent", "to", "collect", "the", "data"], "the total time")?;

    let mut enums = Vec::new();
    let enum_count = match lines.optional_count(&["enum", "type"])? {
        Some(n) => Some(n),
        None => lines.optional_count(&["enum", "types"])?,
    };
    for _ in 0..enum_count.unwrap_or(0) {
        let (_, line) = lines.next("an enum line \"name|value|…\"")?;
        let mut parts = line.split('|');
        let name = parts.next().unwrap_or_default().to_owned();
        enums.push(EnumType { name, values: parts.map(str::to_owned).collect() });
    }

    let planner_count: usize = lines.number_line(&["planners"], "the planner count")?;
    let mut planners = Vec::new();
    for _ in 0..planner_count {
        planners.push(parse_planner(&mut lines)?);
    }
    while let Some((number, line)) = lines.peek() {
        if !line.trim().is_empty() {
            return Err(OmplLogError::TrailingText { line: number, found: clip(line) });
        }
        lines.advance();
    }
    Ok(ParsedLog {
        library,
        version,
        experiment,
        experiment_properties,
        host,
        start_time,
        setup,
        cpu_info,
        seed,
        time_limit_s,
        memory_limit_mb,
        run_count,
        total_time_s,
        enums,
        planners,
    })
}

fn parse_planner(lines: &mut Lines<'_>) -> Result<ParsedPlanner, OmplLogError> {
    let (_, name) = lines.next("a planner name")?;
    let name = name.to_owned();
    let common_count: usize = lines.number_line(&["common", "properties"], "the common count")?;
    let mut common = Vec::new();
    for _ in 0..common_count {
        let (number, line) = lines.next("a common property \"name = value\"")?;
        let Some((key, value)) = line.split_once(" = ") else {
            return Err(expected(number, "a common property \"name = value\"", line));
        };
        common.push((key.to_owned(), value.to_owned()));
    }
    let property_count: usize = lines.number_line(&["properties", "for", "each", "run"], "the run property count")?;
    let properties = parse_properties(lines, property_count)?;
    let run_count: usize = lines.number_line(&["runs"], "the run count")?;
    let mut runs = Vec::new();
    for _ in 0..run_count {
        let (number, line) = lines.next("a run line \"v1; v2; …; \"")?;
        runs.push(parse_values(number, line, "; ", "a run line whose values each end in \"; \"", &properties)?);
    }

    let (number, line) = lines.next("the planner's end \".\" or its progress properties")?;
    let progress = if line.trim() == "." {
        None
    } else {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.len() != 6 || words[1..] != ["progress", "properties", "for", "each", "run"] {
            return Err(expected(number, "the planner's end \".\" or \"N progress properties for each run\"", line));
        }
        let count: usize = parse_number(number, words[0], "the progress property count")?;
        let properties = parse_properties(lines, count)?;
        let (count_line, _) = lines.peek().unwrap_or((0, ""));
        let progress_runs: usize = lines.number_line(&["runs"], "the progress run count")?;
        if progress_runs > runs.len() {
            // ompl_benchmark_statistics ties the k-th progress run to the k-th run.
            return Err(OmplLogError::ProgressRuns { line: count_line, runs: runs.len(), progress_runs });
        }
        let mut progress_samples = Vec::new();
        for _ in 0..progress_runs {
            let (number, line) = lines.next("a progress line \"a,b,c,;a,b,c,;…\"")?;
            let mut samples = Vec::new();
            let mut parts: Vec<&str> = line.split(';').collect();
            if parts.pop().is_some_and(|last| !last.trim().is_empty()) {
                return Err(expected(number, "a progress line ending in \";\"", line));
            }
            for sample in parts {
                samples.push(parse_values(
                    number,
                    sample,
                    ",",
                    "a progress sample whose values each end in \",\"",
                    &properties,
                )?);
            }
            progress_samples.push(samples);
        }
        let (number, line) = lines.next("the planner's end \".\"")?;
        if line.trim() != "." {
            return Err(expected(number, "the planner's end \".\"", line));
        }
        Some(Progress { properties, runs: progress_samples })
    };
    Ok(ParsedPlanner { name, common, properties, runs, progress })
}

fn parse_properties(lines: &mut Lines<'_>, count: usize) -> Result<Vec<Property>, OmplLogError> {
    let mut properties = Vec::new();
    for _ in 0..count {
        let (number, line) = lines.next("a property \"name words TYPE\"")?;
        let words: Vec<&str> = line.split_whitespace().collect();
        let Some((kind, name)) = words.split_last().filter(|(_, name)| !name.is_empty()) else {
            return Err(expected(number, "a property \"name words TYPE\"", line));
        };
        properties.push(Property { name: name.join(" "), kind: PropertyType::from_word(kind) });
    }
    Ok(properties)
}

/// The values of `line`, each followed by `separator` (OMPL ends every value with it); `what`
/// names the line in an error.
fn parse_values(
    number: usize,
    line: &str,
    separator: &str,
    what: &'static str,
    properties: &[Property],
) -> Result<Vec<Value>, OmplLogError> {
    let mut fields: Vec<&str> = line.split(separator).collect();
    // Every value ends in the separator, so the text after the last one is empty (and a line
    // without values is empty); ompl_benchmark_statistics drops whatever follows it.
    let last = fields.pop().unwrap_or_default();
    if !last.trim().is_empty() {
        return Err(expected(number, what, line));
    }
    if fields.len() != properties.len() {
        return Err(OmplLogError::ValueCount { line: number, expected: properties.len(), found: fields.len() });
    }
    fields.iter().zip(properties).map(|(field, property)| parse_value(number, field.trim(), property)).collect()
}

fn parse_value(number: usize, text: &str, property: &Property) -> Result<Value, OmplLogError> {
    if text.is_empty() {
        return Ok(Value::Missing);
    }
    let value = match &property.kind {
        PropertyType::Real => text.parse().ok().map(Value::Real),
        PropertyType::Integer => text.parse().ok().map(Value::Integer),
        PropertyType::Boolean => match text {
            "1" | "true" => Some(Value::Boolean(true)),
            "0" | "false" => Some(Value::Boolean(false)),
            _ => None,
        },
        PropertyType::Enum => text.parse().ok().map(Value::Enum),
        PropertyType::Other(_) => Some(Value::Text(text.to_owned())),
    };
    value.ok_or_else(|| OmplLogError::BadValue {
        line: number,
        property: property.name.clone(),
        kind: property.kind.as_str().to_owned(),
        value: clip(text),
    })
}

fn parse_number<T: std::str::FromStr>(line: usize, text: &str, what: &'static str) -> Result<T, OmplLogError> {
    text.parse().map_err(|_| OmplLogError::BadNumber { line, what, value: clip(text) })
}

fn expected(line: usize, expected: &'static str, found: &str) -> OmplLogError {
    OmplLogError::Expected { line, expected, found: clip(found) }
}

fn clip(text: &str) -> String {
    text.chars().take(80).collect()
}

/// The log's lines with their 1-based numbers, `\r` before a newline dropped.
struct Lines<'a> {
    lines: Vec<&'a str>,
    at: usize,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Self {
        let mut lines: Vec<&str> = text.split('\n').map(|l| l.strip_suffix('\r').unwrap_or(l)).collect();
        // A final newline ends the last line rather than starting an empty one.
        if lines.last() == Some(&"") {
            lines.pop();
        }
        Self { lines, at: 0 }
    }

    fn peek(&self) -> Option<(usize, &'a str)> {
        self.lines.get(self.at).map(|line| (self.at + 1, *line))
    }

    fn advance(&mut self) {
        self.at += 1;
    }

    fn next(&mut self, expected: &'static str) -> Result<(usize, &'a str), OmplLogError> {
        let line = self.peek().ok_or(OmplLogError::UnexpectedEnd { line: self.at + 1, expected })?;
        self.advance();
        Ok(line)
    }

    fn error_here(&self, expected: &'static str) -> OmplLogError {
        match self.peek() {
            Some((line, found)) => self::expected(line, expected, found),
            None => OmplLogError::UnexpectedEnd { line: self.at + 1, expected },
        }
    }

    /// The rest of a line starting with `prefix` (trimmed).
    fn prefixed(&mut self, prefix: &str, expected: &'static str) -> Result<String, OmplLogError> {
        let (number, line) = self.next(expected)?;
        match line.strip_prefix(prefix) {
            Some(rest) => Ok(rest.trim().to_owned()),
            None => Err(self::expected(number, expected, line)),
        }
    }

    /// A line "N word word…" whose words after the number are `words`.
    fn number_line<T: std::str::FromStr>(&mut self, words: &[&str], what: &'static str) -> Result<T, OmplLogError> {
        let (number, line) = self.next(what)?;
        let found: Vec<&str> = line.split_whitespace().collect();
        if found.len() != words.len() + 1 || found[1..] != *words {
            return Err(self::expected(number, what, line));
        }
        parse_number(number, found[0], what)
    }

    /// The count of a line "N word word…" if the next line has those words after a number.
    fn optional_count(&mut self, words: &[&str]) -> Result<Option<usize>, OmplLogError> {
        let Some((number, line)) = self.peek() else { return Ok(None) };
        let found: Vec<&str> = line.split_whitespace().collect();
        if found.len() != words.len() + 1 || found[1..] != *words {
            return Ok(None);
        }
        self.advance();
        parse_number(number, found[0], "a count").map(Some)
    }

    /// A `<<<|` … `|>>>` block's text if the next line opens one.
    fn block(&mut self) -> Result<Option<String>, OmplLogError> {
        let Some((opening, line)) = self.peek() else { return Ok(None) };
        if !line.starts_with("<<<|") {
            return Ok(None);
        }
        self.advance();
        let mut text = String::new();
        loop {
            let Some((_, line)) = self.peek() else {
                return Err(OmplLogError::UnterminatedBlock { line: opening });
            };
            self.advance();
            if line.starts_with("|>>>") {
                return Ok(Some(text));
            }
            text.push_str(line);
            text.push('\n');
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sqlite_keywords_are_sorted_for_binary_search() {
        assert!(SQLITE_KEYWORDS.is_sorted());
        assert_eq!(sql_name("order"), "order_");
        assert_eq!(sql_name("Order"), "Order_");
        assert_eq!(sql_name("orders"), "orders");
        assert_eq!(sql_name("best-cost"), "best_cost");
        assert_eq!(sql_name("2nd"), "_2nd");
        assert_eq!(sql_name(""), "_");
    }
}
