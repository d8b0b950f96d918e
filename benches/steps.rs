//! Steps/s of the core simulator per scenario, without and with `dataset.csv` being written.
//!
//! `cargo bench --bench steps`; the figures are also printed by `endonav bench`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use endonav::control::Controller;
use endonav::run::{DatasetWriter, Observer};
use endonav::task::SCENARIOS;
use endonav::{Simulation, Spec};

const STEPS: u64 = 20_000;

fn run(sim: &mut Simulation, c: &mut dyn Controller, sink: &mut dyn Observer) {
    let mut obs = sim.reset(0);
    c.reset(0);
    for _ in 0..STEPS {
        let a = c.act(&obs);
        sim.step(a).expect("bench step");
        let out = sim.last_outcome();
        sink.step(sim, out).expect("bench write");
        if out.terminated || out.truncated {
            obs = sim.reset(0);
        } else {
            obs = sim.observation();
        }
    }
}

fn steps(cr: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut g = cr.benchmark_group("steps");
    g.throughput(Throughput::Elements(STEPS));
    g.sample_size(20);
    for s in SCENARIOS {
        let spec = Spec::from_toml_layers(&[("preset", s.toml)]).expect("preset");
        let mut sim = Simulation::new(&spec).expect("compiles");
        let mut c = endonav::control::Scripted::from_spec(&spec.controller);
        g.bench_function(format!("{}/bare", s.name), |b| {
            b.iter(|| run(&mut sim, &mut c, &mut ()))
        });
        let path = dir.path().join("dataset.csv");
        g.bench_function(format!("{}/csv", s.name), |b| {
            b.iter(|| {
                let f = std::io::BufWriter::new(std::fs::File::create(&path).expect("file"));
                let mut w = DatasetWriter::new(f, false).expect("header");
                run(&mut sim, &mut c, &mut w)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
