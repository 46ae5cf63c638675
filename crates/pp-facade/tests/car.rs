//! Car scenarios end to end through `pp_facade::run`: Hybrid A* and the car sampling planners
//! on the yard fixture, every returned pose checked by an independent rectangle-cell test.

use std::path::{Path, PathBuf};

use pp_facade::{CarWorld, RunOptions, Scenario, Space};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name)
}

fn wrap(a: f64) -> f64 {
    let v = a.rem_euclid(std::f64::consts::TAU);
    if v > std::f64::consts::PI { v - std::f64::consts::TAU } else { v }
}

/// Oracle: the rectangle (length, width, rear offset) at `p` overlaps no blocked cell and stays
/// inside the map (separating axes against each closed cell square, own math).
fn free_on_grid(grid: &pp_facade::grid::Grid2, fp: [f64; 3], p: &[f64]) -> bool {
    let (s, c) = p[2].sin_cos();
    let pts: Vec<[f64; 2]> =
        [(-fp[2], -fp[1] / 2.0), (fp[0] - fp[2], -fp[1] / 2.0), (fp[0] - fp[2], fp[1] / 2.0), (-fp[2], fp[1] / 2.0)]
            .iter()
            .map(|&(u, v)| [p[0] + c * u - s * v, p[1] + s * u + c * v])
            .collect();
    let (w, h) = (f64::from(grid.width()), f64::from(grid.height()));
    if pts.iter().any(|q| q[0] <= 0.0 || q[1] <= 0.0 || q[0] >= w || q[1] >= h) {
        return false;
    }
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            if grid.is_free_at(i64::from(x), i64::from(y)) {
                continue;
            }
            let cell = [
                [x as f64, y as f64],
                [x as f64 + 1.0, y as f64],
                [x as f64 + 1.0, y as f64 + 1.0],
                [x as f64, y as f64 + 1.0],
            ];
            let separated = [[1.0, 0.0], [0.0, 1.0], [c, s], [-s, c]].iter().any(|ax: &[f64; 2]| {
                let pr = |q: &[f64; 2]| q[0] * ax[0] + q[1] * ax[1];
                let (a0, a1) =
                    pts.iter().map(pr).fold((f64::INFINITY, f64::NEG_INFINITY), |m, v| (m.0.min(v), m.1.max(v)));
                let (b0, b1) =
                    cell.iter().map(pr).fold((f64::INFINITY, f64::NEG_INFINITY), |m, v| (m.0.min(v), m.1.max(v)));
                a1 < b0 || b1 < a0
            });
            if !separated {
                return false;
            }
        }
    }
    true
}

#[test]
fn hybrid_astar_and_car_sampling_planners_run_on_the_yard() {
    let s = Scenario::load(&fixture("scenarios/car.toml")).unwrap();
    let Space::Car(car) = &s.space else { panic!("a car scenario") };
    let CarWorld::Grid(grid) = &car.world else { panic!("on a grid") };
    let fp = [car.footprint.length(), car.footprint.width(), car.footprint.rear_offset()];
    for name in ["hybrid-astar", "rrt-star", "rrt-connect", "rrt"] {
        assert!(pp_facade::planner(name).unwrap().applies(&s.space), "{name}");
        for (qi, q) in car.queries.iter().enumerate() {
            let r = pp_facade::run(&s, qi, name, &RunOptions { seed: 3, ..RunOptions::default() }).unwrap();
            assert!(r.solved, "{name} query {qi}");
            assert_eq!(r.path[0], q.start.to_vec(), "{name} query {qi}");
            let end = r.path.last().unwrap();
            assert!((end[0] - q.goal[0]).abs() < 1e-9 && (end[1] - q.goal[1]).abs() < 1e-9, "{name} {qi}: {end:?}");
            assert!(wrap(end[2] - q.goal[2]).abs() < 1e-9, "{name} {qi}: heading {end:?}");
            // Consecutive poses are at most 0.25 apart in arc length, so a chord is no longer.
            for w in r.path.windows(2) {
                assert!((w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) <= 0.25 + 1e-9, "{name} {qi}");
            }
            assert!(r.path.iter().all(|p| free_on_grid(grid, fp, p)), "{name} query {qi}: a pose collides");
            let shortest = pp_facade::geometry::reeds_shepp_length(
                pp_facade::geometry::Pose2::new(q.start[0], q.start[1], q.start[2]),
                pp_facade::geometry::Pose2::new(q.goal[0], q.goal[1], q.goal[2]),
                car.min_turning_radius,
            );
            assert!(r.path_length >= shortest - 1e-9, "{name} {qi}: shorter than Reeds–Shepp without obstacles");
            assert!(r.stats.contains_key("cusps"), "{name}");
        }
    }
    // The city delivery round loads (its runs are the `compare --scenario` table).
    let city = Scenario::load(&fixture("scenarios/car_city.toml")).unwrap();
    assert_eq!((city.space.kind(), city.space.n_queries()), ("car", 3));
    // A planner of another space does not apply.
    assert!(pp_facade::run(&s, 0, "astar", &RunOptions::default()).is_err());
    assert!(pp_facade::run(&s, 0, "abit-star", &RunOptions::default()).is_err()); // bit-star has a car form
}

#[test]
fn a_dubins_car_in_a_world_never_reverses() {
    let text = "[world]\nbounds = [0, 0, 30, 20]\nrects = [[12, 0, 14, 12]]\n[robot]\nfootprint = [2.0, 1.0]\nmin_turning_radius = 2.0\n[[query]]\nstart = [4, 4, 0]\ngoal = [24, 4, -1.57]\n";
    let s = Scenario::parse(text, Path::new("world_car.toml")).unwrap();
    let Space::Car(car) = &s.space else { panic!("a car scenario") };
    assert!(!car.reverse);
    let r = pp_facade::run(&s, 0, "rrt-connect", &RunOptions::default()).unwrap();
    assert!(r.solved);
    assert_eq!(r.stats["cusps"], 0.0);
    // Forward only: every step moves along the heading.
    for w in r.path.windows(2) {
        let along = (w[1][0] - w[0][0]) * w[0][2].cos() + (w[1][1] - w[0][1]) * w[0][2].sin();
        assert!(along >= -1e-9);
    }
    let e = pp_facade::run(&s, 0, "hybrid-astar", &RunOptions::default()).unwrap_err();
    assert!(e.to_string().contains("grid map"), "{e}");
}

#[test]
fn bad_car_scenarios_are_errors_naming_the_line() {
    let base = "[map]\nascii_inline = \"....................\\n....................\\n....................\\n....................\\n....................\\n\"\n[robot]\n";
    let cases = [
        ("footprint = [2.0]\nmin_turning_radius = 1.0\n", "footprint", 4),
        ("footprint = [2.0, 1.0]\n", "min_turning_radius", 4),
        ("min_turning_radius = 1.0\n", "footprint", 3),
        ("footprint = [2.0, 1.0]\nmin_turning_radius = -1.0\n", "min_turning_radius", 5),
        ("footprint = [2.0, 1.0]\nmin_turning_radius = 1.0\nradius = 1.0\n", "radius", 6),
    ];
    let query = "[[query]]\nstart = [3.0, 2.5, 0.0]\ngoal = [15.0, 2.5, 0.0]\n";
    for (robot, word, line) in cases {
        let text = format!("{base}{robot}{query}");
        let e = Scenario::parse(&text, Path::new("bad.toml")).unwrap_err().to_string();
        assert!(e.contains(word) && e.starts_with(&format!("bad.toml:{line}:")), "{robot}: {e}");
    }
    // A pose whose footprint leaves the map.
    let text = format!(
        "{base}footprint = [2.0, 1.0]\nmin_turning_radius = 1.0\n[[query]]\nstart = [0.5, 2.5, 0.0]\ngoal = [15.0, 2.5, 0.0]\n"
    );
    let e = Scenario::parse(&text, Path::new("bad.toml")).unwrap_err().to_string();
    assert!(e.starts_with("bad.toml:7:") && e.contains("leaves the map"), "{e}");
    // A parameter of the straight-line spaces.
    let text =
        format!("{base}footprint = [2.0, 1.0]\nmin_turning_radius = 1.0\n{query}[params.rrt-star]\nshortcut = true\n");
    let s = Scenario::parse(&text, Path::new("p.toml")).unwrap();
    let e = pp_facade::run(&s, 0, "rrt-star", &RunOptions::default()).unwrap_err().to_string();
    assert!(e.contains("shortcut"), "{e}");
}

/// A car scenario in metres (`frame = "world"` on a ROS map): poses, footprint, radius and
/// margin converted to cells by the map's frame, and the reports in metres beside cells.
#[test]
fn a_car_scenario_in_metres_on_a_ros_map() {
    let s = Scenario::load(&fixture("scenarios/car_room_world.toml")).unwrap();
    let Space::Car(car) = &s.space else { panic!("a car scenario") };
    let CarWorld::Grid(grid) = &car.world else { panic!("on a grid") };
    let frame = car.frame.as_ref().expect("the ROS map's frame");
    assert_eq!((frame.resolution, frame.origin), (0.05, [-1.5, 0.5, 0.0]));
    // Metres to cells: 0.2 × 0.12 m with the axle 0.05 m from the rear, radius 0.25 m.
    let cells = |v: f64, want: f64| assert!((v - want).abs() < 1e-9, "{v} != {want}");
    cells(car.footprint.length(), 4.0);
    cells(car.footprint.width(), 2.4);
    cells(car.footprint.rear_offset(), 1.0);
    cells(car.min_turning_radius, 5.0);
    cells(car.sweep_margin, 0.1);
    // The start is the centre of cell (10, 10) heading down the rows (world −π/2 with y up
    // is +π/2 with y down); the goal is cell (30, 15) heading up the rows.
    let q = car.queries[0];
    for (got, want) in
        [(q.start, [10.5, 10.5, std::f64::consts::FRAC_PI_2]), (q.goal, [30.5, 15.5, -std::f64::consts::FRAC_PI_2])]
    {
        assert!(got.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-6), "{got:?} != {want:?}");
    }
    let start_m = car.pose_to_world(q.start).unwrap();
    assert!(
        (start_m[0] + 0.975).abs() < 1e-9
            && (start_m[1] - 1.975).abs() < 1e-9
            && (start_m[2] + std::f64::consts::FRAC_PI_2).abs() < 1e-6
    );
    let fp = [car.footprint.length(), car.footprint.width(), car.footprint.rear_offset()];
    for name in ["hybrid-astar", "rrt-connect"] {
        let r = pp_facade::run(&s, 0, name, &RunOptions::default()).unwrap();
        assert!(r.solved, "{name}");
        assert!(r.path.iter().all(|p| free_on_grid(grid, fp, p)), "{name}: a pose collides");
        // Through the gap at the bottom of the wall: below row 31 at some pose.
        assert!(r.path.iter().any(|p| 31.0 < p[1]), "{name}: not through the gap");
        let length_m = r.length_m.expect("metres on a map with a frame");
        assert!((length_m - 0.05 * r.path_length).abs() < 1e-9, "{name}");
        let path_m = r.path_m.as_ref().expect("the path in metres");
        assert_eq!(path_m.len(), r.path.len());
        let (first, last) = (path_m[0], path_m[path_m.len() - 1]);
        assert!((first[0] + 0.975).abs() < 1e-9 && (first[1] - 1.975).abs() < 1e-9, "{name}: {first:?}");
        assert!((last[0] - 0.025).abs() < 1e-9 && (last[1] - 1.725).abs() < 1e-9, "{name}: {last:?}");
    }
    // frame = "world" on a map without a resolution is an error naming the key.
    let text = "[map]\nascii_inline = \"..........\\n..........\\n\"\nframe = \"world\"\n[robot]\nfootprint = [1.0, 0.5]\nmin_turning_radius = 1.0\n[[query]]\nstart = [2, 1, 0]\ngoal = [8, 1, 0]\n";
    let e = Scenario::parse(text, Path::new("nores.toml")).unwrap_err().to_string();
    assert!(e.starts_with("nores.toml:3:") && e.contains("resolution"), "{e}");
}
