//! The seed's cases as fixture scenes: an open field, a U-shaped trap, many obstacles between
//! start and goal, an obstacle next to the goal with a large repulsion radius. Every run is
//! checked by the independent clearance checker of `common`.

mod common;

use common::{Scene, Shape, check_world_run, dist, u_trap};
use pp_grid::{Cell2, Grid2};
use pp_reactive::{
    EscapeConfig, NavigationConfig, Outcome, PotentialFieldConfig, ReactiveRun, navigation_function,
    navigation_function_grid, potential_field, potential_field_escape, potential_field_escape_grid,
    potential_field_grid,
};

const RADIUS: f64 = 0.5;
const BOUNDS: [f64; 4] = [0.0, 0.0, 30.0, 30.0];

fn open_field() -> Scene {
    Scene::new(
        BOUNDS,
        vec![Shape::Circle([15.0, 5.0], 1.5), Shape::Circle([5.0, 25.0], 1.5), Shape::Rect([20.0, 2.0], [24.0, 6.0])],
    )
}

const U_START: [f64; 2] = [10.0, 15.0];
const U_GOAL: [f64; 2] = [25.0, 15.0];

/// A band of discs across the way, open only near the top of the world.
fn many_obstacles() -> Scene {
    let mut shapes = Vec::new();
    for (column, x) in [12.0, 15.0, 18.0].into_iter().enumerate() {
        for row in 0..9 {
            let y = 1.0 + 2.6 * row as f64 + 1.3 * (column % 2) as f64;
            shapes.push(Shape::Circle([x, y], 1.0));
        }
    }
    Scene::new(BOUNDS, shapes)
}
const MANY_START: [f64; 2] = [3.0, 10.0];
const MANY_GOAL: [f64; 2] = [27.0, 10.0];

/// A disc 1.5 from the goal: the goal's clearance for the robot is 1.0.
fn goal_neighbour() -> Scene {
    Scene::new(BOUNDS, vec![Shape::Circle([25.0, 16.5], 0.5)])
}
const NEIGHBOUR_START: [f64; 2] = [5.0, 15.0];
const NEIGHBOUR_GOAL: [f64; 2] = [25.0, 15.0];

fn assert_reached(run: &ReactiveRun, goal: [f64; 2], tolerance: f64) {
    assert_eq!(run.outcome, Outcome::Reached, "ended {:?} after {} steps", run.outcome, run.steps);
    let last = *run.trajectory.last().unwrap();
    assert!(dist(last, goal) <= tolerance, "reached but {last:?} is {} from the goal", dist(last, goal));
    assert!(run.min_clearance > 0.0);
}

#[test]
fn open_field_is_reached() {
    let scene = open_field();
    let config = PotentialFieldConfig::default();
    let run = potential_field(&scene.world(), [2.0, 2.0], [28.0, 28.0], RADIUS, &config).unwrap();
    check_world_run(&scene, &run, [2.0, 2.0], RADIUS);
    assert_reached(&run, [28.0, 28.0], config.goal_tolerance);
    // Nothing in the way: close to the straight line.
    assert!(run.path_length < 1.05 * dist([2.0, 2.0], [28.0, 28.0]));
}

#[test]
fn u_trap_catches_the_potential_field() {
    let scene = u_trap();
    let run = potential_field(&scene.world(), U_START, U_GOAL, RADIUS, &PotentialFieldConfig::default()).unwrap();
    check_world_run(&scene, &run, U_START, RADIUS);
    let Outcome::Stuck { at, step } = run.outcome else { panic!("expected stuck, got {:?}", run.outcome) };
    assert_eq!(step, run.steps);
    assert_eq!(at, *run.trajectory.last().unwrap());
    // Caught inside the U, in front of its closed side.
    assert!(6.0 < at[0] && at[0] < 14.0 && 11.0 < at[1] && at[1] < 19.0, "stuck at {at:?}");
    assert!(run.min_clearance > 0.0);
}

#[test]
fn u_trap_is_solved_by_the_navigation_function() {
    let scene = u_trap();
    let run = navigation_function(&scene.world(), U_START, U_GOAL, RADIUS, &NavigationConfig::default()).unwrap();
    check_world_run(&scene, &run, U_START, RADIUS);
    assert_reached(&run, U_GOAL, 0.0);
    // It had to leave through the open side (x < 6) first.
    assert!(run.trajectory.iter().any(|p| p[0] < 6.0));
}

#[test]
fn u_trap_escape_runs_are_bounded_and_reproducible() {
    let scene = u_trap();
    let world = scene.world();
    let config = EscapeConfig::default();
    for seed in 0..3 {
        let run = potential_field_escape(&world, U_START, U_GOAL, RADIUS, &config, seed).unwrap();
        check_world_run(&scene, &run, U_START, RADIUS);
        assert!(run.steps <= config.field.max_steps);
        assert!(run.min_clearance > 0.0);
        if run.outcome.is_reached() {
            assert_reached(&run, U_GOAL, config.field.goal_tolerance);
        }
        assert_eq!(run, potential_field_escape(&world, U_START, U_GOAL, RADIUS, &config, seed).unwrap());
    }
}

#[test]
fn many_obstacles_stop_the_potential_field_but_not_the_navigation_function() {
    let scene = many_obstacles();
    let world = scene.world();
    let run = potential_field(&world, MANY_START, MANY_GOAL, RADIUS, &PotentialFieldConfig::default()).unwrap();
    check_world_run(&scene, &run, MANY_START, RADIUS);
    let at = run.outcome.stuck_at().unwrap_or_else(|| panic!("expected stuck, got {:?}", run.outcome));
    assert!(at[0] < 12.0, "stuck at {at:?}, expected in front of the band");
    let nav = navigation_function(&world, MANY_START, MANY_GOAL, RADIUS, &NavigationConfig::default()).unwrap();
    check_world_run(&scene, &nav, MANY_START, RADIUS);
    assert_reached(&nav, MANY_GOAL, 0.0);
}

#[test]
fn obstacle_next_to_the_goal_with_a_large_repulsion_radius_is_not_reached() {
    let scene = goal_neighbour();
    let world = scene.world();
    let large = PotentialFieldConfig { repulsion_radius: 5.0, ..PotentialFieldConfig::default() };
    let run = potential_field(&world, NEIGHBOUR_START, NEIGHBOUR_GOAL, RADIUS, &large).unwrap();
    check_world_run(&scene, &run, NEIGHBOUR_START, RADIUS);
    let at = run.outcome.stuck_at().unwrap_or_else(|| panic!("expected stuck, got {:?}", run.outcome));
    assert!(large.goal_tolerance < dist(at, NEIGHBOUR_GOAL), "stuck at {at:?}, within the tolerance");
    // The same scene with a repulsion radius below the goal's clearance (1.0) is reached.
    let small = PotentialFieldConfig { repulsion_radius: 0.9, ..large };
    let run = potential_field(&world, NEIGHBOUR_START, NEIGHBOUR_GOAL, RADIUS, &small).unwrap();
    check_world_run(&scene, &run, NEIGHBOUR_START, RADIUS);
    assert_reached(&run, NEIGHBOUR_GOAL, small.goal_tolerance);
}

const U_GRID: &str = "\
..................
..................
..########........
.........#........
.........#........
.........#........
.........#........
..########........
..................
..................
";

#[test]
fn grid_u_trap_stuck_then_navigation_function_reaches_optimally() {
    let grid = Grid2::from_ascii(U_GRID).unwrap();
    let (start, goal) = (Cell2::new(5, 5), Cell2::new(15, 5));
    let config = PotentialFieldConfig { repulsion_radius: 2.0, ..PotentialFieldConfig::default() };
    let run = potential_field_grid(&grid, start, goal, 0.0, &config).unwrap();
    let at = run.outcome.stuck_at().unwrap_or_else(|| panic!("expected stuck, got {:?}", run.outcome));
    assert!(at[0] < 9.0 && 2.0 < at[1] && at[1] < 7.0, "stuck at {at:?}");
    let nav = navigation_function_grid(&grid, start, goal, 0.0, &NavigationConfig::default()).unwrap();
    assert_eq!(nav.outcome, Outcome::Reached);
    assert_eq!(*nav.trajectory.last().unwrap(), [15.0, 5.0]);
    // Every move is one legal 8-connected step between free cells.
    for w in nav.trajectory.windows(2) {
        let (dx, dy) = ((w[1][0] - w[0][0]).abs(), (w[1][1] - w[0][1]).abs());
        assert!(dx <= 1.0 && dy <= 1.0 && 0.0 < dx + dy);
        assert!(!grid.is_blocked(Cell2::new(w[1][0] as u32, w[1][1] as u32)));
    }
    // Oracle: the `pathfinding` crate's Dijkstra (no corner cutting), costs in 1e-9 units.
    let cost = |a: Cell2, b: Cell2| if a.x != b.x && a.y != b.y { 1_414_213_562u64 } else { 1_000_000_000 };
    let best = pathfinding::prelude::dijkstra(
        &start,
        |&c| {
            let mut out = Vec::new();
            for (dx, dy, _) in pp_grid::Movement2::EIGHT.steps() {
                if grid.can_step(c, *dx, *dy, pp_grid::Movement2::EIGHT) {
                    let n = Cell2::new((c.x as i32 + dx) as u32, (c.y as i32 + dy) as u32);
                    out.push((n, cost(c, n)));
                }
            }
            out
        },
        |&c| c == goal,
    )
    .unwrap();
    assert!((nav.path_length - best.1 as f64 * 1e-9).abs() < 1e-6, "{} vs {}", nav.path_length, best.1);
}

#[test]
fn grid_escape_is_seeded_and_bounded() {
    let grid = Grid2::from_ascii(U_GRID).unwrap();
    let config = EscapeConfig {
        field: PotentialFieldConfig { repulsion_radius: 2.0, ..PotentialFieldConfig::default() },
        ..EscapeConfig::default()
    };
    let (start, goal) = (Cell2::new(5, 5), Cell2::new(15, 5));
    let a = potential_field_escape_grid(&grid, start, goal, 0.0, &config, 11).unwrap();
    assert_eq!(a, potential_field_escape_grid(&grid, start, goal, 0.0, &config, 11).unwrap());
    assert!(a.steps <= config.field.max_steps);
    assert_eq!(a.trajectory.len(), a.steps + 1);
    assert!(a.trajectory.iter().all(|p| !grid.is_blocked(Cell2::new(p[0] as u32, p[1] as u32))));
    if a.outcome.is_reached() {
        assert_eq!(*a.trajectory.last().unwrap(), [15.0, 5.0]);
    }
}

#[test]
fn a_short_wall_across_the_way_is_escaped_by_the_random_walk() {
    // A flat wall facing the goal: the plain field stops in front of its middle (the repulsion
    // balances the attraction); a few random walks get it past an end.
    let scene = Scene::new(BOUNDS, vec![Shape::Rect([14.0, 13.0], [15.0, 17.0])]);
    let world = scene.world();
    let (start, goal) = ([5.0, 15.0], [25.0, 15.0]);
    let plain = potential_field(&world, start, goal, RADIUS, &PotentialFieldConfig::default()).unwrap();
    let at = plain.outcome.stuck_at().unwrap_or_else(|| panic!("expected stuck, got {:?}", plain.outcome));
    assert!(at[0] < 14.0, "stuck at {at:?}");
    let config = EscapeConfig::default();
    for seed in 0..8 {
        let run = potential_field_escape(&world, start, goal, RADIUS, &config, seed).unwrap();
        check_world_run(&scene, &run, start, RADIUS);
        assert_reached(&run, goal, config.field.goal_tolerance);
    }
}
