//! The paper scene's first usable grasp and its two free motions, shared by the benches.

use tetherplan::scene::Scene;
use tetherplan::task::steps::{FreeMotion, Stepper, ToolAt};

/// The transit (home → pre-grasp set, tool hanging) and the transfer (grasp → goal set, tool
/// held) of the first grasp of the paper scene that `single_arm::plan` can use.
pub struct PaperMotions<'w> {
    /// Name of the grasp.
    pub grasp: String,
    /// The transit.
    pub transit: FreeMotion<'w>,
    /// The transfer, from where the transit's planned approach ends.
    pub transfer: FreeMotion<'w>,
}

/// The motions of `scene`'s task arm, found as `single_arm::plan` tries the grasps.
pub fn paper_motions(scene: &Scene) -> PaperMotions<'_> {
    let (world, task) = (&scene.world, &scene.task);
    let group = world.group(&task.arm).expect("the task arm is a group");
    let mut stepper = Stepper::new(
        world,
        &scene.settings,
        task.constrained,
        task.approach_distance,
    );
    let (grasp, (transit, _)) = task
        .grasps
        .iter()
        .find_map(|g| {
            Some((
                g,
                stepper
                    .reach_motion(group, ToolAt::Free(task.start), g)
                    .ok()?,
            ))
        })
        .expect("a grasp of the paper scene is usable");
    stepper
        .reach(group, ToolAt::Free(task.start), grasp)
        .expect("the reach plans");
    let (transfer, _) = stepper
        .carry_motion(group, grasp, &task.goal, true)
        .expect("the transfer is usable");
    PaperMotions {
        grasp: grasp.name.clone(),
        transit,
        transfer,
    }
}
