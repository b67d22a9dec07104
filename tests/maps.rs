//! The 2-D map planners against geometry written here: every path re-swept densely against the obstacles
//! with this file's own point tests, lengths against shortest paths known in closed form, A* against
//! Dijkstra, the Voronoi path's clearance in a corridor, the potential field's local minimum.

use robo_engine::budget::Budget;
use robo_engine::map::{
    cell_decomposition, grid_search, potential_field, quadtree, visibility_graph, voronoi, FieldOptions, GridOptions,
    Map, MapError, MapPath, Shape, P2,
};

fn p(x: f64, y: f64) -> P2 {
    P2::new(x, y)
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Shape {
    Shape::Polygon(vec![p(x0, y0), p(x1, y0), p(x1, y1), p(x0, y1)])
}

/// The winding number of a polygon around a point (this file's own inside test).
fn winding(v: &[P2], q: P2) -> i32 {
    let mut w = 0;
    for i in 0..v.len() {
        let (a, b) = (v[i], v[(i + 1) % v.len()]);
        let side = (b.x - a.x) * (q.y - a.y) - (q.x - a.x) * (b.y - a.y);
        if a.y <= q.y && b.y > q.y && side > 0.0 {
            w += 1;
        } else if a.y > q.y && b.y <= q.y && side < 0.0 {
            w -= 1;
        }
    }
    w
}

fn seg_dist(a: P2, b: P2, q: P2) -> f64 {
    let d = b - a;
    let t = ((q - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
    (a + d * t - q).norm()
}

/// The clearance of a point from one obstacle, by this file's geometry (negative inside).
fn clearance(o: &Shape, q: P2) -> f64 {
    match o {
        Shape::Circle { center, radius } => (q - center).norm() - radius,
        Shape::Polygon(v) => {
            let d = (0..v.len()).map(|i| seg_dist(v[i], v[(i + 1) % v.len()], q)).fold(f64::INFINITY, f64::min);
            if winding(v, q) != 0 {
                -d
            } else {
                d
            }
        }
    }
}

/// Every point of the path, 1 mm apart, inside the map and `inflate` clear of every obstacle (1 µm slack).
fn assert_free(map: &Map, path: &MapPath, inflate: f64, what: &str) {
    for w in path.waypoints.windows(2) {
        let n = ((w[1] - w[0]).norm() / 1e-3).ceil().max(1.0) as usize;
        for k in 0..=n {
            let q = w[0] + (w[1] - w[0]) * (k as f64 / n as f64);
            assert!(q.x >= inflate - 1e-6 && q.y >= inflate - 1e-6, "{what}: {q:?} outside the map");
            assert!(q.x <= map.size.x - inflate + 1e-6 && q.y <= map.size.y - inflate + 1e-6, "{what}: {q:?} outside");
            for o in &map.obstacles {
                assert!(clearance(o, q) >= inflate - 1e-6, "{what}: {q:?} hits {o:?} ({})", clearance(o, q));
            }
        }
    }
}

fn ends(path: &MapPath, from: P2, to: P2) {
    assert_eq!(path.waypoints.first(), Some(&from));
    assert_eq!(path.waypoints.last(), Some(&to));
}

/// The map of LANGUAGE.md §7.
fn floor() -> Map {
    Map {
        size: p(10.0, 10.0),
        obstacles: vec![
            Shape::Polygon(vec![p(2.0, 2.0), p(4.0, 2.0), p(4.0, 6.0), p(2.0, 6.0)]),
            Shape::Circle { center: p(7.0, 7.0), radius: 1.0 },
        ],
    }
}

fn b() -> Budget {
    Budget::default()
}

#[test]
fn every_method_gives_a_free_path_on_the_floor_map() {
    let m = floor();
    let (from, to) = (p(0.5, 0.5), p(9.0, 9.0));
    let grid = GridOptions { resolution: 0.1, connect: 8, inflate: 0.0, heuristic: true };
    let paths = [
        ("astar", grid_search(&m, from, to, &grid, &b()).unwrap(), 0.0),
        ("dijkstra", grid_search(&m, from, to, &GridOptions { heuristic: false, ..grid }, &b()).unwrap(), 0.0),
        ("visibility", visibility_graph(&m, from, to, 0.0, &b()).unwrap(), 0.0),
        ("visibility 0.2", visibility_graph(&m, from, to, 0.2, &b()).unwrap(), 0.2),
        ("voronoi", voronoi(&m, from, to, 0.05, 0.0, &b()).unwrap(), 0.0),
        ("trapezoids", cell_decomposition(&m, from, to, None, 0.0, &b()).unwrap(), 0.0),
        ("cells", cell_decomposition(&m, from, to, Some(0.25), 0.0, &b()).unwrap(), 0.0),
        ("quadtree", quadtree(&m, from, to, 10.0 / 128.0, 0.0, &b()).unwrap(), 0.0),
        ("quadtree 0.3", quadtree(&m, from, to, 10.0 / 128.0, 0.3, &b()).unwrap(), 0.3),
    ];
    let shortest = paths[2].1.length();
    for (what, path, inflate) in &paths {
        ends(path, from, to);
        assert!(path.reached);
        assert_free(&m, path, *inflate, what);
        assert!(path.length() >= shortest - 1e-9, "{what} shorter than the visibility graph");
    }
    let f = potential_field(&m, from, to, &FieldOptions::for_map(&m), &b()).unwrap();
    assert!(f.reached, "the floor map has no local minimum on the way");
    ends(&f, from, to);
    assert_free(&m, &f, 0.0, "potential field");
}

#[test]
fn astar_costs_what_dijkstra_costs() {
    let m = floor();
    for (from, to) in [(p(0.5, 0.5), p(9.0, 9.0)), (p(9.5, 0.5), p(3.0, 7.5)), (p(5.0, 1.0), p(1.0, 9.0))] {
        for connect in [4, 8] {
            let a = GridOptions { resolution: 0.1, connect, inflate: 0.0, heuristic: true };
            let pa = grid_search(&m, from, to, &a, &b()).unwrap();
            let pd = grid_search(&m, from, to, &GridOptions { heuristic: false, ..a }, &b()).unwrap();
            assert!((pa.length() - pd.length()).abs() < 1e-9, "{} vs {}", pa.length(), pd.length());
            assert!(pa.expanded <= pd.expanded, "A* expands no more than Dijkstra");
            assert_free(&m, &pa, 0.0, "astar");
        }
    }
}

#[test]
fn the_visibility_graph_finds_the_known_shortest_path() {
    // a rectangle [2, 4] × [2, 6] in the way: from (3, 0.5) to (3, 9.5) the shortest way passes its corners
    // (4, 2) and (4, 6): |(3, .5)–(4, 2)| + 4 + |(4, 6)–(3, 9.5)|
    let m = Map { size: p(10.0, 10.0), obstacles: vec![rect(2.0, 2.0, 4.0, 6.0)] };
    let (from, to) = (p(3.0, 0.5), p(3.0, 9.5));
    let path = visibility_graph(&m, from, to, 0.0, &b()).unwrap();
    let known = (1.0f64 + 1.5 * 1.5).sqrt() + 4.0 + (1.0f64 + 3.5 * 3.5).sqrt();
    assert!((path.length() - known).abs() < 1e-12, "{} vs {known}", path.length());
    assert_free(&m, &path, 0.0, "visibility");
    // grown by r: the same way offset by r, with an arc around each of the two corners
    let r = 0.25;
    let grown = visibility_graph(&m, from, to, r, &b()).unwrap();
    assert_free(&m, &grown, r, "grown visibility");
    // closed form: the tangent from the start to the disc around (4, 2), the arc on it to the offset side
    // (normal +x), the side, the arc on the disc around (4, 6), the tangent to the goal
    let tangent = |q: P2, c: P2| ((q - c).norm_squared() - r * r).sqrt();
    let (c0, c1) = (p(4.0, 2.0), p(4.0, 6.0));
    // a tangent point lies acos(r / l) from the direction to the outer point
    let (d0, d1) = (from - c0, to - c1);
    let sweep0 = -(d0.y.atan2(d0.x) + (r / d0.norm()).acos());
    let sweep1 = d1.y.atan2(d1.x) - (r / d1.norm()).acos();
    assert!(sweep0 > 0.0 && sweep1 > 0.0);
    let known = tangent(from, c0) + r * sweep0 + 4.0 + r * sweep1 + tangent(to, c1);
    assert!((grown.length() - known).abs() < 2e-4 * known, "{} vs {known}", grown.length());
}

#[test]
fn voronoi_keeps_half_the_corridor_width() {
    // a corridor 2 m wide between two walls, y ∈ [4, 6]
    let m = Map { size: p(10.0, 10.0), obstacles: vec![rect(1.0, 0.0, 9.0, 4.0), rect(1.0, 6.0, 9.0, 10.0)] };
    let (from, to) = (p(0.5, 5.0), p(9.5, 5.0));
    let path = voronoi(&m, from, to, 0.05, 0.0, &b()).unwrap();
    ends(&path, from, to);
    assert_free(&m, &path, 0.0, "voronoi");
    // inside the corridor every waypoint is 1 m from both walls
    let inner: Vec<_> = path.waypoints.iter().filter(|q| q.x > 2.0 && q.x < 8.0).collect();
    assert!(!inner.is_empty());
    for q in inner {
        let c = m.obstacles.iter().map(|o| clearance(o, *q)).fold(f64::INFINITY, f64::min);
        assert!((c - 1.0).abs() < 1e-3, "clearance {c} at {q:?}");
    }
}

#[test]
fn cells_and_quadtree_stay_within_one_and_a_half_of_the_shortest() {
    // a wall with a gap: the shortest path through the gap's corner is known
    let m = Map { size: p(10.0, 10.0), obstacles: vec![rect(4.0, 0.0, 5.0, 7.0), rect(6.0, 3.0, 7.0, 10.0)] };
    let (from, to) = (p(1.0, 1.0), p(9.0, 9.0));
    // over the first wall's top side, under the second's bottom side
    let known =
        (p(4.0, 7.0) - from).norm() + 1.0 + (p(6.0, 3.0) - p(5.0, 7.0)).norm() + 1.0 + (to - p(7.0, 3.0)).norm();
    let vis = visibility_graph(&m, from, to, 0.0, &b()).unwrap();
    assert!((vis.length() - known).abs() < 1e-9, "{} vs {known}", vis.length());
    for (what, path) in [
        ("trapezoids", cell_decomposition(&m, from, to, None, 0.0, &b()).unwrap()),
        ("cells", cell_decomposition(&m, from, to, Some(0.2), 0.0, &b()).unwrap()),
        ("quadtree", quadtree(&m, from, to, 10.0 / 128.0, 0.0, &b()).unwrap()),
    ] {
        ends(&path, from, to);
        assert_free(&m, &path, 0.0, what);
        assert!(path.length() <= 1.5 * known, "{what}: {} vs {known}", path.length());
    }
}

#[test]
fn the_potential_field_reports_the_local_minimum_of_a_u() {
    // a U open to the left, the goal to its right: the start inside the U is trapped
    let u = Shape::Polygon(vec![
        p(4.0, 3.0),
        p(7.0, 3.0),
        p(7.0, 7.0),
        p(4.0, 7.0),
        p(4.0, 6.0),
        p(6.0, 6.0),
        p(6.0, 4.0),
        p(4.0, 4.0),
    ]);
    let m = Map { size: p(10.0, 10.0), obstacles: vec![u] };
    let f = potential_field(&m, p(5.0, 5.0), p(9.0, 5.0), &FieldOptions::for_map(&m), &b()).unwrap();
    assert!(!f.reached);
    let robo_engine::map::Built::Field { minimum: Some(q), .. } = f.built else { panic!("no minimum") };
    assert!(q.x > 4.0 && q.x < 6.0 && (q.y - 5.0).abs() < 0.2, "{q:?}");
    assert_free(&m, &f, 0.0, "field");
    // outside the U, the same goal is reached
    let g = potential_field(&m, p(1.0, 1.0), p(9.0, 5.0), &FieldOptions::for_map(&m), &b()).unwrap();
    assert!(g.reached);
}

#[test]
fn shortcutting_shortens_and_stays_free() {
    let m = floor();
    let (from, to) = (p(0.5, 0.5), p(9.0, 9.0));
    let grid = GridOptions { resolution: 0.1, connect: 4, inflate: 0.2, heuristic: true };
    let a = grid_search(&m, from, to, &grid, &b()).unwrap();
    let w = robo_engine::map::shortcut(&m, &a.waypoints, 0.2, 500, 3, &b()).unwrap();
    let short = MapPath { waypoints: w, ..a.clone() };
    ends(&short, from, to);
    assert_free(&m, &short, 0.2, "shortcut");
    let best = visibility_graph(&m, from, to, 0.2, &b()).unwrap().length();
    assert!(
        short.length() < a.length() - 1.0 && short.length() >= best - 1e-9,
        "{} {} {best}",
        short.length(),
        a.length()
    );
}

#[test]
fn blocked_outside_and_unreachable_are_errors() {
    let m = floor();
    let grid = GridOptions { resolution: 0.1, connect: 8, inflate: 0.0, heuristic: true };
    assert!(matches!(
        grid_search(&m, p(3.0, 3.0), p(9.0, 9.0), &grid, &b()),
        Err(MapError::Blocked { goal: false, obstacle: Some(0), .. })
    ));
    assert!(matches!(
        visibility_graph(&m, p(0.5, 0.5), p(11.0, 9.0), 0.0, &b()),
        Err(MapError::Outside { goal: true })
    ));
    // a goal walled in
    let walled = Map { size: p(10.0, 10.0), obstacles: vec![rect(6.0, 6.0, 10.0, 7.0), rect(6.0, 6.0, 7.0, 10.0)] };
    let to = p(9.0, 9.0);
    for r in [
        grid_search(&walled, p(1.0, 1.0), to, &grid, &b()),
        visibility_graph(&walled, p(1.0, 1.0), to, 0.0, &b()),
        voronoi(&walled, p(1.0, 1.0), to, 0.05, 0.0, &b()),
        cell_decomposition(&walled, p(1.0, 1.0), to, None, 0.0, &b()),
        quadtree(&walled, p(1.0, 1.0), to, 0.1, 0.0, &b()),
    ] {
        assert!(matches!(r, Err(MapError::Unreachable { .. })), "{:?}", r.map(|p| p.waypoints));
    }
}

/// Random maps (not square, convex polygons, Ls and circles, some past the border or overlapping): every
/// method's path is free and ends where asked, or the method says why not; nothing beats the visibility
/// graph; A* costs what Dijkstra costs.
#[test]
fn random_maps_hold_every_method_to_the_same_rules() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(5);
    let mut solved = 0;
    for case in 0..24 {
        let size = p(rng.random_range(4.0..20.0), rng.random_range(4.0..20.0));
        let mut obstacles = Vec::new();
        for _ in 0..rng.random_range(1..8) {
            let c = p(rng.random_range(0.0..size.x), rng.random_range(0.0..size.y));
            let r = rng.random_range(0.2..0.15 * size.x.min(size.y));
            let kind = rng.random_range(0..3);
            if kind == 0 {
                obstacles.push(Shape::Circle { center: c, radius: r });
            } else if kind == 1 {
                // an L (not convex), turned
                let t = 0.35 * r;
                let turn = rng.random_range(0.0..std::f64::consts::TAU);
                let (cs, sn) = (turn.cos(), turn.sin());
                let l = [(0.0, 0.0), (2.0 * r, 0.0), (2.0 * r, t), (t, t), (t, 2.0 * r), (0.0, 2.0 * r)];
                obstacles
                    .push(Shape::Polygon(l.iter().map(|&(x, y)| c + p(cs * x - sn * y, sn * x + cs * y)).collect()));
            } else {
                let k = rng.random_range(3..7);
                let turn = rng.random_range(0.0..std::f64::consts::TAU);
                obstacles.push(Shape::Polygon(
                    (0..k)
                        .map(|i| {
                            let a = turn + std::f64::consts::TAU * i as f64 / k as f64;
                            c + p(a.cos(), a.sin()) * r
                        })
                        .collect(),
                ));
            }
        }
        let m = Map { size, obstacles };
        let free = |q: P2| m.obstacles.iter().all(|o| clearance(o, q) > 0.05);
        let pick = |rng: &mut rand::rngs::ChaCha8Rng| loop {
            let q = p(rng.random_range(0.1..size.x - 0.1), rng.random_range(0.1..size.y - 0.1));
            if free(q) {
                return q;
            }
        };
        let (from, to) = (pick(&mut rng), pick(&mut rng));
        let scale = size.x.max(size.y);
        let best = match visibility_graph(&m, from, to, 0.0, &b()) {
            Ok(v) => {
                ends(&v, from, to);
                assert_free(&m, &v, 0.0, &format!("case {case} visibility"));
                v.length()
            }
            Err(MapError::Unreachable { .. }) => continue,
            Err(e) => panic!("case {case}: visibility graph {e:?}"),
        };
        solved += 1;
        let grid = GridOptions { resolution: scale / 100.0, connect: 8, inflate: 0.0, heuristic: true };
        let runs = [
            ("astar", grid_search(&m, from, to, &grid, &b())),
            ("voronoi", voronoi(&m, from, to, scale / 200.0, 0.0, &b())),
            ("trapezoids", cell_decomposition(&m, from, to, None, 0.0, &b())),
            ("cells", cell_decomposition(&m, from, to, Some(scale / 80.0), 0.0, &b())),
            ("quadtree", quadtree(&m, from, to, scale / 128.0, 0.0, &b())),
            ("field", potential_field(&m, from, to, &FieldOptions::for_map(&m), &b())),
        ];
        for (what, r) in runs {
            let what = format!("case {case} {what}");
            match r {
                Ok(path) => {
                    assert_eq!(path.waypoints[0], from, "{what}");
                    if path.reached {
                        assert_eq!(path.waypoints.last(), Some(&to), "{what}");
                        assert!(path.length() >= best - 1e-9, "{what} beats the visibility graph");
                    }
                    assert_free(&m, &path, 0.0, &what);
                }
                // the cells may be too coarse for a gap the exact methods pass
                Err(MapError::Unreachable { .. } | MapError::Coarse { .. }) => {
                    assert!(!what.ends_with("trapezoids"), "{what}: the exact decomposition is complete")
                }
                Err(e) => panic!("{what}: {e:?}"),
            }
        }
        if let (Ok(a), Ok(d)) = (
            grid_search(&m, from, to, &grid, &b()),
            grid_search(&m, from, to, &GridOptions { heuristic: false, ..grid }, &b()),
        ) {
            assert!((a.length() - d.length()).abs() < 1e-9, "case {case}: A* {} Dijkstra {}", a.length(), d.length());
        }
        // a disc robot
        let r = 0.1;
        if m.point_free(from, r) && m.point_free(to, r) {
            if let Ok(v) = visibility_graph(&m, from, to, r, &b()) {
                assert_free(&m, &v, r, &format!("case {case} disc"));
            }
        }
    }
    assert!(solved >= 15, "most random maps connect start and goal ({solved})");
}

#[test]
fn the_same_start_and_goal_is_a_path_of_length_zero() {
    let m = floor();
    let q = p(8.0, 2.0);
    let grid = GridOptions { resolution: 0.1, connect: 8, inflate: 0.0, heuristic: true };
    for (what, r) in [
        ("astar", grid_search(&m, q, q, &grid, &b())),
        ("visibility", visibility_graph(&m, q, q, 0.2, &b())),
        ("voronoi", voronoi(&m, q, q, 0.05, 0.0, &b())),
        ("trapezoids", cell_decomposition(&m, q, q, None, 0.0, &b())),
        ("quadtree", quadtree(&m, q, q, 0.1, 0.0, &b())),
        ("field", potential_field(&m, q, q, &FieldOptions::for_map(&m), &b())),
    ] {
        let path = r.unwrap_or_else(|e| panic!("{what}: {e:?}"));
        ends(&path, q, q);
        assert!(path.reached && path.length() == 0.0, "{what}: {:?}", path.waypoints);
    }
}

#[test]
fn trapezoids_stay_free_where_sides_leave_through_the_floor() {
    // a triangle whose slanted sides cross y = 0 and y = 10 inside slabs
    let m = Map {
        size: p(10.0, 10.0),
        obstacles: vec![
            Shape::Polygon(vec![p(3.0, -2.0), p(6.0, 4.0), p(2.0, 3.0)]),
            Shape::Polygon(vec![p(5.0, 12.0), p(7.5, 5.0), p(9.0, 11.0)]),
        ],
    };
    for (from, to) in [(p(1.0, 0.5), p(9.5, 0.5)), (p(0.5, 9.5), p(9.8, 1.0)), (p(1.0, 5.0), p(9.5, 9.8))] {
        let path = cell_decomposition(&m, from, to, None, 0.0, &b()).unwrap();
        ends(&path, from, to);
        assert_free(&m, &path, 0.0, "trapezoids");
        let best = visibility_graph(&m, from, to, 0.0, &b()).unwrap().length();
        assert!(path.length() >= best - 1e-9 && path.length() <= 1.5 * best, "{} vs {best}", path.length());
    }
}
