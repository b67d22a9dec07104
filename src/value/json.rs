//! The `--format json` contract: one object per printed value (documented in docs/language.md).

use serde_json::{json, Value as Json};

use super::Value;

fn num(x: f64) -> Json {
    // JSON has no NaN/inf; the evaluator never lets them reach output, but stay total.
    serde_json::Number::from_f64(x).map(Json::Number).unwrap_or(Json::Null)
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Json {
    Json::Array((0..m.nrows()).map(|i| Json::Array((0..m.ncols()).map(|j| num(m[(i, j)])).collect())).collect())
}

/// The JSON `value` of a value.
pub fn to_json(value: &Value) -> Json {
    match value {
        Value::Num(x) | Value::Angle(x) => num(*x),
        Value::Bool(b) => Json::Bool(*b),
        Value::Str(s) => Json::String(s.to_string()),
        Value::Vector(v) | Value::Angles(v) => Json::Array(v.iter().map(|x| num(*x)).collect()),
        Value::Matrix(_) | Value::Rotation(_) | Value::Pose(_) => rows(&value.as_dmatrix().unwrap_or_default()),
        Value::Quat(q) => json!([num(q.w), num(q.i), num(q.j), num(q.k)]),
        Value::DualQuat(d) => json!({
            "real": [num(d.real.w), num(d.real.i), num(d.real.j), num(d.real.k)],
            "dual": [num(d.dual.w), num(d.dual.i), num(d.dual.j), num(d.dual.k)],
        }),
        Value::List(items) => {
            Json::Array(items.iter().map(|v| json!({"type": v.ty().name(), "value": to_json(v)})).collect())
        }
        Value::Range(r) => json!({"lo": num(r[0]), "hi": num(r[1])}),
        Value::Func(f) => json!({
            "name": &*f.name.name,
            "params": f.params.iter().map(|p| p.name.to_string()).collect::<Vec<_>>(),
        }),
        Value::Builtin(b) => json!({"name": b.name, "builtin": true}),
        Value::Controller(c) => json!({"controller": c.describe()}),
        Value::World(w) => json!({"world": w.name, "obstacles": w.world.obstacles.len()}),
        Value::Map(m) => {
            json!({"map": m.name, "size": [num(m.map.size.x), num(m.map.size.y)], "obstacles": m.map.obstacles.len()})
        }
        Value::MapPath(p) => json!({
            "planner": p.method,
            "waypoints": p.path.waypoints.iter().map(|q| [num(q.x), num(q.y)]).collect::<Vec<_>>(),
            "length": num(p.path.length()),
            "reached": p.path.reached,
            "expanded": p.path.expanded,
            "nodes": p.path.nodes,
        }),
        Value::CSpace(c) => json!({"cells": c.grid.cells, "free_fraction": num(c.grid.free_fraction())}),
        Value::Roadmap(r) => {
            json!({"nodes": r.map.nodes.len(), "edges": r.map.edge_count(), "samples": r.map.samples, "checks": r.map.checks})
        }
        Value::Expect(e) => json!({"expect": e.describe(&super::Printer::default())}),
        Value::Path(p) => json!({
            "planner": p.planner,
            "waypoints": p.path.waypoints,
            "length": num(p.path.length()),
            "iterations": p.path.iterations,
            "checks": p.path.checks,
            "nodes": p.path.nodes,
        }),
        Value::Sim(s) => json!({
            "t": s.record.t,
            "q": s.record.q,
            "qd": s.record.qd,
            "qdd": s.record.qdd,
            "tau": s.record.tau,
        }),
        Value::Trajectory(t) => json!({
            "kind": t.kind,
            "duration": num(t.traj.duration()),
            "n": t.traj.dof(),
            "describe": t.describe(),
        }),
        Value::Method(t, w) => json!({"method": w.name(), "of": t.kind}),
        Value::Table(t) => json!({
            "columns": t.names,
            "data": (0..t.rows()).map(|r| t.cols.iter().map(|c| num(c[r])).collect::<Vec<_>>()).collect::<Vec<_>>(),
        }),
        Value::Tf(g) => json!({
            "num": g.num.iter().rev().map(|c| num(*c)).collect::<Vec<_>>(),
            "den": g.den.iter().rev().map(|c| num(*c)).collect::<Vec<_>>(),
        }),
        Value::Complex(z) => json!({"re": num(z.re), "im": num(z.im)}),
        Value::Sym(s) => json!({
            "ascii": s.text(robo_engine::symbolic::Notation::Ascii, 0),
            "latex": s.text(robo_engine::symbolic::Notation::Latex, 0),
            "symbols": s.symbols().iter().map(|n| n.to_string()).collect::<Vec<_>>(),
        }),
        Value::Lagrange(l) => json!({
            "T": robo_engine::symbolic::print::to_string(&l.kinetic, robo_engine::symbolic::Notation::Ascii),
            "V": robo_engine::symbolic::print::to_string(&l.potential, robo_engine::symbolic::Notation::Ascii),
            "tau": l.tau.iter().map(|t| robo_engine::symbolic::print::to_string(t, robo_engine::symbolic::Notation::Ascii)).collect::<Vec<_>>(),
        }),
        Value::Robot(r) => {
            let limits: Vec<Json> = r
                .robot
                .joints
                .iter()
                .map(|j| j.limits.map(|(lo, hi)| json!([num(lo), num(hi)])).unwrap_or(Json::Null))
                .collect();
            json!({
                "name": r.robot.name,
                "title": r.title,
                "n": r.robot.n(),
                "structure": r.structure(),
                "limits": limits,
                "configs": r.configs.iter().map(|(n, q)| (n.clone(), Json::Array(q.iter().map(|x| num(*x)).collect()))).collect::<serde_json::Map<String, Json>>(),
            })
        }
    }
}
