//! Test-only state space (a point robot among closed axis-aligned boxes, in any dimension) and
//! an independent path checker.
#![allow(dead_code)]

pub mod arm;

use pp_sampling::{StatePath, StateSpace};

/// A point robot among closed axis-aligned boxes in `[lo, hi]`. Motions are checked exactly with
/// the slab method.
#[derive(Debug, Clone)]
pub struct BoxWorld<const D: usize> {
    pub lo: [f64; D],
    pub hi: [f64; D],
    pub boxes: Vec<([f64; D], [f64; D])>,
}

impl<const D: usize> BoxWorld<D> {
    /// Exact: does the closed segment a-b meet the closed box [bl, bh]? (slab method)
    fn segment_hits(a: &[f64; D], b: &[f64; D], bl: &[f64; D], bh: &[f64; D]) -> bool {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for i in 0..D {
            let d = b[i] - a[i];
            if d == 0.0 {
                if a[i] < bl[i] || a[i] > bh[i] {
                    return false;
                }
            } else {
                let (mut ta, mut tb) = ((bl[i] - a[i]) / d, (bh[i] - a[i]) / d);
                if ta > tb {
                    std::mem::swap(&mut ta, &mut tb);
                }
                t0 = t0.max(ta);
                t1 = t1.min(tb);
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

impl<const D: usize> StateSpace<D> for BoxWorld<D> {
    fn bounds(&self) -> ([f64; D], [f64; D]) {
        (self.lo, self.hi)
    }
    fn is_valid(&self, s: &[f64; D]) -> bool {
        !self.boxes.iter().any(|(l, h)| (0..D).all(|i| s[i] >= l[i] && s[i] <= h[i]))
    }
    fn motion_valid(&self, a: &[f64; D], b: &[f64; D]) -> bool {
        !self.boxes.iter().any(|(l, h)| Self::segment_hits(a, b, l, h))
    }
}

/// Independent oracle: samples every edge densely (spacing `spacing`) and tests each sample
/// against the boxes with plain point-in-box math; checks the ends, the bounds and the cost.
/// Returns a description of the first problem.
pub fn check_path<const D: usize>(
    world: &BoxWorld<D>,
    path: &StatePath<D>,
    start: [f64; D],
    goal: [f64; D],
    spacing: f64,
) -> Result<(), String> {
    let s = &path.states;
    if s.first() != Some(&start) {
        return Err(format!("path starts at {:?}, not {:?}", s.first(), start));
    }
    if s.last() != Some(&goal) {
        return Err(format!("path ends at {:?}, not {:?}", s.last(), goal));
    }
    let mut cost = 0.0;
    for w in s.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (0..D).map(|i| (b[i] - a[i]).powi(2)).sum::<f64>().sqrt();
        cost += len;
        let n = (len / spacing).ceil().max(1.0) as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let p: Vec<f64> = (0..D).map(|i| a[i] + (b[i] - a[i]) * t).collect();
            for i in 0..D {
                if p[i] < world.lo[i] || p[i] > world.hi[i] {
                    return Err(format!("{p:?} on edge {a:?}-{b:?} is out of bounds"));
                }
            }
            for (l, h) in &world.boxes {
                if (0..D).all(|i| p[i] >= l[i] && p[i] <= h[i]) {
                    return Err(format!("{p:?} on edge {a:?}-{b:?} is inside box {l:?}-{h:?}"));
                }
            }
        }
    }
    if (cost - path.cost).abs() > 1e-9 * cost.max(1.0) {
        return Err(format!("path.cost {} but edges sum to {cost}", path.cost));
    }
    Ok(())
}

/// 10 x 10 square with the box [4, 6] x [3, 7] between start (1, 5) and goal (9, 5).
pub fn one_box() -> (BoxWorld<2>, [f64; 2], [f64; 2], f64) {
    let world = BoxWorld { lo: [0.0, 0.0], hi: [10.0, 10.0], boxes: vec![([4.0, 3.0], [6.0, 7.0])] };
    // Shortest path hugs the box: start -> (4, 7) -> (6, 7) -> goal, by symmetry either side.
    let optimum = 2.0 * (3.0f64.powi(2) + 2.0f64.powi(2)).sqrt() + 2.0;
    (world, [1.0, 5.0], [9.0, 5.0], optimum)
}

/// Number of proptest cases: `PROPTEST_CASES` if set, else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}
