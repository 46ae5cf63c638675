//! The sampled force is minus the gradient of the potential, checked by central differences of
//! the potential written out again from the formulas (with the tests' own distance).

mod common;

use common::{Scene, Shape};
use pp_reactive::{PotentialFieldConfig, force_field};

/// U_att + U_rep with d = distance to the single disc minus the radius.
fn potential(p: [f64; 2], goal: [f64; 2], scene: &Scene, radius: f64, c: &PotentialFieldConfig) -> f64 {
    let rho = (p[0] - goal[0]).hypot(p[1] - goal[1]);
    let (k, ds) = (c.attraction_gain, c.conic_distance);
    let attraction = if rho <= ds { 0.5 * k * rho * rho } else { ds * k * rho - 0.5 * k * ds * ds };
    let d = scene.distance(p) - radius;
    let repulsion = if d < c.repulsion_radius {
        0.5 * c.repulsion_gain * (1.0 / d - 1.0 / c.repulsion_radius).powi(2)
    } else {
        0.0
    };
    attraction + repulsion
}

#[test]
fn force_is_minus_the_gradient_of_the_potential() {
    let scene = Scene::new([0.0, 0.0, 30.0, 30.0], vec![Shape::Circle([12.0, 14.0], 2.0)]);
    let world = scene.world();
    let config = PotentialFieldConfig { conic_distance: 8.0, ..PotentialFieldConfig::default() };
    let (goal, radius) = ([20.0, 16.0], 0.5);
    let field = force_field(&world, goal, radius, &config, 15, 15).unwrap();
    assert_eq!(field.samples.len(), 225);
    let h = 1e-6;
    let mut repelled = 0;
    for s in &field.samples {
        assert_eq!(s.free, scene.distance(s.position) > radius);
        if !s.free {
            assert_eq!(s.force, [0.0, 0.0]);
            continue;
        }
        let [x, y] = s.position;
        let u = |p: [f64; 2]| potential(p, goal, &scene, radius, &config);
        let gx = (u([x + h, y]) - u([x - h, y])) / (2.0 * h);
        let gy = (u([x, y + h]) - u([x, y - h])) / (2.0 * h);
        let scale = 1.0 + gx.hypot(gy);
        assert!((s.force[0] + gx).abs() < 1e-4 * scale, "at {:?}: {:?} vs {:?}", s.position, s.force, [-gx, -gy]);
        assert!((s.force[1] + gy).abs() < 1e-4 * scale, "at {:?}: {:?} vs {:?}", s.position, s.force, [-gx, -gy]);
        if scene.distance(s.position) - radius < config.repulsion_radius {
            repelled += 1;
        }
    }
    assert!(20 < repelled, "the repulsion was exercised at {repelled} samples only");
}
