//! The lumen diameter estimate of a surface (the "shape diameter"): inward rays from every
//! vertex to the first wall they hit.

use parry3d_f64::query::{Ray, RayCast};
use parry3d_f64::shape::TriMesh;
use serde::Serialize;

use crate::math::{MIN_VAL, Real, Vec3, to_parry};

/// Lumen diameters estimated by inward rays from every vertex (the "shape diameter"): the
/// ray along the vertex's inward pseudo-normal to the first wall it hits. Rays that leave
/// through an opening are not counted. On a circular tube every ray gives the diameter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DiameterRange {
    /// 5th percentile \[m\].
    pub p5: Real,
    /// Median \[m\].
    pub median: Real,
    /// 95th percentile \[m\].
    pub p95: Real,
    /// Rays that hit a wall.
    pub samples: usize,
}

/// The lumen diameters of the surface `vertices` (with their inward pseudo-normals
/// `vertex_normals`, bounding box `bbox`, as `trimesh`), `None` when no ray hit a wall; warns in
/// `warnings` when the median is implausible for a vessel (< 10 µm).
pub(crate) fn lumen_diameter(
    trimesh: &TriMesh,
    vertices: &[Vec3],
    vertex_normals: &[Vec3],
    bbox: (Vec3, Vec3),
    warnings: &mut Vec<String>,
) -> Option<DiameterRange> {
    let lumen = shape_diameters(trimesh, vertices, vertex_normals, bbox);
    if let Some(d) = lumen
        && d.median < 10e-6
    {
        warnings.push(format!(
            "median lumen diameter {:.3e} m is implausible for a vessel (< 10 µm): are \
             the units right?",
            d.median
        ));
    }
    lumen
}

/// Lumen diameters from inward rays at every vertex (see [`DiameterRange`]).
fn shape_diameters(
    trimesh: &TriMesh,
    vertices: &[Vec3],
    vertex_normals: &[Vec3],
    bbox: (Vec3, Vec3),
) -> Option<DiameterRange> {
    let diag = (bbox.1 - bbox.0).norm();
    let eps = 1e-6 * diag;
    let mut d: Vec<Real> = vertices
        .iter()
        .zip(vertex_normals)
        .filter_map(|(v, n)| {
            let n = n.try_normalize(MIN_VAL)?;
            let ray = Ray::new(to_parry(&(v + n * eps)), to_parry(&n));
            let t = trimesh.cast_local_ray(&ray, 2.0 * diag, false)?;
            Some(t + eps)
        })
        .collect();
    if d.is_empty() {
        return None;
    }
    d.sort_by(|a, b| a.total_cmp(b));
    let pick = |q: Real| d[((d.len() - 1) as Real * q).round() as usize];
    Some(DiameterRange {
        p5: pick(0.05),
        median: pick(0.5),
        p95: pick(0.95),
        samples: d.len(),
    })
}
