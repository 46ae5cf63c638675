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
    /// Run only rows 0, K, 2K, ... of each file (K >= 1).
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

/// The scenario files under `dir`: symlinks are followed but every real folder is entered
/// and every real file listed once (`pp_grid::find_files`), so a self-link or a link to a
/// parent neither loops nor runs a file twice.
fn find_scenarios(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    Ok(pp_facade::grid::find_files(dir, problems::is_scenario_file)?)
}

fn run_map(scen: &Path, root: &Path, algorithms: &[Algorithm], args: &Args) -> anyhow::Result<MapReport> {
    let name = scen.strip_prefix(root).unwrap_or(scen).to_string_lossy().into_owned();
    let map =
        problems::map_for_scenario(scen).with_context(|| format!("{}: not a scenario file name", scen.display()))?;
    let mut report = MapReport { name, cells: 0, note: None, tallies: Vec::new() };
    // Check the size from the header before loading: a skipped map costs nothing.
    let cells: u64 = if map.extension().is_some_and(|e| e == "3dmap") {
        pp_facade::grid::voxel::read_3dmap_size(&map)?.iter().map(|&d| u64::from(d)).product()
    } else {
        let (w, h) = pp_facade::grid::movingai::read_map_size(&map)?;
        u64::from(w) * u64::from(h)
    };
    report.cells = usize::try_from(cells).unwrap_or(usize::MAX);
    if args.max_cells < report.cells {
        report.note = Some(format!("skipped: {} cells > --max-cells {}", report.cells, args.max_cells));
        return Ok(report);
    }
    let set = problems::load(&map, scen)?;
    report.cells = set.n_cells();
    let mut state = SearchState::new();
    for &a in algorithms {
        let mut t = Tally::default();
        for id in (0..set.len()).step_by(args.every) {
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
/// Bad input: unreadable folder, malformed files, unknown algorithm names, `--every 0`,
/// `--threads 0`, `--max-cells 0`. Exit status 1 also when a scenario file had no row run
/// (all skipped) or every map was past `--max-cells`.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    if args.every == 0 {
        anyhow::bail!("--every 0: expected a row step of at least 1");
    }
    if args.threads == Some(0) {
        anyhow::bail!("--threads 0: expected at least 1 worker thread");
    }
    if args.max_cells == 0 {
        anyhow::bail!("--max-cells 0: expected at least 1 (every map would be skipped)");
    }
    let algorithms = problems::parse_algorithms(&args.algorithms, &problems::optimal_algorithms())?;
    let files = find_scenarios(&args.dir)?;
    if files.is_empty() {
        anyhow::bail!("{}: no *.map.scen or *.3dscen files found", args.dir.display());
    }
    // No more workers than files: a huge --threads starts no idle threads.
    let threads =
        args.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())).min(files.len());
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, anyhow::Result<MapReport>)>> = Mutex::new(Vec::new());
    let start = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..threads {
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
    let mut nothing_run = Vec::new();
    let mut skipped_maps = 0usize;
    let mut totals: Vec<(Algorithm, Tally)> = algorithms.iter().map(|&a| (a, Tally::default())).collect();
    for (_, r) in results {
        let r = r?;
        if let Some(note) = &r.note {
            println!("{:<36} {note}", r.name);
            skipped_maps += 1;
            continue;
        }
        if r.tallies.iter().all(|(_, t)| t.problems == 0) {
            nothing_run.push(r.name.clone());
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
    for name in &nothing_run {
        eprintln!("{name}: no problem was run (every row skipped: start or goal not passable)");
    }
    // Every map past --max-cells: nothing was checked, which is not a pass.
    let none_checked = skipped_maps == files.len();
    if none_checked {
        eprintln!("every map has more cells than --max-cells {}: nothing was checked", args.max_cells);
    }
    if total_mismatches == 0 && nothing_run.is_empty() && !none_checked {
        Ok(std::process::ExitCode::SUCCESS)
    } else {
        if 0 < total_mismatches {
            eprintln!("{total_mismatches} mismatches by optimal planners");
        }
        Ok(std::process::ExitCode::from(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::process::ExitCode;

    fn args(dir: PathBuf) -> Args {
        Args { dir, algorithms: vec!["astar".into()], every: 1, max_cells: 1 << 25, threads: Some(1) }
    }

    #[cfg(unix)]
    #[test]
    fn symlink_cycles_run_each_file_once_and_zero_values_are_errors() {
        let dir = std::env::temp_dir().join(format!("pp_xtask_movingai_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub/t.map"), "type octile\nheight 1\nwidth 3\nmap\n...\n").unwrap();
        std::fs::write(dir.join("sub/t.map.scen"), "version 1\n0\tt.map\t3\t1\t0\t0\t2\t0\t2.00000000\n").unwrap();
        // A self-link and a link to the parent: the walk used to recurse until the path
        // grew too long and ran the file dozens of times.
        std::os::unix::fs::symlink(".", dir.join("sub/self")).unwrap();
        std::os::unix::fs::symlink(&dir, dir.join("sub/parent")).unwrap();
        let files = find_scenarios(&dir).unwrap();
        assert_eq!(files, vec![dir.join("sub/t.map.scen")]);
        assert_eq!(run(&args(dir.clone())).unwrap(), ExitCode::SUCCESS);
        let e = run(&Args { every: 0, ..args(dir.clone()) }).unwrap_err().to_string();
        assert_eq!(e, "--every 0: expected a row step of at least 1");
        assert!(run(&Args { threads: Some(0), ..args(dir.clone()) }).is_err());
        // Zero cells allowed is refused; every map past the limit is not a pass.
        let e = run(&Args { max_cells: 0, ..args(dir.clone()) }).unwrap_err().to_string();
        assert_eq!(e, "--max-cells 0: expected at least 1 (every map would be skipped)");
        assert_eq!(run(&Args { max_cells: 2, ..args(dir.clone()) }).unwrap(), ExitCode::from(1));
        // A huge --threads starts no more workers than files.
        assert_eq!(run(&Args { threads: Some(usize::MAX), ..args(dir.clone()) }).unwrap(), ExitCode::SUCCESS);
        // Every row skipped (start in trees): not a pass.
        std::fs::write(dir.join("sub/t.map"), "type octile\nheight 1\nwidth 3\nmap\nT..\n").unwrap();
        assert_eq!(run(&args(dir.clone())).unwrap(), ExitCode::from(1));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
