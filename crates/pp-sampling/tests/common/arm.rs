//! Test-only planar N-link arm: an independent oracle (own forward kinematics, own
//! capsule-versus-rectangle, -circle and -polygon distances, own link-versus-link distance) on
//! plain data, the seed scene and arm problems of other shapes. The oracle uses nothing from pp;
//! [`ArmOracle::to_pp`] builds the same scene as pp-geometry values for the product under test.
//! pp-geometry's arm tests include this file too (by path).

use std::f64::consts::PI;

use pp_geometry::{JointLimits, PlanarArm, World2};

/// Independent oracle for a planar arm among rectangles, circles and simple polygons.
#[derive(Debug, Clone, Default)]
pub struct ArmOracle {
    pub base: [f64; 2],
    pub links: Vec<f64>,
    pub link_radius: f64,
    pub limits: (f64, f64),
    pub rects: Vec<([f64; 2], [f64; 2])>,
    pub circles: Vec<([f64; 2], f64)>,
    /// Simple polygons, either orientation, solid.
    pub polygons: Vec<Vec<[f64; 2]>>,
    /// Non-adjacent links must keep apart (distance > 2 · link_radius).
    pub self_collision: bool,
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

/// Distance between segments a-b and c-d: 0 if they cross properly, otherwise the least of the
/// four endpoint-to-segment distances (touching shows up as an endpoint at distance 0).
pub fn segment_segment(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    if segments_cross(a, b, c, d) {
        return 0.0;
    }
    point_segment(a, c, d).min(point_segment(b, c, d)).min(point_segment(c, a, b)).min(point_segment(d, a, b))
}

/// Distance from segment a-b to the closed rectangle (0 when they meet).
fn segment_rect(a: [f64; 2], b: [f64; 2], lo: [f64; 2], hi: [f64; 2]) -> f64 {
    let inside = |p: [f64; 2]| p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1];
    if inside(a) || inside(b) {
        return 0.0;
    }
    let c = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
    (0..4).map(|k| segment_segment(a, b, c[k], c[(k + 1) % 4])).fold(f64::INFINITY, f64::min)
}

/// Crossing-number point in polygon (boundary points may go either way; callers also take the
/// distance to the edges, which is 0 there).
fn point_in_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> bool {
    let mut inside = false;
    let mut j = poly.len() - 1;
    for i in 0..poly.len() {
        let (a, b) = (poly[j], poly[i]);
        if (a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// Distance from segment a-b to the solid polygon.
fn segment_polygon(a: [f64; 2], b: [f64; 2], poly: &[[f64; 2]]) -> f64 {
    if point_in_polygon(a, poly) || point_in_polygon(b, poly) {
        return 0.0;
    }
    let n = poly.len();
    (0..n).map(|k| segment_segment(a, b, poly[k], poly[(k + 1) % n])).fold(f64::INFINITY, f64::min)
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

    /// Least clearance of the pose: over links and obstacles, distance minus the radius; over
    /// non-adjacent link pairs (self-collision on), distance minus twice the radius. `-inf`
    /// outside the joint limits, `+inf` with nothing to hit. The pose is free iff this is > 0.
    pub fn pose_clearance(&self, q: &[f64]) -> f64 {
        if q.iter().any(|t| !(*t >= self.limits.0 && *t <= self.limits.1)) {
            return f64::NEG_INFINITY;
        }
        let mut j = [[0.0; 2]; 16];
        let n = self.joints(q, &mut j);
        let r = self.link_radius;
        let mut best = f64::INFINITY;
        for s in j[..n].windows(2) {
            let (a, b) = (s[0], s[1]);
            for (lo, hi) in &self.rects {
                best = best.min(segment_rect(a, b, *lo, *hi) - r);
            }
            for (c, rc) in &self.circles {
                best = best.min(point_segment(*c, a, b) - rc - r);
            }
            for poly in &self.polygons {
                best = best.min(segment_polygon(a, b, poly) - r);
            }
        }
        if self.self_collision {
            for i in 0..n - 1 {
                for k in i + 2..n - 1 {
                    best = best.min(segment_segment(j[i], j[i + 1], j[k], j[k + 1]) - 2.0 * r);
                }
            }
        }
        best
    }

    /// Joint limits respected and no contact (see [`ArmOracle::pose_clearance`]).
    pub fn pose_free(&self, q: &[f64]) -> bool {
        self.pose_clearance(q) > 0.0
    }

    /// Least pose clearance over poses along the joint-space segment at most `resolution` apart
    /// (largest joint change), both ends included.
    pub fn motion_clearance(&self, a: &[f64], b: &[f64], resolution: f64) -> f64 {
        let span = a.iter().zip(b).map(|(x, y)| (y - x).abs()).fold(0.0, f64::max);
        let n = (span / resolution).ceil().max(1.0) as usize;
        let mut q = [0.0; 16];
        let mut best = f64::INFINITY;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                q[i] = if k == n { *y } else { x + (y - x) * t };
            }
            best = best.min(self.pose_clearance(&q[..a.len()]));
            if best <= 0.0 {
                return best;
            }
        }
        best
    }

    /// Poses along the joint-space segment, at most `resolution` apart (largest joint change),
    /// all free.
    pub fn motion_free(&self, a: &[f64], b: &[f64], resolution: f64) -> bool {
        self.motion_clearance(a, b, resolution) > 0.0
    }
}

/// The seed scene (fixtures/scenarios/arm5.toml): a 5-link arm (links 1 m, radius 0.05 m,
/// joints in [-π, π]) at the origin, curled up on the right; it must swing over to the left,
/// curling past a post above the base (joint 1 has to pass π/2, the limits forbid going round
/// below), among three more boxes.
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
        ..ArmOracle::default()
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

impl ArmOracle {
    /// The same scene as pp-geometry's arm and world (bounds [-8, 8]², which do not limit links).
    pub fn to_pp(&self) -> (PlanarArm, World2) {
        let arm = PlanarArm::new(
            self.base,
            &self.links,
            JointLimits::All([self.limits.0, self.limits.1]),
            self.link_radius,
            self.self_collision,
        )
        .unwrap();
        let mut b = World2::builder([-8.0, -8.0, 8.0, 8.0]);
        for (lo, hi) in &self.rects {
            b = b.rect(*lo, *hi);
        }
        for (c, r) in &self.circles {
            b = b.circle(*c, *r);
        }
        for p in &self.polygons {
            b = b.polygon(p);
        }
        (arm, b.build().unwrap())
    }
}

/// An arm planning problem: the scene, start and goal joint angles.
#[derive(Debug, Clone)]
pub struct ArmProblem {
    pub name: &'static str,
    pub oracle: ArmOracle,
    pub start: Vec<f64>,
    pub goal: Vec<f64>,
}

/// The seed scene as a problem (it is fixtures/scenarios/arm5.toml).
pub fn arm5() -> ArmProblem {
    ArmProblem { name: "arm5", oracle: seed_scene(), start: START.to_vec(), goal: GOAL.to_vec() }
}

/// Three long links (2.5, 2, 1.5 m, radius 0.1) that must tuck under a post 0.2 m above the
/// first link's reach to swing from the right to the left.
pub fn long_links() -> ArmProblem {
    ArmProblem {
        name: "long_links",
        oracle: ArmOracle {
            links: vec![2.5, 2.0, 1.5],
            link_radius: 0.1,
            limits: (-PI, PI),
            rects: vec![([-0.4, 2.8], [0.4, 8.0]), ([3.0, -4.5], [4.5, -3.0])],
            circles: vec![([-4.5, -1.5], 0.8)],
            ..ArmOracle::default()
        },
        start: vec![0.0, 0.6, 0.6],
        goal: vec![3.0, -0.6, -0.6],
    }
}

/// Four 1 m links (radius 0.05) curled up on the left that must reach straight through a slot
/// 0.44 m wide in a wall 2.2 m away (0.17 m of clearance on each side of a centred link).
pub fn narrow_slot() -> ArmProblem {
    ArmProblem {
        name: "narrow_slot",
        oracle: ArmOracle {
            links: vec![1.0; 4],
            link_radius: 0.05,
            limits: (-PI, PI),
            rects: vec![([2.2, -6.0], [2.5, -0.22]), ([2.2, 0.22], [2.5, 6.0])],
            ..ArmOracle::default()
        },
        start: vec![1.5, 0.8, 0.8, 0.8],
        goal: vec![0.0; 4],
    }
}

/// Six 0.8 m links (radius 0.06) with self-collision on, curled one way, to curl the other way
/// past two discs above and below the base.
pub fn self_collision() -> ArmProblem {
    ArmProblem {
        name: "self_collision",
        oracle: ArmOracle {
            links: vec![0.8; 6],
            link_radius: 0.06,
            limits: (-PI, PI),
            rects: vec![([3.5, -0.5], [4.5, 0.5])],
            circles: vec![([0.0, 2.6], 0.6), ([0.0, -2.6], 0.6)],
            self_collision: true,
            ..ArmOracle::default()
        },
        start: vec![0.0, 0.8, 0.8, 0.8, 0.8, 0.8],
        goal: vec![PI, -0.8, -0.8, -0.8, -0.8, -0.8],
    }
}

/// Seven 0.6 m links (radius 0.04) among a concave L, a triangle, a disc and a box.
pub fn seven_links_polygons() -> ArmProblem {
    ArmProblem {
        name: "seven_polygons",
        oracle: ArmOracle {
            links: vec![0.6; 7],
            link_radius: 0.04,
            limits: (-PI, PI),
            rects: vec![([1.5, -3.0], [2.5, -2.0])],
            circles: vec![([0.2, 4.0], 0.5)],
            polygons: vec![
                vec![[2.0, 0.8], [3.5, 0.8], [3.5, 1.3], [2.5, 1.3], [2.5, 2.3], [2.0, 2.3]],
                vec![[-2.8, 1.0], [-1.8, 1.2], [-2.5, 2.2]],
            ],
            ..ArmOracle::default()
        },
        start: vec![0.2, 0.4, 0.4, 0.4, 0.4, 0.4, 0.4],
        goal: vec![2.8, -0.4, -0.4, -0.4, -0.4, -0.4, -0.4],
    }
}

/// Every arm problem: the fixture and the other shapes.
pub fn problems() -> Vec<ArmProblem> {
    vec![arm5(), long_links(), narrow_slot(), self_collision(), seven_links_polygons()]
}
