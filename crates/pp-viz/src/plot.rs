//! Line charts with plotters, as SVG text or files, or PNG files: one line per series with a
//! legend, axis labels, a title, optional log axes, and the spread of each point (mean ± std)
//! as error bars or a shaded band. Text uses the embedded DejaVu Sans font (no system fonts).
//!
//! Typical uses: "time vs map size" and "nodes explored vs map size" per planner (log-log),
//! and RRT* "cost vs iterations" (log-linear).

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::prelude::*;

use crate::error::{Result, VizError};
use crate::scene::check_finite;

/// One point of a series: `y` (e.g. a mean) at `x`, with an optional spread (e.g. one standard
/// deviation) drawn as `y - spread ..= y + spread`.
///
/// # Examples
/// ```
/// use pp_viz::SeriesPoint;
/// let p = SeriesPoint { x: 100.0, y: 2.5, spread: Some(0.3) };
/// assert_eq!(p.spread, Some(0.3));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesPoint {
    /// Position on the x axis (finite; `> 0` on a log axis).
    pub x: f64,
    /// Value (finite; `> 0` on a log axis).
    pub y: f64,
    /// Half-width of the spread, `>= 0` (finite), or `None`.
    pub spread: Option<f64>,
}

/// A named line.
///
/// # Examples
/// ```
/// use pp_viz::{Series, SeriesPoint};
/// let s = Series::from_xy("A*", &[(25.0, 0.1), (50.0, 0.4)]);
/// assert_eq!(s.points[1], SeriesPoint { x: 50.0, y: 0.4, spread: None });
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend label (e.g. the planner name).
    pub name: String,
    /// Points; drawn in increasing `x` order whatever the order given.
    pub points: Vec<SeriesPoint>,
}

impl Series {
    /// A series without spread from `(x, y)` pairs.
    ///
    /// # Examples
    /// ```
    /// let s = pp_viz::Series::from_xy("Dijkstra", &[(1.0, 2.0)]);
    /// assert_eq!(s.name, "Dijkstra");
    /// ```
    pub fn from_xy(name: &str, points: &[(f64, f64)]) -> Self {
        Self {
            name: name.to_string(),
            points: points.iter().map(|&(x, y)| SeriesPoint { x, y, spread: None }).collect(),
        }
    }
}

/// How [`SeriesPoint::spread`] is drawn.
///
/// # Examples
/// ```
/// assert_eq!(pp_viz::Spread::default(), pp_viz::Spread::ErrorBars);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Spread {
    /// Not drawn.
    Hidden,
    /// A vertical bar with caps at every point (default).
    #[default]
    ErrorBars,
    /// A translucent band around the line.
    Band,
}

/// Chart options. Defaults: empty texts, linear axes, 800x500 px, error bars.
///
/// # Examples
/// ```
/// let opts = pp_viz::PlotOptions { x_log: true, y_log: true, ..Default::default() };
/// assert_eq!((opts.width, opts.height), (800, 500));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// Caption above the chart.
    pub title: String,
    /// Label of the x axis (put the unit in it, e.g. "map side (cells)").
    pub x_label: String,
    /// Label of the y axis (e.g. "time (ms)").
    pub y_label: String,
    /// Logarithmic x axis. Default `false`.
    pub x_log: bool,
    /// Logarithmic y axis. Default `false`.
    pub y_log: bool,
    /// Image width in pixels (at least 100). Default 800.
    pub width: u32,
    /// Image height in pixels (at least 100). Default 500.
    pub height: u32,
    /// How spreads are drawn. Default [`Spread::ErrorBars`].
    pub spread: Spread,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            x_log: false,
            y_log: false,
            width: 800,
            height: 500,
            spread: Spread::ErrorBars,
        }
    }
}

/// Line colours, cycled (Tableau 10).
/// Line colours: the ten of matplotlib's tab10, then ten darker ones, so the twenty planners
/// of a full comparison stay distinguishable.
const COLOURS: [RGBColor; 20] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 0),
    RGBColor(140, 60, 0),
    RGBColor(0, 90, 50),
    RGBColor(120, 0, 60),
    RGBColor(40, 40, 140),
    RGBColor(90, 90, 0),
    RGBColor(0, 100, 120),
    RGBColor(170, 0, 170),
    RGBColor(100, 50, 150),
    RGBColor(200, 160, 0),
];

fn register_fonts() -> Result<()> {
    static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| "embedded DejaVu Sans font rejected".to_string())
        })
        .clone()
        .map_err(VizError::Plot)
}

fn plot_err(e: impl std::fmt::Display) -> VizError {
    VizError::Plot(e.to_string())
}

/// A short tick label: three significant digits, no trailing zeros, exponent form beyond 1e6.
fn tick_label(v: &f64) -> String {
    let v = *v;
    if v == 0.0 || !v.is_finite() {
        return "0".to_string();
    }
    let magnitude = v.abs().log10().floor();
    if !(-4.0..6.0).contains(&magnitude) {
        return format!("{v:.2e}").replace(".00e", "e");
    }
    let decimals = (2.0 - magnitude).max(0.0) as usize;
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    s
}

/// Validated, sorted data with axis ranges.
struct Prepared {
    series: Vec<(String, Vec<SeriesPoint>)>,
    x: Range<f64>,
    y: Range<f64>,
}

fn prepare(series: &[Series], opts: &PlotOptions) -> Result<Prepared> {
    if opts.width < 100 || opts.height < 100 {
        return Err(VizError::InvalidInput {
            what: "PlotOptions size",
            detail: format!("{}x{} px, need at least 100x100", opts.width, opts.height),
        });
    }
    let mut out = Vec::with_capacity(series.len());
    let (mut x_lo, mut x_hi, mut y_lo, mut y_hi) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    let mut y_min_positive = f64::INFINITY;
    for s in series {
        let mut points = s.points.clone();
        for p in &points {
            check_finite("SeriesPoint::x", p.x)?;
            check_finite("SeriesPoint::y", p.y)?;
            if let Some(d) = p.spread {
                check_finite("SeriesPoint::spread", d)?;
                if d < 0.0 {
                    return Err(VizError::InvalidInput {
                        what: "SeriesPoint::spread",
                        detail: format!("negative spread {d} in series {:?}", s.name),
                    });
                }
            }
            for (log, v, axis) in [(opts.x_log, p.x, "x"), (opts.y_log, p.y, "y")] {
                if log && v <= 0.0 {
                    return Err(VizError::InvalidInput {
                        what: "SeriesPoint",
                        detail: format!("{axis} = {v} in series {:?} on a log axis (must be > 0)", s.name),
                    });
                }
            }
            let d = if opts.spread == Spread::Hidden { 0.0 } else { p.spread.unwrap_or(0.0) };
            x_lo = x_lo.min(p.x);
            x_hi = x_hi.max(p.x);
            y_lo = y_lo.min(p.y - d);
            y_hi = y_hi.max(p.y + d);
            y_min_positive = y_min_positive.min(p.y);
        }
        points.sort_by(|a, b| a.x.total_cmp(&b.x));
        out.push((s.name.clone(), points));
    }
    if !x_lo.is_finite() {
        // No points at all: an empty chart with a unit range.
        (x_lo, x_hi, y_lo, y_hi, y_min_positive) = (1.0, 10.0, 1.0, 10.0, 1.0);
    }
    if opts.y_log {
        y_lo = y_lo.max(y_min_positive * 0.5);
    }
    let pad = |lo: f64, hi: f64, log: bool| -> Range<f64> {
        if log {
            let (lo, hi) = if lo == hi { (lo / 2.0, hi * 2.0) } else { (lo, hi) };
            (lo / 1.15)..(hi * 1.15)
        } else {
            let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
            (lo - 0.05 * span)..(hi + 0.05 * span)
        }
    };
    Ok(Prepared { series: out, x: pad(x_lo, x_hi, opts.x_log), y: pad(y_lo, y_hi, opts.y_log) })
}

/// A log axis. plotters labels only powers of the base inside the range, so a range of less
/// than two decades (map sides 25..500) uses base 2 to get several labels.
fn log_axis(range: &Range<f64>) -> LogCoord<f64> {
    let base = if range.end / range.start < 100.0 { 2.0 } else { 10.0 };
    range.clone().log_scale().base(base).into()
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, data: &Prepared, opts: &PlotOptions) -> Result<()>
where
    DB::ErrorType: 'static,
{
    match (opts.x_log, opts.y_log) {
        (false, false) => draw_with(root, data.x.clone(), data.y.clone(), data, opts),
        (true, false) => draw_with(root, log_axis(&data.x), data.y.clone(), data, opts),
        (false, true) => draw_with(root, data.x.clone(), log_axis(&data.y), data, opts),
        (true, true) => draw_with(root, log_axis(&data.x), log_axis(&data.y), data, opts),
    }
}

fn draw_with<DB, X, Y>(root: DrawingArea<DB, Shift>, x: X, y: Y, data: &Prepared, opts: &PlotOptions) -> Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    root.fill(&WHITE).map_err(plot_err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(&opts.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x, y)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_labels(12)
        .y_labels(10)
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .x_desc(opts.x_label.as_str())
        .y_desc(opts.y_label.as_str())
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(plot_err)?;
    for (i, (name, points)) in data.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let clamp_lo = |v: f64| if opts.y_log { v.max(data.y.start) } else { v };
        if opts.spread == Spread::Band && points.iter().any(|p| p.spread.is_some()) {
            let mut outline: Vec<(f64, f64)> = points.iter().map(|p| (p.x, p.y + p.spread.unwrap_or(0.0))).collect();
            outline.extend(points.iter().rev().map(|p| (p.x, clamp_lo(p.y - p.spread.unwrap_or(0.0)))));
            chart.draw_series(std::iter::once(Polygon::new(outline, colour.mix(0.2).filled()))).map_err(plot_err)?;
        }
        if opts.spread == Spread::ErrorBars {
            let bars = points.iter().filter_map(|p| p.spread.map(|d| (p.x, clamp_lo(p.y - d), p.y + d)));
            for (x, lo, hi) in bars {
                chart
                    .draw_series(std::iter::once(PathElement::new(vec![(x, lo), (x, hi)], colour)))
                    .map_err(plot_err)?;
                for end in [lo, hi] {
                    let cap = EmptyElement::at((x, end)) + PathElement::new(vec![(-4, 0), (4, 0)], colour);
                    chart.draw_series(std::iter::once(cap)).map_err(plot_err)?;
                }
            }
        }
        chart
            .draw_series(LineSeries::new(points.iter().map(|p| (p.x, p.y)), colour.stroke_width(2)))
            .map_err(plot_err)?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        chart.draw_series(points.iter().map(|p| Circle::new((p.x, p.y), 3, colour.filled()))).map_err(plot_err)?;
    }
    if !data.series.is_empty() {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(plot_err)?;
    }
    root.present().map_err(plot_err)?;
    Ok(())
}

/// Renders a line chart to SVG text (deterministic for the same input).
///
/// # Errors
/// [`VizError::NonFinite`] or [`VizError::InvalidInput`] for bad points (a value `<= 0` on a log
/// axis names the series), a size below 100 px; [`VizError::Plot`] if plotters fails.
///
/// # Examples
/// ```
/// use pp_viz::{PlotOptions, Series, SeriesPoint, line_chart_svg};
/// let astar = Series {
///     name: "A*".into(),
///     points: vec![
///         SeriesPoint { x: 25.0, y: 0.02, spread: Some(0.005) },
///         SeriesPoint { x: 100.0, y: 0.4, spread: Some(0.05) },
///     ],
/// };
/// let opts = PlotOptions { title: "time vs size".into(), x_log: true, y_log: true, ..Default::default() };
/// let svg = line_chart_svg(&[astar], &opts).unwrap();
/// assert!(svg.contains("time vs size") && svg.contains("A*"));
/// ```
pub fn line_chart_svg(series: &[Series], opts: &PlotOptions) -> Result<String> {
    let data = prepare(series, opts)?;
    register_fonts()?;
    let mut text = String::new();
    draw(SVGBackend::with_string(&mut text, (opts.width, opts.height)).into_drawing_area(), &data, opts)?;
    Ok(text)
}

/// Renders a line chart and writes it as SVG to `path`.
///
/// # Errors
/// As [`line_chart_svg`], plus [`VizError::Io`] naming `path`.
///
/// # Examples
/// ```
/// use pp_viz::{PlotOptions, Series, write_line_chart_svg};
/// let file = std::env::temp_dir().join("pp_viz_doc_chart.svg");
/// write_line_chart_svg(&file, &[Series::from_xy("A*", &[(1.0, 1.0), (2.0, 4.0)])], &PlotOptions::default()).unwrap();
/// assert!(std::fs::read_to_string(&file).unwrap().starts_with("<svg"));
/// ```
pub fn write_line_chart_svg(path: &Path, series: &[Series], opts: &PlotOptions) -> Result<()> {
    let text = line_chart_svg(series, opts)?;
    crate::error::write_file(path, text.as_bytes())
}

/// Renders a line chart and writes it as PNG to `path`.
///
/// # Errors
/// As [`line_chart_svg`]; a file that cannot be written is reported as [`VizError::Io`] when
/// the directory is missing, otherwise as [`VizError::Plot`] (plotters owns the writing).
///
/// # Examples
/// ```
/// use pp_viz::{PlotOptions, Series, write_line_chart_png};
/// let file = std::env::temp_dir().join("pp_viz_doc_chart.png");
/// write_line_chart_png(&file, &[Series::from_xy("A*", &[(1.0, 1.0), (2.0, 4.0)])], &PlotOptions::default()).unwrap();
/// assert_eq!(&std::fs::read(&file).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
/// ```
pub fn write_line_chart_png(path: &Path, series: &[Series], opts: &PlotOptions) -> Result<()> {
    let data = prepare(series, opts)?;
    register_fonts()?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty())
        && !dir.is_dir()
    {
        return Err(VizError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "parent directory does not exist"),
        });
    }
    draw(BitMapBackend::new(path, (opts.width, opts.height)).into_drawing_area(), &data, opts)
}

#[cfg(test)]
mod tests {
    use super::tick_label;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(&100.0), "100");
        assert_eq!(tick_label(&25.0), "25");
        assert_eq!(tick_label(&0.125), "0.125");
        assert_eq!(tick_label(&2.5), "2.5");
        assert_eq!(tick_label(&0.0), "0");
        assert_eq!(tick_label(&3.0e7), "3e7");
        assert_eq!(tick_label(&-40.0), "-40");
    }
}
