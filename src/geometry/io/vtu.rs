//! A reader for VTK XML UnstructuredGrid (`.vtu`) files, the form CFD solvers (svSolver,
//! svMultiPhysics, OpenFOAM's `foamToVTK`, ParaView) write volume results in. The data arrays
//! are decoded by the same code as `.vtp` ([`vtk_xml`](super::vtk_xml)): `ascii`, inline
//! `binary` and `appended` (`raw` or `base64`), zlib or not, `UInt32`/`UInt64` headers, every
//! numeric type; several `<Piece>`s are concatenated.
//!
//! Values come out as read from the file: no unit scaling (the caller scales).

use std::path::Path;

use quick_xml::events::BytesStart;

use crate::error::MeshError;
use crate::geometry::io::vtk_walk::{RawArray, VtkHandler, walk};
use crate::geometry::io::vtk_xml::{Appended, FileAttrs, VtkType, attrs};
use crate::geometry::io::vtp::{PointArray, append_point_arrays};
use crate::math::Vec3;

/// VTK's cell type number of the linear tetrahedron (`VTK_TETRA`).
pub const VTK_TETRA: u8 = 10;

/// The contents of an UnstructuredGrid file (all pieces concatenated), in the file's units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UnstructuredGrid {
    /// Point coordinates, as stored (file units).
    pub points: Vec<Vec3>,
    /// The cells' point indices, one cell after the other.
    pub connectivity: Vec<usize>,
    /// Cell k is `connectivity[offsets[k]..offsets[k + 1]]` (`cells + 1` entries, from 0).
    pub offsets: Vec<usize>,
    /// VTK cell type of each cell (10 the linear tetrahedron, 12 the hexahedron, …).
    pub types: Vec<u8>,
    /// Named point-data arrays (`<PointData>`), in file order.
    pub point_data: Vec<PointArray>,
}

/// The name of VTK cell type `t` (`vtkCellType.h`).
pub fn cell_type_name(t: u8) -> &'static str {
    match t {
        1 => "vertex",
        2 => "poly-vertex",
        3 => "line",
        4 => "poly-line",
        5 => "triangle",
        6 => "triangle strip",
        7 => "polygon",
        8 => "pixel",
        9 => "quad",
        10 => "tetrahedron",
        11 => "voxel",
        12 => "hexahedron",
        13 => "wedge",
        14 => "pyramid",
        15 => "pentagonal prism",
        16 => "hexagonal prism",
        21 => "quadratic edge",
        22 => "quadratic triangle",
        23 => "quadratic quad",
        24 => "quadratic tetrahedron",
        25 => "quadratic hexahedron",
        26 => "quadratic wedge",
        27 => "quadratic pyramid",
        42 => "polyhedron",
        _ => "unknown cell type",
    }
}

impl UnstructuredGrid {
    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.types.len()
    }

    /// The point indices of cell `k`.
    pub fn cell(&self, k: usize) -> &[usize] {
        &self.connectivity[self.offsets[k]..self.offsets[k + 1]]
    }

    /// The point-data array called `name`, if present.
    pub fn point_array(&self, name: &str) -> Option<&PointArray> {
        self.point_data.iter().find(|a| a.name == name)
    }

    /// (VTK cell type, count) for each type present, by type number.
    pub fn cells_by_type(&self) -> Vec<(u8, usize)> {
        let mut counts = [0usize; 256];
        for &t in &self.types {
            counts[t as usize] += 1;
        }
        (0..=255u8)
            .filter(|&t| counts[t as usize] > 0)
            .map(|t| (t, counts[t as usize]))
            .collect()
    }

    /// The cells as linear tetrahedra; any other cell type is refused by name (with its count
    /// and the first such cell).
    pub fn tetrahedra(&self) -> Result<Vec<[usize; 4]>, String> {
        if let Some(k) = self.types.iter().position(|&t| t != VTK_TETRA) {
            let t = self.types[k];
            let n = self.types.iter().filter(|&&x| x == t).count();
            return Err(format!(
                "{n} cells of type {t} ({}), first cell {k}: only linear tetrahedra (type 10) \
                 are supported (split the cells into tetrahedra, e.g. ParaView's Tetrahedralize)",
                cell_type_name(t)
            ));
        }
        (0..self.cell_count())
            .map(|k| {
                let c = self.cell(k);
                <[usize; 4]>::try_from(c)
                    .map_err(|_| format!("tetrahedron {k} has {} points, not 4", c.len()))
            })
            .collect()
    }
}

/// Reads a `.vtu` file. Errors name the file and the defect (and the array).
pub fn read_vtk_unstructured(path: &Path) -> Result<UnstructuredGrid, MeshError> {
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_vtk_unstructured(&bytes).map_err(|defect| MeshError::Invalid {
        path: path.to_path_buf(),
        defect: format!("VTK XML UnstructuredGrid: {defect}"),
    })
}

/// Where a `<DataArray>` belongs.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Section {
    Points,
    PointData,
    Cells,
    Other,
}

/// Where `arr` belongs and the type its values are read as.
fn classify(arr: &RawArray) -> Result<(Section, VtkType), String> {
    let section = match arr.parent.as_slice() {
        b"Points" => Section::Points,
        b"PointData" => Section::PointData,
        b"Cells" => Section::Cells,
        _ => Section::Other,
    };
    let ty = match (&arr.tag.ty, section) {
        (_, Section::Other) => VtkType::F32,
        (Some(t), _) => {
            VtkType::parse(t).map_err(|e| format!("DataArray {:?}: {e}", arr.tag.name))?
        }
        (None, _) => return Err(format!("DataArray {:?} without a type", arr.tag.name)),
    };
    Ok((section, ty))
}

/// The arrays of one `<Piece>`.
#[derive(Default)]
struct Piece {
    points: Option<Vec<f64>>,
    point_data: Vec<PointArray>,
    connectivity: Option<Vec<f64>>,
    offsets: Option<Vec<f64>>,
    types: Option<Vec<f64>>,
    declared: (Option<usize>, Option<usize>),
    any: bool,
}

/// Parses the bytes of a `.vtu` file; the error is the defect (without the file name).
pub fn parse_vtk_unstructured(bytes: &[u8]) -> Result<UnstructuredGrid, String> {
    let mut r = GridReader {
        grid: UnstructuredGrid {
            offsets: vec![0],
            ..Default::default()
        },
        piece: Piece::default(),
    };
    walk(bytes, "UnstructuredGrid", &mut r)?;
    // A file cut inside its last piece (appended data splits the XML there).
    if r.piece.any {
        append_piece(r.piece, &mut r.grid)?;
    }
    Ok(r.grid)
}

/// The grid read so far and the piece being read.
struct GridReader {
    grid: UnstructuredGrid,
    piece: Piece,
}

impl VtkHandler for GridReader {
    fn open(&mut self, e: &BytesStart) -> Result<(), String> {
        if e.name().as_ref() == b"Piece" {
            self.piece = Piece {
                any: true,
                declared: piece_counts(e)?,
                ..Piece::default()
            };
        }
        Ok(())
    }

    fn array(
        &mut self,
        arr: RawArray,
        file: &FileAttrs,
        appended: Option<Appended>,
    ) -> Result<(), String> {
        let (section, ty) = classify(&arr)?;
        if section == Section::Other {
            return Ok(());
        }
        let values = arr.decode(ty, file, appended)?;
        let piece = &mut self.piece;
        match section {
            Section::Points => piece.points = Some(values),
            Section::PointData => piece.point_data.push(PointArray {
                name: arr.tag.name,
                components: arr.tag.components,
                values,
            }),
            Section::Cells => match arr.tag.name.as_str() {
                "connectivity" => piece.connectivity = Some(values),
                "offsets" => piece.offsets = Some(values),
                "types" => piece.types = Some(values),
                _ => {}
            },
            Section::Other => {}
        }
        Ok(())
    }

    fn close(&mut self, name: &[u8]) -> Result<(), String> {
        if name == b"Piece" {
            append_piece(std::mem::take(&mut self.piece), &mut self.grid)?;
        }
        Ok(())
    }
}

/// `NumberOfPoints` and `NumberOfCells` of a `<Piece>` tag.
fn piece_counts(e: &BytesStart) -> Result<(Option<usize>, Option<usize>), String> {
    let mut out = (None, None);
    for (k, v) in attrs(e)? {
        let n = || {
            v.parse::<usize>()
                .map_err(|_| format!("Piece {k} {v:?} is not a count"))
        };
        match k.as_str() {
            "NumberOfPoints" => out.0 = Some(n()?),
            "NumberOfCells" => out.1 = Some(n()?),
            _ => {}
        }
    }
    Ok(out)
}

fn as_index(v: f64, what: &str) -> Result<usize, String> {
    if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v < 1e15 {
        Ok(v as usize)
    } else {
        Err(format!("{what} {v} is not a valid index"))
    }
}

/// Appends a piece to the grid, offsetting its point indices, checking every count and index.
fn append_piece(p: Piece, grid: &mut UnstructuredGrid) -> Result<(), String> {
    let base = grid.points.len();
    let pts = p.points.ok_or("a Piece without <Points>")?;
    if !pts.len().is_multiple_of(3) {
        return Err(format!(
            "DataArray \"Points\": {} coordinates is not a multiple of 3",
            pts.len()
        ));
    }
    let npts = pts.len() / 3;
    if let Some(n) = p.declared.0
        && n != npts
    {
        return Err(format!(
            "DataArray \"Points\": {npts} points, the Piece declares NumberOfPoints=\"{n}\""
        ));
    }
    grid.points
        .extend(pts.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])));
    append_point_arrays(&mut grid.point_data, p.point_data, npts, base == 0, true)?;
    let conn = p.connectivity.unwrap_or_default();
    let offs = p.offsets.unwrap_or_default();
    let types = p.types.unwrap_or_default();
    let mut ends = offs
        .iter()
        .map(|&o| as_index(o, "DataArray \"offsets\": offset"))
        .collect::<Result<Vec<_>, _>>()?;
    // VTK ≥ 9 writes a leading 0; older files list each cell's end only.
    if ends.first() == Some(&0) {
        ends.remove(0);
    }
    if ends.len() != types.len() {
        return Err(format!(
            "DataArray \"offsets\" has {} cells, \"types\" {}",
            ends.len(),
            types.len()
        ));
    }
    if let Some(n) = p.declared.1
        && n != types.len()
    {
        return Err(format!(
            "DataArray \"types\": {} cells, the Piece declares NumberOfCells=\"{n}\"",
            types.len()
        ));
    }
    let conn_base = grid.connectivity.len();
    grid.connectivity.reserve(conn.len());
    for (k, &v) in conn.iter().enumerate() {
        let i = as_index(v, "DataArray \"connectivity\": point index")?;
        if i >= npts {
            return Err(format!(
                "DataArray \"connectivity\": entry {k} is point {i}, the piece has {npts} points"
            ));
        }
        grid.connectivity.push(base + i);
    }
    let mut start = 0;
    for &end in &ends {
        if end < start || end > conn.len() {
            return Err(format!(
                "DataArray \"offsets\": offset {end} out of order or past the {} connectivity \
                 entries",
                conn.len()
            ));
        }
        grid.offsets.push(conn_base + end);
        start = end;
    }
    for &t in &types {
        if !(0.0..=255.0).contains(&t) || t.fract() != 0.0 {
            return Err(format!("DataArray \"types\": {t} is not a VTK cell type"));
        }
        grid.types.push(t as u8);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const ASCII: &str = r#"<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian">
  <UnstructuredGrid>
    <Piece NumberOfPoints="5" NumberOfCells="2">
      <PointData>
        <DataArray type="Float32" Name="Velocity" NumberOfComponents="3" format="ascii">
          0 0 0  1 0 0  0 1 0  0 0 1  1 1 1
        </DataArray>
      </PointData>
      <Points>
        <DataArray type="Float64" NumberOfComponents="3" format="ascii">
          0 0 0  1 0 0  0 1 0  0 0 1  1 1 1
        </DataArray>
      </Points>
      <Cells>
        <DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3  1 2 3 4</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">4 8</DataArray>
        <DataArray type="UInt8" Name="types" format="ascii">10 10</DataArray>
      </Cells>
    </Piece>
  </UnstructuredGrid>
</VTKFile>"#;

    #[test]
    fn ascii_tetrahedra() {
        let g = parse_vtk_unstructured(ASCII.as_bytes()).unwrap();
        assert_eq!(g.points.len(), 5);
        assert_eq!(g.tetrahedra().unwrap(), vec![[0, 1, 2, 3], [1, 2, 3, 4]]);
        assert_eq!(g.point_array("Velocity").unwrap().get(4, 2), Some(1.0));
        assert_eq!(g.cells_by_type(), vec![(10, 2)]);
    }

    #[test]
    fn other_cells_are_refused_by_name() {
        let g = parse_vtk_unstructured(ASCII.replace(">10 10<", ">10 12<").as_bytes()).unwrap();
        let e = g.tetrahedra().unwrap_err();
        assert!(e.contains("hexahedron"), "{e}");
    }

    #[test]
    fn bad_indices_and_counts_are_errors() {
        let e =
            parse_vtk_unstructured(ASCII.replace("1 2 3 4<", "1 2 3 9<").as_bytes()).unwrap_err();
        assert!(e.contains("connectivity") && e.contains("point 9"), "{e}");
        let e = parse_vtk_unstructured(
            ASCII
                .replace("NumberOfPoints=\"5\"", "NumberOfPoints=\"6\"")
                .as_bytes(),
        )
        .unwrap_err();
        assert!(e.contains("NumberOfPoints"), "{e}");
        assert!(parse_vtk_unstructured(b"").is_err());
    }
}
