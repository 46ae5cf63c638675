//! Limits on what a grid may allocate.

/// Limits checked before a grid is allocated, so a corrupt or hostile header cannot make
/// the process allocate gigabytes.
///
/// ```
/// use pp_grid::{Grid2, GridError, GridLimits};
/// let limits = GridLimits { max_cells: 100 };
/// assert!(matches!(Grid2::with_limits(11, 10, limits), Err(GridError::TooLarge { .. })));
/// assert!(Grid2::with_limits(10, 10, limits).is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridLimits {
    /// Largest number of cells (2D) or voxels (3D) a grid may have.
    /// Default: 2²⁷ = 134 217 728 (16 MiB of occupancy bits; the Moving AI `A1` voxel map
    /// has 89 M voxels).
    pub max_cells: u64,
}

impl GridLimits {
    /// The default limits.
    pub const DEFAULT: GridLimits = GridLimits { max_cells: 1 << 27 };

    /// Checks a requested size against the limit.
    ///
    /// # Errors
    /// [`crate::GridError::ZeroSize`] when a dimension is zero and
    /// [`crate::GridError::TooLarge`] past the limit.
    ///
    /// ```
    /// use pp_grid::GridLimits;
    /// assert_eq!(GridLimits::DEFAULT.check(&[3, 4]), Ok(12));
    /// assert!(GridLimits::DEFAULT.check(&[0, 4]).is_err());
    /// ```
    pub fn check(&self, dims: &[u64]) -> Result<u64, crate::GridError> {
        if dims.contains(&0) {
            return Err(crate::GridError::ZeroSize { dims: dims.to_vec() });
        }
        let mut cells: u64 = 1;
        for &d in dims {
            cells = cells.saturating_mul(d);
        }
        if self.max_cells < cells {
            return Err(crate::GridError::TooLarge { cells, limit: self.max_cells });
        }
        Ok(cells)
    }
}

impl Default for GridLimits {
    fn default() -> Self {
        Self::DEFAULT
    }
}
