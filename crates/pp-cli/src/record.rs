//! The one record schema of every command (`pp plan`, `pp compare`, `cargo xtask compare`,
//! `cargo xtask plan`) and every format (table, jsonl, csv), documented field by field in
//! `docs/output.md`.
//!
//! A [`Record`] is either one run of one planner on one query (`kind = "run"`, with its
//! `run` index and `seed`) or a summary of several runs (`kind = "summary"`, with the
//! `statistic` it holds: `median` or `mean`). Units are in the field names (`time_us`,
//! `length_cells`, `length_m`, `length_rad`); a value that does not apply or is not known
//! (the length of an unsolved run, the metres of a map without a resolution) is `null` in
//! JSON and an empty cell in CSV, always.
//!
//! ```
//! use pp_cli::record::{Kind, Record, FIELDS};
//! let r = Record { algorithm: "astar".into(), solved: Some(false), ..Record::default() };
//! let v: serde_json::Value = serde_json::from_str(&pp_cli::record::to_jsonl(&[r.clone()]).unwrap()).unwrap();
//! assert_eq!(v["kind"], "run");
//! assert!(v["length_cells"].is_null());
//! let csv = pp_cli::record::to_csv(&[r]).unwrap();
//! assert_eq!(csv.lines().next().unwrap(), FIELDS.join(","));
//! ```

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

mod ompl;
mod stream;

pub use ompl::to_ompl_log;
pub use stream::RecordStream;

/// What a record is.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// One run of one planner on one query.
    #[default]
    Run,
    /// A statistic over several runs (of one query, or of every query of the scenario).
    Summary,
}

/// The statistic a summary record holds in its numeric fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Statistic {
    /// The median (the mean of the two middle values for an even count).
    Median,
    /// The arithmetic mean.
    Mean,
}

/// One row of output. See `docs/output.md` for every field.
///
/// ```
/// let r = pp_cli::record::Record::default();
/// assert_eq!((r.kind, r.n_runs, r.solved), (pp_cli::record::Kind::Run, 1, None));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// `run` or `summary`.
    pub kind: Kind,
    /// Summaries: `median` or `mean`; `None` on runs.
    pub statistic: Option<Statistic>,
    /// The scenario's name (a bare map's file stem).
    pub scenario: String,
    /// The space: `grid`, `voxel`, `chase`, `continuous`, `continuous-3d`, `planar-arm`.
    pub space: String,
    /// The planner's registered name.
    pub algorithm: String,
    /// Index of the query in the scenario; `None` on a summary over every query.
    pub query: Option<usize>,
    /// Index of the run (0-based) among the repeats of this planner on this query; `None`
    /// on summaries.
    pub run: Option<u64>,
    /// The seed of this run (the first seed plus `run`); `None` on summaries.
    pub seed: Option<u64>,
    /// Runs this record stands for: 1 on runs.
    pub n_runs: u64,
    /// Whether a path was found (reactive planners: whether the goal was reached); `None`
    /// on summaries (see `solved_fraction`).
    pub solved: Option<bool>,
    /// Solved runs over `n_runs` (1 or 0 on runs).
    #[serde(serialize_with = "number")]
    pub solved_fraction: f64,
    /// Wall time of the planning call, microseconds.
    #[serde(serialize_with = "number")]
    pub time_us: f64,
    /// Time to the first solution of a sampling planner, microseconds.
    #[serde(serialize_with = "opt_number")]
    pub first_solution_us: Option<f64>,
    /// Nodes explored: cells expanded by a graph search, samples drawn by a sampling
    /// planner, steps of a reactive planner.
    #[serde(serialize_with = "number")]
    pub nodes_explored: f64,
    /// Points of the returned path; `None` when unsolved.
    #[serde(serialize_with = "opt_number")]
    pub nodes_in_path: Option<f64>,
    /// The planner's own iteration count: iterations (sampling), steps (reactive, chase),
    /// nodes expanded (graph search, visibility graph).
    #[serde(serialize_with = "opt_number")]
    pub iterations: Option<f64>,
    /// Vertices in the tree(s) of a sampling planner.
    #[serde(serialize_with = "opt_number")]
    pub tree_size: Option<f64>,
    /// Collision checks of a sampling planner.
    #[serde(serialize_with = "opt_number")]
    pub collision_checks: Option<f64>,
    /// What the planner minimised, in the space's unit: the path's length times the cell
    /// costs on grids, its length elsewhere. `None` when unsolved.
    #[serde(serialize_with = "opt_number")]
    pub cost: Option<f64>,
    /// The reference optimum's cost for the query (from the first optimal planner that
    /// applies), when one is known.
    #[serde(serialize_with = "opt_number")]
    pub optimal_cost: Option<f64>,
    /// `cost / optimal_cost` (1 when both are 0).
    #[serde(serialize_with = "opt_number")]
    pub ratio_to_optimal: Option<f64>,
    /// Grids and voxel maps: the path's Euclidean length in cells.
    #[serde(serialize_with = "opt_number")]
    pub length_cells: Option<f64>,
    /// The path's length in metres: grids with a resolution (ROS maps, or given one), and
    /// continuous worlds (whose units are metres).
    #[serde(serialize_with = "opt_number")]
    pub length_m: Option<f64>,
    /// Planar arms: the path's length in joint space, radians.
    #[serde(serialize_with = "opt_number")]
    pub length_rad: Option<f64>,
    /// Car-like robots: changes of direction (forward to reverse or back) along the path;
    /// `None` for other spaces and when unsolved.
    #[serde(serialize_with = "opt_number")]
    pub cusps: Option<f64>,
    /// Reactive planners: `reached`, `stuck` or `step-limit`.
    pub outcome: Option<String>,
    /// Reactive planners: where the robot got stuck.
    pub stuck_at: Option<[f64; 2]>,
    /// Reactive planners: the smallest distance from the robot to an obstacle along the
    /// run, in the world's unit.
    #[serde(serialize_with = "opt_number")]
    pub min_clearance: Option<f64>,
    /// Grids and voxel maps: the path, `[x, y]` or `[x, y, z]` cells (column, row from the
    /// top of the map file); planners that return points on a grid (sampling, reactive)
    /// give points in cell units, cell `(x, y)` covering `[x, x+1] × [y, y+1]`.
    #[serde(serialize_with = "opt_points")]
    pub path_cells: Option<Vec<Vec<f64>>>,
    /// The path in metres: `[x, y]` in the map's world frame (grids with a resolution) or
    /// points of a continuous world.
    #[serde(serialize_with = "opt_points")]
    pub path_m: Option<Vec<Vec<f64>>>,
    /// Planar arms: the path as joint configurations, radians.
    #[serde(serialize_with = "opt_points")]
    pub path_rad: Option<Vec<Vec<f64>>>,
}

impl Record {
    /// Whether this is a run that solved its query.
    ///
    /// ```
    /// let r = pp_cli::record::Record { solved: Some(true), ..Default::default() };
    /// assert!(r.is_solved() && !pp_cli::record::Record::default().is_solved());
    /// ```
    #[must_use]
    pub fn is_solved(&self) -> bool {
        self.solved == Some(true)
    }
}

impl Default for Record {
    fn default() -> Record {
        Record {
            kind: Kind::Run,
            statistic: None,
            scenario: String::new(),
            space: String::new(),
            algorithm: String::new(),
            query: None,
            run: None,
            seed: None,
            n_runs: 1,
            solved: None,
            solved_fraction: 0.0,
            time_us: 0.0,
            first_solution_us: None,
            nodes_explored: 0.0,
            nodes_in_path: None,
            iterations: None,
            tree_size: None,
            collision_checks: None,
            cost: None,
            optimal_cost: None,
            ratio_to_optimal: None,
            length_cells: None,
            length_m: None,
            length_rad: None,
            cusps: None,
            outcome: None,
            stuck_at: None,
            min_clearance: None,
            path_cells: None,
            path_m: None,
            path_rad: None,
        }
    }
}

/// Every field of [`Record`], in order: the jsonl keys and the CSV header.
pub const FIELDS: [&str; 31] = [
    "kind",
    "statistic",
    "scenario",
    "space",
    "algorithm",
    "query",
    "run",
    "seed",
    "n_runs",
    "solved",
    "solved_fraction",
    "time_us",
    "first_solution_us",
    "nodes_explored",
    "nodes_in_path",
    "iterations",
    "tree_size",
    "collision_checks",
    "cost",
    "optimal_cost",
    "ratio_to_optimal",
    "length_cells",
    "length_m",
    "length_rad",
    "cusps",
    "outcome",
    "stuck_at",
    "min_clearance",
    "path_cells",
    "path_m",
    "path_rad",
];

/// Writes a count-like f64 as an integer when it is one (nodes, iterations), so that run
/// rows read `1234` and summaries `1234.5`.
fn number<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.fract() == 0.0 && v.abs() < 2f64.powi(53) { s.serialize_i64(*v as i64) } else { s.serialize_f64(*v) }
}

#[allow(clippy::ref_option, reason = "the signature serde's serialize_with asks for")]
fn opt_number<S: serde::Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(x) => number(x, s),
        None => s.serialize_none(),
    }
}

/// A path, with integral coordinates (cells) written as integers.
#[allow(clippy::ref_option, reason = "the signature serde's serialize_with asks for")]
fn opt_points<S: serde::Serializer>(v: &Option<Vec<Vec<f64>>>, s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq as _;
    struct Point<'a>(&'a [f64]);
    impl Serialize for Point<'_> {
        fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut seq = s.serialize_seq(Some(self.0.len()))?;
            for c in self.0 {
                seq.serialize_element(&Coordinate(*c))?;
            }
            seq.end()
        }
    }
    struct Coordinate(f64);
    impl Serialize for Coordinate {
        fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            number(&self.0, s)
        }
    }
    match v {
        None => s.serialize_none(),
        Some(path) => {
            let mut seq = s.serialize_seq(Some(path.len()))?;
            for p in path {
                seq.serialize_element(&Point(p))?;
            }
            seq.end()
        }
    }
}

/// The output formats of every command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Aligned text tables: per query the runs, then the summaries.
    Table,
    /// One JSON object per record (run and summary rows).
    Jsonl,
    /// CSV with a header of every field; null is an empty cell.
    Csv,
    /// OMPL's benchmark log (`ompl::tools::Benchmark`), which `ompl_benchmark_statistics`
    /// and Planner Arena read: the run records, each (query, run) one OMPL run.
    OmplLog,
}

/// The records as JSON values with the keys of [`FIELDS`].
fn values(records: &[Record]) -> Result<Vec<serde_json::Map<String, serde_json::Value>>, serde_json::Error> {
    records
        .iter()
        .map(|r| match serde_json::to_value(r)? {
            serde_json::Value::Object(o) => Ok(o),
            _ => unreachable!("a struct serialises to an object"),
        })
        .collect()
}

/// JSON lines: one object per record, every field present (null when unknown).
///
/// # Errors
/// Only a non-finite number, which serde_json refuses (pp never reports one).
///
/// ```
/// let text = pp_cli::record::to_jsonl(&[pp_cli::record::Record::default()]).unwrap();
/// assert_eq!(text.lines().count(), 1);
/// ```
pub fn to_jsonl(records: &[Record]) -> Result<String, serde_json::Error> {
    let mut s = String::new();
    for r in records {
        s.push_str(&serde_json::to_string(r)?);
        s.push('\n');
    }
    Ok(s)
}

/// A CSV cell: empty for null, JSON text (quoted) for arrays, quoted when needed.
fn csv_cell(v: &serde_json::Value) -> String {
    let text = match v {
        serde_json::Value::Null => return String::new(),
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    if text.contains([',', '"', '\n', '\r']) { format!("\"{}\"", text.replace('"', "\"\"")) } else { text }
}

/// CSV (RFC 4180): the header [`FIELDS`], then one line per record; null is an empty
/// cell, paths are JSON arrays in a quoted cell.
///
/// # Errors
/// As [`to_jsonl`].
///
/// ```
/// let r = pp_cli::record::Record { path_cells: Some(vec![vec![0.0, 0.0], vec![1.0, 1.0]]), ..Default::default() };
/// let csv = pp_cli::record::to_csv(&[r]).unwrap();
/// assert!(csv.lines().nth(1).unwrap().contains("\"[[0,0],[1,1]]\""));
/// ```
pub fn to_csv(records: &[Record]) -> Result<String, serde_json::Error> {
    let mut s = csv_header();
    for r in records {
        s.push_str(&csv_line(r)?);
    }
    Ok(s)
}

/// The CSV header line ([`FIELDS`] and a newline), for writers that stream records.
///
/// ```
/// assert!(pp_cli::record::csv_header().starts_with("kind,statistic,scenario,"));
/// ```
#[must_use]
pub fn csv_header() -> String {
    format!("{}\n", FIELDS.join(","))
}

/// One record as a CSV line (with its newline), under [`csv_header`].
///
/// # Errors
/// As [`to_jsonl`].
///
/// ```
/// let line = pp_cli::record::csv_line(&pp_cli::record::Record::default()).unwrap();
/// assert_eq!(line.matches(',').count(), pp_cli::record::FIELDS.len() - 1);
/// ```
pub fn csv_line(record: &Record) -> Result<String, serde_json::Error> {
    let o = values(std::slice::from_ref(record))?.pop().unwrap_or_default();
    let cells: Vec<String> = FIELDS.iter().map(|f| csv_cell(&o[*f])).collect();
    Ok(format!("{}\n", cells.join(",")))
}

/// The columns of a table: always shown, or shown when some row has a value.
const RUN_COLUMNS: [(&str, bool); 15] = [
    ("algorithm", true),
    ("run", false),
    ("seed", false),
    ("solved", true),
    ("time_us", true),
    ("first_solution_us", false),
    ("nodes_explored", true),
    ("nodes_in_path", true),
    ("length_cells", false),
    ("length_m", false),
    ("length_rad", false),
    ("cusps", false),
    ("ratio_to_optimal", false),
    ("outcome", false),
    ("min_clearance", false),
];

/// A table cell: `-` for null; times to 0.1 µs, lengths to 1e-3 (metres 1e-4), ratios
/// to 1e-4, counts as integers (summaries to 0.1).
fn table_cell(field: &str, v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => "-".to_owned(),
        serde_json::Value::Bool(b) => if *b { "yes" } else { "no" }.to_owned(),
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            match field {
                "time_us" | "first_solution_us" => format!("{x:.1}"),
                "length_cells" | "length_rad" | "min_clearance" => format!("{x:.3}"),
                "length_m" | "ratio_to_optimal" | "solved_fraction" => format!("{x:.4}"),
                _ if n.is_i64() || n.is_u64() => n.to_string(),
                _ => format!("{x:.1}"),
            }
        }
        other => other.to_string(),
    }
}

fn write_aligned(out: &mut String, header: &[&str], rows: &[Vec<String>]) {
    let widths: Vec<usize> = (0..header.len())
        .map(|c| rows.iter().map(|r| r[c].chars().count()).chain([header[c].len()]).max().unwrap_or(0))
        .collect();
    let mut line = |cells: &mut dyn Iterator<Item = &str>| {
        let mut l = String::new();
        for (c, cell) in cells.enumerate() {
            let w = widths[c];
            if c == 0 {
                let _ = write!(l, "{cell:<w$}");
            } else {
                let _ = write!(l, "  {cell:>w$}");
            }
        }
        out.push_str(l.trim_end());
        out.push('\n');
    };
    line(&mut header.iter().copied());
    for r in rows {
        line(&mut r.iter().map(String::as_str));
    }
}

/// The header and cells of one table of records (run rows, or summaries when `summary`):
/// the paper's columns, plus the optional ones some record has a value for. Headers are
/// record field names. For text tables, Markdown and HTML alike.
#[must_use]
pub fn table_rows(records: &[&Record], summary: bool) -> (Vec<&'static str>, Vec<Vec<String>>) {
    let objects = values_of(records);
    let mut header: Vec<&'static str> = Vec::new();
    for (field, always) in RUN_COLUMNS {
        let (field, always) = match (summary, field) {
            (true, "run" | "seed") => continue,
            (true, "solved") => ("solved_fraction", true),
            _ => (field, always),
        };
        if always || objects.iter().any(|o| !o[field].is_null()) {
            header.push(field);
        }
        if summary && field == "algorithm" {
            header.extend(["statistic", "n_runs"]);
        }
    }
    let rows = objects.iter().map(|o| header.iter().map(|f| table_cell(f, &o[*f])).collect()).collect();
    (header, rows)
}

/// The records as JSON objects (every record serialises: non-finite numbers become null).
fn values_of(records: &[&Record]) -> Vec<serde_json::Map<String, serde_json::Value>> {
    records
        .iter()
        .map(|r| match serde_json::to_value(r) {
            Ok(serde_json::Value::Object(o)) => o,
            _ => serde_json::Map::new(),
        })
        .collect()
}

fn table_of(out: &mut String, records: &[&Record], summary: bool) {
    let (header, rows) = table_rows(records, summary);
    write_aligned(out, &header, &rows);
}

/// The aligned tables comparison papers print (time, nodes explored, nodes in path, path
/// length, ratio to the optimum, solved), headed by the record's own field names: per
/// query its runs and their summaries, then the summaries over the whole scenario.
///
/// # Errors
/// As [`to_jsonl`].
///
/// ```
/// use pp_cli::record::Record;
/// let r = Record { scenario: "s".into(), algorithm: "astar".into(), query: Some(0), run: Some(0), seed: Some(0), solved: Some(true), length_cells: Some(2.5), ..Default::default() };
/// let t = pp_cli::record::to_table(&[r]).unwrap();
/// assert!(t.contains("length_cells") && t.contains("2.500"));
/// ```
pub fn to_table(records: &[Record]) -> Result<String, serde_json::Error> {
    values(records)?; // the same error as the other formats, before any text
    let mut out = String::new();
    for (title, runs, summaries) in sections(records) {
        let _ = writeln!(out, "{title}");
        if !runs.is_empty() {
            table_of(&mut out, &runs, false);
        }
        if !summaries.is_empty() {
            if !runs.is_empty() {
                let _ = writeln!(out, "summaries over the runs");
            }
            table_of(&mut out, &summaries, true);
        }
        out.push('\n');
    }
    Ok(out)
}

/// A section of a table: its title, its run records and its summary records.
pub type Section<'a> = (String, Vec<&'a Record>, Vec<&'a Record>);

/// The sections of the tables: one per query (`SCENARIO — query Q (optimal cost C)`: its
/// runs and their summaries), then `SCENARIO — summaries over every query and run`.
#[must_use]
pub fn sections(records: &[Record]) -> Vec<Section<'_>> {
    let mut queries: Vec<usize> = records.iter().filter_map(|r| r.query).collect();
    queries.sort_unstable();
    queries.dedup();
    let mut out = Vec::new();
    for q in queries {
        let of =
            |kind: Kind| -> Vec<&Record> { records.iter().filter(|r| r.query == Some(q) && r.kind == kind).collect() };
        let first = records.iter().find(|r| r.query == Some(q));
        let scenario = first.map_or("", |r| r.scenario.as_str());
        let optimum =
            first.and_then(|r| r.optimal_cost).map_or_else(String::new, |o| format!(" (optimal cost {o:.3})"));
        out.push((format!("{scenario} — query {q}{optimum}"), of(Kind::Run), of(Kind::Summary)));
    }
    let overall: Vec<&Record> = records.iter().filter(|r| r.query.is_none()).collect();
    if let Some(first) = overall.first() {
        out.push((format!("{} — summaries over every query and run", first.scenario), Vec::new(), overall));
    }
    out
}

/// Renders records in a format.
///
/// # Errors
/// As [`to_jsonl`].
///
/// ```
/// use pp_cli::record::{Format, Record, render};
/// assert!(render(&[Record::default()], Format::Jsonl).unwrap().starts_with("{\"kind\":\"run\""));
/// ```
pub fn render(records: &[Record], format: Format) -> Result<String, serde_json::Error> {
    match format {
        Format::Table => to_table(records),
        Format::Jsonl => to_jsonl(records),
        Format::Csv => to_csv(records),
        Format::OmplLog => Ok(to_ompl_log(records)),
    }
}

/// The median of values (mean of the two middle ones for an even count); `None` if empty.
///
/// ```
/// assert_eq!(pp_cli::record::median(&[3.0, 1.0, 2.0, 10.0]), Some(2.5));
/// assert_eq!(pp_cli::record::median(&[]), None);
/// ```
#[must_use]
pub fn median(values: &[f64]) -> Option<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ => Some(f64::midpoint(v[n / 2 - 1], v[n / 2])),
    }
}

/// The mean of values; `None` if empty.
///
/// ```
/// assert_eq!(pp_cli::record::mean(&[1.0, 2.0, 6.0]), Some(3.0));
/// ```
#[must_use]
pub fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// The `median` and `mean` summary records of a group of run records (one planner on one
/// query when `query` is given, on every query when it is `None`). Each numeric field is
/// that statistic over the runs where it is not null (so path fields over the solved
/// runs), null when it is null in every run; `solved_fraction` is the solved runs over all.
///
/// ```
/// use pp_cli::record::{Record, Statistic, summaries};
/// let run = |t: f64, solved: bool| Record { time_us: t, solved: Some(solved), solved_fraction: if solved { 1.0 } else { 0.0 }, length_cells: solved.then_some(4.0), ..Record::default() };
/// let s = summaries(&[run(1.0, true), run(2.0, false), run(9.0, true)], Some(0));
/// assert_eq!((s[0].statistic, s[0].time_us, s[0].n_runs), (Some(Statistic::Median), 2.0, 3));
/// assert_eq!((s[1].time_us, s[1].length_cells, s[1].solved), (4.0, Some(4.0), None));
/// assert!((s[1].solved_fraction - 2.0 / 3.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn summaries(runs: &[Record], query: Option<usize>) -> Vec<Record> {
    let Some(first) = runs.first() else { return Vec::new() };
    [Statistic::Median, Statistic::Mean]
        .into_iter()
        .map(|statistic| {
            let f = |values: Vec<f64>| match statistic {
                Statistic::Median => median(&values),
                Statistic::Mean => mean(&values),
            };
            let all = |get: fn(&Record) -> f64| f(runs.iter().map(get).collect()).unwrap_or(0.0);
            let some = |get: fn(&Record) -> Option<f64>| f(runs.iter().filter_map(get).collect());
            Record {
                kind: Kind::Summary,
                statistic: Some(statistic),
                scenario: first.scenario.clone(),
                space: first.space.clone(),
                algorithm: first.algorithm.clone(),
                query,
                run: None,
                seed: None,
                n_runs: runs.iter().map(|r| r.n_runs).sum(),
                solved: None,
                solved_fraction: runs.iter().filter(|r| r.solved == Some(true)).count() as f64 / runs.len() as f64,
                time_us: all(|r| r.time_us),
                first_solution_us: some(|r| r.first_solution_us),
                nodes_explored: all(|r| r.nodes_explored),
                nodes_in_path: some(|r| r.nodes_in_path),
                iterations: some(|r| r.iterations),
                tree_size: some(|r| r.tree_size),
                collision_checks: some(|r| r.collision_checks),
                cost: some(|r| r.cost),
                optimal_cost: some(|r| r.optimal_cost),
                ratio_to_optimal: some(|r| r.ratio_to_optimal),
                length_cells: some(|r| r.length_cells),
                length_m: some(|r| r.length_m),
                length_rad: some(|r| r.length_rad),
                cusps: some(|r| r.cusps),
                outcome: None,
                stuck_at: None,
                min_clearance: some(|r| r.min_clearance),
                path_cells: None,
                path_m: None,
                path_rad: None,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<Record> {
        let run = |q: usize, run: u64, solved: bool| Record {
            scenario: "tiny".into(),
            space: "grid".into(),
            algorithm: "astar".into(),
            query: Some(q),
            run: Some(run),
            seed: Some(run),
            solved: Some(solved),
            solved_fraction: f64::from(u8::from(solved)),
            time_us: 10.0 + run as f64,
            nodes_explored: 7.0,
            nodes_in_path: solved.then_some(3.0),
            cost: solved.then_some(2.0),
            length_cells: solved.then_some(2.0),
            path_cells: solved.then(|| vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![2.0, 0.0]]),
            ..Record::default()
        };
        let runs = vec![run(0, 0, true), run(0, 1, false)];
        let mut all = runs.clone();
        all.extend(summaries(&runs, Some(0)));
        all.extend(summaries(&runs, None));
        all
    }

    #[test]
    fn every_field_is_in_fields_in_order_and_null_is_null_everywhere() {
        let records = sample();
        let jsonl = to_jsonl(&records).unwrap();
        for line in jsonl.lines() {
            let o: serde_json::Map<String, serde_json::Value> = serde_json::from_str(line).unwrap();
            let mut keys: Vec<&str> = o.keys().map(String::as_str).collect();
            let mut want = FIELDS.to_vec();
            keys.sort_unstable();
            want.sort_unstable();
            assert_eq!(keys, want);
        }
        // The unsolved run: null in JSON, empty in CSV, `-` in the table.
        let unsolved: serde_json::Value = serde_json::from_str(jsonl.lines().nth(1).unwrap()).unwrap();
        assert!(unsolved["length_cells"].is_null() && unsolved["cost"].is_null());
        assert_eq!(unsolved["solved"], false);
        assert_eq!(unsolved["nodes_explored"], 7, "counts are integers on run rows");
        let csv = to_csv(&records).unwrap();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        assert_eq!(header, FIELDS);
        let col = |name: &str| FIELDS.iter().position(|f| *f == name).unwrap();
        let row: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
        assert_eq!(row.len(), FIELDS.len(), "no path, so no quoted commas: {row:?}");
        assert_eq!((row[col("length_cells")], row[col("solved")], row[col("cost")]), ("", "false", ""));
        // Records read back from JSON are the records written.
        let back: Vec<Record> = jsonl.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(back, records);
    }

    #[test]
    fn summaries_hold_the_statistic_of_each_field() {
        let s = sample();
        let (median, mean) = (&s[2], &s[3]);
        assert_eq!(
            (median.kind, median.statistic, median.query, median.n_runs),
            (Kind::Summary, Some(Statistic::Median), Some(0), 2)
        );
        assert_eq!(median.time_us, 10.5);
        assert_eq!((mean.time_us, mean.solved_fraction, mean.length_cells), (10.5, 0.5, Some(2.0)));
        assert_eq!((mean.run, mean.seed, mean.solved, &mean.path_cells), (None, None, None, &None));
        assert_eq!(s[4].query, None);
        let table = to_table(&s).unwrap();
        assert!(table.starts_with("tiny — query 0\n"), "{table}");
        assert!(table.contains("summaries over every query and run"), "{table}");
        let header = table.lines().nth(1).unwrap();
        for h in header.split_whitespace() {
            assert!(FIELDS.contains(&h), "{h} is not a field");
        }
        assert!(header.contains("length_cells") && !header.contains("length_m"), "{header}");
        assert!(table.lines().any(|l| l.starts_with("astar") && l.contains("median")), "{table}");
    }
}
