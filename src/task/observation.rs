//! What a controller sees at the start of a step, and the same as the documented vector that
//! policies, the Python environment and the offline-RL export use (`docs/datasets.md`).

use crate::geometry::Anatomy;
use crate::math::{Real, Vec3};

/// What a controller sees at the start of a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Observation {
    /// Simulation time \[s\].
    pub t: Real,
    /// Step index of the next step (0 after reset).
    pub step: u64,
    /// Robot centre \[m\].
    pub position: Vec3,
    /// Robot velocity \[m/s\].
    pub velocity: Vec3,
    /// Fluid velocity at the robot \[m/s\].
    pub fluid_velocity: Vec3,
    /// The gradient applied through the step that led here \[T/m\] (zero after reset).
    pub gradient: Vec3,
    /// The target point \[m\].
    pub target: Vec3,
    /// Distance from the centre to the target \[m\].
    pub d_target: Real,
    /// Gap δ between the robot's surface and the nearest wall \[m\] (negative: indentation).
    pub gap: Real,
    /// Unit wall normal at the nearest wall point, into the lumen \[-\].
    pub wall_normal: Vec3,
    /// Magnitude of the contact force \[N\].
    pub contact_force: Real,
}

/// Length of the observation vector.
pub const OBS_DIM: usize = 20;

/// The observation vector's components, in order, with their units.
///
/// 0–10 are the paper's 11 state features, exactly the first 11 columns of the `dataset.csv`
/// row that ends in this state (`t, x, y, z, v_x, v_y, v_z, v_fluid, grad_bx, grad_by,
/// grad_bz`; the gradient is the one applied through the step that led here, i.e. the previous
/// action). 11–19 are derived from the state and the anatomy: the vector and distance to the
/// target, the local centerline tangent (flow direction), the local lumen radius, the gap.
pub const OBSERVATION_NAMES: [&str; OBS_DIM] = [
    "t_s",
    "x_m",
    "y_m",
    "z_m",
    "v_x_m_per_s",
    "v_y_m_per_s",
    "v_z_m_per_s",
    "v_fluid_m_per_s",
    "prev_grad_bx_t_per_m",
    "prev_grad_by_t_per_m",
    "prev_grad_bz_t_per_m",
    "target_dx_m",
    "target_dy_m",
    "target_dz_m",
    "d_target_m",
    "tangent_x",
    "tangent_y",
    "tangent_z",
    "lumen_radius_m",
    "wall_gap_m",
];

/// A characteristic scale of each observation component, in its unit (`docs/python.md`):
/// dividing the vector by it gives values of order one on the paper's task. The Python
/// package's `OBSERVATION_SCALE`, its `normalize` option and the datasets' metadata use these.
///
/// Each is a default of the spec (the paper's Table I and Section IV), fixed here so that one
/// set of scales serves every spec:
/// - time: the default episode, `task.duration` = 5 s;
/// - x, and the target's x offset and distance: the tube length, `anatomy.length` = 0.5 m;
/// - y, z, their target offsets and the lumen radius: the vessel radius, `anatomy.diameter`/2
///   = 1.5 mm;
/// - velocities and the fluid speed: the mean blood speed, `flow.v_mean` = 0.1 m/s (also the
///   autopilot's cruising speed);
/// - the applied gradient: the coil limit, `actuation.max_gradient` = 1 T/m (the action's
///   bound);
/// - the centerline tangent: 1 (a unit vector);
/// - the wall gap: the robot radius, `robot.radius` = 250 µm (the range of the near-wall laws).
pub const OBSERVATION_SCALE: [Real; OBS_DIM] = [
    5.0, 0.5, 1.5e-3, 1.5e-3, 0.1, 0.1, 0.1, 0.1, 1.0, 1.0, 1.0, 0.5, 1.5e-3, 1.5e-3, 0.5, 1.0,
    1.0, 1.0, 1.5e-3, 250e-6,
];

impl Observation {
    /// The observation vector ([`OBSERVATION_NAMES`]) in `anatomy`: the gap is the one the
    /// step computed; tangent and lumen radius are those of the nearest centerline point
    /// (the anatomy's [`crate::geometry::centerline::CenterlineIndex`]). Off the centerline
    /// graph (no branch) the tangent is 0 and the radius the anatomy's nominal one.
    pub fn vector(&self, anatomy: &Anatomy) -> [Real; OBS_DIM] {
        let (p, v, g) = (&self.position, &self.velocity, &self.gradient);
        let to_target = self.target - p;
        let (tangent, radius) = match anatomy.centerline_index().project(p) {
            Some(c) => (c.tangent, c.radius),
            None => (Vec3::zeros(), anatomy.nominal_radius()),
        };
        [
            self.t,
            p.x,
            p.y,
            p.z,
            v.x,
            v.y,
            v.z,
            self.fluid_velocity.norm(),
            g.x,
            g.y,
            g.z,
            to_target.x,
            to_target.y,
            to_target.z,
            to_target.norm(),
            tangent.x,
            tangent.y,
            tangent.z,
            radius,
            self.gap,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Wall, WallCache};
    use crate::spec::AnatomySpec;

    #[test]
    fn the_scales_are_the_spec_defaults_they_cite() {
        // The expected numbers are the spec's defaults (Table I, Section IV), read from the
        // spec, not copied: a changed default must change the documented scale with it.
        let s = crate::spec::Spec::default();
        let (len, r) = (s.anatomy.length, s.anatomy.diameter / 2.0);
        let v = s.flow.v_mean;
        let g = s.actuation.max_gradient;
        let want = [
            s.task.duration,
            len,
            r,
            r,
            v,
            v,
            v,
            v,
            g,
            g,
            g,
            len,
            r,
            r,
            len,
            1.0,
            1.0,
            1.0,
            r,
            s.robot.radius,
        ];
        assert_eq!(OBSERVATION_SCALE, want);
    }

    #[test]
    fn derived_features_in_the_default_tube() {
        // Default tube (geometry/spec.rs): D = 3 mm along +x, axis at z = 1.5 mm. At
        // z = 1 mm the wall is R − 0.5 mm = 1 mm away, so the gap is 1 mm − the robot radius.
        let anatomy = Anatomy::compile(&AnatomySpec::default()).unwrap();
        let p = Vec3::new(0.1, 0.0, 1.0e-3);
        let r = 250e-6;
        let obs = Observation {
            t: 0.5,
            position: p,
            target: Vec3::new(0.45, 0.0, 1.5e-3),
            gap: anatomy.query(&p, &mut WallCache::default()).gap(r),
            ..Observation::default()
        };
        let o = obs.vector(&anatomy);
        assert_eq!(o[0], 0.5);
        assert!((o[11] - 0.35).abs() < 1e-15 && (o[13] - 0.5e-3).abs() < 1e-15);
        assert!((o[15] - 1.0).abs() < 1e-15, "tangent along +x");
        assert!((o[18] - 1.5e-3).abs() < 1e-15, "lumen radius D/2");
        let expected_gap = 1.5e-3 - 0.5e-3 - r;
        assert!(
            (o[19] - expected_gap).abs() < 1e-12,
            "{} vs {expected_gap}",
            o[19]
        );
    }
}
