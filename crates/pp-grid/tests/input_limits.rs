//! Issue 17, one regression test per kind of bad input: every size from a file is checked
//! before allocation and named with its file and line, files are read under a cap (devices
//! refused), folder walks survive symlink cycles, a ROS image may not leave its folder, and
//! cell accessors never alias another cell.

use std::path::{Path, PathBuf};

use pp_grid::movingai::{read_map, read_map_size, read_scen};
use pp_grid::ros::{RosReadOptions, read_ros_map, read_ros_map_with};
use pp_grid::voxel::{read_3dmap, read_3dmap_size, read_3dscen};
use pp_grid::{Cell2, Cell3, Grid2, Grid3, GridError, GridLimits, find_files};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pp_grid_input_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const YAML: &str = "resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

#[test]
fn devices_are_refused_without_reading_them() {
    // /dev/zero never ends: reading it as a map or an image used to exhaust memory.
    let zero = Path::new("/dev/zero");
    if !zero.exists() {
        return;
    }
    for e in [
        read_map(zero).unwrap_err(),
        read_scen(zero).unwrap_err(),
        read_3dmap(zero).unwrap_err(),
        read_3dscen(zero).unwrap_err(),
        read_ros_map(zero).unwrap_err(),
        Grid2::read_ascii(zero, GridLimits::DEFAULT).unwrap_err(),
    ] {
        assert_eq!(e.to_string(), "/dev/zero: is a device or socket, expected a regular file");
    }
    // As the image of a map in another folder: refused as outside that folder first.
    let dir = scratch("zero");
    std::fs::write(dir.join("m.yaml"), format!("image: zero.pgm\n{YAML}")).unwrap();
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(zero, dir.join("zero.pgm")).unwrap();
        let e = read_ros_map(&dir.join("m.yaml")).unwrap_err();
        assert!(e.to_string().contains("a symbolic link leading out of the folder"), "{e}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn files_past_the_length_cap_are_refused_naming_the_file() {
    let dir = scratch("cap");
    let path = dir.join("m.map");
    std::fs::write(&path, "type octile\nheight 1\nwidth 3\nmap\n...\n").unwrap();
    let tiny = GridLimits { max_file_bytes: 16, ..GridLimits::DEFAULT };
    let e = pp_grid::movingai::read_map_with_limits(&path, tiny).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("{}: the file has 37 bytes, above the limit of 16 (GridLimits::max_file_bytes)", path.display())
    );
    assert!(pp_grid::movingai::read_map_with_limits(&path, GridLimits::DEFAULT).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn size_limit_errors_name_the_file_and_line() {
    let dir = scratch("sizes");
    let map = dir.join("big.map");
    std::fs::write(&map, "type octile\nwidth 100000\nheight 100000\nmap\n").unwrap();
    let e = read_map(&map).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:4: a 100000×100000 grid has 10000000000 cells, above the limit of 134217728 (GridLimits::max_cells)",
            map.display()
        )
    );
    assert_eq!(read_map_size(&map).unwrap(), (100_000, 100_000));
    let voxels = dir.join("big.3dmap");
    std::fs::write(&voxels, "voxel 9999 9999 9999\n").unwrap();
    let e = read_3dmap(&voxels).unwrap_err();
    assert!(e.to_string().starts_with(&format!("{}:1: a 9999×9999×9999 grid", voxels.display())), "{e}");
    let pgm = dir.join("big.pgm");
    std::fs::write(&pgm, "P5\n# comment\n100000 100000\n255\n").unwrap();
    std::fs::write(dir.join("big.yaml"), format!("image: big.pgm\n{YAML}")).unwrap();
    let e = read_ros_map(&dir.join("big.yaml")).unwrap_err();
    assert!(e.to_string().starts_with(&format!("{}:3: a 100000×100000 grid", pgm.display())), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn voxel_header_larger_than_its_file_can_be_sized_before_loading() {
    // 512 × 512 × 500 = 131 M voxels in 18 bytes: a search would allocate gigabytes.
    // The header alone tells a caller (`cargo xtask scen --max-cells`) before loading.
    let dir = scratch("voxel");
    let path = dir.join("v.3dmap");
    std::fs::write(&path, "voxel 512 512 500\n").unwrap();
    assert_eq!(std::fs::metadata(&path).unwrap().len(), 18);
    assert_eq!(read_3dmap_size(&path).unwrap(), [512, 512, 500]);
    let limits = GridLimits { max_cells: 1 << 25, ..GridLimits::DEFAULT };
    let e = pp_grid::voxel::read_3dmap_with_limits(&path, limits).unwrap_err();
    assert!(matches!(e, GridError::LimitExceeded { line: 1, field: "max_cells", .. }), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ros_image_must_stay_inside_the_yaml_folder() {
    let dir = scratch("ros");
    std::fs::create_dir_all(dir.join("maps")).unwrap();
    std::fs::write(dir.join("outside.pgm"), "P2\n1 1\n255\n0\n").unwrap();
    std::fs::write(dir.join("maps/inside.pgm"), "P2\n1 1\n255\n0\n").unwrap();
    let check = |image: &str| {
        let yaml = dir.join("maps/m.yaml");
        std::fs::write(&yaml, format!("# a map\nimage: {image}\n{YAML}")).unwrap();
        read_ros_map(&yaml).map(|_| ()).map_err(|e| e.to_string())
    };
    assert_eq!(check("inside.pgm"), Ok(()));
    assert_eq!(check("./inside.pgm"), Ok(()));
    let escape = check("../outside.pgm").unwrap_err();
    assert!(escape.contains("m.yaml:2: `image`: expected a file inside the YAML file's folder"), "{escape}");
    assert!(check("/etc/passwd").unwrap_err().contains("an absolute path or one with `..`"));
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(dir.join("outside.pgm"), dir.join("maps/link.pgm")).unwrap();
        assert!(check("link.pgm").unwrap_err().contains("a symbolic link leading out of the folder"));
    }
    // A file inside that is not a PGM: its first bytes are not echoed.
    std::fs::write(dir.join("maps/notes.pgm"), "password=hunter2\n").unwrap();
    let e = check("notes.pgm").unwrap_err();
    assert!(e.ends_with("notes.pgm:1: expected a PGM image: the file does not start with `P2` or `P5`"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ros_resolution_and_origin_have_sane_ranges() {
    let dir = scratch("res");
    std::fs::write(dir.join("i.pgm"), "P2\n1 1\n255\n0\n").unwrap();
    let read = |body: &str| {
        std::fs::write(dir.join("m.yaml"), format!("image: i.pgm\n{body}")).unwrap();
        read_ros_map_with(&dir.join("m.yaml"), &RosReadOptions::default()).map(|_| ()).map_err(|e| e.to_string())
    };
    assert_eq!(read(YAML), Ok(()));
    let tiny = read(&YAML.replace("0.05", "1e-300")).unwrap_err();
    assert!(tiny.ends_with("m.yaml:2: `resolution`: expected metres per cell in [1e-6, 1e6], found 1e-300"), "{tiny}");
    assert!(read(&YAML.replace("0.05", "1e300")).is_err());
    let far = read(&YAML.replace("[0, 0, 0]", "[1e300, 0, 0]")).unwrap_err();
    assert!(far.contains("m.yaml:3: `origin`: expected coordinates and yaw of magnitude <= 1e9"), "{far}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn folder_walks_survive_symlink_cycles_and_list_each_file_once() {
    use std::os::unix::fs::symlink;
    let dir = scratch("walk");
    std::fs::create_dir_all(dir.join("a/b")).unwrap();
    std::fs::write(dir.join("a/b/x.map.scen"), "").unwrap();
    std::fs::write(dir.join("y.map.scen"), "").unwrap();
    symlink(&dir, dir.join("a/b/to_root")).unwrap(); // a cycle through the root
    symlink(dir.join("a"), dir.join("a/b/to_a")).unwrap(); // a cycle through a parent
    symlink(".", dir.join("self")).unwrap(); // a self-link
    symlink(dir.join("a/b"), dir.join("also_b")).unwrap(); // a second name for a folder
    symlink(dir.join("y.map.scen"), dir.join("a/y_again.map.scen")).unwrap(); // a second name for a file
    symlink(dir.join("missing"), dir.join("dangling")).unwrap();
    let found = find_files(&dir, |p| p.to_string_lossy().ends_with(".map.scen")).unwrap();
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(found.iter().any(|p| p.ends_with("x.map.scen")) && found.iter().any(|p| p.ends_with("y.map.scen")));
    assert!(matches!(find_files(&dir.join("missing"), |_| true), Err(GridError::Io { .. })));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cell_accessors_never_alias_another_cell() {
    let mut g = Grid2::new(4, 3).unwrap();
    g.set_blocked(Cell2::new(0, 1), true);
    // (4, 0) is index 4 = (0, 1): it used to read that cell in release builds.
    assert_eq!(g.checked_index(Cell2::new(4, 0)), None);
    assert!(std::panic::catch_unwind(|| g.is_blocked(Cell2::new(4, 0))).is_err());
    assert!(std::panic::catch_unwind(|| g.cost(Cell2::new(0, 3))).is_err());
    // Index 12..63 lies in the padding of the last bit word: not a cell either.
    assert!(std::panic::catch_unwind(|| g.is_blocked_index(12)).is_err());
    assert!(std::panic::catch_unwind(|| g.cost_index(12)).is_err());
    assert!(std::panic::catch_unwind(|| g.cell(12)).is_err());
    assert!(std::panic::catch_unwind(|| g.for_each_neighbor(12, pp_grid::Movement2::EIGHT, |_, _| {})).is_err());
    let mut h = g.clone();
    assert!(std::panic::catch_unwind(move || h.set_blocked(Cell2::new(4, 0), true)).is_err());
    assert!(matches!(g.try_set_blocked(Cell2::new(4, 0), true), Err(GridError::OutOfBounds { .. })));
    assert_eq!(g.n_blocked(), 1);
    assert!(!g.is_free_at(4, 0) && g.is_free_at(3, 0));

    let mut v = Grid3::new(2, 2, 2).unwrap();
    v.set_blocked(Cell3::new(0, 1, 0), true);
    assert_eq!(v.checked_index(Cell3::new(2, 0, 0)), None);
    assert!(std::panic::catch_unwind(|| v.is_blocked(Cell3::new(2, 0, 0))).is_err());
    assert!(std::panic::catch_unwind(|| v.is_blocked_index(8)).is_err());
    assert!(std::panic::catch_unwind(|| v.cell(8)).is_err());
    assert!(v.try_set_blocked(Cell3::new(0, 2, 0), true).is_err());
    assert_eq!(v.n_blocked(), 1);
}
