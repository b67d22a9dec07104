//! The per-body records the dynamics kernels read, built once with the robot: each body's mass
//! properties in its body frame, and the joint and body re-expressed about z ([`ZBody`]).

use nalgebra::{Matrix3, Vector3};

use super::Iso;

/// One body's mass properties in its body frame.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Body {
    pub(crate) mass: f64,
    /// centre of mass (m)
    pub(crate) com: Vector3<f64>,
    /// inertia about the centre of mass (kg·m²)
    pub(crate) inertia: Matrix3<f64>,
    /// The inertia is diagonal in the body frame (a cheaper rotation to the world frame).
    pub(crate) diagonal: bool,
}

/// One joint and the body it moves as the Newton–Euler kernels read them: re-expressed in frame i′ = i·Aᵢ,
/// where Aᵢ turns z onto the joint axis (the identity for DH joints), so that every joint turns about or
/// slides along its own z axis. Torques do not change: they are the axis components either way. Vectors
/// have a fourth lane, always 0, for four-wide arithmetic.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ZBody {
    /// Rows of the rotation from body i−1′ to joint i′ before its motion (B).
    pub(crate) rows: [[f64; 4]; 3],
    /// The same rows with x and y exchanged (for B·Rz(θ) in two operations per row).
    pub(crate) rows_swapped: [[f64; 4]; 3],
    /// Columns of B.
    pub(crate) cols: [[f64; 4]; 3],
    /// The origin of joint i′ in body i−1′ (before a prismatic motion).
    pub(crate) pos: [f64; 4],
    /// Prismatic (slides along z) rather than revolute (turns about z).
    pub(crate) prismatic: bool,
    /// Added to q before moving.
    pub(crate) offset: f64,
    pub(crate) mass: f64,
    /// Centre of mass in body i′.
    pub(crate) com: [f64; 4],
    /// Inertia about the centre of mass in body i′ (symmetric: rows are columns).
    pub(crate) inertia: [[f64; 4]; 3],
    /// That inertia is diagonal (a cheaper rotation to the world frame).
    pub(crate) diagonal: bool,
    /// Its diagonal (d₀, d₁, d₂) as (d₀ − d₁, d₁, d₂ − d₁): C·diag(d)·Cᵀ = d₁·1 + (d₀ − d₁)·c₀c₀ᵀ +
    /// (d₂ − d₁)·c₂c₂ᵀ for a rotation C with columns c.
    pub(crate) diagonal_split: [f64; 3],
    /// B in its cheapest form.
    pub(crate) turn: Turn,
}

/// A fixed rotation B as the kernels apply it: none, Rx(±90°) (a DH twist of ±90°: y ← ±z, z ← ∓y, no
/// arithmetic; cos 90°, 6·10⁻¹⁷ after rounding, taken as the 0 it stands for), or any.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) enum Turn {
    #[default]
    General,
    Identity,
    /// Rx(+90°)
    QuarterPlus,
    /// Rx(−90°)
    QuarterMinus,
}

impl Turn {
    /// The cheap form of `m`, if it has one (shared with the FK walk's `Fixed`).
    pub(crate) fn of(m: &Matrix3<f64>) -> Turn {
        let near = |a: f64, b: f64| (a - b).abs() < 1e-15;
        let x_fixed = m[(0, 0)] == 1.0 && m[(0, 1)] == 0.0 && m[(0, 2)] == 0.0 && m[(1, 0)] == 0.0 && m[(2, 0)] == 0.0;
        if !x_fixed {
            Turn::General
        } else if m[(1, 1)] == 1.0 && m[(2, 2)] == 1.0 && m[(1, 2)] == 0.0 && m[(2, 1)] == 0.0 {
            Turn::Identity
        } else if near(m[(1, 1)], 0.0) && near(m[(2, 2)], 0.0) && near(m[(2, 1)], 1.0) && near(m[(1, 2)], -1.0) {
            Turn::QuarterPlus
        } else if near(m[(1, 1)], 0.0) && near(m[(2, 2)], 0.0) && near(m[(2, 1)], -1.0) && near(m[(1, 2)], 1.0) {
            Turn::QuarterMinus
        } else {
            Turn::General
        }
    }
}

/// The chain as [`ZBody`] records, from each joint's fixed transform before it, its axis and kind, and its
/// body in body frame i; with A of the last joint, which takes the tip wrench into body n′.
pub(crate) fn z_bodies(
    before: &[Iso],
    joints: &[super::Joint],
    bodies: &[Body],
) -> (Vec<ZBody>, nalgebra::Rotation3<f64>) {
    use nalgebra::Rotation3;
    let align = |axis: &Vector3<f64>| -> Rotation3<f64> {
        if (axis - Vector3::z()).norm() < 1e-15 {
            Rotation3::identity()
        } else {
            Rotation3::rotation_between(&Vector3::z(), axis)
                .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI))
        }
    };
    let four = |v: Vector3<f64>| [v.x, v.y, v.z, 0.0];
    let mut previous = Rotation3::identity();
    let mut out = Vec::with_capacity(joints.len());
    for ((t, joint), body) in before.iter().zip(joints).zip(bodies) {
        let a = align(&joint.axis.into_inner());
        let rot = previous.inverse() * t.rotation * a;
        let m = rot.matrix();
        let pos = previous.inverse() * t.translation.vector;
        let inertia = a.matrix().transpose() * body.inertia * a.matrix();
        out.push(ZBody {
            rows: [0, 1, 2].map(|k| [m[(k, 0)], m[(k, 1)], m[(k, 2)], 0.0]),
            rows_swapped: [0, 1, 2].map(|k| [m[(k, 1)], m[(k, 0)], m[(k, 2)], 0.0]),
            cols: [0, 1, 2].map(|k| four(m.column(k).into_owned())),
            pos: four(pos),
            prismatic: joint.kind == super::JointKind::Prismatic,
            offset: joint.offset,
            mass: body.mass,
            com: four(a.inverse() * body.com),
            inertia: [0, 1, 2].map(|k| four(inertia.column(k).into_owned())),
            diagonal_split: [inertia[(0, 0)] - inertia[(1, 1)], inertia[(1, 1)], inertia[(2, 2)] - inertia[(1, 1)]],
            diagonal: inertia[(0, 1)] == 0.0 && inertia[(0, 2)] == 0.0 && inertia[(1, 2)] == 0.0,
            turn: Turn::of(m),
        });
        previous = a;
    }
    (out, previous)
}
