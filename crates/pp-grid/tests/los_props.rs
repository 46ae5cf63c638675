//! Line of sight against two independent checkers: dense sampling of the segment, and exact
//! clipping geometry (below).
//!
//! Dense sampling:
//!
//! The checker samples the segment between the two cell centres at N + 1 evenly spaced
//! points and reports every cell whose closed square lies within Chebyshev distance `eps`
//! of a sample. With segment length L ≥ 1:
//!
//! * no cell the segment meets is missed: every point of the segment is within
//!   h/2 = L / (2N) of a sample, and N = 4·L² + 16 makes that < 1 / (8L) < eps;
//! * no cell the segment misses is reported: such a square is at Euclidean distance
//!   ≥ 1 / (2L) from the segment (the closest approach is at a grid corner, whose distance
//!   to the line through two cell centres is |integer| / (2L)), and eps = 1 / (4L) inflates
//!   a square by at most eps·√2 ≈ 0.354 / L < 0.5 / L.
//!
//! Floating-point error (~1e-15) is far below both margins on these small grids.

mod common;

use pp_grid::los::{first_blocked, line_of_sight, line_of_sight_with, supercover};
use pp_grid::{Cell2, Grid2, Movement2};
use proptest::prelude::*;
use std::collections::BTreeSet;

fn sampled_cells(a: Cell2, b: Cell2) -> BTreeSet<(i64, i64)> {
    let (ax, ay) = (f64::from(a.x) + 0.5, f64::from(a.y) + 0.5);
    let (bx, by) = (f64::from(b.x) + 0.5, f64::from(b.y) + 0.5);
    let len = ((bx - ax).powi(2) + (by - ay).powi(2)).sqrt().max(1.0);
    let n = (4.0 * len * len) as usize + 16;
    let eps = 1.0 / (4.0 * len);
    let mut out = BTreeSet::new();
    for i in 0..=n {
        let t = i as f64 / n as f64;
        let (px, py) = (ax + t * (bx - ax), ay + t * (by - ay));
        for cx in (px - eps).floor() as i64..=(px + eps).floor() as i64 {
            for cy in (py - eps).floor() as i64..=(py + eps).floor() as i64 {
                out.insert((cx, cy));
            }
        }
    }
    out
}

fn grid_and_cells() -> impl Strategy<Value = (Grid2, Cell2, Cell2)> {
    common::grid2(16, 16).prop_flat_map(|g| {
        let (w, h) = (g.width(), g.height());
        (Just(g), (0..w, 0..h), (0..w, 0..h)).prop_map(|(g, a, b)| (g, Cell2::new(a.0, a.1), Cell2::new(b.0, b.1)))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(256)))]

    #[test]
    fn supercover_equals_dense_sampling((g, a, b) in grid_and_cells()) {
        let exact: Vec<Cell2> = supercover(a, b).collect();
        let set: BTreeSet<(i64, i64)> = exact.iter().map(|c| (i64::from(c.x), i64::from(c.y))).collect();
        prop_assert_eq!(set.len(), exact.len(), "a cell was yielded twice");
        prop_assert_eq!(&set, &sampled_cells(a, b));
        prop_assert_eq!(exact.first(), Some(&a));
        prop_assert_eq!(exact.last(), Some(&b));
        let want = exact.iter().all(|&c| !g.is_blocked(c));
        prop_assert_eq!(line_of_sight(&g, a, b), want);
        prop_assert_eq!(line_of_sight(&g, b, a), want);
        prop_assert_eq!(first_blocked(&g, a, b), exact.iter().copied().find(|&c| g.is_blocked(c)));
    }

    #[test]
    fn neighbours_agree_with_the_movement_model((g, a, _b) in grid_and_cells(), dx in -1i32..=1, dy in -1i32..=1) {
        let (tx, ty) = (i64::from(a.x) + i64::from(dx), i64::from(a.y) + i64::from(dy));
        if let Some(b) = g.cell_at(tx, ty).filter(|_| (dx, dy) != (0, 0)) {
            let step = !g.is_blocked(a) && g.can_step(a, dx, dy, Movement2::EIGHT);
            prop_assert_eq!(line_of_sight(&g, a, b), step);
        }
    }
}

/// Signed cell or grid-corner coordinates.
type Xy = (i64, i64);

/// An exact, non-walking oracle: cells whose open interior the segment crosses (Liang–Barsky
/// clipping with exact fractions) and grid corners lying exactly on the segment (integer
/// cross product), in doubled coordinates where cell centres are odd integers.
fn exact_geometry(a: Cell2, b: Cell2) -> (BTreeSet<Xy>, Vec<Xy>) {
    let (ax, ay) = (2 * i64::from(a.x) + 1, 2 * i64::from(a.y) + 1);
    let (dx, dy) = (2 * (i64::from(b.x) - i64::from(a.x)), 2 * (i64::from(b.y) - i64::from(a.y)));
    let (x0, x1) = (i64::from(a.x.min(b.x)), i64::from(a.x.max(b.x)));
    let (y0, y1) = (i64::from(a.y.min(b.y)), i64::from(a.y.max(b.y)));
    let mut interior = BTreeSet::new();
    if (dx, dy) == (0, 0) {
        interior.insert((i64::from(a.x), i64::from(a.y)));
        return (interior, Vec::new());
    }
    // t-interval (as fractions n/d, d > 0) where lo < A + t·D < hi, or None if never.
    let open = |lo: i64, hi: i64, a: i64, d: i64| -> Option<((i64, i64), (i64, i64))> {
        match d.signum() {
            0 => (lo < a && a < hi).then_some(((-1, 1), (2, 1))),
            1 => Some(((lo - a, d), (hi - a, d))),
            _ => Some(((a - hi, -d), (a - lo, -d))),
        }
    };
    let less = |p: (i64, i64), q: (i64, i64)| p.0 * q.1 < q.0 * p.1;
    let max = |p: (i64, i64), q: (i64, i64)| if less(p, q) { q } else { p };
    let min = |p: (i64, i64), q: (i64, i64)| if less(p, q) { p } else { q };
    for i in x0..=x1 {
        for j in y0..=y1 {
            let (Some((lx, ux)), Some((ly, uy))) = (open(2 * i, 2 * i + 2, ax, dx), open(2 * j, 2 * j + 2, ay, dy))
            else {
                continue;
            };
            if less(max(max((0, 1), lx), ly), min(min((1, 1), ux), uy)) {
                interior.insert((i, j));
            }
        }
    }
    let mut corners = Vec::new();
    for i in x0..=x1 + 1 {
        for j in y0..=y1 + 1 {
            let (px, py) = (2 * i - ax, 2 * j - ay);
            let dot = px * dx + py * dy;
            if px * dy == py * dx && 0 <= dot && dot <= dx * dx + dy * dy {
                corners.push((i, j));
            }
        }
    }
    (interior, corners)
}

fn around(corner: (i64, i64)) -> [(i64, i64); 4] {
    let (i, j) = corner;
    [(i - 1, j - 1), (i, j - 1), (i - 1, j), (i, j)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(256)))]

    #[test]
    fn both_corner_rules_equal_exact_geometry((g, a, b) in grid_and_cells()) {
        let (interior, corners) = exact_geometry(a, b);
        let blocked = |c: (i64, i64)| g.is_blocked(Cell2::new(c.0 as u32, c.1 as u32));
        // The supercover is the interior cells plus the four cells around each corner passed.
        let mut touched = interior.clone();
        touched.extend(corners.iter().flat_map(|&c| around(c)));
        let walked: BTreeSet<(i64, i64)> = supercover(a, b).map(|c| (i64::from(c.x), i64::from(c.y))).collect();
        prop_assert_eq!(&walked, &touched);
        let interior_free = interior.iter().all(|&c| !blocked(c));
        let no_cut = interior_free && corners.iter().all(|&k| around(k).iter().all(|&c| !blocked(c)));
        let cut = interior_free
            && corners.iter().all(|&k| {
                let sides: Vec<(i64, i64)> = around(k).into_iter().filter(|c| !interior.contains(c)).collect();
                assert_eq!(sides.len(), 2, "a corner has two side cells");
                sides.iter().any(|&c| !blocked(c))
            });
        prop_assert_eq!(line_of_sight(&g, a, b), no_cut);
        prop_assert_eq!(line_of_sight_with(&g, a, b, Movement2::EIGHT), no_cut);
        prop_assert_eq!(line_of_sight_with(&g, a, b, Movement2::FOUR), no_cut);
        prop_assert_eq!(line_of_sight_with(&g, a, b, Movement2::EIGHT_CUTTING), cut);
        prop_assert_eq!(line_of_sight_with(&g, b, a, Movement2::EIGHT_CUTTING), cut);
    }

    #[test]
    fn cutting_neighbours_agree_with_the_movement_model((g, a, _b) in grid_and_cells(), dx in -1i32..=1, dy in -1i32..=1) {
        let (tx, ty) = (i64::from(a.x) + i64::from(dx), i64::from(a.y) + i64::from(dy));
        if let Some(b) = g.cell_at(tx, ty).filter(|_| (dx, dy) != (0, 0)) {
            let step = !g.is_blocked(a) && g.can_step(a, dx, dy, Movement2::EIGHT_CUTTING);
            prop_assert_eq!(line_of_sight_with(&g, a, b, Movement2::EIGHT_CUTTING), step);
        }
    }
}

#[test]
fn outside_cells_have_no_sight() {
    let g = Grid2::new(4, 4).unwrap();
    assert!(!line_of_sight(&g, Cell2::new(0, 0), Cell2::new(4, 0)));
    assert!(!line_of_sight(&g, Cell2::new(9, 9), Cell2::new(0, 0)));
    assert!(line_of_sight(&g, Cell2::new(0, 0), Cell2::new(3, 3)));
    assert!(!line_of_sight_with(&g, Cell2::new(0, 0), Cell2::new(0, 4), Movement2::EIGHT_CUTTING));
}

#[test]
fn traversal_snapshot() {
    // The cells a steep, a shallow and a corner-crossing segment meet, drawn on a grid.
    let mut canvas = Grid2::new(12, 7).unwrap();
    for (a, b) in [((0, 0), (11, 3)), ((1, 6), (4, 0)), ((6, 6), (11, 1))] {
        for c in supercover(Cell2::new(a.0, a.1), Cell2::new(b.0, b.1)) {
            canvas.set_blocked(c, true);
        }
    }
    insta::assert_snapshot!("supercover_three_segments", canvas.to_ascii());
}
