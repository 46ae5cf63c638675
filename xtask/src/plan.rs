//! `cargo xtask plan SCENARIO --algorithm NAME`: run planners on a scenario of any space
//! (grid, voxel, continuous 2D and 3D, planar arm) and print one record per query and run.
//!
//! Loading and validation are [`pp_facade::Scenario::load`]'s, planning is
//! [`pp_facade::run`]'s; this module turns the reports into records and prints them.
//!
//! Every record has the fields `algorithm`, `query`, `seed`, `solved`, `cost` (null when
//! unsolved), `iterations`, `tree_size`, `collision_checks` (null when the planner does not
//! count them), `time_us`, `first_solution_us` (null if none) and `path`; reactive planners
//! add `outcome` (`reached` | `stuck` | `step-limit`), `stuck_at` (null or `[x, y]`) and
//! `min_clearance` (null when there is no obstacle). Bad input is a [`FacadeError`] naming
//! the file and line; the command then exits with status 2.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use anyhow::bail;
use pp_facade::{FacadeError, Report, RunOptions, Scenario};

/// Options of `plan`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (TOML), see docs/scenarios.md.
    pub scenario: PathBuf,
    /// Planner to run (repeatable): any registered planner that applies to the scenario
    /// (`rrt`, `rrt-connect`, `bit-star`, `visibility-graph`, `potential-field`, `astar`, ...).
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
    /// Sampling planners: iterations; reactive planners: steps; graph searches (and the
    /// visibility graph): nodes expanded.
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

/// Reads a scenario of any space.
///
/// # Errors
/// [`FacadeError`] naming the file and line.
pub fn load(path: &std::path::Path) -> Result<Scenario, FacadeError> {
    Scenario::load(path)
}

/// A value of the report's stats as an integer counter.
fn stat(report: &Report, key: &str) -> Option<u64> {
    report.stats.get(key).map(|&v| v as u64)
}

fn record(name: &str, seed: u64, report: &Report) -> Record {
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

/// Runs every algorithm on every query, `runs` times each (seed = `seed` + r), query-major.
///
/// # Errors
/// An unknown or inapplicable algorithm, parameters for no planner, bad parameters (naming
/// their line), a planner rejecting its input, `runs` = 0 or a seed overflow.
pub fn plan(
    scenario: &Scenario,
    algorithms: &[String],
    seed: u64,
    runs: u64,
    overrides: &BTreeMap<String, toml::Table>,
) -> anyhow::Result<Vec<Record>> {
    if runs == 0 {
        bail!("--runs must be at least 1");
    }
    if seed.checked_add(runs - 1).is_none() {
        bail!("--seed {seed} + --runs {runs} overflows u64");
    }
    for name in overrides.keys() {
        pp_facade::planner(name).map_err(|e| anyhow::anyhow!("--param {name}.*: {e}"))?;
    }
    for a in algorithms {
        if !pp_facade::planner(a)?.applies(&scenario.space) {
            let applicable: Vec<&str> =
                pp_facade::planners().iter().filter(|p| p.applies(&scenario.space)).map(|p| p.name).collect();
            return Err(FacadeError::NotApplicable {
                algorithm: a.clone(),
                kind: scenario.space.kind(),
                applicable: applicable.join(", "),
            }
            .into());
        }
    }
    let mut records = Vec::new();
    for query in 0..scenario.space.n_queries() {
        for a in algorithms {
            for r in 0..runs {
                let options = RunOptions { seed: seed + r, params: overrides.clone(), ..RunOptions::default() };
                let report = pp_facade::run(scenario, query, a, &options)?;
                records.push(record(a, seed + r, &report));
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
pub fn render_table(scenario: &Scenario, records: &[Record]) -> String {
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
    for query in 0..scenario.space.n_queries() {
        let title = match scenario.spec.queries.get(query) {
            Some(q) => format!("{} — query {query}: {} -> {}", scenario.name, fmt_point(&q.start), fmt_point(&q.goal)),
            None => format!("{} — query {query}", scenario.name),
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
/// Bad input (exit status 2 from `main`), or a write failure.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    let overrides = crate::compare::parse_params(&args.params)?;
    let scenario = load(&args.scenario)?;
    let records = plan(&scenario, &args.algorithms, args.seed, args.runs, &overrides)?;
    let text = match args.format {
        Format::Table => render_table(&scenario, &records),
        Format::Jsonl => render_jsonl(&records)?,
    };
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(std::process::ExitCode::SUCCESS)
}

#[cfg(test)]
#[path = "plan_tests.rs"]
mod tests;
