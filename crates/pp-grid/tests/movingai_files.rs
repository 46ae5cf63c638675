//! Moving AI readers on fixture files: CRLF without a final newline, mixed scenario
//! separators, and the error messages a user sees for broken files.

use pp_grid::movingai::{
    Terrain, check_scen_row, map_name_matches, read_map, read_map_terrain, read_map_with_limits, read_scen, write_map,
    write_map_file,
};
use pp_grid::{Cell2, Grid2, GridError, GridLimits, Movement2};
use std::collections::BinaryHeap;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

/// Plain Dijkstra over `for_each_neighbor` (an oracle for the fixture's optimal lengths).
fn dijkstra(grid: &Grid2, start: Cell2, goal: Cell2) -> Option<f64> {
    #[derive(PartialEq)]
    struct Item(f64, usize);
    impl Eq for Item {}
    impl PartialOrd for Item {
        fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Item {
        fn cmp(&self, o: &Self) -> std::cmp::Ordering {
            o.0.total_cmp(&self.0)
        }
    }
    let mut dist = vec![f64::INFINITY; grid.n_cells()];
    let mut heap = BinaryHeap::new();
    dist[grid.index(start)] = 0.0;
    heap.push(Item(0.0, grid.index(start)));
    while let Some(Item(d, i)) = heap.pop() {
        if i == grid.index(goal) {
            return Some(d);
        }
        if dist[i] < d {
            continue;
        }
        grid.for_each_neighbor(i, Movement2::EIGHT, |j, c| {
            if d + c < dist[j] {
                dist[j] = d + c;
                heap.push(Item(d + c, j));
            }
        });
    }
    None
}

#[test]
fn crlf_fixture_and_its_scenarios() {
    let map_path = data("crlf_tiny.map");
    let grid = read_map(&map_path).unwrap();
    assert_eq!((grid.width(), grid.height(), grid.n_blocked()), (6, 4, 5));
    let terrain = read_map_terrain(&map_path, GridLimits::DEFAULT).unwrap();
    assert_eq!(terrain.terrain(Cell2::new(0, 3)), Terrain::Grass);
    assert_eq!(terrain.terrain(Cell2::new(1, 3)), Terrain::Swamp);
    assert_eq!(terrain.to_grid(), grid);
    let scen_path = data("crlf_tiny.map.scen");
    let rows = read_scen(&scen_path).unwrap();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows.iter().map(|r| r.line).collect::<Vec<_>>(), [2, 3, 4]);
    for row in &rows {
        assert!(map_name_matches(&row.map, &map_path));
        check_scen_row(row, &scen_path, &grid).unwrap();
        let cost = dijkstra(&grid, row.start, row.goal).unwrap();
        assert!(row.matches_optimal(cost), "line {}: {cost} vs {}", row.line, row.optimal);
    }
}

#[test]
fn write_then_read_round_trips() {
    let grid = read_map(&data("crlf_tiny.map")).unwrap();
    let path = std::env::temp_dir().join(format!("pp_grid_roundtrip_{}.map", std::process::id()));
    write_map_file(&grid, &path).unwrap();
    assert_eq!(read_map(&path).unwrap(), grid);
    assert_eq!(std::fs::read_to_string(&path).unwrap(), write_map(&grid));
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn error_messages_name_file_line_and_expectation() {
    let msg = |name: &str| read_map(&data(name)).unwrap_err().to_string();
    let d = data("");
    let d = d.display();
    assert_eq!(msg("badheader.map"), format!("{d}badheader.map:3: expected a positive integer width, found \"three\""));
    assert_eq!(msg("ragged.map"), format!("{d}ragged.map:6: row has 2 cells, expected 3 (the header's width)"));
    assert_eq!(
        msg("badchar.map"),
        format!("{d}badchar.map:6: unexpected character 'x' at column 2 (expected one of . G S @ O T W)")
    );
}

#[test]
fn too_large_header_is_refused_before_allocation() {
    // 10¹⁰ cells: far past any limit; a tiny limit refuses even the fixture.
    let e = read_map(&data("huge.map")).unwrap_err();
    assert!(
        matches!(&e, GridError::LimitExceeded { file, limit, field: "max_cells", .. }
            if file == &data("huge.map") && *limit == GridLimits::DEFAULT.max_cells),
        "{e:?}"
    );
    let e = read_map_with_limits(&data("crlf_tiny.map"), GridLimits { max_cells: 23, ..pp_grid::GridLimits::DEFAULT })
        .unwrap_err();
    assert!(
        e.to_string()
            .ends_with("crlf_tiny.map:4: a 6×4 grid has 24 cells, above the limit of 23 (GridLimits::max_cells)"),
        "{e}"
    );
    assert!(
        read_map_with_limits(&data("crlf_tiny.map"), GridLimits { max_cells: 24, ..pp_grid::GridLimits::DEFAULT })
            .is_ok()
    );
}

#[test]
fn unreadable_files_are_io_errors() {
    let missing = data("does_not_exist.map");
    let e = read_map(&missing).unwrap_err();
    assert!(matches!(&e, GridError::Io { file, .. } if file == &missing), "{e:?}");
    assert!(e.to_string().starts_with(&format!("{}: ", missing.display())));
    // A directory cannot be read as a file either.
    assert!(matches!(read_scen(&data("")), Err(GridError::Io { .. })));
    // Invalid UTF-8 is a parse error with the line of the bad byte.
    let path = std::env::temp_dir().join(format!("pp_grid_binary_{}.map", std::process::id()));
    std::fs::write(&path, b"type octile\nheight 1\n\xff\xfe\n").unwrap();
    let e = read_map(&path).unwrap_err();
    assert_eq!(e.to_string(), format!("{}:3: expected UTF-8 text, found an invalid byte sequence", path.display()));
    std::fs::remove_file(&path).unwrap();
}
