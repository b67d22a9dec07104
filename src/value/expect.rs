//! Expected values that accept more than one answer: `reaches(robot, target)` (any q whose forward
//! kinematics reaches the target) and `any_of(a, b, …)` (any of several right answers).

use std::rc::Rc;

use super::{Printer, RobotValue, Value};

/// An expectation of a task.
#[derive(Debug)]
pub enum Expectation {
    /// Any joint vector whose tool pose reaches `target` (a position [x, y, z], [x, y], or a pose) within the
    /// task's tolerance and inside the joint limits.
    Reaches {
        /// The robot.
        robot: Rc<RobotValue>,
        /// The target as given.
        target: Value,
    },
    /// Any of these values (each compared by its own rules).
    AnyOf(Vec<Value>),
}

impl Expectation {
    /// One line: `reaches(planar2, [1.2, 0.5, 0])`, `any_of(…, …)`.
    pub fn describe(&self, printer: &Printer) -> String {
        let one_line = |v: &Value| printer.format(v, 0).replace('\n', "; ");
        match self {
            Expectation::Reaches { robot, target } => {
                format!("reaches({}, {})", robot.robot.name, one_line(target))
            }
            Expectation::AnyOf(items) => {
                format!("any_of({})", items.iter().map(one_line).collect::<Vec<_>>().join(", "))
            }
        }
    }
}
