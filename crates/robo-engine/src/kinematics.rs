//! Kinematics: forward kinematics, Jacobians, manipulability, inverse kinematics (lecture chapters 2 and 3).

pub mod fk;
pub mod ik;
pub mod ik_analytic;
pub mod jacobian;
pub mod manipulability;
