//! Test-only planar N-link arm: an independent oracle (own forward kinematics, own
//! capsule-vs-rectangle distance) and a `StateSpace` written on it.

use std::f64::consts::PI;

/// Independent oracle for a planar arm: base, link lengths, link radius, rectangles.
pub struct ArmOracle {
    pub base: [f64; 2],
    pub links: Vec<f64>,
    pub link_radius: f64,
    pub limits: (f64, f64),
    pub rects: Vec<([f64; 2], [f64; 2])>,
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    let t = if l2 == 0.0 { 0.0 } else { (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0) };
    let q = [a[0] + ab[0] * t, a[1] + ab[1] * t];
    (p[0] - q[0]).hypot(p[1] - q[1])
}

fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let d1 = cross(sub(b, a), sub(c, a));
    let d2 = cross(sub(b, a), sub(d, a));
    let d3 = cross(sub(d, c), sub(a, c));
    let d4 = cross(sub(d, c), sub(b, c));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// Distance from segment a-b to the closed rectangle (0 when they meet).
fn segment_rect(a: [f64; 2], b: [f64; 2], lo: [f64; 2], hi: [f64; 2]) -> f64 {
    let inside = |p: [f64; 2]| p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1];
    if inside(a) || inside(b) {
        return 0.0;
    }
    let c = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
    let mut best = f64::INFINITY;
    for k in 0..4 {
        let (p, q) = (c[k], c[(k + 1) % 4]);
        if segments_cross(a, b, p, q) {
            return 0.0;
        }
        best = best.min(point_segment(a, p, q)).min(point_segment(b, p, q)).min(point_segment(p, a, b));
    }
    best
}

impl ArmOracle {
    /// Joint positions (base first) into `out`; returns how many (links + 1, at most 16).
    pub fn joints(&self, q: &[f64], out: &mut [[f64; 2]; 16]) -> usize {
        out[0] = self.base;
        let (mut angle, mut p) = (0.0, self.base);
        for (k, (l, t)) in self.links.iter().zip(q).enumerate() {
            angle += t;
            p = [p[0] + l * angle.cos(), p[1] + l * angle.sin()];
            out[k + 1] = p;
        }
        self.links.len() + 1
    }

    /// Joint limits respected and every link's capsule clear of every rectangle.
    pub fn pose_free(&self, q: &[f64]) -> bool {
        if q.iter().any(|t| *t < self.limits.0 || *t > self.limits.1) {
            return false;
        }
        let mut j = [[0.0; 2]; 16];
        let n = self.joints(q, &mut j);
        j[..n]
            .windows(2)
            .all(|s| self.rects.iter().all(|(lo, hi)| segment_rect(s[0], s[1], *lo, *hi) > self.link_radius))
    }

    /// Poses along the joint-space segment, at most `resolution` apart (largest joint change).
    pub fn motion_free(&self, a: &[f64], b: &[f64], resolution: f64) -> bool {
        let span = a.iter().zip(b).map(|(x, y)| (y - x).abs()).fold(0.0, f64::max);
        let n = (span / resolution).ceil().max(1.0) as usize;
        let mut q = [0.0; 16];
        (0..=n).all(|k| {
            let t = k as f64 / n as f64;
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                q[i] = x + (y - x) * t;
            }
            self.pose_free(&q[..a.len()])
        })
    }
}

/// The seed scene: a 5-link arm (links 1 m, radius 0.05 m, joints in [-π, π]) at the origin,
/// curled up on the right; it must swing over to the left, curling past a post above the base
/// (joint 1 has to pass π/2, the limits forbid going round below), among three more boxes.
pub fn seed_scene() -> ArmOracle {
    ArmOracle {
        base: [0.0, 0.0],
        links: vec![1.0; 5],
        link_radius: 0.05,
        limits: (-PI, PI),
        rects: vec![
            ([-0.3, 1.5], [0.3, 4.0]),
            ([1.5, -2.5], [2.5, -1.5]),
            ([-3.0, -1.5], [-2.0, -0.5]),
            ([3.0, 3.5], [4.0, 4.5]),
        ],
    }
}

/// Seed scene start: curled up on the right.
pub const START: [f64; 5] = [0.0, 0.3, 0.3, 0.3, 0.3];
/// Seed scene goal: curled up on the left.
pub const GOAL: [f64; 5] = [3.0, -0.3, -0.3, -0.3, -0.3];
/// The seed's motion-check resolution (largest joint change between checked poses).
pub const RESOLUTION: f64 = PI / 100.0;
/// The seed's RRT-Connect step.
pub const STEP: f64 = PI / 25.0;
