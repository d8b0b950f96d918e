//! What a generator returns: the mesh, its exact centerline, and the ideal surface it samples.

use crate::geometry::centerline::CenterlineGraph;
use crate::geometry::generate::{Bifurcation, Curved, Stenosis};
use crate::geometry::surface::TriangleMesh;
use crate::geometry::wall::{Cylinder, Wall, WallCache};
use crate::math::{Real, Vec3};

/// The ideal (smooth) vessel surface a generated mesh approximates.
///
/// An enum: the kind is picked by configuration. Each variant knows its exact signed distance.
#[derive(Clone, Debug, PartialEq)]
pub enum IdealSurface {
    /// Straight circular tube (the core's analytic cylinder).
    Cylinder(Cylinder),
    /// Straight lead-in, circular bend, straight lead-out; constant radius.
    Curved(Curved),
    /// Straight tube with a cosine-profile narrowing.
    Stenosis(Stenosis),
    /// Parent and two daughters joined by a smooth union.
    Bifurcation(Bifurcation),
}

impl IdealSurface {
    /// Signed distance from `p` to the ideal wall \[m\]: positive inside the lumen.
    ///
    /// The tube is taken as infinitely continued past its open ends (straight), so the value is
    /// meaningful for points inside the generated segment.
    pub fn signed_distance(&self, p: &Vec3) -> Real {
        match self {
            IdealSurface::Cylinder(c) => c.query(p, &mut WallCache::default()).distance,
            IdealSurface::Curved(c) => c.signed_distance(p),
            IdealSurface::Stenosis(s) => s.signed_distance(p),
            IdealSurface::Bifurcation(b) => b.signed_distance(p),
        }
    }
}

/// A generated anatomy.
#[derive(Clone, Debug)]
pub struct GeneratedVessel {
    /// The triangulated lumen surface \[m\], normals into the lumen, open at inlet and outlets.
    pub mesh: TriangleMesh,
    /// Its exact centerline (branch 0 starts at the inlet), radii = inscribed-sphere radii.
    pub centerline: CenterlineGraph,
    /// The ideal surface the mesh samples.
    pub surface: IdealSurface,
    /// Bound on the distance between the mesh and the ideal surface (facet sagitta) \[m\].
    pub sagitta: Real,
    /// Opening centres, inlet first \[m\].
    pub openings: Vec<Vec3>,
}
