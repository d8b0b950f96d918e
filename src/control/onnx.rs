//! `onnx`: a policy exported to ONNX (e.g. trained offline on our datasets), run by tract.
//!
//! The policy sees exactly the observation vector of the `.npz` export and the Python
//! environment ([`crate::task::Observation::vector`], `docs/python.md`), as a float32 tensor of
//! shape `[1, OBS_DIM]`, and returns the commanded gradient (∇B_x, ∇B_y, ∇B_z) \[T/m\] as its
//! first output, of 3 values (shape `[1, 3]` or `[3]`). The simulator then adds the levitation
//! gradient (if on) and saturates at the coil limit, as for every controller.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use tract_onnx::prelude::*;

use crate::actuation::Action;
use crate::control::Controller;
use crate::error::SpecError;
use crate::math::Vec3;
use crate::model::Model;
use crate::task::{OBS_DIM, Observation};

type Plan = TypedRunnableModel<TypedModel>;

/// An ONNX policy.
pub struct OnnxPolicy {
    plan: Plan,
    model: Arc<Model>,
    path: PathBuf,
    input: Vec<f32>,
}

impl std::fmt::Debug for OnnxPolicy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OnnxPolicy")
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

impl OnnxPolicy {
    /// Loads and optimizes the policy in `path` for `model` (input fixed to `[1, OBS_DIM]` f32).
    /// Checks once that it maps such an input to 3 finite outputs. Keeps a copy of `model`;
    /// [`OnnxPolicy::load_shared`] shares one instead.
    pub fn load(path: &Path, model: &Model) -> Result<Self, SpecError> {
        Self::load_shared(path, Arc::new(model.clone()))
    }

    /// [`OnnxPolicy::load`] sharing `model` (no copy of its mesh and flow tables).
    pub fn load_shared(path: &Path, model: Arc<Model>) -> Result<Self, SpecError> {
        let bad = |m: String| SpecError::invalid("controller.policy", path.display(), &m);
        let plan = tract_onnx::onnx()
            .model_for_path(path)
            .and_then(|m| m.with_input_fact(0, f32::fact([1, OBS_DIM]).into()))
            .and_then(|m| m.into_optimized())
            .and_then(|m| m.into_runnable())
            .map_err(|e| bad(format!("not a usable ONNX policy: {e:#}")))?;
        let p = Self {
            plan,
            model,
            path: path.to_path_buf(),
            input: vec![0.0; OBS_DIM],
        };
        let probe = p.eval().map_err(bad)?;
        if probe.iter().any(|v| !v.is_finite()) {
            return Err(bad(format!(
                "the output for a zero observation is not finite: {probe:?}"
            )));
        }
        Ok(p)
    }

    /// Runs the network on `self.input`.
    fn eval(&self) -> Result<[f64; 3], String> {
        let x = tract_ndarray::Array2::from_shape_vec((1, OBS_DIM), self.input.clone())
            .map_err(|e| e.to_string())?;
        let out = self
            .plan
            .run(tvec!(Tensor::from(x).into()))
            .map_err(|e| format!("evaluation failed: {e:#}"))?;
        let first = out.first().ok_or("the policy has no output")?;
        let view = first
            .to_array_view::<f32>()
            .map_err(|e| format!("the first output is not float32: {e:#}"))?;
        let v: Vec<f32> = view.iter().copied().collect();
        if v.len() != 3 {
            return Err(format!(
                "the first output has {} values (shape {:?}); a policy returns 3 gradients [T/m]",
                v.len(),
                first.shape()
            ));
        }
        Ok([v[0] as f64, v[1] as f64, v[2] as f64])
    }

    /// The observation vector the policy sees for `obs` (as the environment computes it).
    pub fn features(&self, obs: &Observation) -> [f64; OBS_DIM] {
        obs.vector(self.model.anatomy())
    }
}

impl Controller for OnnxPolicy {
    fn act(&mut self, obs: &Observation) -> Action {
        let f = self.features(obs);
        for (dst, src) in self.input.iter_mut().zip(f) {
            *dst = src as f32;
        }
        // `load` checked the shapes; a failure here (e.g. a NaN from an op) holds no gradient,
        // and the NaN case is refused by the simulator's finite-action check.
        let g = match self.eval() {
            Ok(g) => Vec3::new(g[0], g[1], g[2]),
            Err(_) => Vec3::repeat(f64::NAN),
        };
        Action::Commanded(g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::Spec;

    #[test]
    fn a_missing_file_names_the_key_and_the_path() {
        let m = Model::compile(&Spec::default()).unwrap();
        let e = OnnxPolicy::load(Path::new("/nonexistent/policy.onnx"), &m).unwrap_err();
        let s = e.to_string();
        assert!(
            s.contains("controller.policy") && s.contains("/nonexistent/policy.onnx"),
            "{s}"
        );
    }

    #[test]
    fn kind_onnx_without_a_policy_is_refused_by_validation() {
        let spec = Spec::from_toml_layers(&[("test", "[controller]\nkind = \"onnx\"\n")]);
        let e = spec.map(|_| ()).unwrap_err().to_string();
        assert!(e.contains("controller.policy"), "{e}");
    }
}
