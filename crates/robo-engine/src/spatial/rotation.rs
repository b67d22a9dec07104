//! Elementary rotations, roll–pitch–yaw, and the test that a matrix is a rotation (lecture 1, SO(3)).

use nalgebra::{Matrix3, Rotation3, Vector3};

/// Rotation about x by `angle` (rad).
pub fn rot_x(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c))
}

/// Rotation about y by `angle` (rad).
pub fn rot_y(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c))
}

/// Rotation about z by `angle` (rad).
pub fn rot_z(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0))
}

/// Rotation about coordinate axis `axis` (0 = x, 1 = y, 2 = z).
pub fn rot_axis(axis: usize, angle: f64) -> Rotation3<f64> {
    match axis {
        0 => rot_x(angle),
        1 => rot_y(angle),
        _ => rot_z(angle),
    }
}

/// Roll–pitch–yaw about fixed axes x, then y, then z: Rz(yaw)·Ry(pitch)·Rx(roll).
pub fn rpy(roll: f64, pitch: f64, yaw: f64) -> Rotation3<f64> {
    rot_z(yaw) * rot_y(pitch) * rot_x(roll)
}

/// Why a matrix is not a rotation.
#[derive(Clone, Debug, PartialEq)]
pub enum NotRotation {
    /// Not 3×3.
    Shape {
        /// rows
        rows: usize,
        /// columns
        cols: usize,
    },
    /// ‖RᵀR − I‖∞ exceeds the tolerance.
    NotOrthogonal {
        /// the largest entry of |RᵀR − I|
        error: f64,
    },
    /// Orthogonal, but det R = −1 (a reflection).
    Reflection,
    /// An entry is NaN or infinite.
    NotFinite,
}

/// Tolerance for accepting a matrix as a rotation: entries of RᵀR − I below this.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// Checks RᵀR = I and det R = +1 within [`ROTATION_TOLERANCE`], and re-orthonormalises the result so
/// that later products do not drift.
pub fn rotation_from_matrix(m: &Matrix3<f64>) -> Result<Rotation3<f64>, NotRotation> {
    if m.iter().any(|x| !x.is_finite()) {
        return Err(NotRotation::NotFinite);
    }
    let error = (m.transpose() * m - Matrix3::identity()).abs().max();
    if error > ROTATION_TOLERANCE {
        return Err(NotRotation::NotOrthogonal { error });
    }
    if m.determinant() < 0.0 {
        return Err(NotRotation::Reflection);
    }
    Ok(orthonormalize(m))
}

/// The nearest rotation to an almost-orthogonal matrix (polar decomposition through the SVD).
pub fn orthonormalize(m: &Matrix3<f64>) -> Rotation3<f64> {
    let error = (m.transpose() * m - Matrix3::identity()).abs().max();
    if error < 1e-15 {
        return Rotation3::from_matrix_unchecked(*m);
    }
    let svd = m.svd(true, true);
    let (u, vt) = (svd.u.unwrap_or_else(Matrix3::identity), svd.v_t.unwrap_or_else(Matrix3::identity));
    Rotation3::from_matrix_unchecked(u * vt)
}

/// The unit vector of coordinate axis `axis`.
pub fn unit_axis(axis: usize) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    v[axis] = 1.0;
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elementary_rotations_are_rotations() {
        for r in [rot_x(0.3), rot_y(-1.2), rot_z(2.5), rpy(0.1, 0.2, 0.3)] {
            let m = r.matrix();
            assert!((m.transpose() * m - Matrix3::identity()).abs().max() < 1e-15);
            assert!((m.determinant() - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn rejects_non_rotations() {
        let scaled = Matrix3::identity() * 2.0;
        assert!(matches!(rotation_from_matrix(&scaled), Err(NotRotation::NotOrthogonal { .. })));
        let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        assert_eq!(rotation_from_matrix(&mirror), Err(NotRotation::Reflection));
        assert_eq!(rotation_from_matrix(&Matrix3::from_element(f64::NAN)), Err(NotRotation::NotFinite));
    }
}
