//! Bad input gives typed errors naming the value; no planner panics on it.

use pp_geometry::World2;
use pp_grid::{Cell2, Grid2, GridError};
use pp_reactive::{
    EscapeConfig, FollowConfig, MovingCircle, MovingConfig, NavigationConfig, PotentialFieldConfig, ReactiveError,
    follow_path, follow_with_replanning, force_field, navigation_function, navigation_function_grid, potential_field,
    potential_field_escape, potential_field_grid, potential_field_moving,
};

fn world() -> World2 {
    World2::builder([0.0, 0.0, 10.0, 10.0]).rect([4.0, 4.0], [6.0, 6.0]).build().unwrap()
}

fn invalid(result: Result<impl std::fmt::Debug, ReactiveError>) -> &'static str {
    match result {
        Err(ReactiveError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn zero_negative_or_nan_parameters_are_named() {
    let w = world();
    let base = PotentialFieldConfig::default();
    let cases: [(PotentialFieldConfig, &str); 10] = [
        (PotentialFieldConfig { attraction_gain: 0.0, ..base }, "attraction_gain"),
        (PotentialFieldConfig { attraction_gain: -5.0, ..base }, "attraction_gain"),
        (PotentialFieldConfig { repulsion_gain: 0.0, ..base }, "repulsion_gain"),
        (PotentialFieldConfig { repulsion_gain: f64::NAN, ..base }, "repulsion_gain"),
        (PotentialFieldConfig { repulsion_radius: -1.0, ..base }, "repulsion_radius"),
        (PotentialFieldConfig { repulsion_radius: 0.0, ..base }, "repulsion_radius"),
        (PotentialFieldConfig { step_size: 0.0, ..base }, "step_size"),
        (PotentialFieldConfig { step_size: -0.5, ..base }, "step_size"),
        (PotentialFieldConfig { conic_distance: f64::INFINITY, ..base }, "conic_distance"),
        (PotentialFieldConfig { max_steps: 0, ..base }, "max_steps"),
    ];
    for (config, name) in cases {
        assert_eq!(invalid(potential_field(&w, [1.0, 1.0], [9.0, 9.0], 0.5, &config)), name);
        let grid = Grid2::new(5, 5).unwrap();
        assert_eq!(invalid(potential_field_grid(&grid, Cell2::new(0, 0), Cell2::new(4, 4), 0.0, &config)), name);
        let escape = EscapeConfig { field: config, ..EscapeConfig::default() };
        assert_eq!(invalid(potential_field_escape(&w, [1.0, 1.0], [9.0, 9.0], 0.5, &escape, 0)), name);
    }
    let bad_tolerance = PotentialFieldConfig { goal_tolerance: 0.0, ..base };
    assert_eq!(invalid(potential_field(&w, [1.0, 1.0], [9.0, 9.0], 0.5, &bad_tolerance)), "goal_tolerance");
    assert_eq!(invalid(force_field(&w, [9.0, 9.0], 0.5, &bad_tolerance, 4, 4)), "goal_tolerance");
    assert_eq!(invalid(force_field(&w, [9.0, 9.0], 0.5, &base, 0, 4)), "columns");
}

#[test]
fn negative_or_nan_robot_radius_is_an_error() {
    let w = world();
    let c = PotentialFieldConfig::default();
    assert_eq!(invalid(potential_field(&w, [1.0, 1.0], [9.0, 9.0], -0.1, &c)), "radius");
    assert_eq!(invalid(potential_field(&w, [1.0, 1.0], [9.0, 9.0], f64::NAN, &c)), "radius");
    assert_eq!(invalid(navigation_function(&w, [1.0, 1.0], [9.0, 9.0], -1.0, &NavigationConfig::default())), "radius");
    let grid = Grid2::new(5, 5).unwrap();
    let nav = navigation_function_grid(&grid, Cell2::new(0, 0), Cell2::new(4, 4), -1.0, &NavigationConfig::default());
    assert_eq!(invalid(nav), "radius");
}

#[test]
fn other_planner_parameters_are_checked() {
    let w = world();
    let nav = NavigationConfig { resolution: 0.0, ..NavigationConfig::default() };
    assert_eq!(invalid(navigation_function(&w, [1.0, 1.0], [9.0, 9.0], 0.5, &nav)), "resolution");
    let escape = EscapeConfig { walk_step_size: -1.0, ..EscapeConfig::default() };
    assert_eq!(invalid(potential_field_escape(&w, [1.0, 1.0], [9.0, 9.0], 0.5, &escape, 0)), "walk_step_size");
    let escape = EscapeConfig { max_escapes: 0, ..EscapeConfig::default() };
    assert_eq!(invalid(potential_field_escape(&w, [1.0, 1.0], [9.0, 9.0], 0.5, &escape, 0)), "max_escapes");
    let moving = MovingConfig { time_step: 0.0, ..MovingConfig::default() };
    assert_eq!(invalid(potential_field_moving(&w, &[], [1.0, 1.0], [9.0, 9.0], 0.5, &moving)), "time_step");
    let follow = FollowConfig { lookahead: 0.0, ..FollowConfig::default() };
    assert_eq!(invalid(follow_path(&w, &[], &[[1.0, 1.0], [9.0, 9.0]], 0.5, &follow)), "lookahead");
    let disc = MovingCircle { center: [8.0, 2.0], radius: -1.0, velocity: [0.0, 0.0] };
    let r = potential_field_moving(&w, &[disc], [1.0, 1.0], [9.0, 9.0], 0.5, &MovingConfig::default());
    assert_eq!(invalid(r), "moving obstacle radius");
}

#[test]
fn nan_coordinates_are_errors() {
    let w = world();
    let c = PotentialFieldConfig::default();
    let r = potential_field(&w, [f64::NAN, 1.0], [9.0, 9.0], 0.5, &c);
    assert!(matches!(r, Err(ReactiveError::NonFinite { ref what, .. }) if what == "start"), "{r:?}");
    let r = navigation_function(&w, [1.0, 1.0], [9.0, f64::INFINITY], 0.5, &NavigationConfig::default());
    assert!(matches!(r, Err(ReactiveError::NonFinite { ref what, .. }) if what == "goal"), "{r:?}");
    let r = follow_path(&w, &[], &[[1.0, 1.0], [f64::NAN, 2.0], [9.0, 9.0]], 0.5, &FollowConfig::default());
    assert!(matches!(r, Err(ReactiveError::NonFinite { ref what, .. }) if what == "waypoint 1"), "{r:?}");
    let disc = MovingCircle { center: [8.0, 2.0], radius: 1.0, velocity: [f64::NAN, 0.0] };
    let r = potential_field_moving(&w, &[disc], [1.0, 1.0], [9.0, 9.0], 0.5, &MovingConfig::default());
    assert!(matches!(r, Err(ReactiveError::NonFinite { ref what, .. }) if what == "moving obstacle velocity"), "{r:?}");
}

#[test]
fn start_or_goal_in_collision_is_an_error() {
    let w = world();
    let c = PotentialFieldConfig::default();
    // Inside the box.
    let r = potential_field(&w, [5.0, 5.0], [9.0, 9.0], 0.0, &c);
    assert!(matches!(r, Err(ReactiveError::InCollision { what: "start", clearance, .. }) if clearance <= 0.0), "{r:?}");
    // Free as a point, but the robot's disc overlaps the box (clearance 0.5 - 1.0).
    let r = navigation_function(&w, [6.5, 5.0], [9.0, 9.0], 1.0, &NavigationConfig::default());
    assert!(matches!(r, Err(ReactiveError::InCollision { what: "start", clearance: -0.5, .. })), "{r:?}");
    // Touching collides (clearance exactly 0).
    let r = navigation_function(&w, [7.0, 5.0], [9.0, 9.0], 1.0, &NavigationConfig::default());
    assert!(matches!(r, Err(ReactiveError::InCollision { what: "start", clearance: 0.0, .. })), "{r:?}");
    let r = potential_field_escape(&w, [1.0, 1.0], [4.5, 4.5], 0.5, &EscapeConfig::default(), 0);
    assert!(matches!(r, Err(ReactiveError::InCollision { what: "goal", .. })), "{r:?}");
    // Outside the bounds.
    let r = potential_field(&w, [-1.0, 1.0], [9.0, 9.0], 0.0, &c);
    assert!(
        matches!(r, Err(ReactiveError::InCollision { what: "start", clearance, .. }) if clearance.is_nan()),
        "{r:?}"
    );
    // On top of a moving disc at time 0.
    let disc = MovingCircle { center: [1.5, 1.0], radius: 1.0, velocity: [1.0, 0.0] };
    let r = potential_field_moving(&w, &[disc], [1.0, 1.0], [9.0, 9.0], 0.2, &MovingConfig::default());
    assert!(matches!(r, Err(ReactiveError::InCollision { what: "start", .. })), "{r:?}");
}

#[test]
fn grid_cells_blocked_or_outside_are_errors() {
    let grid = Grid2::from_ascii("....\n.#..\n....\n").unwrap();
    let c = PotentialFieldConfig::default();
    let r = potential_field_grid(&grid, Cell2::new(1, 1), Cell2::new(3, 2), 0.0, &c);
    assert!(matches!(r, Err(ReactiveError::InCollision { what: "start", point: [1.0, 1.0], .. })), "{r:?}");
    // Free, but within the radius of the blocked cell.
    let r = navigation_function_grid(&grid, Cell2::new(0, 0), Cell2::new(2, 1), 1.0, &NavigationConfig::default());
    assert!(matches!(r, Err(ReactiveError::InCollision { what: "goal", clearance: 0.0, .. })), "{r:?}");
    let r = potential_field_grid(&grid, Cell2::new(0, 0), Cell2::new(4, 2), 0.0, &c);
    assert!(matches!(r, Err(ReactiveError::Grid(GridError::OutOfBounds { what: "goal", .. }))), "{r:?}");
}

#[test]
fn empty_global_paths_are_errors() {
    let w = world();
    assert_eq!(follow_path(&w, &[], &[], 0.5, &FollowConfig::default()), Err(ReactiveError::EmptyPath));
    let r = follow_with_replanning(&w, &[], [1.0, 1.0], [9.0, 9.0], 0.5, &FollowConfig::default(), |_| Some(vec![]));
    assert_eq!(r, Err(ReactiveError::EmptyPath));
}

#[test]
fn too_fine_a_resolution_is_refused_before_allocating() {
    let w = world();
    let nav = NavigationConfig { resolution: 1e-6, ..NavigationConfig::default() };
    let r = navigation_function(&w, [1.0, 1.0], [9.0, 9.0], 0.5, &nav);
    // 10^14 cells against the default `max_cells` limit, before anything is allocated.
    assert!(
        matches!(r, Err(ReactiveError::TooManyCells { cells: 100_000_000_000_000, limit }) if limit == NavigationConfig::default().max_cells),
        "{r:?}"
    );
}

#[test]
fn a_field_past_max_cells_is_refused_before_allocating_on_worlds_and_grids() {
    // Issue 17: a 150-byte scenario declaring a 2850 × 2850 world made a 5700 × 5700 lattice.
    let huge = World2::builder([0.0, 0.0, 2850.0, 2850.0]).build().unwrap();
    let r = navigation_function(&huge, [1.0, 1.0], [2800.0, 2800.0], 0.0, &NavigationConfig::default());
    assert_eq!(r, Err(ReactiveError::TooManyCells { cells: 5700 * 5700, limit: pp_reactive::MAX_FIELD_CELLS }));
    let small = NavigationConfig { max_cells: 399, ..NavigationConfig::default() };
    let w = world();
    assert!(matches!(
        navigation_function(&w, [1.0, 1.0], [9.0, 9.0], 0.5, &small),
        Err(ReactiveError::TooManyCells { cells: 400, limit: 399 })
    ));
    let grid = pp_grid::Grid2::new(20, 20).unwrap();
    let (s, g) = (pp_grid::Cell2::new(0, 0), pp_grid::Cell2::new(19, 19));
    assert!(matches!(
        pp_reactive::navigation_function_grid(&grid, s, g, 0.0, &small),
        Err(ReactiveError::TooManyCells { cells: 400, limit: 399 })
    ));
    let enough = NavigationConfig { max_cells: 400, ..NavigationConfig::default() };
    assert!(pp_reactive::navigation_function_grid(&grid, s, g, 0.0, &enough).unwrap().outcome.is_reached());
    assert!(navigation_function(&w, [1.0, 1.0], [9.0, 9.0], 0.5, &enough).unwrap().outcome.is_reached());
}
