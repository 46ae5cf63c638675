//! The car planners (Dubins and Reeds–Shepp curves, rectangle footprint) checked by an
//! independent oracle: its own integration of every curve segment, its own rectangle-box
//! overlap test at poses 0.01 apart, its own curvature and gear checks.

use std::f64::consts::{PI, TAU};

use pp_geometry::World2;
use pp_geometry::dubins::dubins_candidates;
use pp_geometry::footprint::Footprint;
use pp_geometry::se2::{CurvePath, Gear, Steer};
use pp_sampling::*;

const LENGTH: f64 = 2.0;
const WIDTH: f64 = 1.0;
const REAR: f64 = 0.5;
const RADIUS: f64 = 1.5;

/// 24 × 16 with two walls: a slalom (up at x ∈ [7, 8], down at x ∈ [15, 16]).
const RECTS: [([f64; 2], [f64; 2]); 2] = [([7.0, 0.0], [8.0, 10.0]), ([15.0, 6.0], [16.0, 16.0])];
const BOUNDS: [f64; 4] = [0.0, 0.0, 24.0, 16.0];

fn world() -> World2 {
    let mut b = World2::builder(BOUNDS);
    for (lo, hi) in RECTS {
        b = b.rect(lo, hi);
    }
    b.build().unwrap()
}

fn wrap(a: f64) -> f64 {
    let v = a.rem_euclid(TAU);
    if v > PI { v - TAU } else { v }
}

/// Oracle: the car's rectangle at `(x, y, θ)` lies inside the bounds and overlaps no wall
/// (separating axes, own math).
fn pose_free(p: [f64; 3]) -> bool {
    let (s, c) = p[2].sin_cos();
    let corners: Vec<[f64; 2]> =
        [(-REAR, -WIDTH / 2.0), (LENGTH - REAR, -WIDTH / 2.0), (LENGTH - REAR, WIDTH / 2.0), (-REAR, WIDTH / 2.0)]
            .iter()
            .map(|&(u, v)| [p[0] + c * u - s * v, p[1] + s * u + c * v])
            .collect();
    if corners.iter().any(|q| q[0] < BOUNDS[0] || q[0] > BOUNDS[2] || q[1] < BOUNDS[1] || q[1] > BOUNDS[3]) {
        return false;
    }
    RECTS.iter().all(|(lo, hi)| {
        let box_corners = [[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]];
        // Axes: x, y (the box's) and the car's two axes. Separated on any axis = free.
        let axes = [[1.0, 0.0], [0.0, 1.0], [c, s], [-s, c]];
        axes.iter().any(|ax| {
            let proj = |q: &[f64; 2]| q[0] * ax[0] + q[1] * ax[1];
            let (a0, a1) =
                corners.iter().map(proj).fold((f64::INFINITY, f64::NEG_INFINITY), |m, v| (m.0.min(v), m.1.max(v)));
            let (b0, b1) =
                box_corners.iter().map(proj).fold((f64::INFINITY, f64::NEG_INFINITY), |m, v| (m.0.min(v), m.1.max(v)));
            a1 < b0 || b1 < a0
        })
    })
}

/// Own closed form of driving `d` (signed) with curvature `k` from `p`.
fn drive(p: [f64; 3], d: f64, k: f64) -> [f64; 3] {
    if k == 0.0 {
        return [p[0] + d * p[2].cos(), p[1] + d * p[2].sin(), p[2]];
    }
    let t1 = p[2] + d * k;
    [p[0] + (t1.sin() - p[2].sin()) / k, p[1] + (p[2].cos() - t1.cos()) / k, t1]
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol && wrap(a[2] - b[2]).abs() <= tol
}

/// Every check of the issue on one returned path; returns the dense poses checked.
fn check_path(
    space: &CarSpace<'_, World2>,
    path: &StatePath<3>,
    start: [f64; 3],
    goal: [f64; 3],
    forward_only: bool,
) -> usize {
    assert_eq!(path.states.first(), Some(&start));
    assert_eq!(path.states.last(), Some(&goal), "the path ends exactly at the goal pose");
    let curves: Vec<CurvePath> = car_path_curves(space, path).unwrap();
    let mut total = 0.0;
    let mut n_poses = 0;
    for (k, c) in curves.iter().enumerate() {
        assert_eq!(c.radius(), RADIUS);
        assert!(close(c.start().to_array(), path.states[k], 1e-12), "edge {k} starts at its state");
        let mut p = path.states[k];
        for seg in c.segments() {
            assert!(seg.length >= 0.0);
            if forward_only {
                assert_eq!(seg.gear, Gear::Forward, "a Dubins path never reverses");
            }
            // Curvature: 0 or exactly ±1/R on every segment (never tighter than the radius).
            let kappa = seg.steer.sign() / RADIUS;
            assert!(kappa.abs() <= 1.0 / RADIUS);
            assert!(matches!(seg.steer, Steer::Left | Steer::Right | Steer::Straight));
            let d = seg.gear.sign() * seg.length;
            let n = (seg.length / 0.01).ceil().max(1.0) as usize;
            let mut prev = p;
            for i in 0..=n {
                let q = drive(p, d * i as f64 / n as f64, kappa);
                // The turning radius between consecutive poses, from the chord c and the heading
                // change Δθ of the arc through them (c = 2ρ sin(Δθ/2)), is never below R.
                let chord = ((q[0] - prev[0]).powi(2) + (q[1] - prev[1]).powi(2)).sqrt();
                let turn = wrap(q[2] - prev[2]).abs();
                assert!(chord >= 2.0 * RADIUS * (turn / 2.0).sin() * (1.0 - 1e-9) - 1e-12, "curvature above 1/R");
                if forward_only {
                    assert!((q[0] - prev[0]) * prev[2].cos() + (q[1] - prev[1]) * prev[2].sin() >= -1e-12);
                }
                assert!(pose_free(q), "edge {k}: the footprint at {q:?} overlaps a wall or leaves the map");
                n_poses += 1;
                prev = q;
            }
            p = drive(p, d, kappa);
        }
        assert!(
            close(p, path.states[k + 1], 1e-9),
            "edge {k} ends at the next state: {p:?} vs {:?}",
            path.states[k + 1]
        );
        total += c.length();
    }
    assert!((total - path.cost).abs() <= 1e-9 * (1.0 + total), "cost {} vs curve lengths {total}", path.cost);
    n_poses
}

fn space(world: &World2, kind: CurveKind) -> CarSpace<'_, World2> {
    CarSpace::new(world, world.bounds(), Footprint::new(LENGTH, WIDTH, REAR).unwrap(), RADIUS, kind).unwrap()
}

const START: [f64; 3] = [3.0, 3.0, 0.5];
const GOAL: [f64; 3] = [20.0, 13.0, -1.0];

#[test]
fn every_planner_returns_feasible_paths_on_both_curve_spaces() {
    let world = world();
    for kind in [CurveKind::Dubins, CurveKind::ReedsShepp] {
        let space = space(&world, kind);
        let forward_only = kind == CurveKind::Dubins;
        for seed in 0..3 {
            let rrt = car_rrt(&space, START, GOAL, &CarRrtConfig::default(), seed).unwrap();
            let path = rrt.path.expect("rrt solves the slalom");
            check_path(&space, &path, START, GOAL, forward_only);
            let connect = car_rrt_connect(&space, START, GOAL, &CarRrtConnectConfig::default(), seed).unwrap();
            let path = connect.path.expect("rrt-connect solves the slalom");
            check_path(&space, &path, START, GOAL, forward_only);
            let config = CarRrtStarConfig { termination: Termination::iterations(4000), ..Default::default() };
            let star = car_rrt_star(&space, START, GOAL, &config, seed).unwrap();
            let path = star.path.expect("rrt* solves the slalom");
            assert!(check_path(&space, &path, START, GOAL, forward_only) > 1000);
            assert_eq!(star.stats.final_cost, Some(path.cost));
        }
    }
}

#[test]
fn rrt_star_dubins_cost_is_the_sum_of_exact_dubins_lengths() {
    let world = world();
    let space = space(&world, CurveKind::Dubins);
    let config = CarRrtStarConfig { termination: Termination::iterations(1200), ..Default::default() };
    let path = car_rrt_star(&space, START, GOAL, &config, 9).unwrap().path.unwrap();
    // Brute force over every Dubins word's candidates, not the solver's own choice.
    let brute: f64 = path
        .states
        .windows(2)
        .map(|w| {
            let p = |s: &[f64; 3]| pp_geometry::Pose2::new(s[0], s[1], s[2]);
            dubins_candidates(p(&w[0]), p(&w[1]), RADIUS)
                .unwrap()
                .iter()
                .map(|(_, c)| c.length())
                .fold(f64::INFINITY, f64::min)
        })
        .sum();
    assert!((brute - path.cost).abs() < 1e-9, "cost {} vs brute force {brute}", path.cost);
    // The asymmetric metric: the reversed states would cost something else.
    let reversed: f64 = path.states.windows(2).map(|w| space.distance(&w[1], &w[0])).sum();
    assert!((reversed - path.cost).abs() > 1e-3);
}

#[test]
fn rrt_star_cost_never_increases_with_iterations() {
    let world = world();
    for kind in [CurveKind::Dubins, CurveKind::ReedsShepp] {
        let space = space(&world, kind);
        let mut last = f64::INFINITY;
        for n in [400, 800, 1600, 3200] {
            let config = CarRrtStarConfig { termination: Termination::iterations(n), ..Default::default() };
            let r = car_rrt_star(&space, START, GOAL, &config, 4).unwrap();
            let h = &r.stats.cost_history;
            assert!(h.windows(2).all(|w| w[1].cost < w[0].cost && w[1].iteration >= w[0].iteration));
            let cost = r.stats.final_cost.unwrap_or(f64::INFINITY);
            assert!(cost <= last, "{kind:?}: {n} iterations cost {cost}, fewer cost {last}");
            last = cost;
        }
        assert!(last.is_finite());
    }
}

#[test]
fn reeds_shepp_reverses_into_a_dead_end_dubins_turns() {
    // A parking bay 2.2 wide open to the left: the car must end deep in it facing out (-x).
    // Reeds–Shepp backs in; a forward-only car cannot turn around inside (2R = 3 > 2.2), and
    // any path RRT-Connect returns must then still be feasible (it returns none here).
    let world = World2::builder([0.0, 0.0, 20.0, 12.0])
        .rect([12.0, 0.0], [20.0, 4.0])
        .rect([12.0, 6.2], [20.0, 12.0])
        .build()
        .unwrap();
    for kind in [CurveKind::ReedsShepp, CurveKind::Dubins] {
        let space =
            CarSpace::new(&world, world.bounds(), Footprint::new(LENGTH, WIDTH, REAR).unwrap(), RADIUS, kind).unwrap();
        let (start, goal) = ([4.0, 5.1, 0.0], [16.0, 5.1, PI]);
        let config = CarRrtConnectConfig { termination: Termination::iterations(3000), ..Default::default() };
        let r = car_rrt_connect(&space, start, goal, &config, 2).unwrap();
        if kind == CurveKind::Dubins {
            assert!(r.path.is_none(), "a forward-only car cannot end facing out of a bay it entered");
            continue;
        }
        let path = r.path.expect("backing in solves it");
        let curves = car_path_curves(&space, &path).unwrap();
        assert!(curves.iter().flat_map(|c| c.segments()).any(|s| s.gear == Gear::Reverse));
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let world = world();
    let space = space(&world, CurveKind::Dubins);
    let c = CarRrtConfig::default();
    assert!(matches!(car_rrt(&space, [7.5, 5.0, 0.0], GOAL, &c, 0), Err(SamplingError::InCollision { .. })));
    assert!(matches!(car_rrt(&space, [30.0, 5.0, 0.0], GOAL, &c, 0), Err(SamplingError::OutOfBounds { .. })));
    assert!(matches!(car_rrt(&space, [f64::NAN, 5.0, 0.0], GOAL, &c, 0), Err(SamplingError::NonFinite { .. })));
    let bad = CarRrtStarConfig { rewire_factor: 0.0, ..Default::default() };
    assert!(car_rrt_star(&space, START, GOAL, &bad, 0).is_err());
    let bad = CarRrtConnectConfig { step: Some(-1.0), ..Default::default() };
    assert!(matches!(car_rrt_connect(&space, START, GOAL, &bad, 0), Err(SamplingError::InvalidStep(_))));
}

#[test]
fn bit_star_solves_the_slalom_on_both_curve_spaces_with_exact_lengths() {
    let world = world();
    for kind in [CurveKind::Dubins, CurveKind::ReedsShepp] {
        let space = space(&world, kind);
        for seed in 0..2 {
            let config = BitStarConfig { termination: Termination::iterations(4000), ..Default::default() };
            let r = car_bit_star(&space, START, GOAL, &config, seed).unwrap();
            let path = r.path.expect("bit* solves the slalom");
            check_path(&space, &path, START, GOAL, kind == CurveKind::Dubins);
            assert_eq!(r.stats.final_cost, Some(path.cost));
            let h = &r.stats.cost_history;
            assert!(h.windows(2).all(|w| w[1].cost < w[0].cost && w[1].iteration >= w[0].iteration));
            // Never below the obstacle-free curve length.
            assert!(path.cost >= space.distance(&START, &GOAL) - 1e-9);
        }
    }
    let space = space(&world, CurveKind::Dubins);
    let bad = BitStarConfig { goal_tolerance: 0.5, ..Default::default() };
    assert!(car_bit_star(&space, START, GOAL, &bad, 0).is_err());
}
