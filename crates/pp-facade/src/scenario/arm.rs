//! Planar-arm scenarios: an arm of 2 to 7 links among 2D obstacles, joint-space queries.

use pp_geometry::{JointLimits, PlanarArm};

use super::{ArmQuery, ArmScenario, Ctx, WorldSpec};
use crate::FacadeError;

/// The joint counts the registry runs (one monomorphised state space per count).
pub(crate) const JOINTS: std::ops::RangeInclusive<usize> = 2..=7;

pub(super) fn load(world: &WorldSpec, ctx: &Ctx<'_>) -> Result<ArmScenario, FacadeError> {
    let Ok(bounds) = <[f64; 4]>::try_from(&world.bounds[..]) else {
        return Err(ctx.error(
            ctx.at.key("world", "bounds"),
            format!("bounds {:?}: an arm's world needs [xmin, ymin, xmax, ymax]", world.bounds),
        ));
    };
    ctx.refuse(
        "world",
        &[("boxes", !world.boxes.is_empty()), ("spheres", !world.spheres.is_empty())],
        "3D obstacles; a planar arm moves among 2D ones",
    )?;
    ctx.refuse(
        "world",
        &[("moving", !world.moving.is_empty())],
        "moving obstacles are only used by the reactive planners in 2D disc-robot scenarios",
    )?;
    ctx.refuse_target("an arm's joint space")?;
    let r = &ctx.spec.robot;
    if r.radius != 0.0 {
        return Err(ctx.error(
            ctx.at.key("robot", "radius"),
            format!("`radius` ({}) is a disc robot's; an arm's links have `link_radius`", r.radius),
        ));
    }
    let links = r.links.clone().unwrap_or_default();
    if !JOINTS.contains(&links.len()) {
        return Err(ctx.error(
            ctx.at.key("robot", "links"),
            format!("{} links: arms of {} to {} links are planned", links.len(), JOINTS.start(), JOINTS.end()),
        ));
    }
    let limits = r.joint_limits.unwrap_or([-std::f64::consts::PI, std::f64::consts::PI]);
    if limits.iter().any(|l| l.is_nan()) || limits[0] >= limits[1] {
        return Err(ctx.error(
            ctx.at.key("robot", "joint_limits"),
            format!("joint_limits {limits:?}: expected [lo, hi] with lo < hi"),
        ));
    }
    let link_radius = r.link_radius.unwrap_or(0.0);
    let arm = PlanarArm::new(
        r.base.unwrap_or([0.0, 0.0]),
        &links,
        JointLimits::All(limits),
        link_radius,
        r.self_collision.unwrap_or(false),
    )
    .map_err(|e| {
        let s = e.to_string();
        let key = if s.contains("base") {
            "base"
        } else if s.contains("radius") {
            "link_radius"
        } else if s.contains("limit") {
            "joint_limits"
        } else {
            "links"
        };
        ctx.error(ctx.at.key("robot", key), format!("robot: {e}"))
    })?;
    let built = super::world::world2(world, bounds, ctx)?;
    let n = links.len();
    let mut queries = Vec::with_capacity(ctx.spec.queries.len());
    for (qi, q) in ctx.spec.queries.iter().enumerate() {
        let config = |what: &str, v: &[f64]| -> Result<Vec<f64>, FacadeError> {
            let line = ctx.at.query(qi, what);
            if v.len() != n {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} must give {n} joint angles (radians)")));
            }
            if !v.iter().all(|c| c.is_finite()) {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} is not finite")));
            }
            if !arm.within_limits(v) {
                return Err(ctx.error(line, format!("query {qi}: {what} {v:?} is outside the joint limits {limits:?}")));
            }
            if !arm.config_valid(&built, v) {
                return Err(ctx.error(
                    line,
                    format!(
                        "query {qi}: {what} {v:?} collides (a link within link_radius {link_radius} of an obstacle{})",
                        if arm.self_collision() { ", or of another link" } else { "" }
                    ),
                ));
            }
            Ok(v.to_vec())
        };
        let (start, goal) = (config("start", &q.start)?, config("goal", &q.goal)?);
        queries.push(ArmQuery { start, goal, goal_tolerance: ctx.tolerance(qi)? });
    }
    if queries.is_empty() {
        return Err(ctx.no_queries());
    }
    Ok(ArmScenario { arm, world: built, queries })
}
