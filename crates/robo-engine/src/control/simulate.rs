//! Integrating the forward dynamics under a torque source: RK4 or semi-implicit (symplectic) Euler, with the
//! torque held constant over each sample period (zero-order hold).

use crate::dynamics::fdyn::fdyn_into;
use crate::model::Robot;

/// The integration rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Classical fourth-order Runge–Kutta.
    Rk4,
    /// q̇ += h q̈(q, q̇); q += h q̇ (symplectic; energy stays bounded).
    SemiImplicitEuler,
}

/// τ(t, q, q̇).
pub type TorqueFn<'a> = dyn FnMut(f64, &[f64], &[f64]) -> Result<Vec<f64>, String> + 'a;

/// Where the torque comes from.
pub enum Torque<'a> {
    /// A constant torque.
    Constant(Vec<f64>),
    /// τ(t, q, q̇), evaluated once per sample period (zero-order hold).
    Sampled {
        /// the period (s); `None` = every step
        period: Option<f64>,
        /// the source
        source: Box<TorqueFn<'a>>,
    },
}

/// The recorded motion: one row per step, t = 0, h, 2h, …
#[derive(Clone, Debug, Default)]
pub struct Record {
    /// Times (s).
    pub t: Vec<f64>,
    /// Positions, one vector per time.
    pub q: Vec<Vec<f64>>,
    /// Velocities.
    pub qd: Vec<Vec<f64>>,
    /// Accelerations.
    pub qdd: Vec<Vec<f64>>,
    /// The torques applied over the step that starts at each time.
    pub tau: Vec<Vec<f64>>,
}

/// Options of a simulation.
pub struct Options {
    /// Duration (s).
    pub duration: f64,
    /// Step (s).
    pub dt: f64,
    /// Rule.
    pub method: Method,
    /// Include motor inertia and friction where given.
    pub drives: bool,
    /// The caller's budget: each step spends one.
    pub budget: crate::budget::Budget,
}

/// Why a simulation stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// The dynamics or the torque source failed (non-finite accelerations, a torque of the wrong size, an
    /// error of the script's torque function).
    Failed(String),
    /// The caller's budget ran out.
    Stopped(crate::budget::Exhausted),
}

impl From<String> for SimError {
    fn from(s: String) -> Self {
        SimError::Failed(s)
    }
}

/// Simulates from (q0, q̇0). Errors carry the time at which they happened.
pub fn simulate(
    robot: &Robot,
    q0: &[f64],
    qd0: &[f64],
    torque: &mut Torque,
    opts: &Options,
) -> Result<Record, (f64, SimError)> {
    let n = robot.n();
    let steps = (opts.duration / opts.dt).round().max(1.0) as usize;
    let h = opts.duration / steps as f64;
    let mut rec = Record::default();
    let (mut q, mut qd) = (q0.to_vec(), qd0.to_vec());
    let mut scratch = vec![0.0; n * n + n];
    let mut qdd = vec![0.0; n];
    let mut held: Option<(f64, Vec<f64>)> = None; // (time sampled, torque)
    let mut accel = |q: &[f64], qd: &[f64], tau: &[f64], out: &mut [f64], t: f64| -> Result<(), (f64, SimError)> {
        fdyn_into(robot, q, qd, tau, opts.drives, None, out, &mut scratch)
            .map_err(|e| (t, SimError::Failed(format!("{e:?}"))))?;
        if out.iter().any(|x| !x.is_finite()) {
            return Err((t, SimError::Failed("the accelerations are not finite".into())));
        }
        Ok(())
    };
    for k in 0..=steps {
        let t = k as f64 * h;
        opts.budget.spend(1).map_err(|e| (t, SimError::Stopped(e)))?;
        let tau = match torque {
            Torque::Constant(v) => v.clone(),
            Torque::Sampled { period, source } => {
                let due = match (&held, period) {
                    (None, _) => true,
                    (Some(_), None) => true,
                    (Some((ts, _)), Some(p)) => t - ts >= *p - 1e-12,
                };
                if due {
                    let v = source(t, &q, &qd).map_err(|e| (t, SimError::Failed(e)))?;
                    if v.len() != n {
                        return Err((
                            t,
                            SimError::Failed(format!("the torque has {} values, the robot {n} joints", v.len())),
                        ));
                    }
                    held = Some((t, v));
                }
                held.as_ref().map(|h| h.1.clone()).unwrap_or_default()
            }
        };
        accel(&q, &qd, &tau, &mut qdd, t)?;
        rec.t.push(t);
        rec.q.push(q.clone());
        rec.qd.push(qd.clone());
        rec.qdd.push(qdd.clone());
        rec.tau.push(tau.clone());
        if k == steps {
            break;
        }
        match opts.method {
            Method::SemiImplicitEuler => {
                for i in 0..n {
                    qd[i] += h * qdd[i];
                    q[i] += h * qd[i];
                }
            }
            Method::Rk4 => {
                let (k1q, k1v) = (qd.clone(), qdd.clone());
                let mid =
                    |x: &[f64], d: &[f64], s: f64| -> Vec<f64> { x.iter().zip(d).map(|(a, b)| a + s * b).collect() };
                let (q2, v2) = (mid(&q, &k1q, h / 2.0), mid(&qd, &k1v, h / 2.0));
                let mut k2v = vec![0.0; n];
                accel(&q2, &v2, &tau, &mut k2v, t)?;
                let k2q = v2.clone();
                let (q3, v3) = (mid(&q, &k2q, h / 2.0), mid(&qd, &k2v, h / 2.0));
                let mut k3v = vec![0.0; n];
                accel(&q3, &v3, &tau, &mut k3v, t)?;
                let k3q = v3.clone();
                let (q4, v4) = (mid(&q, &k3q, h), mid(&qd, &k3v, h));
                let mut k4v = vec![0.0; n];
                accel(&q4, &v4, &tau, &mut k4v, t)?;
                let k4q = v4;
                for i in 0..n {
                    q[i] += h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
                    qd[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
                }
            }
        }
    }
    Ok(rec)
}
