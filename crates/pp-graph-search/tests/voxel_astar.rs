//! The voxel fast path (`voxel_astar`, `voxel_dijkstra`, and `search_grid3`, which runs them)
//! against the generic searches on a `GridGraph3`: the same costs and reachability, valid
//! paths, every movement model, with and without cost layers; against a plain A* written here
//! with the same fixed-point costs and tie order, which relaxes every move: the same
//! expansions in the same order (so the moves the fast path skips never mattered).
//!
//! Case count: `PROPTEST_CASES` when set, else 64.

use pp_graph_search::{
    Algorithm, GridGraph3, GridSearchParams, NoTrace, RecordTrace, SearchState, VoxelAstarMap, VoxelSearchState,
    dijkstra, search_grid3, voxel_astar, voxel_dijkstra,
};
use pp_grid::{Cell3, Connectivity3, Grid3, Movement3};
use proptest::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(64)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

const MOVEMENTS: [Movement3; 6] = [
    Movement3::SIX,
    Movement3::EIGHTEEN,
    Movement3::TWENTY_SIX,
    Movement3 { connectivity: Connectivity3::Six, corner_cutting: true },
    Movement3 { connectivity: Connectivity3::Eighteen, corner_cutting: true },
    Movement3 { connectivity: Connectivity3::TwentySix, corner_cutting: true },
];

#[derive(Debug, Clone)]
struct Case {
    grid: Grid3,
    movement: Movement3,
    queries: Vec<(Cell3, Cell3)>,
}

prop_compose! {
    fn case()(x in 1u32..=8, y in 1u32..=8, z in 1u32..=6, density in 0.0f64..0.5, with_costs in any::<bool>(),
              movement in 0usize..6)
             (bits in proptest::collection::vec(0.0f64..1.0, (x * y * z) as usize),
              costs in proptest::collection::vec(1u8..=9, (x * y * z) as usize),
              picks in proptest::collection::vec((0..x, 0..y, 0..z, 0..x, 0..y, 0..z), 1..5),
              x in Just(x), y in Just(y), z in Just(z), density in Just(density), with_costs in Just(with_costs),
              movement in Just(movement)) -> Case {
        let mut grid = Grid3::new(x, y, z).unwrap();
        for (i, &b) in bits.iter().enumerate() {
            grid.set_blocked_index(i, b < density);
            if with_costs {
                grid.set_cost(grid.cell(i), costs[i]).unwrap();
            }
        }
        let queries: Vec<(Cell3, Cell3)> =
            picks.iter().map(|&(a, b, c, d, e, f)| (Cell3::new(a, b, c), Cell3::new(d, e, f))).collect();
        for &(s, t) in &queries {
            grid.set_blocked(s, false);
            grid.set_blocked(t, false);
        }
        Case { grid, movement: MOVEMENTS[movement], queries }
    }
}

/// Every step of `cells` is legal under `movement` (checked by `Grid3::can_step`, not by the
/// searches), the path runs from `s` to `t`, and the recomputed cost equals `cost`.
fn check_path(
    grid: &Grid3,
    movement: Movement3,
    cells: &[Cell3],
    s: Cell3,
    t: Cell3,
    cost: f64,
) -> Result<(), TestCaseError> {
    prop_assert_eq!(cells.first(), Some(&s));
    prop_assert_eq!(cells.last(), Some(&t));
    let mut sum = 0.0;
    for w in cells.windows(2) {
        let d = [w[1].x as i32 - w[0].x as i32, w[1].y as i32 - w[0].y as i32, w[1].z as i32 - w[0].z as i32];
        prop_assert!(grid.can_step(w[0], d[0], d[1], d[2], movement), "illegal step {} -> {}", w[0], w[1]);
        let len = [0.0, 1.0, std::f64::consts::SQRT_2, pp_grid::SQRT_3][d.iter().filter(|&&c| c != 0).count()];
        sum += len * f64::from(grid.cost(w[1]));
    }
    prop_assert!(close(sum, cost), "path sums to {sum}, reported {cost}");
    Ok(())
}

/// Plain A* (Dijkstra when `heuristic` is false) in the fast path's fixed point, from its
/// documented rules only: face step `2^k`, edge `round(√2 · 2^k)`, corner `round(√3 · 2^k)`,
/// times the entered voxel's multiplier, `k = min(32, 49 − bits(2 · padded voxels · max
/// multiplier))`; 3D octile (Manhattan when 6-connected) heuristic times the least
/// multiplier; pops by smaller f, then larger g, then larger voxel index; every legal move
/// relaxed on every expansion, only strict improvements count. Returns the expansion order.
fn plain_expansions(grid: &Grid3, movement: Movement3, s: Cell3, t: Cell3, heuristic: bool) -> Vec<usize> {
    let [x, y, z] = grid.dims().map(|d| d as usize);
    let n = x * y * z;
    let max_cost =
        (0..n).filter(|&i| !grid.is_blocked_index(i)).map(|i| u64::from(grid.cost_index(i))).max().unwrap_or(1);
    let min_cost = (0..n).map(|i| u64::from(grid.cost_index(i))).min().unwrap_or(1);
    let bound = 2 * ((x + 2) * (y + 2) * (z + 2)) as u128 * u128::from(max_cost);
    let k = 32.min(49u32.saturating_sub(128 - bound.leading_zeros()));
    let unit = 1u64 << k;
    let lens = [
        0,
        unit,
        (std::f64::consts::SQRT_2 * unit as f64).round() as u64,
        (pp_grid::SQRT_3 * unit as f64).round() as u64,
    ];
    let six = movement.connectivity == Connectivity3::Six;
    let h_of = |c: Cell3| -> u64 {
        if !heuristic {
            return 0;
        }
        let mut d = [c.x.abs_diff(t.x), c.y.abs_diff(t.y), c.z.abs_diff(t.z)].map(u64::from);
        d.sort_unstable();
        min_cost
            * if six {
                (d[0] + d[1] + d[2]) * lens[1]
            } else {
                d[0] * lens[3] + (d[1] - d[0]) * lens[2] + (d[2] - d[1]) * lens[1]
            }
    };
    let mut g = vec![u64::MAX; n];
    let mut closed = vec![false; n];
    let mut open = BinaryHeap::new();
    let (si, ti) = (grid.index(s), grid.index(t));
    g[si] = 0;
    open.push((Reverse(h_of(s)), 0u64, si));
    let mut expanded = Vec::new();
    while let Some((_, gu, u)) = open.pop() {
        if closed[u] || gu != g[u] {
            continue;
        }
        closed[u] = true;
        expanded.push(u);
        if u == ti {
            break;
        }
        let c = grid.cell(u);
        for &(dx, dy, dz, _) in movement.steps() {
            if !grid.can_step(c, dx, dy, dz, movement) {
                continue;
            }
            let vc = Cell3::new((c.x as i32 + dx) as u32, (c.y as i32 + dy) as u32, (c.z as i32 + dz) as u32);
            let v = grid.index(vc);
            let order = usize::from(dx != 0) + usize::from(dy != 0) + usize::from(dz != 0);
            let gv = gu + lens[order] * u64::from(grid.cost_index(v));
            if !closed[v] && gv < g[v] {
                g[v] = gv;
                open.push((Reverse(gv + h_of(vc)), gv, v));
            }
        }
    }
    expanded
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// Costs equal the generic Dijkstra's on a `GridGraph3`, no path exactly when it finds
    /// none, paths are legal step by step, and the expansions are plain A*'s in order.
    #[test]
    fn fast_path_matches_generic_dijkstra(case in case()) {
        let Case { grid, movement, queries } = case;
        let map = VoxelAstarMap::new(&grid, movement).unwrap();
        let graph = GridGraph3::new(&grid, movement);
        let mut fast = VoxelSearchState::new();
        let mut generic = SearchState::new();
        let mut via_search = SearchState::new();
        for (s, t) in queries {
            let (want, _) = dijkstra(&graph, grid.index(s), &grid.index(t), &mut generic, &mut NoTrace);
            for heuristic in [true, false] {
                let mut trace = RecordTrace::default();
                let (got, stats) = if heuristic {
                    voxel_astar(&map, s, t, &mut fast, &mut trace).unwrap()
                } else {
                    voxel_dijkstra(&map, s, t, &mut fast, &mut trace).unwrap()
                };
                prop_assert_eq!(got.is_some(), want.is_some(), "{} -> {} reachability", s, t);
                prop_assert_eq!(&trace.expanded, &plain_expansions(&grid, movement, s, t, heuristic));
                prop_assert_eq!(stats.expanded, trace.expanded.len());
                let algorithm = if heuristic { Algorithm::Astar } else { Algorithm::Dijkstra };
                let (routed, _) = search_grid3(&grid, movement, s, &[t], algorithm, &GridSearchParams::default(),
                    &mut via_search, &mut NoTrace).unwrap();
                prop_assert_eq!(&routed, &got);
                if let (Some(got), Some(want)) = (got, &want) {
                    prop_assert!(close(got.cost, want.cost), "{} -> {}: {} against {}", s, t, got.cost, want.cost);
                    let cells = graph.path_cells(&got);
                    check_path(&grid, movement, &cells, s, t, got.cost)?;
                    prop_assert_eq!(stats.path_nodes, cells.len());
                }
            }
        }
    }
}

/// Start or goal outside or blocked: the typed errors of the generic search, in its order.
#[test]
fn bad_endpoints_are_typed_errors() {
    let mut grid = Grid3::new(3, 3, 3).unwrap();
    grid.set_blocked(Cell3::new(1, 1, 1), true);
    let map = VoxelAstarMap::new(&grid, Movement3::TWENTY_SIX).unwrap();
    let graph = GridGraph3::new(&grid, Movement3::TWENTY_SIX);
    let mut state = VoxelSearchState::new();
    for (s, t) in [
        (Cell3::new(1, 1, 1), Cell3::new(0, 0, 0)),
        (Cell3::new(0, 0, 0), Cell3::new(1, 1, 1)),
        (Cell3::new(3, 0, 0), Cell3::new(0, 0, 0)),
        (Cell3::new(0, 0, 0), Cell3::new(0, 0, 9)),
    ] {
        let err = voxel_astar(&map, s, t, &mut state, &mut NoTrace).unwrap_err();
        let want = graph.free_node("start", s).and_then(|_| graph.free_node("goal", t)).unwrap_err();
        assert_eq!(err, want);
    }
}
