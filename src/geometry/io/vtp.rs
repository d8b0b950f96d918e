//! A reader for VTK XML PolyData (`.vtp`) files, generic enough for surfaces and centerlines
//! (the format-independent XML and data-array decoding is [`vtk_xml`](super::vtk_xml)).
//!
//! Supported: `byte_order="LittleEndian"` (and big endian), `header_type` `UInt32` or
//! `UInt64`, no compressor or `vtkZLibDataCompressor`, data arrays in `ascii`, inline `binary`
//! (base64) and `appended` form (`encoding="raw"` or `"base64"`), every numeric VTK type,
//! several `<Piece>`s (concatenated), and both cell layouts (VTK < 9: `offsets` holds each
//! cell's end; VTK ≥ 9: a leading 0 and one more entry than cells).
//!
//! Values come out as read from the file: no unit scaling (the caller scales).

use std::path::Path;

use quick_xml::events::BytesStart;

use crate::error::MeshError;
use crate::geometry::io::vtk_walk::{RawArray, VtkHandler, walk};
use crate::geometry::io::vtk_xml::{Appended, FileAttrs, VtkType};
use crate::math::Vec3;

/// One named point-data array: `components` values per point, stored point-major.
#[derive(Clone, Debug, PartialEq)]
pub struct PointArray {
    /// The array's `Name`.
    pub name: String,
    /// Values per point (`NumberOfComponents`, 1 when absent).
    pub components: usize,
    /// `components × points` values, point-major, converted to f64.
    pub values: Vec<f64>,
}

impl PointArray {
    /// Component `c` at point `i`, `None` when out of range.
    pub fn get(&self, i: usize, c: usize) -> Option<f64> {
        if c >= self.components {
            return None;
        }
        self.values.get(i * self.components + c).copied()
    }
}

/// The contents of a PolyData file (all pieces concatenated), in the file's units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PolyData {
    /// Point coordinates, as stored (file units).
    pub points: Vec<Vec3>,
    /// Polygons (`<Polys>`), as point-index lists of length ≥ 3 (shorter cells are kept as read).
    pub polys: Vec<Vec<usize>>,
    /// Triangle strips (`<Strips>`), as point-index lists.
    pub strips: Vec<Vec<usize>>,
    /// Polylines (`<Lines>`), as point-index lists.
    pub lines: Vec<Vec<usize>>,
    /// Vertex cells (`<Verts>`), as point-index lists.
    pub verts: Vec<Vec<usize>>,
    /// Named point-data arrays (`<PointData>`).
    pub point_data: Vec<PointArray>,
    /// Named cell-data arrays (`<CellData>`, e.g. SimVascular's `ModelFaceID`, VMTK's
    /// `CenterlineIds`), split by cell kind.
    pub cell_data: Vec<CellArray>,
}

/// One named cell-data array, split by cell kind (VTK stores verts, lines, polys, strips in
/// that order); each part holds `components` values per cell, cell-major.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CellArray {
    /// The array's `Name`.
    pub name: String,
    /// Values per cell (`NumberOfComponents`, 1 when absent).
    pub components: usize,
    /// Values of the vertex cells.
    pub verts: Vec<f64>,
    /// Values of the polylines.
    pub lines: Vec<f64>,
    /// Values of the polygons.
    pub polys: Vec<f64>,
    /// Values of the triangle strips.
    pub strips: Vec<f64>,
}

impl PolyData {
    /// The point-data array called `name`, if present.
    pub fn point_array(&self, name: &str) -> Option<&PointArray> {
        self.point_data.iter().find(|a| a.name == name)
    }

    /// The cell-data array called `name`, if present.
    pub fn cell_array(&self, name: &str) -> Option<&CellArray> {
        self.cell_data.iter().find(|a| a.name == name)
    }

    /// The first component of cell array `name` for each triangle of [`Self::triangles`]
    /// (a fanned polygon's triangles share its value); `None` when absent.
    pub fn triangle_values(&self, name: &str) -> Option<Vec<f64>> {
        let a = self.cell_array(name)?;
        let c = a.components;
        let mut out = Vec::with_capacity(self.polys.len());
        for (k, p) in self.polys.iter().enumerate() {
            let v = *a.polys.get(k * c)?;
            out.extend(std::iter::repeat_n(v, p.len().saturating_sub(2)));
        }
        for (k, s) in self.strips.iter().enumerate() {
            let v = *a.strips.get(k * c)?;
            out.extend(std::iter::repeat_n(v, s.len().saturating_sub(2)));
        }
        Some(out)
    }

    /// The first component of cell array `name` for each polyline; `None` when absent.
    pub fn line_values(&self, name: &str) -> Option<Vec<f64>> {
        let a = self.cell_array(name)?;
        (0..self.lines.len())
            .map(|k| a.lines.get(k * a.components).copied())
            .collect()
    }

    /// Polygons and strips as triangles: polygons fanned from their first point, strips
    /// unrolled with alternating winding. Cells with fewer than 3 points are skipped.
    pub fn triangles(&self) -> Vec<[usize; 3]> {
        let mut out = Vec::with_capacity(self.polys.len());
        for p in &self.polys {
            for k in 1..p.len().saturating_sub(1) {
                out.push([p[0], p[k], p[k + 1]]);
            }
        }
        for s in &self.strips {
            for k in 0..s.len().saturating_sub(2) {
                if k % 2 == 0 {
                    out.push([s[k], s[k + 1], s[k + 2]]);
                } else {
                    out.push([s[k + 1], s[k], s[k + 2]]);
                }
            }
        }
        out
    }
}

/// Reads a `.vtp` file. Errors name the file and the defect.
pub fn read_vtk_polydata(path: &Path) -> Result<PolyData, MeshError> {
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_vtk_polydata(&bytes).map_err(|defect| MeshError::Invalid {
        path: path.to_path_buf(),
        defect: format!("VTK XML PolyData: {defect}"),
    })
}

/// Parses the bytes of a `.vtp` file; the error is the defect (without the file name).
pub fn parse_vtk_polydata(bytes: &[u8]) -> Result<PolyData, String> {
    let mut r = PolyReader::default();
    walk(bytes, "PolyData", &mut r)?;
    // A file cut inside its last piece (appended data splits the XML there).
    if r.piece.any() {
        r.piece.append_to(&mut r.pd)?;
    }
    Ok(r.pd)
}

/// The surface read so far and the piece being read.
#[derive(Default)]
struct PolyReader {
    pd: PolyData,
    piece: PieceArrays,
}

impl VtkHandler for PolyReader {
    fn open(&mut self, e: &BytesStart) -> Result<(), String> {
        if e.name().as_ref() == b"Piece" {
            self.piece = PieceArrays::default();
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
        // Sections we ignore are not decoded.
        if section != Section::Other {
            let values = arr.decode(ty, file, appended)?;
            self.piece
                .push(section, arr.tag.name, arr.tag.components, values);
        }
        Ok(())
    }

    fn close(&mut self, name: &[u8]) -> Result<(), String> {
        if name == b"Piece" {
            std::mem::take(&mut self.piece).append_to(&mut self.pd)?;
        }
        Ok(())
    }
}

/// Where a `<DataArray>` belongs.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Section {
    Points,
    PointData,
    CellData,
    Cells(CellKind),
    Other,
}

/// Cell kinds, numbered in VTK's cell-data order.
#[derive(Clone, Copy, Debug, PartialEq)]
enum CellKind {
    Verts = 0,
    Lines = 1,
    Polys = 2,
    Strips = 3,
}

/// Appends a piece's point arrays (`npts` points) to those of the pieces before (`first`:
/// there were none). An array absent from the first piece cannot be aligned: refused when
/// `refuse_late`, else dropped.
pub(super) fn append_point_arrays(
    all: &mut Vec<PointArray>,
    piece: Vec<PointArray>,
    npts: usize,
    first: bool,
    refuse_late: bool,
) -> Result<(), String> {
    for arr in piece {
        if arr.values.len() != npts * arr.components {
            return Err(format!(
                "DataArray {:?}: {} values for {npts} points × {} components",
                arr.name,
                arr.values.len(),
                arr.components
            ));
        }
        match all.iter_mut().find(|a| a.name == arr.name) {
            Some(a) if a.components == arr.components => a.values.extend(arr.values),
            Some(_) => return Err(format!("DataArray {:?} changes shape", arr.name)),
            None if first => all.push(arr),
            None if refuse_late => {
                return Err(format!(
                    "DataArray {:?} missing from the first piece",
                    arr.name
                ));
            }
            None => {}
        }
    }
    Ok(())
}

/// Where `arr` belongs and the type its values are read as.
fn classify(arr: &RawArray) -> Result<(Section, VtkType), String> {
    let mut section = match arr.parent.as_slice() {
        b"Points" => Section::Points,
        b"PointData" => Section::PointData,
        b"CellData" => Section::CellData,
        b"Verts" => Section::Cells(CellKind::Verts),
        b"Lines" => Section::Cells(CellKind::Lines),
        b"Strips" => Section::Cells(CellKind::Strips),
        b"Polys" => Section::Cells(CellKind::Polys),
        _ => Section::Other,
    };
    let ty = arr.tag.ty.as_deref();
    // Arrays we do not use (field data, string cell data) may have exotic types: skip,
    // don't fail.
    if section == Section::CellData && ty.is_none_or(|t| VtkType::parse(t).is_err()) {
        section = Section::Other;
    }
    let ty = match (ty, section) {
        (Some(t), Section::Other) => VtkType::parse(t).unwrap_or(VtkType::U8),
        (Some(t), _) => VtkType::parse(t)?,
        (None, Section::Other) => VtkType::U8,
        (None, _) => return Err(format!("DataArray {:?} without a type", arr.tag.name)),
    };
    Ok((section, ty))
}

/// The arrays of one `<Piece>` until it ends.
#[derive(Debug, Default)]
struct PieceArrays {
    points: Option<Vec<f64>>,
    point_data: Vec<PointArray>,
    cell_data: Vec<PointArray>,
    cells: Vec<(CellKind, String, Vec<f64>)>,
}

impl PieceArrays {
    fn push(&mut self, section: Section, name: String, components: usize, values: Vec<f64>) {
        match section {
            Section::Points => self.points = Some(values),
            Section::PointData => self.point_data.push(PointArray {
                name,
                components,
                values,
            }),
            Section::CellData => self.cell_data.push(PointArray {
                name,
                components,
                values,
            }),
            Section::Cells(kind) => self.cells.push((kind, name, values)),
            Section::Other => {}
        }
    }

    fn any(&self) -> bool {
        self.points.is_some() || !self.cells.is_empty()
    }

    /// Appends this piece to `pd`, offsetting indices by the points already there.
    fn append_to(self, pd: &mut PolyData) -> Result<(), String> {
        let base = pd.points.len();
        let pts = self.points.unwrap_or_default();
        if !pts.len().is_multiple_of(3) {
            return Err(format!(
                "{} point coordinates is not a multiple of 3",
                pts.len()
            ));
        }
        let npts = pts.len() / 3;
        pd.points
            .extend(pts.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])));
        append_point_arrays(&mut pd.point_data, self.point_data, npts, base == 0, false)?;
        let had_cells = !(pd.verts.is_empty()
            && pd.lines.is_empty()
            && pd.polys.is_empty()
            && pd.strips.is_empty());
        let mut counts = [0usize; 4]; // verts, lines, polys, strips (VTK's cell-data order)
        for kind in [
            CellKind::Verts,
            CellKind::Lines,
            CellKind::Strips,
            CellKind::Polys,
        ] {
            let conn = self
                .cells
                .iter()
                .find(|(k, n, _)| *k == kind && n == "connectivity");
            let offs = self
                .cells
                .iter()
                .find(|(k, n, _)| *k == kind && n == "offsets");
            let (Some((_, _, conn)), Some((_, _, offs))) = (conn, offs) else {
                continue;
            };
            let cells = split_cells(conn, offs, npts)?;
            counts[kind as usize] = cells.len();
            let target = match kind {
                CellKind::Verts => &mut pd.verts,
                CellKind::Lines => &mut pd.lines,
                CellKind::Strips => &mut pd.strips,
                CellKind::Polys => &mut pd.polys,
            };
            target.extend(
                cells
                    .into_iter()
                    .map(|c| c.into_iter().map(|i| i + base).collect()),
            );
        }
        let ncells: usize = counts.iter().sum();
        for arr in self.cell_data {
            let c = arr.components;
            if arr.values.len() != ncells * c {
                return Err(format!(
                    "cell array {:?} has {} values for {ncells} cells × {c} components",
                    arr.name,
                    arr.values.len()
                ));
            }
            let mut parts = [0usize; 5];
            for k in 0..4 {
                parts[k + 1] = parts[k] + counts[k] * c;
            }
            let part = |k: usize| arr.values[parts[k]..parts[k + 1]].to_vec();
            match pd.cell_data.iter_mut().find(|a| a.name == arr.name) {
                Some(a) if a.components == c => {
                    a.verts.extend(part(0));
                    a.lines.extend(part(1));
                    a.polys.extend(part(2));
                    a.strips.extend(part(3));
                }
                Some(_) => return Err(format!("cell array {:?} changes shape", arr.name)),
                None if !had_cells => pd.cell_data.push(CellArray {
                    verts: part(0),
                    lines: part(1),
                    polys: part(2),
                    strips: part(3),
                    name: arr.name,
                    components: c,
                }),
                None => {} // present only in a later piece: cannot be aligned, dropped
            }
        }
        Ok(())
    }
}

/// Connectivity + offsets → cells, validating every index against `npts`.
fn split_cells(conn: &[f64], offs: &[f64], npts: usize) -> Result<Vec<Vec<usize>>, String> {
    let as_index = |v: f64, what: &str| -> Result<usize, String> {
        if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v < 1e15 {
            Ok(v as usize)
        } else {
            Err(format!("{what} {v} is not a valid index"))
        }
    };
    let mut ends = offs
        .iter()
        .map(|&o| as_index(o, "cell offset"))
        .collect::<Result<Vec<_>, _>>()?;
    // VTK ≥ 9 writes a leading 0; older files list each cell's end only.
    if ends.first() == Some(&0) {
        ends.remove(0);
    }
    let mut cells = Vec::with_capacity(ends.len());
    let mut start = 0usize;
    for end in ends {
        if end < start || end > conn.len() {
            return Err(format!(
                "cell offset {end} out of order or past the {} connectivity entries",
                conn.len()
            ));
        }
        let cell = conn[start..end]
            .iter()
            .map(|&v| {
                let i = as_index(v, "point index")?;
                if i >= npts {
                    Err(format!("point index {i} ≥ number of points {npts}"))
                } else {
                    Ok(i)
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        cells.push(cell);
        start = end;
    }
    Ok(cells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use base64::Engine;

    const ASCII: &str = r#"<?xml version="1.0"?>
<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">
  <PolyData>
    <Piece NumberOfPoints="4" NumberOfPolys="1" NumberOfLines="1">
      <PointData>
        <DataArray type="Float64" Name="R" format="ascii">1 2 3 4</DataArray>
      </PointData>
      <CellData>
        <DataArray type="Int32" Name="ModelFaceID" format="ascii">7 3</DataArray>
      </CellData>
      <Points>
        <DataArray type="Float32" NumberOfComponents="3" format="ascii">
          0 0 0  1 0 0  1 1 0  0 1 0
        </DataArray>
      </Points>
      <Lines>
        <DataArray type="Int32" Name="connectivity" format="ascii">0 1 2</DataArray>
        <DataArray type="Int32" Name="offsets" format="ascii">3</DataArray>
      </Lines>
      <Polys>
        <DataArray type="Int32" Name="connectivity" format="ascii">0 1 2 3</DataArray>
        <DataArray type="Int32" Name="offsets" format="ascii">4</DataArray>
      </Polys>
    </Piece>
  </PolyData>
</VTKFile>"#;

    #[test]
    fn ascii_quad_fans_into_two_triangles() {
        let pd = parse_vtk_polydata(ASCII.as_bytes()).unwrap();
        assert_eq!(pd.points.len(), 4);
        assert_eq!(pd.triangles(), vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(pd.lines, vec![vec![0, 1, 2]]);
        assert_eq!(pd.point_array("R").unwrap().get(3, 0), Some(4.0));
        // Cell data lists the line first, then the polygon (VTK's order): 7 for the line,
        // 3 for both triangles of the fanned quad.
        assert_eq!(pd.line_values("ModelFaceID"), Some(vec![7.0]));
        assert_eq!(pd.triangle_values("ModelFaceID"), Some(vec![3.0, 3.0]));
    }

    #[test]
    fn binary_uncompressed_and_zlib_round_trip() {
        // Build a base64 inline array both ways (header separate, as VTK writes it).
        let vals: Vec<u8> = [1.5f64, -2.0, 7.25]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let enc = |b: &[u8]| base64::engine::general_purpose::STANDARD.encode(b);
        let plain = enc(&[(vals.len() as u32).to_le_bytes().as_slice(), &vals].concat());
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        std::io::Write::write_all(&mut z, &vals).unwrap();
        let zdata = z.finish().unwrap();
        let header: Vec<u8> = [1u32, 24, 24, zdata.len() as u32]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let zipped = format!("{}{}", enc(&header), enc(&zdata));
        for (compressor, text) in [
            ("", plain),
            (r#"compressor="vtkZLibDataCompressor""#, zipped),
        ] {
            let xml = format!(
                r#"<VTKFile type="PolyData" byte_order="LittleEndian" {compressor}><PolyData><Piece>
                <PointData><DataArray type="Float64" Name="A" NumberOfComponents="3" format="binary">{text}</DataArray></PointData>
                <Points><DataArray type="Float64" NumberOfComponents="3" format="binary">{text}</DataArray></Points>
                </Piece></PolyData></VTKFile>"#
            );
            let pd = parse_vtk_polydata(xml.as_bytes()).unwrap();
            assert_eq!(pd.points, vec![Vec3::new(1.5, -2.0, 7.25)]);
            assert_eq!(pd.point_array("A").unwrap().values, vec![1.5, -2.0, 7.25]);
        }
    }

    /// A one-triangle file whose three arrays are appended: `raw` or `base64`, zlib or not,
    /// UInt64 headers.
    fn appended_file(base64_enc: bool, zlib: bool) -> Vec<u8> {
        let enc = |b: &[u8]| base64::engine::general_purpose::STANDARD.encode(b);
        let pts: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let conn: Vec<u8> = [0i64, 1, 2].iter().flat_map(|v| v.to_le_bytes()).collect();
        let offs: Vec<u8> = 3i64.to_le_bytes().to_vec();
        let mut payload: Vec<u8> = Vec::new();
        let mut offsets = Vec::new();
        for data in [&pts, &conn, &offs] {
            offsets.push(payload.len());
            let (header, body) = if zlib {
                let mut z =
                    flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
                std::io::Write::write_all(&mut z, data).unwrap();
                let body = z.finish().unwrap();
                let h: Vec<u8> = [
                    1u64,
                    data.len() as u64,
                    data.len() as u64,
                    body.len() as u64,
                ]
                .iter()
                .flat_map(|v| v.to_le_bytes())
                .collect();
                (h, body)
            } else {
                ((data.len() as u64).to_le_bytes().to_vec(), data.to_vec())
            };
            if base64_enc {
                payload.extend(enc(&header).bytes());
                payload.extend(enc(&body).bytes());
            } else {
                payload.extend(header);
                payload.extend(body);
            }
        }
        let comp = if zlib {
            r#"compressor="vtkZLibDataCompressor""#
        } else {
            ""
        };
        let encoding = if base64_enc { "base64" } else { "raw" };
        let mut f = format!(
            r#"<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64" {comp}>
<PolyData><Piece NumberOfPoints="3" NumberOfPolys="1">
<Points><DataArray type="Float32" NumberOfComponents="3" format="appended" offset="{}"/></Points>
<Polys><DataArray type="Int64" Name="connectivity" format="appended" offset="{}"/>
<DataArray type="Int64" Name="offsets" format="appended" offset="{}"/></Polys>
</Piece></PolyData>
<AppendedData encoding="{encoding}">
_"#,
            offsets[0], offsets[1], offsets[2]
        )
        .into_bytes();
        f.extend(payload);
        f.extend(b"\n</AppendedData>\n</VTKFile>\n");
        f
    }

    #[test]
    fn appended_raw_and_base64_with_and_without_zlib() {
        for b64 in [false, true] {
            for zlib in [false, true] {
                let pd = parse_vtk_polydata(&appended_file(b64, zlib))
                    .unwrap_or_else(|e| panic!("base64 {b64} zlib {zlib}: {e}"));
                assert_eq!(
                    pd.points[1],
                    Vec3::new(1.0, 0.0, 0.0),
                    "base64 {b64} zlib {zlib}"
                );
                assert_eq!(pd.triangles(), vec![[0, 1, 2]], "base64 {b64} zlib {zlib}");
            }
        }
    }

    #[test]
    fn garbage_is_an_error_not_a_panic() {
        assert!(parse_vtk_polydata(b"").is_err());
        assert!(parse_vtk_polydata(b"<VTKFile type=\"ImageData\"></VTKFile>").is_err());
        let bad = ASCII.replace("0 1 2 3<", "0 1 2 9<");
        assert!(parse_vtk_polydata(bad.as_bytes()).is_err());
    }
}
