//! Planners on `pp_geometry::World3` (sphere robot), checked by an independent oracle that
//! samples each edge densely and measures distances to boxes and spheres with its own math.

mod common;

use pp_geometry::World3;
use pp_sampling::*;
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Shapes3 {
    boxes: Vec<([f64; 3], [f64; 3])>,
    spheres: Vec<([f64; 3], f64)>,
}

impl Shapes3 {
    fn world(&self) -> World3 {
        let b = self
            .boxes
            .iter()
            .fold(World3::builder([0.0, 0.0, 0.0, 10.0, 10.0, 10.0]), |b, (lo, hi)| b.cuboid(*lo, *hi));
        self.spheres.iter().fold(b, |b, (c, r)| b.sphere(*c, *r)).build().unwrap()
    }

    fn free(&self, p: [f64; 3], r: f64) -> bool {
        if p.iter().any(|x| !(0.0..=10.0).contains(x)) {
            return false;
        }
        let box_ok = self.boxes.iter().all(|(lo, hi)| {
            let d: f64 = (0..3).map(|i| (lo[i] - p[i]).max(p[i] - hi[i]).max(0.0).powi(2)).sum();
            d.sqrt() > r
        });
        let dist = |c: &[f64; 3]| (0..3).map(|i| (p[i] - c[i]).powi(2)).sum::<f64>().sqrt();
        box_ok && self.spheres.iter().all(|(c, cr)| dist(c) > cr + r)
    }

    fn check(&self, path: &StatePath<3>, start: [f64; 3], goal: [f64; 3], r: f64) -> Result<(), String> {
        if path.states.first() != Some(&start) || path.states.last() != Some(&goal) {
            return Err("path does not join start and goal".into());
        }
        for w in path.states.windows(2) {
            let (a, b) = (w[0], w[1]);
            let n = (euclidean(&a, &b) / 1e-3).ceil().max(1.0) as usize;
            for k in 0..=n {
                let t = k as f64 / n as f64;
                let p = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t];
                if !self.free(p, r) {
                    return Err(format!("{p:?} on edge {a:?}-{b:?} collides"));
                }
            }
        }
        Ok(())
    }
}

fn shapes3() -> impl Strategy<Value = Shapes3> {
    let boxes = prop::collection::vec((prop::array::uniform3(0.0..9.0f64), prop::array::uniform3(0.3..3.0f64)), 0..6)
        .prop_map(|v| {
            v.into_iter().map(|(lo, size)| (lo, [lo[0] + size[0], lo[1] + size[1], lo[2] + size[2]])).collect()
        });
    let spheres = prop::collection::vec((prop::array::uniform3(0.0..10.0f64), 0.3..2.0f64), 0..6);
    (boxes, spheres).prop_map(|(boxes, spheres)| Shapes3 { boxes, spheres })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(12)))]

    #[test]
    fn sphere_paths_never_collide(
        shapes in shapes3(),
        radius in 0.0..0.4f64,
        pts in prop::collection::vec(prop::array::uniform3(0.0..10.0f64), 30),
        seed in 0u64..10_000,
    ) {
        let world = shapes.world();
        let space = SphereSpace::new(&world, radius).unwrap();
        let free: Vec<[f64; 3]> = pts.into_iter().filter(|p| shapes.free(*p, radius)).take(2).collect();
        prop_assume!(free.len() == 2);
        let (s, g) = (free[0], free[1]);
        let star = RrtStarConfig { termination: Termination::iterations(1000), ..Default::default() };
        let results = [
            ("rrt", rrt(&space, s, g, &RrtConfig { termination: Termination::iterations(3000), ..Default::default() }, seed).unwrap()),
            ("rrt_connect", rrt_connect(&space, s, g, &RrtConnectConfig { termination: Termination::iterations(3000), ..Default::default() }, seed).unwrap()),
            ("rrt_star", rrt_star(&space, s, g, &star, seed).unwrap()),
            ("informed_rrt_star", informed_rrt_star(&space, s, g, &star, seed).unwrap()),
            ("bit_star", bit_star(&space, s, g, &BitStarConfig { max_batches: 5, ..Default::default() }, seed).unwrap()),
        ];
        for (name, r) in &results {
            if let Some(p) = &r.path {
                let verdict = shapes.check(p, s, g, radius);
                prop_assert!(verdict.is_ok(), "{}: {:?}", name, verdict);
                let (short, _) = shortcut(&space, p, &pp_geometry::ShortcutConfig::default(), seed).unwrap();
                let verdict = shapes.check(&short, s, g, radius);
                prop_assert!(verdict.is_ok(), "{} shortcut: {:?}", name, verdict);
            }
        }
    }
}

#[test]
fn sphere_goes_through_the_hole_in_a_wall() {
    // Wall x in [4, 6] with a 2 x 2 hole around (5, 7, 7); start and goal far from the hole.
    let shapes = Shapes3 {
        boxes: vec![
            ([4.0, -1.0, -1.0], [6.0, 6.0, 11.0]),
            ([4.0, 8.0, -1.0], [6.0, 11.0, 11.0]),
            ([4.0, 6.0, -1.0], [6.0, 8.0, 6.0]),
            ([4.0, 6.0, 8.0], [6.0, 8.0, 11.0]),
        ],
        spheres: vec![([2.0, 3.0, 3.0], 0.8)],
    };
    let world = shapes.world();
    let space = SphereSpace::new(&world, 0.4).unwrap();
    let (s, g) = ([1.0, 2.0, 2.0], [9.0, 2.0, 2.0]);
    for seed in 0..5 {
        let runs = [
            rrt(&space, s, g, &RrtConfig { step: Some(0.5), ..Default::default() }, seed).unwrap(),
            rrt_connect(&space, s, g, &RrtConnectConfig { step: Some(0.5), ..Default::default() }, seed).unwrap(),
            rrt_star(
                &space,
                s,
                g,
                &RrtStarConfig { termination: Termination::iterations(4000), ..Default::default() },
                seed,
            )
            .unwrap(),
            informed_rrt_star(
                &space,
                s,
                g,
                &RrtStarConfig { termination: Termination::iterations(4000), ..Default::default() },
                seed,
            )
            .unwrap(),
            bit_star(&space, s, g, &BitStarConfig { max_batches: 10, ..Default::default() }, seed).unwrap(),
        ];
        for (k, r) in runs.iter().enumerate() {
            let p = r.path.as_ref().unwrap_or_else(|| panic!("planner {k} seed {seed}: no path"));
            shapes.check(p, s, g, 0.4).unwrap_or_else(|e| panic!("planner {k} seed {seed}: {e}"));
        }
    }
}
