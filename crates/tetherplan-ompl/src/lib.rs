//! tetherplan's state validity checker for C++ programs that already use OMPL.
//!
//! `include/tetherplan/ompl.hpp` declares, in C++: `tetherplan::Scene` (a scene file loaded
//! and built), `tetherplan::Motion` (the tool resting or held with a grasp, the cable rule,
//! whether θ is checked) and `tetherplan::ValidityChecker`, an
//! `ompl::base::StateValidityChecker` for one arm and one motion that a program plugs into
//! its own `SimpleSetup`, plus `ValidityChecker::certify` (tetherplan's independent
//! certifier on the program's path). This crate builds them into `libtetherplan_ompl.a`;
//! the C++ side (`cpp/plugin.cc`) reaches the Rust checker through the cxx bridge below.
#![warn(missing_docs)]

mod checker;
mod scene;

pub use checker::ArmValidity;
pub use scene::SceneHandle;

#[cxx::bridge(namespace = "tetherplan::plugin_ffi")]
mod ffi {
    /// A pose: position (m) and unit quaternion (x, y, z, w).
    #[derive(Debug, Clone, Copy)]
    struct Pose {
        /// Position (m).
        position: [f64; 3],
        /// Unit quaternion (x, y, z, w); normalized where used.
        quaternion_xyzw: [f64; 4],
    }

    /// Where the tool is while the arm moves.
    #[derive(Debug)]
    enum Carry {
        /// The tool rests at `MotionSpec::pose` (world); the gripper is open.
        Resting,
        /// The moving arm holds the tool with the grasp `MotionSpec::pose` (TCP in the tool
        /// frame).
        Held,
    }

    /// Which part of the cable is an obstacle.
    #[derive(Debug)]
    enum Cable {
        /// Not checked (the unconstrained baseline).
        Ignore,
        /// The whole cable: before the grasp.
        Whole,
        /// All but the grasp clearance next to the connection point: after the grasp.
        AfterGrasp,
    }

    /// One motion's checks.
    #[derive(Debug)]
    struct Motion {
        /// Where the tool is.
        carry: Carry,
        /// The tool's world pose (resting) or the grasp (held).
        pose: Pose,
        /// Which part of the cable is an obstacle.
        cable: Cable,
        /// Whether θ must stay within the threshold.
        check_theta: bool,
    }

    /// The certifier's verdict on a path.
    #[derive(Debug)]
    struct Verdict {
        /// Whether every state and every motion between two states passed.
        certified: bool,
        /// The first failed check and where; empty when certified.
        failure: String,
        /// Largest θ (degrees) met while the tool moved.
        max_theta_deg: f64,
        /// States the certifier checked.
        states_checked: usize,
    }

    extern "Rust" {
        type SceneHandle;
        fn load_scene(path: &str) -> Result<Box<SceneHandle>>;
        fn arms(self: &SceneHandle) -> Vec<String>;
        fn joint_names(self: &SceneHandle) -> Vec<String>;
        fn home(self: &SceneHandle) -> Vec<f64>;
        fn tool_start(self: &SceneHandle) -> Pose;
        fn goal(self: &SceneHandle) -> Pose;
        fn grasp_names(self: &SceneHandle) -> Vec<String>;
        fn grasp(self: &SceneHandle, name: &str) -> Result<Pose>;
        fn threshold_deg(self: &SceneHandle) -> f64;
        fn arm_dof(self: &SceneHandle, arm: &str) -> Result<usize>;
        fn arm_lower(self: &SceneHandle, arm: &str) -> Result<Vec<f64>>;
        fn arm_upper(self: &SceneHandle, arm: &str) -> Result<Vec<f64>>;
        fn arm_values(self: &SceneHandle, arm: &str, robot_q: &[f64]) -> Result<Vec<f64>>;
        fn ik(self: &SceneHandle, arm: &str, robot_q: &[f64], tcp: &Pose) -> Result<Vec<f64>>;
        fn compose(a: &Pose, b: &Pose) -> Result<Pose>;

        type ArmValidity;
        fn make_validity(
            scene: &SceneHandle,
            arm: &str,
            robot_q: &[f64],
            motion: &Motion,
        ) -> Result<Box<ArmValidity>>;
        fn dof(self: &ArmValidity) -> usize;
        fn is_valid(self: &ArmValidity, arm_q: &[f64]) -> bool;
        fn explain(self: &ArmValidity, arm_q: &[f64]) -> String;
        fn certify(self: &ArmValidity, path: &[f64]) -> Result<Verdict>;
    }
}

use checker::make_validity;
use scene::{compose, load_scene};
