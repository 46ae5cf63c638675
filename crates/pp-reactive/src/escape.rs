//! Potential field with random-walk escapes from local minima, after the Randomized Path
//! Planner of Barraquand & Latombe ("Robot motion planning: a distributed representation
//! approach", IJRR 10(6), 1991).
//!
//! The robot descends the field as [`potential_field()`](crate::potential_field()) does. When
//! it is stuck, it takes a random walk of [`EscapeConfig::walk_steps`] collision-free moves
//! (random directions from a `ChaCha8Rng` seeded by the call's `seed`, the walk cut short when
//! 16 directions in a row collide; on a grid, random legal neighbours) and descends again, at
//! most [`EscapeConfig::max_escapes`] times. Walk moves count towards `max_steps`. The same
//! inputs and seed give the same run on every machine.
//!
//! Random walks help against shallow minima (a short wall across the way); in a deep trap (a U whose mouth faces away from the
//! goal) the descent usually falls back in: the navigation function
//! ([`navigation_function()`](crate::navigation_function())) is the reliable fallback.
//!
//! # Complexity
//! As the potential field, plus up to 16 [`World2::segment_valid`] calls per walk move.

use std::f64::consts::TAU;

use glam::DVec2;
use pp_geometry::World2;
use pp_grid::{Cell2, Grid2, Movement2};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::potential_field::{GridField, Scene, descend, goal_aim};
use crate::{Outcome, PotentialFieldConfig, ReactiveError, ReactiveRun, Trace, at_least_one, positive};

/// Random directions tried per walk move before the robot stays put for that move.
const WALK_TRIES: usize = 16;

/// Parameters of [`potential_field_escape()`] and [`potential_field_escape_grid()`].
///
/// # Examples
/// ```
/// let c = pp_reactive::EscapeConfig::default();
/// assert_eq!((c.max_escapes, c.walk_steps, c.walk_step_size), (20, 20, 0.5));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EscapeConfig {
    /// The field. Default: [`PotentialFieldConfig::default()`].
    pub field: PotentialFieldConfig,
    /// How many random walks may be started (`≥ 1`). Default: 20.
    pub max_escapes: usize,
    /// Moves per random walk (`≥ 1`). Default: 20.
    pub walk_steps: usize,
    /// Length of a walk move in world units (World2 only; a grid move is one cell). Default: 0.5.
    pub walk_step_size: f64,
}

impl Default for EscapeConfig {
    fn default() -> Self {
        EscapeConfig { field: PotentialFieldConfig::default(), max_escapes: 20, walk_steps: 20, walk_step_size: 0.5 }
    }
}

impl EscapeConfig {
    fn validate(&self) -> Result<(), ReactiveError> {
        self.field.validate()?;
        at_least_one("max_escapes", self.max_escapes)?;
        at_least_one("walk_steps", self.walk_steps)?;
        positive("walk_step_size", self.walk_step_size)
    }
}

/// The potential field on a [`World2`] with random-walk escapes (see the [module docs](self)).
/// The outcome is `stuck` (at the last minimum) only after `max_escapes` walks failed.
///
/// # Errors
/// As [`potential_field()`](crate::potential_field()); [`ReactiveError::InvalidParameter`] for
/// zero `max_escapes` or `walk_steps` or a non-positive `walk_step_size`.
///
/// # Examples
/// ```
/// use pp_geometry::World2;
/// use pp_reactive::{potential_field_escape, EscapeConfig};
/// let world = World2::builder([0.0, 0.0, 20.0, 20.0]).circle([10.0, 10.0], 2.0).build().unwrap();
/// let a = potential_field_escape(&world, [1.0, 10.0], [19.0, 10.0], 0.5, &EscapeConfig::default(), 7).unwrap();
/// let b = potential_field_escape(&world, [1.0, 10.0], [19.0, 10.0], 0.5, &EscapeConfig::default(), 7).unwrap();
/// assert_eq!(a, b); // seeded: reproducible
/// assert!(a.outcome.is_reached());
/// assert!(a.min_clearance > 0.0);
/// ```
pub fn potential_field_escape(
    world: &World2,
    start: [f64; 2],
    goal: [f64; 2],
    radius: f64,
    config: &EscapeConfig,
    seed: u64,
) -> Result<ReactiveRun, ReactiveError> {
    config.validate()?;
    let scene = Scene { world, moving: &[], radius };
    let (mut trace, goal) = scene.begin(start, goal)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let outcome = with_escapes(
        config,
        &mut trace,
        &mut rng,
        |trace, _| descend(&scene, &config.field, trace, 0.0, goal_aim(goal, config.field.goal_tolerance)),
        |trace, rng| walk_move(&scene, trace, config.walk_step_size, rng),
    );
    Ok(trace.finish(outcome))
}

/// Descends; when stuck, takes a random walk of `walk_steps` moves (stopping early when
/// `walk` cannot move) and descends again, at most `max_escapes` times, within the step limit.
fn with_escapes<S>(
    config: &EscapeConfig,
    trace: &mut Trace,
    state: &mut S,
    mut descend: impl FnMut(&mut Trace, &mut S) -> Outcome,
    mut walk: impl FnMut(&mut Trace, &mut S) -> bool,
) -> Outcome {
    let mut escapes = 0;
    loop {
        let outcome = descend(trace, state);
        if !matches!(outcome, Outcome::Stuck { .. }) || config.max_escapes <= escapes {
            return outcome;
        }
        escapes += 1;
        for _ in 0..config.walk_steps {
            if config.field.max_steps <= trace.steps {
                return Outcome::StepLimit;
            }
            if !walk(trace, state) {
                break;
            }
        }
    }
}

/// One random collision-free move of length `length` (clamped into the bounds); `false` when
/// [`WALK_TRIES`] directions all collide.
fn walk_move(scene: &Scene, trace: &mut Trace, length: f64, rng: &mut ChaCha8Rng) -> bool {
    let b = scene.world.bounds();
    let (lo, hi) = (DVec2::new(b[0], b[1]), DVec2::new(b[2], b[3]));
    let p = trace.position();
    for _ in 0..WALK_TRIES {
        let angle: f64 = rng.random_range(0.0..TAU);
        let next = (p + DVec2::from_angle(angle) * length).clamp(lo, hi);
        if scene.world.segment_valid(p.to_array(), next.to_array(), scene.radius) {
            let clearance = scene.move_clearance(p, next, 0.0, 0.0);
            trace.push(next, clearance, 0.0);
            return true;
        }
    }
    false
}

/// The grid potential field ([`potential_field_grid()`](crate::potential_field_grid())) with
/// random-walk escapes: when stuck, `walk_steps` moves to uniformly chosen legal neighbours
/// (8-connected, no corner cutting), then descend again; at most `max_escapes` walks.
///
/// # Errors
/// As [`potential_field_grid()`](crate::potential_field_grid()) and [`potential_field_escape()`].
///
/// # Examples
/// ```
/// use pp_grid::{Cell2, Grid2};
/// use pp_reactive::{potential_field_escape_grid, potential_field_grid, EscapeConfig, Outcome};
/// // A shallow wall in front of the goal traps the greedy descent.
/// let grid = Grid2::from_ascii("\
/// ..............
/// ......#.......
/// ......#.......
/// ......#.......
/// ..............
/// ").unwrap();
/// let config = EscapeConfig::default();
/// let plain = potential_field_grid(&grid, Cell2::new(2, 2), Cell2::new(12, 2), 0.0, &config.field).unwrap();
/// assert!(matches!(plain.outcome, Outcome::Stuck { .. }));
/// let escaped = potential_field_escape_grid(&grid, Cell2::new(2, 2), Cell2::new(12, 2), 0.0, &config, 3).unwrap();
/// assert_eq!(escaped.outcome, Outcome::Reached);
/// ```
pub fn potential_field_escape_grid(
    grid: &Grid2,
    start: Cell2,
    goal: Cell2,
    radius: f64,
    config: &EscapeConfig,
    seed: u64,
) -> Result<ReactiveRun, ReactiveError> {
    config.validate()?;
    let field = GridField::new(grid, goal, radius, &config.field)?;
    let (mut trace, at) = field.robot.begin(start)?;
    let mut state = (at, ChaCha8Rng::seed_from_u64(seed));
    let mut neighbours = Vec::with_capacity(8);
    let outcome = with_escapes(
        config,
        &mut trace,
        &mut state,
        |trace, (at, _)| field.descend(trace, at),
        |trace, (at, rng)| {
            neighbours.clear();
            field.robot.free.for_each_neighbor(*at, Movement2::EIGHT, |n, _| neighbours.push(n));
            if neighbours.is_empty() {
                return false;
            }
            *at = neighbours[rng.random_range(0..neighbours.len())];
            trace.push(field.robot.center(*at), field.robot.clearance(*at), 0.0);
            true
        },
    );
    Ok(trace.finish(outcome))
}
