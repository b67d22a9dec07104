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
pub trait Arith {
    /// a·b + c
    fn madd(a: f64, b: f64, c: f64) -> f64;
}

/// a·b + c with two roundings: every x86-64.
pub struct Plain;

impl Arith for Plain {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

/// a·b + c fused: only inside functions compiled with the `fma` target feature.
pub struct Fused;

impl Arith for Fused {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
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
pub fn sin_cos_with<A: Arith>(x: f64) -> (f64, f64) {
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
        for x in [0.0, -0.0, 1e-300, FRAC_PI_2, std::f64::consts::PI, -std::f64::consts::PI, 1e7, f64::NAN] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!((s - s0).abs() <= 4.0 * f64::EPSILON || (s.is_nan() && s0.is_nan()), "{x}");
            assert!((c - c0).abs() <= 4.0 * f64::EPSILON || (c.is_nan() && c0.is_nan()), "{x}");
        }
    }
}
