//! Each body's inertia about the world origin, four lanes wide, from its joint's world frame (the walk of
//! [`crate::kinematics::frame`]): what the mass matrix and the articulated-body kernels need of a body.

pub(crate) use crate::kinematics::frame::Frame;
use crate::model::bodies::ZBody;
use crate::simd::F4;

/// A body's inertia about the world origin in the world frame, R·I·Rᵀ + m(|c|²·1 − c cᵀ), as its diagonal
/// (xx, yy, zz) and off-diagonal (xy, xz, yz) lanes, with m·c.
#[derive(Clone, Copy)]
pub(crate) struct WorldInertia {
    pub(crate) diagonal: F4,
    pub(crate) off: F4,
    pub(crate) h: F4,
}

impl Frame {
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
