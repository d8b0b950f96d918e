//! The controller a `[controller]` spec describes.

use std::sync::Arc;

use crate::control::{
    Autopilot, AutopilotParams, Controller, Noisy, RandomGradients, Replay, Scripted,
};
use crate::error::SpecError;
use crate::model::Model;
use crate::spec::{ControllerKind, ControllerSpec};

/// The controller `spec` describes, for the compiled (shared) `model`: what `endonav run`,
/// batches and the tests use; an ONNX policy keeps the handle (no copy of the mesh and flow
/// tables per episode).
pub fn build(spec: &ControllerSpec, model: &Arc<Model>) -> Result<Box<dyn Controller>, SpecError> {
    let params = AutopilotParams {
        speed: spec.speed,
        lookahead: spec.lookahead,
        approach_gain: spec.approach_gain,
        time_constant: spec.time_constant,
    };
    Ok(match spec.kind {
        ControllerKind::Scripted => Box::new(Scripted::from_spec(spec)),
        ControllerKind::Autopilot => Box::new(Autopilot::new(model, params)),
        ControllerKind::Noisy => Box::new(Noisy::new(
            Autopilot::new(model, params),
            spec.noise,
            spec.noise_std,
            spec.noise_theta,
            model.dt(),
        )),
        ControllerKind::Random => Box::new(RandomGradients::new(spec.random_max, spec.random_hold)),
        ControllerKind::Replay => {
            let path = spec.replay.as_deref().ok_or_else(|| {
                SpecError::invalid("controller.replay", "(missing)", "needs a dataset.csv")
            })?;
            Box::new(Replay::from_csv(path)?)
        }
        ControllerKind::Onnx => {
            let path = spec.policy.as_deref().ok_or_else(|| {
                SpecError::invalid("controller.policy", "(missing)", "needs a .onnx file")
            })?;
            onnx_policy(path, model)?
        }
    })
}

#[cfg(feature = "onnx")]
fn onnx_policy(
    path: &std::path::Path,
    model: &Arc<Model>,
) -> Result<Box<dyn Controller>, SpecError> {
    Ok(Box::new(crate::control::OnnxPolicy::load_shared(
        path,
        model.clone(),
    )?))
}

#[cfg(not(feature = "onnx"))]
fn onnx_policy(
    path: &std::path::Path,
    _model: &Arc<Model>,
) -> Result<Box<dyn Controller>, SpecError> {
    Err(SpecError::invalid(
        "controller.kind",
        "onnx",
        &format!(
            "this endonav was built without the `onnx` feature; cannot run {}",
            path.display()
        ),
    ))
}
