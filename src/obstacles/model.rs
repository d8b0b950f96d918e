//! `ObstacleModel`: the compiled, immutable part of the obstacles (constants and the wall).

use std::f64::consts::PI;
use std::sync::Arc;

use rapier3d_f64::prelude::SharedShape;

use crate::error::SpecError;
use crate::forces::ObstacleContactLaw;
use crate::geometry::Anatomy;
use crate::math::{Real, Vec3, to_parry};
use crate::obstacles::{ObstacleGeometry, ObstacleWall};
use crate::spec::Spec;
use crate::spec::{MAX_OBSTACLES, ObstacleSpec};

/// Everything about the obstacles that is fixed for a run.
#[derive(Clone, Debug)]
pub struct ObstacleModel {
    /// The spec section.
    pub spec: ObstacleSpec,
    /// One body's geometry.
    pub geometry: ObstacleGeometry,
    /// The vessel: rapier's trimesh and the centerline.
    pub wall: ObstacleWall,
    /// The wall as a rapier shape (built once, shared by every episode).
    pub wall_shape: SharedShape,
    /// Bodies in the window \[-\].
    pub count: usize,
    /// Robot–obstacle contact law.
    pub law: ObstacleContactLaw,
    /// Mass of one body ρ_o V \[kg\].
    pub mass: Real,
    /// Stokes drag coefficient 6π η r_eq \[N·s/m\].
    pub drag: Real,
    /// Momentum relaxation time m / (6π η r_eq) \[s\].
    pub relaxation_time: Real,
    /// Apparent weight (ρ_o − ρ_f) V g \[N\] (−z).
    pub weight: Vec3,
    /// Half the window length \[m\] (`None`: the whole vessel).
    pub half_window: Option<Real>,
    /// Rapier's step h = `rapier_every` · dt \[s\].
    pub rapier_dt: Real,
    /// A mesh anatomy's own wall (smooth or facets, as the robot meets it): with it the bodies
    /// meet the wall through its wall query (a velocity constraint and the lumen check; no
    /// rapier wall collider), rapier handles body–body contact only. `None`: the swept tube
    /// of `wall` in rapier (the analytic cylinder, test walls).
    pub mesh_wall: Option<Arc<Anatomy>>,
}

/// Distance from a mesh wall within which a body's centre is also checked against the exact
/// facets \[m\]: above the smooth wall's error ½κh² on the meshes this is used with
/// (h ≤ 0.4 mm, κ ≤ 1/0.6 mm: at most 0.13 mm; `docs/meshes.md`).
pub(crate) const EXACT_CHECK: Real = 0.2e-3;

impl ObstacleModel {
    /// Compiles the `[obstacles]` section against the robot, fluid and anatomy of `spec`;
    /// `None` when there are no obstacles.
    pub fn compile(spec: &Spec, anatomy: &Anatomy) -> Result<Option<Self>, SpecError> {
        let o = &spec.obstacles;
        o.validate()?;
        if !o.enabled() {
            return Ok(None);
        }
        let wall = ObstacleWall::of_anatomy(anatomy, o.tube_sides);
        let mut m = Self::compile_with_wall(spec, wall, anatomy.nominal_radius())?;
        if matches!(anatomy, Anatomy::Mesh { .. }) {
            // The bodies use far samples only as the proof that they cannot touch the wall
            // (`world::wall_constraint`, `fit_inside`): no refresh for the far-field estimate.
            let mut wall = anatomy.clone();
            wall.set_far_tolerance(Real::INFINITY);
            // They need the wall's value within their contact reach (≪ the robot's) and
            // [`EXACT_CHECK`]: half the robot's band keeps the field there and thins the
            // supports' boxes.
            let band = match &wall {
                Anatomy::Mesh { mesh, .. } => mesh.smooth().map(|s| s.band()),
                Anatomy::Cylinder { .. } => None,
            };
            if let Some(band) = band {
                wall.narrow_smooth((0.5 * band).max(EXACT_CHECK));
            }
            m.mesh_wall = Some(Arc::new(wall));
        }
        Ok(Some(m))
    }

    /// Like [`ObstacleModel::compile`] for a given wall (a mesh anatomy's, or a test tube)
    /// of nominal lumen radius `nominal_radius` \[m\], even when the spec has no obstacles
    /// (the count is then 0).
    pub fn compile_with_wall(
        spec: &Spec,
        wall: ObstacleWall,
        nominal_radius: Real,
    ) -> Result<Self, SpecError> {
        let o = &spec.obstacles;
        o.validate()?;
        let geometry = ObstacleGeometry::new(o);
        let total = wall.total_length();
        let window = if o.window > 0.0 && o.window < total {
            o.window
        } else {
            total
        };
        let half_window = (o.window > 0.0 && o.window < total).then_some(0.5 * o.window);
        let count = if o.volume_fraction > 0.0 {
            let r = nominal_radius;
            let n = (o.volume_fraction * PI * r * r * window / geometry.volume).round();
            if n > MAX_OBSTACLES as Real {
                return Err(SpecError::invalid(
                    "obstacles.volume_fraction",
                    o.volume_fraction,
                    &format!(
                        "gives {n:.3e} bodies in a {window} m window; at most {} are simulated \
                         (shorten obstacles.window or raise obstacles.scale)",
                        MAX_OBSTACLES
                    ),
                ));
            }
            (n as usize).max(1)
        } else {
            o.count as usize
        };
        let r_eq = geometry.equivalent_radius;
        let max_r = nominal_radius * wall.inscribed;
        if geometry.bounding_radius() >= 0.5 * max_r {
            return Err(SpecError::invalid(
                "obstacles.scale",
                o.scale,
                &format!(
                    "an obstacle of bounding radius {} m does not fit the lumen (radius {} m)",
                    geometry.bounding_radius(),
                    max_r
                ),
            ));
        }
        let mesh = &wall.mesh;
        let wall_shape = SharedShape::trimesh(
            mesh.vertices.iter().map(to_parry).collect(),
            mesh.triangles.clone(),
        )
        .map_err(|e| SpecError::invalid("anatomy", "tube mesh", &format!("rapier: {e:?}")))?;
        let mass = o.density * geometry.volume;
        let drag = 6.0 * PI * spec.fluid.viscosity * r_eq;
        let weight = if spec.forces.weight {
            crate::forces::apparent_weight(
                geometry.volume,
                o.density,
                spec.fluid.density,
                spec.environment.gravity,
                &Vec3::from(spec.gravity_direction()),
            )
        } else {
            Vec3::zeros()
        };
        let r = &spec.robot;
        let mut law =
            ObstacleContactLaw::new(r.young, r.poisson, r.radius, o.young, o.poisson, r_eq);
        if !spec.forces.contact {
            law.stiffness = 0.0;
        }
        Ok(Self {
            spec: o.clone(),
            geometry,
            wall,
            wall_shape,
            count,
            law,
            mass,
            drag,
            relaxation_time: mass / drag,
            weight,
            half_window,
            rapier_dt: o.rapier_every as Real * spec.integrator.dt,
            mesh_wall: None,
        })
    }
}

/// Shared handle.
pub type ObstacleModelRef = Arc<ObstacleModel>;
