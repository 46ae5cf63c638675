//! Grid scenarios: a 2D map (Moving AI, ASCII, inline ASCII, ROS) or a voxel map, and cell
//! queries.

use std::path::PathBuf;

use pp_grid::{Cell2, Cell3, Grid2, GridLimits, Movement2, Movement3};

use super::{Ctx, GridScenario, MapSpec, Space, VoxelScenario};
use crate::FacadeError;
use crate::locate::Step;

pub(super) fn load(map: &MapSpec, ctx: &Ctx<'_>) -> Result<Space, FacadeError> {
    let sources = [&map.movingai, &map.ascii, &map.ros, &map.voxel].iter().filter(|s| s.is_some()).count()
        + usize::from(map.ascii_inline.is_some());
    if sources != 1 {
        return Err(ctx.error(
            ctx.at.line(&[Step::Key("map")]),
            "expected exactly one of `movingai`, `ascii`, `ascii_inline`, `ros`, `voxel` in [map]".into(),
        ));
    }
    if let Some(file) = &map.voxel {
        return Ok(Space::Voxel(load_voxel(&ctx.dir.join(file), map, ctx)?));
    }
    Ok(Space::Grid(load_2d(map, ctx)?))
}

fn load_2d(map: &MapSpec, ctx: &Ctx<'_>) -> Result<GridScenario, FacadeError> {
    let mut frame = None;
    let raw_grid = if let Some(f) = &map.movingai {
        pp_grid::movingai::read_map(&ctx.dir.join(f))?
    } else if let Some(f) = &map.ascii {
        let file = ctx.dir.join(f);
        let text = std::fs::read_to_string(&file).map_err(|e| pp_grid::GridError::io(&file, &e))?;
        Grid2::from_ascii_named(&text, &file.to_string_lossy(), GridLimits::DEFAULT)?
    } else if let Some(inline) = &map.ascii_inline {
        Grid2::from_ascii_named(inline, &format!("{} [map] ascii_inline", ctx.path.display()), GridLimits::DEFAULT)?
    } else {
        let f = map.ros.as_ref().map_or_else(PathBuf::new, |f| ctx.dir.join(f));
        let (grid, info) = pp_grid::ros::read_ros_map(&f)?;
        frame = Some(info);
        grid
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
    let grid = if 0.0 < radius { pp_grid::inflate::inflate(&raw_grid, radius)? } else { raw_grid.clone() };
    let inflated = if 0.0 < radius { " (after inflation for the robot radius)" } else { "" };
    let mut queries = Vec::with_capacity(ctx.spec.queries.len());
    for (qi, q) in ctx.spec.queries.iter().enumerate() {
        let cell = |what: &'static str, v: &[f64]| -> Result<Cell2, FacadeError> {
            let line = ctx.at.query(qi, what);
            let coords = integers(v);
            let [x, y] = coords.as_slice() else {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} must be two integers [x, y]")));
            };
            grid.check_free(what, *x, *y).map_err(|e| ctx.error(line, format!("query {qi}: {e}{inflated}")))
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
        if let Some(traj) = &t.trajectory {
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
    Ok(GridScenario { grid, raw_grid, movement, queries, target: ctx.spec.target.clone(), frame })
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
    let r = &ctx.spec.robot;
    if r.radius != 0.0 {
        return Err(ctx.error(
            ctx.at.key("robot", "radius"),
            format!("robot radius {}: voxel maps are planned for a robot of one voxel (radius 0)", r.radius),
        ));
    }
    ctx.refuse("robot", &[("links", r.links.is_some())], "a planar arm moves in a [world], not on a voxel map")?;
    if ctx.spec.target.is_some() {
        return Err(ctx.error(ctx.at.line(&[Step::Key("target")]), "[target]: chases run on 2D maps".into()));
    }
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
    Ok(VoxelScenario { grid, movement, queries })
}
