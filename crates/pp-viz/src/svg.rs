//! SVG pictures of a scene and one run, written as text directly (no dependency).
//!
//! Output is byte-for-byte deterministic for the same input. Files stay small on large maps,
//! and blocked regions are solid: each 4-connected region of blocked cells is one `<path>`
//! tracing its outline (outer boundary and holes, corners only), so no seams show where
//! rows meet under anti-aliasing. Unknown cells are drawn the same way in their own shade.
//! Explored cells and cost shading are one `<path>` per colour bin, outlining the bin's regions.
//!
//! Structure (ids are stable, tests and CSS can rely on them): `<rect id="background">`,
//! `<g id="cost">` (grid cost shading, one `<path>` per bin), `<g id="unknown">` (one `<path>`
//! per 4-connected region of unknown cells, `#beb496`), `<g id="explored">` (one `<path>`
//! per order bin, light = early, dark = late), `<g id="walls">` (grids: one `<path>` per
//! 4-connected region of known blocked cells; continuous scenes: obstacle shapes),
//! `<path id="tree">`, `<path id="arrows">`, `<g id="poses">` (one `<polyline>` per pose),
//! `<polyline id="trajectory">`, `<polyline id="path">`,
//! `<circle id="start">`, `<circle id="goal">`, `<text id="title">`, and below the map, for a
//! grid with [`GridScene::metres_per_cell`], `<g id="scale">` holding `<path id="scale-bar">`
//! (the bar, ends at `x = 8` and `x = 8 + length`) and `<text id="scale-label">`. Absent
//! parts are omitted.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::{Result, VizError, write_file};
use crate::outline::{class_region_paths, region_paths};
use crate::scene::{ContinuousScene, GridScene, Obstacle, Overlay, Point, Scene, arrow_strokes};
use crate::style::{self, escape, hex, num};

/// Options for [`render_svg`]. Defaults: 750 px, 16 bins, 24 px title band.
///
/// # Examples
/// ```
/// let opts = pp_viz::SvgOptions::default();
/// assert_eq!(opts.max_side_px, 750);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SvgOptions {
    /// Longer side of the map area in pixels (the `width`/`height` attributes; the picture is
    /// vector so it stays sharp at any zoom). Default 750. Must be at least 1.
    pub max_side_px: u32,
    /// Number of colour bins of the explored-order ramp (1..=256). Default 16.
    pub explored_bins: u32,
    /// Number of colour bins of the cost shading (1..=256). Default 8.
    pub cost_bins: u32,
    /// Height in pixels of the title band above the map (only when the title is non-empty). Default 24.
    pub title_px: u32,
    /// Draw the grid cell layers (cost, unknown, explored, walls) with
    /// `shape-rendering="crispEdges"`: edges snap to device pixels, so no faint light line
    /// shows where two bins of different colour meet (each region is anti-aliased on its
    /// own otherwise). Cells smaller than a pixel may then drop out when the picture is shown
    /// shrunk, so the default is `false`. Blocked regions are seamless either way.
    pub crisp_cells: bool,
}

impl Default for SvgOptions {
    fn default() -> Self {
        Self { max_side_px: 750, explored_bins: 16, cost_bins: 8, title_px: 24, crisp_cells: false }
    }
}

impl SvgOptions {
    fn validate(&self) -> Result<()> {
        if self.max_side_px == 0 {
            return Err(VizError::InvalidInput { what: "SvgOptions::max_side_px", detail: "0 pixels".into() });
        }
        for (what, bins) in
            [("SvgOptions::explored_bins", self.explored_bins), ("SvgOptions::cost_bins", self.cost_bins)]
        {
            if !(1..=256).contains(&bins) {
                return Err(VizError::InvalidInput { what, detail: format!("{bins} not in 1..=256") });
            }
        }
        Ok(())
    }
}

/// Renders a scene and a run's overlay to SVG text.
///
/// # Errors
/// Any validation error of the scene, overlay or options ([`VizError::LengthMismatch`],
/// [`VizError::IndexOutOfRange`], [`VizError::NonFinite`], [`VizError::InvalidInput`]).
///
/// # Examples
/// ```
/// use pp_viz::{GridScene, Overlay, SvgOptions, render_svg};
/// let scene = GridScene::from_ascii("...\n.#.\n...").unwrap();
/// let overlay = Overlay {
///     title: "A* <demo>".into(),
///     explored: vec![0, 1, 2, 5, 8],
///     path: vec![(0.5, 0.5), (2.5, 0.5), (2.5, 2.5)],
///     start: Some((0.5, 0.5)),
///     goal: Some((2.5, 2.5)),
///     ..Overlay::default()
/// };
/// let svg = render_svg(&scene.into(), &overlay, &SvgOptions::default()).unwrap();
/// assert!(svg.starts_with("<svg"));
/// assert!(svg.contains("<polyline id=\"path\""));
/// assert!(svg.contains("A* &lt;demo&gt;"));
/// ```
pub fn render_svg(scene: &Scene, overlay: &Overlay, opts: &SvgOptions) -> Result<String> {
    opts.validate()?;
    scene.validate()?;
    overlay.validate(scene)?;
    let (world_w, world_h) = match scene {
        Scene::Grid(g) => (f64::from(g.width), f64::from(g.height)),
        Scene::Continuous(c) => (c.max.0 - c.min.0, c.max.1 - c.min.1),
    };
    let scale = f64::from(opts.max_side_px) / world_w.max(world_h);
    let map_w = (world_w * scale).round().max(1.0);
    let map_h = (world_h * scale).round().max(1.0);
    let band = if overlay.title.is_empty() { 0.0 } else { f64::from(opts.title_px) };
    let scale_bar = match scene {
        Scene::Grid(g) => g.scale_bar().zip(g.metres_per_cell),
        Scene::Continuous(_) => None,
    };
    let scale_band = if scale_bar.is_some() { SCALE_BAND_PX } else { 0.0 };
    // Marker radius: at least 5 px, and at least 0.3 cells (grids) or 1/120 of the world (continuous).
    let min_r = if matches!(scene, Scene::Grid(_)) { 0.3 } else { world_w.max(world_h) / 120.0 };
    let marker_r = (5.0 / scale).max(min_r);

    let mut out = String::with_capacity(4096);
    let total_h = map_h + band + scale_band;
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\">",
        num(map_w),
        num(total_h),
        num(map_w),
        num(total_h)
    );
    if !overlay.title.is_empty() {
        let _ = writeln!(
            out,
            "<text id=\"title\" x=\"4\" y=\"{}\" font-family=\"sans-serif\" font-size=\"{}\">{}</text>",
            num(band * 0.75),
            num(band * 0.65),
            escape(&overlay.title)
        );
    }
    let transform = match scene {
        Scene::Grid(_) => format!("translate(0 {}) scale({})", num(band), num(scale)),
        Scene::Continuous(c) if c.y_up => format!(
            "translate(0 {}) scale({} {}) translate({} {})",
            num(band),
            num(scale),
            num(-scale),
            num(-c.min.0),
            num(-c.max.1)
        ),
        Scene::Continuous(c) => {
            format!("translate(0 {}) scale({}) translate({} {})", num(band), num(scale), num(-c.min.0), num(-c.min.1))
        }
    };
    let _ = writeln!(out, "<g id=\"map\" transform=\"{transform}\">");
    let (x0, y0) = match scene {
        Scene::Grid(_) => (0.0, 0.0),
        Scene::Continuous(c) => c.min,
    };
    let _ = writeln!(
        out,
        "<rect id=\"background\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>",
        num(x0),
        num(y0),
        num(world_w),
        num(world_h),
        hex(style::FREE)
    );
    match scene {
        Scene::Grid(g) => grid_layers(&mut out, g, overlay, opts),
        Scene::Continuous(c) => continuous_walls(&mut out, c),
    }
    overlay_layers(&mut out, overlay, marker_r);
    out.push_str("</g>\n");
    if let Some((bar, metres_per_cell)) = scale_bar {
        let length = bar.cells(metres_per_cell) * scale;
        let top = band + map_h;
        let _ = writeln!(
            out,
            "<g id=\"scale\" transform=\"translate(0 {})\">\n<path id=\"scale-bar\" d=\"M8 5v14M8 12h{}M{} 5v14\" stroke=\"{}\" stroke-width=\"2\" fill=\"none\"/>",
            num(top),
            num(length),
            num(8.0 + length),
            hex(style::WALL)
        );
        let _ = writeln!(
            out,
            "<text id=\"scale-label\" x=\"{}\" y=\"17\" font-family=\"sans-serif\" font-size=\"13\">{}</text>\n</g>",
            num(14.0 + length),
            escape(&bar.label())
        );
    }
    out.push_str("</svg>\n");
    Ok(out)
}

/// Renders like [`render_svg`] and writes the text to `path`.
///
/// # Errors
/// As [`render_svg`], plus [`VizError::Io`] naming `path`.
///
/// # Examples
/// ```
/// use pp_viz::{GridScene, Overlay, SvgOptions, write_svg};
/// let dir = std::env::temp_dir().join("pp_viz_doc_write_svg");
/// std::fs::create_dir_all(&dir).unwrap();
/// let file = dir.join("map.svg");
/// let scene = GridScene::from_ascii("..\n#.").unwrap().into();
/// write_svg(&file, &scene, &Overlay::default(), &SvgOptions::default()).unwrap();
/// assert!(std::fs::read_to_string(&file).unwrap().contains("id=\"walls\""));
/// ```
pub fn write_svg(path: &Path, scene: &Scene, overlay: &Overlay, opts: &SvgOptions) -> Result<()> {
    let text = render_svg(scene, overlay, opts)?;
    write_file(path, text.as_bytes())
}

/// Appends one `<path>` per non-empty bin, holding the outlines of the bin's 4-connected
/// regions; `bin_of_cell[i]` is the bin of cell `i` or `u16::MAX` for none.
fn bin_paths(
    out: &mut String,
    width: u32,
    height: u32,
    bin_of_cell: &[u16],
    colour: impl Fn(usize) -> String,
    n: usize,
) {
    let mut d = vec![String::new(); n];
    for (bin, region) in class_region_paths(width, height, bin_of_cell) {
        d[usize::from(bin)].push_str(&region);
    }
    for (bin, d) in d.iter().enumerate() {
        if !d.is_empty() {
            let _ = writeln!(out, "<path fill=\"{}\" d=\"{d}\"/>", colour(bin));
        }
    }
}

fn grid_layers(out: &mut String, g: &GridScene, overlay: &Overlay, opts: &SvgOptions) {
    let n = g.n_cells();
    if let Some(cost) = &g.cost {
        // Shaded: known free cells.
        let shaded = |i: usize| !g.blocked[i] && !g.is_unknown(i);
        let free = || cost.iter().enumerate().filter(|(i, _)| shaded(*i)).map(|(_, c)| *c);
        let lo = free().fold(f32::INFINITY, f32::min);
        let hi = free().fold(f32::NEG_INFINITY, f32::max);
        if lo < hi {
            let bins = opts.cost_bins as usize;
            let cell_bins: Vec<u16> = cost
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    if !shaded(i) {
                        u16::MAX
                    } else {
                        let t = f64::from((*c - lo) / (hi - lo));
                        ((t * bins as f64) as usize).min(bins - 1) as u16
                    }
                })
                .collect();
            let _ = writeln!(out, "<g id=\"cost\" fill-rule=\"evenodd\"{}>", crisp(opts));
            bin_paths(out, g.width, g.height, &cell_bins, |b| hex(style::cost_ramp(b, bins)), bins);
            out.push_str("</g>\n");
        }
    }
    if let Some(unknown) = &g.unknown {
        region_group(out, "unknown", style::UNKNOWN, &region_paths(g.width, g.height, unknown), opts);
    }
    if !overlay.explored.is_empty() {
        let bins = opts.explored_bins as usize;
        let mut cell_bins = vec![u16::MAX; n];
        let total = overlay.explored.len();
        for (i, &cell) in overlay.explored.iter().enumerate() {
            let slot = &mut cell_bins[cell as usize];
            if *slot == u16::MAX {
                *slot = style::bin_of(i, total, bins) as u16;
            }
        }
        let _ = writeln!(out, "<g id=\"explored\" fill-rule=\"evenodd\"{}>", crisp(opts));
        bin_paths(out, g.width, g.height, &cell_bins, |b| hex(style::ramp(b, bins)), bins);
        out.push_str("</g>\n");
    }
    let known_blocked: Vec<bool> = (0..n).map(|i| g.blocked[i] && !g.is_unknown(i)).collect();
    region_group(out, "walls", style::WALL, &region_paths(g.width, g.height, &known_blocked), opts);
}

/// The attribute of [`SvgOptions::crisp_cells`], with its leading space, or nothing.
fn crisp(opts: &SvgOptions) -> &'static str {
    if opts.crisp_cells { " shape-rendering=\"crispEdges\"" } else { "" }
}

/// `<g id=ID fill=COLOUR fill-rule="evenodd">` with one `<path>` per region (the group is
/// written even when empty, so `walls` is always there).
fn region_group(out: &mut String, id: &str, colour: style::Rgb, paths: &[String], opts: &SvgOptions) {
    let _ = writeln!(out, "<g id=\"{id}\" fill=\"{}\" fill-rule=\"evenodd\"{}>", hex(colour), crisp(opts));
    for d in paths {
        let _ = writeln!(out, "<path d=\"{d}\"/>");
    }
    out.push_str("</g>\n");
}

fn points_attr(points: &[Point]) -> String {
    let mut s = String::with_capacity(points.len() * 12);
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{},{}", num(p.0), num(p.1));
    }
    s
}

fn continuous_walls(out: &mut String, c: &ContinuousScene) {
    let _ = writeln!(out, "<g id=\"walls\" fill=\"{}\">", hex(style::WALL));
    for obstacle in &c.obstacles {
        match obstacle {
            Obstacle::Rect { min, max } => {
                let _ = writeln!(
                    out,
                    "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/>",
                    num(min.0),
                    num(min.1),
                    num(max.0 - min.0),
                    num(max.1 - min.1)
                );
            }
            Obstacle::Circle { centre, radius } => {
                let _ =
                    writeln!(out, "<circle cx=\"{}\" cy=\"{}\" r=\"{}\"/>", num(centre.0), num(centre.1), num(*radius));
            }
            Obstacle::Polygon(points) => {
                let _ = writeln!(out, "<polygon points=\"{}\"/>", points_attr(points));
            }
        }
    }
    out.push_str("</g>\n");
}

/// Height in pixels of the band below the map that holds the scale bar.
const SCALE_BAND_PX: f64 = 24.0;

const STROKE: &str =
    "fill=\"none\" vector-effect=\"non-scaling-stroke\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";

fn overlay_layers(out: &mut String, overlay: &Overlay, marker_r: f64) {
    if !overlay.tree_edges.is_empty() {
        let mut d = String::with_capacity(overlay.tree_edges.len() * 24);
        for (a, b) in &overlay.tree_edges {
            let _ = write!(d, "M{} {}L{} {}", num(a.0), num(a.1), num(b.0), num(b.1));
        }
        let _ =
            writeln!(out, "<path id=\"tree\" stroke=\"{}\" stroke-width=\"1\" {STROKE} d=\"{d}\"/>", hex(style::TREE));
    }
    if !overlay.arrows.is_empty() {
        let mut d = String::new();
        for strokes in overlay.arrows.iter().filter_map(arrow_strokes) {
            for (from, to) in strokes {
                let _ = write!(d, "M{} {}L{} {}", num(from.0), num(from.1), num(to.0), num(to.1));
            }
        }
        let _ = writeln!(
            out,
            "<path id=\"arrows\" stroke=\"{}\" stroke-width=\"1\" {STROKE} d=\"{d}\"/>",
            hex(style::ARROW)
        );
    }
    if !overlay.poses.is_empty() {
        out.push_str("<g id=\"poses\">\n");
        let last = (overlay.poses.len() - 1).max(1) as f64;
        for (i, pose) in overlay.poses.iter().enumerate() {
            // Light (early) to full (late) robot colour.
            let t = 0.25 + 0.75 * i as f64 / last;
            let mix = |c: u8| (255.0 - (255.0 - f64::from(c)) * t).round() as u8;
            let colour = (mix(style::ROBOT.0), mix(style::ROBOT.1), mix(style::ROBOT.2));
            let _ = writeln!(
                out,
                "<polyline stroke=\"{}\" stroke-width=\"1.5\" {STROKE} points=\"{}\"/>",
                hex(colour),
                points_attr(pose)
            );
        }
        out.push_str("</g>\n");
    }
    if !overlay.trajectory.is_empty() {
        let _ = writeln!(
            out,
            "<polyline id=\"trajectory\" stroke=\"{}\" stroke-width=\"2\" stroke-dasharray=\"4 3\" {STROKE} points=\"{}\"/>",
            hex(style::TRAJECTORY),
            points_attr(&overlay.trajectory)
        );
    }
    if !overlay.path.is_empty() {
        let _ = writeln!(
            out,
            "<polyline id=\"path\" stroke=\"{}\" stroke-width=\"2.5\" {STROKE} points=\"{}\"/>",
            hex(style::PATH),
            points_attr(&overlay.path)
        );
    }
    for (id, point, colour) in [("start", overlay.start, style::START), ("goal", overlay.goal, style::GOAL)] {
        if let Some(p) = point {
            let _ = writeln!(
                out,
                "<circle id=\"{id}\" cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\" stroke=\"#000000\" stroke-width=\"1\" vector-effect=\"non-scaling-stroke\"/>",
                num(p.0),
                num(p.1),
                num(marker_r),
                hex(colour)
            );
        }
    }
}
