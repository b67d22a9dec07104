//! The collision checker of a planning problem: the clearance of every body of the arm at a configuration,
//! and the edge check that proves a straight joint-space edge free at every configuration on it.
//!
//! **The certificate.** Joint j turning by Δqⱼ moves no point of body b farther than |Δqⱼ|·R_bj, where R_bj
//! bounds the distance of the body's points from the joint's axis (the lengths of the fixed transforms from
//! the joint to the body's frame, the strokes of prismatic joints between, the capsule radius and the extent
//! of the body's shapes; 1 for a prismatic joint). Along an edge piece from s₀ to s₁ the body moves at most
//! λ_b·(s₁ − s₀) with λ_b = Σⱼ |Δqⱼ|·R_bj. It is free at every s of the piece when its clearances at the two
//! ends add up to more than that: the body cannot reach an obstacle before leaving the ball of free motion
//! of one end or the other. A piece that this does not prove is split at its middle, which is checked; one
//! longer than `step` in some joint (m steps) after ⌊m/2⌋ steps, so that the step alone costs m − 1 checks.
//! Pieces are split breadth first, so a blocked edge is found after few checks (as OMPL's discrete motion
//! validator orders its states).

use super::{PlanError, Problem};
use crate::budget::Budget;
use crate::collision;
use crate::model::JointKind;

/// The clearances of the bodies at one configuration.
pub(super) type Clearances = Vec<f64>;

/// Clearances, checks made and the edge certificate of one problem.
pub(super) struct Checker<'a> {
    problem: &'a Problem<'a>,
    scene: collision::Scene,
    /// Body b, joint j: the lever R_bj at `lever[b * n + j]` (0 for joints that do not move the body).
    lever: Vec<f64>,
    bodies: usize,
    step: f64,
    pub checks: usize,
    budget: Budget,
    scratch: Vec<f64>,
    /// How the robot's bodies are measured, with the buffers of a check.
    probe: collision::Probe<'a>,
    /// The pairs of bodies kept apart from each other (self-collision), after the bodies in each
    /// clearance vector.
    pairs: Vec<(usize, usize)>,
    /// The clearances of the states of a batch (up to four, checked together).
    lanes: [Vec<f64>; 4],
    qs: [Vec<f64>; 4],
    /// Buffers of the edge check, kept between edges.
    delta: Vec<f64>,
    ends: Vec<f64>,
    /// The pieces still to prove (a queue: taken from a head index on, appended at the end; cleared per
    /// edge).
    pieces: Vec<(f64, usize, f64, usize)>,
    /// The clearances of the end of the last edge `reach` proved.
    found: Vec<f64>,
}

/// The largest distance from its frame's origin of a point of a link shape.
pub(super) fn extent(shape: &crate::model::link::Shape) -> f64 {
    use crate::model::link::Shape;
    match shape {
        Shape::Box { size } => size.norm() / 2.0,
        Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
            (radius * radius + length * length / 4.0).sqrt() + radius
        }
        Shape::Sphere { radius } => *radius,
        Shape::Hull { points } => points.iter().map(|p| p.norm()).fold(0.0, f64::max),
        Shape::Mesh { .. } => 0.0,
    }
}

impl<'a> Checker<'a> {
    pub fn new(problem: &'a Problem<'a>, step: f64, budget: Budget) -> Self {
        let robot = problem.robot;
        let n = robot.n();
        // the fixed transforms from the axis of joint m to the axis of joint m + 1
        let lengths: Vec<f64> = (0..n)
            .map(|m| {
                robot.joints[m].post.translation.vector.norm()
                    + robot.joints.get(m + 1).map_or(0.0, |j| j.pre.translation.vector.norm())
            })
            .collect();
        let stroke = |m: usize| match (robot.joints[m].kind, robot.joints[m].limits) {
            (JointKind::Prismatic, Some((lo, hi))) => lo.abs().max(hi.abs()),
            _ => 0.0,
        };
        let links = robot.links();
        let frames = collision::bodies(robot);
        let mut lever = vec![0.0; frames.len() * n];
        for (b, &frame) in frames.iter().enumerate() {
            // the shapes of the body reach this far from its frame's origin
            let reach = problem.radius
                + links.get(frame).map_or(0.0, |l| {
                    l.collision
                        .iter()
                        .map(|c| c.origin.translation.vector.norm() + extent(&c.shape))
                        .fold(0.0, f64::max)
                });
            // joints 0..frame move the body's frame
            for j in 0..frame.min(n) {
                lever[b * n + j] = match robot.joints[j].kind {
                    JointKind::Prismatic => 1.0,
                    JointKind::Revolute => {
                        lengths[j..frame].iter().sum::<f64>() + (j + 1..frame).map(stroke).sum::<f64>() + reach
                    }
                };
            }
        }
        // self-collision: a pair's distance shrinks by at most the motion of both bodies
        let pairs = if problem.self_collision { collision::self_pairs(robot, problem.radius) } else { Vec::new() };
        for &(i, j) in &pairs {
            let row: Vec<f64> = (0..n).map(|k| lever[i * n + k] + lever[j * n + k]).collect();
            lever.extend(row);
        }
        let bodies = frames.len() + pairs.len();
        // buffers sized for an edge of a few dozen checked states, so that a plan rarely grows them
        let clearances = || Vec::with_capacity(bodies);
        Checker {
            problem,
            scene: collision::Scene::new(problem.world),
            lever,
            bodies,
            pairs,
            step,
            checks: 0,
            budget,
            scratch: clearances(),
            probe: collision::Probe::new(robot, problem.radius),
            lanes: std::array::from_fn(|_| clearances()),
            qs: std::array::from_fn(|_| vec![0.0; n]),
            delta: Vec::with_capacity(n),
            ends: Vec::with_capacity(64 * bodies),
            pieces: Vec::with_capacity(128),
            found: clearances(),
        }
    }

    /// The farthest any point of the robot moves along the straight edge from a to b (a bound).
    pub fn motion(&self, a: &[f64], b: &[f64]) -> f64 {
        let n = a.len();
        (0..self.bodies)
            .map(|body| {
                let lever = &self.lever[body * n..(body + 1) * n];
                a.iter().zip(b).zip(lever).map(|((x, y), r)| (y - x).abs() * r).sum::<f64>()
            })
            .fold(0.0, f64::max)
    }

    /// The problem checked.
    pub fn problem(&self) -> &'a Problem<'a> {
        self.problem
    }

    /// The clearance of the robot from the obstacles at q (0 when touching or penetrating), not counted as
    /// a check.
    pub fn clearance(&mut self, q: &[f64]) -> Result<f64, PlanError> {
        self.probe.clearance(&self.scene, q).map_err(PlanError::Collision)
    }

    /// Spends steps of the caller's budget on work that is not a collision check (a projection step).
    pub fn spend(&self, steps: u64) -> Result<(), PlanError> {
        self.budget.spend(steps).map_err(PlanError::Stopped)
    }

    /// The clearances of the bodies at q, or `None` when the arm touches or penetrates an obstacle there.
    pub fn clearances(&mut self, q: &[f64]) -> Result<Option<Clearances>, PlanError> {
        let mut out = Vec::with_capacity(self.bodies);
        Ok(self.clearances_into(q, &mut out)?.then_some(out))
    }

    /// The clearances of the bodies at q into `out`; false in collision.
    fn clearances_into(&mut self, q: &[f64], out: &mut Vec<f64>) -> Result<bool, PlanError> {
        self.checks += 1;
        self.budget.spend(1).map_err(PlanError::Stopped)?;
        let free = self.probe.clearances(&self.scene, q, out).map_err(PlanError::Collision)?;
        self.apart(q, free, out)
    }

    /// With self-collision: the distances of the pairs appended to a free state's clearances; false when
    /// two bodies touch.
    fn apart(&self, q: &[f64], free: bool, out: &mut Vec<f64>) -> Result<bool, PlanError> {
        if !free || self.pairs.is_empty() {
            return Ok(free);
        }
        let p = self.problem;
        collision::self_distances_of(p.robot, p.radius, q, &self.pairs, out).map_err(PlanError::Collision)?;
        Ok(out.iter().all(|d| *d > 0.0))
    }

    /// The clearances of the first `count` (≤ 4) configurations of `qs` into `self.lanes`, until one collides.
    /// Each is a check. The FK of a batch of link capsules is done for all of it at once, four lanes wide
    /// ([`collision::Probe::prepare4`]); the distances configuration by configuration, with the obstacles in
    /// the lanes, so that a collision found early stops the batch.
    fn clearances_batch(&mut self, qs: &[Vec<f64>; 4], count: usize) -> Result<[bool; 4], PlanError> {
        self.checks += count;
        self.budget.spend(count as u64).map_err(PlanError::Stopped)?;
        let mut free = [true; 4];
        if count > 1 {
            // the FK of the batch at once, four lanes wide
            let four = std::array::from_fn(|l| qs[if l < count { l } else { 0 }].as_slice());
            self.probe.prepare4(four).map_err(PlanError::Collision)?;
        }
        for l in 0..count {
            free[l] = if count > 1 {
                self.probe.clearances_of(&self.scene, l, &qs[l], &mut self.lanes[l])
            } else {
                self.probe.clearances(&self.scene, &qs[l], &mut self.lanes[l])
            }
            .map_err(PlanError::Collision)?;
            let mut lane = std::mem::take(&mut self.lanes[l]);
            free[l] = self.apart(&qs[l], free[l], &mut lane)?;
            self.lanes[l] = lane;
            if !free[l] {
                break;
            }
        }
        Ok(free)
    }

    /// Whether the straight edge from a to b, both free with the clearances `ca` and `cb`, is free at every
    /// configuration on it.
    pub fn edge(&mut self, a: &[f64], ca: &[f64], b: &[f64], cb: &[f64]) -> Result<bool, PlanError> {
        let n = a.len();
        let mut delta = std::mem::take(&mut self.delta);
        delta.clear();
        delta.extend(a.iter().zip(b).map(|(x, y)| y - x));
        let biggest = delta.iter().fold(0.0, |m: f64, d| m.max(d.abs()));
        if biggest == 0.0 || self.bodies == 0 {
            return Ok(true);
        }
        // how far each body moves at most over the whole edge
        self.scratch.clear();
        for body in 0..self.bodies {
            let lever = &self.lever[body * n..(body + 1) * n];
            self.scratch.push(delta.iter().zip(lever).map(|(d, r)| d.abs() * r).sum());
        }
        let motion = std::mem::take(&mut self.scratch);
        let step = self.step;
        let proven = |c0: &[f64], c1: &[f64], length: f64| -> bool {
            length * biggest <= step
                && motion.iter().zip(c0.iter().zip(c1)).all(|(m, (x, y))| x + y > m * length * (1.0 + 1e-9) + 1e-12)
        };
        // the clearances of the proven ends, flat: end i at [i * bodies, (i + 1) * bodies)
        let m = self.bodies;
        let mut ends = std::mem::take(&mut self.ends);
        ends.clear();
        ends.extend_from_slice(ca);
        ends.extend_from_slice(cb);
        // pieces (s₀, end, s₁, end) still to prove; their middles are checked four at a time
        let mut pieces = std::mem::take(&mut self.pieces);
        pieces.clear();
        pieces.push((0.0, 0usize, 1.0, 1usize));
        let mut head = 0;
        let mut qs = std::mem::take(&mut self.qs);
        for q in &mut qs {
            q.resize(n, 0.0);
        }
        let mut free = true;
        'prove: while head < pieces.len() {
            let mut batch = [(0.0, 0, 0.0, 0); 4];
            let mut count = 0;
            while count < 4 {
                let Some(&(s0, i0, s1, i1)) = pieces.get(head) else { break };
                head += 1;
                if proven(&ends[i0 * m..(i0 + 1) * m], &ends[i1 * m..(i1 + 1) * m], s1 - s0) {
                    continue;
                }
                if s1 - s0 < 1e-12 {
                    // clearance shrinking to nothing: count it as touching
                    free = false;
                    break 'prove;
                }
                batch[count] = (s0, i0, s1, i1);
                count += 1;
            }
            if count == 0 {
                break;
            }
            // where a piece is split: at its middle, or, when it spans m > 1 steps, after ⌊m/2⌋ of them, so
            // that the step alone needs m − 1 checks (as a discrete validator's), not the next power of two
            let split = |s0: f64, s1: f64| -> f64 {
                let steps = ceil((s1 - s0) * biggest / step * (1.0 - 1e-9));
                if steps >= 2.0 {
                    s0 + floor(steps / 2.0) / steps * (s1 - s0)
                } else {
                    0.5 * (s0 + s1)
                }
            };
            let mut at = [0.0; 4];
            for ((q, &(s0, _, s1, _)), s) in qs.iter_mut().zip(&batch[..count]).zip(&mut at) {
                *s = split(s0, s1);
                for (x, (a, d)) in q.iter_mut().zip(a.iter().zip(&delta)) {
                    *x = a + *s * d;
                }
            }
            let found = self.clearances_batch(&qs, count)?;
            if found[..count].iter().any(|f| !f) {
                free = false;
                break;
            }
            for (l, (&(s0, i0, s1, i1), &s)) in batch[..count].iter().zip(&at).enumerate() {
                ends.extend_from_slice(&self.lanes[l]);
                let i = ends.len() / m - 1;
                pieces.push((s0, i0, s, i));
                pieces.push((s, i, s1, i1));
            }
        }
        self.scratch = motion;
        self.qs = qs;
        (self.delta, self.ends, self.pieces) = (delta, ends, pieces);
        Ok(free)
    }

    /// Whether the edge from a (free, with clearances `ca`) to b is free; b is checked first. Returns b's
    /// clearances when it is.
    pub fn edge_to(&mut self, a: &[f64], ca: &[f64], b: &[f64]) -> Result<Option<Clearances>, PlanError> {
        Ok(self.reach(a, ca, b)?.then(|| self.found.clone()))
    }

    /// [`Checker::edge_to`] without allocating: whether the edge is free, b's clearances then in
    /// [`Checker::found`].
    pub fn reach(&mut self, a: &[f64], ca: &[f64], b: &[f64]) -> Result<bool, PlanError> {
        let mut cb = std::mem::take(&mut self.found);
        let free = self.clearances_into(b, &mut cb)? && self.edge(a, ca, b, &cb)?;
        self.found = cb;
        Ok(free)
    }

    /// The clearances of the end of the last edge [`Checker::reach`] found free.
    pub fn found(&self) -> &[f64] {
        &self.found
    }
}

/// ⌈x⌉ of x ≥ 0 without a call into libm (baseline x86-64 has no rounding instruction; the edge check
/// rounds twice per checked state).
fn ceil(x: f64) -> f64 {
    if x >= 4503599627370496.0 {
        return x; // 2⁵² and beyond: an integer already
    }
    let t = x as i64 as f64;
    if t < x {
        t + 1.0
    } else {
        t
    }
}

/// ⌊x⌋ of x ≥ 0 (see [`ceil`]).
fn floor(x: f64) -> f64 {
    if x >= 4503599627370496.0 {
        x
    } else {
        x as i64 as f64
    }
}

/// The first edge of a path (by index: waypoints i → i + 1) along which the robot touches an obstacle, or
/// `None` when every configuration of every straight joint-space edge is free. Edges are proven as the
/// planners prove them: by the clearance certificate, with checked states at most `step` apart in every
/// joint.
pub fn first_collision(
    problem: &Problem,
    waypoints: &[Vec<f64>],
    step: f64,
    budget: Budget,
) -> Result<Option<usize>, PlanError> {
    let n = problem.robot.n();
    if waypoints.iter().any(|w| w.len() != n) {
        return Err(PlanError::Size { expected: n });
    }
    let mut checker = Checker::new(problem, step, budget);
    let Some(mut previous) = (match waypoints.first() {
        Some(w) => checker.clearances(w)?,
        None => return Ok(None),
    }) else {
        return Ok(Some(0));
    };
    for (i, w) in waypoints.windows(2).enumerate() {
        match checker.edge_to(&w[0], &previous, &w[1])? {
            Some(c) => previous = c,
            None => return Ok(Some(i)),
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    /// The rounding without libm rounds as the standard library does, on the range the edge check uses.
    #[test]
    fn ceil_and_floor_agree_with_the_standard_ones() {
        let mut xs = vec![0.0, 0.5, 1.0, 1.0 + f64::EPSILON, 2.0 - f64::EPSILON, 7.999999, 1e15 + 0.5, 1e300];
        xs.extend([4503599627370495.5, 4503599627370496.0, 9007199254740993.0]);
        xs.extend((0..1000).map(|k| k as f64 * 0.37));
        for x in xs {
            assert_eq!(super::ceil(x), x.ceil(), "ceil {x}");
            assert_eq!(super::floor(x), x.floor(), "floor {x}");
        }
    }
}
