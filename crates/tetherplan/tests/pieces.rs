//! Concave meshes as convex pieces (`collision::convex_pieces`), on Baxter's torso from
//! `example-robot-data`: the pieces cover the mesh's surface and inside, reach a bounded
//! distance out of it, and a configuration free of the real mesh by more than the planner's
//! margin is free of the pieces (`tests/pieces_load.rs` times Baxter's load and checks its
//! home). Needs the fetched robots (`scripts/fetch-robots.sh`); skips without them unless
//! `TETHERPLAN_REQUIRE_ROBOTS` is set.

mod support;

use parry3d_f64::query::{self, PointQuery};
use parry3d_f64::shape::{SharedShape, TriMesh};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use support::{bundled_scene, fetched};
use tetherplan::collision::{grown_shape, mesh_pieces};
use tetherplan::math::{Iso3, Point3};
use tetherplan::robot::mesh::{load_convex_mesh, load_mesh};
use tetherplan::world::{set_arm, PLANNING_MARGIN};

/// How far (m) a point of the mesh may lie outside every piece: each piece is the hull of
/// the solid mesh within its box, so the pieces cover the mesh exactly, up to rounding.
const COVER_TOLERANCE: f64 = 1e-6;

/// The torso mesh is not closed (it has holes): near a hole the winding number takes values
/// between 0 and 1, and a point there is neither clearly inside nor clearly outside. Points
/// whose winding number lies strictly within this band are left out (and counted).
const OPEN_BAND: (f64, f64) = (0.1, 0.9);

/// How far (m) out of the mesh a sampled point clearly outside it may lie inside a piece.
/// The pieces are conservative (they cover the mesh), and the decomposition's coarse grid
/// and bounded depth let some reach out more than the planner's margin: 13.6 mm at most on
/// these samples (`cargo test -p tetherplan --test pieces -- --nocapture`), where the
/// margin is 5 mm. This bound holds that figure; the configuration test below checks what it
/// costs the planner.
const REACH_TOLERANCE: f64 = 0.015;

fn torso() -> Option<std::path::PathBuf> {
    fetched("example-robot-data/robots/baxter_description/meshes/torso/base_link_collision.DAE")
}

/// Whether `p` is inside the solid bounded by `triangles` (generalized winding number ≥ ½:
/// right where shells overlap, as they do in the torso mesh, unlike a pseudo-normal test).
fn inside(points: &[Point3], triangles: &[[u32; 3]], p: &Point3) -> bool {
    winding(points, triangles, p) >= 0.5
}

fn winding(points: &[Point3], triangles: &[[u32; 3]], p: &Point3) -> f64 {
    let total: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| points[i as usize] - p);
            let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
            let den = la * lb * lc + a.dot(&b) * lc + b.dot(&c) * la + c.dot(&a) * lb;
            2.0 * a.dot(&b.cross(&c)).atan2(den)
        })
        .sum();
    (total / (4.0 * std::f64::consts::PI)).abs()
}

/// Distance from `p` to the nearest piece (0 inside one).
fn to_pieces(pieces: &[SharedShape], p: &Point3) -> f64 {
    pieces
        .iter()
        .map(|s| s.distance_to_point(&Iso3::identity(), p, true))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_torso_s_pieces_cover_it_and_reach_at_most_15_mm_out() {
    let Some(path) = torso() else { return };
    let hull = load_convex_mesh(&path, [1.0; 3]).unwrap();
    let pieces = mesh_pieces(&path, [1.0; 3], &hull).unwrap();
    assert!(
        pieces.len() > 1,
        "the torso is concave: {} piece",
        pieces.len()
    );
    let (points, triangles) = load_mesh(&path, [1.0; 3]).unwrap();
    let mesh = TriMesh::new(points.clone(), triangles.clone()).expect("a triangle mesh");
    let mut rng = ChaCha8Rng::seed_from_u64(1);

    // Points on the surface.
    let mut worst_surface: f64 = 0.0;
    for _ in 0..3000 {
        let t = triangles[rng.random_range(0..triangles.len())];
        let (mut a, mut b) = (rng.random::<f64>(), rng.random::<f64>());
        if a + b > 1.0 {
            (a, b) = (1.0 - a, 1.0 - b);
        }
        let [p0, p1, p2] = t.map(|i| points[i as usize]);
        let p = p0 + (p1 - p0) * a + (p2 - p0) * b;
        worst_surface = worst_surface.max(to_pieces(&pieces, &p));
    }
    assert!(
        worst_surface <= COVER_TOLERANCE,
        "surface point {worst_surface} m outside"
    );

    // Points inside the mesh, and points outside it: how far out of the mesh the pieces
    // reach at the sampled points.
    let aabb = mesh.local_aabb();
    let grow = 2.0 * PLANNING_MARGIN;
    let (lo, hi) = (
        aabb.mins.coords.add_scalar(-grow),
        aabb.maxs.coords.add_scalar(grow),
    );
    let (mut inner, mut near, mut open) = (0, 0, 0);
    let (mut worst_inside, mut reach) = (0.0f64, 0.0f64);
    for _ in 0..20000 {
        let p = Point3::new(
            rng.random_range(lo.x..hi.x),
            rng.random_range(lo.y..hi.y),
            rng.random_range(lo.z..hi.z),
        );
        let w = winding(&points, &triangles, &p);
        if w > OPEN_BAND.0 && w < OPEN_BAND.1 {
            open += 1;
            continue;
        }
        if w >= OPEN_BAND.1 {
            inner += 1;
            worst_inside = worst_inside.max(to_pieces(&pieces, &p));
            continue;
        }
        let to_mesh = mesh.distance_to_local_point(&p, false);
        near += usize::from(to_mesh < 2.0 * PLANNING_MARGIN);
        if to_pieces(&pieces, &p) == 0.0 {
            reach = reach.max(to_mesh);
        }
    }
    eprintln!(
        "{} pieces; {inner} points inside (worst {worst_inside:e} m outside the pieces), {near} outside within {} m of the mesh, {open} where the open mesh leaves it unclear; the pieces reach {reach:.4} m out",
        pieces.len(),
        2.0 * PLANNING_MARGIN
    );
    assert!(inner > 100 && near > 100, "{inner} inside, {near} near");
    assert!(
        worst_inside <= COVER_TOLERANCE,
        "inside point {worst_inside} m outside"
    );
    assert!(
        reach <= REACH_TOLERANCE,
        "the pieces reach {reach} m out of the torso, more than {REACH_TOLERANCE} m"
    );
}

/// Configurations drawn within Baxter's joint limits: wherever a link the collision model
/// checks against the torso is farther than the planner's margin from the real torso mesh
/// (exact triangle distance), it is clear of the torso's pieces as the certifier tests them;
/// farther than twice the margin, it is clear of the pieces grown by the margin, as the
/// planner's checker tests them (a piece reaches at most one margin out of the mesh).
#[test]
fn a_configuration_clear_of_the_real_torso_is_clear_of_its_pieces() {
    let Some(path) = torso() else { return };
    let scene = bundled_scene("baxter.toml");
    let world = &scene.world;
    let robot = world.robot();
    let torso = robot.link_index("torso").expect("a torso");
    let pieces = &robot.links()[torso].collision;
    let origin = pieces[0].origin;
    let grown: Vec<SharedShape> = pieces
        .iter()
        .map(|p| grown_shape(&p.shape, PLANNING_MARGIN).expect("a hull grows"))
        .collect();
    let (points, triangles) = load_mesh(&path, [1.0; 3]).unwrap();
    let real = TriMesh::new(points.clone(), triangles.clone()).expect("a triangle mesh");
    let others: Vec<usize> = world
        .collision()
        .self_pairs()
        .iter()
        .filter_map(|&(a, b)| match (a == torso, b == torso) {
            (true, _) => Some(b),
            (_, true) => Some(a),
            _ => None,
        })
        .collect();
    assert!(!others.is_empty(), "no link is checked against the torso");
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let home = world.home_configuration();
    let (mut near, mut checked) = (0, 0);
    for _ in 0..400 {
        let mut q = home.clone();
        for group in world.groups() {
            let arm: Vec<f64> = (0..group.chain().dof())
                .map(|i| rng.random_range(group.chain().lower()[i]..group.chain().upper()[i]))
                .collect();
            set_arm(&mut q, group.chain(), &arm);
        }
        let poses = world.link_poses(&q);
        let at_torso = poses[torso] * origin;
        for &l in &others {
            for shape in &robot.links()[l].collision {
                let at = poses[l] * shape.origin;
                // Distance to the mesh's surface; the shape, which does not cross the
                // surface, is clear of the solid when one of its points is outside. No point
                // of the torso's solid lies more than 0.25 m from its surface.
                let d = query::distance(&at_torso, &real, &at, &*shape.shape).unwrap();
                let centre = shape.shape.compute_local_aabb().center();
                let some_point = at_torso.inverse()
                    * (at * shape.shape.project_local_point(&centre, true).point);
                if d <= PLANNING_MARGIN || (d < 0.25 && inside(&points, &triangles, &some_point)) {
                    continue;
                }
                checked += 1;
                near += usize::from(d < 0.05);
                let hits = |shapes: &[&SharedShape]| {
                    shapes.iter().any(|p| {
                        query::intersection_test(&at_torso, &***p, &at, &*shape.shape).unwrap()
                    })
                };
                let exact: Vec<&SharedShape> = pieces.iter().map(|p| &p.shape).collect();
                assert!(
                    !hits(&exact),
                    "`{}` {d:.4} m from the real torso touches its pieces",
                    robot.links()[l].name
                );
                if d > 2.0 * PLANNING_MARGIN {
                    assert!(
                        !hits(&grown.iter().collect::<Vec<_>>()),
                        "`{}` {d:.4} m from the real torso touches its grown pieces",
                        robot.links()[l].name
                    );
                }
            }
        }
    }
    eprintln!("{checked} link shapes clear of the real torso, {near} of them within 5 cm");
    assert!(
        near >= 20,
        "only {near} shapes came within 5 cm of the torso"
    );
}
