//! Exact Euclidean distance transforms, obstacle inflation and a Nav2-style cost gradient.
//!
//! The distance transform gives every cell the Euclidean distance, in cells, from its
//! centre to the centre of the nearest blocked cell. It is the squared-distance algorithm
//! of Felzenszwalb & Huttenlocher ("Distance Transforms of Sampled Functions", Theory of
//! Computing 8, 2012): a scan along each row for the nearest blocked cell, then one pass per
//! further axis computing for every line of cells the lower envelope of the parabolas
//! `(q − p)² + f(p)` in linear time (with the integer breakpoints of Meijster et al. 2000).
//! Integer squared distances and integer breakpoints make the result exact, not
//! approximate. The strided passes gather 32 lines at a time to stay cache friendly.
//!
//! ```text
//! D²(x, y) = min over blocked (bx, by) of (x − bx)² + (y − by)²       (no blocked cell: ∞)
//! inflate(grid, r):   cell blocked  ⇔  √D² ≤ r                       (r = 0: the grid itself)
//! ```
//!
//! The grid border is not an obstacle: only blocked cells inflate (as Nav2's inflation
//! layer, which inflates lethal cells only).
//!
//! # Complexity
//! O(n · d) time for n cells in d dimensions, O(n) extra memory (one `u64` per cell).
//!
//! ```
//! use pp_grid::inflate::{distance_transform, inflate};
//! use pp_grid::{Cell2, Grid2};
//! let g = Grid2::from_ascii(".....\n..#..\n.....\n").unwrap();
//! let d = distance_transform(&g);
//! assert_eq!(d[g.index(Cell2::new(0, 0))], 5f64.sqrt());
//! let fat = inflate(&g, 1.0).unwrap();
//! assert_eq!(fat.to_ascii(), "..#..\n.###.\n..#..\n");
//! ```

use crate::{Grid2, Grid3, GridError};

/// The squared distance of a cell with no blocked cell anywhere in the grid.
pub const NO_OBSTACLE: u64 = u64::MAX;

/// Lower envelope of parabolas along one line (Felzenszwalb & Huttenlocher's DT(f), in
/// the integer form of Meijster, Roerdink & Hesselink, "A general algorithm for computing
/// distance transforms in linear time", 2000).
///
/// `f[q]` is the squared distance found so far at position `q` ([`NO_OBSTACLE`] = none);
/// on return `f[q] = min_p (q − p)² + f[p]`. The breakpoint between parabolas `i < u` is
/// `⌊((u² − i²) + f[u] − f[i]) / (2(u − i))⌋`, computed in `i128`, so the result is exact
/// whenever the squared distances fit in `u64` (always under [`crate::GridLimits::DEFAULT`];
/// beyond that they saturate rather than panic). `apex`, `start` and `g` are scratch.
fn envelope_1d(f: &mut [u64], apex: &mut Vec<usize>, start: &mut Vec<usize>, g: &mut Vec<u64>) {
    g.clear();
    g.extend_from_slice(f);
    apex.clear();
    start.clear();
    let m = f.len();
    let val = |g: &[u64], x: usize, i: usize| -> u64 { (x.abs_diff(i) as u64).saturating_pow(2).saturating_add(g[i]) };
    for u in 0..m {
        if g[u] == NO_OBSTACLE {
            continue;
        }
        loop {
            let (Some(&sq), Some(&tq)) = (apex.last(), start.last()) else {
                apex.push(u);
                start.push(0);
                break;
            };
            if val(g, tq, u) < val(g, tq, sq) {
                // u is lower where sq's interval starts: sq is hidden.
                apex.pop();
                start.pop();
                continue;
            }
            let (i, ui) = (sq as i128, u as i128);
            let num = ui * ui - i * i + i128::from(g[u]) - i128::from(g[sq]);
            // Where u becomes strictly lower than sq; > tq ≥ 0 since u is not lower at tq.
            let w = num.div_euclid(2 * (ui - i)) + 1;
            if w < m as i128 {
                apex.push(u);
                start.push(w as usize);
            }
            break;
        }
    }
    let Some(mut k) = apex.len().checked_sub(1) else {
        return; // no finite value on this line: it stays NO_OBSTACLE
    };
    for x in (0..m).rev() {
        f[x] = val(g, x, apex[k]);
        if x == start[k] && 0 < k {
            k -= 1;
        }
    }
}

/// First pass of a binary image along contiguous rows: squared distance to the nearest
/// blocked cell in the same row.
fn row_pass(values: &mut [u64], width: usize) {
    for row in values.chunks_mut(width) {
        let mut last: Option<usize> = None;
        for (x, v) in row.iter_mut().enumerate() {
            if *v == 0 {
                last = Some(x);
            } else if let Some(b) = last {
                *v = ((x - b) as u64).saturating_pow(2);
            }
        }
        let mut next: Option<usize> = None;
        for (x, v) in row.iter_mut().enumerate().rev() {
            if *v == 0 {
                next = Some(x);
            } else if let Some(b) = next {
                *v = (*v).min(((b - x) as u64).saturating_pow(2));
            }
        }
    }
}

/// Lines gathered at once on the strided axes (cache blocking).
const BLOCK: usize = 32;

/// Exact squared EDT of a binary row-major array (0 = blocked, [`NO_OBSTACLE`] = free),
/// axis 0 fastest: a row scan, then the parabola envelope along every further axis.
fn transform_axes(values: &mut [u64], dims: &[usize]) {
    row_pass(values, dims[0]);
    let (mut apex, mut start, mut g) = (Vec::new(), Vec::new(), Vec::new());
    let mut lines = Vec::new();
    let mut stride = dims[0];
    for &n in &dims[1..] {
        let block = stride * n;
        for outer in (0..values.len()).step_by(block) {
            for inner0 in (0..stride).step_by(BLOCK) {
                let width = BLOCK.min(stride - inner0);
                lines.clear();
                lines.resize(width * n, 0);
                for i in 0..n {
                    let src = &values[outer + i * stride + inner0..][..width];
                    for (b, &v) in src.iter().enumerate() {
                        lines[b * n + i] = v;
                    }
                }
                for line in lines.chunks_mut(n) {
                    envelope_1d(line, &mut apex, &mut start, &mut g);
                }
                for i in 0..n {
                    let dst = &mut values[outer + i * stride + inner0..][..width];
                    for (b, v) in dst.iter_mut().enumerate() {
                        *v = lines[b * n + i];
                    }
                }
            }
        }
        stride = block;
    }
}

/// Squared Euclidean distance, in cells², from each cell to the nearest blocked cell
/// (row-major like [`Grid2::index`]; 0 on blocked cells, [`NO_OBSTACLE`] when the grid has
/// no blocked cell). Exact integers.
///
/// # Complexity
/// O(width · height).
///
/// ```
/// use pp_grid::inflate::{squared_distance_transform, NO_OBSTACLE};
/// use pp_grid::Grid2;
/// let g = Grid2::from_ascii("#...\n....\n").unwrap();
/// assert_eq!(squared_distance_transform(&g), [0, 1, 4, 9, 1, 2, 5, 10]);
/// assert_eq!(squared_distance_transform(&Grid2::new(2, 1).unwrap()), [NO_OBSTACLE; 2]);
/// ```
#[must_use]
pub fn squared_distance_transform(grid: &Grid2) -> Vec<u64> {
    let mut d: Vec<u64> = (0..grid.n_cells()).map(|i| if grid.is_blocked_index(i) { 0 } else { NO_OBSTACLE }).collect();
    transform_axes(&mut d, &[grid.width() as usize, grid.height() as usize]);
    d
}

/// Squared Euclidean distance, in voxels², from each voxel to the nearest blocked voxel
/// (indexed like [`Grid3::index`]); see [`squared_distance_transform`].
///
/// ```
/// use pp_grid::inflate::squared_distance_transform3;
/// use pp_grid::{Cell3, Grid3};
/// let mut g = Grid3::new(3, 3, 3).unwrap();
/// g.set_blocked(Cell3::new(0, 0, 0), true);
/// assert_eq!(squared_distance_transform3(&g)[g.index(Cell3::new(2, 2, 2))], 12);
/// ```
#[must_use]
pub fn squared_distance_transform3(grid: &Grid3) -> Vec<u64> {
    let mut d: Vec<u64> = (0..grid.n_cells()).map(|i| if grid.is_blocked_index(i) { 0 } else { NO_OBSTACLE }).collect();
    let [x, y, z] = grid.dims();
    transform_axes(&mut d, &[x as usize, y as usize, z as usize]);
    d
}

fn root(d2: u64) -> f64 {
    if d2 == NO_OBSTACLE { f64::INFINITY } else { (d2 as f64).sqrt() }
}

/// Euclidean distance, in cells, from each cell centre to the nearest blocked cell centre
/// (row-major; 0 on blocked cells, `f64::INFINITY` when nothing is blocked). The square
/// root of the exact [`squared_distance_transform`].
///
/// ```
/// use pp_grid::inflate::distance_transform;
/// use pp_grid::Grid2;
/// let g = Grid2::from_ascii("#..\n...\n").unwrap();
/// assert_eq!(distance_transform(&g)[5], 5f64.sqrt());
/// ```
#[must_use]
pub fn distance_transform(grid: &Grid2) -> Vec<f64> {
    squared_distance_transform(grid).into_iter().map(root).collect()
}

/// Euclidean distance, in voxels, to the nearest blocked voxel; see [`distance_transform`].
///
/// ```
/// use pp_grid::inflate::distance_transform3;
/// use pp_grid::Grid3;
/// assert!(distance_transform3(&Grid3::new(2, 2, 2).unwrap()).iter().all(|d| d.is_infinite()));
/// ```
#[must_use]
pub fn distance_transform3(grid: &Grid3) -> Vec<f64> {
    squared_distance_transform3(grid).into_iter().map(root).collect()
}

fn check_radius(name: &'static str, value: f64) -> Result<(), GridError> {
    if value.is_finite() && 0.0 <= value {
        Ok(())
    } else {
        Err(GridError::BadParameter { name, value, expected: "a finite number >= 0" })
    }
}

/// Inflates obstacles by a robot radius: the result blocks every cell whose centre lies
/// within `radius_cells` of a blocked cell's centre (`distance <= radius_cells`, distance
/// as [`distance_transform`]). Costs are kept. A robot of radius `r` metres on a map of
/// `resolution` metres per cell uses `radius_cells = r / resolution`.
///
/// # Errors
/// [`GridError::BadParameter`] when `radius_cells` is negative or not finite.
///
/// # Complexity
/// O(width · height), independent of the radius and the number of obstacles.
///
/// ```
/// use pp_grid::inflate::inflate;
/// use pp_grid::Grid2;
/// let g = Grid2::from_ascii("....\n.#..\n....\n....\n").unwrap();
/// // √2 reaches the diagonal neighbours, not the cells two steps away.
/// assert_eq!(inflate(&g, std::f64::consts::SQRT_2).unwrap().to_ascii(), "###.\n###.\n###.\n....\n");
/// assert!(inflate(&g, -1.0).is_err());
/// ```
pub fn inflate(grid: &Grid2, radius_cells: f64) -> Result<Grid2, GridError> {
    check_radius("radius_cells", radius_cells)?;
    let d2 = squared_distance_transform(grid);
    let mut out = grid.clone();
    for (i, &d) in d2.iter().enumerate() {
        if root(d) <= radius_cells {
            out.set_blocked_index(i, true);
        }
    }
    Ok(out)
}

/// Inflates the blocked voxels of a [`Grid3`] by `radius_cells`, with the rule of
/// [`inflate`].
///
/// # Errors
/// [`GridError::BadParameter`] when `radius_cells` is negative or not finite.
///
/// ```
/// use pp_grid::inflate::inflate3;
/// use pp_grid::{Cell3, Grid3};
/// let mut g = Grid3::new(3, 3, 3).unwrap();
/// g.set_blocked(Cell3::new(1, 1, 1), true);
/// assert_eq!(inflate3(&g, 1.0).unwrap().n_blocked(), 7);
/// assert_eq!(inflate3(&g, 3f64.sqrt()).unwrap().n_blocked(), 27);
/// ```
pub fn inflate3(grid: &Grid3, radius_cells: f64) -> Result<Grid3, GridError> {
    check_radius("radius_cells", radius_cells)?;
    let d2 = squared_distance_transform3(grid);
    let mut out = grid.clone();
    for (i, &d) in d2.iter().enumerate() {
        if root(d) <= radius_cells {
            out.set_blocked_index(i, true);
        }
    }
    Ok(out)
}

/// Parameters of [`cost_gradient`], all distances in cells.
///
/// Like Nav2's inflation layer, the cost decays exponentially with the distance `d` to the
/// nearest blocked cell:
///
/// ```text
/// d ≤ inscribed_radius                       cost = max_cost
/// inscribed_radius < d ≤ inflation_radius    cost = 1 + round((max_cost − 1) · exp(−cost_scaling_factor · (d − inscribed_radius)))
/// inflation_radius < d                       cost unchanged
/// ```
///
/// clamped to `1..=max_cost`. (Nav2 defaults are 0.55 m and 1.0 / m; at 0.05 m per cell
/// that is `inflation_radius` 11 cells and `cost_scaling_factor` 0.05 per cell.)
///
/// ```
/// let p = pp_grid::inflate::CostGradient::default();
/// assert_eq!((p.inflation_radius, p.inscribed_radius, p.cost_scaling_factor, p.max_cost), (5.0, 0.0, 1.0, 50));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostGradient {
    /// Distance in cells up to which costs are raised (inclusive). Default: 5.0.
    pub inflation_radius: f64,
    /// Robot inscribed radius in cells: cells this close get `max_cost`. Default: 0.0
    /// (inflate the grid with [`inflate`] first to keep the robot out of them entirely).
    pub inscribed_radius: f64,
    /// Exponential decay rate per cell. Default: 1.0 (cost roughly halves per 0.7 cells).
    pub cost_scaling_factor: f64,
    /// Cost multiplier next to obstacles, 1..=255. Default: 50.
    pub max_cost: u8,
}

impl Default for CostGradient {
    fn default() -> Self {
        CostGradient { inflation_radius: 5.0, inscribed_radius: 0.0, cost_scaling_factor: 1.0, max_cost: 50 }
    }
}

impl CostGradient {
    /// The cost multiplier at distance `d` cells from the nearest blocked cell (`None`
    /// beyond `inflation_radius`: the cell keeps its cost).
    ///
    /// ```
    /// use pp_grid::inflate::CostGradient;
    /// let p = CostGradient::default();
    /// assert_eq!(p.cost_at(1.0), Some(1 + (49.0 * (-1.0f64).exp()).round() as u8));
    /// assert_eq!(p.cost_at(5.0), Some(1));
    /// assert_eq!(p.cost_at(5.5), None);
    /// ```
    #[must_use]
    pub fn cost_at(&self, d: f64) -> Option<u8> {
        if self.inflation_radius < d {
            return None;
        }
        if d <= self.inscribed_radius {
            return Some(self.max_cost.max(1));
        }
        let max = f64::from(self.max_cost.max(1));
        let c = 1.0 + ((max - 1.0) * (-self.cost_scaling_factor * (d - self.inscribed_radius)).exp()).round();
        Some(c.clamp(1.0, max) as u8)
    }
}

/// A copy of `grid` whose free cells within `params.inflation_radius` of a blocked cell
/// carry the cost multipliers of [`CostGradient`], so cost-aware planners keep their
/// distance from obstacles. A cell keeps its own cost when that is higher. Blocked cells
/// stay blocked.
///
/// # Errors
/// [`GridError::BadParameter`] for a negative or non-finite radius or scaling factor;
/// [`GridError::BadCost`] for `max_cost` 0.
///
/// # Complexity
/// O(width · height) (one distance transform).
///
/// ```
/// use pp_grid::inflate::{cost_gradient, CostGradient};
/// use pp_grid::{Cell2, Grid2};
/// let g = Grid2::from_ascii("#.....\n").unwrap();
/// let p = CostGradient { inflation_radius: 3.0, inscribed_radius: 1.0, cost_scaling_factor: 1.0, max_cost: 9 };
/// let c = cost_gradient(&g, &p).unwrap();
/// let costs: Vec<u8> = (1..6).map(|x| c.cost(Cell2::new(x, 0))).collect();
/// assert_eq!(costs, [9, 4, 2, 1, 1]); // d = 1 (inscribed), 2, 3, then beyond the radius
/// ```
pub fn cost_gradient(grid: &Grid2, params: &CostGradient) -> Result<Grid2, GridError> {
    check_radius("inflation_radius", params.inflation_radius)?;
    check_radius("inscribed_radius", params.inscribed_radius)?;
    check_radius("cost_scaling_factor", params.cost_scaling_factor)?;
    if params.max_cost == 0 {
        return Err(GridError::BadCost { cost: 0.0 });
    }
    let d2 = squared_distance_transform(grid);
    let mut out = grid.clone();
    for (i, &d) in d2.iter().enumerate() {
        if grid.is_blocked_index(i) {
            continue;
        }
        if let Some(c) = params.cost_at(root(d))
            && grid.cost_index(i) < c
        {
            let cell = out.cell(i);
            out.set_cost(cell, c)?;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_1d(f: &[u64]) -> Vec<u64> {
        (0..f.len())
            .map(|q| {
                (0..f.len())
                    .filter(|&p| f[p] != NO_OBSTACLE)
                    .map(|p| (q.abs_diff(p) as u64).pow(2) + f[p])
                    .min()
                    .unwrap_or(NO_OBSTACLE)
            })
            .collect()
    }

    #[test]
    fn envelope_matches_brute_force_on_patterns() {
        let cases: [&[u64]; 6] = [
            &[NO_OBSTACLE, 0, NO_OBSTACLE, NO_OBSTACLE, 0],
            &[5, 3, 9, 0, 7, 7, 7],
            &[NO_OBSTACLE; 4],
            &[0],
            &[100, NO_OBSTACLE, 100, NO_OBSTACLE, 1, 50, 2],
            &[4, 1, 0, 1, 4],
        ];
        let (mut v, mut z, mut apex) = (Vec::new(), Vec::new(), Vec::new());
        for f in cases {
            let mut g = f.to_vec();
            envelope_1d(&mut g, &mut v, &mut z, &mut apex);
            assert_eq!(g, brute_1d(f), "input {f:?}");
            // The row scan handles binary lines.
            if f.iter().all(|&x| x == 0 || x == NO_OBSTACLE) {
                let mut r = f.to_vec();
                row_pass(&mut r, f.len());
                assert_eq!(r, brute_1d(f), "row pass {f:?}");
            }
            assert_eq!(g, brute_1d(f), "input {f:?}");
        }
    }

    #[test]
    fn huge_values_stay_exact() {
        // Squared distances near 2^60 would lose precision in f64 breakpoints.
        let big = 1u64 << 60;
        let f = [big, NO_OBSTACLE, big + 1, NO_OBSTACLE, big - 3];
        let mut g = f.to_vec();
        envelope_1d(&mut g, &mut Vec::new(), &mut Vec::new(), &mut Vec::new());
        assert_eq!(g, brute_1d(&f));
    }

    #[test]
    fn bad_parameters_are_errors() {
        let g = Grid2::new(3, 3).unwrap();
        assert!(matches!(inflate(&g, f64::NAN), Err(GridError::BadParameter { name: "radius_cells", .. })));
        let p = CostGradient { cost_scaling_factor: -1.0, ..CostGradient::default() };
        assert!(matches!(cost_gradient(&g, &p), Err(GridError::BadParameter { name: "cost_scaling_factor", .. })));
        let p = CostGradient { max_cost: 0, ..CostGradient::default() };
        assert!(matches!(cost_gradient(&g, &p), Err(GridError::BadCost { .. })));
    }

    #[test]
    fn gradient_keeps_higher_existing_costs() {
        let mut g = Grid2::from_ascii("#.9\n").unwrap();
        g.set_cost(crate::Cell2::new(1, 0), 2).unwrap();
        let p = CostGradient { inflation_radius: 2.0, inscribed_radius: 0.0, cost_scaling_factor: 1.0, max_cost: 20 };
        let c = cost_gradient(&g, &p).unwrap();
        assert_eq!(c.cost(crate::Cell2::new(1, 0)), 1 + (19.0 * (-1.0f64).exp()).round() as u8);
        assert_eq!(c.cost(crate::Cell2::new(2, 0)), 9);
    }
}
