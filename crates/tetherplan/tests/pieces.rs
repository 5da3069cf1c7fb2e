//! Concave meshes as convex pieces (VHACD), on Baxter's torso from `example-robot-data`:
//! the pieces cover the mesh's surface and inside, a point free of the real mesh by more
//! than the planner's margin is free of the pieces, and Baxter's world loads within its
//! budget, first and cached, with its home free of collisions. Needs the fetched robots
//! (`scripts/fetch-robots.sh`); skips without them unless `TETHERPLAN_REQUIRE_ROBOTS` is set.

mod fetched_support;

use fetched_support::fetched;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{SharedShape, TriMesh, TriMeshFlags};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;
use tetherplan::collision::{mesh_pieces, LinkMask};
use tetherplan::math::{Iso3, Point3};
use tetherplan::robot::mesh::{load_convex_mesh, load_mesh};
use tetherplan::scene::Scene;
use tetherplan::world::PLANNING_MARGIN;

/// How far (m) a point of the mesh may lie outside every piece: VHACD's exact hulls hold
/// the mesh's triangles clipped to each part, so the surface is covered up to rounding; the
/// inside up to the parts' voxels (64 along the longest side).
const COVER_TOLERANCE: f64 = 1e-6;

fn torso() -> Option<std::path::PathBuf> {
    fetched("example-robot-data/robots/baxter_description/meshes/torso/base_link_collision.DAE")
}

/// Distance from `p` to the nearest piece (0 inside one).
fn to_pieces(pieces: &[SharedShape], p: &Point3) -> f64 {
    pieces
        .iter()
        .map(|s| s.distance_to_point(&Iso3::identity(), p, true))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_torso_s_pieces_cover_it_and_stay_within_the_planning_margin() {
    let Some(path) = torso() else { return };
    let hull = load_convex_mesh(&path, [1.0; 3]).unwrap();
    let pieces = mesh_pieces(&path, [1.0; 3], &hull).unwrap();
    assert!(pieces.len() > 1, "the torso is concave: {} piece", pieces.len());
    let (points, triangles) = load_mesh(&path, [1.0; 3]).unwrap();
    let mesh = TriMesh::with_flags(points.clone(), triangles.clone(), TriMeshFlags::ORIENTED)
        .expect("the torso is a triangle mesh");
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
    assert!(worst_surface <= COVER_TOLERANCE, "surface point {worst_surface} m outside");

    // Points inside the mesh, and points farther than the margin outside it.
    let aabb = mesh.local_aabb();
    let grow = 2.0 * PLANNING_MARGIN;
    let (lo, hi) = (aabb.mins.coords.add_scalar(-grow), aabb.maxs.coords.add_scalar(grow));
    let (mut inside, mut far, mut worst_inside) = (0, 0, 0.0f64);
    for _ in 0..6000 {
        let p = Point3::new(
            rng.random_range(lo.x..hi.x),
            rng.random_range(lo.y..hi.y),
            rng.random_range(lo.z..hi.z),
        );
        let projection = mesh.project_local_point(&p, true);
        if projection.is_inside {
            inside += 1;
            worst_inside = worst_inside.max(to_pieces(&pieces, &p));
        } else if (projection.point - p).norm() > PLANNING_MARGIN {
            far += 1;
            let d = to_pieces(&pieces, &p);
            assert!(
                d > 0.0,
                "{p:?}: {} m from the real torso but inside a piece",
                (projection.point - p).norm()
            );
        }
    }
    assert!(inside > 100 && far > 100, "{inside} inside, {far} far");
    assert!(worst_inside <= COVER_TOLERANCE, "inside point {worst_inside} m outside");
}

#[test]
fn baxter_loads_in_budget_first_and_cached_with_its_home_free() {
    let Some(_) = torso() else { return };
    let scene = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/scenes/baxter.toml"
    ));
    let scale: f64 = std::env::var("TETHERPLAN_TEST_TIME_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    // A cache folder of its own: the first load computes everything.
    let cache = std::env::temp_dir().join(format!("tetherplan-pieces-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&cache);
    // The only test of this file that reads the cache folder from the environment.
    std::env::set_var("XDG_CACHE_HOME", &cache);
    let start = Instant::now();
    let first = Scene::load(scene).expect("Baxter loads");
    let first_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let cached = Scene::load(scene).expect("Baxter loads again");
    let cached_s = start.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&cache);
    eprintln!("Baxter load: first {first_s:.2} s, cached {cached_s:.3} s");
    assert!(first_s <= 60.0 * scale, "first load {first_s:.1} s");
    assert!(cached_s <= 1.0 * scale, "cached load {cached_s:.2} s");
    for scene in [&first, &cached] {
        let world = &scene.world;
        let torso = world.robot.link_index("torso").unwrap();
        let pieces = world.robot.links()[torso].collision.len();
        assert!(pieces > 1, "torso in {pieces} piece");
        let q = world.home_configuration();
        let poses = world.link_poses(&q);
        let all = LinkMask::all(world.robot.links().len());
        let hit = world.collision().self_collision(&poses, &all);
        assert!(
            hit.is_none(),
            "home in collision: {:?}",
            hit.map(|(a, b)| (world.robot.links()[a].name.clone(), world.robot.links()[b].name.clone()))
        );
    }
    assert_eq!(
        first.world.collision().self_pairs(),
        cached.world.collision().self_pairs()
    );
}
