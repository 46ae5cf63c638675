//! Defaults that solve (issue 15): every planner with its default configuration (only the
//! termination capped by iterations, so the runs are reproducible and short) on the seed arm
//! case and a 100 × 100 maze; the termination conditions; every path checked by an independent
//! oracle.

mod common;

use common::arm::{GOAL, RESOLUTION, START, seed_scene};
use common::{BoxWorld, check_path, one_box};
use pp_geometry::{JointLimits, PlanarArm, World2};
use pp_sampling::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

#[test]
fn rrt_and_rrt_connect_solve_the_seed_arm_case_with_their_defaults() {
    // Issue 15: RRT solved 0 of 10 runs in 100 000 iterations with a step of pi/25; OMPL's RRT,
    // whose range is 0.2 x the space's extent, solves all. With the same default it solves here.
    let oracle = seed_scene();
    let arm = PlanarArm::new(
        oracle.base,
        &oracle.links,
        JointLimits::All([oracle.limits.0, oracle.limits.1]),
        oracle.link_radius,
        false,
    )
    .unwrap();
    let world = oracle
        .rects
        .iter()
        .fold(World2::builder([-6.0, -6.0, 6.0, 6.0]), |b, (lo, hi)| b.rect(*lo, *hi))
        .build()
        .unwrap();
    let space = ArmSpace::<5>::new(&arm, &world).unwrap(); // certified motion checks
    let (lo, hi) = space.bounds();
    let step = default_step(&lo, &hi);
    assert!((step - 0.2 * (5.0f64).sqrt() * std::f64::consts::TAU).abs() < 1e-12);
    for seed in 0..3 {
        let rrt_config = RrtConfig { termination: Termination::iterations(20_000), ..Default::default() };
        let connect_config = RrtConnectConfig { termination: Termination::iterations(20_000), ..Default::default() };
        for (name, r) in [
            ("rrt", rrt(&space, START, GOAL, &rrt_config, seed).unwrap()),
            ("rrt-connect", rrt_connect(&space, START, GOAL, &connect_config, seed).unwrap()),
        ] {
            let path = r.path.unwrap_or_else(|| panic!("{name} seed {seed}: no path"));
            assert_eq!((path.states[0], *path.states.last().unwrap()), (START, GOAL));
            for w in path.states.windows(2) {
                assert!(euclidean(&w[0], &w[1]) <= step + 1e-9, "{name} seed {seed}: edge longer than the step");
                assert!(oracle.motion_free(&w[0], &w[1], RESOLUTION), "{name} seed {seed}: edge collides");
            }
        }
    }
}

/// The 100 × 100 serpentine maze of the bench (walls as boxes, a point robot).
fn maze() -> (BoxWorld<2>, [f64; 2], [f64; 2]) {
    let mut boxes = Vec::new();
    for (k, x) in [20.0, 40.0, 60.0, 80.0].into_iter().enumerate() {
        boxes.push(if k % 2 == 0 { ([x - 1.0, 0.0], [x + 1.0, 97.0]) } else { ([x - 1.0, 3.0], [x + 1.0, 100.0]) });
    }
    (BoxWorld { lo: [0.0, 0.0], hi: [100.0, 100.0], boxes }, [5.0, 5.0], [95.0, 5.0])
}

#[test]
fn anytime_planners_solve_the_maze_with_their_defaults() {
    // Issue 15: with the old 10 000-iteration default RRT* and Informed RRT* solved 0 of 10.
    let (world, s, g) = maze();
    let t = Termination::iterations(6000);
    for seed in 0..2 {
        let star = RrtStarConfig { termination: t.clone(), ..Default::default() };
        let bit = BitStarConfig { termination: t.clone(), max_batches: 30, ..Default::default() };
        // The inflated (greedy) searches take more edges per batch than BIT*'s in a maze.
        let abit =
            AbitStarConfig { termination: Termination::iterations(60_000), max_batches: 60, ..Default::default() };
        for (name, r) in [
            ("rrt-star", rrt_star(&world, s, g, &star, seed).unwrap()),
            ("informed-rrt-star", informed_rrt_star(&world, s, g, &star, seed).unwrap()),
            ("bit-star", bit_star(&world, s, g, &bit, seed).unwrap()),
            ("abit-star", abit_star(&world, s, g, &abit, seed).unwrap()),
        ] {
            let p = r.path.unwrap_or_else(|| panic!("{name} seed {seed}: no path {:?}", r.stats));
            check_path(&world, &p, s, g, 1e-2).unwrap_or_else(|e| panic!("{name} seed {seed}: {e}"));
            let h = &r.stats.cost_history;
            assert!(h.windows(2).all(|w| w[1].cost < w[0].cost && w[1].time_us >= w[0].time_us), "{name}: {h:?}");
        }
    }
}

#[test]
fn every_termination_condition_ends_a_run() {
    let (world, s, g, optimum) = one_box();
    // Cost threshold: the anytime planners stop once the path is good enough.
    let good = optimum * 1.2;
    let t = Termination::iterations(50_000).with_cost_threshold(good);
    let star = RrtStarConfig { termination: t.clone(), step: Some(1.0), ..Default::default() };
    let r = rrt_star(&world, s, g, &star, 1).unwrap();
    assert!(r.stats.final_cost.unwrap() <= good && r.stats.iterations < 50_000);
    let bit = BitStarConfig { termination: t.clone(), ..Default::default() };
    let r = bit_star(&world, s, g, &bit, 1).unwrap();
    assert!(r.stats.final_cost.unwrap() <= good && r.stats.iterations < 50_000);
    let abit = AbitStarConfig { termination: t, ..Default::default() };
    let r = abit_star(&world, s, g, &abit, 1).unwrap();
    assert!(r.stats.final_cost.unwrap() <= good && r.stats.iterations < 50_000);

    // A cancel flag set before the call: the run stops within 32 steps.
    let flag = Arc::new(AtomicBool::new(true));
    let t = Termination::iterations(u64::MAX).with_cancel(flag.clone());
    let r = rrt_star(&world, s, g, &RrtStarConfig { termination: t.clone(), ..Default::default() }, 0).unwrap();
    assert!(r.stats.iterations <= 32, "{}", r.stats.iterations);
    let blocked = BoxWorld { lo: [0.0, 0.0], hi: [10.0, 10.0], boxes: vec![([4.0, -1.0], [6.0, 11.0])] };
    let r = rrt(&blocked, s, g, &RrtConfig { termination: t.clone(), ..Default::default() }, 0).unwrap();
    assert!(r.path.is_none() && r.stats.iterations <= 32);
    flag.store(false, Ordering::Relaxed);

    // A callback that stops after it was polled a few times.
    let polls = Arc::new(std::sync::atomic::AtomicU64::new(0));
    let counter = polls.clone();
    let t = Termination::iterations(u64::MAX)
        .with_callback(StopCallback::new(move || counter.fetch_add(1, Ordering::Relaxed) >= 3));
    let r = rrt_connect(&blocked, s, g, &RrtConnectConfig { termination: t, ..Default::default() }, 0).unwrap();
    assert!(r.path.is_none() && polls.load(Ordering::Relaxed) == 4);

    // NaN thresholds are rejected.
    let t = Termination::iterations(10).with_cost_threshold(f64::NAN);
    assert!(rrt(&world, s, g, &RrtConfig { termination: t, ..Default::default() }, 0).is_err());
}

#[test]
fn tiny_steps_are_rejected_not_allocated() {
    let (world, s, g, _) = one_box();
    let diag = 200f64.sqrt();
    let tiny = 1e-10 * diag;
    assert_eq!(
        rrt_connect(&world, s, g, &RrtConnectConfig { step: Some(tiny), ..Default::default() }, 0),
        Err(SamplingError::InvalidStep(tiny))
    );
    // The smallest accepted step with a small cap: the trees stop at 3 x max_iterations + 2 vertices.
    let config =
        RrtConnectConfig { step: Some(2e-9 * diag), termination: Termination::iterations(50), ..Default::default() };
    let r = rrt_connect(&world, s, g, &config, 0).unwrap();
    assert!(r.path.is_none() && r.stats.tree_size <= 3 * 50 + 2, "{}", r.stats.tree_size);
}
