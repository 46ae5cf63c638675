//! Moving AI 2D benchmark files: `.map` grids and `.map.scen` scenario lists.
//!
//! Format (Sturtevant 2012, <https://movingai.com/benchmarks/formats.html>):
//!
//! ```text
//! type octile            .map: four header lines, then `height` rows of `width` characters
//! height 3               passable: .  G  S       blocked: @  O  T  W
//! width 4                (x, y) = (column, row), (0, 0) top-left
//! map
//! ....
//! .@@.
//! ....
//!
//! version 1              .map.scen: `version 1` or `version 1.0`, then one problem per line:
//! 0  arena.map  49  49  1  11  1  12  1.00000000
//! bucket map width height start_x start_y goal_x goal_y optimal_length
//! ```
//!
//! Reader rules: `\r` is stripped (CRLF files), a missing final newline is fine, trailing
//! blank lines are ignored; scenario fields may be separated by tabs or spaces. The `map`
//! field of a scenario is a name, not a path: match it with [`map_name_matches`] (basename
//! comparison). The size in a map header is checked against [`GridLimits`] before any cell
//! storage is allocated. Every malformed input gives [`GridError::Parse`] naming the file,
//! the 1-based line and what was expected; nothing panics.
//!
//! Passability follows the benchmark semantics for agents on ground: `.` `G` `S` free,
//! `@` `O` `T` `W` blocked. [`parse_map_terrain`] keeps the terrain class of every cell for
//! users who need to tell trees and water from walls.
//!
//! ```
//! use pp_grid::movingai::{parse_map, parse_scen};
//! use pp_grid::{Cell2, GridLimits};
//! let grid = parse_map("type octile\nheight 2\nwidth 3\nmap\n..@\nS.T\n", "tiny.map", GridLimits::DEFAULT).unwrap();
//! assert_eq!((grid.width(), grid.height()), (3, 2));
//! assert!(grid.is_blocked(Cell2::new(2, 0)) && grid.is_blocked(Cell2::new(2, 1)));
//! let rows = parse_scen("version 1\n0\ttiny.map\t3\t2\t0\t0\t1\t1\t1.41421356\n", "tiny.map.scen").unwrap();
//! assert_eq!(rows[0].goal, Cell2::new(1, 1));
//! assert_eq!(rows[0].tolerance, 1e-6);
//! ```

use crate::files::{numbered_lines, quote, read_head, read_text, write_bytes};
use crate::{Cell2, Grid2, GridError, GridLimits};
use std::path::Path;

/// The terrain class of a Moving AI map cell.
///
/// ```
/// use pp_grid::movingai::Terrain;
/// assert_eq!(Terrain::from_char('T'), Some(Terrain::Trees));
/// assert!(Terrain::Swamp.is_passable() && !Terrain::Water.is_passable());
/// assert_eq!(Terrain::OutOfBounds.to_char(), '@');
/// assert_eq!(Terrain::from_char('x'), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Terrain {
    /// `.`: passable ground.
    Ground,
    /// `G`: passable grass.
    Grass,
    /// `S`: swamp, passable from ground (cost 1 in the benchmark scenarios).
    Swamp,
    /// `T`: trees, not passable.
    Trees,
    /// `W`: water, not passable from ground.
    Water,
    /// `@` or `O`: out of bounds.
    OutOfBounds,
}

impl Terrain {
    /// The terrain of a map character, `None` for a character the format does not define.
    #[must_use]
    pub fn from_char(ch: char) -> Option<Terrain> {
        Some(match ch {
            '.' => Terrain::Ground,
            'G' => Terrain::Grass,
            'S' => Terrain::Swamp,
            'T' => Terrain::Trees,
            'W' => Terrain::Water,
            '@' | 'O' => Terrain::OutOfBounds,
            _ => return None,
        })
    }

    /// The character written for this terrain (`@` for out of bounds).
    #[must_use]
    pub fn to_char(self) -> char {
        match self {
            Terrain::Ground => '.',
            Terrain::Grass => 'G',
            Terrain::Swamp => 'S',
            Terrain::Trees => 'T',
            Terrain::Water => 'W',
            Terrain::OutOfBounds => '@',
        }
    }

    /// Whether an agent on ground may enter this terrain (`.`, `G`, `S`).
    #[must_use]
    pub fn is_passable(self) -> bool {
        matches!(self, Terrain::Ground | Terrain::Grass | Terrain::Swamp)
    }
}

/// A Moving AI map with the terrain class of every cell (row-major, `y · width + x`).
///
/// ```
/// use pp_grid::movingai::{parse_map_terrain, Terrain};
/// use pp_grid::{Cell2, GridLimits};
/// let text = "type octile\nheight 1\nwidth 3\nmap\n.TW\n";
/// let map = parse_map_terrain(text, "t.map", GridLimits::DEFAULT).unwrap();
/// assert_eq!(map.terrain(Cell2::new(1, 0)), Terrain::Trees);
/// assert_eq!(map.to_grid().n_blocked(), 2);
/// assert_eq!(map.to_map_string(), text);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TerrainMap {
    width: u32,
    height: u32,
    cells: Vec<Terrain>,
}

impl TerrainMap {
    /// Number of columns.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Number of rows.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The terrain of a cell (in bounds).
    ///
    /// # Panics
    /// When the cell is outside the map.
    #[must_use]
    pub fn terrain(&self, cell: Cell2) -> Terrain {
        assert!(cell.x < self.width && cell.y < self.height, "cell {cell} outside the map");
        self.cells[cell.y as usize * self.width as usize + cell.x as usize]
    }

    /// The terrain at signed coordinates, `None` outside the map.
    ///
    /// ```
    /// use pp_grid::movingai::{parse_map_terrain, Terrain};
    /// let map = parse_map_terrain("type octile\nheight 1\nwidth 1\nmap\nS", "s.map", Default::default()).unwrap();
    /// assert_eq!(map.terrain_at(0, 0), Some(Terrain::Swamp));
    /// assert_eq!(map.terrain_at(1, 0), None);
    /// ```
    #[must_use]
    pub fn terrain_at(&self, x: i64, y: i64) -> Option<Terrain> {
        let inside = 0 <= x && x < i64::from(self.width) && 0 <= y && y < i64::from(self.height);
        inside.then(|| self.cells[y as usize * self.width as usize + x as usize])
    }

    /// The occupancy grid: blocked where the terrain is not passable from ground.
    #[must_use]
    pub fn to_grid(&self) -> Grid2 {
        let mut grid =
            Grid2::with_limits(self.width, self.height, GridLimits { max_cells: u64::MAX, ..GridLimits::DEFAULT })
                .expect("dimensions are positive: they were checked when the map was parsed");
        for (i, t) in self.cells.iter().enumerate() {
            if !t.is_passable() {
                grid.set_blocked_index(i, true);
            }
        }
        grid
    }

    /// The map in `.map` format, one character per terrain (`O` is written as `@`).
    #[must_use]
    pub fn to_map_string(&self) -> String {
        let mut s = header_text(self.width, self.height);
        for row in self.cells.chunks(self.width as usize) {
            s.extend(row.iter().map(|t| t.to_char()));
            s.push('\n');
        }
        s
    }
}

/// The header of a `.map`: width, height and the line of the `map` keyword. `next_line`
/// yields the numbered lines.
fn parse_header<'t>(
    lines: &mut impl Iterator<Item = (usize, &'t str)>,
    file: &Path,
) -> Result<(u32, u32, usize), GridError> {
    let mut last = 0;
    let mut next = |expected: &str| -> Result<(usize, &'t str), GridError> {
        match lines.next() {
            Some((n, line)) => {
                last = n;
                Ok((n, line))
            }
            None => Err(GridError::parse(file, last + 1, format!("unexpected end of file, expected {expected}"))),
        }
    };
    let (n, line) = next("`type octile`")?;
    let mut words = line.split_whitespace();
    if words.next() != Some("type") || words.next() != Some("octile") || words.next().is_some() {
        return Err(GridError::parse(file, n, format!("expected `type octile`, found {}", quote(line))));
    }
    let (mut width, mut height) = (None, None);
    let map_line = loop {
        let (n, line) = next("`height N`, `width N` or `map`")?;
        let words: Vec<&str> = line.split_whitespace().take(3).collect();
        match words.as_slice() {
            ["map"] => break n,
            [key @ ("height" | "width"), value] => {
                let slot = if *key == "height" { &mut height } else { &mut width };
                if slot.is_some() {
                    return Err(GridError::parse(file, n, format!("`{key}` given twice, expected `map` next")));
                }
                match value.parse::<u32>() {
                    Ok(v) if v > 0 => *slot = Some(v),
                    _ => {
                        return Err(GridError::parse(
                            file,
                            n,
                            format!("expected a positive integer {key}, found {}", quote(value)),
                        ));
                    }
                }
            }
            _ => {
                return Err(GridError::parse(
                    file,
                    n,
                    format!("expected `height N`, `width N` or `map`, found {}", quote(line)),
                ));
            }
        }
    };
    let (Some(width), Some(height)) = (width, height) else {
        let missing = if height.is_none() { "height" } else { "width" };
        return Err(GridError::parse(file, map_line, format!("expected a `{missing} N` line before `map`")));
    };
    Ok((width, height, map_line))
}

/// Parses the header and rows, calling `cell(index, terrain)` for every cell after `alloc`
/// accepted the dimensions.
fn parse_map_with<T>(
    text: &str,
    file: &Path,
    limits: GridLimits,
    alloc: impl FnOnce(u32, u32) -> T,
    mut cell: impl FnMut(&mut T, usize, Terrain),
) -> Result<T, GridError> {
    let mut lines = numbered_lines(text);
    let (width, height, map_line) = parse_header(&mut lines, file)?;
    let cells = limits.check_in_file(&[u64::from(width), u64::from(height)], file, map_line)?;
    // The rows hold one byte per cell at least: a header promising more than the file holds
    // is refused before the cells are allocated.
    if (text.len() as u64) < cells {
        return Err(GridError::parse(
            file,
            map_line + 1,
            format!(
                "the header's {width}×{height} map needs at least {cells} bytes of rows, the file has {} bytes",
                text.len()
            ),
        ));
    }
    let mut out = alloc(width, height);
    let mut last = map_line;
    for y in 0..height as usize {
        let Some((n, line)) = lines.next() else {
            return Err(GridError::parse(
                file,
                last + 1,
                format!("unexpected end of file, expected {height} map rows, found {y}"),
            ));
        };
        last = n;
        let row = line.trim_end_matches([' ', '\t']);
        let mut x = 0usize;
        for ch in row.chars() {
            if x == width as usize {
                return Err(GridError::parse(
                    file,
                    n,
                    format!("row has {} cells, expected {width} (the header's width)", row.chars().count()),
                ));
            }
            let Some(t) = Terrain::from_char(ch) else {
                return Err(GridError::parse(
                    file,
                    n,
                    format!("unexpected character {ch:?} at column {} (expected one of . G S @ O T W)", x + 1),
                ));
            };
            cell(&mut out, y * width as usize + x, t);
            x += 1;
        }
        if x != width as usize {
            return Err(GridError::parse(file, n, format!("row has {x} cells, expected {width} (the header's width)")));
        }
    }
    for (n, line) in lines {
        if !line.trim().is_empty() {
            return Err(GridError::parse(
                file,
                n,
                format!("expected end of file after {height} map rows, found {}", quote(line)),
            ));
        }
    }
    Ok(out)
}

/// The `(width, height)` of a `.map` file from its header alone (the first 4 KiB are
/// read), so a caller can refuse a map too large for its search before loading it.
///
/// # Errors
/// [`GridError::Io`] when unreadable; [`GridError::Parse`] for a malformed header.
///
/// ```
/// use pp_grid::movingai::{read_map_size, write_map_file};
/// let path = std::env::temp_dir().join("pp_grid_doc_size.map");
/// write_map_file(&pp_grid::Grid2::new(7, 3).unwrap(), &path).unwrap();
/// assert_eq!(read_map_size(&path).unwrap(), (7, 3));
/// ```
pub fn read_map_size(path: &Path) -> Result<(u32, u32), GridError> {
    let head = read_head(path, 4096)?;
    let text = String::from_utf8_lossy(&head);
    let (width, height, _) = parse_header(&mut numbered_lines(&text), path)?;
    Ok((width, height))
}

/// Parses a `.map` text into an occupancy grid; `file` names the source in errors.
///
/// # Errors
/// [`GridError::Parse`] (file, line, what was expected) for a malformed header, a ragged
/// row, an unknown character, missing or extra rows, or a header promising more cells than
/// the text holds; [`GridError::LimitExceeded`] (naming the file and line) when the
/// header's size exceeds `limits` (both checked before allocation).
///
/// ```
/// use pp_grid::movingai::parse_map;
/// use pp_grid::GridLimits;
/// let e = parse_map("type octile\nheight 2\nwidth 2\nmap\n..\n.x\n", "m.map", GridLimits::DEFAULT).unwrap_err();
/// assert_eq!(e.to_string(), "m.map:6: unexpected character 'x' at column 2 (expected one of . G S @ O T W)");
/// ```
pub fn parse_map(text: &str, file: impl AsRef<Path>, limits: GridLimits) -> Result<Grid2, GridError> {
    let file = file.as_ref();
    parse_map_with(
        text,
        file,
        limits,
        |w, h| Grid2::with_limits(w, h, limits),
        |grid, i, t| {
            if let Ok(grid) = grid
                && !t.is_passable()
            {
                grid.set_blocked_index(i, true);
            }
        },
    )?
}

/// Parses a `.map` text keeping the terrain class of every cell.
///
/// # Errors
/// As [`parse_map`].
///
/// ```
/// use pp_grid::movingai::{parse_map_terrain, Terrain};
/// use pp_grid::Cell2;
/// let map = parse_map_terrain("type octile\nheight 1\nwidth 2\nmap\nGW", "g.map", Default::default()).unwrap();
/// assert_eq!(map.terrain(Cell2::new(0, 0)), Terrain::Grass);
/// ```
pub fn parse_map_terrain(text: &str, file: impl AsRef<Path>, limits: GridLimits) -> Result<TerrainMap, GridError> {
    parse_map_with(
        text,
        file.as_ref(),
        limits,
        |width, height| TerrainMap { width, height, cells: vec![Terrain::Ground; width as usize * height as usize] },
        |map, i, t| map.cells[i] = t,
    )
}

/// Reads a `.map` file into an occupancy grid under [`GridLimits::DEFAULT`].
///
/// # Errors
/// [`GridError::Io`] when the file cannot be read, otherwise as [`parse_map`].
///
/// ```
/// use pp_grid::movingai::read_map;
/// let e = read_map(std::path::Path::new("/nonexistent/x.map")).unwrap_err();
/// assert!(e.to_string().starts_with("/nonexistent/x.map: "));
/// ```
pub fn read_map(path: &Path) -> Result<Grid2, GridError> {
    read_map_with_limits(path, GridLimits::DEFAULT)
}

/// Reads a `.map` file, refusing a header size past `limits` before allocating.
///
/// # Errors
/// As [`read_map`], plus [`GridError::LimitExceeded`] (cells or file length).
///
/// ```
/// use pp_grid::movingai::{read_map_with_limits, write_map_file};
/// use pp_grid::{Grid2, GridError, GridLimits};
/// let path = std::env::temp_dir().join("pp_grid_doc_limits.map");
/// write_map_file(&Grid2::new(20, 20).unwrap(), &path).unwrap();
/// let e = read_map_with_limits(&path, GridLimits { max_cells: 100, ..GridLimits::DEFAULT }).unwrap_err();
/// assert!(matches!(e, GridError::LimitExceeded { line: 4, limit: 100, field: "max_cells", .. }));
/// assert!(e.to_string().ends_with("pp_grid_doc_limits.map:4: a 20×20 grid has 400 cells, above the limit of 100 (GridLimits::max_cells)"));
/// ```
pub fn read_map_with_limits(path: &Path, limits: GridLimits) -> Result<Grid2, GridError> {
    parse_map(&read_text(path, limits)?, path, limits)
}

/// Reads a `.map` file keeping every cell's terrain class.
///
/// # Errors
/// As [`read_map_with_limits`].
///
/// ```
/// use pp_grid::movingai::{read_map_terrain, write_map_file};
/// use pp_grid::{Grid2, GridLimits};
/// let path = std::env::temp_dir().join("pp_grid_doc_terrain.map");
/// write_map_file(&Grid2::new(3, 2).unwrap(), &path).unwrap();
/// assert_eq!(read_map_terrain(&path, GridLimits::DEFAULT).unwrap().width(), 3);
/// ```
pub fn read_map_terrain(path: &Path, limits: GridLimits) -> Result<TerrainMap, GridError> {
    parse_map_terrain(&read_text(path, limits)?, path, limits)
}

fn header_text(width: u32, height: u32) -> String {
    format!("type octile\nheight {height}\nwidth {width}\nmap\n")
}

/// Writes a grid in `.map` format: `.` free, `@` blocked, LF line endings. Costs are not
/// representable in this format and are dropped.
///
/// ```
/// use pp_grid::movingai::{parse_map, write_map};
/// use pp_grid::{Grid2, GridLimits};
/// let g = Grid2::from_ascii(".#\n..\n").unwrap();
/// let text = write_map(&g);
/// assert_eq!(text, "type octile\nheight 2\nwidth 2\nmap\n.@\n..\n");
/// assert_eq!(parse_map(&text, "r.map", GridLimits::DEFAULT).unwrap(), g);
/// ```
#[must_use]
pub fn write_map(grid: &Grid2) -> String {
    let mut s = header_text(grid.width(), grid.height());
    s.reserve((grid.width() as usize + 1) * grid.height() as usize);
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            s.push(if grid.is_blocked(Cell2::new(x, y)) { '@' } else { '.' });
        }
        s.push('\n');
    }
    s
}

/// Writes a grid to a `.map` file (see [`write_map`]).
///
/// # Errors
/// [`GridError::Io`] naming the file.
///
/// ```
/// use pp_grid::movingai::{read_map, write_map_file};
/// use pp_grid::Grid2;
/// let g = Grid2::from_ascii("..#\n").unwrap();
/// let path = std::env::temp_dir().join("pp_grid_doc_write.map");
/// write_map_file(&g, &path).unwrap();
/// assert_eq!(read_map(&path).unwrap(), g);
/// ```
pub fn write_map_file(grid: &Grid2, path: &Path) -> Result<(), GridError> {
    write_bytes(path, write_map(grid).as_bytes())
}

/// One problem of a `.map.scen` file.
///
/// ```
/// use pp_grid::movingai::parse_scen;
/// let rows = parse_scen("version 1.0\n7 maps/dao/a.map 9 8 1 2 3 4 29.07\n", "a.map.scen").unwrap();
/// let r = &rows[0];
/// assert_eq!((r.bucket, r.map.as_str(), r.width, r.height, r.line), (7, "maps/dao/a.map", 9, 8, 2));
/// assert_eq!(r.map_basename(), "a.map");
/// assert!(r.matches_optimal(29.074) && !r.matches_optimal(29.08));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ScenRow {
    /// The bucket (first column); by construction ⌊optimal / 4⌋ in the benchmark files.
    pub bucket: u32,
    /// The map name as written (a name, not a usable path; see [`map_name_matches`]).
    pub map: String,
    /// Map width the problem was made for, in cells.
    pub width: u32,
    /// Map height the problem was made for, in cells.
    pub height: u32,
    /// Start cell.
    pub start: Cell2,
    /// Goal cell.
    pub goal: Cell2,
    /// Optimal path length (8-connected, diagonal √2, no corner cutting).
    pub optimal: f64,
    /// 1-based line of this row in its file.
    pub line: usize,
    /// Absolute tolerance for comparing a computed length with `optimal`, derived from how
    /// the value was printed (see [`optimal_tolerance`]).
    pub tolerance: f64,
}

impl ScenRow {
    /// The file name part of [`ScenRow::map`] (after the last `/` or `\`).
    #[must_use]
    pub fn map_basename(&self) -> &str {
        basename(&self.map)
    }

    /// Whether a computed length agrees with the optimal one: `|cost − optimal| ≤ tolerance`.
    #[must_use]
    pub fn matches_optimal(&self, cost: f64) -> bool {
        (cost - self.optimal).abs() <= self.tolerance
    }
}

fn basename(name: &str) -> &str {
    name.rsplit(['/', '\\']).next().unwrap_or(name)
}

/// Whether a scenario's map field names this map file: their basenames are equal.
///
/// The field is a name such as `maps/wc3maps/dustwallowkeys.map` or `arena.map`, not a
/// path relative to anything on disk.
///
/// ```
/// use pp_grid::movingai::map_name_matches;
/// use std::path::Path;
/// assert!(map_name_matches("maps/wc3maps/dustwallowkeys.map", Path::new("/data/wc3maps512/dustwallowkeys.map")));
/// assert!(!map_name_matches("arena.map", Path::new("arena2.map")));
/// ```
#[must_use]
pub fn map_name_matches(name: &str, map_file: &Path) -> bool {
    map_file.file_name().and_then(|f| f.to_str()).is_some_and(|f| f == basename(name))
}

/// The comparison tolerance for an optimal length printed as `printed` with value `value`,
/// following the advice of the benchmark README:
///
/// ```text
/// ≥ 7 decimals (V2 files, "%.8f")         1e-6                 (covers exact √2 vs 1.414213562)
/// exactly 2 decimals (wc3maps512)         0.005 + 1e-6         (half a unit of the last digit)
/// otherwise (6 significant digits, V1)    1e-5 · value + 1e-9  (trailing zeros were dropped)
/// ```
///
/// ```
/// use pp_grid::movingai::optimal_tolerance;
/// assert_eq!(optimal_tolerance("3.41421356", 3.41421356), 1e-6);
/// assert_eq!(optimal_tolerance("197.11", 197.11), 0.005 + 1e-6);
/// assert_eq!(optimal_tolerance("1177.2", 1177.2), 1e-5 * 1177.2 + 1e-9);
/// ```
#[must_use]
pub fn optimal_tolerance(printed: &str, value: f64) -> f64 {
    let decimals = printed.split_once('.').map_or(0, |(_, frac)| frac.chars().take_while(char::is_ascii_digit).count());
    if decimals >= 7 {
        1e-6
    } else if decimals == 2 {
        0.005 + 1e-6
    } else {
        1e-5 * value.abs() + 1e-9
    }
}

/// Parses a `.map.scen` text; `file` names the source in errors.
///
/// The first non-blank line must be `version 1` or `version 1.0`; blank lines are skipped;
/// each other line has the nine whitespace-separated fields of [`ScenRow`].
///
/// # Errors
/// [`GridError::Parse`] naming the file, line and the field that was expected.
///
/// ```
/// use pp_grid::movingai::parse_scen;
/// let e = parse_scen("version 1\n0\ta.map\t4\t4\t0\t0\t1\n", "a.map.scen").unwrap_err();
/// assert_eq!(e.to_string(), "a.map.scen:2: expected 9 fields (bucket map width height start_x start_y goal_x goal_y optimal), found 7");
/// assert!(parse_scen("version 2\n", "b.map.scen").is_err());
/// ```
pub fn parse_scen(text: &str, file: impl AsRef<Path>) -> Result<Vec<ScenRow>, GridError> {
    parse_scen_with_limits(text, file, GridLimits::DEFAULT)
}

/// [`parse_scen`], refusing more than `limits.max_rows` problems.
///
/// # Errors
/// As [`parse_scen`], plus [`GridError::LimitExceeded`] naming the first row past the limit.
///
/// ```
/// use pp_grid::movingai::parse_scen_with_limits;
/// use pp_grid::{GridError, GridLimits};
/// let text = "version 1\n0 m.map 4 4 0 0 1 1 1.41\n0 m.map 4 4 0 0 1 1 1.41\n";
/// let one = GridLimits { max_rows: 1, ..GridLimits::DEFAULT };
/// let e = parse_scen_with_limits(text, "m.map.scen", one).unwrap_err();
/// assert!(matches!(e, GridError::LimitExceeded { line: 3, field: "max_rows", .. }));
/// ```
pub fn parse_scen_with_limits(
    text: &str,
    file: impl AsRef<Path>,
    limits: GridLimits,
) -> Result<Vec<ScenRow>, GridError> {
    let file = file.as_ref();
    let mut lines = numbered_lines(text).filter(|(_, l)| !l.trim().is_empty());
    let Some((n, first)) = lines.next() else {
        return Err(GridError::parse(file, 1, "unexpected end of file, expected `version 1`"));
    };
    let words: Vec<&str> = first.split_whitespace().collect();
    if !matches!(words.as_slice(), ["version", "1" | "1.0"]) {
        return Err(GridError::parse(
            file,
            n,
            format!("expected `version 1` or `version 1.0`, found {}", quote(first)),
        ));
    }
    let mut rows = Vec::new();
    for (n, line) in lines {
        if limits.max_rows <= rows.len() as u64 {
            return Err(too_many_rows(file, n, limits));
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() != 9 {
            return Err(GridError::parse(
                file,
                n,
                format!(
                    "expected 9 fields (bucket map width height start_x start_y goal_x goal_y optimal), found {}",
                    fields.len()
                ),
            ));
        }
        let int = |k: usize, name: &str| -> Result<u32, GridError> {
            fields[k].parse::<u32>().map_err(|_| {
                GridError::parse(
                    file,
                    n,
                    format!("field {}: expected a non-negative integer {name}, found {}", k + 1, quote(fields[k])),
                )
            })
        };
        let optimal: f64 = fields[8].parse().ok().filter(|v: &f64| v.is_finite() && 0.0 <= *v).ok_or_else(|| {
            GridError::parse(
                file,
                n,
                format!("field 9: expected a non-negative optimal length, found {}", quote(fields[8])),
            )
        })?;
        rows.push(ScenRow {
            bucket: int(0, "bucket")?,
            map: fields[1].to_string(),
            width: int(2, "map width")?,
            height: int(3, "map height")?,
            start: Cell2::new(int(4, "start x")?, int(5, "start y")?),
            goal: Cell2::new(int(6, "goal x")?, int(7, "goal y")?),
            optimal,
            line: n,
            tolerance: optimal_tolerance(fields[8], optimal),
        });
    }
    Ok(rows)
}

/// Reads a `.map.scen` file.
///
/// # Errors
/// [`GridError::Io`] when unreadable, otherwise as [`parse_scen`].
///
/// ```
/// use pp_grid::movingai::{read_scen, write_scen_file, ScenRow};
/// use pp_grid::Cell2;
/// let row = ScenRow { bucket: 0, map: "m.map".into(), width: 4, height: 4, start: Cell2::new(0, 0),
///     goal: Cell2::new(3, 0), optimal: 3.0, line: 2, tolerance: 1e-6 };
/// let path = std::env::temp_dir().join("pp_grid_doc.map.scen");
/// write_scen_file(std::slice::from_ref(&row), &path).unwrap();
/// assert_eq!(read_scen(&path).unwrap(), vec![row]);
/// ```
pub fn read_scen(path: &Path) -> Result<Vec<ScenRow>, GridError> {
    read_scen_with_limits(path, GridLimits::DEFAULT)
}

/// Reads a `.map.scen` file under `limits` (file length and number of rows).
///
/// # Errors
/// As [`read_scen`], plus [`GridError::LimitExceeded`].
///
/// ```
/// use pp_grid::movingai::read_scen_with_limits;
/// use pp_grid::{GridError, GridLimits};
/// let path = std::env::temp_dir().join("pp_grid_doc_limits.map.scen");
/// std::fs::write(&path, "version 1\n0 m.map 4 4 0 0 1 1 1.41\n").unwrap();
/// let tiny = GridLimits { max_file_bytes: 10, ..GridLimits::DEFAULT };
/// let e = read_scen_with_limits(&path, tiny).unwrap_err();
/// assert!(matches!(e, GridError::LimitExceeded { field: "max_file_bytes", .. }));
/// ```
pub fn read_scen_with_limits(path: &Path, limits: GridLimits) -> Result<Vec<ScenRow>, GridError> {
    parse_scen_with_limits(&read_text(path, limits)?, path, limits)
}

/// The error for a scenario row past `limits.max_rows`.
pub(crate) fn too_many_rows(file: &Path, line: usize, limits: GridLimits) -> GridError {
    GridError::LimitExceeded {
        file: file.to_path_buf(),
        line,
        what: format!("the scenario has more than {} problems", limits.max_rows),
        limit: limits.max_rows,
        field: "max_rows",
    }
}

/// Writes scenario rows in `.map.scen` format: `version 1`, tab-separated fields, optimal
/// lengths with 8 decimals (so they read back with tolerance 1e-6).
///
/// ```
/// use pp_grid::movingai::{write_scen, ScenRow};
/// use pp_grid::Cell2;
/// let row = ScenRow { bucket: 0, map: "m.map".into(), width: 4, height: 4, start: Cell2::new(0, 0),
///     goal: Cell2::new(1, 1), optimal: std::f64::consts::SQRT_2, line: 0, tolerance: 0.0 };
/// assert_eq!(write_scen(&[row]), "version 1\n0\tm.map\t4\t4\t0\t0\t1\t1\t1.41421356\n");
/// ```
#[must_use]
pub fn write_scen(rows: &[ScenRow]) -> String {
    let mut s = String::from("version 1\n");
    for r in rows {
        s.push_str(&format!(
            "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{:.8}\n",
            r.bucket, r.map, r.width, r.height, r.start.x, r.start.y, r.goal.x, r.goal.y, r.optimal
        ));
    }
    s
}

/// Writes scenario rows to a file (see [`write_scen`]).
///
/// # Errors
/// [`GridError::Io`] naming the file.
pub fn write_scen_file(rows: &[ScenRow], path: &Path) -> Result<(), GridError> {
    write_bytes(path, write_scen(rows).as_bytes())
}

/// Checks that a scenario row fits its map: the row's width and height equal the grid's,
/// and start and goal lie inside. Whether start and goal are free is not checked (ten
/// `dustwallowkeys` problems start in trees or water on purpose); use
/// [`Grid2::check_free`] for that.
///
/// # Errors
/// [`GridError::ScenarioMismatch`] naming `scen_file`, the row's line and the failed check
/// (`"dimensions"`, `"start"` or `"goal"`).
///
/// ```
/// use pp_grid::movingai::{check_scen_row, parse_scen};
/// use pp_grid::{Grid2, GridError};
/// use std::path::Path;
/// let grid = Grid2::new(4, 4).unwrap();
/// let rows = parse_scen("version 1\n0 m.map 4 4 0 0 3 3 4.24\n0 m.map 4 4 0 0 4 3 4.24\n", "m.map.scen").unwrap();
/// assert!(check_scen_row(&rows[0], Path::new("m.map.scen"), &grid).is_ok());
/// let e = check_scen_row(&rows[1], Path::new("m.map.scen"), &grid).unwrap_err();
/// assert!(matches!(e, GridError::ScenarioMismatch { line: 3, what: "goal", .. }));
/// assert_eq!(e.to_string(), "m.map.scen:3: goal: (4, 3) is outside the 4×4 map");
/// ```
pub fn check_scen_row(row: &ScenRow, scen_file: &Path, grid: &Grid2) -> Result<(), GridError> {
    let err = |what: &'static str, message: String| GridError::ScenarioMismatch {
        file: scen_file.to_path_buf(),
        line: row.line,
        what,
        message,
    };
    if (row.width, row.height) != (grid.width(), grid.height()) {
        return Err(err(
            "dimensions",
            format!("row says {}×{}, the map is {}×{}", row.width, row.height, grid.width(), grid.height()),
        ));
    }
    for (what, c) in [("start", row.start), ("goal", row.goal)] {
        if grid.width() <= c.x || grid.height() <= c.y {
            return Err(err(what, format!("{c} is outside the {}×{} map", grid.width(), grid.height())));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: GridLimits = GridLimits::DEFAULT;

    fn err(text: &str) -> String {
        parse_map(text, "t.map", LIMITS).unwrap_err().to_string()
    }

    #[test]
    fn crlf_and_missing_final_newline() {
        let lf = parse_map("type octile\nheight 2\nwidth 2\nmap\n.@\nT.\n", "a.map", LIMITS).unwrap();
        let crlf = parse_map("type octile\r\nheight 2\r\nwidth 2\r\nmap\r\n.@\r\nT.", "b.map", LIMITS).unwrap();
        assert_eq!(lf, crlf);
        assert_eq!(lf.n_blocked(), 2);
    }

    #[test]
    fn every_character_class() {
        let t = parse_map_terrain("type octile\nheight 1\nwidth 7\nmap\n.GS@OTW\n", "c.map", LIMITS).unwrap();
        let passable: Vec<bool> = (0..7).map(|x| t.terrain(Cell2::new(x, 0)).is_passable()).collect();
        assert_eq!(passable, [true, true, true, false, false, false, false]);
        let g = t.to_grid();
        assert_eq!(g.n_blocked(), 4);
        assert_eq!(t.to_map_string(), "type octile\nheight 1\nwidth 7\nmap\n.GS@@TW\n");
    }

    #[test]
    fn header_errors_name_line_and_expectation() {
        assert_eq!(err("type grid\n"), "t.map:1: expected `type octile`, found \"type grid\"");
        assert_eq!(
            err("type octile\nheigth 3\n"),
            "t.map:2: expected `height N`, `width N` or `map`, found \"heigth 3\""
        );
        assert_eq!(err("type octile\nheight -3\n"), "t.map:2: expected a positive integer height, found \"-3\"");
        assert_eq!(err("type octile\nheight 0\n"), "t.map:2: expected a positive integer height, found \"0\"");
        assert_eq!(err("type octile\nheight 2\nmap\n"), "t.map:3: expected a `width N` line before `map`");
        assert_eq!(err("type octile\nheight 2\nheight 2\n"), "t.map:3: `height` given twice, expected `map` next");
        assert_eq!(
            err("type octile\nheight 2\n"),
            "t.map:3: unexpected end of file, expected `height N`, `width N` or `map`"
        );
        assert_eq!(err(""), "t.map:1: unexpected end of file, expected `type octile`");
    }

    #[test]
    fn row_errors_name_line_and_expectation() {
        let h = "type octile\nheight 2\nwidth 3\nmap\n";
        assert_eq!(err(&format!("{h}...\n..\n")), "t.map:6: row has 2 cells, expected 3 (the header's width)");
        assert_eq!(err(&format!("{h}....\n...\n")), "t.map:5: row has 4 cells, expected 3 (the header's width)");
        assert_eq!(
            err(&format!("{h}...\n.#.\n")),
            "t.map:6: unexpected character '#' at column 2 (expected one of . G S @ O T W)"
        );
        assert_eq!(err(&format!("{h}...\n")), "t.map:6: unexpected end of file, expected 2 map rows, found 1");
        assert_eq!(
            err(&format!("{h}...\n...\n...\n")),
            "t.map:7: expected end of file after 2 map rows, found \"...\""
        );
        // trailing blank lines are fine
        assert!(parse_map(&format!("{h}...\n...\n\n\r\n"), "t.map", LIMITS).is_ok());
    }

    #[test]
    fn too_large_header_refused_before_allocation() {
        // 4 billion cells would need 512 MiB of bits; the limit refuses it before any allocation.
        let text = "type octile\nheight 65536\nwidth 65536\nmap\n";
        let e = parse_map(text, "big.map", GridLimits { max_cells: 16, ..LIMITS }).unwrap_err();
        assert_eq!(
            e.to_string(),
            "big.map:4: a 65536×65536 grid has 4294967296 cells, above the limit of 16 (GridLimits::max_cells)"
        );
        let e = parse_map_terrain(text, "big.map", GridLimits::DEFAULT).unwrap_err();
        assert!(matches!(e, GridError::LimitExceeded { line: 4, field: "max_cells", .. }));
    }

    #[test]
    fn header_promising_more_rows_than_the_text_holds_is_refused_before_allocation() {
        // 11 585² cells fit the default limit (2²⁷), but a 45-byte file cannot hold them.
        let text = "type octile\nheight 11585\nwidth 11585\nmap\n";
        let e = err(text);
        assert_eq!(
            e,
            "t.map:5: the header's 11585×11585 map needs at least 134212225 bytes of rows, the file has 41 bytes"
        );
        assert!(parse_map_terrain(text, "t.map", LIMITS).is_err());
    }

    #[test]
    fn scen_row_limit() {
        let text = "version 1\n0 m 4 4 0 0 1 1 2\n\n0 m 4 4 0 0 1 1 2\n";
        let two = GridLimits { max_rows: 2, ..LIMITS };
        assert_eq!(parse_scen_with_limits(text, "s", two).unwrap().len(), 2);
        let one = GridLimits { max_rows: 1, ..LIMITS };
        let e = parse_scen_with_limits(text, "s", one).unwrap_err();
        assert_eq!(
            e.to_string(),
            "s:4: the scenario has more than 1 problems, above the limit of 1 (GridLimits::max_rows)"
        );
    }

    #[test]
    fn scen_versions_separators_and_tolerances() {
        let tab = "version 1\n0\tmaps/dao/x.map\t5\t6\t1\t2\t3\t4\t2.82842712\n";
        let space = "version 1.0\r\n0 maps/dao/x.map 5 6 1 2 3 4 2.83\r\n";
        let v1 = "version 1\n\n0\tx.map\t5\t6\t1\t2\t3\t4\t2.82843\n";
        let a = parse_scen(tab, "a").unwrap();
        let b = parse_scen(space, "b").unwrap();
        let c = parse_scen(v1, "c").unwrap();
        assert_eq!((a[0].start, a[0].goal), (b[0].start, b[0].goal));
        assert_eq!(a[0].tolerance, 1e-6);
        assert_eq!(b[0].tolerance, 0.005 + 1e-6);
        assert_eq!(c[0].tolerance, 1e-5 * 2.82843 + 1e-9);
        assert_eq!(c[0].line, 3);
        let exact = 2.0 * std::f64::consts::SQRT_2;
        assert!(a[0].matches_optimal(exact) && b[0].matches_optimal(exact) && c[0].matches_optimal(exact));
        assert!(!a[0].matches_optimal(exact + 1e-5));
    }

    #[test]
    fn scen_field_errors() {
        let e = parse_scen("version 1\n0 m 4 4 0 x 1 1 2\n", "s.scen").unwrap_err();
        assert_eq!(e.to_string(), "s.scen:2: field 6: expected a non-negative integer start y, found \"x\"");
        let e = parse_scen("version 1\n0 m 4 4 0 0 1 1 -2\n", "s.scen").unwrap_err();
        assert_eq!(e.to_string(), "s.scen:2: field 9: expected a non-negative optimal length, found \"-2\"");
        let e = parse_scen("", "s.scen").unwrap_err();
        assert_eq!(e.to_string(), "s.scen:1: unexpected end of file, expected `version 1`");
        let e = parse_scen("0 m 4 4 0 0 1 1 2\n", "s.scen").unwrap_err();
        assert_eq!(e.to_string(), "s.scen:1: expected `version 1` or `version 1.0`, found \"0 m 4 4 0 0 1 1 2\"");
    }

    #[test]
    fn check_scen_row_dimensions() {
        let grid = Grid2::new(4, 5).unwrap();
        let rows = parse_scen("version 1\n0 m 5 4 0 0 1 1 2\n0 m 4 5 0 5 1 1 2\n", "s").unwrap();
        let e = check_scen_row(&rows[0], Path::new("s"), &grid).unwrap_err();
        assert_eq!(e.to_string(), "s:2: dimensions: row says 5×4, the map is 4×5");
        let e = check_scen_row(&rows[1], Path::new("s"), &grid).unwrap_err();
        assert!(matches!(e, GridError::ScenarioMismatch { what: "start", line: 3, .. }));
    }

    #[test]
    fn scen_round_trip() {
        let text = "version 1\n3\tm.map\t9\t9\t1\t2\t3\t4\t12.34567891\n";
        let rows = parse_scen(text, "s").unwrap();
        assert_eq!(write_scen(&rows), text);
    }
}
