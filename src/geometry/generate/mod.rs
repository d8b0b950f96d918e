//! Generated anatomies: meshes with their exact centerlines and exact signed distances.
//!
//! Tubes with a planar centerline ([`CylinderParams`], [`Curved`], [`Stenosis`]) are swept
//! rings (vertices exactly on the ideal wall; error = facet sagitta). The [`Bifurcation`] is the
//! zero set of a smooth union of three tubes, triangulated by marching tetrahedra, cut open by
//! planes and relaxed onto the exact surface. Every mesh is a manifold, wound so normals point
//! into the lumen, open only at its inlet and outlets. The writers are in
//! [`io`](crate::geometry::io).

mod bifurcation;
mod curved;
mod generated;
pub mod isosurface;
mod kind;
mod stenosis;
mod straight;
pub mod tube;

pub use bifurcation::Bifurcation;
pub use curved::Curved;
pub use generated::{GeneratedVessel, IdealSurface};
pub use kind::GeneratorKind;
pub use stenosis::Stenosis;
pub use straight::CylinderParams;
