//! The soak command's core on a few random tasks: every returned plan re-checks clean.

use std::path::Path;
use tetherplan::experiment::soak::soak;
use tetherplan::scene::Scene;

#[test]
fn random_tasks_return_only_safe_plans_and_are_reproducible() {
    let scene =
        Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/paper.toml"))
            .expect("paper scene");
    let counts = soak(&scene, 4, 11).expect("runs");
    assert_eq!(counts.tasks, 4);
    assert_eq!(counts.violations, 0, "{counts:?}");
    assert!(counts.plans <= counts.tasks);
    assert_eq!(soak(&scene, 4, 11).expect("runs"), counts);
}
