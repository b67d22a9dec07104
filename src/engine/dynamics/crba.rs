//! The joint-space mass matrix M(q) by the composite rigid body algorithm (Featherstone, "Rigid Body
//! Dynamics Algorithms", §6.2; lecture 4): each body's composite inertia (itself and everything beyond it)
//! times its joint's motion gives one column, carried back to the joints before it.

use nalgebra::DMatrix;

use super::small::{add, axpy, cross, dot, mul, rows, scale, v3, with_scratch, M3, V3};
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

/// [`mass_matrix`] into a column-major n×n slice (no allocation after the first call on a thread).
///
/// Everything is expressed in the world frame: each body's spatial inertia about the world origin,
/// (m, h = m·c, I_O = I_c + m(|c|²·1 − c cᵀ)), so that composite bodies are plain sums; the momentum of
/// composite i under joint i's unit motion, projected on joint j's axis about its origin, is M_ij.
pub fn mass_matrix_into(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64]) {
    with_scratch(&SCRATCH, robot.n(), |js| crba_world(robot, q, drives, m, js, &mut MassOnly));
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Vec<Joint>> = const { std::cell::RefCell::new(Vec::new()) };
    static FORCES: std::cell::RefCell<Vec<[V3; 2]>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// M(q) and the bias b(q, q̇) = C(q, q̇)q̇ + g(q) (+ the drives' friction) in one pass over the chain, for
/// forward dynamics: the bias is Newton–Euler in world-origin Plücker coordinates on the same kinematics
/// and the same world inertias as the mass matrix (Featherstone §5.3): V_i = V_{i−1} + S_i q̇_i,
/// A_i = A_{i−1} + V_i × S_i q̇_i from A_0 = (0, −g), f_i = I_i A_i + V_i ×* I_i V_i, b_i = S_iᵀ Σ_{k≥i} f_k.
pub(crate) fn mass_matrix_and_bias_into(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    gravity: nalgebra::Vector3<f64>,
    drives: bool,
    m: &mut [f64],
    bias: &mut [f64],
) {
    let n = robot.n();
    with_scratch(&FORCES, n, |forces| {
        let mut b = Bias {
            qd,
            out: bias,
            forces,
            vw: [0.0; 3],
            vv: [0.0; 3],
            aw: [0.0; 3],
            av: scale(v3(&gravity), -1.0),
            fcm: [0.0; 3],
            fcf: [0.0; 3],
        };
        with_scratch(&SCRATCH, n, |js| crba_world(robot, q, drives, m, js, &mut b))
    });
}

/// What a pass computes besides the mass matrix, per body on the way out and per joint on the way back.
trait Extra {
    fn body<A: Arith>(&mut self, i: usize, w: V3, v: V3, inertia_o: &Sym, h: V3, mass: f64);
    fn back<A: Arith>(&mut self, i: usize, w: V3, v: V3, robot: &Robot, drives: bool);
}

/// The mass matrix alone.
struct MassOnly;

impl Extra for MassOnly {
    #[inline(always)]
    fn body<A: Arith>(&mut self, _: usize, _: V3, _: V3, _: &Sym, _: V3, _: f64) {}
    #[inline(always)]
    fn back<A: Arith>(&mut self, _: usize, _: V3, _: V3, _: &Robot, _: bool) {}
}

/// The bias: joint velocities, where to write it, and the running spatial velocity (vw, vv), acceleration
/// (aw, av) and composite force (fcm, fcf) at the world origin.
struct Bias<'a> {
    qd: &'a [f64],
    out: &'a mut [f64],
    /// Per body the spatial force f_i = I_i A_i + V_i ×* I_i V_i (moment about the origin, force).
    forces: &'a mut [[V3; 2]],
    vw: V3,
    vv: V3,
    aw: V3,
    av: V3,
    fcm: V3,
    fcf: V3,
}

impl Extra for Bias<'_> {
    #[inline(always)]
    fn body<A: Arith>(&mut self, i: usize, w: V3, v: V3, inertia_o: &Sym, h: V3, mass: f64) {
        let x = self.qd[i];
        let (sw, sv) = (scale(w, x), scale(v, x));
        let (pw, pv) = (self.vw, self.vv);
        let (vw, vv) = (add(pw, sw), add(pv, sv));
        // A_i = A_{i−1} + V_{i−1} × S q̇ (the same as with V_i: S q̇ × S q̇ = 0)
        let aw = add(self.aw, cross::<A>(pw, sw));
        let av = add(self.av, add(cross::<A>(pw, sv), cross::<A>(pv, sw)));
        // momentum I V and I A: (I_O ω + h × v, m v + ω × h)
        let l = add(sym_mul::<A>(inertia_o, vw), cross::<A>(h, vv));
        let pm = axpy::<A>(cross::<A>(vw, h), mass, vv);
        let la = add(sym_mul::<A>(inertia_o, aw), cross::<A>(h, av));
        let pa = axpy::<A>(cross::<A>(aw, h), mass, av);
        // f = I A + V ×* (I V), with (ω, v) ×* (n, f) = (ω × n + v × f, ω × f)
        self.forces[i] = [add(la, add(cross::<A>(vw, l), cross::<A>(vv, pm))), add(pa, cross::<A>(vw, pm))];
        (self.vw, self.vv, self.aw, self.av) = (vw, vv, aw, av);
    }

    #[inline(always)]
    fn back<A: Arith>(&mut self, i: usize, w: V3, v: V3, robot: &Robot, drives: bool) {
        self.fcm = add(self.fcm, self.forces[i][0]);
        self.fcf = add(self.fcf, self.forces[i][1]);
        self.out[i] = dot::<A>(w, self.fcm) + dot::<A>(v, self.fcf);
        if drives {
            self.out[i] += robot.links()[i + 1].drive.torque(self.qd[i], 0.0);
        }
    }
}

#[derive(Clone, Copy, Default)]
struct Joint {
    /// The joint's unit motion as a twist at the world origin (Plücker): (ω, v_O) = (a, o × a) for a
    /// revolute joint, (0, a) for a prismatic one.
    w: V3,
    v: V3,
    mass: f64,
    h: V3,
    inertia_o: Sym,
}

fn crba_world<E: Extra>(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64], js: &mut [Joint], extra: &mut E) {
    #[cfg(target_arch = "x86_64")]
    if crate::engine::spatial::trig::has_fma() {
        // SAFETY: the CPU has FMA and AVX2 (checked just above)
        return unsafe { crba_fused(robot, q, drives, m, js, extra) };
    }
    crba_body::<Plain, E>(robot, q, drives, m, js, extra)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma,avx2")]
unsafe fn crba_fused<E: Extra>(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64], js: &mut [Joint], extra: &mut E) {
    crba_body::<Fused, E>(robot, q, drives, m, js, extra)
}

#[inline(always)]
fn crba_body<A: Arith, E: Extra>(
    robot: &Robot,
    q: &[f64],
    drives: bool,
    m: &mut [f64],
    js: &mut [Joint],
    extra: &mut E,
) {
    let n = robot.n();
    // forward, on the FK loop: each joint's axis and origin, and each body's inertia about the world origin
    fk_walk::<A>(robot, q, &mut |_, _, _| {}, &mut |i, r, p| {
        // a joint's motion leaves its own axis, and a rotation its origin, where they were: both can be
        // read off the moved frame
        let step = &robot.steps()[i];
        let axis = if step.z { [r[0][2], r[1][2], r[2][2]] } else { mul::<A>(r, v3(&step.axis.into_inner())) };
        let origin = *p;
        let b = robot.body(i);
        let c = add(*p, mul::<A>(r, v3(&b.com)));
        let inertia_o = inertia_about_origin::<A>(r, &b.inertia, b.diagonal, b.mass, c);
        let (w, v) = match step.kind {
            JointKind::Revolute => (axis, cross::<A>(origin, axis)),
            JointKind::Prismatic => ([0.0; 3], axis),
        };
        let h = scale(c, b.mass);
        extra.body::<A>(i, w, v, &inertia_o, h, b.mass);
        js[i] = Joint { w, v, mass: b.mass, h, inertia_o };
    });
    // backward: composites as sums, one column each
    let (mut cm, mut ch, mut ci): (f64, V3, Sym) = (0.0, [0.0; 3], [0.0; 6]);
    for i in (0..n).rev() {
        cm += js[i].mass;
        ch = add(ch, js[i].h);
        let io = &js[i].inertia_o;
        ci = [ci[0] + io[0], ci[1] + io[1], ci[2] + io[2], ci[3] + io[3], ci[4] + io[4], ci[5] + io[5]];
        // the momentum (l about the origin, p) of composite i moving with joint i's unit twist (ω, v)
        let (w, v) = (js[i].w, js[i].v);
        let pm = add(scale(v, cm), cross::<A>(w, ch));
        let l = add(sym_mul::<A>(&ci, w), cross::<A>(ch, v));
        // M_ij = S_jᵀ·h: the power of that momentum on joint j's unit twist
        for (j, jj) in js[..=i].iter().enumerate() {
            let value = A::madd(jj.w[0], l[0], A::madd(jj.w[1], l[1], A::madd(jj.w[2], l[2], dot::<A>(jj.v, pm))));
            m[i * n + j] = value;
            m[j * n + i] = value;
        }
        if drives {
            m[i * n + i] += robot.links()[i + 1].drive.reflected_inertia();
        }
        extra.back::<A>(i, w, v, robot, drives);
    }
}

/// A body's inertia about the world origin: R·I·Rᵀ (as Σₖ dₖ rₖ rₖᵀ for a diagonal I) plus m(|c|²·1 − c cᵀ).
#[inline(always)]
fn inertia_about_origin<A: Arith>(r: &M3, ib: &nalgebra::Matrix3<f64>, diagonal: bool, mass: f64, c: V3) -> Sym {
    let c2 = dot::<A>(c, c);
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
    let e = |row: usize, col: usize| {
        let ric = A::madd(ri[row][0], r[col][0], A::madd(ri[row][1], r[col][1], ri[row][2] * r[col][2]));
        let shift = if row == col { c2 - c[row] * c[col] } else { -c[row] * c[col] };
        A::madd(mass, shift, ric)
    };
    [e(0, 0), e(1, 1), e(2, 2), e(0, 1), e(0, 2), e(1, 2)]
}

/// A symmetric 3×3 matrix as (xx, yy, zz, xy, xz, yz).
type Sym = [f64; 6];

/// S·v for a symmetric S.
#[inline(always)]
fn sym_mul<A: Arith>(s: &Sym, v: V3) -> V3 {
    [
        A::madd(s[0], v[0], A::madd(s[3], v[1], s[4] * v[2])),
        A::madd(s[3], v[0], A::madd(s[1], v[1], s[5] * v[2])),
        A::madd(s[4], v[0], A::madd(s[5], v[1], s[2] * v[2])),
    ]
}
