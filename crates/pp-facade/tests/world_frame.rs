//! Grid scenarios in metres (`frame = "world"`) on the map_server fixtures of
//! `fixtures/ros/` (a block-style YAML + PGM and a flow-style YAML + RGBA PNG of one 60 × 40
//! room), bare images, the unknown mask, the cost gradient, and the real ROS maps of
//! `../shared/ros-maps` when that folder is there.

use std::path::{Path, PathBuf};

use pp_facade::{FacadeError, GridScenario, MapSpec, QuerySpec, Report, RunOptions, Scenario, ScenarioFile, Space};
use pp_grid::Cell2;
use pp_grid::ros::RosMapInfo;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/ros")
}

fn parse(text: &str) -> Result<Scenario, FacadeError> {
    Scenario::parse(text, &fixtures().join("test.toml"))
}

fn grid(s: &Scenario) -> &GridScenario {
    let Space::Grid(g) = &s.space else { panic!("a grid scenario") };
    g
}

fn run(s: &Scenario, planner: &str) -> Report {
    pp_facade::run(s, 0, planner, &RunOptions::default()).unwrap()
}

fn cells(r: &Report) -> Vec<Cell2> {
    r.path.iter().map(|c| Cell2::new(c[0] as u32, c[1] as u32)).collect()
}

/// The room's start and goal cells: left of the first wall, right of the second.
const START: Cell2 = Cell2::new(5, 35);
const GOAL: Cell2 = Cell2::new(55, 20);

/// A point inside `cell` but not at its centre (a quarter cell off), in metres.
fn inside(info: &RosMapInfo, cell: Cell2) -> [f64; 2] {
    let (x, y) = info.point_to_world(f64::from(cell.x) + 0.25, f64::from(cell.y) + 0.7);
    [x, y]
}

/// Checks a grid report independently of the planner: every cell free in the scenario's
/// grid, consecutive cells one move apart (unless any-angle), `path_m` the cells' centres,
/// `length_m` the geometric length in metres.
fn check_report(g: &GridScenario, r: &Report, any_angle: bool) {
    let info = g.frame.expect("a world frame");
    assert!(r.solved, "{}", r.algorithm);
    let path = cells(r);
    assert!(path.iter().all(|&c| !g.grid.is_blocked(c)), "{}: a path cell is blocked", r.algorithm);
    if !any_angle {
        assert!(
            path.windows(2).all(|w| w[0].x.abs_diff(w[1].x) <= 1 && w[0].y.abs_diff(w[1].y) <= 1),
            "{}",
            r.algorithm
        );
    }
    let expected: Vec<[f64; 2]> = path
        .iter()
        .map(|&c| {
            let (x, y) = info.cell_to_world(c);
            [x, y]
        })
        .collect();
    let path_m = r.path_m.as_ref().expect("path_m on a map with a resolution");
    assert_eq!(path_m.len(), expected.len());
    for (a, b) in path_m.iter().zip(&expected) {
        assert!((a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9, "{}: {a:?} != {b:?}", r.algorithm);
    }
    let geometric: f64 = expected.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
    let length_m = r.length_m.expect("length_m when solved");
    assert!((length_m - geometric).abs() < 1e-9, "{}: {length_m} != {geometric}", r.algorithm);
}

#[test]
fn metres_plan_the_cells_the_cell_form_plans() {
    for (yaml, resolution) in [("block_pgm.yaml", 0.05), ("flow_png.yaml", 0.1)] {
        let cell_form = parse(&format!(
            "[map]\nros = \"{yaml}\"\n[robot]\nradius = 2.0\n[[query]]\nstart = [{}, {}]\ngoal = [{}, {}]\n",
            START.x, START.y, GOAL.x, GOAL.y
        ))
        .unwrap();
        let info = grid(&cell_form).frame.expect("ROS maps have a frame");
        assert_eq!(info.resolution, resolution);
        let (s, t) = (inside(&info, START), inside(&info, GOAL));
        let world = parse(&format!(
            "[map]\nros = \"{yaml}\"\nframe = \"world\"\n[robot]\nradius = {}\n[[query]]\nstart = [{}, {}]\ngoal = [{}, {}]\n",
            2.0 * resolution,
            s[0],
            s[1],
            t[0],
            t[1]
        ))
        .unwrap();
        let (gc, gw) = (grid(&cell_form), grid(&world));
        assert_eq!(gw.queries, vec![(START, GOAL)], "{yaml}");
        assert_eq!(gw.grid, gc.grid, "{yaml}: the radius in metres inflates as the radius in cells");
        for p in pp_facade::planners().iter().filter(|p| p.family == "graph-search" && p.applies(&world.space)) {
            let (rc, rw) = (run(&cell_form, p.name), run(&world, p.name));
            assert_eq!(rw.path, rc.path, "{yaml} {}", p.name);
            check_report(gw, &rw, p.name.contains("theta"));
            check_report(gc, &rc, p.name.contains("theta"));
            // Uniform costs: the length in metres is the cost in cells times the resolution.
            assert!((rw.length_m.unwrap() - rw.path_length * resolution).abs() < 1e-9, "{yaml} {}", p.name);
        }
        // A planner moving in the grid's plane (points, cell (x, y) covering [x, x+1] × [y, y+1])
        // reports metres too, starting at the start cell's centre.
        let r = run(&world, "rrt-connect");
        let (sx, sy) = info.cell_to_world(START);
        let first = r.path_m.as_ref().unwrap()[0];
        assert!(r.solved && (first[0] - sx).abs() < 1e-9 && (first[1] - sy).abs() < 1e-9, "{first:?}");
    }
}

#[test]
fn both_fixture_formats_and_a_bare_image_give_one_map() {
    let q = format!("[[query]]\nstart = [{}, {}]\ngoal = [{}, {}]\n", START.x, START.y, GOAL.x, GOAL.y);
    let block = parse(&format!("[map]\nros = \"block_pgm.yaml\"\n{q}")).unwrap();
    let flow = parse(&format!("[map]\nros = \"flow_png.yaml\"\n{q}")).unwrap();
    let bare = parse(&format!("[map]\nimage = \"flow_png.png\"\nresolution = 0.1\norigin = [2.0, -1.0]\n{q}")).unwrap();
    let pgm = parse(&format!("[map]\nimage = \"block_pgm.pgm\"\n{q}")).unwrap();
    for s in [&flow, &bare, &pgm] {
        assert_eq!(grid(s).grid, grid(&block).grid);
        assert_eq!(grid(s).unknown, grid(&block).unknown);
    }
    assert_eq!(grid(&bare).frame, grid(&flow).frame);
    assert_eq!(grid(&pgm).frame, None, "a bare image without `resolution` has no world frame");
    assert!(run(&pgm, "astar").path_m.is_none());
    let unknown = grid(&block).unknown.as_ref().unwrap();
    assert_eq!(unknown.iter().filter(|&&u| u).count(), 5 + 11 * 7, "the door and the patch");
    // MapSpec::from_map_file reads a bare image too.
    let spec = ScenarioFile {
        map: Some(MapSpec::from_map_file(&fixtures().join("flow_png.png"))),
        queries: vec![QuerySpec { start: vec![5.0, 35.0], goal: vec![55.0, 20.0], goal_tolerance: None }],
        ..ScenarioFile::default()
    };
    let s = Scenario::from_spec(spec, &fixtures().join("flow_png.png")).unwrap();
    assert_eq!(grid(&s).grid, grid(&block).grid);
}

#[test]
fn unknown_is_blocked_closes_the_unknown_door() {
    let q = format!("[[query]]\nstart = [{}, {}]\ngoal = [{}, {}]\n", START.x, START.y, GOAL.x, GOAL.y);
    let open = parse(&format!("[map]\nros = \"flow_png.yaml\"\n{q}")).unwrap();
    let closed = parse(&format!("[map]\nros = \"flow_png.yaml\"\nunknown_is_blocked = true\n{q}")).unwrap();
    let (ro, rc) = (run(&open, "astar"), run(&closed, "astar"));
    let door = |c: &Cell2| c.x == 40 && (20..=24).contains(&c.y);
    assert!(cells(&ro).iter().any(door), "unknown space is free by default: through the door");
    assert!(!cells(&rc).iter().any(door), "blocked unknown space: around the wall");
    let mask = grid(&closed).unknown.as_ref().unwrap();
    assert!(cells(&rc).iter().all(|c| !mask[(c.y * 60 + c.x) as usize]));
    assert!(ro.path_length < rc.path_length);
    check_report(grid(&closed), &rc, false);
    // A goal in unknown space is refused, saying why.
    let e = parse(
        "[map]\nros = \"flow_png.yaml\"\nunknown_is_blocked = true\n[[query]]\nstart = [5, 35]\ngoal = [40, 22]\n",
    )
    .unwrap_err();
    assert!(e.to_string().contains("an unknown cell, and unknown_is_blocked = true"), "{e}");
}

#[test]
fn world_frame_errors_name_file_line_and_value() {
    let file = fixtures().join("test.toml");
    let err = |text: &str| parse(text).unwrap_err().to_string();
    let f = file.display();
    // Off the map: block_pgm covers x in [-1.5, 1.5], y in [0.5, 2.5].
    assert_eq!(
        err("[map]\nros = \"block_pgm.yaml\"\nframe = \"world\"\n[[query]]\nstart = [-1.2, 0.8]\ngoal = [3.0, 1.0]\n"),
        format!("{f}:6: query 0: goal [3, 1] m is outside the map, which covers x in [-1.5, 1.5], y in [0.5, 2.5] m")
    );
    // In a wall (x = 20 is the dark wall: x = -1.5 + 20.5 · 0.05 = -0.475).
    let e = err(
        "[map]\nros = \"block_pgm.yaml\"\nframe = \"world\"\n[[query]]\nstart = [-0.475, 1.5]\ngoal = [1.0, 1.0]\n",
    );
    assert!(e.starts_with(&format!("{f}:5: query 0: start [-0.475, 1.5] m is in cell (20, ")), "{e}");
    assert!(e.contains("is blocked"), "{e}");
    assert_eq!(
        err("[map]\nascii_inline = \"...\"\nframe = \"world\"\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n"),
        format!(
            "{f}:3: frame = \"world\" needs a map with a resolution: a ROS map, or `resolution` (and `origin`) in [map]"
        )
    );
    assert_eq!(
        err("[map]\nascii_inline = \"...\"\norigin = [1, 2]\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n"),
        format!("{f}:3: `origin` needs `resolution` (metres per cell)")
    );
    assert_eq!(
        err("[map]\nascii_inline = \"...\"\nresolution = 0.0\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n"),
        format!("{f}:3: resolution 0.0 must be metres per cell in [1e-6, 1e6]")
    );
    assert_eq!(
        err(
            "[map]\nascii_inline = \"...\"\nresolution = 1.0\norigin = [1]\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n"
        ),
        format!("{f}:4: origin [1.0] must be [x, y] or [x, y, yaw] (metres, radians)")
    );
    assert_eq!(
        err("[map]\nros = \"block_pgm.yaml\"\nresolution = 1.0\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n"),
        format!("{f}:3: `resolution`: a ROS map takes its resolution and origin from its YAML file")
    );
    assert_eq!(
        err("[map]\nascii_inline = \"...\"\nunknown_is_blocked = true\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n"),
        format!("{f}:3: `unknown_is_blocked`: only ROS maps and images have unknown cells")
    );
    assert_eq!(
        err("[map]\nascii_inline = \"...\"\ncost_scaling_factor = 2.0\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n"),
        format!("{f}:3: `cost_scaling_factor` needs `inflation_radius`")
    );
    assert_eq!(
        err("[map]\nascii_inline = \"...\"\ninflation_radius = -1\n[[query]]\nstart = [0, 0]\ngoal = [1, 0]\n"),
        format!("{f}:3: inflation_radius -1 must be finite and >= 0 (cells)")
    );
    assert_eq!(
        err("[map]\nros = \"block_pgm.yaml\"\nframe = \"world\"\n[[query]]\nstart = [0.1]\ngoal = [1, 0]\n"),
        format!("{f}:5: query 0: start [0.1] must be two numbers [x, y] (metres)")
    );
}

/// The example scenario in metres: the cells of the metres, a cost gradient, path_m from
/// the start's centre.
#[test]
fn example_scenario_in_metres() {
    let s = Scenario::load(&fixtures().join("room_world.toml")).unwrap();
    let g = grid(&s);
    assert_eq!(g.queries, vec![(START, GOAL)]);
    assert!(g.grid.has_costs() && g.raw_grid.n_blocked() < g.grid.n_blocked());
    let r = run(&s, "astar");
    check_report(g, &r, false);
    assert_eq!(r.path_m.as_ref().unwrap()[0], [-1.225, 0.725]);
    // The door (rows 20..=24, one row wide after inflation) costs more than the wide gap
    // at the top of the wall (rows 1..=9) under the gradient; without it the door wins.
    assert!(cells(&r).iter().any(|c| c.x == 40 && (1..=9).contains(&c.y)), "{:?}", r.path);
    let text = std::fs::read_to_string(fixtures().join("room_world.toml")).unwrap();
    // docs/scenarios.md: the same scenario in cells plans the same cells.
    let in_cells = text
        .replace("frame = \"world\"", "frame = \"cells\"")
        .replace("radius = 0.1 ", "radius = 2.0 ")
        .replace("inflation_radius = 0.2", "inflation_radius = 4.0")
        .replace("cost_scaling_factor = 10.0", "cost_scaling_factor = 0.5")
        .replace("[-1.225, 0.725]", "[5, 35]")
        .replace("[1.275, 1.475]", "[55, 20]");
    let cell_scenario = Scenario::parse(&in_cells, &fixtures().join("room_world.toml")).unwrap();
    assert_eq!(grid(&cell_scenario).grid, g.grid);
    assert_eq!(run(&cell_scenario, "astar").path, r.path);
    let plain = text.replace("inflation_radius = 0.2", "").replace("cost_scaling_factor = 10.0", "");
    let r = run(&Scenario::parse(&plain, &fixtures().join("room_world.toml")).unwrap(), "astar");
    assert!(cells(&r).iter().any(|c| c.x == 40 && (20..=24).contains(&c.y)), "{:?}", r.path);
}

/// A Moving AI or ASCII map given a resolution plans in metres too, and the cost gradient's
/// distances follow the frame.
#[test]
fn any_map_with_a_resolution_and_the_cost_gradient() {
    let map = "##########\\n#........#\\n#........#\\n#........#\\n##########\\n";
    let cells = parse(&format!(
        "[map]\nascii_inline = \"{map}\"\ninflation_radius = 2.0\ncost_scaling_factor = 0.5\n\
         [[query]]\nstart = [1, 2]\ngoal = [8, 2]\n"
    ))
    .unwrap();
    let world = parse(&format!(
        "[map]\nascii_inline = \"{map}\"\nresolution = 0.5\norigin = [10.0, 20.0, 0.0]\nframe = \"world\"\n\
         inflation_radius = 1.0\ncost_scaling_factor = 1.0\n[[query]]\nstart = [10.75, 21.25]\ngoal = [14.25, 21.25]\n"
    ))
    .unwrap();
    assert_eq!(grid(&world).grid, grid(&cells).grid, "1 m at 0.5 m per cell is 2 cells; 1 per m is 0.5 per cell");
    assert!(grid(&world).grid.has_costs());
    assert_eq!(grid(&world).queries, grid(&cells).queries);
    let r = run(&world, "astar");
    assert!(r.solved);
    // Along the middle row, 7 moves of 0.5 m: the distance, while path_length is the cost.
    assert_eq!(r.path.iter().map(|c| c[1]).collect::<Vec<_>>(), vec![2.0; 8]);
    assert!((r.length_m.unwrap() - 3.5).abs() < 1e-12);
    assert!(3.5 / 0.5 < r.path_length);
    assert_eq!(r.path_m.as_ref().unwrap()[0], [10.75, 21.25]);
    assert_eq!(run(&cells, "astar").path_m, None, "no resolution: no metres");
}

/// The real map_server maps of `../shared/ros-maps` (a TurtleBot3 map and three Nav2 maps):
/// each YAML loads, a query in metres between two far-apart free cells plans (unknown space
/// blocked, as the check reads the map), and every
/// path cell keeps the robot's radius from every blocked cell of the map as read (checked
/// cell by cell, not through the distance transform).
#[test]
fn real_ros_maps_plan_in_metres() {
    let dir = std::env::var_os("PP_SHARED_DIR")
        .map_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared"), PathBuf::from)
        .join("ros-maps");
    if !dir.is_dir() {
        eprintln!("skipped: {} is absent (set PP_SHARED_DIR to the shared data folder)", dir.display());
        return;
    }
    let maps = pp_grid::find_files(&dir, |p| p.extension().is_some_and(|e| e == "yaml")).unwrap();
    assert!(4 <= maps.len(), "{maps:?}");
    let radius_m = 0.15;
    for yaml in maps {
        // Where to plan: two free cells far apart in one region, found on the map as read.
        let m = pp_grid::ros::read_ros_map_full(&yaml, &pp_grid::ros::RosReadOptions::default()).unwrap();
        let inflated = pp_grid::inflate::inflate(&m.grid, radius_m / m.info.resolution).unwrap();
        let (s, t) = far_apart_in_one_region(&inflated);
        let (sx, sy) = m.info.cell_to_world(s);
        let (tx, ty) = m.info.cell_to_world(t);
        let spec = ScenarioFile {
            map: Some(MapSpec {
                frame: Some(pp_facade::Frame::World),
                unknown_is_blocked: Some(true),
                ..MapSpec::from_map_file(&yaml)
            }),
            robot: pp_facade::RobotSpec { radius: radius_m, ..Default::default() },
            queries: vec![QuerySpec { start: vec![sx, sy], goal: vec![tx, ty], goal_tolerance: None }],
            ..ScenarioFile::default()
        };
        let scenario = Scenario::from_spec(spec, &yaml).unwrap();
        let g = grid(&scenario);
        assert_eq!(g.queries, vec![(s, t)], "{}", yaml.display());
        let r = run(&scenario, "astar");
        check_report(g, &r, false);
        let reach = (radius_m / m.info.resolution).floor() as i64;
        for c in cells(&r) {
            for dy in -reach..=reach {
                for dx in -reach..=reach {
                    let (x, y) = (i64::from(c.x) + dx, i64::from(c.y) + dy);
                    let inside =
                        (0..i64::from(m.info.width)).contains(&x) && (0..i64::from(m.info.height)).contains(&y);
                    let near = ((dx * dx + dy * dy) as f64).sqrt() * m.info.resolution <= radius_m;
                    if inside && near {
                        assert!(
                            !m.grid.is_blocked(Cell2::new(x as u32, y as u32)),
                            "{}: {c} is within {radius_m} m of ({x}, {y})",
                            yaml.display()
                        );
                    }
                }
            }
        }
        let [x0, y0] = r.path_m.as_ref().unwrap()[0];
        assert!((x0 - sx).abs() < 1e-9 && (y0 - sy).abs() < 1e-9);
        eprintln!("{}: {} cells, {:.2} m", yaml.display(), r.path.len(), r.length_m.unwrap());
    }
}

/// A long query on any map: the first cell of the largest 8-connected free region, and the
/// cell of that region a breadth-first flood from it reaches last.
fn far_apart_in_one_region(g: &pp_grid::Grid2) -> (Cell2, Cell2) {
    let n = g.n_cells();
    let mut region = vec![u32::MAX; n];
    let (mut best, mut best_size, mut next) = (0usize, 0usize, 0u32);
    for i in 0..n {
        if g.is_blocked_index(i) || region[i] != u32::MAX {
            continue;
        }
        let (size, _) = flood(g, i, &mut region, next);
        if best_size < size {
            (best, best_size) = (i, size);
        }
        next += 1;
    }
    let mut scratch = vec![u32::MAX; n];
    let (_, far) = flood(g, best, &mut scratch, 0);
    (g.cell(best), g.cell(far))
}

/// Labels the 8-connected free region of `from`; returns its size and its last cell reached.
fn flood(g: &pp_grid::Grid2, from: usize, label: &mut [u32], id: u32) -> (usize, usize) {
    let mut queue = std::collections::VecDeque::from([from]);
    label[from] = id;
    let (mut size, mut last) = (0, from);
    while let Some(i) = queue.pop_front() {
        size += 1;
        last = i;
        g.for_each_neighbor(i, pp_grid::Movement2::EIGHT, |j, _| {
            if label[j] == u32::MAX {
                label[j] = id;
                queue.push_back(j);
            }
        });
    }
    (size, last)
}
