//! The bodies of the fuzz targets, one function per target, shared by the cargo-fuzz
//! binaries (`fuzz/fuzz_targets/*.rs`, through the `pp-fuzz` library) and by the corpus
//! replay test of `cargo test -p xtask` (which includes this file with `#[path]`), so CI
//! replays the corpora through exactly the code the fuzzer ran, on the stable toolchain
//! and without cargo-fuzz.
//!
//! Each body must not panic on any input; where a parser accepts the input, the body also
//! checks a property (write → read gives the same value; a planner's path is valid by an
//! independent check and optimal planners agree with a plain Dijkstra).

use std::collections::BinaryHeap;
use std::path::Path;

use pp_facade::grid::movingai::{parse_map, parse_map_terrain, parse_scen, write_map, write_scen};
use pp_facade::grid::ros::{RosReadOptions, format_ros_yaml, occupancy_from_pgm, parse_pgm, parse_ros_yaml, write_pgm};
use pp_facade::grid::voxel::{parse_3dmap, parse_3dscen, write_3dmap, write_3dscen};
use pp_facade::grid::{Cell2, Grid2, GridLimits, Movement2};
use pp_facade::search::{Algorithm, GridSearchParams, NoTrace, SearchState, search_grid2};

/// Small limits so a fuzzed header cannot make an execution slow.
pub const LIMITS: GridLimits = GridLimits { max_cells: 1 << 16, max_file_bytes: 1 << 20, max_rows: 1 << 12 };

/// A fuzz target's body.
pub type Body = fn(&[u8]);

/// The fuzz targets: name and body. `cargo xtask fuzz` and the replay test use this list.
pub const TARGETS: &[(&str, Body)] = &[
    ("movingai_map", movingai_map),
    ("movingai_scen", movingai_scen),
    ("voxel_map", voxel_map),
    ("voxel_scen", voxel_scen),
    ("ascii", ascii),
    ("ros_yaml", ros_yaml),
    ("pgm", pgm),
    ("scenario_toml", scenario_toml),
    ("grid_planning", grid_planning),
];

fn text(data: &[u8]) -> std::borrow::Cow<'_, str> {
    String::from_utf8_lossy(data)
}

/// Moving AI `.map`: parse; an accepted map writes and reads back to the same grid, and its
/// terrain form blocks the same cells.
pub fn movingai_map(data: &[u8]) {
    let t = text(data);
    let grid = parse_map(&t, "fuzz.map", LIMITS);
    let terrain = parse_map_terrain(&t, "fuzz.map", LIMITS);
    assert_eq!(grid.is_ok(), terrain.is_ok(), "parse_map and parse_map_terrain disagree");
    if let (Ok(g), Ok(m)) = (grid, terrain) {
        assert_eq!(m.to_grid(), g);
        assert_eq!(parse_map(&write_map(&g), "round.map", LIMITS).expect("written map reads back"), g);
    }
}

/// Moving AI `.map.scen`: an accepted file writes and reads back to the same problems.
pub fn movingai_scen(data: &[u8]) {
    if let Ok(rows) = parse_scen(&text(data), "fuzz.map.scen") {
        let back = parse_scen(&write_scen(&rows), "round.map.scen").expect("written scenario reads back");
        assert_eq!(back.len(), rows.len());
        for (a, b) in rows.iter().zip(&back) {
            assert_eq!(
                (a.bucket, &a.map, a.width, a.height, a.start, a.goal),
                (b.bucket, &b.map, b.width, b.height, b.start, b.goal)
            );
            assert!((a.optimal - b.optimal).abs() <= 5e-9 * (1.0 + a.optimal), "{} vs {}", a.optimal, b.optimal);
        }
    }
}

/// Voxel `.3dmap`: an accepted map writes and reads back to the same grid.
pub fn voxel_map(data: &[u8]) {
    if let Ok(g) = parse_3dmap(&text(data), "fuzz.3dmap", LIMITS) {
        assert_eq!(parse_3dmap(&write_3dmap(&g), "round.3dmap", LIMITS).expect("written map reads back"), g);
    }
}

/// Voxel `.3dscen`: an accepted file writes and reads back to the same problems.
pub fn voxel_scen(data: &[u8]) {
    if let Ok(s) = parse_3dscen(&text(data), "fuzz.3dscen") {
        let back = parse_3dscen(&write_3dscen(&s), "round.3dscen").expect("written scenario reads back");
        assert_eq!(back.map, s.map);
        assert_eq!(back.rows.len(), s.rows.len());
        for (a, b) in s.rows.iter().zip(&back.rows) {
            assert_eq!((a.start, a.goal), (b.start, b.goal));
        }
    }
}

/// The ASCII format: an accepted map writes and reads back to the same grid.
pub fn ascii(data: &[u8]) {
    if let Ok(g) = Grid2::from_ascii_named(&text(data), "fuzz.txt", LIMITS) {
        assert_eq!(Grid2::from_ascii_named(&g.to_ascii(), "round.txt", LIMITS).expect("written map reads back"), g);
    }
}

/// ROS `map_server` YAML: an accepted file formats and parses back to the same value.
pub fn ros_yaml(data: &[u8]) {
    if let Ok(y) = parse_ros_yaml(&text(data), "fuzz.yaml") {
        let back = parse_ros_yaml(&format_ros_yaml(&y), "round.yaml");
        // An image name with a newline or quote cannot round-trip through the flat subset.
        if !y.image.contains(['\n', '\r', '#', '\'', '"', ':']) && y.image.trim() == y.image {
            assert_eq!(back.expect("formatted YAML parses back"), y);
        }
    }
}

/// PGM: an accepted image writes and reads back, and converts to a grid of its size.
pub fn pgm(data: &[u8]) {
    if let Ok(p) = parse_pgm(data, "fuzz.pgm", LIMITS) {
        assert_eq!(parse_pgm(&write_pgm(&p), "round.pgm", LIMITS).expect("written image reads back"), p);
        let yaml = parse_ros_yaml(
            "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n",
            "m.yaml",
        )
        .expect("fixed YAML");
        let options = RosReadOptions { limits: LIMITS, ..RosReadOptions::default() };
        let (g, info) = occupancy_from_pgm(&p, &yaml, &options).expect("an accepted image converts");
        assert_eq!((g.width(), g.height(), info.width, info.height), (p.width, p.height, p.width, p.height));
    }
}

/// Scenario TOML (`pp_facade::Scenario`): parse only (no planning), from a file name in a
/// folder that holds no maps.
pub fn scenario_toml(data: &[u8]) {
    let dir = std::env::temp_dir().join("pp-fuzz-scenario-empty");
    let _ = std::fs::create_dir_all(&dir);
    let _ = pp_facade::Scenario::parse(&text(data), &dir.join("fuzz.toml"));
}

/// A small grid and a query decoded from the bytes: `[w, h, flags, sx, sy, gx, gy, bits...]`
/// (sides 1..=16; flags bit 0-1 movement, bit 2 costs from the following bytes).
pub struct Problem {
    /// The grid.
    pub grid: Grid2,
    /// Movement model.
    pub movement: Movement2,
    /// Start cell (inside, maybe blocked).
    pub start: Cell2,
    /// Goal cell (inside, maybe blocked).
    pub goal: Cell2,
}

/// Decodes a [`Problem`]; `None` for fewer than 7 bytes.
pub fn decode_problem(data: &[u8]) -> Option<Problem> {
    let [w, h, flags, sx, sy, gx, gy, rest @ ..] = data else { return None };
    let (w, h) = (u32::from(w % 16) + 1, u32::from(h % 16) + 1);
    let mut grid = Grid2::new(w, h).ok()?;
    let n = grid.n_cells();
    for i in 0..n {
        let byte = rest.get(i / 8).copied().unwrap_or(0);
        // Roughly one cell in four blocked when the bytes are random.
        if byte >> (i % 8) & 1 == 1 && rest.get(n / 8 + 1 + i / 8).is_some_and(|b| b >> (i % 8) & 1 == 1) {
            grid.set_blocked_index(i, true);
        }
    }
    if flags & 4 != 0 {
        for i in 0..n {
            let c = rest.get(2 * (n / 8 + 1) + i).copied().unwrap_or(1) % 9 + 1;
            let cell = grid.cell(i);
            grid.set_cost(cell, c).ok()?;
        }
    }
    let movement = match flags & 3 {
        0 => Movement2::FOUR,
        1 => Movement2::EIGHT_CUTTING,
        _ => Movement2::EIGHT,
    };
    let start = Cell2::new(u32::from(*sx) % w, u32::from(*sy) % h);
    let goal = Cell2::new(u32::from(*gx) % w, u32::from(*gy) % h);
    Some(Problem { grid, movement, start, goal })
}

/// Cheapest cost from `start` to `goal` by a plain Dijkstra over `Grid2::for_each_neighbor`
/// (the definition of a legal step): the oracle.
pub fn oracle(p: &Problem) -> Option<f64> {
    #[derive(PartialEq)]
    struct Entry(f64, usize);
    impl Eq for Entry {}
    impl PartialOrd for Entry {
        fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Entry {
        fn cmp(&self, o: &Self) -> std::cmp::Ordering {
            o.0.total_cmp(&self.0)
        }
    }
    let g = &p.grid;
    if g.is_blocked(p.start) || g.is_blocked(p.goal) {
        return None;
    }
    let mut dist = vec![f64::INFINITY; g.n_cells()];
    let (s, t) = (g.index(p.start), g.index(p.goal));
    dist[s] = 0.0;
    let mut heap = BinaryHeap::from([Entry(0.0, s)]);
    while let Some(Entry(d, u)) = heap.pop() {
        if u == t {
            return Some(d);
        }
        if dist[u] < d {
            continue;
        }
        g.for_each_neighbor(u, p.movement, |v, c| {
            if d + c < dist[v] {
                dist[v] = d + c;
                heap.push(Entry(d + c, v));
            }
        });
    }
    None
}

/// The cost of a path of grid nodes whose consecutive nodes lie on one straight or diagonal
/// line, walked step by step with `Grid2::can_step`; `None` when a step is illegal.
fn walked_cost(p: &Problem, nodes: &[usize]) -> Option<f64> {
    let g = &p.grid;
    let mut cost = 0.0;
    for w in nodes.windows(2) {
        let (a, b) = (g.cell(w[0]), g.cell(w[1]));
        let (dx, dy) = (i64::from(b.x) - i64::from(a.x), i64::from(b.y) - i64::from(a.y));
        if dx == 0 && dy == 0 || (dx != 0 && dy != 0 && dx.abs() != dy.abs()) {
            return None;
        }
        let (sx, sy) = (dx.signum() as i32, dy.signum() as i32);
        let mut c = a;
        for _ in 0..dx.abs().max(dy.abs()) {
            if !g.can_step(c, sx, sy, p.movement) {
                return None;
            }
            c = Cell2::new((i64::from(c.x) + i64::from(sx)) as u32, (i64::from(c.y) + i64::from(sy)) as u32);
            let len = if sx != 0 && sy != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
            cost += len * f64::from(g.cost(c));
        }
    }
    Some(cost)
}

/// Every planner on a small fuzzed grid: no panic; a typed error only where documented
/// (blocked start or goal, a unit-grid planner on another grid); every path starts and ends
/// right, is legal by an independent walk (or line of sight, any-angle planners) with the
/// reported cost; optimal planners match the oracle, the others are bounded by it.
pub fn grid_planning(data: &[u8]) {
    let Some(p) = decode_problem(data) else { return };
    let best = oracle(&p);
    let blocked_end = p.grid.is_blocked(p.start) || p.grid.is_blocked(p.goal);
    let unit = p.movement == Movement2::EIGHT && !p.grid.has_costs();
    let params = GridSearchParams::default();
    let mut state = SearchState::new();
    for algorithm in Algorithm::ALL.iter().chain(&Algorithm::UNIT_GRID2) {
        let r = search_grid2(&p.grid, p.movement, p.start, &[p.goal], *algorithm, &params, &mut state, &mut NoTrace);
        let name = algorithm.name();
        let (path, _) = match r {
            Ok(r) => r,
            Err(e) => {
                assert!(blocked_end || (algorithm.needs_unit_grid2() && !unit), "{name}: unexpected error {e}");
                continue;
            }
        };
        assert!(!blocked_end, "{name}: answered for a blocked start or goal");
        let Some(path) = path else {
            assert_eq!(best, None, "{name}: no path, the oracle found one");
            continue;
        };
        let opt = best.unwrap_or_else(|| panic!("{name}: a path where the oracle found none"));
        assert_eq!(path.nodes.first(), Some(&p.grid.index(p.start)), "{name}: wrong start");
        assert_eq!(path.nodes.last(), Some(&p.grid.index(p.goal)), "{name}: wrong goal");
        let tol = 1e-9 * (1.0 + opt);
        let any_angle = matches!(algorithm, Algorithm::ThetaStar | Algorithm::LazyThetaStar);
        let cost = if any_angle {
            let cells: Vec<Cell2> = path.nodes.iter().map(|&i| p.grid.cell(i)).collect();
            for w in cells.windows(2) {
                assert!(
                    pp_facade::grid::line_of_sight(&p.grid, w[0], w[1]),
                    "{name}: no line of sight {} {}",
                    w[0],
                    w[1]
                );
            }
            cells
                .windows(2)
                .map(|w| (f64::from(w[0].x) - f64::from(w[1].x)).hypot(f64::from(w[0].y) - f64::from(w[1].y)))
                .sum()
        } else {
            walked_cost(&p, &path.nodes).unwrap_or_else(|| panic!("{name}: illegal step in {:?}", path.nodes))
        };
        assert!((cost - path.cost).abs() <= tol, "{name}: reported cost {} but the path costs {cost}", path.cost);
        match algorithm {
            Algorithm::Dijkstra
            | Algorithm::Astar
            | Algorithm::BidirectionalAstar
            | Algorithm::Jps
            | Algorithm::JpsBlock
            | Algorithm::JpsPlus
            | Algorithm::Jps2
            | Algorithm::Jps2Plus
            | Algorithm::Nbs => {
                assert!((cost - opt).abs() <= tol, "{name}: cost {cost}, optimum {opt}");
            }
            Algorithm::WeightedAstar => assert!(cost <= params.weight * opt + tol, "{name}: {cost} > w · {opt}"),
            // Theta* is bounded by the grid optimum (its module docs prove it).
            Algorithm::ThetaStar => assert!(cost <= opt + tol, "{name}: {cost} > grid optimum {opt}"),
            // Lazy Theta* is not (its keys may be optimistic when popped; its docs say so, and
            // fuzz/corpus/grid_planning/lazy_theta_star_above_grid_optimum.bin is such a case):
            // it is bounded below by the straight line only.
            Algorithm::LazyThetaStar => {
                let line =
                    (f64::from(p.start.x) - f64::from(p.goal.x)).hypot(f64::from(p.start.y) - f64::from(p.goal.y));
                assert!(line - tol <= cost, "{name}: {cost} below the straight line {line}");
            }
            _ => assert!(opt - tol <= cost, "{name}: {cost} below the optimum {opt}"),
        }
    }
}

/// Replays every file of `corpus/TARGET/` through its body; returns the number of files.
///
/// # Panics
/// When a body panics on a file (the file name is printed first).
pub fn replay(corpus: &Path) -> usize {
    let mut n = 0;
    for (name, body) in TARGETS {
        let dir = corpus.join(name);
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        let mut files: Vec<_> = entries.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_file()).collect();
        files.sort();
        for f in files {
            let data = std::fs::read(&f).unwrap_or_default();
            eprintln!("replay {name} {}", f.display());
            body(&data);
            n += 1;
        }
    }
    n
}
