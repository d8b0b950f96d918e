//! Loading a mesh file: read it ([`read_raw`](super::read_raw)), then hand the raw soup to the
//! surface repair ([`load_raw_mesh`]) or, for `mesh info`, on to the inspection
//! ([`MeshInfo::from_loaded`]).

use std::path::Path;

use crate::error::MeshError;
use crate::geometry::io::read::read_raw;
use crate::geometry::surface::{LoadedMesh, MeshInfo, load_raw_mesh};
use crate::spec::Units;

/// Loads a vessel mesh file (`.stl`, `.obj`, `.vtp`) in the given units.
///
/// Refused, with the file and the defect named: unreadable files, unknown formats, malformed
/// content, non-finite coordinates, no triangles, several disconnected surfaces (e.g. a hollow
/// double wall), and surfaces that enclose no volume even with their loops capped (e.g. a
/// single triangle or a flat sheet).
pub fn load_mesh(path: &Path, units: Units) -> Result<LoadedMesh, MeshError> {
    load_raw_mesh(read_raw(path)?, units, path)
}

/// Loads `path` in `units` and reports it (`endonav mesh info`).
pub fn mesh_info(path: &Path, units: Units) -> Result<MeshInfo, MeshError> {
    MeshInfo::from_loaded(&load_mesh(path, units)?)
}
