//! Moving obstacles that cross the robot's way, path following and the replanning loop, checked
//! with the independent (sampled) clearance of `common`.

mod common;

use common::{
    SAMPLES, Scene, Shape, check_trajectory, check_world_run, dist, sampled_clearance, sampled_moving_clearance, u_trap,
};
use pp_reactive::{
    FollowConfig, MovingCircle, MovingConfig, NavigationConfig, Outcome, ReactiveRun, follow_path,
    follow_with_replanning, navigation_function, potential_field_moving,
};

const RADIUS: f64 = 0.5;
const BOUNDS: [f64; 4] = [0.0, 0.0, 30.0, 30.0];
const START: [f64; 2] = [2.0, 15.0];
const GOAL: [f64; 2] = [28.0, 15.0];

/// Discs timed to cross the straight line from START to GOAL when a robot at top speed would
/// be there, plus one coming head-on slightly off the line.
fn crossing() -> Vec<MovingCircle> {
    vec![
        MovingCircle { center: [10.0, 18.2], radius: 1.0, velocity: [0.0, -2.0] },
        MovingCircle { center: [20.0, 7.8], radius: 1.0, velocity: [0.0, 2.0] },
        MovingCircle { center: [29.0, 15.3], radius: 0.8, velocity: [-3.0, 0.0] },
    ]
}

fn static_scene() -> Scene {
    Scene::new(BOUNDS, vec![Shape::Circle([15.0, 25.0], 2.0), Shape::Rect([14.0, 2.0], [16.0, 5.0])])
}

/// The reported clearance must match the sampled one (static and moving) within the sampling
/// error: at most half a sub-step of the relative motion.
fn check_moving_clearance(scene: &Scene, moving: &[MovingCircle], run: &ReactiveRun, time_step: f64) {
    let sampled = sampled_clearance(scene, &run.trajectory, RADIUS).min(sampled_moving_clearance(
        moving,
        &run.trajectory,
        RADIUS,
        time_step,
    ));
    let top_speed = moving.iter().map(|m| m.velocity[0].hypot(m.velocity[1])).fold(0.0, f64::max);
    let longest = run.trajectory.windows(2).map(|w| dist(w[0], w[1])).fold(0.0, f64::max);
    let slack = (longest + top_speed * time_step) / (2.0 * SAMPLES as f64) + 1e-9;
    assert!(run.min_clearance <= sampled + 1e-9, "reported {} above sampled {sampled}", run.min_clearance);
    assert!(sampled - slack <= run.min_clearance, "reported {} far below sampled {sampled}", run.min_clearance);
}

#[test]
fn the_discs_do_cross_the_straight_way() {
    // A robot driving straight at top speed would hit one of them: the test below is not vacuous.
    let config = MovingConfig::default();
    let n = (dist(START, GOAL) / config.field.step_size).ceil() as usize;
    let straight: Vec<[f64; 2]> =
        (0..=n).map(|k| [START[0] + (k as f64 * config.field.step_size).min(26.0), START[1]]).collect();
    assert!(sampled_moving_clearance(&crossing(), &straight, RADIUS, config.time_step) < 0.0);
}

#[test]
fn crossing_discs_are_avoided_and_the_goal_reached() {
    let scene = static_scene();
    let moving = crossing();
    let config = MovingConfig::default();
    let run = potential_field_moving(&scene.world(), &moving, START, GOAL, RADIUS, &config).unwrap();
    assert_eq!(run.outcome, Outcome::Reached, "after {} steps", run.steps);
    assert!(dist(*run.trajectory.last().unwrap(), GOAL) <= config.field.goal_tolerance);
    assert!(run.min_clearance > 0.0, "touched an obstacle: {}", run.min_clearance);
    check_trajectory(&scene, &run, START);
    check_moving_clearance(&scene, &moving, &run, config.time_step);
}

#[test]
fn a_static_disc_in_the_moving_api_behaves_like_a_static_obstacle() {
    // A disc with zero velocity is avoided like a static one and never touched.
    let scene = Scene::new(BOUNDS, vec![]);
    let parked = [MovingCircle { center: [15.0, 15.4], radius: 2.0, velocity: [0.0, 0.0] }];
    let run = potential_field_moving(&scene.world(), &parked, START, GOAL, RADIUS, &MovingConfig::default()).unwrap();
    assert!(run.outcome.is_reached());
    assert!(run.min_clearance > 0.0);
    check_moving_clearance(&scene, &parked, &run, MovingConfig::default().time_step);
}

#[test]
fn the_local_planner_follows_a_global_path_past_moving_discs() {
    // A wall with a gap at the top; the global path goes through the gap; a disc crosses it.
    let scene = Scene::new(BOUNDS, vec![Shape::Rect([14.0, 0.0], [16.0, 22.0])]);
    let path = [START, [10.0, 25.0], [20.0, 25.0], GOAL];
    let moving = [MovingCircle { center: [15.0, 29.5], radius: 1.0, velocity: [0.0, -1.5] }];
    let config = FollowConfig::default();
    let run = follow_path(&scene.world(), &moving, &path, RADIUS, &config).unwrap();
    check_trajectory(&scene, &run, START);
    assert_eq!(run.outcome, Outcome::Reached, "after {} steps", run.steps);
    assert!(run.min_clearance > 0.0);
    check_moving_clearance(&scene, &moving, &run, config.moving.time_step);
    // It really went through the gap.
    assert!(run.trajectory.iter().any(|p| 14.0 <= p[0] && p[0] <= 16.0 && 22.0 < p[1]));
}

#[test]
fn stuck_local_planner_triggers_a_global_replan_that_succeeds() {
    let scene = u_trap();
    let world = scene.world();
    let start = [10.0, 15.0];
    let mut calls = Vec::new();
    let result = follow_with_replanning(&world, &[], start, GOAL, RADIUS, &FollowConfig::default(), |from| {
        calls.push(from);
        if calls.len() == 1 {
            Some(vec![from, GOAL]) // a naive first plan straight into the trap
        } else {
            let nav = navigation_function(&world, from, GOAL, RADIUS, &NavigationConfig::default()).ok()?;
            nav.outcome.is_reached().then_some(nav.trajectory)
        }
    })
    .unwrap();
    check_world_run(&scene, &result.run, start, RADIUS);
    assert_eq!(result.run.outcome, Outcome::Reached);
    assert_eq!((result.plans, calls.len(), result.plan_failed), (2, 2, false));
    // The second plan started where the local planner was stuck, inside the U.
    assert_eq!(calls[0], start);
    assert!(6.0 < calls[1][0] && calls[1][0] < 14.0 && 11.0 < calls[1][1] && calls[1][1] < 19.0);
    assert!(result.run.min_clearance > 0.0);
}

#[test]
fn replanning_stops_after_max_replans_or_when_no_plan_exists() {
    let scene = u_trap();
    let world = scene.world();
    let start = [10.0, 15.0];
    let config = FollowConfig { max_replans: 3, ..FollowConfig::default() };
    let result =
        follow_with_replanning(&world, &[], start, GOAL, RADIUS, &config, |from| Some(vec![from, GOAL])).unwrap();
    assert!(matches!(result.run.outcome, Outcome::Stuck { .. }));
    assert_eq!((result.plans, result.plan_failed), (4, false));
    check_world_run(&scene, &result.run, start, RADIUS);

    let none = follow_with_replanning(&world, &[], start, GOAL, RADIUS, &config, |_| None).unwrap();
    assert_eq!(none.run.outcome, Outcome::Stuck { at: start, step: 0 });
    assert_eq!((none.plans, none.plan_failed, none.run.steps), (1, true, 0));
}
