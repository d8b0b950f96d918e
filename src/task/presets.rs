//! The five navigation scenarios of the paper's Fig. 2 (Section V-C), as spec layers.
//!
//! A preset is a partial TOML spec laid over the defaults, before the user's `--spec` file, so
//! anything in it can be overridden.

use crate::error::SpecError;
use crate::spec::Layer;

/// A named preset.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Scenario {
    /// The name used by `--scenario`.
    pub name: &'static str,
    /// What it shows (one line, for `endonav scenarios`).
    pub summary: &'static str,
    /// The spec layer.
    pub toml: &'static str,
}

impl Scenario {
    /// The preset of that name.
    pub fn find(name: &str) -> Option<&'static Scenario> {
        SCENARIOS.iter().find(|s| s.name == name)
    }

    /// The preset's spec layer (origin `scenario NAME`).
    pub fn layer(&self) -> Layer {
        Layer::toml(format!("scenario {}", self.name), self.toml)
            .expect("every preset is valid TOML (tested)")
    }

    /// The layer of the preset named `name`; an unknown name is refused listing the known
    /// ones.
    pub fn layer_named(name: &str) -> Result<Layer, SpecError> {
        match Self::find(name) {
            Some(s) => Ok(s.layer()),
            None => {
                let names: Vec<_> = SCENARIOS.iter().map(|s| s.name).collect();
                Err(SpecError::invalid(
                    "scenario",
                    name,
                    &format!("unknown scenario (known: {})", names.join(", ")),
                ))
            }
        }
    }
}

/// Fig. 2a–e.
pub const SCENARIOS: &[Scenario] = &[
    Scenario {
        name: "passive",
        summary: "Fig. 2a: no gradient; carried downstream by the pulsatile flow, sediments to the floor and rests on it",
        toml: r#"
[task]
duration = 3.0
[controller]
kind = "scripted"
schedule = []
"#,
    },
    Scenario {
        name: "upstream",
        summary: "Fig. 2b: ∇B_x = −0.15 T/m drives it upstream against the flow while it stays in contact with the floor",
        toml: r#"
[task]
start = [0.48, 0.0, 0.0015]
duration = 3.0
[controller]
kind = "scripted"
schedule = [[0.0, -0.15, 0.0, 0.0]]
"#,
    },
    Scenario {
        name: "levitation",
        summary: "Fig. 2c: ∇B_z = 0.08 T/m exceeds the apparent weight; it rises to the upper wall while carried downstream",
        toml: r#"
[task]
duration = 2.0
[controller]
kind = "scripted"
schedule = [[0.0, 0.0, 0.0, 0.08]]
"#,
    },
    Scenario {
        name: "lateral",
        summary: "Fig. 2d: levitation on, alternating ∇B_y = ±0.002 T/m; it weaves across y without touching the walls",
        toml: r#"
[task]
duration = 2.0
[actuation]
levitation = true
[controller]
kind = "scripted"
schedule = [
  [0.0, 0.0, 0.002, 0.0],
  [0.1, 0.0, -0.002, 0.0],
  [0.3, 0.0, 0.002, 0.0],
  [0.5, 0.0, -0.002, 0.0],
  [0.7, 0.0, 0.002, 0.0],
  [0.9, 0.0, -0.002, 0.0],
  [1.1, 0.0, 0.002, 0.0],
  [1.3, 0.0, -0.002, 0.0],
  [1.5, 0.0, 0.002, 0.0],
  [1.7, 0.0, -0.002, 0.0],
  [1.9, 0.0, 0.002, 0.0],
]
"#,
    },
    Scenario {
        name: "multiaxial",
        summary: "Fig. 2e: levitation on, mixed x/y/z gradients; upstream and back while weaving in y and z",
        toml: r#"
[task]
start = [0.25, 0.0, 0.0015]
duration = 4.0
[actuation]
levitation = true
[controller]
kind = "scripted"
schedule = [
  [0.0, -0.15, 0.001, 0.0005],
  [0.25, -0.15, -0.001, 0.0005],
  [0.5, -0.15, -0.001, -0.0005],
  [0.75, -0.15, 0.001, -0.0005],
  [1.0, 0.0, 0.001, 0.0005],
  [1.25, 0.0, -0.001, 0.0005],
  [1.5, 0.0, -0.001, -0.0005],
  [1.75, 0.0, 0.001, -0.0005],
  [2.0, -0.1, 0.001, 0.0005],
  [2.25, -0.1, -0.001, 0.0005],
  [2.5, -0.1, -0.001, -0.0005],
  [2.75, -0.1, 0.001, -0.0005],
  [3.0, 0.0, 0.001, 0.0005],
  [3.25, 0.0, -0.001, 0.0005],
  [3.5, 0.0, -0.001, -0.0005],
  [3.75, 0.0, 0.001, -0.0005],
]
"#,
    },
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::Spec;

    #[test]
    fn every_preset_is_a_valid_layer_and_unknown_names_are_listed() {
        for s in SCENARIOS {
            let spec = Spec::resolve(&[s.layer()]).unwrap();
            assert_eq!(
                spec.controller.kind,
                crate::spec::ControllerKind::Scripted,
                "{}",
                s.name
            );
        }
        let e = Scenario::layer_named("sideways").unwrap_err().to_string();
        assert!(e.contains("sideways") && e.contains("multiaxial"), "{e}");
    }
}
