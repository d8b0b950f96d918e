//! File formats: mesh readers (STL, OBJ, VTK XML PolyData), volume grids (VTK XML
//! UnstructuredGrid, ParaView collections) and writers (binary STL, OBJ),
//! centerline files (our JSON format, VMTK `.vtp` centerlines), and the load entry points.
//!
//! Pipeline: [`read_raw`] (format by extension, file units) → [`load_mesh`] (the surface
//! repair, [`load_raw_mesh`](crate::geometry::surface::load_raw_mesh)) →
//! [`VesselMesh`](crate::geometry::wall::VesselMesh) (the wall queries). [`mesh_info`] reports
//! every step ([`MeshInfo`](crate::geometry::surface::MeshInfo)).

mod centerline_json;
mod grid_surface;
mod load;
mod obj;
mod pvd;
mod read;
mod stl;
mod vmtk;
mod vtk_walk;
mod vtk_xml;
mod vtp;
mod vtu;
mod write;

pub use centerline_json::{
    FORMAT_TAG, centerline_to_json, parse_centerline_json, read_centerline_json, unit_scale,
};
pub use grid_surface::read_grid_surface;
pub use load::{load_mesh, load_mesh_cut, loaded_centerline, mesh_info};
pub use pvd::{PvdEntry, read_pvd};
pub use read::{FACE_ID_ARRAY, MeshFormat, facenames_path, parse_facenames, parse_raw, read_raw};
pub use vmtk::{
    VMTK_CENTERLINE_IDS, VMTK_RADIUS_ARRAY, VMTK_TRACT_IDS, read_vmtk_centerline, vmtk_graph,
    vmtk_polylines,
};
pub use vtp::{CellArray, PointArray, PolyData, parse_vtk_polydata, read_vtk_polydata};
pub use vtu::{
    UnstructuredGrid, VTK_TETRA, cell_type_name, parse_vtk_unstructured, read_vtk_unstructured,
};
pub use write::{write_obj, write_stl};
