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

/// Random chains for testing the kernels against each other (kinematics and dynamics alike).
#[cfg(test)]
pub(crate) mod testing {
    use nalgebra::{Matrix3, Rotation3, Translation3, Unit, Vector3};
    use rand::{RngExt, SeedableRng};

    use crate::model::chain::Iso;
    use crate::model::link::{Inertial, Link};
    use crate::model::{Joint, JointKind, Robot};

    /// A chain of `n` joints with random kinds, axes (z or tilted), offsets, fixed transforms and bodies; every
    /// other chain is a DH table instead (axes along z, fixed parts Tz(d)·Tx(a)·Rx(α) with α = 0, ±90° or any,
    /// the shapes FK walks without multiplications).
    fn random_robot(rng: &mut rand::rngs::ChaCha8Rng, n: usize) -> Robot {
        if rng.random::<bool>() {
            random_dh_robot(rng, n)
        } else {
            random_general_robot(rng, n)
        }
    }

    fn random_general_robot(rng: &mut rand::rngs::ChaCha8Rng, n: usize) -> Robot {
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
                    // a third of the joints as URDF has them: the link frame turned but not moved from the joint
                    post: if rng.random::<f64>() < 0.3 {
                        Iso::from_parts(Translation3::identity(), iso(rng).rotation)
                    } else {
                        iso(rng)
                    },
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
                // a third diagonal, as URDF inertias about principal axes are (the kernels' cheaper path)
                let inertia = if rng.random::<f64>() < 0.33 {
                    Matrix3::from_diagonal(&Vector3::new(rng.random(), rng.random(), rng.random()).add_scalar(0.01))
                } else {
                    a * a.transpose() + Matrix3::identity() * 0.01
                };
                let inertial = Inertial {
                    mass: 0.5 + rng.random::<f64>(),
                    com: Vector3::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5),
                    inertia,
                };
                Link { inertial: Some(inertial), ..Link::default() }
            })
            .collect();
        let base = iso(rng);
        let tool = iso(rng);
        Robot::new("random", joints, base, tool).unwrap().with_links(links)
    }

    fn random_dh_robot(rng: &mut rand::rngs::ChaCha8Rng, n: usize) -> Robot {
        let mut robot = random_general_robot(rng, n);
        for j in &mut robot.joints {
            let alpha = [0.0, std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2, rng.random::<f64>() * 3.0]
                [rng.random_range(0..4)];
            j.pre = Iso::identity();
            j.axis = Vector3::z_axis();
            // a = 0 in one row of four (a spherical wrist's rows)
            let a = if rng.random_range(0..4) == 0 { 0.0 } else { rng.random::<f64>() - 0.5 };
            j.post = Iso::from_parts(
                Translation3::new(a, 0.0, rng.random::<f64>() - 0.5),
                Rotation3::from_axis_angle(&Vector3::x_axis(), alpha),
            );
        }
        let links = robot.links().to_vec();
        Robot::new("random DH", robot.joints, robot.base, robot.tool).unwrap().with_links(links)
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
