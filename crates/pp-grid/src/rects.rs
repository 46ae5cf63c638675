//! Blocked cells as rectangles, for planners of continuous space run on a grid map.

use crate::Grid2;

/// Covers the blocked cells of a grid with disjoint axis-aligned rectangles
/// `[x0, y0, x1, y1]` (cells `x0..x1` × `y0..y1`, half-open), merging each row's runs of
/// blocked cells with identical runs of the rows below. The union is exactly the blocked
/// cells; the count is at most the number of runs.
///
/// # Complexity
/// O(cells).
///
/// # Examples
/// ```
/// use pp_grid::{Grid2, blocked_rects};
/// let g = Grid2::from_ascii("##..\n##.#\n...#\n").unwrap();
/// assert_eq!(blocked_rects(&g), vec![[0, 0, 2, 2], [3, 1, 4, 3]]);
/// ```
#[must_use]
pub fn blocked_rects(grid: &Grid2) -> Vec<[u32; 4]> {
    let (w, h) = (grid.width(), grid.height());
    let mut done = Vec::new();
    // Rectangles still growing downwards, by their run (x0, x1), with their first row.
    let mut open: Vec<(u32, u32, u32)> = Vec::new();
    let mut runs: Vec<(u32, u32)> = Vec::new();
    for y in 0..h {
        runs.clear();
        let mut x = 0;
        while x < w {
            if grid.is_blocked_index(y as usize * w as usize + x as usize) {
                let x0 = x;
                while x < w && grid.is_blocked_index(y as usize * w as usize + x as usize) {
                    x += 1;
                }
                runs.push((x0, x));
            } else {
                x += 1;
            }
        }
        // Close open rectangles whose run does not continue; both lists are sorted by x0.
        let mut next_open = Vec::with_capacity(runs.len());
        let mut i = 0;
        for &(x0, x1) in &runs {
            while i < open.len() && open[i].0 < x0 {
                let (a, b, y0) = open[i];
                done.push([a, y0, b, y]);
                i += 1;
            }
            if i < open.len() && open[i].0 == x0 && open[i].1 == x1 {
                next_open.push(open[i]);
                i += 1;
            } else {
                if i < open.len() && open[i].0 == x0 {
                    let (a, b, y0) = open[i];
                    done.push([a, y0, b, y]);
                    i += 1;
                }
                next_open.push((x0, x1, y));
            }
        }
        for &(a, b, y0) in &open[i..] {
            done.push([a, y0, b, y]);
        }
        open = next_open;
    }
    for (a, b, y0) in open {
        done.push([a, y0, b, h]);
    }
    done.sort_by_key(|r| (r[1], r[0]));
    done
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn rectangles_cover_exactly_the_blocked_cells(
            w in 1u32..20, h in 1u32..20, bits in proptest::collection::vec(proptest::bool::weighted(0.4), 400)
        ) {
            let mut g = Grid2::new(w, h).unwrap();
            for (i, &b) in bits.iter().take(g.n_cells()).enumerate() {
                g.set_blocked_index(i, b);
            }
            let mut covered = vec![0u8; g.n_cells()];
            for [x0, y0, x1, y1] in blocked_rects(&g) {
                prop_assert!(x0 < x1 && y0 < y1 && x1 <= w && y1 <= h);
                for y in y0..y1 {
                    for x in x0..x1 {
                        covered[(y * w + x) as usize] += 1;
                    }
                }
            }
            for (i, &n) in covered.iter().enumerate() {
                prop_assert_eq!(n, u8::from(g.is_blocked_index(i)), "cell {}", i);
            }
        }
    }
}
