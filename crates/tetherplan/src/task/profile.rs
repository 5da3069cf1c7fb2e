//! The physics along a plan's segments: θ, and the joint torques that the cable and the
//! tool's weight put on the arm holding the tool (the timing is [`crate::motion::timing`]'s).

use crate::math::Iso3;
use crate::plan::ToolState;
use crate::tether::{joint_torques, Wrench};
use crate::world::{arm_values, Group, World};

/// θ (degrees) at every waypoint, and the joint torques that the cable and the tool's weight
/// put on the arm holding the tool (empty while no arm holds it). Without a tool θ is 0.
pub(super) fn profiles(
    world: &World,
    tool: &ToolState,
    waypoints: &[Vec<f64>],
) -> (Vec<f64>, Vec<Vec<f64>>) {
    let mut theta = Vec::with_capacity(waypoints.len());
    let mut torques = Vec::with_capacity(waypoints.len());
    for q in waypoints {
        match tool {
            ToolState::Resting { pose } => {
                theta.push(world.tether().theta(pose).to_degrees());
                torques.push(Vec::new());
            }
            ToolState::Absent => {
                theta.push(0.0);
                torques.push(Vec::new());
            }
            ToolState::Held { arm, grasp } => {
                let Ok(group) = world.arm(arm) else {
                    theta.push(f64::NAN);
                    torques.push(Vec::new());
                    continue;
                };
                let (th, tau) = held_load(world, group, grasp, q);
                theta.push(th.to_degrees());
                torques.push(tau);
            }
        }
    }
    (theta, torques)
}

/// θ (rad) of the tool and the joint torques `τ = Jᵀ w` (N·m, the arm's joint order) that
/// the cable and the tool's weight put on `group` holding the tool with `grasp` (the TCP in
/// the tool frame) at full configuration `q`.
pub(crate) fn held_load(world: &World, group: &Group, grasp: &Iso3, q: &[f64]) -> (f64, Vec<f64>) {
    let poses = world.link_poses(q);
    let tcp = poses[group.chain().tip_link()];
    let tool_pose = tcp * grasp.inverse();
    let wrench =
        world
            .tether()
            .gripper_wrench(&world.tool().mass, &tool_pose, &tcp.translation.vector);
    let to_base = poses[group.chain().base_link()].rotation.inverse();
    let in_base = Wrench {
        force: to_base * wrench.force,
        moment: to_base * wrench.moment,
    };
    let jacobian = group.chain().jacobian(&arm_values(q, group.chain()));
    (
        world.tether().theta(&tool_pose),
        joint_torques(&jacobian, &in_base).iter().copied().collect(),
    )
}
