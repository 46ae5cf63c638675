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

pub use pp_geometry as geometry;
pub use pp_graph_search as search;
pub use pp_grid as grid;
pub use pp_reactive as reactive;
pub use pp_sampling as sampling;

mod error;
mod registry;
mod report;
mod scenario;

pub use error::FacadeError;
pub use registry::{ParamDoc, PlannerInfo, RunOptions, SpaceKind, planner, planners, run};
pub use report::{Exploration, PathFrame, Report};
pub use scenario::{
    ContinuousQuery, ContinuousScenario, GridScenario, MapSpec, MovingSpec, QuerySpec, RobotSpec, Scenario,
    ScenarioFile, Space, WorldSpec,
};
