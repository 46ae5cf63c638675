//! The world ↔ cell conversion of `RosMapInfo`: cell `(x, y)` counts columns from the left
//! and rows from the top of the image; metres have y up from `origin`, the lower-left
//! corner of the lower-left cell, turned by its yaw.

use pp_grid::Cell2;
use pp_grid::ros::RosMapInfo;
use proptest::prelude::*;

fn info() -> impl Strategy<Value = RosMapInfo> {
    (1e-3f64..10.0, -1e3f64..1e3, -1e3f64..1e3, -3.2f64..3.2, 1u32..500, 1u32..500).prop_map(
        |(resolution, x, y, yaw, width, height)| RosMapInfo { resolution, origin: [x, y, yaw], width, height },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// A cell's centre lies in that cell.
    #[test]
    fn cell_centre_round_trips(info in info(), fx in 0.0f64..1.0, fy in 0.0f64..1.0) {
        let cell = Cell2::new((fx * f64::from(info.width)) as u32 % info.width, (fy * f64::from(info.height)) as u32 % info.height);
        let (x, y) = info.cell_to_world(cell);
        prop_assert_eq!(info.world_to_cell(x, y), Some(cell));
    }

    /// Any point of the map lies in the cell whose centre is within half a diagonal, and
    /// the cell's row grows as the point moves down (against the map's y axis).
    #[test]
    fn points_fall_in_their_cell(info in info(), u in 0.001f64..0.999, v in 0.001f64..0.999) {
        let (s, c) = info.origin[2].sin_cos();
        let (lx, ly) = (u * f64::from(info.width) * info.resolution, v * f64::from(info.height) * info.resolution);
        let (x, y) = (info.origin[0] + c * lx - s * ly, info.origin[1] + s * lx + c * ly);
        let cell = info.world_to_cell(x, y).expect("a point inside the map");
        let (cx, cy) = info.cell_to_world(cell);
        prop_assert!(((cx - x).powi(2) + (cy - y).powi(2)).sqrt() <= info.resolution * 0.5f64.sqrt() * (1.0 + 1e-9));
        prop_assert_eq!(cell.y, info.height - 1 - (v * f64::from(info.height)).floor() as u32);
        // Outside the map (a cell beyond the right edge) there is no cell.
        let beyond = f64::from(info.width) * info.resolution + info.resolution;
        prop_assert_eq!(info.world_to_cell(info.origin[0] + c * beyond - s * ly, info.origin[1] + s * beyond + c * ly), None);
    }
}
