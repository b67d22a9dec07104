//! The world value: obstacles for collision checks and planning, with a name for messages and printing.

use super::{format_number, Value};
use robo_engine::collision::{Solid, World};

/// A world as the script sees it.
#[derive(Debug)]
pub struct WorldValue {
    /// Its name in the script.
    pub name: String,
    /// The obstacles.
    pub world: World,
}

/// The fields of a world.
pub const WORLD_FIELDS: &[&str] = &["name", "n"];

impl WorldValue {
    /// One line per obstacle.
    pub fn describe(&self) -> String {
        let n = self.world.obstacles.len();
        let mut out = format!("world {}: {n} obstacle{}", self.name, if n == 1 { "" } else { "s" });
        for o in &self.world.obstacles {
            let p = o.pose.translation.vector;
            let what = match &o.solid {
                Solid::Box { size } => {
                    format!("box {} × {} × {}", format_number(size.x), format_number(size.y), format_number(size.z))
                }
                Solid::Sphere { radius } => format!("sphere of radius {}", format_number(*radius)),
                Solid::Cylinder { radius, height } => {
                    format!("cylinder of radius {}, height {}", format_number(*radius), format_number(*height))
                }
                Solid::Capsule { radius, height } => {
                    format!("capsule of radius {}, height {}", format_number(*radius), format_number(*height))
                }
                Solid::Hull { points } => format!("mesh (its convex hull, {} vertices)", points.len()),
            };
            out.push_str(&format!(
                "\n  {what} at [{}, {}, {}]",
                format_number(p.x),
                format_number(p.y),
                format_number(p.z)
            ));
        }
        out
    }

    /// A field as a value.
    pub fn field(&self, name: &str) -> Option<Value> {
        Some(match name {
            "name" => Value::Str(self.name.as_str().into()),
            "n" => Value::Num(self.world.obstacles.len() as f64),
            _ => return None,
        })
    }
}
