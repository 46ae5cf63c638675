//! Value parsers for command-line flags that `cargo xtask replan` and `cargo xtask chase`
//! share (clap `value_parser`s): each refuses what it cannot use with a message that quotes
//! the value and says what is expected, instead of clamping or defaulting it.

use pp_facade::grid::Cell2;

/// A count of at least 1 (`--every`, `--target-period`): 0 is refused, not taken as 1.
///
/// ```
/// use pp_cli::flags::at_least_one;
/// assert_eq!(at_least_one("7"), Ok(7));
/// assert_eq!(at_least_one(" 3 "), Ok(3));
/// assert_eq!(at_least_one("0"), Err("0: expected an integer >= 1".to_string()));
/// assert!(at_least_one("-2").unwrap_err().contains("`-2`"));
/// ```
///
/// # Errors
/// Not an unsigned integer, or 0.
pub fn at_least_one(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(0) => Err("0: expected an integer >= 1".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(format!("`{text}`: {e} (expected an integer >= 1)")),
    }
}

/// A number that `ok` accepts; `expected` says what is wanted in the error.
fn f64_where(text: &str, ok: impl Fn(f64) -> bool, expected: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if ok(v) => Ok(v),
        Ok(_) => Err(format!("{text}: expected {expected}")),
        Err(e) => Err(format!("`{text}`: {e} (expected {expected})")),
    }
}

/// A fraction in 0..=1 (`--unknown`); NaN is refused.
///
/// ```
/// use pp_cli::flags::fraction;
/// assert_eq!(fraction("0.3"), Ok(0.3));
/// assert_eq!(fraction("1"), Ok(1.0));
/// assert!(fraction("1.5").unwrap_err().contains("0..=1"));
/// assert!(fraction("NaN").is_err());
/// assert!(fraction("half").unwrap_err().contains("`half`"));
/// ```
///
/// # Errors
/// Not a number, or outside 0..=1.
pub fn fraction(text: &str) -> Result<f64, String> {
    f64_where(text, |f| (0.0..=1.0).contains(&f), "a fraction in 0..=1")
}

/// A sensor radius in cells: finite and >= 0 (the simulations clamp it to the map).
///
/// ```
/// use pp_cli::flags::radius;
/// assert_eq!(radius("1e5"), Ok(1e5));
/// assert_eq!(radius("0"), Ok(0.0));
/// for bad in ["-1", "inf", "NaN"] {
///     assert!(radius(bad).unwrap_err().contains("expected a finite radius >= 0"), "{bad}");
/// }
/// ```
///
/// # Errors
/// Not a number, negative, infinite or NaN.
pub fn radius(text: &str) -> Result<f64, String> {
    f64_where(text, |r| r.is_finite() && 0.0 <= r, "a finite radius >= 0 in cells")
}

/// A cell `X,Y` (column, row), each an unsigned integer; spaces around either are allowed.
///
/// ```
/// use pp_cli::flags::cell;
/// use pp_facade::grid::Cell2;
/// assert_eq!(cell("3, 4"), Ok(Cell2::new(3, 4)));
/// assert_eq!(cell("3"), Err("`3`: expected X,Y".to_string()));
/// assert!(cell("-1,2").unwrap_err().starts_with("`-1,2`: "));
/// ```
///
/// # Errors
/// No comma, or a side that is not a `u32`.
pub fn cell(text: &str) -> Result<Cell2, String> {
    let (x, y) = text.split_once(',').ok_or_else(|| format!("`{text}`: expected X,Y"))?;
    let p = |v: &str| v.trim().parse::<u32>().map_err(|e| format!("`{text}`: {e}"));
    Ok(Cell2::new(p(x)?, p(y)?))
}
