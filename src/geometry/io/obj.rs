//! Wavefront OBJ files as a triangle soup in file units (tobj).

use std::io::Cursor;

use crate::geometry::surface::RawMesh;
use crate::math::Vec3;

/// OBJ through tobj, polygons fanned into triangles, all objects merged; materials ignored.
pub(crate) fn parse_obj(bytes: &[u8]) -> Result<RawMesh, String> {
    let opts = tobj::LoadOptions {
        single_index: false,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = std::io::BufReader::new(Cursor::new(bytes));
    let (models, _materials) =
        tobj::load_obj_buf(&mut reader, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
            .map_err(|e| format!("OBJ: {e}"))?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for m in models {
        let base = vertices.len();
        let pos = &m.mesh.positions;
        vertices.extend(
            pos.chunks_exact(3)
                .map(|c| Vec3::new(c[0] as f64, c[1] as f64, c[2] as f64)),
        );
        let n = pos.len() / 3;
        for t in m.mesh.indices.chunks_exact(3) {
            let tri = [t[0] as usize, t[1] as usize, t[2] as usize];
            if tri.iter().any(|&i| i >= n) {
                return Err(format!("OBJ: face refers to vertex {:?} of {n}", tri));
            }
            triangles.push([base + tri[0], base + tri[1], base + tri[2]]);
        }
    }
    Ok(RawMesh {
        vertices,
        triangles,
        format: "OBJ",
    })
}
