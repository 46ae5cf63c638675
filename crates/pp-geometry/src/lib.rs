//! Continuous worlds for path planning: planar and spatial obstacles, disc and sphere robots,
//! a planar N-link arm, path shortcutting and visibility graphs, with exact collision queries.
//!
//! # Contents
//! - [`World2`] (rects, circles, convex and concave [`Polygon`]s; disc robot: `point_valid`,
//!   `segment_valid`, `clearance`) and [`World3`] (boxes, spheres; sphere robot), each with a
//!   parry BVH broad phase and a collision-check counter. [`VoxelWorld`]: the occupied unit
//!   cubes of a voxel map, with exact point and sphere-swept segment tests.
//! - [`PlanarArm`]: forward kinematics, capsule links, self-collision; joint-space motion
//!   certified free by clearance bounds and bisection ([`certified_motion`]:
//!   [`PlanarArm::motion_certified`], Schwarzer, Saha and Latombe 2005) or, as an explicit
//!   option, checked at a stated resolution ([`DEFAULT_RESOLUTION`] = π/100). Exact capsule
//!   clearance to every obstacle kind: [`capsule_clearance`] ([`World2::segment_distance`]).
//! - [`shortcut`]: [`shortcut_random`], [`shortcut_greedy`], [`smooth_corners`] over any
//!   `D`-dimensional state with a caller-supplied validity closure.
//! - [`visibility`]: [`VisibilityGraph`] of grown obstacles or of a [`NavMesh`] ([`mesh`]:
//!   the Iron Harvest `.mesh` / `.scen` reader). pp-graph-search implements its `Graph` trait.
//!
//! # Precision: f64 throughout
//! Planner states are `f64`, and the collision geometry is built on `parry2d-f64` /
//! `parry3d-f64` (glam `DVec2` / `DVec3`). The f32 build of parry is not good enough here: its
//! GJK intersection test is conservative by about 1e-3 at coordinates around 100, which would
//! make exact checks (a path touching an obstacle at distance `r`, a property test comparing
//! two checkers) flake. The narrow phase is this crate's own closed-form math (no iteration),
//! so results are exact up to f64 rounding (about 1e-13 at coordinates around 100).
//!
//! # Collision rule
//! A robot of radius `r` collides when its distance to an obstacle is **at most** `r`, or
//! when its centre leaves the bounds. Obstacles may overlap and stick out of the bounds.
//!
//! ```
//! use pp_geometry::World2;
//! let world = World2::builder([0.0, 0.0, 10.0, 10.0])
//!     .rect([4.0, 0.0], [6.0, 7.0])
//!     .build()
//!     .unwrap();
//! assert!(!world.segment_valid([1.0, 1.0], [9.0, 1.0], 0.5));
//! assert!(world.segment_valid([1.0, 8.0], [9.0, 8.0], 0.5));
//! ```

pub mod arm;
pub mod capsule_clearance;
pub mod certified_motion;
pub mod dubins;
mod error;
pub mod footprint;
pub mod mesh;
mod polygon;
mod primitives;
pub mod reeds_shepp;
pub mod se2;
pub mod shortcut;
mod sincos;
pub mod visibility;
pub mod voxel_world;
pub mod world2;
pub mod world3;

/// Tests' uniform numbers in `[0, 1)`: a xorshift64 stream from `seed` (nonzero), the same
/// sequence for the same seed, with no dependency on an RNG crate.
#[cfg(test)]
pub(crate) fn unit_stream(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}

pub use arm::{ArmCheckCounts, DEFAULT_RESOLUTION, JointLimits, MotionCheck, MotionVerdict, PlanarArm};
pub use certified_motion::CertifiedConfig;
pub use dubins::{DubinsWord, dubins_candidates, dubins_length, dubins_path};
pub use error::GeometryError;
pub use footprint::{
    CellGrid, DEFAULT_SWEEP_MARGIN, Footprint, FootprintSpace, GridSpace, OccupancyGrid, SweptFootprint,
};
pub use mesh::{MeshFace, MeshScenario, NavMesh, parse_mesh_scenarios, read_mesh_scenarios};
pub use polygon::Polygon;
pub use reeds_shepp::{reeds_shepp_candidates, reeds_shepp_length, reeds_shepp_path};
pub use se2::{CurveError, CurvePath, CurveSegment, Gear, Pose2, Steer, wrap_angle};
pub use shortcut::{
    ShortcutConfig, ShortcutStats, SmoothConfig, path_length, path_valid, shortcut_greedy, shortcut_random,
    smooth_corners,
};
pub use visibility::{VisibilityConfig, VisibilityGraph};
pub use voxel_world::VoxelWorld;
pub use world2::{Clearance, Obstacle2, World2, World2Builder};
pub use world3::{Clearance3, Obstacle3, World3, World3Builder};
