//! The path value: a planned path of a robot through a world, its waypoints, length and what planning cost.

use std::rc::Rc;

use nalgebra::DVector;

use super::{format_number, RobotValue, Value, WorldValue};
use robo_engine::planning::Path;

/// A path as the script sees it.
#[derive(Debug)]
pub struct PathValue {
    /// The path.
    pub path: Path,
    /// The robot it moves.
    pub robot: Rc<RobotValue>,
    /// The world it avoids.
    pub world: Rc<WorldValue>,
    /// The planner that found it ("rrt_connect"), and "smoothed" after `smooth`.
    pub planner: String,
    /// The seed.
    pub seed: u64,
    /// The largest joint step between checked states of an edge.
    pub step: f64,
}

/// A probabilistic roadmap as the script sees it (`roadmap(robot, in: world)`).
#[derive(Debug)]
pub struct RoadmapValue {
    /// The roadmap.
    pub map: robo_engine::planning::Roadmap,
    /// The robot it was built for.
    pub robot: Rc<RobotValue>,
    /// The world it avoids.
    pub world: Rc<WorldValue>,
    /// The seed of its samples.
    pub seed: u64,
}

/// The configuration space of a two-joint arm in a world (`cspace`).
#[derive(Debug)]
pub struct CSpaceValue {
    /// The grid.
    pub grid: robo_engine::planning::CSpace,
    /// The robot.
    pub robot: Rc<RobotValue>,
    /// The world.
    pub world: Rc<WorldValue>,
}

/// The fields of a C-space.
pub const CSPACE_FIELDS: &[&str] = &["free", "q1", "q2", "free_fraction"];

impl CSpaceValue {
    /// One line for printing.
    pub fn describe(&self) -> String {
        let g = &self.grid;
        format!(
            "C-space of {} in {}: {} × {} cells, {} % free",
            self.robot.robot.name,
            self.world.name,
            g.cells[0],
            g.cells[1],
            format_number((g.free_fraction() * 1000.0).round() / 10.0)
        )
    }

    /// A field as a value.
    pub fn field(&self, name: &str) -> Option<Value> {
        let g = &self.grid;
        let axis = |a: usize| {
            let v = DVector::from_iterator(g.cells[a], (0..g.cells[a]).map(|i| g.centre(a, i)));
            let revolute = self.robot.robot.joints[a].kind == robo_engine::model::JointKind::Revolute;
            Value::vector(v).angle_if(revolute)
        };
        Some(match name {
            // rows: joint 2, columns: joint 1; 1 free, 0 an obstacle
            "free" => Value::matrix(nalgebra::DMatrix::from_fn(g.cells[1], g.cells[0], |j, i| {
                if g.free[j * g.cells[0] + i] {
                    1.0
                } else {
                    0.0
                }
            })),
            "q1" => axis(0),
            "q2" => axis(1),
            "free_fraction" => Value::Num(g.free_fraction()),
            _ => return None,
        })
    }
}

/// The fields of a roadmap.
pub const ROADMAP_FIELDS: &[&str] = &["nodes", "edges", "samples", "checks", "time"];

impl RoadmapValue {
    /// One line for printing (the wall time left out).
    pub fn describe(&self) -> String {
        let m = &self.map;
        format!(
            "roadmap of {} in {}: {} nodes, {} edges ({} samples, seed {}: {} collision checks)",
            self.robot.robot.name,
            self.world.name,
            m.nodes.len(),
            m.edge_count(),
            m.samples,
            self.seed,
            m.checks
        )
    }

    /// A field as a value.
    pub fn field(&self, name: &str) -> Option<Value> {
        let m = &self.map;
        Some(match name {
            "nodes" => Value::Num(m.nodes.len() as f64),
            "edges" => Value::Num(m.edge_count() as f64),
            "samples" => Value::Num(m.samples as f64),
            "checks" => Value::Num(m.checks as f64),
            "time" => Value::Num(m.time.as_secs_f64()),
            _ => return None,
        })
    }
}

/// The planning problem of a robot among the obstacles of a world: its collision radius comes with it.
pub fn problem<'a>(robot: &'a RobotValue, world: &'a WorldValue) -> robo_engine::planning::Problem<'a> {
    robo_engine::planning::Problem {
        robot: &robot.robot,
        radius: robot.collision_radius.unwrap_or(0.0),
        world: &world.world,
        self_collision: false,
    }
}

/// The fields of a path.
pub const PATH_FIELDS: &[&str] = &["waypoints", "length", "n", "iterations", "checks", "nodes", "time", "planner"];

impl PathValue {
    /// One line for printing (the wall time is left out, so output is the same on every run).
    pub fn describe(&self) -> String {
        let p = &self.path;
        format!(
            "path of {} in {}: {} waypoints, length {} ({}, seed {}: {} iterations, {} collision checks, {} nodes)",
            self.robot.robot.name,
            self.world.name,
            p.waypoints.len(),
            format_number(p.length()),
            self.planner,
            self.seed,
            p.iterations,
            p.checks,
            p.nodes
        )
    }

    /// A field as a value.
    pub fn field(&self, name: &str) -> Option<Value> {
        let p = &self.path;
        Some(match name {
            "waypoints" => {
                Value::list(p.waypoints.iter().map(|q| self.robot.joints(DVector::from_vec(q.clone()))).collect())
            }
            "length" => Value::Num(p.length()),
            "n" => Value::Num(p.waypoints.len() as f64),
            "iterations" => Value::Num(p.iterations as f64),
            "checks" => Value::Num(p.checks as f64),
            "nodes" => Value::Num(p.nodes as f64),
            "time" => Value::Num(p.time.as_secs_f64()),
            "planner" => Value::Str(self.planner.as_str().into()),
            _ => return None,
        })
    }
}
