//! pp-sampling's car RRT* and BIT* beside OMPL's RRT* and BIT* on Dubins and Reeds–Shepp spaces
//! (`benches/ompl/car_compare.cpp`, the peer; `benches/ompl/README.md`).
//!
//! `cargo bench -p pp-sampling --bench car_compare` runs `car_rrt_star` with its defaults (step
//! 0.2 × the diagonal of the (x, y) bounds, goal bias 0.05, rewire factor 1.1) and
//! `car_bit_star` with its defaults (batches of 100, k-nearest, rewire factor 1.1) for 1 s on each
//! problem and curve kind over `PP_BENCH_SEEDS` seeds (default 10), and prints one row per
//! problem: solved runs, median time to the first solution and median cost after 1 s. It
//! writes the problems to `PP_CAR_FIXTURES_OUT` (default `/tmp/pp_car_fixtures.txt`) for the
//! peer. Every returned path passed the planner's own re-check (each curve's swept footprint);
//! the bench checks again that its cost is the sum of its curve lengths. `cargo test --benches`
//! runs one seed of one problem for 50 ms as a smoke test.

use std::fmt::Write as _;
use std::time::Duration;

use pp_geometry::World2;
use pp_geometry::footprint::Footprint;
use pp_sampling::*;

/// A car problem: rectangles in bounds, a footprint, a turning radius, start and goal poses.
struct Problem {
    name: &'static str,
    bounds: [f64; 4],
    rects: Vec<[f64; 4]>,
    footprint: [f64; 3],
    radius: f64,
    start: [f64; 3],
    goal: [f64; 3],
}

fn problems() -> Vec<Problem> {
    vec![
        // The slalom of tests/car.rs: up around one wall, down around the next.
        Problem {
            name: "slalom24",
            bounds: [0.0, 0.0, 24.0, 16.0],
            rects: vec![[7.0, 0.0, 8.0, 10.0], [15.0, 6.0, 16.0, 16.0]],
            footprint: [2.0, 1.0, 0.5],
            radius: 1.5,
            start: [3.0, 3.0, 0.5],
            goal: [20.0, 13.0, -1.0],
        },
        // A 60 × 40 lot: rows of parked cars (blocks) with aisles, a U-turn into the last row.
        Problem {
            name: "lot60",
            bounds: [0.0, 0.0, 60.0, 40.0],
            rects: vec![
                [10.0, 8.0, 50.0, 12.0],
                [10.0, 18.0, 50.0, 22.0],
                [10.0, 28.0, 50.0, 32.0],
                [0.0, 0.0, 60.0, 1.0],
            ],
            footprint: [4.0, 1.8, 1.0],
            radius: 4.0,
            start: [5.0, 4.0, 0.0],
            goal: [30.0, 25.0, std::f64::consts::PI],
        },
    ]
}

fn world(p: &Problem) -> World2 {
    p.rects.iter().fold(World2::builder(p.bounds), |b, r| b.rect([r[0], r[1]], [r[2], r[3]])).build().unwrap()
}

fn dump(ps: &[Problem], path: &str) {
    let mut out = String::new();
    for p in ps {
        let v = |a: &[f64]| a.iter().map(|x| format!("{x:.17}")).collect::<Vec<_>>().join(" ");
        writeln!(out, "problem {}", p.name).unwrap();
        writeln!(out, "bounds {}", v(&p.bounds)).unwrap();
        writeln!(out, "footprint {}", v(&p.footprint)).unwrap();
        writeln!(out, "radius {:.17}", p.radius).unwrap();
        writeln!(out, "margin {:.17}", pp_geometry::footprint::DEFAULT_SWEEP_MARGIN).unwrap();
        writeln!(out, "start {}", v(&p.start)).unwrap();
        writeln!(out, "goal {}", v(&p.goal)).unwrap();
        for r in &p.rects {
            writeln!(out, "rect {}", v(r)).unwrap();
        }
        writeln!(out, "end").unwrap();
    }
    std::fs::write(path, out).unwrap();
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let seeds: u64 = std::env::var("PP_BENCH_SEEDS").ok().and_then(|s| s.parse().ok()).unwrap_or(10);
    let (seeds, budget) = if full { (seeds, Duration::from_secs(1)) } else { (1, Duration::from_millis(50)) };
    let mut ps = problems();
    if !full {
        ps.truncate(1);
    }
    let path = std::env::var("PP_CAR_FIXTURES_OUT").unwrap_or_else(|_| "/tmp/pp_car_fixtures.txt".into());
    dump(&ps, &path);
    println!("pp-sampling car_rrt_star and car_bit_star, defaults, {seeds} seeds, {budget:?} per run");
    println!("| problem | space | planner | solved | median first solution (ms) | median cost after the budget |");
    println!("|---|---|---|---|---|---|");
    for p in &ps {
        let w = world(p);
        let fp = Footprint::new(p.footprint[0], p.footprint[1], p.footprint[2]).unwrap();
        for (kind, label) in [(CurveKind::Dubins, "Dubins"), (CurveKind::ReedsShepp, "ReedsShepp")] {
            let space = CarSpace::new(&w, p.bounds, fp, p.radius, kind).unwrap();
            for planner in ["RRT*", "BIT*"] {
                let (mut first, mut cost, mut solved) = (Vec::new(), Vec::new(), 0);
                for seed in 0..seeds {
                    let r = if planner == "RRT*" {
                        let config = CarRrtStarConfig { termination: Termination::time(budget), ..Default::default() };
                        car_rrt_star(&space, p.start, p.goal, &config, seed).unwrap()
                    } else {
                        let config = BitStarConfig { termination: Termination::time(budget), ..Default::default() };
                        car_bit_star(&space, p.start, p.goal, &config, seed).unwrap()
                    };
                    if let Some(path) = &r.path {
                        let curves = car_path_curves(&space, path).unwrap();
                        let total: f64 = curves.iter().map(|c| c.length()).sum();
                        assert!((total - path.cost).abs() < 1e-9 * (1.0 + total));
                        solved += 1;
                        first.push(r.stats.first_solution_us.unwrap_or(0) as f64 / 1e3);
                        cost.push(path.cost);
                    }
                }
                let (f, c) = (median(first), median(cost));
                println!("| {} | {label} | {planner} | {solved}/{seeds} | {f:.1} | {c:.3} |", p.name);
            }
        }
    }
}
