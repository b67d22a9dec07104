//! Axis–angle ↔ rotation matrix (Rodrigues' formula and its inverse), robust near 0 and π.

use nalgebra::{Rotation3, Unit, Vector3};

/// Why an axis cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub struct ZeroAxis;

/// The rotation by `angle` (rad) about `axis` (normalised here; must not be zero).
pub fn from_axis_angle(axis: &Vector3<f64>, angle: f64) -> Result<Rotation3<f64>, ZeroAxis> {
    let norm = axis.norm();
    if !norm.is_finite() || norm <= 1e-12 {
        return Err(ZeroAxis);
    }
    Ok(Rotation3::from_axis_angle(&Unit::new_unchecked(axis / norm), angle))
}

/// The unit axis and angle in [0, π] of a rotation; the axis is [0, 0, 1] for the identity.
///
/// The angle comes from atan2(‖vee(R − Rᵀ)‖/2, (tr R − 1)/2), accurate at every angle. The axis is
/// vee(R − Rᵀ)/(2 sin θ), except near π where R − Rᵀ vanishes: there it comes from the largest column of
/// (R + Rᵀ)/2 − cos θ·I = (1 − cos θ)·a·aᵀ, signed by R − Rᵀ.
pub fn to_axis_angle(r: &Rotation3<f64>) -> (Vector3<f64>, f64) {
    let m = r.matrix();
    let skew = Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]);
    let sin2 = skew.norm(); // 2 sin θ
    let cos2 = m.trace() - 1.0; // 2 cos θ
    let angle = sin2.atan2(cos2);
    if sin2 < 1e-12 && cos2 > 0.0 {
        return (Vector3::z(), 0.0);
    }
    if sin2 > 2e-3 || cos2 > 0.0 {
        return (skew / sin2, angle);
    }
    let b = (m + m.transpose()) * 0.5 - nalgebra::Matrix3::identity() * (cos2 / 2.0);
    let k = (0..3).max_by(|i, j| b[(*i, *i)].total_cmp(&b[(*j, *j)])).unwrap_or(0);
    let mut axis = b.column(k).into_owned() / b[(k, k)].max(1e-300).sqrt();
    axis /= axis.norm();
    if axis.dot(&skew) < 0.0 {
        axis = -axis;
    }
    (axis, angle)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_including_near_pi() {
        let axis = Vector3::new(1.0, -2.0, 0.5).normalize();
        for angle in [1e-9, 0.3, 2.0, std::f64::consts::PI - 1e-9, std::f64::consts::PI] {
            let r = from_axis_angle(&axis, angle).unwrap();
            let (a2, t2) = to_axis_angle(&r);
            let r2 = from_axis_angle(&a2, t2).unwrap();
            assert!((r.matrix() - r2.matrix()).abs().max() < 1e-9, "angle {angle}");
        }
        assert_eq!(from_axis_angle(&Vector3::zeros(), 1.0), Err(ZeroAxis));
    }
}
