//! The world block: `world NAME { box size: [x, y, z] at: POSE; sphere radius: r at: POSE; … }`, checked
//! statically (which solids, which settings) and built into a world value when it runs. The checker and the
//! builder read the same table of solids.

use std::rc::Rc;

use nalgebra::Vector3;

use crate::diag::{did_you_mean, Diag};
use crate::robots::Cells;
use crate::syntax::{WorldDef, WorldItem};
use crate::value::{format_number, Value, WorldValue};
use robo_engine::collision::{Obstacle, Solid, World};
use robo_engine::model::Iso;

/// The solids a world holds and their settings: (name, required, what each is).
pub const SOLIDS: &[(&str, &[&str])] = &[
    ("box", &["size"]),
    ("sphere", &["radius"]),
    ("cylinder", &["radius", "height"]),
    ("capsule", &["radius", "height"]),
    ("mesh", &[]),
];

/// Every setting a solid may have besides its required ones (`scale` only a mesh).
const OPTIONAL: &[&str] = &["at", "scale"];

fn settings_help(kind: &str) -> String {
    match kind {
        "box" => "a box takes `size: [x, y, z]` (full side lengths) and `at: POSE`".into(),
        "sphere" => "a sphere takes `radius: r` and `at: POSE`".into(),
        "cylinder" => "a cylinder (along its z axis) takes `radius: r`, `height: h` and `at: POSE`".into(),
        "mesh" => "a mesh takes its STL file, `at: POSE` and `scale:` (a number or [x, y, z]; default 1): `mesh \"part.stl\" at: trans(1, 0, 0)`; it counts as its convex hull".into(),
        _ => "a capsule (a segment along z, thickened) takes `radius: r`, `height: h` and `at: POSE`".into(),
    }
}

/// The static problems of one obstacle: an unknown solid, an unknown, repeated or missing setting.
pub fn check_item(item: &WorldItem) -> Vec<Diag> {
    let kind = &*item.kind.name;
    let mut out = Vec::new();
    if kind == "mesh" {
        match &item.file {
            None => out.push(
                Diag::error(
                    "robo::world::missing",
                    "a mesh needs its file: `mesh \"part.stl\" at: …`",
                    item.span,
                    "no file",
                )
                .with_help(settings_help(kind)),
            ),
            Some((f, span)) if !f.to_ascii_lowercase().ends_with(".stl") => out.push(
                Diag::error("robo::world::mesh", format!("`{f}` is not an STL file"), *span, "not .stl")
                    .with_help("mesh obstacles are read from STL files (binary or ASCII)"),
            ),
            _ => {}
        }
    }
    let Some((_, required)) = SOLIDS.iter().find(|(n, _)| *n == kind) else {
        let names = SOLIDS.iter().map(|(n, _)| *n);
        let mut d = Diag::error("robo::world::solid", format!("unknown solid `{kind}`"), item.kind.span, "not a solid");
        d.help = Some(match did_you_mean(kind, names) {
            Some(s) => format!("did you mean `{s}`?"),
            None => "a world holds box, sphere, cylinder and capsule".into(),
        });
        out.push(d);
        return out;
    };
    if let (Some((_, span)), false) = (&item.file, kind == "mesh") {
        out.push(Diag::error("robo::world::setting", format!("a {kind} takes no file name"), *span, "not expected"));
    }
    let mut seen: Vec<&str> = Vec::new();
    for (key, _) in &item.args {
        let k = &*key.name;
        if !required.contains(&k) && (!OPTIONAL.contains(&k) || (k == "scale" && kind != "mesh")) {
            let known = required.iter().chain(OPTIONAL).copied();
            let mut d = Diag::error(
                "robo::world::setting",
                format!("a {kind} has no setting `{k}`"),
                key.span,
                "unknown setting",
            );
            d.help = Some(match did_you_mean(k, known) {
                Some(s) => format!("did you mean `{s}:`? {}", settings_help(kind)),
                None => settings_help(kind),
            });
            out.push(d);
        } else if seen.contains(&k) {
            out.push(Diag::error("robo::world::setting", format!("`{k}` is given twice"), key.span, "again"));
        }
        seen.push(k);
    }
    for r in *required {
        if !seen.contains(r) {
            out.push(
                Diag::error("robo::world::missing", format!("this {kind} needs `{r}:`"), item.span, format!("no {r}"))
                    .with_help(settings_help(kind)),
            );
        }
    }
    out
}

/// Builds the world value of a definition (checked already): each setting evaluated and validated.
pub fn build<C: Cells>(cx: &mut C, def: &WorldDef) -> Result<WorldValue, C::Stop> {
    let mut obstacles = Vec::with_capacity(def.items.len());
    for item in &def.items {
        let kind = &*item.kind.name;
        let mut size: Option<Vector3<f64>> = None;
        let (mut radius, mut height, mut at) = (None, None, Iso::identity());
        let mut scale = Vector3::repeat(1.0);
        for (key, e) in &item.args {
            let v = cx.eval(e)?;
            let positive = |x: f64, what: &str| -> Result<f64, Diag> {
                if x > 0.0 && x.is_finite() {
                    Ok(x)
                } else {
                    Err(Diag::error(
                        "robo::world::size",
                        format!("a {what} is a length > 0, found {}", format_number(x)),
                        e.span,
                        "not > 0",
                    ))
                }
            };
            match (&*key.name, v) {
                ("size", Value::Vector(s)) if s.len() == 3 => {
                    for x in s.iter() {
                        positive(*x, "side length")?;
                    }
                    size = Some(Vector3::new(s[0], s[1], s[2]));
                }
                ("radius", Value::Num(x)) => radius = Some(positive(x, "radius")?),
                ("height", Value::Num(x)) => height = Some(positive(x, "height")?),
                ("at", Value::Pose(p)) => at = *p,
                ("scale", Value::Num(x)) => scale = Vector3::repeat(positive(x, "scale")?),
                ("scale", Value::Vector(v)) if v.len() == 3 => {
                    for x in v.iter() {
                        positive(*x, "scale")?;
                    }
                    scale = Vector3::new(v[0], v[1], v[2]);
                }
                (k, other) => {
                    let wanted = match k {
                        "size" => "a vector [x, y, z] of side lengths",
                        "at" => "a pose, e.g. trans(1, 0, 0.5)",
                        "scale" => "a number or a vector [x, y, z] of scale factors",
                        _ => "a length",
                    };
                    return Err(Diag::error(
                        "robo::type::argument",
                        format!("`{k}:` of a {kind} is {wanted}, found {}", other.ty().phrase()),
                        e.span,
                        format!("this is {}", other.ty().phrase()),
                    )
                    .into());
                }
            }
        }
        let solid = match (kind, size, radius, height) {
            ("box", Some(size), _, _) => Solid::Box { size },
            ("sphere", _, Some(radius), _) => Solid::Sphere { radius },
            ("cylinder", _, Some(radius), Some(height)) => Solid::Cylinder { radius, height },
            ("capsule", _, Some(radius), Some(height)) => Solid::Capsule { radius, height },
            ("mesh", ..) => mesh(cx, item, &scale)?,
            // the checker reports unknown solids and missing settings before anything runs
            _ => {
                return Err(Diag::error("robo::world::missing", format!("this {kind} is incomplete"), item.span, "")
                    .with_help(settings_help(kind))
                    .into())
            }
        };
        obstacles.push(Obstacle { solid, pose: at });
    }
    Ok(WorldValue { name: def.name.name.to_string(), world: World { obstacles } })
}

/// Why a mesh file gives no hull, in words after its name.
#[derive(Debug)]
pub enum MeshError {
    /// Neither STL nor COLLADA.
    Format,
    /// The parser refused it.
    Unreadable(String),
    /// A vertex is NaN or infinite.
    NotFinite,
    /// Its vertices span no volume.
    Flat(usize),
}

impl std::fmt::Display for MeshError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            MeshError::Format => write!(f, "is neither STL nor COLLADA (.dae)"),
            MeshError::Unreadable(e) => write!(f, "is not readable: {e}"),
            MeshError::NotFinite => write!(f, "has vertices that are not finite"),
            MeshError::Flat(n) => write!(f, "has no volume ({n} vertices, all on one plane or fewer than four)"),
        }
    }
}

/// The convex hull of a mesh file's vertices, scaled per axis: what a mesh obstacle and a URDF collision
/// mesh count as. `name` picks the format by its extension (`.stl`, `.dae`).
pub fn mesh_hull(name: &str, data: &[u8], scale: &Vector3<f64>) -> Result<Vec<Vector3<f64>>, MeshError> {
    let lower = name.to_ascii_lowercase();
    let scene = if lower.ends_with(".stl") {
        mesh_loader::stl::from_slice(data)
    } else if lower.ends_with(".dae") {
        mesh_loader::collada::from_slice(data)
    } else {
        return Err(MeshError::Format);
    }
    .map_err(|e| MeshError::Unreadable(e.to_string()))?;
    let points: Vec<Vector3<f64>> = scene
        .meshes
        .iter()
        .flat_map(|m| m.vertices.iter())
        .map(|v| Vector3::new(v[0] as f64 * scale.x, v[1] as f64 * scale.y, v[2] as f64 * scale.z))
        .collect();
    if points.iter().any(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(MeshError::NotFinite);
    }
    robo_engine::collision::hull_points(&points).ok_or(MeshError::Flat(points.len()))
}

/// A mesh obstacle: the STL file's vertices, scaled, as their convex hull.
fn mesh<C: Cells>(cx: &mut C, item: &WorldItem, scale: &Vector3<f64>) -> Result<Solid, C::Stop> {
    let Some((file, span)) = &item.file else {
        return Err(Diag::error("robo::world::missing", "a mesh needs its file", item.span, "no file").into());
    };
    let data = cx.read_bytes(file, *span)?;
    let points = mesh_hull(file, &data, scale).map_err(|e| {
        let label = if matches!(e, MeshError::Flat(_)) { "flat" } else { "here" };
        let d = Diag::error("robo::world::mesh", format!("the mesh `{file}` {e}"), *span, label);
        match e {
            MeshError::Flat(_) => {
                d.with_help("a mesh obstacle counts as its convex hull, which needs points off one plane")
            }
            _ => d,
        }
    })?;
    Ok(Solid::Hull { points })
}

/// A world as a value.
pub fn value(w: WorldValue) -> Value {
    Value::World(Rc::new(w))
}
