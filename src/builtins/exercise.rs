//! Builtins of exercises: `reaches` and `any_of` (expected values with several right answers) and `choose`
//! (a personal parameter, drawn by the `param` statement).

use std::rc::Rc;

use super::{opt, p, ret, var, Builtin, Call, PTy, RET_ANY};
use crate::diag::Diag;
use crate::value::{Expectation, Type, Value};

fn reaches_fn(c: &mut Call) -> Result<Value, Diag> {
    let robot = c.robot(0)?;
    let target = c.value(1)?.clone();
    let ok = match &target {
        Value::Vector(v) => matches!(v.len(), 2 | 3),
        Value::Pose(_) => true,
        Value::Matrix(m) => super::args::pose_from_matrix(m).is_ok(),
        _ => false,
    };
    if !ok {
        return Err(c
            .error_at(1, "robo::task::target", "a target is a position [x, y, z] (or [x, y]) or a pose", "not a target")
            .with_help("`reaches(arm, [1.2, 0.5, 0])` accepts any q whose tool reaches that point"));
    }
    let target = match target {
        Value::Matrix(m) => Value::Pose(Rc::new(super::args::pose_from_matrix(&m).expect("checked above"))),
        t => t,
    };
    Ok(Value::Expect(Rc::new(Expectation::Reaches { robot, target })))
}

fn any_of_fn(c: &mut Call) -> Result<Value, Diag> {
    let items: Vec<Value> = c.rest.iter().map(|(v, _)| v.clone()).collect();
    Ok(Value::Expect(Rc::new(Expectation::AnyOf(items))))
}

fn choose_fn(c: &mut Call) -> Result<Value, Diag> {
    Err(c
        .error("robo::exercise::choose", "`choose` draws a personal parameter", "not the value of a `param`")
        .with_help(
            "write it as the whole value of a param inside an exercise: `param L1 = choose(0.5m..1m, step: 0.1m)`",
        ))
}

/// The exercise builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "reaches",
        family: "exercises",
        forms: &[&[
            p("robot", PTy::Robot, "the robot"),
            p("target", PTy::Any, "a position [x, y, z] or [x, y], or a pose (then the orientation counts too)"),
        ]],
        returns: ret(Type::Expect),
        summary: "As a task's expected value: accepts any joint vector whose forward kinematics reaches the target within the task's tolerance and inside the joint limits (every IK branch is right).",
        example: "use \"robots/planar2\"; reaches(planar2, [1.2, 0.5, 0])",
        reference: "lecture 3, inverse Kinematik: mehrdeutige Lösungen",
        func: reaches_fn,
    },
    Builtin {
        name: "any_of",
        family: "exercises",
        forms: &[&[var("answers", PTy::Any, "the accepted answers, each compared by its own rules")]],
        returns: ret(Type::Expect),
        summary: "As a task's expected value: accepts an answer that matches any of the given values.",
        example: "any_of(30deg, 150deg)",
        reference: "",
        func: any_of_fn,
    },
    Builtin {
        name: "choose",
        family: "exercises",
        forms: &[&[
            p("choices", PTy::Any, "a range `lo..hi` (with `step:`) or a list of values"),
            opt("step", PTy::Num, "the step through a range"),
        ]],
        returns: RET_ANY,
        summary: "As the value of `param NAME = …` in an exercise: one of the choices, drawn for each student from a stable hash of the exercise title, the student id and the parameter name (the first choice when no student is given).",
        example: "exercise \"Demo\" { param L1 = choose(0.5m..1.0m, step: 0.1m) }; L1",
        reference: "",
        func: choose_fn,
    },
];
