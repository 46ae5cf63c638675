//! `cargo xtask proptest`: the property tests with many cases.
//!
//! `cargo test` runs each property with a small number of cases so the suite stays quick;
//! this command re-runs the property suites (A* = Dijkstra, BFS = Dijkstra on unit costs,
//! weighted A* within its bound, bidirectional A* = Dijkstra, path validity, EDT against
//! brute force, ...) in release mode with `PROPTEST_CASES` of at least 2000.

use std::process::Command;

use anyhow::{Context as _, bail};

/// Options of `proptest`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Cases per property (`PROPTEST_CASES`); at least 2000 unless `--quick`.
    #[arg(long, default_value_t = 2000)]
    pub cases: u32,
    /// Crates whose tests to run (repeatable). Default: the grid-search crates.
    #[arg(long = "crate", value_name = "CRATE")]
    pub crates: Vec<String>,
}

/// The crates whose property tests `cargo xtask proptest` runs by default.
pub const DEFAULT_CRATES: [&str; 2] = ["pp-grid", "pp-graph-search"];

/// Runs `proptest`.
///
/// # Errors
/// When cargo cannot be started or a property fails.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    if args.cases < 2000 {
        eprintln!("note: {} cases per property (the conformance bar is 2000)", args.cases);
    }
    let crates: Vec<String> = if args.crates.is_empty() {
        DEFAULT_CRATES.iter().map(|s| (*s).to_owned()).collect()
    } else {
        args.crates.clone()
    };
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let mut cmd = Command::new(cargo);
    cmd.args(["test", "--release", "--tests"]);
    for c in &crates {
        cmd.args(["-p", c]);
    }
    cmd.env("PROPTEST_CASES", args.cases.to_string());
    eprintln!("running property tests of {} with PROPTEST_CASES={}", crates.join(", "), args.cases);
    let status = cmd.status().context("starting cargo test")?;
    if !status.success() {
        bail!("property tests failed ({status})");
    }
    Ok(std::process::ExitCode::SUCCESS)
}
