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
//!
//! Cold starts (wall-clock, many interleaved rounds in one process): `PP_ARM_FORM=rounds`
//! runs RRT-Connect on seeds `0..PP_ARM_SEEDS` with both forms `PP_ARM_ROUNDS` times over, and
//! `PP_ARM_FORM=calls` times every motion check of such runs; `PP_ARM_FLUSH=data` evicts the
//! CPU caches before each run (see `flush`, `rounds` and `calls`).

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
    println!(
        "certified vs resolution pi/100; RRT-Connect step pi/25; {seeds} seeds, best of {passes} timing passes (c/r md: median of the passes' ratios)"
    );
    println!(
        "{:<15} {:>7} {:>10} {:>10} {:>6} {:>6} {:>8} {:>8} {:>9} {:>10} {:>10} {:>6} {:>8} {:>8} {:>8}",
        "problem",
        "motions",
        "cert ns",
        "res ns",
        "c/r",
        "c/r md",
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
    if std::env::var("PP_ARM_FORM").as_deref() == Ok("calls") {
        calls::<N>(p, &start, &goal, &config, seeds);
        return;
    }
    if std::env::var("PP_ARM_FORM").as_deref() == Ok("rounds") {
        rounds::<N>(p, &start, &goal, &config, seeds);
        return;
    }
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
    // Best pass of each form, and the median of the passes' ratios (each pass times both
    // forms back to back, so a change of the machine's speed between passes cancels).
    let (mut cert_ns, mut res_ns, mut ratios) = (f64::INFINITY, f64::INFINITY, Vec::new());
    for pass in 0..passes {
        let (c, r) = if pass % 2 == 0 {
            let c = time_certified();
            (c, time(&resolution))
        } else {
            let r = time(&resolution);
            (time_certified(), r)
        };
        (cert_ns, res_ns) = (cert_ns.min(c), res_ns.min(r));
        ratios.push(c / r);
    }
    let pass_ratio = median(ratios);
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
        "{:<15} {:>7} {:>10.0} {:>10.0} {:>6.2} {:>6.2} {:>8.1} {:>8.1} {:>9} {:>10.0} {:>10.0} {:>6.2} {:>8} {:>8} {:>5}/{}",
        p.name,
        motions.len(),
        cert_ns,
        res_ns,
        cert_ns / res_ns,
        pass_ratio,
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

/// Between runs in the `rounds` and `calls` modes (`PP_ARM_FLUSH`): `data` writes 8 MB (the
/// CPU's data and unified caches lose what the last run left, as after other work in a real
/// program), `oracle` runs the dense oracle on the start-goal segment (other code), anything
/// else nothing.
fn flush(p: &ArmProblem, start: &[f64], goal: &[f64]) {
    match std::env::var("PP_ARM_FLUSH").as_deref() {
        Ok("data") => {
            let mut buf = vec![1u8; 8 << 20];
            for i in (0..buf.len()).step_by(64) {
                buf[i] = buf[i].wrapping_add(1);
            }
            black_box(&buf);
        }
        Ok("oracle") => {
            black_box(p.oracle.motion_free(start, goal, 1e-3));
        }
        _ => {}
    }
}

/// `run` on a fresh world's space, certified or π/100.
fn one_run<const N: usize, T>(p: &ArmProblem, certified: bool, run: impl FnOnce(&ArmSpace<'_, N>) -> T) -> T {
    let (arm, world) = p.oracle.to_pp();
    let space = if certified {
        ArmSpace::<N>::new(&arm, &world).unwrap()
    } else {
        ArmSpace::<N>::with_resolution(&arm, &world, PI / 100.0).unwrap()
    };
    run(&space)
}

/// `PP_ARM_FORM=rounds`: RRT-Connect on seeds `0..seeds`, `PP_ARM_ROUNDS` times over
/// (default 20), both forms per seed with the order alternating by seed and round, each on a
/// fresh world after [`flush`]; prints the medians of the time to first solution over all
/// runs, and the median of the per-round ratios. `PP_ARM_WARM=1` first runs each form once on
/// another fresh world (same seed), untimed; `PP_ARM_ONLYFORM=cert|res` runs one form only (for
/// cache simulation under callgrind).
fn rounds<const N: usize>(p: &ArmProblem, start: &[f64; N], goal: &[f64; N], config: &RrtConnectConfig, seeds: u64) {
    let rounds = env("PP_ARM_ROUNDS", 20);
    let warm = std::env::var("PP_ARM_WARM").is_ok();
    let only_form = std::env::var("PP_ARM_ONLYFORM").ok();
    let (mut c_us, mut r_us, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    let one = |certified: bool, seed: u64| {
        one_run::<N, _>(p, certified, |space| rrt_connect(space, *start, *goal, config, seed).unwrap())
            .stats
            .first_solution_us
            .unwrap_or(u64::MAX) as f64
    };
    for round in 0..rounds {
        let (mut rc, mut rr) = (Vec::new(), Vec::new());
        for seed in 0..seeds {
            let mut go = |certified: bool| {
                if only_form.as_deref().is_some_and(|f| (f == "cert") != certified) {
                    return;
                }
                flush(p, start, goal);
                if warm {
                    one(certified, seed);
                }
                let t = one(certified, seed);
                if certified { rc.push(t) } else { rr.push(t) }
            };
            let first = (seed + round) % 2 == 0;
            go(first);
            go(!first);
        }
        let ratio = median(rc.clone()) / median(rr.clone());
        if std::env::var("PP_ARM_PERROUND").is_ok() {
            println!(
                "round {round}: cert {:.0} us, res {:.0} us, ratio {ratio:.3}",
                median(rc.clone()),
                median(rr.clone())
            );
        }
        ratios.push(ratio);
        c_us.extend(rc);
        r_us.extend(rr);
    }
    let (mc, mr) = (median(c_us), median(r_us));
    println!(
        "{} rounds {rounds} x {seeds} seeds{}: median first solution cert {mc:.0} us, res {mr:.0} us, ratio {:.3}; per-round ratio median {:.3}",
        p.name,
        if warm { " (warm)" } else { "" },
        mc / mr,
        median(ratios)
    );
}

/// Wraps a space and times each `motion_valid` call (ns, in call order).
struct Timer<'a, S> {
    space: &'a S,
    ns: RefCell<Vec<u64>>,
}

impl<S: StateSpace<N>, const N: usize> StateSpace<N> for Timer<'_, S> {
    fn bounds(&self) -> ([f64; N], [f64; N]) {
        self.space.bounds()
    }
    fn is_valid(&self, s: &[f64; N]) -> bool {
        self.space.is_valid(s)
    }
    fn motion_valid(&self, a: &[f64; N], b: &[f64; N]) -> bool {
        let t = Instant::now();
        let v = self.space.motion_valid(a, b);
        self.ns.borrow_mut().push(t.elapsed().as_nanos() as u64);
        v
    }
}

/// `PP_ARM_FORM=calls`: where a run's time goes. RRT-Connect on seeds `0..seeds`, both forms
/// per seed (alternating which runs first), each after [`flush`], every motion check timed:
/// per form the median over runs of the checks' total and of the rest of the time to a first
/// solution, and the median time of the k-th check of a run (k = 0, 1, 2, 3, 4–7, 8–15,
/// 16–63, 64+), which shows what a cold start costs.
fn calls<const N: usize>(p: &ArmProblem, start: &[f64; N], goal: &[f64; N], config: &RrtConnectConfig, seeds: u64) {
    let bucket = |k: usize| match k {
        0..=3 => k,
        4..=7 => 4,
        8..=15 => 5,
        16..=63 => 6,
        _ => 7,
    };
    let mut by_call: [Vec<Vec<f64>>; 2] = [vec![Vec::new(); 8], vec![Vec::new(); 8]];
    let (mut checks, mut rest) = ([Vec::new(), Vec::new()], [Vec::new(), Vec::new()]);
    for seed in 0..seeds {
        for certified in [seed % 2 == 0, seed % 2 == 1] {
            flush(p, start, goal);
            let (first, ns) = one_run::<N, _>(p, certified, |space| {
                let timer = Timer { space, ns: RefCell::new(Vec::new()) };
                let r = rrt_connect(&timer, *start, *goal, config, seed).unwrap();
                (r.stats.first_solution_us.unwrap_or(0) as f64, timer.ns.into_inner())
            });
            let form = usize::from(!certified);
            let total = ns.iter().sum::<u64>() as f64 / 1000.0;
            checks[form].push(total);
            rest[form].push(first - total);
            for (k, t) in ns.into_iter().enumerate() {
                by_call[form][bucket(k)].push(t as f64);
            }
        }
    }
    for (form, name) in [(0, "cert"), (1, "res")] {
        let per_call: Vec<String> = by_call[form].iter().map(|v| format!("{:.0}", median(v.clone()))).collect();
        println!(
            "{} {name}: median per run: motion checks {:.1} us, rest {:.1} us; median ns of check 0,1,2,3,4-7,8-15,16-63,64+: {}",
            p.name,
            median(checks[form].clone()),
            median(rest[form].clone()),
            per_call.join(" ")
        );
    }
}
