//! The joint-space mass matrix M(q) by the composite rigid body algorithm (Featherstone, "Rigid Body
//! Dynamics Algorithms", §6.2; lecture 4): each body's composite inertia (itself and everything beyond it)
//! times its joint's motion gives one column, carried back to the joints before it.

use nalgebra::DMatrix;

use super::small::{add, axpy, cross, dot, mul, rows, scale, v3, with_scratch, M3, V3};
use super::{check, DynamicsError};
use crate::kinematics::fk::fk_walk;
use crate::model::{JointKind, Robot};
use crate::spatial::trig::{Arith, Plain};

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
    crba_world(robot, q, drives, m, &mut MassOnly);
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
        let mut b = Bias::new(qd, gravity, bias, forces);
        crba_world(robot, q, drives, m, &mut b)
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

impl<'a> Bias<'a> {
    /// At rest at the base, which accelerates upwards against gravity.
    fn new(qd: &'a [f64], gravity: nalgebra::Vector3<f64>, out: &'a mut [f64], forces: &'a mut [[V3; 2]]) -> Self {
        let zero = [0.0; 3];
        Bias { qd, out, forces, vw: zero, vv: zero, aw: zero, av: scale(v3(&gravity), -1.0), fcm: zero, fcf: zero }
    }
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

fn crba_world<E: Extra>(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64], extra: &mut E) {
    #[cfg(target_arch = "x86_64")]
    if crate::spatial::trig::has_fma() {
        // SAFETY: the CPU has FMA and AVX2 (checked just above)
        return unsafe { wide::crba(robot, q, drives, m, extra) };
    }
    with_scratch(&SCRATCH, robot.n(), |js| crba_body::<Plain, E>(robot, q, drives, m, js, extra))
}

/// The same algorithm four lanes wide, on the [`ZBody`](crate::dynamics::ZBody) records. Lanes that
/// a product needs one at a time are broadcast from memory, not shuffled out of registers (shuffles all
/// compete for one execution port), and the entries of M come four at a time from the joint twists stored
/// component by component.
#[cfg(target_arch = "x86_64")]
mod wide {
    use std::cell::RefCell;

    use super::{Extra, Sym};
    use crate::dynamics::frame::Frame;
    use crate::model::bodies::ZBody;
    use crate::model::Robot;
    use crate::simd::{by_length, written_out, F4};
    use crate::spatial::trig::Fused;

    /// What the backward pass needs of one body.
    #[derive(Clone, Copy)]
    pub(super) struct Body {
        /// the joint's unit twist at the world origin (ω, v_O)
        w: [f64; 4],
        v: [f64; 4],
        /// m·c and the inertia about the world origin in the world frame: its diagonal (xx, yy, zz) and
        /// off-diagonal (xy, xz, yz) entries
        h: [f64; 4],
        diagonal: [f64; 4],
        off: [f64; 4],
    }

    impl Body {
        const ZERO: Body = Body { w: [0.0; 4], v: [0.0; 4], h: [0.0; 4], diagonal: [0.0; 4], off: [0.0; 4] };
    }

    /// Four joints by component: their unit twists (ωx of the four, ωy, ωz, vx, vy, vz), then the sines and
    /// cosines of their angles.
    type Block = [[f64; 4]; 8];

    /// Chains longer than eight joints (which run the written-out kernel) and up to this many take their
    /// scratch from a fixed per-thread buffer.
    const SMALL: usize = 16;

    struct Small {
        bodies: [Body; SMALL],
        blocks: [Block; SMALL / 4],
    }

    thread_local! {
        /// No destructor, so reaching it costs an address (a buffer that needs one costs a registration
        /// check and two calls each time: a twelfth of a UR5's M).
        static SMALL_SCRATCH: RefCell<Small> =
            const { RefCell::new(Small { bodies: [Body::ZERO; SMALL], blocks: [[[0.0; 4]; 8]; SMALL / 4] }) };
        #[allow(clippy::type_complexity)]
        static LARGE_SCRATCH: RefCell<(Vec<Body>, Vec<Block>)> = const { RefCell::new((Vec::new(), Vec::new())) };
    }

    /// M(q) into `m` (column-major n×n), and what `extra` computes on the same pass.
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn crba<E: Extra>(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64], extra: &mut E) {
        let n = robot.n();
        let (q, m) = (&q[..n], &mut m[..n * n]);
        // up to eight joints, the kernel written out for the chain's length
        by_length!(n, N => written_out::<E, N>(robot, q, drives, m, extra), _ => {
            let fresh = || (vec![Body::ZERO; n], vec![[[0.0; 4]; 8]; n.div_ceil(4)]);
            if n <= SMALL {
                SMALL_SCRATCH.with(|cell| match cell.try_borrow_mut() {
                    Ok(mut small) => {
                        let small = &mut *small;
                        kernel(robot, q, drives, m, &mut small.bodies[..n], &mut small.blocks, extra)
                    }
                    Err(_) => {
                        let (mut bodies, mut blocks) = fresh();
                        kernel(robot, q, drives, m, &mut bodies, &mut blocks, extra)
                    }
                })
            } else {
                LARGE_SCRATCH.with(|cell| match cell.try_borrow_mut() {
                    Ok(mut large) => {
                        let (bodies, blocks) = &mut *large;
                        if bodies.len() < n {
                            (*bodies, *blocks) = fresh();
                        }
                        kernel(robot, q, drives, m, &mut bodies[..n], blocks, extra)
                    }
                    Err(_) => {
                        let (mut bodies, mut blocks) = fresh();
                        kernel(robot, q, drives, m, &mut bodies, &mut blocks, extra)
                    }
                })
            }
        })
    }

    /// What the backward pass needs of one body, in registers or on the stack: the joint's unit twist at the
    /// world origin (ω, v_O) and the body's inertia about the world origin ([`Body`] as vectors).
    #[derive(Clone, Copy, Default)]
    struct Body4 {
        w: F4,
        v: F4,
        h: F4,
        diagonal: F4,
        off: F4,
    }

    impl Body4 {
        /// Moves `frame` on to joint `z` at its angle (`sin`, `cos`) or slide `q`, and gives the body it moves.
        #[target_feature(enable = "avx2,fma")]
        #[inline]
        fn out(frame: &mut Frame, z: &ZBody, sin: &f64, cos: &f64, q: &f64) -> Body4 {
            let (w, v) = frame.advance(z, sin, cos, q);
            let inertia = frame.inertia(z);
            Body4 { w, v, h: inertia.h, diagonal: inertia.diagonal, off: inertia.off }
        }

        /// Hands body i to what the pass computes besides M.
        #[target_feature(enable = "avx2,fma")]
        #[inline]
        fn tell<E: Extra>(&self, i: usize, mass: f64, extra: &mut E) {
            let (d, o) = (self.diagonal.to_array(), self.off.to_array());
            let sym: Sym = [d[0], d[1], d[2], o[0], o[1], o[2]];
            extra.body::<Fused>(i, self.w.to3(), self.v.to3(), &sym, self.h.to3(), mass);
        }

        #[target_feature(enable = "avx2,fma")]
        #[inline]
        fn store(&self, body: &mut Body) {
            self.w.store(&mut body.w);
            self.v.store(&mut body.v);
            self.h.store(&mut body.h);
            self.diagonal.store(&mut body.diagonal);
            self.off.store(&mut body.off);
        }

        #[target_feature(enable = "avx2,fma")]
        #[inline]
        fn load(body: &Body) -> Body4 {
            let l = F4::load;
            Body4 { w: l(&body.w), v: l(&body.v), h: l(&body.h), diagonal: l(&body.diagonal), off: l(&body.off) }
        }
    }

    /// The twists of four joints (ω and v_O of each) by component into the first six rows of `block`: a 4×4
    /// transpose in registers, stored whole (a wide load of fresh narrow stores waits for them all: 9 % of
    /// the time).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn by_component(twists: &[[F4; 4]; 2], block: &mut [[f64; 4]]) {
        for (half, twist) in twists.iter().enumerate() {
            let lanes = F4::transpose3(twist[0], twist[1], twist[2], twist[3]);
            for (k, lane) in lanes.iter().enumerate() {
                lane.store(&mut block[3 * half + k]);
            }
        }
    }

    /// The composite body of joints i … n − 1 about the world origin: mass (in every lane), m·c, and the
    /// inertia's diagonal and off-diagonal entries.
    #[derive(Clone, Copy, Default)]
    struct Composite {
        m: F4,
        h: F4,
        diagonal: F4,
        off: F4,
    }

    impl Composite {
        /// Adds body i (of mass `mass`, summed from a broadcast load: a scalar sum would need a shuffle to
        /// broadcast each time) and gives the composite's momentum under joint i's unit twist (ω, v): l about
        /// the origin and p, each as its three lanes broadcast.
        #[target_feature(enable = "avx2,fma")]
        #[inline]
        fn add(&mut self, body: &Body4, mass: &f64, lp: &mut [[f64; 4]; 2]) -> [[F4; 3]; 2] {
            self.m = self.m.add(F4::bcast(mass));
            self.h = self.h.add(body.h);
            (self.diagonal, self.off) = (self.diagonal.add(body.diagonal), self.off.add(body.off));
            let (w, v, o) = (body.w, body.v, self.off);
            let p = v.mul(self.m).add(w.cross(self.h));
            // I·ω = d∘ω + (o₀, o₀, o₁)∘(ω₁, ω₀, ω₀) + (o₁, o₂, o₂)∘(ω₂, ω₂, ω₁)
            let iw = o.pick12().madd(w.pick221(), o.pick01().madd(w.pick100(), self.diagonal.mul(w)));
            let l = iw.add(self.h.cross(v));
            l.store(&mut lp[0]);
            p.store(&mut lp[1]);
            [F4::lanes3(&lp[0]), F4::lanes3(&lp[1])]
        }
    }

    /// M_ji for the four joints j of `block` (their twists by component) and the momentum of [`Composite::add`]:
    /// the momentum's power on each twist, in two chains of three (the angular and the linear part) rather
    /// than one of six.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn entries(block: &[[f64; 4]], [[l0, l1, l2], [p0, p1, p2]]: &[[F4; 3]; 2]) -> F4 {
        let t = |k: usize| F4::load(&block[k]);
        let angular = t(2).madd(*l2, t(1).madd(*l1, t(0).mul(*l0)));
        let linear = t(5).madd(*p2, t(4).madd(*p1, t(3).mul(*p0)));
        angular.add(linear)
    }

    /// The kernel for a chain of N ≤ 8 joints, written out joint by joint: every index is a constant, so there
    /// are no loop counters, bounds checks, column lengths or scratch to borrow (on a UR5 these were a
    /// fifth of the instructions). The same arithmetic as [`kernel`].
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn written_out<E: Extra, const N: usize>(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64], extra: &mut E) {
        let (chain, offsets) = (&robot.zbodies()[..N], &robot.offsets4()[..N.div_ceil(4)]);
        let (q, m) = (&q[..N], &mut m[..N * N]);
        // the joints' angles do not depend on each other: sin and cos of four at once, ahead of the chain
        let mut trig = [([0.0; 4], [0.0; 4]); 2];
        trig[0] = crate::spatial::trig::sin_cos_joints4(q, &offsets[0]);
        if N > 4 {
            trig[1] = crate::spatial::trig::sin_cos_joints4(&q[4..], &offsets[1]);
        }
        // forward: each joint's world frame and twist, each body's world inertia; the twists of four joints
        // by component (lanes past the chain's end hold earlier joints' twists, which no entry reads)
        let mut bodies = [Body4::default(); N];
        let mut twists = [[[0.0; 4]; 6]; 2];
        let mut pending = [[F4::default(); 4]; 2];
        let mut frame = Frame::world();
        written_out!(N, k in [0 1 2 3 4 5 6 7] {
            let (z, (sin, cos)) = (&chain[k], &trig[k / 4]);
            let body = Body4::out(&mut frame, z, &sin[k % 4], &cos[k % 4], &q[k]);
            body.tell(k, z.mass, extra);
            (pending[0][k % 4], pending[1][k % 4]) = (body.w, body.v);
            bodies[k] = body;
            if k % 4 == 3 || k == N - 1 {
                by_component(&pending, &mut twists[k / 4]);
            }
        });
        // backward: composites as sums; column i's momentum against every joint j ≤ i, four at a time
        let (mut composite, mut lp) = (Composite::default(), [[0.0; 4]; 2]);
        written_out!(N, i in [7 6 5 4 3 2 1 0] {
            let body = &bodies[i];
            let momentum = composite.add(body, &chain[i].mass, &mut lp);
            // M_ji for j ≤ i: whole blocks of four, then the rest under a mask
            let (whole, rest) = m[i * N..=i * N + i].as_chunks_mut::<4>();
            for (out, block) in whole.iter_mut().zip(&twists) {
                entries(block, &momentum).store(out);
            }
            if !rest.is_empty() {
                entries(&twists[i / 4], &momentum).store_prefix(rest);
            }
            extra.back::<Fused>(i, body.w.to3(), body.v.to3(), robot, drives);
        });
        if drives {
            for i in 0..N {
                m[i * N + i] += robot.links()[i + 1].drive.reflected_inertia();
            }
        }
        super::super::small::mirror(m, N);
    }

    /// The kernel on scratch for the n bodies and ⌈n/4⌉ blocks of twists.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn kernel<E: Extra>(
        robot: &Robot,
        q: &[f64],
        drives: bool,
        m: &mut [f64],
        st: &mut [Body],
        twists: &mut [Block],
        extra: &mut E,
    ) {
        let n = robot.n();
        let blocks = n.div_ceil(4);
        let (chain, offsets) = (&robot.zbodies()[..n], &robot.offsets4()[..blocks]);
        let (q, m, st, twists) = (&q[..n], &mut m[..n * n], &mut st[..n], &mut twists[..blocks]);
        // forward, four joints at a time: the world pose of each joint and body, the joint's twist and the
        // body's world inertia
        let mut frame = Frame::world();
        let mut pending = [[F4::default(); 4]; 2];
        // the joints' angles do not depend on each other: sin and cos of four at once, ahead of the chain (inside
        // it, the chain's state would wait in memory while they are computed)
        for (block, (twist_block, offsets)) in twists.iter_mut().zip(offsets).enumerate() {
            (twist_block[6], twist_block[7]) = crate::spatial::trig::sin_cos_joints4(&q[4 * block..], offsets);
        }
        let blocks = st.chunks_mut(4).zip(chain.chunks(4)).zip(twists.iter_mut());
        for (block, ((bodies, zs), twist_block)) in blocks.enumerate() {
            let start = 4 * block;
            let (sin, cos) = (twist_block[6], twist_block[7]);
            for (k, (stored, z)) in bodies.iter_mut().zip(zs).enumerate() {
                let body = Body4::out(&mut frame, z, &sin[k], &cos[k], &q[start + k]);
                body.store(stored);
                body.tell(start + k, z.mass, extra);
                (pending[0][k], pending[1][k]) = (body.w, body.v);
            }
            // lanes past the chain's end hold earlier joints' twists, and no entry of M reads them
            by_component(&pending, twist_block);
        }
        // backward: composites as sums; column i's momentum against every joint j ≤ i, four at a time
        let (mut composite, mut lp) = (Composite::default(), [[0.0; 4]; 2]);
        for i in (0..n).rev() {
            let body = Body4::load(&st[i]);
            let momentum = composite.add(&body, &chain[i].mass, &mut lp);
            // M_ji for j ≤ i: whole blocks of four, then the rest under a mask
            let mut column = m[i * n..=i * n + i].chunks_exact_mut(4);
            let mut blocks = twists.iter();
            for (out, block) in column.by_ref().zip(blocks.by_ref()) {
                entries(block, &momentum).store(out.try_into().expect("a chunk of four"));
            }
            let rest = column.into_remainder();
            if let (false, Some(block)) = (rest.is_empty(), blocks.next()) {
                entries(block, &momentum).store_prefix(rest);
            }
            if drives {
                m[i * n + i] += robot.links()[i + 1].drive.reflected_inertia();
            }
            extra.back::<Fused>(i, body.w.to3(), body.v.to3(), robot, drives);
        }
        mirror(m, n);
    }

    /// The lower triangle of a column-major n×n matrix from its upper one, for chains longer than eight
    /// joints: 4×4 blocks off the diagonal by a transpose in registers (four wide loads and four wide stores
    /// for sixteen entries, where one at a time costs a load, a store and a bound each, and a third of a
    /// 96-joint M), the diagonal blocks and the rows past the last whole block one entry at a time.
    #[target_feature(enable = "avx2,fma")]
    fn mirror(m: &mut [f64], n: usize) {
        let m = &mut m[..n * n];
        let whole = n / 4 * 4;
        for cb in (4..whole).step_by(4) {
            // columns cb … cb + 3 (their first cb rows, by blocks of four) are read; columns 0 … cb − 1 written
            let (left, right) = m.split_at_mut(cb * n);
            let column = |k: usize| right[k * n..k * n + cb].as_chunks::<4>().0;
            let sources = column(0).iter().zip(column(1)).zip(column(2)).zip(column(3));
            for ((((a, b), c), d), group) in sources.zip(left.chunks_exact_mut(4 * n)) {
                // column cb + k, rows rb … rb + 3, becomes row cb + k, columns rb … rb + 3
                let t = F4::transpose4(F4::load(a), F4::load(b), F4::load(c), F4::load(d));
                for (row, out) in t.iter().zip(group.chunks_exact_mut(n)) {
                    row.store((&mut out[cb..cb + 4]).try_into().expect("four entries"));
                }
            }
        }
        for r in 1..n {
            let first = if r < whole { r / 4 * 4 } else { 0 };
            for c in first..r {
                m[c * n + r] = m[r * n + c];
            }
        }
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::testing::{close, on_random_chains};

    /// The four-lane mass matrix and bias equal the three-lane ones (which CPUs without AVX2 run), on chains
    /// of every length up to 9 (each length up to 8 has its own compiled kernel) and of 12, 17 and 24 (the
    /// per-thread buffer up to 16 joints, the growing one beyond), both joint kinds and any axis.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn the_wide_kernel_equals_the_scalar_one() {
        if !crate::spatial::trig::has_fma() {
            return;
        }
        on_random_chains(11, |robot, q, qd, _| {
            let n = q.len();
            let g = nalgebra::Vector3::new(0.3, -1.0, -9.81);
            // the public entry takes the wide kernel on this CPU
            let (mut m_wide, mut b_wide) = (vec![0.0; n * n], vec![0.0; n]);
            mass_matrix_and_bias_into(robot, q, qd, g, true, &mut m_wide, &mut b_wide);
            let (mut m_scalar, mut b_scalar) = (vec![0.0; n * n], vec![0.0; n]);
            let mut forces = vec![[[0.0; 3]; 2]; n];
            let mut bias = Bias::new(qd, g, &mut b_scalar, &mut forces);
            let mut js = vec![Joint::default(); n];
            crba_body::<Plain, _>(robot, q, true, &mut m_scalar, &mut js, &mut bias);
            assert!(close(&m_wide, &m_scalar), "n = {n}: {m_wide:?} vs {m_scalar:?}");
            assert!(close(&b_wide, &b_scalar), "n = {n}: {b_wide:?} vs {b_scalar:?}");
        });
    }
}
