//! Collision through the language against geometry written here: the clearance of a planar arm with link
//! capsules to a sphere is the distance from the sphere's centre to the nearest link segment less both
//! radii, at random configurations.

mod common;

use nalgebra::Vector3;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use robo::output::Format;

fn segment_point(a: Vector3<f64>, b: Vector3<f64>, p: Vector3<f64>) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (a + ab * t - p).norm()
}

#[test]
fn clearance_of_link_capsules_to_a_sphere_matches_the_segment_distance() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (r, big, c) = (0.05, 0.15, Vector3::new(0.9, 0.7, 0.0));
    let mut script = String::from(
        "use \"robots/planar2\"\nrobot arm from planar2 {\n  collision radius 0.05\n}\nworld w {\n  sphere radius: 0.15 at: trans(0.9, 0.7, 0)\n}\n",
    );
    let mut expected = Vec::new();
    for _ in 0..40 {
        let (q1, q2): (f64, f64) = (rng.random_range(-2.5..2.5), rng.random_range(-2.5..2.5));
        script.push_str(&format!("distance(arm, w, [{q1}, {q2}])\ncollides(arm, w, [{q1}, {q2}])\n"));
        let (p1, p2) = (
            Vector3::new(q1.cos(), q1.sin(), 0.0),
            Vector3::new(q1.cos() + 0.8 * (q1 + q2).cos(), q1.sin() + 0.8 * (q1 + q2).sin(), 0.0),
        );
        let d = segment_point(Vector3::zeros(), p1, c).min(segment_point(p1, p2, c)) - r - big;
        expected.push(d);
    }
    let run = common::run_text("<collision>", &script, None, Format::Json);
    assert_eq!(run.status, robo::session::Status::Ok, "{}", run.stderr);
    let lines: Vec<serde_json::Value> = run.stdout.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 80);
    let mut hits = 0;
    for (k, d) in expected.iter().enumerate() {
        let got = lines[2 * k]["value"].as_f64().unwrap();
        assert!((got - d).abs() < 1e-9, "case {k}: {got} vs {d}");
        assert_eq!(lines[2 * k + 1]["value"].as_bool().unwrap(), *d <= 0.0, "case {k}");
        hits += (*d <= 0.0) as usize;
    }
    assert!(hits > 0 && hits < 40, "both free and colliding configurations are tried ({hits} collide)");
}
