//! `cargo xtask plan SCENARIO --algorithm NAME`: run planners on a scenario of any space
//! (grid, voxel, continuous 2D and 3D, planar arm) and print one record per query and run.
//!
//! Loading and validation are [`pp_facade::Scenario::load`]'s, running and the records are
//! `pp_cli`'s (what `pp plan` does): the record schema of docs/output.md, one run record
//! per query, planner and run (seed = `--seed` + run), then median and mean summaries when
//! there is more than one run. Bad input is a [`FacadeError`] naming the file and line; the
//! command then exits with status 2.

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::PathBuf;

use anyhow::bail;
pub use pp_cli::record::Format;
#[cfg(test)]
use pp_cli::record::Record;
use pp_facade::{FacadeError, RunOptions, Scenario};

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

/// Reads a scenario of any space.
///
/// # Errors
/// [`FacadeError`] naming the file and line.
pub fn load(path: &std::path::Path) -> Result<Scenario, FacadeError> {
    Scenario::load(path)
}

/// Runs every algorithm on every query, `runs` times each (seed = `seed` + r), and returns
/// the comparison (query-major, then planner, then run).
///
/// # Errors
/// An unknown or inapplicable algorithm, parameters for no planner, bad parameters (naming
/// their line), a planner rejecting its input, `runs` = 0 or a seed overflow.
pub fn comparison(
    scenario: &Scenario,
    algorithms: &[String],
    seed: u64,
    runs: u64,
    overrides: &BTreeMap<String, toml::Table>,
) -> anyhow::Result<pp_cli::compare::Comparison> {
    if runs == 0 {
        bail!("--runs must be at least 1");
    }
    if seed.checked_add(runs - 1).is_none() {
        bail!("--seed {seed} + --runs {runs} overflows u64");
    }
    if algorithms.is_empty() {
        bail!("--algorithm: name at least one planner");
    }
    let options = RunOptions { seed, record: false, params: overrides.clone() };
    pp_cli::compare::compare(scenario, algorithms, &options, runs, |_, _| {})
}

/// The run records of [`comparison`], one per query, planner and run.
///
/// # Errors
/// As [`comparison`].
#[cfg(test)]
pub fn plan(
    scenario: &Scenario,
    algorithms: &[String],
    seed: u64,
    runs: u64,
    overrides: &BTreeMap<String, toml::Table>,
) -> anyhow::Result<Vec<Record>> {
    let c = comparison(scenario, algorithms, seed, runs, overrides)?;
    Ok(c.rows.iter().map(|row| c.record(row)).collect())
}

/// Runs `plan`.
///
/// # Errors
/// Bad input (exit status 2 from `main`), or a write failure.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    let overrides = pp_cli::compare::parse_params(&args.params)?;
    let scenario = load(&args.scenario)?;
    let c = comparison(&scenario, &args.algorithms, args.seed, args.runs, &overrides)?;
    let text = pp_cli::record::render(&c.records(), args.format)?;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(std::process::ExitCode::SUCCESS)
}

#[cfg(test)]
#[path = "plan_tests.rs"]
mod tests;
