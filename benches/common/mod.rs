//! Shared by the benchmarks: robots built through the language, as a user gets them.

use robo::output::{Format, Output};
use robo::session::Session;
use robo::value::Value;
use robo_engine::model::Robot;

/// Runs `script` (which defines `name`) and returns that robot's chain.
pub fn robot_from(script: &str, name: &str) -> Robot {
    let out = Output::new(Format::Text, Box::new(std::io::sink()), Box::new(std::io::sink()), false);
    let mut s = Session::new(out);
    s.run_source("<bench>", script, None);
    match s.interp.lookup(&std::rc::Rc::from(name)) {
        Some(Value::Robot(r)) => r.robot.clone(),
        _ => panic!("no robot {name}"),
    }
}

/// A stdlib robot by name.
#[allow(dead_code)] // the paired bench loads its robot from a URDF path
pub fn robot(name: &str) -> Robot {
    robot_from(&format!("use \"robots/{name}\"\n"), name)
}
