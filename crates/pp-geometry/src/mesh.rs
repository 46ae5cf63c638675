//! Reader for navigation meshes in the ShortestPathLab / Polyanya `mesh` format (version 3)
//! and their `.scen` scenario files (the Iron Harvest benchmark).
//!
//! ```text
//! mesh
//! 3
//! V F
//! x y                      (V lines; vertices are 1-indexed in file order)
//! trav n v1..vn e1..en     (F lines; trav 1 = traversable, 0 = not; vertices counter-clockwise;
//!                           ej = neighbour across edge (v(j-1), vj), v0 = vn: k > 0 passable to
//!                           face k, k < 0 not passable (face -k), 0 = mesh boundary)
//! ```
//! Tokens are whitespace separated; the reader checks counts, indices and that faces are
//! counter-clockwise, and reports the file and line of the first problem.

use std::path::Path;

use glam::DVec2;

use crate::error::GeometryError;
use crate::primitives::{orient, polygon_area2};

/// One face of a [`NavMesh`].
#[derive(Debug, Clone, PartialEq)]
pub struct MeshFace {
    /// Whether agents may stand in this face.
    pub traversable: bool,
    /// Vertex indices (0-based), counter-clockwise.
    pub vertices: Vec<usize>,
    /// Per edge `j` (from `vertices[j - 1]` to `vertices[j]`, cyclically): the neighbouring face
    /// (0-based) and whether the edge may be crossed; `None` on the mesh boundary.
    pub neighbours: Vec<Option<(usize, bool)>>,
}

/// A polygonal navigation mesh; the free space is the union of its traversable faces.
///
/// # Examples
/// ```
/// use pp_geometry::NavMesh;
/// // Two triangles forming the unit square, both traversable.
/// let text = "mesh\n3\n4 2\n0 0\n1 0\n1 1\n0 1\n1 3 1 2 3 2 0 0\n1 3 1 3 4 0 1 0\n";
/// let mesh = NavMesh::parse(text, "square.mesh").unwrap();
/// assert_eq!((mesh.vertices.len(), mesh.faces.len()), (4, 2));
/// assert_eq!(mesh.locate([0.2, 0.7]), Some(1));
/// assert_eq!(mesh.locate([2.0, 0.5]), None);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct NavMesh {
    /// Vertex coordinates.
    pub vertices: Vec<[f64; 2]>,
    /// Faces.
    pub faces: Vec<MeshFace>,
}

/// One row of a `.scen` file for a mesh (Moving AI fields, real-valued coordinates).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshScenario {
    /// Bucket number.
    pub bucket: u32,
    /// Map file name as written in the scenario.
    pub map: String,
    /// Map width field (informational).
    pub width: f64,
    /// Map height field (informational).
    pub height: f64,
    /// Start point.
    pub start: [f64; 2],
    /// Goal point.
    pub goal: [f64; 2],
    /// Reference optimal Euclidean path length through the traversable faces.
    pub optimal_cost: f64,
}

struct Tokens<'a> {
    lines: std::iter::Peekable<std::iter::Enumerate<std::str::Lines<'a>>>,
    current: Vec<&'a str>,
    pos: usize,
    line: usize,
    path: &'a Path,
}

impl<'a> Tokens<'a> {
    fn next(&mut self, what: &str) -> Result<&'a str, GeometryError> {
        while self.pos >= self.current.len() {
            match self.lines.next() {
                Some((i, l)) => {
                    self.line = i + 1;
                    self.current = l.split_whitespace().collect();
                    self.pos = 0;
                }
                None => return Err(self.error(format!("unexpected end of file, expected {what}"))),
            }
        }
        self.pos += 1;
        Ok(self.current[self.pos - 1])
    }

    fn number<T: std::str::FromStr>(&mut self, what: &str) -> Result<T, GeometryError> {
        let t = self.next(what)?;
        t.parse().map_err(|_| self.error(format!("expected {what}, found {t:?}")))
    }

    fn error(&self, message: String) -> GeometryError {
        GeometryError::Parse { path: self.path.to_path_buf(), line: self.line, message }
    }
}

fn read(path: &Path) -> Result<String, GeometryError> {
    std::fs::read_to_string(path).map_err(|e| GeometryError::Io { path: path.to_path_buf(), message: e.to_string() })
}

impl NavMesh {
    /// Reads a `.mesh` file.
    ///
    /// # Errors
    /// [`GeometryError::Io`] or [`GeometryError::Parse`] (with file and line).
    pub fn read(path: impl AsRef<Path>) -> Result<NavMesh, GeometryError> {
        let path = path.as_ref();
        NavMesh::parse(&read(path)?, path)
    }

    /// Parses mesh text; `path` is only used in error messages.
    ///
    /// # Errors
    /// [`GeometryError::Parse`] naming the line: bad header, counts, number, index out of
    /// range, a face with fewer than 3 vertices or not counter-clockwise, trailing tokens.
    pub fn parse(text: &str, path: impl AsRef<Path>) -> Result<NavMesh, GeometryError> {
        let path = path.as_ref();
        let mut t = Tokens { lines: text.lines().enumerate().peekable(), current: Vec::new(), pos: 0, line: 0, path };
        let magic = t.next("\"mesh\"")?;
        if magic != "mesh" {
            return Err(t.error(format!("expected \"mesh\", found {magic:?}")));
        }
        let version: u32 = t.number("version")?;
        if version != 3 {
            return Err(t.error(format!("only mesh version 3 is supported, found {version}")));
        }
        let n_vertices: usize = t.number("vertex count")?;
        let n_faces: usize = t.number("face count")?;
        let mut vertices = Vec::with_capacity(n_vertices);
        for _ in 0..n_vertices {
            let x: f64 = t.number("vertex x")?;
            let y: f64 = t.number("vertex y")?;
            if !x.is_finite() || !y.is_finite() {
                return Err(t.error(format!("vertex ({x}, {y}) is not finite")));
            }
            vertices.push([x, y]);
        }
        let mut faces = Vec::with_capacity(n_faces);
        for f in 0..n_faces {
            let trav: u32 = t.number("face traversability (0 or 1)")?;
            if trav > 1 {
                return Err(t.error(format!("face {}: traversability must be 0 or 1, found {trav}", f + 1)));
            }
            let n: usize = t.number("face vertex count")?;
            if n < 3 {
                return Err(t.error(format!("face {} has {n} vertices, need at least 3", f + 1)));
            }
            let mut vs = Vec::with_capacity(n);
            for _ in 0..n {
                let v: usize = t.number("vertex index")?;
                if v == 0 || v > n_vertices {
                    return Err(t.error(format!("face {}: vertex index {v} outside 1..={n_vertices}", f + 1)));
                }
                vs.push(v - 1);
            }
            let mut ns = Vec::with_capacity(n);
            for _ in 0..n {
                let e: i64 = t.number("neighbour index")?;
                let k = e.unsigned_abs() as usize;
                if k > n_faces {
                    return Err(t.error(format!("face {}: neighbour {e} outside ±1..={n_faces}", f + 1)));
                }
                ns.push(if e == 0 { None } else { Some((k - 1, e > 0)) });
            }
            let pts: Vec<DVec2> = vs.iter().map(|&v| DVec2::from_array(vertices[v])).collect();
            if polygon_area2(&pts) <= 0.0 {
                return Err(t.error(format!("face {} is not counter-clockwise (or has zero area)", f + 1)));
            }
            faces.push(MeshFace { traversable: trav == 1, vertices: vs, neighbours: ns });
        }
        if t.pos >= t.current.len()
            && let Some((i, _)) = t.lines.find(|(_, l)| !l.trim().is_empty())
        {
            t.line = i + 1;
            t.current = vec![""];
            t.pos = 0;
        }
        if t.pos < t.current.len() {
            return Err(t.error("trailing data after the last face".into()));
        }
        Ok(NavMesh { vertices, faces })
    }

    /// Index of a traversable face containing `p` (boundary included), by brute force.
    pub fn locate(&self, p: [f64; 2]) -> Option<usize> {
        let p = DVec2::from_array(p);
        self.faces.iter().position(|f| {
            f.traversable && {
                let n = f.vertices.len();
                (0..n).all(|j| {
                    let a = DVec2::from_array(self.vertices[f.vertices[j]]);
                    let b = DVec2::from_array(self.vertices[f.vertices[(j + 1) % n]]);
                    orient(a, b, p) >= 0.0
                })
            }
        })
    }

    /// The boundary of the free space: edges of traversable faces whose other side is not a
    /// traversable face reachable across that edge, as vertex-index pairs oriented so the
    /// free space lies on the left.
    pub fn boundary_edges(&self) -> Vec<[usize; 2]> {
        let mut out = Vec::new();
        for f in self.faces.iter().filter(|f| f.traversable) {
            let n = f.vertices.len();
            for j in 0..n {
                let open = matches!(f.neighbours[j], Some((k, true)) if self.faces[k].traversable);
                if !open {
                    out.push([f.vertices[(j + n - 1) % n], f.vertices[j]]);
                }
            }
        }
        out
    }
}

/// Reads a mesh `.scen` file (`version 1` header, then 9 tab- or space-separated fields a row).
///
/// # Errors
/// [`GeometryError::Io`] or [`GeometryError::Parse`] naming the line and the field.
pub fn read_mesh_scenarios(path: impl AsRef<Path>) -> Result<Vec<MeshScenario>, GeometryError> {
    let path = path.as_ref();
    parse_mesh_scenarios(&read(path)?, path)
}

/// Parses mesh scenario text; `path` is only used in error messages.
///
/// # Errors
/// [`GeometryError::Parse`] naming the line and the field.
///
/// # Examples
/// ```
/// let s = pp_geometry::parse_mesh_scenarios("version 1\n0\tm.mesh\t2\t2\t0.5\t0.5\t1.5\t0.5\t1\n", "x.scen").unwrap();
/// assert_eq!((s[0].start, s[0].goal, s[0].optimal_cost), ([0.5, 0.5], [1.5, 0.5], 1.0));
/// ```
pub fn parse_mesh_scenarios(text: &str, path: impl AsRef<Path>) -> Result<Vec<MeshScenario>, GeometryError> {
    let path = path.as_ref();
    let err = |line: usize, message: String| GeometryError::Parse { path: path.to_path_buf(), line, message };
    let mut out = Vec::new();
    for (i, l) in text.lines().enumerate() {
        let line = i + 1;
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.is_empty() || (i == 0 && f.first() == Some(&"version")) {
            continue;
        }
        if f.len() != 9 {
            return Err(err(line, format!("expected 9 fields, found {}", f.len())));
        }
        let num = |k: usize, what: &str| -> Result<f64, GeometryError> {
            f[k].parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| err(line, format!("field {} ({what}): expected a number, found {:?}", k + 1, f[k])))
        };
        let bucket = f[0].parse().map_err(|_| err(line, format!("field 1 (bucket): found {:?}", f[0])))?;
        out.push(MeshScenario {
            bucket,
            map: f[1].to_string(),
            width: num(2, "width")?,
            height: num(3, "height")?,
            start: [num(4, "start x")?, num(5, "start y")?],
            goal: [num(6, "goal x")?, num(7, "goal y")?],
            optimal_cost: num(8, "cost")?,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_errors_name_the_line() {
        let e = NavMesh::parse("mesh\n3\n3 1\n0 0\n1 0\n0 1\n1 3 1 3 2 0 0 0\n", "cw.mesh").unwrap_err();
        assert!(matches!(e, GeometryError::Parse { line: 7, .. }), "{e}");
        let e = NavMesh::parse("mesh\n3\n3 1\n0 0\n1 0\nx 1\n", "bad.mesh").unwrap_err();
        assert!(matches!(e, GeometryError::Parse { line: 6, .. }), "{e}");
        let e = NavMesh::parse("mesh\n3\n3 1\n0 0\n1 0\n0 1\n1 3 1 2 9 0 0 0\n", "idx.mesh").unwrap_err();
        assert!(matches!(e, GeometryError::Parse { line: 7, ref message, .. } if message.contains("9")), "{e}");
        let e = NavMesh::parse("mesh\n3\n3 1\n0 0\n1 0\n0 1\n1 3 1 2 3 0 0 0\n7\n", "t.mesh").unwrap_err();
        assert!(matches!(e, GeometryError::Parse { line: 8, .. }), "{e}");
        let e = parse_mesh_scenarios("version 1\n0 m 1 1 0 0 1\n", "s.scen").unwrap_err();
        assert!(matches!(e, GeometryError::Parse { line: 2, .. }), "{e}");
    }

    #[test]
    fn boundary_of_two_triangles_is_the_square() {
        let text = "mesh\n3\n4 2\n0 0\n1 0\n1 1\n0 1\n1 3 1 2 3 2 0 0\n1 3 1 3 4 0 1 0\n";
        let mesh = NavMesh::parse(text, "sq").unwrap();
        let mut b = mesh.boundary_edges();
        b.sort();
        assert_eq!(b, vec![[0, 1], [1, 2], [2, 3], [3, 0]]);
    }
}
