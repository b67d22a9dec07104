//! The joint-space mass matrix M(q) by the composite rigid body algorithm (Featherstone, "Rigid Body
//! Dynamics Algorithms", §6.2; lecture 4): each body's composite inertia (itself and everything beyond it)
//! times its joint's motion gives one column, carried back to the joints before it.

use nalgebra::DMatrix;

use super::small::{add, cross, dot, mul, rows, scale, v3, M3, V3};
use super::{check, DynamicsError};
use crate::engine::model::chain::{Fixed, Iso};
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
    // forward, the FK way: t is the world pose of joint i's frame before its motion, then of body i
    let first = robot.first();
    let mut r = rows(first.rotation.matrix());
    let mut p = v3(&first.translation.vector);
    for i in 0..n {
        let step = &robot.steps()[i];
        let axis = if step.z { [r[0][2], r[1][2], r[2][2]] } else { mul::<A>(&r, v3(&step.axis.into_inner())) };
        let origin = p;
        let x = q[i] + step.offset;
        match (step.kind, step.z) {
            (JointKind::Revolute, true) => {
                let (s, c) = crate::engine::spatial::trig::sin_cos_with::<A>(x);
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
            _ => {
                let mut t = to_iso(&r, &p);
                crate::engine::model::chain::apply_motion(&mut t, step.kind, &step.axis, false, x);
                r = rows(t.rotation.matrix());
                p = v3(&t.translation.vector);
            }
        }
        // body i: its centre and its inertia about the world origin
        let b = robot.body(i);
        let c = add(p, mul::<A>(&r, v3(&b.com)));
        let ib = &b.inertia;
        let diagonal = ib[(0, 1)] == 0.0 && ib[(0, 2)] == 0.0 && ib[(1, 2)] == 0.0;
        let c2 = dot::<A>(c, c);
        let mut io = [[0.0; 3]; 3];
        if diagonal {
            // R·diag(d)·Rᵀ = Σₖ dₖ rₖ rₖᵀ with rₖ the columns of R
            let d = [ib[(0, 0)], ib[(1, 1)], ib[(2, 2)]];
            for row in 0..3 {
                let rd = [r[row][0] * d[0], r[row][1] * d[1], r[row][2] * d[2]];
                for col in row..3 {
                    let ric = A::madd(rd[0], r[col][0], A::madd(rd[1], r[col][1], rd[2] * r[col][2]));
                    let shift = if row == col { c2 - c[row] * c[col] } else { -c[row] * c[col] };
                    let v = A::madd(b.mass, shift, ric);
                    io[row][col] = v;
                    io[col][row] = v;
                }
            }
        } else {
            let ibr = rows(ib);
            let mut ri = [[0.0; 3]; 3];
            for row in 0..3 {
                for col in 0..3 {
                    ri[row][col] =
                        A::madd(r[row][0], ibr[0][col], A::madd(r[row][1], ibr[1][col], r[row][2] * ibr[2][col]));
                }
            }
            for row in 0..3 {
                for col in row..3 {
                    let ric = A::madd(ri[row][0], r[col][0], A::madd(ri[row][1], r[col][1], ri[row][2] * r[col][2]));
                    let shift = if row == col { c2 - c[row] * c[col] } else { -c[row] * c[col] };
                    let v = A::madd(b.mass, shift, ric);
                    io[row][col] = v;
                    io[col][row] = v;
                }
            }
        }
        js[i] = Joint { axis, origin, mass: b.mass, h: scale(c, b.mass), inertia_o: io };
        // on to joint i+1's frame
        match &step.after {
            Fixed::Dh { ca, sa, a, d } => {
                for k in 0..3 {
                    let (x0, y0, z0) = (r[k][0], r[k][1], r[k][2]);
                    p[k] += A::madd(*a, x0, d * z0);
                    r[k][1] = A::madd(*ca, y0, sa * z0);
                    r[k][2] = A::madd(*ca, z0, -(sa * y0));
                }
            }
            Fixed::General(f) => {
                let fm = f.rotation.matrix();
                let fp = f.translation.vector;
                let old = r;
                for k in 0..3 {
                    p[k] += A::madd(old[k][0], fp.x, A::madd(old[k][1], fp.y, old[k][2] * fp.z));
                    for col in 0..3 {
                        r[k][col] = A::madd(
                            old[k][0],
                            fm[(0, col)],
                            A::madd(old[k][1], fm[(1, col)], old[k][2] * fm[(2, col)]),
                        );
                    }
                }
            }
        }
    }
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

fn to_iso(r: &M3, p: &V3) -> Iso {
    let m = nalgebra::Matrix3::new(r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2]);
    Iso::from_parts(nalgebra::Translation3::new(p[0], p[1], p[2]), nalgebra::Rotation3::from_matrix_unchecked(m))
}
