//! Red-blood-cell obstacles as rapier rigid bodies carried by the flow (docs/obstacles.md).
//!
//! The vessel is a fixed rapier trimesh; the bodies are convex discs (or spheres) moved by
//! Stokes drag toward the local flow, colliding with the wall and each other through rapier,
//! and touching the robot through a Hertz law that acts on both.

mod model;
mod near;
mod rapier_set;
mod shape;
mod tube;
mod wall;
mod world;

pub use model::{ObstacleModel, ObstacleModelRef};
pub use shape::ObstacleGeometry;
pub use tube::tube_mesh;
pub use wall::{LumenCheck, ObstacleWall};
pub use world::{ObstacleCounters, ObstacleState, ObstacleWorld};
