//! Planners on `pp_geometry::World2` (disc robot), checked by an independent oracle that samples
//! each edge densely and measures distances to rectangles and circles with its own math.

mod common;

use pp_geometry::World2;
use pp_sampling::*;
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Shapes {
    rects: Vec<([f64; 2], [f64; 2])>,
    circles: Vec<([f64; 2], f64)>,
}

impl Shapes {
    fn world(&self) -> World2 {
        let mut b = World2::builder([0.0, 0.0, 20.0, 20.0]);
        for (lo, hi) in &self.rects {
            b = b.rect(*lo, *hi);
        }
        for (c, r) in &self.circles {
            b = b.circle(*c, *r);
        }
        b.build().unwrap()
    }

    /// Oracle: the disc of radius `r` at `p` is free (strictly farther than `r` from every shape,
    /// centre inside the bounds).
    fn free(&self, p: [f64; 2], r: f64) -> bool {
        if !(0.0..=20.0).contains(&p[0]) || !(0.0..=20.0).contains(&p[1]) {
            return false;
        }
        let rect_ok = self.rects.iter().all(|(lo, hi)| {
            let dx = (lo[0] - p[0]).max(p[0] - hi[0]).max(0.0);
            let dy = (lo[1] - p[1]).max(p[1] - hi[1]).max(0.0);
            dx.hypot(dy) > r
        });
        rect_ok && self.circles.iter().all(|(c, cr)| (p[0] - c[0]).hypot(p[1] - c[1]) > cr + r)
    }

    fn check(&self, path: &StatePath<2>, start: [f64; 2], goal: [f64; 2], r: f64) -> Result<(), String> {
        if path.states.first() != Some(&start) || path.states.last() != Some(&goal) {
            return Err("path does not join start and goal".into());
        }
        for w in path.states.windows(2) {
            let (a, b) = (w[0], w[1]);
            let n = ((b[0] - a[0]).hypot(b[1] - a[1]) / 1e-3).ceil().max(1.0) as usize;
            for k in 0..=n {
                let t = k as f64 / n as f64;
                let p = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
                if !self.free(p, r) {
                    return Err(format!("{p:?} on edge {a:?}-{b:?} collides"));
                }
            }
        }
        Ok(())
    }
}

fn shapes() -> impl Strategy<Value = Shapes> {
    let rects = prop::collection::vec((0.0..18.0f64, 0.0..18.0f64, 0.3..4.0f64, 0.3..4.0f64), 0..10)
        .prop_map(|v| v.into_iter().map(|(x, y, w, h)| ([x, y], [x + w, y + h])).collect());
    let circles = prop::collection::vec((0.0..20.0f64, 0.0..20.0f64, 0.2..2.5f64), 0..12)
        .prop_map(|v| v.into_iter().map(|(x, y, r)| ([x, y], r)).collect());
    (rects, circles).prop_map(|(rects, circles)| Shapes { rects, circles })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(16)))]

    #[test]
    fn disc_paths_never_collide(
        shapes in shapes(),
        radius in 0.0..0.6f64,
        pts in prop::collection::vec((0.0..20.0f64, 0.0..20.0f64), 30),
        seed in 0u64..10_000,
    ) {
        let world = shapes.world();
        let space = DiscSpace::new(&world, radius).unwrap();
        let free: Vec<[f64; 2]> = pts.into_iter().map(|(x, y)| [x, y]).filter(|p| shapes.free(*p, radius)).take(2).collect();
        prop_assume!(free.len() == 2);
        let (s, g) = (free[0], free[1]);
        let results = [
            ("rrt", rrt(&space, s, g, &RrtConfig { step: Some(1.0), termination: Termination::iterations(3000), ..Default::default() }, seed).unwrap()),
            ("rrt_connect", rrt_connect(&space, s, g, &RrtConnectConfig { step: Some(1.0), termination: Termination::iterations(3000), ..Default::default() }, seed).unwrap()),
            ("rrt_star", rrt_star(&space, s, g, &RrtStarConfig { step: Some(1.0), termination: Termination::iterations(1500), ..Default::default() }, seed).unwrap()),
            ("informed_rrt_star", informed_rrt_star(&space, s, g, &RrtStarConfig { step: Some(1.0), termination: Termination::iterations(1500), ..Default::default() }, seed).unwrap()),
            ("bit_star", bit_star(&space, s, g, &BitStarConfig { max_batches: 8, ..Default::default() }, seed).unwrap()),
        ];
        for (name, r) in &results {
            if let Some(p) = &r.path {
                let verdict = shapes.check(p, s, g, radius);
                prop_assert!(verdict.is_ok(), "{}: {:?}", name, verdict);
                let (short, _) = shortcut(&space, p, &pp_geometry::ShortcutConfig::default(), seed).unwrap();
                let verdict = shapes.check(&short, s, g, radius);
                prop_assert!(verdict.is_ok(), "{} shortcut: {:?}", name, verdict);
                prop_assert!(short.cost <= p.cost + 1e-9, "{}: shortcut made the path longer", name);
            }
        }
    }
}

#[test]
fn disc_robot_goes_through_the_gap_in_a_wall() {
    // Wall x in [9, 11] with a gap y in (9, 11); a disc of radius 0.5 fits, one of 1.0 does not.
    let shapes = Shapes { rects: vec![([9.0, 0.0], [11.0, 9.0]), ([9.0, 11.0], [11.0, 20.0])], circles: vec![] };
    let world = shapes.world();
    let (s, g) = ([2.0, 2.0], [18.0, 18.0]);
    let space = DiscSpace::new(&world, 0.5).unwrap();
    for seed in 0..10 {
        let r = rrt_connect(&space, s, g, &RrtConnectConfig::default(), seed).unwrap();
        shapes.check(&r.path.unwrap(), s, g, 0.5).unwrap();
    }
    let fat = DiscSpace::new(&world, 1.0).unwrap();
    let r = rrt_connect(
        &fat,
        s,
        g,
        &RrtConnectConfig { termination: Termination::iterations(3000), ..Default::default() },
        0,
    )
    .unwrap();
    assert!(r.path.is_none(), "a disc of radius 1 cannot pass a gap of width 2 (touching collides)");
    assert!(matches!(
        rrt(&space, [10.0, 10.0 - 0.6], g, &RrtConfig::default(), 0),
        Err(SamplingError::InCollision { what: "start", .. })
    ));
}
