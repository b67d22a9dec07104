//! One-dimensional velocity profiles of a point-to-point move: the ramp profile (Rampenprofil, constant
//! acceleration) and the sine profile (Sinoidenprofil, a = a_m·sin²), each as three phases: a ramp from the
//! start velocity to the cruise velocity, the cruise, and a ramp to the end velocity.
//!
//! The sine ramp covers the same distance as a constant-acceleration ramp with half its peak acceleration:
//! a sine ramp from v₀ to v_c takes 2·|v_c − v₀|/a_m. Every formula below is the trapezoid's with
//! a = a_m / [`Shape::ramp_factor`], which keeps the two shapes in one code path.

use std::f64::consts::PI;

/// The shape of the ramps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Constant acceleration on the ramps (trapezoidal velocity).
    Trapezoid,
    /// a(t) = a_m·sin²(π t / t_ramp): continuous acceleration, no jerk impulses.
    Sine,
}

impl Shape {
    /// Ramp time per unit of velocity change, in units of 1/a_m.
    pub fn ramp_factor(self) -> f64 {
        match self {
            Shape::Trapezoid => 1.0,
            Shape::Sine => 2.0,
        }
    }

    /// The name used in scripts.
    pub fn name(self) -> &'static str {
        match self {
            Shape::Trapezoid => "trapezoid",
            Shape::Sine => "sine",
        }
    }
}

/// Why a profile cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum ProfileError {
    /// A limit that is not positive and finite.
    BadLimit,
    /// A start or end velocity above the velocity limit, or against the direction of the move.
    BadBoundary,
    /// The distance is too short to change from the start to the end velocity at this acceleration.
    TooShort {
        /// the shortest distance that works
        needed: f64,
    },
    /// The duration is shorter than the fastest move.
    DurationTooShort {
        /// the fastest duration
        minimum: f64,
    },
    /// With these boundary velocities the move cannot be slowed down to last this long.
    DurationTooLong {
        /// the longest duration that works
        maximum: f64,
    },
}

/// A 1-D move over `distance` (signed), in three phases of lengths `t1` (ramp), `t2` (cruise), `t3` (ramp).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile {
    /// Ramp shape.
    pub shape: Shape,
    /// +1 or −1: the direction of the move.
    pub sign: f64,
    /// |distance|.
    pub distance: f64,
    /// Start velocity along the direction (≥ 0).
    pub v0: f64,
    /// Cruise velocity along the direction (≥ 0).
    pub vc: f64,
    /// End velocity along the direction (≥ 0).
    pub v1: f64,
    /// Duration of the first ramp.
    pub t1: f64,
    /// Duration of the cruise.
    pub t2: f64,
    /// Duration of the last ramp.
    pub t3: f64,
}

/// Position, velocity and acceleration relative to the start of a ramp from `va` to `vb` lasting `tr`.
#[inline]
fn ramp(shape: Shape, va: f64, vb: f64, tr: f64, t: f64) -> (f64, f64, f64) {
    if tr <= 0.0 {
        return (0.0, vb, 0.0);
    }
    let dv = vb - va;
    match shape {
        Shape::Trapezoid => {
            let a = dv / tr;
            (t * (va + 0.5 * a * t), va + a * t, a)
        }
        Shape::Sine => {
            let x = t / tr;
            let (s, c) = crate::spatial::trig::sin_cos(2.0 * PI * x);
            let pos = va * t + dv * (0.5 * t * x - tr * (1.0 - c) / (4.0 * PI * PI));
            (pos, va + dv * (x - s / (2.0 * PI)), dv / tr * (1.0 - c))
        }
    }
}

impl Profile {
    fn check(vmax: f64, amax: f64) -> Result<(), ProfileError> {
        if !(vmax > 0.0 && vmax.is_finite() && amax > 0.0 && amax.is_finite()) {
            return Err(ProfileError::BadLimit);
        }
        Ok(())
    }

    fn oriented(d: f64, v0: f64, v1: f64) -> Result<(f64, f64, f64, f64), ProfileError> {
        let sign = if d < 0.0 { -1.0 } else { 1.0 };
        let (v0, v1) = (v0 * sign, v1 * sign);
        if v0 < 0.0 || v1 < 0.0 {
            return Err(ProfileError::BadBoundary);
        }
        Ok((sign, d.abs(), v0, v1))
    }

    fn build(shape: Shape, sign: f64, distance: f64, (v0, vc, v1): (f64, f64, f64), a: f64, t2: f64) -> Profile {
        let t1 = (vc - v0).abs() / a;
        let t3 = (vc - v1).abs() / a;
        Profile { shape, sign, distance, v0, vc, v1, t1, t2: t2.max(0.0), t3 }
    }

    /// The fastest move over `d` within |v| ≤ vmax and |a| ≤ amax, from velocity `v0` to `v1` (signed, in the
    /// direction of the move). Reaches vmax if the distance allows, else the triangular profile.
    pub fn fastest(shape: Shape, d: f64, vmax: f64, amax: f64, v0: f64, v1: f64) -> Result<Profile, ProfileError> {
        Self::check(vmax, amax)?;
        let (sign, dist, v0, v1) = Self::oriented(d, v0, v1)?;
        if v0 > vmax * (1.0 + 1e-12) || v1 > vmax * (1.0 + 1e-12) {
            return Err(ProfileError::BadBoundary);
        }
        let a = amax / shape.ramp_factor();
        let ramps = (2.0 * vmax * vmax - v0 * v0 - v1 * v1) / (2.0 * a);
        if ramps <= dist {
            let t2 = (dist - ramps) / vmax;
            return Ok(Self::build(shape, sign, dist, (v0, vmax, v1), a, t2));
        }
        // triangular: the peak velocity that covers exactly the distance
        let vc2 = a * dist + 0.5 * (v0 * v0 + v1 * v1);
        let vc = vc2.sqrt();
        if vc < v0.max(v1) * (1.0 - 1e-12) {
            let needed = (v0 * v0 - v1 * v1).abs() / (2.0 * a);
            return Err(ProfileError::TooShort { needed });
        }
        Ok(Self::build(shape, sign, dist, (v0, vc.max(v0).max(v1), v1), a, 0.0))
    }

    /// A move over `d` lasting exactly `duration`, ramping at `amax` and cruising slower (synchronous PTP).
    pub fn with_duration(
        shape: Shape,
        d: f64,
        duration: f64,
        vmax: f64,
        amax: f64,
        v0: f64,
        v1: f64,
    ) -> Result<Profile, ProfileError> {
        let fastest = Self::fastest(shape, d, vmax, amax, v0, v1)?;
        let minimum = fastest.duration();
        if duration < minimum * (1.0 - 1e-12) {
            return Err(ProfileError::DurationTooShort { minimum });
        }
        let (sign, dist, v0, v1) = Self::oriented(d, v0, v1)?;
        let a = amax / shape.ramp_factor();
        let duration = duration.max(minimum);
        // vc² − (v0 + v1 + aT)·vc + a·d + (v0² + v1²)/2 = 0, the smaller root
        let b = v0 + v1 + a * duration;
        let c = a * dist + 0.5 * (v0 * v0 + v1 * v1);
        let disc = (b * b - 4.0 * c).max(0.0);
        let vc = 0.5 * (b - disc.sqrt());
        let floor = v0.max(v1);
        if vc < floor * (1.0 - 1e-12) {
            // the slowest accelerate–cruise–decelerate move cruises at max(v0, v1)
            let vc = floor;
            let t1 = (vc - v0) / a;
            let t3 = (vc - v1) / a;
            let maximum = if vc > 0.0 {
                t1 + t3 + (dist - (2.0 * vc * vc - v0 * v0 - v1 * v1) / (2.0 * a)) / vc
            } else {
                f64::INFINITY
            };
            return Err(ProfileError::DurationTooLong { maximum });
        }
        let vc = vc.max(floor);
        let t1 = (vc - v0) / a;
        let t3 = (vc - v1) / a;
        Ok(Self::build(shape, sign, dist, (v0, vc, v1), a, duration - t1 - t3))
    }

    /// A rest-to-rest move over `d` with ramps of length `tb` and total `duration` (fully synchronous PTP).
    pub fn with_phases(shape: Shape, d: f64, tb: f64, duration: f64) -> Profile {
        let sign = if d < 0.0 { -1.0 } else { 1.0 };
        let dist = d.abs();
        let cruise = duration - tb;
        let vc = if cruise > 0.0 { dist / cruise } else { 0.0 };
        Profile {
            shape,
            sign,
            distance: dist,
            v0: 0.0,
            vc,
            v1: 0.0,
            t1: tb,
            t2: (duration - 2.0 * tb).max(0.0),
            t3: tb,
        }
    }

    /// The duration of the move.
    pub fn duration(&self) -> f64 {
        self.t1 + self.t2 + self.t3
    }

    /// The peak |acceleration|.
    pub fn peak_acceleration(&self) -> f64 {
        let f = self.shape.ramp_factor();
        let a1 = if self.t1 > 0.0 { f * (self.vc - self.v0).abs() / self.t1 } else { 0.0 };
        let a3 = if self.t3 > 0.0 { f * (self.vc - self.v1).abs() / self.t3 } else { 0.0 };
        a1.max(a3)
    }

    /// The peak |velocity|.
    pub fn peak_velocity(&self) -> f64 {
        self.vc.max(self.v0).max(self.v1)
    }

    /// Distance, velocity and acceleration at time t, clamped to [0, duration]. At the two ends the
    /// acceleration is the one-sided value inside the move (as the Robotics Toolbox reports it).
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        // max/min rather than clamp: a non-finite duration must not panic (the caller reports it)
        let t = t.max(0.0).min(self.duration());
        let (s, v, a) = if t < self.t1 {
            ramp(self.shape, self.v0, self.vc, self.t1, t)
        } else {
            let d1 = 0.5 * (self.v0 + self.vc) * self.t1;
            let t = t - self.t1;
            if t < self.t2 {
                (d1 + self.vc * t, self.vc, 0.0)
            } else {
                let d2 = d1 + self.vc * self.t2;
                let (s, v, a) = ramp(self.shape, self.vc, self.v1, self.t3, (t - self.t2).min(self.t3));
                let end = t - self.t2 >= self.t3;
                (if end { self.distance } else { d2 + s }, v, a)
            }
        };
        (self.sign * s, self.sign * v, self.sign * a)
    }
}

impl Profile {
    /// `base + s(t)`, `v(t)`, `a(t)` at every time of `times`, which must be sorted: each phase is one tight
    /// loop over its run of times (no per-sample phase test; the trapezoid's loops vectorise).
    pub fn sample_sorted(&self, base: f64, times: &[f64], q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let (t1, t12, te) = (self.t1, self.t1 + self.t2, self.duration());
        let k0 = times.partition_point(|&t| t <= 0.0);
        let k1 = times.partition_point(|&t| t < t1).max(k0);
        let k2 = times.partition_point(|&t| t < t12).max(k1);
        let k3 = times.partition_point(|&t| t < te).max(k2);
        let sg = self.sign;
        let fill = |range: std::ops::Range<usize>, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64], t: f64| {
            let (s, v, a) = self.eval(t);
            q[range.clone()].fill(base + s);
            qd[range.clone()].fill(v);
            qdd[range].fill(a);
        };
        fill(0..k0, q, qd, qdd, 0.0);
        let d1 = 0.5 * (self.v0 + self.vc) * self.t1;
        let d2 = d1 + self.vc * self.t2;
        match self.shape {
            Shape::Trapezoid => {
                let a1 = if t1 > 0.0 { (self.vc - self.v0) / t1 } else { 0.0 };
                let a3 = if self.t3 > 0.0 { (self.v1 - self.vc) / self.t3 } else { 0.0 };
                let (v0, vc) = (self.v0, self.vc);
                for k in k0..k1 {
                    let t = times[k];
                    q[k] = base + sg * (t * (v0 + 0.5 * a1 * t));
                    qd[k] = sg * (v0 + a1 * t);
                    qdd[k] = sg * a1;
                }
                for k in k1..k2 {
                    q[k] = base + sg * (d1 + vc * (times[k] - t1));
                    qd[k] = sg * vc;
                    qdd[k] = 0.0;
                }
                for k in k2..k3 {
                    let t = times[k] - t12;
                    q[k] = base + sg * (d2 + t * (vc + 0.5 * a3 * t));
                    qd[k] = sg * (vc + a3 * t);
                    qdd[k] = sg * a3;
                }
            }
            Shape::Sine => {
                let out = (&mut *q, &mut *qd, &mut *qdd);
                let (q, qd, qdd) = out;
                sine_run(
                    self.v0,
                    self.vc,
                    t1,
                    0.0,
                    base,
                    sg,
                    0.0,
                    &times[k0..k1],
                    (&mut q[k0..k1], &mut qd[k0..k1], &mut qdd[k0..k1]),
                );
                for k in k1..k2 {
                    q[k] = base + sg * (d1 + self.vc * (times[k] - t1));
                    qd[k] = sg * self.vc;
                    qdd[k] = 0.0;
                }
                sine_run(
                    self.vc,
                    self.v1,
                    self.t3,
                    t12,
                    base,
                    sg,
                    d2,
                    &times[k2..k3],
                    (&mut q[k2..k3], &mut qd[k2..k3], &mut qdd[k2..k3]),
                );
            }
        }
        fill(k3..times.len(), q, qd, qdd, te);
    }
}

/// A sine ramp from `va` to `vb` over `tr`, starting at time `t0` at distance `d0`, at the given times. On an
/// even time grid sin and cos of 2πτ/t_r advance by one rotation per sample (recomputed every 256 samples,
/// so the rounding stays below 1e-13).
#[allow(clippy::too_many_arguments)]
fn sine_run(
    va: f64,
    vb: f64,
    tr: f64,
    t0: f64,
    base: f64,
    sg: f64,
    d0: f64,
    times: &[f64],
    (q, qd, qdd): (&mut [f64], &mut [f64], &mut [f64]),
) {
    if times.is_empty() || tr <= 0.0 {
        return;
    }
    use crate::spatial::trig::sin_cos;
    let dv = vb - va;
    let w = 2.0 * PI / tr;
    let dt = if times.len() > 1 { (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64 } else { 0.0 };
    let even = times.len() > 2 && times.windows(2).all(|p| ((p[1] - p[0]) - dt).abs() <= 1e-9 * dt.abs().max(1e-300));
    let (sd, cd) = sin_cos(w * dt);
    let (mut sn, mut cs) = (0.0, 1.0);
    // the ramp's constants, so the loop has no division: s = v_a t + Δv (t²/(2t_r) − t_r(1 − cos)/(4π²)),
    // v = v_a + Δv (t/t_r − sin/(2π)), a = Δv/t_r (1 − cos)
    let rate = dv / tr;
    let half_rate = 0.5 * rate;
    let pos_amp = dv * tr / (4.0 * PI * PI);
    let vel_amp = dv / (2.0 * PI);
    let acc_amp = sg * rate;
    for k in 0..times.len() {
        let t = times[k] - t0;
        if !even || k % 256 == 0 {
            (sn, cs) = sin_cos(w * t);
        } else {
            (sn, cs) = (sn * cd + cs * sd, cs * cd - sn * sd);
        }
        let one_c = 1.0 - cs;
        q[k] = base + sg * (d0 + t * (va + half_rate * t) - pos_amp * one_c);
        qd[k] = sg * (va + rate * t - vel_amp * sn);
        qdd[k] = acc_amp * one_c;
    }
}

/// Fully synchronous rest-to-rest timing: the common ramp time `tb` and duration `T` of the fastest move in
/// which every axis ramps for tb, cruises, and brakes for tb, within its own limits. Axis i needs
/// T − tb ≥ dᵢ/vᵢ and (T − tb)·tb ≥ f·dᵢ/aᵢ (f the ramp factor); with u = T − tb the best is
/// u = max(maxᵢ dᵢ/vᵢ, √K), tb = K/u, K = maxᵢ f·dᵢ/aᵢ. With one axis this is its own fastest profile.
/// With `duration` given, the same constraints at that T (the shortest ramps, i.e. the largest u).
pub fn full_sync_phases(
    shape: Shape,
    d: &[f64],
    vmax: &[f64],
    amax: &[f64],
    duration: Option<f64>,
) -> Result<(f64, f64), ProfileError> {
    let f = shape.ramp_factor();
    let mut c: f64 = 0.0;
    let mut k: f64 = 0.0;
    for i in 0..d.len() {
        Profile::check(vmax[i], amax[i])?;
        c = c.max(d[i].abs() / vmax[i]);
        k = k.max(f * d[i].abs() / amax[i]);
    }
    let u = c.max(k.sqrt());
    let tb = if u > 0.0 { k / u } else { 0.0 };
    let fastest = u + tb;
    match duration {
        None => Ok((tb, fastest)),
        Some(t) if t < fastest * (1.0 - 1e-12) => Err(ProfileError::DurationTooShort { minimum: fastest }),
        Some(t) => {
            let t = t.max(fastest);
            let u = 0.5 * (t + (t * t - 4.0 * k).max(0.0).sqrt());
            Ok((t - u, t))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_ramp_integrates_its_velocity() {
        let p = Profile::fastest(Shape::Sine, 1.0, 1.0, 2.0, 0.0, 0.0).unwrap();
        let n = 20000;
        let h = p.duration() / n as f64;
        let mut s = 0.0;
        for k in 0..n {
            s += h * p.eval((k as f64 + 0.5) * h).1;
        }
        assert!((s - 1.0).abs() < 1e-7, "{s}");
        assert!((p.peak_acceleration() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn sorted_sampling_equals_evaluation() {
        for shape in [Shape::Trapezoid, Shape::Sine] {
            let p = Profile::fastest(shape, -2.5, 1.3, 2.1, -0.2, -0.4).unwrap();
            let n = 100_001;
            let times: Vec<f64> = (0..n).map(|k| -0.1 + (p.duration() + 0.2) * k as f64 / (n - 1) as f64).collect();
            let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            p.sample_sorted(1.0, &times, &mut q, &mut qd, &mut qdd);
            for k in 0..n {
                let (s, v, a) = p.eval(times[k]);
                assert!((q[k] - 1.0 - s).abs() < 1e-12, "{shape:?} q at {}", times[k]);
                assert!((qd[k] - v).abs() < 1e-12 && (qdd[k] - a).abs() < 1e-11, "{shape:?} at {}", times[k]);
            }
        }
    }

    #[test]
    fn boundary_velocities_are_kept() {
        let p = Profile::fastest(Shape::Trapezoid, 2.0, 1.0, 1.0, 0.5, 0.25).unwrap();
        assert_eq!(p.eval(0.0).1, 0.5);
        assert_eq!(p.eval(p.duration()).1, 0.25);
        assert!((p.eval(p.duration()).0 - 2.0).abs() < 1e-12);
    }
}
