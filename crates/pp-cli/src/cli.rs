//! The `pp` command line: `pp plan`, `pp compare`, `pp planners`.
//!
//! Exit status: 0 when a path was found (every run of `pp plan`; every query by some
//! planner in `pp compare`), 1 when not, 2 on bad input, with the error (naming the file,
//! line and value) on stderr.
//!
//! ```
//! let map = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/maze.txt");
//! let (code, out) = pp_cli::cli::run_to_string(["pp", "plan", map, "--from", "0,0", "--to", "19,10", "--format", "csv"]);
//! assert_eq!(code, 0, "{out}");
//! assert!(out.starts_with("kind,statistic,scenario"));
//! ```

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context as _;
use clap::{Parser, Subcommand};
use pp_facade::{RunOptions, Scenario};

use crate::compare::{Comparison, compare_streaming, parse_params};
use crate::input::{Input, default_algorithm, load};
use crate::record::{Format, RecordStream, render};

/// The `pp` command.
#[derive(Debug, Parser)]
#[command(
    name = "pp",
    version,
    about = "Plan paths on maps and scenarios, compare planners, list them",
    after_help = "Exit status: 0 a path was found, 1 no path, 2 bad input.\nOutput fields: docs/output.md."
)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Plan on a map (`--from`, `--to`) or a scenario file: one record per query, planner and run.
    Plan(PlanArgs),
    /// Run every planner (or those named) on a scenario's queries: runs, summaries, pictures.
    Compare(CompareArgs),
    /// List the planners: names, the spaces they take, their parameters and defaults.
    Planners(PlannersArgs),
}

/// What `plan` and `compare` share beyond the input.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Seed of randomised planners; run r uses seed + r.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Runs per planner and query, each its own record (seeded), plus median and mean
    /// summary records. At least 1; queries × planners × N at most 1,000,000
    /// (`pp_cli::compare::MAX_RUNS`).
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub repeat: u64,
    /// Output format on standard output (`ompl-log`: OMPL's benchmark log of the runs).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write pictures (SVG, GIF), `index.html` and `report.{md,csv,json}` to this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// A planner parameter, `NAME.KEY=VALUE` with VALUE in TOML (repeatable), for example
    /// `--param weighted-astar.weight=3`; `pp planners` lists them.
    #[arg(long = "param", value_name = "NAME.KEY=VALUE")]
    pub params: Vec<String>,
}

/// Options of `pp plan`.
#[derive(Debug, Clone, clap::Args)]
pub struct PlanArgs {
    /// The map or scenario.
    #[command(flatten)]
    pub input: Input,
    /// Planner (repeatable). Default: `astar` on grids, `rrt-connect` in continuous
    /// worlds and joint spaces.
    #[arg(long = "algorithm", value_name = "NAME")]
    pub algorithms: Vec<String>,
    /// Seeds, repeats, format, output folder, parameters.
    #[command(flatten)]
    pub run: RunArgs,
}

/// Options of `pp compare`.
#[derive(Debug, Clone, clap::Args)]
pub struct CompareArgs {
    /// The scenario (or a map with `--from`, `--to`).
    #[command(flatten)]
    pub input: Input,
    /// Planners to run (repeatable). Default: every registered planner that applies.
    #[arg(long = "algorithm", value_name = "NAME")]
    pub algorithms: Vec<String>,
    /// Seeds, repeats, format, output folder, parameters.
    #[command(flatten)]
    pub run: RunArgs,
}

/// Options of `pp planners`.
#[derive(Debug, Clone, clap::Args)]
pub struct PlannersArgs {
    /// `table` or `jsonl` (one object per planner).
    #[arg(long, value_enum, default_value_t = PlannersFormat::Table)]
    pub format: PlannersFormat,
}

/// Formats of `pp planners`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlannersFormat {
    /// A line per planner, then its parameters indented.
    Table,
    /// One JSON object per planner: `name`, `family`, `optimal`, `spaces`,
    /// `unit_grid_only`, `params` (`key`, `default`, `doc`).
    Jsonl,
}

/// One planner as `pp planners --format jsonl` prints it.
#[derive(Debug, serde::Serialize)]
struct PlannerLine {
    name: &'static str,
    family: &'static str,
    optimal: bool,
    spaces: Vec<&'static str>,
    unit_grid_only: bool,
    params: Vec<ParamLine>,
}

#[derive(Debug, serde::Serialize)]
struct ParamLine {
    key: &'static str,
    default: &'static str,
    doc: &'static str,
}

/// The text of `pp planners`.
///
/// # Errors
/// Never in practice (serialising plain data).
///
/// ```
/// use pp_cli::cli::{PlannersFormat, planners_text};
/// let text = planners_text(PlannersFormat::Jsonl).unwrap();
/// assert_eq!(text.lines().count(), pp_facade::planners().len());
/// assert!(planners_text(PlannersFormat::Table).unwrap().contains("weight"));
/// ```
pub fn planners_text(format: PlannersFormat) -> anyhow::Result<String> {
    use std::fmt::Write as _;
    let mut s = String::new();
    for p in pp_facade::planners() {
        let line = PlannerLine {
            name: p.name,
            family: p.family,
            optimal: p.optimal,
            spaces: p.applies_to.iter().map(|k| k.name()).collect(),
            unit_grid_only: p.unit_grid_only,
            params: p.params.iter().map(|d| ParamLine { key: d.key, default: d.default, doc: d.doc }).collect(),
        };
        match format {
            PlannersFormat::Jsonl => {
                s.push_str(&serde_json::to_string(&line)?);
                s.push('\n');
            }
            PlannersFormat::Table => {
                let optimal = if line.optimal { ", optimal" } else { "" };
                let unit = if line.unit_grid_only { " (unit-cost 8-connected grids)" } else { "" };
                let _ =
                    writeln!(s, "{:<24} {}{optimal}; spaces: {}{unit}", line.name, line.family, line.spaces.join(", "));
                for d in &line.params {
                    let _ = writeln!(s, "    {} = {}  {}", d.key, d.default, d.doc);
                }
            }
        }
    }
    Ok(s)
}

/// Runs the comparison of `plan` or `compare` and writes the output folder. In `jsonl` and
/// `csv` the records go to `out` as they are produced, a flushed line each (a stopped run
/// keeps what it printed); the other formats are written once every run is done.
fn run_comparison(
    scenario: &Scenario,
    algorithms: &[String],
    args: &RunArgs,
    out: &mut dyn std::io::Write,
) -> anyhow::Result<Comparison> {
    let options = RunOptions { seed: args.seed, record: args.out.is_some(), params: parse_params(&args.params)? };
    // An output folder that cannot be made fails before any run, not after the table.
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("--out {}: creating the folder", dir.display()))?;
    }
    let mut out = Closable::new(out);
    let c = if matches!(args.format, Format::Jsonl | Format::Csv) {
        let mut stream = RecordStream::new(&mut out, args.format).context("jsonl and csv are streamed")?;
        let c = compare_streaming(
            scenario,
            algorithms,
            &options,
            args.repeat,
            |_, _| {},
            |record| Ok(stream.write(record)?),
        )?;
        stream.finish()?;
        c
    } else {
        let c = compare_streaming(scenario, algorithms, &options, args.repeat, |_, _| {}, |_| Ok(()))?;
        out.write_all(render(&c.records(), args.format)?.as_bytes())?;
        out.flush()?;
        c
    };
    if let Some(dir) = &args.out {
        write_outputs(scenario, &c, dir, true)?;
    }
    Ok(c)
}

/// A writer that turns a closed pipe (`pp ... | head`) into silence: the run goes on to its
/// exit status, and nothing more is written.
struct Closable<'a> {
    out: &'a mut dyn std::io::Write,
    closed: bool,
}

impl<'a> Closable<'a> {
    fn new(out: &'a mut dyn std::io::Write) -> Self {
        Closable { out, closed: false }
    }

    fn guard(&mut self, r: std::io::Result<()>) -> std::io::Result<()> {
        match r {
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                self.closed = true;
                Ok(())
            }
            other => other,
        }
    }
}

impl std::io::Write for Closable<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.closed {
            return Ok(buf.len());
        }
        let r = self.out.write_all(buf);
        self.guard(r).map(|()| buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if self.closed {
            return Ok(());
        }
        let r = self.out.flush();
        self.guard(r)
    }
}

/// Writes `report.md`, `report.csv`, `report.json` (an array of the records) and, when
/// `images`, the pictures and `index.html` of a comparison into `out`.
///
/// # Errors
/// When the folder or a file cannot be written, or a renderer rejects its input.
///
/// ```
/// let s = pp_facade::Scenario::parse("[map]\nascii_inline = \"...\"\n[[query]]\nstart = [0, 0]\ngoal = [2, 0]\n", "t.toml".as_ref()).unwrap();
/// let c = pp_cli::compare::compare(&s, &["astar".to_owned()], &Default::default(), 1, |_, _| {}).unwrap();
/// let out = std::env::temp_dir().join(format!("pp-cli-doc-{}", std::process::id()));
/// pp_cli::cli::write_outputs(&s, &c, &out, false).unwrap();
/// assert!(std::fs::read_to_string(out.join("report.csv")).unwrap().starts_with("kind,"));
/// std::fs::remove_dir_all(&out).unwrap();
/// ```
pub fn write_outputs(scenario: &Scenario, c: &Comparison, out: &Path, images: bool) -> anyhow::Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let write = |name: &str, text: &str| -> anyhow::Result<()> {
        let p = out.join(name);
        std::fs::write(&p, text).with_context(|| format!("writing {}", p.display()))
    };
    let records = c.records();
    write("report.md", &crate::compare::to_markdown(&records))?;
    write("report.csv", &crate::record::to_csv(&records)?)?;
    write("report.json", &serde_json::to_string_pretty(&records)?)?;
    if images {
        crate::images::write_images(scenario, c, out)?;
    }
    Ok(())
}

/// Runs a command, writing its standard output to `out`; returns the exit status.
fn execute(cli: &Cli, out: &mut dyn std::io::Write) -> anyhow::Result<u8> {
    match &cli.command {
        Command::Plan(a) => {
            let scenario = load(&a.input)?;
            let algorithms =
                if a.algorithms.is_empty() { vec![default_algorithm(&scenario)] } else { a.algorithms.clone() };
            let c = run_comparison(&scenario, &algorithms, &a.run, out)?;
            Ok(u8::from(c.some_run_unsolved()))
        }
        Command::Compare(a) => {
            let started = Instant::now();
            let scenario = load(&a.input)?;
            let c = run_comparison(&scenario, &a.algorithms, &a.run, out)?;
            if let Some(dir) = &a.run.out {
                eprintln!(
                    "{} runs in {:.1} s; reports and pictures in {}",
                    c.rows.len(),
                    started.elapsed().as_secs_f64(),
                    dir.display()
                );
            }
            Ok(u8::from(c.some_query_unsolved_by_all()))
        }
        Command::Planners(a) => {
            Closable::new(out).write_all(planners_text(a.format)?.as_bytes())?;
            Ok(0)
        }
    }
}

/// Runs `pp` on arguments with its standard output going to `out` (each `jsonl` or `csv`
/// record written and flushed as it is produced); returns the exit status. Errors go to
/// stderr (status 2); a usage error is status 2 with clap's message written to `out`.
///
/// ```
/// let map = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/maze.txt");
/// let mut out = Vec::new();
/// let code = pp_cli::cli::run_to_writer(["pp", "plan", map, "--from", "0,0", "--to", "19,10", "--format", "jsonl"], &mut out);
/// assert_eq!((code, String::from_utf8(out).unwrap().lines().count()), (0, 1));
/// ```
pub fn run_to_writer<I, T>(args: I, out: &mut dyn std::io::Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let _ = out.write_all(e.to_string().as_bytes());
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    match execute(&cli, out) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            2
        }
    }
}

/// Runs `pp` on arguments and returns the exit status and standard output (errors go to
/// stderr; a usage error is status 2 with clap's message as the output).
///
/// ```
/// let (code, text) = pp_cli::cli::run_to_string(["pp", "planners", "--format", "jsonl"]);
/// assert_eq!(code, 0);
/// assert!(text.lines().any(|l| l.starts_with("{\"name\":\"astar\"")));
/// assert_eq!(pp_cli::cli::run_to_string(["pp", "plan"]).0, 2, "MAP is required");
/// ```
pub fn run_to_string<I, T>(args: I) -> (u8, String)
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let mut out = Vec::new();
    let code = run_to_writer(args, &mut out);
    (code, String::from_utf8_lossy(&out).into_owned())
}

/// The `pp` binary: parses the process's arguments, prints (records of `jsonl` and `csv` as
/// they are produced), returns the exit status.
#[must_use]
pub fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let mut stdout = std::io::stdout().lock();
    match execute(&cli, &mut stdout) {
        Ok(code) => std::process::ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::from(2)
        }
    }
}
