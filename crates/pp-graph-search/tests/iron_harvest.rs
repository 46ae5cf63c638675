//! Conformance: the visibility graph searched with A* reproduces the Euclidean optimal costs
//! of the Iron Harvest navigation-mesh benchmark (`../shared/iron-harvest-mesh`, 2,000
//! problems) within 1e-6 relative. Every row is checked (about 2-5 s in the test profile).
//! Skipped with a message when the data directory is absent.

use std::path::Path;

use pp_geometry::{NavMesh, VisibilityGraph, read_mesh_scenarios};
use pp_graph_search::SearchState;
use pp_graph_search::visibility_graph::visibility_graph_query;

#[test]
fn iron_harvest_optimal_costs() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/iron-harvest-mesh");
    let mesh_path = dir.join("scene_mp_2p_01.mesh");
    if !mesh_path.exists() {
        eprintln!("skipping: {} not found", mesh_path.display());
        return;
    }
    let mesh = NavMesh::read(&mesh_path).unwrap();
    let scens = read_mesh_scenarios(dir.join("scene_mp_2p_01.mesh.scen")).unwrap();
    assert_eq!(scens.len(), 2000);
    let mut graph = VisibilityGraph::from_navmesh(&mesh);
    let mut state = SearchState::new();
    let mut worst = 0.0f64;
    for (row, sc) in scens.iter().enumerate() {
        let (path, _) = visibility_graph_query(&mut graph, sc.start, sc.goal, &mut state);
        let path = path.unwrap_or_else(|| panic!("row {row}: no path for a co-feasible instance {sc:?}"));
        let rel = (path.cost - sc.optimal_cost).abs() / sc.optimal_cost.max(1e-12);
        assert!(rel <= 1e-6, "row {row} {sc:?}: cost {} vs reference {}", path.cost, sc.optimal_cost);
        // The path is a chain of visible segments from start to goal whose lengths add up.
        assert_eq!((path.points[0], *path.points.last().unwrap()), (sc.start, sc.goal));
        let sum: f64 =
            path.points.windows(2).map(|e| ((e[1][0] - e[0][0]).powi(2) + (e[1][1] - e[0][1]).powi(2)).sqrt()).sum();
        assert!((sum - path.cost).abs() <= 1e-9 * path.cost.max(1.0));
        worst = worst.max(rel);
    }
    eprintln!("iron harvest: 2000 rows, worst relative error {worst:e}");
}
