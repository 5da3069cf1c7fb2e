//! Arm motions: the OMPL bridge, free motions (straight first, else OMPL), the state validity
//! checker, straight-line moves, interpolation, time parameterization, the independent
//! certifier (what it certifies, its verdict) and the bounds on how far links sweep that it
//! relies on.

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
pub mod sweep;
pub mod timing;

pub use cancel::CancelToken;
