//! pp-sampling beside OMPL, each side with its own defaults (`benches/ompl/README.md`).
//!
//! `cargo bench -p pp-sampling --bench ompl_compare` runs every planner with its default
//! configuration on 2D worlds of three sizes, a 2D maze and forest, a 3D wall with a hole and
//! the 5-link arm, over `PP_BENCH_SEEDS` seeds (default 10), and prints one table row per
//! problem and planner: solved runs, median time to first solution (RRT and RRT-Connect stop
//! there, within 10 s), and for the anytime planners the median best cost after 0.1 s and after
//! 1 s (one 1 s run each, the 0.1 s cost read from its cost history). It writes the problems to
//! `PP_OMPL_FIXTURES_OUT` (default `/tmp/pp_ompl_fixtures.txt`) for the peer `ompl_compare.cpp`,
//! which prints the same rows for OMPL's planners. Every returned path passed the planner's own
//! final re-check; the bench also re-checks it with the space. `cargo test --benches` runs one
//! seed of one problem with 20 ms budgets as a smoke test.
//!
//! `PP_BENCH_ONLY=name,...` and `PP_BENCH_PLANNERS=rrt-star,...` restrict the problems and
//! planners. On the 2D worlds the last column is the median final cost over the exact optimum
//! of pp's visibility graph (obstacles grown by the disc, circles as 256-gons, so the reference
//! is within 0.01% above the true optimum).

#[path = "../tests/common/mod.rs"]
mod common;

use common::arm::{GOAL, RESOLUTION, START, seed_scene};
use pp_geometry::{JointLimits, Obstacle2, PlanarArm, VisibilityConfig, VisibilityGraph, World2, World3};
use pp_sampling::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write as _;
use std::time::Duration;

/// A 2D problem: world, disc radius, start, goal.
struct P2 {
    name: String,
    world: World2,
    radius: f64,
    start: [f64; 2],
    goal: [f64; 2],
}

/// The wall with a gap of issue 15, scaled to a `size` × `size` square.
fn wall_gap(size: f64) -> P2 {
    let s = size / 100.0;
    let world = World2::builder([0.0, 0.0, size, size])
        .rect([48.0 * s, 0.0], [52.0 * s, 80.0 * s])
        .rect([48.0 * s, 86.0 * s], [52.0 * s, size])
        .build()
        .unwrap();
    P2 { name: format!("gap{size}"), world, radius: 0.5 * s, start: [10.0 * s, 50.0 * s], goal: [90.0 * s, 50.0 * s] }
}

/// Serpentine maze: four walls, each with a 3-wide passage at alternating ends.
fn maze() -> P2 {
    let mut b = World2::builder([0.0, 0.0, 100.0, 100.0]);
    for (k, x) in [20.0, 40.0, 60.0, 80.0].into_iter().enumerate() {
        b = if k % 2 == 0 { b.rect([x - 1.0, 0.0], [x + 1.0, 97.0]) } else { b.rect([x - 1.0, 3.0], [x + 1.0, 100.0]) };
    }
    P2 { name: "maze100".into(), world: b.build().unwrap(), radius: 0.5, start: [5.0, 5.0], goal: [95.0, 5.0] }
}

/// 200 circles of radius 1 to 3 at seeded random places, none covering start or goal.
fn forest() -> P2 {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let (start, goal) = ([2.0, 2.0], [98.0, 98.0]);
    let mut b = World2::builder([0.0, 0.0, 100.0, 100.0]);
    let mut n = 0;
    while n < 200 {
        let c = [rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)];
        let r: f64 = rng.random_range(1.0..3.0);
        let clear = |p: [f64; 2]| (p[0] - c[0]).hypot(p[1] - c[1]) > r + 1.5;
        if clear(start) && clear(goal) {
            b = b.circle(c, r);
            n += 1;
        }
    }
    P2 { name: "forest100".into(), world: b.build().unwrap(), radius: 0.5, start, goal }
}

/// 3D wall x in [45, 55] with a 10 × 10 hole around (50, 70, 70); sphere radius 0.5.
/// Axis-aligned boxes as (min, max) corners.
type Boxes3 = Vec<([f64; 3], [f64; 3])>;

fn wall_hole_3d() -> (World3, Boxes3) {
    let x = (45.0, 55.0);
    let boxes = vec![
        ([x.0, -1.0, -1.0], [x.1, 65.0, 101.0]),
        ([x.0, 75.0, -1.0], [x.1, 101.0, 101.0]),
        ([x.0, 65.0, -1.0], [x.1, 75.0, 65.0]),
        ([x.0, 65.0, 75.0], [x.1, 75.0, 101.0]),
    ];
    let world =
        boxes.iter().fold(World3::builder([0.0, 0.0, 0.0, 100.0, 100.0, 100.0]), |b, (lo, hi)| b.cuboid(*lo, *hi));
    (world.build().unwrap(), boxes)
}
const HOLE_START: [f64; 3] = [10.0, 30.0, 30.0];
const HOLE_GOAL: [f64; 3] = [90.0, 30.0, 30.0];

const PLANNERS: [&str; 7] = ["rrt", "rrt-connect", "rrt-star", "informed-rrt-star", "bit-star", "abit-star", "-"];

/// One run of `planner` with its default configuration, the anytime ones for `budget`.
fn run<const D: usize, S: StateSpace<D>>(
    planner: &str,
    space: &S,
    s: [f64; D],
    g: [f64; D],
    seed: u64,
    budget: Duration,
    first_budget: Duration,
) -> SamplingResult<D> {
    let anytime = Termination::iterations(u64::MAX).with_time(budget);
    let first = Termination::iterations(u64::MAX).with_time(first_budget);
    match planner {
        "rrt" => rrt(space, s, g, &RrtConfig { termination: first, ..Default::default() }, seed),
        "rrt-connect" => rrt_connect(space, s, g, &RrtConnectConfig { termination: first, ..Default::default() }, seed),
        "rrt-star" => rrt_star(space, s, g, &RrtStarConfig { termination: anytime, ..Default::default() }, seed),
        "informed-rrt-star" => {
            informed_rrt_star(space, s, g, &RrtStarConfig { termination: anytime, ..Default::default() }, seed)
        }
        "bit-star" => bit_star(space, s, g, &BitStarConfig { termination: anytime, ..Default::default() }, seed),
        _ => abit_star(space, s, g, &AbitStarConfig { termination: anytime, ..Default::default() }, seed),
    }
    .unwrap()
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The best cost at `us` microseconds into the run (∞ before the first solution).
fn cost_at(r: &SamplingStats, us: u64) -> f64 {
    r.cost_history.iter().take_while(|p| p.time_us <= us).last().map_or(f64::INFINITY, |p| p.cost)
}

/// Whether the comma-separated list in the environment variable `var` (absent: everything)
/// names `name`.
fn selected(var: &str, name: &str) -> bool {
    std::env::var(var).map_or(true, |list| list.split(',').any(|x| x == name))
}

/// The shortest start-goal distance in pp's visibility graph of the world grown by `radius`
/// (O(n²) Dijkstra).
fn visibility_optimum(world: &World2, radius: f64, start: [f64; 2], goal: [f64; 2]) -> f64 {
    let config = VisibilityConfig { circle_segments: 256, ..VisibilityConfig::default() };
    let mut g = VisibilityGraph::from_world(world, radius, &config).unwrap();
    let s = g.insert_point(start);
    let t = g.insert_point(goal);
    let n = g.n_nodes();
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[s] = 0.0;
    while let Some(u) = (0..n).filter(|&i| !done[i] && dist[i].is_finite()).min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
    {
        done[u] = true;
        for &(v, w) in g.neighbors(u) {
            dist[v] = dist[v].min(dist[u] + w);
        }
    }
    dist[t]
}

#[allow(clippy::too_many_arguments)]
fn row<const D: usize, S: StateSpace<D>>(
    problem: &str,
    space: &S,
    s: [f64; D],
    g: [f64; D],
    seeds: u64,
    (budget, first_budget): (Duration, Duration),
    optimum: Option<f64>,
) {
    if !selected("PP_BENCH_ONLY", problem) {
        return;
    }
    for planner in PLANNERS.iter().filter(|p| **p != "-" && selected("PP_BENCH_PLANNERS", p)) {
        let runs: Vec<SamplingResult<D>> =
            (0..seeds).map(|seed| run(planner, space, s, g, seed, budget, first_budget)).collect();
        for r in &runs {
            if let Some(p) = &r.path {
                assert!(p.states.windows(2).all(|w| space.motion_valid(&w[0], &w[1])), "{problem} {planner}");
            }
        }
        let solved = runs.iter().filter(|r| r.path.is_some()).count();
        let first = median(runs.iter().filter_map(|r| r.stats.first_solution_us.map(|t| t as f64)).collect());
        let short_us = (budget.as_micros() / 10) as u64;
        let (c_short, c_long) = if matches!(*planner, "rrt" | "rrt-connect") {
            (f64::NAN, median(runs.iter().filter_map(|r| r.stats.final_cost).collect()))
        } else {
            (
                median(runs.iter().map(|r| cost_at(&r.stats, short_us)).collect()),
                median(runs.iter().map(|r| r.stats.final_cost.unwrap_or(f64::INFINITY)).collect()),
            )
        };
        let ratio = optimum.map_or(String::from("-"), |o| format!("{:.4}", c_long / o));
        println!(
            "| {problem} | {planner} | {solved}/{seeds} | {:.3} | {c_short:.3} | {c_long:.3} | {ratio} |",
            first / 1000.0
        );
    }
}

fn dump(p2: &[P2], hole: &[([f64; 3], [f64; 3])], path: &str) {
    let mut out = String::new();
    for f in p2 {
        let b = f.world.bounds();
        writeln!(out, "problem {} 2", f.name).unwrap();
        writeln!(out, "bounds {} {} {} {}", b[0], b[1], b[2], b[3]).unwrap();
        writeln!(out, "radius {}", f.radius).unwrap();
        writeln!(out, "start {} {}", f.start[0], f.start[1]).unwrap();
        writeln!(out, "goal {} {}", f.goal[0], f.goal[1]).unwrap();
        for o in f.world.obstacles() {
            match o {
                Obstacle2::Rect { min, max } => writeln!(out, "rect {} {} {} {}", min[0], min[1], max[0], max[1]),
                Obstacle2::Circle { center, radius } => writeln!(out, "circle {} {} {}", center[0], center[1], radius),
                Obstacle2::Polygon(_) => unreachable!("rectangles and circles only"),
            }
            .unwrap();
        }
        writeln!(out, "end").unwrap();
    }
    writeln!(out, "problem wall_hole_3d 3\nbounds 0 0 0 100 100 100\nradius 0.5").unwrap();
    writeln!(
        out,
        "start {} {} {}\ngoal {} {} {}",
        HOLE_START[0], HOLE_START[1], HOLE_START[2], HOLE_GOAL[0], HOLE_GOAL[1], HOLE_GOAL[2]
    )
    .unwrap();
    for (lo, hi) in hole {
        writeln!(out, "cuboid {} {} {} {} {} {}", lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]).unwrap();
    }
    writeln!(out, "end").unwrap();
    let a = seed_scene();
    writeln!(out, "problem arm5 5\nbounds {} {}", a.limits.0, a.limits.1).unwrap();
    writeln!(out, "radius {}\nresolution {}", a.link_radius, RESOLUTION).unwrap();
    writeln!(out, "base {} {}", a.base[0], a.base[1]).unwrap();
    let join = |v: &[f64]| v.iter().map(f64::to_string).collect::<Vec<_>>().join(" ");
    writeln!(out, "links {}\nstart {}\ngoal {}", join(&a.links), join(&START), join(&GOAL)).unwrap();
    for (lo, hi) in &a.rects {
        writeln!(out, "rect {} {} {} {}", lo[0], lo[1], hi[0], hi[1]).unwrap();
    }
    writeln!(out, "end").unwrap();
    std::fs::write(path, out).unwrap();
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let seeds: u64 = std::env::var("PP_BENCH_SEEDS").ok().and_then(|s| s.parse().ok()).unwrap_or(10);
    let (seeds, budgets) = if full {
        (seeds, (Duration::from_secs(1), Duration::from_secs(10)))
    } else {
        (1, (Duration::from_millis(20), Duration::from_millis(200)))
    };
    let p2 = if full {
        vec![wall_gap(20.0), wall_gap(100.0), wall_gap(400.0), maze(), forest()]
    } else {
        vec![wall_gap(20.0)]
    };
    let (w3, hole) = wall_hole_3d();
    let path = std::env::var("PP_OMPL_FIXTURES_OUT").unwrap_or_else(|_| "/tmp/pp_ompl_fixtures.txt".into());
    dump(&p2, &hole, &path);
    println!(
        "pp-sampling, defaults, {seeds} seeds; anytime planners {:?} (cost also read at a tenth of it)",
        budgets.0
    );
    println!(
        "| problem | planner | solved | median first solution (ms) | median cost at 0.1 budget | median final cost | final / visibility optimum |"
    );
    println!("|---|---|---|---|---|---|---|");
    for f in &p2 {
        let space = DiscSpace::new(&f.world, f.radius).unwrap();
        let optimum =
            selected("PP_BENCH_ONLY", &f.name).then(|| visibility_optimum(&f.world, f.radius, f.start, f.goal));
        row(&f.name, &space, f.start, f.goal, seeds, budgets, optimum);
    }
    if !full {
        return;
    }
    let space = SphereSpace::new(&w3, 0.5).unwrap();
    row("wall_hole_3d", &space, HOLE_START, HOLE_GOAL, seeds, budgets, None);
    let a = seed_scene();
    let arm =
        PlanarArm::new(a.base, &a.links, JointLimits::All([a.limits.0, a.limits.1]), a.link_radius, false).unwrap();
    let world =
        a.rects.iter().fold(World2::builder([-6.0, -6.0, 6.0, 6.0]), |b, (lo, hi)| b.rect(*lo, *hi)).build().unwrap();
    let space = ArmSpace::<5>::with_resolution(&arm, &world, RESOLUTION).unwrap(); // as the OMPL peer checks it
    row("arm5", &space, START, GOAL, seeds, budgets, None);
}
