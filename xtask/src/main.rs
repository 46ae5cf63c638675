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
            eprintln!("error: {}", error_text(&e));
            std::process::ExitCode::from(2)
        }
    }
}

/// An error and its causes joined by `: `, each cause left out when the text so far already
/// ends with it (library errors that quote their source in their own message, such as
/// `problem 0: ...: {source}`, would otherwise print it twice).
fn error_text(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let part = cause.to_string();
        if text.is_empty() {
            text = part;
        } else if !text.ends_with(&part) {
            text.push_str(": ");
            text.push_str(&part);
        }
    }
    text
}

#[cfg(test)]
mod main_tests {
    use clap::Parser as _;

    /// Issue 17: zero, negative and non-finite flag values are refused by clap (exit 2) with
    /// the flag and the value, before any file is read.
    #[test]
    fn bad_flag_values_name_the_flag_and_the_value() {
        for (args, needle) in [
            (&["replan", "m.map", "--sensor-radius", "NaN"][..], "'NaN' for '--sensor-radius"),
            (&["replan", "m.map", "--sensor-radius", "-1"][..], "'-1' for '--sensor-radius"),
            (&["replan", "m.map", "--unknown", "-0.5"][..], "'-0.5' for '--unknown"),
            (&["replan", "m.map", "--every", "0"][..], "'0' for '--every"),
            (
                &["chase", "m.map", "--from", "0,0", "--target", "1,1", "--target-period", "0"][..],
                "'0' for '--target-period",
            ),
        ] {
            let e = super::Cli::try_parse_from([&["xtask"][..], args].concat()).unwrap_err();
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().contains(needle), "{args:?}: {e}");
        }
    }

    #[test]
    fn a_cause_quoted_by_its_error_is_printed_once() {
        /// As thiserror's `#[error("problem 0: {source}")]` with a `source` field.
        #[derive(Debug)]
        struct Outer {
            source: std::io::Error,
        }
        impl std::fmt::Display for Outer {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "problem 0: {}", self.source)
            }
        }
        impl std::error::Error for Outer {
            fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
                Some(&self.source)
            }
        }
        let quoted = anyhow::Error::new(Outer { source: std::io::Error::other("goal is blocked") });
        assert_eq!(super::error_text(&quoted), "problem 0: goal is blocked");
        let chained = anyhow::Error::new(std::io::Error::other("no such file")).context("reading a.map");
        assert_eq!(super::error_text(&chained), "reading a.map: no such file");
    }
}
