//! Pictures, animations and the HTML index of a comparison (`pp compare --out DIR`,
//! `pp plan --out DIR`, `cargo xtask compare`), drawn with pp-viz: an SVG per query,
//! planner and view (3D spaces: a top and a side projection; arms and cars: the body drawn at
//! poses along the path), an animated GIF per query and planner (expansions, trees or robots
//! in 2D; the arm or the car moving along its path; the path growing in a 3D space's top
//! projection) and a side-by-side animation per query in 2D, convergence plots of the
//! optimising sampling planners, and an `index.html` with the tables. Pictures show run 0 of
//! each planner (the recorded one).

use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Context as _;
use pp_facade::geometry::{Obstacle2, Obstacle3};
use pp_facade::grid::Cell3;
use pp_facade::{CarWorld, PathFrame, Report, Scenario, Space};
use pp_viz::{
    Arrow, ContinuousScene, GifOptions, GridScene, Image, Obstacle, Overlay, Page, PlotOptions, Scene, Section, Series,
    Spread, SvgOptions, Table, TrajectoryStep,
};

use crate::compare::Comparison;
use crate::record::Record;

/// Planners shown together in the side-by-side animation of each pair, when they ran.
const SIDE_BY_SIDE: [&str; 4] = ["dijkstra", "astar", "bidirectional-astar", "jps"];

/// File-name stem of a query and planner.
///
/// ```
/// assert_eq!(pp_cli::images::stem(3, "astar"), "query3_astar");
/// ```
#[must_use]
pub fn stem(query: usize, algorithm: &str) -> String {
    format!("query{query}_{algorithm}")
}

/// The rows of run 0 (the recorded runs), in order.
fn first_runs(c: &Comparison) -> impl Iterator<Item = &crate::compare::Row> {
    c.rows.iter().filter(|r| r.run == 0)
}

/// Maps a path point (cells or world coordinates, of the scenario's dimension) into a view.
type Project = Box<dyn Fn(&[f64]) -> pp_viz::Point + Sync>;

/// One picture of a scenario: a scene, the file-name suffix, and how points map into it.
/// 2D spaces have one view; 3D ones a top (x, y) and a side (x, z) projection.
struct View {
    suffix: &'static str,
    scene: Scene,
    project: Project,
}

fn continuous_scene(min: (f64, f64), max: (f64, f64), obstacles: Vec<Obstacle>) -> Scene {
    ContinuousScene { min, max, obstacles, y_up: true }.into()
}

fn world2_obstacles(world: &pp_facade::geometry::World2) -> Vec<Obstacle> {
    world
        .obstacles()
        .iter()
        .map(|o| match o {
            Obstacle2::Rect { min, max } => Obstacle::Rect { min: (min[0], min[1]), max: (max[0], max[1]) },
            Obstacle2::Circle { center, radius } => {
                Obstacle::Circle { centre: (center[0], center[1]), radius: *radius }
            }
            Obstacle2::Polygon(p) => Obstacle::Polygon(p.vertices().iter().map(|v| (v[0], v[1])).collect()),
        })
        .collect()
}

/// The views of a scenario: the raw grid, the continuous world's obstacles, projections of
/// a 3D world or voxel map, the arm's workspace.
fn views(scenario: &Scenario) -> anyhow::Result<Vec<View>> {
    let identity: fn() -> Project = || Box::new(|p: &[f64]| (p[0], p[1]));
    Ok(match &scenario.space {
        Space::Grid(g) => {
            let grid = &g.raw_grid;
            let blocked = (0..grid.n_cells()).map(|i| grid.is_blocked_index(i)).collect();
            // Unknown space in its own shade, and a scale bar in metres for maps with a frame.
            let mut scene = GridScene::new(grid.width(), grid.height(), blocked)?;
            if let Some(unknown) = &g.unknown {
                scene = scene.with_unknown(unknown.clone())?;
            }
            if let Some(frame) = &g.frame {
                scene = scene.with_metres_per_cell(frame.resolution)?;
            }
            vec![View { suffix: "", scene: scene.into(), project: identity() }]
        }
        Space::Continuous(c) => {
            let [x0, y0, x1, y1] = c.world.bounds();
            let mut obstacles = world2_obstacles(&c.world);
            for m in &c.moving {
                obstacles.push(Obstacle::Circle { centre: (m.center[0], m.center[1]), radius: m.radius });
            }
            vec![View { suffix: "", scene: continuous_scene((x0, y0), (x1, y1), obstacles), project: identity() }]
        }
        Space::Car(car) => match &car.world {
            // Car poses are points of the plane in cell units (cell (x, y) covers
            // [x, x+1] × [y, y+1]), drawn on the map as read.
            CarWorld::Grid(grid) => {
                let blocked = (0..grid.n_cells()).map(|i| grid.is_blocked_index(i)).collect();
                let mut scene = GridScene::new(grid.width(), grid.height(), blocked)?;
                if let Some(frame) = &car.frame {
                    scene = scene.with_metres_per_cell(frame.resolution)?;
                }
                vec![View { suffix: "", scene: scene.into(), project: identity() }]
            }
            CarWorld::World(w) => {
                let [x0, y0, x1, y1] = w.bounds();
                vec![View {
                    suffix: "",
                    scene: continuous_scene((x0, y0), (x1, y1), world2_obstacles(w)),
                    project: identity(),
                }]
            }
        },
        Space::Arm(a) => {
            let [x0, y0, x1, y1] = a.world.bounds();
            vec![View {
                suffix: "",
                scene: continuous_scene((x0, y0), (x1, y1), world2_obstacles(&a.world)),
                project: identity(),
            }]
        }
        Space::Sphere(s) => {
            let [x0, y0, z0, x1, y1, z1] = s.world.bounds();
            // Top: drop z; side: drop y. Boxes become rectangles, spheres discs.
            let project = |axis: usize| -> Vec<Obstacle> {
                s.world
                    .obstacles()
                    .iter()
                    .map(|o| match o {
                        Obstacle3::Box { min, max } => {
                            Obstacle::Rect { min: (min[0], min[axis]), max: (max[0], max[axis]) }
                        }
                        Obstacle3::Sphere { center, radius } => {
                            Obstacle::Circle { centre: (center[0], center[axis]), radius: *radius }
                        }
                    })
                    .collect()
            };
            vec![
                View { suffix: "_top", scene: continuous_scene((x0, y0), (x1, y1), project(1)), project: identity() },
                View {
                    suffix: "_side",
                    scene: continuous_scene((x0, z0), (x1, z1), project(2)),
                    project: Box::new(|p: &[f64]| (p[0], p[2])),
                },
            ]
        }
        Space::Voxel(v) => {
            let [w, h, d] = v.grid.dims();
            // A projection cell is blocked when its whole column is; the others are shaded by
            // how many blocked voxels the column holds.
            let column = |a: u32, b: u32, side: bool| -> (bool, f32) {
                let n = if side { h } else { d };
                let blocked = (0..n)
                    .filter(|&k| {
                        let c = if side { Cell3::new(a, k, d - 1 - b) } else { Cell3::new(a, b, k) };
                        v.grid.is_blocked(c)
                    })
                    .count() as u32;
                (blocked == n, 1.0 + blocked as f32)
            };
            let mut out = Vec::new();
            for (suffix, side, rows) in [("_top", false, h), ("_side", true, d)] {
                let (blocked, cost): (Vec<bool>, Vec<f32>) =
                    (0..rows).flat_map(|b| (0..w).map(move |a| (a, b))).map(|(a, b)| column(a, b, side)).unzip();
                let scene = GridScene::new(w, rows, blocked)?.with_cost(cost)?;
                let project: Project = if side {
                    let depth = f64::from(d);
                    Box::new(move |p: &[f64]| (p[0], depth - 1.0 - p[2]))
                } else {
                    identity()
                };
                out.push(View { suffix, scene: scene.into(), project });
            }
            out
        }
        _ => Vec::new(),
    })
}

/// Start and goal of a query as points of the scenario's own coordinates (cells for grids,
/// tip positions for arms).
fn endpoints(scenario: &Scenario, query: usize) -> (Option<Vec<f64>>, Option<Vec<f64>>) {
    let cell2 = |c: pp_facade::grid::Cell2| vec![f64::from(c.x), f64::from(c.y)];
    let cell3 = |c: pp_facade::grid::Cell3| vec![f64::from(c.x), f64::from(c.y), f64::from(c.z)];
    match &scenario.space {
        Space::Grid(g) => (Some(cell2(g.queries[query].0)), Some(cell2(g.queries[query].1))),
        Space::Voxel(v) => (Some(cell3(v.queries[query].0)), Some(cell3(v.queries[query].1))),
        Space::Continuous(c) => (Some(c.queries[query].start.to_vec()), Some(c.queries[query].goal.to_vec())),
        Space::Sphere(s) => (Some(s.queries[query].start.to_vec()), Some(s.queries[query].goal.to_vec())),
        Space::Arm(a) => {
            let tip = |q: &[f64]| a.arm.forward_kinematics(q).last().map(|p| p.to_vec());
            (tip(&a.queries[query].start), tip(&a.queries[query].goal))
        }
        Space::Car(c) => (Some(c.queries[query].start[..2].to_vec()), Some(c.queries[query].goal[..2].to_vec())),
        _ => (None, None),
    }
}

/// Poses drawn along an arm's path: at least `MIN_POSES` (interpolated in joint space), at
/// most `MAX_POSES` (evenly chosen).
const MIN_POSES: usize = 8;
const MAX_POSES: usize = 16;

/// Joint configurations along a joint-space path, `n` of them evenly spaced by arc length.
fn along(path: &[Vec<f64>], n: usize) -> Vec<Vec<f64>> {
    let length = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (y - x).powi(2)).sum::<f64>().sqrt();
    let total: f64 = path.windows(2).map(|w| length(&w[0], &w[1])).sum();
    if path.len() < 2 || total == 0.0 {
        return path.iter().take(1).cloned().collect();
    }
    let mut out = Vec::with_capacity(n);
    let (mut edge, mut before) = (0, 0.0);
    for k in 0..n {
        let at = total * k as f64 / (n - 1).max(1) as f64;
        while edge + 2 < path.len() && before + length(&path[edge], &path[edge + 1]) < at {
            before += length(&path[edge], &path[edge + 1]);
            edge += 1;
        }
        let (a, b) = (&path[edge], &path[edge + 1]);
        let l = length(a, b);
        let t = if l == 0.0 { 0.0 } else { ((at - before) / l).clamp(0.0, 1.0) };
        out.push(a.iter().zip(b).map(|(x, y)| x + (y - x) * t).collect());
    }
    out
}

/// Most footprints drawn along a car's path (start and goal included).
const MAX_CAR_POSES: usize = 60;

/// The poses of a car's path at which its footprint is drawn: the start, then the first pose
/// at least `spacing` of arc length (in the plane) after the last one drawn, every cusp
/// (where the car stops to change direction), and the goal; the spacing is the footprint's
/// length, widened so that at most [`MAX_CAR_POSES`] are drawn.
fn car_poses(path: &[Vec<f64>], length: f64) -> Vec<[f64; 3]> {
    let pose = |p: &Vec<f64>| [p[0], p[1], p[2]];
    let (Some(first), Some(last)) = (path.first(), path.last()) else { return Vec::new() };
    let step = |a: &Vec<f64>, b: &Vec<f64>| (b[0] - a[0]).hypot(b[1] - a[1]);
    let total: f64 = path.windows(2).map(|w| step(&w[0], &w[1])).sum();
    let spacing = length.max(total / (MAX_CAR_POSES - 2) as f64);
    // The sign of the motion along the heading, forward or reverse.
    let gear = |a: &Vec<f64>, b: &Vec<f64>| (b[0] - a[0]) * a[2].cos() + (b[1] - a[1]) * a[2].sin() >= 0.0;
    let mut out = vec![pose(first)];
    let mut since = 0.0;
    for i in 1..path.len().saturating_sub(1) {
        since += step(&path[i - 1], &path[i]);
        let cusp = gear(&path[i - 1], &path[i]) != gear(&path[i], &path[i + 1]);
        if spacing <= since || (cusp && 0.0 < since) {
            out.push(pose(&path[i]));
            since = 0.0;
        }
    }
    if 1 < path.len() {
        out.push(pose(last));
    }
    out
}

/// The footprint's outline at a pose, a closed polyline (the first corner repeated).
fn footprint_outline(footprint: &pp_facade::geometry::footprint::Footprint, p: [f64; 3]) -> Vec<pp_viz::Point> {
    let corners = footprint.corners(pp_facade::geometry::Pose2::new(p[0], p[1], p[2]), 0.0);
    corners.iter().chain(&corners[..1]).map(|c| (c[0], c[1])).collect()
}

fn overlay(report: &Report, scenario: &Scenario, view: &View) -> Overlay {
    // Grid planners report cells; the picture wants cell centres.
    let shift = if report.frame == PathFrame::Cells { 0.5 } else { 0.0 };
    let point = |p: &[f64]| {
        let q: Vec<f64> = p.iter().map(|c| c + shift).collect();
        (view.project)(&q)
    };
    let family = pp_facade::planner(&report.algorithm).map_or("", |p| p.family);
    let (start, goal) = endpoints(scenario, report.query);
    let (start, goal) = (start.map(|p| point(&p)), goal.map(|p| point(&p)));
    let title = format!("{} — query {} — {}", scenario.name, report.query, report.algorithm);
    if let Space::Arm(a) = &scenario.space {
        // The arm's tip traces the path; its body is drawn at poses along it.
        let tip = |q: &[f64]| a.arm.forward_kinematics(q).last().map_or((0.0, 0.0), |p| (p[0], p[1]));
        let n = report.path.len().clamp(MIN_POSES, MAX_POSES);
        let body = |q: &Vec<f64>| a.arm.forward_kinematics(q).iter().map(|p| (p[0], p[1])).collect::<Vec<_>>();
        let mut poses: Vec<Vec<pp_viz::Point>> = vec![body(&a.queries[report.query].start)];
        if report.solved {
            poses = along(&report.path, n).iter().map(body).collect();
        }
        return Overlay {
            title,
            path: along(&report.path, 20 * report.path.len()).iter().map(|q| tip(q)).collect(),
            poses,
            start,
            goal,
            ..Overlay::default()
        };
    }
    let points: Vec<(f64, f64)> = report.path.iter().map(|p| point(p)).collect();
    let e = &report.exploration;
    if let Space::Car(car) = &scenario.space {
        // The footprint at poses along the path (at the start only when unsolved), over the
        // tree of a sampling planner or the cells Hybrid A* expanded.
        let q = &car.queries[report.query];
        let poses = if report.solved { car_poses(&report.path, car.footprint.length()) } else { vec![q.start] };
        return Overlay {
            title,
            explored: if matches!(car.world, CarWorld::Grid(_)) { e.expanded.clone() } else { Vec::new() },
            path: points,
            poses: poses.into_iter().map(|p| footprint_outline(&car.footprint, p)).collect(),
            tree_edges: e.tree.iter().map(|(a, b)| ((a[0], a[1]), (b[0], b[1]))).collect(),
            start,
            goal,
            ..Overlay::default()
        };
    }
    // Reactive runs are trajectories; a chase draws the robot's path and the target's.
    let trajectory = match family {
        "reactive" => points.clone(),
        "chase" => e.trajectory.iter().map(|p| (p[0], p[1])).collect(),
        _ => Vec::new(),
    };
    let planar = matches!(scenario.space, Space::Grid(_) | Space::Continuous(_));
    Overlay {
        title: format!("{title}{}", view.suffix.replace('_', " — ")),
        explored: if planar { e.expanded.clone() } else { Vec::new() },
        path: if family == "reactive" { Vec::new() } else { points },
        trajectory,
        tree_edges: e.tree.iter().map(|(a, b)| ((a[0], a[1]), (b[0], b[1]))).collect(),
        arrows: e.arrows.iter().map(|(p, f)| Arrow { at: (p[0], p[1]), vector: (f[0], f[1]) }).collect(),
        start,
        goal,
        ..Overlay::default()
    }
}

/// Whether a view of the scenario is animated: every view of a planar space, the top
/// projection of a 3D one.
fn animated_view(space: &Space, view: &View) -> bool {
    match space {
        Space::Sphere(_) | Space::Voxel(_) => view.suffix == "_top",
        _ => true,
    }
}

/// The caption of a run's animation.
fn animation_caption(space: &Space, algorithm: &str) -> String {
    match space {
        Space::Arm(_) => format!("{algorithm}: the arm moving along its path"),
        Space::Car(_) => format!("{algorithm}: the car driving its path"),
        Space::Sphere(_) | Space::Voxel(_) => format!("{algorithm}: the path growing (top view)"),
        _ => format!("{algorithm} exploring"),
    }
}

/// The animation of one run: expansions for graph search, the tree for sampling planners,
/// the robot moving for reactive ones, the body moving along the path for arms and cars
/// (the tree when a car found none), the path growing in a 3D space's top projection.
fn animation(space: &Space, scene: &Scene, o: &Overlay, opts: &GifOptions) -> pp_viz::Result<Vec<u8>> {
    match space {
        Space::Arm(_) | Space::Car(_) if 1 < o.poses.len() => return pp_viz::pose_gif(scene, o, opts),
        Space::Sphere(_) | Space::Voxel(_) => return pp_viz::path_gif(scene, o, opts),
        _ => {}
    }
    match scene {
        Scene::Grid(g) if !o.explored.is_empty() => pp_viz::exploration_gif(g, o, opts),
        _ if !o.trajectory.is_empty() => {
            // A reactive robot walks its trajectory; a chasing robot walks its path with the
            // target's trajectory shown as the plan it hunts.
            let (walk, plan) = if o.path.is_empty() { (&o.trajectory, &[][..]) } else { (&o.path, &o.trajectory[..]) };
            let steps: Vec<TrajectoryStep> = walk
                .iter()
                .map(|&robot| TrajectoryStep {
                    robot,
                    known_cells: Vec::new(),
                    known_obstacles: Vec::new(),
                    plan: plan.to_vec(),
                })
                .collect();
            let frames = pp_viz::trajectory_frames(scene, &steps, o.goal, opts)?;
            pp_viz::encode_gif(scene, &frames, opts)
        }
        _ => pp_viz::tree_gif(scene, o, opts),
    }
}

/// Writes an SVG and a GIF per query and planner (run 0), a side-by-side GIF per query of a
/// grid scenario, convergence plots, and `index.html` with the tables of
/// [`Comparison::records`]. Rendering runs on all cores.
///
/// # Errors
/// When a file cannot be written or a renderer rejects its input.
pub fn write_images(scenario: &Scenario, c: &Comparison, out: &Path) -> anyhow::Result<()> {
    let views = views(scenario)?;
    // Side-by-side expansions where they mean something: 2D grids.
    let animate = matches!(scenario.space, Space::Grid(_) | Space::Continuous(_));
    let svg_opts = SvgOptions::default();
    let gif_opts = GifOptions { max_side_px: 500, frames: 40, ..GifOptions::default() };
    let rows: Vec<&crate::compare::Row> = first_runs(c).collect();
    let next = AtomicUsize::new(0);
    let errors: Mutex<Vec<anyhow::Error>> = Mutex::new(Vec::new());
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(row) = rows.get(i) else { break };
                    let r = &row.report;
                    for view in &views {
                        let o = overlay(r, scenario, view);
                        let base = out.join(format!("{}{}", stem(r.query, &r.algorithm), view.suffix));
                        let mut result = pp_viz::write_svg(&base.with_extension("svg"), &view.scene, &o, &svg_opts);
                        if animated_view(&scenario.space, view) {
                            result = result
                                .and_then(|()| animation(&scenario.space, &view.scene, &o, &gif_opts))
                                .and_then(|gif| pp_viz::save_bytes(&base.with_extension("gif"), &gif));
                        }
                        if let Err(e) = result {
                            errors.lock().unwrap_or_else(std::sync::PoisonError::into_inner).push(e.into());
                        }
                    }
                }
            });
        }
    });
    if let Some(e) = errors.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner).pop() {
        return Err(e);
    }
    let records = c.records();
    let sections = crate::record::sections(&records);
    let table = |records: &[&Record], summary: bool| {
        let (header, rows) = crate::record::table_rows(records, summary);
        Table { header: header.into_iter().map(str::to_owned).collect(), rows }
    };
    let mut page_sections = Vec::new();
    if let Some((title, _, overall)) = sections.last().filter(|(_, runs, _)| runs.is_empty()) {
        page_sections.push(Section { title: title.clone(), tables: vec![table(overall, true)], ..Section::default() });
    }
    let side_opts = GifOptions { max_side_px: 320, frames: 40, ..GifOptions::default() };
    for (q, (title, runs, summaries)) in sections.iter().filter(|(_, runs, _)| !runs.is_empty()).enumerate() {
        let mut images = Vec::new();
        if let (true, Some(View { scene: Scene::Grid(grid_scene), .. })) = (animate, views.first()) {
            let chosen: Vec<&Report> = SIDE_BY_SIDE
                .iter()
                .filter_map(|name| first_runs(c).map(|r| &r.report).find(|r| r.query == q && r.algorithm == *name))
                .collect();
            if 2 <= chosen.len() {
                let overlays: Vec<Overlay> = chosen.iter().map(|r| overlay(r, scenario, &views[0])).collect();
                let runs: Vec<(&GridScene, &Overlay)> = overlays.iter().map(|o| (grid_scene, o)).collect();
                let gif = pp_viz::exploration_gif_side_by_side(&runs, &side_opts)?;
                let file = format!("query{q}_side_by_side.gif");
                pp_viz::save_bytes(&out.join(&file), &gif)?;
                let names: Vec<&str> = chosen.iter().map(|r| r.algorithm.as_str()).collect();
                images.push(Image { file, caption: format!("{} side by side", names.join(", ")) });
            }
        }
        // Convergence of the optimising sampling planners: best cost against time (as OMPL's
        // Planner Arena plots it), one chart per pair.
        let series: Vec<Series> = first_runs(c)
            .filter(|r| r.report.query == q && 2 <= r.report.exploration.cost_history.len())
            .map(|r| {
                let points: Vec<(f64, f64)> = r
                    .report
                    .exploration
                    .cost_history
                    .iter()
                    .map(|p| ((p.time_us.max(1)) as f64 / 1e3, p.cost))
                    .collect();
                Series::from_xy(&r.report.algorithm, &points)
            })
            .collect();
        if !series.is_empty() {
            let opts = PlotOptions {
                title: format!("{} — query {q}: best cost against time", c.scenario),
                x_label: "time (ms)".into(),
                y_label: "best path cost".into(),
                x_log: true,
                spread: Spread::Hidden,
                ..PlotOptions::default()
            };
            let file = format!("query{q}_convergence.svg");
            pp_viz::write_line_chart_svg(&out.join(&file), &series, &opts)?;
            images.push(Image { file, caption: "convergence of the optimising sampling planners".into() });
        }
        for row in first_runs(c).filter(|r| r.report.query == q) {
            let st = stem(q, &row.report.algorithm);
            for view in &views {
                let caption = format!("{}{}", row.report.algorithm, view.suffix.replace('_', " — "));
                images.push(Image { file: format!("{st}{}.svg", view.suffix), caption });
            }
            for view in views.iter().filter(|v| animated_view(&scenario.space, v)) {
                let caption = animation_caption(&scenario.space, &row.report.algorithm);
                images.push(Image { file: format!("{st}{}.gif", view.suffix), caption });
            }
        }
        let mut tables = vec![table(runs, false)];
        if !summaries.is_empty() {
            tables.push(table(summaries, true));
        }
        page_sections.push(Section { title: title.clone(), tables, images, ..Section::default() });
    }
    let page = Page { title: format!("pp comparison on {}", c.scenario), sections: page_sections };
    pp_viz::write_index(out, &page).with_context(|| format!("writing {}/index.html", out.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use pp_facade::RunOptions;

    #[test]
    fn images_are_well_formed_and_the_index_links_only_existing_files() {
        let text = "[map]\nascii_inline = \"......\\n.####.\\n......\\n..#...\\n\"\n[[query]]\nstart = [0, 0]\ngoal = [5, 3]\n[[query]]\nstart = [5, 0]\ngoal = [0, 3]\n";
        let scenario = Scenario::parse(text, Path::new("tiny.toml")).unwrap();
        let c = crate::compare::compare(
            &scenario,
            &[],
            &RunOptions { record: true, ..RunOptions::default() },
            1,
            |_, _| {},
        )
        .unwrap();
        let out = std::env::temp_dir().join(format!("pp-compare-test-{}", std::process::id()));
        std::fs::create_dir_all(&out).unwrap();
        write_images(&scenario, &c, &out).unwrap();
        let html = std::fs::read_to_string(out.join("index.html")).unwrap();
        let mut linked = 0;
        for piece in html.split("src=\"").skip(1) {
            let file = &piece[..piece.find('"').unwrap()];
            assert!(out.join(file).exists(), "index.html links missing {file}");
            linked += 1;
        }
        // Per pair: a side-by-side animation, then an SVG and a GIF per planner.
        // Plus a convergence plot for each pair where an optimising planner improved.
        let plots: Vec<_> =
            (0..2).map(|q| out.join(format!("query{q}_convergence.svg"))).filter(|p| p.exists()).collect();
        for p in &plots {
            roxmltree::Document::parse(&std::fs::read_to_string(p).unwrap()).unwrap();
        }
        assert_eq!(linked, 2 * (1 + 2 * c.planners.len()) + plots.len());
        for r in &c.rows {
            let base = out.join(stem(r.report.query, &r.report.algorithm));
            let svg = std::fs::read_to_string(base.with_extension("svg")).unwrap();
            let doc = roxmltree::Document::parse(&svg).unwrap();
            assert_eq!(doc.root_element().tag_name().name(), "svg");
            assert!(doc.descendants().any(|n| n.tag_name().name() == "polyline"), "the path is drawn");
            let file = std::fs::File::open(base.with_extension("gif")).unwrap();
            let mut decoder = gif::DecodeOptions::new().read_info(file).unwrap();
            let mut frames = 0;
            while decoder.read_next_frame().unwrap().is_some() {
                frames += 1;
            }
            let expanded = &r.report.exploration.expanded;
            if expanded.is_empty() {
                // Trees and trajectories: at least one frame of growth and the final frame.
                assert!(2 <= frames, "{}: {frames} frames", r.report.algorithm);
            } else {
                // One frame per chunk of expansions plus the final frame with the path.
                let chunk = pp_viz::chunk_size(expanded.len(), 40);
                assert_eq!(frames, expanded.len().div_ceil(chunk) + 1, "{}", r.report.algorithm);
            }
        }
        std::fs::remove_dir_all(&out).unwrap();
    }

    /// Frames of a GIF file, after checking its header.
    fn gif_frames(file: &Path) -> usize {
        let bytes = std::fs::read(file).unwrap();
        assert_eq!(&bytes[..6], b"GIF89a", "{}", file.display());
        let mut decoder = gif::DecodeOptions::new().read_info(&bytes[..]).unwrap();
        assert!(0 < decoder.width() && 0 < decoder.height());
        let mut frames = 0;
        while decoder.read_next_frame().unwrap().is_some() {
            frames += 1;
        }
        frames
    }

    /// `compare` with pictures on a 3D world, a voxel map and an arm: top and side SVGs for
    /// the 3D spaces, the arm drawn at poses, an animation per run (the path growing in the
    /// top view, the arm moving), every linked file written.
    #[test]
    fn pictures_of_3d_worlds_voxel_maps_and_arms() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenarios");
        let cases: [(&str, &[&str], &[&str]); 3] = [
            ("wall3d.toml", &["rrt-connect"], &["_top", "_side"]),
            ("voxel.toml", &["astar", "bfs"], &["_top", "_side"]),
            ("arm5.toml", &["rrt-connect"], &[""]),
        ];
        for (file, names, suffixes) in cases {
            let scenario = Scenario::load(&root.join(file)).unwrap();
            let names: Vec<String> = names.iter().map(|n| (*n).to_owned()).collect();
            let options = RunOptions { record: true, ..RunOptions::default() };
            let c = crate::compare::compare(&scenario, &names, &options, 1, |_, _| {}).unwrap();
            let out = std::env::temp_dir().join(format!("pp-compare-3d-{}-{file}", std::process::id()));
            std::fs::create_dir_all(&out).unwrap();
            write_images(&scenario, &c, &out).unwrap();
            let html = std::fs::read_to_string(out.join("index.html")).unwrap();
            let linked: Vec<&str> = html.split("src=\"").skip(1).map(|p| &p[..p.find('"').unwrap()]).collect();
            assert!(linked.iter().all(|f| out.join(f).exists()), "{file}: {linked:?}");
            for r in &c.rows {
                // One animation per run: the top view of a 3D space, the arm's only view.
                let gif = format!("{}{}.gif", stem(r.report.query, &r.report.algorithm), suffixes[0]);
                assert!(linked.contains(&gif.as_str()), "{file}: {gif} not linked");
                assert!(2 <= gif_frames(&out.join(&gif)), "{file}: {gif} is not animated");
                if let Some(side) = suffixes.get(1) {
                    let name = format!("{}{side}.gif", stem(r.report.query, &r.report.algorithm));
                    assert!(!out.join(name).exists(), "{file}: the side view is not animated");
                }
                for suffix in suffixes {
                    let name = format!("{}{suffix}.svg", stem(r.report.query, &r.report.algorithm));
                    assert!(linked.contains(&name.as_str()), "{file}: {name} not linked");
                    let svg = std::fs::read_to_string(out.join(&name)).unwrap();
                    let doc = roxmltree::Document::parse(&svg).unwrap();
                    let path =
                        doc.descendants().find(|n| n.attribute("id") == Some("path")).expect("the path is drawn");
                    assert!(path.attribute("points").is_some_and(|p| p.split(' ').count() >= 2));
                    let poses = doc.descendants().find(|n| n.attribute("id") == Some("poses"));
                    if file == "arm5.toml" {
                        let n =
                            poses.expect("the arm is drawn").children().filter(|c| c.has_tag_name("polyline")).count();
                        assert!((MIN_POSES..=MAX_POSES).contains(&n), "{n} poses");
                    } else {
                        assert!(poses.is_none());
                    }
                }
            }
            std::fs::remove_dir_all(&out).unwrap();
        }
    }

    /// The vertices of a `points` attribute.
    fn vertices(node: roxmltree::Node<'_, '_>) -> Vec<(f64, f64)> {
        node.attribute("points")
            .unwrap()
            .split(' ')
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect()
    }

    /// The corners of a `length × width` rectangle whose reference point, `rear` in front of
    /// its rear edge on the centre line, is at `pose`: computed here from the definition, not
    /// with the footprint's own code.
    fn rectangle(length: f64, width: f64, rear: f64, pose: [f64; 3]) -> Vec<(f64, f64)> {
        let (s, c) = pose[2].sin_cos();
        [(-rear, -0.5 * width), (length - rear, -0.5 * width), (length - rear, 0.5 * width), (-rear, 0.5 * width)]
            .iter()
            .map(|&(a, b)| (pose[0] + a * c - b * s, pose[1] + a * s + b * c))
            .collect()
    }

    /// Car runs (on a grid map and in a world, Hybrid A* and sampling planners): the map, the
    /// path, the footprint at poses from the start pose to the goal pose (checked vertex by
    /// vertex in the SVG), the tree where recorded, and the car driving in the GIF.
    #[test]
    fn car_pictures_draw_the_footprint_at_the_start_and_goal_poses() {
        let grid = "[map]\nascii_inline = \"\"\"\n....................\n....................\n....................\n........####........\n........####........\n....................\n....................\n....................\n\"\"\"\n[robot]\nfootprint = [2.0, 1.2, 0.5]\nmin_turning_radius = 2.0\nreverse = true\n[[query]]\nstart = [3.5, 4.0, 0.0]\ngoal = [16.5, 4.0, 3.14159]\n";
        let world = "[world]\nbounds = [0, 0, 20, 10]\nrects = [[8, 3, 12, 7]]\n[robot]\nfootprint = [2.0, 1.0]\nmin_turning_radius = 1.5\n[[query]]\nstart = [3, 5, 1.5707963]\ngoal = [16, 5, -1.5707963]\n";
        for (name, text, planners) in [
            ("grid", grid, &["hybrid-astar", "rrt-connect", "rrt-star"][..]),
            ("world", world, &["rrt", "rrt-connect"][..]),
        ] {
            let scenario = Scenario::parse(text, Path::new(&format!("car_{name}.toml"))).unwrap();
            let Space::Car(car) = &scenario.space else { panic!("a car scenario") };
            let names: Vec<String> = planners.iter().map(|n| (*n).to_owned()).collect();
            let options = RunOptions { record: true, ..RunOptions::default() };
            let c = crate::compare::compare(&scenario, &names, &options, 1, |_, _| {}).unwrap();
            let out = std::env::temp_dir().join(format!("pp-compare-car-{}-{name}", std::process::id()));
            std::fs::create_dir_all(&out).unwrap();
            write_images(&scenario, &c, &out).unwrap();
            let html = std::fs::read_to_string(out.join("index.html")).unwrap();
            let linked: Vec<&str> = html.split("src=\"").skip(1).map(|p| &p[..p.find('"').unwrap()]).collect();
            assert!(linked.iter().all(|f| out.join(f).exists()), "{name}: {linked:?}");
            let fp = &car.footprint;
            let q = car.queries[0];
            for r in &c.rows {
                assert!(r.report.solved, "{name}: {} solves the open query", r.report.algorithm);
                let st = stem(0, &r.report.algorithm);
                assert!(
                    linked.contains(&format!("{st}.svg").as_str()) && linked.contains(&format!("{st}.gif").as_str())
                );
                let svg = std::fs::read_to_string(out.join(format!("{st}.svg"))).unwrap();
                let doc = roxmltree::Document::parse(&svg).unwrap();
                assert!(doc.descendants().any(|n| n.attribute("id") == Some("walls")), "the map is drawn");
                let path = doc.descendants().find(|n| n.attribute("id") == Some("path")).expect("the path is drawn");
                assert!(10 <= vertices(path).len());
                let poses: Vec<Vec<(f64, f64)>> = doc
                    .descendants()
                    .find(|n| n.attribute("id") == Some("poses"))
                    .expect("footprints are drawn")
                    .children()
                    .filter(|n| n.has_tag_name("polyline"))
                    .map(vertices)
                    .collect();
                assert!(3 <= poses.len() && poses.len() <= MAX_CAR_POSES, "{} poses", poses.len());
                for (pose, want) in [(&poses[0], q.start), (&poses[poses.len() - 1], q.goal)] {
                    let corners = rectangle(fp.length(), fp.width(), fp.rear_offset(), want);
                    assert_eq!(pose.len(), 5, "a closed rectangle");
                    assert_eq!(pose[0], pose[4]);
                    for (got, want) in pose.iter().zip(&corners) {
                        // The SVG writes 3 decimals; the path ends at the goal within 1e-9.
                        assert!((got.0 - want.0).abs() < 2e-3 && (got.1 - want.1).abs() < 2e-3, "{got:?} {want:?}");
                    }
                }
                // Every drawn footprint is a length × width rectangle.
                for pose in &poses {
                    let side = |a: (f64, f64), b: (f64, f64)| (b.0 - a.0).hypot(b.1 - a.1);
                    assert!((side(pose[0], pose[1]) - fp.length()).abs() < 5e-3);
                    assert!((side(pose[1], pose[2]) - fp.width()).abs() < 5e-3);
                }
                if r.report.algorithm != "hybrid-astar" {
                    assert!(doc.descendants().any(|n| n.attribute("id") == Some("tree")), "the tree is drawn");
                }
                assert!(2 <= gif_frames(&out.join(format!("{st}.gif"))));
            }
            std::fs::remove_dir_all(&out).unwrap();
        }
    }
}
