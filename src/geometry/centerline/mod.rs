//! Centerlines: the graph and its one nearest-point index ([`CenterlineIndex`]), our file format, VMTK centerlines, and
//! extraction from a mesh.

mod axial;
mod extract;
mod format;
mod graph;
mod grid;
mod merge;
mod nearest;
mod vmtk;

pub use axial::AxialChunks;
pub use extract::{LoopFrame, WallDistance, boundary_loops, extract_centerline, openings};
pub use format::{
    FORMAT_TAG, centerline_to_json, parse_centerline_json, read_centerline_json, unit_scale,
};
pub use graph::{Branch, CenterlineGraph, CenterlineProjection};
pub use grid::{GridEntry, SegmentGrid};
pub use merge::{RadiusPath, distance_to_polyline, graph_from_paths};
pub use nearest::{CenterlineIndex, SegmentHit};
pub use vmtk::{VMTK_RADIUS_ARRAY, read_vmtk_centerline, vmtk_graph, vmtk_polylines};
