//! Dubins and Reeds–Shepp paths against an independent reference.
//!
//! The reference is this file's own brute force: every word shape of the families (CSC, CCC,
//! CCCC with equal middle arcs, CC(π/2)SC and its reversal, CC(π/2)SC(π/2)C, with every
//! left/right choice and every sign of the fixed π/2 arcs, a superset of the 48 words) is
//! solved numerically by Newton's method from several starts, with lengths of either sign
//! (reverse) for Reeds–Shepp and arcs wrapped into [0, 2π) with a non-negative line for
//! Dubins. Any root is a valid path to the goal, so the closed form's minimum may never be
//! longer than the shortest root; and the shortest root should usually equal it (Newton is
//! not guaranteed to find every root, so that half is a rate).
//!
//! The seed is `CURVES_SEED` from the environment, default 21.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use pp_geometry::dubins::{dubins_candidates, dubins_length, dubins_path};
use pp_geometry::reeds_shepp::{reeds_shepp_candidates, reeds_shepp_length, reeds_shepp_path};
use pp_geometry::se2::{CurveError, CurvePath, Gear, Pose2, Steer};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn seed() -> u64 {
    std::env::var("CURVES_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(21)
}

fn wrap(a: f64) -> f64 {
    let v = a.rem_euclid(TAU);
    if v > PI { v - TAU } else { v }
}

/// The test's own integration of one segment (unit radius): signed length `l`, curvature `k`.
fn step(p: [f64; 3], l: f64, k: f64) -> [f64; 3] {
    if k == 0.0 {
        [p[0] + l * p[2].cos(), p[1] + l * p[2].sin(), p[2]]
    } else {
        let t1 = p[2] + k * l;
        [p[0] + (t1.sin() - p[2].sin()) / k, p[1] - (t1.cos() - p[2].cos()) / k, t1]
    }
}

#[derive(Clone, Copy, Debug)]
enum Len {
    /// sign · parameter i
    Free(usize, f64),
    Fixed(f64),
}

#[derive(Clone, Debug)]
struct Shape {
    steers: Vec<f64>,
    lens: Vec<Len>,
}

fn lengths(shape: &Shape, p: [f64; 3]) -> ([f64; 5], usize) {
    let mut out = [0.0; 5];
    for (o, l) in out.iter_mut().zip(&shape.lens) {
        *o = match *l {
            Len::Free(i, s) => s * p[i],
            Len::Fixed(v) => v,
        };
    }
    (out, shape.lens.len())
}

/// End pose and Jacobian d(end)/d(params).
fn end_and_jacobian(shape: &Shape, p: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let (ls, n) = lengths(shape, p);
    let mut starts = [[0.0; 3]; 5];
    let mut pose = [0.0, 0.0, 0.0];
    for j in 0..n {
        starts[j] = pose;
        pose = step(pose, ls[j], shape.steers[j]);
    }
    let mut jac = [[0.0; 3]; 3]; // jac[row][col]
    for (j, len) in shape.lens.iter().enumerate() {
        let Len::Free(i, sign) = *len else { continue };
        let k = shape.steers[j];
        let s = starts[j];
        let col = if k == 0.0 {
            [s[2].cos(), s[2].sin(), 0.0]
        } else {
            let c = [s[0] - s[2].sin() / k, s[1] + s[2].cos() / k];
            [-k * (pose[1] - c[1]), k * (pose[0] - c[0]), k]
        };
        for r in 0..3 {
            jac[r][i] += sign * col[r];
        }
    }
    (pose, jac)
}

fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    if d.abs() < 1e-14 {
        return None;
    }
    let mut x = [0.0; 3];
    for (c, xc) in x.iter_mut().enumerate() {
        let mut m = a;
        for r in 0..3 {
            m[r][c] = b[r];
        }
        *xc = det(m) / d;
    }
    Some(x)
}

/// Newton's method from `p0`; the root's parameters if it converges.
fn newton(shape: &Shape, goal: [f64; 3], mut p: [f64; 3]) -> Option<[f64; 3]> {
    for _ in 0..ITERS {
        let (e, j) = end_and_jacobian(shape, p);
        let r = [e[0] - goal[0], e[1] - goal[1], wrap(e[2] - goal[2])];
        if r.iter().all(|v| v.abs() < 1e-12) {
            return Some(p);
        }
        let mut d = solve3(j, r)?;
        let big = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if big > 1.0 {
            d.iter_mut().for_each(|v| *v /= big);
        }
        for i in 0..3 {
            p[i] -= d[i];
        }
        if p.iter().any(|v| v.abs() > 60.0) {
            return None;
        }
    }
    None
}

const STEER_LR: [f64; 2] = [1.0, -1.0];

fn reeds_shepp_shapes() -> Vec<Shape> {
    let f = |i| Len::Free(i, 1.0);
    let mut out = Vec::new();
    for a in STEER_LR {
        for b in STEER_LR {
            out.push(Shape { steers: vec![a, 0.0, b], lens: vec![f(0), f(1), f(2)] }); // CSC
        }
        out.push(Shape { steers: vec![a, -a, a], lens: vec![f(0), f(1), f(2)] }); // CCC
        for s in [1.0, -1.0] {
            // CCCC, middle arcs of equal length
            out.push(Shape { steers: vec![a, -a, a, -a], lens: vec![f(0), f(1), Len::Free(1, s), f(2)] });
        }
        for c in STEER_LR {
            for q in [FRAC_PI_2, -FRAC_PI_2] {
                // CC(π/2)SC and its reversal C S C(π/2) C
                out.push(Shape { steers: vec![a, -a, 0.0, c], lens: vec![f(0), Len::Fixed(q), f(1), f(2)] });
                out.push(Shape { steers: vec![c, 0.0, -a, a], lens: vec![f(2), f(1), Len::Fixed(q), f(0)] });
            }
        }
        for q1 in [FRAC_PI_2, -FRAC_PI_2] {
            for q2 in [FRAC_PI_2, -FRAC_PI_2] {
                out.push(Shape {
                    steers: vec![a, -a, 0.0, a, -a],
                    lens: vec![f(0), Len::Fixed(q1), f(1), Len::Fixed(q2), f(2)],
                });
            }
        }
    }
    out
}

fn dubins_shapes() -> Vec<Shape> {
    let f = |i| Len::Free(i, 1.0);
    let mut out = Vec::new();
    for a in STEER_LR {
        for b in STEER_LR {
            out.push(Shape { steers: vec![a, 0.0, b], lens: vec![f(0), f(1), f(2)] });
        }
        out.push(Shape { steers: vec![a, -a, a], lens: vec![f(0), f(1), f(2)] });
    }
    out
}

const STARTS: [f64; 2] = [-1.5, 1.5];
const ITERS: usize = 25;

/// Shortest root over all shapes for the normalized goal. `forward_only`: arcs wrapped into
/// [0, 2π), lines must be ≥ 0.
fn brute_force(shapes: &[Shape], goal: [f64; 3], forward_only: bool) -> f64 {
    let mut best = f64::INFINITY;
    let d = goal[0].hypot(goal[1]);
    for shape in shapes {
        let line = shape.steers.iter().position(|&k| k == 0.0);
        for &a in &STARTS {
            for &b in &STARTS {
                for &c in &STARTS {
                    let mut p0 = [a, b, c];
                    // A line of about the goal distance is a good first guess.
                    if let Some(j) = line
                        && let Len::Free(i, _) = shape.lens[j]
                    {
                        p0[i] = if b > 0.0 { d } else { -d };
                    }
                    let Some(p) = newton(shape, goal, p0) else { continue };
                    let (ls, n) = lengths(shape, p);
                    let ls = &ls[..n];
                    let len: f64 = if forward_only {
                        if ls.iter().zip(&shape.steers).any(|(l, &k)| k == 0.0 && *l < -1e-12) {
                            continue;
                        }
                        ls.iter()
                            .zip(&shape.steers)
                            .map(|(l, &k)| if k == 0.0 { l.max(0.0) } else { l.rem_euclid(TAU) })
                            .sum()
                    } else {
                        ls.iter().map(|l| l.abs()).sum()
                    };
                    best = best.min(len);
                }
            }
        }
    }
    best
}

fn random_pair(rng: &mut ChaCha8Rng) -> (Pose2, Pose2, f64) {
    let scale = if rng.random_bool(0.5) { 3.0 } else { 15.0 };
    let mut pose = |s: f64| Pose2::new(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-PI..PI));
    let start = pose(scale);
    let goal = pose(scale);
    let radius = rng.random_range(0.5..3.0);
    (start, goal, radius)
}

fn normalized(start: Pose2, goal: Pose2, r: f64) -> [f64; 3] {
    let (dx, dy) = (goal.x - start.x, goal.y - start.y);
    let (s, c) = start.theta.sin_cos();
    [(c * dx + s * dy) / r, (-s * dx + c * dy) / r, wrap(goal.theta - start.theta)]
}

/// The path's end pose recomputed by the test's own integration of its segments.
fn integrate_end(p: &CurvePath) -> Pose2 {
    let r = p.radius();
    let mut q = [p.start().x / r, p.start().y / r, p.start().theta];
    for s in p.segments() {
        q = step(q, s.gear.sign() * s.length / r, s.steer.sign());
    }
    Pose2::new(q[0] * r, q[1] * r, q[2])
}

fn check_path(p: &CurvePath, start: Pose2, goal: Pose2, forward_only: bool) {
    assert!(p.start().error(start) < 1e-12);
    assert!(p.end().error(goal) < 1e-9, "end {:?} goal {:?} word {}", p.end(), goal, p.word());
    assert!(integrate_end(p).error(goal) < 1e-9, "integrated end {:?} goal {:?}", integrate_end(p), goal);
    let sum: f64 = p.segments().iter().map(|s| s.length).sum();
    assert!((sum - p.length()).abs() < 1e-9);
    assert!(p.segments().iter().all(|s| s.length > 0.0));
    if forward_only {
        assert!(p.segments().iter().all(|s| s.gear == Gear::Forward));
    }
    assert!(p.segments().len() <= if forward_only { 3 } else { 5 });
    assert!(p.cusps().len() <= 2, "{}", p.word());
}

const PAIRS: usize = 10_000;

#[test]
fn reeds_shepp_matches_brute_force_on_random_pairs() {
    let shapes = reeds_shepp_shapes();
    let mut rng = ChaCha8Rng::seed_from_u64(seed());
    let mut matched = 0;
    for k in 0..PAIRS {
        let (start, goal, r) = random_pair(&mut rng);
        let p = reeds_shepp_path(start, goal, r).unwrap();
        check_path(&p, start, goal, false);
        assert!((reeds_shepp_length(start, goal, r) - p.length()).abs() < 1e-12);
        let closed = p.length() / r;
        let brute = brute_force(&shapes, normalized(start, goal, r), false);
        assert!(closed <= brute + 1e-7, "pair {k}: brute force found {brute} < closed form {closed} ({})", p.word());
        if (closed - brute).abs() < 1e-7 {
            matched += 1;
        }
        // The metric is symmetric: the reversed path drives the same curve backwards.
        let back = reeds_shepp_length(goal, start, r);
        assert!((back - p.length()).abs() < 1e-7 * p.length().max(1.0), "pair {k}: {back} vs {}", p.length());
        assert!(p.length() >= (goal.x - start.x).hypot(goal.y - start.y) - 1e-9);
    }
    // Newton found the closed form's optimum on nearly every pair.
    eprintln!("reeds-shepp: brute force matched {matched} of {PAIRS}");
    assert!(matched * 100 >= PAIRS * 98, "only {matched} of {PAIRS} matched");
}

#[test]
fn dubins_matches_brute_force_on_random_pairs() {
    let shapes = dubins_shapes();
    let mut rng = ChaCha8Rng::seed_from_u64(seed() + 1);
    let mut matched = 0;
    for k in 0..PAIRS {
        let (start, goal, r) = random_pair(&mut rng);
        let p = dubins_path(start, goal, r).unwrap();
        check_path(&p, start, goal, true);
        assert!((dubins_length(start, goal, r) - p.length()).abs() < 1e-12);
        let closed = p.length() / r;
        let brute = brute_force(&shapes, normalized(start, goal, r), true);
        assert!(closed <= brute + 1e-7, "pair {k}: brute force found {brute} < closed form {closed} ({})", p.word());
        if (closed - brute).abs() < 1e-7 {
            matched += 1;
        }
        // Reversing is an extra freedom, never a longer path.
        assert!(reeds_shepp_length(start, goal, r) <= p.length() + 1e-9);
    }
    eprintln!("dubins: brute force matched {matched} of {PAIRS}");
    assert!(matched * 100 >= PAIRS * 98, "only {matched} of {PAIRS} matched");
}

#[test]
fn every_candidate_ends_at_the_goal() {
    let mut rng = ChaCha8Rng::seed_from_u64(seed() + 2);
    let (mut n_rs, mut n_dubins) = (0usize, 0usize);
    for _ in 0..2_000 {
        let (start, goal, r) = random_pair(&mut rng);
        for p in reeds_shepp_candidates(start, goal, r).unwrap() {
            check_path(&p, start, goal, false);
            n_rs += 1;
        }
        for (word, p) in dubins_candidates(start, goal, r).unwrap() {
            check_path(&p, start, goal, true);
            let letters: String = word.steers().iter().map(|s| s.letter()).collect();
            let path_letters: String = p.segments().iter().map(|s| s.steer.letter()).collect();
            // Zero-length segments are dropped, so the path's letters are a subsequence.
            let mut it = letters.chars();
            assert!(path_letters.chars().all(|c| it.any(|w| w == c)), "{letters} vs {path_letters}");
            n_dubins += 1;
        }
    }
    assert!(n_rs > 2_000 * 4 && n_dubins > 2_000 * 4, "{n_rs} {n_dubins}");
}

/// Every interpolated state lies on the curve: it matches a fine RK4 integration of the
/// car's equations with the segment controls, successive samples are continuous, and the
/// heading turns at most `1/R` per unit length.
#[test]
fn interpolated_states_lie_on_the_curve() {
    let mut rng = ChaCha8Rng::seed_from_u64(seed() + 3);
    for k in 0..300 {
        let (start, goal, r) = random_pair(&mut rng);
        let p = if k % 2 == 0 { reeds_shepp_path(start, goal, r) } else { dubins_path(start, goal, r) }.unwrap();
        // RK4 of dx/ds = g cos θ, dy/ds = g sin θ, dθ/ds = g κ.
        let h = p.radius() * 1e-3;
        let mut q = [start.x, start.y, start.theta];
        let mut s = 0.0;
        for seg in p.segments() {
            let (g, kappa) = (seg.gear.sign(), seg.steer.sign() / p.radius());
            let f = |q: [f64; 3]| [g * q[2].cos(), g * q[2].sin(), g * kappa];
            let n = (seg.length / h).ceil().max(1.0) as usize;
            let dh = seg.length / n as f64;
            for _ in 0..n {
                let k1 = f(q);
                let k2 = f([q[0] + 0.5 * dh * k1[0], q[1] + 0.5 * dh * k1[1], q[2] + 0.5 * dh * k1[2]]);
                let k3 = f([q[0] + 0.5 * dh * k2[0], q[1] + 0.5 * dh * k2[1], q[2] + 0.5 * dh * k2[2]]);
                let k4 = f([q[0] + dh * k3[0], q[1] + dh * k3[1], q[2] + dh * k3[2]]);
                for i in 0..3 {
                    q[i] += dh / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
                s += dh;
                let st = p.state_at(s);
                assert!(st.error(Pose2::new(q[0], q[1], q[2])) < 1e-8, "pair {k} s {s}: {st:?} vs {q:?}");
            }
        }
        assert!(Pose2::new(q[0], q[1], q[2]).error(goal) < 1e-8);
        let step = 0.05 * r;
        let poses = p.sample(step);
        assert_eq!(poses[0], p.start());
        assert_eq!(*poses.last().unwrap(), p.end());
        for w in poses.windows(2) {
            let ds = (w[0].x - w[1].x).hypot(w[0].y - w[1].y);
            assert!(ds <= step + 1e-9);
            assert!(wrap(w[1].theta - w[0].theta).abs() <= step / r + 1e-9);
        }
        // Each cusp is the end of a segment followed by one in the other gear.
        let mut ends = Vec::new();
        let mut acc = 0.0;
        for w in p.segments().windows(2) {
            acc += w[0].length;
            if w[0].gear != w[1].gear {
                ends.push(acc);
            }
        }
        let cusps = p.cusps();
        assert_eq!(cusps.len(), ends.len());
        for (c, e) in cusps.iter().zip(&ends) {
            assert!((c - e).abs() < 1e-9);
        }
    }
}

/// Values published elsewhere, and cases whose optimum is known in closed form.
#[test]
fn published_and_known_values() {
    let o = Pose2::new(0.0, 0.0, 0.0);
    // Dubins.jl test suite (a port of Andrew Walker's C library): (0,0,0) to (5,0,3), R = 1.
    assert!((dubins_length(o, Pose2::new(5.0, 0.0, 3.0), 1.0) - 8.2725).abs() < 1e-3);
    // qcraft's Reeds–Shepp unit test: (0,0,0) to (11.8, 7, -π/2) with curvature 0.17.
    let l = reeds_shepp_length(o, Pose2::new(11.8, 7.0, -FRAC_PI_2), 1.0 / 0.17);
    assert!((l - 20.00896).abs() < 1e-5, "{l}");
    // Heading change π needs arc length ≥ πR; the half circle achieves it.
    for r in [0.5, 1.0, 4.0] {
        let g = Pose2::new(0.0, 2.0 * r, PI);
        assert!((dubins_length(o, g, r) - PI * r).abs() < 1e-12);
        assert!((reeds_shepp_length(o, g, r) - PI * r).abs() < 1e-12);
    }
    // Straight ahead and straight back.
    assert!((dubins_length(o, Pose2::new(7.0, 0.0, 0.0), 2.0) - 7.0).abs() < 1e-12);
    let back = reeds_shepp_path(o, Pose2::new(-7.0, 0.0, 0.0), 2.0).unwrap();
    assert!((back.length() - 7.0).abs() < 1e-12);
    assert_eq!(back.word(), "S-");
    // Quarter turn right in reverse: heading +π/2, centre of the right circle at (0, -R).
    let g = Pose2::new(-1.0, -1.0, FRAC_PI_2);
    let p = reeds_shepp_path(o, g, 1.0).unwrap();
    assert!((p.length() - FRAC_PI_2).abs() < 1e-12);
    assert_eq!(p.word(), "R-");
    assert_eq!(p.segments()[0].steer, Steer::Right);
    // Same pose: length zero, no segments.
    assert_eq!(reeds_shepp_path(o, o, 1.0).unwrap().segments().len(), 0);
    assert_eq!(dubins_path(o, o, 1.0).unwrap().length(), 0.0);
}

#[test]
fn bad_input_is_a_typed_error() {
    let o = Pose2::new(0.0, 0.0, 0.0);
    assert_eq!(reeds_shepp_path(o, o, 0.0).unwrap_err(), CurveError::NonPositiveRadius { value: 0.0 });
    assert_eq!(dubins_path(o, o, -1.0).unwrap_err(), CurveError::NonPositiveRadius { value: -1.0 });
    let err = dubins_path(o, Pose2::new(0.0, f64::NAN, 0.0), 1.0).unwrap_err();
    assert!(matches!(err, CurveError::NonFinite { ref what, .. } if what == "goal y"), "{err}");
    let err = reeds_shepp_candidates(Pose2::new(0.0, 0.0, f64::INFINITY), o, 1.0).unwrap_err();
    assert!(err.to_string().contains("start theta"), "{err}");
    assert!(matches!(reeds_shepp_path(o, o, f64::NAN), Err(CurveError::NonFinite { .. })));
}
