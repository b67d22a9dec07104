//! Trajectories against closed forms and identities: the phase times and distances of the ramp and sine
//! profiles (also triangular), synchronous and fully synchronous end times and phases, every sample within
//! its limits, continuity at the phase borders, splines through their via points with their end conditions,
//! Bézier curves equal to their Bernstein sums, LIN samples on the line and on the SLERP arc, blends inside
//! their zone with a continuous velocity.

mod common;

use std::f64::consts::PI;

use nalgebra::{UnitQuaternion, Vector3};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use robo_engine::trajectory::{Bezier, Ends, Profile, Ptp, PtpSpec, Sequence, Shape, Spline, Sync, Trajectory};

fn spec(from: Vec<f64>, to: Vec<f64>, vmax: Vec<f64>, amax: Vec<f64>, shape: Shape, sync: Sync) -> PtpSpec {
    let n = from.len();
    PtpSpec { from, to, vmax, amax, v0: vec![0.0; n], v1: vec![0.0; n], shape, sync, duration: None }
}

#[test]
fn trapezoid_phases_match_the_closed_form() {
    // vmax reached: t_a = v/a, t_e = d/v + v/a, ramp distance v²/(2a)
    let (d, v, a) = (2.0, 0.8, 1.5);
    let p = Profile::fastest(Shape::Trapezoid, d, v, a, 0.0, 0.0).unwrap();
    assert!((p.t1 - v / a).abs() < 1e-15);
    assert!((p.duration() - (d / v + v / a)).abs() < 1e-14);
    assert!((p.eval(v / a).0 - v * v / (2.0 * a)).abs() < 1e-14);
    assert!((p.eval(p.duration() - v / a).0 - (d - v * v / (2.0 * a))).abs() < 1e-14);
    // triangular: peak √(d a), t_e = 2√(d/a)
    let p = Profile::fastest(Shape::Trapezoid, 0.5, 10.0, 2.0, 0.0, 0.0).unwrap();
    assert!((p.peak_velocity() - (0.5f64 * 2.0).sqrt()).abs() < 1e-15);
    assert!((p.duration() - 2.0 * (0.5f64 / 2.0).sqrt()).abs() < 1e-15);
    assert_eq!(p.t2, 0.0);
    // negative moves mirror positive ones
    let q = Profile::fastest(Shape::Trapezoid, -0.5, 10.0, 2.0, 0.0, 0.0).unwrap();
    assert_eq!(q.eval(0.3).0, -p.eval(0.3).0);
}

#[test]
fn sine_phases_match_the_lecture() {
    // t_b = 2 v_m / a_m, t_e = s_e / v_m + t_b, and in the ramp s(t) = a_m (t²/4 − t_b²/(8π²)(1 − cos(2πt/t_b)))
    let (d, v, a) = (3.0, 1.0, 2.0);
    let p = Profile::fastest(Shape::Sine, d, v, a, 0.0, 0.0).unwrap();
    let tb = 2.0 * v / a;
    assert!((p.t1 - tb).abs() < 1e-15);
    assert!((p.duration() - (d / v + tb)).abs() < 1e-14);
    for k in 0..=20 {
        let t = tb * k as f64 / 20.0;
        let s = a * (t * t / 4.0 - tb * tb / (8.0 * PI * PI) * (1.0 - (2.0 * PI * t / tb).cos()));
        let (got, vel, acc) = p.eval(t);
        assert!((got - s).abs() < 1e-13, "t = {t}: {got} vs {s}");
        assert!((vel - a * (t / 2.0 - tb / (4.0 * PI) * (2.0 * PI * t / tb).sin())).abs() < 1e-13);
        assert!((acc - a * (PI * t / tb).sin().powi(2)).abs() < 1e-13);
    }
    // triangular: v_m = √(s_e a_m / 2)
    let p = Profile::fastest(Shape::Sine, 0.2, 10.0, 2.0, 0.0, 0.0).unwrap();
    assert!((p.peak_velocity() - (0.2f64 * 2.0 / 2.0).sqrt()).abs() < 1e-15);
    assert!((p.peak_acceleration() - 2.0).abs() < 1e-12);
}

#[test]
fn synchronous_ends_together_with_the_slower_joints_cruising_slower() {
    let s = spec(
        vec![0.0, 0.0, 1.0],
        vec![2.0, 0.5, 0.0],
        vec![1.0, 1.0, 2.0],
        vec![2.0, 1.0, 4.0],
        Shape::Trapezoid,
        Sync::Time,
    );
    let m = Ptp::new(&s).unwrap();
    let te = 2.0 / 1.0 + 1.0 / 2.0; // joint 1 leads
    for p in &m.profiles {
        assert!((p.duration() - te).abs() < 1e-12);
    }
    // joint 2 keeps amax = 1 and cruises at v = (a·te − √(a²te² − 4ad))/2
    let (a, d) = (1.0, 0.5);
    let v = (a * te - ((a * te) * (a * te) - 4.0 * a * d).sqrt()) / 2.0;
    assert!((m.profiles[1].vc - v).abs() < 1e-12);
    assert!((m.profiles[1].peak_acceleration() - a).abs() < 1e-12);
}

#[test]
fn fully_synchronous_shares_the_phases() {
    let s = spec(vec![0.0, 0.0], vec![2.0, -1.5], vec![1.0, 1.0], vec![2.0, 0.5], Shape::Trapezoid, Sync::Full);
    let m = Ptp::new(&s).unwrap();
    let (p, q) = (&m.profiles[0], &m.profiles[1]);
    assert!((p.t1 - q.t1).abs() < 1e-15 && (p.t3 - q.t3).abs() < 1e-15 && (p.duration() - q.duration()).abs() < 1e-15);
    // closed form: u = max(dᵢ/vᵢ, √maxᵢ(dᵢ/aᵢ)) = max(2, √3), tb = 3/u, T = u + tb
    let u = 2.0f64.max(3.0f64.sqrt());
    assert!((p.t1 - 3.0 / u).abs() < 1e-14);
    assert!((p.duration() - (u + 3.0 / u)).abs() < 1e-14);
    // a straight line in joint space: q2/q1 constant
    for k in 1..10 {
        let t = p.duration() * k as f64 / 10.0;
        let mut q = [0.0; 2];
        m.eval(t, &mut q, &mut [0.0; 2], &mut [0.0; 2]);
        assert!((q[1] / q[0] + 0.75).abs() < 1e-12);
    }
}

#[test]
fn every_sample_is_within_its_limits_and_continuous() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for case in 0..300 {
        let n = 1 + case % 6;
        let from: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
        let to: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
        let vmax: Vec<f64> = (0..n).map(|_| rng.random_range(0.2..3.0)).collect();
        let amax: Vec<f64> = (0..n).map(|_| rng.random_range(0.2..10.0)).collect();
        let shape = if case % 2 == 0 { Shape::Trapezoid } else { Shape::Sine };
        let sync = [Sync::None, Sync::Time, Sync::Full][case % 3];
        let m = Ptp::new(&spec(from.clone(), to.clone(), vmax.clone(), amax.clone(), shape, sync)).unwrap();
        let te = m.duration();
        let traj = Trajectory::Ptp(m.clone());
        let times: Vec<f64> = (0..=2000).map(|k| te * k as f64 / 2000.0).collect();
        let cols = traj.sample_at(&times).unwrap();
        for i in 0..n {
            for (v, a) in cols[n + i].iter().zip(&cols[2 * n + i]) {
                assert!(v.abs() <= vmax[i] * (1.0 + 1e-9) + 1e-12, "case {case} joint {i}: velocity");
                assert!(a.abs() <= amax[i] * (1.0 + 1e-9) + 1e-12, "case {case} joint {i}: acceleration");
            }
            assert!((cols[i][0] - from[i]).abs() < 1e-12 && (cols[i][times.len() - 1] - to[i]).abs() < 1e-12);
            // position and velocity continuous at the phase borders
            let p = &m.profiles[i];
            for border in [p.t1, p.t1 + p.t2] {
                let (e, h) = (1e-9, 1e-9);
                let (a, b) = (p.eval(border - e), p.eval(border + h));
                assert!((a.0 - b.0).abs() < 1e-8, "case {case}: position jumps at {border}");
                assert!((a.1 - b.1).abs() < 1e-7, "case {case}: velocity jumps at {border}");
            }
        }
    }
}

#[test]
fn durations_that_cannot_be_met_are_errors_and_longer_ones_are_met() {
    let mut s = spec(vec![0.0], vec![1.0], vec![1.0], vec![1.0], Shape::Trapezoid, Sync::Time);
    s.duration = Some(1.5); // the fastest is 2 s
    assert!(Ptp::new(&s).is_err());
    // with sync none a duration is a bound: met as fast as possible, or refused
    s.sync = Sync::None;
    s.duration = Some(3.0);
    assert!((Ptp::new(&s).unwrap().duration() - 2.0).abs() < 1e-12);
    s.duration = Some(1.5);
    assert!(Ptp::new(&s).is_err());
    for sync in [Sync::Time, Sync::Full] {
        s.sync = sync;
        s.duration = Some(3.0);
        let m = Ptp::new(&s).unwrap();
        assert!((m.duration() - 3.0).abs() < 1e-12);
        assert!(m.profiles[0].peak_acceleration() <= 1.0 + 1e-12 && m.profiles[0].peak_velocity() <= 1.0 + 1e-12);
    }
}

#[test]
fn boundary_velocities_are_met() {
    let mut s = spec(vec![0.0, 0.0], vec![2.0, 1.0], vec![1.0, 1.0], vec![1.0, 1.0], Shape::Trapezoid, Sync::Time);
    s.v0 = vec![0.5, 0.2];
    s.v1 = vec![0.3, 0.0];
    let m = Ptp::new(&s).unwrap();
    let (mut q, mut qd, mut qdd) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    m.eval(0.0, &mut q, &mut qd, &mut qdd);
    assert_eq!(qd, [0.5, 0.2]);
    m.eval(m.duration(), &mut q, &mut qd, &mut qdd);
    assert!(
        (qd[0] - 0.3).abs() < 1e-12 && qd[1].abs() < 1e-12 && (q[0] - 2.0).abs() < 1e-12 && (q[1] - 1.0).abs() < 1e-12
    );
    assert!((m.profiles[0].duration() - m.profiles[1].duration()).abs() < 1e-12);
}

#[test]
fn splines_pass_through_their_points_with_their_end_conditions() {
    let times = [0.0, 1.0, 2.5, 3.0, 5.0];
    let pts: Vec<Vec<f64>> = vec![vec![0.0, 1.0], vec![1.0, -1.0], vec![0.5, 2.0], vec![2.0, 0.0], vec![-1.0, 1.0]];
    for ends in [Ends::Clamped(vec![0.5, -0.5], vec![0.0, 1.0]), Ends::Natural] {
        let s = Spline::new(&times, &pts, &ends).unwrap();
        let ev = |t: f64| {
            let (mut q, mut qd, mut qdd) = ([0.0; 2], [0.0; 2], [0.0; 2]);
            s.eval(t, &mut q, &mut qd, &mut qdd);
            (q, qd, qdd)
        };
        for (t, p) in times.iter().zip(&pts) {
            let (q, _, _) = ev(*t);
            assert!((q[0] - p[0]).abs() < 1e-13 && (q[1] - p[1]).abs() < 1e-13);
        }
        // C² at the inner knots
        for t in &times[1..4] {
            let (a, b) = (ev(t - 1e-9), ev(t + 1e-9));
            for c in 0..2 {
                assert!((a.1[c] - b.1[c]).abs() < 1e-7 && (a.2[c] - b.2[c]).abs() < 1e-6, "not C² at {t}");
            }
        }
        let (_, v0, a0) = ev(0.0);
        let (_, v1, a1) = ev(5.0);
        match &ends {
            Ends::Clamped(va, vb) => {
                assert!((v0[0] - va[0]).abs() < 1e-13 && (v0[1] - va[1]).abs() < 1e-13);
                assert!((v1[0] - vb[0]).abs() < 1e-13 && (v1[1] - vb[1]).abs() < 1e-13);
            }
            Ends::Natural => assert!(a0.iter().chain(a1.iter()).all(|x| x.abs() < 1e-13)),
        }
        // velocity is the derivative of position
        let h = 1e-6;
        let (qa, _, _) = ev(1.7 - h);
        let (qb, v, _) = ev(1.7 + h);
        let (_, vm, _) = ev(1.7);
        assert!(((qb[0] - qa[0]) / (2.0 * h) - vm[0]).abs() < 1e-7, "{v:?}");
    }
}

#[test]
fn bezier_equals_its_bernstein_sum_and_splits_into_halves() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for degree in 0..9 {
        let b =
            Bezier { points: (0..=degree).map(|_| (0..3).map(|_| rng.random_range(-1.0..1.0)).collect()).collect() };
        for k in 0..=10 {
            let u = k as f64 / 10.0;
            let (a, c) = (b.eval(u), b.eval_bernstein(u));
            assert!(a.iter().zip(&c).all(|(x, y)| (x - y).abs() < 1e-14), "degree {degree} at {u}");
        }
        let (l, r) = b.split(0.3);
        for k in 0..=10 {
            let u = k as f64 / 10.0;
            let (x, y) = (l.eval(u), b.eval(0.3 * u));
            assert!(x.iter().zip(&y).all(|(p, q)| (p - q).abs() < 1e-14));
            let (x, y) = (r.eval(u), b.eval(0.3 + 0.7 * u));
            assert!(x.iter().zip(&y).all(|(p, q)| (p - q).abs() < 1e-14));
        }
        // the derivative curve is the derivative
        let d = b.derivative();
        let h = 1e-6;
        let fd: Vec<f64> = b.eval(0.4 + h).iter().zip(b.eval(0.4 - h)).map(|(p, q)| (p - q) / (2.0 * h)).collect();
        assert!(fd.iter().zip(d.eval(0.4)).all(|(p, q)| (p - q).abs() < 1e-7));
    }
}

#[test]
fn bezier_in_the_language_equals_the_bernstein_sum() {
    let out = common::run_ok(
        "let P = [[0, 0], [1, 2], [3, 2], [4, 0]]\nlet b = bezier(P)\nlet u = 0.37\nlet s = bernstein(0, 3, u) * P[1, :] + bernstein(1, 3, u) * P[2, :] + bernstein(2, 3, u) * P[3, :] + bernstein(3, 3, u) * P[4, :]\ncheck b(u) ≈ s tol 1e-14\nprint(\"ok\")\n",
    );
    assert!(out.contains("ok"));
}

#[test]
fn lin_samples_lie_on_the_line_and_the_slerp_arc() {
    use robo_engine::kinematics::fk::fk_unchecked;
    let out = common::eval_json(
        "use \"robots/puma560\"\nlet T0 = fk(puma560, puma560.qn)\nlet T1 = trans(0.05, 0.2, 0.1) * T0 * roty(0.4)\nlet m = lin(puma560, from: puma560.qn, to: T1, v: 0.3, a: 2)\nsample(m, n: 200).data",
    );
    let robot = common::stdlib_robot("puma560");
    let rows = out.as_array().unwrap();
    let q_of = |row: &serde_json::Value| -> Vec<f64> {
        row.as_array().unwrap()[1..7].iter().map(|x| x.as_f64().unwrap()).collect()
    };
    let (first, last) = (fk_unchecked(&robot, &q_of(&rows[0])), fk_unchecked(&robot, &q_of(&rows[rows.len() - 1])));
    let (p0, p1) = (first.translation.vector, last.translation.vector);
    let dir = (p1 - p0).normalize();
    let (r0, r1) =
        (UnitQuaternion::from_rotation_matrix(&first.rotation), UnitQuaternion::from_rotation_matrix(&last.rotation));
    for row in rows {
        let pose = fk_unchecked(&robot, &q_of(row));
        let p = pose.translation.vector;
        let along = (p - p0).dot(&dir);
        let off: Vector3<f64> = (p - p0) - dir * along;
        assert!(off.norm() < 1e-9, "off the line by {}", off.norm());
        let s = along / (p1 - p0).norm();
        let want = r0.slerp(&r1, s);
        let got = UnitQuaternion::from_rotation_matrix(&pose.rotation);
        assert!(got.angle_to(&want) < 1e-9, "off the SLERP arc by {}", got.angle_to(&want));
    }
}

#[test]
fn blends_stay_in_their_zone_with_a_continuous_velocity() {
    let a = Trajectory::Ptp(
        Ptp::new(&spec(vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0; 2], vec![2.0; 2], Shape::Trapezoid, Sync::Full))
            .unwrap(),
    );
    let b = Trajectory::Ptp(
        Ptp::new(&spec(vec![1.0, 0.0], vec![1.0, 1.0], vec![1.0; 2], vec![2.0; 2], Shape::Trapezoid, Sync::Full))
            .unwrap(),
    );
    let stop = Sequence::new(vec![a.clone(), b.clone()], 0.0).unwrap();
    let zone = 0.2;
    let seq = Sequence::new(vec![a, b], zone).unwrap();
    let (t_stop, t_blend) = (Trajectory::Sequence(stop).duration(), Trajectory::Sequence(seq.clone()).duration());
    assert!(t_blend < t_stop, "blending saves time: {t_blend} vs {t_stop}");
    let m = Trajectory::Sequence(seq);
    let corner = [1.0, 0.0];
    let n = 4000;
    let times: Vec<f64> = (0..=n).map(|k| t_blend * k as f64 / n as f64).collect();
    let cols = m.sample_at(&times).unwrap();
    let mut min_dist = f64::INFINITY;
    for k in 0..=n {
        let (x, y) = (cols[0][k], cols[1][k]);
        let d = ((x - corner[0]).powi(2) + (y - corner[1]).powi(2)).sqrt();
        min_dist = min_dist.min(d);
        // off the two straight legs only inside the zone
        let on_legs = y.abs() < 1e-9 || (x - 1.0).abs() < 1e-9;
        assert!(on_legs || d <= zone * (1.0 + 1e-9), "t = {}: off the path outside the zone ({d})", times[k]);
        if k > 0 {
            // velocity continuous: consecutive samples differ by about q̈·dt
            let dt = times[k] - times[k - 1];
            for j in 0..2 {
                assert!(
                    (cols[2 + j][k] - cols[2 + j][k - 1]).abs() <= 2.0 * 2.0 * dt + 1e-9,
                    "velocity jumps at {}",
                    times[k]
                );
            }
        }
    }
    assert!(min_dist > 1e-3, "the blend cuts the corner");
}

#[test]
fn circ_runs_on_the_circle_through_its_three_points() {
    use robo_engine::model::chain::Iso;
    use robo_engine::trajectory::{PathLimits, Segment};
    let (a, b, c) = (Vector3::new(0.5, 0.1, 0.3), Vector3::new(0.6, 0.25, 0.35), Vector3::new(0.45, 0.4, 0.3));
    let r0 = nalgebra::Rotation3::from_euler_angles(0.1, 0.2, 0.3);
    let r1 = nalgebra::Rotation3::from_euler_angles(-0.2, 0.4, 0.1);
    let from = Iso::from_parts(a.into(), r0);
    let to = Iso::from_parts(c.into(), r1);
    let lim = PathLimits { v: 0.3, a: 1.0, w: f64::INFINITY, dw: f64::INFINITY };
    let seg = Segment::arc(&from, &b, &to, &lim).unwrap();
    // the circumcentre is equidistant from the three points
    let n = 2000;
    let pts: Vec<Vector3<f64>> =
        (0..=n).map(|k| seg.eval(seg.duration() * k as f64 / n as f64).pose.translation.vector).collect();
    let normal = (b - a).cross(&(c - a)).normalize();
    let mut nearest_via = f64::INFINITY;
    // centre from three samples of the path: it must be the same for all
    let centre = {
        let (u, v) = (b - a, c - a);
        let w = u.cross(&v);
        a + (v.cross(&w) * u.norm_squared() + w.cross(&u) * v.norm_squared()) / (2.0 * w.norm_squared())
    };
    let radius = (a - centre).norm();
    for p in &pts {
        assert!(((p - centre).norm() - radius).abs() < 1e-12, "off the circle");
        assert!((p - a).dot(&normal).abs() < 1e-12, "off the plane");
        nearest_via = nearest_via.min((p - b).norm());
    }
    assert!(nearest_via < radius * 2.0 * PI / n as f64, "does not pass the via point: {nearest_via}");
    assert!((pts[0] - a).norm() < 1e-15 && (pts[n] - c).norm() < 1e-12);
    // the speed along the arc keeps to v, and the velocity is the derivative of the position
    for k in 1..n {
        let t = seg.duration() * k as f64 / n as f64;
        let pt = seg.eval(t);
        assert!(pt.twist.fixed_rows::<3>(0).norm() <= 0.3 * (1.0 + 1e-9));
        let h = 1e-6;
        let fd = (seg.eval(t + h).pose.translation.vector - seg.eval(t - h).pose.translation.vector) / (2.0 * h);
        assert!((fd - pt.twist.fixed_rows::<3>(0)).norm() < 1e-8);
    }
    // orientation: SLERP from start to end
    assert!(seg.end().rotation.angle_to(&r1) < 1e-12);
}

#[test]
fn plots_show_the_profiles_and_the_tool_path_of_robot_moves() {
    let dir = common::empty_dir("traj-plots");
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (dir.join("free.svg"), dir.join("lin.svg"));
    common::run_ok(&format!(
        "use \"robots/puma560\"\nlet T0 = fk(puma560, puma560.qn)\nplot(ptp(from: [0, 0], to: [1, 2], vmax: 1, amax: 2), \"{}\")\nplot(lin(puma560, from: puma560.qn, to: trans(0, 0.1, 0.1) * T0, v: 0.2, a: 1), \"{}\")\n",
        a.display(),
        b.display()
    ));
    let (free, lin) = (std::fs::read_to_string(&a).unwrap(), std::fs::read_to_string(&b).unwrap());
    for svg in [&free, &lin] {
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>"));
    }
    // panels labelled with the units of the joints: a curve of coordinates, or an all-revolute arm's radians
    for panel in ["coordinates", "velocity (per s)", "acceleration (per s²)"] {
        assert!(free.contains(panel), "missing panel {panel}");
    }
    for panel in ["q (rad)", "q̇ (rad/s)", "q̈ (rad/s²)"] {
        assert!(lin.contains(panel), "missing panel {panel}");
    }
    assert!(lin.contains(">start<") && lin.contains(">end<"), "the tool path's marks have a legend");
    assert!(!free.contains("tool path"), "a move without a robot has no tool path");
    // a simulation: its title says what was simulated, the set-point is dashed
    let sim = dir.join("sim.svg");
    common::run_ok(&format!(
        "use \"robots/puma560\"\nlet s = simulate(puma560, from: puma560.qz, for: 0.2s, dt: 1ms, control: pd_gravity(kp: 50, kd: 10, target: puma560.qr))\nplot(s, \"{}\")\n",
        sim.display()
    ));
    let sim = std::fs::read_to_string(&sim).unwrap();
    assert!(sim.contains("simulation of puma560 under pd_gravity("), "title");
    assert_eq!(sim.matches("stroke-dasharray").count(), 6, "one dashed set-point line per joint");
    assert!(sim.contains("τ (N·m)"));
    // a spatial path: the top and the side view
    assert!(lin.contains("tool path, top view") && lin.contains("tool path, side view"));
    assert_eq!(lin.matches("<polyline").count(), 6 * 3 + 2, "one line per joint and panel, one per view");
}

#[test]
fn angular_limits_pace_a_pure_reorientation() {
    use robo_engine::model::chain::Iso;
    use robo_engine::trajectory::{PathLimits, Segment};
    let from = Iso::identity();
    let to = Iso::from_parts(nalgebra::Translation3::identity(), nalgebra::Rotation3::from_euler_angles(0.0, 0.0, 1.2));
    let (w, dw) = (0.5, 2.0);
    let seg = Segment::line(&from, &to, &PathLimits { v: 1.0, a: 1.0, w, dw }).unwrap();
    // the trapezoid over the angle: θ/w + w/dw
    assert!((seg.duration() - (1.2 / w + w / dw)).abs() < 1e-12);
    for k in 0..=200 {
        let pt = seg.eval(seg.duration() * k as f64 / 200.0);
        assert!(pt.twist.fixed_rows::<3>(3).norm() <= w * (1.0 + 1e-12));
        assert!(pt.accel.fixed_rows::<3>(3).norm() <= dw * (1.0 + 1e-12));
        assert!(pt.twist.fixed_rows::<3>(0).norm() == 0.0);
    }
}

#[test]
fn the_arm_plot_draws_each_frame_once() {
    let dir = common::empty_dir("arm-plot");
    std::fs::create_dir_all(&dir).unwrap();
    let (plain, tooled) = (dir.join("plain.svg"), dir.join("tool.svg"));
    common::run_ok(&format!(
        "use \"robots/planar2\"\nplot(planar2, [30deg, 45deg], \"{}\")\nrobot p2t from planar2 {{\n  tool trans(0.2, 0, 0)\n}}\nplot(p2t, [30deg, 45deg], \"{}\")\n",
        plain.display(),
        tooled.display()
    ));
    let x_axes = |p: &std::path::Path| {
        std::fs::read_to_string(p).unwrap().matches(r##"stroke="#cc0000" stroke-width="1.5""##).count()
    };
    // frames 0, 1, 2: the tool frame is frame 2 and is not drawn again
    assert_eq!(x_axes(&plain), 3);
    // a tool offset is a frame of its own
    assert_eq!(x_axes(&tooled), 4);
}

#[test]
fn arm_plots_draw_the_velocity_or_force_ellipse_and_its_projections() {
    let dir = common::empty_dir("ellipse-plot");
    std::fs::create_dir_all(&dir).unwrap();
    let file = |n: &str| dir.join(n).display().to_string();
    let out = common::run_ok(&format!(
        "use \"robots/planar2\"\nuse \"robots/puma560\"\nplot(planar2, [30deg, 45deg], \"{}\")\nplot(planar2, [30deg, 45deg], \"{}\", ellipse: \"force\")\nplot(puma560, puma560.qn, \"{}\")\nplot(planar2, [30deg, 45deg], \"{}\", ellipse: \"none\")\nellipsoid(planar2, [30deg, 45deg])[1]\n",
        file("v.svg"),
        file("f.svg"),
        file("p.svg"),
        file("n.svg")
    ));
    // rx, ry and the rotation of the one ellipse in a plot
    let ellipse = |n: &str| -> (f64, f64, f64) {
        let svg = std::fs::read_to_string(dir.join(n)).unwrap();
        let e = &svg[svg.find("<ellipse").expect("an ellipse")..];
        let attr = |a: &str| -> f64 {
            let s = &e[e.find(&format!("{a}=\"")).unwrap() + a.len() + 2..];
            s[..s.find(['"', ' ']).unwrap()].parse().unwrap()
        };
        let rot = &e[e.find("rotate(").unwrap() + 7..];
        (attr("rx"), attr("ry"), rot[..rot.find(' ').unwrap()].parse().unwrap())
    };
    let (v, f) = (ellipse("v.svg"), ellipse("f.svg"));
    // the radii ratio is σ₁/σ₂ of the x–y Jacobian, as `ellipsoid` gives it
    let radii: Vec<f64> = out
        .lines()
        .last()
        .unwrap()
        .split(" = ")
        .nth(1)
        .unwrap()
        .split(['[', ']', ','])
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let ratio = |e: (f64, f64, f64)| e.0.max(e.1) / e.0.min(e.1);
    assert!((ratio(v) - radii[0] / radii[1]).abs() < 1e-2 * ratio(v), "{v:?} vs {radii:?}");
    // the force ellipse has the reciprocal radii on the same axes: the same shape turned by 90°
    assert!((ratio(f) - ratio(v)).abs() < 1e-2 * ratio(v));
    let turn = (f.2 - v.2).rem_euclid(180.0);
    assert!((turn - 90.0).abs() < 0.5, "turned by {turn}°");
    let puma = std::fs::read_to_string(dir.join("p.svg")).unwrap();
    assert_eq!(puma.matches("velocity ellipsoid, projected").count(), 2, "one projection per view");
    assert!(!std::fs::read_to_string(dir.join("n.svg")).unwrap().contains("<ellipse"));
}
