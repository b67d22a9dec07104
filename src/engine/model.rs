//! The robot model: one general serial chain of joint placements and axes. DH tables (standard and
//! modified) and URDF files are two ways to build it; every algorithm runs on it.

pub mod chain;
pub mod dh;
pub mod link;
pub mod urdf;

pub use chain::{Joint, JointKind, Robot, RobotError};
