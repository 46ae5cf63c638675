//! The sense–walk–replan simulation: every planner reaches the goal exactly when the true
//! map connects it, along legal moves on the true map, never cheaper than the true optimum;
//! the recorded walk matches the outcome; expansion counts on one fixed case; bad input.

use pp_graph_search::dynamic::{DynamicError, ReplanPolicy, Replanner, SimulationConfig, hide_obstacles, simulate};
use pp_graph_search::{GridGraph2, NoTrace, SearchState, dijkstra};
use pp_grid::{Cell2, Grid2, GridError, Movement2};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(32)
}

fn xorshift(seed: u64) -> impl FnMut() -> u64 {
    let mut x = seed | 1;
    move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    }
}

fn random_grid(w: u32, h: u32, density: f64, rnd: &mut impl FnMut() -> u64) -> Grid2 {
    let mut g = Grid2::new(w, h).unwrap();
    for i in 0..g.n_cells() {
        if ((rnd() % 1000) as f64) < density * 1000.0 {
            g.set_blocked_index(i, true);
        }
    }
    g
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn every_planner_walks_legally_to_the_goal_when_one_exists(
        w in 4u32..20, h in 4u32..20, density in 0.0f64..0.4, unknown in 0.0f64..=1.0,
        radius in 0.0f64..4.0, seed in any::<u64>(), any_change in any::<bool>(), m in 0usize..3,
    ) {
        let mut rnd = xorshift(seed);
        let mut truth = random_grid(w, h, density, &mut rnd);
        let (start, goal) = (Cell2::new(0, 0), Cell2::new(w - 1, h - 1));
        truth.set_blocked(start, false);
        truth.set_blocked(goal, false);
        let believed = hide_obstacles(&truth, unknown, &mut rnd).unwrap();
        let movement = [Movement2::FOUR, Movement2::EIGHT, Movement2::EIGHT_CUTTING][m];
        let policy = if any_change { ReplanPolicy::AnyChange } else { ReplanPolicy::PathChanged };
        let config = SimulationConfig { sensor_radius: radius, movement, record: true, policy, ..SimulationConfig::default() };
        let g = GridGraph2::new(&truth, movement);
        let (best, _) = dijkstra(&g, truth.index(start), &truth.index(goal), &mut SearchState::new(), &mut NoTrace);
        for planner in Replanner::ALL {
            let o = simulate(&truth, &believed, start, goal, planner, &config).unwrap();
            prop_assert_eq!(o.reached, best.is_some(), "{:?}", planner);
            let r = o.record.as_ref().unwrap();
            prop_assert_eq!(r.steps.len() >= o.steps, true);
            let mut at = start;
            let mut cost = 0.0;
            for s in &r.steps {
                if s.position != at {
                    let (dx, dy) = (i64::from(s.position.x) - i64::from(at.x), i64::from(s.position.y) - i64::from(at.y));
                    prop_assert!(truth.can_step(at, dx as i32, dy as i32, movement), "{:?}: illegal move {} -> {}", planner, at, s.position);
                    cost += if dx == 0 || dy == 0 { 1.0 } else { std::f64::consts::SQRT_2 };
                    at = s.position;
                }
            }
            prop_assert!((cost - o.cost_walked).abs() < 1e-9);
            if let Some(best) = &best {
                prop_assert_eq!(at, goal);
                prop_assert!(best.cost - 1e-9 <= o.cost_walked);
                // With nothing unknown the walk is the optimal path and nothing is replanned.
                if unknown == 0.0 {
                    prop_assert!((o.cost_walked - best.cost).abs() < 1e-9);
                    prop_assert_eq!(o.replans, 0);
                }
            }
        }
    }
}

/// One fixed case, counts only: a 96×96 map of random walls, 30% of obstacles unknown,
/// sensor radius 5, replanning after every correcting step. D* Lite repairs; repeated A*
/// starts over. Measured when written: 6510 vs 61052 expansions (9.4×); asserted: ≥ 5×.
#[test]
fn dstar_lite_expands_far_fewer_nodes_than_repeated_astar() {
    let (start, goal) = (Cell2::new(1, 1), Cell2::new(94, 94));
    // The first seed whose walls leave the goal reachable.
    let (truth, mut rnd) = (2024u64..)
        .map(|seed| {
            let mut rnd = xorshift(seed);
            let mut truth = Grid2::new(96, 96).unwrap();
            for _ in 0..140 {
                let (x, y) = ((rnd() % 96) as u32, (rnd() % 96) as u32);
                let horizontal = rnd().is_multiple_of(2);
                for k in 0..12 {
                    let c = if horizontal { Cell2::new((x + k).min(95), y) } else { Cell2::new(x, (y + k).min(95)) };
                    truth.set_blocked(c, true);
                }
            }
            truth.set_blocked(start, false);
            truth.set_blocked(goal, false);
            (truth, rnd)
        })
        .find(|(truth, _)| {
            let g = GridGraph2::new(truth, Movement2::EIGHT);
            dijkstra(&g, truth.index(start), &truth.index(goal), &mut SearchState::new(), &mut NoTrace).0.is_some()
        })
        .unwrap();
    let believed = hide_obstacles(&truth, 0.3, &mut rnd).unwrap();
    let config = SimulationConfig { policy: ReplanPolicy::AnyChange, ..SimulationConfig::default() };
    let lite = simulate(&truth, &believed, start, goal, Replanner::DStarLite, &config).unwrap();
    let astar = simulate(&truth, &believed, start, goal, Replanner::AstarReplan, &config).unwrap();
    assert!(lite.reached && astar.reached);
    eprintln!(
        "fixed case: dstar-lite {} expansions over {} replans, astar-replan {} over {} (ratio {:.2})",
        lite.expanded_total,
        lite.replans,
        astar.expanded_total,
        astar.replans,
        astar.expanded_total as f64 / lite.expanded_total as f64
    );
    assert!(5 * lite.expanded_total <= astar.expanded_total);

    // Over the very same walk: A* from scratch at D* Lite's replan points, with the default
    // replanning rule. The baseline replays a repeated-A* walk exactly.
    let config = SimulationConfig { same_walk_baseline: true, ..SimulationConfig::default() };
    let lite = simulate(&truth, &believed, start, goal, Replanner::DStarLite, &config).unwrap();
    let astar = simulate(&truth, &believed, start, goal, Replanner::AstarReplan, &config).unwrap();
    assert_eq!(astar.baseline_expanded, Some(astar.expanded_total));
    let same_walk = lite.baseline_expanded.unwrap();
    eprintln!(
        "same walk: dstar-lite {} expansions, A* from scratch at the same points {same_walk}",
        lite.expanded_total
    );
    assert!(lite.expanded_total < same_walk);
}

#[test]
fn bad_simulation_input_is_a_typed_error() {
    let truth = Grid2::from_ascii("...\n.#.\n...\n").unwrap();
    let c = SimulationConfig::default();
    let other = Grid2::new(4, 3).unwrap();
    assert!(matches!(
        simulate(&truth, &other, Cell2::new(0, 0), Cell2::new(2, 2), Replanner::DStar, &c),
        Err(DynamicError::SizeMismatch { .. })
    ));
    assert_eq!(
        simulate(&truth, &truth, Cell2::new(1, 1), Cell2::new(2, 2), Replanner::DStar, &c).unwrap_err(),
        DynamicError::Grid(GridError::Blocked { what: "start", cell: vec![1, 1] })
    );
    assert!(matches!(
        simulate(&truth, &truth, Cell2::new(0, 0), Cell2::new(3, 2), Replanner::DStarLite, &c),
        Err(DynamicError::Grid(GridError::OutOfBounds { what: "goal", .. }))
    ));
    let bad = SimulationConfig { sensor_radius: f64::NAN, ..c };
    assert!(simulate(&truth, &truth, Cell2::new(0, 0), Cell2::new(2, 2), Replanner::LpaStar, &bad).is_err());
    assert!(hide_obstacles(&truth, -0.1, &mut || 0).is_err());
}

/// Issue 17: a sensor radius far beyond the map (1e5: once a scan of (2e5)² cells per step) is
/// clamped to the map, and sees what a radius just covering the map sees.
#[test]
fn huge_sensor_radius_is_clamped_to_the_map() {
    let truth = Grid2::from_ascii("......\n.####.\n......\n").unwrap();
    let believed = Grid2::new(6, 3).unwrap();
    let (s, t) = (Cell2::new(0, 1), Cell2::new(5, 1));
    let run = |r: f64| {
        let c = SimulationConfig { sensor_radius: r, ..SimulationConfig::default() };
        simulate(&truth, &believed, s, t, Replanner::DStarLite, &c).unwrap()
    };
    let (huge, covering) = (run(1e5), run(7.0));
    assert!(huge.reached && huge.replans == 0);
    assert_eq!(
        (huge.steps, huge.cost_walked, huge.expanded_total),
        (covering.steps, covering.cost_walked, covering.expanded_total)
    );
}
