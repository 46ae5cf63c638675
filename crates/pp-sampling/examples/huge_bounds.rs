//! Issue 17: RRT-Connect's work on an unsolvable problem as the world's bounds grow, with
//! the same obstacles (a closed ring of boxes around the goal), with the default step and with
//! a step of 1. Prints iterations, tree vertices, collision checks and time per case.
//!
//! `cargo run --release -p pp-sampling --example huge_bounds [ITERATIONS]`

use std::time::Instant;

use pp_geometry::World2;
use pp_sampling::*;

fn main() {
    let iterations: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    println!("| half-width | step | iterations | vertices | collision checks | ms |");
    println!("|---|---|---|---|---|---|");
    for half in [1e2, 1e4, 1e6] {
        for step in [None, Some(1.0)] {
            // A ring of four boxes around the goal at (0, 0): no way in.
            let world = World2::builder([-half, -half, half, half])
                .rect([-10.0, -10.0], [10.0, -8.0])
                .rect([-10.0, 8.0], [10.0, 10.0])
                .rect([-10.0, -10.0], [-8.0, 10.0])
                .rect([8.0, -10.0], [10.0, 10.0])
                .build()
                .unwrap();
            let space = DiscSpace::new(&world, 0.1).unwrap();
            let config =
                RrtConnectConfig { step, termination: Termination::iterations(iterations), ..Default::default() };
            let t = Instant::now();
            let r = rrt_connect(&space, [-half * 0.9, 0.0], [0.0, 0.0], &config, 1).unwrap();
            assert!(r.path.is_none());
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let s = &r.stats;
            println!("| {half:e} | {step:?} | {} | {} | {} | {ms:.0} |", s.iterations, s.tree_size, s.collision_checks);
        }
    }
}
