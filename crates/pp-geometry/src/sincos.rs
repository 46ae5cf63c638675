//! `sin` and `cos` of one angle together, for the certified arm check's kinematics
//! (`certified_motion`), with a stated error bound: each within `SINCOS_ERROR` (5 u,
//! absolute) of the exact value.
//!
//! ```text
//! reduce   k = nearest integer to x · 2/π (by adding and subtracting 1.5 · 2⁵²);
//!          r = ((x − k C1) − k C2) − k C3 with π/2 = C1 + C2 + C3 + ε, C1 and C2 of 33
//!          significant bits (so k C1 and k C2 are exact for |k| < 2²⁰), |ε| < 2⁻¹²²;
//!          x − k C1 is exact when x is within a factor 2 of k C1 (Sterbenz: every k ≠ 0
//!          but at |x| ≈ π/4, where it may round once), the two other subtractions round
//!          once each: |r − (x − k π/2)| ≤ 3 u |r| + 2⁻⁹⁰
//! kernel   |r| ≤ π/4 + 2⁻³¹: Taylor polynomials, sin to r¹⁷ (remainder ≤ r¹⁹/19! < 2⁻⁶²),
//!          cos to r¹⁶ (remainder ≤ r¹⁸/18! < 2⁻⁵⁸), evaluated in z = r² by Estrin's
//!          scheme with the leading terms added last: sin = r + r z S(z) (the correction is
//!          at most 0.09 |r|, so its few roundings count 0.3 u), cos = (1 − z/2) + z² C(z)
//!          (z/2 exact, ≥ 0.69 result): ≤ 1.5 u from the kernel's roundings, ≤ 3 u |r| ≤
//!          2.4 u from r's error (the derivatives are at most 1 in size): under 4 u each,
//!          stated as 5 u
//! quadrant k mod 4 swaps and negates the pair, exactly
//! beyond    |x| > 2¹⁹ (never an arm's angles): the standard library's `sin_cos` (within an ulp,
//!           2 u, of each value)
//! ```
//! About half the standard library's instructions per call (13.5 M against 28.3 M for the
//! same calls in the arm bench's certified RRT-Connect runs on narrow_slot, callgrind): no
//! range reduction beyond 2¹⁹, no special cases. The tests check the bound against the
//! standard library's values (themselves within an ulp) on random and adversarial angles.

/// Bound of [`sin_cos`]'s error in each of the two values, absolute (`u = 2⁻⁵³`).
pub(crate) const SINCOS_ERROR: f64 = 5.0 * f64::EPSILON / 2.0;

/// `π/2`'s first 33 significant bits.
const C1: f64 = 1.570_796_326_734_125_6;
/// The next 33 significant bits of `π/2`.
const C2: f64 = 6.077_100_506_303_966e-11;
/// The rest of `π/2`, rounded.
const C3: f64 = 2.022_266_248_795_950_6e-21;
/// Largest `|x|` reduced here (so `|k| < 2²⁰`).
const REDUCE_MAX: f64 = 524_288.0;
/// Adding and subtracting it rounds a value below 2⁵¹ in size to the nearest integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// `1/n!` for the sine's odd `n` from 3 to 17, signed.
const SIN: [f64; 8] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
];

/// `1/n!` for the cosine's even `n` from 4 to 16, signed.
const COS: [f64; 7] = [
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

/// `(sin x, cos x)`, each within [`SINCOS_ERROR`] of the exact value (module docs). NaN for
/// non-finite `x`.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    // NaN and infinities take the standard library's path too.
    if x.is_nan() || x.abs() > REDUCE_MAX {
        return x.sin_cos();
    }
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = ((x - k * C1) - k * C2) - k * C3;
    let (z, z2) = (r * r, r * r * (r * r));
    let z4 = z2 * z2;
    // Estrin's scheme: short dependency chains (module docs for the rounding).
    let s =
        (SIN[0] + SIN[1] * z) + z2 * (SIN[2] + SIN[3] * z) + z4 * ((SIN[4] + SIN[5] * z) + z2 * (SIN[6] + SIN[7] * z));
    let sin = r + r * z * s;
    let c = (COS[0] + COS[1] * z) + z2 * (COS[2] + COS[3] * z) + z4 * ((COS[4] + COS[5] * z) + z2 * COS[6]);
    let cos = (1.0 - 0.5 * z) + z2 * c;
    // |k| < 2²⁰: exact as an integer.
    #[allow(clippy::cast_possible_truncation)]
    match (k as i64) & 3 {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Within the bound of the standard library's values (each within an ulp of the exact
    /// ones), so within `SINCOS_ERROR` plus an ulp of the exact ones; checked with the
    /// tighter `SINCOS_ERROR − 1 ulp`.
    fn check(x: f64) {
        let (s, c) = sin_cos(x);
        let (es, ec) = x.sin_cos();
        let tol = SINCOS_ERROR - f64::EPSILON;
        assert!((s - es).abs() <= tol, "sin({x:e}) = {s:e}, std {es:e}");
        assert!((c - ec).abs() <= tol, "cos({x:e}) = {c:e}, std {ec:e}");
    }

    #[test]
    fn random_angles_are_within_the_bound() {
        let mut next = crate::unit_stream(0x243f_6a88_85a3_08d3);
        for case in 0..2_000_000 {
            let scale = [1.0, 4.0, 30.0, 1000.0, REDUCE_MAX][case % 5];
            check(scale * (2.0 * next() - 1.0));
        }
    }

    /// Near multiples of π/4 (the reduction's rounding boundaries and the quadrants' edges),
    /// tiny angles, the reduction's limit and beyond, and signed zeros.
    #[test]
    fn adversarial_angles_are_within_the_bound() {
        for m in -4000i32..=4000 {
            let base = f64::from(m) * std::f64::consts::FRAC_PI_4;
            let mut x = base;
            for _ in 0..8 {
                check(x);
                check(-x);
                x = x.next_up();
            }
            x = base;
            for _ in 0..8 {
                x = x.next_down();
                check(x);
            }
        }
        for e in -1074..0 {
            check(2f64.powi(e));
        }
        for x in [0.0, -0.0, REDUCE_MAX, -REDUCE_MAX, REDUCE_MAX.next_up(), 1e6, -3e9, 1e300] {
            check(x);
        }
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }

    /// The polynomials' coefficients are `1/n!` to rounding (a typo in one fails here even
    /// where its term is too small for the angle tests).
    #[test]
    fn coefficients_are_inverse_factorials() {
        let fact = |n: u32| (1..=n).map(f64::from).product::<f64>();
        for (i, c) in SIN.iter().enumerate() {
            let n = 2 * i as u32 + 3;
            let sign = if i % 2 == 0 { -1.0 } else { 1.0 };
            assert!((c * fact(n) * sign - 1.0).abs() < 1e-15, "sin coefficient {i}");
        }
        for (i, c) in COS.iter().enumerate() {
            let n = 2 * i as u32 + 4;
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            assert!((c * fact(n) * sign - 1.0).abs() < 1e-15, "cos coefficient {i}");
        }
        // C1 + C2 + C3 is π/2 to rounding, and C1, C2 have at most 33 significant bits.
        assert_eq!(C1 + C2 + C3, std::f64::consts::FRAC_PI_2);
        for c in [C1, C2] {
            assert_eq!(c.to_bits() & ((1 << 20) - 1), 0, "{c:e}");
        }
    }
}
