//! The one force evaluation: every RK4 stage, every breakdown and `Simulation::forward` call
//! [`evaluate`].

use crate::forces::{ContactState, ForceBreakdown, ForceLaws, Law, NearObstacle};
use crate::geometry::WallSample;
use crate::math::{Real, Vec3};

/// What the laws read at one instant: the robot's state, the action, and the environment
/// sampled at the robot (by reference: a sample is built at every RK4 stage).
#[derive(Clone, Copy, Debug)]
pub struct Sample<'a> {
    /// Robot centre \[m\].
    pub position: &'a Vec3,
    /// Robot velocity \[m/s\].
    pub velocity: &'a Vec3,
    /// The applied gradient ∇B \[T/m\] (levitation added, saturated).
    pub gradient: &'a Vec3,
    /// Fluid velocity u at the robot \[m/s\].
    pub fluid_velocity: &'a Vec3,
    /// The nearest wall.
    pub wall: &'a WallSample,
    /// Local lumen radius R(p) \[m\]: read only by the local drag wall factor
    /// ([`crate::forces::Drag::is_local`]; anything else may pass NaN).
    pub lumen_radius: Real,
    /// The wall contact's hysteresis memory.
    pub contact: &'a ContactState,
    /// The obstacles near the robot this step (empty without obstacles).
    pub obstacles: &'a [NearObstacle],
    /// Time since the step's start, for the obstacles' frozen motion \[s\].
    pub obstacle_dt: Real,
}

/// Every law of [`Law::ALL`] at `s`, and their sum.
///
/// ```
/// use endonav::forces::{Law, Sample, evaluate};
/// use endonav::{Model, Spec};
/// use endonav::geometry::WallSample;
/// use endonav::math::Vec3;
/// let model = Model::compile(&Spec::default()).unwrap();
/// let laws = model.laws();
/// // At rest in still fluid, 1 mm from the wall, no gradient: weight and the far
/// // electrostatic pull only.
/// let zero = Vec3::zeros();
/// let s = Sample {
///     position: &Vec3::new(0.1, 0.0, 0.0015),
///     velocity: &zero,
///     gradient: &zero,
///     fluid_velocity: &zero,
///     wall: &WallSample { distance: 1e-3, normal: Vec3::z(), closest: zero, far: false },
///     lumen_radius: f64::NAN,
///     contact: &Default::default(),
///     obstacles: &[],
///     obstacle_dt: 0.0,
/// };
/// let f = evaluate(laws, &s);
/// assert_eq!(f[Law::Weight], laws.weight);
/// assert_eq!(f[Law::Contact], Vec3::zeros());
/// assert_eq!(f.total, f.sum());
/// ```
#[inline(always)]
pub fn evaluate(laws: &ForceLaws, s: &Sample) -> ForceBreakdown {
    let gap = s.wall.gap(laws.robot.radius);
    let law = |i: usize| laws.force(Law::ALL[i], s, gap);
    // One entry per law of `Law::ALL` (the array's length is `Law::COUNT`).
    let parts = [law(0), law(1), law(2), law(3), law(4), law(5)];
    let mut f = ForceBreakdown {
        parts,
        total: Vec3::zeros(),
        fluid_velocity: *s.fluid_velocity,
        gap,
        normal: s.wall.normal,
    };
    f.total = f.sum();
    f
}

/// The total force at `s` \[N\] with the laws fixed through the step already summed in
/// `fixed` ([`ForceLaws::fixed_sum`]): what an RK4 stage needs, without the breakdown.
///
/// Bit for bit `evaluate(laws, s).sum_after(fixed)` (a test holds it): every other law of
/// [`Law::ALL`] in order, through the same [`ForceLaws::force`], where the laws that are zero
/// off the wall or without bodies near are skipped rather than added as zeros (adding +0 to
/// a sum that holds the weight's +0 components changes no bit).
#[inline(always)]
pub fn stage_total(laws: &ForceLaws, s: &Sample, fixed: &Vec3) -> Vec3 {
    let gap = s.wall.gap(laws.robot.radius);
    let mut f = fixed + laws.force(Law::Drag, s, gap) + laws.force(Law::Electrostatic, s, gap);
    if gap < 0.0 {
        f += laws.force(Law::Contact, s, gap);
    }
    if !s.obstacles.is_empty() {
        f += laws.force(Law::Obstacle, s, gap);
    }
    f
}
