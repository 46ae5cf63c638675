//! An oriented-rectangle car footprint in SE(2), checked against continuous worlds
//! ([`World2`]) and occupancy grids ([`OccupancyGrid`]), at poses and swept along curves.
//!
//! # The footprint
//! A rectangle of `length × width` whose reference point (the rear-axle centre, the point a
//! [`CurvePath`] moves) lies on the long centre line, `rear_offset` in front of the rear edge:
//!
//! ```text
//! body frame (x forward, y left):  x ∈ [-rear_offset, length - rear_offset],  y ∈ [-width/2, width/2]
//! reach ρ = max distance from the reference point to a footprint point (a corner)
//! ```
//!
//! # Collision rule
//! A pose collides when the footprint grown by a margin `m ≥ 0` touches an obstacle
//! (distance `≤ m`, as in [`World2`]) or leaves the world's bounds; in a grid, when it
//! touches a blocked cell or any cell outside the grid (the grown rectangle is the
//! rectangle with every half-side longer by `m`, a superset of the rounded one).
//!
//! # The sweep guarantee
//! Along a segment of curvature `|κ| ≤ 1/R` driven at unit speed, every footprint point moves
//! at most `(1 + |κ|·ρ)` per unit arc length (translation plus rotation about the reference
//! point). [`SweptFootprint`] checks poses at most `h = 2m / (1 + |κ|·ρ)` apart (and at both
//! ends of every segment) with the footprint grown by `m`: each footprint point between two
//! checked poses lies within `m` of the same body point at the nearer checked pose, so the
//! swept area is inside the union of the grown footprints. A sweep reported free therefore
//! never collides (with margin 0), not only at its samples.
//!
//! ```
//! use pp_geometry::footprint::{Footprint, SweptFootprint};
//! use pp_geometry::se2::Pose2;
//! use pp_geometry::{reeds_shepp_path, World2};
//! let world = World2::builder([0.0, 0.0, 20.0, 10.0]).rect([9.0, 0.0], [11.0, 4.0]).build().unwrap();
//! let car = Footprint::new(4.0, 2.0, 1.0).unwrap();
//! let sweep = SweptFootprint::new(car, 0.05).unwrap();
//! assert!(sweep.pose_free(&world, Pose2::new(3.0, 2.0, 0.0)));
//! let low = reeds_shepp_path(Pose2::new(3.0, 2.0, 0.0), Pose2::new(15.0, 2.0, 0.0), 3.0).unwrap();
//! assert!(!sweep.path_free(&world, &low)); // through the block
//! let high = reeds_shepp_path(Pose2::new(3.0, 7.0, 0.0), Pose2::new(15.0, 7.0, 0.0), 3.0).unwrap();
//! assert!(sweep.path_free(&world, &high));
//! ```

use crate::se2::{CurveError, CurvePath, Pose2};
use crate::world2::{Obstacle2, World2};

/// The car's rectangle and where its reference point sits in it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    length: f64,
    width: f64,
    rear_offset: f64,
}

fn positive(what: &str, v: f64) -> Result<f64, CurveError> {
    if !v.is_finite() {
        return Err(CurveError::NonFinite { what: what.into(), value: v });
    }
    if v <= 0.0 {
        return Err(CurveError::NonPositive { what: what.into(), value: v });
    }
    Ok(v)
}

impl Footprint {
    /// A footprint of `length` (along the heading) by `width`, with the reference point
    /// `rear_offset` in front of the rear edge (`0` puts it on the rear edge, `length / 2` in
    /// the middle). The reference point must lie in the footprint: planners rely on a
    /// reference point in a blocked cell meaning a collision.
    ///
    /// # Errors
    /// [`CurveError::NonFinite`], [`CurveError::NonPositive`] for a length or width `≤ 0`,
    /// [`CurveError::RearOffsetOutside`] for `rear_offset` outside `[0, length]`.
    ///
    /// ```
    /// use pp_geometry::footprint::Footprint;
    /// let car = Footprint::new(4.0, 2.0, 1.0).unwrap();
    /// assert!((car.reach() - 10.0f64.sqrt()).abs() < 1e-12); // the front corners, (3, ±1)
    /// assert!(Footprint::new(0.0, 2.0, 1.0).is_err());
    /// assert!(Footprint::new(4.0, 2.0, 5.0).is_err()); // reference point in front of the car
    /// ```
    pub fn new(length: f64, width: f64, rear_offset: f64) -> Result<Footprint, CurveError> {
        let length = positive("footprint length", length)?;
        let width = positive("footprint width", width)?;
        if !rear_offset.is_finite() {
            return Err(CurveError::NonFinite { what: "footprint rear offset".into(), value: rear_offset });
        }
        if !(0.0..=length).contains(&rear_offset) {
            return Err(CurveError::RearOffsetOutside { value: rear_offset, length });
        }
        Ok(Footprint { length, width, rear_offset })
    }

    /// Length along the heading.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Width across the heading.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Distance from the rear edge forward to the reference point.
    pub fn rear_offset(&self) -> f64 {
        self.rear_offset
    }

    /// The body-frame extent along the heading: `[-rear_offset, length - rear_offset]`.
    fn x_range(&self) -> (f64, f64) {
        (-self.rear_offset, self.length - self.rear_offset)
    }

    /// Largest distance from the reference point to a footprint point.
    pub fn reach(&self) -> f64 {
        let (lo, hi) = self.x_range();
        lo.abs().max(hi.abs()).hypot(0.5 * self.width)
    }

    /// The four corners at `pose` grown by `margin` on every side, counter-clockwise from
    /// the rear right.
    ///
    /// ```
    /// use pp_geometry::{footprint::Footprint, se2::Pose2};
    /// let c = Footprint::new(4.0, 2.0, 1.0).unwrap().corners(Pose2::new(0.0, 0.0, 0.0), 0.0);
    /// assert_eq!(c, [[-1.0, -1.0], [3.0, -1.0], [3.0, 1.0], [-1.0, 1.0]]);
    /// ```
    pub fn corners(&self, pose: Pose2, margin: f64) -> [[f64; 2]; 4] {
        let (lo, hi) = self.x_range();
        let (lo, hi, w) = (lo - margin, hi + margin, 0.5 * self.width + margin);
        let (s, c) = pose.theta.sin_cos();
        [[lo, -w], [hi, -w], [hi, w], [lo, w]].map(|[bx, by]| [pose.x + c * bx - s * by, pose.y + s * bx + c * by])
    }

    /// Centre of the rectangle and its half extents (along, across) at `pose`.
    fn obb(&self, pose: Pose2, margin: f64) -> Obb {
        let (lo, hi) = self.x_range();
        let mid = 0.5 * (lo + hi);
        let (s, c) = pose.theta.sin_cos();
        Obb {
            center: [pose.x + c * mid, pose.y + s * mid],
            axis: [c, s],
            half: [0.5 * self.length + margin, 0.5 * self.width + margin],
        }
    }

    /// Whether the footprint at `pose`, grown by `margin` (the rounded rectangle: every point
    /// within `margin` of the rectangle), is collision-free in `world`: no obstacle within
    /// `margin` of the rectangle (touching collides, as in [`World2`]) and the grown corners
    /// inside the bounds. Exact up to rounding, no sampling.
    ///
    /// ```
    /// use pp_geometry::{footprint::Footprint, se2::Pose2, World2};
    /// let w = World2::builder([0.0, 0.0, 10.0, 10.0]).circle([5.0, 5.0], 0.5).build().unwrap();
    /// let car = Footprint::new(4.0, 2.0, 1.0).unwrap();
    /// assert!(!car.world_free(&w, Pose2::new(3.0, 5.0, 0.0), 0.0)); // the disc is under the car
    /// assert!(car.world_free(&w, Pose2::new(3.0, 7.0, 0.0), 0.4));
    /// assert!(!car.world_free(&w, Pose2::new(3.0, 7.0, 0.0), 0.5)); // touches at margin 0.5
    /// ```
    pub fn world_free(&self, world: &World2, pose: Pose2, margin: f64) -> bool {
        if margin.is_nan() || margin < 0.0 || !pose.is_finite() {
            return false;
        }
        let corners = self.corners(pose, 0.0);
        let b = world.bounds();
        let inside = |p: &[f64; 2]| {
            p[0] - margin >= b[0] && p[0] + margin <= b[2] && p[1] - margin >= b[1] && p[1] + margin <= b[3]
        };
        if !corners.iter().all(inside) {
            return false;
        }
        let obb = self.obb(pose, 0.0);
        let half_diagonal = obb.half[0].hypot(obb.half[1]);
        // Fast path: the nearest obstacle is farther than any point of the grown rectangle.
        if world.clearance(obb.center).distance > half_diagonal + margin {
            return true;
        }
        for i in 0..4 {
            if !world.segment_obstacle_free(corners[i], corners[(i + 1) % 4], margin) {
                return false;
            }
        }
        // No edge is near an obstacle: one could still lie wholly inside the rectangle.
        !world.obstacles().iter().any(|o| obb.contains(representative_point(o)))
    }

    /// Whether the footprint at `pose`, grown by `margin` on every side (a rectangle), touches
    /// no blocked cell and no cell outside `grid`. Exact (separating axes) for the grown
    /// rectangle against each closed cell square.
    ///
    /// ```
    /// use pp_geometry::footprint::{CellGrid, Footprint};
    /// use pp_geometry::se2::Pose2;
    /// let mut blocked = vec![false; 10 * 10];
    /// blocked[5 * 10 + 7] = true; // cell (7, 5) = the square [7, 8] × [5, 6]
    /// let grid = CellGrid::new(10, 10, 1.0, blocked).unwrap();
    /// let car = Footprint::new(3.0, 1.0, 0.5).unwrap();
    /// assert!(car.grid_free(&grid, Pose2::new(2.0, 5.5, 0.0), 0.1));
    /// assert!(!car.grid_free(&grid, Pose2::new(5.0, 5.5, 0.0), 0.1)); // front at x = 7.6
    /// assert!(!car.grid_free(&grid, Pose2::new(0.2, 5.5, 0.0), 0.0)); // rear out of the grid
    /// ```
    pub fn grid_free(&self, grid: &impl OccupancyGrid, pose: Pose2, margin: f64) -> bool {
        if margin.is_nan() || margin < 0.0 || !pose.is_finite() {
            return false;
        }
        let obb = self.obb(pose, margin);
        let cs = grid.cell_size();
        let o = grid.origin();
        let ext = [
            obb.half[0] * obb.axis[0].abs() + obb.half[1] * obb.axis[1].abs(),
            obb.half[0] * obb.axis[1].abs() + obb.half[1] * obb.axis[0].abs(),
        ];
        let lo = [obb.center[0] - ext[0], obb.center[1] - ext[1]];
        let hi = [obb.center[0] + ext[0], obb.center[1] + ext[1]];
        let (w, h) = (grid.width() as f64 * cs, grid.height() as f64 * cs);
        if lo[0] <= o[0] || lo[1] <= o[1] || hi[0] >= o[0] + w || hi[1] >= o[1] + h {
            return false;
        }
        // Closed squares: a rectangle ending exactly on a cell line touches the cell beyond
        // it, so start one cell early; the exact test below rejects the extra cells.
        let x0 = ((lo[0] - o[0]) / cs).floor() as i64 - 1;
        let y0 = ((lo[1] - o[1]) / cs).floor() as i64 - 1;
        let x1 = ((hi[0] - o[0]) / cs).floor() as i64;
        let y1 = ((hi[1] - o[1]) / cs).floor() as i64;
        for cy in y0.max(0)..=y1.min(grid.height() as i64 - 1) {
            for cx in x0.max(0)..=x1.min(grid.width() as i64 - 1) {
                if grid.blocked(cx, cy) {
                    let cmin = [o[0] + cx as f64 * cs, o[1] + cy as f64 * cs];
                    if obb.touches_box(cmin, [cmin[0] + cs, cmin[1] + cs]) {
                        return false;
                    }
                }
            }
        }
        true
    }
}

/// A point of the obstacle: if the obstacle lies wholly inside a rectangle, so does it.
fn representative_point(o: &Obstacle2) -> [f64; 2] {
    match o {
        Obstacle2::Rect { min, .. } => *min,
        Obstacle2::Circle { center, .. } => *center,
        Obstacle2::Polygon(p) => p.vertices[0].to_array(),
    }
}

/// An oriented box: centre, unit axis along the heading, half extents.
#[derive(Debug, Clone, Copy)]
struct Obb {
    center: [f64; 2],
    axis: [f64; 2],
    half: [f64; 2],
}

impl Obb {
    fn contains(&self, p: [f64; 2]) -> bool {
        let d = [p[0] - self.center[0], p[1] - self.center[1]];
        let along = d[0] * self.axis[0] + d[1] * self.axis[1];
        let across = -d[0] * self.axis[1] + d[1] * self.axis[0];
        along.abs() <= self.half[0] && across.abs() <= self.half[1]
    }

    /// Separating-axis test against the closed axis-aligned box `[min, max]` (touching counts).
    fn touches_box(&self, min: [f64; 2], max: [f64; 2]) -> bool {
        let bc = [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1])];
        let bh = [0.5 * (max[0] - min[0]), 0.5 * (max[1] - min[1])];
        let d = [bc[0] - self.center[0], bc[1] - self.center[1]];
        let (c, s) = (self.axis[0].abs(), self.axis[1].abs());
        // World axes.
        let ext_x = self.half[0] * c + self.half[1] * s;
        let ext_y = self.half[0] * s + self.half[1] * c;
        if d[0].abs() > ext_x + bh[0] || d[1].abs() > ext_y + bh[1] {
            return false;
        }
        // The box's axes.
        let along = (d[0] * self.axis[0] + d[1] * self.axis[1]).abs();
        let across = (-d[0] * self.axis[1] + d[1] * self.axis[0]).abs();
        along <= self.half[0] + bh[0] * c + bh[1] * s && across <= self.half[1] + bh[0] * s + bh[1] * c
    }
}

/// An occupancy grid as the footprint checks see it: `width × height` square cells of side
/// `cell_size`, cell `(x, y)` covering `[ox + x·cs, ox + (x+1)·cs] × [oy + y·cs, oy + (y+1)·cs]`
/// with `(ox, oy)` = [`OccupancyGrid::origin`]. Everything outside the grid counts as blocked.
///
/// pp-graph-search implements it for pp-grid's `Grid2` (this crate does not depend on pp-grid);
/// [`CellGrid`] is a plain implementation.
pub trait OccupancyGrid {
    /// Number of columns.
    fn width(&self) -> u32;
    /// Number of rows.
    fn height(&self) -> u32;
    /// Side of a cell in world units (`> 0`).
    fn cell_size(&self) -> f64;
    /// World coordinates of the corner of cell `(0, 0)`; default `[0, 0]`.
    fn origin(&self) -> [f64; 2] {
        [0.0, 0.0]
    }
    /// Whether cell `(x, y)` is blocked; only called for cells inside the grid.
    fn blocked(&self, x: i64, y: i64) -> bool;
}

/// A plain [`OccupancyGrid`]: a row-major vector of blocked flags.
#[derive(Debug, Clone, PartialEq)]
pub struct CellGrid {
    width: u32,
    height: u32,
    cell_size: f64,
    blocked: Vec<bool>,
}

impl CellGrid {
    /// A grid of `width × height` cells of side `cell_size`, `blocked[y · width + x]`.
    ///
    /// # Errors
    /// [`CurveError::NonPositive`] / [`CurveError::NonFinite`] for the cell size, and
    /// [`CurveError::GridSize`] when `blocked` does not have `width · height` entries.
    ///
    /// ```
    /// use pp_geometry::footprint::{CellGrid, OccupancyGrid};
    /// let g = CellGrid::new(2, 1, 0.5, vec![false, true]).unwrap();
    /// assert!(g.blocked(1, 0));
    /// assert!(CellGrid::new(2, 2, 0.5, vec![false]).is_err());
    /// ```
    pub fn new(width: u32, height: u32, cell_size: f64, blocked: Vec<bool>) -> Result<CellGrid, CurveError> {
        positive("cell size", cell_size)?;
        let expected = width as usize * height as usize;
        if blocked.len() != expected {
            return Err(CurveError::GridSize { expected, got: blocked.len() });
        }
        Ok(CellGrid { width, height, cell_size, blocked })
    }
}

impl OccupancyGrid for CellGrid {
    fn width(&self) -> u32 {
        self.width
    }
    fn height(&self) -> u32 {
        self.height
    }
    fn cell_size(&self) -> f64 {
        self.cell_size
    }
    fn blocked(&self, x: i64, y: i64) -> bool {
        self.blocked[y as usize * self.width as usize + x as usize]
    }
}

/// Where a footprint is checked: a [`World2`] or an [`OccupancyGrid`] behind [`GridSpace`].
pub trait FootprintSpace {
    /// Whether `footprint` at `pose`, grown by `margin`, is collision-free.
    fn footprint_free(&self, footprint: &Footprint, pose: Pose2, margin: f64) -> bool;
}

impl FootprintSpace for World2 {
    fn footprint_free(&self, footprint: &Footprint, pose: Pose2, margin: f64) -> bool {
        footprint.world_free(self, pose, margin)
    }
}

/// An [`OccupancyGrid`] as a [`FootprintSpace`].
#[derive(Debug, Clone, Copy)]
pub struct GridSpace<'a, G>(pub &'a G);

impl<G: OccupancyGrid> FootprintSpace for GridSpace<'_, G> {
    fn footprint_free(&self, footprint: &Footprint, pose: Pose2, margin: f64) -> bool {
        footprint.grid_free(self.0, pose, margin)
    }
}

/// A footprint with the margin that makes sweeps along curves safe (see the
/// [module docs](self)): checked poses are at most `2·margin / (1 + |κ|·reach)` apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweptFootprint {
    footprint: Footprint,
    margin: f64,
}

/// Default sweep margin, in world units: 0.05 (5 cm for metres).
pub const DEFAULT_SWEEP_MARGIN: f64 = 0.05;

impl SweptFootprint {
    /// A sweep checker with clearance `margin > 0` (a path it accepts keeps at least that far
    /// from obstacles at the checked poses; smaller margins check more poses).
    ///
    /// # Errors
    /// [`CurveError::NonPositive`] / [`CurveError::NonFinite`] for the margin.
    ///
    /// ```
    /// use pp_geometry::footprint::{Footprint, SweptFootprint};
    /// let car = Footprint::new(4.0, 2.0, 1.0).unwrap();
    /// assert!(SweptFootprint::new(car, 0.0).is_err());
    /// assert_eq!(SweptFootprint::new(car, 0.1).unwrap().margin(), 0.1);
    /// ```
    pub fn new(footprint: Footprint, margin: f64) -> Result<SweptFootprint, CurveError> {
        positive("sweep margin", margin)?;
        Ok(SweptFootprint { footprint, margin })
    }

    /// The footprint.
    pub fn footprint(&self) -> &Footprint {
        &self.footprint
    }

    /// The margin.
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// Whether the pose is free with the margin.
    pub fn pose_free(&self, space: &impl FootprintSpace, pose: Pose2) -> bool {
        space.footprint_free(&self.footprint, pose, self.margin)
    }

    /// Largest arc-length step between checked poses on a segment of curvature `kappa`.
    ///
    /// ```
    /// use pp_geometry::footprint::{Footprint, SweptFootprint};
    /// let s = SweptFootprint::new(Footprint::new(4.0, 2.0, 1.0).unwrap(), 0.1).unwrap();
    /// assert!((s.max_step(0.0) - 0.2).abs() < 1e-12);
    /// assert!(s.max_step(0.5) < 0.2);
    /// ```
    pub fn max_step(&self, kappa: f64) -> f64 {
        2.0 * self.margin / (1.0 + kappa.abs() * self.footprint.reach())
    }

    /// Whether driving `distance` (negative: reverse) with curvature `kappa` from `start`
    /// sweeps only free space: poses at most [`SweptFootprint::max_step`] apart, both ends
    /// included, each free with the margin. `on_pose` sees every checked pose (for counting).
    ///
    /// ```
    /// use pp_geometry::footprint::{Footprint, SweptFootprint};
    /// use pp_geometry::{se2::Pose2, World2};
    /// let w = World2::builder([0.0, 0.0, 10.0, 10.0]).rect([6.0, 0.0], [7.0, 10.0]).build().unwrap();
    /// let s = SweptFootprint::new(Footprint::new(2.0, 1.0, 0.5).unwrap(), 0.05).unwrap();
    /// assert!(s.segment_free(&w, Pose2::new(1.0, 5.0, 0.0), 3.0, 0.0, |_| ())); // front at 5.5
    /// assert!(!s.segment_free(&w, Pose2::new(1.0, 5.0, 0.0), 5.0, 0.0, |_| ()));
    /// ```
    pub fn segment_free(
        &self,
        space: &impl FootprintSpace,
        start: Pose2,
        distance: f64,
        kappa: f64,
        mut on_pose: impl FnMut(Pose2),
    ) -> bool {
        if !distance.is_finite() || !kappa.is_finite() {
            return false;
        }
        let n = (distance.abs() / self.max_step(kappa)).ceil().max(1.0) as usize;
        for k in 0..=n {
            let pose = start.drive(distance * (k as f64 / n as f64), kappa);
            on_pose(pose);
            if !self.pose_free(space, pose) {
                return false;
            }
        }
        true
    }

    /// Whether the whole path sweeps only free space (every segment by
    /// [`SweptFootprint::segment_free`]).
    pub fn path_free(&self, space: &impl FootprintSpace, path: &CurvePath) -> bool {
        self.path_free_counted(space, path, |_| ())
    }

    /// [`SweptFootprint::path_free`] with a callback for every checked pose.
    pub fn path_free_counted(
        &self,
        space: &impl FootprintSpace,
        path: &CurvePath,
        mut on_pose: impl FnMut(Pose2),
    ) -> bool {
        if path.segments().is_empty() {
            on_pose(path.start());
            return self.pose_free(space, path.start());
        }
        path.segments().iter().zip(path.knots()).all(|(seg, &knot)| {
            self.segment_free(space, knot, seg.gear.sign() * seg.length, seg.steer.sign() / path.radius(), &mut on_pose)
        })
    }
}
