//! What a link carries besides its frame: inertial data (for dynamics) and collision shapes (for planning).

use nalgebra::{Matrix3, Vector3};

use super::Iso;

/// Mass properties of a rigid body, in its link frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertial {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, axes parallel to the link frame (kg·m²).
    pub inertia: Matrix3<f64>,
}

impl Inertial {
    /// The same body seen from another frame: `t` maps this body's frame into the new one.
    pub fn transformed(&self, t: &Iso) -> Inertial {
        let r = t.rotation.matrix();
        Inertial {
            mass: self.mass,
            com: t.transform_point(&self.com.into()).coords,
            inertia: r * self.inertia * r.transpose(),
        }
    }

    /// Two bodies rigidly joined (both in the same frame): masses add, inertias by the parallel-axis theorem.
    pub fn combined(&self, other: &Inertial) -> Inertial {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return Inertial { mass: 0.0, com: Vector3::zeros(), inertia: self.inertia + other.inertia };
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |b: &Inertial| {
            let d = b.com - com;
            b.inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * b.mass
        };
        Inertial { mass, com, inertia: shift(self) + shift(other) }
    }
}

/// A collision primitive, as URDF describes it.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Full extents along x, y, z (m).
    Box {
        /// [x, y, z]
        size: Vector3<f64>,
    },
    /// Along the local z axis.
    Cylinder {
        /// m
        radius: f64,
        /// m
        length: f64,
    },
    /// Along the local z axis.
    Capsule {
        /// m
        radius: f64,
        /// m
        length: f64,
    },
    /// Centred on the origin.
    Sphere {
        /// m
        radius: f64,
    },
    /// A mesh read from its file, as the convex hull of its (scaled) vertices, in the shape's frame.
    Hull {
        /// the hull's vertices
        points: Vec<Vector3<f64>>,
    },
    /// A mesh file (resolved path), with a scale per axis, not read (yet).
    Mesh {
        /// the file
        path: String,
        /// scale
        scale: Vector3<f64>,
    },
}

/// A collision shape placed in its link frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    /// Shape frame in the link frame.
    pub origin: Iso,
    /// The shape.
    pub shape: Shape,
}

/// The drive of a joint: motor inertia, gear ratio and friction (lecture 4; the Robotics Toolbox's
/// Jm, G, B, Tc). Each enters the dynamics only when given.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Drive {
    /// Motor inertia on the motor side (kg·m²): adds G²·Jm·q̈.
    pub jm: Option<f64>,
    /// Gear ratio, motor/link (may be negative): scales Jm by G², B by G², Tc by |G|.
    pub g: Option<f64>,
    /// Viscous friction on the motor side (N·m·s/rad): adds G²·B·q̇.
    pub b: Option<f64>,
    /// Coulomb friction on the motor side for q̇ > 0 and q̇ < 0 (N·m): adds |G|·Tc±.
    pub tc: Option<(f64, f64)>,
}

impl Drive {
    /// The torque the drive adds at joint velocity `qd` and acceleration `qdd` (link side).
    pub fn torque(&self, qd: f64, qdd: f64) -> f64 {
        let g = self.g.unwrap_or(1.0);
        let mut tau = 0.0;
        if let Some(jm) = self.jm {
            tau += g * g * jm * qdd;
        }
        if let Some(b) = self.b {
            tau += g * g * b * qd;
        }
        if let Some((pos, neg)) = self.tc {
            if qd > 0.0 {
                tau += g.abs() * pos;
            } else if qd < 0.0 {
                tau += g.abs() * neg;
            }
        }
        tau
    }

    /// The reflected motor inertia G²·Jm (0 without Jm).
    pub fn reflected_inertia(&self) -> f64 {
        let g = self.g.unwrap_or(1.0);
        self.jm.map(|jm| g * g * jm).unwrap_or(0.0)
    }
}

/// Data of one link: frame 0 is the base link, frame i the link moved by joint i.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Link {
    /// The link's name.
    pub name: String,
    /// Mass properties, if given.
    pub inertial: Option<Inertial>,
    /// Collision shapes.
    pub collision: Vec<Collision>,
    /// The drive of the joint that moves this link (links 1..n).
    pub drive: Drive,
}
