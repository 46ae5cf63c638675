//! PlanarArm: forward kinematics against hand-computed values, collision against an
//! independent dense-sampling oracle, self-collision, joint-space motion and bad input.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use pp_geometry::{GeometryError, JointLimits, PlanarArm, World2};
use proptest::prelude::*;

fn close(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
}

#[test]
fn forward_kinematics_hand_computed() {
    let arm = PlanarArm::new([1.0, 2.0], &[2.0, 1.0, 0.5], JointLimits::All([-PI, PI]), 0.0, false).unwrap();
    // q = (π/2, -π/2, π/4): link 0 straight up, link 1 along +x, link 2 at 45°.
    let p = arm.forward_kinematics(&[FRAC_PI_2, -FRAC_PI_2, FRAC_PI_4]);
    let s = 0.5 * FRAC_PI_4.cos();
    let expect = [[1.0, 2.0], [1.0, 4.0], [2.0, 4.0], [2.0 + s, 4.0 + s]];
    assert_eq!(p.len(), 4);
    for (a, b) in p.iter().zip(expect) {
        assert!(close(*a, b), "{a:?} vs {b:?}");
    }
    // Folded back on itself: q = (0, π, 0) returns along the first link.
    let p = arm.forward_kinematics(&[0.0, PI, 0.0]);
    assert!(close(p[3], [1.0 + 2.0 - 1.0 - 0.5, 2.0]), "{:?}", p[3]);
}

#[test]
fn self_collision_of_a_folded_arm() {
    let limits = JointLimits::All([-PI, PI]);
    let world = World2::builder([-5.0, -5.0, 5.0, 5.0]).build().unwrap();
    let folded = [0.0, 0.9 * PI, 0.9 * PI]; // link 2 crosses back over link 0
    let with = PlanarArm::new([0.0, 0.0], &[2.0, 1.0, 2.0], limits.clone(), 0.05, true).unwrap();
    let without = PlanarArm::new([0.0, 0.0], &[2.0, 1.0, 2.0], limits, 0.05, false).unwrap();
    assert!(!with.config_valid(&world, &folded));
    assert!(without.config_valid(&world, &folded));
    assert!(with.config_valid(&world, &[0.0, 0.3, 0.3]));
}

#[test]
fn limits_and_motion_resolution() {
    let arm = PlanarArm::new([0.0, 0.0], &[1.0, 1.0], JointLimits::PerJoint(vec![[-1.0, 1.0], [0.0, 2.0]]), 0.0, false)
        .unwrap();
    let world = World2::builder([-3.0, -3.0, 3.0, 3.0]).build().unwrap();
    assert!(arm.config_valid(&world, &[0.5, 1.0]));
    assert!(!arm.config_valid(&world, &[1.5, 1.0]));
    assert!(!arm.config_valid(&world, &[0.5, -0.1]));
    assert!(!arm.config_valid(&world, &[0.5])); // wrong length
    assert!(!arm.motion_valid(&world, &[0.0, 0.0], &[0.0, 1.0], Some(0.0)));
    // A thin post at the tip's path: a motion sweeping across it fails at a fine resolution.
    let post = World2::builder([-3.0, -3.0, 3.0, 3.0])
        .circle([2.0f64.sqrt(), 2.0f64.sqrt()].map(|v| v * 0.999), 0.01)
        .build()
        .unwrap();
    assert!(!arm.motion_valid(&post, &[0.0, 0.0], &[1.0, 0.0], Some(0.001)));
    assert!(arm.motion_valid(&post, &[0.0, 0.0], &[0.5, 0.0], Some(0.001)));
    // The documented limit of a discretised check: at 0.5 rad per step the post slips through.
    assert!(arm.motion_valid(&post, &[0.0, 0.0], &[1.0, 0.0], Some(0.5)));
}

#[test]
fn bad_input_is_typed() {
    let l = JointLimits::All([-PI, PI]);
    assert!(matches!(PlanarArm::new([0.0, 0.0], &[], l.clone(), 0.1, false), Err(GeometryError::InvalidArm { .. })));
    assert!(matches!(
        PlanarArm::new([0.0, 0.0], &[1.0, -1.0], l.clone(), 0.1, false),
        Err(GeometryError::InvalidArm { .. })
    ));
    assert!(matches!(
        PlanarArm::new([0.0, 0.0], &[1.0], l.clone(), -0.1, false),
        Err(GeometryError::NegativeRadius { .. })
    ));
    assert!(matches!(PlanarArm::new([f64::NAN, 0.0], &[1.0], l, 0.1, false), Err(GeometryError::NonFinite { .. })));
    assert!(matches!(
        PlanarArm::new([0.0, 0.0], &[1.0, 1.0], JointLimits::PerJoint(vec![[0.0, 1.0]]), 0.1, false),
        Err(GeometryError::InvalidArm { .. })
    ));
    assert!(matches!(
        PlanarArm::new([0.0, 0.0], &[1.0], JointLimits::All([1.0, 0.0]), 0.1, false),
        Err(GeometryError::InvalidArm { .. })
    ));
}

/// Independent FK (absolute angles summed by hand) and dense sampling of each link.
fn oracle_valid(world: &World2, links: &[f64], r: f64, q: &[f64]) -> bool {
    let mut p = [0.0f64, 0.0];
    let mut th = 0.0;
    for (l, a) in links.iter().zip(q) {
        th += a;
        let e = [p[0] + l * th.cos(), p[1] + l * th.sin()];
        let n = 4000;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let x = [p[0] + t * (e[0] - p[0]), p[1] + t * (e[1] - p[1])];
            if world.obstacles().iter().any(|o| o.distance(x) <= r) {
                return false;
            }
        }
        p = e;
    }
    true
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(32)))]

    #[test]
    fn config_valid_agrees_with_dense_oracle(
        circles in prop::collection::vec(((-4.0..4.0f64, -4.0..4.0f64), 0.1..0.8f64), 1..6),
        qs in prop::collection::vec(prop::collection::vec(-PI..PI, 3), 20),
        r in 0.0..0.2f64,
    ) {
        let world = circles.iter().fold(World2::builder([-5.0, -5.0, 5.0, 5.0]), |b, ((x, y), rc)| b.circle([*x, *y], *rc)).build().unwrap();
        let links = [1.5, 1.0, 1.0];
        let arm = PlanarArm::new([0.0, 0.0], &links, JointLimits::All([-PI, PI]), r, false).unwrap();
        for q in qs {
            let exact = arm.config_valid(&world, &q);
            let dense = oracle_valid(&world, &links, r, &q);
            // A sampled collision must be found by the exact check; an exact collision must be
            // within the sample spacing (1.5 / 4000) of some sample.
            if !dense {
                prop_assert!(!exact, "dense oracle collides but config_valid is true, q {:?}", q);
            }
            if !exact {
                prop_assert!(!oracle_valid(&world, &links, r + 1e-3, &q), "exact invalid but no sample within r + 1e-3, q {:?}", q);
            }
        }
    }
}
