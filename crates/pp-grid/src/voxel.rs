//! Moving AI 3D voxel benchmark files: `.3dmap` grids and `.3dscen` scenario lists.
//!
//! Format (Brewer & Sturtevant, "Benchmarks for Pathfinding in 3D Voxel Space", SoCS 2018;
//! as read by HOG2 `VoxelGrid.cpp`):
//!
//! ```text
//! voxel 4 3 2        .3dmap: the dimensions X Y Z, then one `x y z` line per blocked voxel
//! 1 1 0              (0-based; every voxel not listed is free)
//! 2 0 1
//!
//! version 1          .3dscen: version, the map name, then one problem per line:
//! Simple.3dmap       sx sy sz gx gy gz optimal_length ratio
//! 0 0 0 3 2 1 3.73205081 1.000
//! ```
//!
//! The scenario lengths use 26-connected moves of length 1, √2, √3 where every voxel of
//! the bounding box of a step must be free ([`crate::Movement3::TWENTY_SIX`]). They are
//! printed with 8 decimals, so rows carry the tolerance 1e-6 ([`VOXEL_TOLERANCE`]).
//!
//! Reader rules: `\r` stripped, blank lines ignored, fields split on any whitespace. A
//! voxel line outside the header's dimensions is an error (HOG2 would silently treat it as
//! blocked-outside). The header size is checked against [`GridLimits`] before allocation.
//!
//! ```
//! use pp_grid::voxel::{parse_3dmap, parse_3dscen};
//! use pp_grid::{Cell3, GridLimits};
//! let g = parse_3dmap("voxel 4 3 2\n1 1 0\n2 0 1\n", "t.3dmap", GridLimits::DEFAULT).unwrap();
//! assert_eq!((g.dims(), g.n_blocked()), ([4, 3, 2], 2));
//! assert!(g.is_blocked(Cell3::new(2, 0, 1)));
//! let s = parse_3dscen("version 1\nt.3dmap\n0 0 0 3 2 1 3.73205081 1.000\n", "t.3dscen").unwrap();
//! assert_eq!((s.map.as_str(), s.rows[0].goal), ("t.3dmap", Cell3::new(3, 2, 1)));
//! ```

use crate::files::{numbered_lines, quote, read_head, read_text, write_bytes};
use crate::{Cell3, Grid3, GridError, GridLimits};
use std::fmt::Write as _;
use std::path::Path;

/// The absolute tolerance for comparing a computed length with a `.3dscen` optimal length
/// (printed with 8 decimals; exact roots differ from HOG2's constants by < 1e-7).
pub const VOXEL_TOLERANCE: f64 = 1e-6;

fn parse_u32s<const N: usize>(
    fields: &[&str],
    file: &Path,
    line: usize,
    names: [&str; N],
) -> Result<[u32; N], GridError> {
    let mut out = [0u32; N];
    for (k, name) in names.iter().enumerate() {
        out[k] = fields[k].parse().map_err(|_| {
            GridError::parse(
                file,
                line,
                format!("field {}: expected a non-negative integer {name}, found {}", k + 1, quote(fields[k])),
            )
        })?;
    }
    Ok(out)
}

/// The header line `voxel X Y Z`: the dimensions and the line number.
fn parse_3dmap_header<'t>(
    lines: &mut impl Iterator<Item = (usize, &'t str)>,
    file: &Path,
) -> Result<([u32; 3], usize), GridError> {
    let Some((n, header)) = lines.next() else {
        return Err(GridError::parse(file, 1, "unexpected end of file, expected `voxel X Y Z`"));
    };
    let fields: Vec<&str> = header.split_whitespace().take(5).collect();
    if fields.len() != 4 || fields[0] != "voxel" {
        return Err(GridError::parse(file, n, format!("expected `voxel X Y Z`, found {}", quote(header))));
    }
    let dims = parse_u32s(&fields[1..], file, n, ["X", "Y", "Z"])
        .ok()
        .filter(|d| d.iter().all(|&v| v > 0))
        .ok_or_else(|| {
            GridError::parse(file, n, format!("expected `voxel X Y Z` with positive integers, found {}", quote(header)))
        })?;
    Ok((dims, n))
}

/// Parses a `.3dmap` text; `file` names the source in errors.
///
/// # Errors
/// [`GridError::Parse`] (file, line, what was expected) for a bad header, a voxel line
/// without three integers, or a voxel outside the dimensions; [`GridError::LimitExceeded`]
/// (naming the file and line) when the header's size exceeds `limits` (checked before
/// allocation).
///
/// ```
/// use pp_grid::voxel::parse_3dmap;
/// use pp_grid::GridLimits;
/// let e = parse_3dmap("voxel 2 2 2\n0 0 0\n0 2 0\n", "v.3dmap", GridLimits::DEFAULT).unwrap_err();
/// assert_eq!(e.to_string(), "v.3dmap:3: voxel (0, 2, 0) is outside the 2×2×2 map");
/// ```
pub fn parse_3dmap(text: &str, file: impl AsRef<Path>, limits: GridLimits) -> Result<Grid3, GridError> {
    let file = file.as_ref();
    let mut lines = numbered_lines(text).filter(|(_, l)| !l.trim().is_empty());
    let (dims, n) = parse_3dmap_header(&mut lines, file)?;
    let [dx, dy, dz] = dims;
    limits.check_in_file(&dims.map(u64::from), file, n)?;
    let mut grid = Grid3::with_limits(dx, dy, dz, limits)?;
    for (n, line) in lines {
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() != 3 {
            return Err(GridError::parse(
                file,
                n,
                format!("expected a blocked voxel `x y z`, found {} fields in {}", fields.len(), quote(line)),
            ));
        }
        let [x, y, z] = parse_u32s(&fields, file, n, ["x", "y", "z"])?;
        if dx <= x || dy <= y || dz <= z {
            return Err(GridError::parse(file, n, format!("voxel ({x}, {y}, {z}) is outside the {dx}×{dy}×{dz} map")));
        }
        grid.set_blocked(Cell3::new(x, y, z), true);
    }
    Ok(grid)
}

/// Reads a `.3dmap` file under [`GridLimits::DEFAULT`].
///
/// # Errors
/// [`GridError::Io`] when unreadable, otherwise as [`parse_3dmap`].
///
/// ```
/// use pp_grid::voxel::read_3dmap;
/// assert!(matches!(read_3dmap(std::path::Path::new("/nonexistent.3dmap")), Err(pp_grid::GridError::Io { .. })));
/// ```
pub fn read_3dmap(path: &Path) -> Result<Grid3, GridError> {
    read_3dmap_with_limits(path, GridLimits::DEFAULT)
}

/// Reads a `.3dmap` file, refusing a header size past `limits` before allocating.
///
/// # Errors
/// As [`read_3dmap`], plus [`GridError::LimitExceeded`] (voxels or file length).
///
/// ```
/// use pp_grid::voxel::{read_3dmap_with_limits, write_3dmap_file};
/// use pp_grid::{Grid3, GridError, GridLimits};
/// let path = std::env::temp_dir().join("pp_grid_doc_limits.3dmap");
/// write_3dmap_file(&Grid3::new(10, 10, 10).unwrap(), &path).unwrap();
/// let e = read_3dmap_with_limits(&path, GridLimits { max_cells: 999, ..GridLimits::DEFAULT }).unwrap_err();
/// assert!(matches!(e, GridError::LimitExceeded { line: 1, limit: 999, field: "max_cells", .. }));
/// ```
pub fn read_3dmap_with_limits(path: &Path, limits: GridLimits) -> Result<Grid3, GridError> {
    parse_3dmap(&read_text(path, limits)?, path, limits)
}

/// The dimensions `[X, Y, Z]` of a `.3dmap` file from its header alone (the first 4 KiB
/// are read): a voxel map lists only its blocked voxels, so an 18-byte file may declare
/// 131 M voxels, and a caller can refuse a map too large for its search before loading it.
///
/// # Errors
/// [`GridError::Io`] when unreadable; [`GridError::Parse`] for a malformed header.
///
/// ```
/// use pp_grid::voxel::read_3dmap_size;
/// let path = std::env::temp_dir().join("pp_grid_doc_size.3dmap");
/// std::fs::write(&path, "voxel 512 512 500\n").unwrap();
/// assert_eq!(read_3dmap_size(&path).unwrap(), [512, 512, 500]);
/// ```
pub fn read_3dmap_size(path: &Path) -> Result<[u32; 3], GridError> {
    let head = read_head(path, 4096)?;
    let text = String::from_utf8_lossy(&head);
    let mut lines = numbered_lines(&text).filter(|(_, l)| !l.trim().is_empty());
    Ok(parse_3dmap_header(&mut lines, path)?.0)
}

/// Writes a voxel grid in `.3dmap` format: the header, then the blocked voxels in index
/// order (x fastest, then y, then z). Costs are not representable and are dropped.
///
/// ```
/// use pp_grid::voxel::{parse_3dmap, write_3dmap};
/// use pp_grid::{Cell3, Grid3, GridLimits};
/// let mut g = Grid3::new(3, 2, 2).unwrap();
/// g.set_blocked(Cell3::new(2, 1, 0), true);
/// let text = write_3dmap(&g);
/// assert_eq!(text, "voxel 3 2 2\n2 1 0\n");
/// assert_eq!(parse_3dmap(&text, "r.3dmap", GridLimits::DEFAULT).unwrap(), g);
/// ```
#[must_use]
pub fn write_3dmap(grid: &Grid3) -> String {
    let [x, y, z] = grid.dims();
    let mut s = format!("voxel {x} {y} {z}\n");
    for i in 0..grid.n_cells() {
        if grid.is_blocked_index(i) {
            let c = grid.cell(i);
            // Writing to a String cannot fail.
            let _ = writeln!(s, "{} {} {}", c.x, c.y, c.z);
        }
    }
    s
}

/// Writes a voxel grid to a `.3dmap` file (see [`write_3dmap`]).
///
/// # Errors
/// [`GridError::Io`] naming the file.
pub fn write_3dmap_file(grid: &Grid3, path: &Path) -> Result<(), GridError> {
    write_bytes(path, write_3dmap(grid).as_bytes())
}

/// One problem of a `.3dscen` file.
///
/// ```
/// use pp_grid::voxel::{Scen3Row, VOXEL_TOLERANCE};
/// use pp_grid::Cell3;
/// let r = Scen3Row { start: Cell3::new(0, 0, 0), goal: Cell3::new(1, 1, 1), optimal: 1.73205081,
///     ratio: 1.0, line: 3, tolerance: VOXEL_TOLERANCE };
/// assert!(r.matches_optimal(pp_grid::SQRT_3));
/// assert!(!r.matches_optimal(1.7321));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Scen3Row {
    /// Start voxel.
    pub start: Cell3,
    /// Goal voxel.
    pub goal: Cell3,
    /// Optimal path length (26-connected, no cutting, lengths 1, √2, √3).
    pub optimal: f64,
    /// `optimal` divided by the 3D octile distance of start and goal (≥ 1).
    pub ratio: f64,
    /// 1-based line of this row in its file.
    pub line: usize,
    /// Absolute comparison tolerance: [`VOXEL_TOLERANCE`].
    pub tolerance: f64,
}

impl Scen3Row {
    /// Whether a computed length agrees with the optimal one: `|cost − optimal| ≤ tolerance`.
    #[must_use]
    pub fn matches_optimal(&self, cost: f64) -> bool {
        (cost - self.optimal).abs() <= self.tolerance
    }
}

/// A parsed `.3dscen` file: the map name of its second line and the problems.
#[derive(Debug, Clone, PartialEq)]
pub struct VoxelScen {
    /// The map name as written (for example `Simple.3dmap`).
    pub map: String,
    /// The problems, in file order.
    pub rows: Vec<Scen3Row>,
}

/// Parses a `.3dscen` text; `file` names the source in errors.
///
/// # Errors
/// [`GridError::Parse`] naming the file, line and expected field.
///
/// ```
/// use pp_grid::voxel::parse_3dscen;
/// let e = parse_3dscen("version 1\nm.3dmap\n0 0 0 1 1 1.5 2 1\n", "m.3dscen").unwrap_err();
/// assert_eq!(e.to_string(), "m.3dscen:3: field 6: expected a non-negative integer goal z, found \"1.5\"");
/// ```
pub fn parse_3dscen(text: &str, file: impl AsRef<Path>) -> Result<VoxelScen, GridError> {
    parse_3dscen_with_limits(text, file, GridLimits::DEFAULT)
}

/// [`parse_3dscen`], refusing more than `limits.max_rows` problems.
///
/// # Errors
/// As [`parse_3dscen`], plus [`GridError::LimitExceeded`] naming the first row past the
/// limit.
///
/// ```
/// use pp_grid::voxel::parse_3dscen_with_limits;
/// use pp_grid::{GridError, GridLimits};
/// let text = "version 1\nm.3dmap\n0 0 0 1 0 0 1 1\n0 0 0 1 0 0 1 1\n";
/// let one = GridLimits { max_rows: 1, ..GridLimits::DEFAULT };
/// assert!(matches!(parse_3dscen_with_limits(text, "m", one), Err(GridError::LimitExceeded { line: 4, .. })));
/// ```
pub fn parse_3dscen_with_limits(
    text: &str,
    file: impl AsRef<Path>,
    limits: GridLimits,
) -> Result<VoxelScen, GridError> {
    let file = file.as_ref();
    let mut lines = numbered_lines(text).filter(|(_, l)| !l.trim().is_empty());
    let Some((n, first)) = lines.next() else {
        return Err(GridError::parse(file, 1, "unexpected end of file, expected `version 1`"));
    };
    if !matches!(first.split_whitespace().collect::<Vec<_>>().as_slice(), ["version", "1" | "1.0"]) {
        return Err(GridError::parse(file, n, format!("expected `version 1`, found {}", quote(first))));
    }
    let Some((n, map_line)) = lines.next() else {
        return Err(GridError::parse(file, n + 1, "unexpected end of file, expected the map name"));
    };
    let map = map_line.trim();
    if map.split_whitespace().count() != 1 {
        return Err(GridError::parse(file, n, format!("expected the map name (one word), found {}", quote(map_line))));
    }
    let mut rows = Vec::new();
    for (n, line) in lines {
        if limits.max_rows <= rows.len() as u64 {
            return Err(crate::movingai::too_many_rows(file, n, limits));
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() != 8 {
            return Err(GridError::parse(
                file,
                n,
                format!("expected 8 fields (sx sy sz gx gy gz optimal ratio), found {}", fields.len()),
            ));
        }
        let [sx, sy, sz, gx, gy, gz] =
            parse_u32s(&fields, file, n, ["start x", "start y", "start z", "goal x", "goal y", "goal z"])?;
        let real = |k: usize, name: &str| -> Result<f64, GridError> {
            fields[k].parse::<f64>().ok().filter(|v| v.is_finite() && 0.0 <= *v).ok_or_else(|| {
                GridError::parse(
                    file,
                    n,
                    format!("field {}: expected a non-negative {name}, found {}", k + 1, quote(fields[k])),
                )
            })
        };
        rows.push(Scen3Row {
            start: Cell3::new(sx, sy, sz),
            goal: Cell3::new(gx, gy, gz),
            optimal: real(6, "optimal length")?,
            ratio: real(7, "ratio")?,
            line: n,
            tolerance: VOXEL_TOLERANCE,
        });
    }
    Ok(VoxelScen { map: map.to_string(), rows })
}

/// Reads a `.3dscen` file.
///
/// # Errors
/// [`GridError::Io`] when unreadable, otherwise as [`parse_3dscen`].
///
/// ```
/// use pp_grid::voxel::{parse_3dscen, read_3dscen, write_3dscen};
/// let scen = parse_3dscen("version 1\nm.3dmap\n0 0 0 1 0 0 1.00000000 1.000\n", "m").unwrap();
/// let path = std::env::temp_dir().join("pp_grid_doc.3dscen");
/// std::fs::write(&path, write_3dscen(&scen)).unwrap();
/// assert_eq!(read_3dscen(&path).unwrap(), scen);
/// ```
pub fn read_3dscen(path: &Path) -> Result<VoxelScen, GridError> {
    read_3dscen_with_limits(path, GridLimits::DEFAULT)
}

/// Reads a `.3dscen` file under `limits` (file length and number of rows).
///
/// # Errors
/// As [`read_3dscen`], plus [`GridError::LimitExceeded`].
pub fn read_3dscen_with_limits(path: &Path, limits: GridLimits) -> Result<VoxelScen, GridError> {
    parse_3dscen_with_limits(&read_text(path, limits)?, path, limits)
}

/// Writes a `.3dscen` text: `version 1`, the map name, rows with 8-decimal lengths and
/// 3-decimal ratios.
///
/// ```
/// use pp_grid::voxel::{parse_3dscen, write_3dscen};
/// let text = "version 1\nm.3dmap\n1 2 3 4 5 6 7.12345678 1.234\n";
/// assert_eq!(write_3dscen(&parse_3dscen(text, "m").unwrap()), text);
/// ```
#[must_use]
pub fn write_3dscen(scen: &VoxelScen) -> String {
    let mut s = format!("version 1\n{}\n", scen.map);
    for r in &scen.rows {
        let (a, b) = (r.start, r.goal);
        // Writing to a String cannot fail.
        let _ = writeln!(s, "{} {} {} {} {} {} {:.8} {:.3}", a.x, a.y, a.z, b.x, b.y, b.z, r.optimal, r.ratio);
    }
    s
}

/// Writes a `.3dscen` file (see [`write_3dscen`]).
///
/// # Errors
/// [`GridError::Io`] naming the file.
///
/// ```
/// use pp_grid::voxel::{parse_3dscen, read_3dscen, write_3dscen_file};
/// let scen = parse_3dscen("version 1\nm.3dmap\n0 0 0 0 0 2 2.00000000 1.000\n", "m").unwrap();
/// let path = std::env::temp_dir().join("pp_grid_doc_write.3dscen");
/// write_3dscen_file(&scen, &path).unwrap();
/// assert_eq!(read_3dscen(&path).unwrap(), scen);
/// ```
pub fn write_3dscen_file(scen: &VoxelScen, path: &Path) -> Result<(), GridError> {
    write_bytes(path, write_3dscen(scen).as_bytes())
}

/// Checks that a voxel scenario row's start and goal lie inside the grid.
///
/// # Errors
/// [`GridError::ScenarioMismatch`] naming `scen_file`, the row's line and `"start"` or
/// `"goal"`.
///
/// ```
/// use pp_grid::voxel::{check_3dscen_row, parse_3dscen};
/// use pp_grid::Grid3;
/// let g = Grid3::new(2, 2, 2).unwrap();
/// let s = parse_3dscen("version 1\nm\n0 0 0 1 1 1 1.7 1\n0 0 0 1 2 1 1.7 1\n", "m.3dscen").unwrap();
/// assert!(check_3dscen_row(&s.rows[0], std::path::Path::new("m.3dscen"), &g).is_ok());
/// let e = check_3dscen_row(&s.rows[1], std::path::Path::new("m.3dscen"), &g).unwrap_err();
/// assert_eq!(e.to_string(), "m.3dscen:4: goal: (1, 2, 1) is outside the 2×2×2 map");
/// ```
pub fn check_3dscen_row(row: &Scen3Row, scen_file: &Path, grid: &Grid3) -> Result<(), GridError> {
    let [dx, dy, dz] = grid.dims();
    for (what, c) in [("start", row.start), ("goal", row.goal)] {
        if dx <= c.x || dy <= c.y || dz <= c.z {
            return Err(GridError::ScenarioMismatch {
                file: scen_file.to_path_buf(),
                line: row.line,
                what,
                message: format!("{c} is outside the {dx}×{dy}×{dz} map"),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map_err(text: &str) -> String {
        parse_3dmap(text, "v", GridLimits::DEFAULT).unwrap_err().to_string()
    }

    #[test]
    fn header_and_voxel_errors() {
        assert_eq!(map_err(""), "v:1: unexpected end of file, expected `voxel X Y Z`");
        assert_eq!(map_err("voxel 2 2\n"), "v:1: expected `voxel X Y Z`, found \"voxel 2 2\"");
        assert_eq!(
            map_err("voxel 2 0 2\n"),
            "v:1: expected `voxel X Y Z` with positive integers, found \"voxel 2 0 2\""
        );
        assert_eq!(map_err("voxel 2 2 2\n\n1 1\n"), "v:3: expected a blocked voxel `x y z`, found 2 fields in \"1 1\"");
        assert_eq!(map_err("voxel 2 2 2\n1 -1 1\n"), "v:2: field 2: expected a non-negative integer y, found \"-1\"");
        assert_eq!(map_err("voxel 2 2 2\r\n1 1 2\r\n"), "v:2: voxel (1, 1, 2) is outside the 2×2×2 map");
    }

    #[test]
    fn too_large_header_refused_before_allocation() {
        let e = parse_3dmap("voxel 100000 100000 100000\n", "v", GridLimits::DEFAULT).unwrap_err();
        assert_eq!(
            e.to_string(),
            "v:1: a 100000×100000×100000 grid has 1000000000000000 cells, above the limit of 134217728 (GridLimits::max_cells)"
        );
        let e = parse_3dmap("\nvoxel 3 3 3\n", "v", GridLimits { max_cells: 26, ..GridLimits::DEFAULT }).unwrap_err();
        assert!(matches!(e, GridError::LimitExceeded { line: 2, limit: 26, .. }), "{e}");
    }

    #[test]
    fn scen_errors() {
        let e = |t: &str| parse_3dscen(t, "s").unwrap_err().to_string();
        assert_eq!(e("version 2\n"), "s:1: expected `version 1`, found \"version 2\"");
        assert_eq!(e("version 1\n"), "s:2: unexpected end of file, expected the map name");
        assert_eq!(e("version 1\na b\n"), "s:2: expected the map name (one word), found \"a b\"");
        assert_eq!(
            e("version 1\nm\n0 0 0 1 1 1 2\n"),
            "s:3: expected 8 fields (sx sy sz gx gy gz optimal ratio), found 7"
        );
        assert_eq!(
            e("version 1\nm\n0 0 0 1 1 1 inf 1\n"),
            "s:3: field 7: expected a non-negative optimal length, found \"inf\""
        );
    }

    #[test]
    fn map_round_trip_with_duplicates() {
        let g = parse_3dmap("voxel 3 3 3\n2 2 2\n0 1 2\n2 2 2\n", "v", GridLimits::DEFAULT).unwrap();
        assert_eq!(g.n_blocked(), 2);
        assert_eq!(write_3dmap(&g), "voxel 3 3 3\n0 1 2\n2 2 2\n");
    }
}
