//! The controller and simulation values: a control law as the script gave it, and a recorded simulation.

use nalgebra::{DMatrix, DVector};

use super::{format_number, Value};
use robo_engine::control::simulate::Record;

/// A controller as the script made it (gains may be numbers or per-joint vectors; the target a vector or a
/// function of time).
#[derive(Debug)]
pub struct ControllerSpec {
    /// The builtin that made it.
    pub kind: &'static str,
    /// Gains by name, each a number or a vector.
    pub gains: Vec<(&'static str, Value)>,
    /// The target: a vector q, or a function of t returning q.
    pub target: Value,
    /// Torque limits, a number or a vector.
    pub limit: Option<Value>,
    /// Sample period (s).
    pub sample: Option<f64>,
    /// For `cascade`: add the gravity load.
    pub gravity: bool,
}

impl ControllerSpec {
    /// One line for printing.
    pub fn describe(&self) -> String {
        let p = super::Printer::default();
        let mut parts: Vec<String> = self.gains.iter().map(|(n, v)| format!("{n}: {}", p.format(v, 0))).collect();
        parts.push(format!("target: {}", p.format(&self.target, 0)));
        if let Some(l) = &self.limit {
            parts.push(format!("limit: {}", p.format(l, 0)));
        }
        if let Some(s) = self.sample {
            parts.push(format!("sample: {} s", format_number(s)));
        }
        format!("{}({})", self.kind, parts.join(", "))
    }
}

/// The result of a simulation.
#[derive(Debug)]
pub struct SimValue {
    /// The recorded motion.
    pub record: Record,
    /// What was simulated, for plot titles: the robot and the torque source ("puma560 under pid(…)").
    pub what: String,
    /// The fixed set-point of the controller, if it had one.
    pub setpoint: Option<Vec<f64>>,
    /// The joint kinds as letters ("RRP"), for axis units.
    pub structure: String,
}

impl SimValue {
    /// One line for printing.
    pub fn describe(&self) -> String {
        let r = &self.record;
        let n = r.q.first().map(|q| q.len()).unwrap_or(0);
        let last = r.q.last().cloned().unwrap_or_default();
        format!(
            "simulation of {} s, {} steps, {n} joints; final q = [{}]",
            format_number(*r.t.last().unwrap_or(&0.0)),
            r.t.len().saturating_sub(1),
            last.iter().map(|x| format_number(*x)).collect::<Vec<_>>().join(", ")
        )
    }

    /// Joint values of the simulated robot: angles when every joint is revolute.
    pub fn joints(&self, q: DVector<f64>) -> Value {
        let all_revolute = !self.structure.is_empty() && self.structure.chars().all(|c| c == 'R');
        Value::vector(q).angle_if(all_revolute)
    }

    /// q at time t, linear between steps (clamped to the ends).
    pub fn at(&self, t: f64, which: &[Vec<f64>]) -> Vec<f64> {
        let ts = &self.record.t;
        if ts.is_empty() {
            return Vec::new();
        }
        if t <= ts[0] {
            return which[0].clone();
        }
        let last = ts.len() - 1;
        if t >= ts[last] {
            return which[last].clone();
        }
        let h = ts[1] - ts[0];
        let k = (((t - ts[0]) / h).floor() as usize).min(last - 1);
        let s = (t - ts[k]) / (ts[k + 1] - ts[k]);
        which[k].iter().zip(&which[k + 1]).map(|(a, b)| a + s * (b - a)).collect()
    }

    /// A field as a value: t (vector), q, qd, qdd, tau (matrices, one row per time), duration.
    pub fn field(&self, name: &str) -> Option<Value> {
        let rows = |m: &[Vec<f64>]| {
            let n = m.first().map(|r| r.len()).unwrap_or(0);
            Value::matrix(DMatrix::from_fn(m.len(), n, |i, j| m[i][j]))
        };
        Some(match name {
            "t" => Value::vector(DVector::from_vec(self.record.t.clone())),
            "q" => rows(&self.record.q),
            "qd" => rows(&self.record.qd),
            "qdd" => rows(&self.record.qdd),
            "tau" => rows(&self.record.tau),
            "duration" => Value::Num(*self.record.t.last().unwrap_or(&0.0)),
            "final" => self.joints(DVector::from_vec(self.record.q.last().cloned().unwrap_or_default())),
            _ => return None,
        })
    }
}

/// The fields of a simulation, for errors and the checker.
pub const SIM_FIELDS: &[&str] = &["t", "q", "qd", "qdd", "tau", "duration", "final"];
