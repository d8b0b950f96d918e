//! VMTK centerlines (`vmtkcenterlines` output, `.vtp`): one polyline per outlet, all starting
//! at the inlet, with the `MaximumInscribedSphereRadius` point array.

use crate::error::MeshError;
use crate::geometry::centerline::CenterlineGraph;
use crate::geometry::centerline::{RadiusPath, graph_from_paths};
use crate::geometry::io::vtp::{PolyData, read_vtk_polydata};
use crate::math::Real;
use std::path::Path;

/// The radius array VMTK writes.
pub const VMTK_RADIUS_ARRAY: &str = "MaximumInscribedSphereRadius";

/// Reads a VMTK centerline file; coordinates and radii are multiplied by `scale` (metres per
/// file unit: 1e-3 for mm). Shared prefixes are merged into a branch tree
/// ([`graph_from_paths`] with tolerance 0.5 of the inscribed radius).
pub fn read_vmtk_centerline(path: &Path, scale: Real) -> Result<CenterlineGraph, MeshError> {
    let data = read_vtk_polydata(path)?;
    vmtk_graph(&data, scale).map_err(|defect| MeshError::Invalid {
        path: path.to_path_buf(),
        defect,
    })
}

/// The polylines of VMTK centerline poly data as paths in metres (one per outlet).
pub fn vmtk_polylines(data: &PolyData, scale: Real) -> Result<Vec<RadiusPath>, String> {
    let radius = data
        .point_array(VMTK_RADIUS_ARRAY)
        .ok_or_else(|| format!("no point array {VMTK_RADIUS_ARRAY:?}: not a VMTK centerline"))?;
    if data.lines.is_empty() {
        return Err("no polylines: not a centerline file".into());
    }
    let mut paths = Vec::new();
    for (l, line) in data.lines.iter().enumerate() {
        if line.len() < 2 {
            return Err(format!("polyline {l} has fewer than 2 points"));
        }
        let mut path = RadiusPath {
            points: Vec::with_capacity(line.len()),
            radii: Vec::with_capacity(line.len()),
        };
        for &i in line {
            let p = data
                .points
                .get(i)
                .ok_or_else(|| format!("polyline {l}: point index {i} out of range"))?;
            let r = radius
                .get(i, 0)
                .ok_or_else(|| format!("polyline {l}: no radius for point {i}"))?;
            if !(crate::math::is_finite(p) && r.is_finite() && r > 0.0) {
                return Err(format!(
                    "polyline {l}: point {i} has a non-finite coordinate or radius {r}"
                ));
            }
            path.points.push(p * scale);
            path.radii.push(r * scale);
        }
        paths.push(path);
    }
    Ok(paths)
}

/// The branch tree of VMTK polylines.
pub fn vmtk_graph(data: &PolyData, scale: Real) -> Result<CenterlineGraph, String> {
    let g = graph_from_paths(&vmtk_polylines(data, scale)?, 0.5);
    g.check()?;
    Ok(g)
}
