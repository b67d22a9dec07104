//! URDF descriptions to the general chain: a serial path from the root link to a tip link, fixed joints
//! folded into the neighbouring placements, inertials and collision shapes kept per link.
//! Parsing (and reading the file) happens outside the engine; this works on `urdf_rs::Robot`.

use std::collections::{HashMap, HashSet};

use nalgebra::{Translation3, Unit, Vector3};

use super::chain::{Iso, Joint, JointKind, Robot};
use super::link::{Collision, Inertial, Link, Shape};
use crate::spatial::rotation::rpy;

/// Why a URDF does not make a serial robot.
#[derive(Clone, Debug, PartialEq)]
pub enum UrdfError {
    /// No link is free of a parent joint, or several are.
    Root {
        /// the candidate roots
        roots: Vec<String>,
    },
    /// Several leaves and no tip given.
    SeveralLeaves {
        /// the leaf links
        leaves: Vec<String>,
    },
    /// The tip link does not exist.
    UnknownTip {
        /// what was asked
        tip: String,
        /// the links there are
        links: Vec<String>,
    },
    /// A joint type robo does not model (floating, planar, spherical).
    JointType {
        /// the joint
        joint: String,
        /// its type
        kind: String,
    },
    /// A joint axis of zero length.
    ZeroAxis {
        /// the joint
        joint: String,
    },
    /// A joint naming a link that does not exist.
    UnknownLink {
        /// the joint
        joint: String,
        /// the link
        link: String,
    },
    /// The chain has no movable joint.
    NoJoints,
    /// Walking from the tip towards the root comes back to a link: the joints form a cycle.
    Cycle {
        /// a link on the cycle
        link: String,
    },
    /// A joint's origin or axis holds a number that is not finite.
    NotFinite {
        /// the joint
        joint: String,
    },
}

/// The transform of a URDF origin: translation xyz, rotation Rz(y)·Ry(p)·Rx(r).
pub fn origin(p: &urdf_rs::Pose) -> Iso {
    Iso::from_parts(Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]), rpy(p.rpy[0], p.rpy[1], p.rpy[2]))
}

fn inertial(link: &urdf_rs::Link) -> Option<Inertial> {
    let i = &link.inertial;
    if i.mass.value == 0.0 && [i.inertia.ixx, i.inertia.iyy, i.inertia.izz].iter().all(|x| *x == 0.0) {
        return None;
    }
    let m = nalgebra::Matrix3::new(
        i.inertia.ixx,
        i.inertia.ixy,
        i.inertia.ixz,
        i.inertia.ixy,
        i.inertia.iyy,
        i.inertia.iyz,
        i.inertia.ixz,
        i.inertia.iyz,
        i.inertia.izz,
    );
    Some(Inertial { mass: i.mass.value, com: Vector3::zeros(), inertia: m }.transformed(&origin(&i.origin)))
}

fn collisions(link: &urdf_rs::Link, resolve: &dyn Fn(&str) -> String) -> Vec<Collision> {
    link.collision
        .iter()
        .map(|c| {
            let shape = match &c.geometry {
                urdf_rs::Geometry::Box { size } => Shape::Box { size: Vector3::new(size[0], size[1], size[2]) },
                urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder { radius: *radius, length: *length },
                urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule { radius: *radius, length: *length },
                urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
                urdf_rs::Geometry::Mesh { filename, scale } => Shape::Mesh {
                    path: resolve(filename),
                    scale: scale.map(|s| Vector3::new(s[0], s[1], s[2])).unwrap_or(Vector3::new(1.0, 1.0, 1.0)),
                },
            };
            Collision { origin: origin(&c.origin), shape }
        })
        .collect()
}

/// The links with no child joint.
pub fn leaves(model: &urdf_rs::Robot) -> Vec<String> {
    let parents: HashSet<&str> = model.joints.iter().map(|j| j.parent.link.as_str()).collect();
    model.links.iter().filter(|l| !parents.contains(l.name.as_str())).map(|l| l.name.clone()).collect()
}

/// Builds the serial chain from the root to `tip` (or to the only leaf). `resolve` maps mesh file names
/// (`package://…`) to paths.
pub fn robot_from_urdf(
    model: &urdf_rs::Robot,
    tip: Option<&str>,
    resolve: &dyn Fn(&str) -> String,
) -> Result<Robot, UrdfError> {
    // lookups by name in hash maps: loading is linear in the number of joints
    let links_by_name: HashMap<&str, &urdf_rs::Link> = model.links.iter().map(|l| (l.name.as_str(), l)).collect();
    for j in &model.joints {
        for l in [&j.parent.link, &j.child.link] {
            if !links_by_name.contains_key(l.as_str()) {
                return Err(UrdfError::UnknownLink { joint: j.name.clone(), link: l.clone() });
            }
        }
        let numbers = j.origin.xyz.iter().chain(j.origin.rpy.iter()).chain(j.axis.xyz.iter());
        if numbers.copied().any(|x: f64| !x.is_finite()) {
            return Err(UrdfError::NotFinite { joint: j.name.clone() });
        }
    }
    let joint_to: HashMap<&str, &urdf_rs::Joint> = model.joints.iter().map(|j| (j.child.link.as_str(), j)).collect();
    let roots: Vec<String> =
        model.links.iter().filter(|l| !joint_to.contains_key(l.name.as_str())).map(|l| l.name.clone()).collect();
    if roots.len() != 1 {
        return Err(UrdfError::Root { roots });
    }
    let tip = match tip {
        Some(t) => {
            if !links_by_name.contains_key(t) {
                return Err(UrdfError::UnknownTip {
                    tip: t.to_string(),
                    links: model.links.iter().map(|l| l.name.clone()).collect(),
                });
            }
            t.to_string()
        }
        None => {
            let l = leaves(model);
            if l.len() != 1 {
                return Err(UrdfError::SeveralLeaves { leaves: l });
            }
            l[0].clone()
        }
    };
    // walk up from the tip to the root; a link seen twice is a cycle
    let mut path: Vec<&urdf_rs::Joint> = Vec::new();
    let mut at = tip.as_str();
    let mut seen: HashSet<&str> = HashSet::new();
    while let Some(j) = joint_to.get(at) {
        if !seen.insert(at) {
            return Err(UrdfError::Cycle { link: at.to_string() });
        }
        path.push(j);
        at = &j.parent.link;
    }
    path.reverse();
    let link_of = |name: &str| links_by_name.get(name).copied();
    let root = link_of(&roots[0]).cloned();
    let mut links = vec![Link {
        name: roots[0].clone(),
        inertial: root.as_ref().and_then(inertial),
        collision: root.as_ref().map(|l| collisions(l, resolve)).unwrap_or_default(),
        ..Link::default()
    }];
    let mut joints: Vec<Joint> = Vec::new();
    let mut pending = Iso::identity(); // fixed transforms since the last movable joint
    for j in path {
        let child = link_of(&j.child.link);
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => Some(JointKind::Revolute),
            urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic),
            urdf_rs::JointType::Fixed => None,
            ref other => {
                return Err(UrdfError::JointType { joint: j.name.clone(), kind: format!("{other:?}").to_lowercase() })
            }
        };
        let o = origin(&j.origin);
        match kind {
            None => {
                // a fixed joint: its child rides on the current link
                pending *= o;
                if let Some(c) = child {
                    let last = links.last_mut().expect("the root link is there");
                    if let Some(mut inert) = inertial(c) {
                        inert = inert.transformed(&pending);
                        last.inertial = Some(match &last.inertial {
                            Some(i) => i.combined(&inert),
                            None => inert,
                        });
                    }
                    for mut col in collisions(c, resolve) {
                        col.origin = pending * col.origin;
                        last.collision.push(col);
                    }
                }
            }
            Some(kind) => {
                let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
                if axis.norm() < 1e-12 {
                    return Err(UrdfError::ZeroAxis { joint: j.name.clone() });
                }
                let limits = match j.joint_type {
                    urdf_rs::JointType::Continuous => None,
                    // urdf-rs reports a missing <limit> as 0..0: no limits known
                    _ if j.limit.lower == 0.0 && j.limit.upper == 0.0 => None,
                    _ if j.limit.lower.is_finite() && j.limit.upper.is_finite() => Some((j.limit.lower, j.limit.upper)),
                    _ => None,
                };
                joints.push(Joint {
                    name: j.name.clone(),
                    kind,
                    pre: pending * o,
                    axis: Unit::new_normalize(axis),
                    post: Iso::identity(),
                    offset: 0.0,
                    limits,
                    // <limit velocity> is required by the URDF schema; urdf-rs gives 0 when it is missing
                    vmax: (j.limit.velocity > 0.0 && j.limit.velocity.is_finite()).then_some(j.limit.velocity),
                    amax: None,
                });
                pending = Iso::identity();
                links.push(Link {
                    name: j.child.link.clone(),
                    inertial: child.and_then(inertial),
                    collision: child.map(|l| collisions(l, resolve)).unwrap_or_default(),
                    ..Link::default()
                });
            }
        }
    }
    if joints.is_empty() {
        return Err(UrdfError::NoJoints);
    }
    let robot = Robot::new(model.name.clone(), joints, Iso::identity(), pending).map_err(|_| UrdfError::NoJoints)?;
    Ok(robot.with_links(links))
}
