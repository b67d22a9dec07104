//! The joint-space mass matrix M(q) by the composite rigid body algorithm (Featherstone, "Rigid Body
//! Dynamics Algorithms", §6.2; lecture 4): each body's composite inertia (itself and everything beyond it)
//! times its joint's motion gives one column, carried back to the joints before it.

use nalgebra::DMatrix;

use super::small::{add, cross, dot, mul, rows, scale, v3, M3, V3};
use super::{check, DynamicsError};
use crate::engine::kinematics::fk::fk_walk;
use crate::engine::model::{JointKind, Robot};
use crate::engine::spatial::trig::{Arith, Fused, Plain};

/// M(q), n×n, symmetric positive (semi-)definite. Includes the drives' reflected inertia G²·Jm when
/// `drives` is set and they are given.
pub fn mass_matrix(robot: &Robot, q: &[f64], drives: bool) -> Result<DMatrix<f64>, DynamicsError> {
    check(robot, "q", q)?;
    let n = robot.n();
    let mut m = DMatrix::zeros(n, n);
    mass_matrix_into(robot, q, drives, m.as_mut_slice());
    Ok(m)
}

/// [`mass_matrix`] into a column-major n×n slice (no allocation for up to 16 joints).
///
/// Everything is expressed in the world frame: each body's spatial inertia about the world origin,
/// (m, h = m·c, I_O = I_c + m(|c|²·1 − c cᵀ)), so that composite bodies are plain sums; the momentum of
/// composite i under joint i's unit motion, projected on joint j's axis about its origin, is M_ij.
pub fn mass_matrix_into(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64]) {
    const MAX: usize = 16;
    let n = robot.n();
    if n > MAX {
        let mut heap = vec![Joint::default(); n];
        return crba_world(robot, q, drives, m, &mut heap);
    }
    let mut joints = [Joint::default(); MAX];
    crba_world(robot, q, drives, m, &mut joints[..n]);
}

#[derive(Clone, Copy, Default)]
struct Joint {
    axis: V3,
    origin: V3,
    mass: f64,
    h: V3,
    inertia_o: M3,
}

fn crba_world(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64], js: &mut [Joint]) {
    #[cfg(target_arch = "x86_64")]
    if crate::engine::spatial::trig::has_fma() {
        // SAFETY: the CPU has FMA and AVX2 (checked just above)
        return unsafe { crba_fused(robot, q, drives, m, js) };
    }
    crba_body::<Plain>(robot, q, drives, m, js)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma,avx2")]
unsafe fn crba_fused(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64], js: &mut [Joint]) {
    crba_body::<Fused>(robot, q, drives, m, js)
}

#[inline(always)]
fn crba_body<A: Arith>(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64], js: &mut [Joint]) {
    let n = robot.n();
    // forward, on the FK loop: each joint's axis and origin, and each body's inertia about the world origin
    let joint_frame = std::cell::Cell::new(([0.0; 3], [0.0; 3]));
    fk_walk::<A>(
        robot,
        q,
        &mut |i, r, p| {
            let step = &robot.steps()[i];
            let axis = if step.z { [r[0][2], r[1][2], r[2][2]] } else { mul::<A>(r, v3(&step.axis.into_inner())) };
            joint_frame.set((axis, *p));
        },
        &mut |i, r, p| {
            let (axis, origin) = joint_frame.get();
            let b = robot.body(i);
            let c = add(*p, mul::<A>(r, v3(&b.com)));
            let inertia_o = inertia_about_origin::<A>(r, &b.inertia, b.mass, c);
            js[i] = Joint { axis, origin, mass: b.mass, h: scale(c, b.mass), inertia_o };
        },
    );
    // backward: composites as sums, one column each
    let (mut cm, mut ch, mut ci): (f64, V3, M3) = (0.0, [0.0; 3], [[0.0; 3]; 3]);
    for i in (0..n).rev() {
        cm += js[i].mass;
        ch = add(ch, js[i].h);
        for (row, jrow) in ci.iter_mut().zip(&js[i].inertia_o) {
            for (x, y) in row.iter_mut().zip(jrow) {
                *x += y;
            }
        }
        let (a, o) = (js[i].axis, js[i].origin);
        // the twist of joint i's unit motion at the world origin: (ω, v_O)
        let (w, v) = match robot.joints[i].kind {
            JointKind::Revolute => (a, cross::<A>(o, a)),
            JointKind::Prismatic => ([0.0; 3], a),
        };
        let pm = add(scale(v, cm), cross::<A>(w, ch));
        let l = add(mul::<A>(&ci, w), cross::<A>(ch, v));
        for j in 0..=i {
            let (aj, oj) = (js[j].axis, js[j].origin);
            let value = match robot.joints[j].kind {
                JointKind::Revolute => dot::<A>(aj, add(l, scale(cross::<A>(oj, pm), -1.0))),
                JointKind::Prismatic => dot::<A>(aj, pm),
            };
            m[i * n + j] = value;
            m[j * n + i] = value;
        }
        if drives {
            m[i * n + i] += robot.links()[i + 1].drive.reflected_inertia();
        }
    }
}

/// A body's inertia about the world origin: R·I·Rᵀ (as Σₖ dₖ rₖ rₖᵀ for a diagonal I) plus m(|c|²·1 − c cᵀ).
#[inline(always)]
fn inertia_about_origin<A: Arith>(r: &M3, ib: &nalgebra::Matrix3<f64>, mass: f64, c: V3) -> M3 {
    let c2 = dot::<A>(c, c);
    let diagonal = ib[(0, 1)] == 0.0 && ib[(0, 2)] == 0.0 && ib[(1, 2)] == 0.0;
    let mut ri = [[0.0; 3]; 3];
    if diagonal {
        let d = [ib[(0, 0)], ib[(1, 1)], ib[(2, 2)]];
        for row in 0..3 {
            ri[row] = [r[row][0] * d[0], r[row][1] * d[1], r[row][2] * d[2]];
        }
    } else {
        let ibr = rows(ib);
        for row in 0..3 {
            for col in 0..3 {
                ri[row][col] =
                    A::madd(r[row][0], ibr[0][col], A::madd(r[row][1], ibr[1][col], r[row][2] * ibr[2][col]));
            }
        }
    }
    let mut io = [[0.0; 3]; 3];
    for row in 0..3 {
        for col in row..3 {
            let ric = A::madd(ri[row][0], r[col][0], A::madd(ri[row][1], r[col][1], ri[row][2] * r[col][2]));
            let shift = if row == col { c2 - c[row] * c[col] } else { -c[row] * c[col] };
            let v = A::madd(mass, shift, ric);
            io[row][col] = v;
            io[col][row] = v;
        }
    }
    io
}
