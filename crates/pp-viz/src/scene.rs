//! Plain input types: what to draw. Nothing here knows about any planner.

use crate::error::{Result, VizError};
use crate::scale_bar::ScaleBar;

/// A point in scene coordinates: cell units for grid scenes (the centre of cell `(x, y)` is
/// `(x + 0.5, y + 0.5)`), world units for continuous scenes.
pub type Point = (f64, f64);

/// An occupancy grid to draw: row-major cells, `x` = column, `y` = row, `(0, 0)` top-left.
///
/// # Examples
/// ```
/// use pp_viz::GridScene;
/// let scene = GridScene::from_ascii("..#\n...").unwrap();
/// assert_eq!((scene.width, scene.height), (3, 2));
/// assert!(scene.blocked[2]); // cell (2, 0)
/// assert_eq!(scene.index(1, 1), 4);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GridScene {
    /// Number of columns (cells), at least 1.
    pub width: u32,
    /// Number of rows (cells), at least 1.
    pub height: u32,
    /// `width * height` flags, row-major; `true` = blocked.
    pub blocked: Vec<bool>,
    /// Optional per-cell traversal cost (any finite unit), `width * height` values, row-major;
    /// free cells are shaded by it (cheapest lightest). `None` (default) draws free cells white.
    pub cost: Option<Vec<f32>>,
    /// Optional `width * height` flags, row-major; `true` = unknown (never observed, as in a
    /// ROS occupancy grid's `-1` cells). Unknown cells are drawn in their own shade, warm grey
    /// `#beb496`, whether or not they are also `blocked` (a planner that treats unknown space
    /// as blocked keeps them blocked; the picture still tells the two apart). `None` (default):
    /// every cell is known.
    pub unknown: Option<Vec<bool>>,
    /// Optional size of a cell in metres (a ROS map's `resolution`), finite and `> 0`. When
    /// set, the renderers draw a scale bar below the map (see [`crate::scale_bar`]). `None`
    /// (default): no scale bar.
    pub metres_per_cell: Option<f64>,
}

impl GridScene {
    /// Builds a scene and checks that `blocked` has `width * height` entries.
    ///
    /// # Errors
    /// [`VizError::InvalidInput`] for a zero side, [`VizError::LengthMismatch`] for a wrong length.
    ///
    /// # Examples
    /// ```
    /// use pp_viz::{GridScene, VizError};
    /// assert!(GridScene::new(2, 2, vec![false; 4]).is_ok());
    /// assert!(matches!(GridScene::new(2, 2, vec![false; 3]), Err(VizError::LengthMismatch { .. })));
    /// ```
    pub fn new(width: u32, height: u32, blocked: Vec<bool>) -> Result<Self> {
        let scene = Self { width, height, blocked, cost: None, unknown: None, metres_per_cell: None };
        scene.validate()?;
        Ok(scene)
    }

    /// Parses a map drawn in ASCII: one line per row, `#`, `@`, `T`, `O` or `W` blocked, anything
    /// else free. Lines must all have the same length; leading and trailing blank lines are ignored.
    ///
    /// # Errors
    /// [`VizError::InvalidInput`] for an empty map or ragged lines (naming the line number).
    ///
    /// # Examples
    /// ```
    /// use pp_viz::GridScene;
    /// let scene = GridScene::from_ascii(".#\n#.\n").unwrap();
    /// assert_eq!(scene.blocked, vec![false, true, true, false]);
    /// assert!(GridScene::from_ascii(".#\n#").is_err());
    /// ```
    pub fn from_ascii(text: &str) -> Result<Self> {
        let lines: Vec<&str> =
            text.trim_start_matches(['\n', '\r']).trim_end_matches(['\n', '\r', ' ']).lines().collect();
        let width = lines.first().map_or(0, |l| l.trim_end_matches('\r').chars().count());
        let mut blocked = Vec::with_capacity(width * lines.len());
        for (row, line) in lines.iter().enumerate() {
            let line = line.trim_end_matches('\r');
            if line.chars().count() != width {
                return Err(VizError::InvalidInput {
                    what: "ascii map",
                    detail: format!("line {} has {} cells, line 1 has {width}", row + 1, line.chars().count()),
                });
            }
            blocked.extend(line.chars().map(|c| matches!(c, '#' | '@' | 'T' | 'O' | 'W')));
        }
        let width = u32::try_from(width)
            .map_err(|_| VizError::InvalidInput { what: "ascii map", detail: format!("width {width} too large") })?;
        let height = u32::try_from(lines.len()).map_err(|_| VizError::InvalidInput {
            what: "ascii map",
            detail: format!("height {} too large", lines.len()),
        })?;
        Self::new(width, height, blocked)
    }

    /// Adds per-cell costs for shading.
    ///
    /// # Errors
    /// [`VizError::LengthMismatch`] if `cost` does not have one value per cell,
    /// [`VizError::NonFinite`] for a NaN or infinite cost.
    ///
    /// # Examples
    /// ```
    /// use pp_viz::GridScene;
    /// let scene = GridScene::new(2, 1, vec![false, false]).unwrap().with_cost(vec![1.0, 3.0]).unwrap();
    /// assert_eq!(scene.cost.as_deref(), Some(&[1.0f32, 3.0][..]));
    /// assert!(GridScene::new(2, 1, vec![false; 2]).unwrap().with_cost(vec![1.0]).is_err());
    /// ```
    pub fn with_cost(mut self, cost: Vec<f32>) -> Result<Self> {
        self.cost = Some(cost);
        self.validate()?;
        Ok(self)
    }

    /// Marks cells as unknown (drawn in the unknown shade, `#beb496`, above free and blocked).
    ///
    /// # Errors
    /// [`VizError::LengthMismatch`] if `unknown` does not have one flag per cell.
    ///
    /// # Examples
    /// ```
    /// use pp_viz::{GridScene, VizError};
    /// let scene = GridScene::from_ascii("..#").unwrap().with_unknown(vec![true, false, false]).unwrap();
    /// assert_eq!(scene.unknown.as_deref(), Some(&[true, false, false][..]));
    /// let short = GridScene::from_ascii("..#").unwrap().with_unknown(vec![true]);
    /// assert!(matches!(short, Err(VizError::LengthMismatch { expected: 3, actual: 1, .. })));
    /// ```
    pub fn with_unknown(mut self, unknown: Vec<bool>) -> Result<Self> {
        self.unknown = Some(unknown);
        self.validate()?;
        Ok(self)
    }

    /// Sets the size of a cell in metres, so the renderers draw a scale bar.
    ///
    /// # Errors
    /// [`VizError::NonFinite`] for NaN or an infinity, [`VizError::InvalidInput`] for zero or
    /// a negative size.
    ///
    /// # Examples
    /// ```
    /// use pp_viz::GridScene;
    /// let scene = GridScene::new(200, 100, vec![false; 20_000]).unwrap().with_metres_per_cell(0.05).unwrap();
    /// assert_eq!(scene.metres_per_cell, Some(0.05));
    /// // 200 cells of 5 cm = 10 m wide: the bar is 2 m (20% of the width).
    /// assert_eq!(scene.scale_bar().unwrap().label(), "2 m");
    /// assert!(GridScene::from_ascii("..").unwrap().with_metres_per_cell(0.0).is_err());
    /// assert!(GridScene::from_ascii("..").unwrap().with_metres_per_cell(f64::NAN).is_err());
    /// ```
    pub fn with_metres_per_cell(mut self, metres_per_cell: f64) -> Result<Self> {
        self.metres_per_cell = Some(metres_per_cell);
        self.validate()?;
        Ok(self)
    }

    /// The scale bar the renderers draw: `None` without [`GridScene::metres_per_cell`].
    ///
    /// # Examples
    /// ```
    /// use pp_viz::GridScene;
    /// let scene = GridScene::new(30, 1, vec![false; 30]).unwrap();
    /// assert!(scene.scale_bar().is_none());
    /// let bar = scene.with_metres_per_cell(0.1).unwrap().scale_bar().unwrap(); // 3 m wide
    /// assert_eq!((bar.metres, bar.label().as_str()), (0.5, "50 cm"));
    /// assert_eq!(bar.cells(0.1), 5.0);
    /// ```
    pub fn scale_bar(&self) -> Option<ScaleBar> {
        let m = self.metres_per_cell?;
        ScaleBar::for_width(f64::from(self.width) * m).ok()
    }

    /// Is cell `i` drawn as unknown?
    pub(crate) fn is_unknown(&self, i: usize) -> bool {
        self.unknown.as_ref().is_some_and(|u| u[i])
    }

    /// Number of cells, `width * height`.
    ///
    /// # Examples
    /// ```
    /// use pp_viz::GridScene;
    /// assert_eq!(GridScene::new(3, 2, vec![false; 6]).unwrap().n_cells(), 6);
    /// ```
    pub fn n_cells(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// Row-major index of cell `(x, y)`: `y * width + x` (no bounds check).
    ///
    /// # Examples
    /// ```
    /// use pp_viz::GridScene;
    /// let scene = GridScene::new(4, 3, vec![false; 12]).unwrap();
    /// assert_eq!(scene.index(3, 2), 11);
    /// ```
    pub fn index(&self, x: u32, y: u32) -> u32 {
        y * self.width + x
    }

    /// Checks the invariants the renderers rely on (also run by every renderer, because the
    /// fields are public).
    ///
    /// # Errors
    /// [`VizError::InvalidInput`] for a zero side or more than `u32::MAX` cells,
    /// [`VizError::LengthMismatch`] for `blocked`/`cost`/`unknown` of the wrong length,
    /// [`VizError::NonFinite`] for a non-finite cost or `metres_per_cell`,
    /// [`VizError::InvalidInput`] for `metres_per_cell <= 0`.
    ///
    /// # Examples
    /// ```
    /// use pp_viz::GridScene;
    /// let mut scene = GridScene::new(2, 2, vec![false; 4]).unwrap();
    /// scene.blocked.pop();
    /// assert!(scene.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<()> {
        if self.width == 0 || self.height == 0 {
            return Err(VizError::InvalidInput {
                what: "grid size",
                detail: format!("{}x{} has no cells", self.width, self.height),
            });
        }
        if u32::try_from(self.n_cells()).is_err() {
            return Err(VizError::InvalidInput {
                what: "grid size",
                detail: format!("{}x{} has more than u32::MAX cells", self.width, self.height),
            });
        }
        if self.blocked.len() != self.n_cells() {
            return Err(VizError::LengthMismatch {
                what: "GridScene::blocked",
                expected: self.n_cells(),
                actual: self.blocked.len(),
            });
        }
        if let Some(unknown) = &self.unknown
            && unknown.len() != self.n_cells()
        {
            return Err(VizError::LengthMismatch {
                what: "GridScene::unknown",
                expected: self.n_cells(),
                actual: unknown.len(),
            });
        }
        if let Some(m) = self.metres_per_cell {
            check_finite("GridScene::metres_per_cell", m)?;
            if m <= 0.0 {
                return Err(VizError::InvalidInput {
                    what: "GridScene::metres_per_cell",
                    detail: format!("{m} is not > 0"),
                });
            }
        }
        if let Some(cost) = &self.cost {
            if cost.len() != self.n_cells() {
                return Err(VizError::LengthMismatch {
                    what: "GridScene::cost",
                    expected: self.n_cells(),
                    actual: cost.len(),
                });
            }
            if let Some(bad) = cost.iter().find(|c| !c.is_finite()) {
                return Err(VizError::NonFinite { what: "GridScene::cost", value: f64::from(*bad) });
            }
        }
        Ok(())
    }
}

/// One obstacle of a continuous scene, in world units.
///
/// # Examples
/// ```
/// use pp_viz::Obstacle;
/// let o = Obstacle::Circle { centre: (1.0, 2.0), radius: 0.5 };
/// assert!(matches!(o, Obstacle::Circle { radius, .. } if radius == 0.5));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum Obstacle {
    /// Axis-aligned rectangle from `min` to `max` (both corners inclusive, `min <= max`).
    Rect {
        /// Lower corner.
        min: Point,
        /// Upper corner.
        max: Point,
    },
    /// Disc.
    Circle {
        /// Centre.
        centre: Point,
        /// Radius, `>= 0`.
        radius: f64,
    },
    /// Simple polygon given by its vertices in order (at least 3), either orientation.
    Polygon(Vec<Point>),
}

/// A continuous world to draw (sampling and reactive planners).
///
/// # Examples
/// ```
/// use pp_viz::{ContinuousScene, Obstacle};
/// let scene = ContinuousScene {
///     min: (0.0, 0.0),
///     max: (10.0, 5.0),
///     obstacles: vec![Obstacle::Rect { min: (4.0, 0.0), max: (5.0, 3.0) }],
///     y_up: true,
/// };
/// assert!(scene.validate().is_ok());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuousScene {
    /// Lower corner of the drawn region (world units).
    pub min: Point,
    /// Upper corner of the drawn region (world units), strictly greater than `min` on both axes.
    pub max: Point,
    /// Obstacles, drawn filled in order.
    pub obstacles: Vec<Obstacle>,
    /// `true`: y grows upwards on the picture (robotics convention); `false`: downwards
    /// (image/grid convention).
    pub y_up: bool,
}

impl ContinuousScene {
    /// Checks that bounds and obstacles are finite and well formed.
    ///
    /// # Errors
    /// [`VizError::NonFinite`] for a NaN/infinite coordinate, [`VizError::InvalidInput`] for
    /// empty bounds, a negative radius, an inverted rectangle or a polygon with fewer than 3 vertices.
    ///
    /// # Examples
    /// ```
    /// use pp_viz::ContinuousScene;
    /// let scene = ContinuousScene { min: (0.0, 0.0), max: (0.0, 1.0), obstacles: vec![], y_up: true };
    /// assert!(scene.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<()> {
        check_point("ContinuousScene::min", self.min)?;
        check_point("ContinuousScene::max", self.max)?;
        if self.max.0 <= self.min.0 || self.max.1 <= self.min.1 {
            return Err(VizError::InvalidInput {
                what: "ContinuousScene bounds",
                detail: format!("min {:?} must be below max {:?} on both axes", self.min, self.max),
            });
        }
        for obstacle in &self.obstacles {
            match obstacle {
                Obstacle::Rect { min, max } => {
                    check_point("Obstacle::Rect", *min)?;
                    check_point("Obstacle::Rect", *max)?;
                    if max.0 < min.0 || max.1 < min.1 {
                        return Err(VizError::InvalidInput {
                            what: "Obstacle::Rect",
                            detail: format!("min {min:?} above max {max:?}"),
                        });
                    }
                }
                Obstacle::Circle { centre, radius } => {
                    check_point("Obstacle::Circle", *centre)?;
                    check_finite("Obstacle::Circle radius", *radius)?;
                    if *radius < 0.0 {
                        return Err(VizError::InvalidInput {
                            what: "Obstacle::Circle",
                            detail: format!("negative radius {radius}"),
                        });
                    }
                }
                Obstacle::Polygon(points) => {
                    if points.len() < 3 {
                        return Err(VizError::InvalidInput {
                            what: "Obstacle::Polygon",
                            detail: format!("{} vertices, need at least 3", points.len()),
                        });
                    }
                    for p in points {
                        check_point("Obstacle::Polygon", *p)?;
                    }
                }
            }
        }
        Ok(())
    }
}

/// Either kind of scene; renderers take this so a caller can treat grid and continuous runs alike.
///
/// # Examples
/// ```
/// use pp_viz::{GridScene, Scene};
/// let scene: Scene = GridScene::from_ascii("..").unwrap().into();
/// assert!(matches!(scene, Scene::Grid(_)));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum Scene {
    /// An occupancy grid.
    Grid(GridScene),
    /// A continuous world with shape obstacles.
    Continuous(ContinuousScene),
}

impl From<GridScene> for Scene {
    fn from(scene: GridScene) -> Self {
        Scene::Grid(scene)
    }
}

impl From<ContinuousScene> for Scene {
    fn from(scene: ContinuousScene) -> Self {
        Scene::Continuous(scene)
    }
}

impl Scene {
    /// Validates the inner scene (see [`GridScene::validate`], [`ContinuousScene::validate`]).
    ///
    /// # Errors
    /// As the inner `validate`.
    ///
    /// # Examples
    /// ```
    /// use pp_viz::{GridScene, Scene};
    /// assert!(Scene::from(GridScene::from_ascii(".#").unwrap()).validate().is_ok());
    /// ```
    pub fn validate(&self) -> Result<()> {
        match self {
            Scene::Grid(g) => g.validate(),
            Scene::Continuous(c) => c.validate(),
        }
    }
}

/// An arrow (for potential fields): drawn from `at` to `at + vector`, world units.
///
/// # Examples
/// ```
/// use pp_viz::Arrow;
/// let a = Arrow { at: (1.0, 1.0), vector: (0.5, 0.0) };
/// assert_eq!(a.at.0 + a.vector.0, 1.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrow {
    /// Tail position.
    pub at: Point,
    /// Direction and length (scale it before passing; drawn as given).
    pub vector: Point,
}

/// What a planner run produced, to draw over a scene. Every field is optional (empty/`None` by default).
///
/// # Examples
/// ```
/// use pp_viz::Overlay;
/// let overlay = Overlay { title: "A*".into(), explored: vec![0, 1], ..Overlay::default() };
/// assert!(overlay.path.is_empty());
///
/// // An arm drawn at two poses: one polyline per pose in the SVG's `poses` group.
/// use pp_viz::{ContinuousScene, SvgOptions};
/// let scene = ContinuousScene { min: (-2.0, -2.0), max: (2.0, 2.0), obstacles: vec![], y_up: true }.into();
/// let arm = Overlay { poses: vec![vec![(0.0, 0.0), (1.0, 0.0)], vec![(0.0, 0.0), (0.0, 1.0)]], ..Overlay::default() };
/// let svg = pp_viz::render_svg(&scene, &arm, &SvgOptions::default()).unwrap();
/// assert_eq!(svg.split("<g id=\"poses\">").nth(1).unwrap().split("</g>").next().unwrap().matches("<polyline").count(), 2);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Overlay {
    /// Title drawn above the picture (plain text; escaped on output). Empty: no title band.
    pub title: String,
    /// Grid scenes only: cell indices (row-major) in expansion order; repeats allowed (the first
    /// expansion sets the colour). Must be empty for continuous scenes.
    pub explored: Vec<u32>,
    /// Final path as a polyline (cell centres at `x + 0.5` on grids).
    pub path: Vec<Point>,
    /// Start marker.
    pub start: Option<Point>,
    /// Goal marker.
    pub goal: Option<Point>,
    /// Tree edges (parent, child) in insertion order, for sampling planners.
    pub tree_edges: Vec<(Point, Point)>,
    /// Arrows, for potential fields.
    pub arrows: Vec<Arrow>,
    /// The trajectory a robot actually drove (reactive / replanning runs), drawn dashed.
    pub trajectory: Vec<Point>,
    /// The robot's body at poses along its path, one polyline per pose (a planar arm's
    /// joints from base to tip), drawn thin, light to dark from the first pose to the last.
    pub poses: Vec<Vec<Point>>,
}

impl Overlay {
    /// Checks the overlay against a scene: explored indices in range (grid) or absent
    /// (continuous), every coordinate finite.
    ///
    /// # Errors
    /// [`VizError::IndexOutOfRange`], [`VizError::InvalidInput`], [`VizError::NonFinite`].
    ///
    /// # Examples
    /// ```
    /// use pp_viz::{GridScene, Overlay, Scene};
    /// let scene = Scene::from(GridScene::from_ascii("..").unwrap());
    /// let bad = Overlay { explored: vec![2], ..Overlay::default() };
    /// assert!(bad.validate(&scene).is_err());
    /// ```
    pub fn validate(&self, scene: &Scene) -> Result<()> {
        match scene {
            Scene::Grid(g) => check_cells("Overlay::explored", &self.explored, g.n_cells())?,
            Scene::Continuous(_) => {
                if !self.explored.is_empty() {
                    return Err(VizError::InvalidInput {
                        what: "Overlay::explored",
                        detail: format!("{} cell indices given for a continuous scene", self.explored.len()),
                    });
                }
            }
        }
        check_points("Overlay::path", &self.path)?;
        check_points("Overlay::trajectory", &self.trajectory)?;
        for pose in &self.poses {
            check_points("Overlay::poses", pose)?;
        }
        if let Some(p) = self.start {
            check_point("Overlay::start", p)?;
        }
        if let Some(p) = self.goal {
            check_point("Overlay::goal", p)?;
        }
        for (a, b) in &self.tree_edges {
            check_point("Overlay::tree_edges", *a)?;
            check_point("Overlay::tree_edges", *b)?;
        }
        for arrow in &self.arrows {
            check_point("Overlay::arrows", arrow.at)?;
            check_point("Overlay::arrows", arrow.vector)?;
        }
        Ok(())
    }
}

/// The three strokes of an arrow (shaft and two head strokes of 30% of its length), or none
/// for a zero vector.
pub(crate) fn arrow_strokes(arrow: &Arrow) -> Option<[(Point, Point); 3]> {
    let (vx, vy) = arrow.vector;
    let len = vx.hypot(vy);
    if len == 0.0 {
        return None;
    }
    let tip = (arrow.at.0 + vx, arrow.at.1 + vy);
    let head = 0.3 * len;
    let (ux, uy) = (vx / len, vy / len);
    let (c, s) = (0.4_f64.cos(), 0.4_f64.sin()); // about 23 degrees either side
    let left = (tip.0 - head * (ux * c - uy * s), tip.1 - head * (uy * c + ux * s));
    let right = (tip.0 - head * (ux * c + uy * s), tip.1 - head * (uy * c - ux * s));
    Some([(arrow.at, tip), (left, tip), (right, tip)])
}

pub(crate) fn check_finite(what: &'static str, value: f64) -> Result<()> {
    if value.is_finite() { Ok(()) } else { Err(VizError::NonFinite { what, value }) }
}

pub(crate) fn check_point(what: &'static str, p: Point) -> Result<()> {
    check_finite(what, p.0)?;
    check_finite(what, p.1)
}

pub(crate) fn check_points(what: &'static str, points: &[Point]) -> Result<()> {
    points.iter().try_for_each(|p| check_point(what, *p))
}

pub(crate) fn check_cells(what: &'static str, cells: &[u32], n_cells: usize) -> Result<()> {
    match cells.iter().find(|&&c| c as usize >= n_cells) {
        Some(&bad) => Err(VizError::IndexOutOfRange { what, index: u64::from(bad), len: n_cells as u64 }),
        None => Ok(()),
    }
}
