//! Dual quaternions for rigid transforms: σ = r + ε·½·t·r (lecture 1, "Duale Quaternionen").

use nalgebra::{DualQuaternion, IsometryMatrix3, Quaternion, Translation3, UnitQuaternion, Vector3};

/// The dual quaternion of rotation `r` (unit) followed by translation `t`: real r, dual ½·t·r.
pub fn from_rotation_translation(r: &Quaternion<f64>, t: &Vector3<f64>) -> DualQuaternion<f64> {
    let tq = Quaternion::from_imag(*t);
    DualQuaternion::from_real_and_dual(*r, tq * r * 0.5)
}

/// The translation of a unit dual quaternion: 2·d·r*.
pub fn translation(dq: &DualQuaternion<f64>) -> Vector3<f64> {
    (dq.dual * dq.real.conjugate() * 2.0).imag()
}

/// Applies a unit dual quaternion to a point: r p r* + t.
pub fn transform_point(dq: &DualQuaternion<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    super::quaternion::rotate(&dq.real, p) + translation(dq)
}

/// The rigid transform of a unit dual quaternion.
pub fn to_isometry(dq: &DualQuaternion<f64>) -> IsometryMatrix3<f64> {
    let rot = UnitQuaternion::new_normalize(dq.real).to_rotation_matrix();
    IsometryMatrix3::from_parts(Translation3::from(translation(dq)), rot)
}

/// The quaternion conjugate of both parts, (r + εd)* = r* + εd*; for a unit dual quaternion it is the inverse.
pub fn conjugate(dq: &DualQuaternion<f64>) -> DualQuaternion<f64> {
    DualQuaternion::from_real_and_dual(dq.real.conjugate(), dq.dual.conjugate())
}

/// ‖r‖ = 1 and r·d = 0 within `tol`.
pub fn is_unit(dq: &DualQuaternion<f64>, tol: f64) -> bool {
    (dq.real.norm() - 1.0).abs() < tol && dq.real.coords.dot(&dq.dual.coords).abs() < tol
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{quaternion, rotation};

    #[test]
    fn product_composes_transforms() {
        let a =
            from_rotation_translation(&quaternion::from_rotation(&rotation::rot_z(0.7)), &Vector3::new(1.0, 2.0, 3.0));
        let b = from_rotation_translation(
            &quaternion::from_rotation(&rotation::rot_x(-0.4)),
            &Vector3::new(0.5, 0.0, -1.0),
        );
        let p = Vector3::new(0.3, -0.2, 0.9);
        let composed = transform_point(&(a * b), &p);
        let stepwise = transform_point(&a, &transform_point(&b, &p));
        assert!((composed - stepwise).norm() < 1e-14);
        let iso = to_isometry(&a) * to_isometry(&b);
        assert!((iso.transform_point(&p.into()).coords - stepwise).norm() < 1e-14);
        let back = transform_point(&conjugate(&a), &transform_point(&a, &p));
        assert!((back - p).norm() < 1e-14);
    }
}
