//! Continuous scenarios: a disc robot in a 2D world, a sphere robot in a 3D world.

use pp_geometry::{World2, World3};
use pp_reactive::MovingCircle;

use super::{ContinuousQuery, ContinuousScenario, Ctx, SphereScenario, WorldSpec};
use crate::FacadeError;
use crate::locate::Step;

/// The 2D world of a spec (disc and arm scenarios); `what` names the obstacle order in
/// errors.
pub(super) fn world2(world: &WorldSpec, bounds: [f64; 4], ctx: &Ctx<'_>) -> Result<World2, FacadeError> {
    let mut b = World2::builder(bounds);
    for r in &world.rects {
        b = b.rect([r[0], r[1]], [r[2], r[3]]);
    }
    for c in &world.circles {
        b = b.circle([c[0], c[1]], c[2]);
    }
    for p in &world.polygons {
        b = b.polygon(p);
    }
    b.build().map_err(|e| {
        ctx.error(
            ctx.at.line(&culprit(world, bounds)),
            format!("world: {e} (obstacles are counted rects, then circles, then polygons)"),
        )
    })
}

/// Where in `[world]` a world that fails to build goes wrong: the first obstacle that fails
/// on its own within the bounds (its element of `rects`, `circles` or `polygons`), else the
/// bounds. Only run on the error path, so valid worlds are built once.
fn culprit(world: &WorldSpec, bounds: [f64; 4]) -> Vec<Step<'static>> {
    let alone = |add: &dyn Fn(pp_geometry::World2Builder) -> pp_geometry::World2Builder| {
        add(World2::builder(bounds)).build().is_err()
    };
    if World2::builder(bounds).build().is_ok() {
        if let Some(i) = world.rects.iter().position(|r| alone(&|b| b.rect([r[0], r[1]], [r[2], r[3]]))) {
            return vec![Step::Key("world"), Step::Key("rects"), Step::Index(i)];
        }
        if let Some(i) = world.circles.iter().position(|c| alone(&|b| b.circle([c[0], c[1]], c[2]))) {
            return vec![Step::Key("world"), Step::Key("circles"), Step::Index(i)];
        }
        if let Some(i) = world.polygons.iter().position(|p| alone(&|b| b.polygon(p))) {
            return vec![Step::Key("world"), Step::Key("polygons"), Step::Index(i)];
        }
    }
    vec![Step::Key("world"), Step::Key("bounds")]
}

pub(super) fn load_disc(world: &WorldSpec, ctx: &Ctx<'_>) -> Result<ContinuousScenario, FacadeError> {
    let Ok(bounds) = <[f64; 4]>::try_from(&world.bounds[..]) else {
        return Err(ctx.error(
            ctx.at.key("world", "bounds"),
            format!("bounds {:?}: expected [xmin, ymin, xmax, ymax]", world.bounds),
        ));
    };
    ctx.refuse_arm(false, "describes a planar arm; give `links` too")?;
    ctx.refuse_target("a continuous world")?;
    let built = world2(world, bounds, ctx)?;
    let radius = ctx.radius()?;
    let mut moving = Vec::with_capacity(world.moving.len());
    for (i, m) in world.moving.iter().enumerate() {
        // A NaN or infinite centre, radius or velocity would make every distance NaN: the
        // reactive planners would neither collide nor reach, silently.
        if !m.circle.iter().chain(&m.velocity).all(|v| v.is_finite()) || m.circle[2] < 0.0 {
            return Err(ctx.error(
                ctx.at.line(&[Step::Key("world"), Step::Key("moving"), Step::Index(i)]),
                format!(
                    "[[world.moving]] {i}: circle {:?} and velocity {:?} must be finite, with a radius >= 0",
                    m.circle, m.velocity
                ),
            ));
        }
        moving.push(MovingCircle { center: [m.circle[0], m.circle[1]], radius: m.circle[2], velocity: m.velocity });
    }
    let mut queries = Vec::with_capacity(ctx.spec.queries.len());
    for (qi, q) in ctx.spec.queries.iter().enumerate() {
        let point = |what: &str, v: &[f64]| -> Result<[f64; 2], FacadeError> {
            let line = ctx.at.query(qi, what);
            let Ok(p) = <[f64; 2]>::try_from(v) else {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} must be a point [x, y]")));
            };
            if !p.iter().all(|c| c.is_finite()) {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} is not finite")));
            }
            if !built.point_valid(p, radius) {
                return Err(ctx.error(
                    line,
                    format!(
                        "query {qi}: {what} {v:?} is outside the bounds or within the robot radius {radius} of an obstacle"
                    ),
                ));
            }
            Ok(p)
        };
        let (start, goal) = (point("start", &q.start)?, point("goal", &q.goal)?);
        queries.push(ContinuousQuery { start, goal, goal_tolerance: ctx.tolerance(qi)? });
    }
    if queries.is_empty() {
        return Err(ctx.no_queries());
    }
    Ok(ContinuousScenario { world: built, radius, moving, queries })
}

pub(super) fn load_sphere(world: &WorldSpec, ctx: &Ctx<'_>) -> Result<SphereScenario, FacadeError> {
    let Ok(bounds) = <[f64; 6]>::try_from(&world.bounds[..]) else {
        return Err(ctx.error(
            ctx.at.key("world", "bounds"),
            format!(
                "bounds {:?}: a 3D world (boxes, spheres) needs [xmin, ymin, zmin, xmax, ymax, zmax]",
                world.bounds
            ),
        ));
    };
    ctx.refuse(
        "world",
        &[
            ("rects", !world.rects.is_empty()),
            ("circles", !world.circles.is_empty()),
            ("polygons", !world.polygons.is_empty()),
        ],
        "2D obstacles; a 3D world takes `boxes` and `spheres`",
    )?;
    ctx.refuse(
        "world",
        &[("moving", !world.moving.is_empty())],
        "moving obstacles are only used by the reactive planners in 2D disc-robot scenarios",
    )?;
    ctx.refuse_arm(false, "describes a planar arm; give `links` (and a 2D world) too")?;
    ctx.refuse_target("a 3D world")?;
    let radius = ctx.radius()?;
    let mut b = World3::builder(bounds);
    for x in &world.boxes {
        b = b.cuboid([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
    }
    for s in &world.spheres {
        b = b.sphere([s[0], s[1], s[2]], s[3]);
    }
    let built = b.build().map_err(|e| {
        let message = e.to_string();
        let key = if message.contains("sphere") {
            "spheres"
        } else if message.contains("bounds") {
            "bounds"
        } else {
            "boxes"
        };
        ctx.error(ctx.at.key("world", key), format!("world: {e} (obstacles are counted boxes first, then spheres)"))
    })?;
    let mut queries = Vec::with_capacity(ctx.spec.queries.len());
    for (qi, q) in ctx.spec.queries.iter().enumerate() {
        let point = |what: &str, v: &[f64]| -> Result<[f64; 3], FacadeError> {
            let line = ctx.at.query(qi, what);
            let Ok(p) = <[f64; 3]>::try_from(v) else {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} must be a point [x, y, z]")));
            };
            if !p.iter().all(|c| c.is_finite()) {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} is not finite")));
            }
            if !built.in_bounds(p) {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} is outside the bounds {bounds:?}")));
            }
            if !built.point_valid(p, radius) {
                return Err(ctx.error(
                    line,
                    format!("query {qi}: {what} {v:?} is within the robot radius {radius} of an obstacle"),
                ));
            }
            Ok(p)
        };
        let (start, goal) = (point("start", &q.start)?, point("goal", &q.goal)?);
        queries.push(ContinuousQuery { start, goal, goal_tolerance: ctx.tolerance(qi)? });
    }
    if queries.is_empty() {
        return Err(ctx.no_queries());
    }
    Ok(SphereScenario { world: built, radius, queries })
}
