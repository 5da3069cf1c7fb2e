//! The downstream example's planning call, kept in a library so that its test can run it.

use std::path::Path;
use tetherplan::plan::Plan;
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::scene::Scene;

/// Loads the scene file at `path` and plans its task with the dual-arm regrasp planner.
pub fn plan_scene(path: &Path) -> tetherplan::Result<Plan> {
    let scene = Scene::load(path)?;
    regrasp::plan(
        &scene.world,
        &scene.task,
        &scene.settings,
        &RegraspSettings::default(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_scene_plans_certified_from_the_core_crate_alone() {
        let path = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/scenes/paper.toml"
        ));
        let plan = plan_scene(path).expect("the paper scene plans");
        assert!(plan.certified);
        assert!(!plan.segments.is_empty());
    }
}
