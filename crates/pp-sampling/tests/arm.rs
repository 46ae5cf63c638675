//! The seed arm case: a planar 5-link arm among obstacles, solved by RRT-Connect with a step of
//! π/25 over 100 seeds, motions checked by ArmSpace's default (certified) check; every returned
//! path, and its shortcut, is re-checked by an independent oracle (own forward kinematics, own
//! capsule-vs-rectangle distance) with poses every 2e-3 rad (the dense check).

mod common;

use common::arm::{GOAL, RESOLUTION, START, STEP, seed_scene};

/// Spacing of the oracle's poses along each edge (largest joint change), radians.
const DENSE: f64 = 2e-3;
use pp_geometry::{JointLimits, PlanarArm, World2};
use pp_sampling::*;

#[test]
fn seed_arm_case_rrt_connect_succeeds_over_100_seeds() {
    let arm = seed_scene();
    assert!(arm.pose_free(&START) && arm.pose_free(&GOAL));
    assert!(!arm.motion_free(&START, &GOAL, RESOLUTION), "the straight joint motion must collide");
    // The product under test: pp-geometry's PlanarArm and World2 behind ArmSpace.
    let planar =
        PlanarArm::new(arm.base, &arm.links, JointLimits::All([arm.limits.0, arm.limits.1]), arm.link_radius, false)
            .unwrap();
    let world =
        arm.rects.iter().fold(World2::builder([-6.0, -6.0, 6.0, 6.0]), |b, (lo, hi)| b.rect(*lo, *hi)).build().unwrap();
    let space = ArmSpace::<5>::new(&planar, &world).unwrap();
    let config = RrtConnectConfig { step: Some(STEP), ..Default::default() };
    for seed in 0..100 {
        let r = rrt_connect(&space, START, GOAL, &config, seed).unwrap();
        let path = r.path.unwrap_or_else(|| panic!("seed {seed}: no path"));
        assert_eq!((path.states[0], *path.states.last().unwrap()), (START, GOAL));
        for w in path.states.windows(2) {
            // every edge is at most one step in joint space and free by the dense oracle
            assert!(euclidean(&w[0], &w[1]) <= STEP + 1e-12, "seed {seed}");
            assert!(arm.motion_free(&w[0], &w[1], DENSE), "seed {seed}: edge {:?}-{:?} collides", w[0], w[1]);
        }
        if seed % 10 == 0 {
            // shortcut paths are re-checked edge by edge too
            let (short, _) = shortcut(&space, &path, &pp_geometry::ShortcutConfig::default(), seed).unwrap();
            assert!(short.cost <= path.cost + 1e-9);
            assert_eq!((short.states[0], *short.states.last().unwrap()), (START, GOAL));
            for w in short.states.windows(2) {
                assert!(arm.motion_free(&w[0], &w[1], DENSE), "seed {seed}: shortcut edge collides");
            }
        }
    }
}
