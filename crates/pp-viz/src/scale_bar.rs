//! The scale bar of world-frame maps: a round length in metres and its label.
//!
//! ```text
//! length = mantissa · 10^exponent metres, mantissa ∈ {1, 2, 5}: the largest such value
//! with length <= 25% of the map width. Consecutive values differ by a factor of at most
//! 2.5, so length >= 25% / 2.5 = 10% of the width.
//! ```

use crate::error::{Result, VizError};

/// Fraction of the map width the bar may reach.
const MAX_FRACTION: f64 = 0.25;
/// Fraction of the map width the bar always reaches.
const MIN_FRACTION: f64 = 0.10;

/// A scale bar: `mantissa · 10^exponent` metres.
///
/// # Examples
/// ```
/// use pp_viz::ScaleBar;
/// let bar = ScaleBar::for_width(10.0).unwrap(); // a map 10 m wide
/// assert_eq!((bar.mantissa, bar.exponent, bar.metres), (2, 0, 2.0));
/// assert_eq!(bar.label(), "2 m");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaleBar {
    /// 1, 2 or 5.
    pub mantissa: u32,
    /// Power of ten of the length in metres.
    pub exponent: i32,
    /// The length in metres, `mantissa · 10^exponent`.
    pub metres: f64,
}

/// `mantissa · 10^exponent`, correctly rounded for the exponents a map uses (10^n is exact
/// in `f64` for n <= 22).
fn value(mantissa: u32, exponent: i32) -> f64 {
    if exponent >= 0 { f64::from(mantissa) * 10f64.powi(exponent) } else { f64::from(mantissa) / 10f64.powi(-exponent) }
}

impl ScaleBar {
    /// The bar for a map `width_m` metres wide: the largest 1-2-5 × 10^k length that is at
    /// most 25% of the width (so at least 10% of it).
    ///
    /// # Errors
    /// [`VizError::NonFinite`] for NaN or an infinity, [`VizError::InvalidInput`] for a width
    /// that is not `> 0` or too close to the limits of `f64` to hold the bar.
    ///
    /// # Examples
    /// ```
    /// use pp_viz::ScaleBar;
    /// assert_eq!(ScaleBar::for_width(3.0).unwrap().label(), "50 cm"); // 16.7%
    /// assert_eq!(ScaleBar::for_width(8.0).unwrap().label(), "2 m"); // 25%
    /// assert_eq!(ScaleBar::for_width(0.01).unwrap().label(), "2 mm");
    /// assert_eq!(ScaleBar::for_width(10_000.0).unwrap().label(), "2 km");
    /// assert!(ScaleBar::for_width(-1.0).is_err());
    /// ```
    pub fn for_width(width_m: f64) -> Result<Self> {
        if !width_m.is_finite() {
            return Err(VizError::NonFinite { what: "scale bar map width", value: width_m });
        }
        let bad = || VizError::InvalidInput {
            what: "scale bar map width",
            detail: format!("{width_m} m has no 1-2-5 length of 10-25% of it"),
        };
        if width_m <= 0.0 {
            return Err(bad());
        }
        let limit = width_m * MAX_FRACTION;
        // Allow rounding error in `limit` itself (e.g. 0.25 · 8 m is exactly 2 m).
        let tolerance = limit * 1e-12;
        let top = limit.log10().floor() as i32 + 1;
        for exponent in [top, top - 1, top - 2] {
            for mantissa in [5, 2, 1] {
                let metres = value(mantissa, exponent);
                if metres <= limit + tolerance && metres >= width_m * MIN_FRACTION - tolerance && metres > 0.0 {
                    return Ok(Self { mantissa, exponent, metres });
                }
            }
        }
        Err(bad())
    }

    /// The label: an integer and the unit that keeps it below 1000 (`km`, `m`, `cm`, `mm`,
    /// `µm`, `nm`), e.g. `"50 cm"`, `"2 m"`, `"10 km"`; outside nm..km scientific, `"5e-12 m"`.
    ///
    /// # Examples
    /// ```
    /// use pp_viz::ScaleBar;
    /// let bar = |mantissa, exponent| ScaleBar { mantissa, exponent, metres: 0.0 }.label();
    /// assert_eq!(bar(5, -1), "50 cm");
    /// assert_eq!(bar(1, 2), "100 m");
    /// assert_eq!(bar(2, -3), "2 mm");
    /// assert_eq!(bar(1, 4), "10 km");
    /// assert_eq!(bar(5, -12), "5e-12 m");
    /// ```
    pub fn label(&self) -> String {
        let (unit_exponent, unit) = match self.exponent {
            e if e >= 3 => (3, "km"),
            0..=2 => (0, "m"),
            -2..=-1 => (-2, "cm"),
            -3 => (-3, "mm"),
            -6..=-4 => (-6, "µm"),
            -9..=-7 => (-9, "nm"),
            e => return format!("{}e{e} m", self.mantissa),
        };
        format!("{} {unit}", value(self.mantissa, self.exponent - unit_exponent))
    }

    /// The bar's length in cells of `metres_per_cell` metres.
    ///
    /// # Examples
    /// ```
    /// let bar = pp_viz::ScaleBar::for_width(100.0).unwrap(); // 20 m
    /// assert_eq!(bar.cells(0.5), 40.0);
    /// ```
    pub fn cells(&self, metres_per_cell: f64) -> f64 {
        self.metres / metres_per_cell
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundaries_are_inclusive() {
        // 20 m wide: 25% is 5 m exactly; 50 m wide: 10% is 5 m exactly and 25% is 12.5 m -> 10 m.
        assert_eq!(ScaleBar::for_width(20.0).unwrap().metres, 5.0);
        assert_eq!(ScaleBar::for_width(50.0).unwrap().metres, 10.0);
        assert_eq!(ScaleBar::for_width(0.2).unwrap().label(), "5 cm");
    }

    #[test]
    fn extreme_widths_are_errors_not_panics() {
        assert!(ScaleBar::for_width(f64::INFINITY).is_err());
        assert!(ScaleBar::for_width(0.0).is_err());
        assert!(ScaleBar::for_width(f64::MIN_POSITIVE / 1e10).is_err());
        assert!(ScaleBar::for_width(f64::MAX).is_ok());
    }
}
