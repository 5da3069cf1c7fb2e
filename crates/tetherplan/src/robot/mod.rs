//! The robot: kinematic tree from URDF, planning groups, FK, Jacobian, IK and geometry.

pub mod chain;
pub mod ik;
pub mod limits;
pub mod mesh;
pub mod model;
pub mod urdf;

pub use chain::{Chain, ChainJoint};
pub use limits::JointLimits;
pub use model::{Joint, JointKind, Link, LinkShape, Mimic, Robot};
