//! Forward dynamics by the articulated-body algorithm (Featherstone, "Rigid Body Dynamics Algorithms", §7.3):
//! O(n) in the joints, against the O(n³) of the mass matrix and its factorisation. Three passes over the
//! chain: velocities and bias forces outwards, articulated inertias inwards, accelerations outwards.
//!
//! Everything is in world-origin Plücker coordinates, as in the CRBA: a motion is [ω; v] with v the
//! velocity of the body point at the world origin, a force [n; f] with n about the origin. Then an
//! articulated inertia passes to the parent unchanged (no transform between bodies), and only the joint
//! axes S_i = [z_i; o_i × z_i] (revolute) or [0; z_i] (prismatic) move with q: Ṡ_i = v_i × S_i.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::DynamicsError;
use crate::model::Robot;

/// One body's records between the passes.
#[derive(Clone, Copy, Default)]
struct Record {
    /// The joint's motion subspace.
    s: Vector6<f64>,
    /// The velocity-product acceleration v × S q̇.
    c: Vector6<f64>,
    /// Articulated inertia.
    ia: Matrix6<f64>,
    /// Articulated bias force.
    pa: Vector6<f64>,
    /// Iᴬ S, Sᵀ Iᴬ S (+ the drive's reflected inertia), τ − Sᵀ pᴬ (− the drive's friction).
    u: Vector6<f64>,
    d: f64,
    tu: f64,
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Vec<Record>> = const { std::cell::RefCell::new(Vec::new()) };
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

fn six(a: Vector3<f64>, b: Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

fn halves(v: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]))
}

/// The motion cross product v × m.
fn cross_motion(v: &Vector6<f64>, m: &Vector6<f64>) -> Vector6<f64> {
    let ((w, vl), (mw, mv)) = (halves(v), halves(m));
    six(w.cross(&mw), w.cross(&mv) + vl.cross(&mw))
}

/// The force cross product v ×* f.
fn cross_force(v: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let ((w, vl), (n, fl)) = (halves(v), halves(f));
    six(w.cross(&n) + vl.cross(&fl), w.cross(&fl))
}

/// q̈ for torques τ at (q, q̇) by the articulated-body algorithm. `drives` includes motor inertia and
/// friction where given; `gravity` replaces the robot's.
pub fn aba(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    drives: bool,
    gravity: Option<Vector3<f64>>,
) -> Result<Vec<f64>, DynamicsError> {
    super::fdyn::fdyn_with(robot, q, qd, tau, drives, gravity, super::fdyn::Method::Aba)
}

/// [`aba`] into a caller's slice (sizes checked by the caller; no allocation after the first call on a
/// thread).
pub fn aba_into(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    drives: bool,
    gravity: Option<Vector3<f64>>,
    qdd: &mut [f64],
) -> Result<(), DynamicsError> {
    #[cfg(target_arch = "x86_64")]
    if crate::spatial::trig::has_fma() {
        let n = robot.n();
        let g = gravity.unwrap_or(robot.gravity);
        let motion = wide::Motion { q: &q[..n], qd: &qd[..n], tau: &tau[..n], gravity: [g.x, g.y, g.z], drives };
        // SAFETY: the CPU has FMA and AVX2 (checked just above)
        return unsafe { wide::aba(robot, &motion, &mut qdd[..n]) };
    }
    aba_matrices(robot, q, qd, tau, drives, gravity, qdd)
}

#[cfg(target_arch = "x86_64")]
thread_local! {
    static WIDE: std::cell::RefCell<Vec<wide::Record>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The same algorithm on nalgebra's 6-vectors and 6×6 matrices: the kernel for CPUs without AVX2 and FMA,
/// and the reference the four-lane kernel is tested against.
fn aba_matrices(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    drives: bool,
    gravity: Option<Vector3<f64>>,
    qdd: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = robot.n();
    let chain = robot.zbodies();
    let g = gravity.unwrap_or(robot.gravity);
    let links = robot.links();
    super::small::with_scratch(&SCRATCH, n, |st| {
        // outwards: the body frames in the world, velocities, rigid inertias about the origin, bias forces
        let (mut rot, mut origin) = (Matrix3::identity(), Vector3::zeros());
        let mut v = Vector6::zeros();
        for (i, b) in chain.iter().enumerate() {
            let x = q[i] + b.offset;
            let rows = Matrix3::from_fn(|r, c| b.rows[r][c]);
            let pos = Vector3::new(b.pos[0], b.pos[1], b.pos[2]);
            let (r_local, p_local) = if b.prismatic {
                (rows, pos + rows.column(2) * x)
            } else {
                let (s, c) = x.sin_cos();
                (rows * Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0), pos)
            };
            origin += rot * p_local;
            rot *= r_local;
            let z: Vector3<f64> = rot.column(2).into_owned();
            let s = if b.prismatic { six(Vector3::zeros(), z) } else { six(z, origin.cross(&z)) };
            let vj = s * qd[i];
            v += vj;
            // the body's spatial inertia about the world origin
            let com = origin + rot * Vector3::new(b.com[0], b.com[1], b.com[2]);
            let ic = rot * Matrix3::from_fn(|r, k| b.inertia[k][r]) * rot.transpose();
            let cx = skew(&com) * b.mass;
            let mut inertia = Matrix6::zeros();
            inertia.fixed_view_mut::<3, 3>(0, 0).copy_from(&(ic + cx * skew(&com).transpose()));
            inertia.fixed_view_mut::<3, 3>(0, 3).copy_from(&cx);
            inertia.fixed_view_mut::<3, 3>(3, 0).copy_from(&cx.transpose());
            inertia.fixed_view_mut::<3, 3>(3, 3).copy_from(&(Matrix3::identity() * b.mass));
            st[i] = Record {
                s,
                c: cross_motion(&v, &vj),
                ia: inertia,
                pa: cross_force(&v, &(inertia * v)),
                ..Record::default()
            };
        }
        // inwards: articulated inertias and bias forces, handed to the parent as they are
        for i in (0..n).rev() {
            let rec = st[i];
            let u = rec.ia * rec.s;
            let mut d = rec.s.dot(&u);
            let mut tu = tau[i] - rec.s.dot(&rec.pa);
            if drives {
                let drive = &links[i + 1].drive;
                d += drive.torque(0.0, 1.0) - drive.torque(0.0, 0.0);
                tu -= drive.torque(qd[i], 0.0);
            }
            // the trace of Iᴬ (positive semi-definite) as its scale
            if d.abs() <= f64::EPSILON * (1.0 + rec.ia.trace().abs()) {
                return Err(DynamicsError::Singular);
            }
            st[i].u = u;
            st[i].d = d;
            st[i].tu = tu;
            if i > 0 {
                let ia = rec.ia - u * (u.transpose() / d);
                let pa = rec.pa + ia * rec.c + u * (tu / d);
                st[i - 1].ia += ia;
                st[i - 1].pa += pa;
            }
        }
        // outwards: accelerations, from the world accelerating upwards against gravity
        let mut a = six(Vector3::zeros(), -g);
        for i in 0..n {
            let rec = &st[i];
            a += rec.c;
            qdd[i] = (rec.tu - rec.u.dot(&a)) / rec.d;
            a += rec.s * qdd[i];
        }
        Ok(())
    })
}

/// The same algorithm with each 3-vector in the lanes of a four-lane vector (AVX2 and FMA): a spatial vector
/// is two of them (angular, linear), a spatial matrix six columns of two.
#[cfg(target_arch = "x86_64")]
mod wide {
    use super::super::DynamicsError;
    use crate::dynamics::frame::{Frame, WorldInertia};
    use crate::model::Robot;
    use crate::simd::{by_length, written_out, F4};

    /// The joints' positions, velocities and torques, gravity, and whether the drives count.
    pub(super) struct Motion<'a> {
        pub(super) q: &'a [f64],
        pub(super) qd: &'a [f64],
        pub(super) tau: &'a [f64],
        pub(super) gravity: [f64; 3],
        pub(super) drives: bool,
    }

    /// A spatial vector: angular (or moment) and linear (or force) part, lane 3 zero.
    type Six = [[f64; 4]; 2];

    /// One body's records between the passes (see [`super::Record`]).
    #[derive(Clone, Copy, Default)]
    pub(super) struct Record {
        s: Six,
        c: Six,
        /// the articulated inertia by columns (the six unit motions' momenta)
        ia: [Six; 6],
        pa: Six,
        u: Six,
        d: f64,
        tu: f64,
        sin: f64,
        cos: f64,
    }

    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn load(x: &Six) -> [F4; 2] {
        [F4::load(&x[0]), F4::load(&x[1])]
    }

    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn store(x: [F4; 2], out: &mut Six) {
        x[0].store(&mut out[0]);
        x[1].store(&mut out[1]);
    }

    /// The dot product of two spatial vectors (lane 3 zero).
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn dot6(a: &Six, b: &Six) -> f64 {
        let mut t = [0.0; 4];
        F4::load(&a[1]).madd(F4::load(&b[1]), F4::load(&a[0]).mul(F4::load(&b[0]))).store(&mut t);
        (t[0] + t[1]) + t[2]
    }

    /// M·x for a spatial matrix by columns, the lanes of x broadcast from memory.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn times(m: &[Six; 6], x: &Six) -> [F4; 2] {
        let b = F4::bcast;
        let mut out = [F4::default(); 2];
        for (half, out) in out.iter_mut().enumerate() {
            let col = |k: usize| F4::load(&m[k][half]);
            let angular = col(2).madd(b(&x[0][2]), col(1).madd(b(&x[0][1]), col(0).mul(b(&x[0][0]))));
            *out = col(5).madd(b(&x[1][2]), col(4).madd(b(&x[1][1]), col(3).madd(b(&x[1][0]), angular)));
        }
        out
    }

    /// Chains up to this many joints take their records from a fixed per-thread buffer and run a kernel
    /// written out joint by joint.
    const SMALL: usize = 8;

    impl Record {
        const ZERO: Record = Record {
            s: [[0.0; 4]; 2],
            c: [[0.0; 4]; 2],
            ia: [[[0.0; 4]; 2]; 6],
            pa: [[0.0; 4]; 2],
            u: [[0.0; 4]; 2],
            d: 0.0,
            tu: 0.0,
            sin: 0.0,
            cos: 0.0,
        };
    }

    thread_local! {
        /// No destructor, so reaching it costs an address (a buffer that needs one costs a registration
        /// check and two calls each time).
        static SMALL_RECORDS: std::cell::RefCell<[Record; SMALL]> =
            const { std::cell::RefCell::new([Record::ZERO; SMALL]) };
    }

    /// q̈ into `qdd`.
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn aba(robot: &Robot, motion: &Motion, qdd: &mut [f64]) -> Result<(), DynamicsError> {
        let n = robot.n();
        let run = |st: &mut [Record], qdd: &mut [f64]| by_length!(n, N => kernel::<N>(robot, motion, qdd, st), _ => kernel::<0>(robot, motion, qdd, st));
        if n > SMALL {
            return crate::dynamics::small::with_scratch(&super::WIDE, n, |st| run(st, qdd));
        }
        SMALL_RECORDS.with(|cell| match cell.try_borrow_mut() {
            Ok(mut st) => run(&mut st[..], qdd),
            Err(_) => run(&mut [Record::ZERO; SMALL], qdd),
        })
    }

    /// The kernel on records for the n bodies: for N > 0 a chain of N joints, written out joint by joint
    /// (every index a constant: no loop counters or bounds checks), for N = 0 any chain, in loops.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn kernel<const N: usize>(
        robot: &Robot,
        motion: &Motion,
        qdd: &mut [f64],
        st: &mut [Record],
    ) -> Result<(), DynamicsError> {
        let Motion { q, qd, tau, gravity: g, drives } = *motion;
        let n = if N == 0 { robot.n() } else { N };
        let chain = &robot.zbodies()[..n];
        let (st, qdd, q, qd, tau) = (&mut st[..n], &mut qdd[..n], &q[..n], &qd[..n], &tau[..n]);
        for (block, offsets) in robot.offsets4()[..n.div_ceil(4)].iter().enumerate() {
            let start = 4 * block;
            let (s, c) = crate::spatial::trig::sin_cos_joints4(&q[start..], offsets);
            for (k, rec) in st[start..].iter_mut().take(4).enumerate() {
                (rec.sin, rec.cos) = (s[k], c[k]);
            }
        }
        // each pass's step for body i, run in a loop (N = 0) or written out
        macro_rules! each {
            ($i:ident in $order:tt $step:block) => {
                if N == 0 {
                    each!(@loop $i, $order, $step)
                } else {
                    written_out!(N, $i in $order $step)
                }
            };
            (@loop $i:ident, [0 1 2 3 4 5 6 7], $step:block) => {
                for $i in 0..n $step
            };
            (@loop $i:ident, [7 6 5 4 3 2 1 0], $step:block) => {
                for $i in (0..n).rev() $step
            };
        }
        let b = F4::bcast;
        let unit = [F4::new(1.0, 0.0, 0.0, 0.0), F4::new(0.0, 1.0, 0.0, 0.0), F4::new(0.0, 0.0, 1.0, 0.0)];
        // outwards: the body frames in the world, velocities, rigid inertias about the origin, bias forces
        let mut frame = Frame::world();
        let (mut vw, mut vv) = (F4::default(), F4::default());
        each!(i in [0 1 2 3 4 5 6 7] {
            let z = &chain[i];
            let (sw, sv) = frame.advance(z, &st[i].sin, &st[i].cos, &q[i]);
            let rate = b(&qd[i]);
            let (jw, jv) = (sw.mul(rate), sv.mul(rate));
            // c = v × S q̇ (with the parent's v or this body's: S q̇ × S q̇ = 0)
            let (cw, cv) = (vw.cross(jw), vw.cross(jv).add(vv.cross(jw)));
            (vw, vv) = (vw.add(jw), vv.add(jv));
            // the rigid inertia about the origin, I_O = R·I·Rᵀ + m(|c|²·1 − c cᵀ) and h = m·c, by columns: the
            // unit rotation about axis j gives (I_O e_j, e_j × h), the unit translation (h × e_j, m e_j)
            let WorldInertia { diagonal: d, off: o, h } = frame.inertia(z);
            let io = [o.pick01().blend::<0b0001>(d), o.blend::<0b0010>(d), o.pick12().blend::<0b0100>(d)];
            let mass = b(&z.mass);
            let rec = &mut st[i];
            for (j, (unit, eh)) in unit.iter().zip(h.units_cross()).enumerate() {
                store([io[j], eh], &mut rec.ia[j]);
                store([eh.neg(), unit.mul(mass)], &mut rec.ia[3 + j]);
            }
            // p = v ×* (I v), with I v = (I_O ω + h × v, m v + ω × h) and (ω, v) ×* (n, f) = (ω × n + v × f, ω × f)
            let mut v_lanes = [[0.0; 4]; 2];
            store([vw, vv], &mut v_lanes);
            let [n_v, f_v] = times(&rec.ia, &v_lanes);
            store([vw.cross(n_v).add(vv.cross(f_v)), vw.cross(f_v)], &mut rec.pa);
            store([sw, sv], &mut rec.s);
            store([cw, cv], &mut rec.c);
        });
        // inwards: articulated inertias and bias forces, handed to the parent as they are
        let links = robot.links();
        each!(i in [7 6 5 4 3 2 1 0] {
            let (before, rest) = st.split_at_mut(i);
            let rec = &mut rest[0];
            let u = times(&rec.ia, &rec.s);
            store(u, &mut rec.u);
            let mut d = dot6(&rec.s, &rec.u);
            let mut tu = tau[i] - dot6(&rec.s, &rec.pa);
            if drives {
                let drive = &links[i + 1].drive;
                d += drive.torque(0.0, 1.0) - drive.torque(0.0, 0.0);
                tu -= drive.torque(qd[i], 0.0);
            }
            // the trace of Iᴬ (positive semi-definite) as its scale
            let ia = &rec.ia;
            let trace = (ia[0][0][0] + ia[1][0][1] + ia[2][0][2]) + (ia[3][1][0] + ia[4][1][1] + ia[5][1][2]);
            if d.abs() <= f64::EPSILON * (1.0 + trace.abs()) {
                return Err(DynamicsError::Singular);
            }
            (rec.d, rec.tu) = (d, tu);
            if let Some(parent) = before.last_mut() {
                // Iᴬ − U Uᵀ/D, column by column, then pᴬ + Iᴬ′ c + U u/D
                let inv = F4::splat(1.0 / d);
                let mut ud = [[0.0; 4]; 2];
                store([u[0].mul(inv), u[1].mul(inv)], &mut ud);
                let mut ia = [[[0.0; 4]; 2]; 6];
                for (k, col) in ia.iter_mut().enumerate() {
                    let scale = b(&ud[k / 3][k % 3]);
                    let own = load(&rec.ia[k]);
                    store([u[0].nmadd(scale, own[0]), u[1].nmadd(scale, own[1])], col);
                }
                let ic = times(&ia, &rec.c);
                let share = F4::splat(tu / d);
                let pa = load(&rec.pa);
                for half in 0..2 {
                    let added = u[half].madd(share, pa[half].add(ic[half]));
                    F4::load(&parent.pa[half]).add(added).store(&mut parent.pa[half]);
                    for (k, col) in ia.iter().enumerate() {
                        F4::load(&parent.ia[k][half]).add(F4::load(&col[half])).store(&mut parent.ia[k][half]);
                    }
                }
            }
        });
        // outwards: accelerations, from the world accelerating upwards against gravity
        let mut a = [F4::default(), F4::new(-g[0], -g[1], -g[2], 0.0)];
        each!(i in [0 1 2 3 4 5 6 7] {
            if i > 0 {
                // the parent's acceleration: its parent's, plus its joint's
                let (s, x) = (load(&st[i - 1].s), F4::splat(qdd[i - 1]));
                a = [s[0].madd(x, a[0]), s[1].madd(x, a[1])];
            }
            let rec = &st[i];
            let c = load(&rec.c);
            a = [a[0].add(c[0]), a[1].add(c[1])];
            let mut lanes = [[0.0; 4]; 2];
            store(a, &mut lanes);
            qdd[i] = (rec.tu - dot6(&rec.u, &lanes)) / rec.d;
        });
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::testing::{close, on_random_chains};

    #[test]
    fn equals_the_mass_matrix_solve_on_random_chains() {
        on_random_chains(41, |robot, q, qd, tau| {
            for drives in [false, true] {
                let by_crba =
                    super::super::fdyn::fdyn_with(robot, q, qd, tau, drives, None, super::super::fdyn::Method::Crba)
                        .unwrap();
                let by_aba = aba(robot, q, qd, tau, drives, None).unwrap();
                let err = by_crba.iter().zip(&by_aba).map(|(a, b)| (a - b).abs() / (1.0 + a.abs())).fold(0.0, f64::max);
                // 1e-12 up to nine joints; beyond, round-off grows with the conditioning of M
                assert!(err < 1e-12 * (robot.n() as f64 / 9.0).max(1.0), "n = {}: {err:e}", robot.n());
            }
        });
    }

    /// The four-lane kernel equals the nalgebra one (which CPUs without AVX2 run) on random chains.
    #[test]
    fn the_wide_kernel_equals_the_matrix_one() {
        on_random_chains(47, |robot, q, qd, tau| {
            for drives in [false, true] {
                let n = robot.n();
                let (mut wide, mut matrices) = (vec![0.0; n], vec![0.0; n]);
                aba_into(robot, q, qd, tau, drives, None, &mut wide).unwrap();
                aba_matrices(robot, q, qd, tau, drives, None, &mut matrices).unwrap();
                assert!(close(&wide, &matrices), "n = {n}: {wide:?} vs {matrices:?}");
            }
        });
    }

    /// A massless last body leaves its joint nothing to accelerate: an error from both kernels, never a NaN.
    #[test]
    fn a_massless_tip_body_is_singular() {
        on_random_chains(53, |robot, q, qd, tau| {
            let n = robot.n();
            let mut links = robot.links().to_vec();
            links[n] = crate::model::link::Link::default();
            let massless = robot.clone().with_links(links);
            let mut out = vec![0.0; n];
            let wide = aba_into(&massless, q, qd, tau, false, None, &mut out);
            assert!(matches!(wide, Err(DynamicsError::Singular)), "n = {n}: {wide:?}");
            let matrices = aba_matrices(&massless, q, qd, tau, false, None, &mut out);
            assert!(matches!(matrices, Err(DynamicsError::Singular)), "n = {n}: {matrices:?}");
        });
    }

    #[test]
    fn inverts_newton_euler() {
        on_random_chains(43, |robot, q, qd, qdd| {
            let tau = super::super::rne(robot, q, qd, qdd, &Default::default()).unwrap();
            let back = aba(robot, q, qd, &tau, true, None).unwrap();
            assert!(close(&back, qdd), "{back:?} vs {qdd:?}");
        });
    }
}
