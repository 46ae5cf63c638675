//! Benchmarks of every planner on fixture worlds.
//!
//! `cargo bench -p pp-sampling --bench planners` first prints, per fixture and planner, the
//! success rate, the median time to first solution and the median final cost over
//! `PP_BENCH_SEEDS` seeds (default 21), then divan times whole calls (seed rotating per call).
//! The optimising planners run a fixed iteration budget; RRT and RRT-Connect stop at the first
//! solution. `cargo test --benches` runs every bench once as a smoke test.

#[path = "../tests/common/mod.rs"]
mod common;

use common::arm::{GOAL, RESOLUTION, START, STEP, seed_scene};
use pp_geometry::{JointLimits, PlanarArm, World2, World3};
use pp_sampling::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::LazyLock;
use std::sync::atomic::{AtomicU64, Ordering};

/// A 2D fixture: world, robot radius, start, goal, steering step.
struct Fixture2 {
    name: &'static str,
    world: World2,
    radius: f64,
    start: [f64; 2],
    goal: [f64; 2],
    step: f64,
}

fn open_field() -> Fixture2 {
    let world = World2::builder([0.0, 0.0, 100.0, 100.0]).build().unwrap();
    Fixture2 { name: "open_field", world, radius: 0.5, start: [5.0, 5.0], goal: [95.0, 95.0], step: 5.0 }
}

fn wall_gap() -> Fixture2 {
    // The gap (y in [80, 86]) is far from the straight line y = 50 between start and goal.
    let world = World2::builder([0.0, 0.0, 100.0, 100.0])
        .rect([48.0, 0.0], [52.0, 80.0])
        .rect([48.0, 86.0], [52.0, 100.0])
        .build()
        .unwrap();
    Fixture2 { name: "wall_gap", world, radius: 0.5, start: [10.0, 50.0], goal: [90.0, 50.0], step: 5.0 }
}

/// Serpentine maze: four walls, each with a 3-wide passage at alternating ends.
fn maze() -> Fixture2 {
    let mut b = World2::builder([0.0, 0.0, 100.0, 100.0]);
    for (k, x) in [20.0, 40.0, 60.0, 80.0].into_iter().enumerate() {
        b = if k % 2 == 0 { b.rect([x - 1.0, 0.0], [x + 1.0, 97.0]) } else { b.rect([x - 1.0, 3.0], [x + 1.0, 100.0]) };
    }
    Fixture2 { name: "maze", world: b.build().unwrap(), radius: 0.5, start: [5.0, 5.0], goal: [95.0, 5.0], step: 5.0 }
}

/// 200 circles of radius 1 to 3 at seeded random places, none covering start or goal.
fn forest() -> Fixture2 {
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
    Fixture2 { name: "forest200", world: b.build().unwrap(), radius: 0.5, start, goal, step: 5.0 }
}

static FIXTURES2: LazyLock<Vec<Fixture2>> = LazyLock::new(|| vec![open_field(), wall_gap(), maze(), forest()]);
const NAMES2: [&str; 4] = ["open_field", "wall_gap", "maze", "forest200"];
static SEED: AtomicU64 = AtomicU64::new(0);

fn fixture2(name: &str) -> &'static Fixture2 {
    FIXTURES2.iter().find(|f| f.name == name).unwrap()
}

const STAR_ITERATIONS: u64 = 3000;
const BIT_BATCHES: u64 = 20;

/// Runs `planner` (a name from `PLANNERS`, optionally with a `+` suffix) on `space`; with a time
/// budget the optimising planners run until it is spent instead of a fixed iteration count.
fn run_nd<const D: usize, S: StateSpace<D>>(
    planner: &str,
    space: &S,
    (s, g, step): ([f64; D], [f64; D], f64),
    seed: u64,
    budget: Option<std::time::Duration>,
) -> SamplingResult<D> {
    let (iterations, batches) = if budget.is_some() { (u64::MAX, u64::MAX) } else { (STAR_ITERATIONS, BIT_BATCHES) };
    let mut termination = Termination::iterations(iterations);
    termination.max_time = budget;
    let star = RrtStarConfig { step: Some(step), termination: termination.clone(), ..Default::default() };
    let bit = BitStarConfig { max_batches: batches, termination, ..Default::default() };
    match planner.trim_end_matches('+') {
        "rrt" => rrt(space, s, g, &RrtConfig { step: Some(step), ..Default::default() }, seed),
        "rrt_connect" => rrt_connect(space, s, g, &RrtConnectConfig { step: Some(step), ..Default::default() }, seed),
        "rrt_star" => rrt_star(space, s, g, &star, seed),
        "informed_rrt_star" => informed_rrt_star(space, s, g, &star, seed),
        "bit_star" => bit_star(space, s, g, &bit, seed),
        _ => unreachable!("unknown planner {planner}"),
    }
    .unwrap()
}

fn run2(planner: &str, f: &Fixture2, seed: u64, budget: Option<std::time::Duration>) -> SamplingResult<2> {
    let space = DiscSpace::new(&f.world, f.radius).unwrap();
    run_nd(planner, &space, (f.start, f.goal, f.step), seed, budget)
}

/// 3D wall with a hole: the wall x in [45, 55] fills [0, 100]² but for a 10 x 10 hole around
/// (50, 70, 70); start and goal lie on the line y = z = 30, far from the hole. Sphere radius 0.5.
fn wall_hole_3d() -> World3 {
    let x = (45.0, 55.0);
    World3::builder([0.0, 0.0, 0.0, 100.0, 100.0, 100.0])
        .cuboid([x.0, -1.0, -1.0], [x.1, 65.0, 101.0])
        .cuboid([x.0, 75.0, -1.0], [x.1, 101.0, 101.0])
        .cuboid([x.0, 65.0, -1.0], [x.1, 75.0, 65.0])
        .cuboid([x.0, 65.0, 75.0], [x.1, 75.0, 101.0])
        .build()
        .unwrap()
}
const WALL_HOLE_QUERY: ([f64; 3], [f64; 3], f64) = ([10.0, 30.0, 30.0], [90.0, 30.0, 30.0], 5.0);
static WALL_HOLE: LazyLock<World3> = LazyLock::new(wall_hole_3d);
/// The seed arm scene (tests/common/arm.rs) as pp-geometry's PlanarArm and World2.
static ARM: LazyLock<(PlanarArm, World2)> = LazyLock::new(|| {
    let a = seed_scene();
    let arm =
        PlanarArm::new(a.base, &a.links, JointLimits::All([a.limits.0, a.limits.1]), a.link_radius, false).unwrap();
    let world =
        a.rects.iter().fold(World2::builder([-6.0, -6.0, 6.0, 6.0]), |b, (lo, hi)| b.rect(*lo, *hi)).build().unwrap();
    (arm, world)
});

fn run_wall_hole(planner: &str, seed: u64, budget: Option<std::time::Duration>) -> SamplingResult<3> {
    let space = SphereSpace::new(&WALL_HOLE, 0.5).unwrap();
    run_nd(planner, &space, WALL_HOLE_QUERY, seed, budget)
}

fn run_arm(planner: &str, seed: u64, budget: Option<std::time::Duration>) -> SamplingResult<5> {
    let space = ArmSpace::<5>::with_resolution(&ARM.0, &ARM.1, RESOLUTION).unwrap();
    run_nd(planner, &space, (START, GOAL, STEP), seed, budget)
}

const PLANNERS: [&str; 5] = ["rrt", "rrt_connect", "rrt_star", "informed_rrt_star", "bit_star"];

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn print_row<const D: usize>(fixture: &str, planner: &str, seeds: u64, run: impl Fn(u64) -> SamplingResult<D>) {
    let runs: Vec<SamplingResult<D>> = (0..seeds).map(run).collect();
    let solved = runs.iter().filter(|r| r.path.is_some()).count();
    let first = median(runs.iter().filter_map(|r| r.stats.first_solution_us.map(|t| t as f64)).collect());
    let cost = median(runs.iter().filter_map(|r| r.stats.final_cost).collect());
    let time = median(runs.iter().map(|r| r.stats.time_us as f64).collect());
    println!("{fixture:<12} {planner:<18} {solved:>3}/{seeds:<3} {first:>24.0} {cost:>18.3} {time:>15.0}");
}

fn summary() {
    let seeds: u64 = std::env::var("PP_BENCH_SEEDS").ok().and_then(|s| s.parse().ok()).unwrap_or(21);
    let budget_ms: u64 = std::env::var("PP_BENCH_BUDGET_MS").ok().and_then(|s| s.parse().ok()).unwrap_or(50);
    println!(
        "optimising planners: {STAR_ITERATIONS} iterations (BIT*: {BIT_BATCHES} batches of 100), or `+`: {budget_ms} ms wall clock"
    );
    println!("fixture      planner            solved  median_first_solution_us  median_final_cost  median_time_us");
    let timed = ["rrt_star+", "informed_rrt_star+", "bit_star+"];
    for planner in PLANNERS.iter().chain(timed.iter()) {
        let budget = planner.strip_suffix('+').map(|_| std::time::Duration::from_millis(budget_ms));
        for f in FIXTURES2.iter() {
            print_row(f.name, planner, seeds, |seed| run2(planner, f, seed, budget));
        }
        print_row("wall_hole_3d", planner, seeds, |seed| run_wall_hole(planner, seed, budget));
        // Single-tree RRT and the RGG of BIT* need seconds per run in the 5-D joint space.
        if *planner == "rrt_connect" || budget.is_some() {
            print_row("arm5", planner, seeds, |seed| run_arm(planner, seed, budget));
        }
    }
}

/// Writes the 2D fixtures as text for the OMPL peer program (`benches/ompl/README.md`).
fn dump_fixtures(path: &str) {
    use pp_geometry::Obstacle2;
    use std::fmt::Write as _;
    let mut out = String::new();
    for f in FIXTURES2.iter() {
        let b = f.world.bounds();
        writeln!(out, "fixture {}", f.name).unwrap();
        writeln!(out, "bounds {} {} {} {}", b[0], b[1], b[2], b[3]).unwrap();
        writeln!(out, "robot {} step {}", f.radius, f.step).unwrap();
        writeln!(out, "query {} {} {} {}", f.start[0], f.start[1], f.goal[0], f.goal[1]).unwrap();
        for o in f.world.obstacles() {
            match o {
                Obstacle2::Rect { min, max } => writeln!(out, "rect {} {} {} {}", min[0], min[1], max[0], max[1]),
                Obstacle2::Circle { center, radius } => writeln!(out, "circle {} {} {}", center[0], center[1], radius),
                Obstacle2::Polygon(_) => unreachable!("2D fixtures use rectangles and circles only"),
            }
            .unwrap();
        }
        writeln!(out, "end").unwrap();
    }
    std::fs::write(path, out).unwrap();
}

fn main() {
    if let Ok(path) = std::env::var("PP_BENCH_FIXTURES_OUT") {
        dump_fixtures(&path);
    }
    if std::env::args().any(|a| a == "--bench") {
        summary();
    }
    divan::main();
}

fn bench2(planner: &str, name: &str) -> Option<f64> {
    let seed = SEED.fetch_add(1, Ordering::Relaxed);
    run2(planner, fixture2(divan::black_box(name)), seed, None).stats.final_cost
}

#[divan::bench(args = NAMES2)]
fn rrt_2d(name: &str) -> Option<f64> {
    bench2("rrt", name)
}

#[divan::bench(args = NAMES2)]
fn rrt_connect_2d(name: &str) -> Option<f64> {
    bench2("rrt_connect", name)
}

#[divan::bench(args = NAMES2, sample_count = 20)]
fn rrt_star_2d(name: &str) -> Option<f64> {
    bench2("rrt_star", name)
}

#[divan::bench(args = NAMES2, sample_count = 20)]
fn informed_rrt_star_2d(name: &str) -> Option<f64> {
    bench2("informed_rrt_star", name)
}

#[divan::bench(args = NAMES2, sample_count = 20)]
fn bit_star_2d(name: &str) -> Option<f64> {
    bench2("bit_star", name)
}

#[divan::bench(args = PLANNERS, sample_count = 20)]
fn wall_hole_3d_bench(planner: &str) -> Option<f64> {
    run_wall_hole(divan::black_box(planner), SEED.fetch_add(1, Ordering::Relaxed), None).stats.final_cost
}

/// The seed arm case: RRT-Connect, step π/25, motions checked every π/100.
#[divan::bench(sample_count = 20)]
fn arm5_rrt_connect() -> Option<f64> {
    run_arm("rrt_connect", SEED.fetch_add(1, Ordering::Relaxed), None).stats.final_cost
}
