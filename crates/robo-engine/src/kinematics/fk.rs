//! Forward kinematics: the tool pose and every link frame, in the world frame (lecture 2, "Direkte
//! Kinematik"): ⁰Tₙ = base · A₁(q₁) ⋯ Aₙ(qₙ), then · tool.

use super::super::model::chain::{apply_motion, Fixed, Iso, JointKind, Origin, Robot, RobotError};
use crate::spatial::trig::{has_fma, Arith, Fused, Plain};

/// The tool pose base·A₁⋯Aₙ·tool. `q` has one entry per joint (rad or m).
pub fn fk(robot: &Robot, q: &[f64]) -> Result<Iso, RobotError> {
    robot.check_q(q)?;
    Ok(fk_unchecked(robot, q))
}

/// [`fk`] without the size check, for hot loops that checked once.
#[inline]
pub fn fk_unchecked(robot: &Robot, q: &[f64]) -> Iso {
    #[cfg(target_arch = "x86_64")]
    if has_fma() {
        // SAFETY: the CPU has FMA and AVX2 (checked just above)
        return unsafe { fk_fused(robot, q) };
    }
    fk_body::<Plain>(robot, q, &mut |_, _, _| {})
}

/// Four lanes wide: the frame's columns as vectors, one instruction per column and operation (where the
/// rows as scalars take three), on the records the dynamics kernels walk.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma,avx2")]
unsafe fn fk_fused(robot: &Robot, q: &[f64]) -> Iso {
    super::frame::tool_pose(robot, q, |_, _, _| {})
}

/// The FK loop, with the pose in twelve local scalars so that it stays in registers across the joints.
/// `joint(i, r, p)` sees the pose just before joint i moves (its axis and origin), for the Jacobian.
#[inline(always)]
pub(crate) fn fk_body<A: Arith>(
    robot: &Robot,
    q: &[f64],
    joint: &mut impl FnMut(usize, &[[f64; 3]; 3], &[f64; 3]),
) -> Iso {
    fk_walk::<A>(robot, q, joint, &mut |_, _, _| {})
}

/// The FK loop with two observers: `joint(i, r, p)` sees joint i's frame before its motion (its axis and
/// origin), `body(i, r, p)` the body it moves, just after the motion (for the dynamics).
#[inline(always)]
pub(crate) fn fk_walk<A: Arith>(
    robot: &Robot,
    q: &[f64],
    joint: &mut impl FnMut(usize, &[[f64; 3]; 3], &[f64; 3]),
    body: &mut impl FnMut(usize, &[[f64; 3]; 3], &[f64; 3]),
) -> Iso {
    let t = robot.first();
    let m = t.rotation.matrix();
    let mut r =
        [[m[(0, 0)], m[(0, 1)], m[(0, 2)]], [m[(1, 0)], m[(1, 1)], m[(1, 2)]], [m[(2, 0)], m[(2, 1)], m[(2, 2)]]];
    let mut p = [t.translation.x, t.translation.y, t.translation.z];
    let n = robot.n().min(q.len());
    let (steps, q) = (&robot.steps()[..n], &q[..n]);
    let offsets = &robot.offsets4()[..n.div_ceil(4)];
    // by blocks of four joints: one slice bound per block, not three per joint (−7 % of a UR5's FK)
    let blocks = steps.chunks(4).zip(q.chunks(4)).zip(offsets);
    for (block, ((steps, q), offsets)) in blocks.enumerate() {
        // sin and cos of the block's four joints, ahead of the walk, which they do not depend on (none for
        // four slides)
        let (sin, cos) = if steps.iter().any(|s| s.kind == JointKind::Revolute) {
            A::sin_cos_joints(q, offsets)
        } else {
            ([0.0; 4], [1.0; 4])
        };
        for (k, (step, x)) in steps.iter().zip(q).enumerate() {
            let i = 4 * block + k;
            joint(i, &r, &p);
            move_rows::<A>(&mut r, &mut p, step.kind, step.z, &step.axis, x + step.offset, (sin[k], cos[k]));
            body(i, &r, &p);
            after::<A>(&mut r, &mut p, &step.after);
        }
    }
    to_iso(&r, &p)
}

/// The fixed part after a joint's motion, on the right of the pose (r, p).
#[inline(always)]
fn after<A: Arith>(r: &mut [[f64; 3]; 3], p: &mut [f64; 3], fixed: &Fixed) {
    match fixed {
        Fixed::Dh { ca, sa, a, d } => {
            for k in 0..3 {
                let (x0, y0, z0) = (r[k][0], r[k][1], r[k][2]);
                p[k] += A::madd(*a, x0, d * z0);
                r[k][1] = A::madd(*ca, y0, sa * z0);
                r[k][2] = A::madd(*ca, z0, -(sa * y0));
            }
        }
        Fixed::Shift { a, d } => {
            for k in 0..3 {
                p[k] += A::madd(*a, r[k][0], d * r[k][2]);
            }
        }
        Fixed::Quarter { sa, a, d } => {
            for k in 0..3 {
                let (x0, y0, z0) = (r[k][0], r[k][1], r[k][2]);
                p[k] += A::madd(*a, x0, d * z0);
                r[k][1] = sa * z0;
                r[k][2] = -(sa * y0);
            }
        }
        Fixed::General(f) => {
            let fm = f.rotation.matrix();
            let fp = f.translation.vector;
            let old = *r;
            for k in 0..3 {
                p[k] += A::madd(old[k][0], fp.x, A::madd(old[k][1], fp.y, old[k][2] * fp.z));
                for c in 0..3 {
                    r[k][c] = A::madd(old[k][0], fm[(0, c)], A::madd(old[k][1], fm[(1, c)], old[k][2] * fm[(2, c)]));
                }
            }
        }
    }
}

/// Applies a joint motion (rotation about or translation along its axis by `x`, with `sc` = (sin x, cos x))
/// on the right of the pose (r, p), on arrays for axes along z, through the general code otherwise.
#[inline(always)]
pub(crate) fn move_rows<A: Arith>(
    r: &mut [[f64; 3]; 3],
    p: &mut [f64; 3],
    kind: JointKind,
    z: bool,
    axis: &nalgebra::Unit<nalgebra::Vector3<f64>>,
    x: f64,
    (s, c): (f64, f64),
) {
    match (kind, z) {
        (JointKind::Revolute, true) => {
            for row in r.iter_mut() {
                let (a, b) = (row[0], row[1]);
                row[0] = A::madd(c, a, s * b);
                row[1] = A::madd(c, b, -(s * a));
            }
        }
        (JointKind::Prismatic, true) => {
            for (k, row) in r.iter().enumerate() {
                p[k] = A::madd(row[2], x, p[k]);
            }
        }
        // a slide along another axis: p += R·axis·x
        (JointKind::Prismatic, false) => {
            let (ax, ay, az) = (axis.x * x, axis.y * x, axis.z * x);
            for (k, row) in r.iter().enumerate() {
                p[k] = A::madd(row[0], ax, A::madd(row[1], ay, A::madd(row[2], az, p[k])));
            }
        }
        _ => {
            let mut iso = to_iso(r, p);
            apply_motion(&mut iso, kind, axis, false, x);
            (*r, *p) = from_iso(&iso);
        }
    }
}

#[inline(always)]
fn to_iso(r: &[[f64; 3]; 3], p: &[f64; 3]) -> Iso {
    let m = nalgebra::Matrix3::new(r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2]);
    Iso::from_parts(nalgebra::Translation3::new(p[0], p[1], p[2]), nalgebra::Rotation3::from_matrix_unchecked(m))
}

#[inline(always)]
fn from_iso(t: &Iso) -> ([[f64; 3]; 3], [f64; 3]) {
    let m = t.rotation.matrix();
    (
        [[m[(0, 0)], m[(0, 1)], m[(0, 2)]], [m[(1, 0)], m[(1, 1)], m[(1, 2)]], [m[(2, 0)], m[(2, 1)], m[(2, 2)]]],
        [t.translation.x, t.translation.y, t.translation.z],
    )
}

/// Frames 0..=n in the world frame: frame 0 is the base, frame i follows link i (without the tool).
pub fn frames(robot: &Robot, q: &[f64]) -> Result<Vec<Iso>, RobotError> {
    robot.check_q(q)?;
    let mut out = Vec::with_capacity(robot.n() + 1);
    frames_into(robot, q, &mut out);
    Ok(out)
}

/// [`frames`] into a caller's buffer (no allocation once it is large enough). `q` must have one entry per
/// joint (unchecked).
pub fn frames_into(robot: &Robot, q: &[f64], out: &mut Vec<Iso>) {
    out.clear();
    out.push(robot.base);
    let mut t = robot.base;
    for (i, j) in robot.joints.iter().enumerate() {
        t *= j.pre;
        apply_motion(&mut t, j.kind, &j.axis, robot.steps()[i].z, q[i] + j.offset);
        t *= j.post;
        out.push(t);
    }
}

/// The origins of frames 0..=n (the positions of ⁰T₀ … ⁰Tₙ) into `out`, without building the frames: what
/// a collision check of link capsules needs. `q` must have one entry per joint (unchecked).
pub fn origins(robot: &Robot, q: &[f64], out: &mut Vec<[f64; 3]>) {
    out.clear();
    let b = robot.base.translation.vector;
    out.push([b.x, b.y, b.z]);
    #[cfg(target_arch = "x86_64")]
    if has_fma() {
        // SAFETY: the CPU has FMA and AVX2 (checked just above)
        unsafe { origins_fused(robot, q, out) };
        return;
    }
    origins_body::<Plain>(robot, q, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma,avx2")]
unsafe fn origins_fused(robot: &Robot, q: &[f64], out: &mut Vec<[f64; 3]>) {
    origins_body::<Fused>(robot, q, out);
}

#[inline(always)]
fn origins_body<A: Arith>(robot: &Robot, q: &[f64], out: &mut Vec<[f64; 3]>) {
    // frame i + 1 is the pose just after joint i moves, times its fixed `post`: where the walk has it
    let steps = robot.steps();
    let out = std::cell::RefCell::new(out);
    let last = fk_walk::<A>(
        robot,
        q,
        &mut |i, _, p| {
            if i > 0 && steps[i - 1].origin == Origin::AfterFixed {
                out.borrow_mut().push(*p);
            }
        },
        &mut |i, r, p| match steps[i].origin {
            Origin::AtJoint => out.borrow_mut().push(*p),
            Origin::AfterFixed => {}
            Origin::Through => {
                let t = robot.joints[i].post.translation.vector;
                out.borrow_mut().push([
                    A::madd(r[0][0], t.x, A::madd(r[0][1], t.y, A::madd(r[0][2], t.z, p[0]))),
                    A::madd(r[1][0], t.x, A::madd(r[1][1], t.y, A::madd(r[1][2], t.z, p[1]))),
                    A::madd(r[2][0], t.x, A::madd(r[2][1], t.y, A::madd(r[2][2], t.z, p[2]))),
                ]);
            }
        },
    );
    if steps.last().is_some_and(|s| s.origin == Origin::AfterFixed) {
        let p = last.translation.vector;
        out.borrow_mut().push([p.x, p.y, p.z]);
    }
}

/// One frame origin of four configurations: its x, y and z, each in four lanes (lane l is configuration l).
pub type Lanes = [[f64; 4]; 3];

/// [`origins`] of four configurations at once, each value of the walk four lanes wide (lane l is `qs[l]`),
/// as VAMP batches its FK: one four-lane sin/cos per joint and every product for all four, with the numbers
/// [`origins`] gives each configuration. Origin k of configuration l is at `out[k][·][l]`, the layout the
/// walk makes, so nothing is transposed for a configuration the caller never reads. Each `qs[l]` must have
/// one entry per joint.
pub fn origins4_lanes(robot: &Robot, qs: [&[f64]; 4], out: &mut Vec<Lanes>) {
    debug_assert!(qs.iter().all(|q| q.len() == robot.n()));
    out.clear();
    #[cfg(target_arch = "x86_64")]
    if has_fma() {
        // SAFETY: the CPU has FMA and AVX2 (checked just above)
        unsafe { origins4_fused(robot, qs, out) };
        return;
    }
    origins4_lanes_by_one(robot, qs, out);
}

/// [`origins4_lanes`] one configuration after the other (without AVX2).
fn origins4_lanes_by_one(robot: &Robot, qs: [&[f64]; 4], out: &mut Vec<Lanes>) {
    out.clear();
    let mut one = Vec::new();
    for (l, q) in qs.iter().enumerate() {
        origins(robot, q, &mut one);
        out.resize(one.len(), [[0.0; 4]; 3]);
        for (lanes, p) in out.iter_mut().zip(&one) {
            for c in 0..3 {
                lanes[c][l] = p[c];
            }
        }
    }
}

/// The walk of [`fk_walk`] with every entry of the pose four lanes wide in 256-bit registers, and the
/// origins where [`origins_body`] takes them: the same operations in the same order, so the same numbers.
/// (Explicit vectors: the compiler's own vectors of lane arrays split them and stall on partial loads.)
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma,avx2")]
fn origins4_fused(robot: &Robot, qs: [&[f64]; 4], out: &mut Vec<Lanes>) {
    use crate::simd::F4;
    let b = robot.base.translation.vector;
    out.push([[b.x; 4], [b.y; 4], [b.z; 4]]);
    let t = robot.first();
    let m = t.rotation.matrix();
    let mut r: [[F4; 3]; 3] = std::array::from_fn(|k| std::array::from_fn(|c| F4::splat(m[(k, c)])));
    let mut p: [F4; 3] = std::array::from_fn(|k| F4::splat(t.translation.vector[k]));
    #[target_feature(enable = "fma,avx2")]
    #[inline]
    fn push(out: &mut Vec<Lanes>, p: &[F4; 3]) {
        let mut a = [[0.0; 4]; 3];
        for (v, lanes) in p.iter().zip(&mut a) {
            v.store(lanes);
        }
        out.push(a);
    }
    let steps = robot.steps();
    for (i, step) in steps.iter().enumerate() {
        if i > 0 && steps[i - 1].origin == Origin::AfterFixed {
            push(out, &p);
        }
        let x = F4::new(qs[0][i], qs[1][i], qs[2][i], qs[3][i]).add(F4::splat(step.offset));
        match (step.kind, step.z) {
            (JointKind::Revolute, true) => {
                let (s, c) = x.sin_cos();
                for row in r.iter_mut() {
                    let (a, b) = (row[0], row[1]);
                    row[0] = c.madd(a, s.mul(b));
                    row[1] = c.madd(b, s.mul(a).neg());
                }
            }
            (JointKind::Prismatic, true) => {
                for k in 0..3 {
                    p[k] = r[k][2].madd(x, p[k]);
                }
            }
            (JointKind::Prismatic, false) => {
                let axis = step.axis;
                let (ax, ay, az) = (x.mul(F4::splat(axis.x)), x.mul(F4::splat(axis.y)), x.mul(F4::splat(axis.z)));
                for k in 0..3 {
                    p[k] = r[k][0].madd(ax, r[k][1].madd(ay, r[k][2].madd(az, p[k])));
                }
            }
            (JointKind::Revolute, false) => {
                // about another axis: lane by lane through the scalar motion
                let mut rl = [[[0.0; 4]; 3]; 3];
                let mut pl = [[0.0; 4]; 3];
                let mut xl = [0.0; 4];
                x.store(&mut xl);
                for k in 0..3 {
                    p[k].store(&mut pl[k]);
                    for c in 0..3 {
                        r[k][c].store(&mut rl[k][c]);
                    }
                }
                for l in 0..4 {
                    let mut rr: [[f64; 3]; 3] = std::array::from_fn(|k| std::array::from_fn(|c| rl[k][c][l]));
                    let mut pp = [pl[0][l], pl[1][l], pl[2][l]];
                    move_rows::<Fused>(&mut rr, &mut pp, step.kind, step.z, &step.axis, xl[l], (0.0, 1.0));
                    for k in 0..3 {
                        for c in 0..3 {
                            rl[k][c][l] = rr[k][c];
                        }
                    }
                }
                for k in 0..3 {
                    for c in 0..3 {
                        r[k][c] = F4::load(&rl[k][c]);
                    }
                }
            }
        }
        match step.origin {
            Origin::AtJoint => push(out, &p),
            Origin::AfterFixed => {}
            Origin::Through => {
                let t = robot.joints[i].post.translation.vector;
                let (tx, ty, tz) = (F4::splat(t.x), F4::splat(t.y), F4::splat(t.z));
                let o: [F4; 3] = std::array::from_fn(|k| r[k][0].madd(tx, r[k][1].madd(ty, r[k][2].madd(tz, p[k]))));
                push(out, &o);
            }
        }
        match &step.after {
            Fixed::Dh { ca, sa, a, d } => {
                let (ca, sa, a, d) = (F4::splat(*ca), F4::splat(*sa), F4::splat(*a), F4::splat(*d));
                for k in 0..3 {
                    let (x0, y0, z0) = (r[k][0], r[k][1], r[k][2]);
                    p[k] = p[k].add(a.madd(x0, d.mul(z0)));
                    r[k][1] = ca.madd(y0, sa.mul(z0));
                    r[k][2] = ca.madd(z0, sa.mul(y0).neg());
                }
            }
            Fixed::Shift { a, d } => {
                let (a, d) = (F4::splat(*a), F4::splat(*d));
                for k in 0..3 {
                    p[k] = p[k].add(a.madd(r[k][0], d.mul(r[k][2])));
                }
            }
            Fixed::Quarter { sa, a, d } => {
                let (sa, a, d) = (F4::splat(*sa), F4::splat(*a), F4::splat(*d));
                for k in 0..3 {
                    let (x0, y0, z0) = (r[k][0], r[k][1], r[k][2]);
                    p[k] = p[k].add(a.madd(x0, d.mul(z0)));
                    r[k][1] = sa.mul(z0);
                    r[k][2] = sa.mul(y0).neg();
                }
            }
            Fixed::General(f) => {
                let fm = f.rotation.matrix();
                let fp = f.translation.vector;
                let old = r;
                let s = F4::splat;
                for k in 0..3 {
                    p[k] = p[k].add(old[k][0].madd(s(fp.x), old[k][1].madd(s(fp.y), old[k][2].mul(s(fp.z)))));
                    for c in 0..3 {
                        r[k][c] =
                            old[k][0].madd(s(fm[(0, c)]), old[k][1].madd(s(fm[(1, c)]), old[k][2].mul(s(fm[(2, c)]))));
                    }
                }
            }
        }
    }
    if steps.last().is_some_and(|s| s.origin == Origin::AfterFixed) {
        push(out, &p);
    }
}

/// Frame k (0..=n) in the world frame: ⁰Tₖ = base·A₁⋯Aₖ.
pub fn frame(robot: &Robot, q: &[f64], k: usize) -> Result<Iso, RobotError> {
    if k > robot.n() {
        return Err(RobotError::FrameIndex { n: robot.n(), found: k });
    }
    Ok(frames(robot, q)?[k])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fast walk (fused and plain, the origins too) against the frames composed transform by transform,
    /// on random chains with revolute and prismatic joints about tilted axes.
    #[test]
    fn the_walk_equals_the_composed_frames() {
        crate::model::testing::on_random_chains(17, |robot, q, _, _| {
            let frames = frames(robot, q).unwrap();
            let n = robot.n();
            let composed = frames[n] * robot.tool;
            for walked in [fk_unchecked(robot, q), fk_body::<Plain>(robot, q, &mut |_, _, _| {})] {
                let d = (walked.to_homogeneous() - composed.to_homogeneous()).abs().max();
                assert!(d < 1e-12, "n = {n}: {d:e}");
            }
            let mut o = Vec::new();
            origins(robot, q, &mut o);
            for (k, f) in frames.iter().enumerate() {
                let p = f.translation.vector;
                assert!((p - nalgebra::Vector3::from(o[k])).abs().max() < 1e-12, "origin {k} of {n}");
            }
        });
    }

    /// The four-lane walk puts each lane's origins where the composed frames of that configuration have
    /// them, and gives the numbers the one-configuration walk gives.
    #[test]
    fn four_configurations_walk_as_one_does() {
        crate::model::testing::on_random_chains(23, |robot, q, qd, qdd| {
            let n = robot.n();
            let fourth: Vec<f64> = q.iter().map(|x| 2.5 - 0.7 * x).collect();
            let qs = [q, qd, qdd, fourth.as_slice()];
            let (mut lanes, mut by_one) = (Vec::new(), Vec::new());
            origins4_lanes(robot, qs, &mut lanes);
            assert_eq!(lanes.len(), n + 1);
            origins4_lanes_by_one(robot, qs, &mut by_one);
            for l in 0..4 {
                let frames = frames(robot, qs[l]).unwrap();
                let mut one = Vec::new();
                origins(robot, qs[l], &mut one);
                let lane: Vec<[f64; 3]> = lanes.iter().map(|p| [p[0][l], p[1][l], p[2][l]]).collect();
                assert_eq!(lane, one, "lanes: lane {l} of {n}");
                let lane: Vec<[f64; 3]> = by_one.iter().map(|p| [p[0][l], p[1][l], p[2][l]]).collect();
                assert_eq!(lane, one, "lanes one by one: lane {l} of {n}");
                for (k, f) in frames.iter().enumerate() {
                    let p = f.translation.vector;
                    let o = nalgebra::Vector3::new(lanes[k][0][l], lanes[k][1][l], lanes[k][2][l]);
                    assert!((p - o).abs().max() < 1e-12, "lane {l}, origin {k} of {n}");
                }
            }
        });
    }

    /// A chain without joints (a fixed tool on a base): FK, on every path, and the Jacobian's pose are base·tool.
    #[test]
    fn no_joints_give_base_times_tool() {
        let axis = nalgebra::Unit::new_normalize(nalgebra::Vector3::new(0.3, -0.2, 1.0));
        let base = Iso::from_parts(
            nalgebra::Translation3::new(0.1, -0.4, 0.7),
            nalgebra::Rotation3::from_axis_angle(&axis, 0.8),
        );
        let tool = Iso::from_parts(
            nalgebra::Translation3::new(0.0, 0.2, 0.3),
            nalgebra::Rotation3::from_axis_angle(&axis, -1.9),
        );
        let robot = Robot::new("fixed", Vec::new(), base, tool).unwrap();
        let expected = (base * tool).to_homogeneous();
        let (pose, jac) =
            crate::kinematics::jacobian::fk_jacobian(&robot, &[], crate::kinematics::jacobian::JacobianFrame::World)
                .unwrap();
        for walked in [fk(&robot, &[]).unwrap(), fk_body::<Plain>(&robot, &[], &mut |_, _, _| {}), pose] {
            assert!((walked.to_homogeneous() - expected).abs().max() < 1e-15);
        }
        assert_eq!(jac.ncols(), 0);
    }
}
