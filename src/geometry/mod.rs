//! Vessel geometry, by concern: file formats ([`io`]), surface repair and inspection
//! ([`surface`]), wall queries behind one trait ([`wall`]), centerlines ([`centerline`]),
//! generated anatomies ([`generate`]), and the compiled vessel a simulation runs in
//! ([`Anatomy`], built from an [`AnatomySpec`]).
//!
//! Imports run one way: `io` → `surface`, `centerline`; `centerline` → `surface`; `wall` →
//! `surface`, `centerline`, `io`; `generate` → `surface`, `centerline`, `wall`; `anatomy` → all.

mod anatomy;
pub mod centerline;
pub mod generate;
pub mod io;
pub mod spec;
pub mod surface;
pub mod wall;

pub use anatomy::Anatomy;
pub use spec::AnatomySpec;
pub use surface::Units;
pub use wall::{Cylinder, Wall, WallCache, WallSample};
