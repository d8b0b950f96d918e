//! Length units of mesh files, converted to metres once, at load.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::math::Real;

/// The length unit a mesh file's coordinates are in (`"m"`, `"cm"` or `"mm"`).
///
/// Mesh files carry no units; segmentation tools usually write millimetres, endonav's own
/// generators write metres. The default is metres; [`load_raw_mesh`](crate::geometry::surface::load_raw_mesh) warns when
/// the result is implausible for a vessel, which catches the usual mistake.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// Metres (scale 1).
    #[default]
    M,
    /// Centimetres (scale 0.01).
    Cm,
    /// Millimetres (scale 0.001).
    Mm,
}

impl Units {
    /// Metres per file unit.
    pub fn scale(self) -> Real {
        match self {
            Units::M => 1.0,
            Units::Cm => 1e-2,
            Units::Mm => 1e-3,
        }
    }

    /// The unit's symbol (`"m"`, `"cm"`, `"mm"`).
    pub fn symbol(self) -> &'static str {
        match self {
            Units::M => "m",
            Units::Cm => "cm",
            Units::Mm => "mm",
        }
    }
}

impl fmt::Display for Units {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

impl FromStr for Units {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "m" => Ok(Units::M),
            "cm" => Ok(Units::Cm),
            "mm" => Ok(Units::Mm),
            other => Err(format!("unknown length unit {other:?}: use m, cm or mm")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_serializes_lowercase() {
        assert_eq!("mm".parse::<Units>(), Ok(Units::Mm));
        assert!("inch".parse::<Units>().is_err());
        assert_eq!(serde_json::to_string(&Units::Cm).unwrap(), "\"cm\"");
        assert!((Units::Mm.scale() - 1e-3).abs() < 1e-18);
    }
}
