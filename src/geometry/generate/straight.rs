//! The paper's straight vessel as a mesh, in the core's frame (matches [`Cylinder::paper`]).

use crate::error::SpecError;
use crate::geometry::centerline::{Branch, CenterlineGraph};
use crate::geometry::generate::tube::{Ring, ring_sagitta, rings_for_budget, sweep};
use crate::geometry::generate::{GeneratedVessel, IdealSurface};
use crate::geometry::wall::Cylinder;
use crate::math::{Real, Vec3};

/// Parameters of the straight tube.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderParams {
    /// The tube (default [`Cylinder::paper`]: D = 3 mm, L = 0.5 m, axis y = 0, z = 1.5 mm).
    pub tube: Cylinder,
    /// Vertices per ring (default 64: sagitta 1.8 µm, facet half-angle 2.8°).
    pub segments: usize,
    /// Triangle budget (default 38,400: binary STL under 2 MB).
    pub max_triangles: usize,
}

impl Default for CylinderParams {
    fn default() -> Self {
        Self {
            tube: Cylinder::paper(),
            segments: 64,
            max_triangles: 38_400,
        }
    }
}

impl CylinderParams {
    /// Checks that the tube is physical and the resolution usable.
    pub fn validate(&self) -> Result<(), SpecError> {
        let t = &self.tube;
        if !(t.radius.is_finite() && t.radius > 0.0) {
            return Err(SpecError::invalid(
                "diameter",
                2.0 * t.radius,
                "must be > 0",
            ));
        }
        if !(t.length.is_finite() && t.length > 0.0) {
            return Err(SpecError::invalid("length", t.length, "must be > 0"));
        }
        check_resolution(self.segments, self.max_triangles)
    }

    /// The mesh, its centerline and the exact surface.
    pub fn generate(&self) -> Result<GeneratedVessel, SpecError> {
        self.validate()?;
        let t = self.tube;
        let n = rings_for_budget(self.max_triangles, self.segments);
        let rings: Vec<Ring> = (0..n)
            .map(|i| Ring {
                centre: t.axis_point(t.length * i as Real / (n - 1) as Real),
                tangent: Vec3::x(),
                radius: t.radius,
            })
            .collect();
        let branch = Branch::new(
            vec![t.axis_point(0.0), t.axis_point(t.length)],
            vec![t.radius, t.radius],
        );
        Ok(GeneratedVessel {
            mesh: sweep(&rings, self.segments),
            centerline: CenterlineGraph::from_branches(vec![branch]),
            surface: IdealSurface::Cylinder(t),
            sagitta: ring_sagitta(t.radius, self.segments),
            openings: vec![t.axis_point(0.0), t.axis_point(t.length)],
        })
    }
}

/// Shared check of the ring resolution.
pub(crate) fn check_resolution(segments: usize, max_triangles: usize) -> Result<(), SpecError> {
    if !(8..=4096).contains(&segments) {
        return Err(SpecError::invalid(
            "segments",
            segments,
            "must be in 8..=4096",
        ));
    }
    if max_triangles < 4 * segments || max_triangles > 20_000_000 {
        return Err(SpecError::invalid(
            "max-triangles",
            max_triangles,
            "must be at least 4 × segments and at most 20,000,000",
        ));
    }
    Ok(())
}
