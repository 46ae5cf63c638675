//! The SE(2) footprint checks against an independent exact test, and the sweep guarantee
//! against a dense check along the curve.
//!
//! The reference: a rectangle and a cell (or a rect obstacle) intersect when a corner of one
//! lies in the other or two edges cross (closed sets, touching counts); a circle touches the
//! rectangle when its centre is within its radius of the rectangle (clamped in the body
//! frame); a polygon touches it when an edge crosses, or a vertex of one lies in the other.
//! Seed: `FOOTPRINT_SEED`, default 7.

use std::f64::consts::PI;

use pp_geometry::footprint::{CellGrid, Footprint, GridSpace, OccupancyGrid, SweptFootprint};
use pp_geometry::se2::Pose2;
use pp_geometry::{Obstacle2, World2, reeds_shepp_path};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn seed() -> u64 {
    std::env::var("FOOTPRINT_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(7)
}

type P = [f64; 2];

fn cross(o: P, a: P, b: P) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn on_segment(p: P, a: P, b: P) -> bool {
    p[0] >= a[0].min(b[0]) && p[0] <= a[0].max(b[0]) && p[1] >= a[1].min(b[1]) && p[1] <= a[1].max(b[1])
}

fn segments_cross(a: P, b: P, c: P, d: P) -> bool {
    let (d1, d2, d3, d4) = (cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    (d1 == 0.0 && on_segment(a, c, d))
        || (d2 == 0.0 && on_segment(b, c, d))
        || (d3 == 0.0 && on_segment(c, a, b))
        || (d4 == 0.0 && on_segment(d, a, b))
}

/// Point in a convex counter-clockwise polygon, boundary included.
fn in_convex(p: P, poly: &[P]) -> bool {
    (0..poly.len()).all(|i| cross(poly[i], poly[(i + 1) % poly.len()], p) >= 0.0)
}

/// Exact intersection of two convex counter-clockwise polygons (closed).
fn convex_touch(a: &[P], b: &[P]) -> bool {
    a.iter().any(|&p| in_convex(p, b))
        || b.iter().any(|&p| in_convex(p, a))
        || (0..a.len())
            .any(|i| (0..b.len()).any(|j| segments_cross(a[i], a[(i + 1) % a.len()], b[j], b[(j + 1) % b.len()])))
}

fn rect_corners(fp: &Footprint, pose: Pose2) -> Vec<P> {
    // Built here from the definition, not from Footprint::corners.
    let (s, c) = pose.theta.sin_cos();
    let (x0, x1, w) = (-fp.rear_offset(), fp.length() - fp.rear_offset(), fp.width() / 2.0);
    [[x0, -w], [x1, -w], [x1, w], [x0, w]]
        .iter()
        .map(|&[bx, by]| [pose.x + c * bx - s * by, pose.y + s * bx + c * by])
        .collect()
}

/// Distance from `p` to the rectangle (0 inside).
fn point_rect_distance(fp: &Footprint, pose: Pose2, p: P) -> f64 {
    let (s, c) = pose.theta.sin_cos();
    let (dx, dy) = (p[0] - pose.x, p[1] - pose.y);
    let (bx, by) = (c * dx + s * dy, -s * dx + c * dy);
    let qx = bx.clamp(-fp.rear_offset(), fp.length() - fp.rear_offset());
    let qy = by.clamp(-fp.width() / 2.0, fp.width() / 2.0);
    (bx - qx).hypot(by - qy)
}

fn grid_collides(fp: &Footprint, grid: &CellGrid, pose: Pose2) -> bool {
    let rect = rect_corners(fp, pose);
    let cs = grid.cell_size();
    let (w, h) = (grid.width() as f64 * cs, grid.height() as f64 * cs);
    if rect.iter().any(|p| p[0] <= 0.0 || p[1] <= 0.0 || p[0] >= w || p[1] >= h) {
        return true;
    }
    // Only cells near the rectangle's bounding box can touch it.
    let lo = rect.iter().fold([f64::MAX; 2], |m, p| [m[0].min(p[0]), m[1].min(p[1])]);
    let hi = rect.iter().fold([f64::MIN; 2], |m, p| [m[0].max(p[0]), m[1].max(p[1])]);
    let ys = ((lo[1] / cs).floor() as i64 - 1).max(0)..=((hi[1] / cs).floor() as i64 + 1).min(grid.height() as i64 - 1);
    ys.into_iter().any(|y| {
        let xs =
            ((lo[0] / cs).floor() as i64 - 1).max(0)..=((hi[0] / cs).floor() as i64 + 1).min(grid.width() as i64 - 1);
        xs.into_iter().any(|x| {
            grid.blocked(x, y) && {
                let (x0, y0) = (x as f64 * cs, y as f64 * cs);
                convex_touch(&rect, &[[x0, y0], [x0 + cs, y0], [x0 + cs, y0 + cs], [x0, y0 + cs]])
            }
        })
    })
}

fn world_collides(fp: &Footprint, world: &World2, pose: Pose2) -> bool {
    let rect = rect_corners(fp, pose);
    let b = world.bounds();
    if rect.iter().any(|p| p[0] < b[0] || p[1] < b[1] || p[0] > b[2] || p[1] > b[3]) {
        return true;
    }
    world.obstacles().iter().any(|o| match o {
        Obstacle2::Rect { min, max } => {
            convex_touch(&rect, &[[min[0], min[1]], [max[0], min[1]], [max[0], max[1]], [min[0], max[1]]])
        }
        Obstacle2::Circle { center, radius } => point_rect_distance(fp, pose, *center) <= *radius,
        Obstacle2::Polygon(poly) => {
            let v = poly.vertices();
            v.iter().any(|&p| in_convex(p, &rect))
                || rect.iter().any(|&p| poly.contains(p))
                || (0..v.len())
                    .any(|i| (0..4).any(|j| segments_cross(v[i], v[(i + 1) % v.len()], rect[j], rect[(j + 1) % 4])))
        }
    })
}

fn random_grid(rng: &mut ChaCha8Rng, w: u32, h: u32, density: f64) -> CellGrid {
    let blocked = (0..w * h).map(|_| rng.random_bool(density)).collect();
    CellGrid::new(w, h, 1.0, blocked).unwrap()
}

fn random_world(rng: &mut ChaCha8Rng) -> World2 {
    let mut b = World2::builder([0.0, 0.0, 30.0, 30.0]);
    for _ in 0..12 {
        let (x, y) = (rng.random_range(0.0..30.0), rng.random_range(0.0..30.0));
        b = match rng.random_range(0..3) {
            0 => b.rect([x, y], [x + rng.random_range(0.1..4.0), y + rng.random_range(0.1..4.0)]),
            1 => b.circle([x, y], rng.random_range(0.05..2.0)),
            _ => b.polygon(&[[x, y], [x + 2.0, y + 0.5], [x + 1.0, y + 1.0], [x + 2.0, y + 2.5], [x - 0.5, y + 1.5]]),
        };
    }
    b.build().unwrap()
}

fn random_footprint(rng: &mut ChaCha8Rng) -> Footprint {
    let length = rng.random_range(0.5..5.0);
    Footprint::new(length, rng.random_range(0.3..2.5), rng.random_range(0.0..length)).unwrap()
}

fn random_pose(rng: &mut ChaCha8Rng, size: f64) -> Pose2 {
    Pose2::new(rng.random_range(0.0..size), rng.random_range(0.0..size), rng.random_range(-PI..PI))
}

#[test]
fn pose_checks_agree_with_the_exact_reference() {
    let mut rng = ChaCha8Rng::seed_from_u64(seed());
    let (mut hits, mut misses) = (0, 0);
    for _ in 0..40 {
        let grid = random_grid(&mut rng, 24, 24, 0.05);
        let world = random_world(&mut rng);
        for _ in 0..100 {
            let fp = random_footprint(&mut rng);
            let pose = random_pose(&mut rng, 24.0);
            let reference = grid_collides(&fp, &grid, pose);
            assert_eq!(!fp.grid_free(&grid, pose, 0.0), reference, "grid {fp:?} {pose:?}");
            // Growing by a margin can only add collisions.
            if reference {
                assert!(!fp.grid_free(&grid, pose, 0.2));
            }
            let reference = world_collides(&fp, &world, pose);
            assert_eq!(!fp.world_free(&world, pose, 0.0), reference, "world {fp:?} {pose:?}");
            if reference {
                hits += 1;
                assert!(!fp.world_free(&world, pose, 0.2));
            } else {
                misses += 1;
            }
        }
    }
    assert!(hits > 500 && misses > 500, "{hits} {misses}");
}

/// A margin `m` means: free with `m` ⇒ every pose within `m` (translated) is free too.
#[test]
fn margin_covers_nearby_poses() {
    let mut rng = ChaCha8Rng::seed_from_u64(seed() + 1);
    let world = random_world(&mut rng);
    let grid = random_grid(&mut rng, 30, 30, 0.04);
    let mut checked = 0;
    for _ in 0..3_000 {
        let fp = random_footprint(&mut rng);
        let pose = random_pose(&mut rng, 30.0);
        let m = 0.3;
        let a = rng.random_range(-PI..PI);
        let moved = Pose2::new(pose.x + 0.999 * m * a.cos(), pose.y + 0.999 * m * a.sin(), pose.theta);
        if fp.world_free(&world, pose, m) {
            checked += 1;
            assert!(!world_collides(&fp, &world, moved));
        }
        if fp.grid_free(&grid, pose, m) {
            assert!(!grid_collides(&fp, &grid, moved));
        }
    }
    assert!(checked > 100);
}

/// The sweep guarantee: a segment reported free never collides at any of 2000 poses along
/// it, while a check of its two end poses alone would often pass colliding arcs.
#[test]
fn swept_segments_never_collide_densely() {
    let mut rng = ChaCha8Rng::seed_from_u64(seed() + 2);
    let (mut free, mut ends_only_wrong) = (0, 0);
    for k in 0..600 {
        let world = random_world(&mut rng);
        let grid = random_grid(&mut rng, 30, 30, 0.03);
        let fp = random_footprint(&mut rng);
        let sweep = SweptFootprint::new(fp, rng.random_range(0.02..0.3)).unwrap();
        let start = random_pose(&mut rng, 30.0);
        let distance = rng.random_range(-6.0..6.0);
        let kappa = [0.0, 0.5, -0.5, 1.0, -0.25][k % 5];
        let dense = |collides: &dyn Fn(Pose2) -> bool| {
            (0..=2000).any(|i| collides(start.drive(distance * i as f64 / 2000.0, kappa)))
        };
        let world_dense = dense(&|p| world_collides(&fp, &world, p));
        if sweep.segment_free(&world, start, distance, kappa, |_| ()) {
            free += 1;
            assert!(!world_dense, "world sweep {k} passed a colliding arc");
        }
        if sweep.segment_free(&GridSpace(&grid), start, distance, kappa, |_| ()) {
            free += 1;
            assert!(!dense(&|p| grid_collides(&fp, &grid, p)), "grid sweep {k} passed a colliding arc");
        }
        let ends_free =
            !world_collides(&fp, &world, start) && !world_collides(&fp, &world, start.drive(distance, kappa));
        if ends_free && world_dense {
            ends_only_wrong += 1;
        }
    }
    assert!(free > 150, "{free}");
    assert!(ends_only_wrong > 5, "{ends_only_wrong}");
}

/// A thin post between two sample poses of a coarse check: the sweep still sees it.
#[test]
fn thin_obstacle_between_samples_is_found() {
    let world = World2::builder([0.0, 0.0, 40.0, 20.0]).circle([20.0, 10.0], 0.01).build().unwrap();
    let car = Footprint::new(2.0, 1.0, 0.5).unwrap();
    let sweep = SweptFootprint::new(car, 0.05).unwrap();
    let start = Pose2::new(2.0, 10.0, 0.0);
    // Poses 3 apart would step over the 0.02-wide post (the car is 2 long)...
    let coarse = (0..=10).all(|i| car.world_free(&world, start.drive(3.0 * i as f64 + 1.3, 0.0), 0.0));
    assert!(coarse);
    // ...the sweep does not.
    assert!(!sweep.segment_free(&world, start, 30.0, 0.0, |_| ()));
    let path = reeds_shepp_path(start, Pose2::new(35.0, 10.0, 0.0), 3.0).unwrap();
    assert!(!sweep.path_free(&world, &path));
    let mut n = 0;
    let around = reeds_shepp_path(Pose2::new(2.0, 15.0, 0.0), Pose2::new(35.0, 15.0, 0.0), 3.0).unwrap();
    assert!(sweep.path_free_counted(&world, &around, |_| n += 1));
    assert!(n as f64 >= around.length() / sweep.max_step(0.0));
}

#[test]
fn bad_input_is_rejected() {
    assert!(Footprint::new(f64::NAN, 1.0, 0.0).is_err());
    assert!(Footprint::new(1.0, -1.0, 0.0).is_err());
    assert!(Footprint::new(1.0, 1.0, f64::INFINITY).is_err());
    assert!(Footprint::new(1.0, 1.0, -0.1).is_err());
    assert!(Footprint::new(1.0, 1.0, 1.0).is_ok());
    let car = Footprint::new(1.0, 1.0, 0.0).unwrap();
    assert!(SweptFootprint::new(car, f64::NAN).is_err());
    assert!(CellGrid::new(3, 3, 0.0, vec![false; 9]).is_err());
    let grid = CellGrid::new(3, 3, 1.0, vec![false; 9]).unwrap();
    assert!(!car.grid_free(&grid, Pose2::new(f64::NAN, 1.0, 0.0), 0.0));
    assert!(!car.grid_free(&grid, Pose2::new(1.5, 1.5, 0.0), -1.0));
    assert!(car.grid_free(&grid, Pose2::new(1.2, 1.5, 0.0), 0.1));
}
