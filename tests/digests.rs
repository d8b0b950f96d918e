//! The paper's model stays exactly reproducible: with the default spec, a 2 s run of each of
//! the five presets (seed 0) writes the very `dataset.csv` the first wave wrote.
//!
//! The digests were recorded with `endonav run --scenario NAME --duration 2 --seed 0` at
//! commit b0d0dc0 (the start of the "one force evaluation, one run pipeline" rework), before
//! any of its changes: a refactor that changes one bit of a preset's trajectory fails here.

use endonav::run::{RunOptions, write_run};
use endonav::task::Scenario;
use endonav::{Model, Spec};
use sha2::{Digest, Sha256};

/// (preset, sha256 of its 2 s `dataset.csv`) at b0d0dc0.
const DIGESTS: [(&str, &str); 5] = [
    (
        "passive",
        "3013c24874317ae6d912fa5c1d38b05f1210a64fd88627dcd896cbca69ec2bdf",
    ),
    (
        "upstream",
        "fe0293da7ba33b34a6cf7fff82caf2f405260a27ed55bdc870582419b8cc8d30",
    ),
    (
        "levitation",
        "2621716c8b3cfba201583ccdf6b2b93aa27273c33cb2ab678552636b98420eb1",
    ),
    (
        "lateral",
        "87869086fb3a3e9b2dfa7c37a0d24db9ddd7d88c2e9721046b5ba056e23acd73",
    ),
    (
        "multiaxial",
        "d5e9b30518bc56e14608c11b40106b8411d2cc82db4bfe66c364eba5c2cb51e5",
    ),
];

#[test]
fn the_five_presets_write_the_first_waves_datasets_byte_for_byte() {
    let dir = crate::common::tempdir();
    for (name, digest) in DIGESTS {
        let preset = Scenario::find(name).expect("a preset");
        let spec = Spec::from_toml_layers(&[
            (&format!("scenario {name}"), preset.toml),
            ("--duration 2", "[task]\nduration = 2.0\n"),
        ])
        .unwrap();
        let model = std::sync::Arc::new(Model::compile(&spec).unwrap());
        let mut controller = endonav::control::build(&spec.controller, &model).unwrap();
        let out = dir.path().join(name);
        let opts = RunOptions {
            scenario: Some(name.to_string()),
            seed: 0,
            extended: false,
            ..RunOptions::default()
        };
        write_run(model, controller.as_mut(), &opts, &out, &mut ()).unwrap();
        let bytes = std::fs::read(out.join("dataset.csv")).unwrap();
        let got = format!("{:x}", Sha256::digest(&bytes));
        assert_eq!(
            got,
            digest,
            "{name}: dataset.csv changed ({} bytes)",
            bytes.len()
        );
    }
}
