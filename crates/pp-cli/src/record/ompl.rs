//! Records as OMPL's benchmark log ([`crate::ompl_log`]), for `--format ompl-log`.
//!
//! OMPL's log holds one problem and, per planner, its runs. A pp scenario may hold several
//! queries, so every (query, run) of a planner is one OMPL run, with the query index in a
//! `query index` run property (column `query_index`): Planner Arena and `ompl_benchmark_statistics` keep it as a column to
//! filter or group on. Only run records are written (summaries are what those tools compute).
//!
//! | record field | OMPL run property |
//! |---|---|
//! | `time_us` | `time` (seconds) |
//! | `solved` | `solved`, and `status` (exact solution / timeout) |
//! | `cost` | `solution length` |
//! | `tree_size`, else `nodes_explored` | `graph states` |
//! | `iterations`, `collision_checks`, `seed` | the properties of the same names |
//! | `query` (as `query index`), `nodes_explored`, `nodes_in_path`, `first_solution_us` (s), `length_cells`, `length_m`, `length_rad`, `ratio_to_optimal` | extra `REAL` properties |

use std::collections::BTreeMap;
use std::time::SystemTime;

use super::{Kind, Record};
use crate::ompl_log::{Experiment, PlannerLog, RunLog, utc_start_time, write};

/// Converts a count held as `f64` to the integer OMPL declares it as.
fn count(v: f64) -> Option<u64> {
    // Counts are whole, non-negative and far below 2^53; anything else is not a count.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    (v.is_finite() && v >= 0.0).then(|| v.round() as u64)
}

/// The run of `r` as OMPL writes it.
fn run_log(r: &Record) -> RunLog {
    let mut extra = BTreeMap::new();
    let mut put = |name: &str, v: Option<f64>| {
        if let Some(v) = v.filter(|v| v.is_finite()) {
            extra.insert(name.to_owned(), v);
        }
    };
    #[allow(clippy::cast_precision_loss)] // query indices are small
    put("query index", r.query.map(|q| q as f64));
    put("nodes explored", Some(r.nodes_explored));
    put("nodes in path", r.nodes_in_path);
    put("time to first solution", r.first_solution_us.map(|t| t / 1e6));
    put("length cells", r.length_cells);
    put("length m", r.length_m);
    put("length rad", r.length_rad);
    put("ratio to optimal", r.ratio_to_optimal);
    let solved = r.solved.unwrap_or(false);
    RunLog {
        seed: r.seed.unwrap_or(0),
        time_s: r.time_us / 1e6,
        solved,
        approximate: false,
        length: if solved { r.cost } else { None },
        graph_states: r.tree_size.or(Some(r.nodes_explored)).and_then(count),
        iterations: r.iterations.and_then(count),
        collision_checks: r.collision_checks.and_then(count),
        extra,
    }
}

/// The host name, as OMPL writes it (`UNKNOWN` when it cannot be read).
fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::env::var("HOSTNAME"))
        .map(|h| h.trim().to_owned())
        .unwrap_or_default()
}

/// The run records of `records` as one OMPL benchmark log: planners in the order they first
/// appear, their runs in record order. Summary records are left out.
///
/// ```
/// use pp_cli::record::{Record, to_ompl_log};
/// let run = |q, seed, solved| Record {
///     scenario: "city".into(), algorithm: "rrt".into(), query: Some(q), seed: Some(seed),
///     solved: Some(solved), time_us: 1500.0, cost: solved.then_some(12.5), ..Record::default()
/// };
/// let text = to_ompl_log(&[run(0, 7, true), run(1, 8, false)]);
/// let log = pp_cli::ompl_log::parse(&text).unwrap();
/// assert_eq!(log.planners.len(), 1);
/// assert_eq!(log.planners[0].name, "geometric_rrt");
/// assert_eq!(log.planners[0].runs.len(), 2);
/// ```
#[must_use]
pub fn to_ompl_log(records: &[Record]) -> String {
    let runs: Vec<&Record> = records.iter().filter(|r| r.kind == Kind::Run).collect();
    let mut planners: Vec<PlannerLog> = Vec::new();
    for r in &runs {
        let log = run_log(r);
        match planners.iter_mut().find(|p| p.name == r.algorithm) {
            Some(p) => p.runs.push(log),
            None => planners.push(PlannerLog { name: r.algorithm.clone(), params: Vec::new(), runs: vec![log] }),
        }
    }
    let scenario = runs.first().map_or_else(String::new, |r| r.scenario.clone());
    let space = runs.first().map_or_else(String::new, |r| r.space.clone());
    let queries = {
        let mut q: Vec<usize> = runs.iter().filter_map(|r| r.query).collect();
        q.sort_unstable();
        q.dedup();
        q.len()
    };
    let experiment = Experiment {
        name: scenario.clone(),
        host: host(),
        seed: runs.iter().filter_map(|r| r.seed).min().unwrap_or(0),
        time_limit_s: f64::INFINITY,
        memory_limit_mb: f64::INFINITY,
        run_count: planners.iter().map(|p| p.runs.len()).max().unwrap_or(0),
        total_time_s: runs.iter().map(|r| r.time_us).sum::<f64>() / 1e6,
        start_time: utc_start_time(SystemTime::now()),
        setup: format!(
            "pp scenario {scenario} ({space} space), {queries} queries; each OMPL run is one (query, run) of pp, its query index in the `query index` property"
        ),
        planners,
    };
    write(&experiment)
}
