//! The optimising planners against the exact optimum of `pp_geometry::VisibilityGraph` (point
//! robot among rectangles: the visibility graph is exact there), found with a small Dijkstra
//! written here.

mod common;

use pp_geometry::{VisibilityConfig, VisibilityGraph, World2};
use pp_sampling::*;

/// Shortest start-goal distance in the visibility graph (O(n²) Dijkstra).
fn optimum(world: &World2, start: [f64; 2], goal: [f64; 2]) -> f64 {
    let mut g = VisibilityGraph::from_world(world, 0.0, &VisibilityConfig::default()).unwrap();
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

/// (name, world, start, goal) with rectangles only; walls stick out of the bounds so that no
/// zero-width gap is left along a bound (the visibility graph lets a point touch edges).
fn worlds() -> Vec<(&'static str, World2, [f64; 2], [f64; 2])> {
    vec![
        (
            "two_boxes",
            World2::builder([0.0, 0.0, 20.0, 10.0])
                .rect([5.0, 2.0], [7.0, 11.0])
                .rect([12.0, -1.0], [14.0, 7.0])
                .build()
                .unwrap(),
            [1.0, 5.0],
            [19.0, 5.0],
        ),
        (
            "offset_gap",
            World2::builder([0.0, 0.0, 20.0, 20.0])
                .rect([9.0, -1.0], [11.0, 14.0])
                .rect([9.0, 16.0], [11.0, 21.0])
                .build()
                .unwrap(),
            [2.0, 3.0],
            [18.0, 3.0],
        ),
    ]
}

fn check_run(name: &str, r: &SamplingResult<2>, best: f64, within: f64) {
    let h = &r.stats.cost_history;
    assert!(!h.is_empty(), "{name}: no solution");
    assert!(
        h.windows(2).all(|w| w[1].cost <= w[0].cost && w[1].time_us >= w[0].time_us),
        "{name}: cost went up: {h:?}"
    );
    let cost = r.stats.final_cost.unwrap();
    assert!(cost >= best - 1e-9, "{name}: {cost} is below the optimum {best}");
    assert!(cost <= best * (1.0 + within), "{name}: {cost} not within {:.0}% of {best}", within * 100.0);
}

#[test]
fn optimising_planners_approach_the_visibility_graph_optimum() {
    for (world_name, world, s, g) in worlds() {
        let best = optimum(&world, s, g);
        assert!(best.is_finite() && best > 0.0);
        let space = DiscSpace::new(&world, 0.0).unwrap();
        for seed in 0..3 {
            let star = RrtStarConfig {
                step: Some(2.0),
                goal_tolerance: Some(2.0),
                termination: Termination::iterations(6000),
                ..Default::default()
            };
            let r = rrt_star(&space, s, g, &star, seed).unwrap();
            check_run(&format!("{world_name} rrt_star seed {seed}"), &r, best, 0.05);
            let r = informed_rrt_star(&space, s, g, &star, seed).unwrap();
            check_run(&format!("{world_name} informed_rrt_star seed {seed}"), &r, best, 0.03);
            let r = bit_star(&space, s, g, &BitStarConfig { max_batches: 40, ..Default::default() }, seed).unwrap();
            check_run(&format!("{world_name} bit_star seed {seed}"), &r, best, 0.05);
        }
    }
}
