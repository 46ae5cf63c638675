//! Hybrid A*: never a colliding path (an independent dense footprint check), the exact goal
//! pose, and near-optimal lengths without obstacles. Seed: `HYBRID_SEED`, default 3.

use std::f64::consts::{FRAC_PI_2, PI};

use pp_geometry::dubins::dubins_length;
use pp_geometry::footprint::Footprint;
use pp_geometry::reeds_shepp::reeds_shepp_length;
use pp_geometry::se2::{Gear, Pose2};
use pp_graph_search::hybrid_astar::{HybridAstar, HybridAstarConfig, HybridAstarError, HybridAstarPath, hybrid_astar};
use pp_grid::{Cell2, Grid2};

fn seed() -> u64 {
    std::env::var("HYBRID_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(3)
}

/// A small xorshift generator (the test needs no more).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

type P = [f64; 2];

fn cross(o: P, a: P, b: P) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn in_convex(p: P, poly: &[P]) -> bool {
    (0..poly.len()).all(|i| cross(poly[i], poly[(i + 1) % poly.len()], p) >= 0.0)
}

fn segments_cross(a: P, b: P, c: P, d: P) -> bool {
    let (d1, d2, d3, d4) = (cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d));
    (d1 * d2 <= 0.0) && (d3 * d4 <= 0.0) && {
        // Collinear overlaps need a bounding-box test.
        let bx = a[0].min(b[0]) <= c[0].max(d[0]) && c[0].min(d[0]) <= a[0].max(b[0]);
        let by = a[1].min(b[1]) <= c[1].max(d[1]) && c[1].min(d[1]) <= a[1].max(b[1]);
        bx && by
    }
}

/// Independent check: the footprint rectangle at `pose` touches a blocked cell or leaves the
/// grid (cells of side 1).
fn collides(grid: &Grid2, fp: &Footprint, pose: Pose2) -> bool {
    let (s, c) = pose.theta.sin_cos();
    let (x0, x1, w) = (-fp.rear_offset(), fp.length() - fp.rear_offset(), fp.width() / 2.0);
    let rect: Vec<P> = [[x0, -w], [x1, -w], [x1, w], [x0, w]]
        .iter()
        .map(|&[bx, by]| [pose.x + c * bx - s * by, pose.y + s * bx + c * by])
        .collect();
    let (gw, gh) = (f64::from(grid.width()), f64::from(grid.height()));
    if rect.iter().any(|p| p[0] <= 0.0 || p[1] <= 0.0 || p[0] >= gw || p[1] >= gh) {
        return true;
    }
    let lo = rect.iter().fold([f64::MAX; 2], |m, p| [m[0].min(p[0]), m[1].min(p[1])]);
    let hi = rect.iter().fold([f64::MIN; 2], |m, p| [m[0].max(p[0]), m[1].max(p[1])]);
    for y in (lo[1].floor() as i64 - 1).max(0)..=(hi[1].floor() as i64).min(gh as i64 - 1) {
        for x in (lo[0].floor() as i64 - 1).max(0)..=(hi[0].floor() as i64).min(gw as i64 - 1) {
            if grid.is_free_at(x, y) {
                continue;
            }
            let (x0, y0) = (x as f64, y as f64);
            let cell = [[x0, y0], [x0 + 1.0, y0], [x0 + 1.0, y0 + 1.0], [x0, y0 + 1.0]];
            if rect.iter().any(|&p| in_convex(p, &cell))
                || cell.iter().any(|&p| in_convex(p, &rect))
                || (0..4)
                    .any(|i| (0..4).any(|j| segments_cross(rect[i], rect[(i + 1) % 4], cell[j], cell[(j + 1) % 4])))
            {
                return true;
            }
        }
    }
    false
}

/// Every 0.01 along the path the footprint is free; the path ends at the goal.
fn check_found(grid: &Grid2, config: &HybridAstarConfig, found: &HybridAstarPath, start: Pose2, goal: Pose2) {
    let p = &found.path;
    assert!(p.start().error(start) < 1e-9);
    assert!(p.end().error(goal) < 1e-9, "end {:?} goal {:?}", p.end(), goal);
    assert!((p.radius() - config.min_turning_radius).abs() < 1e-12);
    if !config.reverse {
        assert!(p.segments().iter().all(|s| s.gear == Gear::Forward));
    }
    assert_eq!(found.cusps, p.cusps().len());
    for pose in p.sample(0.01) {
        assert!(!collides(grid, &config.footprint, pose), "collision at {pose:?}");
    }
}

fn empty(w: usize, h: usize) -> Grid2 {
    Grid2::from_ascii(&(".".repeat(w) + "\n").repeat(h)).unwrap()
}

fn random_free_pose(rng: &mut Rng, grid: &Grid2, fp: &Footprint) -> Pose2 {
    loop {
        let p = Pose2::new(
            rng.range(0.0, f64::from(grid.width())),
            rng.range(0.0, f64::from(grid.height())),
            rng.range(-PI, PI),
        );
        if !collides(grid, fp, p) && fp.grid_free(&pp_graph_search::hybrid_astar::GridOccupancy::new(grid, 1.0), p, 0.0)
        {
            return p;
        }
    }
}

#[test]
fn random_grids_never_give_a_colliding_path() {
    let mut rng = Rng(seed().wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let (mut found_n, mut none_n) = (0, 0);
    for k in 0..24 {
        let mut grid = empty(40, 40);
        // Random blocks of 1-4 cells.
        for _ in 0..30 {
            let (x, y) = (rng.range(0.0, 40.0) as u32, rng.range(0.0, 40.0) as u32);
            let (w, h) = (1 + rng.range(0.0, 4.0) as u32, 1 + rng.range(0.0, 4.0) as u32);
            for yy in y..(y + h).min(40) {
                for xx in x..(x + w).min(40) {
                    grid.set_blocked(Cell2::new(xx, yy), true);
                }
            }
        }
        let config = HybridAstarConfig {
            footprint: Footprint::new(3.0, 1.6, 0.7).unwrap(),
            min_turning_radius: 3.0,
            reverse: k % 3 != 0,
            max_expansions: 20_000,
            ..HybridAstarConfig::default()
        };
        let start = random_free_pose(&mut rng, &grid, &config.footprint);
        let goal = random_free_pose(&mut rng, &grid, &config.footprint);
        let (found, stats) = hybrid_astar(&grid, &config, start, goal).unwrap();
        match found {
            Some(f) => {
                found_n += 1;
                check_found(&grid, &config, &f, start, goal);
                let lower =
                    if config.reverse { reeds_shepp_length(start, goal, 3.0) } else { dubins_length(start, goal, 3.0) };
                assert!(f.path.length() >= lower - 1e-9);
            }
            None => {
                none_n += 1;
                assert!(stats.expansions > 0);
            }
        }
    }
    assert!(found_n >= 12, "found {found_n}, none {none_n}");
}

/// Without obstacles the first shot is the optimal curve itself (exactly the best
/// Reeds–Shepp or Dubins length); with shots only from the goal's cell the primitives' path
/// is within 20 % of it (measured: 2-16 % on these queries).
#[test]
fn obstacle_free_lengths_are_near_the_best_curve() {
    let grid = empty(80, 80);
    let mut rng = Rng(seed() * 7 + 11);
    let mut worst: f64 = 1.0;
    for k in 0..12 {
        let start = Pose2::new(rng.range(30.0, 50.0), rng.range(30.0, 50.0), rng.range(-PI, PI));
        let goal = Pose2::new(rng.range(30.0, 50.0), rng.range(30.0, 50.0), rng.range(-PI, PI));
        let reverse = k % 2 == 0;
        let config = HybridAstarConfig { reverse, ..HybridAstarConfig::default() };
        let best = if reverse { reeds_shepp_length(start, goal, 4.0) } else { dubins_length(start, goal, 4.0) };
        let (found, stats) = hybrid_astar(&grid, &config, start, goal).unwrap();
        let found = found.unwrap();
        check_found(&grid, &config, &found, start, goal);
        assert!((found.path.length() - best).abs() < 1e-9, "{} vs {best}", found.path.length());
        assert_eq!(stats.expansions, 1);
        if !reverse {
            continue;
        }
        // Search with penalty-free costs and no early shots (a shot only from the goal's
        // cell): the primitives alone come close. (A forward-only car entering the goal cell
        // at a wrong heading needs a loop, so this half is for Reeds–Shepp cars.)
        let plain = HybridAstarConfig {
            analytic_expansion: false,
            reverse_penalty: 1.0,
            turn_penalty: 1.0,
            gear_change_penalty: 0.0,
            ..config
        };
        let (found, _) = hybrid_astar(&grid, &plain, start, goal).unwrap();
        let found = found.unwrap();
        check_found(&grid, &plain, &found, start, goal);
        let ratio = found.path.length() / best;
        assert!(ratio >= 1.0 - 1e-9);
        worst = worst.max(ratio);
    }
    assert!(worst < 1.20, "worst length ratio {worst}");
}

fn grid_from(rows: &[&str]) -> Grid2 {
    Grid2::from_ascii(&rows.join("\n")).unwrap()
}

/// Parallel parking between two parked cars: needs reverse.
#[test]
fn parallel_parking() {
    let mut rows = vec![".".repeat(40); 20];
    // The kerb row 19 and two parked cars in rows 16-18, a 9-cell slot between them.
    rows[19] = "#".repeat(40);
    for row in &mut rows[16..19] {
        *row = format!("{}{}{}{}{}", ".".repeat(8), "#".repeat(7), ".".repeat(9), "#".repeat(7), ".".repeat(9));
    }
    let grid = Grid2::from_ascii(&rows.join("\n")).unwrap();
    let config = HybridAstarConfig {
        footprint: Footprint::new(4.0, 2.0, 1.0).unwrap(),
        min_turning_radius: 3.5,
        ..HybridAstarConfig::default()
    };
    let start = Pose2::new(5.0, 12.0, 0.0);
    let goal = Pose2::new(17.5, 17.0, 0.0);
    let (found, _) = hybrid_astar(&grid, &config, start, goal).unwrap();
    let found = found.expect("a parking manoeuvre exists");
    check_found(&grid, &config, &found, start, goal);
}

/// A dead-end corridor two cells wider than the car: a forward-only car cannot turn round,
/// a reversing one backs out.
#[test]
fn dead_end_needs_reverse() {
    let mut rows = vec!["#".repeat(60); 24];
    for row in &mut rows[2..22] {
        *row = format!("#{}{}", ".".repeat(20), "#".repeat(39));
    }
    for row in &mut rows[10..14] {
        *row = format!("#{}#", ".".repeat(58));
    }
    let grid = Grid2::from_ascii(&rows.join("\n")).unwrap();
    let base = HybridAstarConfig {
        footprint: Footprint::new(3.0, 1.6, 0.7).unwrap(),
        min_turning_radius: 3.0,
        max_expansions: 30_000,
        ..HybridAstarConfig::default()
    };
    let start = Pose2::new(50.0, 12.0, 0.0);
    let goal = Pose2::new(11.0, 12.0, 0.0);
    let (found, _) = hybrid_astar(&grid, &base, start, goal).unwrap();
    let found = found.expect("backs out of the corridor");
    check_found(&grid, &base, &found, start, goal);
    assert!(found.path.segments().iter().any(|s| s.gear == Gear::Reverse));
    let forward = HybridAstarConfig { reverse: false, ..base };
    let (found, stats) = hybrid_astar(&grid, &forward, start, goal).unwrap();
    assert!(found.is_none() || found.as_ref().is_some_and(|f| f.cusps == 0));
    if let Some(f) = found {
        check_found(&grid, &forward, &f, start, goal);
    }
    assert!(stats.expansions > 0);
}

/// A narrow gap in a wall, half a cell wider than the car on each side.
#[test]
fn narrow_gap() {
    let mut rows = vec![".".repeat(40); 40];
    rows[20] = format!("{}...{}", "#".repeat(18), "#".repeat(19));
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    let grid = grid_from(&rows);
    let config = HybridAstarConfig {
        footprint: Footprint::new(3.0, 2.0, 0.7).unwrap(),
        min_turning_radius: 3.0,
        ..HybridAstarConfig::default()
    };
    let start = Pose2::new(10.0, 8.0, 0.0);
    let goal = Pose2::new(30.0, 32.0, 0.0);
    let (found, _) = hybrid_astar(&grid, &config, start, goal).unwrap();
    let found = found.expect("through the gap");
    check_found(&grid, &config, &found, start, goal);
    // The gap is 3 cells, the car 2 wide: a 4-wide car cannot pass.
    let wide = HybridAstarConfig { footprint: Footprint::new(3.0, 3.2, 0.7).unwrap(), max_expansions: 5_000, ..config };
    let (found, _) = hybrid_astar(&grid, &wide, start, goal).unwrap();
    assert!(found.is_none());
}

#[test]
fn bad_input_is_a_typed_error() {
    let grid = grid_from(&["..........", "..........", "..........", "..........", "....#....."]);
    let config = HybridAstarConfig {
        footprint: Footprint::new(2.0, 1.0, 0.5).unwrap(),
        min_turning_radius: 1.0,
        ..HybridAstarConfig::default()
    };
    let ok = Pose2::new(2.0, 2.0, 0.0);
    let err = hybrid_astar(&grid, &config, Pose2::new(f64::NAN, 1.0, 0.0), ok).unwrap_err();
    assert!(matches!(err, HybridAstarError::NonFinitePose { what: "start", .. }), "{err}");
    let err = hybrid_astar(&grid, &config, ok, Pose2::new(4.5, 4.0, FRAC_PI_2)).unwrap_err();
    assert!(matches!(err, HybridAstarError::PoseBlocked { what: "goal", .. }), "{err}");
    for bad in [
        HybridAstarConfig { min_turning_radius: 0.0, ..config.clone() },
        HybridAstarConfig { reverse_penalty: 0.5, ..config.clone() },
        HybridAstarConfig { sweep_margin: f64::NAN, ..config.clone() },
        HybridAstarConfig { max_expansions: 0, ..config.clone() },
    ] {
        assert!(matches!(HybridAstar::new(&grid, bad), Err(HybridAstarError::BadConfig { .. })));
    }
    // A limit of one expansion: no path, and the stats say why.
    let tight = HybridAstarConfig { max_expansions: 1, analytic_expansion: false, ..config };
    let (found, stats) = hybrid_astar(&grid, &tight, ok, Pose2::new(7.0, 2.0, PI)).unwrap();
    assert!(found.is_none() && stats.limit_reached);
}

/// Oracle: the closed segment `a`–`b` stays strictly inside the grid and touches no blocked
/// cell (each closed cell square tested exactly by clipping the segment to it).
fn segment_in_free_cells(grid: &Grid2, a: P, b: P) -> bool {
    let (w, h) = (f64::from(grid.width()), f64::from(grid.height()));
    if [a, b].iter().any(|p| p[0] <= 0.0 || p[1] <= 0.0 || p[0] >= w || p[1] >= h) {
        return false;
    }
    let touches = |x0: f64, y0: f64| {
        // Liang–Barsky clip of the segment to [x0, x0 + 1] × [y0, y0 + 1], closed.
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let d = [b[0] - a[0], b[1] - a[1]];
        for (p, q) in [(-d[0], a[0] - x0), (d[0], x0 + 1.0 - a[0]), (-d[1], a[1] - y0), (d[1], y0 + 1.0 - a[1])] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let r = q / p;
                if p < 0.0 { t0 = t0.max(r) } else { t1 = t1.min(r) }
            }
        }
        t0 <= t1
    };
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            if !grid.is_free_at(i64::from(x), i64::from(y)) && touches(f64::from(x), f64::from(y)) {
                return false;
            }
        }
    }
    true
}

#[test]
fn staircase_corridor_bound() {
    // A one-cell diagonal staircase corridor: free cells (i, i+1) and (i, i+2). The line
    // y = x + 1.5 runs through it 0.35 cells from every blocked cell, √2 per diagonal step.
    // Every diagonal move of the corridor has one blocked side cell, so the old 8-connected
    // Dijkstra without corner cutting needed 2 moves per step: 2n / 1.0824 − √2 = 17.06 cells
    // for n = 10, above the line's 14.14.
    let n = 10usize;
    let size = n + 4;
    let mut rows = vec![vec!['#'; size]; size];
    for i in 0..=n {
        rows[i + 1][i] = '.';
        rows[i + 2][i] = '.';
    }
    let text: String = rows.iter().map(|r| r.iter().collect::<String>() + "\n").collect();
    let grid = Grid2::from_ascii(&text).unwrap();
    let (p, q) = ([0.5, 2.0], [n as f64 + 0.5, n as f64 + 2.0]);
    assert!(segment_in_free_cells(&grid, p, q));
    let length = (q[0] - p[0]).hypot(q[1] - p[1]);
    // No diagonal of the corridor has both side cells free: the old term was 2n / 1.0824 − √2.
    for i in 0..n as i64 {
        assert!(!grid.is_free_at(i + 1, i + 1) && !grid.is_free_at(i, i + 3));
    }
    let old = 2.0 * n as f64 / 1.082_392_200_292_394 - std::f64::consts::SQRT_2;
    assert!(old > length, "the old term {old} exceeded the length {length}");
    let mut planner = HybridAstar::new(&grid, HybridAstarConfig::default()).unwrap();
    let bound = planner.grid_lower_bound(p, q);
    assert!(bound <= length, "bound {bound} exceeds the length {length} of a free straight line");
    assert_eq!(bound, (n - 1) as f64); // n king moves along the corridor
}

#[test]
fn grid_bound_never_exceeds_a_free_polyline() {
    // Random grids, random polylines whose every segment touches no blocked cell: the grid
    // term between the ends is at most the polyline's length (the module docs' claim).
    let mut rng = Rng(seed().wrapping_mul(0x2545_F491_4F6C_DD1D) | 1);
    let mut tested = 0;
    for _ in 0..20 {
        let (w, h) = (24usize, 18usize);
        let text: String = (0..h)
            .map(|_| (0..w).map(|_| if rng.next() < 0.22 { '#' } else { '.' }).collect::<String>() + "\n")
            .collect();
        let grid = Grid2::from_ascii(&text).unwrap();
        let mut planner = HybridAstar::new(&grid, HybridAstarConfig::default()).unwrap();
        for _ in 0..60 {
            let mut p = [rng.range(0.0, w as f64), rng.range(0.0, h as f64)];
            if !segment_in_free_cells(&grid, p, p) {
                continue;
            }
            let start = p;
            let mut length = 0.0;
            for _ in 0..(1 + (rng.next() * 12.0) as usize) {
                let step = rng.range(0.2, 6.0);
                let angle = rng.range(-PI, PI);
                let next = [p[0] + step * angle.cos(), p[1] + step * angle.sin()];
                if segment_in_free_cells(&grid, p, next) {
                    length += step;
                    p = next;
                }
            }
            let bound = planner.grid_lower_bound(start, p);
            assert!(bound <= length + 1e-9, "bound {bound} > polyline {length} from {start:?} to {p:?}\n{text}");
            tested += usize::from(0.0 < length);
        }
    }
    assert!(tested > 300, "only {tested} polylines");
}
