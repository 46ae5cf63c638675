//! Planner behaviour on a test-only box world, checked by an independent oracle.

mod common;

use common::{BoxWorld, check_path, one_box};
use pp_sampling::*;
use proptest::prelude::*;

/// Runs every planner with a moderate budget; (name, result).
fn run_all(world: &BoxWorld<2>, start: [f64; 2], goal: [f64; 2], seed: u64) -> Vec<(&'static str, SamplingResult<2>)> {
    let step = 0.5;
    let star = RrtStarConfig {
        step: Some(step),
        termination: Termination::iterations(1500),
        record_tree: true,
        ..Default::default()
    };
    vec![
        (
            "rrt",
            rrt(world, start, goal, &RrtConfig { step: Some(step), record_tree: true, ..Default::default() }, seed)
                .unwrap(),
        ),
        ("rrt_star", rrt_star(world, start, goal, &star, seed).unwrap()),
        ("informed_rrt_star", informed_rrt_star(world, start, goal, &star, seed).unwrap()),
        (
            "rrt_connect",
            rrt_connect(
                world,
                start,
                goal,
                &RrtConnectConfig { step: Some(step), record_tree: true, ..Default::default() },
                seed,
            )
            .unwrap(),
        ),
        (
            "bit_star",
            bit_star(
                world,
                start,
                goal,
                &BitStarConfig {
                    max_batches: 10,
                    record_tree: true,
                    termination: Termination::iterations(100_000),
                    ..Default::default()
                },
                seed,
            )
            .unwrap(),
        ),
        (
            "abit_star",
            abit_star(
                world,
                start,
                goal,
                &AbitStarConfig {
                    max_batches: 10,
                    record_tree: true,
                    termination: Termination::iterations(100_000),
                    ..Default::default()
                },
                seed,
            )
            .unwrap(),
        ),
    ]
}

/// Random world: up to 8 boxes in [0, 10]^2, start and goal drawn until free.
fn random_world() -> impl Strategy<Value = (BoxWorld<2>, [f64; 2], [f64; 2])> {
    let boxes = prop::collection::vec((0.0..9.0f64, 0.0..9.0f64, 0.2..3.0f64, 0.2..3.0f64), 0..8);
    (boxes, prop::collection::vec((0.0..10.0f64, 0.0..10.0f64), 20)).prop_filter_map(
        "start and goal must be free",
        |(bs, pts)| {
            let world = BoxWorld {
                lo: [0.0, 0.0],
                hi: [10.0, 10.0],
                boxes: bs.into_iter().map(|(x, y, w, h)| ([x, y], [(x + w).min(10.0), (y + h).min(10.0)])).collect(),
            };
            let free: Vec<[f64; 2]> =
                pts.into_iter().map(|(x, y)| [x, y]).filter(|p| world.is_valid(p)).take(2).collect();
            (free.len() == 2).then(|| (world.clone(), free[0], free[1]))
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(12)))]

    #[test]
    fn no_returned_path_collides((world, start, goal) in random_world(), seed in 0u64..1000) {
        for (name, r) in run_all(&world, start, goal, seed) {
            if let Some(p) = &r.path {
                prop_assert!(check_path(&world, p, start, goal, 1e-3).is_ok(), "{name}: {:?}", check_path(&world, p, start, goal, 1e-3));
                prop_assert_eq!(r.stats.final_cost, Some(p.cost), "{}", name);
                let (short, _) = shortcut(&world, p, &pp_geometry::ShortcutConfig::default(), seed).unwrap();
                prop_assert!(check_path(&world, &short, start, goal, 1e-3).is_ok(), "{name} shortcut: {:?}", check_path(&world, &short, start, goal, 1e-3));
            } else {
                prop_assert_eq!(r.stats.final_cost, None, "{}", name);
            }
            // Every recorded tree edge passed a motion check too.
            for (a, b) in &r.tree_edges {
                prop_assert!(world.motion_valid(a, b), "{name}: tree edge {a:?}-{b:?} collides");
            }
        }
    }
}

#[test]
fn every_planner_solves_the_one_box_world_over_many_seeds() {
    let (world, start, goal, optimum) = one_box();
    for seed in 0..20 {
        for (name, r) in run_all(&world, start, goal, seed) {
            let p = r.path.unwrap_or_else(|| panic!("{name} seed {seed} found no path"));
            check_path(&world, &p, start, goal, 1e-3).unwrap_or_else(|e| panic!("{name} seed {seed}: {e}"));
            assert!(p.cost > optimum - 1e-9, "{name} seed {seed}: cost {} below the optimum {optimum}", p.cost);
            assert!(r.stats.first_solution_us.is_some() && r.stats.first_solution_iteration.is_some());
            assert!(r.stats.collision_checks > 0 && r.stats.tree_size > 1);
        }
    }
}

#[test]
fn same_seed_same_result_different_seed_different_tree() {
    let (world, start, goal, _) = one_box();
    let a = run_all(&world, start, goal, 11);
    let b = run_all(&world, start, goal, 11);
    let c = run_all(&world, start, goal, 12);
    for ((name, ra), ((_, rb), (_, rc))) in a.iter().zip(b.iter().zip(c.iter())) {
        assert_eq!(ra.path, rb.path, "{name}");
        assert_eq!(ra.tree_edges, rb.tree_edges, "{name}");
        assert_eq!(ra.stats.iterations, rb.stats.iterations, "{name}");
        assert_eq!(ra.stats.collision_checks, rb.stats.collision_checks, "{name}");
        let costs = |r: &SamplingResult<2>| r.stats.cost_history.iter().map(|c| c.cost).collect::<Vec<_>>();
        assert_eq!(costs(ra), costs(rb), "{name}");
        assert_ne!(ra.tree_edges, rc.tree_edges, "{name}: seeds 11 and 12 grew the same tree");
    }
}

fn assert_converges(name: &str, r: &SamplingResult<2>, optimum: f64, within: f64) {
    let h = &r.stats.cost_history;
    assert!(!h.is_empty(), "{name}: no solution");
    for w in h.windows(2) {
        assert!(
            w[1].iteration >= w[0].iteration && w[1].time_us >= w[0].time_us && w[1].cost <= w[0].cost,
            "{name}: cost went up: {w:?}"
        );
    }
    let last = h.last().unwrap().cost;
    let final_cost = r.stats.final_cost.unwrap();
    assert!((final_cost - last).abs() <= 1e-9 * last, "{name}: final cost {final_cost} but history ends at {last}");
    assert!(last <= optimum * (1.0 + within), "{name}: final cost {last} not within {within} of {optimum}");
}

#[test]
fn optimising_planners_approach_the_known_optimum() {
    let (world, start, goal, optimum) = one_box();
    let config = RrtStarConfig { step: Some(1.0), termination: Termination::iterations(6000), ..Default::default() };
    for seed in 0..3 {
        let r = rrt_star(&world, start, goal, &config, seed).unwrap();
        assert_converges("rrt_star", &r, optimum, 0.05);
        let r = informed_rrt_star(&world, start, goal, &config, seed).unwrap();
        assert_converges("informed_rrt_star", &r, optimum, 0.02);
        let r = bit_star(&world, start, goal, &BitStarConfig { max_batches: 30, ..Default::default() }, seed).unwrap();
        assert_converges("bit_star", &r, optimum, 0.05);
    }
}

#[test]
fn more_iterations_never_cost_more() {
    // Same seed, larger budget: the run is a prefix, so the cost can only improve.
    let (world, start, goal, _) = one_box();
    for planner in [rrt_star::<2, BoxWorld<2>>, informed_rrt_star::<2, BoxWorld<2>>] {
        let mut last = f64::INFINITY;
        for n in [500, 1000, 2000, 4000] {
            let config = RrtStarConfig { termination: Termination::iterations(n), ..Default::default() };
            let cost = planner(&world, start, goal, &config, 5).unwrap().stats.final_cost.unwrap();
            assert!(cost <= last, "{n} iterations: {cost} > {last}");
            last = cost;
        }
    }
}

#[test]
fn stop_at_first_solution_stops_early() {
    let (world, start, goal, _) = one_box();
    let config = RrtStarConfig { stop_at_first_solution: true, ..Default::default() };
    let r = rrt_star(&world, start, goal, &config, 1).unwrap();
    assert_eq!(r.stats.cost_history.len(), 1);
    assert_eq!(Some(r.stats.iterations), r.stats.first_solution_iteration);
    let r = bit_star(&world, start, goal, &BitStarConfig { stop_at_first_solution: true, ..Default::default() }, 1)
        .unwrap();
    assert_eq!(r.stats.cost_history.len(), 1);
    assert!(r.path.is_some());
}

#[test]
fn unreachable_goal_is_none_not_error() {
    // A wall across the whole square.
    let world = BoxWorld { lo: [0.0, 0.0], hi: [10.0, 10.0], boxes: vec![([4.0, -1.0], [6.0, 11.0])] };
    let (s, g) = ([1.0, 5.0], [9.0, 5.0]);
    let r =
        rrt(&world, s, g, &RrtConfig { termination: Termination::iterations(2000), ..Default::default() }, 0).unwrap();
    assert!(r.path.is_none() && r.stats.iterations == 2000 && r.stats.final_cost.is_none());
    let r = rrt_connect(
        &world,
        s,
        g,
        &RrtConnectConfig { termination: Termination::iterations(2000), ..Default::default() },
        0,
    )
    .unwrap();
    assert!(r.path.is_none());
    let r =
        rrt_star(&world, s, g, &RrtStarConfig { termination: Termination::iterations(500), ..Default::default() }, 0)
            .unwrap();
    assert!(r.path.is_none() && r.stats.first_solution_us.is_none());
    let r = bit_star(&world, s, g, &BitStarConfig { max_batches: 3, ..Default::default() }, 0).unwrap();
    assert!(r.path.is_none());
}

#[test]
fn three_dimensional_wall_with_a_hole() {
    // Wall x in [4, 6] with a 2 x 2 hole around (5, 5, 5).
    let boxes = vec![
        ([4.0, 0.0, 0.0], [6.0, 4.0, 10.0]),
        ([4.0, 6.0, 0.0], [6.0, 10.0, 10.0]),
        ([4.0, 4.0, 0.0], [6.0, 6.0, 4.0]),
        ([4.0, 4.0, 6.0], [6.0, 6.0, 10.0]),
    ];
    let world = BoxWorld { lo: [0.0; 3], hi: [10.0; 3], boxes };
    let (s, g) = ([1.0, 1.0, 1.0], [9.0, 9.0, 9.0]);
    for seed in 0..5 {
        let r = rrt_connect(&world, s, g, &RrtConnectConfig { step: Some(0.5), ..Default::default() }, seed).unwrap();
        check_path(&world, &r.path.unwrap(), s, g, 1e-3).unwrap();
        let c = RrtStarConfig { termination: Termination::iterations(3000), ..Default::default() };
        let r = informed_rrt_star(&world, s, g, &c, seed).unwrap();
        check_path(&world, &r.path.unwrap(), s, g, 1e-3).unwrap();
        let r = bit_star(&world, s, g, &BitStarConfig { max_batches: 10, ..Default::default() }, seed).unwrap();
        check_path(&world, &r.path.unwrap(), s, g, 1e-3).unwrap();
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let (world, start, goal, _) = one_box();
    let rc = RrtConfig::default();
    assert!(matches!(rrt(&world, [5.0, 5.0], goal, &rc, 0), Err(SamplingError::InCollision { what: "start", .. })));
    assert!(matches!(rrt(&world, start, [5.0, 4.0], &rc, 0), Err(SamplingError::InCollision { what: "goal", .. })));
    assert!(matches!(
        rrt(&world, start, [10.5, 5.0], &rc, 0),
        Err(SamplingError::OutOfBounds { what: "goal", axis: 0, .. })
    ));
    assert!(matches!(
        rrt_connect(&world, [f64::NAN, 1.0], goal, &RrtConnectConfig::default(), 0),
        Err(SamplingError::NonFinite { what: "start", axis: 0, .. })
    ));
    assert_eq!(
        rrt(&world, start, goal, &RrtConfig { step: Some(0.0), ..rc.clone() }, 0),
        Err(SamplingError::InvalidStep(0.0))
    );
    assert_eq!(
        rrt_connect(&world, start, goal, &RrtConnectConfig { step: Some(-1.0), ..Default::default() }, 0),
        Err(SamplingError::InvalidStep(-1.0))
    );
    assert_eq!(
        rrt(&world, start, goal, &RrtConfig { goal_bias: 1.5, ..rc.clone() }, 0),
        Err(SamplingError::InvalidGoalBias(1.5))
    );
    assert_eq!(
        rrt_star(&world, start, goal, &RrtStarConfig { goal_tolerance: Some(-0.1), ..Default::default() }, 0),
        Err(SamplingError::InvalidGoalTolerance(-0.1))
    );
    assert!(matches!(
        informed_rrt_star(&world, start, goal, &RrtStarConfig { rewire_factor: 0.0, ..Default::default() }, 0),
        Err(SamplingError::InvalidParameter { name: "rewire_factor", .. })
    ));
    assert!(matches!(
        bit_star(&world, start, goal, &BitStarConfig { batch_size: 0, ..Default::default() }, 0),
        Err(SamplingError::InvalidParameter { name: "batch_size", .. })
    ));
    let flat = BoxWorld { lo: [0.0, 0.0], hi: [10.0, 0.0], boxes: vec![] };
    assert!(matches!(rrt(&flat, [1.0, 0.0], [2.0, 0.0], &rc, 0), Err(SamplingError::EmptyBounds { axis: 1, .. })));
}

#[test]
fn start_equal_to_goal_is_a_one_state_path() {
    let (world, start, _, _) = one_box();
    let r = rrt_connect(&world, start, start, &RrtConnectConfig::default(), 0).unwrap();
    assert_eq!(r.path.unwrap().states, vec![start]);
    let r = bit_star(&world, start, start, &BitStarConfig::default(), 0).unwrap();
    assert_eq!(r.path.unwrap().states, vec![start]);
    let r = rrt_star(
        &world,
        start,
        start,
        &RrtStarConfig { termination: Termination::iterations(10), ..Default::default() },
        0,
    )
    .unwrap();
    assert_eq!(r.path.unwrap().cost, 0.0);
}

#[test]
fn time_budget_ends_an_unsolvable_bit_star_run() {
    // The start is boxed in: no batch ever yields an edge and batches are unlimited, so only
    // the clock can end the run (the clock is read per loop step, not per counted edge).
    let world = BoxWorld {
        lo: [0.0, 0.0],
        hi: [10.0, 10.0],
        boxes: vec![
            ([0.5, 0.5], [1.5, 0.9]),
            ([0.5, 1.1], [1.5, 1.5]),
            ([0.5, 0.5], [0.9, 1.5]),
            ([1.1, 0.5], [1.5, 1.5]),
        ],
    };
    let config = BitStarConfig {
        max_batches: u64::MAX,
        termination: Termination::time(std::time::Duration::from_millis(50)),
        batch_size: 10,
        ..Default::default()
    };
    let r = bit_star(&world, [1.0, 1.0], [9.0, 9.0], &config, 0).unwrap();
    assert!(r.path.is_none());
}
