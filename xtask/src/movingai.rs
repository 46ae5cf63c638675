//! `cargo xtask movingai DIR`: every Moving AI scenario file under a folder, checked
//! against its optimal lengths.
//!
//! Prints per map and algorithm: problems run, mismatches, skipped rows, mean nodes
//! expanded and total time. Exit status 1 on any mismatch by an optimal planner.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::Context as _;
use pp_facade::search::{Algorithm, SearchState};

use crate::problems;

/// Options of `movingai`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folder searched recursively for `*.map.scen` and `*.3dscen` files.
    pub dir: PathBuf,
    /// Algorithms to run (repeatable); default: the optimal ones.
    #[arg(long = "algorithm", value_name = "NAME")]
    pub algorithms: Vec<String>,
    /// Run only rows 0, K, 2K, ... of each file.
    #[arg(long, default_value_t = 1)]
    pub every: usize,
    /// Skip maps with more cells than this (reported as skipped). Default 2^25: the 89 M
    /// voxel `A1` map would need ~1.4 GB of search state per thread.
    #[arg(long, default_value_t = 1 << 25)]
    pub max_cells: usize,
    /// Worker threads (maps run in parallel). Default: the machine's cores.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Totals of one algorithm on one map.
#[derive(Debug, Default, Clone)]
struct Tally {
    problems: usize,
    mismatches: usize,
    skipped: usize,
    expanded: u64,
    time_us: f64,
    first_mismatch: Option<String>,
}

struct MapReport {
    name: String,
    cells: usize,
    note: Option<String>,
    tallies: Vec<(Algorithm, Tally)>,
}

fn find_scenarios(dir: &Path, out: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    let entries = std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))?;
    for entry in entries {
        let path = entry?.path();
        if path.is_dir() {
            find_scenarios(&path, out)?;
        } else if problems::is_scenario_file(&path) {
            out.push(path);
        }
    }
    Ok(())
}

fn run_map(scen: &Path, root: &Path, algorithms: &[Algorithm], args: &Args) -> anyhow::Result<MapReport> {
    let name = scen.strip_prefix(root).unwrap_or(scen).to_string_lossy().into_owned();
    let map =
        problems::map_for_scenario(scen).with_context(|| format!("{}: not a scenario file name", scen.display()))?;
    let mut report = MapReport { name, cells: 0, note: None, tallies: Vec::new() };
    // Check the size from the header before loading: a skipped map costs nothing.
    let set = problems::load(&map, scen)?;
    report.cells = set.n_cells();
    if args.max_cells < report.cells {
        report.note = Some(format!("skipped: {} cells > --max-cells {}", report.cells, args.max_cells));
        return Ok(report);
    }
    let mut state = SearchState::new();
    for &a in algorithms {
        let mut t = Tally::default();
        for id in (0..set.len()).step_by(args.every.max(1)) {
            let r = problems::run_row(&set, id, a, &mut state)?;
            if r.skipped {
                t.skipped += 1;
                continue;
            }
            t.problems += 1;
            t.expanded += r.expanded as u64;
            t.time_us += r.time_us;
            if !r.matches {
                t.mismatches += 1;
                if t.first_mismatch.is_none() {
                    t.first_mismatch = Some(format!(
                        "row {id}: {:?} -> {:?} cost {:?}, optimal {}",
                        r.start, r.goal, r.cost, r.optimal
                    ));
                }
            }
        }
        report.tallies.push((a, t));
    }
    Ok(report)
}

/// Runs `movingai`.
///
/// # Errors
/// Bad input: unreadable folder, malformed files, unknown algorithm names.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    let algorithms = problems::parse_algorithms(&args.algorithms, &problems::optimal_algorithms())?;
    let mut files = Vec::new();
    find_scenarios(&args.dir, &mut files)?;
    files.sort();
    if files.is_empty() {
        anyhow::bail!("{}: no *.map.scen or *.3dscen files found", args.dir.display());
    }
    let threads = args.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())).max(1);
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, anyhow::Result<MapReport>)>> = Mutex::new(Vec::new());
    let start = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..threads.min(files.len()) {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(f) = files.get(i) else { break };
                    let r = run_map(f, &args.dir, &algorithms, args);
                    results.lock().unwrap_or_else(std::sync::PoisonError::into_inner).push((i, r));
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner);
    results.sort_by_key(|(i, _)| *i);
    println!(
        "{:<36} {:<22} {:>8} {:>10} {:>7} {:>12} {:>10}",
        "map", "algorithm", "problems", "mismatches", "skipped", "mean_expand", "time_ms"
    );
    let mut total_mismatches = 0;
    let mut totals: Vec<(Algorithm, Tally)> = algorithms.iter().map(|&a| (a, Tally::default())).collect();
    for (_, r) in results {
        let r = r?;
        if let Some(note) = &r.note {
            println!("{:<36} {note}", r.name);
            continue;
        }
        for (a, t) in &r.tallies {
            println!(
                "{:<36} {:<22} {:>8} {:>10} {:>7} {:>12.1} {:>10.1}",
                r.name,
                a.name(),
                t.problems,
                t.mismatches,
                t.skipped,
                t.expanded as f64 / t.problems.max(1) as f64,
                t.time_us / 1e3
            );
            if let Some(m) = &t.first_mismatch {
                println!("    first mismatch: {m}");
            }
            if a.is_optimal() {
                total_mismatches += t.mismatches;
            }
            if let Some((_, tot)) = totals.iter_mut().find(|(b, _)| b == a) {
                tot.problems += t.problems;
                tot.mismatches += t.mismatches;
                tot.skipped += t.skipped;
                tot.expanded += t.expanded;
                tot.time_us += t.time_us;
            }
        }
    }
    for (a, t) in &totals {
        println!(
            "{:<36} {:<22} {:>8} {:>10} {:>7} {:>12.1} {:>10.1}",
            "TOTAL",
            a.name(),
            t.problems,
            t.mismatches,
            t.skipped,
            t.expanded as f64 / t.problems.max(1) as f64,
            t.time_us / 1e3
        );
    }
    eprintln!("{} scenario files in {:.1} s on {threads} threads", files.len(), start.elapsed().as_secs_f64());
    if total_mismatches == 0 {
        Ok(std::process::ExitCode::SUCCESS)
    } else {
        eprintln!("{total_mismatches} mismatches by optimal planners");
        Ok(std::process::ExitCode::from(1))
    }
}
