//! Navigation in mesh anatomies: the autopilot on every shipped mesh (issue 6) and from the
//! inlet to each outlet of two real meshes (issue 3).

use std::path::Path;
use std::sync::Arc;

use endonav::math::Vec3;
use endonav::{Model, Simulation};

use crate::common::{shared_mesh, spec};
use crate::controllers::autopilot_rate;

fn mesh_layer(file: &Path, units: &str) -> String {
    format!(
        "[anatomy]\nkind = \"mesh\"\nfile = {:?}\nunits = \"{units}\"\n",
        file.display().to_string()
    )
}

/// ≥ 95 % of 100 seeded episodes with random starts and targets reach the target on each
/// shipped anatomy, and the largest contact force stays below 1e-5 N (a third of W_a).
#[test]
fn autopilot_reaches_random_targets_on_every_shipped_mesh() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes");
    for name in ["cylinder", "bifurcation", "curved", "stenosis"] {
        let layer = mesh_layer(&root.join(format!("{name}.stl")), "m");
        let (rate, force, time) = autopilot_rate(&layer, 100);
        eprintln!("{name}: success {rate}, max contact force {force} N, mean time {time} s");
        assert!(rate >= 0.95, "{name}: success rate {rate}");
        assert!(force < 1e-5, "{name}: max contact force {force}");
    }
}

/// From the inlet (2 % along the inlet branch) to 90 % along every outlet branch, on the
/// aneurysm study's bifurcation and on the VMTK aorta (both in mm).
#[test]
fn autopilot_goes_from_the_inlet_to_each_outlet_of_real_meshes() {
    for file in [
        "vmtk4aneurysms/aneurysm_model_healthy_vasculature.stl",
        "vmtk-test-data/aorta-surface-open-ends.stl",
    ] {
        let Some(path) = shared_mesh(file) else {
            continue;
        };
        let base = format!(
            "{}[task]\nstart = \"auto\"\ntarget = \"auto\"\nduration = 5.0\n[controller]\nkind = \"autopilot\"\n",
            mesh_layer(&path, "mm")
        );
        let model = Model::compile(&spec(&base)).unwrap();
        let graph = model.anatomy().centerline();
        let leaves: Vec<Vec3> = graph
            .branches
            .iter()
            .filter(|b| b.children.is_empty())
            .map(|b| b.at(0.9 * b.length()).0)
            .collect();
        assert!(leaves.len() >= 2, "{file}: {} outlets", leaves.len());
        for t in leaves {
            let target = format!("[task]\ntarget = [{}, {}, {}]\n", t.x, t.y, t.z);
            let s =
                endonav::Spec::from_toml_layers(&[("base", &base), ("target", &target)]).unwrap();
            let model = Arc::new(Model::compile(&s).unwrap());
            let mut sim = Simulation::from_model(model.clone());
            let mut c = endonav::control::build(&s.controller, &model).unwrap();
            endonav::run::run_episode(&mut sim, c.as_mut(), 0, &mut ()).unwrap();
            assert!(sim.data().terminated, "{file}: target {t:?} not reached");
        }
    }
}
