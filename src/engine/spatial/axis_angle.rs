//! Axis–angle ↔ rotation matrix (Rodrigues' formula and its inverse), robust near 0 and π.

use nalgebra::{Rotation3, Unit, Vector3};

/// Why an axis cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub struct ZeroAxis;

/// The rotation by `angle` (rad) about `axis` (normalised here; must not be zero).
pub fn from_axis_angle(axis: &Vector3<f64>, angle: f64) -> Result<Rotation3<f64>, ZeroAxis> {
    let norm = axis.norm();
    if !(norm > 1e-12) || !norm.is_finite() {
        return Err(ZeroAxis);
    }
    Ok(Rotation3::from_axis_angle(
        &Unit::new_unchecked(axis / norm),
        angle,
    ))
}

/// The unit axis and angle in [0, π] of a rotation; the axis is [0, 0, 1] for the identity.
pub fn to_axis_angle(r: &Rotation3<f64>) -> (Vector3<f64>, f64) {
    match r.axis_angle() {
        Some((axis, angle)) => (axis.into_inner(), angle),
        None => (Vector3::z(), 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_including_near_pi() {
        let axis = Vector3::new(1.0, -2.0, 0.5).normalize();
        for angle in [
            1e-9,
            0.3,
            2.0,
            std::f64::consts::PI - 1e-9,
            std::f64::consts::PI,
        ] {
            let r = from_axis_angle(&axis, angle).unwrap();
            let (a2, t2) = to_axis_angle(&r);
            let r2 = from_axis_angle(&a2, t2).unwrap();
            assert!(
                (r.matrix() - r2.matrix()).abs().max() < 1e-9,
                "angle {angle}"
            );
        }
        assert_eq!(from_axis_angle(&Vector3::zeros(), 1.0), Err(ZeroAxis));
    }
}
