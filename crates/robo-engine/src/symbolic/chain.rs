//! Symbolic kinematics and dynamics of a DH chain: the link matrices Aᵢ, ⁰Tₙ, the geometric Jacobian, and the
//! equations of motion by Lagrange (lecture chapters 2 and 4).
//!
//! The joint variable of row i is the name in its θ (revolute) or d (prismatic) cell; its velocity and
//! acceleration are the symbols `qd<k>` and `qdd<k>`, k the joint's number 1..n.

use super::expr::{Expr, SymError, SymMatrix};
use crate::model::dh::Convention;
use crate::model::JointKind;

/// One row of a DH table with expressions in its cells: θ and d include the joint variable.
#[derive(Clone, Debug)]
pub struct SymRow {
    /// θ, the joint variable included when revolute.
    pub theta: Expr,
    /// d, the joint variable included when prismatic.
    pub d: Expr,
    /// a.
    pub a: Expr,
    /// α.
    pub alpha: Expr,
    /// The joint of the row and its variable's name, or `None` for a fixed row.
    pub joint: Option<(JointKind, String)>,
}

/// A joint of a general chain: link i−1 → `pre` → the motion about (or along) `axis` by q + offset → `post` →
/// link i.
#[derive(Clone, Debug)]
pub struct SymJoint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The variable's name.
    pub name: String,
    /// Link frame to joint frame.
    pub pre: SymMatrix,
    /// The unit axis in the joint frame.
    pub axis: [f64; 3],
    /// Moved joint frame to the link frame.
    pub post: SymMatrix,
    /// Added to the variable before moving.
    pub offset: f64,
}

/// Frames, joint axes and link frames of a chain: what FK, the Jacobian and Lagrange are built from.
struct Kinematics {
    /// The frames: base first, then after each row (DH) or joint (general).
    frames: Vec<SymMatrix>,
    /// Per joint: its kind, its axis in the world frame and a point on it.
    axes: Vec<(JointKind, [Expr; 3], [Expr; 3])>,
    /// Per joint: the index in `frames` of the link frame it moves.
    links: Vec<usize>,
}

/// A body's mass properties: com in the link's DH frame, inertia about the com, axes of the link frame.
#[derive(Clone, Debug)]
pub struct SymBody {
    /// m.
    pub mass: Expr,
    /// The centre of mass.
    pub com: [Expr; 3],
    /// The inertia tensor about the centre of mass.
    pub inertia: [[Expr; 3]; 3],
}

/// A DH chain with symbolic cells.
#[derive(Clone, Debug)]
pub struct SymChain {
    /// Standard or modified DH.
    pub convention: Convention,
    /// The rows, fixed rows included (empty for a general chain).
    pub rows: Vec<SymRow>,
    /// The joints of a general chain (a URDF robot): fixed transforms and axes as numbers; empty for a DH
    /// chain.
    pub general: Vec<SymJoint>,
    /// The base pose (4×4).
    pub base: SymMatrix,
    /// The tool pose (4×4).
    pub tool: SymMatrix,
    /// One body per joint (the link that joint moves), if given.
    pub bodies: Vec<Option<SymBody>>,
    /// The gravity vector in the world frame.
    pub gravity: [Expr; 3],
}

/// The equations of motion and their parts.
#[derive(Clone, Debug)]
pub struct Lagrange {
    /// The kinetic energy T(q, q̇).
    pub kinetic: Expr,
    /// The potential energy V(q).
    pub potential: Expr,
    /// L = T − V.
    pub lagrangian: Expr,
    /// τᵢ = d/dt ∂L/∂q̇ᵢ − ∂L/∂qᵢ.
    pub tau: Vec<Expr>,
    /// M(q): τ's coefficients of q̈.
    pub m: SymMatrix,
    /// C(q, q̇) from the Christoffel symbols of M: τ = M q̈ + C q̇ + g.
    pub c: SymMatrix,
    /// g(q) = ∂V/∂q.
    pub g: Vec<Expr>,
    /// The joint variables, velocities and accelerations.
    pub q: Vec<String>,
    /// q̇ᵢ's names.
    pub qd: Vec<String>,
    /// q̈ᵢ's names.
    pub qdd: Vec<String>,
}

fn n(x: f64) -> Expr {
    Expr::num(x)
}

impl SymChain {
    /// The number of joints.
    pub fn n(&self) -> usize {
        self.rows.iter().filter(|r| r.joint.is_some()).count() + self.general.len()
    }

    /// The joint variables' names, in order.
    pub fn variables(&self) -> Vec<String> {
        let dh = self.rows.iter().filter_map(|r| r.joint.as_ref().map(|j| j.1.clone()));
        dh.chain(self.general.iter().map(|j| j.name.clone())).collect()
    }

    /// Aᵢ of row `i` (zero-based).
    pub fn link_matrix(&self, i: usize) -> Result<SymMatrix, SymError> {
        let r = &self.rows[i];
        let (ct, st) = (r.theta.cos()?, r.theta.sin()?);
        let (ca, sa) = (r.alpha.cos()?, r.alpha.sin()?);
        let z = Expr::zero;
        let rows: [[Expr; 4]; 4] = match self.convention {
            // Rz(θ)·Tz(d)·Tx(a)·Rx(α)
            Convention::Standard => [
                [ct.clone(), st.mul(&ca).neg(), st.mul(&sa), r.a.mul(&ct)],
                [st.clone(), ct.mul(&ca), ct.mul(&sa).neg(), r.a.mul(&st)],
                [z(), sa.clone(), ca.clone(), r.d.clone()],
                [z(), z(), z(), n(1.0)],
            ],
            // Tx(a)·Rx(α)·Rz(θ)·Tz(d)
            Convention::Modified => [
                [ct.clone(), st.neg(), z(), r.a.clone()],
                [st.mul(&ca), ct.mul(&ca), sa.neg(), sa.mul(&r.d).neg()],
                [st.mul(&sa), ct.mul(&sa), ca.clone(), ca.mul(&r.d)],
                [z(), z(), z(), n(1.0)],
            ],
        };
        Ok(SymMatrix::from_fn(4, 4, |i, j| rows[i][j].clone()))
    }

    /// Frames, axes and link frames. DH: `frames[k]` is base·A₁⋯A_k, and a joint's axis is z of the frame
    /// before its row (standard) or after it (modified). General: `frames[k]` is after joint k, and a joint's
    /// axis is its own, turned into the world by the frame before its motion.
    fn kinematics(&self) -> Result<Kinematics, SymError> {
        let mut frames = vec![self.base.clone()];
        let mut axes = Vec::new();
        let mut links = Vec::new();
        let column = |m: &SymMatrix, c: usize| [m.at(0, c).clone(), m.at(1, c).clone(), m.at(2, c).clone()];
        for i in 0..self.rows.len() {
            let a = self.link_matrix(i)?;
            let next = frames[i].mul(&a).expect("4×4 times 4×4");
            frames.push(next);
            if let Some((kind, _)) = &self.rows[i].joint {
                let f = if self.convention == Convention::Standard { i } else { i + 1 };
                axes.push((*kind, column(&frames[f], 2), column(&frames[f], 3)));
                links.push(i + 1);
            }
        }
        for j in &self.general {
            let before = frames.last().expect("the base").mul(&j.pre).expect("4×4 times 4×4");
            let theta = Expr::sym(&j.name).add(&n(j.offset));
            let motion = motion(j.kind, &j.axis, &theta)?;
            let r = SymMatrix::from_fn(3, 3, |a, b| before.at(a, b).clone());
            let axis = SymMatrix { rows: 3, cols: 1, data: j.axis.iter().map(|x| n(*x)).collect() };
            let w = r.mul(&axis).expect("3×3 times 3×1");
            axes.push((j.kind, [w.data[0].clone(), w.data[1].clone(), w.data[2].clone()], column(&before, 3)));
            let next = before.mul(&motion).expect("4×4 times 4×4").mul(&j.post).expect("4×4 times 4×4");
            frames.push(next);
            links.push(frames.len() - 1);
        }
        Ok(Kinematics { frames, axes, links })
    }

    /// ⁰Tₖ: the frame after row k of a DH table, or after joint k of a general chain (k = 0 is the base); the
    /// tool pose when `k` is `None`.
    pub fn fk(&self, k: Option<usize>) -> Result<SymMatrix, SymError> {
        let frames = self.kinematics()?.frames;
        Ok(match k {
            Some(k) => frames[k].clone(),
            None => frames[frames.len() - 1].mul(&self.tool).expect("4×4 times 4×4"),
        })
    }

    /// The 6×n geometric Jacobian in the world frame, rows [v; ω].
    pub fn jacobian(&self) -> Result<SymMatrix, SymError> {
        let kin = self.kinematics()?;
        let tool = kin.frames[kin.frames.len() - 1].mul(&self.tool).expect("4×4 times 4×4");
        let pe: Vec<Expr> = (0..3).map(|i| tool.at(i, 3).clone()).collect();
        let mut cols: Vec<[Expr; 6]> = Vec::new();
        for (kind, z, o) in kin.axes {
            cols.push(match kind {
                JointKind::Revolute => {
                    let d: Vec<Expr> = (0..3).map(|i| pe[i].sub(&o[i])).collect();
                    let v = cross(&z, &d);
                    [v[0].clone(), v[1].clone(), v[2].clone(), z[0].clone(), z[1].clone(), z[2].clone()]
                }
                JointKind::Prismatic => {
                    [z[0].clone(), z[1].clone(), z[2].clone(), Expr::zero(), Expr::zero(), Expr::zero()]
                }
            });
        }
        Ok(SymMatrix::from_fn(6, cols.len(), |i, j| cols[j][i].clone()))
    }

    /// The equations of motion by Lagrange: rigid bodies only (no motor inertia, no friction).
    pub fn lagrange(&self) -> Result<Lagrange, SymError> {
        let kin = self.kinematics()?;
        let frames = &kin.frames;
        let q = self.variables();
        let nj = q.len();
        let qd: Vec<String> = (1..=nj).map(|k| format!("qd{k}")).collect();
        let qdd: Vec<String> = (1..=nj).map(|k| format!("qdd{k}")).collect();
        let qd_e: Vec<Expr> = qd.iter().map(|s| Expr::sym(s)).collect();
        let link_frames = &kin.links;
        let mut kinetic = Expr::zero();
        let mut potential = Expr::zero();
        for (i, body) in self.bodies.iter().enumerate().take(nj) {
            let Some(b) = body else { continue };
            let fr = &frames[link_frames[i]];
            let rot = |r: usize, c: usize| fr.at(r, c).clone();
            // p_c = R·com + o
            let pc: Vec<Expr> = (0..3)
                .map(|r| {
                    let mut s = fr.at(r, 3).clone();
                    for c in 0..3 {
                        s = s.add(&rot(r, c).mul(&b.com[c]));
                    }
                    s
                })
                .collect();
            // v_c = Σⱼ ∂p_c/∂qⱼ q̇ⱼ
            let v: Vec<Expr> = pc
                .iter()
                .map(|p| q.iter().zip(&qd_e).fold(Expr::zero(), |s, (qj, dj)| s.add(&p.diff(qj).mul(dj))))
                .collect();
            // ω = Σ over the revolute joints up to i of zⱼ q̇ⱼ, then in the link frame: Rᵀω
            let mut w = [Expr::zero(), Expr::zero(), Expr::zero()];
            for (j, (kind, axis, _)) in kin.axes.iter().enumerate().take(i + 1) {
                if *kind == JointKind::Revolute {
                    for (r, wr) in w.iter_mut().enumerate() {
                        *wr = wr.add(&axis[r].mul(&qd_e[j]));
                    }
                }
            }
            let wb: Vec<Expr> =
                (0..3).map(|c| (0..3).fold(Expr::zero(), |s, r| s.add(&rot(r, c).mul(&w[r])))).collect();
            let vv = v.iter().fold(Expr::zero(), |s, x| s.add(&x.mul(x)));
            let mut wiw = Expr::zero();
            for r in 0..3 {
                for c in 0..3 {
                    if !b.inertia[r][c].is_zero() {
                        wiw = wiw.add(&wb[r].mul(&b.inertia[r][c]).mul(&wb[c]));
                    }
                }
            }
            kinetic = kinetic.add(&b.mass.mul(&vv).add(&wiw).scale(0.5));
            let gp = (0..3).fold(Expr::zero(), |s, k| s.add(&self.gravity[k].mul(&pc[k])));
            potential = potential.sub(&b.mass.mul(&gp));
        }
        let lagrangian = kinetic.sub(&potential);
        let ddt = |f: &Expr| -> Expr {
            let mut s = Expr::zero();
            for k in 0..nj {
                s = s.add(&f.diff(&q[k]).mul(&Expr::sym(&qd[k])));
                s = s.add(&f.diff(&qd[k]).mul(&Expr::sym(&qdd[k])));
            }
            s
        };
        let tau: Vec<Expr> = (0..nj).map(|i| ddt(&lagrangian.diff(&qd[i])).sub(&lagrangian.diff(&q[i]))).collect();
        let m = SymMatrix::from_fn(nj, nj, |i, j| tau[i].diff(&qdd[j]));
        let at_rest =
            |s: &str| if s.starts_with("qd") && qd.iter().chain(&qdd).any(|x| x == s) { Some(0.0) } else { None };
        let g: Vec<Expr> = tau.iter().map(|t| t.subs(&at_rest)).collect();
        // Christoffel symbols of the first kind: C_ij = Σₖ ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇ₖ
        let c = SymMatrix::from_fn(nj, nj, |i, j| {
            (0..nj).fold(Expr::zero(), |s, k| {
                let cijk = m.at(i, j).diff(&q[k]).add(&m.at(i, k).diff(&q[j])).sub(&m.at(j, k).diff(&q[i])).scale(0.5);
                s.add(&cijk.mul(&qd_e[k]))
            })
        });
        Ok(Lagrange { kinetic, potential, lagrangian, tau, m, c, g, q, qd, qdd })
    }
}

/// The motion of a joint by θ: a rotation about the unit axis a, cos θ·I + sin θ·[a]× + (1 − cos θ)·a aᵀ
/// (Rodrigues), or a translation a·θ.
fn motion(kind: JointKind, a: &[f64; 3], theta: &Expr) -> Result<SymMatrix, SymError> {
    let mut m = SymMatrix::identity(4);
    match kind {
        JointKind::Prismatic => {
            for (r, ar) in a.iter().enumerate() {
                m.data[r * 4 + 3] = theta.scale(*ar);
            }
        }
        JointKind::Revolute => {
            let (c, s) = (theta.cos()?, theta.sin()?);
            let one_minus_c = n(1.0).sub(&c);
            // [a]× rows
            let k = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
            for r in 0..3 {
                for col in 0..3 {
                    let diag = if r == col { c.clone() } else { Expr::zero() };
                    m.data[r * 4 + col] = diag.add(&s.scale(k[r][col])).add(&one_minus_c.scale(a[r] * a[col]));
                }
            }
        }
    }
    Ok(m)
}

/// A general chain (a URDF robot, or any built from joint placements) as a symbolic chain whose only symbols
/// are the joint variables q1 … qn.
pub fn from_robot(robot: &crate::model::Robot) -> SymChain {
    // the variables are q1 … qn whatever the joints are called (URDF names such as `shoulder_pan_joint`), so
    // they print as s₁, c₁₂ and `subs(…, q: [..])` sets them
    let general = robot
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| SymJoint {
            kind: j.kind,
            name: format!("q{}", k + 1),
            pre: pose_matrix(&j.pre),
            axis: [j.axis.x, j.axis.y, j.axis.z],
            post: pose_matrix(&j.post),
            offset: j.offset,
        })
        .collect();
    let g = &robot.gravity;
    SymChain {
        convention: Convention::Standard,
        rows: Vec::new(),
        general,
        base: pose_matrix(&robot.base),
        tool: pose_matrix(&robot.tool),
        bodies: bodies(robot.links(), robot.n()),
        gravity: [n(g.x), n(g.y), n(g.z)],
    }
}

/// The bodies of joints 1..=n from link data 0..=n, as constant expressions.
fn bodies(links: &[crate::model::link::Link], n_joints: usize) -> Vec<Option<SymBody>> {
    (1..=n_joints)
        .map(|k| {
            links.get(k).and_then(|l| l.inertial.as_ref()).map(|b| SymBody {
                mass: n(b.mass),
                com: [n(b.com.x), n(b.com.y), n(b.com.z)],
                inertia: std::array::from_fn(|i| std::array::from_fn(|j| n(b.inertia[(i, j)]))),
            })
        })
        .collect()
}

fn cross(a: &[Expr], b: &[Expr]) -> [Expr; 3] {
    [
        a[1].mul(&b[2]).sub(&a[2].mul(&b[1])),
        a[2].mul(&b[0]).sub(&a[0].mul(&b[2])),
        a[0].mul(&b[1]).sub(&a[1].mul(&b[0])),
    ]
}

/// A numeric 4×4 pose as a symbolic matrix.
pub fn pose_matrix(p: &crate::model::chain::Iso) -> SymMatrix {
    let h = p.to_homogeneous();
    // cos(90°) is 6e-17 in floating point: a rotation entry that small is an exact 0 (and 1 − 1e-16 a 1), or
    // every product would carry a `0·s₁s₂` term
    let clean = |x: f64| {
        if x.abs() < 1e-15 {
            0.0
        } else if (x.abs() - 1.0).abs() < 1e-15 {
            x.signum()
        } else {
            x
        }
    };
    SymMatrix::from_fn(4, 4, |i, j| Expr::num(clean(h[(i, j)])))
}

/// A numeric DH table, its base, tool, link data (0..=n) and gravity as a symbolic chain whose only symbols
/// are the joint variables.
pub fn from_dh(
    convention: Convention,
    rows: &[crate::model::dh::DhRow],
    base: &crate::model::chain::Iso,
    tool: &crate::model::chain::Iso,
    links: &[crate::model::link::Link],
    gravity: &nalgebra::Vector3<f64>,
) -> SymChain {
    let sym_rows = rows
        .iter()
        .map(|r| {
            let var = |offset: f64| n(offset).add(&Expr::sym(&r.name));
            let (theta, d) = match r.joint {
                Some(JointKind::Revolute) => (var(r.theta), n(r.d)),
                Some(JointKind::Prismatic) => (n(r.theta), var(r.d)),
                None => (n(r.theta), n(r.d)),
            };
            SymRow { theta, d, a: n(r.a), alpha: n(r.alpha), joint: r.joint.map(|k| (k, r.name.clone())) }
        })
        .collect::<Vec<_>>();
    let nj = sym_rows.iter().filter(|r| r.joint.is_some()).count();
    let bodies = bodies(links, nj);
    SymChain {
        convention,
        rows: sym_rows,
        general: Vec::new(),
        base: pose_matrix(base),
        tool: pose_matrix(tool),
        bodies,
        gravity: [n(gravity.x), n(gravity.y), n(gravity.z)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{crba, rne};
    use crate::kinematics::{fk, jacobian};
    use crate::model::dh::{robot_from_dh, DhRow};
    use crate::model::link::{Inertial, Link};
    use crate::model::Robot;
    use nalgebra::{Matrix3, Vector3};
    use rand::{RngExt, SeedableRng};

    fn row(theta: f64, d: f64, a: f64, alpha: f64, joint: Option<JointKind>, k: usize) -> DhRow {
        DhRow { theta, d, a, alpha, joint, name: format!("q{k}"), limits: None, vmax: None, amax: None }
    }

    const R: Option<JointKind> = Some(JointKind::Revolute);
    const P: Option<JointKind> = Some(JointKind::Prismatic);
    const D90: f64 = std::f64::consts::FRAC_PI_2;

    /// planar 2R, planar 3R, SCARA, Stanford, each in both conventions.
    fn tables() -> Vec<Vec<DhRow>> {
        vec![
            vec![row(0.0, 0.0, 1.0, 0.0, R, 1), row(0.0, 0.0, 0.8, 0.0, R, 2)],
            vec![row(0.0, 0.0, 1.0, 0.0, R, 1), row(0.0, 0.0, 0.8, 0.0, R, 2), row(0.0, 0.0, 0.5, 0.0, R, 3)],
            vec![
                row(0.0, 0.4, 0.325, 0.0, R, 1),
                row(0.0, 0.0, 0.225, std::f64::consts::PI, R, 2),
                row(0.0, 0.0, 0.0, 0.0, P, 3),
                row(0.0, 0.0, 0.0, 0.0, R, 4),
            ],
            vec![
                row(0.0, 0.412, 0.0, -D90, R, 1),
                row(0.0, 0.154, 0.0, D90, R, 2),
                row(-D90, 0.0, 0.0203, 0.0, P, 3),
                row(0.0, 0.0, 0.0, -D90, R, 4),
                row(0.0, 0.0, 0.0, D90, R, 5),
                row(0.3, 0.0, 0.0, 0.0, R, 6),
            ],
        ]
    }

    fn links(n: usize, rng: &mut rand::rngs::ChaCha8Rng) -> Vec<Link> {
        let mut out = vec![Link::default()];
        for _ in 0..n {
            let a = Matrix3::from_fn(|_, _| rng.random_range(-0.3..0.3));
            out.push(Link {
                inertial: Some(Inertial {
                    mass: rng.random_range(0.5..3.0),
                    com: Vector3::from_fn(|_, _| rng.random_range(-0.3..0.3)),
                    inertia: a * a.transpose() + Matrix3::identity() * 0.05,
                }),
                ..Link::default()
            });
        }
        out
    }

    fn at<'a>(names: &'a [String], q: &'a [f64]) -> impl Fn(&str) -> Option<f64> + 'a {
        move |s: &str| names.iter().position(|n| n == s).map(|k| q[k])
    }

    #[test]
    fn symbolic_fk_and_jacobian_equal_the_numeric_ones_at_random_points() {
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(3);
        let base = crate::model::chain::Iso::translation(0.1, -0.2, 0.3);
        let tool = crate::model::chain::Iso::translation(0.0, 0.0, 0.1);
        for rows in tables() {
            for conv in [Convention::Standard, Convention::Modified] {
                let robot = robot_from_dh("t", conv, &rows, base, tool).unwrap();
                let chain = from_dh(conv, &rows, &base, &tool, &[], &Vector3::zeros());
                let t = chain.fk(None).unwrap();
                let j = chain.jacobian().unwrap();
                let names = chain.variables();
                for _ in 0..5 {
                    let q: Vec<f64> = (0..robot.n()).map(|_| rng.random_range(-3.0..3.0)).collect();
                    let value = at(&names, &q);
                    let numeric = fk::fk(&robot, &q).unwrap().to_homogeneous();
                    let jn = jacobian::jacobian(&robot, &q, jacobian::JacobianFrame::World).unwrap();
                    for r in 0..4 {
                        for c in 0..4 {
                            assert!((t.at(r, c).eval(&value).unwrap() - numeric[(r, c)]).abs() < 1e-12);
                        }
                    }
                    for r in 0..6 {
                        for c in 0..robot.n() {
                            assert!((j.at(r, c).eval(&value).unwrap() - jn[(r, c)]).abs() < 1e-12, "{conv:?} J");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn general_chains_equal_the_numeric_fk_jacobian_and_dynamics() {
        // random chains of 1–3 joints: tilted axes, offsets, fixed transforms, prismatic joints, random bodies
        let mut checked = 0;
        crate::model::testing::on_random_chains(11, |robot, q, qd, qdd| {
            if robot.n() > 3 || checked >= 30 {
                return;
            }
            checked += 1;
            let chain = from_robot(robot);
            let names = chain.variables();
            let value = at(&names, q);
            let t = chain.fk(None).unwrap();
            let numeric = fk::fk(robot, q).unwrap().to_homogeneous();
            let j = chain.jacobian().unwrap();
            let jn = jacobian::jacobian(robot, q, jacobian::JacobianFrame::World).unwrap();
            for r in 0..4 {
                for c in 0..4 {
                    assert!((t.at(r, c).eval(&value).unwrap() - numeric[(r, c)]).abs() < 1e-12);
                }
            }
            for r in 0..6 {
                for c in 0..robot.n() {
                    assert!((j.at(r, c).eval(&value).unwrap() - jn[(r, c)]).abs() < 1e-12);
                }
            }
            let l = chain.lagrange().unwrap();
            let all: Vec<String> = l.q.iter().chain(&l.qd).chain(&l.qdd).cloned().collect();
            let values: Vec<f64> = q.iter().chain(qd).chain(qdd).copied().collect();
            let tau = rne::rne(robot, q, qd, qdd, &Default::default()).unwrap();
            for (i, ti) in tau.iter().enumerate() {
                assert!((l.tau[i].eval(&at(&all, &values)).unwrap() - ti).abs() < 1e-9 * (1.0 + ti.abs()));
            }
        });
        assert_eq!(checked, 30);
    }

    #[test]
    fn lagrange_equals_rne_and_the_mass_matrix() {
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(5);
        let g = Vector3::new(0.0, -9.81, -2.0);
        for rows in tables().into_iter().take(3) {
            for conv in [Convention::Standard, Convention::Modified] {
                let nj = rows.iter().filter(|r| r.joint.is_some()).count();
                let ls = links(nj, &mut rng);
                let mut robot: Robot = robot_from_dh("t", conv, &rows, Default::default(), Default::default())
                    .unwrap()
                    .with_links(ls.clone());
                robot.gravity = g;
                let chain = from_dh(conv, &rows, &Default::default(), &Default::default(), &ls, &g);
                let l = chain.lagrange().unwrap();
                for _ in 0..3 {
                    let q: Vec<f64> = (0..nj).map(|_| rng.random_range(-3.0..3.0)).collect();
                    let qd: Vec<f64> = (0..nj).map(|_| rng.random_range(-2.0..2.0)).collect();
                    let qdd: Vec<f64> = (0..nj).map(|_| rng.random_range(-2.0..2.0)).collect();
                    let names: Vec<String> = l.q.iter().chain(&l.qd).chain(&l.qdd).cloned().collect();
                    let values: Vec<f64> = q.iter().chain(&qd).chain(&qdd).copied().collect();
                    let value = at(&names, &values);
                    let tau = rne::rne(&robot, &q, &qd, &qdd, &Default::default()).unwrap();
                    let m = crba::mass_matrix(&robot, &q, false).unwrap();
                    let (ke, _) = crate::dynamics::energy::energy(&robot, &q, &qd, false, None).unwrap();
                    assert!((l.kinetic.eval(&value).unwrap() - ke).abs() < 1e-12);
                    for i in 0..nj {
                        assert!((l.tau[i].eval(&value).unwrap() - tau[i]).abs() < 1e-10, "τ{i}");
                        // τ = M q̈ + C q̇ + g
                        let mut s = l.g[i].eval(&value).unwrap();
                        for j in 0..nj {
                            assert!((l.m.at(i, j).eval(&value).unwrap() - m[(i, j)]).abs() < 1e-12);
                            s += l.m.at(i, j).eval(&value).unwrap() * qdd[j]
                                + l.c.at(i, j).eval(&value).unwrap() * qd[j];
                        }
                        assert!((s - tau[i]).abs() < 1e-10);
                    }
                }
            }
        }
    }
}
