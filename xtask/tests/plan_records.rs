//! `cargo xtask plan` prints the same records for the same scenarios, seeds and parameters:
//! the jsonl of every fixture case below is compared with `fixtures/plan_records/NAME.jsonl`
//! (captured before the scenario loader moved from xtask into pp-facade, refreshed when the
//! records took the one schema of docs/output.md), times redacted.
//!
//! Parameters are pinned on the command line so that a changed planner default does not
//! change the records; a changed algorithm does, on purpose. To refresh the snapshots after
//! such a change (and review the diff):
//!
//! ```text
//! PP_UPDATE_PLAN_RECORDS=1 cargo test -p xtask --test plan_records
//! ```

use std::path::{Path, PathBuf};
use std::process::Command;

/// One `plan` invocation: a scenario, its planners, the runs per planner, pinned parameters.
struct Case {
    name: &'static str,
    scenario: &'static str,
    algorithms: &'static [&'static str],
    runs: u32,
    queries: usize,
    params: &'static [&'static str],
}

/// The sampling planners' budgets and parameters, pinned (a file's own `[params.NAME]` steps
/// stay as written).
const SAMPLING_PINNED: &[&str] = &[
    "rrt.step=0.5",
    "rrt.goal_bias=0.1",
    "rrt.max_iterations=20000",
    "rrt-connect.max_iterations=20000",
    "rrt-star.step=1.0",
    "rrt-star.goal_bias=0.1",
    "rrt-star.max_iterations=1500",
    "rrt-star.rewire_factor=1.1",
    "rrt-star.stop_at_first_solution=false",
    "informed-rrt-star.step=1.0",
    "informed-rrt-star.goal_bias=0.1",
    "informed-rrt-star.max_iterations=1500",
    "informed-rrt-star.rewire_factor=1.1",
    "informed-rrt-star.stop_at_first_solution=false",
    "bit-star.batch_size=100",
    "bit-star.max_batches=5",
    "bit-star.max_iterations=1000000",
    "bit-star.rewire_factor=1.1",
    "bit-star.stop_at_first_solution=false",
];

const SAMPLING: &[&str] = &["rrt", "rrt-star", "rrt-connect", "informed-rrt-star", "bit-star"];

const CASES: &[Case] = &[
    Case {
        name: "wall_gap",
        scenario: "wall_gap.toml",
        algorithms: &[
            "rrt",
            "rrt-star",
            "rrt-connect",
            "informed-rrt-star",
            "bit-star",
            "visibility-graph",
            "potential-field",
            "potential-field-escape",
            "navigation-function",
        ],
        runs: 2,
        queries: 1,
        params: SAMPLING_PINNED,
    },
    Case {
        name: "wall3d",
        scenario: "wall3d.toml",
        algorithms: SAMPLING,
        runs: 2,
        queries: 1,
        params: SAMPLING_PINNED,
    },
    Case {
        name: "arm5",
        scenario: "arm5.toml",
        algorithms: &["rrt-connect", "rrt", "bit-star"],
        runs: 2,
        queries: 1,
        params: &[
            "rrt.step=0.12566370614359174",
            "rrt.goal_bias=0.1",
            "rrt.goal_tolerance=0.2",
            "rrt.max_iterations=20000",
            "rrt-connect.max_iterations=20000",
            "bit-star.batch_size=100",
            "bit-star.max_batches=3",
            "bit-star.rewire_factor=1.1",
        ],
    },
    Case {
        name: "maze",
        scenario: "maze.toml",
        algorithms: &["rrt-connect", "visibility-graph", "potential-field", "navigation-function"],
        runs: 1,
        queries: 2,
        params: &["rrt-connect.step=4.0", "rrt-connect.max_iterations=20000"],
    },
];

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The records of a case, one JSON value per line, with the wall times set to null.
fn records(case: &Case) -> Vec<serde_json::Value> {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_xtask"));
    cmd.arg("plan").arg(repo().join("fixtures/scenarios").join(case.scenario));
    for a in case.algorithms {
        cmd.args(["--algorithm", a]);
    }
    cmd.args(["--seed", "0", "--runs", &case.runs.to_string(), "--format", "jsonl"]);
    for p in case.params {
        cmd.args(["--param", p]);
    }
    let out = cmd.output().expect("run xtask plan");
    assert!(out.status.success(), "{}: {}", case.name, String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).expect("utf-8");
    text.lines()
        .map(|line| {
            let mut v: serde_json::Value = serde_json::from_str(line).expect("a JSON record");
            let o = v.as_object_mut().expect("an object");
            for key in ["time_us", "first_solution_us"] {
                if let Some(t) = o.get_mut(key)
                    && !t.is_null()
                {
                    *t = serde_json::Value::String("[time]".into());
                }
            }
            v
        })
        .collect()
}

#[test]
fn plan_records_are_unchanged() {
    let update = std::env::var_os("PP_UPDATE_PLAN_RECORDS").is_some();
    for case in CASES {
        let got = records(case);
        let runs = got.iter().filter(|v| v["kind"] == "run").count();
        assert_eq!(
            runs,
            case.queries * case.algorithms.len() * case.runs as usize,
            "{}: one run record per query, planner and run",
            case.name
        );
        // A median and a mean per planner and query over its runs, and per planner over the
        // whole scenario.
        let per_query = if 1 < case.runs { case.queries } else { 0 };
        let overall = usize::from(1 < case.queries * case.runs as usize);
        assert_eq!(got.len() - runs, 2 * case.algorithms.len() * (per_query + overall), "{}: summaries", case.name);
        let file = repo().join("fixtures/plan_records").join(format!("{}.jsonl", case.name));
        if update {
            let text: String = got.iter().map(|v| format!("{v}\n")).collect();
            std::fs::write(&file, text).expect("write the snapshot");
            continue;
        }
        let want: Vec<serde_json::Value> = std::fs::read_to_string(&file)
            .unwrap_or_else(|e| panic!("{}: {e}; refresh with PP_UPDATE_PLAN_RECORDS=1", file.display()))
            .lines()
            .map(|l| serde_json::from_str(l).expect("a JSON record"))
            .collect();
        assert_eq!(got.len(), want.len(), "{}: record count", case.name);
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            assert_eq!(g, w, "{} record {i} differs from {}", case.name, file.display());
        }
    }
}
