//! Quaternions (w, x, y, z): from rotations, rotating vectors, SLERP along the shorter arc (lecture 1).

use nalgebra::{Quaternion, Rotation3, UnitQuaternion, Vector3};

/// The unit quaternion of a rotation, with w ≥ 0.
pub fn from_rotation(r: &Rotation3<f64>) -> Quaternion<f64> {
    let q = UnitQuaternion::from_rotation_matrix(r).into_inner();
    if q.w < 0.0 {
        -q
    } else {
        q
    }
}

/// The rotation matrix of a unit quaternion.
pub fn to_rotation(q: &Quaternion<f64>) -> Rotation3<f64> {
    UnitQuaternion::new_normalize(*q).to_rotation_matrix()
}

/// q v q* for a unit quaternion q: the vector v rotated.
pub fn rotate(q: &Quaternion<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let p = Quaternion::from_imag(*v);
    (q * p * q.conjugate()).imag()
}

/// Spherical linear interpolation from `a` (t = 0) to `b` (t = 1) along the shorter arc:
/// `b` is negated first when a·b < 0, since q and −q are the same rotation. Both must be unit.
pub fn slerp(a: &Quaternion<f64>, b: &Quaternion<f64>, t: f64) -> Quaternion<f64> {
    let mut b = *b;
    let mut dot = a.coords.dot(&b.coords);
    if dot < 0.0 {
        b = -b;
        dot = -dot;
    }
    if dot > 1.0 - 1e-12 {
        // nearly identical: linear interpolation is exact to rounding
        let q = a * (1.0 - t) + b * t;
        return q / q.norm();
    }
    let theta = dot.clamp(-1.0, 1.0).acos();
    let sin = theta.sin();
    a * (((1.0 - t) * theta).sin() / sin) + b * ((t * theta).sin() / sin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::rotation::rot_z;

    #[test]
    fn rotating_x_by_90_about_z_gives_y() {
        let q = from_rotation(&rot_z(std::f64::consts::FRAC_PI_2));
        let v = rotate(&q, &Vector3::x());
        assert!((v - Vector3::y()).norm() < 1e-15);
    }

    #[test]
    fn slerp_takes_the_shorter_arc() {
        let a = from_rotation(&rot_z(0.1));
        let b = -from_rotation(&rot_z(0.5));
        let mid = slerp(&a, &b, 0.5);
        let expected = from_rotation(&rot_z(0.3));
        assert!((mid.coords - expected.coords).norm() < 1e-12 || (mid.coords + expected.coords).norm() < 1e-12);
    }
}
