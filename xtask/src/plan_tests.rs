//! Tests of `plan`: every returned path checked by an independent model of the scenario's
//! obstacles, records and tables, and errors naming file and line.

use std::fmt::Write as _;
use std::path::Path;

use super::*;

/// The planners of the continuous 2D checks, in the order of the docs.
const ALGORITHMS: [&str; 9] = [
    "rrt",
    "rrt-star",
    "rrt-connect",
    "informed-rrt-star",
    "bit-star",
    "visibility-graph",
    "potential-field",
    "potential-field-escape",
    "navigation-function",
];

/// The sampling planners: the only ones that run on 3D worlds and arms.
const SAMPLING: [&str; 5] = ["rrt", "rrt-star", "rrt-connect", "informed-rrt-star", "bit-star"];

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/scenarios").join(name)
}

/// The path of a record, whatever its unit.
fn points_of(r: &Record) -> Vec<Vec<f64>> {
    r.path_cells.clone().or_else(|| r.path_rad.clone()).or_else(|| r.path_m.clone()).unwrap_or_default()
}

fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| (*s).to_owned()).collect()
}

/// An independent model of a 2D scenario's obstacles, read from the TOML text with its
/// own math (not World2's).
struct Oracle2 {
    bounds: [f64; 4],
    rects: Vec<[f64; 4]>,
    circles: Vec<[f64; 3]>,
    polygons: Vec<Vec<[f64; 2]>>,
    radius: f64,
}

fn numbers(v: &toml::Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)).expect("number"))
        .collect()
}

fn list<const K: usize>(world: &toml::Table, key: &str) -> Vec<[f64; K]> {
    world.get(key).map_or_else(Vec::new, |v| {
        v.as_array().expect("array").iter().map(|x| numbers(x).try_into().expect("K numbers")).collect()
    })
}

impl Oracle2 {
    fn read(path: &Path) -> Oracle2 {
        let t: toml::Table = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let world = t["world"].as_table().unwrap();
        let polygons = world.get("polygons").map_or_else(Vec::new, |v| {
            v.as_array()
                .unwrap()
                .iter()
                .map(|poly| poly.as_array().unwrap().iter().map(|p| numbers(p).try_into().unwrap()).collect::<Vec<_>>())
                .collect()
        });
        Oracle2 {
            bounds: numbers(&world["bounds"]).try_into().unwrap(),
            rects: list(world, "rects"),
            circles: list(world, "circles"),
            polygons,
            radius: t["robot"]["radius"].as_float().unwrap(),
        }
    }

    fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let t = if len2 == 0.0 { 0.0 } else { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0) };
        (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
    }

    /// Distance from `p` to the nearest obstacle (0 inside one; circles may go negative).
    fn distance(&self, p: [f64; 2]) -> f64 {
        let mut d = f64::INFINITY;
        for r in &self.rects {
            let dx = (r[0] - p[0]).max(0.0).max(p[0] - r[2]);
            let dy = (r[1] - p[1]).max(0.0).max(p[1] - r[3]);
            d = d.min(dx.hypot(dy));
        }
        for c in &self.circles {
            d = d.min((p[0] - c[0]).hypot(p[1] - c[1]) - c[2]);
        }
        for poly in &self.polygons {
            let n = poly.len();
            let mut inside = false;
            let mut edge = f64::INFINITY;
            for i in 0..n {
                let (a, b) = (poly[i], poly[(i + 1) % n]);
                if (a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
                    inside = !inside;
                }
                edge = edge.min(Self::point_segment(p, a, b));
            }
            d = d.min(if inside { 0.0 } else { edge });
        }
        d
    }

    /// The first sampled point (every 0.002 along each edge) that is out of bounds or
    /// within the robot radius of an obstacle.
    fn first_collision(&self, path: &[Vec<f64>]) -> Option<[f64; 2]> {
        let b = self.bounds;
        for w in path.windows(2) {
            let (a, c) = ([w[0][0], w[0][1]], [w[1][0], w[1][1]]);
            let n = ((c[0] - a[0]).hypot(c[1] - a[1]) / 0.002).ceil().max(1.0) as usize;
            for k in 0..=n {
                let t = k as f64 / n as f64;
                let p = [a[0] + (c[0] - a[0]) * t, a[1] + (c[1] - a[1]) * t];
                let inside = p[0] >= b[0] - 1e-9 && p[0] <= b[2] + 1e-9 && p[1] >= b[1] - 1e-9 && p[1] <= b[3] + 1e-9;
                if !inside || self.distance(p) <= self.radius - 1e-9 {
                    return Some(p);
                }
            }
        }
        None
    }
}

#[test]
fn wall_gap_solved_paths_pass_an_independent_dense_checker() {
    let path = fixture("wall_gap.toml");
    let oracle = Oracle2::read(&path);
    // The oracle can fail: the straight line runs through the wall and a point inside it collides.
    assert!(oracle.first_collision(&[vec![1.0, 1.0], vec![9.0, 9.0]]).is_some());
    assert!(oracle.distance([2.3, 7.0]) == 0.0, "inside the triangle");
    let loaded = load(&path).unwrap();
    let mut overrides = BTreeMap::new();
    overrides.insert("bit-star".to_owned(), toml::toml! { max_batches = 20 });
    let records = plan(&loaded, &names(&ALGORITHMS), 0, 4, &overrides).unwrap();
    assert_eq!(records.len(), ALGORITHMS.len() * 4);
    for r in &records {
        let what = format!("{} seed {:?}", r.algorithm, r.seed);
        let p = points_of(r);
        if SAMPLING.contains(&r.algorithm.as_str()) || r.algorithm == "visibility-graph" {
            assert!(r.is_solved(), "{what}: the gap is wide enough");
        }
        if !r.is_solved() {
            assert_eq!(r.cost, None, "{what}");
            continue;
        }
        assert_eq!(p.first(), Some(&vec![1.0, 1.0]), "{what}");
        let last = p.last().unwrap();
        let to_goal = (last[0] - 9.0).hypot(last[1] - 9.0);
        if let Some(outcome) = &r.outcome {
            assert_eq!(outcome, "reached", "{what}");
            assert!(to_goal <= 0.5 + 1e-9, "{what}: ends {to_goal} from the goal");
        } else {
            assert_eq!(last, &vec![9.0, 9.0], "{what}");
        }
        let length: f64 = p.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
        assert!((r.cost.unwrap() - length).abs() < 1e-6, "{what}: cost {:?} vs length {length}", r.cost);
        assert_eq!(r.length_m, r.cost, "{what}: a continuous world's length is in metres");
        assert!(length >= 8.0 * 2f64.sqrt() - 1e-9, "{what}: shorter than the straight line");
        assert_eq!(oracle.first_collision(&p), None, "{what}: collides");
    }
    // The optimum (visibility graph) is no longer than any sampled path.
    let best = records.iter().find(|r| r.algorithm == "visibility-graph").and_then(|r| r.cost).unwrap();
    assert!(records.iter().filter_map(|r| r.cost).all(|c| c >= best - 1e-6));
}

#[test]
fn random_worlds_paths_pass_the_independent_checker() {
    use rand::{RngExt as _, SeedableRng as _};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2026);
    let dir = std::env::temp_dir().join(format!("pp-plan-random-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut checked = 0;
    for world in 0..40 {
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
        let mut text = String::from("[world]\nbounds = [0.0, 0.0, 10.0, 10.0]\nrects = [");
        for _ in 0..4 {
            let (x, y) = (u(0.0, 9.0), u(0.0, 9.0));
            let _ = write!(text, "[{x}, {y}, {}, {}], ", x + u(0.2, 2.5), y + u(0.2, 2.5));
        }
        text.push_str("]\ncircles = [");
        for _ in 0..4 {
            let _ = write!(text, "[{}, {}, {}], ", u(0.0, 10.0), u(0.0, 10.0), u(0.2, 1.2));
        }
        let (px, py) = (u(1.0, 8.0), u(1.0, 8.0));
        let _ = write!(
            text,
            "]\npolygons = [[[{px}, {py}], [{}, {py}], [{}, {}]]]\n[robot]\nradius = {}\n",
            px + 1.5,
            px + 0.5,
            py + 1.2,
            u(0.05, 0.3)
        );
        let _ = write!(
            text,
            "[[query]]\nstart = [{}, {}]\ngoal = [{}, {}]\n",
            u(0.2, 2.0),
            u(0.2, 9.8),
            u(8.0, 9.8),
            u(0.2, 9.8)
        );
        let path = dir.join(format!("world{world}.toml"));
        std::fs::write(&path, &text).unwrap();
        let Ok(loaded) = load(&path) else {
            continue; // start or goal in collision: rejected, as it must be
        };
        let oracle = Oracle2::read(&path);
        let mut overrides = BTreeMap::new();
        overrides.insert("rrt-star".to_owned(), toml::toml! { max_iterations = 1500 });
        let algorithms = names(&["rrt", "rrt-connect", "rrt-star", "visibility-graph"]);
        for r in plan(&loaded, &algorithms, world, 2, &overrides).unwrap() {
            if r.is_solved() {
                checked += 1;
                assert_eq!(oracle.first_collision(&points_of(&r)), None, "{} on {text}", r.algorithm);
            }
        }
    }
    assert!(checked >= 60, "only {checked} solved paths were checked");
}

#[test]
fn same_seed_same_path_and_other_seeds_differ() {
    let loaded = load(&fixture("wall_gap.toml")).unwrap();
    let algorithms = names(&["rrt", "rrt-connect", "rrt-star", "potential-field-escape"]);
    // RRT* runs 1 s by default; an iteration cap alone makes its runs reproducible.
    let mut overrides = BTreeMap::new();
    overrides.insert("rrt-star".to_owned(), toml::toml! { max_iterations = 3000 });
    let a = plan(&loaded, &algorithms, 11, 2, &overrides).unwrap();
    let b = plan(&loaded, &algorithms, 11, 2, &overrides).unwrap();
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(
            (&x.algorithm, x.seed, points_of(x), x.iterations),
            (&y.algorithm, y.seed, points_of(y), y.iterations)
        );
    }
    let rrt: Vec<&Record> = a.iter().filter(|r| r.algorithm == "rrt").collect();
    assert_eq!((rrt[0].seed, rrt[1].seed), (Some(11), Some(12)));
    assert_eq!((rrt[0].run, rrt[1].run), (Some(0), Some(1)));
    assert_ne!(points_of(rrt[0]), points_of(rrt[1]), "seeds 11 and 12 give the same RRT path");
    // Runs of the 3D and arm paths are seeded the same way.
    let arm = load(&fixture("arm5.toml")).unwrap();
    let one = names(&["rrt-connect"]);
    let arm_path = |seed| points_of(&plan(&arm, &one, seed, 1, &BTreeMap::new()).unwrap()[0]);
    assert_eq!(arm_path(3), arm_path(3));
    assert!(arm_path(3)[0].len() == 5, "joint configurations of 5 joints");
}

#[test]
fn jsonl_records_parse_and_carry_every_field() {
    let loaded = load(&fixture("wall_gap.toml")).unwrap();
    let mut overrides = BTreeMap::new();
    overrides.insert("bit-star".to_owned(), toml::toml! { max_batches = 5 });
    overrides.insert("rrt-star".to_owned(), toml::toml! { max_iterations = 500 });
    overrides.insert("informed-rrt-star".to_owned(), toml::toml! { max_iterations = 500 });
    let records = plan(&loaded, &names(&ALGORITHMS), 0, 2, &overrides).unwrap();
    let text = pp_cli::record::to_jsonl(&records).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), records.len());
    for (line, r) in lines.iter().zip(&records) {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        let o = v.as_object().unwrap();
        let is_reactive = r.algorithm.starts_with("potential-field") || r.algorithm == "navigation-function";
        // Every record carries every field of the schema, null when it does not apply.
        let mut keys: Vec<&str> = o.keys().map(String::as_str).collect();
        let mut expected = pp_cli::record::FIELDS.to_vec();
        keys.sort_unstable();
        expected.sort_unstable();
        assert_eq!(keys, expected, "{line}");
        assert_eq!((o["kind"].as_str(), o["space"].as_str()), (Some("run"), Some("continuous")));
        assert_eq!(o["algorithm"], r.algorithm.as_str());
        assert_eq!(o["query"], 0);
        assert_eq!(o["seed"].as_u64(), r.seed);
        assert_eq!(o["seed"].as_u64(), o["run"].as_u64(), "seed 0 + run");
        let solved = o["solved"].as_bool().unwrap();
        assert_eq!(o["cost"].is_number(), solved, "{line}");
        assert_eq!(o["length_m"].is_number(), solved, "{line}");
        assert!(o["length_cells"].is_null() && o["length_rad"].is_null() && o["path_cells"].is_null(), "{line}");
        assert!(o["time_us"].as_f64().unwrap() >= 0.0);
        assert!(o["iterations"].is_u64());
        let path = o["path_m"].as_array().unwrap();
        assert!(path.iter().all(|p| p.as_array().is_some_and(|q| q.len() == 2 && q.iter().all(|c| c.is_number()))));
        if solved {
            assert!(!path.is_empty());
        }
        if SAMPLING.contains(&r.algorithm.as_str()) {
            assert!(o["tree_size"].is_u64() && o["collision_checks"].is_u64(), "{line}");
            assert_eq!(o["first_solution_us"].is_number(), solved, "{line}");
        }
        if is_reactive {
            let outcome = o["outcome"].as_str().unwrap();
            assert!(["reached", "stuck", "step-limit"].contains(&outcome), "{outcome}");
            assert_eq!(outcome == "reached", solved);
            let stuck = &o["stuck_at"];
            assert_eq!(stuck.is_array(), outcome == "stuck", "{line}");
            if let Some(p) = stuck.as_array() {
                assert!(p.len() == 2 && p.iter().all(serde_json::Value::is_number));
            }
            assert!(o["min_clearance"].as_f64().is_some_and(|c| c >= 0.0), "{line}");
        } else {
            assert!(o["outcome"].is_null() && o["min_clearance"].is_null(), "{line}");
        }
    }
    // The table prints one section per query with a line per record.
    let table = pp_cli::record::to_table(&records).unwrap();
    assert_eq!(table.lines().filter(|l| l.starts_with("rrt-connect ")).count(), 2, "{table}");
    assert!(table.contains("outcome") && table.contains("min_clearance"));
}

fn box_distance(p: [f64; 3], b: &[f64]) -> f64 {
    let d: Vec<f64> = (0..3).map(|k| (b[k] - p[k]).max(0.0).max(p[k] - b[k + 3])).collect();
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

#[test]
fn wall3d_is_solved_by_rrt_connect_and_paths_clear_the_wall() {
    let path = fixture("wall3d.toml");
    let t: toml::Table = toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let world = t["world"].as_table().unwrap();
    let boxes: Vec<[f64; 6]> = list(world, "boxes");
    let spheres: Vec<[f64; 4]> = list(world, "spheres");
    let radius = t["robot"]["radius"].as_float().unwrap();
    let clear = |p: [f64; 3]| {
        p.iter().all(|c| (-1e-9..=10.0 + 1e-9).contains(c))
            && boxes.iter().all(|b| box_distance(p, b) > radius - 1e-9)
            && spheres.iter().all(|s| {
                ((p[0] - s[0]).powi(2) + (p[1] - s[1]).powi(2) + (p[2] - s[2]).powi(2)).sqrt() - s[3] > radius - 1e-9
            })
    };
    assert!(!clear([5.0, 3.0, 3.0]), "the oracle sees the wall");
    let loaded = load(&path).unwrap();
    let records = plan(&loaded, &names(&["rrt-connect"]), 0, 10, &BTreeMap::new()).unwrap();
    assert_eq!(records.len(), 10);
    for r in &records {
        assert!(r.is_solved(), "seed {:?}", r.seed);
        assert_eq!(points_of(r).first(), Some(&vec![1.0, 3.0, 3.0]));
        assert_eq!(points_of(r).last(), Some(&vec![9.0, 3.0, 3.0]));
        let mut through_hole = false;
        for w in points_of(r).windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
            assert!(len <= 0.5 + 1e-9, "step 0.5 from the file's [params.rrt-connect]");
            let n = (len / 0.002).ceil().max(1.0) as usize;
            for k in 0..=n {
                let s = k as f64 / n as f64;
                let p = [a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s, a[2] + (b[2] - a[2]) * s];
                assert!(clear(p), "seed {:?}: {p:?} collides", r.seed);
                if (4.5..=5.5).contains(&p[0]) {
                    through_hole |= (6.0..=8.0).contains(&p[1]) && (6.0..=8.0).contains(&p[2]);
                }
            }
        }
        assert!(through_hole, "seed {:?}: the path must pass the hole", r.seed);
    }
}

/// Distance between segments p1-p2 and q1-q2 in the plane (0 when they cross).
fn segment_distance(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> f64 {
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let (d1, d2, d3, d4) = (cross(q1, q2, p1), cross(q1, q2, p2), cross(p1, p2, q1), cross(p1, p2, q2));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return 0.0;
    }
    let ps = Oracle2::point_segment;
    ps(p1, q1, q2).min(ps(p2, q1, q2)).min(ps(q1, p1, p2)).min(ps(q2, p1, p2))
}

/// Distance between a segment and an axis-aligned rectangle (0 when they touch).
fn segment_rect_distance(a: [f64; 2], b: [f64; 2], r: [f64; 4]) -> f64 {
    let inside = |p: [f64; 2]| p[0] >= r[0] && p[0] <= r[2] && p[1] >= r[1] && p[1] <= r[3];
    if inside(a) || inside(b) {
        return 0.0;
    }
    let c = [[r[0], r[1]], [r[2], r[1]], [r[2], r[3]], [r[0], r[3]]];
    (0..4).map(|i| segment_distance(a, b, c[i], c[(i + 1) % 4])).fold(f64::INFINITY, f64::min)
}

#[test]
fn arm5_is_solved_by_rrt_connect_and_poses_are_free() {
    let path = fixture("arm5.toml");
    let t: toml::Table = toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let rects: Vec<[f64; 4]> = list(t["world"].as_table().unwrap(), "rects");
    let links = numbers(&t["robot"]["links"]);
    let link_radius = t["robot"]["link_radius"].as_float().unwrap();
    // Own forward kinematics: joint i is relative to link i - 1.
    let pose_free = |q: &[f64]| {
        let (mut p, mut theta) = ([0.0f64, 0.0f64], 0.0f64);
        for (l, a) in links.iter().zip(q) {
            theta += a;
            let next = [p[0] + l * theta.cos(), p[1] + l * theta.sin()];
            if rects.iter().any(|r| segment_rect_distance(p, next, *r) <= link_radius) {
                return false;
            }
            p = next;
        }
        q.iter().all(|a| a.abs() <= std::f64::consts::PI)
    };
    let (start, goal) = ([0.0, 0.3, 0.3, 0.3, 0.3], [3.0, -0.3, -0.3, -0.3, -0.3]);
    assert!(pose_free(&start) && pose_free(&goal));
    assert!(!pose_free(&[std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0]), "straight up hits the post");
    let loaded = load(&path).unwrap();
    let records = plan(&loaded, &names(&["rrt-connect"]), 0, 5, &BTreeMap::new()).unwrap();
    for r in &records {
        assert!(r.is_solved(), "seed {:?}", r.seed);
        assert_eq!((points_of(r)[0].as_slice(), points_of(r).last().unwrap().as_slice()), (&start[..], &goal[..]));
        for w in points_of(r).windows(2) {
            let delta = w[0].iter().zip(&w[1]).map(|(a, b)| (b - a).abs()).fold(0.0, f64::max);
            let len = w[0].iter().zip(&w[1]).map(|(a, b)| (b - a).powi(2)).sum::<f64>().sqrt();
            // The default step: 0.2 × the diagonal of the joint bounds [-π, π]^5.
            let step = 0.2 * 2.0 * std::f64::consts::PI * 5f64.sqrt();
            assert!(len <= step + 1e-9, "seed {:?}: an edge longer than the step", r.seed);
            // A dense independent check: no joint moves more than 1e-3 rad between checked poses.
            let n = (delta / 1e-3).ceil().max(1.0) as usize;
            for k in 0..=n {
                let s = k as f64 / n as f64;
                let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + (b - a) * s).collect();
                assert!(pose_free(&q), "seed {:?}: pose {q:?} collides", r.seed);
            }
        }
    }
}

/// Writes `text` to a fresh file and returns the error `load` + `plan` give for it.
fn error_for(name: &str, text: &str, algorithm: &str) -> (PathBuf, String) {
    let dir = std::env::temp_dir().join(format!("pp-plan-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let result = load(&path)
        .map_err(anyhow::Error::from)
        .and_then(|l| plan(&l, &[algorithm.to_owned()], 0, 1, &BTreeMap::new()));
    let e = result.expect_err(name).to_string();
    (path, e)
}

#[test]
fn malformed_scenarios_name_file_and_line() {
    let world3 = "[world]\nbounds = [0, 0, 0, 10, 10, 10]\nspheres = [[5, 5, 5, 1]]\n[robot]\nradius = 0.2\n";
    let arm = "[world]\nbounds = [-3, -3, 3, 3]\n[robot]\nlinks = [1.0, 1.0]\nlink_radius = 0.05\n";
    let cases: Vec<(&str, String, &str, usize, &str)> = vec![
        ("syntax.toml", "[world]\nbounds = [0, 0, 10, 10]\nrects = [[1, 2, 3]\n".into(), "rrt", 3, ""),
        (
            "unknown_key.toml",
            format!("{world3}[[query]]\nstart = [1, 1, 1]\ngoal = [9, 9, 9]\nspeed = 3\n"),
            "rrt",
            9,
            "speed",
        ),
        (
            "goal_out.toml",
            format!("{world3}[[query]]\nstart = [1, 1, 1]\n\ngoal = [9, 9, 19]\n"),
            "rrt",
            9,
            "outside the bounds",
        ),
        (
            "start_in_sphere.toml",
            format!("{world3}[[query]]\nstart = [5, 5, 5.5]\ngoal = [9, 9, 9]\n"),
            "rrt",
            7,
            "within the robot radius",
        ),
        (
            "nan_radius.toml",
            format!("{}[[query]]\nstart = [1, 1, 1]\ngoal = [9, 9, 9]\n", world3.replace("0.2", "nan")),
            "rrt",
            5,
            "radius",
        ),
        ("rects_3d.toml", world3.replace("[robot]", "rects = [[1, 1, 2, 2]]\n[robot]"), "rrt", 4, "2D obstacles"),
        (
            "joints.toml",
            format!("{arm}[[query]]\nstart = [0.0, 0.1, 0.2]\ngoal = [1.0, 0.0]\n"),
            "rrt-connect",
            7,
            "2 joint angles",
        ),
        (
            "param_key.toml",
            format!(
                "{arm}[[query]]\nstart = [0.0, 0.1]\ngoal = [1.0, 0.0]\n[params.rrt-connect]\nstep = 0.1\ngoal_bias = 0.2\n"
            ),
            "rrt-connect",
            11,
            "unknown parameter",
        ),
        (
            "param_value.toml",
            format!(
                "{arm}[[query]]\nstart = [0.0, 0.1]\ngoal = [1.0, 0.0]\n[params.rrt-connect]\nstep = \"big\"\n"
            ),
            "rrt-connect",
            10,
            "expected a finite number",
        ),
        (
            "zero_step.toml",
            format!("{arm}[[query]]\nstart = [0.0, 0.1]\ngoal = [1.0, 0.0]\n[params.rrt-connect]\nstep = 0\n"),
            "rrt-connect",
            10, // the key's own line
            "step",
        ),
        (
            "table_name.toml",
            format!("{arm}[[query]]\nstart = [0.0, 0.1]\ngoal = [1.0, 0.0]\n[params.rrt-conect]\nstep = 0.1\n"),
            "rrt-connect",
            9,
            "no planner is called",
        ),
        (
            "param_2d.toml",
            "[world]\nbounds = [0, 0, 10, 10]\n[[query]]\nstart = [1, 1]\ngoal = [9, 9]\n[params.rrt]\nstep = 0.5\nfoo = 1\n"
                .into(),
            "rrt",
            8,
            "unknown parameter",
        ),
        (
            "goal_in_wall.toml",
            "[world]\nbounds = [0, 0, 10, 10]\nrects = [[4, 0, 6, 10]]\n[[query]]\nstart = [1, 1]\ngoal = [5, 5]\n"
                .into(),
            "rrt",
            6,
            "goal",
        ),
    ];
    for (name, text, algorithm, line, needle) in cases {
        let (path, e) = error_for(name, &text, algorithm);
        let prefix = format!("{}:{line}:", path.display());
        assert!(e.starts_with(&prefix), "{name}: `{e}` does not start with `{prefix}`");
        assert!(e.contains(needle), "{name}: `{e}` does not mention `{needle}`");
    }
    // Planners that do not apply, unknown names and bad run counts are errors too.
    let wall3d = load(&fixture("wall3d.toml")).unwrap();
    let facade_error = |r: anyhow::Result<Vec<Record>>| r.unwrap_err().downcast::<FacadeError>().unwrap();
    let e = facade_error(plan(&wall3d, &names(&["visibility-graph"]), 0, 1, &BTreeMap::new()));
    assert!(matches!(e, FacadeError::NotApplicable { .. }), "{e}");
    assert!(e.to_string().contains("these do: ") && e.to_string().contains("rrt-connect"), "{e}");
    let e = facade_error(plan(&wall3d, &names(&["a-star"]), 0, 1, &BTreeMap::new()));
    assert!(matches!(e, FacadeError::UnknownAlgorithm { .. }), "{e}");
    let e = plan(&wall3d, &names(&["rrt"]), 0, 0, &BTreeMap::new()).unwrap_err().to_string();
    assert!(e.contains("--runs"), "{e}");
    let e = plan(&wall3d, &names(&["rrt"]), u64::MAX, 2, &BTreeMap::new()).unwrap_err().to_string();
    assert!(e.contains("overflows"), "{e}");
    let mut bad = BTreeMap::new();
    bad.insert("rrt-star".to_owned(), toml::toml! { max_time_ms = nan });
    let wall_gap = load(&fixture("wall_gap.toml")).unwrap();
    let e = plan(&wall_gap, &names(&["rrt-star"]), 0, 1, &bad).unwrap_err().to_string();
    assert!(e.contains(": --param rrt-star.max_time_ms: "), "{e}");
    let mut typo = BTreeMap::new();
    typo.insert("rrt-conect".to_owned(), toml::toml! { step = 1.0 });
    let e = plan(&wall_gap, &names(&["rrt"]), 0, 1, &typo).unwrap_err().to_string();
    assert!(e.starts_with("--param rrt-conect.*: unknown algorithm"), "{e}");
}

#[test]
fn command_line_parses() {
    #[derive(clap::Parser)]
    struct Cli {
        #[command(flatten)]
        args: Args,
    }
    let cli = <Cli as clap::Parser>::try_parse_from([
        "plan",
        "s.toml",
        "--algorithm",
        "rrt",
        "--algorithm",
        "bit-star",
        "--seed",
        "4",
        "--runs",
        "3",
        "--format",
        "jsonl",
        "--param",
        "rrt.step=0.5",
    ])
    .unwrap();
    assert_eq!(cli.args.algorithms, ["rrt", "bit-star"]);
    assert_eq!((cli.args.seed, cli.args.runs, cli.args.format), (4, 3, Format::Jsonl));
    assert!(<Cli as clap::Parser>::try_parse_from(["plan", "s.toml"]).is_err(), "--algorithm is required");
}
