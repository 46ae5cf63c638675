//! `cargo xtask bench [--maps DIR] [--algorithm NAME]... [--every K] [--rounds R]`: times pp's
//! grid planners against the `pathfinding` crate's A* (the peer, in its fastest
//! configuration: see `peer.rs`) on the Moving AI maps, in the same run.
//!
//! Per map it prints queries, mean and median µs per query, nodes expanded per query, ns per
//! expansion, the speed ratio to the peer and to pp A*, and mismatches against the published
//! optimal lengths; then a summary per map family and the targets. Preprocessing
//! (JPS+ tables, block-JPS bit layouts) is timed separately, once per map.
//!
//! Exit status 1 when an optimal planner misses a published length (or Theta* is longer
//! than it), 0 otherwise.

use anyhow::{Context, Result, bail};
use pp_facade::grid::movingai::{ScenRow, read_map, read_scen};
use pp_facade::grid::{Grid2, Movement2};
use pp_facade::search::{
    GridAstarMap, GridGraph2, GridHeuristic, GridSearchState, JpsBlockMap, JpsPlusMap, NoTrace, Octile, SearchState,
    astar, dijkstra, grid_astar, grid_dijkstra, jps, jps_block, jps_plus, lazy_theta_star, theta_star,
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
    /// jps-block, jps-plus, theta-star, lazy-theta-star. Default: jps jps-block jps-plus. The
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
    ThetaStar,
    LazyThetaStar,
}

impl Planner {
    const NAMED: [Planner; 9] = [
        Planner::Astar,
        Planner::GridAstar,
        Planner::Dijkstra,
        Planner::GridDijkstra,
        Planner::Jps,
        Planner::JpsBlock,
        Planner::JpsPlus,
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
    if args.every == 0 || args.rounds == 0 {
        bail!("--every and --rounds must be at least 1");
    }
    let mut planners = vec![Planner::Peer, Planner::Astar, Planner::GridAstar];
    let requested: Vec<Planner> = if args.algorithms.is_empty() {
        vec![Planner::Jps, Planner::JpsBlock, Planner::JpsPlus]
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
        let family = map_file
            .strip_prefix(&args.maps)
            .ok()
            .and_then(|p| p.components().next())
            .map_or_else(String::new, |c| c.as_os_str().to_string_lossy().into_owned());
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
    let block = planners.contains(&Planner::JpsBlock).then(|| JpsBlockMap::new(&grid)).transpose()?;
    let block_ms = t0.elapsed().as_secs_f64() * 1e3;
    let t0 = Instant::now();
    let plus = planners.contains(&Planner::JpsPlus).then(|| JpsPlusMap::new(&grid)).transpose()?;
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
        "{:<18} {:>7} {:>10} {:>10} {:>11} {:>8} {:>8} {:>8} {:>10}",
        "algorithm", "queries", "mean µs", "median µs", "expanded/q", "ns/exp", "vs peer", "vs astar", "mismatches"
    );
    let peer = results.get(&Planner::Peer).map(Measured::total);
    let astar = results.get(&Planner::Astar).map(Measured::total);
    let ratio = |base: Option<Duration>, m: &Measured| {
        base.map_or(f64::NAN, |b| b.as_secs_f64() / m.total().as_secs_f64().max(1e-12))
    };
    for p in planners {
        let Some(m) = results.get(p) else { continue };
        println!(
            "{:<18} {:>7} {:>10.2} {:>10.2} {:>11.1} {:>8.1} {:>7.2}x {:>7.2}x {:>10}",
            p.name(),
            m.times.len(),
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
        for p in planners.iter().filter(|p| matches!(p, Planner::Jps | Planner::JpsBlock | Planner::JpsPlus)) {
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
