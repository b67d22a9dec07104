//! Four-lane vectors (AVX2 and FMA) holding 3-vectors as [x, y, z, 0], so that a vector operation of the
//! dynamics kernels is one instruction instead of three plus the moves between them. Every function needs
//! the CPU features: they are `#[target_feature]` functions, callable safely only from functions with the
//! same features, which are entered after [`crate::spatial::trig::has_fma`].

use std::arch::x86_64::*;

/// `$body` once for each constant `$k` of the list that is below `$n`, in the list's order: how the kernels
/// for chains of up to eight joints are written out joint by joint, every index a constant (no loop counters,
/// bounds checks or lengths to compute).
macro_rules! written_out {
    ($n:expr, $k:ident in [$($i:literal)*] $body:block) => {{
        $(
            if $i < $n {
                let $k: usize = $i;
                $body
            }
        )*
    }};
}
pub(crate) use written_out;

/// `$run` with `$N` the constant chain length `$n` for chains of 1 to 8 joints (the kernels written out for
/// each length), `$any` for every other length.
macro_rules! by_length {
    ($n:expr, $N:ident => $run:expr, _ => $any:expr) => {
        match $n {
            1 => {
                const $N: usize = 1;
                $run
            }
            2 => {
                const $N: usize = 2;
                $run
            }
            3 => {
                const $N: usize = 3;
                $run
            }
            4 => {
                const $N: usize = 4;
                $run
            }
            5 => {
                const $N: usize = 5;
                $run
            }
            6 => {
                const $N: usize = 6;
                $run
            }
            7 => {
                const $N: usize = 7;
                $run
            }
            8 => {
                const $N: usize = 8;
                $run
            }
            _ => $any,
        }
    };
}
pub(crate) use by_length;

/// A 3-vector (or a row or column of a 3×3 matrix) in the lanes x, y, z; the fourth lane is 0.
#[derive(Clone, Copy)]
pub(crate) struct F4(__m256d);

impl Default for F4 {
    fn default() -> F4 {
        // SAFETY: all-zero bits are the f64 0.0 in every lane
        F4(unsafe { std::mem::zeroed() })
    }
}

impl F4 {
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn load(a: &[f64; 4]) -> F4 {
        // SAFETY: `a` is four readable f64; the load has no alignment requirement
        F4(unsafe { _mm256_loadu_pd(a.as_ptr()) })
    }

    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn new(x: f64, y: f64, z: f64, w: f64) -> F4 {
        F4(_mm256_set_pd(w, z, y, x))
    }

    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn splat(x: f64) -> F4 {
        F4(_mm256_set1_pd(x))
    }

    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn add(self, b: F4) -> F4 {
        F4(_mm256_add_pd(self.0, b.0))
    }

    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn sub(self, b: F4) -> F4 {
        F4(_mm256_sub_pd(self.0, b.0))
    }

    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn mul(self, b: F4) -> F4 {
        F4(_mm256_mul_pd(self.0, b.0))
    }

    /// (sin, cos) of each lane, as [`crate::spatial::trig::sin_cos_joints4`] gives them.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn sin_cos(self) -> (F4, F4) {
        let (s, c) = crate::spatial::trig::sin_cos_m256(self.0);
        (F4(s), F4(c))
    }

    /// −self (the sign bits flipped: exact, and one cycle).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn neg(self) -> F4 {
        F4(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)))
    }

    /// self·b + c, lane by lane, rounded once.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn madd(self, b: F4, c: F4) -> F4 {
        F4(_mm256_fmadd_pd(self.0, b.0, c.0))
    }

    /// The lanes (y, z, x, 0).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn yzx(self) -> F4 {
        F4(_mm256_permute4x64_pd::<0b11_00_10_01>(self.0))
    }

    /// The lanes (y, x, ·, ·): what Rz and z× need; the upper two lanes are swapped too, so only use this
    /// where they are multiplied by 0.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn yx(self) -> F4 {
        F4(_mm256_permute_pd::<0b0101>(self.0))
    }

    /// self × b, given b's lanes already as (y, z, x) (`b_yzx = b.yzx()`): constant vectors save a shuffle.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn cross_pre(self, b: F4, b_yzx: F4) -> F4 {
        // (a·b_yzx − a_yzx·b) has the lanes (c_z, c_x, c_y)
        F4(_mm256_fmsub_pd(self.0, b_yzx.0, _mm256_mul_pd(self.yzx().0, b.0))).yzx()
    }

    /// self × b.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn cross(self, b: F4) -> F4 {
        self.cross_pre(b, b.yzx())
    }

    /// c0·x + c1·y + c2·z for the columns c of a matrix and self = (x, y, z): the matrix times self.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn times(self, c: &[F4; 3]) -> F4 {
        let x = F4(_mm256_permute4x64_pd::<0x00>(self.0));
        let y = F4(_mm256_permute4x64_pd::<0x55>(self.0));
        let z = F4(_mm256_permute4x64_pd::<0xAA>(self.0));
        c[2].madd(z, c[1].madd(y, c[0].mul(x)))
    }

    /// x in every lane, loaded from memory (a load, not a shuffle: kernels keep the lanes they broadcast
    /// in memory, since shuffles all compete for one execution port).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn bcast(x: &f64) -> F4 {
        F4(_mm256_broadcast_sd(x))
    }

    /// self·b − c, lane by lane, rounded once.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn msub(self, b: F4, c: F4) -> F4 {
        F4(_mm256_fmsub_pd(self.0, b.0, c.0))
    }

    /// c − self·b, lane by lane, rounded once.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn nmadd(self, b: F4, c: F4) -> F4 {
        F4(_mm256_fnmadd_pd(self.0, b.0, c.0))
    }

    /// The lanes into `out`.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn store(self, out: &mut [f64; 4]) {
        // SAFETY: `out` has room for four f64; the store has no alignment requirement
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) }
    }

    /// The lanes (x, x, y, w): with [`F4::pick12`], the pairs (0, 1), (0, 2), (1, 2) of a symmetric matrix.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn pick01(self) -> F4 {
        F4(_mm256_permute4x64_pd::<0b11_01_00_00>(self.0))
    }

    /// The lanes (y, z, z, w).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn pick12(self) -> F4 {
        F4(_mm256_permute4x64_pd::<0b11_10_10_01>(self.0))
    }

    /// The lanes (y, x, x, w).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn pick100(self) -> F4 {
        F4(_mm256_permute4x64_pd::<0b11_00_00_01>(self.0))
    }

    /// The lanes (z, z, y, w).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn pick221(self) -> F4 {
        F4(_mm256_permute4x64_pd::<0b11_01_10_10>(self.0))
    }

    /// e_j × self for the unit vectors e₀, e₁, e₂: (0, −z, y), (z, 0, −x), (−y, x, 0), the columns of
    /// −[self]×. One permute (lane 3, which is 0, fills the zero) and one sign flip each, where a general
    /// cross product takes three permutes.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn units_cross(self) -> [F4; 3] {
        let flip = |lane: usize| {
            let mut sign = [0.0; 4];
            sign[lane] = -0.0;
            F4::load(&sign)
        };
        let x = F4(_mm256_permute4x64_pd::<0b11_01_10_11>(self.0));
        let y = F4(_mm256_permute4x64_pd::<0b11_00_11_10>(self.0));
        let z = F4(_mm256_permute4x64_pd::<0b11_11_00_01>(self.0));
        [x.xor(flip(1)), y.xor(flip(2)), z.xor(flip(0))]
    }

    /// The bits of self exclusive-or those of `b` (with a mask of −0.0 lanes: those lanes' signs flipped).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn xor(self, b: F4) -> F4 {
        F4(_mm256_xor_pd(self.0, b.0))
    }

    /// The lanes of `other` where MASK has a bit set, of self elsewhere.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn blend<const MASK: i32>(self, other: F4) -> F4 {
        F4(_mm256_blend_pd::<MASK>(self.0, other.0))
    }

    /// The x, y and z lanes into `out` (a two-lane store and a one-lane store: nothing written past it).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn store3(self, out: &mut [f64; 3]) {
        // SAFETY: `out` has room for three f64, the two stores write two and one of them; neither has an
        // alignment requirement
        unsafe {
            _mm_storeu_pd(out.as_mut_ptr(), _mm256_castpd256_pd128(self.0));
            _mm_store_sd(out.as_mut_ptr().add(2), _mm256_extractf128_pd::<1>(self.0));
        }
    }

    /// The first `out.len()` lanes (at most four) into `out`, under a mask from a table (for the tail of a
    /// row of blocks, where the count is known only at run time).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn store_prefix(self, out: &mut [f64]) {
        const MASKS: [[i64; 4]; 5] = [[0; 4], [-1, 0, 0, 0], [-1, -1, 0, 0], [-1, -1, -1, 0], [-1; 4]];
        let mask = &MASKS[out.len().min(4)];
        // SAFETY: the mask has a lane set only for the first min(len, 4) values of `out`; the loads and
        // stores have no alignment requirement
        unsafe { _mm256_maskstore_pd(out.as_mut_ptr(), _mm256_loadu_si256(mask.as_ptr().cast()), self.0) }
    }

    /// The transpose of the 4×4 matrix whose rows are a, b, c and d: lane k of each, as one vector per k.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn transpose4(a: F4, b: F4, c: F4, d: F4) -> [F4; 4] {
        // (a0, b0, a2, b2), (a1, b1, a3, b3), (c0, d0, c2, d2), (c1, d1, c3, d3)
        let (ab_even, ab_odd) = (_mm256_unpacklo_pd(a.0, b.0), _mm256_unpackhi_pd(a.0, b.0));
        let (cd_even, cd_odd) = (_mm256_unpacklo_pd(c.0, d.0), _mm256_unpackhi_pd(c.0, d.0));
        [
            F4(_mm256_permute2f128_pd::<0x20>(ab_even, cd_even)),
            F4(_mm256_permute2f128_pd::<0x20>(ab_odd, cd_odd)),
            F4(_mm256_permute2f128_pd::<0x31>(ab_even, cd_even)),
            F4(_mm256_permute2f128_pd::<0x31>(ab_odd, cd_odd)),
        ]
    }

    /// The x, y and z lanes of a, b, c and d, each as one vector (a, b, c, d): [`F4::transpose4`] without its
    /// last row.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn transpose3(a: F4, b: F4, c: F4, d: F4) -> [F4; 3] {
        let [x, y, z, _] = F4::transpose4(a, b, c, d);
        [x, y, z]
    }

    /// The x, y and z lanes of a stored vector, each in every lane of its own vector: three loads, where
    /// shuffling them out of a register would take the shuffle port three times. Written as assembly because
    /// LLVM forwards a store to such loads and turns them back into shuffles.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn lanes3(a: &[f64; 4]) -> [F4; 3] {
        let (x, y, z): (__m256d, __m256d, __m256d);
        // SAFETY: reads the first three of the four f64 `a` points to; writes only the output registers
        unsafe {
            std::arch::asm!(
                "vbroadcastsd {x}, qword ptr [{p}]",
                "vbroadcastsd {y}, qword ptr [{p} + 8]",
                "vbroadcastsd {z}, qword ptr [{p} + 16]",
                x = lateout(ymm_reg) x,
                y = lateout(ymm_reg) y,
                z = lateout(ymm_reg) z,
                p = in(reg) a.as_ptr(),
                options(pure, readonly, nostack, preserves_flags)
            );
        }
        [F4(x), F4(y), F4(z)]
    }

    /// The four lanes.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn to_array(self) -> [f64; 4] {
        let mut out = [0.0; 4];
        self.store(&mut out);
        out
    }

    /// The x, y and z lanes.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn to3(self) -> [f64; 3] {
        let mut out = [0.0; 3];
        self.store3(&mut out);
        out
    }

    /// The z lane.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn z(self) -> f64 {
        _mm_cvtsd_f64(_mm256_extractf128_pd::<1>(self.0))
    }
}

/// The three columns of a stored matrix.
#[target_feature(enable = "avx2,fma")]
#[inline]
pub(crate) fn load3(m: &[[f64; 4]; 3]) -> [F4; 3] {
    [F4::load(&m[0]), F4::load(&m[1]), F4::load(&m[2])]
}

#[cfg(test)]
mod tests {
    use super::F4;

    #[test]
    fn written_out_runs_the_constants_below_n_in_order() {
        let mut seen = Vec::new();
        written_out!(3, k in [7 6 5 4 3 2 1 0] {
            seen.push(k);
        });
        assert_eq!(seen, [2, 1, 0]);
    }

    #[test]
    fn by_length_gives_the_length_as_a_constant_from_one_to_eight() {
        for n in 0..11usize {
            let got = by_length!(n, N => Some(N), _ => None);
            assert_eq!(got, (1..=8).contains(&n).then_some(n), "n = {n}");
        }
    }

    /// The one-permute products e_j × h equal the general cross product, and the broadcast lanes the
    /// stored ones.
    #[test]
    fn units_cross_and_lanes3() {
        if !crate::spatial::trig::has_fma() {
            return;
        }
        // SAFETY: the CPU has AVX2 and FMA (checked above)
        unsafe {
            let h = [0.3, -1.7, 2.9, 0.0];
            let units = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
            for (unit, fast) in units.iter().zip(F4::load(&h).units_cross()) {
                assert_eq!(fast.to_array(), F4::load(unit).cross(F4::load(&h)).to_array());
            }
            let lanes = F4::lanes3(&h).map(|lane| lane.to_array());
            assert_eq!(lanes, [[0.3; 4], [-1.7; 4], [2.9; 4]]);
        }
    }
}
