//! The validity checker behind `tetherplan::ValidityChecker`: the core's planner checker
//! ([`ArmChecker`]) for one arm and one motion, owning the scene it borrows, plus the arm's
//! joint limits and the independent certifier for the program's paths.

use crate::ffi::{Cable, Carry, Motion, Verdict};
use crate::scene::{iso, SceneHandle};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Arc;
use tetherplan::error::{Error, Result};
use tetherplan::motion::certify::certify_motion;
use tetherplan::motion::checker::{ArmChecker, CableRule, Carry as CoreCarry, MotionSpec};
use tetherplan::motion::description::{Motion as CertifiedMotion, ToolState};
use tetherplan::scene::Scene;
use tetherplan::world::{set_arm, Group};

type BorrowedChecker<'a> = ArmChecker<'a>;

self_cell::self_cell!(
    /// An [`ArmChecker`] together with the scene it borrows.
    struct OwnedChecker {
        owner: Arc<Scene>,
        #[covariant]
        dependent: BorrowedChecker,
    }
);

/// One arm's validity checker for one motion, as C++ holds it.
pub struct ArmValidity {
    checker: OwnedChecker,
    /// The arm's index in the world's groups.
    group: usize,
    robot_q: Vec<f64>,
    tool: ToolState,
    tool_was_grasped: bool,
}

/// The checker of a motion of `arm` with the rest of the robot at `robot_q`.
pub fn make_validity(
    scene: &SceneHandle,
    arm: &str,
    robot_q: &[f64],
    motion: &Motion,
) -> Result<Box<ArmValidity>> {
    let group = scene.scene.world.arm_index(arm)?;
    let robot_q = scene.robot_configuration(robot_q)?.to_vec();
    let pose = iso(&motion.pose)?;
    let (carry, tool) = match motion.carry {
        Carry::Resting => (CoreCarry::Resting(pose), ToolState::Resting { pose }),
        Carry::Held => (
            CoreCarry::Held(pose),
            ToolState::Held {
                arm: arm.to_owned(),
                grasp: pose,
            },
        ),
        _ => return Err(Error::Query("motion: unknown carry".into())),
    };
    let cable = match motion.cable {
        Cable::Ignore => CableRule::Ignore,
        Cable::Whole => CableRule::Whole,
        Cable::AfterGrasp => CableRule::AfterGrasp,
        _ => return Err(Error::Query("motion: unknown cable rule".into())),
    };
    let spec = MotionSpec {
        carry,
        cable,
        check_theta: motion.check_theta,
    };
    let checker = OwnedChecker::try_new(Arc::clone(&scene.scene), |scene| {
        ArmChecker::new(&scene.world, &scene.world.groups()[group], &robot_q, spec)
    })?;
    Ok(Box::new(ArmValidity {
        checker,
        group,
        robot_q,
        tool,
        tool_was_grasped: cable == CableRule::AfterGrasp,
    }))
}

impl ArmValidity {
    fn group(&self) -> &Group {
        &self.checker.borrow_owner().world.groups()[self.group]
    }

    /// The arm's number of joints: the dimension of the state space.
    pub fn dof(&self) -> usize {
        self.group().chain().dof()
    }

    /// Whether the arm configuration `arm_q` is valid: within the joint limits, and
    /// collision, tool, cable and θ checks as the motion says. A panic is caught and makes
    /// the state invalid (invalid is always safe for a planner).
    pub fn is_valid(&self, arm_q: &[f64]) -> bool {
        catch_unwind(AssertUnwindSafe(|| {
            self.group().chain().within_limits(arm_q)
                && self.checker.borrow_dependent().check(arm_q)
        }))
        .unwrap_or(false)
    }

    /// Why `arm_q` is invalid, in words; empty when it is valid.
    pub fn explain(&self, arm_q: &[f64]) -> String {
        let chain = self.group().chain();
        if arm_q.len() == chain.dof() && !chain.within_limits(arm_q) {
            return "outside the joint limits".to_owned();
        }
        self.checker
            .borrow_dependent()
            .explain(arm_q)
            .unwrap_or_default()
    }

    /// The independent certifier's verdict on the arm path `path` (states row by row, one
    /// value per arm joint), the rest of the robot still: every state and every motion
    /// between two states, at the scene's certifier step.
    pub fn certify(&self, path: &[f64]) -> Result<Verdict> {
        let group = self.group();
        let dof = group.chain().dof();
        if path.is_empty() || path.len() % dof != 0 {
            return Err(Error::Query(format!(
                "path: {} values is not a whole number of {dof}-joint states",
                path.len()
            )));
        }
        let waypoints: Vec<Vec<f64>> = path
            .chunks(dof)
            .map(|arm_q| {
                let mut q = self.robot_q.clone();
                set_arm(&mut q, group.chain(), arm_q);
                q
            })
            .collect();
        let certificate = self.checker.with_dependent(|scene, _| {
            let motion = CertifiedMotion {
                waypoints: &waypoints,
                blends: &[],
                tool: &self.tool,
                tool_was_grasped: self.tool_was_grasped,
                gripping: None,
            };
            certify_motion(&scene.world, 0, &motion, &scene.settings.certify)
        });
        Ok(Verdict {
            certified: certificate.certified,
            failure: certificate
                .failure
                .map(|f| format!("{:?} at state {:.2}: {}", f.check, f.waypoint, f.detail))
                .unwrap_or_default(),
            max_theta_deg: certificate.max_theta_deg,
            states_checked: certificate.states_checked,
        })
    }
}
