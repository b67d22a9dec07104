//! The joint-space mass matrix M(q) by the composite rigid body algorithm (Featherstone, "Rigid Body
//! Dynamics Algorithms", §6.2; lecture 4): each body's composite inertia (itself and everything beyond it)
//! times its joint's motion gives one column, carried back to the joints before it.

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::{body_transform, check, Body, DynamicsError};
use crate::engine::model::{JointKind, Robot};

/// A composite rigid body in some frame: mass, centre of mass, inertia about the centre of mass.
#[derive(Clone, Copy)]
struct Composite {
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
}

impl Composite {
    fn from(b: &Body) -> Self {
        Composite { mass: b.mass, com: b.com, inertia: b.inertia }
    }

    /// Seen from the parent frame, where this frame has rotation r and origin p.
    fn moved(&self, r: &Matrix3<f64>, p: &Vector3<f64>) -> Self {
        Composite { mass: self.mass, com: r * self.com + p, inertia: r * self.inertia * r.transpose() }
    }

    fn add(&self, o: &Composite) -> Self {
        let mass = self.mass + o.mass;
        if mass <= 0.0 {
            return Composite { mass: 0.0, com: Vector3::zeros(), inertia: self.inertia + o.inertia };
        }
        let com = (self.com * self.mass + o.com * o.mass) / mass;
        let shift = |b: &Composite| {
            let d = b.com - com;
            b.inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * b.mass
        };
        Composite { mass, com, inertia: shift(self) + shift(o) }
    }

    /// The momentum (force, moment about the origin) of this body moving with the unit motion of a joint
    /// whose axis `a` passes through the origin.
    fn momentum(&self, kind: JointKind, a: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        match kind {
            JointKind::Revolute => {
                let v = a.cross(&self.com); // velocity of the centre of mass
                let f = v * self.mass;
                (f, self.inertia * a + self.com.cross(&f))
            }
            JointKind::Prismatic => {
                let f = a * self.mass;
                (f, self.com.cross(&f))
            }
        }
    }
}

/// M(q), n×n, symmetric positive (semi-)definite. Includes the drives' reflected inertia G²·Jm when
/// `drives` is set and they are given.
pub fn mass_matrix(robot: &Robot, q: &[f64], drives: bool) -> Result<DMatrix<f64>, DynamicsError> {
    check(robot, "q", q)?;
    let n = robot.n();
    let mut m = DMatrix::zeros(n, n);
    mass_matrix_into(robot, q, drives, m.as_mut_slice());
    Ok(m)
}

/// [`mass_matrix`] into a column-major n×n slice (no allocation for up to 16 joints).
pub fn mass_matrix_into(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64]) {
    const MAX: usize = 16;
    let n = robot.n();
    let mut rots = [Matrix3::zeros(); MAX];
    let mut poss = [Vector3::zeros(); MAX];
    let mut heap_r = Vec::new();
    let mut heap_p = Vec::new();
    let (rots, poss): (&mut [Matrix3<f64>], &mut [Vector3<f64>]) = if n <= MAX {
        (&mut rots[..n], &mut poss[..n])
    } else {
        heap_r.resize(n, Matrix3::zeros());
        heap_p.resize(n, Vector3::zeros());
        (&mut heap_r[..], &mut heap_p[..])
    };
    for i in 0..n {
        let t = body_transform(robot, i, q[i]);
        rots[i] = *t.rotation.matrix();
        poss[i] = t.translation.vector;
    }
    let mut composite = Composite { mass: 0.0, com: Vector3::zeros(), inertia: Matrix3::zeros() };
    for i in (0..n).rev() {
        // composite inertia of bodies i..n in body i
        let own = Composite::from(robot.body(i));
        composite = if i + 1 < n { own.add(&composite.moved(&rots[i + 1], &poss[i + 1])) } else { own };
        let ji = &robot.joints[i];
        let ai = ji.axis.into_inner();
        let (mut f, mut mo) = composite.momentum(ji.kind, &ai);
        let project = |kind: JointKind, a: &Vector3<f64>, f: &Vector3<f64>, mo: &Vector3<f64>| match kind {
            JointKind::Revolute => mo.dot(a),
            JointKind::Prismatic => f.dot(a),
        };
        let mut mii = project(ji.kind, &ai, &f, &mo);
        if drives {
            mii += robot.links()[i + 1].drive.reflected_inertia();
        }
        m[i * n + i] = mii;
        // carry the column back to the joints before i
        for j in (0..i).rev() {
            let (r, p) = (&rots[j + 1], &poss[j + 1]);
            let fj = r * f;
            mo = r * mo + p.cross(&fj);
            f = fj;
            let jj = &robot.joints[j];
            let v = project(jj.kind, &jj.axis.into_inner(), &f, &mo);
            m[i * n + j] = v;
            m[j * n + i] = v;
        }
    }
}
