//! Divan benchmarks of pp's grid planners against the `pathfinding` crate's A* on Moving AI
//! maps (every 25th scenario row of a few maps; skipped with a message when
//! `../shared/movingai` is absent).
//!
//! `cargo bench -p pp-graph-search --bench grid`; one iteration runs the whole query sample
//! of a map, so times of different planners on one map compare directly. The peer runs
//! under the same rules (octile, no corner cutting) in its fastest configuration (see
//! `support/peer.rs`). For a table with ratios, expansions and checks against the published
//! lengths, run `cargo xtask bench`.

use divan::{Bencher, black_box};
use pp_graph_search::{
    GridAstarMap, GridGraph2, GridHeuristic, GridSearchState, JpsBlockMap, JpsPlusMap, NoTrace, NodePath, Octile,
    SearchError, SearchState, SearchStats, astar, grid_astar, jps, jps_block, jps_plus, jps2, jps2_plus,
};
use pp_grid::{Cell2, Grid2, Movement2};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

#[path = "support/peer.rs"]
mod peer;

/// Maps of three families: Dragon Age (game), city streets, Baldur's Gate.
const MAPS: &[&str] = &["dao/den520d", "dao/brc202d", "street/Berlin_0_256", "bg512/AR0011SR"];

fn maps_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/movingai")
}

/// A map with its query sample and every planner's preprocessing.
struct Loaded {
    grid: Grid2,
    queries: Vec<(Cell2, Cell2)>,
    fast: GridAstarMap,
    block: JpsBlockMap,
    plus: JpsPlusMap,
    peer: peer::PeerGrid,
}

fn load(name: &'static str) -> &'static Loaded {
    static CACHE: OnceLock<Mutex<HashMap<&'static str, &'static Loaded>>> = OnceLock::new();
    let mut cache = CACHE.get_or_init(Default::default).lock().expect("bench cache");
    cache.entry(name).or_insert_with(|| {
        let base = maps_dir().join(name);
        let grid = pp_grid::movingai::read_map(&base.with_extension("map")).expect("map");
        let scen = pp_grid::movingai::read_scen(&base.with_extension("map.scen")).expect("scenario");
        let free = |c: Cell2| !grid.is_blocked(c);
        let queries =
            scen.iter().step_by(25).filter(|r| free(r.start) && free(r.goal)).map(|r| (r.start, r.goal)).collect();
        let fast = GridAstarMap::new(&grid, Movement2::EIGHT).expect("map fits");
        let block = JpsBlockMap::new(&grid).expect("unit-cost map");
        let plus = JpsPlusMap::new(&grid).expect("unit-cost map");
        let w = grid.width() as usize;
        let peer =
            peer::PeerGrid::new(grid.width(), grid.height(), |x, y| grid.is_blocked_index(y as usize * w + x as usize));
        Box::leak(Box::new(Loaded { grid, queries, fast, block, plus, peer }))
    })
}

fn main() {
    if !maps_dir().is_dir() {
        eprintln!("skipped: Moving AI maps not found at {}", maps_dir().display());
        return;
    }
    divan::main();
}

#[divan::bench(args = MAPS)]
fn pathfinding_astar(bencher: Bencher, map: &'static str) {
    let m = load(map);
    bencher.bench_local(|| {
        for &(s, t) in &m.queries {
            black_box(m.peer.astar((s.x, s.y), (t.x, t.y)).map(|r| (r.cost, r.expanded)));
        }
    });
}

#[divan::bench(args = MAPS)]
fn pp_astar(bencher: Bencher, map: &'static str) {
    let m = load(map);
    let graph = GridGraph2::new(&m.grid, Movement2::EIGHT);
    let mut state = SearchState::with_capacity(m.grid.n_cells());
    bencher.bench_local(|| {
        for &(s, t) in &m.queries {
            let h = GridHeuristic::new(&graph, Octile, std::slice::from_ref(&t));
            black_box(astar(&graph, m.grid.index(s), &m.grid.index(t), &h, &mut state, &mut NoTrace).0.map(|p| p.cost));
        }
    });
}

/// pp's grid fast path: what `search_grid2` runs for `astar`.
#[divan::bench(args = MAPS)]
fn pp_grid_astar(bencher: Bencher, map: &'static str) {
    let m = load(map);
    let mut state = GridSearchState::new();
    bencher.bench_local(|| {
        for &(s, t) in &m.queries {
            black_box(grid_astar(&m.fast, s, t, &mut state, &mut NoTrace).expect("valid query").0.map(|p| p.cost));
        }
    });
}

/// One JPS form over the map's query sample per iteration (a fresh `SearchState` per map).
fn bench_jps(
    bencher: Bencher,
    map: &'static str,
    search: impl Fn(&Loaded, Cell2, Cell2, &mut SearchState) -> Result<(Option<NodePath>, SearchStats), SearchError>,
) {
    let m = load(map);
    let mut state = SearchState::with_capacity(m.grid.n_cells());
    bencher.bench_local(|| {
        for &(s, t) in &m.queries {
            black_box(search(m, s, t, &mut state).expect("valid query").0.map(|p| p.cost));
        }
    });
}

#[divan::bench(args = MAPS)]
fn pp_jps(bencher: Bencher, map: &'static str) {
    bench_jps(bencher, map, |m, s, t, state| jps(&m.grid, s, t, state, &mut NoTrace));
}

#[divan::bench(args = MAPS)]
fn pp_jps_block(bencher: Bencher, map: &'static str) {
    bench_jps(bencher, map, |m, s, t, state| jps_block(&m.block, s, t, state, &mut NoTrace));
}

#[divan::bench(args = MAPS)]
fn pp_jps_plus(bencher: Bencher, map: &'static str) {
    bench_jps(bencher, map, |m, s, t, state| jps_plus(&m.plus, s, t, state, &mut NoTrace));
}

/// JPS (B+P): block JPS with intermediate-node pruning, pp's fastest online planner.
#[divan::bench(args = MAPS)]
fn pp_jps2(bencher: Bencher, map: &'static str) {
    bench_jps(bencher, map, |m, s, t, state| jps2(&m.block, s, t, state, &mut NoTrace));
}

/// JPS+ (P): the pruned search over precomputed jump distances, pp's fastest on game maps.
#[divan::bench(args = MAPS)]
fn pp_jps2_plus(bencher: Bencher, map: &'static str) {
    bench_jps(bencher, map, |m, s, t, state| jps2_plus(&m.plus, s, t, state, &mut NoTrace));
}
