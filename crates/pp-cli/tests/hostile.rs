//! Issue 17, as a user meets it: the built `pp` binary on hostile input exits 2 with one
//! error line naming the file and line (or the flag) and the value, and never hangs, panics
//! or exhausts memory. One test per kind of bad input; each input is tiny and fails fast.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn pp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pp")).args(args).output().expect("run pp")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pp-cli-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Runs `pp args`, expects exit 2 and an error naming every `needle`; returns the error.
#[track_caller]
fn refused(args: &[&str], needles: &[&str]) -> String {
    let o = pp(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "pp {args:?}: {err}");
    assert!(o.stdout.is_empty(), "pp {args:?} printed before failing");
    assert!(!err.contains("panicked"), "pp {args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "pp {args:?}: {n:?} not in {err:?}");
    }
    err
}

const GRID: &str = "[map]\nascii_inline = \"....\\n....\\n\"\n[[query]]\nstart = [0, 0]\ngoal = [3, 1]\n";

#[cfg(unix)]
#[test]
fn devices_are_refused_before_reading_as_a_scenario_or_an_ascii_map() {
    let dir = scratch("devices");
    for name in ["zero.toml", "zero.txt", "zero.map", "zero.yaml", "zero.pgm", "zero.3dmap"] {
        std::os::unix::fs::symlink("/dev/zero", dir.join(name)).unwrap();
    }
    let toml = dir.join("zero.toml").to_string_lossy().into_owned();
    refused(&["plan", &toml], &["zero.toml", "device"]);
    // With flags, the scenario is read by the command line before the facade.
    refused(&["plan", &toml, "--radius", "1"], &["zero.toml", "device"]);
    for (name, from, to) in [
        ("zero.txt", "0,0", "1,1"),
        ("zero.map", "0,0", "1,1"),
        ("zero.yaml", "0,0", "1,1"),
        ("zero.pgm", "0,0", "1,1"),
        ("zero.3dmap", "0,0,0", "1,1,1"),
    ] {
        let map = dir.join(name).to_string_lossy().into_owned();
        refused(&["plan", &map, "--from", from, "--to", to], &[name, "device"]);
    }
    let ascii = write(&dir, "ascii.toml", "[map]\nascii = \"zero.txt\"\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n");
    refused(&["plan", &ascii], &["zero.txt", "device"]);
    // A car scenario reads its ASCII map the same way.
    let car = write(
        &dir,
        "car.toml",
        "[map]\nascii = \"zero.txt\"\n[robot]\nfootprint = [2.0, 1.2, 0.5]\nmin_turning_radius = 2.5\n[[query]]\nstart = [1.5, 1.5, 0.0]\ngoal = [5.5, 1.5, 0.0]\n",
    );
    refused(&["plan", &car], &["zero.txt", "device"]);
    let _ = GRID;
}

#[test]
fn parameters_of_planners_not_run_are_checked_with_their_line_or_flag() {
    let dir = scratch("params");
    let grid = write(&dir, "g.toml", GRID);
    // The command line: a bad value, an unknown key, a planner that does not apply, for a
    // planner that is not run; in `plan` and in `compare` alike.
    for command in ["plan", "compare"] {
        refused(
            &[command, &grid, "--algorithm", "astar", "--param", "rrt.step=-1"],
            &["g.toml: --param rrt.step:", "-1"],
        );
        refused(
            &[command, &grid, "--algorithm", "astar", "--param", "rrt.bogus=1"],
            &["g.toml: --param rrt.bogus", "accepts"],
        );
        refused(
            &[command, &grid, "--algorithm", "astar", "--param", "weighted-astar.weight=-1"],
            &["g.toml", "--param weighted-astar.weight=-1"],
        );
        refused(
            &[command, &grid, "--algorithm", "astar", "--param", "mt-dstar-lite.max_steps=3"],
            &["g.toml: --param mt-dstar-lite.max_steps", "does not apply to grid"],
        );
    }
    // The file: the line of the key (or of its table), for a planner that is not run.
    let bad = write(&dir, "p.toml", &format!("{GRID}[params.weighted-astar]\nweight = -1\n"));
    for command in ["plan", "compare"] {
        refused(&[command, &bad, "--algorithm", "astar"], &["p.toml:6:", "weighted-astar", "-1"]);
    }
    let typo = write(&dir, "t.toml", &format!("{GRID}[params.rrt]\nsteps = 1\n"));
    refused(&["plan", &typo], &["t.toml:7: parameter `rrt.steps`", "unknown parameter"]);
    // A good parameter of another planner is accepted.
    let good = write(&dir, "ok.toml", &format!("{GRID}[params.rrt]\nstep = 0.5\n"));
    assert_eq!(pp(&["plan", &good]).status.code(), Some(0));
}

#[test]
fn keys_of_another_kind_of_scenario_are_refused_at_their_line() {
    let dir = scratch("kinds");
    let arm = write(&dir, "arm.toml", &GRID.replace("[[query]]", "[robot]\nlinks = [1, 1]\n[[query]]"));
    refused(&["plan", &arm], &["arm.toml:4:", "`links`", "grid map"]);
    let base = write(&dir, "base.toml", &GRID.replace("[[query]]", "[robot]\njoint_limits = [-1, 1]\n[[query]]"));
    refused(&["plan", &base], &["base.toml:4:", "`joint_limits`"]);
    let target = "[target]\nrandom_steps = 5\n";
    let worlds = [
        ("disc.toml", "[world]\nbounds = [0, 0, 10, 10]\n[[query]]\nstart = [1, 1]\ngoal = [9, 9]\n"),
        ("sphere.toml", "[world]\nbounds = [0, 0, 0, 10, 10, 10]\n[[query]]\nstart = [1, 1, 1]\ngoal = [9, 9, 9]\n"),
        (
            "joints.toml",
            "[world]\nbounds = [-5, -5, 5, 5]\n[robot]\nlinks = [1, 1]\n[[query]]\nstart = [0, 0]\ngoal = [1, 1]\n",
        ),
    ];
    for (name, text) in worlds {
        let f = write(&dir, name, &format!("{target}{text}"));
        refused(&["plan", &f], &[&format!("{name}:1:"), "[target]"]);
    }
}

#[test]
fn a_random_target_walk_is_bounded_at_load_naming_its_line() {
    let dir = scratch("target");
    for (steps, needle) in [("0", "random_steps = 0"), ("100000000000", "random_steps = 100000000000")] {
        let f = write(&dir, "c.toml", &format!("{GRID}[target]\nrandom_steps = {steps}\n"));
        refused(&["plan", &f, "--algorithm", "mt-dstar-lite"], &["c.toml:7:", needle, "MAX_TRAJECTORY_STEPS"]);
    }
    let jump = write(&dir, "j.toml", &format!("{GRID}[target]\ntrajectory = [[3, 1], [0, 0]]\n"));
    refused(&["plan", &jump, "--algorithm", "mt-dstar-lite"], &["j.toml:7:", "trajectory"]);
}

#[test]
fn a_navigation_function_over_a_huge_world_is_refused_before_it_is_built() {
    let dir = scratch("nav");
    // 150 bytes declaring a 2850 × 2850 world: a 5700 × 5700 lattice at the default resolution.
    let f = write(
        &dir,
        "nav.toml",
        "[world]\nbounds = [0, 0, 2850, 2850]\n[[query]]\nstart = [1, 1]\ngoal = [2800, 2800]\n",
    );
    refused(&["plan", &f, "--algorithm", "navigation-function"], &["nav.toml", "32490000 cells", "max_cells"]);
    // The limit is a documented parameter: a coarser raster under it runs.
    let coarse = ["--param", "navigation-function.resolution=100"];
    assert_eq!(
        pp(&[&["plan", &f, "--algorithm", "navigation-function"][..], &coarse[..]].concat()).status.code(),
        Some(0)
    );
    refused(
        &["plan", &f, "--param", "navigation-function.max_cells=-1"],
        &["nav.toml: --param navigation-function.max_cells", "-1"],
    );
}

#[test]
fn a_tiny_resolution_is_refused_with_its_value_as_written() {
    let dir = scratch("resolution");
    let f = write(&dir, "r.toml", &GRID.replace("[[query]]", "resolution = 1e-300\n[[query]]"));
    refused(&["plan", &f], &["r.toml:3:", "resolution 1e-300 must be"]);
    let g = write(&dir, "g.toml", GRID);
    refused(&["plan", &g, "--resolution", "1e-300"], &["g.toml: --resolution 1e-300: resolution 1e-300 must be"]);
    // A sampling step below the space's floor: its value as written, at its line or flag.
    let w = write(&dir, "w.toml", "[world]\nbounds = [0, 0, 10, 10]\n[[query]]\nstart = [1, 1]\ngoal = [9, 9]\n");
    let e = refused(
        &["plan", &w, "--algorithm", "rrt-connect", "--param", "rrt-connect.step=1e-300"],
        &["w.toml: --param rrt-connect.step: step 1e-300 is below 1e-9 x the longest extent"],
    );
    assert!(e.len() < 300, "{e}");
    let ws = write(
        &dir,
        "ws.toml",
        &format!("{}[params.rrt-connect]\nstep = 1e-300\n", std::fs::read_to_string(&w).unwrap()),
    );
    refused(&["plan", &ws], &["ws.toml:7: parameter `rrt-connect.step`: step 1e-300 is below"]);
}

/// Issue 17: when flags rewrite a scenario, an error at a key a flag wrote names the flag and
/// its value (never a line of the rewritten TOML), any other error the line of the file as
/// written; a bare map's errors name the flag too, not `file:0`. Negative values reach the
/// check instead of clap's "unexpected argument".
#[test]
fn errors_after_flags_name_the_flag_or_the_line_as_written() {
    let dir = scratch("flags");
    let text = "# a comment\nname = \"g\"\n[map]\nascii_inline = \"..#.\\n....\\n\"\n\n[[query]]\nstart = [0, 0]\ngoal = [3, 1]\n[params.rrt]\nstep = -1\n";
    let g = write(&dir, "g.toml", text);
    for (flags, needle) in [
        (&["--radius", "-1"][..], "g.toml: --radius -1: robot radius -1 must be finite"),
        (&["--radius", "NaN"][..], "g.toml: --radius NaN: robot radius NaN"),
        (&["--inflation-radius", "-2"][..], "g.toml: --inflation-radius -2: inflation_radius -2 must be"),
        (&["--movement", "six"][..], "g.toml: --movement six: movement \"six\" is not one of"),
        (&["--from", "0,0", "--to", "99,0"][..], "g.toml: --to 99,0: query 0: goal [99, 0] is outside"),
        (&["--from", "0,0,0", "--to", "1,1"][..], "g.toml: --from 0,0,0: query 0: start"),
        (&["--origin", "1,2,3,4", "--resolution", "1"][..], "g.toml: --origin 1,2,3,4: origin"),
        // Not written by a flag: the line of the file as written (line 10, `step = -1`).
        (&["--movement", "four"][..], "g.toml:10: parameter `rrt.step`"),
        // A start blocked once the flag's radius inflates the wall: the query's own line.
        (&["--radius", "1e308"][..], "g.toml:7: query 0: start [0, 0] is blocked"),
    ] {
        refused(&[&["plan", &g][..], flags].concat(), &[needle]);
    }
    let world = write(&dir, "w.toml", "[world]\nbounds = [0, 0, 10, 10]\n[[query]]\nstart = [1, 1]\ngoal = [9, 9]\n");
    refused(&["plan", &world, "--frame", "cells"], &["w.toml: --frame cells: the scenario has no [map]"]);
    let map = write(&dir, "a.txt", "..#.\n....\n");
    for (flags, needle) in [
        (&["--to", "9,1"][..], "a.txt: --to 9,1: query 0: goal [9, 1] is outside"),
        (&["--to", "2,0"][..], "a.txt: --to 2,0: query 0: goal [2, 0] is blocked"),
        (&["--to", "3,1", "--radius", "-0.5"][..], "a.txt: --radius -0.5: robot radius"),
        (&["--to", "3,1", "--frame", "world"][..], "a.txt: --frame world: frame = \"world\" needs"),
    ] {
        refused(&[&["plan", &map, "--from", "0,0"][..], flags].concat(), &[needle]);
    }
    assert_eq!(pp(&["plan", &map, "--from", "0,0", "--to", "3,1"]).status.code(), Some(0));
}

/// Issue 17: a huge `--repeat` is refused before the first run (every run's record is kept),
/// not an allocation abort; an output folder that cannot be made fails before the table.
#[test]
fn huge_repeats_and_unwritable_output_folders_fail_before_running() {
    let dir = scratch("repeat");
    let g = write(&dir, "g.toml", GRID);
    for command in ["plan", "compare"] {
        refused(&[command, &g, "--repeat", "99999999999999"], &["--repeat 99999999999999", "MAX_RUNS"]);
    }
    let file = write(&dir, "file", "");
    refused(&["plan", &g, "--out", &format!("{file}/sub")], &["--out", "creating the folder"]);
}
