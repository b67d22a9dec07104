//! Three-vector and 3×3 helpers on plain arrays, generic over plain or fused multiply–add: the dynamics
//! kernels keep their state in locals (registers) and are compiled once per arithmetic.

use crate::spatial::trig::Arith;

/// A 3-vector.
pub(crate) type V3 = [f64; 3];
/// A 3×3 matrix, rows.
pub(crate) type M3 = [[f64; 3]; 3];

#[inline(always)]
pub(crate) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
pub(crate) fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// a + s·b
#[inline(always)]
pub(crate) fn axpy<A: Arith>(a: V3, s: f64, b: V3) -> V3 {
    [A::madd(s, b[0], a[0]), A::madd(s, b[1], a[1]), A::madd(s, b[2], a[2])]
}

#[inline(always)]
pub(crate) fn cross<A: Arith>(a: V3, b: V3) -> V3 {
    [A::madd(a[1], b[2], -(a[2] * b[1])), A::madd(a[2], b[0], -(a[0] * b[2])), A::madd(a[0], b[1], -(a[1] * b[0]))]
}

#[inline(always)]
pub(crate) fn dot<A: Arith>(a: V3, b: V3) -> f64 {
    A::madd(a[0], b[0], A::madd(a[1], b[1], a[2] * b[2]))
}

/// r·v
#[inline(always)]
pub(crate) fn mul<A: Arith>(r: &M3, v: V3) -> V3 {
    [dot::<A>(r[0], v), dot::<A>(r[1], v), dot::<A>(r[2], v)]
}

/// rᵀ·v
#[inline(always)]
pub(crate) fn tmul<A: Arith>(r: &M3, v: V3) -> V3 {
    [
        A::madd(r[0][0], v[0], A::madd(r[1][0], v[1], r[2][0] * v[2])),
        A::madd(r[0][1], v[0], A::madd(r[1][1], v[1], r[2][1] * v[2])),
        A::madd(r[0][2], v[0], A::madd(r[1][2], v[1], r[2][2] * v[2])),
    ]
}

/// Rows of a nalgebra matrix.
#[inline(always)]
pub(crate) fn rows(m: &nalgebra::Matrix3<f64>) -> M3 {
    [[m[(0, 0)], m[(0, 1)], m[(0, 2)]], [m[(1, 0)], m[(1, 1)], m[(1, 2)]], [m[(2, 0)], m[(2, 1)], m[(2, 2)]]]
}

#[inline(always)]
pub(crate) fn v3(v: &nalgebra::Vector3<f64>) -> V3 {
    [v.x, v.y, v.z]
}

/// The lower triangle of a column-major n×n matrix from its upper one: unrolled up to 8×8, where the
/// bounds are known at compile time.
#[inline(always)]
pub(crate) fn mirror(m: &mut [f64], n: usize) {
    #[inline(always)]
    fn fixed<const N: usize>(m: &mut [f64]) {
        // as an N×N array, every index below is known in range
        let Some(m) = m.as_chunks_mut::<N>().0.first_chunk_mut::<N>() else { return };
        // a transpose reads and writes the same array by both indices
        #[allow(clippy::needless_range_loop)]
        for r in 1..N {
            for c in 0..r {
                // column c, row r ← column r, row c
                m[c][r] = m[r][c];
            }
        }
    }
    match n {
        2 => fixed::<2>(m),
        3 => fixed::<3>(m),
        4 => fixed::<4>(m),
        5 => fixed::<5>(m),
        6 => fixed::<6>(m),
        7 => fixed::<7>(m),
        8 => fixed::<8>(m),
        _ => {
            for r in 1..n {
                for c in 0..r {
                    m[c * n + r] = m[r * n + c];
                }
            }
        }
    }
}

/// Runs `f` on a scratch slice of `n` values from a per-thread buffer: no allocation after the first call and,
/// unlike a fresh stack array, no zeroing per call (a 16-joint array of kernel state is kilobytes, and clearing
/// it cost the mass matrix half its time). The kernels write every entry before they read it. A nested use of
/// the same buffer gets a fresh one.
pub(crate) fn with_scratch<T: Copy + Default + 'static, R>(
    key: &'static std::thread::LocalKey<std::cell::RefCell<Vec<T>>>,
    n: usize,
    f: impl FnOnce(&mut [T]) -> R,
) -> R {
    let mut f = Some(f);
    let done = key.with(|cell| {
        let mut buf = cell.try_borrow_mut().ok()?;
        if buf.len() < n {
            buf.resize(n, T::default());
        }
        let f = f.take()?;
        Some(f(&mut buf[..n]))
    });
    match done {
        Some(r) => r,
        None => {
            let mut fresh = vec![T::default(); n];
            (f.take().expect("scratch closure not yet run"))(&mut fresh)
        }
    }
}
