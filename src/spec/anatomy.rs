//! The `[anatomy]` section of the spec: which vessel the robot is in.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::error::SpecError;
use crate::spec::Units;

/// Which vessel, and its dimensions for the analytic kinds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AnatomySpec {
    /// `"cylinder"`: the paper's analytic straight tube (the default); `"mesh"`: a vessel
    /// surface from `file`.
    pub kind: AnatomyKind,
    /// Mesh file (`.stl`, `.obj`, `.vtp`) for `kind = "mesh"` (none by default).
    pub file: Option<PathBuf>,
    /// Length unit of `file`'s coordinates: `"m"` (default), `"cm"` or `"mm"`.
    pub units: Units,
    /// Optional centerline file for the mesh (none: one is derived from the mesh).
    pub centerline: Option<PathBuf>,
    /// Tube diameter D \[m\] (Table I: 0.003).
    pub diameter: f64,
    /// Tube length along x \[m\] (paper: 0.5).
    pub length: f64,
    /// y of the tube axis \[m\] (0).
    pub axis_y: f64,
    /// z of the tube axis \[m\] (1.5e-3: the floor is z = 0, gravity −z).
    pub axis_z: f64,
}

/// The kind of anatomy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AnatomyKind {
    /// The analytic straight cylinder.
    Cylinder,
    /// A triangle-mesh vessel loaded from `anatomy.file`.
    Mesh,
}

impl Default for AnatomySpec {
    fn default() -> Self {
        Self {
            kind: AnatomyKind::Cylinder,
            file: None,
            units: Units::M,
            centerline: None,
            diameter: 3e-3,
            length: 0.5,
            axis_y: 0.0,
            axis_z: 1.5e-3,
        }
    }
}

impl AnatomySpec {
    /// Refuses non-physical values, naming the key.
    pub fn validate(&self) -> Result<(), SpecError> {
        for (key, v) in [
            ("anatomy.diameter", self.diameter),
            ("anatomy.length", self.length),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SpecError::invalid(key, v, "must be a finite length > 0"));
            }
        }
        for (key, v) in [
            ("anatomy.axis_y", self.axis_y),
            ("anatomy.axis_z", self.axis_z),
        ] {
            if !v.is_finite() {
                return Err(SpecError::invalid(key, v, "must be finite"));
            }
        }
        if self.kind == AnatomyKind::Mesh && self.file.is_none() {
            return Err(SpecError::invalid(
                "anatomy.file",
                "(none)",
                "kind = \"mesh\" needs a mesh file (.stl, .obj or .vtp)",
            ));
        }
        Ok(())
    }
}
