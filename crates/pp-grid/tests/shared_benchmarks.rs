//! Conformance against the real Moving AI benchmark files in `../shared/movingai` and
//! `../shared/movingai-voxel` (relative to the workspace root). When a folder is absent
//! the test prints a message and returns: the one allowed skip.

use pp_grid::movingai::{check_scen_row, map_name_matches, read_map_terrain, read_scen};
use pp_grid::{Cell2, GridLimits};
use std::path::{Path, PathBuf};

fn shared(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared").join(name)
}

fn files_with_suffix(dir: &Path, suffix: &str, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files_with_suffix(&p, suffix, out);
        } else if p.to_str().is_some_and(|s| s.ends_with(suffix)) {
            out.push(p);
        }
    }
}

/// The README lists these `dustwallowkeys.map.scen` lines as starting and ending inside
/// trees or water.
const DUSTWALLOW_TW_LINES: [usize; 10] = [7, 110, 137, 320, 374, 430, 544, 653, 938, 1103];

#[test]
fn every_movingai_2d_scenario_fits_its_map() {
    let dir = shared("movingai");
    if !dir.is_dir() {
        println!("skipped: {} not found", dir.display());
        return;
    }
    let mut maps = Vec::new();
    files_with_suffix(&dir, ".map", &mut maps);
    assert!(!maps.is_empty(), "no .map files under {}", dir.display());
    let mut n_rows = 0;
    for map_path in &maps {
        let scen_path = PathBuf::from(format!("{}.scen", map_path.display()));
        let terrain = read_map_terrain(map_path, GridLimits::DEFAULT).unwrap();
        let grid = terrain.to_grid();
        let rows = read_scen(&scen_path).unwrap();
        assert!(!rows.is_empty(), "{}", scen_path.display());
        let mut off_ground = Vec::new();
        for row in &rows {
            assert!(map_name_matches(&row.map, map_path), "{}:{}: map {}", scen_path.display(), row.line, row.map);
            check_scen_row(row, &scen_path, &grid).unwrap();
            let passable = |c: Cell2| terrain.terrain(c).is_passable();
            if !passable(row.start) || !passable(row.goal) {
                off_ground.push(row.line);
            }
            assert!(row.tolerance > 0.0 && row.tolerance < 0.02, "{}:{}", scen_path.display(), row.line);
        }
        let expected: &[usize] =
            if map_path.ends_with("wc3maps512/dustwallowkeys.map") { &DUSTWALLOW_TW_LINES } else { &[] };
        assert_eq!(off_ground, expected, "{}: rows starting or ending off ground", scen_path.display());
        n_rows += rows.len();
    }
    println!("checked {} maps, {n_rows} scenarios", maps.len());
    // The README's totals for this subset.
    assert_eq!((maps.len(), n_rows), (26, 64102));
}

fn octile3(a: pp_grid::Cell3, b: pp_grid::Cell3) -> f64 {
    let mut d = [a.x.abs_diff(b.x), a.y.abs_diff(b.y), a.z.abs_diff(b.z)].map(f64::from);
    d.sort_by(f64::total_cmp);
    d[0] * pp_grid::SQRT_3 + (d[1] - d[0]) * std::f64::consts::SQRT_2 + (d[2] - d[1])
}

#[test]
fn every_movingai_voxel_scenario_fits_its_map() {
    use pp_grid::voxel::{check_3dscen_row, read_3dmap, read_3dscen};
    let dir = shared("movingai-voxel");
    if !dir.is_dir() {
        println!("skipped: {} not found", dir.display());
        return;
    }
    let mut maps = Vec::new();
    files_with_suffix(&dir, ".3dmap", &mut maps);
    assert!(!maps.is_empty(), "no .3dmap files under {}", dir.display());
    let mut n_rows = 0;
    for map_path in &maps {
        let grid = read_3dmap(map_path).unwrap();
        let scen_path = PathBuf::from(format!("{}.3dscen", map_path.display()));
        let scen = read_3dscen(&scen_path).unwrap();
        assert!(map_name_matches(&scen.map, map_path), "{}: map {}", scen_path.display(), scen.map);
        for row in &scen.rows {
            check_3dscen_row(row, &scen_path, &grid).unwrap();
            assert!(!grid.is_blocked(row.start) && !grid.is_blocked(row.goal), "{}:{}", scen_path.display(), row.line);
            // The ratio column is optimal / octile distance, printed with 3 decimals.
            let octile = octile3(row.start, row.goal);
            if 0.0 < octile {
                assert!(
                    (row.optimal / octile - row.ratio).abs() <= 0.0005 + 1e-9,
                    "{}:{}",
                    scen_path.display(),
                    row.line
                );
            }
        }
        n_rows += scen.rows.len();
    }
    println!("checked {} voxel maps, {n_rows} scenarios", maps.len());
}
