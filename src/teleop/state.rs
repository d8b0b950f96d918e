//! The panel's logic as a plain state machine: keys → gradient, sliders, toggles, requests.
//!
//! No window is needed: the GUI feeds it the held keys once per frame and the button clicks,
//! tests do the same directly. What it produces is read by the simulation thread
//! ([`TeleopState::controls`]) and a queue of one-off [`Request`]s.

use std::path::PathBuf;

use crate::math::{Real, Vec3};
use crate::model::Model;

/// Default sensitivity: the gradient change per frame a held key applies \[T/m\].
pub const DEFAULT_SENSITIVITY: Real = 0.005;

/// Slowest and fastest real-time factor the panel offers \[-\].
pub const RTF_RANGE: (Real, Real) = (0.01, 20.0);

/// The six gradient keys of Section V-B: ←/→ (∇B_x), ↑/↓ (∇B_y), W/S (∇B_z).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HeldKeys {
    /// ← held: ∇B_x decreases.
    pub left: bool,
    /// → held: ∇B_x increases.
    pub right: bool,
    /// ↑ held: ∇B_y increases.
    pub up: bool,
    /// ↓ held: ∇B_y decreases.
    pub down: bool,
    /// W held: ∇B_z increases.
    pub w: bool,
    /// S held: ∇B_z decreases.
    pub s: bool,
}

impl HeldKeys {
    /// Only → held.
    pub const RIGHT: Self = Self {
        left: false,
        right: true,
        up: false,
        down: false,
        w: false,
        s: false,
    };

    /// The direction (−1, 0 or +1 per axis) the held keys push the gradient.
    pub fn direction(&self) -> Vec3 {
        let axis = |plus: bool, minus: bool| (plus as i8 - minus as i8) as Real;
        Vec3::new(
            axis(self.right, self.left),
            axis(self.up, self.down),
            axis(self.w, self.s),
        )
    }
}

/// A one-off action for the simulation thread, in the order the user asked for them.
#[derive(Clone, Debug, PartialEq)]
pub enum Request {
    /// Start a new episode at the spec's start (the record is cleared).
    Reset,
    /// Switch the model's levitation gradient on or off (the episode goes on).
    Levitation(bool),
    /// Write the current episode as a run folder (`dataset.csv`, `summary.json`, `spec.toml`).
    Export(PathBuf),
}

/// What the simulation thread reads continuously.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controls {
    /// The commanded gradient \[T/m\] (the model adds levitation and saturates).
    pub command: Vec3,
    /// Stepping is suspended.
    pub paused: bool,
    /// Simulated seconds per wall-clock second \[-\].
    pub real_time_factor: Real,
}

/// The panel's state (component C's gradient, component D's utilities, export).
#[derive(Clone, Debug, PartialEq)]
pub struct TeleopState {
    /// Gradient change per frame while a key is held \[T/m\].
    pub sensitivity: Real,
    /// Limit of each commanded component, |∇B_i| ≤ magnitude \[T/m\] (≤ the coil limit).
    pub magnitude: Real,
    /// The commanded gradient (∇B_x, ∇B_y, ∇B_z) \[T/m\].
    pub gradient: Vec3,
    /// The levitation toggle (adds the ∇B_z that cancels the apparent weight).
    pub levitation: bool,
    /// Stepping is suspended.
    pub paused: bool,
    /// Simulated seconds per wall-clock second \[-\].
    pub real_time_factor: Real,
    /// The coil limit of the model \[T/m\]: the magnitude slider's upper end.
    pub max_gradient: Real,
    /// Where "Export" writes run folders; each export gets a new numbered sub-folder.
    pub out_dir: PathBuf,
    /// Exports asked for so far.
    pub exports: u32,
    requests: Vec<Request>,
}

impl TeleopState {
    /// The initial state for `model`: zero gradient, levitation as in the spec, real time.
    pub fn new(model: &Model, out_dir: PathBuf) -> Self {
        Self {
            sensitivity: DEFAULT_SENSITIVITY,
            magnitude: model.coils().max_gradient,
            gradient: Vec3::zeros(),
            levitation: model.spec().actuation.levitation,
            paused: false,
            real_time_factor: 1.0,
            max_gradient: model.coils().max_gradient,
            out_dir,
            exports: 0,
            requests: Vec::new(),
        }
    }

    /// One display frame with `keys` held: each held axis moves by the sensitivity, clamped to
    /// ±magnitude. A released key leaves its component where it is (Space zeroes them).
    pub fn frame(&mut self, keys: HeldKeys) {
        let step = keys.direction() * self.sensitivity;
        let m = self.magnitude;
        self.gradient = (self.gradient + step).map(|g| g.clamp(-m, m));
    }

    /// Sets every commanded component to zero.
    pub fn zero(&mut self) {
        self.gradient = Vec3::zeros();
    }

    /// The sensitivity slider \[T/m per frame\] (clamped to 0 ..= magnitude).
    pub fn set_sensitivity(&mut self, v: Real) {
        if v.is_finite() {
            self.sensitivity = v.clamp(0.0, self.magnitude.max(0.0));
        }
    }

    /// The magnitude slider \[T/m\] (clamped to 0 ..= coil limit); the gradient is re-clamped.
    pub fn set_magnitude(&mut self, v: Real) {
        if v.is_finite() {
            self.magnitude = v.clamp(0.0, self.max_gradient);
            let m = self.magnitude;
            self.gradient = self.gradient.map(|g| g.clamp(-m, m));
            self.sensitivity = self.sensitivity.min(m);
        }
    }

    /// The real-time factor slider (clamped to [`RTF_RANGE`]).
    pub fn set_real_time_factor(&mut self, v: Real) {
        if v.is_finite() {
            self.real_time_factor = v.clamp(RTF_RANGE.0, RTF_RANGE.1);
        }
    }

    /// The levitation toggle.
    pub fn toggle_levitation(&mut self) {
        self.levitation = !self.levitation;
        self.requests.push(Request::Levitation(self.levitation));
    }

    /// Pause / resume.
    pub fn toggle_pause(&mut self) {
        self.paused = !self.paused;
    }

    /// Reset: a new episode from the start; the commanded gradient returns to zero.
    pub fn reset(&mut self) {
        self.gradient = Vec3::zeros();
        self.requests.push(Request::Reset);
    }

    /// Export: asks for the current episode in a new folder `out_dir/teleop-NNN`; returns it.
    pub fn export(&mut self) -> PathBuf {
        self.exports += 1;
        let dir = self.out_dir.join(format!("teleop-{:03}", self.exports));
        self.requests.push(Request::Export(dir.clone()));
        dir
    }

    /// What the simulation thread should use now.
    pub fn controls(&self) -> Controls {
        Controls {
            command: self.gradient,
            paused: self.paused,
            real_time_factor: self.real_time_factor,
        }
    }

    /// The requests made since the last call, oldest first.
    pub fn take_requests(&mut self) -> Vec<Request> {
        std::mem::take(&mut self.requests)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::Spec;

    fn state() -> TeleopState {
        let model = Model::compile(&Spec::default()).unwrap();
        TeleopState::new(&model, PathBuf::from("out"))
    }

    #[test]
    fn opposite_keys_cancel() {
        // ← and → together: direction 0 by construction.
        let mut s = state();
        s.frame(HeldKeys {
            left: true,
            right: true,
            ..HeldKeys::default()
        });
        assert_eq!(s.gradient, Vec3::zeros());
    }

    #[test]
    fn magnitude_slider_reclamps_the_gradient() {
        // 0.3 T/m held, then the limit lowered to 0.1 T/m: the command must obey it.
        let mut s = state();
        s.gradient = Vec3::new(0.3, -0.3, 0.05);
        s.set_magnitude(0.1);
        assert_eq!(s.gradient, Vec3::new(0.1, -0.1, 0.05));
        // The slider cannot exceed the coil limit (Table/Section IV: 1 T/m).
        s.set_magnitude(5.0);
        assert_eq!(s.magnitude, 1.0);
    }

    #[test]
    fn export_numbers_folders() {
        let mut s = state();
        assert_eq!(s.export(), PathBuf::from("out/teleop-001"));
        assert_eq!(s.export(), PathBuf::from("out/teleop-002"));
        assert_eq!(s.take_requests().len(), 2);
        assert!(s.take_requests().is_empty());
    }
}
