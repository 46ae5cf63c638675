//! The distance transform, inflation and cost gradient against brute force: for every
//! cell, the minimum over all blocked cells of the squared Euclidean distance.

mod common;

use pp_grid::inflate::{
    CostGradient, NO_OBSTACLE, cost_gradient, distance_transform, distance_transform3, inflate, inflate3,
    squared_distance_transform, squared_distance_transform3,
};
use pp_grid::{Grid2, Grid3};
use proptest::prelude::*;

fn brute2(g: &Grid2) -> Vec<u64> {
    let blocked: Vec<_> = (0..g.n_cells()).filter(|&i| g.is_blocked_index(i)).map(|i| g.cell(i)).collect();
    (0..g.n_cells())
        .map(|i| {
            let c = g.cell(i);
            blocked
                .iter()
                .map(|b| u64::from(c.x.abs_diff(b.x)).pow(2) + u64::from(c.y.abs_diff(b.y)).pow(2))
                .min()
                .unwrap_or(NO_OBSTACLE)
        })
        .collect()
}

fn brute3(g: &Grid3) -> Vec<u64> {
    let blocked: Vec<_> = (0..g.n_cells()).filter(|&i| g.is_blocked_index(i)).map(|i| g.cell(i)).collect();
    (0..g.n_cells())
        .map(|i| {
            let c = g.cell(i);
            blocked
                .iter()
                .map(|b| {
                    u64::from(c.x.abs_diff(b.x)).pow(2)
                        + u64::from(c.y.abs_diff(b.y)).pow(2)
                        + u64::from(c.z.abs_diff(b.z)).pow(2)
                })
                .min()
                .unwrap_or(NO_OBSTACLE)
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(96)))]

    #[test]
    fn edt2_equals_brute_force(g in common::grid2(24, 24)) {
        let exact = brute2(&g);
        prop_assert_eq!(&squared_distance_transform(&g), &exact);
        let d = distance_transform(&g);
        for (i, &e) in exact.iter().enumerate() {
            let want = if e == NO_OBSTACLE { f64::INFINITY } else { (e as f64).sqrt() };
            prop_assert_eq!(d[i], want);
        }
    }

    #[test]
    fn edt2_wide_grids_equal_brute_force(g in common::grid2(100, 6)) {
        // Wider than the 32-column cache block of the column pass.
        prop_assert_eq!(&squared_distance_transform(&g), &brute2(&g));
    }

    #[test]
    fn edt3_equals_brute_force(g in common::grid3(9)) {
        let exact = brute3(&g);
        prop_assert_eq!(&squared_distance_transform3(&g), &exact);
        prop_assert_eq!(distance_transform3(&g).iter().filter(|d| d.is_finite()).count(),
            exact.iter().filter(|&&e| e != NO_OBSTACLE).count());
    }

    #[test]
    fn inflation_equals_brute_force(g in common::grid2(20, 20), r in 0.0f64..6.0, exact_r in 0u64..30) {
        // Random radii and radii that are exactly a distance (√k), where `<=` matters.
        for radius in [r, (exact_r as f64).sqrt()] {
            let fat = inflate(&g, radius).unwrap();
            for (i, &e) in brute2(&g).iter().enumerate() {
                let want = e != NO_OBSTACLE && (e as f64).sqrt() <= radius;
                prop_assert_eq!(fat.is_blocked_index(i), want, "cell {} radius {}", g.cell(i), radius);
            }
        }
    }

    #[test]
    fn inflation3_equals_brute_force(g in common::grid3(7), r in 0.0f64..4.0) {
        let fat = inflate3(&g, r).unwrap();
        for (i, &e) in brute3(&g).iter().enumerate() {
            prop_assert_eq!(fat.is_blocked_index(i), e != NO_OBSTACLE && (e as f64).sqrt() <= r);
        }
    }

    #[test]
    fn gradient_equals_formula_on_brute_distances(
        g in common::grid2(16, 16), inflation in 0.0f64..6.0, inscribed in 0.0f64..2.0,
        k in 0.0f64..3.0, max_cost in 1u8..=255,
    ) {
        let p = CostGradient { inflation_radius: inflation, inscribed_radius: inscribed, cost_scaling_factor: k, max_cost };
        let c = cost_gradient(&g, &p).unwrap();
        for (i, &e) in brute2(&g).iter().enumerate() {
            prop_assert_eq!(c.is_blocked_index(i), g.is_blocked_index(i));
            if g.is_blocked_index(i) {
                continue;
            }
            let d = if e == NO_OBSTACLE { f64::INFINITY } else { (e as f64).sqrt() };
            let want = if inflation < d {
                1
            } else if d <= inscribed {
                max_cost
            } else {
                let raw = 1.0 + (f64::from(max_cost - 1) * (-k * (d - inscribed)).exp()).round();
                raw.min(f64::from(max_cost)) as u8
            };
            prop_assert_eq!(c.cost_index(i), want, "cell {} d {}", g.cell(i), d);
        }
    }
}

const FIXTURE: &str = "\
..........
..........
...##.....
...##.....
..........
.......#..
..........
#.........
";

#[test]
fn inflated_fixture_snapshot() {
    let g = Grid2::from_ascii(FIXTURE).unwrap();
    let fat = inflate(&g, 1.5).unwrap();
    insta::assert_snapshot!("inflate_r1_5", fat.to_ascii());
    let graded = cost_gradient(
        &g,
        &CostGradient { inflation_radius: 3.0, inscribed_radius: 0.0, cost_scaling_factor: 1.0, max_cost: 9 },
    )
    .unwrap();
    insta::assert_snapshot!("cost_gradient_r3_max9", graded.to_ascii());
}
