//! Rigid-body dynamics of the chain (lecture chapter 4): inverse dynamics by recursive Newton–Euler, the
//! mass matrix by the composite rigid body algorithm, Coriolis matrix, gravity load, forward dynamics,
//! energy. Motor inertia, gear ratio and friction enter only where a link gives them.
//!
//! All algorithms work in *body frames*: body i's frame is joint i's frame after its motion (before Postᵢ),
//! so each joint axis is a constant vector through the body origin. Link data (given in link frame i) is
//! moved into body frames once, when the robot is built.

pub mod aba;
pub mod coriolis;
pub mod crba;
pub mod energy;
pub mod fdyn;
#[cfg(target_arch = "x86_64")]
mod frame;
pub mod rne;
mod small;

pub use aba::aba;
pub use coriolis::coriolis;
pub use crba::mass_matrix;
pub use energy::energy;
pub use fdyn::{fdyn, gravity_load};
pub use rne::{rne, RneOptions};

pub(crate) use crate::model::bodies::ZBody;
use crate::model::chain::Iso;
use crate::model::Robot;

/// Why dynamics cannot be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum DynamicsError {
    /// A vector of the wrong length.
    Size {
        /// which argument
        what: &'static str,
        /// the joints
        expected: usize,
        /// what was given
        found: usize,
    },
    /// The mass matrix is not positive definite (a link without mass or inertia for some joint).
    Singular,
}

/// The transform from body i−1 (the world for i = 0) to body i at joint value q.
#[inline]
pub(crate) fn body_transform(robot: &Robot, i: usize, q: f64) -> Iso {
    let step = &robot.steps()[i];
    let mut t = *robot.before(i);
    crate::model::chain::apply_motion(&mut t, step.kind, &step.axis, step.z, q + step.offset);
    t
}

/// Checks the lengths of joint vectors.
pub(crate) fn check(robot: &Robot, what: &'static str, v: &[f64]) -> Result<(), DynamicsError> {
    if v.len() != robot.n() {
        return Err(DynamicsError::Size { what, expected: robot.n(), found: v.len() });
    }
    Ok(())
}
