//! Path shortcutting and smoothing that re-validate every new edge with the caller's checker.
//!
//! Generic over the dimension `D` and a validity closure `valid(a, b) -> bool` for the straight
//! motion from `a` to `b`, so the same code serves a disc in R² (`World2::segment_valid`), a
//! sphere in R³ and an arm's joint space (`PlanarArm::motion_valid`). Every edge of a returned
//! path was accepted by `valid` in that exact form (sub-segments of input edges included, so
//! discretised checkers stay honest). The input path is assumed valid; it is returned
//! unchanged when nothing better is found.
//!
//! - [`shortcut_random`]: random shortcutting (Geraerts & Overmars 2007, "Creating
//!   high-quality paths for motion planning", IJRR): pick two random points along the path by
//!   arc length; if the straight edge between them (and the two partial edges to them) is
//!   valid and shorter, splice it in. Seeded through the caller's RNG.
//! - [`shortcut_greedy`]: deterministic: from each kept vertex, jump to the farthest later
//!   vertex it can reach directly.
//! - [`smooth_corners`]: corner cutting (Chaikin 1974): replace a corner `b` between `a` and
//!   `c` by two points on its edges, keeping the cut only when all new edges are valid.

use rand::{Rng, RngExt};

/// Parameters of [`shortcut_random`].
#[derive(Debug, Clone, PartialEq)]
pub struct ShortcutConfig {
    /// Number of random attempts. Default 200.
    pub iterations: usize,
    /// Minimum length gain for a shortcut to be accepted, in path units. Default 1e-9.
    pub min_gain: f64,
}

impl Default for ShortcutConfig {
    fn default() -> Self {
        ShortcutConfig { iterations: 200, min_gain: 1e-9 }
    }
}

/// Parameters of [`smooth_corners`].
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothConfig {
    /// Passes over the path. Default 3.
    pub passes: usize,
    /// Fraction of each adjacent edge cut off at a corner, in (0, 0.5]. Default 0.25 (Chaikin).
    pub cut: f64,
}

impl Default for SmoothConfig {
    fn default() -> Self {
        SmoothConfig { passes: 3, cut: 0.25 }
    }
}

/// Counters of one shortcut or smoothing call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ShortcutStats {
    /// Candidate modifications tried.
    pub attempts: usize,
    /// Modifications accepted.
    pub accepted: usize,
    /// Calls to the validity checker.
    pub validity_checks: usize,
    /// Euclidean length of the input path.
    pub initial_length: f64,
    /// Euclidean length of the returned path.
    pub final_length: f64,
}

fn dist<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    (0..D).map(|i| (a[i] - b[i]) * (a[i] - b[i])).sum::<f64>().sqrt()
}

fn lerp<const D: usize>(a: &[f64; D], b: &[f64; D], t: f64) -> [f64; D] {
    std::array::from_fn(|i| a[i] + t * (b[i] - a[i]))
}

/// Euclidean length of a polyline.
///
/// # Examples
/// ```
/// assert_eq!(pp_geometry::path_length(&[[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]]), 6.0);
/// ```
pub fn path_length<const D: usize>(path: &[[f64; D]]) -> f64 {
    path.windows(2).map(|e| dist(&e[0], &e[1])).sum()
}

/// Whether every edge of `path` passes `valid` (a single point or an empty path is valid).
pub fn path_valid<const D: usize>(path: &[[f64; D]], mut valid: impl FnMut(&[f64; D], &[f64; D]) -> bool) -> bool {
    path.windows(2).all(|e| valid(&e[0], &e[1]))
}

/// Random shortcutting; see the [module docs](self).
///
/// # Complexity
/// `config.iterations` attempts, each at most 3 validity checks and `O(len)` work.
///
/// # Examples
/// ```
/// use pp_geometry::{ShortcutConfig, World2, shortcut_random};
/// use rand::SeedableRng;
/// let w = World2::builder([0.0, 0.0, 10.0, 10.0]).rect([4.0, 0.0], [6.0, 6.0]).build().unwrap();
/// let zigzag = [[1.0, 1.0], [1.0, 9.0], [3.0, 7.5], [5.0, 9.0], [7.0, 7.5], [9.0, 9.0], [9.0, 1.0]];
/// let valid = |a: &[f64; 2], b: &[f64; 2]| w.segment_valid(*a, *b, 0.2);
/// assert!(zigzag.windows(2).all(|e| valid(&e[0], &e[1])));
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
/// let (short, stats) = shortcut_random(&zigzag, valid, &mut rng, &ShortcutConfig::default());
/// assert!(stats.final_length < stats.initial_length);
/// assert!(short.windows(2).all(|e| w.segment_valid(e[0], e[1], 0.2)));
/// assert_eq!((short[0], *short.last().unwrap()), (zigzag[0], zigzag[6]));
/// ```
pub fn shortcut_random<const D: usize, R: Rng + ?Sized>(
    path: &[[f64; D]],
    mut valid: impl FnMut(&[f64; D], &[f64; D]) -> bool,
    rng: &mut R,
    config: &ShortcutConfig,
) -> (Vec<[f64; D]>, ShortcutStats) {
    let mut p = path.to_vec();
    let mut stats = ShortcutStats { initial_length: path_length(path), ..ShortcutStats::default() };
    for _ in 0..config.iterations {
        if p.len() < 3 {
            break;
        }
        // Cumulative arc length.
        let mut cum = Vec::with_capacity(p.len());
        cum.push(0.0);
        for e in p.windows(2) {
            cum.push(cum.last().copied().unwrap_or(0.0) + dist(&e[0], &e[1]));
        }
        let total = *cum.last().unwrap_or(&0.0);
        if total <= 0.0 {
            break;
        }
        let (mut s1, mut s2) = (rng.random_range(0.0..total), rng.random_range(0.0..total));
        if s1 > s2 {
            std::mem::swap(&mut s1, &mut s2);
        }
        let seg = |s: f64| cum.partition_point(|&c| c <= s).saturating_sub(1).min(p.len() - 2);
        let (i, j) = (seg(s1), seg(s2));
        if i == j {
            continue;
        }
        stats.attempts += 1;
        let at = |k: usize, s: f64| {
            let l = cum[k + 1] - cum[k];
            if l > 0.0 { lerp(&p[k], &p[k + 1], (s - cum[k]) / l) } else { p[k] }
        };
        let (a, b) = (at(i, s1), at(j, s2));
        let old = (cum[i + 1] - s1) + (cum[j] - cum[i + 1]) + (s2 - cum[j]);
        if dist(&a, &b) > old - config.min_gain {
            continue;
        }
        // New edges: p[i] -> a (part of edge i), a -> b, b -> p[j + 1] (part of edge j).
        let mut check = |x: &[f64; D], y: &[f64; D]| {
            if x == y {
                return true;
            }
            stats.validity_checks += 1;
            valid(x, y)
        };
        if check(&a, &b) && check(&p[i], &a) && check(&b, &p[j + 1]) {
            let mut next = Vec::with_capacity(p.len());
            next.extend_from_slice(&p[..=i]);
            if a != p[i] {
                next.push(a);
            }
            if b != p[j + 1] {
                next.push(b);
            }
            next.extend_from_slice(&p[j + 1..]);
            p = next;
            stats.accepted += 1;
        }
    }
    stats.final_length = path_length(&p);
    (p, stats)
}

/// Deterministic greedy shortcutting; see the [module docs](self).
///
/// # Complexity
/// `O(n²)` validity checks worst case for `n` vertices.
///
/// # Examples
/// ```
/// use pp_geometry::shortcut_greedy;
/// // Free space: every straight edge is valid, so only the ends remain.
/// let (p, stats) = shortcut_greedy(&[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 0.0]], |_, _| true);
/// assert_eq!(p, vec![[0.0, 0.0], [3.0, 0.0]]);
/// assert_eq!(stats.accepted, 1);
/// ```
pub fn shortcut_greedy<const D: usize>(
    path: &[[f64; D]],
    mut valid: impl FnMut(&[f64; D], &[f64; D]) -> bool,
) -> (Vec<[f64; D]>, ShortcutStats) {
    let mut stats = ShortcutStats { initial_length: path_length(path), ..ShortcutStats::default() };
    if path.len() < 3 {
        stats.final_length = stats.initial_length;
        return (path.to_vec(), stats);
    }
    let mut out = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut next = i + 1;
        for j in (i + 2..path.len()).rev() {
            stats.attempts += 1;
            stats.validity_checks += 1;
            if valid(&path[i], &path[j]) {
                next = j;
                stats.accepted += 1;
                break;
            }
        }
        out.push(path[next]);
        i = next;
    }
    stats.final_length = path_length(&out);
    (out, stats)
}

/// Corner cutting; see the [module docs](self). A `cut` outside (0, 0.5] or NaN returns the
/// path unchanged.
///
/// # Examples
/// ```
/// use pp_geometry::{SmoothConfig, smooth_corners};
/// let (p, stats) = smooth_corners(&[[0.0, 0.0], [4.0, 0.0], [4.0, 4.0]], |_, _| true, &SmoothConfig { passes: 1, cut: 0.25 });
/// assert_eq!(p, vec![[0.0, 0.0], [3.0, 0.0], [4.0, 1.0], [4.0, 4.0]]);
/// assert!(stats.final_length < stats.initial_length);
/// ```
pub fn smooth_corners<const D: usize>(
    path: &[[f64; D]],
    mut valid: impl FnMut(&[f64; D], &[f64; D]) -> bool,
    config: &SmoothConfig,
) -> (Vec<[f64; D]>, ShortcutStats) {
    let mut stats = ShortcutStats { initial_length: path_length(path), ..ShortcutStats::default() };
    let mut p = path.to_vec();
    if config.cut.is_nan() || config.cut <= 0.0 || config.cut > 0.5 {
        stats.final_length = stats.initial_length;
        return (p, stats);
    }
    for _ in 0..config.passes {
        if p.len() < 3 {
            break;
        }
        let mut out = vec![p[0]];
        for k in 1..p.len() - 1 {
            let prev = *out.last().unwrap_or(&p[0]);
            let (b, c) = (p[k], p[k + 1]);
            let x = lerp(&b, &prev, config.cut);
            let y = lerp(&b, &c, config.cut);
            stats.attempts += 1;
            stats.validity_checks += 3;
            if valid(&prev, &x) && valid(&x, &y) && valid(&y, &c) {
                out.push(x);
                out.push(y);
                stats.accepted += 1;
            } else {
                out.push(b);
            }
        }
        out.push(p[p.len() - 1]);
        p = out;
    }
    stats.final_length = path_length(&p);
    (p, stats)
}
