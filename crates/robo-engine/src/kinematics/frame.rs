//! The world frame of each joint, one joint after the other, four lanes wide (AVX2 and FMA): the walk that
//! forward kinematics, the Jacobian, the mass matrix and the articulated-body kernels share. It reads the
//! [`ZBody`] records, in which every joint turns about or slides along its own z axis.

use crate::model::bodies::{Turn, ZBody};
use crate::model::chain::{Fixed, Iso, Robot};
use crate::simd::{by_length, written_out, F4};

/// A joint frame in the world: its rotation's columns and its origin, each a 3-vector in four lanes.
#[derive(Clone, Copy)]
pub(crate) struct Frame {
    pub(crate) c: [F4; 3],
    pub(crate) p: F4,
}

impl Frame {
    /// The world frame itself.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn world() -> Frame {
        let c = [F4::new(1.0, 0.0, 0.0, 0.0), F4::new(0.0, 1.0, 0.0, 0.0), F4::new(0.0, 0.0, 1.0, 0.0)];
        Frame { c, p: F4::default() }
    }

    /// On to joint `z`, moved by its angle (`sin`, `cos`) or, prismatic, by its slide q + offset; gives the
    /// joint's unit twist at the world origin (ω, v_O): (a, o × a) for a revolute joint, (0, a) for a
    /// prismatic one. Lanes are broadcast from memory, not shuffled out of registers (shuffles share a port).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn advance(&mut self, z: &ZBody, sin: &f64, cos: &f64, q: &f64) -> (F4, F4) {
        let b = F4::bcast;
        let [c0, c1, c2] = self.c;
        let p = c2.madd(b(&z.pos[2]), c1.madd(b(&z.pos[1]), c0.madd(b(&z.pos[0]), self.p)));
        // the columns of C·B
        let (n0, n1, n2) = match z.turn {
            Turn::Identity => (c0, c1, c2),
            Turn::QuarterPlus => (c0, c2, c1.neg()),
            Turn::QuarterMinus => (c0, c2.neg(), c1),
            Turn::General => {
                let col = |k: usize| c2.madd(b(&z.rows[2][k]), c1.madd(b(&z.rows[1][k]), c0.mul(b(&z.rows[0][k]))));
                (col(0), col(1), col(2))
            }
        };
        if z.prismatic {
            (self.c, self.p) = ([n0, n1, n2], n2.madd(F4::splat(q + z.offset), p));
            (F4::default(), n2)
        } else {
            let (sn, cs) = (b(sin), b(cos));
            (self.c, self.p) = ([n1.madd(sn, n0.mul(cs)), n1.msub(cs, n0.mul(sn)), n2], p);
            (n2, p.cross(n2))
        }
    }

    /// This frame times the fixed transform `f`, on the right.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn then(&mut self, f: &Fixed) {
        let b = F4::bcast;
        let [c0, c1, c2] = self.c;
        match f {
            Fixed::Shift { a, d } => self.p = c2.madd(b(d), c0.madd(b(a), self.p)),
            Fixed::Quarter { sa, a, d } => {
                self.p = c2.madd(b(d), c0.madd(b(a), self.p));
                self.c = if *sa > 0.0 { [c0, c2, c1.neg()] } else { [c0, c2.neg(), c1] };
            }
            Fixed::Dh { ca, sa, a, d } => {
                self.p = c2.madd(b(d), c0.madd(b(a), self.p));
                let (ca, sa) = (b(ca), b(sa));
                self.c = [c0, c2.madd(sa, c1.mul(ca)), c2.msub(ca, c1.mul(sa))];
            }
            Fixed::General(f) => {
                let (m, t) = (f.rotation.matrix(), &f.translation.vector);
                self.p = c2.madd(b(&t.z), c1.madd(b(&t.y), c0.madd(b(&t.x), self.p)));
                let col = |k: usize| c2.madd(b(&m[(2, k)]), c1.madd(b(&m[(1, k)]), c0.mul(b(&m[(0, k)]))));
                self.c = [col(0), col(1), col(2)];
            }
        }
    }

    /// The frame as an isometry.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn to_iso(self) -> Iso {
        let mut iso = Iso::identity();
        let m = iso.rotation.matrix_mut_unchecked().as_mut_slice();
        let (columns, _) = m.as_chunks_mut::<3>();
        for (out, c) in columns.iter_mut().zip(&self.c) {
            c.store3(out);
        }
        let t = iso.translation.vector.as_mut_slice().as_chunks_mut::<3>().0;
        self.p.store3(&mut t[0]);
        iso
    }
}

/// Walks `frame` (the world frame, at the start) through the chain's joints at `q` (one value per joint),
/// calling `joint(i, ω, v_O)` with joint i's unit twist at the world origin just after it moves (see
/// [`Frame::advance`]); the frame ends as body n′ of the [`ZBody`] records, [`Robot::tip`] before the tool.
#[target_feature(enable = "avx2,fma")]
#[inline]
pub(crate) fn walk(robot: &Robot, q: &[f64], frame: &mut Frame, mut joint: impl FnMut(usize, F4, F4)) {
    by_length!(robot.n(), N => walk_written_out::<N>(robot, q, frame, joint), _ => {
        let n = robot.n();
        let (zs, q) = (&robot.zbodies()[..n], &q[..n]);
        let offsets = &robot.offsets4()[..n.div_ceil(4)];
        // sin and cos of four joints at a time, ahead of the four steps, which they do not depend on
        for (block, ((zs, q), offsets)) in zs.chunks(4).zip(q.chunks(4)).zip(offsets).enumerate() {
            let (sin, cos) = crate::spatial::trig::sin_cos_joints4(q, offsets);
            for (k, (z, x)) in zs.iter().zip(q).enumerate() {
                let (w, v) = frame.advance(z, &sin[k], &cos[k], x);
                joint(4 * block + k, w, v);
            }
        }
    })
}

/// [`walk`] for a chain of N ≤ 8 joints, written out joint by joint.
#[target_feature(enable = "avx2,fma")]
#[inline]
fn walk_written_out<const N: usize>(robot: &Robot, q: &[f64], frame: &mut Frame, mut joint: impl FnMut(usize, F4, F4)) {
    let (zs, q, offsets) = (&robot.zbodies()[..N], &q[..N], &robot.offsets4()[..N.div_ceil(4)]);
    // sin and cos of all the joints ahead of the steps, which they do not depend on
    let mut trig = [([0.0; 4], [0.0; 4]); 2];
    trig[0] = crate::spatial::trig::sin_cos_joints4(q, &offsets[0]);
    if N > 4 {
        trig[1] = crate::spatial::trig::sin_cos_joints4(&q[4..], &offsets[1]);
    }
    written_out!(N, k in [0 1 2 3 4 5 6 7] {
        let (sin, cos) = &trig[k / 4];
        let (w, v) = frame.advance(&zs[k], &sin[k % 4], &cos[k % 4], &q[k]);
        joint(k, w, v);
    });
}

/// The tool pose: the walk, then the fixed part from body n′ to the tool.
#[target_feature(enable = "avx2,fma")]
#[inline]
pub(crate) fn tool_pose(robot: &Robot, q: &[f64], joint: impl FnMut(usize, F4, F4)) -> Iso {
    let mut frame = Frame::world();
    walk(robot, q, &mut frame, joint);
    frame.then(robot.tip());
    frame.to_iso()
}
