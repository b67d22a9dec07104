//! The `plot` builtin: draws an arm at a configuration, or a simulation over time, into an SVG file.

use super::{p, ret, Builtin, Call, PTy};
use crate::diag::Diag;
use crate::value::{Type, Value};

fn plot_fn(c: &mut Call) -> Result<Value, Diag> {
    let file_arg = if c.form == 0 { 2 } else { 1 };
    let file = c.str(file_arg)?;
    if !file.ends_with(".svg") {
        return Err(c.error_at(
            file_arg,
            "robo::plot::format",
            "plots are written as SVG: the file name ends in `.svg`",
            "not .svg",
        ));
    }
    let svg = if c.form == 0 {
        let r = c.robot(0)?;
        let q = c.joints(1, &r)?;
        crate::plot::arm_svg(&r.robot, &q).map_err(|e| c.error(e_code(), e, ""))?
    } else {
        match c.value(0)? {
            Value::Sim(s) => crate::plot::time_series_svg(
                "simulation",
                &s.record.t,
                &[("q (rad or m)", &s.record.q), ("q̇ (rad/s or m/s)", &s.record.qd), ("τ (N·m or N)", &s.record.tau)],
            ),
            other => return Err(c.type_error(0, other)),
        }
    };
    std::fs::write(&*file, svg)
        .map_err(|e| c.error_at(file_arg, "robo::plot::write", format!("cannot write `{file}`: {e}"), "here"))?;
    Ok(Value::Str(file))
}

fn e_code() -> &'static str {
    "robo::plot"
}

/// The plotting builtins.
pub static BUILTINS: &[Builtin] = &[Builtin {
    name: "plot",
    family: "plots",
    forms: &[
        &[
            p("robot", PTy::Robot, "the robot"),
            p("q", PTy::Vector, "joint values"),
            p("file", PTy::Str, "the SVG file to write, relative to the current folder"),
        ],
        &[p("value", PTy::Any, "a simulation"), p("file", PTy::Str, "the SVG file to write, relative to the current folder")],
    ],
    returns: ret(Type::Str),
    summary: "Draws into an SVG file: plot(robot, q, file) the arm at q as a stick figure with its joints and frames (x red, y green, z blue), one x–y view with the velocity manipulability ellipse for planar arms, top and side views for spatial ones; plot(simulation, file) q, q̇ and τ of every joint over time. Returns the file name.",
    example: "use \"robots/planar2\"; plot(planar2, [30deg, 45deg], \"target/doc-example-arm.svg\")",
    reference: "",
    func: plot_fn,
}];
