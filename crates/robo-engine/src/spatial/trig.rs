//! A fused sine and cosine for joint angles: one range reduction and two minimax polynomials (the kernels
//! of FreeBSD/musl libm, `__sin` and `__cos`), about twice as fast as `f64::sin_cos`, within 1 ulp of it.
//!
//! Forward kinematics spends most of its time in sin/cos of the joint angles; this is what makes a 6-joint
//! FK cost tens of nanoseconds. Arguments beyond ±2²⁰·π/2 fall back to the standard library.

// The constants are written as in musl's sources, digit for digit, so they can be checked against them.
#![allow(clippy::excessive_precision)]

use std::f64::consts::FRAC_PI_2;

const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = 1.57079632673412561417e+00; // the first 33 bits of π/2
const PIO2_1T: f64 = 6.07710050650619224932e-11; // π/2 − PIO2_1

const S1: f64 = -1.66666666666666324348e-01;
const S2: f64 = 8.33333333332248946124e-03;
const S3: f64 = -1.98412698298579493134e-04;
const S4: f64 = 2.75573137070700676789e-06;
const S5: f64 = -2.50507602534068634195e-08;
const S6: f64 = 1.58969099521155010221e-10;

const C1: f64 = 4.16666666666666019037e-02;
const C2: f64 = -1.38888888888741095749e-03;
const C3: f64 = 2.48015872894767294178e-05;
const C4: f64 = -2.75573143513906633035e-07;
const C5: f64 = 2.08757232129817482790e-09;
const C6: f64 = -1.13596475577881948265e-11;

/// How `a·b + c` is computed: separately rounded, or fused (one rounding) where the CPU has FMA.
/// Hot kernels are generic over it and compiled twice; callers pick the fused one at run time.
pub(crate) trait Arith {
    /// a·b + c
    fn madd(a: f64, b: f64, c: f64) -> f64;

    /// (sin, cos) of q[k] + offsets[k] for the up to four joint values in `q`, as [`sin_cos_with`] with this
    /// arithmetic gives them (see [`sin_cos_joints4`]).
    fn sin_cos_joints(q: &[f64], offsets: &[f64; 4]) -> ([f64; 4], [f64; 4]);
}

/// a·b + c with two roundings: every x86-64.
pub(crate) struct Plain;

impl Arith for Plain {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
    #[inline(always)]
    fn sin_cos_joints(q: &[f64], offsets: &[f64; 4]) -> ([f64; 4], [f64; 4]) {
        let (mut s, mut c) = ([0.0; 4], [1.0; 4]);
        for (k, x) in q.iter().take(4).enumerate() {
            (s[k], c[k]) = sin_cos_with::<Plain>(x + offsets[k]);
        }
        (s, c)
    }
}

/// a·b + c fused, and sin/cos four lanes wide: only inside functions compiled with the `fma` and `avx2`
/// target features, which are entered after [`has_fma`] (elsewhere `mul_add` is a slow library call, and the
/// four-lane sin/cos would be an illegal instruction).
pub(crate) struct Fused;

impl Arith for Fused {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
    #[inline(always)]
    fn sin_cos_joints(q: &[f64], offsets: &[f64; 4]) -> ([f64; 4], [f64; 4]) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `Fused` is only used where the CPU has FMA and AVX2 (its contract)
        return unsafe { sin_cos_joints4(q, offsets) };
        #[cfg(not(target_arch = "x86_64"))]
        Plain::sin_cos_joints(q, offsets)
    }
}

/// Whether this CPU has FMA and AVX2 (checked once; the standard library caches the answer).
#[inline]
pub fn has_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("fma") && std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether this CPU also has AVX-512 (F, VL and DQ). The four-lane kernels compiled for it are the same
/// code, with 32 vector registers instead of 16: the capsule kernel then keeps its two chains of work in
/// registers instead of spilling them.
#[inline]
pub fn has_avx512() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        has_fma()
            && std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512vl")
            && std::arch::is_x86_feature_detected!("avx512dq")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// sin on [−π/4, π/4] of x + y (y the tail of the reduction).
#[inline(always)]
fn kernel_sin<A: Arith>(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = A::madd(z, A::madd(z, S4, S3), S2) + z * w * A::madd(z, S6, S5);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos on [−π/4, π/4] of x + y.
#[inline(always)]
fn kernel_cos<A: Arith>(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * A::madd(z, A::madd(z, C3, C2), C1) + w * w * A::madd(z, A::madd(z, C6, C5), C4);
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    sin_cos_with::<Plain>(x)
}

/// (sin x, cos x) with the given arithmetic.
#[inline(always)]
pub(crate) fn sin_cos_with<A: Arith>(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax <= std::f64::consts::FRAC_PI_4 {
        return (kernel_sin::<A>(x, 0.0), kernel_cos::<A>(x, 0.0));
    }
    if ax.is_nan() || ax >= 1048576.0 * FRAC_PI_2 {
        return x.sin_cos();
    }
    // round to nearest by the 1.5·2⁵² trick (exact for |k| < 2⁵¹; no libm call)
    const ROUND: f64 = 6755399441055744.0;
    let k = (x * INV_PIO2 + ROUND) - ROUND;
    let r = x - k * PIO2_1;
    let w = k * PIO2_1T;
    let y0 = r - w;
    let y1 = (r - y0) - w;
    let (s, c) = (kernel_sin::<A>(y0, y1), kernel_cos::<A>(y0, y1));
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// (sin, cos) of q[k] + offsets[k] for the up to four joint values in `q`, lane by lane bit for bit what
/// [`sin_cos_with`]`::<Fused>` gives (the lanes past `q.len()` are those of 0): the same reduction and
/// kernels without branches (for |x| ≤ π/4 the reduction is exact with k = 0, so the two paths of the scalar
/// code agree), the quadrant by blends. Lanes beyond ±2²⁰·π/2 or NaN take the scalar path.
///
/// Joint angles do not depend on each other, so kernels over a chain compute them ahead of their recursion.
/// The joint values are read as one vector (a masked load for a short block), not gathered lane by lane into
/// an array first: a wide load of fresh narrow stores cannot be forwarded and stalls.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
pub(crate) fn sin_cos_joints4(q: &[f64], offsets: &[f64; 4]) -> ([f64; 4], [f64; 4]) {
    use std::arch::x86_64::*;
    let n = q.len().min(4);
    // SAFETY: full loads read four f64 of `q` or `offsets`; the masked load reads only the first n < 4 of `q`
    let (x, offsets) = unsafe {
        let x = if n == 4 {
            _mm256_loadu_pd(q.as_ptr())
        } else {
            let mask = _mm256_cmpgt_epi64(_mm256_set1_epi64x(n as i64), _mm256_set_epi64x(3, 2, 1, 0));
            _mm256_maskload_pd(q.as_ptr(), mask)
        };
        (x, _mm256_loadu_pd(offsets.as_ptr()))
    };
    sin_cos_lanes(_mm256_add_pd(x, offsets))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn sin_cos_lanes(xv: std::arch::x86_64::__m256d) -> ([f64; 4], [f64; 4]) {
    use std::arch::x86_64::*;
    let (s_out, c_out) = sin_cos_m256(xv);
    let (mut s, mut c) = ([0.0; 4], [0.0; 4]);
    // SAFETY: `s` and `c` have room for four f64; the stores have no alignment requirement
    unsafe {
        _mm256_storeu_pd(s.as_mut_ptr(), s_out);
        _mm256_storeu_pd(c.as_mut_ptr(), c_out);
    }
    (s, c)
}

/// (sin, cos) of the four lanes of `xv`, as vectors (see [`sin_cos_lanes`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
pub(crate) fn sin_cos_m256(xv: std::arch::x86_64::__m256d) -> (std::arch::x86_64::__m256d, std::arch::x86_64::__m256d) {
    use std::arch::x86_64::*;
    let splat = |v: f64| _mm256_set1_pd(v);
    let (add, sub, mul) = (_mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd);
    let fma = |a, b, c| _mm256_fmadd_pd(a, b, c);
    const ROUND: f64 = 6755399441055744.0;
    let t = add(mul(xv, splat(INV_PIO2)), splat(ROUND));
    let k = sub(t, splat(ROUND));
    let r = sub(xv, mul(k, splat(PIO2_1)));
    let w = mul(k, splat(PIO2_1T));
    let y0 = sub(r, w);
    let y1 = sub(sub(r, y0), w);
    // kernel_sin(y0, y1)
    let z = mul(y0, y0);
    let zz = mul(z, z);
    let rs = add(fma(z, fma(z, splat(S4), splat(S3)), splat(S2)), mul(mul(z, zz), fma(z, splat(S6), splat(S5))));
    let v = mul(z, y0);
    let inner = sub(mul(z, sub(mul(splat(0.5), y1), mul(v, rs))), y1);
    let sin = sub(y0, sub(inner, mul(v, splat(S1))));
    // kernel_cos(y0, y1)
    let rc = add(
        mul(z, fma(z, fma(z, splat(C3), splat(C2)), splat(C1))),
        mul(mul(zz, zz), fma(z, fma(z, splat(C6), splat(C5)), splat(C4))),
    );
    let hz = mul(splat(0.5), z);
    let wc = sub(splat(1.0), hz);
    let cos = add(wc, add(sub(sub(splat(1.0), wc), hz), sub(mul(z, rc), mul(y0, y1))));
    // the quadrant k mod 4 sits in the low bits of t: odd swaps sin and cos, then signs by quadrant
    let quadrant = _mm256_and_si256(_mm256_castpd_si256(t), _mm256_set1_epi64x(3));
    let one = _mm256_set1_epi64x(1);
    let swap = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(quadrant, one), one));
    let sign = _mm256_set1_epi64x(i64::MIN);
    let sin_sign = _mm256_castsi256_pd(_mm256_and_si256(_mm256_slli_epi64::<62>(quadrant), sign));
    let cos_sign =
        _mm256_castsi256_pd(_mm256_and_si256(_mm256_slli_epi64::<62>(_mm256_add_epi64(quadrant, one)), sign));
    let s_out = _mm256_xor_pd(_mm256_blendv_pd(sin, cos, swap), sin_sign);
    let c_out = _mm256_xor_pd(_mm256_blendv_pd(cos, sin, swap), cos_sign);
    // NaN or too large for the two-part reduction: the standard library, as the scalar code does
    let big = _mm256_cmp_pd::<_CMP_NLT_UQ>(_mm256_andnot_pd(_mm256_set1_pd(-0.0), xv), splat(1048576.0 * FRAC_PI_2));
    if _mm256_movemask_pd(big) != 0 {
        let (mut x, mut s, mut c) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        // SAFETY: the arrays have room for four f64; the loads and stores have no alignment requirement
        unsafe {
            _mm256_storeu_pd(x.as_mut_ptr(), xv);
            _mm256_storeu_pd(s.as_mut_ptr(), s_out);
            _mm256_storeu_pd(c.as_mut_ptr(), c_out);
        }
        for lane in 0..4 {
            let ax = x[lane].abs();
            if ax.is_nan() || ax >= 1048576.0 * FRAC_PI_2 {
                (s[lane], c[lane]) = x[lane].sin_cos();
            }
        }
        // SAFETY: as above
        return unsafe { (_mm256_loadu_pd(s.as_ptr()), _mm256_loadu_pd(c.as_ptr())) };
    }
    (s_out, c_out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_the_standard_library() {
        let mut worst: f64 = 0.0;
        let mut x = -200.0;
        while x < 200.0 {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
            x += 0.000731;
        }
        assert!(worst <= 4.0 * f64::EPSILON, "largest difference {worst:e}");
        if has_fma() {
            #[target_feature(enable = "fma,avx2")]
            unsafe fn fused(x: f64) -> (f64, f64) {
                sin_cos_with::<Fused>(x)
            }
            let mut x = -200.0;
            while x < 200.0 {
                // SAFETY: has_fma() checked the CPU
                let (s, c) = unsafe { fused(x) };
                let (s0, c0) = x.sin_cos();
                assert!((s - s0).abs() <= 4.0 * f64::EPSILON && (c - c0).abs() <= 4.0 * f64::EPSILON, "{x}");
                x += 0.000731;
            }
        }
        #[cfg(target_arch = "x86_64")]
        if has_fma() {
            #[target_feature(enable = "fma,avx2")]
            fn check(q: &[f64], offsets: &[f64; 4]) {
                let (s, c) = sin_cos_joints4(q, offsets);
                for lane in 0..4 {
                    let x = q.get(lane).copied().unwrap_or(0.0) + offsets[lane];
                    let (s0, c0) = sin_cos_with::<Fused>(x);
                    assert!(s[lane].to_bits() == s0.to_bits() || (s[lane].is_nan() && s0.is_nan()), "sin {x}");
                    assert!(c[lane].to_bits() == c0.to_bits() || (c[lane].is_nan() && c0.is_nan()), "cos {x}");
                }
            }
            let mut x = -200.0;
            let specials = [0.0, -0.0, FRAC_PI_2 / 2.0, -FRAC_PI_2 / 2.0, 1e7, -1e7, f64::NAN, f64::INFINITY];
            for k in 0..200_000 {
                let lanes = if k < 2 {
                    [specials[4 * k], specials[4 * k + 1], specials[4 * k + 2], specials[4 * k + 3]]
                } else {
                    [x, x * 0.37, -x * 1.91, x + 0.5]
                };
                // every block length, as at the end of a chain
                // SAFETY: has_fma() checked the CPU
                unsafe { check(&lanes[..1 + k % 4], &[0.25, -0.5, 1.0, 0.0]) };
                x += 0.002;
            }
        }
        for x in [0.0, -0.0, 1e-300, FRAC_PI_2, std::f64::consts::PI, -std::f64::consts::PI, 1e7, f64::NAN] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!((s - s0).abs() <= 4.0 * f64::EPSILON || (s.is_nan() && s0.is_nan()), "{x}");
            assert!((c - c0).abs() <= 4.0 * f64::EPSILON || (c.is_nan() && c0.is_nan()), "{x}");
        }
    }
}
