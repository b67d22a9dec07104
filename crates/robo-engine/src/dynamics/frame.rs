//! The world frame of each joint, one joint after the other, four lanes wide, and each body's inertia about
//! the world origin: what the mass matrix and the articulated-body kernels walk outwards on.

use crate::model::bodies::{Turn, ZBody};
use crate::simd::F4;

/// A body's inertia about the world origin in the world frame, R·I·Rᵀ + m(|c|²·1 − c cᵀ), as its diagonal
/// (xx, yy, zz) and off-diagonal (xy, xz, yz) lanes, with m·c.
#[derive(Clone, Copy)]
pub(crate) struct WorldInertia {
    pub(crate) diagonal: F4,
    pub(crate) off: F4,
    pub(crate) h: F4,
}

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

    /// The inertia of the body `z` moves, this frame being its joint's after the motion. Products of lane
    /// pairs, (x₀y₁, x₀y₂, x₁y₂) = x.pick01()∘y.pick12(), come from permutes, not lane broadcasts.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn inertia(&self, z: &ZBody) -> WorldInertia {
        let b = F4::bcast;
        let ([c0, c1, c2], p) = (self.c, self.p);
        let com = c2.madd(b(&z.com[2]), c1.madd(b(&z.com[1]), c0.madd(b(&z.com[0]), p)));
        let h = com.mul(b(&z.mass));
        let (diagonal, off) = if z.diagonal {
            // R·diag(d)·Rᵀ = d₁·1 + (d₀ − d₁)·c₀c₀ᵀ + (d₂ − d₁)·c₂c₂ᵀ, as R Rᵀ = 1: two outer products
            let split = &z.diagonal_split;
            let (a0, a2) = (c0.mul(b(&split[0])), c2.mul(b(&split[2])));
            let diagonal = a2.madd(c2, a0.madd(c0, b(&split[1])));
            (diagonal, a2.pick01().madd(c2.pick12(), a0.pick01().mul(c0.pick12())))
        } else {
            // R·I by columns, then the columns of (R·I)·Rᵀ, whose lanes are read off
            let (mut rot, mut ci) = ([[0.0; 4]; 3], [F4::default(); 3]);
            c0.store(&mut rot[0]);
            c1.store(&mut rot[1]);
            c2.store(&mut rot[2]);
            for (k, out) in ci.iter_mut().enumerate() {
                *out = c2.madd(b(&z.inertia[k][2]), c1.madd(b(&z.inertia[k][1]), c0.mul(b(&z.inertia[k][0]))));
            }
            let column = |j: usize| ci[2].madd(b(&rot[2][j]), ci[1].madd(b(&rot[1][j]), ci[0].mul(b(&rot[0][j]))));
            let (x, y, z) = (column(0), column(1), column(2));
            (x.blend::<0b0010>(y).blend::<0b0100>(z), x.pick12().blend::<0b0100>(y))
        };
        // parallel axis: m(|c|² − c_r²) = m(c_s² + c_t²) on the diagonal, −m c_r c_s off it
        let cc = com.mul(com);
        let diagonal = b(&z.mass).madd(cc.pick100().add(cc.pick221()), diagonal);
        WorldInertia { diagonal, off: h.pick01().nmadd(com.pick12(), off), h }
    }
}
