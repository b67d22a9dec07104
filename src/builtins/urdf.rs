//! The `urdf` builtin: reads a URDF file (relative to the script) into a robot value.

use std::path::{Path, PathBuf};
use std::rc::Rc;

use nalgebra::DVector;

use super::{opt, p, ret, Builtin, Call, PTy};
use crate::diag::{did_you_mean, Diag};
use crate::value::RobotValue;
use crate::value::{Type, Value};
use robo_engine::model::urdf::{self, UrdfError};

/// Resolves `package://pkg/rest` against the folders in `ROBO_PACKAGE_PATH` and the URDF's own folder and
/// its ancestors (no ROS needed); other names are taken relative to the URDF's folder.
pub fn resolve_package(name: &str, urdf_dir: &Path) -> String {
    let Some(rest) = name.strip_prefix("package://") else {
        if name.starts_with("file://") {
            return name.trim_start_matches("file://").to_string();
        }
        return urdf_dir.join(name).display().to_string();
    };
    let (pkg, tail) = rest.split_once('/').unwrap_or((rest, ""));
    let mut search: Vec<PathBuf> =
        std::env::var_os("ROBO_PACKAGE_PATH").map(|v| std::env::split_paths(&v).collect()).unwrap_or_default();
    search.extend(urdf_dir.ancestors().map(Path::to_path_buf));
    for dir in search {
        for candidate in [
            dir.join(pkg).join(tail),
            if dir.file_name().is_some_and(|n| n == pkg) { dir.join(tail) } else { PathBuf::new() },
        ] {
            if !candidate.as_os_str().is_empty() && candidate.exists() {
                return candidate.display().to_string();
            }
        }
    }
    name.to_string()
}

/// The collision meshes of a URDF robot read (STL or COLLADA, through the capability boundary) and turned
/// into their convex hulls; a mesh that cannot be read stays a file name, with a warning (the robot still
/// serves kinematics and dynamics; collision checks then refuse it).
fn read_meshes(c: &mut Call, mut robot: robo_engine::model::Robot) -> robo_engine::model::Robot {
    use robo_engine::model::link::Shape;
    let mut links = robot.links().to_vec();
    let mut changed = false;
    for link in &mut links {
        for col in &mut link.collision {
            let Shape::Mesh { path, scale } = &col.shape else { continue };
            match mesh_hull(c, path, scale) {
                Ok(points) => {
                    col.shape = Shape::Hull { points };
                    changed = true;
                }
                Err(why) => c.warn(
                    "robo::urdf::mesh",
                    format!(
                        "the collision mesh `{}` of link `{}` {why}",
                        Path::new(path).file_name().map_or(path.clone(), |n| n.to_string_lossy().into_owned()),
                        link.name
                    ),
                    "collision checks with this robot are refused; put the mesh file where the URDF names it",
                ),
            }
        }
    }
    if changed {
        robot = robot.with_links(links);
    }
    robot
}

/// The convex hull's vertices of a mesh file, scaled; why not, as words after the file name.
fn mesh_hull(c: &Call, path: &str, scale: &nalgebra::Vector3<f64>) -> Result<Vec<nalgebra::Vector3<f64>>, String> {
    let (_, data) =
        c.caps.read_bytes(path, c.dir.as_deref()).map_err(|e| format!("cannot be read ({})", e.reason()))?;
    crate::world::mesh_hull(path, &data, scale).map_err(|e| e.to_string())
}

fn urdf_fn(c: &mut Call) -> Result<Value, Diag> {
    let file = c.str(0)?;
    // a stdlib URDF (`robots/ur5.urdf`) when no file of that name is next to the script
    let near = c.caps.read_path(&file, c.dir.as_deref()).map_err(|e| e.diag(c.arg_span(0), &file))?;
    let (path, text) = match crate::stdlib::data(&file) {
        Some(text) if !near.exists() => (PathBuf::from(format!("stdlib/{file}")), text.to_string()),
        _ => c.read_text(0, "robo::urdf::read")?,
    };
    let model = urdf_rs::read_from_string(&text)
        .map_err(|e| c.error_at(0, "robo::urdf::parse", format!("`{file}` is not valid URDF: {e}"), "invalid URDF"))?;
    let tip = if c.has(1) { Some(c.str(1)?.to_string()) } else { None };
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let robot = urdf::robot_from_urdf(&model, tip.as_deref(), &|n| resolve_package(n, &dir)).map_err(|e| match e {
        // every link has a child: the joints form a cycle
        UrdfError::SeveralLeaves { leaves } if leaves.is_empty() => c
            .error_at(0, "robo::urdf::leaves", format!("`{file}` has no leaf link: its joints form a cycle"), "no tip")
            .with_help("a serial chain ends in a link that is no joint's parent; check the <parent> and <child> links"),
        UrdfError::SeveralLeaves { leaves } => c
            .error_at(
                0,
                "robo::urdf::leaves",
                format!("the URDF branches: it has {} leaf links", leaves.len()),
                "several tips",
            )
            .with_help(format!(
                "choose the tip link, e.g. urdf(\"{file}\", tip: \"{}\"); the leaves are {}",
                leaves[0],
                leaves.join(", ")
            )),
        UrdfError::UnknownTip { tip, links } => {
            let mut d = c.error_at(1, "robo::urdf::tip", format!("the URDF has no link `{tip}`"), "no such link");
            d.help = Some(match did_you_mean(&tip, links.iter().map(|s| s.as_str())) {
                Some(s) => format!("did you mean \"{s}\"?"),
                None => format!("the links are {}", links.join(", ")),
            });
            d
        }
        UrdfError::Root { roots } => c.error_at(
            0,
            "robo::urdf::root",
            if roots.is_empty() {
                "the URDF's joints form a loop: no root link".to_string()
            } else {
                format!("the URDF has {} root links: {}", roots.len(), roots.join(", "))
            },
            "not one tree",
        ),
        UrdfError::JointType { joint, kind } => c
            .error_at(
                0,
                "robo::urdf::joint_type",
                format!("joint `{joint}` is {kind}: robo models revolute, continuous, prismatic and fixed joints"),
                "unsupported joint",
            )
            .with_help("replace it by a chain of revolute/prismatic joints"),
        UrdfError::ZeroAxis { joint } => {
            c.error_at(0, "robo::urdf::axis", format!("joint `{joint}` has an axis of length 0"), "bad axis")
        }
        UrdfError::UnknownLink { joint, link } => c.error_at(
            0,
            "robo::urdf::link",
            format!("joint `{joint}` names the link `{link}`, which does not exist"),
            "unknown link",
        ),
        UrdfError::NoJoints => {
            c.error_at(0, "robo::urdf::no_joints", "the chain to the tip has no movable joint", "no joints")
        }
        UrdfError::Cycle { link } => c
            .error_at(
                0,
                "robo::urdf::cycle",
                format!("the joints of `{file}` form a cycle through link `{link}`"),
                "a cycle",
            )
            .with_help("each link has at most one parent joint, and following the parents ends at the root"),
        UrdfError::NotFinite { joint } => c.error_at(
            0,
            "robo::urdf::not_finite",
            format!("joint `{joint}` has an origin or axis that is not a finite number (inf or nan)"),
            "not finite",
        ),
    })?;
    let robot = read_meshes(c, robot);
    let n = robot.n();
    Ok(Value::Robot(Rc::new(RobotValue {
        robot,
        title: None,
        dh: None,
        configs: vec![("qz".into(), DVector::zeros(n))],
        collision_radius: None,
        symbolic: None,
    })))
}

/// The URDF builtins.
pub static BUILTINS: &[Builtin] = &[Builtin {
    name: "urdf",
    family: "kinematics",
    forms: &[&[
        p("file", PTy::Str, "the URDF file, relative to the script's folder"),
        opt("tip", PTy::Str, "the link the chain ends at (default: the only leaf link)"),
    ]],
    returns: ret(Type::Robot),
    summary: "A robot from a URDF file: revolute, continuous, prismatic and fixed joints, origins (xyz/rpy), axes, limits, inertials and collision shapes, as the serial chain from the root link to the tip (fixed joints included, so a tool frame counts). `package://` paths resolve against ROBO_PACKAGE_PATH and the file's folders, without ROS.",
    example: "let arm = urdf(\"robots/ur5.urdf\"); fk(arm, arm.qz)",
    reference: "ROS URDF specification",
    func: urdf_fn,
}];
