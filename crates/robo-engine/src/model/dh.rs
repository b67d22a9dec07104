//! Denavit–Hartenberg parameters to the general chain (lecture chapter 2).
//!
//! Standard: Aᵢ = Rz(θᵢ)·Tz(dᵢ)·Tx(aᵢ)·Rx(αᵢ). Modified (Craig): Aᵢ = Tx(aᵢ₋₁)·Rx(αᵢ₋₁)·Rz(θᵢ)·Tz(dᵢ).
//! The joint variable is θ (revolute) or d (prismatic), each with a constant offset.

use nalgebra::{Translation3, Unit, Vector3};

use super::chain::{Iso, Joint, JointKind, Robot, RobotError};
use crate::spatial::rotation::{rot_x, rot_z};

/// Which DH convention a table uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Rz(θ)·Tz(d)·Tx(a)·Rx(α).
    Standard,
    /// Tx(a)·Rx(α)·Rz(θ)·Tz(d) with a, α of the previous link.
    Modified,
}

/// One row of a DH table. For the joint variable's column, the value is its constant offset.
#[derive(Clone, Debug, PartialEq)]
pub struct DhRow {
    /// θ (rad): the offset if the joint is revolute.
    pub theta: f64,
    /// d (m): the offset if the joint is prismatic.
    pub d: f64,
    /// a (m).
    pub a: f64,
    /// α (rad).
    pub alpha: f64,
    /// Revolute, prismatic, or `None` for a fixed row.
    pub joint: Option<JointKind>,
    /// The variable's name.
    pub name: String,
    /// Limits of the variable.
    pub limits: Option<(f64, f64)>,
    /// Velocity limit (rad/s or m/s).
    pub vmax: Option<f64>,
    /// Acceleration limit (rad/s² or m/s²).
    pub amax: Option<f64>,
}

fn tz(d: f64) -> Iso {
    Iso::from_parts(Translation3::new(0.0, 0.0, d), nalgebra::Rotation3::identity())
}
fn tx(a: f64) -> Iso {
    Iso::from_parts(Translation3::new(a, 0.0, 0.0), nalgebra::Rotation3::identity())
}
fn rz(t: f64) -> Iso {
    Iso::from_parts(Translation3::identity(), rot_z(t))
}
fn rx(t: f64) -> Iso {
    Iso::from_parts(Translation3::identity(), rot_x(t))
}

/// The link transform Aᵢ of a row at joint value `q` (ignored for fixed rows).
pub fn link_transform(conv: Convention, row: &DhRow, q: f64) -> Iso {
    let (theta, d) = match row.joint {
        Some(JointKind::Revolute) => (row.theta + q, row.d),
        Some(JointKind::Prismatic) => (row.theta, row.d + q),
        None => (row.theta, row.d),
    };
    match conv {
        Convention::Standard => rz(theta) * tz(d) * tx(row.a) * rx(row.alpha),
        Convention::Modified => tx(row.a) * rx(row.alpha) * rz(theta) * tz(d),
    }
}

/// The inverse of Aᵢ in closed form: Aᵢ⁻¹ = Rx(−α)·Tx(−a)·Tz(−d)·Rz(−θ) (standard), and correspondingly for modified.
pub fn link_transform_inverse(conv: Convention, row: &DhRow, q: f64) -> Iso {
    let (theta, d) = match row.joint {
        Some(JointKind::Revolute) => (row.theta + q, row.d),
        Some(JointKind::Prismatic) => (row.theta, row.d + q),
        None => (row.theta, row.d),
    };
    match conv {
        Convention::Standard => rx(-row.alpha) * tx(-row.a) * tz(-d) * rz(-theta),
        Convention::Modified => tz(-d) * rz(-theta) * rx(-row.alpha) * tx(-row.a),
    }
}

/// Builds the chain of a DH table. Fixed rows are folded into the neighbouring placements.
pub fn robot_from_dh(name: &str, conv: Convention, rows: &[DhRow], base: Iso, tool: Iso) -> Result<Robot, RobotError> {
    let z = Unit::new_unchecked(Vector3::z());
    let mut joints: Vec<Joint> = Vec::new();
    // transforms of fixed rows seen before the first joint go into the first joint's `pre`
    let mut pending = Iso::identity();
    for row in rows {
        let Some(kind) = row.joint else {
            let a = link_transform(conv, row, 0.0);
            match joints.last_mut() {
                Some(j) => j.post *= a,
                None => pending *= a,
            }
            continue;
        };
        let (pre, post, offset) = match (conv, kind) {
            (Convention::Standard, JointKind::Revolute) => {
                (Iso::identity(), tz(row.d) * tx(row.a) * rx(row.alpha), row.theta)
            }
            (Convention::Standard, JointKind::Prismatic) => {
                (Iso::identity(), rz(row.theta) * tx(row.a) * rx(row.alpha), row.d)
            }
            (Convention::Modified, JointKind::Revolute) => (tx(row.a) * rx(row.alpha), tz(row.d), row.theta),
            (Convention::Modified, JointKind::Prismatic) => {
                (tx(row.a) * rx(row.alpha) * rz(row.theta), Iso::identity(), row.d)
            }
        };
        joints.push(Joint {
            name: row.name.clone(),
            kind,
            pre: pending * pre,
            axis: z,
            post,
            offset,
            limits: row.limits,
            vmax: row.vmax,
            amax: row.amax,
        });
        pending = Iso::identity();
    }
    let tool = if joints.is_empty() { pending * tool } else { tool };
    Robot::new(name, joints, base, tool)
}
