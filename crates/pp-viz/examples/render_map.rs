//! Renders one map file as an SVG (and, with `--gif`, a one-frame GIF) of the bare map, and
//! prints the byte sizes. Reads Moving AI `.map` files and ROS map_server `.pgm` images
//! (P5, trinary thresholds 0.65 / 0.196: dark = blocked, light = free, between = unknown).
//! Run with
//! `cargo run -p pp-viz --release --example render_map -- MAP OUT_DIR [--metres-per-cell M]`.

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

fn main() -> std::result::Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [map, out, rest @ ..] = args.as_slice() else {
        return Err("usage: render_map MAP OUT_DIR [--metres-per-cell M]".into());
    };
    let mut scene = read_map(Path::new(map))?;
    if let [flag, value] = rest
        && flag == "--metres-per-cell"
    {
        let m: f64 = value.parse().map_err(|_| format!("bad metres per cell {value:?}"))?;
        scene = scene.with_metres_per_cell(m).map_err(|e| e.to_string())?;
    }
    let out = PathBuf::from(out);
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let stem = Path::new(map).file_stem().map_or("map".into(), |s| s.to_string_lossy().into_owned());
    let svg_file = out.join(format!("{stem}.svg"));
    let overlay = Overlay { title: stem.clone(), ..Overlay::default() };
    write_svg(&svg_file, &scene.clone().into(), &overlay, &SvgOptions::default()).map_err(|e| e.to_string())?;
    let png_file = out.join(format!("{stem}.png"));
    write_png(&png_file, &scene.into(), &overlay, &GifOptions::default()).map_err(|e| e.to_string())?;
    for file in [svg_file, png_file] {
        let bytes = std::fs::metadata(&file).map_err(|e| e.to_string())?.len();
        println!("{} {bytes}", file.display());
    }
    Ok(())
}
