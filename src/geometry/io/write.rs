//! Writing meshes: binary STL (stl_io) and Wavefront OBJ, deterministic byte for byte.

use crate::geometry::surface::TriangleMesh;
use crate::math::Real;
use std::io::Write;

/// Writes `mesh` as binary STL with coordinates multiplied by `scale` (1 for metres, 1000 for
/// millimetres). The facet normals are the right-hand normals (into the lumen).
pub fn write_stl<W: Write>(mesh: &TriangleMesh, scale: Real, w: &mut W) -> std::io::Result<()> {
    let tris: Vec<stl_io::Triangle> = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            let n = (b - a).cross(&(c - a));
            let n = if n.norm() > 0.0 { n.normalize() } else { n };
            let v = |p: nalgebra::Vector3<f64>| {
                stl_io::Vertex::new([
                    (p.x * scale) as f32,
                    (p.y * scale) as f32,
                    (p.z * scale) as f32,
                ])
            };
            stl_io::Triangle {
                normal: stl_io::Normal::new([n.x as f32, n.y as f32, n.z as f32]),
                vertices: [v(a), v(b), v(c)],
            }
        })
        .collect();
    stl_io::write_stl(w, tris.iter())
}

/// Writes `mesh` as OBJ (full f64 precision, 1-based indices), coordinates times `scale`.
pub fn write_obj<W: Write>(mesh: &TriangleMesh, scale: Real, w: &mut W) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(w);
    writeln!(
        w,
        "# endonav generated vessel; normals (right-hand rule) point into the lumen"
    )?;
    for p in &mesh.vertices {
        writeln!(w, "v {:?} {:?} {:?}", p.x * scale, p.y * scale, p.z * scale)?;
    }
    for t in &mesh.triangles {
        writeln!(w, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
    }
    w.flush()
}
