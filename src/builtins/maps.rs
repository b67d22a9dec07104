//! The map methods of the lecture's chapter 7, one builtin each: `astar`, `dijkstra`, `visibility_graph`,
//! `voronoi`, `cell_decomposition`, `quadtree` and `potential_field`. Each takes a map, `from:` and `to:`
//! and returns a path on the map.

use std::rc::Rc;

use super::{opt, optd, p, ret, Builtin, Call, PTy, Param};
use crate::diag::Diag;
use crate::syntax::units::Dim;
use crate::value::{format_number, pair, MapPathValue, MapValue, Type, Value};
use robo_engine::map::{self, FieldOptions, GridOptions, MapError, MapPath, Shape, P2};

/// Argument `i` as a map.
fn map_arg(c: &Call, i: usize) -> Result<Rc<MapValue>, Diag> {
    match c.value(i)? {
        Value::Map(m) => Ok(m.clone()),
        v => Err(c.type_error(i, v)),
    }
}

/// Argument `i` as a point [x, y].
fn point_arg(c: &Call, i: usize) -> Result<P2, Diag> {
    let v = c.vector(i)?;
    if v.len() != 2 || !v.iter().all(|x| x.is_finite()) {
        return Err(c
            .error_at(
                i,
                "robo::value::size",
                format!("a point on a map is [x, y], found {} numbers", v.len()),
                "not [x, y]",
            )
            .with_help("maps are 2-D: `from: [0.5, 0.5]`"));
    }
    Ok(P2::new(v[0], v[1]))
}

/// Argument `i` as a number > 0 (`default` when left out).
fn positive(c: &Call, i: usize, default: f64, what: &str) -> Result<f64, Diag> {
    if !c.has(i) {
        return Ok(default);
    }
    let x = c.num(i)?;
    if x > 0.0 && x.is_finite() {
        Ok(x)
    } else {
        Err(c.error_at(
            i,
            "robo::value::range",
            format!("{what} is a number > 0, found {}", format_number(x)),
            "not > 0",
        ))
    }
}

/// The robot's radius (`inflate:`, ≥ 0) at argument `i`.
fn inflate_arg(c: &Call, i: usize) -> Result<f64, Diag> {
    if !c.has(i) {
        return Ok(0.0);
    }
    let x = c.num(i)?;
    if x >= 0.0 && x.is_finite() {
        Ok(x)
    } else {
        Err(c.error_at(i, "robo::value::range", "the robot's radius is a length ≥ 0", "negative"))
    }
}

/// The diagnostic of a map method's failure; `method` words the help.
fn map_error(c: &Call, e: MapError, m: &MapValue, from: P2, to: P2, inflate: f64, cells: &str) -> Diag {
    let which = |goal: bool| if goal { ("goal", 2, to) } else { ("start", 1, from) };
    match e {
        MapError::Outside { goal } => {
            let (what, arg, q) = which(goal);
            c.error_at(
                arg,
                "robo::map::outside",
                format!(
                    "the {what} {} lies outside the map `{}` ([0, {}] × [0, {}])",
                    pair(q),
                    m.name,
                    format_number(m.map.size.x),
                    format_number(m.map.size.y)
                ),
                "outside the map",
            )
            .with_help("a map is the rectangle [0, w] × [0, h] of its `size [w, h]`")
        }
        MapError::Blocked { goal, obstacle, clearance } => {
            let (what, arg, q) = which(goal);
            let thing = match obstacle {
                Some(k) => format!(
                    "obstacle {} ({})",
                    k + 1,
                    match &m.map.obstacles[k] {
                        Shape::Polygon(_) => "a polygon",
                        Shape::Circle { .. } => "a circle",
                    }
                ),
                None => "the map's border".into(),
            };
            let message = if clearance < 0.0 {
                format!("the {what} {} lies inside {thing} of `{}`", pair(q), m.name)
            } else {
                format!(
                    "the {what} {} is {} from {thing}, closer than the robot's radius {}",
                    pair(q),
                    format_number(clearance),
                    format_number(inflate)
                )
            };
            c.error_at(arg, "robo::map::blocked", message, "not free")
                .with_help("start and goal must be free: outside every obstacle, and `inflate:` away from them")
        }
        MapError::Coarse { goal } => {
            let (what, arg, q) = which(goal);
            let (message, label, help) = if cells.is_empty() {
                (
                    format!("the {what} {} is free, but not in a cell: the exact decomposition counts a circle as the 32-gon around it", pair(q)),
                    "inside the 32-gon",
                    "move it a little further from the circle, or use the approximate decomposition (`resolution:`)",
                )
            } else {
                (
                    format!("the {what} {} is free, but its {cells} touches an obstacle", pair(q)),
                    "its cell is blocked",
                    "a finer `resolution:` (smaller cells) lets the cells reach it",
                )
            };
            c.error_at(arg, "robo::map::coarse", message, label).with_help(help)
        }
        MapError::Unreachable { expanded } => c
            .error(
                "robo::map::unreachable",
                format!(
                    "no path from {} to {} on `{}`: they are not connected ({expanded} nodes searched)",
                    pair(from),
                    pair(to),
                    m.name
                ),
                "no path",
            )
            .with_help(format!(
                "the obstacles (grown by `inflate:`) cut the goal off from the start{}",
                if cells.is_empty() {
                    String::new()
                } else {
                    format!(", or the {cells}s are too coarse to pass a gap")
                }
            )),
        MapError::TooFine { cells, limit } => c
            .error(
                "robo::map::resolution",
                format!("cells this small make {} of them, more than {limit}", format_number(cells.round())),
                "too fine",
            )
            .with_help("coarser cells: a larger `resolution:` (`min_size:` for a quadtree)"),
        MapError::Stopped(e) => c.limit_error(e),
    }
}

/// The path value of a method's result.
fn value(path: MapPath, m: &Rc<MapValue>, method: &'static str, inflate: f64, goal: P2) -> Value {
    Value::MapPath(Rc::new(MapPathValue { path, map: m.clone(), method: method.into(), inflate, goal }))
}

/// The cells of a grid at most `side` on a side against the run's size limit (more than the engine's limit
/// is the engine's error, which names the resolution).
fn cells_fit(c: &Call, m: &MapValue, side: f64) -> Result<(), Diag> {
    match map::grid_shape(&m.map, side) {
        Ok((cols, rows)) => c.check_size((cols * rows) as f64),
        Err(_) => Ok(()),
    }
}

/// The map, start and goal of every method (arguments 0, 1, 2).
fn ends(c: &Call) -> Result<(Rc<MapValue>, P2, P2), Diag> {
    Ok((map_arg(c, 0)?, point_arg(c, 1)?, point_arg(c, 2)?))
}

fn grid_fn(c: &mut Call, heuristic: bool) -> Result<Value, Diag> {
    let (m, from, to) = ends(c)?;
    let resolution = positive(c, 3, m.map.scale() / 100.0, "the resolution")?;
    let connect = if c.has(4) { c.int(4, 0)? } else { 8 };
    if connect != 4 && connect != 8 {
        return Err(c
            .error_at(4, "robo::value::range", format!("`connect:` is 4 or 8, found {connect}"), "not 4 or 8")
            .with_help("4: moves along the grid only; 8: diagonal moves too"));
    }
    let inflate = inflate_arg(c, 5)?;
    cells_fit(c, &m, resolution)?;
    let opts = GridOptions { resolution, connect, inflate, heuristic };
    let path = map::grid_search(&m.map, from, to, &opts, &c.budget())
        .map_err(|e| map_error(c, e, &m, from, to, inflate, "grid cell"))?;
    Ok(value(path, &m, if heuristic { "astar" } else { "dijkstra" }, inflate, to))
}

fn astar_fn(c: &mut Call) -> Result<Value, Diag> {
    grid_fn(c, true)
}

fn dijkstra_fn(c: &mut Call) -> Result<Value, Diag> {
    grid_fn(c, false)
}

fn visibility_fn(c: &mut Call) -> Result<Value, Diag> {
    let (m, from, to) = ends(c)?;
    let inflate = inflate_arg(c, 3)?;
    let path = map::visibility_graph(&m.map, from, to, inflate, &c.budget())
        .map_err(|e| map_error(c, e, &m, from, to, inflate, ""))?;
    Ok(value(path, &m, "visibility_graph", inflate, to))
}

fn voronoi_fn(c: &mut Call) -> Result<Value, Diag> {
    let (m, from, to) = ends(c)?;
    let resolution = positive(c, 3, m.map.scale() / 200.0, "the resolution")?;
    let inflate = inflate_arg(c, 4)?;
    let path = map::voronoi(&m.map, from, to, resolution, inflate, &c.budget())
        .map_err(|e| map_error(c, e, &m, from, to, inflate, ""))?;
    Ok(value(path, &m, "voronoi", inflate, to))
}

fn cells_fn(c: &mut Call) -> Result<Value, Diag> {
    let (m, from, to) = ends(c)?;
    let resolution = if c.has(3) { Some(positive(c, 3, 0.0, "the resolution")?) } else { None };
    let inflate = inflate_arg(c, 4)?;
    if let Some(r) = resolution {
        cells_fit(c, &m, r)?;
    }
    if resolution.is_none() && inflate > 0.0 {
        return Err(c
            .error_at(4, "robo::map::inflate", "the exact decomposition is for a point robot", "needs `resolution:`")
            .with_help("for a disc robot use the approximate one: `cell_decomposition(m, from: …, to: …, resolution: 0.1, inflate: r)`"));
    }
    let path = map::cell_decomposition(&m.map, from, to, resolution, inflate, &c.budget())
        .map_err(|e| map_error(c, e, &m, from, to, inflate, if resolution.is_some() { "cell" } else { "" }))?;
    Ok(value(path, &m, "cell_decomposition", inflate, to))
}

fn quadtree_fn(c: &mut Call) -> Result<Value, Diag> {
    let (m, from, to) = ends(c)?;
    let min_size = positive(c, 3, m.map.scale() / 128.0, "the smallest cell size")?;
    let inflate = inflate_arg(c, 4)?;
    // the index grid of the smallest cells
    if let Ok(side) = map::quadtree_side(&m.map, min_size) {
        c.check_size((side * side) as f64)?;
    }
    let path = map::quadtree(&m.map, from, to, min_size, inflate, &c.budget())
        .map_err(|e| map_error(c, e, &m, from, to, inflate, "smallest cell"))?;
    Ok(value(path, &m, "quadtree", inflate, to))
}

fn field_fn(c: &mut Call) -> Result<Value, Diag> {
    let (m, from, to) = ends(c)?;
    let mut o = FieldOptions::for_map(&m.map);
    o.attract = positive(c, 3, o.attract, "the attraction's gain")?;
    o.repulse = positive(c, 4, o.repulse, "the repulsion's gain")?;
    o.influence = positive(c, 5, o.influence, "the influence distance")?;
    o.step = positive(c, 6, o.step, "the step")?;
    if c.has(7) {
        o.max_steps = c.int(7, 1)?;
    }
    o.inflate = inflate_arg(c, 8)?;
    let path = map::potential_field(&m.map, from, to, &o, &c.budget())
        .map_err(|e| map_error(c, e, &m, from, to, o.inflate, ""))?;
    if !path.reached {
        let at = *path.waypoints.last().unwrap();
        match &path.built {
            map::Built::Field { minimum: Some(q), .. } => c.warn(
                "robo::map::local_minimum",
                format!(
                    "the potential field stopped in a local minimum at {}, {} from the goal",
                    pair(*q),
                    format_number((to - q).norm())
                ),
                "there the obstacles push back as hard as the goal pulls; the path so far is returned with `.reached` false. A method that searches (astar, visibility_graph) gets out; a field gets out only with other gains or another start",
            ),
            _ => c.warn(
                "robo::map::local_minimum",
                format!("the potential field did not reach the goal within {} steps; it stopped at {}", o.max_steps, pair(at)),
                "allow more `max_steps:` or a longer `step:`",
            ),
        }
    }
    Ok(value(path, &m, "potential_field", o.inflate, to))
}

const MAP: Param = p("map", PTy::Map, "the map (`map NAME { size [w, h]; polygon …; circle … }`)");
const FROM: Param = p("from", PTy::Vector, "the start [x, y]");
const TO: Param = p("to", PTy::Vector, "the goal [x, y]");
const INFLATE: Param = optd(
    "inflate",
    PTy::Num,
    Dim::Length,
    "the robot's radius: the obstacles (and the border) grow by it (default 0, a point robot)",
);
const GRID: [Param; 6] = [
    MAP,
    FROM,
    TO,
    optd("resolution", PTy::Num, Dim::Length, "the grid's largest cell side (default 1/100 of the map's larger side)"),
    opt("connect", PTy::Int, "8 (default; diagonal moves too, not across a blocked corner) or 4"),
    INFLATE,
];

/// The map builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "astar",
        family: "planning",
        forms: &[&GRID],
        returns: ret(Type::Path),
        summary: "The shortest path on an occupancy grid of the map by A*: f = g + h with the octile distance as h (admissible, so the cost equals Dijkstra's with fewer cells expanded). A cell is blocked when it meets an obstacle; the path runs from the start through cell centres to the goal. Fields .waypoints, .length, .expanded (cells), .nodes (free cells), .clearance.",
        example: "map m { size [10, 10]; polygon [[2, 2], [4, 2], [4, 6], [2, 6]] }; astar(m, from: [0.5, 0.5], to: [9, 9], resolution: 0.1).length",
        reference: "lecture 7, A*-Algorithmus (Hart, Nilsson, Raphael 1968)",
        func: astar_fn,
    },
    Builtin {
        name: "dijkstra",
        family: "planning",
        forms: &[&GRID],
        returns: ret(Type::Path),
        summary: "The shortest path on an occupancy grid of the map by Dijkstra's algorithm (A* without a heuristic): the same cost as `astar`, more cells expanded.",
        example: "map m { size [10, 10]; circle center: [5, 5] radius: 2 }; dijkstra(m, from: [1, 1], to: [9, 9]).expanded > astar(m, from: [1, 1], to: [9, 9]).expanded",
        reference: "lecture 7, Dijkstra (1959)",
        func: dijkstra_fn,
    },
    Builtin {
        name: "visibility_graph",
        family: "planning",
        forms: &[&[MAP, FROM, TO, INFLATE]],
        returns: ret(Type::Path),
        summary: "The exact shortest path: the graph of free segments between the start, the goal and the obstacles' convex corners, searched by A*. With `inflate: r` the obstacles grow by r (their corners become arcs, circles grow), so the path keeps r from them; arcs are walked as polygons around them, corners 2° apart.",
        example: "map m { size [10, 10]; polygon [[2, 2], [4, 2], [4, 6], [2, 6]] }; visibility_graph(m, from: [3, 0.5], to: [3, 9.5]).length",
        reference: "lecture 7, Sichtgraphen",
        func: visibility_fn,
    },
    Builtin {
        name: "voronoi",
        family: "planning",
        forms: &[&[
            MAP,
            FROM,
            TO,
            optd("resolution", PTy::Num, Dim::Length, "how far apart the obstacles' boundaries are sampled (default 1/200 of the map's larger side)"),
            INFLATE,
        ]],
        returns: ret(Type::Path),
        summary: "The maximum-clearance path along the generalized Voronoi roadmap: the points equally far from two obstacles (the border counts), from the Voronoi diagram of the boundaries sampled `resolution` apart. The start and goal join the nearest node they see. Its `.clearance` is the smallest distance it keeps.",
        example: "map m { size [10, 10]; polygon [[1, 0], [9, 0], [9, 4], [1, 4]]; polygon [[1, 6], [9, 6], [9, 10], [1, 10]] }; voronoi(m, from: [0.5, 5], to: [9.5, 5]).n > 2",
        reference: "lecture 7, Voronoi-Diagramme",
        func: voronoi_fn,
    },
    Builtin {
        name: "cell_decomposition",
        family: "planning",
        forms: &[&[
            MAP,
            FROM,
            TO,
            optd("resolution", PTy::Num, Dim::Length, "makes it approximate: a grid of free cells at most this on a side (default: the exact trapezoidal decomposition)"),
            INFLATE,
        ]],
        returns: ret(Type::Path),
        summary: "Cell decomposition: free space cut into convex cells (exact: vertical trapezoids between the obstacles' corners, circles as the 32-gons around them; approximate: the free cells of a grid), the cell graph searched by A* over the shared sides, and the path pulled tight through the channel of cells (the funnel algorithm).",
        example: "map m { size [10, 10]; polygon [[2, 2], [4, 2], [4, 6], [2, 6]] }; cell_decomposition(m, from: [0.5, 0.5], to: [9, 9]).length",
        reference: "lecture 7, Zellzerlegung (exakt und approximativ)",
        func: cells_fn,
    },
    Builtin {
        name: "quadtree",
        family: "planning",
        forms: &[&[
            MAP,
            FROM,
            TO,
            optd("min_size", PTy::Num, Dim::Length, "the smallest cell's larger side (default 1/128 of the map's)"),
            INFLATE,
        ]],
        returns: ret(Type::Path),
        summary: "The map split into four again and again until a cell is free, inside an obstacle, or of the smallest size (then blocked); a path through neighbouring free cells (A*), pulled tight through them.",
        example: "map m { size [10, 10]; circle center: [5, 5] radius: 2 }; quadtree(m, from: [1, 1], to: [9, 9]).reached",
        reference: "lecture 7, Baumsuche (Quadtree)",
        func: quadtree_fn,
    },
    Builtin {
        name: "potential_field",
        family: "planning",
        forms: &[&[
            MAP,
            FROM,
            TO,
            opt("attract", PTy::Num, "ζ, the gain of U_an = ½ζ|q − q_goal|² (default 1)"),
            opt("repulse", PTy::Num, "η, the gain of U_ab = ½η(1/ρ − 1/ρ₀)² (default: at ρ₀/2 an obstacle pushes as hard as the goal pulls from half the map away)"),
            optd("influence", PTy::Num, Dim::Length, "ρ₀, the distance within which an obstacle repels (default 1/10 of the map's larger side)"),
            optd("step", PTy::Num, Dim::Length, "the length of a step along the force (default 1/500 of the map's larger side; shorter near obstacles)"),
            opt("max_steps", PTy::Int, "steps at most (default 20000)"),
            INFLATE,
        ]],
        returns: ret(Type::Path),
        summary: "The robot follows the force F = −∇U of an attractive potential towards the goal and repulsive ones around the obstacles. It can stop in a local minimum, where the forces cancel: then the path so far comes back with `.reached` false and a warning says where; the script goes on.",
        example: "map m { size [10, 10]; circle center: [5, 3] radius: 1 }; potential_field(m, from: [1, 1], to: [9, 9]).reached",
        reference: "lecture 7, Potentialfelder (Khatib 1986)",
        func: field_fn,
    },
];
