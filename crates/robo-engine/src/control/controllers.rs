//! Joint-space controllers. Each computes a torque from the time, the state and its own memory; the
//! simulation calls it once per sample period and holds the torque in between (zero-order hold).

use crate::dynamics::{self, RneOptions};
use crate::model::Robot;

/// What a controller drives the joints to: a fixed configuration or a reference over time.
pub enum Reference<'a> {
    /// A fixed target q (velocity and acceleration 0).
    Fixed(Vec<f64>),
    /// q_d(t), q̇_d(t), q̈_d(t) from a function of time.
    Moving(Box<ReferenceFn<'a>>),
}

impl<'a> Reference<'a> {
    /// A moving reference from positions alone: q̇_d and q̈_d by central differences (h = 10⁻⁴ s) of q_d(t).
    pub fn from_positions(mut q: impl FnMut(f64) -> Result<Vec<f64>, String> + 'a) -> Self {
        Reference::Moving(Box::new(move |t: f64| {
            let h = 1e-4;
            let (a, b, m) = (q(t - h)?, q(t + h)?, q(t)?);
            let n = m.len().min(a.len()).min(b.len());
            let v = (0..n).map(|i| (b[i] - a[i]) / (2.0 * h)).collect();
            let acc = (0..n).map(|i| (b[i] - 2.0 * m[i] + a[i]) / (h * h)).collect();
            Ok((m, v, acc))
        }))
    }
}

/// q_d, q̇_d, q̈_d at a time.
pub type ReferenceFn<'a> = dyn FnMut(f64) -> Result<Setpoint, String> + 'a;

/// (q_d, q̇_d, q̈_d).
pub type Setpoint = (Vec<f64>, Vec<f64>, Vec<f64>);

impl Reference<'_> {
    fn at(&mut self, t: f64, n: usize) -> Result<Setpoint, String> {
        match self {
            Reference::Fixed(q) => Ok((q.clone(), vec![0.0; n], vec![0.0; n])),
            Reference::Moving(f) => f(t),
        }
    }
}

/// The control laws.
#[derive(Clone, Debug, PartialEq)]
pub enum Law {
    /// τ = Kp e + Ki ∫e + Kd ė, per joint (e = q_d − q). The integrator stops while the output saturates
    /// (anti-windup by clamping).
    Pid {
        /// proportional gains
        kp: Vec<f64>,
        /// integral gains
        ki: Vec<f64>,
        /// derivative gains
        kd: Vec<f64>,
    },
    /// τ = Kp e + Kd ė + g(q): PD with gravity compensation.
    PdGravity {
        /// proportional gains
        kp: Vec<f64>,
        /// derivative gains
        kd: Vec<f64>,
    },
    /// τ = M(q)(q̈_d + Kd ė + Kp e) + C(q, q̇)q̇ + g(q): computed torque (exact linearisation).
    ComputedTorque {
        /// proportional gains
        kp: Vec<f64>,
        /// derivative gains
        kd: Vec<f64>,
    },
    /// Position loop around a velocity loop, as the lecture draws it: q̇_set = q̇_d + Kpos e, then
    /// τ = Kv (q̇_set − q̇) + Ki ∫(q̇_set − q̇) (+ g(q) when `gravity`).
    Cascade {
        /// position gains (1/s)
        kpos: Vec<f64>,
        /// velocity proportional gains
        kv: Vec<f64>,
        /// velocity integral gains
        ki: Vec<f64>,
        /// add the gravity load
        gravity: bool,
    },
}

/// A controller: a law, its reference, torque limits, its sample period and its memory.
pub struct Controller<'a> {
    /// The law.
    pub law: Law,
    /// The reference.
    pub reference: Reference<'a>,
    /// |τᵢ| ≤ limit[i] when given.
    pub limit: Option<Vec<f64>>,
    /// Sample period (s); `None` samples at every integration step.
    pub period: Option<f64>,
    integral: Vec<f64>,
}

impl<'a> Controller<'a> {
    /// A controller for `n` joints.
    pub fn new(law: Law, reference: Reference<'a>, limit: Option<Vec<f64>>, period: Option<f64>, n: usize) -> Self {
        Controller { law, reference, limit, period, integral: vec![0.0; n] }
    }

    /// The controller as the torque source of a simulation of `robot`: sampled at its period (every step
    /// without one), the integral advanced by the time since the last sample.
    pub fn into_torque(mut self, robot: Robot) -> crate::control::simulate::Torque<'a> {
        let period = self.period;
        let mut last_t: Option<f64> = None;
        crate::control::simulate::Torque::Sampled {
            period,
            source: Box::new(move |t, q, qd| {
                let dt_since = last_t.map(|l| t - l).unwrap_or(0.0);
                last_t = Some(t);
                self.torque(&robot, t, q, qd, dt_since)
            }),
        }
    }

    /// The torque at time t for state (q, q̇); `dt` is the time since the last sample (for the integrators).
    pub fn torque(&mut self, robot: &Robot, t: f64, q: &[f64], qd: &[f64], dt: f64) -> Result<Vec<f64>, String> {
        let n = robot.n();
        let (qr, qdr, qddr) = self.reference.at(t, n)?;
        if qr.len() != n || qdr.len() != n || qddr.len() != n {
            return Err(format!("the reference has {} values, the robot {n} joints", qr.len()));
        }
        let e: Vec<f64> = (0..n).map(|i| qr[i] - q[i]).collect();
        let ed: Vec<f64> = (0..n).map(|i| qdr[i] - qd[i]).collect();
        let zero = vec![0.0; n];
        let gravity = |q: &[f64]| dynamics::gravity_load(robot, q, None).map_err(|e| format!("{e:?}"));
        let mut tau = match &self.law {
            Law::Pid { kp, ki, kd } => {
                (0..n).map(|i| kp[i] * e[i] + ki[i] * (self.integral[i] + e[i] * dt) + kd[i] * ed[i]).collect()
            }
            Law::PdGravity { kp, kd } => {
                let g = gravity(q)?;
                (0..n).map(|i| kp[i] * e[i] + kd[i] * ed[i] + g[i]).collect()
            }
            Law::ComputedTorque { kp, kd } => {
                let a: Vec<f64> = (0..n).map(|i| qddr[i] + kd[i] * ed[i] + kp[i] * e[i]).collect();
                dynamics::rne(robot, q, qd, &a, &RneOptions::default()).map_err(|e| format!("{e:?}"))?
            }
            Law::Cascade { kpos, kv, ki, gravity: with_g } => {
                let g = if *with_g { gravity(q)? } else { zero.clone() };
                (0..n)
                    .map(|i| {
                        let ev = qdr[i] + kpos[i] * e[i] - qd[i];
                        kv[i] * ev + ki[i] * (self.integral[i] + ev * dt) + g[i]
                    })
                    .collect::<Vec<f64>>()
            }
        };
        // limits, and anti-windup: integrate only where the output is not saturated
        let mut saturated = vec![false; n];
        if let Some(lim) = &self.limit {
            for i in 0..n {
                if tau[i].abs() > lim[i] {
                    tau[i] = tau[i].clamp(-lim[i], lim[i]);
                    saturated[i] = true;
                }
            }
        }
        match &self.law {
            Law::Pid { .. } => (0..n).filter(|i| !saturated[*i]).for_each(|i| self.integral[i] += e[i] * dt),
            Law::Cascade { kpos, .. } => (0..n)
                .filter(|i| !saturated[*i])
                .for_each(|i| self.integral[i] += (qdr[i] + kpos[i] * e[i] - qd[i]) * dt),
            _ => {}
        }
        Ok(tau)
    }
}
