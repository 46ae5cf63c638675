//! `cargo xtask fuzz [--target T] [--seconds S]`: runs the cargo-fuzz targets of `fuzz/`
//! (coverage-guided, libFuzzer) one after another, and prints executions and crashes per
//! target.
//!
//! libFuzzer needs nightly-only compiler flags (`-Zsanitizer`, `-Cpasses=sancov-module`);
//! this command sets `RUSTC_BOOTSTRAP=1` so the stable toolchain accepts them (needs
//! `cargo install cargo-fuzz`). New inputs go to `target/fuzz-corpus/TARGET`, the committed
//! seeds in `fuzz/corpus/TARGET` are read only; crashes land in `fuzz/artifacts/TARGET`
//! and each becomes a seed plus a regression test.
//!
//! The bodies are in `fuzz/src/bodies.rs`, compiled here too: the test below replays every
//! committed corpus file through them on the stable toolchain, without cargo-fuzz (CI).

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context as _, bail};

#[path = "../../fuzz/src/bodies.rs"]
#[cfg_attr(not(test), allow(dead_code))]
mod bodies;

/// Options of `fuzz`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Run only this target (repeatable); default: all of them.
    #[arg(long = "target", value_name = "NAME")]
    pub targets: Vec<String>,
    /// Seconds of fuzzing per target (>= 1).
    #[arg(long, default_value_t = 60)]
    pub seconds: u64,
}

/// The workspace root (the parent of xtask's manifest folder).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// `stat::number_of_executed_units: N` from libFuzzer's final statistics.
fn executions(stderr: &str) -> Option<u64> {
    stderr
        .lines()
        .rev()
        .find_map(|l| l.strip_prefix("stat::number_of_executed_units:"))
        .and_then(|v| v.trim().parse().ok())
}

/// Runs `fuzz`. Exit status 1 when a target crashed.
///
/// # Errors
/// Unknown target names, `--seconds 0`, cargo-fuzz missing or failing to build.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    if args.seconds == 0 {
        bail!("--seconds 0: expected at least 1 second per target");
    }
    let names: Vec<&str> = bodies::TARGETS.iter().map(|(n, _)| *n).collect();
    for t in &args.targets {
        if !names.contains(&t.as_str()) {
            bail!("--target {t}: unknown, expected one of {}", names.join(", "));
        }
    }
    let chosen: Vec<&str> =
        if args.targets.is_empty() { names } else { args.targets.iter().map(String::as_str).collect() };
    let root = root();
    let mut crashed = 0;
    println!("{:<16} {:>14} {:>8} {:>8}", "target", "executions", "seconds", "crash");
    for name in chosen {
        let work = root.join("target/fuzz-corpus").join(name);
        std::fs::create_dir_all(&work).with_context(|| format!("creating {}", work.display()))?;
        let seeds = root.join("fuzz/corpus").join(name);
        let clock = std::time::Instant::now();
        let out = Command::new("cargo")
            .current_dir(&root)
            .env("RUSTC_BOOTSTRAP", "1")
            .args(["fuzz", "run", "--fuzz-dir", "fuzz", "--sanitizer", "none", "--debug-assertions", name])
            .arg(&work)
            .arg(&seeds)
            .arg("--")
            .arg(format!("-max_total_time={}", args.seconds))
            .args(["-print_final_stats=1", "-max_len=4096", "-timeout=10", "-rss_limit_mb=2048"])
            .output()
            .context("running `cargo fuzz` (install it with `cargo install cargo-fuzz`)")?;
        let stderr = String::from_utf8_lossy(&out.stderr);
        let n = executions(&stderr);
        let crash = !out.status.success();
        if crash && n.is_none() {
            eprintln!("{stderr}");
            bail!("cargo fuzz run {name} failed before fuzzing (see above)");
        }
        if crash {
            crashed += 1;
            let tail: Vec<&str> = stderr.lines().rev().take(40).collect();
            eprintln!("{}", tail.into_iter().rev().collect::<Vec<_>>().join("\n"));
        }
        println!(
            "{name:<16} {:>14} {:>8.0} {:>8}",
            n.map_or_else(|| "?".into(), |n| n.to_string()),
            clock.elapsed().as_secs_f64(),
            if crash { "YES" } else { "no" }
        );
    }
    Ok(if crashed == 0 { std::process::ExitCode::SUCCESS } else { std::process::ExitCode::from(1) })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// CI: every committed corpus file through the same bodies the fuzzer runs.
    #[test]
    fn corpora_replay_without_panics() {
        let corpus = root().join("fuzz/corpus");
        let n = bodies::replay(&corpus);
        for (name, _) in bodies::TARGETS {
            let dir = corpus.join(name);
            let count = std::fs::read_dir(&dir).map_or(0, Iterator::count);
            assert!(0 < count, "no seeds in {}", dir.display());
        }
        assert!(bodies::TARGETS.len() <= n);
    }

    #[test]
    fn final_stats_are_read() {
        assert_eq!(executions("#1 INITED\nstat::number_of_executed_units: 123456\nstat::x: 1\n"), Some(123_456));
        assert_eq!(executions("no stats"), None);
    }

    #[test]
    fn zero_seconds_and_unknown_targets_are_errors() {
        let e = run(&Args { targets: vec![], seconds: 0 }).unwrap_err().to_string();
        assert_eq!(e, "--seconds 0: expected at least 1 second per target");
        let e = run(&Args { targets: vec!["nope".into()], seconds: 1 }).unwrap_err().to_string();
        assert!(e.starts_with("--target nope: unknown"), "{e}");
    }
}
