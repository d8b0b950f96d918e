//! Every force law's constants, compiled once from the spec.

use crate::forces::{
    AddedMassLaw, ContactLaw, Drag, ElectrostaticLaw, FrictionLaw, Law, LiftLaw, LubricationLaw,
    Magnetisation, ObstacleContactLaw, RotationLaw, SPHERE_ADDED_MASS, Sample, WetImpactLaw,
    apparent_weight, coulomb_constant, magnetic_capacity,
};
use crate::math::{Real, Vec3};
use crate::spec::{ImageModel, Spec};

/// The robot as a rigid sphere (paper Section II-A, eq. 12).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Robot {
    /// Radius r \[m\].
    pub radius: Real,
    /// Volume V = 4/3 π r³ \[m³\].
    pub volume: Real,
    /// Density ρ by the rule of mixtures (eq. 12) \[kg/m³\].
    pub density: Real,
    /// Mass m = ρV \[kg\].
    pub mass: Real,
}

/// The constants of every law of [`Law`], for one robot in one vessel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceLaws {
    /// The robot.
    pub robot: Robot,
    /// Magnetic capacity τ_m V M_sat (eq. 15) \[A·m²\] (zero when switched off).
    pub capacity: Real,
    /// The moment in a coil system's field (coil modes; zero when switched off).
    pub magnetisation: Magnetisation,
    /// Apparent weight W_a (eq. 11) \[N\] (zero when switched off).
    pub weight: Vec3,
    /// Drag (coefficients zero when switched off).
    pub drag: Drag,
    /// Electrostatic law (strength zero when switched off).
    pub electrostatic: ElectrostaticLaw,
    /// Wall contact law (stiffness zero when switched off).
    pub contact: ContactLaw,
    /// Effective modulus E* of robot and wall (eq. 23) \[Pa\].
    pub e_star: Real,
    /// Robot–obstacle contact (`None` without obstacles).
    pub obstacle: Option<ObstacleContactLaw>,
    /// Shear-induced lift near the wall (coefficient zero when off).
    pub lift: LiftLaw,
    /// Added mass and the fluid-acceleration force (zero when off).
    pub added_mass: AddedMassLaw,
    /// The robot's rotation (read when the friction is on).
    pub rotation: RotationLaw,
    /// Coulomb friction at the wall contact (off: no friction).
    pub friction: FrictionLaw,
    /// Near-wall hydrodynamic resistance (off: none).
    pub lubrication: LubricationLaw,
    /// The film's loss on impact (off: none).
    pub wet_impact: WetImpactLaw,
}

impl ForceLaws {
    /// The laws of `spec` for a vessel of nominal lumen radius `nominal_radius` \[m\] (the
    /// drag's wall factor), with the robot–obstacle law `obstacle` if there are obstacles.
    pub fn compile(
        spec: &Spec,
        nominal_radius: Real,
        obstacle: Option<ObstacleContactLaw>,
    ) -> Self {
        let (robot, fluid, wall, on) = (&spec.robot, &spec.fluid, &spec.wall, &spec.forces);
        let r = robot.radius;
        let volume = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let density = robot.tau_m * robot.rho_magnetic + (1.0 - robot.tau_m) * robot.rho_polymer;
        let down = Vec3::from(spec.gravity_direction());
        let weight_full = apparent_weight(
            volume,
            density,
            fluid.density,
            spec.environment.gravity,
            &down,
        );
        let e_star =
            ContactLaw::effective_modulus(robot.young, robot.poisson, wall.young, wall.poisson);
        let mut contact = ContactLaw::new(e_star, r, wall.unload_exponent, wall.restitution);
        if !on.contact {
            contact.stiffness = 0.0;
        }
        let image = match spec.electrostatic.image {
            ImageModel::Paper => 1.0,
            ImageModel::Textbook => 0.25,
        };
        let strength = if on.electrostatic {
            image * coulomb_constant(robot.charge, fluid.relative_permittivity)
        } else {
            0.0
        };
        let mass = density * volume;
        let added_mass = AddedMassLaw::new(
            fluid.density,
            volume,
            SPHERE_ADDED_MASS,
            spec.added_mass_on(),
        );
        let rotation =
            RotationLaw::new(mass, r, fluid.viscosity, on.drag).with_step(spec.integrator.dt);
        Self {
            robot: Robot {
                radius: r,
                volume,
                density,
                mass,
            },
            capacity: if on.magnetic {
                magnetic_capacity(r, robot.tau_m, robot.m_sat)
            } else {
                0.0
            },
            magnetisation: if on.magnetic {
                Magnetisation::new(
                    volume,
                    robot.tau_m,
                    robot.m_sat,
                    spec.actuation.susceptibility.unwrap_or(Real::INFINITY),
                )
            } else {
                Magnetisation {
                    saturated: 0.0,
                    per_tesla: 0.0,
                }
            },
            weight: if on.weight {
                weight_full
            } else {
                Vec3::zeros()
            },
            drag: Drag::compile(
                &spec.drag,
                fluid.density,
                fluid.viscosity,
                r,
                nominal_radius,
                on.drag,
            ),
            electrostatic: ElectrostaticLaw {
                strength,
                radius: r,
            },
            contact,
            e_star,
            obstacle,
            lift: LiftLaw::new(fluid.density, r, spec.lift_on()),
            friction: FrictionLaw::new(
                wall.friction,
                r,
                mass + added_mass.mass,
                rotation.inertia,
                spec.friction_on(),
            ),
            added_mass,
            rotation,
            lubrication: LubricationLaw::new(r, fluid.viscosity, spec.lubrication_on()).with_robot(
                mass + added_mass.mass,
                rotation.inertia,
                spec.integrator.dt,
            ),
            wet_impact: WetImpactLaw::new(
                density,
                fluid.density,
                SPHERE_ADDED_MASS,
                r,
                fluid.viscosity,
                spec.wet_impact_on(),
            ),
        }
    }

    /// The robot's inertia m + C_A ρ_f V \[kg\] (m when the added mass is off).
    pub fn inertia(&self) -> Real {
        self.robot.mass + self.added_mass.mass
    }

    /// Whether any law beyond the paper's is on (lift, added mass, a drag correlation other
    /// than the paper's): `false` for the paper's model, whose steps then take the
    /// integrator's paper-only path (`ALL_LAWS = false` in [`ForceLaws::force_in`]).
    #[inline(always)]
    pub fn beyond_paper(&self) -> bool {
        self.lift.is_on() || self.added_mass.is_on() || self.rotates() || self.drag.beyond_paper()
    }

    /// Whether the robot has a rotational state: with the friction or the near-wall
    /// resistance on (both act after each sub-step, see `integrate/wall_step.rs`).
    #[inline(always)]
    pub fn rotates(&self) -> bool {
        self.friction.is_on() || self.lubrication.is_on() || self.wet_impact.is_on()
    }

    /// Whether a law reads [`Sample::flow`] (else it may hold zeros).
    #[inline(always)]
    pub fn reads_flow_local(&self) -> bool {
        self.lift.is_on() || self.added_mass.is_on()
    }

    /// The force of `law` \[N\] at the sample `s`, whose robot surface is `gap` \[m\] from the
    /// wall.
    #[inline(always)]
    pub fn force(&self, law: Law, s: &Sample, gap: Real) -> Vec3 {
        self.force_in::<true>(law, s, gap)
    }

    /// [`ForceLaws::force`], for a model with only the paper's laws when `ALL_LAWS` is false
    /// ([`ForceLaws::beyond_paper`] false): the switches of the others are not looked at.
    #[inline(always)]
    pub fn force_in<const ALL_LAWS: bool>(&self, law: Law, s: &Sample, gap: Real) -> Vec3 {
        match law {
            Law::Magnetic | Law::Weight => self.fixed(law, s.gradient),
            Law::Drag => self
                .drag
                .force_in::<ALL_LAWS>(&(s.velocity - s.fluid_velocity), s.lumen_radius),
            Law::Electrostatic => self.electrostatic.force(gap, &s.wall.normal),
            Law::Contact => {
                if gap < 0.0 {
                    s.wall.normal * self.contact.magnitude(-gap, s.contact)
                } else {
                    Vec3::zeros()
                }
            }
            Law::Lift => self.lift.force(
                gap,
                &s.wall.normal,
                s.velocity,
                s.fluid_velocity,
                &s.flow.wall_velocity,
            ),
            Law::FluidAcceleration => self.added_mass.force(&s.flow.acceleration),
            Law::Obstacle => {
                if s.obstacles.is_empty() {
                    Vec3::zeros()
                } else {
                    self.obstacle.map_or_else(Vec3::zeros, |law| {
                        law.force(s.obstacles, s.position, s.obstacle_dt)
                    })
                }
            }
        }
    }

    /// The force of a law that stays fixed through a step ([`Law::fixed_through_step`]) for
    /// the applied `gradient` \[T/m\] \[N\]; zero for the others.
    #[inline(always)]
    pub fn fixed(&self, law: Law, gradient: &Vec3) -> Vec3 {
        match law {
            Law::Magnetic => gradient * self.capacity,
            Law::Weight => self.weight,
            _ => Vec3::zeros(),
        }
    }

    /// The sum of the laws fixed through a step, in [`Law::ALL`] order, for the applied
    /// `gradient` \[T/m\] \[N\] (what [`crate::forces::ForceBreakdown::sum_after`] adds first).
    #[inline(always)]
    pub fn fixed_sum(&self, gradient: &Vec3) -> Vec3 {
        let mut f: Option<Vec3> = None;
        Law::each(|law| {
            if law.fixed_through_step() {
                let g = self.fixed(law, gradient);
                f = Some(f.map_or(g, |f| f + g));
            }
        });
        f.unwrap_or_else(Vec3::zeros)
    }
}
