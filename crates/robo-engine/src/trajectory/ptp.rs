//! Point-to-point moves in joint space: one [`Profile`] per joint, asynchronous, synchronous (all joints end
//! together, the slower ones cruise slower) or fully synchronous (the same ramp and braking phases).

use super::profile::{full_sync_phases, Profile, ProfileError, Shape};

/// How the joints of a PTP move are coordinated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sync {
    /// Every joint moves as fast as it can and ends on its own.
    None,
    /// Every joint ends when the slowest does.
    Time,
    /// Every joint also ramps and brakes over the same phases: the path is a straight line in joint space.
    Full,
}

impl Sync {
    /// The name used in scripts.
    pub fn name(self) -> &'static str {
        match self {
            Sync::None => "none",
            Sync::Time => "time",
            Sync::Full => "full",
        }
    }
}

/// What a PTP move is asked to do.
#[derive(Clone, Debug)]
pub struct PtpSpec {
    /// Start configuration.
    pub from: Vec<f64>,
    /// End configuration.
    pub to: Vec<f64>,
    /// Velocity limit per joint.
    pub vmax: Vec<f64>,
    /// Acceleration limit per joint.
    pub amax: Vec<f64>,
    /// Start velocities (zero: from rest).
    pub v0: Vec<f64>,
    /// End velocities (zero: to rest).
    pub v1: Vec<f64>,
    /// Ramp shape.
    pub shape: Shape,
    /// Coordination.
    pub sync: Sync,
    /// A required duration, if any.
    pub duration: Option<f64>,
}

/// A PTP move.
#[derive(Clone, Debug)]
pub struct Ptp {
    /// Start configuration.
    pub from: Vec<f64>,
    /// One profile per joint.
    pub profiles: Vec<Profile>,
    /// Coordination it was built with.
    pub sync: Sync,
    /// Ramp shape.
    pub shape: Shape,
}

/// Why a PTP move cannot be built: which joint, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct PtpError {
    /// The joint (0-based), or `None` for the move as a whole.
    pub joint: Option<usize>,
    /// The reason.
    pub error: ProfileError,
}

impl Ptp {
    /// Plans the move.
    pub fn new(spec: &PtpSpec) -> Result<Ptp, PtpError> {
        let n = spec.from.len();
        let d: Vec<f64> = (0..n).map(|i| spec.to[i] - spec.from[i]).collect();
        let at = |joint: usize| move |error| PtpError { joint: Some(joint), error };
        let too_short = |joint: usize, minimum: f64| PtpError {
            joint: Some(joint),
            error: ProfileError::DurationTooShort { minimum },
        };
        let rest = spec.v0.iter().chain(&spec.v1).all(|v| *v == 0.0);
        let fastest = |i: usize| {
            Profile::fastest(spec.shape, d[i], spec.vmax[i], spec.amax[i], spec.v0[i], spec.v1[i]).map_err(at(i))
        };
        let profiles = match spec.sync {
            Sync::None => {
                // every joint as fast as it can; a duration is only a bound each must meet
                let out: Vec<Profile> = (0..n).map(fastest).collect::<Result<_, _>>()?;
                if let Some(t) = spec.duration {
                    if let Some((i, p)) = out.iter().enumerate().find(|(_, p)| p.duration() > t * (1.0 + 1e-12)) {
                        return Err(too_short(i, p.duration()));
                    }
                }
                out
            }
            Sync::Time => {
                let mut te: f64 = 0.0;
                let mut slowest = 0;
                for i in 0..n {
                    let p = fastest(i)?;
                    if p.duration() > te {
                        te = p.duration();
                        slowest = i;
                    }
                }
                if let Some(t) = spec.duration {
                    if t < te * (1.0 - 1e-12) {
                        return Err(too_short(slowest, te));
                    }
                    te = te.max(t);
                }
                (0..n)
                    .map(|i| {
                        Profile::with_duration(spec.shape, d[i], te, spec.vmax[i], spec.amax[i], spec.v0[i], spec.v1[i])
                            .map_err(at(i))
                    })
                    .collect::<Result<_, _>>()?
            }
            Sync::Full => {
                if !rest {
                    return Err(PtpError { joint: None, error: ProfileError::BadBoundary });
                }
                let (tb, te) = full_sync_phases(spec.shape, &d, &spec.vmax, &spec.amax, spec.duration)
                    .map_err(|error| PtpError { joint: None, error })?;
                d.iter().map(|&di| Profile::with_phases(spec.shape, di, tb, te)).collect()
            }
        };
        Ok(Ptp { from: spec.from.clone(), profiles, sync: spec.sync, shape: spec.shape })
    }

    /// Joints.
    pub fn dof(&self) -> usize {
        self.from.len()
    }

    /// The time the last joint arrives.
    pub fn duration(&self) -> f64 {
        self.profiles.iter().map(Profile::duration).fold(0.0, f64::max)
    }

    /// q, q̇, q̈ at t.
    #[inline]
    pub fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        for (i, p) in self.profiles.iter().enumerate() {
            let (s, v, a) = p.eval(t);
            q[i] = self.from[i] + s;
            qd[i] = v;
            qdd[i] = a;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(sync: Sync) -> PtpSpec {
        PtpSpec {
            from: vec![0.0, 0.0],
            to: vec![2.0, 0.5],
            vmax: vec![1.0, 1.0],
            amax: vec![2.0, 2.0],
            v0: vec![0.0; 2],
            v1: vec![0.0; 2],
            shape: Shape::Trapezoid,
            sync,
            duration: None,
        }
    }

    #[test]
    fn synchronous_moves_end_together() {
        for sync in [Sync::Time, Sync::Full] {
            let m = Ptp::new(&spec(sync)).unwrap();
            let (a, b) = (m.profiles[0].duration(), m.profiles[1].duration());
            assert!((a - b).abs() < 1e-12, "{sync:?}: {a} {b}");
            assert!((a - 2.5).abs() < 1e-12, "{a}");
        }
        let m = Ptp::new(&spec(Sync::Full)).unwrap();
        assert!((m.profiles[0].t1 - m.profiles[1].t1).abs() < 1e-12);
    }
}
