//! Certified arm motion checking against the π/100 resolution, in the same run, on the arm
//! fixtures (the seed arm5 scene and the other shapes of `tests/common/arm.rs`).
//!
//! For each problem:
//! - **per motion check**: the motions RRT-Connect asks about (recorded from a few runs) are
//!   checked by both forms, alternating passes, best pass kept: ns per check, geometric queries
//!   per check, and how many motions the resolution form accepts that the certified form refuses
//!   (and the reverse, which must be 0: certified free implies every pose free);
//! - **RRT-Connect** (step π/25) with each form over the same seeds, alternating which runs
//!   first: median time to first solution and median collision checks, and how many returned
//!   paths an independent dense oracle (poses every 1e-3 rad) finds colliding.
//!
//! Run: `cargo bench -p pp-sampling --bench arm_motion` (seeds `PP_ARM_SEEDS`, default 51;
//! timing passes `PP_ARM_PASSES`, default 5; `PP_ARM_ONLY=NAME` runs one problem). Without
//! `--bench` (as under `cargo test --benches`) it runs 2 seeds and 1 pass as a smoke test.
//!
//! Instruction counts (load-independent, under `valgrind --tool=callgrind`):
//! `PP_ARM_FORM=certified` or `resolution` checks the recorded motions once with that form and
//! stops, `none` stops after recording (to subtract); `rrt-certified` or `rrt-resolution` runs
//! RRT-Connect to its first solution on seeds `0..PP_ARM_SEEDS` with that form.
//! `PP_ARM_PERSEED=1` prints each seed's RRT-Connect times and iterations for both forms.

#[path = "../tests/common/mod.rs"]
mod common;

use std::cell::RefCell;
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Instant;

use common::arm::{ArmProblem, problems};
use pp_sampling::{ArmSpace, RrtConnectConfig, SamplingResult, StateSpace, rrt_connect};

/// Wraps a space and records every motion it is asked about.
struct Recorder<'a, S, const N: usize> {
    space: &'a S,
    motions: RefCell<Vec<([f64; N], [f64; N])>>,
}

impl<S: StateSpace<N>, const N: usize> StateSpace<N> for Recorder<'_, S, N> {
    fn bounds(&self) -> ([f64; N], [f64; N]) {
        self.space.bounds()
    }
    fn is_valid(&self, s: &[f64; N]) -> bool {
        self.space.is_valid(s)
    }
    fn motion_valid(&self, a: &[f64; N], b: &[f64; N]) -> bool {
        self.motions.borrow_mut().push((*a, *b));
        self.space.motion_valid(a, b)
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn env(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let seeds = if full { env("PP_ARM_SEEDS", 51) } else { 2 };
    let passes = if full { env("PP_ARM_PASSES", 5) } else { 1 };
    println!("certified vs resolution pi/100; RRT-Connect step pi/25; {seeds} seeds, best of {passes} timing passes");
    println!(
        "{:<15} {:>7} {:>10} {:>10} {:>6} {:>8} {:>8} {:>9} {:>10} {:>10} {:>6} {:>8} {:>8} {:>8}",
        "problem",
        "motions",
        "cert ns",
        "res ns",
        "c/r",
        "cert q",
        "res q",
        "res-only",
        "cert 1st",
        "res 1st",
        "c/r",
        "cert bad",
        "res bad",
        "solved"
    );
    let only = std::env::var("PP_ARM_ONLY").ok();
    for p in problems().into_iter().filter(|p| only.as_deref().is_none_or(|o| o == p.name)) {
        match p.start.len() {
            3 => run::<3>(&p, seeds, passes),
            4 => run::<4>(&p, seeds, passes),
            5 => run::<5>(&p, seeds, passes),
            6 => run::<6>(&p, seeds, passes),
            7 => run::<7>(&p, seeds, passes),
            n => panic!("no dispatch for {n} joints"),
        }
    }
}

fn path_bad<const N: usize>(p: &ArmProblem, r: &SamplingResult<N>) -> bool {
    r.path.as_ref().is_some_and(|path| path.states.windows(2).any(|w| !p.oracle.motion_free(&w[0], &w[1], 1e-3)))
}

fn run<const N: usize>(p: &ArmProblem, seeds: u64, passes: u64) {
    let (arm, world) = p.oracle.to_pp();
    let certified = ArmSpace::<N>::new(&arm, &world).unwrap();
    let resolution = ArmSpace::<N>::with_resolution(&arm, &world, PI / 100.0).unwrap();
    let start: [f64; N] = p.start.clone().try_into().unwrap();
    let goal: [f64; N] = p.goal.clone().try_into().unwrap();
    let config = RrtConnectConfig { step: Some(PI / 25.0), ..Default::default() };

    // The motions RRT-Connect asks about, from a few seeds of the resolution form.
    let recorder = Recorder { space: &resolution, motions: RefCell::new(Vec::new()) };
    for seed in 0..seeds.min(5) {
        let _ = rrt_connect(&recorder, start, goal, &config, 1000 + seed);
    }
    let motions = recorder.motions.into_inner();
    let (mut res_only, mut cert_only) = (0, 0);
    for (a, b) in &motions {
        match (certified.motion_valid(a, b), resolution.motion_valid(a, b)) {
            (false, true) => res_only += 1,
            (true, false) => cert_only += 1,
            _ => {}
        }
    }
    assert_eq!(cert_only, 0, "{}: certified accepted a motion the resolution form refused", p.name);
    // Instruction counts (`PP_ARM_FORM`, see the module docs): counts, unlike times, do not
    // depend on the machine's load.
    if let Ok(form) = std::env::var("PP_ARM_FORM") {
        let n = match form.as_str() {
            "certified" => {
                // A new world: the certified check's pose cache starts empty, as in a planner.
                let (arm, world) = p.oracle.to_pp();
                let fresh = ArmSpace::<N>::new(&arm, &world).unwrap();
                motions.iter().filter(|(a, b)| fresh.motion_valid(black_box(a), black_box(b))).count()
            }
            "resolution" => motions.iter().filter(|(a, b)| resolution.motion_valid(black_box(a), black_box(b))).count(),
            // RRT-Connect to its first solution on seeds 0..PP_ARM_SEEDS with one form (fresh
            // world per run): the planner-level cost, in instructions.
            "rrt-certified" | "rrt-resolution" => {
                let mut solved = 0;
                for seed in 0..seeds {
                    let (seed_arm, seed_world) = p.oracle.to_pp();
                    let fresh = ArmSpace::<N>::new(&seed_arm, &seed_world).unwrap();
                    let space = if form == "rrt-certified" { &fresh } else { &resolution };
                    solved += usize::from(rrt_connect(space, start, goal, &config, seed).unwrap().path.is_some());
                }
                solved
            }
            _ => 0, // the recording alone, to subtract
        };
        println!("{} {form}: {n} of {} motions valid", p.name, motions.len());
        return;
    }
    let time = |space: &ArmSpace<'_, N>| {
        let t = Instant::now();
        let n = motions.iter().filter(|(a, b)| space.motion_valid(black_box(a), black_box(b))).count();
        black_box(n);
        t.elapsed().as_nanos() as f64 / motions.len().max(1) as f64
    };
    // Each certified pass gets a new world, so its pose cache starts empty as in a planner
    // (a pass over the same motions would otherwise find the last pass's poses remembered).
    let time_certified = || {
        let (arm, world) = p.oracle.to_pp();
        time(&ArmSpace::<N>::new(&arm, &world).unwrap())
    };
    let (mut cert_ns, mut res_ns) = (f64::INFINITY, f64::INFINITY);
    for pass in 0..passes {
        if pass % 2 == 0 {
            cert_ns = cert_ns.min(time_certified());
            res_ns = res_ns.min(time(&resolution));
        } else {
            res_ns = res_ns.min(time(&resolution));
            cert_ns = cert_ns.min(time_certified());
        }
    }
    // Queries per motion check (one pass over the motions).
    let per_check = |space: &ArmSpace<'_, N>| {
        space.reset_counts();
        for (a, b) in &motions {
            space.motion_valid(a, b);
        }
        space.counts().queries() as f64 / motions.len().max(1) as f64
    };
    let (fresh_arm, fresh_world) = p.oracle.to_pp();
    let (cert_q, res_q) = (per_check(&ArmSpace::<N>::new(&fresh_arm, &fresh_world).unwrap()), per_check(&resolution));

    // RRT-Connect, both forms on the same seeds, alternating which goes first.
    let (mut cert_first, mut res_first) = (Vec::new(), Vec::new());
    let (mut cert_bad, mut res_bad, mut solved) = (0, 0, 0);
    for seed in 0..seeds {
        let run_one = |space: &ArmSpace<'_, N>| rrt_connect(space, start, goal, &config, seed).unwrap();
        // A new world per run, for both forms: no pose is remembered from another seed's run
        // (the certified pose cache), and each form starts with a world of its own, built
        // just before it runs.
        let certified_run = || {
            let (seed_arm, seed_world) = p.oracle.to_pp();
            run_one(&ArmSpace::<N>::new(&seed_arm, &seed_world).unwrap())
        };
        let resolution_run = || {
            let (seed_arm, seed_world) = p.oracle.to_pp();
            run_one(&ArmSpace::<N>::with_resolution(&seed_arm, &seed_world, PI / 100.0).unwrap())
        };
        let (c, r) = if seed % 2 == 0 {
            let c = certified_run();
            (c, resolution_run())
        } else {
            let r = resolution_run();
            (certified_run(), r)
        };
        if std::env::var("PP_ARM_PERSEED").is_ok() {
            println!(
                "seed {seed}: cert {:?} us it {:?}, res {:?} us it {:?}",
                c.stats.first_solution_us,
                c.stats.first_solution_iteration,
                r.stats.first_solution_us,
                r.stats.first_solution_iteration
            );
        }
        if let Some(t) = c.stats.first_solution_us {
            cert_first.push(t as f64);
        }
        if let Some(t) = r.stats.first_solution_us {
            res_first.push(t as f64);
        }
        solved += u32::from(c.path.is_some());
        cert_bad += u32::from(path_bad(p, &c));
        res_bad += u32::from(path_bad(p, &r));
    }
    let (cf, rf) = (median(cert_first), median(res_first));
    println!(
        "{:<15} {:>7} {:>10.0} {:>10.0} {:>6.2} {:>8.1} {:>8.1} {:>9} {:>10.0} {:>10.0} {:>6.2} {:>8} {:>8} {:>5}/{}",
        p.name,
        motions.len(),
        cert_ns,
        res_ns,
        cert_ns / res_ns,
        cert_q,
        res_q,
        res_only,
        cf,
        rf,
        cf / rf,
        cert_bad,
        res_bad,
        solved,
        seeds
    );
}
