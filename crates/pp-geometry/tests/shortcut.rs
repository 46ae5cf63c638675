//! Shortcutting and smoothing on random worlds: every returned edge passes an independent
//! dense-sampling check, the length never grows, the ends stay, and the same seed gives the
//! same path. In R² (disc robot), R³ (sphere robot) and a 3-joint arm's joint space.

use pp_geometry::{
    JointLimits, PlanarArm, ShortcutConfig, SmoothConfig, World2, World3, path_length, path_valid, shortcut_greedy,
    shortcut_random, smooth_corners,
};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(24)
}

fn dense2(w: &World2, a: &[f64; 2], b: &[f64; 2], r: f64) -> bool {
    let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    let n = (len / 0.01).ceil().max(1.0) as usize;
    (0..=n).all(|k| {
        let t = k as f64 / n as f64;
        let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        w.in_bounds(p) && w.obstacles().iter().all(|o| o.distance(p) > r)
    })
}

/// A random valid zigzag: random waypoints, each accepted only if the edge to it is valid.
fn random_path<const D: usize>(
    rng: &mut ChaCha8Rng,
    lo: f64,
    hi: f64,
    n: usize,
    mut point_ok: impl FnMut(&[f64; D]) -> bool,
    mut edge_ok: impl FnMut(&[f64; D], &[f64; D]) -> bool,
) -> Option<Vec<[f64; D]>> {
    let mut path = Vec::new();
    for _ in 0..1000 {
        let p: [f64; D] = std::array::from_fn(|_| rng.random_range(lo..hi));
        if point_ok(&p) {
            path.push(p);
            break;
        }
    }
    let mut tries = 0;
    while path.len() < n && tries < 5000 {
        tries += 1;
        let p: [f64; D] = std::array::from_fn(|_| rng.random_range(lo..hi));
        if point_ok(&p) && edge_ok(path.last().unwrap(), &p) {
            path.push(p);
        }
    }
    (path.len() >= 3).then_some(path)
}

fn arm_edge_oracle(world: &World2, links: &[f64], r: f64, a: &[f64; 3], b: &[f64; 3]) -> bool {
    let step = std::f64::consts::PI / 100.0;
    let n = ((0..3).map(|i| (b[i] - a[i]).abs()).fold(0.0, f64::max) / step).ceil().max(1.0) as usize;
    (0..=n).all(|k| {
        let t = k as f64 / n as f64;
        let (mut p, mut th) = ([0.0f64, 0.0], 0.0);
        links.iter().enumerate().all(|(i, l)| {
            th += a[i] + t * (b[i] - a[i]);
            let e = [p[0] + l * th.cos(), p[1] + l * th.sin()];
            let ok = (0..=200).all(|m| {
                let s = m as f64 / 200.0;
                let x = [p[0] + s * (e[0] - p[0]), p[1] + s * (e[1] - p[1])];
                world.obstacles().iter().all(|o| o.distance(x) > r)
            });
            p = e;
            ok
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn shortcuts_in_the_plane_stay_valid(
        circles in prop::collection::vec(((0.0..20.0f64, 0.0..20.0f64), 0.3..2.5f64), 0..12),
        rects in prop::collection::vec(((0.0..20.0f64, 0.0..20.0f64), (0.2..4.0f64, 0.2..4.0f64)), 0..6),
        seed in any::<u64>(),
        r in 0.0..0.5f64,
    ) {
        let w = rects.iter().fold(
            circles.iter().fold(World2::builder([0.0, 0.0, 20.0, 20.0]), |b, ((x, y), rc)| b.circle([*x, *y], *rc)),
            |b, ((x, y), (dx, dy))| b.rect([*x, *y], [x + dx, y + dy]),
        ).build().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let valid = |a: &[f64; 2], b: &[f64; 2]| w.segment_valid(*a, *b, r);
        let Some(path) = random_path::<2>(&mut rng, 0.0, 20.0, 12, |p| w.point_valid(*p, r), valid) else { return Ok(()) };
        let l0 = path_length(&path);
        let cfg = ShortcutConfig::default();
        let (a, sa) = shortcut_random(&path, valid, &mut ChaCha8Rng::seed_from_u64(seed ^ 1), &cfg);
        let (a2, _) = shortcut_random(&path, valid, &mut ChaCha8Rng::seed_from_u64(seed ^ 1), &cfg);
        prop_assert_eq!(&a, &a2);
        let (g, _) = shortcut_greedy(&path, valid);
        let (s, _) = smooth_corners(&a, valid, &SmoothConfig::default());
        for (name, p) in [("random", &a), ("greedy", &g), ("smooth", &s)] {
            prop_assert_eq!(p[0], path[0]);
            prop_assert_eq!(*p.last().unwrap(), *path.last().unwrap());
            prop_assert!(path_length(p) <= l0 + 1e-9, "{} grew: {} > {}", name, path_length(p), l0);
            for e in p.windows(2) {
                prop_assert!(dense2(&w, &e[0], &e[1], r), "{} edge {:?} -> {:?} collides", name, e[0], e[1]);
            }
        }
        prop_assert!((sa.final_length - path_length(&a)).abs() < 1e-9);
        prop_assert!(path_length(&s) <= path_length(&a) + 1e-9);
    }

    #[test]
    fn shortcuts_in_space_and_joint_space_stay_valid(seed in any::<u64>()) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // R³ with spheres and a box.
        let w3 = (0..8).fold(World3::builder([0.0, 0.0, 0.0, 10.0, 10.0, 10.0]), |b, _| {
            let c = [rng.random_range(0.0..10.0), rng.random_range(0.0..10.0), rng.random_range(0.0..10.0)];
            b.sphere(c, rng.random_range(0.3..1.5))
        }).cuboid([4.0, 4.0, 0.0], [6.0, 6.0, 7.0]).build().unwrap();
        let v3 = |a: &[f64; 3], b: &[f64; 3]| w3.segment_valid(*a, *b, 0.1);
        if let Some(path) = random_path::<3>(&mut rng, 0.0, 10.0, 10, |p| w3.point_valid(*p, 0.1), v3) {
            let (p, _) = shortcut_random(&path, v3, &mut rng, &ShortcutConfig::default());
            prop_assert!(path_length(&p) <= path_length(&path) + 1e-9);
            for e in p.windows(2) {
                let n = 2000;
                for k in 0..=n {
                    let t = k as f64 / n as f64;
                    let x: [f64; 3] = std::array::from_fn(|i| e[0][i] + t * (e[1][i] - e[0][i]));
                    prop_assert!(w3.obstacles().iter().all(|o| o.distance(x) > 0.1), "3D edge collides at {:?}", x);
                }
            }
        }
        // Joint space of a 3-link arm among circles, checked at π/100.
        let world = World2::builder([-4.0, -4.0, 4.0, 4.0]).circle([2.0, 1.0], 0.4).circle([-1.5, 1.5], 0.5).circle([0.5, -2.0], 0.3).build().unwrap();
        let arm = PlanarArm::new([0.0, 0.0], &[1.2, 1.0, 0.8], JointLimits::All([-3.0, 3.0]), 0.05, true).unwrap();
        let va = |a: &[f64; 3], b: &[f64; 3]| arm.motion_valid(&world, a, b, None);
        if let Some(path) = random_path::<3>(&mut rng, -3.0, 3.0, 8, |q| arm.config_valid(&world, q), va) {
            let (p, stats) = shortcut_random(&path, va, &mut rng, &ShortcutConfig::default());
            prop_assert!(stats.final_length <= stats.initial_length + 1e-9);
            // Independent check of every returned edge at the checker's resolution: own FK and
            // dense samples along each link (a discretised checker cannot promise more).
            prop_assert!(path_valid(&p, |a, b| arm_edge_oracle(&world, &[1.2, 1.0, 0.8], 0.05, a, b)));
            let (s, _) = smooth_corners(&p, va, &SmoothConfig::default());
            prop_assert!(path_valid(&s, va));
        }
    }
}
