//! Arm motions: the OMPL bridge, the state validity checker, straight-line moves,
//! interpolation, time parameterization and the independent certifier.

pub mod cancel;
pub mod certify;
pub mod checker;
pub mod interpolate;
pub mod linear;
pub mod ompl;
pub mod timing;

pub use cancel::CancelToken;
