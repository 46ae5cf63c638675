//! Informed sampling (Gammell, Srinivasa & Barfoot 2014, "Informed RRT*: Optimal Sampling-based
//! Path Planning Focused via Direct Sampling of an Admissible Ellipsoidal Heuristic"), shared by
//! [`informed_rrt_star`](crate::informed_rrt_star) and [`bit_star`](crate::bit_star).
//!
//! Once a solution of cost `c_best` exists, only states `x` with
//! `‖x − start‖ + ‖goal − x‖ < c_best` can improve it: the inside of a prolate hyperspheroid with
//! foci `start` and `goal`. It is sampled directly:
//!
//! ```text
//! x = centre + C · L · u,   u uniform in the unit D-ball,
//! centre = (start + goal) / 2,
//! L = diag(c_best / 2, √(c_best² − c_min²) / 2, …, √(c_best² − c_min²) / 2),   c_min = ‖goal − start‖,
//! C = an orthogonal matrix with C·e₁ = (goal − start) / c_min.
//! ```
//!
//! The paper builds `C` from an SVD of `a₁·e₁ᵀ`; here `C` is a Householder reflection, which needs
//! no SVD and works for any `D` (see [`prolate_hyperspheroid_frame`]). `det C = ±1` does not
//! matter: `L·u` is symmetric under every reflection of the axes other than the first.
//! Samples outside the bounds are rejected; when the hyperspheroid is larger than the bounds,
//! samples are drawn in the bounds and rejected by the heuristic instead (cheaper, same
//! distribution). The heuristic is the Euclidean distance, so this assumes Euclidean costs.

use crate::space::euclidean;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// An orthogonal `D × D` matrix `C` (as rows: `C[i][j]`) whose first column is the unit vector
/// `axis`, built as a Householder reflection (no SVD).
///
/// With `a = axis`: if `a₀ ≤ 0`, `v = e₁ − a` and `C = I − 2vvᵀ/(vᵀv)`; otherwise
/// `v = e₁ + a` and `C = −(I − 2vvᵀ/(vᵀv))`. Either way `vᵀv ≥ 2`, so the construction is
/// numerically stable, `C` is symmetric and orthogonal, and `C·e₁ = a`. `axis` must have unit
/// length (if it is zero, the identity is returned).
///
/// # Complexity
/// O(D²).
///
/// # Examples
/// ```
/// let a = [0.6, 0.0, 0.8];
/// let c = pp_sampling::prolate_hyperspheroid_frame(&a);
/// for i in 0..3 {
///     assert!((c[i][0] - a[i]).abs() < 1e-12); // first column is the axis
///     for j in 0..3 {
///         let dot: f64 = (0..3).map(|k| c[k][i] * c[k][j]).sum();
///         assert!((dot - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12); // orthonormal
///     }
/// }
/// ```
pub fn prolate_hyperspheroid_frame<const D: usize>(axis: &[f64; D]) -> [[f64; D]; D] {
    let mut c = [[0.0; D]; D];
    if D == 0 || axis.iter().all(|x| *x == 0.0) {
        for (i, row) in c.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        return c;
    }
    let sign = if axis[0] <= 0.0 { 1.0 } else { -1.0 };
    // v = e1 - sign * a  (sign = 1: e1 - a; sign = -1: e1 + a), result multiplied by sign.
    let v: [f64; D] = std::array::from_fn(|i| if i == 0 { 1.0 } else { 0.0 } - sign * axis[i]);
    let vv: f64 = v.iter().map(|x| x * x).sum();
    for i in 0..D {
        for j in 0..D {
            let id = if i == j { 1.0 } else { 0.0 };
            c[i][j] = sign * (id - 2.0 * v[i] * v[j] / vv);
        }
    }
    c
}

/// A uniform sample in the unit `D`-ball: a normalised Gaussian vector (Box–Muller) scaled by
/// `u^(1/D)`.
///
/// # Examples
/// ```
/// use rand::SeedableRng;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// for _ in 0..100 {
///     let p: [f64; 4] = pp_sampling::sample_unit_ball(&mut rng);
///     assert!(p.iter().map(|x| x * x).sum::<f64>() <= 1.0);
/// }
/// ```
pub fn sample_unit_ball<const D: usize>(rng: &mut ChaCha8Rng) -> [f64; D] {
    loop {
        let mut g = [0.0; D];
        let mut i = 0;
        while i < D {
            // Box–Muller: two independent standard normals from two uniforms.
            let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
            let u2: f64 = rng.random::<f64>();
            let r = (-2.0 * u1.ln()).sqrt();
            let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
            g[i] = r * c;
            if i + 1 < D {
                g[i + 1] = r * s;
            }
            i += 2;
        }
        let n2: f64 = g.iter().map(|x| x * x).sum();
        if n2 > 1e-300 {
            let scale = rng.random::<f64>().powf(1.0 / D as f64) / n2.sqrt();
            return g.map(|x| x * scale);
        }
    }
}

/// Volume of the unit ball in `R^d`: ζ₀ = 1, ζ₁ = 2, ζ_d = ζ_(d−2) · 2π / d.
pub(crate) fn unit_ball_volume(d: usize) -> f64 {
    match d {
        0 => 1.0,
        1 => 2.0,
        _ => unit_ball_volume(d - 2) * std::f64::consts::TAU / d as f64,
    }
}

/// Samples the bounds, or the informed set once a solution cost is known.
pub(crate) struct InformedSampler<const D: usize> {
    start: [f64; D],
    goal: [f64; D],
    centre: [f64; D],
    frame: [[f64; D]; D],
    c_min: f64,
    lo: [f64; D],
    hi: [f64; D],
    box_measure: f64,
}

impl<const D: usize> InformedSampler<D> {
    pub(crate) fn new(start: [f64; D], goal: [f64; D], lo: [f64; D], hi: [f64; D]) -> Self {
        let c_min = euclidean(&start, &goal);
        let axis: [f64; D] = std::array::from_fn(|i| if c_min > 0.0 { (goal[i] - start[i]) / c_min } else { 0.0 });
        Self {
            start,
            goal,
            centre: std::array::from_fn(|i| 0.5 * (start[i] + goal[i])),
            frame: prolate_hyperspheroid_frame(&axis),
            c_min,
            lo,
            hi,
            box_measure: (0..D).map(|i| hi[i] - lo[i]).product(),
        }
    }

    /// Heuristic cost of the best path through `x`: `‖x − start‖ + ‖goal − x‖`.
    #[inline]
    pub(crate) fn f_hat(&self, x: &[f64; D]) -> f64 {
        euclidean(&self.start, x) + euclidean(x, &self.goal)
    }

    /// Measure of the informed set for `c_best` (infinite while there is no solution), capped
    /// by the measure of the bounds.
    pub(crate) fn measure(&self, c_best: f64) -> f64 {
        if !c_best.is_finite() {
            return self.box_measure;
        }
        let r1 = 0.5 * c_best;
        let r2 = 0.5 * (c_best * c_best - self.c_min * self.c_min).max(0.0).sqrt();
        let m = unit_ball_volume(D) * r1 * r2.powi(D as i32 - 1);
        m.min(self.box_measure)
    }

    #[inline]
    fn in_box(&self, x: &[f64; D]) -> bool {
        (0..D).all(|i| x[i] >= self.lo[i] && x[i] <= self.hi[i])
    }

    /// A uniform sample of the bounds intersected with the informed set of `c_best`, or `None`
    /// when 1000 rejection attempts in a row failed (the informed set barely meets the bounds);
    /// the caller skips the iteration then: no silent fall-back to the whole box.
    pub(crate) fn sample(&self, rng: &mut ChaCha8Rng, c_best: f64) -> Option<[f64; D]> {
        if !c_best.is_finite() {
            return Some(crate::sample_box(rng, &self.lo, &self.hi));
        }
        let direct = self.measure(c_best) < self.box_measure;
        let r1 = 0.5 * c_best;
        let r2 = 0.5 * (c_best * c_best - self.c_min * self.c_min).max(0.0).sqrt();
        for _ in 0..1000 {
            let x = if direct {
                let u: [f64; D] = sample_unit_ball(rng);
                let lu: [f64; D] = std::array::from_fn(|i| u[i] * if i == 0 { r1 } else { r2 });
                std::array::from_fn(|i| self.centre[i] + (0..D).map(|j| self.frame[i][j] * lu[j]).sum::<f64>())
            } else {
                crate::sample_box(rng, &self.lo, &self.hi)
            };
            if self.in_box(&x) && (direct || self.f_hat(&x) < c_best) {
                return Some(x);
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn informed_samples_stay_in_the_hyperspheroid_and_fill_it() {
        let s = [1.0, 2.0, 3.0];
        let g = [4.0, 6.0, 3.0]; // c_min = 5
        let sampler = InformedSampler::new(s, g, [-100.0; 3], [100.0; 3]);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let c_best = 6.0;
        let mut far = 0.0f64;
        for _ in 0..5000 {
            let x = sampler.sample(&mut rng, c_best).unwrap();
            let f = sampler.f_hat(&x);
            assert!(f <= c_best + 1e-9, "{x:?} has f = {f}");
            far = far.max(f);
        }
        assert!(far > 0.98 * c_best, "samples should reach the boundary, max f = {far}");
    }

    #[test]
    fn unit_ball_volumes() {
        assert!((unit_ball_volume(2) - std::f64::consts::PI).abs() < 1e-12);
        assert!((unit_ball_volume(3) - 4.0 / 3.0 * std::f64::consts::PI).abs() < 1e-12);
    }
}
