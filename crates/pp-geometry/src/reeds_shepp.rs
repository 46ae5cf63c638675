//! Reeds–Shepp paths: the shortest paths of a car with minimum turning radius `R` that may
//! drive forward and in reverse (Reeds and Shepp 1990, "Optimal paths for a car that goes
//! both forwards and backwards").
//!
//! The shortest path is one of 48 words of at most five segments and two cusps. They come
//! from nine closed-form formulas of the paper (numbered as there) for a path that starts
//! with a left arc forward, under three symmetries:
//!
//! ```text
//! formula  base word (lengths t, u, v; + forward, - reverse)   family
//! 8.1      L+ S+ L+                                             CSC
//! 8.2      L+ S+ R+                                             CSC
//! 8.3/8.4  L+ R- L±                                             C|C|C, C|CC (CC|C backwards)
//! 8.7      L+ R+u L-u R-                                        CC|CC
//! 8.8      L+ R-u L-u R+                                        C|CC|C
//! 8.9      L+ R-(π/2) S- L-                                     C|C(π/2)SC (CSC(π/2)|C backwards)
//! 8.10     L+ R-(π/2) S- R-                                     C|C(π/2)SC (CSC(π/2)|C backwards)
//! 8.11     L+ R-(π/2) S- L-(π/2) R+                             C|C(π/2)SC(π/2)|C
//!
//! goal (x, y, φ) in the start frame, R = 1:
//!   timeflip  (-x,  y, -φ): every gear reversed
//!   reflect   ( x, -y, -φ): L and R swapped
//!   backwards (x cos φ + y sin φ, x sin φ - y cos φ, φ): the segments in reverse order
//! ```
//!
//! Each formula is solved for the transformed goal and the word transformed back; the
//! shortest of all candidates is the answer (the paper's theorem: one of them is optimal).
//!
//! # Examples
//! ```
//! use pp_geometry::reeds_shepp::reeds_shepp_path;
//! use pp_geometry::se2::Pose2;
//! // Straight back: one reverse segment.
//! let p = reeds_shepp_path(Pose2::new(1.0, 1.0, 0.0), Pose2::new(-2.0, 1.0, 0.0), 1.0).unwrap();
//! assert!((p.length() - 3.0).abs() < 1e-12);
//! assert!(p.cusps().is_empty());
//! ```
//!
//! # Complexity
//! O(1): 44 formula evaluations.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::se2::{CurveError, CurvePath, CurveSegment, Gear, Pose2, Steer, check_pose, check_radius, normalized_goal};

/// Tolerance for "non-negative" lengths and for formula domains, in units of `R`.
const ZERO: f64 = 1e-12;

/// Angle in `[-π, π]` (the convention of the paper's formulas).
fn m(a: f64) -> f64 {
    let v = a % std::f64::consts::TAU;
    if v < -PI {
        v + std::f64::consts::TAU
    } else if v > PI {
        v - std::f64::consts::TAU
    } else {
        v
    }
}

fn polar(x: f64, y: f64) -> (f64, f64) {
    (x.hypot(y), y.atan2(x))
}

/// A candidate word in normalized units: up to five segments, signed lengths (negative:
/// reverse).
#[derive(Debug, Clone, Copy)]
struct Word {
    steers: [Steer; 5],
    lengths: [f64; 5],
    n: usize,
}

impl Word {
    fn new(steers: &[Steer], lengths: &[f64]) -> Word {
        let mut w = Word { steers: [Steer::Straight; 5], lengths: [0.0; 5], n: steers.len() };
        w.steers[..steers.len()].copy_from_slice(steers);
        w.lengths[..lengths.len()].copy_from_slice(lengths);
        w
    }

    fn length(&self) -> f64 {
        self.lengths[..self.n].iter().map(|l| l.abs()).sum()
    }

    fn timeflip(mut self) -> Word {
        for l in &mut self.lengths[..self.n] {
            *l = -*l;
        }
        self
    }

    fn reflect(mut self) -> Word {
        for s in &mut self.steers[..self.n] {
            *s = match *s {
                Steer::Left => Steer::Right,
                Steer::Right => Steer::Left,
                Steer::Straight => Steer::Straight,
            };
        }
        self
    }

    fn backwards(mut self) -> Word {
        self.steers[..self.n].reverse();
        self.lengths[..self.n].reverse();
        self
    }
}

use Steer::{Left as L, Right as R, Straight as S};

/// 8.1: L+ S+ L+.
fn lp_sp_lp(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (u, t) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if t < -ZERO {
        return None;
    }
    let v = m(phi - t);
    (v >= -ZERO).then(|| Word::new(&[L, S, L], &[t, u, v]))
}

/// 8.2: L+ S+ R+.
fn lp_sp_rp(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (u1, t1) = polar(x + phi.sin(), y - 1.0 - phi.cos());
    let u1 = u1 * u1;
    if u1 < 4.0 {
        return None;
    }
    let u = (u1 - 4.0).sqrt();
    let t = m(t1 + 2.0f64.atan2(u));
    let v = m(t - phi);
    (t >= -ZERO && v >= -ZERO).then(|| Word::new(&[L, S, R], &[t, u, v]))
}

/// 8.3/8.4: L+ R- L (the last arc either way).
fn lp_rm_l(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (u1, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if u1 > 4.0 {
        return None;
    }
    let u = -2.0 * (0.25 * u1).asin();
    let t = m(theta + 0.5 * u + PI);
    let v = m(phi - t + u);
    (t >= -ZERO && u <= ZERO).then(|| Word::new(&[L, R, L], &[t, u, v]))
}

/// The shared last step of 8.7 and 8.8: the first and last arcs from the middle ones.
fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> (f64, f64) {
    let delta = m(u - v);
    let a = u.sin() - delta.sin();
    let b = u.cos() - delta.cos() - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (delta.cos() - v.cos() - u.cos()) + 3.0;
    let tau = if t2 < 0.0 { m(t1 + PI) } else { m(t1) };
    (tau, m(tau - u + v - phi))
}

/// 8.7: L+ R+ L- R- (middle arcs of equal length).
fn lp_rup_lum_rm(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = 0.25 * (2.0 + xi.hypot(eta));
    if rho > 1.0 {
        return None;
    }
    let u = rho.acos();
    let (t, v) = tau_omega(u, -u, xi, eta, phi);
    (t >= -ZERO && v <= ZERO).then(|| Word::new(&[L, R, L, R], &[t, u, -u, v]))
}

/// 8.8: L+ R- L- R+ (middle arcs of equal length).
fn lp_rum_lum_rp(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if !(0.0..=1.0).contains(&rho) {
        return None;
    }
    let u = -rho.acos();
    if u < -0.5 * PI {
        return None;
    }
    let (t, v) = tau_omega(u, u, xi, eta, phi);
    (t >= -ZERO && v >= -ZERO).then(|| Word::new(&[L, R, L, R], &[t, u, u, v]))
}

/// 8.9: L+ R-(π/2) S- L-.
fn lp_rm_sm_lm(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (rho, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if rho < 2.0 {
        return None;
    }
    let r = (rho * rho - 4.0).sqrt();
    let u = 2.0 - r;
    let t = m(theta + r.atan2(-2.0));
    let v = m(phi - 0.5 * PI - t);
    (t >= -ZERO && u <= ZERO && v <= ZERO).then(|| Word::new(&[L, R, S, L], &[t, -FRAC_PI_2, u, v]))
}

/// 8.10: L+ R-(π/2) S- R-.
fn lp_rm_sm_rm(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (rho, theta) = polar(-eta, xi);
    if rho < 2.0 {
        return None;
    }
    let t = theta;
    let u = 2.0 - rho;
    let v = m(t + 0.5 * PI - phi);
    (t >= -ZERO && u <= ZERO && v <= ZERO).then(|| Word::new(&[L, R, S, R], &[t, -FRAC_PI_2, u, v]))
}

/// 8.11: L+ R-(π/2) S- L-(π/2) R+.
fn lp_rm_s_lm_rp(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (rho, _) = polar(xi, eta);
    if rho < 2.0 {
        return None;
    }
    let u = 4.0 - (rho * rho - 4.0).sqrt();
    if u > ZERO {
        return None;
    }
    let t = m(((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta));
    let v = m(t - phi);
    (t >= -ZERO && v >= -ZERO).then(|| Word::new(&[L, R, S, L, R], &[t, -FRAC_PI_2, u, -FRAC_PI_2, v]))
}

type Formula = fn(f64, f64, f64) -> Option<Word>;

/// The formulas, and whether their word family needs the backwards symmetry (the others are
/// their own reversal).
const FORMULAS: [(Formula, bool); 8] = [
    (lp_sp_lp, false),
    (lp_sp_rp, false),
    (lp_rm_l, true),
    (lp_rup_lum_rm, false),
    (lp_rum_lum_rp, false),
    (lp_rm_sm_lm, true),
    (lp_rm_sm_rm, true),
    (lp_rm_s_lm_rp, false),
];

/// Calls `emit` with every candidate word for the normalized goal `(x, y, φ)`.
fn candidates(x: f64, y: f64, phi: f64, mut emit: impl FnMut(Word)) {
    let (sp, cp) = phi.sin_cos();
    let (xb, yb) = (x * cp + y * sp, x * sp - y * cp);
    for (formula, backwards) in FORMULAS {
        let frames: &[(f64, f64, bool)] = if backwards { &[(x, y, false), (xb, yb, true)] } else { &[(x, y, false)] };
        for &(gx, gy, back) in frames {
            let finish = |w: Word| if back { w.backwards() } else { w };
            if let Some(w) = formula(gx, gy, phi) {
                emit(finish(w));
            }
            if let Some(w) = formula(-gx, gy, -phi) {
                emit(finish(w.timeflip()));
            }
            if let Some(w) = formula(gx, -gy, -phi) {
                emit(finish(w.reflect()));
            }
            if let Some(w) = formula(-gx, -gy, phi) {
                emit(finish(w.timeflip().reflect()));
            }
        }
    }
}

fn shortest(x: f64, y: f64, phi: f64) -> Option<Word> {
    let mut best: Option<Word> = None;
    candidates(x, y, phi, |w| {
        if best.is_none_or(|b| w.length() < b.length()) {
            best = Some(w);
        }
    });
    best
}

fn to_path(start: Pose2, radius: f64, w: &Word) -> CurvePath {
    let segments = (0..w.n)
        .filter(|&i| w.lengths[i].abs() > ZERO)
        .map(|i| CurveSegment {
            steer: w.steers[i],
            gear: if w.lengths[i] < 0.0 { Gear::Reverse } else { Gear::Forward },
            length: w.lengths[i].abs() * radius,
        })
        .collect();
    CurvePath::from_valid(start, radius, segments)
}

/// The shortest path from `start` to `goal` for a car with turning radius `radius` that may
/// reverse.
///
/// # Errors
/// [`CurveError::NonFinite`] for a NaN or infinite number, [`CurveError::NonPositiveRadius`].
///
/// ```
/// use pp_geometry::{reeds_shepp::reeds_shepp_path, se2::Pose2};
/// // Parallel parking one car length to the side: forward and reverse arcs with cusps.
/// let goal = Pose2::new(0.0, 1.0, 0.0);
/// let p = reeds_shepp_path(Pose2::new(0.0, 0.0, 0.0), goal, 2.0).unwrap();
/// assert!(p.end().error(goal) < 1e-9);
/// assert!(!p.cusps().is_empty());
/// ```
pub fn reeds_shepp_path(start: Pose2, goal: Pose2, radius: f64) -> Result<CurvePath, CurveError> {
    check_pose("start", start)?;
    check_pose("goal", goal)?;
    check_radius(radius)?;
    let (x, y, phi) = normalized_goal(start, goal, radius);
    // Cannot be None: the CSC and CCC formulas cover every goal (the paper's theorem).
    let w = shortest(x, y, phi).unwrap_or(Word::new(&[], &[]));
    Ok(to_path(start, radius, &w))
}

/// Every candidate path the formulas give from `start` to `goal` (each a valid path ending at
/// the goal; the shortest is [`reeds_shepp_path`]). Used by tests and by planners that want
/// the next-best shot when the shortest collides.
///
/// # Errors
/// As [`reeds_shepp_path`].
///
/// ```
/// use pp_geometry::{reeds_shepp::reeds_shepp_candidates, se2::Pose2};
/// let goal = Pose2::new(3.0, 2.0, 1.0);
/// let all = reeds_shepp_candidates(Pose2::new(0.0, 0.0, 0.0), goal, 1.0).unwrap();
/// assert!(all.len() > 4);
/// assert!(all.iter().all(|p| p.end().error(goal) < 1e-9));
/// ```
pub fn reeds_shepp_candidates(start: Pose2, goal: Pose2, radius: f64) -> Result<Vec<CurvePath>, CurveError> {
    check_pose("start", start)?;
    check_pose("goal", goal)?;
    check_radius(radius)?;
    let (x, y, phi) = normalized_goal(start, goal, radius);
    let mut out = Vec::new();
    candidates(x, y, phi, |w| out.push(to_path(start, radius, &w)));
    out.sort_by(|a, b| a.length().total_cmp(&b.length()));
    Ok(out)
}

/// The length of [`reeds_shepp_path`] without building it (no allocation). Non-finite input
/// gives NaN or infinity rather than an error, so it can sit in a heuristic's inner loop.
///
/// ```
/// use pp_geometry::{reeds_shepp::reeds_shepp_length, se2::Pose2};
/// let l = reeds_shepp_length(Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.0, 2.0, std::f64::consts::PI), 1.0);
/// assert!((l - std::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn reeds_shepp_length(start: Pose2, goal: Pose2, radius: f64) -> f64 {
    let (x, y, phi) = normalized_goal(start, goal, radius);
    shortest(x, y, phi).map_or(f64::NAN, |w| w.length() * radius)
}
