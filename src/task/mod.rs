//! The navigation task on top of the physics (paper Section V): where an episode starts and
//! where its target is, what each step earns (eq. 26), when the episode ends, the scenario
//! presets of Fig. 2, and what a controller observes.
//!
//! - [`Task`]: compiled from `[task]` and `[reward]`; [`Task::judge`] turns a step's
//!   [`Transition`] into its [`Judgement`] (reward, terminated, truncated, exited);
//! - [`reward`]: eq. 26;
//! - start and target points: fixed, the anatomy's defaults, or drawn from the seed
//!   ([`random_point`]);
//! - [`SCENARIOS`]: the five presets of Fig. 2 as spec layers;
//! - [`Observation`]: what a controller sees, and [`Observation::vector`], the documented
//!   vector ([`OBSERVATION_NAMES`]).

mod episode;
mod observation;
mod points;
mod presets;
mod reward;

pub use episode::{CONTROL_DT_TOLERANCE, Judgement, Task, Transition, decision_steps};
pub use observation::{OBS_DIM, OBSERVATION_NAMES, Observation};
pub use points::{PointChoice, Stream, along_inlet, along_longest_path, random_draw, random_point};
pub use presets::{SCENARIOS, Scenario};

pub use observation::OBSERVATION_SCALE;
pub use reward::reward;
