//! Property tests on random worlds and grids. `PROPTEST_CASES` sets the number of cases
//! (default 48 per property).
//!
//! Oracles: the independent sampled clearance of `common`, a brute-force inflation and
//! potential for grids, and the `pathfinding` crate's Dijkstra for the grid navigation function.

mod common;

use common::{
    Scene, Shape, cases, check_trajectory, check_world_run, dist, sampled_clearance, sampled_moving_clearance,
};
use pp_grid::{Cell2, Grid2, Movement2};
use pp_reactive::{
    EscapeConfig, MovingCircle, MovingConfig, NavigationConfig, Outcome, PotentialFieldConfig, ReactiveRun,
    navigation_function, navigation_function_grid, potential_field, potential_field_escape, potential_field_grid,
    potential_field_moving,
};
use proptest::prelude::*;

const SIZE: f64 = 20.0;

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        ((1.0..SIZE - 1.0, 1.0..SIZE - 1.0), 0.3..2.5f64).prop_map(|((x, y), r)| Shape::Circle([x, y], r)),
        ((0.0..SIZE - 1.0, 0.0..SIZE - 1.0), (0.2..5.0f64, 0.2..5.0f64))
            .prop_map(|((x, y), (w, h))| Shape::Rect([x, y], [x + w, y + h])),
    ]
}

/// A random world with `shapes` obstacles, a robot radius in `radius` and free start and goal
/// points (by the independent check).
fn world_problem(
    shapes: std::ops::Range<usize>,
    radius: std::ops::Range<f64>,
) -> impl Strategy<Value = (Scene, f64, [f64; 2], [f64; 2])> {
    let point = || (0.5..SIZE - 0.5, 0.5..SIZE - 0.5).prop_map(|(x, y)| [x, y]);
    (prop::collection::vec(shape(), shapes), radius, point(), point())
        .prop_map(|(shapes, radius, s, g)| (Scene::new([0.0, 0.0, SIZE, SIZE], shapes), radius, s, g))
        .prop_filter("start and goal must be free", |(scene, radius, s, g)| {
            // A margin above rounding so World2 agrees.
            scene.distance(*s) > radius + 1e-6 && scene.distance(*g) > radius + 1e-6
        })
}

/// Sparse worlds: most runs of a potential field reach the goal.
fn problem() -> impl Strategy<Value = (Scene, f64, [f64; 2], [f64; 2])> {
    world_problem(0..8, 0.0..0.8)
}

/// What every run must satisfy whatever its outcome.
fn check_outcome(run: &ReactiveRun, goal: [f64; 2], tolerance: f64, max_steps: usize) {
    assert!(run.steps <= max_steps);
    match run.outcome {
        Outcome::Reached => assert!(dist(*run.trajectory.last().unwrap(), goal) <= tolerance),
        Outcome::Stuck { at, step } => {
            assert_eq!(step, run.steps);
            assert_eq!(at, *run.trajectory.last().unwrap());
        }
        Outcome::StepLimit => assert_eq!(run.steps, max_steps),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(48)))]

    #[test]
    fn potential_field_ends_within_the_step_limit_and_never_touches(
        (scene, radius, start, goal) in problem(),
        max_steps in 1usize..1500,
        repulsion_radius in 0.5..6.0f64,
    ) {
        let config = PotentialFieldConfig { max_steps, repulsion_radius, ..PotentialFieldConfig::default() };
        let run = potential_field(&scene.world(), start, goal, radius, &config).unwrap();
        check_world_run(&scene, &run, start, radius);
        check_outcome(&run, goal, config.goal_tolerance, max_steps);
        prop_assert!(run.min_clearance > 0.0, "min clearance {}", run.min_clearance);
        prop_assert!(sampled_clearance(&scene, &run.trajectory, radius) > 0.0);
    }

    #[test]
    fn escape_ends_within_the_step_limit_and_never_touches(
        (scene, radius, start, goal) in problem(),
        max_steps in 1usize..1500,
        seed in any::<u64>(),
    ) {
        let config = EscapeConfig {
            field: PotentialFieldConfig { max_steps, ..PotentialFieldConfig::default() },
            ..EscapeConfig::default()
        };
        let run = potential_field_escape(&scene.world(), start, goal, radius, &config, seed).unwrap();
        check_world_run(&scene, &run, start, radius);
        check_outcome(&run, goal, config.field.goal_tolerance, max_steps);
        prop_assert!(run.min_clearance > 0.0, "min clearance {}", run.min_clearance);
    }

    #[test]
    fn navigation_function_paths_are_collision_free_and_end_at_the_goal(
        (scene, radius, start, goal) in problem(),
        resolution in 0.3..1.0f64,
    ) {
        let config = NavigationConfig { resolution, ..NavigationConfig::default() };
        let run = navigation_function(&scene.world(), start, goal, radius, &config).unwrap();
        check_world_run(&scene, &run, start, radius);
        match run.outcome {
            Outcome::Reached => {
                prop_assert_eq!(*run.trajectory.last().unwrap(), goal);
                prop_assert!(run.min_clearance > 0.0);
                prop_assert!(run.path_length + 1e-9 >= dist(start, goal));
            }
            Outcome::Stuck { at, step } => {
                prop_assert_eq!((at, step, run.steps), (start, 0, 0));
                // Without obstacles there is always a way.
                prop_assert!(!scene.shapes.is_empty());
            }
            Outcome::StepLimit => prop_assert!(false, "the navigation function has no step limit"),
        }
    }

    #[test]
    fn moving_runs_end_within_the_step_limit_and_report_the_true_clearance(
        (scene, radius, start, goal) in problem(),
        discs in prop::collection::vec(((0.0..SIZE, 0.0..SIZE), 0.2..1.5f64, (-3.0..3.0f64, -3.0..3.0f64)), 0..4),
        max_steps in 1usize..800,
    ) {
        let moving: Vec<MovingCircle> = discs
            .into_iter()
            .map(|((x, y), radius, (vx, vy))| MovingCircle { center: [x, y], radius, velocity: [vx, vy] })
            .collect();
        let start_free = moving.iter().all(|m| dist(start, m.center) > m.radius + radius + 1e-6);
        prop_assume!(start_free);
        let config = MovingConfig {
            field: PotentialFieldConfig { max_steps, ..PotentialFieldConfig::default() },
            ..MovingConfig::default()
        };
        let run = potential_field_moving(&scene.world(), &moving, start, goal, radius, &config).unwrap();
        check_trajectory(&scene, &run, start);
        check_outcome(&run, goal, config.field.goal_tolerance, max_steps);
        // Static obstacles are never touched.
        prop_assert!(sampled_clearance(&scene, &run.trajectory, radius) > 0.0);
        let sampled = sampled_clearance(&scene, &run.trajectory, radius)
            .min(sampled_moving_clearance(&moving, &run.trajectory, radius, config.time_step));
        let slack = (config.field.step_size + 3.0 * 2f64.sqrt() * config.time_step) / (2.0 * common::SAMPLES as f64);
        prop_assert!(run.min_clearance <= sampled + 1e-9, "reported {} sampled {}", run.min_clearance, sampled);
        prop_assert!(sampled - slack - 1e-9 <= run.min_clearance, "reported {} sampled {}", run.min_clearance, sampled);
    }
}

/// A random grid with a robot radius in cells and start and goal cells.
fn grid_problem() -> impl Strategy<Value = (Grid2, f64, Cell2, Cell2)> {
    (2u32..=20, 2u32..=20, 0.0..0.4f64, prop_oneof![Just(0.0), Just(1.0), Just(1.5)]).prop_flat_map(
        |(w, h, density, radius)| {
            (
                prop::collection::vec(prop::bool::weighted(density), (w * h) as usize),
                (0..w, 0..h),
                (0..w, 0..h),
                Just((w, h, radius)),
            )
                .prop_map(|(blocked, s, g, (w, h, radius))| {
                    let mut grid = Grid2::new(w, h).unwrap();
                    let (start, goal) = (Cell2::new(s.0, s.1), Cell2::new(g.0, g.1));
                    for (i, b) in blocked.into_iter().enumerate() {
                        // Keep start and goal usable: nothing blocked within the radius of them.
                        let c = grid.cell(i);
                        let near = |e: Cell2| {
                            (f64::from(c.x) - f64::from(e.x)).hypot(f64::from(c.y) - f64::from(e.y)) <= radius
                        };
                        grid.set_blocked_index(i, b && !near(start) && !near(goal));
                    }
                    (grid, radius, start, goal)
                })
        },
    )
}

/// Brute force: distance from a cell centre to the nearest blocked cell centre.
fn brute_distance(grid: &Grid2, c: Cell2) -> f64 {
    (0..grid.n_cells())
        .filter(|&i| grid.is_blocked_index(i))
        .map(|i| {
            let b = grid.cell(i);
            (f64::from(b.x) - f64::from(c.x)).hypot(f64::from(b.y) - f64::from(c.y))
        })
        .fold(f64::INFINITY, f64::min)
}

/// Brute-force inflation: blocked when within `radius` of a blocked cell centre.
fn brute_inflate(grid: &Grid2, radius: f64) -> Grid2 {
    let mut out = grid.clone();
    for i in 0..grid.n_cells() {
        if brute_distance(grid, grid.cell(i)) <= radius {
            out.set_blocked_index(i, true);
        }
    }
    out
}

/// The field's potential, written out again from the formulas.
fn brute_potential(grid: &Grid2, c: Cell2, goal: Cell2, radius: f64, config: &PotentialFieldConfig) -> f64 {
    let rho = (f64::from(c.x) - f64::from(goal.x)).hypot(f64::from(c.y) - f64::from(goal.y));
    let (k, ds) = (config.attraction_gain, config.conic_distance);
    let attraction = if rho <= ds { 0.5 * k * rho * rho } else { ds * k * rho - 0.5 * k * ds * ds };
    let d = brute_distance(grid, c) - radius;
    let (eta, d0) = (config.repulsion_gain, config.repulsion_radius);
    let repulsion = if d < d0 { 0.5 * eta * (1.0 / d - 1.0 / d0).powi(2) } else { 0.0 };
    attraction + repulsion
}

fn cell_of(p: [f64; 2]) -> Cell2 {
    Cell2::new(p[0] as u32, p[1] as u32)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(48)))]

    #[test]
    fn grid_navigation_function_is_complete_and_optimal((grid, radius, start, goal) in grid_problem()) {
        let free = brute_inflate(&grid, radius);
        prop_assert!(!free.is_blocked(start) && !free.is_blocked(goal));
        let run = navigation_function_grid(&grid, start, goal, radius, &NavigationConfig::default()).unwrap();
        let oracle = pathfinding::prelude::dijkstra(
            &start,
            |&c| {
                let mut out = Vec::new();
                for &(dx, dy, _) in Movement2::EIGHT.steps() {
                    if free.can_step(c, dx, dy, Movement2::EIGHT) {
                        let n = Cell2::new((c.x as i32 + dx) as u32, (c.y as i32 + dy) as u32);
                        out.push((n, if dx != 0 && dy != 0 { 1_414_213_562_373u64 } else { 1_000_000_000_000 }));
                    }
                }
                out
            },
            |&c| c == goal,
        );
        match oracle {
            Some((_, cost)) => {
                prop_assert_eq!(run.outcome, Outcome::Reached);
                prop_assert_eq!(cell_of(*run.trajectory.last().unwrap()), goal);
                prop_assert!((run.path_length - cost as f64 * 1e-12).abs() < 1e-6, "{} vs {}", run.path_length, cost);
                for w in run.trajectory.windows(2) {
                    let (a, b) = (cell_of(w[0]), cell_of(w[1]));
                    let (dx, dy) = (b.x as i32 - a.x as i32, b.y as i32 - a.y as i32);
                    prop_assert!(free.can_step(a, dx, dy, Movement2::EIGHT));
                }
                prop_assert!(run.min_clearance > 0.0);
            }
            None => prop_assert_eq!(run.outcome, Outcome::Stuck { at: [f64::from(start.x), f64::from(start.y)], step: 0 }),
        }
    }

    #[test]
    fn grid_potential_field_descends_strictly_and_stops_in_time(
        (grid, radius, start, goal) in grid_problem(),
        max_steps in 1usize..100,
        repulsion_radius in 0.5..5.0f64,
    ) {
        let free = brute_inflate(&grid, radius);
        prop_assert!(!free.is_blocked(start) && !free.is_blocked(goal));
        let config = PotentialFieldConfig { max_steps, repulsion_radius, ..PotentialFieldConfig::default() };
        let run = potential_field_grid(&grid, start, goal, radius, &config).unwrap();
        prop_assert_eq!(run.trajectory.len(), run.steps + 1);
        check_outcome(&run, [f64::from(goal.x), f64::from(goal.y)], config.goal_tolerance, max_steps);
        let mut min_clearance = f64::INFINITY;
        for w in run.trajectory.windows(2) {
            let (a, b) = (cell_of(w[0]), cell_of(w[1]));
            let (dx, dy) = (b.x as i32 - a.x as i32, b.y as i32 - a.y as i32);
            prop_assert!(free.can_step(a, dx, dy, Movement2::EIGHT), "illegal move {a} -> {b}");
            let (ua, ub) = (brute_potential(&grid, a, goal, radius, &config), brute_potential(&grid, b, goal, radius, &config));
            prop_assert!(ub < ua + 1e-9 * ua.abs(), "potential rose {ua} -> {ub}");
        }
        for p in &run.trajectory {
            min_clearance = min_clearance.min(brute_distance(&grid, cell_of(*p)) - radius);
        }
        prop_assert!(run.min_clearance == min_clearance || (run.min_clearance - min_clearance).abs() < 1e-12);
        prop_assert!(run.min_clearance > 0.0);
        // Stuck means a true local minimum: no legal neighbour is lower.
        if let Outcome::Stuck { at, .. } = run.outcome {
            let c = cell_of(at);
            let here = brute_potential(&grid, c, goal, radius, &config);
            for &(dx, dy, _) in Movement2::EIGHT.steps() {
                if free.can_step(c, dx, dy, Movement2::EIGHT) {
                    let n = Cell2::new((c.x as i32 + dx) as u32, (c.y as i32 + dy) as u32);
                    prop_assert!(here <= brute_potential(&grid, n, goal, radius, &config) + 1e-9 * here.abs());
                }
            }
        }
    }
}

/// Exact distance from `p` to the segment `a`–`b`.
fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (ab, ap) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if 0.0 < len2 { ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0) } else { 0.0 };
    dist(p, [a[0] + t * ab[0], a[1] + t * ab[1]])
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Exact distance between two segments (0 when they cross).
fn segment_segment(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    let (d1, d2, d3, d4) = (cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d));
    if ((d1 < 0.0 && 0.0 < d2) || (d2 < 0.0 && 0.0 < d1)) && ((d3 < 0.0 && 0.0 < d4) || (d4 < 0.0 && 0.0 < d3)) {
        return 0.0;
    }
    point_segment(a, c, d).min(point_segment(b, c, d)).min(point_segment(c, a, b)).min(point_segment(d, a, b))
}

/// The tests' own exact check of a straight move for a disc robot.
fn move_ok(scene: &Scene, a: [f64; 2], b: [f64; 2], radius: f64) -> bool {
    scene.in_bounds(a)
        && scene.in_bounds(b)
        && scene.shapes.iter().all(|s| {
            let d = match *s {
                Shape::Circle(c, r) => (point_segment(c, a, b) - r).max(0.0),
                Shape::Rect(lo, hi) => {
                    let corners = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
                    let inside = |p: [f64; 2]| lo[0] <= p[0] && p[0] <= hi[0] && lo[1] <= p[1] && p[1] <= hi[1];
                    if inside(a) || inside(b) {
                        0.0
                    } else {
                        (0..4)
                            .map(|k| segment_segment(a, b, corners[k], corners[(k + 1) % 4]))
                            .fold(f64::INFINITY, f64::min)
                    }
                }
            };
            radius < d
        })
}

/// Independent reachability on the documented lattice: points `(xmin + (i + ½) res, …)` where the
/// robot fits, 8-neighbours joined by a valid straight move (a diagonal also needs one of its two
/// orthogonal points usable), start and goal joined to the usable points within two cells.
fn lattice_reachable(scene: &Scene, start: [f64; 2], goal: [f64; 2], radius: f64, res: f64) -> bool {
    let b = scene.bounds;
    let (nx, ny) = (((b[2] - b[0]) / res).ceil() as i64, ((b[3] - b[1]) / res).ceil() as i64);
    let center = |x: i64, y: i64| [b[0] + (x as f64 + 0.5) * res, b[1] + (y as f64 + 0.5) * res];
    let usable = |x: i64, y: i64| {
        0 <= x && x < nx && 0 <= y && y < ny && scene.in_bounds(center(x, y)) && scene.distance(center(x, y)) > radius
    };
    let near = |p: [f64; 2]| {
        let (cx, cy) = (((p[0] - b[0]) / res).floor() as i64, ((p[1] - b[1]) / res).floor() as i64);
        let mut out = Vec::new();
        for y in cy - 2..=cy + 2 {
            for x in cx - 2..=cx + 2 {
                if usable(x, y) && move_ok(scene, center(x, y), p, radius) {
                    out.push((x, y));
                }
            }
        }
        out
    };
    if dist(start, goal) <= 2.0 * 2f64.sqrt() * res && move_ok(scene, start, goal, radius) {
        return true;
    }
    let targets: std::collections::HashSet<(i64, i64)> = near(goal).into_iter().collect();
    let mut seen: std::collections::HashSet<(i64, i64)> = near(start).into_iter().collect();
    let mut queue: Vec<(i64, i64)> = seen.iter().copied().collect();
    while let Some((x, y)) = queue.pop() {
        if targets.contains(&(x, y)) {
            return true;
        }
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let (nx_, ny_) = (x + dx, y + dy);
            let corner_ok = dx == 0 || dy == 0 || usable(x + dx, y) || usable(x, y + dy);
            if usable(nx_, ny_)
                && corner_ok
                && !seen.contains(&(nx_, ny_))
                && move_ok(scene, center(x, y), center(nx_, ny_), radius)
            {
                seen.insert((nx_, ny_));
                queue.push((nx_, ny_));
            }
        }
    }
    false
}

/// Walls and discs dense enough that the lattice is often cut (about one case in nine).
fn cluttered_problem() -> impl Strategy<Value = (Scene, f64, [f64; 2], [f64; 2])> {
    world_problem(8..24, 0.3..1.5)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(48)))]

    #[test]
    fn navigation_function_reaches_exactly_when_the_lattice_connects(
        (scene, radius, start, goal) in cluttered_problem(),
        resolution in 0.4..1.2f64,
    ) {
        let config = NavigationConfig { resolution, ..NavigationConfig::default() };
        let run = navigation_function(&scene.world(), start, goal, radius, &config).unwrap();
        let reachable = lattice_reachable(&scene, start, goal, radius, resolution);
        prop_assert_eq!(run.outcome.is_reached(), reachable, "outcome {:?}", run.outcome);
        check_world_run(&scene, &run, start, radius);
    }
}
