//! Builtins for collision: `collides`, `distance` and `closest` of a robot among the obstacles of a world.

use super::{p, ret, Builtin, Call, PTy};
use crate::diag::Diag;
use crate::value::{Type, Value};
use robo_engine::collision::{self, CollisionError, Nearest};

/// The closest link and obstacle at the configuration of argument 2, or `None` in an empty world.
fn nearest(c: &Call) -> Result<Option<Nearest>, Diag> {
    let r = c.robot(0)?;
    let w = c.world(1)?;
    let q = c.joints(2, &r)?;
    let radius = r.collision_radius.unwrap_or(0.0);
    let found = collision::nearest(&r.robot, radius, &w.world, &q).map_err(|e| match e {
        CollisionError::Size { expected } => {
            c.error_at(2, "robo::value::size", format!("one joint value per joint ({expected})"), "wrong length")
        }
        CollisionError::Mesh { link } => c
            .error_at(
                0,
                "robo::collision::mesh",
                format!("link {link} of `{}` has a collision mesh that could not be read", r.robot.name),
                "an unread mesh",
            )
            .with_help(
                "`urdf` warned which file it could not read; put the mesh where the URDF names it (STL or COLLADA)",
            ),
    })?;
    Ok(found)
}

fn collides_fn(c: &mut Call) -> Result<Value, Diag> {
    let found = nearest(c)?;
    Ok(Value::Bool(found.is_some_and(|n| n.distance <= 0.0)))
}

fn distance_fn(c: &mut Call) -> Result<Value, Diag> {
    let found = nearest(c)?;
    found.map(|n| Value::Num(n.distance)).ok_or_else(|| {
        c.error_at(1, "robo::collision::empty", "the world has no obstacles, so no clearance", "an empty world")
    })
}

fn closest_fn(c: &mut Call) -> Result<Value, Diag> {
    let found = nearest(c)?;
    let n = found.ok_or_else(|| {
        c.error_at(1, "robo::collision::empty", "the world has no obstacles, so nothing is closest", "an empty world")
    })?;
    Ok(Value::list(vec![
        Value::Num(n.link as f64),
        Value::Num((n.obstacle + 1) as f64),
        Value::vec3(n.on_robot),
        Value::vec3(n.on_obstacle),
        Value::Num(n.distance),
    ]))
}

const ROBOT: super::Param =
    p("robot", PTy::Robot, "the robot (link capsules of its `collision radius`, or its URDF collision shapes)");
const WORLD: super::Param = p("world", PTy::World, "the obstacles");
const Q: super::Param = p("q", PTy::Vector, "joint values");

/// The collision builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "collides",
        family: "collision",
        forms: &[&[ROBOT, WORLD, Q]],
        returns: ret(Type::Bool),
        summary: "Whether the robot at q touches or penetrates an obstacle of the world (a clearance ≤ 0: touching counts).",
        example: "use \"robots/planar2\"; world w { sphere radius: 0.2 at: trans(1.5, 0, 0) }; collides(planar2, w, [0, 0])",
        reference: "lecture 7, Kollisionserkennung",
        func: collides_fn,
    },
    Builtin {
        name: "distance",
        family: "collision",
        forms: &[&[ROBOT, WORLD, Q]],
        returns: ret(Type::Num),
        summary: "The clearance between the robot at q and the nearest obstacle (m): positive apart, 0 touching, negative the depth of a penetration.",
        example: "use \"robots/planar2\"; world w { sphere radius: 0.2 at: trans(1.5, 1, 0) }; distance(planar2, w, [0, 0])",
        reference: "lecture 7, Abstandsberechnung",
        func: distance_fn,
    },
    Builtin {
        name: "closest",
        family: "collision",
        forms: &[&[ROBOT, WORLD, Q]],
        returns: ret(Type::List),
        summary: "The closest pair at q as a list: the link (1..n, 0 the base), the obstacle (1.., in the world's order), the point on the robot, the point on the obstacle, and the clearance.",
        example: "use \"robots/planar2\"; world w { box size: [0.2, 0.2, 0.2] at: trans(1, 0.5, 0) }; closest(planar2, w, [0, 0])",
        reference: "lecture 7, Abstandsberechnung",
        func: closest_fn,
    },
];
