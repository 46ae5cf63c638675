//! Pictures, animations and the HTML index of `cargo xtask compare`, drawn with pp-viz.

use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Context as _;
use pp_facade::geometry::Obstacle2;
use pp_facade::{PathFrame, Report, Scenario, Space};
use pp_viz::{
    Arrow, ContinuousScene, GifOptions, GridScene, Image, Obstacle, Overlay, Page, PlotOptions, Scene, Section, Series,
    Spread, SvgOptions, Table, TrajectoryStep,
};

use crate::compare::Comparison;

/// Planners shown together in the side-by-side animation of each pair, when they ran.
const SIDE_BY_SIDE: [&str; 4] = ["dijkstra", "astar", "bidirectional-astar", "jps"];

/// File-name stem of a pair and planner.
pub fn stem(query: usize, algorithm: &str) -> String {
    format!("pair{query}_{algorithm}")
}

/// The scene of a scenario: the raw grid, or the continuous world's obstacles.
fn scene(scenario: &Scenario) -> anyhow::Result<Scene> {
    Ok(match &scenario.space {
        Space::Grid(g) => {
            let grid = &g.raw_grid;
            let blocked = (0..grid.n_cells()).map(|i| grid.is_blocked_index(i)).collect();
            GridScene::new(grid.width(), grid.height(), blocked)?.into()
        }
        Space::Continuous(c) => {
            let [x0, y0, x1, y1] = c.world.bounds();
            let mut obstacles: Vec<Obstacle> = c
                .world
                .obstacles()
                .iter()
                .map(|o| match o {
                    Obstacle2::Rect { min, max } => Obstacle::Rect { min: (min[0], min[1]), max: (max[0], max[1]) },
                    Obstacle2::Circle { center, radius } => {
                        Obstacle::Circle { centre: (center[0], center[1]), radius: *radius }
                    }
                    Obstacle2::Polygon(p) => Obstacle::Polygon(p.vertices().iter().map(|v| (v[0], v[1])).collect()),
                })
                .collect();
            for m in &c.moving {
                obstacles.push(Obstacle::Circle { centre: (m.center[0], m.center[1]), radius: m.radius });
            }
            ContinuousScene { min: (x0, y0), max: (x1, y1), obstacles, y_up: true }.into()
        }
    })
}

/// Start and goal markers of a query.
type Endpoints = (Option<pp_viz::Point>, Option<pp_viz::Point>);

fn endpoints(scenario: &Scenario, query: usize) -> Endpoints {
    match &scenario.space {
        Space::Grid(g) => {
            let (s, t) = g.queries[query];
            (Some((f64::from(s.x) + 0.5, f64::from(s.y) + 0.5)), Some((f64::from(t.x) + 0.5, f64::from(t.y) + 0.5)))
        }
        Space::Continuous(c) => {
            let q = &c.queries[query];
            (Some((q.start[0], q.start[1])), Some((q.goal[0], q.goal[1])))
        }
    }
}

fn overlay(report: &Report, scenario: &Scenario) -> Overlay {
    // Grid planners report cells; the picture wants cell centres.
    let shift = if report.frame == PathFrame::Cells { 0.5 } else { 0.0 };
    let points: Vec<(f64, f64)> = report.path.iter().map(|p| (p[0] + shift, p[1] + shift)).collect();
    let family = pp_facade::planner(&report.algorithm).map_or("", |p| p.family);
    let (start, goal) = endpoints(scenario, report.query);
    let e = &report.exploration;
    // Reactive runs are trajectories; a chase draws the robot's path and the target's.
    let trajectory = match family {
        "reactive" => points.clone(),
        "chase" => e.trajectory.iter().map(|p| (p[0], p[1])).collect(),
        _ => Vec::new(),
    };
    Overlay {
        title: format!("{} — pair {} — {}", scenario.name, report.query, report.algorithm),
        explored: e.expanded.clone(),
        path: if family == "reactive" { Vec::new() } else { points },
        trajectory,
        tree_edges: e.tree.iter().map(|(a, b)| ((a[0], a[1]), (b[0], b[1]))).collect(),
        arrows: e.arrows.iter().map(|(p, f)| Arrow { at: (p[0], p[1]), vector: (f[0], f[1]) }).collect(),
        start,
        goal,
    }
}

/// The animation of one run: expansions for graph search, the tree for sampling planners,
/// the robot moving for reactive ones.
fn animation(scene: &Scene, o: &Overlay, opts: &GifOptions) -> pp_viz::Result<Vec<u8>> {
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

/// Writes an SVG and a GIF per pair and planner, a side-by-side GIF per pair of a grid
/// scenario, and `index.html` with the tables. Rendering runs on all cores.
///
/// # Errors
/// When a file cannot be written or a renderer rejects its input.
pub fn write_images(scenario: &Scenario, c: &Comparison, out: &Path) -> anyhow::Result<()> {
    let scene = scene(scenario)?;
    let svg_opts = SvgOptions::default();
    let gif_opts = GifOptions { max_side_px: 500, frames: 40, ..GifOptions::default() };
    let next = AtomicUsize::new(0);
    let errors: Mutex<Vec<anyhow::Error>> = Mutex::new(Vec::new());
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(row) = c.rows.get(i) else { break };
                    let r = &row.report;
                    let o = overlay(r, scenario);
                    let base = out.join(stem(r.query, &r.algorithm));
                    let result = pp_viz::write_svg(&base.with_extension("svg"), &scene, &o, &svg_opts)
                        .and_then(|()| animation(&scene, &o, &gif_opts))
                        .and_then(|gif| pp_viz::save_bytes(&base.with_extension("gif"), &gif));
                    if let Err(e) = result {
                        errors.lock().unwrap_or_else(std::sync::PoisonError::into_inner).push(e.into());
                    }
                }
            });
        }
    });
    if let Some(e) = errors.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner).pop() {
        return Err(e);
    }
    let n_pairs = c.optimal.len();
    let mut sections = Vec::new();
    let (per_pair, avg) = crate::compare::table_strings(c);
    sections.push(Section {
        title: format!("Average over {n_pairs} pairs"),
        tables: vec![Table { header: crate::compare::HEADER.map(str::to_owned).to_vec(), rows: avg }],
        ..Section::default()
    });
    let side_opts = GifOptions { max_side_px: 320, frames: 40, ..GifOptions::default() };
    for (q, (title, rows)) in per_pair.into_iter().enumerate() {
        let mut images = Vec::new();
        if let Scene::Grid(grid_scene) = &scene {
            let chosen: Vec<&Report> = SIDE_BY_SIDE
                .iter()
                .filter_map(|name| c.rows.iter().map(|r| &r.report).find(|r| r.query == q && r.algorithm == *name))
                .collect();
            if 2 <= chosen.len() {
                let overlays: Vec<Overlay> = chosen.iter().map(|r| overlay(r, scenario)).collect();
                let runs: Vec<(&GridScene, &Overlay)> = overlays.iter().map(|o| (grid_scene, o)).collect();
                let gif = pp_viz::exploration_gif_side_by_side(&runs, &side_opts)?;
                let file = format!("pair{q}_side_by_side.gif");
                pp_viz::save_bytes(&out.join(&file), &gif)?;
                let names: Vec<&str> = chosen.iter().map(|r| r.algorithm.as_str()).collect();
                images.push(Image { file, caption: format!("{} side by side", names.join(", ")) });
            }
        }
        // Convergence of the optimising sampling planners: best cost against iterations.
        let series: Vec<Series> = c
            .rows
            .iter()
            .filter(|r| r.report.query == q && 2 <= r.report.exploration.cost_history.len())
            .map(|r| {
                let points: Vec<(f64, f64)> =
                    r.report.exploration.cost_history.iter().map(|&(i, cost)| ((i.max(1)) as f64, cost)).collect();
                Series::from_xy(&r.report.algorithm, &points)
            })
            .collect();
        if !series.is_empty() {
            let opts = PlotOptions {
                title: format!("{} — pair {q}: best cost against iterations", c.scenario),
                x_label: "iteration".into(),
                y_label: "best path cost".into(),
                x_log: true,
                spread: Spread::Hidden,
                ..PlotOptions::default()
            };
            let file = format!("pair{q}_convergence.svg");
            pp_viz::write_line_chart_svg(&out.join(&file), &series, &opts)?;
            images.push(Image { file, caption: "convergence of the optimising sampling planners".into() });
        }
        for row in c.rows.iter().filter(|r| r.report.query == q) {
            let st = stem(q, &row.report.algorithm);
            images.push(Image { file: format!("{st}.svg"), caption: row.report.algorithm.clone() });
            images.push(Image { file: format!("{st}.gif"), caption: format!("{} exploring", row.report.algorithm) });
        }
        sections.push(Section {
            title,
            tables: vec![Table { header: crate::compare::HEADER.map(str::to_owned).to_vec(), rows }],
            images,
            ..Section::default()
        });
    }
    let page = Page { title: format!("pp comparison on {}", c.scenario), sections };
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
            (0..2).map(|q| out.join(format!("pair{q}_convergence.svg"))).filter(|p| p.exists()).collect();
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
}
