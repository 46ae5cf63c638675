//! insta snapshots of every algorithm on small fixture maps: the path drawn on the map,
//! its cost and the search statistics. Deterministic (ties broken by g, then node index).

use pp_graph_search::{Algorithm, GridGraph2, GridSearchParams, NoTrace, SearchState, search_grid2};
use pp_grid::{Cell2, Grid2, Movement2};

fn fixture(name: &str) -> (Grid2, String) {
    let path = format!("{}/tests/fixtures/{name}.txt", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    (Grid2::from_ascii(&text).unwrap(), text)
}

fn marker(text: &str, ch: char) -> Cell2 {
    for (y, row) in text.lines().enumerate() {
        if let Some(x) = row.chars().position(|c| c == ch) {
            return Cell2::new(x as u32, y as u32);
        }
    }
    panic!("fixture has no {ch:?}");
}

fn render(name: &str, movement: Movement2) -> String {
    let (grid, text) = fixture(name);
    let (start, goal) = (marker(&text, 'S'), marker(&text, 'G'));
    let mut state = SearchState::new();
    let mut out = String::new();
    for algorithm in Algorithm::ALL {
        let (path, stats) = search_grid2(
            &grid,
            movement,
            start,
            &[goal],
            algorithm,
            &GridSearchParams::default(),
            &mut state,
            &mut NoTrace,
        )
        .unwrap();
        out.push_str(&format!("== {algorithm}\n"));
        match &path {
            Some(p) => {
                let cells = GridGraph2::new(&grid, movement).path_cells(p);
                let mut rows: Vec<Vec<char>> = text.lines().map(|r| r.chars().collect()).collect();
                for c in &cells[1..cells.len() - 1] {
                    rows[c.y as usize][c.x as usize] = '*';
                }
                for r in rows {
                    out.push_str(&r.into_iter().collect::<String>());
                    out.push('\n');
                }
                out.push_str(&format!("cost {:.6}\n", p.cost));
            }
            None => out.push_str("no path\n"),
        }
        out.push_str(&format!(
            "expanded {} generated {} max_open {} path_nodes {}\n",
            stats.expanded, stats.generated, stats.max_open, stats.path_nodes
        ));
    }
    out
}

#[test]
fn rooms_eight_connected() {
    insta::assert_snapshot!(render("rooms", Movement2::EIGHT));
}

#[test]
fn rooms_four_connected() {
    insta::assert_snapshot!(render("rooms", Movement2::FOUR));
}

#[test]
fn rooms_corner_cutting() {
    insta::assert_snapshot!(render("rooms", Movement2::EIGHT_CUTTING));
}

#[test]
fn costs_eight_connected() {
    insta::assert_snapshot!(render("costs", Movement2::EIGHT));
}

#[test]
fn walled_has_no_path() {
    insta::assert_snapshot!(render("walled", Movement2::EIGHT));
}
