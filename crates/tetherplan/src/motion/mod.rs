//! Arm motions: the OMPL bridge, free motions (straight first, else OMPL), the state validity
//! checker, straight-line moves, interpolation, the blended curves and their time-optimal
//! parameterization (TOPP-RA), the independent
//! certifier (what it certifies, its verdict) and the bounds on how far links sweep that it
//! relies on.

pub mod blend;
pub mod cancel;
pub mod certificate;
pub mod certify;
pub mod checker;
pub mod description;
#[cfg(feature = "ompl")]
pub mod free;
pub mod interpolate;
pub mod linear;
#[cfg(feature = "ompl")]
pub mod ompl;
pub mod planner;
pub mod shape_groups;
pub mod sweep;
pub mod timing;
pub mod toppra;

pub use cancel::CancelToken;
