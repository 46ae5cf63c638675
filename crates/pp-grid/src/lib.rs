//! Discrete maps for path planning: 2D occupancy grids ([`Grid2`]) and 3D voxel grids
//! ([`Grid3`]), their movement models, file formats, inflation and line of sight.
//!
//! Conventions (those of the Moving AI benchmarks): `x` is the column, `y` the row,
//! `(0, 0)` the top-left cell; 8-connected movement with diagonal length √2 and no corner
//! cutting by default.
//!
//! ```
//! use pp_grid::{Cell2, Grid2, Movement2};
//! let g = Grid2::from_ascii("\
//! ....
//! .##.
//! ....
//! ").unwrap();
//! assert!(g.is_blocked(Cell2::new(1, 1)));
//! let mut steps = 0;
//! g.for_each_neighbor(g.index(Cell2::new(0, 0)), Movement2::EIGHT, |_, _| steps += 1);
//! assert_eq!(steps, 2); // right and down; the diagonal would cut the corner of (1, 1)
//! ```
//!
//! # Modules
//!
//! | module | what |
//! |---|---|
//! | [`Grid2`], [`Grid3`] (crate root) | occupancy bits plus optional per-cell cost multipliers 1..=255 |
//! | [`Movement2`], [`Movement3`] (crate root) | connectivity and corner-cutting rule, step lengths |
//! | [`GridLimits`], [`GridError`] (crate root) | cell, file-length and row limits checked before allocation; the error type |
//! | [`find_files`] (crate root) | a folder walk that follows links but never loops |
//! | [`ascii`] | a small text format for tests and docs (`Grid2::from_ascii`, `Grid2::to_ascii`) |
//! | [`movingai`] | Moving AI `.map` and `.map.scen` readers/writers, scenario tolerances and checks |
//! | [`voxel`] | Moving AI `.3dmap` and `.3dscen` readers/writers |
//! | [`ros`] | ROS `map_server` maps: YAML + PGM or PNG, bare images, unknown masks, world ↔ cell conversion |
//! | [`inflate`] | exact linear-time Euclidean distance transform, inflation, Nav2-style cost gradient |
//! | [`los`] | exact supercover line of sight between cell centres (Theta*, smoothing) |
//! | [`blocked_rects`] (crate root) | blocked cells as disjoint rectangles (continuous planners on grid maps) |
//!
//! Every reader takes a `&Path` (`read_*`) or text plus a file name for messages
//! (`parse_*`); every malformed input is a [`GridError`] naming file, line and what was
//! expected, and no input panics.

pub mod ascii;
mod bits;
mod error;
mod files;
mod grid2;
mod grid3;
pub mod inflate;
mod limits;
pub mod los;
mod movement;
pub mod movingai;
mod rects;
pub mod ros;
pub mod voxel;

pub use error::GridError;
pub use files::{MAX_WALK_DEPTH, find_files};
pub use grid2::{Cell2, Grid2};
pub use grid3::{Cell3, Grid3};
pub use inflate::{CostGradient, cost_gradient, distance_transform, squared_distance_transform};
pub use limits::GridLimits;
pub use los::{Supercover, line_of_sight, line_of_sight_with, supercover};
pub use movement::{Connectivity2, Connectivity3, Movement2, Movement3, SQRT_3};
pub use movingai::{ScenRow, Terrain, TerrainMap};
pub use rects::blocked_rects;
pub use ros::{ImageChannels, MapImage, Pgm, RosMap, RosMapInfo, RosMapMode, RosMapYaml, RosReadOptions};
pub use voxel::{Scen3Row, VoxelScen};
