//! `cargo xtask scen MAP SCEN`: every problem of one Moving AI scenario file.

use std::io::Write as _;
use std::path::PathBuf;

use pp_facade::search::SearchState;

use crate::problems::{self, RowResult};

/// Options of `scen`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map (`.map` or `.3dmap`).
    pub map: PathBuf,
    /// The scenario file (`.map.scen` or `.3dscen`).
    pub scen: PathBuf,
    /// Algorithms to run (repeatable); default: the optimal ones.
    #[arg(long = "algorithm", value_name = "NAME")]
    pub algorithms: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Run only rows 0, K, 2K, ...
    #[arg(long, default_value_t = 1)]
    pub every: usize,
}

/// Output formats of `scen`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Format {
    /// A human table, one line per problem and algorithm, then totals.
    Table,
    /// One JSON object per problem and algorithm.
    Jsonl,
}

#[derive(serde::Serialize)]
struct JsonRow<'a> {
    map: String,
    #[serde(flatten)]
    row: &'a RowResult,
}

/// Runs `scen`. Exit status 1 when an optimal planner misses an optimal length.
///
/// # Errors
/// Bad input: unreadable or malformed files, unknown algorithm names.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    let algorithms = problems::parse_algorithms(&args.algorithms, &problems::optimal_algorithms())?;
    let set = problems::load(&args.map, &args.scen)?;
    let map_name = args.map.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let mut state = SearchState::new();
    let mut out = std::io::stdout().lock();
    let mut mismatches = 0usize;
    if matches!(args.format, Format::Table) {
        writeln!(
            out,
            "{:>6} {:<22} {:>14} {:>14} {:>5} {:>9} {:>6} {:>10}",
            "id", "algorithm", "cost", "optimal", "ok", "expanded", "cells", "time_us"
        )?;
    }
    let every = args.every.max(1);
    for id in (0..set.len()).step_by(every) {
        for &a in &algorithms {
            let r = problems::run_row(&set, id, a, &mut state)?;
            if a.is_optimal() && !r.skipped && !r.matches {
                mismatches += 1;
            }
            match args.format {
                Format::Jsonl => {
                    serde_json::to_writer(&mut out, &JsonRow { map: map_name.clone(), row: &r })?;
                    writeln!(out)?;
                }
                Format::Table => {
                    let cost = r.cost.map_or_else(|| "none".to_owned(), |c| format!("{c:.6}"));
                    let ok = if r.skipped {
                        "skip"
                    } else if r.matches {
                        "yes"
                    } else {
                        "NO"
                    };
                    writeln!(
                        out,
                        "{:>6} {:<22} {:>14} {:>14.6} {:>5} {:>9} {:>6} {:>10.1}",
                        r.id, r.algorithm, cost, r.optimal, ok, r.expanded, r.path_cells, r.time_us
                    )?;
                }
            }
        }
    }
    if mismatches == 0 {
        Ok(std::process::ExitCode::SUCCESS)
    } else {
        eprintln!("{mismatches} mismatches against the optimal lengths");
        Ok(std::process::ExitCode::from(1))
    }
}
