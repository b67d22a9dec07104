//! The world frame of each joint, one joint after the other, four lanes wide: what the mass matrix and the
//! articulated-body kernels walk outwards on.

use crate::model::bodies::{Turn, ZBody};
use crate::simd::F4;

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
}
