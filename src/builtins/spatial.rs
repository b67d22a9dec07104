//! Builtins for rotations, poses, Euler angles, axis–angle, quaternions and dual quaternions.

use std::rc::Rc;

use nalgebra::{IsometryMatrix3, Quaternion, Translation3, Vector3};

use super::args::dq_value;
use super::{opt, p, pd, ret, Builtin, Call, PTy, RET_ANY};
use crate::diag::Diag;
use crate::syntax::units::Dim;
use crate::value::{Type, Value};
use robo_engine::spatial::{axis_angle, dual_quaternion, euler, quaternion, rotation};

fn rot_value(r: nalgebra::Rotation3<f64>) -> Value {
    Value::Rotation(Rc::new(r))
}

fn pose_value(p: IsometryMatrix3<f64>) -> Value {
    Value::Pose(Rc::new(p))
}

fn quat_value(q: Quaternion<f64>) -> Value {
    Value::Quat(Rc::new(q))
}

fn elementary(c: &mut Call, f: fn(f64) -> nalgebra::Rotation3<f64>) -> Result<Value, Diag> {
    Ok(rot_value(f(c.num(0)?)))
}

fn rotx(c: &mut Call) -> Result<Value, Diag> {
    elementary(c, rotation::rot_x)
}
fn roty(c: &mut Call) -> Result<Value, Diag> {
    elementary(c, rotation::rot_y)
}
fn rotz(c: &mut Call) -> Result<Value, Diag> {
    elementary(c, rotation::rot_z)
}

fn trans(c: &mut Call) -> Result<Value, Diag> {
    let t = if c.form == 0 { Vector3::new(c.num(0)?, c.num(1)?, c.num(2)?) } else { c.vec3(0)? };
    Ok(pose_value(IsometryMatrix3::from_parts(Translation3::from(t), nalgebra::Rotation3::identity())))
}

fn pose(c: &mut Call) -> Result<Value, Diag> {
    match c.form {
        0 => Ok(pose_value(c.pose(0)?)),
        _ => {
            let r = c.rotation(0)?;
            let t = c.vec3(1)?;
            Ok(pose_value(IsometryMatrix3::from_parts(Translation3::from(t), r)))
        }
    }
}

fn rotation_fn(c: &mut Call) -> Result<Value, Diag> {
    match c.form {
        0 => match c.value(0)? {
            Value::Pose(p) => Ok(rot_value(p.rotation)),
            _ => Ok(rot_value(c.rotation(0)?)),
        },
        _ => {
            let axis = c.vec3(0)?;
            let angle = c.num(1)?;
            axis_angle::from_axis_angle(&axis, angle).map(rot_value).map_err(|_| {
                c.error_at(0, "robo::value::zero_axis", "the rotation axis is the zero vector", "zero axis")
            })
        }
    }
}

fn conv(c: &Call, i: usize) -> Result<euler::Convention, Diag> {
    let name = c.str(i)?;
    euler::Convention::parse(&name).ok_or_else(|| {
        let suggestion = crate::diag::did_you_mean(&name, euler::ALL.iter().copied());
        let help = match suggestion {
            Some(s) => format!("did you mean \"{s}\"? conventions: {}", euler::ALL.join(", ")),
            None => format!("conventions: {}", euler::ALL.join(", ")),
        };
        c.error_at(i, "robo::euler::convention", format!("unknown Euler convention \"{name}\""), "not a convention")
            .with_help(help)
    })
}

fn euler_fn(c: &mut Call) -> Result<Value, Diag> {
    if c.form == 0 {
        let cv = conv(c, 0)?;
        return Ok(rot_value(euler::to_rotation(cv, [c.num(1)?, c.num(2)?, c.num(3)?])));
    }
    let r = c.rotation(0)?;
    let cv = conv(c, 1)?;
    let sols = euler::from_rotation(&r, cv);
    if sols.gimbal_lock {
        let name = c.str(1)?;
        c.warn(
            "robo::euler::gimbal_lock",
            format!("gimbal lock: the first and third axes of \"{name}\" coincide, so only their sum (or difference) is determined"),
            "one solution is given, with the third angle set to 0",
        );
    }
    let items: Vec<Value> =
        sols.solutions.iter().map(|s| Value::vector(nalgebra::DVector::from_column_slice(s))).collect();
    Ok(Value::list(items))
}

fn rpy_fn(c: &mut Call) -> Result<Value, Diag> {
    if c.form == 0 {
        return Ok(rot_value(rotation::rpy(c.num(0)?, c.num(1)?, c.num(2)?)));
    }
    let r = c.rotation(0)?;
    // rpy(r, p, y) = Rz(y) Ry(p) Rx(r) = euler("zyx", y, p, r)
    let sols =
        euler::from_rotation(&r, euler::Convention::parse("zyx").unwrap_or(euler::Convention { axes: [2, 1, 0] }));
    if sols.gimbal_lock {
        c.warn(
            "robo::euler::gimbal_lock",
            "gimbal lock: pitch is ±90°, so roll and yaw are not determined apart",
            "yaw is set to 0",
        );
    }
    let s = sols.solutions[0];
    Ok(Value::vector(nalgebra::DVector::from_vec(vec![s[2], s[1], s[0]])))
}

fn axis_angle_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.rotation(0)?;
    let (axis, angle) = axis_angle::to_axis_angle(&r);
    Ok(Value::list(vec![Value::vec3(axis), Value::Angle(angle)]))
}

fn quat(c: &mut Call) -> Result<Value, Diag> {
    match c.form {
        0 => Ok(quat_value(Quaternion::new(c.num(0)?, c.num(1)?, c.num(2)?, c.num(3)?))),
        1 => {
            let axis = c.vec3(0)?;
            let angle = c.num(1)?;
            if axis.norm().is_nan() || axis.norm() <= 1e-12 {
                return Err(c.error_at(
                    0,
                    "robo::value::zero_axis",
                    "the rotation axis is the zero vector",
                    "zero axis",
                ));
            }
            let half = angle / 2.0;
            let u = axis.normalize();
            Ok(quat_value(Quaternion::new(half.cos(), u.x * half.sin(), u.y * half.sin(), u.z * half.sin())))
        }
        _ => match c.value(0)? {
            Value::Pose(p) => Ok(quat_value(quaternion::from_rotation(&p.rotation))),
            _ => Ok(quat_value(quaternion::from_rotation(&c.rotation(0)?))),
        },
    }
}

fn conj(c: &mut Call) -> Result<Value, Diag> {
    match c.value(0)? {
        Value::Quat(q) => Ok(quat_value(q.conjugate())),
        Value::DualQuat(d) => Ok(dq_value(dual_quaternion::conjugate(d))),
        v => Err(c.type_error(0, v)),
    }
}

fn normalize(c: &mut Call) -> Result<Value, Diag> {
    let v = c.value(0)?.clone();
    // scaled by the largest entry first, so that squaring neither overflows (1e308) nor underflows (1e-200)
    let entries: Vec<f64> = match &v {
        Value::Quat(q) => q.coords.iter().copied().collect(),
        Value::Vector(x) => x.iter().copied().collect(),
        _ => return Err(c.type_error(0, &v)),
    };
    let scale = entries.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
    if scale == 0.0 {
        return Err(c.error_at(0, "robo::value::zero", "cannot normalize a zero value", "norm 0"));
    }
    let n = entries.iter().map(|x| (x / scale).powi(2)).sum::<f64>().sqrt();
    Ok(match v {
        Value::Quat(q) => quat_value((*q / scale) / n),
        _ => Value::vector(nalgebra::DVector::from_iterator(entries.len(), entries.iter().map(|x| x / scale / n))),
    })
}

fn slerp(c: &mut Call) -> Result<Value, Diag> {
    let a = c.quat(0)?;
    let b = c.quat(1)?;
    c.unit_quat(0, &a)?;
    c.unit_quat(1, &b)?;
    let t = c.num(2)?;
    if !(-1e-12..=1.0 + 1e-12).contains(&t) {
        return Err(c.error_at(
            2,
            "robo::value::range",
            "slerp's `t` runs from 0 (the first) to 1 (the second)",
            "outside [0, 1]",
        ));
    }
    Ok(quat_value(quaternion::slerp(&a, &b, t)))
}

fn dualquat(c: &mut Call) -> Result<Value, Diag> {
    match c.form {
        0 => {
            let r = match c.value(0)? {
                Value::Quat(q) => {
                    c.unit_quat(0, q)?;
                    **q
                }
                _ => quaternion::from_rotation(&c.rotation(0)?),
            };
            let t = if c.has(1) { c.vec3(1)? } else { Vector3::zeros() };
            Ok(dq_value(dual_quaternion::from_rotation_translation(&r, &t)))
        }
        1 => {
            let p = c.pose(0)?;
            let r = quaternion::from_rotation(&p.rotation);
            Ok(dq_value(dual_quaternion::from_rotation_translation(&r, &p.translation.vector)))
        }
        _ => Ok(dq_value(nalgebra::DualQuaternion::from_real_and_dual(c.quat(0)?, c.quat(1)?))),
    }
}

/// Rotations from angles, angles from rotations: the angles print in degrees under `set angles deg`.
const RET_ANGLES: super::Returns = super::Returns { ty: None, angle: true, keeps_angle: false };

/// The spatial builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "rotx",
        family: "spatial",
        forms: &[&[pd("angle", PTy::Num, Dim::Angle, "rotation angle")]],
        returns: ret(Type::Rotation),
        summary: "Rotation about the x axis: Rx(θ) = [[1, 0, 0], [0, cos θ, −sin θ], [0, sin θ, cos θ]].",
        example: "rotx(30deg)",
        reference: "lecture 1, elementary rotations",
        func: rotx,
    },
    Builtin {
        name: "roty",
        family: "spatial",
        forms: &[&[pd("angle", PTy::Num, Dim::Angle, "rotation angle")]],
        returns: ret(Type::Rotation),
        summary: "Rotation about the y axis: Ry(θ) = [[cos θ, 0, sin θ], [0, 1, 0], [−sin θ, 0, cos θ]].",
        example: "roty(30deg)",
        reference: "lecture 1, elementary rotations",
        func: roty,
    },
    Builtin {
        name: "rotz",
        family: "spatial",
        forms: &[&[pd("angle", PTy::Num, Dim::Angle, "rotation angle")]],
        returns: ret(Type::Rotation),
        summary: "Rotation about the z axis: Rz(θ) = [[cos θ, −sin θ, 0], [sin θ, cos θ, 0], [0, 0, 1]].",
        example: "rotz(90deg)",
        reference: "lecture 1, elementary rotations",
        func: rotz,
    },
    Builtin {
        name: "trans",
        family: "spatial",
        forms: &[
            &[
                pd("x", PTy::Num, Dim::Length, "translation along x"),
                pd("y", PTy::Num, Dim::Length, "translation along y"),
                pd("z", PTy::Num, Dim::Length, "translation along z"),
            ],
            &[pd("p", PTy::Vec3, Dim::Length, "translation vector")],
        ],
        returns: ret(Type::Pose),
        summary: "A pure translation as a pose (R = I).",
        example: "trans(0.5, 0, 200mm)",
        reference: "lecture 1, homogeneous transforms",
        func: trans,
    },
    Builtin {
        name: "pose",
        family: "spatial",
        forms: &[
            &[p("T", PTy::Pose, "a 4×4 homogeneous matrix or a unit dual quaternion")],
            &[p("R", PTy::Rotation, "the rotation"), pd("p", PTy::Vec3, Dim::Length, "the translation")],
        ],
        returns: ret(Type::Pose),
        summary: "A pose (element of SE(3)) from a 4×4 matrix, checked to be homogeneous with a rotation block; from a rotation and a translation; or from a unit dual quaternion.",
        example: "pose([[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]])",
        reference: "lecture 1, SE(3)",
        func: pose,
    },
    Builtin {
        name: "rotation",
        family: "spatial",
        forms: &[
            &[p("R", PTy::Any, "a 3×3 rotation matrix, a unit quaternion, or a pose (its rotation)")],
            &[p("axis", PTy::Vec3, "rotation axis (normalised)"), pd("angle", PTy::Num, Dim::Angle, "rotation angle")],
        ],
        returns: ret(Type::Rotation),
        summary: "A rotation (element of SO(3)): from a matrix checked for RᵀR = I and det R = 1, from a quaternion, from a pose, or from an axis and an angle (Rodrigues).",
        example: "rotation(axis: [1, 1, 1], angle: 0.5)",
        reference: "lecture 1, SO(3); Rodrigues' formula",
        func: rotation_fn,
    },
    Builtin {
        name: "euler",
        family: "spatial",
        forms: &[
            &[
                p("conv", PTy::Str, "one of the 12 conventions, e.g. \"zxz\", \"zyz\", \"xyz\""),
                pd("a", PTy::Num, Dim::Angle, "first angle"),
                pd("b", PTy::Num, Dim::Angle, "second angle"),
                pd("c", PTy::Num, Dim::Angle, "third angle"),
            ],
            &[p("R", PTy::Rotation, "the rotation to decompose"), p("conv", PTy::Str, "the convention")],
        ],
        returns: RET_ANGLES,
        summary: "Euler angles about moving axes, applied left to right as written: euler(\"zxz\", a, b, c) = Rz(a)·Rx(b)·Rz(c). euler(R, conv) goes back and returns both solutions as a list of angle vectors (one, with a warning, at gimbal lock).",
        example: "euler(euler(\"zxz\", 30deg, 45deg, 60deg), \"zxz\")",
        reference: "lecture 1, Eulerwinkel",
        func: euler_fn,
    },
    Builtin {
        name: "rpy",
        family: "spatial",
        forms: &[
            &[
                pd("roll", PTy::Num, Dim::Angle, "about the fixed x axis, applied first"),
                pd("pitch", PTy::Num, Dim::Angle, "about the fixed y axis"),
                pd("yaw", PTy::Num, Dim::Angle, "about the fixed z axis, applied last"),
            ],
            &[p("R", PTy::Rotation, "the rotation to decompose")],
        ],
        returns: RET_ANGLES,
        summary: "Roll–pitch–yaw about fixed axes x, then y, then z: rpy(r, p, y) = Rz(y)·Ry(p)·Rx(r). rpy(R) returns [roll, pitch, yaw] with pitch in [−90°, 90°].",
        example: "rpy(10deg, 20deg, 30deg)",
        reference: "lecture 1, Roll-Pitch-Yaw",
        func: rpy_fn,
    },
    Builtin {
        name: "axis_angle",
        family: "spatial",
        forms: &[&[p("R", PTy::Rotation, "a rotation, rotation matrix or unit quaternion")]],
        returns: ret(Type::List),
        summary: "The unit axis and the angle in [0, π] of a rotation, as the list [axis, angle]; the inverse of rotation(axis:, angle:).",
        example: "axis_angle(rotx(30deg))",
        reference: "lecture 1, axis–angle",
        func: axis_angle_fn,
    },
    Builtin {
        name: "quat",
        family: "spatial",
        forms: &[
            &[
                p("w", PTy::Num, "scalar part"),
                p("x", PTy::Num, "i part"),
                p("y", PTy::Num, "j part"),
                p("z", PTy::Num, "k part"),
            ],
            &[p("axis", PTy::Vec3, "rotation axis (normalised)"), pd("angle", PTy::Num, Dim::Angle, "rotation angle")],
            &[p("R", PTy::Any, "a rotation, a rotation matrix or a pose")],
        ],
        returns: ret(Type::Quat),
        summary: "A quaternion (w, x, y, z): from its four parts, from an axis and angle (cos θ/2, sin θ/2·u), or from a rotation (with w ≥ 0).",
        example: "quat(axis: [0, 0, 1], angle: 90deg)",
        reference: "lecture 1, Quaternionen",
        func: quat,
    },
    Builtin {
        name: "conj",
        family: "spatial",
        forms: &[&[p("q", PTy::Any, "a quaternion or a dual quaternion")]],
        returns: RET_ANY,
        summary: "The conjugate: (w, −x, −y, −z) for a quaternion; both parts conjugated for a dual quaternion (its inverse when unit).",
        example: "conj(quat(1, 2, 3, 4))",
        reference: "lecture 1, Quaternionen",
        func: conj,
    },
    Builtin {
        name: "normalize",
        family: "spatial",
        forms: &[&[p("x", PTy::Any, "a quaternion or a vector")]],
        returns: RET_ANY,
        summary: "The quaternion or vector divided by its norm.",
        example: "normalize(quat(1, 1, 0, 0))",
        reference: "",
        func: normalize,
    },
    Builtin {
        name: "slerp",
        family: "spatial",
        forms: &[&[p("a", PTy::Quat, "start (t = 0), unit"), p("b", PTy::Quat, "end (t = 1), unit"), p("t", PTy::Num, "fraction in [0, 1]")]],
        returns: ret(Type::Quat),
        summary: "Spherical linear interpolation at constant angular speed; always along the shorter arc (b is negated when a·b < 0, as q and −q are the same rotation).",
        example: "slerp(quat(axis: [0, 0, 1], angle: 90deg), quat(1, 0, 0, 0), 0.25)",
        reference: "lecture 1, SLERP Interpolation",
        func: slerp,
    },
    Builtin {
        name: "dualquat",
        family: "spatial",
        forms: &[
            &[p("rotation", PTy::Rotation, "a unit quaternion or rotation"), opt("translation", PTy::Vec3, "translation (default 0)")],
            &[p("T", PTy::Pose, "a pose")],
            &[p("real", PTy::Quat, "real part"), p("dual", PTy::Quat, "dual part")],
        ],
        returns: ret(Type::DualQuat),
        summary: "A dual quaternion σ = r + ε·½·t·r for the rotation r followed by the translation t; from a pose; or from its real and dual parts.",
        example: "dualquat(rotation: quat(axis: [0, 0, 1], angle: 90deg), translation: [1, 2, 3])",
        reference: "lecture 1, Duale Quaternionen",
        func: dualquat,
    },
];
