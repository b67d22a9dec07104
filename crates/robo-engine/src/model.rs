//! The robot model: one general serial chain of joint placements and axes. DH tables (standard and
//! modified) and URDF files are two ways to build it; every algorithm runs on it.

pub(crate) mod bodies;
pub mod chain;
pub mod dh;
pub mod link;
pub mod urdf;

/// A rigid transform with a rotation matrix.
pub type Iso = nalgebra::IsometryMatrix3<f64>;

pub use chain::{Joint, JointKind, Robot, RobotError};
