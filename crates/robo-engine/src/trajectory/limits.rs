//! Where a sampled move leaves a robot's limits: joint positions, velocities and accelerations, as intervals
//! of sample times with the worst value in each.

use crate::model::Robot;

/// Which limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// q outside its limits
    Position,
    /// |q̇| above vmax
    Velocity,
    /// |q̈| above amax
    Acceleration,
}

/// One run of consecutive samples over one limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Excursion {
    /// The joint (0-based).
    pub joint: usize,
    /// Which limit.
    pub quantity: Quantity,
    /// First and last sample time over the limit.
    pub from: f64,
    /// Last sample time over the limit.
    pub to: f64,
    /// The value at the worst sample.
    pub worst_value: f64,
    /// By how much it exceeds the limit there.
    pub excess: f64,
}

/// By how much a sample is over its limit, if it is.
type Over = dyn Fn(f64) -> Option<f64>;

/// The excursions of samples `cols` (q₁…qₙ, q̇₁…q̇ₙ, q̈₁…q̈ₙ, each over `times`) beyond the robot's limits,
/// per joint in the order position, velocity, acceleration. `vmax` and `amax` replace the robot's own
/// rate limits when given. Positions within 1e-9 of a limit and rates within a relative 1e-9 count as inside.
pub fn excursions(
    robot: &Robot,
    times: &[f64],
    cols: &[Vec<f64>],
    vmax: Option<&[f64]>,
    amax: Option<&[f64]>,
) -> Vec<Excursion> {
    let n = robot.n();
    let mut out = Vec::new();
    for (i, joint) in robot.joints.iter().enumerate() {
        let lim = joint.limits;
        let v = vmax.map(|v| v[i]).or(joint.vmax);
        let a = amax.map(|a| a[i]).or(joint.amax);
        let position = move |x: f64| {
            lim.and_then(|(lo, hi)| {
                if x < lo - 1e-9 {
                    Some(lo - x)
                } else if x > hi + 1e-9 {
                    Some(x - hi)
                } else {
                    None
                }
            })
        };
        let rate = |l: Option<f64>| move |x: f64| l.and_then(|l| (x.abs() > l * (1.0 + 1e-9)).then_some(x.abs() - l));
        let (velocity, acceleration) = (rate(v), rate(a));
        let checks: [(Quantity, &Vec<f64>, &Over); 3] = [
            (Quantity::Position, &cols[i], &position),
            (Quantity::Velocity, &cols[n + i], &velocity),
            (Quantity::Acceleration, &cols[2 * n + i], &acceleration),
        ];
        for (quantity, col, over) in checks {
            let mut k = 0;
            while k < col.len() {
                let Some(first_excess) = over(col[k]) else {
                    k += 1;
                    continue;
                };
                let first = k;
                let mut worst = (k, first_excess);
                while let Some(e) = col.get(k).and_then(|&x| over(x)) {
                    if e > worst.1 {
                        worst = (k, e);
                    }
                    k += 1;
                }
                out.push(Excursion {
                    joint: i,
                    quantity,
                    from: times[first],
                    to: times[k - 1],
                    worst_value: col[worst.0],
                    excess: worst.1,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dh::{robot_from_dh, Convention, DhRow};
    use crate::model::{Iso, JointKind};

    #[test]
    fn runs_over_a_limit_are_found_with_their_worst_sample() {
        let row = DhRow {
            theta: 0.0,
            d: 0.0,
            a: 1.0,
            alpha: 0.0,
            joint: Some(JointKind::Revolute),
            name: "q1".into(),
            limits: Some((-1.0, 1.0)),
            vmax: Some(2.0),
            amax: None,
        };
        let robot = robot_from_dh("r", Convention::Standard, &[row], Iso::identity(), Iso::identity()).unwrap();
        let times = [0.0, 1.0, 2.0, 3.0, 4.0];
        let q = vec![0.0, 1.5, 1.2, 0.5, -1.1];
        let qd = vec![0.0, 2.0, 3.0, 0.0, 0.0];
        let qdd = vec![100.0; 5];
        let found = excursions(&robot, &times, &[q, qd, qdd], None, None);
        assert_eq!(found.len(), 3, "{found:?}");
        assert_eq!((found[0].from, found[0].to, found[0].worst_value), (1.0, 2.0, 1.5));
        assert!((found[0].excess - 0.5).abs() < 1e-12);
        assert_eq!((found[1].from, found[1].to), (4.0, 4.0));
        assert!((found[1].excess - 0.1).abs() < 1e-12);
        assert_eq!((found[2].quantity, found[2].from, found[2].excess), (Quantity::Velocity, 2.0, 1.0));
        // a given vmax replaces the robot's; no acceleration limit means none is checked
        let found = excursions(
            &robot,
            &times,
            &[vec![0.0; 5], vec![0.0, 2.0, 3.0, 0.0, 0.0], vec![100.0; 5]],
            Some(&[2.5]),
            None,
        );
        assert_eq!(found.len(), 1);
        assert!((found[0].excess - 0.5).abs() < 1e-12);
    }
}
