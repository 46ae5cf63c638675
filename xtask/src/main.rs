//! The pp command line. `cargo xtask <command>`; see `cargo xtask --help`.

mod bench;
mod chase;
mod compare;
mod fuzz; // issue 17: `cargo xtask fuzz` (cargo-fuzz targets of fuzz/, corpus replay test)
mod gen_city;
mod movingai;
mod plan;
mod problems;
mod proptest;
mod replan;
mod scen;
mod sweep;

use clap::{Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(name = "xtask", about = "pp: compare, run and check path planners")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run every planner on the same scenario and compare them (default: the city map).
    Compare(compare::Args),
    /// Regenerate the embedded default city map and its scenario in fixtures/.
    GenCity(gen_city::Args),
    /// Run every problem of one Moving AI scenario file (2D or 3D).
    Scen(scen::Args),
    /// Check every Moving AI scenario file under a folder against its optimal lengths.
    Movingai(movingai::Args),
    /// Run sampling, reactive or visibility-graph planners on a continuous scenario (2D, 3D, planar arm).
    Plan(plan::Args),
    /// Random maps of growing size: time and nodes explored per planner, CSV and plots.
    Sweep(sweep::Args),
    /// Run the property tests with PROPTEST_CASES >= 2000.
    Proptest(proptest::Args),
    /// Replanning on a map whose obstacles are partly unknown: D*, D* Lite, LPA*, repeated A*.
    Replan(replan::Args),
    /// Catch a target moving along a given or random trajectory: Moving Target D* Lite vs repeated A*.
    Chase(chase::Args),
    /// Benchmark grid planners on Moving AI maps against the `pathfinding` crate.
    Bench(bench::Args),
    /// Run the cargo-fuzz targets of fuzz/ (stable toolchain via RUSTC_BOOTSTRAP=1).
    Fuzz(fuzz::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Compare(args) => compare::run(args),
        Command::GenCity(args) => gen_city::run(args).map(|()| std::process::ExitCode::SUCCESS),
        Command::Scen(args) => scen::run(args),
        Command::Movingai(args) => movingai::run(args),
        Command::Plan(args) => plan::run(args),
        Command::Proptest(args) => proptest::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Replan(args) => replan::run(args),
        Command::Chase(args) => chase::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Fuzz(args) => fuzz::run(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::from(2)
        }
    }
}
