//! Running planners over a scenario's queries, `repeat` seeded runs each, and turning the
//! reports into [`Record`]s: what `pp plan`, `pp compare`, `cargo xtask compare` and
//! `cargo xtask plan` all do.
//!
//! Run `r` of a planner on a query uses seed `seed + r`. The reference optimum of a query
//! is the cost the first optimal planner that applies finds (from its first run when it is
//! the first planner run, else from a separate unrecorded run before the query's runs, so
//! that every record can be printed as it is produced); it gives `ratio_to_optimal`, for the
//! runs whose cost is in the optimum's measure ([`in_grid_cost_measure`]).
//!
//! ```
//! use std::path::Path;
//! let text = "[map]\nascii_inline = \"....\\n.##.\\n....\\n\"\n[[query]]\nstart = [0, 0]\ngoal = [3, 2]\n";
//! let scenario = pp_facade::Scenario::parse(text, Path::new("tiny.toml")).unwrap();
//! let names = vec!["astar".to_owned(), "greedy".to_owned()];
//! let c = pp_cli::compare::compare(&scenario, &names, &Default::default(), 3, |_, _| {}).unwrap();
//! assert_eq!(c.rows.len(), 2 * 3);
//! let records = c.records();
//! assert_eq!(records.iter().filter(|r| r.kind == pp_cli::record::Kind::Run).count(), 6);
//! assert_eq!(records[0].ratio_to_optimal, Some(1.0));
//! ```

use std::collections::BTreeMap;

use anyhow::Context as _;
use pp_facade::{FacadeError, Report, RunOptions, Scenario, Space};

use crate::record::{Kind, Record};

/// One run: a report, its run index and seed, and its ratio to the query's optimum.
#[derive(Debug, Clone)]
pub struct Row {
    /// The planner's report.
    pub report: Report,
    /// Index of the run among the repeats (0-based).
    pub run: u64,
    /// The seed it ran with.
    pub seed: u64,
    /// Cost divided by the query's optimal cost (`None` when unsolved or no optimum is
    /// known; 1 when both are 0).
    pub ratio_to_optimal: Option<f64>,
}

/// The runs of a comparison.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Scenario name.
    pub scenario: String,
    /// The space's kind ([`Space::kind`]).
    pub space: &'static str,
    /// Whether the space is a car in a continuous `[world]` (its paths are in the world's
    /// units, metres, rather than in cells of a map).
    pub car_in_world: bool,
    /// Planners in the order run.
    pub planners: Vec<String>,
    /// The optimal cost per query, from an optimal planner (`None` if none applies).
    pub optimal: Vec<Option<f64>>,
    /// Runs per planner and query.
    pub repeat: u64,
    /// Rows: query-major, then planner, then run.
    pub rows: Vec<Row>,
}

/// Parses `NAME.KEY=VALUE` parameters (VALUE in TOML, or a bare string) into per-planner
/// tables.
///
/// # Errors
/// When a parameter is not of that form.
///
/// ```
/// let p = pp_cli::compare::parse_params(&["weighted-astar.weight=3".to_owned()]).unwrap();
/// assert_eq!(p["weighted-astar"]["weight"].as_integer(), Some(3));
/// assert!(pp_cli::compare::parse_params(&["nodot=3".to_owned()]).is_err());
/// ```
pub fn parse_params(items: &[String]) -> anyhow::Result<BTreeMap<String, toml::Table>> {
    let mut out: BTreeMap<String, toml::Table> = BTreeMap::new();
    for item in items {
        let (lhs, value) =
            item.split_once('=').with_context(|| format!("--param {item:?}: expected NAME.KEY=VALUE"))?;
        let (name, key) = lhs.split_once('.').with_context(|| format!("--param {item:?}: expected NAME.KEY=VALUE"))?;
        let parsed: toml::Table = toml::from_str(&format!("v = {value}"))
            .or_else(|_| toml::from_str(&format!("v = {value:?}")))
            .with_context(|| format!("--param {item:?}: VALUE is not a TOML value"))?;
        let v = parsed.get("v").cloned().context("parsed parameter")?;
        out.entry(name.to_owned()).or_default().insert(key.to_owned(), v);
    }
    Ok(out)
}

/// The planners to run: the names given (each checked to exist and apply), or every
/// registered planner that applies.
///
/// # Errors
/// [`FacadeError::UnknownAlgorithm`] or [`FacadeError::NotApplicable`] (listing those that
/// apply).
///
/// ```
/// let s = pp_facade::Scenario::parse("[map]\nascii_inline = \"..\"\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n", "a.toml".as_ref()).unwrap();
/// assert!(pp_cli::compare::planner_names(&s, &[]).unwrap().contains(&"astar".to_owned()));
/// assert!(pp_cli::compare::planner_names(&s, &["rrt-star-x".to_owned()]).is_err());
/// ```
pub fn planner_names(scenario: &Scenario, names: &[String]) -> Result<Vec<String>, FacadeError> {
    let all = pp_facade::planners();
    if names.is_empty() {
        return Ok(all.iter().filter(|p| p.applies(&scenario.space)).map(|p| p.name.to_owned()).collect());
    }
    for n in names {
        pp_facade::planner(n)?.check(&scenario.space)?;
    }
    Ok(names.to_vec())
}

/// Runs `planner_names` (every applicable planner when empty) on every query, `repeat`
/// times each with seeds `options.seed + r`; `progress(done, total)` is told after each
/// run. Only run 0 records its exploration (when `options.record`), for the pictures.
///
/// # Errors
/// Unknown or inapplicable planners, parameters for no planner or with bad values, a
/// planner rejecting its input, `repeat` = 0 or a seed overflow.
///
/// ```
/// let text = "[world]\nbounds = [0, 0, 10, 10]\n[[query]]\nstart = [1, 1]\ngoal = [9, 9]\n";
/// let s = pp_facade::Scenario::parse(text, "open.toml".as_ref()).unwrap();
/// let options = pp_facade::RunOptions { seed: 4, ..Default::default() };
/// let c = pp_cli::compare::compare(&s, &["rrt-connect".to_owned()], &options, 2, |_, _| {}).unwrap();
/// assert_eq!(c.rows.iter().map(|r| (r.run, r.seed)).collect::<Vec<_>>(), [(0, 4), (1, 5)]);
/// // The visibility graph is the reference optimum in the plane: the straight line here.
/// assert!((c.optimal[0].unwrap() - 8.0 * 2f64.sqrt()).abs() < 1e-9);
/// assert!(pp_cli::compare::compare(&s, &[], &options, 0, |_, _| {}).is_err());
/// ```
pub fn compare(
    scenario: &Scenario,
    planner_names: &[String],
    options: &RunOptions,
    repeat: u64,
    progress: impl FnMut(usize, usize),
) -> anyhow::Result<Comparison> {
    compare_streaming(scenario, planner_names, options, repeat, progress, |_| Ok(()))
}

/// The most runs (queries × planners × repeats) one comparison makes: each keeps its record
/// in memory for the tables and summaries, so a huge `--repeat` is refused before the first
/// run instead of exhausting memory.
///
/// ```
/// let text = "[map]\nascii_inline = \"..\"\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n";
/// let s = pp_facade::Scenario::parse(text, "t.toml".as_ref()).unwrap();
/// let e = pp_cli::compare::compare(&s, &["bfs".to_owned()], &Default::default(), pp_cli::compare::MAX_RUNS + 1, |_, _| {});
/// assert!(e.unwrap_err().to_string().contains("MAX_RUNS"));
/// ```
pub const MAX_RUNS: u64 = 1_000_000;

/// [`compare`], handing each record to `sink` as soon as it is known, in the order of
/// [`Comparison::records`]: each run's record right after the run, a query's summaries after
/// its last run, the scenario's summaries at the end. So that a run's `ratio_to_optimal` is
/// known when it is printed, the query's optimum is computed before its first run (by a
/// separate unrecorded run of the reference planner, unless that planner runs first).
///
/// # Errors
/// As [`compare`], and `sink`'s errors (which stop the comparison).
///
/// ```
/// let text = "[map]\nascii_inline = \"...\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 0]\n";
/// let s = pp_facade::Scenario::parse(text, "t.toml".as_ref()).unwrap();
/// let (mut seen, names) = (Vec::new(), ["bfs".to_owned(), "dijkstra".to_owned()]);
/// let c = pp_cli::compare::compare_streaming(&s, &names, &Default::default(), 2, |_, _| {}, |r| {
///     seen.push(r.clone());
///     Ok(())
/// }).unwrap();
/// assert_eq!(seen, c.records());
/// assert_eq!(seen[0].ratio_to_optimal, Some(1.0)); // bfs runs first, the optimum is known
/// ```
pub fn compare_streaming(
    scenario: &Scenario,
    planner_names: &[String],
    options: &RunOptions,
    repeat: u64,
    mut progress: impl FnMut(usize, usize),
    mut sink: impl FnMut(&Record) -> anyhow::Result<()>,
) -> anyhow::Result<Comparison> {
    if repeat == 0 {
        anyhow::bail!("--repeat must be at least 1");
    }
    if options.seed.checked_add(repeat - 1).is_none() {
        anyhow::bail!("--seed {} + --repeat {repeat} overflows u64", options.seed);
    }
    for name in options.params.keys() {
        pp_facade::planner(name).map_err(|e| anyhow::anyhow!("--param {name}.*: {e}"))?;
    }
    // Every parameter given, for the planners run or not, before anything runs.
    pp_facade::check_params(scenario, options)?;
    let names = self::planner_names(scenario, planner_names)?;
    let all = pp_facade::planners();
    let reference = all.iter().find(|p| p.optimal && p.applies(&scenario.space)).map(|p| p.name);
    let reference_first = reference.is_some() && names.first().map(String::as_str) == reference;
    let nq = scenario.space.n_queries();
    // Every run's record is kept (tables, summaries, reports): bounded before anything runs.
    let total = (nq as u64).saturating_mul(names.len() as u64).saturating_mul(repeat);
    if MAX_RUNS < total {
        anyhow::bail!(
            "--repeat {repeat}: {nq} queries x {} planners x {repeat} runs = {total} runs, above the limit of \
             {MAX_RUNS} (MAX_RUNS)",
            names.len()
        );
    }
    let total = total as usize;
    let mut c = Comparison {
        scenario: scenario.name.clone(),
        space: scenario.space.kind(),
        car_in_world: matches!(&scenario.space, Space::Car(car) if matches!(car.world, pp_facade::CarWorld::World(_))),
        planners: names.clone(),
        optimal: Vec::with_capacity(nq),
        repeat,
        rows: Vec::with_capacity(total),
    };
    let mut run_records = Vec::with_capacity(total);
    for q in 0..nq {
        let first = c.rows.len();
        // On a grid with cell costs only a path of grid moves priced by those costs is in the
        // optimum's measure; a geometric length is never taken as the optimum.
        let optimum = |report: &pp_facade::Report| {
            (report.solved && in_grid_cost_measure(scenario, report)).then_some(report.path_length)
        };
        let opt = match reference {
            Some(r) if !reference_first => {
                let quiet = RunOptions { record: false, ..options.clone() };
                optimum(&pp_facade::run(scenario, q, r, &quiet)?)
            }
            _ => None,
        };
        c.optimal.push(opt);
        for name in &names {
            for run in 0..repeat {
                let seed = options.seed + run;
                let opts = RunOptions { seed, record: options.record && run == 0, params: options.params.clone() };
                let report = pp_facade::run(scenario, q, name, &opts)?;
                if reference_first && c.rows.len() == first {
                    c.optimal[q] = optimum(&report);
                }
                let ratio_to_optimal = ratio(scenario, &report, c.optimal[q]);
                let row = Row { report, run, seed, ratio_to_optimal };
                let record = c.record(&row);
                sink(&record)?;
                run_records.push(record);
                c.rows.push(row);
                progress(c.rows.len(), total);
            }
        }
        for record in c.query_summaries(&run_records[first..], q) {
            sink(&record)?;
        }
    }
    for record in c.scenario_summaries(&run_records) {
        sink(&record)?;
    }
    Ok(c)
}

/// A run's cost divided by the query's optimum: `None` when unsolved, when no optimum is
/// known or when the cost is not in the optimum's measure; 1 when both are 0.
fn ratio(scenario: &Scenario, report: &pp_facade::Report, opt: Option<f64>) -> Option<f64> {
    if !in_grid_cost_measure(scenario, report) {
        return None;
    }
    match (report.solved, opt) {
        (true, Some(o)) if 0.0 < o => Some(report.path_length / o),
        (true, Some(_)) => Some(1.0),
        _ => None,
    }
}

/// Whether a solved report's cost is in the measure of the query's optimum: always, except on
/// a 2D grid with cell costs, where the path must be a chain of grid moves (cells one king's
/// move apart) whose reported cost is the grid's price of those moves (each move's length
/// times the cost of the cell it enters), recomputed here.
///
/// ```
/// let text = "[map]\nascii_inline = \".9.\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 0]\n";
/// let s = pp_facade::Scenario::parse(text, "c.toml".as_ref()).unwrap();
/// let c = pp_cli::compare::compare(&s, &["dijkstra".to_owned(), "rrt-connect".to_owned()], &Default::default(), 1, |_, _| {}).unwrap();
/// assert_eq!(c.rows[0].ratio_to_optimal, Some(1.0));
/// assert!(pp_cli::compare::in_grid_cost_measure(&s, &c.rows[0].report));
/// // RRT-Connect's length of 2 cells is no cost on this map: no ratio to the optimum of 10.
/// assert_eq!((c.rows[1].report.solved, c.rows[1].ratio_to_optimal), (true, None));
/// ```
#[must_use]
pub fn in_grid_cost_measure(scenario: &Scenario, report: &pp_facade::Report) -> bool {
    let Space::Grid(g) = &scenario.space else { return true };
    if !g.grid.has_costs() || !report.solved {
        return true;
    }
    if report.frame != pp_facade::PathFrame::Cells {
        return false;
    }
    let mut cost = 0.0;
    for w in report.path.windows(2) {
        let (Some(a), Some(b)) = (cell_of(&w[0]), cell_of(&w[1])) else { return false };
        let (dx, dy) = ((b.0 - a.0).abs(), (b.1 - a.1).abs());
        let Some(entered) = g.grid.cell_at(b.0, b.1) else { return false };
        let length = match (dx, dy) {
            (1, 0) | (0, 1) => 1.0,
            (1, 1) => std::f64::consts::SQRT_2,
            _ => return false,
        };
        cost += length * f64::from(g.grid.cost(entered));
    }
    (cost - report.path_length).abs() <= 1e-9 * cost.max(1.0)
}

/// A path point as integer cell coordinates, if it is one.
fn cell_of(p: &[f64]) -> Option<(i64, i64)> {
    match *p {
        [x, y] if x.fract() == 0.0 && y.fract() == 0.0 && x.abs() < 2f64.powi(53) && y.abs() < 2f64.powi(53) => {
            Some((x as i64, y as i64))
        }
        _ => None,
    }
}

/// The Euclidean length of a polyline of any dimension.
fn polyline_length(path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| w[0].iter().zip(&w[1]).map(|(a, b)| (b - a).powi(2)).sum::<f64>().sqrt()).sum()
}

impl Comparison {
    /// The record of one row.
    ///
    /// ```
    /// let s = pp_facade::Scenario::parse("[map]\nascii_inline = \"...\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 0]\n", "t.toml".as_ref()).unwrap();
    /// let c = pp_cli::compare::compare(&s, &["bfs".to_owned()], &Default::default(), 1, |_, _| {}).unwrap();
    /// let r = c.record(&c.rows[0]);
    /// assert_eq!((r.space.as_str(), r.length_cells, r.length_m), ("grid", Some(2.0), None));
    /// assert_eq!(r.path_cells, Some(vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![2.0, 0.0]]));
    /// ```
    #[must_use]
    pub fn record(&self, row: &Row) -> Record {
        let r = &row.report;
        let family = pp_facade::planner(&r.algorithm).map_or("", |p| p.family);
        let stat = |key: &str| r.stats.get(key).copied();
        let path = (!r.path.is_empty()).then(|| r.path.clone());
        let solved = r.solved;
        let (mut path_cells, mut path_m, mut path_rad) = (None, None, None);
        let (mut length_cells, mut length_m, mut length_rad) = (None, None, None);
        match self.space {
            "continuous" | "continuous-3d" => {
                path_m = path;
                length_m = solved.then_some(r.path_length);
            }
            "planar-arm" => {
                path_rad = path;
                length_rad = solved.then_some(r.path_length);
            }
            // Car paths are poses `[x, y, θ]` along curves; their length is the curve's, not
            // the polyline's through (x, y, θ). On a map with a frame the points are also given
            // in metres.
            "car" if self.car_in_world => {
                path_m = path;
                length_m = solved.then_some(r.path_length);
            }
            "car" => {
                length_cells = solved.then_some(r.path_length);
                path_cells = path;
                path_m = r.path_m.as_ref().map(|p| p.iter().map(|xy| xy.to_vec()).collect());
                length_m = if solved { r.length_m } else { None };
            }
            _ => {
                length_cells = solved.then(|| polyline_length(&r.path));
                path_cells = path;
                path_m = r.path_m.as_ref().map(|p| p.iter().map(|xy| xy.to_vec()).collect());
                length_m = if solved { r.length_m } else { None };
            }
        }
        let reactive = family == "reactive";
        Record {
            kind: Kind::Run,
            statistic: None,
            scenario: self.scenario.clone(),
            space: self.space.to_owned(),
            algorithm: r.algorithm.clone(),
            query: Some(r.query),
            run: Some(row.run),
            seed: Some(row.seed),
            n_runs: 1,
            solved: Some(solved),
            solved_fraction: if solved { 1.0 } else { 0.0 },
            time_us: r.time_us,
            first_solution_us: stat("first_solution_us"),
            nodes_explored: r.nodes_explored as f64,
            nodes_in_path: solved.then_some(r.nodes_in_path as f64),
            iterations: match family {
                "sampling" => stat("iterations"),
                "reactive" | "chase" => stat("steps"),
                _ => stat("expanded"),
            },
            tree_size: stat("tree_size"),
            collision_checks: stat("collision_checks"),
            cost: solved.then_some(r.path_length),
            optimal_cost: self.optimal.get(r.query).copied().flatten(),
            ratio_to_optimal: row.ratio_to_optimal,
            length_cells,
            length_m,
            length_rad,
            cusps: stat("cusps").filter(|_| solved),
            outcome: reactive.then(|| {
                r.stats
                    .keys()
                    .find_map(|k| k.strip_prefix("outcome_"))
                    .map_or_else(|| if solved { "reached" } else { "stuck" }.to_owned(), str::to_owned)
            }),
            stuck_at: match (stat("stuck_x"), stat("stuck_y")) {
                (Some(x), Some(y)) if reactive => Some([x, y]),
                _ => None,
            },
            min_clearance: stat("min_clearance").filter(|c| reactive && c.is_finite()),
            path_cells,
            path_m,
            path_rad,
        }
    }

    /// The run records (in row order) followed by the summaries: per planner and query
    /// when `repeat` > 1, then per planner over the whole scenario when it has more than
    /// one run row. Each summary is a `median` and a `mean` record.
    ///
    /// ```
    /// use pp_cli::record::{Kind, Statistic};
    /// let s = pp_facade::Scenario::parse("[map]\nascii_inline = \"...\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 0]\n", "t.toml".as_ref()).unwrap();
    /// let c = pp_cli::compare::compare(&s, &["astar".to_owned()], &Default::default(), 3, |_, _| {}).unwrap();
    /// let r = c.records();
    /// // 3 runs, then median and mean for query 0, then for the whole scenario.
    /// assert_eq!(r.iter().map(|r| r.kind).collect::<Vec<_>>(), [Kind::Run, Kind::Run, Kind::Run, Kind::Summary, Kind::Summary, Kind::Summary, Kind::Summary]);
    /// assert_eq!((r[3].statistic, r[3].query, r[5].query, r[5].n_runs), (Some(Statistic::Median), Some(0), None, 3));
    /// ```
    #[must_use]
    pub fn records(&self) -> Vec<Record> {
        let runs: Vec<Record> = self.rows.iter().map(|row| self.record(row)).collect();
        let mut out = Vec::new();
        for q in 0..self.optimal.len() {
            let of_query: Vec<Record> = runs.iter().filter(|r| r.query == Some(q)).cloned().collect();
            let summaries = self.query_summaries(&of_query, q);
            out.extend(of_query);
            out.extend(summaries);
        }
        out.extend(self.scenario_summaries(&runs));
        out
    }

    /// The summaries of one query's run records (per planner, when `repeat` > 1).
    fn query_summaries(&self, of_query: &[Record], q: usize) -> Vec<Record> {
        let mut out = Vec::new();
        if 1 < self.repeat {
            for name in &self.planners {
                let group: Vec<Record> = of_query.iter().filter(|r| &r.algorithm == name).cloned().collect();
                out.extend(crate::record::summaries(&group, Some(q)));
            }
        }
        out
    }

    /// The summaries over the scenario (per planner, when it has more than one run row).
    fn scenario_summaries(&self, runs: &[Record]) -> Vec<Record> {
        let mut out = Vec::new();
        if 1 < self.optimal.len() * self.repeat as usize {
            for name in &self.planners {
                let group: Vec<Record> = runs.iter().filter(|r| &r.algorithm == name).cloned().collect();
                out.extend(crate::record::summaries(&group, None));
            }
        }
        out
    }

    /// Whether some query was solved by no planner in any run (`pp compare` exits 1 then).
    ///
    /// ```
    /// let s = pp_facade::Scenario::parse("[map]\nascii_inline = \".#.\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 0]\n", "t.toml".as_ref()).unwrap();
    /// let c = pp_cli::compare::compare(&s, &["astar".to_owned()], &Default::default(), 1, |_, _| {}).unwrap();
    /// assert!(c.some_query_unsolved_by_all() && c.some_run_unsolved() && !c.optimal_planner_failed());
    /// ```
    #[must_use]
    pub fn some_query_unsolved_by_all(&self) -> bool {
        (0..self.optimal.len()).any(|q| !self.rows.iter().any(|r| r.report.query == q && r.report.solved))
    }

    /// Whether some run did not solve its query (`pp plan` exits 1 then).
    #[must_use]
    pub fn some_run_unsolved(&self) -> bool {
        self.rows.iter().any(|r| !r.report.solved)
    }

    /// Whether an optimal planner failed a query whose optimum is known (a bug: `cargo
    /// xtask compare` exits 1 then).
    #[must_use]
    pub fn optimal_planner_failed(&self) -> bool {
        self.rows.iter().any(|r| {
            !r.report.solved
                && self.optimal[r.report.query].is_some()
                && pp_facade::planner(&r.report.algorithm).is_ok_and(|p| p.optimal)
        })
    }
}

/// Markdown tables of records: the summaries over the scenario first, then each query.
///
/// ```
/// let text = "[map]\nascii_inline = \"...\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 0]\n";
/// let s = pp_facade::Scenario::parse(text, "t.toml".as_ref()).unwrap();
/// let c = pp_cli::compare::compare(&s, &["astar".to_owned()], &Default::default(), 2, |_, _| {}).unwrap();
/// let md = pp_cli::compare::to_markdown(&c.records());
/// assert!(md.contains("| astar |") && md.contains("| algorithm | statistic | n_runs |"));
/// ```
#[must_use]
pub fn to_markdown(records: &[Record]) -> String {
    use std::fmt::Write as _;
    let scenario = records.first().map_or("", |r| r.scenario.as_str());
    let mut s = format!("# Comparison on {scenario}\n");
    let mut sections = crate::record::sections(records);
    if sections.last().is_some_and(|(_, runs, _)| runs.is_empty()) {
        let last = sections.pop().into_iter();
        sections = last.chain(sections).collect();
    }
    for (title, runs, summaries) in sections {
        let _ = writeln!(s, "\n## {title}");
        for (records, summary) in [(runs, false), (summaries, true)] {
            if records.is_empty() {
                continue;
            }
            let (header, rows) = crate::record::table_rows(&records, summary);
            let _ = writeln!(s, "\n| {} |\n|{}", header.join(" | "), "---|".repeat(header.len()));
            for r in rows {
                let _ = writeln!(s, "| {} |", r.join(" | "));
            }
        }
    }
    s
}

/// Whether the space's runs also get a side-by-side animation of their expansions (2D grids
/// and continuous 2D worlds). Every space gets an animation per run (`images`).
#[must_use]
pub fn animated(space: &Space) -> bool {
    matches!(space, Space::Grid(_) | Space::Continuous(_))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cusps counted from the poses alone: the sign of the motion along the heading
    /// (forward or reverse) between consecutive poses, and its changes.
    fn cusps_of_poses(path: &[Vec<f64>]) -> usize {
        let gears: Vec<bool> = path
            .windows(2)
            .filter_map(|w| {
                let along = (w[1][0] - w[0][0]) * w[0][2].cos() + (w[1][1] - w[0][1]) * w[0][2].sin();
                (1e-9 < along.abs()).then_some(0.0 < along)
            })
            .collect();
        gears.windows(2).filter(|g| g[0] != g[1]).count()
    }

    #[test]
    fn car_runs_carry_cusps_in_records_and_tables_and_other_spaces_do_not() {
        // A bay beside the start: a Reeds–Shepp car must back in or drive in and turn.
        let text = "[map]\nascii_inline = \"\"\"\n..................\n..................\n..................\n..................\n..................\n..................\n..................\n..................\n\"\"\"\n[robot]\nfootprint = [2.0, 1.0, 0.5]\nmin_turning_radius = 2.0\nreverse = true\n[[query]]\nstart = [4.5, 4.0, 0.0]\ngoal = [6.5, 4.0, 0.0]\n[[query]]\nstart = [4.5, 4.0, 0.0]\ngoal = [4.5, 4.0, 3.14159]\n";
        let scenario = Scenario::parse(text, std::path::Path::new("bay.toml")).unwrap();
        let names = vec!["hybrid-astar".to_owned(), "rrt-connect".to_owned()];
        let c = compare(&scenario, &names, &RunOptions::default(), 1, |_, _| {}).unwrap();
        let records = c.records();
        let runs: Vec<&Record> = records.iter().filter(|r| r.kind == Kind::Run).collect();
        assert_eq!(runs.len(), 4);
        for r in &runs {
            assert_eq!(r.space, "car");
            let path = r.path_cells.as_ref().expect("solved on an open map");
            assert_eq!(r.cusps, Some(cusps_of_poses(path) as f64), "{} query {:?}", r.algorithm, r.query);
            // The length is the curve's, at least the straight distance between the poses.
            let (a, b) = (&path[0], &path[path.len() - 1]);
            assert!((b[0] - a[0]).hypot(b[1] - a[1]) - 1e-9 <= r.length_cells.unwrap());
        }
        // Turning on the spot needs a manoeuvre with at least one cusp.
        let hybrid_turn = runs.iter().find(|r| r.algorithm == "hybrid-astar" && r.query == Some(1)).unwrap();
        assert!(1.0 <= hybrid_turn.cusps.unwrap());
        let table = crate::record::to_table(&records).unwrap();
        let header = table.lines().nth(1).unwrap();
        assert!(header.split_whitespace().any(|h| h == "cusps"), "{table}");
        let summaries: Vec<&Record> = records.iter().filter(|r| r.kind == Kind::Summary).collect();
        assert!(summaries.iter().all(|s| s.cusps.is_some()));
        // A car in a continuous world: lengths and paths in metres, not cells.
        let world = "[world]\nbounds = [0, 0, 20, 10]\n[robot]\nfootprint = [2.0, 1.0]\nmin_turning_radius = 2.0\n[[query]]\nstart = [3, 5, 0]\ngoal = [15, 5, 0]\n";
        let w = Scenario::parse(world, "w.toml".as_ref()).unwrap();
        let w = compare(&w, &["rrt-connect".to_owned()], &RunOptions::default(), 1, |_, _| {}).unwrap().records();
        assert!(w[0].length_m.is_some_and(|l| 12.0 - 1e-9 <= l) && w[0].length_cells.is_none(), "{:?}", w[0]);
        assert!(w[0].path_m.is_some() && w[0].path_cells.is_none() && w[0].cusps == Some(0.0));
        // A grid scenario has no cusps: null in jsonl, empty in CSV, no column.
        let grid = Scenario::parse(
            "[map]\nascii_inline = \"...\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 0]\n",
            "g.toml".as_ref(),
        )
        .unwrap();
        let g = compare(&grid, &["astar".to_owned()], &RunOptions::default(), 1, |_, _| {}).unwrap().records();
        let v: serde_json::Value =
            serde_json::from_str(crate::record::to_jsonl(&g).unwrap().lines().next().unwrap()).unwrap();
        assert!(v["cusps"].is_null());
        assert!(!crate::record::to_table(&g).unwrap().contains("cusps"));
        let csv = crate::record::to_csv(&g).unwrap();
        let col = crate::record::FIELDS.iter().position(|f| *f == "cusps").unwrap();
        assert_eq!(csv.lines().nth(1).unwrap().split(',').nth(col), Some(""));
    }
}
