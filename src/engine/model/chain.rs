//! A serial chain: base · (Pre₁ · M₁(q₁) · Post₁) ⋯ (Preₙ · Mₙ(qₙ) · Postₙ) · tool, where Mᵢ rotates about
//! or slides along the joint axis. Frame i (i = 1..n) is the link frame after Postᵢ; frame 0 is the base.
//!
//! **Invariant:** a `Robot` is immutable once built; algorithms are free functions taking `&Robot`.

use nalgebra::{IsometryMatrix3, Unit, Vector3};

/// A rigid transform with a rotation matrix.
pub type Iso = IsometryMatrix3<f64>;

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
    /// Per link 0..=n: inertial data and collision shapes (empty for a bare DH table).
    pub links: Vec<super::link::Link>,
    /// fixed[0] = base·Pre₁, fixed[i] = Postᵢ·Preᵢ₊₁, fixed[n] = Postₙ·tool: FK multiplies one per joint.
    fixed: Vec<Iso>,
    /// Whether each axis is +z (every DH joint), which has a cheaper motion.
    z_axis: Vec<bool>,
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
        let mut r = Robot { name: name.into(), joints, base, tool, links, fixed: Vec::new(), z_axis: Vec::new() };
        r.precompute();
        Ok(r)
    }

    fn precompute(&mut self) {
        let n = self.joints.len();
        let mut fixed = Vec::with_capacity(n + 1);
        if n == 0 {
            fixed.push(self.base * self.tool);
        } else {
            fixed.push(self.base * self.joints[0].pre);
            for i in 0..n - 1 {
                fixed.push(self.joints[i].post * self.joints[i + 1].pre);
            }
            fixed.push(self.joints[n - 1].post * self.tool);
        }
        self.fixed = fixed;
        self.z_axis = self.joints.iter().map(|j| (j.axis.into_inner() - Vector3::z()).norm() < 1e-15).collect();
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

    /// The fixed transform applied after joint i's motion (i in 0..n) up to the next joint's motion, or
    /// before the first joint (`fixed(0)` is base·Pre₁ when called as `fixed_before(0)`).
    pub(crate) fn fixed_before(&self, i: usize) -> &Iso {
        &self.fixed[i]
    }

    /// The fixed transform after the last joint: Postₙ·tool.
    pub(crate) fn fixed_after_last(&self) -> &Iso {
        &self.fixed[self.n()]
    }

    /// Whether joint i moves about or along +z.
    pub(crate) fn is_z(&self, i: usize) -> bool {
        self.z_axis[i]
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
            let (s, c) = q.sin_cos();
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
