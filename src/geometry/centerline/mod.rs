//! Centerlines: the graph, its one nearest-point index ([`CenterlineIndex`]), extraction from
//! a mesh, and the merge of paths into a branch tree. The files are in
//! [`io`](crate::geometry::io) (our JSON format, VMTK centerlines).

mod axial;
mod extract;
mod graph;
mod grid;
mod merge;
mod nearest;

pub(crate) use axial::AxialChunks;
pub use extract::{LoopFrame, boundary_loops, extract_centerline, openings};
pub use graph::{Branch, CenterlineGraph, CenterlineProjection};
pub(crate) use grid::SegmentGrid;
pub use merge::{RadiusPath, distance_to_polyline, graph_from_paths};
pub use nearest::{CenterlineIndex, SegmentHit};
