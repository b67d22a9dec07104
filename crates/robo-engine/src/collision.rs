//! Collision and clearance between an arm and a world of obstacles, on parry3d-f64.
//!
//! parry is built on glam; the rest of the engine on nalgebra. The conversion happens here, at this
//! module's edge, and nowhere else: callers see nalgebra types only.
//!
//! The arm's geometry at q: the `<collision>` shapes of its links when it has any (URDF robots), else one
//! capsule per link of radius `radius` between the origins of consecutive frames ⁰T₀ → ⁰T₁ → … → ⁰Tₙ (a
//! segment for radius 0; a zero-length link is a sphere).

use nalgebra::{UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, Shape};

use crate::kinematics::fk;
use crate::model::link::Shape as LinkShape;
use crate::model::{Iso, Robot};
#[cfg(target_arch = "x86_64")]
use crate::spatial::trig::Fused;
use crate::spatial::trig::{Arith, Plain};

/// An obstacle's solid, in its own frame (cylinders and capsules along their z axis).
#[derive(Clone, Debug, PartialEq)]
pub enum Solid {
    /// A box of these full side lengths, centred on the origin.
    Box {
        /// [x, y, z] (m)
        size: Vector3<f64>,
    },
    /// A ball about the origin.
    Sphere {
        /// m
        radius: f64,
    },
    /// A cylinder along z, centred on the origin.
    Cylinder {
        /// m
        radius: f64,
        /// full length (m)
        height: f64,
    },
    /// A capsule along z: the segment from −height/2 to height/2 thickened by the radius.
    Capsule {
        /// m
        radius: f64,
        /// length of the segment (m)
        height: f64,
    },
    /// The convex hull of points (a mesh's vertices), in the solid's frame: a mesh obstacle counts as its
    /// hull, which holds every point of it, so no contact is missed (a concave part is best split into
    /// convex pieces). Its points come from [`hull_points`], which refuses points without volume.
    Hull {
        /// the hull's vertices
        points: Vec<Vector3<f64>>,
    },
}

/// The vertices of the convex hull of `points`, or `None` when they span no volume.
pub fn hull_points(points: &[Vector3<f64>]) -> Option<Vec<Vector3<f64>>> {
    // a volume: the tetrahedron of greedily farthest points is not flat
    let a = *points.first()?;
    let far = |f: &dyn Fn(&Vector3<f64>) -> f64| points.iter().copied().max_by(|x, y| f(x).total_cmp(&f(y)));
    let b = far(&|p| (p - a).norm())?;
    let c = far(&|p| (b - a).cross(&(p - a)).norm())?;
    let normal = (b - a).cross(&(c - a));
    let d = far(&|p| normal.dot(&(p - a)).abs())?;
    let extent = (b - a).norm();
    if normal.dot(&(d - a)).abs() <= 1e-9 * extent.powi(3) {
        return None;
    }
    let v: Vec<Vector> = points.iter().map(vector).collect();
    let shape = ConvexPolyhedron::from_convex_hull(&v)?;
    Some(shape.points().iter().map(|p| point(*p)).collect())
}

/// A solid placed in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// What it is.
    pub solid: Solid,
    /// Where: the solid's frame in the world frame.
    pub pose: Iso,
}

/// The obstacles a robot moves among.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct World {
    /// The obstacles, in the order they were given.
    pub obstacles: Vec<Obstacle>,
}

/// The closest pair of robot link and obstacle at a configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Nearest {
    /// The clearance (m): positive apart, 0 touching, negative the depth of a penetration.
    pub distance: f64,
    /// The link (1-based: link i is moved by joint i; 0 is the base link).
    pub link: usize,
    /// The obstacle (0-based, in the world's order).
    pub obstacle: usize,
    /// The point on the robot (world frame).
    pub on_robot: Vector3<f64>,
    /// The point on the obstacle (world frame).
    pub on_obstacle: Vector3<f64>,
}

/// Why the clearance cannot be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum CollisionError {
    /// A joint vector of the wrong length.
    Size {
        /// the joints of the robot
        expected: usize,
    },
    /// A link's collision shape is a mesh, which is not supported yet.
    Mesh {
        /// the link
        link: usize,
    },
}

fn vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn point(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

fn pose(iso: &Iso) -> Pose {
    let q = UnitQuaternion::from_rotation_matrix(&iso.rotation);
    Pose::from_parts(vector(&iso.translation.vector), Rotation::from_xyzw(q.i, q.j, q.k, q.w))
}

/// parry's cylinders and capsules run along y; ours along z: the turn that takes y to z.
fn y_to_z() -> Iso {
    Iso::from_parts(
        nalgebra::Translation3::identity(),
        nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    )
}

/// A parry shape and its pose for a solid placed at `at`.
fn placed(solid: &Solid, at: &Iso) -> (Box<dyn Shape>, Pose) {
    match solid {
        Solid::Box { size } => (Box::new(Cuboid::new(vector(&(size * 0.5)))), pose(at)),
        Solid::Sphere { radius } => (Box::new(Ball::new(*radius)), pose(at)),
        Solid::Cylinder { radius, height } => (Box::new(Cylinder::new(height / 2.0, *radius)), pose(&(at * y_to_z()))),
        Solid::Capsule { radius, height } => {
            let h = Vector::new(0.0, 0.0, height / 2.0);
            (Box::new(Capsule::new(-h, h, *radius)), pose(at))
        }
        Solid::Hull { points } => {
            let v: Vec<Vector> = points.iter().map(vector).collect();
            // a hull's own vertices make a hull again (hull_points made them); a ball of radius 0 otherwise
            match ConvexPolyhedron::from_convex_hull(&v) {
                Some(h) => (Box::new(h), pose(at)),
                None => (Box::new(Ball::new(0.0)), pose(at)),
            }
        }
    }
}

/// The robot's shapes at q: (link, shape, pose).
/// A link's shape placed in the world: (link, shape, pose).
type LinkSolid = (usize, Box<dyn Shape>, Pose);

fn robot_shapes(robot: &Robot, radius: f64, q: &[f64]) -> Result<Vec<LinkSolid>, CollisionError> {
    if q.len() != robot.n() {
        return Err(CollisionError::Size { expected: robot.n() });
    }
    let frames = fk::frames(robot, q).map_err(|_| CollisionError::Size { expected: robot.n() })?;
    let links = robot.links();
    let mut out: Vec<LinkSolid> = Vec::new();
    if links.iter().any(|l| !l.collision.is_empty()) {
        for (i, link) in links.iter().enumerate() {
            let Some(frame) = frames.get(i) else { continue };
            for c in &link.collision {
                let at = frame * c.origin;
                let solid = match &c.shape {
                    LinkShape::Box { size } => Solid::Box { size: *size },
                    LinkShape::Sphere { radius } => Solid::Sphere { radius: *radius },
                    LinkShape::Cylinder { radius, length } => Solid::Cylinder { radius: *radius, height: *length },
                    LinkShape::Capsule { radius, length } => Solid::Capsule { radius: *radius, height: *length },
                    LinkShape::Hull { points } => Solid::Hull { points: points.clone() },
                    LinkShape::Mesh { .. } => return Err(CollisionError::Mesh { link: i }),
                };
                let (shape, p) = placed(&solid, &at);
                out.push((i, shape, p));
            }
        }
        return Ok(out);
    }
    for (i, pair) in frames.windows(2).enumerate() {
        let (a, b) = (pair[0].translation.vector, pair[1].translation.vector);
        if (b - a).norm() < 1e-12 {
            out.push((i + 1, Box::new(Ball::new(radius)), pose(&Iso::translation(a.x, a.y, a.z))));
        } else {
            out.push((i + 1, Box::new(Capsule::new(vector(&a), vector(&b), radius)), Pose::IDENTITY));
        }
    }
    Ok(out)
}

/// The closest robot link and obstacle at q, with the clearance (negative when they penetrate); `None` for
/// a world without obstacles. `radius` is the capsule radius of robots without collision shapes.
pub fn nearest(robot: &Robot, radius: f64, world: &World, q: &[f64]) -> Result<Option<Nearest>, CollisionError> {
    let shapes = robot_shapes(robot, radius, q)?;
    let obstacles: Vec<(Box<dyn Shape>, Pose)> = world.obstacles.iter().map(|o| placed(&o.solid, &o.pose)).collect();
    let mut best: Option<Nearest> = None;
    for (link, shape, p1) in &shapes {
        for (k, (obstacle, p2)) in obstacles.iter().enumerate() {
            let Ok(d) = query::distance(p1, shape.as_ref(), p2, obstacle.as_ref()) else { continue };
            let d = d.distance;
            if best.as_ref().is_some_and(|b| b.distance <= d) {
                continue;
            }
            let found = if d > 0.0 {
                match query::closest_points(p1, shape.as_ref(), p2, obstacle.as_ref(), d * 2.0 + 1e-9) {
                    Ok(query::ClosestPoints::WithinMargin(a, b)) => Some((d, point(a), point(b))),
                    _ => None,
                }
            } else {
                // touching or penetrating: the depth and the deepest points
                match query::contact(p1, shape.as_ref(), p2, obstacle.as_ref(), 0.0) {
                    Ok(Some(c)) => Some((c.dist.min(0.0), point(c.point1), point(c.point2))),
                    _ => Some((0.0, point(p1.translation), point(p2.translation))),
                }
            };
            if let Some((distance, on_robot, on_obstacle)) = found {
                if best.as_ref().is_none_or(|b| distance < b.distance) {
                    best = Some(Nearest { distance, link: *link, obstacle: k, on_robot, on_obstacle });
                }
            }
        }
    }
    Ok(best)
}

/// The distance between the segments p1 + s·d1 and p2 + t·d2 (s, t in [0, 1]) with r = p1 − p2, a = |d1|²
/// and e = |d2|², and their reciprocals (of at least 1e-300; made once per segment, so that the lanes
/// divide once): Ericson's closest points (Real-Time Collision Detection, 5.1.9) without branches on the
/// data (selects for the clamps, degenerate segments included), so that loops over SIMD lanes of it
/// vectorize.
#[inline(always)]
fn segment_gap<A: Arith>(
    r: [f64; 3],
    d1: [f64; 3],
    (a, inv_a): (f64, f64),
    d2: [f64; 3],
    (e, inv_e): (f64, f64),
) -> f64 {
    // (functions, not closures: a closure is not compiled with its caller's target features, so its
    // `mul_add` would be a library call)
    #[inline(always)]
    fn dot<A: Arith>(u: [f64; 3], v: [f64; 3]) -> f64 {
        A::madd(u[0], v[0], A::madd(u[1], v[1], u[2] * v[2]))
    }
    #[inline(always)]
    fn along<A: Arith>(r: f64, d1: f64, s: f64, d2: f64, t: f64) -> f64 {
        A::madd(-d2, t, A::madd(d1, s, r))
    }
    let eps = 1e-18;
    let (b, c, f) = (dot::<A>(d1, d2), dot::<A>(d1, r), dot::<A>(d2, r));
    let point = e <= eps;
    let denom = A::madd(a, e, -(b * b));
    let s0 = if denom > eps * a * e { (A::madd(b, f, -(c * e)) / denom).clamp(0.0, 1.0) } else { 0.0 };
    let t0 = A::madd(b, s0, f) * inv_e;
    let s_lo = (-c * inv_a).clamp(0.0, 1.0);
    let s_hi = ((b - c) * inv_a).clamp(0.0, 1.0);
    let s = if point || t0 < 0.0 {
        s_lo
    } else if t0 > 1.0 {
        s_hi
    } else {
        s0
    };
    let t = if point { 0.0 } else { t0.clamp(0.0, 1.0) };
    let w = [
        along::<A>(r[0], d1[0], s, d2[0], t),
        along::<A>(r[1], d1[1], s, d2[1], t),
        along::<A>(r[2], d1[2], s, d2[2], t),
    ];
    dot::<A>(w, w).sqrt()
}

/// Four sphere or capsule obstacles, coordinate by coordinate.
#[derive(Clone, Debug)]
struct Pack {
    p: [[f64; 4]; 3],
    d: [[f64; 4]; 3],
    e: [f64; 4],
    /// 1 / max(e, 1e-300)
    inv_e: [f64; 4],
    r: [f64; 4],
}

/// The smaller of two numbers that are not NaN (one compare and select; `f64::min` also orders NaN, which
/// costs a compare and a blend more per lane in the kernels).
#[inline(always)]
fn least(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
    }
}

/// A squared length and its reciprocal, as [`segment_gap`] takes them.
#[inline(always)]
fn with_inverse(x: f64) -> (f64, f64) {
    (x, 1.0 / x.max(1e-300))
}

/// A world prepared for many clearance queries (a planner's): the obstacles' parry shapes made once, and
/// spheres and capsules also as segments (a point is a segment of length 0), for the closed-form
/// segment–segment distance of link capsules against them.
pub struct Scene {
    obstacles: Vec<(Box<dyn Shape>, Pose)>,
    /// The sphere and capsule obstacles as segments (a, b, radius in world coordinates), four at a time,
    /// coordinate by coordinate (start, direction, radius), padded with points far away: the lanes of
    /// [`Scene::capsule_clearances`].
    packs: Vec<Pack>,
    /// The other obstacles (boxes, cylinders, hulls), for parry.
    others: Vec<usize>,
    /// The boxes and cylinders four at a time for the distance of a point (a sphere-bodied robot's checks).
    point_packs: Vec<PointPack>,
    /// The hulls (indices into `obstacles`), whose point distances go through parry.
    hulls: Vec<usize>,
}

/// Four box or cylinder obstacles for the distance of a point, coordinate by coordinate. Each is, in its own
/// frame, the set of points within `r` in x and y of the box of half sides `h`: a box is r = 0, a cylinder
/// h = (0, 0, half its height). Its centre is `c`, `turn` the rotation from world to its coordinates (row
/// i, column j at `turn[i][j]`). Unused lanes are far away.
#[derive(Clone, Debug)]
struct PointPack {
    c: [[f64; 4]; 3],
    turn: [[[f64; 4]; 3]; 3],
    h: [[f64; 4]; 3],
    r: [f64; 4],
}

impl PointPack {
    fn new(group: &[&Obstacle]) -> PointPack {
        let mut pack = PointPack { c: [[1e100; 4]; 3], turn: [[[0.0; 4]; 3]; 3], h: [[0.0; 4]; 3], r: [0.0; 4] };
        for l in 0..4 {
            for i in 0..3 {
                pack.turn[i][i][l] = 1.0;
            }
        }
        for (l, o) in group.iter().enumerate() {
            let (h, r) = match o.solid {
                Solid::Box { size } => (size * 0.5, 0.0),
                Solid::Cylinder { radius, height } => (Vector3::new(0.0, 0.0, height / 2.0), radius),
                _ => unreachable!("only boxes and cylinders are packed"),
            };
            let turn = o.pose.rotation.inverse().into_inner();
            for i in 0..3 {
                pack.c[i][l] = o.pose.translation.vector[i];
                pack.h[i][l] = h[i];
                for j in 0..3 {
                    pack.turn[i][j][l] = turn[(i, j)];
                }
            }
            pack.r[l] = r;
        }
        pack
    }
}

/// A robot prepared for many clearance queries against scenes (a planner's checks): how its bodies are
/// measured, decided once, and the buffers of a check, so that a check allocates nothing.
pub struct Probe<'a> {
    robot: &'a Robot,
    radius: f64,
    form: Form,
    origins: Vec<[f64; 3]>,
    frames: Vec<Iso>,
    /// The origins of the four configurations of [`Probe::prepare4`].
    origins4: Vec<fk::Lanes>,
}

enum Form {
    /// No collision shapes: the link capsules.
    Capsules,
    /// Spheres only (a point robot, a sphere model of an arm): body b is the spheres
    /// `spheres[bodies[b].1]` (offset in its frame, radius) about frame `bodies[b].0`.
    Spheres { centres: Centres, bodies: Vec<(usize, std::ops::Range<usize>)>, spheres: Vec<(Vector3<f64>, f64)> },
    /// Other shapes: through parry.
    Shapes,
}

/// Where the spheres' centres come from.
enum Centres {
    /// Every offset is zero: the frame origins (the fast walk) are enough.
    Origins,
    /// The frames.
    Frames,
    /// A chain of slides only (a gantry, a point robot): no frame turns, so each centre is affine in q.
    /// Sphere s is at `a[s·(n+1)] + Σⱼ a[s·(n+1) + 1 + j]·qⱼ`.
    Affine(Vec<Vector3<f64>>),
}

impl<'a> Probe<'a> {
    /// The probe of a robot, its link capsules of `radius` when it has no collision shapes.
    pub fn new(robot: &'a Robot, radius: f64) -> Probe<'a> {
        let links = robot.links();
        let form = if Scene::capsules(robot) {
            Form::Capsules
        } else if links.iter().flat_map(|l| &l.collision).all(|c| matches!(c.shape, LinkShape::Sphere { .. })) {
            let mut spheres = Vec::new();
            let bodies: Vec<(usize, std::ops::Range<usize>)> = bodies(robot)
                .into_iter()
                .map(|frame| {
                    let start = spheres.len();
                    for c in &links[frame].collision {
                        if let LinkShape::Sphere { radius } = c.shape {
                            spheres.push((c.origin.translation.vector, radius));
                        }
                    }
                    (frame, start..spheres.len())
                })
                .collect();
            let n = robot.n();
            let centres = if n > 0 && robot.joints.iter().all(|j| j.kind == crate::model::JointKind::Prismatic) {
                // the centres at q = 0 and their motion per unit of each joint
                let at = |q: &[f64]| {
                    let mut frames = Vec::new();
                    fk::frames_into(robot, q, &mut frames);
                    frames
                };
                let zero = at(&vec![0.0; n]);
                let units: Vec<Vec<Iso>> = (0..n)
                    .map(|j| {
                        let mut e = vec![0.0; n];
                        e[j] = 1.0;
                        at(&e)
                    })
                    .collect();
                let mut a = Vec::with_capacity(spheres.len() * (n + 1));
                for (frame, range) in &bodies {
                    for (offset, _) in &spheres[range.clone()] {
                        let centre = |f: &[Iso]| f[*frame].transform_point(&nalgebra::Point3::from(*offset)).coords;
                        let c = centre(&zero);
                        a.push(c);
                        a.extend(units.iter().map(|u| centre(u) - c));
                    }
                }
                Centres::Affine(a)
            } else if spheres.iter().all(|(offset, _)| *offset == Vector3::zeros()) {
                Centres::Origins
            } else {
                Centres::Frames
            };
            Form::Spheres { centres, bodies, spheres }
        } else {
            Form::Shapes
        };
        let origins = || Vec::with_capacity(robot.n() + 1);
        Probe {
            robot,
            radius,
            form,
            origins: origins(),
            frames: Vec::new(),
            origins4: Vec::with_capacity(robot.n() + 2),
        }
    }

    /// Whether the robot is checked through its link capsules (it has no collision shapes).
    pub fn capsules(&self) -> bool {
        matches!(self.form, Form::Capsules)
    }

    /// [`Scene::clearances`] of the probe's robot.
    pub fn clearances(&mut self, scene: &Scene, q: &[f64], out: &mut Vec<f64>) -> Result<bool, CollisionError> {
        out.clear();
        let Probe { robot, radius, form, origins, frames, .. } = self;
        if q.len() != robot.n() {
            return Err(CollisionError::Size { expected: robot.n() });
        }
        match form {
            Form::Capsules => scene.capsule_clearances(robot, *radius, q, out, origins),
            Form::Spheres { centres, bodies, spheres } => {
                match centres {
                    Centres::Origins => fk::origins(robot, q, origins),
                    Centres::Frames => fk::frames_into(robot, q, frames),
                    Centres::Affine(_) => {}
                }
                for (frame, range) in bodies.iter() {
                    let mut best = f64::INFINITY;
                    for (s, (offset, r)) in spheres.iter().enumerate().take(range.end).skip(range.start) {
                        let centre = match centres {
                            Centres::Origins => Vector3::from(origins[*frame]),
                            Centres::Frames => frames[*frame].transform_point(&nalgebra::Point3::from(*offset)).coords,
                            Centres::Affine(a) => {
                                let a = &a[s * (q.len() + 1)..(s + 1) * (q.len() + 1)];
                                a[1..].iter().zip(q).fold(a[0], |c, (column, x)| c + column * *x)
                            }
                        };
                        best = best.min(scene.ball_distance(&centre, *r));
                    }
                    if best <= 0.0 {
                        return Ok(false);
                    }
                    out.push(best);
                }
                Ok(true)
            }
            Form::Shapes => scene.shape_clearances(robot, *radius, q, out),
        }
    }

    /// Prepares [`Probe::clearances_of`] for the configurations `qs`: the frame origins of link capsules,
    /// four configurations at once, as lanes ([`fk::origins4_lanes`]); nothing for other bodies. Only the FK
    /// is batched, as VAMP batches it: the distances stay one configuration at a time with the obstacles in
    /// the lanes (with only a few obstacles, lanes filled by configurations would hold as many distance
    /// computations, and a batch could not stop at a colliding link).
    pub fn prepare4(&mut self, qs: [&[f64]; 4]) -> Result<(), CollisionError> {
        let n = self.robot.n();
        if qs.iter().any(|q| q.len() != n) {
            return Err(CollisionError::Size { expected: n });
        }
        if matches!(self.form, Form::Capsules) {
            fk::origins4_lanes(self.robot, qs, &mut self.origins4);
        }
        Ok(())
    }

    /// [`Probe::clearances`] of `q`, configuration `lane` of the last [`Probe::prepare4`].
    pub fn clearances_of(
        &mut self,
        scene: &Scene,
        lane: usize,
        q: &[f64],
        out: &mut Vec<f64>,
    ) -> Result<bool, CollisionError> {
        match self.form {
            Form::Capsules => {
                self.origins.clear();
                self.origins.extend(self.origins4.iter().map(|p| [p[0][lane], p[1][lane], p[2][lane]]));
                Ok(scene.capsule_clearances_from(&self.origins, self.radius, out))
            }
            _ => self.clearances(scene, q, out),
        }
    }

    /// [`Scene::clearance`] of the probe's robot.
    pub fn clearance(&mut self, scene: &Scene, q: &[f64]) -> Result<f64, CollisionError> {
        let mut out = Vec::new();
        Ok(if self.clearances(scene, q, &mut out)? { out.iter().fold(f64::INFINITY, |m, d| m.min(*d)) } else { 0.0 })
    }
}

/// The squared distance between the segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision
/// Detection, 5.1.9), robust for degenerate (point) segments.
pub fn segment_segment_squared(p1: &Vector3<f64>, q1: &Vector3<f64>, p2: &Vector3<f64>, q2: &Vector3<f64>) -> f64 {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.dot(&d1), d2.dot(&d2), d2.dot(&r));
    let eps = 1e-18;
    let (s, t) = if a <= eps && e <= eps {
        (0.0, 0.0)
    } else if a <= eps {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= eps {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s = if denom > eps * a * e { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    ((p1 + d1 * s) - (p2 + d2 * t)).norm_squared()
}

impl Scene {
    /// The scene of a world.
    pub fn new(world: &World) -> Scene {
        let mut segments = Vec::new();
        let mut others = Vec::new();
        for (k, o) in world.obstacles.iter().enumerate() {
            let c = o.pose.translation.vector;
            match o.solid {
                Solid::Sphere { radius } => segments.push((c, c, radius)),
                Solid::Capsule { radius, height } => {
                    let half = o.pose.rotation * Vector3::new(0.0, 0.0, height / 2.0);
                    segments.push((c - half, c + half, radius));
                }
                _ => others.push(k),
            }
        }
        let packs = segments
            .chunks(4)
            .map(|group| {
                let mut pack =
                    Pack { p: [[1e100; 4]; 3], d: [[0.0; 4]; 3], e: [0.0; 4], inv_e: [1e300; 4], r: [0.0; 4] };
                for (l, (a, b, r)) in group.iter().enumerate() {
                    for c in 0..3 {
                        pack.p[c][l] = a[c];
                        pack.d[c][l] = b[c] - a[c];
                    }
                    pack.e[l] = (b - a).norm_squared();
                    pack.inv_e[l] = with_inverse(pack.e[l]).1;
                    pack.r[l] = *r;
                }
                pack
            })
            .collect();
        Scene {
            obstacles: world.obstacles.iter().map(|o| placed(&o.solid, &o.pose)).collect(),
            point_packs: others
                .iter()
                .map(|&k| &world.obstacles[k])
                .filter(|o| matches!(o.solid, Solid::Box { .. } | Solid::Cylinder { .. }))
                .collect::<Vec<_>>()
                .chunks(4)
                .map(PointPack::new)
                .collect(),
            hulls: others.iter().copied().filter(|&k| matches!(world.obstacles[k].solid, Solid::Hull { .. })).collect(),
            packs,
            others,
        }
    }

    /// The clearance at q, the distance only (no closest points): 0 when touching or penetrating, infinite
    /// without obstacles.
    pub fn clearance(&self, robot: &Robot, radius: f64, q: &[f64]) -> Result<f64, CollisionError> {
        Probe::new(robot, radius).clearance(self, q)
    }

    /// The clearance of every body of the robot at q (the bodies of [`bodies`], in that order) into `out`;
    /// `false` as soon as one touches or penetrates an obstacle (`out` is then incomplete). Link capsules are
    /// made on the stack and spheres and capsules measured in closed form; URDF shapes go through parry. For
    /// many queries of one robot, a [`Probe`] decides how once.
    pub fn clearances(
        &self,
        robot: &Robot,
        radius: f64,
        q: &[f64],
        out: &mut Vec<f64>,
    ) -> Result<bool, CollisionError> {
        Probe::new(robot, radius).clearances(self, q, out)
    }

    /// [`Scene::clearances`] of a robot with collision shapes other than spheres: every shape against every
    /// obstacle through parry.
    fn shape_clearances(
        &self,
        robot: &Robot,
        radius: f64,
        q: &[f64],
        out: &mut Vec<f64>,
    ) -> Result<bool, CollisionError> {
        let shapes = robot_shapes(robot, radius, q)?;
        for frame in bodies(robot) {
            let mut best = f64::INFINITY;
            for (_, shape, p1) in shapes.iter().filter(|s| s.0 == frame) {
                for (obstacle, p2) in &self.obstacles {
                    if let Ok(d) = query::distance(p1, shape.as_ref(), p2, obstacle.as_ref()) {
                        if d.distance <= 0.0 {
                            return Ok(false);
                        }
                        best = best.min(d.distance);
                    }
                }
            }
            out.push(best);
        }
        Ok(true)
    }

    /// The distance of a ball (centre, radius) to the nearest obstacle (negative: the depth of an overlap
    /// with a sphere or capsule obstacle; 0 or less when it touches or overlaps any): sphere and capsule
    /// obstacles in closed form four at a time, boxes and cylinders by the closed-form squared distance of
    /// the centre (one square root for all of them), hulls through parry.
    fn ball_distance(&self, centre: &Vector3<f64>, radius: f64) -> f64 {
        let packed = if self.packs.is_empty() { f64::INFINITY } else { self.packed(centre, &Vector3::zeros(), radius) };
        if self.point_packs.is_empty() && self.hulls.is_empty() {
            return packed;
        }
        let mut squared = self.point_squared(centre);
        for &k in &self.hulls {
            let (shape, at) = &self.obstacles[k];
            let d = query::distance(&Pose::from_translation(vector(centre)), &Ball::new(0.0), at, shape.as_ref())
                .map_or(f64::INFINITY, |d| d.distance);
            squared = squared.min(d * d);
        }
        packed.min(squared.sqrt() - radius)
    }

    /// The squared distance of a point from the nearest box or cylinder (0 inside one), four at a time.
    #[inline]
    fn point_squared(&self, p: &Vector3<f64>) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if crate::spatial::trig::has_fma() {
            // SAFETY: the CPU has FMA and AVX2 (checked just above)
            return unsafe { self.point_squared_fused(p) };
        }
        self.point_squared_body(p)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma,avx2")]
    unsafe fn point_squared_fused(&self, p: &Vector3<f64>) -> f64 {
        self.point_squared_body(p)
    }

    /// Per lane: the point in the obstacle's frame, its distances u, v, w outside the box's faces, and the
    /// distance √(u² + v²) − r outside the rounding in x and y.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lane l of every array, side by side
    fn point_squared_body(&self, p: &Vector3<f64>) -> f64 {
        let mut best = [f64::INFINITY; 4];
        for pack in &self.point_packs {
            for l in 0..4 {
                let w = [p.x - pack.c[0][l], p.y - pack.c[1][l], p.z - pack.c[2][l]];
                let local: [f64; 3] = std::array::from_fn(|i| {
                    pack.turn[i][0][l] * w[0] + pack.turn[i][1][l] * w[1] + pack.turn[i][2][l] * w[2]
                });
                let out: [f64; 3] = std::array::from_fn(|i| (local[i].abs() - pack.h[i][l]).max(0.0));
                let radial = ((out[0] * out[0] + out[1] * out[1]).sqrt() - pack.r[l]).max(0.0);
                best[l] = best[l].min(radial * radial + out[2] * out[2]);
            }
        }
        best[0].min(best[1]).min(best[2].min(best[3]))
    }

    /// [`Scene::clearances`] of a robot without collision shapes (its link capsules), with the frame origins
    /// in a buffer of the caller's. `q` must have one entry per joint.
    pub fn capsule_clearances(
        &self,
        robot: &Robot,
        radius: f64,
        q: &[f64],
        out: &mut Vec<f64>,
        origins: &mut Vec<[f64; 3]>,
    ) -> Result<bool, CollisionError> {
        fk::origins(robot, q, origins);
        Ok(self.capsule_clearances_from(origins, radius, out))
    }

    /// [`Scene::capsule_clearances`] of the link capsules between consecutive `origins` (the frame origins of
    /// a configuration).
    pub fn capsule_clearances_from(&self, origins: &[[f64; 3]], radius: f64, out: &mut Vec<f64>) -> bool {
        out.clear();
        // spheres and capsules: the closed form, four obstacles side by side, every link in one pass (the
        // links' computations are independent, so they overlap in the pipeline)
        self.links_packed(origins, radius, out);
        if out.iter().any(|d| *d <= 0.0) {
            return false;
        }
        // boxes, cylinders and hulls: parry
        if !self.others.is_empty() {
            for (best, pair) in out.iter_mut().zip(origins.windows(2)) {
                let (a, b) = (Vector3::from(pair[0]), Vector3::from(pair[1]));
                *best = best.min(self.others_distance(&a, &b, radius));
                if *best <= 0.0 {
                    return false;
                }
            }
        }
        true
    }

    /// The distance of every link capsule (between consecutive origins) to the nearest sphere or capsule
    /// obstacle, appended to `out` (infinite without them); the links after a pair with one in collision
    /// are left out.
    fn links_packed(&self, origins: &[[f64; 3]], radius: f64, out: &mut Vec<f64>) {
        let links = origins.len().saturating_sub(1);
        if self.packs.is_empty() {
            out.extend(std::iter::repeat_n(f64::INFINITY, links));
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if crate::spatial::trig::has_avx512() {
            // SAFETY: the CPU has FMA, AVX2 and AVX-512 F/VL/DQ (checked just above)
            return unsafe { self.links_packed_avx512(origins, radius, out) };
        }
        #[cfg(target_arch = "x86_64")]
        if crate::spatial::trig::has_fma() {
            // SAFETY: the CPU has FMA and AVX2 (checked just above)
            return unsafe { self.links_packed_fused(origins, radius, out) };
        }
        self.links_packed_body::<Plain>(origins, radius, out);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma,avx2")]
    unsafe fn links_packed_fused(&self, origins: &[[f64; 3]], radius: f64, out: &mut Vec<f64>) {
        self.links_packed_body::<Fused>(origins, radius, out);
    }

    /// [`Scene::links_packed_fused`] with AVX-512's 32 registers (the same four-lane operations, so the same
    /// numbers bit for bit; the two links' chains no longer spill, about 8 % of a 6-D plan).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma,avx2,avx512f,avx512vl,avx512dq")]
    unsafe fn links_packed_avx512(&self, origins: &[[f64; 3]], radius: f64, out: &mut Vec<f64>) {
        self.links_packed_body::<Fused>(origins, radius, out);
    }

    /// Two links at a time, so that the two chains of dependent operations (a division, then a square root,
    /// then the minimum over the lanes) overlap; one link alone is latency-bound.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lane l of every array, side by side
    fn links_packed_body<A: Arith>(&self, origins: &[[f64; 3]], radius: f64, out: &mut Vec<f64>) {
        let links = origins.len().saturating_sub(1);
        let segment = |k: usize| {
            let (a, b) = (origins[k], origins[k + 1]);
            let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            (a, d, with_inverse(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]))
        };
        for k in (0..links).step_by(2) {
            let last = k + 1 == links;
            let (first, second) = (segment(k), segment(if last { k } else { k + 1 }));
            let (mut best1, mut best2) = ([f64::INFINITY; 4], [f64::INFINITY; 4]);
            for pack in &self.packs {
                for l in 0..4 {
                    let (e, r2) = ((pack.e[l], pack.inv_e[l]), pack.r[l] + radius);
                    let d2 = [pack.d[0][l], pack.d[1][l], pack.d[2][l]];
                    let gap = |(p1, d1, a): ([f64; 3], [f64; 3], (f64, f64))| {
                        let r = [p1[0] - pack.p[0][l], p1[1] - pack.p[1][l], p1[2] - pack.p[2][l]];
                        segment_gap::<A>(r, d1, a, d2, e) - r2
                    };
                    best1[l] = least(best1[l], gap(first));
                    best2[l] = least(best2[l], gap(second));
                }
            }
            let lanes = |b: [f64; 4]| least(least(b[0], b[1]), least(b[2], b[3]));
            let (d1, d2) = (lanes(best1), lanes(best2));
            out.push(d1);
            if !last {
                out.push(d2);
            }
            if least(d1, d2) <= 0.0 {
                return; // in collision: the other links need not be measured
            }
        }
    }

    /// The distance of the link capsule from a to b (a ball when they coincide) to the nearest box, cylinder
    /// or hull obstacle, by parry (infinite without them).
    fn others_distance(&self, a: &Vector3<f64>, b: &Vector3<f64>, radius: f64) -> f64 {
        if self.others.is_empty() {
            return f64::INFINITY;
        }
        let (ga, gb) = (vector(a), vector(b));
        let ball;
        let capsule;
        let (shape, pose): (&dyn Shape, Pose) = if (b - a).norm() < 1e-12 {
            ball = Ball::new(radius);
            (&ball, Pose::from_translation(ga))
        } else {
            capsule = Capsule::new(ga, gb, radius);
            (&capsule, Pose::IDENTITY)
        };
        let mut best = f64::INFINITY;
        for &k in &self.others {
            let (obstacle, p2) = &self.obstacles[k];
            if let Ok(d) = query::distance(&pose, shape, p2, obstacle.as_ref()) {
                best = best.min(d.distance);
            }
        }
        best
    }

    /// The distance of the capsule from p1 along d1 (radius `radius`) to the nearest sphere or capsule
    /// obstacle, the obstacles four at a time in SIMD lanes.
    #[inline]
    fn packed(&self, p1: &Vector3<f64>, d1: &Vector3<f64>, radius: f64) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if crate::spatial::trig::has_fma() {
            // SAFETY: the CPU has FMA and AVX2 (checked just above)
            return unsafe { self.packed_fused(p1, d1, radius) };
        }
        self.packed_body::<Plain>(p1, d1, radius)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma,avx2")]
    unsafe fn packed_fused(&self, p1: &Vector3<f64>, d1: &Vector3<f64>, radius: f64) -> f64 {
        self.packed_body::<Fused>(p1, d1, radius)
    }

    /// Ericson's segment–segment closest points, branch-free (selects for the clamps), per lane.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lane l of every array, side by side
    fn packed_body<A: Arith>(&self, p1: &Vector3<f64>, d1: &Vector3<f64>, radius: f64) -> f64 {
        let a = with_inverse(d1.norm_squared());
        let mut best = [f64::INFINITY; 4];
        for pack in &self.packs {
            for l in 0..4 {
                let (e, r2) = ((pack.e[l], pack.inv_e[l]), pack.r[l]);
                let d2 = [pack.d[0][l], pack.d[1][l], pack.d[2][l]];
                let r = [p1.x - pack.p[0][l], p1.y - pack.p[1][l], p1.z - pack.p[2][l]];
                let d = segment_gap::<A>(r, [d1.x, d1.y, d1.z], a, d2, e) - radius - r2;
                best[l] = best[l].min(d);
            }
        }
        best[0].min(best[1]).min(best[2].min(best[3]))
    }

    /// Whether the robot is checked through its link capsules (it has no collision shapes).
    pub fn capsules(robot: &Robot) -> bool {
        robot.links().iter().all(|l| l.collision.is_empty())
    }
}

/// The bodies a robot is checked as, each named by the frame it moves with (an index into
/// [`fk::frames`]): the links with `<collision>` shapes when there are any, else the n link capsules, body k
/// between frames k − 1 and k.
pub fn bodies(robot: &Robot) -> Vec<usize> {
    let links = robot.links();
    if links.iter().any(|l| !l.collision.is_empty()) {
        (0..=robot.n()).filter(|&i| links.get(i).is_some_and(|l| !l.collision.is_empty())).collect()
    } else {
        (1..=robot.n()).collect()
    }
}

/// The pairs of bodies (indices into [`bodies`]) a self-collision check measures: every pair that is not
/// neighbours in the chain and does not already touch at q = 0 (bodies joined through a link of zero
/// length, or built overlapping: pairs that could never be apart, as a collision matrix leaves them out).
pub fn self_pairs(robot: &Robot, radius: f64) -> Vec<(usize, usize)> {
    let pairs = all_pairs(bodies(robot).len());
    let mut d = Vec::new();
    if self_distances_of(robot, radius, &vec![0.0; robot.n()], &pairs, &mut d).is_err() {
        return Vec::new();
    }
    pairs.into_iter().zip(d).filter(|&(_, dist)| dist > 1e-9).map(|(p, _)| p).collect()
}

fn all_pairs(count: usize) -> Vec<(usize, usize)> {
    (0..count).flat_map(|i| (i + 2..count).map(move |j| (i, j))).collect()
}

/// The distances between the given pairs of bodies at q, appended to `out` (negative: the depth of an
/// overlap). Link capsules in closed form; URDF shapes through parry.
pub fn self_distances_of(
    robot: &Robot,
    radius: f64,
    q: &[f64],
    pairs: &[(usize, usize)],
    out: &mut Vec<f64>,
) -> Result<(), CollisionError> {
    if Scene::capsules(robot) {
        if q.len() != robot.n() {
            return Err(CollisionError::Size { expected: robot.n() });
        }
        let mut o = Vec::new();
        fk::origins(robot, q, &mut o);
        for &(i, j) in pairs {
            let (a, b) = (Vector3::from(o[i]), Vector3::from(o[i + 1]));
            let (c, d) = (Vector3::from(o[j]), Vector3::from(o[j + 1]));
            // crossing segments come out a rounding above 0: within a nanometre counts as touching
            out.push(segment_segment_squared(&a, &b, &c, &d).sqrt() - 2.0 * radius - 1e-9);
        }
        return Ok(());
    }
    let frames = bodies(robot);
    let shapes = robot_shapes(robot, radius, q)?;
    for &(i, j) in pairs {
        let mut best = f64::INFINITY;
        for (_, s1, p1) in shapes.iter().filter(|s| s.0 == frames[i]) {
            for (_, s2, p2) in shapes.iter().filter(|s| s.0 == frames[j]) {
                if let Ok(d) = query::distance(p1, s1.as_ref(), p2, s2.as_ref()) {
                    best = best.min(d.distance);
                }
            }
        }
        out.push(best);
    }
    Ok(())
}

/// A voxel of a sparse grid of cubes of one edge length, by its integer coordinates (the cube
/// [i·size, (i + 1)·size) × … ).
pub type Voxel = [i32; 3];

/// The voxels of side `size` whose centres lie within `margin` + half a voxel diagonal of a shape: every
/// voxel that holds a point within `margin` of it, and a few more.
fn voxels_near(shape: &dyn Shape, at: &Pose, size: f64, margin: f64, out: &mut Vec<Voxel>) {
    let reach = margin + 0.5 * size * 3f64.sqrt();
    let aabb = shape.compute_aabb(at);
    let lo = |x: f64| ((x - reach) / size).floor() as i32;
    let hi = |x: f64| ((x + reach) / size).floor() as i32;
    for i in lo(aabb.mins.x)..=hi(aabb.maxs.x) {
        for j in lo(aabb.mins.y)..=hi(aabb.maxs.y) {
            for k in lo(aabb.mins.z)..=hi(aabb.maxs.z) {
                let c = Vector::new((i as f64 + 0.5) * size, (j as f64 + 0.5) * size, (k as f64 + 0.5) * size);
                if shape.distance_to_point(at, c, true) <= reach {
                    out.push([i, j, k]);
                }
            }
        }
    }
}

/// [`voxels_near`] of the capsule of `radius` from a to b, by the closed-form distance of each voxel centre
/// from the segment (a dynamic roadmap sweeps millions of voxels through this).
fn capsule_voxels(a: &[f64; 3], b: &[f64; 3], radius: f64, size: f64, margin: f64, out: &mut Vec<Voxel>) {
    let reach = margin + 0.5 * size * 3f64.sqrt();
    let within = (reach + radius) * (reach + radius);
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let inverse = if dd > 0.0 { 1.0 / dd } else { 0.0 };
    let lo = |k: usize| ((a[k].min(b[k]) - radius - reach) / size).floor() as i32;
    let hi = |k: usize| ((a[k].max(b[k]) + radius + reach) / size).floor() as i32;
    let centre = |i: i32| (i as f64 + 0.5) * size;
    for i in lo(0)..=hi(0) {
        let x = centre(i) - a[0];
        for j in lo(1)..=hi(1) {
            let y = centre(j) - a[1];
            for k in lo(2)..=hi(2) {
                let z = centre(k) - a[2];
                let t = ((x * d[0] + y * d[1] + z * d[2]) * inverse).clamp(0.0, 1.0);
                let (u, v, w) = (x - t * d[0], y - t * d[1], z - t * d[2]);
                if u * u + v * v + w * w <= within {
                    out.push([i, j, k]);
                }
            }
        }
    }
}

/// The voxels the robot's bodies at q come within `margin` of (see [`voxels_near`]), appended to `out`.
pub fn robot_voxels(
    robot: &Robot,
    radius: f64,
    q: &[f64],
    size: f64,
    margin: f64,
    out: &mut Vec<Voxel>,
) -> Result<(), CollisionError> {
    if Scene::capsules(robot) {
        if q.len() != robot.n() {
            return Err(CollisionError::Size { expected: robot.n() });
        }
        let mut origins = Vec::with_capacity(robot.n() + 1);
        fk::origins(robot, q, &mut origins);
        for pair in origins.windows(2) {
            capsule_voxels(&pair[0], &pair[1], radius, size, margin, out);
        }
        return Ok(());
    }
    for (_, shape, at) in robot_shapes(robot, radius, q)? {
        voxels_near(shape.as_ref(), &at, size, margin, out);
    }
    Ok(())
}

/// The voxels within `margin` of the world's obstacles (see [`voxels_near`]) inside the box of voxels
/// `within` (an obstacle as large as a floor has more voxels than a roadmap ever sweeps: the caller names the
/// region it cares about), sorted.
pub fn world_voxels(world: &World, size: f64, margin: f64, within: ([i32; 3], [i32; 3])) -> Vec<Voxel> {
    let mut out = Vec::new();
    let (lo, hi) = within;
    let reach = margin + 0.5 * size * 3f64.sqrt();
    for o in &world.obstacles {
        let (shape, at) = placed(&o.solid, &o.pose);
        let aabb = shape.compute_aabb(&at);
        let clip = |a: f64, b: f64, l: i32, h: i32| {
            ((((a - reach) / size).floor() as i32).max(l), (((b + reach) / size).floor() as i32).min(h))
        };
        let (x0, x1) = clip(aabb.mins.x, aabb.maxs.x, lo[0], hi[0]);
        let (y0, y1) = clip(aabb.mins.y, aabb.maxs.y, lo[1], hi[1]);
        let (z0, z1) = clip(aabb.mins.z, aabb.maxs.z, lo[2], hi[2]);
        for i in x0..=x1 {
            for j in y0..=y1 {
                for k in z0..=z1 {
                    let c = Vector::new((i as f64 + 0.5) * size, (j as f64 + 0.5) * size, (k as f64 + 0.5) * size);
                    if shape.distance_to_point(&at, c, true) <= reach {
                        out.push([i, j, k]);
                    }
                }
            }
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// Whether the robot at q touches or penetrates an obstacle (clearance ≤ 0).
pub fn collides(robot: &Robot, radius: f64, world: &World, q: &[f64]) -> Result<bool, CollisionError> {
    Ok(nearest(robot, radius, world, q)?.is_some_and(|n| n.distance <= 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dh::{robot_from_dh, Convention, DhRow};
    use crate::model::JointKind;

    fn planar2() -> Robot {
        let row = |a: f64| DhRow {
            theta: 0.0,
            d: 0.0,
            a,
            alpha: 0.0,
            joint: Some(JointKind::Revolute),
            name: "q".into(),
            limits: None,
            vmax: None,
            amax: None,
        };
        robot_from_dh("p", Convention::Standard, &[row(1.0), row(0.8)], Iso::identity(), Iso::identity()).unwrap()
    }

    /// The distance from p to the segment ab, written independently of parry.
    fn segment_point(a: Vector3<f64>, b: Vector3<f64>, p: Vector3<f64>) -> f64 {
        let ab = b - a;
        let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
        (a + ab * t - p).norm()
    }

    #[test]
    fn clearance_to_a_sphere_is_the_segment_distance_less_both_radii() {
        let robot = planar2();
        let (r, big) = (0.05, 0.2);
        let centre = Vector3::new(1.2, 0.9, 0.0);
        let world = World {
            obstacles: vec![Obstacle {
                solid: Solid::Sphere { radius: big },
                pose: Iso::translation(centre.x, centre.y, 0.0),
            }],
        };
        for q in [[0.0, 0.0], [0.3, 0.5], [0.9, -0.4], [1.4, 1.0]] {
            let frames = fk::frames(&robot, &q).unwrap();
            let o: Vec<Vector3<f64>> = frames.iter().map(|f| f.translation.vector).collect();
            let expected = segment_point(o[0], o[1], centre).min(segment_point(o[1], o[2], centre)) - r - big;
            let n = nearest(&robot, r, &world, &q).unwrap().unwrap();
            assert!((n.distance - expected).abs() < 1e-9, "q = {q:?}: {} vs {expected}", n.distance);
            // the two points are that far apart when separated
            if expected > 0.0 {
                assert!(((n.on_robot - n.on_obstacle).norm() - expected).abs() < 1e-9);
            }
            assert_eq!(collides(&robot, r, &world, &q).unwrap(), expected <= 0.0);
        }
    }

    #[test]
    fn a_penetration_is_negative_and_touching_collides() {
        let robot = planar2();
        // a box whose near face is 0.1 below the stretched arm (q = 0 lies along x)
        let b = Obstacle {
            solid: Solid::Box { size: Vector3::new(0.4, 0.2, 0.2) },
            pose: Iso::translation(1.0, -0.2, 0.0),
        };
        let world = World { obstacles: vec![b] };
        let n = nearest(&robot, 0.0, &world, &[0.0, 0.0]).unwrap().unwrap();
        assert!((n.distance - 0.1).abs() < 1e-9, "{n:?}");
        assert_eq!(n.obstacle, 0);
        let touching = nearest(&robot, 0.1, &world, &[0.0, 0.0]).unwrap().unwrap();
        assert!(touching.distance.abs() < 1e-9);
        assert!(collides(&robot, 0.1, &world, &[0.0, 0.0]).unwrap(), "touching counts");
        let deep = nearest(&robot, 0.15, &world, &[0.0, 0.0]).unwrap().unwrap();
        assert!((deep.distance + 0.05).abs() < 1e-6, "penetration depth: {deep:?}");
    }

    #[test]
    fn the_closed_form_segment_distance_agrees_with_parry() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(11);
        let mut v =
            || Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        for k in 0..500 {
            let (p1, q1, p2) = (v(), v(), v());
            // every fifth second segment a point, every seventh parallel to the first
            let q2 = if k % 5 == 0 {
                p2
            } else if k % 7 == 0 {
                p2 + (q1 - p1) * 0.5
            } else {
                v()
            };
            let ours = segment_segment_squared(&p1, &q1, &p2, &q2).sqrt();
            let (s1, s2) = (Capsule::new(vector(&p1), vector(&q1), 0.0), Capsule::new(vector(&p2), vector(&q2), 0.0));
            let theirs = query::distance(&Pose::IDENTITY, &s1, &Pose::IDENTITY, &s2).unwrap().distance;
            assert!((ours - theirs).abs() < 1e-9, "case {k}: {ours} vs {theirs}");
        }
    }

    /// Every compiled form of the link-capsule kernel this CPU runs gives the clearances parry gives, and the
    /// fused forms the same numbers bit for bit.
    #[test]
    fn every_form_of_the_capsule_kernel_gives_the_same_clearances() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(5);
        let mut v = |s: f64| Vector3::new(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-s..s));
        // six obstacles (two packs, the second padded): spheres and capsules in every direction
        let obstacles: Vec<(Vector3<f64>, Vector3<f64>, f64)> = (0..6)
            .map(|k| {
                let p = v(1.0);
                let q = if k % 3 == 0 { p } else { p + v(0.5) };
                (p, q, 0.05 + 0.05 * k as f64)
            })
            .collect();
        let world = World {
            obstacles: obstacles
                .iter()
                .map(|&(p, q, r)| {
                    let (mid, d) = ((p + q) / 2.0, q - p);
                    let solid = if d.norm() == 0.0 {
                        Solid::Sphere { radius: r }
                    } else {
                        Solid::Capsule { radius: r, height: d.norm() }
                    };
                    // a capsule stands along its local z
                    let turn = nalgebra::UnitQuaternion::rotation_between(&Vector3::z(), &d)
                        .unwrap_or_else(nalgebra::UnitQuaternion::identity);
                    Obstacle { solid, pose: Iso::from_parts(mid.into(), turn.into()) }
                })
                .collect(),
        };
        let scene = Scene::new(&world);
        for case in 0..200 {
            let origins: Vec<[f64; 3]> = (0..2 + case % 7).map(|_| v(1.2).into()).collect();
            let radius = 0.02 * (case % 3) as f64;
            let mut plain = Vec::new();
            scene.links_packed_body::<Plain>(&origins, radius, &mut plain);
            // parry's segment distances less the radii, link by link (up to the first pair with one in
            // collision; parry's capsule–capsule distance is GJK's, good to about 1e-6 only)
            for (k, d) in plain.iter().enumerate() {
                let link = Capsule::new(vector(&origins[k].into()), vector(&origins[k + 1].into()), 0.0);
                let best = obstacles
                    .iter()
                    .map(|(p, q, r)| {
                        let axis = Capsule::new(vector(p), vector(q), 0.0);
                        query::distance(&Pose::IDENTITY, &link, &Pose::IDENTITY, &axis).unwrap().distance - r - radius
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!((d - best).abs() < 1e-9, "case {case}, link {k}: {d} vs parry's {best}");
            }
            #[cfg(target_arch = "x86_64")]
            {
                let mut forms = Vec::new();
                if crate::spatial::trig::has_fma() {
                    let mut out = Vec::new();
                    // SAFETY: the CPU has FMA and AVX2 (checked just above)
                    unsafe { scene.links_packed_fused(&origins, radius, &mut out) };
                    forms.push(out);
                }
                if crate::spatial::trig::has_avx512() {
                    let mut out = Vec::new();
                    // SAFETY: the CPU has AVX-512 (checked just above)
                    unsafe { scene.links_packed_avx512(&origins, radius, &mut out) };
                    forms.push(out);
                }
                for out in &forms {
                    assert_eq!(out.len(), plain.len(), "case {case}");
                    for (x, y) in out.iter().zip(&plain) {
                        assert!((x - y).abs() < 1e-12, "case {case}: {x} vs {y}");
                    }
                    assert_eq!(format!("{out:?}"), format!("{:?}", forms[0]), "case {case}: fused forms differ");
                }
            }
        }
    }

    #[test]
    fn a_scene_gives_the_clearance_nearest_gives() {
        let robot = planar2();
        let world = World {
            obstacles: vec![
                Obstacle { solid: Solid::Sphere { radius: 0.2 }, pose: Iso::translation(1.2, 0.9, 0.0) },
                Obstacle { solid: Solid::Capsule { radius: 0.1, height: 1.0 }, pose: Iso::translation(-0.8, 0.5, 0.0) },
                Obstacle {
                    solid: Solid::Box { size: Vector3::new(0.3, 0.3, 0.3) },
                    pose: Iso::translation(0.3, -1.1, 0.0),
                },
                Obstacle {
                    solid: Solid::Cylinder { radius: 0.1, height: 1.0 },
                    pose: Iso::translation(1.5, -0.6, 0.0),
                },
            ],
        };
        let scene = Scene::new(&world);
        let qs: Vec<[f64; 2]> = (0..200).map(|k| [k as f64 * 0.031 - 3.0, (k as f64 * 0.057).sin() * 2.5]).collect();
        // four configurations at once through the probe, as the planners batch them
        let (mut probe, mut lane) = (Probe::new(&robot, 0.05), Vec::new());
        for four in qs.chunks(4) {
            probe.prepare4(std::array::from_fn(|l| four[l].as_slice())).unwrap();
            for (l, q) in four.iter().enumerate() {
                let free = probe.clearances_of(&scene, l, q, &mut lane).unwrap();
                let exact = nearest(&robot, 0.05, &world, q).unwrap().unwrap().distance.max(0.0);
                let fast = scene.clearance(&robot, 0.05, q).unwrap();
                // parry's GJK (behind `nearest`) is accurate to about 1e-9 m
                assert!((exact - fast).abs() < 1e-7, "q = {q:?}: {exact} vs {fast}");
                assert_eq!(free, exact > 0.0, "q = {q:?}");
                // per body: each link's own distance, by parry on that link alone
                let mut bodies = Vec::new();
                if scene.clearances(&robot, 0.05, q, &mut bodies).unwrap() {
                    let frames = fk::frames(&robot, q).unwrap();
                    for (b, pair) in frames.windows(2).enumerate() {
                        let (a, c) = (vector(&pair[0].translation.vector), vector(&pair[1].translation.vector));
                        let link = Capsule::new(a, c, 0.05);
                        let own = world
                            .obstacles
                            .iter()
                            .map(|o| {
                                let (shape, at) = placed(&o.solid, &o.pose);
                                query::distance(&Pose::IDENTITY, &link, &at, shape.as_ref()).unwrap().distance
                            })
                            .fold(f64::INFINITY, f64::min);
                        assert!((own - bodies[b]).abs() < 1e-7, "q = {q:?}, link {b}: {own} vs {}", bodies[b]);
                        assert!((own - lane[b]).abs() < 1e-7, "four lanes, q = {q:?}, link {b}");
                    }
                }
            }
        }
    }

    /// The link capsules of random chains (1 to 24 links, so odd and even counts for the kernel that takes
    /// links two at a time) against more spheres and capsules than one pack holds, and a box: each link's
    /// clearance is parry's distance of that link.
    #[test]
    fn link_capsules_of_random_chains_get_the_clearance_parry_gives() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(11);
        let mut place =
            || Iso::translation(rng.random_range(-1.5..1.5), rng.random_range(-1.5..1.5), rng.random_range(-1.0..1.0));
        let mut obstacles: Vec<Obstacle> = (0..3)
            .flat_map(|k| {
                let r = 0.2 + 0.15 * k as f64;
                [
                    Obstacle { solid: Solid::Sphere { radius: r }, pose: place() },
                    Obstacle { solid: Solid::Capsule { radius: r, height: 0.4 }, pose: place() },
                ]
            })
            .collect();
        obstacles.push(Obstacle { solid: Solid::Box { size: Vector3::new(0.3, 0.2, 0.4) }, pose: place() });
        let world = World { obstacles };
        let scene = Scene::new(&world);
        let (mut free_seen, mut hit_seen, mut out) = (0, 0, Vec::new());
        crate::model::testing::on_random_chains(5, |robot, q, _, _| {
            let radius = 0.02;
            let exact = nearest(robot, radius, &world, q).unwrap().unwrap().distance;
            let free = scene.clearances(robot, radius, q, &mut out).unwrap();
            assert_eq!(free, exact > 0.0, "n = {}: {exact}", robot.n());
            if !free {
                hit_seen += 1;
                return;
            }
            free_seen += 1;
            let frames = fk::frames(robot, q).unwrap();
            assert_eq!(out.len(), robot.n());
            for (b, pair) in frames.windows(2).enumerate() {
                let (p1, q1) = (pair[0].translation.vector, pair[1].translation.vector);
                let link = Capsule::new(vector(&p1), vector(&q1), radius);
                // spheres and capsules by the scalar closed form (parry's GJK on two capsules is off by up
                // to a few micrometres), the box by parry
                let own = world
                    .obstacles
                    .iter()
                    .map(|o| {
                        let axis = |h: f64| o.pose * nalgebra::Point3::new(0.0, 0.0, h);
                        match o.solid {
                            Solid::Sphere { radius: r } => {
                                let c = o.pose.translation.vector;
                                segment_segment_squared(&p1, &q1, &c, &c).sqrt() - r - radius
                            }
                            Solid::Capsule { radius: r, height } => {
                                let (p2, q2) = (axis(-height / 2.0).coords, axis(height / 2.0).coords);
                                segment_segment_squared(&p1, &q1, &p2, &q2).sqrt() - r - radius
                            }
                            _ => {
                                let (shape, at) = placed(&o.solid, &o.pose);
                                query::distance(&Pose::IDENTITY, &link, &at, shape.as_ref()).unwrap().distance
                            }
                        }
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!((own - out[b]).abs() < 1e-9, "n = {}, link {b}: {own} vs {}", robot.n(), out[b]);
            }
        });
        assert!(free_seen > 20 && hit_seen > 20, "{free_seen} free, {hit_seen} in collision");
    }

    /// A link capsule's voxels in closed form are the ones parry's distance gives, on random chains.
    #[test]
    fn link_capsule_voxels_are_parrys() {
        let (size, margin) = (0.05, 0.025);
        let (mut checked, mut differ) = (0, 0);
        crate::model::testing::on_random_chains(13, |robot, q, _, _| {
            for radius in [0.0, 0.04] {
                let mut fast = Vec::new();
                robot_voxels(robot, radius, q, size, margin, &mut fast).unwrap();
                let mut slow = Vec::new();
                for (_, shape, at) in robot_shapes(robot, radius, q).unwrap() {
                    voxels_near(shape.as_ref(), &at, size, margin, &mut slow);
                }
                fast.sort_unstable();
                slow.sort_unstable();
                checked += slow.len();
                let (fs, ss): (std::collections::BTreeSet<_>, std::collections::BTreeSet<_>) =
                    (fast.iter().collect(), slow.iter().collect());
                differ += fs.symmetric_difference(&ss).count();
            }
        });
        assert!(checked > 10_000, "{checked} voxels");
        assert!(differ == 0, "{differ} of {checked} voxels differ");
    }

    #[test]
    fn sphere_bodies_get_the_clearance_parry_gives() {
        use crate::model::link::{Collision, Link};
        // planar2 with a sphere of radius 0.05 at its elbow and one at its tool: a sphere model of the arm
        let ball =
            |x: f64| Collision { origin: Iso::translation(x, 0.0, 0.0), shape: LinkShape::Sphere { radius: 0.05 } };
        let offset = planar2().with_links(vec![
            Link::default(),
            Link { collision: vec![ball(0.0)], ..Link::default() },
            Link { collision: vec![ball(0.0), ball(-0.4)], ..Link::default() },
        ]);
        // spheres at the frames' origins only: the origins-only walk
        let centred = planar2().with_links(vec![
            Link::default(),
            Link { collision: vec![ball(0.0)], ..Link::default() },
            Link { collision: vec![ball(0.0)], ..Link::default() },
        ]);
        let turned = Iso::from_parts(
            nalgebra::Translation3::new(0.3, -1.1, 0.1),
            nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 0.7),
        );
        let world = World {
            obstacles: vec![
                Obstacle { solid: Solid::Sphere { radius: 0.2 }, pose: Iso::translation(1.2, 0.9, 0.0) },
                Obstacle { solid: Solid::Capsule { radius: 0.1, height: 1.0 }, pose: Iso::translation(-0.8, 0.5, 0.0) },
                Obstacle { solid: Solid::Box { size: Vector3::new(0.3, 0.4, 0.3) }, pose: turned },
                Obstacle {
                    solid: Solid::Cylinder { radius: 0.1, height: 0.4 },
                    pose: turned * Iso::translation(1.0, 1.0, 0.0),
                },
                // more than four boxes and cylinders (two packs), some along the world's axes, and a hull
                Obstacle {
                    solid: Solid::Box { size: Vector3::new(0.2, 0.3, 0.2) },
                    pose: Iso::translation(-1.0, -0.6, 0.05),
                },
                Obstacle {
                    solid: Solid::Cylinder { radius: 0.15, height: 0.3 },
                    pose: Iso::translation(0.0, 1.3, -0.1),
                },
                Obstacle {
                    solid: Solid::Box { size: Vector3::new(0.5, 0.1, 0.2) },
                    pose: Iso::from_parts(
                        nalgebra::Translation3::new(-0.3, -1.4, 0.0),
                        nalgebra::Rotation3::from_euler_angles(0.0, 0.0, -0.9),
                    ),
                },
                Obstacle {
                    solid: Solid::Hull {
                        points: (0..8)
                            .map(|k| Vector3::new((k & 1) as f64, ((k >> 1) & 1) as f64, (k >> 2) as f64) * 0.2)
                            .collect(),
                    },
                    pose: Iso::translation(1.5, -0.6, -0.1),
                },
            ],
        };
        let scene = Scene::new(&world);
        let mut out = Vec::new();
        for robot in [&offset, &centred] {
            for k in 0..300 {
                let q = [k as f64 * 0.021 - 3.1, (k as f64 * 0.057).sin() * 2.5];
                let exact = nearest(robot, 0.0, &world, &q).unwrap().unwrap().distance;
                let free = scene.clearances(robot, 0.0, &q, &mut out).unwrap();
                assert_eq!(free, exact > 0.0, "q = {q:?}: {exact}");
                if free {
                    let fast = out.iter().fold(f64::INFINITY, |m, d| m.min(*d));
                    assert!((exact - fast).abs() < 1e-7, "q = {q:?}: {exact} vs {fast}");
                }
            }
        }
    }

    /// A chain of slides only takes its sphere centres from an affine map; they must be where the frames put
    /// them: a gantry with tilted axes and turned fixed transforms, spheres off their frames' origins.
    #[test]
    fn a_gantry_of_spheres_gets_the_clearance_parry_gives() {
        use crate::model::chain::Joint;
        use crate::model::link::{Collision, Link};
        use crate::model::JointKind;
        let turn = |x: f64, y: f64, z: f64, r: f64, p: f64, w: f64| {
            Iso::from_parts(nalgebra::Translation3::new(x, y, z), nalgebra::Rotation3::from_euler_angles(r, p, w))
        };
        let slide = |name: &str, pre: Iso, axis: Vector3<f64>, post: Iso, offset: f64| Joint {
            name: name.into(),
            kind: JointKind::Prismatic,
            pre,
            axis: nalgebra::Unit::new_normalize(axis),
            post,
            offset,
            limits: Some((-1.0, 1.0)),
            vmax: None,
            amax: None,
        };
        let joints = vec![
            slide("x", turn(0.1, 0.0, 0.2, 0.0, 0.0, 0.3), Vector3::new(1.0, 0.2, 0.0), Iso::identity(), 0.1),
            slide("y", Iso::identity(), Vector3::y(), turn(0.0, 0.05, 0.0, 0.2, -0.1, 0.0), 0.0),
            slide("z", turn(0.0, 0.0, -0.1, 0.0, 0.4, 0.0), Vector3::new(0.1, 0.0, 1.0), Iso::identity(), -0.2),
        ];
        let ball = |x: f64, y: f64, r: f64| Collision {
            origin: Iso::translation(x, y, 0.05),
            shape: LinkShape::Sphere { radius: r },
        };
        let gantry = Robot::new("gantry", joints, turn(0.0, 0.0, 0.1, 0.0, 0.0, -0.2), Iso::identity())
            .unwrap()
            .with_links(vec![
                Link::default(),
                Link { collision: vec![ball(0.0, 0.1, 0.05)], ..Link::default() },
                Link::default(),
                Link { collision: vec![ball(0.1, 0.0, 0.08), ball(-0.1, 0.2, 0.03)], ..Link::default() },
            ]);
        let world = World {
            obstacles: vec![
                Obstacle { solid: Solid::Sphere { radius: 0.2 }, pose: Iso::translation(0.5, 0.4, 0.3) },
                Obstacle {
                    solid: Solid::Box { size: Vector3::new(0.3, 0.4, 0.3) },
                    pose: turn(-0.4, 0.2, 0.0, 0.3, 0.1, 0.5),
                },
                Obstacle {
                    solid: Solid::Cylinder { radius: 0.1, height: 0.6 },
                    pose: turn(0.2, -0.5, 0.1, 0.0, 0.7, 0.0),
                },
            ],
        };
        let scene = Scene::new(&world);
        let mut probe = Probe::new(&gantry, 0.0);
        assert!(matches!(probe.form, Form::Spheres { centres: Centres::Affine(_), .. }));
        let (mut out, mut free_seen, mut hit_seen) = (Vec::new(), 0, 0);
        for k in 0..400 {
            let q = [(k as f64 * 0.37).sin(), (k as f64 * 0.23).cos(), (k as f64 * 0.11).sin() * 0.8];
            let exact = nearest(&gantry, 0.0, &world, &q).unwrap().unwrap().distance;
            let free = probe.clearances(&scene, &q, &mut out).unwrap();
            assert_eq!(free, exact > 0.0, "q = {q:?}: {exact}");
            if free {
                free_seen += 1;
                let fast = out.iter().fold(f64::INFINITY, |m, d| m.min(*d));
                assert!((exact - fast).abs() < 1e-7, "q = {q:?}: {exact} vs {fast}");
            } else {
                hit_seen += 1;
            }
        }
        assert!(free_seen > 50 && hit_seen > 50, "{free_seen} free, {hit_seen} in collision");
    }

    #[test]
    fn cylinders_and_capsules_stand_along_z() {
        let robot = planar2();
        // a vertical post of radius 0.1 at (1.9, 0): the arm's tip at 1.8 is 0 away from its surface
        for solid in [Solid::Cylinder { radius: 0.1, height: 1.0 }, Solid::Capsule { radius: 0.1, height: 1.0 }] {
            let world = World { obstacles: vec![Obstacle { solid, pose: Iso::translation(1.95, 0.0, 0.0) }] };
            let n = nearest(&robot, 0.0, &world, &[0.0, 0.0]).unwrap().unwrap();
            assert!((n.distance - 0.05).abs() < 1e-9, "{n:?}");
        }
        assert_eq!(nearest(&robot, 0.0, &World::default(), &[0.0, 0.0]).unwrap(), None);
        assert_eq!(nearest(&robot, 0.0, &World::default(), &[0.0]), Err(CollisionError::Size { expected: 2 }));
    }
}
