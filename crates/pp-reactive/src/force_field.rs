//! Force-field sampling for drawing: the potential field's force on a lattice of positions,
//! as plain data (positions and vectors), so a renderer can draw arrows without knowing the
//! field.

use glam::DVec2;
use pp_geometry::World2;
use pp_grid::{Cell2, Grid2};

use crate::potential_field::{GridField, Scene};
use crate::{PotentialFieldConfig, ReactiveError, at_least_one, finite_point, non_negative};

/// The force at one position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSample {
    /// Where (world coordinates, or cell coordinates `[x, y]` on a grid).
    pub position: [f64; 2],
    /// `F_att + F_rep` there; `[0, 0]` where the robot does not fit.
    pub force: [f64; 2],
    /// Whether the robot fits there (on a grid: the cell is free after inflation).
    pub free: bool,
}

/// Forces sampled on a `columns × rows` lattice, row-major: sample `row · columns + column`.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceField {
    /// Samples per row.
    pub columns: usize,
    /// Number of rows.
    pub rows: usize,
    /// The samples, row by row (row 0 at the bounds' `ymin`, or grid row 0).
    pub samples: Vec<ForceSample>,
}

/// Samples the force of [`potential_field()`](crate::potential_field()) towards `goal` on a
/// `columns × rows` lattice of cell centres covering the world's bounds, for a robot of radius
/// `radius`.
///
/// # Errors
/// [`ReactiveError::InvalidParameter`] for a bad config, a negative radius or zero columns or
/// rows; [`ReactiveError::NonFinite`] for a NaN goal.
///
/// # Examples
/// ```
/// use pp_geometry::World2;
/// use pp_reactive::{force_field, PotentialFieldConfig};
/// let world = World2::builder([0.0, 0.0, 10.0, 10.0]).rect([4.0, 4.0], [6.0, 6.0]).build().unwrap();
/// let field = force_field(&world, [9.0, 9.0], 0.0, &PotentialFieldConfig::default(), 10, 10).unwrap();
/// assert_eq!(field.samples.len(), 100);
/// let corner = field.samples[0]; // at (0.5, 0.5): pulled towards the goal, up and right
/// assert_eq!(corner.position, [0.5, 0.5]);
/// assert!(corner.free && corner.force[0] > 0.0 && corner.force[1] > 0.0);
/// assert!(!field.samples[5 * 10 + 5].free); // (5.5, 5.5) is inside the box
/// ```
pub fn force_field(
    world: &World2,
    goal: [f64; 2],
    radius: f64,
    config: &PotentialFieldConfig,
    columns: usize,
    rows: usize,
) -> Result<ForceField, ReactiveError> {
    config.validate()?;
    non_negative("radius", radius)?;
    at_least_one("columns", columns)?;
    at_least_one("rows", rows)?;
    let goal = finite_point("goal", goal)?;
    let scene = Scene { world, moving: &[], radius };
    let b = world.bounds();
    let cell = DVec2::new((b[2] - b[0]) / columns as f64, (b[3] - b[1]) / rows as f64);
    let mut samples = Vec::with_capacity(columns * rows);
    for row in 0..rows {
        for column in 0..columns {
            let p = DVec2::new(b[0], b[1]) + (DVec2::new(column as f64, row as f64) + 0.5) * cell;
            let free = world.point_valid(p.to_array(), radius);
            let force = if free { scene.force(p, goal, 0.0, config).0 } else { DVec2::ZERO };
            samples.push(ForceSample { position: p.to_array(), force: force.to_array(), free });
        }
    }
    Ok(ForceField { columns, rows, samples })
}

/// Samples the force of [`potential_field_grid()`](crate::potential_field_grid()) at every cell
/// of `grid` (one sample per cell, `columns = width`, `rows = height`). The attraction is exact;
/// the repulsion points along the distance transform's gradient (central differences).
///
/// # Errors
/// As [`potential_field_grid()`](crate::potential_field_grid()) for the config, radius and goal.
///
/// # Examples
/// ```
/// use pp_grid::{Cell2, Grid2};
/// use pp_reactive::{force_field_grid, PotentialFieldConfig};
/// let grid = Grid2::from_ascii("....\n.#..\n....\n").unwrap();
/// let field = force_field_grid(&grid, Cell2::new(3, 2), 0.0, &PotentialFieldConfig::default()).unwrap();
/// assert_eq!((field.columns, field.rows, field.samples.len()), (4, 3, 12));
/// assert!(!field.samples[4 + 1].free);
/// let at_goal = field.samples[4 * 2 + 3].force; // no attraction there; pushed away from (1, 1)
/// assert!(at_goal[0] > 0.0 && at_goal[1] > 0.0);
/// ```
pub fn force_field_grid(
    grid: &Grid2,
    goal: Cell2,
    radius: f64,
    config: &PotentialFieldConfig,
) -> Result<ForceField, ReactiveError> {
    config.validate()?;
    let field = GridField::new(grid, goal, radius, config)?;
    let samples = (0..grid.n_cells())
        .map(|i| {
            let free = !field.robot.free.is_blocked_index(i);
            let force = if free { field.force(i) } else { DVec2::ZERO };
            ForceSample { position: field.robot.center(i).to_array(), force: force.to_array(), free }
        })
        .collect();
    Ok(ForceField { columns: grid.width() as usize, rows: grid.height() as usize, samples })
}
