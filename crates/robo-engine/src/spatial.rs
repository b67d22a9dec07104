//! Spatial maths: rotations, Euler angles, axis–angle, quaternions, dual quaternions (lecture chapter 1).

pub mod axis_angle;
pub mod dual_quaternion;
pub mod euler;
pub mod quaternion;
pub mod rotation;
pub mod trig;
