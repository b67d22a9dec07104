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

/// Random chains for testing the kernels against each other.
#[cfg(test)]
pub(crate) mod testing {
    use nalgebra::{Matrix3, Rotation3, Translation3, Unit, Vector3};
    use rand::{RngExt, SeedableRng};

    use crate::model::chain::Iso;
    use crate::model::link::{Inertial, Link};
    use crate::model::{Joint, JointKind, Robot};

    /// A chain of `n` joints with random kinds, axes (z or tilted), offsets, fixed transforms and bodies.
    fn random_robot(rng: &mut rand::rngs::ChaCha8Rng, n: usize) -> Robot {
        let iso = |rng: &mut rand::rngs::ChaCha8Rng| {
            let axis = Unit::new_normalize(Vector3::new(rng.random(), rng.random(), rng.random::<f64>() + 0.1));
            Iso::from_parts(
                Translation3::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, rng.random::<f64>()),
                Rotation3::from_axis_angle(&axis, 3.0 * rng.random::<f64>()),
            )
        };
        let joints = (0..n)
            .map(|i| {
                let axis = match i % 3 {
                    0 => Vector3::z(),
                    1 => Vector3::new(rng.random::<f64>() - 0.5, 1.0, rng.random::<f64>() - 0.5),
                    _ => -Vector3::z(),
                };
                Joint {
                    name: format!("q{i}"),
                    kind: if rng.random::<f64>() < 0.3 { JointKind::Prismatic } else { JointKind::Revolute },
                    pre: iso(rng),
                    axis: Unit::new_normalize(axis),
                    post: iso(rng),
                    offset: rng.random::<f64>() - 0.5,
                    limits: None,
                    vmax: None,
                    amax: None,
                }
            })
            .collect();
        let links = (0..=n)
            .map(|_| {
                let a = Matrix3::from_fn(|_, _| rng.random::<f64>() - 0.5);
                let inertial = Inertial {
                    mass: 0.5 + rng.random::<f64>(),
                    com: Vector3::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5),
                    inertia: a * a.transpose() + Matrix3::identity() * 0.01,
                };
                Link { inertial: Some(inertial), ..Link::default() }
            })
            .collect();
        let base = iso(rng);
        let tool = iso(rng);
        Robot::new("random", joints, base, tool).unwrap().with_links(links)
    }

    /// Runs `check(robot, q, q̇, q̈)` on 20 random chains of each length 1..=9 (full and partial blocks of four
    /// joints) and of 12, 17 and 24 (the four-lane kernels past two blocks), with joint values in [−2, 2).
    pub(crate) fn on_random_chains(seed: u64, mut check: impl FnMut(&Robot, &[f64], &[f64], &[f64])) {
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
        for n in (1..=9).chain([12, 17, 24]) {
            for _ in 0..20 {
                let robot = random_robot(&mut rng, n);
                let mut v = || (0..n).map(|_| 4.0 * rng.random::<f64>() - 2.0).collect::<Vec<f64>>();
                let (q, qd, qdd) = (v(), v(), v());
                check(&robot, &q, &qd, &qdd);
            }
        }
    }

    /// Equal to round-off, relative to 1 + |b|.
    pub(crate) fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-11 * (1.0 + y.abs()))
    }
}
