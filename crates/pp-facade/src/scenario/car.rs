//! Car scenarios: a car-like robot (an oriented-rectangle footprint and a minimum turning
//! radius, forward only or forward and reverse) on a 2D grid map or in a continuous world,
//! with SE(2) queries `[x, y, θ]`.
//!
//! ```toml
//! [map]                              # or a [world] with four bounds and obstacles
//! ascii_inline = "..."               # movingai, ascii, ascii_inline or ros; positions in cells
//! # resolution = 0.05                # metres per cell (ROS maps: from their YAML), origin = [x, y, yaw]
//! # frame = "world"                  # poses, footprint and radius in metres
//! [robot]
//! footprint = [2.0, 1.2]             # [length, width] or [length, width, rear_offset]
//! min_turning_radius = 2.5           # of the reference point (the rear axle), > 0
//! reverse = true                     # Reeds–Shepp (true) or Dubins, forward only (false, the default)
//! sweep_margin = 0.05                # clearance kept by the swept-footprint check (default 0.05)
//! [[query]]
//! start = [3.5, 4.5, 0.0]            # x, y, heading in radians
//! goal = [20.5, 4.5, 3.14159]
//! ```
//!
//! On a grid, cell `(x, y)` covers `[x, x+1] × [y, y+1]` (cell units, `y` growing down the
//! rows of the file; headings counter-clockwise in those coordinates) and every cell outside
//! the map is blocked.
//!
//! A map with a world frame (a ROS map, or `resolution` and `origin` in `[map]`, as for grid
//! scenarios) reports lengths and paths in metres beside cells. With `frame = "world"` the
//! scenario is in metres: query poses `[x, y, θ]` in map_server's frame (x right, y up from
//! `origin`, θ counter-clockwise; [`CarScenario::pose_to_world`] converts back), and
//! `footprint`, `min_turning_radius` and `sweep_margin` in metres (divided by the resolution;
//! the default margin stays 0.05 cells). Planner parameters (`primitive_length`, `step`) stay
//! in cells.
//!
//! The reference point sits on the long centre line, `rear_offset` in front of the rear edge
//! (default a quarter of the length). A query pose is refused when the
//! footprint there touches an obstacle or leaves the map.

use std::path::PathBuf;

use pp_geometry::World2;
use pp_geometry::footprint::{DEFAULT_SWEEP_MARGIN, Footprint};
use pp_graph_search::hybrid_astar::GridOccupancy;
use pp_grid::ros::RosMapInfo;
use pp_grid::{Grid2, GridLimits};

use super::{Ctx, Frame, MapSpec, RobotSpec, WorldSpec};
use crate::FacadeError;
use crate::locate::Step;

/// Where a car drives.
#[derive(Debug, Clone)]
pub enum CarWorld {
    /// A 2D grid map (blocked cells are obstacles; cell side 1).
    Grid(Grid2),
    /// A continuous world.
    World(World2),
}

/// One SE(2) query: start and goal poses `[x, y, θ]`, θ in radians.
///
/// ```
/// let q = pp_facade::CarQuery { start: [1.0, 2.0, 0.0], goal: [5.0, 2.0, 3.1] };
/// assert_eq!(q.goal[2], 3.1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarQuery {
    /// Start pose.
    pub start: [f64; 3],
    /// Goal pose.
    pub goal: [f64; 3],
}

/// A car scenario ready to plan on.
///
/// ```
/// let s = pp_facade::Scenario::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/car.toml"))).unwrap();
/// let pp_facade::Space::Car(c) = &s.space else { panic!("a car scenario") };
/// assert!(c.reverse && c.min_turning_radius == 2.5);
/// assert_eq!(s.space.kind(), "car");
/// ```
#[derive(Debug, Clone)]
pub struct CarScenario {
    /// The map or world.
    pub world: CarWorld,
    /// The car's rectangle.
    pub footprint: Footprint,
    /// Minimum turning radius of the reference point (cells on grids, world units otherwise).
    pub min_turning_radius: f64,
    /// Whether the car may reverse (Reeds–Shepp) or drives forward only (Dubins).
    pub reverse: bool,
    /// Clearance of the swept-footprint check (`pp_geometry::footprint::SweptFootprint`).
    pub sweep_margin: f64,
    /// The queries, validated (finite, the footprint free at both poses).
    pub queries: Vec<CarQuery>,
    /// The map's world frame (a ROS map, or `resolution` and `origin` in `[map]`), when it
    /// has one; `None` in a `[world]`. Everything above stays in cells.
    pub frame: Option<RosMapInfo>,
}

impl CarScenario {
    /// The `[x_min, y_min, x_max, y_max]` box poses are sampled in: the map or world bounds.
    #[must_use]
    pub fn bounds(&self) -> [f64; 4] {
        match &self.world {
            CarWorld::Grid(g) => [0.0, 0.0, f64::from(g.width()), f64::from(g.height())],
            CarWorld::World(w) => w.bounds(),
        }
    }

    /// The world pose `[x, y, θ]` (metres in map_server's frame: x right, y up from the
    /// origin, θ counter-clockwise) of a pose of the grid's plane (cells, the planners'
    /// poses); `None` without a world frame.
    ///
    /// ```
    /// let text = "[map]\nascii_inline = \"........\\n........\\n........\\n........\"\nresolution = 0.5\norigin = [-1.0, 2.0, 0.0]\nframe = \"world\"\n[robot]\nfootprint = [1.0, 0.5]\nmin_turning_radius = 1.0\n[[query]]\nstart = [0.25, 3.0, 0.0]\ngoal = [2.0, 3.0, 1.0]\n";
    /// let s = pp_facade::Scenario::parse(text, "m.toml".as_ref()).unwrap();
    /// let pp_facade::Space::Car(car) = &s.space else { panic!("a car") };
    /// // The start in cells: 1.25 m right of the origin is 2.5 cells, 1 m up is row 4 − 2.
    /// assert_eq!(car.queries[0].start, [2.5, 2.0, 0.0]);
    /// let goal = car.pose_to_world(car.queries[0].goal).unwrap();
    /// assert!((goal[0] - 2.0).abs() < 1e-12 && (goal[1] - 3.0).abs() < 1e-12 && (goal[2] - 1.0).abs() < 1e-12);
    /// assert_eq!(car.footprint.length(), 2.0); // 1 m in cells of 0.5 m
    /// ```
    #[must_use]
    pub fn pose_to_world(&self, pose: [f64; 3]) -> Option<[f64; 3]> {
        let info = self.frame.as_ref()?;
        let (x, y) = info.point_to_world(pose[0], pose[1]);
        Some([x, y, info.origin[2] - pose[2]])
    }

    /// Whether the footprint at `pose` is free, with `margin` (0: touching only collides).
    #[must_use]
    pub fn pose_free(&self, pose: [f64; 3], margin: f64) -> bool {
        let p = pp_geometry::Pose2::new(pose[0], pose[1], pose[2]);
        match &self.world {
            CarWorld::Grid(g) => self.footprint.grid_free(&GridOccupancy::new(g, 1.0), p, margin),
            CarWorld::World(w) => self.footprint.world_free(w, p, margin),
        }
    }
}

/// The pose `[u, v, φ]` of the grid's plane (cell units, `v` down the rows, φ counter-clockwise
/// in those coordinates) of a world pose `[x, y, θ]` (metres, map_server's frame: y up,
/// θ counter-clockwise): the inverse of [`RosMapInfo::point_to_world`], and φ = yaw − θ.
fn pose_from_world(info: &RosMapInfo, pose: [f64; 3]) -> [f64; 3] {
    let (dx, dy) = (pose[0] - info.origin[0], pose[1] - info.origin[1]);
    let (s, c) = info.origin[2].sin_cos();
    let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
    [lx / info.resolution, f64::from(info.height) - ly / info.resolution, info.origin[2] - pose[2]]
}

fn read_grid(map: &MapSpec, ctx: &Ctx<'_>) -> Result<(Grid2, Option<RosMapInfo>), FacadeError> {
    let line = ctx.at.line(&[Step::Key("map")]);
    let sources = [&map.movingai, &map.ascii, &map.ros].iter().filter(|s| s.is_some()).count()
        + usize::from(map.ascii_inline.is_some());
    if sources != 1 || map.voxel.is_some() {
        return Err(ctx.error(
            line,
            "a car needs exactly one of `movingai`, `ascii`, `ascii_inline`, `ros` in [map] (no voxels)".into(),
        ));
    }
    ctx.refuse(
        "map",
        &[
            ("movement", map.movement.is_some()),
            ("image", map.image.is_some()),
            ("inflation_radius", map.inflation_radius.is_some()),
            ("cost_scaling_factor", map.cost_scaling_factor.is_some()),
        ],
        "car scenarios drive curves on the map as read (the footprint replaces inflation)",
    )?;
    if map.ros.is_some() {
        ctx.refuse(
            "map",
            &[("resolution", map.resolution.is_some()), ("origin", map.origin.is_some())],
            "a ROS map takes its resolution and origin from its YAML file",
        )?;
    }
    let grid = if let Some(f) = &map.movingai {
        pp_grid::movingai::read_map(&ctx.dir.join(f))?
    } else if let Some(f) = &map.ascii {
        // Capped and device-refusing, as every other map read (`/dev/zero` never ends).
        Grid2::read_ascii(&ctx.dir.join(f), GridLimits::DEFAULT)?
    } else if let Some(inline) = &map.ascii_inline {
        Grid2::from_ascii_named(inline, &format!("{} [map] ascii_inline", ctx.path.display()), GridLimits::DEFAULT)?
    } else {
        let f = map.ros.as_ref().map_or_else(PathBuf::new, |f| ctx.dir.join(f));
        let (grid, info) = pp_grid::ros::read_ros_map(&f)?;
        return Ok((grid, Some(info)));
    };
    let frame = super::grid::frame_from_keys(map, ctx, grid.width(), grid.height())?;
    Ok((grid, frame))
}

/// Whether the robot table has a car's keys (then the scenario is a car scenario, and a
/// missing footprint is an error rather than a disc robot).
pub(super) fn is_car(r: &RobotSpec) -> bool {
    r.footprint.is_some() || r.min_turning_radius.is_some() || r.reverse.is_some() || r.sweep_margin.is_some()
}

/// Loads a car scenario (the robot has a car's keys).
pub(super) fn load(
    map: Option<&MapSpec>,
    world: Option<&WorldSpec>,
    ctx: &Ctx<'_>,
) -> Result<CarScenario, FacadeError> {
    let r = &ctx.spec.robot;
    let why = "a car robot is its footprint; this key describes another robot";
    ctx.refuse(
        "robot",
        &[
            ("radius", r.radius != 0.0),
            ("links", r.links.is_some()),
            ("base", r.base.is_some()),
            ("joint_limits", r.joint_limits.is_some()),
            ("link_radius", r.link_radius.is_some()),
            ("self_collision", r.self_collision.is_some()),
        ],
        why,
    )?;
    if ctx.spec.target.is_some() {
        return Err(ctx.error(ctx.at.line(&[Step::Key("target")]), "car scenarios have no moving [target]".into()));
    }
    let fp_line = ctx.at.key("robot", "footprint");
    let Some(fp) = r.footprint.as_deref() else {
        return Err(ctx.error(
            ctx.at.line(&[Step::Key("robot")]),
            "a car robot needs `footprint = [length, width]` beside min_turning_radius, reverse, sweep_margin".into(),
        ));
    };
    let (length, width, rear) = match *fp {
        [l, w] => (l, w, 0.25 * l),
        [l, w, o] => (l, w, o),
        _ => {
            return Err(ctx.error(
                fp_line,
                format!("footprint {fp:?}: expected [length, width] or [length, width, rear_offset]"),
            ));
        }
    };
    Footprint::new(length, width, rear).map_err(|e| ctx.error(fp_line, format!("footprint {fp:?}: {e}")))?;
    let radius_line = ctx.at.key("robot", "min_turning_radius");
    let Some(min_turning_radius) = r.min_turning_radius else {
        return Err(ctx.error(fp_line, "a car robot needs `min_turning_radius` (> 0) beside its footprint".into()));
    };
    if !(min_turning_radius.is_finite() && min_turning_radius > 0.0) {
        return Err(ctx.error(radius_line, format!("min_turning_radius {min_turning_radius} must be finite and > 0")));
    }
    let (car_world, frame, unit) = match (map, world) {
        (Some(map), None) => {
            let (grid, frame) = read_grid(map, ctx)?;
            let in_metres = map.frame.unwrap_or_default() == Frame::World;
            let unit = match (in_metres, &frame) {
                (false, _) => None,
                (true, Some(info)) => Some(info.resolution),
                (true, None) => {
                    return Err(ctx.error(
                        ctx.at.key("map", "frame"),
                        "frame = \"world\" needs a map with a resolution: a ROS map, or `resolution` (and `origin`) in [map]"
                            .into(),
                    ));
                }
            };
            (CarWorld::Grid(grid), frame, unit)
        }
        (None, Some(w)) => {
            let Ok(bounds) = <[f64; 4]>::try_from(&w.bounds[..]) else {
                return Err(ctx.error(
                    ctx.at.key("world", "bounds"),
                    format!("bounds {:?}: a car drives in 2D, expected [xmin, ymin, xmax, ymax]", w.bounds),
                ));
            };
            ctx.refuse(
                "world",
                &[("boxes", !w.boxes.is_empty()), ("spheres", !w.spheres.is_empty()), ("moving", !w.moving.is_empty())],
                "car scenarios are static and planar",
            )?;
            (CarWorld::World(super::world::world2(w, bounds, ctx)?), None, None)
        }
        _ => return Err(ctx.error(0, "a car scenario needs exactly one of [map] and [world]".into())),
    };
    // With frame = "world" the robot is in metres: the planners work in cells.
    let cells = |v: f64| unit.map_or(v, |res| v / res);
    let footprint = Footprint::new(cells(length), cells(width), cells(rear))
        .map_err(|e| ctx.error(fp_line, format!("footprint {fp:?}: {e}")))?;
    // Given in the scenario's unit; the default is in cells.
    let sweep_margin = r.sweep_margin.map_or(DEFAULT_SWEEP_MARGIN, cells);
    if !(sweep_margin.is_finite() && sweep_margin > 0.0) {
        return Err(ctx.error(
            ctx.at.key("robot", "sweep_margin"),
            format!("sweep_margin {sweep_margin} must be finite and > 0"),
        ));
    }
    let min_turning_radius = cells(min_turning_radius);
    let mut scenario = CarScenario {
        world: car_world,
        footprint,
        min_turning_radius,
        reverse: r.reverse.unwrap_or(false),
        sweep_margin,
        queries: Vec::new(),
        frame,
    };
    for (qi, q) in ctx.spec.queries.iter().enumerate() {
        if q.goal_tolerance.is_some() {
            return Err(ctx.error(
                ctx.at.query(qi, "goal_tolerance"),
                format!("query {qi}: car paths end exactly at the goal pose; give no goal_tolerance"),
            ));
        }
        let pose = |what: &str, v: &[f64]| -> Result<[f64; 3], FacadeError> {
            let line = ctx.at.query(qi, what);
            let Ok(p) = <[f64; 3]>::try_from(v) else {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} must be a pose [x, y, theta]")));
            };
            if !p.iter().all(|c| c.is_finite()) {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} is not finite")));
            }
            let p = match (unit, &scenario.frame) {
                (Some(_), Some(info)) => pose_from_world(info, p),
                _ => p,
            };
            if !scenario.pose_free(p, sweep_margin) {
                return Err(ctx.error(
                    line,
                    format!(
                        "query {qi}: the footprint at {what} {v:?}{} touches an obstacle, comes within the sweep margin {} of one, or leaves the map",
                        if unit.is_some() { format!(" m (cell-plane pose {p:.3?})") } else { String::new() },
                        unit.map_or(sweep_margin, |res| sweep_margin * res),
                    ),
                ));
            }
            Ok(p)
        };
        let query = CarQuery { start: pose("start", &q.start)?, goal: pose("goal", &q.goal)? };
        scenario.queries.push(query);
    }
    if scenario.queries.is_empty() {
        return Err(ctx.no_queries());
    }
    Ok(scenario)
}
