//! Car-like robots for the sampling planners: SE(2) states `[x, y, θ]` joined by the shortest
//! Dubins (forward only) or Reeds–Shepp (forward and reverse) curves of pp-geometry, with an
//! oriented-rectangle footprint checked along every curve.
//!
//! The planners [`car_rrt()`](crate::car_rrt()), [`car_rrt_star()`](crate::car_rrt_star()) and
//! [`car_rrt_connect()`](crate::car_rrt_connect()) take a [`CurveSpace`]: steering follows the
//! curve from a vertex toward a sample (never a straight line in `(x, y, θ)`), costs are the
//! exact curve lengths, and for Dubins the metric is asymmetric (`d(a → b) ≠ d(b → a)`), so
//! every query says which way it drives.
//!
//! # Nearest neighbours: exact under the curve metric
//! Every curve from `a` to `b` is at least as long as the straight segment between their
//! positions, so the Euclidean distance in `(x, y)` is a **lower bound** of the metric. The
//! vertices sit in a 2-D k-d tree over `(x, y)`; a nearest query takes Euclidean-nearest
//! vertices in growing rings (8, 32, 128, ... of them), computes the exact curve length of each,
//! and stops once the next Euclidean distance is at least the best exact length found (nothing
//! farther can be nearer). A radius query takes the Euclidean ball of the same radius and keeps
//! the vertices whose exact length is within it. Both answers are exact, not approximate
//! (OMPL gets the same with a GNAT over the curve metric); a test compares them with a linear
//! scan. The lower bound ignores the heading, so vertices near in `(x, y)` but facing away cost a
//! few extra curve evaluations (about 0.1 µs each).
//!
//! # Examples
//! ```
//! use pp_geometry::{footprint::Footprint, World2};
//! use pp_sampling::{CarSpace, CurveKind, CurveSpace};
//! let world = World2::builder([0.0, 0.0, 20.0, 10.0]).rect([9.0, 0.0], [11.0, 6.0]).build().unwrap();
//! let car = Footprint::new(2.0, 1.0, 0.5).unwrap();
//! let space = CarSpace::new(&world, world.bounds(), car, 1.5, CurveKind::Dubins).unwrap();
//! // Straight through the block collides; the Dubins metric is asymmetric.
//! assert!(!space.motion_valid(&[3.0, 3.0, 0.0], &[16.0, 3.0, 0.0]));
//! assert!(space.motion_valid(&[3.0, 8.0, 0.0], &[16.0, 8.0, 0.0]));
//! let (a, b) = ([3.0, 8.0, 0.0], [6.0, 8.0, 0.0]);
//! assert!((space.distance(&a, &b) - 3.0).abs() < 1e-12);
//! assert!(space.distance(&b, &a) > 3.0 + std::f64::consts::PI); // turn around first
//! ```

use std::f64::consts::{PI, TAU};

use pp_geometry::dubins::{dubins_length, dubins_path};
use pp_geometry::footprint::{DEFAULT_SWEEP_MARGIN, Footprint, FootprintSpace, SweptFootprint};
use pp_geometry::reeds_shepp::{reeds_shepp_length, reeds_shepp_path};
use pp_geometry::se2::{CurvePath, Pose2};

use crate::SamplingError;
use crate::nn::NearIndex;

/// Which shortest curves join two states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CurveKind {
    /// Dubins: forward only, an asymmetric metric.
    Dubins,
    /// Reeds–Shepp: forward and reverse, a symmetric metric.
    ReedsShepp,
}

/// An SE(2) state space whose motions are curves: what the car planners need.
///
/// States are `[x, y, θ]`, θ in radians in `[-π, π]`.
///
/// # Contract
/// - [`bounds`](CurveSpace::bounds) is the sampling box; its θ range is `[-π, π]`.
/// - [`curve`](CurveSpace::curve) is the motion from `a` to `b` (driven in that direction), and
///   [`distance`](CurveSpace::distance) its length. Every curve must be **at least as long as
///   the straight distance between the positions** (true of every path in the plane): the
///   planners' exact nearest-neighbour search relies on it.
/// - [`motion_valid`](CurveSpace::motion_valid) says whether the whole curve, both ends
///   included, is collision-free; returned paths are exactly as trustworthy as this method.
///
/// # Examples
/// ```
/// use pp_geometry::se2::{CurvePath, Pose2};
/// use pp_sampling::CurveSpace;
/// /// An empty 10 × 10 world for a Reeds–Shepp car of radius 1.
/// struct Open;
/// impl CurveSpace for Open {
///     fn bounds(&self) -> ([f64; 3], [f64; 3]) {
///         ([0.0, 0.0, -std::f64::consts::PI], [10.0, 10.0, std::f64::consts::PI])
///     }
///     fn is_valid(&self, _s: &[f64; 3]) -> bool { true }
///     fn curve(&self, a: &[f64; 3], b: &[f64; 3]) -> Option<CurvePath> {
///         let p = |s: &[f64; 3]| Pose2::new(s[0], s[1], s[2]);
///         pp_geometry::reeds_shepp_path(p(a), p(b), 1.0).ok()
///     }
///     fn motion_valid(&self, _a: &[f64; 3], _b: &[f64; 3]) -> bool { true }
///     fn is_symmetric(&self) -> bool { true }
/// }
/// assert!((Open.distance(&[1.0, 1.0, 0.0], &[4.0, 1.0, 0.0]) - 3.0).abs() < 1e-12);
/// assert!((Open.free_measure() - 100.0 * std::f64::consts::TAU).abs() < 1e-9);
/// ```
pub trait CurveSpace {
    /// Lower and upper corners of the sampling box `[x, y, θ]`.
    fn bounds(&self) -> ([f64; 3], [f64; 3]);

    /// Whether the state is collision-free (bounds are the planner's business).
    fn is_valid(&self, s: &[f64; 3]) -> bool;

    /// The curve driven from `a` to `b`; `None` only for non-finite input.
    fn curve(&self, a: &[f64; 3], b: &[f64; 3]) -> Option<CurvePath>;

    /// Whether the curve from `a` to `b` is collision-free, both ends included.
    fn motion_valid(&self, a: &[f64; 3], b: &[f64; 3]) -> bool;

    /// Whether `distance(a, b) == distance(b, a)` for all states (Reeds–Shepp yes, Dubins no).
    fn is_symmetric(&self) -> bool;

    /// Length of the curve from `a` to `b` (infinity when there is none). Override with an
    /// allocation-free formula when there is one.
    fn distance(&self, a: &[f64; 3], b: &[f64; 3]) -> f64 {
        self.curve(a, b).map_or(f64::INFINITY, |c| c.length())
    }

    /// Measure of the free part of the space for the RRT* radius. Default: the sampling box's
    /// area times its θ range, an upper bound.
    fn free_measure(&self) -> f64 {
        let (lo, hi) = self.bounds();
        (0..3).map(|i| hi[i] - lo[i]).product()
    }
}

/// A car with an oriented-rectangle [`Footprint`] and a minimum turning radius in a world `W`
/// (a `pp_geometry::World2`, or an occupancy grid behind `pp_geometry::footprint::GridSpace`).
///
/// A state is valid when the footprint grown by the sweep margin is free
/// ([`SweptFootprint::pose_free`]); a motion when the shortest curve's whole sweep is
/// ([`SweptFootprint::path_free`]: poses close enough that the grown footprints cover the
/// sweep, so a valid motion never collides, with no sampling gap).
#[derive(Debug, Clone, Copy)]
pub struct CarSpace<'w, W> {
    world: &'w W,
    lo: [f64; 3],
    hi: [f64; 3],
    sweep: SweptFootprint,
    radius: f64,
    kind: CurveKind,
}

impl<'w, W: FootprintSpace> CarSpace<'w, W> {
    /// A car of `footprint` and minimum turning radius `radius` (> 0) sampling positions in
    /// `xy_bounds = [x_min, y_min, x_max, y_max]` of `world`, with the default sweep margin
    /// ([`DEFAULT_SWEEP_MARGIN`], 0.05 world units).
    ///
    /// # Errors
    /// [`SamplingError::InvalidParameter`] for a radius that is not positive and finite, and
    /// [`SamplingError::NonFinite`] / [`SamplingError::EmptyBounds`] for the bounds.
    pub fn new(
        world: &'w W,
        xy_bounds: [f64; 4],
        footprint: Footprint,
        radius: f64,
        kind: CurveKind,
    ) -> Result<Self, SamplingError> {
        Self::with_margin(world, xy_bounds, footprint, radius, kind, DEFAULT_SWEEP_MARGIN)
    }

    /// As [`CarSpace::new`] with the sweep margin `margin` (> 0, world units): every checked
    /// pose keeps that clearance; a smaller margin checks more poses per metre.
    ///
    /// # Errors
    /// As [`CarSpace::new`], and [`SamplingError::InvalidParameter`] for the margin.
    ///
    /// ```
    /// use pp_geometry::{footprint::Footprint, World2};
    /// use pp_sampling::{CarSpace, CurveKind};
    /// let world = World2::builder([0.0, 0.0, 10.0, 10.0]).build().unwrap();
    /// let car = Footprint::new(2.0, 1.0, 0.5).unwrap();
    /// assert!(CarSpace::with_margin(&world, world.bounds(), car, 1.0, CurveKind::ReedsShepp, 0.0).is_err());
    /// assert!(CarSpace::new(&world, world.bounds(), car, -1.0, CurveKind::Dubins).is_err());
    /// assert!(CarSpace::new(&world, [0.0, 0.0, 0.0, 5.0], car, 1.0, CurveKind::Dubins).is_err());
    /// ```
    pub fn with_margin(
        world: &'w W,
        xy_bounds: [f64; 4],
        footprint: Footprint,
        radius: f64,
        kind: CurveKind,
        margin: f64,
    ) -> Result<Self, SamplingError> {
        crate::validate_positive("min_turning_radius", radius)?;
        crate::validate_positive("sweep margin", margin)?;
        for (axis, &v) in xy_bounds.iter().enumerate() {
            if !v.is_finite() {
                return Err(SamplingError::NonFinite { what: "car bounds", axis: axis % 2, value: v });
            }
        }
        for axis in 0..2 {
            if xy_bounds[axis] >= xy_bounds[axis + 2] {
                return Err(SamplingError::EmptyBounds { axis, lo: xy_bounds[axis], hi: xy_bounds[axis + 2] });
            }
        }
        // Cannot fail: the margin was validated above.
        let sweep = SweptFootprint::new(footprint, margin).map_err(|_| SamplingError::InvalidParameter {
            name: "sweep margin",
            value: margin,
            expected: "finite and > 0",
        })?;
        Ok(Self {
            world,
            lo: [xy_bounds[0], xy_bounds[1], -PI],
            hi: [xy_bounds[2], xy_bounds[3], PI],
            sweep,
            radius,
            kind,
        })
    }

    /// The minimum turning radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Dubins or Reeds–Shepp.
    pub fn kind(&self) -> CurveKind {
        self.kind
    }

    /// The footprint with its sweep margin.
    pub fn sweep(&self) -> &SweptFootprint {
        &self.sweep
    }

    /// The world.
    pub fn world(&self) -> &'w W {
        self.world
    }
}

/// `[x, y, θ]` as a pose.
#[inline]
pub(crate) fn pose(s: &[f64; 3]) -> Pose2 {
    Pose2::new(s[0], s[1], s[2])
}

impl<W: FootprintSpace> CurveSpace for CarSpace<'_, W> {
    fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        (self.lo, self.hi)
    }

    fn is_valid(&self, s: &[f64; 3]) -> bool {
        self.sweep.pose_free(self.world, pose(s))
    }

    fn curve(&self, a: &[f64; 3], b: &[f64; 3]) -> Option<CurvePath> {
        match self.kind {
            CurveKind::Dubins => dubins_path(pose(a), pose(b), self.radius).ok(),
            CurveKind::ReedsShepp => reeds_shepp_path(pose(a), pose(b), self.radius).ok(),
        }
    }

    fn motion_valid(&self, a: &[f64; 3], b: &[f64; 3]) -> bool {
        self.curve(a, b).is_some_and(|c| self.sweep.path_free(self.world, &c))
    }

    fn is_symmetric(&self) -> bool {
        self.kind == CurveKind::ReedsShepp
    }

    fn distance(&self, a: &[f64; 3], b: &[f64; 3]) -> f64 {
        let l = match self.kind {
            CurveKind::Dubins => dubins_length(pose(a), pose(b), self.radius),
            CurveKind::ReedsShepp => reeds_shepp_length(pose(a), pose(b), self.radius),
        };
        if l.is_nan() { f64::INFINITY } else { l }
    }

    fn free_measure(&self) -> f64 {
        (self.hi[0] - self.lo[0]) * (self.hi[1] - self.lo[1]) * TAU
    }
}

/// The curves of a car path, one per edge, in driving order (`None` if a state is not finite).
///
/// # Examples
/// ```
/// use pp_geometry::{footprint::Footprint, World2};
/// use pp_sampling::{car_path_curves, CarSpace, CurveKind, StatePath};
/// let world = World2::builder([0.0, 0.0, 10.0, 10.0]).build().unwrap();
/// let car = Footprint::new(2.0, 1.0, 0.5).unwrap();
/// let space = CarSpace::new(&world, world.bounds(), car, 1.0, CurveKind::Dubins).unwrap();
/// let path = StatePath { states: vec![[2.0, 2.0, 0.0], [5.0, 2.0, 0.0], [8.0, 2.0, 0.0]], cost: 6.0 };
/// let curves = car_path_curves(&space, &path).unwrap();
/// assert_eq!(curves.len(), 2);
/// assert!((curves.iter().map(|c| c.length()).sum::<f64>() - path.cost).abs() < 1e-12);
/// ```
pub fn car_path_curves<S: CurveSpace + ?Sized>(space: &S, path: &crate::StatePath<3>) -> Option<Vec<CurvePath>> {
    path.states.windows(2).map(|w| space.curve(&w[0], &w[1])).collect()
}

/// Which way a query drives: from the tree's vertex to the query state, or from the query state
/// to the vertex (the goal tree of RRT-Connect, and RRT*'s rewiring, for an asymmetric metric).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Toward {
    /// `d(vertex → q)`.
    Query,
    /// `d(q → vertex)`.
    Vertex,
}

/// A 2-D k-d tree over the vertices' positions answering exact curve-metric queries (module
/// docs, "Nearest neighbours").
pub(crate) struct CurveIndex {
    index: NearIndex<2>,
    buf: Vec<(u32, f64)>,
    /// Exact curve evaluations, for the stats.
    pub(crate) evaluations: u64,
}

impl CurveIndex {
    pub(crate) fn new() -> Self {
        Self { index: NearIndex::new(), buf: Vec::new(), evaluations: 0 }
    }

    pub(crate) fn add(&mut self, s: &[f64; 3], id: u32) {
        self.index.add(&[s[0], s[1]], id);
    }

    /// Removes the vertex `id` at `s` (a no-op when absent).
    pub(crate) fn remove(&mut self, s: &[f64; 3], id: u32) {
        self.index.remove(&[s[0], s[1]], id);
    }

    fn exact<S: CurveSpace + ?Sized>(&mut self, space: &S, v: &[f64; 3], q: &[f64; 3], toward: Toward) -> f64 {
        self.evaluations += 1;
        match toward {
            Toward::Query => space.distance(v, q),
            Toward::Vertex => space.distance(q, v),
        }
    }

    /// The vertex nearest to `q` under the curve metric and its exact distance (`None` when
    /// empty). Ties go to the smaller id.
    pub(crate) fn nearest<S: CurveSpace + ?Sized>(
        &mut self,
        space: &S,
        pos: &[[f64; 3]],
        q: &[f64; 3],
        toward: Toward,
    ) -> Option<(u32, f64)> {
        let n = self.index.len();
        let mut k = 8usize;
        loop {
            let k_now = k.min(n);
            let mut buf = std::mem::take(&mut self.buf);
            self.index.nearest_k(&[q[0], q[1]], k_now, &mut buf);
            buf.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            let mut best: Option<(u32, f64)> = None;
            let mut farthest = 0.0f64;
            for &(id, d2) in &buf {
                let lower = d2.sqrt();
                farthest = farthest.max(lower);
                if best.is_some_and(|b| b.1 < lower) {
                    break;
                }
                let d = self.exact(space, &pos[id as usize], q, toward);
                if best.is_none_or(|b| d < b.1 || (d == b.1 && id < b.0)) {
                    best = Some((id, d));
                }
            }
            self.buf = buf;
            // Every vertex not seen is at least `farthest` away in (x, y), so at least that far
            // under the curve metric.
            if k_now >= n || best.is_some_and(|b| b.1 <= farthest) {
                return best;
            }
            k = k.saturating_mul(4);
        }
    }

    /// The `k` vertices `x` with `keep(x)` nearest to `q` under the curve metric (driving as
    /// `toward` says), with their exact distances, in increasing order (ties by id); `out` is
    /// cleared first. The Euclidean `(x, y)` distance bounds the curve's from below, so the
    /// answer is exact once the k-th exact distance is no larger than the farthest candidate's
    /// Euclidean distance.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn nearest_k_where<S: CurveSpace + ?Sized>(
        &mut self,
        space: &S,
        pos: &[[f64; 3]],
        q: &[f64; 3],
        k: usize,
        toward: Toward,
        keep: &dyn Fn(u32) -> bool,
        out: &mut Vec<(u32, f64)>,
    ) {
        out.clear();
        let n = self.index.len();
        if k == 0 || n == 0 {
            return;
        }
        let mut asked = (2 * k).max(8);
        loop {
            let asked_now = asked.min(n);
            let mut buf = std::mem::take(&mut self.buf);
            self.index.nearest_k(&[q[0], q[1]], asked_now, &mut buf);
            out.clear();
            let mut farthest = 0.0f64;
            for &(id, d2) in &buf {
                farthest = farthest.max(d2.sqrt());
                if keep(id) {
                    let d = self.exact(space, &pos[id as usize], q, toward);
                    if d.is_finite() {
                        out.push((id, d));
                    }
                }
            }
            self.buf = buf;
            out.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            if asked_now >= n || (out.len() >= k && out[k - 1].1 <= farthest) {
                out.truncate(k);
                return;
            }
            asked = asked.saturating_mul(4);
        }
    }

    /// Every vertex within curve distance `radius` of `q` (driving as `toward` says), with
    /// its exact distance, appended to `out` (cleared first).
    pub(crate) fn within<S: CurveSpace + ?Sized>(
        &mut self,
        space: &S,
        pos: &[[f64; 3]],
        q: &[f64; 3],
        radius: f64,
        toward: Toward,
        out: &mut Vec<(u32, f64)>,
    ) {
        out.clear();
        let mut cands = std::mem::take(&mut self.buf);
        cands.clear();
        self.index.within(&[q[0], q[1]], radius, |id, d2| cands.push((id, d2)));
        for &(id, _) in &cands {
            let d = self.exact(space, &pos[id as usize], q, toward);
            if d <= radius {
                out.push((id, d));
            }
        }
        self.buf = cands;
    }
}

/// The state `step` along the curve from `from` toward `to` (`to` itself when the curve is at
/// most `step` long), and the curve's length.
pub(crate) fn steer_forward<S: CurveSpace + ?Sized>(
    space: &S,
    from: &[f64; 3],
    to: &[f64; 3],
    step: f64,
) -> Option<([f64; 3], f64)> {
    let c = space.curve(from, to)?;
    if c.length() <= step { Some((*to, c.length())) } else { Some((c.state_at(step).to_array(), c.length())) }
}

/// The state `step` before `to` on the curve from `from` to `to` (`from` itself when the curve
/// is at most `step` long): the new vertex of a goal tree, which drives from it to `to`.
pub(crate) fn steer_backward<S: CurveSpace + ?Sized>(
    space: &S,
    from: &[f64; 3],
    to: &[f64; 3],
    step: f64,
) -> Option<([f64; 3], f64)> {
    let c = space.curve(from, to)?;
    if c.length() <= step {
        Some((*from, c.length()))
    } else {
        Some((c.state_at(c.length() - step).to_array(), c.length()))
    }
}

/// A uniform sample of the box, θ included.
pub(crate) fn sample_state(rng: &mut rand_chacha::ChaCha8Rng, lo: &[f64; 3], hi: &[f64; 3]) -> [f64; 3] {
    crate::sample_box(rng, lo, hi)
}

/// The default step of the car planners: 0.2 × the diagonal of the `(x, y)` bounds (OMPL's
/// range, a fifth of the longest extent, without the heading).
///
/// # Examples
/// ```
/// assert_eq!(pp_sampling::car_default_step(&[0.0, 0.0, -3.0], &[30.0, 40.0, 3.0]), 10.0);
/// ```
pub fn car_default_step(lo: &[f64; 3], hi: &[f64; 3]) -> f64 {
    0.2 * (hi[0] - lo[0]).hypot(hi[1] - lo[1])
}

/// The step to use: the explicit one (finite, > 0, at least 10⁻⁹ × the diagonal) or the default.
pub(crate) fn resolve_car_step(step: Option<f64>, lo: &[f64; 3], hi: &[f64; 3]) -> Result<f64, SamplingError> {
    let default = car_default_step(lo, hi);
    match step {
        None => Ok(default),
        Some(s) if s.is_finite() && s > 0.0 && s >= crate::MIN_STEP_FRACTION * 5.0 * default => Ok(s),
        Some(s) => Err(SamplingError::InvalidStep(s)),
    }
}

/// Checks the start, goal and bounds shared by the car planners; returns the bounds.
pub(crate) fn validate_car_problem<S: CurveSpace + ?Sized>(
    space: &S,
    start: &[f64; 3],
    goal: &[f64; 3],
) -> Result<([f64; 3], [f64; 3]), SamplingError> {
    let (lo, hi) = space.bounds();
    // The heading is any angle: only (x, y) must lie in the bounds.
    crate::validate_states(&lo, &hi, start, goal, 2, |s| space.is_valid(s))?;
    Ok((lo, hi))
}

/// Re-checks a car path before it is returned (as `certify` for the straight spaces): starts at
/// `start`, ends at `goal`, every state in the `(x, y)` bounds and valid, every edge's curve
/// valid, the cost the sum of the edges' exact curve lengths.
pub(crate) fn certify_car<S: CurveSpace + ?Sized>(
    planner: &'static str,
    space: &S,
    checks: &mut u64,
    path: &crate::StatePath<3>,
    start: &[f64; 3],
    goal: &[f64; 3],
) -> Result<(), SamplingError> {
    let (lo, hi) = space.bounds();
    let fail = |index: usize, reason: &'static str| SamplingError::UncertifiedPath { planner, index, reason };
    if path.states.first() != Some(start) {
        return Err(fail(0, "the path does not start at the start"));
    }
    if path.states.last() != Some(goal) {
        return Err(fail(path.states.len().saturating_sub(1), "the path does not end at the goal"));
    }
    for (k, s) in path.states.iter().enumerate() {
        if (0..2).any(|i| !(s[i] >= lo[i] && s[i] <= hi[i])) {
            return Err(fail(k, "a state is outside the bounds"));
        }
        *checks += 1;
        if !space.is_valid(s) {
            return Err(fail(k, "a state is in collision"));
        }
    }
    let mut cost = 0.0;
    for (k, w) in path.states.windows(2).enumerate() {
        *checks += 1;
        if !space.motion_valid(&w[0], &w[1]) {
            return Err(fail(k, "an edge is in collision"));
        }
        cost += space.distance(&w[0], &w[1]);
    }
    if (cost - path.cost).abs() > 1e-9 * (1.0 + cost) {
        return Err(fail(0, "the cost is not the sum of the curve lengths"));
    }
    Ok(())
}

/// The path from its states, the cost summed from exact curve lengths in driving order.
pub(crate) fn car_path<S: CurveSpace + ?Sized>(space: &S, states: Vec<[f64; 3]>) -> crate::StatePath<3> {
    let cost = states.windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
    crate::StatePath { states, cost }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pp_geometry::World2;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn exact_queries_match_a_linear_scan() {
        let world = World2::builder([0.0, 0.0, 30.0, 30.0]).build().unwrap();
        let car = Footprint::new(1.0, 0.5, 0.25).unwrap();
        for kind in [CurveKind::Dubins, CurveKind::ReedsShepp] {
            let space = CarSpace::new(&world, world.bounds(), car, 2.0, kind).unwrap();
            let (lo, hi) = space.bounds();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
            let pos: Vec<[f64; 3]> = (0..600).map(|_| sample_state(&mut rng, &lo, &hi)).collect();
            let mut idx = CurveIndex::new();
            for (i, p) in pos.iter().enumerate() {
                idx.add(p, i as u32);
            }
            let mut out = Vec::new();
            for _ in 0..60 {
                let q = sample_state(&mut rng, &lo, &hi);
                let r = rng.random::<f64>() * 8.0;
                for toward in [Toward::Query, Toward::Vertex] {
                    let d = |p: &[f64; 3]| {
                        if toward == Toward::Query { space.distance(p, &q) } else { space.distance(&q, p) }
                    };
                    let want = (0..pos.len()).map(|i| d(&pos[i])).fold(f64::INFINITY, f64::min);
                    let (id, got) = idx.nearest(&space, &pos, &q, toward).unwrap();
                    assert_eq!(got, want, "{kind:?} {toward:?}");
                    assert_eq!(d(&pos[id as usize]), want);
                    idx.within(&space, &pos, &q, r, toward, &mut out);
                    let mut got: Vec<u32> = out.iter().map(|o| o.0).collect();
                    got.sort_unstable();
                    let want: Vec<u32> = (0..pos.len() as u32).filter(|&i| d(&pos[i as usize]) <= r).collect();
                    assert_eq!(got, want, "{kind:?} {toward:?} r {r}");
                    // k nearest of the odd ids, against a sort of all exact distances.
                    let k = 1 + (r * 3.0) as usize;
                    idx.nearest_k_where(&space, &pos, &q, k, toward, &|i| i % 2 == 1, &mut out);
                    let mut all: Vec<(u32, f64)> =
                        (0..pos.len() as u32).filter(|i| i % 2 == 1).map(|i| (i, d(&pos[i as usize]))).collect();
                    all.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
                    all.truncate(k);
                    assert_eq!(out, all, "{kind:?} {toward:?} k {k}");
                }
            }
        }
    }
}
