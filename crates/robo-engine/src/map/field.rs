//! Potential fields (Khatib 1986): an attractive potential U_an = ½ζ|q − q_goal|² towards the goal and a
//! repulsive one U_ab = ½η(1/ρ − 1/ρ₀)² for every obstacle (and the border) closer than the influence
//! distance ρ₀, ρ the clearance of the robot's disc. The robot follows the force F = −∇U in steps of fixed
//! length (shorter near obstacles, so it never touches one). It can stop in a local minimum of U, where
//! the forces cancel: then it comes to rest, oscillating within a step, and the path so far is returned.

use std::time::Instant;

use super::{check_ends, Built, Map, MapError, MapPath, P2};
use crate::budget::Budget;

/// The settings of a potential field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldOptions {
    /// ζ, the attraction's gain.
    pub attract: f64,
    /// η, the repulsion's gain.
    pub repulse: f64,
    /// ρ₀, the distance within which an obstacle repels.
    pub influence: f64,
    /// The length of a step.
    pub step: f64,
    /// Steps at most.
    pub max_steps: usize,
    /// The robot's radius (0: a point).
    pub inflate: f64,
}

impl FieldOptions {
    /// The defaults for a map: ρ₀ a tenth of the larger side, steps of a 500th, and η such that at half the
    /// influence distance an obstacle repels as strongly as the goal attracts from half the map away.
    pub fn for_map(map: &Map) -> FieldOptions {
        let (scale, influence) = (map.scale(), map.scale() / 10.0);
        FieldOptions {
            attract: 1.0,
            repulse: scale * influence.powi(3) / 8.0,
            influence,
            step: scale / 500.0,
            max_steps: 20_000,
            inflate: 0.0,
        }
    }
}

/// The force −∇U at q, and the clearance there (None inside an obstacle).
fn force(map: &Map, q: P2, goal: P2, o: &FieldOptions) -> Option<(P2, f64)> {
    let mut f = (goal - q) * o.attract;
    let mut clearance = f64::INFINITY;
    let (w, h) = (map.size.x, map.size.y);
    let walls = [
        (q.x, P2::new(1.0, 0.0)),
        (w - q.x, P2::new(-1.0, 0.0)),
        (q.y, P2::new(0.0, 1.0)),
        (h - q.y, P2::new(0.0, -1.0)),
    ];
    let mut push = |rho: f64, away: P2| {
        clearance = clearance.min(rho);
        if rho > 0.0 && rho < o.influence {
            f += away * (o.repulse * (1.0 / rho - 1.0 / o.influence) / (rho * rho));
        }
    };
    // the border: the nearest wall
    let (d, n) = walls.into_iter().min_by(|a, b| a.0.total_cmp(&b.0)).unwrap();
    push(d - o.inflate, n);
    for s in &map.obstacles {
        let d = s.distance(q);
        if d <= 0.0 {
            return None;
        }
        let c = s.closest(q);
        push(d - o.inflate, (q - c) / (q - c).norm());
    }
    (clearance > 0.0).then_some((f, clearance))
}

/// Gradient descent on the potential from `from` towards `to`.
pub fn potential_field(map: &Map, from: P2, to: P2, o: &FieldOptions, budget: &Budget) -> Result<MapPath, MapError> {
    let t0 = Instant::now();
    check_ends(map, from, to, o.inflate)?;
    let mut waypoints = vec![from];
    let mut q = from;
    let mut reached = false;
    let mut minimum = None;
    // a window of steps over which a robot at rest moves less than a few steps
    const WINDOW: usize = 64;
    let mut steps = 0;
    while steps < o.max_steps {
        super::tick(budget, steps)?;
        if (to - q).norm() <= o.step && map.segment_free(q, to, o.inflate) {
            waypoints.push(to);
            reached = true;
            break;
        }
        // on an obstacle's boundary (a start that touches one): no force, it cannot move
        let Some((f, clearance)) = force(map, q, to, o) else {
            minimum = Some(q);
            break;
        };
        let n = f.norm();
        let len = o.step.min(0.5 * clearance);
        if n < 1e-12 * o.attract * map.scale() || len < 1e-9 * o.step {
            minimum = Some(q);
            break;
        }
        let next = q + f * (len / n);
        if !map.segment_free(q, next, o.inflate) {
            minimum = Some(q);
            break;
        }
        q = next;
        waypoints.push(q);
        steps += 1;
        if steps % WINDOW == 0 && steps >= 2 * WINDOW {
            let back = waypoints[waypoints.len() - 1 - WINDOW];
            if (q - back).norm() < 4.0 * o.step {
                let rest = &waypoints[waypoints.len() - WINDOW..];
                minimum = Some(rest.iter().sum::<P2>() / rest.len() as f64);
                break;
            }
        }
    }
    // the force on a grid, for the picture
    let k = 24;
    let (mut at, mut forces) = (Vec::new(), Vec::new());
    for j in 0..k {
        for i in 0..k {
            let p = P2::new((i as f64 + 0.5) * map.size.x / k as f64, (j as f64 + 0.5) * map.size.y / k as f64);
            at.push(p);
            forces.push(match force(map, p, to, o) {
                Some((f, _)) if f.norm() > 0.0 => f / f.norm(),
                _ => P2::zeros(),
            });
        }
    }
    Ok(MapPath {
        waypoints,
        reached,
        expanded: steps,
        nodes: steps + 1,
        time: t0.elapsed(),
        // out of steps is not a minimum: `minimum` stays None, and the caller says so
        built: Built::Field { at, force: forces, minimum },
    })
}
