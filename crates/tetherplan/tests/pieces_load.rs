//! Baxter's world loads within its budget with its concave meshes in convex pieces
//! (`collision::convex_pieces`): ≤ 60 s the first time (the pieces computed), ≤ 1 s from
//! the cache (`TETHERPLAN_TEST_TIME_SCALE` multiplies both), and its home is free of
//! collisions, which the torso's hull was not. Alone in its file: it points the cache folder
//! (`XDG_CACHE_HOME`) at a fresh directory. Needs the fetched robots; skips without them
//! unless `TETHERPLAN_REQUIRE_ROBOTS` is set.

mod support;

use std::time::Instant;
use support::{fetched, repo_root, time_scale};
use tetherplan::collision::LinkMask;
use tetherplan::scene::Scene;

#[test]
fn baxter_loads_in_budget_first_and_cached_with_its_home_free() {
    let Some(_) = fetched("baxter/baxter.urdf") else {
        return;
    };
    let scene = repo_root().join("assets/scenes/baxter.toml");
    let scene = scene.as_path();
    let scale = time_scale();
    // A cache folder of its own: the first load computes everything.
    let cache = std::env::temp_dir().join(format!("tetherplan-pieces-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&cache);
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
        let torso = world.robot().link_index("torso").unwrap();
        let pieces = world.robot().links()[torso].collision.len();
        assert!(pieces > 1, "torso in {pieces} piece");
        let q = world.home_configuration();
        let poses = world.link_poses(&q);
        let all = LinkMask::all(world.robot().links().len());
        let hit = world.collision().self_collision(&poses, &all);
        assert!(
            hit.is_none(),
            "home in collision: {:?}",
            hit.map(|(a, b)| (
                world.robot().links()[a].name.clone(),
                world.robot().links()[b].name.clone()
            ))
        );
    }
    assert_eq!(
        first.world.collision().self_pairs(),
        cached.world.collision().self_pairs()
    );
}
