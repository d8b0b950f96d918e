//! The spec: what the user wrote, as serde structs with the paper's Table I as defaults.
//!
//! A spec may be partial: [`Spec::from_toml_layers`] lays each TOML document over the defaults
//! (and over the layers before it), key by key. Unknown keys and wrong types are refused with
//! the dotted key path; non-physical values by [`Spec::validate`].

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::control::ControllerSpec;
use crate::error::SpecError;
use crate::flow::FlowSpec;
use crate::geometry::AnatomySpec;
use crate::obstacles::ObstacleSpec;

/// The complete description of one simulation (everything `endonav params` prints).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Spec {
    /// The micro-robot (Table I).
    pub robot: RobotSpec,
    /// Blood as a fluid (Table I).
    pub fluid: FluidSpec,
    /// The vessel wall's mechanics (Table I; restitution chosen, see docs/physics.md).
    pub wall: WallSpec,
    /// Gravity.
    pub environment: EnvironmentSpec,
    /// Which force laws are on.
    pub forces: ForceSwitches,
    /// Drag model details.
    pub drag: DragSpec,
    /// Electrostatic model details.
    pub electrostatic: ElectrostaticSpec,
    /// The coil system.
    pub actuation: ActuationSpec,
    /// Time stepping.
    pub integrator: IntegratorSpec,
    /// Start, target, duration.
    pub task: TaskSpec,
    /// Reward weights (eq. 26).
    pub reward: RewardSpec,
    /// The vessel.
    pub anatomy: AnatomySpec,
    /// The blood flow.
    pub flow: FlowSpec,
    /// Who chooses the gradients.
    pub controller: ControllerSpec,
    /// Red-blood-cell obstacles (none by default).
    pub obstacles: ObstacleSpec,
}

/// The spherical composite micro-robot (paper Section II-A, Table I).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotSpec {
    /// Radius r \[m\] (Table I: 250e-6).
    pub radius: f64,
    /// Density of the magnetic material ρ_m \[kg/m³\] (Table I: 7500).
    pub rho_magnetic: f64,
    /// Density of the polymer matrix ρ_poly \[kg/m³\] (Table I: 1500).
    pub rho_polymer: f64,
    /// Ferromagnetic volume fraction τ_m \[-\] (Table I: 0.8).
    pub tau_m: f64,
    /// Saturation magnetization M_sat \[A/m\] (Table I: 1.23e6).
    pub m_sat: f64,
    /// Net charge q \[C\] (Table I: 1e-12).
    pub charge: f64,
    /// Young's modulus E_r \[Pa\] (Table I: 1e6).
    pub young: f64,
    /// Poisson ratio ν_r \[-\] (Table I: 0.45).
    pub poisson: f64,
}

impl Default for RobotSpec {
    fn default() -> Self {
        Self {
            radius: 250e-6,
            rho_magnetic: 7500.0,
            rho_polymer: 1500.0,
            tau_m: 0.8,
            m_sat: 1.23e6,
            charge: 1e-12,
            young: 1e6,
            poisson: 0.45,
        }
    }
}

/// Blood (Table I) and its permittivity (chosen, docs/physics.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FluidSpec {
    /// Density ρ_f \[kg/m³\] (Table I: 1060).
    pub density: f64,
    /// Dynamic viscosity η \[Pa·s\] (Table I: 0.0035).
    pub viscosity: f64,
    /// Relative permittivity ε of eq. 16 \[-\]. Not in the paper; 74.2 is water's static value
    /// at 37 °C (Malmberg & Maryott 1956), plasma being ~92 % water.
    pub relative_permittivity: f64,
}

impl Default for FluidSpec {
    fn default() -> Self {
        Self {
            density: 1060.0,
            viscosity: 0.0035,
            relative_permittivity: 74.2,
        }
    }
}

/// The arterial wall as an elastic half-space with hysteretic unloading (eq. 21–25).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WallSpec {
    /// Young's modulus E_w \[Pa\] (Table I: 0.5e6).
    pub young: f64,
    /// Poisson ratio ν_w \[-\] (Table I: 0.5).
    pub poisson: f64,
    /// Unloading exponent p of eq. 24 \[-\] (Table I: 1.5).
    pub unload_exponent: f64,
    /// Coefficient of restitution e \[-\], which fixes the permanent set δ_0 of eq. 24
    /// (δ_0 = δ_m(1 − e²) for p = 3/2). Not in the paper; 0.5, see docs/physics.md.
    pub restitution: f64,
}

impl Default for WallSpec {
    fn default() -> Self {
        Self {
            young: 0.5e6,
            poisson: 0.5,
            unload_exponent: 1.5,
            restitution: 0.5,
        }
    }
}

/// Gravity (Table I).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvironmentSpec {
    /// g \[m/s²\], acting along −z (Table I: 9.81).
    pub gravity: f64,
}

impl Default for EnvironmentSpec {
    fn default() -> Self {
        Self { gravity: 9.81 }
    }
}

/// Each force law can be switched off (all on by default).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ForceSwitches {
    /// Magnetic gradient force (eq. 15).
    pub magnetic: bool,
    /// Hybrid drag (eq. 9 + Section III-G).
    pub drag: bool,
    /// Apparent weight (eq. 11).
    pub weight: bool,
    /// Electrostatic image attraction (eq. 20).
    pub electrostatic: bool,
    /// Hertz contact with hysteretic unloading (eq. 25).
    pub contact: bool,
}

impl Default for ForceSwitches {
    fn default() -> Self {
        Self {
            magnetic: true,
            drag: true,
            weight: true,
            electrostatic: true,
            contact: true,
        }
    }
}

/// How the wall-effect factor of the drag is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WallFactorModel {
    /// Haberman & Sayre (1958) correction K(λ), λ = r/R of the vessel: multiplies both drag
    /// terms (β = K^(−1/2) in eq. 9). The default.
    HabermanSayre,
    /// Haberman–Sayre from the local confinement λ = r/R(p), R(p) the lumen radius of the
    /// centerline point nearest the robot (costs a centerline projection per evaluation).
    HabermanSayreLocal,
    /// The paper's form: the constant `drag.beta` in eq. 9 only, Stokes term uncorrected.
    Constant,
    /// No wall effect (β = 1).
    None,
}

/// Drag model (eq. 9 and Section III-G).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DragSpec {
    /// Drag coefficient C_d of the quadratic term \[-\]. Not in the paper; 0.4 is the Newton-
    /// regime constant of the two-term correlation C_D = 24/Re + 0.4 whose 24/Re part is the
    /// superposed Stokes term (after White, Viscous Fluid Flow), see docs/physics.md.
    pub cd: f64,
    /// Superpose the linear Stokes term 6πηr(v − u) (Section III-G).
    pub stokes: bool,
    /// Wall-effect model.
    pub wall_factor: WallFactorModel,
    /// β of eq. 9 \[-\] when `wall_factor = "constant"` (β < 1 raises the drag).
    pub beta: f64,
}

impl Default for DragSpec {
    fn default() -> Self {
        Self {
            cd: 0.4,
            stokes: true,
            wall_factor: WallFactorModel::HabermanSayre,
            beta: 1.0,
        }
    }
}

/// Where the image charge sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImageModel {
    /// The paper's eq. 20: charge separation h = r + δ.
    Paper,
    /// The textbook image of a charge at h from a plane: separation 2h (force ÷ 4).
    Textbook,
}

/// Electrostatic image attraction (eq. 16–20).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ElectrostaticSpec {
    /// Image-charge distance model.
    pub image: ImageModel,
}

impl Default for ElectrostaticSpec {
    fn default() -> Self {
        Self {
            image: ImageModel::Paper,
        }
    }
}

/// The coil system (paper Section IV).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ActuationSpec {
    /// Each gradient component is saturated at ± this \[T/m\] (Section IV: 1 T/m).
    pub max_gradient: f64,
    /// The levitation toggle of Section V-B: adds the ∇B_z that cancels the apparent weight.
    pub levitation: bool,
}

impl Default for ActuationSpec {
    fn default() -> Self {
        Self {
            max_gradient: 1.0,
            levitation: false,
        }
    }
}

/// Fixed-step RK4 with contact sub-stepping (docs/physics.md, "Integration").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorSpec {
    /// Logged step dt \[s\] (Section V-E: 2e-4, i.e. 5 kHz).
    pub dt: f64,
    /// Upper bound of ω·h per sub-step in contact (ω from the contact stiffness) \[-\]; RK4 is
    /// stable below ≈ 2.8.
    pub stability: f64,
    /// Largest change of indentation per sub-step, as a fraction of the expected peak
    /// indentation \[-\], for the sub-steps of a step that starts out of contact and
    /// approaching (the non-smooth onset of an impact).
    pub resolution: f64,
    /// The same bound for a step that starts in contact (loading, unloading, ringing on the
    /// wall, where the force law is smooth away from its ends) \[-\].
    pub contact_resolution: f64,
    /// Most sub-steps per logged step.
    pub max_substeps: u32,
}

impl Default for IntegratorSpec {
    fn default() -> Self {
        Self {
            dt: 2e-4,
            stability: 2.0,
            resolution: 0.01,
            contact_resolution: 0.05,
            max_substeps: 2000,
        }
    }
}

/// A point in the spec: `[x, y, z]` \[m\], `"auto"` or `"random"`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PointSpec {
    /// A fixed point \[m\].
    At([f64; 3]),
    /// A keyword.
    Named(PointKeyword),
}

/// Point keywords.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointKeyword {
    /// The anatomy's default: for a start 2 % along the inlet branch; for a target 90 % along
    /// the longest root-to-outlet path (the paper's tube: x = 0.01 m and x = 0.45 m on the axis).
    Auto,
    /// A point on the centerline drawn from the episode seed (uniform in arc length, at least
    /// `task.random_margin` from the branch ends).
    Random,
}

/// The episode: where the robot starts, where it should go, how long it may take.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TaskSpec {
    /// Start position of the centre \[m\]: `[x, y, z]`, `"auto"` (2 % along the inlet branch)
    /// or `"random"` (on the centerline, from the seed).
    pub start: PointSpec,
    /// Start velocity \[m/s\].
    pub start_velocity: [f64; 3],
    /// Target point \[m\] (Section V-F: (0.45, 0, 0.0015)): `[x, y, z]`, `"auto"` (90 % along
    /// the longest path of the centerline) or `"random"`.
    pub target: PointSpec,
    /// Target radius: reached when d_target < this \[m\] (eq. 26: 5e-4).
    pub target_radius: f64,
    /// Time limit \[s\]; the episode is truncated when it is reached.
    pub duration: f64,
    /// Random starts and targets keep at least this distance from branch ends \[m\].
    pub random_margin: f64,
}

impl Default for TaskSpec {
    fn default() -> Self {
        Self {
            start: PointSpec::At([0.01, 0.0, 1.5e-3]),
            start_velocity: [0.0; 3],
            target: PointSpec::At([0.45, 0.0, 1.5e-3]),
            target_radius: 5e-4,
            duration: 5.0,
            random_margin: 5e-3,
        }
    }
}

/// Reward weights of eq. 26.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RewardSpec {
    /// Weight of the progress Δd \[1/m\] (5000).
    pub progress: f64,
    /// Weight of the contact force ‖F_c‖ \[1/N\] (1e6).
    pub contact: f64,
    /// Bonus on the step the target is reached \[-\] (5000).
    pub bonus: f64,
    /// Weight of the robot–obstacle contact force \[1/N\] (0: the paper's reward).
    pub obstacle_contact: f64,
}

impl Default for RewardSpec {
    fn default() -> Self {
        Self {
            progress: 5000.0,
            contact: 1e6,
            bonus: 5000.0,
            obstacle_contact: 0.0,
        }
    }
}

impl Spec {
    /// Lays TOML documents over the defaults, in order; each is `(origin, text)`.
    pub fn from_toml_layers(layers: &[(&str, &str)]) -> Result<Self, SpecError> {
        let mut merged = toml::Value::try_from(Spec::default()).map_err(|e| SpecError::Parse {
            origin: "<defaults>".into(),
            message: e.to_string(),
        })?;
        for (origin, text) in layers {
            let layer: toml::Value = toml::from_str(text).map_err(|e| SpecError::Parse {
                origin: origin.to_string(),
                message: e.to_string(),
            })?;
            merge(&mut merged, layer);
            // Deserialize after each layer so an error names the layer that caused it.
            Self::deserialize_value(merged.clone(), origin)?;
        }
        let spec = Self::deserialize_value(merged, "<spec>")?;
        spec.validate()?;
        Ok(spec)
    }

    /// Reads a (partial) spec file over the defaults; relative file paths in it are relative
    /// to its folder ([`crate::spec_paths`]).
    pub fn load(path: &Path) -> Result<Self, SpecError> {
        let (origin, text) = crate::spec_paths::read_spec_file(path)?;
        Self::from_toml_layers(&[(&origin, &text)])
    }

    /// The complete spec as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a Spec always serializes")
    }

    fn deserialize_value(value: toml::Value, origin: &str) -> Result<Self, SpecError> {
        serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            SpecError::Parse {
                origin: origin.to_string(),
                message: format!("key `{path}`: {}", e.into_inner()),
            }
        })
    }

    /// Refuses non-physical values, naming the key and the value.
    pub fn validate(&self) -> Result<(), SpecError> {
        let r = &self.robot;
        positive("robot.radius", r.radius)?;
        positive("robot.rho_magnetic", r.rho_magnetic)?;
        positive("robot.rho_polymer", r.rho_polymer)?;
        unit_interval("robot.tau_m", r.tau_m)?;
        non_negative("robot.m_sat", r.m_sat)?;
        finite("robot.charge", r.charge)?;
        positive("robot.young", r.young)?;
        poisson("robot.poisson", r.poisson)?;
        let f = &self.fluid;
        non_negative("fluid.density", f.density)?;
        positive("fluid.viscosity", f.viscosity)?;
        if !(f.relative_permittivity.is_finite() && f.relative_permittivity >= 1.0) {
            return Err(SpecError::invalid(
                "fluid.relative_permittivity",
                f.relative_permittivity,
                "must be finite and >= 1",
            ));
        }
        let w = &self.wall;
        positive("wall.young", w.young)?;
        poisson("wall.poisson", w.poisson)?;
        positive("wall.unload_exponent", w.unload_exponent)?;
        unit_interval("wall.restitution", w.restitution)?;
        // δ_0 = δ_m (1 − e²(p+1)/2.5) must not be negative (docs/physics.md).
        if w.restitution.powi(2) * (w.unload_exponent + 1.0) / 2.5 > 1.0 + 1e-12 {
            return Err(SpecError::invalid(
                "wall.unload_exponent",
                w.unload_exponent,
                &format!(
                    "with restitution {} the permanent set would be negative: need e²(p+1) <= 2.5",
                    w.restitution
                ),
            ));
        }
        non_negative("environment.gravity", self.environment.gravity)?;
        non_negative("drag.cd", self.drag.cd)?;
        positive("drag.beta", self.drag.beta)?;
        positive("actuation.max_gradient", self.actuation.max_gradient)?;
        let i = &self.integrator;
        positive("integrator.dt", i.dt)?;
        if i.dt > 0.01 {
            return Err(SpecError::invalid(
                "integrator.dt",
                i.dt,
                "must be <= 0.01 s (the contact dynamics need far smaller steps; the paper uses 2e-4)",
            ));
        }
        if !(i.stability.is_finite() && i.stability > 0.0 && i.stability <= 2.5) {
            return Err(SpecError::invalid(
                "integrator.stability",
                i.stability,
                "must be in (0, 2.5] (RK4 is unstable above ~2.8)",
            ));
        }
        if !(i.resolution.is_finite() && i.resolution > 0.0 && i.resolution <= 1.0) {
            return Err(SpecError::invalid(
                "integrator.resolution",
                i.resolution,
                "must be in (0, 1]",
            ));
        }
        if !(i.contact_resolution.is_finite()
            && i.contact_resolution > 0.0
            && i.contact_resolution <= 1.0)
        {
            return Err(SpecError::invalid(
                "integrator.contact_resolution",
                i.contact_resolution,
                "must be in (0, 1]",
            ));
        }
        if i.max_substeps == 0 {
            return Err(SpecError::invalid(
                "integrator.max_substeps",
                0,
                "must be >= 1",
            ));
        }
        let t = &self.task;
        let mut points = vec![("task.start_velocity", t.start_velocity)];
        if let PointSpec::At(p) = t.start {
            points.push(("task.start", p));
        }
        if let PointSpec::At(p) = t.target {
            points.push(("task.target", p));
        }
        non_negative("task.random_margin", t.random_margin)?;
        for (k, v) in points {
            if v.iter().any(|c| !c.is_finite()) {
                return Err(SpecError::invalid(k, format!("{v:?}"), "must be finite"));
            }
        }
        non_negative("task.target_radius", t.target_radius)?;
        positive("task.duration", t.duration)?;
        if t.duration / i.dt > 1e10 {
            return Err(SpecError::invalid(
                "task.duration",
                t.duration,
                "more than 1e10 steps",
            ));
        }
        for (k, v) in [
            ("reward.progress", self.reward.progress),
            ("reward.contact", self.reward.contact),
            ("reward.bonus", self.reward.bonus),
            ("reward.obstacle_contact", self.reward.obstacle_contact),
        ] {
            finite(k, v)?;
        }
        self.anatomy.validate()?;
        self.flow.validate()?;
        self.controller.validate()?;
        self.obstacles.validate()?;
        Ok(())
    }
}

/// Deep merge: tables merge key by key, anything else is replaced.
fn merge(base: &mut toml::Value, layer: toml::Value) {
    match (base, layer) {
        (toml::Value::Table(b), toml::Value::Table(l)) => {
            for (k, v) in l {
                match b.get_mut(&k) {
                    Some(existing) if existing.is_table() && v.is_table() => merge(existing, v),
                    _ => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, l) => *b = l,
    }
}

fn finite(key: &str, v: f64) -> Result<(), SpecError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SpecError::invalid(key, v, "must be finite"))
    }
}

fn positive(key: &str, v: f64) -> Result<(), SpecError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SpecError::invalid(key, v, "must be finite and > 0"))
    }
}

fn non_negative(key: &str, v: f64) -> Result<(), SpecError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(SpecError::invalid(key, v, "must be finite and >= 0"))
    }
}

fn unit_interval(key: &str, v: f64) -> Result<(), SpecError> {
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(SpecError::invalid(key, v, "must be in [0, 1]"))
    }
}

fn poisson(key: &str, v: f64) -> Result<(), SpecError> {
    if v.is_finite() && v > -1.0 && v <= 0.5 {
        Ok(())
    } else {
        Err(SpecError::invalid(
            key,
            v,
            "a Poisson ratio must be in (-1, 0.5]",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_round_trip_through_toml() {
        let s = Spec::default();
        let back = Spec::from_toml_layers(&[("t", &s.to_toml())]).unwrap();
        assert_eq!(s, back);
    }

    #[test]
    fn partial_layer_keeps_other_defaults() {
        let s = Spec::from_toml_layers(&[("t", "[robot]\nradius = 1e-4\n")]).unwrap();
        assert_eq!(s.robot.radius, 1e-4);
        assert_eq!(s.robot.tau_m, 0.8);
    }

    #[test]
    fn unknown_key_is_named() {
        let e = Spec::from_toml_layers(&[("t", "[robot]\nradios = 1e-4\n")]).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("radios"), "{msg}");
    }

    #[test]
    fn wrong_type_is_named() {
        let e = Spec::from_toml_layers(&[("t", "[robot]\nradius = \"big\"\n")]).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("robot.radius"), "{msg}");
    }

    #[test]
    fn non_physical_values_are_refused() {
        for (text, key) in [
            ("[robot]\nradius = -1.0", "robot.radius"),
            ("[robot]\ntau_m = 1.5", "robot.tau_m"),
            ("[integrator]\ndt = 0.0", "integrator.dt"),
            ("[wall]\nrestitution = -0.1", "wall.restitution"),
            ("[wall]\nrestitution = 1.2", "wall.restitution"),
        ] {
            let e = Spec::from_toml_layers(&[("t", text)]).unwrap_err();
            assert!(e.to_string().starts_with(key), "{text}: {e}");
        }
    }
}
