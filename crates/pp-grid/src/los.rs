//! Line of sight between cell centres on a [`Grid2`], for any-angle planners (Theta*) and
//! path smoothing.
//!
//! Cell `(x, y)` is the closed unit square `[x, x+1] × [y, y+1]` with centre
//! `(x + ½, y + ½)`. The rule is the **supercover** one:
//!
//! ```text
//! line_of_sight(a, b)  ⇔  every cell whose closed square meets the closed segment
//!                          centre(a)–centre(b) is inside the grid and free
//! ```
//!
//! Because the segment joins two cell centres it never runs along a grid line, so the
//! cells it meets are those whose interior it crosses, plus, wherever it passes exactly
//! through a grid corner, the two cells it squeezes between there. So a segment through a
//! corner is blocked if *either* cell it passes between is blocked. This is the
//! no-corner-cutting rule of [`crate::Movement2::EIGHT`] (Moving AI, GPPC) extended to any
//! angle: for 8-neighbours `a`, `b`, `line_of_sight(a, b) == grid.can_step(a, …,
//! Movement2::EIGHT)`, so a Theta* path that only uses line-of-sight shortcuts never cuts a
//! corner a grid path could not. It is stricter than the corner-vertex test of Nash et al.,
//! "Theta*: Any-Angle Path Planning on Grids" (AAAI 2007), which lets a line touch one
//! blocked cell at a corner.
//!
//! [`line_of_sight_with`] applies the corner rule of a [`crate::Movement2`]: with corner
//! cutting, a corner passage needs only one of its two side cells free.
//!
//! The traversal is exact integer arithmetic (an Amanatides–Woo walk comparing crossing
//! parameters `(2k + 1)·|dy|` against `(2j + 1)·|dx|`), so corners are detected exactly.
//!
//! # Complexity
//! O(|dx| + |dy|) per query, no allocation.
//!
//! ```
//! use pp_grid::los::line_of_sight;
//! use pp_grid::{Cell2, Grid2};
//! let g = Grid2::from_ascii("\
//! ....
//! .#..
//! ....
//! ").unwrap();
//! assert!(line_of_sight(&g, Cell2::new(0, 0), Cell2::new(3, 0)));
//! assert!(!line_of_sight(&g, Cell2::new(0, 0), Cell2::new(2, 2))); // through (1, 1)
//! assert!(!line_of_sight(&g, Cell2::new(0, 1), Cell2::new(1, 0))); // corner of (1, 1)
//! assert!(line_of_sight(&g, Cell2::new(2, 0), Cell2::new(3, 2)));
//! assert!(!line_of_sight(&g, Cell2::new(0, 2), Cell2::new(3, 1))); // through the corner (2, 2) of (1, 1)
//! ```

use crate::{Cell2, Connectivity2, Grid2, Movement2};

/// The cells met by the segment between two cell centres, in the order the segment first
/// reaches them from `a` to `b`, each once: `a` first, `b` last. Where the segment passes
/// exactly through a grid corner, the two cells beside it come before the diagonal cell,
/// the horizontal neighbour first. Made by [`supercover`].
///
/// ```
/// use pp_grid::los::supercover;
/// use pp_grid::Cell2;
/// let cells: Vec<Cell2> = supercover(Cell2::new(0, 0), Cell2::new(2, 1)).collect();
/// assert_eq!(cells, [Cell2::new(0, 0), Cell2::new(1, 0), Cell2::new(1, 1), Cell2::new(2, 1)]);
/// ```
#[derive(Debug, Clone)]
pub struct Supercover {
    x: i64,
    y: i64,
    step_x: i64,
    step_y: i64,
    n_x: i64,
    n_y: i64,
    done_x: i64,
    done_y: i64,
    queue: [(i64, i64); 3],
    queue_len: usize,
    queue_pos: usize,
    started: bool,
}

/// The cells whose closed squares meet the segment between the centres of `a` and `b`
/// (see the [module docs](crate::los)). Independent of any grid.
///
/// ```
/// use pp_grid::los::supercover;
/// use pp_grid::Cell2;
/// // A diagonal passes two grid corners and meets 3 + 2·2 cells.
/// let cells: Vec<Cell2> = supercover(Cell2::new(0, 0), Cell2::new(2, 2)).collect();
/// assert_eq!(cells.len(), 7);
/// assert_eq!(cells[1..3], [Cell2::new(1, 0), Cell2::new(0, 1)]);
/// assert_eq!(supercover(Cell2::new(4, 4), Cell2::new(4, 4)).count(), 1);
/// ```
#[must_use]
pub fn supercover(a: Cell2, b: Cell2) -> Supercover {
    let (dx, dy) = (i64::from(b.x) - i64::from(a.x), i64::from(b.y) - i64::from(a.y));
    Supercover {
        x: i64::from(a.x),
        y: i64::from(a.y),
        step_x: dx.signum(),
        step_y: dy.signum(),
        n_x: dx.abs(),
        n_y: dy.abs(),
        done_x: 0,
        done_y: 0,
        queue: [(0, 0); 3],
        queue_len: 0,
        queue_pos: 0,
        started: false,
    }
}

impl Supercover {
    /// The next cell and whether it is one of the two cells the segment passes between at
    /// a grid corner (met only at that corner point).
    fn next_touch(&mut self) -> Option<(Cell2, bool)> {
        // Every cell lies in the bounding box of a and b, so the casts are lossless.
        let cell = |(x, y): (i64, i64)| Cell2::new(x as u32, y as u32);
        if self.queue_pos < self.queue_len {
            self.queue_pos += 1;
            // Queue slots 0 and 1 hold the corner's side cells, slot 2 the diagonal cell.
            return Some((cell(self.queue[self.queue_pos - 1]), self.queue_pos < 3));
        }
        if !self.started {
            self.started = true;
            return Some((cell((self.x, self.y)), false));
        }
        let more_x = self.done_x < self.n_x;
        let more_y = self.done_y < self.n_y;
        if !more_x && !more_y {
            return None;
        }
        // The k-th vertical grid line (k = 0, 1, ...) is crossed at t = (2k + 1) / (2·n_x),
        // the j-th horizontal one at t = (2j + 1) / (2·n_y): compare cross-multiplied.
        let order = if more_x && more_y {
            ((2 * self.done_x + 1) * self.n_y).cmp(&((2 * self.done_y + 1) * self.n_x))
        } else if more_x {
            std::cmp::Ordering::Less
        } else {
            std::cmp::Ordering::Greater
        };
        match order {
            std::cmp::Ordering::Less => {
                self.x += self.step_x;
                self.done_x += 1;
            }
            std::cmp::Ordering::Greater => {
                self.y += self.step_y;
                self.done_y += 1;
            }
            std::cmp::Ordering::Equal => {
                self.queue = [
                    (self.x + self.step_x, self.y),
                    (self.x, self.y + self.step_y),
                    (self.x + self.step_x, self.y + self.step_y),
                ];
                self.x += self.step_x;
                self.y += self.step_y;
                self.done_x += 1;
                self.done_y += 1;
                self.queue_len = 3;
                self.queue_pos = 1;
                return Some((cell(self.queue[0]), true));
            }
        }
        Some((cell((self.x, self.y)), false))
    }
}

impl Iterator for Supercover {
    type Item = Cell2;

    fn next(&mut self) -> Option<Cell2> {
        self.next_touch().map(|(c, _)| c)
    }
}

impl std::iter::FusedIterator for Supercover {}

/// Whether the straight segment between the centres of `a` and `b` meets only free cells
/// of `grid` (the supercover rule of the [module docs](crate::los)). A cell outside the
/// grid counts as blocked, so `a` or `b` outside gives `false`; `a == b` gives whether `a`
/// is free.
///
/// # Complexity
/// O(|b.x − a.x| + |b.y − a.y|), stopping at the first blocked cell.
///
/// ```
/// use pp_grid::los::line_of_sight;
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let g = Grid2::from_ascii("..\n#.\n").unwrap();
/// let (a, b) = (Cell2::new(0, 0), Cell2::new(1, 1));
/// assert_eq!(line_of_sight(&g, a, b), g.can_step(a, 1, 1, Movement2::EIGHT));
/// assert!(!line_of_sight(&g, a, Cell2::new(5, 0)));
/// ```
#[must_use]
pub fn line_of_sight(grid: &Grid2, a: Cell2, b: Cell2) -> bool {
    let inside = |c: Cell2| c.x < grid.width() && c.y < grid.height();
    inside(a) && inside(b) && supercover(a, b).all(|c| !grid.is_blocked(c))
}

/// Line of sight under a movement model's corner rule.
///
/// * `corner_cutting == false` (and [`crate::Connectivity2::Four`]): exactly
///   [`line_of_sight`], the supercover rule.
/// * `corner_cutting == true`: every cell whose interior the segment crosses must be free,
///   and where it passes exactly through a grid corner, *at least one* of the two cells it
///   passes between must be free (it may graze one blocked cell's corner, never squeeze
///   between two), the rule of [`crate::Movement2::EIGHT_CUTTING`] extended to any angle.
///
/// For 8-neighbours `a`, `b` and an 8-connected `movement` this equals
/// `!grid.is_blocked(a) && grid.can_step(a, dx, dy, movement)`.
///
/// ```
/// use pp_grid::los::line_of_sight_with;
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let g = Grid2::from_ascii("..\n#.\n").unwrap();
/// let (a, b) = (Cell2::new(0, 0), Cell2::new(1, 1));
/// assert!(!line_of_sight_with(&g, a, b, Movement2::EIGHT));
/// assert!(line_of_sight_with(&g, a, b, Movement2::EIGHT_CUTTING));
/// let squeeze = Grid2::from_ascii(".#\n#.\n").unwrap();
/// assert!(!line_of_sight_with(&squeeze, a, b, Movement2::EIGHT_CUTTING));
/// ```
#[must_use]
pub fn line_of_sight_with(grid: &Grid2, a: Cell2, b: Cell2, movement: Movement2) -> bool {
    if !movement.corner_cutting || movement.connectivity == Connectivity2::Four {
        return line_of_sight(grid, a, b);
    }
    let inside = |c: Cell2| c.x < grid.width() && c.y < grid.height();
    if !inside(a) || !inside(b) {
        return false;
    }
    let mut walk = supercover(a, b);
    while let Some((c, beside_corner)) = walk.next_touch() {
        if !beside_corner {
            if grid.is_blocked(c) {
                return false;
            }
            continue;
        }
        // Side cells come in pairs: this one and the next.
        let Some((other, _)) = walk.next_touch() else { break };
        if grid.is_blocked(c) && grid.is_blocked(other) {
            return false;
        }
    }
    true
}

/// The first blocked cell met going from `a` to `b` (in [`supercover`] order), or `None`
/// when [`line_of_sight`] holds. Cells outside the grid are not reported: this returns
/// `None` for endpoints outside the grid only when no inside cell is blocked, so check
/// bounds first.
///
/// ```
/// use pp_grid::los::first_blocked;
/// use pp_grid::{Cell2, Grid2};
/// let g = Grid2::from_ascii("...#.#\n").unwrap();
/// assert_eq!(first_blocked(&g, Cell2::new(0, 0), Cell2::new(5, 0)), Some(Cell2::new(3, 0)));
/// assert_eq!(first_blocked(&g, Cell2::new(0, 0), Cell2::new(2, 0)), None);
/// ```
#[must_use]
pub fn first_blocked(grid: &Grid2, a: Cell2, b: Cell2) -> Option<Cell2> {
    supercover(a, b).find(|c| c.x < grid.width() && c.y < grid.height() && grid.is_blocked(*c))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(a: (u32, u32), b: (u32, u32)) -> Vec<(u32, u32)> {
        supercover(Cell2::new(a.0, a.1), Cell2::new(b.0, b.1)).map(|c| (c.x, c.y)).collect()
    }

    #[test]
    fn axis_lines_and_reversal() {
        assert_eq!(cells((3, 1), (0, 1)), [(3, 1), (2, 1), (1, 1), (0, 1)]);
        assert_eq!(cells((0, 2), (0, 0)), [(0, 2), (0, 1), (0, 0)]);
        let mut fwd = cells((1, 5), (6, 2));
        let mut back = cells((6, 2), (1, 5));
        fwd.sort_unstable();
        back.sort_unstable();
        assert_eq!(fwd, back);
    }

    #[test]
    fn shallow_line_crosses_a_corner_in_the_middle() {
        // (0,0) → (4,2): a corner needs (2k+1)·2 == (2j+1)·4, impossible (odd vs even multiples).
        let c = cells((0, 0), (4, 2));
        assert_eq!(c, [(0, 0), (1, 0), (1, 1), (2, 1), (3, 1), (3, 2), (4, 2)]);
        // (0,0) → (3,1): crosses x = 2 at y = 1 exactly: the corner (2, 1).
        let c = cells((0, 0), (3, 1));
        assert_eq!(c, [(0, 0), (1, 0), (2, 0), (1, 1), (2, 1), (3, 1)]);
    }

    #[test]
    fn blocked_endpoint_has_no_sight() {
        let g = Grid2::from_ascii("#.\n").unwrap();
        assert!(!line_of_sight(&g, Cell2::new(0, 0), Cell2::new(0, 0)));
        assert!(line_of_sight(&g, Cell2::new(1, 0), Cell2::new(1, 0)));
    }
}
