//! The `[obstacles]` spec section: red blood cells (or larger aggregates) as rigid bodies.

use serde::{Deserialize, Serialize};

use crate::error::SpecError;

/// Most bodies a window may hold (a rapier world of more is too slow to be useful).
pub const MAX_OBSTACLES: u64 = 100_000;

/// The convex shape rapier uses for an obstacle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleShape {
    /// A red blood cell's biconcave disc, approximated by its convex hull: a round cylinder
    /// (flat disc with rounded rim) of the cell's diameter and thickness.
    #[default]
    Biconcave,
    /// A sphere of diameter `diameter` (aggregates, clot fragments).
    Sphere,
}

/// Obstacles carried by the flow (paper Section V: the red "dynamic obstacles").
///
/// The default (`count = 0`, `volume_fraction = 0`) has no obstacles: the simulation, its
/// dataset and its summary are then exactly those of the obstacle-free simulator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObstacleSpec {
    /// Number of bodies in the window \[-\] (0: none). Ignored when `volume_fraction > 0`.
    pub count: u64,
    /// Volume fraction of the window taken by obstacles \[-\] (0: use `count`). The count is
    /// then fraction × window volume / obstacle volume, rounded; it must not exceed 100 000
    /// (a physiological haematocrit of 0.45 in a 3 mm vessel cannot be simulated body by body).
    pub volume_fraction: f64,
    /// Shape (default `biconcave`).
    pub shape: ObstacleShape,
    /// Diameter of one cell \[m\] (7.8e-6: Evans & Fung 1972, Microvasc. Res. 4, 335, mean
    /// 7.82 µm).
    pub diameter: f64,
    /// Thickness of one cell \[m\] (2.5e-6: Evans & Fung 1972, maximum thickness 2.58 µm);
    /// unused for spheres.
    pub thickness: f64,
    /// Size factor applied to `diameter` and `thickness` \[-\] (1: a single cell; up to the
    /// robot's size for aggregates and clot fragments).
    pub scale: f64,
    /// Density \[kg/m³\] (1100: erythrocytes 1.09–1.11 g/mL, e.g. Godin et al. 2007,
    /// Appl. Phys. Lett. 91, 123121).
    pub density: f64,
    /// Effective Young's modulus \[Pa\] (26e3: AFM indentation of healthy erythrocytes,
    /// 26 ± 7 kPa, Dulińska et al. 2006, J. Biochem. Biophys. Methods 66, 1).
    pub young: f64,
    /// Poisson ratio \[-\] (0.5: the cell is incompressible).
    pub poisson: f64,
    /// Seed of the obstacles' own random stream (mixed with the episode seed) \[-\].
    pub seed: u64,
    /// Length of the window that travels with the robot \[m\] (0.02; 0: the whole vessel).
    /// Obstacles farther than half of it from the robot are re-spawned at the window's far
    /// edge (docs/obstacles.md).
    pub window: f64,
    /// Logged steps per rapier step \[-\] (5: rapier at 1 kHz for dt = 2e-4 s; why this is
    /// accurate is in docs/obstacles.md).
    pub rapier_every: u32,
    /// Polygon sides of the tube mesh built for the analytic cylinder \[-\] (24).
    pub tube_sides: u32,
    /// Write `obstacles.csv` next to the dataset every this many steps (0: never) \[-\].
    pub csv_every: u64,
}

impl Default for ObstacleSpec {
    fn default() -> Self {
        Self {
            count: 0,
            volume_fraction: 0.0,
            shape: ObstacleShape::Biconcave,
            diameter: 7.8e-6,
            thickness: 2.5e-6,
            scale: 1.0,
            density: 1100.0,
            young: 26e3,
            poisson: 0.5,
            seed: 0,
            window: 0.02,
            rapier_every: 5,
            tube_sides: 24,
            csv_every: 0,
        }
    }
}

impl ObstacleSpec {
    /// Whether any obstacle can exist.
    pub fn enabled(&self) -> bool {
        self.count > 0 || self.volume_fraction > 0.0
    }

    /// Refuses non-physical values, naming the key.
    pub fn validate(&self) -> Result<(), SpecError> {
        if self.count > MAX_OBSTACLES {
            return Err(SpecError::invalid(
                "obstacles.count",
                self.count,
                &format!("must be <= {MAX_OBSTACLES}"),
            ));
        }
        if !(self.volume_fraction.is_finite() && (0.0..0.7).contains(&self.volume_fraction)) {
            return Err(SpecError::invalid(
                "obstacles.volume_fraction",
                self.volume_fraction,
                "must be in [0, 0.7) (rigid bodies cannot pack denser)",
            ));
        }
        for (k, v) in [
            ("obstacles.diameter", self.diameter),
            ("obstacles.thickness", self.thickness),
            ("obstacles.scale", self.scale),
            ("obstacles.density", self.density),
            ("obstacles.young", self.young),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SpecError::invalid(k, v, "must be finite and > 0"));
            }
        }
        if self.thickness > self.diameter {
            return Err(SpecError::invalid(
                "obstacles.thickness",
                self.thickness,
                "must not exceed the diameter (a disc)",
            ));
        }
        if !(self.poisson.is_finite() && self.poisson > -1.0 && self.poisson <= 0.5) {
            return Err(SpecError::invalid(
                "obstacles.poisson",
                self.poisson,
                "a Poisson ratio must be in (-1, 0.5]",
            ));
        }
        if !(self.window.is_finite() && self.window >= 0.0) {
            return Err(SpecError::invalid(
                "obstacles.window",
                self.window,
                "must be finite and >= 0",
            ));
        }
        if self.rapier_every == 0 {
            return Err(SpecError::invalid(
                "obstacles.rapier_every",
                0,
                "must be >= 1",
            ));
        }
        if self.tube_sides < 6 {
            return Err(SpecError::invalid(
                "obstacles.tube_sides",
                self.tube_sides,
                "must be >= 6",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_has_no_obstacles_and_is_valid() {
        let s = ObstacleSpec::default();
        assert!(!s.enabled());
        s.validate().unwrap();
    }

    #[test]
    fn bad_values_name_their_key() {
        let s = ObstacleSpec {
            young: -1.0,
            ..Default::default()
        };
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .starts_with("obstacles.young")
        );
        let s = ObstacleSpec {
            rapier_every: 0,
            ..Default::default()
        };
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .starts_with("obstacles.rapier_every")
        );
    }
}
