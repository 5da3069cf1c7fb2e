//! Arm motions: the OMPL bridge, the state validity checker, straight-line moves,
//! time parameterization and the independent certifier.

pub mod linear;
pub mod timing;
