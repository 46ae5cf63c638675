//! Colours shared by the SVG and GIF renderers, and small formatting helpers.

/// An RGB colour.
pub(crate) type Rgb = (u8, u8, u8);

pub(crate) const FREE: Rgb = (255, 255, 255);
pub(crate) const WALL: Rgb = (34, 34, 34);
pub(crate) const EXPLORED: Rgb = (158, 202, 225);
pub(crate) const FRONTIER: Rgb = (49, 130, 189);
pub(crate) const PATH: Rgb = (230, 85, 13);
pub(crate) const START: Rgb = (44, 160, 44);
pub(crate) const GOAL: Rgb = (214, 39, 40);
pub(crate) const TREE: Rgb = (117, 107, 177);
pub(crate) const ROBOT: Rgb = (148, 52, 110);
pub(crate) const HIDDEN_WALL: Rgb = (204, 204, 204);
pub(crate) const TRAJECTORY: Rgb = (140, 86, 75);
pub(crate) const ARROW: Rgb = (99, 99, 99);
pub(crate) const SEPARATOR: Rgb = (136, 136, 136);
/// Unknown space: a warm grey, between free (white) and blocked (near black) and unlike the
/// neutral light grey of hidden walls and the blue explored ramp.
pub(crate) const UNKNOWN: Rgb = (190, 180, 150);

/// Light end of the explored-order ramp (first expansions).
const RAMP_LIGHT: Rgb = (198, 219, 239);
/// Dark end of the explored-order ramp (last expansions).
const RAMP_DARK: Rgb = (8, 69, 148);
/// Light end of the cost shading ramp (cheapest free cells).
const COST_LIGHT: Rgb = (255, 255, 255);
/// Dark end of the cost shading ramp (most expensive free cells).
const COST_DARK: Rgb = (253, 174, 97);

fn lerp(a: Rgb, b: Rgb, t: f64) -> Rgb {
    let mix = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * t).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Colour of bin `bin` of `n_bins` on the explored ramp.
pub(crate) fn ramp(bin: usize, n_bins: usize) -> Rgb {
    let t = if n_bins <= 1 { 0.0 } else { bin as f64 / (n_bins - 1) as f64 };
    lerp(RAMP_LIGHT, RAMP_DARK, t)
}

/// Colour of bin `bin` of `n_bins` on the cost ramp.
pub(crate) fn cost_ramp(bin: usize, n_bins: usize) -> Rgb {
    let t = if n_bins <= 1 { 0.0 } else { bin as f64 / (n_bins - 1) as f64 };
    lerp(COST_LIGHT, COST_DARK, t)
}

/// `#rrggbb`.
pub(crate) fn hex(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// A number with at most 3 decimals, trailing zeros trimmed, no `-0`: deterministic and short.
pub(crate) fn num(v: f64) -> String {
    let mut s = format!("{:.3}", v);
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" { "0".to_string() } else { s }
}

/// Escapes text for XML/HTML content and attribute values.
pub(crate) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            // Control characters are not allowed in XML 1.0; drop them.
            c if (c as u32) < 0x20 && !matches!(c, '\n' | '\t' | '\r') => {}
            c => out.push(c),
        }
    }
    out
}

/// Bin of position `i` among `n` items split into `n_bins` equal bins.
pub(crate) fn bin_of(i: usize, n: usize, n_bins: usize) -> usize {
    (i * n_bins).checked_div(n).map_or(0, |b| b.min(n_bins - 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn num_trims_and_rounds() {
        assert_eq!(num(1.5), "1.5");
        assert_eq!(num(2.0), "2");
        assert_eq!(num(-0.0001), "0");
        assert_eq!(num(0.1234567), "0.123");
        assert_eq!(num(-3.25), "-3.25");
    }

    #[test]
    fn escape_handles_markup() {
        assert_eq!(escape("a<b & \"c\"'"), "a&lt;b &amp; &quot;c&quot;&#39;");
        assert_eq!(escape("x\u{1}y"), "xy");
    }

    #[test]
    fn ramp_ends() {
        assert_eq!(ramp(0, 16), RAMP_LIGHT);
        assert_eq!(ramp(15, 16), RAMP_DARK);
        assert_eq!(bin_of(99, 100, 16), 15);
        assert_eq!(bin_of(0, 100, 16), 0);
    }
}
