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
pub mod ros;
pub mod voxel;

pub use error::GridError;
pub use grid2::{Cell2, Grid2};
pub use grid3::{Cell3, Grid3};
pub use limits::GridLimits;
pub use movement::{Connectivity2, Connectivity3, Movement2, Movement3, SQRT_3};
