//! No input panics: every parser returns `Ok` or a typed error on random bytes and on
//! random mutations of valid files. And every writer's output reads back to the same grid.

mod common;

use pp_grid::movingai::{parse_map, parse_map_terrain, parse_scen, write_map};
use pp_grid::ros::{Pgm, RosReadOptions, occupancy_from_pgm, parse_pgm, parse_ros_yaml, write_pgm};
use pp_grid::voxel::{parse_3dmap, parse_3dscen, write_3dmap};
use pp_grid::{GridError, GridLimits};
use proptest::prelude::*;

const LIMITS: GridLimits = GridLimits { max_cells: 1 << 16, ..pp_grid::GridLimits::DEFAULT };

const SEEDS: [&str; 6] = [
    "type octile\nheight 3\nwidth 4\nmap\n..@.\nGST.\n.W.O\n",
    "version 1\n0\ta.map\t4\t3\t0\t0\t3\t2\t3.82842712\n1 maps/a.map 4 3 1 1 2 2 1.41\n",
    "voxel 3 4 5\n0 0 0\n2 3 4\n1 1 1\n",
    "version 1\nA.3dmap\n0 0 0 2 3 4 6.29 1.000\n",
    "image: m.pgm\nresolution: 0.05\norigin: [-1, 2.5, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n",
    "P2\n# c\n3 2\n255\n0 254 205\n1 2 3\n",
];

/// A valid seed with a few bytes replaced, inserted or deleted.
fn mutated() -> impl Strategy<Value = Vec<u8>> {
    (0..SEEDS.len(), prop::collection::vec((any::<u16>(), any::<u8>(), 0u8..3), 1..6)).prop_map(|(k, edits)| {
        let mut bytes = SEEDS[k].as_bytes().to_vec();
        for (pos, byte, kind) in edits {
            let at = usize::from(pos) % (bytes.len() + 1);
            match kind {
                0 if at < bytes.len() => bytes[at] = byte,
                1 => bytes.insert(at, byte),
                _ if at < bytes.len() => {
                    bytes.remove(at);
                }
                _ => {}
            }
        }
        bytes
    })
}

/// Runs every parser; returns how many accepted the input.
fn parse_everything(bytes: &[u8]) -> usize {
    let text = String::from_utf8_lossy(bytes);
    let mut ok = 0;
    ok += usize::from(parse_map(&text, "f", LIMITS).is_ok());
    ok += usize::from(parse_map_terrain(&text, "f", LIMITS).is_ok());
    ok += usize::from(parse_scen(&text, "f").is_ok());
    ok += usize::from(parse_3dmap(&text, "f", LIMITS).is_ok());
    ok += usize::from(parse_3dscen(&text, "f").is_ok());
    ok += usize::from(parse_ros_yaml(&text, "f").is_ok());
    ok += usize::from(parse_pgm(bytes, "f", LIMITS).is_ok());
    ok
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(256)))]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        parse_everything(&bytes);
    }

    #[test]
    fn mutated_files_never_panic(bytes in mutated()) {
        parse_everything(&bytes);
    }

    #[test]
    fn map_write_read_round_trip(g in common::grid2(30, 30)) {
        prop_assert_eq!(parse_map(&write_map(&g), "r.map", LIMITS).unwrap(), g);
    }

    #[test]
    fn voxel_write_read_round_trip(g in common::grid3(8)) {
        prop_assert_eq!(parse_3dmap(&write_3dmap(&g), "r.3dmap", LIMITS).unwrap(), g);
    }

    #[test]
    fn pgm_write_read_round_trip(w in 1u32..20, h in 1u32..20, maxval in 1u16..=65535, seed in any::<u64>()) {
        let mut x = seed | 1;
        let samples = (0..w * h)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x % (u64::from(maxval) + 1)) as u16
            })
            .collect();
        let pgm = Pgm { width: w, height: h, maxval, samples };
        prop_assert_eq!(&parse_pgm(&write_pgm(&pgm), "r.pgm", LIMITS).unwrap(), &pgm);
        let yaml = parse_ros_yaml(SEEDS[4], "m.yaml").unwrap();
        prop_assert!(occupancy_from_pgm(&pgm, &yaml, &RosReadOptions::default()).is_ok());
    }
}

#[test]
fn seeds_are_valid() {
    // Each seed is accepted by its own parser, so the mutations start from deep inside it.
    assert!(parse_map(SEEDS[0], "s", LIMITS).is_ok());
    assert!(parse_scen(SEEDS[1], "s").is_ok());
    assert!(parse_3dmap(SEEDS[2], "s", LIMITS).is_ok());
    assert!(parse_3dscen(SEEDS[3], "s").is_ok());
    assert!(parse_ros_yaml(SEEDS[4], "s").is_ok());
    assert!(parse_pgm(SEEDS[5].as_bytes(), "s", LIMITS).is_ok());
    assert!(matches!(
        parse_map("type octile\nheight 300\nwidth 300\nmap\n", "s", LIMITS),
        Err(GridError::LimitExceeded { .. })
    ));
}
