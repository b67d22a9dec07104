//! The map block: `map NAME { size [w, h]; polygon [[x, y], …]; circle center: [x, y] radius: r }`, a 2-D
//! world for a point or disc robot. Checked statically (which shapes, which settings) and built into a map
//! value when it runs; the checker and the builder read the same table.

use std::rc::Rc;

use crate::diag::{did_you_mean, Diag};
use crate::robots::Cells;
use crate::syntax::{Span, WorldDef, WorldItem};
use crate::value::{format_number, MapValue, Value};
use robo_engine::map::{Map, Shape, P2};

/// The items of a map: (name, takes a value of its own, its settings).
pub const ITEMS: &[(&str, bool, &[&str])] =
    &[("size", true, &[]), ("polygon", true, &[]), ("circle", false, &["center", "radius"])];

fn item_help(kind: &str) -> &'static str {
    match kind {
        "size" => "`size [w, h]`: the map is the rectangle [0, w] × [0, h]",
        "polygon" => "`polygon [[x1, y1], [x2, y2], [x3, y3], …]`: three corners or more, in order",
        _ => "`circle center: [x, y] radius: r`",
    }
}

/// The static problems of one item: an unknown shape, a missing or unexpected value, setting.
pub fn check_item(item: &WorldItem) -> Vec<Diag> {
    let kind = &*item.kind.name;
    let mut out = Vec::new();
    let Some((_, takes_value, settings)) = ITEMS.iter().find(|(n, ..)| *n == kind) else {
        let mut d = Diag::error("robo::map::item", format!("a map has no `{kind}`"), item.kind.span, "not a map item");
        d.help = Some(match did_you_mean(kind, ITEMS.iter().map(|(n, ..)| *n)) {
            Some(s) => format!("did you mean `{s}`? {}", item_help(s)),
            None => "a map holds `size [w, h]`, `polygon [[x, y], …]` and `circle center: [x, y] radius: r`".into(),
        });
        out.push(d);
        return out;
    };
    match (&item.value, takes_value) {
        (None, true) => out.push(
            Diag::error("robo::map::item", format!("`{kind}` needs its value"), item.span, "no value")
                .with_help(item_help(kind)),
        ),
        (Some(v), false) => out.push(
            Diag::error("robo::map::item", format!("a {kind} takes its settings by name"), v.span, "not expected")
                .with_help(item_help(kind)),
        ),
        _ => {}
    }
    let mut seen: Vec<&str> = Vec::new();
    for (key, _) in &item.args {
        let k = &*key.name;
        if !settings.contains(&k) {
            let mut d =
                Diag::error("robo::map::item", format!("`{kind}` has no setting `{k}`"), key.span, "unknown setting");
            d.help = Some(match did_you_mean(k, settings.iter().copied()) {
                Some(s) => format!("did you mean `{s}:`? {}", item_help(kind)),
                None => item_help(kind).into(),
            });
            out.push(d);
        } else if seen.contains(&k) {
            out.push(Diag::error("robo::map::item", format!("`{k}` is given twice"), key.span, "again"));
        }
        seen.push(k);
    }
    for s in *settings {
        if !seen.contains(s) {
            out.push(
                Diag::error("robo::map::item", format!("this {kind} needs `{s}:`"), item.span, format!("no {s}"))
                    .with_help(item_help(kind)),
            );
        }
    }
    out
}

/// The static problems of the whole map: no size, or two.
pub fn check_def(def: &WorldDef) -> Vec<Diag> {
    let sizes: Vec<&WorldItem> = def.items.iter().filter(|i| &*i.kind.name == "size").collect();
    match sizes.as_slice() {
        [] => vec![Diag::error(
            "robo::map::item",
            format!("the map `{}` has no size", def.name.name),
            def.name.span,
            "no `size`",
        )
        .with_help("give it one: `size [10, 10]` makes the map the rectangle [0, 10] × [0, 10]")],
        [_] => Vec::new(),
        [_, again, ..] => vec![Diag::error("robo::map::item", "the map's size is given twice", again.span, "again")],
    }
}

fn shape_error(message: impl Into<String>, span: Span, label: &str, help: &str) -> Diag {
    Diag::error("robo::map::shape", message, span, label).with_help(help)
}

/// A point [x, y] of a value (a 2-vector).
fn point(v: &Value, span: Span, what: &str) -> Result<P2, Diag> {
    match v {
        Value::Vector(p) if p.len() == 2 && p.iter().all(|x| x.is_finite()) => Ok(P2::new(p[0], p[1])),
        other => Err(Diag::error(
            "robo::type::argument",
            format!("{what} is a point [x, y], found {}", other.ty().phrase()),
            span,
            format!("this is {}", other.ty().phrase()),
        )),
    }
}

/// The corners of a polygon: a list of points or a matrix of one point per row.
fn corners(v: &Value, span: Span) -> Result<Vec<P2>, Diag> {
    let pts: Vec<P2> = match v {
        Value::Matrix(m) if m.ncols() == 2 => (0..m.nrows()).map(|i| P2::new(m[(i, 0)], m[(i, 1)])).collect(),
        Value::List(items) => items.iter().map(|p| point(p, span, "a corner")).collect::<Result<_, _>>()?,
        other => {
            return Err(Diag::error(
                "robo::type::argument",
                format!("a polygon is a list of corners [[x, y], …], found {}", other.ty().phrase()),
                span,
                format!("this is {}", other.ty().phrase()),
            ))
        }
    };
    let help = "write the corners in order around the polygon: `polygon [[2, 2], [4, 2], [4, 6], [2, 6]]`";
    if pts.len() < 3 {
        return Err(shape_error(
            format!("a polygon needs three corners or more, found {}", pts.len()),
            span,
            "too few corners",
            help,
        ));
    }
    if pts.iter().any(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(shape_error("a polygon's corners must be finite numbers", span, "not finite", help));
    }
    let n = pts.len();
    if let Some(k) = (0..n).find(|&k| pts[k] == pts[(k + 1) % n]) {
        return Err(shape_error(
            format!("corner {} of this polygon repeats corner {}", (k + 1) % n + 1, k + 1),
            span,
            "a corner twice",
            help,
        ));
    }
    for i in 0..n {
        for j in i + 1..n {
            // sides that share a corner meet there; any other meeting is a crossing
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            let d = robo_engine::map::segment_segment_distance(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n]);
            if d == 0.0 {
                return Err(shape_error(
                    format!("this polygon crosses itself: side {} meets side {}", i + 1, j + 1),
                    span,
                    "crosses itself",
                    "a polygon's corners go once around it; split a shape that crosses itself into two polygons",
                ));
            }
        }
    }
    if robo_engine::map::signed_area(&pts).abs() <= 1e-12 * pts.iter().map(|p| p.norm_squared()).fold(1.0, f64::max) {
        return Err(shape_error("this polygon has no area: its corners lie on one line", span, "no area", help));
    }
    Ok(pts)
}

/// Builds the map value of a definition (checked already): each value evaluated and validated.
pub fn build<C: Cells>(cx: &mut C, def: &WorldDef) -> Result<MapValue, C::Stop> {
    let mut size = None;
    let mut obstacles = Vec::new();
    for item in &def.items {
        let kind = &*item.kind.name;
        match (kind, &item.value) {
            ("size", Some(e)) => {
                let v = cx.eval(e)?;
                let p = point(&v, e.span, "the size")?;
                if !(p.x > 0.0 && p.y > 0.0) {
                    return Err(shape_error(
                        format!(
                            "a map's width and height are > 0, found {} × {}",
                            format_number(p.x),
                            format_number(p.y)
                        ),
                        e.span,
                        "not > 0",
                        "`size [w, h]` makes the map the rectangle [0, w] × [0, h]",
                    )
                    .into());
                }
                size = Some(p);
            }
            ("polygon", Some(e)) => {
                let v = cx.eval(e)?;
                obstacles.push(Shape::Polygon(corners(&v, e.span)?));
            }
            ("circle", _) => {
                let (mut center, mut radius) = (None, None);
                for (key, e) in &item.args {
                    let v = cx.eval(e)?;
                    match &*key.name {
                        "center" => center = Some(point(&v, e.span, "`center:`")?),
                        _ => match v {
                            Value::Num(r) if r > 0.0 && r.is_finite() => radius = Some(r),
                            Value::Num(r) => {
                                return Err(shape_error(
                                    format!("a circle's radius is a length > 0, found {}", format_number(r)),
                                    e.span,
                                    "not > 0",
                                    item_help("circle"),
                                )
                                .into())
                            }
                            other => {
                                return Err(Diag::error(
                                    "robo::type::argument",
                                    format!("`radius:` is a length, found {}", other.ty().phrase()),
                                    e.span,
                                    format!("this is {}", other.ty().phrase()),
                                )
                                .into())
                            }
                        },
                    }
                }
                let (Some(center), Some(radius)) = (center, radius) else {
                    return Err(shape_error("this circle is incomplete", item.span, "", item_help("circle")).into());
                };
                obstacles.push(Shape::Circle { center, radius });
            }
            // the checker reports unknown items and missing values before anything runs
            _ => return Err(shape_error(format!("this {kind} is incomplete"), item.span, "", item_help(kind)).into()),
        }
    }
    let Some(size) = size else {
        return Err(shape_error("this map has no size", def.name.span, "no `size`", "`size [10, 10]`").into());
    };
    Ok(MapValue { name: def.name.name.to_string(), map: Map { size, obstacles } })
}

/// A map as a value.
pub fn value(m: MapValue) -> Value {
    Value::Map(Rc::new(m))
}
