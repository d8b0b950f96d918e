//! Flow-field evaluation cost per profile: one `velocity` call (the simulator makes four per
//! RK4 step). Run with `cargo bench --bench flow`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use endonav::flow::{Flow, FlowField};
use endonav::geometry::centerline::{Branch, CenterlineGraph};
use endonav::math::Vec3;
use endonav::spec::{FlowSpec, ProfileKind, WaveformKind};

const R0: f64 = 1.5e-3;

fn tube() -> CenterlineGraph {
    CenterlineGraph {
        branches: vec![Branch::new(
            vec![Vec3::new(0.0, 0.0, R0), Vec3::new(0.5, 0.0, R0)],
            vec![R0, R0],
        )],
    }
}

fn y_bifurcation() -> CenterlineGraph {
    let j = Vec3::new(0.02, 0.0, 0.0);
    let mut parent = Branch::new(vec![Vec3::zeros(), j], vec![R0, R0]);
    parent.children = vec![1, 2];
    let daughter = |a: f64| {
        let mut b = Branch::new(
            vec![j, j + Vec3::new(a.cos(), a.sin(), 0.0) * 0.02],
            vec![1.2e-3, 1.2e-3],
        );
        b.parent = Some(0);
        b
    };
    CenterlineGraph {
        branches: vec![parent, daughter(0.5), daughter(-0.5)],
    }
}

fn bench_flow(c: &mut Criterion) {
    let cases: Vec<(&str, CenterlineGraph, ProfileKind, WaveformKind, Vec3)> = vec![
        (
            "uniform/paper",
            tube(),
            ProfileKind::Uniform,
            WaveformKind::Sinusoid,
            Vec3::new(0.1, 3e-4, R0),
        ),
        (
            "poiseuille/tube",
            tube(),
            ProfileKind::Poiseuille,
            WaveformKind::Sinusoid,
            Vec3::new(0.1, 3e-4, R0),
        ),
        (
            "womersley/tube",
            tube(),
            ProfileKind::Womersley,
            WaveformKind::Sinusoid,
            Vec3::new(0.1, 3e-4, R0),
        ),
        (
            "poiseuille/tube-iliac8",
            tube(),
            ProfileKind::Poiseuille,
            WaveformKind::Iliac,
            Vec3::new(0.1, 3e-4, R0),
        ),
        (
            "womersley/tube-iliac",
            tube(),
            ProfileKind::Womersley,
            WaveformKind::Iliac,
            Vec3::new(0.1, 3e-4, R0),
        ),
        (
            "poiseuille/bifurcation-junction",
            y_bifurcation(),
            ProfileKind::Poiseuille,
            WaveformKind::Sinusoid,
            Vec3::new(0.0205, 3e-4, 0.0),
        ),
        (
            "womersley/bifurcation-junction",
            y_bifurcation(),
            ProfileKind::Womersley,
            WaveformKind::Sinusoid,
            Vec3::new(0.0205, 3e-4, 0.0),
        ),
    ];
    let mut group = c.benchmark_group("flow_velocity");
    for (name, graph, profile, waveform, p) in cases {
        let spec = FlowSpec {
            profile,
            waveform,
            ..FlowSpec::default()
        };
        let flow = Flow::compile(&spec, &graph, 1060.0, 3.5e-3).expect("bench spec compiles");
        let mut t = 0.0;
        group.bench_function(name, |b| {
            b.iter(|| {
                t += 2e-4;
                black_box(flow.velocity(black_box(&p), black_box(t)))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_flow);
criterion_main!(benches);
