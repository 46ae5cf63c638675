//! The summary of `cargo xtask replan`: per planner its sums over a set of walks (one map, a
//! folder, the grand total) and its ratios against the peers that ran in the same run, as a
//! human table or as JSON lines ([`SummaryRow`]), and the lines that issues 5 and 20 judge
//! their targets on.

use std::io::Write;

use pp_facade::search::dynamic::{ReplanTotals, Replanner, SimulationOutcome};

use crate::replan_report::{PeerRatios, RunSettings, SummaryRow, ratio};

/// What the summary rows of one run print: the planners in their order, the format and the
/// settings every JSON line repeats.
///
/// ```
/// use pp_cli::replan_report::RunSettings;
/// use pp_cli::replan_table::SummaryTable;
/// use pp_facade::search::dynamic::{ReplanTotals, Replanner, SimulationOutcome};
/// let planners = [Replanner::DStarLite, Replanner::AstarReplan];
/// let settings = RunSettings { unknown: 0.3, sensor_radius: 5.0, seed: 1, every: 10 };
/// let lite = ReplanTotals { runs: 2, reached: 2, expanded: 40, baseline: 200, ..ReplanTotals::default() };
/// let astar = ReplanTotals { runs: 2, reached: 2, expanded: 160, baseline: 160, ..ReplanTotals::default() };
/// let table = SummaryTable { planners: &planners, table: true, settings };
/// let mut out = Vec::new();
/// table.header(&mut out).unwrap();
/// table.print(&mut out, "total", "room.map", 1, 2, &[lite, astar]).unwrap();
/// table.targets(&mut out, &[lite, astar]).unwrap();
/// let text = String::from_utf8(out).unwrap();
/// let lines: Vec<&str> = text.lines().collect();
/// assert!(lines[0].starts_with("map ") && lines[0].contains("same_walk"), "{text}");
/// assert!(lines[1].contains("dstar-lite") && lines[1].contains(" 2/2 "), "{text}");
/// assert!(lines[3].contains("= 200 / 40 = 5.00") && lines[3].ends_with("astar-replan / dstar-lite = 4.00"), "{text}");
/// ```
#[derive(Debug, Clone, Copy)]
pub struct SummaryTable<'a> {
    /// The planners, in the order of the totals passed to [`SummaryTable::print`].
    pub planners: &'a [Replanner],
    /// `true`: the human table; `false`: one JSON [`SummaryRow`] per planner.
    pub table: bool,
    /// The settings each JSON line repeats.
    pub settings: RunSettings,
}

impl SummaryTable<'_> {
    /// What the ratio columns mean, printed above the table.
    pub const LEGEND: &'static str = "same_walk = expanded by A* from scratch at this planner's plan points of the \
        same walks / this planner; indep = astar-replan's own walks / this planner; time_vs_grid = planning time / \
        grid-astar-replan's planning time (same run); vs_search = the same without the time grid-astar-replan spends \
        building its prepared map (once per walk); vs_lite = planning time / dstar-lite's (same run)";

    fn position(&self, p: Replanner) -> Option<usize> {
        self.planners.iter().position(|&q| q == p)
    }

    /// The column names (table format; nothing for JSON lines).
    ///
    /// ```
    /// use pp_cli::replan_report::RunSettings;
    /// use pp_cli::replan_table::SummaryTable;
    /// let settings = RunSettings { unknown: 0.3, sensor_radius: 5.0, seed: 1, every: 1 };
    /// let mut out = Vec::new();
    /// SummaryTable { planners: &[], table: false, settings }.header(&mut out).unwrap();
    /// assert!(out.is_empty());
    /// ```
    ///
    /// # Errors
    /// Writing to `out` failed.
    pub fn header(&self, out: &mut impl Write) -> anyhow::Result<()> {
        if self.table {
            writeln!(
                out,
                "{:<28} {:>5} {:<17} {:>11} {:>7} {:>13} {:>13} {:>9} {:>9} {:>11} {:>12} {:>9} {:>8}",
                "map",
                "probs",
                "algorithm",
                "reached",
                "replans",
                "expanded",
                "astar_same",
                "same_walk",
                "indep",
                "planning_ms",
                "time_vs_grid",
                "vs_search",
                "vs_lite"
            )?;
        }
        Ok(())
    }

    /// One row per planner: the sums `totals` (in the order of [`SummaryTable::planners`]) of
    /// `problems` walks over `maps` maps, under `name`; `kind` is the JSON line's `summary`
    /// (`total`, `map`, `folder` or `grand_total`).
    ///
    /// ```
    /// use pp_cli::replan_report::RunSettings;
    /// use pp_cli::replan_table::SummaryTable;
    /// use pp_facade::search::dynamic::{ReplanTotals, Replanner, SimulationOutcome};
    /// let settings = RunSettings { unknown: 0.3, sensor_radius: 5.0, seed: 1, every: 1 };
    /// let t = ReplanTotals { runs: 1, reached: 1, expanded: 10, baseline: 30, ..ReplanTotals::default() };
    /// let mut out = Vec::new();
    /// let table = SummaryTable { planners: &[Replanner::DStarLite], table: false, settings };
    /// table.print(&mut out, "folder", "maps/dao", 3, 1, &[t]).unwrap();
    /// let line: serde_json::Value = serde_json::from_slice(&out).unwrap();
    /// assert_eq!((line["summary"].as_str(), line["maps"].as_u64()), (Some("folder"), Some(3)));
    /// assert_eq!(line["same_walk_ratio"].as_f64(), Some(3.0));
    /// ```
    ///
    /// # Errors
    /// Writing to `out` failed.
    ///
    /// # Panics
    /// When `totals` is shorter than the planners.
    pub fn print(
        &self,
        out: &mut impl Write,
        kind: &'static str,
        name: &str,
        maps: usize,
        problems: usize,
        totals: &[ReplanTotals],
    ) -> anyhow::Result<()> {
        for (k, &p) in self.planners.iter().enumerate() {
            let t = &totals[k];
            let r = PeerRatios::of(self.planners, totals, k);
            if self.table {
                let same = if p == Replanner::AstarReplan { "-".to_string() } else { format!("{:.2}", r.same_walk) };
                writeln!(
                    out,
                    "{:<28} {:>5} {:<17} {:>5}/{:<5} {:>7} {:>13} {:>13} {:>9} {:>9} {:>11} {:>12} {:>9} {:>8}",
                    name,
                    problems,
                    p.name(),
                    t.reached,
                    t.runs,
                    t.replans,
                    t.expanded,
                    t.baseline,
                    same,
                    show(r.independent),
                    t.planning_us / 1000,
                    show(r.time_vs_grid_astar),
                    show(r.time_vs_grid_astar_search),
                    show(r.time_vs_dstar_lite)
                )?;
            } else {
                let row = SummaryRow::new(kind, name, maps, problems, &self.settings, p, t, &r);
                writeln!(out, "{}", serde_json::to_string(&row)?)?;
            }
        }
        Ok(())
    }

    /// The lines the issues' targets are judged on (table format only): issue 5's same-walk
    /// ratio for D* Lite, and issue 20's for the grid planners (planning time against repeated
    /// grid A*'s searches; expansions against A* over the same walks and the generic D* Lite).
    ///
    /// ```
    /// use pp_cli::replan_report::RunSettings;
    /// use pp_cli::replan_table::SummaryTable;
    /// use pp_facade::search::dynamic::{ReplanTotals, Replanner, SimulationOutcome};
    /// let settings = RunSettings { unknown: 0.3, sensor_radius: 5.0, seed: 1, every: 1 };
    /// let planners = [Replanner::GridDStarLite, Replanner::GridAstarReplan];
    /// let lite = ReplanTotals { expanded: 10, baseline: 50, planning_us: 200, ..ReplanTotals::default() };
    /// let astar = ReplanTotals { expanded: 50, baseline: 50, planning_us: 400, ..ReplanTotals::default() };
    /// let mut out = Vec::new();
    /// SummaryTable { planners: &planners, table: true, settings }.targets(&mut out, &[lite, astar]).unwrap();
    /// let text = String::from_utf8(out).unwrap();
    /// assert!(text.starts_with("grid-dstar-lite: planning time / grid-astar-replan's searches = 0.50 "), "{text}");
    /// assert!(text.contains("same walks A* / grid-dstar-lite = 5.00"), "{text}");
    /// ```
    ///
    /// # Errors
    /// Writing to `out` failed.
    ///
    /// # Panics
    /// When `totals` is shorter than the planners.
    pub fn targets(&self, out: &mut impl Write, totals: &[ReplanTotals]) -> anyhow::Result<()> {
        if !self.table {
            return Ok(());
        }
        if let Some(k) = self.position(Replanner::DStarLite) {
            let t = &totals[k];
            let independent = PeerRatios::of(self.planners, totals, k).independent;
            writeln!(
                out,
                "same walks: A* from scratch / dstar-lite = {} / {} = {:.2} (issue 5 target: >= 5){}",
                t.baseline,
                t.expanded,
                t.same_walk_ratio(),
                independent
                    .map_or_else(String::new, |r| format!("; independent walks astar-replan / dstar-lite = {r:.2}"))
            )?;
        }
        for p in [Replanner::GridDStarLite, Replanner::GridLpaStar] {
            let Some(k) = self.position(p) else { continue };
            let t = &totals[k];
            let r = PeerRatios::of(self.planners, totals, k);
            let expanded =
                self.position(Replanner::DStarLite).map(|l| ratio(t.expanded as f64, totals[l].expanded as f64));
            writeln!(
                out,
                "{}: planning time / grid-astar-replan's searches = {} (issue 20 target: <= 1 on every family, \
                 <= 0.2 on Dragon Age), with its map builds = {}, / dstar-lite = {}; expanded / dstar-lite = {}; \
                 same walks A* / {} = {:.2}",
                p.name(),
                show(r.time_vs_grid_astar_search),
                show(r.time_vs_grid_astar),
                show(r.time_vs_dstar_lite),
                show(expanded),
                p.name(),
                r.same_walk
            )?;
        }
        Ok(())
    }
}

/// The first line of a one-map run: how the robot's map differs from the true one
/// (`missing` obstacles unknown of the true map's `obstacles`, `extra` believed obstacles not
/// there), where the belief came from (`source`), the sensor radius and the policy's flag.
///
/// ```
/// let mut out = Vec::new();
/// pp_cli::replan_table::map_header(&mut out, "room.map", (3, 10, 0), "seed 1", 5.0, "Path").unwrap();
/// let text = String::from_utf8(out).unwrap();
/// assert_eq!(text, "map room.map: 3 of 10 obstacles unknown, 0 believed obstacles not there (seed 1), sensor radius 5, replan on Path\n");
/// ```
///
/// # Errors
/// Writing to `out` failed.
pub fn map_header(
    out: &mut impl Write,
    map_name: &str,
    (missing, obstacles, extra): (usize, usize, usize),
    source: &str,
    sensor_radius: f64,
    replan_on: &str,
) -> anyhow::Result<()> {
    writeln!(
        out,
        "map {map_name}: {missing} of {obstacles} obstacles unknown, {extra} believed obstacles not there ({source}), \
         sensor radius {sensor_radius}, replan on {replan_on}"
    )?;
    Ok(())
}

/// The first line of a multi-map run (`--maps`): the share of obstacles unknown, the seed,
/// the sensor radius, the policy's flag and the scenario rows run.
///
/// ```
/// let mut out = Vec::new();
/// pp_cli::replan_table::survey_header(&mut out, 1.0, 1, 5.0, "Path", 400).unwrap();
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.starts_with("replan over Moving AI maps: 100% of obstacles unknown (seed 1)"), "{text}");
/// assert!(text.ends_with("scenario rows 0, 400, 800, ...\n"), "{text}");
/// ```
///
/// # Errors
/// Writing to `out` failed.
pub fn survey_header(
    out: &mut impl Write,
    unknown: f64,
    seed: u64,
    sensor_radius: f64,
    replan_on: &str,
    every: usize,
) -> anyhow::Result<()> {
    writeln!(
        out,
        "replan over Moving AI maps: {}% of obstacles unknown (seed {seed}), sensor radius {sensor_radius}, replan on \
         {replan_on}, scenario rows 0, {every}, {}, ...",
        unknown * 100.0,
        2 * every
    )?;
    Ok(())
}

/// The column names of `replan`'s per-walk table (one map, table format).
///
/// ```
/// use pp_cli::replan_table::{walk_header, walk_row};
/// use pp_facade::grid::{Cell2, Grid2};
/// use pp_facade::search::dynamic::{simulate, Replanner, SimulationConfig};
/// let truth = Grid2::from_ascii(".....\n.###.\n.....\n").unwrap();
/// let o = simulate(&truth, &Grid2::new(5, 3).unwrap(), Cell2::new(0, 1), Cell2::new(4, 1),
///     Replanner::DStarLite, &SimulationConfig::default()).unwrap();
/// let mut out = Vec::new();
/// walk_header(&mut out).unwrap();
/// walk_row(&mut out, 7, Replanner::DStarLite, &o).unwrap();
/// let text = String::from_utf8(out).unwrap();
/// let lines: Vec<&str> = text.lines().collect();
/// assert!(lines[0].contains("expanded_total") && lines[0].ends_with("planning_us"), "{text}");
/// let row: Vec<&str> = lines[1].split_whitespace().collect();
/// assert_eq!(&row[..3], ["7", "dstar-lite", "true"], "{text}");
/// assert_eq!(row[5], o.replans.to_string());
/// ```
///
/// # Errors
/// Writing to `out` failed.
pub fn walk_header(out: &mut impl Write) -> anyhow::Result<()> {
    writeln!(
        out,
        "{:>5} {:<17} {:>7} {:>6} {:>11} {:>7} {:>14} {:>12}",
        "id", "algorithm", "reached", "steps", "cost_walked", "replans", "expanded_total", "planning_us"
    )?;
    Ok(())
}

/// One walk's line of `replan`'s per-walk table: problem `id`, the planner and its outcome
/// (columns of [`walk_header`]).
///
/// # Errors
/// Writing to `out` failed.
pub fn walk_row(out: &mut impl Write, id: usize, planner: Replanner, o: &SimulationOutcome) -> anyhow::Result<()> {
    writeln!(
        out,
        "{:>5} {:<17} {:>7} {:>6} {:>11.3} {:>7} {:>14} {:>12}",
        id,
        planner.name(),
        o.reached,
        o.steps,
        o.cost_walked,
        o.replans,
        o.expanded_total,
        o.planning_us
    )?;
    Ok(())
}

/// A ratio with two decimals, `-` when its peer did not run.
fn show(r: Option<f64>) -> String {
    r.map_or_else(|| "-".to_string(), |r| format!("{r:.2}"))
}
