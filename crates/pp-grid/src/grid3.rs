//! The 3D voxel grid.

use crate::bits::BitSet;
use crate::{Connectivity3, GridError, GridLimits, Movement3};

/// A voxel of a [`Grid3`].
///
/// ```
/// let v = pp_grid::Cell3::new(1, 2, 3);
/// assert_eq!(v.to_string(), "(1, 2, 3)");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Cell3 {
    /// First coordinate.
    pub x: u32,
    /// Second coordinate.
    pub y: u32,
    /// Third coordinate.
    pub z: u32,
}

impl Cell3 {
    /// The voxel at `(x, y, z)`.
    #[must_use]
    pub const fn new(x: u32, y: u32, z: u32) -> Self {
        Cell3 { x, y, z }
    }
}

impl std::fmt::Display for Cell3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {}, {})", self.x, self.y, self.z)
    }
}

/// A 3D occupancy grid (voxels) with optional per-voxel traversal costs.
///
/// One bit per voxel, plus one byte per voxel when costs are set. Index order:
/// `index = (z · dim_y + y) · dim_x + x`.
///
/// ```
/// use pp_grid::{Cell3, Grid3};
/// let mut g = Grid3::new(4, 3, 2).unwrap();
/// g.set_blocked(Cell3::new(1, 2, 1), true);
/// assert!(g.is_blocked(Cell3::new(1, 2, 1)));
/// assert_eq!(g.cell(g.index(Cell3::new(1, 2, 1))), Cell3::new(1, 2, 1));
/// assert_eq!(g.n_cells(), 24);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Grid3 {
    dims: [u32; 3],
    blocked: BitSet,
    costs: Option<Vec<u8>>,
}

impl Grid3 {
    /// An all-free voxel grid under [`GridLimits::DEFAULT`].
    ///
    /// # Errors
    /// [`GridError::ZeroSize`] or [`GridError::TooLarge`].
    pub fn new(x: u32, y: u32, z: u32) -> Result<Self, GridError> {
        Self::with_limits(x, y, z, GridLimits::DEFAULT)
    }

    /// An all-free voxel grid, refused before allocation past `limits`.
    ///
    /// # Errors
    /// [`GridError::ZeroSize`] or [`GridError::TooLarge`].
    ///
    /// ```
    /// use pp_grid::{Grid3, GridLimits};
    /// assert!(Grid3::with_limits(100, 100, 100, GridLimits { max_cells: 1000, ..pp_grid::GridLimits::DEFAULT }).is_err());
    /// ```
    pub fn with_limits(x: u32, y: u32, z: u32, limits: GridLimits) -> Result<Self, GridError> {
        let cells = limits.check(&[u64::from(x), u64::from(y), u64::from(z)])?;
        Ok(Grid3 { dims: [x, y, z], blocked: BitSet::new(cells as usize), costs: None })
    }

    /// The dimensions `[x, y, z]`.
    #[must_use]
    pub fn dims(&self) -> [u32; 3] {
        self.dims
    }

    /// Number of voxels.
    #[must_use]
    pub fn n_cells(&self) -> usize {
        self.dims.iter().map(|&d| d as usize).product()
    }

    /// Index of a voxel.
    ///
    /// Every accessor that takes a [`Cell3`] or an index has this contract: the voxel is
    /// inside the grid (the index below [`Grid3::n_cells`]), checked in release builds too,
    /// so no voxel outside aliases another. Use [`Grid3::checked_index`],
    /// [`Grid3::cell_at`], [`Grid3::is_free_at`] or [`Grid3::check_free`] otherwise.
    ///
    /// # Panics
    /// When the voxel lies outside the grid.
    ///
    /// ```
    /// use pp_grid::{Cell3, Grid3};
    /// let g = Grid3::new(4, 3, 2).unwrap();
    /// assert_eq!(g.index(Cell3::new(1, 2, 1)), 21);
    /// assert!(std::panic::catch_unwind(|| g.index(Cell3::new(4, 0, 0))).is_err());
    /// ```
    #[inline]
    #[must_use]
    pub fn index(&self, c: Cell3) -> usize {
        assert!(
            c.x < self.dims[0] && c.y < self.dims[1] && c.z < self.dims[2],
            "voxel {c} is outside the {}×{}×{} grid",
            self.dims[0],
            self.dims[1],
            self.dims[2]
        );
        (c.z as usize * self.dims[1] as usize + c.y as usize) * self.dims[0] as usize + c.x as usize
    }

    /// Index of a voxel, `None` when it lies outside the grid.
    ///
    /// ```
    /// use pp_grid::{Cell3, Grid3};
    /// let g = Grid3::new(4, 3, 2).unwrap();
    /// assert_eq!(g.checked_index(Cell3::new(1, 2, 1)), Some(21));
    /// assert_eq!(g.checked_index(Cell3::new(1, 3, 0)), None);
    /// ```
    #[inline]
    #[must_use]
    pub fn checked_index(&self, c: Cell3) -> Option<usize> {
        (c.x < self.dims[0] && c.y < self.dims[1] && c.z < self.dims[2])
            .then(|| (c.z as usize * self.dims[1] as usize + c.y as usize) * self.dims[0] as usize + c.x as usize)
    }

    #[inline]
    fn check_index(&self, index: usize) {
        assert!(index < self.n_cells(), "voxel index {index} is outside the {:?} grid", self.dims);
    }

    /// The voxel of an index.
    ///
    /// # Panics
    /// When `index >= n_cells()`.
    #[inline]
    #[must_use]
    pub fn cell(&self, index: usize) -> Cell3 {
        self.check_index(index);
        let dx = self.dims[0] as usize;
        let dy = self.dims[1] as usize;
        Cell3 { x: (index % dx) as u32, y: ((index / dx) % dy) as u32, z: (index / (dx * dy)) as u32 }
    }

    /// Whether signed coordinates are inside the grid.
    ///
    /// ```
    /// let g = pp_grid::Grid3::new(2, 2, 2).unwrap();
    /// assert!(g.contains(1, 1, 1) && !g.contains(2, 0, 0) && !g.contains(0, -1, 0));
    /// ```
    #[inline]
    #[must_use]
    pub fn contains(&self, x: i64, y: i64, z: i64) -> bool {
        0 <= x
            && x < i64::from(self.dims[0])
            && 0 <= y
            && y < i64::from(self.dims[1])
            && 0 <= z
            && z < i64::from(self.dims[2])
    }

    /// The voxel at signed coordinates, if inside.
    #[must_use]
    pub fn cell_at(&self, x: i64, y: i64, z: i64) -> Option<Cell3> {
        self.contains(x, y, z).then(|| Cell3::new(x as u32, y as u32, z as u32))
    }

    /// Whether a voxel is blocked.
    ///
    /// # Panics
    /// When the voxel lies outside the grid.
    #[inline]
    #[must_use]
    pub fn is_blocked(&self, c: Cell3) -> bool {
        self.blocked.get(self.index(c))
    }

    /// Whether the voxel with this index is blocked.
    ///
    /// # Panics
    /// When `index >= n_cells()`.
    #[inline]
    #[must_use]
    pub fn is_blocked_index(&self, index: usize) -> bool {
        self.blocked.get(index)
    }

    /// Whether signed coordinates are inside and free; outside counts as blocked.
    #[inline]
    #[must_use]
    pub fn is_free_at(&self, x: i64, y: i64, z: i64) -> bool {
        self.contains(x, y, z) && !self.blocked.get(self.index(Cell3::new(x as u32, y as u32, z as u32)))
    }

    /// Blocks or frees a voxel.
    ///
    /// # Panics
    /// When the voxel lies outside the grid; [`Grid3::try_set_blocked`] returns an error
    /// instead.
    #[inline]
    pub fn set_blocked(&mut self, c: Cell3, blocked: bool) {
        let i = self.index(c);
        self.blocked.set(i, blocked);
    }

    /// Blocks or frees the voxel with this index.
    ///
    /// # Panics
    /// When `index >= n_cells()`.
    #[inline]
    pub fn set_blocked_index(&mut self, index: usize, blocked: bool) {
        self.blocked.set(index, blocked);
    }

    /// Blocks or frees a voxel that may lie outside the grid.
    ///
    /// # Errors
    /// [`GridError::OutOfBounds`] when it does; the grid is unchanged then.
    ///
    /// ```
    /// use pp_grid::{Cell3, Grid3};
    /// let mut g = Grid3::new(2, 2, 2).unwrap();
    /// assert!(g.try_set_blocked(Cell3::new(1, 1, 1), true).is_ok());
    /// assert!(g.try_set_blocked(Cell3::new(0, 0, 2), true).is_err());
    /// assert_eq!(g.n_blocked(), 1);
    /// ```
    pub fn try_set_blocked(&mut self, c: Cell3, blocked: bool) -> Result<(), GridError> {
        let Some(i) = self.checked_index(c) else {
            return Err(GridError::OutOfBounds {
                what: "voxel",
                cell: vec![i64::from(c.x), i64::from(c.y), i64::from(c.z)],
                dims: self.dims.iter().map(|&d| u64::from(d)).collect(),
            });
        };
        self.blocked.set(i, blocked);
        Ok(())
    }

    /// Number of blocked voxels.
    #[must_use]
    pub fn n_blocked(&self) -> usize {
        self.blocked.count_ones()
    }

    /// Whether per-voxel costs are stored.
    #[must_use]
    pub fn has_costs(&self) -> bool {
        self.costs.is_some()
    }

    /// The cost multiplier of a voxel, 1..=255 (1 without costs).
    ///
    /// # Panics
    /// When the voxel lies outside the grid.
    #[inline]
    #[must_use]
    pub fn cost(&self, c: Cell3) -> u8 {
        self.cost_index(self.index(c))
    }

    /// The cost multiplier of the voxel with this index.
    ///
    /// # Panics
    /// When `index >= n_cells()`.
    #[inline]
    #[must_use]
    pub fn cost_index(&self, index: usize) -> u8 {
        match &self.costs {
            Some(c) => c[index],
            None => {
                self.check_index(index);
                1
            }
        }
    }

    /// Sets a voxel's cost multiplier, allocating the cost layer on first use.
    ///
    /// # Panics
    /// When the voxel lies outside the grid.
    ///
    /// # Errors
    /// [`GridError::BadCost`] for 0.
    ///
    /// ```
    /// use pp_grid::{Cell3, Grid3};
    /// let mut g = Grid3::new(2, 2, 2).unwrap();
    /// g.set_cost(Cell3::new(1, 1, 1), 4).unwrap();
    /// assert_eq!(g.cost(Cell3::new(1, 1, 1)), 4);
    /// assert_eq!(g.cost(Cell3::new(0, 1, 1)), 1);
    /// ```
    pub fn set_cost(&mut self, c: Cell3, cost: u8) -> Result<(), GridError> {
        if cost == 0 {
            return Err(GridError::BadCost { cost: 0.0 });
        }
        let i = self.index(c);
        let n = self.n_cells();
        self.costs.get_or_insert_with(|| vec![1; n])[i] = cost;
        Ok(())
    }

    /// Bytes of heap memory the grid holds.
    #[must_use]
    pub fn heap_bytes(&self) -> usize {
        self.blocked.heap_bytes() + self.costs.as_ref().map_or(0, Vec::len)
    }

    /// Checks that signed coordinates are inside and free; `what` names the voxel.
    ///
    /// # Errors
    /// [`GridError::OutOfBounds`] or [`GridError::Blocked`].
    ///
    /// ```
    /// let g = pp_grid::Grid3::new(2, 2, 2).unwrap();
    /// assert!(g.check_free("start", 0, 0, 0).is_ok());
    /// assert!(g.check_free("goal", 0, 0, 2).is_err());
    /// ```
    pub fn check_free(&self, what: &'static str, x: i64, y: i64, z: i64) -> Result<Cell3, GridError> {
        let Some(c) = self.cell_at(x, y, z) else {
            return Err(GridError::OutOfBounds {
                what,
                cell: vec![x, y, z],
                dims: self.dims.iter().map(|&d| u64::from(d)).collect(),
            });
        };
        if self.is_blocked(c) {
            return Err(GridError::Blocked { what, cell: vec![x, y, z] });
        }
        Ok(c)
    }

    /// Whether the step from `from` by `(dx, dy, dz)` is legal under `movement`: the target
    /// is free and, without cutting, every voxel of the bounding box of the two is free;
    /// with cutting only the target must be free.
    ///
    /// ```
    /// use pp_grid::{Cell3, Grid3, Movement3};
    /// let mut g = Grid3::new(2, 2, 2).unwrap();
    /// g.set_blocked(Cell3::new(1, 0, 0), true);
    /// assert!(!g.can_step(Cell3::new(0, 0, 0), 1, 1, 1, Movement3::TWENTY_SIX));
    /// assert!(g.can_step(Cell3::new(0, 0, 0), 0, 1, 1, Movement3::TWENTY_SIX));
    /// ```
    #[must_use]
    pub fn can_step(&self, from: Cell3, dx: i32, dy: i32, dz: i32, movement: Movement3) -> bool {
        let order = (dx != 0) as u8 + (dy != 0) as u8 + (dz != 0) as u8;
        let allowed = match movement.connectivity {
            Connectivity3::Six => 1,
            Connectivity3::Eighteen => 2,
            Connectivity3::TwentySix => 3,
        };
        if order == 0 || allowed < order {
            return false;
        }
        let (x, y, z) = (i64::from(from.x), i64::from(from.y), i64::from(from.z));
        if !self.is_free_at(x + i64::from(dx), y + i64::from(dy), z + i64::from(dz)) {
            return false;
        }
        if movement.corner_cutting || order == 1 {
            return true;
        }
        for ox in [0, dx] {
            for oy in [0, dy] {
                for oz in [0, dz] {
                    if !self.is_free_at(x + i64::from(ox), y + i64::from(oy), z + i64::from(oz)) {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Calls `f(predecessor_index, step_cost)` for every legal step *into* the voxel with
    /// this index: the reverse of [`Grid3::for_each_neighbor`]. Step legality is symmetric
    /// (bounding-box rule), and the cost charges this voxel's multiplier, since a step costs
    /// its length times the cost of the voxel it enters.
    ///
    /// ```
    /// use pp_grid::{Cell3, Grid3, Movement3};
    /// let mut g = Grid3::new(3, 1, 1).unwrap();
    /// g.set_cost(Cell3::new(1, 0, 0), 4).unwrap();
    /// let mut into = Vec::new();
    /// g.for_each_predecessor(1, Movement3::SIX, |u, c| into.push((u, c)));
    /// into.sort_by_key(|&(u, _)| u);
    /// assert_eq!(into, vec![(0, 4.0), (2, 4.0)]);
    /// ```
    #[inline]
    pub fn for_each_predecessor(&self, index: usize, movement: Movement3, mut f: impl FnMut(usize, f64)) {
        if !self.has_costs() {
            self.for_each_neighbor(index, movement, f);
            return;
        }
        let own = f64::from(self.cost_index(index));
        let c = self.cell(index);
        self.for_each_neighbor(index, movement, |u, _| {
            let d = self.cell(u);
            let order = u8::from(d.x != c.x) + u8::from(d.y != c.y) + u8::from(d.z != c.z);
            let len = match order {
                1 => 1.0,
                2 => std::f64::consts::SQRT_2,
                _ => crate::SQRT_3,
            };
            f(u, len * own);
        });
    }

    /// Calls `f(neighbour_index, step_cost)` for every legal step out of the voxel with
    /// this index; the cost is the step length (1, √2, √3) times the neighbour's cost.
    ///
    /// ```
    /// use pp_grid::{Grid3, Movement3};
    /// let g = Grid3::new(3, 3, 3).unwrap();
    /// let mut n = 0;
    /// g.for_each_neighbor(13, Movement3::TWENTY_SIX, |_, _| n += 1);
    /// assert_eq!(n, 26);
    /// ```
    #[inline]
    pub fn for_each_neighbor(&self, index: usize, movement: Movement3, mut f: impl FnMut(usize, f64)) {
        let from = self.cell(index);
        let (x, y, z) = (i64::from(from.x), i64::from(from.y), i64::from(from.z));
        // Free flags of the 3×3×3 block around the voxel, outside = blocked.
        let mut free = [false; 27];
        for dz in -1..=1i64 {
            for dy in -1..=1i64 {
                for dx in -1..=1i64 {
                    free[((dz + 1) * 9 + (dy + 1) * 3 + (dx + 1)) as usize] = self.is_free_at(x + dx, y + dy, z + dz);
                }
            }
        }
        let at = |dx: i32, dy: i32, dz: i32| free[((dz + 1) * 9 + (dy + 1) * 3 + (dx + 1)) as usize];
        for &(dx, dy, dz, len) in movement.steps() {
            if !at(dx, dy, dz) {
                continue;
            }
            if !movement.corner_cutting {
                let mut ok = true;
                'bbox: for ox in [0, dx] {
                    for oy in [0, dy] {
                        for oz in [0, dz] {
                            if !at(ox, oy, oz) {
                                ok = false;
                                break 'bbox;
                            }
                        }
                    }
                }
                if !ok {
                    continue;
                }
            }
            let t = self.index(Cell3::new(
                (x + i64::from(dx)) as u32,
                (y + i64::from(dy)) as u32,
                (z + i64::from(dz)) as u32,
            ));
            f(t, len * f64::from(self.cost_index(t)));
        }
    }
}
