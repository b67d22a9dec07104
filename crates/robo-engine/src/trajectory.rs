//! Trajectories (lecture chapter 6): point-to-point moves with ramp and sine profiles, asynchronous,
//! synchronous and fully synchronous; cubic splines through via points; Bézier curves; Cartesian lines and
//! arcs followed by inverse kinematics; sequences of moves, stopping at each corner or blended through a
//! zone around it (Überschleifen); and sampling onto a time grid.

pub mod bezier;
pub mod cartesian;
pub mod limits;
pub mod profile;
pub mod ptp;
pub mod spline;

pub use bezier::Bezier;
pub use cartesian::{Cartesian, FollowError, FollowFailure, PathLimits, PosePath, Segment};
pub use profile::{Profile, ProfileError, Shape};
pub use ptp::{Ptp, PtpError, PtpSpec, Sync};
pub use spline::{Ends, Spline, SplineError};

use rayon::prelude::*;

use crate::budget::{Budget, Exhausted};

use crate::kinematics::ik::Workspace;

/// Why sampling stopped.
#[derive(Clone, Debug)]
pub enum SampleError {
    /// The move cannot be followed at this time.
    Follow(f64, FollowFailure),
    /// The caller's budget ran out.
    Stopped(Exhausted),
}

/// Why Cartesian moves cannot be blended into one.
#[derive(Clone, Debug)]
pub enum BlendError {
    /// Move k is of another robot than move 0.
    OtherRobot {
        /// the move (0-based)
        k: usize,
    },
    /// Moves to poses and moves to points mixed.
    MixedTargets,
    /// Move k does not start where move k − 1 ends.
    Gap {
        /// the move (0-based)
        k: usize,
        /// the distance between the tool positions (m)
        gap: f64,
    },
    /// The blended path cannot be followed.
    Follow(FollowError),
}

/// Cartesian moves of one robot joined into one path, blended through a zone of radius `zone` around each
/// corner (the tool paths superposed where they overlap), and followed by IK from the first move's start.
pub fn blend_cartesian(moves: &[&Cartesian], zone: f64) -> Result<Cartesian, BlendError> {
    let first = moves[0];
    let robot = &first.robot;
    for (k, m) in moves.iter().enumerate().skip(1) {
        if m.robot.name != robot.name || m.robot.n() != robot.n() {
            return Err(BlendError::OtherRobot { k });
        }
        if m.position_only != first.position_only {
            return Err(BlendError::MixedTargets);
        }
        let (a, b) = (moves[k - 1].path.eval(moves[k - 1].duration()).pose, m.path.eval(0.0).pose);
        let gap = (a.translation.vector - b.translation.vector).norm();
        if gap > 1e-6 {
            return Err(BlendError::Gap { k, gap });
        }
    }
    let mut path = PosePath { parts: first.path.parts.clone() };
    let mut samples = first.grid_t.len();
    for (k, m) in moves.iter().enumerate().skip(1) {
        let corner = m.path.eval(0.0).pose.translation.vector;
        let (d1, d2) = (path.duration(), m.duration());
        let prev = path.clone();
        let before = |tau: f64| (prev.eval(d1 - tau).pose.translation.vector - corner).norm();
        let after = |tau: f64| (m.path.eval(tau).pose.translation.vector - corner).norm();
        let both = |ov: f64, tau: f64| {
            (prev.eval(d1 - ov + tau).pose.translation.vector + m.path.eval(tau).pose.translation.vector - 2.0 * corner)
                .norm()
        };
        let last = moves[k - 1].duration();
        let overlap = blend_overlap(zone, last.min(d1), d2, &before, &after, &both);
        let start = d1 - overlap;
        for (s, seg) in &m.path.parts {
            path.parts.push((start + s, seg.clone()));
        }
        samples += m.grid_t.len();
    }
    Cartesian::new(robot, path, first.position_only, &first.grid_q[0], samples).map_err(BlendError::Follow)
}

/// A motion: joint values (or points, for splines and curves) as a function of time, with derivatives.
#[derive(Clone, Debug)]
pub enum Trajectory {
    /// A point-to-point move.
    Ptp(Ptp),
    /// A cubic spline through via points.
    Spline(Spline),
    /// A Bézier curve traversed uniformly in its parameter over `duration`.
    Bezier {
        /// the curve
        curve: Bezier,
        /// dP/du
        d1: Bezier,
        /// d²P/du²
        d2: Bezier,
        /// time for u from 0 to 1
        duration: f64,
    },
    /// A Cartesian move followed by IK.
    Cartesian(Box<Cartesian>),
    /// Moves one after the other, overlapping where they are blended.
    Sequence(Sequence),
    /// The step or impulse response of a transfer function (one coordinate: the output y).
    Response(Box<crate::control::tf::Response>),
}

/// Moves one after the other: part k starts at `starts[k]`; where parts overlap, their displacements from
/// the corner between them add up (superposition), so position and velocity stay continuous.
#[derive(Clone, Debug)]
pub struct Sequence {
    /// The moves.
    pub parts: Vec<Trajectory>,
    /// Start time of each.
    pub starts: Vec<f64>,
    /// The start point of each move (the corner it leaves from).
    pub corners: Vec<Vec<f64>>,
}

/// Why a sequence cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum SequenceError {
    /// A move of another size than the first.
    Dof,
    /// Move k does not start where move k − 1 ends: the distance between the two.
    Gap(f64),
    /// A move's start or end cannot be evaluated (a Cartesian move whose IK fails there).
    Follow(FollowFailure),
}

impl Trajectory {
    /// A Bézier curve traversed over `duration`.
    pub fn bezier(curve: Bezier, duration: f64) -> Trajectory {
        let d1 = curve.derivative();
        let d2 = d1.derivative();
        Trajectory::Bezier { curve, d1, d2, duration }
    }

    /// Coordinates.
    pub fn dof(&self) -> usize {
        match self {
            Trajectory::Ptp(p) => p.dof(),
            Trajectory::Spline(s) => s.dof(),
            Trajectory::Bezier { curve, .. } => curve.dim(),
            Trajectory::Cartesian(c) => c.dof(),
            Trajectory::Sequence(s) => s.parts[0].dof(),
            Trajectory::Response(_) => 1,
        }
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        match self {
            Trajectory::Ptp(p) => p.duration(),
            Trajectory::Spline(s) => s.duration(),
            Trajectory::Bezier { duration, .. } => *duration,
            Trajectory::Cartesian(c) => c.duration(),
            Trajectory::Sequence(s) => {
                s.starts.iter().zip(&s.parts).map(|(st, p)| st + p.duration()).fold(0.0, f64::max)
            }
            Trajectory::Response(r) => r.duration,
        }
    }

    /// q, q̇, q̈ at t (clamped to the move; at rest outside it).
    pub fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) -> Result<(), FollowFailure> {
        match self {
            Trajectory::Ptp(p) => p.eval(t, q, qd, qdd),
            Trajectory::Spline(s) => s.eval(t, q, qd, qdd),
            Trajectory::Bezier { curve, d1, d2, duration } => {
                let u = (t / duration).clamp(0.0, 1.0);
                q.copy_from_slice(&curve.eval(u));
                for (o, x) in qd.iter_mut().zip(d1.eval(u)) {
                    *o = x / duration;
                }
                for (o, x) in qdd.iter_mut().zip(d2.eval(u)) {
                    *o = x / (duration * duration);
                }
            }
            Trajectory::Cartesian(c) => {
                let mut seed = vec![0.0; c.dof()];
                c.seed(t, &mut seed);
                let mut ws = Workspace::new(c.dof());
                c.eval_from(t, &seed, &mut ws, q, qd, qdd)?;
            }
            Trajectory::Sequence(s) => s.eval(t, q, qd, qdd)?,
            // a response is not clamped to its duration: it is defined for every t ≥ 0
            Trajectory::Response(r) => (q[0], qd[0], qdd[0]) = r.eval(t),
        }
        Ok(())
    }

    /// q at t.
    pub fn position(&self, t: f64) -> Result<Vec<f64>, FollowFailure> {
        let n = self.dof();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.eval(t, &mut q, &mut qd, &mut qdd)?;
        Ok(q)
    }

    /// Where it starts (a Cartesian move: its first checked sample, no new solve).
    pub fn start(&self) -> Result<Vec<f64>, FollowFailure> {
        match self {
            Trajectory::Cartesian(c) => Ok(c.grid_q[0].clone()),
            _ => self.position(0.0),
        }
    }

    /// Where it ends (a Cartesian move: its last checked sample).
    pub fn end(&self) -> Result<Vec<f64>, FollowFailure> {
        match self {
            Trajectory::Cartesian(c) => Ok(c.grid_q[c.grid_q.len() - 1].clone()),
            _ => self.position(self.duration()),
        }
    }

    /// Samples at the given times: one column per coordinate of q, then q̇, then q̈.
    pub fn sample_at(&self, times: &[f64]) -> Result<Vec<Vec<f64>>, (f64, FollowFailure)> {
        self.sample_within(times, &Budget::default()).map_err(|e| match e {
            SampleError::Follow(t, f) => (t, f),
            SampleError::Stopped(_) => unreachable!("an unlimited budget never stops"),
        })
    }

    /// [`Trajectory::sample_at`] within a budget: one step per sample (PTP samples, which cost a few
    /// nanoseconds each, are spent before sampling).
    pub fn sample_within(&self, times: &[f64], budget: &Budget) -> Result<Vec<Vec<f64>>, SampleError> {
        let n = self.dof();
        let spend = |k: usize| -> Result<(), SampleError> {
            if k.is_multiple_of(1024) {
                budget.spend(1024.min((times.len() - k) as u64)).map_err(SampleError::Stopped)?;
            }
            Ok(())
        };
        let m = times.len();
        if let Trajectory::Ptp(p) = self {
            budget.spend(m as u64).map_err(SampleError::Stopped)?;
            // column by column, phase by phase (sorted times), the joints in parallel: at a million samples
            // the cost is writing fresh memory, which two cores do faster than one
            let sorted = times.windows(2).all(|w| w[0] <= w[1]);
            let joint = |(prof, &from): (&Profile, &f64)| {
                let (mut q, mut qd, mut qdd) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
                if sorted {
                    prof.sample_sorted(from, times, &mut q, &mut qd, &mut qdd);
                } else {
                    for (k, &t) in times.iter().enumerate() {
                        let (s, v, a) = prof.eval(t);
                        (q[k], qd[k], qdd[k]) = (from + s, v, a);
                    }
                }
                [q, qd, qdd]
            };
            // threads pay off only for long samples (starting the pool costs about as much as 10⁵ samples)
            let per_joint: Vec<[Vec<f64>; 3]> = if m * n >= 200_000 {
                p.profiles.par_iter().zip(p.from.par_iter()).map(joint).collect()
            } else {
                p.profiles.iter().zip(p.from.iter()).map(joint).collect()
            };
            let mut cols: Vec<Vec<f64>> = vec![Vec::new(); 3 * n];
            for (i, [q, qd, qdd]) in per_joint.into_iter().enumerate() {
                cols[i] = q;
                cols[n + i] = qd;
                cols[2 * n + i] = qdd;
            }
            return Ok(cols);
        }
        let mut cols: Vec<Vec<f64>> = (0..3 * n).map(|_| vec![0.0; m]).collect();
        match self {
            Trajectory::Cartesian(c) => {
                let mut ws = Workspace::new(n);
                let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                let mut seed = vec![0.0; n];
                for (k, &t) in times.iter().enumerate() {
                    spend(k)?;
                    if k == 0 {
                        c.seed(t, &mut seed);
                    }
                    c.eval_from(t, &seed, &mut ws, &mut q, &mut qd, &mut qdd).map_err(|e| SampleError::Follow(t, e))?;
                    seed.copy_from_slice(&q);
                    for i in 0..n {
                        cols[i][k] = q[i];
                        cols[n + i][k] = qd[i];
                        cols[2 * n + i][k] = qdd[i];
                    }
                }
            }
            _ => {
                let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                for (k, &t) in times.iter().enumerate() {
                    spend(k)?;
                    self.eval(t, &mut q, &mut qd, &mut qdd).map_err(|e| SampleError::Follow(t, e))?;
                    for i in 0..n {
                        cols[i][k] = q[i];
                        cols[n + i][k] = qd[i];
                        cols[2 * n + i][k] = qdd[i];
                    }
                }
            }
        }
        Ok(cols)
    }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// The first time in [lo, hi] at which `f` (continuous, crossing `r` once) reaches `r`, by bisection.
fn crossing(mut lo: f64, mut hi: f64, r: f64, rising: bool, f: &dyn Fn(f64) -> f64) -> f64 {
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let above = f(mid) >= r;
        if above == rising {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// How long two consecutive moves may overlap so the blend stays within `zone` of the corner: the time the
/// first takes for its last `zone` and the second for its first, shortened until the superposed path keeps
/// within the zone. `before(τ)` is the first move's distance from the corner τ before its end, `after(τ)` the
/// second's τ after its start, `both(τ_overlap, τ)` the superposed distance.
pub fn blend_overlap(
    zone: f64,
    d1: f64,
    d2: f64,
    before: &dyn Fn(f64) -> f64,
    after: &dyn Fn(f64) -> f64,
    both: &dyn Fn(f64, f64) -> f64,
) -> f64 {
    if zone <= 0.0 || d1 <= 0.0 || d2 <= 0.0 {
        return 0.0;
    }
    let t1 = if before(d1) <= zone { d1 } else { crossing(0.0, d1, zone, true, before) };
    let t2 = if after(d2) <= zone { d2 } else { crossing(0.0, d2, zone, true, after) };
    let mut overlap = t1.min(t2);
    for _ in 0..40 {
        let worst = (0..=64).map(|k| both(overlap, overlap * k as f64 / 64.0)).fold(0.0, f64::max);
        if worst <= zone * (1.0 + 1e-9) {
            break;
        }
        overlap *= 0.9;
    }
    overlap
}

impl Sequence {
    /// The moves one after the other, each starting when the previous one is within `zone` (joint-space
    /// distance, 0: stop at each corner) of its end.
    /// On failure, the index of the move at fault and why.
    pub fn new(parts: Vec<Trajectory>, zone: f64) -> Result<Sequence, (usize, SequenceError)> {
        let n = parts[0].dof();
        let mut starts = Vec::with_capacity(parts.len());
        let mut corners = Vec::with_capacity(parts.len());
        let mut end_time = 0.0;
        let mut prev_end: Option<Vec<f64>> = None;
        for (k, part) in parts.iter().enumerate() {
            if part.dof() != n {
                return Err((k, SequenceError::Dof));
            }
            let start = part.start().map_err(|e| (k, SequenceError::Follow(e)))?;
            let mut begin = end_time;
            if let Some(prev) = &prev_end {
                let gap = distance(prev, &start);
                if gap > 1e-6 * (1.0 + prev.iter().map(|x| x.abs()).fold(0.0, f64::max)) {
                    return Err((k, SequenceError::Gap(gap)));
                }
                let last = &parts[k - 1];
                let (d1, d2) = (last.duration(), part.duration());
                let pos = |m: &Trajectory, t: f64| m.position(t).unwrap_or_else(|_| start.clone());
                let before = |tau: f64| distance(&pos(last, d1 - tau), &start);
                let after = |tau: f64| distance(&pos(part, tau), &start);
                let both = |ov: f64, tau: f64| {
                    let a = pos(last, d1 - ov + tau);
                    let b = pos(part, tau);
                    a.iter().zip(&b).zip(&start).map(|((x, y), c)| (x + y - 2.0 * c).powi(2)).sum::<f64>().sqrt()
                };
                let overlap = blend_overlap(zone, d1, d2, &before, &after, &both);
                begin = end_time - overlap;
            }
            end_time = begin + part.duration();
            prev_end = Some(part.end().map_err(|e| (k, SequenceError::Follow(e)))?);
            starts.push(begin);
            corners.push(start);
        }
        Ok(Sequence { parts, starts, corners })
    }

    fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) -> Result<(), FollowFailure> {
        let n = q.len();
        let (mut pq, mut pqd, mut pqdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        q.fill(0.0);
        qd.fill(0.0);
        qdd.fill(0.0);
        for (k, part) in self.parts.iter().enumerate() {
            let start = self.starts[k];
            if k > 0 && t <= start {
                break;
            }
            let tau = t - start;
            part.eval(tau, &mut pq, &mut pqd, &mut pqdd)?;
            let active = tau >= 0.0 && tau <= part.duration();
            for i in 0..n {
                q[i] += pq[i] - if k > 0 { self.corners[k][i] } else { 0.0 };
                if active {
                    qd[i] += pqd[i];
                    qdd[i] += pqdd[i];
                }
            }
        }
        Ok(())
    }
}
