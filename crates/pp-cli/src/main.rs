//! `pp`: plan on a map, compare planners, list them.

fn main() -> std::process::ExitCode {
    std::process::ExitCode::from(2)
}
