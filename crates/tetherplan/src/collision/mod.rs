//! Collision checking for the state validity checker, with parry3d-f64.
//!
//! - [`Acm`]: the allowed-collision matrix (adjacent links, SRDF `<disable_collisions>`,
//!   pairs found by sampling, cached on disk).
//! - [`CollisionModel`]: the robot's shapes with a bounding sphere per link, the
//!   self-collision pairs the matrix leaves, and the static [`Obstacle`]s; queries for
//!   self-collision, obstacles, a moving shape (the tool) and a capsule (the cable).
//! - [`PreparedCheck`]: the check of one motion (one [`LinkMask`] of moving links) with its
//!   pair lists prebuilt, for the hot path.
//!
//! - A link's cylinder with a ball at each end (a capsule in standard URDF) is tested as
//!   that capsule (`capsules`).
//! - [`convex_pieces`]: concave meshes as the convex pieces of their VHACD decomposition,
//!   cached on disk.
//! - [`screen`]: the states of one motion screened several at once (SIMD lanes) by the
//!   sphere models, so that the exact tests run only where the balls cannot clear a state.
//! - [`spheres`]: the conservative sphere model of each link (balls covering its shapes,
//!   with inner balls inside them), which proves most pairs apart or touching before any
//!   exact test; [`hull`]: a hill-climbing support map for convex hulls, for those tests.
//! - `tree`: a bounding-sphere tree over each link's shapes, so that a link of hundreds of
//!   convex pieces is tested through the pieces near the other shape only.
//!
//! The files form layers, each importing only from those before it (the crate's layer test
//! holds this order): plain shapes and distances (`hull`, `fit`, `distance`, `mask`,
//! `shape`, `tree`); the sphere covers and the allowed-collision matrix (`spheres`, `capsules`,
//! `disk_cache`, `sphere_cache`, `acm`); concave meshes as convex pieces (`pieces`); the
//! model that assembles them and its checks (`geometry`, `fixed`, `model`, `prepared`,
//! `sampling`, `screen`).
//!
//! No padding is applied here: inflate shapes before building the model if a margin is
//! wanted.

mod acm;
mod capsules;
mod disk_cache;
mod distance;
mod fit;
mod fixed;
mod geometry;
pub mod hull;
mod mask;
mod model;
mod pieces;
mod prepared;
mod sampling;
pub mod screen;
mod shape;
mod sphere_cache;
pub mod spheres;
mod tree;

pub use acm::{Acm, AllowReason};
pub use mask::LinkMask;
pub use model::{CollisionModel, MovingShape, PairList};
pub use pieces::{convex_pieces, mesh_pieces, CONVEX_ENOUGH};
pub use prepared::{CheckScratch, Contact, PreparedCheck};
pub use sampling::DEFAULT_SAMPLES;
pub use shape::{grown_shape, Obstacle, UngrowableShape};
