//! The links' sphere models cached on disk: a model built from the cache is the model built
//! without it, and a damaged entry is ignored and rewritten.
//!
//! Alone in its test binary: it points `XDG_CACHE_HOME` at a folder of its own.

mod support;

use tetherplan::collision::spheres::CoverBall;
use tetherplan::collision::{Acm, CollisionModel};
use tetherplan::robot::urdf::load_urdf;

fn balls(model: &CollisionModel) -> Vec<Vec<CoverBall>> {
    (0..model.link_count())
        .map(|l| {
            model
                .sphere_model(l)
                .map(|s| (0..s.len()).map(|i| s.ball(i)).collect())
                .unwrap_or_default()
        })
        .collect()
}

#[test]
fn a_cached_model_is_the_computed_one_and_a_damaged_entry_is_rewritten() {
    let cache = tempfile::tempdir().expect("tempdir");
    // The only test of this binary: no other thread reads the environment.
    std::env::set_var("XDG_CACHE_HOME", cache.path());
    let robot = load_urdf(&support::bundled_urdf()).expect("bundled robot");
    let acm = Acm::adjacent(&robot);
    let computed = balls(&CollisionModel::new(&robot, &acm, Vec::new()).expect("model"));
    let entries = || -> Vec<std::path::PathBuf> {
        std::fs::read_dir(cache.path().join("tetherplan"))
            .map(|dir| {
                dir.filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.to_string_lossy().contains("spheres-"))
                    .collect()
            })
            .unwrap_or_default()
    };
    assert!(entries().is_empty());
    let written = balls(&CollisionModel::new_cached(&robot, &acm, Vec::new()).expect("model"));
    assert_eq!(written, computed);
    let [entry] = entries().try_into().expect("one entry written");
    let text = std::fs::read_to_string(&entry).expect("entry");
    assert!(text.lines().count() > robot.links().len(), "{text}");
    let read = balls(&CollisionModel::new_cached(&robot, &acm, Vec::new()).expect("model"));
    assert_eq!(read, computed);
    std::fs::write(&entry, "tetherplan-spheres-v2\n0 0 1 2 3\n").expect("damage the entry");
    let repaired = balls(&CollisionModel::new_cached(&robot, &acm, Vec::new()).expect("model"));
    assert_eq!(repaired, computed);
    assert_eq!(std::fs::read_to_string(&entry).expect("entry"), text);
}
