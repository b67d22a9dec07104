//! Kinematics: forward kinematics, Jacobians, manipulability, inverse kinematics (lecture chapters 2 and 3).

pub mod fk;
#[cfg(target_arch = "x86_64")]
pub(crate) mod frame;
pub mod ik;
pub mod ik_analytic;
pub mod jacobian;
pub mod manipulability;
