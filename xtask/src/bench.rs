//! `cargo xtask bench [--maps DIR] [--algorithm NAME]... [--every K] [--rounds R]`: times pp's
//! grid planners against the `pathfinding` crate's A* (the peer, in its fastest
//! configuration: see `peer.rs` and `peer3.rs` in pp-graph-search's `benches/support/`) on
//! the Moving AI maps, in the same run. The timing harness is `pp_cli::bench`; this module
//! parses flags and prints.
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

use anyhow::{Result, bail};
use pp_cli::bench::{
    BenchMap, BenchPlanner as Planner, BenchStates, GridPeer, Measured, VoxelPeer, accepts_2d, find_maps,
    find_voxel_maps, runnable_rows, time_rounds, voxel_query,
};
use pp_facade::grid::movingai::{read_map, read_scen};
use pp_facade::grid::voxel::{Scen3Row, read_3dmap, read_3dscen};
use pp_facade::grid::{Cell2, Cell3};
use pp_facade::search::{GridSearchState, SearchState};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

/// The peers, shared with the divan benches: the `pathfinding` crate's A* on 2D and voxel grids.
#[path = "../../crates/pp-graph-search/benches/support/peer.rs"]
mod peer;
#[path = "../../crates/pp-graph-search/benches/support/peer3.rs"]
mod peer3;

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
        let mismatches = voxel(dir, args)?;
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
    let mut state = BenchStates::default();
    for map_file in &maps {
        let results = bench_map(&args.maps, map_file, &planners, args, &mut state)?;
        // The family is the map's folder (dao, street, ...), also when --maps names it.
        let family =
            map_file.parent().and_then(Path::file_name).map_or_else(String::new, |c| c.to_string_lossy().into_owned());
        let totals = families.entry(family).or_default();
        for (p, m) in results {
            any_mismatch |= 0 < m.mismatches;
            totals.entry(p).or_default().absorb(&m);
        }
    }
    print_summary(&families, &planners);
    Ok(if any_mismatch { ExitCode::from(1) } else { ExitCode::SUCCESS })
}

/// Times `planners` on one map (rows every `--every`, best of `--rounds`) and prints its table.
fn bench_map(
    root: &Path,
    map_file: &Path,
    planners: &[Planner],
    args: &Args,
    states: &mut BenchStates,
) -> Result<BTreeMap<Planner, Measured>> {
    let grid = read_map(map_file)?;
    let scen = read_scen(&map_file.with_extension("map.scen"))?;
    let rows = runnable_rows(&grid, &scen, args.every);
    let peer: Option<GridPeer> = planners.contains(&Planner::Peer).then(|| {
        let p = peer::PeerGrid::new(grid.width(), grid.height(), |x, y| grid.is_blocked(Cell2::new(x, y)));
        Box::new(move |s: Cell2, t: Cell2| p.astar((s.x, s.y), (t.x, t.y)).map(|r| (r.cost, r.expanded))) as GridPeer
    });
    let map = BenchMap::new(grid, planners, peer)?;
    let name = map_file.strip_prefix(root).unwrap_or(map_file).display().to_string();
    let results = time_rounds(
        planners,
        &rows,
        args.rounds,
        |p, row| map.query(p, row.start, row.goal, states),
        |p, row, cost, earlier| {
            let ok = accepts_2d(p, row, cost);
            if !ok && earlier < 3 {
                eprintln!("{name} line {}: {} found {cost:?}, optimal {}", row.line, p.name(), row.optimal);
            }
            ok
        },
    )?;
    let prep = map.prep;
    println!(
        "\n{name} ({}x{}, {} queries; prep: grid-astar {:.2} ms, block {:.2} ms, jps+ {:.2} ms)",
        map.grid.width(),
        map.grid.height(),
        rows.len(),
        prep.grid_astar_ms,
        prep.block_ms,
        prep.plus_ms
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
                out.absorb(m);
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
/// them against the peer on the same 26-connected moves, rows every `--voxel-every`, best of
/// `--rounds`; a table per map and the pooled one. Returns the mismatches of pp's planners.
fn voxel(dir: &Path, args: &Args) -> Result<usize> {
    let planners = [Planner::Peer, Planner::Astar, Planner::Dijkstra];
    let maps = find_voxel_maps(dir)?;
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
        let p = peer3::PeerGrid3::new(grid.dims(), |x, y, z| grid.is_blocked(Cell3 { x, y, z }));
        let peer: VoxelPeer =
            Box::new(move |s: Cell3, t: Cell3| p.astar((s.x, s.y, s.z), (t.x, t.y, t.z)).map(|r| (r.cost, r.expanded)));
        let results = time_rounds(
            &planners,
            &rows,
            args.rounds,
            |p, row| voxel_query(p, &grid, &peer, row, &mut state),
            |p, row, cost, _| {
                // The peer's integer costs round √2 and √3 down: checked for pp only.
                let ok = p == Planner::Peer || cost.is_some_and(|c| row.matches_optimal(c));
                if !ok {
                    eprintln!("{name} line {}: {} found {cost:?}, optimal {}", row.line, p.name(), row.optimal);
                }
                ok
            },
        )?;
        let [x, y, z] = grid.dims();
        println!("\n{name} ({x}x{y}x{z}, {} queries)", rows.len());
        print_table(&results, &planners);
        for (p, m) in results {
            mismatches += m.mismatches;
            pooled.entry(p).or_default().absorb(&m);
        }
    }
    println!("\nall voxel maps");
    print_table(&pooled, &planners);
    Ok(mismatches)
}
