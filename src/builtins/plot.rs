//! The `plot` builtin: draws a value into an SVG file (for now: an arm at a configuration).

use super::{p, ret, Builtin, Call, PTy};
use crate::diag::Diag;
use crate::value::{Type, Value};

fn plot_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.robot(0)?;
    let q = c.joints(1, &r)?;
    let file = c.str(2)?;
    if !file.ends_with(".svg") {
        return Err(c.error_at(
            2,
            "robo::plot::format",
            "plots are written as SVG: the file name ends in `.svg`",
            "not .svg",
        ));
    }
    let svg = crate::plot::arm_svg(&r.robot, &q).map_err(|e| c.error(e_code(), e, ""))?;
    std::fs::write(&*file, svg)
        .map_err(|e| c.error_at(2, "robo::plot::write", format!("cannot write `{file}`: {e}"), "here"))?;
    Ok(Value::Str(file))
}

fn e_code() -> &'static str {
    "robo::plot"
}

/// The plotting builtins.
pub static BUILTINS: &[Builtin] = &[Builtin {
    name: "plot",
    family: "plots",
    forms: &[&[
        p("robot", PTy::Robot, "the robot"),
        p("q", PTy::Vector, "joint values"),
        p("file", PTy::Str, "the SVG file to write, relative to the current folder"),
    ]],
    returns: ret(Type::Str),
    summary: "Draws the arm at q as a stick figure with its joints and frames (x red, y green, z blue) into an SVG file: one x–y view with the velocity manipulability ellipse at the tool for planar arms, top and side views for spatial ones. Returns the file name.",
    example: "use \"robots/planar2\"; plot(planar2, [30deg, 45deg], \"target/doc-example-arm.svg\")",
    reference: "",
    func: plot_fn,
}];
