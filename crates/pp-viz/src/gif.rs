//! Animated GIFs: exploration in order, side-by-side runs, growing trees and robot trajectories.
//!
//! The model is a list of [`Frame`]s, each a list of [`DrawOp`]s painted in palette [`Ink`]s
//! over the scene's base picture ([`Frame::reset`]) or over the previous frame. Builders turn
//! run data into frames ([`exploration_frames`], [`tree_frames`], [`trajectory_frames`]);
//! [`encode_gif`] and [`encode_gif_side_by_side`] turn frames into GIF bytes.
//!
//! Encoding is fast because the palette is indexed (no quantisation), every frame after the
//! first stores only the bounding box of the pixels that changed (unchanged pixels
//! transparent), and a 16-colour LZW encoder does one table lookup per pixel.

use std::borrow::Cow;

use crate::error::{Result, VizError};
use crate::lzw;
use crate::scene::{
    ContinuousScene, GridScene, Obstacle, Overlay, Point, Scene, arrow_strokes, check_cells, check_point, check_points,
};
use crate::style;

/// Palette colours of the GIF renderer (the discriminant is the palette index).
///
/// # Examples
/// ```
/// use pp_viz::Ink;
/// assert_eq!(Ink::Free as u8, 0);
/// assert_eq!(Ink::Wall.rgb(), (34, 34, 34));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Ink {
    /// Free space (white).
    Free = 0,
    /// Obstacles (near black).
    Wall = 1,
    /// Expanded cells (light blue).
    Explored = 2,
    /// Most recently expanded cells (dark blue).
    Frontier = 3,
    /// The final or current path (orange).
    Path = 4,
    /// Start marker (green).
    Start = 5,
    /// Goal marker (red).
    Goal = 6,
    /// Tree edges of sampling planners (purple).
    Tree = 7,
    /// The robot (magenta).
    Robot = 8,
    /// Obstacles the robot does not know yet (light grey).
    HiddenWall = 9,
    /// The trajectory driven so far (brown).
    Trajectory = 10,
    /// Arrows (grey).
    Arrow = 11,
    /// Gaps between side-by-side panels (mid grey).
    Separator = 12,
    /// Unknown space, cells of [`GridScene::unknown`] (warm grey `#beb496`).
    Unknown = 13,
}

const INKS: [Ink; 14] = [
    Ink::Free,
    Ink::Wall,
    Ink::Explored,
    Ink::Frontier,
    Ink::Path,
    Ink::Start,
    Ink::Goal,
    Ink::Tree,
    Ink::Robot,
    Ink::HiddenWall,
    Ink::Trajectory,
    Ink::Arrow,
    Ink::Separator,
    Ink::Unknown,
];

/// Palette index used for "unchanged" pixels in delta frames.
const TRANSPARENT: u8 = 15;
/// Palette indices for anti-aliased text edges (light and dark grey); text cores use `Ink::Wall`.
const TEXT_LIGHT: u8 = Ink::HiddenWall as u8;
const TEXT_DARK: u8 = 14;

impl Ink {
    /// The colour as `(r, g, b)`.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(pp_viz::Ink::Free.rgb(), (255, 255, 255));
    /// ```
    pub fn rgb(self) -> (u8, u8, u8) {
        match self {
            Ink::Free => style::FREE,
            Ink::Wall => style::WALL,
            Ink::Explored => style::EXPLORED,
            Ink::Frontier => style::FRONTIER,
            Ink::Path => style::PATH,
            Ink::Start => style::START,
            Ink::Goal => style::GOAL,
            Ink::Tree => style::TREE,
            Ink::Robot => style::ROBOT,
            Ink::HiddenWall => style::HIDDEN_WALL,
            Ink::Trajectory => style::TRAJECTORY,
            Ink::Arrow => style::ARROW,
            Ink::Separator => style::SEPARATOR,
            Ink::Unknown => style::UNKNOWN,
        }
    }
}

fn palette() -> Vec<u8> {
    let mut p = vec![0u8; 16 * 3];
    for ink in INKS {
        let (r, g, b) = ink.rgb();
        let i = ink as usize * 3;
        p[i..i + 3].copy_from_slice(&[r, g, b]);
    }
    p[usize::from(TEXT_DARK) * 3..usize::from(TEXT_DARK) * 3 + 3].copy_from_slice(&[100, 100, 100]);
    p
}

/// One drawing operation of a [`Frame`], in scene coordinates.
///
/// # Examples
/// ```
/// use pp_viz::{DrawOp, Ink};
/// let op = DrawOp::Disc { centre: (0.5, 0.5), radius_px: 3, ink: Ink::Start };
/// assert!(matches!(op, DrawOp::Disc { radius_px: 3, .. }));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum DrawOp {
    /// Fills grid cells (row-major indices); grid scenes only.
    Cells {
        /// Cell indices, each `< width * height`.
        cells: Vec<u32>,
        /// Colour.
        ink: Ink,
    },
    /// A polyline through `points` (a single point draws a dot).
    Polyline {
        /// Vertices in order.
        points: Vec<Point>,
        /// Line width in pixels (at least 1).
        width_px: u32,
        /// Colour.
        ink: Ink,
    },
    /// Independent line segments, 1 pixel wide.
    Segments {
        /// Segment end points.
        segments: Vec<(Point, Point)>,
        /// Colour.
        ink: Ink,
    },
    /// A filled disc whose radius is given in pixels (a marker).
    Disc {
        /// Centre.
        centre: Point,
        /// Radius in pixels.
        radius_px: u32,
        /// Colour.
        ink: Ink,
    },
    /// A filled obstacle shape in world units.
    Shape {
        /// The shape.
        obstacle: Obstacle,
        /// Colour.
        ink: Ink,
    },
}

/// One animation frame.
///
/// # Examples
/// ```
/// use pp_viz::{DrawOp, Frame, Ink};
/// let frame = Frame { reset: false, ops: vec![DrawOp::Cells { cells: vec![0], ink: Ink::Explored }], delay_cs: 4 };
/// assert_eq!(frame.ops.len(), 1);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// `true`: start from the scene's base picture; `false`: draw over the previous frame
    /// (the first frame always starts from the base picture).
    pub reset: bool,
    /// Operations, painted in order.
    pub ops: Vec<DrawOp>,
    /// How long the frame shows, in 1/100 s.
    pub delay_cs: u16,
}

/// Options for the GIF builders and encoders. Defaults: 750 px, 60 frames, 4 cs per frame,
/// 300 cs on the final frame, walls shown, no titles.
///
/// # Examples
/// ```
/// let opts = pp_viz::GifOptions::default();
/// assert_eq!((opts.max_side_px, opts.frames), (750, 60));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GifOptions {
    /// Upper bound on the longer side of the panels in pixels (a title band adds `title_px`
    /// to the height, and a grid with [`GridScene::metres_per_cell`] a 20 px scale-bar band
    /// below the panels). Grid cells are scaled by the largest whole factor that fits (at least 1,
    /// so a map wider than this gives 1 px per cell). Default 750.
    pub max_side_px: u32,
    /// Most frames a builder emits before the final one (at least 1). Default 60.
    pub frames: u32,
    /// Delay of each frame, 1/100 s. Default 4.
    pub delay_cs: u16,
    /// Delay of the final frame (the path), 1/100 s. Default 300.
    pub final_delay_cs: u16,
    /// Draw the scene's obstacles as [`Ink::HiddenWall`] in the base picture (for replanning
    /// runs whose frames paint the known obstacles). Default `false`.
    pub hide_walls: bool,
    /// Width in pixels of the gap between side-by-side panels. Default 4.
    pub gap_px: u32,
    /// Panel titles (one per panel, left to right), drawn in a band of `title_px` above the
    /// panels (DejaVu Sans, clipped to the panel width). Empty (default): the exploration
    /// helpers use the overlays' titles, if any; no band when every title is empty.
    pub titles: Vec<String>,
    /// Height in pixels of the title band (text about 70% of it). Default 18.
    pub title_px: u32,
}

impl Default for GifOptions {
    fn default() -> Self {
        Self {
            max_side_px: 750,
            frames: 60,
            delay_cs: 4,
            final_delay_cs: 300,
            hide_walls: false,
            gap_px: 4,
            titles: Vec::new(),
            title_px: 18,
        }
    }
}

impl GifOptions {
    fn validate(&self) -> Result<()> {
        if self.max_side_px == 0 {
            return Err(VizError::InvalidInput { what: "GifOptions::max_side_px", detail: "0 pixels".into() });
        }
        if self.frames == 0 {
            return Err(VizError::InvalidInput { what: "GifOptions::frames", detail: "0 frames".into() });
        }
        Ok(())
    }
}

/// Expansions per frame so that `n_expansions` fit into at most `frames` frames (at least 1).
///
/// # Examples
/// ```
/// assert_eq!(pp_viz::chunk_size(1000, 60), 17);
/// assert_eq!(pp_viz::chunk_size(0, 60), 1);
/// ```
pub fn chunk_size(n_expansions: usize, frames: u32) -> usize {
    n_expansions.div_ceil(frames.max(1) as usize).max(1)
}

/// Marker radius and path width in pixels for a given pixel-per-unit scale.
fn marker_px(scale: f64) -> (u32, u32) {
    let radius = (scale * 0.6).round().clamp(4.0, 10.0) as u32;
    let width = (scale * 0.5).round().clamp(2.0, 4.0) as u32;
    (radius, width)
}

fn markers(ops: &mut Vec<DrawOp>, overlay: &Overlay, radius_px: u32) {
    if let Some(p) = overlay.start {
        ops.push(DrawOp::Disc { centre: p, radius_px, ink: Ink::Start });
    }
    if let Some(p) = overlay.goal {
        ops.push(DrawOp::Disc { centre: p, radius_px, ink: Ink::Goal });
    }
}

fn final_frame(overlay: &Overlay, scale: f64, opts: &GifOptions, mut ops: Vec<DrawOp>) -> Frame {
    let (radius, width) = marker_px(scale);
    let arrows: Vec<(Point, Point)> = overlay.arrows.iter().filter_map(arrow_strokes).flatten().collect();
    if !arrows.is_empty() {
        ops.push(DrawOp::Segments { segments: arrows, ink: Ink::Arrow });
    }
    if !overlay.trajectory.is_empty() {
        ops.push(DrawOp::Polyline { points: overlay.trajectory.clone(), width_px: 1, ink: Ink::Trajectory });
    }
    if !overlay.path.is_empty() {
        ops.push(DrawOp::Polyline { points: overlay.path.clone(), width_px: width, ink: Ink::Path });
    }
    markers(&mut ops, overlay, radius);
    Frame { reset: false, ops, delay_cs: opts.final_delay_cs }
}

/// Frames of a grid search flooding the map: frame `i` paints expansions
/// `i*chunk .. (i+1)*chunk` as [`Ink::Frontier`] and the previous chunk as [`Ink::Explored`];
/// a final frame shows everything explored, the arrows, trajectory, path and markers, held for
/// `final_delay_cs`. `chunk` is `chunk_size(overlay.explored.len(), opts.frames)` unless
/// given (side-by-side runs share one). Returns `ceil(n / chunk) + 1` frames (2 when nothing
/// was explored).
///
/// # Errors
/// Invalid scene, overlay or options (see [`Overlay::validate`]); `chunk == Some(0)`.
///
/// # Examples
/// ```
/// use pp_viz::{GifOptions, GridScene, Overlay, exploration_frames};
/// let scene = GridScene::from_ascii("....\n....").unwrap();
/// let overlay = Overlay { explored: (0..8).collect(), ..Overlay::default() };
/// let opts = GifOptions { frames: 4, ..GifOptions::default() };
/// let frames = exploration_frames(&scene, &overlay, None, &opts).unwrap();
/// assert_eq!(frames.len(), 4 + 1);
/// ```
pub fn exploration_frames(
    scene: &GridScene,
    overlay: &Overlay,
    chunk: Option<usize>,
    opts: &GifOptions,
) -> Result<Vec<Frame>> {
    opts.validate()?;
    scene.validate()?;
    check_cells("Overlay::explored", &overlay.explored, scene.n_cells())?;
    check_points("Overlay::path", &overlay.path)?;
    let chunk = match chunk {
        Some(0) => return Err(VizError::InvalidInput { what: "chunk", detail: "0 expansions per frame".into() }),
        Some(c) => c,
        None => chunk_size(overlay.explored.len(), opts.frames),
    };
    let scale = f64::from(grid_cell_px(&[(scene.width, scene.height)], opts));
    let (radius, _) = marker_px(scale);
    let mut frames = Vec::new();
    let mut previous: &[u32] = &[];
    for part in overlay.explored.chunks(chunk) {
        let mut ops = vec![
            DrawOp::Cells { cells: previous.to_vec(), ink: Ink::Explored },
            DrawOp::Cells { cells: part.to_vec(), ink: Ink::Frontier },
        ];
        markers(&mut ops, overlay, radius);
        frames.push(Frame { reset: false, ops, delay_cs: opts.delay_cs });
        previous = part;
    }
    if frames.is_empty() {
        let mut ops = Vec::new();
        markers(&mut ops, overlay, radius);
        frames.push(Frame { reset: false, ops, delay_cs: opts.delay_cs });
    }
    let ops = vec![DrawOp::Cells { cells: previous.to_vec(), ink: Ink::Explored }];
    frames.push(final_frame(overlay, scale, opts, ops));
    Ok(frames)
}

/// Frames of a sampling tree growing: each frame adds the next chunk of
/// `overlay.tree_edges` (at most `opts.frames` frames), then a final frame shows the arrows,
/// trajectory, path and markers. Works on grid and continuous scenes. Returns `ceil(n / chunk) + 1` frames
/// (2 for an empty tree).
///
/// # Errors
/// Invalid scene, overlay or options.
///
/// # Examples
/// ```
/// use pp_viz::{ContinuousScene, GifOptions, Overlay, tree_frames};
/// let scene = ContinuousScene { min: (0.0, 0.0), max: (1.0, 1.0), obstacles: vec![], y_up: true };
/// let edges: Vec<_> = (0..10).map(|i| ((0.0, 0.0), (0.1 * i as f64, 0.5))).collect();
/// let overlay = Overlay { tree_edges: edges, ..Overlay::default() };
/// let frames = tree_frames(&scene.into(), &overlay, &GifOptions { frames: 5, ..GifOptions::default() }).unwrap();
/// assert_eq!(frames.len(), 6);
/// ```
pub fn tree_frames(scene: &Scene, overlay: &Overlay, opts: &GifOptions) -> Result<Vec<Frame>> {
    opts.validate()?;
    scene.validate()?;
    overlay.validate(scene)?;
    let scale = scene_scale(scene, opts);
    let (radius, _) = marker_px(scale);
    let chunk = chunk_size(overlay.tree_edges.len(), opts.frames);
    let mut frames = Vec::new();
    for part in overlay.tree_edges.chunks(chunk) {
        let mut ops = vec![DrawOp::Segments { segments: part.to_vec(), ink: Ink::Tree }];
        markers(&mut ops, overlay, radius);
        frames.push(Frame { reset: false, ops, delay_cs: opts.delay_cs });
    }
    if frames.is_empty() {
        let mut ops = Vec::new();
        markers(&mut ops, overlay, radius);
        frames.push(Frame { reset: false, ops, delay_cs: opts.delay_cs });
    }
    frames.push(final_frame(overlay, scale, opts, Vec::new()));
    Ok(frames)
}

/// Tree-growth animation of one sampling run: [`tree_frames`] then [`encode_gif`], with the
/// overlay's title as the panel title (unless `opts.titles` is set).
///
/// # Errors
/// As the two functions.
///
/// # Examples
/// ```
/// use pp_viz::{ContinuousScene, GifOptions, Overlay, tree_gif};
/// let scene = ContinuousScene { min: (0.0, 0.0), max: (4.0, 2.0), obstacles: vec![], y_up: true };
/// let overlay = Overlay {
///     title: "RRT".into(),
///     tree_edges: vec![((0.5, 0.5), (1.5, 1.0)), ((1.5, 1.0), (3.5, 1.5))],
///     path: vec![(0.5, 0.5), (1.5, 1.0), (3.5, 1.5)],
///     ..Overlay::default()
/// };
/// let bytes = tree_gif(&scene.into(), &overlay, &GifOptions { max_side_px: 200, ..GifOptions::default() }).unwrap();
/// let decoder = gif::DecodeOptions::new().read_info(&bytes[..]).unwrap();
/// assert_eq!((decoder.width(), decoder.height()), (200, 100 + 18));
/// ```
pub fn tree_gif(scene: &Scene, overlay: &Overlay, opts: &GifOptions) -> Result<Vec<u8>> {
    let frames = tree_frames(scene, overlay, opts)?;
    let opts = with_titles(opts, [overlay]);
    encode_gif(scene, &frames, &opts)
}

/// Frames of a path being drawn from start to goal: frame `i` of `n` (at most `opts.frames`,
/// at most one per path vertex) shows the path up to its `i / n`-th vertex over the tree
/// edges, if any, and the markers; a final frame shows the whole path, held for
/// `final_delay_cs`. For runs whose exploration is not drawn (3D projections): the path
/// growing. Returns `min(frames, vertices) + 1` frames (2 for a path of one vertex or none).
///
/// # Errors
/// Invalid scene, overlay or options.
///
/// # Examples
/// ```
/// use pp_viz::{ContinuousScene, GifOptions, Overlay, path_frames};
/// let scene = ContinuousScene { min: (0.0, 0.0), max: (4.0, 4.0), obstacles: vec![], y_up: true };
/// let overlay = Overlay { path: (0..10).map(|i| (0.4 * i as f64, 1.0)).collect(), ..Overlay::default() };
/// let frames = path_frames(&scene.into(), &overlay, &GifOptions { frames: 4, ..GifOptions::default() }).unwrap();
/// assert_eq!(frames.len(), 4 + 1);
/// ```
pub fn path_frames(scene: &Scene, overlay: &Overlay, opts: &GifOptions) -> Result<Vec<Frame>> {
    opts.validate()?;
    scene.validate()?;
    overlay.validate(scene)?;
    let scale = scene_scale(scene, opts);
    let (radius, width) = marker_px(scale);
    let n = overlay.path.len();
    let steps = n.min(opts.frames as usize).max(1);
    let mut frames = Vec::with_capacity(steps + 1);
    for k in 1..=steps {
        let mut ops = Vec::new();
        if !overlay.tree_edges.is_empty() {
            ops.push(DrawOp::Segments { segments: overlay.tree_edges.clone(), ink: Ink::Tree });
        }
        let upto = (k * n).div_ceil(steps);
        if 0 < upto {
            ops.push(DrawOp::Polyline { points: overlay.path[..upto].to_vec(), width_px: width, ink: Ink::Path });
        }
        markers(&mut ops, overlay, radius);
        frames.push(Frame { reset: true, ops, delay_cs: opts.delay_cs });
    }
    let mut ops = Vec::new();
    if !overlay.tree_edges.is_empty() {
        ops.push(DrawOp::Segments { segments: overlay.tree_edges.clone(), ink: Ink::Tree });
    }
    let mut last = final_frame(overlay, scale, opts, ops);
    last.reset = true;
    frames.push(last);
    Ok(frames)
}

/// Path-growing animation of one run: [`path_frames`] then [`encode_gif`], with the
/// overlay's title as the panel title (unless `opts.titles` is set).
///
/// # Errors
/// As the two functions.
///
/// # Examples
/// ```
/// use pp_viz::{ContinuousScene, GifOptions, Overlay, path_gif};
/// let scene = ContinuousScene { min: (0.0, 0.0), max: (4.0, 2.0), obstacles: vec![], y_up: true };
/// let overlay = Overlay { path: vec![(0.5, 0.5), (1.5, 1.0), (3.5, 1.5)], ..Overlay::default() };
/// let bytes = path_gif(&scene.into(), &overlay, &GifOptions { max_side_px: 200, ..GifOptions::default() }).unwrap();
/// assert_eq!(&bytes[..6], b"GIF89a");
/// ```
pub fn path_gif(scene: &Scene, overlay: &Overlay, opts: &GifOptions) -> Result<Vec<u8>> {
    let frames = path_frames(scene, overlay, opts)?;
    let opts = with_titles(opts, [overlay]);
    encode_gif(scene, &frames, &opts)
}

/// Frames of a robot's body moving along its path (a planar arm, a car's footprint): frame
/// `k` redraws the base, the tree edges and the path, the bodies of the poses before it
/// faintly (as [`Ink::Trajectory`], every pose shown so far) and pose `k` as [`Ink::Robot`],
/// and the markers. `overlay.poses` are the bodies in order (each a polyline); more than
/// `opts.frames` are subsampled evenly, the first and the last always kept; the last frame
/// is held for `final_delay_cs`. Returns `min(poses, frames)` frames.
///
/// # Errors
/// Invalid scene, overlay or options; no poses.
///
/// # Examples
/// ```
/// use pp_viz::{ContinuousScene, GifOptions, Overlay, pose_frames};
/// let scene = ContinuousScene { min: (-2.0, -2.0), max: (2.0, 2.0), obstacles: vec![], y_up: true };
/// let arm = |a: f64| vec![(0.0, 0.0), (a.cos(), a.sin())];
/// let overlay = Overlay { poses: (0..30).map(|i| arm(0.1 * f64::from(i))).collect(), ..Overlay::default() };
/// let frames = pose_frames(&scene.into(), &overlay, &GifOptions { frames: 10, ..GifOptions::default() }).unwrap();
/// assert_eq!(frames.len(), 10);
/// assert!(frames.iter().all(|f| f.reset));
/// ```
pub fn pose_frames(scene: &Scene, overlay: &Overlay, opts: &GifOptions) -> Result<Vec<Frame>> {
    opts.validate()?;
    scene.validate()?;
    overlay.validate(scene)?;
    let n = overlay.poses.len();
    if n == 0 {
        return Err(VizError::InvalidInput { what: "Overlay::poses", detail: "no poses to animate".into() });
    }
    let scale = scene_scale(scene, opts);
    let (radius, width) = marker_px(scale);
    let n_frames = n.min(opts.frames as usize);
    let picks: Vec<usize> =
        if n_frames <= 1 { vec![n - 1] } else { (0..n_frames).map(|i| i * (n - 1) / (n_frames - 1)).collect() };
    let mut frames = Vec::with_capacity(picks.len());
    for (k, &i) in picks.iter().enumerate() {
        let mut ops = Vec::new();
        if !overlay.tree_edges.is_empty() {
            ops.push(DrawOp::Segments { segments: overlay.tree_edges.clone(), ink: Ink::Tree });
        }
        if !overlay.path.is_empty() {
            ops.push(DrawOp::Polyline { points: overlay.path.clone(), width_px: width, ink: Ink::Path });
        }
        for &j in &picks[..k] {
            ops.push(DrawOp::Polyline { points: overlay.poses[j].clone(), width_px: 1, ink: Ink::Trajectory });
        }
        ops.push(DrawOp::Polyline { points: overlay.poses[i].clone(), width_px: width, ink: Ink::Robot });
        markers(&mut ops, overlay, radius);
        let delay_cs = if k + 1 == picks.len() { opts.final_delay_cs } else { opts.delay_cs };
        frames.push(Frame { reset: true, ops, delay_cs });
    }
    Ok(frames)
}

/// The robot moving along its path: [`pose_frames`] then [`encode_gif`], with the overlay's
/// title as the panel title (unless `opts.titles` is set).
///
/// # Errors
/// As the two functions.
///
/// # Examples
/// ```
/// use pp_viz::{ContinuousScene, GifOptions, Overlay, pose_gif};
/// let scene = ContinuousScene { min: (0.0, 0.0), max: (4.0, 2.0), obstacles: vec![], y_up: true };
/// let square = |x: f64| vec![(x, 0.5), (x + 1.0, 0.5), (x + 1.0, 1.5), (x, 1.5), (x, 0.5)];
/// let overlay = Overlay { poses: vec![square(0.0), square(1.0), square(2.5)], ..Overlay::default() };
/// let bytes = pose_gif(&scene.into(), &overlay, &GifOptions { max_side_px: 200, ..GifOptions::default() }).unwrap();
/// let mut decoder = gif::DecodeOptions::new().read_info(&bytes[..]).unwrap();
/// let mut n = 0;
/// while decoder.read_next_frame().unwrap().is_some() { n += 1; }
/// assert_eq!(n, 3);
/// ```
pub fn pose_gif(scene: &Scene, overlay: &Overlay, opts: &GifOptions) -> Result<Vec<u8>> {
    let frames = pose_frames(scene, overlay, opts)?;
    let opts = with_titles(opts, [overlay]);
    encode_gif(scene, &frames, &opts)
}

/// One step of a robot run (dynamic replanning or a reactive controller).
///
/// # Examples
/// ```
/// use pp_viz::TrajectoryStep;
/// let step = TrajectoryStep { robot: (1.5, 0.5), plan: vec![(1.5, 0.5), (3.5, 0.5)], ..TrajectoryStep::default() };
/// assert!(step.known_cells.is_empty());
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrajectoryStep {
    /// Robot position.
    pub robot: Point,
    /// Grid scenes: every blocked cell the robot knows at this step (not only new ones).
    pub known_cells: Vec<u32>,
    /// Continuous scenes: every obstacle the robot knows at this step.
    pub known_obstacles: Vec<Obstacle>,
    /// The plan the robot currently follows (may be empty).
    pub plan: Vec<Point>,
}

/// Frames of a robot run: each frame redraws the base (use `opts.hide_walls = true` to show
/// unknown obstacles greyed), the known obstacles, the trajectory so far, the current plan,
/// the goal and the robot. Long runs are subsampled evenly to at most `opts.frames` frames
/// (the last step always included, held for `final_delay_cs`).
///
/// # Errors
/// Invalid scene or options, a cell index out of range, known cells on a continuous scene,
/// non-finite coordinates, or no steps at all.
///
/// # Examples
/// ```
/// use pp_viz::{GifOptions, GridScene, TrajectoryStep, trajectory_frames};
/// let scene = GridScene::from_ascii("....\n.#..").unwrap().into();
/// let steps: Vec<_> = (0..4)
///     .map(|x| TrajectoryStep { robot: (x as f64 + 0.5, 0.5), known_cells: vec![5], ..Default::default() })
///     .collect();
/// let frames = trajectory_frames(&scene, &steps, Some((3.5, 0.5)), &GifOptions::default()).unwrap();
/// assert_eq!(frames.len(), 4);
/// assert!(frames.iter().all(|f| f.reset));
/// ```
pub fn trajectory_frames(
    scene: &Scene,
    steps: &[TrajectoryStep],
    goal: Option<Point>,
    opts: &GifOptions,
) -> Result<Vec<Frame>> {
    opts.validate()?;
    scene.validate()?;
    if steps.is_empty() {
        return Err(VizError::InvalidInput { what: "trajectory steps", detail: "no steps".into() });
    }
    for step in steps {
        check_point("TrajectoryStep::robot", step.robot)?;
        check_points("TrajectoryStep::plan", &step.plan)?;
        match scene {
            Scene::Grid(g) => check_cells("TrajectoryStep::known_cells", &step.known_cells, g.n_cells())?,
            Scene::Continuous(_) if !step.known_cells.is_empty() => {
                return Err(VizError::InvalidInput {
                    what: "TrajectoryStep::known_cells",
                    detail: "cell indices given for a continuous scene".into(),
                });
            }
            Scene::Continuous(_) => {}
        }
    }
    if let Some(g) = goal {
        check_point("goal", g)?;
    }
    let scale = scene_scale(scene, opts);
    let (radius, width) = marker_px(scale);
    let n = steps.len();
    let n_frames = n.min(opts.frames as usize);
    let picks: Vec<usize> =
        if n_frames <= 1 { vec![n - 1] } else { (0..n_frames).map(|i| i * (n - 1) / (n_frames - 1)).collect() };
    let positions: Vec<Point> = steps.iter().map(|s| s.robot).collect();
    let mut frames = Vec::with_capacity(picks.len());
    for (k, &i) in picks.iter().enumerate() {
        let step = &steps[i];
        let mut ops = Vec::new();
        if !step.known_cells.is_empty() {
            ops.push(DrawOp::Cells { cells: step.known_cells.clone(), ink: Ink::Wall });
        }
        for obstacle in &step.known_obstacles {
            ops.push(DrawOp::Shape { obstacle: obstacle.clone(), ink: Ink::Wall });
        }
        ops.push(DrawOp::Polyline { points: positions[..=i].to_vec(), width_px: 1, ink: Ink::Trajectory });
        if !step.plan.is_empty() {
            ops.push(DrawOp::Polyline { points: step.plan.clone(), width_px: width, ink: Ink::Path });
        }
        if let Some(g) = goal {
            ops.push(DrawOp::Disc { centre: g, radius_px: radius, ink: Ink::Goal });
        }
        ops.push(DrawOp::Disc { centre: step.robot, radius_px: radius, ink: Ink::Robot });
        let delay_cs = if k + 1 == picks.len() { opts.final_delay_cs } else { opts.delay_cs };
        frames.push(Frame { reset: true, ops, delay_cs });
    }
    Ok(frames)
}

/// Exploration animation of one grid run: [`exploration_frames`] then [`encode_gif`].
///
/// # Errors
/// As the two functions.
///
/// # Examples
/// ```
/// use pp_viz::{GifOptions, GridScene, Overlay, exploration_gif};
/// let scene = GridScene::from_ascii("...\n.#.\n...").unwrap();
/// let overlay = Overlay { explored: vec![0, 1, 3, 2, 6], path: vec![(0.5, 0.5), (0.5, 2.5)], ..Overlay::default() };
/// let bytes = exploration_gif(&scene, &overlay, &GifOptions::default()).unwrap();
/// assert_eq!(&bytes[..6], b"GIF89a");
/// ```
pub fn exploration_gif(scene: &GridScene, overlay: &Overlay, opts: &GifOptions) -> Result<Vec<u8>> {
    let frames = exploration_frames(scene, overlay, None, opts)?;
    let opts = with_titles(opts, [overlay]);
    encode_gif(&Scene::Grid(scene.clone()), &frames, &opts)
}

/// Side-by-side exploration animation: the runs are laid left to right in one GIF and advance
/// by the same number of expansions per frame (`chunk_size` of the longest run), so a run that
/// expands fewer cells finishes (and shows its path) earlier. Panels are not labelled: give
/// the order in the caption.
///
/// # Errors
/// As [`exploration_frames`] and [`encode_gif_side_by_side`]; no runs.
///
/// # Examples
/// ```
/// use pp_viz::{GifOptions, GridScene, Overlay, exploration_gif_side_by_side};
/// let scene = GridScene::from_ascii("....\n....").unwrap();
/// let fast = Overlay { explored: vec![0, 1], ..Overlay::default() };
/// let slow = Overlay { explored: (0..8).collect(), ..Overlay::default() };
/// let opts = GifOptions { frames: 4, ..GifOptions::default() };
/// let bytes = exploration_gif_side_by_side(&[(&scene, &fast), (&scene, &slow)], &opts).unwrap();
/// assert_eq!(&bytes[..6], b"GIF89a");
/// ```
pub fn exploration_gif_side_by_side(runs: &[(&GridScene, &Overlay)], opts: &GifOptions) -> Result<Vec<u8>> {
    opts.validate()?;
    let longest = runs.iter().map(|(_, o)| o.explored.len()).max().unwrap_or(0);
    let chunk = chunk_size(longest, opts.frames);
    let mut scenes = Vec::with_capacity(runs.len());
    let mut all_frames = Vec::with_capacity(runs.len());
    for (scene, overlay) in runs {
        all_frames.push(exploration_frames(scene, overlay, Some(chunk), opts)?);
        scenes.push(Scene::Grid((*scene).clone()));
    }
    let panels: Vec<(&Scene, &[Frame])> = scenes.iter().zip(&all_frames).map(|(s, f)| (s, f.as_slice())).collect();
    let opts = with_titles(opts, runs.iter().map(|(_, o)| *o));
    encode_gif_side_by_side(&panels, &opts)
}

/// Encodes frames over one scene into GIF bytes (infinite loop, indexed palette).
///
/// # Errors
/// Invalid scene or options, an op that does not fit the scene ([`DrawOp::Cells`] on a
/// continuous scene, an index out of range, a non-finite point), no frames, or an image
/// side above 65535 px.
///
/// # Examples
/// ```
/// use pp_viz::{DrawOp, Frame, GifOptions, GridScene, Ink, Scene, encode_gif};
/// let scene = Scene::from(GridScene::from_ascii("..\n..").unwrap());
/// let frames = vec![
///     Frame { reset: true, ops: vec![], delay_cs: 10 },
///     Frame { reset: false, ops: vec![DrawOp::Cells { cells: vec![3], ink: Ink::Explored }], delay_cs: 10 },
/// ];
/// let bytes = encode_gif(&scene, &frames, &GifOptions::default()).unwrap();
/// let decoder = gif::DecodeOptions::new().read_info(&bytes[..]).unwrap();
/// assert_eq!((decoder.width(), decoder.height()), (750, 750));
/// ```
pub fn encode_gif(scene: &Scene, frames: &[Frame], opts: &GifOptions) -> Result<Vec<u8>> {
    encode_gif_side_by_side(&[(scene, frames)], opts)
}

/// Encodes several frame lists as panels laid left to right in one GIF. Frame `k` of the
/// animation shows frame `k` of every panel; a panel with fewer frames holds its last one.
/// The delay of frame `k` is taken from the panel with the most frames. All panels share one
/// scale (whole pixels per cell on grids), so equal maps have equal sizes.
///
/// # Errors
/// As [`encode_gif`]; no panels, or a panel without frames.
///
/// # Examples
/// ```
/// use pp_viz::{Frame, GifOptions, GridScene, Scene, encode_gif_side_by_side};
/// let scene = Scene::from(GridScene::from_ascii("..\n..").unwrap());
/// let one = vec![Frame { reset: true, ops: vec![], delay_cs: 5 }];
/// let three = vec![one[0].clone(), one[0].clone(), one[0].clone()];
/// let opts = GifOptions { max_side_px: 100, gap_px: 4, ..GifOptions::default() };
/// let bytes = encode_gif_side_by_side(&[(&scene, &one), (&scene, &three)], &opts).unwrap();
/// let mut decoder = gif::DecodeOptions::new().read_info(&bytes[..]).unwrap();
/// assert_eq!(decoder.width(), 2 * 48 + 4);
/// let mut n = 0;
/// while decoder.read_next_frame().unwrap().is_some() { n += 1; }
/// assert_eq!(n, 3);
/// ```
pub fn encode_gif_side_by_side(panels: &[(&Scene, &[Frame])], opts: &GifOptions) -> Result<Vec<u8>> {
    opts.validate()?;
    if panels.is_empty() {
        return Err(VizError::InvalidInput { what: "GIF panels", detail: "no panels".into() });
    }
    for (i, (scene, frames)) in panels.iter().enumerate() {
        scene.validate()?;
        if frames.is_empty() {
            return Err(VizError::InvalidInput { what: "GIF panels", detail: format!("panel {i} has no frames") });
        }
    }
    let (layout, mut canvas) = base_canvas(panels.iter().map(|(s, _)| *s), opts)?;
    let base = canvas.px.clone();
    let n_frames = panels.iter().map(|(_, f)| f.len()).max().unwrap_or(0);
    let timing = panels.iter().max_by_key(|(_, f)| f.len()).map(|(_, f)| *f).unwrap_or(&[]);
    let (w16, h16) = (layout.width as u16, layout.height as u16);
    let mut bytes = Vec::new();
    let palette = palette();
    let mut encoder = ::gif::Encoder::new(&mut bytes, w16, h16, &palette).map_err(gif_err)?;
    encoder.set_repeat(::gif::Repeat::Infinite).map_err(gif_err)?;
    let mut previous: Option<Vec<u8>> = None;
    for (k, timing_frame) in timing.iter().enumerate().take(n_frames) {
        for (panel, (scene, frames)) in layout.panels.iter().zip(panels) {
            let Some(frame) = frames.get(k) else { continue };
            if frame.reset || k == 0 {
                canvas.restore(&base, panel);
            }
            for op in &frame.ops {
                draw_op(&mut canvas, panel, scene, op)?;
            }
        }
        let delay = timing_frame.delay_cs;
        match &previous {
            None => {
                let frame = ::gif::Frame {
                    width: w16,
                    height: h16,
                    delay,
                    dispose: ::gif::DisposalMethod::Keep,
                    buffer: Cow::Owned(lzw::encode(&canvas.px)),
                    ..::gif::Frame::default()
                };
                encoder.write_lzw_pre_encoded_frame(&frame).map_err(gif_err)?;
                previous = Some(canvas.px.clone());
            }
            Some(prev) => {
                let frame = delta_frame(prev, &canvas, delay);
                encoder.write_lzw_pre_encoded_frame(&frame).map_err(gif_err)?;
                if let Some(prev) = previous.as_mut() {
                    prev.copy_from_slice(&canvas.px);
                }
            }
        }
    }
    encoder.into_inner().map_err(gif_err)?;
    Ok(bytes)
}

/// The layout of the panels and the canvas with every panel's base picture, title and
/// scale bar (kept for frames that reset).
fn base_canvas<'a>(scenes: impl Iterator<Item = &'a Scene> + Clone, opts: &GifOptions) -> Result<(Layout, Canvas)> {
    let layout = Layout::new(scenes.clone(), opts)?;
    let mut canvas = Canvas {
        width: layout.width,
        height: layout.height,
        px: vec![Ink::Separator as u8; layout.width * layout.height],
    };
    for (i, (panel, scene)) in layout.panels.iter().zip(scenes).enumerate() {
        draw_base(&mut canvas, panel, scene, opts.hide_walls);
        if panel.top > 0 {
            let title = opts.titles.get(i).map_or("", String::as_str);
            draw_title(&mut canvas, panel, title)?;
        }
        if let Scene::Grid(g) = scene {
            draw_scale_bar(&mut canvas, panel, g)?;
        }
    }
    Ok((layout, canvas))
}

/// A still picture of one run as PNG bytes (8-bit indexed, the GIF palette): the scene's
/// base picture as in the GIFs (walls, unknown cells, title band from `overlay.title` unless
/// `opts.titles` is set, scale bar), every explored cell in [`Ink::Explored`], the tree,
/// arrows, trajectory, path and markers; the final frame of [`exploration_gif`] /
/// [`tree_gif`] without the animation. Same scale as the GIFs (whole pixels per cell on grids).
///
/// # Errors
/// Invalid scene, overlay or options; an image side above 65535 px; PNG encoding failure
/// ([`VizError::Png`]).
///
/// # Examples
/// ```
/// use pp_viz::{GifOptions, GridScene, Overlay, render_png};
/// let scene = GridScene::from_ascii("...\n.#.\n...").unwrap().with_unknown(vec![false, false, false, false, false, false, true, true, false]).unwrap();
/// let overlay = Overlay { explored: vec![0, 1, 2], path: vec![(0.5, 0.5), (2.5, 0.5)], ..Overlay::default() };
/// let bytes = render_png(&scene.into(), &overlay, &GifOptions { max_side_px: 30, ..GifOptions::default() }).unwrap();
/// assert_eq!(&bytes[1..4], b"PNG");
/// ```
pub fn render_png(scene: &Scene, overlay: &Overlay, opts: &GifOptions) -> Result<Vec<u8>> {
    opts.validate()?;
    scene.validate()?;
    overlay.validate(scene)?;
    let opts = with_titles(opts, [overlay]);
    let (layout, mut canvas) = base_canvas(std::iter::once(scene), &opts)?;
    let panel = &layout.panels[0];
    let mut ops = Vec::new();
    if !overlay.explored.is_empty() {
        ops.push(DrawOp::Cells { cells: overlay.explored.clone(), ink: Ink::Explored });
    }
    if !overlay.tree_edges.is_empty() {
        ops.push(DrawOp::Segments { segments: overlay.tree_edges.clone(), ink: Ink::Tree });
    }
    let frame = final_frame(overlay, panel.scale(), &opts, ops);
    for op in &frame.ops {
        draw_op(&mut canvas, panel, scene, op)?;
    }
    encode_png(&canvas)
}

/// Renders like [`render_png`] and writes the bytes to `path`.
///
/// # Errors
/// As [`render_png`], plus [`VizError::Io`] naming `path`.
///
/// # Examples
/// ```
/// use pp_viz::{GifOptions, GridScene, Overlay, write_png};
/// let file = std::env::temp_dir().join("pp_viz_doc_write_png.png");
/// let scene = GridScene::from_ascii("..#").unwrap().with_metres_per_cell(0.5).unwrap();
/// write_png(&file, &scene.into(), &Overlay::default(), &GifOptions::default()).unwrap();
/// assert!(std::fs::metadata(&file).unwrap().len() > 0);
/// ```
pub fn write_png(path: &std::path::Path, scene: &Scene, overlay: &Overlay, opts: &GifOptions) -> Result<()> {
    let bytes = render_png(scene, overlay, opts)?;
    crate::error::write_file(path, &bytes)
}

fn encode_png(canvas: &Canvas) -> Result<Vec<u8>> {
    let png_err = |e: png::EncodingError| VizError::Png(e.to_string());
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, canvas.width as u32, canvas.height as u32);
    encoder.set_color(png::ColorType::Indexed);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_palette(palette());
    let mut writer = encoder.write_header().map_err(png_err)?;
    writer.write_image_data(&canvas.px).map_err(png_err)?;
    writer.finish().map_err(png_err)?;
    Ok(bytes)
}

/// `opts` with the overlays' titles when the caller gave none.
fn with_titles<'a>(opts: &GifOptions, overlays: impl IntoIterator<Item = &'a Overlay>) -> GifOptions {
    let mut opts = opts.clone();
    if opts.titles.is_empty() {
        opts.titles = overlays.into_iter().map(|o| o.title.clone()).collect();
    }
    opts
}

fn gif_err(e: ::gif::EncodingError) -> VizError {
    VizError::Gif(e.to_string())
}

/// The sub-rectangle of pixels that changed since `prev`, unchanged ones transparent,
/// LZW-encoded.
fn delta_frame(prev: &[u8], canvas: &Canvas, delay: u16) -> ::gif::Frame<'static> {
    let w = canvas.width;
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
    for y in 0..canvas.height {
        let row = &canvas.px[y * w..(y + 1) * w];
        let old = &prev[y * w..(y + 1) * w];
        if row == old {
            continue;
        }
        let first = row.iter().zip(old).position(|(a, b)| a != b).unwrap_or(0);
        let last = w - 1 - row.iter().rev().zip(old.iter().rev()).position(|(a, b)| a != b).unwrap_or(0);
        y0 = y0.min(y);
        y1 = y;
        x0 = x0.min(first);
        x1 = x1.max(last);
    }
    let mut frame = ::gif::Frame {
        delay,
        dispose: ::gif::DisposalMethod::Keep,
        transparent: Some(TRANSPARENT),
        ..::gif::Frame::default()
    };
    if y0 == usize::MAX {
        // Nothing changed: one transparent pixel keeps the frame (and its delay).
        frame.width = 1;
        frame.height = 1;
        frame.buffer = Cow::Owned(lzw::encode(&[TRANSPARENT]));
        return frame;
    }
    let (fw, fh) = (x1 - x0 + 1, y1 - y0 + 1);
    let mut buf = Vec::with_capacity(fw * fh);
    for y in y0..=y1 {
        let row = &canvas.px[y * w + x0..y * w + x1 + 1];
        let old = &prev[y * w + x0..y * w + x1 + 1];
        buf.extend(row.iter().zip(old).map(|(&a, &b)| if a == b { TRANSPARENT } else { a }));
    }
    frame.left = x0 as u16;
    frame.top = y0 as u16;
    frame.width = fw as u16;
    frame.height = fh as u16;
    frame.buffer = Cow::Owned(lzw::encode(&buf));
    frame
}

/// Pixels per cell for grids laid side by side with gaps.
/// (The title band, if any, comes on top of `max_side_px`.)
fn grid_cell_px(sizes: &[(u32, u32)], opts: &GifOptions) -> u32 {
    let total_w: u64 = sizes.iter().map(|s| u64::from(s.0)).sum();
    let max_h: u64 = sizes.iter().map(|s| u64::from(s.1)).max().unwrap_or(1);
    let gaps = u64::from(opts.gap_px) * (sizes.len() as u64).saturating_sub(1);
    let avail = u64::from(opts.max_side_px).saturating_sub(gaps);
    (avail / total_w.max(1)).min(u64::from(opts.max_side_px) / max_h.max(1)).max(1) as u32
}

/// Pixels per world unit of a single scene.
fn scene_scale(scene: &Scene, opts: &GifOptions) -> f64 {
    Layout::new(std::iter::once(scene), opts).map(|l| l.panels[0].scale()).unwrap_or(1.0)
}

/// Where a scene's picture sits on the canvas and how world coordinates map to pixels.
struct Panel {
    left: usize,
    top: usize,
    width: usize,
    height: usize,
    mapping: Mapping,
}

enum Mapping {
    Grid { cell_px: usize, cells_w: usize },
    Continuous { k: f64, min: Point, max: Point, y_up: bool },
}

impl Panel {
    fn scale(&self) -> f64 {
        match self.mapping {
            Mapping::Grid { cell_px, .. } => cell_px as f64,
            Mapping::Continuous { k, .. } => k,
        }
    }

    /// Panel-local pixel coordinates (continuous) of a scene point.
    fn to_px(&self, p: Point) -> (f64, f64) {
        match self.mapping {
            Mapping::Grid { cell_px, .. } => (p.0 * cell_px as f64, p.1 * cell_px as f64),
            Mapping::Continuous { k, min, max, y_up } => {
                let y = if y_up { max.1 - p.1 } else { p.1 - min.1 };
                ((p.0 - min.0) * k, y * k)
            }
        }
    }
}

struct Layout {
    width: usize,
    height: usize,
    panels: Vec<Panel>,
}

const GIF_LIMIT: u64 = u16::MAX as u64;

/// Height in pixels of the band below a grid panel that holds its scale bar (only when a
/// panel has [`GridScene::metres_per_cell`]).
const SCALE_BAND_PX: usize = 20;

impl Layout {
    fn new<'a>(scenes: impl Iterator<Item = &'a Scene> + Clone, opts: &GifOptions) -> Result<Self> {
        // Common scale: world units of all panels side by side must fit max_side_px.
        let world: Vec<(f64, f64)> = scenes
            .clone()
            .map(|s| match s {
                Scene::Grid(g) => (f64::from(g.width), f64::from(g.height)),
                Scene::Continuous(c) => (c.max.0 - c.min.0, c.max.1 - c.min.1),
            })
            .collect();
        let n = world.len();
        let gaps = f64::from(opts.gap_px) * n.saturating_sub(1) as f64;
        let total_w: f64 = world.iter().map(|w| w.0).sum();
        let max_h = world.iter().map(|w| w.1).fold(0.0, f64::max);
        let avail = (f64::from(opts.max_side_px) - gaps).max(1.0);
        let top = if opts.titles.iter().any(|t| !t.is_empty()) { opts.title_px } else { 0 };
        let k = (avail / total_w).min(f64::from(opts.max_side_px) / max_h);
        let all_grid = scenes.clone().all(|s| matches!(s, Scene::Grid(_)));
        let cell_px = if all_grid {
            let sizes: Vec<(u32, u32)> = world.iter().map(|w| (w.0 as u32, w.1 as u32)).collect();
            grid_cell_px(&sizes, opts) as usize
        } else {
            (k.floor() as usize).max(1)
        };
        let mut panels = Vec::with_capacity(n);
        let mut left = 0usize;
        let top = top as usize;
        for scene in scenes.clone() {
            let panel = match scene {
                Scene::Grid(g) => Panel {
                    left,
                    top,
                    width: g.width as usize * cell_px,
                    height: g.height as usize * cell_px,
                    mapping: Mapping::Grid { cell_px, cells_w: g.width as usize },
                },
                Scene::Continuous(c) => Panel {
                    left,
                    top,
                    width: (((c.max.0 - c.min.0) * k).round() as usize).max(1),
                    height: (((c.max.1 - c.min.1) * k).round() as usize).max(1),
                    mapping: Mapping::Continuous { k, min: c.min, max: c.max, y_up: c.y_up },
                },
            };
            left += panel.width + opts.gap_px as usize;
            panels.push(panel);
        }
        let width = left.saturating_sub(opts.gap_px as usize).max(1);
        let bottom = if scenes.clone().any(|s| matches!(s, Scene::Grid(g) if g.scale_bar().is_some())) {
            SCALE_BAND_PX
        } else {
            0
        };
        let height = top + panels.iter().map(|p| p.height).max().unwrap_or(1).max(1) + bottom;
        if width as u64 > GIF_LIMIT || height as u64 > GIF_LIMIT {
            return Err(VizError::ImageTooLarge { width: width as u64, height: height as u64, limit: GIF_LIMIT });
        }
        Ok(Self { width, height, panels })
    }
}

struct Canvas {
    width: usize,
    height: usize,
    px: Vec<u8>,
}

impl Canvas {
    fn restore(&mut self, base: &[u8], panel: &Panel) {
        for y in 0..panel.height {
            let i = (y + panel.top) * self.width + panel.left;
            self.px[i..i + panel.width].copy_from_slice(&base[i..i + panel.width]);
        }
    }

    /// Fills panel-local pixel rectangle `[x0, x1) x [y0, y1)`, clipped to the panel.
    fn fill(&mut self, panel: &Panel, x0: i64, y0: i64, x1: i64, y1: i64, ink: u8) {
        let x0 = x0.clamp(0, panel.width as i64) as usize;
        let x1 = x1.clamp(0, panel.width as i64) as usize;
        let y0 = y0.clamp(0, panel.height as i64) as usize;
        let y1 = y1.clamp(0, panel.height as i64) as usize;
        for y in y0..y1 {
            let i = (y + panel.top) * self.width + panel.left;
            self.px[i + x0..i + x1].fill(ink);
        }
    }

    fn dot(&mut self, panel: &Panel, x: i64, y: i64, ink: u8) {
        if x >= 0 && y >= 0 && (x as usize) < panel.width && (y as usize) < panel.height {
            self.px[(y as usize + panel.top) * self.width + panel.left + x as usize] = ink;
        }
    }
}

fn draw_base(canvas: &mut Canvas, panel: &Panel, scene: &Scene, hide_walls: bool) {
    canvas.fill(panel, 0, 0, panel.width as i64, panel.height as i64, Ink::Free as u8);
    let wall = if hide_walls { Ink::HiddenWall } else { Ink::Wall } as u8;
    match scene {
        Scene::Grid(g) => {
            let s = panel.scale() as i64;
            for i in 0..g.n_cells() {
                let ink = if g.is_unknown(i) {
                    Ink::Unknown as u8
                } else if g.blocked[i] {
                    wall
                } else {
                    continue;
                };
                let (x, y) = ((i % g.width as usize) as i64, (i / g.width as usize) as i64);
                canvas.fill(panel, x * s, y * s, (x + 1) * s, (y + 1) * s, ink);
            }
        }
        Scene::Continuous(c) => draw_continuous_base(canvas, panel, c, wall),
    }
}

fn draw_continuous_base(canvas: &mut Canvas, panel: &Panel, c: &ContinuousScene, wall: u8) {
    for obstacle in &c.obstacles {
        draw_shape(canvas, panel, obstacle, wall);
    }
}

fn draw_op(canvas: &mut Canvas, panel: &Panel, scene: &Scene, op: &DrawOp) -> Result<()> {
    match op {
        DrawOp::Cells { cells, ink } => {
            let Scene::Grid(g) = scene else {
                return Err(VizError::InvalidInput {
                    what: "DrawOp::Cells",
                    detail: "cell indices drawn on a continuous scene".into(),
                });
            };
            check_cells("DrawOp::Cells", cells, g.n_cells())?;
            let Mapping::Grid { cell_px, cells_w } = panel.mapping else { return Ok(()) };
            let s = cell_px;
            for &cell in cells {
                let (x, y) = (cell as usize % cells_w * s, cell as usize / cells_w * s);
                for row in y..y + s {
                    let i = (row + panel.top) * canvas.width + panel.left + x;
                    canvas.px[i..i + s].fill(*ink as u8);
                }
            }
        }
        DrawOp::Polyline { points, width_px, ink } => {
            check_points("DrawOp::Polyline", points)?;
            if let [only] = points.as_slice() {
                draw_line(canvas, panel, *only, *only, *width_px, *ink as u8);
            }
            for pair in points.windows(2) {
                draw_line(canvas, panel, pair[0], pair[1], *width_px, *ink as u8);
            }
        }
        DrawOp::Segments { segments, ink } => {
            for (a, b) in segments {
                check_point("DrawOp::Segments", *a)?;
                check_point("DrawOp::Segments", *b)?;
                draw_line(canvas, panel, *a, *b, 1, *ink as u8);
            }
        }
        DrawOp::Disc { centre, radius_px, ink } => {
            check_point("DrawOp::Disc", *centre)?;
            let (cx, cy) = panel.to_px(*centre);
            let r = f64::from(*radius_px);
            let (x0, x1) = ((cx - r).floor() as i64, (cx + r).ceil() as i64);
            let (y0, y1) = ((cy - r).floor() as i64, (cy + r).ceil() as i64);
            for y in y0.max(-1)..=y1.min(panel.height as i64) {
                for x in x0.max(-1)..=x1.min(panel.width as i64) {
                    let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                    if dx * dx + dy * dy <= r * r {
                        canvas.dot(panel, x, y, *ink as u8);
                    }
                }
            }
        }
        DrawOp::Shape { obstacle, ink } => {
            let probe =
                ContinuousScene { min: (0.0, 0.0), max: (1.0, 1.0), obstacles: vec![obstacle.clone()], y_up: true };
            probe.validate()?;
            draw_shape(canvas, panel, obstacle, *ink as u8);
        }
    }
    Ok(())
}

/// Fills an obstacle: every pixel whose centre lies inside the shape.
fn draw_shape(canvas: &mut Canvas, panel: &Panel, obstacle: &Obstacle, ink: u8) {
    let corners: Vec<Point> = match obstacle {
        Obstacle::Rect { min, max } => vec![*min, (max.0, min.1), *max, (min.0, max.1)],
        Obstacle::Polygon(points) => points.clone(),
        Obstacle::Circle { centre, radius } => {
            let (cx, cy) = panel.to_px(*centre);
            let r = radius * panel.scale();
            let (x0, x1) = ((cx - r).floor().max(0.0) as i64, (cx + r).ceil().min(panel.width as f64) as i64);
            let (y0, y1) = ((cy - r).floor().max(0.0) as i64, (cy + r).ceil().min(panel.height as f64) as i64);
            for y in y0..y1 {
                for x in x0..x1 {
                    let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                    if dx * dx + dy * dy <= r * r {
                        canvas.dot(panel, x, y, ink);
                    }
                }
            }
            return;
        }
    };
    let px: Vec<(f64, f64)> = corners.iter().map(|p| panel.to_px(*p)).collect();
    let y_lo = px.iter().map(|p| p.1).fold(f64::INFINITY, f64::min).floor().max(0.0) as i64;
    let y_hi = px.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max).ceil().min(panel.height as f64) as i64;
    let mut xs = Vec::new();
    for y in y_lo..y_hi {
        let yc = y as f64 + 0.5;
        xs.clear();
        for i in 0..px.len() {
            let (a, b) = (px[i], px[(i + 1) % px.len()]);
            if (a.1 <= yc) != (b.1 <= yc) {
                xs.push(a.0 + (yc - a.1) / (b.1 - a.1) * (b.0 - a.0));
            }
        }
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            // Pixels whose centre x + 0.5 lies in [pair[0], pair[1]).
            let x0 = (pair[0] - 0.5).ceil() as i64;
            let x1 = (pair[1] - 0.5).ceil() as i64;
            canvas.fill(panel, x0, y, x1, y + 1, ink);
        }
    }
}

/// Clips segment `a`-`b` (pixel coordinates) to `[lo, hi]` on both axes (Liang-Barsky).
fn clip(a: (f64, f64), b: (f64, f64), lo: f64, hi_x: f64, hi_y: f64) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0 - lo), (dx, hi_x - a.0), (-dy, a.1 - lo), (dy, hi_y - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some(((a.0 + t0 * dx, a.1 + t0 * dy), (a.0 + t1 * dx, a.1 + t1 * dy)))
}

/// Bresenham line with a square brush of `width` pixels.
fn draw_line(canvas: &mut Canvas, panel: &Panel, a: Point, b: Point, width: u32, ink: u8) {
    let margin = f64::from(width) + 1.0;
    let Some((pa, pb)) =
        clip(panel.to_px(a), panel.to_px(b), -margin, panel.width as f64 + margin, panel.height as f64 + margin)
    else {
        return;
    };
    let (mut x, mut y) = (pa.0.floor() as i64, pa.1.floor() as i64);
    let (x1, y1) = (pb.0.floor() as i64, pb.1.floor() as i64);
    let (dx, dy) = ((x1 - x).abs(), -(y1 - y).abs());
    let (sx, sy) = (if x < x1 { 1 } else { -1 }, if y < y1 { 1 } else { -1 });
    let mut err = dx + dy;
    let w = i64::from(width.max(1));
    let off = (w - 1) / 2;
    loop {
        if w == 1 {
            canvas.dot(panel, x, y, ink);
        } else {
            canvas.fill(panel, x - off, y - off, x - off + w, y - off + w, ink);
        }
        if x == x1 && y == y1 {
            break;
        }
        let e2 = 2 * err;
        if e2 >= dy {
            err += dy;
            x += sx;
        }
        if e2 <= dx {
            err += dx;
            y += sy;
        }
    }
}

/// Draws `text` in the band above `panel` (white background, dark anti-aliased glyphs),
/// clipped to the panel's width.
fn draw_title(canvas: &mut Canvas, panel: &Panel, text: &str) -> Result<()> {
    let band = panel.top;
    for y in 0..band {
        let i = y * canvas.width + panel.left;
        canvas.px[i..i + panel.width].fill(Ink::Free as u8);
    }
    draw_text(canvas, (panel.left, 0, panel.width, band), 3.0, text)
}

/// Draws the scale bar in the band below `panel`: a bar of the bar's length in cells with
/// end ticks, starting 6 px from the panel's left edge, and its label to the right.
fn draw_scale_bar(canvas: &mut Canvas, panel: &Panel, g: &GridScene) -> Result<()> {
    let (Some(bar), Some(metres_per_cell)) = (g.scale_bar(), g.metres_per_cell) else { return Ok(()) };
    let top = panel.top + panel.height;
    let band = SCALE_BAND_PX.min(canvas.height - top);
    for y in top..top + band {
        let i = y * canvas.width + panel.left;
        canvas.px[i..i + panel.width].fill(Ink::Free as u8);
    }
    let length = (bar.cells(metres_per_cell) * panel.scale()).round() as usize;
    let (x0, x1) = (6, 6 + length);
    let mid = top + band / 2;
    let mut fill = |xa: usize, xb: usize, ya: usize, yb: usize| {
        for y in ya..yb {
            let row = y * canvas.width + panel.left;
            let (xa, xb) = (xa.min(panel.width), xb.min(panel.width));
            canvas.px[row + xa..row + xb].fill(Ink::Wall as u8);
        }
    };
    fill(x0, x1 + 1, mid - 1, mid + 1);
    fill(x0, x0 + 2, mid - band / 4, mid + band / 4);
    fill(x1 - 1, x1 + 1, mid - band / 4, mid + band / 4);
    draw_text(canvas, (panel.left, top, panel.width, band), (x1 + 6) as f32, &bar.label())
}

/// Draws `text` in the box `(left, top, width, height)` of the canvas (dark anti-aliased
/// glyphs over what is there, text about 70% of the height, vertically centred), starting
/// `x` pixels from the box's left edge, clipped to the box.
fn draw_text(
    canvas: &mut Canvas,
    (left, top, width, height): (usize, usize, usize, usize),
    x: f32,
    text: &str,
) -> Result<()> {
    use ab_glyph::{Font, FontRef, ScaleFont, point};
    if text.is_empty() {
        return Ok(());
    }
    let font = FontRef::try_from_slice(dejavu::sans::regular())
        .map_err(|_| VizError::Gif("embedded DejaVu Sans font rejected".into()))?;
    let scaled = font.as_scaled(height as f32 * 0.7);
    let baseline = (height as f32 + scaled.ascent() + scaled.descent()) / 2.0;
    let mut x = x;
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(prev) = previous {
            x += scaled.kern(prev, id);
        }
        let glyph = id.with_scale_and_position(scaled.scale(), point(x, baseline));
        x += scaled.h_advance(id);
        previous = Some(id);
        let Some(outline) = font.outline_glyph(glyph) else { continue };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let px = bounds.min.x as i64 + i64::from(gx);
            let py = bounds.min.y as i64 + i64::from(gy);
            if px < 0 || py < 0 || px as usize >= width || py as usize >= height {
                return;
            }
            let ink = match coverage {
                c if c > 0.7 => Ink::Wall as u8,
                c if c > 0.4 => TEXT_DARK,
                c if c > 0.15 => TEXT_LIGHT,
                _ => return,
            };
            canvas.px[(top + py as usize) * canvas.width + left + px as usize] = ink;
        });
        if x as usize > width {
            break;
        }
    }
    Ok(())
}
