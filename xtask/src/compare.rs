//! `cargo xtask compare`: every registered planner on the same scenario, side by side.
//!
//! Works on a scenario of any space (`pp_facade::Space`). Prints a table per start/goal pair
//! and an average table (time, nodes explored, nodes in path, path length, ratio to the
//! optimal length, solved) and writes `report.md`, `report.csv`, `report.json`, an SVG per
//! pair, planner and view (3D spaces: a top and a side projection), an animated GIF per pair
//! and planner and a side-by-side animation per pair in 2D, and an `index.html` showing them.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context as _;
use pp_facade::{Report, RunOptions, Scenario};

/// Options of `compare`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Scenario file (TOML). Default: the embedded city map, `fixtures/city250.toml`.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Planners to run (repeatable). Default: every registered planner that applies.
    #[arg(long = "algorithm", value_name = "NAME")]
    pub algorithms: Vec<String>,
    /// Seed of randomised planners.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Runs per planner and pair; the table shows the median time.
    #[arg(long, default_value_t = 1)]
    pub repeat: usize,
    /// Output folder.
    #[arg(long, default_value = "target/compare")]
    pub out: PathBuf,
    /// What to print on standard output.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Skip pictures and animations.
    #[arg(long)]
    pub no_images: bool,
    /// A planner parameter, `NAME.KEY=VALUE` with VALUE in TOML (repeatable), for example
    /// `--param weighted-astar.weight=3`.
    #[arg(long = "param", value_name = "NAME.KEY=VALUE")]
    pub params: Vec<String>,
}

/// Output formats of `compare`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Human tables.
    Table,
    /// One JSON object per pair and planner.
    Jsonl,
    /// CSV with a header.
    Csv,
    /// Markdown tables.
    Md,
}

/// The path of the embedded default scenario.
pub fn default_scenario() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/city250.toml")
}

/// One row of the comparison: a report plus its ratio to the optimal length.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    /// The planner's report.
    #[serde(flatten)]
    pub report: Report,
    /// Path length divided by the optimal length of the pair (`None` when unsolved or no
    /// optimum is known).
    pub ratio_to_optimal: Option<f64>,
}

/// The whole comparison.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Comparison {
    /// Scenario name.
    pub scenario: String,
    /// Planners in the order run.
    pub planners: Vec<String>,
    /// The optimal length per pair, from an optimal planner (`None` if none applies).
    pub optimal: Vec<Option<f64>>,
    /// Rows, pair-major.
    pub rows: Vec<Row>,
}

/// Parses `NAME.KEY=VALUE` parameters into per-planner tables.
///
/// # Errors
/// When a parameter is not of that form or VALUE is not a TOML value.
pub fn parse_params(items: &[String]) -> anyhow::Result<std::collections::BTreeMap<String, toml::Table>> {
    let mut out: std::collections::BTreeMap<String, toml::Table> = std::collections::BTreeMap::new();
    for item in items {
        let (lhs, value) =
            item.split_once('=').with_context(|| format!("--param {item:?}: expected NAME.KEY=VALUE"))?;
        let (name, key) = lhs.split_once('.').with_context(|| format!("--param {item:?}: expected NAME.KEY=VALUE"))?;
        let parsed: toml::Table = toml::from_str(&format!("v = {value}"))
            .or_else(|_| toml::from_str(&format!("v = {:?}", value)))
            .with_context(|| format!("--param {item:?}: VALUE is not a TOML value"))?;
        let v = parsed.get("v").cloned().context("parsed parameter")?;
        out.entry(name.to_owned()).or_default().insert(key.to_owned(), v);
    }
    Ok(out)
}

fn n_queries(s: &Scenario) -> usize {
    s.space.n_queries()
}

/// Runs the comparison; `progress` is told after each run.
///
/// # Errors
/// Unknown planner names, planners that do not apply, bad parameters.
pub fn compare(
    scenario: &Scenario,
    planner_names: &[String],
    options: &RunOptions,
    repeat: usize,
    mut progress: impl FnMut(usize, usize),
) -> anyhow::Result<Comparison> {
    let all = pp_facade::planners();
    let names: Vec<String> = if planner_names.is_empty() {
        all.iter().filter(|p| p.applies(&scenario.space)).map(|p| p.name.to_owned()).collect()
    } else {
        for n in planner_names {
            let info = pp_facade::planner(n)?;
            if !info.applies(&scenario.space) {
                anyhow::bail!("planner `{n}` does not apply to {} scenarios", scenario.space.kind());
            }
        }
        planner_names.to_vec()
    };
    // The reference optimum: the first optimal planner that applies (not necessarily run).
    let reference = all.iter().find(|p| p.optimal && p.applies(&scenario.space)).map(|p| p.name);
    let nq = n_queries(scenario);
    let total = nq * names.len();
    let mut rows = Vec::with_capacity(total);
    let mut optimal = Vec::with_capacity(nq);
    let quiet = RunOptions { record: false, ..options.clone() };
    for q in 0..nq {
        let first = rows.len();
        for name in &names {
            let mut report = pp_facade::run(scenario, q, name, options)?;
            if 1 < repeat {
                let mut times = vec![report.time_us];
                for _ in 1..repeat {
                    times.push(pp_facade::run(scenario, q, name, &quiet)?.time_us);
                }
                times.sort_by(f64::total_cmp);
                report.time_us = times[times.len() / 2];
            }
            rows.push(Row { report, ratio_to_optimal: None });
            progress(rows.len(), total);
        }
        // The reference optimum: from its own row when the reference planner ran, else a
        // separate run.
        let opt = match reference {
            Some(r) => match rows[first..].iter().find(|row| row.report.algorithm == r) {
                Some(row) => row.report.solved.then_some(row.report.path_length),
                None => {
                    let rep = pp_facade::run(scenario, q, r, &quiet)?;
                    rep.solved.then_some(rep.path_length)
                }
            },
            None => None,
        };
        optimal.push(opt);
        for row in &mut rows[first..] {
            row.ratio_to_optimal = match (row.report.solved, opt) {
                (true, Some(o)) if 0.0 < o => Some(row.report.path_length / o),
                (true, Some(_)) => Some(1.0),
                _ => None,
            };
        }
    }
    Ok(Comparison { scenario: scenario.name.clone(), planners: names, optimal, rows })
}

/// Averages of one planner over the pairs.
struct Average {
    name: String,
    time_ms: f64,
    explored: f64,
    /// Over solved pairs only.
    in_path: f64,
    /// Over solved pairs only.
    length: f64,
    ratio: Option<f64>,
    solved: usize,
    pairs: usize,
}

fn averages(c: &Comparison) -> Vec<Average> {
    c.planners
        .iter()
        .map(|name| {
            let rows: Vec<&Row> = c.rows.iter().filter(|r| &r.report.algorithm == name).collect();
            let n = rows.len().max(1) as f64;
            let solved: Vec<&&Row> = rows.iter().filter(|r| r.report.solved).collect();
            let ns = solved.len().max(1) as f64;
            let ratios: Vec<f64> = rows.iter().filter_map(|r| r.ratio_to_optimal).collect();
            Average {
                name: name.clone(),
                time_ms: rows.iter().map(|r| r.report.time_us).sum::<f64>() / n / 1e3,
                explored: rows.iter().map(|r| r.report.nodes_explored as f64).sum::<f64>() / n,
                in_path: solved.iter().map(|r| r.report.nodes_in_path as f64).sum::<f64>() / ns,
                length: solved.iter().map(|r| r.report.path_length).sum::<f64>() / ns,
                ratio: (!ratios.is_empty()).then(|| ratios.iter().sum::<f64>() / ratios.len() as f64),
                solved: solved.len(),
                pairs: rows.len(),
            }
        })
        .collect()
}

/// Column names of every comparison table.
pub const HEADER: [&str; 7] =
    ["algorithm", "time ms", "nodes explored", "nodes in path", "path length", "ratio", "solved"];

fn fmt_ratio(r: Option<f64>) -> String {
    r.map_or_else(|| "-".to_owned(), |r| format!("{r:.4}"))
}

/// Rows of a table, as strings.
pub type Rows = Vec<Vec<String>>;

/// Table rows (as strings) per pair with the pair's title, then the average table.
pub fn table_strings(c: &Comparison) -> (Vec<(String, Rows)>, Rows) {
    let mut per_pair = Vec::new();
    for (q, opt) in c.optimal.iter().enumerate() {
        let rows: Vec<Vec<String>> = c
            .rows
            .iter()
            .filter(|r| r.report.query == q)
            .map(|r| {
                vec![
                    r.report.algorithm.clone(),
                    format!("{:.3}", r.report.time_us / 1e3),
                    r.report.nodes_explored.to_string(),
                    r.report.nodes_in_path.to_string(),
                    if r.report.solved { format!("{:.3}", r.report.path_length) } else { "-".into() },
                    fmt_ratio(r.ratio_to_optimal),
                    if r.report.solved { "yes".into() } else { "no".into() },
                ]
            })
            .collect();
        let title = match opt {
            Some(o) => format!("pair {q} (optimal length {o:.3})"),
            None => format!("pair {q}"),
        };
        per_pair.push((title, rows));
    }
    let avg = averages(c)
        .into_iter()
        .map(|a| {
            // Path columns average the solved runs only.
            let (p, l) = if a.solved == 0 {
                ("-".to_owned(), "-".to_owned())
            } else {
                (format!("{:.1}", a.in_path), format!("{:.3}", a.length))
            };
            vec![
                a.name,
                format!("{:.3}", a.time_ms),
                format!("{:.1}", a.explored),
                p,
                l,
                fmt_ratio(a.ratio),
                format!("{}/{}", a.solved, a.pairs),
            ]
        })
        .collect();
    (per_pair, avg)
}

fn text_table(out: &mut String, rows: &[Vec<String>]) {
    let mut widths: Vec<usize> = HEADER.iter().map(|h| h.len()).collect();
    for r in rows {
        for (w, cell) in widths.iter_mut().zip(r) {
            *w = (*w).max(cell.len());
        }
    }
    let line = |out: &mut String, cells: &[String]| {
        for (i, (cell, w)) in cells.iter().zip(&widths).enumerate() {
            if i == 0 {
                let _ = write!(out, "{cell:<w$}");
            } else {
                let _ = write!(out, "  {cell:>w$}");
            }
        }
        out.push('\n');
    };
    line(out, &HEADER.map(str::to_owned));
    for r in rows {
        line(out, r);
    }
}

fn md_table(out: &mut String, rows: &[Vec<String>]) {
    let _ = writeln!(out, "| {} |", HEADER.join(" | "));
    let _ = writeln!(out, "|{}", "---|".repeat(HEADER.len()));
    for r in rows {
        let _ = writeln!(out, "| {} |", r.join(" | "));
    }
}

/// The human tables.
pub fn render_table(c: &Comparison) -> String {
    let (pairs, avg) = table_strings(c);
    let mut s = String::new();
    for (title, rows) in &pairs {
        let _ = writeln!(s, "{} — {title}", c.scenario);
        text_table(&mut s, rows);
        s.push('\n');
    }
    let _ = writeln!(s, "{} — average over {} pairs", c.scenario, pairs.len());
    text_table(&mut s, &avg);
    s
}

/// Markdown tables.
pub fn render_md(c: &Comparison) -> String {
    let (pairs, avg) = table_strings(c);
    let mut s = format!("# Comparison on {}\n\n", c.scenario);
    let _ = writeln!(s, "## Average over {} pairs\n", pairs.len());
    md_table(&mut s, &avg);
    for (title, rows) in &pairs {
        let _ = writeln!(s, "\n## {title}\n");
        md_table(&mut s, rows);
    }
    s
}

/// CSV, one line per pair and planner.
pub fn render_csv(c: &Comparison) -> String {
    let mut s = String::from("pair,algorithm,solved,time_ms,nodes_explored,nodes_in_path,path_length,optimal,ratio\n");
    for r in &c.rows {
        let opt = c.optimal[r.report.query];
        let _ = writeln!(
            s,
            "{},{},{},{:.4},{},{},{},{},{}",
            r.report.query,
            r.report.algorithm,
            r.report.solved,
            r.report.time_us / 1e3,
            r.report.nodes_explored,
            r.report.nodes_in_path,
            if r.report.solved { format!("{:.6}", r.report.path_length) } else { String::new() },
            opt.map_or_else(String::new, |o| format!("{o:.6}")),
            r.ratio_to_optimal.map_or_else(String::new, |x| format!("{x:.6}")),
        );
    }
    s
}

/// JSON lines, one object per pair and planner.
///
/// # Errors
/// Never in practice (serialisation of plain data).
pub fn render_jsonl(c: &Comparison) -> anyhow::Result<String> {
    let mut s = String::new();
    for r in &c.rows {
        s.push_str(&serde_json::to_string(r)?);
        s.push('\n');
    }
    Ok(s)
}

/// Runs `compare`.
///
/// # Errors
/// Bad input (scenario, names, parameters) or unwritable output.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    let path = args.scenario.clone().unwrap_or_else(default_scenario);
    let scenario = Scenario::load(&path)?;
    let options = RunOptions { seed: args.seed, record: !args.no_images, params: parse_params(&args.params)? };
    let started = Instant::now();
    let bar = indicatif::ProgressBar::hidden();
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} runs ({elapsed})")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message("compare");
    let mut shown = false;
    let comparison = compare(&scenario, &args.algorithms, &options, args.repeat.max(1), |done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        // Only for runs longer than a second, and only on a terminal.
        if !shown && 1.0 < started.elapsed().as_secs_f64() && std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            shown = true;
        }
    })?;
    bar.finish_and_clear();
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let write = |name: &str, text: &str| -> anyhow::Result<()> {
        let p = args.out.join(name);
        std::fs::write(&p, text).with_context(|| format!("writing {}", p.display()))
    };
    write("report.md", &render_md(&comparison))?;
    write("report.csv", &render_csv(&comparison))?;
    write("report.json", &serde_json::to_string_pretty(&comparison)?)?;
    if !args.no_images {
        crate::compare_images::write_images(&scenario, &comparison, &args.out)?;
    }
    let text = match args.format {
        Format::Table => render_table(&comparison),
        Format::Md => render_md(&comparison),
        Format::Csv => render_csv(&comparison),
        Format::Jsonl => render_jsonl(&comparison)?,
    };
    print!("{text}");
    eprintln!(
        "{} runs in {:.1} s; reports{} in {}",
        comparison.rows.len(),
        started.elapsed().as_secs_f64(),
        match (args.no_images, &scenario.space) {
            (true, _) => "",
            (false, pp_facade::Space::Grid(_) | pp_facade::Space::Continuous(_)) =>
                ", pictures, animations and index.html",
            (false, _) => ", pictures and index.html",
        },
        args.out.display()
    );
    let unsolved_optimal = comparison.rows.iter().any(|r| {
        !r.report.solved
            && comparison.optimal[r.report.query].is_some()
            && pp_facade::planner(&r.report.algorithm).is_ok_and(|p| p.optimal)
    });
    Ok(if unsolved_optimal { std::process::ExitCode::from(1) } else { std::process::ExitCode::SUCCESS })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The deterministic columns of a comparison: everything but times.
    fn deterministic_columns(c: &Comparison) -> String {
        let mut s = String::new();
        for r in &c.rows {
            let _ = writeln!(
                s,
                "pair {} {:<20} solved={} explored={} in_path={} length={:.6} ratio={}",
                r.report.query,
                r.report.algorithm,
                r.report.solved,
                r.report.nodes_explored,
                r.report.nodes_in_path,
                r.report.path_length,
                fmt_ratio(r.ratio_to_optimal)
            );
        }
        s
    }

    #[test]
    fn default_comparison_is_stable() {
        let scenario = Scenario::load(&default_scenario()).unwrap();
        // The anytime planners run 1 s by default, which no snapshot can pin: iteration caps
        // alone (no time budget) make them reproducible here.
        let mut options = RunOptions::default();
        for (name, table) in [
            ("rrt-star", "max_iterations = 10000"),
            ("informed-rrt-star", "max_iterations = 10000"),
            ("bit-star", "max_iterations = 1000000\nmax_batches = 100"),
            ("abit-star", "max_iterations = 1000000\nmax_batches = 100"),
        ] {
            options.params.insert(name.to_owned(), toml::from_str(table).unwrap());
        }
        let c = compare(&scenario, &[], &options, 1, |_, _| {}).unwrap();
        // Every graph search (all complete) and the navigation function solve every pair of
        // the city map, and the optimal ones agree with the reference.
        for r in &c.rows {
            let info = pp_facade::planner(&r.report.algorithm).unwrap();
            if info.family == "graph-search" || info.name == "navigation-function" {
                assert!(r.report.solved, "{} pair {}", r.report.algorithm, r.report.query);
            }
            if info.optimal && info.family == "graph-search" {
                let ratio = r.ratio_to_optimal.unwrap();
                assert!((ratio - 1.0).abs() < 1e-9, "{} on pair {}: ratio {ratio}", r.report.algorithm, r.report.query);
            }
        }
        // The visibility graph is the any-angle optimum among the blocked cells as boxes: no
        // planner's path (grid moves, any-angle, sampled, reactive) is shorter.
        for q in 0..c.optimal.len() {
            let rows: Vec<&Row> = c.rows.iter().filter(|r| r.report.query == q && r.report.solved).collect();
            let vg = rows.iter().find(|r| r.report.algorithm == "visibility-graph").unwrap().report.path_length;
            for r in &rows {
                assert!(
                    vg <= r.report.path_length + 1e-6,
                    "pair {q}: {} {} < visibility graph {vg}",
                    r.report.algorithm,
                    r.report.path_length
                );
            }
        }
        insta::assert_snapshot!(deterministic_columns(&c));
    }

    #[test]
    fn same_seed_same_table() {
        let scenario = Scenario::load(&default_scenario()).unwrap();
        let names = vec!["astar".to_owned(), "greedy".to_owned()];
        let opts = RunOptions { seed: 7, ..RunOptions::default() };
        let a = compare(&scenario, &names, &opts, 1, |_, _| {}).unwrap();
        let b = compare(&scenario, &names, &opts, 2, |_, _| {}).unwrap();
        assert_eq!(deterministic_columns(&a), deterministic_columns(&b));
    }

    #[test]
    fn params_from_the_command_line_reach_the_planner() {
        let scenario = Scenario::load(&default_scenario()).unwrap();
        let names = vec!["weighted-astar".to_owned()];
        let w1 = RunOptions {
            params: parse_params(&["weighted-astar.weight=1".to_owned()]).unwrap(),
            ..RunOptions::default()
        };
        let w5 = RunOptions {
            params: parse_params(&["weighted-astar.weight=5.0".to_owned()]).unwrap(),
            ..RunOptions::default()
        };
        let a = compare(&scenario, &names, &w1, 1, |_, _| {}).unwrap();
        let b = compare(&scenario, &names, &w5, 1, |_, _| {}).unwrap();
        // w = 1 is A*: optimal on every pair; w = 5 stays within 5x.
        assert!(a.rows.iter().all(|r| (r.ratio_to_optimal.unwrap() - 1.0).abs() < 1e-9));
        assert!(b.rows.iter().all(|r| r.ratio_to_optimal.unwrap() <= 5.0));
        let bad = RunOptions {
            params: parse_params(&["weighted-astar.wieght=2".to_owned()]).unwrap(),
            ..RunOptions::default()
        };
        let err = compare(&scenario, &names, &bad, 1, |_, _| {}).unwrap_err().to_string();
        assert!(err.contains("wieght") && err.contains("weight"), "{err}");
        assert!(parse_params(&["nodot=3".to_owned()]).is_err());
    }

    /// The comparison table with every time set to zero (times are not deterministic).
    fn table_without_times(mut c: Comparison) -> String {
        for r in &mut c.rows {
            r.report.time_us = 0.0;
        }
        render_table(&c)
    }

    fn fixture(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/scenarios").join(name)
    }

    /// Compares the named planners on a fixture with pinned parameters; the optimal ones
    /// must agree with the reference optimum.
    fn compare_fixture(file: &str, names: &[&str], params: &[&str]) -> Comparison {
        let scenario = Scenario::load(&fixture(file)).unwrap();
        let params: Vec<String> = params.iter().map(|p| (*p).to_owned()).collect();
        let options = RunOptions { params: parse_params(&params).unwrap(), ..RunOptions::default() };
        let names: Vec<String> = names.iter().map(|n| (*n).to_owned()).collect();
        let c = compare(&scenario, &names, &options, 1, |_, _| {}).unwrap();
        for r in &c.rows {
            if pp_facade::planner(&r.report.algorithm).unwrap().optimal {
                assert!((r.ratio_to_optimal.unwrap() - 1.0).abs() < 1e-9, "{}", r.report.algorithm);
            }
        }
        c
    }

    #[test]
    fn voxel_comparison_table() {
        let names = ["bfs", "dijkstra", "astar", "weighted-astar", "bidirectional-astar", "greedy"];
        let c = compare_fixture("voxel.toml", &names, &[]);
        assert!(c.optimal.iter().all(Option::is_some), "dijkstra gives the reference");
        insta::assert_snapshot!(table_without_times(c));
    }

    #[test]
    fn continuous_3d_comparison_table() {
        let params = [
            "rrt.max_iterations=20000",
            "bit-star.max_batches=3",
            "bit-star.batch_size=100",
            "bit-star.max_iterations=1000000",
        ];
        let c = compare_fixture("wall3d.toml", &["rrt-connect", "rrt", "bit-star"], &params);
        assert!(c.rows.iter().all(|r| r.report.solved && r.report.path[0].len() == 3));
        insta::assert_snapshot!(table_without_times(c));
    }

    #[test]
    fn arm_comparison_table() {
        let params = [
            "rrt-connect.max_iterations=20000",
            "bit-star.max_batches=3",
            "bit-star.batch_size=100",
            "bit-star.max_iterations=1000000",
        ];
        let c = compare_fixture("arm5.toml", &["rrt-connect", "bit-star"], &params);
        assert!(c.rows.iter().all(|r| r.report.solved && r.report.path[0].len() == 5));
        insta::assert_snapshot!(table_without_times(c));
    }

    #[test]
    fn reports_are_consistent_across_formats() {
        let text = "[map]\nascii_inline = \"....\\n.##.\\n....\\n\"\n[[query]]\nstart = [0, 0]\ngoal = [3, 2]\n";
        let scenario = Scenario::parse(text, Path::new("tiny.toml")).unwrap();
        let c = compare(&scenario, &[], &RunOptions::default(), 1, |_, _| {}).unwrap();
        let csv = render_csv(&c);
        assert_eq!(csv.lines().count(), 1 + c.rows.len());
        let jsonl = render_jsonl(&c).unwrap();
        for (line, row) in jsonl.lines().zip(&c.rows) {
            let v: serde_json::Value = serde_json::from_str(line).unwrap();
            assert_eq!(v["algorithm"], row.report.algorithm.as_str());
            assert_eq!(v["nodes_explored"], row.report.nodes_explored);
        }
        let md = render_md(&c);
        assert!(md.contains("| astar |"));
        let table = render_table(&c);
        assert!(table.contains("average over 1 pairs"));
    }
}
