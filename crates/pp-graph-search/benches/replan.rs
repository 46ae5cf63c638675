//! Divan benchmark of D* Lite against repeated A* over the same sense–walk–replan walks on
//! Moving AI game maps (30% of the obstacles unknown, 5-cell sensor radius; skipped with a
//! message when `../shared/movingai` is absent).
//!
//! `cargo bench -p pp-graph-search --bench replan`. For every 100th scenario row of a map the
//! walk of D* Lite is simulated once ([`simulate`] with its default policy) and recorded; one
//! iteration then replays the planning of every walk of the map:
//!
//! ```text
//! dstar_lite:          new planner, compute_path; per step set_start, update_cells(sensed),
//!                      compute_path where the walk replanned (exactly the calls simulate made)
//! astar_same_walk:     the same belief updates, A* from scratch at the same plan points
//! ```
//!
//! Before the timings it prints, per map and in total, the nodes both expand over the same
//! walks and their ratio (issue 5's target: repeated A* expands at least 5 times more in total;
//! `cargo xtask replan --maps DIR` gives the full survey). The believed maps come from a
//! SplitMix64 stream seeded per map, not from xtask's ChaCha8, so the walks differ from
//! xtask's.

use divan::{Bencher, black_box};
use pp_graph_search::dynamic::{
    CellChange, DStarLite, DynamicGrid2, Replanner, SimulationConfig, WalkRecord, hide_obstacles, simulate,
};
use pp_graph_search::{GridGraph2, GridHeuristic, NoTrace, Octile, SearchState, astar};
use pp_grid::{Cell2, Grid2, Movement2};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

/// Game maps of three families: Dragon Age: Origins (two), Baldur's Gate II, StarCraft.
const MAPS: &[&str] = &["dao/den520d", "dao/brc202d", "bg512/AR0011SR", "sc1/AcrosstheCape"];

/// Every `EVERY`th scenario row is walked.
const EVERY: usize = 100;

fn maps_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/movingai")
}

/// One recorded walk: the robot's believed map before its first plan, the goal, the record.
struct Walk {
    believed: Grid2,
    goal: Cell2,
    record: WalkRecord,
}

struct Loaded {
    walks: Vec<Walk>,
}

/// SplitMix64: a tiny seeded `u64` stream for [`hide_obstacles`].
fn splitmix(seed: u64) -> impl FnMut() -> u64 {
    let mut x = seed;
    move || {
        x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

fn load(name: &'static str) -> &'static Loaded {
    static CACHE: OnceLock<Mutex<HashMap<&'static str, &'static Loaded>>> = OnceLock::new();
    let mut cache = CACHE.get_or_init(Default::default).lock().expect("bench cache");
    cache.entry(name).or_insert_with(|| {
        let base = maps_dir().join(name);
        let truth = pp_grid::movingai::read_map(&base.with_extension("map")).expect("map");
        let scen = pp_grid::movingai::read_scen(&base.with_extension("map.scen")).expect("scenario");
        let believed = hide_obstacles(&truth, 0.3, &mut splitmix(1)).expect("fraction in 0..=1");
        let config = SimulationConfig { record: true, ..SimulationConfig::default() };
        let walks = scen
            .iter()
            .step_by(EVERY)
            .map(|r| {
                let o = simulate(&truth, &believed, r.start, r.goal, Replanner::DStarLite, &config).expect("valid row");
                // What the robot believes before its first plan (as simulate builds it).
                let mut b = believed.clone();
                b.set_blocked(r.start, false);
                b.set_blocked(r.goal, false);
                let record = o.record.expect("recorded");
                apply(&mut b, &record.initial_discovered);
                Walk { believed: b, goal: r.goal, record }
            })
            .collect();
        Box::leak(Box::new(Loaded { walks }))
    })
}

fn apply(grid: &mut Grid2, changes: &[(Cell2, CellChange)]) {
    for &(c, ch) in changes {
        match ch {
            CellChange::Block => grid.set_blocked(c, true),
            CellChange::Free => grid.set_blocked(c, false),
            CellChange::Cost(v) => grid.set_cost(c, v).expect("cost 1..=255"),
        }
    }
}

/// Replays D* Lite's planning over a walk; returns the nodes expanded by the first search
/// and by the repairs.
fn replay_dstar_lite(w: &Walk) -> (usize, usize) {
    let graph = DynamicGrid2::new(w.believed.clone(), Movement2::EIGHT, Octile).expect("admissible");
    let mut p = DStarLite::new(graph, w.record.start, w.goal).expect("free start and goal");
    let first = p.compute_path().1.expanded;
    let mut expanded = 0;
    for s in &w.record.steps {
        p.set_start(s.position).expect("walked cells are free");
        if !s.discovered.is_empty() {
            p.update_cells(&s.discovered).expect("cells in the map");
        }
        if s.plan.is_some() {
            let (path, stats) = p.compute_path();
            black_box(path.map(|p| p.cost));
            expanded += stats.expanded;
        }
    }
    (first, expanded)
}

/// Replays the same walk with A* from scratch at the same plan points; returns the nodes
/// expanded.
fn replay_astar(w: &Walk, state: &mut SearchState) -> usize {
    let mut belief = w.believed.clone();
    let targets = [w.goal];
    let plan = |belief: &Grid2, at: Cell2, state: &mut SearchState| {
        let g = GridGraph2::new(belief, Movement2::EIGHT);
        let h = GridHeuristic::new(&g, Octile, &targets);
        let (path, stats) = astar(&g, belief.index(at), &belief.index(w.goal), &h, state, &mut NoTrace);
        black_box(path.map(|p| p.cost));
        stats.expanded
    };
    let mut expanded = plan(&belief, w.record.start, state);
    for s in &w.record.steps {
        apply(&mut belief, &s.discovered);
        if s.plan.is_some() {
            expanded += plan(&belief, s.position, state);
        }
    }
    expanded
}

fn main() {
    if !maps_dir().is_dir() {
        eprintln!("skipped: Moving AI maps not found at {}", maps_dir().display());
        return;
    }
    let (mut lite_total, mut astar_total) = (0usize, 0usize);
    let mut state = SearchState::new();
    println!("same walks, every {EVERY}th scenario row, 30% of obstacles unknown, sensor radius 5:");
    for &name in MAPS {
        let m = load(name);
        let (first, repairs) = m.walks.iter().map(replay_dstar_lite).fold((0, 0), |(a, b), (f, r)| (a + f, b + r));
        let lite = first + repairs;
        let astar: usize = m.walks.iter().map(|w| replay_astar(w, &mut state)).sum();
        let replans: usize = m.walks.iter().map(|w| w.record.steps.iter().filter(|s| s.plan.is_some()).count()).sum();
        println!(
            "  {name:<20} {:>3} walks {replans:>4} replans: A* {astar:>10} / D* Lite {lite:>9} \
             (first searches {first}, repairs {repairs}) expanded = {:.2}",
            m.walks.len(),
            astar as f64 / lite.max(1) as f64
        );
        lite_total += lite;
        astar_total += astar;
    }
    println!(
        "  total: A* {astar_total} / D* Lite {lite_total} expanded = {:.2} (issue 5 target: >= 5)",
        astar_total as f64 / lite_total.max(1) as f64
    );
    divan::main();
}

#[divan::bench(args = MAPS, sample_count = 10)]
fn dstar_lite(bencher: Bencher, map: &'static str) {
    let m = load(map);
    bencher.bench_local(|| m.walks.iter().map(|w| replay_dstar_lite(w).1).sum::<usize>());
}

#[divan::bench(args = MAPS, sample_count = 10)]
fn astar_same_walk(bencher: Bencher, map: &'static str) {
    let m = load(map);
    let mut state = SearchState::new();
    bencher.bench_local(|| m.walks.iter().map(|w| replay_astar(w, &mut state)).sum::<usize>());
}
