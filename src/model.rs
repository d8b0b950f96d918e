//! `Model::compile`: the validated, precomputed, immutable half of a simulation.

use crate::error::SpecError;
use crate::flow::Flow;
use crate::forces::{
    ContactLaw, DragLaw, ElectrostaticLaw, apparent_weight, coulomb_constant, haberman_sayre,
    magnetic_capacity,
};
use crate::geometry::Anatomy;
use crate::math::{Real, Vec3};
use crate::spec::{ImageModel, Spec, WallFactorModel};
use crate::task::{
    PointChoice, PointKeyword, PointSpec, Stream, along_inlet, along_longest_path, random_point,
};

/// Everything derived from a [`Spec`], fixed for the whole run.
#[derive(Clone, Debug)]
pub struct Model {
    /// The spec this model was compiled from.
    pub spec: Spec,
    /// Robot radius r \[m\].
    pub radius: Real,
    /// Robot volume V = 4/3 π r³ \[m³\].
    pub volume: Real,
    /// Robot density ρ by the rule of mixtures (eq. 12) \[kg/m³\].
    pub density: Real,
    /// Robot mass m = ρV \[kg\].
    pub mass: Real,
    /// Apparent weight W_a (eq. 11) \[N\] (the vector; zero when switched off).
    pub weight: Vec3,
    /// Magnetic capacity τ_m V M_sat (eq. 15) \[A·m²\] (zero when switched off).
    pub capacity: Real,
    /// Coil limit per gradient component \[T/m\].
    pub max_gradient: Real,
    /// ∇B_z added by the levitation toggle \[T/m\] (0 when off).
    pub levitation_gradient: Real,
    /// Effective modulus E* (eq. 23) \[Pa\].
    pub e_star: Real,
    /// Hertz contact law (stiffness zero when switched off).
    pub contact: ContactLaw,
    /// Drag law (coefficients zero when switched off).
    pub drag: DragLaw,
    /// The wall-effect factor K applied to the drag (1 = none) \[-\]; with the local model,
    /// its value at the nominal radius.
    pub wall_factor: Real,
    /// The drag law without wall factor (K = 1), scaled by K(r/R(p)) at each evaluation when
    /// `local_wall_factor` is set.
    pub drag_unconfined: DragLaw,
    /// Evaluate the Haberman–Sayre factor from the local lumen radius R(p).
    pub local_wall_factor: bool,
    /// Electrostatic law (strength zero when switched off).
    pub electrostatic: ElectrostaticLaw,
    /// Logged step dt \[s\].
    pub dt: Real,
    /// Steps until the time limit.
    pub max_steps: u64,
    /// The vessel.
    pub anatomy: Anatomy,
    /// The blood flow.
    pub flow: Flow,
    /// Start position \[m\] (or drawn per episode).
    pub start: PointChoice,
    /// Start velocity \[m/s\].
    pub start_velocity: Vec3,
    /// Target \[m\] (or drawn per episode).
    pub target: PointChoice,
    /// Target radius \[m\].
    pub target_radius: Real,
    /// The obstacles (`None` when `[obstacles]` has none).
    pub obstacles: Option<std::sync::Arc<crate::obstacles::ObstacleModel>>,
}

impl Model {
    /// Validates the spec and precomputes every derived constant.
    pub fn compile(spec: &Spec) -> Result<Self, SpecError> {
        spec.validate()?;
        let anatomy = Anatomy::compile(&spec.anatomy)?;
        Self::compile_with(spec, anatomy)
    }

    /// Like [`Model::compile`] with an anatomy that is already built (e.g. shared by a batch).
    pub fn compile_with(spec: &Spec, mut anatomy: Anatomy) -> Result<Self, SpecError> {
        spec.validate()?;
        let (robot, fluid, wall, on) = (&spec.robot, &spec.fluid, &spec.wall, &spec.forces);
        let r = robot.radius;
        // The reach `integrate::advance` queries the wall with (contact level of mesh walls).
        anatomy.prepare_queries(2.0 * r);
        let volume = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let density = robot.tau_m * robot.rho_magnetic + (1.0 - robot.tau_m) * robot.rho_polymer;
        let mass = density * volume;
        let weight_full = apparent_weight(volume, density, fluid.density, spec.environment.gravity);
        let weight = if on.weight {
            weight_full
        } else {
            Vec3::zeros()
        };
        let capacity_full = magnetic_capacity(r, robot.tau_m, robot.m_sat);
        let capacity = if on.magnetic { capacity_full } else { 0.0 };
        let levitation_gradient = if spec.actuation.levitation && capacity > 0.0 {
            -weight.z / capacity
        } else {
            0.0
        };
        let e_star =
            ContactLaw::effective_modulus(robot.young, robot.poisson, wall.young, wall.poisson);
        let mut contact = ContactLaw::new(e_star, r, wall.unload_exponent, wall.restitution);
        if !on.contact {
            contact.stiffness = 0.0;
        }
        let lambda = r / anatomy.nominal_radius();
        let (beta, wall_factor) = match spec.drag.wall_factor {
            WallFactorModel::HabermanSayre | WallFactorModel::HabermanSayreLocal => {
                let k = haberman_sayre(lambda);
                (1.0 / k.sqrt(), k)
            }
            WallFactorModel::Constant => (spec.drag.beta, 1.0),
            WallFactorModel::None => (1.0, 1.0),
        };
        let stokes = if spec.drag.stokes { wall_factor } else { 0.0 };
        let mut drag = DragLaw::new(
            fluid.density,
            fluid.viscosity,
            r,
            spec.drag.cd,
            beta,
            stokes,
        );
        if !on.drag {
            drag = DragLaw {
                quadratic: 0.0,
                linear: 0.0,
            };
        }
        let drag_unconfined = if on.drag {
            DragLaw::new(
                fluid.density,
                fluid.viscosity,
                r,
                spec.drag.cd,
                1.0,
                if spec.drag.stokes { 1.0 } else { 0.0 },
            )
        } else {
            drag
        };
        let local_wall_factor = spec.drag.wall_factor == WallFactorModel::HabermanSayreLocal;
        let image = match spec.electrostatic.image {
            ImageModel::Paper => 1.0,
            ImageModel::Textbook => 0.25,
        };
        let strength = if on.electrostatic {
            image * coulomb_constant(robot.charge, fluid.relative_permittivity)
        } else {
            0.0
        };
        let flow = Flow::compile(
            &spec.flow,
            anatomy.centerline(),
            fluid.density,
            fluid.viscosity,
        )?;
        let task = &spec.task;
        let start = match task.start {
            PointSpec::At(p) => PointChoice::Fixed(Vec3::from(p)),
            PointSpec::Named(PointKeyword::Auto) => PointChoice::Fixed(along_inlet(&anatomy, 0.02)),
            PointSpec::Named(PointKeyword::Random) => PointChoice::Random,
        };
        let target = match task.target {
            PointSpec::At(p) => PointChoice::Fixed(Vec3::from(p)),
            PointSpec::Named(PointKeyword::Auto) => {
                PointChoice::Fixed(along_longest_path(&anatomy, 0.9))
            }
            PointSpec::Named(PointKeyword::Random) => PointChoice::Random,
        };
        if let PointChoice::Fixed(p) = start
            && !anatomy.contains(&p, r)
        {
            return Err(SpecError::invalid(
                "task.start",
                format!("[{}, {}, {}]", p.x, p.y, p.z),
                &format!(
                    "the robot (radius {r} m) centred there is not inside the vessel's lumen{}",
                    anatomy.describe()
                ),
            ));
        }
        if let PointChoice::Fixed(p) = target
            && !anatomy.contains(&p, 0.0)
        {
            return Err(SpecError::invalid(
                "task.target",
                format!("[{}, {}, {}]", p.x, p.y, p.z),
                &format!("not inside the vessel's lumen{}", anatomy.describe()),
            ));
        }
        let dt = spec.integrator.dt;
        let obstacles =
            crate::obstacles::ObstacleModel::compile(spec, &anatomy)?.map(std::sync::Arc::new);
        Ok(Self {
            spec: spec.clone(),
            radius: r,
            volume,
            density,
            mass,
            weight,
            capacity,
            max_gradient: spec.actuation.max_gradient,
            levitation_gradient,
            e_star,
            contact,
            drag,
            wall_factor,
            drag_unconfined,
            local_wall_factor,
            electrostatic: ElectrostaticLaw {
                strength,
                radius: r,
            },
            dt,
            max_steps: (task.duration / dt).round().max(1.0) as u64,
            anatomy,
            flow,
            start,
            start_velocity: Vec3::from(task.start_velocity),
            target,
            target_radius: task.target_radius,
            obstacles,
        })
    }

    /// The start point of the episode with this seed \[m\].
    pub fn start_for(&self, seed: u64) -> Vec3 {
        match self.start {
            PointChoice::Fixed(p) => p,
            PointChoice::Random => random_point(
                &self.anatomy,
                seed,
                Stream::Start,
                self.spec.task.random_margin,
            ),
        }
    }

    /// The target of the episode with this seed \[m\].
    pub fn target_for(&self, seed: u64) -> Vec3 {
        match self.target {
            PointChoice::Fixed(p) => p,
            PointChoice::Random => random_point(
                &self.anatomy,
                seed,
                Stream::Target,
                self.spec.task.random_margin,
            ),
        }
    }

    /// The gradient the coils apply for a commanded one \[T/m\]: levitation added, each
    /// component saturated at the coil limit.
    #[inline]
    pub fn applied_gradient(&self, command: &Vec3) -> Vec3 {
        crate::forces::saturate(
            &Vec3::new(command.x, command.y, command.z + self.levitation_gradient),
            self.max_gradient,
        )
    }
}
