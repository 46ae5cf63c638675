//! `cargo xtask gen-city`: the generator of the embedded default city map.
//!
//! The map is 250×250 cells: a street grid of irregular blocks, buildings split by alleys,
//! parks with trees and ponds, and a river crossed by a few bridges, so that the ten
//! delivery pairs have long paths with real detours. Deterministic for a given seed; the
//! committed `fixtures/city250.map` and `fixtures/city250.toml` are exactly what
//! `cargo xtask gen-city` writes.

use std::collections::VecDeque;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Context as _;

/// The delivery-robot seed's ten start/goal pairs, before moving blocked ones.
pub const SEED_PAIRS: [((u32, u32), (u32, u32)); 10] = [
    ((5, 5), (249, 246)),
    ((6, 248), (239, 6)),
    ((55, 24), (202, 24)),
    ((79, 228), (244, 70)),
    ((122, 26), (97, 249)),
    ((57, 35), (208, 209)),
    ((241, 20), (6, 157)),
    ((246, 213), (64, 120)),
    ((3, 249), (246, 175)),
    ((180, 245), (130, 45)),
];

/// Side of the city map in cells.
pub const SIZE: usize = 250;

/// Options of `gen-city`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Seed of the generator (the committed map uses the default).
    #[arg(long, default_value_t = 2026)]
    pub seed: u64,
    /// Folder to write `city250.map` and `city250.toml` into.
    #[arg(long, default_value = "fixtures")]
    pub out: PathBuf,
}

/// SplitMix64: a tiny deterministic generator, enough for map layout.
pub struct Mix(pub u64);

impl Mix {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in lo..=hi.
    pub fn range(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next() % (hi - lo + 1) as u64) as usize
    }
    pub fn chance(&mut self, p: f64) -> bool {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 <= p
    }
}

/// Street lines along one axis: (first cell, width) pairs covering the map edge to edge.
fn streets(rng: &mut Mix) -> Vec<(usize, usize)> {
    let mut lines = vec![(0, 3)];
    let mut pos = 3;
    let mut n = 0;
    loop {
        pos += rng.range(16, 30);
        if SIZE <= pos + 8 {
            break;
        }
        n += 1;
        // Every third street is an avenue.
        let width = if n % 3 == 0 { 6 } else { rng.range(3, 4) };
        lines.push((pos, width));
        pos += width;
    }
    lines.push((SIZE - 3, 3));
    lines
}

/// Generates the city as a blocked mask, row-major.
#[must_use]
pub fn generate(seed: u64) -> Vec<bool> {
    let mut rng = Mix(seed);
    let mut blocked = vec![false; SIZE * SIZE];
    let xs = streets(&mut rng);
    let ys = streets(&mut rng);
    for bx in 0..xs.len() - 1 {
        for by in 0..ys.len() - 1 {
            let (x0, x1) = (xs[bx].0 + xs[bx].1, xs[bx + 1].0);
            let (y0, y1) = (ys[by].0 + ys[by].1, ys[by + 1].0);
            if rng.chance(0.14) {
                park(&mut rng, &mut blocked, x0, x1, y0, y1);
            } else {
                buildings(&mut rng, &mut blocked, x0, x1, y0, y1);
            }
        }
    }
    river(&mut rng, &mut blocked, &xs);
    blocked
}

fn fill(blocked: &mut [bool], x0: usize, x1: usize, y0: usize, y1: usize, value: bool) {
    for y in y0..y1.min(SIZE) {
        for x in x0..x1.min(SIZE) {
            blocked[y * SIZE + x] = value;
        }
    }
}

/// A block of buildings split by one-cell or two-cell alleys, with a sidewalk margin.
fn buildings(rng: &mut Mix, blocked: &mut [bool], x0: usize, x1: usize, y0: usize, y1: usize) {
    let (x0, x1, y0, y1) = (x0 + 1, x1.saturating_sub(1), y0 + 1, y1.saturating_sub(1));
    if x1 <= x0 || y1 <= y0 {
        return;
    }
    fill(blocked, x0, x1, y0, y1, true);
    // Alleys: up to two in each direction, not always through.
    for _ in 0..rng.range(0, 2) {
        if x1 - x0 < 10 {
            break;
        }
        let ax = rng.range(x0 + 4, x1 - 5);
        let w = rng.range(1, 2);
        let through = rng.chance(0.6);
        let end = if through { y1 } else { y0 + (y1 - y0) * 2 / 3 };
        fill(blocked, ax, ax + w, y0, end, false);
    }
    for _ in 0..rng.range(0, 2) {
        if y1 - y0 < 10 {
            break;
        }
        let ay = rng.range(y0 + 4, y1 - 5);
        let w = rng.range(1, 2);
        let through = rng.chance(0.6);
        let start = if through { x0 } else { x0 + (x1 - x0) / 3 };
        fill(blocked, start, x1, ay, ay + w, false);
    }
}

/// A park: open ground with scattered trees and sometimes a pond.
fn park(rng: &mut Mix, blocked: &mut [bool], x0: usize, x1: usize, y0: usize, y1: usize) {
    for y in y0 + 1..y1.saturating_sub(1) {
        for x in x0 + 1..x1.saturating_sub(1) {
            if rng.chance(0.04) {
                blocked[y * SIZE + x] = true;
            }
        }
    }
    if rng.chance(0.6) && 12 <= x1 - x0 && 12 <= y1 - y0 {
        let cx = (x0 + x1) as f64 / 2.0;
        let cy = (y0 + y1) as f64 / 2.0;
        let rx = (x1 - x0) as f64 * 0.28;
        let ry = (y1 - y0) as f64 * 0.22;
        for y in y0..y1 {
            for x in x0..x1 {
                let dx = (x as f64 + 0.5 - cx) / rx;
                let dy = (y as f64 + 0.5 - cy) / ry;
                if dx * dx + dy * dy <= 1.0 {
                    blocked[y * SIZE + x] = true;
                }
            }
        }
    }
}

/// A river winding east–west through the middle, bridged at some north–south streets.
fn river(rng: &mut Mix, blocked: &mut [bool], xs: &[(usize, usize)]) {
    let base = 112.0 + rng.range(0, 16) as f64;
    let phase = rng.range(0, 628) as f64 / 100.0;
    let mut bridges: Vec<(usize, usize)> = Vec::new();
    for (i, &street) in xs.iter().enumerate() {
        if i % 2 == 1 || rng.chance(0.25) {
            bridges.push(street);
        }
    }
    for x in 0..SIZE {
        let centre = base + 9.0 * (x as f64 / 37.0 + phase).sin();
        let on_bridge = bridges.iter().any(|&(s, w)| s <= x && x < s + w);
        for y in 0..SIZE {
            let d = (y as f64 + 0.5 - centre).abs();
            if d <= 3.5 {
                blocked[y * SIZE + x] = !on_bridge;
            } else if d <= 4.5 && on_bridge {
                blocked[y * SIZE + x] = false;
            }
        }
    }
}

/// Labels of the 4-connected free components, and their sizes.
fn components(blocked: &[bool]) -> (Vec<u32>, Vec<usize>) {
    let mut label = vec![u32::MAX; blocked.len()];
    let mut sizes = Vec::new();
    for s in 0..blocked.len() {
        if blocked[s] || label[s] != u32::MAX {
            continue;
        }
        let id = sizes.len() as u32;
        let mut q = VecDeque::from([s]);
        label[s] = id;
        let mut n = 0;
        while let Some(c) = q.pop_front() {
            n += 1;
            let (x, y) = (c % SIZE, c / SIZE);
            let mut push = |t: usize| {
                if !blocked[t] && label[t] == u32::MAX {
                    label[t] = id;
                    q.push_back(t);
                }
            };
            if 0 < x {
                push(c - 1);
            }
            if x + 1 < SIZE {
                push(c + 1);
            }
            if 0 < y {
                push(c - SIZE);
            }
            if y + 1 < SIZE {
                push(c + SIZE);
            }
        }
        sizes.push(n);
    }
    (label, sizes)
}

/// The free cell of the largest component nearest to `(x, y)` (Euclidean; ties by row
/// then column), clamping the request to the map first.
#[must_use]
pub fn nearest_free(blocked: &[bool], x: u32, y: u32) -> (u32, u32) {
    let (label, sizes) = components(blocked);
    let main = sizes.iter().enumerate().max_by_key(|&(_, n)| *n).map_or(0, |(i, _)| i) as u32;
    let (x, y) = ((x as usize).min(SIZE - 1), (y as usize).min(SIZE - 1));
    let mut best = (u64::MAX, 0usize);
    for (c, &l) in label.iter().enumerate() {
        if l != main {
            continue;
        }
        let (cx, cy) = (c % SIZE, c / SIZE);
        let d = ((cx as i64 - x as i64).pow(2) + (cy as i64 - y as i64).pow(2)) as u64;
        if d < best.0 {
            best = (d, c);
        }
    }
    ((best.1 % SIZE) as u32, (best.1 / SIZE) as u32)
}

/// The map in Moving AI `.map` text.
#[must_use]
pub fn map_text(blocked: &[bool]) -> String {
    let mut s = format!("type octile\nheight {SIZE}\nwidth {SIZE}\nmap\n");
    for y in 0..SIZE {
        for x in 0..SIZE {
            s.push(if blocked[y * SIZE + x] { '@' } else { '.' });
        }
        s.push('\n');
    }
    s
}

/// The scenario TOML for the map: the ten pairs, moved to free cells where needed.
#[must_use]
pub fn scenario_text(blocked: &[bool], seed: u64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# The embedded default scenario: the delivery-robot seed's ten start/goal pairs");
    let _ = writeln!(s, "# on the project's city map. Regenerate both files with `cargo xtask gen-city`");
    let _ = writeln!(s, "# (seed {seed}); pairs on blocked cells were moved to the nearest free cell.");
    let _ = writeln!(s, "name = \"city250\"\n");
    let _ = writeln!(s, "[map]\nmovingai = \"city250.map\"\n");
    let _ = writeln!(s, "[robot]\nradius = 0.0\n");
    let _ = writeln!(s, "# BIT* budget for the default comparison (the planner's own default is 100 batches).");
    let _ = writeln!(s, "[params.bit-star]\nmax_batches = 30\n");
    for ((sx, sy), (gx, gy)) in SEED_PAIRS {
        let (a, b) = (nearest_free(blocked, sx, sy), nearest_free(blocked, gx, gy));
        let _ = writeln!(s, "[[query]]");
        if a != (sx, sy) || b != (gx, gy) {
            let _ = writeln!(s, "# seed pair ({sx},{sy}) -> ({gx},{gy})");
        }
        let _ = writeln!(s, "start = [{}, {}]\ngoal = [{}, {}]\n", a.0, a.1, b.0, b.1);
    }
    s
}

/// Runs `gen-city`.
///
/// # Errors
/// When the output folder cannot be written.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let blocked = generate(args.seed);
    write(&args.out.join("city250.map"), &map_text(&blocked))?;
    write(&args.out.join("city250.toml"), &scenario_text(&blocked, args.seed))?;
    let n_blocked = blocked.iter().filter(|&&b| b).count();
    println!(
        "wrote {}/city250.map and city250.toml ({} of {} cells blocked)",
        args.out.display(),
        n_blocked,
        SIZE * SIZE
    );
    Ok(())
}

fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    std::fs::create_dir_all(path.parent().unwrap_or(Path::new(".")))
        .with_context(|| format!("creating {}", path.display()))?;
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn committed_fixture_is_what_the_generator_writes() {
        let blocked = generate(2026);
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures");
        let map = std::fs::read_to_string(root.join("city250.map")).unwrap();
        assert_eq!(map, map_text(&blocked), "run `cargo xtask gen-city` to regenerate");
        let scen = std::fs::read_to_string(root.join("city250.toml")).unwrap();
        assert_eq!(scen, scenario_text(&blocked, 2026));
    }

    #[test]
    fn every_pair_lands_in_the_main_component() {
        let blocked = generate(2026);
        let (label, sizes) = components(&blocked);
        let main = sizes.iter().enumerate().max_by_key(|&(_, n)| *n).unwrap().0 as u32;
        // The city is one connected street network plus at most tiny pockets.
        assert!(sizes[main as usize] * 100 > (SIZE * SIZE - blocked.iter().filter(|&&b| b).count()) * 95);
        for ((sx, sy), (gx, gy)) in SEED_PAIRS {
            for (x, y) in [nearest_free(&blocked, sx, sy), nearest_free(&blocked, gx, gy)] {
                assert_eq!(label[y as usize * SIZE + x as usize], main);
            }
        }
    }
}
