//! Grid scenarios: a 2D map (Moving AI, ASCII, inline ASCII, ROS, a bare PGM or PNG image)
//! or a voxel map, and their queries, in cells or in metres.
//!
//! Cells and metres (the one convention of every grid scenario):
//!
//! ```text
//! cell (x, y)    x = column from the left, y = row from the TOP of the file or image
//! metres (x, y)  the map's world frame (map_server's): x right, y UP, from `origin`, the
//!                lower-left corner of the lower-left cell, turned by origin's yaw
//! cell → metres  its centre: origin + R(yaw) · ((x + ½)·res, (height − y − ½)·res)
//! metres → cell  the cell containing the point (RosMapInfo::world_to_cell)
//! ```
//!
//! With `frame = "world"`, query positions and `robot.radius` are metres and
//! `inflation_radius` / `cost_scaling_factor` are metres and per metre; converted by the
//! resolution (`radius / res` cells, `factor · res` per cell).

use std::path::PathBuf;

use pp_graph_search::dynamic::{MAX_TRAJECTORY_STEPS, validate_trajectory};
use pp_grid::inflate::CostGradient;
use pp_grid::ros::{MAX_ORIGIN, MAX_RESOLUTION, MIN_RESOLUTION, RosMapInfo, RosMapYaml, RosReadOptions};
use pp_grid::{Cell2, Cell3, Grid2, GridLimits, Movement2, Movement3};

use super::{Ctx, Frame, GridScenario, MapSpec, Space, VoxelScenario};
use crate::FacadeError;
use crate::locate::Step;

pub(super) fn load(map: &MapSpec, ctx: &Ctx<'_>) -> Result<Space, FacadeError> {
    let sources = [&map.movingai, &map.ascii, &map.ros, &map.image, &map.voxel].iter().filter(|s| s.is_some()).count()
        + usize::from(map.ascii_inline.is_some());
    if sources != 1 {
        return Err(ctx.error(
            ctx.at.line(&[Step::Key("map")]),
            "expected exactly one of `movingai`, `ascii`, `ascii_inline`, `ros`, `image`, `voxel` in [map]".into(),
        ));
    }
    if let Some(file) = &map.voxel {
        let keys = [
            ("resolution", map.resolution.is_some()),
            ("origin", map.origin.is_some()),
            ("frame", map.frame.is_some()),
            ("unknown_is_blocked", map.unknown_is_blocked.is_some()),
            ("inflation_radius", map.inflation_radius.is_some()),
            ("cost_scaling_factor", map.cost_scaling_factor.is_some()),
        ];
        ctx.refuse("map", &keys, "voxel maps are planned in voxels")?;
        return Ok(Space::Voxel(load_voxel(&ctx.dir.join(file), map, ctx)?));
    }
    Ok(Space::Grid(load_2d(map, ctx)?))
}

/// The `resolution` and `origin` keys as a world frame for a map of `width × height`.
pub(super) fn frame_from_keys(
    map: &MapSpec,
    ctx: &Ctx<'_>,
    width: u32,
    height: u32,
) -> Result<Option<RosMapInfo>, FacadeError> {
    let Some(resolution) = map.resolution else {
        if map.origin.is_some() {
            return Err(ctx.error(ctx.at.key("map", "origin"), "`origin` needs `resolution` (metres per cell)".into()));
        }
        return Ok(None);
    };
    if !(MIN_RESOLUTION..=MAX_RESOLUTION).contains(&resolution) {
        return Err(ctx.error(
            ctx.at.key("map", "resolution"),
            format!("resolution {resolution:?} must be metres per cell in [{MIN_RESOLUTION:e}, {MAX_RESOLUTION:e}]"),
        ));
    }
    let origin = match map.origin.as_deref() {
        None => [0.0; 3],
        Some(&[x, y]) => [x, y, 0.0],
        Some(&[x, y, yaw]) => [x, y, yaw],
        Some(other) => {
            return Err(ctx.error(
                ctx.at.key("map", "origin"),
                format!("origin {other:?} must be [x, y] or [x, y, yaw] (metres, radians)"),
            ));
        }
    };
    if let Some(v) = origin.iter().find(|v| !v.is_finite() || MAX_ORIGIN < v.abs()) {
        return Err(ctx.error(
            ctx.at.key("map", "origin"),
            format!("origin {origin:?}: {v} must be finite, of magnitude at most {MAX_ORIGIN:e}"),
        ));
    }
    Ok(Some(RosMapInfo { resolution, origin, width, height }))
}

fn load_2d(map: &MapSpec, ctx: &Ctx<'_>) -> Result<GridScenario, FacadeError> {
    ctx.refuse_arm(true, "a planar arm moves in a [world], not on a grid map")?;
    let image_keys = map.ros.is_some() || map.image.is_some();
    if !image_keys {
        ctx.refuse(
            "map",
            &[("unknown_is_blocked", map.unknown_is_blocked.is_some())],
            "only ROS maps and images have unknown cells",
        )?;
    }
    let read =
        RosReadOptions { unknown_is_blocked: map.unknown_is_blocked.unwrap_or(false), ..RosReadOptions::default() };
    let mut frame = None;
    let mut unknown = None;
    let raw_grid = if let Some(f) = &map.movingai {
        pp_grid::movingai::read_map(&ctx.dir.join(f))?
    } else if let Some(f) = &map.ascii {
        // Capped: a device such as /dev/zero, or a huge file, is refused before it is read.
        Grid2::read_ascii(&ctx.dir.join(f), GridLimits::DEFAULT)?
    } else if let Some(inline) = &map.ascii_inline {
        Grid2::from_ascii_named(inline, &format!("{} [map] ascii_inline", ctx.path.display()), GridLimits::DEFAULT)?
    } else if let Some(f) = &map.image {
        let file = ctx.dir.join(f);
        // Read with a unit resolution, then placed by the keys (if any).
        let name = file.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let m = pp_grid::ros::read_image_map(&file, &RosMapYaml::for_image(name, 1.0, [0.0; 3]), &read)?;
        unknown = Some(m.unknown);
        m.grid
    } else {
        ctx.refuse(
            "map",
            &[("resolution", map.resolution.is_some()), ("origin", map.origin.is_some())],
            "a ROS map takes its resolution and origin from its YAML file",
        )?;
        let f = map.ros.as_ref().map_or_else(PathBuf::new, |f| ctx.dir.join(f));
        let m = pp_grid::ros::read_ros_map_full(&f, &read)?;
        frame = Some(m.info);
        unknown = Some(m.unknown);
        m.grid
    };
    if frame.is_none() {
        frame = frame_from_keys(map, ctx, raw_grid.width(), raw_grid.height())?;
    }
    let world = map.frame.unwrap_or_default() == Frame::World;
    let (unit, unit_name) = match (world, &frame) {
        (false, _) => (1.0, "cells"),
        (true, Some(info)) => (info.resolution, "m"),
        (true, None) => {
            return Err(ctx.error(
                ctx.at.key("map", "frame"),
                "frame = \"world\" needs a map with a resolution: a ROS map, or `resolution` (and `origin`) in [map]"
                    .into(),
            ));
        }
    };
    let movement = match map.movement.as_deref().unwrap_or("eight") {
        "four" => Movement2::FOUR,
        "eight" => Movement2::EIGHT,
        "eight-cutting" => Movement2::EIGHT_CUTTING,
        other => {
            return Err(ctx.error(
                ctx.at.key("map", "movement"),
                format!("movement {other:?} is not one of \"four\", \"eight\", \"eight-cutting\""),
            ));
        }
    };
    let radius = ctx.radius()?;
    let radius_cells = radius / unit;
    let mut grid =
        if 0.0 < radius_cells { pp_grid::inflate::inflate(&raw_grid, radius_cells)? } else { raw_grid.clone() };
    let inflated = if 0.0 < radius_cells { " (after inflation for the robot radius)" } else { "" };
    match (map.inflation_radius, map.cost_scaling_factor) {
        (None, None) => {}
        (None, Some(_)) => {
            return Err(ctx.error(
                ctx.at.key("map", "cost_scaling_factor"),
                "`cost_scaling_factor` needs `inflation_radius`".into(),
            ));
        }
        (Some(r), factor) => {
            if !(r.is_finite() && 0.0 <= r) {
                return Err(ctx.error(
                    ctx.at.key("map", "inflation_radius"),
                    format!("inflation_radius {r} must be finite and >= 0 ({unit_name})"),
                ));
            }
            let factor = factor.unwrap_or(1.0);
            if !(factor.is_finite() && 0.0 <= factor) {
                return Err(ctx.error(
                    ctx.at.key("map", "cost_scaling_factor"),
                    format!("cost_scaling_factor {factor} must be finite and >= 0 (per {unit_name})"),
                ));
            }
            // Distances from the obstacles as inflated for the robot, in cells.
            let gradient = CostGradient {
                inflation_radius: r / unit,
                inscribed_radius: 0.0,
                cost_scaling_factor: factor * unit,
                ..CostGradient::default()
            };
            grid = pp_grid::cost_gradient(&grid, &gradient)?;
        }
    }
    let mut queries = Vec::with_capacity(ctx.spec.queries.len());
    for (qi, q) in ctx.spec.queries.iter().enumerate() {
        let cell = |what: &'static str, v: &[f64]| -> Result<Cell2, FacadeError> {
            let line = ctx.at.query(qi, what);
            let (x, y) = match (world, frame.as_ref()) {
                (true, Some(info)) => {
                    let &[x, y] = v else {
                        return Err(
                            ctx.error(line, format!("query {qi}: {what} {v:?} must be two numbers [x, y] (metres)"))
                        );
                    };
                    let Some(c) = info.world_to_cell(x, y).filter(|_| x.is_finite() && y.is_finite()) else {
                        return Err(ctx.error(
                            line,
                            format!(
                                "query {qi}: {what} [{x}, {y}] m is outside the map, which covers {}",
                                extent(info)
                            ),
                        ));
                    };
                    (i64::from(c.x), i64::from(c.y))
                }
                _ => {
                    let coords = integers(v);
                    let &[x, y] = coords.as_slice() else {
                        return Err(ctx.error(line, format!("query {qi}: {what} {v:?} must be two integers [x, y]")));
                    };
                    (x, y)
                }
            };
            grid.check_free(what, x, y).map_err(|e| {
                let why = match (&unknown, usize::try_from(y * i64::from(grid.width()) + x)) {
                    (Some(mask), Ok(i)) if mask.get(i) == Some(&true) && read.unknown_is_blocked => {
                        " (an unknown cell, and unknown_is_blocked = true)"
                    }
                    _ => inflated,
                };
                if world {
                    ctx.error(line, format!("query {qi}: {what} {v:?} m is in cell ({x}, {y}): {e}{why}"))
                } else {
                    ctx.error(line, format!("query {qi}: {e}{why}"))
                }
            })
        };
        queries.push((cell("start", &q.start)?, cell("goal", &q.goal)?));
    }
    if queries.is_empty() {
        return Err(ctx.no_queries());
    }
    if let Some(t) = &ctx.spec.target {
        let line = ctx.at.line(&[Step::Key("target")]);
        if t.trajectory.is_some() == t.random_steps.is_some() {
            return Err(ctx.error(line, "[target] needs exactly one of `trajectory` and `random_steps`".into()));
        }
        if t.period == Some(0) {
            return Err(ctx.error(ctx.at.key("target", "period"), "[target] period must be at least 1".into()));
        }
        if let Some(n) = t.random_steps.filter(|n| !(1..=MAX_TRAJECTORY_STEPS).contains(n)) {
            return Err(ctx.error(
                ctx.at.key("target", "random_steps"),
                format!(
                    "[target] random_steps = {n}: expected 1..={MAX_TRAJECTORY_STEPS} moves (MAX_TRAJECTORY_STEPS)"
                ),
            ));
        }
        if let Some(traj) = &t.trajectory {
            let line = ctx.at.key("target", "trajectory");
            if MAX_TRAJECTORY_STEPS < traj.len().saturating_sub(1) {
                return Err(ctx.error(
                    line,
                    format!(
                        "[target] trajectory of {} cells: expected at most {MAX_TRAJECTORY_STEPS} moves (MAX_TRAJECTORY_STEPS)",
                        traj.len()
                    ),
                ));
            }
            validate_trajectory(&grid, movement, traj)
                .map_err(|e| ctx.error(line, format!("[target] trajectory: {e}")))?;
            for (qi, &(_, goal)) in queries.iter().enumerate() {
                if traj.first() != Some(&[i64::from(goal.x), i64::from(goal.y)]) {
                    return Err(ctx.error(
                        ctx.at.key("target", "trajectory"),
                        format!("query {qi}: the target trajectory must start at the query's goal {goal}"),
                    ));
                }
            }
        }
    }
    Ok(GridScenario { grid, raw_grid, movement, queries, target: ctx.spec.target.clone(), frame, unknown })
}

/// The world rectangle a map covers, for messages: `x in [a, b], y in [c, d] m`.
fn extent(info: &RosMapInfo) -> String {
    let (w, h) = (f64::from(info.width), f64::from(info.height));
    let corners = [
        info.point_to_world(0.0, 0.0),
        info.point_to_world(w, 0.0),
        info.point_to_world(0.0, h),
        info.point_to_world(w, h),
    ];
    let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for (x, y) in corners {
        (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
    }
    format!("x in [{x0}, {x1}], y in [{y0}, {y1}] m")
}

/// The coordinates as integers, or an empty list when one is not an integer.
fn integers(v: &[f64]) -> Vec<i64> {
    if v.iter().all(|c| c.is_finite() && c.fract() == 0.0 && c.abs() < 2f64.powi(53)) {
        v.iter().map(|&c| c as i64).collect()
    } else {
        Vec::new()
    }
}

fn load_voxel(file: &std::path::Path, map: &MapSpec, ctx: &Ctx<'_>) -> Result<VoxelScenario, FacadeError> {
    let grid = pp_grid::voxel::read_3dmap(file)?;
    let movement = match map.movement.as_deref().unwrap_or("twenty-six") {
        "six" => Movement3::SIX,
        "eighteen" => Movement3::EIGHTEEN,
        "twenty-six" => Movement3::TWENTY_SIX,
        other => {
            return Err(ctx.error(
                ctx.at.key("map", "movement"),
                format!("movement {other:?} is not one of \"six\", \"eighteen\", \"twenty-six\" (a voxel map)"),
            ));
        }
    };
    // The grid planners move a robot of one voxel; the sampling planners a sphere that fits it.
    let radius = ctx.radius()?;
    if 0.5 <= radius {
        return Err(ctx.error(
            ctx.at.key("robot", "radius"),
            format!("robot radius {radius}: a robot on a voxel map fits one voxel (radius below 0.5 voxels)"),
        ));
    }
    ctx.refuse_arm(true, "a planar arm moves in a [world], not on a voxel map")?;
    ctx.refuse_target("a voxel map")?;
    let mut queries = Vec::with_capacity(ctx.spec.queries.len());
    for (qi, q) in ctx.spec.queries.iter().enumerate() {
        let cell = |what: &'static str, v: &[f64]| -> Result<Cell3, FacadeError> {
            let line = ctx.at.query(qi, what);
            let coords = integers(v);
            let [x, y, z] = coords.as_slice() else {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} must be three integers [x, y, z]")));
            };
            grid.check_free(what, *x, *y, *z).map_err(|e| ctx.error(line, format!("query {qi}: {e}")))
        };
        queries.push((cell("start", &q.start)?, cell("goal", &q.goal)?));
    }
    if queries.is_empty() {
        return Err(ctx.no_queries());
    }
    Ok(VoxelScenario { grid, movement, queries, radius })
}
