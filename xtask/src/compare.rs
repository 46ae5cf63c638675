//! `cargo xtask compare`: every registered planner on the same scenario, side by side.
//!
//! A thin wrapper over `pp_cli::compare` (the code `pp compare` runs): the same runs,
//! records (docs/output.md) and pictures, with the developer's defaults: the embedded city
//! map and everything written to `target/compare` (`report.md`, `report.csv`,
//! `report.json`, an SVG per query, planner and view, GIFs and `index.html`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use pp_cli::compare::compare_streaming;
use pp_facade::{RunOptions, Scenario};

pub use pp_cli::compare::parse_params;

/// Options of `compare`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Scenario file (TOML). Default: the embedded city map, `fixtures/city250.toml`.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Planners to run (repeatable). Default: every registered planner that applies.
    #[arg(long = "algorithm", value_name = "NAME")]
    pub algorithms: Vec<String>,
    /// Seed of randomised planners; run r uses seed + r.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Runs per planner and pair, each its own record, plus median and mean summaries.
    #[arg(long, default_value_t = 1)]
    pub repeat: u64,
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
    /// One JSON object per record.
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

/// Runs `compare`. Exit status 1 when an optimal planner misses a pair whose optimum is
/// known.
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
    // jsonl and csv: each record printed (a flushed line) as soon as its run is done.
    let streamed = match args.format {
        Format::Csv => Some(pp_cli::record::Format::Csv),
        Format::Jsonl => Some(pp_cli::record::Format::Jsonl),
        Format::Table | Format::Md => None,
    };
    let mut stdout = std::io::stdout().lock();
    let mut stream = streamed.and_then(|f| pp_cli::record::RecordStream::new(&mut stdout, f));
    let comparison = compare_streaming(
        &scenario,
        &args.algorithms,
        &options,
        args.repeat,
        |done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
            // Only for runs longer than a second, and only on a terminal.
            if !shown && 1.0 < started.elapsed().as_secs_f64() && std::io::IsTerminal::is_terminal(&std::io::stderr()) {
                bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
                shown = true;
            }
        },
        |record| match &mut stream {
            Some(s) => Ok(s.write(record)?),
            None => Ok(()),
        },
    )?;
    bar.finish_and_clear();
    if let Some(s) = &mut stream {
        s.finish()?;
    }
    pp_cli::cli::write_outputs(&scenario, &comparison, &args.out, !args.no_images)?;
    let records = comparison.records();
    let text = match args.format {
        Format::Table => pp_cli::record::to_table(&records)?,
        Format::Md => pp_cli::compare::to_markdown(&records),
        Format::Csv | Format::Jsonl => String::new(),
    };
    std::io::Write::write_all(&mut stdout, text.as_bytes())?;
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
    Ok(if comparison.optimal_planner_failed() {
        std::process::ExitCode::from(1)
    } else {
        std::process::ExitCode::SUCCESS
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use pp_cli::compare::{Comparison, Row, compare};
    use std::fmt::Write as _;

    fn fmt_ratio(r: Option<f64>) -> String {
        r.map_or_else(|| "-".to_owned(), |r| format!("{r:.4}"))
    }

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
        let mut b = compare(&scenario, &names, &opts, 2, |_, _| {}).unwrap();
        // Every run is its own row, seeded seed + run; these planners are deterministic.
        assert_eq!(b.rows.len(), 2 * a.rows.len());
        assert!(b.rows.iter().all(|r| r.seed == 7 + r.run));
        let second: Vec<Row> = b.rows.iter().filter(|r| r.run == 1).cloned().collect();
        b.rows.retain(|r| r.run == 0);
        assert_eq!(deterministic_columns(&a), deterministic_columns(&b));
        b.rows = second;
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

    /// The comparison table with every time (and time to the first solution) set to zero:
    /// times are not deterministic.
    fn table_without_times(mut c: Comparison) -> String {
        for r in &mut c.rows {
            r.report.time_us = 0.0;
            if let Some(t) = r.report.stats.get_mut("first_solution_us") {
                *t = 0.0;
            }
        }
        pp_cli::record::to_table(&c.records()).unwrap()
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
        let records = c.records();
        assert_eq!(records.len(), c.rows.len(), "one pair, one run: no summaries");
        let csv = pp_cli::record::to_csv(&records).unwrap();
        assert_eq!(csv.lines().count(), 1 + c.rows.len());
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let jsonl = pp_cli::record::to_jsonl(&records).unwrap();
        for (line, row) in jsonl.lines().zip(&c.rows) {
            let v: serde_json::Value = serde_json::from_str(line).unwrap();
            assert_eq!(v["algorithm"], row.report.algorithm.as_str());
            assert_eq!(v["nodes_explored"], row.report.nodes_explored);
            let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
            let mut want = header.clone();
            keys.sort_unstable();
            want.sort_unstable();
            assert_eq!(keys, want, "jsonl keys are the CSV header");
        }
        let md = pp_cli::compare::to_markdown(&records);
        assert!(md.contains("| astar |"));
        let table = pp_cli::record::to_table(&records).unwrap();
        assert!(table.starts_with("tiny — query 0"), "{table}");
    }
}
