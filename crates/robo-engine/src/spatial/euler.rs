//! Euler angles in all twelve conventions, both directions (lecture 1, "Eulerwinkel").
//!
//! A convention names three axes applied about the moving frame, left to right as written:
//! `"zxz"` is Rz(a)·Rx(b)·Rz(c). Six are proper Euler angles (first axis = last) and six Tait–Bryan.
//! Going back from a matrix gives two solutions in general and infinitely many at gimbal lock
//! (the middle angle makes the first and third axes coincide), where the third angle is set to 0.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Rotation3};

use super::rotation::rot_axis;

/// A convention: the three axes (0 = x, 1 = y, 2 = z).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Convention {
    /// The axes in the order they are applied.
    pub axes: [usize; 3],
}

/// All twelve conventions, as written.
pub const ALL: [&str; 12] = ["xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"];

impl Convention {
    /// Parses `"zxz"`, `"XYZ"`, … ; `None` unless it is one of the twelve.
    pub fn parse(name: &str) -> Option<Convention> {
        let lower = name.to_ascii_lowercase();
        if !ALL.contains(&lower.as_str()) {
            return None;
        }
        let mut axes = [0; 3];
        for (slot, ch) in axes.iter_mut().zip(lower.chars()) {
            *slot = (ch as u8 - b'x') as usize;
        }
        Some(Convention { axes })
    }

    /// Proper Euler (first axis repeated) rather than Tait–Bryan.
    pub fn is_proper(self) -> bool {
        self.axes[0] == self.axes[2]
    }
}

/// R = R_a1(a)·R_a2(b)·R_a3(c).
pub fn to_rotation(conv: Convention, angles: [f64; 3]) -> Rotation3<f64> {
    rot_axis(conv.axes[0], angles[0]) * rot_axis(conv.axes[1], angles[1]) * rot_axis(conv.axes[2], angles[2])
}

/// The angles recovered from a rotation.
#[derive(Clone, Debug, PartialEq)]
pub struct EulerSolutions {
    /// One or two solutions, each wrapped to (−π, π]; the first has its middle angle in
    /// [0, π] (proper) or [−π/2, π/2] (Tait–Bryan).
    pub solutions: Vec<[f64; 3]>,
    /// True at gimbal lock: then one solution is given, with the third angle 0.
    pub gimbal_lock: bool,
}

/// Below this |sin| (proper) or |cos| (Tait–Bryan) of the middle angle the axes count as aligned.
pub const GIMBAL_TOLERANCE: f64 = 1e-9;

/// Wraps an angle to (−π, π].
pub fn wrap(angle: f64) -> f64 {
    let mut a = angle.rem_euclid(2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    }
    a
}

/// The angle of a rotation known to be about coordinate axis `axis`.
fn angle_about(axis: usize, m: &Matrix3<f64>) -> f64 {
    match axis {
        0 => m[(2, 1)].atan2(m[(1, 1)]),
        1 => m[(0, 2)].atan2(m[(0, 0)]),
        _ => m[(1, 0)].atan2(m[(0, 0)]),
    }
}

/// Angles (a, b, c) with to_rotation(conv, [a, b, c]) = r: both solutions, or one at gimbal lock.
pub fn from_rotation(r: &Rotation3<f64>, conv: Convention) -> EulerSolutions {
    let m = r.matrix();
    let [i, j, k0] = conv.axes;
    // k: the axis not among i, j; s: +1 when (i, j, k) is a cyclic permutation of (x, y, z)
    let k = 3 - i - j;
    let s = if (j + 3 - i) % 3 == 1 { 1.0 } else { -1.0 };
    let (a, b, c, locked);
    if conv.is_proper() {
        let cb = m[(i, i)].clamp(-1.0, 1.0);
        b = cb.acos();
        locked = b.sin().abs() < GIMBAL_TOLERANCE;
        if locked {
            c = 0.0;
            let rest = m * rot_axis(j, b).matrix().transpose();
            a = angle_about(i, &rest);
        } else {
            a = m[(j, i)].atan2(-s * m[(k, i)]);
            c = m[(i, j)].atan2(s * m[(i, k)]);
        }
    } else {
        debug_assert_eq!(k, k0);
        let sb = (s * m[(i, k)]).clamp(-1.0, 1.0);
        b = sb.asin();
        locked = b.cos().abs() < GIMBAL_TOLERANCE;
        if locked {
            c = 0.0;
            let rest = m * rot_axis(j, b).matrix().transpose();
            a = angle_about(i, &rest);
        } else {
            a = (-s * m[(j, k)]).atan2(m[(k, k)]);
            c = (-s * m[(i, j)]).atan2(m[(i, i)]);
        }
    }
    let first = [wrap(a), b, wrap(c)];
    if locked {
        return EulerSolutions { solutions: vec![first], gimbal_lock: true };
    }
    let second_b = if conv.is_proper() { -b } else { wrap(PI - b) };
    let second = [wrap(a + PI), second_b, wrap(c + PI)];
    EulerSolutions { solutions: vec![first, second], gimbal_lock: false }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Rotation3<f64>, b: &Rotation3<f64>) -> bool {
        (a.matrix() - b.matrix()).abs().max() < 1e-12
    }

    #[test]
    fn every_convention_round_trips_both_solutions() {
        let samples = [[0.3, 0.7, -1.1], [-2.9, 0.2, 2.0], [1.0, -1.3, 0.4], [3.0, 2.5, -0.1]];
        for name in ALL {
            let conv = Convention::parse(name).unwrap();
            for angles in samples {
                let r = to_rotation(conv, angles);
                let sols = from_rotation(&r, conv);
                assert_eq!(sols.solutions.len(), 2, "{name} {angles:?}");
                for sol in &sols.solutions {
                    assert!(close(&to_rotation(conv, *sol), &r), "{name} {angles:?} -> {sol:?}");
                }
            }
        }
    }

    #[test]
    fn gimbal_lock_gives_one_solution_that_reproduces_r() {
        for name in ALL {
            let conv = Convention::parse(name).unwrap();
            let b = if conv.is_proper() { 0.0 } else { PI / 2.0 };
            let r = to_rotation(conv, [0.4, b, 0.3]);
            let sols = from_rotation(&r, conv);
            assert!(sols.gimbal_lock, "{name}");
            assert!(close(&to_rotation(conv, sols.solutions[0]), &r), "{name}");
        }
    }

    #[test]
    fn parse_rejects_unknown() {
        assert!(Convention::parse("xxy").is_none());
        assert!(Convention::parse("abc").is_none());
        assert_eq!(Convention::parse("ZYZ").unwrap().axes, [2, 1, 2]);
    }
}
