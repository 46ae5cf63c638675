//! `cargo xtask bench [--maps DIR] [--algorithm NAME]... [--every K] [--rounds R]`: times pp's
//! grid planners against the `pathfinding` crate's A* (the peer, in its fastest
//! configuration: see `peer.rs`) on the Moving AI maps, in the same run.
//!
//! Per map it prints queries, total ms (summed over the queries), mean and median µs per query,
//! nodes expanded per query, ns per expansion, the speed ratio to the peer and to pp A*, and
//! mismatches against the published optimal lengths; then a summary per map family and the
//! issue's targets. Preprocessing (JPS+ tables, block-JPS bit layouts) is timed separately,
//! once per map. With the default `--every 1` every row of each scenario file runs, so a
//! family's total is the summed search time over its whole scenario files (the figure a
//! peer such as Warthog reports when it times its own searches).
//!
//! Exit status 1 when an optimal planner misses a published length (or Theta* is longer
//! than it), 0 otherwise.

use anyhow::{Context, Result, bail};
use pp_facade::grid::movingai::{ScenRow, read_map, read_scen};
use pp_facade::grid::{Grid2, Movement2};
use pp_facade::search::{
    GridAstarMap, GridGraph2, GridHeuristic, GridSearchState, JpsBlockMap, JpsPlusMap, NoTrace, Octile, SearchState,
    astar, dijkstra, grid_astar, grid_dijkstra, jps, jps_block, jps_plus, jps2, jps2_plus, lazy_theta_star, theta_star,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[path = "../../crates/pp-graph-search/benches/support/peer.rs"]
mod peer;

/// Arguments of `cargo xtask bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folder searched recursively for Moving AI `NAME.map` + `NAME.map.scen` pairs.
    #[arg(long, value_name = "DIR", default_value = "../shared/movingai")]
    pub maps: PathBuf,
    /// Planner to time (repeatable): astar, grid-astar, dijkstra, grid-dijkstra, jps,
    /// jps-block, jps-plus, jps2, jps2-plus, theta-star, lazy-theta-star. Default: jps
    /// jps-block jps-plus jps2 jps2-plus. The
    /// peer (pathfinding-astar), pp astar (generic, on a `GridGraph2`) and pp grid-astar (on a
    /// prepared `GridAstarMap`) always run, as the ratios refer to them.
    #[arg(long = "algorithm", value_name = "NAME")]
    pub algorithms: Vec<String>,
    /// Use rows 0, K, 2K, ... of each scenario file.
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub every: usize,
    /// Rounds per map; the fastest run of every query counts (the machine is shared). Each
    /// round runs every planner's batch of queries in turn, so all planners see the same
    /// stretches of machine speed.
    #[arg(long, value_name = "R", default_value_t = 1)]
    pub rounds: usize,
    /// Also time the 3D planners (pp A* and Dijkstra through `search_grid3`, 26-connected
    /// without cutting) against the `pathfinding` crate's A* on the Moving AI voxel maps
    /// (`NAME.3dmap` + `NAME.3dmap.3dscen`) under this folder.
    #[arg(long, value_name = "DIR")]
    pub voxel: Option<PathBuf>,
    /// Use rows 0, K, 2K, ... of each voxel scenario file (10,000 rows each).
    #[arg(long, value_name = "K", default_value_t = 100)]
    pub voxel_every: usize,
    /// Skip voxel maps with more voxels than this (the 89 M voxel `A1` needs ~1.4 GB of
    /// search state per planner).
    #[arg(long, value_name = "N", default_value_t = 1 << 25)]
    pub max_voxels: usize,
    /// With `--voxel`: skip the 2D maps.
    #[arg(long)]
    pub voxel_only: bool,
    /// Skip the reference planners (the peer, pp astar, pp grid-astar) on the 2D maps: only
    /// the requested planners run (their ratio columns print NaN). For repeated runs beside
    /// an outside program such as Warthog, where the reference costs most of the time.
    #[arg(long)]
    pub no_reference: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Planner {
    Peer,
    Astar,
    GridAstar,
    Dijkstra,
    GridDijkstra,
    Jps,
    JpsBlock,
    JpsPlus,
    Jps2,
    Jps2Plus,
    ThetaStar,
    LazyThetaStar,
}

impl Planner {
    const NAMED: [Planner; 11] = [
        Planner::Astar,
        Planner::GridAstar,
        Planner::Dijkstra,
        Planner::GridDijkstra,
        Planner::Jps,
        Planner::JpsBlock,
        Planner::JpsPlus,
        Planner::Jps2,
        Planner::Jps2Plus,
        Planner::ThetaStar,
        Planner::LazyThetaStar,
    ];

    fn name(self) -> &'static str {
        match self {
            Planner::Peer => "pathfinding-astar",
            Planner::Astar => "astar",
            Planner::GridAstar => "grid-astar",
            Planner::Dijkstra => "dijkstra",
            Planner::GridDijkstra => "grid-dijkstra",
            Planner::Jps => "jps",
            Planner::JpsBlock => "jps-block",
            Planner::JpsPlus => "jps-plus",
            Planner::Jps2 => "jps2",
            Planner::Jps2Plus => "jps2-plus",
            Planner::ThetaStar => "theta-star",
            Planner::LazyThetaStar => "lazy-theta-star",
        }
    }

    fn parse(name: &str) -> Result<Planner> {
        Planner::NAMED.into_iter().find(|p| p.name() == name).with_context(|| {
            let names: Vec<_> = Planner::NAMED.iter().map(|p| p.name()).collect();
            format!("unknown algorithm `{name}`, expected one of: {}", names.join(", "))
        })
    }

    /// Any-angle planners: their lengths must not exceed the grid optimum, not equal it.
    fn any_angle(self) -> bool {
        matches!(self, Planner::ThetaStar | Planner::LazyThetaStar)
    }
}

/// Everything prepared once per map.
struct MapContext {
    grid: Grid2,
    fast: GridAstarMap,
    block: Option<JpsBlockMap>,
    plus: Option<JpsPlusMap>,
    peer: peer::PeerGrid,
}

impl MapContext {
    /// One query: the cost found (if any) and the nodes expanded.
    fn run(&self, planner: Planner, row: &ScenRow, states: &mut States) -> Result<(Option<f64>, usize)> {
        let state = &mut states.generic;
        let grid = &self.grid;
        let (s, t) = (row.start, row.goal);
        let graph = GridGraph2::new(grid, Movement2::EIGHT);
        let result = match planner {
            Planner::Peer => {
                let r = self.peer.astar((s.x, s.y), (t.x, t.y));
                return Ok((r.as_ref().map(|r| r.cost), r.map_or(0, |r| r.expanded)));
            }
            Planner::Astar => {
                let h = GridHeuristic::new(&graph, Octile, std::slice::from_ref(&t));
                astar(&graph, grid.index(s), &grid.index(t), &h, state, &mut NoTrace)
            }
            Planner::GridAstar => grid_astar(&self.fast, s, t, &mut states.grid, &mut NoTrace)?,
            Planner::Dijkstra => dijkstra(&graph, grid.index(s), &grid.index(t), state, &mut NoTrace),
            Planner::GridDijkstra => grid_dijkstra(&self.fast, s, t, &mut states.grid, &mut NoTrace)?,
            Planner::Jps => jps(grid, s, t, state, &mut NoTrace)?,
            Planner::JpsBlock => jps_block(self.block.as_ref().context("block map")?, s, t, state, &mut NoTrace)?,
            Planner::JpsPlus => jps_plus(self.plus.as_ref().context("JPS+ map")?, s, t, state, &mut NoTrace)?,
            Planner::Jps2 => jps2(self.block.as_ref().context("block map")?, s, t, state, &mut NoTrace)?,
            Planner::Jps2Plus => jps2_plus(self.plus.as_ref().context("JPS+ map")?, s, t, state, &mut NoTrace)?,
            Planner::ThetaStar => theta_star(grid, s, t, state, &mut NoTrace)?,
            Planner::LazyThetaStar => lazy_theta_star(grid, s, t, state, &mut NoTrace)?,
        };
        Ok((result.0.map(|p| p.cost), result.1.expanded))
    }
}

/// The search states reused across queries: the generic one and the grid fast path's.
#[derive(Default)]
struct States {
    generic: SearchState,
    grid: GridSearchState,
}

/// Measurements of one planner on one map.
#[derive(Debug, Clone, Default)]
struct Measured {
    times: Vec<Duration>,
    /// Nodes expanded by each query, in the order of `times`.
    per_query: Vec<usize>,
    mismatches: usize,
}

impl Measured {
    /// Nodes expanded over all queries.
    fn expanded(&self) -> usize {
        self.per_query.iter().sum()
    }

    /// Mean nodes expanded per query.
    fn expanded_per_query(&self) -> f64 {
        self.expanded() as f64 / self.per_query.len().max(1) as f64
    }

    fn total(&self) -> Duration {
        self.times.iter().sum()
    }

    fn mean_us(&self) -> f64 {
        self.total().as_secs_f64() * 1e6 / self.times.len().max(1) as f64
    }

    fn median_us(&self) -> f64 {
        let mut t = self.times.clone();
        t.sort_unstable();
        t.get(t.len() / 2).map_or(0.0, |d| d.as_secs_f64() * 1e6)
    }
}

/// Runs the benchmark; see the module docs.
///
/// # Errors
/// A missing or unreadable maps folder, a malformed map or scenario file, an unknown
/// algorithm name, `--every 0` or `--rounds 0`.
pub fn run(args: &Args) -> Result<ExitCode> {
    if args.every == 0 || args.rounds == 0 || args.voxel_every == 0 {
        bail!("--every, --voxel-every and --rounds must be at least 1");
    }
    if let Some(dir) = &args.voxel {
        let mismatches = voxel::run(dir, args)?;
        if args.voxel_only {
            return Ok(if 0 < mismatches { ExitCode::from(1) } else { ExitCode::SUCCESS });
        }
    }
    let mut planners =
        if args.no_reference { Vec::new() } else { vec![Planner::Peer, Planner::Astar, Planner::GridAstar] };
    let requested: Vec<Planner> = if args.algorithms.is_empty() {
        vec![Planner::Jps, Planner::JpsBlock, Planner::JpsPlus, Planner::Jps2, Planner::Jps2Plus]
    } else {
        args.algorithms.iter().map(|a| Planner::parse(a)).collect::<Result<_>>()?
    };
    for p in requested {
        if !planners.contains(&p) {
            planners.push(p);
        }
    }
    if !args.maps.is_dir() {
        println!("skipped: maps folder {} not found", args.maps.display());
        return Ok(ExitCode::SUCCESS);
    }
    let maps = find_maps(&args.maps)?;
    println!(
        "pp bench: {} maps under {}, every {} row(s), best of {} round(s); search state {} bytes/cell ({} for grid-astar)",
        maps.len(),
        args.maps.display(),
        args.every,
        args.rounds,
        SearchState::BYTES_PER_NODE,
        GridSearchState::BYTES_PER_NODE
    );
    let mut families: BTreeMap<String, BTreeMap<Planner, Measured>> = BTreeMap::new();
    let mut any_mismatch = false;
    let mut state = States::default();
    for map_file in &maps {
        let results = bench_map(&args.maps, map_file, &planners, args, &mut state)?;
        // The family is the map's folder (dao, street, ...), also when --maps names it.
        let family =
            map_file.parent().and_then(Path::file_name).map_or_else(String::new, |c| c.to_string_lossy().into_owned());
        let totals = families.entry(family).or_default();
        for (p, m) in results {
            any_mismatch |= 0 < m.mismatches;
            let t = totals.entry(p).or_default();
            t.times.extend(m.times);
            t.per_query.extend(m.per_query);
            t.mismatches += m.mismatches;
        }
    }
    print_summary(&families, &planners);
    Ok(if any_mismatch { ExitCode::from(1) } else { ExitCode::SUCCESS })
}

/// Every `*.map` under `dir` with a `*.map.scen` next to it, sorted.
fn find_maps(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).with_context(|| format!("reading {}", d.display()))? {
            let path = entry?.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "map") && path.with_extension("map.scen").is_file() {
                out.push(path);
            }
        }
    }
    out.sort();
    Ok(out)
}

fn bench_map(
    root: &Path,
    map_file: &Path,
    planners: &[Planner],
    args: &Args,
    state: &mut States,
) -> Result<BTreeMap<Planner, Measured>> {
    let grid = read_map(map_file)?;
    let scen = read_scen(&map_file.with_extension("map.scen"))?;
    // Problems that start or end in trees or water are for moving inside that terrain.
    let free = |c: pp_facade::grid::Cell2| c.x < grid.width() && c.y < grid.height() && !grid.is_blocked(c);
    let rows: Vec<&ScenRow> = scen.iter().step_by(args.every).filter(|r| free(r.start) && free(r.goal)).collect();
    let t0 = Instant::now();
    let needs = |a: Planner, b: Planner| planners.contains(&a) || planners.contains(&b);
    let block = needs(Planner::JpsBlock, Planner::Jps2).then(|| JpsBlockMap::new(&grid)).transpose()?;
    let block_ms = t0.elapsed().as_secs_f64() * 1e3;
    let t0 = Instant::now();
    let plus = needs(Planner::JpsPlus, Planner::Jps2Plus).then(|| JpsPlusMap::new(&grid)).transpose()?;
    let plus_ms = t0.elapsed().as_secs_f64() * 1e3;
    let peer = peer::PeerGrid::new(grid.width(), grid.height(), |x, y| {
        grid.is_blocked_index(y as usize * grid.width() as usize + x as usize)
    });
    let t0 = Instant::now();
    let fast = GridAstarMap::new(&grid, Movement2::EIGHT)?;
    let fast_ms = t0.elapsed().as_secs_f64() * 1e3;
    let ctx = MapContext { grid, fast, block, plus, peer };
    let name = map_file.strip_prefix(root).unwrap_or(map_file).display().to_string();
    let mut results: BTreeMap<Planner, Measured> = planners
        .iter()
        .map(|&p| (p, Measured { times: vec![Duration::MAX; rows.len()], ..Measured::default() }))
        .collect();
    // Rounds outside planners: every round runs each planner's whole batch in turn, so a
    // drift of the machine's speed during the map falls on all planners alike (with planners
    // outside, one planner's rounds could all land in a slow stretch). Within a batch the
    // queries run back to back, as a user runs them, so each planner keeps its caches warm.
    for round in 0..args.rounds {
        for (&p, m) in &mut results {
            for (i, row) in rows.iter().enumerate() {
                let t0 = Instant::now();
                let (cost, expanded) = ctx.run(p, row, state)?;
                m.times[i] = m.times[i].min(t0.elapsed());
                if round == 0 {
                    m.per_query.push(expanded);
                    let ok = match cost {
                        Some(c) if p.any_angle() => c <= row.optimal + row.tolerance,
                        Some(c) => row.matches_optimal(c),
                        None => false,
                    };
                    if !ok {
                        m.mismatches += 1;
                        if m.mismatches <= 3 {
                            eprintln!("{name} line {}: {} found {cost:?}, optimal {}", row.line, p.name(), row.optimal);
                        }
                    }
                }
            }
        }
    }
    println!(
        "\n{name} ({}x{}, {} queries; prep: grid-astar {fast_ms:.2} ms, block {block_ms:.2} ms, jps+ {plus_ms:.2} ms)",
        ctx.grid.width(),
        ctx.grid.height(),
        rows.len()
    );
    print_table(&results, planners);
    Ok(results)
}

fn print_table(results: &BTreeMap<Planner, Measured>, planners: &[Planner]) {
    println!(
        "{:<18} {:>7} {:>10} {:>10} {:>10} {:>11} {:>8} {:>8} {:>8} {:>10}",
        "algorithm",
        "queries",
        "total ms",
        "mean µs",
        "median µs",
        "expanded/q",
        "ns/exp",
        "vs peer",
        "vs astar",
        "mismatches"
    );
    let peer = results.get(&Planner::Peer).map(Measured::total);
    let astar = results.get(&Planner::Astar).map(Measured::total);
    let ratio = |base: Option<Duration>, m: &Measured| {
        base.map_or(f64::NAN, |b| b.as_secs_f64() / m.total().as_secs_f64().max(1e-12))
    };
    for p in planners {
        let Some(m) = results.get(p) else { continue };
        println!(
            "{:<18} {:>7} {:>10.2} {:>10.2} {:>10.2} {:>11.1} {:>8.1} {:>7.2}x {:>7.2}x {:>10}",
            p.name(),
            m.times.len(),
            m.total().as_secs_f64() * 1e3,
            m.mean_us(),
            m.median_us(),
            m.expanded_per_query(),
            m.total().as_secs_f64() * 1e9 / m.expanded().max(1) as f64,
            ratio(peer, m),
            ratio(astar, m),
            m.mismatches
        );
    }
}

fn print_summary(families: &BTreeMap<String, BTreeMap<Planner, Measured>>, planners: &[Planner]) {
    println!("\n== summary per family (ratios of total time; > 1 means faster than the reference)");
    for (family, results) in families {
        println!("\n{family}");
        print_table(results, planners);
    }
    // The targets: pp A* vs the peer over game and city maps, JPS vs pp A* on dao.
    let pooled = |names: &[&str], p: Planner| -> Measured {
        let mut out = Measured::default();
        for r in families.iter().filter(|(f, _)| names.contains(&f.as_str())).map(|(_, r)| r) {
            if let Some(m) = r.get(&p) {
                out.times.extend(&m.times);
                out.per_query.extend(&m.per_query);
            }
        }
        out
    };
    let speedup = |a: &Measured, b: &Measured| a.total().as_secs_f64() / b.total().as_secs_f64().max(1e-12);
    let games = ["dao", "da2", "bg512", "sc1", "wc3maps512", "street"];
    let peer = pooled(&games, Planner::Peer);
    println!("\n== targets (pp's grid A* is grid-astar: what search_grid2 runs for astar and dijkstra)");
    if !peer.times.is_empty() {
        for p in [Planner::GridAstar, Planner::Astar] {
            let m = pooled(&games, p);
            println!(
                "{} vs pathfinding astar, game + city maps: {:.2}x faster (target >= 5x), expansions {:.4} of the peer's",
                p.name(),
                speedup(&peer, &m),
                m.expanded() as f64 / peer.expanded().max(1) as f64
            );
            // "No more nodes expanded" per query: the peer's costs round √2 to 1.4142, so
            // a few of its f ties are not ties in pp's finer fixed point and the other way.
            // Both lists hold round 0's counts of the same rows in the same order (a failed
            // query ends the bench), so they pair up by position.
            let over: Vec<usize> =
                m.per_query.iter().zip(&peer.per_query).filter(|(a, b)| a > b).map(|(a, b)| a - b).collect();
            println!(
                "  queries expanding more nodes than the peer: {} of {} (at most {} more)",
                over.len(),
                m.per_query.len(),
                over.iter().max().unwrap_or(&0)
            );
        }
    }
    for base in [Planner::GridAstar, Planner::Astar] {
        let dao_base = pooled(&["dao"], base);
        for p in planners.iter().filter(|p| {
            matches!(p, Planner::Jps | Planner::JpsBlock | Planner::JpsPlus | Planner::Jps2 | Planner::Jps2Plus)
        }) {
            let m = pooled(&["dao"], *p);
            if !m.times.is_empty() {
                println!(
                    "{} vs pp {}, dao maps: {:.2}x faster (target >= 8x), {:.1} expansions per query",
                    p.name(),
                    base.name(),
                    speedup(&dao_base, &m),
                    m.expanded_per_query()
                );
            }
        }
    }
    println!(
        "search state: {} bytes per cell for grid-astar, {} for the generic searches and JPS (target <= 16)",
        GridSearchState::BYTES_PER_NODE,
        SearchState::BYTES_PER_NODE
    );
}

/// The voxel part of the bench (`--voxel DIR`): pp's A* and Dijkstra as `search_grid3` runs
/// them, against the `pathfinding` crate's A* on the same 26-connected moves.
mod voxel {
    use super::{Measured, Planner, print_table};
    use anyhow::{Context, Result};
    use pp_facade::grid::voxel::{Scen3Row, read_3dmap, read_3dscen};
    use pp_facade::grid::{Cell3, Grid3, Movement3};
    use pp_facade::search::{Algorithm, GridSearchParams, NoTrace, SearchState, search_grid3};
    use std::collections::BTreeMap;
    use std::path::{Path, PathBuf};
    use std::time::{Duration, Instant};

    /// Integer step costs of the peer: face 1, edge √2, corner √3, times 10⁴ (rounded down).
    const COSTS: [u32; 4] = [0, 10_000, 14_142, 17_320];

    /// The peer's voxel grid: a copy with a blocked border one voxel thick, so successors
    /// need no bounds checks; nodes are `u32` indices into it.
    struct PeerGrid3 {
        dims: [usize; 3],
        free: Vec<bool>,
    }

    impl PeerGrid3 {
        fn new(grid: &Grid3) -> PeerGrid3 {
            let [x, y, z] = grid.dims().map(|d| d as usize + 2);
            let mut free = vec![false; x * y * z];
            let [gx, gy, gz] = grid.dims();
            for k in 0..gz {
                for j in 0..gy {
                    for i in 0..gx {
                        let c = Cell3 { x: i, y: j, z: k };
                        free[((k as usize + 1) * y + j as usize + 1) * x + i as usize + 1] = !grid.is_blocked(c);
                    }
                }
            }
            PeerGrid3 { dims: [x, y, z], free }
        }

        fn node(&self, c: Cell3) -> u32 {
            (((c.z as usize + 1) * self.dims[1] + c.y as usize + 1) * self.dims[0] + c.x as usize + 1) as u32
        }

        fn coords(&self, n: u32) -> [i64; 3] {
            let n = n as usize;
            let (x, yz) = (n % self.dims[0], n / self.dims[0]);
            [x as i64, (yz % self.dims[1]) as i64, (yz / self.dims[1]) as i64]
        }

        /// The peer's A*: 26 neighbours, a move legal when every voxel of its bounding box is
        /// free (the Moving AI voxel rule), the exact integer 3D octile heuristic. Returns the
        /// exact length of the path found (recomputed from its steps) and the expansions.
        fn astar(&self, s: Cell3, t: Cell3) -> Option<(f64, usize)> {
            let (sx, sxy) = (self.dims[0] as i64, (self.dims[0] * self.dims[1]) as i64);
            let free = &self.free;
            let goal = self.node(t);
            let gc = self.coords(goal);
            let mut expansions = 0usize;
            let successors = |&n: &u32| {
                expansions += 1;
                let n = i64::from(n);
                let f = |i: i64| free[i as usize];
                let mut out = [(0u32, 0u32); 26];
                let mut k = 0;
                for dz in -1..=1i64 {
                    for dy in -1..=1i64 {
                        for dx in -1..=1i64 {
                            if (dx, dy, dz) == (0, 0, 0) {
                                continue;
                            }
                            // Every voxel of the move's bounding box: the sub-offsets of (dx, dy, dz).
                            let ok = (0..8).all(|b: i64| {
                                let (ex, ey, ez) = (dx * (b & 1), dy * ((b >> 1) & 1), dz * ((b >> 2) & 1));
                                f(n + ex + ey * sx + ez * sxy)
                            });
                            if ok {
                                let m = (n + dx + dy * sx + dz * sxy) as u32;
                                out[k] = (m, COSTS[(dx.abs() + dy.abs() + dz.abs()) as usize]);
                                k += 1;
                            }
                        }
                    }
                }
                out.into_iter().take(k)
            };
            let heuristic = |&n: &u32| {
                let c = self.coords(n);
                let mut d = [0u32; 3];
                for a in 0..3 {
                    d[a] = (c[a] - gc[a]).unsigned_abs() as u32;
                }
                d.sort_unstable();
                COSTS[3] * d[0] + COSTS[2] * (d[1] - d[0]) + COSTS[1] * (d[2] - d[1])
            };
            let (path, _) = pathfinding::directed::astar::astar(&self.node(s), successors, heuristic, |&n| n == goal)?;
            let cost: f64 = path
                .windows(2)
                .map(|w| {
                    let (a, b) = (self.coords(w[0]), self.coords(w[1]));
                    let axes = (0..3).filter(|&i| a[i] != b[i]).count();
                    [0.0, 1.0, std::f64::consts::SQRT_2, 3f64.sqrt()][axes]
                })
                .sum();
            Some((cost, expansions + 1))
        }
    }

    /// Every `*.3dmap` under `dir` with a `*.3dmap.3dscen` next to it, sorted.
    fn find(dir: &Path) -> Result<Vec<PathBuf>> {
        let mut out = Vec::new();
        for entry in std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
            let path = entry?.path();
            if path.extension().is_some_and(|e| e == "3dmap") && path.with_extension("3dmap.3dscen").is_file() {
                out.push(path);
            }
        }
        out.sort();
        Ok(out)
    }

    /// One query: the cost found and the nodes expanded.
    fn query(
        planner: Planner,
        grid: &Grid3,
        peer: &PeerGrid3,
        row: &Scen3Row,
        state: &mut SearchState,
    ) -> Result<(Option<f64>, usize)> {
        let algorithm = match planner {
            Planner::Peer => return Ok(peer.astar(row.start, row.goal).map_or((None, 0), |(c, e)| (Some(c), e))),
            Planner::Dijkstra => Algorithm::Dijkstra,
            _ => Algorithm::Astar,
        };
        let params = GridSearchParams::default();
        let (path, stats) =
            search_grid3(grid, Movement3::TWENTY_SIX, row.start, &[row.goal], algorithm, &params, state, &mut NoTrace)?;
        Ok((path.map(|p| p.cost), stats.expanded))
    }

    /// Runs the voxel maps under `dir` (rows `0, K, 2K, ...`, best of `--rounds`); prints a
    /// table per map and the pooled one. Returns the number of mismatches against the
    /// published lengths.
    pub(super) fn run(dir: &Path, args: &super::Args) -> Result<usize> {
        let planners = [Planner::Peer, Planner::Astar, Planner::Dijkstra];
        let maps = find(dir)?;
        println!(
            "pp bench --voxel: {} maps under {}, every {} row(s), best of {} round(s), 26-connected, no cutting",
            maps.len(),
            dir.display(),
            args.voxel_every,
            args.rounds
        );
        let mut pooled: BTreeMap<Planner, Measured> = BTreeMap::new();
        let mut mismatches = 0;
        let mut state = SearchState::new();
        for map in maps {
            let grid = read_3dmap(&map)?;
            let name = map.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            if args.max_voxels < grid.n_cells() {
                println!("\n{name}: skipped, {} voxels > --max-voxels {}", grid.n_cells(), args.max_voxels);
                continue;
            }
            let scen = read_3dscen(&map.with_extension("3dmap.3dscen"))?;
            let rows: Vec<&Scen3Row> = scen.rows.iter().step_by(args.voxel_every).collect();
            let peer = PeerGrid3::new(&grid);
            let mut results: BTreeMap<Planner, Measured> = planners
                .iter()
                .map(|&p| (p, Measured { times: vec![Duration::MAX; rows.len()], ..Measured::default() }))
                .collect();
            for round in 0..args.rounds {
                for (&p, m) in &mut results {
                    for (i, row) in rows.iter().enumerate() {
                        let t0 = Instant::now();
                        let (cost, expanded) = query(p, &grid, &peer, row, &mut state)?;
                        m.times[i] = m.times[i].min(t0.elapsed());
                        if round == 0 {
                            m.per_query.push(expanded);
                            // The peer's integer costs round √2 and √3 down, so it may pick
                            // a path a hair longer than optimal: checked for pp only.
                            if p != Planner::Peer && !cost.is_some_and(|c| row.matches_optimal(c)) {
                                m.mismatches += 1;
                                eprintln!(
                                    "{name} line {}: {} found {cost:?}, optimal {}",
                                    row.line,
                                    p.name(),
                                    row.optimal
                                );
                            }
                        }
                    }
                }
            }
            let [x, y, z] = grid.dims();
            println!("\n{name} ({x}x{y}x{z}, {} queries)", rows.len());
            print_table(&results, &planners);
            for (p, m) in results {
                mismatches += m.mismatches;
                let t = pooled.entry(p).or_default();
                t.times.extend(m.times);
                t.per_query.extend(m.per_query);
                t.mismatches += m.mismatches;
            }
        }
        println!("\nall voxel maps");
        print_table(&pooled, &planners);
        Ok(mismatches)
    }
}
