//! Our own centerline file format (`NAME.centerline.json`, see `docs/centerline-format.md`).

use crate::error::MeshError;
use crate::geometry::centerline::{Branch, CenterlineGraph};
use crate::math::{Real, Vec3};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The format tag written in every file.
pub const FORMAT_TAG: &str = "endonav-centerline";

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileRepr {
    format: String,
    version: u32,
    units: String,
    branches: Vec<BranchRepr>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct BranchRepr {
    id: usize,
    parent: Option<usize>,
    points: Vec<[Real; 3]>,
    radii: Vec<Real>,
}

/// Metres per unit for `m`, `cm`, `mm`.
pub fn unit_scale(units: &str) -> Option<Real> {
    match units {
        "m" => Some(1.0),
        "cm" => Some(1e-2),
        "mm" => Some(1e-3),
        _ => None,
    }
}

/// The graph as JSON text, coordinates and radii divided by the unit's scale.
pub fn centerline_to_json(graph: &CenterlineGraph, units: &str) -> String {
    let scale = unit_scale(units).unwrap_or(1.0);
    let repr = FileRepr {
        format: FORMAT_TAG.to_string(),
        version: 1,
        units: if unit_scale(units).is_some() {
            units
        } else {
            "m"
        }
        .to_string(),
        branches: graph
            .branches
            .iter()
            .enumerate()
            .map(|(id, b)| BranchRepr {
                id,
                parent: b.parent,
                points: b
                    .points
                    .iter()
                    .map(|p| [p.x / scale, p.y / scale, p.z / scale])
                    .collect(),
                radii: b.radii.iter().map(|r| r / scale).collect(),
            })
            .collect(),
    };
    let mut s = serde_json::to_string_pretty(&repr).unwrap_or_default();
    s.push('\n');
    s
}

/// Parses our format; `origin` names the file in errors.
pub fn parse_centerline_json(text: &str, origin: &Path) -> Result<CenterlineGraph, MeshError> {
    let bad = |defect: String| MeshError::Invalid {
        path: origin.to_path_buf(),
        defect,
    };
    let repr: FileRepr =
        serde_json::from_str(text).map_err(|e| bad(format!("not an endonav centerline: {e}")))?;
    if repr.format != FORMAT_TAG {
        return Err(bad(format!(
            "format = {:?}, expected {FORMAT_TAG:?}",
            repr.format
        )));
    }
    if repr.version != 1 {
        return Err(bad(format!("version = {}, only 1 is known", repr.version)));
    }
    let scale = unit_scale(&repr.units)
        .ok_or_else(|| bad(format!("units = {:?}: expected m, cm or mm", repr.units)))?;
    let mut branches = Vec::with_capacity(repr.branches.len());
    for (i, b) in repr.branches.into_iter().enumerate() {
        if b.id != i {
            return Err(bad(format!(
                "branch {i} has id {}: ids must be 0, 1, 2, … in order",
                b.id
            )));
        }
        if b.points.len() != b.radii.len() {
            return Err(bad(format!(
                "branch {i}: {} points but {} radii",
                b.points.len(),
                b.radii.len()
            )));
        }
        let mut br = Branch::new(
            b.points
                .iter()
                .map(|p| Vec3::new(p[0], p[1], p[2]) * scale)
                .collect(),
            b.radii.iter().map(|r| r * scale).collect(),
        );
        br.parent = b.parent;
        branches.push(br);
    }
    let graph = CenterlineGraph::from_branches(branches);
    graph.check().map_err(bad)?;
    Ok(graph)
}

/// Reads a centerline file in our format.
pub fn read_centerline_json(path: &Path) -> Result<CenterlineGraph, MeshError> {
    let text = std::fs::read_to_string(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_centerline_json(&text, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_round_trip_is_exact_in_metres() {
        let mut a = Branch::new(
            vec![Vec3::zeros(), Vec3::new(0.01, 0.0, 1.5e-3)],
            vec![1.5e-3, 1.4e-3],
        );
        a.parent = None;
        let mut b = Branch::new(
            vec![Vec3::new(0.01, 0.0, 1.5e-3), Vec3::new(0.02, 1e-3, 1.5e-3)],
            vec![1.2e-3, 1.1e-3],
        );
        b.parent = Some(0);
        let g = CenterlineGraph::from_branches(vec![a, b]);
        let back = parse_centerline_json(&centerline_to_json(&g, "m"), Path::new("x")).unwrap();
        assert_eq!(back, g);
        assert_eq!(back.branches[0].children, vec![1]);
    }

    #[test]
    fn bad_files_name_the_defect() {
        let e = parse_centerline_json("{}", Path::new("c.json"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("c.json") && e.contains("not an endonav centerline"),
            "{e}"
        );
        let text = r#"{"format":"endonav-centerline","version":1,"units":"km","branches":[]}"#;
        let e = parse_centerline_json(text, Path::new("c.json"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("units"), "{e}");
        let text = r#"{"format":"endonav-centerline","version":1,"units":"mm","branches":[{"id":0,"parent":null,"points":[[0,0,0]],"radii":[1]}]}"#;
        let e = parse_centerline_json(text, Path::new("c.json"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least 2 points"), "{e}");
    }
}
