//! Renders a 250x250 map with a breadth-first flood as SVG and GIFs and prints how long each
//! step takes and how large the files are. Run with
//! `cargo run -p pp-viz --release --example render_timing [out_dir]`.

use std::collections::VecDeque;
use std::time::Instant;

use pp_viz::*;

/// A deterministic city-like map: blocks separated by streets, some blocks missing (parks).
fn city(side: u32) -> GridScene {
    let mut blocked = vec![false; (side * side) as usize];
    let mut state = 12345u64;
    for by in (4..side).step_by(20) {
        for bx in (4..side).step_by(20) {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            if state >> 61 == 0 {
                continue; // park
            }
            for y in by..(by + 14).min(side) {
                for x in bx..(bx + 14).min(side) {
                    blocked[(y * side + x) as usize] = true;
                }
            }
        }
    }
    GridScene::new(side, side, blocked).expect("sizes match")
}

/// Breadth-first expansion order from cell 0 and the path to the last cell expanded.
fn bfs(scene: &GridScene) -> (Vec<u32>, Vec<Point>) {
    let (w, h) = (scene.width as i64, scene.height as i64);
    let mut parent = vec![u32::MAX; scene.n_cells()];
    let mut order = Vec::new();
    let mut queue = VecDeque::from([0u32]);
    parent[0] = 0;
    while let Some(c) = queue.pop_front() {
        order.push(c);
        let (x, y) = (i64::from(c) % w, i64::from(c) / w);
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let (nx, ny) = (x + dx, y + dy);
            if nx < 0 || ny < 0 || nx >= w || ny >= h {
                continue;
            }
            let n = (ny * w + nx) as usize;
            if !scene.blocked[n] && parent[n] == u32::MAX {
                parent[n] = c;
                queue.push_back(n as u32);
            }
        }
    }
    let mut path = Vec::new();
    let mut c = *order.last().expect("cell 0 is expanded");
    {
        loop {
            path.push((f64::from(c % scene.width) + 0.5, f64::from(c / scene.width) + 0.5));
            if c == 0 {
                break;
            }
            c = parent[c as usize];
        }
    }
    path.reverse();
    (order, path)
}

fn main() -> Result<()> {
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "target/pp-viz-timing".into()));
    std::fs::create_dir_all(&out).map_err(|source| VizError::Io { path: out.clone(), source })?;
    let scene = city(250);
    let (explored, path) = bfs(&scene);
    let overlay = Overlay {
        title: "BFS flood 250x250".into(),
        explored,
        start: path.first().copied(),
        goal: path.last().copied(),
        path,
        ..Overlay::default()
    };
    let half = Overlay {
        title: "first half".into(),
        explored: overlay.explored[..overlay.explored.len() / 2].to_vec(),
        ..overlay.clone()
    };

    let t = Instant::now();
    let svg = render_svg(&scene.clone().into(), &overlay, &SvgOptions::default())?;
    println!("svg: {:.1} ms, {} bytes", t.elapsed().as_secs_f64() * 1e3, svg.len());
    save_bytes(&out.join("flood.svg"), svg.as_bytes())?;

    let t = Instant::now();
    let gif = exploration_gif(&scene, &overlay, &GifOptions::default())?;
    println!("gif: {:.1} ms, {} bytes", t.elapsed().as_secs_f64() * 1e3, gif.len());
    save_bytes(&out.join("flood.gif"), &gif)?;

    let t = Instant::now();
    let gif = exploration_gif_side_by_side(&[(&scene, &half), (&scene, &overlay)], &GifOptions::default())?;
    println!("side-by-side gif: {:.1} ms, {} bytes", t.elapsed().as_secs_f64() * 1e3, gif.len());
    save_bytes(&out.join("side_by_side.gif"), &gif)?;
    println!("wrote {}", out.display());
    Ok(())
}
