//! Outlines of cell regions: the boundary of every 4-connected region of cells of one class
//! as closed rectilinear loops, so a region is drawn as one solid shape (no seams where the
//! rows of separate rectangles meet under anti-aliasing).
//!
//! ```text
//! Vertices are lattice points (x, y), 0 <= x <= width, 0 <= y <= height, y down.
//! Every side of a classed cell whose neighbour has another class (or none, or lies outside
//! the grid) is a directed edge with the cell on its right (clockwise on screen): top E,
//! right S, bottom W, left N. (vertex, direction) names one side and its right-hand cell.
//! At a vertex the successor of an incoming edge is the outgoing edge that turns right,
//! else goes straight, else turns left: the right turn is the same cell's next side; no
//! right turn means the cell ahead has the same class, and so on, so the successor's cell
//! is in the same region. Each vertex has as many outgoing as incoming edges and the rule
//! pairs them one to one, so the successor map is a permutation of the edges and its
//! cycles are the loops. Preferring the right turn hugs the region at a pinch (two cells
//! meeting only at a corner), so every loop bounds one 4-connected region: its outer
//! boundary (clockwise) or a hole (anticlockwise). Filled with either fill rule, the loops
//! of a region cover exactly its cells.
//! ```
//!
//! Cost: O(width · height) time and memory.

use std::fmt::Write as _;

/// Direction bits and steps: E, S, W, N (clockwise on screen, y down).
const STEP: [(i64, i64); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];

/// Class of cells that belong to no region.
pub(crate) const NO_CLASS: u16 = u16::MAX;

/// One `d` attribute per 4-connected region of `mask` (row-major, `width * height` cells),
/// in the row-major order of each region's first cell. Each `d` holds the region's outer
/// loop and then its holes, as `M x y` followed by relative `h`/`v` runs and `z`.
pub(crate) fn region_paths(width: u32, height: u32, mask: &[bool]) -> Vec<String> {
    let class: Vec<u16> = mask.iter().map(|&m| if m { 0 } else { NO_CLASS }).collect();
    class_region_paths(width, height, &class).into_iter().map(|(_, d)| d).collect()
}

/// Like [`region_paths`] for every class at once: one `(class, d)` per 4-connected region
/// of cells of equal class (`NO_CLASS` cells belong to none), in one pass over the grid.
pub(crate) fn class_region_paths(width: u32, height: u32, class: &[u16]) -> Vec<(u16, String)> {
    let (w, h) = (width as usize, height as usize);
    debug_assert_eq!(class.len(), w * h);
    let labels = label_regions(w, h, class);
    let n_regions = labels.iter().filter(|&&l| l != u32::MAX).max().map_or(0, |&m| m as usize + 1);
    let mut paths = vec![(NO_CLASS, String::new()); n_regions];
    if n_regions == 0 {
        return paths;
    }
    for (c, l) in class.iter().zip(&labels) {
        if *l != u32::MAX {
            paths[*l as usize].0 = *c;
        }
    }
    let class_at = |x: i64, y: i64| {
        if x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < h {
            class[y as usize * w + x as usize]
        } else {
            NO_CLASS
        }
    };
    // out[v]: bit d set if an edge leaves vertex v in direction d.
    let vw = w + 1;
    let mut out = vec![0u8; vw * (h + 1)];
    for y in 0..h {
        for x in 0..w {
            let c = class[y * w + x];
            if c == NO_CLASS {
                continue;
            }
            let (xi, yi) = (x as i64, y as i64);
            if class_at(xi, yi - 1) != c {
                out[y * vw + x] |= 1; // top, E from (x, y)
            }
            if class_at(xi + 1, yi) != c {
                out[y * vw + x + 1] |= 2; // right, S from (x + 1, y)
            }
            if class_at(xi, yi + 1) != c {
                out[(y + 1) * vw + x + 1] |= 4; // bottom, W from (x + 1, y + 1)
            }
            if class_at(xi - 1, yi) != c {
                out[(y + 1) * vw + x] |= 8; // left, N from (x, y + 1)
            }
        }
    }
    let all = out.clone();
    let next_dir = |v: usize, incoming: usize| -> usize {
        let bits = all[v];
        // Right turn, straight, left turn: the first that exists is the incoming edge's
        // region's (see the module docs), also where several classes meet. One exists
        // because every vertex has as many edges out as in; `unwrap_or` is never taken.
        [(incoming + 1) % 4, incoming, (incoming + 3) % 4]
            .into_iter()
            .find(|d| bits & (1 << d) != 0)
            .unwrap_or(incoming)
    };
    for start in 0..out.len() {
        while out[start] != 0 {
            let start_dir = out[start].trailing_zeros() as usize;
            let (sx, sy) = ((start % vw) as i64, (start / vw) as i64);
            // The cell on the right of the first edge names the region.
            let (cx, cy) = match start_dir {
                0 => (sx, sy),
                1 => (sx - 1, sy),
                2 => (sx - 1, sy - 1),
                _ => (sx, sy - 1),
            };
            let d = &mut paths[labels[cy as usize * w + cx as usize] as usize].1;
            let _ = write!(d, "M{sx} {sy}");
            let (mut v, mut dir) = (start, start_dir);
            let mut run = 0i64;
            loop {
                out[v] &= !(1u8 << dir);
                run += 1;
                let (x, y) = ((v % vw) as i64 + STEP[dir].0, (v / vw) as i64 + STEP[dir].1);
                v = y as usize * vw + x as usize;
                let next = next_dir(v, dir);
                if v == start && next == start_dir {
                    break; // the last run ends where `z` closes the loop
                }
                if next != dir {
                    push_run(d, dir, run);
                    run = 0;
                    dir = next;
                }
            }
            d.push('z');
        }
    }
    paths
}

fn push_run(d: &mut String, dir: usize, run: i64) {
    let _ = match dir {
        0 => write!(d, "h{run}"),
        1 => write!(d, "v{run}"),
        2 => write!(d, "h-{run}"),
        _ => write!(d, "v-{run}"),
    };
}

/// Labels of the 4-connected regions of equal class in row-major order of their first
/// cell; `u32::MAX` for `NO_CLASS` cells.
fn label_regions(w: usize, h: usize, class: &[u16]) -> Vec<u32> {
    let mut labels = vec![u32::MAX; w * h];
    let mut next = 0u32;
    let mut stack = Vec::new();
    for first in 0..w * h {
        let region_class = class[first];
        if region_class == NO_CLASS || labels[first] != u32::MAX {
            continue;
        }
        labels[first] = next;
        stack.push(first);
        while let Some(c) = stack.pop() {
            let (x, y) = (c % w, c / w);
            let mut visit = |n: usize| {
                if class[n] == region_class && labels[n] == u32::MAX {
                    labels[n] = next;
                    stack.push(n);
                }
            };
            if x > 0 {
                visit(c - 1);
            }
            if x + 1 < w {
                visit(c + 1);
            }
            if y > 0 {
                visit(c - w);
            }
            if y + 1 < h {
                visit(c + w);
            }
        }
        next += 1;
    }
    labels
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mask(rows: &[&str]) -> (u32, u32, Vec<bool>) {
        let cells: Vec<bool> = rows.iter().flat_map(|r| r.chars().map(|c| c == '#')).collect();
        (rows[0].len() as u32, rows.len() as u32, cells)
    }

    #[test]
    fn rectangle_is_one_loop_of_corners() {
        let (w, h, m) = mask(&["....", ".##.", ".##.", "...."]);
        assert_eq!(region_paths(w, h, &m), ["M1 1h2v2h-2z"]);
    }

    #[test]
    fn ring_has_outer_loop_and_hole() {
        let (w, h, m) = mask(&["###", "#.#", "###"]);
        // Outer clockwise, hole anticlockwise (cell on the right of every edge).
        assert_eq!(region_paths(w, h, &m), ["M0 0h3v3h-3zM1 1v1h1v-1z"]);
    }

    #[test]
    fn diagonal_cells_are_two_regions() {
        let (w, h, m) = mask(&["#.", ".#"]);
        assert_eq!(region_paths(w, h, &m), ["M0 0h1v1h-1z", "M1 1h1v1h-1z"]);
        let (w, h, m) = mask(&[".#", "#."]);
        assert_eq!(region_paths(w, h, &m), ["M1 0h1v1h-1z", "M0 1h1v1h-1z"]);
    }

    #[test]
    fn classes_meeting_at_a_vertex() {
        // Checkerboard of two classes: four one-cell regions, each its own square.
        let class = [0, 1, 1, 0];
        let paths = class_region_paths(2, 2, &class);
        let expected = [(0, "M0 0h1v1h-1z"), (1, "M1 0h1v1h-1z"), (1, "M0 1h1v1h-1z"), (0, "M1 1h1v1h-1z")];
        assert_eq!(paths, expected.map(|(c, d)| (c, d.to_string())));
        // An L of class 0 around a cell of class 1, next to unclassed cells.
        let class = [0, 0, NO_CLASS, 0, 1, NO_CLASS];
        let paths = class_region_paths(3, 2, &class);
        assert_eq!(paths, [(0, "M0 0h2v1h-1v1h-1z".to_string()), (1, "M1 1h1v1h-1z".to_string())]);
    }

    #[test]
    fn concave_shape_and_empty_mask() {
        let (w, h, m) = mask(&["#.", "##"]);
        assert_eq!(region_paths(w, h, &m), ["M0 0h1v1h1v1h-2z"]);
        let (w, h, m) = mask(&["..", ".."]);
        assert!(region_paths(w, h, &m).is_empty());
    }
}
