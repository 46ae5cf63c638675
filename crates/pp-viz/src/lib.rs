//! Rendering for the pp workspace: SVG pictures, animated GIFs, line charts (SVG/PNG) and an
//! HTML index, all fed plain data.
//!
//! Architecture Invariant: pp-viz depends on no other pp crate, and no planner depends on
//! pp-viz. Callers convert their maps and traces into the plain types of [`scene`]:
//! [`GridScene`] (width, height, blocked cells row-major with `x` = column, `y` = row, `(0, 0)`
//! top-left, optional per-cell cost, optional unknown mask, optional metres per cell for a
//! [`ScaleBar`]), [`ContinuousScene`] (bounds plus [`Obstacle`]s), and an
//! [`Overlay`] per run (explored cells in expansion order, path, start, goal, tree edges,
//! arrows, trajectory). Grid coordinates are in cells: the centre of cell `(x, y)` is
//! `(x + 0.5, y + 0.5)`.
//!
//! Every renderer validates its input and returns [`VizError`] instead of panicking. Output
//! is deterministic: the same input gives the same bytes (SVG, GIF, HTML).
//!
//! # How to call
//!
//! The comparison harness typically does, per map and start/goal pair:
//!
//! 1. Build the scene once: `GridScene::new(width, height, blocked)` (or a [`ContinuousScene`]).
//! 2. Per algorithm, fill an [`Overlay`] from the planner's report and write
//!    [`write_svg`] (`<pair>_<algo>.svg`) and [`exploration_gif`] (or [`tree_gif`] for
//!    sampling planners; [`trajectory_frames`] + [`encode_gif`] with `hide_walls` for robot
//!    runs) saved with [`save_bytes`]; [`write_png`] for a still picture. Frames are plain data ([`Frame`], [`DrawOp`]), so other
//!    animations can be built by hand.
//! 3. Once per pair, [`exploration_gif_side_by_side`] for two or more runs on the same map.
//! 4. For sweeps, [`write_line_chart_svg`] / [`write_line_chart_png`] with one [`Series`] per planner.
//! 5. Finally [`write_index`] with one [`Section`] per pair; [`linked_files`] lists every file
//!    the page links to, so a test can check they all exist.
//!
//! ```
//! use pp_viz::*;
//! let out = std::env::temp_dir().join("pp_viz_doc_how_to_call");
//! std::fs::create_dir_all(&out).unwrap();
//!
//! let scene = GridScene::from_ascii("
//! ......
//! .####.
//! ......").unwrap();
//! let overlay = Overlay {
//!     title: "A* pair 0".into(),
//!     explored: vec![0, 1, 2, 3, 4, 5, 11, 17],
//!     path: vec![(0.5, 0.5), (5.5, 0.5), (5.5, 2.5)],
//!     start: Some((0.5, 0.5)),
//!     goal: Some((5.5, 2.5)),
//!     ..Overlay::default()
//! };
//! write_svg(&out.join("p0_astar.svg"), &scene.clone().into(), &overlay, &SvgOptions::default()).unwrap();
//! let gif = exploration_gif(&scene, &overlay, &GifOptions::default()).unwrap();
//! save_bytes(&out.join("p0_astar.gif"), &gif).unwrap();
//!
//! let page = Page {
//!     title: "Comparison".into(),
//!     sections: vec![Section {
//!         title: "Pair 0".into(),
//!         tables: vec![Table {
//!             header: vec!["algorithm".into(), "nodes explored".into()],
//!             rows: vec![vec!["A*".into(), "8".into()]],
//!         }],
//!         images: vec![
//!             Image { file: "p0_astar.svg".into(), caption: "A*".into() },
//!             Image { file: "p0_astar.gif".into(), caption: "A* exploring".into() },
//!         ],
//!         ..Section::default()
//!     }],
//! };
//! write_index(&out, &page).unwrap();
//! for file in linked_files(&page) {
//!     assert!(out.join(file).exists());
//! }
//! ```

pub mod error;
pub mod gif;
pub mod html;
mod lzw;
mod outline;
pub mod plot;
pub mod scale_bar;
pub mod scene;
mod style;
pub mod svg;

pub use crate::gif::{
    DrawOp, Frame, GifOptions, Ink, TrajectoryStep, chunk_size, encode_gif, encode_gif_side_by_side,
    exploration_frames, exploration_gif, exploration_gif_side_by_side, path_frames, path_gif, pose_frames, pose_gif,
    render_png, trajectory_frames, tree_frames, tree_gif, write_png,
};
pub use error::{Result, VizError};
pub use html::{Image, Link, Page, Section, Table, linked_files, render_html, write_index};
pub use plot::{PlotOptions, Series, SeriesPoint, Spread, line_chart_svg, write_line_chart_png, write_line_chart_svg};
pub use scale_bar::ScaleBar;
pub use scene::{Arrow, ContinuousScene, GridScene, Obstacle, Overlay, Point, Scene};
pub use svg::{SvgOptions, render_svg, write_svg};

/// Writes bytes (for example a GIF from [`exploration_gif`]) to `path`.
///
/// # Errors
/// [`VizError::Io`] naming `path`.
///
/// # Examples
/// ```
/// let file = std::env::temp_dir().join("pp_viz_doc_save_bytes.bin");
/// pp_viz::save_bytes(&file, b"abc").unwrap();
/// assert_eq!(std::fs::read(&file).unwrap(), b"abc");
/// assert!(pp_viz::save_bytes(std::path::Path::new("/nonexistent/dir/x"), b"").is_err());
/// ```
pub fn save_bytes(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    error::write_file(path, bytes)
}
