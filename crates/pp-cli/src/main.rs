//! `pp`: plan on a map, compare planners, list them. See `pp --help` and docs/output.md.

fn main() -> std::process::ExitCode {
    pp_cli::cli::main()
}
