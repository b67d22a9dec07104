//! The map value (a 2-D world for a point or disc robot) and the path a map method finds on it.

use std::rc::Rc;

use nalgebra::DVector;

use super::{format_number, Value};
use robo_engine::map::{Built, Map, MapPath, Shape, P2};

/// A map as the script sees it.
#[derive(Debug)]
pub struct MapValue {
    /// Its name in the script.
    pub name: String,
    /// Its size and obstacles.
    pub map: Map,
}

/// The fields of a map.
pub const MAP_FIELDS: &[&str] = &["name", "n", "size"];

/// A point as a 2-vector value.
pub fn point(p: P2) -> Value {
    Value::vector(DVector::from_vec(vec![p.x, p.y]))
}

/// A point as "(x, y)", for messages and printing.
pub fn pair(p: P2) -> String {
    format!("({}, {})", format_number(p.x), format_number(p.y))
}

impl MapValue {
    /// One line for the map, one per obstacle.
    pub fn describe(&self) -> String {
        let n = self.map.obstacles.len();
        let mut out = format!(
            "map {}: {} × {}, {n} obstacle{}",
            self.name,
            format_number(self.map.size.x),
            format_number(self.map.size.y),
            if n == 1 { "" } else { "s" }
        );
        for o in &self.map.obstacles {
            out.push_str("\n  ");
            out.push_str(&match o {
                Shape::Polygon(v) => {
                    format!("polygon {}", v.iter().map(|p| pair(*p)).collect::<Vec<_>>().join(" "))
                }
                Shape::Circle { center, radius } => {
                    format!("circle at {} of radius {}", pair(*center), format_number(*radius))
                }
            });
        }
        out
    }

    /// A field as a value.
    pub fn field(&self, name: &str) -> Option<Value> {
        Some(match name {
            "name" => Value::Str(self.name.as_str().into()),
            "n" => Value::Num(self.map.obstacles.len() as f64),
            "size" => point(self.map.size),
            _ => return None,
        })
    }
}

/// A path on a map as the script sees it.
#[derive(Clone, Debug)]
pub struct MapPathValue {
    /// The path and what the method built.
    pub path: MapPath,
    /// The map.
    pub map: Rc<MapValue>,
    /// The method's name ("astar", "visibility_graph", …), and ", smoothed" after `smooth`.
    pub method: String,
    /// The robot's radius the path keeps from obstacles.
    pub inflate: f64,
    /// The goal asked for (a potential field may stop before it).
    pub goal: P2,
}

/// The fields of a map path.
pub const MAP_PATH_FIELDS: &[&str] =
    &["waypoints", "length", "n", "reached", "clearance", "expanded", "nodes", "time", "planner"];

impl MapPathValue {
    /// What `expanded` counts, for printing.
    fn expanded_what(&self) -> &'static str {
        match self.path.built {
            Built::Grid { .. } => "cells expanded",
            Built::Field { .. } => "steps",
            _ => "nodes expanded",
        }
    }

    /// One line for printing (the wall time left out, so output is the same on every run).
    pub fn describe(&self) -> String {
        let p = &self.path;
        let mut out = format!(
            "path on {}: {} waypoints, length {} ({}: {} {}, {} nodes)",
            self.map.name,
            p.waypoints.len(),
            format_number(p.length()),
            self.method,
            p.expanded,
            self.expanded_what(),
            p.nodes
        );
        if let Built::Field { minimum: Some(q), .. } = &p.built {
            out.push_str(&format!(", stopped in a local minimum at {}", pair(*q)));
        }
        out
    }

    /// The smallest distance between the path (the robot's centre) and the obstacles or the border.
    pub fn clearance(&self) -> f64 {
        self.map.map.path_clearance(&self.path.waypoints)
    }

    /// A field as a value.
    pub fn field(&self, name: &str) -> Option<Value> {
        let p = &self.path;
        Some(match name {
            "waypoints" => Value::list(p.waypoints.iter().map(|q| point(*q)).collect()),
            "length" => Value::Num(p.length()),
            "n" => Value::Num(p.waypoints.len() as f64),
            "reached" => Value::Bool(p.reached),
            "clearance" => Value::Num(self.clearance()),
            "expanded" => Value::Num(p.expanded as f64),
            "nodes" => Value::Num(p.nodes as f64),
            "time" => Value::Num(p.time.as_secs_f64()),
            "planner" => Value::Str(self.method.as_str().into()),
            _ => return None,
        })
    }
}
