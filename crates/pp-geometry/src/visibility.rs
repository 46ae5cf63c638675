//! Visibility graph among polygonal obstacles: the exact any-angle shortest-path graph.
//!
//! In a planar polygonal domain, a shortest path is a polyline whose interior vertices are
//! reflex vertices of the free space (convex corners of obstacles) and whose segments lie in
//! the closed free space (Lozano-Pérez & Wesley 1979, "An algorithm for planning collision-free
//! paths among polyhedral obstacles"; de Berg et al., *Computational Geometry*, ch. 15). The
//! graph here has those vertices as nodes, an edge between every mutually visible pair that
//! could lie on a shortest path (the segment is tangent to the obstacle at both ends), weighted
//! by Euclidean length. Start and goal are added with [`VisibilityGraph::insert_point`] and
//! removed with [`VisibilityGraph::clear_inserted`], so one graph serves many queries.
//!
//! Sources of obstacles:
//! - [`VisibilityGraph::from_world`]: the obstacles of a [`World2`] grown for a disc robot of
//!   radius `r`. Each obstacle is replaced by its Minkowski sum with a regular polygon that
//!   **contains** the disc of radius `r + margin` (circumscribed, `circle_segments` sides, edges
//!   axis-aligned when the count is a multiple of 4), so every path keeps the robot at distance
//!   ≥ `r + margin` from the real obstacles; circles become circumscribed polygons of radius
//!   `R + r + margin`. Concave polygons are triangulated first when grown. For `r + margin = 0`
//!   polygons are used as they are (a path may then touch obstacles, which [`World2`]'s rule
//!   "touching collides" rejects; use a small `margin` to get paths that `segment_valid`
//!   accepts at radius `r`). The world's bounds limit the path.
//! - [`VisibilityGraph::from_navmesh`]: the free space is the union of the traversable faces of
//!   a [`NavMesh`] (the Iron Harvest benchmark format), and its boundary is the obstacle.
//!
//! Segment test (exact up to a distance tolerance of `1e-10 × (1 + max |coordinate|)`):
//! the segment is free when no obstacle edge crosses it transversally, every obstacle vertex
//! it touches lets it pass on the free side (the local wedge test), and an endpoint lying on an
//! edge leaves on the free side. Touching vertices and running along edges are allowed.
//! Edges are found through a uniform grid.
//!
//! # Complexity
//! `O(N² · k)` to build for `N` nodes, `k` the number of obstacle edges near a segment
//! (grid cells it crosses); `insert_point` is `O(N · k)`.
//!
//! # Known limits
//! A positive `margin` should be well above the segment-test tolerance: at least
//! `1e-7 × (1 + max |coordinate|)`. A property test found a path through a concave polygon
//! with `margin = 1e-7` at coordinates ≈ 50 (20× the tolerance, grown triangles overlapping by
//! only that much along a diagonal); `1e-6` passed 1,500 random worlds.
//!
//! With `r + margin = 0`, two obstacles that touch along an edge leave a zero-width gap that a
//! path may follow; a positive margin closes it. Circles are approximated from outside, so
//! costs around circles exceed the true optimum by at most a factor `1 / cos(π / circle_segments)`.

use std::ops::Range;

use glam::DVec2;

use crate::error::{GeometryError, finite};
use crate::mesh::NavMesh;
use crate::primitives::orient;
use crate::world2::{Obstacle2, World2};

/// Largest [`VisibilityConfig::circle_segments`]: each grown obstacle gets up to this many
/// vertices per corner, and the graph is quadratic in its vertices, so a huge count (from a
/// scenario file) would exhaust time and memory. 1024 sides approximate a circle within a
/// factor 1.000005.
pub const MAX_CIRCLE_SEGMENTS: usize = 1024;

/// Parameters of [`VisibilityGraph::from_world`].
#[derive(Debug, Clone, PartialEq)]
pub struct VisibilityConfig {
    /// Number of sides of the polygon that replaces a disc (the robot's, and circle
    /// obstacles). In `3..=`[`MAX_CIRCLE_SEGMENTS`]. Default 32 (cost error at most 0.49%
    /// around circles).
    pub circle_segments: usize,
    /// Extra clearance added to the robot radius when growing obstacles, in world units, ≥ 0.
    /// Default 0. If positive, use at least `1e-7 × (1 + max |coordinate|)` (see Known limits).
    pub margin: f64,
}

impl Default for VisibilityConfig {
    fn default() -> Self {
        VisibilityConfig { circle_segments: 32, margin: 0.0 }
    }
}

/// A visibility graph: nodes are points, edges carry Euclidean lengths. See the
/// [module docs](self).
///
/// # Examples
/// ```
/// use pp_geometry::{VisibilityConfig, VisibilityGraph, World2};
/// // A wall from below the bounds up to y = 8.
/// let world = World2::builder([0.0, 0.0, 10.0, 10.0]).rect([4.0, -1.0], [6.0, 8.0]).build().unwrap();
/// let mut g = VisibilityGraph::from_world(&world, 0.0, &VisibilityConfig::default()).unwrap();
/// assert_eq!(g.n_nodes(), 2); // the wall's top corners (the bottom ones lie outside the bounds)
/// let s = g.insert_point([1.0, 1.0]);
/// let t = g.insert_point([9.0, 1.0]);
/// assert!(!g.neighbors(s).iter().any(|&(j, _)| j == t)); // the wall blocks the straight line
/// // The shortest path goes over the two top corners (4, 8) and (6, 8).
/// let via = |i: usize| g.neighbors(i).iter().map(|&(j, _)| g.node(j)).collect::<Vec<_>>();
/// assert!(via(s).contains(&[4.0, 8.0]) && via(t).contains(&[6.0, 8.0]));
/// ```
#[derive(Debug, Clone)]
pub struct VisibilityGraph {
    points: Vec<[f64; 2]>,
    adj: Vec<Vec<(usize, f64)>>,
    node_vertex: Vec<Option<u32>>,
    n_base: usize,
    touched: Vec<usize>,
    boundary: Boundary,
}

impl VisibilityGraph {
    /// Builds the graph of a world's obstacles grown for a disc robot of radius `radius`.
    ///
    /// # Errors
    /// [`GeometryError::NegativeRadius`], [`GeometryError::NonFinite`] (radius or margin),
    /// [`GeometryError::InvalidParameter`] (`circle_segments` outside
    /// `3..=`[`MAX_CIRCLE_SEGMENTS`], negative margin).
    ///
    /// ```
    /// use pp_geometry::{GeometryError, VisibilityConfig, VisibilityGraph, World2};
    /// let w = World2::builder([0.0, 0.0, 10.0, 10.0]).circle([5.0, 5.0], 1.0).build().unwrap();
    /// let huge = VisibilityConfig { circle_segments: 1 << 40, ..VisibilityConfig::default() };
    /// assert!(matches!(VisibilityGraph::from_world(&w, 0.5, &huge), Err(GeometryError::InvalidParameter { .. })));
    /// ```
    pub fn from_world(
        world: &World2,
        radius: f64,
        config: &VisibilityConfig,
    ) -> Result<VisibilityGraph, GeometryError> {
        finite(|| "robot radius".into(), radius)?;
        if radius < 0.0 {
            return Err(GeometryError::NegativeRadius { what: "robot".into(), value: radius });
        }
        finite(|| "visibility margin".into(), config.margin)?;
        if config.margin < 0.0 {
            return Err(GeometryError::InvalidParameter {
                what: "VisibilityConfig::margin",
                expected: ">= 0",
                value: config.margin,
            });
        }
        if !(3..=MAX_CIRCLE_SEGMENTS).contains(&config.circle_segments) {
            return Err(GeometryError::InvalidParameter {
                what: "VisibilityConfig::circle_segments",
                expected: "in 3..=1024 (MAX_CIRCLE_SEGMENTS)",
                value: config.circle_segments as f64,
            });
        }
        let grow = radius + config.margin;
        let k = config.circle_segments;
        let mut pieces: Vec<Vec<DVec2>> = Vec::new();
        for o in world.obstacles() {
            match o {
                Obstacle2::Rect { min, max } => {
                    let c = [[min[0], min[1]], [max[0], min[1]], [max[0], max[1]], [min[0], max[1]]];
                    pieces.push(grown_hull(&c.map(DVec2::from_array), grow, k));
                }
                Obstacle2::Circle { center, radius: rc } => {
                    let rho = rc + grow;
                    if rho > 0.0 {
                        let c = DVec2::from_array(*center);
                        pieces.push(disc_polygon(rho, k).into_iter().map(|q| c + q).collect());
                    }
                }
                Obstacle2::Polygon(p) => {
                    if grow == 0.0 {
                        pieces.push(p.vertices.clone());
                    } else if p.convex {
                        pieces.push(grown_hull(&p.vertices, grow, k));
                    } else {
                        for t in p.triangulate() {
                            pieces.push(grown_hull(&t.map(|i| p.vertices[i]), grow, k));
                        }
                    }
                }
            }
        }
        pieces.retain(|p| p.len() >= 2);
        let b = world.bounds();
        let boundary = Boundary::from_pieces(&pieces, [DVec2::new(b[0], b[1]), DVec2::new(b[2], b[3])]);
        Ok(VisibilityGraph::from_boundary(boundary))
    }

    /// Builds the graph of a navigation mesh: free space = union of the traversable faces.
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::{NavMesh, VisibilityGraph};
    /// // An L-shaped corridor of three unit squares (six triangles) around the corner (1, 1).
    /// let text = "mesh\n3\n8 6\n0 0\n1 0\n2 0\n2 1\n1 1\n0 1\n0 2\n1 2\n\
    ///     1 3 1 2 5 2 0 4\n1 3 1 5 6 0 1 5\n1 3 2 3 4 4 0 0\n1 3 2 4 5 1 3 0\n\
    ///     1 3 6 5 8 6 2 0\n1 3 6 8 7 0 5 0\n";
    /// let mesh = NavMesh::parse(text, "l.mesh").unwrap();
    /// let mut g = VisibilityGraph::from_navmesh(&mesh);
    /// assert_eq!(g.n_nodes(), 1); // the reflex corner (1, 1)
    /// let s = g.insert_point([1.8, 0.5]);
    /// let t = g.insert_point([0.5, 1.8]);
    /// let corner = g.neighbors(s).iter().find(|e| g.node(e.0) == [1.0, 1.0]).unwrap();
    /// assert!(!g.neighbors(s).iter().any(|e| e.0 == t)); // the corner blocks the straight line
    /// assert!((corner.1 - (0.8f64 * 0.8 + 0.5 * 0.5).sqrt()).abs() < 1e-12);
    /// ```
    pub fn from_navmesh(mesh: &NavMesh) -> VisibilityGraph {
        VisibilityGraph::from_boundary(Boundary::from_navmesh(mesh))
    }

    fn from_boundary(boundary: Boundary) -> VisibilityGraph {
        let nodes = boundary.node_candidates();
        let n = nodes.len();
        let mut adj = vec![Vec::new(); n];
        for i in 0..n {
            let (vi, pi) = (nodes[i], boundary.verts[nodes[i] as usize]);
            for j in i + 1..n {
                let (vj, pj) = (nodes[j], boundary.verts[nodes[j] as usize]);
                if boundary.tangent(vi, pj) && boundary.tangent(vj, pi) && boundary.visible(pi, pj, Some(vi), Some(vj))
                {
                    let w = pi.distance(pj);
                    adj[i].push((j, w));
                    adj[j].push((i, w));
                }
            }
        }
        VisibilityGraph {
            points: nodes.iter().map(|&v| boundary.verts[v as usize].to_array()).collect(),
            adj,
            node_vertex: nodes.into_iter().map(Some).collect(),
            n_base: n,
            touched: Vec::new(),
            boundary,
        }
    }

    /// Number of nodes (obstacle vertices plus inserted points).
    pub fn n_nodes(&self) -> usize {
        self.points.len()
    }

    /// Number of undirected edges.
    pub fn n_edges(&self) -> usize {
        self.adj.iter().map(Vec::len).sum::<usize>() / 2
    }

    /// Number of obstacle-vertex nodes (the nodes before any inserted point).
    pub fn n_base_nodes(&self) -> usize {
        self.n_base
    }

    /// The position of node `i`.
    ///
    /// # Panics
    /// If `i >= n_nodes()`.
    pub fn node(&self, i: usize) -> [f64; 2] {
        self.points[i]
    }

    /// All node positions, indexed by node.
    pub fn nodes(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// Neighbours of node `i` with edge lengths.
    ///
    /// # Panics
    /// If `i >= n_nodes()`.
    pub fn neighbors(&self, i: usize) -> &[(usize, f64)] {
        &self.adj[i]
    }

    /// Whether `p` lies in the closed free space (outside every grown obstacle's interior and,
    /// for a world, inside its bounds; for a mesh, in a traversable face).
    pub fn is_free(&self, p: [f64; 2]) -> bool {
        self.boundary.free(DVec2::from_array(p))
    }

    /// Whether the segment `a`–`b` lies in the closed free space (both ends free and the
    /// segment crossing no obstacle interior).
    pub fn visible(&self, a: [f64; 2], b: [f64; 2]) -> bool {
        let (a, b) = (DVec2::from_array(a), DVec2::from_array(b));
        self.boundary.free(a) && self.boundary.free(b) && self.boundary.visible(a, b, None, None)
    }

    /// Adds `p` as a node connected to every node it sees (obstacle vertices with the tangency
    /// rule, and earlier inserted points) and returns its index. A point outside the free space
    /// gets no edges (a search from it finds no path).
    pub fn insert_point(&mut self, p: [f64; 2]) -> usize {
        let idx = self.points.len();
        self.points.push(p);
        self.adj.push(Vec::new());
        self.node_vertex.push(None);
        let pv = DVec2::from_array(p);
        if !self.boundary.free(pv) {
            return idx;
        }
        for j in 0..idx {
            let pj = DVec2::from_array(self.points[j]);
            let vj = self.node_vertex[j];
            if j >= self.n_base && !self.boundary.free(pj) {
                continue;
            }
            if vj.is_none_or(|v| self.boundary.tangent(v, pv)) && self.boundary.visible(pv, pj, None, vj) {
                let w = pv.distance(pj);
                self.adj[idx].push((j, w));
                self.adj[j].push((idx, w));
                if j < self.n_base {
                    self.touched.push(j);
                }
            }
        }
        idx
    }

    /// Removes every inserted point and its edges, restoring the obstacle-vertex graph.
    pub fn clear_inserted(&mut self) {
        let n = self.n_base;
        for &j in &self.touched {
            self.adj[j].retain(|&(k, _)| k < n);
        }
        self.touched.clear();
        self.points.truncate(n);
        self.adj.truncate(n);
        self.node_vertex.truncate(n);
    }
}

/// Regular polygon with `k` sides circumscribing the disc of radius `rho` at the origin,
/// counter-clockwise, vertices at angles `2π (j + ½) / k` (edge normals at `2π j / k`).
fn disc_polygon(rho: f64, k: usize) -> Vec<DVec2> {
    let big = rho / (std::f64::consts::PI / k as f64).cos();
    (0..k)
        .map(|j| {
            let a = std::f64::consts::TAU * (j as f64 + 0.5) / k as f64;
            DVec2::new(big * a.cos(), big * a.sin())
        })
        .collect()
}

/// Convex hull of `pts ⊕ disc_polygon(grow)` (just the hull of `pts` when `grow = 0`).
fn grown_hull(pts: &[DVec2], grow: f64, k: usize) -> Vec<DVec2> {
    let mut all = Vec::new();
    if grow > 0.0 {
        let q = disc_polygon(grow, k);
        for p in pts {
            all.extend(q.iter().map(|d| *p + *d));
        }
    } else {
        all.extend_from_slice(pts);
    }
    convex_hull(all)
}

/// Andrew's monotone chain: counter-clockwise hull without collinear points.
fn convex_hull(mut pts: Vec<DVec2>) -> Vec<DVec2> {
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let scale = pts.iter().fold(1.0f64, |m, p| m.max(p.abs().max_element()));
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> =
            if pass == 0 { Box::new(pts.iter()) } else { Box::new(pts.iter().rev()) };
        for &p in iter {
            while hull.len() >= start + 2 && {
                let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
                // Drop b when a, b, p turn right or are collinear up to rounding.
                orient(a, b, p) <= 1e-12 * scale * a.distance(p)
            } {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Obstacle boundary: oriented edges (free space on the left), per-vertex wedge rules and a
/// uniform grid over the edges.
#[derive(Debug, Clone)]
struct Boundary {
    verts: Vec<DVec2>,
    /// Per vertex: wedge range and whether the wedges are free (mesh corners, bounds corners)
    /// or blocked (obstacle interiors).
    rules: Vec<(u32, u32, bool)>,
    /// Wedges as edge vectors `(u, v)` to the neighbours, turning counter-clockwise from `u` to `v`.
    wedges: Vec<(DVec2, DVec2)>,
    /// Boundary neighbours (previous, next) of a vertex with exactly two boundary edges.
    prev_next: Vec<Option<(u32, u32)>>,
    /// Vertices that may be interior vertices of a shortest path.
    candidates: Vec<u32>,
    edges: Vec<[u32; 2]>,
    /// Edge ranges; `true` when the piece encloses free space (mesh, bounds).
    pieces: Vec<(Range<usize>, bool, DVec2, DVec2)>,
    grid: EdgeGrid,
    tol: f64,
    /// Location group of each free-rule vertex (`u32::MAX` for blocked-rule vertices).
    coloc: Vec<u32>,
    coloc_start: Vec<u32>,
    coloc_items: Vec<u32>,
    /// A world's bounds `[min, max]`, tested exactly (no tolerance): a point a tolerance
    /// outside them is not free, so no node and no path leaves the bounds.
    exact_bounds: Option<[DVec2; 2]>,
}

impl Boundary {
    fn empty() -> Boundary {
        Boundary {
            verts: Vec::new(),
            rules: Vec::new(),
            wedges: Vec::new(),
            prev_next: Vec::new(),
            candidates: Vec::new(),
            edges: Vec::new(),
            pieces: Vec::new(),
            grid: EdgeGrid::default(),
            tol: 0.0,
            coloc: Vec::new(),
            coloc_start: Vec::new(),
            coloc_items: Vec::new(),
            exact_bounds: None,
        }
    }

    /// Obstacle pieces (counter-clockwise polygons, or 2-point walls) inside rectangular bounds.
    fn from_pieces(pieces: &[Vec<DVec2>], bounds: [DVec2; 2]) -> Boundary {
        let mut b = Boundary::empty();
        let add_loop = |b: &mut Boundary, poly: &[DVec2], encloses_free: bool| -> u32 {
            let base = b.verts.len() as u32;
            let n = poly.len() as u32;
            let e0 = b.edges.len();
            for (i, &w) in poly.iter().enumerate() {
                let i = i as u32;
                let (prev, next) = ((i + n - 1) % n, (i + 1) % n);
                b.verts.push(w);
                let u = poly[next as usize] - w;
                let v = poly[prev as usize] - w;
                let s = b.wedges.len() as u32;
                b.wedges.push((u, v));
                b.rules.push((s, s + 1, encloses_free));
                b.prev_next.push(Some((base + prev, base + next)));
                if encloses_free {
                    b.edges.push([base + i, base + next]);
                } else {
                    b.edges.push([base + next, base + i]);
                }
            }
            let min = poly.iter().fold(DVec2::splat(f64::INFINITY), |m, p| m.min(*p));
            let max = poly.iter().fold(DVec2::splat(f64::NEG_INFINITY), |m, p| m.max(*p));
            b.pieces.push((e0..b.edges.len(), encloses_free, min, max));
            base
        };
        let [lo, hi] = bounds;
        b.exact_bounds = Some(bounds);
        add_loop(&mut b, &[lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)], true);
        let mut convex_vertices = Vec::new();
        for poly in pieces {
            let base = add_loop(&mut b, poly, false);
            let n = poly.len();
            for i in 0..n {
                let convex = n == 2 || orient(poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n]) > 0.0;
                if convex {
                    convex_vertices.push((base + i as u32, b.pieces.len() - 1));
                }
            }
        }
        b.finish();
        // A candidate must lie in the free space: inside the bounds, not strictly inside
        // another piece.
        b.candidates = convex_vertices
            .into_iter()
            .filter(|&(v, own)| {
                let p = b.verts[v as usize];
                b.in_exact_bounds(p)
                    && b.pieces.iter().enumerate().all(|(k, piece)| k == own || !b.strictly_blocked_by(piece, p))
            })
            .map(|(v, _)| v)
            .collect();
        b
    }

    /// The free space of a mesh. Around each mesh vertex, the traversable face corners are
    /// grouped by the passable edges between them; each group becomes its own boundary vertex,
    /// so a path can never squeeze between two groups through the single shared point (as in
    /// Polyanya, faces connect across edges only).
    fn from_navmesh(mesh: &NavMesh) -> Boundary {
        let mut b = Boundary::empty();
        let pos: Vec<DVec2> = mesh.vertices.iter().map(|v| DVec2::from_array(*v)).collect();
        // Corners of traversable faces, and union-find over them.
        let mut corner_of = std::collections::HashMap::new();
        let mut corners = Vec::new(); // (face, j)
        for (fi, f) in mesh.faces.iter().enumerate().filter(|(_, f)| f.traversable) {
            for (j, &w) in f.vertices.iter().enumerate() {
                corner_of.insert((fi, w), corners.len());
                corners.push((fi, j));
            }
        }
        let mut parent: Vec<usize> = (0..corners.len()).collect();
        fn root(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                parent[x] = parent[parent[x]];
                x = parent[x];
            }
            x
        }
        for (c, &(fi, j)) in corners.iter().enumerate() {
            let f = &mesh.faces[fi];
            let n = f.vertices.len();
            let w = f.vertices[j];
            // Edges j (v[j-1], v[j]) and j+1 (v[j], v[j+1]) are the ones incident to w.
            for e in [j, (j + 1) % n] {
                if let Some((k, true)) = f.neighbours[e]
                    && let Some(&c2) = corner_of.get(&(k, w))
                {
                    let (ra, rb) = (root(&mut parent, c), root(&mut parent, c2));
                    parent[ra] = rb;
                }
            }
        }
        // One boundary vertex per group.
        let mut group_vertex = vec![u32::MAX; corners.len()];
        let mut virt = vec![u32::MAX; corners.len()];
        for (c, slot) in virt.iter_mut().enumerate() {
            let r = root(&mut parent, c);
            if group_vertex[r] == u32::MAX {
                group_vertex[r] = b.verts.len() as u32;
                let (fi, j) = corners[r];
                b.verts.push(pos[mesh.faces[fi].vertices[j]]);
            }
            *slot = group_vertex[r];
        }
        let nv = b.verts.len();
        let mut wedges: Vec<Vec<(DVec2, DVec2)>> = vec![Vec::new(); nv];
        let mut outs = vec![Vec::new(); nv];
        let mut ins = vec![Vec::new(); nv];
        for (c, &(fi, j)) in corners.iter().enumerate() {
            let f = &mesh.faces[fi];
            let n = f.vertices.len();
            let p = pos[f.vertices[j]];
            let u = pos[f.vertices[(j + 1) % n]] - p;
            let v = pos[f.vertices[(j + n - 1) % n]] - p;
            wedges[virt[c] as usize].push((u, v));
            let open = matches!(f.neighbours[j], Some((k, true)) if mesh.faces[k].traversable);
            if !open {
                let prev = corner_of[&(fi, f.vertices[(j + n - 1) % n])];
                let (p0, p1) = (virt[prev], virt[c]);
                b.edges.push([p0, p1]);
                outs[p0 as usize].push(p1);
                ins[p1 as usize].push(p0);
            }
        }
        for w in 0..nv {
            let s = b.wedges.len() as u32;
            b.wedges.extend(wedges[w].iter().copied());
            b.rules.push((s, b.wedges.len() as u32, true));
            let simple = outs[w].len() == 1 && ins[w].len() == 1;
            b.prev_next.push(if simple { Some((ins[w][0], outs[w][0])) } else { None });
            if simple {
                let (x, y) = (b.verts[ins[w][0] as usize], b.verts[outs[w][0] as usize]);
                if orient(x, b.verts[w], y) < 0.0 {
                    b.candidates.push(w as u32);
                }
            } else if !outs[w].is_empty() {
                b.candidates.push(w as u32);
            }
        }
        let min = b.verts.iter().fold(DVec2::splat(f64::INFINITY), |m, p| m.min(*p));
        let max = b.verts.iter().fold(DVec2::splat(f64::NEG_INFINITY), |m, p| m.max(*p));
        b.pieces.push((0..b.edges.len(), true, min, max));
        b.finish();
        b
    }

    fn finish(&mut self) {
        // Free-rule vertices sharing a position, so a touch there may pass through any one group.
        let mut free: Vec<u32> = (0..self.verts.len() as u32).filter(|&v| self.rules[v as usize].2).collect();
        free.sort_by(|&a, &b| {
            let (p, q) = (self.verts[a as usize], self.verts[b as usize]);
            p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y))
        });
        self.coloc = vec![u32::MAX; self.verts.len()];
        self.coloc_start = vec![0];
        self.coloc_items.clear();
        let mut i = 0;
        while i < free.len() {
            let mut j = i;
            while j < free.len() && self.verts[free[j] as usize] == self.verts[free[i] as usize] {
                self.coloc[free[j] as usize] = (self.coloc_start.len() - 1) as u32;
                self.coloc_items.push(free[j]);
                j += 1;
            }
            self.coloc_start.push(self.coloc_items.len() as u32);
            i = j;
        }
        let scale = self.verts.iter().fold(0.0f64, |m, p| m.max(p.abs().max_element()));
        self.tol = 1e-10 * (1.0 + scale);
        self.grid = EdgeGrid::new(&self.verts, &self.edges, self.tol);
    }

    fn node_candidates(&self) -> Vec<u32> {
        self.candidates.clone()
    }

    /// Whether a shortest path may leave vertex `v` towards `p`: its two boundary neighbours
    /// lie on the same closed side of the line through `v` and `p`.
    fn tangent(&self, v: u32, p: DVec2) -> bool {
        let Some((x, y)) = self.prev_next[v as usize] else { return true };
        let w = self.verts[v as usize];
        let d = p - w;
        let len = d.length();
        if len == 0.0 {
            return true;
        }
        let sx = side_of(d, self.verts[x as usize] - w, len, self.tol);
        let sy = side_of(d, self.verts[y as usize] - w, len, self.tol);
        sx * sy >= 0
    }

    /// Whether `p` is strictly inside the blocked part of `piece` (on its boundary is free).
    fn strictly_blocked_by(&self, piece: &(Range<usize>, bool, DVec2, DVec2), p: DVec2) -> bool {
        let (range, encloses_free, min, max) = piece;
        let outside_box =
            p.x < min.x - self.tol || p.y < min.y - self.tol || p.x > max.x + self.tol || p.y > max.y + self.tol;
        if outside_box {
            return *encloses_free;
        }
        let mut inside = false;
        for e in &self.edges[range.clone()] {
            let (a, b) = (self.verts[e[0] as usize], self.verts[e[1] as usize]);
            let ab = b - a;
            let l2 = ab.length_squared();
            let t = if l2 > 0.0 { ((p - a).dot(ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
            if (a + t * ab).distance(p) <= self.tol {
                return false;
            }
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside != *encloses_free
    }

    fn free(&self, p: DVec2) -> bool {
        p.is_finite() && self.in_exact_bounds(p) && !self.pieces.iter().any(|piece| self.strictly_blocked_by(piece, p))
    }

    /// Whether `p` lies in the closed bounds of a world (always true for a mesh). The bounds
    /// are convex, so a segment between two such points stays inside them.
    fn in_exact_bounds(&self, p: DVec2) -> bool {
        self.exact_bounds.is_none_or(|[lo, hi]| lo.x <= p.x && p.x <= hi.x && lo.y <= p.y && p.y <= hi.y)
    }

    /// Whether direction `d` leaving vertex `w` enters the free side.
    fn direction_free(&self, w: u32, d: DVec2) -> bool {
        let (s, e, free) = self.rules[w as usize];
        let d = d.normalize_or_zero();
        let ws = &self.wedges[s as usize..e as usize];
        if free {
            ws.iter().any(|&(u, v)| wedge_contains(u, v, d, true, self.tol))
        } else {
            !ws.iter().any(|&(u, v)| wedge_contains(u, v, d, false, self.tol))
        }
    }

    /// The segment test of the module docs. `ia` / `ib`: boundary vertex ids of the ends, if
    /// any. Assumes the ends are in the closed free space.
    fn visible(&self, a: DVec2, b: DVec2, ia: Option<u32>, ib: Option<u32>) -> bool {
        let d = b - a;
        let len = d.length();
        if len <= self.tol {
            return true;
        }
        if let Some(v) = ia
            && !self.direction_free(v, d)
        {
            return false;
        }
        if let Some(v) = ib
            && !self.direction_free(v, -d)
        {
            return false;
        }
        let tol = self.tol;
        let tol_t = tol / len;
        let mut touches: Vec<u32> = Vec::new();
        let blocked = self.grid.any_near(a, b, tol, |e| {
            let [ip, iq] = self.edges[e as usize];
            let (p, q) = (self.verts[ip as usize], self.verts[iq as usize]);
            let pq = q - p;
            let lpq = pq.length();
            let s1 = side_of(pq, a - p, lpq, tol);
            let s2 = side_of(pq, b - p, lpq, tol);
            let s3 = if Some(ip) == ia || Some(ip) == ib { 0 } else { side_of(d, p - a, len, tol) };
            let s4 = if Some(iq) == ia || Some(iq) == ib { 0 } else { side_of(d, q - a, len, tol) };
            if s1 * s2 < 0 && s3 * s4 < 0 {
                return true;
            }
            // An end of the segment on the interior of this edge must leave on the free side.
            let inner = |x: DVec2| {
                let t = (x - p).dot(pq) / (lpq * lpq);
                t > tol / lpq && t < 1.0 - tol / lpq
            };
            if s1 == 0 && inner(a) && s2 < 0 {
                return true;
            }
            if s2 == 0 && inner(b) && s1 < 0 {
                return true;
            }
            for (s, iv) in [(s3, ip), (s4, iq)] {
                if s != 0 || Some(iv) == ia || Some(iv) == ib || touches.contains(&iv) {
                    continue;
                }
                let t = (self.verts[iv as usize] - a).dot(d) / (len * len);
                if t < -tol_t || t > 1.0 + tol_t {
                    continue;
                }
                // At an end that is a node, the node's own wedge test above decides.
                let at_a = t <= tol_t;
                let at_b = t >= 1.0 - tol_t;
                if (at_a && ia.is_some()) || (at_b && ib.is_some()) {
                    continue;
                }
                let need_back = !at_a;
                let need_fwd = !at_b;
                let loc = self.coloc[iv as usize];
                if loc == u32::MAX {
                    touches.push(iv);
                    if (need_back && !self.direction_free(iv, -d)) || (need_fwd && !self.direction_free(iv, d)) {
                        return true;
                    }
                } else {
                    let members = &self.coloc_items
                        [self.coloc_start[loc as usize] as usize..self.coloc_start[loc as usize + 1] as usize];
                    touches.extend_from_slice(members);
                    let passes = members.iter().any(|&m| {
                        (!need_back || self.direction_free(m, -d)) && (!need_fwd || self.direction_free(m, d))
                    });
                    if !passes {
                        return true;
                    }
                }
            }
            false
        });
        !blocked
    }
}

/// Sign of `cross(d, x)` with a distance tolerance: 1 left of the line along `d`, -1 right, 0 on it.
#[inline]
fn side_of(d: DVec2, x: DVec2, len_d: f64, tol: f64) -> i32 {
    let c = d.perp_dot(x);
    if c > tol * len_d {
        1
    } else if c < -tol * len_d {
        -1
    } else {
        0
    }
}

/// Whether unit direction `d` lies in the wedge turning counter-clockwise from `u` to `v`
/// (closed or open). `u` and `v` are the edge vectors to the neighbouring vertices, so
/// `cross(u, d)` is the distance of that neighbour from the line along `d`, and the tolerance
/// `tol` is the same distance tolerance as for touching vertices.
fn wedge_contains(u: DVec2, v: DVec2, d: DVec2, closed: bool, tol: f64) -> bool {
    let c = u.perp_dot(v);
    let ge = |x: f64| if closed { x >= -tol } else { x > tol };
    if c.abs() <= tol * u.length().max(v.length()) {
        if u.dot(v) > 0.0 {
            // Zero angle: only the ray itself, and only when closed.
            return closed && u.perp_dot(d).abs() <= tol && u.dot(d) > 0.0;
        }
        // Straight angle: the half-plane left of u.
        return ge(u.perp_dot(d));
    }
    if c > 0.0 {
        ge(u.perp_dot(d)) && ge(d.perp_dot(v))
    } else {
        // Reflex: not in the (convex) complement wedge from v to u.
        let gc = |x: f64| if closed { x > tol } else { x >= -tol };
        !(gc(v.perp_dot(d)) && gc(d.perp_dot(u)))
    }
}

/// Uniform grid of edge indices (compressed rows).
#[derive(Debug, Clone, Default)]
struct EdgeGrid {
    min: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl EdgeGrid {
    fn new(verts: &[DVec2], edges: &[[u32; 2]], tol: f64) -> EdgeGrid {
        if edges.is_empty() {
            return EdgeGrid::default();
        }
        let mut min = DVec2::splat(f64::INFINITY);
        let mut max = DVec2::splat(f64::NEG_INFINITY);
        for e in edges {
            for &v in e {
                min = min.min(verts[v as usize]);
                max = max.max(verts[v as usize]);
            }
        }
        min -= DVec2::splat(2.0 * tol);
        max += DVec2::splat(2.0 * tol);
        let ext = max - min;
        let target = ((edges.len() as f64).sqrt() * 1.5).clamp(1.0, 1024.0);
        let cell = (ext.max_element() / target).max(ext.min_element() / 1024.0).max(1e-300);
        let nx = ((ext.x / cell).ceil() as usize).clamp(1, 4096);
        let ny = ((ext.y / cell).ceil() as usize).clamp(1, 4096);
        let mut g = EdgeGrid { min, cell, nx, ny, start: vec![0; nx * ny + 1], items: Vec::new() };
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); nx * ny];
        for (k, e) in edges.iter().enumerate() {
            let (a, b) = (verts[e[0] as usize], verts[e[1] as usize]);
            g.for_cells(a, b, tol, |c| {
                lists[c].push(k as u32);
                false
            });
        }
        for (c, l) in lists.iter().enumerate() {
            g.start[c + 1] = g.start[c] + l.len() as u32;
        }
        g.items = lists.concat();
        g
    }

    fn col(&self, x: f64) -> usize {
        (((x - self.min.x) / self.cell).floor().max(0.0) as usize).min(self.nx - 1)
    }

    fn row(&self, y: f64) -> usize {
        (((y - self.min.y) / self.cell).floor().max(0.0) as usize).min(self.ny - 1)
    }

    /// Visits the cells within `tol` of the segment `a`–`b` (conservatively), in order from `a`,
    /// until `f` returns true.
    fn for_cells(&self, a: DVec2, b: DVec2, tol: f64, mut f: impl FnMut(usize) -> bool) -> bool {
        if self.nx == 0 {
            return false;
        }
        let (xl, xh) = (a.x.min(b.x) - tol, a.x.max(b.x) + tol);
        let (c0, c1) = (self.col(xl), self.col(xh));
        let dx = b.x - a.x;
        let cols: Box<dyn Iterator<Item = usize>> =
            if dx >= 0.0 { Box::new(c0..=c1) } else { Box::new((c0..=c1).rev()) };
        for cx in cols {
            let x0 = (self.min.x + cx as f64 * self.cell - tol).max(xl);
            let x1 = (self.min.x + (cx + 1) as f64 * self.cell + tol).min(xh);
            let (y0, y1) = if dx.abs() <= 1e-300 {
                (a.y.min(b.y), a.y.max(b.y))
            } else {
                let y = |x: f64| a.y + (x.clamp(a.x.min(b.x), a.x.max(b.x)) - a.x) / dx * (b.y - a.y);
                (y(x0).min(y(x1)), y(x0).max(y(x1)))
            };
            let (r0, r1) = (self.row(y0 - tol), self.row(y1 + tol));
            let rows: Box<dyn Iterator<Item = usize>> =
                if b.y >= a.y { Box::new(r0..=r1) } else { Box::new((r0..=r1).rev()) };
            for cy in rows {
                if f(cy * self.nx + cx) {
                    return true;
                }
            }
        }
        false
    }

    /// Calls `f` on the edges stored in cells near the segment until it returns true.
    fn any_near(&self, a: DVec2, b: DVec2, tol: f64, mut f: impl FnMut(u32) -> bool) -> bool {
        self.for_cells(a, b, tol, |c| {
            self.items[self.start[c] as usize..self.start[c + 1] as usize].iter().any(|&e| f(e))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wedges() {
        let (x, y) = (DVec2::X, DVec2::Y);
        let diag = DVec2::new(1.0, 1.0).normalize();
        let tol = 1e-12;
        assert!(wedge_contains(x, y, diag, false, tol));
        assert!(!wedge_contains(x, y, -diag, true, tol));
        assert!(wedge_contains(x, y, x, true, tol) && !wedge_contains(x, y, x, false, tol));
        // Reflex wedge from y to x (270°).
        assert!(wedge_contains(y, x, -diag, false, tol));
        assert!(!wedge_contains(y, x, diag, true, tol));
        assert!(wedge_contains(y, x, x, true, tol) && !wedge_contains(y, x, x, false, tol));
        // Zero-angle wedge (a wall end) blocks nothing when open.
        assert!(!wedge_contains(x, x, x, false, tol) && !wedge_contains(x, x, y, false, tol));
    }

    #[test]
    fn hull_of_square_plus_octagon() {
        let sq = [DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0), DVec2::new(0.0, 1.0)];
        let h = grown_hull(&sq, 0.5, 8);
        assert_eq!(h.len(), 8);
        // Axis-aligned faces at distance exactly 0.5.
        let maxx = h.iter().map(|p| p.x).fold(f64::MIN, f64::max);
        assert!((maxx - 1.5).abs() < 1e-12);
    }
}
