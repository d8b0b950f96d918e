//! Triangle meshes: loading (STL, OBJ, VTK XML PolyData), units, welding, topology,
//! orientation, `mesh info`, and the compiled wall used by the simulation.
//!
//! Pipeline: [`read_raw`] (format by extension) → [`load_mesh`] (scale by [`Units`], weld at
//! [`WELD_TOLERANCE`] × bounding-box diagonal, drop collapsed triangles, topology, consistent
//! winding, orientation, openings, warnings) → [`VesselMesh`] (parry `TriMesh` + BVH, cached
//! signed wall queries, exits). [`mesh_info`] reports every step.
//!
//! Conventions:
//! - After loading, every triangle's right-hand-rule normal points **into the lumen**. The
//!   signed volume with the loops capped (positive for outward normals, divergence theorem)
//!   decides it: a positive volume is flipped. An endonav mesh therefore has a negative signed
//!   capped volume; [`LoadedMesh::volume`] reports its magnitude.
//! - Winding "as found": `inconsistent` if any triangle had to be flipped to agree with its
//!   neighbours, else `inward` / `outward` from the sign above.
//! - A loop's equivalent diameter is perimeter/π (this reproduces the `../shared/meshes`
//!   README); the area-based √(4A/π) of the projected loop is reported beside it.
//!   Planarity is the largest distance of a loop vertex from the plane normal to the loop's
//!   vector area through its mean point.
//! - The lumen diameter range is the 5th–95th percentile of the inward "shape diameter":
//!   from every vertex, a ray along the inward pseudo-normal to the first wall hit (rays that
//!   leave through an opening are not counted).
//! - Refused as not a vessel: no triangles, several disconnected surfaces (a hollow double
//!   wall), no enclosed volume even with the loops capped (a single triangle, a sheet).
//!   Warned about: implausible size (bounding-box diagonal > 1 m or < 10 µm, median lumen
//!   diameter < 10 µm), non-manifold edges, non-orientable parts, genus > 0.

mod cells;
mod clearance;
mod info;
mod load;
mod loaded;
mod opening;
mod orient;
mod surface;
mod topology;
mod triangle;
mod units;
mod vessel;
mod vtk;
mod vtk_blocks;
mod weld;

pub use cells::{Cells, NO_CELL};
pub use clearance::{BALL_SPACING, BallProof, Clearance, NO_BALL};
pub use info::{LoopInfo, MeshInfo, mesh_info};
pub use load::{MeshFormat, RawMesh, parse_raw, read_raw};
pub use loaded::{LoadedMesh, WELD_TOLERANCE, load_mesh, load_raw_mesh};
pub use opening::Opening;
pub use orient::Winding;
pub use surface::TriangleMesh;
pub use topology::Topology;
pub use triangle::{Feature, closest_point};
pub use units::Units;
pub use vessel::{
    DEFAULT_FAR_TOLERANCE, DiameterRange, EXIT_LATERAL_FACTOR, MAX_CANDIDATES, MAX_NEAR, VesselMesh,
};
pub use vtk::{PointArray, PolyData, parse_vtk_polydata, read_vtk_polydata};
