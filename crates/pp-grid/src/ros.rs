//! ROS `map_server` maps: a YAML description plus a PGM or PNG image, or a bare image.
//!
//! ```text
//! image: room.pgm              # relative to the YAML file's folder
//! resolution: 0.05             # metres per cell
//! origin: [-1.0, -2.0, 0.0]    # pose (x, y, yaw) of the LOWER-left pixel, metres / radians
//! occupied_thresh: 0.65
//! free_thresh: 0.196
//! negate: 0                    # optional here (default 0)
//! mode: trinary                # optional: trinary (default), scale, raw
//! ```
//!
//! Pixel value `v` of an image with maximum value `maxval` (255 for 8-bit) becomes an
//! occupancy probability, then a cell, as in `map_server`:
//!
//! ```text
//! p = (maxval − v) / maxval          (negate: p = v / maxval; colour and alpha: occupancy_from_image)
//! trinary:  p > occupied_thresh → blocked;  p < free_thresh → free;  otherwise unknown
//! scale:    as trinary, but "unknown" cells are free with occupancy o = 99·(p − free)/(occ − free)
//! raw:      o = round(255 · v / maxval);  0 ≤ o < 100 free (occupancy o),  o = 100 blocked,  o > 100 unknown
//! occupancy o (scale, raw) → cost multiplier 1 + round((max_cost − 1) · o / 100)
//! unknown → blocked unless RosReadOptions::unknown_is_blocked is false (then free, cost 1)
//! ```
//!
//! Image row 0 is the top row, which is our `y = 0`: no flipping. `origin` refers to the
//! bottom-left corner of the bottom-left pixel, so [`RosMapInfo::cell_to_world`] maps cell
//! `(x, y)` to `origin + R(yaw) · ((x + ½)·res, (height − y − ½)·res)`.
//!
//! Supported images: binary (`P5`) and ASCII (`P2`) PGM with `maxval` up to 65535 (16-bit
//! samples big-endian) and `#` comments; PNG grey, grey + alpha, RGB, RGBA or palette, 1 to
//! 16 bits ([`parse_png`]), told apart from PGM by its signature. [`read_ros_map_full`] and
//! [`read_image_map`] (a bare image) also return which cells are unknown ([`RosMap`]).
//! The YAML is read completely, as map_server's yaml-cpp reads it ([`parse_ros_yaml`]:
//! block or flow style, comments, quotes, document markers); other keys are ignored. All
//! errors name the file and line.
//!
//! ```
//! use pp_grid::ros::{occupancy_from_pgm, parse_pgm, parse_ros_yaml, RosReadOptions};
//! use pp_grid::{Cell2, GridLimits};
//! let yaml = parse_ros_yaml("image: m.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n\
//!     occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n", "m.yaml").unwrap();
//! let pgm = parse_pgm(b"P2\n3 1\n255\n0 254 205\n", "m.pgm", GridLimits::DEFAULT).unwrap();
//! let (grid, info) = occupancy_from_pgm(&pgm, &yaml, &RosReadOptions::default()).unwrap();
//! assert!(grid.is_blocked(Cell2::new(0, 0)) && !grid.is_blocked(Cell2::new(1, 0)));
//! assert!(grid.is_blocked(Cell2::new(2, 0))); // unknown (205) counts as blocked by default
//! assert_eq!(info.cell_to_world(Cell2::new(1, 0)), (1.75, 2.25));
//! assert_eq!(info.world_to_cell(1.75, 2.25), Some(Cell2::new(1, 0)));
//! ```

mod image;
mod yaml;

pub use image::{ImageChannels, MapImage, PNG_SIGNATURE, parse_image, parse_png, write_png};
pub use yaml::MAX_YAML_DEPTH;

use crate::files::{quote, read_bytes, read_text, write_bytes};
use crate::{Cell2, Grid2, GridError, GridLimits};
use std::path::{Path, PathBuf};

/// Smallest `resolution` accepted, metres per cell (a micrometre): finer values make every
/// world ↔ cell conversion lose its precision and are refused as input errors.
pub const MIN_RESOLUTION: f64 = 1e-6;

/// Largest `resolution` accepted, metres per cell (1000 km), so a map's extent stays far
/// from overflowing f64.
pub const MAX_RESOLUTION: f64 = 1e6;

/// Largest magnitude of an `origin` coordinate (metres) or of its yaw (radians).
pub const MAX_ORIGIN: f64 = 1e9;

/// How `map_server` turns pixel values into occupancy (the YAML `mode` key).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum RosMapMode {
    /// Free, occupied or unknown by the two thresholds (the default).
    #[default]
    Trinary,
    /// Between the thresholds the occupancy is scaled linearly (our cost multipliers).
    Scale,
    /// The pixel value is the occupancy percentage itself.
    Raw,
}

/// The contents of a `map_server` YAML file.
///
/// ```
/// use pp_grid::ros::{parse_ros_yaml, RosMapMode};
/// let y = parse_ros_yaml("image: 'a b.pgm'\nresolution: 0.1\norigin: [0, 0, 0]\n\
///     occupied_thresh: 0.7\nfree_thresh: 0.2\nmode: scale  # comment\n", "a.yaml").unwrap();
/// assert_eq!((y.image.as_str(), y.mode, y.negate), ("a b.pgm", RosMapMode::Scale, false));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RosMapYaml {
    /// The image file, relative to the YAML file's folder ([`read_ros_map_with`] refuses one
    /// outside it).
    pub image: String,
    /// Metres per cell, in [[`MIN_RESOLUTION`], [`MAX_RESOLUTION`]].
    pub resolution: f64,
    /// Pose `[x, y, yaw]` of the lower-left pixel: metres, metres, radians.
    pub origin: [f64; 3],
    /// Occupancy probability above which a cell is occupied, in `[0, 1]`.
    pub occupied_thresh: f64,
    /// Occupancy probability below which a cell is free, in `[0, 1]`, ≤ `occupied_thresh`.
    pub free_thresh: f64,
    /// Whether white means occupied (`p = v / maxval`). Default: false.
    pub negate: bool,
    /// How pixel values are interpreted. Default: [`RosMapMode::Trinary`].
    pub mode: RosMapMode,
}

/// map_server's default `occupied_thresh` (its `map_saver` writes it; Nav2's docs use it).
pub const DEFAULT_OCCUPIED_THRESH: f64 = 0.65;

/// map_server's default `free_thresh` (ROS 1 `map_saver`'s; Nav2's `map_saver` writes 0.25).
pub const DEFAULT_FREE_THRESH: f64 = 0.196;

impl RosMapYaml {
    /// The description of a bare image with map_server's defaults: thresholds
    /// [`DEFAULT_OCCUPIED_THRESH`] and [`DEFAULT_FREE_THRESH`], no `negate`, `trinary`.
    ///
    /// ```
    /// let y = pp_grid::ros::RosMapYaml::for_image("m.png", 0.05, [-1.0, 2.0, 0.0]);
    /// assert_eq!((y.occupied_thresh, y.free_thresh, y.negate), (0.65, 0.196, false));
    /// ```
    #[must_use]
    pub fn for_image(image: impl Into<String>, resolution: f64, origin: [f64; 3]) -> RosMapYaml {
        RosMapYaml {
            image: image.into(),
            resolution,
            origin,
            occupied_thresh: DEFAULT_OCCUPIED_THRESH,
            free_thresh: DEFAULT_FREE_THRESH,
            negate: false,
            mode: RosMapMode::Trinary,
        }
    }

    /// Checks the ranges [`parse_ros_yaml`] enforces, for a description built in code.
    ///
    /// # Errors
    /// [`GridError::BadParameter`] naming the first field out of range.
    ///
    /// ```
    /// use pp_grid::ros::RosMapYaml;
    /// assert!(RosMapYaml::for_image("m.png", 0.05, [0.0; 3]).check().is_ok());
    /// assert!(RosMapYaml::for_image("m.png", 0.0, [0.0; 3]).check().is_err());
    /// assert!(RosMapYaml::for_image("m.png", 1.0, [f64::NAN, 0.0, 0.0]).check().is_err());
    /// ```
    pub fn check(&self) -> Result<(), GridError> {
        if !(MIN_RESOLUTION..=MAX_RESOLUTION).contains(&self.resolution) {
            return Err(GridError::BadParameter {
                name: "resolution",
                value: self.resolution,
                expected: "metres per cell in [MIN_RESOLUTION, MAX_RESOLUTION]",
            });
        }
        if let Some(&v) = self.origin.iter().find(|v| !v.is_finite() || MAX_ORIGIN < v.abs()) {
            return Err(GridError::BadParameter {
                name: "origin",
                value: v,
                expected: "finite, of magnitude <= MAX_ORIGIN",
            });
        }
        let unit = 0.0..=1.0;
        if !unit.contains(&self.free_thresh)
            || !unit.contains(&self.occupied_thresh)
            || self.occupied_thresh < self.free_thresh
        {
            return Err(GridError::BadParameter {
                name: "free_thresh",
                value: self.free_thresh,
                expected: "0 <= free_thresh <= occupied_thresh <= 1",
            });
        }
        Ok(())
    }
}

/// Where a grid lies in the world: resolution, origin and size. Converts between world
/// coordinates (metres) and cells.
///
/// ```
/// use pp_grid::ros::RosMapInfo;
/// use pp_grid::Cell2;
/// let info = RosMapInfo { resolution: 0.1, origin: [0.0, 0.0, 0.0], width: 10, height: 5 };
/// assert_eq!(info.world_to_cell(0.05, 0.05), Some(Cell2::new(0, 4))); // bottom-left cell
/// assert_eq!(info.world_to_cell(0.95, 0.49), Some(Cell2::new(9, 0))); // top-right cell
/// assert_eq!(info.world_to_cell(-0.01, 0.0), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RosMapInfo {
    /// Metres per cell.
    pub resolution: f64,
    /// Pose `[x, y, yaw]` of the lower-left corner of the lower-left cell (metres, radians).
    pub origin: [f64; 3],
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
}

impl RosMapInfo {
    /// The world coordinates (metres) of a cell's centre.
    ///
    /// ```
    /// use pp_grid::ros::RosMapInfo;
    /// use pp_grid::Cell2;
    /// let info = RosMapInfo { resolution: 2.0, origin: [10.0, 0.0, std::f64::consts::FRAC_PI_2], width: 3, height: 2 };
    /// let (x, y) = info.cell_to_world(Cell2::new(0, 1)); // bottom-left cell: local (1, 1), rotated 90°
    /// assert!((x - 9.0).abs() < 1e-12 && (y - 1.0).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn cell_to_world(&self, cell: Cell2) -> (f64, f64) {
        self.point_to_world(f64::from(cell.x) + 0.5, f64::from(cell.y) + 0.5)
    }

    /// The world coordinates (metres) of a point of the grid's plane in cell units, with y
    /// down as the grid's rows: cell `(x, y)` covers `[x, x+1] × [y, y+1]`, so its centre
    /// `(x + ½, y + ½)` maps to [`RosMapInfo::cell_to_world`] of the cell. For the paths of
    /// planners that move in that plane (sampling planners on grids).
    ///
    /// ```
    /// use pp_grid::ros::RosMapInfo;
    /// use pp_grid::Cell2;
    /// let info = RosMapInfo { resolution: 0.5, origin: [-1.0, 2.0, 0.0], width: 4, height: 3 };
    /// assert_eq!(info.point_to_world(0.0, 3.0), (-1.0, 2.0)); // the origin: bottom-left corner
    /// assert_eq!(info.point_to_world(1.5, 0.5), info.cell_to_world(Cell2::new(1, 0)));
    /// ```
    #[must_use]
    pub fn point_to_world(&self, x: f64, y: f64) -> (f64, f64) {
        let lx = x * self.resolution;
        let ly = (f64::from(self.height) - y) * self.resolution;
        let (s, c) = self.origin[2].sin_cos();
        (self.origin[0] + c * lx - s * ly, self.origin[1] + s * lx + c * ly)
    }

    /// The cell containing a world point (metres), `None` outside the map. A point on the
    /// boundary between cells belongs to the cell with the larger x and the larger
    /// world-y (the smaller row).
    ///
    /// ```
    /// use pp_grid::ros::RosMapInfo;
    /// use pp_grid::Cell2;
    /// let info = RosMapInfo { resolution: 0.5, origin: [-1.0, -1.0, 0.3], width: 8, height: 6 };
    /// for c in [Cell2::new(0, 0), Cell2::new(7, 5), Cell2::new(3, 2)] {
    ///     let (x, y) = info.cell_to_world(c);
    ///     assert_eq!(info.world_to_cell(x, y), Some(c));
    /// }
    /// ```
    #[must_use]
    pub fn world_to_cell(&self, x: f64, y: f64) -> Option<Cell2> {
        let (dx, dy) = (x - self.origin[0], y - self.origin[1]);
        let (s, c) = self.origin[2].sin_cos();
        let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
        let col = (lx / self.resolution).floor();
        let row_from_bottom = (ly / self.resolution).floor();
        let inside =
            (0.0..f64::from(self.width)).contains(&col) && (0.0..f64::from(self.height)).contains(&row_from_bottom);
        inside.then(|| Cell2::new(col as u32, self.height - 1 - row_from_bottom as u32))
    }
}

/// Options of [`occupancy_from_pgm`] and [`read_ros_map_with`].
///
/// ```
/// let o = pp_grid::ros::RosReadOptions::default();
/// assert!(o.unknown_is_blocked);
/// assert_eq!(o.max_cost, 100);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RosReadOptions {
    /// Whether unknown cells are blocked (otherwise free, cost 1). Default: true.
    pub unknown_is_blocked: bool,
    /// Cost multiplier of occupancy 100 % in `scale` and `raw` modes (1..=255; 1 ignores
    /// occupancy). Default: 100 (occupancy o % costs about 1 + o).
    pub max_cost: u8,
    /// Size limits checked before allocating the image. Default: [`GridLimits::DEFAULT`].
    pub limits: GridLimits,
}

impl Default for RosReadOptions {
    fn default() -> Self {
        RosReadOptions { unknown_is_blocked: true, max_cost: 100, limits: GridLimits::DEFAULT }
    }
}

/// Where the keys of a parsed YAML file were, for errors found later (the image file).
#[derive(Debug, Clone, Copy, Default)]
struct KeyLines {
    image: usize,
}

/// Parses the YAML of a `map_server` map file; `file` names it in errors.
///
/// The whole of YAML is read as `map_server`'s yaml-cpp reads it: block or flow mappings
/// (`{image: m.pgm, resolution: 0.05, ...}`), block lists (`origin:` then `- -1.5` lines)
/// or flow lists, comments, quoted strings, anchors and aliases, tags, directives and
/// `---` / `...` markers; only the first document is read. Numbers may be quoted, as
/// yaml-cpp converts any scalar.
///
/// Required keys: `image`, `resolution`, `origin` (3 numbers), `occupied_thresh`,
/// `free_thresh`; optional: `negate` (an integer, non-zero meaning true, or a YAML 1.1
/// boolean `true`/`false`/`yes`/`no`/`on`/`off`/`y`/`n` in any of yaml-cpp's spellings;
/// default false), `mode` (`trinary`, `scale` or `raw`; default trinary). Other keys, of
/// any shape, are ignored; a key given twice is an error.
///
/// # Errors
/// [`GridError::Parse`] naming the file and line (0 for a missing key) and what was
/// expected: malformed YAML, a document that is not a mapping, nesting deeper than
/// [`MAX_YAML_DEPTH`], a bad value, a missing key, `resolution` outside
/// [[`MIN_RESOLUTION`], [`MAX_RESOLUTION`]], an `origin` past [`MAX_ORIGIN`], thresholds
/// outside `[0, 1]` or `free_thresh > occupied_thresh`.
///
/// ```
/// use pp_grid::ros::parse_ros_yaml;
/// let block = parse_ros_yaml("image: m.pgm\nresolution: 0.05\norigin:\n  - -1.5\n  - 0.5\n  - 0\n\
///     occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: false\n", "m.yaml").unwrap();
/// let flow = parse_ros_yaml("{image: m.pgm, resolution: 0.05, origin: [-1.5, 0.5, 0],\n \
///     occupied_thresh: 0.65, free_thresh: 0.196, negate: 0}  # one flow mapping\n", "m.yaml").unwrap();
/// assert_eq!(block, flow);
/// assert_eq!(block.origin, [-1.5, 0.5, 0.0]);
/// let e = parse_ros_yaml("image: m.pgm\nresolution: fast\n", "m.yaml").unwrap_err();
/// assert_eq!(e.to_string(), "m.yaml:2: `resolution`: expected a number, found \"fast\"");
/// let e = parse_ros_yaml("image: m.pgm\n", "m.yaml").unwrap_err();
/// assert_eq!(e.to_string(), "m.yaml:0: missing key `resolution`");
/// ```
pub fn parse_ros_yaml(text: &str, file: impl AsRef<Path>) -> Result<RosMapYaml, GridError> {
    parse_ros_yaml_lines(text, file.as_ref()).map(|(yaml, _)| yaml)
}

/// The scalar of an entry, or an error naming what was found instead.
fn entry_scalar<'e>(file: &Path, e: &'e yaml::Entry, expected: &str) -> Result<&'e yaml::Scalar, GridError> {
    let found = match &e.value {
        yaml::Value::Scalar(s) if !s.is_null() => return Ok(s),
        yaml::Value::Scalar(_) => "nothing",
        yaml::Value::List(_) => "a list",
        yaml::Value::Other(what) => what,
    };
    Err(GridError::parse(file, e.line, format!("`{}`: expected {expected}, found {found}", e.key)))
}

/// A number as yaml-cpp's `as<double>` reads it (finite only).
fn yaml_number(file: &Path, key: &str, s: &yaml::Scalar) -> Result<f64, GridError> {
    s.text
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| GridError::parse(file, s.line, format!("`{key}`: expected a number, found {}", quote(&s.text))))
}

/// `negate` as `map_server` reads it: yaml-cpp's `as<int>` (decimal or `0x` hex, non-zero
/// true), else its `as<bool>`.
fn yaml_negate(text: &str) -> Option<bool> {
    let t = text.trim();
    let unsigned = t.strip_prefix(['-', '+']).unwrap_or(t);
    let int = match unsigned.strip_prefix("0x").or_else(|| unsigned.strip_prefix("0X")) {
        Some(hex) if !t.starts_with('-') && !hex.is_empty() => u64::from_str_radix(hex, 16).ok(),
        Some(_) => None,
        None if !unsigned.is_empty() && unsigned.bytes().all(|b| b.is_ascii_digit()) => unsigned.parse::<u64>().ok(),
        None => None,
    };
    if let Some(v) = int {
        return Some(v != 0);
    }
    match t {
        "y" | "Y" | "yes" | "Yes" | "YES" | "true" | "True" | "TRUE" | "on" | "On" | "ON" => Some(true),
        "n" | "N" | "no" | "No" | "NO" | "false" | "False" | "FALSE" | "off" | "Off" | "OFF" => Some(false),
        _ => None,
    }
}

fn parse_ros_yaml_lines(text: &str, file: &Path) -> Result<(RosMapYaml, KeyLines), GridError> {
    let entries = yaml::top_level(text, file)?;
    let (mut image, mut resolution, mut origin, mut occ, mut free, mut negate, mut mode) =
        (None, None, None, None, None, None, None);
    let mut lines = KeyLines::default();
    let (mut resolution_line, mut origin_line, mut thresh_line) = (0, 0, 0);
    for e in &entries {
        let n = e.line;
        macro_rules! set {
            ($slot:ident, $value:expr) => {{
                if $slot.is_some() {
                    return Err(GridError::parse(file, n, format!("key `{}` given twice", e.key)));
                }
                $slot = Some($value);
            }};
        }
        let number = |e: &yaml::Entry| entry_scalar(file, e, "a number").and_then(|s| yaml_number(file, &e.key, s));
        match e.key.as_str() {
            "image" => {
                lines.image = n;
                let s = entry_scalar(file, e, "a file name")?;
                if s.text.is_empty() {
                    return Err(GridError::parse(file, n, "`image`: expected a file name, found nothing"));
                }
                set!(image, s.text.clone());
            }
            "resolution" => {
                resolution_line = n;
                set!(resolution, number(e)?);
            }
            "occupied_thresh" => {
                thresh_line = n;
                set!(occ, number(e)?);
            }
            "free_thresh" => {
                thresh_line = n;
                set!(free, number(e)?);
            }
            "origin" => {
                origin_line = n;
                let items = match &e.value {
                    yaml::Value::List(items) => items,
                    yaml::Value::Scalar(s) if !s.is_null() => {
                        return Err(GridError::parse(
                            file,
                            n,
                            format!("`origin`: expected a list `[x, y, yaw]`, found {}", quote(&s.text)),
                        ));
                    }
                    yaml::Value::Scalar(_) => {
                        return Err(GridError::parse(
                            file,
                            n,
                            "`origin`: expected a list `[x, y, yaw]`, found nothing",
                        ));
                    }
                    yaml::Value::Other(what) => {
                        return Err(GridError::parse(
                            file,
                            n,
                            format!("`origin`: expected a list `[x, y, yaw]`, found {what}"),
                        ));
                    }
                };
                if items.len() != 3 {
                    let shown: Vec<&str> = items.iter().map(|s| s.text.as_str()).collect();
                    return Err(GridError::parse(
                        file,
                        n,
                        format!(
                            "`origin`: expected 3 numbers `[x, y, yaw]`, found {} {}",
                            items.len(),
                            quote(&format!("[{}]", shown.join(", ")))
                        ),
                    ));
                }
                let v = items.iter().map(|s| yaml_number(file, "origin", s)).collect::<Result<Vec<f64>, _>>()?;
                set!(origin, [v[0], v[1], v[2]]);
            }
            "negate" => {
                let s = entry_scalar(file, e, "0, 1, true or false")?;
                let Some(v) = yaml_negate(&s.text) else {
                    return Err(GridError::parse(
                        file,
                        s.line,
                        format!("`negate`: expected 0, 1, true or false, found {}", quote(&s.text)),
                    ));
                };
                set!(negate, v);
            }
            "mode" => {
                let s = entry_scalar(file, e, "trinary, scale or raw")?;
                let v = match s.text.as_str() {
                    "trinary" => RosMapMode::Trinary,
                    "scale" => RosMapMode::Scale,
                    "raw" => RosMapMode::Raw,
                    other => {
                        return Err(GridError::parse(
                            file,
                            s.line,
                            format!("`mode`: expected trinary, scale or raw, found {}", quote(other)),
                        ));
                    }
                };
                set!(mode, v);
            }
            _ => {}
        }
    }
    let missing = |key: &str| GridError::parse(file, 0, format!("missing key `{key}`"));
    let yaml = RosMapYaml {
        image: image.ok_or_else(|| missing("image"))?,
        resolution: resolution.ok_or_else(|| missing("resolution"))?,
        origin: origin.ok_or_else(|| missing("origin"))?,
        occupied_thresh: occ.ok_or_else(|| missing("occupied_thresh"))?,
        free_thresh: free.ok_or_else(|| missing("free_thresh"))?,
        negate: negate.unwrap_or(false),
        mode: mode.unwrap_or_default(),
    };
    if !(MIN_RESOLUTION..=MAX_RESOLUTION).contains(&yaml.resolution) {
        return Err(GridError::parse(
            file,
            resolution_line,
            format!(
                "`resolution`: expected metres per cell in [{MIN_RESOLUTION:e}, {MAX_RESOLUTION:e}], found {:?}",
                yaml.resolution
            ),
        ));
    }
    if yaml.origin[..2].iter().any(|v| MAX_ORIGIN < v.abs()) || MAX_ORIGIN < yaml.origin[2].abs() {
        return Err(GridError::parse(
            file,
            origin_line,
            format!("`origin`: expected coordinates and yaw of magnitude <= {MAX_ORIGIN:e}, found {:?}", yaml.origin),
        ));
    }
    let unit = 0.0..=1.0;
    if !unit.contains(&yaml.free_thresh)
        || !unit.contains(&yaml.occupied_thresh)
        || yaml.occupied_thresh < yaml.free_thresh
    {
        return Err(GridError::parse(
            file,
            thresh_line,
            format!(
                "expected 0 <= free_thresh <= occupied_thresh <= 1, found free_thresh {} and occupied_thresh {}",
                yaml.free_thresh, yaml.occupied_thresh
            ),
        ));
    }
    Ok((yaml, lines))
}

/// Writes the YAML of a `map_server` map (all keys, `negate` as 0/1, the image name
/// double-quoted so that any name reads back).
///
/// ```
/// use pp_grid::ros::{format_ros_yaml, parse_ros_yaml, RosMapMode, RosMapYaml};
/// let y = RosMapYaml { image: "m.pgm".into(), resolution: 0.05, origin: [-1.5, 2.0, 0.0],
///     occupied_thresh: 0.65, free_thresh: 0.196, negate: false, mode: RosMapMode::Trinary };
/// assert_eq!(parse_ros_yaml(&format_ros_yaml(&y), "m.yaml").unwrap(), y);
/// ```
#[must_use]
pub fn format_ros_yaml(yaml: &RosMapYaml) -> String {
    let mode = match yaml.mode {
        RosMapMode::Trinary => "trinary",
        RosMapMode::Scale => "scale",
        RosMapMode::Raw => "raw",
    };
    let [x, y, yaw] = yaml.origin;
    format!(
        "image: {}\nmode: {mode}\nresolution: {:?}\norigin: [{x:?}, {y:?}, {yaw:?}]\nnegate: {}\noccupied_thresh: {:?}\nfree_thresh: {:?}\n",
        yaml::double_quoted(&yaml.image),
        yaml.resolution,
        u8::from(yaml.negate),
        yaml.occupied_thresh,
        yaml.free_thresh
    )
}

/// A greyscale PGM image.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pgm {
    /// Columns.
    pub width: u32,
    /// Rows; row 0 is the top.
    pub height: u32,
    /// Largest sample value, 1..=65535 (white).
    pub maxval: u16,
    /// Samples, row-major from the top-left, each ≤ `maxval`.
    pub samples: Vec<u16>,
}

/// Reads whitespace-separated PGM tokens, skipping `#` comments, counting lines.
struct PgmTokens<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> PgmTokens<'a> {
    fn next(&mut self) -> Option<&'a [u8]> {
        loop {
            match self.bytes.get(self.pos)? {
                b'\n' => {
                    self.line += 1;
                    self.pos += 1;
                }
                b if b.is_ascii_whitespace() => self.pos += 1,
                b'#' => {
                    while self.bytes.get(self.pos).is_some_and(|&b| b != b'\n') {
                        self.pos += 1;
                    }
                }
                _ => break,
            }
        }
        let start = self.pos;
        while self.bytes.get(self.pos).is_some_and(|b| !b.is_ascii_whitespace() && *b != b'#') {
            self.pos += 1;
        }
        Some(&self.bytes[start..self.pos])
    }

    fn number(&mut self, file: &Path, what: &str, max: u32) -> Result<u32, GridError> {
        let line = self.line;
        let Some(tok) = self.next() else {
            return Err(GridError::parse(file, self.line, format!("unexpected end of file, expected {what}")));
        };
        std::str::from_utf8(tok).ok().and_then(|s| s.parse::<u32>().ok()).filter(|&v| v <= max).ok_or_else(|| {
            GridError::parse(
                file,
                line.max(self.line),
                format!("expected {what} (an integer <= {max}), found {}", quote(&String::from_utf8_lossy(tok))),
            )
        })
    }
}

/// Parses a PGM image (`P5` binary or `P2` ASCII, `maxval` ≤ 65535, `#` comments in the
/// header); `file` names it in errors. The size is checked against `limits` before the
/// samples are allocated.
///
/// # Errors
/// [`GridError::Parse`] naming the file and line for a bad magic number, header field,
/// sample above `maxval` or a short raster; [`GridError::TooLarge`] past `limits`;
/// [`GridError::ZeroSize`] for a zero width or height.
///
/// ```
/// use pp_grid::ros::parse_pgm;
/// use pp_grid::GridLimits;
/// let p = parse_pgm(b"P5\n# made by hand\n2 1\n255\n\x00\xfe", "a.pgm", GridLimits::DEFAULT).unwrap();
/// assert_eq!((p.width, p.height, p.maxval, p.samples.clone()), (2, 1, 255, vec![0, 254]));
/// let e = parse_pgm(b"P6\n1 1\n255\n", "c.ppm", GridLimits::DEFAULT).unwrap_err();
/// assert_eq!(e.to_string(), "c.ppm:1: expected a PGM image: the file does not start with `P2` or `P5`");
/// ```
pub fn parse_pgm(bytes: &[u8], file: impl AsRef<Path>, limits: GridLimits) -> Result<Pgm, GridError> {
    let file = file.as_ref();
    let mut t = PgmTokens { bytes, pos: 0, line: 1 };
    // The magic number must be the first two bytes. Nothing of what is found instead is
    // echoed: the image path comes from a YAML file, and the message must not show the
    // contents of whatever file it names.
    let binary = match t.next() {
        Some(b"P5") if bytes.starts_with(b"P5") => true,
        Some(b"P2") if bytes.starts_with(b"P2") => false,
        _ => {
            return Err(GridError::parse(file, 1, "expected a PGM image: the file does not start with `P2` or `P5`"));
        }
    };
    let width = t.number(file, "the image width", u32::MAX)?;
    let height = t.number(file, "the image height", u32::MAX)?;
    let size_line = t.line;
    let maxval = t.number(file, "the maximum grey value", 65535)?;
    if maxval == 0 {
        return Err(GridError::parse(file, t.line, "expected a maximum grey value in 1..=65535, found 0"));
    }
    let n = limits.check_in_file(&[u64::from(width), u64::from(height)], file, size_line)? as usize;
    if binary {
        // Exactly one whitespace byte separates the header from the raster.
        if !bytes.get(t.pos).is_some_and(u8::is_ascii_whitespace) {
            return Err(GridError::parse(file, t.line, "expected one whitespace byte after the maximum grey value"));
        }
        let raster = &bytes[t.pos + 1..];
        let per = if maxval < 256 { 1 } else { 2 };
        // Checked before the samples are allocated.
        if raster.len() < n * per {
            return Err(GridError::parse(
                file,
                t.line,
                format!("expected {n} samples ({} bytes) after the header, found {} bytes", n * per, raster.len()),
            ));
        }
        let mut samples = Vec::with_capacity(n);
        if per == 1 {
            samples.extend(raster[..n].iter().map(|&b| u16::from(b)));
        } else {
            samples.extend(raster[..2 * n].chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])));
        }
        if let Some(i) = samples.iter().position(|&s| u32::from(s) > maxval) {
            return Err(GridError::parse(
                file,
                t.line,
                format!("sample {} of the raster is {}, above the maximum grey value {maxval}", i + 1, samples[i]),
            ));
        }
        return Ok(Pgm { width, height, maxval: maxval as u16, samples });
    }
    // Each ASCII sample takes a digit and a separator (the last one may end the file), so
    // the reservation never exceeds what the file can hold.
    let mut samples = Vec::with_capacity(n.min((bytes.len() - t.pos) / 2 + 1));
    for _ in 0..n {
        samples.push(t.number(file, "a grey value", maxval)? as u16);
    }
    Ok(Pgm { width, height, maxval: maxval as u16, samples })
}

/// Writes a PGM: binary `P5`, one byte per sample when `maxval` < 256, else two
/// (big-endian).
///
/// ```
/// use pp_grid::ros::{parse_pgm, write_pgm, Pgm};
/// use pp_grid::GridLimits;
/// let p = Pgm { width: 2, height: 2, maxval: 1000, samples: vec![0, 1000, 500, 7] };
/// assert_eq!(parse_pgm(&write_pgm(&p), "w.pgm", GridLimits::DEFAULT).unwrap(), p);
/// ```
#[must_use]
pub fn write_pgm(pgm: &Pgm) -> Vec<u8> {
    let mut out = format!("P5\n{} {}\n{}\n", pgm.width, pgm.height, pgm.maxval).into_bytes();
    if pgm.maxval < 256 {
        out.extend(pgm.samples.iter().map(|&s| s as u8));
    } else {
        out.extend(pgm.samples.iter().flat_map(|s| s.to_be_bytes()));
    }
    out
}

/// A `map_server` map as read: the grid, where it lies, and which cells are unknown.
///
/// ```
/// use pp_grid::ros::{occupancy_from_image, parse_ros_yaml, MapImage, Pgm, RosReadOptions};
/// let yaml = parse_ros_yaml("{image: m.pgm, resolution: 1, origin: [0, 0, 0], occupied_thresh: 0.65, free_thresh: 0.196}", "m.yaml").unwrap();
/// let img = MapImage::from(Pgm { width: 3, height: 1, maxval: 255, samples: vec![254, 205, 0] });
/// let open = RosReadOptions { unknown_is_blocked: false, ..RosReadOptions::default() };
/// let m = occupancy_from_image(&img, &yaml, &open).unwrap();
/// assert_eq!(m.unknown, [false, true, false]);
/// assert_eq!((0..3).map(|i| m.grid.is_blocked_index(i)).collect::<Vec<_>>(), [false, false, true]);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RosMap {
    /// The grid: blocked cells, and cost multipliers in `scale` and `raw` modes. Unknown
    /// cells are blocked or free as [`RosReadOptions::unknown_is_blocked`] says.
    pub grid: Grid2,
    /// Resolution, origin and size.
    pub info: RosMapInfo,
    /// Whether each cell is unknown (between the thresholds in `trinary` mode, transparent
    /// in `scale` mode, above 100 in `raw` mode), row-major like the grid's indices.
    pub unknown: Vec<bool>,
}

/// Builds the grid (and its placement) from a PGM image and its YAML with `map_server`
/// semantics (see the [module docs](crate::ros)); [`occupancy_from_image`] without the
/// unknown mask.
///
/// # Errors
/// As [`occupancy_from_image`].
///
/// ```
/// use pp_grid::ros::{occupancy_from_pgm, parse_ros_yaml, Pgm, RosReadOptions};
/// use pp_grid::Cell2;
/// let yaml = parse_ros_yaml("image: m.pgm\nresolution: 1\norigin: [0,0,0]\noccupied_thresh: 0.65\n\
///     free_thresh: 0.196\nmode: scale\n", "m.yaml").unwrap();
/// let pgm = Pgm { width: 3, height: 1, maxval: 255, samples: vec![255, 128, 0] };
/// let (g, _) = occupancy_from_pgm(&pgm, &yaml, &RosReadOptions::default()).unwrap();
/// // p = 0.498 lies between the thresholds: o = 99·(0.498 − 0.196)/(0.65 − 0.196) = 65.9 %.
/// assert_eq!((g.cost(Cell2::new(0, 0)), g.cost(Cell2::new(1, 0))), (1, 66));
/// assert!(g.is_blocked(Cell2::new(2, 0)));
/// ```
pub fn occupancy_from_pgm(
    pgm: &Pgm,
    yaml: &RosMapYaml,
    options: &RosReadOptions,
) -> Result<(Grid2, RosMapInfo), GridError> {
    let m = occupancy(pgm.width, pgm.height, ImageChannels::Grey, pgm.maxval, &pgm.samples, yaml, options)?;
    Ok((m.grid, m.info))
}

/// Builds the map from any [`MapImage`] and its YAML as Nav2's `map_server` does
/// (`map_io.cpp`), with the unknown mask.
///
/// A pixel's shade is the mean of its colour samples (a grey sample counts as red, green
/// and blue alike) over `maxval`; in `trinary` mode an image with alpha averages the alpha
/// in as a fourth channel (so a transparent white pixel has shade ¾: occupancy ¼, unknown
/// with the usual thresholds); in `scale` mode a pixel that is not opaque is unknown; `raw`
/// mode reads `round(255 · shade)` as the occupancy percentage. Occupancy is
/// `1 − shade` (`negate`: `shade`), then as in the [module docs](crate::ros).
///
/// # Errors
/// [`GridError::BadCost`] when `options.max_cost` is 0; [`GridError::BadParameter`] when
/// the image holds fewer samples than width × height × channels or its `maxval` is 0;
/// [`GridError::TooLarge`] past `options.limits`.
///
/// ```
/// use pp_grid::ros::{occupancy_from_image, parse_ros_yaml, ImageChannels, MapImage, RosReadOptions};
/// let yaml = parse_ros_yaml("{image: m.png, resolution: 1, origin: [0, 0, 0], occupied_thresh: 0.65, free_thresh: 0.196}", "m.yaml").unwrap();
/// // Opaque white: free. Transparent white: shade ¾, unknown. Opaque red: shade
/// // (1 + 0 + 0 + 1) / 4 = ½, unknown. Opaque black: shade ¼, occupancy ¾, occupied.
/// let img = MapImage { width: 4, height: 1, channels: ImageChannels::Rgba, maxval: 255,
///     samples: vec![255, 255, 255, 255,  255, 255, 255, 0,  255, 0, 0, 255,  0, 0, 0, 255] };
/// let m = occupancy_from_image(&img, &yaml, &RosReadOptions::default()).unwrap();
/// assert_eq!(m.unknown, [false, true, true, false]);
/// assert_eq!((0..4).map(|i| m.grid.is_blocked_index(i)).collect::<Vec<_>>(), [false, true, true, true]);
/// ```
pub fn occupancy_from_image(
    image: &MapImage,
    yaml: &RosMapYaml,
    options: &RosReadOptions,
) -> Result<RosMap, GridError> {
    occupancy(image.width, image.height, image.channels, image.maxval, &image.samples, yaml, options)
}

fn occupancy(
    width: u32,
    height: u32,
    channels: ImageChannels,
    maxval: u16,
    samples: &[u16],
    yaml: &RosMapYaml,
    options: &RosReadOptions,
) -> Result<RosMap, GridError> {
    if options.max_cost == 0 {
        return Err(GridError::BadCost { cost: 0.0 });
    }
    if maxval == 0 {
        return Err(GridError::BadParameter {
            name: "image.maxval",
            value: 0.0,
            expected: "a maximum sample value >= 1",
        });
    }
    let k = channels.count();
    let n = width as usize * height as usize;
    if samples.len() < n * k {
        return Err(GridError::BadParameter {
            name: "image.samples",
            value: samples.len() as f64,
            expected: "at least width × height × channels samples",
        });
    }
    let mut grid = Grid2::with_limits(width, height, options.limits)?;
    let mut unknown = vec![false; n];
    let max = u64::from(maxval);
    let colours = if channels.has_alpha() { k - 1 } else { k } as u64;
    let cost_of = |o: f64| -> u8 {
        let c = 1.0 + ((f64::from(options.max_cost) - 1.0) * o / 100.0).round();
        c.clamp(1.0, f64::from(options.max_cost)) as u8
    };
    enum Cell {
        Free(u8),
        Blocked,
        Unknown,
    }
    for (i, pixel) in samples[..n * k].chunks_exact(k).enumerate() {
        let colour_sum: u64 = pixel[..colours as usize].iter().map(|&s| u64::from(s)).sum();
        let alpha = channels.has_alpha().then(|| u64::from(pixel[k - 1]));
        // The shade as sum / denom: the colour mean, with alpha as a fourth channel in
        // trinary mode (a grey sample standing for three equal colour channels).
        let (sum, denom) = match alpha {
            Some(a) if yaml.mode == RosMapMode::Trinary => (colour_sum * (3 / colours) + a, 4 * max),
            _ => (colour_sum, colours * max),
        };
        let p = if yaml.negate { sum as f64 / denom as f64 } else { (denom - sum) as f64 / denom as f64 };
        let cell = match yaml.mode {
            RosMapMode::Raw => match (2 * 255 * sum + denom) / (2 * denom) {
                v @ 0..=99 => Cell::Free(cost_of(v as f64)),
                100 => Cell::Blocked,
                _ => Cell::Unknown,
            },
            RosMapMode::Scale if alpha.is_some_and(|a| a != max) => Cell::Unknown,
            _ if yaml.occupied_thresh < p => Cell::Blocked,
            _ if p < yaml.free_thresh => Cell::Free(1),
            RosMapMode::Trinary => Cell::Unknown,
            RosMapMode::Scale => {
                let span = yaml.occupied_thresh - yaml.free_thresh;
                let o = if 0.0 < span { 99.0 * (p - yaml.free_thresh) / span } else { 0.0 };
                Cell::Free(cost_of(o))
            }
        };
        match cell {
            Cell::Blocked => grid.set_blocked_index(i, true),
            Cell::Unknown => {
                unknown[i] = true;
                if options.unknown_is_blocked {
                    grid.set_blocked_index(i, true);
                }
            }
            Cell::Free(1) => {}
            Cell::Free(c) => {
                let cell = grid.cell(i);
                grid.set_cost(cell, c)?;
            }
        }
    }
    let info = RosMapInfo { resolution: yaml.resolution, origin: yaml.origin, width, height };
    Ok(RosMap { grid, info, unknown })
}

/// Reads a `map_server` map (YAML + PGM or PNG) with [`RosReadOptions::default`].
///
/// # Errors
/// As [`read_ros_map_with`].
///
/// ```
/// use pp_grid::ros::{read_ros_map, write_ros_map, RosMapInfo};
/// use pp_grid::Grid2;
/// let g = Grid2::from_ascii("..#\n#..\n").unwrap();
/// let info = RosMapInfo { resolution: 0.05, origin: [-1.0, 0.5, 0.0], width: 3, height: 2 };
/// let dir = std::env::temp_dir();
/// write_ros_map(&g, &info, &dir.join("pp_grid_doc_ros.yaml")).unwrap();
/// assert_eq!(read_ros_map(&dir.join("pp_grid_doc_ros.yaml")).unwrap(), (g, info));
/// ```
pub fn read_ros_map(yaml_path: &Path) -> Result<(Grid2, RosMapInfo), GridError> {
    read_ros_map_with(yaml_path, &RosReadOptions::default())
}

/// Reads a `map_server` map: the YAML, then the PGM it names, which must lie inside the
/// YAML's folder (a relative path without `..` that no symbolic link leads out of);
/// [`read_ros_map_full`] without the unknown mask.
///
/// # Errors
/// As [`read_ros_map_full`].
pub fn read_ros_map_with(yaml_path: &Path, options: &RosReadOptions) -> Result<(Grid2, RosMapInfo), GridError> {
    read_ros_map_full(yaml_path, options).map(|m| (m.grid, m.info))
}

/// Reads a `map_server` map with its unknown mask: the YAML, then the image it names (PGM
/// or PNG, told apart by their first bytes, not by the name), which must lie inside the
/// YAML's folder (a relative path without `..` that no symbolic link leads out of).
///
/// # Errors
/// [`GridError::Io`] naming the file that cannot be read (or a device); [`GridError::Parse`]
/// naming the YAML or image file and line, also for an `image` outside the YAML's folder;
/// [`GridError::LimitExceeded`] past `options.limits` (cells or file length).
///
/// ```
/// use pp_grid::ros::{read_ros_map_full, RosReadOptions};
/// let yaml = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/ros/flow_png.yaml"));
/// let m = read_ros_map_full(yaml, &RosReadOptions { unknown_is_blocked: false, ..Default::default() }).unwrap();
/// assert_eq!((m.info.width, m.info.height), (60, 40));
/// assert!(m.unknown.iter().any(|&u| u));
/// ```
pub fn read_ros_map_full(yaml_path: &Path, options: &RosReadOptions) -> Result<RosMap, GridError> {
    let text = read_text(yaml_path, options.limits)?;
    let (yaml, lines) = parse_ros_yaml_lines(&text, yaml_path)?;
    let image_path = image_inside_folder(lines.image, &yaml.image, yaml_path)?;
    let image = parse_image(&read_bytes(&image_path, options.limits)?, &image_path, options.limits)?;
    occupancy_from_image(&image, &yaml, options)
}

/// Reads a bare map image (PGM or PNG) as `map_server` would with `yaml` (build one with
/// [`RosMapYaml::for_image`]); `yaml.image` is not used, `image_path` is read as given.
///
/// # Errors
/// [`GridError::BadParameter`] for a `yaml` outside the ranges [`parse_ros_yaml`] accepts;
/// otherwise as [`read_ros_map_full`], naming the image.
///
/// ```
/// use pp_grid::ros::{read_image_map, RosMapYaml, RosReadOptions};
/// let png = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/ros/flow_png.png"));
/// let yaml = RosMapYaml::for_image("flow_png.png", 0.1, [0.0, 0.0, 0.0]);
/// let m = read_image_map(png, &yaml, &RosReadOptions::default()).unwrap();
/// assert_eq!((m.info.width, m.info.resolution), (60, 0.1));
/// ```
pub fn read_image_map(image_path: &Path, yaml: &RosMapYaml, options: &RosReadOptions) -> Result<RosMap, GridError> {
    yaml.check()?;
    let image = parse_image(&read_bytes(image_path, options.limits)?, image_path, options.limits)?;
    occupancy_from_image(&image, yaml, options)
}

/// The image path of a YAML file, which must name a file inside the YAML's folder: a
/// relative path without `..`, and (symbolic links resolved) still inside that folder. A
/// map file must not make the reader open, and describe in its errors, files elsewhere.
fn image_inside_folder(line: usize, image: &str, yaml_path: &Path) -> Result<PathBuf, GridError> {
    use std::path::Component;
    let refuse = |why: &str| {
        GridError::parse(
            yaml_path,
            line,
            format!("`image`: expected a file inside the YAML file's folder, found {} ({why})", quote(image)),
        )
    };
    let relative = Path::new(image);
    if !relative.components().all(|c| matches!(c, Component::Normal(_) | Component::CurDir)) {
        return Err(refuse("an absolute path or one with `..`"));
    }
    let folder = yaml_path.parent().unwrap_or(Path::new(""));
    let path = folder.join(relative);
    // Resolve links; a missing file is reported when it is read.
    let real_folder = if folder.as_os_str().is_empty() { Path::new(".") } else { folder }.canonicalize();
    if let (Ok(real_folder), Ok(real)) = (real_folder, path.canonicalize())
        && !real.starts_with(&real_folder)
    {
        return Err(refuse("a symbolic link leading out of the folder"));
    }
    Ok(path)
}

/// Writes a grid as a `map_server` map: `yaml_path` and, beside it, a `P5` PGM with the
/// same stem (`map.yaml` → `map.pgm`), `map_saver` style: free 254, blocked 0, trinary
/// mode, thresholds 0.65 / 0.196. Costs are not written.
///
/// # Errors
/// [`GridError::Io`] naming the file that cannot be written; [`GridError::BadParameter`]
/// when `info`'s size differs from the grid's or `yaml_path` has no file name.
pub fn write_ros_map(grid: &Grid2, info: &RosMapInfo, yaml_path: &Path) -> Result<(), GridError> {
    if (info.width, info.height) != (grid.width(), grid.height()) {
        return Err(GridError::BadParameter {
            name: "info.width",
            value: f64::from(info.width),
            expected: "the grid's width and height",
        });
    }
    let Some(stem) = yaml_path.file_stem().and_then(|s| s.to_str()) else {
        return Err(GridError::BadParameter { name: "yaml_path", value: f64::NAN, expected: "a UTF-8 file name" });
    };
    let image = format!("{stem}.pgm");
    let samples = (0..grid.n_cells()).map(|i| if grid.is_blocked_index(i) { 0 } else { 254 }).collect();
    let pgm = Pgm { width: grid.width(), height: grid.height(), maxval: 255, samples };
    let yaml = RosMapYaml {
        image: image.clone(),
        resolution: info.resolution,
        origin: info.origin,
        occupied_thresh: 0.65,
        free_thresh: 0.196,
        negate: false,
        mode: RosMapMode::Trinary,
    };
    write_bytes(&yaml_path.with_file_name(image), &write_pgm(&pgm))?;
    write_bytes(yaml_path, format_ros_yaml(&yaml).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    const YAML: &str =
        "image: m.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    fn yaml_err(text: &str) -> String {
        parse_ros_yaml(text, "m.yaml").unwrap_err().to_string()
    }

    #[test]
    fn yaml_errors_name_the_line() {
        assert_eq!(
            yaml_err("image m.pgm\n"),
            "m.yaml:1: expected a YAML mapping of `key: value` pairs, found the scalar \"image m.pgm\""
        );
        assert_eq!(yaml_err(""), "m.yaml:0: expected a YAML mapping of `key: value` pairs, found an empty file");
        assert_eq!(yaml_err("- a\n"), "m.yaml:1: expected a YAML mapping of `key: value` pairs, found a list");
        assert_eq!(
            yaml_err("image: m.pgm\norigin:\n  - 0\n"),
            "m.yaml:2: `origin`: expected 3 numbers `[x, y, yaw]`, found 1 \"[0]\""
        );
        assert_eq!(yaml_err("origin:\n"), "m.yaml:1: `origin`: expected a list `[x, y, yaw]`, found nothing");
        assert_eq!(yaml_err("origin: {x: 1}\n"), "m.yaml:1: `origin`: expected a list `[x, y, yaw]`, found a mapping");
        assert_eq!(yaml_err("origin: 1 2 3\n"), "m.yaml:1: `origin`: expected a list `[x, y, yaw]`, found \"1 2 3\"");
        assert_eq!(
            yaml_err("origin:\n - 1\n - [2]\n - 3\n"),
            "m.yaml:1: `origin`: expected a list `[x, y, yaw]`, found a nested list"
        );
        // A number in a block list is reported on its own line.
        assert_eq!(yaml_err("origin:\n - 1\n - two\n - 3\n"), "m.yaml:3: `origin`: expected a number, found \"two\"");
        let e = yaml_err("image: m.pgm\n  nested: 1\n");
        assert!(e.starts_with("m.yaml:2: expected YAML: "), "{e}");
        assert_eq!(
            yaml_err("origin: [1, 2]\n"),
            "m.yaml:1: `origin`: expected 3 numbers `[x, y, yaw]`, found 2 \"[1, 2]\""
        );
        assert_eq!(yaml_err("negate: maybe\n"), "m.yaml:1: `negate`: expected 0, 1, true or false, found \"maybe\"");
        assert_eq!(yaml_err("negate: [1]\n"), "m.yaml:1: `negate`: expected 0, 1, true or false, found a list");
        assert_eq!(yaml_err("mode: fancy\n"), "m.yaml:1: `mode`: expected trinary, scale or raw, found \"fancy\"");
        assert_eq!(yaml_err("image: a\nimage: b\n"), "m.yaml:2: key `image` given twice");
        assert_eq!(yaml_err("image: ''\n"), "m.yaml:1: `image`: expected a file name, found nothing");
        assert_eq!(yaml_err("image: ~\n"), "m.yaml:1: `image`: expected a file name, found nothing");
        assert_eq!(
            yaml_err(&YAML.replace("0.05", "0")),
            "m.yaml:2: `resolution`: expected metres per cell in [1e-6, 1e6], found 0.0"
        );
        assert_eq!(
            yaml_err(&YAML.replace("0.05", "1e-300")),
            "m.yaml:2: `resolution`: expected metres per cell in [1e-6, 1e6], found 1e-300"
        );
        assert_eq!(
            yaml_err(&YAML.replace("0.05", ".inf")),
            "m.yaml:2: `resolution`: expected a number, found \".inf\""
        );
        assert_eq!(
            yaml_err(&YAML.replace("0.196", "0.9")),
            "m.yaml:5: expected 0 <= free_thresh <= occupied_thresh <= 1, found free_thresh 0.9 and occupied_thresh 0.65"
        );
    }

    /// Every form yaml-cpp accepts for map_server's keys gives the same map description.
    #[test]
    fn yaml_forms_map_server_accepts() {
        let expected = parse_ros_yaml(YAML, "m.yaml").unwrap();
        for text in [
            "image: m.pgm\nresolution: 0.05\norigin:\n  - 0.0\n  - 0\n  - 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
            "image: m.pgm\nresolution: 0.05\norigin:\n- 0.0\n- 0\n- 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: false\n",
            "{image: m.pgm, resolution: 0.05, origin: [0, 0, 0], occupied_thresh: 0.65, free_thresh: 0.196}",
            "{\n  \"image\": \"m.pgm\",\n  \"resolution\": 0.05,\n  \"origin\": [0.0, 0.0, 0.0],\n  \"occupied_thresh\": 0.65,\n  \"free_thresh\": 0.196\n}\n",
            "%YAML 1.2\n---\n# map\nimage: 'm.pgm'   # quoted\nresolution: \"0.05\"\norigin: [ 0 , 0 , 0 ]\noccupied_thresh: !!float 0.65\nfree_thresh: 0.196\nnegate: 0\n...\n",
            "---\nimage: m.pgm\nresolution: &r 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: Off\nsaved_by: {tool: map_saver, args: [a, [b]]}\n---\nnot: [read\n",
            "\u{feff}image: m.pgm\r\nresolution: 0.05\r\norigin: [0, 0, 0]\r\noccupied_thresh: 0.65\r\nfree_thresh: 0.196\r\nmode: trinary\r\n",
        ] {
            assert_eq!(parse_ros_yaml(text, "m.yaml").unwrap(), expected, "{text}");
        }
        for (negate, value) in
            [("1", true), ("0", false), ("true", true), ("False", false), ("yes", true), ("2", true), ("0x0", false)]
        {
            let y = parse_ros_yaml(&format!("{YAML}negate: {negate}\n"), "m.yaml").unwrap();
            assert_eq!(y.negate, value, "negate: {negate}");
        }
    }

    #[test]
    fn pgm_errors_name_the_line() {
        let e = |b: &[u8]| parse_pgm(b, "i.pgm", GridLimits::DEFAULT).unwrap_err().to_string();
        assert_eq!(e(b"P2\n# c\n3 x\n"), "i.pgm:3: expected the image height (an integer <= 4294967295), found \"x\"");
        assert_eq!(e(b"P2\n2 1\n255\n1 256\n"), "i.pgm:4: expected a grey value (an integer <= 255), found \"256\"");
        assert_eq!(e(b"P2\n2 1\n255\n1\n"), "i.pgm:5: unexpected end of file, expected a grey value");
        assert_eq!(
            e(b"P5\n2 2\n255\n\x01\x02\x03"),
            "i.pgm:3: expected 4 samples (4 bytes) after the header, found 3 bytes"
        );
        assert_eq!(
            e(b"P5\n2 1\n70000\n"),
            "i.pgm:3: expected the maximum grey value (an integer <= 65535), found \"70000\""
        );
        assert_eq!(
            e(b"P5\n1 1\n300\n\x01\x2d"),
            "i.pgm:3: sample 1 of the raster is 301, above the maximum grey value 300"
        );
        assert_eq!(e(b""), "i.pgm:1: expected a PGM image: the file does not start with `P2` or `P5`");
        // Nothing of a file that is not a PGM is echoed (the YAML may name any file).
        assert_eq!(e(b"secret: hunter2\n"), "i.pgm:1: expected a PGM image: the file does not start with `P2` or `P5`");
        assert!(!e(b"P5secret 1 1 255 x").contains("secret"));
    }

    #[test]
    fn pgm_size_refused_before_allocation() {
        let e = parse_pgm(b"P5\n100000 100000\n255\n", "i.pgm", GridLimits::DEFAULT).unwrap_err();
        assert_eq!(
            e.to_string(),
            "i.pgm:2: a 100000×100000 grid has 10000000000 cells, above the limit of 134217728 (GridLimits::max_cells)"
        );
        let e = parse_pgm(b"P2\n3 3\n255\n", "i.pgm", GridLimits { max_cells: 8, ..GridLimits::DEFAULT }).unwrap_err();
        assert!(matches!(e, GridError::LimitExceeded { line: 2, limit: 8, field: "max_cells", .. }), "{e}");
        // Within the cell limit, but the 18-byte file cannot hold 100 M samples: refused
        // before the samples are allocated (binary) or reserved only as far as the bytes go.
        let e = parse_pgm(b"P5\n10000 10000\n255\n", "i.pgm", GridLimits::DEFAULT).unwrap_err();
        assert_eq!(
            e.to_string(),
            "i.pgm:3: expected 100000000 samples (100000000 bytes) after the header, found 0 bytes"
        );
        let e = parse_pgm(b"P2\n10000 10000\n255\n1 2", "i.pgm", GridLimits::DEFAULT).unwrap_err();
        assert_eq!(e.to_string(), "i.pgm:4: unexpected end of file, expected a grey value");
    }

    #[test]
    fn thresholds_and_negate() {
        // p = (255 − v)/255: v = 0 → 1.0, v = 90 → 0.647, v = 89 → 0.651, v = 205 → 0.196, v = 206 → 0.192.
        let pgm = Pgm { width: 5, height: 1, maxval: 255, samples: vec![0, 90, 89, 205, 206] };
        let yaml = parse_ros_yaml(YAML, "m.yaml").unwrap();
        let known = RosReadOptions { unknown_is_blocked: false, ..RosReadOptions::default() };
        let (g, _) = occupancy_from_pgm(&pgm, &yaml, &known).unwrap();
        let blocked: Vec<bool> = (0..5).map(|i| g.is_blocked_index(i)).collect();
        assert_eq!(blocked, [true, false, true, false, false]);
        let (g, _) = occupancy_from_pgm(&pgm, &yaml, &RosReadOptions::default()).unwrap();
        let blocked: Vec<bool> = (0..5).map(|i| g.is_blocked_index(i)).collect();
        assert_eq!(blocked, [true, true, true, true, false]); // 90 and 205 are unknown
        let negated = RosMapYaml { negate: true, ..yaml };
        let (g, _) = occupancy_from_pgm(&pgm, &negated, &known).unwrap();
        let blocked: Vec<bool> = (0..5).map(|i| g.is_blocked_index(i)).collect();
        assert_eq!(blocked, [false, false, false, true, true]);
    }

    #[test]
    fn image_channels_follow_nav2() {
        let yaml = parse_ros_yaml(YAML, "m.yaml").unwrap();
        let open = RosReadOptions { unknown_is_blocked: false, ..RosReadOptions::default() };
        let blocked = |m: &RosMap| (0..m.grid.n_cells()).map(|i| m.grid.is_blocked_index(i)).collect::<Vec<_>>();
        // 16-bit grey + alpha: opaque white, transparent white ((3 + 0) / 4 = ¾: unknown),
        // opaque black ((0 + 1) / 4 = ¼: occupancy ¾, occupied).
        let ga = MapImage {
            width: 3,
            height: 1,
            channels: ImageChannels::GreyAlpha,
            maxval: 65535,
            samples: vec![65535, 65535, 65535, 0, 0, 65535],
        };
        let m = occupancy_from_image(&ga, &yaml, &open).unwrap();
        assert_eq!((m.unknown.clone(), blocked(&m)), (vec![false, true, false], vec![false, false, true]));
        // Scale mode leaves alpha out of the shade: any pixel not opaque is unknown.
        let scale = RosMapYaml { mode: RosMapMode::Scale, ..yaml.clone() };
        let m = occupancy_from_image(&ga, &scale, &open).unwrap();
        assert_eq!((m.unknown.clone(), blocked(&m)), (vec![false, true, false], vec![false, false, true]));
        // RGB: the mean of the channels. (255, 255, 0): shade ⅔, occupancy ⅓, unknown.
        let rgb = MapImage {
            width: 2,
            height: 1,
            channels: ImageChannels::Rgb,
            maxval: 255,
            samples: vec![255, 255, 0, 10, 0, 20],
        };
        let m = occupancy_from_image(&rgb, &yaml, &open).unwrap();
        assert_eq!((m.unknown.clone(), blocked(&m)), (vec![true, false], vec![false, true]));
        // Raw: round(255 · shade): (10 + 0 + 20) / 3 = 10 % occupancy, a cost.
        let raw = RosMapYaml { mode: RosMapMode::Raw, ..yaml.clone() };
        let m = occupancy_from_image(&rgb, &raw, &open).unwrap();
        assert_eq!((m.unknown.clone(), m.grid.cost_index(1)), (vec![true, false], 1 + (99.0f64 * 0.1).round() as u8));
        // A 16-bit raw value is scaled to 0..=255 first, as Nav2 reads it.
        let pgm16 = MapImage::from(Pgm { width: 1, height: 1, maxval: 65535, samples: vec![100 * 257] });
        assert!(occupancy_from_image(&pgm16, &raw, &open).unwrap().grid.is_blocked_index(0));
    }

    #[test]
    fn raw_mode_reads_percentages() {
        let pgm = Pgm { width: 4, height: 1, maxval: 255, samples: vec![0, 50, 100, 255] };
        let yaml = RosMapYaml { mode: RosMapMode::Raw, ..parse_ros_yaml(YAML, "m.yaml").unwrap() };
        let (g, _) = occupancy_from_pgm(&pgm, &yaml, &RosReadOptions::default()).unwrap();
        assert_eq!((g.cost_index(0), g.cost_index(1)), (1, 1 + (99.0f64 * 0.5).round() as u8));
        assert!(g.is_blocked_index(2) && g.is_blocked_index(3));
    }
}
