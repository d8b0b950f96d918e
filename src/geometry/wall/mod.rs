//! Wall queries behind one trait, [`Wall`]: the analytic [`Cylinder`], the mesh wall
//! [`VesselMesh`] (parry3d-f64's BVH with certified face cells, clearance balls along the
//! centerline and a per-robot [`WallCache`]), and the compiled
//! [`Anatomy`](crate::geometry::Anatomy), which dispatches between the two. A mesh answers
//! from its [`SmoothWall`] (a C² field blended from the vertices' osculating quadrics) unless
//! `[anatomy] wall = "facets"` asks for the exact polygon. Every query
//! returns a [`WallSample`].

mod cache;
mod cells;
mod clearance;
mod cylinder;
mod jets;
mod query;
mod sample;
mod smooth;
mod support_grid;
mod triangle;
mod vessel_mesh;

pub use cache::WallCache;
pub use cylinder::Cylinder;
pub use query::Wall;
pub use sample::WallSample;
pub use smooth::{LocalScale, SUPPORT, SmoothWall};
pub use vessel_mesh::VesselMesh;
