//! Renders one map file as an SVG and a still PNG, and prints the byte sizes. The picture is
//! the bare map, or with `--flood` a breadth-first flood from the first free cell and the
//! path to the last cell it reaches. Reads Moving AI `.map` files and ROS map_server `.pgm` images
//! (P5, trinary thresholds 0.65 / 0.196: dark = blocked, light = free, between = unknown).
//! Run with
//! `cargo run -p pp-viz --release --example render_map -- MAP OUT_DIR [--metres-per-cell M] [--flood]`.

use std::path::{Path, PathBuf};

use pp_viz::*;

fn read_map(path: &Path) -> std::result::Result<GridScene, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if path.extension().is_some_and(|e| e == "pgm") {
        return read_pgm(path, &bytes);
    }
    let text = String::from_utf8(bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    let text = text.replace("\r\n", "\n");
    let body = text.split_once("\nmap\n").ok_or_else(|| format!("{}: no `map` line", path.display()))?.1;
    GridScene::from_ascii(body).map_err(|e| format!("{}: {e}", path.display()))
}

/// (blocked, unknown) per cell of a binary PGM.
fn read_pgm(path: &Path, bytes: &[u8]) -> std::result::Result<GridScene, String> {
    let bad = |what: &str| format!("{}: {what}", path.display());
    let mut fields = Vec::new();
    let mut i = 0;
    while fields.len() < 4 {
        while i < bytes.len() && bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        if i < bytes.len() && bytes[i] == b'#' {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        let start = i;
        while i < bytes.len() && !bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        if start == i {
            return Err(bad("truncated header"));
        }
        fields.push(String::from_utf8_lossy(&bytes[start..i]).into_owned());
    }
    if fields[0] != "P5" {
        return Err(bad("not a binary PGM (P5)"));
    }
    let num = |s: &str| s.parse::<u32>().map_err(|_| bad("bad header number"));
    let (width, height, max) = (num(&fields[1])?, num(&fields[2])?, num(&fields[3])?);
    let pixels = bytes.get(i + 1..i + 1 + (width * height) as usize).ok_or_else(|| bad("truncated pixels"))?;
    let occupancy = |v: u8| (f64::from(max) - f64::from(v)) / f64::from(max);
    let blocked: Vec<bool> = pixels.iter().map(|&v| occupancy(v) > 0.65).collect();
    let unknown: Vec<bool> = pixels.iter().map(|&v| (0.196..=0.65).contains(&occupancy(v))).collect();
    GridScene::new(width, height, blocked).and_then(|s| s.with_unknown(unknown)).map_err(|e| bad(&e.to_string()))
}

/// Breadth-first expansion order over known free cells from the first one, and the path
/// (cell centres) to the last cell expanded.
fn flood(scene: &GridScene) -> (Vec<u32>, Vec<Point>) {
    let w = scene.width as usize;
    let free = |i: usize| !scene.blocked[i] && !scene.unknown.as_ref().is_some_and(|u| u[i]);
    let Some(first) = (0..scene.n_cells()).find(|&i| free(i)) else { return (Vec::new(), Vec::new()) };
    let mut parent = vec![usize::MAX; scene.n_cells()];
    parent[first] = first;
    let mut order = Vec::new();
    let mut queue = std::collections::VecDeque::from([first]);
    while let Some(c) = queue.pop_front() {
        order.push(c as u32);
        let (x, y) = (c % w, c / w);
        let mut next = Vec::with_capacity(4);
        if x > 0 {
            next.push(c - 1);
        }
        if x + 1 < w {
            next.push(c + 1);
        }
        if y > 0 {
            next.push(c - w);
        }
        if c + w < scene.n_cells() {
            next.push(c + w);
        }
        for n in next {
            if free(n) && parent[n] == usize::MAX {
                parent[n] = c;
                queue.push_back(n);
            }
        }
    }
    let mut path = Vec::new();
    let mut c = *order.last().expect("the first cell is expanded") as usize;
    loop {
        path.push(((c % w) as f64 + 0.5, (c / w) as f64 + 0.5));
        if c == first {
            break;
        }
        c = parent[c];
    }
    path.reverse();
    (order, path)
}

fn main() -> std::result::Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [map, out, rest @ ..] = args.as_slice() else {
        return Err("usage: render_map MAP OUT_DIR [--metres-per-cell M] [--flood]".into());
    };
    let mut scene = read_map(Path::new(map))?;
    let mut rest = rest.iter();
    let mut with_flood = false;
    while let Some(flag) = rest.next() {
        match flag.as_str() {
            "--metres-per-cell" => {
                let value = rest.next().ok_or("--metres-per-cell needs a value")?;
                let m: f64 = value.parse().map_err(|_| format!("bad metres per cell {value:?}"))?;
                scene = scene.with_metres_per_cell(m).map_err(|e| e.to_string())?;
            }
            "--flood" => with_flood = true,
            other => return Err(format!("unknown flag {other:?}")),
        }
    }
    let out = PathBuf::from(out);
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let stem = Path::new(map).file_stem().map_or("map".into(), |s| s.to_string_lossy().into_owned());
    let svg_file = out.join(format!("{stem}.svg"));
    let mut overlay = Overlay { title: stem.clone(), ..Overlay::default() };
    if with_flood {
        let (explored, path) = flood(&scene);
        overlay.start = path.first().copied();
        overlay.goal = path.last().copied();
        overlay.explored = explored;
        overlay.path = path;
    }
    write_svg(&svg_file, &scene.clone().into(), &overlay, &SvgOptions::default()).map_err(|e| e.to_string())?;
    let png_file = out.join(format!("{stem}.png"));
    write_png(&png_file, &scene.into(), &overlay, &GifOptions::default()).map_err(|e| e.to_string())?;
    for file in [svg_file, png_file] {
        let bytes = std::fs::metadata(&file).map_err(|e| e.to_string())?.len();
        println!("{} {bytes}", file.display());
    }
    Ok(())
}
