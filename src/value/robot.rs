//! The robot value: the engine chain with the DH table it came from, named configurations and its title.

use std::rc::Rc;

use nalgebra::{DMatrix, DVector};

use super::Value;
use robo_engine::model::dh::{self, Convention, DhRow};
use robo_engine::model::{JointKind, Robot};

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
