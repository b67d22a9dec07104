//! Moves in Cartesian space: tool paths as poses over time (a straight line or a circular arc, orientation by
//! SLERP, a trapezoid along the path; sequences blended by superposition), and the joint motion that follows
//! them by inverse kinematics sample by sample, each solve started from the previous one so the arm stays on
//! its branch.

use nalgebra::{DMatrix, DVector, Matrix6xX, Rotation3, Unit, Vector3, Vector6};

use super::profile::{Profile, ProfileError, Shape};
use crate::kinematics::ik::{self, Failure, Method, Options, Target, Workspace};
use crate::kinematics::jacobian::{fk_jacobian_into, JacobianFrame};
use crate::model::chain::{Iso, JointKind, Robot};
use crate::spatial::axis_angle::to_axis_angle;

/// A pose with its world-frame twist [v; ω] and its derivative.
#[derive(Clone, Copy, Debug)]
pub struct PathPoint {
    /// The tool pose.
    pub pose: Iso,
    /// [v; ω] in the world frame.
    pub twist: Vector6<f64>,
    /// d/dt [v; ω].
    pub accel: Vector6<f64>,
}

/// The limits of a Cartesian move.
#[derive(Clone, Copy, Debug)]
pub struct PathLimits {
    /// Tool speed (m/s).
    pub v: f64,
    /// Tool acceleration (m/s²).
    pub a: f64,
    /// Angular speed of the orientation (rad/s); unlimited if infinite.
    pub w: f64,
    /// Angular acceleration (rad/s²); unlimited if infinite.
    pub dw: f64,
}

/// The geometry of one segment.
#[derive(Clone, Debug)]
pub enum Geometry {
    /// A straight line from p0 to p1.
    Line {
        /// start
        p0: Vector3<f64>,
        /// end
        p1: Vector3<f64>,
    },
    /// A circular arc about `center`: p(φ) = c + r(cos φ e1 + sin φ e2), φ from 0 to `sweep`.
    Arc {
        /// centre
        center: Vector3<f64>,
        /// radius
        radius: f64,
        /// unit vector to the start point
        e1: Vector3<f64>,
        /// in-plane unit vector, 90° ahead of e1 in the direction of motion
        e2: Vector3<f64>,
        /// swept angle (rad)
        sweep: f64,
    },
}

/// One tool path segment: geometry, SLERP orientation and its time law s(t) ∈ [0, 1].
#[derive(Clone, Debug)]
pub struct Segment {
    /// Where the tool goes.
    pub geometry: Geometry,
    /// Start orientation.
    pub r0: Rotation3<f64>,
    /// Rotation axis of R0ᵀR1 (body frame).
    pub axis: Vector3<f64>,
    /// Angle of R0ᵀR1 (≤ π: the shorter arc).
    pub angle: f64,
    /// s(t) over [0, 1].
    pub law: Profile,
}

/// A tool path: a segment, or segments overlapping where they are blended.
#[derive(Clone, Debug)]
pub struct PosePath {
    /// Segments with their start times.
    pub parts: Vec<(f64, Segment)>,
}

/// Why a segment cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum PathError {
    /// Start, via and end of an arc on one line (or two of them equal).
    Collinear,
    /// Neither the position nor the orientation changes.
    NoMotion,
    /// A pure reorientation without an angular speed limit.
    NeedsAngularSpeed,
    /// A limit that is not positive.
    Profile(ProfileError),
}

impl Segment {
    fn timed(geometry: Geometry, length: f64, from: &Iso, to: &Iso, lim: &PathLimits) -> Result<Segment, PathError> {
        let rel = from.rotation.inverse() * to.rotation;
        let (axis, angle) = to_axis_angle(&rel);
        let angle = if angle < 1e-12 { 0.0 } else { angle };
        if length < 1e-12 && angle == 0.0 {
            return Err(PathError::NoMotion);
        }
        if length < 1e-12 && !lim.w.is_finite() {
            return Err(PathError::NeedsAngularSpeed);
        }
        let (mut vs, mut as_) = (f64::INFINITY, f64::INFINITY);
        if length >= 1e-12 {
            vs = lim.v / length;
            as_ = lim.a / length;
        }
        if angle > 0.0 {
            vs = vs.min(lim.w / angle);
            as_ = as_.min(lim.dw / angle);
        }
        let law = Profile::fastest(Shape::Trapezoid, 1.0, vs, as_, 0.0, 0.0).map_err(PathError::Profile)?;
        Ok(Segment { geometry, r0: from.rotation, axis, angle, law })
    }

    /// A straight line from `from` to `to`.
    pub fn line(from: &Iso, to: &Iso, lim: &PathLimits) -> Result<Segment, PathError> {
        let (p0, p1) = (from.translation.vector, to.translation.vector);
        Self::timed(Geometry::Line { p0, p1 }, (p1 - p0).norm(), from, to, lim)
    }

    /// The circular arc from `from` through the position of `via` to `to`.
    pub fn arc(from: &Iso, via: &Vector3<f64>, to: &Iso, lim: &PathLimits) -> Result<Segment, PathError> {
        let (a, b, c) = (from.translation.vector, *via, to.translation.vector);
        let (u, v) = (b - a, c - a);
        let n = u.cross(&v);
        let nn = n.norm_squared();
        if nn < 1e-18 * u.norm_squared().max(1e-30) * v.norm_squared().max(1e-30) || nn < 1e-24 {
            return Err(PathError::Collinear);
        }
        // circumcentre of the triangle a, b, c
        let center = a + (v.cross(&n) * u.norm_squared() + n.cross(&u) * v.norm_squared()) / (2.0 * nn);
        let radius = (a - center).norm();
        let axis = n / nn.sqrt();
        let e1 = (a - center) / radius;
        let e2 = axis.cross(&e1);
        let angle_of = |p: Vector3<f64>| {
            let d = p - center;
            let phi = d.dot(&e2).atan2(d.dot(&e1));
            if phi < 0.0 {
                phi + 2.0 * std::f64::consts::PI
            } else {
                phi
            }
        };
        // with the normal a×… orientation, b lies between a and c going the positive way
        let sweep = angle_of(c);
        Self::timed(Geometry::Arc { center, radius, e1, e2, sweep }, radius * sweep, from, to, lim)
    }

    /// Duration of the segment.
    pub fn duration(&self) -> f64 {
        self.law.duration()
    }

    /// Pose, twist and its derivative at time t (clamped; the twist is zero outside).
    pub fn eval(&self, t: f64) -> PathPoint {
        let (s, sd, sdd) = self.law.eval(t);
        let (p, v, a) = match &self.geometry {
            Geometry::Line { p0, p1 } => {
                let d = p1 - p0;
                (p0 + d * s, d * sd, d * sdd)
            }
            Geometry::Arc { center, radius, e1, e2, sweep } => {
                let phi = s * sweep;
                let (sn, cs) = phi.sin_cos();
                let radial = e1 * cs + e2 * sn;
                let tangent = e2 * cs - e1 * sn;
                let w = sweep * sd;
                (
                    center + radial * *radius,
                    tangent * (radius * w),
                    tangent * (radius * sweep * sdd) - radial * (radius * w * w),
                )
            }
        };
        let r = self.r0 * Rotation3::from_axis_angle(&Unit::new_unchecked(self.axis), s * self.angle);
        let world_axis = self.r0 * self.axis;
        let w = world_axis * (self.angle * sd);
        let dw = world_axis * (self.angle * sdd);
        let pose = Iso::from_parts(p.into(), r);
        PathPoint { pose, twist: stack(v, w), accel: stack(a, dw) }
    }

    /// The length of the tool's way along the segment: the distance travelled, or for a pure
    /// reorientation the angle turned (so that every segment has a way to be part of).
    pub fn length(&self) -> f64 {
        let way = match &self.geometry {
            Geometry::Line { p0, p1 } => (p1 - p0).norm(),
            Geometry::Arc { radius, sweep, .. } => radius * sweep.abs(),
        };
        if way > 0.0 {
            way
        } else {
            self.angle.abs()
        }
    }

    /// The pose at the start.
    pub fn start(&self) -> Iso {
        self.eval(0.0).pose
    }

    /// The pose at the end.
    pub fn end(&self) -> Iso {
        self.eval(self.duration()).pose
    }
}

fn stack(a: Vector3<f64>, b: Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

impl PosePath {
    /// One segment.
    pub fn single(seg: Segment) -> PosePath {
        PosePath { parts: vec![(0.0, seg)] }
    }

    /// From the start to the end of the last segment.
    pub fn duration(&self) -> f64 {
        self.parts.iter().map(|(s, g)| s + g.duration()).fold(0.0, f64::max)
    }

    /// The pose, twist and acceleration at t. Overlapping segments are superposed: positions add their
    /// displacements, orientations compose their rotations relative to the corner (see `blend`).
    pub fn eval(&self, t: f64) -> PathPoint {
        let (s0, first) = &self.parts[0];
        let mut out = first.eval(t - s0);
        if t - s0 > first.duration() {
            out.twist = Vector6::zeros();
            out.accel = Vector6::zeros();
        }
        for k in 1..self.parts.len() {
            let (sk, seg) = &self.parts[k];
            if t <= *sk {
                break;
            }
            let corner = seg.start();
            let mut pt = seg.eval(t - sk);
            if t - sk > seg.duration() {
                pt.twist = Vector6::zeros();
                pt.accel = Vector6::zeros();
            }
            // position: add the displacement from the corner
            let p = out.pose.translation.vector + pt.pose.translation.vector - corner.translation.vector;
            // orientation: R' = A·R with A = Pₖ(τ)·Cₖ⁻¹
            let a = pt.pose.rotation * corner.rotation.inverse();
            let w_a = pt.twist.fixed_rows::<3>(3).into_owned();
            let dw_a = pt.accel.fixed_rows::<3>(3).into_owned();
            let w = out.twist.fixed_rows::<3>(3).into_owned();
            let dw = out.accel.fixed_rows::<3>(3).into_owned();
            let aw = a * w;
            let v = out.twist.fixed_rows::<3>(0) + pt.twist.fixed_rows::<3>(0);
            let acc = out.accel.fixed_rows::<3>(0) + pt.accel.fixed_rows::<3>(0);
            out = PathPoint {
                pose: Iso::from_parts(p.into(), a * out.pose.rotation),
                twist: stack(v, w_a + aw),
                accel: stack(acc, dw_a + a * dw + w_a.cross(&aw)),
            };
        }
        out
    }

    /// The fraction of the way the tool has gone at t (0 at the start, 1 at the end): the path parameters of
    /// the segments weighted by their lengths, so a move that accelerates is not "half way" at half time.
    pub fn progress(&self, t: f64) -> f64 {
        let total: f64 = self.parts.iter().map(|(_, seg)| seg.length()).sum();
        if total <= 0.0 {
            let d = self.duration();
            return if d > 0.0 { (t / d).clamp(0.0, 1.0) } else { 0.0 };
        }
        let done: f64 =
            self.parts.iter().map(|(start, seg)| seg.law.eval(t - start).0.clamp(0.0, 1.0) * seg.length()).sum();
        (done / total).clamp(0.0, 1.0)
    }

    /// Appends `seg`, starting it `overlap` seconds before the path ends.
    pub fn push(&mut self, seg: Segment, overlap: f64) {
        let start = self.duration() - overlap;
        self.parts.push((start.max(0.0), seg));
    }
}

/// Why a Cartesian move cannot be followed, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct FollowError {
    /// Time along the move (s).
    pub t: f64,
    /// Fraction of the way along the path (not of the time).
    pub fraction: f64,
    /// The tool position wanted there.
    pub position: Vector3<f64>,
    /// What went wrong.
    pub reason: FollowFailure,
}

/// The kinds of [`FollowError`].
#[derive(Clone, Debug, PartialEq)]
pub enum FollowFailure {
    /// The point is farther than the arm reaches.
    OutOfReach {
        /// by this much (m)
        beyond: f64,
    },
    /// The arm is singular there (smallest over largest singular value of the Jacobian).
    Singular {
        /// σ_min / σ_max
        ratio: f64,
    },
    /// IK found no solution near the previous one (limits, or the workspace boundary).
    NoSolution {
        /// position residual (m)
        position_error: f64,
        /// orientation residual (rad)
        rotation_error: f64,
        /// the joint limits were binding
        at_limits: bool,
    },
    /// The solution jumped between two samples (a change of branch).
    Jump {
        /// joint (0-based)
        joint: usize,
        /// by this much (rad or m)
        step: f64,
    },
    /// IK failed next to a nearly singular configuration: the path runs out of the workspace there.
    Boundary {
        /// σ_min / σ_max at the last solved sample
        ratio: f64,
    },
    /// The start configuration does not put the tool at the start of the path.
    StartMismatch {
        /// position error (m)
        position_error: f64,
        /// orientation error (rad)
        rotation_error: f64,
    },
}

impl From<Failure> for FollowFailure {
    fn from(f: Failure) -> Self {
        match f {
            Failure::OutOfReach { beyond } => FollowFailure::OutOfReach { beyond },
            Failure::NotConverged { position_error, rotation_error, at_limits, .. } => {
                FollowFailure::NoSolution { position_error, rotation_error, at_limits }
            }
            // the seed always has the robot's size, and following spends no budget; kept total rather than
            // panicking
            Failure::BadStart { .. } | Failure::Stopped(_) => FollowFailure::NoSolution {
                position_error: f64::INFINITY,
                rotation_error: f64::INFINITY,
                at_limits: false,
            },
        }
    }
}

/// The singular-value ratio below which a configuration counts as singular along a path.
pub const SINGULAR_RATIO: f64 = 1e-3;
/// A failed solve next to a configuration with a singular-value ratio below this is a workspace boundary.
pub const BOUNDARY_RATIO: f64 = 0.05;
/// The largest joint step between two checked samples before it counts as a branch change (rad or m).
pub const MAX_STEP: f64 = 0.5;

/// A Cartesian move followed by a robot: the tool path and the joint values on a grid along it.
#[derive(Clone, Debug)]
pub struct Cartesian {
    /// The robot.
    pub robot: Robot,
    /// The tool path.
    pub path: PosePath,
    /// Only the position is followed (arms with fewer than 6 joints, or targets given as points).
    pub position_only: bool,
    /// Times of the checked samples.
    pub grid_t: Vec<f64>,
    /// Joint values at the checked samples.
    pub grid_q: Vec<Vec<f64>>,
}

fn target(pose: &Iso, position_only: bool) -> Target {
    if position_only {
        Target::Position(pose.translation.vector)
    } else {
        Target::Pose(*pose)
    }
}

fn ik_options(seed: &[f64]) -> Options {
    Options {
        method: Method::Dls,
        q0: Some(seed.to_vec()),
        lambda: None,
        tol_position: 1e-11,
        tol_rotation: 1e-11,
        max_iter: 60,
        restarts: 0,
        seed: 0,
        limits: true,
        budget: crate::budget::Budget::default(),
    }
}

/// Moves revolute joints by whole turns to be nearest to `near` (within the limits).
fn unwrap_near(robot: &Robot, q: &mut [f64], near: &[f64]) {
    let tau = 2.0 * std::f64::consts::PI;
    for ((x, j), n) in q.iter_mut().zip(&robot.joints).zip(near) {
        if j.kind == JointKind::Revolute {
            let k = ((*n - *x) / tau).round();
            let y = *x + k * tau;
            if k != 0.0 && j.limits.is_none_or(|(lo, hi)| y >= lo && y <= hi) {
                *x = y;
            }
        }
    }
}

impl Cartesian {
    /// Follows `path` from the configuration `q_start` (which must put the tool at the path's start), checking
    /// `samples` points along it (at least 2).
    pub fn new(
        robot: &Robot,
        path: PosePath,
        position_only: bool,
        q_start: &[f64],
        samples: usize,
    ) -> Result<Cartesian, FollowError> {
        let duration = path.duration();
        let samples = samples.max(2);
        let mut ws = Workspace::new(robot.n());
        let mut jac = Matrix6xX::zeros(robot.n());
        let mut grid_t = Vec::with_capacity(samples);
        let mut grid_q: Vec<Vec<f64>> = Vec::with_capacity(samples);
        let start = path.eval(0.0).pose;
        let here = crate::kinematics::fk::fk_unchecked(robot, q_start);
        let (_, pe, re) = ik::pose_error(&target(&start, position_only), &here);
        if pe > 1e-6 || re > 1e-6 {
            return Err(FollowError {
                t: 0.0,
                fraction: 0.0,
                position: start.translation.vector,
                reason: FollowFailure::StartMismatch { position_error: pe, rotation_error: re },
            });
        }
        let rows = checked_rows(robot, position_only);
        let mut prev = q_start.to_vec();
        let mut prev_ratio = 1.0;
        let mut ratios: Vec<f64> = Vec::with_capacity(samples);
        for k in 0..samples {
            let t = duration * k as f64 / (samples - 1) as f64;
            let pose = path.eval(t).pose;
            let fail =
                |reason| FollowError { t, fraction: path.progress(t), position: pose.translation.vector, reason };
            let q = if k == 0 {
                prev.clone()
            } else {
                let mut q = solve_near(robot, &pose, position_only, &prev, &mut ws).map_err(|f| {
                    fail(match f {
                        Failure::NotConverged { .. } if prev_ratio < BOUNDARY_RATIO => {
                            FollowFailure::Boundary { ratio: prev_ratio }
                        }
                        f => f.into(),
                    })
                })?;
                unwrap_near(robot, &mut q, &prev);
                if let Some((joint, step)) =
                    q.iter().zip(&prev).map(|(a, b)| (a - b).abs()).enumerate().max_by(|a, b| a.1.total_cmp(&b.1))
                {
                    if step > MAX_STEP {
                        return Err(fail(FollowFailure::Jump { joint, step }));
                    }
                }
                q
            };
            fk_jacobian_into(robot, &q, JacobianFrame::World, &mut jac);
            let ratio = singular_ratio(&jac, &rows);
            if ratio < SINGULAR_RATIO {
                return Err(fail(FollowFailure::Singular { ratio }));
            }
            // a dip of the ratio between samples: look for its minimum between the neighbours
            if k >= 2 && prev_ratio < BOUNDARY_RATIO && prev_ratio <= ratio && prev_ratio <= ratios[k - 2] {
                let (lo, hi) = (grid_t[k - 2], t);
                let at = |tt: f64| -> Option<(f64, f64)> {
                    let pose = path.eval(tt).pose;
                    let mut seed = grid_q[k - 1].clone();
                    let w: f64 = (tt - grid_t[k - 1]) / (hi - lo) * 2.0;
                    let other = if w >= 0.0 { &q } else { &grid_q[k - 2] };
                    for (s, o) in seed.iter_mut().zip(other) {
                        *s += w.abs() * (o - *s);
                    }
                    let mut ws = Workspace::new(robot.n());
                    let sol = solve_near(robot, &pose, position_only, &seed, &mut ws).ok()?;
                    let mut jac = Matrix6xX::zeros(robot.n());
                    fk_jacobian_into(robot, &sol, JacobianFrame::World, &mut jac);
                    Some((tt, singular_ratio(&jac, &rows)))
                };
                if let Some((tt, r)) = golden_min(lo, hi, &at) {
                    if r < SINGULAR_RATIO {
                        let pose = path.eval(tt).pose;
                        return Err(FollowError {
                            t: tt,
                            fraction: path.progress(tt),
                            position: pose.translation.vector,
                            reason: FollowFailure::Singular { ratio: r },
                        });
                    }
                }
            }
            ratios.push(ratio);
            prev.clone_from(&q);
            prev_ratio = ratio;
            grid_t.push(t);
            grid_q.push(q);
        }
        Ok(Cartesian { robot: robot.clone(), path, position_only, grid_t, grid_q })
    }

    /// Joints.
    pub fn dof(&self) -> usize {
        self.robot.n()
    }

    /// Duration.
    pub fn duration(&self) -> f64 {
        self.path.duration()
    }

    /// A start for the solve at t: the grid interpolated linearly.
    pub fn seed(&self, t: f64, out: &mut [f64]) {
        let n = self.grid_t.len();
        let k = match self.grid_t.partition_point(|&g| g <= t) {
            0 => 0,
            p => (p - 1).min(n - 2),
        };
        let (t0, t1) = (self.grid_t[k], self.grid_t[k + 1]);
        let s = if t1 > t0 { ((t - t0) / (t1 - t0)).clamp(0.0, 1.0) } else { 0.0 };
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.grid_q[k][i] + s * (self.grid_q[k + 1][i] - self.grid_q[k][i]);
        }
    }

    /// q, q̇, q̈ at t, solving from `seed` (a nearby solution: the previous sample, or [`Self::seed`]).
    /// q̇ = J⁺ [v; ω], q̈ = J⁺ ([a; α] − J̇ q̇), with J̇ q̇ by a central difference along q̇.
    pub fn eval_from(
        &self,
        t: f64,
        seed: &[f64],
        ws: &mut Workspace,
        q: &mut [f64],
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> Result<(), FollowFailure> {
        let t = t.max(0.0).min(self.duration());
        let pt = self.path.eval(t);
        let mut sol = solve_near(&self.robot, &pt.pose, self.position_only, seed, ws).map_err(FollowFailure::from)?;
        unwrap_near(&self.robot, &mut sol, seed);
        q.copy_from_slice(&sol);
        let n = self.dof();
        let mut jac = Matrix6xX::zeros(n);
        fk_jacobian_into(&self.robot, q, JacobianFrame::World, &mut jac);
        let rows: &[usize] = if self.position_only { &[0, 1, 2] } else { &[0, 1, 2, 3, 4, 5] };
        let jr = DMatrix::from_fn(rows.len(), n, |r, c| jac[(rows[r], c)]);
        // a square Jacobian is solved by LU; a redundant or planar one by its pseudoinverse (least norm)
        let lu = (jr.nrows() == n).then(|| jr.clone().lu());
        let pinv = if lu.is_none() {
            Some(jr.clone().pseudo_inverse(1e-12).map_err(|_| FollowFailure::Singular { ratio: 0.0 })?)
        } else {
            None
        };
        let solve = |b: DVector<f64>| -> Result<DVector<f64>, FollowFailure> {
            match (&lu, &pinv) {
                (Some(lu), _) => lu.solve(&b).ok_or(FollowFailure::Singular { ratio: 0.0 }),
                (None, Some(p)) => Ok(p * b),
                (None, None) => Err(FollowFailure::Singular { ratio: 0.0 }),
            }
        };
        let twist = DVector::from_fn(rows.len(), |r, _| pt.twist[rows[r]]);
        let v = solve(twist)?;
        qd.copy_from_slice(v.as_slice());
        // J̇ q̇ by a central difference of J(q ± h q̇) q̇
        let h = 1e-6 / v.amax().max(1e-12);
        let mut jp = Matrix6xX::zeros(n);
        let mut jm = Matrix6xX::zeros(n);
        let qp: Vec<f64> = (0..n).map(|i| q[i] + h * v[i]).collect();
        let qm: Vec<f64> = (0..n).map(|i| q[i] - h * v[i]).collect();
        fk_jacobian_into(&self.robot, &qp, JacobianFrame::World, &mut jp);
        fk_jacobian_into(&self.robot, &qm, JacobianFrame::World, &mut jm);
        let bias = (jp - jm) * &v / (2.0 * h);
        let rhs = DVector::from_fn(rows.len(), |r, _| pt.accel[rows[r]] - bias[rows[r]]);
        let a = solve(rhs)?;
        qdd.copy_from_slice(a.as_slice());
        Ok(())
    }
}

/// The minimum of a unimodal function on [lo, hi] by golden-section search (40 steps); `None` if a solve fails.
fn golden_min(lo: f64, hi: f64, f: &dyn Fn(f64) -> Option<(f64, f64)>) -> Option<(f64, f64)> {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c)?.1, f(d)?.1);
    for _ in 0..40 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c)?.1;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d)?.1;
        }
    }
    f(0.5 * (a + b))
}

fn solve_near(
    robot: &Robot,
    pose: &Iso,
    position_only: bool,
    seed: &[f64],
    ws: &mut Workspace,
) -> Result<Vec<f64>, Failure> {
    ik::solve_with(robot, &target(pose, position_only), &ik_options(seed), ws).map(|s| s.q)
}

fn singular_ratio(jac: &Matrix6xX<f64>, rows: &[usize]) -> f64 {
    let j = DMatrix::from_fn(rows.len(), jac.ncols(), |r, c| jac[(rows[r], c)]);
    let mut sv: Vec<f64> = j.singular_values().iter().copied().collect();
    sv.sort_by(|a, b| b.total_cmp(a));
    let rank = rows.len().min(jac.ncols());
    if rank == 0 || sv[0] <= 0.0 {
        return 0.0;
    }
    sv[rank - 1] / sv[0]
}

/// The rows of [v; ω] a path asks the arm to follow: the arm's task rows (x, y and φ for planar arms), the
/// position rows among them when only the position is followed.
fn checked_rows(robot: &Robot, position_only: bool) -> Vec<usize> {
    let rows = crate::kinematics::manipulability::task_rows(robot);
    if position_only {
        rows.into_iter().filter(|&r| r < 3).collect()
    } else {
        rows
    }
}

/// The joint configurations a Cartesian move may start from when its start is given as a pose (or a
/// point): every closed-form branch within the joint limits, else seeded numerical solutions; the one
/// nearest `near` first when given, else the plain numerical solution first (deduplicated, revolute
/// joints compared modulo 2π).
pub fn start_branches(robot: &Robot, target: &Target, near: Option<&[f64]>) -> Vec<Vec<f64>> {
    use crate::kinematics::ik_analytic::{self, Analytic, Goal};
    let mut found: Vec<Vec<f64>> = Vec::new();
    let same = |a: &[f64], b: &[f64]| {
        a.iter().zip(b).zip(&robot.joints).all(|((x, y), j)| match j.kind {
            JointKind::Revolute => crate::spatial::euler::wrap(x - y).abs() < 1e-6,
            JointKind::Prismatic => (x - y).abs() < 1e-9,
        })
    };
    let push = |q: Vec<f64>, found: &mut Vec<Vec<f64>>| {
        if robot.within_limits(&q) && !found.iter().any(|f| same(f, &q)) {
            found.push(q);
        }
    };
    let numeric = |q0: Option<Vec<f64>>, seed: u64| {
        let opts = Options { q0, seed, ..Options::default() };
        ik::solve(robot, target, &opts).ok().map(|s| s.q)
    };
    if let Some(q) = numeric(near.map(<[f64]>::to_vec), 0) {
        push(q, &mut found);
    }
    let goal = match target {
        Target::Pose(p) => Goal::Pose(*p),
        Target::Position(p) => Goal::Position(*p),
    };
    match ik_analytic::solve_all(robot, &goal) {
        Some(Analytic::Solutions(sols)) | Some(Analytic::Infinite { solutions: sols, .. }) => {
            for q in sols {
                push(q, &mut found);
            }
        }
        Some(Analytic::TooClose { .. }) => {}
        None => {
            for seed in 1..8 {
                let start = robot
                    .joints
                    .iter()
                    .enumerate()
                    .map(|(i, j)| {
                        let (lo, hi) = j.limits.unwrap_or((-std::f64::consts::PI, std::f64::consts::PI));
                        // a deterministic spread of starts over the limits
                        let f = ((seed as f64) * 0.618_033_988_75 + i as f64 * 0.414_213_562_37).fract();
                        lo.max(-10.0) + f * (hi.min(10.0) - lo.max(-10.0))
                    })
                    .collect();
                if let Some(q) = numeric(Some(start), seed) {
                    push(q, &mut found);
                }
            }
        }
    }
    if let Some(near) = near {
        let dist = |q: &Vec<f64>| -> f64 {
            q.iter()
                .zip(near)
                .zip(&robot.joints)
                .map(|((x, y), j)| match j.kind {
                    JointKind::Revolute => crate::spatial::euler::wrap(x - y).powi(2),
                    JointKind::Prismatic => (x - y).powi(2),
                })
                .sum()
        };
        found.sort_by(|a, b| dist(a).total_cmp(&dist(b)));
    }
    found
}

/// A start configuration and why the path could not be followed from it.
pub type StartFailure = (Vec<f64>, FollowError);

/// Follows `path` from the first of `starts` from which the whole path can be followed. On failure, the
/// failure of every start in order.
pub fn follow_first(
    robot: &Robot,
    path: &PosePath,
    position_only: bool,
    starts: &[Vec<f64>],
    samples: usize,
) -> Result<(Cartesian, usize), Vec<StartFailure>> {
    let mut failures = Vec::new();
    for (k, q0) in starts.iter().enumerate() {
        match Cartesian::new(robot, path.clone(), position_only, q0, samples) {
            Ok(m) => return Ok((m, k)),
            Err(e) => failures.push((q0.clone(), e)),
        }
    }
    Err(failures)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Translation3;

    #[test]
    fn progress_is_the_fraction_of_the_way_not_of_the_time() {
        let from = Iso::identity();
        let to = Iso::from_parts(Translation3::new(1.0, 0.0, 0.0), Rotation3::identity());
        let lim = PathLimits { v: 0.5, a: 1.0, w: f64::INFINITY, dw: f64::INFINITY };
        let path = PosePath::single(Segment::line(&from, &to, &lim).unwrap());
        let d = path.duration();
        for k in 0..=20 {
            let t = d * k as f64 / 20.0;
            let along = path.eval(t).pose.translation.vector.x; // the line has length 1
            assert!((path.progress(t) - along).abs() < 1e-12, "t = {t}");
        }
        // while accelerating the tool is behind the time fraction
        assert!(path.progress(0.1 * d) < 0.1);
        assert_eq!(path.progress(-1.0), 0.0);
        assert_eq!(path.progress(2.0 * d), 1.0);
    }
}
