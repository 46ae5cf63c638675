//! The artificial potential field (Khatib 1986) on a [`World2`] and on a [`Grid2`].
//!
//! On a [`World2`] the robot follows the force `F = F_att + F_rep` (see the [crate docs](crate))
//! in steps of fixed length along `F / |F|`: the nearest obstacle point and its outward normal
//! come from [`World2::clearance`] (exact closed-form distances). A step is shortened to half the
//! current static clearance, so no move can reach a static obstacle (the distance function is
//! 1-Lipschitz), and to the distance left to the goal; the robot's centre is clamped into the
//! bounds.
//!
//! On a [`Grid2`] the robot moves from cell to cell (8-connected, no corner cutting) to the
//! neighbour of lowest potential `U = U_att + U_rep`, with `d` the exact Euclidean distance
//! transform ([`pp_grid::inflate::distance_transform`]) minus the robot radius, as in
//! PythonRobotics' `potential_field_planning.py`. Cells with `d ≤ 0` (blocked in
//! [`pp_grid::inflate::inflate`] by the radius) are never entered.
//!
//! # Local minima
//! Potential fields have them (a U-shaped trap, an obstacle next to the goal). On a World2 a run
//! is `Stuck` when the distance to the goal has not improved on its best by
//! [`PotentialFieldConfig::stall_progress`] for [`PotentialFieldConfig::stall_window`] steps
//! (this covers oscillating back and forth around a minimum) or when the force vanishes. On a
//! grid the test is exact: no neighbour has a lower potential.
//!
//! # Complexity
//! World2: per step one [`World2::clearance`] query (BVH, about O(log n) for n obstacles) plus one
//! brute-force [`World2::segment_clearance`] (O(n)) for the reported minimum clearance. Grid:
//! O(width · height) for the distance transform, then O(1) per step.

use glam::DVec2;
use pp_geometry::World2;
use pp_grid::inflate::{distance_transform, inflate};
use pp_grid::{Cell2, Grid2, GridError, Movement2};

use crate::moving::MovingCircle;
use crate::{
    Outcome, ReactiveError, ReactiveRun, Stall, Trace, at_least_one, attraction, attraction_potential, finite_point,
    non_negative, positive, repulsion, repulsion_potential,
};

/// Parameters of the potential field planners. Lengths are world units on a [`World2`] and
/// cells on a [`Grid2`]. Forces are dimensionless directions: only their ratios matter.
///
/// # Examples
/// ```
/// use pp_reactive::PotentialFieldConfig;
/// let c = PotentialFieldConfig::default();
/// assert_eq!((c.attraction_gain, c.repulsion_gain, c.repulsion_radius), (5.0, 100.0, 5.0));
/// assert_eq!((c.step_size, c.goal_tolerance, c.max_steps), (0.5, 0.5, 10_000));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PotentialFieldConfig {
    /// `k_att`, force per unit of distance to the goal. Default: 5.0 (PythonRobotics `KP`).
    pub attraction_gain: f64,
    /// `d*`, distance to the goal (world units / cells) beyond which the attraction is conic, so
    /// its magnitude stays `d* · k_att`. Default: 10.0.
    pub conic_distance: f64,
    /// `k_rep`, repulsion gain (force · length³). Default: 100.0 (PythonRobotics `ETA`).
    pub repulsion_gain: f64,
    /// `d0`, clearance (world units / cells) beyond which obstacles do not repel. Default: 5.0
    /// (PythonRobotics uses its robot radius of 5 as this influence radius).
    pub repulsion_radius: f64,
    /// Length of a step in world units (World2 only; a grid step is one cell). Default: 0.5
    /// (PythonRobotics `grid_size`).
    pub step_size: f64,
    /// The goal is reached when the robot's centre is within this distance of it (world units /
    /// cells; `> 0`). Default: 0.5 (on a grid: the goal cell itself).
    pub goal_tolerance: f64,
    /// Maximum number of steps (moves) before the run ends with `step-limit`. Default: 10 000.
    pub max_steps: usize,
    /// Steps without progress after which a World2 run is `stuck`. Default: 50.
    pub stall_window: usize,
    /// Progress that counts (world units): the distance to the goal (to the path's end when
    /// following a path) must drop below its best by at least this much within the window.
    /// Default: 0.05.
    pub stall_progress: f64,
}

impl Default for PotentialFieldConfig {
    fn default() -> Self {
        PotentialFieldConfig {
            attraction_gain: 5.0,
            conic_distance: 10.0,
            repulsion_gain: 100.0,
            repulsion_radius: 5.0,
            step_size: 0.5,
            goal_tolerance: 0.5,
            max_steps: 10_000,
            stall_window: 50,
            stall_progress: 0.05,
        }
    }
}

impl PotentialFieldConfig {
    /// Checks every field against its documented range.
    ///
    /// # Errors
    /// [`ReactiveError::InvalidParameter`] naming the first bad field (zero, negative or NaN
    /// gains, radius, step or tolerance; zero step limit or window).
    ///
    /// # Examples
    /// ```
    /// use pp_reactive::{PotentialFieldConfig, ReactiveError};
    /// let bad = PotentialFieldConfig { repulsion_gain: 0.0, ..PotentialFieldConfig::default() };
    /// assert!(matches!(bad.validate(), Err(ReactiveError::InvalidParameter { name: "repulsion_gain", .. })));
    /// assert!(PotentialFieldConfig::default().validate().is_ok());
    /// ```
    pub fn validate(&self) -> Result<(), ReactiveError> {
        positive("attraction_gain", self.attraction_gain)?;
        positive("conic_distance", self.conic_distance)?;
        positive("repulsion_gain", self.repulsion_gain)?;
        positive("repulsion_radius", self.repulsion_radius)?;
        positive("step_size", self.step_size)?;
        positive("goal_tolerance", self.goal_tolerance)?;
        at_least_one("max_steps", self.max_steps)?;
        at_least_one("stall_window", self.stall_window)?;
        non_negative("stall_progress", self.stall_progress)
    }
}

/// Runs the artificial potential field on a [`World2`] from `start` towards `goal` for a disc
/// robot of radius `radius` (world units, `≥ 0`).
///
/// See the [module docs](self) for the stepping rule and how local minima are detected. The
/// static obstacles' clearance along the trajectory is always `> 0` (steps are at most half the
/// clearance); the run ends `reached`, `stuck` or `step-limit` within `config.max_steps` steps.
///
/// # Errors
/// [`ReactiveError::InvalidParameter`] for a bad config field or a negative/NaN radius;
/// [`ReactiveError::NonFinite`] for a NaN/infinite start or goal; [`ReactiveError::InCollision`]
/// when the start or the goal is in collision or outside the bounds.
///
/// # Examples
/// ```
/// use pp_geometry::World2;
/// use pp_reactive::{potential_field, Outcome, PotentialFieldConfig};
/// let world = World2::builder([0.0, 0.0, 20.0, 20.0]).circle([10.0, 9.0], 1.5).build().unwrap();
/// let run = potential_field(&world, [1.0, 10.0], [19.0, 10.0], 0.5, &PotentialFieldConfig::default()).unwrap();
/// assert_eq!(run.outcome, Outcome::Reached);
/// assert!(run.min_clearance > 0.0 && run.steps <= 10_000);
/// let last = run.trajectory.last().unwrap();
/// assert!((last[0] - 19.0).hypot(last[1] - 10.0) <= 0.5);
/// ```
pub fn potential_field(
    world: &World2,
    start: [f64; 2],
    goal: [f64; 2],
    radius: f64,
    config: &PotentialFieldConfig,
) -> Result<ReactiveRun, ReactiveError> {
    config.validate()?;
    let scene = Scene { world, moving: &[], radius };
    let (mut trace, goal) = scene.begin(start, goal)?;
    let outcome = descend(&scene, config, &mut trace, 0.0, goal_aim(goal, config.goal_tolerance));
    Ok(trace.finish(outcome))
}

/// Runs the artificial potential field on a [`Grid2`] from cell `start` to cell `goal` for a
/// robot of radius `radius` cells (`≥ 0`): greedy descent of `U_att + U_rep` over the
/// 8-neighbours (no corner cutting), stopping at a cell no neighbour improves on (`stuck`).
///
/// The trajectory holds cell coordinates `[x, y]`; `min_clearance` is the smallest distance
/// transform value minus the radius over the visited cells (`> 0`). `step_size`,
/// `stall_window` and `stall_progress` are not used: the descent is strict, so it cannot loop.
///
/// # Errors
/// As [`potential_field()`]; [`ReactiveError::Grid`] when a cell is outside the grid.
///
/// # Examples
/// ```
/// use pp_grid::{Cell2, Grid2};
/// use pp_reactive::{potential_field_grid, Outcome, PotentialFieldConfig};
/// let grid = Grid2::from_ascii("\
/// ..........
/// ..........
/// ....#.....
/// ..........
/// ").unwrap();
/// let config = PotentialFieldConfig { repulsion_radius: 2.0, ..PotentialFieldConfig::default() };
/// let run = potential_field_grid(&grid, Cell2::new(0, 2), Cell2::new(9, 2), 0.0, &config).unwrap();
/// assert_eq!(run.outcome, Outcome::Reached);
/// assert_eq!(*run.trajectory.last().unwrap(), [9.0, 2.0]);
/// assert!(run.min_clearance >= 1.0); // never entered the blocked cell
/// ```
pub fn potential_field_grid(
    grid: &Grid2,
    start: Cell2,
    goal: Cell2,
    radius: f64,
    config: &PotentialFieldConfig,
) -> Result<ReactiveRun, ReactiveError> {
    config.validate()?;
    let field = GridField::new(grid, goal, radius, config)?;
    let (mut trace, mut at) = field.robot.begin(start)?;
    let outcome = field.descend(&mut trace, &mut at);
    Ok(trace.finish(outcome))
}

/// What a continuous run reacts to: a static world, moving circles and the robot's radius.
pub(crate) struct Scene<'a> {
    pub(crate) world: &'a World2,
    pub(crate) moving: &'a [MovingCircle],
    pub(crate) radius: f64,
}

/// What a continuous run heads for at the current position.
pub(crate) struct Aim {
    /// The attracting point.
    pub(crate) point: DVec2,
    /// The progress measure (smaller is better, world units).
    pub(crate) remaining: f64,
    /// Whether the run has arrived.
    pub(crate) done: bool,
    /// The longest step allowed towards the point (the distance left when it is the final goal,
    /// so the robot does not overshoot; `f64::INFINITY` otherwise).
    pub(crate) max_step: f64,
}

/// Aiming at a fixed goal.
pub(crate) fn goal_aim(goal: DVec2, tolerance: f64) -> impl FnMut(DVec2) -> Aim {
    move |p| {
        let rho = p.distance(goal);
        Aim { point: goal, remaining: rho, done: rho <= tolerance, max_step: rho }
    }
}

impl Scene<'_> {
    /// Validates the radius, the start (free of static and moving obstacles at time 0) and the
    /// goal (free of static obstacles); returns a trace standing at the start, and the goal.
    pub(crate) fn begin(&self, start: [f64; 2], goal: [f64; 2]) -> Result<(Trace, DVec2), ReactiveError> {
        non_negative("radius", self.radius)?;
        let s = finite_point("start", start)?;
        let g = finite_point("goal", goal)?;
        let clearance = self.clearance_at(s, 0.0);
        self.check_free("start", s, clearance)?;
        self.check_free("goal", g, self.static_clearance(g).0)?;
        Ok((Trace::new(s, clearance), g))
    }

    fn check_free(&self, what: &'static str, p: DVec2, clearance: f64) -> Result<(), ReactiveError> {
        let inside = self.world.in_bounds(p.to_array());
        if inside && 0.0 < clearance {
            return Ok(());
        }
        let clearance = if inside { clearance } else { f64::NAN };
        Err(ReactiveError::InCollision { what, point: p.to_array(), radius: self.radius, clearance })
    }

    /// Clearance to the static obstacles (distance minus radius) and the outward normal.
    fn static_clearance(&self, p: DVec2) -> (f64, DVec2) {
        let c = self.world.clearance(p.to_array());
        (c.distance - self.radius, DVec2::from_array(c.normal))
    }

    /// Clearance to every obstacle at time `t`.
    pub(crate) fn clearance_at(&self, p: DVec2, t: f64) -> f64 {
        let moving = self.moving.iter().map(|m| m.clearance(p, t, self.radius));
        moving.fold(self.static_clearance(p).0, f64::min)
    }

    /// The force of the field `c` towards `target` at `p` at time `t`, and the static clearance
    /// there.
    pub(crate) fn force(&self, p: DVec2, target: DVec2, t: f64, c: &PotentialFieldConfig) -> (DVec2, f64) {
        let (gain, d0) = (c.repulsion_gain, c.repulsion_radius);
        let mut f = attraction(p, target, c.attraction_gain, c.conic_distance);
        let (d, normal) = self.static_clearance(p);
        f += repulsion(d, gain, d0) * normal;
        for m in self.moving {
            let away = p - m.position(t);
            let d = m.clearance(p, t, self.radius);
            // Inside a moving obstacle (it ran into the robot): push out as hard as at 1e-9.
            f += repulsion(d.max(1e-9), gain, d0) * away.try_normalize().unwrap_or(DVec2::X);
        }
        (f, d)
    }

    /// Exact minimum clearance along a straight move `a → b` made between `t0` and `t0 + dt`
    /// (static obstacles: segment distance; moving circles: closest approach of the relative
    /// linear motion).
    pub(crate) fn move_clearance(&self, a: DVec2, b: DVec2, t0: f64, dt: f64) -> f64 {
        let fixed = self.world.segment_clearance(a.to_array(), b.to_array()) - self.radius;
        self.moving.iter().map(|m| m.move_clearance(a, b, t0, dt, self.radius)).fold(fixed, f64::min)
    }
}

/// Follows the field of `config` from the trace's last point until `aim` says done, the
/// progress stalls or `config.max_steps` (counted over the whole trace) is reached. Each step
/// takes `dt` seconds of the moving obstacles' time.
pub(crate) fn descend(
    scene: &Scene,
    config: &PotentialFieldConfig,
    trace: &mut Trace,
    dt: f64,
    mut aim: impl FnMut(DVec2) -> Aim,
) -> Outcome {
    let mut stall = Stall::new(config.stall_window, config.stall_progress);
    let b = scene.world.bounds();
    let (lo, hi) = (DVec2::new(b[0], b[1]), DVec2::new(b[2], b[3]));
    loop {
        let p = trace.position();
        let target = aim(p);
        if target.done {
            return Outcome::Reached;
        }
        if config.max_steps <= trace.steps {
            return Outcome::StepLimit;
        }
        let (f, static_clearance) = scene.force(p, target.point, trace.time, config);
        let norm = f.length();
        if stall.stalled(target.remaining) || !(norm.is_finite() && 0.0 < norm) {
            return Outcome::Stuck { at: p.to_array(), step: trace.steps };
        }
        let step = config.step_size.min(0.5 * static_clearance).min(target.max_step);
        let next = (p + f * (step / norm)).clamp(lo, hi);
        let clearance = scene.move_clearance(p, next, trace.time, dt);
        trace.push(next, clearance, dt);
    }
}

/// A grid prepared for a robot of some radius: the grid inflated by the radius (the cells the
/// robot may occupy) and the exact distance transform.
pub(crate) struct GridRobot {
    /// The grid with every cell within the radius of a blocked cell blocked.
    pub(crate) free: Grid2,
    distance: Vec<f64>,
    radius: f64,
}

impl GridRobot {
    /// Validates `radius` (cells, `≥ 0`) and prepares the grid.
    pub(crate) fn new(grid: &Grid2, radius: f64) -> Result<Self, ReactiveError> {
        non_negative("radius", radius)?;
        Ok(GridRobot { free: inflate(grid, radius)?, distance: distance_transform(grid), radius })
    }

    /// The index of a cell that must be inside the grid and free for the robot; a blocked cell
    /// is [`ReactiveError::InCollision`] with its clearance.
    pub(crate) fn endpoint(&self, what: &'static str, cell: Cell2) -> Result<usize, ReactiveError> {
        match self.free.check_free(what, i64::from(cell.x), i64::from(cell.y)) {
            Ok(c) => Ok(self.free.index(c)),
            Err(GridError::Blocked { .. }) => Err(ReactiveError::InCollision {
                what,
                point: [f64::from(cell.x), f64::from(cell.y)],
                radius: self.radius,
                clearance: self.clearance(self.free.index(cell)),
            }),
            Err(e) => Err(e.into()),
        }
    }

    /// Checks the start cell; returns a trace standing there and the cell's index.
    pub(crate) fn begin(&self, start: Cell2) -> Result<(Trace, usize), ReactiveError> {
        let at = self.endpoint("start", start)?;
        Ok((Trace::new(self.center(at), self.clearance(at)), at))
    }

    /// Cell coordinates of a cell index.
    pub(crate) fn center(&self, index: usize) -> DVec2 {
        let c = self.free.cell(index);
        DVec2::new(f64::from(c.x), f64::from(c.y))
    }

    /// Distance transform minus the radius.
    pub(crate) fn clearance(&self, index: usize) -> f64 {
        self.distance[index] - self.radius
    }
}

/// The potential of a [`Grid2`] for one goal and config.
pub(crate) struct GridField<'a> {
    pub(crate) robot: GridRobot,
    goal: DVec2,
    config: &'a PotentialFieldConfig,
}

impl<'a> GridField<'a> {
    /// Builds the field and validates `radius` and `goal`.
    pub(crate) fn new(
        grid: &Grid2,
        goal: Cell2,
        radius: f64,
        config: &'a PotentialFieldConfig,
    ) -> Result<Self, ReactiveError> {
        let robot = GridRobot::new(grid, radius)?;
        let goal = robot.center(robot.endpoint("goal", goal)?);
        Ok(GridField { robot, goal, config })
    }

    /// `U_att + U_rep` of a cell (infinite in collision).
    pub(crate) fn potential(&self, index: usize) -> f64 {
        let c = self.config;
        let rho = self.robot.center(index).distance(self.goal);
        attraction_potential(rho, c.attraction_gain, c.conic_distance)
            + repulsion_potential(self.robot.clearance(index), c.repulsion_gain, c.repulsion_radius)
    }

    /// The force `−∇U` at a free cell: the attraction exactly, the repulsion along the
    /// distance transform's gradient (central differences; one-sided at the grid's border).
    pub(crate) fn force(&self, index: usize) -> DVec2 {
        let c = self.config;
        let mut f = attraction(self.robot.center(index), self.goal, c.attraction_gain, c.conic_distance);
        let magnitude = repulsion(self.robot.clearance(index), c.repulsion_gain, c.repulsion_radius);
        if 0.0 < magnitude {
            let cell = self.robot.free.cell(index);
            let (x, y) = (i64::from(cell.x), i64::from(cell.y));
            let at =
                |x: i64, y: i64| self.robot.free.cell_at(x, y).map(|c| self.robot.distance[self.robot.free.index(c)]);
            let here = self.robot.distance[index];
            let slope = |minus: Option<f64>, plus: Option<f64>| match (minus, plus) {
                (Some(a), Some(b)) => 0.5 * (b - a),
                (Some(a), None) => here - a,
                (None, Some(b)) => b - here,
                (None, None) => 0.0,
            };
            let gradient = DVec2::new(slope(at(x - 1, y), at(x + 1, y)), slope(at(x, y - 1), at(x, y + 1)));
            f += magnitude * gradient.normalize_or_zero();
        }
        f
    }

    /// Greedy descent from cell `at` (updated) until the goal, a local minimum or the step
    /// limit (counted over the whole trace).
    pub(crate) fn descend(&self, trace: &mut Trace, at: &mut usize) -> Outcome {
        loop {
            let here = self.robot.center(*at);
            if here.distance(self.goal) <= self.config.goal_tolerance {
                return Outcome::Reached;
            }
            if self.config.max_steps <= trace.steps {
                return Outcome::StepLimit;
            }
            let mut best = (self.potential(*at), *at);
            self.robot.free.for_each_neighbor(*at, Movement2::EIGHT, |n, _| {
                let u = self.potential(n);
                if u < best.0 {
                    best = (u, n);
                }
            });
            if best.1 == *at {
                return Outcome::Stuck { at: here.to_array(), step: trace.steps };
            }
            *at = best.1;
            trace.push(self.robot.center(*at), self.robot.clearance(*at), 0.0);
        }
    }
}
