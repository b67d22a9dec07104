//! A serial chain: base · (Pre₁ · M₁(q₁) · Post₁) ⋯ (Preₙ · Mₙ(qₙ) · Postₙ) · tool, where Mᵢ rotates about
//! or slides along the joint axis. Frame i (i = 1..n) is the link frame after Postᵢ; frame 0 is the base.
//!
//! **Invariant:** a `Robot` is immutable once built; algorithms are free functions taking `&Robot`.

use nalgebra::{Translation3, Unit, Vector3};

pub use super::Iso;

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis by q (rad).
    Revolute,
    /// Translation along the axis by q (m).
    Prismatic,
}

/// One joint with the fixed transforms around it.
#[derive(Clone, Debug)]
pub struct Joint {
    /// Its name (`q1`, or the URDF joint name).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// From the previous link frame to the joint frame, in which the axis is given.
    pub pre: Iso,
    /// The unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// From the moved joint frame to this link's frame.
    pub post: Iso,
    /// Added to q before moving (the constant offset of a DH variable, as in `q2 + 90deg`).
    pub offset: f64,
    /// Lower and upper limit of q (rad or m), if known.
    pub limits: Option<(f64, f64)>,
    /// Velocity limit |q̇| (rad/s or m/s), if known.
    pub vmax: Option<f64>,
    /// Acceleration limit |q̈| (rad/s² or m/s²), if known.
    pub amax: Option<f64>,
}

/// Why a chain cannot be built or used.
#[derive(Clone, Debug, PartialEq)]
pub enum RobotError {
    /// A joint vector of the wrong length.
    JointCount {
        /// joints of the robot
        expected: usize,
        /// length given
        found: usize,
    },
    /// A frame index outside 0..=n.
    FrameIndex {
        /// the largest valid index
        n: usize,
        /// what was asked
        found: usize,
    },
    /// Limits with lower > upper.
    BadLimits {
        /// joint index (0-based)
        joint: usize,
    },
}

/// A serial robot.
#[derive(Clone, Debug)]
pub struct Robot {
    /// Its name.
    pub name: String,
    /// The joints from base to tip.
    pub joints: Vec<Joint>,
    /// World → frame 0.
    pub base: Iso,
    /// Frame n → tool.
    pub tool: Iso,
    /// Per link 0..=n: inertial data, drives and collision shapes (set with `with_links`).
    links: Vec<super::link::Link>,
    /// The gravity acceleration in the world frame (m/s²), default [0, 0, −9.81].
    pub gravity: Vector3<f64>,
    /// base·Pre₁ (base·tool without joints).
    first: Iso,
    /// Per joint: its motion and the fixed transform after it (Postᵢ·Preᵢ₊₁, or Postₙ·tool): FK applies
    /// one motion and one fixed transform per joint.
    steps: Vec<Step>,
    /// Per joint: body i−1 → joint i before its motion (base·Pre₁, then Postᵢ₋₁·Preᵢ), for dynamics.
    before: Vec<Iso>,
    /// Per joint: the mass properties of the body it moves, in its body frame.
    bodies: Vec<super::bodies::Body>,
    /// The joints and bodies as the Newton–Euler kernels read them, and the last joint's axis alignment.
    zbodies: Vec<super::bodies::ZBody>,
    tip_align: nalgebra::Rotation3<f64>,
    /// Body n′ of `zbodies` → the tool (the last alignment undone, Postₙ, the tool; base·tool without
    /// joints), where the four-lane walk ends.
    tip: Fixed,
    /// The joint offsets in blocks of four (the last padded with 0), for sin/cos four joints at a time.
    offsets4: Vec<[f64; 4]>,
}

/// A fixed transform between two joint motions, in the cheapest form it has.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Fixed {
    /// Translation (a, 0, d) then Rx(α): what DH tables of either convention give between revolute joints.
    Dh {
        /// cos α
        ca: f64,
        /// sin α
        sa: f64,
        /// a
        a: f64,
        /// d
        d: f64,
    },
    /// Translation (a, 0, d) alone: a DH row with α = 0.
    Shift {
        /// a
        a: f64,
        /// d
        d: f64,
    },
    /// Translation (a, 0, d) then Rx(±90°): a DH row with α = ±90°, whose frame's y and z axes become ±z
    /// and ∓y with no arithmetic (cos α, 6·10⁻¹⁷ after rounding π/2, is taken as the 0 it stands for).
    Quarter {
        /// sin α, ±1
        sa: f64,
        /// a
        a: f64,
        /// d
        d: f64,
    },
    /// Any rigid transform.
    General(Iso),
}

impl Fixed {
    fn of(t: &Iso) -> Fixed {
        let m = t.rotation.matrix();
        let v = t.translation.vector;
        let is_rx = m[(0, 0)] == 1.0 && m[(0, 1)] == 0.0 && m[(0, 2)] == 0.0 && m[(1, 0)] == 0.0 && m[(2, 0)] == 0.0;
        if is_rx && v.y == 0.0 && (m[(1, 1)] - m[(2, 2)]).abs() < 1e-15 && (m[(2, 1)] + m[(1, 2)]).abs() < 1e-15 {
            let (a, d) = (v.x, v.z);
            match super::bodies::Turn::of(m) {
                super::bodies::Turn::Identity => Fixed::Shift { a, d },
                super::bodies::Turn::QuarterPlus => Fixed::Quarter { sa: 1.0, a, d },
                super::bodies::Turn::QuarterMinus => Fixed::Quarter { sa: -1.0, a, d },
                super::bodies::Turn::General => Fixed::Dh { ca: m[(1, 1)], sa: m[(2, 1)], a, d },
            }
        } else {
            Fixed::General(*t)
        }
    }

    /// `t · self`.
    #[inline(always)]
    pub(crate) fn apply(&self, t: &mut Iso) {
        match self {
            Fixed::Dh { ca, sa, a, d } => {
                let m = t.rotation.matrix_mut_unchecked();
                let mut p = t.translation.vector;
                for r in 0..3 {
                    let (x, y, z) = (m[(r, 0)], m[(r, 1)], m[(r, 2)]);
                    p[r] += a * x + d * z;
                    m[(r, 1)] = ca * y + sa * z;
                    m[(r, 2)] = -sa * y + ca * z;
                }
                t.translation.vector = p;
            }
            Fixed::Shift { a, d } => {
                let m = t.rotation.matrix();
                t.translation.vector += m.column(0) * *a + m.column(2) * *d;
            }
            Fixed::Quarter { sa, a, d } => {
                let m = t.rotation.matrix_mut_unchecked();
                let (x, y, z) = (m.column(0).into_owned(), m.column(1).into_owned(), m.column(2).into_owned());
                t.translation.vector += x * *a + z * *d;
                m.set_column(1, &(z * *sa));
                m.set_column(2, &(y * -*sa));
            }
            Fixed::General(f) => *t *= f,
        }
    }
}

/// One joint's motion and what follows it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Step {
    pub(crate) kind: JointKind,
    pub(crate) z: bool,
    pub(crate) axis: Unit<Vector3<f64>>,
    pub(crate) offset: f64,
    pub(crate) after: Fixed,
    /// Where the walk finds the origin of the link frame after this joint (see [`Origin`]).
    pub(crate) origin: Origin,
}

/// Where the origin of the link frame after joint i (the pose just after its motion, times Postᵢ) is found
/// in the FK walk, so that a walk of origins alone (a collision check's) does no arithmetic for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Origin {
    /// Postᵢ moves nothing: the joint's origin just after its motion (URDF joints).
    AtJoint,
    /// The fixed transform after the joint is Postᵢ alone (Preᵢ₊₁, or the tool, is the identity): the
    /// position after it (DH rows).
    AfterFixed,
    /// Neither: R·tᵢ + p.
    Through,
}

impl Robot {
    /// Builds a robot; checks the limits.
    pub fn new(name: impl Into<String>, joints: Vec<Joint>, base: Iso, tool: Iso) -> Result<Robot, RobotError> {
        for (i, j) in joints.iter().enumerate() {
            if let Some((lo, hi)) = j.limits {
                if lo.is_nan() || hi.is_nan() || lo > hi {
                    return Err(RobotError::BadLimits { joint: i });
                }
            }
        }
        let links = vec![super::link::Link::default(); joints.len() + 1];
        let mut r = Robot {
            name: name.into(),
            joints,
            base,
            tool,
            links,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            first: Iso::identity(),
            steps: Vec::new(),
            before: Vec::new(),
            bodies: Vec::new(),
            zbodies: Vec::new(),
            tip_align: nalgebra::Rotation3::identity(),
            tip: Fixed::General(Iso::identity()),
            offsets4: Vec::new(),
        };
        r.precompute();
        Ok(r)
    }

    fn precompute(&mut self) {
        let n = self.joints.len();
        self.links.resize(n + 1, super::link::Link::default());
        self.before = (0..n)
            .map(|i| if i == 0 { self.base * self.joints[0].pre } else { self.joints[i - 1].post * self.joints[i].pre })
            .collect();
        self.bodies = (0..n)
            .map(|i| match &self.links[i + 1].inertial {
                Some(inertial) => {
                    let b = inertial.transformed(&self.joints[i].post);
                    let i = b.inertia;
                    let diagonal = i[(0, 1)] == 0.0 && i[(0, 2)] == 0.0 && i[(1, 2)] == 0.0;
                    super::bodies::Body { mass: b.mass, com: b.com, inertia: b.inertia, diagonal }
                }
                None => super::bodies::Body::default(),
            })
            .collect();
        (self.zbodies, self.tip_align) = super::bodies::z_bodies(&self.before, &self.joints, &self.bodies);
        self.tip = Fixed::of(&match self.joints.last() {
            Some(last) => Iso::from_parts(Translation3::identity(), self.tip_align.inverse()) * last.post * self.tool,
            None => self.base * self.tool,
        });
        self.offsets4 = self
            .joints
            .chunks(4)
            .map(|block| {
                let mut o = [0.0; 4];
                for (o, j) in o.iter_mut().zip(block) {
                    *o = j.offset;
                }
                o
            })
            .collect();
        if n == 0 {
            self.first = self.base * self.tool;
            self.steps = Vec::new();
            return;
        }
        self.first = self.base * self.joints[0].pre;
        self.steps = (0..n)
            .map(|i| {
                let j = &self.joints[i];
                let next = if i + 1 < n { self.joints[i + 1].pre } else { self.tool };
                let origin = if j.post.translation.vector == Vector3::zeros() {
                    Origin::AtJoint
                } else if next == Iso::identity() {
                    Origin::AfterFixed
                } else {
                    Origin::Through
                };
                Step {
                    kind: j.kind,
                    z: (j.axis.into_inner() - Vector3::z()).norm() < 1e-15,
                    axis: j.axis,
                    offset: j.offset,
                    after: Fixed::of(&(j.post * next)),
                    origin,
                }
            })
            .collect();
    }

    /// The same chain with link data (inertials, drives, collision shapes; one per link 0..=n).
    pub fn with_links(mut self, links: Vec<super::link::Link>) -> Robot {
        self.links = links;
        self.precompute();
        self
    }

    /// Link data 0..=n.
    pub fn links(&self) -> &[super::link::Link] {
        &self.links
    }

    /// Body i−1 → joint i before its motion.
    pub(crate) fn before(&self, i: usize) -> &Iso {
        &self.before[i]
    }

    /// The mass properties of the body joint i moves, in its body frame.
    pub(crate) fn body(&self, i: usize) -> &super::bodies::Body {
        &self.bodies[i]
    }

    /// The joints and bodies re-expressed about z (see [`super::bodies::ZBody`]).
    pub(crate) fn zbodies(&self) -> &[super::bodies::ZBody] {
        &self.zbodies
    }

    /// Joint offsets i = 4b..4b+3 as block b.
    pub(crate) fn offsets4(&self) -> &[[f64; 4]] {
        &self.offsets4
    }

    /// The rotation from body frame n to body frame n′ of [`Robot::zbodies`].
    pub(crate) fn tip_align(&self) -> &nalgebra::Rotation3<f64> {
        &self.tip_align
    }

    /// Body n′ of [`Robot::zbodies`] → the tool (base·tool without joints).
    pub(crate) fn tip(&self) -> &Fixed {
        &self.tip
    }

    /// Whether any link has mass properties.
    pub fn has_dynamics(&self) -> bool {
        self.links.iter().any(|l| l.inertial.is_some())
    }

    /// The same chain with another base and tool.
    pub fn with_base_tool(&self, base: Iso, tool: Iso) -> Robot {
        let mut r = self.clone();
        r.base = base;
        r.tool = tool;
        r.precompute();
        r
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    /// Checks the length of a joint vector.
    pub fn check_q(&self, q: &[f64]) -> Result<(), RobotError> {
        if q.len() != self.n() {
            return Err(RobotError::JointCount { expected: self.n(), found: q.len() });
        }
        Ok(())
    }

    /// base·Pre₁: where FK starts.
    pub(crate) fn first(&self) -> &Iso {
        &self.first
    }

    /// The motion and following fixed transform of every joint.
    pub(crate) fn steps(&self) -> &[Step] {
        &self.steps
    }

    /// Whether q is within every known limit (with a small tolerance).
    pub fn within_limits(&self, q: &[f64]) -> bool {
        self.joints.iter().zip(q).all(|(j, x)| j.limits.is_none_or(|(lo, hi)| *x >= lo - 1e-9 && *x <= hi + 1e-9))
    }
}

/// `t · M(q)`: applies a joint motion on the right of `t`.
#[inline]
pub(crate) fn apply_motion(t: &mut Iso, kind: JointKind, axis: &Unit<Vector3<f64>>, is_z: bool, q: f64) {
    match (kind, is_z) {
        (JointKind::Revolute, true) => {
            let (s, c) = crate::spatial::trig::sin_cos(q);
            let m = t.rotation.matrix_mut_unchecked();
            for r in 0..3 {
                let (x, y) = (m[(r, 0)], m[(r, 1)]);
                m[(r, 0)] = c * x + s * y;
                m[(r, 1)] = -s * x + c * y;
            }
        }
        (JointKind::Prismatic, true) => {
            let z = t.rotation.matrix().column(2).into_owned();
            t.translation.vector += z * q;
        }
        (JointKind::Revolute, false) => {
            let r = nalgebra::Rotation3::from_axis_angle(axis, q);
            t.rotation *= r;
        }
        (JointKind::Prismatic, false) => {
            let d = t.rotation * (axis.into_inner() * q);
            t.translation.vector += d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each cheap form of a fixed transform, applied, equals multiplying by the transform it came from.
    #[test]
    fn every_form_of_a_fixed_transform_applies_as_the_product() {
        use nalgebra::{Rotation3, Translation3, Vector3};
        let t = Iso::from_parts(
            Translation3::new(0.3, -0.2, 0.5),
            Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(Vector3::new(0.2, -0.7, 0.4)), 1.3),
        );
        let half = std::f64::consts::FRAC_PI_2;
        let cases = [(0.0, "Shift"), (half, "Quarter"), (-half, "Quarter"), (0.7, "Dh")];
        for (alpha, form) in cases {
            let after = Iso::from_parts(
                Translation3::new(0.4, 0.0, -0.25),
                Rotation3::from_axis_angle(&Vector3::x_axis(), alpha),
            );
            let fixed = Fixed::of(&after);
            assert!(format!("{fixed:?}").starts_with(form), "α = {alpha}: {fixed:?}");
            let mut applied = t;
            fixed.apply(&mut applied);
            let d = (applied.to_homogeneous() - (t * after).to_homogeneous()).abs().max();
            assert!(d < 1e-15, "{form}: {d:e}");
        }
        let tilted = Iso::from_parts(Translation3::new(0.1, 0.2, 0.3), Rotation3::from_euler_angles(0.1, 0.2, 0.3));
        assert!(matches!(Fixed::of(&tilted), Fixed::General(_)));
    }
}
