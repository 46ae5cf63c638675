//! pp's OMPL benchmark log (`--format ompl-log`) against the log OMPL 1.5.2's own
//! `ompl::tools::Benchmark` wrote (`tests/data/ompl/reference.log`, made by
//! `benches/ompl/reference_log.sh`), and against `ompl_benchmark_statistics` (Debian's
//! `ompl-demos`), which loads both into its SQLite database.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use pp_cli::ompl_log::{
    Experiment, OmplLogError, ParsedLog, ParsedPlanner, PlannerLog, PropertyType, RunLog, STATUS_NAMES, Value, parse,
    write,
};
use proptest::prelude::*;

fn reference_text() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ompl/reference.log");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn reference() -> ParsedLog {
    parse(&reference_text()).expect("OMPL's own log parses")
}

/// A run with every field set; the tests change what they need.
fn run(seed: u64, time_s: f64, length: Option<f64>) -> RunLog {
    RunLog {
        seed,
        time_s,
        solved: length.is_some(),
        approximate: false,
        length,
        graph_states: Some(10 + seed),
        iterations: Some(100 + seed),
        collision_checks: Some(1000 + seed),
        extra: BTreeMap::new(),
    }
}

/// pp's log of a small experiment with solved, approximate and unsolved runs, missing and
/// non-finite values, and extra keys that are no SQL names as they stand.
fn pp_experiment() -> Experiment {
    let mut approximate = run(2, 0.5, Some(12.25));
    approximate.solved = false;
    approximate.approximate = true;
    let mut sparse = run(3, 0.0625, None);
    sparse.graph_states = None;
    sparse.iterations = None;
    sparse.collision_checks = None;
    let mut timeout = run(4, 0.5, None);
    timeout.extra.insert("best-cost".into(), f64::INFINITY);
    let mut with_extra = run(0, 0.012_345_678_901_234_5, Some(17.0 + 32.0 * f64::EPSILON));
    with_extra.extra.insert("best-cost".into(), 17.3);
    with_extra.extra.insert("order".into(), 1.0);
    with_extra.extra.insert("Time".into(), f64::NAN);
    with_extra.extra.insert("1st_solution_s".into(), 0.001);
    Experiment {
        name: "wall with gap".into(),
        host: "pp-ci".into(),
        seed: 7,
        time_limit_s: 0.5,
        memory_limit_mb: f64::INFINITY,
        run_count: 3,
        total_time_s: 1.6875,
        start_time: "2026-12-20 18:00:00".into(),
        setup: "map: fixtures/wall.map\nstart: 1,1\ngoal: 9,1\n".into(),
        planners: vec![
            PlannerLog {
                name: "rrt-connect".into(),
                params: vec![("range".into(), "2.5".into()), ("goal_bias".into(), "0.05".into())],
                runs: vec![with_extra, run(1, 0.25, Some(20.5)), approximate],
            },
            PlannerLog { name: "rrt-star".into(), params: vec![], runs: vec![sparse, timeout] },
        ],
    }
}

/// The column `ompl_benchmark_statistics` makes of each extra key of `pp_experiment`.
const EXTRA_COLUMNS: [(&str, &str); 4] =
    [("best-cost", "best_cost"), ("order", "order_"), ("Time", "Time_2"), ("1st_solution_s", "_1st_solution_s")];

#[test]
fn ompl_s_own_log_parses_with_its_header_planners_and_runs() {
    let log = reference();
    assert_eq!(log.library.as_deref(), Some("OMPL"));
    assert_eq!(log.version, None, "Debian's OMPL 1.5.2 writes `OMPL version ` without a number");
    assert_eq!(log.experiment, "wall_with_gap_2d");
    assert_eq!(log.experiment_properties.len(), 1);
    assert_eq!(log.experiment_properties[0].name, "world_size");
    assert_eq!(log.experiment_properties[0].kind, "REAL");
    assert_eq!(log.experiment_properties[0].value, "10");
    assert!(log.setup.contains("Real vector state space 'RealVectorSpace0' of dimension 2"));
    assert!(log.cpu_info.as_deref().is_some_and(|cpu| cpu.contains("Architecture")));
    assert_eq!(log.seed, 19);
    assert_eq!(log.time_limit_s, 0.25);
    assert_eq!(log.memory_limit_mb, 1024.0);
    assert_eq!(log.run_count, Some(5));
    assert!(log.total_time_s > 0.0);
    assert_eq!(log.enums.len(), 1);
    assert_eq!(log.enums[0].name, "status");
    assert_eq!(log.enums[0].values, STATUS_NAMES);

    let names: Vec<&str> = log.planners.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        ["geometric_RRT", "geometric_RRTConnect", "geometric_RRTstar", "geometric_RRTConnect_tiny_range"]
    );
    for planner in &log.planners {
        assert_eq!(planner.runs.len(), 5, "{}", planner.name);
        assert!(planner.common.iter().any(|(k, _)| k == "range"), "{}", planner.name);
        for (i, run) in planner.runs.iter().enumerate() {
            assert_eq!(run.len(), planner.properties.len());
            // The typed values agree with each other: an exact solution is status 6, an
            // approximate one status 5, and every run with a path has its length.
            let solved = value(planner, i, "solved");
            let approximate = value(planner, i, "approximate solution");
            let status = value(planner, i, "status");
            match (solved, approximate) {
                (Value::Boolean(true), _) => assert_eq!(status, &Value::Enum(6)),
                (Value::Boolean(false), Value::Boolean(true)) => assert_eq!(status, &Value::Enum(5)),
                other => panic!("{}: run {i}: {other:?}", planner.name),
            }
            // The wall lies across the straight line of length 8 from start to goal.
            let shortest = if solved == &Value::Boolean(true) { 8.0 } else { 0.0 };
            assert!(matches!(value(planner, i, "solution length"), Value::Real(x) if *x > shortest));
            assert!(matches!(value(planner, i, "time"), Value::Real(x) if *x > 0.0));
            assert!(matches!(value(planner, i, "graph states"), Value::Integer(n) if *n > 0));
        }
    }
    let solved = |name: &str| {
        let planner = log.planner(name).unwrap();
        planner.column("solved").unwrap().iter().filter(|v| ***v == Value::Boolean(true)).count()
    };
    assert_eq!(solved("geometric_RRTConnect"), 5);
    assert_eq!(solved("geometric_RRTConnect_tiny_range"), 0);

    let star = log.planner("geometric_RRTstar").unwrap();
    let progress = star.progress.as_ref().expect("RRTstar reports progress");
    let progress_names: Vec<&str> = progress.properties.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(progress_names, ["best cost", "iterations", "time"]);
    assert_eq!(progress.runs.len(), 5);
    assert!(progress.runs.iter().all(|samples| samples.len() >= 4 && samples.iter().all(|s| s.len() == 3)));
    assert!(log.planners.iter().filter(|p| p.progress.is_some()).count() == 1);
}

fn value<'a>(planner: &'a ParsedPlanner, run: usize, name: &str) -> &'a Value {
    let index = planner.properties.iter().position(|p| p.name == name).unwrap_or_else(|| {
        panic!("{} has no property {name:?}", planner.name);
    });
    &planner.runs[run][index]
}

/// The kind of each header line up to the planner count, a block counted as one line and the
/// experiment properties' own lines left out.
fn header_kinds(text: &str) -> Vec<&'static str> {
    let mut kinds = Vec::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        let words: Vec<&str> = line.split_whitespace().collect();
        let ends = |tail: &[&str]| words.len() > tail.len() && words.ends_with(tail);
        let kind = if words.get(1) == Some(&"version") {
            "version"
        } else if line.starts_with("Experiment ") {
            "experiment"
        } else if ends(&["experiment", "properties"]) {
            let n: usize = words[0].parse().unwrap();
            lines.by_ref().take(n).for_each(drop);
            "experiment properties"
        } else if line.starts_with("Running on ") {
            "host"
        } else if line.starts_with("Starting at ") {
            "date"
        } else if line.starts_with("<<<|") {
            lines.by_ref().find(|l| l.starts_with("|>>>")).expect("block closes");
            "block"
        } else if ends(&["is", "the", "random", "seed"]) {
            "seed"
        } else if ends(&["seconds", "per", "run"]) {
            "time limit"
        } else if ends(&["MB", "per", "run"]) {
            "memory limit"
        } else if ends(&["runs", "per", "planner"]) {
            "runs per planner"
        } else if ends(&["seconds", "spent", "to", "collect", "the", "data"]) {
            "total time"
        } else if ends(&["enum", "type"]) {
            "enum count"
        } else if line.starts_with("status|") {
            "enum"
        } else if ends(&["planners"]) {
            kinds.push("planners");
            break;
        } else {
            panic!("unknown header line {line:?}");
        };
        kinds.push(kind);
    }
    kinds
}

/// Run properties OMPL's `Benchmark` writes for every run of a geometric planner, with
/// `solution length` and `approximate solution` (every run with a path) and RRT*'s `iterations`.
const MANDATORY: [(&str, PropertyType); 10] = [
    ("approximate solution", PropertyType::Boolean),
    ("graph motions", PropertyType::Integer),
    ("graph states", PropertyType::Integer),
    ("iterations", PropertyType::Integer),
    ("memory", PropertyType::Real),
    ("solution length", PropertyType::Real),
    ("solved", PropertyType::Boolean),
    ("status", PropertyType::Enum),
    ("time", PropertyType::Real),
    ("valid segment fraction", PropertyType::Real),
];

#[test]
fn pp_log_has_the_structure_of_ompl_s() {
    let ours_text = write(&pp_experiment());
    let theirs_text = reference_text();
    assert_eq!(header_kinds(&ours_text), header_kinds(&theirs_text));
    assert_eq!(
        header_kinds(&theirs_text),
        [
            "version",
            "experiment",
            "experiment properties",
            "host",
            "date",
            "block",
            "block",
            "seed",
            "time limit",
            "memory limit",
            "runs per planner",
            "total time",
            "enum count",
            "enum",
            "planners"
        ]
    );

    let ours = parse(&ours_text).unwrap();
    let theirs = reference();
    assert_eq!(ours.enums, theirs.enums, "the same status enum line");
    for planner in theirs.planners.iter().chain(&ours.planners) {
        // OMPL sorts common properties by name and run properties by their whole line.
        let keys: Vec<&String> = planner.common.iter().map(|(k, _)| k).collect();
        assert!(keys.is_sorted(), "{}: {keys:?}", planner.name);
        let lines: Vec<String> = planner.properties.iter().map(|p| format!("{} {}", p.name, p.kind.as_str())).collect();
        assert!(lines.is_sorted(), "{}: {lines:?}", planner.name);
    }
    for planner in &theirs.planners {
        for (name, kind) in &MANDATORY {
            match planner.properties.iter().find(|p| p.name == *name) {
                Some(found) => assert_eq!(&found.kind, kind, "{}: {name}", planner.name),
                // OMPL's RRT and RRTConnect report no iterations; everything else is on every run.
                None => {
                    assert!(*name == "iterations" && planner.name != "geometric_RRTstar", "{}: {name}", planner.name)
                }
            }
        }
    }
    for planner in &ours.planners {
        for (name, kind) in &MANDATORY {
            let found = planner.properties.iter().find(|p| p.name == *name);
            assert_eq!(found.map(|p| &p.kind), Some(kind), "{}: {name}", planner.name);
        }
    }
    // Each run line, OMPL's and ours, is every value followed by "; ".
    for text in [&ours_text, &theirs_text] {
        let planners = text.lines().skip_while(|l| !l.ends_with(" planners"));
        let run_lines: Vec<&str> = planners.filter(|l| l.contains("; ")).collect();
        assert!(!run_lines.is_empty());
        assert!(run_lines.iter().all(|l| l.ends_with("; ")));
    }
}

#[test]
fn pp_log_reads_back_field_for_field() {
    let exp = pp_experiment();
    let log = parse(&write(&exp)).unwrap();
    check_round_trip(&exp, &log);
    let rrt_connect = &log.planners[0];
    assert_eq!(
        rrt_connect.common,
        [("goal_bias".to_owned(), "0.05".to_owned()), ("range".to_owned(), "2.5".to_owned())]
    );
    let extra_names: Vec<&str> = rrt_connect
        .properties
        .iter()
        .filter(|p| EXTRA_COLUMNS.iter().any(|(_, column)| p.name == *column))
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(extra_names, ["Time_2", "_1st_solution_s", "best_cost", "order_"]);
    assert_eq!(value(rrt_connect, 0, "order_"), &Value::Real(1.0));
    assert_eq!(value(rrt_connect, 0, "Time_2"), &Value::Missing, "NaN is written as missing");
    assert_eq!(value(&log.planners[1], 1, "best_cost"), &Value::Missing, "∞ is written as missing");
    let status: Vec<&Value> = log.planners.iter().flat_map(|p| p.column("status").unwrap()).collect();
    assert_eq!(status, [&Value::Enum(6), &Value::Enum(6), &Value::Enum(5), &Value::Enum(0), &Value::Enum(4)]);
    assert_eq!(log.memory_limit_mb, f64::INFINITY);

    // Counts and seeds above i64::MAX read back too (the reader's INTEGER once was an i64).
    let mut big = exp.clone();
    big.planners[0].runs[0].seed = u64::MAX;
    big.planners[0].runs[0].graph_states = Some(u64::MAX - 1);
    let log = parse(&write(&big)).unwrap();
    assert_eq!(value(&log.planners[0], 0, "seed"), &Value::Integer(u64::MAX.into()));
    assert_eq!(value(&log.planners[0], 0, "graph states"), &Value::Integer((u64::MAX - 1).into()));
}

/// Every field of `exp` is in `log` as `write` documents it.
fn check_round_trip(exp: &Experiment, log: &ParsedLog) {
    assert_eq!(log.library.as_deref(), Some("pp"));
    assert_eq!(log.version.as_deref(), Some(env!("CARGO_PKG_VERSION")));
    let name: Vec<&str> = exp.name.split_whitespace().collect();
    assert_eq!(log.experiment, if name.is_empty() { "NO_NAME".to_owned() } else { name.join("_") });
    assert_eq!(log.seed, exp.seed);
    assert!(same_real(log.time_limit_s, exp.time_limit_s));
    assert!(same_real(log.memory_limit_mb, exp.memory_limit_mb));
    assert!(same_real(log.total_time_s, exp.total_time_s));
    assert_eq!(log.run_count, Some(exp.run_count));
    assert_eq!(log.start_time, exp.start_time.trim());
    let setup: Vec<String> =
        exp.setup.lines().map(|l| if l.starts_with("|>>>") { format!(" {l}") } else { l.to_owned() }).collect();
    assert_eq!(log.setup.lines().collect::<Vec<_>>(), setup);
    assert_eq!(log.cpu_info.as_deref(), Some(""));
    assert_eq!(log.planners.len(), exp.planners.len());
    for (parsed, planner) in log.planners.iter().zip(&exp.planners) {
        assert_eq!(parsed.name, format!("geometric_{}", planner.name));
        let mut params = planner.params.clone();
        params.sort_by(|a, b| a.0.cmp(&b.0));
        assert_eq!(parsed.common, params);
        assert_eq!(parsed.runs.len(), planner.runs.len());
        assert!(parsed.progress.is_none());
        for (i, run) in planner.runs.iter().enumerate() {
            let real = |x: f64| if x.is_finite() { Value::Real(x) } else { Value::Missing };
            let integer = |n: Option<u64>| n.map_or(Value::Missing, |n| Value::Integer(i128::from(n)));
            assert_eq!(value(parsed, i, "time"), &real(run.time_s));
            assert_eq!(value(parsed, i, "solved"), &Value::Boolean(run.solved));
            assert_eq!(value(parsed, i, "approximate solution"), &Value::Boolean(run.approximate));
            assert_eq!(value(parsed, i, "solution length"), &run.length.map_or(Value::Missing, real));
            assert_eq!(value(parsed, i, "graph states"), &integer(run.graph_states));
            assert_eq!(value(parsed, i, "iterations"), &integer(run.iterations));
            assert_eq!(value(parsed, i, "collision checks"), &integer(run.collision_checks));
            assert_eq!(value(parsed, i, "seed"), &integer(Some(run.seed)));
            for missing in ["memory", "graph motions", "valid segment fraction"] {
                assert_eq!(value(parsed, i, missing), &Value::Missing);
            }
            let status = if run.solved {
                6
            } else if run.approximate {
                5
            } else if run.time_s >= exp.time_limit_s {
                4
            } else {
                0
            };
            assert_eq!(value(parsed, i, "status"), &Value::Enum(status));
            for (key, x) in &run.extra {
                let column = EXTRA_COLUMNS.iter().find(|(k, _)| k == key).map_or(key.as_str(), |c| c.1);
                assert_eq!(value(parsed, i, column), &real(*x), "extra {key}");
            }
        }
        let extra_keys: std::collections::BTreeSet<&String> =
            planner.runs.iter().flat_map(|r| r.extra.keys()).collect();
        assert_eq!(parsed.properties.len(), 12 + extra_keys.len());
    }
}

fn same_real(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

fn any_real() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => 0.0..1.0e3f64,
        1 => any::<f64>(),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1.0e-300),
    ]
}

fn any_run() -> impl Strategy<Value = RunLog> {
    let keys = prop::sample::subsequence(
        vec!["time_to_first_s", "best-cost", "order", "Time", "1st_solution_s", "path_nodes"],
        0..=3,
    );
    (
        any::<u64>(),
        any_real(),
        any::<(bool, bool)>(),
        prop::option::of(any_real()),
        prop::option::of(any::<u64>()),
        prop::option::of(any::<u64>()),
        prop::option::of(any::<u16>()),
        (keys, prop::collection::vec(any_real(), 3)),
    )
        .prop_map(|(seed, time_s, (solved, approximate), length, states, iterations, checks, (keys, xs))| RunLog {
            seed,
            time_s,
            solved,
            approximate,
            length,
            graph_states: states,
            iterations,
            collision_checks: checks.map(u64::from),
            extra: keys.into_iter().map(str::to_owned).zip(xs).collect(),
        })
}

fn any_experiment() -> impl Strategy<Value = Experiment> {
    let planner = (
        "[a-z][a-z-]{0,10}",
        prop::collection::vec(("[a-z_]{1,8}", "[0-9.]{1,5}"), 0..3),
        prop::collection::vec(any_run(), 0..6),
    )
        .prop_map(|(name, params, runs)| PlannerLog { name, params, runs });
    (
        "[a-z ]{0,12}",
        any::<u64>(),
        any_real(),
        any_real(),
        0..1000usize,
        any_real(),
        "[0-9: -]{0,19}",
        prop::collection::vec("[a-z ,:=|<>]{0,20}", 0..4),
        prop::collection::vec(planner, 0..4),
    )
        .prop_map(
            |(name, seed, time_limit_s, memory_limit_mb, run_count, total_time_s, start_time, setup, planners)| {
                Experiment {
                    name,
                    host: "host".into(),
                    seed,
                    time_limit_s,
                    memory_limit_mb,
                    run_count,
                    total_time_s,
                    start_time,
                    setup: setup.join("\n"),
                    planners,
                }
            },
        )
}

proptest! {
    #[test]
    fn any_pp_log_reads_back(exp in any_experiment()) {
        let text = write(&exp);
        let log = parse(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        check_round_trip(&exp, &log);
    }
}

#[test]
fn every_truncation_of_ompl_s_log_is_an_error_naming_a_line() {
    let text = reference_text();
    let lines: Vec<&str> = text.lines().collect();
    for n in 0..lines.len() {
        let cut = lines[..n].join("\n");
        let err = parse(&cut).expect_err("a prefix lacks the last planner's end");
        let line = match err {
            OmplLogError::UnexpectedEnd { line, .. } | OmplLogError::UnterminatedBlock { line } => line,
            other => panic!("{n} lines: {other}"),
        };
        assert!(line <= n + 1, "{n} lines: line {line}");
    }
}

#[test]
fn an_empty_progress_section_reads_as_one_without_samples() {
    // OMPL writes no progress section for a planner without progress data; a section with no
    // properties and no runs is read as well (ompl_benchmark_statistics accepts it too).
    let text = write(&pp_experiment());
    let first_end = text.find("\n.\n").unwrap() + 1;
    let with_empty =
        format!("{}0 progress properties for each run\n0 runs\n{}", &text[..first_end], &text[first_end..]);
    let log = parse(&with_empty).unwrap();
    let progress = log.planners[0].progress.as_ref().unwrap();
    assert!(progress.properties.is_empty() && progress.runs.is_empty());
    assert!(log.planners[1].progress.is_none());
    assert_eq!(log.planners[0].runs, parse(&text).unwrap().planners[0].runs);
}

/// `text` with its line `number` (1-based) replaced by `line`.
fn with_line(text: &str, number: usize, line: &str) -> String {
    let mut lines: Vec<&str> = text.lines().collect();
    lines[number - 1] = line;
    lines.join("\n") + "\n"
}

/// The number of the first line that is `line`.
fn line_of(text: &str, line: &str) -> usize {
    text.lines().position(|l| l == line).unwrap() + 1
}

#[test]
fn bad_input_is_an_error_with_its_line_and_value() {
    let text = reference_text();
    let limit = line_of(&text, "0.25 seconds per run");
    let err = parse(&with_line(&text, limit, "0,25 seconds per run")).unwrap_err();
    assert!(matches!(&err, OmplLogError::BadNumber { line, value, .. } if *line == limit && value == "0,25"), "{err}");
    assert_eq!(err.to_string(), format!("line {limit}: the time limit \"0,25\" is not a valid number"));

    let first_run = line_of(&text, "5 runs") + 1;
    let run_line = text.lines().nth(first_run - 1).unwrap();
    let short = run_line.strip_prefix("0; ").unwrap();
    let err = parse(&with_line(&text, first_run, short)).unwrap_err();
    assert!(matches!(err, OmplLogError::ValueCount { line, expected: 22, found: 21 } if line == first_run), "{err}");

    let not_bool = format!("2; {short}");
    let err = parse(&with_line(&text, first_run, &not_bool)).unwrap_err();
    assert!(
        matches!(&err, OmplLogError::BadValue { line, property, kind, value }
            if *line == first_run && property == "approximate solution" && kind == "BOOLEAN" && value == "2"),
        "{err}"
    );

    // ompl_benchmark_statistics would drop a last value that has no "; " after it.
    let unended = run_line.strip_suffix("; ").unwrap();
    let err = parse(&with_line(&text, first_run, unended)).unwrap_err();
    assert!(matches!(err, OmplLogError::Expected { line, .. } if line == first_run), "{err}");

    // The script ties the k-th progress run to the k-th run: more progress runs than runs.
    let progress_runs = line_of(&text, "3 progress properties for each run") + 4;
    assert_eq!(text.lines().nth(progress_runs - 1), Some("5 runs"));
    let err = parse(&with_line(&text, progress_runs, "6 runs")).unwrap_err();
    assert!(
        matches!(err, OmplLogError::ProgressRuns { line, runs: 5, progress_runs: 6 } if line == progress_runs),
        "{err}"
    );
    let sample = text.lines().nth(progress_runs).unwrap();
    let err = parse(&with_line(&text, progress_runs + 1, sample.strip_suffix(",;").unwrap())).unwrap_err();
    assert!(matches!(err, OmplLogError::Expected { line, .. } if line == progress_runs + 1), "{err}");

    let end = line_of(&text, "|>>>");
    let unclosed: String = text.lines().take(end - 1).map(|l| format!("{l}\n")).collect();
    let err = parse(&unclosed).unwrap_err();
    assert!(matches!(err, OmplLogError::UnterminatedBlock { line: 7 }), "{err}");

    let err = parse(&format!("{text}geometric_PRM\n")).unwrap_err();
    let last = text.lines().count() + 1;
    assert!(
        matches!(&err, OmplLogError::TrailingText { line, found } if *line == last && found == "geometric_PRM"),
        "{err}"
    );

    // A count far beyond the text is the text ending, not an allocation.
    let runs = line_of(&text, "5 runs");
    let err = parse(&with_line(&text, runs, "18446744073709551615 runs")).unwrap_err();
    // The planner's end "." is read as a sixth run line.
    assert!(matches!(err, OmplLogError::Expected { line, .. } if line == runs + 6), "{err}");
    let planners = line_of(&text, "4 planners");
    let err = parse(&with_line(&text, planners, "9999999999 planners")).unwrap_err();
    assert!(matches!(err, OmplLogError::UnexpectedEnd { line, .. } if line == last), "{err}");

    assert!(matches!(parse(""), Err(OmplLogError::UnexpectedEnd { line: 1, .. })));
    let err = parse("OMPL version 1.5.2\nExperimental\n").unwrap_err();
    assert_eq!(err.to_string(), "line 2: expected the line \"Experiment NAME\", found \"Experimental\"");
}

// ---- ompl_benchmark_statistics ----

/// `ompl_benchmark_statistics` from PATH or Debian's place; `None` (the test skips) unless
/// `PP_REQUIRE_OMPL_STATS=1`, as CI sets it after installing `ompl-demos`.
fn statistics_tool() -> Option<PathBuf> {
    let on_path = std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths).map(|dir| dir.join("ompl_benchmark_statistics")).find(|p| p.is_file())
    });
    let found = on_path.or_else(|| {
        let debian = PathBuf::from("/usr/bin/ompl_benchmark_statistics");
        debian.is_file().then_some(debian)
    });
    if found.is_none() {
        assert!(
            std::env::var("PP_REQUIRE_OMPL_STATS").as_deref() != Ok("1"),
            "PP_REQUIRE_OMPL_STATS=1 but ompl_benchmark_statistics is not installed (apt-get install ompl-demos)"
        );
        eprintln!("skipped: ompl_benchmark_statistics not found (Debian: apt-get install ompl-demos)");
    }
    found
}

/// The Python the tool runs with (its `#!` line), which has its sqlite3.
fn tool_python(tool: &Path) -> String {
    let text = std::fs::read_to_string(tool).unwrap();
    let first = text.lines().next().unwrap_or_default();
    let interpreter = first.strip_prefix("#!").map(str::trim).unwrap_or("python3");
    match interpreter.strip_prefix("/usr/bin/env ") {
        Some(rest) => rest.trim().to_owned(),
        None => interpreter.to_owned(),
    }
}

/// Every row of the database's tables as JSON; reals as Python's repr strings so that they
/// read back exactly.
const DUMP: &str = r#"
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
def rows(query):
    cur = db.execute(query)
    names = [d[0] for d in cur.description]
    return [{n: (repr(v) if isinstance(v, float) else v) for n, v in zip(names, row)} for row in cur]
print(json.dumps({
    "experiments": rows("SELECT * FROM experiments ORDER BY id"),
    "planners": rows("SELECT * FROM plannerConfigs ORDER BY id"),
    "runs": rows("SELECT * FROM runs ORDER BY id"),
    "progress": rows("SELECT COUNT(*) AS n FROM progress"),
    "best": rows("SELECT * FROM bestPlannerConfigs"),
}))
"#;

fn real(row: &serde_json::Value, column: &str) -> Option<f64> {
    match &row[column] {
        serde_json::Value::Null => None,
        serde_json::Value::String(s) => Some(s.parse().unwrap_or_else(|_| panic!("{column}: {s}"))),
        serde_json::Value::Number(n) => n.as_f64(),
        other => panic!("{column}: {other}"),
    }
}

fn integer(row: &serde_json::Value, column: &str) -> Option<i64> {
    match &row[column] {
        serde_json::Value::Null => None,
        v => Some(v.as_i64().unwrap_or_else(|| panic!("{column}: {v} is not an integer"))),
    }
}

/// Whether `db` (from SQLite) is `log` (what pp wrote) within `ulps` units in the last place:
/// SQLite 3.40's text-to-REAL conversion rounds about one value in 10⁴ one unit off.
fn close(db: Option<f64>, log: Option<f64>, ulps: u64) -> bool {
    match (db, log) {
        (Some(a), Some(b)) => {
            let key = |x: f64| {
                let bits = x.to_bits() as i64;
                if bits < 0 { i64::MIN - bits } else { bits }
            };
            a == b || key(a).abs_diff(key(b)) <= ulps
        }
        (a, b) => a.is_none() && b.is_none(),
    }
}

/// The rows of `runs` that `exp`'s log became, experiment `experiment_id`, planners numbered
/// from `first_planner_id`; reals within `ulps`.
fn check_pp_runs(rows: &[serde_json::Value], exp: &Experiment, experiment_id: i64, first_planner_id: i64, ulps: u64) {
    let expected: Vec<(i64, &RunLog)> = exp
        .planners
        .iter()
        .enumerate()
        .flat_map(|(p, planner)| planner.runs.iter().map(move |r| (first_planner_id + p as i64, r)))
        .collect();
    assert_eq!(rows.len(), expected.len());
    for (i, (row, (planner, run))) in rows.iter().zip(&expected).enumerate() {
        let finite = |x: f64| x.is_finite().then_some(x);
        let real_is = |column: &str, x: Option<f64>| {
            assert!(
                close(real(row, column), x, ulps),
                "run {i}: {column}: {:?} in the database, {x:?} written",
                real(row, column)
            );
        };
        assert_eq!(integer(row, "experimentid"), Some(experiment_id));
        assert_eq!(integer(row, "plannerid"), Some(*planner));
        real_is("time", finite(run.time_s));
        assert_eq!(integer(row, "solved"), Some(i64::from(run.solved)));
        assert_eq!(integer(row, "approximate_solution"), Some(i64::from(run.approximate)));
        real_is("solution_length", run.length.and_then(finite));
        assert_eq!(integer(row, "graph_states"), run.graph_states.map(|n| n as i64));
        assert_eq!(integer(row, "iterations"), run.iterations.map(|n| n as i64));
        assert_eq!(integer(row, "collision_checks"), run.collision_checks.map(|n| n as i64));
        assert_eq!(integer(row, "seed"), Some(run.seed as i64));
        for (key, column) in EXTRA_COLUMNS {
            real_is(column, run.extra.get(key).copied().and_then(finite));
        }
        for empty in ["memory", "graph_motions", "valid_segment_fraction"] {
            assert_eq!(row[empty], serde_json::Value::Null);
        }
    }
}

/// A larger experiment of pseudo-random values over the whole range of each field
/// (splitmix64, fixed seed), for the database round trip.
fn random_experiment() -> Experiment {
    let mut state = 0x0019_0019_u64;
    let mut next = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let mut planners = Vec::new();
    for p in 0..3 {
        let mut runs = Vec::new();
        for _ in 0..40 {
            // A quarter any bit pattern (NaN and ∞ included), the rest in [0, 1000).
            let from = |r: u64| match r % 4 {
                0 => f64::from_bits(r),
                _ => (r >> 11) as f64 / (1u64 << 53) as f64 * 1000.0,
            };
            let (a, b, c, d) = (next(), next(), next(), next());
            let mut run = RunLog {
                seed: a >> 1,
                time_s: from(b),
                solved: c % 3 != 0,
                approximate: c % 5 == 0,
                length: (c % 7 != 0).then(|| from(d)),
                graph_states: (a % 3 != 0).then_some(b >> 1),
                iterations: (a % 5 != 0).then_some(c >> 1),
                collision_checks: (a % 7 != 0).then_some(d >> 1),
                extra: BTreeMap::new(),
            };
            if d % 2 == 0 {
                run.extra.insert("best-cost".into(), from(next()));
            }
            runs.push(run);
        }
        planners.push(PlannerLog { name: format!("random-{p}"), params: vec![], runs });
    }
    Experiment {
        name: "random".into(),
        host: "pp-ci".into(),
        seed: 19,
        time_limit_s: 1.0,
        memory_limit_mb: 4096.0,
        run_count: 40,
        total_time_s: 1.0,
        start_time: String::new(),
        setup: String::new(),
        planners,
    }
}

#[test]
fn ompl_benchmark_statistics_loads_pp_and_ompl_logs_intact() {
    let Some(tool) = statistics_tool() else { return };
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("ompl-stats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let exp = pp_experiment();
    let random = random_experiment();
    let pp_log = dir.join("pp.log");
    std::fs::write(&pp_log, write(&exp)).unwrap();
    let random_log = dir.join("random.log");
    std::fs::write(&random_log, write(&random)).unwrap();
    let reference_log = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ompl/reference.log");
    let db = dir.join("benchmark.db");
    let output = Command::new(&tool)
        .arg("-d")
        .arg(&db)
        .arg(&pp_log)
        .arg(&reference_log)
        .arg(&random_log)
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", tool.display()));
    assert!(
        output.status.success(),
        "{} failed:\n{}{}",
        tool.display(),
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    let dump = Command::new(tool_python(&tool)).arg("-c").arg(DUMP).arg(&db).output().unwrap();
    assert!(dump.status.success(), "{}", String::from_utf8_lossy(&dump.stderr));
    let dump: serde_json::Value = serde_json::from_slice(&dump.stdout).unwrap();
    std::fs::remove_dir_all(&dir).ok();

    let experiments = dump["experiments"].as_array().unwrap();
    assert_eq!(experiments.len(), 3);
    let ours = &experiments[0];
    assert_eq!(ours["name"], "wall_with_gap");
    assert_eq!(ours["version"], format!("pp {}", env!("CARGO_PKG_VERSION")));
    assert_eq!(ours["hostname"], "pp-ci");
    assert_eq!(ours["seed"], "7");
    assert_eq!(ours["date"], "2026-12-20 18:00:00");
    assert_eq!(ours["setup"], exp.setup.as_str());
    assert_eq!(ours["cpuinfo"], "");
    assert_eq!(real(ours, "timelimit"), Some(exp.time_limit_s));
    assert_eq!(real(ours, "memorylimit"), Some(f64::INFINITY));
    assert_eq!(real(ours, "totaltime"), Some(exp.total_time_s));
    assert_eq!(integer(ours, "runcount"), Some(3));
    let theirs = &experiments[1];
    let reference = reference();
    assert_eq!(theirs["name"], "wall_with_gap_2d");
    assert_eq!(theirs["seed"], "19");
    assert_eq!(real(theirs, "timelimit"), Some(0.25));
    assert_eq!(real(theirs, "world_size"), Some(10.0), "OMPL's experiment property became a column");
    assert_eq!(experiments[2]["name"], "random");
    assert_eq!(integer(&experiments[2], "runcount"), Some(40));

    let planners = dump["planners"].as_array().unwrap();
    let names: Vec<&str> = planners.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "geometric_rrt-connect",
            "geometric_rrt-star",
            "geometric_RRT",
            "geometric_RRTConnect",
            "geometric_RRTstar",
            "geometric_RRTConnect_tiny_range",
            "geometric_random-0",
            "geometric_random-1",
            "geometric_random-2",
        ]
    );
    assert_eq!(planners[0]["settings"], "goal_bias = 0.05\n;range = 2.5\n;");
    assert_eq!(planners[1]["settings"], "");

    let runs = dump["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 5 + 20 + 120);
    check_pp_runs(&runs[..5], &exp, 1, 1, 0);
    check_pp_runs(&runs[25..], &random, 3, 7, 1);

    // OMPL's own log: the runs the statistics script stored are those this crate's reader read.
    let ompl_rows = &runs[5..25];
    for (p, planner) in reference.planners.iter().enumerate() {
        let rows = &ompl_rows[p * 5..p * 5 + 5];
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(integer(row, "experimentid"), Some(2));
            assert_eq!(integer(row, "plannerid"), Some(p as i64 + 3));
            assert_eq!(real(row, "time"), value(planner, i, "time").as_f64());
            assert_eq!(real(row, "solution_length"), value(planner, i, "solution length").as_f64());
            assert_eq!(integer(row, "solved").map(|b| b as f64), value(planner, i, "solved").as_f64());
            assert_eq!(integer(row, "status").map(|b| b as f64), value(planner, i, "status").as_f64());
            assert_eq!(row["collision_checks"], serde_json::Value::Null, "pp's column, OMPL's run");
        }
    }
    assert_eq!(integer(&dump["progress"][0], "n"), Some(24), "RRTstar's progress samples");
    assert!(!dump["best"].as_array().unwrap().is_empty(), "the script's views work on all three");
}

// ---- the `pp` command's `--format ompl-log` ----

/// `pp compare` on a scenario, stdout.
fn pp_compare(format: &str) -> String {
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenarios/wall_gap.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_pp"))
        .arg("compare")
        .arg(&scenario)
        .args(["--algorithm", "rrt-connect", "--algorithm", "rrt", "--repeat", "3", "--seed", "5", "--format", format])
        .output()
        .expect("run pp");
    assert!(out.status.code().is_some_and(|c| c <= 1), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn pp_compare_writes_the_runs_as_an_ompl_log_the_statistics_tool_loads() {
    let text = pp_compare("ompl-log");
    let log = parse(&text).expect("pp's ompl-log output parses");
    // The same seeds give the same runs: solved flags, lengths and seeds equal jsonl's run rows.
    let runs: Vec<serde_json::Value> = pp_compare("jsonl")
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .filter(|v: &serde_json::Value| v["kind"] == "run")
        .collect();
    let names: Vec<&str> = log.planners.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["geometric_rrt-connect", "geometric_rrt"]);
    for planner in &log.planners {
        let mine: Vec<&serde_json::Value> =
            runs.iter().filter(|r| format!("geometric_{}", r["algorithm"].as_str().unwrap()) == planner.name).collect();
        assert_eq!(mine.len(), 3, "{}: one OMPL run per pp run", planner.name);
        assert_eq!(planner.runs.len(), mine.len());
        for (k, r) in mine.iter().enumerate() {
            assert_eq!(value(planner, k, "solved"), &Value::Boolean(r["solved"].as_bool().unwrap()));
            assert_eq!(value(planner, k, "seed"), &Value::Integer(i128::from(r["seed"].as_u64().unwrap())));
            // serde_json's default float parsing may land one unit in the last place off.
            match (value(planner, k, "solution length"), r["cost"].as_f64()) {
                (Value::Real(a), Some(b)) => assert!((a - b).abs() <= 1e-12 * b.abs(), "{a} vs {b}"),
                (got, want) => assert!(matches!(got, Value::Missing) && want.is_none(), "{got:?} vs {want:?}"),
            }
        }
    }
    let Some(tool) = statistics_tool() else { return };
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("ompl-pp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (pp_log, db) = (dir.join("pp.log"), dir.join("pp.db"));
    std::fs::write(&pp_log, &text).unwrap();
    let output = Command::new(&tool).arg("-d").arg(&db).arg(&pp_log).output().unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let dump = Command::new(tool_python(&tool)).arg("-c").arg(DUMP).arg(&db).output().unwrap();
    assert!(dump.status.success(), "{}", String::from_utf8_lossy(&dump.stderr));
    let dump: serde_json::Value = serde_json::from_slice(&dump.stdout).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(dump["experiments"][0]["name"], "wall-gap");
    let planners: Vec<&str> =
        dump["planners"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(planners, names);
    let rows = dump["runs"].as_array().unwrap();
    assert_eq!(rows.len(), runs.len());
    for (row, r) in rows.iter().zip(&runs) {
        assert_eq!(integer(row, "solved"), Some(i64::from(r["solved"].as_bool().unwrap())));
        assert_eq!(row["query"], serde_json::Value::Null, "no column of that name");
        assert_eq!(real(row, "query_index"), r["query"].as_f64());
    }
}
