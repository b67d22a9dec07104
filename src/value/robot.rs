//! The robot value: the engine chain with the DH table it came from, named configurations and its title.

use std::rc::Rc;

use nalgebra::{DMatrix, DVector};

use super::Value;
use robo_engine::model::dh::{self, Convention, DhRow};
use robo_engine::model::{JointKind, Robot};
use robo_engine::symbolic::chain::from_dh;
use robo_engine::symbolic::{Expr, SymChain};

/// A robot value.
#[derive(Clone, Debug)]
pub struct RobotValue {
    /// The general chain every algorithm runs on.
    pub robot: Robot,
    /// The title string of the definition.
    pub title: Option<String>,
    /// The DH table it was built from, if any (for `.modified` and `dh_matrix`).
    pub dh: Option<DhTable>,
    /// Named configurations (`config qn = […]`).
    pub configs: Vec<(String, DVector<f64>)>,
    /// `collision radius r`: a capsule of this radius per link, between consecutive frame origins.
    pub collision_radius: Option<f64>,
    /// The cells bound to symbols (`| q1 | 0 | l1 | 0 |` with `let l1 = sym("l1")`): the robot is then for
    /// symbolic derivations only, and its numeric chain holds placeholders.
    pub symbolic: Option<Rc<SymCells>>,
}

/// The symbolic cells of a robot definition.
#[derive(Clone, Debug, Default)]
pub struct SymCells {
    /// DH cells: row (0-based), column (0 θ, 1 d, 2 a, 3 α) and the expression. For the joint variable's column
    /// it is the offset.
    pub dh: Vec<(usize, usize, Expr)>,
    /// Masses by link 1..n.
    pub mass: Vec<(usize, Expr)>,
    /// Centres of mass by link.
    pub com: Vec<(usize, [Expr; 3])>,
    /// Inertias by link.
    pub inertia: Vec<(usize, [[Expr; 3]; 3])>,
    /// The gravity vector.
    pub gravity: Option<[Expr; 3]>,
}

impl SymCells {
    /// The symbols of every cell, sorted.
    pub fn symbols(&self) -> Vec<Rc<str>> {
        let mut all: Vec<Rc<str>> = self.dh.iter().flat_map(|c| c.2.symbols()).collect();
        all.extend(self.mass.iter().flat_map(|c| c.1.symbols()));
        all.extend(self.com.iter().flat_map(|c| c.1.iter().flat_map(Expr::symbols).collect::<Vec<_>>()));
        all.extend(self.inertia.iter().flat_map(|c| c.1.iter().flatten().flat_map(Expr::symbols).collect::<Vec<_>>()));
        all.extend(self.gravity.iter().flatten().flat_map(Expr::symbols));
        all.sort();
        all.dedup();
        all
    }
}

/// A DH table with its convention.
#[derive(Clone, Debug)]
pub struct DhTable {
    /// Standard or modified.
    pub convention: Convention,
    /// The rows, fixed rows included.
    pub rows: Vec<DhRow>,
}

impl RobotValue {
    /// The chain with symbolic cells, for `fk(robot)`, `jacobian(robot)`, `dh_matrix(robot, i)` and `lagrange`;
    /// a robot without a DH table (a URDF robot) as its general chain.
    pub fn sym_chain(&self) -> SymChain {
        let Some(table) = self.dh.as_ref() else {
            // a URDF robot: its joint placements and axes, numbers around the joint variables
            return robo_engine::symbolic::chain::from_robot(&self.robot);
        };
        let r = &self.robot;
        let mut chain = from_dh(table.convention, &table.rows, &r.base, &r.tool, r.links(), &r.gravity);
        let Some(cells) = &self.symbolic else { return chain };
        for (row, col, e) in &cells.dh {
            let dh_row = &table.rows[*row];
            let var = || Expr::sym(&dh_row.name);
            let target = &mut chain.rows[*row];
            match (col, dh_row.joint) {
                (0, Some(JointKind::Revolute)) => target.theta = e.add(&var()),
                (0, _) => target.theta = e.clone(),
                (1, Some(JointKind::Prismatic)) => target.d = e.add(&var()),
                (1, _) => target.d = e.clone(),
                (2, _) => target.a = e.clone(),
                _ => target.alpha = e.clone(),
            }
        }
        for (k, body) in chain.bodies.iter_mut().enumerate() {
            let link = k + 1;
            let given = cells.mass.iter().any(|c| c.0 == link)
                || cells.com.iter().any(|c| c.0 == link)
                || cells.inertia.iter().any(|c| c.0 == link);
            if let Some(b) = body.as_mut().filter(|_| given) {
                if let Some(m) = cells.mass.iter().find(|c| c.0 == link) {
                    b.mass = m.1.clone();
                }
                if let Some(c) = cells.com.iter().find(|c| c.0 == link) {
                    b.com = c.1.clone();
                }
                if let Some(i) = cells.inertia.iter().find(|c| c.0 == link) {
                    b.inertia = i.1.clone();
                }
            }
        }
        if let Some(g) = &cells.gravity {
            chain.gravity = g.clone();
        }
        chain
    }

    /// The same table read in the other convention (a common student mistake that hints can name).
    pub fn other_convention(&self) -> Option<RobotValue> {
        let table = self.dh.as_ref()?;
        let convention = match table.convention {
            Convention::Standard => Convention::Modified,
            Convention::Modified => Convention::Standard,
        };
        let robot =
            dh::robot_from_dh(&self.robot.name, convention, &table.rows, self.robot.base, self.robot.tool).ok()?;
        Some(RobotValue { robot, dh: Some(DhTable { convention, rows: table.rows.clone() }), ..self.clone() })
    }

    /// A field as a value: `n`, `limits`, …, or a named configuration.
    pub fn field(&self, f: &str) -> Option<Value> {
        let r = self;
        let robot = &r.robot;
        Some(match f {
            "n" => Value::Num(robot.n() as f64),
            "name" => Value::Str(Rc::from(robot.name.as_str())),
            "title" => Value::Str(Rc::from(r.title.clone().unwrap_or_default().as_str())),
            "structure" => Value::Str(Rc::from(r.structure().as_str())),
            "base" => Value::Pose(Rc::new(robot.base)),
            "tool" => Value::Pose(Rc::new(robot.tool)),
            "limits" => Value::matrix(DMatrix::from_fn(robot.n(), 2, |i, k| {
                let (lo, hi) = robot.joints[i].limits.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
                if k == 0 {
                    lo
                } else {
                    hi
                }
            })),
            "vmax" => Value::vector(DVector::from_iterator(
                robot.n(),
                robot.joints.iter().map(|j| j.vmax.unwrap_or(f64::INFINITY)),
            )),
            "amax" => Value::vector(DVector::from_iterator(
                robot.n(),
                robot.joints.iter().map(|j| j.amax.unwrap_or(f64::INFINITY)),
            )),
            "modified" => Value::Robot(Rc::new(r.other_convention()?)),
            other => r.joints(r.configs.iter().find(|(n, _)| n == other)?.1.clone()),
        })
    }

    /// Joint values of this robot as a value: angles when every joint is revolute (so they print in degrees
    /// under `set angles deg`), else a plain vector.
    pub fn joints(&self, q: DVector<f64>) -> Value {
        let all_revolute = self.robot.joints.iter().all(|j| j.kind == JointKind::Revolute);
        Value::vector(q).angle_if(all_revolute && self.robot.n() > 0)
    }

    /// The joint structure as letters, e.g. "RRPRRR".
    pub fn structure(&self) -> String {
        self.robot.joints.iter().map(|j| if j.kind == JointKind::Revolute { 'R' } else { 'P' }).collect()
    }
}

/// The fields every robot has (configurations come on top).
pub const ROBOT_FIELDS: &[&str] =
    &["n", "limits", "vmax", "amax", "base", "tool", "name", "title", "modified", "structure"];
