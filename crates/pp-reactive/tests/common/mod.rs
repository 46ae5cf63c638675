//! Test-only scenes and an independent clearance checker: its own point–box, point–disc and
//! sampled segment distances, not World2's.
#![allow(dead_code)]

use pp_geometry::World2;
use pp_reactive::{MovingCircle, ReactiveRun};

/// An obstacle in the tests' own representation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Axis-aligned box `[min, max]`.
    Rect([f64; 2], [f64; 2]),
    /// Disc: centre, radius.
    Circle([f64; 2], f64),
}

impl Shape {
    /// Distance from `p` to the solid shape (0 inside).
    pub fn distance(&self, p: [f64; 2]) -> f64 {
        match *self {
            Shape::Rect(lo, hi) => {
                let dx = (lo[0] - p[0]).max(0.0).max(p[0] - hi[0]);
                let dy = (lo[1] - p[1]).max(0.0).max(p[1] - hi[1]);
                (dx * dx + dy * dy).sqrt()
            }
            Shape::Circle(c, r) => (((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt() - r).max(0.0),
        }
    }
}

/// A scene: bounds and shapes, buildable as a World2.
#[derive(Debug, Clone)]
pub struct Scene {
    pub bounds: [f64; 4],
    pub shapes: Vec<Shape>,
}

impl Scene {
    pub fn new(bounds: [f64; 4], shapes: Vec<Shape>) -> Self {
        Scene { bounds, shapes }
    }

    pub fn world(&self) -> World2 {
        let mut b = World2::builder(self.bounds);
        for s in &self.shapes {
            b = match *s {
                Shape::Rect(lo, hi) => b.rect(lo, hi),
                Shape::Circle(c, r) => b.circle(c, r),
            };
        }
        b.build().expect("valid test scene")
    }

    /// Distance from `p` to the nearest shape (∞ without shapes).
    pub fn distance(&self, p: [f64; 2]) -> f64 {
        self.shapes.iter().map(|s| s.distance(p)).fold(f64::INFINITY, f64::min)
    }

    pub fn in_bounds(&self, p: [f64; 2]) -> bool {
        let b = self.bounds;
        b[0] <= p[0] && p[0] <= b[2] && b[1] <= p[1] && p[1] <= b[3]
    }
}

/// A U in `[0, 30]²` whose closed side faces the goal `(25, 15)`; a robot starting inside it at
/// `(10, 15)` is trapped by a potential field.
pub fn u_trap() -> Scene {
    Scene::new(
        [0.0, 0.0, 30.0, 30.0],
        vec![
            Shape::Rect([14.0, 10.0], [15.0, 20.0]),
            Shape::Rect([6.0, 19.0], [15.0, 20.0]),
            Shape::Rect([6.0, 10.0], [15.0, 11.0]),
        ],
    )
}

/// Sub-samples per move in [`sampled_clearance`].
pub const SAMPLES: usize = 64;

/// Minimum over the trajectory (each move sampled at `SAMPLES + 1` points) of the distance to
/// the scene's shapes minus `radius`. An upper bound of the exact minimum, within
/// `move length / (2 · SAMPLES)` of it (the distance is 1-Lipschitz).
pub fn sampled_clearance(scene: &Scene, trajectory: &[[f64; 2]], radius: f64) -> f64 {
    let mut min = scene.distance(trajectory[0]) - radius;
    for w in trajectory.windows(2) {
        for k in 1..=SAMPLES {
            let t = k as f64 / SAMPLES as f64;
            let p = [w[0][0] + t * (w[1][0] - w[0][0]), w[0][1] + t * (w[1][1] - w[0][1])];
            min = min.min(scene.distance(p) - radius);
        }
    }
    min
}

/// The longest move of a trajectory.
pub fn longest_move(trajectory: &[[f64; 2]]) -> f64 {
    trajectory.windows(2).map(|w| dist(w[0], w[1])).fold(0.0, f64::max)
}

pub fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// [`check_trajectory`], and the reported minimum clearance matches an independent sampled one
/// (for runs among static obstacles only).
pub fn check_world_run(scene: &Scene, run: &ReactiveRun, start: [f64; 2], radius: f64) {
    check_trajectory(scene, run, start);
    let sampled = sampled_clearance(scene, &run.trajectory, radius);
    if sampled.is_infinite() {
        assert_eq!(run.min_clearance, f64::INFINITY);
        return;
    }
    let slack = longest_move(&run.trajectory) / (2.0 * SAMPLES as f64) + 1e-9;
    assert!(run.min_clearance <= sampled + 1e-9, "reported {} above sampled {sampled}", run.min_clearance);
    assert!(sampled - slack <= run.min_clearance, "reported {} far below sampled {sampled}", run.min_clearance);
}

/// Checks what every World2 run must satisfy: `steps + 1` points, starting at `start`, every
/// point in bounds, the path length adding up.
pub fn check_trajectory(scene: &Scene, run: &ReactiveRun, start: [f64; 2]) {
    assert_eq!(run.trajectory.len(), run.steps + 1);
    assert_eq!(run.trajectory[0], start);
    assert!(run.trajectory.iter().all(|p| scene.in_bounds(*p)), "left the bounds");
    let length: f64 = run.trajectory.windows(2).map(|w| dist(w[0], w[1])).sum();
    assert!((length - run.path_length).abs() <= 1e-9 * (1.0 + length), "path length {length} vs {}", run.path_length);
}

/// Sampled minimum clearance to moving discs: each move of `time_step` seconds is sampled in
/// time, robot and disc both interpolated linearly.
pub fn sampled_moving_clearance(moving: &[MovingCircle], trajectory: &[[f64; 2]], radius: f64, time_step: f64) -> f64 {
    let at_start = moving.iter().map(|m| dist(trajectory[0], m.center) - m.radius - radius);
    let mut min = at_start.fold(f64::INFINITY, f64::min);
    for (step, w) in trajectory.windows(2).enumerate() {
        for k in 0..=SAMPLES {
            let s = k as f64 / SAMPLES as f64;
            let t = (step as f64 + s) * time_step;
            let p = [w[0][0] + s * (w[1][0] - w[0][0]), w[0][1] + s * (w[1][1] - w[0][1])];
            for m in moving {
                let c = [m.center[0] + m.velocity[0] * t, m.center[1] + m.velocity[1] * t];
                min = min.min(dist(p, c) - m.radius - radius);
            }
        }
    }
    min
}

/// Number of proptest cases: `PROPTEST_CASES` if set, else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}
