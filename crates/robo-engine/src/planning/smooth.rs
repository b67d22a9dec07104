//! Shortcut smoothing of a path.

use std::time::Instant;

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use super::{distance, Checker, Path, PlanError, Problem};
use crate::budget::Budget;

/// Shortcutting: `iterations` times, two random points of the path (on its edges) joined directly when the
/// straight edge between them is free. The length never grows; the ends stay.
pub fn smooth(
    problem: &Problem,
    path: &Path,
    iterations: usize,
    seed: u64,
    step: f64,
    budget: &Budget,
) -> Result<Path, PlanError> {
    let began = Instant::now();
    let mut checker = Checker::new(problem, step, budget.clone());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut w = path.waypoints.clone();
    for _ in 0..iterations {
        if w.len() < 3 {
            break;
        }
        let (i, j) = (rng.random_range(0..w.len() - 1), rng.random_range(0..w.len() - 1));
        let (i, j) = (i.min(j), i.max(j));
        if j <= i + 1 {
            continue;
        }
        let (s, t) = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
        let on = |k: usize, u: f64| -> Vec<f64> { w[k].iter().zip(&w[k + 1]).map(|(a, b)| a + u * (b - a)).collect() };
        let (a, b) = (on(i, s), on(j, t));
        let old = distance(&a, &w[i + 1])
            + w[i + 1..=j].windows(2).map(|p| distance(&p[0], &p[1])).sum::<f64>()
            + distance(&w[j], &b);
        if distance(&a, &b) >= old - 1e-12 {
            continue;
        }
        let Some(ca) = checker.clearances(&a)? else { continue };
        if checker.edge_to(&a, &ca, &b)?.is_some() {
            let mut next = w[..=i].to_vec();
            next.push(a);
            next.push(b);
            next.extend_from_slice(&w[j + 1..]);
            next.dedup();
            w = next;
        }
    }
    Ok(Path {
        waypoints: w,
        iterations: path.iterations,
        checks: path.checks + checker.checks,
        nodes: path.nodes,
        time: path.time + began.elapsed(),
        graph: path.graph.clone(),
    })
}
