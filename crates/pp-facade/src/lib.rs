#![doc = include_str!("../../../README.md")]
//!
//! # The facade
//!
//! `pp-facade` holds no algorithm. It names the workspace's crates under short module
//! names so a user can depend on one crate:
//!
//! | module | crate | what |
//! |---|---|---|
//! | [`grid`] | `pp-grid` | 2D/3D occupancy grids, map formats, inflation, line of sight |
//! | [`search`] | `pp-graph-search` | BFS, DFS, Dijkstra, A*, bidirectional A*, greedy, ... |
//! | [`geometry`] | `pp-geometry` | continuous worlds, disc robots, arms, visibility graphs |
//! | [`sampling`] | `pp-sampling` | RRT, RRT*, RRT-Connect, Informed RRT*, BIT* |
//! | [`reactive`] | `pp-reactive` | potential fields, navigation functions |
//!
//! and it holds what ties them together: [`Scenario`] (a TOML file of any space: 2D grid,
//! voxel grid, continuous 2D and 3D, planar arm; see `docs/scenarios.md`), the planner
//! registry ([`planners`], [`planner`]: names, parameters, the spaces each takes) and
//! [`run`], which runs any registered planner on any scenario it applies to and returns one
//! [`Report`].
//!
//! ```
//! let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/wall3d.toml"));
//! let scenario = pp_facade::Scenario::load(path).unwrap();
//! assert_eq!(scenario.space.kind(), "continuous-3d");
//! let report = pp_facade::run(&scenario, 0, "rrt-connect", &Default::default()).unwrap();
//! assert!(report.solved && report.path[0] == [1.0, 3.0, 3.0]);
//! ```

pub use pp_geometry as geometry;
pub use pp_graph_search as search;
pub use pp_grid as grid;
pub use pp_reactive as reactive;
pub use pp_sampling as sampling;

mod error;
mod locate;
mod registry;
mod report;
mod scenario;

pub use error::FacadeError;
pub use registry::ARM_RESOLUTION;
pub use registry::{ParamDoc, PlannerInfo, RunOptions, SpaceKind, check_params, planner, planners, run};
pub use report::{Exploration, PathFrame, Report};
pub use scenario::{
    ArmQuery, ArmScenario, CarQuery, CarScenario, CarWorld, ContinuousQuery, ContinuousScenario, Frame, GridScenario,
    MapSpec, MovingSpec, QuerySpec, RobotSpec, Scenario, ScenarioFile, Space, SphereScenario, TargetSpec,
    VoxelScenario, WorldSpec,
};
