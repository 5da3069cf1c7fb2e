//! Arm motions: the OMPL bridge, the state validity checker, straight-line moves,
//! interpolation, time parameterization, the independent certifier and the bounds on how far
//! links sweep that it relies on.

pub mod cancel;
pub mod certify;
pub mod checker;
pub mod interpolate;
pub mod linear;
pub mod ompl;
pub mod sweep;
pub mod timing;

pub use cancel::CancelToken;
