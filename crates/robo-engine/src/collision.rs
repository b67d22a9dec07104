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
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, Shape};

use crate::kinematics::fk;
use crate::model::link::Shape as LinkShape;
use crate::model::{Iso, Robot};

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

/// A world prepared for many clearance queries (a planner's): the obstacles' parry shapes made once, and
/// spheres and capsules also as segments (a point is a segment of length 0), for the closed-form
/// segment–segment distance of link capsules against them.
pub struct Scene {
    obstacles: Vec<(Box<dyn Shape>, Pose)>,
    /// (a, b, radius) of each sphere and capsule obstacle, in world coordinates.
    segments: Vec<(Vector3<f64>, Vector3<f64>, f64)>,
    /// The other obstacles (boxes, cylinders), for parry.
    others: Vec<usize>,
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
        Scene { obstacles: world.obstacles.iter().map(|o| placed(&o.solid, &o.pose)).collect(), segments, others }
    }

    /// The clearance at q, the distance only (no closest points): 0 when touching or penetrating, infinite
    /// without obstacles. Link capsules are made on the stack; URDF shapes through [`robot_shapes`].
    pub fn clearance(&self, robot: &Robot, radius: f64, q: &[f64]) -> Result<f64, CollisionError> {
        if self.obstacles.is_empty() {
            return Ok(f64::INFINITY);
        }
        let mut best = f64::INFINITY;
        let mut check = |shape: &dyn Shape, p1: &Pose| -> bool {
            for (obstacle, p2) in &self.obstacles {
                // (only reached for URDF shapes: every obstacle through parry)
                if let Ok(d) = query::distance(p1, shape, p2, obstacle.as_ref()) {
                    best = best.min(d.distance);
                    if best <= 0.0 {
                        return true;
                    }
                }
            }
            false
        };
        if robot.links().iter().all(|l| l.collision.is_empty()) {
            if q.len() != robot.n() {
                return Err(CollisionError::Size { expected: robot.n() });
            }
            let frames = fk::frames(robot, q).map_err(|_| CollisionError::Size { expected: robot.n() })?;
            let mut best = f64::INFINITY;
            for pair in frames.windows(2) {
                let (a, b) = (pair[0].translation.vector, pair[1].translation.vector);
                // spheres and capsules: the closed form
                for (p, q2, r) in &self.segments {
                    let d = segment_segment_squared(&a, &b, p, q2).sqrt() - radius - r;
                    if d <= 0.0 {
                        return Ok(0.0);
                    }
                    best = best.min(d);
                }
                // boxes and cylinders: parry
                let (ga, gb) = (vector(&a), vector(&b));
                let ball;
                let capsule;
                let (shape, pose): (&dyn Shape, Pose) = if (b - a).norm() < 1e-12 {
                    ball = Ball::new(radius);
                    (&ball, Pose::from_translation(ga))
                } else {
                    capsule = Capsule::new(ga, gb, radius);
                    (&capsule, Pose::IDENTITY)
                };
                for &k in &self.others {
                    let (obstacle, p2) = &self.obstacles[k];
                    if let Ok(d) = query::distance(&pose, shape, p2, obstacle.as_ref()) {
                        if d.distance <= 0.0 {
                            return Ok(0.0);
                        }
                        best = best.min(d.distance);
                    }
                }
            }
            return Ok(best);
        }
        for (_, shape, p1) in robot_shapes(robot, radius, q)? {
            if check(shape.as_ref(), &p1) {
                return Ok(0.0);
            }
        }
        Ok(best)
    }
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
        for k in 0..200 {
            let q = [k as f64 * 0.031 - 3.0, (k as f64 * 0.057).sin() * 2.5];
            let exact = nearest(&robot, 0.05, &world, &q).unwrap().unwrap().distance.max(0.0);
            let fast = scene.clearance(&robot, 0.05, &q).unwrap();
            // parry's GJK (behind `nearest`) is accurate to about 1e-9 m
            assert!((exact - fast).abs() < 1e-7, "q = {q:?}: {exact} vs {fast}");
        }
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
