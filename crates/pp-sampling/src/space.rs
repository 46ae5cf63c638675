//! The state space the planners work in.

/// A bounded state space of dimension `D` with a collision checker.
///
/// The planners only talk to the world through this trait: `D = 2` for a disc robot in a
/// `pp_geometry::World2`, `D = 3` for a sphere robot in a `World3`, `D = N` for the joint space
/// of an N-link arm. Implement it for your own robot in a few lines.
///
/// # Contract
/// - [`bounds`](StateSpace::bounds) is a box `lo[i] < hi[i]` that limits every state; planners
///   sample inside it.
/// - [`is_valid`](StateSpace::is_valid) says whether a state is collision-free (the bounds are
///   checked by the planner, not by this method).
/// - [`motion_valid`](StateSpace::motion_valid) says whether the straight motion from `a` to `b`
///   (as traced by [`interpolate`](StateSpace::interpolate)) is collision-free, **including both
///   ends**. Planners return only paths whose every edge passed this check, so a path is exactly
///   as trustworthy as this method: make it exact (swept volumes) or state its resolution.
/// - [`distance`](StateSpace::distance) is the path-cost metric. The planners' nearest-neighbour
///   and radius queries use a k-d tree with the Euclidean metric, so the default (Euclidean) is
///   the intended one; an override must stay a norm of `b - a` close to Euclidean or the
///   "nearest" vertex is only approximately nearest (paths stay valid; optimality bounds do not).
///
/// # Examples
/// ```
/// use pp_sampling::StateSpace;
/// /// The open unit square: every state and motion is free.
/// struct Open;
/// impl StateSpace<2> for Open {
///     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [1.0, 1.0]) }
///     fn is_valid(&self, _s: &[f64; 2]) -> bool { true }
///     fn motion_valid(&self, _a: &[f64; 2], _b: &[f64; 2]) -> bool { true }
/// }
/// assert_eq!(Open.distance(&[0.0, 0.0], &[0.3, 0.4]), 0.5);
/// assert_eq!(Open.interpolate(&[0.0, 0.0], &[1.0, 1.0], 0.25), [0.25, 0.25]);
/// assert_eq!(Open.free_measure(), 1.0);
/// ```
pub trait StateSpace<const D: usize> {
    /// The lower and upper corner of the box that contains every state.
    fn bounds(&self) -> ([f64; D], [f64; D]);

    /// Whether the state `s` is collision-free.
    fn is_valid(&self, s: &[f64; D]) -> bool;

    /// Whether the straight motion from `a` to `b` is collision-free, both ends included.
    fn motion_valid(&self, a: &[f64; D], b: &[f64; D]) -> bool;

    /// Cost of the straight motion from `a` to `b`. Default: Euclidean distance.
    fn distance(&self, a: &[f64; D], b: &[f64; D]) -> f64 {
        euclidean(a, b)
    }

    /// The state a fraction `t` in [0, 1] along the motion from `a` to `b`. Default: linear.
    fn interpolate(&self, a: &[f64; D], b: &[f64; D], t: f64) -> [f64; D] {
        std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t)
    }

    /// Lebesgue measure (area, volume, ...) of the free space, used by the RRT* radius formula.
    /// Default: the volume of the bounds, an upper bound; a larger value only makes the rewiring
    /// radius larger (still asymptotically optimal, a little slower).
    fn free_measure(&self) -> f64 {
        let (lo, hi) = self.bounds();
        (0..D).map(|i| hi[i] - lo[i]).product()
    }
}

/// Euclidean distance between two points of `R^D`.
///
/// # Examples
/// ```
/// assert_eq!(pp_sampling::euclidean(&[1.0, 1.0, 1.0], &[1.0, 4.0, 5.0]), 5.0);
/// ```
#[inline]
pub fn euclidean<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    squared_euclidean(a, b).sqrt()
}

#[inline]
pub(crate) fn squared_euclidean<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    let mut s = 0.0;
    for i in 0..D {
        let d = b[i] - a[i];
        s += d * d;
    }
    s
}
