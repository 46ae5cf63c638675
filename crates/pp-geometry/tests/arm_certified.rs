//! The certified arm motion check against an independent dense oracle (own kinematics and
//! distances, `pp-sampling/tests/common/arm.rs`): random arms of 2 to 7 links, with and without
//! self-collision, among random rectangles, circles, convex and concave polygons, on random
//! joint-space segments.
//!
//! - Soundness: whenever the certified check says valid, poses every 1e-4 rad along the segment
//!   are all free.
//! - Completeness with a margin: whenever those poses keep a clearance of at least 0.01, the
//!   certified check says valid (so it is not trivially conservative).
//! - Regression: a turn that the π/100 resolution accepts (both checked poses are free) and that
//!   collides half way; the certified check refuses it.
//!
//! Under `cargo test` (test profile) the property runs `PROPTEST_CASES` cases (default 48) on
//! segments whose largest joint change is at most 0.3 rad, and `PP_ARM_HEAVY_CASES` cases
//! (default 16) on segments up to 1 rad; CI runs 2000 of the latter in release:
//! `PP_ARM_HEAVY_CASES=2000 cargo test --release -p pp-geometry --test arm_certified`.

#[path = "../../pp-sampling/tests/common/arm.rs"]
#[allow(dead_code)]
mod oracle;

use std::f64::consts::PI;

use oracle::ArmOracle;
use pp_geometry::{CertifiedConfig, JointLimits, MotionVerdict, PlanarArm, World2};
use proptest::prelude::*;

/// Spacing of the dense oracle, in radians (largest joint change between two sampled poses).
const DENSE: f64 = 1e-4;

#[derive(Debug, Clone)]
enum Obstacle {
    Rect([f64; 2], [f64; 2]),
    Circle([f64; 2], f64),
    Polygon(Vec<[f64; 2]>),
}

#[derive(Debug, Clone)]
struct Problem {
    links: Vec<f64>,
    radius: f64,
    self_collision: bool,
    obstacles: Vec<Obstacle>,
    qa: Vec<f64>,
    qb: Vec<f64>,
}

impl Problem {
    fn build(&self) -> (PlanarArm, World2, ArmOracle) {
        let arm =
            PlanarArm::new([0.0, 0.0], &self.links, JointLimits::All([-PI, PI]), self.radius, self.self_collision)
                .unwrap();
        let mut b = World2::builder([-8.0, -8.0, 8.0, 8.0]);
        let mut oracle = ArmOracle {
            base: [0.0, 0.0],
            links: self.links.clone(),
            link_radius: self.radius,
            limits: (-PI, PI),
            self_collision: self.self_collision,
            ..ArmOracle::default()
        };
        for o in &self.obstacles {
            match o {
                Obstacle::Rect(lo, hi) => {
                    b = b.rect(*lo, *hi);
                    oracle.rects.push((*lo, *hi));
                }
                Obstacle::Circle(c, r) => {
                    b = b.circle(*c, *r);
                    oracle.circles.push((*c, *r));
                }
                Obstacle::Polygon(v) => {
                    b = b.polygon(v);
                    oracle.polygons.push(v.clone());
                }
            }
        }
        (arm, b.build().unwrap(), oracle)
    }
}

fn obstacle() -> impl Strategy<Value = Obstacle> {
    let centre = (-4.5..4.5f64, -4.5..4.5f64);
    prop_oneof![
        (centre.clone(), 0.05..0.8f64, 0.05..0.8f64)
            .prop_map(|((x, y), w, h)| Obstacle::Rect([x - w, y - h], [x + w, y + h])),
        (centre.clone(), 0.05..0.6f64).prop_map(|((x, y), r)| Obstacle::Circle([x, y], r)),
        // A convex triangle: three vertices at increasing angles around the centre.
        (centre.clone(), 0.0..2.0f64, prop::array::uniform3(0.2..0.9f64)).prop_map(|((x, y), a0, rs)| {
            Obstacle::Polygon(
                (0..3)
                    .map(|k| {
                        let a = a0 + k as f64 * 2.1;
                        [x + rs[k] * a.cos(), y + rs[k] * a.sin()]
                    })
                    .collect(),
            )
        }),
        // A concave L (notch at the top right), scaled.
        (centre, 0.2..0.8f64).prop_map(|((x, y), s)| {
            Obstacle::Polygon(
                [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]]
                    .iter()
                    .map(|p| [x + s * (p[0] - 1.0), y + s * (p[1] - 1.0)])
                    .collect(),
            )
        }),
    ]
}

prop_compose! {
    fn problem(max_delta: f64)(
        links in prop::collection::vec(0.3..1.2f64, 2..=7),
        radius in 0.0..0.1f64,
        self_collision in any::<bool>(),
        obstacles in prop::collection::vec(obstacle(), 1..=6),
        seed_q in prop::collection::vec((-PI..PI, -1.0..1.0f64), 7),
    ) -> Problem {
        let n = links.len();
        let qa: Vec<f64> = seed_q[..n].iter().map(|(q, _)| *q).collect();
        let qb: Vec<f64> = seed_q[..n].iter().map(|(q, d)| (q + d * max_delta).clamp(-PI, PI)).collect();
        Problem { links, radius, self_collision, obstacles, qa, qb }
    }
}

/// The checks of one case; returns (certified valid, dense clearance).
fn check(p: &Problem) -> Result<(bool, f64), TestCaseError> {
    let (arm, world, oracle) = p.build();
    let certified = arm.motion_certified(&world, &p.qa, &p.qb, &CertifiedConfig::default());
    let dense = oracle.motion_clearance(&p.qa, &p.qb, DENSE);
    if certified.is_valid() {
        prop_assert!(dense > 0.0, "certified valid but the dense oracle finds contact ({dense}): {p:?}");
    }
    if dense >= 0.01 {
        prop_assert!(certified.is_valid(), "dense clearance {dense} but certified says {:?}: {p:?}", certified.verdict);
    }
    // The verdict agrees with the ends: a colliding end is a collision at that end.
    if !oracle.pose_free(&p.qa) {
        prop_assert!(!certified.is_valid());
    }
    Ok((certified.is_valid(), dense))
}

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(48)))]

    #[test]
    fn certified_valid_means_dense_free(p in problem(0.3)) {
        check(&p)?;
    }
}

/// The π/100 form (directions rotated from pose to pose between the ends, boxes kept per
/// world) against the oracle at the same poses `qa + (k / n)(qb − qa)`, `k = 0..=n`: the same
/// verdict and the same first colliding pose, unless a pose's clearance is within 1e-9 of 0
/// (where rounding may go either way).
fn check_resolution(p: &Problem) -> Result<(), TestCaseError> {
    let (arm, world, oracle) = p.build();
    let res = PI / 100.0;
    let check = arm.motion_at_resolution(&world, &p.qa, &p.qb, res);
    let max_step = p.qa.iter().zip(&p.qb).map(|(a, b)| (b - a).abs()).fold(0.0, f64::max);
    let n = (max_step / res).ceil().max(1.0) as usize;
    let mut first = None;
    for k in 0..=n {
        let t = k as f64 / n as f64;
        let q: Vec<f64> = p.qa.iter().zip(&p.qb).map(|(a, b)| if k == n { *b } else { a + t * (b - a) }).collect();
        let c = oracle.pose_clearance(&q);
        if c.abs() < 1e-9 {
            return Ok(()); // a tie: either verdict is right
        }
        if c <= 0.0 {
            first = Some(t);
            break;
        }
    }
    match first {
        None => prop_assert!(check.is_valid(), "oracle free at every pose, form says {:?}: {p:?}", check.verdict),
        Some(t) => prop_assert_eq!(check.verdict, MotionVerdict::Collision { t }, "{:?}", p),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn resolution_form_matches_the_oracle_pose_by_pose(p in problem(0.3)) {
        check_resolution(&p)?;
    }
}

fn heavy_cases() -> u32 {
    std::env::var("PP_ARM_HEAVY_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(16)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(heavy_cases()))]

    /// Long segments: `PP_ARM_HEAVY_CASES=2000 cargo test --release -p pp-geometry --test arm_certified`.
    #[test]
    fn certified_valid_means_dense_free_heavy(p in problem(1.0)) {
        check(&p)?;
    }
}

/// A problem with a disc planted beside the swept links: the point `along` of the way from
/// link `link`'s joint (modulo the links) passes it at `t` of the segment, its rim `gap` from
/// the capsule's surface (negative: it cuts in), on side `side` of the point's velocity. The
/// ends often clear it while the middle does not, which is what an underestimated motion
/// bound would miss.
fn grazed(p: Problem, link: usize, t: f64, along: f64, side: bool, radius: f64, gap: f64) -> Problem {
    let (_, _, oracle) = p.build();
    let i = link % p.links.len();
    let point = |t: f64| {
        let q: Vec<f64> = p.qa.iter().zip(&p.qb).map(|(a, b)| a + t * (b - a)).collect();
        let mut joints = [[0.0; 2]; 16];
        oracle.joints(&q, &mut joints);
        let (a, b) = (joints[i], joints[i + 1]);
        [a[0] + along * (b[0] - a[0]), a[1] + along * (b[1] - a[1])]
    };
    let (x, before, after) = (point(t), point(t - 1e-6), point(t + 1e-6));
    let v = [after[0] - before[0], after[1] - before[1]];
    let speed = v[0].hypot(v[1]);
    let s = if side { 1.0 } else { -1.0 };
    // Across the point's path (any direction if it does not move).
    let normal = if speed > 0.0 { [-s * v[1] / speed, s * v[0] / speed] } else { [0.0, s] };
    let d = p.radius + radius + gap;
    let mut p = p;
    p.obstacles = vec![Obstacle::Circle([x[0] + d * normal[0], x[1] + d * normal[1]], radius)];
    p
}

prop_compose! {
    fn grazing(max_delta: f64)(
        p in problem(max_delta),
        link in 0..7usize,
        t in 0.15..0.85f64,
        along in 0.0..1.0f64,
        side in any::<bool>(),
        radius in 0.002..0.1f64,
        gap in -2e-3..2e-3f64,
    ) -> Problem {
        grazed(p, link, t, along, side, radius, gap)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(256)))]

    /// Soundness where it is tested hardest: a disc against the swept links in mid-motion.
    #[test]
    fn certified_valid_means_dense_free_grazing(p in grazing(0.3)) {
        check(&p)?;
    }

    #[test]
    fn certified_valid_means_dense_free_grazing_long(p in grazing(1.0)) {
        check(&p)?;
    }
}

/// Non-vacuity of the property: over a fixed batch of random cases both verdicts occur often.
#[test]
fn the_property_sees_both_verdicts() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let mut runner = TestRunner::new_with_rng(Config::default(), TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]));
    let (mut valid, mut invalid) = (0, 0);
    for _ in 0..40 {
        let p = problem(0.1).new_tree(&mut runner).unwrap().current();
        let (ok, _) = check(&p).unwrap();
        if ok { valid += 1 } else { invalid += 1 }
    }
    assert!(valid >= 8 && invalid >= 8, "{valid} valid, {invalid} invalid");
}

/// The per-thread pose cache (ends known from earlier calls) changes no verdict: each case is
/// checked warm (after the reversed motion, a shorter one from the same start and the same
/// motion again) and cold (on a fresh thread).
#[test]
fn cached_ends_change_no_verdict() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let mut runner = TestRunner::new_with_rng(Config::default(), TestRng::from_seed(RngAlgorithm::ChaCha, &[9; 32]));
    let c = CertifiedConfig::default();
    for _ in 0..40 {
        let p = problem(0.3).new_tree(&mut runner).unwrap().current();
        let (arm, world, _) = p.build();
        let half: Vec<f64> = p.qa.iter().zip(&p.qb).map(|(a, b)| a + 0.1 * (b - a)).collect();
        let _ = arm.motion_certified(&world, &p.qb, &p.qa, &c);
        let _ = arm.motion_certified(&world, &p.qa, &half, &c); // caches qa with a smaller cap
        let warm = arm.motion_certified(&world, &p.qa, &p.qb, &c);
        let again = arm.motion_certified(&world, &p.qa, &p.qb, &c);
        let cold = std::thread::scope(|s| s.spawn(|| arm.motion_certified(&world, &p.qa, &p.qb, &c)).join().unwrap());
        assert_eq!(warm.verdict, cold.verdict, "{p:?}");
        assert_eq!(again.verdict, cold.verdict, "{p:?}");
        assert!(again.counts.queries() <= cold.counts.queries());
    }
    // A colliding end stays a collision when its clearances come from the cache.
    let arm = PlanarArm::new([0.0, 0.0], &[1.0, 1.0], JointLimits::All([-PI, PI]), 0.05, false).unwrap();
    let world = World2::builder([-3.0, -3.0, 3.0, 3.0]).circle([2.0, 0.0], 0.2).build().unwrap();
    let (hit, free) = ([0.0, 0.0], [1.5, 0.0]);
    for _ in 0..3 {
        assert_eq!(arm.motion_certified(&world, &hit, &free, &c).verdict, MotionVerdict::Collision { t: 0.0 });
        assert_eq!(arm.motion_certified(&world, &free, &hit, &c).verdict, MotionVerdict::Collision { t: 1.0 });
    }
}

/// The arm5 fixture's arm (five 1 m links, radius 0.05) and a 1 cm post on the tip's path half
/// way through a π/100 base turn: the two poses the resolution form checks are free, the middle
/// one is not.
fn slipping_post() -> (PlanarArm, World2, ArmOracle, [f64; 5], [f64; 5]) {
    let arm = PlanarArm::new([0.0, 0.0], &[1.0; 5], JointLimits::All([-PI, PI]), 0.05, false).unwrap();
    let mid = PI / 200.0;
    let post = ([4.99 * mid.cos(), 4.99 * mid.sin()], 0.01);
    let world = World2::builder([-6.0, -6.0, 6.0, 6.0]).circle(post.0, post.1).build().unwrap();
    let oracle = ArmOracle {
        links: vec![1.0; 5],
        link_radius: 0.05,
        limits: (-PI, PI),
        circles: vec![post],
        ..ArmOracle::default()
    };
    (arm, world, oracle, [0.0; 5], [PI / 100.0, 0.0, 0.0, 0.0, 0.0])
}

#[test]
fn regression_resolution_accepts_a_colliding_turn_certified_refuses_it() {
    let (arm, world, oracle, qa, qb) = slipping_post();
    assert!(oracle.pose_free(&qa) && oracle.pose_free(&qb));
    assert!(!oracle.motion_free(&qa, &qb, DENSE), "the turn really collides");
    assert!(arm.motion_valid(&world, &qa, &qb, Some(PI / 100.0)), "π/100 checks only the two free ends");
    let check = arm.motion_certified(&world, &qa, &qb, &CertifiedConfig::default());
    assert_eq!(check.verdict, MotionVerdict::Collision { t: 0.5 });
}

#[test]
fn joint_limits_bad_input_floor_and_budget() {
    let arm = PlanarArm::new([0.0, 0.0], &[1.0, 1.0], JointLimits::PerJoint(vec![[-1.0, 1.0], [0.0, 2.0]]), 0.1, false)
        .unwrap();
    let empty = World2::builder([-3.0, -3.0, 3.0, 3.0]).build().unwrap();
    let c = CertifiedConfig::default();
    // Ends inside the box of limits: the whole segment is (no query of obstacles needed).
    assert!(arm.motion_certified(&empty, &[-1.0, 0.0], &[1.0, 2.0], &c).is_valid());
    assert_eq!(arm.motion_certified(&empty, &[0.0, 0.0], &[1.1, 1.0], &c).verdict, MotionVerdict::OutOfLimits);
    assert_eq!(arm.motion_certified(&empty, &[0.0, -0.1], &[0.0, 1.0], &c).verdict, MotionVerdict::OutOfLimits);
    assert_eq!(arm.motion_certified(&empty, &[0.0], &[0.0, 1.0], &c).verdict, MotionVerdict::BadInput);
    assert_eq!(arm.motion_certified(&empty, &[f64::NAN, 0.0], &[0.0, 1.0], &c).verdict, MotionVerdict::BadInput);
    let bad = CertifiedConfig { min_step: 0.0, ..CertifiedConfig::default() };
    assert_eq!(arm.motion_certified(&empty, &[0.0, 0.0], &[0.0, 1.0], &bad).verdict, MotionVerdict::BadInput);

    // Grazing: the tip passes 1e-8 outside a post's reach half way through a base turn. Every
    // pose is free, but the bound cannot be met above the floor: declared unresolved (invalid).
    let one = PlanarArm::new([0.0, 0.0], &[1.0], JointLimits::All([-PI, PI]), 0.1, false).unwrap();
    let d = 1.0 + 0.1 + 0.2 + 1e-8; // link end + radius + post radius + gap
    let post =
        World2::builder([-3.0, -3.0, 3.0, 3.0]).circle([d * 0.1f64.cos(), d * 0.1f64.sin()], 0.2).build().unwrap();
    let graze = one.motion_certified(&post, &[0.0], &[0.2], &c);
    assert!(matches!(graze.verdict, MotionVerdict::Unresolved { .. }), "{graze:?}");
    // With a coarser floor it gives up sooner, with the same verdict.
    let coarse = CertifiedConfig { min_step: 1e-3, ..CertifiedConfig::default() };
    let graze_coarse = one.motion_certified(&post, &[0.0], &[0.2], &coarse);
    assert!(matches!(graze_coarse.verdict, MotionVerdict::Unresolved { .. }));
    assert!(graze_coarse.counts.poses < graze.counts.poses);
    // A small budget ends the same check early.
    let tight = CertifiedConfig { max_queries: 6, ..CertifiedConfig::default() };
    assert_eq!(one.motion_certified(&post, &[0.0], &[0.2], &tight).verdict, MotionVerdict::BudgetExhausted);
}

#[test]
fn self_collision_is_certified_with_the_relative_bound() {
    // Three links; folding joint 1 and 2 brings link 2 back across link 0.
    let limits = JointLimits::All([-PI, PI]);
    let with = PlanarArm::new([0.0, 0.0], &[2.0, 1.0, 2.0], limits.clone(), 0.05, true).unwrap();
    let without = PlanarArm::new([0.0, 0.0], &[2.0, 1.0, 2.0], limits, 0.05, false).unwrap();
    let empty = World2::builder([-5.0, -5.0, 5.0, 5.0]).build().unwrap();
    let c = CertifiedConfig::default();
    let (qa, qb) = ([0.0, 0.3, 0.3], [0.0, 0.9 * PI, 0.9 * PI]);
    assert!(without.motion_certified(&empty, &qa, &qb, &c).is_valid());
    let folded = with.motion_certified(&empty, &qa, &qb, &c);
    assert!(matches!(folded.verdict, MotionVerdict::Collision { .. }), "{folded:?}");
    assert!(folded.counts.pair_queries > 0);
    // A base turn alone never changes the links' relative pose: certified from the two ends.
    let turn = with.motion_certified(&empty, &[0.1, 0.3, 0.3], &[3.0, 0.3, 0.3], &c); // ends not cached
    assert!(turn.is_valid());
    assert_eq!((turn.counts.poses, turn.counts.pair_queries), (2, 2));
}
