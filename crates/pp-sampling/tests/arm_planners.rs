//! Every sampling planner (RRT, RRT-Connect, RRT*, Informed RRT*, BIT*) on arm problems of
//! several shapes (`tests/common/arm.rs`: the arm5 fixture, long links, a narrow slot,
//! self-collision on, seven links among polygons), motions checked by ArmSpace's default
//! certified check. Every returned path, and its shortcut, is re-checked by the independent dense
//! oracle (own kinematics and distances, poses every 1e-3 rad, joint limits, exact ends): 0
//! invalid paths.
//!
//! In the test suite: seeds 0..10 per planner and problem. The 100-seed sweep is the same test
//! with `PP_ARM_SWEEP=full`, in release (CI runs it):
//! `PP_ARM_SWEEP=full cargo test --release -p pp-sampling --test arm_planners`.
//! The arm5 problem is checked against fixtures/scenarios/arm5.toml, so the scene the planners
//! see is the fixture's.

mod common;

use common::arm::{ArmProblem, arm5, problems};
use pp_geometry::ShortcutConfig;
use pp_sampling::*;

/// Spacing of the oracle's poses along each edge (largest joint change), radians.
const DENSE: f64 = 1e-3;
const PLANNERS: [&str; 5] = ["rrt", "rrt_connect", "rrt_star", "informed_rrt_star", "bit_star"];

/// Iteration caps: in the suite, RRT* and Informed RRT* draw 600 samples and BIT* runs 4
/// batches of 100; the release sweep (`heavy`) gives them 3000 samples and 10 batches, so more
/// of their paths get checked. RRT and RRT-Connect stop at the first solution (cap 20 000).
fn plan<const N: usize>(
    planner: &str,
    space: &ArmSpace<'_, N>,
    start: [f64; N],
    goal: [f64; N],
    seed: u64,
    heavy: bool,
) -> SamplingResult<N> {
    let iterations = if heavy { 3000 } else { 600 };
    // The default step (0.2 × the diagonal of the joint bounds) and goal tolerance; iteration
    // caps instead of the default time budget, so runs are reproducible.
    let star = RrtStarConfig { termination: Termination::iterations(iterations), ..Default::default() };
    match planner {
        "rrt" => {
            let c = RrtConfig { termination: Termination::iterations(20_000), ..Default::default() };
            rrt(space, start, goal, &c, seed)
        }
        "rrt_connect" => rrt_connect(
            space,
            start,
            goal,
            &RrtConnectConfig { termination: Termination::iterations(20_000), ..Default::default() },
            seed,
        ),
        "rrt_star" => rrt_star(space, start, goal, &star, seed),
        "informed_rrt_star" => informed_rrt_star(space, start, goal, &star, seed),
        "bit_star" => {
            let c = BitStarConfig {
                batch_size: 100,
                max_batches: if heavy { 10 } else { 4 },
                termination: Termination::iterations(1_000_000),
                ..Default::default()
            };
            bit_star(space, start, goal, &c, seed)
        }
        _ => unreachable!("unknown planner {planner}"),
    }
    .unwrap()
}

/// The independent check of one returned path.
fn check_path<const N: usize>(p: &ArmProblem, states: &[[f64; N]]) -> Result<(), String> {
    if states.first().map(|s| s.to_vec()) != Some(p.start.clone()) {
        return Err(format!("starts at {:?}", states.first()));
    }
    if states.last().map(|s| s.to_vec()) != Some(p.goal.clone()) {
        return Err(format!("ends at {:?}", states.last()));
    }
    for w in states.windows(2) {
        let c = p.oracle.motion_clearance(&w[0], &w[1], DENSE);
        if c <= 0.0 {
            return Err(format!("edge {:?} -> {:?} collides (oracle clearance {c})", w[0], w[1]));
        }
    }
    Ok(())
}

/// Runs every planner over `seeds` on `p`; returns the solved count per planner and panics
/// listing every invalid path.
fn sweep<const N: usize>(p: &ArmProblem, seeds: std::ops::Range<u64>, heavy: bool) -> Vec<(&'static str, u64)> {
    let (arm, world) = p.oracle.to_pp();
    let space = ArmSpace::<N>::new(&arm, &world).unwrap();
    let start: [f64; N] = p.start.clone().try_into().unwrap();
    let goal: [f64; N] = p.goal.clone().try_into().unwrap();
    assert!(p.oracle.pose_free(&start) && p.oracle.pose_free(&goal), "{}: start and goal must be free", p.name);
    assert!(!p.oracle.motion_free(&start, &goal, DENSE), "{}: the straight motion must collide", p.name);
    let mut failures = Vec::new();
    let mut solved = Vec::new();
    for planner in PLANNERS {
        let mut n = 0;
        for seed in seeds.clone() {
            let r = plan(planner, &space, start, goal, seed, heavy);
            let Some(path) = r.path else { continue };
            n += 1;
            if let Err(e) = check_path(p, &path.states) {
                failures.push(format!("{} {planner} seed {seed}: {e}", p.name));
            }
            let (short, _) =
                shortcut(&space, &path, &ShortcutConfig { iterations: 50, ..Default::default() }, seed).unwrap();
            if let Err(e) = check_path(p, &short.states) {
                failures.push(format!("{} {planner} seed {seed} shortcut: {e}", p.name));
            }
        }
        solved.push((planner, n));
    }
    assert!(failures.is_empty(), "{} invalid paths:\n{}", failures.len(), failures.join("\n"));
    solved
}

fn sweep_all(seeds: std::ops::Range<u64>, heavy: bool) -> Vec<(&'static str, Vec<(&'static str, u64)>)> {
    problems()
        .iter()
        .map(|p| {
            let solved = match p.start.len() {
                3 => sweep::<3>(p, seeds.clone(), heavy),
                4 => sweep::<4>(p, seeds.clone(), heavy),
                5 => sweep::<5>(p, seeds.clone(), heavy),
                6 => sweep::<6>(p, seeds.clone(), heavy),
                7 => sweep::<7>(p, seeds.clone(), heavy),
                n => panic!("no dispatch for {n} joints"),
            };
            println!("{:<15} {solved:?}", p.name);
            (p.name, solved)
        })
        .collect()
}

/// Seeds 0..10 with the test caps; `PP_ARM_SWEEP=full` (CI, in release) runs seeds 0..100
/// with the release caps.
#[test]
fn every_planner_on_every_arm_problem_no_invalid_path() {
    let full = std::env::var("PP_ARM_SWEEP").as_deref() == Ok("full");
    let n: u64 = if full { 100 } else { 10 };
    let all = sweep_all(0..n, full);
    // Not vacuous: RRT-Connect solves every problem on most seeds, and every planner solves
    // something (under these caps the single-tree planners rarely thread arm5's and the slot's
    // narrow passages; seven_polygons is solved by all).
    for (name, solved) in &all {
        let connect = solved.iter().find(|(p, _)| *p == "rrt_connect").map_or(0, |s| s.1);
        assert!(connect * 10 >= 8 * n, "{name}: rrt_connect solved {connect}/{n}");
    }
    for planner in PLANNERS {
        let total: u64 = all.iter().map(|(_, s)| s.iter().find(|(p, _)| *p == planner).map_or(0, |x| x.1)).sum();
        assert!(total * 10 >= 5 * n, "{planner} solved only {total} of {} runs", 5 * n);
    }
}

/// Reads the numbers after `key =` on its line (or the following lines up to the closing `]`).
fn numbers(text: &str, section: &str, key: &str) -> Vec<f64> {
    let body = &text[text.find(section).unwrap_or_else(|| panic!("no {section}")) + section.len()..];
    let start = body.find(&format!("\n{key} =")).unwrap_or_else(|| panic!("no {key} in {section}"));
    let rest = &body[start + key.len() + 3..];
    let mut depth = 0;
    let mut out = String::new();
    for line in rest.lines() {
        let line = line.split('#').next().unwrap_or("");
        for ch in line.chars() {
            match ch {
                '[' => depth += 1,
                ']' => depth -= 1,
                _ => {}
            }
            out.push(if ch == '[' || ch == ']' || ch == ',' { ' ' } else { ch });
        }
        out.push(' ');
        if depth <= 0 {
            break;
        }
    }
    out.split_whitespace().map(|v| v.parse::<f64>().unwrap_or_else(|_| panic!("{key}: {v:?}"))).collect()
}

#[test]
fn arm5_problem_is_the_fixture() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/arm5.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let p = arm5();
    let rects: Vec<f64> = p.oracle.rects.iter().flat_map(|(lo, hi)| [lo[0], lo[1], hi[0], hi[1]]).collect();
    assert_eq!(numbers(&text, "[world]", "rects"), rects);
    assert_eq!(numbers(&text, "[robot]", "links"), p.oracle.links);
    assert_eq!(numbers(&text, "[robot]", "base"), p.oracle.base.to_vec());
    assert_eq!(numbers(&text, "[robot]", "joint_limits"), vec![p.oracle.limits.0, p.oracle.limits.1]);
    assert_eq!(numbers(&text, "[robot]", "link_radius"), vec![p.oracle.link_radius]);
    assert!(text.contains("self_collision = false") && !p.oracle.self_collision);
    assert_eq!(numbers(&text, "[[query]]", "start"), p.start);
    assert_eq!(numbers(&text, "[[query]]", "goal"), p.goal);
}
