//! `cargo xtask sweep`: the seeds' experiment — random maps of growing size, every chosen
//! planner on each, mean and spread of time and nodes explored per size, as CSV and plots.
//!
//! A map of side `n` is filled with axis-aligned rectangular obstacles of random sides in
//! `--obstacle-min..=--obstacle-max` cells until `--density` of the cells are blocked. Start
//! and goal are random free cells of the same 4-connected component, drawn until they are at
//! least `n / 2` apart (Euclidean), so every query has a path and sizes are comparable.

use std::collections::VecDeque;
use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context as _;
use pp_facade::grid::{Cell2, Grid2, Movement2};
use pp_facade::{RunOptions, Scenario};
use pp_viz::{PlotOptions, Series, SeriesPoint, Spread};

use crate::gen_city::Mix;

/// Largest map side `--sizes` accepts (and largest obstacle side): 4096² cells, 16 M.
pub const MAX_SIZE: u32 = 4096;

/// Most maps per size `--maps` accepts.
pub const MAX_MAPS: usize = 100_000;

/// Options of `sweep`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Map sides in cells (comma separated).
    #[arg(long, value_delimiter = ',', default_values_t = vec![25, 50, 100, 200, 300, 400, 500])]
    pub sizes: Vec<u32>,
    /// Maps per size.
    #[arg(long, default_value_t = 50)]
    pub maps: usize,
    /// Fraction of cells blocked, in [0, 0.6].
    #[arg(long, default_value_t = 0.25)]
    pub density: f64,
    /// Smallest obstacle side, cells.
    #[arg(long, default_value_t = 1)]
    pub obstacle_min: u32,
    /// Largest obstacle side, cells.
    #[arg(long, default_value_t = 8)]
    pub obstacle_max: u32,
    /// Planners (repeatable). Default: every registered graph-search planner that runs on
    /// the sweep's maps (sampling and reactive planners can be named explicitly).
    #[arg(long = "algorithm", value_name = "NAME")]
    pub algorithms: Vec<String>,
    /// Seed of the map generator.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output folder for `sweep.csv`, `sweep_time.{svg,png}`, `sweep_nodes.{svg,png}`.
    #[arg(long, default_value = "target/sweep")]
    pub out: PathBuf,
}

/// A random map of side `n` and a query on it.
///
/// # Errors
/// When the parameters leave no room for a query (density too high).
pub fn random_map(n: u32, density: f64, sides: (u32, u32), rng: &mut Mix) -> anyhow::Result<(Grid2, Cell2, Cell2)> {
    let mut grid = Grid2::new(n, n)?;
    let target = (density * f64::from(n) * f64::from(n)) as usize;
    let mut guard = 0;
    while grid.n_blocked() < target && guard < 100_000 {
        guard += 1;
        let w = rng.range(sides.0 as usize, sides.1 as usize) as u32;
        let h = rng.range(sides.0 as usize, sides.1 as usize) as u32;
        let x0 = rng.range(0, (n - 1) as usize) as u32;
        let y0 = rng.range(0, (n - 1) as usize) as u32;
        for y in y0..y0.saturating_add(h).min(n) {
            for x in x0..x0.saturating_add(w).min(n) {
                grid.set_blocked(Cell2::new(x, y), true);
            }
        }
    }
    for _ in 0..1000 {
        let s = Cell2::new(rng.range(0, (n - 1) as usize) as u32, rng.range(0, (n - 1) as usize) as u32);
        if grid.is_blocked(s) {
            continue;
        }
        let reach = reachable(&grid, s);
        for _ in 0..100 {
            let g = Cell2::new(rng.range(0, (n - 1) as usize) as u32, rng.range(0, (n - 1) as usize) as u32);
            let far = (f64::from(s.x) - f64::from(g.x)).hypot(f64::from(s.y) - f64::from(g.y)) >= f64::from(n) / 2.0;
            if far && reach[grid.index(g)] {
                return Ok((grid, s, g));
            }
        }
    }
    anyhow::bail!("no start/goal pair found on a {n}x{n} map at density {density}: lower --density")
}

fn reachable(grid: &Grid2, s: Cell2) -> Vec<bool> {
    let mut seen = vec![false; grid.n_cells()];
    let mut q = VecDeque::from([grid.index(s)]);
    seen[grid.index(s)] = true;
    while let Some(i) = q.pop_front() {
        grid.for_each_neighbor(i, Movement2::FOUR, |j, _| {
            if !seen[j] {
                seen[j] = true;
                q.push_back(j);
            }
        });
    }
    seen
}

fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len().max(1) as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    (mean, var.sqrt())
}

/// Runs `sweep`.
///
/// # Errors
/// Bad parameters, unknown planners, unwritable output.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    if !(0.0..=0.6).contains(&args.density) {
        anyhow::bail!("--density {} is not in [0, 0.6]", args.density);
    }
    if args.obstacle_min == 0 || args.obstacle_max < args.obstacle_min {
        anyhow::bail!(
            "--obstacle-min {} / --obstacle-max {}: need 1 <= min <= max",
            args.obstacle_min,
            args.obstacle_max
        );
    }
    if args.sizes.iter().any(|&n| n < 4) || args.maps == 0 {
        anyhow::bail!("--sizes must be >= 4 cells and --maps >= 1");
    }
    if let Some(n) = args.sizes.iter().find(|&&n| MAX_SIZE < n) {
        anyhow::bail!("--sizes {n}: at most {MAX_SIZE} cells a side");
    }
    if MAX_SIZE < args.obstacle_max {
        anyhow::bail!("--obstacle-max {}: at most {MAX_SIZE} cells", args.obstacle_max);
    }
    if MAX_MAPS < args.maps {
        anyhow::bail!("--maps {}: at most {MAX_MAPS} maps per size", args.maps);
    }
    let names: Vec<String> = if args.algorithms.is_empty() {
        pp_facade::planners()
            .iter()
            .filter(|p| p.family == "graph-search" && p.applies_to.contains(&pp_facade::SpaceKind::Grid))
            .map(|p| p.name.to_owned())
            .collect()
    } else {
        args.algorithms.clone()
    };
    for n in &names {
        pp_facade::planner(n)?;
    }
    let mut rng = Mix(args.seed);
    // samples[planner][size] = (times ms, nodes explored)
    let mut samples: Vec<Vec<(Vec<f64>, Vec<f64>)>> =
        vec![vec![(Vec::new(), Vec::new()); args.sizes.len()]; names.len()];
    let bar = indicatif::ProgressBar::new((args.sizes.len() * args.maps) as u64);
    for (si, &n) in args.sizes.iter().enumerate() {
        for m in 0..args.maps {
            let (grid, s, g) = random_map(n, args.density, (args.obstacle_min, args.obstacle_max), &mut rng)?;
            let scenario = Scenario::from_grid(&format!("random{n}-{m}"), grid, Movement2::EIGHT, vec![(s, g)])?;
            for (pi, name) in names.iter().enumerate() {
                let r = pp_facade::run(&scenario, 0, name, &RunOptions::default())?;
                samples[pi][si].0.push(r.time_us / 1e3);
                samples[pi][si].1.push(r.nodes_explored as f64);
            }
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let mut csv = String::from("algorithm,size,maps,time_ms_mean,time_ms_std,nodes_mean,nodes_std\n");
    let mut time_series = Vec::new();
    let mut node_series = Vec::new();
    println!(
        "{:<22} {:>6} {:>12} {:>12} {:>14} {:>14}",
        "algorithm", "size", "time_ms", "time_std", "nodes", "nodes_std"
    );
    for (pi, name) in names.iter().enumerate() {
        let mut tp = Vec::new();
        let mut np = Vec::new();
        for (si, &n) in args.sizes.iter().enumerate() {
            let (tm, ts) = mean_std(&samples[pi][si].0);
            let (nm, ns) = mean_std(&samples[pi][si].1);
            let _ = writeln!(csv, "{name},{n},{},{tm:.6},{ts:.6},{nm:.3},{ns:.3}", args.maps);
            println!("{name:<22} {n:>6} {tm:>12.4} {ts:>12.4} {nm:>14.1} {ns:>14.1}");
            tp.push(SeriesPoint { x: f64::from(n), y: tm.max(1e-4), spread: Some(ts) });
            np.push(SeriesPoint { x: f64::from(n), y: nm.max(1.0), spread: Some(ns) });
        }
        time_series.push(Series { name: name.clone(), points: tp });
        node_series.push(Series { name: name.clone(), points: np });
    }
    std::fs::write(args.out.join("sweep.csv"), csv).context("writing sweep.csv")?;
    let plot = |title: &str, y: &str| PlotOptions {
        title: title.to_owned(),
        x_label: "map side (cells)".to_owned(),
        y_label: y.to_owned(),
        x_log: true,
        y_log: true,
        spread: Spread::ErrorBars,
        ..PlotOptions::default()
    };
    let t = plot("planning time against map size", "time (ms), mean ± std");
    let nd = plot("nodes explored against map size", "nodes explored, mean ± std");
    pp_viz::write_line_chart_svg(&args.out.join("sweep_time.svg"), &time_series, &t)?;
    pp_viz::write_line_chart_png(&args.out.join("sweep_time.png"), &time_series, &t)?;
    pp_viz::write_line_chart_svg(&args.out.join("sweep_nodes.svg"), &node_series, &nd)?;
    pp_viz::write_line_chart_png(&args.out.join("sweep_nodes.png"), &node_series, &nd)?;
    eprintln!("wrote sweep.csv and sweep_{{time,nodes}}.{{svg,png}} in {}", args.out.display());
    Ok(std::process::ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_maps_have_the_density_and_a_reachable_far_query() {
        let mut rng = Mix(3);
        for n in [25, 60] {
            let (grid, s, g) = random_map(n, 0.3, (1, 6), &mut rng).unwrap();
            let density = grid.n_blocked() as f64 / grid.n_cells() as f64;
            assert!((0.3..0.3 + 36.0 / f64::from(n * n) + 1e-9).contains(&density), "density {density}");
            assert!(reachable(&grid, s)[grid.index(g)]);
            assert!((f64::from(s.x) - f64::from(g.x)).hypot(f64::from(s.y) - f64::from(g.y)) >= f64::from(n) / 2.0);
        }
    }

    #[test]
    fn sweep_writes_csv_and_plots() {
        let out = std::env::temp_dir().join(format!("pp-sweep-test-{}", std::process::id()));
        let args = Args {
            sizes: vec![20, 40],
            maps: 3,
            density: 0.2,
            obstacle_min: 1,
            obstacle_max: 4,
            algorithms: vec!["astar".into(), "dijkstra".into()],
            seed: 1,
            out: out.clone(),
        };
        run(&args).unwrap();
        let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
        assert_eq!(csv.lines().count(), 1 + 2 * 2);
        // A* never explores more than Dijkstra on the same maps.
        let nodes = |alg: &str, size: &str| -> f64 {
            let line = csv.lines().find(|l| l.starts_with(&format!("{alg},{size},"))).unwrap();
            line.split(',').nth(5).unwrap().parse().unwrap()
        };
        assert!(nodes("astar", "40") <= nodes("dijkstra", "40"));
        let png = std::fs::read(out.join("sweep_time.png")).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let svg = std::fs::read_to_string(out.join("sweep_nodes.svg")).unwrap();
        roxmltree::Document::parse(&svg).unwrap();
        std::fs::remove_dir_all(&out).unwrap();
        assert!(run(&Args { density: 0.9, ..args.clone() }).is_err());
        // Issue 17: zero and huge values are errors naming the flag, not panics or hours.
        let err = |a: Args| run(&a).unwrap_err().to_string();
        assert_eq!(err(Args { maps: 0, ..args.clone() }), "--sizes must be >= 4 cells and --maps >= 1");
        assert_eq!(
            err(Args { sizes: vec![20, 1 << 20], ..args.clone() }),
            "--sizes 1048576: at most 4096 cells a side"
        );
        assert_eq!(
            err(Args { obstacle_max: u32::MAX, ..args.clone() }),
            "--obstacle-max 4294967295: at most 4096 cells"
        );
        assert!(err(Args { density: f64::NAN, ..args }).contains("--density NaN"));
    }
}
