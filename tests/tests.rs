//! The one integration-test binary (each extra binary costs a link on a 2-core machine).

mod architecture;
mod batch;
mod caps;
mod centerlines;
mod cfd;
mod cli;
mod coils;
mod common;
mod control_rate;
mod controllers;
mod digests;
mod flow;
mod generate;
mod meshes;
mod navigation;
mod near_wall;
mod obstacles;
mod physics;
mod plot;
mod smooth_wall;
mod table2;
mod teleop;
